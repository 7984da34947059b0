#include "medial_grasp/interfaces/qos.hpp"

#include <cstdlib>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

namespace medial_grasp::dds {

const char* qos_profile_name(QosProfile profile) {
  switch (profile) {
    case QosProfile::kRequests: return "requests";
    case QosProfile::kResults: return "results";
    case QosProfile::kLargeSamples: return "large_samples";
    case QosProfile::kStatus: return "status";
    case QosProfile::kHeartbeat: return "heartbeat";
  }
  return "unknown";
}

QosSettings qos_settings(QosProfile profile) {
  QosSettings s;
  s.reliable = true;
  s.heartbeat_period = std::chrono::milliseconds(100);
  s.max_blocking_time = std::chrono::milliseconds(1000);
  s.writer_liveliness_lease = std::chrono::milliseconds(1000);
  s.writer_liveliness_announcement = std::chrono::milliseconds(333);
  s.max_instances = 1;
  switch (profile) {
    case QosProfile::kRequests:
      s.keep_all = true;
      s.transient_local = false;
      s.max_samples = 64;
      s.allocated_samples = 4;
      break;
    case QosProfile::kResults:
      // A long-running server keeps the last 256 result sets for late joiners, not all of them.
      s.keep_all = true;
      s.transient_local = true;
      s.max_samples = 256;
      s.allocated_samples = 8;
      break;
    case QosProfile::kLargeSamples:
      s.keep_all = false;
      s.history_depth = 2;
      s.transient_local = true;
      s.max_samples = 4;
      s.allocated_samples = 1;
      break;
    case QosProfile::kStatus:
      s.keep_all = false;
      s.history_depth = 16;
      s.transient_local = false;
      s.max_samples = 32;
      s.allocated_samples = 4;
      break;
    case QosProfile::kHeartbeat:
      // Only the latest beat matters: a frozen reader never blocks the writer.
      s.keep_all = false;
      s.history_depth = 1;
      s.transient_local = false;
      s.max_samples = 1;
      s.allocated_samples = 1;
      s.deadline = kHeartbeatDeadline;
      break;
  }
  s.max_samples_per_instance = s.max_samples;
  return s;
}

Status parse_domain_id(const std::string& text, int* domain_id) {
  const auto bad = [&text](const std::string& why) {
    return Status(StatusCode::kInvalidInput, std::string(kDomainEnvironmentVariable) + "='" +
                                                 text + "': " + why + " (expected 0.." +
                                                 std::to_string(kMaxDomainId) + ")");
  };
  if (text.empty()) return bad("empty");
  if (text.size() > 3) return bad("not a domain id");
  int value = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return bad("not a decimal number");
    value = value * 10 + (c - '0');
  }
  if (value > kMaxDomainId) return bad("out of range");
  if (domain_id != nullptr) *domain_id = value;
  return Status();
}

int domain_id_from_environment(int fallback) {
  const char* text = std::getenv(kDomainEnvironmentVariable);
  if (text == nullptr || *text == '\0') return fallback;
  int domain_id = fallback;
  Status status = parse_domain_id(text, &domain_id);
  if (!status.ok()) throw std::invalid_argument(status.message());
  return domain_id;
}

Status load_profiles(const std::string& xml_file) {
  auto* factory = eprosima::fastdds::dds::DomainParticipantFactory::get_instance();
  if (factory->load_profiles() != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    return Status(StatusCode::kInvalidInput, "Fast DDS could not load its default XML profiles");
  }
  if (!xml_file.empty() &&
      factory->load_XML_profiles_file(xml_file) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    return Status(StatusCode::kInvalidInput, "Fast DDS could not load XML profiles from " + xml_file);
  }
  return Status();
}

}  // namespace medial_grasp::dds
