#pragma once
/// @file
/// The recorder (issue #16): every sample of every rig topic into one MCAP file. One
/// best-effort reader per topic (profiles recorder_* in monitor/qos/monitor_qos.xml); its
/// listener thread only serializes the sample back to CDR and pushes it, with its receive
/// times, into the topic's bounded ring (full: dropped and counted, never waits). The
/// recorder's own thread drains the rings into adcs::mcap::Writer. Memory is fixed at
/// construction. File layout: monitor/recorder/README.md.

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "adcs/dds/participant.h"
#include "adcs/dds/rig_options.h"
#include "adcs/mcap/writer.h"

namespace adcs::wheel {
class CanSocket;
}

namespace adcs::recorder {

struct RecorderOptions {
  /// An observer of every satellite: in EverySatellitePartition() (satellites only limits
  /// what is recorded).
  dds::ParticipantOptions participant{0, idl::qos::kUdpLoopback, "recorder", 0, {},
                                      dds::EverySatellitePartition()};
  /// Picks the reader profiles: realtime streams are EXCLUSIVE, lockstep ones SHARED.
  dds::ClockMode clock{dds::ClockMode::kRealtime};
  /// The MCAP file (created or truncated).
  std::string out_path;
  mcap::Compression compression{mcap::Compression::kZstd};
  /// 0: every satellite id seen; N: satellites 1..N only (samples of others are counted as
  /// foreign and not written).
  std::uint32_t satellites{0};
  /// CAN interfaces whose frames are recorded too (channel can/<iface>, each frame with its
  /// kernel receive time): every frame on the bus, the bridge's and the wheels'.
  std::vector<std::string> can_interfaces;
  /// Lockstep only: leave out the plant's observer copies (attitude, body rate, wheel
  /// telemetry, command receipts), which a lockstep plant writes only while someone reads them.
  /// The loop's own topics (sensor sets, commands, measured wheels, loop timing) are recorded.
  bool lockstep_loop_topics_only{false};
  /// When set, the readers go on this participant (the process's own; it must outlive the
  /// recorder) and `participant` is unused. A reader on the participant that already reads a
  /// topic gets that topic's datagrams with it, and one of the participant's own writers is
  /// delivered in-process: the writers send nothing more (the controller's --record).
  dds::Participant* shared_participant{nullptr};
  /// Which process records, for the file's metadata (`recorded_in`).
  std::string recorded_in{"the recorder process"};
};

/// One recorded channel's totals.
struct ChannelCounts {
  std::string topic;
  std::uint64_t received{0};  ///< taken by the listener (of the recorded satellites)
  std::uint64_t written{0};   ///< written into the file
  std::uint64_t dropped{0};   ///< the ring was full
  std::uint64_t foreign{0};   ///< another satellite's (with satellites > 0)
  std::uint64_t kernel_dropped{0};  ///< CAN: lost in the kernel, the socket's queue full (SO_RXQ_OVFL)
};

class Recorder {
 public:
  /// Ring slots per topic: 1 s at 1 kHz; the writer thread drains every few ms.
  static constexpr std::size_t kQueueCapacity = 1024;
  /// Largest CDR sample a slot holds (each type's maximum is checked against it at start).
  static constexpr std::size_t kMaxSampleBytes = 512;
  /// The clock channel's period [ns].
  static constexpr std::int64_t kClockPeriodNs = 1'000'000'000;
  /// Ring slots per CAN interface: ~0.5 s of a 1 Mbit/s bus at full load.
  static constexpr std::size_t kCanQueueCapacity = 4096;
  /// Each CAN socket's receive queue [bytes]: bursts wait there while the reader thread is off
  /// the CPU (candump lost 300-400 of 1000 canplayer frames with the kernel's default).
  static constexpr int kCanReceiveBufferBytes = 16 << 20;

  /// Opens the file (schemas, channels), creates the participant and the readers, and starts
  /// the writer thread. The rig's and the monitor's QoS files must be loaded. Throws
  /// std::runtime_error (or mcap::Error for the file) naming what failed.
  explicit Recorder(const RecorderOptions& options);
  /// Stop() unless called; errors are then logged.
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Deletes the readers, drains the rings, writes the last clock sample and the metadata
  /// record `adcs.recorder` (per-channel counts, queue capacity, start and stop times), closes
  /// the file. Idempotent. Throws mcap::Error when the file cannot be finished.
  void Stop();

  /// Writers matched on each topic's reader, in the order of counts() (DDS topics first, then
  /// the CAN channels, which have none).
  std::vector<int> matched() const;
  std::vector<ChannelCounts> counts() const;
  const std::string& path() const noexcept { return options_.out_path; }

 private:
  struct Channel;
  struct CanChannel;
  void WriterLoop();
  void Drain();
  void WriteClock();
  void Finish();

  RecorderOptions options_;
  std::unique_ptr<mcap::Writer> writer_;
  // Before channels_: the readers in them go first, also when the constructor throws.
  std::unique_ptr<dds::Participant> own_participant_;
  dds::Participant* participant_{nullptr};  // own_participant_ or options_.shared_participant
  std::vector<std::unique_ptr<Channel>> channels_;
  std::vector<std::unique_ptr<CanChannel>> can_channels_;
  std::uint16_t clock_channel_{0};
  std::uint32_t clock_sequence_{0};
  std::int64_t start_real_ns_{0}, start_mono_ns_{0}, last_clock_mono_ns_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
  bool stopped_{false};
  std::string thread_error_;  // set by the writer thread when the file failed
};

}  // namespace adcs::recorder
