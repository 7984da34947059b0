#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace medial_grasp {

/// The facts about a hand that candidate generation needs (paper §II-D), published by the sim
/// package from a hand's companion file so that the medial package never depends on sim.
/// All vectors are in the hand_base frame H; lengths in metres.
struct HandSpec {
  /// Hand name, e.g. "armar3_right".
  std::string name;
  /// Names of the preshapes the hand offers (e.g. "power", "precision", "parallel", "spherical").
  std::vector<std::string> preshapes;
  /// Preshape used when a heuristic does not ask for another ("parallel": thumb opposing fingers).
  std::string default_preshape = "parallel";
  /// Unit palm normal n_H (points out of the palm, towards the object when grasping).
  Eigen::Vector3d palm_normal_H = Eigen::Vector3d(-1.0, 0.0, 0.0);
  /// Palm centre p_HP: the point that travels along the approach line through the target.
  Eigen::Vector3d palm_center_H = Eigen::Vector3d(-0.013, 0.028, 0.09);
  /// Unit finger direction (wrist to fingertips); roll 0 aligns it with the object's +z.
  Eigen::Vector3d finger_direction_H = Eigen::Vector3d(0.0, 0.0, 1.0);
  /// Diameter of the largest ball the hand can stably enclose [m] (heuristic 7's size filter).
  double largest_ball_diameter = 0.10;
  /// Largest opening between thumb and fingers [m].
  double aperture = 0.197;
  /// Room on the thumb side of the approach line [m]: when the hand is moved palm normal first
  /// (Berenson et al.) and its thumb then runs along the approach, the distance along
  /// -finger_direction_H from the line the palm centre travels on to the thumb's pad. 0 when the
  /// thumb does not run along the approach (the grasp centre point frame, or a hand without such
  /// a thumb): heuristic 7 then leaves every target where its structure put it.
  double thumb_side_room = 0.0;
  /// How far that thumb, straight, runs along the approach past the plane of the palm centre to
  /// its tip [m]: the stretch of its line heuristic 7's thumb-side choice tests
  /// (CandidateGeneratorOptions::choose_thumb_side). 0 when thumb_side_room is 0.
  double thumb_reach = 0.0;
  /// Depth along the approach below which a section grasped from the side is not held where the
  /// approach convention puts it [m] (heuristic 7's pinch placement,
  /// CandidateGeneratorOptions::pinch_thin_objects): with the palm normal, rested against the
  /// thumb; with the grasp centre point frame, the gcp on the structure. 0: the hand publishes none
  /// for this convention.
  double pinch_width = 0.0;
  /// How far across the approach towards the fingertips (finger_direction_H projected onto the
  /// plane normal to the approach) from the line the hand's point travels on such an object is
  /// placed instead [m], so that the thumb presses it against the finger pads. 0 with pinch_width.
  double pinch_shift = 0.0;
  /// Width across the fingers below which a flat object grasped from above is placed pinch_shift
  /// towards the fingertips instead of where the approach convention puts it [m] (heuristic 7's
  /// placement of the flat top grasps, CandidateGeneratorOptions::flat_top_grasps): from above a
  /// flat object is always shallow, and its width decides. 0: the hand publishes none for this
  /// convention, and flat top grasps are placed as every other grasp.
  double flat_pinch_width = 0.0;
  /// Largest end face [m], per preshape name, that the hand closes on in force closure when it
  /// approaches along the axis of an object longer than the hand (heuristic 7's limit for the top
  /// and bottom grasps along the axis, §II-D.6). A preshape not in the map is limited by
  /// largest_ball_diameter alone; 0 means the hand, moved this way, closes on no end face in that
  /// preshape.
  std::map<std::string, double> largest_end_face_diameter;

  /// Heuristic 7's width limit for an end-face grasp in `preshape` [m]: its
  /// largest_end_face_diameter entry, capped by largest_ball_diameter; largest_ball_diameter when
  /// the preshape has no entry.
  double end_face_limit(const std::string& preshape) const {
    const auto it = largest_end_face_diameter.find(preshape);
    if (it == largest_end_face_diameter.end()) return largest_ball_diameter;
    return it->second < largest_ball_diameter ? it->second : largest_ball_diameter;
  }

  /// True when the hand offers the named preshape.
  bool has_preshape(const std::string& preshape) const {
    for (const auto& p : preshapes) {
      if (p == preshape) return true;
    }
    return false;
  }
};

}  // namespace medial_grasp
