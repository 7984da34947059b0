#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "medial_grasp/interfaces/participant.hpp"
#include "medial_grasp/interfaces/qos.hpp"
#include "medial_grasp/interfaces/status.hpp"

namespace eprosima::fastdds::dds {
class TopicDataType;
}  // namespace eprosima::fastdds::dds

namespace medial_grasp::dds {

/// Untyped RAII data writer (its own DDS Publisher, a listener on the writer itself). Use
/// TypedPublisher; this class keeps Fast DDS headers out of the typed templates.
class RawWriter {
 public:
  /// Creates a writer on `topic_name` with `profile`; takes ownership of `type` (a generated
  /// XPubSubType). Throws std::invalid_argument for a null type, std::runtime_error when Fast DDS
  /// refuses an entity.
  RawWriter(Participant& participant, const std::string& topic_name,
            eprosima::fastdds::dds::TopicDataType* type, QosProfile profile);
  /// Deletes the writer and its publisher.
  ~RawWriter();
  RawWriter(const RawWriter&) = delete;
  RawWriter& operator=(const RawWriter&) = delete;

  /// Writes one sample of the writer's type. kInternal when Fast DDS refuses (e.g. history full
  /// past max_blocking_time, or a sample larger than the transport accepts).
  Status write(const void* sample);
  /// Number of matched readers.
  int matched() const;
  /// Waits until at least `readers` readers are matched; false on timeout.
  bool wait_for_match(std::chrono::milliseconds timeout, int readers = 1) const;
  /// Waits until every matched reliable reader acknowledged every sample; kTimeout otherwise.
  Status wait_for_acknowledgments(std::chrono::milliseconds timeout);
  /// The DDS topic name.
  const std::string& topic_name() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Untyped RAII data reader (its own DDS Subscriber, a listener on the reader itself). Use
/// TypedSubscriber.
class RawReader {
 public:
  /// Creates a reader on `topic_name` with `profile`; takes ownership of `type`. `on_data` (may be
  /// empty) runs on a Fast DDS thread whenever samples arrive. `on_deadline_missed` (may be empty)
  /// runs on a Fast DDS thread each time the profile's DEADLINE passes without a sample, with the
  /// total count of misses so far; the listener is on the reader itself (Debian's Fast DDS 2.9.1
  /// crashes when only the participant has one). Throws like RawWriter.
  RawReader(Participant& participant, const std::string& topic_name,
            eprosima::fastdds::dds::TopicDataType* type, QosProfile profile,
            std::function<void()> on_data = {}, std::function<void(int total_missed)> on_deadline_missed = {});
  /// Detaches the listener, deletes the reader and its subscriber.
  ~RawReader();
  RawReader(const RawReader&) = delete;
  RawReader& operator=(const RawReader&) = delete;

  /// Takes the next valid sample into `sample` (an object of the reader's type). kOk when one was
  /// taken; kTimeout when none is available; kInvalidInput when a received sample fails to
  /// deserialise (it is dropped).
  Status take(void* sample);
  /// Waits until an unread sample is available; false on timeout.
  bool wait_for_data(std::chrono::milliseconds timeout);
  /// Number of matched writers.
  int matched() const;
  /// Waits until at least `writers` writers are matched; false on timeout.
  bool wait_for_match(std::chrono::milliseconds timeout, int writers = 1) const;
  /// The DDS topic name.
  const std::string& topic_name() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace medial_grasp::dds
