#pragma once
/// @file
/// A recording (deploy/hil run --record: recording.mcap) read back for replay, decoded from its
/// CDR bytes: of a lockstep run the sensor sets of one satellite in recorded order and the
/// commands its controller answered them with; of a realtime run the three sensor topics in
/// their recorded order with their spacing, and the commands. And the comparison of replayed
/// commands with the recorded ones.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "adcs/idl/topics.h"

namespace adcs::replay {

struct Recording {
  std::vector<adcs::msg::SensorSet> sensor_sets;  ///< in recorded order
  /// The recorded commands by the seq of the sensor set they answer (answers.seq).
  std::map<std::uint64_t, adcs::msg::WheelTorqueCommand> commands;
  bool complete{true};   ///< the whole file was read, every CRC checked
  std::string damage;    ///< when not complete: where reading stopped and why
  std::uint64_t other_satellites{0};  ///< samples of other satellites in the file (skipped)
};

/// Reads `path` for `satellite_id`. A damaged file gives what precedes the damage, with
/// complete false and damage naming the byte offset. Throws std::runtime_error naming the file
/// and the record when it cannot be used at all: not MCAP, no sensor-set channel (not a
/// lockstep recording), a channel whose schema or encoding is not the rig's type in CDR, a
/// sample that does not decode, or no sample of `satellite_id` (naming the satellites it has).
Recording ReadRecording(const std::string& path, std::uint32_t satellite_id);

/// Where replayed commands first differ from the recorded ones.
struct Divergence {
  std::uint64_t seq{0};       ///< the sensor set's seq (step + 1)
  double sim_time_s{0.0};     ///< its plant time
  int axis{-1};               ///< 0..2: wheel_torque_cmd_nm[axis]; -1: safe_mode differs
  double recorded{0.0};
  double replayed{0.0};
};

struct Comparison {
  std::uint64_t compared{0};            ///< steps with a recorded and a replayed command
  std::uint64_t missing_recorded{0};    ///< replayed steps with no recorded command
  std::optional<Divergence> first;      ///< none: every compared command identical
  double max_abs_difference_nm{0.0};    ///< over all compared steps and axes
  std::uint64_t differing_steps{0};
};

/// One replayed step: the set sent and the command that answered it.
struct ReplayedStep {
  std::uint64_t seq{0};
  double sim_time_s{0.0};
  adcs::msg::WheelTorqueCommand command;
};

/// Compares bit for bit (== on the doubles, and safe_mode).
Comparison Compare(const Recording& recording, const std::vector<ReplayedStep>& replayed);

// ---- Realtime ----

/// One recorded sample of a realtime sensor topic, as it was sent.
struct RealtimeSample {
  /// The writer's DDS source timestamp (MCAP publish_time, CLOCK_REALTIME) [ns since the epoch].
  std::int64_t publish_time_ns{0};
  std::variant<adcs::msg::Attitude, adcs::msg::BodyRate, adcs::msg::WheelTelemetry> sample;
};

struct RealtimeRecording {
  /// adcs/attitude, adcs/body_rate and adcs/wheel_telemetry of the satellite, ordered by
  /// publish time (ties in file order): the order the writers sent them in.
  std::vector<RealtimeSample> samples;
  /// The satellite's commands ordered by publish time: the order the controller sent them in.
  std::vector<adcs::msg::WheelTorqueCommand> commands;
  /// The plant time of each recorded attitude sample, by its seq.
  std::map<std::uint64_t, double> attitude_sim_time_s;
  /// When each instant's first sample was sent, by seq: its publish time [ns, CLOCK_REALTIME].
  std::map<std::uint64_t, std::int64_t> instant_sent_ns;
  bool complete{true};
  std::string damage;
  std::uint64_t other_satellites{0};
};

/// Reads the realtime sensor topics and the commands of `satellite_id` from `path`. Damage and
/// refusals as ReadRecording; refused also when the file has no attitude sample of the
/// satellite or no command of it that answers one (nothing to compare).
RealtimeRecording ReadRealtimeRecording(const std::string& path, std::uint32_t satellite_id);

/// When each sample is due, after the first one [ns]: its publish time minus the first's.
/// Never decreasing (the samples are in publish-time order).
std::vector<std::int64_t> SendOffsetsNs(const RealtimeRecording& recording);

/// The realtime comparison. A realtime controller answers whichever attitude sample is newest
/// at each of its cycles: a sample can be answered by several commands, or by none, and a
/// cycle that falls among one instant's three writes (wheels, rate, attitude) mixes two
/// instants' samples. A command answering attitude seq N has ONE INSTANT'S INPUTS when its
/// rate_seq is N too and it was stamped before the first sample of the next instant was sent
/// (so no sample of a later instant could have been read). For each seq answered so in both runs
/// the FIRST such command of each run is compared (Compare: == on the doubles). The other
/// commands are counted (mixed_inputs_*), not compared; so are the safe-mode ones answering a
/// sample (safe_mode_*): the controller found its inputs too old, which is timing. Commands answering seq 0
/// (before the first sample arrived: safe mode, zero torque) answer no sample and are counted,
/// not compared. Only seqs within the recorded attitude samples' [first, last] take part.
struct RealtimeComparison {
  Comparison commands;                     ///< over the seqs answered in both runs
  std::uint64_t seqs_answered_recorded{0};  ///< distinct seqs answered in the recording
  std::uint64_t seqs_answered_replayed{0};
  std::uint64_t seqs_recorded_only{0};      ///< answered in the recording, not in the replay
  std::uint64_t seqs_replayed_only{0};      ///< answered in the replay, not in the recording
  std::uint64_t before_first_sample_recorded{0};  ///< commands answering seq 0
  std::uint64_t before_first_sample_replayed{0};
  std::uint64_t mixed_inputs_recorded{0};  ///< commands whose inputs were not one instant's
  std::uint64_t mixed_inputs_replayed{0};
  std::uint64_t safe_mode_recorded{0};     ///< safe-mode commands answering a sample (seq >= 1)
  std::uint64_t safe_mode_replayed{0};
  /// The answered sequence: answers.seq of each command in publish order, seq 0 and seqs outside
  /// the range left out, the trailing repeats of the range's last seq counted once (how long the
  /// controller kept answering the last sample is when the replay stopped). Equal sequences:
  /// both controllers' laws saw the same samples in the same order, the same number of times.
  std::vector<std::uint64_t> answered_recorded;
  std::vector<std::uint64_t> answered_replayed;
  bool answered_sequence_identical{true};
  /// The first index where they differ (one may be a prefix of the other); none if identical.
  std::optional<std::size_t> answered_sequence_first_difference;
  /// The compared commands: the first answering each seq, recorded (by seq) and replayed.
  std::map<std::uint64_t, adcs::msg::WheelTorqueCommand> first_recorded;
  std::vector<ReplayedStep> first_replayed;
};

/// Compares the replayed commands (in the order they were received) with the recording's.
/// replayed_sent_mono_ns: when the replay sent each instant's first sample, by seq
/// [ns, CLOCK_MONOTONIC, the clock of the commands' stamp.mono_ns].
RealtimeComparison CompareRealtime(const RealtimeRecording& recording,
                                   const std::vector<adcs::msg::WheelTorqueCommand>& replayed,
                                   const std::map<std::uint64_t, std::int64_t>& replayed_sent_mono_ns);

}  // namespace adcs::replay
