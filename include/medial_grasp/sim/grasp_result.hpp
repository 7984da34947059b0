#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "medial_grasp/interfaces/grasp_candidate.hpp"
#include "medial_grasp/sim/contact.hpp"
#include "medial_grasp/sim/grasp_quality.hpp"

namespace medial_grasp {

/// Robust quality of a candidate (Dex-Net style): the candidate executed `samples` times with
/// noise on the hand pose and on the friction coefficient.
struct RobustQuality {
  /// Fraction of the noisy executions that are force closure, in [0, 1].
  double fc_rate = 0.0;
  /// Mean L1 epsilon over the noisy executions (non-closure counts as 0).
  double epsilon_mean = 0.0;
  /// Number of noisy executions.
  int samples = 0;
};

/// Outcome of executing one candidate (paper §III): everything the result file of the pipeline
/// (schema medial_grasp/result/1, "grasps" entries) needs. Poses and contacts are in the object
/// frame O [m]; quaternions are Eigen's (w, x, y, z).
struct GraspResult {
  /// The candidate as executed (id, heuristic, approach, target, roll, preshape, d_back, slice): as
  /// given, with the preshape resolved and the target raised by support_lift.
  GraspCandidate candidate;
  /// How far ExecutorOptions::support_lift raised the target along the support normal [m] (0: not).
  double support_lift = 0.0;
  /// True when the approach met the object, or with ExecutorOptions::support_obstacle the table
  /// (false: the hand passed it; no closing was done).
  bool approach_contact = false;
  /// With ExecutorOptions::support_obstacle: the hand's start pose reaches below the support plane,
  /// so the candidate was not executed.
  bool starts_below_support = false;
  /// X_OH: pose of hand_base in the object frame after approach, back-off and closing.
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  /// Pre-grasp pose: X_OH moved back along -Pd by ExecutorOptions::pregrasp_distance.
  Eigen::Isometry3d X_OH_pregrasp = Eigen::Isometry3d::Identity();
  /// Tool frame of the preshape (e.g. "tcp_power") and its pose in O at X_OH.
  std::string tool_frame;
  Eigen::Isometry3d X_OT = Eigen::Isometry3d::Identity();
  /// Movable joint names (HandModel::joint_names() order) with preshape and final values.
  std::vector<std::string> joint_names;
  std::vector<double> preshape_joints;
  std::vector<double> final_joints;
  /// True when some hand link reaches below the support plane at X_OH (flagged, not dropped), or
  /// when starts_below_support.
  bool touches_support = false;
  /// Contacts (position on the object, normal into the object, link), merged per link.
  std::vector<Contact> contacts;
  /// Ferrari-Canny quality of `contacts` (evaluate_grasp_quality).
  GraspQuality quality;
  /// Friction coefficient used for `quality`.
  double friction = 0.5;
  /// Robust quality when requested.
  std::optional<RobustQuality> robust;
  /// Wall-clock time of this candidate [ms] (approach + close + quality) and its parts.
  double time_ms = 0.0;
  double approach_ms = 0.0;
  double close_ms = 0.0;
  double quality_ms = 0.0;
  /// Distance queries' iteration counts (diagnostics).
  int approach_steps = 0;
  int close_steps = 0;
};

}  // namespace medial_grasp
