#include "adcs/recorder/recorder.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <map>
#include <cstring>
#include <span>
#include <stdexcept>

#include "adcs/dds/endpoints.h"
#include "adcs/mcap/can_frame.h"
#include "adcs/wheel/can/can_socket.h"
#include "adcs/idl/topics.h"
#include "adcs/recorder/idl_texts.h"
#include "adcs/rt/clock.h"
#include "adcs/rt/spsc_ring.h"

namespace adcs::recorder {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

/// One received sample as the listener hands it to the writer thread.
struct Slot {
  std::int64_t rx_real_ns{0};
  std::int64_t rx_mono_ns{0};
  std::int64_t source_ns{0};  // the writer's source_timestamp
  std::uint32_t size{0};
  std::array<std::uint8_t, Recorder::kMaxSampleBytes> bytes{};
};
using Ring = rt::SpscRing<Slot, Recorder::kQueueCapacity>;

/// Which reader profile a topic takes.
enum class Stream { kSample, kTiming };

/// A topic's reader, whatever its type.
struct AnyReader {
  virtual ~AnyReader() = default;
  virtual int matched() const noexcept = 0;
};

/// Counters the listener thread writes and the writer thread reads.
struct ListenerCounts {
  std::atomic<std::uint64_t> received{0};
  std::atomic<std::uint64_t> foreign{0};
};

// Reads PubSubT::type and pushes each sample's CDR bytes (the 4-byte encapsulation header
// first, as PubSubType::serialize writes them) into the ring. Runs on a Fast DDS thread: no
// allocation (the payload buffer is sized at construction), no lock, no logging.
template <typename PubSubT>
class TypedReader final : public AnyReader {
 public:
  using Sample = typename PubSubT::type;
  TypedReader(dds::Participant& p, const std::string& topic, const std::string& profile,
              std::uint32_t satellites, Ring& ring, ListenerCounts& counts)
      : payload_(type_.m_typeSize),
        satellites_(satellites),
        ring_(ring),
        counts_(counts),
        reader_(p, topic, profile,
                [this](const Sample& s, const fdds::SampleInfo& info, std::int64_t rx_mono_ns) {
                  OnSample(s, info, rx_mono_ns);
                }) {}
  int matched() const noexcept override { return reader_.matched(); }
  /// The largest serialized sample of the type, encapsulation included [bytes].
  static std::uint32_t MaxBytes() { return PubSubT().m_typeSize; }

 private:
  void OnSample(const Sample& s, const fdds::SampleInfo& info, std::int64_t rx_mono_ns) noexcept {
    Slot slot;
    slot.rx_real_ns = rt::RealNowNs();
    slot.rx_mono_ns = rx_mono_ns;
    if (satellites_ > 0 && (s.satellite_id() < 1 || s.satellite_id() > satellites_)) {
      counts_.foreign.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    counts_.received.fetch_add(1, std::memory_order_relaxed);
    slot.source_ns = info.source_timestamp.to_ns();
    payload_.length = 0;
    payload_.pos = 0;
    // serialize() takes a non-const pointer but only reads the sample.
    if (!type_.serialize(const_cast<Sample*>(&s), &payload_) ||
        payload_.length > slot.bytes.size()) {
      return;  // cannot happen: MaxBytes() was checked; counted as received, not written
    }
    slot.size = payload_.length;
    std::memcpy(slot.bytes.data(), payload_.data, payload_.length);
    ring_.TryPush(slot);  // full: dropped and counted by the ring
  }

  PubSubT type_;
  rtps::SerializedPayload_t payload_;
  std::uint32_t satellites_;
  Ring& ring_;
  ListenerCounts& counts_;
  dds::Reader<PubSubT> reader_;  // last: its listener uses the members above
};

/// A recorded topic: its name, type, schema text, profile kind, and the rig's writer profile
/// in each clock mode (channel metadata). A CAN channel (can/<iface>, common/mcap/can_frame.h)
/// would be one more source of slots with its own channel, outside this DDS table.
struct TopicEntry {
  const char* topic;
  const char* type_name;
  const char* idl;
  Stream stream;
  const char* realtime_writer_profile;  // "" when the topic is not written in realtime
  const char* lockstep_writer_profile;
  /// A lockstep plant writes it only for an observer (the loop carries it in the sensor set).
  bool lockstep_observer_copy;
  std::uint32_t (*max_bytes)();
  std::unique_ptr<AnyReader> (*make)(dds::Participant&, const std::string& topic,
                                     const std::string& profile, std::uint32_t satellites,
                                     Ring&, ListenerCounts&);
};

template <typename PubSubT>
std::unique_ptr<AnyReader> Make(dds::Participant& p, const std::string& topic,
                                const std::string& profile, std::uint32_t satellites, Ring& ring,
                                ListenerCounts& counts) {
  return std::make_unique<TypedReader<PubSubT>>(p, topic, profile, satellites, ring, counts);
}

// The type's name as fastddsgen registers it ("adcs::msg::Attitude"): the schema's name. One
// instance per type, so the pointer stays valid.
template <typename PubSubT>
const char* TypeName() {
  static const PubSubT type;
  return type.getName();
}

template <typename PubSubT>
TopicEntry Entry(const char* topic, const char* idl, Stream stream, const char* realtime_writer,
                 const char* lockstep_writer, bool lockstep_observer_copy = false) {
  return {topic, TypeName<PubSubT>(), idl, stream, realtime_writer, lockstep_writer,
          lockstep_observer_copy, &TypedReader<PubSubT>::MaxBytes, &Make<PubSubT>};
}

/// Every topic of idl/TOPICS.md's table.
std::vector<TopicEntry> Topics() {
  namespace q = idl::qos;
  namespace msg = adcs::msg;
  return {
      Entry<msg::AttitudePubSubType>(idl::kAttitudeTopic, idl_text::kAttitude, Stream::kSample,
                                     q::kRtSensorWriter, q::kLockstepWriter, true),
      Entry<msg::BodyRatePubSubType>(idl::kBodyRateTopic, idl_text::kBodyRate, Stream::kSample,
                                     q::kRtSensorWriter, q::kLockstepWriter, true),
      Entry<msg::SensorSetPubSubType>(idl::kSensorSetTopic, idl_text::kSensorSet, Stream::kSample,
                                      "", q::kLockstepWriter),
      Entry<msg::WheelTelemetryPubSubType>(idl::kWheelTelemetryTopic, idl_text::kWheelTelemetry,
                                           Stream::kSample, q::kRtSensorWriter,
                                           q::kLockstepWriter, true),
      Entry<msg::WheelTelemetryPubSubType>(idl::kMeasuredWheelTelemetryTopic,
                                           idl_text::kWheelTelemetry, Stream::kSample,
                                           q::kRtSensorWriter, q::kLockstepWriter),
      Entry<msg::WheelTorqueCommandPubSubType>(idl::kWheelTorqueCommandTopic,
                                               idl_text::kWheelTorqueCommand, Stream::kSample,
                                               q::kRtCommandWriter, q::kLockstepWriter),
      Entry<msg::CommandReceiptPubSubType>(idl::kCommandReceiptTopic, idl_text::kCommandReceipt,
                                           Stream::kSample, q::kRtSensorWriter,
                                           q::kLockstepWriter, true),
      Entry<msg::LoopTimingPubSubType>(idl::kLoopTimingTopic, idl_text::kLoopTiming,
                                       Stream::kTiming, q::kTimingWriter, q::kTimingWriter),
  };
}

/// The topics `options` records: every one, or in lockstep with lockstep_loop_topics_only the
/// loop's own.
std::vector<TopicEntry> Recorded(const RecorderOptions& options) {
  std::vector<TopicEntry> topics = Topics();
  if (!options.lockstep_loop_topics_only) return topics;
  if (options.clock != dds::ClockMode::kLockstep) {
    throw std::invalid_argument(
        "recorder: the loop's topics alone is for lockstep (in realtime the attitude, body rate "
        "and wheel telemetry are the controller's inputs)");
  }
  std::erase_if(topics, [](const TopicEntry& t) { return t.lockstep_observer_copy; });
  return topics;
}

std::span<const std::uint8_t> Bytes(const char* text) {
  return {reinterpret_cast<const std::uint8_t*>(text), std::strlen(text)};
}

constexpr const char* kClockTopic = "adcs/recorder/clock";

}  // namespace

struct Recorder::Channel {
  std::string topic;
  std::uint16_t id{0};
  std::uint32_t sequence{0};
  std::atomic<std::uint64_t> written{0};  // by the writer thread
  Ring ring;
  ListenerCounts counts;
  std::unique_ptr<AnyReader> reader;
};

/// One frame off the bus with its kernel receive time, from the CAN thread to the writer.
struct CanSlot {
  std::int64_t kernel_real_ns{0};  // SO_TIMESTAMPNS (CLOCK_REALTIME); 0: the kernel gave none
  std::int64_t rx_real_ns{0};      // when the thread read it
  can_frame frame{};
};

/// A recorded CAN interface: its socket, the thread that reads it into a ring, and the channel.
struct Recorder::CanChannel {
  std::string topic;  // can/<iface>
  std::uint16_t id{0};
  std::uint32_t sequence{0};
  std::unique_ptr<wheel::CanSocket> socket;
  rt::SpscRing<CanSlot, Recorder::kCanQueueCapacity> ring;
  std::atomic<std::uint64_t> received{0};  // data and error frames read
  std::atomic<std::uint64_t> written{0};
  std::atomic<std::uint64_t> kernel_dropped{0};
  std::atomic<bool> stop{false};
  std::thread thread;

  // Reads every frame until stop: blocks in poll() at most 100 ms at a time; an interface that
  // is down is retried every 100 ms (the frames it would carry are not there to lose).
  void Read() noexcept {
    while (!stop.load(std::memory_order_acquire)) {
      wheel::ReceivedFrame f;
      const wheel::ReceiveStatus st = socket->ReceiveFor(f, std::chrono::milliseconds(100));
      if (st == wheel::ReceiveStatus::kFrame || st == wheel::ReceiveStatus::kErrorFrame) {
        received.fetch_add(1, std::memory_order_relaxed);
        ring.TryPush({f.kernel_stamp_ns, rt::RealNowNs(), f.frame});  // full: dropped, counted
      } else if (st != wheel::ReceiveStatus::kEmpty) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    }
    kernel_dropped.store(socket->receive_queue_drops(), std::memory_order_relaxed);
  }
};

Recorder::Recorder(const RecorderOptions& options) : options_(options) {
  const bool lockstep = options_.clock == dds::ClockMode::kLockstep;
  const std::vector<TopicEntry> topics = Recorded(options_);
  for (const TopicEntry& t : topics) {
    if (t.max_bytes() > kMaxSampleBytes) {
      throw std::runtime_error(fmt::format("recorder: a {} sample can take {} bytes, more than a "
                                           "queue slot's {}", t.type_name, t.max_bytes(),
                                           kMaxSampleBytes));
    }
  }
  mcap::WriterOptions writer_options;
  writer_options.compression = options_.compression;
  writer_options.profile = "";
  writer_ = std::make_unique<mcap::Writer>(options_.out_path, writer_options);

  const std::string satellite =
      options_.satellites > 0 ? fmt::format("1..{}", options_.satellites) : "all";
  std::map<std::string, std::uint16_t> schema_of;  // type name → schema id
  for (const TopicEntry& t : topics) {
    if (!schema_of.count(t.type_name)) {
      schema_of[t.type_name] = writer_->AddSchema(t.type_name, "omgidl", Bytes(t.idl));
    }
    auto c = std::make_unique<Channel>();
    c->topic = t.topic;
    const char* reader_profile = t.stream == Stream::kTiming ? idl::qos::kRecorderTimingReader
                                 : lockstep ? idl::qos::kRecorderLockstepReader
                                            : idl::qos::kRecorderRealtimeReader;
    const char* writer_profile = lockstep ? t.lockstep_writer_profile : t.realtime_writer_profile;
    c->id = writer_->AddChannel(schema_of[t.type_name], t.topic, "cdr",
                                {{"topic", t.topic},
                                 {"qos_profile", writer_profile},
                                 {"reader_qos_profile", reader_profile},
                                 {"satellite", satellite},
                                 {"clock", lockstep ? "lockstep" : "realtime"}});
    channels_.push_back(std::move(c));
  }
  const std::uint16_t clock_schema =
      writer_->AddSchema("adcs::recorder::Clock", "omgidl", Bytes(idl_text::kClock));
  clock_channel_ = writer_->AddChannel(clock_schema, kClockTopic, "cdr",
                                       {{"topic", kClockTopic}, {"satellite", "all"}});
  for (const std::string& ifname : options_.can_interfaces) {
    auto c = std::make_unique<CanChannel>();
    c->topic = "can/" + ifname;
    wheel::CanSocketOptions can;
    can.interface = ifname;  // every data frame, every error class, kernel timestamps
    can.receive_buffer_bytes = kCanReceiveBufferBytes;
    try {
      c->socket = std::make_unique<wheel::CanSocket>(can);
    } catch (const std::exception& e) {
      throw std::runtime_error("--can " + ifname + ": " + e.what());
    }
    c->id = writer_->AddChannel(0, c->topic, mcap::kCanMessageEncoding,
                                {{mcap::kCanIfnameKey, ifname},
                                 {"topic", c->topic},
                                 {"satellite", "all"},
                                 {"log_time", "kernel receive time (SO_TIMESTAMPNS, CLOCK_REALTIME)"}});
    can_channels_.push_back(std::move(c));
  }

  start_mono_ns_ = rt::NowNs();
  start_real_ns_ = rt::RealNowNs();
  WriteClock();
  if (options_.shared_participant != nullptr) {
    participant_ = options_.shared_participant;
  } else {
    own_participant_ = std::make_unique<dds::Participant>(options_.participant);
    participant_ = own_participant_.get();
  }
  for (std::size_t i = 0; i < topics.size(); ++i) {
    Channel& c = *channels_[i];
    const TopicEntry& t = topics[i];
    const char* reader_profile = t.stream == Stream::kTiming ? idl::qos::kRecorderTimingReader
                                 : lockstep ? idl::qos::kRecorderLockstepReader
                                            : idl::qos::kRecorderRealtimeReader;
    c.reader = t.make(*participant_, t.topic, reader_profile, options_.satellites, c.ring, c.counts);
  }
  thread_ = std::thread([this] { WriterLoop(); });
  for (auto& c : can_channels_) c->thread = std::thread([ch = c.get()] { ch->Read(); });
}

Recorder::~Recorder() {
  try {
    Stop();
  } catch (const std::exception& e) {
    spdlog::error("recorder: {}", e.what());
  }
}

void Recorder::WriteClock() {
  const std::int64_t mono = rt::NowNs();
  const std::int64_t real = rt::RealNowNs();
  // CDR, little endian: the encapsulation header (CDR_LE), then the two int64 fields.
  std::array<std::uint8_t, 20> cdr{0x00, 0x01, 0x00, 0x00};
  std::memcpy(cdr.data() + 4, &mono, 8);
  std::memcpy(cdr.data() + 12, &real, 8);
  writer_->WriteMessage(clock_channel_, ++clock_sequence_, static_cast<std::uint64_t>(real),
                        static_cast<std::uint64_t>(real), cdr);
  last_clock_mono_ns_ = mono;
}

void Recorder::Drain() {
  for (auto& c : can_channels_) {
    while (std::optional<CanSlot> s = c->ring.TryPop()) {
      mcap::CanFrame frame{s->frame.can_id, s->frame.len, {}};
      std::memcpy(frame.data.data(), s->frame.data, std::min<std::size_t>(s->frame.len, 8));
      const auto t = static_cast<std::uint64_t>(s->kernel_real_ns != 0 ? s->kernel_real_ns
                                                                        : s->rx_real_ns);
      writer_->WriteMessage(c->id, ++c->sequence, t, t, mcap::EncodeCanFrame(frame));
      c->written.fetch_add(1, std::memory_order_relaxed);
    }
  }
  for (auto& c : channels_) {
    while (std::optional<Slot> s = c->ring.TryPop()) {
      writer_->WriteMessage(c->id, ++c->sequence, static_cast<std::uint64_t>(s->rx_real_ns),
                            static_cast<std::uint64_t>(s->source_ns),
                            std::span<const std::uint8_t>(s->bytes.data(), s->size));
      c->written.fetch_add(1, std::memory_order_relaxed);
    }
  }
}

void Recorder::WriterLoop() {
  try {
    while (!stop_.load(std::memory_order_acquire)) {
      Drain();
      if (rt::NowNs() - last_clock_mono_ns_ >= kClockPeriodNs) WriteClock();
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  } catch (const std::exception& e) {
    thread_error_ = e.what();  // read after join
  }
}

void Recorder::Finish() {
  Drain();
  WriteClock();
  const std::int64_t stop_real_ns = rt::RealNowNs();
  mcap::KeyValueMap m{{"queue_capacity", std::to_string(kQueueCapacity)},
                      {"max_sample_bytes", std::to_string(kMaxSampleBytes)},
                      {"start_realtime_ns", std::to_string(start_real_ns_)},
                      {"start_monotonic_ns", std::to_string(start_mono_ns_)},
                      {"stop_realtime_ns", std::to_string(stop_real_ns)},
                      {"stop_monotonic_ns", std::to_string(rt::NowNs())},
                      {"satellites", options_.satellites > 0
                                         ? fmt::format("1..{}", options_.satellites)
                                         : "all"},
                      {"domain", std::to_string(options_.shared_participant != nullptr
                                                    ? options_.shared_participant->options().domain_id
                                                    : options_.participant.domain_id)},
                      {"recorded_in", options_.recorded_in},
                      {"clock", options_.clock == dds::ClockMode::kLockstep ? "lockstep"
                                                                            : "realtime"},
                      {"topics", options_.lockstep_loop_topics_only
                                     ? "loop: the lockstep loop's own; attitude, body rate, "
                                       "wheel telemetry and command receipts not read (the plant "
                                       "writes them for an observer only; the sensor set carries "
                                       "the measured attitude, rate and wheel momentum)"
                                     : "all"}};
  for (const ChannelCounts& c : counts()) {
    m[c.topic + ".received"] = std::to_string(c.received);
    m[c.topic + ".written"] = std::to_string(c.written);
    m[c.topic + ".dropped"] = std::to_string(c.dropped);
    m[c.topic + ".foreign"] = std::to_string(c.foreign);
  }
  for (const auto& c : can_channels_) {
    m[c->topic + ".kernel_dropped"] = std::to_string(c->kernel_dropped.load(std::memory_order_relaxed));
  }
  writer_->AddMetadata("adcs.recorder", m);
  writer_->Close();
}

void Recorder::Stop() {
  if (stopped_) return;
  stopped_ = true;
  // No more samples: the readers go first (each deletion waits for its listener).
  for (auto& c : channels_) c->reader.reset();
  own_participant_.reset();
  participant_ = nullptr;
  for (auto& c : can_channels_) {
    c->stop.store(true, std::memory_order_release);
    if (c->thread.joinable()) c->thread.join();
  }
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  if (!thread_error_.empty()) {
    throw mcap::Error("recorder: writing " + options_.out_path + ": " + thread_error_);
  }
  Finish();
  std::uint64_t received = 0, written = 0, dropped = 0, foreign = 0, kernel_dropped = 0;
  for (const ChannelCounts& c : counts()) {
    received += c.received;
    written += c.written;
    dropped += c.dropped;
    foreign += c.foreign;
    kernel_dropped += c.kernel_dropped;
  }
  spdlog::info("recorder: {}: {} samples received, {} written, {} dropped (queue full), {} of "
               "other satellites, {} CAN frames lost in the kernel, {} channels", options_.out_path,
               received, written, dropped, foreign, kernel_dropped,
               channels_.size() + can_channels_.size() + 1);
}

std::vector<int> Recorder::matched() const {
  std::vector<int> m;
  for (const auto& c : channels_) m.push_back(c->reader ? c->reader->matched() : 0);
  return m;
}

std::vector<ChannelCounts> Recorder::counts() const {
  std::vector<ChannelCounts> out;
  for (const auto& c : channels_) {
    out.push_back({c->topic, c->counts.received.load(std::memory_order_relaxed),
                   c->written.load(std::memory_order_relaxed),
                   c->ring.dropped(), c->counts.foreign.load(std::memory_order_relaxed)});
  }
  for (const auto& c : can_channels_) {
    out.push_back({c->topic, c->received.load(std::memory_order_relaxed),
                   c->written.load(std::memory_order_relaxed), c->ring.dropped(), 0,
                   c->kernel_dropped.load(std::memory_order_relaxed)});
  }
  return out;
}

}  // namespace adcs::recorder
