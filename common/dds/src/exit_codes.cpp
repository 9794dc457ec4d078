#include "adcs/dds/exit_codes.h"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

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

namespace {

// The exit code OutputsWritten() named; -1 while the outputs are not written.
std::atomic<int>& OutputsWrittenCode() noexcept {
  static std::atomic<int> code{-1};
  return code;
}

double StopWatchdogS() {
  const char* env = std::getenv("ADCS_STOP_WATCHDOG_S");
  if (env == nullptr || *env == '\0') return kDefaultStopWatchdogS;
  char* end = nullptr;
  const double s = std::strtod(env, &end);
  if (end == env || *end != '\0' || !(s > 0.0)) {
    throw std::runtime_error(std::string("ADCS_STOP_WATCHDOG_S must be a positive number of "
                                         "seconds, not '") + env + "'");
  }
  return s;
}

// "tid comm state wchan syscall" of every thread of this process, from /proc/self/task.
std::string ThreadStates() {
  namespace fs = std::filesystem;
  const auto first_line = [](const fs::path& p) {
    std::ifstream in(p);
    std::string line;
    std::getline(in, line);
    return line;
  };
  std::string out;
  std::error_code ec;
  for (const auto& task : fs::directory_iterator("/proc/self/task", ec)) {
    const std::string stat = first_line(task.path() / "stat");
    const auto close = stat.rfind(')');
    const std::string state = close != std::string::npos && close + 2 < stat.size()
                                  ? stat.substr(close + 2, 1) : "?";
    const std::string syscall = first_line(task.path() / "syscall");
    out += fmt::format("\n  {} {} {} wchan={} syscall={}", task.path().filename().string(),
                       first_line(task.path() / "comm"), state,
                       first_line(task.path() / "wchan"), syscall.substr(0, syscall.find(' ')));
  }
  return out;
}

// Armed while RunMain runs: its run (the node, its destruction included) is what it watches.
struct Watch {
  std::atomic<bool> done{false};
};

// Waits for a stop request, then gives the process the deadline to end by itself.
void WatchStop(const std::string& process, double deadline_s, const std::shared_ptr<Watch>& watch) {
  while (!rt::StopRequested().load(std::memory_order_relaxed)) {
    if (watch->done.load(std::memory_order_acquire)) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(deadline_s);
  while (std::chrono::steady_clock::now() < end) {
    if (watch->done.load(std::memory_order_acquire)) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (watch->done.load(std::memory_order_acquire)) return;
  const int code = OutputsWrittenCode().load(std::memory_order_acquire);
  spdlog::warn("{}: stop watchdog: still running {:.1f} s after SIG{}; {}. Its threads (tid, "
               "name, state, kernel wait channel, system call):{}", process, deadline_s,
               rt::StopSignal().load() == SIGINT ? "INT" : "TERM",
               code >= 0 ? fmt::format("its outputs are written, so it exits {} without the rest "
                                       "of its teardown", code)
                         : std::string("its outputs are not written: exit code 4"),
               ThreadStates());
  spdlog::default_logger()->flush();
  std::_Exit(code >= 0 ? code : kExitStopWatchdog);
}

}  // namespace

void OutputsWritten(int exit_code) noexcept {
  OutputsWrittenCode().store(exit_code, std::memory_order_release);
}

int RunMain(std::string_view process, const std::function<Outcome()>& run) {
  rt::InstallStopHandlers();
  const auto watch = std::make_shared<Watch>();
  struct Disarm {
    std::shared_ptr<Watch> watch;
    ~Disarm() { watch->done.store(true, std::memory_order_release); }
  } disarm{watch};
  try {
    std::thread(WatchStop, std::string(process), StopWatchdogS(), watch).detach();
    return ExitCodeOf(run());
  } catch (...) {
    return ExitCodeOfCurrentException(process);
  }
}

}  // namespace adcs::dds
