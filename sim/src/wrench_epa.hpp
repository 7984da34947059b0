#pragma once

#include <vector>

#include <Eigen/Core>

namespace medial_grasp::detail {

/// 6 x n matrix of wrenches (force; torque / r_max), one per column.
using WrenchMatrix = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// Outcome of the expanding-polytope search.
enum class EpaOutcome {
  kInside,   ///< The origin is inside; `distance` is the exact distance to the hull boundary.
  kOutside,  ///< A separating hyperplane was found (or the origin lies on the boundary): epsilon 0.
  kFailed    ///< Numerical trouble (degenerate facet, broken horizon): use the qhull reference.
};

/// Result of expanding_polytope_epsilon_*.
struct EpaResult {
  EpaOutcome outcome = EpaOutcome::kFailed;
  /// Signed distance from the origin to the nearest facet of the final polytope; equals the L1 /
  /// L-infinity epsilon when outcome == kInside.
  double distance = 0.0;
  /// Support points added after the initial simplex.
  int iterations = 0;
  /// Facets of the final polytope.
  int facets = 0;
  /// Retries with joggled points it took (0: the points as given; L1 only).
  int joggles = 0;
};

/// Affine rank of the columns of `points` (SVD of the centred matrix, relative tolerance
/// `relative_tolerance` of the largest singular value).
int affine_rank(const WrenchMatrix& points, double relative_tolerance = 1e-10);

/// Exact distance from the origin to the boundary of conv(columns of `wrenches`) by an
/// expanding-polytope search (EPA): a simplex of the wrenches around their interior is grown, facet
/// nearest the origin first, by the support point h(u) = max_i u.w_i in that facet's normal, until
/// the nearest facet supports the hull (h(u) - d <= tolerance * scale). Only facets near the origin
/// are built. Precondition: affine rank 6 (otherwise kFailed or kOutside).
EpaResult expanding_polytope_epsilon_l1(const WrenchMatrix& wrenches);

/// Same for the Minkowski sum of the per-contact edge sets (the L-infinity wrench space of Ferrari
/// and Canny): the support point is the sum of the per-contact support points, so the 8^k sum
/// points are never enumerated. `per_contact` holds one 6 x m matrix per contact.
EpaResult expanding_polytope_epsilon_linf(const std::vector<WrenchMatrix>& per_contact);

}  // namespace medial_grasp::detail
