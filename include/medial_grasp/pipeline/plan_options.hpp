#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "medial_grasp/medial/candidate_generator.hpp"
#include "medial_grasp/medial/medial_axis.hpp"
#include "medial_grasp/sim/approach_convention.hpp"

namespace medial_grasp {

/// Which candidate generator feeds the evaluator (all share the same evaluator, Table I).
enum class PlannerKind {
  kMedial,         ///< The paper's slices of the medial axis (§II-C, §II-D).
  kGrid,           ///< Grid of medial spheres with local symmetry (Przybylski et al., IROS 2011).
  kSurfaceNormal,  ///< Surface-normal sampling baseline (Berenson et al.; the paper's comparison).
};

/// "medial", "grid" or "surface-normal".
const char* planner_kind_name(PlannerKind kind);
/// Parses a planner name; false when unknown.
bool parse_planner_kind(const std::string& name, PlannerKind* kind);

/// Default PlanOptions::map_smoothing: Taubin passes over an occupancy map's voxel boundary.
inline constexpr int kDefaultMapSmoothing = 30;

/// Every parameter of one plan, with the paper's defaults. Lengths in metres after the unit scale.
/// Optional fields left empty take the built-in object's paper setting or the derived default
/// given in their comment.
struct PlanOptions {
  /// Mesh file (OBJ, STL, PLY, OFF), OctoMap file (.bt, .ot) or built-in object name.
  std::string object;
  /// Candidate generator.
  PlannerKind planner = PlannerKind::kMedial;
  /// Hand URDF with its companion file; empty: the ARMAR-III hand shipped with medial_grasp_sim.
  std::string hand_urdf;
  /// Use the left hand (mirror image) instead of the right one.
  bool left_hand = false;

  // --- §II-A sampling -----------------------------------------------------------------------
  /// Ray spacing rho [m] (paper: 0.01; the salad bowl 0.02). Empty: the object's paper setting.
  std::optional<double> resolution;
  /// Scale from file units to metres (1 for metres, 0.001 for millimetres).
  double unit_scale = 1.0;
  /// Support plane normal in the file's frame: "x", "y", "z", "-x", "-y" or "-z".
  std::string up = "z";
  /// Sub-cell jitter of the ray origins (avoids cocircular Delaunay cells).
  bool jitter = true;
  /// Extra rays for objects with openings: "auto", "on" or "off".
  std::string opening = "auto";

  // --- §II-C slice analysis -----------------------------------------------------------------
  /// Hull point count of a circle (paper k1 = 40).
  double k1 = 40.0;
  /// Point count ratio of the circle rule (paper k2 = 10).
  double k2 = 10.0;
  /// Area constant of the hull rules [m^2] (paper k3 = 0.0001).
  double k3 = 0.0001;
  /// d_thresh of the symmetry-axis rule [m]; empty: 5 rho (paper).
  std::optional<double> d_thresh;
  /// MST edges longer than d_cut split clusters [m]; empty: 5 rho (paper).
  std::optional<double> d_cut;
  /// Distance between slice planes [m]; empty: rho (paper).
  std::optional<double> slice_spacing;
  /// Object-angle floor of the medial balls the slice planner analyses [rad], in [0, pi]; default
  /// kSlicePlannerMinObjectAngle (90°: box edges stay, noise goes; see there for the measurement).
  /// 0 keeps every ball that meets the medial condition, as the paper's Tight Cocone output. The
  /// grid planner applies its own 120°.
  double min_object_angle = kSlicePlannerMinObjectAngle;

  // --- §II-D and §III candidates ------------------------------------------------------------
  /// Back-off distances after first contact [m]; empty: the object's paper setting, else {0, 0.025}.
  std::vector<double> d_back;
  /// Medial planner, heuristic 7's placement: rest objects narrower than the hand's thumb-side room
  /// against the thumb (palm normal approach only; CandidateGeneratorOptions::rest_against_thumb).
  /// False keeps every target on its structure.
  bool rest_against_thumb = true;
  /// Medial planner, heuristic 7's placement: place sections shallower than the hand's pinch_width
  /// (for the approach convention used) towards the fingertips, where the thumb presses them
  /// against the fingers (CandidateGeneratorOptions::pinch_thin_objects; our extension, issue 10).
  bool pinch_thin_objects = true;
  /// Gap between the thumb's pad and an object rested against it [m], finite and >= 0
  /// (CandidateGeneratorOptions::thumb_clearance).
  double thumb_clearance = kThumbClearance;
  /// Medial planner, heuristic 7's thumb side: drop a roll whose straight thumb would meet the
  /// object where its flipped twin's would not (palm normal approach only;
  /// CandidateGeneratorOptions::choose_thumb_side). False keeps both rolls.
  bool choose_thumb_side = true;
  /// Medial planner, heuristic 2: judge a three-spike star's symmetry on the spikes averaged over
  /// adjacent planes (CandidateGeneratorOptions::star_symmetry_over_adjacent_planes). False judges
  /// each plane's spikes alone.
  bool star_symmetry_over_adjacent_planes = true;
  /// Medial planner, heuristic 7 for the top and bottom grasps along the axis: compare their width
  /// with the largest end face the hand closes on in their preshape under the approach convention
  /// (HandSpec::end_face_limit(), CandidateGeneratorOptions::end_face_limit). False compares them
  /// with the largest ball, as every other grasp.
  bool end_face_limit = true;
  /// Medial planner: also slice a lying elongated object along its long axis and merge those
  /// planes' candidates (lying_long_axis(), MedialPlannerOptions::long_axis; our extension, issue
  /// 10). Upright and round objects, every paper object and real scan among them, give no such
  /// axis and are planned as without it. The recorded slices are the support planes' alone.
  bool long_axis_slicing = true;
  /// Medial planner: an object whose medial axis is a sheet parallel to the support (lying flat:
  /// lying_flat_axes()) is also grasped from above across and along the sheet
  /// (CandidateGeneratorOptions::flat_top_grasps; our extension of heuristic 6, issue 10). Other
  /// objects are planned as without it.
  bool flat_top_grasps = true;
  /// Number of roll angles alpha_k = 0.125 pi k of the baseline (paper eq. 1: 8).
  int rolls = 8;
  /// Ray spacing of the surface-normal baseline [m]; empty: the paper's 0.01 (0.02 salad bowl).
  std::optional<double> baseline_spacing;

  // --- Partial views (issue 10) --------------------------------------------------------------
  /// Plan on a simulated depth scan of the object from this many viewpoints instead of on the
  /// model itself (0: the model). The scan (simulate_depth_scan: views on a Fibonacci sphere, one
  /// view looks from +x) is completed by mark_unseen_occupied (unseen cells within the box the
  /// views saw are solid); every planner then sees only the scan, and the grasps are evaluated on
  /// the true mesh. Mesh files and built-in objects only (kInvalidInput for an OctoMap).
  int depth_views = 0;
  /// Leaf size of that scan's OcTree [m] (OctoMap's usual 5 mm).
  double depth_voxel = 0.005;
  /// Taubin lambda|mu smoothing passes (lambda 0.33, mu -0.34) applied to the boundary of the
  /// occupied voxels of an OctoMap input or a --views scan before anything samples or queries it.
  /// With k > 0 the smoothed boundary is the object's surface: sampled by ray casting as a mesh is
  /// (§II-A), measured by heuristic 7, cast at by the baseline and, for OctoMap input, collided
  /// with. 0: the voxel staircase itself, sampled by sample_occupancy with voxel-face normals, whose
  /// medial axis is a cloud rather than a skeleton. Range [0, 1000].
  int map_smoothing = kDefaultMapSmoothing;
  // --- §III evaluation ----------------------------------------------------------------------
  /// Coulomb friction coefficient mu (paper: 0.5).
  double friction = 0.5;
  /// Edges of the linearised friction cone.
  int cone_edges = 8;
  /// Hand frame moved along the approach direction (§III): the palm normal and palm centre
  /// (Berenson et al.'s reading, the default) or the hand model's grasp centre point frame (the
  /// public ARMAR-III model's own: axis 45 degrees between palm normal and fingers, origin between
  /// thumb and fingers). Applies to every planner alike; heuristic 7 (medial and grid planners)
  /// uses the largest ball measured under it (HandDescription::largest_ball_diameter_for).
  ApproachConvention approach_axis = ApproachConvention::kPalmNormal;
  /// Evaluate on a table: the support plane (the object's lowest point along its up axis) is a
  /// solid obstacle for the hand (ExecutorOptions::support_obstacle; our extension, off by default
  /// because the paper's scene has none). Every planner alike; the candidates do not change.
  bool support_obstacle = false;
  /// With support_obstacle: a candidate whose hand would start below the table on a level approach
  /// or one from above is raised until the hand clears the table by this much [m], if its target
  /// stays within the object's height (ExecutorOptions::support_lift; the record holds the raised
  /// target). 0 (the default): never raised; raised candidates mostly duplicate higher ones.
  /// Range [0, 1).
  double support_lift = 0.0;
  /// Worker threads for the evaluation; 0: every core.
  int jobs = 0;
  /// Also rank the K best grasps by robust quality (0: none).
  int top = 0;
  /// Noisy trials per grasp of the robust quality (Dex-Net: 20); computed for the top candidates.
  int robust_samples = 20;
  /// Seed of every random generator.
  std::uint64_t seed = 1;
  /// Wall-time budget [s] for the whole plan; 0: unlimited. When it runs out the result holds the
  /// candidates evaluated so far and StatusCode::kTimeout.
  double time_budget_s = 0.0;
  /// Keep mesh, samples, medial axis and slices in the result (for Fig. 1 and Fig. 2).
  bool record_geometry = false;
};

}  // namespace medial_grasp
