// MedialAnalyzer component: SurfaceSamples -> MedialAxis (§II-B), SliceStructures (§II-C) and
// GraspCandidates (§II-D, or the grid / surface-normal planner), the medial axis, slice and
// candidate stages of plan(). The object (needed for the inside test and the candidate rays) and
// the options come from the ObjectRequest with the same request id.

#include <deque>
#include <memory>
#include <set>

#include <medial_grasp_interfaces/msg/GraspCandidatesPubSubTypes.h>
#include <medial_grasp_interfaces/msg/MedialAxisPubSubTypes.h>
#include <medial_grasp_interfaces/msg/ObjectRequestPubSubTypes.h>
#include <medial_grasp_interfaces/msg/PlannerStatusPubSubTypes.h>
#include <medial_grasp_interfaces/msg/SliceStructuresPubSubTypes.h>
#include <medial_grasp_interfaces/msg/SurfaceSamplesPubSubTypes.h>

#include "../stages.hpp"
#include "component_common.hpp"
#include "component_failure.hpp"
#include "medial_grasp/interfaces/typed_publisher.hpp"
#include "medial_grasp/interfaces/typed_subscriber.hpp"

namespace medial_grasp::components {
namespace {

namespace msg = medial_grasp_interfaces::msg;

class MedialAnalyzer final : public Component {
 public:
  explicit MedialAnalyzer(const ComponentOptions& options) : options_(options) {}
  ~MedialAnalyzer() override { stop(); }

  const char* name() const override { return "medial_analyzer"; }

  std::vector<TopicInfo> topics() const override {
    return {{dds::kTopicObjectRequest, ros_type("ObjectRequest"), dds::QosProfile::kRequests, false},
            {dds::kTopicSurfaceSamples, ros_type("SurfaceSamples"), dds::QosProfile::kLargeSamples, false},
            {dds::kTopicMedialAxis, ros_type("MedialAxis"), dds::QosProfile::kLargeSamples, true},
            {dds::kTopicSliceStructures, ros_type("SliceStructures"), dds::QosProfile::kLargeSamples, true},
            {dds::kTopicGraspCandidates, ros_type("GraspCandidates"), dds::QosProfile::kLargeSamples, true},
            {dds::kTopicPlannerStatus, ros_type("PlannerStatus"), dds::QosProfile::kStatus, true}};
  }

  Status start() override {
    Status s = options_.validate();
    if (!s.ok()) return s;
    try {
      participant_ = shared_participant(options_);
      axis_ = std::make_unique<dds::TypedPublisher<msg::MedialAxisPubSubType>>(*participant_, dds::kTopicMedialAxis,
                                                                               dds::QosProfile::kLargeSamples);
      slices_ = std::make_unique<dds::TypedPublisher<msg::SliceStructuresPubSubType>>(
          *participant_, dds::kTopicSliceStructures, dds::QosProfile::kLargeSamples);
      candidates_ = std::make_unique<dds::TypedPublisher<msg::GraspCandidatesPubSubType>>(
          *participant_, dds::kTopicGraspCandidates, dds::QosProfile::kLargeSamples);
      status_ = std::make_unique<dds::TypedPublisher<msg::PlannerStatusPubSubType>>(
          *participant_, dds::kTopicPlannerStatus, dds::QosProfile::kStatus);
      thread_.start();
      requests_ = std::make_unique<dds::TypedSubscriber<msg::ObjectRequestPubSubType>>(
          *participant_, dds::kTopicObjectRequest, dds::QosProfile::kRequests,
          [this](const msg::ObjectRequest& m) { thread_.post([this, m] { on_request(m); }); });
      samples_ = std::make_unique<dds::TypedSubscriber<msg::SurfaceSamplesPubSubType>>(
          *participant_, dds::kTopicSurfaceSamples, dds::QosProfile::kLargeSamples,
          [this](const msg::SurfaceSamples& m) { thread_.post([this, m] { on_samples(m); }); });
    } catch (const std::exception& e) {
      stop();
      return Status(StatusCode::kInternal, std::string(name()) + ": " + e.what());
    }
    return Status();
  }

  void stop() override {
    samples_.reset();
    requests_.reset();
    thread_.stop();
    status_.reset();
    candidates_.reset();
    slices_.reset();
    axis_.reset();
    participant_.reset();
  }

 private:
  struct Pending {
    MessageHeader header;
    SurfaceSamples samples;
  };

  void fail(const MessageHeader& header, const Status& status) {
    publish_failure(name(), "medial_analysis", header, ++seq_, status, status_.get());
  }

  void on_request(const msg::ObjectRequest& m) {
    PlanRequest request;
    if (Status s = request_from_message(m, &request); !s.ok()) {
      return log_warning(name(), "ObjectRequest dropped: " + s.to_string());  // The sampler reports it.
    }
    cache_.put(request);
    for (auto it = pending_.begin(); it != pending_.end(); ++it) {
      if (it->header.request_id == request.header.request_id) {
        Pending p = std::move(*it);
        pending_.erase(it);
        analyze(request, p.header, p.samples);
        return;
      }
    }
  }

  void on_samples(const msg::SurfaceSamples& m) {
    Pending p;
    Status s = samples_from_message(m, &p.header, &p.samples);
    if (!s.ok()) {
      if (!p.header.request_id.empty() || header_from_message(m.header(), &p.header).ok()) fail(p.header, s);
      else log_warning(name(), s.to_string());
      return;
    }
    if (!done_.insert(p.header.request_id).second) return;  // Replayed (TRANSIENT_LOCAL) samples.
    if (done_.size() > 256) done_.clear();
    const PlanRequest* request = cache_.find(p.header.request_id);
    if (request == nullptr) {
      pending_.push_back(std::move(p));
      if (pending_.size() > 4) pending_.pop_front();
      return;
    }
    analyze(*request, p.header, p.samples);
  }

  void analyze(const PlanRequest& request, const MessageHeader& samples_header, const SurfaceSamples& samples) {
    MessageHeader header = request.header;
    header.object_id = samples_header.object_id;
    const PlanOptions& options = request.options;
    detail::LoadedPlan loaded;
    detail::InlineObject inline_object{request.mesh, request.warnings, request.has_inline_octomap ? &request.octomap : nullptr};
    PlanResult scratch;
    Status s = detail::load_stage(options, request.has_inline_mesh || request.has_inline_octomap ? &inline_object : nullptr, &loaded, &scratch);
    if (!s.ok()) return fail(header, s);
    MedialAxis axis;
    CandidateSet set;
    msg::MedialAxis axis_msg;
    msg::SliceStructures slices_msg;
    bool have_slices = false;
    try {
      if (options.planner != PlannerKind::kSurfaceNormal) {
        s = detail::medial_axis_stage(options, loaded, samples, &axis);
        if (!s.ok()) return fail(header, s);
      }
      header.seq = ++seq_;
      s = medial_axis_to_message(axis, header, &axis_msg);
      if (!s.ok()) return fail(header, s);
      if (options.planner == PlannerKind::kMedial) {
        const SliceAnalysis analysis = detail::slice_stage(options, loaded, axis);
        header.seq = ++seq_;
        s = slices_to_message(analysis, header, &slices_msg);
        if (!s.ok()) return fail(header, s);
        have_slices = true;
        s = detail::candidate_stage(options, loaded, axis, &analysis, &set);
      } else {
        s = detail::candidate_stage(options, loaded, axis, nullptr, &set);
      }
    } catch (const std::invalid_argument& e) {
      s = Status(StatusCode::kInvalidInput, std::string("candidates: ") + e.what());
    }
    if (!s.ok()) return fail(header, s);
    CandidateList list{set.candidates, set.generated, set.filtered_by_size};
    msg::GraspCandidates candidates_msg;
    header.seq = ++seq_;
    s = candidates_to_message(list, header, &candidates_msg);
    if (!s.ok()) return fail(header, s);
    // Candidates last: a collector that has them has (almost surely) the rest as well.
    if (s.ok()) s = axis_->publish(axis_msg);
    if (s.ok() && have_slices) s = slices_->publish(slices_msg);
    if (s.ok()) s = candidates_->publish(candidates_msg);
    if (!s.ok()) fail(header, s);
  }

  ComponentOptions options_;
  std::shared_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::TypedPublisher<msg::MedialAxisPubSubType>> axis_;
  std::unique_ptr<dds::TypedPublisher<msg::SliceStructuresPubSubType>> slices_;
  std::unique_ptr<dds::TypedPublisher<msg::GraspCandidatesPubSubType>> candidates_;
  std::unique_ptr<dds::TypedPublisher<msg::PlannerStatusPubSubType>> status_;
  TaskThread thread_;
  std::unique_ptr<dds::TypedSubscriber<msg::ObjectRequestPubSubType>> requests_;
  std::unique_ptr<dds::TypedSubscriber<msg::SurfaceSamplesPubSubType>> samples_;
  RequestCache cache_;
  std::deque<Pending> pending_;
  std::set<std::string> done_;
  std::uint64_t seq_ = 0;
};

}  // namespace

std::unique_ptr<Component> make_medial_analyzer(const ComponentOptions& options) {
  return std::make_unique<MedialAnalyzer>(options);
}

}  // namespace medial_grasp::components
