// Grasp execution with the ARMAR-III hand (issue 6 "Tests"): power grasp on a 6 cm cylinder, a
// grasp aimed past the object, contacts on the surface and on their links, conventions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "medial_grasp/sim/grasp_executor.hpp"
#include "medial_grasp/sim/hand_kinematics.hpp"
#include "cylinder_grasp_test.hpp"
#include "test_shapes.hpp"

namespace medial_grasp {
namespace {

class ExecutorTest : public test::CylinderGraspTest {};

std::string finger_of(const std::string& link) { return link.substr(0, link.find('_')); }

TEST_F(ExecutorTest, PowerGraspOnCylinderWrapsWithThumbAndFingers) {
  GraspExecutor executor(hand_, *object_);
  const GraspResult r = executor.execute(power_candidate());
  ASSERT_TRUE(r.approach_contact);
  std::set<std::string> fingers;
  for (const auto& c : r.contacts) fingers.insert(finger_of(c.link));
  EXPECT_TRUE(fingers.count("thumb")) << "no thumb contact";
  int others = 0;
  for (const char* f : {"index", "middle", "ring", "pinky"}) others += static_cast<int>(fingers.count(f));
  EXPECT_GE(others, 3);
  EXPECT_TRUE(r.quality.force_closure) << "epsilon " << r.quality.epsilon;
  EXPECT_GT(r.quality.epsilon, 0.0);
  EXPECT_FALSE(r.touches_support);
  EXPECT_EQ(r.tool_frame, "tcp_power");
  EXPECT_EQ(r.final_joints.size(), 11u);
  EXPECT_GE(r.time_ms, 0.0);
}

TEST_F(ExecutorTest, ContactsLieOnTheSurfaceAndOnTheirLinks) {
  GraspExecutor executor(hand_, *object_);
  const GraspResult r = executor.execute(power_candidate());
  ASSERT_GE(r.contacts.size(), 4u);
  HandKinematics kin(hand_);
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(r.final_joints.data(), static_cast<Eigen::Index>(r.final_joints.size()));
  const auto& X = kin.link_poses(q, r.X_OH);
  // Nearest-point contacts lie in the contact band; patch contacts (box corners) within the patch
  // tolerance.
  const double band = std::max(executor.options().contact_band_max, executor.options().patch_tolerance);
  for (const auto& c : r.contacts) {
    EXPECT_LT(test::mesh_distance(mesh_, c.position), 1e-6) << c.link;
    const int link = hand_.link_index(c.link);
    ASSERT_GE(link, 0) << c.link;
    const auto& shape = hand_.links()[static_cast<std::size_t>(link)].shapes.at(0);
    const Eigen::Vector3d p_S = (X[static_cast<std::size_t>(link)] * shape.X_LS).inverse() * c.position;
    const double gap = test::box_distance(p_S, shape.size);
    EXPECT_LE(gap, band + 1e-6) << c.link;
    EXPECT_GT(gap, 0.0) << c.link << " penetrates";
    // Normal into the object: on the side of the cylinder it points towards the axis.
    EXPECT_NEAR(c.normal.norm(), 1.0, 1e-9);
    if (c.position.z() > 1e-6 && c.position.z() < 0.15 - 1e-6) {
      const Eigen::Vector3d radial(c.position.x(), c.position.y(), 0.0);
      EXPECT_LT(c.normal.dot(radial), 0.0) << c.link;
    }
  }
}

TEST_F(ExecutorTest, GraspAimedPastTheObjectHasNoContact) {
  GraspExecutor executor(hand_, *object_);
  GraspCandidate c = power_candidate();
  c.target_O = Eigen::Vector3d(0, 0.4, 0.075);
  const GraspResult r = executor.execute(c);
  EXPECT_FALSE(r.approach_contact);
  EXPECT_TRUE(r.contacts.empty());
  EXPECT_FALSE(r.quality.force_closure);
  EXPECT_EQ(r.quality.epsilon, 0.0);
  EXPECT_EQ(r.final_joints, r.preshape_joints);
}

TEST_F(ExecutorTest, ApproachStopsInTheContactBandAndBacksOff) {
  GraspExecutor executor(hand_, *object_);
  GraspCandidate c = power_candidate();
  const GraspResult touching = executor.execute(c);
  c.d_back = 0.025;
  const GraspResult backed = executor.execute(c);
  const Eigen::Vector3d shift = backed.X_OH.translation() - touching.X_OH.translation();
  EXPECT_NEAR(shift.x(), 0.025, 1e-9);  // backed off along -Pd = +x
  EXPECT_NEAR(shift.y(), 0.0, 1e-9);
  EXPECT_NEAR(shift.z(), 0.0, 1e-9);
  const Eigen::Vector3d pre = touching.X_OH_pregrasp.translation() - touching.X_OH.translation();
  EXPECT_NEAR(pre.x(), executor.options().pregrasp_distance, 1e-9);
  // The palm centre travels on the line through the target.
  const Eigen::Vector3d p = touching.X_OH * hand_.description().palm_center_H;
  EXPECT_NEAR(p.y(), 0.0, 1e-9);
  EXPECT_NEAR(p.z(), 0.075, 1e-9);
}

TEST_F(ExecutorTest, RollConvention) {
  GraspExecutor executor(hand_, *object_);
  const Eigen::Vector3d n = hand_.description().palm_normal_H;
  const Eigen::Vector3d f = hand_.description().finger_direction_H;
  // Side approach, roll 0: palm normal along Pd, fingers along +z.
  Eigen::Matrix3d R = executor.hand_orientation(Eigen::Vector3d(-1, 0, 0), 0.0);
  EXPECT_NEAR((R * n - Eigen::Vector3d(-1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((R * f - Eigen::Vector3d(0, 0, 1)).norm(), 0.0, 1e-12);
  // Top approach: fingers along +x; roll pi/2 about Pd = -z turns them to -y.
  R = executor.hand_orientation(Eigen::Vector3d(0, 0, -1), 0.0);
  EXPECT_NEAR((R * f - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-12);
  R = executor.hand_orientation(Eigen::Vector3d(0, 0, -1), M_PI / 2);
  EXPECT_NEAR((R * f - Eigen::Vector3d(0, -1, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

// The grasp centre point convention turns the hand so that the model's gcp axis, 45 degrees
// between palm normal and fingers, points along Pd, and moves the gcp (-0.040, 0.020, 0.090 in
// the URDF) along the line through the target; the roll still sets where the fingers point.
TEST_F(ExecutorTest, GraspCenterPointConventionAlignsTheGcpAxis) {
  ExecutorOptions options;
  options.convention = ApproachConvention::kGraspCenterPoint;
  GraspExecutor executor(hand_, *object_, options);
  const Eigen::Vector3d a = hand_.description().gcp_approach_axis_H;
  const Eigen::Vector3d f = hand_.description().finger_direction_H;
  const Eigen::Vector3d n = hand_.description().palm_normal_H;
  const Eigen::Vector3d Pd(-1, 0, 0);
  const Eigen::Matrix3d R = executor.hand_orientation(Pd, 0.0);
  EXPECT_NEAR((R * a - Pd).norm(), 0.0, 1e-12);
  EXPECT_NEAR(std::acos((R * n).dot(Pd)), M_PI / 4, 1e-9);
  EXPECT_GT((R * f).z(), 0.5);  // roll 0: the fingers lean towards +z
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  const GraspResult r = executor.execute(power_candidate());
  EXPECT_TRUE(r.approach_contact);
  EXPECT_NEAR((r.X_OH.linear() * a - power_candidate().approach_O.normalized()).norm(), 0.0, 1e-9);
  // The model's grasp centre point (not the palm centre) travels on the line through the target.
  const Eigen::Vector3d p_gcp = r.X_OH * Eigen::Vector3d(-0.040, 0.020, 0.090);
  EXPECT_NEAR(p_gcp.y(), power_candidate().target_O.y(), 1e-9);
  EXPECT_NEAR(p_gcp.z(), power_candidate().target_O.z(), 1e-9);
  const Eigen::Vector3d p_palm = r.X_OH * hand_.description().palm_center_H;
  EXPECT_GT(std::hypot(p_palm.y(), p_palm.z() - power_candidate().target_O.z()), 0.01);
  EXPECT_NE(approach_convention_name(ApproachConvention::kGraspCenterPoint), std::string("palm_normal"));
}

TEST(ApproachConvention, NamesParseBack) {
  for (ApproachConvention c : {ApproachConvention::kPalmNormal, ApproachConvention::kGraspCenterPoint}) {
    ApproachConvention back = c == ApproachConvention::kPalmNormal ? ApproachConvention::kGraspCenterPoint
                                                                    : ApproachConvention::kPalmNormal;
    ASSERT_TRUE(parse_approach_convention(approach_convention_name(c), &back));
    EXPECT_EQ(back, c);
  }
  ApproachConvention c = ApproachConvention::kGraspCenterPoint;
  EXPECT_FALSE(parse_approach_convention("thumb", &c));
  EXPECT_EQ(c, ApproachConvention::kGraspCenterPoint);
}

TEST_F(ExecutorTest, DeterministicAndBadCandidatesThrow) {
  GraspExecutor a(hand_, *object_), b(hand_, *object_);
  const GraspResult ra = a.execute(power_candidate());
  const GraspResult rb = b.execute(power_candidate());
  EXPECT_EQ(ra.final_joints, rb.final_joints);
  EXPECT_EQ(ra.X_OH.matrix(), rb.X_OH.matrix());
  ASSERT_EQ(ra.contacts.size(), rb.contacts.size());
  GraspCandidate bad = power_candidate();
  bad.preshape = "fist";
  EXPECT_THROW(a.execute(bad), std::invalid_argument);
  bad = power_candidate();
  bad.approach_O = Eigen::Vector3d::Zero();
  EXPECT_THROW(a.execute(bad), std::invalid_argument);
  bad = power_candidate();
  bad.d_back = -0.01;
  EXPECT_THROW(a.execute(bad), std::invalid_argument);
  ExecutorOptions options;
  options.contact_band_max = options.contact_band_min;
  EXPECT_THROW(GraspExecutor(hand_, *object_, options), std::invalid_argument);
}

TEST_F(ExecutorTest, GraspFromBelowTouchesTheSupportPlane) {
  GraspExecutor executor(hand_, *object_);
  GraspCandidate c = power_candidate();
  c.target_O = Eigen::Vector3d(0, 0, 0.01);
  const GraspResult r = executor.execute(c);
  EXPECT_TRUE(r.touches_support);
  EXPECT_FALSE(executor.execute(power_candidate()).touches_support);
}

TEST_F(ExecutorTest, FingerPadOnABoxFaceContactsAlongThePad) {
  // Palm pressed on the 6 x 6 cm face of a box (the thumb clears it below): the proximal phalanges,
  // flush with the palm plate, touch the face along their pads (contact patch), not at one point.
  const TriangleMesh box = test::box_mesh(Eigen::Vector3d(-0.02, -0.03, 0.045), Eigen::Vector3d(0.02, 0.03, 0.105));
  const GraspObject object(box, Eigen::Vector3d(0, 0, 0.075), 0.05, "box");
  GraspCandidate c = power_candidate();
  c.target_O = Eigen::Vector3d(0.02, 0.0, 0.075);
  auto max_contacts_per_link = [&](const GraspResult& r) {
    std::map<std::string, int> per_link;
    int most = 0;
    for (const auto& k : r.contacts) most = std::max(most, ++per_link[k.link]);
    return most;
  };
  GraspExecutor patch(hand_, object);
  const GraspResult with_patch = patch.execute(c);
  ASSERT_TRUE(with_patch.approach_contact);
  EXPECT_GE(max_contacts_per_link(with_patch), 3);
  for (const auto& k : with_patch.contacts) {
    EXPECT_LT(test::mesh_distance(box, k.position), 1e-6) << k.link;
    if (std::abs(k.position.x() - 0.02) < 1e-6) {
      EXPECT_LT(k.normal.x(), -0.99) << k.link;  // into the face
    }
  }
  ExecutorOptions one_point;
  one_point.patch_tolerance = 0.0;
  GraspExecutor nearest(hand_, object, one_point);
  EXPECT_EQ(max_contacts_per_link(nearest.execute(c)), 1);
}

}  // namespace
}  // namespace medial_grasp
