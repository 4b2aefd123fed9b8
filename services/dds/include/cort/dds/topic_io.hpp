#pragma once
// Typed, RAII DDS endpoints: Writer<T, PubSubType> and Reader<T, PubSubType>, where T is a
// generated message (cort::msg::DetectionFrame) and PubSubType its generated type support
// (cort::msg::DetectionFramePubSubType).
//
// Each endpoint owns its own Publisher/Subscriber and DataWriter/DataReader; the topic belongs to
// the Participant (see participant.hpp). Destroy endpoints before their Participant.
//
// QoS: the XML profiles' (qos.hpp writerQos/readerQos) with the topic's EndpointQos on top.
// Incompatible QoS (a remote endpoint of the topic that cannot match this one): the first is
// reported through the Participant (one line naming topic, side and policy), every one is
// counted (incompatibleQos()).
// Refused samples (a Reader's: they did not deserialize or did not fit their type,
// guarded_type.hpp): every one is counted (refused()), the 1st, 2nd, 4th... reported through the
// Participant (sample_refusal.hpp).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <iterator>
#include <mutex>
#include <optional>
#include <utility>
#include <stdexcept>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "cort/dds/blocking_queue.hpp"
#include "cort/dds/guarded_type.hpp"
#include "cort/dds/incompatible_qos.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/sample_refusal.hpp"

namespace cort::dds {

namespace detail {

// Counts matched remote endpoints and lets a thread wait for a number of them. Matching takes
// 30-180 ms alone and about 1 s when many participants start together, so writing before it
// completes loses samples even on a RELIABLE topic (VOLATILE durability).
class MatchCounter {
 public:
  void update(int current) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      matched_ = current;
    }
    changed_.notify_all();
  }
  template <class Rep, class Period>
  bool waitFor(int count, std::chrono::duration<Rep, Period> timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return matched_ >= count; });
  }
  int matched() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return matched_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  int matched_ = 0;
};

inline eprosima::fastrtps::Duration_t toDuration(std::chrono::nanoseconds timeout) {
  const auto ns = timeout.count() < 0 ? 0 : timeout.count();
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ns / 1000000000),
                                            static_cast<std::uint32_t>(ns % 1000000000));
}

}  // namespace detail

template <class T, class PubSubType>
class Writer {
 public:
  // Throws std::runtime_error if an entity cannot be created (e.g. inconsistent QoS).
  Writer(Participant& participant, const std::string& topic_name, const EndpointQos& qos)
      : participant_(participant), topic_name_(topic_name), max_streams_(qos.max_streams), listener_(*this) {
    namespace fdds = eprosima::fastdds::dds;
    fdds::Topic& topic = participant_.topic<PubSubType>(topic_name_);
    publisher_ = participant_.get().create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    if (publisher_ == nullptr) throw std::runtime_error("cannot create publisher for " + topic_name_);
    writer_ = publisher_->create_datawriter(&topic, writerQos(*publisher_, topic_name_, qos), &listener_);
    if (writer_ == nullptr) {
      participant_.get().delete_publisher(publisher_);
      throw std::runtime_error("cannot create writer for " + topic_name_ +
                               (participant_.securityProfile().empty()
                                    ? std::string(" (inconsistent QoS?)")
                                    : " (inconsistent QoS, or the permissions of " + participant_.securityProfile() +
                                          " do not let it publish this topic?)"));
    }
  }

  ~Writer() {
    // Empty the history first. Fast DDS 2.9.1 deletes a writer's samples one by one outside the
    // writer's lock, and a periodic heartbeat that fires in between (the writer heartbeats while
    // a matched reader has not acknowledged everything: a killed process's reader stays matched
    // until its lease expires) walks the half-released history and never returns, holding the
    // lock the deletion then waits for (fixed in Fast DDS 2.10.3, eProsima/Fast-DDS#4076).
    // clear_history removes them under the lock; what it drops, deleting the writer would drop.
    std::size_t removed = 0;
    (void)writer_->clear_history(&removed);
    // The writer first: the listener must not be called once it is gone.
    publisher_->delete_datawriter(writer_);
    participant_.get().delete_publisher(publisher_);
  }

  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // False when Fast DDS refuses the sample: the writer holds its limit of streams (a new stream's
  // instance cannot be registered), or a RELIABLE history stays full past max_blocking_time.
  // failureOf() says which.
  bool write(const T& sample) {
    if (has_ended_.load(std::memory_order_acquire)) resume(sample);
    // The C API takes void*; it does not modify the sample.
    return writer_->write(const_cast<T*>(&sample));
  }

  // The stream (instance) `key` is keyed on has ended (only its key fields matter): it is
  // unregistered once the readers have acknowledged everything written so far, by a later
  // write() or unregisterAcknowledged(). A writer holds maxStreams() instances at once and never
  // drops one by itself, so a writer whose streams come and go must unregister them; the writer
  // then forgets the instance, and a reader frees it (qos.hpp, kDefaultMaxStreams).
  // Why not at once: unregistered right after its last samples, instances stayed registered
  // for good (TrackerRuns.ManyStreamsComeAndGo failed at the 78th stream). As we read Fast DDS
  // 2.9.1, it removes an unregistered instance's samples from inside its loop over the samples
  // just acknowledged (StatefulWriter::check_acked_status), which then misses notifications
  // when the instance still had samples there.
  // Once everything is acknowledged the VOLATILE history is empty, and the unregistration is its
  // instance's only sample. Writing the instance again cancels it.
  void unregisterWhenAcknowledged(const T& key) {
    std::lock_guard<std::mutex> lock(ended_mutex_);
    ended_.emplace_back(instanceOf(key), key);
    if (ended_.size() > static_cast<std::size_t>(max_streams_)) ended_.pop_front();  // could not all be registered
    has_ended_.store(true, std::memory_order_release);
    unregisterAcknowledgedLocked();
  }
  // Unregisters the ended instances if everything written is acknowledged (see above).
  void unregisterAcknowledged() {
    std::lock_guard<std::mutex> lock(ended_mutex_);
    unregisterAcknowledgedLocked();
  }

  // True once at least `count` readers are matched.
  template <class Rep, class Period>
  bool waitForReaders(int count, std::chrono::duration<Rep, Period> timeout) {
    return listener_.matches.waitFor(count, timeout);
  }


  // RELIABLE only: true once every matched reader acknowledged every sample. Call before exit,
  // or the last samples may never arrive.
  template <class Rep, class Period>
  bool waitForAcknowledgments(std::chrono::duration<Rep, Period> timeout) {
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout);
    return writer_->wait_for_acknowledgments(detail::toDuration(ns)) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

  // Why write(sample) failed. Only on failure: it computes the sample's instance handle.
  enum class Failure { StreamLimit, HistoryFull };
  Failure failureOf(const T& sample) const {
    // Fast DDS 2.9.1 returns the same code for both: an instance the history does not hold could
    // not be registered (its max_instances), one it holds had no room for the sample.
    T holder;
    return writer_->get_key_value(&holder, instanceOf(sample)) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK
               ? Failure::HistoryFull
               : Failure::StreamLimit;
  }
  // failureOf() in words, for an error line: "<topic>: stream '<s>' ...".
  std::string describeFailure(const T& sample, const std::string& stream) const {
    if (failureOf(sample) == Failure::StreamLimit)
      return topic_name_ + ": cannot register stream '" + stream + "': this writer holds its limit of " +
             std::to_string(max_streams_) +
             " streams at once (--max-streams; ended streams are released once their readers acknowledge them)";
    return topic_name_ + ": stream '" + stream +
           "': the history stayed full past max_blocking_time (a reader is a whole history behind)";
  }
  // Instances this writer may hold at once (EndpointQos::max_streams).
  std::int32_t maxStreams() const { return max_streams_; }

  int matchedReaders() const { return listener_.matches.matched(); }
  // Remote readers of this topic found incompatible with this writer so far (the first was
  // reported through the Participant).
  std::uint64_t incompatibleQos() const { return listener_.incompatible.count(); }
  const std::string& topicName() const { return topic_name_; }
  eprosima::fastdds::dds::DataWriter& get() const { return *writer_; }

 private:
  // A write of an ended instance takes it back; the others may be unregistered by now.
  void resume(const T& sample) {
    const auto handle = instanceOf(sample);
    std::lock_guard<std::mutex> lock(ended_mutex_);
    for (auto it = ended_.begin(); it != ended_.end();)
      it = it->first == handle ? ended_.erase(it) : std::next(it);
    unregisterAcknowledgedLocked();
  }
  // The instance `sample` is keyed on (DataWriter::lookup_instance is not implemented in 2.9.1).
  static eprosima::fastrtps::rtps::InstanceHandle_t instanceOf(const T& sample) {
    PubSubType type;
    eprosima::fastrtps::rtps::InstanceHandle_t handle;
    type.getKey(const_cast<T*>(&sample), &handle, false);
    return handle;
  }
  void unregisterAcknowledgedLocked() {
    using eprosima::fastrtps::types::ReturnCode_t;
    // Not the per-instance wait_for_acknowledgments: in 2.9.1 it reads the last sample of an
    // instance whose samples are all gone (acknowledged, VOLATILE) from an empty vector.
    if (ended_.empty() || writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 0)) != ReturnCode_t::RETCODE_OK)
      return;
    for (auto& [handle, key] : ended_) (void)writer_->unregister_instance(&key, handle);
    ended_.clear();
    has_ended_.store(false, std::memory_order_release);
  }

  struct Listener : eprosima::fastdds::dds::DataWriterListener {
    explicit Listener(Writer& owner) : owner(owner) {}
    void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                                const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
      matches.update(status.current_count);
    }
    void on_offered_incompatible_qos(eprosima::fastdds::dds::DataWriter*,
                                     const eprosima::fastdds::dds::OfferedIncompatibleQosStatus& status) override {
      if (auto report = incompatible.update(status, owner.topic_name_, EndpointSide::Writer))
        owner.participant_.reportIncompatibleQos(*report);
    }
    Writer& owner;
    detail::MatchCounter matches;
    detail::IncompatibleQosCounter incompatible;
  };

  Participant& participant_;
  std::string topic_name_;
  std::int32_t max_streams_;
  Listener listener_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  mutable std::mutex ended_mutex_;
  std::deque<std::pair<eprosima::fastrtps::rtps::InstanceHandle_t, T>> ended_;  // to unregister
  std::atomic<bool> has_ended_{false};
};

// Which DataWriter a sample came from (its publication handle: the writer's GUID). A restarted
// process is a new writer.
using WriterId = eprosima::fastrtps::rtps::InstanceHandle_t;

// A sample, the writer that wrote it and when it was taken from DDS (Reader::takeReceived).
// `taken` is the moment the listener moved it out of the DDS history (on the Fast DDS receive
// thread, or in take() for a back-pressure backlog): now - taken is the hand-off to the consumer.
template <class T>
struct Received {
  T sample;
  WriterId writer;
  std::chrono::steady_clock::time_point taken;
};

template <class T, class PubSubType>
class Reader {
 public:
  // `capacity`: samples buffered between DDS and take().
  //
  // Back-pressure: with a RELIABLE, KEEP_ALL reader QoS (cort/detections and cort/embeddings,
  // see qos.hpp) a full queue is never overrun. Samples stay in the DDS reader history, which then
  // fills and stops acknowledging, so a writer that waits for acknowledgments (cort-replay
  // --max-speed) slows down to the consumer's pace and nothing is lost. take() moves them into
  // the queue as it empties. With any other QoS the oldest queued sample is dropped and counted
  // (dropped()): a real-time consumer that fell behind should see the newest frames.
  Reader(Participant& participant, const std::string& topic_name, const EndpointQos& qos,
         std::size_t capacity = 256)
      : participant_(participant),
        topic_name_(topic_name),
        back_pressure_(qos.readerBackPressure()),
        max_instances_(qos.readerInstances()),
        listener_(*this, capacity) {
    namespace fdds = eprosima::fastdds::dds;
    fdds::Topic& topic = participant_.topic<PubSubType>(topic_name_);
    subscriber_ = participant_.get().create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (subscriber_ == nullptr) throw std::runtime_error("cannot create subscriber for " + topic_name_);
    reader_ = subscriber_->create_datareader(&topic, readerQos(*subscriber_, topic_name_, qos), &listener_);
    if (reader_ == nullptr) {
      participant_.get().delete_subscriber(subscriber_);
      throw std::runtime_error("cannot create reader for " + topic_name_ +
                               (participant_.securityProfile().empty()
                                    ? std::string(" (inconsistent QoS?)")
                                    : " (inconsistent QoS, or the permissions of " + participant_.securityProfile() +
                                          " do not let it subscribe this topic?)"));
    }
  }

  ~Reader() {
    listener_.queue.close();
    subscriber_->delete_datareader(reader_);
    participant_.get().delete_subscriber(subscriber_);
  }

  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // The oldest received sample, or nothing after `timeout`.
  template <class Rep, class Period>
  std::optional<T> take(std::chrono::duration<Rep, Period> timeout) {
    auto received = takeReceived(timeout);
    if (!received) return std::nullopt;
    return std::optional<T>(std::move(received->sample));
  }
  // The same with the writer it came from.
  template <class Rep, class Period>
  std::optional<Received<T>> takeReceived(std::chrono::duration<Rep, Period> timeout) {
    // Samples left in the DDS history while the queue was full raise no new on_data_available:
    // refill once the queue is half empty. Only then: an empty poll costs no DDS call.
    if (backlog_.load() && listener_.queue.size() < listener_.queue.capacity() / 2) pull(*reader_);
    return listener_.queue.pop(timeout);
  }

  template <class Rep, class Period>
  bool waitForWriters(int count, std::chrono::duration<Rep, Period> timeout) {
    return listener_.matches.waitFor(count, timeout);
  }

  int matchedWriters() const { return listener_.matches.matched(); }
  std::uint64_t dropped() const { return listener_.queue.dropped(); }
  // Samples DDS reported lost before this reader got them (Fast DDS's on_sample_lost): a KEEP_LAST
  // writer that replaced samples this reader had not acknowledged, or gaps on BEST_EFFORT.
  std::uint64_t lost() const { return listener_.lost.load(); }
  // Samples of new streams Fast DDS dropped because this reader's instance table was full
  // (REJECTED_BY_INSTANCES_LIMIT: never received again, and acknowledged to their writer as if
  // delivered; qos.hpp, kDefaultMaxStreams). Other rejections are back-pressure: re-sent later.
  std::uint64_t rejectedByInstanceLimit() const { return listener_.rejected_instances.load(); }
  // Instances this reader's DDS table holds at most.
  std::int32_t maxInstances() const { return max_instances_; }
  // Remote writers of this topic found incompatible with this reader so far (the first was
  // reported through the Participant); such a writer's samples never arrive.
  std::uint64_t incompatibleQos() const { return listener_.incompatible.count(); }
  // Samples refused because they did not deserialize or did not fit their type (an over-long
  // key, a bad boolean, a truncated payload: guarded_type.hpp). Fast DDS dropped them; the
  // 1st, 2nd, 4th... were reported through the Participant.
  std::uint64_t refused() const { return refusals_.count(); }
  bool backPressure() const { return back_pressure_; }
  // How take() waits (blocking_queue.hpp): Block (default) or Spin. Set before taking.
  void setWaitMode(WaitMode mode) { listener_.queue.setWaitMode(mode); }
  const std::string& topicName() const { return topic_name_; }
  eprosima::fastdds::dds::DataReader& get() const { return *reader_; }

 private:
  // Moves samples from the DDS history into the queue: all of them, or with back-pressure only
  // while the queue has room (then `backlog_` says some may be left). Called by the listener (a Fast DDS thread) and by take(). One
  // caller drains at a time, so samples enter the queue in the order DDS delivers them; the
  // other never blocks on it (a Fast DDS thread must not wait for us while we wait inside
  // take_next_sample for a DDS lock): it raises `pending_` and the one draining goes round again.
  void pull(eprosima::fastdds::dds::DataReader& reader) {
    // GuardedType reports what it refuses during these takes here (and nothing else on this
    // thread: Fast DDS's own key computation happens before or after).
    detail::RefusalSink refused;
    detail::RefusalSink* const outer = std::exchange(detail::refusal_sink, &refused);
    pending_.store(true);
    while (pending_.load() && pull_mutex_.try_lock()) {
      pending_.store(false);
      eprosima::fastdds::dds::SampleInfo info;
      T sample;
      bool full = false;
      while (!(full = back_pressure_ && listener_.queue.size() >= listener_.queue.capacity()) &&
             reader.take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        // valid_data false: dispose/unregister
        if (info.valid_data) listener_.queue.push(Received<T>{std::move(sample), info.publication_handle, std::chrono::steady_clock::now()});
        sample = T();
      }
      backlog_.store(full);  // stopped for room, not for lack of samples: take() comes back
      pull_mutex_.unlock();
    }
    detail::refusal_sink = outer;
    if (auto report = refusals_.add(refused.count, std::move(refused.reason), topic_name_))
      participant_.reportSampleRefusal(*report);
  }

  // Runs on a Fast DDS thread: it only moves samples into the queue, so a slow consumer never
  // delays reception (and never holds DDS locks while tracking).
  struct Listener : eprosima::fastdds::dds::DataReaderListener {
    Listener(Reader& owner, std::size_t capacity) : owner(owner), queue(capacity) {}
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override { owner.pull(*reader); }
    void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                                 const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
      matches.update(status.current_count);
    }
    void on_sample_lost(eprosima::fastdds::dds::DataReader*,
                        const eprosima::fastdds::dds::SampleLostStatus& status) override {
      if (status.total_count_change > 0) lost += static_cast<std::uint64_t>(status.total_count_change);
    }
    void on_sample_rejected(eprosima::fastdds::dds::DataReader*,
                            const eprosima::fastdds::dds::SampleRejectedStatus& status) override {
      // Called once per rejected sample, with that sample's reason.
      if (status.last_reason == eprosima::fastdds::dds::REJECTED_BY_INSTANCES_LIMIT) ++rejected_instances;
    }
    void on_requested_incompatible_qos(eprosima::fastdds::dds::DataReader*,
                                       const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& status) override {
      if (auto report = incompatible.update(status, owner.topic_name_, EndpointSide::Reader))
        owner.participant_.reportIncompatibleQos(*report);
    }
    Reader& owner;
    std::atomic<std::uint64_t> lost{0};
    std::atomic<std::uint64_t> rejected_instances{0};
    detail::IncompatibleQosCounter incompatible;
    BlockingQueue<Received<T>> queue;
    detail::MatchCounter matches;
  };

  Participant& participant_;
  std::string topic_name_;
  bool back_pressure_ = false;
  std::int32_t max_instances_ = 0;
  std::mutex pull_mutex_;
  std::atomic<bool> pending_{false};
  std::atomic<bool> backlog_{false};  // back-pressure held samples in the DDS history
  detail::SampleRefusalCounter refusals_;
  Listener listener_;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace cort::dds
