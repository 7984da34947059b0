find_package(GTest REQUIRED)
include(GoogleTest)

# medial_grasp_sim_test(<name>): one GoogleTest executable per unit, from <name>.cpp.
function(medial_grasp_sim_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE medial_grasp_sim GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    MEDIAL_GRASP_TEST_DATA_DIR="${MEDIAL_GRASP_INCLUDE_ROOT}/../test/data"
    MEDIAL_GRASP_MODELS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../models")
  medial_grasp_configure_target(${name})
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST)
endfunction()

# Grasp quality tests go below this line.
find_package(nlohmann_json REQUIRED)
medial_grasp_sim_test(test_grasp_quality)
target_link_libraries(test_grasp_quality PRIVATE nlohmann_json::nlohmann_json)
# 2400 random sets against the 6-D qhull reference: about a minute in Release.
medial_grasp_sim_test(test_grasp_quality_random)

# Hand model and grasp execution tests go below this line.
medial_grasp_sim_test(test_hand_model)
medial_grasp_sim_test(test_hand_model_errors)
medial_grasp_sim_test(test_grasp_executor)
# The support plane as a table (ExecutorOptions::support_obstacle).
medial_grasp_sim_test(test_support_obstacle)
# Largest graspable cylinder / sphere diameter (heuristic 7's hand figure), measured by execution.
medial_grasp_sim_test(test_largest_ball)
# Largest graspable end face per preshape (heuristic 7's figure for top grasps along the axis).
medial_grasp_sim_test(test_largest_end_face)
# Thin sections: the width below which the palm grasp fails, and the pinch placement's shift.
medial_grasp_sim_test(test_pinch_placement)
# Flat objects from above: the width below which the pinch placement holds better than resting.
medial_grasp_sim_test(test_flat_top_placement)
# HandCollision's local triangle lists (private header) against FCL's tree search.
medial_grasp_sim_test(test_hand_collision)
target_include_directories(test_hand_collision PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
# One executor per thread sharing the hand and object (the evaluator pool; scripts/tsan runs it).
medial_grasp_sim_test(test_executor_threads)
medial_grasp_sim_test(test_parallel_gripper)
medial_grasp_sim_test(test_robust_quality)
# Dynamic hold and dynamic closing (Simbody, 0.1 s per gravity direction; the documented 1 s run is
# dynamic_hold_bench): about 40 s CPU in Release.
medial_grasp_sim_test(test_dynamic_hold)

