// Medial axis (paper §II-B) on analytic samples with known answers, and degenerate inputs.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "medial_axis_test_shapes.hpp"
#include "medial_grasp/medial/medial_axis.hpp"

namespace medial_grasp {
namespace {

using test_shapes::kPi;

MedialAxisOptions sequential_options() {
  MedialAxisOptions o;
  o.parallel = false;
  return o;
}

TEST(MedialAxis, SphereBallsClusterAtTheCentre) {
  const double r = 0.05, rho = 0.005;
  const Eigen::Vector3d c(0.01, -0.02, 0.3);
  const SurfaceSamples s = test_shapes::sphere(r, rho, c);
  for (bool parallel : {false, true}) {
    MedialAxisOptions o;
    o.parallel = parallel;
    o.parallel_delaunay = parallel;  // CGAL's parallel insertion stays covered
    const MedialAxisResult res = compute_medial_axis(s, nullptr, o);
    ASSERT_TRUE(res.status.ok()) << res.status.to_string();
    ASSERT_GT(res.axis.size(), 0u);
    EXPECT_EQ(res.stats.input_samples, s.size());
    EXPECT_EQ(res.stats.duplicate_samples, 0u);
    EXPECT_EQ(res.axis.resolution, rho);
    for (std::size_t i = 0; i < res.axis.size(); ++i) {
      EXPECT_LE((res.axis.centers[i] - c).norm(), 0.1 * r) << "ball " << i;
      EXPECT_NEAR(res.axis.radii[i], r, 0.05 * r) << "ball " << i;
      EXPECT_GE(res.axis.object_angles[i], o.min_object_angle);
    }
  }
}

TEST(MedialAxis, CylinderCentresOnTheAxisAwayFromTheEnds) {
  const double r = 0.03, h = 0.12, rho = 0.005;
  const SurfaceSamples s = test_shapes::cylinder(r, h, rho);
  const MedialAxisResult res = compute_medial_axis(s, nullptr, sequential_options());
  ASSERT_TRUE(res.status.ok()) << res.status.to_string();
  std::size_t middle = 0;
  for (std::size_t i = 0; i < res.axis.size(); ++i) {
    const Eigen::Vector3d& p = res.axis.centers[i];
    const double off_axis = std::hypot(p.x(), p.y());
    EXPECT_LT(off_axis, r) << "centre " << p.transpose() << " outside the cylinder";
    EXPECT_GT(p.z(), 0.0);
    EXPECT_LT(p.z(), h);
    if (p.z() < r + rho || p.z() > h - r - rho) continue;  // the end cones
    ++middle;
    EXPECT_LE(off_axis, 0.002) << "centre " << p.transpose();
    EXPECT_NEAR(res.axis.radii[i], r, 0.05 * r) << "centre " << p.transpose();
  }
  // The axis segment z in [r, h - r] is 6 cm long: at least one ball per rho along it.
  EXPECT_GE(middle, static_cast<std::size_t>((h - 2 * r - 2 * rho) / rho));
}

TEST(MedialAxis, BoxBallsNoLargerThanTheInscribedBallAndInside) {
  const double a = 0.08, b = 0.06, c = 0.20, rho = 0.005;
  const SurfaceSamples s = test_shapes::box(a, b, c, rho);
  for (double min_angle : {0.0, 2.0 * kPi / 3.0}) {
    MedialAxisOptions o = sequential_options();
    o.min_object_angle = min_angle;
    const MedialAxisResult res = compute_medial_axis(s, nullptr, o);
    ASSERT_TRUE(res.status.ok()) << res.status.to_string();
    ASSERT_GT(res.axis.size(), 0u);
    double r_max = 0.0;
    for (std::size_t i = 0; i < res.axis.size(); ++i) {
      const Eigen::Vector3d& p = res.axis.centers[i];
      EXPECT_LE(res.axis.radii[i], 0.03 * (1.0 + 1e-9)) << "ball at " << p.transpose();
      EXPECT_LT(std::abs(p.x()), a / 2);
      EXPECT_LT(std::abs(p.y()), b / 2);
      EXPECT_LT(std::abs(p.z()), c / 2);
      // The ball lies inside the box, up to the gap between samples: without a mesh the radius
      // comes from the touching samples' tangent planes (a face may be ~rho^2 / (8 r) closer).
      EXPECT_LE(res.axis.radii[i], (Eigen::Vector3d(a, b, c) / 2 - p.cwiseAbs()).minCoeff() + 1e-4);
      r_max = std::max(r_max, res.axis.radii[i]);
    }
    EXPECT_GT(r_max, 0.95 * 0.03);
    if (min_angle > 0.0) {
      // Przybylski's filter removes the 90° sheets that bisect the box edges: what is left are the
      // balls touching the two faces 6 cm apart (the central sheet y = 0, r = 3 cm).
      std::size_t central = 0;
      for (std::size_t i = 0; i < res.axis.size(); ++i)
        if (std::abs(res.axis.centers[i].y()) < rho && res.axis.radii[i] > 0.9 * 0.03) ++central;
      EXPECT_GE(central, 0.95 * res.axis.size());
      // The central rectangle |x| <= 1 cm, |z| <= 7 cm holds at least one ball per rho^2.
      EXPECT_GE(central, static_cast<std::size_t>(0.02 * 0.14 / (rho * rho)));
      EXPECT_LT(res.stats.after_object_angle, res.stats.after_merge);
    }
  }
}

TEST(MedialAxis, VoronoiVerticesAreDenserWithTheSameKnownAnswers) {
  const double rho = 0.005;
  MedialAxisOptions poles = sequential_options();
  poles.point_set = MedialPointSet::kPoles;
  MedialAxisOptions dense = sequential_options();
  dense.point_set = MedialPointSet::kVoronoiVertices;
  {
    const double r = 0.03, h = 0.12;
    const SurfaceSamples s = test_shapes::cylinder(r, h, rho);
    const MedialAxisResult p = compute_medial_axis(s, nullptr, poles);
    const MedialAxisResult d = compute_medial_axis(s, nullptr, dense);
    ASSERT_TRUE(d.status.ok()) << d.status.to_string();
    ASSERT_TRUE(p.status.ok()) << p.status.to_string();
    EXPECT_GT(d.stats.candidates, d.stats.poles);
    EXPECT_LE(p.stats.candidates, p.stats.poles);
    EXPECT_GT(d.axis.size(), p.axis.size());
    for (const MedialAxis* axis : {&p.axis, &d.axis})
      for (std::size_t i = 0; i < axis->size(); ++i) {
        const Eigen::Vector3d& c = axis->centers[i];
        EXPECT_LT(std::hypot(c.x(), c.y()), r);
        if (c.z() < r + rho || c.z() > h - r - rho) continue;
        EXPECT_LE(std::hypot(c.x(), c.y()), 0.002) << c.transpose();
        EXPECT_NEAR(axis->radii[i], r, 0.05 * r) << c.transpose();
      }
  }
  {
    const SurfaceSamples s = test_shapes::box(0.08, 0.06, 0.20, rho);
    const MedialAxisResult p = compute_medial_axis(s, nullptr, poles);
    const MedialAxisResult d = compute_medial_axis(s, nullptr, dense);
    ASSERT_TRUE(d.status.ok()) << d.status.to_string();
    EXPECT_GT(d.axis.size(), p.axis.size());
    for (std::size_t i = 0; i < d.axis.size(); ++i) {
      const Eigen::Vector3d& c = d.axis.centers[i];
      EXPECT_LE(d.axis.radii[i], 0.03 * (1.0 + 1e-9));
      // Without a mesh the radius comes from the touching samples' tangent planes: a face between
      // samples may be up to rho^2 / (8 r) ~ 0.1 mm closer.
      EXPECT_LE(d.axis.radii[i], (Eigen::Vector3d(0.04, 0.03, 0.10) - c.cwiseAbs()).minCoeff() + 1e-4);
    }
  }
}

TEST(MedialAxis, ObjectAngleFilterAndStatsAreConsistent) {
  const SurfaceSamples s = test_shapes::box(0.08, 0.06, 0.20, 0.005);
  MedialAxisOptions all = sequential_options();
  all.min_object_angle = 0.0;
  const MedialAxisResult a = compute_medial_axis(s, nullptr, all);
  const MedialAxisResult f = compute_medial_axis(s, nullptr, sequential_options());
  ASSERT_TRUE(a.status.ok());
  ASSERT_TRUE(f.status.ok());
  EXPECT_GT(a.axis.size(), f.axis.size());
  for (double angle : f.axis.object_angles) EXPECT_GE(angle, 2.0 * kPi / 3.0 - 1e-12);
  for (const MedialAxisStats* st : {&a.stats, &f.stats}) {
    EXPECT_LE(st->poles, st->input_samples);
    EXPECT_LE(st->after_merge, st->candidates);
    EXPECT_LE(st->after_object_angle, st->after_merge);
    EXPECT_LE(st->after_inside, st->after_object_angle);
    EXPECT_LE(st->after_radius_floor, st->after_inside);
    EXPECT_LE(st->after_scale_axis, st->after_radius_floor);
  }
  EXPECT_EQ(f.stats.after_scale_axis, f.axis.size());
}

TEST(MedialAxis, RadiusFloorAndScaleAxisPruning) {
  const SurfaceSamples s = test_shapes::box(0.08, 0.06, 0.20, 0.005);
  MedialAxisOptions o = sequential_options();
  o.min_object_angle = 0.0;
  const MedialAxisResult base = compute_medial_axis(s, nullptr, o);
  ASSERT_TRUE(base.status.ok());
  const double r_max = *std::max_element(base.axis.radii.begin(), base.axis.radii.end());

  MedialAxisOptions floor = o;
  floor.min_relative_radius = 0.5;
  const MedialAxisResult fl = compute_medial_axis(s, nullptr, floor);
  ASSERT_TRUE(fl.status.ok());
  EXPECT_LT(fl.axis.size(), base.axis.size());
  for (double r : fl.axis.radii) EXPECT_GE(r, 0.5 * r_max);

  MedialAxisOptions scale = o;
  scale.scale_axis_factor = 1.5;
  const MedialAxisResult sc = compute_medial_axis(s, nullptr, scale);
  ASSERT_TRUE(sc.status.ok());
  EXPECT_LT(sc.axis.size(), base.axis.size());
  // No kept ball is swallowed by another kept ball at the scale factor.
  for (std::size_t i = 0; i < sc.axis.size(); ++i)
    for (std::size_t j = 0; j < sc.axis.size(); ++j) {
      if (sc.axis.radii[j] <= sc.axis.radii[i]) continue;
      EXPECT_GT((sc.axis.centers[i] - sc.axis.centers[j]).norm(),
                1.5 * (sc.axis.radii[j] - sc.axis.radii[i]) - 1e-12);
    }
  // The largest ball is never swallowed.
  EXPECT_NEAR(*std::max_element(sc.axis.radii.begin(), sc.axis.radii.end()), r_max, 1e-12);
}

TEST(MedialAxis, InsidePredicateReplacesTheNormalTest) {
  const double r = 0.03, h = 0.12, rho = 0.005;
  const SurfaceSamples s = test_shapes::cylinder(r, h, rho);
  MedialAxisOptions o = sequential_options();
  // Only the upper half counts as inside: every kept centre must be there.
  o.inside = [](const Eigen::Vector3d& p) { return p.z() > 0.06 && std::hypot(p.x(), p.y()) < 0.03; };
  const MedialAxisResult res = compute_medial_axis(s, nullptr, o);
  ASSERT_TRUE(res.status.ok()) << res.status.to_string();
  ASSERT_GT(res.axis.size(), 0u);
  for (const auto& p : res.axis.centers) EXPECT_GT(p.z(), 0.06);
}

TEST(MedialAxis, DuplicatedSamplesAreDroppedAndCounted) {
  SurfaceSamples s = test_shapes::sphere(0.05, 0.005);
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n; ++i) {
    s.points.push_back(s.points[i]);
    s.normals.push_back(s.normals[i]);
  }
  const MedialAxisResult res = compute_medial_axis(s, nullptr, sequential_options());
  ASSERT_TRUE(res.status.ok()) << res.status.to_string();
  EXPECT_EQ(res.stats.duplicate_samples, n);
  EXPECT_EQ(res.stats.delaunay_vertices, n);
  for (std::size_t i = 0; i < res.axis.size(); ++i) EXPECT_NEAR(res.axis.radii[i], 0.05, 0.0025);
}

TEST(MedialAxisDegenerate, FewerThanFiveSamples) {
  SurfaceSamples s = test_shapes::sphere(0.05, 0.005);
  s.points.resize(4);
  s.normals.resize(4);
  const MedialAxisResult res = compute_medial_axis(s);
  EXPECT_EQ(res.status.code(), StatusCode::kDegenerate);
  EXPECT_NE(res.status.message().find("4 samples"), std::string::npos) << res.status.message();
  EXPECT_EQ(res.axis.size(), 0u);
  SurfaceSamples empty;
  EXPECT_EQ(compute_medial_axis(empty).status.code(), StatusCode::kDegenerate);
}

TEST(MedialAxisDegenerate, OnlyDuplicatesOfFourPoints) {
  SurfaceSamples four = test_shapes::sphere(0.05, 0.005);
  SurfaceSamples s;
  s.resolution = 0.005;
  for (int copy = 0; copy < 50; ++copy)
    for (int i = 0; i < 4; ++i) {
      s.points.push_back(four.points[i]);
      s.normals.push_back(four.normals[i]);
    }
  const MedialAxisResult res = compute_medial_axis(s);
  EXPECT_EQ(res.status.code(), StatusCode::kDegenerate);
  EXPECT_NE(res.status.message().find("only 4 distinct"), std::string::npos) << res.status.message();
  EXPECT_EQ(res.stats.duplicate_samples, 196u);
}

TEST(MedialAxisDegenerate, CoplanarAndCollinearSamples) {
  SurfaceSamples plane;
  plane.resolution = 0.01;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) {
      plane.points.emplace_back(0.01 * i, 0.01 * j + 0.003 * i, 0.2);
      plane.normals.emplace_back(0.0, 0.0, 1.0);
    }
  for (bool parallel : {false, true}) {
    MedialAxisOptions o;
    o.parallel = parallel;
    o.parallel_delaunay = parallel;
    const MedialAxisResult res = compute_medial_axis(plane, nullptr, o);
    EXPECT_EQ(res.status.code(), StatusCode::kDegenerate);
    EXPECT_NE(res.status.message().find("coplanar"), std::string::npos) << res.status.message();
  }
  SurfaceSamples line;
  line.resolution = 0.01;
  for (int i = 0; i < 30; ++i) {
    line.points.emplace_back(0.01 * i, 0.02 * i, -0.005 * i);
    line.normals.emplace_back(1.0, 0.0, 0.0);
  }
  const MedialAxisResult res = compute_medial_axis(line);
  EXPECT_EQ(res.status.code(), StatusCode::kDegenerate);
  EXPECT_NE(res.status.message().find("collinear"), std::string::npos) << res.status.message();
}

TEST(MedialAxisDegenerate, NonFiniteAndMalformedSamples) {
  const SurfaceSamples good = test_shapes::sphere(0.05, 0.005);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  SurfaceSamples s = good;
  s.points[17].y() = nan;
  MedialAxisResult res = compute_medial_axis(s);
  EXPECT_EQ(res.status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(res.status.message().find("sample 17"), std::string::npos) << res.status.message();

  s = good;
  s.normals[3].z() = inf;
  EXPECT_EQ(compute_medial_axis(s).status.code(), StatusCode::kInvalidInput);

  s = good;
  s.normals[5].setZero();
  res = compute_medial_axis(s);
  EXPECT_EQ(res.status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(res.status.message().find("zero normal"), std::string::npos);

  s = good;
  s.normals.pop_back();
  EXPECT_EQ(compute_medial_axis(s).status.code(), StatusCode::kInvalidInput);

  s = good;
  s.resolution = 0.0;
  EXPECT_EQ(compute_medial_axis(s).status.code(), StatusCode::kInvalidInput);
  s.resolution = nan;
  EXPECT_EQ(compute_medial_axis(s).status.code(), StatusCode::kInvalidInput);
}

TEST(MedialAxisDegenerate, InwardNormalsLeaveNoBall) {
  // Normals flipped: the "inner" side is outside, where no finite pole passes the spoke test.
  SurfaceSamples s = test_shapes::sphere(0.05, 0.005);
  for (auto& n : s.normals) n = -n;
  const MedialAxisResult res = compute_medial_axis(s, nullptr, sequential_options());
  EXPECT_EQ(res.status.code(), StatusCode::kDegenerate) << res.status.to_string();
  EXPECT_EQ(res.axis.size(), 0u);
}

TEST(MedialAxisDegenerate, BadOptionsThrow) {
  const SurfaceSamples s = test_shapes::sphere(0.05, 0.01);
  MedialAxisOptions o;
  o.scale_axis_factor = 0.5;
  EXPECT_THROW(compute_medial_axis(s, nullptr, o), std::invalid_argument);
  o = MedialAxisOptions();
  o.min_object_angle = -0.1;
  EXPECT_THROW(compute_medial_axis(s, nullptr, o), std::invalid_argument);
  o = MedialAxisOptions();
  o.merge_distance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(compute_medial_axis(s, nullptr, o), std::invalid_argument);
  o = MedialAxisOptions();
  o.min_samples = 3;
  EXPECT_THROW(compute_medial_axis(s, nullptr, o), std::invalid_argument);
  o = MedialAxisOptions();
  o.min_medial_angle = 4.0;  // > pi
  EXPECT_THROW(compute_medial_axis(s, nullptr, o), std::invalid_argument);
  o = MedialAxisOptions();
  o.joggle = -1e-9;
  EXPECT_THROW(compute_medial_axis(s, nullptr, o), std::invalid_argument);
  o.joggle = 0.01;
  EXPECT_THROW(compute_medial_axis(s, nullptr, o), std::invalid_argument);
}

// Without the joggle (exact predicates on the degenerate samples) the known answers are the same.
TEST(MedialAxis, UnjoggledDelaunayGivesTheSameKnownAnswers) {
  const double r = 0.05, rho = 0.005;
  const Eigen::Vector3d c(0.01, -0.02, 0.3);
  const SurfaceSamples s = test_shapes::sphere(r, rho, c);
  MedialAxisOptions o = sequential_options();
  o.joggle = 0.0;
  const MedialAxisResult res = compute_medial_axis(s, nullptr, o);
  ASSERT_TRUE(res.status.ok()) << res.status.to_string();
  ASSERT_GT(res.axis.size(), 0u);
  for (std::size_t i = 0; i < res.axis.size(); ++i) {
    EXPECT_LE((res.axis.centers[i] - c).norm(), 0.1 * r);
    EXPECT_NEAR(res.axis.radii[i], r, 0.05 * r);
  }
  const SurfaceSamples b = test_shapes::box(0.08, 0.06, 0.20, rho);
  const MedialAxisResult joggled = compute_medial_axis(b, nullptr, sequential_options());
  const MedialAxisResult exact = compute_medial_axis(b, nullptr, o);
  ASSERT_TRUE(joggled.status.ok());
  ASSERT_TRUE(exact.status.ok());
  EXPECT_EQ(joggled.stats.delaunay_vertices, exact.stats.delaunay_vertices);
  for (const MedialAxis* axis : {&joggled.axis, &exact.axis})
    for (std::size_t i = 0; i < axis->size(); ++i)
      EXPECT_LE(axis->radii[i], (Eigen::Vector3d(0.04, 0.03, 0.10) - axis->centers[i].cwiseAbs()).minCoeff() + 1e-4);
  // Same central sheet size within 5 %.
  EXPECT_NEAR(static_cast<double>(joggled.axis.size()), static_cast<double>(exact.axis.size()),
              0.05 * static_cast<double>(exact.axis.size()));
}

// Without a mesh or filter the union of balls equals the axis.
TEST(MedialAxis, UnionOfBallsEqualsTheAxisWithoutFilters) {
  const SurfaceSamples s = test_shapes::cylinder(0.03, 0.12, 0.005);
  MedialAxisOptions o = sequential_options();
  o.min_object_angle = 0.0;
  o.keep_union_of_balls = true;
  const MedialAxisResult res = compute_medial_axis(s, nullptr, o);
  ASSERT_TRUE(res.status.ok());
  EXPECT_EQ(res.union_of_balls.centers, res.axis.centers);
  EXPECT_EQ(res.union_of_balls.radii, res.axis.radii);
  EXPECT_EQ(res.union_of_balls.object_angles, res.axis.object_angles);
  EXPECT_EQ(res.stats.union_balls, res.axis.size());
}

TEST(Reconstruction, KnownAnswersWithoutMesh) {
  const double r = 0.05, rho = 0.005;
  const SurfaceSamples s = test_shapes::sphere(r, rho);
  MedialAxis exact;
  exact.centers = {Eigen::Vector3d::Zero()};
  exact.radii = {r};
  exact.object_angles = {kPi};
  ReconstructionReport rep = check_reconstruction(exact, s);
  EXPECT_TRUE(rep.ok);
  EXPECT_NEAR(rep.worst_sample_gap, 0.0, 1e-12);
  EXPECT_NEAR(rep.worst_protrusion, 0.0, 1e-12);

  MedialAxis big = exact;
  big.radii = {r + 0.012};
  rep = check_reconstruction(big, s);
  EXPECT_FALSE(rep.ok);
  EXPECT_NEAR(rep.worst_sample_gap, 0.012, 1e-9);
  EXPECT_NEAR(rep.worst_protrusion, 0.012, 1e-9);
  EXPECT_EQ(rep.samples_beyond, s.size());
  EXPECT_EQ(rep.balls_beyond, 1u);

  // A small ball off-centre: the far side of the sphere is 2 r - 0.01 - 0.01 away from its surface.
  MedialAxis small;
  small.centers = {Eigen::Vector3d(0.0, 0.0, 0.03)};
  small.radii = {0.01};
  small.object_angles = {kPi};
  rep = check_reconstruction(small, s, nullptr, 0.01, 0.005);
  EXPECT_FALSE(rep.ok);
  EXPECT_NEAR(rep.worst_sample_gap, 0.08 - 0.01, 2e-3);
  EXPECT_NEAR(s.points[rep.worst_sample].z(), -r, 2e-3);
  EXPECT_NEAR(rep.worst_protrusion, 0.0, 1e-12);

  EXPECT_FALSE(check_reconstruction(MedialAxis(), s).ok);
}

TEST(Reconstruction, ComputedAxesCoverTheAnalyticShapes) {
  const double rho = 0.005;
  for (const SurfaceSamples& s : {test_shapes::sphere(0.05, rho), test_shapes::cylinder(0.03, 0.12, rho),
                                  test_shapes::box(0.08, 0.06, 0.20, rho)}) {
    MedialAxisOptions o = sequential_options();
    o.min_object_angle = 0.0;
    const MedialAxisResult res = compute_medial_axis(s, nullptr, o);
    ASSERT_TRUE(res.status.ok());
    const ReconstructionReport rep = check_reconstruction(res.axis, s);
    EXPECT_TRUE(rep.ok) << "gap " << rep.worst_sample_gap << " at " << s.points[rep.worst_sample].transpose()
                        << ", protrusion " << rep.worst_protrusion;
  }
}

}  // namespace
}  // namespace medial_grasp
