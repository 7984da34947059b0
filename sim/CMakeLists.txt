cmake_minimum_required(VERSION 3.16)
project(medial_grasp_sim VERSION 0.1.0 LANGUAGES CXX)
include(CTest)

# Siblings: targets already defined in the superbuild, found through their configs otherwise.
if(NOT TARGET medial_grasp_interfaces::medial_grasp_interfaces)
  find_package(medial_grasp_interfaces REQUIRED)
endif()
if(NOT TARGET medial_grasp_perception::medial_grasp_perception)
  find_package(medial_grasp_perception REQUIRED)
endif()
get_filename_component(MEDIAL_GRASP_INCLUDE_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../include ABSOLUTE)
include(GNUInstallDirs)

find_package(Qhull REQUIRED)

# Grasp quality sources (Ferrari-Canny epsilon): listed here.
set(MEDIAL_GRASP_SIM_QUALITY_SOURCES
  src/grasp_quality.cpp
  src/wrench_epa.cpp)

# Hand model and grasp execution sources (urdfdom, Simbody, collision): listed here.
# Simbody.h is compiled only in hand_model.cpp, FCL only in hand_collision.cpp.
find_package(Simbody REQUIRED)
find_package(urdfdom REQUIRED)
find_package(fcl REQUIRED)
find_package(nlohmann_json REQUIRED)
set(MEDIAL_GRASP_SIM_HAND_SOURCES
  src/approach_convention.cpp
  src/hand_description.cpp
  src/hand_model.cpp
  src/hand_collision.cpp
  src/grasp_executor.cpp
  src/dynamic_hold.cpp)

add_library(medial_grasp_sim ${MEDIAL_GRASP_SIM_QUALITY_SOURCES} ${MEDIAL_GRASP_SIM_HAND_SOURCES})
add_library(medial_grasp_sim::medial_grasp_sim ALIAS medial_grasp_sim)
target_include_directories(medial_grasp_sim PUBLIC
  $<BUILD_INTERFACE:${MEDIAL_GRASP_INCLUDE_ROOT}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(medial_grasp_sim
  PUBLIC medial_grasp_interfaces::medial_grasp_interfaces medial_grasp_perception::medial_grasp_perception
  PRIVATE Qhull::qhull_r)
# Hand model and grasp execution dependencies (Simbody headers as SYSTEM: GCC 12 false positives).
target_include_directories(medial_grasp_sim SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
target_link_libraries(medial_grasp_sim PRIVATE SimTKsimbody SimTKmath SimTKcommon
  urdfdom::urdfdom_model fcl nlohmann_json::nlohmann_json)
medial_grasp_configure_target(medial_grasp_sim)
target_compile_definitions(medial_grasp_sim PRIVATE
  MEDIAL_GRASP_SIM_MODELS_DIR="${CMAKE_INSTALL_PREFIX}/share/${PROJECT_NAME}/models")

install(DIRECTORY models/ DESTINATION share/${PROJECT_NAME}/models)
medial_grasp_install_package(${PROJECT_NAME} sim
  TARGETS medial_grasp_sim
  DEPENDENCIES medial_grasp_interfaces medial_grasp_perception)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()

# Benchmarks (bench executables printing tables; not tests).
option(MEDIAL_GRASP_BUILD_BENCHMARKS "Build the bench executables" ON)
if(MEDIAL_GRASP_BUILD_BENCHMARKS)
  # Grasp quality bench lines go below this line.
  add_executable(grasp_quality_bench bench/grasp_quality_bench.cpp)
  target_link_libraries(grasp_quality_bench PRIVATE medial_grasp_sim)
  medial_grasp_configure_target(grasp_quality_bench)
  install(TARGETS grasp_quality_bench RUNTIME DESTINATION lib/${PROJECT_NAME})

  # Hand model and grasp execution bench lines go below this line.
  add_executable(grasp_executor_bench bench/grasp_executor_bench.cpp)
  target_link_libraries(grasp_executor_bench PRIVATE medial_grasp_sim)
  target_include_directories(grasp_executor_bench PRIVATE src)
  medial_grasp_configure_target(grasp_executor_bench)

  # Dynamic hold bench / CLI path (the documented 1 s-per-direction criterion).
  add_executable(dynamic_hold_bench bench/dynamic_hold_bench.cpp)
  target_link_libraries(dynamic_hold_bench PRIVATE medial_grasp_sim)
  medial_grasp_configure_target(dynamic_hold_bench)
  install(TARGETS dynamic_hold_bench RUNTIME DESTINATION lib/${PROJECT_NAME})
  # Dynamic vs kinematic closing on the same candidates.
  add_executable(dynamic_closing_bench bench/dynamic_closing_bench.cpp)
  target_link_libraries(dynamic_closing_bench PRIVATE medial_grasp_sim)
  medial_grasp_configure_target(dynamic_closing_bench)
  install(TARGETS dynamic_closing_bench RUNTIME DESTINATION lib/${PROJECT_NAME})

endif()
