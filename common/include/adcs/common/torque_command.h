#pragma once
/// @file
/// A wheel torque command as every receiver of adcs/wheel_torque_command holds it: plant_sim,
/// wheel_bridge's middleware-free core, and tests. No DDS here (the IDL sample is converted at
/// the process boundary: adcs/dds/received.h).

#include <array>
#include <cstdint>

namespace adcs {

/// The stamp a sample carried (the IDL's SourceStamp). seq 0: none.
struct Stamp {
  std::uint64_t seq{0};     ///< The writer's own sequence (>= 1 for a real sample).
  std::int64_t mono_ns{0};  ///< CLOCK_MONOTONIC at the writer when it was made [ns].
  std::int64_t real_ns{0};  ///< CLOCK_REALTIME at the writer when it was made [ns].
};

struct ReceivedTorqueCommand {
  /// Commanded torque T_w per wheel [N m], before any wheel limit; wheel k about body axis k.
  std::array<double, 3> wheel_torque_cmd_nm{};
  /// The controller's stamp.
  Stamp stamp{};
  /// The receiver's own strictly increasing order of accepted commands (>= 1). Unlike
  /// stamp.seq, it does not start again at 1 when a restarted controller does.
  std::uint64_t order{0};
  /// CLOCK_MONOTONIC here when it was accepted [ns].
  std::int64_t rx_mono_ns{0};
  /// The attitude sample it answers, and the seq of the rate sample it used (0: none).
  Stamp answers{};
  std::uint64_t rate_seq{0};
  /// CLOCK_MONOTONIC at the controller when the answered sample arrived [ns] (its clock).
  std::int64_t answers_rx_mono_ns{0};
  /// The law's sliding variable S when it was computed.
  std::array<double, 3> sliding_variable{};
  /// Made in safe mode (zero torque).
  bool safe_mode{false};
};

}  // namespace adcs
