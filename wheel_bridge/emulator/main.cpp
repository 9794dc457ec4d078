// wheel_emulator: three simulated reaction wheels on a CAN interface, speaking a wheel profile.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <csignal>
#include <cmath>

#include "adcs/common/cli_parse.h"
#include "adcs/rt/cyclic_loop.h"
#include "adcs/wheel/emulator/emulator_report.h"
#include "adcs/wheel/profile/wheel_profile.h"

namespace {
std::atomic<adcs::rt::CyclicLoop*> g_loop{nullptr};
void OnSignal(int) {
  if (auto* loop = g_loop.load()) loop->RequestStop();
}
std::atomic<bool> g_stop{false};
void OnLockstepSignal(int) { g_stop = true; }

// Lockstep: paced by the command frames until SIGINT/SIGTERM. Returns the exit code.
int RunLockstep(const adcs::wheel::EmulatorConfig& config, adcs::wheel::CanSocket& socket,
                adcs::wheel::WheelEmulator& emulator, double rate_hz) {
  const double steps = 1.0 / (rate_hz * config.step_s);
  if (std::abs(steps - std::round(steps)) > 1e-6 || steps < 1.0) {
    spdlog::error("wheel_emulator: --rate-hz {}: the control period is not a whole number of "
                  "emulator steps of {} s (step_s in the config)", rate_hz, config.step_s);
    return 1;
  }
  // Idle repeats: often enough that a bridge sees the wheels present within a second, rare
  // enough not to wake the bridge during a slow step.
  constexpr std::int64_t kIdle_ns = 100'000'000;
  spdlog::info("wheel_emulator: lockstep, {} step(s) of {} s per command frame",
               std::llround(steps), config.step_s);
  std::signal(SIGINT, OnLockstepSignal);
  std::signal(SIGTERM, OnLockstepSignal);
  while (!g_stop.load()) {
    emulator.LockstepCycle(socket, kIdle_ns, static_cast<std::uint64_t>(std::llround(steps)));
  }
  spdlog::info("wheel_emulator: {}", adcs::wheel::DescribeRun(emulator, socket));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"wheel_emulator: three simulated reaction wheels on SocketCAN (see "
               "wheel_bridge/README.md, 'wheel_emulator')"};
  std::string config_path{"deploy/wheels/emulator.yaml"};
  std::string interface;
  std::string profile_path;
  double duration_s{0.0};
  std::string clock{"realtime"};
  double rate_hz{100.0};
  adcs::rt::RtOptions rt{};
  rt.lock_memory = false;
  app.add_option("-c,--config", config_path, "Emulator YAML")->capture_default_str();
  app.add_option("-i,--interface", interface, "CAN interface (overrides the config)");
  app.add_option("-p,--profile", profile_path, "Wheel profile YAML (overrides the config)");
  app.add_option("-d,--duration", duration_s, "Run time [s]; 0 = until SIGINT/SIGTERM")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--clock", clock,
                 "realtime: a loop at step_s; lockstep: each command frame advances its wheel "
                 "by one control period (1 / --rate-hz), then the wheel answers")
      ->check(CLI::IsMember({"realtime", "lockstep"}))->capture_default_str();
  app.add_option("--rate-hz", rate_hz, "lockstep: the control rate the commands come at [Hz]")
      ->check(CLI::Range(1.0, 10000.0))->capture_default_str();
  app.add_option("--priority", rt.fifo_priority, "SCHED_FIFO priority, 0 = SCHED_OTHER")
      ->check(CLI::Range(0, 99))->capture_default_str();
  app.add_option("--cpu", rt.cpu, "CPU to pin the loop to, -1 = none")->capture_default_str();
  app.add_flag("--lock-memory", rt.lock_memory, "mlockall before the loop");
  app.add_flag("--require-rt", rt.require_rt, "Fail instead of warning when RT set-up is refused");
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;

  try {
    adcs::wheel::EmulatorConfig config = adcs::wheel::LoadEmulatorConfig(config_path);
    if (!interface.empty()) config.interface = interface;
    if (!profile_path.empty()) {
      config.profile_path = profile_path;
      config.profile = adcs::wheel::LoadWheelProfile(profile_path);
    }
    adcs::wheel::CanSocketOptions options{};
    options.interface = config.interface;
    options.filters = adcs::wheel::EmulatorFilters();
    adcs::wheel::CanSocket socket(options);
    adcs::wheel::WheelEmulator emulator(config);
    spdlog::info("wheel_emulator: {} profile '{}' ({} mode), step {} s, motion every {} s, "
                 "health every {} s", config.interface, config.profile.name,
                 adcs::wheel::ToString(config.profile.mode), config.step_s,
                 config.motion_period_s, config.health_period_s);

    const auto cycles = static_cast<std::uint64_t>(std::llround(duration_s / config.step_s));
    if (clock == "lockstep") return RunLockstep(config, socket, emulator, rate_hz);
    adcs::rt::CyclicLoop loop(std::llround(config.step_s * 1e9), rt);
    g_loop = &loop;
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    const adcs::rt::RtReport report = loop.Start([&](std::int64_t) {
      emulator.Cycle(socket);
      return cycles > 0 && emulator.counters().cycles >= cycles;
    });
    spdlog::info("wheel_emulator: loop running ({})", report.Describe());
    loop.Join();
    g_loop = nullptr;
    spdlog::info("wheel_emulator: {}", adcs::wheel::DescribeRun(emulator, socket));
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("wheel_emulator: {}", e.what());
    return 1;
  }
}
