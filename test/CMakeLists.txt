cmake_minimum_required(VERSION 3.16)
project(medial_grasp_tests VERSION 0.1.0 LANGUAGES CXX)
include(CTest)

# Siblings: targets already defined in the superbuild, found through their configs otherwise.
if(NOT TARGET medial_grasp_interfaces::medial_grasp_interfaces)
  find_package(medial_grasp_interfaces REQUIRED)
endif()
if(NOT TARGET medial_grasp::medial_grasp)
  find_package(medial_grasp REQUIRED)
endif()
get_filename_component(MEDIAL_GRASP_REPO_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
include(GNUInstallDirs)

medial_grasp_install_package(${PROJECT_NAME} "")

if(BUILD_TESTING)
  # The repository is seven colcon packages when colcon runs at its root.
  find_program(COLCON_EXECUTABLE colcon)
  if(COLCON_EXECUTABLE)
    add_test(NAME colcon_lists_seven_packages
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_colcon_list.sh
                     ${COLCON_EXECUTABLE} ${MEDIAL_GRASP_REPO_ROOT})
  endif()

  # A downstream CMake project finds every part through its installed config. In the superbuild the
  # tree is installed into a scratch prefix first; under colcon the packages are already installed.
  if(MEDIAL_GRASP_SUPERBUILD)
    set(downstream_install_from ${CMAKE_BINARY_DIR})
  else()
    set(downstream_install_from "")
  endif()
  add_test(NAME downstream_find_package
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_downstream.sh
                   ${CMAKE_COMMAND} ${CMAKE_CURRENT_SOURCE_DIR}/downstream
                   ${CMAKE_CURRENT_BINARY_DIR}/downstream_work "${CMAKE_PREFIX_PATH}"
                   "${CMAKE_INSTALL_PREFIX}" "${downstream_install_from}" ${CMAKE_CXX_COMPILER})
  set_tests_properties(downstream_find_package PROPERTIES TIMEOUT 600)

  # The planner as DDS components (issue 8): `serve` / `request` against `plan`, one process or
  # many, an evaluator killed or frozen mid-request. Runs the built command-line tool.
  find_package(GTest REQUIRED)
  find_package(nlohmann_json 3.10 REQUIRED)
  include(GoogleTest)
  if(TARGET medial_grasp::medial_grasp_cli)
    set(medial_grasp_cli_file $<TARGET_FILE:medial_grasp::medial_grasp_cli>)
  else()
    set(medial_grasp_cli_file $<TARGET_FILE:medial_grasp_cli>)
  endif()

  # The held-out test objects of issue 10 (scripts/heldout_objects, all six sets) are closed meshes
  # that load without a warning and plan (d_back 0 alone). One test per set, started early (COST):
  # about 40 s each under the sanitizers (70 s with both d_back values, 2026-12-25), where
  # scripts/sanitize runs set 1 alone.
  find_program(PYTHON3_EXECUTABLE python3)
  if(PYTHON3_EXECUTABLE)
    foreach(set 1 2 3 4 5 6)
      add_test(NAME heldout_objects_set${set}_load
               COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_heldout_objects.sh
                       ${MEDIAL_GRASP_REPO_ROOT}/scripts/heldout_objects ${medial_grasp_cli_file}
                       ${CMAKE_CURRENT_BINARY_DIR}/heldout_objects_set${set}_work ${set})
      set_tests_properties(heldout_objects_set${set}_load PROPERTIES TIMEOUT 300 COST 900)
    endforeach()
  endif()

  add_executable(test_dds_components test_dds_components.cpp)
  target_include_directories(test_dds_components PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(test_dds_components PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_features(test_dds_components PRIVATE cxx_std_17)
  target_compile_options(test_dds_components PRIVATE -Wall -Wextra -Wpedantic -Werror)
  target_compile_definitions(test_dds_components PRIVATE MEDIAL_GRASP_CLI="${medial_grasp_cli_file}"
                             MEDIAL_GRASP_KEYSTORE_SCRIPT="${MEDIAL_GRASP_REPO_ROOT}/scripts/keystore"
                             MEDIAL_GRASP_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  if(MEDIAL_GRASP_SANITIZE)
    target_compile_definitions(test_dds_components PRIVATE MEDIAL_GRASP_SANITIZED=1)
  endif()
  # One at a time (RESOURCE_LOCK), beside the other tests: what these check (the same result as
  # `plan`, every candidate once, nothing lost when an evaluator dies or freezes) holds on a loaded
  # machine too; a lease that runs out under load only makes a peer redo work, which the collector
  # deduplicates. The tests that measure lease and deadline times (test_dds_faults) run alone.
  # COST: they start first, so that their one-at-a-time chain (200 s in the sanitizer build) runs
  # beside the other tests instead of after them on one core (a fresh clone has no cost data).
  gtest_discover_tests(test_dds_components DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 30
                       PROPERTIES TIMEOUT 300 RESOURCE_LOCK medial_grasp_dds_components COST 1000)

  # Faults and load over DDS (issue 9): burst to a slow subscriber, frozen sampler, killed
  # evaluator, a dead evaluator's result only the evaluators got; DDS domains 221-229.
  # dds_burst_peer is the burst's publisher process.
  add_executable(dds_burst_peer dds_burst_peer.cpp)
  target_link_libraries(dds_burst_peer PRIVATE medial_grasp_interfaces::medial_grasp_dds)
  medial_grasp_configure_target(dds_burst_peer)
  add_executable(test_dds_faults test_dds_faults.cpp)
  target_include_directories(test_dds_faults PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(test_dds_faults PRIVATE medial_grasp::medial_grasp_components GTest::gtest_main
                        nlohmann_json::nlohmann_json)
  medial_grasp_configure_target(test_dds_faults)
  add_dependencies(test_dds_faults dds_burst_peer)
  target_compile_definitions(test_dds_faults PRIVATE MEDIAL_GRASP_CLI="${medial_grasp_cli_file}"
                             MEDIAL_GRASP_BURST_PEER="$<TARGET_FILE:dds_burst_peer>")
  # RUN_SERIAL: deadline and lease timings must not compete with other tests under ctest -j.
  gtest_discover_tests(test_dds_faults DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 30
                       PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

  # Hostile-input corpus of data/bad/ (issue 9) through the command-line tool.
  add_executable(test_hostile_inputs test_hostile_inputs.cpp)
  target_include_directories(test_hostile_inputs PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(test_hostile_inputs PRIVATE GTest::gtest_main)
  target_compile_definitions(test_hostile_inputs PRIVATE MEDIAL_GRASP_CLI="${medial_grasp_cli_file}"
                             MEDIAL_GRASP_BAD_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/bad"
                             MEDIAL_GRASP_MODELS_SOURCE_DIR="${MEDIAL_GRASP_REPO_ROOT}/sim/models")
  if(MEDIAL_GRASP_SANITIZE)
    target_compile_definitions(test_hostile_inputs PRIVATE MEDIAL_GRASP_SANITIZED=1)
  endif()
  medial_grasp_configure_target(test_hostile_inputs)
  gtest_discover_tests(test_hostile_inputs DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 900)

  # libFuzzer targets: clang superbuild with -DMEDIAL_GRASP_FUZZ=ON (scripts/sanitize, scripts/fuzz).
  if(MEDIAL_GRASP_FUZZ)
    add_subdirectory(fuzz)
  endif()
endif()
