#include "medial_grasp/interfaces/dds_qos.hpp"

#include <memory>
#include <stdexcept>
#include <string>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

namespace medial_grasp::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps;

frtps::Duration_t to_duration(std::chrono::milliseconds ms) {
  const auto count = ms.count();
  return frtps::Duration_t(static_cast<std::int32_t>(count / 1000),
                           static_cast<std::uint32_t>((count % 1000) * 1000000));
}

template <class Qos>
void apply_common(const QosSettings& s, Qos* qos) {
  qos->reliability().kind = s.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos->reliability().max_blocking_time = to_duration(s.max_blocking_time);
  qos->durability().kind = s.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  qos->history().kind = s.keep_all ? fdds::KEEP_ALL_HISTORY_QOS : fdds::KEEP_LAST_HISTORY_QOS;
  qos->history().depth = s.history_depth;
  qos->resource_limits().max_samples = s.max_samples;
  qos->resource_limits().max_instances = s.max_instances;
  qos->resource_limits().max_samples_per_instance = s.max_samples_per_instance;
  qos->resource_limits().allocated_samples = s.allocated_samples;
  // Bounded IDL types have a huge maximum size: size payloads by the actual sample instead.
  qos->endpoint().history_memory_policy = frtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  qos->data_sharing().off();
  if (s.deadline.count() > 0) qos->deadline().period = to_duration(s.deadline);
}

}  // namespace

fdds::DataWriterQos writer_qos(QosProfile profile) {
  const QosSettings s = qos_settings(profile);
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  apply_common(s, &qos);
  qos.reliable_writer_qos().times.heartbeatPeriod = to_duration(s.heartbeat_period);
  qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  qos.liveliness().lease_duration = to_duration(s.writer_liveliness_lease);
  qos.liveliness().announcement_period = to_duration(s.writer_liveliness_announcement);
  qos.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
  return qos;
}

fdds::DataReaderQos reader_qos(QosProfile profile) {
  const QosSettings s = qos_settings(profile);
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  apply_common(s, &qos);
  // The reader requests an infinite lease, so it matches any writer (ROS 2 ones included) and
  // still detects the loss of ours after their 1 s lease.
  qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  return qos;
}

fdds::DomainParticipantQos participant_qos(const ParticipantOptions& options) {
  if (options.participant_lease.count() <= 0 || options.participant_announcement.count() <= 0 ||
      options.participant_announcement >= options.participant_lease) {
    throw std::invalid_argument("participant_qos: need 0 < announcement (" +
                                std::to_string(options.participant_announcement.count()) +
                                " ms) < lease (" + std::to_string(options.participant_lease.count()) +
                                " ms)");
  }
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  qos.name(options.name);
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.leaseDuration = to_duration(options.participant_lease);
  discovery.leaseDuration_announcementperiod = to_duration(options.participant_announcement);

  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.clear();
  if (options.shared_memory) {
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    shm->segment_size(kSharedMemorySegmentBytes);
    qos.transport().user_transports.push_back(shm);
  }
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  if (options.localhost_only) {
    udp->interfaceWhiteList.emplace_back("127.0.0.1");
    // Unicast discovery reaches participant ids 0..maxInitialPeersRange-1 of each initial peer
    // (Fast DDS default 4): a host running the components one per process has more (issue 8).
    udp->maxInitialPeersRange = kLocalhostParticipants;
    // Announce to the default multicast group and to unicast 127.0.0.1 (ports derived from the
    // domain and participant ids): discovery then works even where loopback drops multicast.
    frtps::rtps::Locator_t multicast;
    frtps::rtps::IPLocator::setIPv4(multicast, 239, 255, 0, 1);
    frtps::rtps::Locator_t loopback;
    frtps::rtps::IPLocator::setIPv4(loopback, 127, 0, 0, 1);
    qos.wire_protocol().builtin.initialPeersList.push_back(multicast);
    qos.wire_protocol().builtin.initialPeersList.push_back(loopback);
  }
  qos.transport().user_transports.push_back(udp);
  return qos;
}

}  // namespace medial_grasp::dds
