// The support plane as a table (ExecutorOptions::support_obstacle): the approach and the closing
// fingers stop on it, a hand that would start below it is not executed, and a grasp that stays
// clear of it is executed as without it.
#include <gtest/gtest.h>

#include <cmath>

#include "medial_grasp/sim/grasp_executor.hpp"
#include "cylinder_grasp_test.hpp"
#include "test_shapes.hpp"

namespace medial_grasp {
namespace {

class SupportObstacleTest : public test::CylinderGraspTest {
 protected:
  static ExecutorOptions on_table(double tolerance = 0.0, double lift = 0.0) {
    ExecutorOptions o;
    o.support_obstacle = true;
    o.support_tolerance = tolerance;
    o.support_lift = lift;
    return o;
  }
  /// The side power grasp aimed 1 cm above the table, where the hand's lower half reaches under it.
  GraspCandidate low_side_grasp() const {
    GraspCandidate c = power_candidate();
    c.target_O = Eigen::Vector3d(0, 0, 0.01);
    return c;
  }
};

/// A box 0.16 x 0.06 x 0.02 m lying on z = 0, grasped from above on its middle with the fingers
/// across its width, d_back 0: the straight fingers reach past its 0.02 m and close under it.
class FlatBoxOnTheTable : public SupportObstacleTest {
 protected:
  void SetUp() override {
    SupportObstacleTest::SetUp();
    box_ = test::box_mesh(Eigen::Vector3d(-0.08, -0.03, 0.0), Eigen::Vector3d(0.08, 0.03, 0.02));
    box_object_ = std::make_unique<GraspObject>(box_, Eigen::Vector3d(0, 0, 0.01), 0.086, "flat box");
  }
  GraspCandidate top_grasp(const GraspExecutor& executor) const {
    GraspCandidate c;
    c.approach_O = Eigen::Vector3d(0, 0, -1);
    c.target_O = Eigen::Vector3d(0, 0, 0.01);
    c.preshape = "power";
    for (int k = 0; k < 4; ++k) {
      c.roll = k * M_PI / 2;
      const Eigen::Vector3d finger = executor.hand_orientation(c.approach_O, c.roll) * hand_.description().finger_direction_H;
      if (std::abs(finger.y()) > 0.99) break;
    }
    return c;
  }
  TriangleMesh box_;
  std::unique_ptr<GraspObject> box_object_;
};

TEST_F(FlatBoxOnTheTable, WithoutTheTableTheFingersCloseUnderTheBox) {
  GraspExecutor executor(hand_, *box_object_);
  const GraspResult r = executor.execute(top_grasp(executor));
  ASSERT_TRUE(r.approach_contact);
  EXPECT_TRUE(r.touches_support);
}

TEST_F(FlatBoxOnTheTable, OnTheTableTheFingersStopAboveIt) {
  GraspExecutor executor(hand_, *box_object_, on_table());
  const GraspResult r = executor.execute(top_grasp(executor));
  ASSERT_TRUE(r.approach_contact);
  EXPECT_FALSE(r.starts_below_support);
  EXPECT_FALSE(r.touches_support);
  // Some finger ends within 1 mm of the table: the table stopped it, not its joint limit alone.
  GraspExecutor near(hand_, *box_object_, on_table(0.001));
  EXPECT_TRUE(near.execute(top_grasp(near)).touches_support);
}

TEST_F(SupportObstacleTest, HandStartingBelowTheTableIsNotExecuted) {
  EXPECT_EQ(ExecutorOptions().support_lift, 0.0) << "raising is opt-in";
  GraspExecutor executor(hand_, *object_, on_table());
  const GraspResult r = executor.execute(low_side_grasp());
  EXPECT_TRUE(r.starts_below_support);
  EXPECT_EQ(r.support_lift, 0.0);
  EXPECT_TRUE(r.touches_support);
  EXPECT_FALSE(r.approach_contact);
  EXPECT_TRUE(r.contacts.empty());
  EXPECT_FALSE(r.quality.force_closure);
}

TEST_F(SupportObstacleTest, LowSideGraspIsRaisedUntilTheHandClearsTheTable) {
  const double lift = 0.005;
  GraspExecutor executor(hand_, *object_, on_table(0.0, lift));
  const GraspResult r = executor.execute(low_side_grasp());
  EXPECT_FALSE(r.starts_below_support);
  ASSERT_GT(r.support_lift, 0.0);
  EXPECT_NEAR(r.candidate.target_O.z(), 0.01 + r.support_lift, 1e-12);
  EXPECT_EQ(r.candidate.target_O.head<2>(), low_side_grasp().target_O.head<2>());
  EXPECT_TRUE(r.approach_contact);
  EXPECT_FALSE(r.touches_support);
  // The raised target is where a grasp starting just clear of the table must aim: 1 mm lower and
  // the hand starts under it.
  GraspCandidate lower = low_side_grasp();
  lower.target_O.z() = r.candidate.target_O.z() - lift - 0.001;
  GraspExecutor unraised(hand_, *object_, on_table(0.0, 0.0));
  EXPECT_TRUE(unraised.execute(lower).starts_below_support);
  lower.target_O.z() += 0.002;
  EXPECT_FALSE(unraised.execute(lower).starts_below_support);
}

TEST_F(SupportObstacleTest, ApproachFromBelowIsNotRaised) {
  GraspExecutor executor(hand_, *object_, on_table(0.0, 0.005));
  GraspCandidate c = power_candidate();
  c.approach_O = Eigen::Vector3d(0, 0, 1);
  c.target_O = Eigen::Vector3d(0, 0, 0.0);
  const GraspResult r = executor.execute(c);
  EXPECT_TRUE(r.starts_below_support);
  EXPECT_EQ(r.support_lift, 0.0);
  EXPECT_FALSE(r.quality.force_closure);
}

TEST_F(FlatBoxOnTheTable, SideGraspIsNotRaisedAboveTheObject) {
  // The hand needs about 5 cm below its palm centre; the box is 2 cm high.
  GraspExecutor executor(hand_, *box_object_, on_table(0.0, 0.005));
  GraspCandidate c;
  c.approach_O = Eigen::Vector3d(0, -1, 0);
  c.target_O = Eigen::Vector3d(0, 0, 0.01);
  c.roll = M_PI / 2;
  c.preshape = "power";
  const GraspResult r = executor.execute(c);
  EXPECT_TRUE(r.starts_below_support);
  EXPECT_EQ(r.support_lift, 0.0);
  EXPECT_EQ(r.candidate.target_O, c.target_O);
}

TEST_F(SupportObstacleTest, GraspClearOfTheTableIsExecutedAsWithoutIt) {
  GraspExecutor plain(hand_, *object_);
  GraspExecutor table(hand_, *object_, on_table());
  const GraspResult a = plain.execute(power_candidate());
  const GraspResult b = table.execute(power_candidate());
  ASSERT_FALSE(a.touches_support);
  EXPECT_FALSE(b.starts_below_support);
  // Up to where in the contact band each joint stops: the table, a static obstacle, bounds the
  // closing steps too.
  ASSERT_EQ(a.final_joints.size(), b.final_joints.size());
  for (std::size_t j = 0; j < a.final_joints.size(); ++j) {
    EXPECT_NEAR(a.final_joints[j], b.final_joints[j], 0.01) << a.joint_names[j];
  }
  EXPECT_EQ(a.contacts.size(), b.contacts.size());
  EXPECT_TRUE(a.quality.force_closure);
  EXPECT_TRUE(b.quality.force_closure);
  EXPECT_NEAR(a.quality.epsilon, b.quality.epsilon, 0.01 * a.quality.epsilon);
}

TEST_F(SupportObstacleTest, ApproachBesideTheObjectStopsOnTheTable) {
  GraspCandidate c;
  c.approach_O = Eigen::Vector3d(0, 0, -1);
  c.target_O = Eigen::Vector3d(0.30, 0.0, 0.01);
  c.preshape = "power";
  GraspExecutor plain(hand_, *object_);
  EXPECT_FALSE(plain.execute(c).approach_contact);
  GraspExecutor table(hand_, *object_, on_table());
  const GraspResult r = table.execute(c);
  EXPECT_TRUE(r.approach_contact);
  EXPECT_TRUE(r.contacts.empty());
  EXPECT_FALSE(r.touches_support);
  GraspExecutor near(hand_, *object_, on_table(0.001));
  EXPECT_TRUE(near.execute(c).touches_support);
}

}  // namespace
}  // namespace medial_grasp
