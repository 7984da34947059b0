#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <utility>

#include "medial_grasp/interfaces/dds_endpoint.hpp"

namespace medial_grasp::dds {

/// RAII subscriber of one generated message type on one topic (see TypedPublisher for
/// `PubSubType`). Either poll with take()/take_next(), or pass a callback that receives every
/// sample on a Fast DDS thread (then do not also poll).
template <class PubSubType>
class TypedSubscriber {
 public:
  /// The message class.
  using Message = typename PubSubType::type;
  /// Called on a Fast DDS thread with each valid sample; must not throw.
  using Callback = std::function<void(const Message&)>;

  /// Called on a Fast DDS thread each time the profile's DEADLINE passes without a sample (see
  /// RawReader); receives the total count of misses; must not throw.
  using DeadlineCallback = std::function<void(int total_missed)>;

  /// Creates the reader; throws like RawReader.
  TypedSubscriber(Participant& participant, const std::string& topic_name, QosProfile profile,
                  Callback callback = {}, DeadlineCallback on_deadline_missed = {})
      : callback_(std::move(callback)),
        reader_(participant, topic_name, new PubSubType(), profile,
                callback_ ? std::function<void()>([this] { drain(); }) : std::function<void()>(),
                std::move(on_deadline_missed)) {}

  /// Takes the next sample: kOk, kTimeout (none available) or kInvalidInput (a corrupt sample was
  /// dropped; call again for the next one).
  Status take(Message* sample) { return reader_.take(sample); }
  /// Waits up to `timeout` for a sample and takes it (kTimeout when none arrived).
  Status take_next(Message* sample, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      Status status = reader_.take(sample);
      if (status.code() != StatusCode::kTimeout) return status;
      const auto now = std::chrono::steady_clock::now();
      if (now >= deadline) return status;
      reader_.wait_for_data(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now) +
                            std::chrono::milliseconds(1));
    }
  }
  /// Waits until an unread sample is available; false on timeout.
  bool wait_for_data(std::chrono::milliseconds timeout) { return reader_.wait_for_data(timeout); }
  /// Number of matched publishers.
  int matched() const { return reader_.matched(); }
  /// Waits until at least `publishers` are matched; false on timeout.
  bool wait_for_match(std::chrono::milliseconds timeout, int publishers = 1) const {
    return reader_.wait_for_match(timeout, publishers);
  }
  /// The DDS topic name.
  const std::string& topic_name() const { return reader_.topic_name(); }

 private:
  void drain() {
    Message sample;
    for (;;) {
      Status status = reader_.take(&sample);
      if (status.code() == StatusCode::kTimeout) return;
      if (status.ok()) callback_(sample);
    }
  }

  Callback callback_;
  RawReader reader_;
};

}  // namespace medial_grasp::dds
