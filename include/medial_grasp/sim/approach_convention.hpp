#pragma once

#include <string>

namespace medial_grasp {

/// Which hand axis the executor aligns with a candidate's approach direction Pd (§III: "moving the
/// hand with its palm facing the object along the approach direction").
enum class ApproachConvention {
  /// The palm normal (HandDescription::palm_normal_H): Berenson et al.'s convention; the default.
  kPalmNormal,
  /// The hand model's own grasp approach axis, the grasp centre point's z axis
  /// (HandDescription::gcp_approach_axis_H; R_y(-45 deg) z for the public ARMAR-III model): the
  /// direction a simulator such as OpenRAVE or Simox moves that model along.
  kGraspCenterPoint,
};

/// "palm_normal" or "gcp".
const char* approach_convention_name(ApproachConvention convention);

/// Parses "palm_normal" (also "palm") or "gcp"; false for anything else (convention untouched).
bool parse_approach_convention(const std::string& name, ApproachConvention* convention);

}  // namespace medial_grasp
