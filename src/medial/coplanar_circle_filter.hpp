#pragma once

// Floating-point filter in front of CGAL's Coplanar_side_of_bounded_circle_3 for the Delaunay
// insertion of medial_axis.cpp (header-only, no CGAL, so that a test can compare it with the exact
// predicate). Epick has static filters for orientation and the in-sphere test but not for this
// predicate (CGAL 5.5 ships one in Filtered_kernel/internal/Static_filters/, commented out of
// Static_filters.h), which the insertion calls for every hull facet coplanar with the new point: the flat,
// axis-aligned faces of a box or of a can's lids (the joggle keeps the coordinate along an
// axis-aligned normal, see joggled()). Measured with callgrind on 10^5 box samples: 27 % of the
// instructions of compute_medial_axis were this predicate's interval arithmetic.
//
// The filter evaluates CGAL's formula (coplanar_side_of_bounded_circleC3: the sign of a 4 x 4
// determinant, a polynomial of the coordinates) in double precision and, along the same expression
// tree, the same polynomial with absolute values at the leaves and additions only (A). For a tree of
// +, -, x of depth d over exact inputs, |fl(P) - P| <= gamma_d A with gamma_d = d u / (1 - d u),
// u = 2^-53 (Higham, Accuracy and Stability of Numerical Algorithms, 2nd ed., section 3.1); the tree
// here has depth 14 (differences 1, squared norms of the spoke rows 4, cross product 3 and its
// squared norm 6, 2 x 2 minors of the row pairs up to 8, their products 9, five additions 14). The
// sign is returned when |fl(P)| > 16 u A-hat: the margin from 14 to 16 covers gamma's denominator and
// the rounding of A-hat itself (at most a factor (1 + u)^14). A-hat below 1e-200 (underflow could
// break the relative error model), overflow and NaN return "undecided".

#include <cmath>
#include <limits>

namespace medial_grasp {
namespace medial_internal {

/// A double and the same node of the absolute-value tree (see the file comment).
struct BoundedDouble {
  /// Floating-point value of the node.
  double v;
  /// Floating-point value of the node in the tree with |leaves| and additions only (>= |v|).
  double a;
};

namespace coplanar_filter_detail {
inline BoundedDouble diff(double x, double y) {  // a leaf: x, y exact inputs
  const double r = x - y;
  return {r, std::abs(r)};
}
inline BoundedDouble add(BoundedDouble x, BoundedDouble y) { return {x.v + y.v, x.a + y.a}; }
inline BoundedDouble sub(BoundedDouble x, BoundedDouble y) { return {x.v - y.v, x.a + y.a}; }
inline BoundedDouble mul(BoundedDouble x, BoundedDouble y) { return {x.v * y.v, x.a * y.a}; }
inline BoundedDouble square_norm(BoundedDouble x, BoundedDouble y, BoundedDouble z) {
  return add(add(mul(x, x), mul(y, y)), mul(z, z));
}
// x * w - y * z
inline BoundedDouble minor2(BoundedDouble x, BoundedDouble y, BoundedDouble z, BoundedDouble w) {
  return sub(mul(x, w), mul(y, z));
}
}  // namespace coplanar_filter_detail

/// Determinant of the 4 x 4 matrix with rows a, b, c, d (Laplace expansion along the first two
/// rows) and its absolute-value tree.
inline BoundedDouble determinant4(const BoundedDouble a[4], const BoundedDouble b[4],
                                  const BoundedDouble c[4], const BoundedDouble d[4]) {
  using namespace coplanar_filter_detail;
  const BoundedDouble s01 = minor2(a[0], a[1], b[0], b[1]);
  const BoundedDouble s02 = minor2(a[0], a[2], b[0], b[2]);
  const BoundedDouble s03 = minor2(a[0], a[3], b[0], b[3]);
  const BoundedDouble s12 = minor2(a[1], a[2], b[1], b[2]);
  const BoundedDouble s13 = minor2(a[1], a[3], b[1], b[3]);
  const BoundedDouble s23 = minor2(a[2], a[3], b[2], b[3]);
  const BoundedDouble c01 = minor2(c[0], c[1], d[0], d[1]);
  const BoundedDouble c02 = minor2(c[0], c[2], d[0], d[2]);
  const BoundedDouble c03 = minor2(c[0], c[3], d[0], d[3]);
  const BoundedDouble c12 = minor2(c[1], c[2], d[1], d[2]);
  const BoundedDouble c13 = minor2(c[1], c[3], d[1], d[3]);
  const BoundedDouble c23 = minor2(c[2], c[3], d[2], d[3]);
  BoundedDouble det = mul(s01, c23);
  det = sub(det, mul(s02, c13));
  det = add(det, mul(s03, c12));
  det = add(det, mul(s12, c03));
  det = sub(det, mul(s13, c02));
  det = add(det, mul(s23, c01));
  return det;
}

/// CGAL's coplanar_side_of_bounded_circleC3(p, q, r, t) for four coplanar points when double
/// arithmetic certifies its sign: +1 when t lies inside the circle through p, q, r
/// (CGAL::ON_BOUNDED_SIDE), -1 outside (ON_UNBOUNDED_SIDE); 0 when the filter cannot decide
/// (the caller then asks the exact predicate; 0 is also the answer for t on the circle).
inline int coplanar_circle_side_filtered(const double p[3], const double q[3], const double r[3],
                                         const double t[3]) {
  using namespace coplanar_filter_detail;
  // CGAL's formula: side_of_bounded_sphere(p, q, r, t + v, t) with v = pq x pr, i.e. the sign of
  // det[pt, |pt|^2; rt, |rt|^2; qt, |qt|^2; v, |v|^2] with xt = x - t.
  const BoundedDouble ptx = diff(p[0], t[0]), pty = diff(p[1], t[1]), ptz = diff(p[2], t[2]);
  const BoundedDouble qtx = diff(q[0], t[0]), qty = diff(q[1], t[1]), qtz = diff(q[2], t[2]);
  const BoundedDouble rtx = diff(r[0], t[0]), rty = diff(r[1], t[1]), rtz = diff(r[2], t[2]);
  const BoundedDouble pqx = diff(q[0], p[0]), pqy = diff(q[1], p[1]), pqz = diff(q[2], p[2]);
  const BoundedDouble prx = diff(r[0], p[0]), pry = diff(r[1], p[1]), prz = diff(r[2], p[2]);
  const BoundedDouble vx = minor2(pqy, pqz, pry, prz);  // pqy * prz - pqz * pry
  const BoundedDouble vy = minor2(pqz, pqx, prz, prx);  // pqz * prx - pqx * prz
  const BoundedDouble vz = minor2(pqx, pqy, prx, pry);  // pqx * pry - pqy * prx
  const BoundedDouble row0[4] = {ptx, pty, ptz, square_norm(ptx, pty, ptz)};
  const BoundedDouble row1[4] = {rtx, rty, rtz, square_norm(rtx, rty, rtz)};
  const BoundedDouble row2[4] = {qtx, qty, qtz, square_norm(qtx, qty, qtz)};
  const BoundedDouble row3[4] = {vx, vy, vz, square_norm(vx, vy, vz)};
  const BoundedDouble det = determinant4(row0, row1, row2, row3);
  constexpr double kErrorFactor = 16.0 * 0.5 * std::numeric_limits<double>::epsilon();  // 16 u
  if (!(det.a >= 1e-200) || !std::isfinite(det.a)) return 0;
  const double bound = kErrorFactor * det.a;
  if (det.v > bound) return 1;
  if (-det.v > bound) return -1;
  return 0;
}

}  // namespace medial_internal
}  // namespace medial_grasp
