// The floating-point filter of the coplanar in-circle predicate (coplanar_circle_filter.hpp) against
// CGAL's exact predicate: it may only answer when it agrees, it must leave the exactly cocircular
// case to the exact predicate, and it must decide generic and joggled-grid configurations (else it
// would only add cost).

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "../coplanar_circle_filter.hpp"

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Coords = std::array<double, 3>;

int exact_side(const Coords& p, const Coords& q, const Coords& r, const Coords& t) {
  const auto pt = [](const Coords& c) { return K::Point_3(c[0], c[1], c[2]); };
  return static_cast<int>(K().coplanar_side_of_bounded_circle_3_object()(pt(p), pt(q), pt(r), pt(t)));
}

int filtered_side(const Coords& p, const Coords& q, const Coords& r, const Coords& t) {
  return medial_grasp::medial_internal::coplanar_circle_side_filtered(p.data(), q.data(), r.data(), t.data());
}

// Four points of a plane through `origin` spanned by unit vectors u, v, at plane coordinates (a, b).
Coords on_plane(const Coords& origin, const Coords& u, const Coords& v, double a, double b) {
  return {origin[0] + a * u[0] + b * v[0], origin[1] + a * u[1] + b * v[1], origin[2] + a * u[2] + b * v[2]};
}

TEST(CoplanarCircleFilter, AgreesWithTheExactPredicateOnNearlyCocircularPoints) {
  // A unit-spaced grid square (cocircular) in an axis plane, the fourth point moved off the circle
  // by 2^-k for k = 0..60: from clear cases down to below double resolution.
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> coord(-0.2, 0.2);
  int decided = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double z = coord(gen), x0 = coord(gen), y0 = coord(gen), h = 1e-4 * (1.0 + trial);
    for (int k = 0; k <= 60; ++k) {
      const double d = std::ldexp(h, -k) * (trial % 2 == 0 ? 1.0 : -1.0);
      const Coords p{x0, y0, z}, q{x0 + h, y0, z}, r{x0, y0 + h, z}, t{x0 + h + d, y0 + h, z};
      const int f = filtered_side(p, q, r, t);
      if (f != 0) {
        ++decided;
        ASSERT_EQ(f, exact_side(p, q, r, t)) << "trial " << trial << " k " << k;
      }
    }
  }
  EXPECT_GT(decided, 0);
}

TEST(CoplanarCircleFilter, LeavesExactlyCocircularPointsToTheExactPredicate) {
  // The corners of an axis-aligned rectangle are exactly cocircular; with these coordinates the
  // rounded determinant is not zero (without the error bound the filter would answer -1).
  const double x0 = -0.0123, x1 = 0.0456, y0 = 0.0789, y1 = -0.01, z = 0.3;
  const Coords p{x0, y0, z}, q{x1, y0, z}, r{x0, y1, z}, t{x1, y1, z};
  ASSERT_EQ(exact_side(p, q, r, t), 0);
  EXPECT_EQ(filtered_side(p, q, r, t), 0);
}

TEST(CoplanarCircleFilter, DecidesGenericPointsOfTiltedPlanesAsTheExactPredicate) {
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int decided = 0;
  constexpr int kTrials = 20000;
  for (int trial = 0; trial < kTrials; ++trial) {
    Coords u{unit(gen), unit(gen), unit(gen)}, w{unit(gen), unit(gen), unit(gen)};
    const double nu = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    for (double& c : u) c /= nu;
    const double dot = u[0] * w[0] + u[1] * w[1] + u[2] * w[2];
    Coords v{w[0] - dot * u[0], w[1] - dot * u[1], w[2] - dot * u[2]};
    const double nv = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (double& c : v) c /= nv;
    const Coords o{unit(gen), unit(gen), unit(gen)};
    const Coords p = on_plane(o, u, v, unit(gen), unit(gen)), q = on_plane(o, u, v, unit(gen), unit(gen));
    const Coords r = on_plane(o, u, v, unit(gen), unit(gen)), t = on_plane(o, u, v, unit(gen), unit(gen));
    const int f = filtered_side(p, q, r, t);
    if (f == 0) continue;
    ++decided;
    ASSERT_EQ(f, exact_side(p, q, r, t)) << "trial " << trial;
  }
  EXPECT_GT(decided, kTrials * 99 / 100);
}

TEST(CoplanarCircleFilter, DecidesJoggledGridSquaresOfAnAxisPlane) {
  // The box faces of the medial axis input: grid samples at spacing rho in z = const, the in-plane
  // coordinates joggled by up to 1e-8 rho (MedialAxisOptions::joggle), so that a grid square is
  // nearly but not exactly cocircular.
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> jog(-1e-8, 1e-8);
  const double rho = 2.56e-4, z = 0.1;
  int decided = 0, total = 0;
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) {
      const double x = -0.04 + i * rho, y = -0.03 + j * rho;
      auto at = [&](double a, double b) {
        return Coords{x + a * rho + jog(gen) * rho, y + b * rho + jog(gen) * rho, z};
      };
      const Coords p = at(0, 0), q = at(1, 0), r = at(0, 1), t = at(1, 1);
      const int ex = exact_side(p, q, r, t);
      if (ex == 0) continue;
      ++total;
      const int f = filtered_side(p, q, r, t);
      if (f == 0) continue;
      ++decided;
      ASSERT_EQ(f, ex) << i << " " << j;
    }
  EXPECT_GT(decided, total * 99 / 100);
}

}  // namespace
