// A babbling node on vcan0 (issue 11): random frames on the wheels' telemetry ids against a
// speed-mode BridgeCore that gets a valid torque command every cycle, so it would send
// SpeedCommand frames without the Failsafe bit as soon as it trusted a wheel. The frames come
// from a fixed std::mt19937 seed: every run sends the same ones. The bridge's clock is the
// cycle count (1 ms per cycle), so nothing here depends on how fast the guest runs.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>
#include <thread>
#include <vector>

#include "adcs/wheel/core/bridge_core.h"
#include "adcs/wheel/profile/wheel_profile.h"
#include "adcs/wheel/protocol/codec.h"
#include "adcs/wheel/protocol/signal_table.h"
#include "vcan_peer.h"

namespace adcs::wheel {
namespace {

constexpr std::int64_t kPeriod_ns = 1'000'000;
constexpr int kFloodFrames = 20'000;
constexpr int kFramesPerCycle = 40;  // well inside the drain bound and the socket buffer
constexpr std::uint32_t kFloodSeed = 11;

// The probe sent 20 000 frames on 0x180; this one sends half of them there and the
// rest on the other wheels' motion and health ids.
canid_t FloodId(std::mt19937& rng) {
  if (rng() % 2 == 0) return kWheelMotionMsg.base_id;
  const canid_t others[] = {kWheelMotionMsg.base_id + 1, kWheelMotionMsg.base_id + 2,
                            kWheelHealthMsg.base_id, kWheelHealthMsg.base_id + 1,
                            kWheelHealthMsg.base_id + 2};
  return others[rng() % 5];
}

// Random data and a random DLC; 3 in 4 frames get the table's DLC 8 so that plenty reach the
// CRC check (uniform DLC alone would leave 1 in 9). valid_crc: a worse babbler whose frames all
// carry a correct CRC (random counters, random signals).
std::vector<can_frame> MakeFlood(std::mt19937& rng, int n, bool valid_crc) {
  std::vector<can_frame> frames;
  frames.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    can_frame f{};
    f.can_id = FloodId(rng);
    f.len = static_cast<std::uint8_t>(valid_crc || rng() % 4 != 0 ? 8 : rng() % 9);
    for (std::uint8_t b = 0; b < f.len; ++b) f.data[b] = static_cast<std::uint8_t>(rng());
    if (valid_crc) f.data[7] = FrameCrc(f.can_id, f.data);
    frames.push_back(f);
  }
  return frames;
}

// Frames of the flood that pass every check of one frame (id, length, CRC, range).
std::uint64_t PassingFrameChecks(const std::vector<can_frame>& frames) {
  std::uint64_t n = 0;
  for (const can_frame& f : frames) n += DecodeTelemetry(f).ok() ? 1 : 0;
  return n;
}

BridgeCoreConfig Config() {
  BridgeCoreConfig c{};
  c.command_period_ns = kPeriod_ns;
  c.watchdog_deadline_ns = 50 * kPeriod_ns;
  c.telemetry_timeout_ns = 50 * kPeriod_ns;
  c.heartbeat_period_ns = 100 * kPeriod_ns;
  c.max_rx_frames_per_cycle = 256;
  return c;
}

CanSocketOptions Filtered(canid_t id, canid_t mask) {
  CanSocketOptions o{};
  o.filters = {can_filter{id, mask}};
  o.error_mask = 0;
  return o;
}

// The bridge core on its own socket, a babbler, and a second socket capturing every command
// frame the bridge writes (0x100..0x11F: TorqueCommand and SpeedCommand).
class BabbleRig {
 public:
  BabbleRig()
      : bridge_socket_(Filtered(kWheelMotionMsg.base_id, 0x7E0U)),     // 0x180..0x19F
        babbler_(Filtered(test::kEndMarkerId - 1, CAN_SFF_MASK)),      // receives nothing used
        capture_(Filtered(kTorqueCommandMsg.base_id, 0x7E0U)),         // 0x100..0x11F
        core_(Config(), LoadWheelProfile(ADCS_DEPLOY_DIR "/wheels/speed_mode.yaml"), 0) {}

  // Puts a frame on the bus; a full queue is waited out (this is the test's sender, not the RT
  // path).
  void Send(const can_frame& f) {
    for (int attempt = 0; attempt < 10'000; ++attempt) {
      if (babbler_.Send(f) == SendStatus::kSent) {
        ++sent_;
        return;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
    ADD_FAILURE() << "the babbler could not send";
  }
  // Sends one frame and runs the cycle that reads it (waiting up to 1 s for it to arrive).
  void SendAndCycle(const can_frame& f) {
    Send(f);
    EXPECT_TRUE(WaitReadable(bridge_socket_.fd(), std::chrono::seconds(1)));
    Cycle();
  }
  // One bridge cycle with a fresh valid command, then the frames it wrote are captured.
  void Cycle() {
    const std::int64_t now_ns = cycles_ * kPeriod_ns;
    ++cycles_;
    core_.OnCommand(ReceivedTorqueCommand{{0.3, -0.3, 0.1}, {0, now_ns, 0},
                                          static_cast<std::uint64_t>(cycles_)},
                    now_ns);
    core_.RunCycle(bridge_socket_, now_ns);
    for (std::size_t k = 0; k < kWheelCount; ++k) {
      if (core_.telemetry().wheels[k].fresh) present_cycles_[k].push_back(cycles_ - 1);
    }
    Capture(std::chrono::nanoseconds(0));
  }
  // Babbles `frames`, kFramesPerCycle per bridge cycle, then cycles until the bridge has read
  // every frame sent (at most 10 s: the guest may lag).
  void Flood(const std::vector<can_frame>& frames) {
    for (std::size_t i = 0; i < frames.size(); ++i) {
      Send(frames[i]);
      if ((i + 1) % kFramesPerCycle == 0) Cycle();
    }
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (bridge_socket_.counters().received < sent_ && std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      Cycle();
    }
  }
  // Reads the capture socket until it is quiet for `quiet`.
  void Capture(std::chrono::nanoseconds quiet) {
    ReceivedFrame rx{};
    while (capture_.ReceiveFor(rx, quiet) == ReceiveStatus::kFrame) captured_.push_back(rx.frame);
  }

  BridgeCore& core() { return core_; }
  const CanSocket& bridge_socket() const { return bridge_socket_; }
  std::uint64_t sent() const { return sent_; }
  std::int64_t cycles() const { return cycles_; }
  const std::vector<can_frame>& captured() const { return captured_; }
  /// The cycles in which wheel k was present.
  const std::vector<std::int64_t>& present_cycles(std::size_t k) const { return present_cycles_[k]; }

 private:
  CanSocket bridge_socket_;
  CanSocket babbler_;
  CanSocket capture_;
  BridgeCore core_;
  std::uint64_t sent_{0};
  std::int64_t cycles_{0};
  std::vector<can_frame> captured_;
  std::array<std::vector<std::int64_t>, kWheelCount> present_cycles_{};
};

// The SpeedCommand frames of wheel k among `frames`, from index `from` on.
std::vector<SpeedCommand> SpeedFrames(const std::vector<can_frame>& frames, std::size_t k,
                                      std::size_t from = 0) {
  std::vector<SpeedCommand> out;
  for (std::size_t i = from; i < frames.size(); ++i) {
    if (frames[i].can_id != kSpeedCommandMsg.base_id + k) continue;
    const auto d = DecodeCommand(frames[i]);
    EXPECT_TRUE(d.ok()) << ToString(d.status);
    if (d.ok()) out.push_back(std::get<SpeedCommand>(d.value));
  }
  return out;
}

TEST(BabbleVcanTest, RandomFramesWithNoWheelOnTheBusNeverMakeAWheelPresent) {
  // GIVEN the speed-mode bridge on vcan0, commanded every cycle, and no wheel on the bus
  const WheelProfile profile = LoadWheelProfile(ADCS_DEPLOY_DIR "/wheels/speed_mode.yaml");
  ASSERT_EQ(profile.mode, WheelMode::kSpeed);
  BabbleRig rig;
  std::mt19937 rng(kFloodSeed);
  const std::vector<can_frame> flood = MakeFlood(rng, kFloodFrames, false);
  const std::uint64_t passing = PassingFrameChecks(flood);
  // (the first one on 0x180 is what the bridge seeded wheel 0 from before presence needed a run)
  std::uint64_t passing_on_0x180 = 0;
  for (const can_frame& f : flood) {
    if (f.can_id == kWheelMotionMsg.base_id && DecodeTelemetry(f).ok()) ++passing_on_0x180;
  }
  ASSERT_GT(passing_on_0x180, 10U) << "the flood must exercise the presence rule";
  // WHEN a babbler sends 20 000 random frames on the wheels' telemetry ids
  rig.Flood(flood);
  // THEN the bridge read every one of them,
  ASSERT_EQ(rig.bridge_socket().counters().received, static_cast<std::uint64_t>(kFloodFrames));
  // no wheel was present in any cycle and nothing reached the telemetry,
  const WheelTelemetrySet& t = rig.core().telemetry();
  for (std::size_t k = 0; k < kWheelCount; ++k) {
    EXPECT_TRUE(rig.present_cycles(k).empty()) << "wheel " << k << " present in cycle "
                                               << rig.present_cycles(k).front();
    EXPECT_EQ(t.wheels[k].motion_frames, 0U) << k;
    EXPECT_EQ(t.wheels[k].health_frames, 0U) << k;
    EXPECT_EQ(rig.core().presence(k).presences, 0U) << k;
  }
  // every frame is accounted for: rejected by a frame check, or held back (or, speed beyond
  // the profile's maximum, dropped as implausible), and the holds are counted
  const BridgeStatus s = rig.core().status();
  EXPECT_EQ(s.frames_held + s.implausible_speeds, passing);
  EXPECT_EQ(t.rejected_total() + s.frames_held + s.implausible_speeds,
            static_cast<std::uint64_t>(kFloodFrames));
  EXPECT_GE(rig.core().presence(0).held_frames, passing_on_0x180);
  EXPECT_GT(s.presence_run_restarts, 0U);
  EXPECT_GT(t.rejected_count(FrameStatus::kBadCrc), 0U);
  EXPECT_GT(t.rejected_count(FrameStatus::kWrongLength), 0U);
  EXPECT_EQ(s.wheel_presences, 0U);
  EXPECT_EQ(s.seeds_rejected, 0U);  // nothing was ever present to seed from
  // AND every command frame the bridge wrote was a fail-safe SpeedCommand holding 0 rad/s
  rig.Capture(std::chrono::milliseconds(200));
  EXPECT_EQ(s.bus.dropped_on_write(), 0U);
  EXPECT_EQ(rig.captured().size(), static_cast<std::size_t>(3 * rig.cycles()));
  for (std::size_t k = 0; k < kWheelCount; ++k) {
    const std::vector<SpeedCommand> frames = SpeedFrames(rig.captured(), k);
    EXPECT_EQ(frames.size(), static_cast<std::size_t>(rig.cycles())) << k;
    for (const SpeedCommand& c : frames) {
      EXPECT_TRUE(c.failsafe) << "wheel " << k;
      EXPECT_EQ(c.speed_ref_radps, 0.0) << "wheel " << k;
    }
  }
  for (const can_frame& f : rig.captured()) {
    EXPECT_GE(f.can_id, kSpeedCommandMsg.base_id) << "a TorqueCommand from a speed-mode bridge";
  }
  EXPECT_EQ(rig.core().encoder().speed_refs()[0], 0.0);
}

TEST(BabbleVcanTest, AfterATimeoutBabbleIsImplausibleAndTheRealWheelReturnsQuickly) {
  // GIVEN the speed-mode bridge, commanded every cycle, and a real wheel 0 at 100 rad/s (one
  // in-sequence frame per cycle) that became present and was seeded
  BabbleRig rig;
  std::uint8_t counter = 0;
  for (int i = 0; i < 20; ++i) rig.SendAndCycle(EncodeWheelMotion(WheelMotion{0, 100.0, 0.0}, counter++));
  ASSERT_FALSE(rig.present_cycles(0).empty());
  ASSERT_TRUE(rig.core().encoder().seeded(0));
  // WHEN the wheel falls silent past the telemetry timeout
  for (int i = 0; i < 60; ++i) rig.Cycle();
  ASSERT_FALSE(rig.core().telemetry().wheels[0].fresh);
  const std::int64_t timeout_cycle = rig.cycles();
  // AND a babbler then sends 20 000 frames with random contents, half of them with a correct
  // CRC, on the telemetry ids
  std::mt19937 rng(kFloodSeed + 1);
  std::vector<can_frame> flood = MakeFlood(rng, kFloodFrames / 2, false);
  const std::vector<can_frame> valid = MakeFlood(rng, kFloodFrames / 2, true);
  flood.insert(flood.end(), valid.begin(), valid.end());
  std::uint64_t passing_on_0x180 = 0;
  for (const can_frame& f : flood) {
    if (f.can_id == kWheelMotionMsg.base_id && DecodeTelemetry(f).ok()) ++passing_on_0x180;
  }
  const std::uint64_t received_before = rig.bridge_socket().counters().received;
  rig.Flood(flood);
  ASSERT_EQ(rig.bridge_socket().counters().received - received_before, flood.size());
  // THEN wheel 0 was never present again: nearly all of its babble was implausible against
  // its last known 100 rad/s, counted and dropped; the rest was held back
  for (const std::int64_t c : rig.present_cycles(0)) EXPECT_LT(c, timeout_cycle) << c;
  const PresenceCounters& p = rig.core().presence(0);
  EXPECT_EQ(p.presences, 1U);
  EXPECT_GT(passing_on_0x180, 1000U);
  EXPECT_GT(p.implausible_speed, passing_on_0x180 * 9 / 10);
  EXPECT_EQ(rig.core().status().implausible_speeds, p.implausible_speed);
  EXPECT_NEAR(rig.core().telemetry().wheels[0].speed_radps, 100.0, 1e-9);
  // WHEN the real wheel returns at 120 rad/s, one frame per cycle, THEN it is present after
  // one run (at 1 kHz: 5 ms)
  int frames_to_present = 0;
  while (!rig.core().telemetry().wheels[0].fresh && frames_to_present < 50) {
    rig.SendAndCycle(EncodeWheelMotion(WheelMotion{0, 120.0, 0.0}, counter++));
    ++frames_to_present;
  }
  EXPECT_LE(frames_to_present, TelemetryReceiver::kPresenceRun);
  EXPECT_EQ(rig.core().presence(0).presences, 2U);
  // AND from the seed on, through the timeout, the babble and the return, wheel 0's reference
  // moved by the commanded step T·dt / I_w every cycle and nothing else (never to a value
  // from the noise); wheels 1 and 2, never present, were held at 0 rad/s throughout
  rig.Capture(std::chrono::milliseconds(200));
  const double step_radps = 0.3 * 1e-3 / rig.core().profile().rotor_inertia_kgm2;
  const std::vector<SpeedCommand> wheel0 = SpeedFrames(rig.captured(), 0);
  ASSERT_EQ(wheel0.size(), static_cast<std::size_t>(rig.cycles()));
  std::size_t seeded_at = 0;
  while (seeded_at < wheel0.size() && wheel0[seeded_at].failsafe) ++seeded_at;
  ASSERT_LT(seeded_at, wheel0.size());
  EXPECT_NEAR(wheel0[seeded_at].speed_ref_radps, 100.0 + step_radps, 2e-3);
  for (std::size_t i = seeded_at + 1; i < wheel0.size(); ++i) {
    ASSERT_FALSE(wheel0[i].failsafe) << i;
    ASSERT_NEAR(wheel0[i].speed_ref_radps - wheel0[i - 1].speed_ref_radps, step_radps, 2e-3) << i;
  }
  for (std::size_t k = 1; k < kWheelCount; ++k) {
    for (const SpeedCommand& c : SpeedFrames(rig.captured(), k)) {
      EXPECT_TRUE(c.failsafe) << k;
      EXPECT_EQ(c.speed_ref_radps, 0.0) << k;
    }
  }
}

}  // namespace
}  // namespace adcs::wheel
