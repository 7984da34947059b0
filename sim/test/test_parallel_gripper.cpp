// The executor works with any URDF hand with a companion file: a parallel-jaw gripper (issue 6).
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "medial_grasp/sim/grasp_executor.hpp"
#include "medial_grasp/sim/hand_kinematics.hpp"
#include "test_shapes.hpp"

namespace medial_grasp {
namespace {

TEST(ParallelGripper, ClosesOnABoxWithAntipodalContacts) {
  HandModel hand;
  const Status s = HandModel::load(std::string(MEDIAL_GRASP_MODELS_SOURCE_DIR) + "/parallel_gripper.hand.json", &hand);
  ASSERT_TRUE(s.ok()) << s.to_string();
  EXPECT_EQ(hand.spec().name, "parallel_gripper");
  // A 4 cm cube standing on the support plane.
  const TriangleMesh mesh = test::box_mesh(Eigen::Vector3d(-0.02, -0.02, 0.0), Eigen::Vector3d(0.02, 0.02, 0.04));
  GraspObject object(mesh, Eigen::Vector3d(0, 0, 0.02), std::sqrt(3.0) * 0.02);
  GraspExecutor executor(hand, object);
  GraspCandidate c;
  c.approach_O = Eigen::Vector3d(0, 0, -1);  // from above; roll 0: finger direction along +x
  c.target_O = Eigen::Vector3d(0, 0, 0.04);
  c.preshape = "";  // the hand's default
  c.d_back = 0.02;
  const GraspResult r = executor.execute(c);
  ASSERT_TRUE(r.approach_contact);
  EXPECT_EQ(r.candidate.preshape, "parallel");
  std::set<std::string> links;
  for (const auto& ct : r.contacts) links.insert(ct.link);
  EXPECT_TRUE(links.count("left_jaw"));
  EXPECT_TRUE(links.count("right_jaw"));
  EXPECT_FALSE(links.count("palm"));  // backed off: only the jaws touch
  // Jaws close along the object's y (hand y); each stops 0.1-0.2 mm from its face.
  for (const auto& ct : r.contacts) {
    EXPECT_NEAR(std::abs(ct.position.y()), 0.02, 1e-9) << ct.link;
    EXPECT_NEAR(std::abs(ct.normal.y()), 1.0, 1e-9) << ct.link;
    EXPECT_LT(ct.normal.y() * ct.position.y(), 0.0) << "normal must point into the object";
  }
  ASSERT_EQ(r.final_joints.size(), 2u);
  for (double q : r.final_joints) {
    EXPECT_GT(q, 0.045 - 0.02 - 2e-4 - 1e-9);
    EXPECT_LT(q, 0.045 - 0.02 - 1e-4 + 1e-9);
  }
  EXPECT_FALSE(r.touches_support);
}

TEST(ParallelGripper, ClosesFullyOnNothing) {
  HandModel hand;
  ASSERT_TRUE(HandModel::load(std::string(MEDIAL_GRASP_MODELS_SOURCE_DIR) + "/parallel_gripper.hand.json", &hand).ok());
  // A thin post the jaws miss sideways but the palm touches: jaws close until they meet.
  const TriangleMesh mesh = test::box_mesh(Eigen::Vector3d(-0.002, -0.002, 0.0), Eigen::Vector3d(0.002, 0.002, 0.1));
  GraspObject object(mesh, Eigen::Vector3d(0, 0, 0.05), 0.05);
  GraspExecutor executor(hand, object);
  GraspCandidate c;
  c.approach_O = Eigen::Vector3d(0, 0, -1);
  c.target_O = Eigen::Vector3d(0.0, 0.0, 0.1);
  c.roll = 0.0;
  c.d_back = 0.0;
  const GraspResult r = executor.execute(c);
  ASSERT_TRUE(r.approach_contact);
  // The post (4 mm) is between the jaws; they stop on it.
  for (double q : r.final_joints) EXPECT_NEAR(q, 0.045 - 0.002 - 1.5e-4, 0.6e-4);
}

TEST(ParallelGripper, ThinWallIsNotTunnelled) {
  HandModel hand;
  ASSERT_TRUE(HandModel::load(std::string(MEDIAL_GRASP_MODELS_SOURCE_DIR) + "/parallel_gripper.hand.json", &hand).ok());
  // A 0.5 mm plate off-centre between the jaws; closing steps of up to 2 cm would jump it.
  const double y0 = 0.03, y1 = 0.0305;
  const TriangleMesh mesh = test::box_mesh(Eigen::Vector3d(-0.02, y0, 0.0), Eigen::Vector3d(0.02, y1, 0.08));
  GraspObject object(mesh, Eigen::Vector3d(0, 0.03025, 0.04), 0.05);
  ExecutorOptions options;
  options.max_finger_step = 0.02;
  GraspExecutor executor(hand, object, options);
  GraspCandidate c;
  c.approach_O = Eigen::Vector3d(0, 0, -1);
  c.target_O = Eigen::Vector3d(0.0, 0.03025, 0.08);
  c.d_back = 0.0;
  const GraspResult r = executor.execute(c);
  ASSERT_TRUE(r.approach_contact);
  HandKinematics kin(hand);
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(r.final_joints.data(), 2);
  const auto& X = kin.link_poses(q, r.X_OH);
  std::set<int> faces;  // -1: the face at y0, +1: the face at y1
  for (const std::string jaw : {"left_jaw", "right_jaw"}) {
    const int link = hand.link_index(jaw);
    const auto& s = hand.links()[static_cast<std::size_t>(link)].shapes.at(0);
    int below = 0, above = 0;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d corner((k & 1 ? 0.5 : -0.5) * s.size.x(), (k & 2 ? 0.5 : -0.5) * s.size.y(),
                                   (k & 4 ? 0.5 : -0.5) * s.size.z());
      const double y = (X[static_cast<std::size_t>(link)] * s.X_LS * corner).y();
      below += y < y0;
      above += y > y1;
    }
    EXPECT_TRUE(below == 8 || above == 8) << jaw << " crosses the plate";
    // A jaw pad resting on the plate touches it along the pad (contact patch): every contact of one
    // jaw lies on one face.
    std::set<int> jaw_faces;
    for (const auto& ct : r.contacts) {
      if (ct.link != jaw) continue;
      if (std::abs(ct.position.y() - y0) < 1e-6) jaw_faces.insert(-1);
      if (std::abs(ct.position.y() - y1) < 1e-6) jaw_faces.insert(1);
    }
    EXPECT_EQ(jaw_faces.size(), 1u) << jaw;
    faces.insert(jaw_faces.begin(), jaw_faces.end());
  }
  EXPECT_EQ(faces.size(), 2u);  // both jaws end on the plate, one on each face
}

}  // namespace
}  // namespace medial_grasp
