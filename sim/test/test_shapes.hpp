#pragma once
// Closed, outward-wound test meshes (object frame O, metres).

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "medial_grasp/perception/triangle_mesh.hpp"

namespace medial_grasp::test {

/// Diameters [m] from `from_mm` to `to_mm` millimetres in `step_mm` steps, for the hand-figure
/// sweeps (largest end face, pinch width).
inline std::vector<double> diameter_sweep(int from_mm, int to_mm, int step_mm) {
  std::vector<double> d;
  for (int mm = from_mm; mm <= to_mm; mm += step_mm) d.push_back(1e-3 * mm);
  return d;
}

/// Cylinder of radius r and height h about the z axis, bottom at z = z0, with `segments` sides.
inline TriangleMesh cylinder_mesh(double r, double h, double z0 = 0.0, int segments = 64) {
  TriangleMesh m;
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * M_PI * i / segments;
    m.vertices.emplace_back(r * std::cos(a), r * std::sin(a), z0);
    m.vertices.emplace_back(r * std::cos(a), r * std::sin(a), z0 + h);
  }
  const int bottom = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0.0, 0.0, z0);
  const int top = bottom + 1;
  m.vertices.emplace_back(0.0, 0.0, z0 + h);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    const int b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * j, t1 = 2 * j + 1;
    m.faces.push_back({b0, b1, t1});
    m.faces.push_back({b0, t1, t0});
    m.faces.push_back({bottom, b1, b0});
    m.faces.push_back({top, t0, t1});
  }
  return m;
}

/// UV sphere of radius r centred at `center`, `rings` latitude bands and `segments` longitudes.
inline TriangleMesh sphere_mesh(double r, const Eigen::Vector3d& center, int rings = 24, int segments = 48) {
  TriangleMesh m;
  m.vertices.push_back(center + Eigen::Vector3d(0, 0, -r));
  for (int i = 1; i < rings; ++i) {
    const double t = M_PI * i / rings - M_PI / 2;
    for (int j = 0; j < segments; ++j) {
      const double a = 2.0 * M_PI * j / segments;
      m.vertices.push_back(center + r * Eigen::Vector3d(std::cos(t) * std::cos(a), std::cos(t) * std::sin(a), std::sin(t)));
    }
  }
  const int north = static_cast<int>(m.vertices.size());
  m.vertices.push_back(center + Eigen::Vector3d(0, 0, r));
  auto v = [&](int ring, int j) { return 1 + (ring - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) {
    m.faces.push_back({0, v(1, j + 1), v(1, j)});
    m.faces.push_back({north, v(rings - 1, j), v(rings - 1, j + 1)});
    for (int i = 1; i + 1 < rings; ++i) {
      m.faces.push_back({v(i, j), v(i, j + 1), v(i + 1, j + 1)});
      m.faces.push_back({v(i, j), v(i + 1, j + 1), v(i + 1, j)});
    }
  }
  return m;
}

/// Axis-aligned box [lo, hi].
inline TriangleMesh box_mesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleMesh m;
  for (int c = 0; c < 8; ++c) {
    m.vertices.emplace_back((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
  }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.faces.push_back({q[0], q[1], q[2]});
    m.faces.push_back({q[0], q[2], q[3]});
  }
  return m;
}

}  // namespace medial_grasp::test

namespace medial_grasp::test {

/// Distance from p to triangle (a, b, c) (Ericson, Real-Time Collision Detection 5.1.5).
inline double point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  }
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

/// Distance from p to the mesh surface (brute force).
inline double mesh_distance(const TriangleMesh& m, const Eigen::Vector3d& p) {
  double best = 1e300;
  for (const auto& f : m.faces) {
    best = std::min(best, point_triangle_distance(p, m.vertices[static_cast<std::size_t>(f[0])],
                                                  m.vertices[static_cast<std::size_t>(f[1])],
                                                  m.vertices[static_cast<std::size_t>(f[2])]));
  }
  return best;
}

/// Distance from p (in the box frame) to an origin-centred box of full extents `size` (0 inside).
inline double box_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& size) {
  const Eigen::Vector3d q = (p.cwiseAbs() - 0.5 * size).cwiseMax(0.0);
  return q.norm();
}

}  // namespace medial_grasp::test
