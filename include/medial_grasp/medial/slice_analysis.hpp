#pragma once

#include <cmath>
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "medial_grasp/medial/medial_axis.hpp"

namespace medial_grasp {

/// Structure class of one cluster of a slice of the medial axis (paper §II-C.2, Fig. 5).
enum class SliceStructure {
  kCircle,                 ///< Hollow cluster with many hull-boundary points (a ring, Fig. 5a).
  kStarWithRing,           ///< Hollow cluster with few hull-boundary points (Fig. 5c, 5d).
  kStar,                   ///< Exactly one branching vertex (Fig. 5e, 5f).
  kPreferenceDirection,    ///< Exactly two branching vertices (Fig. 5b).
  kSymmetryAxisElement,    ///< Few hull-boundary points and a tiny hull (Fig. 5g).
  kUnclassified,           ///< Matches no rule of the paper (see classify_cluster()).
};

/// Stable lower-case name ("circle", "star_with_ring", "star", "preference_direction",
/// "symmetry_axis_element", "unclassified").
const char* slice_structure_name(SliceStructure structure);

/// Parameters of the slice analysis (paper §II-C). Lengths in metres; the paper's constants are
/// the defaults, the length thresholds are multiples of the sampling resolution rho.
struct SliceAnalysisOptions {
  /// Surface sampling resolution rho [m] that the length factors below multiply. Must be > 0.
  double rho = 0.01;
  /// Distance between adjacent slicing planes [m]; <= 0 means rho (the paper's choice).
  double slice_spacing = 0.0;
  /// Unit normal of the slicing planes in the object frame (need not be normalised, must be
  /// non-zero). Default +z: planes parallel to the virtual support surface z = 0.
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  /// Position of plane 0 along `axis` [m]; planes lie at offset + k * spacing.
  double plane_offset = 0.0;
  /// MST edges longer than d_cut = d_cut_factor * rho are pruned into clusters (paper: 5).
  double d_cut_factor = 5.0;
  /// d_thresh = d_thresh_factor * rho: a cluster is hollow when d_min(M(c), CoG(c)) exceeds it
  /// (paper: 5).
  double d_thresh_factor = 5.0;
  /// Relative hollowness (documented deviation, see classify_cluster()): a cluster is also hollow
  /// when d_min exceeds this fraction of the mean distance of its hull corners from the CoG.
  /// 0 gives the paper's rule exactly. The paper's d_thresh = 5 rho = 5 cm exceeds the ring
  /// radius of the paper's own cup (about 4 cm), so its rings could never be circles without it.
  double d_thresh_relative = 0.5;
  /// k1: more than k1 hull-boundary points make a hollow cluster a circle (paper: 40).
  double k1 = 40.0;
  /// k2: fewer than k2 hull-boundary points make a hollow cluster a star with ring, a tiny one a
  /// symmetry-axis element (paper: 10).
  double k2 = 10.0;
  /// k3: hull area [m^2] below which a cluster is a symmetry-axis element (paper: 0.0001).
  double k3 = 0.0001;
  /// A point counts as on the hull boundary B(H) when within boundary_tolerance_factor * rho of a
  /// hull edge (not only the corners CGAL returns). Default 0.1 (rho / 10).
  double boundary_tolerance_factor = 0.1;
  /// MST spurs (end vertex to branching vertex) shorter than spur_length_factor * rho are pruned,
  /// shortest first, before counting branching vertices. Default 1.5 (the issue proposed 2): the
  /// Voronoi vertices stop about 1 rho short of a convex edge, so a spike is measured about 1 rho
  /// shorter than it is. On the prismatic box (side 4.9 rho, true spikes 2.8 rho, measured
  /// 1.7-2.0 rho) 2 rho erased a spike in 9 of 25 planes across the prism; 1.5 rho keeps three
  /// spikes in 22 of 25 and the noise twigs (a few mm) are still cut. 1 rho turned rings of the
  /// salt can into stars with ring (inward twigs of about 1 rho survive).
  double spur_length_factor = 1.5;
  /// Branching vertices closer than branch_merge_factor * rho are merged into one (default 1).
  double branch_merge_factor = 1.0;
  /// A chain without branching vertices at least this many rho long is treated as a preference
  /// direction with its two ends as v1, v2 (an open case of the paper; 0 disables).
  double chain_preference_factor = 5.0;
  /// Cluster::center of a circle: points farther than ring_inlier_factor * rho from the fitted
  /// circle are left out of the refits (default 1: handle stubs and inward twigs; the medial points
  /// of a vessel's wall lie within a few mm of its mid-surface).
  double ring_inlier_factor = 1.0;
  /// Rule 7b of analyze_cluster(): smallest isoperimetric quotient 4 pi A / P^2 of the hull of a
  /// branchless compact cluster with more than k2 boundary points that makes it a symmetry-axis
  /// element (circle 1, square 0.785, 2:1 rectangle 0.70, segment 0). Default 0.8; > 1 disables.
  double round_hull_quotient = 0.8;
};

/// A spike of a tree-like cluster: the MST path from an end vertex to a branching vertex.
struct Spike {
  /// Local index (into Cluster::points) of the end vertex.
  int end_vertex = -1;
  /// Index into Cluster::branching_vertices of the branching vertex the spike ends at.
  int branch = -1;
  /// Length of the MST path [m].
  double length = 0.0;
};

/// One cluster of a slice with its measures (paper §II-C, Fig. 4). 2-D quantities are in the
/// slice frame (coordinates along SliceFrame::u and SliceFrame::v, metres).
struct Cluster {
  /// Indices of the member points in the input (MedialAxis indices for analyze_slices()).
  std::vector<int> members;
  /// In-plane coordinates of the members, same order.
  std::vector<Eigen::Vector2d> points;
  /// Edges of MST(c) as pairs of local indices.
  std::vector<std::pair<int, int>> mst_edges;
  /// Local indices of the convex hull's corners, counter-clockwise.
  std::vector<int> hull;
  /// Local indices of B(Hconv(c)): corners and points within the boundary tolerance of an edge.
  std::vector<int> boundary;
  /// Hull area, the paper's vol(Hconv(c)) [m^2] (0 for fewer than 3 non-collinear points).
  double hull_area = 0.0;
  /// Centre of gravity (mean of the points).
  Eigen::Vector2d cog = Eigen::Vector2d::Zero();
  /// Reference centre of the structure: for a circle the centre of a least-squares circle fitted
  /// to its points (see fit_ring_center()), otherwise the CoG. The paper's heuristics 4 and 6 take
  /// the axis through the "mean coordinates" of the rings, which for a uniformly sampled ring is its
  /// centre; but the Voronoi vertices are not spread evenly round a ring, and a handle stub joined to
  /// the ring drags the mean out by up to 1.5 cm (pitcher, salad bowl, measured 2026-12-18), which
  /// tilted the fitted axis by up to 25 degrees and let the size filter measure chords instead of
  /// the diameter.
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  /// d_min(M(c), CoG(c)) [m].
  double d_min_cog = 0.0;
  /// Mean distance of the hull corners from the CoG [m].
  double hull_radius = 0.0;
  /// Branching vertices after spur pruning and merging (merged groups at their mean position).
  std::vector<Eigen::Vector2d> branching_vertices;
  /// Local indices of the end vertices (degree 1) of the pruned MST.
  std::vector<int> end_vertices;
  /// Spikes of the pruned MST (paths from end vertices to branching vertices).
  std::vector<Spike> spikes;
  /// For a chain classified as preference direction: its two end points (else empty).
  std::vector<Eigen::Vector2d> chain_ends;
  /// Structure class.
  SliceStructure structure = SliceStructure::kUnclassified;
};

/// The slicing frame: plane normal `axis` and in-plane axes u, v (right-handed: u x v = axis).
struct SliceFrame {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d u = Eigen::Vector3d::UnitX();
  Eigen::Vector3d v = Eigen::Vector3d::UnitY();
  /// Plane k lies at height offset + k * spacing along axis [m].
  double offset = 0.0;
  double spacing = 0.01;

  /// Object-frame point of in-plane coordinates q on plane `index`.
  Eigen::Vector3d to_object(const Eigen::Vector2d& q, int index) const {
    return (offset + spacing * index) * axis + q.x() * u + q.y() * v;
  }
  /// Object-frame direction of an in-plane vector d.
  Eigen::Vector3d direction_to_object(const Eigen::Vector2d& d) const { return d.x() * u + d.y() * v; }
};

/// One non-empty slice M(p_k).
struct Slice {
  /// Plane index k (height offset + k * spacing).
  int index = 0;
  /// Clusters of the slice.
  std::vector<Cluster> clusters;
};

/// Stage timings of analyze_slices() [s].
struct SliceTimings {
  double slicing = 0.0;         ///< Projection into planes.
  double mst = 0.0;             ///< Euclidean MST and cluster cut.
  double classification = 0.0;  ///< Hulls, measures, pruning, classes.
};

/// The result of the slice analysis of a medial axis.
struct SliceAnalysis {
  SliceFrame frame;
  /// The sampling resolution rho of the options [m] (length thresholds of the heuristics).
  double rho = 0.01;
  /// Non-empty slices by increasing index.
  std::vector<Slice> slices;
  SliceTimings timings;
  /// Number of clusters of each class, indexed by static_cast<int>(SliceStructure).
  std::vector<std::size_t> class_counts = std::vector<std::size_t>(6, 0);
};

/// Edges (pairs of indices) of a Euclidean minimum spanning tree of 2-D points, computed from the
/// CGAL Delaunay triangulation and Boost.Graph's Kruskal. Duplicated points are joined by
/// zero-length edges. Fewer than 2 points give no edges. Non-finite points throw
/// std::invalid_argument.
std::vector<std::pair<int, int>> euclidean_mst_2d(const std::vector<Eigen::Vector2d>& points);

/// Centre of the circle best fitting `points` (algebraic least squares, Kasa), refitted six times
/// on the points whose distance from the previous circle is within max(`inlier_band` [m], twice
/// the median distance), so spurs and stubs joined to a ring pull it little. Falls back to the mean for fewer than 3 points or a
/// degenerate (collinear) fit; throws nothing.
Eigen::Vector2d fit_ring_center(const std::vector<Eigen::Vector2d>& points, double inlier_band);

/// Computes every measure of one cluster from its points and its MST (local indices) and
/// classifies it (paper §II-C.2). Rules, in this order:
///  1. hollow (d_min > d_thresh, or d_min > d_thresh_relative * hull_radius) and |B| > k1: circle;
///  2. hollow and |B| < k2: star with ring;
///  3. hollow otherwise (k2 <= |B| <= k1, open in the paper): circle if the pruned MST has no
///     branching vertex, else star with ring;
///  4. |B| < k2 and hull area < k3: symmetry-axis element;
///  5. exactly one branching vertex: star; exactly two: preference direction;
///  6. no branching vertex and a chain at least chain_preference_factor * rho long: preference
///     direction with the chain's ends (open case: a straight sheet, e.g. an elliptic profile);
///  7. otherwise a hull area < k3 with every point within d_thresh of the CoG (a dense blob with
///     |B| >= k2, open case): symmetry-axis element;
///  7b. otherwise no branching vertex, |B| > k2, every point within d_thresh of the CoG and a
///     round hull (isoperimetric quotient 4 pi A / P^2 >= round_hull_quotient): symmetry-axis
///     element (open case: the paper motivates k2 with "structures with more than 10 such vertices
///     ... suggest the presence of a symmetry axis"; e.g. the salt can's slices near its ends,
///     where the end cones of a cylinder's medial axis are 1-2 cm rings round the axis);
///  8. anything else (three or more branching vertices, short wide blobs): unclassified.
/// Throws std::invalid_argument on an edge index out of range or rho <= 0.
Cluster analyze_cluster(const std::vector<Eigen::Vector2d>& points,
                        const std::vector<std::pair<int, int>>& mst_edges,
                        const SliceAnalysisOptions& options);

/// Clusters of one slice (paper §II-C.1): MST, pruning of edges longer than d_cut, one analysed
/// cluster per connected component (members index `points`), ordered by first member.
std::vector<Cluster> analyze_slice_points(const std::vector<Eigen::Vector2d>& points,
                                          const SliceAnalysisOptions& options);

/// Slices the medial axis along options.axis (paper §II-C.1: each point projected into its nearest
/// plane) and analyses every slice. Non-finite centres are skipped. Throws std::invalid_argument
/// for rho <= 0 or a zero axis.
SliceAnalysis analyze_slices(const MedialAxis& medial_axis, const SliceAnalysisOptions& options);

/// Principal axes (unit, by decreasing variance) of the medial centres, for slicing along every
/// principal axis (the paper's future work). Fewer than 3 points give the object axes x, y, z.
std::vector<Eigen::Vector3d> principal_axes(const MedialAxis& medial_axis);

/// lying_long_axis(): least ratio of the first to the second principal variance of the medial
/// centres for an object to count as elongated (its principal spread twice the next).
constexpr double kLongAxisVarianceRatio = 4.0;
/// lying_long_axis(): least angle [rad] between the principal axis and the slicing axis for an
/// elongated object to count as lying (45 deg).
constexpr double kLongAxisMinAngle = M_PI / 4.0;

/// The axis to slice a lying elongated object along (our extension, issue 10): the first principal
/// axis of the medial centres, when its variance is at least `min_variance_ratio` times the
/// second's and it makes at least `min_angle` [rad] with `slicing_axis` (object frame, non-zero).
/// The paper slices parallel to the support plane (§II-C.1), which suits the upright objects it
/// tests; a capsule or a can lying on its side then has a line for a medial axis, cut into one or
/// two preference directions along it, and the symmetry-axis elements that heuristic 3 (§II-D.3)
/// grasps round it only appear in planes perpendicular to it. Sign: the largest component is
/// positive. Empty for fewer than three finite centres, a round or flat spread, an axis near
/// `slicing_axis`, or a zero `slicing_axis`.
std::optional<Eigen::Vector3d> lying_long_axis(const MedialAxis& medial_axis, const Eigen::Vector3d& slicing_axis,
                                               double min_variance_ratio = kLongAxisVarianceRatio,
                                               double min_angle = kLongAxisMinAngle);

/// Horizontal axes of a flat object lying on the support (our extension, issue 10).
struct FlatAxes {
  Eigen::Vector3d first = Eigen::Vector3d::UnitX();   ///< Principal axis of the largest variance.
  Eigen::Vector3d second = Eigen::Vector3d::UnitY();  ///< The next one.
};

/// The axes to grasp a flat lying object across (our extension, issue 10): the first two principal
/// axes of the medial centres when the second variance is at least `min_variance_ratio` times the
/// third's and the third axis lies within `max_angle` [rad] of `slicing_axis` (object frame,
/// non-zero): the medial axis is a sheet parallel to the support, as a remote's, a phone's or a
/// soap bar's. The planes parallel to the support hold such a sheet whole, in one or two planes
/// where its spanning tree has no structure of §II-C.2, and planes across it cut sections too
/// thin for one at rho = 1 cm. The same thresholds as lying_long_axis() (kLongAxisVarianceRatio,
/// kLongAxisMinAngle). Empty for fewer than three finite centres, a spread that is not a sheet, a
/// sheet tilted from the support, or a zero `slicing_axis`. Signs: the largest component positive.
std::optional<FlatAxes> lying_flat_axes(const MedialAxis& medial_axis, const Eigen::Vector3d& slicing_axis,
                                        double min_variance_ratio = kLongAxisVarianceRatio,
                                        double max_angle = kLongAxisMinAngle);

}  // namespace medial_grasp
