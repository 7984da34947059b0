#pragma once

// Liveness of the components (issue 9): a StatusBeacon publishes a component's PlannerStatus
// "alive" every dds::kHeartbeatPeriod on its status topic (QosProfile::kHeartbeat, DEADLINE
// dds::kHeartbeatDeadline); the HealthMonitor component reads those topics with a deadline
// listener on each reader and publishes a PlannerStatus error naming the silent component on
// kTopicPlannerStatus (and a recovery when it speaks again). Private to medial_grasp_components.

#include <memory>
#include <string>

#include "medial_grasp/interfaces/participant.hpp"
#include "medial_grasp/pipeline/components.hpp"

namespace medial_grasp::components {

/// Stage name of the liveness statuses on kTopicPlannerStatus (request_id "*").
inline constexpr const char kLivenessStage[] = "liveliness";

/// Publishes PlannerStatus {request_id "*", frame_id = the component id, state RUNNING, stage
/// "alive"} every dds::kHeartbeatPeriod from its own thread (so a component busy in a long stage
/// still beats; only a frozen or dead process falls silent), and a final IDLE "stopped" on stop().
class StatusBeacon {
 public:
  StatusBeacon();
  ~StatusBeacon();
  StatusBeacon(const StatusBeacon&) = delete;
  StatusBeacon& operator=(const StatusBeacon&) = delete;

  /// Creates the writer on `topic` (profile kHeartbeat) and starts beating as `component_id`.
  /// Throws like dds::RawWriter.
  void start(dds::Participant& participant, const std::string& topic, const std::string& component_id);
  /// Stops beating (idempotent), says "stopped" and deletes the writer.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Factory of the health_monitor component.
std::unique_ptr<Component> make_health_monitor(const ComponentOptions& options);

}  // namespace medial_grasp::components
