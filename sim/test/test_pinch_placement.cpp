// The ARMAR-III hand's pinch figures (companion file: pinch_width, pinch_shift), measured with the
// project's own simulation (issue 10: heuristic 7's placement of thin objects,
// CandidateGeneratorOptions::pinch_thin_objects). Cylinders 0.20 m long, 0.020 to 0.070 m across
// in 5 mm steps, grasped from the side as heuristics 3 and 4 do: palm normal along Pd = -x at half
// height, the wrapping roll (fingers round the section, roll +-pi/2), d_back 0 and 0.025 m, the
// default (parallel) preshape. Two placements of the target:
// - rested: moved as heuristic 7 rests an object narrower than the thumb's room, its thumb-side
//   surface 1 cm from the thumb's pad (CandidateGeneratorOptions' default thumb_clearance);
// - pinched: the palm centre's line moved pinch_shift towards the wrist, so that the object lies
//   that far towards the fingertips from it.
// pinch_width is the smallest diameter from which all four rested grasps close, on every diameter
// up to 0.070 m; below it the pinched ones must close. A cylinder's diameter is its depth along
// the approach, the figure heuristic 7 compares.
//
// Measured 2026-12-25 (the table is printed): rested, all four close from 0.050 m (0.045 m: 2 of
// 4; 0.020-0.040 m: none): the thumb's joint sits 4 cm in front of the palm, and on a thinner
// section the curled index and middle fingertips meet the thumb in front of the object. Pinched
// 0.03 m along the fingers, all four close from 0.025 m (0.020 m: 2 of 4): the object lies on the straight distal
// links and the thumb presses it against them. Kinematic force closure only: the dynamic hold
// test (`dynamic_hold_bench cylinder_radius=0.02 target_shift=-0.03 duration=0.3 stop=0`) turns
// such a pinch on a 0.04 m cylinder 10-37 degrees in the hand and it slips in 5 of the 6 gravity
// directions; with three times the actuator torque (`torque=3`) it still turns 10-14 degrees, in
// all six: the planar thumb pushes the object along the finger pads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "medial_grasp/sim/grasp_executor.hpp"
#include "test_shapes.hpp"

namespace medial_grasp {
namespace {

const std::string kModels = MEDIAL_GRASP_MODELS_SOURCE_DIR;

/// Length of the test cylinders [m]: the fingers' row (0.093 m) fits well inside it.
constexpr double kLength = 0.20;
/// Gap between the thumb's pad and a rested object [m] (CandidateGeneratorOptions::thumb_clearance).
constexpr double kThumbClearance = 0.01;
/// Widest diameter swept [m].
constexpr double kWidest = 0.070;

/// Diameters swept [m]: 0.020 to kWidest in 5 mm steps.
std::vector<double> diameters() { return test::diameter_sweep(20, 70, 5); }

enum class Placement { kRested, kPinched };

/// Number of the four side grasps (roll +-pi/2, d_back 0 and 0.025 m) on a cylinder of `diameter`
/// that are force closure with the target placed as `placement` says.
int closing_grasps(const HandModel& hand, double diameter, Placement placement) {
  const TriangleMesh mesh = test::cylinder_mesh(0.5 * diameter, kLength, 0.0, 96);
  const GraspObject object(mesh, Eigen::Vector3d(0, 0, 0.5 * kLength), std::hypot(0.5 * diameter, 0.5 * kLength),
                           "cylinder");
  GraspExecutor executor(hand, object, ExecutorOptions{});
  const HandSpec spec = hand.spec();
  int closing = 0;
  for (double roll : {M_PI / 2, -M_PI / 2}) {
    for (double d_back : {0.0, 0.025}) {
      GraspCandidate c;
      c.approach_O = Eigen::Vector3d(-1, 0, 0);
      c.roll = roll;
      c.target_O = Eigen::Vector3d(0, 0, 0.5 * kLength);
      const Eigen::Vector3d finger =
          executor.hand_orientation(c.approach_O, roll) * hand.description().finger_direction_H;
      if (placement == Placement::kRested) {
        const double shift = spec.thumb_side_room - kThumbClearance - 0.5 * diameter;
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

class PinchPlacement : public ::testing::Test {
 protected:
  void SetUp() override {
    const Status s = HandModel::load(kModels + "/armar3_hand.hand.json", &hand_);
    ASSERT_TRUE(s.ok()) << s.to_string();
    std::printf("diameter / closing grasps of 4: rested against the thumb, pinched %.3f m along the fingers\n",
                hand_.spec().pinch_shift);
    for (double d : diameters()) {
      rested_.push_back(closing_grasps(hand_, d, Placement::kRested));
      pinched_.push_back(closing_grasps(hand_, d, Placement::kPinched));
      std::printf("  %.3f  %d  %d\n", d, rested_.back(), pinched_.back());
    }
  }
  HandModel hand_;
  std::vector<int> rested_, pinched_;
};

TEST_F(PinchPlacement, RestedSideGraspsCloseFromThePinchWidth) {
  // The smallest diameter from which every rested grasp closes, on every diameter up to kWidest.
  const std::vector<double> d = diameters();
  double from = -1.0;
  for (std::size_t i = d.size(); i-- > 0;) {
    if (rested_[i] < 4) break;
    from = d[i];
  }
  ASSERT_GT(from, 0.0) << "no rested grasp closes on the widest cylinder";
  EXPECT_NEAR(from, hand_.spec().pinch_width, 1e-9);
  EXPECT_LT(from, kWidest) << "the sweep must reach past the figure";
}

TEST_F(PinchPlacement, PinchedSideGraspsCloseBelowThePinchWidth) {
  const std::vector<double> d = diameters();
  const double width = hand_.spec().pinch_width;
  int thin = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d[i] >= width - 1e-9) continue;
    ++thin;
    // Below 0.025 m the pads pinch a section thinner than the distal links' 0.017 m bulk.
    if (d[i] >= 0.025 - 1e-9) {
      EXPECT_EQ(pinched_[i], 4) << d[i];
      EXPECT_GT(pinched_[i], rested_[i]) << d[i];
    }
  }
  EXPECT_GE(thin, 5);
}

TEST(PinchFigures, PublishedWithThePalmNormalOnly) {
  HandModel hand_;
  ASSERT_TRUE(HandModel::load(kModels + "/armar3_hand.hand.json", &hand_).ok());
  const HandSpec palm = hand_.description().to_hand_spec(ApproachConvention::kPalmNormal);
  const HandSpec gcp = hand_.description().to_hand_spec(ApproachConvention::kGraspCenterPoint);
  EXPECT_GT(palm.pinch_width, 0.0);
  EXPECT_GT(palm.pinch_shift, 0.0);
  EXPECT_EQ(gcp.pinch_width, 0.0);
  EXPECT_EQ(gcp.pinch_shift, 0.0);
  HandModel left;
  const Status s = HandModel::load(kModels + "/armar3_hand_left.hand.json", &left);
  ASSERT_TRUE(s.ok()) << s.to_string();
  EXPECT_EQ(left.spec().pinch_width, palm.pinch_width);
  EXPECT_EQ(left.spec().pinch_shift, palm.pinch_shift);
}

}  // namespace
}  // namespace medial_grasp
