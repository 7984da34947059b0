// Faults and load over DDS (issue 9), loopback only, DDS domains 221-229 (one per test):
//  - a burst of 10 000 GraspResults to a slow subscriber loses none, every refused write is
//    retried (dds::publish_with_retry), and a write that can never go through is reported;
//  - a SIGSTOPped SurfaceSampler is reported (PlannerStatus FAILED, stage "liveliness", naming it)
//    by the health_monitor within its status deadline + 100 ms;
//  - a SIGKILLed GraspEvaluator is detected by the others (its candidates reassigned) within
//    1.5 x its lease, and the request completes with every candidate exactly once;
//  - the last result of a dead evaluator that reached the other evaluators but not the collector
//    is published again by them when its lease lapses (the request completes).
// Measured figures are printed as "[ measured ]" lines.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <medial_grasp_interfaces/msg/GraspResultsPubSubTypes.h>
#include <medial_grasp_interfaces/msg/ObjectRequestPubSubTypes.h>
#include <medial_grasp_interfaces/msg/PlannerStatusPubSubTypes.h>

#include "medial_grasp/interfaces/participant.hpp"
#include "medial_grasp/interfaces/qos.hpp"
#include "medial_grasp/interfaces/typed_publisher.hpp"
#include "medial_grasp/interfaces/typed_subscriber.hpp"
#include "medial_grasp/pipeline/components.hpp"
#include "medial_grasp/pipeline/message_conversion.hpp"
#include "child_process.hpp"
#include "scratch_dir.hpp"

namespace fs = std::filesystem;
namespace dds = medial_grasp::dds;
namespace msg = medial_grasp_interfaces::msg;
using Json = nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

using test_support::read_text;

const std::string kCli = MEDIAL_GRASP_CLI;
const std::string kBurstPeer = MEDIAL_GRASP_BURST_PEER;

long long wall_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

double ms_since(Clock::time_point t0, Clock::time_point t1) {
  return std::chrono::duration<double, std::milli>(t1 - t0).count();
}

using Child = test_support::ChildProcess;

std::string cli(const std::string& args) { return "'" + kCli + "' " + args; }
std::string dds_flags(int domain) { return " --localhost --domain " + std::to_string(domain); }

dds::ParticipantOptions test_participant(int domain, bool shared_memory) {
  dds::ParticipantOptions o;
  o.domain_id = domain;
  o.name = "medial_grasp_faults_test";
  o.localhost_only = true;
  o.shared_memory = shared_memory;
  return o;
}

// ---- Burst -------------------------------------------------------------------------------------

constexpr int kBurstCount = 10000;

TEST(DdsFaults, BurstOfTenThousandResultsToASlowSubscriberLosesNone) {
  const test_support::ScratchDir scratch("faults_burst");
  const fs::path& dir = scratch.path();
  dds::Participant participant(test_participant(221, false));
  dds::TypedSubscriber<msg::GraspResultsPubSubType> subscriber(participant, dds::kTopicGraspResults,
                                                               dds::QosProfile::kResults);
  Child peer("'" + kBurstPeer + "' 221 " + std::to_string(kBurstCount) + " 30000", dir / "peer.log");
  ASSERT_TRUE(subscriber.wait_for_match(std::chrono::seconds(30))) << peer.log();
  // Slow: nothing taken for 1.5 s (longer than the profile's 1 s max_blocking_time, so the full
  // 256-sample histories make writes fail), then 1 ms asleep after every 20 samples and another
  // 1.5 s stall half way.
  const auto t0 = Clock::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  int received = 0;
  int out_of_order = 0;
  medial_grasp::Status status;
  while (received < kBurstCount) {
    msg::GraspResults sample;
    status = subscriber.take_next(&sample, std::chrono::seconds(20));
    if (!status.ok()) break;
    if (sample.results().size() != 1 || sample.results()[0].candidate_id() != static_cast<std::uint32_t>(received) ||
        sample.header().request_id().to_string() != "burst") {
      ++out_of_order;
    }
    ++received;
    if (received % 20 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (received == kBurstCount / 2) std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  }
  const double burst_ms = ms_since(t0, Clock::now());
  const int exit_code = peer.wait(std::chrono::seconds(90));
  ASSERT_TRUE(status.ok()) << status.to_string() << " after " << received << " samples; " << peer.log();
  EXPECT_EQ(received, kBurstCount);
  EXPECT_EQ(out_of_order, 0) << "samples lost, repeated or out of order";
  EXPECT_EQ(exit_code, 0) << peer.log();
  std::smatch m;
  const std::string log = peer.log();
  ASSERT_TRUE(std::regex_search(log, m, std::regex("wrote (\\d+) in (\\d+) ms, (\\d+) writes refused"))) << log;
  EXPECT_EQ(std::stoi(m[1]), kBurstCount);
  // The stalls really filled the history: writes were refused, and every one was retried.
  EXPECT_GT(std::stoll(m[3]), 0) << log;
  std::printf("[ measured ] burst of %d results to a slow subscriber: all received in %.0f ms (3 s of it stalled), "
              "%s writes refused and retried, publisher busy %s ms\n",
              kBurstCount, burst_ms, m[3].str().c_str(), m[2].str().c_str());
}

TEST(DdsFaults, AWriteNoSubscriberAcknowledgesIsReportedNotDropped) {
  // A subscriber that stays matched but never takes: its history fills (256), stops
  // acknowledging, the writer's history fills behind it; publish_with_retry gives up after 2 s and
  // the publisher reports which sample it could not write.
  const test_support::ScratchDir scratch("faults_stuck");
  const fs::path& dir = scratch.path();
  dds::Participant participant(test_participant(223, false));
  dds::TypedSubscriber<msg::GraspResultsPubSubType> subscriber(participant, dds::kTopicGraspResults,
                                                               dds::QosProfile::kResults);
  Child peer("'" + kBurstPeer + "' 223 " + std::to_string(kBurstCount) + " 2000", dir / "peer.log");
  ASSERT_TRUE(subscriber.wait_for_match(std::chrono::seconds(30))) << peer.log();
  EXPECT_EQ(peer.wait(std::chrono::seconds(60)), 4) << peer.log();
  const std::string log = peer.log();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, std::regex("sample (\\d+) not written: timeout: write on (\\S+) refused"))) << log;
  const int failed_at = std::stoi(m[1]);
  EXPECT_EQ(m[2].str(), dds::kTopicGraspResults);
  const auto limits = dds::qos_settings(dds::QosProfile::kResults);
  // Both histories (reader's and writer's) full, nothing more.
  EXPECT_GE(failed_at, limits.max_samples);
  EXPECT_LE(failed_at, 2 * limits.max_samples + 1);
  std::printf("[ measured ] stuck subscriber: write of sample %d reported after the 2 s retry budget\n", failed_at);
}

// ---- Frozen sampler --------------------------------------------------------------------------

struct StatusEvent {
  Clock::time_point at;
  std::uint8_t state = 0;
  std::string stage;
  std::string frame_id;
  std::string object_id;
  std::string error;
};

TEST(DdsFaults, FrozenSamplerIsReportedWithinItsStatusDeadline) {
  constexpr int kDomain = 224;
  const test_support::ScratchDir scratch("faults_sigstop");
  const fs::path& dir = scratch.path();
  // UDP only: over shared memory, the frozen sampler stops draining the domain's shared-memory
  // discovery port and a writer to that port waits for Fast DDS's 1 s port health check, which
  // once delayed the monitor's (on-time) status by 0.77 s.
  dds::Participant participant(test_participant(kDomain, false));
  std::mutex mutex;
  std::vector<StatusEvent> events;
  std::string sampler_id;
  std::atomic<int> beats{0};
  dds::TypedSubscriber<msg::PlannerStatusPubSubType> statuses(
      participant, dds::kTopicPlannerStatus, dds::QosProfile::kStatus, [&](const msg::PlannerStatus& m) {
        StatusEvent e;
        e.at = Clock::now();
        e.state = m.state();
        e.stage = m.stage().to_string();
        e.frame_id = m.header().frame_id().to_string();
        e.object_id = m.header().object_id().to_string();
        if (!m.errors().empty()) e.error = m.errors().front();
        std::lock_guard<std::mutex> lock(mutex);
        events.push_back(e);
      });
  dds::TypedSubscriber<msg::PlannerStatusPubSubType> sampler_beats(
      participant, medial_grasp::kTopicSamplerStatus, dds::QosProfile::kHeartbeat, [&](const msg::PlannerStatus& m) {
        std::lock_guard<std::mutex> lock(mutex);
        sampler_id = m.header().frame_id().to_string();
        ++beats;
      });
  Child sampler(cli("serve --components surface_sampler --instance frozen_sampler --no-shm" + dds_flags(kDomain)),
                dir / "sampler.log");
  Child monitor(cli("serve --components health_monitor --no-shm" + dds_flags(kDomain)), dir / "monitor.log");
  ASSERT_TRUE(sampler.wait_for("serving", std::chrono::seconds(30))) << sampler.log();
  ASSERT_TRUE(monitor.wait_for("serving", std::chrono::seconds(30))) << monitor.log();
  ASSERT_TRUE(statuses.wait_for_match(std::chrono::seconds(30))) << "the monitor's status writer never matched";
  ASSERT_TRUE(sampler_beats.wait_for_match(std::chrono::seconds(30))) << "the sampler's beat writer never matched";
  // Discovery between the sampler and the monitor: the monitor hears beats once they flow to us
  // too; give it a second of them.
  for (const auto deadline = Clock::now() + std::chrono::seconds(30); beats.load() < 10 && Clock::now() < deadline;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_GE(beats.load(), 10) << sampler.log();
  std::this_thread::sleep_for(std::chrono::seconds(1));

  const auto stopped = Clock::now();
  sampler.signal(SIGSTOP);
  std::this_thread::sleep_for(std::chrono::seconds(2));
  // Stamped before the signal: the sampler's first beat and the monitor's RUNNING status can
  // arrive within a millisecond of SIGCONT, before a stamp taken after it.
  const auto resumed = Clock::now();
  sampler.signal(SIGCONT);
  std::this_thread::sleep_for(std::chrono::seconds(1));

  std::lock_guard<std::mutex> lock(mutex);
  const StatusEvent* missed = nullptr;
  const StatusEvent* recovered = nullptr;
  for (const StatusEvent& e : events) {
    if (e.stage != "liveliness") continue;
    if (missed == nullptr && e.at > stopped && e.state == 3 /* FAILED */) missed = &e;
    if (recovered == nullptr && e.at > resumed && e.state == 1 /* RUNNING */) recovered = &e;
  }
  ASSERT_NE(missed, nullptr) << "no deadline-missed status after SIGSTOP; monitor: " << monitor.log();
  const double detected_ms = ms_since(stopped, missed->at);
  std::printf("[ measured ] SIGSTOP of the sampler -> deadline-missed PlannerStatus after %.1f ms (deadline %lld ms, "
              "beat every %lld ms)\n",
              detected_ms, static_cast<long long>(dds::kHeartbeatDeadline.count()),
              static_cast<long long>(dds::kHeartbeatPeriod.count()));
  EXPECT_LE(detected_ms, static_cast<double>(dds::kHeartbeatDeadline.count()) + 100.0);
  EXPECT_EQ(missed->frame_id, sampler_id);
  EXPECT_NE(sampler_id.find("frozen_sampler"), std::string::npos) << sampler_id;
  EXPECT_EQ(missed->object_id, "surface_sampler");
  EXPECT_NE(missed->error.find("surface_sampler '" + sampler_id + "' missed its"), std::string::npos) << missed->error;
  EXPECT_EQ(missed->error.rfind("timeout:", 0), 0u) << missed->error;
  ASSERT_NE(recovered, nullptr) << "no recovery status after SIGCONT; monitor: " << monitor.log();
  std::printf("[ measured ] SIGCONT -> recovery status after %.1f ms\n", ms_since(resumed, recovered->at));
  EXPECT_EQ(recovered->frame_id, sampler_id);
  EXPECT_EQ(sampler.interrupt(), 0) << sampler.log();
  EXPECT_EQ(monitor.interrupt(), 0) << monitor.log();
}

// ---- Killed evaluator ------------------------------------------------------------------------

// The survivors report the lapse on a thread that never writes to DDS. It used to be the heartbeat
// thread, between its writes, and a write can block for about a second after a reader died: the
// likely cause of the 4002 and 2007 ms once measured (issue 9). On failure the survivors' logs are
// printed (they also stay in the temporary directory).
TEST(DdsFaults, KilledEvaluatorIsDetectedWithinOneAndAHalfLeases) {
  constexpr int kDomain = 222;
  constexpr int kLeaseMs = 1000;  // serve's default --worker-lease-ms
  const test_support::ScratchDir scratch("faults_kill");
  const fs::path& dir = scratch.path();
  const std::string d = dds_flags(kDomain);
  Child pipeline(cli("serve --components surface_sampler,medial_analyzer" + d), dir / "pipeline.log");
  Child victim(cli("serve --components grasp_evaluator --verbose --instance victim" + d), dir / "victim.log");
  Child e2(cli("serve --components grasp_evaluator --verbose --instance eb" + d), dir / "e2.log");
  Child e3(cli("serve --components grasp_evaluator --verbose --instance ec" + d), dir / "e3.log");
  for (const Child* c : {&pipeline, &victim, &e2, &e3}) {
    ASSERT_TRUE(c->wait_for("serving", std::chrono::seconds(30))) << c->log();
  }
  const fs::path out = dir / "dds_salt_can.json";
  // The paper's 1 cm resolution: enough candidates (several seconds of work) that the victim still
  // holds most of its share when it dies, so the request can only complete after its lease lapses.
  Child request(cli("request salt_can --resolution 0.01 --d-back 0 --seed 5" + d + " --workers 3 --timeout 120 --out '" +
                    out.string() + "'"),
                dir / "request.log");
  ASSERT_TRUE(victim.wait_for(" candidate ", std::chrono::seconds(90), 3)) << victim.log() << request.log();
  const long long killed_at = wall_ms();
  victim.kill_now();
  const int done_by_victim = victim.occurrences(" candidate ");
  ASSERT_EQ(request.wait(std::chrono::seconds(120)), 0)
      << request.log() << "logs in " << dir.string() << "\n--- victim:\n" << victim.log() << "\n--- e2:\n" << e2.log()
      << "\n--- e3:\n" << e3.log();

  // Detection: each survivor logs the moment the victim's lease lapsed and its candidates moved.
  std::vector<double> detections;
  const std::regex lapsed("worker \\S*victim\\S* lapsed \\(silent (\\d+) ms, lease (\\d+) ms\\).* at (\\d+) ms since epoch");
  for (const Child* c : {&e2, &e3}) {
    const std::string log = c->log();
    std::smatch m;
    ASSERT_TRUE(std::regex_search(log, m, lapsed)) << "no lapse detected: " << log;
    EXPECT_EQ(std::stoi(m[2]), kLeaseMs);
    detections.push_back(static_cast<double>(std::stoll(m[3]) - killed_at));
  }
  std::printf("[ measured ] SIGKILL of an evaluator -> lapse detected (candidates reassigned) after %.0f and %.0f ms "
              "(lease %d ms, limit %d ms)\n",
              detections[0], detections[1], kLeaseMs, kLeaseMs * 3 / 2);
  for (double ms : detections) {
    EXPECT_LE(ms, 1.5 * kLeaseMs) << "killed at " << killed_at << " ms since epoch; logs in " << dir.string()
                                  << "\n--- e2:\n" << e2.log() << "\n--- e3:\n" << e3.log();
    EXPECT_GT(ms, 0.0);
  }
  // Its work redone, nothing doubled: every candidate exactly once.
  const Json j = Json::parse(read_text(out));
  const Json& grasps = j.at("grasps");
  const int total = j.at("counts").at("candidates").get<int>();
  ASSERT_EQ(grasps.size(), static_cast<std::size_t>(total));
  for (std::size_t i = 0; i < grasps.size(); ++i) EXPECT_EQ(grasps[i].at("id").get<std::size_t>(), i);
  EXPECT_LT(done_by_victim, total / 2);
  EXPECT_GE(done_by_victim + e2.occurrences(" candidate ") + e3.occurrences(" candidate "), total);
  EXPECT_EQ(pipeline.interrupt(), 0);
  EXPECT_EQ(e2.interrupt(), 0);
  EXPECT_EQ(e3.interrupt(), 0);
}

// A reliable writer that dies cannot repair: a killed evaluator's last result once reached the
// other evaluators but not the collector, they never redid it and the request never completed
// (1 of 44 runs of the test above). Here this test is that evaluator, deterministically: it beats
// as worker "ghost" on the evaluator status topic, publishes the result of one candidate once the
// two evaluators hold the request (before they start: they wait two heartbeats for a peer that has
// not announced the request) while no collector exists, and goes silent with its writers deleted,
// as after a SIGKILL. The collector starts after that and can only get the result from the
// evaluators publishing it again when the ghost's lease lapses.
TEST(DdsFaults, DeadEvaluatorsResultThatOnlyTheEvaluatorsGotReachesTheCollector) {
  constexpr int kDomain = 225;
  constexpr double kGhostEpsilon = 0.0421;  // Marks the ghost's outcome in the result file.
  const test_support::ScratchDir scratch("faults_lost");
  const fs::path& dir = scratch.path();
  const std::string d = dds_flags(kDomain);
  Child pipeline(cli("serve --components surface_sampler,medial_analyzer,grasp_evaluator --workers 2 --verbose" + d),
                 dir / "pipeline.log");
  ASSERT_TRUE(pipeline.wait_for("serving", std::chrono::seconds(30))) << pipeline.log();

  medial_grasp::PlanRequest request;
  request.options.object = "salt_can";
  request.options.resolution = 0.02;
  request.options.d_back = {0.0};
  request.options.seed = 5;
  request.header.request_id = "lost-result-" + std::to_string(::getpid());
  request.header.object_id = "salt_can";
  msg::ObjectRequest request_message;
  ASSERT_TRUE(medial_grasp::request_to_message(request, &request_message).ok());

  dds::Participant participant(test_participant(kDomain, false));
  dds::TypedPublisher<msg::ObjectRequestPubSubType> requests(participant, dds::kTopicObjectRequest,
                                                             dds::QosProfile::kRequests);
  auto ghost_beats = std::make_unique<dds::TypedPublisher<msg::PlannerStatusPubSubType>>(
      participant, medial_grasp::kTopicEvaluatorStatus, dds::QosProfile::kStatus);
  auto ghost_results = std::make_unique<dds::TypedPublisher<msg::GraspResultsPubSubType>>(
      participant, dds::kTopicGraspResults, dds::QosProfile::kResults);
  std::mutex mutex;
  std::condition_variable cv;
  std::set<std::string> holding;  // Evaluators that announced the request.
  std::uint32_t generated = 0;
  dds::TypedSubscriber<msg::PlannerStatusPubSubType> beats(
      participant, medial_grasp::kTopicEvaluatorStatus, dds::QosProfile::kStatus, [&](const msg::PlannerStatus& m) {
        const std::string worker = m.header().frame_id().to_string();
        if (m.header().request_id().to_string() != request.header.request_id || worker == "ghost") return;
        std::lock_guard<std::mutex> lock(mutex);
        holding.insert(worker);
        generated = m.candidates_generated();
        cv.notify_all();
      });
  // The ghost is alive ("*") every 250 ms, serve's heartbeat, until it dies.
  std::atomic<bool> ghost_alive{true};
  std::thread ghost([&] {
    medial_grasp::PlannerStatusInfo alive;
    alive.header.request_id = "*";
    alive.header.frame_id = "ghost";
    alive.state = medial_grasp::PlannerState::kRunning;
    alive.stage = "alive";
    while (ghost_alive) {
      ++alive.header.seq;
      msg::PlannerStatus m;
      medial_grasp::status_to_message(alive, &m);
      ghost_beats->publish(m);
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // The evaluators know the ghost.

  // The request (VOLATILE: again every 500 ms) until both evaluators hold it.
  std::uint32_t total = 0;
  {
    std::unique_lock<std::mutex> lock(mutex);
    const auto deadline = Clock::now() + std::chrono::seconds(60);
    while (holding.size() < 2 && Clock::now() < deadline) {
      lock.unlock();
      requests.publish(request_message);
      lock.lock();
      cv.wait_for(lock, std::chrono::milliseconds(500), [&] { return holding.size() >= 2; });
    }
    total = generated;
  }
  ASSERT_GE(total, 2u) << pipeline.log();
  // The middle candidate: its owner works upwards from 0, its helper from the end.
  const std::uint32_t lost = total / 2;
  msg::GraspResults out;
  medial_grasp::MessageHeader header = request.header;
  header.frame_id = "object";
  header.seq = 1;
  medial_grasp::header_to_message(header, &out.header());
  medial_grasp::GraspRecord outcome;
  outcome.epsilon = kGhostEpsilon;
  msg::GraspResult result;
  ASSERT_TRUE(medial_grasp::grasp_result_to_message(lost, outcome, &result).ok());
  out.results().push_back(result);
  ASSERT_TRUE(ghost_results->publish(out).ok());
  ASSERT_TRUE(ghost_results->wait_for_acknowledgments(std::chrono::milliseconds(5000)).ok());
  // Death: no goodbye, the writers (and the only copy of that sample) gone.
  ghost_alive = false;
  ghost.join();
  ghost_results.reset();
  ghost_beats.reset();
  const long long died_at = wall_ms();

  Child collector(cli("serve --components result_collector --out-dir '" + dir.string() + "'" + d), dir / "collector.log");
  ASSERT_TRUE(collector.wait_for("serving", std::chrono::seconds(30))) << collector.log();
  const fs::path file = dir / (request.header.request_id + ".json");
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  while (!fs::exists(file) && Clock::now() < deadline) {
    requests.publish(request_message);  // For the late collector.
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  }
  ASSERT_TRUE(fs::exists(file)) << "no complete result (ghost died at " << died_at << " ms since epoch)\n--- collector:\n"
                                << collector.log() << "\n--- pipeline:\n" << pipeline.log();
  const Json j = Json::parse(read_text(file));
  const Json& grasps = j.at("grasps");
  ASSERT_EQ(j.at("counts").at("candidates").get<std::uint32_t>(), total);
  ASSERT_EQ(grasps.size(), static_cast<std::size_t>(total));
  for (std::size_t i = 0; i < grasps.size(); ++i) EXPECT_EQ(grasps[i].at("id").get<std::size_t>(), i);
  // The ghost's outcome, not a re-evaluation: no evaluator evaluated that candidate.
  EXPECT_DOUBLE_EQ(grasps[lost].at("epsilon").get<double>(), kGhostEpsilon);
  const std::string log = pipeline.log();
  EXPECT_EQ(log.find("request " + request.header.request_id + " candidate " + std::to_string(lost) + "\n"),
            std::string::npos);
  EXPECT_NE(log.find("worker ghost lapsed: publishing again"), std::string::npos) << log;
  EXPECT_EQ(collector.interrupt(), 0);
  EXPECT_EQ(pipeline.interrupt(), 0);
}

}  // namespace
