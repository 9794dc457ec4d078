#pragma once
/// @file
/// The command-line options every rig process shares (DDS, RT, logging), declared once.

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

#include "adcs/dds/participant.h"
#include "adcs/idl/topics.h"
#include "adcs/rt/rt_setup.h"

namespace adcs::dds {

/// Clock modes of the rig: paced by the wall clock, or one control period per answered step.
enum class ClockMode { kRealtime, kLockstep };

struct RigOptions {
  /// Empty: $ADCS_QOS_PROFILE, else deploy/qos/adcs_qos.xml above the executable.
  std::string qos_file;
  /// Fast DDS threads at SCHED_FIFO 60: below the plant (70) and controller (80) loops, above
  /// everything SCHED_OTHER, so a loaded machine cannot starve the receive path.
  ParticipantOptions participant{0, adcs::idl::qos::kUdpLoopback, "adcs", 60};
  std::uint32_t satellite_id{1};
  ClockMode clock{ClockMode::kRealtime};
  /// Sensor and control rate [Hz], 50..1000 (the QoS deadlines are sized for this range).
  double rate_hz{100.0};
  /// How long to wait for the peer process to appear [s].
  double discovery_timeout_s{10.0};
  rt::RtOptions rt;
  std::string log_level{"info"};
  /// DDS Security (deploy/security/README.md): the folder deploy/security/make-pki.sh made;
  /// empty (the default): security off.
  std::string security_dir;
  /// The identity in security_dir; empty: the process's own name (plant_sim, controller,
  /// wheel_bridge).
  std::string security_role;
};

/// Adds --qos, --transport, --domain, --satellite, --clock, --rate-hz, --discovery-timeout,
/// --priority, --dds-priority, --cpu, --fair-slice-ns, --no-mlock, --require-rt, --log-level,
/// --security-dir, --security-role to app.
void AddRigOptions(CLI::App& app, RigOptions& options);

/// Applies --log-level, resolves and loads the QoS file and checks its control-loop deadlines
/// against --rate-hz (throws with a clear message when it is missing, cannot be parsed, or a
/// deadline is under two periods). Returns the path loaded.
std::string SetUpRig(const RigOptions& options);

/// The participant options to use: those given, in --satellite's partition
/// (SatellitePartition), with thread_priority capped below the loop's
/// SCHED_FIFO priority (0 when the loop runs SCHED_OTHER: DDS never above the loop), and with
/// --security-dir the security files of --security-role (default: `name`).
ParticipantOptions EffectiveParticipant(const RigOptions& options, const std::string& name);

}  // namespace adcs::dds
