#pragma once
// Private: distance queries between hand links and the object / other links (FCL inside the .cpp).

#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "medial_grasp/sim/grasp_object.hpp"
#include "medial_grasp/sim/hand_model.hpp"

namespace medial_grasp {

/// Result of a link-object distance query (object frame O).
struct LinkProximity {
  /// Distance [m]; 0 when the link intersects the surface. When `exact` is false it is only a
  /// lower bound: the bounding spheres are further apart than the cutoff or nothing is nearer than
  /// the cutoff (no points), or the bounding spheres are more than 5 mm apart (approximate tree
  /// search, points approximate).
  double distance = 0.0;
  bool exact = false;
  /// Nearest point on the link and on the object surface (link_object(): NaN when the link
  /// touches the surface and FCL reports a collision without points; distance is then 0).
  Eigen::Vector3d p_link_O = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_object_O = Eigen::Vector3d::Zero();
  /// Object face of p_object_O (-1 when unknown).
  int face = -1;
};

/// Per-thread counters of FCL distance calls (link-object, link-link), for benches and profiling.
struct CollisionCounters {
  long object_calls = 0;
  long link_calls = 0;
  long triangle_calls = 0;  // narrow-phase calls of link_triangles()
};
/// The calling thread's counters (reset by assigning {}).
CollisionCounters& collision_counters();

/// The object triangles near a link at one pose, for repeated exact queries while the link moves
/// little (finger closing): every triangle within `radius` of the link at `X_OL` is listed, so at a
/// pose whose points moved at most m from there, unlisted triangles are further than radius - m.
struct LocalTriangles {
  bool valid = false;
  Eigen::Isometry3d X_OL = Eigen::Isometry3d::Identity();
  double radius = 0.0;
  std::vector<int> faces;
  int nearest_face = -1;  // the nearest face at the last query (-1: none)
};

/// Distance queries for one hand model against one object. Const and thread-safe.
class HandCollision {
 public:
  /// Builds the link shapes. Throws std::invalid_argument when a link uses a mesh collision
  /// geometry (the kinematic executor supports box, cylinder and sphere primitives).
  HandCollision(const HandModel& model, const GraspObject& object);
  ~HandCollision();

  /// True when the link has collision shapes.
  bool has_shapes(int link) const;
  /// Bounding sphere of the link's shapes (centre in the link frame, radius) [m].
  const Eigen::Vector3d& sphere_center_L(int link) const;
  double sphere_radius(int link) const;
  /// Corner points of the link's shapes' bounding boxes in the link frame (conservative support).
  const std::vector<Eigen::Vector3d>& corners_L(int link) const;

  /// Cheap lower bound on the link-object distance [m] (may be negative): the link's bounding
  /// sphere against the object's bounding sphere and axis-aligned bounding box.
  double coarse_bound(int link, const Eigen::Isometry3d& X_OL) const;
  /// Link-object distance. When coarse_bound() exceeds `cutoff`, returns it
  /// without an exact query; otherwise the tree search prunes everything beyond `cutoff`, so a
  /// distance of at least `cutoff` comes back as (a lower bound not above) `cutoff` with `exact`
  /// false and no points. Distances below `cutoff` are exact (within 5 mm of the object's bounding
  /// sphere) or lower bounds as documented in LinkProximity.
  /// `upper_bound`, when finite, is a known upper bound on the distance (e.g. the distance
  /// between earlier nearest points carried along with the link); it only prunes the search, the
  /// result is the same as without it.
  LinkProximity link_object(int link, const Eigen::Isometry3d& X_OL, double cutoff,
                            double upper_bound = std::numeric_limits<double>::infinity()) const;
  /// Lists in `out` the object triangles whose bounding sphere is within `radius` [m] of one of the
  /// link's shape boxes at X_OL (a superset of the triangles within `radius` of the link).
  void gather_triangles(int link, const Eigen::Isometry3d& X_OL, double radius, LocalTriangles* out) const;
  /// Exact link distance to the triangles `faces` (the same narrow phase as link_object's tree
  /// leaves): triangles whose bounding sphere is at least `cutoff` from a shape's bounding box are
  /// skipped; when none is nearer than `cutoff` the result is `cutoff`, not exact, without points.
  /// `hint_face` (optional, any face index): measured first, so that a good guess (the link's
  /// nearest face at its previous pose) prunes the list by its bounds alone; the result is the same.
  LinkProximity link_triangles(int link, const Eigen::Isometry3d& X_OL, const std::vector<int>& faces,
                               double cutoff, int hint_face = -1) const;
  /// Link-link distance (0 when intersecting), or the bounding-sphere lower bound when it
  /// exceeds `cutoff`.
  double link_link(int a, const Eigen::Isometry3d& X_OA, int b, const Eigen::Isometry3d& X_OB,
                   double cutoff) const;
  /// Distance from the point `p_O` (object frame) to the object surface [m], with the nearest
  /// surface point (p_object_O; p_link_O = p_O) and its face. When nothing is nearer than `cutoff`
  /// the result has `exact` false and distance `cutoff` (a lower bound). Used for contact patches.
  LinkProximity point_object(const Eigen::Vector3d& p_O, double cutoff) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace medial_grasp
