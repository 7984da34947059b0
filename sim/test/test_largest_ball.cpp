// The ARMAR-III hand's largest graspable diameter, measured with the project's own simulation
// (issue 5: heuristic 7 compares widths with "the diameter of the biggest ball our hand can stably
// grasp"; the fact sheet gives only an estimate, 0.10 m, from a planar closing model). Cylinders
// (0.20 m long) and spheres of increasing diameter, executed as the paper's evaluator does: power
// preshape, palm normal along Pd = -x, the palm centre travelling on the line through the axis or
// centre until first contact, d_back 0 and 0.025 m, fingers closing in the cross-section's plane
// (roll pi/2 and its flip -pi/2). A diameter is graspable when one of these four grasps is force
// closure (epsilon > 0) with the thumb and all four fingers touching.
//
// Measured 2026-12-18 (the tables are printed): cylinders 0.06-0.10 all graspable (epsilon
// 0.09-0.17 at d_back 0, 0.026-0.062 at 0.025), 0.101 and wider never force closure: the thumb, which sticks 0.135 m out
// of the palm at j0 = 0 and lies 0.051 m from the palm centre towards the wrist, lands on the
// object first and the fingers close short of it (0.101: thumb, index and middle touch, no
// closure; from 0.102 the thumb alone). Spheres: the same cut between 0.100 and 0.101 (below
// 0.10 the pinky, 0.073 m across the finger row from the index, cannot reach the sphere, but the
// grasps are force closure). So the companion file's 0.10 m is the measured figure, to 1 mm.
// The cut comes from where the palm centre sits (HandDescription::palm_center_H, z = 0.12), not
// from the fingers: with the approach line 0.03 m further along the fingers the same hand
// envelops cylinders up to 0.15 m (LargestBall.ApproachLineFurtherAlongTheFingersWidensTheGrasp).
// Largest enveloped cylinder against the palm centre's z (5 mm diameter steps, same grasps):
// 0.12 -> 0.100, 0.13 -> 0.120, 0.135 -> 0.130, 0.14 -> 0.135, 0.15 and 0.16 -> 0.155; in 1 mm
// steps, cylinder / sphere: 0.135 -> 0.130 / 0.128, 0.15 -> 0.155 / 0.154 (2026-12-18, the
// companion file's z edited; the palm centre stays at 0.12, see its palm_center_note).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "medial_grasp/sim/grasp_executor.hpp"
#include "test_shapes.hpp"

namespace medial_grasp {
namespace {

const std::string kModels = MEDIAL_GRASP_MODELS_SOURCE_DIR;

/// Diameters swept [m]: 0.06 to 0.16 in 1 cm steps, and 0.101 just above the measured limit.
std::vector<double> diameters() {
  std::vector<double> d;
  for (int k = 6; k <= 16; ++k) d.push_back(0.01 * k);
  d.push_back(0.101);
  std::sort(d.begin(), d.end());
  return d;
}

struct Outcome {
  /// Some grasp is force closure.
  bool force_closure = false;
  /// Some grasp is force closure with the thumb and all four fingers touching.
  bool enveloping = false;
  /// Every one of the four grasps is force closure.
  bool always_force_closure = true;
  /// Per grasp (roll, d_back): FC flag, epsilon, fingers touching.
  std::string detail;
};

std::string finger_of(const std::string& link) { return link.substr(0, link.find('_')); }

/// Executes the four grasps (roll +-pi/2, d_back 0 / 0.025) on `object`, approaching along -x
/// with the palm centre on the line through `axis_point` + `shift` * (finger direction).
Outcome grasp(const HandModel& hand, const GraspObject& object, const Eigen::Vector3d& axis_point,
              double shift = 0.0, ApproachConvention convention = ApproachConvention::kPalmNormal) {
  ExecutorOptions options;
  options.convention = convention;
  GraspExecutor executor(hand, object, options);
  Outcome out;
  for (double roll : {M_PI / 2, -M_PI / 2}) {
    for (double d_back : {0.0, 0.025}) {
      GraspCandidate c;
      c.approach_O = Eigen::Vector3d(-1, 0, 0);
      c.roll = roll;
      const Eigen::Vector3d finger =
          executor.hand_orientation(c.approach_O, roll) * hand.description().finger_direction_H;
      // Moving the line towards the wrist puts the axis further along the fingers.
      c.target_O = axis_point - shift * finger;
      c.preshape = "power";
      c.d_back = d_back;
      const GraspResult r = executor.execute(c);
      std::set<std::string> fingers;
      for (const auto& k : r.contacts) fingers.insert(finger_of(k.link));
      bool all = true;
      std::string touching;
      for (const char* f : {"thumb", "index", "middle", "ring", "pinky"}) {
        const bool t = fingers.count(f) > 0;
        all &= t;
        touching += t ? f[0] : '-';
      }
      out.force_closure |= r.quality.force_closure;
      out.enveloping |= r.quality.force_closure && all;
      out.always_force_closure &= r.quality.force_closure;
      char buf[64];
      std::snprintf(buf, sizeof buf, " | %s %.4f %s", r.quality.force_closure ? "FC" : "no",
                    r.quality.epsilon, touching.c_str());
      out.detail += buf;
    }
  }
  return out;
}

Outcome grasp_cylinder(const HandModel& hand, double diameter, double shift = 0.0,
                       ApproachConvention convention = ApproachConvention::kPalmNormal) {
  const double h = 0.20;
  const TriangleMesh mesh = test::cylinder_mesh(0.5 * diameter, h, 0.0, 96);
  const GraspObject object(mesh, Eigen::Vector3d(0, 0, 0.5 * h), std::hypot(0.5 * diameter, 0.5 * h),
                           "cylinder");
  return grasp(hand, object, Eigen::Vector3d(0, 0, 0.5 * h), shift, convention);
}

Outcome grasp_sphere(const HandModel& hand, double diameter,
                     ApproachConvention convention = ApproachConvention::kPalmNormal) {
  const Eigen::Vector3d c(0, 0, 0.1);
  const GraspObject object(test::sphere_mesh(0.5 * diameter, c, 32, 64), c, 0.5 * diameter, "sphere");
  return grasp(hand, object, c, 0.0, convention);
}

/// Largest diameter with an enveloping force-closure grasp (0 if none).
double largest_enveloped(const std::vector<double>& d, const std::vector<Outcome>& o) {
  double largest = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (o[i].enveloping) largest = d[i];
  }
  return largest;
}

/// Largest diameter up to which (in sweep order) every one of the four grasps is force closure.
double largest_always_closed(const std::vector<double>& d, const std::vector<Outcome>& o) {
  double largest = 0.0;
  for (std::size_t i = 0; i < d.size() && o[i].always_force_closure; ++i) largest = d[i];
  return largest;
}

void print(const char* shape, const std::vector<double>& d, const std::vector<Outcome>& o) {
  std::printf("%s: diameter | FC with thumb and four fingers | per grasp (roll +pi/2 d_back 0, "
              "0.025; roll -pi/2 d_back 0, 0.025): FC, epsilon, touching (t i m r p)\n", shape);
  for (std::size_t i = 0; i < d.size(); ++i) {
    std::printf("  %.3f | %s%s\n", d[i], o[i].enveloping ? "yes" : "no ", o[i].detail.c_str());
  }
}

class LargestBall : public ::testing::Test {
 protected:
  void SetUp() override {
    const Status s = HandModel::load(kModels + "/armar3_hand.hand.json", &hand_);
    ASSERT_TRUE(s.ok()) << s.to_string();
  }
  HandModel hand_;
};

/// Grasps one shape at every diameter of diameters(), prints the table and returns the outcomes.
template <typename GraspShape>
std::vector<Outcome> sweep(const char* shape, const std::vector<double>& d, GraspShape grasp_shape) {
  std::vector<Outcome> o;
  for (double diameter : d) o.push_back(grasp_shape(diameter));
  print(shape, d, o);
  return o;
}

TEST_F(LargestBall, CylinderSweepMatchesTheCompanionFile) {
  const std::vector<double> d = diameters();
  const std::vector<Outcome> o = sweep("cylinder", d, [&](double diameter) { return grasp_cylinder(hand_, diameter); });
  const double largest = largest_enveloped(d, o);
  EXPECT_NEAR(largest, hand_.spec().largest_ball_diameter, 1e-9);
  for (std::size_t i = 0; i < d.size(); ++i) {
    // Every diameter up to the limit is enveloped, none above it is even force closure.
    if (d[i] <= largest) {
      EXPECT_TRUE(o[i].enveloping) << d[i];
    } else {
      EXPECT_FALSE(o[i].force_closure) << d[i];
    }
  }
}

TEST_F(LargestBall, SphereSweepMatchesTheCompanionFile) {
  const std::vector<double> d = diameters();
  const std::vector<Outcome> o = sweep("sphere", d, [&](double diameter) { return grasp_sphere(hand_, diameter); });
  const double largest = largest_enveloped(d, o);
  EXPECT_NEAR(largest, hand_.spec().largest_ball_diameter, 1e-9);
  for (std::size_t i = 0; i < d.size(); ++i) {
    // Smaller spheres are force closure (the pinky may miss them), none above the limit.
    EXPECT_EQ(o[i].force_closure, d[i] <= largest) << d[i];
  }
}

TEST_F(LargestBall, ApproachLineFurtherAlongTheFingersWidensTheGrasp) {
  // The palm centre's line 0.03 m further along the fingers (palm centre z = 0.15 instead of
  // 0.12): the thumb clears the object and cylinders up to 0.15 m are enveloped (measured
  // 2026-12-18: epsilon 0.0085-0.057; from 0.14 only the d_back = 0.025 grasps close).
  const std::vector<double> d{0.10, 0.12, 0.14, 0.15};
  std::vector<Outcome> o;
  for (double diameter : d) o.push_back(grasp_cylinder(hand_, diameter, 0.03));
  print("cylinder, approach line shifted 0.03 m along the fingers", d, o);
  for (std::size_t i = 0; i < d.size(); ++i) EXPECT_TRUE(o[i].enveloping) << d[i];
}

TEST_F(LargestBall, EveryTestGraspClosesUpToTheCompanionFigureWithThePalmNormal) {
  // The stricter reading (all four grasps force closure, both d_back values, rather than one
  // enveloping) gives the same 0.100 m with the palm normal, so both figures of the companion file
  // (this one and gcp_largest_ball_diameter) follow one rule.
  const std::vector<double> d = diameters();
  const std::vector<Outcome> c = sweep("cylinder", d, [&](double diameter) { return grasp_cylinder(hand_, diameter); });
  const std::vector<Outcome> s = sweep("sphere", d, [&](double diameter) { return grasp_sphere(hand_, diameter); });
  const double cylinders = largest_always_closed(d, c), spheres = largest_always_closed(d, s);
  std::printf("palm normal: every grasp closes on cylinders up to %.3f, spheres up to %.3f\n", cylinders, spheres);
  EXPECT_NEAR(std::min(cylinders, spheres), hand_.description().largest_ball_diameter, 1e-9);
}

TEST_F(LargestBall, GcpFrameClosesUpToItsCompanionFigure) {
  // The gcp frame moved along the approach (ApproachConvention::kGraspCenterPoint). Measured
  // 2026-12-22: every grasp closes on cylinders up to 0.118 m and spheres up to 0.125 m; from
  // 0.119 m the cylinder's d_back = 0 grasps fail while the d_back = 0.025 m ones close up to
  // 0.164 m (spheres 0.161 m) with epsilon 0.0005-0.007 near that cut.
  std::vector<double> d;
  for (int k = 6; k <= 11; ++k) d.push_back(0.01 * k);
  for (int k = 111; k <= 126; ++k) d.push_back(0.001 * k);
  d.push_back(0.16);
  const auto gcp = ApproachConvention::kGraspCenterPoint;
  const std::vector<Outcome> c = sweep("cylinder, gcp frame", d, [&](double diameter) { return grasp_cylinder(hand_, diameter, 0.0, gcp); });
  const std::vector<Outcome> s = sweep("sphere, gcp frame", d, [&](double diameter) { return grasp_sphere(hand_, diameter, gcp); });
  const double cylinders = largest_always_closed(d, c), spheres = largest_always_closed(d, s);
  std::printf("gcp frame: every grasp closes on cylinders up to %.3f, spheres up to %.3f\n", cylinders, spheres);
  EXPECT_NEAR(std::min(cylinders, spheres), hand_.description().gcp_largest_ball_diameter, 1e-9);
  // Wider than the palm normal's ball: the thumb no longer lands first.
  EXPECT_GT(hand_.description().gcp_largest_ball_diameter, hand_.description().largest_ball_diameter);
}

}  // namespace
}  // namespace medial_grasp
