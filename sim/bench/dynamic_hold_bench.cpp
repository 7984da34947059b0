// Bench and command-line path of the dynamic hold test (issue 6, "Beyond the paper"): runs
// evaluate_dynamic_hold() with the documented defaults (1 s per gravity direction, six directions)
// or with options given as key=value arguments, and prints one row per direction plus a summary.
//   dynamic_hold_bench [key=value ...]
// keys: object=cylinder|salt_can  grasp=power|open|pinch  cylinder_radius (0.03 m)
//       target_shift (of the power grasp's target along y, towards the fingertips) duration settle accuracy max_step
//       margin mesh_margin ratio spacing radius density torque dirs (1..6) stiffness dissipation
//       vt (Stribeck transition velocity) joint_damping limit_stiffness rebuild (fraction)
//       integrator=rkm|cpodes stop=1|0 (end a direction once it fails)
// e.g. /tmp/b/medial_grasp_sim/dynamic_hold_bench                 (the documented 1 s criterion)
//      /tmp/b/medial_grasp_sim/dynamic_hold_bench grasp=open duration=0.1
// grasp=power: the executor's side power grasp (Pd = -x at mid height, roll pi/2); open: the same
// pose with the preshape joints and the actuators off; pinch: the precision preshape closed by
// the executor (thumb, index and middle) from the top.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include "../test/test_shapes.hpp"
#include "medial_grasp/perception/paper_objects.hpp"
#include "medial_grasp/perception/surface_sampler.hpp"
#include "medial_grasp/sim/dynamic_hold.hpp"
#include "medial_grasp/sim/grasp_executor.hpp"

int main(int argc, char** argv) {
  using namespace medial_grasp;
  std::map<std::string, std::string> args;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "error: argument '%s' is not key=value\n", a.c_str());
      return 2;
    }
    args[a.substr(0, eq)] = a.substr(eq + 1);
  }
  auto num = [&](const char* key, double fallback) {
    const auto it = args.find(key);
    if (it == args.end()) return fallback;
    char* end = nullptr;
    const double v = std::strtod(it->second.c_str(), &end);
    if (end == it->second.c_str() || *end != '\0') {
      std::fprintf(stderr, "error: %s=%s is not a number\n", key, it->second.c_str());
      std::exit(2);
    }
    return v;
  };
  auto str = [&](const char* key, const char* fallback) {
    const auto it = args.find(key);
    return it == args.end() ? std::string(fallback) : it->second;
  };

  HandModel hand;
  Status s = HandModel::load_builtin("armar3_right", &hand);
  if (!s.ok()) {
    std::fprintf(stderr, "error: %s\n", s.to_string().c_str());
    return 2;
  }
  const std::string object_name = str("object", "cylinder");
  std::unique_ptr<GraspObject> object;
  Eigen::Vector3d target(0, 0, 0.075);
  if (object_name == "cylinder") {
    const double radius = num("cylinder_radius", 0.03);
    if (!(radius > 0.0 && radius <= 0.1)) {
      std::fprintf(stderr, "error: cylinder_radius must be in (0, 0.1] m\n");
      return 2;
    }
    object = std::make_unique<GraspObject>(test::cylinder_mesh(radius, 0.15), Eigen::Vector3d(0, 0, 0.075),
                                           radius == 0.03 ? 0.0822 : std::hypot(radius, 0.075), "cylinder");
  } else if (is_paper_object(object_name)) {
    const PaperObject paper = paper_object(object_name);
    SamplingOptions sampling;
    sampling.resolution = paper.resolution;
    const SurfaceSamples samples = sample_surface(paper.mesh, sampling);
    object = std::make_unique<GraspObject>(paper.mesh, samples.center_of_mass, samples.max_radius, object_name);
    target = samples.center_of_mass;
  } else {
    std::fprintf(stderr, "error: unknown object '%s' (cylinder or a paper object)\n", object_name.c_str());
    return 2;
  }

  const std::string grasp_kind = str("grasp", "power");
  GraspCandidate c;
  c.id = 7;
  c.approach_O = Eigen::Vector3d(-1, 0, 0);
  c.target_O = target + num("target_shift", 0.0) * Eigen::Vector3d::UnitY();
  c.roll = M_PI / 2;
  c.preshape = "power";
  if (grasp_kind == "pinch") {
    c.approach_O = Eigen::Vector3d(0, 0, -1);
    c.roll = 0.0;
    c.preshape = "precision";
  } else if (grasp_kind != "power" && grasp_kind != "open") {
    std::fprintf(stderr, "error: unknown grasp '%s' (power, open, pinch)\n", grasp_kind.c_str());
    return 2;
  }
  GraspExecutor executor(hand, *object);
  GraspResult grasp = executor.execute(c);

  DynamicHoldOptions o;
  o.duration = num("duration", o.duration);
  o.settle_time = num("settle", o.settle_time);
  o.sim.accuracy = num("accuracy", o.sim.accuracy);
  o.sim.max_step = num("max_step", o.sim.max_step);
  o.sim.sphere_margin = num("margin", o.sim.sphere_margin);
  o.sim.mesh_margin = num("mesh_margin", o.sim.mesh_margin);
  o.sim.mesh_edge_ratio = num("ratio", o.sim.mesh_edge_ratio);
  o.sim.sphere_spacing = num("spacing", o.sim.sphere_spacing);
  o.sim.max_sphere_radius = num("radius", o.sim.max_sphere_radius);
  o.sim.object_density = num("density", o.sim.object_density);
  o.sim.torque_scale = num("torque", o.sim.torque_scale);
  o.sim.contact_stiffness = num("stiffness", o.sim.contact_stiffness);
  o.sim.contact_dissipation = num("dissipation", o.sim.contact_dissipation);
  o.sim.transition_velocity = num("vt", o.sim.transition_velocity);
  o.sim.rebuild_fraction = num("rebuild", o.sim.rebuild_fraction);
  const std::string integrator = str("integrator", "rkm");
  if (integrator == "cpodes") {
    o.sim.integrator = DynamicIntegrator::kCPodes;
  } else if (integrator != "rkm") {
    std::fprintf(stderr, "error: unknown integrator '%s' (rkm, cpodes)\n", integrator.c_str());
    return 2;
  }
  o.stop_on_failure = num("stop", 1.0) != 0.0;
  o.sim.joint_damping = num("joint_damping", o.sim.joint_damping);
  o.sim.limit_stiffness = num("limit_stiffness", o.sim.limit_stiffness);
  if (grasp_kind == "open") {
    grasp.final_joints = grasp.preshape_joints;
    o.sim.torque_scale = 0.0;
  }
  const int dirs = static_cast<int>(num("dirs", 6));
  if (dirs < 1 || dirs > 6) {
    std::fprintf(stderr, "error: dirs must be in 1..6\n");
    return 2;
  }
  o.gravity_directions.resize(static_cast<std::size_t>(dirs));

  std::printf("object %s, grasp %s (%zu contacts, epsilon %.4f, FC %d)\n", object_name.c_str(), grasp_kind.c_str(),
              grasp.contacts.size(), grasp.quality.epsilon, grasp.quality.force_closure ? 1 : 0);
  std::printf("options: duration %g s, settle %g s, accuracy %g, max_step %g s, margin %g m, edge ratio %g, spacing %g, "
              "radius %g m, density %g kg/m^3, torque x%g, stiffness %g, dissipation %g, friction %g/%g\n",
              o.duration, o.settle_time, o.sim.accuracy, o.sim.max_step, o.sim.sphere_margin, o.sim.mesh_edge_ratio,
              o.sim.sphere_spacing, o.sim.max_sphere_radius, o.sim.object_density, o.sim.torque_scale,
              o.sim.contact_stiffness, o.sim.contact_dissipation, o.sim.static_friction, o.sim.dynamic_friction);
  std::fflush(stdout);
  DynamicHoldResult r;
  s = evaluate_dynamic_hold(hand, *object, grasp, o, &r);
  if (!s.ok()) {
    std::fprintf(stderr, "error: %s\n", s.to_string().c_str());
    return 1;
  }
  std::printf("model: mass %.4f kg, %d triangles, %d spheres; CPU ms: build %.0f, settle %.0f (%.2f mm, %d steps), "
              "rebuilds %.0f (%d, %d with a new mesh)\n",
              r.object_mass, r.mesh_triangles, r.hand_spheres, r.build_cpu_ms, r.settle_cpu_ms,
              r.settle_displacement * 1e3, r.settle_steps, r.rebuild_cpu_ms, r.rebuilds, r.mesh_rebuilds);
  std::printf("| gravity | displacement mm | rotation deg | holds | sim s | steps | realizations | rebuilds | CPU ms | wall ms |\n"
              "|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& d : r.directions) {
    std::printf("| %+.0f %+.0f %+.0f | %.3f | %.3f | %s | %.2f | %d | %d | %d | %.0f | %.0f |\n", d.gravity_direction.x(),
                d.gravity_direction.y(), d.gravity_direction.z(), d.displacement * 1e3, d.rotation * 180.0 / M_PI,
                d.holds ? "yes" : "no", d.sim_time, d.steps, d.realizations, d.rebuilds, d.cpu_ms, d.wall_ms);
  }
  std::printf("holds %s%s; simulated %.3f s in %.0f ms CPU (%.2f s CPU per simulated s), %.0f ms wall\n",
              r.holds ? "yes" : "no", r.allowance_exceeded ? " (ALLOWANCE EXCEEDED)" : "", r.sim_time, r.cpu_ms,
              r.cpu_ms / 1e3 / r.sim_time, r.wall_ms);
  return r.holds ? 0 : 3;
}
