cmake_minimum_required(VERSION 3.16)
project(medial_grasp VERSION 0.1.0 LANGUAGES CXX)
include(CTest)

# Siblings: targets already defined in the superbuild, found through their configs otherwise.
if(NOT TARGET medial_grasp_interfaces::medial_grasp_interfaces)
  find_package(medial_grasp_interfaces REQUIRED)
endif()
if(NOT TARGET medial_grasp_perception::medial_grasp_perception)
  find_package(medial_grasp_perception REQUIRED)
endif()
if(NOT TARGET medial_grasp_medial::medial_grasp_medial)
  find_package(medial_grasp_medial REQUIRED)
endif()
if(NOT TARGET medial_grasp_sim::medial_grasp_sim)
  find_package(medial_grasp_sim REQUIRED)
endif()
get_filename_component(MEDIAL_GRASP_INCLUDE_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../../include ABSOLUTE)
include(GNUInstallDirs)

find_package(Threads REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# The pipeline library: plan() (load -> sample -> medial axis -> slices -> candidates -> evaluation),
# the result file, the pictures and Table I.
add_library(medial_grasp SHARED
  src/atomic_file.cpp
  src/plan_result.cpp
  src/progress.cpp
  src/result_json.cpp
  src/render.cpp
  src/table.cpp
  src/pipeline.cpp
  src/planners.cpp
  src/evaluator.cpp
  src/voxel_mesh.cpp
  src/viewer.cpp
  src/viewer_geometry.cpp)
add_library(medial_grasp::medial_grasp ALIAS medial_grasp)
target_include_directories(medial_grasp PUBLIC
  $<BUILD_INTERFACE:${MEDIAL_GRASP_INCLUDE_ROOT}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(medial_grasp
  PUBLIC medial_grasp_interfaces::medial_grasp_interfaces
         medial_grasp_perception::medial_grasp_perception
         medial_grasp_medial::medial_grasp_medial
         medial_grasp_sim::medial_grasp_sim
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::CAIRO Threads::Threads)
medial_grasp_configure_target(medial_grasp)

# The planner as DDS components (issue 8): message conversions, SurfaceSampler, MedialAnalyzer,
# GraspEvaluator, ResultCollector. A separate library so that the pipeline itself stays free of
# Fast DDS.
add_library(medial_grasp_components SHARED
  src/components/message_conversion.cpp
  src/components/result_assembler.cpp
  src/components/components.cpp
  src/components/surface_sampler.cpp
  src/components/medial_analyzer.cpp
  src/components/grasp_evaluator.cpp
  src/components/result_collector.cpp
  src/components/health_monitor.cpp)
add_library(medial_grasp::medial_grasp_components ALIAS medial_grasp_components)
target_link_libraries(medial_grasp_components
  PUBLIC medial_grasp medial_grasp_interfaces::medial_grasp_dds
  PRIVATE Threads::Threads)
medial_grasp_configure_target(medial_grasp_components)

# The command-line tool `medial_grasp` (on PATH after `source install/setup.bash`).
add_executable(medial_grasp_cli src/cli_main.cpp src/viewer_command.cpp src/cli_serve.cpp)
set_target_properties(medial_grasp_cli PROPERTIES OUTPUT_NAME medial_grasp
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}" INSTALL_RPATH_USE_LINK_PATH ON)
target_link_libraries(medial_grasp_cli PRIVATE medial_grasp medial_grasp_components CLI11::CLI11 spdlog::spdlog Threads::Threads)
medial_grasp_configure_target(medial_grasp_cli)

# The viewer's assets (`medial_grasp view`, issue 11): the page template and application from viewer/,
# and the three.js modules from the npm package pinned by viewer/package-lock.json (installed at
# set-up time by scripts/install_deps: `npm ci` in viewer/). Copied into the build tree (used by the
# build tree's tool and the tests) and installed to share/medial_grasp/viewer; `view` inlines them.
set(MEDIAL_GRASP_VIEWER_NPM ${CMAKE_CURRENT_SOURCE_DIR}/viewer/node_modules)
set(MEDIAL_GRASP_VIEWER_ASSETS
  ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.html
  ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.js
  ${MEDIAL_GRASP_VIEWER_NPM}/three/build/three.module.js
  ${MEDIAL_GRASP_VIEWER_NPM}/three/build/three.core.js
  ${MEDIAL_GRASP_VIEWER_NPM}/three/examples/jsm/controls/OrbitControls.js
  ${MEDIAL_GRASP_VIEWER_NPM}/three/LICENSE)
if(NOT EXISTS ${MEDIAL_GRASP_VIEWER_NPM}/three/build/three.module.js)
  message(FATAL_ERROR "medial_grasp: the viewer's three.js package is missing (${MEDIAL_GRASP_VIEWER_NPM}/three). "
                      "Run scripts/install_deps, or: npm ci --prefix ${CMAKE_CURRENT_SOURCE_DIR}/viewer")
endif()
set(MEDIAL_GRASP_BUILD_VIEWER_DIR ${CMAKE_CURRENT_BINARY_DIR}/share/medial_grasp/viewer)
foreach(asset IN LISTS MEDIAL_GRASP_VIEWER_ASSETS)
  get_filename_component(asset_name ${asset} NAME)
  if(asset_name STREQUAL "LICENSE")
    set(asset_name three.LICENSE)
  endif()
  configure_file(${asset} ${MEDIAL_GRASP_BUILD_VIEWER_DIR}/${asset_name} COPYONLY)
  install(FILES ${asset} DESTINATION ${CMAKE_INSTALL_DATADIR}/medial_grasp/viewer RENAME ${asset_name})
endforeach()
set_source_files_properties(src/viewer.cpp PROPERTIES
  COMPILE_DEFINITIONS "MEDIAL_GRASP_BUILD_VIEWER_DIR=\"${MEDIAL_GRASP_BUILD_VIEWER_DIR}\"")

medial_grasp_install_package(${PROJECT_NAME} pipeline
  TARGETS medial_grasp medial_grasp_components medial_grasp_cli
  DEPENDENCIES medial_grasp_interfaces medial_grasp_perception medial_grasp_medial medial_grasp_sim)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
