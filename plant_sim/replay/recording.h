#pragma once
/// @file
/// A lockstep recording (deploy/hil run --record: recording.mcap) read back for replay: the
/// sensor sets of one satellite in recorded order and the commands its controller answered
/// them with, decoded from their CDR bytes; and the comparison of replayed commands with them.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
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

}  // namespace adcs::replay
