// Bench of the medial axis (issue "Medial axis"): time and peak memory of compute_medial_axis() for
// 1e4, 1e5 and 1e6 samples of a sphere, a box and a paper object, and the ball counts after each
// filter; plus, at the paper's resolution, the medial point density per slice for the slice
// analysis (points per slice of thickness rho and 2-D convex-hull boundary points, against the
// paper's k1 = 40). Each case runs in a forked child so that getrusage's peak RSS is per case.
//
//   bench_medial_axis [--sizes 10000,100000,1000000] [--shapes sphere,box,salt_can]
//                     [--point-set poles|voronoi] [--min-angle 120] [--medial-angle 45]
//                     [--sequential] [--parallel-delaunay] [--density-only] [--no-density]
//                     [--union] [--joggle 1e-8]
// Columns: candidate balls after each stage (merged coincident centres, the medial condition of
// the Voronoi vertices, the object angle, the inside test, the final count after the radius floor
// and the scale axis, the union of balls with --union), the wall times w_* of the stages
// (Delaunay, poles/merge, filters, total) [s], the process CPU times c_* of the same stages (all
// threads; less distorted by other load) [s] and the peak RSS of the case [MiB] (includes building
// the samples). Timings on the shared 2-core machine are only comparable within one run.

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "medial_grasp/medial/medial_axis.hpp"
#include "medial_grasp/perception/paper_objects.hpp"
#include "medial_grasp/perception/surface_sampler.hpp"

namespace mg = medial_grasp;

namespace {

constexpr double kPi = 3.14159265358979323846;

mg::SurfaceSamples sphere_samples(std::size_t n, double r) {
  mg::SurfaceSamples s;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (std::size_t i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (static_cast<double>(i) + 0.5) / static_cast<double>(n);
    const double rr = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Eigen::Vector3d u(rr * std::cos(golden * static_cast<double>(i)),
                            rr * std::sin(golden * static_cast<double>(i)), z);
    s.points.push_back(r * u);
    s.normals.push_back(u);
  }
  s.resolution = std::sqrt(4.0 * kPi * r * r / static_cast<double>(n));
  return s;
}

// Jittered grids on the faces of an 8 x 6 x 20 cm box, spacing chosen for about n samples.
mg::SurfaceSamples box_samples(std::size_t n) {
  const Eigen::Vector3d size(0.08, 0.06, 0.20);
  const double area = 2.0 * (size.x() * size.y() + size.y() * size.z() + size.x() * size.z());
  const double rho = std::sqrt(area / static_cast<double>(n));
  mg::SurfaceSamples s;
  s.resolution = rho;
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> jit(-0.25, 0.25);
  const Eigen::Vector3d half = size / 2;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const int nu = std::max(1, static_cast<int>(std::lround(size[u] / rho)));
    const int nv = std::max(1, static_cast<int>(std::lround(size[v] / rho)));
    for (int side = -1; side <= 1; side += 2)
      for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
          Eigen::Vector3d p, nrm = Eigen::Vector3d::Zero();
          p[axis] = side * half[axis];
          p[u] = -half[u] + size[u] * (i + 0.5 + jit(gen)) / nu;
          p[v] = -half[v] + size[v] * (j + 0.5 + jit(gen)) / nv;
          nrm[axis] = side;
          s.points.push_back(p);
          s.normals.push_back(nrm);
        }
  }
  return s;
}

mg::TriangleMesh box_mesh() {
  mg::TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1 ? 0.04 : -0.04), (i & 2 ? 0.03 : -0.03), (i & 4 ? 0.10 : -0.10));
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

// Samples of a paper object at about n samples (resolution scaled from a probe at the paper's rho).
mg::SurfaceSamples paper_samples(const mg::PaperObject& obj, std::size_t n, const mg::MeshQuery& q) {
  mg::SamplingOptions so;
  so.resolution = obj.resolution;
  const mg::SurfaceSamples probe = mg::sample_surface(q, so);
  if (n == 0) return probe;
  so.resolution = obj.resolution * std::sqrt(static_cast<double>(probe.size()) / static_cast<double>(n));
  return mg::sample_surface(q, so);
}

void print_case(const std::string& shape, const mg::SurfaceSamples& s, const mg::MeshQuery* mesh,
                const mg::MedialAxisOptions& o) {
  const mg::MedialAxisResult r = mg::compute_medial_axis(s, mesh, o);
  const mg::MedialAxisStats& st = r.stats;
  std::printf("%-9s %8zu %8.2e %4s %8zu %8zu %8zu %7zu %7zu %7zu %7zu %8zu | %6.2f %6.2f %6.2f %6.2f | %6.2f "
              "%6.2f %6.2f %6.2f %7.0f  %s\n",
              shape.c_str(), s.size(), s.resolution, mesh ? "yes" : "no", st.poles, st.candidates,
              st.after_merge, st.after_medial_angle, st.after_object_angle, st.after_inside,
              st.after_scale_axis, st.union_balls, st.delaunay_seconds, st.poles_seconds, st.filter_seconds,
              st.total_seconds, st.delaunay_cpu_seconds, st.poles_cpu_seconds, st.filter_cpu_seconds,
              st.total_cpu_seconds, peak_rss_mib(), r.status.ok() ? "ok" : r.status.to_string().c_str());
  std::fflush(stdout);
}

// Andrew's monotone chain; returns how many of `pts` lie within `tol` of the hull boundary.
std::size_t hull_boundary_count(std::vector<Eigen::Vector2d> pts, double tol) {
  if (pts.size() < 3) return pts.size();
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  if (h.size() < 3) return pts.size();
  std::size_t count = 0;
  for (const Eigen::Vector2d& p : pts) {
    double best = 1e300;
    for (std::size_t e = 0; e < h.size(); ++e) {
      const Eigen::Vector2d a = h[e], b = h[(e + 1) % h.size()];
      const Eigen::Vector2d ab = b - a;
      const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
      best = std::min(best, (a + t * ab - p).norm());
    }
    if (best <= tol) ++count;
  }
  return count;
}

// Points per slice along z (thickness rho) and hull-boundary counts, for the slice analysis.
void print_density(const std::string& name, const mg::MedialAxis& axis, double rho) {
  std::map<long, std::vector<Eigen::Vector2d>> slices;
  for (const Eigen::Vector3d& c : axis.centers)
    slices[std::lround(c.z() / rho)].emplace_back(c.x(), c.y());
  std::vector<std::size_t> counts, hulls;
  for (const auto& [k, pts] : slices) {
    counts.push_back(pts.size());
    hulls.push_back(hull_boundary_count(pts, rho / 10.0));
  }
  auto median = [](std::vector<std::size_t> v) {
    if (v.empty()) return std::size_t{0};
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  std::size_t over_k1 = 0;
  for (std::size_t h : hulls) over_k1 += h > 40 ? 1 : 0;
  std::printf("%-14s balls %6zu slices %3zu points/slice min %4zu median %4zu max %5zu | hull boundary "
              "median %4zu max %4zu, slices with > k1=40: %zu\n",
              name.c_str(), axis.size(), slices.size(),
              counts.empty() ? 0 : *std::min_element(counts.begin(), counts.end()), median(counts),
              counts.empty() ? 0 : *std::max_element(counts.begin(), counts.end()), median(hulls),
              hulls.empty() ? 0 : *std::max_element(hulls.begin(), hulls.end()), over_k1);
  std::fflush(stdout);
}

template <class F>
void in_child(const F& f) {
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    f();
    std::fflush(stdout);
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) std::printf("  (case failed: status %d)\n", status);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Medial axis bench: time, peak memory and ball counts per filter"};
  std::vector<std::size_t> sizes{10000, 100000, 1000000};
  std::vector<std::string> shapes{"sphere", "box", "salt_can"};
  std::string point_set = "voronoi";
  bool sequential = false, density_only = false, no_density = false;
  double min_angle_deg = 120.0;
  app.add_option("--sizes", sizes, "Sample counts")->delimiter(',');
  app.add_option("--shapes", shapes, "sphere, box or a paper object name")->delimiter(',');
  app.add_option("--point-set", point_set, "poles or voronoi")->check(CLI::IsMember({"poles", "voronoi"}));
  app.add_option("--min-angle", min_angle_deg, "Object-angle threshold [deg]");
  double medial_angle_deg = 45.0;
  app.add_option("--medial-angle", medial_angle_deg, "Medial condition of the Voronoi vertices [deg]");
  app.add_flag("--sequential", sequential, "Single-threaded Delaunay and filters");
  bool parallel_delaunay = false;
  app.add_flag("--parallel-delaunay", parallel_delaunay, "CGAL's parallel Delaunay insertion (lock grid)");
  bool keep_union = false;
  app.add_flag("--union", keep_union, "Also validate the balls the object-angle filter drops (union_of_balls)");
  double joggle = mg::MedialAxisOptions().joggle;
  app.add_option("--joggle", joggle, "Delaunay input joggle relative to rho (0: off)");
  app.add_flag("--density-only", density_only, "Only the per-slice density of the paper objects");
  app.add_flag("--no-density", no_density, "Skip the per-slice density table");
  CLI11_PARSE(app, argc, argv);

  mg::MedialAxisOptions o;
  o.parallel = !sequential;
  o.parallel_delaunay = parallel_delaunay;
  o.min_object_angle = min_angle_deg * kPi / 180.0;
  o.min_medial_angle = medial_angle_deg * kPi / 180.0;
  o.point_set = point_set == "voronoi" ? mg::MedialPointSet::kVoronoiVertices : mg::MedialPointSet::kPoles;
  o.keep_union_of_balls = keep_union;
  o.joggle = joggle;

  if (!density_only) {
    std::printf("%-9s %8s %8s %4s %8s %8s %8s %7s %7s %7s %7s %8s | %6s %6s %6s %6s | %6s %6s %6s %6s %7s\n",
                "shape", "samples", "rho[m]", "mesh", "poles", "candid.", "merged", "medial", "angle",
                "inside", "final", "union", "w_del", "w_pole", "w_filt", "w_tot", "c_del", "c_pole", "c_filt",
                "c_tot", "peakMiB");
    for (const std::string& shape : shapes)
      for (std::size_t n : sizes)
        in_child([&] {
          if (shape == "sphere") {
            print_case(shape, sphere_samples(n, 0.05), nullptr, o);
          } else if (shape == "box") {
            const mg::MeshQuery q(box_mesh());
            print_case(shape, box_samples(n), &q, o);
          } else {
            const mg::PaperObject obj = mg::paper_object(shape);
            const mg::MeshQuery q(obj.mesh);
            print_case(shape, paper_samples(obj, n, q), &q, o);
          }
        });
  }
  if (!no_density) {
    std::printf("\nMedial point density per slice (spacing rho along z) at the paper's rho, point set %s, "
                "object angle >= %.0f deg:\n",
                point_set.c_str(), min_angle_deg);
    for (const std::string& name : mg::paper_object_names())
      in_child([&] {
        const mg::PaperObject obj = mg::paper_object(name);
        const mg::MeshQuery q(obj.mesh);
        const mg::SurfaceSamples s = paper_samples(obj, 0, q);
        const mg::MedialAxisResult r = mg::compute_medial_axis(s, &q, o);
        print_density(name, r.axis, obj.resolution);
      });
  }
  return 0;
}
