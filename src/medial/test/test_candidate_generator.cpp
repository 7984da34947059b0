// Each heuristic of paper §II-D on a solid built to trigger it (exact medial axes, real meshes).
#include <cmath>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "medial_grasp/medial/candidate_generator.hpp"
#include "medial_grasp/medial/grasp_frame.hpp"
#include "test_candidate_shapes.hpp"

namespace medial_grasp {
namespace {

namespace ts = test_shapes;
constexpr double kRho = 0.01;
constexpr double kStep = 0.005;

HandSpec hand() {
  HandSpec h;
  h.name = "test_hand";
  h.preshapes = {"parallel", "spherical"};
  return h;
}

/// The ARMAR-III companion file's thumb-side room: palm centre line (z = 0.12) to the thumb's pad.
HandSpec hand_with_thumb_room() {
  HandSpec h = hand();
  h.thumb_side_room = 0.0507;
  return h;
}

/// One wrapping roll (plus its flip), 16 azimuths around axes and rims: the counts below are
/// written for these.
CandidateGeneratorOptions one_roll() {
  CandidateGeneratorOptions o;
  o.wrap_roll_offsets = {0.0};
  o.axis_azimuths = 16;
  o.rim_azimuths = 16;
  return o;
}

SliceAnalysisOptions slicing() {
  SliceAnalysisOptions o;
  o.rho = kRho;
  return o;
}

std::size_t count(const CandidateSet& set, Heuristic h) {
  auto it = set.by_heuristic.find(h);
  return it == set.by_heuristic.end() ? 0 : it->second;
}

/// The check: the ray from Pt backwards along -Pd leaves the object within r(Pt) + rho.
void expect_pointing_at_object(const CandidateSet& set, Heuristic h, const MedialAxis& axis,
                               const MeshQuery& query) {
  std::size_t checked = 0;
  for (const auto& c : set.candidates) {
    if (c.heuristic != h) continue;
    ++checked;
    const double leave = ts::leave_distance(query, c.target_O, -c.approach_O);
    const double r = ts::nearest_radius(axis, c.target_O);
    EXPECT_GT(leave, 0.0) << heuristic_name(h) << " candidate " << c.id;
    EXPECT_LE(leave, r + kRho + 1e-9) << heuristic_name(h) << " candidate " << c.id << " target "
                                      << c.target_O.transpose() << " approach "
                                      << c.approach_O.transpose();
    EXPECT_NEAR(c.approach_O.norm(), 1.0, 1e-9);
  }
  EXPECT_GT(checked, 0u) << heuristic_name(h);
}

void expect_dense_ids(const CandidateSet& set) {
  for (std::size_t i = 0; i < set.candidates.size(); ++i) EXPECT_EQ(set.candidates[i].id, i);
}

TEST(GraspFrame, RollConvention) {
  // Horizontal approach: roll 0 puts the fingers along +z.
  EXPECT_TRUE(roll_reference(Eigen::Vector3d(-1, 0, 0)).isApprox(Eigen::Vector3d::UnitZ()));
  // Vertical approach: object +x.
  EXPECT_TRUE(roll_reference(Eigen::Vector3d(0, 0, -1)).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(roll_reference(Eigen::Vector3d(0, 0, 3)).isApprox(Eigen::Vector3d::UnitX()));
  // Tilted approach: z projected.
  const Eigen::Vector3d d = Eigen::Vector3d(1, 0, -1).normalized();
  EXPECT_TRUE(roll_reference(d).isApprox(Eigen::Vector3d(1, 0, 1).normalized()));
  // Right-handed rotation about Pd: approach -x, roll pi/2 -> fingers along (-x) x z = +y.
  EXPECT_TRUE(finger_direction(Eigen::Vector3d(-1, 0, 0), M_PI / 2)
                  .isApprox(Eigen::Vector3d::UnitY()));
  for (double roll : {0.0, 0.3, 1.7, 3.1, 4.4, 6.0}) {
    const Eigen::Vector3d a = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
    EXPECT_NEAR(roll_for_finger_direction(a, finger_direction(a, roll)), roll, 1e-9);
  }
  EXPECT_THROW(roll_reference(Eigen::Vector3d::Zero()), std::invalid_argument);
}

TEST(CandidateGenerator, PreferenceDirectionOnALongBox) {
  // Box 16 x 6 x 12 cm: horizontal slices of its medial axis are preference directions; the
  // approaches run along the long axis onto the short faces, the fingers wrapping the 6 cm width;
  // the quarter-turn rolls would have to enclose the 12 cm height and are dropped by heuristic 7.
  const MeshQuery query(ts::box(0.16, 0.06, 0.0, 0.12));
  MedialAxis axis;
  for (int k = 3; k <= 9; ++k) ts::add_rectangle_slice(&axis, 0.16, 0.06, 0.01 * k, kStep);
  const SliceAnalysis analysis = analyze_slices(axis, slicing());
  ASSERT_EQ(analysis.slices.size(), 7u);
  for (const auto& s : analysis.slices) {
    ASSERT_EQ(s.clusters.size(), 1u);
    EXPECT_EQ(s.clusters[0].structure, SliceStructure::kPreferenceDirection);
  }
  const CandidateSet set = generate_candidates(axis, analysis, hand(), &query, one_roll());
  // 7 slices, 2 approaches each with 4 rolls (wrap, cross, both flipped), plus 2 tilted ones per
  // matched neighbour plane (22 pairs) with the wrapping roll and its flip; 2 d_back values.
  EXPECT_EQ(set.generated, 2u * (7 * 4 + 22 * 2) * 2);
  EXPECT_EQ(set.filtered_by_size, 2u * 7 * 2 * 2);  // the in-plane cross rolls
  EXPECT_EQ(count(set, Heuristic::kPreferenceDirection), 2u * (7 + 22) * 2 * 2);
  EXPECT_EQ(set.candidates.size(), set.generated - set.filtered_by_size);
  expect_dense_ids(set);
  expect_pointing_at_object(set, Heuristic::kPreferenceDirection, axis, query);
  bool plus_x = false, minus_x = false;
  for (const auto& c : set.candidates) {
    const Eigen::Vector3d f = finger_direction(c.approach_O, c.roll);
    EXPECT_GT(std::abs(f.y()), 0.99);  // kept rolls wrap the 6 cm width
    plus_x |= c.approach_O.x() > 0.999;
    minus_x |= c.approach_O.x() < -0.999;
    EXPECT_TRUE(c.d_back == 0.0 || c.d_back == 0.025);
    EXPECT_EQ(c.preshape, "parallel");
  }
  EXPECT_TRUE(plus_x && minus_x);
}

/// The 16 x 6 x 12 cm box of PreferenceDirectionOnALongBox.
struct LongBox {
  MeshQuery query{ts::box(0.16, 0.06, 0.0, 0.12)};
  MedialAxis axis;
  SliceAnalysis analysis;
  LongBox() {
    for (int k = 3; k <= 9; ++k) ts::add_rectangle_slice(&axis, 0.16, 0.06, 0.01 * k, kStep);
    analysis = analyze_slices(axis, slicing());
  }
  CandidateSet candidates(const HandSpec& h, const CandidateGeneratorOptions& o) const {
    return generate_candidates(axis, analysis, h, &query, o);
  }
};

/// Target of `moved` minus target of `kept` along the finger direction, after checking that
/// both sets hold the same grasps otherwise and that no target moved across the finger direction.
std::vector<double> target_shifts(const CandidateSet& moved, const CandidateSet& kept) {
  std::vector<double> shifts;
  EXPECT_EQ(moved.candidates.size(), kept.candidates.size());
  for (std::size_t i = 0; i < std::min(moved.candidates.size(), kept.candidates.size()); ++i) {
    const GraspCandidate& m = moved.candidates[i];
    const GraspCandidate& k = kept.candidates[i];
    EXPECT_TRUE(m.approach_O.isApprox(k.approach_O));
    EXPECT_DOUBLE_EQ(m.roll, k.roll);
    const Eigen::Vector3d f = finger_direction(k.approach_O, k.roll);
    const Eigen::Vector3d d = m.target_O - k.target_O;
    EXPECT_LT((d - d.dot(f) * f).norm(), 1e-9) << "candidate " << i;
    shifts.push_back(d.dot(f));
  }
  return shifts;
}

/// Target shifts along the finger direction of the long box's candidates with the thumb rest
/// against the same candidates without it (`o.rest_against_thumb` is overridden).
std::vector<double> long_box_shifts(const HandSpec& h, CandidateGeneratorOptions o) {
  const LongBox box;
  o.rest_against_thumb = true;
  const CandidateSet rested = box.candidates(h, o);
  o.rest_against_thumb = false;
  const CandidateSet kept = box.candidates(h, o);
  EXPECT_FALSE(kept.candidates.empty());
  return target_shifts(rested, kept);
}

TEST(CandidateGenerator, NarrowObjectRestsAgainstTheThumb) {
  // The 6 cm box reaches 3 cm towards the thumb from the approach line through its central
  // sheet; the target moves along the finger direction by room - clearance - reach
  // = 0.0507 - 0.01 - 0.03 m, so the box's thumb-side face lies 1 cm from the thumb's pad.
  const std::vector<double> shifts = long_box_shifts(hand_with_thumb_room(), one_roll());
  ASSERT_FALSE(shifts.empty());
  for (double shift : shifts) EXPECT_NEAR(shift, 0.0107, 1e-9);
}

TEST(CandidateGenerator, ObjectFillingTheThumbRoomStaysOnItsStructure) {
  // With a 2.5 cm clearance the room left (0.0257 m) is less than the box's 3 cm reach.
  CandidateGeneratorOptions o = one_roll();
  o.thumb_clearance = 0.025;
  const std::vector<double> shifts = long_box_shifts(hand_with_thumb_room(), o);
  ASSERT_FALSE(shifts.empty());
  for (double shift : shifts) EXPECT_EQ(shift, 0.0);
}

TEST(CandidateGenerator, HandWithoutThumbRoomKeepsTargets) {
  // HandSpec::thumb_side_room 0: the grasp centre point frame, or a hand whose thumb does not run
  // along the approach.
  const std::vector<double> shifts = long_box_shifts(hand(), one_roll());
  ASSERT_FALSE(shifts.empty());
  for (double shift : shifts) EXPECT_EQ(shift, 0.0);
}

/// A hand that pinches sections shallower than `width` along the approach 3 cm towards the
/// fingertips.
HandSpec hand_that_pinches(double width) {
  HandSpec h = hand_with_thumb_room();
  h.pinch_width = width;
  h.pinch_shift = 0.03;
  return h;
}

/// Target shifts of the long box's candidates with the thin-object placement against the same
/// candidates without it, neither rested against the thumb.
std::vector<double> long_box_pinch_shifts(const HandSpec& h, CandidateGeneratorOptions o,
                                          std::vector<GraspCandidate>* kept_out = nullptr) {
  const LongBox box;
  o.rest_against_thumb = false;
  o.pinch_thin_objects = true;
  const CandidateSet pinched = box.candidates(h, o);
  o.pinch_thin_objects = false;
  const CandidateSet kept = box.candidates(h, o);
  EXPECT_FALSE(kept.candidates.empty());
  if (kept_out != nullptr) *kept_out = kept.candidates;
  return target_shifts(pinched, kept);
}

TEST(CandidateGenerator, ThinSectionIsPlacedTowardsTheFingertips) {
  // The box is 16 cm deep along the approaches in its slice planes, less than a 17 cm pinch width:
  // they move their target 3 cm against the finger direction (the object 3 cm towards the
  // fingertips).
  std::vector<GraspCandidate> kept;
  const std::vector<double> shifts = long_box_pinch_shifts(hand_that_pinches(0.17), one_roll(), &kept);
  ASSERT_EQ(shifts.size(), kept.size());
  std::size_t in_plane = 0;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    if (std::abs(kept[i].approach_O.z()) > 1e-9) continue;
    ++in_plane;
    EXPECT_NEAR(shifts[i], -0.03, 1e-9) << "candidate " << i;
  }
  EXPECT_GT(in_plane, 0u);
}

TEST(CandidateGenerator, TiltedApproachesAreNotPinched) {
  // The tilted approaches towards the neighbour planes' branching vertices stay where they are
  // when their tilt out of the slice plane exceeds pinch_max_tilt, and are placed when it does not
  // (a 25 cm pinch width: deeper than any chord of the 16 x 6 x 12 cm box).
  std::vector<GraspCandidate> kept;
  CandidateGeneratorOptions o = one_roll();
  std::size_t steep = 0, shallow = 0;
  for (double max_tilt : {0.0, M_PI / 2}) {
    o.pinch_max_tilt = max_tilt;
    const std::vector<double> shifts = long_box_pinch_shifts(hand_that_pinches(0.25), o, &kept);
    ASSERT_EQ(shifts.size(), kept.size());
    for (std::size_t i = 0; i < kept.size(); ++i) {
      const double tilt = std::asin(std::min(1.0, std::abs(kept[i].approach_O.z())));
      if (tilt < 1e-6) continue;
      (max_tilt == 0.0 ? steep : shallow) += 1;
      EXPECT_NEAR(shifts[i], max_tilt == 0.0 ? 0.0 : -0.03, 1e-9) << "candidate " << i << ", tilt " << tilt;
    }
  }
  EXPECT_GT(steep, 0u);
  EXPECT_EQ(steep, shallow);
}

TEST(CandidateGenerator, SectionDeeperThanThePinchWidthIsNotPinched) {
  // The box's 16 cm along the approach against a 15 cm pinch width, although it is 6 cm across the
  // approach (the ARMAR-III figure is 5 cm).
  const std::vector<double> shifts = long_box_pinch_shifts(hand_that_pinches(0.15), one_roll());
  ASSERT_FALSE(shifts.empty());
  for (double shift : shifts) EXPECT_EQ(shift, 0.0);
}

TEST(CandidateGenerator, PinchedSectionIsNotAlsoRestedAgainstTheThumb) {
  // With the thumb rest on as well the placement is the pinch's alone: -0.03, not -0.03 + 0.0107.
  CandidateGeneratorOptions o = one_roll();
  const LongBox box;
  const CandidateSet pinched = box.candidates(hand_that_pinches(0.17), o);
  o.rest_against_thumb = false;
  o.pinch_thin_objects = false;
  const CandidateSet kept = box.candidates(hand_that_pinches(0.17), o);
  const std::vector<double> shifts = target_shifts(pinched, kept);
  ASSERT_EQ(shifts.size(), kept.candidates.size());
  for (std::size_t i = 0; i < shifts.size(); ++i) {
    if (std::abs(kept.candidates[i].approach_O.z()) > 1e-9) continue;
    EXPECT_NEAR(shifts[i], -0.03, 1e-9) << "candidate " << i;
  }
}

TEST(CandidateGenerator, BadPinchTiltThrows) {
  const LongBox box;
  CandidateGeneratorOptions o = one_roll();
  for (double bad : {-0.1, 2.0, std::nan("")}) {
    o.pinch_max_tilt = bad;
    EXPECT_THROW(box.candidates(hand_that_pinches(0.17), o), std::invalid_argument) << bad;
  }
}

TEST(CandidateGenerator, BentChainIsApproachedAlongItsPrincipalAxis) {
  // An H whose two upper spikes are gone (the object-angle floor removed the sheets of obtuse
  // corners): the central sheet from x = -0.04 to 0.04 at y = 0.01 and two spikes down to
  // (+-0.06, -0.02). No branching vertex: a chain, a preference direction by its ends. The
  // in-plane approaches run along x on the chain's principal axis through its CoG, not through
  // the spike tips at y = -0.02.
  MedialAxis axis;
  const double z = 0.05, r = 0.02;
  ts::add_segment(&axis, {-0.06, -0.02, z}, {-0.04, 0.01, z}, 0.5 * r, r, kStep);
  ts::add_segment(&axis, {-0.04, 0.01, z}, {0.04, 0.01, z}, r, r, kStep, true);
  ts::add_segment(&axis, {0.04, 0.01, z}, {0.06, -0.02, z}, r, 0.5 * r, kStep, true);
  const SliceAnalysis analysis = analyze_slices(axis, slicing());
  ASSERT_EQ(analysis.slices.size(), 1u);
  ASSERT_EQ(analysis.slices[0].clusters.size(), 1u);
  const Cluster& chain = analysis.slices[0].clusters[0];
  ASSERT_EQ(chain.structure, SliceStructure::kPreferenceDirection);
  ASSERT_TRUE(chain.branching_vertices.empty());
  ASSERT_EQ(chain.chain_ends.size(), 2u);
  CandidateGeneratorOptions o = one_roll();
  o.top_bottom = false;
  const CandidateSet set = generate_candidates(axis, analysis, hand(), nullptr, o);
  ASSERT_GT(count(set, Heuristic::kPreferenceDirection), 0u);
  for (const auto& c : set.candidates) {
    EXPECT_NEAR(std::abs(c.approach_O.x()), 1.0, 1e-9);
    EXPECT_NEAR(c.target_O.y(), chain.cog.y(), 1e-9);
    EXPECT_GT(c.target_O.y(), 0.0);
  }
}

TEST(CandidateGenerator, TiltedApproachesGetTheCrossRollOnlyWhenAsked) {
  // Same box; with cross_rolls_on_tilted the 22 tilted pairs get the cross roll and its flip too,
  // and heuristic 7 drops them (they would close the hand across the 12 cm height at the tilt).
  const MeshQuery query(ts::box(0.16, 0.06, 0.0, 0.12));
  MedialAxis axis;
  for (int k = 3; k <= 9; ++k) ts::add_rectangle_slice(&axis, 0.16, 0.06, 0.01 * k, kStep);
  const SliceAnalysis analysis = analyze_slices(axis, slicing());
  CandidateGeneratorOptions o = one_roll();
  const CandidateSet without = generate_candidates(axis, analysis, hand(), &query, o);
  o.cross_rolls_on_tilted = true;
  const CandidateSet with = generate_candidates(axis, analysis, hand(), &query, o);
  EXPECT_EQ(with.generated, without.generated + 2u * 22 * 2 * 2);
  EXPECT_EQ(with.candidates.size(), without.candidates.size());
  for (const auto& c : without.candidates) {
    if (std::abs(c.approach_O.z()) < 1e-9) continue;
    // Tilted: the fingers stay horizontal, wrapping the 6 cm width.
    EXPECT_LT(std::abs(finger_direction(c.approach_O, c.roll).z()), 1e-9);
  }
}

std::vector<Eigen::Vector2d> triangle(double side) {
  const double R = side / std::sqrt(3.0);
  std::vector<Eigen::Vector2d> t;
  for (int k = 0; k < 3; ++k) {
    const double a = M_PI / 2 + 2 * M_PI * k / 3;
    t.emplace_back(R * std::cos(a), R * std::sin(a));
  }
  return t;
}

void add_star_slice(MedialAxis* axis, const std::vector<Eigen::Vector2d>& tips, double r_center,
                    double z) {
  axis->centers.emplace_back(0, 0, z);
  axis->radii.push_back(r_center);
  axis->object_angles.push_back(M_PI);
  for (const auto& t : tips) {
    ts::add_segment(axis, Eigen::Vector3d(0, 0, z), Eigen::Vector3d(t.x(), t.y(), z) * 0.95,
                    r_center, 0.05 * r_center, kStep, true);
  }
}

TEST(CandidateGenerator, StarOnATriangularPrism) {
  const auto tri = triangle(0.09);
  const MeshQuery query(ts::prism(tri, 0.0, 0.09));
  const double inradius = 0.09 / (2 * std::sqrt(3.0));
  MedialAxis axis;
  for (int k = 3; k <= 6; ++k) add_star_slice(&axis, tri, inradius, 0.01 * k);
  const SliceAnalysis analysis = analyze_slices(axis, slicing());
  for (const auto& s : analysis.slices) {
    ASSERT_EQ(s.clusters.size(), 1u);
    EXPECT_EQ(s.clusters[0].structure, SliceStructure::kStar);
    EXPECT_EQ(s.clusters[0].spikes.size(), 3u);
  }
  const CandidateSet set = generate_candidates(axis, analysis, hand(), &query, one_roll());
  // Equilateral: symmetric about all three spikes, so one approach per spike (not the exception).
  // 4 slices x 3 spikes x (1 in-plane approach x 4 rolls + matched neighbours: 2, 3, 3, 2 -> 10
  // tilted approaches / 4 slices x 2 wrapping rolls) x 2 d_back.
  EXPECT_EQ(count(set, Heuristic::kStar), (4u * 4 + 10u * 2) * 3 * 2);
  EXPECT_EQ(set.filtered_by_size, 0u);
  expect_pointing_at_object(set, Heuristic::kStar, axis, query);
  std::set<long> azimuths;
  for (const auto& c : set.candidates) {
    if (std::abs(c.approach_O.z()) > 1e-9) continue;  // tilted
    azimuths.insert(std::lround(std::atan2(c.approach_O.y(), c.approach_O.x()) * 180 / M_PI));
  }
  // From each corner towards the centre: -90, 30, 150 degrees.
  EXPECT_EQ(azimuths, (std::set<long>{-90, 30, 150}));
}

TEST(CandidateGenerator, StarExceptionsIsoscelesAndSquare) {
  // Isosceles star (one long spike along +y, two short ones mirrored): a preference direction
  // along the long spike: approaches -y (onto the apex) and +y.
  MedialAxis iso;
  add_star_slice(&iso, {{0.0, 0.08}, {-0.04, -0.03}, {0.04, -0.03}}, 0.02, 0.05);
  auto analysis = analyze_slices(iso, slicing());
  ASSERT_EQ(analysis.slices.size(), 1u);
  ASSERT_EQ(analysis.slices[0].clusters[0].structure, SliceStructure::kStar);
  CandidateGeneratorOptions o = one_roll();
  o.top_bottom = false;
  auto set = generate_candidates(iso, analysis, hand(), nullptr, o);
  ASSERT_EQ(count(set, Heuristic::kStar), 2u * 4 * 2);
  std::set<long> ys;
  for (const auto& c : set.candidates) ys.insert(std::lround(c.approach_O.y()));
  EXPECT_EQ(ys, (std::set<long>{-1, 1}));
  // Square (four equal spikes to the corners): approaches along the bisectors, i.e. onto the
  // faces: +-x and +-y, all targeting the centre.
  MedialAxis square;
  add_star_slice(&square, {{0.05, 0.05}, {-0.05, 0.05}, {-0.05, -0.05}, {0.05, -0.05}}, 0.05, 0.05);
  analysis = analyze_slices(square, slicing());
  ASSERT_EQ(analysis.slices[0].clusters[0].structure, SliceStructure::kStar);
  set = generate_candidates(square, analysis, hand(), nullptr, o);
  ASSERT_EQ(count(set, Heuristic::kStar), 4u * 4 * 2);
  std::set<std::pair<long, long>> dirs;
  for (const auto& c : set.candidates) {
    dirs.emplace(std::lround(c.approach_O.x()), std::lround(c.approach_O.y()));
    EXPECT_LT((c.target_O - Eigen::Vector3d(0, 0, 0.05)).norm(), 1e-9);
  }
  EXPECT_EQ(dirs, (std::set<std::pair<long, long>>{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}));
}

/// In-plane approach azimuths [deg] of the star candidates targeting plane z.
std::set<long> star_azimuths_at(const CandidateSet& set, double z) {
  std::set<long> azimuths;
  for (const auto& c : set.candidates) {
    if (c.heuristic != Heuristic::kStar || std::abs(c.target_O.z() - z) > 1e-9) continue;
    if (std::abs(c.approach_O.z()) > 1e-9) continue;
    azimuths.insert(std::lround(std::atan2(c.approach_O.y(), c.approach_O.x()) * 180 / M_PI));
  }
  return azimuths;
}

TEST(CandidateGenerator, StarSymmetryIsJudgedOverAdjacentPlanes) {
  // Five planes of an equilateral prism; the middle one's two lower spikes are bent 10 degrees
  // up (tips at 90, 200 and 340 degrees), so that alone it is symmetric about the top spike only.
  const double side = 0.09;
  const double inradius = side / (2 * std::sqrt(3.0));
  const double R = side / std::sqrt(3.0);
  auto tip = [&](double degrees) {
    return Eigen::Vector2d(R * std::cos(degrees * M_PI / 180), R * std::sin(degrees * M_PI / 180));
  };
  MedialAxis axis;
  for (int k = 1; k <= 5; ++k) {
    if (k == 3) {
      add_star_slice(&axis, {tip(90), tip(200), tip(340)}, inradius, 0.01 * k);
    } else {
      add_star_slice(&axis, triangle(side), inradius, 0.01 * k);
    }
  }
  const SliceAnalysis analysis = analyze_slices(axis, slicing());
  ASSERT_EQ(analysis.slices.size(), 5u);
  for (const auto& s : analysis.slices) ASSERT_EQ(s.clusters[0].structure, SliceStructure::kStar);
  CandidateGeneratorOptions o = one_roll();
  o.top_bottom = false;
  // Over the five planes the star is equilateral: one approach per spike, from its tip.
  const CandidateSet averaged = generate_candidates(axis, analysis, hand(), nullptr, o);
  EXPECT_EQ(star_azimuths_at(averaged, 0.03), (std::set<long>{-90, 20, 160}));
  // The middle plane alone is a preference direction along its top spike: -y and +y.
  o.star_symmetry_over_adjacent_planes = false;
  const CandidateSet alone = generate_candidates(axis, analysis, hand(), nullptr, o);
  EXPECT_EQ(star_azimuths_at(alone, 0.03), (std::set<long>{-90, 90}));
  // The undisturbed planes are stars either way.
  EXPECT_EQ(star_azimuths_at(alone, 0.01), (std::set<long>{-90, 30, 150}));
}

/// A solid cylinder of radius 0.03 m from z = 0 to `height`.
TriangleMesh cylinder(double height) {
  return ts::revolve({{0, 0}, {0.03, 0}, {0.03, height}, {0, height}}, 64);
}

/// Its medial axis between heights z0 and z1: balls of radius 0.03 m on the axis every kStep.
MedialAxis cylinder_axis(double z0, double z1) {
  MedialAxis axis;
  ts::add_segment(&axis, {0, 0, z0}, {0, 0, z1}, 0.03, 0.03, kStep);
  return axis;
}

TEST(CandidateGenerator, SymmetryAxisOnACylinder) {
  const MeshQuery query(cylinder(0.12));
  const MedialAxis axis = cylinder_axis(0.03, 0.09);
  const SliceAnalysis analysis = analyze_slices(axis, slicing());
  ASSERT_EQ(analysis.slices.size(), 7u);
  for (const auto& s : analysis.slices) {
    EXPECT_EQ(s.clusters[0].structure, SliceStructure::kSymmetryAxisElement);
  }
  const CandidateSet set = generate_candidates(axis, analysis, hand(), &query, one_roll());
  // 7 slices x 16 azimuths x 2 rolls x 2 d_back; top and bottom: 4 rolls x 2 flips x 2 preshapes
  // x 2 d_back each.
  EXPECT_EQ(count(set, Heuristic::kSymmetryAxis), 7u * 16 * 2 * 2);
  EXPECT_EQ(count(set, Heuristic::kTopBottom), 2u * 4 * 2 * 2 * 2);
  EXPECT_EQ(set.filtered_by_size, 0u);
  expect_pointing_at_object(set, Heuristic::kSymmetryAxis, axis, query);
  expect_pointing_at_object(set, Heuristic::kTopBottom, axis, query);
  std::size_t spherical = 0;
  for (const auto& c : set.candidates) {
    if (c.heuristic == Heuristic::kSymmetryAxis) {
      EXPECT_NEAR(c.approach_O.z(), 0.0, 1e-9);  // perpendicular to the axis
      EXPECT_NEAR(std::abs(finger_direction(c.approach_O, c.roll).z()), 0.0, 1e-9);  // wrapping
    } else {
      EXPECT_NEAR(std::abs(c.approach_O.z()), 1.0, 1e-9);  // along the axis
      spherical += c.preshape == "spherical";
    }
  }
  EXPECT_EQ(spherical, count(set, Heuristic::kTopBottom) / 2);
  // A hand without a spherical preshape gets parallel top grasps only.
  HandSpec plain = hand();
  plain.preshapes = {"parallel"};
  EXPECT_EQ(count(generate_candidates(axis, analysis, plain, &query, one_roll()), Heuristic::kTopBottom),
            2u * 4 * 2 * 2);
}

TEST(CandidateGenerator, EndFaceGraspsAreComparedWithTheEndFaceFigure) {
  // The 0.06 m cylinder's top and bottom grasps along the axis: 4 rolls x 2 flips x 2 d_back per
  // end and preshape. Each preshape's end-face figure decides; side grasps keep the ball.
  const MeshQuery query(cylinder(0.12));
  const MedialAxis axis = cylinder_axis(0.03, 0.09);
  const SliceAnalysis analysis = analyze_slices(axis, slicing());
  const std::size_t per_preshape = 2u * 4 * 2 * 2;
  HandSpec h = hand();
  h.largest_end_face_diameter = {{"parallel", 0.07}, {"spherical", 0.05}};
  const CandidateSet narrow = generate_candidates(axis, analysis, h, &query, one_roll());
  EXPECT_EQ(count(narrow, Heuristic::kTopBottom), per_preshape);
  EXPECT_EQ(narrow.filtered_by_size, per_preshape);
  for (const auto& c : narrow.candidates) {
    if (c.heuristic == Heuristic::kTopBottom) {
      EXPECT_EQ(c.preshape, "parallel");
    }
  }
  EXPECT_EQ(count(narrow, Heuristic::kSymmetryAxis), 7u * 16 * 2 * 2);
  // 0: no end face at all in that preshape; a preshape without a figure keeps the ball (0.10 m).
  h.largest_end_face_diameter = {{"spherical", 0.0}};
  const CandidateSet none = generate_candidates(axis, analysis, h, &query, one_roll());
  EXPECT_EQ(count(none, Heuristic::kTopBottom), per_preshape);
  EXPECT_EQ(none.filtered_by_size, per_preshape);
  // The figure never widens the ball.
  h.largest_end_face_diameter = {{"parallel", 0.5}, {"spherical", 0.5}};
  h.largest_ball_diameter = 0.05;
  EXPECT_EQ(count(generate_candidates(axis, analysis, h, &query, one_roll()), Heuristic::kTopBottom), 0u);
  // Off: every grasp is compared with the ball.
  h = hand();
  h.largest_end_face_diameter = {{"parallel", 0.0}, {"spherical", 0.0}};
  CandidateGeneratorOptions o = one_roll();
  o.end_face_limit = false;
  const CandidateSet off = generate_candidates(axis, analysis, h, &query, o);
  EXPECT_EQ(count(off, Heuristic::kTopBottom), 2 * per_preshape);
  EXPECT_EQ(off.filtered_by_size, 0u);
}

TEST(CandidateGenerator, ThumbGoesOnTheSideAwayFromAHandle) {
  // The cylinder with a handle bar at +x (x 0.04-0.09, |y| <= 0.008, z 0.02-0.10).
  TriangleMesh mesh = cylinder(0.12);
  ts::append(&mesh, ts::prism({{0.04, -0.008}, {0.09, -0.008}, {0.09, 0.008}, {0.04, 0.008}}, 0.02, 0.10));
  const MeshQuery query(mesh);
  const MedialAxis axis = cylinder_axis(0.03, 0.09);
  const SliceAnalysis analysis = analyze_slices(axis, slicing());
  ASSERT_EQ(analysis.slices.size(), 7u);
  HandSpec thumb = hand_with_thumb_room();
  thumb.thumb_reach = 0.135;
  CandidateGeneratorOptions o = one_roll();
  o.top_bottom = false;
  // Finger directions of the kept candidates by the azimuth the hand comes from [deg].
  auto fingers_by_azimuth = [](const CandidateSet& set) {
    std::map<long, std::set<std::pair<long, long>>> fingers;
    for (const auto& c : set.candidates) {
      const long azimuth = std::lround(std::atan2(-c.approach_O.y(), -c.approach_O.x()) * 180 / M_PI);
      const Eigen::Vector3d f = finger_direction(c.approach_O, c.roll);
      fingers[azimuth].emplace(std::lround(10 * f.x()), std::lround(10 * f.y()));
    }
    return fingers;
  };
  const CandidateSet chosen = generate_candidates(axis, analysis, thumb, &query, o);
  o.choose_thumb_side = false;
  const CandidateSet both = generate_candidates(axis, analysis, thumb, &query, o);
  // 16 azimuths, of which +-90 are too wide across the handle; 2 rolls; 2 d_back; 7 planes.
  EXPECT_EQ(count(both, Heuristic::kSymmetryAxis), 7u * 14 * 2 * 2);
  // From +-45, +-67.5, +-112.5 and +-135 degrees one thumb line runs into the handle.
  EXPECT_EQ(count(chosen, Heuristic::kSymmetryAxis), 7u * (6 * 2 + 8) * 2);
  EXPECT_EQ(chosen.filtered_by_size, both.filtered_by_size + 7u * 8 * 2);
  auto fingers = fingers_by_azimuth(chosen);
  // From 135 degrees the thumb (on -finger) stays on the side away from the handle.
  EXPECT_EQ(fingers[135], (std::set<std::pair<long, long>>{{7, 7}}));
  EXPECT_EQ(fingers[-135], (std::set<std::pair<long, long>>{{7, -7}}));
  // Straight at the handle and from behind it both thumb lines are clear.
  EXPECT_EQ(fingers[0].size(), 2u);
  EXPECT_EQ(fingers[180].size(), 2u);
  // The grasp centre point frame publishes no thumb: nothing is chosen.
  HandSpec gcp = hand();
  gcp.thumb_reach = 0.135;
  o.choose_thumb_side = true;
  EXPECT_EQ(count(generate_candidates(axis, analysis, gcp, &query, o), Heuristic::kSymmetryAxis),
            count(both, Heuristic::kSymmetryAxis));
}

TEST(CandidateGenerator, SymmetryAxisFollowsALeaningCylinder) {
  // A cylinder leaning 14 degrees in x: the axis fitted through five slice centres (each the CoG
  // of the balls sliced at that height) is the leaning axis, and the approaches are perpendicular
  // to it.
  MedialAxis axis;
  const Eigen::Vector3d a(0, 0, 0.02), b(0.02, 0, 0.10);
  ts::add_segment(&axis, a, b, 0.02, 0.02, kStep);
  const Eigen::Vector3d lean = (b - a).normalized();
  const SliceAnalysis analysis = analyze_slices(axis, slicing());
  const CandidateSet set = generate_candidates(axis, analysis, hand(), nullptr, one_roll());
  std::size_t middle = 0, tilted = 0;
  for (const auto& c : set.candidates) {
    if (c.heuristic != Heuristic::kSymmetryAxis) continue;
    if (c.target_O.z() < 0.04 - 1e-9 || c.target_O.z() > 0.08 + 1e-9) continue;
    ++middle;
    EXPECT_NEAR(c.approach_O.dot(lean), 0.0, 0.02) << c.approach_O.transpose();  // 1.1 degrees
    tilted += std::abs(c.approach_O.z()) > 0.2;
  }
  EXPECT_GT(middle, 0u);
  EXPECT_GT(tilted, 0u);
}

TEST(CandidateGenerator, TwoOffsetCentresDoNotTiltTheAxis) {
  // Two slices whose centres are 1 cm apart sideways (a cap's top plane, detergent, issue 10): a
  // line through two centres has no redundancy, so the axis stays the slicing axis instead of
  // leaning 45 degrees.
  MedialAxis axis;
  ts::add_segment(&axis, {0, 0, 0.03}, {0.01, 0, 0.04}, 0.02, 0.02, kStep);
  const SliceAnalysis analysis = analyze_slices(axis, slicing());
  ASSERT_EQ(analysis.slices.size(), 2u);
  const CandidateSet set = generate_candidates(axis, analysis, hand(), nullptr, one_roll());
  ASSERT_GT(count(set, Heuristic::kSymmetryAxis), 0u);
  for (const auto& c : set.candidates) {
    if (c.heuristic == Heuristic::kSymmetryAxis) {
      EXPECT_NEAR(c.approach_O.z(), 0.0, 1e-9) << c.approach_O.transpose();
    }
  }
}

TEST(CandidateGenerator, SideGraspsOnAPlaneAboveTheObjectAreDropped) {
  // A cylinder 0.1275 m high whose top medial point (0.1265 m) is projected into the plane at
  // 0.13 m, 2.5 mm above the object: side grasps there aim at nothing and are dropped; the top
  // grasps along the axis meet the object and stay.
  const MeshQuery query(cylinder(0.1275));
  const MedialAxis axis = cylinder_axis(0.03, 0.1265);
  const SliceAnalysis analysis = analyze_slices(axis, slicing());
  ASSERT_EQ(analysis.slices.back().index, 13);
  auto side_grasps_above = [](const CandidateSet& set) {
    std::size_t n = 0;
    for (const auto& c : set.candidates) n += c.heuristic == Heuristic::kSymmetryAxis && c.target_O.z() > 0.1275;
    return n;
  };
  CandidateGeneratorOptions keep = one_roll();
  keep.approach_must_meet_object = false;
  const CandidateSet kept = generate_candidates(axis, analysis, hand(), &query, keep);
  const CandidateSet dropped = generate_candidates(axis, analysis, hand(), &query, one_roll());
  EXPECT_EQ(side_grasps_above(kept), 16u * 2 * 2);
  EXPECT_EQ(side_grasps_above(dropped), 0u);
  EXPECT_EQ(dropped.filtered_by_size, kept.filtered_by_size + 16u * 2 * 2);
  EXPECT_EQ(count(dropped, Heuristic::kTopBottom), count(kept, Heuristic::kTopBottom));
  EXPECT_GT(count(dropped, Heuristic::kTopBottom), 0u);
  expect_pointing_at_object(dropped, Heuristic::kSymmetryAxis, axis, query);
}

TEST(CandidateGenerator, SideGraspsInTheEndFacesPlanesAreDropped) {
  // A cylinder from z = 0 to 0.06 whose end planes are slice planes: a side grasp there runs in
  // the bottom or top face's plane, along the object's boundary, not through it, and is dropped
  // whatever the ray caster makes of the face's edges; the grasps along the axis stay.
  const MeshQuery query(cylinder(0.06));
  const MedialAxis axis = cylinder_axis(0.0, 0.06);
  const SliceAnalysis analysis = analyze_slices(axis, slicing());
  ASSERT_EQ(analysis.slices.size(), 7u);
  const CandidateSet set = generate_candidates(axis, analysis, hand(), &query, one_roll());
  std::set<long> heights;
  for (const auto& c : set.candidates) {
    if (c.heuristic == Heuristic::kSymmetryAxis) heights.insert(std::lround(c.target_O.z() * 100));
  }
  EXPECT_EQ(heights, (std::set<long>{1, 2, 3, 4, 5}));
  EXPECT_EQ(count(set, Heuristic::kSymmetryAxis), 5u * 16 * 2 * 2);
  EXPECT_GT(count(set, Heuristic::kTopBottom), 0u);
}

TriangleMesh cup_mesh() {
  return ts::revolve({{0, 0}, {0.04, 0}, {0.04, 0.10}, {0.035, 0.10}, {0.035, 0.005}, {0, 0.005}},
                     96);
}

void add_cup_axis(MedialAxis* axis) {
  for (int k = 1; k <= 9; ++k) {
    for (int i = 0; i < 48; ++i) {
      const double a = 2 * M_PI * i / 48;
      axis->centers.emplace_back(0.0375 * std::cos(a), 0.0375 * std::sin(a), 0.01 * k);
      axis->radii.push_back(0.0025);
      axis->object_angles.push_back(M_PI);
    }
  }
}

TEST(CandidateGenerator, CirclesAndRimOnAnOpenCup) {
  const MeshQuery query(cup_mesh());
  MedialAxis axis;
  add_cup_axis(&axis);
  const SliceAnalysis analysis = analyze_slices(axis, slicing());
  ASSERT_EQ(analysis.slices.size(), 9u);
  for (const auto& s : analysis.slices) {
    ASSERT_EQ(s.clusters.size(), 1u);
    EXPECT_EQ(s.clusters[0].structure, SliceStructure::kCircle);
  }
  const CandidateSet set = generate_candidates(axis, analysis, hand(), &query, one_roll());
  EXPECT_EQ(count(set, Heuristic::kCircle), 9u * 16 * 2 * 2);
  expect_pointing_at_object(set, Heuristic::kCircle, axis, query);
  expect_pointing_at_object(set, Heuristic::kTopBottom, axis, query);
  // Top: open -> rim grasps on the top plane (16 azimuths x 2 rolls x 2 d_back), fingers
  // radial (rim between thumb and fingers). Bottom: closed -> axis grasps at the centre.
  std::size_t rim = 0, bottom = 0;
  for (const auto& c : set.candidates) {
    if (c.heuristic != Heuristic::kTopBottom) continue;
    if (c.approach_O.z() < -0.999) {
      ++rim;
      const Eigen::Vector3d radial(c.target_O.x(), c.target_O.y(), 0.0);
      EXPECT_NEAR(radial.norm(), 0.0375, 1e-6);
      EXPECT_NEAR(std::abs(finger_direction(c.approach_O, c.roll).dot(radial.normalized())), 1.0,
                  1e-6);
    } else {
      EXPECT_GT(c.approach_O.z(), 0.999);
      ++bottom;
      EXPECT_LT(Eigen::Vector2d(c.target_O.x(), c.target_O.y()).norm(), 1e-9);
    }
  }
  EXPECT_EQ(rim, 16u * 2 * 2);
  EXPECT_EQ(bottom, 4u * 2 * 2 * 2);
}

TEST(CandidateGenerator, RimGraspsOfAFlaredVesselApproachDownTheWall) {
  // A vessel whose 5 mm wall flares outwards by 1 in 5 (mid-wall radius 0.0375 + 0.2 z): its
  // rings widen with height. The rim grasps approach down the wall's medial sheet, tilted
  // atan(0.2) from the axis towards it, from the top ring to the one 8 cm below; along the axis
  // when asked.
  const MeshQuery query(ts::revolve(
      {{0, 0}, {0.04, 0}, {0.06, 0.10}, {0.055, 0.10}, {0.035, 0.005}, {0, 0.005}}, 96));
  MedialAxis axis;
  for (int k = 1; k <= 9; ++k) {
    const double r = 0.0375 + 0.2 * 0.01 * k;
    for (int i = 0; i < 48; ++i) {
      const double a = 2 * M_PI * i / 48;
      axis.centers.emplace_back(r * std::cos(a), r * std::sin(a), 0.01 * k);
      axis.radii.push_back(0.0025);
      axis.object_angles.push_back(M_PI);
    }
  }
  const SliceAnalysis analysis = analyze_slices(axis, slicing());
  CandidateGeneratorOptions o = one_roll();
  const double tilt = std::atan(0.2);
  std::size_t rim = 0;
  for (const auto& c : generate_candidates(axis, analysis, hand(), &query, o).candidates) {
    if (c.heuristic != Heuristic::kTopBottom || c.approach_O.z() > 0.0) continue;
    ++rim;
    const Eigen::Vector3d radial = Eigen::Vector3d(c.target_O.x(), c.target_O.y(), 0.0).normalized();
    EXPECT_NEAR(c.approach_O.z(), -std::cos(tilt), 1e-6) << "candidate " << c.id;
    EXPECT_NEAR(c.approach_O.dot(radial), -std::sin(tilt), 1e-2) << "candidate " << c.id;
  }
  EXPECT_EQ(rim, 16u * 2 * 2);
  o.rim_along_wall = false;
  rim = 0;
  for (const auto& c : generate_candidates(axis, analysis, hand(), &query, o).candidates) {
    if (c.heuristic != Heuristic::kTopBottom || c.approach_O.z() > 0.0) continue;
    ++rim;
    EXPECT_LT(c.approach_O.z(), -0.999999) << "candidate " << c.id;
  }
  EXPECT_EQ(rim, 16u * 2 * 2);
}

TEST(CandidateGenerator, RimGraspsStayOnTheRim) {
  // The rim wall is measured locally (its thickness), not as an object to rest against the thumb;
  // the cup's side grasps (4 cm reach: its outer radius) do move, by 0.0507 - 0.01 - 0.04 m.
  const MeshQuery query(cup_mesh());
  MedialAxis axis;
  add_cup_axis(&axis);
  const SliceAnalysis analysis = analyze_slices(axis, slicing());
  CandidateGeneratorOptions o = one_roll();
  const CandidateSet rested = generate_candidates(axis, analysis, hand_with_thumb_room(), &query, o);
  o.rest_against_thumb = false;
  const CandidateSet kept = generate_candidates(axis, analysis, hand_with_thumb_room(), &query, o);
  const std::vector<double> shifts = target_shifts(rested, kept);
  std::size_t rim = 0, side = 0;
  for (std::size_t i = 0; i < shifts.size(); ++i) {
    const GraspCandidate& c = kept.candidates[i];
    if (c.heuristic == Heuristic::kTopBottom && c.approach_O.z() < -0.999) {
      ++rim;
      EXPECT_EQ(shifts[i], 0.0) << "rim candidate " << i;
    } else if (c.heuristic == Heuristic::kCircle) {
      ++side;
      EXPECT_NEAR(shifts[i], 0.0507 - 0.01 - 0.04, 1e-4) << "side candidate " << i;
    }
  }
  EXPECT_EQ(rim, 16u * 2 * 2);
  EXPECT_GT(side, 0u);
}

TEST(CandidateGenerator, RingsUseTheirFittedCentreForAxisAndWidth) {
  // A 12 cm open vessel whose ring points are denser on one side, a different side in every plane
  // (as the Voronoi vertices of real rings are): each ring's CoG is 1.3 cm off the axis. The axis
  // through the fitted ring centres stays vertical, so every ring approach is horizontal, and the
  // width through the axis is the 12 cm diameter: wider than the 10 cm ball, every ring candidate
  // is dropped (through the CoG, tilted chords of 2-9 cm passed before).
  const MeshQuery query(
      ts::revolve({{0, 0}, {0.06, 0}, {0.06, 0.10}, {0.055, 0.10}, {0.055, 0.005}, {0, 0.005}}, 96));
  MedialAxis axis;
  for (int k = 1; k <= 9; ++k) {
    auto add = [&](double a) {
      axis.centers.emplace_back(0.0575 * std::cos(a), 0.0575 * std::sin(a), 0.01 * k);
      axis.radii.push_back(0.0025);
      axis.object_angles.push_back(M_PI);
    };
    for (int i = 0; i < 48; ++i) add(2 * M_PI * i / 48);
    for (int i = 0; i < 48; ++i) add(k * M_PI / 2 + M_PI * (i + 0.5) / 48 - M_PI / 2);
  }
  const SliceAnalysis analysis = analyze_slices(axis, slicing());
  ASSERT_EQ(analysis.slices.size(), 9u);
  for (const auto& s : analysis.slices) {
    ASSERT_EQ(s.clusters.size(), 1u);
    ASSERT_EQ(s.clusters[0].structure, SliceStructure::kCircle);
    EXPECT_GT(s.clusters[0].cog.norm(), 0.01);
    EXPECT_LT(s.clusters[0].center.norm(), 1e-6);
  }
  CandidateGeneratorOptions o = one_roll();
  o.size_filter = false;
  const CandidateSet unfiltered = generate_candidates(axis, analysis, hand(), &query, o);
  ASSERT_EQ(count(unfiltered, Heuristic::kCircle), 9u * 16 * 2 * 2);
  for (const auto& c : unfiltered.candidates) {
    if (c.heuristic == Heuristic::kCircle) {
      EXPECT_LT(std::abs(c.approach_O.z()), 1e-6) << c.id;
    }
  }
  const CandidateSet filtered = generate_candidates(axis, analysis, hand(), &query, one_roll());
  EXPECT_EQ(count(filtered, Heuristic::kCircle), 0u);
  EXPECT_EQ(filtered.filtered_by_size, unfiltered.candidates.size() - filtered.candidates.size());
}

TEST(CandidateGenerator, TwoClustersHandleAndTwoRods) {
  // Cup with a separate rod (a handle 9.25 cm from the axis): the rod's clusters are much smaller
  // than the ring's, so it only gets approaches from the rod towards the cup (with the handle's
  // d_back), not its own symmetry-axis candidates.
  TriangleMesh mesh = cup_mesh();
  ts::append(&mesh, ts::revolve({{0, 0.01}, {0.006, 0.01}, {0.006, 0.09}, {0, 0.09}}, 32,
                                Eigen::Vector3d(0.0925, 0, 0)));
  const MeshQuery query(mesh);
  MedialAxis axis;
  add_cup_axis(&axis);
  ts::add_segment(&axis, {0.0925, 0, 0.02}, {0.0925, 0, 0.08}, 0.006, 0.006, 0.01);
  const SliceAnalysis analysis = analyze_slices(axis, slicing());
  CandidateGeneratorOptions o = one_roll();
  o.handle_box_min = Eigen::Vector3d(0.08, -0.01, 0.0);
  o.handle_box_max = Eigen::Vector3d(0.11, 0.01, 0.1);
  o.handle_d_back = {0.07, 0.08};
  const CandidateSet set = generate_candidates(axis, analysis, hand(), &query, o);
  EXPECT_EQ(count(set, Heuristic::kTwoClusters), 7u * 2 * 2);  // 7 planes, 2 rolls, 2 d_back
  EXPECT_EQ(count(set, Heuristic::kSymmetryAxis), 0u);
  expect_pointing_at_object(set, Heuristic::kTwoClusters, axis, query);
  for (const auto& c : set.candidates) {
    if (c.heuristic != Heuristic::kTwoClusters) continue;
    EXPECT_LT(c.approach_O.x(), -0.999);
    EXPECT_TRUE(c.d_back == 0.07 || c.d_back == 0.08);
    EXPECT_EQ(c.clusters.size(), 2u);
  }
  // Two thin rods 7 cm apart: both small, approached towards each other (+-x), nothing else in
  // the middle planes.
  TriangleMesh rods = ts::revolve({{0, 0}, {0.008, 0}, {0.008, 0.1}, {0, 0.1}}, 32,
                                  Eigen::Vector3d(-0.035, 0, 0));
  ts::append(&rods, ts::revolve({{0, 0}, {0.008, 0}, {0.008, 0.1}, {0, 0.1}}, 32,
                                Eigen::Vector3d(0.035, 0, 0)));
  const MeshQuery rods_query(rods);
  MedialAxis rods_axis;
  ts::add_segment(&rods_axis, {-0.035, 0, 0.02}, {-0.035, 0, 0.08}, 0.008, 0.008, 0.01);
  ts::add_segment(&rods_axis, {0.035, 0, 0.02}, {0.035, 0, 0.08}, 0.008, 0.008, 0.01);
  const SliceAnalysis rods_analysis = analyze_slices(rods_axis, slicing());
  const CandidateSet pair = generate_candidates(rods_axis, rods_analysis, hand(), &rods_query, one_roll());
  EXPECT_EQ(count(pair, Heuristic::kTwoClusters), 7u * 2 * 2 * 2);
  EXPECT_EQ(count(pair, Heuristic::kSymmetryAxis), 0u);
  expect_pointing_at_object(pair, Heuristic::kTwoClusters, rods_axis, rods_query);
}

/// Slice of a box's medial axis at depth h below its top: the ring inset by h and the spikes from
/// the ring's corners out to the box's corners.
void add_top_slice(MedialAxis* axis, double sx, double sy, double h, double z) {
  const double hx = sx / 2 - h, hy = sy / 2 - h;
  const Eigen::Vector3d c[4] = {{-hx, -hy, z}, {hx, -hy, z}, {hx, hy, z}, {-hx, hy, z}};
  for (int k = 0; k < 4; ++k) ts::add_segment(axis, c[k], c[(k + 1) % 4], h, h, kStep, true);
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d corner(std::copysign(sx / 2 * 0.97, c[k].x()),
                                 std::copysign(sy / 2 * 0.97, c[k].y()), z);
    ts::add_segment(axis, c[k], corner, h, 0.01 * h, kStep, true);
  }
}

TEST(CandidateGenerator, TopOfABoxStarWithRingThenPreferenceDirection) {
  const double sx = 0.24, sy = 0.19, top = 0.18;
  const MeshQuery query(ts::box(sx, sy, 0.0, top));
  MedialAxis axis;
  add_top_slice(&axis, sx, sy, 0.02, top - 0.02);
  add_top_slice(&axis, sx, sy, 0.03, top - 0.03);
  for (int k = 13; k <= 14; ++k) ts::add_rectangle_slice(&axis, sx, sy, 0.01 * k, kStep);
  const SliceAnalysis analysis = analyze_slices(axis, slicing());
  ASSERT_EQ(analysis.slices.size(), 4u);
  EXPECT_EQ(analysis.slices[3].clusters[0].structure, SliceStructure::kStarWithRing);
  EXPECT_EQ(analysis.slices[2].clusters[0].structure, SliceStructure::kStarWithRing);
  EXPECT_EQ(analysis.slices[1].clusters[0].structure, SliceStructure::kPreferenceDirection);
  CandidateGeneratorOptions o = one_roll();
  o.size_filter = false;  // the box is too big for the hand; the rule is what is tested here
  o.preference_direction = false;
  o.flat_top_grasps = false;  // the four planes alone spread like a flat object's sheet
  const CandidateSet set = generate_candidates(axis, analysis, hand(), &query, o);
  // Top: one target, fingers along and across the preference direction, flipped, 2 d_back.
  std::size_t from_top = 0;
  for (const auto& c : set.candidates) {
    if (c.heuristic != Heuristic::kTopBottom || c.approach_O.z() > -0.999) continue;
    ++from_top;
    const Eigen::Vector3d f = finger_direction(c.approach_O, c.roll);
    EXPECT_GT(std::max(std::abs(f.x()), std::abs(f.y())), 0.999);
    EXPECT_NEAR(c.target_O.z(), top - 0.02, 1e-9);
  }
  EXPECT_EQ(from_top, 4u * 2);
  expect_pointing_at_object(set, Heuristic::kTopBottom, axis, query);
  // With the size filter on, every one of them is too wide (19 and 24 cm > 10 cm).
  o.size_filter = true;
  const CandidateSet filtered = generate_candidates(axis, analysis, hand(), &query, o);
  EXPECT_EQ(count(filtered, Heuristic::kTopBottom), 0u);
  EXPECT_GE(filtered.filtered_by_size, from_top);
}

TEST(CandidateGenerator, BadOptionsAndEmptyInput) {
  MedialAxis empty;
  const auto set = plan_medial_grasps(empty, hand(), nullptr);
  EXPECT_FALSE(set.status.ok());
  EXPECT_TRUE(set.candidates.empty());
  CandidateGeneratorOptions o;
  o.d_back.clear();
  MedialPlannerOptions p;
  p.generation = o;
  EXPECT_THROW(plan_medial_grasps(empty, hand(), nullptr, p), std::invalid_argument);
  p.generation = {};
  p.generation.axis_azimuths = -1;
  EXPECT_THROW(plan_medial_grasps(empty, hand(), nullptr, p), std::invalid_argument);
  p.generation = {};
  p.generation.thumb_clearance = -0.01;
  EXPECT_THROW(plan_medial_grasps(empty, hand(), nullptr, p), std::invalid_argument);
  p.generation.thumb_clearance = std::nan("");
  EXPECT_THROW(plan_medial_grasps(empty, hand(), nullptr, p), std::invalid_argument);
}

TEST(CandidateGenerator, AutomaticAxesMergeCandidates) {
  // A cylinder lying along x: slicing along z sees no symmetry-axis elements, the automatic mode
  // slices along the principal axis x as well and finds them.
  MedialAxis axis;
  ts::add_segment(&axis, {-0.05, 0, 0.03}, {0.05, 0, 0.03}, 0.03, 0.03, kStep);
  MedialPlannerOptions p;
  p.slicing.rho = kRho;
  p.long_axis = false;
  const auto fixed = plan_medial_grasps(axis, hand(), nullptr, p);
  EXPECT_EQ(count(fixed, Heuristic::kSymmetryAxis), 0u);
  p.automatic_axes = true;
  const auto automatic = plan_medial_grasps(axis, hand(), nullptr, p);
  EXPECT_GT(count(automatic, Heuristic::kSymmetryAxis), 0u);
  EXPECT_GT(automatic.candidates.size(), fixed.candidates.size());
  expect_dense_ids(automatic);
  for (const auto& c : automatic.candidates) {
    if (c.heuristic == Heuristic::kSymmetryAxis) {
      EXPECT_NEAR(c.approach_O.x(), 0.0, 1e-9);
    }
  }
}

TEST(CandidateGenerator, LyingCylinderIsAlsoSlicedAlongItsLongAxis) {
  // A cylinder 0.06 across lying along x: its medial axis is a line 3 cm above the support, one
  // preference direction in the support planes. By default the planner slices along x as well and
  // grasps round the line (heuristic 3), with every approach perpendicular to it.
  MedialAxis axis;
  ts::add_segment(&axis, {-0.05, 0, 0.03}, {0.05, 0, 0.03}, 0.03, 0.03, kStep);
  MedialPlannerOptions p;
  p.slicing.rho = kRho;
  EXPECT_TRUE(p.long_axis);
  const auto both = plan_medial_grasps(axis, hand(), nullptr, p);
  p.long_axis = false;
  const auto support_only = plan_medial_grasps(axis, hand(), nullptr, p);
  EXPECT_EQ(count(support_only, Heuristic::kSymmetryAxis), 0u);
  EXPECT_GT(count(support_only, Heuristic::kPreferenceDirection), 0u);
  EXPECT_GT(count(both, Heuristic::kSymmetryAxis), 0u);
  EXPECT_EQ(count(both, Heuristic::kPreferenceDirection), count(support_only, Heuristic::kPreferenceDirection));
  bool from_above = false;
  for (const auto& c : both.candidates) {
    if (c.heuristic != Heuristic::kSymmetryAxis) continue;
    EXPECT_NEAR(c.approach_O.x(), 0.0, 1e-9);
    from_above |= c.approach_O.z() < -0.99;  // 32 azimuths: within 5.6 degrees of -z
  }
  EXPECT_TRUE(from_above);
  expect_dense_ids(both);
}

TEST(CandidateGenerator, UprightCylinderGetsNoLongAxis) {
  MedialAxis axis;
  ts::add_segment(&axis, {0, 0, 0.02}, {0, 0, 0.12}, 0.03, 0.03, kStep);
  MedialPlannerOptions p;
  p.slicing.rho = kRho;
  const auto with = plan_medial_grasps(axis, hand(), nullptr, p);
  p.long_axis = false;
  const auto without = plan_medial_grasps(axis, hand(), nullptr, p);
  ASSERT_GT(with.candidates.size(), 0u);
  ASSERT_EQ(with.candidates.size(), without.candidates.size());
  for (std::size_t i = 0; i < with.candidates.size(); ++i) {
    EXPECT_TRUE(with.candidates[i].approach_O.isApprox(without.candidates[i].approach_O));
    EXPECT_TRUE(with.candidates[i].target_O.isApprox(without.candidates[i].target_O));
  }
}

/// A box 0.16 x 0.05 x 0.02 lying flat and its medial sheet at half height (the sheets of its edges
/// left out), sliced parallel to the support.
struct FlatBox {
  TriangleMesh mesh = ts::box(0.16, 0.05, 0.0, 0.02);
  MeshQuery query{mesh};
  MedialAxis axis;
  SliceAnalysis analysis;
  explicit FlatBox(double sheet_height = 0.01) {
    for (double x = -0.07; x <= 0.07 + 1e-9; x += kStep) {
      for (double y = -0.015; y <= 0.015 + 1e-9; y += kStep) {
        axis.centers.emplace_back(x, y, sheet_height);
        axis.radii.push_back(0.01);
        axis.object_angles.push_back(M_PI);
      }
    }
    analysis = analyze_slices(axis, slicing());
  }
};

TEST(CandidateGenerator, FlatBoxIsAlsoGraspedFromAboveAcrossItsWidth) {
  const FlatBox box;
  CandidateGeneratorOptions o = one_roll();
  EXPECT_TRUE(o.flat_top_grasps);
  const CandidateSet with = generate_candidates(box.axis, box.analysis, hand(), &box.query, o);
  o.flat_top_grasps = false;
  const CandidateSet without = generate_candidates(box.axis, box.analysis, hand(), &box.query, o);
  // One target per 1 cm along x (15 slabs), fingers along y and along x, each with its flip, two
  // d_back values: 120 generated. Along x the box is 0.16 wide, more than the 0.10 ball: dropped.
  EXPECT_EQ(with.generated - without.generated, 120u);
  EXPECT_EQ(count(with, Heuristic::kTopBottom) - count(without, Heuristic::kTopBottom), 60u);
  std::size_t from_above = 0;
  for (const auto& c : with.candidates) {
    if (c.heuristic != Heuristic::kTopBottom || c.approach_O.z() > -0.999) continue;
    ++from_above;
    EXPECT_NEAR(std::abs(finger_direction(c.approach_O, c.roll).y()), 1.0, 1e-9) << "candidate " << c.id;
    EXPECT_NEAR(c.target_O.y(), 0.0, 1e-9);
    EXPECT_NEAR(c.target_O.z(), 0.01, 1e-9);
    EXPECT_LE(std::abs(c.target_O.x()), 0.07 + 1e-9);
  }
  EXPECT_EQ(from_above, 60u);
  expect_dense_ids(with);
}

TEST(CandidateGenerator, FlatTopGraspsNeedTheirTargetInsideTheObject) {
  // The same sheet 3 cm above the box (as a bowl's sheet round its hollow): no flat top grasp.
  const FlatBox box(0.05);
  CandidateGeneratorOptions o = one_roll();
  const CandidateSet with = generate_candidates(box.axis, box.analysis, hand(), &box.query, o);
  o.flat_top_grasps = false;
  const CandidateSet without = generate_candidates(box.axis, box.analysis, hand(), &box.query, o);
  EXPECT_EQ(with.generated, without.generated);
}

/// The flat box's top grasps from above (fingers across its 0.05 m width) with a hand that pinches
/// sections shallower than 0.05 m and flat objects narrower than `flat_width`, 3 cm: their target
/// shifts along the finger direction (none rested: the hand has no thumb room).
std::vector<double> flat_top_shifts(double flat_width) {
  const FlatBox box;
  HandSpec h = hand();
  h.pinch_width = 0.05;
  h.pinch_shift = 0.03;
  h.flat_pinch_width = flat_width;
  const CandidateSet set = generate_candidates(box.axis, box.analysis, h, &box.query, one_roll());
  std::vector<double> shifts;
  for (const auto& c : set.candidates) {
    if (c.heuristic != Heuristic::kTopBottom || c.approach_O.z() > -0.999) continue;
    shifts.push_back(c.target_O.y() * finger_direction(c.approach_O, c.roll).y());
  }
  EXPECT_FALSE(shifts.empty());
  return shifts;
}

TEST(CandidateGenerator, FlatTopGraspNarrowerThanTheFlatPinchWidthIsPinched) {
  for (double s : flat_top_shifts(0.07)) EXPECT_NEAR(s, -0.03, 1e-9);
}

TEST(CandidateGenerator, FlatTopGraspIsPinchedByItsWidthNotItsDepth) {
  // 0.02 m deep along the approach, under the 0.05 m pinch width, but 0.05 m wide: not pinched.
  for (double s : flat_top_shifts(0.04)) EXPECT_NEAR(s, 0.0, 1e-9);
  // Without the flat figure the depth decides, as for every other grasp.
  for (double s : flat_top_shifts(0.0)) EXPECT_NEAR(s, -0.03, 1e-9);
}

TEST(CandidateGenerator, BadSupportNormalThrows) {
  const FlatBox box;
  CandidateGeneratorOptions o = one_roll();
  o.support_normal = Eigen::Vector3d::Zero();
  EXPECT_THROW(generate_candidates(box.axis, box.analysis, hand(), &box.query, o), std::invalid_argument);
  o.support_normal = Eigen::Vector3d(0, std::nan(""), 1);
  EXPECT_THROW(generate_candidates(box.axis, box.analysis, hand(), &box.query, o), std::invalid_argument);
}

TEST(CandidateGenerator, SeveralAnalysesAreMergedOnce) {
  // The same analysis passed twice proposes every grasp twice; heuristic 7 keeps each once.
  const LongBox box;
  const CandidateSet once = box.candidates(hand(), one_roll());
  const CandidateSet twice =
      generate_candidates(box.axis, {&box.analysis, &box.analysis}, hand(), &box.query, one_roll());
  ASSERT_EQ(twice.candidates.size(), once.candidates.size());
  EXPECT_EQ(twice.generated, once.generated);
  for (std::size_t i = 0; i < once.candidates.size(); ++i) {
    EXPECT_TRUE(twice.candidates[i].approach_O.isApprox(once.candidates[i].approach_O));
    EXPECT_DOUBLE_EQ(twice.candidates[i].roll, once.candidates[i].roll);
  }
  expect_dense_ids(twice);
  EXPECT_THROW(generate_candidates(box.axis, {&box.analysis, nullptr}, hand(), &box.query, one_roll()),
               std::invalid_argument);
}

TEST(CandidateGenerator, ObjectWidthByRayCasting) {
  const MeshQuery query(cup_mesh());
  EXPECT_NEAR(object_width(query, {0, 0, 0.05}, {1, 0, 0}), 0.08, 1e-3);
  EXPECT_NEAR(object_width(query, {0.0375, 0, 0.05}, {1, 0, 0}, true), 0.005, 1e-3);
  EXPECT_EQ(object_width(query, {0, 0, 0.5}, {1, 0, 0}), 0.0);
}

}  // namespace
}  // namespace medial_grasp
