// `medial_grasp serve` and `medial_grasp request` (issue 8): thin command-line front ends of the
// components in src/components/.

#include "cli_serve.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include <medial_grasp_interfaces/msg/ObjectRequestPubSubTypes.h>
#include <medial_grasp_interfaces/msg/PlannerStatusPubSubTypes.h>

#include "components/component_common.hpp"
#include "medial_grasp/interfaces/participant.hpp"
#include "medial_grasp/interfaces/typed_publisher.hpp"
#include "medial_grasp/interfaces/typed_subscriber.hpp"
#include "medial_grasp/perception/object_loader.hpp"
#include "medial_grasp/perception/occupancy_map.hpp"
#include "medial_grasp/perception/paper_objects.hpp"
#include "medial_grasp/pipeline/components.hpp"
#include "medial_grasp/pipeline/message_conversion.hpp"
#include "medial_grasp/pipeline/pipeline.hpp"
#include "medial_grasp/pipeline/result_json.hpp"

namespace medial_grasp {
namespace {

namespace msg = medial_grasp_interfaces::msg;
using Clock = std::chrono::steady_clock;

constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop.store(true); }

int usage(const std::string& message) {
  std::fprintf(stderr, "error: %s\n", message.c_str());
  return kExitUsage;
}

/// DDS-Security settings from --security, --keystore and --enclave (empty: the environment). The
/// enclave falls back to `default_enclave` when neither --enclave nor MEDIAL_GRASP_ENCLAVE names
/// one. In enforce mode the keystore files are checked here, before any participant exists, so a
/// missing or malformed credential is an `error:` naming the file (exit 2).
Status security_from_flags(const std::string& mode, const std::string& keystore, const std::string& enclave,
                           const std::string& default_enclave, dds::SecurityOptions* out) {
  dds::SecurityOptions options;
  if (!mode.empty()) {
    const Status s = dds::parse_security_mode(mode, &options.mode);
    if (!s.ok()) return Status(StatusCode::kInvalidInput, "--security: " + s.message());
  }
  options.keystore = keystore;
  options.enclave = enclave;
  if (options.enclave.empty() && std::getenv(dds::kEnclaveEnvironmentVariable) == nullptr) {
    options.enclave = default_enclave;
  }
  dds::SecurityCredentials credentials;
  const Status s = dds::resolve_security(options, &credentials);
  if (!s.ok()) return Status(StatusCode::kInvalidInput, "--security: " + s.message());
  *out = options;
  return Status::ok_status();
}

/// The keystore enclave of a process running `names`: its component's own
/// (/medial_grasp/sampler, analyzer, evaluator, collector) when it runs one kind, else
/// /medial_grasp/serve (one participant per process, see components::shared_participant).
std::string default_serve_enclave(const std::vector<std::string>& names) {
  static const std::vector<std::pair<std::string, std::string>> kEnclaves{
      {"surface_sampler", "/medial_grasp/sampler"},
      {"medial_analyzer", "/medial_grasp/analyzer"},
      {"grasp_evaluator", "/medial_grasp/evaluator"},
      {"result_collector", "/medial_grasp/collector"}};
  std::set<std::string> kinds(names.begin(), names.end());
  if (kinds.size() == 1) {
    for (const auto& [component, enclave] : kEnclaves) {
      if (component == *kinds.begin()) return enclave;
    }
  }
  return "/medial_grasp/serve";
}

bool is_octomap(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".bt" || ext == ".ot";
}

}  // namespace

// ---- serve -------------------------------------------------------------------------------------

void ServeCommand::setup(CLI::App* app) {
  app->add_option("--components", components,
                  "Components to run, comma-separated (default: surface_sampler,medial_analyzer,grasp_evaluator,"
                  "result_collector)")
      ->delimiter(',');
  app->add_option("--workers", workers, "Instances of grasp_evaluator (when it is among the components)")
      ->capture_default_str();
  app->add_option("--domain", domain, "DDS domain id 0..232 (default: MEDIAL_GRASP_DDS_DOMAIN, else 0)");
  app->add_flag("--localhost", localhost, "Loopback-only transport");
  app->add_flag("--no-shm", no_shm, "No shared-memory transport (UDPv4 only)");
  app->add_option("--out-dir", out_dir, "result_collector: write <request_id>.json here");
  app->add_option("--heartbeat-ms", heartbeat_ms, "grasp_evaluator: liveness period [ms]")->capture_default_str();
  app->add_option("--worker-lease-ms", worker_lease_ms, "grasp_evaluator: reassign a silent worker's candidates after [ms]")
      ->capture_default_str();
  app->add_option("--instance", instance, "Instance name (participant name and worker id prefix)");
  app->add_flag("--verbose,-v", verbose, "Log each evaluated candidate to stderr");
  app->add_flag("--list", list, "List the components, their topics and parameters, and exit");
  app->add_option("--security", security, "DDS-Security: off|enforce (default: MEDIAL_GRASP_SECURITY, else off)");
  app->add_option("--keystore", keystore, "Keystore made by scripts/keystore (default: MEDIAL_GRASP_KEYSTORE)");
  app->add_option("--enclave", enclave,
                  "Enclave (default: MEDIAL_GRASP_ENCLAVE, else the component's own, /medial_grasp/serve for several)");
  // Tests only (not in --help): Fast DDS's test UDPv4 transport drops this % of sent datagrams.
  app->add_option("--test-drop-percent", test_drop_percent)->group("");
}

int ServeCommand::run() const {
  ComponentOptions options;
  options.domain_id = domain;
  options.localhost_only = localhost;
  options.shared_memory = !no_shm;
  options.out_dir = out_dir;
  options.heartbeat_ms = heartbeat_ms;
  options.worker_lease_ms = worker_lease_ms;
  options.instance = instance;
  options.verbose = verbose;
  options.test_drop_percent = test_drop_percent;
  Status s = options.validate();
  if (!s.ok()) return usage(s.message());
  s = security_from_flags(security, keystore, enclave,
                          default_serve_enclave(components.empty() ? component_names() : components),
                          &options.security);
  if (!s.ok()) return usage(s.message());
  if (workers < 0 || workers > 64) return usage("--workers: must be in [0, 64], got " + std::to_string(workers));
  if (!out_dir.empty()) {
    std::error_code ec;
    if (!std::filesystem::is_directory(out_dir, ec)) return usage("--out-dir: '" + out_dir + "' is not a directory");
  }
  if (list) {
    for (const std::string& name : component_names()) {
      std::unique_ptr<Component> c;
      if (!make_component(name, options, &c).ok()) continue;
      std::printf("%s\n", name.c_str());
      for (const TopicInfo& t : c->topics()) {
        std::printf("  %-9s %-40s %-48s %s\n", t.publishes ? "publishes" : "reads", t.topic.c_str(), t.type.c_str(),
                    dds::qos_profile_name(t.profile));
      }
    }
    std::printf("parameters\n");
    for (const ParameterInfo& p : component_parameters()) {
      std::printf("  %-16s %-7s default %-6s %-32s %s\n", p.name.c_str(), p.type.c_str(),
                  p.default_value.empty() ? "\"\"" : p.default_value.c_str(), p.range.c_str(), p.description.c_str());
    }
    return 0;
  }
  const std::vector<std::string> names = components.empty() ? component_names() : components;
  std::vector<std::unique_ptr<Component>> running;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  std::string summary;
  for (const std::string& name : names) {
    const int copies = name == "grasp_evaluator" ? workers : 1;
    for (int k = 0; k < copies; ++k) {
      ComponentOptions o = options;
      if (name == "grasp_evaluator") o.instance = (instance.empty() ? "evaluator" : instance) + std::to_string(k);
      std::unique_ptr<Component> c;
      s = make_component(name, o, &c);
      if (!s.ok()) return usage("--components: " + s.message());
      s = c->start();
      if (!s.ok()) {
        std::fprintf(stderr, "error: %s: %s\n", name.c_str(), s.message().c_str());
        return s.code() == StatusCode::kInvalidInput ? kExitUsage : kExitFailure;
      }
      running.push_back(std::move(c));
    }
    summary += (summary.empty() ? "" : ", ") + name + (copies != 1 ? " x" + std::to_string(copies) : "");
  }
  std::printf("serving %s\n", summary.c_str());
  std::fflush(stdout);
  while (!g_stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  // Reverse order: collectors first, samplers last.
  for (auto it = running.rbegin(); it != running.rend(); ++it) (*it)->stop();
  running.clear();
  std::printf("stopped\n");
  return 0;
}

// ---- request -----------------------------------------------------------------------------------

void RequestCommand::setup(CLI::App* app) {
  app->add_option("OBJECT", options.object, "Built-in object name, or mesh or OctoMap (.bt/.ot) file (sent inline)")->required();
  app->add_option("--domain", domain, "DDS domain id 0..232 (default: MEDIAL_GRASP_DDS_DOMAIN, else 0)");
  app->add_option("--out,-o", out, "Result file (JSON, schema medial_grasp/result/1)");
  app->add_option("--timeout", timeout_s, "Give up after this long [s]")->capture_default_str();
  app->add_option("--workers", workers, "Wait for this many grasp evaluators before sending")->capture_default_str();
  app->add_flag("--localhost", localhost, "Loopback-only transport");
  app->add_flag("--no-shm", no_shm, "No shared-memory transport (UDPv4 only)");
  app->add_option("--planner", planner, "Candidate generator: medial|grid|surface-normal")->capture_default_str();
  app->add_option("--resolution", resolution, "Surface sampling resolution rho [m] (default: the object's setting)");
  app->add_option("--units", units, "File units: m, cm, mm or metres per unit")->capture_default_str();
  app->add_option("--up", options.up, "Support plane normal in the file: x|y|z|-x|-y|-z")->capture_default_str();
  app->add_flag("--left", options.left_hand, "Use the left hand (mirror image)");
  app->add_option("--friction", options.friction, "Coulomb friction coefficient mu")->capture_default_str();
  app->add_option("--cone-edges", options.cone_edges, "Edges of the linearised friction cone")->capture_default_str();
  app->add_option("--approach-axis", approach_axis, "Hand frame moved along the approach: palm_normal|gcp")
      ->capture_default_str();
  app->add_option("--k1", options.k1, "Slice rule constant k1")->capture_default_str();
  app->add_option("--k2", options.k2, "Slice rule constant k2")->capture_default_str();
  app->add_option("--k3", options.k3, "Slice rule constant k3 [m^2]")->capture_default_str();
  app->add_option("--d-thresh", d_thresh, "d_thresh [m] (paper: 5 rho)");
  app->add_option("--d-cut", d_cut, "MST edge cut length d_cut [m] (paper: 5 rho)");
  app->add_option("--slice-spacing", slice_spacing, "Distance between slice planes [m] (paper: rho)");
  app->add_option("--d-back", options.d_back, "Back-off distances after first contact [m]")->delimiter(',');
  app->add_option("--rolls", options.rolls, "Roll angles of the baseline")->capture_default_str();
  app->add_option("--baseline-spacing", baseline_spacing, "Ray spacing of the surface-normal baseline [m]");
  app->add_flag("--no-jitter", no_jitter, "Exactly regular sampling grid");
  app->add_option("--opening", options.opening, "Inner-cylinder rays: auto|on|off")->capture_default_str();
  app->add_option("--map-smoothing", options.map_smoothing, "Taubin passes over an OctoMap's voxel boundary")
      ->capture_default_str();
  app->add_option("--seed", options.seed, "Seed of every random generator")->capture_default_str();
  app->add_flag("--quiet,-q", quiet, "No summary on stdout");
  app->add_option("--security", security, "DDS-Security: off|enforce (default: MEDIAL_GRASP_SECURITY, else off)");
  app->add_option("--keystore", keystore, "Keystore made by scripts/keystore (default: MEDIAL_GRASP_KEYSTORE)");
  app->add_option("--enclave", enclave, "Enclave (default: MEDIAL_GRASP_ENCLAVE, else /medial_grasp/client)");
}

int RequestCommand::run() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  if (!parse_planner_kind(planner, &options.planner)) return usage("--planner: unknown planner '" + planner + "'");
  if (!parse_approach_convention(approach_axis, &options.approach_axis)) {
    return usage("--approach-axis: unknown axis '" + approach_axis + "' (palm_normal, gcp)");
  }
  Status s = parse_units(units, &options.unit_scale);
  if (!s.ok()) return usage("--units: " + s.message());
  auto opt = [](double v) { return v == 0.0 ? std::optional<double>() : std::optional<double>(v); };
  options.resolution = opt(resolution);
  options.d_thresh = opt(d_thresh);
  options.d_cut = opt(d_cut);
  options.slice_spacing = opt(slice_spacing);
  options.baseline_spacing = opt(baseline_spacing);
  options.jitter = !no_jitter;
  s = validate_plan_options(options);
  if (!s.ok()) return usage(s.message());
  if (!(timeout_s > 0.0 && timeout_s < 1e6)) return usage("--timeout: must be positive, got " + std::to_string(timeout_s));
  if (workers < 0 || workers > 1024) return usage("--workers: must be in [0, 1024], got " + std::to_string(workers));
  if (!out.empty()) {
    const auto parent = std::filesystem::path(out).parent_path();
    std::error_code ec;
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) {
      return usage("--out: directory '" + parent.string() + "' of '" + out + "' does not exist");
    }
  }
  PlanRequest request;
  request.options = options;
  request.header.request_id = components::unique_instance_id("request");
  if (!is_paper_object(options.object)) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(options.object, ec)) {
      return usage("OBJECT '" + options.object + "': no such file and not a built-in object");
    }
    if (is_octomap(options.object)) {
      // The map travels inline as octomap_server publishes it (a .bt binary, an .ot full), read
      // here exactly as `plan` reads it.
      OccupancyMap map;
      s = OccupancyMap::load(options.object, &map);
      if (!s.ok()) return usage(s.message());
      s = map.to_blob(std::filesystem::path(options.object).extension() == ".bt", &request.octomap);
      if (!s.ok()) return usage(options.object + ": " + s.message());
      request.has_inline_octomap = true;
    } else {
      // The object travels inline, loaded here exactly as `plan` loads it.
      LoadOptions load;
      load.scale = options.unit_scale;
      s = parse_up_axis(options.up, &load.up);
      if (!s.ok()) return usage("--up: " + s.message());
      LoadedObject object;
      s = load_object(options.object, load, &object);
      if (!s.ok()) return usage(s.message());
      request.has_inline_mesh = true;
      request.mesh = std::move(object.mesh);
      request.warnings = object.report.warnings;
    }
  }
  request.header.object_id = std::filesystem::path(options.object).stem().string();
  msg::ObjectRequest message;
  s = request_to_message(request, &message);
  if (!s.ok()) return usage(s.message());

  // The collector of this client: only this request.
  std::mutex mutex;
  std::condition_variable cv;
  bool done = false;
  Status result_status;
  PlanResult result;
  ComponentOptions co;
  co.domain_id = domain;
  co.localhost_only = localhost;
  co.shared_memory = !no_shm;
  co.instance = "request_collector";
  co.request_filter = request.header.request_id;
  s = security_from_flags(security, keystore, enclave, "/medial_grasp/client", &co.security);
  if (!s.ok()) return usage(s.message());
  co.on_result = [&](const std::string&, const Status& st, const PlanResult& r) {
    std::lock_guard<std::mutex> lock(mutex);
    if (done) return;
    done = true;
    result_status = st;
    result = r;
    cv.notify_all();
  };
  s = co.validate();
  if (!s.ok()) return usage(s.message());
  std::unique_ptr<Component> collector;
  s = make_component("result_collector", co, &collector);
  if (s.ok()) s = collector->start();
  if (!s.ok()) {
    std::fprintf(stderr, "error: %s\n", s.message().c_str());
    return kExitFailure;
  }
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  int status_code = 0;
  {
    // The collector's participant: one per process (see components::shared_participant).
    const std::shared_ptr<dds::Participant> shared = components::shared_participant(co);
    dds::Participant& participant = *shared;
    dds::TypedPublisher<msg::ObjectRequestPubSubType> publisher(participant, dds::kTopicObjectRequest,
                                                                dds::QosProfile::kRequests);
    std::set<std::string> evaluators;  // Alive.
    std::set<std::string> working;     // Holding this request (they have its object and candidates).
    std::mutex ev_mutex;
    const std::string& request_id = request.header.request_id;
    dds::TypedSubscriber<msg::PlannerStatusPubSubType> beats(
        participant, kTopicEvaluatorStatus, dds::QosProfile::kStatus, [&](const msg::PlannerStatus& m) {
          if (m.state() != static_cast<std::uint8_t>(PlannerState::kRunning)) return;
          std::lock_guard<std::mutex> lock(ev_mutex);
          const std::string id = m.header().request_id().to_string();
          if (id == "*") evaluators.insert(m.header().frame_id().to_string());
          if (id == request_id) working.insert(m.header().frame_id().to_string());
        });
    // Readers of the request: sampler, analyzer, the evaluators and this client's collector.
    // Then wait until no further reader has matched for 500 ms (discovery settled), so that
    // other collectors get the request too.
    const int readers = 3 + workers;
    int last_matched = -1;
    auto matched_since = Clock::now();
    for (;;) {
      std::size_t seen = 0;
      {
        std::lock_guard<std::mutex> lock(ev_mutex);
        seen = evaluators.size();
      }
      const int matched = publisher.matched();
      if (matched != last_matched) {
        last_matched = matched;
        matched_since = Clock::now();
      }
      if (static_cast<int>(seen) >= workers && matched >= readers &&
          Clock::now() - matched_since >= std::chrono::milliseconds(500)) {
        break;
      }
      if (Clock::now() > deadline) {
        std::fprintf(stderr, "error: no server on domain %d within %.1f s (%zu of %d evaluators, %d of %d readers)\n",
                     participant.domain_id(), timeout_s, seen, workers, publisher.matched(), readers);
        return kExitFailure;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    s = publisher.publish(message);
    if (!s.ok()) {
      std::fprintf(stderr, "error: %s\n", s.message().c_str());
      return kExitFailure;
    }
    // The request topic is VOLATILE: a component whose reader matched after the write never saw
    // it. Send it again (components skip a request id they already have) as soon as a further
    // reader matches, every second until --workers evaluators announce that they hold it, which
    // implies the sampler and the analyzer had it too, then every 2 s until the result is
    // complete, and once more at the end if a reader matched since the last send: a collector of
    // another process that matched late still gets it (the other pieces are TRANSIENT_LOCAL).
    auto last_sent = Clock::now();
    int matched_at_send = publisher.matched();
    std::unique_lock<std::mutex> lock(mutex);
    while (!done && !g_stop.load() && Clock::now() < deadline) {
      cv.wait_for(lock, std::chrono::milliseconds(50));
      if (done) continue;
      const int matched = publisher.matched();
      if (matched > matched_at_send) {
        lock.unlock();
        publisher.publish(message);
        lock.lock();
        last_sent = Clock::now();
        matched_at_send = matched;
        continue;
      }
      if (Clock::now() - last_sent < std::chrono::seconds(1)) continue;
      std::size_t holding = 0;
      {
        std::lock_guard<std::mutex> ev_lock(ev_mutex);
        holding = working.size();
      }
      if (static_cast<int>(holding) >= std::max(1, workers) && Clock::now() - last_sent < std::chrono::seconds(2)) continue;
      lock.unlock();
      publisher.publish(message);
      lock.lock();
      last_sent = Clock::now();
      matched_at_send = std::max(matched_at_send, publisher.matched());
    }
    if (done && publisher.matched() > matched_at_send) {
      lock.unlock();
      publisher.publish(message);
      lock.lock();
    }
    if (!done) {
      std::fprintf(stderr, "error: request %s: no complete result within %.1f s\n", request.header.request_id.c_str(),
                   timeout_s);
      status_code = kExitFailure;
    }
  }
  collector->stop();
  if (status_code != 0) return status_code;
  if (!result_status.ok()) {
    std::fprintf(stderr, "error: %s\n", result_status.message().c_str());
    return result_status.code() == StatusCode::kInvalidInput || result_status.code() == StatusCode::kIoError ||
                   result_status.code() == StatusCode::kDegenerate
               ? kExitUsage
               : kExitFailure;
  }
  if (!out.empty()) {
    s = write_result_file(out, result, false);
    if (!s.ok()) {
      std::fprintf(stderr, "error: %s\n", s.message().c_str());
      return kExitUsage;
    }
  }
  if (!quiet) {
    std::printf("%s\n", summary_line(result, " over DDS").c_str());
  }
  return 0;
}

}  // namespace medial_grasp
