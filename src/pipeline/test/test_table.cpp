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
  row.clear_force_closure = 45;
  row.clear_fc_percent = 45.0;
  row.paper_candidates = 2144;
  row.paper_fc_percent = 96.9;
  row.time_to_10_fc_s = -1.0;
  const std::string csv = mg::table_csv({row});
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "object,planner,status,candidates,force_closure,fc_percent,paper_candidates,paper_fc_percent,"
            "fc_per_cpu_second,cpu_seconds,wall_seconds,distinct_force_closure,time_to_10_fc_s,median_epsilon,"
            "robust_top_fc,robust_top_count,views,clear_fc_percent");
  EXPECT_NE(csv.find("salt_can,medial,ok,100,90,90.00,2144,96.9,"), std::string::npos) << csv;
  EXPECT_EQ(csv.back(), '\n');
  EXPECT_NE(csv.find(",0,45.00\n"), std::string::npos) << csv;  // views 0, then the clear FC %
  EXPECT_EQ(std::count(csv.begin(), csv.end(), ','), 2 * 17);
  const std::string md = mg::table_markdown({row});
  EXPECT_NE(md.find("| salt_can | medial | 100 | 90.0 | 45.0 | 2144 | 96.9 |"), std::string::npos) << md;
  EXPECT_EQ(md.find("Partial views"), std::string::npos) << md;
}

TEST(Table, MarkdownSaysWhetherTheGraspsWereEvaluatedOnATable) {
  mg::TableRow row;
  row.object = "salt_can";
  row.planner = "medial";
  row.status = "ok";
  const std::string plain = mg::table_markdown({row});
  const std::string table = mg::table_markdown({row}, "palm_normal", true);
  EXPECT_EQ(plain.find("Evaluated on a table"), std::string::npos) << plain;
  EXPECT_NE(plain.find("has no table and flags them"), std::string::npos) << plain;
  EXPECT_NE(table.find("Evaluated on a table (--table)"), std::string::npos) << table;
  EXPECT_EQ(table.find("has no table"), std::string::npos) << table;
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

/// A row on the model with the paper's numbers: candidates, FC %, paper candidates, paper FC %.
mg::TableRow paper_row(const std::string& object, const std::string& planner, std::int64_t candidates,
                       double fc, double paper_candidates, double paper_fc) {
  mg::TableRow r = fc_row(object, planner, fc);
  r.candidates = candidates;
  r.paper_candidates = paper_candidates;
  r.paper_fc_percent = paper_fc;
  return r;
}

TEST(Table, GoalsCompareWithThePapersOwnNumbers) {
  const std::vector<mg::TableRow> rows = {
      // FC 90 >= 86.2; ratio 90 / 15.1 = 5.96 >= 86.2 / 15.5 = 5.56; 632 candidates = 1x; baseline off by 0.4.
      paper_row("bread_box", "medial", 632, 90.0, 632, 86.2), paper_row("bread_box", "surface-normal", 13440, 15.1, 13440, 15.5),
      // FC 50 < 90.7; ratio 50 / 10 = 5 >= 2.52; 300 / 1344 < 0.5; baseline off by 26.
      paper_row("prismatic_box", "medial", 300, 50.0, 1344, 90.7), paper_row("prismatic_box", "surface-normal", 8512, 10.0, 8512, 36.0),
      // No paper numbers for the grid planner: not a goal.
      fc_row("prismatic_box", "grid", 99.0)};
  const std::vector<mg::TableGoal> goals = mg::table_goals(rows);
  ASSERT_EQ(goals.size(), 2u);
  EXPECT_TRUE(goals[0].fc_percent && goals[0].ratio && goals[0].count);
  EXPECT_NEAR(goals[0].baseline_difference, 0.4, 1e-9);
  EXPECT_FALSE(goals[1].fc_percent);
  EXPECT_TRUE(goals[1].ratio);
  EXPECT_FALSE(goals[1].count);
  EXPECT_NEAR(goals[1].baseline_difference, 26.0, 1e-9);
  const std::string md = mg::table_markdown(rows);
  EXPECT_NE(md.find("| prismatic_box | - | met | - | 26.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("Goals met: 4 of 6. Baseline within 10 points of the paper on 1 of 2 objects (mean difference 13.2 points)."),
            std::string::npos)
      << md;
}

}  // namespace
