// dds::publish_with_retry (issue 9): a refused write is retried with growing pauses until it is
// accepted, reported as kTimeout after the policy's time, or abandoned (kCancelled) on shutdown.
// A fake publisher refuses a given number of writes; no DDS traffic.

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "medial_grasp/interfaces/write_retry.hpp"

namespace medial_grasp::dds {
namespace {

using Clock = std::chrono::steady_clock;

// Refuses the first `refusals` writes (like a full KEEP_ALL history), then accepts.
struct FakePublisher {
  int refusals = 0;
  std::vector<Clock::time_point> attempts;
  std::vector<int> accepted;
  std::string topic = "rt/medial_grasp/grasp_results";
  Status publish(const int& sample) {
    attempts.push_back(Clock::now());
    if (static_cast<int>(attempts.size()) <= refusals) {
      return Status(StatusCode::kInternal, "Fast DDS refused a sample on " + topic + " (history full)");
    }
    accepted.push_back(sample);
    return Status();
  }
  const std::string& topic_name() const { return topic; }
};

TEST(WriteRetry, RefusedWritesAreRetriedWithGrowingPausesUntilAccepted) {
  FakePublisher p;
  p.refusals = 5;
  WriteRetryPolicy policy;
  policy.first_backoff = std::chrono::milliseconds(4);
  policy.max_backoff = std::chrono::milliseconds(16);
  std::uint64_t refused = 0;
  const Status s = publish_with_retry(p, 42, policy, &refused);
  EXPECT_TRUE(s.ok()) << s.to_string();
  EXPECT_EQ(refused, 5u);
  ASSERT_EQ(p.attempts.size(), 6u);
  EXPECT_EQ(p.accepted, std::vector<int>{42});
  // Pauses 4, 8, 16, 16, 16 ms: doubling, capped.
  const std::vector<int> expected = {4, 8, 16, 16, 16};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const auto pause = std::chrono::duration_cast<std::chrono::milliseconds>(p.attempts[i + 1] - p.attempts[i]);
    EXPECT_GE(pause.count(), expected[i]) << "pause " << i;
  }
}

TEST(WriteRetry, AWriteStillRefusedAfterThePolicysTimeIsReported) {
  FakePublisher p;
  p.refusals = 1 << 30;
  WriteRetryPolicy policy;
  policy.first_backoff = std::chrono::milliseconds(1);
  policy.max_backoff = std::chrono::milliseconds(10);
  policy.give_up_after = std::chrono::milliseconds(100);
  std::uint64_t refused = 0;
  const auto t0 = Clock::now();
  const Status s = publish_with_retry(p, 7, policy, &refused);
  const auto waited = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - t0).count();
  EXPECT_EQ(s.code(), StatusCode::kTimeout);
  EXPECT_NE(s.message().find("rt/medial_grasp/grasp_results"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("refused " + std::to_string(p.attempts.size()) + " times"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("history full"), std::string::npos) << s.message();
  EXPECT_TRUE(p.accepted.empty());
  EXPECT_EQ(refused, p.attempts.size());
  EXPECT_GE(waited, 100);
  EXPECT_GT(p.attempts.size(), 5u);
}

TEST(WriteRetry, ShutdownAbandonsTheWriteWithCancelled) {
  FakePublisher p;
  p.refusals = 1 << 30;
  int polls = 0;
  const Status s = publish_with_retry(p, 1, WriteRetryPolicy(), nullptr, [&] { return ++polls >= 3; });
  EXPECT_EQ(s.code(), StatusCode::kCancelled);
  EXPECT_EQ(p.attempts.size(), 3u);
  EXPECT_NE(s.message().find("shutdown"), std::string::npos) << s.message();
}

TEST(WriteRetry, AnAcceptedFirstWriteIsNotRetried) {
  FakePublisher p;
  std::uint64_t refused = 0;
  EXPECT_TRUE(publish_with_retry(p, 3, WriteRetryPolicy(), &refused).ok());
  EXPECT_EQ(refused, 0u);
  EXPECT_EQ(p.attempts.size(), 1u);
}

TEST(WriteRetry, ABadPolicyThrowsWithItsValues) {
  FakePublisher p;
  WriteRetryPolicy policy;
  policy.give_up_after = std::chrono::milliseconds(0);
  EXPECT_THROW(publish_with_retry(p, 3, policy), std::invalid_argument);
  EXPECT_TRUE(p.attempts.empty());
}

}  // namespace
}  // namespace medial_grasp::dds
