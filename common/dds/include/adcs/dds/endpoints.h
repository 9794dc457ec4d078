#pragma once
/// @file
/// Typed writer and reader with small counting listeners (matches, deadline misses — of the
/// followed satellite only, when the reader follows one, or per satellite for a reader of
/// satellites 1..N — liveliness, writer changes). The
/// reader's listener thread takes each sample and hands it to a callback that validates it and
/// writes it into a LatestSlot; it never blocks the RT loop.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "adcs/dds/participant.h"
#include "adcs/rt/clock.h"

namespace adcs::dds {

/// A DDS duration in nanoseconds (not for an infinite one).
inline std::int64_t DurationNs(const eprosima::fastrtps::Duration_t& d) noexcept {
  return static_cast<std::int64_t>(d.seconds) * rt::kNsPerSecond + d.nanosec;
}

/// Satellites first..first + count - 1 on one reader (the monitor of a constellation:
/// 1..count; a process of several satellites: its own).
struct SatelliteRange {
  std::uint32_t count{0};
  std::uint32_t first{1};
};

/// The instance handle Fast DDS gives the samples of one satellite on a topic keyed by
/// satellite_id alone: their key hash, the key itself (`md5` false) or, on a topic whose data
/// DDS Security protects, its MD5 (Fast DDS then forces it, so as not to show the key).
template <typename PubSubT>
fdds::InstanceHandle_t SatelliteInstance(std::uint32_t satellite_id, bool md5) {
  typename PubSubT::type sample;
  sample.satellite_id(satellite_id);
  PubSubT type;
  fdds::InstanceHandle_t handle;
  type.getKey(&sample, &handle, md5);
  return handle;
}

/// A writer of the generated type PubSubT::type.
template <typename PubSubT>
class Writer {
 public:
  using Sample = typename PubSubT::type;

  /// @param ownership_strength  the writer's strength on an EXCLUSIVE topic, when not the
  ///                             profile's (the standby controller's is lower).
  Writer(Participant& participant, const std::string& topic, const std::string& profile,
         std::optional<std::uint32_t> ownership_strength = std::nullopt)
      : participant_(participant),
        writer_(participant.CreateWriter(fdds::TypeSupport(new PubSubT()), topic, profile,
                                         &listener_, ownership_strength)) {}
  ~Writer() { participant_.DeleteWriter(writer_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Publishes one sample; false when Fast DDS refused it (counted).
  bool Write(Sample& sample) noexcept {
    if (writer_->write(&sample)) return true;
    failed_writes_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }

  int matched() const noexcept { return listener_.matched.load(std::memory_order_relaxed); }
  std::uint64_t offered_deadline_misses() const noexcept {
    return listener_.deadline_misses.load(std::memory_order_relaxed);
  }
  std::uint64_t failed_writes() const noexcept {
    return failed_writes_.load(std::memory_order_relaxed);
  }
  /// Polls until at least `count` readers matched or the timeout passes (setup only).
  bool WaitForMatch(int count, std::chrono::milliseconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (matched() < count) {
      if (std::chrono::steady_clock::now() > end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }
  /// The offered deadline from the profile [ns].
  std::int64_t deadline_ns() const {
    return DurationNs(writer_->get_qos().deadline().period);
  }

 private:
  struct Listener : fdds::DataWriterListener {
    void on_publication_matched(fdds::DataWriter*,
                                const fdds::PublicationMatchedStatus& info) override {
      matched.store(info.current_count, std::memory_order_relaxed);
    }
    void on_offered_deadline_missed(fdds::DataWriter*,
                                    const fdds::OfferedDeadlineMissedStatus&) override {
      deadline_misses.fetch_add(1, std::memory_order_relaxed);
    }
    std::atomic<int> matched{0};
    std::atomic<std::uint64_t> deadline_misses{0};
  };

  Participant& participant_;
  Listener listener_;
  fdds::DataWriter* writer_;
  std::atomic<std::uint64_t> failed_writes_{0};
};

/// A reader of PubSubT::type. on_sample runs on a Fast DDS listener thread for each valid
/// sample, with the local CLOCK_MONOTONIC receive time [ns].
template <typename PubSubT>
class Reader {
 public:
  using Sample = typename PubSubT::type;
  using OnSample =
      std::function<void(const Sample&, const fdds::SampleInfo&, std::int64_t rx_mono_ns)>;

  Reader(Participant& participant, const std::string& topic, const std::string& profile,
         OnSample on_sample)
      : participant_(participant), listener_(std::move(on_sample)) {
    reader_ = participant.CreateReader(fdds::TypeSupport(new PubSubT()), topic, profile,
                                       &listener_);
  }
  /// A reader that follows one satellite: Fast DDS reports a requested deadline miss for every
  /// instance the reader has seen, so a miss of another satellite's instance (a stranger that
  /// sent a few samples and went quiet) is counted apart, in foreign_misses(), never as a miss.
  Reader(Participant& participant, const std::string& topic, const std::string& profile,
         std::uint32_t followed_satellite, OnSample on_sample)
      : participant_(participant), listener_(std::move(on_sample)) {
    listener_.followed = SatelliteInstance<PubSubT>(followed_satellite, false);
    listener_.followed_protected = SatelliteInstance<PubSubT>(followed_satellite, true);
    listener_.follows_one = true;
    reader_ = participant.CreateReader(fdds::TypeSupport(new PubSubT()), topic, profile,
                                       &listener_);
  }
  /// A reader of the satellites of a SatelliteRange: each one's requested-deadline misses (with
  /// or without a writer matched) are counted apart, in satellite_deadline_misses(id), and
  /// also in deadline_misses()/unmatched_misses(); a miss of any other instance goes to
  /// foreign_misses(). Writer changes are not counted (every satellite has its own writer).
  Reader(Participant& participant, const std::string& topic, const std::string& profile,
         SatelliteRange satellites, OnSample on_sample)
      : participant_(participant), listener_(std::move(on_sample)) {
    listener_.satellite_count = satellites.count;
    listener_.first_satellite = satellites.first;
    listener_.satellites = std::make_unique<typename Listener::Satellite[]>(satellites.count);
    for (std::uint32_t i = 0; i < satellites.count; ++i) {
      listener_.satellites[i].plain = SatelliteInstance<PubSubT>(satellites.first + i, false);
      listener_.satellites[i].protected_ = SatelliteInstance<PubSubT>(satellites.first + i, true);
    }
    reader_ = participant.CreateReader(fdds::TypeSupport(new PubSubT()), topic, profile,
                                       &listener_);
  }
  ~Reader() { participant_.DeleteReader(reader_); }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  int matched() const noexcept { return listener_.matched.load(std::memory_order_relaxed); }
  /// Requested-deadline misses reported by Fast DDS while a writer was matched.
  std::uint64_t deadline_misses() const noexcept {
    return listener_.deadline_misses.load(std::memory_order_relaxed);
  }
  /// Misses reported with no writer matched (the peer is gone): not lateness, but the loop
  /// still sees the data age and fails safe.
  std::uint64_t unmatched_misses() const noexcept {
    return listener_.unmatched_misses.load(std::memory_order_relaxed);
  }
  /// Misses of instances other than the followed satellite's (a following reader only).
  std::uint64_t foreign_misses() const noexcept {
    return listener_.foreign_misses.load(std::memory_order_relaxed);
  }
  /// Requested-deadline misses of satellite `id` (a reader of a SatelliteRange; 0 otherwise).
  std::uint64_t satellite_deadline_misses(std::uint32_t id) const noexcept {
    const std::uint32_t first = listener_.first_satellite;
    if (id < first || id - first >= listener_.satellite_count) return 0;
    return listener_.satellites[id - first].misses.load(std::memory_order_relaxed);
  }
  /// Writers currently alive (liveliness).
  int alive_writers() const noexcept { return listener_.alive.load(std::memory_order_relaxed); }
  /// Writers matched since the reader exists (a second one on an EXCLUSIVE topic is ignored
  /// while the owner lives).
  int matched_total() const noexcept {
    return listener_.matched_total.load(std::memory_order_relaxed);
  }
  /// How often the writer of the delivered samples changed: on an EXCLUSIVE topic, each one
  /// an ownership handover (the owner missed its deadline or left, or a stronger one came).
  std::uint64_t writer_changes() const noexcept {
    return listener_.writer_changes.load(std::memory_order_relaxed);
  }
  /// Whether the profile's ownership is EXCLUSIVE (one writer's samples per instance) rather
  /// than SHARED (every writer's, as the lockstep topics).
  bool exclusive() const {
    return reader_->get_qos().ownership().kind == fdds::EXCLUSIVE_OWNERSHIP_QOS;
  }
  /// The requested deadline from the profile [ns]: data older than this is stale.
  std::int64_t deadline_ns() const {
    return DurationNs(reader_->get_qos().deadline().period);
  }

 private:
  struct Listener : fdds::DataReaderListener {
    explicit Listener(OnSample callback) : on_sample(std::move(callback)) {}
    void on_data_available(fdds::DataReader* reader) override {
      fdds::SampleInfo info;
      while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data && info.instance_state == fdds::ALIVE_INSTANCE_STATE) {
          // Writer changes of the followed instance only (another satellite has its own owner).
          if (satellite_count == 0 && (!follows_one || Followed(info.instance_handle)) &&
              info.publication_handle != last_writer) {
            if (last_writer != fdds::InstanceHandle_t{}) {
              writer_changes.fetch_add(1, std::memory_order_relaxed);
            }
            last_writer = info.publication_handle;
          }
          on_sample(sample, info, rt::NowNs());
        }
      }
    }
    void on_subscription_matched(fdds::DataReader*,
                                 const fdds::SubscriptionMatchedStatus& status) override {
      matched.store(status.current_count, std::memory_order_relaxed);
      matched_total.store(status.total_count, std::memory_order_relaxed);
    }
    void on_requested_deadline_missed(fdds::DataReader*,
                                      const fdds::RequestedDeadlineMissedStatus& status) override {
      if (follows_one && !Followed(status.last_instance_handle)) {
        foreign_misses.fetch_add(1, std::memory_order_relaxed);
        return;
      }
      if (satellite_count > 0) {
        Satellite* own = SatelliteOf(status.last_instance_handle);
        if (own == nullptr) {
          foreign_misses.fetch_add(1, std::memory_order_relaxed);
          return;
        }
        own->misses.fetch_add(1, std::memory_order_relaxed);
      }
      // A miss with no matched writer means the peer is gone (or never came), not late.
      if (matched.load(std::memory_order_relaxed) > 0) {
        deadline_misses.fetch_add(1, std::memory_order_relaxed);
      } else {
        unmatched_misses.fetch_add(1, std::memory_order_relaxed);
      }
    }
    void on_liveliness_changed(fdds::DataReader*,
                               const fdds::LivelinessChangedStatus& status) override {
      alive.store(status.alive_count, std::memory_order_relaxed);
    }
    OnSample on_sample;
    Sample sample;
    std::atomic<int> matched{0};
    std::atomic<std::uint64_t> deadline_misses{0};
    std::atomic<std::uint64_t> unmatched_misses{0};
    std::atomic<std::uint64_t> foreign_misses{0};
    std::atomic<int> alive{0};
    std::atomic<int> matched_total{0};
    std::atomic<std::uint64_t> writer_changes{0};
    fdds::InstanceHandle_t last_writer;  // the listener thread's own
    // Set before the reader exists, read-only after.
    bool follows_one{false};
    // Ours: the followed satellite's handle, plain or as on a protected topic.
    bool Followed(const fdds::InstanceHandle_t& h) const noexcept {
      return h == followed || h == followed_protected;
    }
    fdds::InstanceHandle_t followed;
    fdds::InstanceHandle_t followed_protected;
    // A reader of satellites first_satellite.. (satellite_count of them): their handles (plain
    // and protected), set before the reader exists, and each one's misses.
    struct Satellite {
      fdds::InstanceHandle_t plain;
      fdds::InstanceHandle_t protected_;
      std::atomic<std::uint64_t> misses{0};
    };
    std::uint32_t satellite_count{0};
    std::uint32_t first_satellite{1};
    std::unique_ptr<Satellite[]> satellites;
    Satellite* SatelliteOf(const fdds::InstanceHandle_t& h) const noexcept {
      for (std::uint32_t i = 0; i < satellite_count; ++i) {
        if (h == satellites[i].plain || h == satellites[i].protected_) return &satellites[i];
      }
      return nullptr;
    }
  };

  Participant& participant_;
  Listener listener_;
  fdds::DataReader* reader_{nullptr};
};

}  // namespace adcs::dds
