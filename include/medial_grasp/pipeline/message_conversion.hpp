#pragma once

// Conversions between the project's C++ types and the DDS messages generated from
// interfaces/idl/*.idl. Every *_from_message function treats the sample as untrusted: sizes
// against the IDL bounds (message_bounds.hpp), finite numbers, unit vectors, known enum values and
// consistent ids are checked, and a Status naming the message and field is returned; nothing
// throws for bad samples and the output is only written on success. Includes no Fast DDS header
// (the generated classes are forward-declared; include <medial_grasp_interfaces/msg/X.h> to use
// them).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "medial_grasp/interfaces/grasp_candidate.hpp"
#include "medial_grasp/interfaces/status.hpp"
#include "medial_grasp/medial/medial_axis.hpp"
#include "medial_grasp/medial/slice_analysis.hpp"
#include "medial_grasp/perception/occupancy_map.hpp"
#include "medial_grasp/perception/surface_samples.hpp"
#include "medial_grasp/perception/triangle_mesh.hpp"
#include "medial_grasp/pipeline/plan_options.hpp"
#include "medial_grasp/pipeline/plan_result.hpp"

namespace medial_grasp_interfaces::msg {
class Header;
class ObjectRequest;
class SurfaceSamples;
class MedialAxis;
class SliceStructures;
class GraspCandidates;
class GraspResult;
class PlannerStatus;
}  // namespace medial_grasp_interfaces::msg

namespace medial_grasp {

/// The header fields every component copies from the request into what it publishes.
struct MessageHeader {
  /// Identifier of the ObjectRequest (at most 128 characters, non-empty).
  std::string request_id;
  /// Object name (at most 256 characters).
  std::string object_id;
  /// Frame of the geometry ("object": O).
  std::string frame_id = "object";
  /// Per-publisher sequence number.
  std::uint64_t seq = 0;
};

/// Writes `header` with the current wall-clock stamp. Throws std::invalid_argument when a string
/// exceeds its IDL bound (a programming error: ids are produced by this library).
void header_to_message(const MessageHeader& header, medial_grasp_interfaces::msg::Header* out);
/// Reads and checks a received header: a non-empty request id of printable characters.
Status header_from_message(const medial_grasp_interfaces::msg::Header& in, MessageHeader* out);

/// An ObjectRequest as the components use it: the plan options (every option that plan() reads,
/// except hand_urdf, jobs, top, time_budget_s and record_geometry, which requests do not carry),
/// and the inline mesh with the sender's loader warnings when the object travels in the request.
struct PlanRequest {
  MessageHeader header;
  PlanOptions options;
  /// True when `mesh` holds the object (ObjectRequest SOURCE_MESH); options.object then names it.
  bool has_inline_mesh = false;
  TriangleMesh mesh;
  /// True when `octomap` holds the object (ObjectRequest SOURCE_OCTOMAP, the map as octomap_server
  /// publishes it); options.object then names it. Parsed (and checked) by the load stage.
  bool has_inline_octomap = false;
  OctomapBlob octomap;
  std::vector<std::string> warnings;
};

/// Encodes a request: options.object as SOURCE_BUILTIN when it names a paper object, else as
/// SOURCE_MESH with `request.mesh` when has_inline_mesh, as SOURCE_OCTOMAP with `request.octomap`
/// when has_inline_octomap, else SOURCE_PATH (the receiver reads the path). Options travel as name/value parameters (numbers with 17 digits, so
/// they round-trip exactly). kInvalidInput when an option cannot travel (custom hand URDF, top > 0,
/// a time budget) or a size exceeds the IDL bounds.
Status request_to_message(const PlanRequest& request, medial_grasp_interfaces::msg::ObjectRequest* out);
/// Decodes and validates a request: known source kind, mesh sizes and indices, finite
/// coordinates, OctoMap data non-empty within kMaxOctomapBytes with a printable id and a finite
/// positive resolution (the tree itself is parsed by the load stage), known parameter names with parseable values, validate_plan_options().
Status request_from_message(const medial_grasp_interfaces::msg::ObjectRequest& in, PlanRequest* out);

/// Encodes surface samples (points and normals as float64 triples). kInvalidInput beyond
/// kMaxSurfacePoints.
Status samples_to_message(const SurfaceSamples& samples, const MessageHeader& header,
                          medial_grasp_interfaces::msg::SurfaceSamples* out);
/// Decodes samples: equal point and normal counts, multiples of 3, finite values, positive
/// resolution, ordered bbox, known centre-of-mass kind, finite non-negative max radius.
Status samples_from_message(const medial_grasp_interfaces::msg::SurfaceSamples& in, MessageHeader* header,
                            SurfaceSamples* out);

/// Encodes the medial axis (float32 centres, radii and object angles: for display and counting).
Status medial_axis_to_message(const MedialAxis& axis, const MessageHeader& header,
                              medial_grasp_interfaces::msg::MedialAxis* out);
/// Decodes a medial axis: consistent lengths, finite values, non-negative radii. Values are float32
/// precision.
Status medial_axis_from_message(const medial_grasp_interfaces::msg::MedialAxis& in, MessageHeader* header,
                                MedialAxis* out);

/// What the result file needs from the slice analysis: slice count and clusters per structure
/// class name (as PlanCounts records them).
struct SliceSummary {
  std::int64_t slices = 0;
  std::map<std::string, std::int64_t> clusters;
};

/// Encodes the slice analysis (paper §II-C): per plane its clusters with structure class, CoG,
/// branching and end vertices, hull (truncated to the IDL bounds; counts stay exact).
Status slices_to_message(const SliceAnalysis& analysis, const MessageHeader& header,
                         medial_grasp_interfaces::msg::SliceStructures* out);
/// Decodes the summary of a SliceStructures sample: bounded sizes, known structure constants,
/// finite values.
Status slices_from_message(const medial_grasp_interfaces::msg::SliceStructures& in, MessageHeader* header,
                           SliceSummary* out);

/// A candidate set as it travels: candidates (ids dense, candidates[i].id == i) and the
/// statistics of the size filter.
struct CandidateList {
  std::vector<GraspCandidate> candidates;
  std::uint64_t generated = 0;
  std::uint64_t filtered_by_size = 0;
};

/// Encodes candidates. kInvalidInput beyond kMaxCandidates or 16 clusters per candidate.
Status candidates_to_message(const CandidateList& list, const MessageHeader& header,
                             medial_grasp_interfaces::msg::GraspCandidates* out);
/// Decodes candidates: ids dense (candidates[i].id == i), unit-normalisable finite approach,
/// finite target and roll, d_back in [0, 1), known heuristic, non-empty preshape, filtered_by_size
/// <= generated.
Status candidates_from_message(const medial_grasp_interfaces::msg::GraspCandidates& in, MessageHeader* header,
                               CandidateList* out);

/// Encodes the simulated outcome of candidate `candidate_id` (the GraspRecord's evaluation fields:
/// poses, joints, support contact, contacts, force closure, epsilons, volume). Candidate fields
/// (approach, ...) are not sent: the collector has the candidates.
Status grasp_result_to_message(std::uint32_t candidate_id, const GraspRecord& record,
                               medial_grasp_interfaces::msg::GraspResult* out);
/// Decodes an outcome into the evaluation fields of `record` (others untouched) and its candidate
/// id: status ok, finite numbers, unit quaternions (|q| within 1e-6 of 1), unit contact normals,
/// joint names unique and as many as values.
Status grasp_result_from_message(const medial_grasp_interfaces::msg::GraspResult& in, std::uint32_t* candidate_id,
                                 GraspRecord* record);

/// PlannerStatus states (the IDL's STATE_* constants).
enum class PlannerState : std::uint8_t { kIdle = 0, kRunning = 1, kDone = 2, kFailed = 3, kCancelled = 4 };

/// A PlannerStatus sample as the components use it.
struct PlannerStatusInfo {
  MessageHeader header;
  PlannerState state = PlannerState::kIdle;
  std::string stage;
  float progress = 0.0f;
  std::uint32_t candidates_generated = 0;
  std::uint32_t candidates_evaluated = 0;
  std::vector<std::string> errors;
};

/// Encodes a status (errors truncated to kMaxErrors).
void status_to_message(const PlannerStatusInfo& info, medial_grasp_interfaces::msg::PlannerStatus* out);
/// Decodes a status: known state, progress in [0, 1], at most kMaxErrors errors.
Status status_from_message(const medial_grasp_interfaces::msg::PlannerStatus& in, PlannerStatusInfo* out);

}  // namespace medial_grasp
