// Component options, registry and declared topics (issue 8); no DDS traffic.

#include <algorithm>

#include <gtest/gtest.h>

#include "medial_grasp/pipeline/components.hpp"

namespace mg = medial_grasp;

TEST(ComponentOptions, DefaultsAreValid) { EXPECT_TRUE(mg::ComponentOptions().validate().ok()); }

TEST(ComponentOptions, DomainOutOfRangeIsRejected) {
  mg::ComponentOptions o;
  o.domain_id = 233;
  const mg::Status s = o.validate();
  EXPECT_EQ(s.code(), mg::StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("233"), std::string::npos);
}

TEST(ComponentOptions, LeaseShorterThanTwoHeartbeatsIsRejected) {
  mg::ComponentOptions o;
  o.heartbeat_ms = 400;
  o.worker_lease_ms = 700;
  EXPECT_EQ(o.validate().code(), mg::StatusCode::kInvalidInput);
}

TEST(ComponentOptions, TestDatagramLossNeedsLoopbackUdpOnlyAndAtMostNinetyPercent) {
  mg::ComponentOptions o;
  o.test_drop_percent = 40;
  mg::Status s = o.validate();  // Shared memory on, every interface: the loss would be bypassed.
  EXPECT_EQ(s.code(), mg::StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("test_drop_percent"), std::string::npos) << s.message();
  o.localhost_only = true;
  o.shared_memory = false;
  EXPECT_TRUE(o.validate().ok());
  o.test_drop_percent = 91;
  s = o.validate();
  EXPECT_EQ(s.code(), mg::StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("91"), std::string::npos) << s.message();
}

TEST(ComponentOptions, InstanceWithSlashIsRejected) {
  mg::ComponentOptions o;
  o.instance = "a/b";
  EXPECT_EQ(o.validate().code(), mg::StatusCode::kInvalidInput);
}

TEST(ComponentRegistry, ListsTheFourComponentsInPipelineOrder) {
  const std::vector<std::string> names = mg::component_names();
  ASSERT_GE(names.size(), 4u);
  EXPECT_EQ(names[0], "surface_sampler");
  EXPECT_EQ(names[1], "medial_analyzer");
  EXPECT_EQ(names[2], "grasp_evaluator");
  EXPECT_EQ(names[3], "result_collector");
}

TEST(ComponentRegistry, UnknownNameIsRejectedWithTheKnownOnes) {
  std::unique_ptr<mg::Component> c;
  const mg::Status s = mg::make_component("teleporter", mg::ComponentOptions(), &c);
  EXPECT_EQ(s.code(), mg::StatusCode::kInvalidInput);
  EXPECT_NE(s.message().find("grasp_evaluator"), std::string::npos);
  EXPECT_EQ(c, nullptr);
}

TEST(ComponentRegistry, InvalidOptionsCreateNothing) {
  mg::ComponentOptions o;
  o.heartbeat_ms = 5;
  std::unique_ptr<mg::Component> c;
  EXPECT_EQ(mg::make_component("grasp_evaluator", o, &c).code(), mg::StatusCode::kInvalidInput);
  EXPECT_EQ(c, nullptr);
}

TEST(ComponentTopics, EvaluatorReadsCandidatesAndPublishesResultsWithTheResultsProfile) {
  std::unique_ptr<mg::Component> c;
  ASSERT_TRUE(mg::make_component("grasp_evaluator", mg::ComponentOptions(), &c).ok());
  const auto topics = c->topics();
  const auto has = [&](const std::string& topic, bool publishes, mg::dds::QosProfile profile) {
    return std::any_of(topics.begin(), topics.end(), [&](const mg::TopicInfo& t) {
      return t.topic == topic && t.publishes == publishes && t.profile == profile;
    });
  };
  EXPECT_TRUE(has("rt/medial_grasp/grasp_candidates", false, mg::dds::QosProfile::kLargeSamples));
  EXPECT_TRUE(has("rt/medial_grasp/grasp_results", true, mg::dds::QosProfile::kResults));
  EXPECT_EQ(topics.front().type, "medial_grasp_interfaces::msg::dds_::ObjectRequest_");
}
