// Integration tests of the DDS components (issue 8): `medial_grasp serve` / `request` against
// `medial_grasp plan`, in one process, one component per process, with three evaluators, and with
// an evaluator killed (SIGKILL) or frozen (SIGSTOP) mid-request, OctoMaps inline, 40 % datagram loss
// on the evaluators' transports. Loopback only, one DDS domain id (210-220)
// per test. Objects are planned coarsely (resolution 0.02 m, one back-off distance; 0.03 m against
// the sanitizer build's tool, which evaluates a candidate 10-20 times slower) to keep each test well
// under a minute.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "scratch_dir.hpp"

namespace fs = std::filesystem;
using Json = nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

using test_support::read_text;

#ifndef MEDIAL_GRASP_SANITIZED
#define MEDIAL_GRASP_SANITIZED 0
#endif

const std::string kCli = MEDIAL_GRASP_CLI;
// Planning options shared by `plan` and `request`.
const std::string kPlanOptions = std::string("--resolution ") + (MEDIAL_GRASP_SANITIZED ? "0.03" : "0.02") +
                                 " --d-back 0 --seed 5";

// Runs `medial_grasp <args>` to completion; returns the exit status.
int run(const std::string& args, const fs::path& log) {
  const std::string cmd = "'" + kCli + "' " + args + " >'" + log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A `medial_grasp <args>` child process with stdout and stderr in `log`.
class Child : public test_support::ChildProcess {
 public:
  Child(const std::string& args, const fs::path& log) : ChildProcess("'" + kCli + "' " + args, log) {}
};

// The result document without its timings (timing_s and each grasp's time_ms).
Json without_timings(const fs::path& file) {
  Json j = Json::parse(read_text(file));
  j.erase("timing_s");
  for (Json& g : j.at("grasps")) g.erase("time_ms");
  return j;
}

// Plans `object` in-process with `medial_grasp plan` into dir/plan_<object>.json.
fs::path plan_reference(const std::string& object, const fs::path& dir) {
  const fs::path out = dir / ("plan_" + object + ".json");
  EXPECT_EQ(run("plan " + object + " " + kPlanOptions + " -j 2 -q --out '" + out.string() + "'", dir / "plan.log"), 0)
      << read_text(dir / "plan.log");
  return out;
}

// Expects equal documents apart from timings; reports the first difference.
void expect_same_result(const fs::path& plan, const fs::path& dds) {
  const Json a = without_timings(plan);
  const Json b = without_timings(dds);
  const Json patch = Json::diff(a, b);
  EXPECT_TRUE(patch.empty()) << "first difference: " << (patch.empty() ? "" : patch[0].dump());
  EXPECT_GT(a.at("grasps").size(), 0u);
}

std::string dds(int domain) { return " --localhost --domain " + std::to_string(domain); }

/// Success once `child` printed "serving" (within 30 s); otherwise a failure carrying its log.
::testing::AssertionResult serving(const Child& child) {
  if (child.wait_for("serving", std::chrono::seconds(30))) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "no \"serving\" within 30 s:\n" << child.log();
}

// Every candidate exactly once: ids 0..n-1 in order, n the candidate count.
void expect_each_candidate_once(const fs::path& file) {
  const Json j = Json::parse(read_text(file));
  const Json& grasps = j.at("grasps");
  ASSERT_EQ(grasps.size(), j.at("counts").at("candidates").get<std::size_t>());
  for (std::size_t i = 0; i < grasps.size(); ++i) EXPECT_EQ(grasps[i].at("id").get<std::size_t>(), i);
}

}  // namespace

TEST(DdsComponents, OneServeProcessAnswersTwoPaperObjectsLikePlan) {
  const test_support::ScratchDir scratch("dds_one_process");
  const fs::path& dir = scratch.path();
  Child serve("serve" + dds(211), dir / "serve.log");
  ASSERT_TRUE(serve.wait_for("serving", std::chrono::seconds(30))) << serve.log();
  for (const std::string object : {"salt_can", "cup"}) {
    const fs::path out = dir / ("dds_" + object + ".json");
    const fs::path log = dir / ("request_" + object + ".log");
    ASSERT_EQ(run("request " + object + " " + kPlanOptions + dds(211) + " --timeout 120 --out '" + out.string() + "'", log), 0)
        << read_text(log) << serve.log();
    expect_same_result(plan_reference(object, dir), out);
  }
  EXPECT_EQ(serve.interrupt(), 0) << serve.log();
  EXPECT_NE(serve.log().find("stopped"), std::string::npos);
}

TEST(DdsComponents, TwoClientsAtOnceAreKeptApartByRequestId) {
  const test_support::ScratchDir scratch("dds_two_clients");
  const fs::path& dir = scratch.path();
  Child serve("serve --workers 2" + dds(216), dir / "serve.log");
  ASSERT_TRUE(serve.wait_for("serving", std::chrono::seconds(30))) << serve.log();
  const std::vector<std::string> objects{"salt_can", "cup"};
  std::vector<std::unique_ptr<Child>> clients;
  for (const std::string& object : objects) {
    clients.push_back(std::make_unique<Child>("request " + object + " " + kPlanOptions + dds(216) +
                                                  " --workers 2 --timeout 120 --out '" + (dir / (object + ".json")).string() + "'",
                                              dir / ("request_" + object + ".log")));
  }
  for (auto& c : clients) ASSERT_EQ(c->wait(std::chrono::seconds(150)), 0) << c->log();
  for (const std::string& object : objects) expect_same_result(plan_reference(object, dir), dir / (object + ".json"));
  EXPECT_EQ(serve.interrupt(), 0) << serve.log();
}

TEST(DdsComponents, MeshFileTravelsInlineAndGivesThePlanResult) {
  // The request names the mesh by a path relative to its own directory, which the server's working
  // directory does not have: the server can only plan it from the inline mesh.
  const test_support::ScratchDir scratch("dds_inline_mesh");
  const fs::path& dir = scratch.path();
  fs::copy_file(fs::path(MEDIAL_GRASP_TEST_DATA_DIR) / "ycb" / "ycb_005_tomato_soup_can.obj", dir / "can.obj");
  Child serve("serve" + dds(215), dir / "serve.log");
  ASSERT_TRUE(serve.wait_for("serving", std::chrono::seconds(30))) << serve.log();
  ASSERT_FALSE(fs::exists(fs::current_path() / "can.obj"));
  const std::string in_dir = "cd '" + dir.string() + "' && ";
  const int request = std::system((in_dir + "'" + kCli + "' request can.obj " + kPlanOptions + dds(215) +
                                   " --timeout 120 --out dds.json > request.log 2>&1").c_str());
  ASSERT_EQ(WIFEXITED(request) ? WEXITSTATUS(request) : -1, 0) << read_text(dir / "request.log") << serve.log();
  const int plan = std::system((in_dir + "'" + kCli + "' plan can.obj " + kPlanOptions + " -q --out plan.json > plan.log 2>&1").c_str());
  ASSERT_EQ(WIFEXITED(plan) ? WEXITSTATUS(plan) : -1, 0) << read_text(dir / "plan.log");
  expect_same_result(dir / "plan.json", dir / "dds.json");
  EXPECT_EQ(Json::parse(read_text(dir / "dds.json")).at("object").at("name"), "can");
  EXPECT_EQ(serve.interrupt(), 0) << serve.log();
}

TEST(DdsComponents, OneComponentPerProcessWithThreeEvaluatorsGivesTheSameResult) {
  const test_support::ScratchDir scratch("dds_per_process");
  const fs::path& dir = scratch.path();
  // One process after another: once in a fresh-clone CI run (2026-12-25) one of six evaluators
  // started at the same instant never printed "serving" within 30 s, its log empty (cause not
  // found; Fast DDS's shared-memory port set-up is a known place for such start-up races). The
  // result, not the start-up race, is what this test is about.
  Child sampler("serve --components surface_sampler" + dds(212), dir / "sampler.log");
  ASSERT_TRUE(serving(sampler));
  Child analyzer("serve --components medial_analyzer" + dds(212), dir / "analyzer.log");
  ASSERT_TRUE(serving(analyzer));
  Child e1("serve --components grasp_evaluator --instance ea" + dds(212), dir / "e1.log");
  ASSERT_TRUE(serving(e1));
  Child e2("serve --components grasp_evaluator --instance eb" + dds(212), dir / "e2.log");
  ASSERT_TRUE(serving(e2));
  Child e3("serve --components grasp_evaluator --instance ec" + dds(212), dir / "e3.log");
  ASSERT_TRUE(serving(e3));
  fs::create_directories(dir / "collected");
  Child collector("serve --components result_collector --out-dir '" + (dir / "collected").string() + "'" + dds(212),
                  dir / "collector.log");
  ASSERT_TRUE(serving(collector));
  const fs::path out = dir / "dds_salt_can.json";
  const fs::path log = dir / "request.log";
  ASSERT_EQ(run("request salt_can " + kPlanOptions + dds(212) + " --workers 3 --timeout 120 --out '" + out.string() + "'", log), 0)
      << read_text(log);
  const fs::path plan = plan_reference("salt_can", dir);
  expect_same_result(plan, out);
  // The collector process wrote the same result under the request id.
  std::vector<fs::path> collected;
  for (const auto deadline = Clock::now() + std::chrono::seconds(10); collected.empty() && Clock::now() < deadline;) {
    for (const auto& e : fs::directory_iterator(dir / "collected")) {
      if (e.path().extension() == ".json") collected.push_back(e.path());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(collected.size(), 1u) << collector.log();
  expect_same_result(plan, collected[0]);
  for (Child* c : {&sampler, &analyzer, &e1, &e2, &e3, &collector}) EXPECT_EQ(c->interrupt(), 0) << c->log();
}

TEST(DdsComponents, DBackVariantsOfOneApproachAreEvaluatedByOneWorker) {
  // Candidates that differ only in d_back are adjacent, and the executor reuses the approach of
  // the previous one: two workers split them by approach run, not by candidate. A few runs may
  // still be split: where an owner meets its helper (help goes from the end of the list) and while
  // the workers have not heard each other yet (measured: 1-3 of 160 runs; 71 of 160 when the hash
  // is taken of each candidate).
  const test_support::ScratchDir scratch("dds_approach_runs");
  const fs::path& dir = scratch.path();
  const std::string options = std::string("--resolution ") + (MEDIAL_GRASP_SANITIZED ? "0.03" : "0.02") +
                              " --d-back 0 0.025 --seed 5";
  Child pipeline("serve --components surface_sampler,medial_analyzer" + dds(210), dir / "pipeline.log");
  Child a("serve --components grasp_evaluator --verbose --instance a" + dds(210), dir / "a.log");
  Child b("serve --components grasp_evaluator --verbose --instance b" + dds(210), dir / "b.log");
  for (const Child* c : {&pipeline, &a, &b}) {
    ASSERT_TRUE(c->wait_for("serving", std::chrono::seconds(30))) << c->log();
  }
  const fs::path out = dir / "dds_salt_can.json";
  ASSERT_EQ(run("request salt_can " + options + dds(210) + " --workers 2 --timeout 120 --out '" + out.string() + "'",
                dir / "request.log"),
            0)
      << read_text(dir / "request.log");
  expect_each_candidate_once(out);
  // Which workers evaluated each candidate: their --verbose lines "<id>: request <r> candidate <c>".
  std::map<std::size_t, std::set<int>> workers_of;
  for (int w = 0; w < 2; ++w) {
    std::istringstream log((w == 0 ? a : b).log());
    for (std::string line; std::getline(log, line);) {
      const std::size_t p = line.rfind(" candidate ");
      if (p != std::string::npos) workers_of[std::stoul(line.substr(p + 11))].insert(w);
    }
  }
  const Json grasps = Json::parse(read_text(out)).at("grasps");
  const auto approach = [&](std::size_t i) {
    const Json& g = grasps[i];
    return Json::array({g.at("approach"), g.at("target"), g.at("roll"), g.at("preshape")});
  };
  int runs = 0, two_variant_runs = 0, split_runs = 0;
  for (std::size_t first = 0; first < grasps.size();) {
    std::size_t end = first + 1;
    while (end < grasps.size() && approach(end) == approach(first)) ++end;
    std::set<int> by;
    for (std::size_t i = first; i < end; ++i) by.insert(workers_of[i].begin(), workers_of[i].end());
    ++runs;
    if (end - first >= 2) ++two_variant_runs;
    if (by.size() > 1) ++split_runs;
    first = end;
  }
  std::printf("[ measured ] %d approach runs (%d with both d_back values), %d split between the workers; "
              "worker a %d, b %d candidates\n",
              runs, two_variant_runs, split_runs, a.occurrences(" candidate "), b.occurrences(" candidate "));
  EXPECT_GT(two_variant_runs, runs / 2) << "the d_back variants are not adjacent";
  EXPECT_GT(a.occurrences(" candidate "), 0);
  EXPECT_GT(b.occurrences(" candidate "), 0);
  EXPECT_LE(split_runs, runs / 20);
  for (Child* c : {&pipeline, &a, &b}) EXPECT_EQ(c->interrupt(), 0) << c->log();
}

TEST(DdsComponents, EvaluatorKilledMidRequestLosesNothing) {
  const test_support::ScratchDir scratch("dds_kill");
  const fs::path& dir = scratch.path();
  Child pipeline("serve --components surface_sampler,medial_analyzer" + dds(213), dir / "pipeline.log");
  Child victim("serve --components grasp_evaluator --verbose --instance victim" + dds(213), dir / "victim.log");
  Child e2("serve --components grasp_evaluator --verbose --instance eb" + dds(213), dir / "e2.log");
  Child e3("serve --components grasp_evaluator --verbose --instance ec" + dds(213), dir / "e3.log");
  for (const Child* c : {&pipeline, &victim, &e2, &e3}) {
    ASSERT_TRUE(c->wait_for("serving", std::chrono::seconds(30))) << c->log();
  }
  const fs::path out = dir / "dds_salt_can.json";
  Child request("request salt_can " + kPlanOptions + dds(213) + " --workers 3 --timeout 120 --out '" + out.string() + "'",
                dir / "request.log");
  ASSERT_TRUE(victim.wait_for(" candidate ", std::chrono::seconds(90), 3)) << victim.log() << request.log();
  victim.kill_now();
  const int done_by_victim = victim.occurrences(" candidate ");
  ASSERT_EQ(request.wait(std::chrono::seconds(120)), 0) << request.log();
  expect_each_candidate_once(out);
  expect_same_result(plan_reference("salt_can", dir), out);
  // The victim had its share left: the others evaluated the rest (its unfinished ones included).
  const int total = Json::parse(read_text(out)).at("counts").at("candidates").get<int>();
  EXPECT_LT(done_by_victim, total / 2);
  EXPECT_GE(done_by_victim + e2.occurrences(" candidate ") + e3.occurrences(" candidate "), total);
  EXPECT_EQ(pipeline.interrupt(), 0);
  EXPECT_EQ(e2.interrupt(), 0);
  EXPECT_EQ(e3.interrupt(), 0);
}

TEST(DdsComponents, EvaluatorFrozenMidRequestDoesNotCorruptTheResult) {
  const test_support::ScratchDir scratch("dds_freeze");
  const fs::path& dir = scratch.path();
  Child pipeline("serve --components surface_sampler,medial_analyzer" + dds(214), dir / "pipeline.log");
  Child frozen("serve --components grasp_evaluator --verbose --instance frozen" + dds(214), dir / "frozen.log");
  Child e2("serve --components grasp_evaluator --verbose --instance eb" + dds(214), dir / "e2.log");
  Child e3("serve --components grasp_evaluator --verbose --instance ec" + dds(214), dir / "e3.log");
  for (const Child* c : {&pipeline, &frozen, &e2, &e3}) {
    ASSERT_TRUE(c->wait_for("serving", std::chrono::seconds(30))) << c->log();
  }
  const fs::path out = dir / "dds_salt_can.json";
  Child request("request salt_can " + kPlanOptions + dds(214) + " --workers 3 --timeout 120 --out '" + out.string() + "'",
                dir / "request.log");
  ASSERT_TRUE(frozen.wait_for(" candidate ", std::chrono::seconds(90), 3)) << frozen.log() << request.log();
  frozen.signal(SIGSTOP);
  ASSERT_EQ(request.wait(std::chrono::seconds(120)), 0) << request.log();
  frozen.signal(SIGCONT);  // Wakes up late: whatever it still publishes is a duplicate.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  expect_each_candidate_once(out);
  expect_same_result(plan_reference("salt_can", dir), out);
  for (Child* c : {&pipeline, &frozen, &e2, &e3}) EXPECT_EQ(c->interrupt(), 0) << c->log();
}

TEST(DdsComponents, EnforcedSecurityAnswersAnAuthenticatedClientOnly) {
  // serve and request with DDS-Security enforced (PKI-DH, per-topic access, AES-GCM) from a keystore
  // made by scripts/keystore; a client without credentials never matches and times out.
  const test_support::ScratchDir scratch("dds_security");
  const fs::path& dir = scratch.path();
  const fs::path keystore = dir / "keystore";
  const std::string make_keystore = "'" + std::string(MEDIAL_GRASP_KEYSTORE_SCRIPT) + "' create '" +
                                    keystore.string() + "' >'" + (dir / "keystore.log").string() + "' 2>&1";
  ASSERT_EQ(std::system(make_keystore.c_str()), 0) << read_text(dir / "keystore.log");
  const std::string secure = " --security enforce --keystore '" + keystore.string() + "'";
  Child serve("serve" + dds(217) + secure, dir / "serve.log");
  ASSERT_TRUE(serve.wait_for("serving", std::chrono::seconds(60))) << serve.log();

  const fs::path stranger = dir / "stranger.json";
  EXPECT_EQ(run("request salt_can " + kPlanOptions + dds(217) + " --security off --timeout 8 --out '" +
                    stranger.string() + "'",
                dir / "stranger.log"),
            1)
      << read_text(dir / "stranger.log");
  EXPECT_FALSE(fs::exists(stranger));

  const fs::path out = dir / "secure.json";
  ASSERT_EQ(run("request salt_can " + kPlanOptions + dds(217) + secure + " --timeout 120 --out '" + out.string() + "'",
                dir / "secure.log"),
            0)
      << read_text(dir / "secure.log") << serve.log();
  expect_same_result(plan_reference("salt_can", dir), out);
  EXPECT_EQ(serve.interrupt(), 0) << serve.log();
}

TEST(DdsComponents, EvaluatorJoiningMidRequestTakesAShareOfWhatIsLeft) {
  // The baseline's 3904 candidates at the paper's 1 cm (one back-off distance) give the first
  // evaluator about 4 s of work, time for a second one to start, be discovered and take its share of
  // the rest (976 at 2 cm are as much work for the sanitizer build's tool). The medial planner's 742
  // took 1.3 s after the narrow-phase speed-up of 2026-12-22: the first evaluator did them all.
  const std::string options = std::string("--planner surface-normal --baseline-spacing ") +
                              (MEDIAL_GRASP_SANITIZED ? "0.02" : "0.01") + " --d-back 0 --seed 5";
  const test_support::ScratchDir scratch("dds_join");
  const fs::path& dir = scratch.path();
  Child pipeline("serve --components surface_sampler,medial_analyzer" + dds(218), dir / "pipeline.log");
  Child first("serve --components grasp_evaluator --verbose --instance first" + dds(218), dir / "first.log");
  for (const Child* c : {&pipeline, &first}) {
    ASSERT_TRUE(c->wait_for("serving", std::chrono::seconds(30))) << c->log();
  }
  const fs::path out = dir / "dds_salt_can.json";
  Child request("request salt_can " + options + dds(218) + " --workers 1 --timeout 180 --out '" + out.string() + "'",
                dir / "request.log");
  ASSERT_TRUE(first.wait_for(" candidate ", std::chrono::seconds(90), 3)) << first.log() << request.log();
  Child late("serve --components grasp_evaluator --verbose --instance late" + dds(218), dir / "late.log");
  ASSERT_EQ(request.wait(std::chrono::seconds(180)), 0) << request.log();
  expect_each_candidate_once(out);
  const fs::path plan = dir / "plan_salt_can.json";
  ASSERT_EQ(run("plan salt_can " + options + " -j 2 -q --out '" + plan.string() + "'", dir / "plan.log"), 0)
      << read_text(dir / "plan.log");
  expect_same_result(plan, out);
  const int total = Json::parse(read_text(out)).at("counts").at("candidates").get<int>();
  EXPECT_GT(late.occurrences(" candidate "), 0) << "the late evaluator took no share; first evaluated "
                                                << first.occurrences(" candidate ") << " of " << total;
  EXPECT_LT(first.occurrences(" candidate "), total) << "the first evaluator did everything";
  for (Child* c : {&pipeline, &first, &late}) EXPECT_EQ(c->interrupt(), 0) << c->log();
}

TEST(DdsComponents, OctomapFilesTravelInlineAndGiveThePlanResult) {
  // A .bt (binary stream) and an .ot (full stream) made by `scan`, named by paths relative to the
  // client's directory, which the server's working directory does not have: the server can only
  // plan them from the maps in the requests.
  const test_support::ScratchDir scratch("dds_inline_octomap");
  const fs::path& dir = scratch.path();
  const std::string in_dir = "cd '" + dir.string() + "' && '" + kCli + "' ";
  auto sh = [&](const std::string& args, const std::string& log) {
    const int status = std::system((in_dir + args + " > " + log + " 2>&1").c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  ASSERT_EQ(sh("scan salt_can --views 6 --voxel 0.01 --fill-interior --out filled.bt", "scan_bt.log"), 0)
      << read_text(dir / "scan_bt.log");
  ASSERT_EQ(sh("scan salt_can --views 6 --voxel 0.01 --out raw.ot", "scan_ot.log"), 0) << read_text(dir / "scan_ot.log");
  Child serve("serve" + dds(219), dir / "serve.log");
  ASSERT_TRUE(serve.wait_for("serving", std::chrono::seconds(30))) << serve.log();
  // 2 cm in every build: the 1 cm voxels sampled at 3 cm give the salt can no grasp (measured
  // under ASan), which would leave nothing to compare.
  const std::string kPlanOptions = "--resolution 0.02 --d-back 0 --seed 5";
  for (const std::string map : {"filled.bt", "raw.ot"}) {
    ASSERT_FALSE(fs::exists(fs::current_path() / map));
    ASSERT_EQ(sh("request " + map + " " + kPlanOptions + dds(219) + " --timeout 120 --out dds_" + map + ".json",
                 "request_" + map + ".log"),
              0)
        << read_text(dir / ("request_" + map + ".log")) << serve.log();
    ASSERT_EQ(sh("plan " + map + " " + kPlanOptions + " -q --out plan_" + map + ".json", "plan_" + map + ".log"), 0)
        << read_text(dir / ("plan_" + map + ".log"));
    expect_same_result(dir / ("plan_" + map + ".json"), dir / ("dds_" + map + ".json"));
    expect_each_candidate_once(dir / ("dds_" + map + ".json"));
  }
  EXPECT_EQ(serve.interrupt(), 0) << serve.log();
}

TEST(DdsComponents, FortyPercentDatagramLossOnTheResultPathLosesNothing) {
  // Two evaluator processes whose transport (Fast DDS's test UDPv4 transport, UDP only) drops 40 %
  // of every datagram they send: results, heartbeats, repairs, liveness and discovery. Reliable
  // KEEP_ALL results are repaired; a beat lost long enough only makes a peer evaluate a candidate
  // twice, which the collector deduplicates.
  const test_support::ScratchDir scratch("dds_lossy");
  const fs::path& dir = scratch.path();
  const std::string udp = dds(220) + " --no-shm";
  Child pipeline("serve --components surface_sampler,medial_analyzer" + udp, dir / "pipeline.log");
  Child e1("serve --components grasp_evaluator --verbose --instance la --test-drop-percent 40" + udp, dir / "e1.log");
  Child e2("serve --components grasp_evaluator --verbose --instance lb --test-drop-percent 40" + udp, dir / "e2.log");
  for (const Child* c : {&pipeline, &e1, &e2}) {
    ASSERT_TRUE(c->wait_for("serving", std::chrono::seconds(30))) << c->log();
  }
  const fs::path out = dir / "dds_salt_can.json";
  const fs::path log = dir / "request.log";
  ASSERT_EQ(run("request salt_can " + kPlanOptions + udp + " --workers 2 --timeout 240 --out '" + out.string() + "'", log), 0)
      << read_text(log) << e1.log() << e2.log();
  expect_each_candidate_once(out);
  expect_same_result(plan_reference("salt_can", dir), out);
  // Every result came through a lossy transport: the only evaluators are the two lossy ones. One of
  // them may see the candidates late (its own ACKNACKs are dropped too) and leave the whole request
  // to the other, so only the sum is asserted (seen once in the CI check).
  EXPECT_GT(e1.occurrences(" candidate ") + e2.occurrences(" candidate "), 0) << e1.log() << e2.log();
  for (Child* c : {&pipeline, &e1, &e2}) EXPECT_EQ(c->interrupt(), 0) << c->log();
}
