#include "adcs/dds/exit_codes.h"

#include <spdlog/spdlog.h>

#include <exception>

#include "adcs/rt/stop_signal.h"

namespace adcs::dds {

int ExitCodeOf(Outcome outcome) noexcept {
  return outcome == Outcome::kStopped ? kExitStopped : kExitDone;
}

int ExitCodeOfCurrentException(std::string_view process) {
  try {
    throw;
  } catch (const DiscoveryTimeout& e) {
    spdlog::error("{}: discovery timeout: {}", process, e.what());
    return kExitDiscoveryTimeout;
  } catch (const PeerLost& e) {
    spdlog::error("{}: {} lost: {}", process, e.peer, e.what());
    return kExitPeerLost;
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", process, e.what());
    return kExitError;
  } catch (...) {
    spdlog::error("{}: unknown exception", process);
    return kExitError;
  }
}

int RunMain(std::string_view process, const std::function<Outcome()>& run) {
  rt::InstallStopHandlers();
  try {
    return ExitCodeOf(run());
  } catch (...) {
    return ExitCodeOfCurrentException(process);
  }
}

}  // namespace adcs::dds
