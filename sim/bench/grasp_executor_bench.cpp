// Bench (not a test): time per evaluated candidate (approach, close, quality) with the ARMAR-III
// hand on the eight paper objects, surface-normal candidates (Berenson-style: Pd = -n at sampled
// points, 8 rolls, d_back 0 and 0.025 m), one thread. Prints median and 90th percentile of wall
// time per part and of the thread CPU time per candidate, plus epsilon time by contact count.
//   grasp_executor_bench [MAX_CANDIDATES_PER_OBJECT=400] [OBJECT ...]
// e.g. /tmp/b/medial_grasp_sim/grasp_executor_bench 400 (the build directory of medial_grasp_sim).
// The approach/close/quality columns are wall-clock (GraspResult's own times; inflated on a loaded
// machine), the CPU column is the thread CPU time of the whole execute() call.
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "hand_collision.hpp"
#include "medial_grasp/perception/mesh_query.hpp"
#include "medial_grasp/perception/paper_objects.hpp"
#include "medial_grasp/perception/surface_sampler.hpp"
#include "medial_grasp/sim/grasp_executor.hpp"

namespace {

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5));
  return v[k];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace medial_grasp;
  const int max_candidates = argc > 1 ? std::max(1, std::atoi(argv[1])) : 400;
  std::vector<std::string> names;
  for (int i = 2; i < argc; ++i) names.emplace_back(argv[i]);
  if (names.empty()) names = paper_object_names();
  HandModel hand;
  const Status s = HandModel::load_builtin("armar3_right", &hand);
  if (!s.ok()) {
    std::fprintf(stderr, "error: %s\n", s.to_string().c_str());
    return 2;
  }
  std::printf("| object | candidates | FC %% | approach ms med/p90 | close ms med/p90 | quality ms med/p90 | total ms med/p90 | CPU ms med/p90 | CPU ms mean |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  std::vector<double> all_total, all_cpu;
  std::map<std::size_t, std::vector<double>> quality_by_contacts;
  for (const auto& name : names) {
    const PaperObject paper = paper_object(name);
    SamplingOptions sampling;
    sampling.resolution = paper.resolution;
    sampling.all_crossings = false;
    const SurfaceSamples samples = sample_surface(paper.mesh, sampling);
    GraspObject object(paper.mesh, samples.center_of_mass, samples.max_radius, name);
    ExecutorOptions executor_options;
    // GRASP_BENCH_PATCH_TOLERANCE=0 turns contact patches off (compare with builds without them).
    if (const char* patch = std::getenv("GRASP_BENCH_PATCH_TOLERANCE")) executor_options.patch_tolerance = std::atof(patch);
    GraspExecutor executor(hand, object, executor_options);
    {
      // Collision back-end comparison on this object: FCL box-mesh distance (OBB-RSS tree) for the
      // index distal link, vs CGAL (perception's MeshQuery AABB tree) closest-point queries at the
      // link box's 8 corners and 6 face centres (an approximation, 14 queries per link).
      HandCollision collision(hand, object);
      MeshQuery query(paper.mesh);
      const int link = hand.link_index("index_link1");
      const auto& shape = hand.links()[static_cast<std::size_t>(link)].shapes.at(0);
      double fcl_ms = 0.0, cgal_ms = 0.0;
      int n = 0;
      for (std::size_t i = 0; i < samples.size() && n < 200; i += std::max<std::size_t>(1, samples.size() / 200), ++n) {
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        X.translation() = samples.points[i] + 0.01 * samples.normals[i];
        double t0 = thread_cpu_ms();
        volatile double d1 = collision.link_object(link, X, 1e9).distance;
        fcl_ms += thread_cpu_ms() - t0;
        t0 = thread_cpu_ms();
        double d2 = 1e9;
        for (int k = 0; k < 14; ++k) {
          Eigen::Vector3d p = Eigen::Vector3d::Zero();
          if (k < 8) {
            p = Eigen::Vector3d((k & 1 ? 0.5 : -0.5) * shape.size.x(), (k & 2 ? 0.5 : -0.5) * shape.size.y(), (k & 4 ? 0.5 : -0.5) * shape.size.z());
          } else {
            p[(k - 8) / 2] = ((k - 8) % 2 ? 0.5 : -0.5) * shape.size[(k - 8) / 2];
          }
          d2 = std::min(d2, query.distance(X * shape.X_LS * p));
        }
        volatile double sink = d2;
        (void)sink;
        (void)d1;
        cgal_ms += thread_cpu_ms() - t0;
      }
      std::fprintf(stderr, "%s: %zu triangles; per link query: FCL box-mesh distance %.1f us, CGAL 14 closest points %.1f us\n",
                   name.c_str(), paper.mesh.faces.size(), 1e3 * fcl_ms / std::max(1, n), 1e3 * cgal_ms / std::max(1, n));
    }
    std::vector<GraspCandidate> candidates;
    const std::size_t stride = std::max<std::size_t>(1, samples.size() * 16 / static_cast<std::size_t>(max_candidates));
    for (std::size_t i = 0; i < samples.size() && static_cast<int>(candidates.size()) < max_candidates; i += stride) {
      for (int k = 0; k < 8; ++k) {
        for (double d_back : {0.0, 0.025}) {
          GraspCandidate c;
          c.id = static_cast<std::uint32_t>(candidates.size());
          c.approach_O = -samples.normals[i];
          c.target_O = samples.points[i];
          c.roll = 0.125 * M_PI * k;
          c.preshape = "power";
          c.d_back = d_back;
          candidates.push_back(c);
        }
      }
    }
    std::vector<double> approach, close, quality, total, cpu;
    std::vector<GraspResult> results;
    int fc = 0;
    std::vector<double> object_calls, link_calls, triangle_calls;
    for (const auto& c : candidates) {
      collision_counters() = {};
      const double t0 = thread_cpu_ms();
      const GraspResult r = executor.execute(c);
      cpu.push_back(thread_cpu_ms() - t0);
      object_calls.push_back(static_cast<double>(collision_counters().object_calls));
      link_calls.push_back(static_cast<double>(collision_counters().link_calls));
      triangle_calls.push_back(static_cast<double>(collision_counters().triangle_calls));
      results.push_back(r);
      approach.push_back(r.approach_ms);
      close.push_back(r.close_ms);
      quality.push_back(r.quality_ms);
      total.push_back(r.time_ms);
      if (r.quality.force_closure) ++fc;
      quality_by_contacts[std::min<std::size_t>(r.contacts.size(), 12)].push_back(r.quality_ms);
    }
    // What makes the slowest 10 % (by CPU) slow: their mean parts and iteration counts against
    // the other 90 %.
    {
      const double p90 = percentile(cpu, 0.9);
      struct Mean {
        double n = 0, cpu = 0, approach = 0, close = 0, quality = 0, approach_steps = 0, close_steps = 0, contacts = 0,
               contact_found = 0, reused = 0, object_calls = 0, link_calls = 0, triangle_calls = 0;
      } slow, rest;
      for (std::size_t i = 0; i < results.size(); ++i) {
        Mean& m = cpu[i] >= p90 ? slow : rest;
        const GraspResult& r = results[i];
        m.n += 1;
        m.cpu += cpu[i];
        m.approach += r.approach_ms;
        m.close += r.close_ms;
        m.quality += r.quality_ms;
        m.approach_steps += r.approach_steps;
        m.close_steps += r.close_steps;
        m.contacts += static_cast<double>(r.contacts.size());
        m.contact_found += r.approach_contact ? 1 : 0;
        m.reused += r.candidate.d_back > 0.0 ? 1 : 0;  // the approach is reused for the second d_back
        m.object_calls += object_calls[i];
        m.link_calls += link_calls[i];
        m.triangle_calls += triangle_calls[i];
      }
      for (Mean* m : {&slow, &rest}) {
        const double k = std::max(1.0, m->n);
        std::fprintf(stderr,
                     "  %s %s (%.0f): CPU %.3f ms = approach %.3f + close %.3f + quality %.3f ms; approach steps %.1f, "
                     "close steps %.1f, contacts %.1f, met the object %.0f %%, second d_back %.0f %%; FCL calls link-object %.1f, "
                     "link-link %.1f, link-triangle %.1f\n",
                     name.c_str(), m == &slow ? "slowest 10%" : "other 90%  ", m->n, m->cpu / k, m->approach / k,
                     m->close / k, m->quality / k, m->approach_steps / k, m->close_steps / k, m->contacts / k,
                     100.0 * m->contact_found / k, 100.0 * m->reused / k, m->object_calls / k, m->link_calls / k, m->triangle_calls / k);
      }
    }
    all_total.insert(all_total.end(), total.begin(), total.end());
    all_cpu.insert(all_cpu.end(), cpu.begin(), cpu.end());
    double cpu_sum = 0.0;
    for (double v : cpu) cpu_sum += v;
    std::printf("| %s | %zu | %.1f | %.3f / %.3f | %.3f / %.3f | %.3f / %.3f | %.3f / %.3f | %.3f / %.3f | %.3f |\n",
                name.c_str(), candidates.size(), 100.0 * fc / std::max<std::size_t>(1, candidates.size()),
                percentile(approach, 0.5), percentile(approach, 0.9), percentile(close, 0.5), percentile(close, 0.9),
                percentile(quality, 0.5), percentile(quality, 0.9), percentile(total, 0.5), percentile(total, 0.9),
                percentile(cpu, 0.5), percentile(cpu, 0.9), cpu_sum / static_cast<double>(std::max<std::size_t>(1, cpu.size())));
    std::fflush(stdout);
  }
  std::printf("\nall objects: total ms median %.3f p90 %.3f; thread CPU ms median %.3f p90 %.3f (goal: <= 2 ms median)\n",
              percentile(all_total, 0.5), percentile(all_total, 0.9), percentile(all_cpu, 0.5), percentile(all_cpu, 0.9));
  std::printf("\n| contacts | grasps | quality ms median | p90 |\n|---|---|---|---|\n");
  for (const auto& [n, v] : quality_by_contacts) {
    std::printf("| %zu%s | %zu | %.3f | %.3f |\n", n, n == 12 ? "+" : "", v.size(), percentile(v, 0.5), percentile(v, 0.9));
  }
  return 0;
}
