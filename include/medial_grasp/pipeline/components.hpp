#pragma once

// The planner as four DDS components (issue 8), ROS 2 style: each is a class built from options,
// declares its topics and QoS, and is registered by name. Data flows
//   ObjectRequest -> SurfaceSampler -> SurfaceSamples -> MedialAnalyzer -> MedialAxis,
//   SliceStructures, GraspCandidates -> GraspEvaluator (one or many) -> GraspResults ->
//   ResultCollector -> result file (schema medial_grasp/result/1) and PlannerStatus.
// The components run in one process or one per process (or host) with no code change: every
// component has its own DDS participant. Includes no Fast DDS header.

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "medial_grasp/interfaces/qos.hpp"
#include "medial_grasp/interfaces/security.hpp"
#include "medial_grasp/interfaces/status.hpp"
#include "medial_grasp/pipeline/plan_result.hpp"

namespace medial_grasp {

/// Topic of the evaluators' liveness and per-request readiness (PlannerStatus samples, profile
/// kStatus; header.frame_id is the worker id, header.request_id the request it works on or "*").
inline constexpr const char kTopicEvaluatorStatus[] = "rt/medial_grasp/evaluator_status";

/// Topic of the SurfaceSampler's liveness beat (PlannerStatus "alive" every dds::kHeartbeatPeriod,
/// profile kHeartbeat with its DEADLINE; header.frame_id is the sampler id, request_id "*"). The
/// health_monitor component reports a missed deadline on kTopicPlannerStatus (issue 9).
inline constexpr const char kTopicSamplerStatus[] = "rt/medial_grasp/sampler_status";

/// Called by a ResultCollector when a request is complete (status ok, result filled) or failed
/// (status names the failing stage). Runs on the collector's thread; must not throw.
using ResultCallback = std::function<void(const std::string& request_id, const Status& status, const PlanResult& result)>;

/// Parameters of the components (each uses the ones its comment names). Defaults in brackets.
struct ComponentOptions {
  /// All: DDS domain id, 0..232; -1 [default]: MEDIAL_GRASP_DDS_DOMAIN, else 0.
  int domain_id = -1;
  /// All: loopback-only transport (tests, single host) [false].
  bool localhost_only = false;
  /// All: shared-memory transport ahead of UDPv4 [true].
  bool shared_memory = true;
  /// All (tests only): percentage of the datagrams this process's participant sends that are
  /// dropped, 0..90, by Fast DDS's test UDPv4 transport (per datagram: data, heartbeats, repairs,
  /// discovery). Needs localhost_only and shared_memory off (shared memory would bypass it) [0].
  int test_drop_percent = 0;
  /// All: instance name shown in discovery and used in worker ids (empty: the component name).
  std::string instance;
  /// GraspEvaluator: period of its liveness announcements [ms], 20..2000 [250].
  int heartbeat_ms = 250;
  /// GraspEvaluator: a peer unheard for this long is dead and its candidates are reassigned [ms],
  /// 100..30000 and at least twice heartbeat_ms [1000].
  int worker_lease_ms = 1000;
  /// All: log each processed item (GraspEvaluator: each evaluated candidate) to stderr [false].
  bool verbose = false;
  /// ResultCollector: directory for <request_id>.json result files (empty [default]: none).
  std::string out_dir;
  /// ResultCollector: only this request (empty [default]: every request).
  std::string request_filter;
  /// ResultCollector: called on completion (may be empty).
  ResultCallback on_result;
  /// All: DDS-Security of the process's participant (interfaces/security.hpp): mode off|enforce,
  /// keystore made by scripts/keystore and enclave; empty fields fall back to
  /// MEDIAL_GRASP_SECURITY, MEDIAL_GRASP_KEYSTORE and MEDIAL_GRASP_ENCLAVE.
  dds::SecurityOptions security;

  /// Checks every field without side effects; kInvalidInput names the field and value.
  Status validate() const;
};

/// Description of one option for --help style listings.
struct ParameterInfo {
  std::string name;
  std::string type;
  std::string default_value;
  std::string range;
  std::string description;
};

/// The options above as a table (name, type, default, range, description).
std::vector<ParameterInfo> component_parameters();

/// One topic a component reads or writes.
struct TopicInfo {
  std::string topic;
  /// ROS 2 type name, e.g. "medial_grasp_interfaces::msg::dds_::GraspResults_".
  std::string type;
  dds::QosProfile profile = dds::QosProfile::kResults;
  /// True: the component publishes it; false: subscribes.
  bool publishes = false;
};

/// A running component. Created stopped; start() creates its participant, endpoints and thread;
/// stop() (also run by the destructor) joins the thread and deletes the DDS entities.
class Component {
 public:
  virtual ~Component() = default;
  /// Registered name ("surface_sampler", ...).
  virtual const char* name() const = 0;
  /// Topics and QoS it uses.
  virtual std::vector<TopicInfo> topics() const = 0;
  /// Starts; kInvalidInput for bad options, kInternal when Fast DDS refuses an entity.
  virtual Status start() = 0;
  /// Stops (idempotent).
  virtual void stop() = 0;
};

/// Factory of a registered component.
using ComponentFactory = std::function<std::unique_ptr<Component>(const ComponentOptions&)>;

/// Registered names in pipeline order: surface_sampler, medial_analyzer, grasp_evaluator,
/// result_collector, health_monitor (reports a silent sampler on kTopicPlannerStatus; plus any
/// added with register_component).
std::vector<std::string> component_names();

/// Adds (or replaces) a factory under `name`.
void register_component(const std::string& name, ComponentFactory factory);

/// Creates the component `name` (not started). kInvalidInput for an unknown name (the message
/// lists the known ones) or invalid options.
Status make_component(const std::string& name, const ComponentOptions& options, std::unique_ptr<Component>* out);

}  // namespace medial_grasp
