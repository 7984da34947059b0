#pragma once

#include <cstdint>
#include <memory>

#include <Eigen/Core>

#include "medial_grasp/interfaces/grasp_candidate.hpp"
#include "medial_grasp/sim/approach_convention.hpp"
#include "medial_grasp/sim/grasp_object.hpp"
#include "medial_grasp/sim/grasp_quality.hpp"
#include "medial_grasp/sim/grasp_result.hpp"
#include "medial_grasp/sim/hand_model.hpp"

namespace medial_grasp {

/// Noise model of the robust quality (Dex-Net's robust metric).
struct RobustOptions {
  /// Number of noisy executions N.
  int samples = 20;
  /// Standard deviation of the hand position noise per axis [m].
  double sigma_position = 0.005;
  /// Standard deviation of the hand orientation noise per axis (rotation vector) [rad] (3 deg).
  double sigma_angle = 3.0 * 3.14159265358979323846 / 180.0;
  /// Friction coefficient ~ N(friction_mean, friction_sigma), clamped to [0.05, 2].
  double friction_mean = 0.5;
  double friction_sigma = 0.1;
  /// Seed; each candidate's generator is seeded with (seed, candidate id), so results do not
  /// depend on evaluation order or threads.
  std::uint64_t seed = 0;
};

/// Parameters of the grasp execution (paper §III; the procedure).
struct ExecutorOptions {
  /// Contact band [m]: a link touches when its gap is in (0, contact_band_max]; steps aim for the
  /// middle of [contact_band_min, contact_band_max]. Penetration is never accepted.
  double contact_band_min = 1e-4;
  double contact_band_max = 2e-4;
  /// Smallest step [m] taken when the distance-bounded (conservative) step would be shorter; such
  /// steps are verified and bisected on penetration. Features thinner than this can be missed.
  double coarse_step = 1e-3;
  /// Largest point displacement on a finger per closing step [m].
  double max_finger_step = 0.01;
  /// Extra clearance of the start pose beyond the object's bounding sphere [m].
  double start_margin = 0.01;
  /// Back-off of the pre-grasp pose along -Pd from the final hand pose [m].
  double pregrasp_distance = 0.10;
  /// Contacts of one link closer than this are merged [m].
  double merge_distance = 0.003;
  /// Contact patch [m]: a link in contact also contacts the object at every corner of its
  /// collision boxes that lies within this distance of the object (a finger pad resting on a face
  /// touches along the pad, not at one point). Our reading of the paper's simulation (§III,
  /// OpenRAVE): its collision report lists every contact point of a touching link, and a closing
  /// step of about 0.02 rad (armar3_hand.md) ends 1-2 mm inside the object at a fingertip; 1 mm
  /// keeps the patch to pads within 3 degrees of flush. 0: one nearest point per link (before).
  double patch_tolerance = 0.001;
  /// Iteration caps (a joint still moving at the cap stops where it is).
  int max_approach_iterations = 2000;
  int max_close_iterations = 1000;
  /// Finger-finger and finger-palm collisions stop joints (paper §III; on by default).
  bool self_collision = true;
  /// Approach axis convention.
  ApproachConvention convention = ApproachConvention::kPalmNormal;
  /// Support plane {p : n . p = support_offset} in O; the hand "touches" it when some link point
  /// lies below support_offset + support_tolerance.
  Eigen::Vector3d support_normal = Eigen::Vector3d::UnitZ();
  double support_offset = 0.0;
  double support_tolerance = 0.0;
  /// The support plane is a solid table (our extension; the paper's OpenRAVE scene has none, so
  /// off by default): the approach stops where a link meets the table as where it meets the
  /// object, and the hand is closed from there; a finger joint stops when a link it moves reaches
  /// the table; a hand that starts the approach partly below the table is not executed (no
  /// contact, not force closure, GraspResult::touches_support and ::starts_below_support set).
  /// Link heights are those of their shapes' bounding-box corners (exact for boxes).
  bool support_obstacle = false;
  /// With support_obstacle: a candidate whose hand would start the approach below the table, on a
  /// level approach or one from above (Pd rising at most 10 degrees), is raised along the support
  /// normal until the hand's lowest point clears the table by this much [m], the whole approach
  /// path with it, if its target then still lies within the object's height (otherwise it is not
  /// executed, as above). GraspResult::candidate holds the raised target and
  /// GraspResult::support_lift the rise. 0 (the default): never raised. Our extension. Raised
  /// candidates mostly become near-duplicates of higher ones (README, On a table), which inflates
  /// a force-closure percentage over candidates: opt in.
  double support_lift = 0.0;
  /// Quality parameters (friction 0.5, 8 cone edges).
  QualityOptions quality;
  /// Robust quality noise model.
  RobustOptions robust;
};

/// Executes candidates (paper §III): preshape, orient (palm normal along Pd, roll Pr), approach
/// along Pd from outside the bounding sphere until first contact, back off d_back, close the
/// fingers kinematically (each finger's joints together, each joint stopping at its own contact or
/// limit), collect contacts and evaluate the Ferrari-Canny quality. Link poses come from the hand's
/// Simbody system; distances from FCL. Deterministic. Not thread-safe: use one executor per thread
/// (the HandModel and GraspObject are shared and must outlive it).
///
/// Speed (results as without it, up to where in the contact band an approach ends): the approach
/// of the last (Pd, Pt, roll, preshape) is reused when only d_back differs (the approach does not
/// depend on it; the result never depends on the order of the calls); a link is queried only when
/// its lower bound (bounding volumes, or its last distance minus how far its bounding-box corners
/// have moved since) could matter, and each tree search starts from the cutoff or from the
/// distance between the link's last nearest points carried along with it. While closing, a link's
/// object distance is exact over a list of the triangles near it (the same GJK narrow phase as
/// FCL's tree leaves, pruned by separating-axis bounds), rebuilt when the link has moved too far
/// for the list to hold every triangle within the query's cutoff.
class GraspExecutor {
 public:
  /// Throws std::invalid_argument when the model is not loaded, a link uses a mesh collision shape,
  /// or an option is out of range (non-positive band or steps, band_min >= band_max, non-unit
  /// support normal).
  GraspExecutor(const HandModel& model, const GraspObject& object, ExecutorOptions options = {});
  ~GraspExecutor();
  GraspExecutor(GraspExecutor&&) noexcept;
  GraspExecutor& operator=(GraspExecutor&&) noexcept;
  GraspExecutor(const GraspExecutor&) = delete;
  GraspExecutor& operator=(const GraspExecutor&) = delete;

  /// Executes one candidate. An empty preshape means the hand's default. Throws
  /// std::invalid_argument for an unknown preshape, a zero or non-finite approach, a non-finite
  /// target, roll or d_back, or d_back < 0.
  GraspResult execute(const GraspCandidate& candidate);
  /// Executes and also fills GraspResult::robust (N noisy executions, see RobustOptions).
  GraspResult execute_robust(const GraspCandidate& candidate);
  /// Robust quality alone.
  RobustQuality robust_quality(const GraspCandidate& candidate);

  /// Rotation R_OH for a candidate: palm normal (or gcp axis) along Pd, finger direction along the
  /// object's +z projected onto the plane perpendicular to Pd (object +x when Pd is parallel to z),
  /// then rolled by `roll` about Pd (right-handed).
  Eigen::Matrix3d hand_orientation(const Eigen::Vector3d& approach_O, double roll) const;

  /// The options.
  const ExecutorOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace medial_grasp
