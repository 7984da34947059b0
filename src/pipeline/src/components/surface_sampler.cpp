// SurfaceSampler component: ObjectRequest -> SurfaceSamples (paper §II-A), the load and sampling
// stages of plan().

#include <deque>
#include <memory>
#include <set>

#include <medial_grasp_interfaces/msg/ObjectRequestPubSubTypes.h>
#include <medial_grasp_interfaces/msg/PlannerStatusPubSubTypes.h>
#include <medial_grasp_interfaces/msg/SurfaceSamplesPubSubTypes.h>

#include "../stages.hpp"
#include "component_common.hpp"
#include "component_failure.hpp"
#include "component_health.hpp"
#include "medial_grasp/interfaces/typed_publisher.hpp"
#include "medial_grasp/interfaces/typed_subscriber.hpp"

namespace medial_grasp::components {
namespace {

namespace msg = medial_grasp_interfaces::msg;

class SurfaceSampler final : public Component {
 public:
  explicit SurfaceSampler(const ComponentOptions& options) : options_(options) {}
  ~SurfaceSampler() override { stop(); }

  const char* name() const override { return "surface_sampler"; }

  std::vector<TopicInfo> topics() const override {
    return {{dds::kTopicObjectRequest, ros_type("ObjectRequest"), dds::QosProfile::kRequests, false},
            {dds::kTopicSurfaceSamples, ros_type("SurfaceSamples"), dds::QosProfile::kLargeSamples, true},
            {dds::kTopicPlannerStatus, ros_type("PlannerStatus"), dds::QosProfile::kStatus, true},
            {kTopicSamplerStatus, ros_type("PlannerStatus"), dds::QosProfile::kHeartbeat, true}};
  }

  Status start() override {
    Status s = options_.validate();
    if (!s.ok()) return s;
    try {
      participant_ = shared_participant(options_);
      samples_ = std::make_unique<dds::TypedPublisher<msg::SurfaceSamplesPubSubType>>(
          *participant_, dds::kTopicSurfaceSamples, dds::QosProfile::kLargeSamples);
      status_ = std::make_unique<dds::TypedPublisher<msg::PlannerStatusPubSubType>>(
          *participant_, dds::kTopicPlannerStatus, dds::QosProfile::kStatus);
      beacon_.start(*participant_, kTopicSamplerStatus,
                    unique_instance_id(options_.instance.empty() ? "sampler" : options_.instance));
      thread_.start();
      requests_ = std::make_unique<dds::TypedSubscriber<msg::ObjectRequestPubSubType>>(
          *participant_, dds::kTopicObjectRequest, dds::QosProfile::kRequests,
          [this](const msg::ObjectRequest& m) { thread_.post([this, m] { handle(m); }); });
    } catch (const std::exception& e) {
      stop();
      return Status(StatusCode::kInternal, std::string(name()) + ": " + e.what());
    }
    return Status();
  }

  void stop() override {
    requests_.reset();
    thread_.stop();
    beacon_.stop();
    status_.reset();
    samples_.reset();
    participant_.reset();
  }

 private:
  void fail(const MessageHeader& header, const Status& status) {
    publish_failure(name(), "sampling", header, ++seq_, status, status_.get());
  }

  void handle(const msg::ObjectRequest& m) {
    PlanRequest request;
    Status s = request_from_message(m, &request);
    if (!s.ok()) {
      // Without a readable request id nobody waits for an answer: log only.
      if (request.header.request_id.empty() && header_from_message(m.header(), &request.header).ok()) {
        fail(request.header, s);
      } else {
        log_warning(name(), s.to_string());
      }
      return;
    }
    // Clients send a request again until the evaluators hold it: sample each request id once.
    if (!seen_.insert(request.header.request_id).second) return;
    seen_order_.push_back(request.header.request_id);
    if (seen_order_.size() > 1024) {
      seen_.erase(seen_order_.front());
      seen_order_.pop_front();
    }
    detail::LoadedPlan loaded;
    detail::InlineObject inline_object{request.mesh, request.warnings, request.has_inline_octomap ? &request.octomap : nullptr};
    PlanResult scratch;
    s = detail::load_stage(request.options, request.has_inline_mesh || request.has_inline_octomap ? &inline_object : nullptr, &loaded, &scratch);
    SurfaceSamples samples;
    if (s.ok()) s = detail::sampling_stage(request.options, loaded, &samples);
    if (s.ok() && !(samples.max_radius > 0.0)) {
      s = Status(StatusCode::kDegenerate, "object '" + request.options.object + "' has zero extent");
    }
    MessageHeader header = request.header;
    header.object_id = scratch.object.name;
    header.seq = ++seq_;
    msg::SurfaceSamples out;
    if (s.ok()) s = samples_to_message(samples, header, &out);
    if (!s.ok()) {
      fail(header, s);
      return;
    }
    s = samples_->publish(out);
    if (!s.ok()) fail(header, s);
  }

  ComponentOptions options_;
  std::shared_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::TypedPublisher<msg::SurfaceSamplesPubSubType>> samples_;
  std::unique_ptr<dds::TypedPublisher<msg::PlannerStatusPubSubType>> status_;
  StatusBeacon beacon_;
  TaskThread thread_;
  std::unique_ptr<dds::TypedSubscriber<msg::ObjectRequestPubSubType>> requests_;
  std::set<std::string> seen_;
  std::deque<std::string> seen_order_;
  std::uint64_t seq_ = 0;
};

}  // namespace

std::unique_ptr<Component> make_surface_sampler(const ComponentOptions& options) {
  return std::make_unique<SurfaceSampler>(options);
}

}  // namespace medial_grasp::components
