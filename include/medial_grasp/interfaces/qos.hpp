#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "medial_grasp/interfaces/status.hpp"

/// DDS conventions of MedialGrasp that need no Fast DDS header: topic names, named QoS profiles as
/// plain values, the domain id from the environment. The Fast DDS QoS objects built from these
/// profiles are in dds_qos.hpp.
namespace medial_grasp::dds {

/// Topic names. ROS 2 maps topic "/medial_grasp/<name>" to DDS topic "rt/medial_grasp/<name>", so a
/// ROS 2 node built from interfaces/msg/ subscribes to "/medial_grasp/<name>".
/// Recommended profile per topic in brackets.
inline constexpr const char kTopicObjectRequest[] = "rt/medial_grasp/object_request";    ///< [kRequests] ObjectRequest
inline constexpr const char kTopicSurfaceSamples[] = "rt/medial_grasp/surface_samples";  ///< [kLargeSamples] SurfaceSamples
inline constexpr const char kTopicMedialAxis[] = "rt/medial_grasp/medial_axis";          ///< [kLargeSamples] MedialAxis
inline constexpr const char kTopicSliceStructures[] = "rt/medial_grasp/slice_structures";  ///< [kLargeSamples] SliceStructures
inline constexpr const char kTopicGraspCandidates[] = "rt/medial_grasp/grasp_candidates";  ///< [kLargeSamples] GraspCandidates
inline constexpr const char kTopicGraspResults[] = "rt/medial_grasp/grasp_results";      ///< [kResults] GraspResults
inline constexpr const char kTopicPlannerStatus[] = "rt/medial_grasp/planner_status";    ///< [kStatus] PlannerStatus
inline constexpr const char kTopicHandSpec[] = "rt/medial_grasp/hand_spec";              ///< [kLargeSamples] HandSpec

/// Environment variable holding the DDS domain id (decimal, 0..kMaxDomainId).
inline constexpr const char kDomainEnvironmentVariable[] = "MEDIAL_GRASP_DDS_DOMAIN";
/// Largest domain id whose RTPS ports (7400 + 250 * id + offsets) stay below 65536.
inline constexpr int kMaxDomainId = 232;
/// Size of the shared-memory transport segment [bytes]: 16 MiB (the 512 KiB default drops 1-2 % of
/// 1 MB writes).
inline constexpr std::uint32_t kSharedMemorySegmentBytes = 16u * 1024u * 1024u;

/// Participants per host that localhost-only discovery reaches (unicast to participant ids
/// 0..kLocalhostParticipants-1 on 127.0.0.1).
inline constexpr std::uint32_t kLocalhostParticipants = 64;

/// Named QoS profiles. All are RELIABLE, keyless-topic friendly, use dynamically sized history
/// payloads (bounded IDL types would otherwise preallocate their maximum size per history slot)
/// and switch data-sharing delivery off.
enum class QosProfile {
  kRequests,      ///< RELIABLE, KEEP_ALL, VOLATILE (a restarted server does not replay old requests).
  kResults,       ///< RELIABLE, KEEP_ALL, TRANSIENT_LOCAL, 100 ms heartbeat, bounded resource limits.
  kLargeSamples,  ///< RELIABLE, KEEP_LAST 2, TRANSIENT_LOCAL; meant for MB-sized samples (use with
                  ///< the 16 MiB shared-memory segment of Participant).
  kStatus,        ///< RELIABLE, KEEP_LAST 16, VOLATILE: progress reports.
  kHeartbeat,     ///< RELIABLE, KEEP_LAST 1, VOLATILE, DEADLINE kHeartbeatDeadline: a component's
                  ///< periodic liveness status (every kHeartbeatPeriod); a reader's listener
                  ///< reports a writer silent for longer (issue 9).
};

/// Period of the liveness status a component publishes on a kHeartbeat topic.
inline constexpr std::chrono::milliseconds kHeartbeatPeriod{100};
/// DEADLINE of the kHeartbeat profile (offered by writers, requested by readers): 2.5 periods, so
/// that a late beat on a loaded machine is not a missed deadline.
inline constexpr std::chrono::milliseconds kHeartbeatDeadline{250};

/// Stable lower-case profile name ("requests", "results", "large_samples", "status", "heartbeat").
const char* qos_profile_name(QosProfile profile);

/// The values of a named profile, shared by writers and readers of that profile.
struct QosSettings {
  /// RELIABLE (true) or BEST_EFFORT.
  bool reliable = true;
  /// KEEP_ALL (true) or KEEP_LAST history_depth.
  bool keep_all = false;
  /// Depth for KEEP_LAST.
  std::int32_t history_depth = 1;
  /// TRANSIENT_LOCAL (true) or VOLATILE.
  bool transient_local = false;
  /// Reliable writer heartbeat period.
  std::chrono::milliseconds heartbeat_period{100};
  /// Resource limits: samples kept in a history. With KEEP_ALL a full writer history drops its
  /// oldest sample acknowledged by every reader (or blocks up to max_blocking_time).
  std::int32_t max_samples = 1;
  /// Resource limits: instances (topics are keyless, so 1).
  std::int32_t max_instances = 1;
  /// Resource limits: samples per instance (equals max_samples on keyless topics).
  std::int32_t max_samples_per_instance = 1;
  /// Samples allocated up front.
  std::int32_t allocated_samples = 1;
  /// How long a write may block on a full reliable history.
  std::chrono::milliseconds max_blocking_time{1000};
  /// Writer liveliness lease (AUTOMATIC): a crashed writer is noticed after this long.
  std::chrono::milliseconds writer_liveliness_lease{1000};
  /// Writer liveliness announcement period (a third of the lease).
  std::chrono::milliseconds writer_liveliness_announcement{333};
  /// DEADLINE period (writers offer it, readers request it); 0: none (infinite).
  std::chrono::milliseconds deadline{0};
};

/// The settings of `profile` (see QosProfile for the values).
QosSettings qos_settings(QosProfile profile);

/// Parses a domain id: decimal digits only (no sign, no spaces), 0..kMaxDomainId. On failure
/// returns kInvalidInput naming the text and leaves *domain_id unchanged.
Status parse_domain_id(const std::string& text, int* domain_id);

/// The domain id from MEDIAL_GRASP_DDS_DOMAIN, or `fallback` when the variable is unset or empty.
/// Throws std::invalid_argument naming the variable and its value when it is not a valid id.
int domain_id_from_environment(int fallback = 0);

/// Loads Fast DDS XML profiles (FASTRTPS_DEFAULT_PROFILES_FILE, DEFAULT_FASTRTPS_PROFILES.xml in
/// the working directory, and `xml_file` when not empty). Call it before reading default QoS from
/// the factory: Fast DDS loads XML profiles lazily otherwise. Participant calls it. Returns
/// kInvalidInput when `xml_file` cannot be loaded.
Status load_profiles(const std::string& xml_file = "");

}  // namespace medial_grasp::dds
