// ResultCollector component: the pieces of each request (ObjectRequest, SurfaceSamples,
// MedialAxis, SliceStructures, GraspCandidates, GraspResults, failures on PlannerStatus) -> the
// result file of `medial_grasp plan` (schema medial_grasp/result/1) and a PlannerStatus DONE or
// FAILED. Outcomes are deduplicated on (request_id, candidate_id).

#include <algorithm>
#include <chrono>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include <medial_grasp_interfaces/msg/GraspCandidatesPubSubTypes.h>
#include <medial_grasp_interfaces/msg/GraspResultsPubSubTypes.h>
#include <medial_grasp_interfaces/msg/MedialAxisPubSubTypes.h>
#include <medial_grasp_interfaces/msg/ObjectRequestPubSubTypes.h>
#include <medial_grasp_interfaces/msg/PlannerStatusPubSubTypes.h>
#include <medial_grasp_interfaces/msg/SliceStructuresPubSubTypes.h>
#include <medial_grasp_interfaces/msg/SurfaceSamplesPubSubTypes.h>

#include "component_common.hpp"
#include "medial_grasp/interfaces/message_bounds.hpp"
#include "medial_grasp/interfaces/typed_publisher.hpp"
#include "medial_grasp/interfaces/typed_subscriber.hpp"
#include "medial_grasp/pipeline/result_assembler.hpp"
#include "medial_grasp/pipeline/result_json.hpp"

namespace medial_grasp::components {
namespace {

namespace msg = medial_grasp_interfaces::msg;
using Clock = std::chrono::steady_clock;

class ResultCollector final : public Component {
 public:
  explicit ResultCollector(const ComponentOptions& options) : options_(options) {}
  ~ResultCollector() override { stop(); }

  const char* name() const override { return "result_collector"; }

  std::vector<TopicInfo> topics() const override {
    return {{dds::kTopicObjectRequest, ros_type("ObjectRequest"), dds::QosProfile::kRequests, false},
            {dds::kTopicSurfaceSamples, ros_type("SurfaceSamples"), dds::QosProfile::kLargeSamples, false},
            {dds::kTopicMedialAxis, ros_type("MedialAxis"), dds::QosProfile::kLargeSamples, false},
            {dds::kTopicSliceStructures, ros_type("SliceStructures"), dds::QosProfile::kLargeSamples, false},
            {dds::kTopicGraspCandidates, ros_type("GraspCandidates"), dds::QosProfile::kLargeSamples, false},
            {dds::kTopicGraspResults, ros_type("GraspResults"), dds::QosProfile::kResults, false},
            {dds::kTopicPlannerStatus, ros_type("PlannerStatus"), dds::QosProfile::kStatus, false},
            {dds::kTopicPlannerStatus, ros_type("PlannerStatus"), dds::QosProfile::kStatus, true}};
  }

  Status start() override {
    Status s = options_.validate();
    if (!s.ok()) return s;
    if (!options_.out_dir.empty()) {
      std::error_code ec;
      if (!std::filesystem::is_directory(options_.out_dir, ec)) {
        return Status(StatusCode::kInvalidInput, "out_dir: '" + options_.out_dir + "' is not a directory");
      }
    }
    try {
      participant_ = shared_participant(options_);
      status_out_ = std::make_unique<dds::TypedPublisher<msg::PlannerStatusPubSubType>>(
          *participant_, dds::kTopicPlannerStatus, dds::QosProfile::kStatus);
      thread_.start();
      auto& p = *participant_;
      requests_ = std::make_unique<dds::TypedSubscriber<msg::ObjectRequestPubSubType>>(
          p, dds::kTopicObjectRequest, dds::QosProfile::kRequests,
          [this](const msg::ObjectRequest& m) { post(m.header(), [this, m] { on_request(m); }); });
      samples_ = std::make_unique<dds::TypedSubscriber<msg::SurfaceSamplesPubSubType>>(
          p, dds::kTopicSurfaceSamples, dds::QosProfile::kLargeSamples,
          [this](const msg::SurfaceSamples& m) { post(m.header(), [this, m] { on_samples(m); }); });
      axis_ = std::make_unique<dds::TypedSubscriber<msg::MedialAxisPubSubType>>(
          p, dds::kTopicMedialAxis, dds::QosProfile::kLargeSamples,
          [this](const msg::MedialAxis& m) { post(m.header(), [this, m] { on_axis(m); }); });
      slices_ = std::make_unique<dds::TypedSubscriber<msg::SliceStructuresPubSubType>>(
          p, dds::kTopicSliceStructures, dds::QosProfile::kLargeSamples,
          [this](const msg::SliceStructures& m) { post(m.header(), [this, m] { on_slices(m); }); });
      candidates_ = std::make_unique<dds::TypedSubscriber<msg::GraspCandidatesPubSubType>>(
          p, dds::kTopicGraspCandidates, dds::QosProfile::kLargeSamples,
          [this](const msg::GraspCandidates& m) { post(m.header(), [this, m] { on_candidates(m); }); });
      results_ = std::make_unique<dds::TypedSubscriber<msg::GraspResultsPubSubType>>(
          p, dds::kTopicGraspResults, dds::QosProfile::kResults,
          [this](const msg::GraspResults& m) { post(m.header(), [this, m] { on_results(m); }); });
      status_in_ = std::make_unique<dds::TypedSubscriber<msg::PlannerStatusPubSubType>>(
          p, dds::kTopicPlannerStatus, dds::QosProfile::kStatus,
          [this](const msg::PlannerStatus& m) { post(m.header(), [this, m] { on_status(m); }); });
    } catch (const std::exception& e) {
      stop();
      return Status(StatusCode::kInternal, std::string(name()) + ": " + e.what());
    }
    return Status();
  }

  void stop() override {
    status_in_.reset();
    results_.reset();
    candidates_.reset();
    slices_.reset();
    axis_.reset();
    samples_.reset();
    requests_.reset();
    thread_.stop();
    status_out_.reset();
    participant_.reset();
  }

 private:
  struct Entry {
    ResultAssembler assembler;
    Clock::time_point started = Clock::now();
    // When the candidates arrived: the evaluation span ends with the last outcome.
    std::optional<Clock::time_point> candidates_at;
  };

  // Queues the handling of a sample unless the filter excludes its request (cheap check on the
  // DDS thread, so that a client's collector skips other clients' large samples early).
  template <class Task>
  void post(const msg::Header& header, Task task) {
    if (!options_.request_filter.empty() && header.request_id().to_string() != options_.request_filter) return;
    thread_.post(std::move(task));
  }

  // The entry of a request still open, created on first sight; null when finished.
  Entry* entry(const std::string& id) {
    if (finished_.count(id) != 0) return nullptr;
    auto it = open_.find(id);
    if (it != open_.end()) return &it->second;
    if (open_.size() >= 64) {
      // Forget the oldest open request (its pieces never all arrived).
      finish(open_order_.front(), Status(StatusCode::kTimeout, "dropped: too many open requests"), nullptr);
    }
    open_order_.push_back(id);
    return &open_[id];
  }

  void finish(const std::string& id, const Status& status, const PlanResult* result) {
    open_.erase(id);
    open_order_.erase(std::remove(open_order_.begin(), open_order_.end(), id), open_order_.end());
    finished_.insert(id);
    finished_order_.push_back(id);
    while (finished_order_.size() > 1024) {
      finished_.erase(finished_order_.front());
      finished_order_.pop_front();
    }
    PlanResult empty;
    const PlanResult& r = result != nullptr ? *result : empty;
    Status final_status = status;
    if (status.ok() && !options_.out_dir.empty()) {
      const std::string path = (std::filesystem::path(options_.out_dir) / (id + ".json")).string();
      final_status = write_result_file(path, r, false);
    }
    PlannerStatusInfo info;
    info.header.request_id = id;
    info.header.object_id = r.object.name;
    info.header.seq = ++seq_;
    info.state = final_status.ok() ? PlannerState::kDone : PlannerState::kFailed;
    info.stage = "collection";
    info.progress = final_status.ok() ? 1.0f : 0.0f;
    info.candidates_generated = static_cast<std::uint32_t>(r.counts.candidates);
    info.candidates_evaluated = static_cast<std::uint32_t>(r.counts.evaluated);
    if (!final_status.ok()) info.errors.push_back(final_status.to_string());
    msg::PlannerStatus m;
    status_to_message(info, &m);
    const Status published = status_out_->publish(m);
    if (!published.ok()) log_warning(name(), "request '" + id + "': cannot publish its status: " + published.to_string());
    if (options_.on_result) options_.on_result(id, final_status, r);
  }

  void check(const std::string& id) {
    auto it = open_.find(id);
    if (it == open_.end() || !it->second.assembler.complete()) return;
    PlanResult result;
    const double total = std::chrono::duration<double>(Clock::now() - it->second.started).count();
    const Status s = it->second.assembler.build(total, &result);
    // timing_s.evaluation: candidates to last outcome, as seen here (benchmarks of the evaluators).
    if (it->second.candidates_at) {
      result.timing_s.evaluation = std::chrono::duration<double>(Clock::now() - *it->second.candidates_at).count();
    }
    finish(id, s, &result);
  }

  void bad_sample(const msg::Header& h, const Status& s) {
    log_warning(name(), "sample dropped: " + s.to_string());
    MessageHeader header;
    if (header_from_message(h, &header).ok() && open_.count(header.request_id) != 0) {
      finish(header.request_id, s, nullptr);
    }
  }

  void on_request(const msg::ObjectRequest& m) {
    PlanRequest request;
    Status s = request_from_message(m, &request);
    if (!s.ok()) {
      log_warning(name(), "ObjectRequest dropped: " + s.to_string());
      MessageHeader header;
      if (header_from_message(m.header(), &header).ok() && entry(header.request_id) != nullptr) {
        finish(header.request_id, s, nullptr);
      }
      return;
    }
    Entry* e = entry(request.header.request_id);
    if (e == nullptr) return;
    e->assembler.set_request(request);
    check(request.header.request_id);
  }

  void on_samples(const msg::SurfaceSamples& m) {
    MessageHeader header;
    SurfaceSamples samples;
    Status s = samples_from_message(m, &header, &samples);
    if (!s.ok()) return bad_sample(m.header(), s);
    Entry* e = entry(header.request_id);
    if (e == nullptr) return;
    e->assembler.set_samples(samples.size(), samples);
    check(header.request_id);
  }

  void on_axis(const msg::MedialAxis& m) {
    MessageHeader header;
    MedialAxis axis;
    Status s = medial_axis_from_message(m, &header, &axis);
    if (!s.ok()) return bad_sample(m.header(), s);
    Entry* e = entry(header.request_id);
    if (e == nullptr) return;
    e->assembler.set_medial_points(axis.size());
    check(header.request_id);
  }

  void on_slices(const msg::SliceStructures& m) {
    MessageHeader header;
    SliceSummary summary;
    Status s = slices_from_message(m, &header, &summary);
    if (!s.ok()) return bad_sample(m.header(), s);
    Entry* e = entry(header.request_id);
    if (e == nullptr) return;
    e->assembler.set_slices(summary);
    check(header.request_id);
  }

  void on_candidates(const msg::GraspCandidates& m) {
    MessageHeader header;
    CandidateList list;
    Status s = candidates_from_message(m, &header, &list);
    if (!s.ok()) return bad_sample(m.header(), s);
    Entry* e = entry(header.request_id);
    if (e == nullptr) return;
    s = e->assembler.set_candidates(list);
    if (!s.ok()) return finish(header.request_id, s, nullptr);
    if (!e->candidates_at) e->candidates_at = Clock::now();
    check(header.request_id);
  }

  void on_results(const msg::GraspResults& m) {
    MessageHeader header;
    Status s = header_from_message(m.header(), &header);
    if (!s.ok()) return log_warning(name(), "GraspResults: " + s.message());
    Entry* e = entry(header.request_id);
    if (e == nullptr) return;
    if (m.results().size() > dds::kMaxCandidates) return finish(header.request_id, Status(StatusCode::kInvalidInput, "GraspResults: too many results"), nullptr);
    for (const msg::GraspResult& r : m.results()) {
      std::uint32_t id = 0;
      GraspRecord outcome;
      s = grasp_result_from_message(r, &id, &outcome);
      bool added = false;
      if (s.ok()) s = e->assembler.add_result(id, outcome, &added);
      if (!s.ok()) {
        log_warning(name(), "GraspResults dropped: " + s.to_string());
        return finish(header.request_id, Status(s.code(), "request '" + header.request_id + "': " + s.message()), nullptr);
      }
    }
    check(header.request_id);
  }

  void on_status(const msg::PlannerStatus& m) {
    PlannerStatusInfo info;
    if (Status s = status_from_message(m, &info); !s.ok()) {
      return log_warning(name(), "PlannerStatus dropped: " + s.to_string());
    }
    if (info.state != PlannerState::kFailed || info.stage == "collection") return;
    if (info.header.request_id == "*") return;  // A component's liveness, not a request's outcome.
    if (finished_.count(info.header.request_id) != 0) return;
    if (entry(info.header.request_id) == nullptr) return;
    std::string message = info.stage + " failed";
    for (const std::string& e : info.errors) message += ": " + e;
    // Keep the class of the first error ("invalid_input: ...") so that clients can tell bad input.
    StatusCode code = StatusCode::kInternal;
    for (StatusCode c : {StatusCode::kInvalidInput, StatusCode::kIoError, StatusCode::kDegenerate, StatusCode::kTimeout}) {
      const std::string prefix = std::string(status_code_name(c)) + ":";
      if (!info.errors.empty() && info.errors.front().compare(0, prefix.size(), prefix) == 0) code = c;
    }
    finish(info.header.request_id, Status(code, message), nullptr);
  }

  ComponentOptions options_;
  std::shared_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::TypedPublisher<msg::PlannerStatusPubSubType>> status_out_;
  TaskThread thread_;
  std::unique_ptr<dds::TypedSubscriber<msg::ObjectRequestPubSubType>> requests_;
  std::unique_ptr<dds::TypedSubscriber<msg::SurfaceSamplesPubSubType>> samples_;
  std::unique_ptr<dds::TypedSubscriber<msg::MedialAxisPubSubType>> axis_;
  std::unique_ptr<dds::TypedSubscriber<msg::SliceStructuresPubSubType>> slices_;
  std::unique_ptr<dds::TypedSubscriber<msg::GraspCandidatesPubSubType>> candidates_;
  std::unique_ptr<dds::TypedSubscriber<msg::GraspResultsPubSubType>> results_;
  std::unique_ptr<dds::TypedSubscriber<msg::PlannerStatusPubSubType>> status_in_;
  std::map<std::string, Entry> open_;
  std::deque<std::string> open_order_;
  std::set<std::string> finished_;
  std::deque<std::string> finished_order_;
  std::uint64_t seq_ = 0;
};

}  // namespace

std::unique_ptr<Component> make_result_collector(const ComponentOptions& options) {
  return std::make_unique<ResultCollector>(options);
}

}  // namespace medial_grasp::components
