// StatusBeacon and the HealthMonitor component (issue 9): deadline-missed statuses of silent
// components. A SurfaceSampler beats every dds::kHeartbeatPeriod (100 ms) on kTopicSamplerStatus
// with a 250 ms DEADLINE; the monitor's reader has its listener on the endpoint itself (Debian's
// Fast DDS 2.9.1 crashes in on_requested_deadline_missed when only the participant has one), and
// on a missed deadline publishes on kTopicPlannerStatus: state FAILED, stage "liveliness",
// request_id "*", frame_id the component id, error "timeout: surface_sampler '<id>' missed its
// 250 ms status deadline". A frozen (SIGSTOP) or dead sampler is so reported within the deadline
// of its last beat. Limitation: the status topics are keyless (one instance), so the deadline of a
// topic is met while any of its writers beats: with several samplers on one domain a silent one is
// noticed only when all are.

#include "component_health.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>
#include <vector>

#include <medial_grasp_interfaces/msg/PlannerStatusPubSubTypes.h>

#include "component_common.hpp"
#include "medial_grasp/interfaces/typed_publisher.hpp"
#include "medial_grasp/interfaces/typed_subscriber.hpp"

namespace medial_grasp::components {

namespace msg = medial_grasp_interfaces::msg;

// ---- StatusBeacon ------------------------------------------------------------------------------

struct StatusBeacon::Impl {
  std::unique_ptr<dds::TypedPublisher<msg::PlannerStatusPubSubType>> writer;
  std::string id;
  std::mutex mutex;
  std::condition_variable cv;
  bool running = false;
  std::uint64_t seq = 0;
  std::thread thread;

  void publish(PlannerState state, const char* stage) {
    PlannerStatusInfo info;
    info.header.request_id = "*";
    info.header.frame_id = id;
    info.header.seq = ++seq;
    info.state = state;
    info.stage = stage;
    msg::PlannerStatus m;
    status_to_message(info, &m);
    // KEEP_LAST 1: never blocks; a refused beat is followed by the next one a period later.
    const Status s = writer->publish(m);
    if (!s.ok()) log_warning("status_beacon", s.to_string());
  }
};

StatusBeacon::StatusBeacon() : impl_(std::make_unique<Impl>()) {}

StatusBeacon::~StatusBeacon() { stop(); }

void StatusBeacon::start(dds::Participant& participant, const std::string& topic, const std::string& component_id) {
  stop();
  impl_->writer = std::make_unique<dds::TypedPublisher<msg::PlannerStatusPubSubType>>(participant, topic,
                                                                                         dds::QosProfile::kHeartbeat);
  impl_->id = component_id;
  impl_->running = true;
  impl_->thread = std::thread([impl = impl_.get()] {
    std::unique_lock<std::mutex> lock(impl->mutex);
    auto next = std::chrono::steady_clock::now();
    while (impl->running) {
      lock.unlock();
      impl->publish(PlannerState::kRunning, "alive");
      lock.lock();
      next += dds::kHeartbeatPeriod;
      const auto now = std::chrono::steady_clock::now();
      if (next < now) next = now;  // Resynchronise after a stall (e.g. SIGSTOP) instead of bursting.
      impl->cv.wait_until(lock, next, [impl] { return !impl->running; });
    }
  });
}

void StatusBeacon::stop() {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    if (!impl_->running && !impl_->thread.joinable()) return;
    impl_->running = false;
  }
  impl_->cv.notify_all();
  if (impl_->thread.joinable()) impl_->thread.join();
  if (impl_->writer) impl_->publish(PlannerState::kIdle, "stopped");
  impl_->writer.reset();
}

// ---- HealthMonitor -----------------------------------------------------------------------------

namespace {

class HealthMonitor final : public Component {
 public:
  explicit HealthMonitor(const ComponentOptions& options) : options_(options) {}
  ~HealthMonitor() override { stop(); }

  const char* name() const override { return "health_monitor"; }

  std::vector<TopicInfo> topics() const override {
    return {{kTopicSamplerStatus, ros_type("PlannerStatus"), dds::QosProfile::kHeartbeat, false},
            {dds::kTopicPlannerStatus, ros_type("PlannerStatus"), dds::QosProfile::kStatus, true}};
  }

  Status start() override {
    Status s = options_.validate();
    if (!s.ok()) return s;
    try {
      participant_ = shared_participant(options_);
      status_out_ = std::make_unique<dds::TypedPublisher<msg::PlannerStatusPubSubType>>(
          *participant_, dds::kTopicPlannerStatus, dds::QosProfile::kStatus);
      thread_.start();
      watched_.push_back(std::make_unique<Watched>());
      Watched* w = watched_.back().get();
      w->component = "surface_sampler";
      w->reader = std::make_unique<dds::TypedSubscriber<msg::PlannerStatusPubSubType>>(
          *participant_, kTopicSamplerStatus, dds::QosProfile::kHeartbeat,
          [this, w](const msg::PlannerStatus& m) { thread_.post([this, w, m] { on_beat(w, m); }); },
          [this, w](int total) { thread_.post([this, w, total] { on_missed(w, total); }); });
    } catch (const std::exception& e) {
      stop();
      return Status(StatusCode::kInternal, std::string(name()) + ": " + e.what());
    }
    return Status();
  }

  void stop() override {
    for (auto& w : watched_) w->reader.reset();
    thread_.stop();
    watched_.clear();
    status_out_.reset();
    participant_.reset();
  }

 private:
  // One watched status topic (state used on thread_ only).
  struct Watched {
    std::string component;
    std::unique_ptr<dds::TypedSubscriber<msg::PlannerStatusPubSubType>> reader;
    std::string last_id;  // frame_id of the last beat
    bool heard = false;
    bool lost = false;
    std::chrono::steady_clock::time_point last_beat;
  };

  void on_beat(Watched* w, const msg::PlannerStatus& m) {
    PlannerStatusInfo info;
    if (Status s = status_from_message(m, &info); !s.ok()) {
      return log_warning(name(), "PlannerStatus heartbeat dropped: " + s.to_string());  // Untrusted sample.
    }
    if (info.state != PlannerState::kRunning) {
      // Left cleanly: silence from now on is no fault.
      w->heard = false;
      w->lost = false;
      return;
    }
    w->last_id = info.header.frame_id;
    w->last_beat = std::chrono::steady_clock::now();
    w->heard = true;
    if (w->lost) {
      w->lost = false;
      report(w, PlannerState::kRunning, "");
      log_warning(name(), w->component + " '" + w->last_id + "' is beating again");
    }
  }

  void on_missed(Watched* w, int total) {
    if (!w->heard || w->lost) return;  // Nothing to miss yet, or already reported.
    w->lost = true;
    const auto silent =
        std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - w->last_beat).count();
    const std::string error = std::string(status_code_name(StatusCode::kTimeout)) + ": " + w->component + " '" +
                              w->last_id + "' missed its " + std::to_string(dds::kHeartbeatDeadline.count()) +
                              " ms status deadline (silent for " + std::to_string(silent) + " ms, " +
                              std::to_string(total) + " deadlines missed on " + kTopicSamplerStatus + ")";
    report(w, PlannerState::kFailed, error);
    log_warning(name(), error);
  }

  void report(const Watched* w, PlannerState state, const std::string& error) {
    PlannerStatusInfo info;
    info.header.request_id = "*";
    info.header.object_id = w->component;
    info.header.frame_id = w->last_id;
    info.header.seq = ++seq_;
    info.state = state;
    info.stage = kLivenessStage;
    if (!error.empty()) info.errors.push_back(error);
    msg::PlannerStatus m;
    status_to_message(info, &m);
    const Status s = status_out_->publish(m);  // KEEP_LAST: refused only when Fast DDS fails.
    if (!s.ok()) log_warning(name(), "cannot report " + w->component + " liveness: " + s.to_string());
  }

  ComponentOptions options_;
  std::shared_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::TypedPublisher<msg::PlannerStatusPubSubType>> status_out_;
  TaskThread thread_;
  std::vector<std::unique_ptr<Watched>> watched_;
  std::uint64_t seq_ = 0;
};

}  // namespace

std::unique_ptr<Component> make_health_monitor(const ComponentOptions& options) {
  return std::make_unique<HealthMonitor>(options);
}

}  // namespace medial_grasp::components
