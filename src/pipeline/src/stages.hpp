#pragma once

// The stages of plan() as separate functions, so that the DDS components (src/components/) run the
// same code as the in-process pipeline: load, sampling (§II-A), medial axis (§II-B), slices
// (§II-C), candidates (§II-D or the other planners). Private to the medial_grasp libraries.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "medial_grasp/interfaces/status.hpp"
#include "medial_grasp/medial/candidate_set.hpp"
#include "medial_grasp/medial/medial_axis.hpp"
#include "medial_grasp/medial/slice_analysis.hpp"
#include "medial_grasp/perception/mesh_query.hpp"
#include "medial_grasp/perception/object_loader.hpp"
#include "medial_grasp/perception/occupancy_map.hpp"
#include "medial_grasp/perception/paper_objects.hpp"
#include "medial_grasp/perception/surface_samples.hpp"
#include "medial_grasp/perception/triangle_mesh.hpp"
#include "medial_grasp/pipeline/plan_options.hpp"
#include "medial_grasp/pipeline/plan_result.hpp"
#include "medial_grasp/sim/hand_model.hpp"

namespace medial_grasp {
namespace detail {

/// An object delivered inline (e.g. in a DDS ObjectRequest) instead of read from
/// PlanOptions::object: the mesh as the sender's loader produced it (unit scale and up axis already
/// applied, in the object frame O) and the loader's warnings. PlanOptions::object then only names
/// it (result "source", and the stem gives the name).
/// With `octomap` set the object is that map (as octomap_server publishes it), parsed and loaded as
/// plan() loads an OctoMap file, and `mesh` is unused.
struct InlineObject {
  TriangleMesh mesh;
  std::vector<std::string> warnings;
  const OctomapBlob* octomap = nullptr;
};

/// The object as every later stage needs it: a mesh (for OctoMaps the boundary of the occupied
/// voxels), its query structure and, for OctoMaps, the map itself.
struct Input {
  TriangleMesh mesh;
  MeshReport report;
  bool builtin = false;
  PaperObject paper;
  std::optional<OccupancyMap> map;
  std::unique_ptr<MeshQuery> query;
};

/// What the load stage resolves for one plan: the object, the hand and the parameters that depend
/// on the object (paper settings of the built-in objects). Not movable: `in.query` and evaluators
/// refer into it.
struct LoadedPlan {
  Input in;
  HandModel hand;
  /// Sampling resolution rho [m].
  double rho = 0.01;
  /// Ray spacing of the surface-normal baseline [m].
  double baseline_spacing = 0.01;
  /// Back-off distances [m], and those of the pitcher handle (empty when none).
  std::vector<double> d_back;
  std::vector<double> handle_d_back;

  LoadedPlan() = default;
  LoadedPlan(const LoadedPlan&) = delete;
  LoadedPlan& operator=(const LoadedPlan&) = delete;
};

/// Load stage: validates the options, loads the object (from `inline_object` when not null, else
/// options.object) and the hand, resolves rho and d_back, and fills result->object (name, source,
/// triangles, warnings), result->hand and result->params / param_lists as plan() records them.
/// kInvalidInput / kIoError for a bad object, hand or option.
Status load_stage(const PlanOptions& options, const InlineObject* inline_object, LoadedPlan* loaded,
                  PlanResult* result);

/// Sampling stage (§II-A): the surface samples for every planner but the surface-normal baseline,
/// for which only the object properties (bbox, centre of mass, max radius) are set.
/// kInvalidInput when the sampler rejects its options.
Status sampling_stage(const PlanOptions& options, const LoadedPlan& loaded, SurfaceSamples* samples);

/// Copies bbox, centre of mass and max radius of `samples` into `info`.
void set_object_info(const SurfaceSamples& samples, ObjectInfo* info);

/// Medial axis stage (§II-B, reproducible single-threaded Delaunay). Status of the medial axis
/// computation, naming the object.
Status medial_axis_stage(const PlanOptions& options, const LoadedPlan& loaded, const SurfaceSamples& samples,
                         MedialAxis* axis);

/// Slice stage (§II-C) of the medial planner. Throws std::invalid_argument for bad lengths.
SliceAnalysis slice_stage(const PlanOptions& options, const LoadedPlan& loaded, const MedialAxis& axis);

/// Slice and cluster counts of `analysis` as the result file records them.
void record_slice_counts(const SliceAnalysis& analysis, PlanCounts* counts);

/// Candidate stage: §II-D on `analysis` for the medial planner (`analysis` must then not be null),
/// the grid planner on `axis` or the surface-normal baseline. Returns the set's status (naming the
/// object) or kInvalidInput; throws std::invalid_argument for bad lengths.
Status candidate_stage(const PlanOptions& options, const LoadedPlan& loaded, const MedialAxis& axis,
                       const SliceAnalysis* analysis, CandidateSet* set);

}  // namespace detail
}  // namespace medial_grasp
