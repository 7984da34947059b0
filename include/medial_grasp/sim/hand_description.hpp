#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "medial_grasp/interfaces/hand_spec.hpp"
#include "medial_grasp/interfaces/status.hpp"
#include "medial_grasp/sim/approach_convention.hpp"

namespace medial_grasp {

/// Schema tag of the hand companion file (JSON) read by load_hand_description().
inline constexpr const char* kHandDescriptionSchema = "medial_grasp/hand/1";

/// A named hand posture (paper §II-D: preshape Pp).
struct HandPreshape {
  /// Preshape name, e.g. "power".
  std::string name;
  /// Link whose frame is the tool point of this preshape (e.g. "tcp_power").
  std::string tool_frame;
  /// Free text from the companion file.
  std::string description;
  /// Joint values [rad or m] by joint name; joints not listed stay at 0.
  std::vector<std::pair<std::string, double>> joints;
};

/// One closing chain: the joints of a finger from the palm outwards (kinematic closing advances
/// them together, paper §III).
struct HandFinger {
  /// Finger name, e.g. "index".
  std::string name;
  /// Joint names, proximal first; each joint's parent link is the previous joint's child link.
  std::vector<std::string> joints;
  /// +1 when increasing the joint value closes the finger, -1 when decreasing it does.
  std::vector<double> closing_direction;
};

/// One actuator driving one or more joints with fixed ratios (used by the dynamic tests).
struct HandActuator {
  /// Actuator name.
  std::string name;
  /// Driven joints.
  std::vector<std::string> joints;
  /// Transmission ratio of each driven joint (joint torque = ratio * actuator torque).
  std::vector<double> ratios;
  /// Largest actuator torque [N m] (force [N] for prismatic joints).
  double max_torque = 0.0;
};

/// Content of a hand's companion file (`<hand>.hand.json`, schema "medial_grasp/hand/1"): the facts
/// the URDF cannot express. Vectors are in the hand_base frame H, lengths in metres.
struct HandDescription {
  /// Schema tag read from the file.
  std::string schema;
  /// Hand name, e.g. "armar3_right".
  std::string name;
  /// Absolute path of the URDF (the file's "urdf" entry resolved against the companion's folder).
  std::string urdf_path;
  /// Root link of the hand (gets the Free mobilizer).
  std::string base_link = "hand_base";
  /// Links that form the palm (palm contacts count as contacts).
  std::vector<std::string> palm_links;
  /// Unit palm normal (out of the palm), aligned with the approach direction Pd.
  Eigen::Vector3d palm_normal_H = Eigen::Vector3d(-1.0, 0.0, 0.0);
  /// Palm centre: the point that travels along the approach line through the target Pt.
  Eigen::Vector3d palm_center_H = Eigen::Vector3d::Zero();
  /// Unit finger direction (wrist to fingertips); roll 0 aligns it with the object's +z.
  Eigen::Vector3d finger_direction_H = Eigen::Vector3d(0.0, 0.0, 1.0);
  /// Unit approach axis of the alternative convention (the public model's grasp centre point z axis);
  /// equal to palm_normal_H when the file gives none.
  Eigen::Vector3d gcp_approach_axis_H = Eigen::Vector3d(-1.0, 0.0, 0.0);
  /// Diameter of the largest ball the hand encloses [m] (paper §II-D, heuristic 7), measured with
  /// the palm normal along the approach (ApproachConvention::kPalmNormal).
  double largest_ball_diameter = 0.10;
  /// The same diameter measured with the grasp centre point frame moved along the approach
  /// (ApproachConvention::kGraspCenterPoint) [m]; equal to largest_ball_diameter when the file gives
  /// none (optional field `gcp_largest_ball_diameter`).
  double gcp_largest_ball_diameter = 0.10;
  /// Largest opening between thumb and fingers [m].
  double aperture = 0.0;
  /// Optional field `thumb_side_room` [m]: with the palm normal along the approach, the distance
  /// along -finger_direction_H from the palm centre's approach line to the pad of the default
  /// preshape's thumb, which then runs along the approach; 0 (absent) when the hand has no such
  /// thumb. Published as HandSpec::thumb_side_room under ApproachConvention::kPalmNormal only.
  double thumb_side_room = 0.0;
  /// Optional field `thumb_reach` [m]: how far that thumb runs along the approach past the plane
  /// of the palm centre; 0 (absent) when the hand has no such thumb. Published as
  /// HandSpec::thumb_reach under ApproachConvention::kPalmNormal only.
  double thumb_reach = 0.0;
  /// Optional field `pinch_width` [m]: with the palm normal along the approach, the depth along
  /// the approach (a cylinder's diameter) below which a section grasped from the side, rested
  /// against the thumb (thumb_side_room), is not held: the thumb's joint sits in front of the
  /// palm, and on a shallower section the curled fingertips meet the thumb in front of it
  /// (sim/test/test_pinch_placement.cpp). 0 (absent): no such width. Published as
  /// HandSpec::pinch_width under ApproachConvention::kPalmNormal; given together with pinch_shift.
  double pinch_width = 0.0;
  /// Optional field `pinch_shift` [m]: how far towards the fingertips (finger_direction_H) from
  /// the palm centre such a section is placed instead, so that the thumb presses it against
  /// the finger pads. 0 (absent): none.
  double pinch_shift = 0.0;
  /// Optional field `gcp_pinch_width` [m], given together with gcp_pinch_shift: pinch_width
  /// measured with the grasp centre point frame moved along the approach and the gcp on the
  /// section's axis (ApproachConvention::kGraspCenterPoint, under which it is published as
  /// HandSpec::pinch_width). 0 (absent): none.
  double gcp_pinch_width = 0.0;
  /// Optional field `gcp_pinch_shift` [m]: pinch_shift for the grasp centre point frame, measured
  /// by the same sweep (published as HandSpec::pinch_shift under kGraspCenterPoint). 0 (absent):
  /// none.
  double gcp_pinch_shift = 0.0;
  /// Optional field `flat_pinch_width` [m]: with the palm normal along the approach, the width
  /// across the fingers below which a flat box grasped from above holds better pinched
  /// (pinch_shift towards the fingertips) than rested against the thumb
  /// (sim/test/test_flat_top_placement.cpp). Published as HandSpec::flat_pinch_width under
  /// ApproachConvention::kPalmNormal; needs pinch_width and pinch_shift. 0 (absent): none.
  double flat_pinch_width = 0.0;
  /// Optional field `gcp_flat_pinch_width` [m]: flat_pinch_width with the grasp centre point
  /// frame (against the gcp on the middle; published under kGraspCenterPoint); needs
  /// gcp_pinch_width and gcp_pinch_shift. 0 (absent): none.
  double gcp_flat_pinch_width = 0.0;
  /// Optional field `largest_end_face_diameter` (an object of preshape name to metres, each >= 0
  /// and finite, names among `preshapes`): the largest end face of a cylinder longer than the
  /// hand that a grasp along its axis closes on in force closure, measured with the palm normal
  /// along the approach (sim/test/test_largest_end_face.cpp). Empty when absent.
  std::map<std::string, double> largest_end_face_diameter;
  /// Optional field `gcp_largest_end_face_diameter`: the same, measured with the grasp centre point
  /// frame moved along the approach; equal to largest_end_face_diameter when absent.
  std::map<std::string, double> gcp_largest_end_face_diameter;
  /// Preshape used when a candidate does not name another.
  std::string default_preshape;
  /// Preshapes in file order.
  std::vector<HandPreshape> preshapes;
  /// Closing chains.
  std::vector<HandFinger> fingers;
  /// Actuators.
  std::vector<HandActuator> actuators;

  /// The HandSpec the medial package reads (name, preshapes, palm frame facts, ball, aperture).
  /// Its largest_ball_diameter is the one measured under `convention`, the evaluator's, so that
  /// heuristic 7 asks what this hand, moved this way, can grasp.
  HandSpec to_hand_spec(ApproachConvention convention = ApproachConvention::kPalmNormal) const;
  /// largest_ball_diameter or gcp_largest_ball_diameter, by convention [m].
  double largest_ball_diameter_for(ApproachConvention convention) const;
  /// largest_end_face_diameter or gcp_largest_end_face_diameter, by convention.
  const std::map<std::string, double>& largest_end_face_diameter_for(ApproachConvention convention) const;
  /// The preshape with this name, or nullptr.
  const HandPreshape* find_preshape(const std::string& preshape) const;
};

/// Reads a companion file. Returns kIoError when the file cannot be read and kInvalidInput (naming
/// the file and the field) for malformed JSON, a wrong schema tag, missing fields, non-unit or
/// non-finite vectors, palm normal not perpendicular to the finger direction, or a default preshape
/// that is not defined. Joint and link names are checked against the URDF by HandModel::load().
Status load_hand_description(const std::string& path, HandDescription* out);

}  // namespace medial_grasp
