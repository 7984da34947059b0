find_package(GTest REQUIRED)
find_package(Qhull REQUIRED)
include(GoogleTest)

# medial_grasp_pipeline_test(<name> [long]): one GoogleTest executable per unit, from <name>.cpp.
# Tests may run the built command-line tool through MEDIAL_GRASP_CLI.
function(medial_grasp_pipeline_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE medial_grasp nlohmann_json::nlohmann_json PkgConfig::CAIRO
                                        Qhull::qhull_r GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    MEDIAL_GRASP_TEST_DATA_DIR="${MEDIAL_GRASP_INCLUDE_ROOT}/../test/data"
    MEDIAL_GRASP_CLI="$<TARGET_FILE:medial_grasp_cli>")
  target_include_directories(${name} PRIVATE ${MEDIAL_GRASP_INCLUDE_ROOT}/../test/support)
  medial_grasp_configure_target(${name})
  add_dependencies(${name} medial_grasp_cli)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 1800)
endfunction()

medial_grasp_pipeline_test(test_result_json)
medial_grasp_pipeline_test(test_plan_result)
medial_grasp_pipeline_test(test_render)
medial_grasp_pipeline_test(test_reference_epsilon)
medial_grasp_pipeline_test(test_table)
medial_grasp_pipeline_test(test_pipeline)
medial_grasp_pipeline_test(test_cli_errors)
medial_grasp_pipeline_test(test_cli_plan)
medial_grasp_pipeline_test(test_cli_view)
medial_grasp_pipeline_test(test_hand_geometry)
medial_grasp_pipeline_test(test_frame_convention)
medial_grasp_pipeline_test(test_time_budget)

# The viewer in a real browser (issue 11): viewer/test/viewer_test.mjs plans the salt can coarsely,
# writes its page and checks it in headless Debian Chromium through playwright-core (installed with
# three.js by scripts/install_deps: npm ci in src/pipeline/viewer). Screenshot and page:
# <build>/test/test_output/viewer/salt_can_viewer.png and salt_can.html.
find_program(MEDIAL_GRASP_NODE node)
set(MEDIAL_GRASP_CHROMIUM /usr/bin/chromium CACHE FILEPATH "Chromium used by the viewer's browser test")
set(viewer_test_output ${CMAKE_CURRENT_BINARY_DIR}/test_output/viewer)
if(MEDIAL_GRASP_NODE AND EXISTS ${MEDIAL_GRASP_CHROMIUM}
   AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/../viewer/node_modules/playwright-core/package.json)
  add_test(NAME viewer_browser
           COMMAND ${MEDIAL_GRASP_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/../viewer/test/viewer_test.mjs
                   --cli $<TARGET_FILE:medial_grasp_cli> --out-dir ${viewer_test_output}
                   --chromium ${MEDIAL_GRASP_CHROMIUM})
else()
  # Registered anyway so that a machine without the browser stack fails loudly instead of skipping.
  add_test(NAME viewer_browser
           COMMAND sh -c "echo 'viewer_browser: needs node, ${MEDIAL_GRASP_CHROMIUM} and src/pipeline/viewer/node_modules (run scripts/install_deps)'; exit 1")
endif()
set_tests_properties(viewer_browser PROPERTIES TIMEOUT 600)

# DDS components (issue 8): conversions, result assembly, options and registry (no DDS traffic).
function(medial_grasp_components_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE medial_grasp_components GTest::gtest_main)
  medial_grasp_configure_target(${name})
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)
endfunction()
medial_grasp_components_test(test_message_conversion)
medial_grasp_components_test(test_result_assembler)
medial_grasp_components_test(test_component_options)
# Components drop bad DDS samples with a logged reason and a PlannerStatus error (issue 9).
medial_grasp_components_test(test_component_bad_samples)
