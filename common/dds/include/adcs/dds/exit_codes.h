#pragma once
/// @file
/// The exit codes of the rig processes (plant_sim, controller, wheel_bridge), the exceptions
/// that select them, and RunMain, the one main body they share (deploy/README.md, "The node
/// harness and the exit codes"). deploy/hil and the rig tests rely on these values.
///
///   0    done: the run ended as asked (the scenario's end, --duration, or SIGINT/SIGTERM for
///        a process that runs until stopped)
///   1    error: a command line, configuration file or run-time failure (kExitUsage, the
///        code adcs::cli::Parse returns for a usage error, is the same value)
///   2    discovery timeout: the peer never appeared within --discovery-timeout
///   3    peer lost: the peer stopped answering (lockstep answer timeout)
///   4    stop watchdog: still running $ADCS_STOP_WATCHDOG_S after SIGINT/SIGTERM, before its
///        outputs were written (RunMain)
///   130  stopped by SIGINT/SIGTERM before the run was complete (plant_sim's scenario)

#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "adcs/common/cli_parse.h"

namespace adcs::dds {

inline constexpr int kExitDone = 0;
inline constexpr int kExitError = 1;
inline constexpr int kExitUsage = cli::kExitUsage;
inline constexpr int kExitDiscoveryTimeout = 2;
inline constexpr int kExitPeerLost = 3;
inline constexpr int kExitStopWatchdog = 4;
/// The stop watchdog's deadline after SIGINT/SIGTERM [s], when $ADCS_STOP_WATCHDOG_S is unset
/// (deploy/hil sets 0.8 of its stop grace): a process this late is hung, not slow.
inline constexpr double kDefaultStopWatchdogS = 20.0;
inline constexpr int kExitStopped = 130;

/// The peer did not appear within the discovery timeout (exit code 2).
struct DiscoveryTimeout : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The peer stopped answering (exit code 3). `peer` names it in the log line
/// ("plant_sim: controller lost: ...").
struct PeerLost : std::runtime_error {
  PeerLost(std::string who, const std::string& what)
      : std::runtime_error(what), peer(std::move(who)) {}
  std::string peer;
};

/// How a run that threw nothing ended.
enum class Outcome {
  kDone,     ///< as asked: exit 0
  kStopped,  ///< stopped by a signal before it was complete: exit 130
};

/// The exit code of an outcome.
int ExitCodeOf(Outcome outcome) noexcept;

/// The exit code of the exception being handled (call inside a catch block), after logging
/// "<process>: <what>" at error level (with "discovery timeout: " or "<peer> lost: " before
/// the message for those two).
int ExitCodeOfCurrentException(std::string_view process);

/// Tells the stop watchdog that this process's outputs (stats, trajectory, metrics) are
/// written and which exit code its run ends with: what is left is the DDS teardown, which the
/// watchdog may cut short with that code.
void OutputsWritten(int exit_code = kExitDone) noexcept;

/// The body of a rig process's main, after its command line was parsed: installs the
/// SIGINT/SIGTERM handlers, runs `run`, and maps its outcome or exception to the exit code.
/// The stop watchdog: a process still running $ADCS_STOP_WATCHDOG_S (kDefaultStopWatchdogS)
/// after SIGINT/SIGTERM logs its threads' kernel states (the DDS teardown has been seen to
/// hang inside user-mode Linux) and ends itself: with OutputsWritten()'s code once that was
/// called, else kExitStopWatchdog. A deploy/hil stop then never needs SIGKILL, and it says which.
int RunMain(std::string_view process, const std::function<Outcome()>& run);

}  // namespace adcs::dds
