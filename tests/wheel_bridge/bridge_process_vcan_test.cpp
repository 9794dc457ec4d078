// The wheel_bridge process with real Fast DDS (domain 140, UDPv4 loopback), a real
// wheel_emulator process and can-utils on vcan0.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <memory>
#include <mutex>
#include <thread>

#include "adcs/dds/endpoints.h"
#include "adcs/dds/qos_file.h"
#include "adcs/idl/topics.h"
#include "adcs/rt/clock.h"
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
        dds::ParticipantOptions{kDomain, "adcs_udp_loopback", "test_controller"});
    writer_ = std::make_unique<dds::Writer<adcs::msg::WheelTorqueCommandPubSubType>>(
        *participant_, idl::kWheelTorqueCommandTopic, "rt_command_writer");
    reader_ = std::make_unique<dds::Reader<adcs::msg::WheelTelemetryPubSubType>>(
        *participant_, idl::kWheelTelemetryTopic, "rt_sensor_reader",
        [this](const adcs::msg::WheelTelemetry& s, const dds::fdds::SampleInfo&, std::int64_t) {
          const std::lock_guard<std::mutex> lock(mutex_);
          latest_ = s;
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
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  adcs::msg::WheelTelemetry Latest() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return latest_;
  }
  std::uint64_t samples() const { return samples_.load(); }

 private:
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<adcs::msg::WheelTorqueCommandPubSubType>> writer_;
  std::unique_ptr<dds::Reader<adcs::msg::WheelTelemetryPubSubType>> reader_;
  adcs::msg::WheelTorqueCommand command_;
  std::mutex mutex_;
  adcs::msg::WheelTelemetry latest_;
  std::atomic<std::uint64_t> samples_{0};
};

// telemetry_timeout_ms: long in the cansend test, where each cansend is a process start.
std::unique_ptr<test::Child> StartBridge(const std::string& stats, const std::string& log,
                                         int telemetry_timeout_ms) {
  return std::make_unique<test::Child>(
      std::vector<std::string>{ADCS_WHEEL_BRIDGE, "--domain", std::to_string(kDomain),
                               "--qos", ADCS_DEPLOY_DIR "/qos/adcs_qos.xml", "--priority", "0",
                               "--no-mlock", "--rate-hz", "200", "--watchdog-ms", "100",
                               "--telemetry-timeout-ms", std::to_string(telemetry_timeout_ms), "--profile",
                               ADCS_DEPLOY_DIR "/wheels/torque_mode.yaml", "--stats", stats},
      log);
}

TEST(WheelBridgeProcessTest, CansendTelemetryAppearsOnTheTopicAndBadFramesAreCounted) {
  // GIVEN the wheel_bridge process (no wheels on the bus) and a telemetry reader
  FakeController controller;
  const std::string stats = test::TempPath(".json");
  const std::string log = test::TempPath(".log");
  auto bridge = StartBridge(stats, log, 10000);
  ASSERT_TRUE(controller.WaitForBridge()) << Slurp(log);
  // WHEN cansend puts a motion frame of wheel 2 and one frame of each bad class on vcan0
  ASSERT_EQ(test::CanSend(EncodeWheelMotion(WheelMotion{2, 1234.5, -0.75}, 1)), 0);
  can_frame bad_crc = EncodeWheelMotion(WheelMotion{2, 1.0, 0.0}, 2);
  bad_crc.data[7] ^= 0xFF;
  can_frame short_frame = EncodeWheelMotion(WheelMotion{2, 1.0, 0.0}, 2);
  short_frame.len = 3;
  can_frame unknown = EncodeWheelMotion(WheelMotion{2, 1.0, 0.0}, 2);
  unknown.can_id = 0x19F;
  can_frame out_of_range = EncodeWheelMotion(WheelMotion{2, 1.0, 0.0}, 2);
  out_of_range.data[5] = 0x80;  // torque raw -32768 < -3 N m
  out_of_range.data[7] = FrameCrc(out_of_range.can_id, out_of_range.data);
  for (const can_frame& f : {bad_crc, short_frame, unknown, out_of_range,
                             EncodeWheelMotion(WheelMotion{2, 1.0, 0.0}, 1),     // repeated
                             EncodeWheelMotion(WheelMotion{2, 1.0, 0.0}, 0)}) {  // stale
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
  EXPECT_EQ(j["wheels"][2]["motion_frames"], 1);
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
  EXPECT_EQ(j["watchdog"]["trips"], 1) << j.dump(2);
  EXPECT_EQ(j["failsafe_at_exit"], true);
  EXPECT_GT(j["latency_ns"]["command_to_frame"]["count"].get<int>(), 0);
  EXPECT_GT(j["latency_ns"]["frame_to_sample"]["count"].get<int>(), 0);
  EXPECT_EQ(emulator.Stop(SIGTERM), 0);
}

}  // namespace
}  // namespace adcs::wheel
