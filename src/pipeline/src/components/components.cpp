// Component registry, options and shared helpers (issue 8).

#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cstdio>
#include <map>
#include <random>
#include <tuple>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>

#include "component_common.hpp"
#include "component_health.hpp"

namespace medial_grasp {
namespace components {

dds::ParticipantOptions participant_options(const ComponentOptions& options, const std::string& name) {
  dds::ParticipantOptions p;
  p.domain_id = options.domain_id;
  p.name = name;
  p.localhost_only = options.localhost_only;
  p.shared_memory = options.shared_memory;
  p.participant_lease = std::chrono::milliseconds(3000);
  p.participant_announcement = std::chrono::milliseconds(1000);
  p.security = options.security;
  if (options.test_drop_percent > 0) {
    // The UDPv4 transport of participant_qos() becomes the test transport that drops datagrams.
    const auto percent = static_cast<std::uint8_t>(options.test_drop_percent);
    p.customize_qos = [percent](eprosima::fastdds::dds::DomainParticipantQos& qos) {
      auto udp = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
      udp->interfaceWhiteList.emplace_back("127.0.0.1");
      udp->maxInitialPeersRange = dds::kLocalhostParticipants;
      udp->percentageOfMessagesToDrop = percent;
      qos.transport().user_transports.clear();
      qos.transport().user_transports.push_back(udp);
    };
  }
  return p;
}

std::shared_ptr<dds::Participant> shared_participant(const ComponentOptions& options) {
  static std::mutex mutex;
  static std::map<std::tuple<int, bool, bool, int>, std::weak_ptr<dds::Participant>> participants;
  const int domain = options.domain_id >= 0 ? options.domain_id : dds::domain_id_from_environment(0);
  const auto key = std::make_tuple(domain, options.localhost_only, options.shared_memory, options.test_drop_percent);
  std::lock_guard<std::mutex> lock(mutex);
  std::shared_ptr<dds::Participant> p = participants[key].lock();
  if (!p) {
    ComponentOptions o = options;
    o.domain_id = domain;
    p = std::make_shared<dds::Participant>(
        participant_options(o, "medial_grasp_" + std::to_string(static_cast<long>(getpid()))));
    participants[key] = p;
  }
  return p;
}

std::string ros_type(const char* message) {
  return std::string("medial_grasp_interfaces::msg::dds_::") + message + "_";
}

std::string unique_instance_id(const std::string& instance) {
  static std::atomic<unsigned> counter{0};
  char host[64] = {0};
  if (gethostname(host, sizeof(host) - 1) != 0) std::snprintf(host, sizeof(host), "host");
  std::random_device rd;
  char buf[192];
  std::snprintf(buf, sizeof(buf), "%s-%ld-%s-%u-%04x", host, static_cast<long>(getpid()), instance.c_str(),
                counter.fetch_add(1), rd() & 0xffffu);
  return buf;
}

void TaskThread::start() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (started_) return;
  started_ = true;
  stopping_ = false;
  thread_ = std::thread([this] { run(); });
}

void TaskThread::post(std::function<void()> task) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_ || !started_) return;
    tasks_.push_back(std::move(task));
  }
  cv_.notify_one();
}

void TaskThread::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!started_) return;
    stopping_ = true;
    tasks_.clear();
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  started_ = false;
}

void TaskThread::run() {
  for (;;) {
    std::function<void()> task;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [&] { return stopping_ || !tasks_.empty(); });
      if (stopping_) return;
      task = std::move(tasks_.front());
      tasks_.pop_front();
    }
    try {
      task();
    } catch (const std::exception& e) {
      log_warning("task", std::string("internal error: ") + e.what());
    }
  }
}

void RequestCache::put(const PlanRequest& request) {
  const std::string& id = request.header.request_id;
  if (requests_.count(id) == 0) order_.push_back(id);
  requests_[id] = request;
  while (order_.size() > capacity_) {
    requests_.erase(order_.front());
    order_.pop_front();
  }
}

const PlanRequest* RequestCache::find(const std::string& request_id) const {
  const auto it = requests_.find(request_id);
  return it == requests_.end() ? nullptr : &it->second;
}

void log_warning(const std::string& component, const std::string& message) {
  std::fprintf(stderr, "warning: %s: %s\n", component.c_str(), message.c_str());
}

namespace {

struct Registry {
  std::mutex mutex;
  std::vector<std::pair<std::string, ComponentFactory>> factories{
      {"surface_sampler", make_surface_sampler},
      {"medial_analyzer", make_medial_analyzer},
      {"grasp_evaluator", make_grasp_evaluator},
      {"result_collector", make_result_collector},
      {"health_monitor", make_health_monitor},
  };
};

Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace
}  // namespace components

Status ComponentOptions::validate() const {
  auto bad = [](const std::string& m) { return Status(StatusCode::kInvalidInput, m); };
  if (domain_id < -1 || domain_id > dds::kMaxDomainId) {
    return bad("domain_id: must be -1 or in [0, " + std::to_string(dds::kMaxDomainId) + "], got " + std::to_string(domain_id));
  }
  if (instance.size() > 64) return bad("instance: longer than 64 characters");
  for (char c : instance) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) {
      return bad("instance: '" + instance + "' may only hold letters, digits, '_', '-' and '.'");
    }
  }
  if (heartbeat_ms < 20 || heartbeat_ms > 2000) return bad("heartbeat_ms: must be in [20, 2000], got " + std::to_string(heartbeat_ms));
  if (worker_lease_ms < 100 || worker_lease_ms > 30000) {
    return bad("worker_lease_ms: must be in [100, 30000], got " + std::to_string(worker_lease_ms));
  }
  if (worker_lease_ms < 2 * heartbeat_ms) {
    return bad("worker_lease_ms: " + std::to_string(worker_lease_ms) + " must be at least twice heartbeat_ms " +
               std::to_string(heartbeat_ms));
  }
  if (request_filter.size() > 128) return bad("request_filter: longer than 128 characters");
  if (test_drop_percent < 0 || test_drop_percent > 90) {
    return bad("test_drop_percent: must be in [0, 90], got " + std::to_string(test_drop_percent));
  }
  if (test_drop_percent > 0 && (!localhost_only || shared_memory)) {
    return bad("test_drop_percent: needs localhost_only and shared_memory off (--localhost --no-shm)");
  }
  return Status();
}

std::vector<ParameterInfo> component_parameters() {
  return {
      {"domain_id", "int", "-1", "-1 or [0, 232]", "DDS domain (-1: MEDIAL_GRASP_DDS_DOMAIN, else 0)"},
      {"localhost_only", "bool", "false", "", "Loopback-only transport"},
      {"shared_memory", "bool", "true", "", "Shared-memory transport ahead of UDPv4"},
      {"instance", "string", "", "[A-Za-z0-9_.-]{0,64}", "Instance name (participant name, worker id)"},
      {"heartbeat_ms", "int", "250", "[20, 2000]", "GraspEvaluator: liveness announcement period"},
      {"worker_lease_ms", "int", "1000", "[100, 30000], >= 2 heartbeat_ms",
       "GraspEvaluator: silence after which a worker's candidates are reassigned"},
      {"verbose", "bool", "false", "", "Log each processed item to stderr"},
      {"out_dir", "path", "", "", "ResultCollector: directory for <request_id>.json"},
      {"request_filter", "string", "", "<= 128 chars", "ResultCollector: only this request id"},
  };
}

std::vector<std::string> component_names() {
  auto& r = components::registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& f : r.factories) names.push_back(f.first);
  return names;
}

void register_component(const std::string& name, ComponentFactory factory) {
  auto& r = components::registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (auto& f : r.factories) {
    if (f.first == name) {
      f.second = std::move(factory);
      return;
    }
  }
  r.factories.emplace_back(name, std::move(factory));
}

Status make_component(const std::string& name, const ComponentOptions& options, std::unique_ptr<Component>* out) {
  Status s = options.validate();
  if (!s.ok()) return s;
  ComponentFactory factory;
  std::string known;
  {
    auto& r = components::registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    for (const auto& f : r.factories) {
      known += (known.empty() ? "" : ", ") + f.first;
      if (f.first == name) factory = f.second;
    }
  }
  if (!factory) return Status(StatusCode::kInvalidInput, "unknown component '" + name + "' (" + known + ")");
  *out = factory(options);
  return Status();
}

}  // namespace medial_grasp
