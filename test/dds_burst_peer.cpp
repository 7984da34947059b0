// Publisher process of test_dds_faults (issue 9): a burst of COUNT GraspResults (one result each,
// candidate_id = index, request_id "burst", seq = index) on kTopicGraspResults (profile kResults:
// RELIABLE, KEEP_ALL, 256-sample history) over loopback UDP, every write through
// dds::publish_with_retry, the publishing path of the GraspEvaluator. A subscriber that
// acknowledges slowly fills the history and makes writes block and fail; they are retried with
// backoff until accepted or, after GIVE_UP_MS, reported.
// Usage: dds_burst_peer <domain_id> <count> <give_up_ms>
// Prints "burst: wrote N in T ms, R writes refused and retried" and exits 0 once the subscriber
// acknowledged everything; on a write still refused after GIVE_UP_MS prints
// "burst: sample I not written: <status>" and exits 4 (3: no subscriber, 5: not acknowledged).

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <medial_grasp_interfaces/msg/GraspResultsPubSubTypes.h>

#include "medial_grasp/interfaces/participant.hpp"
#include "medial_grasp/interfaces/qos.hpp"
#include "medial_grasp/interfaces/typed_publisher.hpp"
#include "medial_grasp/interfaces/write_retry.hpp"

int main(int argc, char** argv) {
  namespace dds = medial_grasp::dds;
  namespace msg = medial_grasp_interfaces::msg;
  using Clock = std::chrono::steady_clock;
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s <domain_id> <count> <give_up_ms>\n", argv[0]);
    return 2;
  }
  int domain_id = 0;
  const medial_grasp::Status parsed = dds::parse_domain_id(argv[1], &domain_id);
  const long count = std::strtol(argv[2], nullptr, 10);
  const long give_up_ms = std::strtol(argv[3], nullptr, 10);
  if (!parsed.ok() || count <= 0 || give_up_ms <= 0) {
    std::fprintf(stderr, "dds_burst_peer: bad arguments %s %s %s\n", argv[1], argv[2], argv[3]);
    return 2;
  }
  dds::ParticipantOptions options;
  options.domain_id = domain_id;
  options.name = "medial_grasp_burst_peer";
  options.localhost_only = true;
  options.shared_memory = false;  // The network path, with its flow control.
  dds::Participant participant(options);
  dds::TypedPublisher<msg::GraspResultsPubSubType> publisher(participant, dds::kTopicGraspResults,
                                                             dds::QosProfile::kResults);
  if (!publisher.wait_for_match(std::chrono::seconds(30))) {
    std::fprintf(stderr, "burst: no subscriber within 30 s\n");
    return 3;
  }
  dds::WriteRetryPolicy retry;
  retry.give_up_after = std::chrono::milliseconds(give_up_ms);
  std::uint64_t refused = 0;
  const auto t0 = Clock::now();
  for (long i = 0; i < count; ++i) {
    msg::GraspResults sample;
    sample.header().request_id() = std::string("burst");
    sample.header().frame_id() = std::string("object");
    sample.header().seq(static_cast<std::uint64_t>(i));
    msg::GraspResult result;
    result.candidate_id(static_cast<std::uint32_t>(i));
    result.force_closure(i % 3 == 0);
    sample.results().push_back(result);
    const medial_grasp::Status s = dds::publish_with_retry(publisher, sample, retry, &refused);
    if (!s.ok()) {
      std::fprintf(stderr, "burst: sample %ld not written: %s\n", i, s.to_string().c_str());
      return 4;
    }
  }
  const auto written_ms = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - t0).count();
  const medial_grasp::Status acked = publisher.wait_for_acknowledgments(std::chrono::seconds(60));
  if (!acked.ok()) {
    std::fprintf(stderr, "burst: %s\n", acked.to_string().c_str());
    return 5;
  }
  std::fprintf(stderr, "burst: wrote %ld in %lld ms, %llu writes refused and retried\n", count,
               static_cast<long long>(written_ms), static_cast<unsigned long long>(refused));
  return 0;
}
