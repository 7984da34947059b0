cmake_minimum_required(VERSION 3.16)
project(medial_grasp_interfaces VERSION 0.1.0 LANGUAGES CXX)
include(CTest)

include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/medial_grasp_options.cmake)
get_filename_component(MEDIAL_GRASP_INCLUDE_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../include ABSOLUTE)
include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)

# Plain C++ types shared by every package (no DDS): Status, HandSpec, GraspCandidate.
add_library(medial_grasp_interfaces
  src/status.cpp
  src/grasp_candidate.cpp)
add_library(medial_grasp_interfaces::medial_grasp_interfaces ALIAS medial_grasp_interfaces)
target_include_directories(medial_grasp_interfaces PUBLIC
  $<BUILD_INTERFACE:${MEDIAL_GRASP_INCLUDE_ROOT}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(medial_grasp_interfaces PUBLIC Eigen3::Eigen)
medial_grasp_configure_target(medial_grasp_interfaces)

# ---------------------------------------------------------------------------------------------
# Fast DDS types generated from idl/ by fastddsgen 2.3.0 (-typeros2) into the build tree.
# One IDL per message; the list order does not matter. Generated code is never committed.
set(MEDIAL_GRASP_MESSAGES
  Time Header Vector3 Quaternion Pose Parameter RegionOfInterest TriangleMesh Octomap
  ObjectRequest SurfaceSamples MedialAxis SliceCluster SlicePlane SliceStructures
  GraspCandidate GraspCandidates Contact GraspResult GraspResults PlannerStatus HandSpec)

find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)
execute_process(COMMAND ${FASTDDSGEN_EXECUTABLE} -version OUTPUT_VARIABLE _fastddsgen_version
                ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT _fastddsgen_version MATCHES "2\\.3\\.")
  message(WARNING "medial_grasp_interfaces is tested with fastddsgen 2.3.0; found '${_fastddsgen_version}'")
endif()

set(MEDIAL_GRASP_GENERATED_ROOT ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(_gen_dir ${MEDIAL_GRASP_GENERATED_ROOT}/medial_grasp_interfaces/msg)
set(_idl_files "")
set(_gen_sources "")
set(_gen_headers "")
set(_msg_files "")
foreach(msg IN LISTS MEDIAL_GRASP_MESSAGES)
  list(APPEND _idl_files ${CMAKE_CURRENT_SOURCE_DIR}/idl/${msg}.idl)
  list(APPEND _msg_files msg/${msg}.msg)
  list(APPEND _gen_sources ${_gen_dir}/${msg}.cxx ${_gen_dir}/${msg}PubSubTypes.cxx)
  list(APPEND _gen_headers ${_gen_dir}/${msg}.h ${_gen_dir}/${msg}PubSubTypes.h)
endforeach()

# fastddsgen also regenerates every IDL a file includes, so one command generates all of them:
# it depends on every IDL (hence on every included one) and no two commands write the same file.
# -t: its preprocessed copies go to a temporary directory of this build tree; in the shared /tmp,
# two builds running fastddsgen at once read each other's half-written files (seen: "mismatched
# input '<EOF>'" on Vector3.idl while another clone built).
set(_gen_tmp ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen_tmp)
add_custom_command(
  OUTPUT ${_gen_sources} ${_gen_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen_dir} ${_gen_tmp}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -typeros2 -cs -replace -t ${_gen_tmp} -d ${_gen_dir}
          -I ${CMAKE_CURRENT_SOURCE_DIR}/idl ${_idl_files}
  DEPENDS ${_idl_files}
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/idl
  COMMENT "fastddsgen -typeros2: ${CMAKE_CURRENT_SOURCE_DIR}/idl -> ${_gen_dir}"
  VERBATIM)
add_custom_target(medial_grasp_interfaces_idl DEPENDS ${_gen_sources} ${_gen_headers})

# Generated code is not ours: compiled in its own object library with warnings shown but never
# fatal, in a few unity batches (the 44 files share the same headers).
add_library(medial_grasp_dds_generated OBJECT ${_gen_sources})
add_dependencies(medial_grasp_dds_generated medial_grasp_interfaces_idl)
target_include_directories(medial_grasp_dds_generated PRIVATE ${MEDIAL_GRASP_GENERATED_ROOT})
target_link_libraries(medial_grasp_dds_generated PRIVATE fastrtps fastcdr)
target_compile_features(medial_grasp_dds_generated PRIVATE cxx_std_17)
set_target_properties(medial_grasp_dds_generated PROPERTIES
  CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 12)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(medial_grasp_dds_generated PRIVATE -Wall -Wextra)
  if(MEDIAL_GRASP_SANITIZE)
    target_compile_options(medial_grasp_dds_generated PRIVATE -fsanitize=${MEDIAL_GRASP_SANITIZE}
                           -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  endif()
endif()

# Generated types, QoS profiles and the DDS layer. Only DDS users link it (it brings Fast DDS);
# the plain medial_grasp_interfaces target above stays free of it.
add_library(medial_grasp_dds SHARED
  $<TARGET_OBJECTS:medial_grasp_dds_generated>
  src/qos.cpp
  src/dds_qos.cpp
  src/security.cpp
  src/participant.cpp)
add_library(medial_grasp_interfaces::medial_grasp_dds ALIAS medial_grasp_dds)
add_dependencies(medial_grasp_dds medial_grasp_interfaces_idl)
target_include_directories(medial_grasp_dds PUBLIC
  $<BUILD_INTERFACE:${MEDIAL_GRASP_INCLUDE_ROOT}>
  $<BUILD_INTERFACE:${MEDIAL_GRASP_GENERATED_ROOT}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(medial_grasp_dds PUBLIC medial_grasp_interfaces fastrtps fastcdr)
medial_grasp_configure_target(medial_grasp_dds)

install(FILES ${_gen_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/medial_grasp_interfaces/msg)
install(FILES ${_idl_files} DESTINATION share/${PROJECT_NAME}/idl)
install(DIRECTORY msg DESTINATION share/${PROJECT_NAME})

install(FILES cmake/medial_grasp_options.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/${PROJECT_NAME})
medial_grasp_install_package(${PROJECT_NAME} interfaces
  TARGETS medial_grasp_interfaces medial_grasp_dds
  DEPENDENCIES "Eigen3 3.3 NO_MODULE" fastcdr fastrtps
  EXTRA_CONFIG medial_grasp_options.cmake)

# ---------------------------------------------------------------------------------------------
# With ROS 2 present, the same package also builds the ROS 2 message package from msg/ (its C/C++
# bindings are named medial_grasp_interfaces/msg/<snake_case>.hpp and do not clash with the Fast
# DDS headers above). Without ROS 2 (the Debian-only build) this is skipped quietly.
find_package(ament_cmake QUIET)
find_package(rosidl_default_generators QUIET)
if(ament_cmake_FOUND AND rosidl_default_generators_FOUND)
  message(STATUS "rosidl found: generating the ROS 2 messages of ${PROJECT_NAME}")
  rosidl_generate_interfaces(${PROJECT_NAME}_ros2 ${_msg_files} LIBRARY_NAME ${PROJECT_NAME})
  ament_export_dependencies(rosidl_default_runtime)
  set(MEDIAL_GRASP_CALL_AMENT_PACKAGE ON)
endif()

if(BUILD_TESTING)
  add_subdirectory(test)
endif()

if(MEDIAL_GRASP_CALL_AMENT_PACKAGE)
  ament_package()
endif()
