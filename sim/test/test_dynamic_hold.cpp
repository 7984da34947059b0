// Dynamic hold test and dynamic closing (issue 6, "Beyond the paper"): a kinematic power grasp on a
// 6 cm cylinder holds under gravity in six directions; the open hand lets the object fall and a
// heavy object slips out of the same grasp; open meshes are refused; dynamic closing wraps the
// same fingers as kinematic closing.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <set>
#include <string>

#include "medial_grasp/interfaces/sanitizer_build.hpp"
#include "medial_grasp/sim/dynamic_closing.hpp"
#include "medial_grasp/sim/dynamic_hold.hpp"
#include "medial_grasp/sim/grasp_executor.hpp"
#include "cylinder_grasp_test.hpp"
#include "test_shapes.hpp"

namespace medial_grasp {
namespace {

class DynamicHoldTest : public test::CylinderGraspTest {
 protected:
  /// The executor test's side power grasp around the cylinder axis.
  GraspResult power_grasp() const {
    GraspExecutor executor(hand_, *object_);
    return executor.execute(power_candidate());
  }
};

/// Test runtime: a shorter horizon than the documented 1 s (DynamicHoldOptions' default, run by
/// `dynamic_hold_bench`). In 0.1 s a falling object moves 49 mm, so the 1 cm threshold still
/// separates holding from falling; slow creep is measured by the bench, not here. The sanitizer
/// build simulates 0.06 s (a free fall of 18 mm), about 15x slower there.
DynamicHoldOptions test_options() {
  DynamicHoldOptions o;
  o.duration = full_or_sanitized(0.1, 0.06);
  return o;
}

std::string finger_of(const std::string& link) { return link.substr(0, link.find('_')); }

void print(const DynamicHoldResult& r) {
  std::cout << "hold: mass " << r.object_mass << " kg, " << r.mesh_triangles << " triangles, "
            << r.hand_spheres << " spheres, settle " << r.settle_displacement * 1e3 << " mm in " << r.settle_steps
            << " steps, " << r.rebuilds << " rebuilds (" << r.mesh_rebuilds << " mesh), sim " << r.sim_time
            << " s, CPU " << r.cpu_ms << " ms, wall " << r.wall_ms << " ms\n";
  for (const auto& d : r.directions) {
    std::cout << "  g " << d.gravity_direction.transpose() << ": " << d.displacement * 1e3 << " mm, "
              << d.rotation * 180.0 / M_PI << " deg in " << d.sim_time << " s, " << d.steps << " steps, "
              << d.cpu_ms << " ms CPU"
              << (d.holds ? "" : "  (slips)") << "\n";
  }
}

TEST_F(DynamicHoldTest, PowerGraspOnCylinderHoldsInSixDirections) {
  const GraspResult grasp = power_grasp();
  ASSERT_TRUE(grasp.quality.force_closure);
  DynamicHoldResult r;
  const Status s = evaluate_dynamic_hold(hand_, *object_, grasp, test_options(), &r);
  ASSERT_TRUE(s.ok()) << s.to_string();
  print(r);
  ASSERT_EQ(r.directions.size(), 6u);
  for (const auto& d : r.directions) {
    EXPECT_TRUE(d.holds) << d.gravity_direction.transpose() << ": " << d.displacement << " m, "
                         << d.rotation << " rad";
    EXPECT_LT(d.displacement, 0.01);
    EXPECT_GT(d.steps, 0);
  }
  EXPECT_TRUE(r.holds);
  // Mass of the 64-gon prism at 500 kg/m^3.
  const double area = 0.5 * 64 * 0.03 * 0.03 * std::sin(2.0 * M_PI / 64);
  EXPECT_NEAR(r.object_mass, 500.0 * area * 0.15, 1e-9);
  EXPECT_NEAR(r.sim_time, test_options().settle_time + 6 * test_options().duration, 1e-9);
  EXPECT_FALSE(r.allowance_exceeded);
}

TEST_F(DynamicHoldTest, OpenHandDoesNotHold) {
  GraspResult grasp = power_grasp();
  grasp.final_joints = grasp.preshape_joints;  // no closing
  DynamicHoldOptions options = test_options();
  options.sim.torque_scale = 0.0;  // actuators off: the flat hand cannot grip
  options.gravity_directions = {-Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitX()};
  DynamicHoldResult r;
  const Status s = evaluate_dynamic_hold(hand_, *object_, grasp, options, &r);
  ASSERT_TRUE(s.ok()) << s.to_string();
  print(r);
  ASSERT_EQ(r.directions.size(), 2u);
  for (const auto& d : r.directions) {
    EXPECT_FALSE(d.holds);
    EXPECT_GT(d.displacement, 0.01);
  }
  EXPECT_FALSE(r.holds);
}

TEST_F(DynamicHoldTest, HeavyObjectSlipsOutOfThePowerGrasp) {
  // The same closed grasp on an 8.5 kg cylinder (20000 kg/m^3): its weight (83 N) along the axis
  // is far beyond what friction on the squeezing fingers (a few N) can carry.
  const GraspResult grasp = power_grasp();
  DynamicHoldOptions options = test_options();
  options.sim.object_density = 20000.0;
  options.gravity_directions = {-Eigen::Vector3d::UnitZ()};
  DynamicHoldResult r;
  const Status s = evaluate_dynamic_hold(hand_, *object_, grasp, options, &r);
  ASSERT_TRUE(s.ok()) << s.to_string();
  print(r);
  ASSERT_EQ(r.directions.size(), 1u);
  EXPECT_FALSE(r.directions[0].holds);
  EXPECT_GE(r.directions[0].displacement, 0.01);
  EXPECT_LT(r.directions[0].sim_time, options.duration);  // stopped once it failed
  EXPECT_FALSE(r.holds);
}

TEST_F(DynamicHoldTest, OpenOrNonManifoldMeshIsRefused) {
  const GraspResult grasp = power_grasp();
  TriangleMesh open = mesh_;
  open.faces.pop_back();
  GraspObject open_object(open, Eigen::Vector3d(0, 0, 0.075), 0.0822);
  DynamicHoldResult r;
  Status s = evaluate_dynamic_hold(hand_, open_object, grasp, DynamicHoldOptions(), &r);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("open"), std::string::npos) << s.message();

  TriangleMesh doubled = mesh_;
  doubled.faces.push_back(mesh_.faces.front());
  GraspObject doubled_object(doubled, Eigen::Vector3d(0, 0, 0.075), 0.0822);
  s = evaluate_dynamic_hold(hand_, doubled_object, grasp, DynamicHoldOptions(), &r);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);

  TriangleMesh inverted = mesh_;
  for (auto& f : inverted.faces) std::swap(f[1], f[2]);
  GraspObject inverted_object(inverted, Eigen::Vector3d(0, 0, 0.075), 0.0822);
  s = evaluate_dynamic_hold(hand_, inverted_object, grasp, DynamicHoldOptions(), &r);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);

  DynamicClosingResult c;
  s = close_dynamically(hand_, open_object, grasp, DynamicClosingOptions(), &c);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);

  GraspResult short_grasp = grasp;
  short_grasp.final_joints.pop_back();
  s = evaluate_dynamic_hold(hand_, *object_, short_grasp, DynamicHoldOptions(), &r);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);

  DynamicHoldOptions bad;
  bad.sim.object_density = -1.0;
  EXPECT_THROW(evaluate_dynamic_hold(hand_, *object_, grasp, bad, &r), std::invalid_argument);
  DynamicHoldOptions bad_margin;
  bad_margin.sim.mesh_margin = 0.5 * bad_margin.sim.sphere_margin;
  EXPECT_THROW(evaluate_dynamic_hold(hand_, *object_, grasp, bad_margin, &r), std::invalid_argument);
}

TEST_F(DynamicHoldTest, DynamicClosingWrapsLikeKinematicClosing) {
  const GraspResult grasp = power_grasp();
  DynamicClosingResult r;
  DynamicClosingOptions options;  // test runtime: at most 0.15 s, spheres within 3 cm of the object
  options.max_time = 0.15;
  options.sphere_margin = 0.03;
  const Status s = close_dynamically(hand_, *object_, grasp, options, &r);
  ASSERT_TRUE(s.ok()) << s.to_string();
  std::cout << "closing: sim " << r.sim_time << " s, " << r.steps << " steps, wall " << r.wall_ms
            << " ms, settled " << r.settled << ", object moved " << r.object_displacement * 1e3
            << " mm\n";
  ASSERT_EQ(r.final_joints.size(), grasp.final_joints.size());
  for (std::size_t i = 0; i < r.final_joints.size(); ++i) {
    std::cout << "  " << grasp.joint_names[i] << ": kinematic " << grasp.final_joints[i] << ", dynamic "
              << r.final_joints[i] << "\n";
  }
  std::set<std::string> fingers;
  for (const auto& c : r.contacts) {
    fingers.insert(finger_of(c.link));
    std::cout << "  contact " << c.link << " at " << c.position.transpose() << "\n";
  }
  EXPECT_TRUE(fingers.count("thumb"));
  int others = 0;
  for (const char* f : {"index", "middle", "ring", "pinky"}) others += static_cast<int>(fingers.count(f));
  EXPECT_GE(others, 3);
  const GraspQuality q = evaluate_grasp_quality(r.contacts, object_->center_of_mass(), object_->max_radius());
  std::cout << "  epsilon dynamic " << q.epsilon << ", kinematic " << grasp.quality.epsilon << "\n";
  EXPECT_TRUE(q.force_closure);
}

}  // namespace
}  // namespace medial_grasp
