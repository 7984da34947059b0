// Hand kinematics against the ARMAR-III fact sheet (issue 6 "Tests"), left/right mirror, gripper.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "medial_grasp/sim/hand_kinematics.hpp"
#include "medial_grasp/sim/hand_model.hpp"

namespace medial_grasp {
namespace {

const std::string kModels = MEDIAL_GRASP_MODELS_SOURCE_DIR;

HandModel load(const std::string& file) {
  HandModel model;
  const Status s = HandModel::load(kModels + "/" + file, &model);
  EXPECT_TRUE(s.ok()) << s.to_string();
  return model;
}

/// Fingertip: the far end of the distal link along its z axis (thumb: along -x), at the joint line.
Eigen::Vector3d tip(const HandModel& model, const std::vector<Eigen::Isometry3d>& X, const std::string& finger,
                    double length) {
  const int link = model.link_index(finger + "_link1");
  const Eigen::Vector3d local = finger == "thumb" ? Eigen::Vector3d(-length, 0, 0) : Eigen::Vector3d(0, 0, length);
  return X[static_cast<std::size_t>(link)] * local;
}

TEST(HandModel, Armar3StructureMatchesFactSheet) {
  const HandModel model = load("armar3_hand.hand.json");
  EXPECT_EQ(model.dof(), 11);
  EXPECT_EQ(model.links()[0].name, "hand_base");
  EXPECT_EQ(model.spec().name, "armar3_right");
  EXPECT_TRUE(model.spec().has_preshape("power"));
  EXPECT_TRUE(model.spec().has_preshape("precision"));
  EXPECT_TRUE(model.spec().has_preshape("parallel"));
  EXPECT_TRUE(model.spec().has_preshape("spherical"));
  EXPECT_DOUBLE_EQ(model.spec().largest_ball_diameter, 0.10);
  EXPECT_EQ(model.description().actuators.size(), 8u);
  EXPECT_EQ(model.description().fingers.size(), 5u);
  const auto& pinky = model.joints()[static_cast<std::size_t>(model.joint_index("pinky_j0"))];
  EXPECT_EQ(pinky.mimic_joint, "ring_j0");
  EXPECT_DOUBLE_EQ(model.upper_limits()[model.q_index("index_j0")], 1.6);
  EXPECT_DOUBLE_EQ(model.upper_limits()[model.q_index("index_j1")], 2.1);
  const Eigen::VectorXd precision = model.preshape_q("precision");
  EXPECT_DOUBLE_EQ(precision[model.q_index("ring_j1")], 2.0);
  EXPECT_DOUBLE_EQ(precision[model.q_index("index_j1")], 0.0);
  EXPECT_THROW(model.preshape_q("no_such_preshape"), std::invalid_argument);
}

TEST(HandModel, SpecCarriesTheBallOfTheApproachConvention) {
  const HandModel model = load("armar3_hand.hand.json");
  EXPECT_DOUBLE_EQ(model.description().to_hand_spec(ApproachConvention::kPalmNormal).largest_ball_diameter, 0.10);
  EXPECT_DOUBLE_EQ(model.description().to_hand_spec(ApproachConvention::kGraspCenterPoint).largest_ball_diameter,
                   0.118);
}

TEST(HandModel, ThumbSideRoomIsPublishedWithThePalmNormalOnly) {
  // ARMAR-III: palm centre at z = 0.12, thumb pad at z = 0.0693 (thumb_j0 = 0).
  const HandModel model = load("armar3_hand.hand.json");
  EXPECT_DOUBLE_EQ(model.description().to_hand_spec(ApproachConvention::kPalmNormal).thumb_side_room, 0.0507);
  EXPECT_DOUBLE_EQ(model.description().to_hand_spec(ApproachConvention::kGraspCenterPoint).thumb_side_room, 0.0);
  EXPECT_DOUBLE_EQ(load("parallel_gripper.hand.json").description().to_hand_spec().thumb_side_room, 0.0);
}

TEST(HandModel, ThumbReachIsPublishedWithThePalmNormalOnly) {
  // ARMAR-III: thumb_j0 at x = -0.0489, 0.0402 + 0.0588 to the tip; palm centre at x = -0.013.
  const HandModel model = load("armar3_hand.hand.json");
  EXPECT_DOUBLE_EQ(model.description().to_hand_spec(ApproachConvention::kPalmNormal).thumb_reach, 0.135);
  // The URDF agrees: in the default preshape the thumb's tip lies 0.135 m past the palm centre
  // along the palm normal.
  HandKinematics kin(model);
  const auto& X = kin.link_poses(model.preshape_q(model.spec().default_preshape), Eigen::Isometry3d::Identity());
  const Eigen::Vector3d n = model.spec().palm_normal_H;
  EXPECT_NEAR((tip(model, X, "thumb", 0.0588) - model.spec().palm_center_H).dot(n), 0.135, 1e-3);
  EXPECT_DOUBLE_EQ(model.description().to_hand_spec(ApproachConvention::kGraspCenterPoint).thumb_reach, 0.0);
  EXPECT_DOUBLE_EQ(load("parallel_gripper.hand.json").description().to_hand_spec().thumb_reach, 0.0);
}

TEST(HandModel, EndFaceFiguresArePublishedByConvention) {
  const HandModel model = load("armar3_hand.hand.json");
  const HandSpec palm = model.description().to_hand_spec(ApproachConvention::kPalmNormal);
  const HandSpec gcp = model.description().to_hand_spec(ApproachConvention::kGraspCenterPoint);
  EXPECT_DOUBLE_EQ(palm.largest_end_face_diameter.at("parallel"), 0.025);
  EXPECT_DOUBLE_EQ(palm.largest_end_face_diameter.at("spherical"), 0.0);
  EXPECT_DOUBLE_EQ(gcp.largest_end_face_diameter.at("spherical"), 0.035);
  // Capped by the ball measured under the same convention (0.118 m with the gcp frame).
  EXPECT_DOUBLE_EQ(gcp.largest_end_face_diameter.at("parallel"), 0.13);
  EXPECT_DOUBLE_EQ(gcp.end_face_limit("parallel"), 0.118);
  // A preshape without a figure is limited by the ball alone.
  EXPECT_DOUBLE_EQ(palm.end_face_limit("power"), 0.10);
  EXPECT_TRUE(load("parallel_gripper.hand.json").spec().largest_end_face_diameter.empty());
}

TEST(HandModel, GcpBallDefaultsToThePalmNormalOne) {
  const HandModel model = load("parallel_gripper.hand.json");
  EXPECT_DOUBLE_EQ(model.description().gcp_largest_ball_diameter, model.description().largest_ball_diameter);
}

TEST(HandModel, Armar3ZeroPoseMatchesFactSheet) {
  const HandModel model = load("armar3_hand.hand.json");
  HandKinematics kin(model);
  const auto& X = kin.link_poses(Eigen::VectorXd::Zero(model.dof()), Eigen::Isometry3d::Identity());
  // Finger base joints at x = -0.0087, z = 0.1055 (hand_base frame).
  for (const std::string f : {"index", "middle", "ring", "pinky"}) {
    const Eigen::Vector3d p = X[static_cast<std::size_t>(model.link_index(f + "_link0"))].translation();
    EXPECT_NEAR(p.x(), -0.0087, 1e-9) << f;
    EXPECT_NEAR(p.z(), 0.1055, 2.5e-4) << f;
  }
  const Eigen::Vector3d index_j0 = X[static_cast<std::size_t>(model.link_index("index_link0"))].translation();
  const Eigen::Vector3d middle_j0 = X[static_cast<std::size_t>(model.link_index("middle_link0"))].translation();
  EXPECT_NEAR(index_j0.y(), -0.0135, 1e-9);
  EXPECT_NEAR(middle_j0.y(), 0.0135, 1e-9);
  // Finger lengths j0 -> tip: 0.099 (index, middle, thumb), 0.0915 (ring), 0.084 (pinky).
  const struct { const char* name; double distal; double length; } fingers[] = {
      {"index", 0.0588, 0.099}, {"middle", 0.0588, 0.099}, {"ring", 0.0513, 0.0915},
      {"pinky", 0.0438, 0.084}, {"thumb", 0.0588, 0.099}};
  for (const auto& f : fingers) {
    const Eigen::Vector3d base = X[static_cast<std::size_t>(model.link_index(std::string(f.name) + "_link0"))].translation();
    EXPECT_NEAR((tip(model, X, f.name, f.distal) - base).norm(), f.length, 5e-4) << f.name;
  }
  // Hand length to the middle fingertip about 0.205; thumb 0.040 in front of the finger plane.
  EXPECT_NEAR(tip(model, X, "middle", 0.0588).z(), 0.205, 1e-3);
  const Eigen::Vector3d thumb_j0 = X[static_cast<std::size_t>(model.link_index("thumb_link0"))].translation();
  EXPECT_NEAR(thumb_j0.x(), -0.0489, 1e-9);
  EXPECT_NEAR(thumb_j0.y(), 0.0, 1e-9);
  // Span thumb tip to index tip about 0.197.
  EXPECT_NEAR((tip(model, X, "thumb", 0.0588) - tip(model, X, "index", 0.0588)).norm(), 0.197, 1e-3);
  // Frames: tcp at z = 0.130; palm2's palm-side face at x = -0.013.
  EXPECT_NEAR(X[static_cast<std::size_t>(model.link_index("tcp"))].translation().z(), 0.130, 1e-12);
  const auto& palm2 = model.links()[static_cast<std::size_t>(model.link_index("palm2"))];
  const auto& box = palm2.shapes.at(0);
  const Eigen::Vector3d face = X[static_cast<std::size_t>(model.link_index("palm2"))] *
                               (box.X_LS * Eigen::Vector3d(-box.size.x() / 2, 0, 0));
  EXPECT_NEAR(face.x(), -0.013, 1e-9);
}

TEST(HandModel, JointSignsCurlTowardsPalm) {
  const HandModel model = load("armar3_hand.hand.json");
  HandKinematics kin(model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dof());
  q[model.q_index("index_j0")] = M_PI / 2;
  q[model.q_index("thumb_j0")] = M_PI / 2;
  const auto& X = kin.link_poses(q, Eigen::Isometry3d::Identity());
  // Index proximal now points along -x; the thumb along +z.
  const Eigen::Matrix3d R_index = X[static_cast<std::size_t>(model.link_index("index_link0"))].linear();
  EXPECT_NEAR((R_index * Eigen::Vector3d::UnitZ() - Eigen::Vector3d(-1, 0, 0)).norm(), 0.0, 1e-9);
  const Eigen::Matrix3d R_thumb = X[static_cast<std::size_t>(model.link_index("thumb_link0"))].linear();
  EXPECT_NEAR((R_thumb * Eigen::Vector3d(-1, 0, 0) - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-9);
}

TEST(HandModel, BasePoseIsApplied) {
  const HandModel model = load("armar3_hand.hand.json");
  HandKinematics kin(model);
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  X_OH.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X_OH.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  const Eigen::VectorXd q = model.preshape_q("spherical");
  const auto X_ref = kin.link_poses(q, Eigen::Isometry3d::Identity());
  const auto& X = kin.link_poses(q, X_OH);
  for (std::size_t i = 0; i < X.size(); ++i) {
    EXPECT_NEAR(((X_OH * X_ref[i]).matrix() - X[i].matrix()).norm(), 0.0, 1e-9) << i;
  }
}

TEST(HandModel, LeftHandIsTheMirrorImage) {
  const HandModel right = load("armar3_hand.hand.json");
  const HandModel left = load("armar3_hand_left.hand.json");
  ASSERT_EQ(right.links().size(), left.links().size());
  HandKinematics kr(right), kl(left);
  const Eigen::VectorXd q = right.preshape_q("spherical");
  const auto Xr = kr.link_poses(q, Eigen::Isometry3d::Identity());
  const auto& Xl = kl.link_poses(left.preshape_q("spherical"), Eigen::Isometry3d::Identity());
  for (std::size_t i = 0; i < Xr.size(); ++i) {
    const int li = left.link_index(right.links()[i].name);
    ASSERT_GE(li, 0);
    Eigen::Vector3d p = Xr[i].translation();
    p.y() = -p.y();
    EXPECT_NEAR((Xl[static_cast<std::size_t>(li)].translation() - p).norm(), 0.0, 1e-9) << right.links()[i].name;
  }
  // The palm centre is mirrored too (it lies in the thumb's plane y = 0 of both hands).
  const Eigen::Vector3d cr = right.spec().palm_center_H, cl = left.spec().palm_center_H;
  EXPECT_NEAR((cl - Eigen::Vector3d(cr.x(), -cr.y(), cr.z())).norm(), 0.0, 1e-12);
}

TEST(HandModel, ParallelGripperLoads) {
  const HandModel model = load("parallel_gripper.hand.json");
  EXPECT_EQ(model.dof(), 2);
  HandKinematics kin(model);
  Eigen::VectorXd q(2);
  q << 0.02, 0.01;
  const auto& X = kin.link_poses(q, Eigen::Isometry3d::Identity());
  EXPECT_NEAR(X[static_cast<std::size_t>(model.link_index("left_jaw"))].translation().y(), 0.03, 1e-12);
  EXPECT_NEAR(X[static_cast<std::size_t>(model.link_index("right_jaw"))].translation().y(), -0.04, 1e-12);
}

TEST(HandModel, LinkPosesRejectWrongSize) {
  const HandModel model = load("parallel_gripper.hand.json");
  HandKinematics kin(model);
  EXPECT_THROW(kin.link_poses(Eigen::VectorXd::Zero(3), Eigen::Isometry3d::Identity()),
               std::invalid_argument);
}

}  // namespace
}  // namespace medial_grasp
