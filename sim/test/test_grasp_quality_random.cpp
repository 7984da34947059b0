// The fast path (rank check + expanding-polytope search) against the qhull reference on thousands
// of seeded random contact sets (issue 6: "Keep qhull as the reference the fast path is tested
// against").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "medial_grasp/interfaces/sanitizer_build.hpp"
#include "medial_grasp/sim/grasp_quality.hpp"
#include "../src/wrench_epa.hpp"

namespace medial_grasp {
namespace {

struct RandomSet {
  std::vector<Contact> contacts;
  Eigen::Vector3d com;
  double r_max;
};

// Contacts on a sphere or a box (alternating), 3..12 of them; one set in four has its normals
// tilted off the surface normal by up to ~0.3 rad, as merged or noisy contacts are.
RandomSet random_set(std::mt19937& rng, int index) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g;
  std::uniform_int_distribution<int> count(3, 12);
  RandomSet s;
  const int n = count(rng);
  const Eigen::Vector3d centre(u(rng), u(rng), u(rng));
  if (index % 2 == 0) {
    const double r = 0.02 + 0.1 * (u(rng) + 1.0);
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d d = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
      Contact c;
      c.position = centre + r * d;
      c.normal = -d;
      s.contacts.push_back(c);
    }
    s.r_max = r;
  } else {
    const Eigen::Vector3d half(0.01 + 0.05 * (u(rng) + 1.0), 0.01 + 0.05 * (u(rng) + 1.0),
                               0.01 + 0.05 * (u(rng) + 1.0));
    std::uniform_int_distribution<int> face(0, 5);
    for (int k = 0; k < n; ++k) {
      const int f = face(rng);
      const int axis = f / 2;
      const double sign = f % 2 == 0 ? 1.0 : -1.0;
      Eigen::Vector3d p(u(rng) * half.x(), u(rng) * half.y(), u(rng) * half.z());
      p(axis) = sign * half(axis);
      Contact c;
      c.position = centre + p;
      c.normal = Eigen::Vector3d::Zero();
      c.normal(axis) = -sign;
      s.contacts.push_back(c);
    }
    s.r_max = half.norm();
  }
  if (index % 4 == 1 || index % 4 == 2) {
    for (Contact& c : s.contacts)
      c.normal = (c.normal + 0.3 * Eigen::Vector3d(g(rng), g(rng), g(rng))).normalized();
  }
  s.com = centre + 0.2 * s.r_max * Eigen::Vector3d(u(rng), u(rng), u(rng));
  return s;
}

TEST(GraspQualityRandom, FastPathMatchesQhullOnRandomSets) {
  std::mt19937 rng(20261214);
  // 600 sets here (150 in the sanitizer build, where qhull and the fast path run about 10x
  // slower); grasp_quality_bench compares many more (see the README's results).
  constexpr int kSets = full_or_sanitized(600, 150);
  int force_closure = 0;
  int not_force_closure = 0;
  int epa_failed = 0;
  double worst = 0.0;
  for (int i = 0; i < kSets; ++i) {
    const RandomSet s = random_set(rng, i);
    QualityOptions options;
    options.compute_linf = false;
    const GraspQuality fast = evaluate_grasp_quality(s.contacts, s.com, s.r_max, options);
    const GraspQuality ref = evaluate_grasp_quality_qhull(s.contacts, s.com, s.r_max, options);
    const double err = std::abs(fast.epsilon - ref.epsilon) / std::max(ref.epsilon, 1e-3);
    worst = std::max(worst, err);
    EXPECT_LE(err, 1e-6) << "set " << i << ": fast " << fast.epsilon << " qhull " << ref.epsilon
                         << " contacts " << s.contacts.size();
    EXPECT_EQ(fast.force_closure, ref.force_closure) << "set " << i;
    (ref.force_closure ? force_closure : not_force_closure)++;
    const auto w = contact_wrenches(s.contacts, s.com, s.r_max, options);
    if (detail::affine_rank(w) == 6 &&
        detail::expanding_polytope_epsilon_l1(w).outcome == detail::EpaOutcome::kFailed) {
      ++epa_failed;
    }
  }
  std::printf(
      "random sets: %d force closure, %d not; worst relative error %.3g; EPA fell back to "
      "qhull %d times\n",
      force_closure, not_force_closure, worst, epa_failed);
  EXPECT_GT(force_closure, kSets / 5);
  EXPECT_GT(not_force_closure, kSets / 10);
  EXPECT_LE(epa_failed, kSets / 100);
}

}  // namespace
}  // namespace medial_grasp
