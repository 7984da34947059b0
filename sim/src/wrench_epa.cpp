#include "wrench_epa.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <utility>

#include <Eigen/QR>
#include <Eigen/SVD>

namespace medial_grasp::detail {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// Support points are accepted while they lie more than kTerminationTolerance * scale beyond the
// nearest facet; facets are visible from a new point beyond kVisibilityTolerance * scale.
constexpr double kTerminationTolerance = 1e-12;
constexpr double kVisibilityTolerance = 1e-13;
constexpr double kDegenerateTolerance = 1e-12;
// Relative joggle of the retries after a numerical failure (expanding_polytope_epsilon_l1).
constexpr double kJoggle = 1e-9;
// Vertex indices are packed 12 bits each into 64-bit ridge keys.
constexpr int kMaxVertices = 4095;

struct Facet {
  std::array<int, 6> v;
  Vector6d normal;
  double offset;  // normal . x = offset on the facet; the interior point has normal . x < offset.
  bool alive;
};

std::uint64_t pack_sorted(std::array<int, 5> idx) {
  std::sort(idx.begin(), idx.end());
  std::uint64_t key = 0;
  for (int i : idx) key = (key << 12) | static_cast<std::uint64_t>(i);
  return key;
}

// Vertex store plus the polytope; Oracle provides support(u) -> (point, identity key).
template <class Oracle>
class Epa {
 public:
  Epa(const Oracle& oracle, double scale) : oracle_(oracle), scale_(scale) {}

  EpaResult run(const std::vector<std::pair<Vector6d, std::uint64_t>>& candidates) {
    EpaResult result;
    if (!initial_simplex(candidates)) return result;
    const double term_tol = kTerminationTolerance * scale_;
    const double vis_tol = kVisibilityTolerance * scale_;
    std::vector<int> visible;
    std::vector<std::pair<std::uint64_t, int>> ridges;
    std::vector<std::array<int, 5>> horizon;
    std::vector<std::uint64_t> subridges;
    for (;;) {
      int best = -1;
      double best_offset = std::numeric_limits<double>::infinity();
      int alive = 0;
      for (int f = 0; f < static_cast<int>(facets_.size()); ++f) {
        if (!facets_[f].alive) continue;
        ++alive;
        if (facets_[f].offset < best_offset) {
          best_offset = facets_[f].offset;
          best = f;
        }
      }
      result.facets = alive;
      result.distance = best_offset;
      const Vector6d u = facets_[best].normal;
      const std::pair<Vector6d, std::uint64_t> s = oracle_.support(u);
      const double h = u.dot(s.first);
      if (h - best_offset <= term_tol) {
        result.outcome = best_offset > 0.0 ? EpaOutcome::kInside : EpaOutcome::kOutside;
        return result;
      }
      if (ids_.count(s.second) != 0) return result;  // a vertex beyond its own polytope: numerics
      if (static_cast<int>(points_.size()) >= kMaxVertices) return result;
      const int q = add_point(s.first, s.second);
      ++result.iterations;

      visible.clear();
      for (int f = 0; f < static_cast<int>(facets_.size()); ++f) {
        if (facets_[f].alive && facets_[f].normal.dot(s.first) - facets_[f].offset > vis_tol) {
          visible.push_back(f);
        }
      }
      ridges.clear();
      for (int f : visible) {
        const auto& v = facets_[f].v;
        for (int omit = 0; omit < 6; ++omit) {
          std::array<int, 5> r{};
          for (int k = 0, j = 0; k < 6; ++k) {
            if (k != omit) r[j++] = v[k];
          }
          ridges.emplace_back(pack_sorted(r), f);
        }
      }
      std::sort(ridges.begin(), ridges.end());
      horizon.clear();
      for (std::size_t i = 0; i < ridges.size();) {
        std::size_t j = i;
        while (j < ridges.size() && ridges[j].first == ridges[i].first) ++j;
        if (j - i == 1) {
          std::array<int, 5> r{};
          std::uint64_t key = ridges[i].first;
          for (int k = 4; k >= 0; --k) {
            r[k] = static_cast<int>(key & 0xFFFu);
            key >>= 12;
          }
          horizon.push_back(r);
        } else if (j - i != 2) {
          return result;
        }
        i = j;
      }
      // The horizon must be a closed 4-manifold: every 4-subset of a horizon ridge in exactly two.
      subridges.clear();
      for (const auto& r : horizon) {
        for (int omit = 0; omit < 5; ++omit) {
          std::array<int, 5> sr{};
          for (int k = 0, j = 0; k < 5; ++k) {
            if (k != omit) sr[j++] = r[k];
          }
          sr[4] = q;
          subridges.push_back(pack_sorted(sr));
        }
      }
      std::sort(subridges.begin(), subridges.end());
      for (std::size_t i = 0; i < subridges.size(); i += 2) {
        if (i + 1 >= subridges.size() || subridges[i] != subridges[i + 1] ||
            (i + 2 < subridges.size() && subridges[i + 2] == subridges[i])) {
          return result;
        }
      }
      for (int f : visible) facets_[f].alive = false;
      for (const auto& r : horizon) {
        if (!add_facet({r[0], r[1], r[2], r[3], r[4], q})) return result;
      }
      if (facets_.size() > 64 && 2 * static_cast<std::size_t>(alive) < facets_.size()) {
        facets_.erase(
            std::remove_if(facets_.begin(), facets_.end(), [](const Facet& f) { return !f.alive; }),
            facets_.end());
      }
    }
  }

 private:
  int add_point(const Vector6d& p, std::uint64_t id) {
    const int index = static_cast<int>(points_.size());
    points_.push_back(p);
    ids_.emplace(id, index);
    return index;
  }

  // Greedy affinely independent simplex of the candidates (largest residual first).
  bool initial_simplex(const std::vector<std::pair<Vector6d, std::uint64_t>>& candidates) {
    if (candidates.size() < 7) return false;
    Vector6d mean = Vector6d::Zero();
    for (const auto& c : candidates) mean += c.first;
    mean /= static_cast<double>(candidates.size());
    std::size_t first = 0;
    double best = -1.0;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const double d = (candidates[i].first - mean).squaredNorm();
      if (d > best) {
        best = d;
        first = i;
      }
    }
    std::vector<std::size_t> chosen{first};
    Eigen::Matrix<double, 6, 6> basis;
    const Vector6d p0 = candidates[first].first;
    for (int k = 0; k < 6; ++k) {
      std::size_t arg = 0;
      double best_res = -1.0;
      Vector6d best_vec = Vector6d::Zero();
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        Vector6d r = candidates[i].first - p0;
        for (int j = 0; j < k; ++j) r -= basis.col(j).dot(r) * basis.col(j);
        const double n = r.norm();
        if (n > best_res) {
          best_res = n;
          arg = i;
          best_vec = r;
        }
      }
      if (best_res <= kDegenerateTolerance * 1e3 * scale_) return false;
      basis.col(k) = best_vec / best_res;
      chosen.push_back(arg);
    }
    interior_.setZero();
    for (std::size_t i : chosen) {
      add_point(candidates[i].first, candidates[i].second);
      interior_ += candidates[i].first;
    }
    interior_ /= 7.0;
    for (int omit = 0; omit < 7; ++omit) {
      std::array<int, 6> v{};
      for (int k = 0, j = 0; k < 7; ++k) {
        if (k != omit) v[j++] = k;
      }
      if (!add_facet(v)) return false;
    }
    return true;
  }

  bool add_facet(const std::array<int, 6>& v) {
    Eigen::Matrix<double, 6, 5> a;
    for (int k = 0; k < 5; ++k) a.col(k) = points_[v[k + 1]] - points_[v[0]];
    const Eigen::HouseholderQR<Eigen::Matrix<double, 6, 5>> qr(a);
    const double r55 = std::abs(qr.matrixQR()(4, 4));
    if (!(r55 > kDegenerateTolerance * scale_)) return false;
    Vector6d n = qr.householderQ() * Vector6d::Unit(5);
    double side = n.dot(points_[v[0]] - interior_);
    if (side < 0.0) {
      n = -n;
      side = -side;
    }
    if (!(side > kDegenerateTolerance * scale_)) return false;
    facets_.push_back(Facet{v, n, n.dot(points_[v[0]]), true});
    return true;
  }

  const Oracle& oracle_;
  double scale_;
  std::vector<Vector6d> points_;
  std::unordered_map<std::uint64_t, int> ids_;
  std::vector<Facet> facets_;
  Vector6d interior_ = Vector6d::Zero();
};

struct L1Oracle {
  const WrenchMatrix& w;
  std::pair<Vector6d, std::uint64_t> support(const Vector6d& u) const {
    Eigen::Index arg = 0;
    (u.transpose() * w).maxCoeff(&arg);
    return {w.col(arg), static_cast<std::uint64_t>(arg)};
  }
};

struct LinfOracle {
  const std::vector<WrenchMatrix>& sets;
  std::uint64_t base;
  std::pair<Vector6d, std::uint64_t> support(const Vector6d& u) const {
    Vector6d sum = Vector6d::Zero();
    std::uint64_t key = 0;
    for (const WrenchMatrix& s : sets) {
      Eigen::Index arg = 0;
      (u.transpose() * s).maxCoeff(&arg);
      sum += s.col(arg);
      key = key * base + static_cast<std::uint64_t>(arg);
    }
    return {sum, key};
  }
};

}  // namespace

int affine_rank(const WrenchMatrix& points, double relative_tolerance) {
  if (points.cols() < 2) return 0;
  const WrenchMatrix centred = points.colwise() - points.rowwise().mean();
  const Eigen::JacobiSVD<WrenchMatrix> svd(centred);
  const auto& s = svd.singularValues();
  if (!(s(0) > 0.0)) return 0;
  int rank = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (s(i) > relative_tolerance * s(0)) ++rank;
  }
  return rank;
}

namespace {

EpaResult epa_l1(const WrenchMatrix& wrenches, double scale) {
  std::vector<std::pair<Vector6d, std::uint64_t>> candidates;
  candidates.reserve(static_cast<std::size_t>(wrenches.cols()));
  for (Eigen::Index i = 0; i < wrenches.cols(); ++i) {
    candidates.emplace_back(wrenches.col(i), static_cast<std::uint64_t>(i));
  }
  const L1Oracle oracle{wrenches};
  Epa<L1Oracle> epa(oracle, scale);
  return epa.run(candidates);
}

}  // namespace

EpaResult expanding_polytope_epsilon_l1(const WrenchMatrix& wrenches) {
  const double scale = wrenches.cols() > 0 ? wrenches.colwise().norm().maxCoeff() : 0.0;
  if (!(scale > 0.0)) return {};
  EpaResult result = epa_l1(wrenches, scale);
  // Wrench sets of contact patches hold many nearly coplanar points (pads flush with a face), which
  // can break the horizon. As qhull's QJ does, retry with the points joggled: each coordinate moved
  // by at most kJoggle * scale (a deterministic pseudo-random pattern), which moves every facet, and
  // so epsilon, by at most sqrt(6) * kJoggle * scale.
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  for (double joggle : {kJoggle, 10.0 * kJoggle}) {
    if (result.outcome != EpaOutcome::kFailed) break;
    WrenchMatrix moved = wrenches;
    for (Eigen::Index i = 0; i < moved.size(); ++i) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      const double unit = static_cast<double>(state >> 11) * (2.0 / 9007199254740992.0) - 1.0;
      moved.data()[i] += joggle * scale * unit;
    }
    const int joggles = result.joggles + 1;
    result = epa_l1(moved, scale);
    result.joggles = joggles;
  }
  return result;
}

EpaResult expanding_polytope_epsilon_linf(const std::vector<WrenchMatrix>& per_contact) {
  if (per_contact.empty()) return {};
  std::uint64_t base = 1;
  double scale = 0.0;
  for (const WrenchMatrix& s : per_contact) {
    if (s.cols() < 1) return {};
    base = std::max<std::uint64_t>(base, static_cast<std::uint64_t>(s.cols()));
    scale += s.colwise().norm().maxCoeff();
  }
  // Keys are mixed-radix numbers with one digit per contact; they must fit in 64 bits.
  double bits = static_cast<double>(per_contact.size()) * std::log2(static_cast<double>(base));
  if (bits > 63.0 || !(scale > 0.0)) return {};
  // Candidates: the sum of every contact's first edge, and that sum with one contact's edge
  // changed; their affine hull is the affine hull of the whole Minkowski sum.
  Vector6d s0 = Vector6d::Zero();
  for (const WrenchMatrix& s : per_contact) s0 += s.col(0);
  std::vector<std::pair<Vector6d, std::uint64_t>> candidates{{s0, 0}};
  std::uint64_t weight = 1;
  for (std::size_t c = per_contact.size(); c-- > 0;) {
    const WrenchMatrix& s = per_contact[c];
    for (Eigen::Index j = 1; j < s.cols(); ++j) {
      candidates.emplace_back(s0 + s.col(j) - s.col(0), weight * static_cast<std::uint64_t>(j));
    }
    weight *= base;
  }
  const LinfOracle oracle{per_contact, base};
  Epa<LinfOracle> epa(oracle, scale);
  return epa.run(candidates);
}

}  // namespace medial_grasp::detail
