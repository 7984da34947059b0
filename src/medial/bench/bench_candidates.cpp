// Bench (not a test): per paper object, the slice analysis (slices, clusters by class), the
// medial planner's candidates by heuristic, the grid planner and the surface-normal baseline,
// with stage times, next to the paper's Table I.
// Usage: bench_candidates [--densify N] [--axis x|y|z|auto] [object ...]; --densify N samples the
// surface for the medial axis at rho / N (the slice thresholds keep rho), default 1; --axis slices
// along an object axis or along every principal axis (default z, the support plane);
// --min-angle D: object-angle filter of the medial axis in degrees (default 0: the whole axis);
// --ball D: the hand's largest graspable ball diameter [m] for heuristic 7 (default: HandSpec's).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <string>
#include <vector>

#include "medial_grasp/medial/candidate_generator.hpp"
#include "medial_grasp/medial/grid_planner.hpp"
#include "medial_grasp/medial/medial_axis.hpp"
#include "medial_grasp/medial/slice_analysis.hpp"
#include "medial_grasp/medial/surface_normal_planner.hpp"
#include "medial_grasp/perception/paper_objects.hpp"
#include "medial_grasp/perception/surface_sampler.hpp"

using namespace medial_grasp;

namespace {
double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
std::size_t of(const CandidateSet& s, Heuristic h) {
  auto it = s.by_heuristic.find(h);
  return it == s.by_heuristic.end() ? 0 : it->second;
}
double stage(const CandidateSet& s, const char* name) {
  auto it = s.stage_seconds.find(name);
  return it == s.stage_seconds.end() ? 0.0 : it->second;
}
}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> names;
  double densify = 1.0;
  std::string axis_name = "z";
  double min_angle_deg = 0.0;
  double ball = HandSpec().largest_ball_diameter;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--min-angle" && i + 1 < argc) {
      min_angle_deg = std::atof(argv[++i]);
    } else if (arg == "--ball" && i + 1 < argc) {
      ball = std::atof(argv[++i]);
    } else if (arg == "--axis" && i + 1 < argc) {
      axis_name = argv[++i];
    } else if (arg == "--densify" && i + 1 < argc) {
      densify = std::max(1.0, std::atof(argv[++i]));
    } else {
      names.push_back(arg);
    }
  }
  if (names.empty()) names = paper_object_names();
  HandSpec hand;
  hand.name = "armar3_right";
  hand.preshapes = {"parallel", "power", "precision", "spherical"};
  hand.largest_ball_diameter = ball;
  std::printf("%-14s %6s %7s %6s | %4s %4s %4s %4s %4s %4s | %5s %5s %5s %5s %5s %5s | %6s %6s %5s | "
              "%6s %6s %5s | %6s %6s | %s\n",
              "object", "balls", "slices", "clust", "circ", "swr", "star", "pref", "sym", "uncl",
              "h1", "h2", "h3", "h4", "h5", "h6", "ours", "paper", "size-", "grid", "size-", "", "base",
              "paper", "times slice/mst/class/gen/filter/base [ms]");
  for (const auto& name : names) {
    const PaperObject object = paper_object(name);
    const MeshQuery query(object.mesh);
    SamplingOptions sampling;
    sampling.resolution = object.resolution / densify;
    const SurfaceSamples samples = sample_surface(query, sampling);
    // The slice planner analyses the whole medial axis (the paper's Tight Cocone output, edge
    // sheets included); the grid planner applies its own 120° object-angle filter.
    MedialAxisOptions medial_options;
    medial_options.min_object_angle = min_angle_deg * M_PI / 180.0;
    const MedialAxisResult medial = compute_medial_axis(samples, &query, medial_options);
    if (!medial.status.ok()) {
      std::printf("%-14s medial axis failed: %s\n", name.c_str(), medial.status.to_string().c_str());
      continue;
    }
    MedialPlannerOptions options;
    options.slicing.rho = object.resolution;
    if (axis_name == "x") options.slicing.axis = Eigen::Vector3d::UnitX();
    if (axis_name == "y") options.slicing.axis = Eigen::Vector3d::UnitY();
    options.automatic_axes = axis_name == "auto";
    options.generation.d_back = object.d_back;
    options.generation.handle_d_back = object.handle_d_back;
    options.generation.handle_box_min = object.handle_box_min;
    options.generation.handle_box_max = object.handle_box_max;
    const SliceAnalysis analysis = analyze_slices(medial.axis, options.slicing);
    std::size_t clusters = 0;
    for (const auto& s : analysis.slices) clusters += s.clusters.size();
    const CandidateSet ours = plan_medial_grasps(medial.axis, hand, &query, options);
    GridPlannerOptions grid_options;
    grid_options.d_back = object.d_back;
    const CandidateSet grid = plan_grid_grasps(medial.axis, hand, &query, grid_options);
    SurfaceNormalPlannerOptions base_options;
    base_options.spacing = object.resolution;
    const auto t0 = std::chrono::steady_clock::now();
    const CandidateSet base = plan_surface_normal_grasps(query, hand, base_options);
    const double base_s = since(t0);
    const auto& k = analysis.class_counts;
    std::printf("%-14s %6zu %7zu %6zu | %4zu %4zu %4zu %4zu %4zu %4zu | %5zu %5zu %5zu %5zu %5zu %5zu | "
                "%6zu %6d %5zu | %6zu %6zu %5s | %6zu %6d | %.1f/%.1f/%.1f/%.1f/%.1f/%.1f\n",
                name.c_str(), medial.axis.size(), analysis.slices.size(), clusters, k[0], k[1], k[2],
                k[3], k[4], k[5], of(ours, Heuristic::kPreferenceDirection), of(ours, Heuristic::kStar),
                of(ours, Heuristic::kSymmetryAxis), of(ours, Heuristic::kCircle),
                of(ours, Heuristic::kTwoClusters), of(ours, Heuristic::kTopBottom),
                ours.candidates.size(), object.paper_medial_candidates, ours.filtered_by_size,
                grid.candidates.size(), grid.filtered_by_size, "", base.candidates.size(),
                object.paper_baseline_candidates, 1e3 * stage(ours, "slicing"), 1e3 * stage(ours, "mst"),
                1e3 * stage(ours, "classification"), 1e3 * stage(ours, "generation"),
                1e3 * stage(ours, "size_filter"), 1e3 * base_s);
    if (names.size() == 1) {
      for (const auto& s : analysis.slices) {
        std::printf("  slice %3d:", s.index);
        for (const auto& c : s.clusters) {
          std::printf(" [%s n=%zu B=%zu A=%.5f dmin=%.3f hr=%.3f br=%zu sp=%zu]",
                      slice_structure_name(c.structure), c.points.size(), c.boundary.size(),
                      c.hull_area, c.d_min_cog, c.hull_radius, c.branching_vertices.size(),
                      c.spikes.size());
        }
        std::printf("\n");
      }
    }
  }
  return 0;
}
