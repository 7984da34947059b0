#pragma once

#include <cstdint>
#include <string>

#include <medial_grasp_interfaces/msg/PlannerStatusPubSubTypes.h>

#include "component_common.hpp"
#include "medial_grasp/interfaces/typed_publisher.hpp"

namespace medial_grasp::components {

/// Publishes on `out` that `component` gave up on the request of `header` at `stage`
/// (PlannerState::kFailed, `status` as its error, sequence number `seq`), and logs `status`; a
/// publish that fails is logged too. `out` must not be null.
inline void publish_failure(const std::string& component, const std::string& stage, const MessageHeader& header,
                            std::uint64_t seq, const Status& status,
                            dds::TypedPublisher<medial_grasp_interfaces::msg::PlannerStatusPubSubType>* out) {
  log_warning(component, status.to_string());
  PlannerStatusInfo info;
  info.header = header;
  info.header.seq = seq;
  info.state = PlannerState::kFailed;
  info.stage = stage;
  info.errors.push_back(status.to_string());
  medial_grasp_interfaces::msg::PlannerStatus m;
  status_to_message(info, &m);
  const Status published = out->publish(m);
  if (!published.ok()) log_warning(component, "cannot report the failure: " + published.to_string());
}

}  // namespace medial_grasp::components
