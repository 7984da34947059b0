// Medial axis on meshes through the perception package: analytic solids sampled by the paper's
// bounding-box ray grid (§II-A), the eight paper objects and the four YCB scans (union-of-balls
// reconstruction check).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "medial_grasp/interfaces/sanitizer_build.hpp"
#include "medial_grasp/medial/medial_axis.hpp"
#include "medial_grasp/perception/mesh_query.hpp"
#include "medial_grasp/perception/object_loader.hpp"
#include "medial_grasp/perception/paper_objects.hpp"
#include "medial_grasp/perception/surface_sampler.hpp"

namespace medial_grasp {
namespace {

constexpr double kPi = 3.14159265358979323846;

// UV sphere of radius r centred at c (closed, outward winding), edges of about r * pi / rings.
TriangleMesh uv_sphere(double r, const Eigen::Vector3d& c, int rings = 48, int segments = 96) {
  TriangleMesh m;
  m.vertices.push_back(c + Eigen::Vector3d(0, 0, -r));
  for (int i = 1; i < rings; ++i) {
    const double th = kPi * i / rings - kPi / 2;
    for (int j = 0; j < segments; ++j) {
      const double ph = 2 * kPi * j / segments;
      m.vertices.push_back(c + r * Eigen::Vector3d(std::cos(th) * std::cos(ph), std::cos(th) * std::sin(ph),
                                                   std::sin(th)));
    }
  }
  m.vertices.push_back(c + Eigen::Vector3d(0, 0, r));
  auto ring = [&](int i, int j) { return 1 + (i - 1) * segments + (j % segments); };
  const int top = static_cast<int>(m.vertices.size()) - 1;
  for (int j = 0; j < segments; ++j) {
    m.faces.push_back({0, ring(1, j + 1), ring(1, j)});
    m.faces.push_back({top, ring(rings - 1, j), ring(rings - 1, j + 1)});
  }
  for (int i = 1; i < rings - 1; ++i)
    for (int j = 0; j < segments; ++j) {
      m.faces.push_back({ring(i, j), ring(i, j + 1), ring(i + 1, j + 1)});
      m.faces.push_back({ring(i, j), ring(i + 1, j + 1), ring(i + 1, j)});
    }
  return m;
}

// Closed cylinder of radius r along z from 0 to h.
TriangleMesh cylinder_mesh(double r, double h, int segments = 128, int stacks = 24) {
  TriangleMesh m;
  for (int k = 0; k <= stacks; ++k)
    for (int j = 0; j < segments; ++j) {
      const double a = 2 * kPi * j / segments;
      m.vertices.emplace_back(r * std::cos(a), r * std::sin(a), h * k / stacks);
    }
  const int bottom = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0, 0, 0);
  const int top = bottom + 1;
  m.vertices.emplace_back(0, 0, h);
  auto v = [&](int k, int j) { return k * segments + (j % segments); };
  for (int k = 0; k < stacks; ++k)
    for (int j = 0; j < segments; ++j) {
      m.faces.push_back({v(k, j), v(k, j + 1), v(k + 1, j + 1)});
      m.faces.push_back({v(k, j), v(k + 1, j + 1), v(k + 1, j)});
    }
  for (int j = 0; j < segments; ++j) {
    m.faces.push_back({bottom, v(0, j + 1), v(0, j)});
    m.faces.push_back({top, v(stacks, j), v(stacks, j + 1)});
  }
  return m;
}

TriangleMesh box_mesh(const Eigen::Vector3d& size) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                            (i & 4 ? 0.5 : -0.5) * size.z());
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

SurfaceSamples sample(const MeshQuery& q, double rho) {
  SamplingOptions so;
  so.resolution = rho;
  return sample_surface(q, so);
}

TEST(MedialAxisMesh, RaySampledSphere) {
  const double r = 0.05, rho = 0.005;
  const Eigen::Vector3d c(0.0, 0.0, 0.05);
  const MeshQuery q(uv_sphere(r, c));
  const SurfaceSamples s = sample(q, rho);
  const MedialAxisResult res = compute_medial_axis(s, &q);
  ASSERT_TRUE(res.status.ok()) << res.status.to_string();
  ASSERT_GT(res.axis.size(), 0u);
  for (std::size_t i = 0; i < res.axis.size(); ++i) {
    EXPECT_LE((res.axis.centers[i] - c).norm(), 0.1 * r) << res.axis.centers[i].transpose();
    EXPECT_NEAR(res.axis.radii[i], r, 0.05 * r) << res.axis.centers[i].transpose();
  }
}

TEST(MedialAxisMesh, RaySampledCylinder) {
  const double r = 0.03, h = 0.12, rho = 0.005;
  const MeshQuery q(cylinder_mesh(r, h));
  const SurfaceSamples s = sample(q, rho);
  const MedialAxisResult res = compute_medial_axis(s, &q);
  ASSERT_TRUE(res.status.ok()) << res.status.to_string();
  std::size_t middle = 0;
  for (std::size_t i = 0; i < res.axis.size(); ++i) {
    const Eigen::Vector3d& p = res.axis.centers[i];
    EXPECT_TRUE(q.is_inside(p)) << p.transpose();
    if (p.z() < r + rho || p.z() > h - r - rho) continue;
    ++middle;
    EXPECT_LE(std::hypot(p.x(), p.y()), 0.002) << p.transpose();
    EXPECT_NEAR(res.axis.radii[i], r, 0.05 * r) << p.transpose();
  }
  EXPECT_GE(middle, 5u);
}

TEST(MedialAxisMesh, RaySampledBoxNoLeakingPoles) {
  const Eigen::Vector3d size(0.08, 0.06, 0.20);
  const double rho = 0.005;
  const MeshQuery q(box_mesh(size));
  const SurfaceSamples s = sample(q, rho);
  for (double min_angle : {0.0, 2.0 * kPi / 3.0}) {
    MedialAxisOptions o;
    o.min_object_angle = min_angle;
    const MedialAxisResult res = compute_medial_axis(s, &q, o);
    ASSERT_TRUE(res.status.ok()) << res.status.to_string();
    ASSERT_GT(res.axis.size(), 0u);
    for (std::size_t i = 0; i < res.axis.size(); ++i) {
      const Eigen::Vector3d& p = res.axis.centers[i];
      EXPECT_LE(res.axis.radii[i], 0.03 + 1e-9) << p.transpose();
      EXPECT_TRUE((p.cwiseAbs().array() < (size / 2).array()).all()) << p.transpose();
      EXPECT_NEAR(res.axis.radii[i], (size / 2 - p.cwiseAbs()).minCoeff(), 1e-9) << p.transpose();
    }
  }
}

// The medial condition of the Voronoi vertices (min_medial_angle) on the paper's salt can at
// rho = 1 cm, object-angle filter off: between the end cones (z in [R + rho, h - R - rho]) every
// centre lies on the axis within 5 mm (measured: at most 2.3 mm); without the condition 46 of the
// 227 centres there are 5 mm to 39 mm off the axis (circumcentres of flat cells under the surface).
TEST(MedialAxisMesh, MedialConditionKeepsOnlyTheAxisOfTheSaltCan) {
  const PaperObject obj = paper_object("salt_can");
  const MeshQuery q(obj.mesh);
  const SurfaceSamples s = sample(q, obj.resolution);
  const double r = 0.039, h = 0.115, rho = obj.resolution;
  auto off_axis = [&](double medial_angle) {
    MedialAxisOptions o;
    o.min_object_angle = 0.0;
    o.min_medial_angle = medial_angle;
    const MedialAxisResult res = compute_medial_axis(s, &q, o);
    EXPECT_TRUE(res.status.ok()) << res.status.to_string();
    std::size_t middle = 0, off = 0;
    for (const Eigen::Vector3d& c : res.axis.centers) {
      if (c.z() < r + rho || c.z() > h - r - rho) continue;
      ++middle;
      if (std::hypot(c.x(), c.y()) > 0.005) ++off;
    }
    EXPECT_GE(middle, 20u);
    return off;
  };
  EXPECT_EQ(off_axis(MedialAxisOptions().min_medial_angle), 0u);
  EXPECT_GT(off_axis(0.0), 10u);
}

// Reconstruction check on the union of balls (MedialAxisResult::union_of_balls) computed with the
// default options (Przybylski's 120° object-angle filter on, so `axis` is the filtered subset the
// slice analysis uses): every sample within 2 rho of a ball's surface, no ball poking out of the
// mesh by more than rho.
void expect_reconstruction(const std::string& name, const MeshQuery& q, double rho) {
  const SurfaceSamples s = sample(q, rho);
  MedialAxisOptions o;
  o.keep_union_of_balls = true;
  const MedialAxisResult res = compute_medial_axis(s, &q, o);
  ASSERT_TRUE(res.status.ok()) << name << ": " << res.status.to_string();
  ASSERT_GE(res.union_of_balls.size(), res.axis.size()) << name;
  const ReconstructionReport rep = check_reconstruction(res.union_of_balls, s, &q);
  EXPECT_TRUE(rep.ok) << name << ": worst gap " << rep.worst_sample_gap << " m at sample "
                      << s.points[rep.worst_sample].transpose() << " (" << rep.samples_beyond
                      << " beyond 2 rho), worst protrusion " << rep.worst_protrusion << " m ("
                      << rep.balls_beyond << " beyond rho)";
  EXPECT_LE(rep.worst_sample_gap, 2.0 * rho) << name;
  EXPECT_LE(rep.worst_protrusion, rho) << name;
}

TEST(MedialAxisReconstruction, PaperObjects) {
  for (const std::string& name : paper_object_names()) {
    const PaperObject obj = paper_object(name);
    const MeshQuery q(obj.mesh);
    expect_reconstruction(name, q, obj.resolution);
  }
}

// The real scans of ../shared/objects/ycb (copied unchanged to test/data/ycb).
TEST(MedialAxisReconstruction, RealScans) {
  // The sanitizer build checks the two thin-walled scans only (the four take ~9 CPU-minutes there).
  std::vector<const char*> files = {"ycb_024_bowl.obj", "ycb_025_mug.obj"};
  if (!kAddressSanitized) files.insert(files.begin(), {"ycb_003_cracker_box.obj", "ycb_005_tomato_soup_can.obj"});
  for (const char* file : files) {
    LoadedObject obj;
    const Status st = load_object(std::string(MEDIAL_GRASP_TEST_DATA_DIR) + "/ycb/" + file, &obj);
    ASSERT_TRUE(st.ok()) << st.to_string();
    const MeshQuery q(obj.mesh);
    // The scans have 2-3 mm walls (mug, bowl): the poles stay inside a wall only when rho resolves
    // its thickness (measured on the bowl: at rho = 5 mm only 23 % of the poles lie inside and 7
    // samples are 11 mm from every ball; at 4 mm the worst gap is 7 mm, at 3 mm 4.9 mm): rho = 3 mm.
    expect_reconstruction(file, q, 0.003);
  }
}

// The union holds the filtered axis (same balls) and the balls the filter dropped, with their
// object angles; it reaches into the box's edges where the filtered axis cannot.
TEST(MedialAxisReconstruction, BoxUnionContainsTheAxisAndCoversTheEdges) {
  const Eigen::Vector3d size(0.08, 0.06, 0.20);
  const double rho = 0.005;
  const MeshQuery q(box_mesh(size));
  const SurfaceSamples s = sample(q, rho);
  MedialAxisOptions o;
  o.keep_union_of_balls = true;
  const MedialAxisResult res = compute_medial_axis(s, &q, o);
  ASSERT_TRUE(res.status.ok()) << res.status.to_string();
  const MedialAxis& u = res.union_of_balls;
  EXPECT_EQ(u.size(), res.stats.union_balls);
  EXPECT_EQ(u.radii.size(), u.size());
  EXPECT_EQ(u.object_angles.size(), u.size());
  EXPECT_GT(u.size(), res.axis.size());
  // Every axis ball is a union ball (the union keeps the order of the axis).
  std::size_t j = 0;
  for (std::size_t i = 0; i < res.axis.size(); ++i) {
    while (j < u.size() && !(u.centers[j] == res.axis.centers[i])) ++j;
    ASSERT_LT(j, u.size()) << "axis ball " << i << " missing from the union";
    EXPECT_EQ(u.radii[j], res.axis.radii[i]);
  }
  std::size_t below = 0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    EXPECT_LE(u.radii[i], 0.03 + 1e-9);
    EXPECT_TRUE((u.centers[i].cwiseAbs().array() < (size / 2).array()).all()) << u.centers[i].transpose();
    below += u.object_angles[i] < o.min_object_angle ? 1 : 0;
  }
  EXPECT_EQ(below, u.size() - res.axis.size());
  EXPECT_TRUE(check_reconstruction(u, s, &q).ok);
  EXPECT_FALSE(check_reconstruction(res.axis, s, &q).ok);
  // Off by default: no union.
  EXPECT_EQ(compute_medial_axis(s, &q).union_of_balls.size(), 0u);
}

// Why the reconstruction check runs on the union: the filtered axis alone cannot cover 90° edges.
// Measured worst gaps of the filtered axis at the defaults: salt can 1.5 rho, detergent 1.4, spray
// 1.2, prism 0.5, cup 0.65, pitcher 0.6, salad bowl 1.0, bread box 2.7 rho; YCB mug 0.7, bowl 0.8,
// cracker box 7.7, soup can rims 2.7.
// Known answer for a box 8 x 6 x 20 cm with the default 120° filter: only balls touching two
// opposite faces survive (r = 3 cm, centres on the rectangle |x| <= 1 cm, y = 0, |z| <= 7 cm), so
// a corner is sqrt(3 * 3^2) - 3 = 2.2 cm from the union; every sample beyond 2 rho lies near an
// edge (within the inscribed radius 3 cm of one), none in the middle of a face.
TEST(MedialAxisReconstruction, BoxEdgesWithDefaultFilters) {
  const Eigen::Vector3d size(0.08, 0.06, 0.20);
  const double rho = 0.005;
  const MeshQuery q(box_mesh(size));
  const SurfaceSamples s = sample(q, rho);
  const MedialAxisResult res = compute_medial_axis(s, &q);
  ASSERT_TRUE(res.status.ok()) << res.status.to_string();
  const ReconstructionReport rep = check_reconstruction(res.axis, s, &q);
  const double corner_gap = std::sqrt(3.0 * 0.03 * 0.03) - 0.03;
  EXPECT_LE(rep.worst_sample_gap, corner_gap + rho);
  EXPECT_GT(rep.worst_sample_gap, 2.0 * rho);
  EXPECT_LE(rep.worst_protrusion, rho);
  // Gaps per sample, against the edge distance.
  for (const Eigen::Vector3d& p : s.points) {
    double gap = 1e9;
    for (std::size_t i = 0; i < res.axis.size(); ++i)
      gap = std::min(gap, std::abs((p - res.axis.centers[i]).norm() - res.axis.radii[i]));
    if (gap <= 2.0 * rho) continue;
    // Distance to the nearest edge: the second smallest distance to a face pair.
    Eigen::Vector3d to_face = size / 2 - p.cwiseAbs();
    std::sort(to_face.data(), to_face.data() + 3);
    EXPECT_LT(std::hypot(to_face[0], to_face[1]), 0.03) << p.transpose() << " gap " << gap;
  }
}

}  // namespace
}  // namespace medial_grasp
