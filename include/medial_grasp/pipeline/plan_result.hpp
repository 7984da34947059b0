#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "medial_grasp/interfaces/status.hpp"

namespace medial_grasp {

/// Version tag of the result file written by write_result_file() ("medial_grasp/result/1"). A
/// reader refuses any other value.
inline constexpr const char* kResultSchema = "medial_grasp/result/1";

/// The object a plan was made for, in its own frame O (metres after the --units scale).
struct ObjectInfo {
  /// Short name: the built-in name ("salt_can") or the file's stem.
  std::string name;
  /// Where it came from: "builtin:salt_can" or the path given by the user.
  std::string source;
  /// Axis-aligned bounding box of the mesh in O [m].
  Eigen::Vector3d bbox_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d bbox_max = Eigen::Vector3d::Zero();
  /// Centre of mass c, the torque origin of the grasp wrench space [m].
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();
  /// "solid" or "surface" (see CenterOfMassKind).
  std::string center_of_mass_kind = "surface";
  /// Torque scale r_max: largest distance from c to a vertex [m].
  double max_radius = 0.0;
  /// Number of triangles of the mesh (0 for an OctoMap).
  std::int64_t triangles = 0;
  /// Warnings of the loader (open mesh, flipped winding, ...).
  std::vector<std::string> warnings;
};

/// A rigid pose as position and unit quaternion, the pose of hand_base H in the object frame O.
struct PoseRecord {
  /// Position p_OH [m].
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  /// Orientation R_OH as a unit quaternion (written as w, x, y, z).
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};

/// One hand-object contact of an executed grasp, in the object frame O.
struct ContactRecord {
  /// Contact point p_OC on the object surface [m].
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  /// Unit normal pointing into the object (direction of the applied force).
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  /// Hand link that touches.
  std::string link;
};

/// Robust quality under pose and friction noise (Dex-Net style), when computed.
struct RobustRecord {
  /// Fraction of noisy trials that are force closure, in [0, 1].
  double fc_rate = 0.0;
  /// Mean L1 epsilon over the noisy trials.
  double epsilon_mean = 0.0;
};

/// One evaluated candidate: the paper's (Pd, Pt, Pr, Pp, d_back) tuple and its simulated outcome.
struct GraspRecord {
  /// Dense index within the result, in candidate order.
  std::int64_t id = 0;
  /// Stable name of the heuristic that produced it (heuristic_name()).
  std::string heuristic;
  /// Unit approach direction Pd in O.
  Eigen::Vector3d approach = Eigen::Vector3d(0.0, 0.0, -1.0);
  /// Target point Pt in O [m].
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  /// Roll Pr about Pd [rad].
  double roll = 0.0;
  /// Preshape name.
  std::string preshape = "parallel";
  /// Back-off distance after first contact [m].
  double d_back = 0.0;
  /// Final hand pose X_OH.
  PoseRecord hand_pose;
  /// Pre-grasp pose (backed off along -Pd, fingers in the preshape).
  PoseRecord pregrasp_pose;
  /// Final joint values [rad] by joint name (sorted by name).
  std::map<std::string, double> joints;
  /// True when the hand touches the support plane.
  bool touches_support = false;
  /// Contacts after merging near-duplicates.
  std::vector<ContactRecord> contacts;
  /// epsilon > threshold.
  bool force_closure = false;
  /// L1 Ferrari-Canny epsilon (the Sim issue's convention).
  double epsilon = 0.0;
  /// L-infinity epsilon, -1 when not computed.
  double epsilon_linf = -1.0;
  /// 6-D volume of the wrench hull.
  double volume = 0.0;
  /// Robust quality, when computed for this grasp.
  std::optional<RobustRecord> robust;
  /// Wall time of this candidate's evaluation [ms] (not deterministic).
  double time_ms = 0.0;
};

/// Wall time of each pipeline stage [s] (not deterministic).
struct PlanTiming {
  double load = 0.0;
  double sampling = 0.0;
  double medial_axis = 0.0;
  double slices = 0.0;
  double candidates = 0.0;
  double evaluation = 0.0;
  double total = 0.0;
};

/// What each stage produced. `candidates` == `evaluated` == grasps.size() for a complete plan;
/// `generated` and `filtered_by_size` count candidates before the size filter (heuristic 7).
struct PlanCounts {
  std::int64_t samples = 0;
  std::int64_t medial_points = 0;
  std::int64_t slices = 0;
  /// Clusters by structure class name ("circle", "star", ...).
  std::map<std::string, std::int64_t> clusters;
  std::int64_t generated = 0;
  std::int64_t filtered_by_size = 0;
  std::int64_t candidates = 0;
  std::int64_t evaluated = 0;
  std::int64_t force_closure = 0;
};

/// One cluster of one slice, kept for drawing (paper Fig. 2c-e).
struct SliceClusterRecord {
  /// Structure class name ("circle", "star_with_ring", "star", "preference_direction",
  /// "symmetry_axis", or what the slice analysis reports for unclassified clusters).
  std::string structure;
  /// Cluster points projected into the slice plane, in O [m].
  std::vector<Eigen::Vector3d> points;
  /// Edges of the cluster's minimum spanning tree, as indices into `points`.
  std::vector<std::array<int, 2>> mst_edges;
};

/// One slice of the medial axis, kept for drawing.
struct SliceRecord {
  /// Height of the slice plane along the slicing axis [m].
  double height = 0.0;
  std::vector<SliceClusterRecord> clusters;
};

/// One collision primitive of a hand link, in the link frame L (the URDF <collision> element).
struct HandShapeRecord {
  /// "box", "cylinder", "sphere" or "mesh" (a mesh is recorded without its triangles).
  std::string kind = "box";
  /// Box: full extents (x, y, z); cylinder: (radius, length, 0) along z of `pose`; sphere:
  /// (radius, 0, 0); mesh: scale factors [m].
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  /// Pose X_LS of the shape in its link frame.
  PoseRecord pose;
};

/// One link of the hand: its name and collision primitives.
struct HandLinkRecord {
  /// URDF link name (the name contacts refer to).
  std::string name;
  /// Collision primitives (empty for pure frames such as "tcp").
  std::vector<HandShapeRecord> shapes;
};

/// One joint of the hand: the child link frame is X_P * origin * motion(q) where motion is a
/// rotation by q [rad] about `axis` (revolute) or a translation by q [m] along it (prismatic), q
/// the grasp's `joints` value by `name` (0 when absent; fixed joints do not move).
struct HandJointRecord {
  /// URDF joint name (the key of GraspRecord::joints).
  std::string name;
  /// "revolute", "prismatic" or "fixed".
  std::string type = "fixed";
  /// Parent and child link indices into HandGeometryRecord::links.
  int parent_link = 0;
  int child_link = 0;
  /// Pose X_PJ of the joint frame in the parent link frame (URDF <origin>).
  PoseRecord origin;
  /// Unit joint axis in the joint frame.
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
};

/// The hand's kinematic tree and link primitives, enough to draw the hand at any grasp's final pose
/// (hand_pose and joints) without the URDF. Links in tree order (index 0 the base link hand_base),
/// joints parents before children.
struct HandGeometryRecord {
  /// Links in tree order; index 0 is the base link.
  std::vector<HandLinkRecord> links;
  /// Joints, each after the joint that places its parent link.
  std::vector<HandJointRecord> joints;
  /// True when no hand is recorded.
  bool empty() const { return links.empty(); }
};

/// Optional geometry for the pictures (Fig. 1, Fig. 2) and the viewer: written to the result file
/// only on request (PlanOptions::record_geometry / `--geometry`, alias `--embed-geometry`).
struct GeometryRecord {
  /// Mesh vertices and faces in O [m].
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;
  /// Surface samples and their outward normals.
  std::vector<Eigen::Vector3d> sample_points;
  std::vector<Eigen::Vector3d> sample_normals;
  /// Medial ball centres and radii.
  std::vector<Eigen::Vector3d> medial_centers;
  std::vector<double> medial_radii;
  /// Slices of the medial axis (empty for planners without slices).
  std::vector<SliceRecord> slices;
  /// The hand's links and joints (for drawing the hand at each grasp's final pose).
  HandGeometryRecord hand;

  /// True when nothing is recorded.
  bool empty() const {
    return vertices.empty() && sample_points.empty() && medial_centers.empty() && slices.empty() && hand.empty();
  }
};

/// Everything one plan produced: the content of a result file (schema kResultSchema).
struct PlanResult {
  /// Schema tag; kResultSchema for files this version writes.
  std::string schema = kResultSchema;
  /// Outcome: ok, or timeout / cancelled with partial grasps.
  StatusCode status = StatusCode::kOk;
  /// Diagnostic for a non-ok status.
  std::string status_message;
  ObjectInfo object;
  /// "medial", "grid" or "surface-normal".
  std::string planner = "medial";
  /// Hand name, e.g. "armar3_right".
  std::string hand = "armar3_right";
  /// Hand axis moved along the approach direction: "palm_normal" or "gcp"
  /// (approach_convention_name; files without the field: "palm_normal").
  std::string approach_axis = "palm_normal";
  /// Seed of every random generator of the plan.
  std::uint64_t seed = 0;
  /// Scalar parameters by name (resolution, friction, cone_edges, k1, k2, k3, d_thresh, d_cut, ...).
  std::map<std::string, double> params;
  /// List-valued parameters by name (d_back, baseline rolls, ...).
  std::map<std::string, std::vector<double>> param_lists;
  PlanTiming timing_s;
  PlanCounts counts;
  /// Every evaluated candidate, in candidate order.
  std::vector<GraspRecord> grasps;
  /// Indices into `grasps` of the best grasps by robust quality (then epsilon), best first.
  std::vector<std::int64_t> top;
  /// Optional geometry for the pictures; written only when non-empty.
  GeometryRecord geometry;
};

/// One line for people: "<object> <planner>: N candidates, M force closure (P %) in T s" over the
/// evaluated candidates and the total time, then `context` (e.g. " over DDS"). When no candidate
/// is left it adds why from the counts: how many the heuristics generated and heuristic 7 dropped
/// (its size limits and the thumb's side), or that no structure gave one, with the clusters by
/// structure class.
std::string summary_line(const PlanResult& result, const std::string& context = "");

}  // namespace medial_grasp
