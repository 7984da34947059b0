#pragma once

#include <string>

namespace medial_grasp {

/// Which hand axis the executor aligns with a candidate's approach direction Pd (§III: "moving the
/// hand with its palm facing the object along the approach direction").
enum class ApproachConvention {
  /// The palm normal (HandDescription::palm_normal_H) along Pd, the palm centre on the line through
  /// the target: Berenson et al.'s convention; the default.
  kPalmNormal,
  /// The hand model's own grasp frame, its grasp centre point: the gcp z axis
  /// (HandDescription::gcp_approach_axis_H; R_y(-45 deg) z for the public ARMAR-III model) points
  /// along Pd and the origin of the URDF's "gcp" link travels along the line through the target (the
  /// palm centre when the URDF has no such link), as a simulator such as Simox moves that model.
  kGraspCenterPoint,
};

/// "palm_normal" or "gcp".
const char* approach_convention_name(ApproachConvention convention);

/// Parses "palm_normal" (also "palm") or "gcp"; false for anything else (convention untouched).
bool parse_approach_convention(const std::string& name, ApproachConvention* convention);

}  // namespace medial_grasp
