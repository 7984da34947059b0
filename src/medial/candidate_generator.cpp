// Candidate grasps from the structures of the sliced medial axis (paper §II-D, heuristics 1-7).
#include "medial_grasp/medial/candidate_generator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "medial_grasp/medial/grasp_frame.hpp"

namespace medial_grasp {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// What heuristic 7 measures for a candidate.
enum class GraspWidth {
  kAcross,   ///< The object's width across the approach, against HandSpec::largest_ball_diameter.
  kRimWall,  ///< A rim grasp: the local wall thickness at Pt.
  kEndFace,  ///< A grasp along the axis onto an end face: against HandSpec::end_face_limit().
};

/// One (Pd, Pt, Pr, Pp) before the d_back expansion and the size filter.
struct Proto {
  Eigen::Vector3d approach;
  Eigen::Vector3d target;
  /// Point the width of heuristic 7 is measured through (the structure's centre for rings).
  Eigen::Vector3d width_point;
  double roll = 0.0;
  std::string preshape;
  Heuristic heuristic = Heuristic::kPreferenceDirection;
  int slice = -1;
  std::vector<int> clusters;
  /// What heuristic 7 measures the width of and compares it with.
  GraspWidth width = GraspWidth::kAcross;
  /// Half thickness of the slab the structure was sliced from, along the slicing axis [m]: the
  /// width is the largest over the lines through width_point and width_point +- width_slab (a
  /// line exactly in a face plane, e.g. the top slice of a rim, sees no hit).
  Eigen::Vector3d width_slab = Eigen::Vector3d::Zero();
  /// A flat top grasp (CandidateGeneratorOptions::flat_top_grasps): pinched by its width across
  /// the fingers against HandSpec::flat_pinch_width, not by its depth along the approach.
  bool flat_top = false;
};

double wrap_angle(double a) {
  a = std::fmod(a, 2.0 * M_PI);
  if (a < 0.0) a += 2.0 * M_PI;
  if (a >= 2.0 * M_PI - 1e-12) a = 0.0;
  return a;
}

double angle_between(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double c = a.normalized().dot(b.normalized());
  return std::acos(std::clamp(c, -1.0, 1.0));
}

/// Fewest structure centres an axis is fitted through. A line through two centres has no
/// redundancy: one centre off by a sampling cell tilts it by atan(rho / spacing), 45 degrees at
/// the paper's settings (the detergent's cap, issue 10).
constexpr std::size_t kMinAxisCentres = 3;

/// Principal direction of a few points, oriented along `hint`; `hint` when there are fewer than
/// kMinAxisCentres or they coincide.
Eigen::Vector3d fit_axis(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& hint) {
  if (pts.size() < kMinAxisCentres) return hint;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  if (cov.trace() < 1e-12) return hint;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  Eigen::Vector3d axis = solver.eigenvectors().col(2).normalized();
  if (axis.dot(hint) < 0.0) axis = -axis;
  return axis;
}

class Generator {
 public:
  Generator(const MedialAxis& axis, const SliceAnalysis& analysis, const HandSpec& hand,
            const MeshQuery* mesh, const CandidateGeneratorOptions& options)
      : analysis_(analysis), hand_(hand), mesh_(mesh), o_(options), frame_(analysis.frame) {
    (void)axis;  // radii are not needed by the rules; kept for the signature's contract
    rho_ = analysis.rho;
    match_ = o_.match_distance_factor * rho_;
    preshape_ = o_.preshape.empty() ? hand_.default_preshape : o_.preshape;
    for (std::size_t i = 0; i < analysis_.slices.size(); ++i) {
      position_of_index_[analysis_.slices[i].index] = static_cast<int>(i);
      suppressed_.emplace_back(analysis_.slices[i].clusters.size(), 0);
    }
  }

  std::vector<Proto> run() {
    if (o_.two_clusters) two_clusters();
    for (std::size_t s = 0; s < analysis_.slices.size(); ++s) {
      const Slice& slice = analysis_.slices[s];
      for (std::size_t c = 0; c < slice.clusters.size(); ++c) {
        if (suppressed_[s][c]) continue;
        switch (slice.clusters[c].structure) {
          case SliceStructure::kPreferenceDirection:
            if (o_.preference_direction) preference_direction(s, c);
            break;
          case SliceStructure::kStar:
            if (o_.star) star(s, c);
            break;
          case SliceStructure::kSymmetryAxisElement:
            if (o_.symmetry_axis) axis_structure(s, c, Heuristic::kSymmetryAxis);
            break;
          case SliceStructure::kCircle:
            if (o_.circle) axis_structure(s, c, Heuristic::kCircle);
            break;
          default:
            break;
        }
      }
    }
    if (o_.top_bottom && !analysis_.slices.empty()) {
      top_bottom(true);
      top_bottom(false);
    }
    return std::move(protos_);
  }

 private:
  Eigen::Vector3d at(int s, const Eigen::Vector2d& q) const {
    return frame_.to_object(q, analysis_.slices[s].index);
  }

  void emit(const Eigen::Vector3d& approach, const Eigen::Vector3d& target,
            const Eigen::Vector3d& width_point, double roll, const std::string& preshape,
            Heuristic h, int s, std::vector<int> clusters, GraspWidth width = GraspWidth::kAcross) {
    if (!approach.allFinite() || approach.norm() < 1e-9 || !target.allFinite()) return;
    Proto p;
    p.approach = approach.normalized();
    p.target = target;
    p.width_point = width_point;
    p.roll = wrap_angle(roll);
    p.preshape = preshape;
    p.heuristic = h;
    p.slice = s < 0 ? -1 : analysis_.slices[s].index;
    p.clusters = std::move(clusters);
    p.width = width;
    p.width_slab = 0.25 * frame_.spacing * frame_.axis;
    protos_.push_back(std::move(p));
  }

  /// Emits the wrapping rolls for finger direction `finger` (plus offsets, optional quarter-turn
  /// cross roll, optional flips).
  void emit_rolls(const Eigen::Vector3d& approach, const Eigen::Vector3d& target,
                  const Eigen::Vector3d& width_point, const Eigen::Vector3d& finger, bool cross,
                  Heuristic h, int s, const std::vector<int>& clusters) {
    if (approach.norm() < 1e-9) return;
    const double base = roll_for_finger_direction(approach, finger);
    std::vector<double> rolls;
    const bool offsets = h == Heuristic::kPreferenceDirection || h == Heuristic::kStar ||
                         h == Heuristic::kTwoClusters;
    if (offsets) {
      for (double off : o_.wrap_roll_offsets) rolls.push_back(base + off);
    } else {
      rolls.push_back(base);
    }
    if (cross) rolls.push_back(base + M_PI / 2.0);
    const std::size_t n = rolls.size();
    if (o_.flip_rolls) {
      for (std::size_t i = 0; i < n; ++i) rolls.push_back(rolls[i] + M_PI);
    }
    for (double r : rolls) emit(approach, target, width_point, r, preshape_, h, s, clusters);
  }

  /// Whether an approach of heuristics 1 and 2 gets the cross roll (tilted: towards a vertex of an
  /// adjacent plane).
  bool cross_for(bool tilted) const { return o_.cross_rolls && (!tilted || o_.cross_rolls_on_tilted); }

  Eigen::Vector3d wrap_finger(const Eigen::Vector3d& structure_axis,
                              const Eigen::Vector3d& approach) const {
    Eigen::Vector3d f = structure_axis.cross(approach.normalized());
    if (f.norm() < 1e-9) return roll_reference(approach);
    return f.normalized();
  }

  /// The two "branching vertices" of a preference-direction cluster (or its chain ends).
  static bool pd_vertices(const Cluster& c, Eigen::Vector2d* v1, Eigen::Vector2d* v2) {
    if (c.structure != SliceStructure::kPreferenceDirection) return false;
    if (c.branching_vertices.size() == 2) {
      *v1 = c.branching_vertices[0];
      *v2 = c.branching_vertices[1];
      return true;
    }
    if (c.chain_ends.size() == 2) {
      // A chain has no branching vertices to stand for the ends of its central sheet. Its
      // direction is the principal axis of its points; the vertices are its two ends projected
      // onto that axis through the CoG, so that a bent chain (an H whose spikes into obtuse or
      // rounded corners the object-angle floor removed: central sheet plus two spikes) is
      // approached along its central sheet, not along the line between two spike tips.
      double sxx = 0.0, syy = 0.0, sxy = 0.0;
      for (const auto& p : c.points) {
        const Eigen::Vector2d d = p - c.cog;
        sxx += d.x() * d.x();
        syy += d.y() * d.y();
        sxy += d.x() * d.y();
      }
      const double theta = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
      const Eigen::Vector2d u(std::cos(theta), std::sin(theta));
      *v1 = c.cog + u * u.dot(c.chain_ends[0] - c.cog);
      *v2 = c.cog + u * u.dot(c.chain_ends[1] - c.cog);
      return true;
    }
    return false;
  }

  template <typename Fn>
  void for_neighbors(int s, int window, Fn fn) const {
    const int index = analysis_.slices[s].index;
    for (int d = -window; d <= window; ++d) {
      if (d == 0) continue;
      auto it = position_of_index_.find(index + d);
      if (it != position_of_index_.end()) fn(it->second);
    }
  }

  // §II-D.1
  void emit_pd(int s, const std::vector<int>& clusters, const Eigen::Vector2d& v1,
               const Eigen::Vector2d& v2, Heuristic h, bool tilted, int c_index) {
    const Eigen::Vector3d p1 = at(s, v1);
    const Eigen::Vector3d p2 = at(s, v2);
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> a1{{p2 - p1, p1}};
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> a2{{p1 - p2, p2}};
    if (tilted) {
      for_neighbors(s, o_.adjacent_planes, [&](int n) {
        for (const Cluster& other : analysis_.slices[n].clusters) {
          Eigen::Vector2d w1, w2;
          if (!pd_vertices(other, &w1, &w2)) continue;
          if ((w1 - v1).norm() + (w2 - v2).norm() > (w1 - v2).norm() + (w2 - v1).norm()) {
            std::swap(w1, w2);
          }
          if ((w1 - v1).norm() > match_ || (w2 - v2).norm() > match_) continue;
          a1.emplace_back(at(n, w2) - p1, p1);
          a2.emplace_back(at(n, w1) - p2, p2);
        }
      });
    }
    (void)c_index;
    for (const auto* list : {&a1, &a2}) {
      for (std::size_t k = 0; k < list->size(); ++k) {
        const auto& [approach, target] = (*list)[k];
        emit_rolls(approach, target, target, wrap_finger(frame_.axis, approach), cross_for(k > 0),
                   h, s, clusters);
      }
    }
  }

  void preference_direction(int s, int c) {
    Eigen::Vector2d v1, v2;
    if (!pd_vertices(analysis_.slices[s].clusters[c], &v1, &v2)) return;
    emit_pd(s, {c}, v1, v2, Heuristic::kPreferenceDirection, true, c);
  }

  /// End points and lengths of the spikes of a star's first branching vertex.
  static void star_spikes(const Cluster& cl, std::vector<Eigen::Vector2d>* ends,
                          std::vector<double>* lengths) {
    const Eigen::Vector2d b = cl.branching_vertices[0];
    for (const Spike& sp : cl.spikes) {
      if (sp.branch != 0) continue;
      if ((cl.points[sp.end_vertex] - b).norm() < 1e-9) continue;
      ends->push_back(cl.points[sp.end_vertex]);
      lengths->push_back(sp.length);
    }
  }

  /// The means of CandidateGeneratorOptions::star_symmetry_over_adjacent_planes, in place: `dirs`
  /// (unit) and `lengths` of the star with branching vertex `b` in plane s.
  void average_star_spikes(int s, const Eigen::Vector2d& b, std::vector<Eigen::Vector2d>* dirs,
                           std::vector<double>* lengths) const {
    const std::size_t m = dirs->size();
    std::vector<Eigen::Vector2d> dir_sum = *dirs;
    std::vector<double> length_sum = *lengths;
    std::vector<int> n(m, 1);
    for_neighbors(s, o_.adjacent_planes, [&](int p) {
      for (const Cluster& other : analysis_.slices[p].clusters) {
        if (other.structure != SliceStructure::kStar || other.branching_vertices.empty()) continue;
        const Eigen::Vector2d other_b = other.branching_vertices[0];
        if ((other_b - b).norm() > match_) continue;
        std::vector<Eigen::Vector2d> ends;
        std::vector<double> other_lengths;
        star_spikes(other, &ends, &other_lengths);
        if (ends.size() != m) continue;
        std::vector<std::size_t> match(m);
        std::set<std::size_t> used;
        for (std::size_t k = 0; k < m; ++k) {
          const Eigen::Vector2d d = (ends[k] - other_b).normalized();
          std::size_t best = 0;
          for (std::size_t q = 1; q < m; ++q) {
            if (d.dot((*dirs)[q]) > d.dot((*dirs)[best])) best = q;
          }
          match[k] = best;
          used.insert(best);
        }
        if (used.size() != m) continue;
        for (std::size_t k = 0; k < m; ++k) {
          dir_sum[match[k]] += (ends[k] - other_b).normalized();
          length_sum[match[k]] += other_lengths[k];
          ++n[match[k]];
        }
      }
    });
    for (std::size_t k = 0; k < m; ++k) {
      if (dir_sum[k].norm() > 1e-9) (*dirs)[k] = dir_sum[k].normalized();
      (*lengths)[k] = length_sum[k] / n[k];
    }
  }

  // §II-D.2
  void star(int s, int c) {
    const Cluster& cl = analysis_.slices[s].clusters[c];
    if (cl.branching_vertices.empty()) return;
    const Eigen::Vector2d b = cl.branching_vertices[0];
    std::vector<Eigen::Vector2d> ends;
    std::vector<double> lengths;
    star_spikes(cl, &ends, &lengths);
    const std::size_t m = ends.size();
    if (m == 0) return;
    std::vector<Eigen::Vector2d> dirs;
    for (const auto& e : ends) dirs.push_back((e - b).normalized());
    auto similar_length = [&](double a, double bb) {
      return std::abs(a - bb) <= o_.star_symmetry_length_tolerance * std::max(a, bb);
    };
    if (m == 3) {
      std::vector<Eigen::Vector2d> sym_dirs = dirs;
      std::vector<double> sym_lengths = lengths;
      if (o_.star_symmetry_over_adjacent_planes) average_star_spikes(s, b, &sym_dirs, &sym_lengths);
      std::vector<int> axes;
      for (int k = 0; k < 3; ++k) {
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        if (std::abs(angle_between(sym_dirs[k], sym_dirs[i]) -
                     angle_between(sym_dirs[k], sym_dirs[j])) < o_.star_symmetry_angle_tolerance &&
            similar_length(sym_lengths[i], sym_lengths[j])) {
          axes.push_back(k);
        }
      }
      if (axes.size() == 1) {
        // Symmetric about exactly one spike: a preference direction along it.
        emit_pd(s, {c}, ends[axes[0]], b, Heuristic::kStar, false, c);
        return;
      }
    }
    if (m == 4) {
      std::vector<int> order{0, 1, 2, 3};
      std::sort(order.begin(), order.end(), [&](int a, int bb) {
        return std::atan2(dirs[a].y(), dirs[a].x()) < std::atan2(dirs[bb].y(), dirs[bb].x());
      });
      const auto& d0 = dirs[order[0]];
      const auto& d1 = dirs[order[1]];
      const auto& d2 = dirs[order[2]];
      const auto& d3 = dirs[order[3]];
      const double tol = o_.square_angle_tolerance;
      const bool antiparallel = angle_between(d0, -d2) < tol && angle_between(d1, -d3) < tol;
      const bool mirror = std::abs(angle_between(d0, d1) - angle_between(d0, d3)) < tol &&
                          std::abs(angle_between(d1, d0) - angle_between(d1, d2)) < tol;
      bool lengths_equal = true;
      for (std::size_t i = 1; i < 4; ++i) lengths_equal &= similar_length(lengths[0], lengths[i]);
      if (antiparallel && mirror && lengths_equal) {
        const Eigen::Vector3d target = at(s, b);
        for (int k = 0; k < 4; ++k) {
          const Eigen::Vector2d u = (dirs[order[k]] + dirs[order[(k + 1) % 4]]).normalized();
          const Eigen::Vector3d approach = -frame_.direction_to_object(u);
          emit_rolls(approach, target, target, wrap_finger(frame_.axis, approach), o_.cross_rolls,
                     Heuristic::kStar, s, {c});
        }
        return;
      }
    }
    // One approach per spike, from its end towards the branching vertex (plus tilted ones towards
    // the branching vertices of stars in adjacent planes).
    std::vector<std::pair<int, Eigen::Vector2d>> centers{{s, b}};
    for_neighbors(s, o_.adjacent_planes, [&](int n) {
      for (const Cluster& other : analysis_.slices[n].clusters) {
        if (other.structure != SliceStructure::kStar || other.branching_vertices.empty()) continue;
        if ((other.branching_vertices[0] - b).norm() <= match_) {
          centers.emplace_back(n, other.branching_vertices[0]);
        }
      }
    });
    for (const auto& e : ends) {
      const Eigen::Vector3d target = at(s, e);
      for (const auto& [n, center] : centers) {
        const Eigen::Vector3d approach = at(n, center) - target;
        emit_rolls(approach, target, target, wrap_finger(frame_.axis, approach), cross_for(n != s),
                   Heuristic::kStar, s, {c});
      }
    }
  }

  /// Axis through the centres (Cluster::center: the fitted ring centre of a circle, else the CoG)
  /// of same-class clusters in adjacent planes (heuristics 3, 4, 6).
  Eigen::Vector3d structure_axis(int s, int c, int window, const Eigen::Vector3d& hint) const {
    const Cluster& cl = analysis_.slices[s].clusters[c];
    const SliceStructure kind = cl.structure;
    std::vector<Eigen::Vector3d> pts{at(s, cl.center)};
    for_neighbors(s, window, [&](int n) {
      double best = std::numeric_limits<double>::infinity();
      Eigen::Vector3d best_point = Eigen::Vector3d::Zero();
      for (const Cluster& other : analysis_.slices[n].clusters) {
        if (other.structure != kind) continue;
        const double d = (other.center - cl.center).norm();
        if (d <= match_ && d < best) {
          best = d;
          best_point = at(n, other.center);
        }
      }
      if (std::isfinite(best)) pts.push_back(best_point);
    });
    return fit_axis(pts, hint);
  }

  /// The cluster point whose direction from the cluster's centre (Cluster::center) is closest to
  /// `w` (3-D, on the slice).
  Eigen::Vector3d ring_point(int s, const Cluster& cl, const Eigen::Vector3d& w) const {
    const Eigen::Vector3d center = at(s, cl.center);
    double best = -2.0;
    Eigen::Vector3d best_point = center;
    for (const auto& q : cl.points) {
      const Eigen::Vector3d p = at(s, q);
      const Eigen::Vector3d d = p - center;
      if (d.norm() < 1e-12) continue;
      const double c = d.normalized().dot(w);
      if (c > best) {
        best = c;
        best_point = p;
      }
    }
    return best_point;
  }

  /// Median distance of a ring's points from its centre [m].
  static double ring_radius(const Cluster& cl) {
    std::vector<double> r;
    for (const auto& q : cl.points) r.push_back((q - cl.center).norm());
    if (r.empty()) return 0.0;
    std::nth_element(r.begin(), r.begin() + static_cast<long>(r.size() / 2), r.end());
    return r[r.size() / 2];
  }

  /// Heuristic 6, rim grasps: the direction down the wall of an open end at azimuth `radial`, from
  /// the ring of plane order[w] to the deepest co-axial ring (centre within match distance) at most
  /// HandSpec::largest_ball_diameter further in, each taken at its median radius; `fallback` (the
  /// axis) when there is none.
  Eigen::Vector3d wall_direction(const std::vector<int>& order, int w, const Cluster& ring,
                                 const Eigen::Vector3d& radial, const Eigen::Vector3d& fallback) const {
    const int s = order[static_cast<std::size_t>(w)];
    const Eigen::Vector3d top = at(s, ring.center) + ring_radius(ring) * radial;
    Eigen::Vector3d low = top;
    const int index = analysis_.slices[s].index;
    for (std::size_t k = static_cast<std::size_t>(w) + 1; k < order.size(); ++k) {
      const int n = order[k];
      if (std::abs(analysis_.slices[n].index - index) * frame_.spacing > hand_.largest_ball_diameter + 1e-9) break;
      for (const Cluster& other : analysis_.slices[n].clusters) {
        if (other.structure != SliceStructure::kCircle || (other.center - ring.center).norm() > match_) continue;
        low = at(n, other.center) + ring_radius(other) * radial;
        break;
      }
    }
    const Eigen::Vector3d d = low - top;
    return d.norm() < 1e-9 ? fallback : Eigen::Vector3d(d.normalized());
  }

  void perpendicular_basis(const Eigen::Vector3d& axis, Eigen::Vector3d* e1,
                           Eigen::Vector3d* e2) const {
    Eigen::Vector3d ref = frame_.u - frame_.u.dot(axis) * axis;
    if (ref.norm() < 1e-6) ref = frame_.v - frame_.v.dot(axis) * axis;
    *e1 = ref.normalized();
    *e2 = axis.cross(*e1).normalized();
  }

  // §II-D.3 and §II-D.4
  void axis_structure(int s, int c, Heuristic h) {
    const Cluster& cl = analysis_.slices[s].clusters[c];
    const Eigen::Vector3d axis = structure_axis(s, c, o_.adjacent_planes, frame_.axis);
    // Heuristic 7 measures the width through the structure's centre on its axis (the diameter of
    // a ring), not through its possibly off-centre CoG.
    const Eigen::Vector3d center = at(s, cl.center);
    Eigen::Vector3d e1, e2;
    perpendicular_basis(axis, &e1, &e2);
    const int n = std::max(o_.axis_azimuths, 0);
    for (int k = 0; k < n; ++k) {
      const double phi = 2.0 * M_PI * k / n;
      const Eigen::Vector3d w = std::cos(phi) * e1 + std::sin(phi) * e2;
      const Eigen::Vector3d approach = -w;
      const Eigen::Vector3d target = h == Heuristic::kCircle ? ring_point(s, cl, w) : center;
      emit_rolls(approach, target, center, wrap_finger(axis, approach), false, h, s, {c});
    }
  }

  // §II-D.5
  void two_clusters() {
    for (std::size_t s = 0; s < analysis_.slices.size(); ++s) {
      const Slice& slice = analysis_.slices[s];
      if (slice.clusters.size() != 2) continue;
      const Cluster& a = slice.clusters[0];
      const Cluster& b = slice.clusters[1];
      const Eigen::Vector3d ga = at(static_cast<int>(s), a.cog);
      const Eigen::Vector3d gb = at(static_cast<int>(s), b.cog);
      if ((ga - gb).norm() >= o_.two_cluster_close_factor * hand_.aperture) continue;
      const int si = static_cast<int>(s);
      const bool a_small = a.hull_area < o_.two_cluster_small_area;
      const bool b_small = b.hull_area < o_.two_cluster_small_area;
      if (a_small && b_small) {
        emit_rolls(gb - ga, ga, ga, wrap_finger(frame_.axis, gb - ga), false,
                   Heuristic::kTwoClusters, si, {0, 1});
        emit_rolls(ga - gb, gb, gb, wrap_finger(frame_.axis, ga - gb), false,
                   Heuristic::kTwoClusters, si, {0, 1});
        suppressed_[s][0] = suppressed_[s][1] = 1;
        continue;
      }
      const double big = std::max(a.hull_area, b.hull_area);
      const double small = std::min(a.hull_area, b.hull_area);
      if (small < o_.two_cluster_ratio * big) {
        const int small_index = a.hull_area < b.hull_area ? 0 : 1;
        const Eigen::Vector3d gs = small_index == 0 ? ga : gb;
        const Eigen::Vector3d gl = small_index == 0 ? gb : ga;
        emit_rolls(gl - gs, gs, gs, wrap_finger(frame_.axis, gl - gs), false,
                   Heuristic::kTwoClusters, si, {small_index, 1 - small_index});
        suppressed_[s][small_index] = 1;
      }
    }
  }

  bool end_is_open(const Eigen::Vector3d& center, const Eigen::Vector3d& outward) const {
    if (mesh_ == nullptr) return false;
    const double reach = 10.0;
    RayHit hit;
    const Eigen::Vector3d origin = center + reach * outward;
    if (!mesh_->first_hit(origin, -outward, &hit, 2.0 * reach)) return true;
    const double depth = (center - hit.point).dot(outward);  // > 0: hit beyond the plane
    return depth > o_.opening_depth_factor * rho_;
  }

  // §II-D.6
  void top_bottom(bool top) {
    const int count = static_cast<int>(analysis_.slices.size());
    const int window = std::max(1, o_.top_bottom_planes);
    const Eigen::Vector3d outward = top ? frame_.axis : Eigen::Vector3d(-frame_.axis);
    std::vector<int> order;  // slice positions from the end inwards
    for (int k = 0; k < count; ++k) order.push_back(top ? count - 1 - k : k);
    const int in_window = std::min(window, count);

    // Case 1: star with ring followed by star or preference direction.
    for (int w = 0; w < in_window; ++w) {
      const int s = order[w];
      for (std::size_t c = 0; c < analysis_.slices[s].clusters.size(); ++c) {
        const Cluster& ring = analysis_.slices[s].clusters[c];
        if (ring.structure != SliceStructure::kStarWithRing) continue;
        const Eigen::Vector3d target = at(s, ring.cog);
        const Eigen::Vector3d approach = -outward;
        std::vector<Eigen::Vector3d> fingers;
        for (int k = w + 1; k < std::min(count, w + 1 + window + o_.adjacent_planes) && fingers.empty();
             ++k) {
          const int n = order[k];
          for (const Cluster& next : analysis_.slices[n].clusters) {
            if ((next.cog - ring.cog).norm() > match_) continue;
            Eigen::Vector2d v1, v2;
            if (pd_vertices(next, &v1, &v2)) {
              const Eigen::Vector3d d = frame_.direction_to_object(v2 - v1).normalized();
              fingers.push_back(d);
              fingers.push_back(frame_.axis.cross(d).normalized());
            } else if (next.structure == SliceStructure::kStar && !next.branching_vertices.empty()) {
              for (const Spike& sp : next.spikes) {
                const Eigen::Vector2d d = next.points[sp.end_vertex] - next.branching_vertices[0];
                if (d.norm() > 1e-9) fingers.push_back(frame_.direction_to_object(d.normalized()));
              }
            }
            if (!fingers.empty()) break;
          }
        }
        for (const auto& f : fingers) {
          const double r = roll_for_finger_direction(approach, f);
          emit(approach, target, target, r, preshape_, Heuristic::kTopBottom, s,
               {static_cast<int>(c)}, GraspWidth::kEndFace);
          if (o_.flip_rolls) {
            emit(approach, target, target, r + M_PI, preshape_, Heuristic::kTopBottom, s,
                 {static_cast<int>(c)}, GraspWidth::kEndFace);
          }
        }
        if (!fingers.empty()) return;
      }
    }

    // Case 2: circles or symmetry-axis elements: approach along the axis, or rim grasps. Each
    // class is taken from the end-most plane of the window that holds it (a stray point at the
    // rim must not hide the ring below it).
    for (const SliceStructure kind :
         {SliceStructure::kCircle, SliceStructure::kSymmetryAxisElement}) {
    for (int w = 0; w < in_window; ++w) {
      const int s = order[w];
      bool any = false;
      for (std::size_t c = 0; c < analysis_.slices[s].clusters.size(); ++c) {
        const Cluster& cl = analysis_.slices[s].clusters[c];
        if (cl.structure != kind) continue;
        any = true;
        Eigen::Vector3d axis = structure_axis(s, static_cast<int>(c), o_.adjacent_planes, outward);
        const Eigen::Vector3d approach = -axis;
        const Eigen::Vector3d center = at(s, cl.center);
        const std::vector<int> ids{static_cast<int>(c)};
        if (cl.structure == SliceStructure::kCircle && end_is_open(center, axis)) {
          Eigen::Vector3d e1, e2;
          perpendicular_basis(axis, &e1, &e2);
          for (int k = 0; k < o_.rim_azimuths; ++k) {
            const double phi = 2.0 * M_PI * k / o_.rim_azimuths;
            const Eigen::Vector3d radial = std::cos(phi) * e1 + std::sin(phi) * e2;
            const Eigen::Vector3d target = ring_point(s, cl, radial);
            const Eigen::Vector3d down =
                o_.rim_along_wall ? wall_direction(order, w, cl, radial, approach) : approach;
            const double r = roll_for_finger_direction(down, radial);
            emit(down, target, target, r, preshape_, Heuristic::kTopBottom, s, ids, GraspWidth::kRimWall);
            if (o_.flip_rolls) {
              emit(down, target, target, r + M_PI, preshape_, Heuristic::kTopBottom, s, ids,
                   GraspWidth::kRimWall);
            }
          }
          continue;
        }
        std::vector<std::string> preshapes{preshape_};
        if (!o_.spherical_preshape.empty() && hand_.has_preshape(o_.spherical_preshape) &&
            o_.spherical_preshape != preshape_) {
          preshapes.push_back(o_.spherical_preshape);
        }
        const int rolls = std::max(o_.top_rolls, 1);
        for (const auto& pre : preshapes) {
          for (int k = 0; k < rolls; ++k) {
            const double r = M_PI * k / rolls;
            emit(approach, center, center, r, pre, Heuristic::kTopBottom, s, ids, GraspWidth::kEndFace);
            if (o_.flip_rolls) {
              emit(approach, center, center, r + M_PI, pre, Heuristic::kTopBottom, s, ids, GraspWidth::kEndFace);
            }
          }
        }
      }
      if (any) break;  // only the end-most plane with such structures
    }
    }
  }

  const SliceAnalysis& analysis_;
  const HandSpec& hand_;
  const MeshQuery* mesh_;
  const CandidateGeneratorOptions& o_;
  const SliceFrame& frame_;
  double rho_ = 0.01;
  double match_ = 0.05;
  std::string preshape_;
  std::map<int, int> position_of_index_;
  std::vector<std::vector<char>> suppressed_;
  std::vector<Proto> protos_;
};

void check_generator_options(const CandidateGeneratorOptions& o) {
  if (o.d_back.empty()) throw std::invalid_argument("CandidateGeneratorOptions::d_back is empty");
  if (!o.support_normal.allFinite() || o.support_normal.norm() < 1e-12) {
    throw std::invalid_argument("CandidateGeneratorOptions::support_normal must be finite and non-zero, got (" +
                                std::to_string(o.support_normal.x()) + ", " + std::to_string(o.support_normal.y()) +
                                ", " + std::to_string(o.support_normal.z()) + ")");
  }
  if (o.adjacent_planes < 0 || o.top_bottom_planes < 0 || o.axis_azimuths < 0 ||
      o.top_rolls < 0 || o.rim_azimuths < 0) {
    throw std::invalid_argument(
        "CandidateGeneratorOptions: negative count (adjacent_planes " +
        std::to_string(o.adjacent_planes) + ", top_bottom_planes " +
        std::to_string(o.top_bottom_planes) + ", axis_azimuths " + std::to_string(o.axis_azimuths) +
        ", top_rolls " + std::to_string(o.top_rolls) + ", rim_azimuths " +
        std::to_string(o.rim_azimuths) + ")");
  }
  if (!std::isfinite(o.pinch_max_tilt) || o.pinch_max_tilt < 0.0 || o.pinch_max_tilt > M_PI / 2) {
    throw std::invalid_argument("CandidateGeneratorOptions::pinch_max_tilt must be in [0, pi/2], got " +
                                std::to_string(o.pinch_max_tilt));
  }
  if (!std::isfinite(o.thumb_clearance) || o.thumb_clearance < 0.0) {
    throw std::invalid_argument("CandidateGeneratorOptions::thumb_clearance must be finite and >= 0, got " +
                                std::to_string(o.thumb_clearance));
  }
  for (double d : o.d_back) {
    if (!std::isfinite(d) || d < 0.0) {
      throw std::invalid_argument("CandidateGeneratorOptions::d_back must be finite and >= 0, got " +
                                  std::to_string(d));
    }
  }
}

/// How far the object reaches from the approach line through `target` towards the thumb (along
/// -`finger`, perpendicular to `approach`), over the depth the hand grasps: the largest
/// (target - h) . finger over the outermost thumb-side hits h of the lines along `finger` through
/// target + t approach, t in [-depth / 2, depth] in depth / 10 steps. 0 when every line misses;
/// `box` bounds the mesh.
double thumb_side_extent(const MeshQuery& mesh, const Eigen::AlignedBox3d& box, const Eigen::Vector3d& target,
                         const Eigen::Vector3d& approach, const Eigen::Vector3d& finger, double depth) {
  const Eigen::Vector3d d = finger.normalized();
  const Eigen::Vector3d a = approach.normalized();
  const double reach = box.diagonal().norm() + (target - box.center()).norm() + depth + 1e-3;
  double extent = 0.0;
  for (int k = -5; k <= 10; ++k) {
    const Eigen::Vector3d through = target + (0.1 * depth * k) * a;
    RayHit hit;
    if (mesh.first_hit(through - reach * d, d, &hit, 2.0 * reach)) {
      extent = std::max(extent, (target - hit.point).dot(d));
    }
  }
  return extent;
}

/// Offset of the two lines approach_meets_object() casts beside the approach line, as a fraction
/// of the slice spacing (0.1 mm at the paper's 1 cm).
constexpr double kInteriorOffsetFraction = 0.01;

/// Whether the line through `target` along `approach` runs through the object's interior: the
/// lines beside it, offset by kInteriorOffsetFraction of the slab (`slab`, Proto::width_slab) along
/// the slicing axis made perpendicular to the approach, both cross the object. A line in a face's
/// plane (a slice plane on the object's bottom, or just above its top) then fails however the ray
/// caster treats the face's edges; an approach along the axis is tested on itself.
bool approach_meets_object(const MeshQuery& mesh, const Eigen::Vector3d& target, const Eigen::Vector3d& approach,
                           const Eigen::Vector3d& slab) {
  const Eigen::Vector3d a = approach.normalized();
  const Eigen::Vector3d side = slab - slab.dot(a) * a;
  if (side.norm() < 1e-3 * slab.norm() || slab.norm() < 1e-12) return object_width(mesh, target, a) > 0.0;
  const Eigen::Vector3d offset = (4.0 * kInteriorOffsetFraction * slab.norm()) * side.normalized();
  return object_width(mesh, target + offset, a) > 0.0 && object_width(mesh, target - offset, a) > 0.0;
}

/// Distance along `direction` from `origin` to the first crossing of the object, or infinity.
double first_crossing(const MeshQuery& mesh, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) {
  RayHit hit;
  if (!mesh.first_hit(origin, direction, &hit)) return std::numeric_limits<double>::infinity();
  return hit.distance;
}

/// CandidateGeneratorOptions::choose_thumb_side's test for a thumb at `thumb_side` (unit,
/// perpendicular to the approach) of the palm centre's line through `target`; `start` is the
/// distance behind the target the rays start from (outside the object).
bool thumb_line_blocked(const MeshQuery& mesh, const HandSpec& hand, const Eigen::Vector3d& target,
                        const Eigen::Vector3d& approach, const Eigen::Vector3d& thumb_side, double start) {
  const Eigen::Vector3d a = approach.normalized();
  const double palm = first_crossing(mesh, target - start * a, a);
  if (!std::isfinite(palm)) return false;
  const double thumb = first_crossing(mesh, target + hand.thumb_side_room * thumb_side - start * a, a);
  return thumb <= palm + hand.thumb_reach;
}

bool in_box(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
}

/// Heuristic 6 on a flat object (CandidateGeneratorOptions::flat_top_grasps): top grasps down onto
/// the medial sheet, one target per `spacing` along its first axis (the mean of the centres in that
/// slab, at least kMinAxisCentres of them, inside the object when a mesh is given), the fingers
/// along each horizontal axis and their flips.
std::vector<Proto> flat_top_protos(const MedialAxis& medial_axis, double spacing, const HandSpec& hand,
                                   const MeshQuery* mesh, const CandidateGeneratorOptions& o) {
  std::vector<Proto> protos;
  const Eigen::Vector3d up = o.support_normal.normalized();
  const auto axes = lying_flat_axes(medial_axis, up);
  if (!axes || !(spacing > 0.0)) return protos;
  std::vector<Eigen::Vector3d> centres;
  for (const auto& c : medial_axis.centers) {
    if (c.allFinite()) centres.push_back(c);
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& c : centres) mean += c;
  mean /= static_cast<double>(centres.size());
  std::map<long, std::vector<Eigen::Vector3d>> slabs;
  for (const auto& c : centres) slabs[std::lround((c - mean).dot(axes->first) / spacing)].push_back(c);
  const Eigen::Vector3d approach = -up;
  const std::string preshape = o.preshape.empty() ? hand.default_preshape : o.preshape;
  for (const auto& [k, members] : slabs) {
    (void)k;
    if (members.size() < kMinAxisCentres) continue;
    Eigen::Vector3d target = Eigen::Vector3d::Zero();
    for (const auto& c : members) target += c;
    target /= static_cast<double>(members.size());
    if (mesh != nullptr && !mesh->is_inside(target)) continue;  // a bowl's sheet: the mean lies in its hollow
    for (const Eigen::Vector3d& axis : {axes->second, axes->first}) {
      const Eigen::Vector3d finger = axis - axis.dot(approach) * approach;
      if (finger.norm() < 1e-9) continue;
      const double roll = roll_for_finger_direction(approach, finger.normalized());
      for (int flip = 0; flip < (o.flip_rolls ? 2 : 1); ++flip) {
        Proto p;
        p.approach = approach;
        p.target = target;
        p.width_point = target;
        p.roll = wrap_angle(roll + flip * M_PI);
        p.preshape = preshape;
        p.heuristic = Heuristic::kTopBottom;
        p.width_slab = 0.25 * spacing * axes->first;
        p.flat_top = true;
        protos.push_back(std::move(p));
      }
    }
  }
  return protos;
}

/// Size filter and d_back expansion; appends to `out` with dense ids.
void finish(std::vector<Proto>&& protos, const HandSpec& hand, const MeshQuery* mesh,
            const CandidateGeneratorOptions& o, CandidateSet* out) {
  auto start = std::chrono::steady_clock::now();
  // Deduplicate identical (Pd, Pt, Pr, Pp) from overlapping rules of the same heuristic.
  std::set<std::tuple<int, long, long, long, long, long, long, long, std::string>> seen;
  auto q = [](double v) { return std::lround(v * 1e6); };
  Eigen::AlignedBox3d box;
  if (mesh != nullptr) {
    for (const auto& v : mesh->mesh().vertices) box.extend(v);
  }
  const bool choose_side = o.choose_thumb_side && o.flip_rolls && mesh != nullptr && !box.isEmpty() &&
                           hand.thumb_side_room > 0.0 && hand.thumb_reach > 0.0;
  const bool handle = !o.handle_d_back.empty() &&
                      (o.handle_box_min.array() <= o.handle_box_max.array()).all();
  for (Proto& p : protos) {
    const auto key = std::make_tuple(static_cast<int>(p.heuristic), q(p.approach.x()),
                                     q(p.approach.y()), q(p.approach.z()), q(p.target.x()),
                                     q(p.target.y()), q(p.target.z()), q(p.roll), p.preshape);
    if (!seen.insert(key).second) continue;
    const std::vector<double>* d_back = &o.d_back;
    if (handle && in_box(p.target, o.handle_box_min, o.handle_box_max)) {
      d_back = &o.handle_d_back;
    } else {
      auto it = o.d_back_by_heuristic.find(p.heuristic);
      if (it != o.d_back_by_heuristic.end() && !it->second.empty()) d_back = &it->second;
    }
    out->generated += d_back->size();
    if (o.approach_must_meet_object && mesh != nullptr &&
        !approach_meets_object(*mesh, p.target, p.approach, p.width_slab)) {
      out->filtered_by_size += d_back->size();
      continue;
    }
    bool pinch = false;
    if (o.size_filter && mesh != nullptr) {
      const Eigen::Vector3d f = finger_direction(p.approach, p.roll);
      const bool rim = p.width == GraspWidth::kRimWall;
      double width = object_width(*mesh, rim ? p.target : p.width_point, f, rim);
      if (!rim) {
        width = std::max({width, object_width(*mesh, p.width_point + p.width_slab, f),
                          object_width(*mesh, p.width_point - p.width_slab, f)});
      }
      const bool end_face = p.width == GraspWidth::kEndFace && o.end_face_limit;
      const double limit = end_face ? hand.end_face_limit(p.preshape) : hand.largest_ball_diameter;
      // A limit of 0: the hand closes on no end face in this preshape, however narrow.
      if (width > limit || (end_face && limit <= 0.0)) {
        out->filtered_by_size += d_back->size();
        continue;
      }
      pinch = o.pinch_thin_objects && hand.pinch_width > 0.0 && hand.pinch_shift > 0.0 && !rim &&
              p.width != GraspWidth::kEndFace &&
              (p.width_slab.norm() < 1e-12 ||
               std::abs(p.approach.normalized().dot(p.width_slab.normalized())) <= std::sin(o.pinch_max_tilt));
      if (pinch && p.flat_top && hand.flat_pinch_width > 0.0) {
        // From above a flat object is always shallow: its width across the fingers decides.
        pinch = width < hand.flat_pinch_width;
      } else if (pinch) {
        // The section's depth along the approach: what lies between the palm and the thumb.
        const double depth = std::max({object_width(*mesh, p.target, p.approach),
                                       object_width(*mesh, p.target + p.width_slab, p.approach),
                                       object_width(*mesh, p.target - p.width_slab, p.approach)});
        pinch = depth > 0.0 && depth < hand.pinch_width;
      }
    }
    if (choose_side) {
      // The thumb lies on -finger (HandSpec::thumb_side_room); the twin's on +finger.
      const Eigen::Vector3d f = finger_direction(p.approach, p.roll);
      const double start = box.diagonal().norm() + (p.target - box.center()).norm() + 1e-3;
      if (thumb_line_blocked(*mesh, hand, p.target, p.approach, -f, start) &&
          !thumb_line_blocked(*mesh, hand, p.target, p.approach, f, start)) {
        out->filtered_by_size += d_back->size();
        continue;
      }
    }
    if (pinch) {
      p.target -= hand.pinch_shift * finger_direction(p.approach, p.roll);
    } else if (o.rest_against_thumb && hand.thumb_side_room > 0.0 && mesh != nullptr &&
               p.width != GraspWidth::kRimWall) {
      const Eigen::Vector3d f = finger_direction(p.approach, p.roll);
      const double reach = thumb_side_extent(*mesh, box, p.target, p.approach, f, hand.largest_ball_diameter);
      const double shift = hand.thumb_side_room - o.thumb_clearance - reach;
      if (shift > 0.0) p.target += shift * f;
    }
    for (double d : *d_back) {
      GraspCandidate c;
      c.id = static_cast<std::uint32_t>(out->candidates.size());
      c.approach_O = p.approach;
      c.target_O = p.target;
      c.roll = p.roll;
      c.preshape = p.preshape;
      c.d_back = d;
      c.heuristic = p.heuristic;
      c.slice = p.slice;
      c.clusters = p.clusters;
      out->candidates.push_back(std::move(c));
      ++out->by_heuristic[p.heuristic];
    }
  }
  out->stage_seconds["size_filter"] += seconds_since(start);
}

}  // namespace

double object_width(const MeshQuery& mesh, const Eigen::Vector3d& point,
                    const Eigen::Vector3d& direction, bool local_only) {
  if (!point.allFinite() || !direction.allFinite() || direction.norm() < 1e-12) return 0.0;
  const Eigen::Vector3d d = direction.normalized();
  const auto& vertices = mesh.mesh().vertices;
  if (vertices.empty()) return 0.0;
  Eigen::Vector3d lo = vertices.front(), hi = vertices.front();
  for (const auto& v : vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double reach = (hi - lo).norm() + (point - 0.5 * (lo + hi)).norm() + 1e-3;
  const Eigen::Vector3d origin = point - reach * d;
  const auto hits = mesh.all_hits(origin, d, 2.0 * reach);
  if (hits.size() < 2) return 0.0;
  if (!local_only) return hits.back().distance - hits.front().distance;
  double before = -1.0, after = -1.0;
  for (const auto& h : hits) {
    if (h.distance <= reach) before = h.distance;
    if (h.distance > reach && after < 0.0) after = h.distance;
  }
  if (before < 0.0 || after < 0.0) return 0.0;
  return after - before;
}

CandidateSet generate_candidates(const MedialAxis& medial_axis, const SliceAnalysis& analysis,
                                 const HandSpec& hand, const MeshQuery* mesh,
                                 const CandidateGeneratorOptions& options) {
  return generate_candidates(medial_axis, std::vector<const SliceAnalysis*>{&analysis}, hand, mesh, options);
}

CandidateSet generate_candidates(const MedialAxis& medial_axis, const std::vector<const SliceAnalysis*>& analyses,
                                 const HandSpec& hand, const MeshQuery* mesh,
                                 const CandidateGeneratorOptions& options) {
  check_generator_options(options);
  CandidateSet out;
  std::vector<Proto> all;
  for (const SliceAnalysis* analysis : analyses) {
    if (analysis == nullptr) throw std::invalid_argument("generate_candidates: a slice analysis is null");
    const auto start = std::chrono::steady_clock::now();
    Generator generator(medial_axis, *analysis, hand, mesh, options);
    auto protos = generator.run();
    out.stage_seconds["generation"] += seconds_since(start);
    all.insert(all.end(), std::make_move_iterator(protos.begin()), std::make_move_iterator(protos.end()));
  }
  if (options.top_bottom && options.flat_top_grasps && !analyses.empty()) {
    const auto start = std::chrono::steady_clock::now();
    auto protos = flat_top_protos(medial_axis, analyses.front()->frame.spacing, hand, mesh, options);
    out.stage_seconds["generation"] += seconds_since(start);
    all.insert(all.end(), std::make_move_iterator(protos.begin()), std::make_move_iterator(protos.end()));
  }
  finish(std::move(all), hand, mesh, options, &out);
  return out;
}

CandidateSet plan_medial_grasps(const MedialAxis& medial_axis, const HandSpec& hand,
                                const MeshQuery* mesh, const MedialPlannerOptions& options) {
  check_generator_options(options.generation);
  if (medial_axis.centers.empty()) {
    CandidateSet out;
    out.status = Status(StatusCode::kDegenerate, "plan_medial_grasps: the medial axis is empty");
    return out;
  }
  std::vector<Eigen::Vector3d> axes{options.slicing.axis};
  if (options.automatic_axes) {
    axes = principal_axes(medial_axis);
  } else if (options.long_axis) {
    if (const auto lying = lying_long_axis(medial_axis, options.slicing.axis)) axes.push_back(*lying);
  }
  std::vector<SliceAnalysis> analyses;
  analyses.reserve(axes.size());
  for (const auto& axis : axes) {
    SliceAnalysisOptions slicing = options.slicing;
    slicing.axis = axis;
    analyses.push_back(analyze_slices(medial_axis, slicing));
  }
  std::vector<const SliceAnalysis*> pointers;
  for (const auto& a : analyses) pointers.push_back(&a);
  CandidateSet out = generate_candidates(medial_axis, pointers, hand, mesh, options.generation);
  for (const auto& a : analyses) {
    out.stage_seconds["slicing"] += a.timings.slicing;
    out.stage_seconds["mst"] += a.timings.mst;
    out.stage_seconds["classification"] += a.timings.classification;
  }
  if (out.candidates.empty()) {
    out.status = Status(StatusCode::kDegenerate,
                        "plan_medial_grasps: no candidate survived (" +
                            std::to_string(out.generated) + " generated, " +
                            std::to_string(out.filtered_by_size) + " too wide)");
  }
  return out;
}

}  // namespace medial_grasp
