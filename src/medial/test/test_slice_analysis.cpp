// Synthetic slices with known structure classes (paper §II-C).
#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "medial_grasp/medial/slice_analysis.hpp"

namespace medial_grasp {
namespace {

using Points = std::vector<Eigen::Vector2d>;

constexpr double kRho = 0.01;

void add_segment(Points* pts, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double step,
                 bool include_a = true) {
  const int n = std::max(1, static_cast<int>(std::round((b - a).norm() / step)));
  for (int i = include_a ? 0 : 1; i <= n; ++i) pts->push_back(a + (b - a) * (double(i) / n));
}

Points ring(double radius, int n, const Eigen::Vector2d& c = Eigen::Vector2d::Zero()) {
  Points pts;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    pts.push_back(c + radius * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return pts;
}

Points blob(const Eigen::Vector2d& c) {
  Points pts;
  for (int i = -1; i <= 1; ++i) {
    for (int j = -1; j <= 1; ++j) pts.push_back(c + 0.0025 * Eigen::Vector2d(i, j));
  }
  return pts;
}

SliceAnalysisOptions options() {
  SliceAnalysisOptions o;
  o.rho = kRho;
  return o;
}

TEST(SliceAnalysis, MstMatchesBruteForcePrimWeight) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  Points pts;
  for (int i = 0; i < 300; ++i) pts.emplace_back(u(rng), u(rng));
  pts.push_back(pts[5]);  // an exact duplicate
  const auto edges = euclidean_mst_2d(pts);
  ASSERT_EQ(edges.size(), pts.size() - 1);
  double weight = 0.0;
  for (const auto& e : edges) weight += (pts[e.first] - pts[e.second]).norm();
  // Prim on the complete graph.
  const std::size_t n = pts.size();
  std::vector<double> best(n, 1e300);
  std::vector<char> in(n, 0);
  best[0] = 0.0;
  double prim = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t v = n;
    for (std::size_t i = 0; i < n; ++i) {
      if (!in[i] && (v == n || best[i] < best[v])) v = i;
    }
    in[v] = 1;
    prim += best[v];
    for (std::size_t i = 0; i < n; ++i) {
      if (!in[i]) best[i] = std::min(best[i], (pts[i] - pts[v]).norm());
    }
  }
  EXPECT_NEAR(weight, prim, 1e-9);
}

TEST(SliceAnalysis, MstOfCollinearAndTinyInputs) {
  EXPECT_TRUE(euclidean_mst_2d({}).empty());
  EXPECT_TRUE(euclidean_mst_2d({Eigen::Vector2d(1, 2)}).empty());
  Points line;
  for (int i = 0; i < 10; ++i) line.emplace_back(0.01 * i, 0.0);
  EXPECT_EQ(euclidean_mst_2d(line).size(), 9u);
  EXPECT_THROW(euclidean_mst_2d({Eigen::Vector2d(0, 0), Eigen::Vector2d(NAN, 0)}),
               std::invalid_argument);
}

TEST(SliceAnalysis, RingIsCircle) {
  const auto clusters = analyze_slice_points(ring(0.06, 80), options());
  ASSERT_EQ(clusters.size(), 1u);
  const Cluster& c = clusters[0];
  EXPECT_EQ(c.structure, SliceStructure::kCircle);
  EXPECT_EQ(c.boundary.size(), 80u);  // every ring point lies on the hull
  EXPECT_NEAR(c.d_min_cog, 0.06, 1e-9);
  EXPECT_NEAR(c.hull_area, M_PI * 0.06 * 0.06, 0.002);
  EXPECT_LT(c.cog.norm(), 1e-9);
}

TEST(SliceAnalysis, SmallRingNeedsTheRelativeHollownessRule) {
  // A cup-sized ring (radius 4 cm < d_thresh = 5 cm): a circle only with d_thresh_relative.
  auto o = options();
  EXPECT_EQ(analyze_slice_points(ring(0.04, 60), o)[0].structure, SliceStructure::kCircle);
  o.d_thresh_relative = 0.0;  // not hollow, no branching: rule 7b's round blob -> symmetry axis
  EXPECT_EQ(analyze_slice_points(ring(0.04, 60), o)[0].structure,
            SliceStructure::kSymmetryAxisElement);
  o.round_hull_quotient = 2.0;  // the paper's rules alone: matches none -> unclassified
  EXPECT_EQ(analyze_slice_points(ring(0.04, 60), o)[0].structure, SliceStructure::kUnclassified);
}

TEST(SliceAnalysis, SmallRoundClusterWithManyHullPointsIsSymmetryAxisElement) {
  // The end cone of a cylinder's medial axis: a 1.2 cm ring round the axis with a point on the
  // axis (not hollow), |B| = 57 > k2, hull 4.5 cm^2 > k3 (the salt can's slice z = 0.03).
  Points pts = ring(0.012, 57);
  pts.emplace_back(0.0, 0.0);
  const auto round = analyze_slice_points(pts, options());
  ASSERT_EQ(round.size(), 1u);
  EXPECT_GT(round[0].boundary.size(), 10u);
  EXPECT_GT(round[0].hull_area, 1e-4);
  EXPECT_EQ(round[0].structure, SliceStructure::kSymmetryAxisElement);
  // An elongated ring (4.5 x 1.2 cm, isoperimetric quotient about 0.57) has as many hull points but
  // no symmetry axis: it stays unclassified.
  Points oval;
  for (int i = 0; i < 80; ++i) {
    const double a = 2.0 * M_PI * i / 80;
    oval.emplace_back(0.045 * std::cos(a), 0.012 * std::sin(a));
  }
  oval.emplace_back(0.0, 0.0);
  const auto elongated = analyze_slice_points(oval, options());
  ASSERT_EQ(elongated.size(), 1u);
  EXPECT_GT(elongated[0].boundary.size(), 10u);
  EXPECT_GT(elongated[0].hull_area, 1e-4);
  EXPECT_TRUE(elongated[0].branching_vertices.empty());
  EXPECT_EQ(elongated[0].structure, SliceStructure::kUnclassified);
}

TEST(SliceAnalysis, RingCentreIgnoresAStubJoinedToTheRing) {
  // A pitcher-like ring (radius 5 cm about (0.01, -0.02)) with a handle stub joined radially:
  // the mean is dragged towards the stub, the fitted circle centre is not.
  const Eigen::Vector2d centre(0.01, -0.02);
  Points pts = ring(0.05, 100, centre);
  add_segment(&pts, centre + Eigen::Vector2d(0.052, 0.0), centre + Eigen::Vector2d(0.12, 0.0), 0.002);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  EXPECT_GT((mean - centre).norm(), 0.01);
  EXPECT_LT((fit_ring_center(pts, kRho) - centre).norm(), 1e-3);
  // Degenerate input falls back to the mean.
  Points collinear;
  add_segment(&collinear, {0.0, 0.0}, {0.1, 0.0}, 0.01);
  EXPECT_LT((fit_ring_center(collinear, kRho) - Eigen::Vector2d(0.05, 0.0)).norm(), 1e-9);
  // A circle cluster carries its fitted centre.
  const auto clusters = analyze_slice_points(ring(0.06, 80, centre), options());
  ASSERT_EQ(clusters[0].structure, SliceStructure::kCircle);
  EXPECT_LT((clusters[0].center - centre).norm(), 1e-9);
}

TEST(SliceAnalysis, YShapeIsStarWithThreeSpikes) {
  Points pts{Eigen::Vector2d::Zero()};
  for (int k = 0; k < 3; ++k) {
    const double a = M_PI / 2 + 2.0 * M_PI * k / 3;
    add_segment(&pts, Eigen::Vector2d::Zero(), 0.06 * Eigen::Vector2d(std::cos(a), std::sin(a)),
                0.005, false);
  }
  const auto clusters = analyze_slice_points(pts, options());
  ASSERT_EQ(clusters.size(), 1u);
  const Cluster& c = clusters[0];
  EXPECT_EQ(c.structure, SliceStructure::kStar);
  ASSERT_EQ(c.branching_vertices.size(), 1u);
  EXPECT_LT(c.branching_vertices[0].norm(), 0.006);
  EXPECT_EQ(c.spikes.size(), 3u);
  EXPECT_EQ(c.end_vertices.size(), 3u);
  for (const auto& s : c.spikes) EXPECT_NEAR(s.length, 0.06, 0.006);
}

TEST(SliceAnalysis, HShapeIsPreferenceDirection) {
  Points pts;
  add_segment(&pts, {-0.04, -0.05}, {-0.04, 0.05}, 0.005);
  add_segment(&pts, {0.04, -0.05}, {0.04, 0.05}, 0.005);
  add_segment(&pts, {-0.04, 0.0}, {0.04, 0.0}, 0.005);
  // Remove the duplicated crossing points of the bar.
  const auto clusters = analyze_slice_points(pts, options());
  ASSERT_EQ(clusters.size(), 1u);
  const Cluster& c = clusters[0];
  EXPECT_EQ(c.structure, SliceStructure::kPreferenceDirection);
  ASSERT_EQ(c.branching_vertices.size(), 2u);
  const double x0 = c.branching_vertices[0].x(), x1 = c.branching_vertices[1].x();
  EXPECT_NEAR(std::min(x0, x1), -0.04, 0.006);
  EXPECT_NEAR(std::max(x0, x1), 0.04, 0.006);
  EXPECT_EQ(c.end_vertices.size(), 4u);
}

TEST(SliceAnalysis, TightBlobIsSymmetryAxisElement) {
  const auto clusters = analyze_slice_points(blob({0.1, 0.2}), options());
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(clusters[0].structure, SliceStructure::kSymmetryAxisElement);
  EXPECT_NEAR(clusters[0].hull_area, 0.005 * 0.005, 1e-12);
  EXPECT_EQ(clusters[0].boundary.size(), 8u);  // corners and edge midpoints, not the centre
  // A single isolated point (the paper's ideal symmetry axis) too.
  EXPECT_EQ(analyze_slice_points({Eigen::Vector2d(0, 0)}, options())[0].structure,
            SliceStructure::kSymmetryAxisElement);
}

TEST(SliceAnalysis, TwoBlobsSplitExactlyAtDCut) {
  auto pts = blob({0.0, 0.0});
  auto far = blob({0.0 + 0.005 + 5 * kRho + 0.001, 0.0});  // nearest points 5 rho + 1 mm apart
  pts.insert(pts.end(), far.begin(), far.end());
  const auto two = analyze_slice_points(pts, options());
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].structure, SliceStructure::kSymmetryAxisElement);
  EXPECT_EQ(two[1].structure, SliceStructure::kSymmetryAxisElement);
  EXPECT_EQ(two[0].members.size(), 9u);
  auto near = blob({0.0, 0.0});
  auto close = blob({0.005 + 5 * kRho - 0.001, 0.0});  // 1 mm below d_cut
  near.insert(near.end(), close.begin(), close.end());
  EXPECT_EQ(analyze_slice_points(near, options()).size(), 1u);
}

TEST(SliceAnalysis, SquareFrameWithDiagonalSpikesIsStarWithRing) {
  // The slice near the top of a box (Fig. 5c): an inset square ring and spikes from its corners
  // out to the box's corners. The ring is inside the hull, so only the spike tips are on B(H).
  Points pts;
  const double h = 0.06;
  const Eigen::Vector2d corners[4] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  for (int k = 0; k < 4; ++k) add_segment(&pts, corners[k], corners[(k + 1) % 4], 0.005, false);
  for (int k = 0; k < 4; ++k) {
    add_segment(&pts, corners[k], corners[k] * (1.0 + 0.04 / (h * std::sqrt(2.0))) , 0.005, false);
  }
  const auto clusters = analyze_slice_points(pts, options());
  ASSERT_EQ(clusters.size(), 1u);
  const Cluster& c = clusters[0];
  EXPECT_EQ(c.structure, SliceStructure::kStarWithRing);
  EXPECT_GT(c.d_min_cog, 5 * kRho);
  EXPECT_LT(c.boundary.size(), 10u);
  EXPECT_EQ(c.branching_vertices.size(), 4u);
}

TEST(SliceAnalysis, ShortSpursArePrunedAndCloseBranchesMerged) {
  // A straight chain with a 1 cm spur: the spur is pruned, no branching vertex is left, and the
  // chain (12 cm) becomes a preference direction by its two ends.
  Points pts;
  add_segment(&pts, {-0.06, 0.0}, {0.06, 0.0}, 0.005);
  add_segment(&pts, {0.0, 0.0}, {0.0, 0.01}, 0.005, false);
  const auto clusters = analyze_slice_points(pts, options());
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_TRUE(clusters[0].branching_vertices.empty());
  EXPECT_EQ(clusters[0].structure, SliceStructure::kPreferenceDirection);
  ASSERT_EQ(clusters[0].chain_ends.size(), 2u);
  EXPECT_NEAR(std::abs(clusters[0].chain_ends[0].x()), 0.06, 1e-9);
  // Two junctions 5 mm apart (an X drawn as two offset Ys) merge into one: a star with 4 spikes.
  Points x;
  add_segment(&x, {-0.06, 0.0}, {0.06, 0.0}, 0.005);
  add_segment(&x, {-0.0025, 0.005}, {-0.0025, 0.06}, 0.005);
  add_segment(&x, {0.0025, -0.005}, {0.0025, -0.06}, 0.005);
  const auto merged = analyze_slice_points(x, options());
  ASSERT_EQ(merged.size(), 1u);
  EXPECT_EQ(merged[0].structure, SliceStructure::kStar);
  EXPECT_EQ(merged[0].spikes.size(), 4u);
}

TEST(SliceAnalysis, SpurPruningCutsTheShorterTwigOfAForkFirst) {
  // A Y whose upper spike forks 5 mm from the centre into a 12 mm tip and a 3 mm twig (explicit
  // tree, the tip's end vertex listed before the twig's). Spur length 1.5 rho = 15 mm: the twig is
  // cut first, the fork becomes a path vertex and the spike keeps 17 mm, so the Y stays a star
  // with three spikes. (Cutting the 12 mm tip first, as pruning in index order did, would leave
  // the spike 8 mm long and cut it too.)
  Points pts{{0.0, 0.0}};
  std::vector<std::pair<int, int>> edges;
  auto chain = [&](int from, const Eigen::Vector2d& dir, int steps, double step) {
    int prev = from;
    for (int k = 1; k <= steps; ++k) {
      pts.push_back(pts[from] + dir * (k * step));
      edges.emplace_back(prev, static_cast<int>(pts.size()) - 1);
      prev = static_cast<int>(pts.size()) - 1;
    }
    return prev;
  };
  const double step = 0.0025;
  const int fork = chain(0, Eigen::Vector2d(0.0, 1.0), 2, step);  // 5 mm up
  chain(fork, Eigen::Vector2d(0.0, 1.0), 5, 0.0024);                // 12 mm tip
  chain(fork, Eigen::Vector2d(1.0, 0.0), 1, 0.003);                 // 3 mm twig
  for (double a : {-150.0, -30.0}) {
    const double r = a * 3.14159265358979323846 / 180.0;
    chain(0, Eigen::Vector2d(std::cos(r), std::sin(r)), 12, step);  // 30 mm spikes
  }
  const Cluster c = analyze_cluster(pts, edges, options());
  EXPECT_EQ(c.structure, SliceStructure::kStar);
  ASSERT_EQ(c.branching_vertices.size(), 1u);
  EXPECT_LT(c.branching_vertices[0].norm(), 1e-9);
  ASSERT_EQ(c.spikes.size(), 3u);
  double shortest = 1.0;
  for (const Spike& sp : c.spikes) shortest = std::min(shortest, sp.length);
  EXPECT_NEAR(shortest, 0.005 + 0.012, 1e-9);
}

TEST(SliceAnalysis, SlicesAMedialAxisAlongAnyAxis) {
  // A vertical line of points (symmetry axis) and a horizontal ring: slicing along z gives
  // symmetry-axis elements; slicing along x gives one slice per x.
  MedialAxis axis;
  for (int i = 0; i <= 10; ++i) {
    axis.centers.emplace_back(0.0, 0.0, 0.01 * i);
    axis.radii.push_back(0.03);
  }
  auto o = options();
  const auto along_z = analyze_slices(axis, o);
  ASSERT_EQ(along_z.slices.size(), 11u);
  for (const auto& s : along_z.slices) {
    ASSERT_EQ(s.clusters.size(), 1u);
    EXPECT_EQ(s.clusters[0].structure, SliceStructure::kSymmetryAxisElement);
  }
  EXPECT_EQ(along_z.class_counts[static_cast<int>(SliceStructure::kSymmetryAxisElement)], 11u);
  o.axis = Eigen::Vector3d(1, 0, 0);
  const auto along_x = analyze_slices(axis, o);
  ASSERT_EQ(along_x.slices.size(), 1u);
  EXPECT_EQ(along_x.slices[0].clusters[0].structure, SliceStructure::kPreferenceDirection);
  const auto axes = principal_axes(axis);
  ASSERT_EQ(axes.size(), 3u);
  EXPECT_NEAR(std::abs(axes[0].z()), 1.0, 1e-9);
  o.axis = Eigen::Vector3d::Zero();
  EXPECT_THROW(analyze_slices(axis, o), std::invalid_argument);
  o = options();
  o.rho = 0.0;
  EXPECT_THROW(analyze_slices(axis, o), std::invalid_argument);
}

/// Medial centres on a rectangle a x b in the plane through the origin spanned by unit u and v,
/// on a 5 mm grid: variances a^2 / 12 along u and b^2 / 12 along v.
MedialAxis sheet(const Eigen::Vector3d& u, double a, const Eigen::Vector3d& v, double b) {
  MedialAxis axis;
  for (double s = -a / 2; s <= a / 2 + 1e-9; s += 0.005) {
    for (double t = -b / 2; t <= b / 2 + 1e-9; t += 0.005) {
      axis.centers.push_back(s * u + t * v + Eigen::Vector3d(0, 0, 0.03));
      axis.radii.push_back(0.02);
    }
  }
  return axis;
}

TEST(LyingLongAxis, ALyingLineIsItsOwnLongAxis) {
  const Eigen::Vector3d d = Eigen::Vector3d(-1, 0.2, 0).normalized();
  const auto axis = lying_long_axis(sheet(d, 0.12, Eigen::Vector3d::UnitZ(), 0.0), Eigen::Vector3d::UnitZ());
  ASSERT_TRUE(axis.has_value());
  EXPECT_NEAR(std::abs(axis->dot(d)), 1.0, 1e-9);
  EXPECT_GT(axis->x(), 0.0);  // the sign makes the largest component positive: -d
  EXPECT_LT(axis->y(), 0.0);
  EXPECT_NEAR(axis->norm(), 1.0, 1e-12);
}

TEST(LyingLongAxis, AnUprightOrTiltedLessThan45DegreesObjectHasNone) {
  EXPECT_FALSE(lying_long_axis(sheet(Eigen::Vector3d::UnitZ(), 0.12, Eigen::Vector3d::UnitX(), 0.0),
                               Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d at_40 = Eigen::Vector3d(std::sin(40.0 * M_PI / 180), 0, std::cos(40.0 * M_PI / 180));
  EXPECT_FALSE(lying_long_axis(sheet(at_40, 0.12, Eigen::Vector3d::UnitY(), 0.0), Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d at_50 = Eigen::Vector3d(std::sin(50.0 * M_PI / 180), 0, std::cos(50.0 * M_PI / 180));
  EXPECT_TRUE(lying_long_axis(sheet(at_50, 0.12, Eigen::Vector3d::UnitY(), 0.0), Eigen::Vector3d::UnitZ()));
  // The slicing axis is whatever the caller slices along: the same line lies across x.
  EXPECT_TRUE(lying_long_axis(sheet(Eigen::Vector3d::UnitZ(), 0.12, Eigen::Vector3d::UnitX(), 0.0),
                              Eigen::Vector3d::UnitX()));
}

TEST(LyingLongAxis, ASpreadLessThanTwiceTheNextHasNone) {
  // Variances a^2 / 12 and b^2 / 12: a ratio of (a / b)^2 against the threshold of 4.
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  EXPECT_FALSE(lying_long_axis(sheet(x, 0.10, y, 0.10), z));  // a square: round
  EXPECT_FALSE(lying_long_axis(sheet(x, 0.10, y, 0.06), z));  // ratio 2.8
  EXPECT_TRUE(lying_long_axis(sheet(x, 0.10, y, 0.04), z));   // ratio 6.3
  EXPECT_FALSE(lying_long_axis(sheet(x, 0.10, y, 0.04), z, 7.0));
}

TEST(LyingLongAxis, TooFewPointsOrAZeroAxisGiveNone) {
  MedialAxis two;
  two.centers = {{0, 0, 0.03}, {0.1, 0, 0.03}};
  two.radii = {0.02, 0.02};
  EXPECT_FALSE(lying_long_axis(two, Eigen::Vector3d::UnitZ()));
  two.centers.emplace_back(std::nan(""), 0.0, 0.0);
  two.radii.push_back(0.02);
  EXPECT_FALSE(lying_long_axis(two, Eigen::Vector3d::UnitZ()));  // the NaN centre is skipped
  const MedialAxis line = sheet(Eigen::Vector3d::UnitX(), 0.12, Eigen::Vector3d::UnitY(), 0.0);
  EXPECT_FALSE(lying_long_axis(line, Eigen::Vector3d::Zero()));
  EXPECT_FALSE(lying_long_axis(line, Eigen::Vector3d(std::nan(""), 0, 1)));
}

TEST(LyingFlatAxes, AFlatSheetGivesItsHorizontalAxes) {
  const auto axes = lying_flat_axes(sheet(Eigen::Vector3d::UnitX(), 0.16, Eigen::Vector3d::UnitY(), 0.04),
                                    Eigen::Vector3d::UnitZ());
  ASSERT_TRUE(axes.has_value());
  EXPECT_NEAR(axes->first.x(), 1.0, 1e-9);
  EXPECT_NEAR(axes->second.y(), 1.0, 1e-9);
}

TEST(LyingFlatAxes, AnUprightOrTiltedSheetHasNone) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), z = Eigen::Vector3d::UnitZ();
  EXPECT_FALSE(lying_flat_axes(sheet(x, 0.16, z, 0.04), z));
  // Sheets about the x axis: their normal 40 and 50 degrees from z.
  const Eigen::Vector3d at_40(0, std::cos(40.0 * M_PI / 180), std::sin(40.0 * M_PI / 180));
  const Eigen::Vector3d at_50(0, std::cos(50.0 * M_PI / 180), std::sin(50.0 * M_PI / 180));
  EXPECT_TRUE(lying_flat_axes(sheet(x, 0.16, at_40, 0.04), z));
  EXPECT_FALSE(lying_flat_axes(sheet(x, 0.16, at_50, 0.04), z));
}

TEST(LyingFlatAxes, ALineOrASpreadThickerThanHalfItsWidthHasNone) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  EXPECT_FALSE(lying_flat_axes(sheet(x, 0.12, y, 0.0), z));  // a line: no second spread
  // Two sheets 0.04 wide stacked `gap` apart: the third variance (gap / 2)^2 against (0.04)^2 / 12.
  auto stacked = [&](double gap) {
    MedialAxis m = sheet(x, 0.16, y, 0.04);
    MedialAxis upper = m;
    for (auto& c : upper.centers) c.z() += gap;
    m.centers.insert(m.centers.end(), upper.centers.begin(), upper.centers.end());
    m.radii.insert(m.radii.end(), upper.radii.begin(), upper.radii.end());
    return m;
  };
  EXPECT_TRUE(lying_flat_axes(stacked(0.01), z));   // ratio 6.7 (the grid across 0.04: 1.67e-4 against 2.5e-5)
  EXPECT_FALSE(lying_flat_axes(stacked(0.02), z));  // ratio 1.7
  EXPECT_FALSE(lying_flat_axes(sheet(x, 0.16, y, 0.04), Eigen::Vector3d::Zero()));
}

}  // namespace
}  // namespace medial_grasp
