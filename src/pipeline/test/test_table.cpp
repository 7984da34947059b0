#include <gtest/gtest.h>

#include <cmath>

#include "medial_grasp/pipeline/table.hpp"
#include "synthetic_result.hpp"

namespace mg = medial_grasp;

namespace {

TEST(Table, PaperNumbersAreTableI) {
  ASSERT_EQ(mg::paper_table().size(), 8u);
  const mg::PaperTableEntry* salt = mg::find_paper_entry("salt_can");
  ASSERT_NE(salt, nullptr);
  EXPECT_EQ(salt->medial_candidates, 2144);
  EXPECT_DOUBLE_EQ(salt->medial_fc_percent, 96.9);
  EXPECT_EQ(salt->baseline_candidates, 7904);
  EXPECT_DOUBLE_EQ(salt->baseline_fc_percent, 45.7);
  const mg::PaperTableEntry* bowl = mg::find_paper_entry("salad_bowl");
  ASSERT_NE(bowl, nullptr);
  EXPECT_EQ(bowl->medial_candidates, 504);
  EXPECT_DOUBLE_EQ(bowl->baseline_fc_percent, 4.5);
  EXPECT_EQ(mg::find_paper_entry("teapot"), nullptr);
}

TEST(Table, DistinctGraspsMergeNearIdenticalPoses) {
  std::vector<mg::GraspRecord> g = test_support::synthetic_result(false).grasps;  // 2 FC, 120 deg apart
  EXPECT_EQ(mg::count_distinct_force_closure(g), 2u);
  mg::GraspRecord twin = g[0];
  twin.hand_pose.position += Eigen::Vector3d(0.005, 0.0, 0.0);  // 5 mm: the same grasp
  g.push_back(twin);
  EXPECT_EQ(mg::count_distinct_force_closure(g), 2u);
  mg::GraspRecord turned = g[0];
  turned.hand_pose.rotation = g[0].hand_pose.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()));
  g.push_back(turned);
  EXPECT_EQ(mg::count_distinct_force_closure(g), 3u);
  g[0].force_closure = false;
  EXPECT_EQ(mg::count_distinct_force_closure(g), 3u);  // the twin now stands for it
}

TEST(Table, TimeToFirstForceClosureSumsInCandidateOrder) {
  std::vector<mg::GraspRecord> g(5);
  for (int i = 0; i < 5; ++i) {
    g[i].time_ms = 100.0 * (i + 1);
    g[i].force_closure = i % 2 == 1;
  }
  EXPECT_NEAR(mg::time_to_first_force_closure(g, 1), 0.3, 1e-12);
  EXPECT_NEAR(mg::time_to_first_force_closure(g, 2), 1.0, 1e-12);
  EXPECT_LT(mg::time_to_first_force_closure(g, 3), 0.0);
}

TEST(Table, CsvAndMarkdownColumns) {
  mg::TableRow row;
  row.object = "salt_can";
  row.planner = "medial";
  row.candidates = 100;
  row.force_closure = 90;
  row.fc_percent = 90.0;
  row.paper_candidates = 2144;
  row.paper_fc_percent = 96.9;
  row.time_to_10_fc_s = -1.0;
  const std::string csv = mg::table_csv({row});
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "object,planner,status,candidates,force_closure,fc_percent,paper_candidates,paper_fc_percent,"
            "fc_per_cpu_second,cpu_seconds,wall_seconds,distinct_force_closure,time_to_10_fc_s,median_epsilon,"
            "robust_top_fc,robust_top_count,views");
  EXPECT_NE(csv.find("salt_can,medial,ok,100,90,90.00,2144,96.9,"), std::string::npos) << csv;
  EXPECT_EQ(csv.back(), '\n');
  EXPECT_EQ(std::count(csv.begin(), csv.end(), ','), 2 * 16);
  const std::string md = mg::table_markdown({row});
  EXPECT_NE(md.find("| salt_can | medial | 100 | 90.0 | 2144 | 96.9 |"), std::string::npos) << md;
  EXPECT_EQ(md.find("Partial views"), std::string::npos) << md;
}

TEST(Table, MedianEpsilonIsOverForceClosureGraspsOnly) {
  std::vector<mg::GraspRecord> g(5);
  const double eps[] = {0.9, 0.1, 0.3, 0.2, 0.0};
  for (int i = 0; i < 5; ++i) {
    g[i].epsilon = eps[i];
    g[i].force_closure = i != 0 && i != 4;  // 0.1, 0.3, 0.2
  }
  EXPECT_DOUBLE_EQ(mg::median_force_closure_epsilon(g), 0.2);
  g[2].force_closure = false;  // 0.1, 0.2
  EXPECT_DOUBLE_EQ(mg::median_force_closure_epsilon(g), 0.15);
  for (auto& r : g) r.force_closure = false;
  EXPECT_DOUBLE_EQ(mg::median_force_closure_epsilon(g), 0.0);
}

mg::TableRow fc_row(const std::string& object, const std::string& planner, double fc, int views = 0) {
  mg::TableRow r;
  r.object = object;
  r.planner = planner;
  r.fc_percent = fc;
  r.views = views;
  return r;
}

TEST(Table, MedianRatioPairsEachObjectWithItsBaselineRow) {
  const std::vector<mg::TableRow> rows = {
      fc_row("a", "medial", 40.0),         fc_row("a", "surface-normal", 10.0),  // 4
      fc_row("b", "medial", 10.0),         fc_row("b", "surface-normal", 20.0),  // 0.5
      fc_row("c", "medial", 30.0),         fc_row("c", "surface-normal", 10.0),  // 3
      fc_row("d", "medial", 0.0),          fc_row("d", "surface-normal", 0.0),   // left out
      fc_row("a", "medial", 5.0, 3),       fc_row("a", "surface-normal", 0.0, 3)};
  EXPECT_DOUBLE_EQ(mg::median_fc_ratio(rows, "medial", "surface-normal"), 3.0);
  EXPECT_TRUE(std::isinf(mg::median_fc_ratio(rows, "medial", "surface-normal", 3)));
  EXPECT_TRUE(std::isnan(mg::median_fc_ratio(rows, "grid", "surface-normal")));
  const std::string md = mg::table_markdown(rows);
  EXPECT_NE(md.find("## Partial views"), std::string::npos) << md;
  EXPECT_NE(md.find("| a | medial | 3 | 0 | 5.0 | 40.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("- medial, on the model: 3.00"), std::string::npos) << md;
}

}  // namespace
