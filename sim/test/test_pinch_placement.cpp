// The ARMAR-III hand's pinch figures, one pair per approach convention (companion file:
// pinch_width and pinch_shift with the palm normal, gcp_pinch_width and gcp_pinch_shift with the
// grasp centre point frame), measured with the project's own simulation (issue 10: heuristic 7's
// placement of thin objects, CandidateGeneratorOptions::pinch_thin_objects). Cylinders 0.20 m
// long, 0.020 to 0.070 m across in 5 mm steps, sections of 5 mm edges like the objects' meshes,
// grasped from the side as heuristics 3 and 4 do: Pd = -x at half height, the wrapping roll
// (fingers round the section, roll +-pi/2), d_back 0 and 0.025 m, the default (parallel)
// preshape. Two placements of the target:
// - rested: as heuristic 7 leaves a section deeper than pinch_width; with the palm normal its
//   thumb-side surface 1 cm from the thumb's pad (CandidateGeneratorOptions' default
//   thumb_clearance), with the gcp frame on the axis (no thumb room is published for it);
// - pinched: moved pinch_shift across the approach towards the fingertips from the line the
//   hand's point travels on (Pt -= pinch_shift finger_direction(Pd, Pr), as heuristic 7 does).
// pinch_width is the smallest diameter from which all four rested grasps close, on every diameter
// up to 0.070 m; below it the pinched ones must close. A cylinder's diameter is its depth along
// the approach, the figure heuristic 7 compares.
//
// Measured 2026-12-25 (the tables are printed). Palm normal: rested, all four close from 0.050 m
// (0.045 m: 2 of 4; 0.020-0.040 m: none): the thumb's joint sits 4 cm in front of the palm, and on
// a thinner section the curled index and middle fingertips meet the thumb in front of the object.
// Pinched 0.03 m, all four close from 0.030 m (0.020 and 0.025 m: 2 of 4): the object lies on the
// straight distal links and the thumb presses it against them. Gcp frame: on the axis, all four
// close from 0.055 m (0.050 m: 2 of 4, none below); pinched 0.045 m, all four from 0.025 m to
// 0.050 m (0.020 m: 2 of 4). Other shifts with the gcp frame, all four closing: 0.030 m from
// 0.045 m; 0.035 m from 0.040 m; 0.040 m from 0.030 m; 0.050 m 2 of 4 at 0.030 and 0.050 m, the
// chord the thumb and fingers squeeze lying nearer the cone's edge. Kinematic force closure only:
// the dynamic hold test (`dynamic_hold_bench cylinder_radius=0.02 target_shift=-0.03 duration=0.3
// stop=0`) turns a palm-normal pinch on a 0.04 m cylinder 10-37 degrees in the hand and it slips
// in 5 of the 6 gravity directions; with three times the actuator torque (`torque=3`) it still
// turns 10-14 degrees, in all six: the planar thumb pushes the object along the finger pads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "medial_grasp/sim/grasp_executor.hpp"
#include "placement_sweep.hpp"
#include "test_shapes.hpp"

namespace medial_grasp {
namespace {

const std::string kModels = MEDIAL_GRASP_MODELS_SOURCE_DIR;

/// Length of the test cylinders [m]: the fingers' row (0.093 m) fits well inside it.
constexpr double kLength = 0.20;
/// Longest edge of the test cylinders' sections [m]: 5 mm, as the paper objects' and the held-out
/// shapes' meshes. The pinches close on chords off the axis, near the friction cone's edge, and a
/// finer mesh (96 sides) closes some that the objects' facets do not (gcp frame: a 0.05 m cylinder
/// pinched 0.05 m along the fingers closes 4 of 4 with 96 sides, 2 of 4 with 32).
constexpr double kEdge = 0.005;
/// Widest diameter swept [m].
constexpr double kWidest = 0.070;

/// Diameters swept [m]: 0.020 to kWidest in 5 mm steps.
std::vector<double> diameters() { return test::diameter_sweep(20, 70, 5); }

using test::Placement;

/// Number of the four side grasps (roll +-pi/2, d_back 0 and 0.025 m) on a cylinder of `diameter`
/// that are force closure with the hand moved by `convention` and the target placed as `placement`
/// says (rested: against the thumb with the palm normal, on the axis with the gcp frame, whose
/// thumb room is 0).
int closing_grasps(const HandModel& hand, ApproachConvention convention, double diameter, Placement placement) {
  const int segments = static_cast<int>(std::ceil(M_PI * diameter / kEdge));
  const TriangleMesh mesh = test::cylinder_mesh(0.5 * diameter, kLength, 0.0, segments);
  const GraspObject object(mesh, Eigen::Vector3d(0, 0, 0.5 * kLength), std::hypot(0.5 * diameter, 0.5 * kLength),
                           "cylinder");
  ExecutorOptions options;
  options.convention = convention;
  GraspExecutor executor(hand, object, options);
  const HandSpec spec = hand.description().to_hand_spec(convention);
  int closing = 0;
  for (double roll : {M_PI / 2, -M_PI / 2}) {
    for (double d_back : {0.0, 0.025}) {
      GraspCandidate c;
      c.approach_O = Eigen::Vector3d(-1, 0, 0);
      c.roll = roll;
      c.target_O = Eigen::Vector3d(0, 0, 0.5 * kLength);
      // The finger direction across the approach, as heuristic 7 moves targets
      // (medial's finger_direction(Pd, Pr)): with the gcp frame the fingers themselves lean
      // 45 degrees into the approach, and a move along it changes nothing.
      Eigen::Vector3d finger = executor.hand_orientation(c.approach_O, roll) * hand.description().finger_direction_H;
      finger = (finger - finger.dot(c.approach_O) * c.approach_O).normalized();
      if (placement == Placement::kRested) {
        const double shift = spec.thumb_side_room - test::kThumbClearance - 0.5 * diameter;
        if (shift > 0.0) c.target_O += shift * finger;
      } else {
        c.target_O -= spec.pinch_shift * finger;
      }
      c.preshape = spec.default_preshape;
      c.d_back = d_back;
      if (executor.execute(c).quality.force_closure) ++closing;
    }
  }
  return closing;
}

class PinchPlacement : public test::PlacementSweepTest {
 protected:
  void SetUp() override {
    ASSERT_NO_FATAL_FAILURE(load_hand());
    char title[160];
    std::snprintf(title, sizeof title, "%s: diameter / closing grasps of 4: rested, pinched %.3f m towards the fingertips",
                  convention_name(), spec_.pinch_shift);
    sweep(title, diameters(), closing_grasps);
  }
};

INSTANTIATE_TEST_SUITE_P(BothConventions, PinchPlacement,
                         ::testing::Values(ApproachConvention::kPalmNormal, ApproachConvention::kGraspCenterPoint));

TEST_P(PinchPlacement, RestedSideGraspsCloseFromThePinchWidth) {
  // The smallest diameter from which every rested grasp closes, on every diameter up to kWidest.
  const std::vector<double> d = diameters();
  double from = -1.0;
  for (std::size_t i = d.size(); i-- > 0;) {
    if (rested_[i] < 4) break;
    from = d[i];
  }
  ASSERT_GT(from, 0.0) << "no rested grasp closes on the widest cylinder";
  EXPECT_NEAR(from, spec_.pinch_width, 1e-9);
  EXPECT_LT(from, kWidest) << "the sweep must reach past the figure";
}

TEST_P(PinchPlacement, PinchedSideGraspsCloseBelowThePinchWidth) {
  const std::vector<double> d = diameters();
  const double width = spec_.pinch_width;
  int thin = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d[i] >= width - 1e-9) continue;
    ++thin;
    // Measured lower ends: 0.030 m with the palm normal, 0.025 m with the gcp frame (below them
    // the pads pinch a section thinner than the distal links' 0.017 m bulk).
    const double lowest = GetParam() == ApproachConvention::kPalmNormal ? 0.030 : 0.025;
    if (d[i] >= lowest - 1e-9) {
      EXPECT_EQ(pinched_[i], 4) << d[i];
      EXPECT_GT(pinched_[i], rested_[i]) << d[i];
    }
  }
  EXPECT_GE(thin, 5);
}

TEST(PinchFigures, PublishedPerConvention) {
  HandModel hand_;
  ASSERT_TRUE(HandModel::load(kModels + "/armar3_hand.hand.json", &hand_).ok());
  const HandSpec palm = hand_.description().to_hand_spec(ApproachConvention::kPalmNormal);
  const HandSpec gcp = hand_.description().to_hand_spec(ApproachConvention::kGraspCenterPoint);
  EXPECT_EQ(palm.pinch_width, hand_.description().pinch_width);
  EXPECT_EQ(palm.pinch_shift, hand_.description().pinch_shift);
  EXPECT_EQ(gcp.pinch_width, hand_.description().gcp_pinch_width);
  EXPECT_EQ(gcp.pinch_shift, hand_.description().gcp_pinch_shift);
  EXPECT_GT(gcp.pinch_width, 0.0);
  EXPECT_NE(gcp.pinch_shift, palm.pinch_shift);
  HandModel left;
  const Status s = HandModel::load(kModels + "/armar3_hand_left.hand.json", &left);
  ASSERT_TRUE(s.ok()) << s.to_string();
  EXPECT_EQ(left.spec().pinch_width, palm.pinch_width);
  EXPECT_EQ(left.spec().pinch_shift, palm.pinch_shift);
  EXPECT_EQ(left.description().gcp_pinch_width, gcp.pinch_width);
  EXPECT_EQ(left.description().gcp_pinch_shift, gcp.pinch_shift);
}

}  // namespace
}  // namespace medial_grasp
