#pragma once
/// @file
/// Which host each rig process runs on, and whether the hosts' clocks are synchronised: what
/// the monitor needs to know before it subtracts two stamps. CLOCK_MONOTONIC stamps compare
/// only between processes of one host; CLOCK_REALTIME ones also across hosts that chrony or
/// linuxptp keep in step (the rig file's clocks.synchronised).

#include <cstdint>
#include <map>
#include <string>

namespace adcs::monitor {

/// How two processes' stamps compare.
enum class ClockBasis : std::uint8_t {
  kSameHost,      ///< one host: CLOCK_MONOTONIC differences are exact
  kSynchronised,  ///< hosts with synchronised CLOCK_REALTIME: its differences are latencies
  kEstimated,     ///< other hosts, offset estimated from round trips (LoopClocks)
  kNone,          ///< other hosts, nothing relates their clocks: no one-way figure
};

const char* Describe(ClockBasis basis) noexcept;

struct ClockPlan {
  /// Process ("plant_sim", "controller", "wheel_bridge", "monitor") → host; a process not
  /// named runs on the monitor's host. Empty: everything on one host.
  std::map<std::string, std::string> host_of;
  bool synchronised{false};

  std::string HostOf(const std::string& process) const;
  /// kSameHost, kSynchronised or kNone (kEstimated only where a round trip exists: LoopClocks).
  ClockBasis Between(const std::string& a, const std::string& b) const;
};

}  // namespace adcs::monitor
