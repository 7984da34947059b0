// Untrusted DDS samples (issue 9): a component that receives a bad sample drops it, logs the
// reason on stderr ("warning: <component>: ...") and publishes a PlannerStatus error for the
// request the sample names. One running component per test, fed by a raw publisher in the same
// process (the components' shared participant), loopback only, one DDS domain id per test.

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <medial_grasp_interfaces/msg/GraspResultsPubSubTypes.h>
#include <medial_grasp_interfaces/msg/ObjectRequestPubSubTypes.h>
#include <medial_grasp_interfaces/msg/PlannerStatusPubSubTypes.h>
#include <medial_grasp_interfaces/msg/SurfaceSamplesPubSubTypes.h>

#include "../src/components/component_common.hpp"
#include "medial_grasp/interfaces/qos.hpp"
#include "medial_grasp/interfaces/typed_publisher.hpp"
#include "medial_grasp/interfaces/typed_subscriber.hpp"
#include "medial_grasp/pipeline/components.hpp"
#include "medial_grasp/pipeline/message_conversion.hpp"

namespace mg = medial_grasp;
namespace dds = medial_grasp::dds;
namespace msg = medial_grasp_interfaces::msg;
namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

mg::ComponentOptions options(int offset) {
  mg::ComponentOptions o;
  o.domain_id = 20 + static_cast<int>((::getpid() * 7 + offset) % 180);
  o.localhost_only = true;
  o.shared_memory = false;
  return o;
}

mg::MessageHeader header(const std::string& request_id) {
  mg::MessageHeader h;
  h.request_id = request_id;
  h.object_id = "tetrahedron";
  h.seq = 1;
  return h;
}

// Sends this process's stderr to a file while it lives (the components log with fprintf).
class StderrCapture {
 public:
  explicit StderrCapture(const std::string& name)
      : path_(fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()) + ".log")) {
    std::fflush(stderr);
    saved_ = ::dup(2);
    const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 2);
    ::close(fd);
  }
  ~StderrCapture() {
    restore();
    fs::remove(path_);
  }
  // Restores stderr and returns what was written meanwhile.
  std::string text() {
    restore();
    std::ifstream in(path_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

 private:
  void restore() {
    if (saved_ < 0) return;
    std::fflush(stderr);
    ::dup2(saved_, 2);
    ::close(saved_);
    saved_ = -1;
  }
  fs::path path_;
  int saved_ = -1;
};

// Collects the PlannerStatus samples of one request.
class StatusWatch {
 public:
  StatusWatch(dds::Participant& participant, std::string request_id)
      : request_id_(std::move(request_id)),
        sub_(participant, dds::kTopicPlannerStatus, dds::QosProfile::kStatus,
             [this](const msg::PlannerStatus& m) { on_status(m); }) {}

  // The first FAILED status of the request within `timeout`; false when none came.
  bool wait_failed(std::chrono::seconds timeout, mg::PlannerStatusInfo* out) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!cv_.wait_for(lock, timeout, [this] { return !failed_.empty(); })) return false;
    *out = failed_.front();
    return true;
  }

 private:
  void on_status(const msg::PlannerStatus& m) {
    mg::PlannerStatusInfo info;
    if (!mg::status_from_message(m, &info).ok() || info.header.request_id != request_id_) return;
    if (info.state != mg::PlannerState::kFailed) return;
    std::lock_guard<std::mutex> lock(mutex_);
    failed_.push_back(info);
    cv_.notify_all();
  }

  std::string request_id_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<mg::PlannerStatusInfo> failed_;
  dds::TypedSubscriber<msg::PlannerStatusPubSubType> sub_;
};

// Starts component `name`, publishes `sample` on `topic` until the component's FAILED status for
// `request_id` arrives (a late-matching reader may miss the first write), stops it and returns the
// status and the captured stderr.
template <typename PubSubType>
void feed_bad_sample(const std::string& name, const mg::ComponentOptions& o, const char* topic,
                     dds::QosProfile profile, const typename PubSubType::type& sample,
                     const std::string& request_id, mg::PlannerStatusInfo* status, bool* failed, std::string* log) {
  StderrCapture capture(name);
  {
    std::unique_ptr<mg::Component> component;
    ASSERT_TRUE(mg::make_component(name, o, &component).ok());
    ASSERT_TRUE(component->start().ok());
    std::shared_ptr<dds::Participant> participant = mg::components::shared_participant(o);
    StatusWatch watch(*participant, request_id);
    dds::TypedPublisher<PubSubType> pub(*participant, topic, profile);
    ASSERT_TRUE(pub.wait_for_match(std::chrono::seconds(10)));
    *failed = false;
    for (int attempt = 0; attempt < 10 && !*failed; ++attempt) {
      ASSERT_TRUE(pub.publish(sample).ok());
      *failed = watch.wait_failed(std::chrono::seconds(2), status);
    }
    component->stop();
  }
  *log = capture.text();
}

TEST(ComponentBadSamples, SamplerDropsARequestWithANaNVertexAndReportsIt) {
  const mg::ComponentOptions o = options(1);
  mg::PlanRequest r;
  r.header = header("bad-request-1");
  r.options.object = "tetrahedron.obj";
  r.has_inline_mesh = true;
  r.mesh.vertices = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0, 0, 0.1}};
  r.mesh.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  msg::ObjectRequest m;
  ASSERT_TRUE(mg::request_to_message(r, &m).ok());
  m.mesh().vertices()[4] = kNaN;  // y of vertex 1
  mg::PlannerStatusInfo status;
  bool failed = false;
  std::string log;
  feed_bad_sample<msg::ObjectRequestPubSubType>("surface_sampler", o, dds::kTopicObjectRequest,
                                                dds::QosProfile::kRequests, m, "bad-request-1", &status, &failed,
                                                &log);
  ASSERT_TRUE(failed) << "no FAILED PlannerStatus for the request; stderr:\n" << log;
  EXPECT_EQ(status.stage, "sampling");
  ASSERT_EQ(status.errors.size(), 1u);
  EXPECT_EQ(status.errors[0].rfind("invalid_input", 0), 0u) << status.errors[0];
  EXPECT_NE(status.errors[0].find("finite"), std::string::npos) << status.errors[0];
  EXPECT_NE(log.find("warning: surface_sampler: " + status.errors[0]), std::string::npos) << log;
}

TEST(ComponentBadSamples, SamplerReportsAnInlineOctomapItCannotParse) {
  // Bytes that are no OcTree stream: octomap's reader runs isolated, the sampler reports it.
  const mg::ComponentOptions o = options(4);
  mg::PlanRequest r;
  r.header = header("bad-octomap-4");
  r.options.object = "scan.bt";
  r.has_inline_octomap = true;
  r.octomap.resolution = 0.01;
  r.octomap.data.assign(64, '\xff');
  msg::ObjectRequest m;
  ASSERT_TRUE(mg::request_to_message(r, &m).ok());
  mg::PlannerStatusInfo status;
  bool failed = false;
  std::string log;
  feed_bad_sample<msg::ObjectRequestPubSubType>("surface_sampler", o, dds::kTopicObjectRequest,
                                                dds::QosProfile::kRequests, m, "bad-octomap-4", &status, &failed,
                                                &log);
  ASSERT_TRUE(failed) << "no FAILED PlannerStatus for the request; stderr:\n" << log;
  EXPECT_EQ(status.stage, "sampling");
  ASSERT_EQ(status.errors.size(), 1u);
  EXPECT_NE(status.errors[0].find("OctoMap message 'scan.bt'"), std::string::npos) << status.errors[0];
  EXPECT_NE(log.find("warning: surface_sampler: " + status.errors[0]), std::string::npos) << log;
}

TEST(ComponentBadSamples, AnalyzerDropsSamplesWithANaNPointAndReportsIt) {
  const mg::ComponentOptions o = options(2);
  mg::SurfaceSamples s;
  s.points = {{0.1, 0.2, 0.3}, {-0.05, 0.0, 0.1}};
  s.normals = {{0.0, 0.0, 1.0}, {1.0, 0.0, 0.0}};
  s.resolution = 0.01;
  s.bbox_min = {-0.1, -0.1, 0.0};
  s.bbox_max = {0.1, 0.1, 0.3};
  s.center_of_mass = {0.0, 0.0, 0.1};
  s.max_radius = 0.3;
  msg::SurfaceSamples m;
  ASSERT_TRUE(mg::samples_to_message(s, header("bad-samples-2"), &m).ok());
  m.points()[4] = kNaN;
  mg::PlannerStatusInfo status;
  bool failed = false;
  std::string log;
  feed_bad_sample<msg::SurfaceSamplesPubSubType>("medial_analyzer", o, dds::kTopicSurfaceSamples,
                                                 dds::QosProfile::kLargeSamples, m, "bad-samples-2", &status,
                                                 &failed, &log);
  ASSERT_TRUE(failed) << "no FAILED PlannerStatus for the request; stderr:\n" << log;
  EXPECT_EQ(status.stage, "medial_analysis");
  ASSERT_EQ(status.errors.size(), 1u);
  EXPECT_EQ(status.errors[0].rfind("invalid_input", 0), 0u) << status.errors[0];
  EXPECT_NE(log.find("warning: medial_analyzer: " + status.errors[0]), std::string::npos) << log;
}

TEST(ComponentBadSamples, CollectorDropsAResultWithANonUnitQuaternionAndReportsIt) {
  const mg::ComponentOptions o = options(3);
  mg::GraspRecord g;
  g.hand_pose.rotation = Eigen::Quaterniond::Identity();
  g.pregrasp_pose.rotation = Eigen::Quaterniond::Identity();
  msg::GraspResult one;
  ASSERT_TRUE(mg::grasp_result_to_message(0, g, &one).ok());
  one.x_oh().orientation().w(2.0);
  msg::GraspResults m;
  mg::header_to_message(header("bad-results-3"), &m.header());
  m.results().push_back(one);
  mg::PlannerStatusInfo status;
  bool failed = false;
  std::string log;
  feed_bad_sample<msg::GraspResultsPubSubType>("result_collector", o, dds::kTopicGraspResults,
                                               dds::QosProfile::kResults, m, "bad-results-3", &status, &failed,
                                               &log);
  ASSERT_TRUE(failed) << "no FAILED PlannerStatus for the request; stderr:\n" << log;
  EXPECT_EQ(status.stage, "collection");
  ASSERT_EQ(status.errors.size(), 1u);
  EXPECT_NE(status.errors[0].find("invalid_input"), std::string::npos) << status.errors[0];
  EXPECT_NE(status.errors[0].find("bad-results-3"), std::string::npos) << status.errors[0];
  EXPECT_NE(log.find("warning: result_collector: GraspResults dropped: invalid_input"), std::string::npos) << log;
}

}  // namespace
