#pragma once
/// @file
/// The DBC text (Vector CANdb++ format; read by canmatrix in vcan.dbc_interop) of the
/// wheel protocol, generated from signal_table.h. deploy/can/adcs_wheels.dbc is this text; the
/// test DbcTest.CommittedFileMatchesTable keeps the two identical.

#include <string>

namespace adcs::wheel {

/// The complete DBC file: nodes Bridge, Wheel0..Wheel2; one BO_ per message instance (wheel k
/// at base id + k) with its SG_ lines, comments and GenMsgCycleTime attributes. Deterministic.
std::string GenerateDbc();

/// The same table as Markdown (one row per signal), for wheel_bridge/README.md.
std::string GenerateMarkdownTable();

}  // namespace adcs::wheel
