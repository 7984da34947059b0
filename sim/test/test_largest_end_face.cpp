// The ARMAR-III hand's largest graspable end face, measured with the project's own simulation
// (issue 10: heuristic 7 compares the top and bottom grasps along an object's axis, §II-D.6, with
// what the hand can grasp that way, not with the largest enclosed ball). Cylinders 0.20 m long,
// longer than the thumb's 0.135 m reach, 0.020 to 0.160 m across in 5 mm steps, approached along
// the axis onto the top face as heuristic 6 places them: the palm centre on the axis (the gcp
// frame's point with ApproachConvention::kGraspCenterPoint), and with the palm normal also where
// heuristic 7 rests a narrow object 1 cm from the thumb's pad (CandidateGeneratorOptions'
// default thumb_clearance). 8 rolls k pi/4 and d_back 0 and 0.025 m per diameter. A diameter is
// graspable when one of those grasps is force closure; the companion figure is the largest such
// diameter, 0 when there is none.
//
// Measured 2026-12-24 (the tables are printed): with the palm normal no grasp closes at any
// diameter, in either preshape, centred or rested, but 2 of the 16 rested parallel grasps on the
// 0.025 m face. With the gcp frame the parallel preshape closes
// from 0.025 to 0.130 m (d_back 0 up to 0.105 m, 0.025 m beyond) and the spherical one at 0.035 m
// alone. Objects shorter than the thumb's reach can close round their far end (0.12 m long: 0.048
// to 0.062 m across with d_back 0), which these figures leave out.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "medial_grasp/sim/grasp_executor.hpp"
#include "test_shapes.hpp"

namespace medial_grasp {
namespace {

const std::string kModels = MEDIAL_GRASP_MODELS_SOURCE_DIR;

/// Length of the test cylinders [m]: longer than the ARMAR-III thumb's reach (0.135 m).
constexpr double kLength = 0.20;
/// Gap between the thumb's pad and a rested object [m] (CandidateGeneratorOptions::thumb_clearance).
constexpr double kThumbClearance = 0.01;

/// Diameters swept [m]: 0.020 to 0.160 in 5 mm steps.
std::vector<double> diameters() { return test::diameter_sweep(20, 160, 5); }

/// Number of the 16 top grasps (8 rolls, 2 d_back) onto a cylinder of `diameter` that are force
/// closure, with the hand in `preshape` moved by `convention`; `rest` moves the target as
/// heuristic 7 does for an object narrower than the thumb's room.
int closing_grasps(const HandModel& hand, double diameter, const std::string& preshape,
                   ApproachConvention convention, bool rest) {
  const TriangleMesh mesh = test::cylinder_mesh(0.5 * diameter, kLength, 0.0, 96);
  const GraspObject object(mesh, Eigen::Vector3d(0, 0, 0.5 * kLength), std::hypot(0.5 * diameter, 0.5 * kLength),
                           "cylinder");
  ExecutorOptions options;
  options.convention = convention;
  GraspExecutor executor(hand, object, options);
  const double room = hand.description().to_hand_spec(convention).thumb_side_room;
  int closing = 0;
  for (int k = 0; k < 8; ++k) {
    for (double d_back : {0.0, 0.025}) {
      GraspCandidate c;
      c.approach_O = Eigen::Vector3d(0, 0, -1);
      c.roll = M_PI * k / 4.0;
      c.target_O = Eigen::Vector3d(0, 0, kLength);
      const double shift = room - kThumbClearance - 0.5 * diameter;
      if (rest && room > 0.0 && shift > 0.0) {
        c.target_O += shift * (executor.hand_orientation(c.approach_O, c.roll) * hand.description().finger_direction_H);
      }
      c.preshape = preshape;
      c.d_back = d_back;
      if (executor.execute(c).quality.force_closure) ++closing;
    }
  }
  return closing;
}

/// Largest diameter with a closing grasp (0 if none), printing the sweep.
double largest_end_face(const HandModel& hand, const std::string& preshape, ApproachConvention convention,
                        bool rest) {
  double largest = 0.0;
  std::printf("%s, %s, %s: diameter / force-closure grasps of 16\n",
              convention == ApproachConvention::kPalmNormal ? "palm normal" : "gcp frame", preshape.c_str(),
              rest ? "rested against the thumb" : "centred");
  for (double d : diameters()) {
    const int n = closing_grasps(hand, d, preshape, convention, rest);
    std::printf("  %.3f %2d\n", d, n);
    if (n > 0) largest = d;
  }
  return largest;
}

class LargestEndFace : public ::testing::Test {
 protected:
  void SetUp() override {
    const Status s = HandModel::load(kModels + "/armar3_hand.hand.json", &hand_);
    ASSERT_TRUE(s.ok()) << s.to_string();
  }
  double figure(const std::string& preshape, ApproachConvention convention) const {
    const auto& m = hand_.description().largest_end_face_diameter_for(convention);
    const auto it = m.find(preshape);
    EXPECT_NE(it, m.end()) << preshape;
    return it == m.end() ? -1.0 : it->second;
  }
  HandModel hand_;
};

TEST_F(LargestEndFace, PalmNormalSweepMatchesTheCompanionFile) {
  // The larger of the two placements; heuristic 7 rests every face narrower than the thumb's room.
  for (const std::string preshape : {"parallel", "spherical"}) {
    const double centred = largest_end_face(hand_, preshape, ApproachConvention::kPalmNormal, false);
    const double rested = largest_end_face(hand_, preshape, ApproachConvention::kPalmNormal, true);
    EXPECT_NEAR(std::max(centred, rested), figure(preshape, ApproachConvention::kPalmNormal), 1e-9) << preshape;
  }
  // Nothing from 0.03 m up: far below the ball the hand encloses from the side (0.10 m).
  EXPECT_LT(figure("parallel", ApproachConvention::kPalmNormal), 0.03);
  EXPECT_EQ(figure("spherical", ApproachConvention::kPalmNormal), 0.0);
}

TEST_F(LargestEndFace, GcpFrameSweepMatchesTheCompanionFile) {
  for (const std::string preshape : {"parallel", "spherical"}) {
    const double largest = largest_end_face(hand_, preshape, ApproachConvention::kGraspCenterPoint, false);
    EXPECT_NEAR(largest, figure(preshape, ApproachConvention::kGraspCenterPoint), 1e-9) << preshape;
  }
}

TEST_F(LargestEndFace, ShorterObjectsCloseRoundTheirFarEnd) {
  // Why the figure is measured on objects longer than the thumb's reach: on a 0.12 m can the
  // thumb reaches past its far end and the rested top grasp closes (measured 0.048-0.062 m).
  const TriangleMesh mesh = test::cylinder_mesh(0.03, 0.12, 0.0, 96);
  const GraspObject object(mesh, Eigen::Vector3d(0, 0, 0.06), std::hypot(0.03, 0.06), "short cylinder");
  GraspExecutor executor(hand_, object, ExecutorOptions{});
  GraspCandidate c;
  c.approach_O = Eigen::Vector3d(0, 0, -1);
  c.roll = 0.0;
  const double room = hand_.spec().thumb_side_room;
  c.target_O = Eigen::Vector3d(0, 0, 0.12) +
               (room - kThumbClearance - 0.03) *
                   (executor.hand_orientation(c.approach_O, c.roll) * hand_.description().finger_direction_H);
  c.preshape = "parallel";
  c.d_back = 0.0;
  EXPECT_TRUE(executor.execute(c).quality.force_closure);
  EXPECT_EQ(closing_grasps(hand_, 0.06, "parallel", ApproachConvention::kPalmNormal, true), 0);
}

TEST_F(LargestEndFace, LeftHandHasTheRightHandsFigures) {
  HandModel left;
  const Status s = HandModel::load(kModels + "/armar3_hand_left.hand.json", &left);
  ASSERT_TRUE(s.ok()) << s.to_string();
  for (const auto convention : {ApproachConvention::kPalmNormal, ApproachConvention::kGraspCenterPoint}) {
    EXPECT_EQ(left.description().largest_end_face_diameter_for(convention),
              hand_.description().largest_end_face_diameter_for(convention));
  }
}

}  // namespace
}  // namespace medial_grasp
