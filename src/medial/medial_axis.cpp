// Approximate medial axis from surface samples (paper §II-B). The paper ran Tight Cocone; we compute
// the inner Voronoi poles of the samples with CGAL's Delaunay triangulation:
// - N. Amenta, S. Choi, R. K. Kolluri, "The power crust, unions of balls, and the medial axis
//   transform", Comput. Geom. 19 (2001): the inner pole of a sample p is the Voronoi vertex of p's
//   cell farthest from p on the inner side; the poles converge to the medial axis as the sampling
//   densifies and their polar balls form a union approximating the solid.
// - M. Przybylski, T. Asfour, R. Dillmann, "Unions of balls for shape approximation in robot
//   grasping", IROS 2010: the object angle of a ball (largest angle between the vectors from its
//   centre to the surface points it touches) removes the unstable balls near edges and noise;
//   their later default threshold is 120°.
// - J. Giesen, B. Miklos, M. Pauly, C. Wormser, "The scale axis transform", SoCG 2009: optional
//   pruning of balls swallowed by bigger (scaled) ones.
// - T. K. Dey, W. Zhao, "Approximating the medial axis from the Voronoi diagram with a convergence
//   guarantee", Algorithmica 38 (2004): Voronoi elements whose samples are seen under a large angle
//   approximate the medial axis. MedialPointSet::kVoronoiVertices keeps the Voronoi vertices whose
//   touching samples' normals span at least min_medial_angle (default 2 x 22.5°, Tight Cocone's
//   theta), a vertex-wise form of their angle condition, then applies the object-angle and inside
//   filters; their facet output and ratio condition (rho = 8) are not implemented. Poles alone were
//   too sparse for the slice analysis' k1 = 40 on the paper's rings (see the header).
//
// Two outputs: MedialAxisResult::axis, the filtered point set M for the slice analysis, and (on
// request) MedialAxisResult::union_of_balls, every validated ball before the object-angle filter:
// the union of balls that reconstructs the object (Amenta-Choi-Kolluri's polar balls, and the
// medial Voronoi vertices). Przybylski's filter is a simplification for grasping and removes the
// sheets bisecting 90° edges by design, so the reconstruction check belongs to the union.
//
// Speed (measured with bench_medial_axis and perf, see the README): the Delaunay input is joggled by
// 1e-8 rho (MedialAxisOptions::joggle) so that the degenerate ray-grid and analytic samples do not
// send CGAL's predicates to exact arithmetic, and the sequential triangulation uses the sequential
// data structure.
//
// This is the only translation unit that includes CGAL's Delaunay_triangulation_3.

#include "medial_grasp/medial/medial_axis.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <new>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Geometry>

#ifdef __linux__
#include <sys/mman.h>
#endif

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#endif

#include "coplanar_circle_filter.hpp"
#include "medial_axis_spatial.hpp"

namespace medial_grasp {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;

// The triangulation's traits: Epick with a floating-point filter in front of the coplanar
// in-circle predicate (coplanar_circle_filter.hpp); undecided cases go to Epick's predicate, so
// the predicate's answers, hence the triangulation, are unchanged (bench outputs bit-identical).
// Measured with callgrind on compute_medial_axis, 10^5 box samples: 3.46e9 -> 2.73e9 instructions.
struct DelaunayTraits : K {
  /// Same signature and answers as K::Coplanar_side_of_bounded_circle_3.
  struct Coplanar_side_of_bounded_circle_3 {
    using result_type = CGAL::Bounded_side;
    CGAL::Bounded_side operator()(const Point& p, const Point& q, const Point& r, const Point& t) const {
      const double pc[3] = {p.x(), p.y(), p.z()}, qc[3] = {q.x(), q.y(), q.z()};
      const double rc[3] = {r.x(), r.y(), r.z()}, tc[3] = {t.x(), t.y(), t.z()};
      const int side = medial_internal::coplanar_circle_side_filtered(pc, qc, rc, tc);
      if (side > 0) return CGAL::ON_BOUNDED_SIDE;
      if (side < 0) return CGAL::ON_UNBOUNDED_SIDE;
      return K().coplanar_side_of_bounded_circle_3_object()(p, q, r, t);
    }
  };
  Coplanar_side_of_bounded_circle_3 coplanar_side_of_bounded_circle_3_object() const { return {}; }
};

}  // namespace
}  // namespace medial_grasp

// Epick's structural filtering (an inexact walk before the exact point location) for the derived
// traits too: without it the located cells, hence the order of the triangulation's cells and the
// merge representatives, differ from Epick's (measured: the output changed).
namespace CGAL {
template <>
struct Triangulation_structural_filtering_traits<medial_grasp::DelaunayTraits> {
  using Use_structural_filtering_tag = Tag_true;
};
}  // namespace CGAL

namespace medial_grasp {
namespace {
using Vb = CGAL::Triangulation_vertex_base_with_info_3<std::uint32_t, K>;
using Cb = CGAL::Triangulation_cell_base_with_info_3<std::uint32_t, K,
                                                     CGAL::Delaunay_triangulation_cell_base_3<K>>;
// The sequential data structure by default; the concurrent one only for CGAL's parallel insertion
// (MedialAxisOptions::parallel_delaunay): its compact container with thread-local free lists cost
// about 10 % of the insertion time even when used from one thread.
using DelaunaySeq =
    CGAL::Delaunay_triangulation_3<DelaunayTraits,
                                   CGAL::Triangulation_data_structure_3<Vb, Cb, CGAL::Sequential_tag>>;
#ifdef CGAL_LINKED_WITH_TBB
using DelaunayPar =
    CGAL::Delaunay_triangulation_3<DelaunayTraits,
                                   CGAL::Triangulation_data_structure_3<Vb, Cb, CGAL::Parallel_tag>>;
#endif

constexpr double kPi = 3.14159265358979323846;
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Process CPU time (all threads) [s].
double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// splitmix64 finaliser.
std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t bits_of(double x) {
  x += 0.0;  // -0.0 -> +0.0: equal coordinates get equal bits
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// The Delaunay input point of sample p with unit normal n (MedialAxisOptions::joggle): p moved by at
// most `delta` per coordinate, by an offset that depends only on p's coordinates (equal samples
// stay equal). The coordinate along an axis-aligned normal is not moved: samples of an
// axis-aligned plane are exactly coplanar, and lifting them off it by delta turns the flat cells
// into slivers with huge circumspheres (measured: 10^6 box samples took 40 % more Delaunay time).
Point joggled(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double delta) {
  if (!(delta > 0.0)) return Point(p.x(), p.y(), p.z());
  std::uint64_t h = mix64(bits_of(p.x()) ^ 0x9E3779B97F4A7C15ULL);
  h = mix64(h ^ bits_of(p.y()));
  h = mix64(h ^ bits_of(p.z()));
  double q[3];
  for (int k = 0; k < 3; ++k) {
    h = mix64(h + 0x9E3779B97F4A7C15ULL);
    const double u = static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);  // [0, 1)
    q[k] = std::abs(n[k]) >= 1.0 - 1e-9 ? p[k] : p[k] + (2.0 * u - 1.0) * delta;
  }
  return Point(q[0], q[1], q[2]);
}

// Runs f(i) for i in [0, n), with TBB when `parallel` and available.
template <class F>
void for_each_index(std::size_t n, bool parallel, const F& f) {
#ifdef CGAL_LINKED_WITH_TBB
  if (parallel && n > 1024) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 512),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i) f(i);
                      });
    return;
  }
#else
  (void)parallel;
#endif
  for (std::size_t i = 0; i < n; ++i) f(i);
}

// Allocator of the per-cell and per-ball arrays (millions of entries at 10^6 samples). Buffers of
// at least kHugePageBytes are 2 MiB aligned and advised for transparent huge pages (Linux,
// madvise mode). glibc serves such buffers by a fresh mmap, so every 4 KiB page costs a
// first-touch fault (paravirtualised, expensive on the shared machine; perf: pvm_irq_enable under
// exc_page_fault). Measured with bench_medial_axis at 10^6 samples: salt can poles stage 3.2 ->
// 2.3 CPU-s, filters 0.60 -> 0.44 CPU-s; sphere poles 1.02 -> 0.88 CPU-s; results bit-identical.
// Smaller buffers use std::allocator.
template <class T>
struct BigBufferAllocator {
  using value_type = T;
  static constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;
  BigBufferAllocator() = default;
  template <class U>
  BigBufferAllocator(const BigBufferAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    if (n > std::numeric_limits<std::size_t>::max() / sizeof(T)) throw std::bad_alloc();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHugePageBytes) return std::allocator<T>().allocate(n);
    const std::size_t rounded = (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
    void* p = std::aligned_alloc(kHugePageBytes, rounded);
    if (p == nullptr) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    (void)madvise(p, rounded, MADV_HUGEPAGE);  // advice only: without THP the pages stay 4 KiB
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kHugePageBytes) {
      std::allocator<T>().deallocate(p, n);
    } else {
      std::free(p);
    }
  }
  template <class U>
  bool operator==(const BigBufferAllocator<U>&) const noexcept {
    return true;
  }
  template <class U>
  bool operator!=(const BigBufferAllocator<U>&) const noexcept {
    return false;
  }
};
template <class T>
using BigVector = std::vector<T, BigBufferAllocator<T>>;

void validate_options(const MedialAxisOptions& o) {
  auto bad = [](const std::string& what, double v) {
    std::ostringstream s;
    s << "MedialAxisOptions: " << what << " = " << v;
    throw std::invalid_argument(s.str());
  };
  if (!(o.min_object_angle >= 0.0 && o.min_object_angle <= kPi))
    bad("min_object_angle must be in [0, pi]", o.min_object_angle);
  if (!(o.min_relative_radius >= 0.0 && o.min_relative_radius <= 1.0))
    bad("min_relative_radius must be in [0, 1]", o.min_relative_radius);
  if (!(o.scale_axis_factor == 0.0 || (o.scale_axis_factor >= 1.0 && std::isfinite(o.scale_axis_factor))))
    bad("scale_axis_factor must be 0 (off) or >= 1", o.scale_axis_factor);
  if (!(o.merge_distance >= 0.0 && std::isfinite(o.merge_distance)))
    bad("merge_distance must be finite and >= 0", o.merge_distance);
  if (!(o.min_medial_angle >= 0.0 && o.min_medial_angle <= kPi))
    bad("min_medial_angle must be in [0, pi]", o.min_medial_angle);
  if (!(o.max_spoke_normal_angle >= 0.0 && o.max_spoke_normal_angle <= kPi))
    bad("max_spoke_normal_angle must be in [0, pi]", o.max_spoke_normal_angle);
  if (o.min_samples < 5) bad("min_samples must be >= 5", static_cast<double>(o.min_samples));
  if (!(o.joggle >= 0.0 && o.joggle <= 1e-3)) bad("joggle must be in [0, 1e-3]", o.joggle);
}

Status check_samples(const SurfaceSamples& s, BigVector<Eigen::Vector3d>* unit_normals) {
  if (s.normals.size() != s.points.size()) {
    std::ostringstream m;
    m << "compute_medial_axis: " << s.points.size() << " points but " << s.normals.size() << " normals";
    return Status(StatusCode::kInvalidInput, m.str());
  }
  if (!(std::isfinite(s.resolution) && s.resolution > 0.0)) {
    std::ostringstream m;
    m << "compute_medial_axis: resolution rho = " << s.resolution << " must be finite and > 0";
    return Status(StatusCode::kInvalidInput, m.str());
  }
  unit_normals->resize(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Eigen::Vector3d& p = s.points[i];
    const Eigen::Vector3d& n = s.normals[i];
    if (!p.allFinite() || !n.allFinite()) {
      std::ostringstream m;
      m << "compute_medial_axis: sample " << i << " is not finite (point " << p.transpose()
        << ", normal " << n.transpose() << ")";
      return Status(StatusCode::kInvalidInput, m.str());
    }
    const double len = n.norm();
    if (!(len > 1e-9)) {
      std::ostringstream m;
      m << "compute_medial_axis: sample " << i << " has a zero normal";
      return Status(StatusCode::kInvalidInput, m.str());
    }
    (*unit_normals)[i] = n / len;
  }
  return Status::ok_status();
}

// Largest angle between the unit vectors from c to the points (Przybylski's object angle). Exact
// for small sets; for large merged sets a two-sweep farthest-pair approximation on the sphere of
// directions (within a few degrees of the exact value, always a lower bound).
// With `normals` non-null the unit vectors are the samples' normals instead of the spokes.
double object_angle(const Eigen::Vector3d& c, const Eigen::Vector3d* pts, const Eigen::Vector3d* normals,
                    const std::uint32_t* idx, std::size_t count) {
  constexpr std::size_t kExactLimit = 48;
  if (count < 2) return 0.0;
  auto unit = [&](std::size_t k) {
    if (normals != nullptr) return normals[idx[k]];
    Eigen::Vector3d u = pts[idx[k]] - c;
    const double l = u.norm();
    return l > 0.0 ? Eigen::Vector3d(u / l) : Eigen::Vector3d::Zero();
  };
  double min_dot = 1.0;
  if (count <= kExactLimit) {
    Eigen::Vector3d u[kExactLimit];
    for (std::size_t k = 0; k < count; ++k) u[k] = unit(k);
    for (std::size_t a = 0; a < count; ++a)
      for (std::size_t b = a + 1; b < count; ++b) min_dot = std::min(min_dot, u[a].dot(u[b]));
  } else {
    Eigen::Vector3d a = unit(0);
    for (int sweep = 0; sweep < 3; ++sweep) {
      double best = 2.0;
      Eigen::Vector3d far = a;
      for (std::size_t k = 0; k < count; ++k) {
        const Eigen::Vector3d u = unit(k);
        const double d = a.dot(u);
        if (d < best) {
          best = d;
          far = u;
        }
      }
      min_dot = std::min(min_dot, best);
      a = far;
    }
  }
  return std::acos(std::clamp(min_dot, -1.0, 1.0));
}

// Affine dimension (0-3) of the samples, with CGAL's exact predicates on the original coordinates
// (the joggle would make coplanar samples span three dimensions). Linear; exits at the first four
// points in general position.
int affine_dimension(const std::vector<Eigen::Vector3d>& pts) {
  auto P = [&](std::size_t i) { return Point(pts[i].x(), pts[i].y(), pts[i].z()); };
  std::size_t i1 = 0, i2 = 0;
  for (i1 = 1; i1 < pts.size() && P(i1) == P(0); ++i1) {
  }
  if (i1 == pts.size()) return 0;
  for (i2 = i1 + 1; i2 < pts.size() && CGAL::collinear(P(0), P(i1), P(i2)); ++i2) {
  }
  if (i2 >= pts.size()) return 1;
  for (std::size_t i3 = i2 + 1; i3 < pts.size(); ++i3)
    if (CGAL::orientation(P(0), P(i1), P(i2), P(i3)) != CGAL::COPLANAR) return 3;
  return 2;
}

// The finite cells of the Delaunay triangulation: circumcentres (Voronoi vertices) computed from
// the original samples, squared radii (-1 when not finite) and vertex (sample) indices.
struct CellTable {
  std::size_t vertices = 0;
  int dimension = -1;
  BigVector<Eigen::Vector3d> circumcenter;
  BigVector<double> radius2;
  BigVector<std::array<std::uint32_t, 4>> vertex;
};

// Sequential triangulation: the loop of CGAL's Delaunay_triangulation_3::insert(first, last) for
// (point, info) pairs (the same spatial_sort call, so the same Hilbert/BRIO order, hints and
// triangulation), but sorting the pairs in place instead of copying them into three vectors grown
// by push_back, and with `parallel` with CGAL's Parallel_tag sort, which splits the top level on
// TBB and yields the same order (its median splits are the sequential ones).
void insert_samples(DelaunaySeq& dt, BigVector<std::pair<Point, std::uint32_t>>* input, bool parallel) {
  using Pair = std::pair<Point, std::uint32_t>;
  using Traits = CGAL::Spatial_sort_traits_adapter_3<K, CGAL::First_of_pair_property_map<Pair>>;
#ifdef CGAL_LINKED_WITH_TBB
  if (parallel) {
    CGAL::spatial_sort<CGAL::Parallel_tag>(input->begin(), input->end(), Traits());
  } else
#endif
  {
    (void)parallel;
    CGAL::spatial_sort<CGAL::Sequential_tag>(input->begin(), input->end(), Traits());
  }
  DelaunaySeq::Vertex_handle hint;
  for (const Pair& p : *input) {
    hint = dt.insert(p.first, hint);
    if (hint != DelaunaySeq::Vertex_handle()) hint->info() = p.second;
  }
}

#ifdef CGAL_LINKED_WITH_TBB
// Parallel triangulation: CGAL's range insertion (lock grid).
void insert_samples(DelaunayPar& dt, BigVector<std::pair<Point, std::uint32_t>>* input, bool /*parallel*/) {
  dt.insert(input->begin(), input->end());
}
#endif

// Inserts `input` into `dt` (spatially sorted: Hilbert order with BRIO) and fills the
// cell table; `t_cells` receives the time between insertion and cell extraction. Also flags the
// samples that have an inner pole (a finite incident cell with (c - p).n < 0) in `has_pole`.
template <class Dt>
void triangulate(Dt& dt, BigVector<std::pair<Point, std::uint32_t>>* input,
                 const std::vector<Eigen::Vector3d>& pts, const BigVector<Eigen::Vector3d>& normals,
                 bool parallel, MedialAxisStats* stats, CellTable* out, BigVector<std::uint8_t>* has_pole,
                 std::chrono::steady_clock::time_point* t_cells, double* cpu_cells) {
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = process_cpu_seconds();
  insert_samples(dt, input, parallel);
  BigVector<std::pair<Point, std::uint32_t>>().swap(*input);
  stats->delaunay_seconds = seconds_since(t0);
  stats->delaunay_cpu_seconds = process_cpu_seconds() - c0;
  *t_cells = std::chrono::steady_clock::now();
  *cpu_cells = process_cpu_seconds();
  out->vertices = dt.number_of_vertices();
  out->dimension = dt.dimension();
  if (out->dimension < 3) return;
  BigVector<typename Dt::Cell_handle> cells;
  cells.reserve(dt.number_of_finite_cells());
  for (typename Dt::Cell_handle c : dt.finite_cell_handles()) cells.push_back(c);
  out->circumcenter.resize(cells.size());
  out->radius2.resize(cells.size());
  out->vertex.resize(cells.size());
  // Relaxed atomic flags: several cells set the same sample's flag concurrently.
  BigVector<std::atomic<std::uint8_t>> pole_flag(pts.size());
  for_each_index(cells.size(), parallel, [&](std::size_t i) {
    const typename Dt::Cell_handle c = cells[i];
    std::array<std::uint32_t, 4>& v = out->vertex[i];
    for (int k = 0; k < 4; ++k) v[k] = c->vertex(k)->info();
    const Point cc = CGAL::circumcenter(Point(pts[v[0]].x(), pts[v[0]].y(), pts[v[0]].z()),
                                        Point(pts[v[1]].x(), pts[v[1]].y(), pts[v[1]].z()),
                                        Point(pts[v[2]].x(), pts[v[2]].y(), pts[v[2]].z()),
                                        Point(pts[v[3]].x(), pts[v[3]].y(), pts[v[3]].z()));
    const Eigen::Vector3d center(cc.x(), cc.y(), cc.z());
    out->circumcenter[i] = center;
    const double r2 = (center - pts[v[0]]).squaredNorm();
    const bool finite = center.allFinite() && std::isfinite(r2);
    out->radius2[i] = finite ? r2 : -1.0;
    if (!finite) return;
    for (int k = 0; k < 4; ++k)
      if ((center - pts[v[k]]).dot(normals[v[k]]) < 0.0) pole_flag[v[k]].store(1, std::memory_order_relaxed);
  });
  has_pole->resize(pts.size());
  for (std::size_t s = 0; s < pts.size(); ++s) (*has_pole)[s] = pole_flag[s].load(std::memory_order_relaxed);
}

struct GridKey {
  std::int64_t x, y, z;
  bool operator==(const GridKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct GridKeyHash {
  std::size_t operator()(const GridKey& k) const {
    std::uint64_t h = static_cast<std::uint64_t>(k.x) * 0x9E3779B97F4A7C15ULL;
    h ^= static_cast<std::uint64_t>(k.y) * 0xC2B2AE3D27D4EB4FULL + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(k.z) * 0x165667B19E3779F9ULL + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

}  // namespace

MedialAxisResult compute_medial_axis(const SurfaceSamples& samples, const MeshQuery* mesh,
                                     const MedialAxisOptions& options) {
  validate_options(options);
  const auto t_start = std::chrono::steady_clock::now();
  const double cpu_start = process_cpu_seconds();
  MedialAxisResult result;
  MedialAxisStats& stats = result.stats;
  stats.input_samples = samples.size();
  result.axis.resolution = samples.resolution;

  BigVector<Eigen::Vector3d> normals;
  result.status = check_samples(samples, &normals);
  if (!result.status.ok()) return result;
  const std::size_t n = samples.size();
  if (n > std::size_t{kNone - 1}) {
    result.status = Status(StatusCode::kInvalidInput, "compute_medial_axis: more than 2^32 - 2 samples");
    return result;
  }
  if (n < options.min_samples) {
    std::ostringstream m;
    m << "compute_medial_axis: " << n << " samples, at least " << options.min_samples << " needed";
    result.status = Status(StatusCode::kDegenerate, m.str());
    return result;
  }
  const double rho = samples.resolution;
  const std::vector<Eigen::Vector3d>& pts = samples.points;

  // --- Delaunay triangulation of the (joggled) samples; CGAL spatially sorts the range.
  BigVector<std::pair<Point, std::uint32_t>> input;
  input.reserve(n);
  Eigen::Vector3d lo = pts[0], hi = pts[0];
  const double joggle = options.joggle * rho;
  for (std::size_t i = 0; i < n; ++i) {
    input.emplace_back(joggled(pts[i], normals[i], joggle), static_cast<std::uint32_t>(i));
    lo = lo.cwiseMin(pts[i]);
    hi = hi.cwiseMax(pts[i]);
  }
  CellTable cells;
  BigVector<std::uint8_t> has_pole;
  auto t_poles = std::chrono::steady_clock::now();
  double cpu_poles = process_cpu_seconds();
  try {
#ifdef CGAL_LINKED_WITH_TBB
    if (options.parallel && options.parallel_delaunay) {
      const Eigen::Vector3d pad = Eigen::Vector3d::Constant(1e-6 + 1e-3 * (hi - lo).norm() + joggle);
      DelaunayPar::Lock_data_structure locking(
          CGAL::Bbox_3(lo.x() - pad.x(), lo.y() - pad.y(), lo.z() - pad.z(), hi.x() + pad.x(),
                       hi.y() + pad.y(), hi.z() + pad.z()),
          50);
      DelaunayPar dt(&locking);
      triangulate(dt, &input, pts, normals, options.parallel, &stats, &cells, &has_pole, &t_poles, &cpu_poles);
    } else
#endif
    {
      DelaunaySeq dt;
      triangulate(dt, &input, pts, normals, options.parallel, &stats, &cells, &has_pole, &t_poles, &cpu_poles);
    }
  } catch (const std::exception& e) {
    result.status = Status(StatusCode::kInternal, std::string("compute_medial_axis: CGAL: ") + e.what());
    return result;
  }
  stats.delaunay_vertices = cells.vertices;
  stats.duplicate_samples = n - stats.delaunay_vertices;
  if (cells.dimension == 3 && joggle > 0.0) cells.dimension = affine_dimension(pts);
  if (stats.delaunay_vertices < options.min_samples) {
    std::ostringstream m;
    m << "compute_medial_axis: only " << stats.delaunay_vertices << " distinct samples of " << n
      << " (duplicates removed), at least " << options.min_samples << " needed";
    result.status = Status(StatusCode::kDegenerate, m.str());
    return result;
  }
  if (cells.dimension < 3) {
    std::ostringstream m;
    m << "compute_medial_axis: the " << stats.delaunay_vertices << " distinct samples span only "
      << cells.dimension << " dimension(s) (all " << (cells.dimension == 2 ? "coplanar" : "collinear")
      << "): no solid to take the medial axis of";
    result.status = Status(StatusCode::kDegenerate, m.str());
    return result;
  }
  BigVector<Eigen::Vector3d>& circumcenter = cells.circumcenter;
  BigVector<double>& radius2 = cells.radius2;
  BigVector<std::array<std::uint32_t, 4>>& cell_vertices = cells.vertex;
  stats.finite_cells = circumcenter.size();

  // Distinct pole cells in sample order (deterministic), or every finite cell.
  BigVector<std::uint32_t> pole_cells;
  for (std::size_t s = 0; s < n; ++s) stats.poles += has_pole[s];
  BigVector<std::uint8_t>().swap(has_pole);
  if (options.point_set == MedialPointSet::kVoronoiVertices) {
    pole_cells.reserve(circumcenter.size());
    for (std::size_t i = 0; i < circumcenter.size(); ++i)
      if (radius2[i] >= 0.0) pole_cells.push_back(static_cast<std::uint32_t>(i));
  } else {
    // Inner pole of each sample: the farthest circumcentre with (c - p).n < 0.
    BigVector<double> best_r2(n, -1.0);
    BigVector<std::uint32_t> best_cell(n, kNone);
    for (std::size_t i = 0; i < circumcenter.size(); ++i) {
      if (radius2[i] < 0.0) continue;
      for (int k = 0; k < 4; ++k) {
        const std::uint32_t s = cell_vertices[i][k];
        if ((circumcenter[i] - pts[s]).dot(normals[s]) < 0.0 && radius2[i] > best_r2[s]) {
          best_r2[s] = radius2[i];
          best_cell[s] = static_cast<std::uint32_t>(i);
        }
      }
    }
    BigVector<char> seen(circumcenter.size(), 0);
    for (std::size_t s = 0; s < n; ++s) {
      if (best_cell[s] == kNone) continue;
      if (!seen[best_cell[s]]) {
        seen[best_cell[s]] = 1;
        pole_cells.push_back(best_cell[s]);
      }
    }
  }

  stats.candidates = pole_cells.size();

  // --- Merge coincident centres: representative-based hashing. The grid cell is
  // kMergeCellFactor * merge_h wide, so a centre looks into a neighbouring cell only along the axes
  // where it lies within merge_h of its cell's face (about two look-ups per centre instead of 27).
  // The cells live in a flat open-addressing table holding the first representative of each cell
  // (the cell's key is recomputed from that representative's centre), the others of the cell are
  // chained through next_in_cell: no allocation per cell or per centre. Measured at 10^6 samples
  // (box, sequential, shared machine under load): this stage took 22 s with a std::unordered_map of
  // per-cell vectors and 27 look-ups per centre (the hash look-ups dominated the profile), 8 s
  // now, most of it the circumcentres and the pole loop. Centres too far out for 64-bit cell
  // indices stay unmerged (Voronoi vertices of flat hull cells; they fail the inside test anyway).
  const double merge_h = options.merge_distance * rho;
  BigVector<std::uint32_t> group_of(pole_cells.size());
  BigVector<std::uint32_t> reps;  // index into pole_cells
  reps.reserve(pole_cells.size());
  BigVector<Eigen::Vector3d> rep_center;  // centre of each group's representative
  if (merge_h > 0.0) {
    constexpr double kMergeCellFactor = 8.0;
    constexpr double kMaxCell = 1e15;  // |cell index| bound, well inside int64
    const double cell = kMergeCellFactor * merge_h;
    auto key_of = [&](const Eigen::Vector3d& c) {
      return GridKey{static_cast<std::int64_t>(std::floor(c.x() / cell)),
                     static_cast<std::int64_t>(std::floor(c.y() / cell)),
                     static_cast<std::int64_t>(std::floor(c.z() / cell))};
    };
    std::size_t capacity = 16;
    while (capacity < 2 * pole_cells.size()) capacity *= 2;
    const std::size_t mask = capacity - 1;
    BigVector<std::uint32_t> table(capacity, kNone);  // slot -> first group of a cell
    BigVector<std::uint32_t> next_in_cell;              // group -> next group of the same cell
    next_in_cell.reserve(pole_cells.size());
    rep_center.reserve(pole_cells.size());
    const GridKeyHash hasher;
    // Slot of `key`: the slot holding its cell, or the empty slot where it would go.
    auto slot_of = [&](const GridKey& key) {
      std::uint64_t z = static_cast<std::uint64_t>(hasher(key));  // splitmix64 finaliser
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
      std::size_t h = static_cast<std::size_t>(z ^ (z >> 31)) & mask;
      while (table[h] != kNone && !(key_of(rep_center[table[h]]) == key))
        h = (h + 1) & mask;
      return h;
    };
    for (std::size_t i = 0; i < pole_cells.size(); ++i) {
      const Eigen::Vector3d& c = circumcenter[pole_cells[i]];
      std::uint32_t found = kNone;
      if (!((c / cell).cwiseAbs().maxCoeff() < kMaxCell)) {
        group_of[i] = static_cast<std::uint32_t>(reps.size());
        reps.push_back(static_cast<std::uint32_t>(i));
        rep_center.push_back(c);
        next_in_cell.push_back(kNone);
        continue;
      }
      const GridKey key = key_of(c);
      // Per axis: the neighbouring cell (-1 or +1) the merge ball reaches into, or 0.
      int reach[3];
      const std::int64_t k[3] = {key.x, key.y, key.z};
      for (int a = 0; a < 3; ++a) {
        const double f = c[a] - static_cast<double>(k[a]) * cell;  // offset in the cell [m]
        reach[a] = f < merge_h ? -1 : (f > cell - merge_h ? 1 : 0);
      }
      const std::size_t own_slot = slot_of(key);
      for (int dx = 0; dx <= (reach[0] != 0 ? 1 : 0) && found == kNone; ++dx)
        for (int dy = 0; dy <= (reach[1] != 0 ? 1 : 0) && found == kNone; ++dy)
          for (int dz = 0; dz <= (reach[2] != 0 ? 1 : 0) && found == kNone; ++dz) {
            const std::size_t sl =
                dx == 0 && dy == 0 && dz == 0
                    ? own_slot
                    : slot_of(GridKey{key.x + dx * reach[0], key.y + dy * reach[1], key.z + dz * reach[2]});
            for (std::uint32_t g = table[sl]; g != kNone; g = next_in_cell[g])
              if ((rep_center[g] - c).squaredNorm() <= merge_h * merge_h) {
                found = g;
                break;
              }
          }
      if (found == kNone) {
        found = static_cast<std::uint32_t>(reps.size());
        reps.push_back(static_cast<std::uint32_t>(i));
        rep_center.push_back(c);
        next_in_cell.push_back(table[own_slot]);
        table[own_slot] = found;
      }
      group_of[i] = found;
    }
  } else {
    for (std::size_t i = 0; i < pole_cells.size(); ++i) {
      group_of[i] = static_cast<std::uint32_t>(i);
      reps.push_back(static_cast<std::uint32_t>(i));
    }
  }
  const std::size_t m = reps.size();
  stats.after_merge = m;
  // Touching samples of each group (CSR layout): the vertices of all its cells.
  BigVector<std::uint32_t> offset(m + 1, 0);
  for (std::size_t i = 0; i < pole_cells.size(); ++i) offset[group_of[i] + 1] += 4;
  for (std::size_t g = 0; g < m; ++g) offset[g + 1] += offset[g];
  BigVector<std::uint32_t> touching(offset[m]);
  {
    BigVector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
    for (std::size_t i = 0; i < pole_cells.size(); ++i)
      for (int k = 0; k < 4; ++k) touching[fill[group_of[i]]++] = cell_vertices[pole_cells[i]][k];
  }
  // Ball of each group: centre of the representative, largest Delaunay radius of its cells.
  BigVector<Eigen::Vector3d> center(m);
  BigVector<double> radius(m, 0.0);
  if (rep_center.size() == m) {
    center = std::move(rep_center);
  } else {
    for (std::size_t g = 0; g < m; ++g) center[g] = circumcenter[pole_cells[reps[g]]];
  }
  for (std::size_t i = 0; i < pole_cells.size(); ++i)
    radius[group_of[i]] = std::max(radius[group_of[i]], std::sqrt(radius2[pole_cells[i]]));
  BigVector<Eigen::Vector3d>().swap(circumcenter);
  BigVector<double>().swap(radius2);
  BigVector<std::array<std::uint32_t, 4>>().swap(cell_vertices);
  stats.poles_seconds = seconds_since(t_poles);
  stats.poles_cpu_seconds = process_cpu_seconds() - cpu_poles;

  // --- Per-ball filters (object angle, inside test, radius snap), in parallel. `valid`: the ball
  // passes the medial condition, the inside test and the snap (the union of balls); `keep`: it
  // also passes the object-angle filter (the axis). Balls failing the object angle are validated
  // only for the union (MedialAxisOptions::keep_union_of_balls).
  const auto t_filter = std::chrono::steady_clock::now();
  const double cpu_filter = process_cpu_seconds();
  const bool want_union = options.keep_union_of_balls;
  BigVector<double> angle(m, 0.0);
  BigVector<char> keep(m, 0);
  BigVector<char> valid(m, 0);
  BigVector<char> angle_ok(m, 0);
  BigVector<char> medial_ok(m, 0);
  const bool medial_condition =
      options.point_set == MedialPointSet::kVoronoiVertices && options.min_medial_angle > 0.0;
  const double cos_spoke = std::cos(options.max_spoke_normal_angle);
  const bool use_mesh = mesh != nullptr && options.snap_to_mesh;
  const Eigen::Vector3d* angle_normals =
      options.object_angle_mode == ObjectAngleMode::kNormals ? normals.data() : nullptr;
  for_each_index(m, options.parallel, [&](std::size_t g) {
    const std::uint32_t* idx = touching.data() + offset[g];
    const std::size_t count = offset[g + 1] - offset[g];
    angle[g] = object_angle(center[g], pts.data(), angle_normals, idx, count);
    if (medial_condition) {
      const double normal_angle = angle_normals != nullptr
                                      ? angle[g]
                                      : object_angle(center[g], pts.data(), normals.data(), idx, count);
      if (normal_angle + 1e-12 < options.min_medial_angle) return;
    }
    medial_ok[g] = 1;
    angle_ok[g] = angle[g] + 1e-12 >= options.min_object_angle ? 1 : 0;
    if (!angle_ok[g] && !want_union) return;
    const Eigen::Vector3d& c = center[g];
    double r = radius[g];
    if (options.inside) {
      if (!options.inside(c)) return;
    } else if (use_mesh) {
      if (!mesh->is_inside(c)) return;
    }
    if (use_mesh) {
      r = mesh->distance(c);
    } else {
      // Normals only: spokes must agree with the outward normals; the radius is the distance to
      // the nearest tangent plane of the touching samples (never more than the Delaunay radius).
      for (std::size_t k = 0; k < count; ++k) {
        const Eigen::Vector3d spoke = pts[idx[k]] - c;
        const double len = spoke.norm();
        const double along = spoke.dot(normals[idx[k]]);
        if (!options.inside && along < cos_spoke * len) return;
        r = std::min(r, std::max(along, 0.0));
      }
    }
    if (!(r > 0.0) || !std::isfinite(r)) return;
    radius[g] = r;
    valid[g] = 1;
    keep[g] = angle_ok[g];
  });
  for (std::size_t g = 0; g < m; ++g) {
    stats.after_medial_angle += medial_ok[g] ? 1 : 0;
    stats.after_object_angle += angle_ok[g] ? 1 : 0;
    stats.after_inside += keep[g] ? 1 : 0;
  }
  result.union_of_balls.resolution = samples.resolution;
  if (want_union) {
    MedialAxis& u = result.union_of_balls;
    for (std::size_t g = 0; g < m; ++g) stats.union_balls += valid[g] ? 1 : 0;
    u.centers.reserve(stats.union_balls);
    u.radii.reserve(stats.union_balls);
    u.object_angles.reserve(stats.union_balls);
    for (std::size_t g = 0; g < m; ++g) {
      if (!valid[g]) continue;
      u.centers.push_back(center[g]);
      u.radii.push_back(radius[g]);
      u.object_angles.push_back(angle[g]);
    }
  }

  // --- Relative radius floor.
  if (options.min_relative_radius > 0.0) {
    double r_max = 0.0;
    for (std::size_t g = 0; g < m; ++g)
      if (keep[g]) r_max = std::max(r_max, radius[g]);
    for (std::size_t g = 0; g < m; ++g)
      if (keep[g] && radius[g] < options.min_relative_radius * r_max) keep[g] = 0;
  }
  std::vector<Eigen::Vector3d> kept_c;
  std::vector<double> kept_r, kept_a;
  for (std::size_t g = 0; g < m; ++g) {
    if (!keep[g]) continue;
    kept_c.push_back(center[g]);
    kept_r.push_back(radius[g]);
    kept_a.push_back(angle[g]);
  }
  stats.after_radius_floor = kept_c.size();

  // --- Scale-axis style pruning.
  if (options.scale_axis_factor >= 1.0 && !kept_c.empty()) {
    const std::vector<bool> swallowed =
        medial_internal::scale_axis_swallowed(kept_c, kept_r, options.scale_axis_factor);
    std::size_t w = 0;
    for (std::size_t i = 0; i < kept_c.size(); ++i) {
      if (swallowed[i]) continue;
      kept_c[w] = kept_c[i];
      kept_r[w] = kept_r[i];
      kept_a[w] = kept_a[i];
      ++w;
    }
    kept_c.resize(w);
    kept_r.resize(w);
    kept_a.resize(w);
  }
  stats.after_scale_axis = kept_c.size();
  stats.filter_seconds = seconds_since(t_filter);
  stats.filter_cpu_seconds = process_cpu_seconds() - cpu_filter;

  result.axis.centers = std::move(kept_c);
  result.axis.radii = std::move(kept_r);
  result.axis.object_angles = std::move(kept_a);
  stats.total_seconds = seconds_since(t_start);
  stats.total_cpu_seconds = process_cpu_seconds() - cpu_start;
  if (result.axis.size() == 0) {
    std::ostringstream msg;
    msg << "compute_medial_axis: no ball survived the filters (" << stats.poles << " poles, "
        << stats.after_merge << " merged, " << stats.after_medial_angle << " medial, "
        << stats.after_object_angle << " with object angle >= "
        << options.min_object_angle << " rad, " << stats.after_inside << " inside)";
    result.status = Status(StatusCode::kDegenerate, msg.str());
  }
  return result;
}

}  // namespace medial_grasp
