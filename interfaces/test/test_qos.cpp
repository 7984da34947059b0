#include <gtest/gtest.h>

#include <memory>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include "medial_grasp/interfaces/dds_qos.hpp"
#include "medial_grasp/interfaces/qos.hpp"

namespace medial_grasp::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

TEST(QosProfiles, ResultsAreReliableKeepAllTransientLocalWithFastHeartbeat) {
  const fdds::DataWriterQos w = writer_qos(QosProfile::kResults);
  EXPECT_EQ(w.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(w.history().kind, fdds::KEEP_ALL_HISTORY_QOS);
  EXPECT_EQ(w.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(w.reliable_writer_qos().times.heartbeatPeriod, Duration_t(0, 100000000u));
  EXPECT_EQ(w.resource_limits().max_samples, 256);
  EXPECT_EQ(w.resource_limits().max_samples_per_instance, 256);
  EXPECT_EQ(w.resource_limits().max_instances, 1);
  EXPECT_EQ(w.liveliness().kind, fdds::AUTOMATIC_LIVELINESS_QOS);
  EXPECT_EQ(w.liveliness().lease_duration, Duration_t(1, 0));
  EXPECT_EQ(w.data_sharing().kind(), fdds::DataSharingKind::OFF);
  EXPECT_EQ(w.endpoint().history_memory_policy,
            eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE);

  const fdds::DataReaderQos r = reader_qos(QosProfile::kResults);
  EXPECT_EQ(r.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(r.history().kind, fdds::KEEP_ALL_HISTORY_QOS);
  EXPECT_EQ(r.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(r.resource_limits().max_samples, 256);
  EXPECT_EQ(r.data_sharing().kind(), fdds::DataSharingKind::OFF);
}

TEST(QosProfiles, EveryProfileIsReliableAndBounded) {
  for (QosProfile p : {QosProfile::kRequests, QosProfile::kResults, QosProfile::kLargeSamples,
                       QosProfile::kStatus, QosProfile::kHeartbeat}) {
    SCOPED_TRACE(qos_profile_name(p));
    const QosSettings s = qos_settings(p);
    EXPECT_TRUE(s.reliable);
    EXPECT_GT(s.max_samples, 0);
    EXPECT_LE(s.max_samples, 256);
    if (!s.keep_all) {
      EXPECT_LE(s.history_depth, s.max_samples);
    }
    const fdds::DataWriterQos w = writer_qos(p);
    EXPECT_EQ(w.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
    EXPECT_EQ(w.resource_limits().max_samples, s.max_samples);
    const fdds::DataReaderQos r = reader_qos(p);
    EXPECT_EQ(r.history().kind, w.history().kind);
    EXPECT_EQ(r.durability().kind, w.durability().kind);
  }
  EXPECT_EQ(writer_qos(QosProfile::kRequests).durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(writer_qos(QosProfile::kLargeSamples).history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(writer_qos(QosProfile::kLargeSamples).history().depth, 2);
  EXPECT_STREQ(qos_profile_name(QosProfile::kLargeSamples), "large_samples");
}

TEST(QosProfiles, HeartbeatOffersAndRequestsA250MsDeadlineOnlyThere) {
  const fdds::DataWriterQos w = writer_qos(QosProfile::kHeartbeat);
  const fdds::DataReaderQos r = reader_qos(QosProfile::kHeartbeat);
  EXPECT_EQ(w.deadline().period, Duration_t(0, 250000000u));
  EXPECT_EQ(r.deadline().period, Duration_t(0, 250000000u));
  EXPECT_EQ(w.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(w.history().depth, 1);
  EXPECT_EQ(w.durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_LT(kHeartbeatPeriod, kHeartbeatDeadline);
  EXPECT_STREQ(qos_profile_name(QosProfile::kHeartbeat), "heartbeat");
  // The other profiles keep Fast DDS's infinite deadline (they match any writer).
  EXPECT_EQ(writer_qos(QosProfile::kResults).deadline().period, fdds::DATAWRITER_QOS_DEFAULT.deadline().period);
  EXPECT_EQ(reader_qos(QosProfile::kStatus).deadline().period, fdds::DATAREADER_QOS_DEFAULT.deadline().period);
}

TEST(QosProfiles, SharedMemorySegmentIs16MiB) {
  ParticipantOptions options;
  options.shared_memory = true;
  const fdds::DomainParticipantQos q = participant_qos(options);
  EXPECT_FALSE(q.transport().use_builtin_transports);
  ASSERT_EQ(q.transport().user_transports.size(), 2u);
  auto shm = std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(
      q.transport().user_transports[0]);
  ASSERT_NE(shm, nullptr);
  EXPECT_EQ(shm->segment_size(), 16u * 1024u * 1024u);
  EXPECT_NE(std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(
                q.transport().user_transports[1]),
            nullptr);
}

TEST(QosProfiles, LocalhostOnlyWhitelistsLoopbackAndNoSharedMemoryWhenOff) {
  ParticipantOptions options;
  options.localhost_only = true;
  options.shared_memory = false;
  const fdds::DomainParticipantQos q = participant_qos(options);
  EXPECT_FALSE(q.transport().use_builtin_transports);
  ASSERT_EQ(q.transport().user_transports.size(), 1u);
  auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(
      q.transport().user_transports[0]);
  ASSERT_NE(udp, nullptr);
  ASSERT_EQ(udp->interfaceWhiteList.size(), 1u);
  EXPECT_EQ(udp->interfaceWhiteList[0], "127.0.0.1");
}

TEST(QosProfiles, ParticipantLeaseDefaultsToThreeSecondsAndIsValidated) {
  ParticipantOptions options;
  const fdds::DomainParticipantQos q = participant_qos(options);
  EXPECT_EQ(q.wire_protocol().builtin.discovery_config.leaseDuration, Duration_t(3, 0));
  EXPECT_EQ(q.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod, Duration_t(1, 0));
  options.participant_announcement = std::chrono::milliseconds(5000);
  EXPECT_THROW(participant_qos(options), std::invalid_argument);
}

TEST(QosProfiles, TopicNamesCarryTheRos2Prefix) {
  EXPECT_STREQ(kTopicGraspResults, "rt/medial_grasp/grasp_results");
  EXPECT_STREQ(kTopicObjectRequest, "rt/medial_grasp/object_request");
  for (const char* t : {kTopicObjectRequest, kTopicSurfaceSamples, kTopicMedialAxis, kTopicSliceStructures,
                        kTopicGraspCandidates, kTopicGraspResults, kTopicPlannerStatus, kTopicHandSpec}) {
    EXPECT_EQ(std::string(t).rfind("rt/medial_grasp/", 0), 0u) << t;
  }
}

TEST(QosProfiles, LoadProfilesSucceedsAndRejectsMissingFile) {
  EXPECT_TRUE(load_profiles().ok());
  const Status missing = load_profiles("/nonexistent/medial_grasp_profiles.xml");
  EXPECT_EQ(missing.code(), StatusCode::kInvalidInput);
}

}  // namespace
}  // namespace medial_grasp::dds
