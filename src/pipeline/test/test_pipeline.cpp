// The pipeline API: determinism across thread counts, cancellation, time budget, progress, option
// validation and OctoMap input.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "../src/voxel_mesh.hpp"
#include "medial_grasp/interfaces/sanitizer_build.hpp"
#include "medial_grasp/medial/candidate_generator.hpp"
#include "medial_grasp/perception/object_loader.hpp"
#include "medial_grasp/perception/occupancy_map.hpp"
#include "medial_grasp/perception/paper_objects.hpp"
#include "medial_grasp/pipeline/pipeline.hpp"
#include "medial_grasp/pipeline/result_json.hpp"
#include "medial_grasp/sim/hand_model.hpp"
#include "scratch_dir.hpp"

namespace mg = medial_grasp;
namespace fs = std::filesystem;

namespace {

std::string comparable(mg::PlanResult r) {
  r.timing_s = mg::PlanTiming();
  for (auto& g : r.grasps) g.time_ms = 0.0;
  return mg::result_to_json(r);
}

TEST(Pipeline, ResultsDoNotDependOnTheThreadCount) {
  mg::PlanOptions o;
  o.object = "prismatic_box";
  o.resolution = mg::full_or_sanitized(0.02, 0.03);  // coarse: the test is about threads, not the count
  o.jobs = 1;
  mg::PlanResult one, three;
  ASSERT_TRUE(mg::plan(o, &one).ok());
  o.jobs = 3;
  ASSERT_TRUE(mg::plan(o, &three).ok());
  ASSERT_GT(one.grasps.size(), 0u);
  EXPECT_EQ(comparable(one), comparable(three));
  for (std::size_t i = 0; i < one.grasps.size(); ++i) EXPECT_EQ(one.grasps[i].id, static_cast<std::int64_t>(i));
}

TEST(Pipeline, SizeFilterUsesTheBallOfTheApproachAxis) {
  // The pitcher's 10.5 cm body is wider than the 0.10 m ball the hand grasps with the palm normal
  // along the approach but narrower than the 0.118 m it grasps with the gcp frame (heuristic 7).
  mg::PlanOptions o;
  o.object = "pitcher";
  o.resolution = 0.02;
  o.jobs = 1;
  mg::PlanResult palm, gcp;
  ASSERT_TRUE(mg::plan(o, &palm).ok());
  o.approach_axis = mg::ApproachConvention::kGraspCenterPoint;
  ASSERT_TRUE(mg::plan(o, &gcp).ok());
  EXPECT_EQ(palm.counts.generated, gcp.counts.generated);
  EXPECT_LT(gcp.counts.filtered_by_size, palm.counts.filtered_by_size);
  EXPECT_EQ(gcp.counts.candidates, gcp.counts.generated - gcp.counts.filtered_by_size);
}

TEST(Pipeline, ObjectAngleFloorDefaultsToARightAngleAndIsRecorded) {
  mg::PlanOptions o;
  EXPECT_DOUBLE_EQ(o.min_object_angle, M_PI / 2.0);
  o.object = "bread_box";
  o.resolution = 0.02;
  o.jobs = 1;
  mg::PlanResult right_angle, unfiltered;
  ASSERT_TRUE(mg::plan(o, &right_angle).ok());
  o.min_object_angle = 0.0;
  ASSERT_TRUE(mg::plan(o, &unfiltered).ok());
  // The vault's obtuse edges (normals 55 degrees apart) have balls below 90 degrees.
  EXPECT_LT(right_angle.counts.medial_points, unfiltered.counts.medial_points);
  EXPECT_DOUBLE_EQ(right_angle.params.at("min_object_angle_deg"), 90.0);
  EXPECT_DOUBLE_EQ(unfiltered.params.at("min_object_angle_deg"), 0.0);
}

/// Plans `object` with the default options, in which `flag` must be on, and again with it off.
std::pair<mg::PlanResult, mg::PlanResult> plan_with_and_without(const std::string& object,
                                                                std::optional<double> resolution,
                                                                bool mg::PlanOptions::*flag) {
  mg::PlanOptions o;
  EXPECT_TRUE(o.*flag) << "not on by default";
  o.object = object;
  o.resolution = resolution;
  o.jobs = 2;
  std::pair<mg::PlanResult, mg::PlanResult> results;
  EXPECT_TRUE(mg::plan(o, &results.first).ok());
  o.*flag = false;
  EXPECT_TRUE(mg::plan(o, &results.second).ok());
  return results;
}

TEST(Pipeline, NarrowObjectsRestAgainstTheThumbByDefaultAndItIsRecorded) {
  EXPECT_DOUBLE_EQ(mg::PlanOptions().thumb_clearance, 0.01);
  const auto [rested, kept] = plan_with_and_without("salt_can", 0.02, &mg::PlanOptions::rest_against_thumb);
  // The 6.6 cm can reaches 3.3 cm towards the thumb, less than the ARMAR-III thumb-side room less
  // the clearance (4.07 cm), and is wider than the 5 cm pinch width: its side targets move.
  ASSERT_EQ(rested.grasps.size(), kept.grasps.size());
  ASSERT_FALSE(kept.grasps.empty());
  std::size_t moved = 0;
  for (std::size_t i = 0; i < kept.grasps.size(); ++i) {
    moved += (rested.grasps[i].target - kept.grasps[i].target).norm() > 1e-3;
  }
  EXPECT_GT(moved, kept.grasps.size() / 2);
  EXPECT_DOUBLE_EQ(rested.params.at("rest_against_thumb"), 1.0);
  EXPECT_DOUBLE_EQ(kept.params.at("rest_against_thumb"), 0.0);
  EXPECT_DOUBLE_EQ(rested.params.at("thumb_clearance"), 0.01);
}

TEST(Pipeline, ThinSectionsArePinchedByDefaultAndItIsRecorded) {
  const auto [pinched, rested] = plan_with_and_without("prismatic_box", 0.02, &mg::PlanOptions::pinch_thin_objects);
  // The prism's horizontal star approaches meet sections under the ARMAR-III hand's 5 cm pinch
  // width; its tilted ones stay rested against the thumb.
  ASSERT_EQ(pinched.grasps.size(), rested.grasps.size());
  ASSERT_FALSE(rested.grasps.empty());
  std::size_t moved = 0, tilted_moved = 0;
  for (std::size_t i = 0; i < rested.grasps.size(); ++i) {
    const bool m = (pinched.grasps[i].target - rested.grasps[i].target).norm() > 1e-3;
    moved += m;
    tilted_moved += m && std::abs(rested.grasps[i].approach.z()) > std::sin(mg::kPinchMaxTilt);
  }
  EXPECT_GT(moved, 0u);
  EXPECT_EQ(tilted_moved, 0u);
  EXPECT_DOUBLE_EQ(pinched.params.at("pinch_thin_objects"), 1.0);
  EXPECT_DOUBLE_EQ(rested.params.at("pinch_thin_objects"), 0.0);
}

/// The salt can at rho = 2 cm without a table, on one, and on one with raising. Each is planned
/// when a test first asks for it (ctest runs every test in a process of its own).
class OnATable : public ::testing::Test {
 protected:
  static const mg::PlanResult& plan_on(bool table, double lift) {
    static std::map<std::pair<bool, double>, mg::PlanResult> plans;
    const auto key = std::make_pair(table, lift);
    auto it = plans.find(key);
    if (it == plans.end()) {
      mg::PlanOptions o;
      EXPECT_FALSE(o.support_obstacle) << "the paper's scene has no table";
      EXPECT_EQ(o.support_lift, 0.0) << "raising is opt-in";
      o.object = "salt_can";
      o.resolution = 0.02;
      o.jobs = 2;
      o.support_obstacle = table;
      o.support_lift = lift;
      it = plans.emplace(key, mg::PlanResult{}).first;
      EXPECT_TRUE(mg::plan(o, &it->second).ok());
    }
    return it->second;
  }
};

TEST_F(OnATable, NoGraspHoldsBelowItAndItIsRecorded) {
  const mg::PlanResult& plain = plan_on(false, 0.0);
  const mg::PlanResult& table = plan_on(true, 0.0);
  // The same candidates and targets, evaluated on the table: the side grasps low on the can start
  // under it and fail; no force-closure grasp reaches below it.
  ASSERT_EQ(plain.grasps.size(), table.grasps.size());
  std::size_t plain_below = 0, table_below = 0, table_fc = 0;
  for (std::size_t i = 0; i < table.grasps.size(); ++i) {
    EXPECT_EQ(table.grasps[i].target, plain.grasps[i].target) << "grasp " << i;
    plain_below += plain.grasps[i].touches_support;
    table_below += table.grasps[i].touches_support;
    table_fc += table.grasps[i].force_closure;
    EXPECT_FALSE(table.grasps[i].force_closure && table.grasps[i].touches_support) << "grasp " << i;
  }
  EXPECT_GT(plain_below, 0u);
  EXPECT_GT(table_below, 0u);
  EXPECT_GT(table_fc, 0u);
  EXPECT_DOUBLE_EQ(plain.params.at("support_obstacle"), 0.0);
  EXPECT_DOUBLE_EQ(table.params.at("support_obstacle"), 1.0);
  EXPECT_DOUBLE_EQ(table.params.at("support_lift"), 0.0);
}

TEST_F(OnATable, RaisedGraspsRecordTheRaisedTarget) {
  const mg::PlanResult& table = plan_on(true, 0.0);
  const mg::PlanResult& raised = plan_on(true, 0.005);
  ASSERT_EQ(table.grasps.size(), raised.grasps.size());
  std::size_t table_below = 0, raised_below = 0, raised_count = 0;
  for (std::size_t i = 0; i < raised.grasps.size(); ++i) {
    const Eigen::Vector3d rise = raised.grasps[i].target - table.grasps[i].target;
    EXPECT_EQ(rise.head<2>(), Eigen::Vector2d::Zero()) << "grasp " << i;
    EXPECT_GE(rise.z(), 0.0) << "grasp " << i;
    raised_count += rise.z() > 0.0;
    table_below += table.grasps[i].touches_support;
    raised_below += raised.grasps[i].touches_support;
  }
  EXPECT_GT(raised_count, 0u);
  EXPECT_LT(raised_below, table_below);
  EXPECT_DOUBLE_EQ(raised.params.at("support_lift"), 0.005);
}

TEST(Pipeline, GcpFramePinchesThinSectionsByItsOwnShift) {
  // With the gcp frame no target is rested against the thumb, so a pinched one lies exactly the
  // hand's gcp_pinch_shift (ARMAR-III: 4.5 cm, not the palm normal's 3 cm) across the approach
  // from its structure; the prism's horizontal star approaches meet sections under its 5.5 cm gcp
  // width.
  mg::HandModel hand;
  ASSERT_TRUE(mg::HandModel::load_builtin("armar3_right", &hand).ok());
  const double shift_expected = hand.description().gcp_pinch_shift;
  ASSERT_GT(shift_expected, 0.0);
  ASSERT_NE(shift_expected, hand.description().pinch_shift);
  mg::PlanOptions o;
  o.object = "prismatic_box";
  o.resolution = 0.02;
  o.jobs = 2;
  o.approach_axis = mg::ApproachConvention::kGraspCenterPoint;
  mg::PlanResult pinched, kept;
  ASSERT_TRUE(mg::plan(o, &pinched).ok());
  o.pinch_thin_objects = false;
  ASSERT_TRUE(mg::plan(o, &kept).ok());
  ASSERT_EQ(pinched.grasps.size(), kept.grasps.size());
  std::size_t moved = 0;
  for (std::size_t i = 0; i < kept.grasps.size(); ++i) {
    const Eigen::Vector3d shift = pinched.grasps[i].target - kept.grasps[i].target;
    if (shift.norm() < 1e-6) continue;
    ++moved;
    EXPECT_NEAR(shift.norm(), shift_expected, 1e-9) << i;
    EXPECT_NEAR(shift.dot(kept.grasps[i].approach.normalized()), 0.0, 1e-9) << i;
  }
  EXPECT_GT(moved, 0u);
}

TEST(Pipeline, ThumbSideIsChosenByDefaultAndItIsRecorded) {
  const auto [chosen, both] = plan_with_and_without("cup", 0.02, &mg::PlanOptions::choose_thumb_side);
  // The cup's handle takes one roll of the side grasps from most azimuths: fewer candidates,
  // counted as filtered by heuristic 7.
  EXPECT_LT(chosen.grasps.size(), both.grasps.size());
  EXPECT_EQ(chosen.counts.generated, both.counts.generated);
  EXPECT_EQ(chosen.counts.filtered_by_size - both.counts.filtered_by_size,
            static_cast<std::int64_t>(both.grasps.size() - chosen.grasps.size()));
  EXPECT_DOUBLE_EQ(chosen.params.at("choose_thumb_side"), 1.0);
  EXPECT_DOUBLE_EQ(both.params.at("choose_thumb_side"), 0.0);
}

TEST(Pipeline, StarSymmetryIsJudgedOverAdjacentPlanesByDefaultAndItIsRecorded) {
  const auto [averaged, per_plane] =
      plan_with_and_without("prismatic_box", std::nullopt, &mg::PlanOptions::star_symmetry_over_adjacent_planes);
  // Judged plane by plane, several of the equilateral prism's star planes look symmetric about
  // one spike alone and get two approaches instead of one per spike.
  EXPECT_GT(averaged.grasps.size(), per_plane.grasps.size());
  EXPECT_DOUBLE_EQ(averaged.params.at("star_symmetry_over_adjacent_planes"), 1.0);
  EXPECT_DOUBLE_EQ(per_plane.params.at("star_symmetry_over_adjacent_planes"), 0.0);
}

TEST(Pipeline, EndFacesAreLimitedByDefaultAndItIsRecorded) {
  const auto [limited, ball] = plan_with_and_without("salt_can", 0.02, &mg::PlanOptions::end_face_limit);
  // With the palm normal the ARMAR-III hand closes on no end face: the salt can's top and bottom
  // grasps along its axis go, counted as filtered by heuristic 7; its side grasps stay.
  std::size_t top_bottom = 0;
  for (const auto& g : ball.grasps) top_bottom += g.heuristic == "top_bottom";
  ASSERT_GT(top_bottom, 0u);
  EXPECT_EQ(limited.grasps.size() + top_bottom, ball.grasps.size());
  for (const auto& g : limited.grasps) EXPECT_NE(g.heuristic, "top_bottom");
  EXPECT_EQ(limited.counts.filtered_by_size - ball.counts.filtered_by_size,
            static_cast<std::int64_t>(top_bottom));
  EXPECT_DOUBLE_EQ(limited.params.at("end_face_limit"), 1.0);
  EXPECT_DOUBLE_EQ(ball.params.at("end_face_limit"), 0.0);
}

TEST(Pipeline, UprightObjectsGetNoLongAxisSlicing) {
  const auto [with, without] = plan_with_and_without("salt_can", 0.02, &mg::PlanOptions::long_axis_slicing);
  ASSERT_FALSE(with.grasps.empty());
  ASSERT_EQ(with.grasps.size(), without.grasps.size());
  for (std::size_t i = 0; i < with.grasps.size(); ++i) {
    EXPECT_TRUE(with.grasps[i].approach.isApprox(without.grasps[i].approach));
    EXPECT_EQ(with.grasps[i].force_closure, without.grasps[i].force_closure);
  }
  EXPECT_DOUBLE_EQ(with.params.at("long_axis_slicing"), 1.0);
  EXPECT_DOUBLE_EQ(without.params.at("long_axis_slicing"), 0.0);
}

TEST(Pipeline, UprightObjectsGetNoFlatTopGrasps) {
  const auto [with, without] = plan_with_and_without("salt_can", 0.02, &mg::PlanOptions::flat_top_grasps);
  ASSERT_FALSE(with.grasps.empty());
  ASSERT_EQ(with.grasps.size(), without.grasps.size());
  for (std::size_t i = 0; i < with.grasps.size(); ++i) {
    EXPECT_TRUE(with.grasps[i].approach.isApprox(without.grasps[i].approach));
    EXPECT_EQ(with.grasps[i].force_closure, without.grasps[i].force_closure);
  }
  EXPECT_DOUBLE_EQ(with.params.at("flat_top_grasps"), 1.0);
  EXPECT_DOUBLE_EQ(without.params.at("flat_top_grasps"), 0.0);
}

TEST(Pipeline, AFlatBoxIsAlsoGraspedFromAbove) {
  // A box 0.16 x 0.05 x 0.02 lying flat (a remote): its medial axis is a sheet parallel to the
  // support, and by default it is also grasped from above, the fingers across its width.
  test_support::ScratchDir dir("pipeline_flat");
  const std::string path = (dir.path() / "flat_box.obj").string();
  {
    std::ofstream out(path);
    for (int k = 0; k < 8; ++k) {
      out << "v " << ((k & 1) ? 0.08 : -0.08) << ' ' << ((k & 2) ? 0.025 : -0.025) << ' ' << ((k & 4) ? 0.02 : 0.0)
          << '\n';
    }
    out << "f 1 3 4\nf 1 4 2\nf 5 6 8\nf 5 8 7\nf 1 2 6\nf 1 6 5\nf 3 7 8\nf 3 8 4\nf 1 5 7\nf 1 7 3\n"
           "f 2 4 8\nf 2 8 6\n";
  }
  mg::PlanOptions o;
  o.object = path;
  o.jobs = 2;
  mg::PlanResult with, without;
  ASSERT_TRUE(mg::plan(o, &with).ok());
  o.flat_top_grasps = false;
  const mg::Status s = mg::plan(o, &without);
  const auto from_above = [](const mg::PlanResult& r) {
    std::size_t n = 0;
    for (const auto& g : r.grasps) n += g.heuristic == "top_bottom" && g.approach.z() < -0.999;
    return n;
  };
  EXPECT_GT(from_above(with), 0u);
  EXPECT_EQ(from_above(without), 0u) << s.to_string();
}

TEST(Pipeline, ALyingCanIsAlsoGraspedRoundItsLongAxis) {
  // The salt can's mesh read with x up: it lies on its side. Slicing parallel to the support
  // alone, no circle or symmetry-axis grasp approaches from above; sliced along its long axis
  // as well, heuristic 3 grasps round it, from above too.
  test_support::ScratchDir dir("pipeline_lying");
  const mg::TriangleMesh& mesh = mg::paper_object("salt_can").mesh;
  const std::string path = (dir.path() / "salt_can_lying.obj").string();
  {
    std::ofstream out(path);
    for (const auto& v : mesh.vertices) out << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    for (const auto& f : mesh.faces) out << "f " << f[0] + 1 << ' ' << f[1] + 1 << ' ' << f[2] + 1 << '\n';
  }
  mg::PlanOptions o;
  o.object = path;
  o.up = "x";
  o.resolution = 0.02;
  o.jobs = 2;
  mg::PlanResult with, without;
  ASSERT_TRUE(mg::plan(o, &with).ok());
  o.long_axis_slicing = false;
  ASSERT_TRUE(mg::plan(o, &without).ok());
  const auto round_from_above = [](const mg::PlanResult& r) {
    std::size_t n = 0;
    for (const auto& g : r.grasps) {
      n += (g.heuristic == "symmetry_axis" || g.heuristic == "circle") && g.approach.z() < -0.9;
    }
    return n;
  };
  EXPECT_EQ(round_from_above(without), 0u);
  EXPECT_GT(round_from_above(with), 0u);
  EXPECT_GT(with.grasps.size(), without.grasps.size());
  EXPECT_GT(with.counts.force_closure, without.counts.force_closure);
}

TEST(Pipeline, ProgressReportsEveryStageInOrder) {
  mg::PlanOptions o;
  o.object = "salt_can";
  o.resolution = mg::full_or_sanitized(0.02, 0.03);
  std::vector<std::string> stages;
  std::size_t last_done = 0, total = 0;
  mg::PlanResult r;
  ASSERT_TRUE(mg::plan(o, &r, [&](const mg::ProgressEvent& e) {
                if (stages.empty() || stages.back() != e.stage) stages.push_back(e.stage);
                if (e.stage == "evaluation") {
                  last_done = e.done;
                  total = e.total;
                }
              }).ok());
  const std::vector<std::string> expected = {"load", "sampling", "medial_axis", "slices", "candidates", "evaluation"};
  ASSERT_GE(stages.size(), expected.size());
  EXPECT_TRUE(std::equal(expected.begin(), expected.end(), stages.begin()));
  EXPECT_EQ(total, r.grasps.size());
  EXPECT_EQ(last_done, total);
}

TEST(Pipeline, CancellationAndTimeBudgetReturnPartialResults) {
  mg::PlanOptions o;
  o.object = "salt_can";
  mg::CancellationToken cancel;
  cancel.cancel();
  mg::PlanResult r;
  EXPECT_EQ(mg::plan(o, &r, {}, &cancel).code(), mg::StatusCode::kCancelled);
  EXPECT_EQ(r.status, mg::StatusCode::kCancelled);
  EXPECT_TRUE(r.grasps.empty());

  o.planner = mg::PlannerKind::kSurfaceNormal;
  // Long enough for the candidates (the load and the ray casting), far too short for evaluating
  // the baseline's 7808 of them; 2 s under the sanitizers, where a loaded machine took the 0.3 s
  // before the candidates existed.
  o.time_budget_s = mg::full_or_sanitized(0.3, 2.0);
  o.jobs = 2;
  const mg::Status s = mg::plan(o, &r);
  EXPECT_EQ(s.code(), mg::StatusCode::kTimeout) << s.message();
  EXPECT_LT(r.counts.evaluated, r.counts.candidates);
  EXPECT_EQ(static_cast<std::size_t>(r.counts.evaluated), r.grasps.size());
  for (std::size_t i = 0; i < r.grasps.size(); ++i) EXPECT_EQ(r.grasps[i].id, static_cast<std::int64_t>(i));
  mg::PlanResult back;
  EXPECT_TRUE(mg::result_from_json(mg::result_to_json(r), "partial", &back).ok());
}

TEST(Pipeline, BadOptionsNameTheOption) {
  struct Case {
    std::function<void(mg::PlanOptions*)> set;
    const char* option;
  };
  const std::vector<Case> cases = {
      {[](mg::PlanOptions* o) { o->resolution = -0.01; }, "--resolution"},
      {[](mg::PlanOptions* o) { o->friction = -1; }, "--friction"},
      {[](mg::PlanOptions* o) { o->d_cut = 0.0; }, "--d-cut"},
      {[](mg::PlanOptions* o) { o->jobs = -2; }, "--jobs"},
      {[](mg::PlanOptions* o) { o->up = "q"; }, "--up"},
      {[](mg::PlanOptions* o) { o->d_back = {0.0, -0.1}; }, "--d-back"},
      {[](mg::PlanOptions* o) { o->unit_scale = 0.0; }, "--units"},
      {[](mg::PlanOptions* o) { o->map_smoothing = -1; }, "--map-smoothing"},
      {[](mg::PlanOptions* o) { o->min_object_angle = 4.0; }, "--min-object-angle"},
      {[](mg::PlanOptions* o) { o->min_object_angle = std::nan(""); }, "--min-object-angle"},
      {[](mg::PlanOptions* o) { o->thumb_clearance = -0.01; }, "--thumb-clearance"},
      {[](mg::PlanOptions* o) { o->thumb_clearance = std::nan(""); }, "--thumb-clearance"},
      {[](mg::PlanOptions* o) { o->support_lift = -0.001; }, "--table-lift"},
      {[](mg::PlanOptions* o) { o->support_lift = std::nan(""); }, "--table-lift"},
  };
  for (const Case& c : cases) {
    mg::PlanOptions o;
    o.object = "salt_can";
    c.set(&o);
    mg::PlanResult r;
    const mg::Status s = mg::plan(o, &r);
    EXPECT_EQ(s.code(), mg::StatusCode::kInvalidInput) << c.option;
    EXPECT_NE(s.message().find(c.option), std::string::npos) << s.message();
  }
  mg::PlanOptions o;
  o.object = "/no/such/mesh.obj";
  mg::PlanResult r;
  const mg::Status s = mg::plan(o, &r);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("/no/such/mesh.obj"), std::string::npos) << s.message();
}

TEST(VoxelMesh, BoundaryOfTwoVoxelsIsAClosedBox) {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::vector<std::size_t>> polygons;
  mg::detail::voxel_boundary_soup({{0.005, 0.005, 0.005}, {0.015, 0.005, 0.005}}, 0.01, &points, &polygons);
  EXPECT_EQ(points.size(), 12u);    // 2 x 1 x 1 voxels: 3 x 2 x 2 corners
  EXPECT_EQ(polygons.size(), 20u);  // 10 outer faces, 2 triangles each
  mg::TriangleMesh mesh;
  mg::MeshReport report;
  mg::LoadOptions lo;
  lo.place_on_support_plane = false;
  ASSERT_TRUE(mg::mesh_from_soup(points, polygons, lo, "voxels", &mesh, &report).ok());
  EXPECT_TRUE(report.closed);
  EXPECT_NEAR(report.signed_volume, 2e-6, 1e-12);  // outward winding
}

/// Boundary of the 5 mm voxels whose centres lie inside a 5 cm sphere at the origin.
void voxel_sphere(std::vector<Eigen::Vector3d>* points, std::vector<std::vector<std::size_t>>* polygons) {
  const double voxel = 0.005, r = 0.05;
  std::vector<Eigen::Vector3d> centers;
  for (int i = -12; i < 12; ++i) {
    for (int j = -12; j < 12; ++j) {
      for (int k = -12; k < 12; ++k) {
        const Eigen::Vector3d c = voxel * (Eigen::Vector3d(i, j, k) + Eigen::Vector3d::Constant(0.5));
        if (c.norm() < r) centers.push_back(c);
      }
    }
  }
  mg::detail::voxel_boundary_soup(centers, voxel, points, polygons);
}

/// Mean angle [deg] between the face normals and the sphere's radial direction at the face centre.
double mean_normal_error_deg(const std::vector<Eigen::Vector3d>& p, const std::vector<std::vector<std::size_t>>& f) {
  double sum = 0.0;
  for (const auto& t : f) {
    const Eigen::Vector3d n = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]).normalized();
    const Eigen::Vector3d c = (p[t[0]] + p[t[1]] + p[t[2]]) / 3.0;
    sum += std::acos(std::clamp(n.dot(c.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
  }
  return sum / static_cast<double>(f.size());
}

double rms_radius_error(const std::vector<Eigen::Vector3d>& p, double r) {
  double sum = 0.0;
  for (const auto& v : p) sum += (v.norm() - r) * (v.norm() - r);
  return std::sqrt(sum / static_cast<double>(p.size()));
}

TEST(VoxelMesh, TaubinSmoothingTurnsTheStaircaseNormalsTowardsTheSurfaces) {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::vector<std::size_t>> polygons;
  voxel_sphere(&points, &polygons);
  const double before = mean_normal_error_deg(points, polygons);
  const double radius_before = rms_radius_error(points, 0.05);
  mg::detail::taubin_smooth(polygons, mg::kDefaultMapSmoothing, &points);
  const double after = mean_normal_error_deg(points, polygons);
  std::printf("mean normal error %.1f -> %.1f deg, RMS radius error %.2f -> %.2f mm\n", before, after,
              1e3 * radius_before, 1e3 * rms_radius_error(points, 0.05));
  // Measured 2026-12-22: 45.0 -> 8.4 degrees; RMS radius error 2.20 -> 0.62 mm.
  EXPECT_GT(before, 30.0);
  EXPECT_LT(after, 15.0);
  // Taubin's mu step undoes the shrinking: the surface moves closer to the sphere, not inwards.
  EXPECT_LT(rms_radius_error(points, 0.05), 0.5 * radius_before);
}

TEST(VoxelMesh, TaubinSmoothingZeroPassesAndBadInput) {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::vector<std::size_t>> polygons;
  voxel_sphere(&points, &polygons);
  const std::vector<Eigen::Vector3d> original = points;
  mg::detail::taubin_smooth(polygons, 0, &points);
  EXPECT_EQ(points, original);
  EXPECT_THROW(mg::detail::taubin_smooth(polygons, -1, &points), std::invalid_argument);
  EXPECT_THROW(mg::detail::taubin_smooth({{0, 1, points.size()}}, 1, &points), std::invalid_argument);
}

TEST(Pipeline, PlansOnAnOctoMap) {
  const fs::path dir = fs::temp_directory_path() / ("mg_pipeline_octo_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  mg::DepthScanOptions scan;
  scan.num_views = 8;
  scan.fill_interior = true;
  const mg::OccupancyMap map = mg::simulate_depth_scan(mg::paper_object("salt_can").mesh, scan);
  const std::string path = (dir / "salt_can.bt").string();
  ASSERT_TRUE(map.save(path).ok());
  mg::PlanOptions o;
  o.object = path;
  if (mg::kAddressSanitized) o.resolution = 0.02;  // the paper's 1 cm takes minutes there
  mg::PlanResult r;
  const mg::Status s = mg::plan(o, &r);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(r.object.name, "salt_can");
  EXPECT_GT(r.counts.samples, 100);
  EXPECT_GT(r.counts.force_closure, 0);
  fs::remove_all(dir);
}

TEST(Pipeline, PlansOnADepthScanAndEvaluatesOnTheModel) {
  mg::PlanOptions o;
  o.object = "salt_can";
  o.resolution = mg::full_or_sanitized(0.02, 0.03);
  mg::PlanResult on_model, on_scan;
  ASSERT_TRUE(mg::plan(o, &on_model).ok());
  o.depth_views = 6;
  std::vector<std::string> stages;
  const mg::Status s = mg::plan(o, &on_scan, [&](const mg::ProgressEvent& e) {
    if (stages.empty() || stages.back() != e.stage) stages.push_back(e.stage);
  });
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_GE(stages.size(), 2u);
  EXPECT_EQ(stages[1], "scan");
  bool warned = false;
  for (const auto& w : on_scan.object.warnings) warned = warned || w.find("depth scan from 6 view") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_EQ(on_scan.params.at("depth_views"), 6.0);
  // The planner saw voxels; the grasps were tested on the model (its triangles, mass and radius).
  EXPECT_NE(on_scan.counts.samples, on_model.counts.samples);
  EXPECT_EQ(on_scan.object.triangles, on_model.object.triangles);
  EXPECT_NEAR(on_scan.object.max_radius, on_model.object.max_radius, 1e-12);
  EXPECT_LT((on_scan.object.center_of_mass - on_model.object.center_of_mass).norm(), 1e-12);
  EXPECT_GT(on_scan.counts.evaluated, 0);
  EXPECT_GT(on_scan.counts.force_closure, 0);
}

TEST(Pipeline, DepthViewsOfAnOctoMapAreRefused) {
  const fs::path dir = fs::temp_directory_path() / ("mg_pipeline_views_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  mg::DepthScanOptions scan;
  scan.num_views = 2;
  const std::string path = (dir / "box.bt").string();
  ASSERT_TRUE(mg::simulate_depth_scan(mg::paper_object("prismatic_box").mesh, scan).save(path).ok());
  mg::PlanOptions o;
  o.object = path;
  o.depth_views = 3;
  mg::PlanResult r;
  const mg::Status s = mg::plan(o, &r);
  EXPECT_EQ(s.code(), mg::StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("--views"), std::string::npos) << s.message();
  o.object = "prismatic_box";
  o.depth_voxel = 0.0;
  EXPECT_EQ(mg::plan(o, &r).code(), mg::StatusCode::kInvalidInput);
  fs::remove_all(dir);
}

}  // namespace
