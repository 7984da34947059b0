#include "medial_grasp/pipeline/result_assembler.hpp"

#include <algorithm>

#include "../evaluator.hpp"
#include "../stages.hpp"
#include "medial_grasp/interfaces/message_bounds.hpp"
#include "medial_grasp/pipeline/pipeline.hpp"

namespace medial_grasp {

void ResultAssembler::set_request(const PlanRequest& request) { request_ = request; }

void ResultAssembler::set_samples(std::size_t count, const SurfaceSamples& properties) {
  samples_ = count;
  properties_ = properties;
  properties_.points.clear();
  properties_.normals.clear();
}

void ResultAssembler::set_medial_points(std::size_t count) { medial_points_ = count; }

void ResultAssembler::set_slices(const SliceSummary& slices) { slices_ = slices; }

Status ResultAssembler::set_candidates(const CandidateList& candidates) {
  if (candidates_) {
    // A repeated sample (TRANSIENT_LOCAL replay) must be the same set.
    if (candidates_->candidates.size() != candidates.candidates.size() || candidates_->generated != candidates.generated) {
      return Status(StatusCode::kInvalidInput, "GraspCandidates: a second, different candidate set for the same request");
    }
    return Status();
  }
  if (!outcomes_.empty() && outcomes_.rbegin()->first >= candidates.candidates.size()) {
    return Status(StatusCode::kInvalidInput, "GraspCandidates: an outcome names candidate " +
                                                 std::to_string(outcomes_.rbegin()->first) + " of " +
                                                 std::to_string(candidates.candidates.size()));
  }
  candidates_ = candidates;
  return Status();
}

Status ResultAssembler::add_result(std::uint32_t candidate_id, const GraspRecord& outcome, bool* added) {
  *added = false;
  const std::size_t limit = candidates_ ? candidates_->candidates.size() : dds::kMaxCandidates;
  if (candidate_id >= limit) {
    return Status(StatusCode::kInvalidInput, "GraspResult: candidate " + std::to_string(candidate_id) + " of " +
                                                 std::to_string(limit));
  }
  if (!outcomes_.emplace(candidate_id, outcome).second) {
    ++duplicates_;
    return Status();
  }
  *added = true;
  return Status();
}

bool ResultAssembler::complete() const {
  if (!request_ || !samples_ || !medial_points_ || !candidates_) return false;
  if (request_->options.planner == PlannerKind::kMedial && !slices_) return false;
  return outcomes_.size() == candidates_->candidates.size();
}

std::size_t ResultAssembler::missing() const {
  if (!candidates_) return 0;
  return candidates_->candidates.size() - std::min(outcomes_.size(), candidates_->candidates.size());
}

Status ResultAssembler::build(double total_s, PlanResult* out) const {
  if (!complete()) return Status(StatusCode::kInternal, "ResultAssembler::build: the request is not complete");
  const PlanOptions& options = request_->options;
  PlanResult r;
  r.planner = planner_kind_name(options.planner);
  r.seed = options.seed;
  // The load stage of plan() gives the object record, the hand and the parameters.
  detail::LoadedPlan loaded;
  detail::InlineObject inline_object;
  if (request_->has_inline_mesh) {
    inline_object.mesh = request_->mesh;
    inline_object.warnings = request_->warnings;
  }
  if (request_->has_inline_octomap) inline_object.octomap = &request_->octomap;
  const bool has_inline = request_->has_inline_mesh || request_->has_inline_octomap;
  Status s = detail::load_stage(options, has_inline ? &inline_object : nullptr, &loaded, &r);
  if (!s.ok()) return s;
  detail::set_object_info(properties_, &r.object);
  r.counts.samples = static_cast<std::int64_t>(*samples_);
  r.counts.medial_points = static_cast<std::int64_t>(*medial_points_);
  if (slices_) {
    r.counts.slices = slices_->slices;
    r.counts.clusters = slices_->clusters;
  }
  const CandidateList& list = *candidates_;
  r.counts.generated = static_cast<std::int64_t>(list.generated);
  r.counts.filtered_by_size = static_cast<std::int64_t>(list.filtered_by_size);
  r.counts.candidates = static_cast<std::int64_t>(list.candidates.size());
  r.grasps.reserve(list.candidates.size());
  for (std::size_t i = 0; i < list.candidates.size(); ++i) {
    GraspRecord g = outcomes_.at(static_cast<std::uint32_t>(i));
    detail::set_candidate_fields(list.candidates[i], loaded.hand.spec(), &g);
    g.id = static_cast<std::int64_t>(i);
    g.time_ms = 0.0;
    r.grasps.push_back(std::move(g));
  }
  r.counts.evaluated = static_cast<std::int64_t>(r.grasps.size());
  r.counts.force_closure = std::count_if(r.grasps.begin(), r.grasps.end(), [](const GraspRecord& g) { return g.force_closure; });
  r.timing_s.total = total_s;
  r.status = StatusCode::kOk;
  *out = std::move(r);
  return Status();
}

}  // namespace medial_grasp
