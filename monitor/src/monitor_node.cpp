#include "adcs/monitor/monitor_node.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "adcs/monitor/bus_view.h"
#include "adcs/rt/clock.h"

namespace adcs::monitor {
namespace {

namespace fdds = eprosima::fastdds::dds;

template <typename Sample>
SampleEvent StampsOf(const Sample& s, std::int64_t rx_mono_ns) noexcept {
  SampleEvent e;
  e.seq = s.stamp().seq();
  e.src_mono_ns = s.stamp().mono_ns();
  e.src_real_ns = s.stamp().real_ns();
  e.rx_mono_ns = rx_mono_ns;
  e.rx_real_ns = rt::RealNowNs();
  e.satellite_id = s.satellite_id();
  return e;
}

SampleEvent ToEvent(const adcs::msg::Attitude& s, std::int64_t rx) noexcept { return StampsOf(s, rx); }
SampleEvent ToEvent(const adcs::msg::BodyRate& s, std::int64_t rx) noexcept { return StampsOf(s, rx); }

SampleEvent ToEvent(const adcs::msg::WheelTorqueCommand& s, std::int64_t rx) noexcept {
  SampleEvent e = StampsOf(s, rx);
  e.answers_seq = s.answers().seq();
  e.answers_mono_ns = s.answers().mono_ns();
  e.answers_real_ns = s.answers().real_ns();
  e.safe_mode = s.safe_mode();
  return e;
}

// BusStateCode (bus_view.h) mirrors the IDL's BUS_STATE_* constants.
static_assert(static_cast<std::uint32_t>(BusStateCode::kNone) == adcs::msg::BUS_STATE_NONE);
static_assert(static_cast<std::uint32_t>(BusStateCode::kErrorActive) == adcs::msg::BUS_STATE_ERROR_ACTIVE);
static_assert(static_cast<std::uint32_t>(BusStateCode::kErrorWarning) == adcs::msg::BUS_STATE_ERROR_WARNING);
static_assert(static_cast<std::uint32_t>(BusStateCode::kErrorPassive) == adcs::msg::BUS_STATE_ERROR_PASSIVE);
static_assert(static_cast<std::uint32_t>(BusStateCode::kBusOff) == adcs::msg::BUS_STATE_BUS_OFF);
static_assert(static_cast<std::uint32_t>(BusStateCode::kDown) == adcs::msg::BUS_STATE_DOWN);

SampleEvent ToEvent(const adcs::msg::WheelTelemetry& s, std::int64_t rx) noexcept {
  SampleEvent e = StampsOf(s, rx);
  e.answers_seq = s.answers().seq();
  e.answers_mono_ns = s.answers().mono_ns();
  e.answers_real_ns = s.answers().real_ns();
  e.command_frame_tx_mono_ns = s.command_frame_tx_mono_ns();
  e.bus_state = s.bus_state();
  e.bus_error_frames = s.bus_error_frames();
  e.bus_off_episodes = s.bus_off_episodes();
  e.frames_dropped_on_write = s.frames_dropped_on_write();
  e.frames_rejected = s.frames_rejected();
  return e;
}

LoopTimingEvent ToTimingEvent(const adcs::msg::LoopTiming& s, std::int64_t rx) noexcept {
  LoopTimingEvent e;
  e.sample = StampsOf(s, rx);
  const std::size_t n = std::min(s.process().size(), e.process.size() - 1);
  std::copy_n(s.process().c_str(), n, e.process.begin());
  e.process[n] = '\0';
  e.period_ns = s.period_ns();
  e.sched_policy = s.sched_policy();
  e.sched_priority = s.sched_priority();
  e.cycles = s.cycles();
  e.overruns = s.overruns();
  e.deadline_misses = s.deadline_misses();
  e.wake_p50_ns = s.wake_latency_p50_ns();
  e.wake_p99_ns = s.wake_latency_p99_ns();
  e.wake_max_ns = s.wake_latency_max_ns();
  e.exec_p50_ns = s.exec_p50_ns();
  e.exec_p99_ns = s.exec_p99_ns();
  e.exec_max_ns = s.exec_max_ns();
  return e;
}

ReceiptEvent ToReceiptEvent(const adcs::msg::CommandReceipt& s) noexcept {
  ReceiptEvent e;
  e.satellite_id = s.satellite_id();
  e.sensor_seq = s.answers().seq();
  e.sensor_mono_ns = s.answers().mono_ns();
  e.sensor_real_ns = s.answers().real_ns();
  e.sensor_rx_mono_ns = s.answers_rx_mono_ns();
  e.command_mono_ns = s.command().mono_ns();
  e.command_real_ns = s.command().real_ns();
  e.receipt_mono_ns = s.stamp().mono_ns();
  e.receipt_real_ns = s.stamp().real_ns();
  return e;
}

// The listener's whole job: copy the stamps, push, return.
// FNV-1a over the writer's GUID: a stable id per writer for the per-writer sequences.
std::uint64_t WriterId(const fdds::SampleInfo& info) noexcept {
  std::uint64_t h = 1469598103934665603ULL;
  const eprosima::fastrtps::rtps::octet* guid = info.publication_handle.value;
  for (std::size_t i = 0; i < 16; ++i) h = (h ^ guid[i]) * 1099511628211ULL;
  return h;
}

template <typename Sample>
auto Push(MonitorNode::SampleRing& ring) {
  return [&ring](const Sample& s, const fdds::SampleInfo& info, std::int64_t rx) {
    SampleEvent e = ToEvent(s, rx);
    e.writer_id = WriterId(info);
    ring.TryPush(e);
  };
}

}  // namespace

// A stream reader following one satellite (options.satellites 0) or satellites 1..N.
template <typename PubSubT, typename OnSample>
std::unique_ptr<dds::Reader<PubSubT>> StreamReader(dds::Participant& p, const std::string& topic,
                                                   const std::string& profile,
                                                   const MonitorNodeOptions& o,
                                                   OnSample on_sample) {
  if (o.satellites > 0) {
    return std::make_unique<dds::Reader<PubSubT>>(p, topic, profile,
                                                  dds::SatelliteRange{o.satellites}, on_sample);
  }
  return std::make_unique<dds::Reader<PubSubT>>(p, topic, profile, o.satellite_id, on_sample);
}

struct MonitorNode::Readers {
  template <typename PubSubT>
  using R = std::unique_ptr<dds::Reader<PubSubT>>;

  Readers(dds::Participant& p, const MonitorNodeOptions& o,
          std::array<std::unique_ptr<SampleRing>, kStreamCount>& rings, TimingRing& timing,
          ReceiptRing& receipts)
      : attitude(StreamReader<adcs::msg::AttitudePubSubType>(
            p, TopicName(Topic::kAttitude), o.stream_profile, o,
            Push<adcs::msg::Attitude>(*rings[Index(Topic::kAttitude)]))),
        body_rate(StreamReader<adcs::msg::BodyRatePubSubType>(
            p, TopicName(Topic::kBodyRate), o.stream_profile, o,
            Push<adcs::msg::BodyRate>(*rings[Index(Topic::kBodyRate)]))),
        command(StreamReader<adcs::msg::WheelTorqueCommandPubSubType>(
            p, TopicName(Topic::kTorqueCommand), o.stream_profile, o,
            Push<adcs::msg::WheelTorqueCommand>(*rings[Index(Topic::kTorqueCommand)]))),
        telemetry(StreamReader<adcs::msg::WheelTelemetryPubSubType>(
            p, o.wheel_telemetry_topic, o.stream_profile, o,
            Push<adcs::msg::WheelTelemetry>(*rings[Index(Topic::kWheelTelemetry)]))),
        timing_reader(p, TopicName(Topic::kLoopTiming), idl::qos::kMonitorTimingReader,
                      [&timing](const adcs::msg::LoopTiming& s, const fdds::SampleInfo&,
                                std::int64_t rx) { timing.TryPush(ToTimingEvent(s, rx)); }),
        receipt(p, idl::kCommandReceiptTopic, o.stream_profile,
                [&receipts](const adcs::msg::CommandReceipt& s, const fdds::SampleInfo&,
                            std::int64_t) { receipts.TryPush(ToReceiptEvent(s)); }) {}

  R<adcs::msg::AttitudePubSubType> attitude;
  R<adcs::msg::BodyRatePubSubType> body_rate;
  R<adcs::msg::WheelTorqueCommandPubSubType> command;
  R<adcs::msg::WheelTelemetryPubSubType> telemetry;
  dds::Reader<adcs::msg::LoopTimingPubSubType> timing_reader;
  dds::Reader<adcs::msg::CommandReceiptPubSubType> receipt;
};

namespace {
std::array<std::unique_ptr<MonitorNode::SampleRing>, kStreamCount> MakeRings() {
  std::array<std::unique_ptr<MonitorNode::SampleRing>, kStreamCount> rings;
  for (auto& r : rings) r = std::make_unique<MonitorNode::SampleRing>();
  return rings;
}
}  // namespace

MonitorNode::MonitorNode(const MonitorNodeOptions& options)
    : rings_(MakeRings()),
      timing_ring_(std::make_unique<TimingRing>()),
      receipt_ring_(std::make_unique<ReceiptRing>()),
      participant_(options.participant),
      readers_(std::make_unique<Readers>(participant_, options, rings_, *timing_ring_,
                                         *receipt_ring_)) {}

MonitorNode::~MonitorNode() = default;

namespace {
// Every miss the reader was told of: with a writer matched, and after the writers left.
template <typename R>
std::uint64_t AllMisses(const R& reader) noexcept {
  return reader.deadline_misses() + reader.unmatched_misses();
}
}  // namespace

std::uint64_t MonitorNode::deadline_misses(Topic topic) const noexcept {
  switch (topic) {
    case Topic::kAttitude: return AllMisses(*readers_->attitude);
    case Topic::kBodyRate: return AllMisses(*readers_->body_rate);
    case Topic::kTorqueCommand: return AllMisses(*readers_->command);
    case Topic::kWheelTelemetry: return AllMisses(*readers_->telemetry);
    case Topic::kLoopTiming: return AllMisses(readers_->timing_reader);
    case Topic::kCount: break;
  }
  return 0;
}

std::uint64_t MonitorNode::satellite_deadline_misses(Topic topic,
                                                     std::uint32_t id) const noexcept {
  switch (topic) {
    case Topic::kAttitude: return readers_->attitude->satellite_deadline_misses(id);
    case Topic::kBodyRate: return readers_->body_rate->satellite_deadline_misses(id);
    case Topic::kTorqueCommand: return readers_->command->satellite_deadline_misses(id);
    case Topic::kWheelTelemetry: return readers_->telemetry->satellite_deadline_misses(id);
    default: break;
  }
  return 0;
}

int MonitorNode::matched(Topic topic) const noexcept {
  switch (topic) {
    case Topic::kAttitude: return readers_->attitude->matched();
    case Topic::kBodyRate: return readers_->body_rate->matched();
    case Topic::kTorqueCommand: return readers_->command->matched();
    case Topic::kWheelTelemetry: return readers_->telemetry->matched();
    case Topic::kLoopTiming: return readers_->timing_reader.matched();
    case Topic::kCount: break;
  }
  return 0;
}

std::uint64_t MonitorNode::ring_dropped() const noexcept {
  std::uint64_t total = timing_ring_->dropped() + receipt_ring_->dropped();
  for (const auto& r : rings_) total += r->dropped();
  return total;
}

std::string ResolveMonitorQosFile(const std::string& option) {
  namespace fs = std::filesystem;
  if (!option.empty()) return option;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (fs::path dir = exe.parent_path(); !dir.empty() && dir != dir.root_path();
         dir = dir.parent_path()) {
      const fs::path candidate = dir / "monitor" / "qos" / "monitor_qos.xml";
      if (fs::exists(candidate)) return candidate.string();
    }
  }
  throw std::runtime_error(
      "no monitor QoS file: pass --monitor-qos <file> (default monitor/qos/monitor_qos.xml "
      "above the executable)");
}

}  // namespace adcs::monitor
