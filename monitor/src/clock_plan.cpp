#include "adcs/monitor/clock_plan.h"

namespace adcs::monitor {

const char* Describe(ClockBasis basis) noexcept {
  switch (basis) {
    case ClockBasis::kSameHost: return "one host: CLOCK_MONOTONIC";
    case ClockBasis::kSynchronised: return "synchronised hosts: CLOCK_REALTIME";
    case ClockBasis::kEstimated: return "other hosts: offset estimated from round trips";
    case ClockBasis::kNone: return "other hosts, clocks not related: not comparable";
  }
  return "?";
}

std::string ClockPlan::HostOf(const std::string& process) const {
  if (const auto it = host_of.find(process); it != host_of.end()) return it->second;
  if (const auto it = host_of.find("monitor"); it != host_of.end()) return it->second;
  return "local";
}

ClockBasis ClockPlan::Between(const std::string& a, const std::string& b) const {
  if (HostOf(a) == HostOf(b)) return ClockBasis::kSameHost;
  return synchronised ? ClockBasis::kSynchronised : ClockBasis::kNone;
}

}  // namespace adcs::monitor
