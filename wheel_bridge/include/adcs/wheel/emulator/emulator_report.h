#pragma once
/// @file
/// The emulator's end-of-run summary, logged after the loop (never inside it).

#include <string>

#include "adcs/wheel/can/can_socket.h"
#include "adcs/wheel/emulator/wheel_emulator.h"

namespace adcs::wheel {

/// One line: cycles, commands accepted/rejected by reason, faults injected, socket counters
/// (with the frames the kernel dropped for a full receive queue).
std::string DescribeRun(const WheelEmulator& emulator, const CanSocket& socket);

/// The CAN_RAW filters of the emulator: bridge heartbeat and the command ids (0x0F0..0x11F).
std::vector<can_filter> EmulatorFilters();

}  // namespace adcs::wheel
