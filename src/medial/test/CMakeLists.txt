find_package(GTest REQUIRED)
include(GoogleTest)

# medial_grasp_medial_test(<name>): one GoogleTest executable per unit, from <name>.cpp.
function(medial_grasp_medial_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE medial_grasp_medial GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    MEDIAL_GRASP_TEST_DATA_DIR="${MEDIAL_GRASP_INCLUDE_ROOT}/../test/data")
  medial_grasp_configure_target(${name})
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST)
endfunction()

# Medial axis tests (issue: Medial axis) go below this line.
medial_grasp_medial_test(test_medial_axis)
medial_grasp_medial_test(test_medial_axis_objects)
# The floating-point filter of the Delaunay insertion's coplanar in-circle test, against CGAL's.
medial_grasp_medial_test(test_coplanar_circle_filter)
target_link_libraries(test_coplanar_circle_filter PRIVATE CGAL::CGAL)

# Slice analysis and candidate tests (issue: Slices and candidates) go below this line.
medial_grasp_medial_test(test_slice_analysis)
medial_grasp_medial_test(test_candidate_generator)
medial_grasp_medial_test(test_grid_planner)
medial_grasp_medial_test(test_surface_normal_planner)
medial_grasp_medial_test(test_slice_paper_objects)

