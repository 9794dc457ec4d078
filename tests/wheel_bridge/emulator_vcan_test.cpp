#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

#include "adcs/rt/clock.h"
#include "adcs/wheel/core/bridge_core.h"
#include "adcs/wheel/emulator/emulator_config.h"
#include "adcs/wheel/emulator/emulator_report.h"
#include "adcs/wheel/emulator/wheel_emulator.h"
#include "adcs/wheel/protocol/codec.h"
#include "adcs/wheel/protocol/signal_table.h"
#include "vcan_peer.h"

namespace adcs::wheel {
namespace {

constexpr std::int64_t kPeriod_ns = 1'000'000;

// An emulator config file: 1 ms step and motion frames, health every 10 ms, plus `faults`.
std::string WriteEmulatorConfig(const std::string& profile, const std::string& faults) {
  const std::string path = test::TempPath(".yaml");
  std::ofstream(path) << "wheel_emulator:\n"
                         "  interface: vcan0\n"
                         "  profile: " ADCS_DEPLOY_DIR "/wheels/" << profile << "\n"
                         "  step_s: 0.001\n"
                         "  motion_period_s: 0.001\n"
                         "  health_period_s: 0.01\n"
                         "  command_timeout_s: 0.05\n"
                      << "faults: " << faults << "\n";
  return path;
}

// Starts wheel_emulator for duration_s (SCHED_OTHER: the guest may have one CPU).
std::unique_ptr<test::Child> StartEmulator(const std::string& config, double duration_s,
                                           const std::string& log) {
  auto child = std::make_unique<test::Child>(std::vector<std::string>{ADCS_WHEEL_EMULATOR, "--config", config, "--priority", "0", "--duration",
                     std::to_string(duration_s)},
      log);
  // Ready once its telemetry is on the bus: its socket is bound before its loop starts.
  CanSocketOptions o{};
  o.filters = {can_filter{kWheelMotionMsg.base_id, 0x7E0U}};
  CanSocket probe(o);
  ReceivedFrame rx{};
  EXPECT_EQ(probe.ReceiveFor(rx, std::chrono::seconds(10)), ReceiveStatus::kFrame)
      << "wheel_emulator sent nothing within 10 s";
  return child;
}

CanSocketOptions BridgeSocket() {
  CanSocketOptions o{};
  o.filters = {can_filter{kWheelMotionMsg.base_id, 0x7E0U}};
  return o;
}

// Runs the bridge core in real time at 1 kHz for `cycles`, commanding (t, -t, 0) N m.
void RunBridge(BridgeCore& core, CanSocket& socket, int cycles, double torque_nm,
               bool command = true) {
  std::int64_t next = rt::NowNs();
  static std::uint64_t seq = 1;
  for (int i = 0; i < cycles; ++i) {
    rt::SleepUntil(next);
    const std::int64_t now = rt::NowNs();
    if (command) {
      core.OnCommand(ReceivedTorqueCommand{{torque_nm, -torque_nm, 0.0}, {0, now, 0}, seq++}, now);
    }
    core.RunCycle(socket, now);
    next += kPeriod_ns;
  }
}

// Runs the bridge in chunks of 100 cycles until done() holds, for at most 20 s of wall time:
// inside user-mode Linux the emulator runs slower than the wall clock, so conditions on
// emulator time are waited for, never timed.
template <class Done>
bool RunBridgeUntil(BridgeCore& core, CanSocket& socket, double torque_nm, bool command, Done done) {
  for (int chunk = 0; chunk < 200; ++chunk) {
    RunBridge(core, socket, 100, torque_nm, command);
    if (done()) return true;
  }
  return false;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The key=value counters of the emulator's end-of-run summary (DescribeRun), from its log.
std::map<std::string, std::uint64_t> EmulatorSummary(const std::string& log) {
  std::map<std::string, std::uint64_t> values;
  const auto at = log.rfind("wheel_emulator: cycles=");
  if (at == std::string::npos) return values;
  std::istringstream line(log.substr(at + 16, log.find('\n', at) - at - 16));
  std::string token;
  while (line >> token) {
    const auto eq = token.find('=');
    if (eq != std::string::npos) values[token.substr(0, eq)] = std::stoull(token.substr(eq + 1));
  }
  return values;
}

// What a capture of one id saw of the frames its sender numbered 0, 1, 2, ... (the 8-bit
// counter, data[6], counts from 0 per id and steps by 1 per frame built).
struct CounterGaps {
  std::uint64_t seen{0};
  std::uint64_t gaps{0};  ///< Frames missing before, between and after those seen.
};

// `built` frames numbered 0 .. built - 1 (mod 256); gaps counted mod 256: exact while fewer
// than 256 frames in a row are missing. A repeated frame shows as a gap of 255, and so does
// the end of the run after a number the sender skipped: seen + gaps then exceeds built by 256.
CounterGaps CountGaps(const std::vector<can_frame>& frames, std::uint64_t built) {
  CounterGaps g;
  std::uint8_t next = 0;  // the number of the next frame built
  for (const can_frame& f : frames) {
    g.gaps += static_cast<std::uint8_t>(f.data[6] - next);
    next = static_cast<std::uint8_t>(f.data[6] + 1);
    ++g.seen;
  }
  g.gaps += static_cast<std::uint8_t>(static_cast<std::uint8_t>(built) - next);
  return g;
}

TEST(WheelEmulatorVcanTest, TelemetryOnTheBusMatchesTheTable) {
  // GIVEN wheel_emulator running on vcan0 and candump -L listening
  test::Candump dump(test::TempPath(".log"));
  const std::string log = test::TempPath(".txt");
  const auto emulator = StartEmulator(WriteEmulatorConfig("torque_mode.yaml", "{}"), 0.25, log);
  // WHEN it runs 0.25 s on its own (250 frames per motion id: fewer than the 8-bit counter's
  // 256, so a counter gap is never ambiguous, however many frames a capture loses)
  EXPECT_EQ(emulator->Wait(), 0) << ReadFile(log);
  const auto frames = dump.Finish();
  // THEN the emulator built, per wheel, a motion frame each cycle and a health frame every 10th
  // (the config's 1 ms and 10 ms on its 1 ms step), and sent or was refused each one once
  const auto summary = EmulatorSummary(ReadFile(log));
  ASSERT_TRUE(summary.count("cycles") && summary.count("telemetry_sent") &&
              summary.count("telemetry_send_failed")) << ReadFile(log);
  const std::uint64_t cycles = summary.at("cycles");
  const std::uint64_t built_motion = cycles;
  const std::uint64_t built_health = (cycles + 9) / 10;
  ASSERT_LT(built_motion, 256U) << "counter gaps would be ambiguous";
  EXPECT_EQ(summary.at("telemetry_sent") + summary.at("telemetry_send_failed"),
            kWheelCount * (built_motion + built_health)) << ReadFile(log);
  // AND candump saw motion and health frames of all three wheels with valid CRCs and in-range
  // values. A capture inside the guest can lose frames on a loaded machine (candump starved
  // until its socket buffer overflows, one id more than another), so the counters are checked
  // against the sender's totals: per id, the frames seen plus the gaps in their counters make
  // exactly the frames the emulator built (a refused send leaves a gap too; the summary shows
  // how many). At least a fifth of each id's frames must be seen, or the capture checks too
  // little: a starved candump still keeps far more (about half of one id in the worst loaded
  // run measured, 0 to 7 % lost in most).
  // The wheels report their watchdog (no commands) and 25 °C.
  std::map<canid_t, std::vector<can_frame>> by_id;
  for (const auto& d : frames) by_id[d.frame.can_id].push_back(d.frame);
  for (int k = 0; k < kWheelCount; ++k) {
    for (const MessageSpec* msg : {&kWheelMotionMsg, &kWheelHealthMsg}) {
      const auto& list = by_id[msg->base_id + static_cast<canid_t>(k)];
      const std::uint64_t built = msg == &kWheelMotionMsg ? built_motion : built_health;
      ASSERT_GE(5 * list.size(), built) << msg->name << k << ": " << list.size() << " of " << built;
      for (std::size_t i = 0; i < list.size(); ++i) {
        const auto d = DecodeTelemetry(list[i]);
        ASSERT_TRUE(d.ok()) << msg->name << k << " frame " << i << ": " << ToString(d.status);
      }
      const CounterGaps g = CountGaps(list, built);
      EXPECT_EQ(g.seen + g.gaps, built) << msg->name << k << ": " << g.seen << " seen, " << g.gaps
                                        << " missing; " << ReadFile(log);
      if (msg == &kWheelHealthMsg) {
        const auto h = std::get<WheelHealth>(DecodeTelemetry(list.back()).value);
        EXPECT_TRUE(h.status.watchdog_tripped);
        EXPECT_TRUE(h.status.enabled);
        EXPECT_EQ(h.temperature_degc, 25);
      }
    }
  }
}

TEST(WheelEmulatorVcanTest, BridgeAndEmulatorCloseTheTorqueLoop) {
  // GIVEN the emulator (torque mode, τw = 0.1 s) and a bridge core on vcan0
  const std::string log = test::TempPath(".txt");
  const auto emulator = StartEmulator(WriteEmulatorConfig("torque_mode.yaml", "{}"), 5.0, log);
  CanSocket socket(BridgeSocket());
  BridgeCore core(BridgeCoreConfig{}, WheelProfile{}, rt::NowNs());
  // WHEN the bridge commands (+0.5, -0.5, 0) N m until wheel 0's torque passed 0.2 N m, with
  // every wheel fresh and wheel 0's watchdog held off (waited for: a stall of the guest can leave
  // a wheel silent, or the commands late, for a moment)
  const auto& w = core.telemetry().wheels;
  ASSERT_TRUE(RunBridgeUntil(core, socket, 0.5, true, [&] {
    return w[0].torque_nm > 0.2 && w[1].torque_nm < -0.2 && w[0].fresh && w[1].fresh &&
           w[2].fresh && !w[0].status.watchdog_tripped;
  })) << w[0].torque_nm;
  // THEN the wheels' measured torque rose towards the command with the right signs, the
  // speeds integrate it, and nothing was rejected
  ASSERT_TRUE(w[0].fresh && w[1].fresh && w[2].fresh);
  EXPECT_GT(w[0].torque_nm, 0.2);
  EXPECT_LE(w[0].torque_nm, 0.5 + 1e-4);
  EXPECT_LT(w[1].torque_nm, -0.2);
  EXPECT_NEAR(w[2].torque_nm, 0.0, 1e-4);
  EXPECT_GT(w[0].speed_radps, 0.0);
  EXPECT_LT(w[1].speed_radps, 0.0);
  EXPECT_NEAR(w[0].momentum_nms, WheelProfile{}.rotor_inertia_kgm2 * w[0].speed_radps, 1e-9);
  EXPECT_FALSE(w[0].status.watchdog_tripped);
  EXPECT_EQ(core.telemetry().rejected_total(), 0U);
  // WHEN the commands stop THEN the bridge's failsafe zeros reach the wheels and their torque
  // decays towards zero
  EXPECT_TRUE(RunBridgeUntil(core, socket, 0.0, false, [&] {
    return std::abs(w[0].torque_nm) < 0.05;
  })) << w[0].torque_nm;
  EXPECT_TRUE(core.status().failsafe);
  EXPECT_EQ(emulator->Stop(SIGTERM), 0) << ReadFile(log);
  EXPECT_NE(ReadFile(log).find("rejected_bad_crc=0"), std::string::npos) << ReadFile(log);
}

TEST(WheelEmulatorVcanTest, SpeedModeWheelFollowsTorqueAsSpeedSteps) {
  // GIVEN a speed-mode emulator and bridge (Δω = T·dt / I_w per cycle)
  const std::string log = test::TempPath(".txt");
  const auto emulator = StartEmulator(WriteEmulatorConfig("speed_mode.yaml", "{}"), 5.0, log);
  CanSocket socket(BridgeSocket());
  WheelProfile profile{};
  profile.mode = WheelMode::kSpeed;
  BridgeCore core(BridgeCoreConfig{}, profile, rt::NowNs());
  // WHEN the bridge commands (+0.3, -0.3, 0) N m
  // THEN the wheels accelerate in the commanded directions past ±100 rad/s, their torque has
  // the sign of the command, and the speed references lead the speeds. The torque, ∝ ω_ref − ω,
  // follows how fast the bridge's references ramp in the wheels' time: a stalled bridge lets it
  // sag for a moment, so the whole condition is waited for, not sampled once.
  const auto& w = core.telemetry().wheels;
  ASSERT_TRUE(RunBridgeUntil(core, socket, 0.3, true, [&] {
    return w[0].speed_radps > 100.0 && w[1].speed_radps < -100.0 && w[0].torque_nm > 0.05 &&
           w[1].torque_nm < -0.05;
  })) << w[0].speed_radps << " rad/s, " << w[0].torque_nm << " N m";
  EXPECT_GT(w[0].torque_nm, 0.05);
  EXPECT_LT(w[1].torque_nm, -0.05);
  EXPECT_TRUE(w[0].status.speed_mode);
  EXPECT_GT(core.encoder().speed_refs()[0], w[0].speed_radps);
  EXPECT_EQ(emulator->Stop(SIGTERM), 0) << ReadFile(log);
  EXPECT_NE(ReadFile(log).find("wrong_mode=0"), std::string::npos) << ReadFile(log);
}

TEST(WheelEmulatorVcanTest, InjectedFaultsAreSeenByTheBridge) {
  // GIVEN an emulator injecting drop (wheel 0), delay (wheel 0), bad CRC and repeat (wheel 2),
  // a stuck wheel 1, and silence of all wheels from 1.2 s
  const std::string faults =
      "{drop: {wheel: 0, every_n: 10}, delay: {wheel: 0, every_n: 25, delay_s: 0.005}, "
      "bad_crc: {wheel: 2, every_n: 20}, repeat: {wheel: 2, every_n: 30}, "
      "stuck: {wheel: 1}, silence: {start_s: 1.2}}";
  const std::string log = test::TempPath(".txt");
  const auto emulator = StartEmulator(WriteEmulatorConfig("torque_mode.yaml", faults), 5.0, log);
  CanSocket socket(BridgeSocket());
  BridgeCoreConfig config{};
  config.telemetry_timeout_ns = 100'000'000;
  BridgeCore core(config, WheelProfile{}, rt::NowNs());
  // WHEN the bridge runs while the wheels talk
  // THEN lost frames, bad CRCs, repeated and stale counters are counted and dropped, and the
  // stuck wheel reports Stuck and Fault with zero speed
  const WheelTelemetrySet& t = core.telemetry();
  ASSERT_TRUE(RunBridgeUntil(core, socket, 0.2, true, [&] {
    return t.wheels[0].lost_frames > 0 && t.rejected_count(FrameStatus::kStaleCounter) > 0 &&
           t.rejected_count(FrameStatus::kBadCrc) > 0 &&
           t.rejected_count(FrameStatus::kRepeatedCounter) > 0 && t.wheels[1].status.stuck;
  }));
  EXPECT_GT(t.wheels[0].lost_frames, 0U);
  EXPECT_GT(t.rejected_count(FrameStatus::kStaleCounter), 0U);
  EXPECT_GT(t.rejected_count(FrameStatus::kBadCrc), 0U);
  EXPECT_GT(t.rejected_count(FrameStatus::kRepeatedCounter), 0U);
  EXPECT_TRUE(t.wheels[1].status.stuck);
  EXPECT_TRUE(t.wheels[1].status.fault);
  EXPECT_EQ(t.wheels[1].speed_radps, 0.0);
  // The emulator drops none of wheel 1's frames, so it can lose only what the bridge's own
  // socket missed on a loaded machine, which hits every wheel alike; wheel 0 loses that too,
  // plus every 10th frame by design.
  EXPECT_LT(t.wheels[1].lost_frames, t.wheels[0].lost_frames);
  // WHEN the silence starts (emulator time 1.2 s) THEN every wheel times out
  EXPECT_TRUE(RunBridgeUntil(core, socket, 0.2, true, [&] {
    return !t.wheels[0].fresh && !t.wheels[1].fresh && !t.wheels[2].fresh;
  }));
  for (int k = 0; k < kWheelCount; ++k) {
    EXPECT_FALSE(t.wheels[static_cast<std::size_t>(k)].fresh) << k;
    EXPECT_GE(t.wheels[static_cast<std::size_t>(k)].timeouts, 1U) << k;
  }
  EXPECT_EQ(emulator->Stop(SIGTERM), 0) << ReadFile(log);
}

TEST(WheelEmulatorVcanTest, EmulatorCountsBadCommandFrames) {
  // GIVEN a running emulator WHEN cansend gives wheel 0 a command with a bad CRC and one of
  // the wrong length
  const std::string log = test::TempPath(".txt");
  const auto emulator = StartEmulator(WriteEmulatorConfig("torque_mode.yaml", "{}"), 5.0, log);
  can_frame bad = EncodeTorqueCommand(TorqueCommand{0, 0.5, false}, 0);
  bad.data[7] ^= 1;
  can_frame short_frame = EncodeTorqueCommand(TorqueCommand{0, 0.5, false}, 1);
  short_frame.len = 4;
  ASSERT_EQ(test::CanSend(bad), 0);
  ASSERT_EQ(test::CanSend(short_frame), 0);
  // THEN wheel 0's health frames report 2 rejected commands, and the emulator's summary too
  CanSocket socket(BridgeSocket());
  BridgeCore core(BridgeCoreConfig{}, WheelProfile{}, rt::NowNs());
  EXPECT_TRUE(RunBridgeUntil(core, socket, 0.0, false, [&] {
    return core.telemetry().wheels[0].wheel_rx_errors == 2;
  })) << int{core.telemetry().wheels[0].wheel_rx_errors};
  EXPECT_EQ(emulator->Stop(SIGTERM), 0);
  const std::string summary = ReadFile(log);
  EXPECT_NE(summary.find("rejected_bad_crc=1"), std::string::npos) << summary;
  EXPECT_NE(summary.find("rejected_wrong_length=1"), std::string::npos) << summary;
}

TEST(WheelEmulatorVcanTest, LockstepHandlesEveryFrameOfALongBurst) {
  // GIVEN a lockstep emulator's socket with 100 command frames for wheel 0 queued, more than
  // the 64 one cycle reads (a 65th frame read and dropped once stalled a lockstep rig)
  CanSocketOptions options{};
  options.filters = EmulatorFilters();
  options.receive_buffer_bytes = 1 << 20;
  CanSocket socket(options);
  WheelEmulator emulator(LoadEmulatorConfig(WriteEmulatorConfig("torque_mode.yaml", "{}")));
  CanSocket sender(BridgeSocket());
  for (int i = 0; i < 100; ++i) {
    ASSERT_EQ(sender.Send(EncodeTorqueCommand(TorqueCommand{0, 0.01, false},
                                              static_cast<std::uint8_t>(i))),
              SendStatus::kSent);
  }
  // WHEN lockstep cycles run until one finds nothing queued
  for (int cycle = 0; cycle < 10 && emulator.counters().lockstep_idle == 0; ++cycle) {
    emulator.LockstepCycle(socket, 50'000'000, 10);
  }
  // THEN every frame read was handled, every command accepted and its wheel stepped once
  EXPECT_EQ(socket.counters().received, 100U);
  EXPECT_EQ(emulator.counters().frames_handled, 100U);
  EXPECT_EQ(emulator.counters().commands_accepted, 100U);
  EXPECT_EQ(emulator.counters().lockstep_steps, 100U);
  EXPECT_EQ(emulator.counters().lockstep_idle, 1U);
}

}  // namespace
}  // namespace adcs::wheel
