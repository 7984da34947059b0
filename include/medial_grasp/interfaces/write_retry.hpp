#pragma once

// Retrying a refused DDS write with exponential backoff (issue 9, "no write failure unhandled").
// A RELIABLE KEEP_ALL writer with bounded resource limits (QosProfile::kResults) refuses a write
// once its history holds max_samples samples that some matched reader has not acknowledged yet (a
// slow or frozen subscriber): DataWriter::write blocks up to max_blocking_time, then fails. Such a
// failure is transient; publish_with_retry() tries again with growing pauses until the sample is
// accepted, the policy's time runs out or the caller stops, and reports every outcome in a Status.
// No Fast DDS header.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>

#include "medial_grasp/interfaces/status.hpp"

namespace medial_grasp::dds {

/// How long and how often a refused write is retried.
struct WriteRetryPolicy {
  /// Pause after the first refusal [ms]; doubles after each further one up to max_backoff.
  std::chrono::milliseconds first_backoff{10};
  /// Longest pause between two attempts [ms].
  std::chrono::milliseconds max_backoff{500};
  /// Give up once this long has passed since the first attempt (each attempt itself may block up
  /// to the profile's max_blocking_time, 1 s) [ms]. Must be positive.
  std::chrono::milliseconds give_up_after{30000};
};

/// Publishes `sample` with `publisher` (a TypedPublisher, or anything with
/// `Status publish(const Message&)` and `const std::string& topic_name() const`), retrying refused
/// writes per `policy`. Returns kOk once a write is accepted; kTimeout naming the topic, the
/// number of attempts and the last error when the policy's time ran out; kCancelled when `stop`
/// (may be empty; polled between attempts) returned true. `*refused` (may be null) is increased by
/// the number of refused attempts. Throws std::invalid_argument for a non-positive give_up_after
/// or a negative backoff.
template <class Publisher, class Message>
Status publish_with_retry(Publisher& publisher, const Message& sample, const WriteRetryPolicy& policy = {},
                          std::uint64_t* refused = nullptr, const std::function<bool()>& stop = {}) {
  if (policy.give_up_after.count() <= 0 || policy.first_backoff.count() < 0 || policy.max_backoff.count() < 0) {
    throw std::invalid_argument("publish_with_retry: need give_up_after > 0 and backoffs >= 0 (got " +
                                std::to_string(policy.give_up_after.count()) + ", " +
                                std::to_string(policy.first_backoff.count()) + ", " +
                                std::to_string(policy.max_backoff.count()) + " ms)");
  }
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const auto give_up = start + policy.give_up_after;
  auto backoff = policy.first_backoff;
  Status last = publisher.publish(sample);
  std::uint64_t attempts = 1;
  while (!last.ok()) {
    if (refused != nullptr) ++*refused;
    if (stop && stop()) {
      return Status(StatusCode::kCancelled, "write on " + publisher.topic_name() + " abandoned on shutdown after " +
                                                std::to_string(attempts) + " refused attempts: " + last.message());
    }
    const auto now = Clock::now();
    if (now >= give_up) {
      const auto waited = std::chrono::duration_cast<std::chrono::milliseconds>(now - start).count();
      return Status(StatusCode::kTimeout, "write on " + publisher.topic_name() + " refused " + std::to_string(attempts) +
                                              " times over " + std::to_string(waited) + " ms (a matched reader "
                                              "acknowledges nothing): " + last.message());
    }
    std::this_thread::sleep_for(std::min<Clock::duration>(backoff, give_up - now));
    backoff = std::min(policy.max_backoff, std::max(std::chrono::milliseconds(1), backoff * 2));
    last = publisher.publish(sample);
    ++attempts;
  }
  return last;
}

}  // namespace medial_grasp::dds
