#include "medial_grasp/pipeline/pipeline.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>

#include "evaluator.hpp"
#include "viewer_geometry.hpp"
#include "medial_grasp/medial/candidate_generator.hpp"
#include "medial_grasp/medial/medial_axis.hpp"
#include "medial_grasp/medial/slice_analysis.hpp"
#include "medial_grasp/perception/mesh_query.hpp"
#include "medial_grasp/perception/object_loader.hpp"
#include "medial_grasp/perception/occupancy_map.hpp"
#include "medial_grasp/perception/paper_objects.hpp"
#include "medial_grasp/perception/surface_sampler.hpp"
#include "medial_grasp/sim/hand_model.hpp"
#include "planners.hpp"
#include "stages.hpp"
#include "voxel_mesh.hpp"

namespace medial_grasp {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

Status invalid(const std::string& message) { return Status(StatusCode::kInvalidInput, message); }

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

// Sampling rays per bounding-box side above which an object is refused: far beyond any graspable
// object (20 m at the paper's 1 cm), almost always a unit mistake (millimetres read as metres).
constexpr double kMaxSamplingCellsPerSide = 2000.0;

// An object that the sampling grid of spacing rho cannot resolve (smaller than one cell) or that
// needs an absurd number of rays is refused with the sizes and a hint about --units.
Status check_object_scale(const TriangleMesh& mesh, double rho, const std::string& object) {
  if (mesh.vertices.empty()) return Status();
  Eigen::Vector3d lo = mesh.vertices.front(), hi = lo;
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double extent = (hi - lo).maxCoeff();
  std::ostringstream msg;
  if (extent < rho) {
    msg << "object '" << object << "' is only " << extent << " m across, smaller than the sampling resolution "
        << rho << " m (wrong units? see --units, or lower --resolution)";
  } else if (extent / rho > kMaxSamplingCellsPerSide) {
    msg << "object '" << object << "' is " << extent << " m across: more than " << kMaxSamplingCellsPerSide
        << " sampling rays per side at resolution " << rho << " m (wrong units? e.g. --units mm)";
  } else {
    return Status();
  }
  return invalid(msg.str());
}

// Serialised progress, the time budget and cancellation.
class Context {
 public:
  Context(const PlanOptions& options, const ProgressCallback& progress, const CancellationToken* cancel)
      : progress_(progress), cancel_(cancel), start_(Clock::now()) {
    if (options.time_budget_s > 0.0) {
      deadline_ = start_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.time_budget_s));
    }
  }
  void emit(const char* stage, std::size_t done, std::size_t total) const {
    if (!progress_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    progress_(ProgressEvent{stage, done, total});
  }
  bool cancelled() const { return cancel_ != nullptr && cancel_->cancelled(); }
  bool timed_out() const { return deadline_ && Clock::now() > *deadline_; }
  bool stop() const { return cancelled() || timed_out(); }
  // The status of a plan stopped early.
  Status stop_status(const std::string& where) const {
    if (cancelled()) return Status(StatusCode::kCancelled, "cancelled during " + where);
    return Status(StatusCode::kTimeout, "time budget ran out during " + where);
  }
  Clock::time_point start() const { return start_; }

 private:
  const ProgressCallback& progress_;
  const CancellationToken* cancel_;
  Clock::time_point start_;
  std::optional<Clock::time_point> deadline_;
  mutable std::mutex mutex_;
};

bool is_octomap_path(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".bt" || ext == ".ot";
}

using detail::Input;

// The object as an occupancy map gives it: the map, and the boundary of its occupied voxels
// (Taubin-smoothed `smoothing` times) as the mesh (collision and ray queries), in the map's frame.
Status input_from_map(OccupancyMap&& map, const std::string& name, int smoothing, Input* in) {
  if (map.occupied_leaf_count() == 0) return invalid("OctoMap '" + name + "' has no occupied voxel");
  std::vector<Eigen::Vector3d> points;
  std::vector<std::vector<std::size_t>> polygons;
  detail::voxel_boundary_soup(map.occupied_voxel_centers(), map.resolution(), &points, &polygons);
  detail::taubin_smooth(polygons, smoothing, &points);
  LoadOptions load;
  load.place_on_support_plane = false;  // Samples of the map are in the file's frame.
  in->report = MeshReport();
  Status s = mesh_from_soup(points, polygons, load, name, &in->mesh, &in->report);
  if (!s.ok()) return s;
  in->map.emplace(std::move(map));
  in->query = std::make_unique<MeshQuery>(in->mesh);
  return Status();
}

// Partial views: replaces the loaded model by its completed simulated depth scan (the planners see
// only the scan) and returns the model in `truth` for the evaluation.
Status scan_stage(const PlanOptions& options, Input* in, TriangleMesh* truth, ObjectInfo* info) {
  if (in->map) return invalid("--views: needs a mesh or a built-in object, '" + options.object + "' is an OctoMap");
  DepthScanOptions scan;
  scan.num_views = options.depth_views;
  scan.octree_resolution = options.depth_voxel;
  OccupancyMap map;
  std::size_t points = 0;
  try {
    map = simulate_depth_scan(in->mesh, scan, &points);
    if (map.occupied_leaf_count() == 0) return invalid("--views: no view of '" + options.object + "' saw the object");
    mark_unseen_occupied(&map);
  } catch (const std::invalid_argument& e) {
    return invalid(std::string("--views: ") + e.what());
  }
  *truth = std::move(in->mesh);
  Status s = input_from_map(std::move(map), options.object, options.map_smoothing, in);
  if (!s.ok()) return s;
  std::ostringstream w;
  w << "planned on a simulated depth scan from " << options.depth_views << " view(s) (" << points << " points, "
    << options.depth_voxel << " m voxels, unseen cells inside the seen box solid); grasps evaluated on the model";
  info->warnings.push_back(w.str());
  return Status();
}

Status load_input(const PlanOptions& options, const detail::InlineObject* inline_object, Input* in, ObjectInfo* info) {
  namespace fs = std::filesystem;
  info->source = options.object;
  const bool inline_map = inline_object != nullptr && inline_object->octomap != nullptr;
  if (inline_object != nullptr && !inline_map) {
    // Already loaded by the sender (scale, up axis applied): validated again, in its own frame.
    std::vector<std::vector<std::size_t>> polygons;
    polygons.reserve(inline_object->mesh.faces.size());
    for (const auto& f : inline_object->mesh.faces) {
      polygons.push_back({static_cast<std::size_t>(f[0]), static_cast<std::size_t>(f[1]), static_cast<std::size_t>(f[2])});
    }
    Status s = mesh_from_soup(inline_object->mesh.vertices, polygons, LoadOptions(), options.object, &in->mesh, &in->report);
    if (!s.ok()) return s;
    info->name = fs::path(options.object).stem().string();
    info->warnings = inline_object->warnings;
    info->triangles = static_cast<std::int64_t>(in->mesh.triangle_count());
  } else if (inline_map || is_octomap_path(options.object)) {
    OccupancyMap map;
    Status s = inline_map ? OccupancyMap::from_blob(*inline_object->octomap, options.object, &map)
                          : OccupancyMap::load(options.object, &map);
    if (!s.ok()) return s;
    s = input_from_map(std::move(map), options.object, options.map_smoothing, in);
    if (!s.ok()) return s;
    info->name = fs::path(options.object).stem().string();
    info->warnings = in->report.warnings;
    info->warnings.push_back("OctoMap input: collision mesh is the boundary of the occupied voxels");
    if (options.up != "z" && options.up != "+z") info->warnings.push_back("--up ignored for OctoMap input");
    if (options.unit_scale != 1.0) info->warnings.push_back("--units ignored for OctoMap input");
    info->triangles = 0;
  } else {
    LoadOptions load;
    load.scale = options.unit_scale;
    Status s = parse_up_axis(options.up, &load.up);
    if (!s.ok()) return invalid("--up: " + s.message());
    LoadedObject object;
    s = load_object(options.object, load, &object);
    if (!s.ok()) return s;
    in->mesh = std::move(object.mesh);
    in->report = std::move(object.report);
    in->builtin = object.builtin;
    in->paper = std::move(object.paper);
    info->name = in->builtin ? in->paper.name : fs::path(options.object).stem().string();
    if (in->builtin) info->source = "builtin:" + in->paper.name;
    info->warnings = in->report.warnings;
    info->triangles = static_cast<std::int64_t>(in->mesh.triangle_count());
  }
  if (!in->query) in->query = std::make_unique<MeshQuery>(in->mesh);
  return Status();
}

void record_slices(const SliceAnalysis& analysis, GeometryRecord* geo) {
  for (const Slice& slice : analysis.slices) {
    SliceRecord rec;
    rec.height = analysis.frame.offset + analysis.frame.spacing * slice.index;
    for (const Cluster& c : slice.clusters) {
      SliceClusterRecord cr;
      cr.structure = slice_structure_name(c.structure);
      for (const Eigen::Vector2d& q : c.points) cr.points.push_back(analysis.frame.to_object(q, slice.index));
      for (const auto& e : c.mst_edges) cr.mst_edges.push_back({e.first, e.second});
      rec.clusters.push_back(std::move(cr));
    }
    geo->slices.push_back(std::move(rec));
  }
}

double resolved(const std::optional<double>& value, double fallback) { return value ? *value : fallback; }

// Scalar and list parameters as the result file records them.
void record_params(const PlanOptions& o, double rho, double baseline_spacing, const std::vector<double>& d_back,
                   const std::vector<double>& handle_d_back, PlanResult* r) {
  r->params = {{"resolution", rho},
               {"unit_scale", o.unit_scale},
               {"friction", o.friction},
               {"cone_edges", o.cone_edges},
               {"k1", o.k1},
               {"k2", o.k2},
               {"k3", o.k3},
               {"d_thresh", resolved(o.d_thresh, 5.0 * rho)},
               {"d_cut", resolved(o.d_cut, 5.0 * rho)},
               {"slice_spacing", resolved(o.slice_spacing, rho)},
               {"rolls", o.rolls},
               {"baseline_spacing", baseline_spacing},
               {"jitter", o.jitter ? 1.0 : 0.0},
               {"support_obstacle", o.support_obstacle ? 1.0 : 0.0},
               {"support_lift", o.support_lift},
               {"top", o.top},
               {"robust_samples", o.robust_samples},
               {"time_budget_s", o.time_budget_s}};
  if (o.depth_views > 0) {
    r->params["depth_views"] = o.depth_views;
    r->params["depth_voxel"] = o.depth_voxel;
  }
  r->params["map_smoothing"] = o.map_smoothing;
  r->params["min_object_angle_deg"] = o.min_object_angle * 180.0 / M_PI;
  if (o.planner == PlannerKind::kMedial) {
    r->params["rest_against_thumb"] = o.rest_against_thumb ? 1.0 : 0.0;
    r->params["thumb_clearance"] = o.thumb_clearance;
    r->params["choose_thumb_side"] = o.choose_thumb_side ? 1.0 : 0.0;
    r->params["star_symmetry_over_adjacent_planes"] = o.star_symmetry_over_adjacent_planes ? 1.0 : 0.0;
    r->params["end_face_limit"] = o.end_face_limit ? 1.0 : 0.0;
    r->params["long_axis_slicing"] = o.long_axis_slicing ? 1.0 : 0.0;
    r->params["flat_top_grasps"] = o.flat_top_grasps ? 1.0 : 0.0;
    r->params["pinch_thin_objects"] = o.pinch_thin_objects ? 1.0 : 0.0;
  }
  r->param_lists = {{"d_back", d_back}};
  if (!handle_d_back.empty()) r->param_lists["handle_d_back"] = handle_d_back;
}

Status load_hand(const PlanOptions& options, HandModel* hand) {
  if (options.hand_urdf.empty()) {
    return HandModel::load_builtin(options.left_hand ? "armar3_left" : "armar3_right", hand);
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(options.hand_urdf, ec)) {
    return Status(StatusCode::kIoError, "--hand: no such file '" + options.hand_urdf + "'");
  }
  const std::string ext = std::filesystem::path(options.hand_urdf).extension().string();
  return ext == ".json" ? HandModel::load(options.hand_urdf, hand) : HandModel::load_urdf(options.hand_urdf, hand);
}

// Evaluates candidates [0, n) on `jobs` threads; stops taking new candidates when the context says
// so. Returns how many were evaluated: always a prefix, since candidates are handed out in order
// and a worker either finishes its run or marks its first unevaluated candidate (results past the
// first mark are dropped).
std::size_t evaluate_all(const std::vector<GraspCandidate>& candidates, detail::CandidateEvaluator& evaluator,
                         int jobs, const Context& ctx, std::vector<GraspRecord>* records, Status* error) {
  const std::size_t n = candidates.size();
  records->assign(n, GraspRecord());
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  // Candidates go out in runs of kChunk consecutive ones: the d_back variants of one approach are
  // adjacent and share the executor's approach cache only on the same worker.
  // A worker that stops inside its run marks where: the evaluated prefix ends at the first mark.
  constexpr std::size_t kChunk = 8;
  std::atomic<std::size_t> cut{n};
  auto worker = [&](int w) {
    for (;;) {
      if (ctx.stop() || failed.load()) return;
      const std::size_t first = next.fetch_add(kChunk);
      if (first >= n) return;
      for (std::size_t i = first; i < std::min(first + kChunk, n); ++i) {
        if (i > first && (ctx.stop() || failed.load())) {
          std::size_t c = cut.load();
          while (i < c && !cut.compare_exchange_weak(c, i)) {
          }
          return;
        }
        const auto t0 = Clock::now();
        GraspRecord rec;
        try {
          rec = evaluator.evaluate(candidates[i], w);
        } catch (const std::exception& e) {
          std::lock_guard<std::mutex> lock(error_mutex);
          if (!failed.exchange(true)) {
            *error = Status(StatusCode::kInternal, "evaluation of candidate " + std::to_string(i) + " failed: " + e.what());
          }
        }
        rec.id = static_cast<std::int64_t>(i);
        rec.time_ms = 1000.0 * seconds_since(t0);
        (*records)[i] = std::move(rec);
        ctx.emit("evaluation", done.fetch_add(1) + 1, n);
      }
    }
  };
  std::vector<std::thread> threads;
  const int count = std::max(1, jobs);
  for (int t = 1; t < count; ++t) threads.emplace_back(worker, t);
  worker(0);
  for (auto& t : threads) t.join();
  const std::size_t evaluated = std::min({next.load(), n, cut.load()});
  records->resize(evaluated);
  return evaluated;
}

// Robust quality of the best candidates by epsilon, then the K best by robust quality. Stops
// early (returns false, r->top ranks what was scored) when the context says so: the time budget
// covers the ranking too.
bool rank_top(const std::vector<GraspCandidate>& candidates, detail::CandidateEvaluator& evaluator,
              const PlanOptions& options, int jobs, const Context& ctx, PlanResult* r) {
  r->top.clear();
  if (options.top <= 0 || options.robust_samples <= 0) return true;
  std::vector<std::int64_t> order;
  for (const GraspRecord& g : r->grasps) {
    if (g.force_closure) order.push_back(g.id);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::int64_t a, std::int64_t b) { return r->grasps[a].epsilon > r->grasps[b].epsilon; });
  // Robust quality re-ranks a pool three times the size asked for.
  order.resize(std::min<std::size_t>(order.size(), static_cast<std::size_t>(3 * options.top)));
  std::atomic<std::size_t> next{0};
  auto worker = [&](int w) {
    for (;;) {
      if (ctx.stop()) return;
      const std::size_t k = next.fetch_add(1);
      if (k >= order.size()) return;
      const std::int64_t id = order[k];
      r->grasps[id].robust = evaluator.robust(candidates[id], w);
      ctx.emit("robust", k + 1, order.size());
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < std::max(1, jobs); ++t) threads.emplace_back(worker, t);
  worker(0);
  for (auto& t : threads) t.join();
  std::vector<std::int64_t> ranked;
  for (std::int64_t id : order) {
    if (r->grasps[id].robust) ranked.push_back(id);
  }
  std::stable_sort(ranked.begin(), ranked.end(), [&](std::int64_t a, std::int64_t b) {
    const RobustRecord& ra = *r->grasps[a].robust;
    const RobustRecord& rb = *r->grasps[b].robust;
    if (ra.fc_rate != rb.fc_rate) return ra.fc_rate > rb.fc_rate;
    if (ra.epsilon_mean != rb.epsilon_mean) return ra.epsilon_mean > rb.epsilon_mean;
    return r->grasps[a].epsilon > r->grasps[b].epsilon;
  });
  ranked.resize(std::min<std::size_t>(ranked.size(), static_cast<std::size_t>(options.top)));
  r->top = ranked;
  return next.load() >= order.size();
}

}  // namespace

namespace detail {

Status load_stage(const PlanOptions& options, const InlineObject* inline_object, LoadedPlan* loaded,
                  PlanResult* r) {
  Input& in = loaded->in;
  Status s = load_input(options, inline_object, &in, &r->object);
  if (!s.ok()) return s;
  s = load_hand(options, &loaded->hand);
  if (!s.ok()) return s;
  r->hand = loaded->hand.spec().name;
  r->approach_axis = approach_convention_name(options.approach_axis);
  loaded->rho = options.resolution ? *options.resolution : (in.builtin ? in.paper.resolution : 0.01);
  s = check_object_scale(in.mesh, loaded->rho, options.object);
  if (!s.ok()) return s;
  loaded->baseline_spacing = resolved(options.baseline_spacing, in.builtin ? in.paper.resolution : 0.01);
  loaded->d_back = options.d_back;
  if (loaded->d_back.empty()) loaded->d_back = in.builtin ? in.paper.d_back : std::vector<double>{0.0, 0.025};
  loaded->handle_d_back = options.d_back.empty() && in.builtin ? in.paper.handle_d_back : std::vector<double>{};
  record_params(options, loaded->rho, loaded->baseline_spacing, loaded->d_back, loaded->handle_d_back, r);
  return Status();
}

Status sampling_stage(const PlanOptions& options, const LoadedPlan& loaded, SurfaceSamples* samples) {
  const Input& in = loaded.in;
  try {
    if (options.planner != PlannerKind::kSurfaceNormal) {
      SamplingOptions so;
      so.resolution = loaded.rho;
      so.jitter = options.jitter;
      so.seed = options.seed;
      so.inner_cylinder = options.opening == "on" ? InnerCylinderMode::kOn
                          : options.opening == "off" ? InnerCylinderMode::kOff : InnerCylinderMode::kAuto;
      // A smoothed map boundary is sampled as a mesh is; the staircase by walking the map's cells.
      *samples = in.map && options.map_smoothing == 0 ? sample_occupancy(*in.map, so) : sample_surface(*in.query, so);
    } else {
      *samples = SurfaceSamples();
      set_object_properties(in.mesh, samples);
    }
  } catch (const std::invalid_argument& e) {
    return invalid(std::string("sampling: ") + e.what());
  }
  return Status();
}

void set_object_info(const SurfaceSamples& props, ObjectInfo* info) {
  info->bbox_min = props.bbox_min;
  info->bbox_max = props.bbox_max;
  info->center_of_mass = props.center_of_mass;
  info->center_of_mass_kind = center_of_mass_kind_name(props.center_of_mass_kind);
  info->max_radius = props.max_radius;
}

Status medial_axis_stage(const PlanOptions& options, const LoadedPlan& loaded, const SurfaceSamples& samples,
                         MedialAxis* axis) {
  const Input& in = loaded.in;
  MedialAxisOptions mo;
  mo.parallel = false;  // Bit-for-bit reproducible results for equal seeds.
  mo.min_object_angle = options.min_object_angle;
  if (in.map) {
    const OccupancyMap* map = &*in.map;
    mo.inside = [map](const Eigen::Vector3d& p) { return map->is_occupied(p); };
  }
  MedialAxisResult mr = compute_medial_axis(samples, &*in.query, mo);
  if (!mr.status.ok()) return Status(mr.status.code(), "medial axis of '" + options.object + "': " + mr.status.message());
  *axis = std::move(mr.axis);
  return Status();
}

namespace {

/// The slice analysis options of a plan (paper §II-C), along the support normal.
SliceAnalysisOptions slice_options(const PlanOptions& options, const LoadedPlan& loaded) {
  const double rho = loaded.rho;
  SliceAnalysisOptions so;
  so.rho = rho;
  so.slice_spacing = resolved(options.slice_spacing, rho);
  so.d_cut_factor = resolved(options.d_cut, 5.0 * rho) / rho;
  so.d_thresh_factor = resolved(options.d_thresh, 5.0 * rho) / rho;
  so.k1 = options.k1;
  so.k2 = options.k2;
  so.k3 = options.k3;
  return so;
}

}  // namespace

SliceAnalysis slice_stage(const PlanOptions& options, const LoadedPlan& loaded, const MedialAxis& axis) {
  return analyze_slices(axis, slice_options(options, loaded));
}

void record_slice_counts(const SliceAnalysis& analysis, PlanCounts* counts) {
  counts->slices = static_cast<std::int64_t>(analysis.slices.size());
  for (int k = 0; k < static_cast<int>(analysis.class_counts.size()); ++k) {
    if (analysis.class_counts[k] > 0) {
      counts->clusters[slice_structure_name(static_cast<SliceStructure>(k))] =
          static_cast<std::int64_t>(analysis.class_counts[k]);
    }
  }
}

Status candidate_stage(const PlanOptions& options, const LoadedPlan& loaded, const MedialAxis& axis,
                       const SliceAnalysis* analysis, CandidateSet* set) {
  const Input& in = loaded.in;
  const HandModel& hand = loaded.hand;
  const std::vector<double>& d_back = loaded.d_back;
  const std::vector<double>& handle_d_back = loaded.handle_d_back;
  // Heuristic 7's ball is the one this hand grasps when moved the evaluator's way.
  const HandSpec spec = hand.description().to_hand_spec(options.approach_axis);
  if (options.planner == PlannerKind::kMedial) {
    if (analysis == nullptr) throw std::invalid_argument("candidate_stage: the medial planner needs the slices");
    CandidateGeneratorOptions go;
    go.d_back = d_back;
    go.rest_against_thumb = options.rest_against_thumb;
    go.pinch_thin_objects = options.pinch_thin_objects;
    go.thumb_clearance = options.thumb_clearance;
    go.choose_thumb_side = options.choose_thumb_side;
    go.star_symmetry_over_adjacent_planes = options.star_symmetry_over_adjacent_planes;
    go.end_face_limit = options.end_face_limit;
    go.flat_top_grasps = options.flat_top_grasps;
    go.support_normal = analysis->frame.axis;
    if (!handle_d_back.empty()) {
      go.handle_d_back = handle_d_back;
      go.handle_box_min = in.paper.handle_box_min;
      go.handle_box_max = in.paper.handle_box_max;
    }
    std::vector<const SliceAnalysis*> analyses{analysis};
    SliceAnalysis along_long_axis;
    if (options.long_axis_slicing) {
      if (const auto long_axis = lying_long_axis(axis, analysis->frame.axis)) {
        SliceAnalysisOptions so = slice_options(options, loaded);
        so.axis = *long_axis;
        along_long_axis = analyze_slices(axis, so);
        analyses.push_back(&along_long_axis);
      }
    }
    *set = generate_candidates(axis, analyses, spec, &*in.query, go);
  } else {
    Status s = detail::other_planner_candidates(options, axis, spec, *in.query, loaded.baseline_spacing, d_back, set);
    if (!s.ok()) return s;
  }
  if (!set->status.ok()) return Status(set->status.code(), "candidates for '" + options.object + "': " + set->status.message());
  return Status();
}

}  // namespace detail

namespace {

Status plan_impl(const PlanOptions& options, PlanResult* r, const Context& ctx) {
  const auto t_total = Clock::now();
  *r = PlanResult();
  r->planner = planner_kind_name(options.planner);
  r->seed = options.seed;
  Status s = validate_plan_options(options);
  if (!s.ok()) return s;

  // Load.
  auto t0 = Clock::now();
  ctx.emit("load", 0, 1);
  auto loaded = std::make_unique<detail::LoadedPlan>();
  s = detail::load_stage(options, nullptr, loaded.get(), r);
  if (!s.ok()) return s;
  Input& in = loaded->in;
  HandModel& hand = loaded->hand;
  r->timing_s.load = seconds_since(t0);
  ctx.emit("load", 1, 1);
  if (options.record_geometry) {
    r->geometry.vertices = in.mesh.vertices;
    r->geometry.faces = in.mesh.faces;
    r->geometry.hand = detail::hand_geometry_record(hand);
  }
  TriangleMesh truth;  // The model the grasps are evaluated on when planning on a scan.
  if (options.depth_views > 0) {
    ctx.emit("scan", 0, 1);
    s = scan_stage(options, &in, &truth, &r->object);
    if (!s.ok()) return s;
    ctx.emit("scan", 1, 1);
  }
  const TriangleMesh& evaluation_mesh = options.depth_views > 0 ? truth : in.mesh;
  if (ctx.stop()) return ctx.stop_status("load");

  // Sampling (§II-A): every planner but the baseline, which casts its own rays.
  SurfaceSamples samples;
  t0 = Clock::now();
  if (options.planner != PlannerKind::kSurfaceNormal) ctx.emit("sampling", 0, 1);
  s = detail::sampling_stage(options, *loaded, &samples);
  if (!s.ok()) return s;
  if (options.planner != PlannerKind::kSurfaceNormal) ctx.emit("sampling", 1, 1);
  detail::set_object_info(samples, &r->object);
  if (options.depth_views > 0) {
    // Epsilon's torque reference and the object record describe the model the grasps are tested on.
    SurfaceSamples model;
    set_object_properties(truth, &model);
    detail::set_object_info(model, &r->object);
  }
  r->counts.samples = static_cast<std::int64_t>(samples.size());
  r->timing_s.sampling = seconds_since(t0);
  if (options.record_geometry) {
    r->geometry.sample_points = samples.points;
    r->geometry.sample_normals = samples.normals;
  }
  if (!(r->object.max_radius > 0.0)) return Status(StatusCode::kDegenerate, "object '" + options.object + "' has zero extent");
  if (ctx.stop()) return ctx.stop_status("sampling");

  // Medial axis (§II-B).
  MedialAxis axis;
  if (options.planner != PlannerKind::kSurfaceNormal) {
    t0 = Clock::now();
    ctx.emit("medial_axis", 0, 1);
    s = detail::medial_axis_stage(options, *loaded, samples, &axis);
    if (!s.ok()) return s;
    r->counts.medial_points = static_cast<std::int64_t>(axis.size());
    r->timing_s.medial_axis = seconds_since(t0);
    ctx.emit("medial_axis", 1, 1);
    if (options.record_geometry) {
      r->geometry.medial_centers = axis.centers;
      r->geometry.medial_radii = axis.radii;
    }
    if (ctx.stop()) return ctx.stop_status("medial axis");
  }

  // Slices (§II-C) and candidates (§II-D), or the other planners.
  CandidateSet set;
  try {
    if (options.planner == PlannerKind::kMedial) {
      t0 = Clock::now();
      ctx.emit("slices", 0, 1);
      const SliceAnalysis analysis = detail::slice_stage(options, *loaded, axis);
      detail::record_slice_counts(analysis, &r->counts);
      if (options.record_geometry) record_slices(analysis, &r->geometry);
      r->timing_s.slices = seconds_since(t0);
      ctx.emit("slices", 1, 1);
      if (ctx.stop()) return ctx.stop_status("slices");
      t0 = Clock::now();
      ctx.emit("candidates", 0, 1);
      s = detail::candidate_stage(options, *loaded, axis, &analysis, &set);
    } else {
      t0 = Clock::now();
      ctx.emit("candidates", 0, 1);
      s = detail::candidate_stage(options, *loaded, axis, nullptr, &set);
    }
  } catch (const std::invalid_argument& e) {
    return invalid(std::string("candidates: ") + e.what());
  }
  if (!s.ok()) return s;
  r->counts.generated = static_cast<std::int64_t>(set.generated);
  r->counts.filtered_by_size = static_cast<std::int64_t>(set.filtered_by_size);
  r->counts.candidates = static_cast<std::int64_t>(set.candidates.size());
  r->timing_s.candidates = seconds_since(t0);
  ctx.emit("candidates", 1, 1);
  if (ctx.stop()) return ctx.stop_status("candidate generation");

  // Evaluation (§III) on a thread pool, results in candidate order.
  t0 = Clock::now();
  const int jobs = options.jobs > 0 ? options.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::unique_ptr<detail::CandidateEvaluator> evaluator;
  s = detail::make_evaluator(hand, evaluation_mesh, r->object, options, jobs, &evaluator);
  if (!s.ok()) return s;
  Status eval_error;
  const std::size_t evaluated = evaluate_all(set.candidates, *evaluator, jobs, ctx, &r->grasps, &eval_error);
  if (!eval_error.ok()) return eval_error;
  r->counts.evaluated = static_cast<std::int64_t>(evaluated);
  r->counts.force_closure = std::count_if(r->grasps.begin(), r->grasps.end(), [](const GraspRecord& g) { return g.force_closure; });
  const bool ranked = rank_top(set.candidates, *evaluator, options, jobs, ctx, r);
  r->timing_s.evaluation = seconds_since(t0);
  r->timing_s.total = seconds_since(t_total);
  if (evaluated < set.candidates.size()) {
    return ctx.stop_status("evaluation (" + std::to_string(evaluated) + " of " + std::to_string(set.candidates.size()) +
                           " candidates evaluated)");
  }
  if (!ranked) return ctx.stop_status("robust ranking of the top " + std::to_string(options.top) + " grasps");
  return Status();
}

}  // namespace

const char* planner_kind_name(PlannerKind kind) {
  switch (kind) {
    case PlannerKind::kMedial: return "medial";
    case PlannerKind::kGrid: return "grid";
    case PlannerKind::kSurfaceNormal: return "surface-normal";
  }
  return "unknown";
}

bool parse_planner_kind(const std::string& name, PlannerKind* kind) {
  if (name == "medial") *kind = PlannerKind::kMedial;
  else if (name == "grid") *kind = PlannerKind::kGrid;
  else if (name == "surface-normal" || name == "surface_normal") *kind = PlannerKind::kSurfaceNormal;
  else return false;
  return true;
}

Status validate_plan_options(const PlanOptions& o) {
  auto num = [](double v) { return std::to_string(v); };
  if (o.object.empty()) return invalid("OBJECT: empty");
  if (o.resolution && !positive_finite(*o.resolution)) return invalid("--resolution: must be positive, got " + num(*o.resolution));
  if (o.resolution && *o.resolution > 1.0) return invalid("--resolution: " + num(*o.resolution) + " m is larger than 1 m");
  if (!positive_finite(o.unit_scale)) return invalid("--units: factor must be positive, got " + num(o.unit_scale));
  UpAxis up;
  if (!parse_up_axis(o.up, &up).ok()) return invalid("--up: unknown axis '" + o.up + "' (x, y, z, -x, -y, -z)");
  if (o.opening != "auto" && o.opening != "on" && o.opening != "off") return invalid("--opening: expected auto, on or off, got '" + o.opening + "'");
  if (!(std::isfinite(o.k1) && o.k1 >= 0.0)) return invalid("--k1: must be non-negative, got " + num(o.k1));
  if (!(std::isfinite(o.k2) && o.k2 >= 0.0)) return invalid("--k2: must be non-negative, got " + num(o.k2));
  if (!(std::isfinite(o.k3) && o.k3 >= 0.0)) return invalid("--k3: must be non-negative, got " + num(o.k3));
  if (o.d_thresh && !positive_finite(*o.d_thresh)) return invalid("--d-thresh: must be positive, got " + num(*o.d_thresh));
  if (o.d_cut && !positive_finite(*o.d_cut)) return invalid("--d-cut: must be positive, got " + num(*o.d_cut));
  if (o.slice_spacing && !positive_finite(*o.slice_spacing)) return invalid("--slice-spacing: must be positive, got " + num(*o.slice_spacing));
  if (o.baseline_spacing && !positive_finite(*o.baseline_spacing)) return invalid("--baseline-spacing: must be positive, got " + num(*o.baseline_spacing));
  for (double d : o.d_back) {
    if (!(std::isfinite(d) && d >= 0.0 && d < 1.0)) return invalid("--d-back: values must be in [0, 1) m, got " + num(d));
  }
  if (o.rolls < 1 || o.rolls > 360) return invalid("--rolls: must be in [1, 360], got " + std::to_string(o.rolls));
  if (!(std::isfinite(o.friction) && o.friction >= 0.0 && o.friction <= 10.0)) return invalid("--friction: must be in [0, 10], got " + num(o.friction));
  if (o.cone_edges < 3 || o.cone_edges > 64) return invalid("--cone-edges: must be in [3, 64], got " + std::to_string(o.cone_edges));
  if (o.jobs < 0 || o.jobs > 1024) return invalid("--jobs: must be in [0, 1024], got " + std::to_string(o.jobs));
  if (o.top < 0) return invalid("--top: must not be negative, got " + std::to_string(o.top));
  if (o.robust_samples < 0 || o.robust_samples > 10000) return invalid("--robust-samples: must be in [0, 10000], got " + std::to_string(o.robust_samples));
  if (o.depth_views < 0 || o.depth_views > 1000) return invalid("--views: must be in [0, 1000], got " + std::to_string(o.depth_views));
  if (!(std::isfinite(o.min_object_angle) && o.min_object_angle >= 0.0 && o.min_object_angle <= M_PI)) {
    return invalid("--min-object-angle: must be in [0, 180] deg, got " + num(o.min_object_angle * 180.0 / M_PI));
  }
  if (!(std::isfinite(o.support_lift) && o.support_lift >= 0.0 && o.support_lift < 1.0)) {
    return invalid("--table-lift: must be in [0, 1) m, got " + num(o.support_lift));
  }
  if (!(std::isfinite(o.thumb_clearance) && o.thumb_clearance >= 0.0 && o.thumb_clearance < 1.0)) {
    return invalid("--thumb-clearance: must be in [0, 1) m, got " + num(o.thumb_clearance));
  }
  if (o.map_smoothing < 0 || o.map_smoothing > 1000) {
    return invalid("--map-smoothing: must be in [0, 1000], got " + std::to_string(o.map_smoothing));
  }
  if (!(std::isfinite(o.depth_voxel) && o.depth_voxel >= 1e-4 && o.depth_voxel <= 0.1)) {
    return invalid("--scan-voxel: must be in [0.0001, 0.1] m, got " + num(o.depth_voxel));
  }
  if (!(std::isfinite(o.time_budget_s) && o.time_budget_s >= 0.0)) return invalid("--time-budget: must not be negative, got " + num(o.time_budget_s));
  return Status();
}

Status plan(const PlanOptions& options, PlanResult* result, const ProgressCallback& progress,
            const CancellationToken* cancel) {
  const Context ctx(options, progress, cancel);
  Status s;
  try {
    s = plan_impl(options, result, ctx);
  } catch (const std::invalid_argument& e) {
    s = invalid(e.what());
  } catch (const std::exception& e) {
    s = Status(StatusCode::kInternal, e.what());
  }
  result->status = s.code();
  result->status_message = s.message();
  if (result->timing_s.total == 0.0) result->timing_s.total = seconds_since(ctx.start());
  return s;
}

}  // namespace medial_grasp
