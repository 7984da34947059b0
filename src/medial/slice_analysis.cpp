// Slice analysis of the medial axis (paper §II-C): slicing, Euclidean MSTs, clusters, convex hulls,
// structure classes. The only translation unit with CGAL's 2-D Delaunay triangulation and hull.
#include "medial_grasp/medial/slice_analysis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/kruskal_min_spanning_tree.hpp>

#include <CGAL/Convex_hull_traits_adapter_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/property_map.h>

namespace medial_grasp {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point2 = Kernel::Point_2;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;

using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, boost::no_property,
                                    boost::property<boost::edge_weight_t, double>>;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void check_options(const SliceAnalysisOptions& o) {
  if (!(o.rho > 0.0) || !std::isfinite(o.rho)) {
    throw std::invalid_argument("SliceAnalysisOptions::rho must be finite and > 0, got " +
                                std::to_string(o.rho));
  }
}

struct UnionFind {
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int i) {
    while (parent[i] != i) {
      parent[i] = parent[parent[i]];
      i = parent[i];
    }
    return i;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
  std::vector<int> parent;
};

double point_segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                              const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (a + t * ab - p).norm();
}

/// Spur pruning of a tree (paper §II-C: noisy MSTs grow spurious branches). A spur is the path
/// from an end vertex through degree-2 vertices to the first branching vertex. Spurs shorter than
/// `spur_length` are pruned one at a time, the globally shortest first, and the spurs are
/// recomputed after each cut: pruning the shorter twig of a fork turns the fork into a plain path
/// vertex, so the longer branch keeps its full length. (Pruning in index order, as a first version
/// did, let the second branch of a fork be measured only up to the fork and cut as well, eroding
/// real spikes twig by twig.) A path component (no branching vertex) is never pruned. Returns the
/// adjacency of the pruned tree; `removed` marks pruned vertices.
std::vector<std::vector<int>> prune_spurs(const std::vector<Eigen::Vector2d>& pts,
                                          const std::vector<std::pair<int, int>>& edges,
                                          double spur_length, std::vector<char>* removed) {
  const int n = static_cast<int>(pts.size());
  std::vector<std::vector<int>> adj(n);
  for (const auto& e : edges) {
    adj[e.first].push_back(e.second);
    adj[e.second].push_back(e.first);
  }
  removed->assign(n, 0);
  if (!(spur_length > 0.0)) return adj;
  auto erase_neighbor = [&](int v, int w) {
    auto& a = adj[v];
    a.erase(std::remove(a.begin(), a.end(), w), a.end());
  };
  // Walks from `leaf` to the first junction; returns false when the walk reaches spur_length or
  // another end first. On success `path` holds the leaf and the degree-2 vertices, `*junction` the
  // branching vertex and `*length` the path length.
  std::vector<int> path;
  auto walk = [&](int leaf, int* junction, double* length) {
    path.assign(1, leaf);
    *length = 0.0;
    int prev = leaf;
    int cur = adj[leaf][0];
    while (true) {
      *length += (pts[cur] - pts[prev]).norm();
      if (*length >= spur_length) return false;
      if (adj[cur].size() >= 3) {
        *junction = cur;
        return true;
      }
      if (adj[cur].size() == 1) return false;  // the whole component is a path: keep it
      path.push_back(cur);
      const int next = adj[cur][0] == prev ? adj[cur][1] : adj[cur][0];
      prev = cur;
      cur = next;
    }
  };
  while (true) {
    int best_leaf = -1;
    double best_length = std::numeric_limits<double>::infinity();
    for (int leaf = 0; leaf < n; ++leaf) {
      if ((*removed)[leaf] || adj[leaf].size() != 1) continue;
      int junction = -1;
      double length = 0.0;
      if (walk(leaf, &junction, &length) && length < best_length) {
        best_length = length;
        best_leaf = leaf;
      }
    }
    if (best_leaf < 0) break;
    int junction = -1;
    double length = 0.0;
    walk(best_leaf, &junction, &length);
    erase_neighbor(junction, path.back());
    for (int v : path) {
      (*removed)[v] = 1;
      adj[v].clear();
    }
  }
  return adj;
}

/// Connected components of the MST after pruning edges longer than d_cut, with local edges.
struct Components {
  std::vector<std::vector<int>> members;
  std::vector<std::vector<std::pair<int, int>>> edges;
};

Components cut_mst(const std::vector<Eigen::Vector2d>& points,
                   const std::vector<std::pair<int, int>>& mst, double d_cut) {
  const int n = static_cast<int>(points.size());
  UnionFind uf(n);
  std::vector<std::pair<int, int>> kept;
  for (const auto& e : mst) {
    if ((points[e.first] - points[e.second]).norm() <= d_cut) {
      uf.unite(e.first, e.second);
      kept.push_back(e);
    }
  }
  Components out;
  std::map<int, int> cluster_of_root;
  std::vector<int> local(n, -1);
  std::vector<int> cluster(n, -1);
  for (int i = 0; i < n; ++i) {
    const int root = uf.find(i);
    auto it = cluster_of_root.find(root);
    if (it == cluster_of_root.end()) {
      it = cluster_of_root.emplace(root, static_cast<int>(out.members.size())).first;
      out.members.emplace_back();
      out.edges.emplace_back();
    }
    cluster[i] = it->second;
    local[i] = static_cast<int>(out.members[it->second].size());
    out.members[it->second].push_back(i);
  }
  for (const auto& e : kept) out.edges[cluster[e.first]].emplace_back(local[e.first], local[e.second]);
  return out;
}

/// Kasa fit on the points with `use` set: returns false when singular.
bool kasa_fit(const std::vector<Eigen::Vector2d>& pts, const std::vector<char>& use,
              Eigen::Vector2d* center, double* radius) {
  // Minimises sum (x^2 + y^2 + D x + E y + F)^2 in coordinates relative to the mean.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  int n = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (use[i]) {
      mean += pts[i];
      ++n;
    }
  }
  if (n < 3) return false;
  mean /= n;
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!use[i]) continue;
    const Eigen::Vector2d q = pts[i] - mean;
    const Eigen::Vector3d row(q.x(), q.y(), 1.0);
    a += row * row.transpose();
    b -= row * q.squaredNorm();
  }
  Eigen::FullPivLU<Eigen::Matrix3d> lu(a);
  if (lu.rank() < 3) return false;
  const Eigen::Vector3d x = lu.solve(b);
  const Eigen::Vector2d c(-x(0) / 2.0, -x(1) / 2.0);
  const double r2 = c.squaredNorm() - x(2);
  if (!c.allFinite() || !(r2 > 0.0)) return false;
  *center = mean + c;
  *radius = std::sqrt(r2);
  return true;
}

}  // namespace

Eigen::Vector2d fit_ring_center(const std::vector<Eigen::Vector2d>& points, double inlier_band) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  if (points.empty()) return mean;
  mean /= static_cast<double>(points.size());
  std::vector<char> use(points.size(), 1);
  Eigen::Vector2d center;
  double radius = 0.0;
  if (!kasa_fit(points, use, &center, &radius)) return mean;
  // Trimmed refits: keep the points within max(inlier_band, 2 x median residual) of the previous
  // circle, so a stub that drags the first fit far off is peeled away over a few passes.
  std::vector<double> residual(points.size());
  for (int pass = 0; pass < 6; ++pass) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      residual[i] = std::abs((points[i] - center).norm() - radius);
    }
    std::vector<double> sorted = residual;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double band = std::max(inlier_band, 2.0 * sorted[sorted.size() / 2]);
    for (std::size_t i = 0; i < points.size(); ++i) use[i] = residual[i] <= band;
    Eigen::Vector2d refit;
    double refit_radius = 0.0;
    if (!kasa_fit(points, use, &refit, &refit_radius)) break;
    center = refit;
    radius = refit_radius;
  }
  return center;
}

const char* slice_structure_name(SliceStructure structure) {
  switch (structure) {
    case SliceStructure::kCircle: return "circle";
    case SliceStructure::kStarWithRing: return "star_with_ring";
    case SliceStructure::kStar: return "star";
    case SliceStructure::kPreferenceDirection: return "preference_direction";
    case SliceStructure::kSymmetryAxisElement: return "symmetry_axis_element";
    case SliceStructure::kUnclassified: return "unclassified";
  }
  return "unknown";
}

std::vector<std::pair<int, int>> euclidean_mst_2d(const std::vector<Eigen::Vector2d>& points) {
  const int n = static_cast<int>(points.size());
  std::vector<std::pair<int, int>> result;
  if (n < 2) return result;
  for (int i = 0; i < n; ++i) {
    if (!points[i].allFinite()) {
      throw std::invalid_argument("euclidean_mst_2d: point " + std::to_string(i) + " is not finite");
    }
  }
  // Exact duplicates: one representative in the triangulation, zero-length edges to the others.
  std::map<std::pair<double, double>, int> representative;
  std::vector<std::pair<Point2, int>> unique;
  std::vector<std::pair<int, int>> duplicate_edges;
  for (int i = 0; i < n; ++i) {
    const auto key = std::make_pair(points[i].x(), points[i].y());
    auto it = representative.find(key);
    if (it == representative.end()) {
      representative.emplace(key, i);
      unique.emplace_back(Point2(points[i].x(), points[i].y()), i);
    } else {
      duplicate_edges.emplace_back(it->second, i);
    }
  }
  Graph graph(n);
  auto weight = boost::get(boost::edge_weight, graph);
  for (const auto& d : duplicate_edges) {
    auto e = boost::add_edge(d.first, d.second, graph).first;
    weight[e] = 0.0;
  }
  if (unique.size() >= 2) {
    Delaunay dt(unique.begin(), unique.end());
    for (auto it = dt.finite_edges_begin(); it != dt.finite_edges_end(); ++it) {
      const auto face = it->first;
      const int i = face->vertex(Delaunay::cw(it->second))->info();
      const int j = face->vertex(Delaunay::ccw(it->second))->info();
      auto e = boost::add_edge(i, j, graph).first;
      weight[e] = (points[i] - points[j]).norm();
    }
  }
  std::vector<boost::graph_traits<Graph>::edge_descriptor> tree;
  boost::kruskal_minimum_spanning_tree(graph, std::back_inserter(tree));
  result.reserve(tree.size());
  for (const auto& e : tree) {
    result.emplace_back(static_cast<int>(boost::source(e, graph)),
                        static_cast<int>(boost::target(e, graph)));
  }
  return result;
}

Cluster analyze_cluster(const std::vector<Eigen::Vector2d>& points,
                        const std::vector<std::pair<int, int>>& mst_edges,
                        const SliceAnalysisOptions& options) {
  check_options(options);
  const int n = static_cast<int>(points.size());
  for (const auto& e : mst_edges) {
    if (e.first < 0 || e.first >= n || e.second < 0 || e.second >= n) {
      std::ostringstream msg;
      msg << "analyze_cluster: edge (" << e.first << ", " << e.second << ") out of range for "
          << n << " points";
      throw std::invalid_argument(msg.str());
    }
  }
  const double rho = options.rho;
  Cluster c;
  c.points = points;
  c.mst_edges = mst_edges;
  c.members.resize(n);
  std::iota(c.members.begin(), c.members.end(), 0);
  if (n == 0) return c;

  // Centre of gravity and d_min.
  for (const auto& p : points) c.cog += p;
  c.cog /= static_cast<double>(n);
  c.d_min_cog = std::numeric_limits<double>::infinity();
  for (const auto& p : points) c.d_min_cog = std::min(c.d_min_cog, (p - c.cog).norm());

  // Convex hull on indices (CGAL), area, boundary points B(H).
  {
    std::vector<Point2> cgal_points;
    cgal_points.reserve(n);
    for (const auto& p : points) cgal_points.emplace_back(p.x(), p.y());
    std::vector<std::size_t> indices(n);
    std::iota(indices.begin(), indices.end(), 0);
    std::vector<std::size_t> hull;
    using Traits =
        CGAL::Convex_hull_traits_adapter_2<Kernel, CGAL::Pointer_property_map<Point2>::type>;
    CGAL::convex_hull_2(indices.begin(), indices.end(), std::back_inserter(hull),
                        Traits(CGAL::make_property_map(cgal_points)));
    for (auto h : hull) c.hull.push_back(static_cast<int>(h));
  }
  const int h = static_cast<int>(c.hull.size());
  if (h >= 3) {
    double area2 = 0.0;
    for (int i = 0; i < h; ++i) {
      const auto& a = points[c.hull[i]];
      const auto& b = points[c.hull[(i + 1) % h]];
      area2 += a.x() * b.y() - a.y() * b.x();
    }
    c.hull_area = 0.5 * std::abs(area2);
  }
  for (int i = 0; i < h; ++i) c.hull_radius += (points[c.hull[i]] - c.cog).norm();
  if (h > 0) c.hull_radius /= h;
  const double tol = options.boundary_tolerance_factor * rho;
  for (int i = 0; i < n; ++i) {
    bool on_boundary = false;
    if (h == 1) {
      on_boundary = (points[i] - points[c.hull[0]]).norm() <= tol;
    } else {
      for (int k = 0; k < h && !on_boundary; ++k) {
        const auto& a = points[c.hull[k]];
        const auto& b = points[c.hull[(k + 1) % h]];
        on_boundary = point_segment_distance(points[i], a, b) <= tol;
      }
    }
    if (on_boundary) c.boundary.push_back(i);
  }

  // Spur pruning, branching vertices (merged), end vertices, spikes.
  std::vector<char> removed;
  const auto adj = prune_spurs(points, mst_edges, options.spur_length_factor * rho, &removed);
  std::vector<int> junctions;
  for (int i = 0; i < n; ++i) {
    if (removed[i]) continue;
    if (adj[i].size() >= 3) junctions.push_back(i);
    if (adj[i].size() == 1) c.end_vertices.push_back(i);
  }
  const double merge = options.branch_merge_factor * rho;
  UnionFind groups(junctions.size());
  for (std::size_t a = 0; a < junctions.size(); ++a) {
    for (std::size_t b = a + 1; b < junctions.size(); ++b) {
      if ((points[junctions[a]] - points[junctions[b]]).norm() < merge) {
        groups.unite(static_cast<int>(a), static_cast<int>(b));
      }
    }
  }
  std::map<int, int> group_index;
  std::vector<int> junction_group(n, -1);
  std::vector<int> group_size;
  for (std::size_t a = 0; a < junctions.size(); ++a) {
    const int root = groups.find(static_cast<int>(a));
    auto it = group_index.find(root);
    if (it == group_index.end()) {
      it = group_index.emplace(root, static_cast<int>(c.branching_vertices.size())).first;
      c.branching_vertices.emplace_back(Eigen::Vector2d::Zero());
      group_size.push_back(0);
    }
    c.branching_vertices[it->second] += points[junctions[a]];
    ++group_size[it->second];
    junction_group[junctions[a]] = it->second;
  }
  for (std::size_t g = 0; g < c.branching_vertices.size(); ++g) {
    c.branching_vertices[g] /= group_size[g];
  }
  for (int e : c.end_vertices) {
    int prev = e;
    int cur = adj[e].empty() ? e : adj[e][0];
    double length = (points[cur] - points[prev]).norm();
    while (cur != prev && adj[cur].size() == 2) {
      const int next = adj[cur][0] == prev ? adj[cur][1] : adj[cur][0];
      prev = cur;
      cur = next;
      length += (points[cur] - points[prev]).norm();
    }
    if (junction_group[cur] >= 0) c.spikes.push_back(Spike{e, junction_group[cur], length});
  }

  // Classification (see the header for the rules and the open cases).
  const double d_thresh = options.d_thresh_factor * rho;
  const bool hollow = n >= 3 && (c.d_min_cog > d_thresh ||
                                 (options.d_thresh_relative > 0.0 &&
                                  c.d_min_cog > options.d_thresh_relative * c.hull_radius));
  const double nb = static_cast<double>(c.boundary.size());
  const std::size_t branches = c.branching_vertices.size();
  if (hollow && nb > options.k1) {
    c.structure = SliceStructure::kCircle;
  } else if (hollow && nb < options.k2) {
    c.structure = SliceStructure::kStarWithRing;
  } else if (hollow) {
    c.structure = branches == 0 ? SliceStructure::kCircle : SliceStructure::kStarWithRing;
  } else if (c.hull_area < options.k3 && nb < options.k2) {
    c.structure = SliceStructure::kSymmetryAxisElement;
  } else if (branches == 1) {
    c.structure = SliceStructure::kStar;
  } else if (branches == 2) {
    c.structure = SliceStructure::kPreferenceDirection;
  } else if (branches == 0 && options.chain_preference_factor > 0.0 && c.end_vertices.size() == 2) {
    const double length = (points[c.end_vertices[0]] - points[c.end_vertices[1]]).norm();
    if (length >= options.chain_preference_factor * rho) {
      c.structure = SliceStructure::kPreferenceDirection;
      c.chain_ends = {points[c.end_vertices[0]], points[c.end_vertices[1]]};
    }
  }
  if (c.structure == SliceStructure::kUnclassified && c.hull_area < options.k3) {
    double extent = 0.0;
    for (const auto& p : points) extent = std::max(extent, (p - c.cog).norm());
    if (extent < d_thresh) c.structure = SliceStructure::kSymmetryAxisElement;
  }
  if (c.structure == SliceStructure::kUnclassified && branches == 0 && nb > options.k2 && h >= 3) {
    double extent = 0.0;
    for (const auto& p : points) extent = std::max(extent, (p - c.cog).norm());
    double perimeter = 0.0;
    for (int i = 0; i < h; ++i) perimeter += (points[c.hull[(i + 1) % h]] - points[c.hull[i]]).norm();
    const double quotient = perimeter > 0.0 ? 4.0 * M_PI * c.hull_area / (perimeter * perimeter) : 0.0;
    if (extent < d_thresh && quotient >= options.round_hull_quotient) {
      c.structure = SliceStructure::kSymmetryAxisElement;
    }
  }
  c.center = c.structure == SliceStructure::kCircle
                 ? fit_ring_center(points, options.ring_inlier_factor * rho)
                 : c.cog;
  return c;
}

std::vector<Cluster> analyze_slice_points(const std::vector<Eigen::Vector2d>& points,
                                          const SliceAnalysisOptions& options) {
  check_options(options);
  const auto comps = cut_mst(points, euclidean_mst_2d(points), options.d_cut_factor * options.rho);
  std::vector<Cluster> clusters;
  clusters.reserve(comps.members.size());
  for (std::size_t k = 0; k < comps.members.size(); ++k) {
    std::vector<Eigen::Vector2d> pts;
    pts.reserve(comps.members[k].size());
    for (int i : comps.members[k]) pts.push_back(points[i]);
    Cluster c = analyze_cluster(pts, comps.edges[k], options);
    c.members = comps.members[k];
    clusters.push_back(std::move(c));
  }
  return clusters;
}

SliceAnalysis analyze_slices(const MedialAxis& medial_axis, const SliceAnalysisOptions& options) {
  check_options(options);
  if (!options.axis.allFinite() || options.axis.norm() < 1e-12) {
    throw std::invalid_argument("SliceAnalysisOptions::axis must be a finite non-zero vector");
  }
  SliceAnalysis result;
  SliceFrame& frame = result.frame;
  result.rho = options.rho;
  frame.axis = options.axis.normalized();
  frame.spacing = options.slice_spacing > 0.0 ? options.slice_spacing : options.rho;
  frame.offset = std::isfinite(options.plane_offset) ? options.plane_offset : 0.0;
  // In-plane axes: object x (or y) made orthogonal to the axis; u = x, v = y for axis z.
  Eigen::Vector3d ref = Eigen::Vector3d::UnitX();
  if (std::abs(frame.axis.dot(ref)) > 0.9) ref = Eigen::Vector3d::UnitY();
  frame.u = (ref - ref.dot(frame.axis) * frame.axis).normalized();
  frame.v = frame.axis.cross(frame.u);

  auto start = std::chrono::steady_clock::now();
  std::map<int, std::vector<int>> by_plane;
  for (std::size_t i = 0; i < medial_axis.centers.size(); ++i) {
    const Eigen::Vector3d& p = medial_axis.centers[i];
    if (!p.allFinite()) continue;
    const double t = (p.dot(frame.axis) - frame.offset) / frame.spacing;
    if (std::abs(t) > 1e9) continue;
    by_plane[static_cast<int>(std::lround(t))].push_back(static_cast<int>(i));
  }
  result.timings.slicing = seconds_since(start);

  for (const auto& [index, ids] : by_plane) {
    std::vector<Eigen::Vector2d> pts;
    pts.reserve(ids.size());
    for (int i : ids) {
      const Eigen::Vector3d& p = medial_axis.centers[i];
      pts.emplace_back(p.dot(frame.u), p.dot(frame.v));
    }
    auto t0 = std::chrono::steady_clock::now();
    // analyze_slice_points() does MST and classification; time them separately.
    const auto mst = euclidean_mst_2d(pts);
    result.timings.mst += seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    const auto comps = cut_mst(pts, mst, options.d_cut_factor * options.rho);
    Slice slice;
    slice.index = index;
    for (std::size_t k = 0; k < comps.members.size(); ++k) {
      std::vector<Eigen::Vector2d> cpts;
      cpts.reserve(comps.members[k].size());
      for (int i : comps.members[k]) cpts.push_back(pts[i]);
      Cluster c = analyze_cluster(cpts, comps.edges[k], options);
      for (std::size_t m = 0; m < comps.members[k].size(); ++m) c.members[m] = ids[comps.members[k][m]];
      ++result.class_counts[static_cast<int>(c.structure)];
      slice.clusters.push_back(std::move(c));
    }
    result.timings.classification += seconds_since(t0);
    result.slices.push_back(std::move(slice));
  }
  return result;
}

namespace {

/// Covariance of the finite medial centres; false for fewer than three.
bool centre_covariance(const MedialAxis& medial_axis, Eigen::Matrix3d* cov) {
  std::vector<Eigen::Vector3d> pts;
  for (const auto& p : medial_axis.centers) {
    if (p.allFinite()) pts.push_back(p);
  }
  if (pts.size() < 3) return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  *cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) *cov += (p - mean) * (p - mean).transpose();
  return true;
}

}  // namespace

std::vector<Eigen::Vector3d> principal_axes(const MedialAxis& medial_axis) {
  Eigen::Matrix3d cov;
  if (!centre_covariance(medial_axis, &cov)) {
    return {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  std::vector<Eigen::Vector3d> axes;
  for (int i = 2; i >= 0; --i) axes.push_back(solver.eigenvectors().col(i).normalized());
  return axes;
}

namespace {

/// The principal spread of the medial centres, with the angle [rad] each principal axis makes
/// with `slicing_axis` (columns by increasing variance); empty for a bad axis or too few centres.
struct Spread {
  Eigen::Vector3d variances;  // increasing
  Eigen::Matrix3d axes;       // unit columns
  Eigen::Vector3d angles;     // to the slicing axis, in [0, pi/2]
};

std::optional<Spread> principal_spread(const MedialAxis& medial_axis, const Eigen::Vector3d& slicing_axis) {
  Eigen::Matrix3d cov;
  if (!slicing_axis.allFinite() || slicing_axis.norm() < 1e-12 || !centre_covariance(medial_axis, &cov)) {
    return std::nullopt;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  Spread s;
  s.variances = solver.eigenvalues();
  for (int k = 0; k < 3; ++k) {
    s.axes.col(k) = solver.eigenvectors().col(k).normalized();
    s.angles(k) = std::acos(std::min(1.0, std::abs(s.axes.col(k).dot(slicing_axis.normalized()))));
  }
  return s;
}

/// `a` with its largest component positive.
Eigen::Vector3d largest_positive(const Eigen::Vector3d& a) {
  Eigen::Index largest = 0;
  a.cwiseAbs().maxCoeff(&largest);
  return a(largest) < 0.0 ? Eigen::Vector3d(-a) : a;
}

}  // namespace

std::optional<Eigen::Vector3d> lying_long_axis(const MedialAxis& medial_axis, const Eigen::Vector3d& slicing_axis,
                                               double min_variance_ratio, double min_angle) {
  const auto s = principal_spread(medial_axis, slicing_axis);
  if (!s || !(s->variances(2) > 0.0) || s->variances(2) < min_variance_ratio * s->variances(1)) return std::nullopt;
  if (s->angles(2) < min_angle) return std::nullopt;
  return largest_positive(s->axes.col(2));
}

std::optional<FlatAxes> lying_flat_axes(const MedialAxis& medial_axis, const Eigen::Vector3d& slicing_axis,
                                        double min_variance_ratio, double max_angle) {
  const auto s = principal_spread(medial_axis, slicing_axis);
  if (!s || !(s->variances(1) > 0.0) || s->variances(1) < min_variance_ratio * s->variances(0)) return std::nullopt;
  if (s->angles(0) > max_angle) return std::nullopt;
  FlatAxes axes;
  axes.first = largest_positive(s->axes.col(2));
  axes.second = largest_positive(s->axes.col(1));
  return axes;
}

}  // namespace medial_grasp
