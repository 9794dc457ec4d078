// The wheel_bridge process with real Fast DDS (domain 140, UDPv4 loopback), a real
// wheel_emulator process, can-utils and a babbling CAN socket on vcan0.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <memory>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

#include "adcs/dds/endpoints.h"
#include "adcs/dds/qos_file.h"
#include "adcs/idl/topics.h"
#include "adcs/rt/clock.h"
#include "adcs/wheel/can/can_socket.h"
#include "adcs/wheel/core/telemetry_receiver.h"
#include "adcs/wheel/protocol/codec.h"
#include "adcs/wheel/protocol/signal_table.h"
#include "vcan_peer.h"

namespace adcs::wheel {
namespace {

constexpr std::uint32_t kDomain = 140;
constexpr auto kDiscovery = std::chrono::seconds(10);

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The test's own DDS side: the controller's command writer and a telemetry reader.
class FakeController {
 public:
  FakeController() {
    dds::LoadQosFile(ADCS_DEPLOY_DIR "/qos/adcs_qos.xml");
    participant_ = std::make_unique<dds::Participant>(
        dds::ParticipantOptions{kDomain, adcs::idl::qos::kUdpLoopback, "test_controller"});
    writer_ = std::make_unique<dds::Writer<adcs::msg::WheelTorqueCommandPubSubType>>(
        *participant_, idl::kWheelTorqueCommandTopic, adcs::idl::qos::kRtCommandWriter);
    reader_ = std::make_unique<dds::Reader<adcs::msg::WheelTelemetryPubSubType>>(
        *participant_, idl::kWheelTelemetryTopic, adcs::idl::qos::kRtSensorReader,
        [this](const adcs::msg::WheelTelemetry& s, const dds::fdds::SampleInfo&, std::int64_t) {
          const std::lock_guard<std::mutex> lock(mutex_);
          latest_ = s;
          if (record_) recorded_.push_back(s);
          samples_.fetch_add(1);
        });
    command_.satellite_id(idl::kDefaultSatelliteId);
  }
  bool WaitForBridge() { return writer_->WaitForMatch(1, kDiscovery); }
  // Publishes (t, -t, 0) N m at 100 Hz for `cycles`.
  void Command(double torque_nm, int cycles) {
    for (int i = 0; i < cycles; ++i) {
      command_.stamp().seq(command_.stamp().seq() + 1);
      command_.stamp().mono_ns(rt::NowNs());
      command_.stamp().real_ns(rt::RealNowNs());
      command_.wheel_torque_cmd_nm({torque_nm, -torque_nm, 0.0});
      writer_->Write(command_);
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        sent_.push_back(command_.stamp());
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  adcs::msg::WheelTelemetry Latest() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return latest_;
  }
  std::uint64_t samples() const { return samples_.load(); }
  // Keeps every telemetry sample from now on.
  void Record() {
    const std::lock_guard<std::mutex> lock(mutex_);
    record_ = true;
  }
  std::vector<adcs::msg::WheelTelemetry> Recorded() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return recorded_;
  }
  // The stamps of the commands sent so far (seq k at index k - 1).
  std::vector<adcs::msg::SourceStamp> Sent() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return sent_;
  }
  // Polls the newest telemetry until `done` holds (at most `limit`); returns the last one seen.
  template <typename Done>
  adcs::msg::WheelTelemetry WaitFor(Done done, std::chrono::milliseconds limit = std::chrono::seconds(20)) {
    const auto end = std::chrono::steady_clock::now() + limit;
    adcs::msg::WheelTelemetry t = Latest();
    while (!done(t) && std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      t = Latest();
    }
    return t;
  }

 private:
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<adcs::msg::WheelTorqueCommandPubSubType>> writer_;
  std::unique_ptr<dds::Reader<adcs::msg::WheelTelemetryPubSubType>> reader_;
  adcs::msg::WheelTorqueCommand command_;
  std::mutex mutex_;
  adcs::msg::WheelTelemetry latest_;
  bool record_{false};
  std::vector<adcs::msg::WheelTelemetry> recorded_;
  std::vector<adcs::msg::SourceStamp> sent_;
  std::atomic<std::uint64_t> samples_{0};
};

// telemetry_timeout_ms: long in the cansend test, where each cansend is a process start.
std::unique_ptr<test::Child> StartBridge(const std::string& stats, const std::string& log,
                                         int telemetry_timeout_ms,
                                         const std::string& profile = "torque_mode.yaml") {
  return std::make_unique<test::Child>(
      std::vector<std::string>{ADCS_WHEEL_BRIDGE, "--domain", std::to_string(kDomain),
                               "--qos", ADCS_DEPLOY_DIR "/qos/adcs_qos.xml", "--priority", "0",
                               "--no-mlock", "--rate-hz", "200", "--watchdog-ms", "100",
                               "--telemetry-timeout-ms", std::to_string(telemetry_timeout_ms), "--profile",
                               ADCS_DEPLOY_DIR "/wheels/" + profile, "--stats", stats},
      log);
}

TEST(WheelBridgeProcessTest, CansendTelemetryAppearsOnTheTopicAndBadFramesAreCounted) {
  // GIVEN the wheel_bridge process (no wheels on the bus) and a telemetry reader
  FakeController controller;
  const std::string stats = test::TempPath(".json");
  const std::string log = test::TempPath(".log");
  auto bridge = StartBridge(stats, log, 10000);
  ASSERT_TRUE(controller.WaitForBridge()) << Slurp(log);
  // WHEN cansend puts wheel 2's presence run of motion frames (counters 1..6) and one frame of
  // each bad class on vcan0
  constexpr int kRun = TelemetryReceiver::kPresenceRun;
  for (int c = 1; c <= kRun; ++c) {
    ASSERT_EQ(test::CanSend(EncodeWheelMotion(WheelMotion{2, 1234.5, -0.75}, static_cast<std::uint8_t>(c))), 0);
  }
  const auto next = static_cast<std::uint8_t>(kRun + 1);
  can_frame bad_crc = EncodeWheelMotion(WheelMotion{2, 1.0, 0.0}, next);
  bad_crc.data[7] ^= 0xFF;
  can_frame short_frame = EncodeWheelMotion(WheelMotion{2, 1.0, 0.0}, next);
  short_frame.len = 3;
  can_frame unknown = EncodeWheelMotion(WheelMotion{2, 1.0, 0.0}, next);
  unknown.can_id = 0x19F;
  can_frame out_of_range = EncodeWheelMotion(WheelMotion{2, 1.0, 0.0}, next);
  out_of_range.data[5] = 0x80;  // torque raw -32768 < -3 N m
  out_of_range.data[7] = FrameCrc(out_of_range.can_id, out_of_range.data);
  for (const can_frame& f : {bad_crc, short_frame, unknown, out_of_range,
                             EncodeWheelMotion(WheelMotion{2, 1.0, 0.0}, kRun),        // repeated
                             EncodeWheelMotion(WheelMotion{2, 1.0, 0.0}, kRun - 1)}) {  // stale
    ASSERT_EQ(test::CanSend(f), 0);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  // THEN the telemetry topic carries wheel 2's speed and torque from the good frame only
  const auto t = controller.Latest();
  EXPECT_NEAR(t.wheels()[2].speed_radps(), 1234.5, 1e-3);
  EXPECT_NEAR(t.wheels()[2].applied_torque_nm(), -0.75, 1e-4);
  EXPECT_NEAR(t.wheels()[2].momentum_nms(), 0.7259e-4 * 1234.5, 1e-9);
  EXPECT_TRUE(std::isnan(t.sim_time_s()));
  EXPECT_NE(t.wheels()[0].faults() & adcs::msg::WHEEL_FAULT_TIMEOUT, 0U);  // wheel 0 silent
  // AND, after a clean stop, each bad class counted once in the bridge's stats
  ASSERT_EQ(bridge->Stop(SIGTERM), 0) << Slurp(log);
  const auto j = nlohmann::json::parse(Slurp(stats));
  for (const char* reason : {"bad_crc", "wrong_length", "unknown_id", "out_of_range",
                             "repeated_counter", "stale_counter"}) {
    EXPECT_EQ(j["rejected_frames"][reason], 1) << reason << "\n" << j.dump(2);
  }
  EXPECT_EQ(j["wheels"][2]["motion_frames"], 1);  // the run's last frame; the others were held
  EXPECT_EQ(j["wheels"][2]["fresh"], true);
}

// The wheel ids' telemetry frames 0x180..0x182 and 0x190..0x192, random contents (fixed seed):
// half plain noise (random DLC, mostly 8; passes the CRC at 1/256), half with a correct CRC
// (random counters and signals: the worst a babbling node can do short of a real stream).
std::vector<can_frame> RandomWheelFrames(std::uint32_t seed, int n) {
  std::mt19937 rng(seed);
  std::vector<can_frame> frames(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < frames.size(); ++i) {
    can_frame& f = frames[i];
    const auto k = static_cast<canid_t>(rng() % kWheelCount);
    f.can_id = (rng() % 4 == 0 ? kWheelHealthMsg.base_id : kWheelMotionMsg.base_id) + k;
    const bool valid_crc = i % 2 == 1;
    f.len = static_cast<std::uint8_t>(valid_crc || rng() % 4 != 0 ? 8 : rng() % 9);
    for (std::uint8_t b = 0; b < f.len; ++b) f.data[b] = static_cast<std::uint8_t>(rng());
    if (valid_crc) f.data[7] = FrameCrc(f.can_id, f.data);
  }
  return frames;
}

// The command frames (0x100..0x11F) the bridge writes, read on a second socket in a thread.
class CommandCapture {
 public:
  CommandCapture() : socket_(Options()), thread_([this] { Run(); }) {}
  ~CommandCapture() { Stop(); }
  std::vector<can_frame> Stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
    return frames_;
  }

 private:
  static CanSocketOptions Options() {
    CanSocketOptions o{};
    o.filters = {can_filter{kTorqueCommandMsg.base_id, 0x7E0U}};
    o.error_mask = 0;
    return o;
  }
  void Run() {
    ReceivedFrame rx{};
    while (!stop_.load()) {
      if (socket_.ReceiveFor(rx, std::chrono::milliseconds(20)) == ReceiveStatus::kFrame) {
        frames_.push_back(rx.frame);
      }
    }
  }
  CanSocket socket_;
  std::atomic<bool> stop_{false};
  std::vector<can_frame> frames_;
  std::thread thread_;
};

struct FloodResult {
  std::vector<adcs::msg::WheelTelemetry> samples;  // every sample published during the flood
  std::vector<can_frame> command_frames;           // every command frame seen on the bus
  nlohmann::json stats;
};

// Runs the real wheel_bridge process with `profile`, no wheel on the bus, a controller
// commanding (0.1, -0.1, 0) N m at 100 Hz, while a babbler sends 20 000 random frames on the
// wheel ids (bursts of 100 every 10 ms: the bridge's drain, 64 frames per 5 ms cycle, keeps up
// on a host that keeps time; frames a lagging guest drops only make the flood smaller).
FloodResult FloodTheBridge(const std::string& profile) {
  FakeController controller;
  const std::string stats = test::TempPath(".json");
  const std::string log = test::TempPath(".log");
  auto bridge = StartBridge(stats, log, 50, profile);
  EXPECT_TRUE(controller.WaitForBridge()) << Slurp(log);
  std::atomic<bool> commanding{true};
  std::thread commands([&] {
    while (commanding.load()) controller.Command(0.1, 1);
  });
  CommandCapture capture;
  controller.Record();
  CanSocketOptions babbler_options{};
  babbler_options.filters = {can_filter{test::kEndMarkerId - 1, CAN_SFF_MASK}};  // reads nothing
  babbler_options.error_mask = 0;
  CanSocket babbler(babbler_options);
  const std::vector<can_frame> flood = RandomWheelFrames(11, 20'000);
  for (std::size_t i = 0; i < flood.size(); ++i) {
    while (babbler.Send(flood[i]) != SendStatus::kSent) std::this_thread::sleep_for(std::chrono::microseconds(100));
    if (i % 100 == 99) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // Samples keep coming after the flood: the bridge drains what is queued.
  const std::uint64_t seen = controller.samples();
  controller.WaitFor([&](const adcs::msg::WheelTelemetry&) { return controller.samples() > seen + 20; });
  commanding.store(false);
  commands.join();
  FloodResult r;
  r.command_frames = capture.Stop();
  r.samples = controller.Recorded();
  EXPECT_EQ(bridge->Stop(SIGTERM), 0) << Slurp(log);
  r.stats = nlohmann::json::parse(Slurp(stats));
  return r;
}

// What every published sample must show while no wheel is on the bus: each wheel TIMEOUT (so
// plant_sim --wheel-source bus refuses the sample), and nothing of the noise in its values.
void ExpectNoWheelOnTheTopic(const FloodResult& r) {
  ASSERT_GT(r.samples.size(), 20U);
  for (const auto& t : r.samples) {
    for (std::size_t k = 0; k < kWheelCount; ++k) {
      const adcs::msg::WheelState& w = t.wheels()[k];
      ASSERT_NE(w.faults() & adcs::msg::WHEEL_FAULT_TIMEOUT, 0U) << "wheel " << k;
      ASSERT_EQ(w.applied_torque_nm(), 0.0) << "wheel " << k;
      ASSERT_EQ(w.speed_radps(), 0.0) << "wheel " << k;
      ASSERT_EQ(w.momentum_nms(), 0.0) << "wheel " << k;
      ASSERT_EQ(w.answers_seq(), 0U) << "wheel " << k;
    }
  }
  EXPECT_GT(r.samples.back().frames_rejected(), 0U);  // the noise did reach the bridge
  for (std::size_t k = 0; k < kWheelCount; ++k) {
    EXPECT_EQ(r.stats["wheels"][k]["fresh"], false) << r.stats.dump(2);
    EXPECT_EQ(r.stats["wheels"][k]["motion_frames"], 0) << r.stats.dump(2);
    EXPECT_EQ(r.stats["wheels"][k]["health_frames"], 0) << r.stats.dump(2);
  }
  EXPECT_GT(r.stats["rejected_frames"]["bad_crc"].get<int>(), 0) << r.stats.dump(2);
  EXPECT_GT(r.stats["commands_accepted"].get<int>(), 0) << r.stats.dump(2);
}

TEST(WheelBridgeProcessTest, BabbleWithNoWheelNeverReachesTheTopicOrTheSpeedReferences) {
  // GIVEN the speed-mode wheel_bridge process, commanded, and no wheel on vcan0
  // WHEN a babbler floods the wheel ids with 20 000 random frames
  const FloodResult r = FloodTheBridge("speed_mode.yaml");
  // THEN every published sample has every wheel timed out and no value from the noise,
  ExpectNoWheelOnTheTopic(r);
  // AND every SpeedCommand the bridge wrote holds (Failsafe 1) at 0 rad/s: nothing was
  // seeded from the noise
  std::size_t speed_frames = 0;
  for (const can_frame& f : r.command_frames) {
    const auto d = DecodeCommand(f);
    ASSERT_TRUE(d.ok()) << ToString(d.status);
    const auto* c = std::get_if<SpeedCommand>(&d.value);
    ASSERT_NE(c, nullptr) << "a speed-mode bridge sent id " << f.can_id;
    EXPECT_TRUE(c->failsafe);
    EXPECT_EQ(c->speed_ref_radps, 0.0);
    ++speed_frames;
  }
  EXPECT_GT(speed_frames, 30U);
}

TEST(WheelBridgeProcessTest, BabbleWithNoWheelNeverReachesTheTopicInTorqueMode) {
  // GIVEN the torque-mode wheel_bridge process, commanded, and no wheel on vcan0
  // WHEN a babbler floods the wheel ids with 20 000 random frames
  const FloodResult r = FloodTheBridge("torque_mode.yaml");
  // THEN no sample offers plant_sim a measured wheel torque: every wheel TIMEOUT, values 0
  ExpectNoWheelOnTheTopic(r);
  // AND the TorqueCommand frames carry the controller's torque or the fail-safe zero only
  const double commanded_nm[kWheelCount] = {0.1, -0.1, 0.0};
  std::size_t commanded = 0;
  for (const can_frame& f : r.command_frames) {
    const auto d = DecodeCommand(f);
    ASSERT_TRUE(d.ok()) << ToString(d.status);
    const auto* c = std::get_if<TorqueCommand>(&d.value);
    ASSERT_NE(c, nullptr) << "a torque-mode bridge sent id " << f.can_id;
    if (c->failsafe) {
      EXPECT_EQ(c->torque_cmd_nm, 0.0);
    } else {
      EXPECT_NEAR(c->torque_cmd_nm, commanded_nm[c->wheel], 1e-4);
      ++commanded;
    }
  }
  EXPECT_GT(commanded, 30U);
}

TEST(WheelBridgeProcessTest, FullChainFollowsCommandsAndWatchdogZeroesWhenControllerStops) {
  // GIVEN wheel_emulator and wheel_bridge on vcan0 and a controller publishing on DDS
  FakeController controller;
  const std::string emulator_log = test::TempPath(".log");
  test::Child emulator({ADCS_WHEEL_EMULATOR, "--config", ADCS_DEPLOY_DIR "/wheels/emulator.yaml",
                        "--priority", "0"},
                       emulator_log);
  const std::string stats = test::TempPath(".json");
  const std::string log = test::TempPath(".log");
  auto bridge = StartBridge(stats, log, 200);
  ASSERT_TRUE(controller.WaitForBridge()) << Slurp(log);
  test::Candump dump(test::TempPath(".candump"));
  // WHEN the controller commands (+0.5, -0.5, 0) N m (at 100 Hz, for at most 20 s, until wheel
  // 0's torque passed 0.2 N m: inside user-mode Linux the processes run slower than the wall
  // clock)
  adcs::msg::WheelTelemetry on;
  for (int i = 0; i < 200; ++i) {
    controller.Command(0.5, 10);
    on = controller.Latest();
    if (on.wheels()[0].applied_torque_nm() > 0.2 && on.wheels()[1].applied_torque_nm() < -0.2) break;
  }
  // THEN the telemetry topic shows the wheels following (torque lag τw = 0.1 s), not in safe mode
  EXPECT_GT(on.wheels()[0].applied_torque_nm(), 0.2);
  EXPECT_LT(on.wheels()[1].applied_torque_nm(), -0.2);
  EXPECT_GT(on.wheels()[0].speed_radps(), 0.0);
  EXPECT_EQ(on.wheels()[0].status() & adcs::msg::WHEEL_STATUS_SAFE, 0U);
  EXPECT_EQ(on.wheels()[0].faults() & adcs::msg::WHEEL_FAULT_TIMEOUT, 0U);
  // WHEN the controller stops (as if killed)
  // THEN the bridge reports SAFE and the wheels' torque decays (polled for at most 20 s: inside
  // user-mode Linux the processes may run slower than the wall clock), and the bus carries
  // zero-torque frames with the failsafe bit after the last commanded one
  bool safe_and_decayed = false;
  adcs::msg::WheelTelemetry off;
  for (int i = 0; i < 200 && !safe_and_decayed; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    off = controller.Latest();
    safe_and_decayed = (off.wheels()[0].status() & adcs::msg::WHEEL_STATUS_SAFE) != 0 &&
                       std::abs(off.wheels()[0].applied_torque_nm()) < 0.05;
  }
  EXPECT_TRUE(safe_and_decayed) << off.wheels()[0].applied_torque_nm();
  const auto frames = dump.Finish();
  bool commanded = false;
  bool zero_after = false;
  for (const auto& d : frames) {
    if (d.frame.can_id != kTorqueCommandMsg.base_id) continue;
    const auto c = DecodeCommand(d.frame);
    ASSERT_TRUE(c.ok());
    const auto& tc = std::get<TorqueCommand>(c.value);
    if (!tc.failsafe && std::abs(tc.torque_cmd_nm - 0.5) < 1e-4) commanded = true;
    if (commanded && tc.failsafe && tc.torque_cmd_nm == 0.0) zero_after = true;
  }
  EXPECT_TRUE(commanded);
  EXPECT_TRUE(zero_after);
  ASSERT_EQ(bridge->Stop(SIGTERM), 0) << Slurp(log);
  const auto j = nlohmann::json::parse(Slurp(stats));
  // The stop trips the watchdog; inside a starved guest a late command can trip it earlier
  // too, but every trip before the stop recovered, and the last one held to the exit.
  EXPECT_GE(j["watchdog"]["trips"].get<int>(), 1) << j.dump(2);
  EXPECT_EQ(j["watchdog"]["trips"].get<int>(), j["watchdog"]["recoveries"].get<int>() + 1)
      << j.dump(2);
  EXPECT_EQ(j["failsafe_at_exit"], true);
  EXPECT_GT(j["latency_ns"]["command_to_frame"]["count"].get<int>(), 0);
  EXPECT_GT(j["latency_ns"]["frame_to_sample"]["count"].get<int>(), 0);
  EXPECT_EQ(emulator.Stop(SIGTERM), 0);
}

TEST(WheelBridgeProcessTest, TelemetryAnswersTheCommandTheWheelsApply) {
  // GIVEN wheel_emulator and wheel_bridge on vcan0 and a controller publishing on DDS
  FakeController controller;
  const std::string emulator_log = test::TempPath(".log");
  test::Child emulator({ADCS_WHEEL_EMULATOR, "--config", ADCS_DEPLOY_DIR "/wheels/emulator.yaml",
                        "--priority", "0"},
                       emulator_log);
  const std::string log = test::TempPath(".log");
  auto bridge = StartBridge(test::TempPath(".json"), log, 200);
  ASSERT_TRUE(controller.WaitForBridge()) << Slurp(log);
  // WHEN the controller sends commands at 100 Hz until telemetry answers command 50 or later
  // (at most 20 s: user-mode Linux runs slower than the wall clock)
  controller.Record();
  for (int i = 0; i < 2000 && controller.Latest().answers().seq() < 50; ++i) controller.Command(0.3, 1);
  const std::vector<adcs::msg::SourceStamp> sent = controller.Sent();
  const std::vector<adcs::msg::WheelTelemetry> recorded = controller.Recorded();
  // THEN telemetry answered commands, each with exactly the stamp that command was sent with,
  // its frames written after the command was made and before the telemetry was
  std::size_t answering = 0;
  for (const auto& t : recorded) {
    const std::uint64_t seq = t.answers().seq();
    if (seq == 0) continue;
    ++answering;
    ASSERT_LE(seq, sent.size());
    const adcs::msg::SourceStamp& c = sent[seq - 1];
    ASSERT_EQ(c.seq(), seq);
    EXPECT_EQ(t.answers().mono_ns(), c.mono_ns()) << seq;
    EXPECT_EQ(t.answers().real_ns(), c.real_ns()) << seq;
    EXPECT_GT(t.command_frame_tx_mono_ns(), c.mono_ns()) << seq;
    EXPECT_LT(t.command_frame_tx_mono_ns(), t.stamp().mono_ns()) << seq;
    // each wheel applies this command or a newer one (the sample answers the oldest)
    for (const auto& w : t.wheels()) EXPECT_GE(w.answers_seq(), seq);
    EXPECT_EQ(t.bus_state(), adcs::msg::BUS_STATE_ERROR_ACTIVE);
  }
  EXPECT_GT(answering, 10U) << recorded.size() << " samples";
  EXPECT_GE(controller.Latest().answers().seq(), 50U);
  // WHEN the controller stops THEN, once the bridge is in fail safe, telemetry answers nothing
  const auto off = controller.WaitFor([](const adcs::msg::WheelTelemetry& t) {
    return t.answers().seq() == 0 && (t.wheels()[0].status() & adcs::msg::WHEEL_STATUS_SAFE) != 0;
  });
  EXPECT_EQ(off.answers().seq(), 0U);
  EXPECT_EQ(off.command_frame_tx_mono_ns(), 0);
  ASSERT_EQ(bridge->Stop(SIGTERM), 0) << Slurp(log);
  EXPECT_EQ(emulator.Stop(SIGTERM), 0);
}

TEST(WheelBridgeProcessTest, BusStateAndCountersAppearOnTheTelemetryTopic) {
  // GIVEN the wheel_bridge process (no wheels on the bus) and a telemetry reader
  FakeController controller;
  const std::string log = test::TempPath(".log");
  auto bridge = StartBridge(test::TempPath(".json"), log, 10000);
  ASSERT_TRUE(controller.WaitForBridge()) << Slurp(log);
  const auto state_is = [](std::uint32_t state) {
    return [state](const adcs::msg::WheelTelemetry& t) { return t.bus_state() == state; };
  };
  EXPECT_EQ(controller.WaitFor(state_is(adcs::msg::BUS_STATE_ERROR_ACTIVE)).bus_state(),
            adcs::msg::BUS_STATE_ERROR_ACTIVE);
  // WHEN the controller reports RX warning (CAN_ERR_CRTL, data[1] CAN_ERR_CRTL_RX_WARNING)
  ASSERT_EQ(test::Run({"cansend", test::kVcan, "20000004#0004000000000000"}), 0);
  // THEN the topic shows error warning
  EXPECT_EQ(controller.WaitFor(state_is(adcs::msg::BUS_STATE_ERROR_WARNING)).bus_state(),
            adcs::msg::BUS_STATE_ERROR_WARNING);
  // WHEN a bus-off error frame arrives THEN bus off, one episode, two error frames so far
  ASSERT_EQ(test::Run({"cansend", test::kVcan, "20000040#0000000000000000"}), 0);
  const auto off = controller.WaitFor(state_is(adcs::msg::BUS_STATE_BUS_OFF));
  EXPECT_EQ(off.bus_state(), adcs::msg::BUS_STATE_BUS_OFF);
  EXPECT_EQ(off.bus_off_episodes(), 1U);
  EXPECT_EQ(off.bus_error_frames(), 2U);
  EXPECT_NE(off.wheels()[0].faults() & adcs::msg::WHEEL_FAULT_TIMEOUT, 0U);
  // WHEN the controller restarts (CAN_ERR_RESTARTED) THEN error active again
  ASSERT_EQ(test::Run({"cansend", test::kVcan, "20000100#0000000000000000"}), 0);
  const auto back = controller.WaitFor(state_is(adcs::msg::BUS_STATE_ERROR_ACTIVE));
  EXPECT_EQ(back.bus_state(), adcs::msg::BUS_STATE_ERROR_ACTIVE);
  EXPECT_EQ(back.bus_error_frames(), 3U);
  // WHEN vcan0 goes down (the closest vcan has to losing the bus) THEN the topic shows down and
  // the frames the bridge could not write
  ASSERT_EQ(test::Run({"ip", "link", "set", test::kVcan, "down"}), 0);
  const auto down = controller.WaitFor([](const adcs::msg::WheelTelemetry& t) {
    return t.bus_state() == adcs::msg::BUS_STATE_DOWN && t.frames_dropped_on_write() > 0;
  });
  ASSERT_EQ(test::Run({"ip", "link", "set", test::kVcan, "up"}), 0);
  EXPECT_EQ(down.bus_state(), adcs::msg::BUS_STATE_DOWN);
  EXPECT_GT(down.frames_dropped_on_write(), 0U);
  // WHEN it is up again THEN error active, still one bus-off episode; a bad frame is counted
  can_frame bad_crc = EncodeWheelMotion(WheelMotion{1, 1.0, 0.0}, 0);
  bad_crc.data[7] ^= 0xFF;
  ASSERT_EQ(test::CanSend(bad_crc), 0);
  const auto up = controller.WaitFor([](const adcs::msg::WheelTelemetry& t) {
    return t.bus_state() == adcs::msg::BUS_STATE_ERROR_ACTIVE && t.frames_rejected() > 0;
  });
  EXPECT_EQ(up.bus_state(), adcs::msg::BUS_STATE_ERROR_ACTIVE);
  EXPECT_EQ(up.bus_off_episodes(), 1U);
  EXPECT_EQ(up.frames_rejected(), 1U);
  ASSERT_EQ(bridge->Stop(SIGTERM), 0) << Slurp(log);
}

}  // namespace
}  // namespace adcs::wheel
