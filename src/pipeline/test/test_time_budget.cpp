// The planner's time budget (issue 9, "Faults and load"): a run with --time-budget B returns
// within B + 10 % with the grasps evaluated so far and a timeout status, also when every candidate
// fails. The surface-normal baseline is used because it has no long uninterruptible stage before
// evaluation (the budget is checked between stages and between candidates), so the budget runs out
// while candidates are evaluated. A candidate's evaluation is not interrupted, so a run overshoots
// by up to one evaluation per thread (median about 2 ms, but up to 1.45 s measured for one of the
// big cube's failing candidates on this machine under load): the budgets keep that within 10 %.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

#include "medial_grasp/pipeline/pipeline.hpp"
#include "medial_grasp/pipeline/result_json.hpp"

namespace mg = medial_grasp;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kBudgetS = 6.0;       // salt can
// Big cube: 86 400 failing candidates, more than twice what fits in the budget (all 24 576 of
// a 4 cm ray grid took 12.4 s on 2 cores once the epsilon no longer fell back to qhull). A
// candidate's evaluation is not interrupted; the slowest took 1.45 s with those fallbacks.
constexpr double kCubeBudgetS = 10.0;
constexpr double kAllowedOvershoot = 0.10;  // The "budget + 10 %".

// A plan with `options`, timed from the call to its return [s].
double timed_plan(const mg::PlanOptions& options, mg::PlanResult* result, mg::Status* status) {
  const auto t0 = Clock::now();
  *status = mg::plan(options, result);
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Writes a closed axis-aligned cube of side `side` [m] whose faces are n x n grids of triangles
// (fine enough for the simulator's elastic-foundation contact) as an OBJ file.
void write_cube_obj(const fs::path& path, double side, int n) {
  std::ofstream out(path);
  int base = 0;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {-1, 1}) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; j <= n; ++j) {
          double p[3];
          p[axis] = 0.5 * side * sign;
          p[a] = side * (static_cast<double>(i) / n - 0.5);
          p[b] = side * (static_cast<double>(j) / n - 0.5);
          out << "v " << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
        }
      }
      auto q = [&](int i, int j) { return base + i * (n + 1) + j + 1; };
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          // Counter-clockwise seen from outside: (a, b, axis) is right-handed.
          if (sign > 0) {
            out << "f " << q(i, j) << ' ' << q(i + 1, j) << ' ' << q(i + 1, j + 1) << '\n';
            out << "f " << q(i, j) << ' ' << q(i + 1, j + 1) << ' ' << q(i, j + 1) << '\n';
          } else {
            out << "f " << q(i + 1, j + 1) << ' ' << q(i + 1, j) << ' ' << q(i, j) << '\n';
            out << "f " << q(i, j + 1) << ' ' << q(i + 1, j + 1) << ' ' << q(i, j) << '\n';
          }
        }
      }
      base += (n + 1) * (n + 1);
    }
  }
}

// The checks every budgeted run must pass: returned in time, timeout status in the return value
// and the result, the evaluated candidates a prefix 0..k-1 of the candidate list.
void expect_partial_within_budget(const mg::Status& status, const mg::PlanResult& r, double elapsed_s, double budget_s) {
  std::printf("[ measured ] budget %.2f s: returned after %.3f s (overshoot %+.1f %%), %lld of %lld candidates evaluated, "
              "%lld force closure\n",
              budget_s, elapsed_s, 100.0 * (elapsed_s - budget_s) / budget_s, static_cast<long long>(r.counts.evaluated),
              static_cast<long long>(r.counts.candidates), static_cast<long long>(r.counts.force_closure));
  EXPECT_LE(elapsed_s, budget_s * (1.0 + kAllowedOvershoot));
  EXPECT_GE(elapsed_s, budget_s * 0.99) << "returned before the budget ran out";
  EXPECT_EQ(status.code(), mg::StatusCode::kTimeout) << status.to_string();
  EXPECT_NE(status.message().find("time budget"), std::string::npos) << status.message();
  EXPECT_EQ(r.status, mg::StatusCode::kTimeout);
  ASSERT_GT(r.counts.evaluated, 0) << "nothing evaluated within " << budget_s << " s";
  EXPECT_LT(r.counts.evaluated, r.counts.candidates);
  ASSERT_EQ(static_cast<std::size_t>(r.counts.evaluated), r.grasps.size());
  for (std::size_t i = 0; i < r.grasps.size(); ++i) EXPECT_EQ(r.grasps[i].id, static_cast<std::int64_t>(i));
}

TEST(TimeBudget, ReturnsWithinBudgetWithTheGraspsFoundSoFar) {
  mg::PlanOptions o;
  o.object = "salt_can";
  o.planner = mg::PlannerKind::kSurfaceNormal;  // 7808 candidates: far more than fit in the budget.
  o.jobs = 2;
  o.time_budget_s = kBudgetS;
  mg::PlanResult r;
  mg::Status s;
  const double elapsed = timed_plan(o, &r, &s);
  expect_partial_within_budget(s, r, elapsed, kBudgetS);

  // The grasps found so far are the real outcomes of those candidates: a second budgeted run on
  // one thread (candidate order does not depend on the thread count) agrees on their common prefix.
  mg::PlanOptions o1 = o;
  o1.jobs = 1;
  o1.time_budget_s = kBudgetS / 2.0;
  mg::PlanResult r1;
  mg::Status s1;
  const double elapsed1 = timed_plan(o1, &r1, &s1);
  expect_partial_within_budget(s1, r1, elapsed1, o1.time_budget_s);
  const std::size_t common = std::min(r.grasps.size(), r1.grasps.size());
  ASSERT_GT(common, 0u);
  std::int64_t fc = 0;
  for (std::size_t i = 0; i < common; ++i) {
    EXPECT_EQ(r.grasps[i].force_closure, r1.grasps[i].force_closure) << "candidate " << i;
    EXPECT_EQ(r.grasps[i].epsilon, r1.grasps[i].epsilon) << "candidate " << i;
    fc += r.grasps[i].force_closure ? 1 : 0;
  }
  EXPECT_EQ(r.counts.force_closure,
            std::count_if(r.grasps.begin(), r.grasps.end(), [](const mg::GraspRecord& g) { return g.force_closure; }));
  // The partial result is a valid result file.
  mg::PlanResult back;
  EXPECT_TRUE(mg::result_from_json(mg::result_to_json(r), "partial", &back).ok());
  EXPECT_EQ(back.status, mg::StatusCode::kTimeout);
  std::printf("[ measured ] %lld of the %zu common candidates in force closure\n", static_cast<long long>(fc), common);
}

TEST(TimeBudget, ReturnsWithinBudgetWhenEveryCandidateFails) {
  // A 0.6 m cube, six times the hand's reach: whatever the approach, the contacts lie on at most
  // three mutually perpendicular faces near one corner and push only inwards, so no grasp can
  // resist a pull along the outward diagonal: every candidate fails force closure.
  const fs::path dir = fs::temp_directory_path() / ("mg_time_budget_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path cube = dir / "big_cube.obj";
  write_cube_obj(cube, 0.6, 24);
  mg::PlanOptions o;
  o.object = cube.string();
  o.planner = mg::PlannerKind::kSurfaceNormal;
  o.baseline_spacing = 0.02;
  o.jobs = 2;
  o.time_budget_s = kCubeBudgetS;
  mg::PlanResult r;
  mg::Status s;
  const double elapsed = timed_plan(o, &r, &s);
  expect_partial_within_budget(s, r, elapsed, kCubeBudgetS);
  EXPECT_EQ(r.counts.force_closure, 0);
  for (const mg::GraspRecord& g : r.grasps) EXPECT_FALSE(g.force_closure) << "candidate " << g.id;
  fs::remove_all(dir);
}

TEST(TimeBudget, CoversTheRobustRankingOfTheTopGrasps) {
  // --top K re-scores the best grasps under noise after the evaluation: the budget covers it too
  // (before issue 9 the ranking ignored it: a 4 s budget took 211 s). An unbudgeted run without
  // ranking measures the evaluation time T; with a budget of 1.5 T the evaluation ends in time and
  // the ranking runs out: a timeout naming the ranking, with the ranking of what was scored.
  mg::PlanOptions o;
  o.object = "salt_can";
  o.planner = mg::PlannerKind::kSurfaceNormal;
  // About 510 candidates, many in force closure: an evaluation of about 0.35 s, so that the 10 %
  // allowance is not within the scheduling noise of a loaded 2-core machine (at 0.04 m, 160
  // candidates and a 0.28 s budget, a parallel ctest overshot by 10.4 %).
  o.baseline_spacing = 0.03;
  o.jobs = 2;
  mg::PlanResult reference;
  mg::Status s;
  const double evaluation_s = timed_plan(o, &reference, &s);
  ASSERT_TRUE(s.ok()) << s.to_string();
  ASSERT_GE(reference.counts.force_closure, 10) << "too few force-closure grasps to rank";
  o.top = 50;
  // One robust score (5 noisy executions per thread, 2-3 % of the budget) is what a run can
  // overshoot by; the ranking (5 executions of up to 150 grasps) is more work than the evaluation.
  o.robust_samples = 5;
  const double budget = 1.5 * evaluation_s;
  o.time_budget_s = budget;
  mg::PlanResult r;
  const double elapsed = timed_plan(o, &r, &s);
  std::printf("[ measured ] budget %.2f s with --top %d (evaluation alone %.2f s): returned after %.3f s (overshoot "
              "%+.1f %%), %lld of %lld evaluated, %zu ranked: %s\n",
              budget, o.top, evaluation_s, elapsed, 100.0 * (elapsed - budget) / budget,
              static_cast<long long>(r.counts.evaluated), static_cast<long long>(r.counts.candidates), r.top.size(),
              s.to_string().c_str());
  EXPECT_LE(elapsed, budget * (1.0 + kAllowedOvershoot));
  EXPECT_EQ(s.code(), mg::StatusCode::kTimeout) << s.to_string();
  EXPECT_EQ(r.status, mg::StatusCode::kTimeout);
  EXPECT_NE(s.message().find("robust ranking"), std::string::npos) << s.message();
  EXPECT_EQ(r.counts.evaluated, r.counts.candidates);
  EXPECT_EQ(r.counts.force_closure, reference.counts.force_closure);
  EXPECT_LE(r.top.size(), 50u);
}

}  // namespace
