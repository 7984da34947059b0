// The ARMAR-III hand's flat-top figures, one per approach convention (companion file:
// flat_pinch_width with the palm normal, gcp_flat_pinch_width with the grasp centre point frame),
// measured with the project's own simulation (issue 10: heuristic 7's placement of the top grasps
// of flat objects, CandidateGeneratorOptions::flat_top_grasps). Boxes 0.16 m long and kThickness
// high lying flat, 0.040 to 0.100 m wide in 1 cm steps, faces of 5 mm cells like the objects'
// meshes, grasped from above as the flat top grasps do: Pd = -z onto the middle of the box at half
// height, the two rolls with the fingers across the width, d_back 0 and 0.025 m, the default
// (parallel) preshape. Two placements of the target, as for the side grasps of
// test_pinch_placement.cpp:
// - rested: with the palm normal the box's thumb-side face 1 cm from the thumb's pad, with the gcp
//   frame on the middle;
// - pinched: moved the convention's pinch_shift across the approach towards the fingertips.
// The pinch placement is decided by the depth along the approach for side grasps; a flat object
// is always shallow from above (its thickness), and what decides is its width across the fingers.
// flat_pinch_width is the smallest width from which the rested grasps close at least as many of
// the four as the pinched ones, on every width up to 0.100 m; below it the pinched ones close at
// least as many, and more just below it.
//
// Measured 2026-12-25 at 0.02 m (the tables are printed), rested / pinched of 4 from 0.04 to
// 0.10 m. Palm normal: 0/2 0/2 2/2 4/2 2/2 4/2 4/2: pinched, the two d_back = 0 grasps close on
// every width and no d_back = 0.025 m one (backed off, the fingertips pass the object); rested,
// none below 0.06 m. Gcp frame: 2/2 0/2 4/2 4/2 4/2 4/0 2/0. Both figures: 0.06 m.
// `medial_grasp plan` on such boxes 0.012 to 0.028 m high (flat top grasps along x at 1 cm,
// `--no-pinch` against the default with the depth rule) crosses between 0.06 and 0.08 m with the
// palm normal, the thinner the wider, and between 0.05 and 0.07 m with the gcp frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "medial_grasp/sim/grasp_executor.hpp"
#include "placement_sweep.hpp"

namespace medial_grasp {
namespace {

const std::string kModels = MEDIAL_GRASP_MODELS_SOURCE_DIR;

/// Length of the test boxes along x [m]: longer than the finger row (0.093 m) and than the
/// largest ball, so that only the grasps across the width are in question.
constexpr double kLength = 0.16;
/// Height of the test boxes [m]: a remote's or a wallet's.
constexpr double kThickness = 0.02;
/// Longest edge of the boxes' cells [m], as the held-out shapes' meshes.
constexpr double kEdge = 0.005;

/// Widths swept [m]: 0.04 to 0.10 in 1 cm steps.
std::vector<double> widths() {
  std::vector<double> w;
  for (int mm = 40; mm <= 100; mm += 10) w.push_back(mm / 1000.0);
  return w;
}

/// A box [lo, hi] whose faces are split into cells no longer than kEdge, outward wound, its
/// vertices shared between faces.
TriangleMesh fine_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleMesh m;
  std::map<std::array<long, 3>, int> index;
  auto vertex = [&](const Eigen::Vector3d& p) {
    const std::array<long, 3> key{std::lround(p.x() * 1e7), std::lround(p.y() * 1e7), std::lround(p.z() * 1e7)};
    const auto [it, fresh] = index.emplace(key, static_cast<int>(m.vertices.size()));
    if (fresh) m.vertices.push_back(p);
    return it->second;
  };
  // Each face: a corner and two edge vectors whose cross product points outwards.
  const Eigen::Vector3d size = hi - lo;
  const Eigen::Vector3d ex(size.x(), 0, 0), ey(0, size.y(), 0), ez(0, 0, size.z());
  const struct {
    Eigen::Vector3d corner, u, v;
  } faces[6] = {{lo, ey, ex},      {lo + ez, ex, ey}, {lo, ex, ez},
                {lo + ey, ez, ex}, {lo, ez, ey},      {lo + ex, ey, ez}};
  for (const auto& f : faces) {
    const int nu = std::max(1, static_cast<int>(std::ceil(f.u.norm() / kEdge - 1e-9)));
    const int nv = std::max(1, static_cast<int>(std::ceil(f.v.norm() / kEdge - 1e-9)));
    auto at = [&](int i, int j) { return vertex(f.corner + (double(i) / nu) * f.u + (double(j) / nv) * f.v); };
    for (int i = 0; i < nu; ++i) {
      for (int j = 0; j < nv; ++j) {
        m.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
        m.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
      }
    }
  }
  return m;
}

using test::Placement;

/// Number of the four top grasps (fingers across the width both ways, d_back 0 and 0.025 m) on a
/// flat box `width` wide that are force closure with the hand moved by `convention` and the
/// target placed as `placement` says.
int closing_grasps(const HandModel& hand, ApproachConvention convention, double width, Placement placement) {
  const TriangleMesh mesh = fine_box(Eigen::Vector3d(-kLength / 2, -width / 2, 0.0),
                                     Eigen::Vector3d(kLength / 2, width / 2, kThickness));
  const GraspObject object(mesh, Eigen::Vector3d(0, 0, kThickness / 2),
                           0.5 * std::sqrt(kLength * kLength + width * width + kThickness * kThickness), "flat box");
  ExecutorOptions options;
  options.convention = convention;
  GraspExecutor executor(hand, object, options);
  const HandSpec spec = hand.description().to_hand_spec(convention);
  const Eigen::Vector3d approach(0, 0, -1);
  int closing = 0;
  int rolls = 0;
  for (int k = 0; k < 4; ++k) {
    const double roll = k * M_PI / 2;
    Eigen::Vector3d finger = executor.hand_orientation(approach, roll) * hand.description().finger_direction_H;
    finger = (finger - finger.dot(approach) * approach).normalized();
    if (std::abs(finger.y()) < 0.99) continue;  // fingers along the length
    ++rolls;
    for (double d_back : {0.0, 0.025}) {
      GraspCandidate c;
      c.approach_O = approach;
      c.roll = roll;
      c.target_O = Eigen::Vector3d(0, 0, kThickness / 2);
      if (placement == Placement::kRested) {
        const double shift = spec.thumb_side_room - test::kThumbClearance - 0.5 * width;
        if (shift > 0.0) c.target_O += shift * finger;
      } else {
        c.target_O -= spec.pinch_shift * finger;
      }
      c.preshape = spec.default_preshape;
      c.d_back = d_back;
      if (executor.execute(c).quality.force_closure) ++closing;
    }
  }
  EXPECT_EQ(rolls, 2) << "two rolls put the fingers across the width";
  return closing;
}

class FlatTopPlacement : public test::PlacementSweepTest {
 protected:
  void SetUp() override {
    ASSERT_NO_FATAL_FAILURE(load_hand());
    char title[160];
    std::snprintf(title, sizeof title, "%s, %.3f m high: width / closing top grasps of 4: rested, pinched %.3f m",
                  convention_name(), kThickness, spec_.pinch_shift);
    sweep(title, widths(), closing_grasps);
  }
};

INSTANTIATE_TEST_SUITE_P(BothConventions, FlatTopPlacement,
                         ::testing::Values(ApproachConvention::kPalmNormal, ApproachConvention::kGraspCenterPoint));

TEST_P(FlatTopPlacement, RestedTopGraspsHoldFromTheFlatPinchWidth) {
  const std::vector<double> w = widths();
  double from = -1.0;
  for (std::size_t i = w.size(); i-- > 0;) {
    if (rested_[i] < pinched_[i]) break;
    from = w[i];
  }
  ASSERT_GT(from, 0.0) << "the pinched grasps close more even on the widest box";
  EXPECT_NEAR(from, spec_.flat_pinch_width, 1e-9);
  EXPECT_GT(from, w.front()) << "the sweep must start below the figure";
}

TEST_P(FlatTopPlacement, PinchedTopGraspsHoldAtLeastAsManyBelowTheFlatPinchWidth) {
  // And more on the width just below the figure.
  const std::vector<double> w = widths();
  int narrow = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w[i] >= spec_.flat_pinch_width - 1e-9) continue;
    ++narrow;
    EXPECT_GE(pinched_[i], rested_[i]) << w[i];
    if (w[i] + 0.01 >= spec_.flat_pinch_width - 1e-9) {
      EXPECT_GT(pinched_[i], rested_[i]) << w[i];
    }
  }
  EXPECT_GE(narrow, 1);
}

TEST(FlatTopFigures, PublishedPerConvention) {
  HandModel hand;
  ASSERT_TRUE(HandModel::load(kModels + "/armar3_hand.hand.json", &hand).ok());
  EXPECT_EQ(hand.description().to_hand_spec(ApproachConvention::kPalmNormal).flat_pinch_width,
            hand.description().flat_pinch_width);
  EXPECT_EQ(hand.description().to_hand_spec(ApproachConvention::kGraspCenterPoint).flat_pinch_width,
            hand.description().gcp_flat_pinch_width);
  // Both conventions publish a figure (the two are equal, so a swap between them is not caught here;
  // BothConventions/FlatTopPlacement.* measures each against its own sweep).
  EXPECT_GT(hand.description().flat_pinch_width, 0.0);
  EXPECT_GT(hand.description().gcp_flat_pinch_width, 0.0);
  HandModel left;
  ASSERT_TRUE(HandModel::load(kModels + "/armar3_hand_left.hand.json", &left).ok());
  EXPECT_EQ(left.description().flat_pinch_width, hand.description().flat_pinch_width);
  EXPECT_EQ(left.description().gcp_flat_pinch_width, hand.description().gcp_flat_pinch_width);
}

}  // namespace
}  // namespace medial_grasp
