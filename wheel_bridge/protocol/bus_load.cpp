#include "adcs/wheel/protocol/bus_load.h"

#include "adcs/wheel/protocol/signal_table.h"

namespace adcs::wheel {

BusLoad WheelBusLoad(double rate_hz, double bitrate_bps) {
  BusLoad load{};
  // One command message per wheel is active (torque or speed, by profile): count TorqueCommand.
  for (const MessageSpec* msg : {&kBridgeHeartbeatMsg, &kTorqueCommandMsg, &kWheelMotionMsg,
                                 &kWheelHealthMsg}) {
    const double per_instance_hz =
        msg->cycle_time_ms <= 1 ? rate_hz : 1000.0 / static_cast<double>(msg->cycle_time_ms);
    const double hz = per_instance_hz * msg->instances;
    load.frames_per_s += hz;
    load.nominal_bits_per_s += hz * ClassicFrameBits(msg->dlc, false);
    load.worst_bits_per_s += hz * ClassicFrameBits(msg->dlc, true);
  }
  load.nominal_fraction = load.nominal_bits_per_s / bitrate_bps;
  load.worst_fraction = load.worst_bits_per_s / bitrate_bps;
  return load;
}

}  // namespace adcs::wheel
