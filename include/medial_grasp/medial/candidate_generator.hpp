#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "medial_grasp/interfaces/grasp_candidate.hpp"
#include "medial_grasp/interfaces/hand_spec.hpp"
#include "medial_grasp/medial/candidate_set.hpp"
#include "medial_grasp/medial/medial_axis.hpp"
#include "medial_grasp/medial/slice_analysis.hpp"
#include "medial_grasp/perception/mesh_query.hpp"

namespace medial_grasp {

/// Default gap between the thumb's pad and an object rested against it [m]
/// (CandidateGeneratorOptions::thumb_clearance).
constexpr double kThumbClearance = 0.01;

/// Default largest tilt of an approach out of its slice plane for the thin-object placement
/// [rad] (CandidateGeneratorOptions::pinch_max_tilt): 10 degrees, half the smallest tilt the
/// tilted approaches of heuristics 1 and 2 take on the paper objects.
constexpr double kPinchMaxTilt = 10.0 * 3.14159265358979323846 / 180.0;

/// Parameters of the candidate heuristics of paper §II-D. The paper names few numbers; every
/// unnamed one is a field here. Angles in radians, lengths in metres, "planes" count slicing planes.
/// Frame convention of every candidate: see grasp_frame.hpp (roll 0 = fingers along object +z
/// projected onto the plane perpendicular to Pd).
struct CandidateGeneratorOptions {
  /// Which heuristics run (§II-D.1 to §II-D.6); heuristic 7 is `size_filter`.
  bool preference_direction = true;
  bool star = true;
  bool symmetry_axis = true;
  bool circle = true;
  bool two_clusters = true;
  bool top_bottom = true;
  /// Heuristic 7 (§II-D.7): drop candidates whose width perpendicular to the approach (along the
  /// finger direction, by ray casting through Pt, or through the structure's centre for rings and
  /// axis-aligned top grasps, the largest of the lines at that point and +- a quarter slice spacing
  /// along the slicing axis) exceeds HandSpec::largest_ball_diameter. Needs a mesh; without one
  /// nothing is filtered.
  bool size_filter = true;
  /// Heuristic 7 for the top and bottom grasps along the axis (§II-D.6; issue 10): their width
  /// across the end face is compared with HandSpec::end_face_limit() of their preshape, the largest
  /// end face the hand closes on when moved this way (measured on objects longer than the hand),
  /// instead of with the largest ball. With the palm normal along the approach the ARMAR-III hand
  /// closes on no end face wider than 0.025 m, in either preshape: the palm lands on the face and
  /// the straight thumb lies along the side. A limit of 0 drops every such grasp in that preshape.
  /// Off: they are compared with the ball, as every other grasp. Part of size_filter (needs it on,
  /// and a mesh); rim grasps keep their wall-thickness test.
  bool end_face_limit = true;
  /// Heuristic 7's ray test on the approach line itself (issue 10): drop candidates whose line
  /// through Pt along Pd does not run through the object's interior, counted in
  /// CandidateSet::filtered_by_size. Slices take every medial point into its nearest plane
  /// (§II-C.1), so the small balls under a top face can land in a plane just above the object
  /// (the detergent's cap, 0.6 mm; the spray's head, 3.6 mm), and a plane can lie in an end face
  /// (the support plane under a flat bottom): a side grasp there aims at nothing or along the
  /// boundary. Tested on the two lines 0.01 slice spacing beside Pt along the slicing axis (made
  /// perpendicular to Pd), both of which must cross the object, so that a line in a face's plane
  /// fails however the ray caster treats the face's edges. Top grasps along the axis are tested on
  /// their own line and stay. Needs a mesh, as size_filter does.
  bool approach_must_meet_object = true;
  /// Heuristic 7, placement (issue 10): with a hand whose thumb runs along the approach
  /// (HandSpec::thumb_side_room > 0, the palm normal convention), move the target Pt along the
  /// finger direction so that an object narrower than that room rests `thumb_clearance` from the
  /// thumb's pad instead of in the middle of the largest ball's room, where the curled fingertips
  /// close in front of the thumb before it reaches the object. The object's reach towards the thumb
  /// is measured by rays along the finger direction through Pt + t Pd, t in [-D / 2, D] in D / 10
  /// steps (D = HandSpec::largest_ball_diameter: the depth the hand grasps). Pt moves by
  /// thumb_side_room - thumb_clearance - reach when that is positive; wider objects and rim grasps
  /// (local wall widths) stay. Needs a mesh, as size_filter does.
  bool rest_against_thumb = true;
  /// Heuristic 7, placement of thin objects (issue 10; our extension): with a hand that publishes
  /// HandSpec::pinch_width and pinch_shift (the ARMAR-III hand, with figures of its own for each
  /// approach convention), a candidate whose section is shallower than pinch_width along the
  /// approach (the object's extent on the approach line through Pt and on the lines the size
  /// filter's slab offsets give) is placed pinch_shift towards the fingertips from the line the
  /// hand's point travels on (Pt moves by -pinch_shift finger_direction(Pd, Pr), across the
  /// approach) instead of being rested against the thumb (palm normal) or left on its structure
  /// (gcp frame). With the palm normal the thumb's joint sits 4 cm in front of the palm, so a
  /// section shallower than about 5 cm lies behind it and the curled fingertips meet the thumb in
  /// front of the object, while further out the thumb presses it against the finger pads; with the
  /// gcp frame on a section under 5.5 cm, mostly only the d_back = 0 grasps close (held-out
  /// candle, 0.05 m: 805 of 832 side grasps, 83 of 832 with 0.025 m; placed so, 800 and 800). The depth, not the
  /// width across the approach: a hand meeting a box's corner has a thin width across the approach
  /// line there, and the box behind it.
  /// Only approaches within pinch_max_tilt of the slice plane are placed so: the thumb presses
  /// along the approach, and on a tilted one (heuristics 1 and 2, towards the branching vertices
  /// of adjacent planes) that push leaves the side faces' friction cones (the prismatic box's
  /// tilted star grasps, 20-50 degrees: 29 % force closure placed so, 53 % rested against the
  /// thumb; its horizontal ones 89 % against 42 %). Rim and end-face grasps stay. Needs a mesh and
  /// size_filter, as rest_against_thumb does.
  bool pinch_thin_objects = true;
  /// Largest angle between the approach and the slice plane for the thin-object placement [rad]
  /// (in [0, pi/2], finite).
  double pinch_max_tilt = kPinchMaxTilt;
  /// Gap left between the thumb's pad and the object it rests against [m] (>= 0, finite). 1 cm:
  /// the middle of the plateau measured on the prismatic box (49.7-51.7 % force closure from 0.5
  /// to 1.5 cm, 24.5 % at 0.25 cm, where the pad grazes the object on the approach).
  double thumb_clearance = kThumbClearance;
  /// Heuristic 7, thumb side (issue 10; the paper's rolls "that make it probable that the fingers
  /// will be able to wrap around the object", §II-D.1): with a hand whose thumb runs along the
  /// approach (HandSpec::thumb_side_room and thumb_reach > 0) and flip_rolls on, every roll has a
  /// twin rolled by pi with the thumb on the other side of the approach line. The thumb's line
  /// (through Pt + thumb_side_room on the thumb's side, along Pd) is blocked when it meets the
  /// object before the palm centre's line does, or less than thumb_reach after it. A candidate whose
  /// thumb line is blocked while its twin's is clear is dropped (counted in
  /// CandidateSet::filtered_by_size): the thumb would land on another part of the object (a cup's
  /// handle) and stop the hand. When both or neither are blocked both stay. Tested on Pt before
  /// rest_against_thumb moves it. Needs a mesh, as size_filter does.
  bool choose_thumb_side = true;

  /// d_back values each (Pd, Pt, Pr, Pp) is expanded with [m] (paper §III: 0 and 2.5 cm).
  std::vector<double> d_back{0.0, 0.025};
  /// Per-heuristic replacement of `d_back` (e.g. {kTwoClusters, {0.07, 0.08}}).
  std::map<Heuristic, std::vector<double>> d_back_by_heuristic;
  /// Per-object region (object frame box) whose candidates use `handle_d_back` instead (the
  /// pitcher's handle: 7 and 8 cm). Ignored while min > max in any coordinate or handle_d_back is
  /// empty.
  Eigen::Vector3d handle_box_min = Eigen::Vector3d::Constant(1.0);
  Eigen::Vector3d handle_box_max = Eigen::Vector3d::Constant(-1.0);
  std::vector<double> handle_d_back;
  /// Preshape of all candidates except the spherical top grasps; empty: HandSpec::default_preshape.
  std::string preshape;
  /// Preshape used for top/bottom grasps on circles and symmetry-axis elements when the hand has
  /// it (§II-D.6); empty disables.
  std::string spherical_preshape = "spherical";
  /// Also emit every roll turned by pi (thumb and fingers swapped).
  bool flip_rolls = true;

  /// Window of adjacent planes on each side searched by heuristics 1-4 (tilted approaches, axis
  /// fits; an axis needs the centres of at least three planes, else it is the slicing axis), and
  /// the number of planes from each end the top/bottom heuristic looks at (it uses the end-most of
  /// them that holds a star with ring, or else a circle or symmetry-axis element).
  int adjacent_planes = 2;
  int top_bottom_planes = 2;
  /// Two structures in adjacent planes belong together when their reference points (branching
  /// vertex, CoG) are closer in the plane than match_distance_factor * rho.
  double match_distance_factor = 5.0;

  /// Heuristics 3 and 4: number of approach azimuths perpendicular to the axis (over a full turn);
  /// each gets the one wrapping roll (fingers perpendicular to the axis), and its flip.
  int axis_azimuths = 32;
  /// Heuristics 1, 2 and 5: roll offsets [rad] added to each "wrapping" roll (fingers
  /// perpendicular to the structure's axis, §II-D.1: "roll angles Pr that make it probable that the
  /// fingers will be able to wrap around the object"). Default {0}: the wrapping roll only (two
  /// with flip_rolls). Offsets such as +-45 deg turn the closing plane off the cross-section: on a
  /// cylinder the chord to wrap grows by 1/cos(offset) and the thumb, which sticks out along Pd
  /// 0.05 m beside the palm centre, lands on the object first (salt can, issue 10: 216 side
  /// candidates with +-45 deg, 3 % force closure, against 100 % for the wrapping roll). Not used for
  /// rings (heuristic 4).
  std::vector<double> wrap_roll_offsets{0.0};
  /// Heuristics 1 and 2 also emit the roll a quarter turn from the wrapping roll (fingers along the
  /// slicing axis), so the hand may wrap either extent of a box's cross-section.
  bool cross_rolls = true;
  /// Whether the tilted approaches of heuristics 1 and 2 (towards the branching vertices of
  /// adjacent planes) get the cross roll too. Off by default: a tilted approach is there "to make
  /// our hand better conform to the surface of the object" (§II-D.1, Fig. 2f-g), with the roll
  /// chosen from the same vertices so that the fingers wrap around, i.e. the wrapping roll. The
  /// cross roll closes the hand in the tilt's own plane, across the slicing axis at the tilt angle,
  /// where the contact normals lie outside mu = 0.5 friction cones (measured 2026-12-22 with the gcp
  /// frame: 0-3 % force closure on the prismatic box, bread box, detergent and spray).
  bool cross_rolls_on_tilted = false;

  /// Heuristic 2: a three-spike star is symmetric about a spike when the two other spikes make
  /// angles with it that differ by less than this and their lengths differ by less than
  /// star_symmetry_length_tolerance (relative to the longer one).
  double star_symmetry_angle_tolerance = 0.17453292519943295;  // 10°
  double star_symmetry_length_tolerance = 0.25;
  /// Heuristic 2 looks at adjacent planes for the three-spike test too (issue 10): the spike
  /// directions (unit vectors) and lengths it tests are the means over this star and the
  /// three-spike stars of the adjacent_planes planes on either side whose branching vertex lies
  /// within match distance, each of their spikes matched one to one to the closest in direction.
  /// One plane's spikes end at single Voronoi vertices near the corners, and their noise decides
  /// alone whether an equilateral star looks symmetric about exactly one spike: on the prismatic
  /// box 9 of 23 planes became preference directions (2 approaches instead of one per spike),
  /// 2 with the mean over 5 planes. The approaches still use the plane's own spikes. False: the
  /// plane's spikes alone.
  bool star_symmetry_over_adjacent_planes = true;
  /// Heuristic 2: a four-spike star is a square when opposite spikes are anti-parallel within this
  /// angle and the spike lengths differ by less than star_symmetry_length_tolerance.
  double square_angle_tolerance = 0.17453292519943295;  // 10°

  /// Heuristic 5: two clusters are "close" when their CoGs are less than
  /// two_cluster_close_factor * HandSpec::aperture apart; "small" when the hull area is below
  /// two_cluster_small_area [m^2]; one is "significantly smaller" when its hull area is below
  /// two_cluster_ratio times the other's.
  double two_cluster_close_factor = 1.0;
  double two_cluster_small_area = 0.001;
  double two_cluster_ratio = 0.1;

  /// Heuristic 6: rolls of the axis-aligned top/bottom grasps on circles and symmetry-axis
  /// elements: top_rolls values k * pi / top_rolls (half a turn; flip_rolls adds the other half).
  int top_rolls = 4;
  /// Heuristic 6: rim grasps of open objects at rim_azimuths points around the rim (the ring
  /// point nearest each azimuth), each with the finger direction radial and its flip (thumb inside
  /// or outside): the rolls that put the rim wall in the closing plane, between thumb and fingers
  /// (§II-D.6). The paper names neither the number of points nor the rolls; its salad bowl's 504
  /// candidates would need 126 points with these rolls, more than any spacing tied to rho (one
  /// point per rho on the bowl: 52), so the count stays a fixed documented choice.
  int rim_azimuths = 32;
  /// Heuristic 6: rim grasps approach down the wall's medial sheet at their azimuth (from the
  /// rim's ring to the deepest co-axial ring at most HandSpec::largest_ball_diameter further in,
  /// each at its median radius), so that on a flared vessel (the salad bowl) the thumb, which runs
  /// along the approach, follows the wall instead of cutting into it. On a straight wall this is
  /// the axis. False: every rim grasp approaches along the axis (issue 10 measured both).
  bool rim_along_wall = true;
  /// Heuristic 6 on flat objects (our extension, issue 10): when the medial axis is a sheet parallel
  /// to the support (lying_flat_axes() with support_normal: a remote, a phone or a soap bar lying
  /// flat), also grasp it from above, approaching against support_normal. One target per slice
  /// spacing along the sheet's first axis (the mean of the medial centres in that slab, at least
  /// three of them, and inside the object when a mesh is given, so that a bowl's hollow is not
  /// one), each with the fingers along the sheet's second axis and along its first, and their
  /// flips. The paper's top grasps (§II-D.6) align the roll with the preference direction of the
  /// planes near the top; a flat object's support planes hold its sheet whole, where the spanning
  /// tree has no such structure (the remote, 0.022 m high: 3 planes, one preference direction on
  /// the support and two unclassified; 12 candidates, all from one star at one end). Heuristic 7 filters them like
  /// every other grasp; its pinch placement (pinch_thin_objects) takes them by their width across
  /// the fingers against HandSpec::flat_pinch_width instead of their depth along the approach (from
  /// above a flat object is always shallow): narrower ones are moved pinch_shift towards the
  /// fingertips, wider ones rested against the thumb (palm normal) or left on the sheet (gcp
  /// frame). A hand without that figure places them as every other grasp. Needs top_bottom.
  bool flat_top_grasps = true;
  /// The support plane's outward normal in the object frame (finite, non-zero; normalised where
  /// used): the paper's slicing axis (SliceAnalysisOptions::axis), which the pipeline sets.
  Eigen::Vector3d support_normal = Eigen::Vector3d::UnitZ();
  /// Heuristic 6: an end is open when a ray cast along the axis through the ring's centre from
  /// outside first hits the object more than opening_depth_factor * rho beyond the end plane.
  double opening_depth_factor = 3.0;
};

/// Options of the whole medial-axis planner (§II-C and §II-D).
struct MedialPlannerOptions {
  SliceAnalysisOptions slicing;
  CandidateGeneratorOptions generation;
  /// Automatic slicing orientation (the paper's future work): slice along each principal axis of
  /// the medial points and merge the candidates; otherwise slice along slicing.axis only.
  bool automatic_axes = false;
  /// Also slice along lying_long_axis() when the object is elongated and lies across the slicing
  /// axis, and merge those planes' candidates with the support planes' (our extension, issue 10;
  /// ignored with automatic_axes). An upright or round object gives no such axis and the same
  /// candidates as without it.
  bool long_axis = true;
};

/// Candidates from the structures of one slice analysis (paper §II-D heuristics 1-7). `medial_axis`
/// must be the axis `analysis` was computed from (radii are looked up by member index); `mesh` is
/// used for heuristic 7's width estimate and the opening test of heuristic 6, and may be null
/// (then no size filter and every end counts as closed). Ids are dense. Bad options (negative
/// counts, empty d_back) throw std::invalid_argument.
CandidateSet generate_candidates(const MedialAxis& medial_axis, const SliceAnalysis& analysis,
                                 const HandSpec& hand, const MeshQuery* mesh,
                                 const CandidateGeneratorOptions& options = {});

/// Candidates from several slice analyses of one medial axis (one per slicing axis), merged before
/// heuristic 7 and the d_back expansion, so that ids are dense over all of them and a grasp two
/// analyses propose is kept once. A null analysis throws std::invalid_argument, as bad options do.
CandidateSet generate_candidates(const MedialAxis& medial_axis, const std::vector<const SliceAnalysis*>& analyses,
                                 const HandSpec& hand, const MeshQuery* mesh,
                                 const CandidateGeneratorOptions& options = {});

/// The medial-axis planner: analyze_slices() then generate_candidates(), along options.slicing.axis
/// (and lying_long_axis() with long_axis) or (automatic_axes) each principal axis of the medial
/// points. An empty medial axis gives status
/// kDegenerate and no candidates. Stage times "slicing", "mst", "classification", "generation",
/// "size_filter" are summed over the axes.
CandidateSet plan_medial_grasps(const MedialAxis& medial_axis, const HandSpec& hand,
                                const MeshQuery* mesh, const MedialPlannerOptions& options = {});

/// Heuristic 7's width estimate: extent [m] of the object along the unit direction `direction`
/// through `point` (outermost crossings of the full line through the point), or, with
/// `local_only`, of the solid interval containing `point` (wall thickness). 0 when the line does
/// not cross the mesh twice.
double object_width(const MeshQuery& mesh, const Eigen::Vector3d& point,
                    const Eigen::Vector3d& direction, bool local_only = false);

}  // namespace medial_grasp
