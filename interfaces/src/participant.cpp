// Participant, RawWriter and RawReader: the only translation unit with the Fast DDS entity API.

#include "medial_grasp/interfaces/participant.hpp"

#include <condition_variable>
#include <map>
#include <mutex>
#include <new>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "medial_grasp/interfaces/dds_endpoint.hpp"
#include "medial_grasp/interfaces/dds_qos.hpp"

namespace medial_grasp::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

eprosima::fastrtps::Duration_t to_duration(std::chrono::milliseconds ms) {
  const auto count = ms.count() < 0 ? 0 : ms.count();
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(count / 1000),
                                        static_cast<std::uint32_t>((count % 1000) * 1000000));
}

/// Match counter shared by the writer and reader listeners.
class MatchCounter {
 public:
  void set(int count) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      count_ = count;
    }
    cv_.notify_all();
  }
  int get() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return count_;
  }
  bool wait_for(std::chrono::milliseconds timeout, int at_least) const {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return count_ >= at_least; });
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  int count_ = 0;
};

/// Listener attached to the writer itself (Debian's Fast DDS 2.9.1 crashes in
/// on_requested_deadline_missed when only the participant has one).
class WriterListener : public fdds::DataWriterListener {
 public:
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& info) override {
    matches.set(info.current_count);
  }
  MatchCounter matches;
};

class ReaderListener : public fdds::DataReaderListener {
 public:
  ReaderListener(std::function<void()> on_data, std::function<void(int)> on_deadline_missed)
      : on_data_(std::move(on_data)), on_deadline_missed_(std::move(on_deadline_missed)) {}
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& info) override {
    matches.set(info.current_count);
  }
  void on_data_available(fdds::DataReader*) override {
    std::lock_guard<std::mutex> lock(callback_mutex_);
    if (enabled_ && on_data_) on_data_();
  }
  void on_requested_deadline_missed(fdds::DataReader*, const fdds::RequestedDeadlineMissedStatus& status) override {
    std::lock_guard<std::mutex> lock(callback_mutex_);
    if (enabled_ && on_deadline_missed_) on_deadline_missed_(status.total_count);
  }
  /// Stops callbacks and waits for a running one to finish.
  void disable() {
    std::lock_guard<std::mutex> lock(callback_mutex_);
    enabled_ = false;
  }
  MatchCounter matches;

 private:
  std::mutex callback_mutex_;
  bool enabled_ = true;
  std::function<void()> on_data_;
  std::function<void(int)> on_deadline_missed_;
};

/// Collects the Fast DDS errors logged while a participant is being created, so that a rejected
/// DDS-Security configuration is reported with Fast DDS's reasons. Registered once; the default
/// console consumer keeps printing. Creations that overlap in time share the collected lines.
class ErrorCollector : public fdds::LogConsumer {
 public:
  /// The process-wide collector, registered with Fast DDS's Log on first use.
  static ErrorCollector& instance() {
    static ErrorCollector* collector = [] {
      auto owned = std::make_unique<ErrorCollector>();
      ErrorCollector* raw = owned.get();
      fdds::Log::RegisterConsumer(std::move(owned));
      return raw;
    }();
    return *collector;
  }
  void Consume(const fdds::Log::Entry& entry) override {
    if (entry.kind != fdds::Log::Kind::Error) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (active_ == 0 || lines_.size() >= 16) return;
    // Some security errors carry no text, only the failing function (e.g. validate_local_identity).
    std::string text = entry.message;
    if (text.empty() && entry.context.function != nullptr) text = std::string("failed in ") + entry.context.function;
    lines_.push_back(std::string(entry.context.category != nullptr ? entry.context.category : "") + ": " + text);
  }
  void start() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (active_++ == 0) lines_.clear();
  }
  /// Stops collecting (after flushing Fast DDS's log queue) and returns the lines, "; "-joined.
  std::string stop() {
    fdds::Log::Flush();
    std::lock_guard<std::mutex> lock(mutex_);
    --active_;
    std::string joined;
    for (const std::string& line : lines_) joined += (joined.empty() ? "" : "; ") + line;
    return joined;
  }

 private:
  std::mutex mutex_;
  int active_ = 0;
  std::vector<std::string> lines_;
};

}  // namespace

// ------------------------------------------------------------------------------------------------
struct Participant::Impl {
  ParticipantOptions options;
  SecurityCredentials security;
  fdds::DomainParticipant* participant = nullptr;
  std::mutex topics_mutex;
  std::map<std::string, fdds::Topic*> topics;
};

Participant::Participant(const ParticipantOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  if (impl_->options.domain_id < 0) impl_->options.domain_id = domain_id_from_environment(0);
  if (impl_->options.domain_id > kMaxDomainId) {
    throw std::invalid_argument("Participant: domain id " + std::to_string(impl_->options.domain_id) +
                                " out of range 0.." + std::to_string(kMaxDomainId));
  }
  fdds::DomainParticipantQos qos = participant_qos(impl_->options);
  Status status = resolve_security(impl_->options.security, &impl_->security);
  if (!status.ok()) throw std::runtime_error("Participant: refusing to start: " + status.message());
  for (const auto& [name, value] : security_properties(impl_->security)) {
    qos.properties().properties().emplace_back(name, value);
  }
  if (impl_->options.customize_qos) impl_->options.customize_qos(qos);
  status = load_profiles();
  if (!status.ok()) throw std::runtime_error("Participant: " + status.message());
  if (impl_->security.enforce) ErrorCollector::instance().start();
  impl_->participant = fdds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<fdds::DomainId_t>(impl_->options.domain_id), qos, nullptr, fdds::StatusMask::none());
  if (impl_->security.enforce) {
    const std::string reasons = ErrorCollector::instance().stop();
    if (impl_->participant == nullptr) {
      throw std::runtime_error(
          "Participant: refusing to start: Fast DDS rejected the DDS-Security credentials of enclave " +
          impl_->security.enclave + " in keystore " + impl_->security.keystore + " on domain " +
          std::to_string(impl_->options.domain_id) + " (" +
          (reasons.empty() ? std::string("no reason logged") : reasons) +
          "); check that cert.pem is signed by identity_ca.cert.pem and matches key.pem, that "
          "governance.p7s and permissions.p7s are signed by permissions_ca.cert.pem, and that "
          "permissions.xml grants the subject of cert.pem (scripts/keystore create repairs a keystore)");
    }
  }
  if (impl_->participant == nullptr) {
    throw std::runtime_error("Participant: Fast DDS could not create a participant on domain " +
                             std::to_string(impl_->options.domain_id));
  }
}

Participant::~Participant() {
  if (impl_->participant == nullptr) return;
  impl_->participant->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(impl_->participant);
}

int Participant::domain_id() const { return impl_->options.domain_id; }

const ParticipantOptions& Participant::options() const { return impl_->options; }

const SecurityCredentials& Participant::security() const { return impl_->security; }

fdds::DomainParticipant* Participant::native() const { return impl_->participant; }

fdds::Topic* Participant::topic(const std::string& topic_name, const fdds::TypeSupport& type) {
  std::lock_guard<std::mutex> lock(impl_->topics_mutex);
  auto it = impl_->topics.find(topic_name);
  if (it != impl_->topics.end()) {
    if (it->second->get_type_name() != type.get_type_name()) {
      throw std::runtime_error("Participant: topic " + topic_name + " already has type " +
                               it->second->get_type_name() + ", not " + type.get_type_name());
    }
    return it->second;
  }
  fdds::TypeSupport registered = impl_->participant->find_type(type.get_type_name());
  if (registered.empty()) {
    fdds::TypeSupport copy = type;
    if (copy.register_type(impl_->participant) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("Participant: cannot register type " + type.get_type_name());
    }
  }
  fdds::Topic* topic = impl_->participant->create_topic(topic_name, type.get_type_name(),
                                                        fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    throw std::runtime_error("Participant: cannot create topic " + topic_name + " of type " +
                             type.get_type_name());
  }
  impl_->topics.emplace(topic_name, topic);
  return topic;
}

// ------------------------------------------------------------------------------------------------
struct RawWriter::Impl {
  Participant* participant = nullptr;
  std::string topic_name;
  fdds::Publisher* publisher = nullptr;
  fdds::DataWriter* writer = nullptr;
  WriterListener listener;
};

RawWriter::RawWriter(Participant& participant, const std::string& topic_name,
                     fdds::TopicDataType* type, QosProfile profile)
    : impl_(std::make_unique<Impl>()) {
  if (type == nullptr) throw std::invalid_argument("RawWriter: null type for topic " + topic_name);
  fdds::TypeSupport support(type);
  impl_->participant = &participant;
  impl_->topic_name = topic_name;
  fdds::Topic* topic = participant.topic(topic_name, support);
  fdds::DomainParticipant* dp = participant.native();
  impl_->publisher = dp->create_publisher(fdds::PUBLISHER_QOS_DEFAULT, nullptr, fdds::StatusMask::none());
  if (impl_->publisher == nullptr) throw std::runtime_error("RawWriter: cannot create publisher for " + topic_name);
  impl_->writer = impl_->publisher->create_datawriter(topic, writer_qos(profile), &impl_->listener,
                                                      fdds::StatusMask::all());
  if (impl_->writer == nullptr) {
    dp->delete_publisher(impl_->publisher);
    throw std::runtime_error("RawWriter: cannot create data writer on " + topic_name + " (profile " +
                             qos_profile_name(profile) + ")");
  }
}

RawWriter::~RawWriter() {
  impl_->writer->set_listener(nullptr);
  impl_->publisher->delete_datawriter(impl_->writer);
  impl_->participant->native()->delete_publisher(impl_->publisher);
}

Status RawWriter::write(const void* sample) {
  if (sample == nullptr) throw std::invalid_argument("RawWriter::write: null sample on " + impl_->topic_name);
  try {
    // DataWriter::write takes void* but only serialises the sample.
    if (!impl_->writer->write(const_cast<void*>(sample))) {
      return Status(StatusCode::kInternal, "Fast DDS refused a sample on " + impl_->topic_name +
                                               " (history full or sample too large)");
    }
  } catch (const eprosima::fastcdr::exception::Exception& e) {
    return Status(StatusCode::kInternal, "serialising a sample on " + impl_->topic_name + ": " + e.what());
  }
  return Status();
}

int RawWriter::matched() const { return impl_->listener.matches.get(); }

bool RawWriter::wait_for_match(std::chrono::milliseconds timeout, int readers) const {
  return impl_->listener.matches.wait_for(timeout, readers);
}

Status RawWriter::wait_for_acknowledgments(std::chrono::milliseconds timeout) {
  if (impl_->writer->wait_for_acknowledgments(to_duration(timeout)) != ReturnCode_t::RETCODE_OK) {
    return Status(StatusCode::kTimeout, "samples on " + impl_->topic_name + " not acknowledged within " +
                                            std::to_string(timeout.count()) + " ms");
  }
  return Status();
}

const std::string& RawWriter::topic_name() const { return impl_->topic_name; }

// ------------------------------------------------------------------------------------------------
struct RawReader::Impl {
  Impl(std::function<void()> on_data, std::function<void(int)> on_deadline_missed)
      : listener(std::move(on_data), std::move(on_deadline_missed)) {}
  Participant* participant = nullptr;
  std::string topic_name;
  fdds::Subscriber* subscriber = nullptr;
  fdds::DataReader* reader = nullptr;
  ReaderListener listener;
};

RawReader::RawReader(Participant& participant, const std::string& topic_name,
                     fdds::TopicDataType* type, QosProfile profile, std::function<void()> on_data,
                     std::function<void(int)> on_deadline_missed)
    : impl_(std::make_unique<Impl>(std::move(on_data), std::move(on_deadline_missed))) {
  if (type == nullptr) throw std::invalid_argument("RawReader: null type for topic " + topic_name);
  fdds::TypeSupport support(type);
  impl_->participant = &participant;
  impl_->topic_name = topic_name;
  fdds::Topic* topic = participant.topic(topic_name, support);
  fdds::DomainParticipant* dp = participant.native();
  impl_->subscriber = dp->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT, nullptr, fdds::StatusMask::none());
  if (impl_->subscriber == nullptr) throw std::runtime_error("RawReader: cannot create subscriber for " + topic_name);
  impl_->reader = impl_->subscriber->create_datareader(topic, reader_qos(profile), &impl_->listener,
                                                       fdds::StatusMask::all());
  if (impl_->reader == nullptr) {
    dp->delete_subscriber(impl_->subscriber);
    throw std::runtime_error("RawReader: cannot create data reader on " + topic_name + " (profile " +
                             qos_profile_name(profile) + ")");
  }
}

RawReader::~RawReader() {
  impl_->listener.disable();
  impl_->reader->set_listener(nullptr);
  impl_->subscriber->delete_datareader(impl_->reader);
  impl_->participant->native()->delete_subscriber(impl_->subscriber);
}

Status RawReader::take(void* sample) {
  if (sample == nullptr) throw std::invalid_argument("RawReader::take: null sample on " + impl_->topic_name);
  try {
    fdds::SampleInfo info;
    for (;;) {
      const ReturnCode_t rc = impl_->reader->take_next_sample(sample, &info);
      if (rc == ReturnCode_t::RETCODE_NO_DATA) {
        return Status(StatusCode::kTimeout, "no sample available on " + impl_->topic_name);
      }
      if (rc != ReturnCode_t::RETCODE_OK) {
        return Status(StatusCode::kInvalidInput, "a sample on " + impl_->topic_name +
                                                     " could not be taken (code " +
                                                     std::to_string(rc()) + ")");
      }
      if (info.valid_data) return Status();
    }
  } catch (const eprosima::fastcdr::exception::Exception& e) {
    return Status(StatusCode::kInvalidInput, "corrupt sample on " + impl_->topic_name + ": " + e.what());
  } catch (const std::bad_alloc&) {
    return Status(StatusCode::kInvalidInput, "corrupt sample on " + impl_->topic_name + ": too large");
  } catch (const std::length_error& e) {
    return Status(StatusCode::kInvalidInput, "corrupt sample on " + impl_->topic_name + ": " + e.what());
  }
}

bool RawReader::wait_for_data(std::chrono::milliseconds timeout) {
  return impl_->reader->wait_for_unread_message(to_duration(timeout));
}

int RawReader::matched() const { return impl_->listener.matches.get(); }

bool RawReader::wait_for_match(std::chrono::milliseconds timeout, int writers) const {
  return impl_->listener.matches.wait_for(timeout, writers);
}

const std::string& RawReader::topic_name() const { return impl_->topic_name; }

}  // namespace medial_grasp::dds
