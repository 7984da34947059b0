cmake_minimum_required(VERSION 3.16)
project(medial_grasp_perception VERSION 0.1.0 LANGUAGES CXX)
# CGAL's config runs option(BUILD_TESTING OFF): CTest must come first.
include(CTest)

# Siblings: targets already defined in the superbuild, found through their configs otherwise.
if(NOT TARGET medial_grasp_interfaces::medial_grasp_interfaces)
  find_package(medial_grasp_interfaces REQUIRED)
endif()
get_filename_component(MEDIAL_GRASP_INCLUDE_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../../include ABSOLUTE)
include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(octomap REQUIRED)

add_library(medial_grasp_perception
  # The only translation unit with CGAL's AABB tree (ray casts, distances, inside tests).
  mesh_query.cpp
  # §II-A: bounding-box ray sampling, inner-cylinder rays, centre of mass.
  surface_sampler.cpp
  # The eight parametric objects of the paper's Fig. 1 and the baseline ray count of Table I.
  mesh_builder.cpp
  paper_objects.cpp
  # Object input: pre-parse checks, isolated CGAL polygon-soup I/O, validation and repair.
  isolation.cpp
  soup_reader.cpp
  object_loader.cpp
  # OctoMap input, simulated depth scans, occupancy sampling (the only TU with octomap headers).
  occupancy_map.cpp)
add_library(medial_grasp_perception::medial_grasp_perception ALIAS medial_grasp_perception)
target_include_directories(medial_grasp_perception PUBLIC
  $<BUILD_INTERFACE:${MEDIAL_GRASP_INCLUDE_ROOT}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(medial_grasp_perception SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(medial_grasp_perception
  PUBLIC medial_grasp_interfaces::medial_grasp_interfaces Eigen3::Eigen
  PRIVATE CGAL::CGAL ${OCTOMAP_LIBRARIES})
medial_grasp_configure_target(medial_grasp_perception)

# The parser helper: untrusted files are parsed in this separate process (parser_process.hpp). It
# sits in medial_grasp_perception/ beside the library, in the build tree as in the install tree,
# where the library looks for it; it is not a user command (not on PATH).
add_executable(medial_grasp_parser parser_main.cpp)
target_link_libraries(medial_grasp_parser PRIVATE medial_grasp_perception)
medial_grasp_configure_target(medial_grasp_parser)
set_target_properties(medial_grasp_parser PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY $<TARGET_FILE_DIR:medial_grasp_perception>/medial_grasp_perception
  INSTALL_RPATH "$ORIGIN/.." INSTALL_RPATH_USE_LINK_PATH ON)
install(TARGETS medial_grasp_parser RUNTIME DESTINATION ${CMAKE_INSTALL_LIBDIR}/medial_grasp_perception)

medial_grasp_install_package(${PROJECT_NAME} perception
  TARGETS medial_grasp_perception
  DEPENDENCIES medial_grasp_interfaces "Eigen3 3.3 NO_MODULE")

if(BUILD_TESTING)
  add_subdirectory(test)
endif()

option(MEDIAL_GRASP_BUILD_BENCHMARKS "Build the bench executables" ON)
if(MEDIAL_GRASP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
