#pragma once
// A test fixture: the ARMAR-III right hand and a cylinder to grasp.

#include <memory>
#include <string>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "medial_grasp/interfaces/grasp_candidate.hpp"
#include "medial_grasp/sim/grasp_executor.hpp"
#include "medial_grasp/sim/hand_model.hpp"
#include "test_shapes.hpp"

namespace medial_grasp::test {

/// The right hand from the source tree's models and a cylinder 0.03 m in radius and 0.15 m tall
/// about the z axis, standing on z = 0 (object frame O; centre of mass at its middle; torque scale
/// r_max 0.0822 m).
class CylinderGraspTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const Status s = HandModel::load(std::string(MEDIAL_GRASP_MODELS_SOURCE_DIR) + "/armar3_hand.hand.json", &hand_);
    ASSERT_TRUE(s.ok()) << s.to_string();
    mesh_ = cylinder_mesh(0.03, 0.15);
    object_ = std::make_unique<GraspObject>(mesh_, Eigen::Vector3d(0, 0, 0.075), 0.0822, "cylinder");
  }
  /// Side power grasp: palm towards -x, fingers horizontal (roll pi/2) around the cylinder's axis
  /// at half its height, d_back 0.
  GraspCandidate power_candidate() const {
    GraspCandidate c;
    c.id = 7;
    c.approach_O = Eigen::Vector3d(-1, 0, 0);
    c.target_O = Eigen::Vector3d(0, 0, 0.075);
    c.roll = M_PI / 2;
    c.preshape = "power";
    c.d_back = 0.0;
    return c;
  }
  HandModel hand_;
  TriangleMesh mesh_;
  std::unique_ptr<GraspObject> object_;
};

}  // namespace medial_grasp::test
