#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "medial_grasp/interfaces/status.hpp"
#include "medial_grasp/perception/surface_sampler.hpp"
#include "medial_grasp/perception/surface_samples.hpp"
#include "medial_grasp/perception/triangle_mesh.hpp"

namespace medial_grasp {

/// An OctoMap as octomap_msgs/Octomap carries it (without the ROS header), i.e. as octomap_server
/// publishes it on octomap_binary (binary = true: octomap::AbstractOccupancyOcTree::writeBinaryData,
/// occupied/free bits only) or octomap_full (binary = false: AbstractOcTree::writeData, full log-odds).
/// Neither carries octomap's file header: the tree class and leaf size travel as `id` and
/// `resolution`. Untrusted when received: OccupancyMap::from_blob checks and parses it.
struct OctomapBlob {
  /// Binary (occupied/free) stream; false: full stream with log-odds per node.
  bool binary = true;
  /// Tree class name ("OcTree").
  std::string id = "OcTree";
  /// Leaf size at the finest depth [m].
  double resolution = 0.0;
  /// The serialised nodes.
  std::string data;
};

/// Most bytes OccupancyMap::from_blob accepts (the Octomap message's bound, 64 MiB).
inline constexpr std::size_t kMaxOctomapBlobBytes = std::size_t{64} << 20;

/// An occupancy octree (octomap::OcTree behind a pimpl) in the object frame O [m].
class OccupancyMap {
 public:
  /// An empty map (no tree).
  OccupancyMap();
  ~OccupancyMap();
  OccupancyMap(OccupancyMap&&) noexcept;
  OccupancyMap& operator=(OccupancyMap&&) noexcept;
  OccupancyMap(const OccupancyMap&) = delete;
  OccupancyMap& operator=(const OccupancyMap&) = delete;

  /// Reads a `.bt` (binary) or `.ot` (full) OctoMap file holding an OcTree. The file is parsed in
  /// a child process under memory and CPU limits (like load_object). Never throws: a missing,
  /// empty, truncated or foreign file returns a non-ok Status naming the file.
  static Status load(const std::string& path, OccupancyMap* out);
  /// Writes the tree as `.bt` (binary, maximum-likelihood) or `.ot` by extension.
  Status save(const std::string& path) const;

  /// Parses a received OctoMap (octomap_server's message layout, see OctomapBlob) as `load` parses a
  /// file: in a child process under memory and CPU limits, with the same checks (an OcTree, complete
  /// node data, resolution in [1e-5, 10] m, occupied leaves expanding to at most 2e6 finest voxels).
  /// `id` must be "OcTree"; a binary stream may also say "ColorOcTree" or "OcTreeStamped" (their
  /// binary streams carry the same occupancy bits). Never throws: empty or oversized data (beyond
  /// kMaxOctomapBlobBytes), a bad resolution or id, or data octomap cannot parse return
  /// kInvalidInput naming `name` and the problem.
  static Status from_blob(const OctomapBlob& blob, const std::string& name, OccupancyMap* out);
  /// Serialises the tree as octomap_server publishes it: binary (writeBinaryData; leaves become
  /// occupied or free) or full (writeData, exact log-odds); id "OcTree". kInvalidInput without a
  /// tree or beyond kMaxOctomapBlobBytes.
  Status to_blob(bool binary, OctomapBlob* out) const;

  /// True when a tree is held.
  bool valid() const;
  /// Leaf size at the finest depth [m] (pruned leaves can be larger).
  double resolution() const;
  /// Number of occupied leaves (pruned leaves count once).
  std::size_t occupied_leaf_count() const;
  /// Bounding box of the occupied leaves (their full extent) [m]; false when none is occupied.
  bool occupied_bbox(Eigen::Vector3d* min, Eigen::Vector3d* max) const;
  /// True when the leaf containing p is known and occupied.
  bool is_occupied(const Eigen::Vector3d& p) const;
  /// Centres of the occupied leaves at the finest resolution (pruned leaves expanded).
  std::vector<Eigen::Vector3d> occupied_voxel_centers() const;

  struct Impl;
  /// Internal (octomap-typed) state; for the perception library's own translation units.
  Impl* impl() const { return impl_.get(); }

 private:
  std::unique_ptr<Impl> impl_;
};

/// Surface samples of an occupancy map with the same bounding-box ray grid as sample_surface (paper
/// §II-A), over the box of the occupied leaves (full leaf extents, so pruned leaves count at their
/// size). With options.all_crossings every crossing is recorded: the ray's finest-resolution cells
/// are walked (OcTreeBaseImpl::computeRayKeys; OcTree::search answers for pruned leaves), a run
/// starts at an occupied cell and ends at the next known-free cell (unknown cells, e.g. the unseen
/// inside of a scanned object, continue the run); the entry and exit points lie on the faces of the
/// first / last occupied cell. Without all_crossings only the first hit of OcTree::castRay (unknown
/// cells treated as free) is taken. Normals: the outward normal of the voxel face crossed (axis
/// aligned, +-ray direction) -- not the occupancy gradient. Rays in the outermost voxel layer run
/// along a face and add edge samples with the neighbouring face's normal (within one voxel).
/// Merging and jitter as in sample_surface; inner-cylinder rays are not cast (options.inner_cylinder
/// ignored). center_of_mass: volume-weighted centroid of the occupied leaves, kind kSolid when
/// their volume is >= 1 % of the box volume (kSurface otherwise); max_radius: largest distance from
/// it to an occupied finest-cell centre. Throws std::invalid_argument on an invalid or empty map or
/// bad options.
SurfaceSamples sample_occupancy(const OccupancyMap& map, const SamplingOptions& options = {});

/// Most finest cells mark_unseen_occupied() visits (a 0.5 m cube at 2 mm).
inline constexpr std::size_t kMaxUnseenCells = std::size_t{16} << 20;

/// Completes a partial scan conservatively: every finest cell inside the bounding box of the
/// occupied leaves that no view observed (unknown: neither occupied nor free) becomes occupied.
/// The unseen back and inside of a scanned object are assumed solid up to the extent the views
/// saw, as a planner that must not put fingers into unobserved space reads a depth scan; free
/// cells (seen through) stay free. With views all around the object this is its solid within a
/// voxel; from one view the object is cut at the far side of what that view saw. Returns the
/// number of cells marked. Throws std::invalid_argument for a null or empty map or when the box
/// holds more than kMaxUnseenCells finest cells.
std::size_t mark_unseen_occupied(OccupancyMap* map);

/// A simulated pinhole depth camera (range image) looking at the object's bounding-box centre.
struct DepthCameraOptions {
  /// Image size [pixels].
  int width = 160;
  int height = 120;
  /// Vertical field of view [rad] (horizontal follows from the aspect ratio).
  double fov_y = 0.785398163397448;  // 45 degrees
  /// Range limits [m]; returns beyond max_range are dropped.
  double min_range = 0.05;
  double max_range = 3.0;
  /// Standard deviation of Gaussian range noise along the ray [m] (0: none).
  double range_noise_stddev = 0.0;
  /// Seed of the noise generator.
  std::uint64_t seed = 1;
};

/// Scan of a mesh from several viewpoints fused into an OcTree.
struct DepthScanOptions {
  /// The camera used at every viewpoint.
  DepthCameraOptions camera;
  /// Number of viewpoints, evenly spread on a sphere around the object (Fibonacci spiral, upper
  /// and lower hemispheres); 1 = a single view from +x.
  int num_views = 12;
  /// Camera distance from the bounding-box centre [m]; <= 0 picks 2.5 x the bbox half diagonal.
  double distance = 0.0;
  /// OcTree leaf size [m].
  double octree_resolution = 0.005;
  /// Fill the interior: after fusion, voxels inside the mesh are marked occupied (a scan only sees
  /// the surface; the paper's models are solid). Off keeps the raw sensor map.
  bool fill_interior = false;
};

/// Renders `mesh` with a pinhole depth camera from options.num_views viewpoints and fuses each
/// point cloud into an OcTree with insertPointCloud (free space ray-traced, sensor origin at the
/// camera). Returns the number of points inserted through `points_inserted` when not null.
/// Throws std::invalid_argument on an empty mesh or bad options.
OccupancyMap simulate_depth_scan(const TriangleMesh& mesh, const DepthScanOptions& options = {},
                                 std::size_t* points_inserted = nullptr);

}  // namespace medial_grasp
