// plant_sim --wheel-source bus with measured-wheel telemetry that stops, then reports a wheel
// timeout: the body feels zero wheel torque for as long as no usable measurement is fresh, and
// the measured torque again once one is. A test participant plays wheel_bridge; the plant and
// the controller are the real processes in realtime.
#include <gtest/gtest.h>
#include <signal.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <thread>

#include "adcs/dds/endpoints.h"
#include "adcs/dds/qos_file.h"
#include "adcs/idl/topics.h"
#include "adcs/rt/clock.h"
#include "child_process.h"

namespace adcs::rigtest {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

constexpr std::uint32_t kDomain = 122;
// The measured torque of each phase, one value per phase so that a row of the trajectory
// names the phase it came from (all below the 1 N m limit of nominal.yaml).
constexpr double kBeforeNm = 0.02;   // phase 1: telemetry at 100 Hz
constexpr double kTimeoutNm = 0.05;  // phase 3: telemetry that reports a wheel timeout
constexpr double kAfterNm = 0.03;    // phase 4: telemetry at 100 Hz again
constexpr milliseconds kSilent{1000};         // phase 2: no telemetry
constexpr milliseconds kTimedOut{1000};       // phase 3
// Phases 2 and 3 last 2 s of wall time; the plant may treat the first 50 ms (its reader's
// deadline) as fresh, and a host stall of the plant's loop (10-15 ms here, up to ~100 ms seen)
// shifts its steps against wall time: 1.5 s of zero-torque plant time is a safe lower bound.
constexpr double kMinZeroRun_s = 1.5;

// wheel_bridge's telemetry topic and writer profile, played by the test.
class FakeBridge {
 public:
  FakeBridge() {
    dds::LoadQosFile(SourcePath("deploy/qos/adcs_qos.xml"));
    participant_ = std::make_unique<dds::Participant>(
        dds::ParticipantOptions{kDomain, adcs::idl::qos::kUdpLoopback, "fake_wheel_bridge"});
    writer_ = std::make_unique<dds::Writer<adcs::msg::WheelTelemetryPubSubType>>(
        *participant_, adcs::idl::kMeasuredWheelTelemetryTopic, adcs::idl::qos::kRtSensorWriter);
    attitude_ = std::make_unique<dds::Reader<adcs::msg::AttitudePubSubType>>(
        *participant_, idl::kAttitudeTopic, adcs::idl::qos::kRtSensorReader,
        [this](const adcs::msg::Attitude&, const dds::fdds::SampleInfo&, std::int64_t) {
          attitude_samples_.fetch_add(1);
        });
  }
  ~FakeBridge() {
    attitude_.reset();
    writer_.reset();
    participant_.reset();
  }

  bool WaitForPlantRunning(std::chrono::milliseconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (attitude_samples_.load() < 10) {
      if (std::chrono::steady_clock::now() > end) return false;
      std::this_thread::sleep_for(milliseconds(10));
    }
    return true;
  }
  bool PlantSeen() const { return writer_->matched() > 0; }

  // One telemetry sample per 10 ms for `duration`, every wheel applying `torque_nm`;
  // `timeout_fault` marks wheel 1 as timed out (the bridge lost its telemetry).
  void Stream(milliseconds duration, double torque_nm, bool timeout_fault) {
    const auto end = std::chrono::steady_clock::now() + duration;
    while (std::chrono::steady_clock::now() < end) {
      adcs::msg::WheelTelemetry t;
      t.satellite_id(1);
      t.stamp().seq(++seq_);
      t.stamp().mono_ns(rt::NowNs());
      t.stamp().real_ns(rt::RealNowNs());
      t.sim_time_s(0.0);
      for (std::size_t k = 0; k < 3; ++k) {
        auto& w = t.wheels()[k];
        w.applied_torque_nm(torque_nm);
        w.momentum_nms(0.0);
        w.speed_radps(0.0);
        w.temperature_c(20.0);
        w.status(adcs::msg::WHEEL_STATUS_ENABLED);
      }
      if (timeout_fault) t.wheels()[1].faults(adcs::msg::WHEEL_FAULT_TIMEOUT);
      t.bus_state(adcs::msg::BUS_STATE_ERROR_ACTIVE);
      writer_->Write(t);
      ++sent_;
      std::this_thread::sleep_for(milliseconds(10));
    }
  }
  std::uint64_t sent() const { return sent_; }

 private:
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<adcs::msg::WheelTelemetryPubSubType>> writer_;
  std::unique_ptr<dds::Reader<adcs::msg::AttitudePubSubType>> attitude_;
  std::atomic<std::uint64_t> attitude_samples_{0};
  std::uint64_t seq_{0};
  std::uint64_t sent_{0};
};

// The applied wheel torque ḣ_w (hdot_{x,y,z}_nm, columns 12 to 14) of each trajectory row.
struct Row {
  double t_s;
  std::array<double, 3> hdot_nm;
};

std::vector<Row> ReadRows(const std::string& csv_path) {
  std::ifstream in(csv_path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("t_s,q_x,q_y,q_z,q_w,w_x_radps,w_y_radps,w_z_radps,h_x_nms,h_y_nms,"
                       "h_z_nms,hdot_x_nm,hdot_y_nm,hdot_z_nm,", 0), 0U) << line;
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    if (v.size() >= 14) rows.push_back({v[0], {v[11], v[12], v[13]}});
  }
  return rows;
}

// Which phase's torque a row applies: the value on all three axes, or NaN when they differ.
double RowTorque(const Row& r) {
  return r.hdot_nm[0] == r.hdot_nm[1] && r.hdot_nm[1] == r.hdot_nm[2]
             ? r.hdot_nm[0] : std::numeric_limits<double>::quiet_NaN();
}

bool Near(double a, double b) { return std::abs(a - b) < 1e-12; }

TEST(StaleWheelsTest, BusWheelsSilentOrTimedOutMeanZeroBodyTorqueUntilFreshAgain) {
  // GIVEN plant_sim in realtime with the wheels measured on the bus, a controller, and a
  // stand-in bridge whose telemetry says every wheel applies 0.02 N m
  const std::string dir = FreshDir("stale_wheels");
  ChildProcess controller({BinPath("controller"), "--domain", std::to_string(kDomain),
                           "--priority", "0", "--scenario",
                           SourcePath("deploy/scenarios/nominal.yaml"), "--controller",
                           SourcePath("deploy/controllers/pd_smc.yaml"),
                           "--discovery-timeout", "30"},
                          dir + "/controller.log");
  ChildProcess plant({BinPath("plant_sim"), "--domain", std::to_string(kDomain), "--priority",
                      "0", "--wheel-source", "bus", "--scenario",
                      SourcePath("deploy/scenarios/nominal.yaml"), "--duration", "60",
                      "--csv-every", "0", "--out", dir + "/out", "--discovery-timeout", "30"},
                     dir + "/plant.log");
  FakeBridge bridge;
  // The plant waits for a matched measured-wheel writer before its first step.
  const auto until = std::chrono::steady_clock::now() + seconds(40);
  while (!bridge.PlantSeen() && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(milliseconds(10));
  }
  ASSERT_TRUE(bridge.PlantSeen()) << plant.Log();
  bridge.Stream(milliseconds(200), kBeforeNm, false);
  ASSERT_TRUE(bridge.WaitForPlantRunning(milliseconds(30000))) << plant.Log();
  bridge.Stream(milliseconds(1500), kBeforeNm, false);
  // WHEN the telemetry stops for 1 s, then reports wheel 1 timed out for 1 s (with a torque
  // of its own, 0.05 N m), then comes back (0.03 N m)
  std::this_thread::sleep_for(kSilent);
  bridge.Stream(kTimedOut, kTimeoutNm, true);
  bridge.Stream(milliseconds(1500), kAfterNm, false);
  plant.Signal(SIGINT);
  ASSERT_EQ(plant.Wait(milliseconds(30000)), 130) << plant.Log();
  controller.Signal(SIGTERM);
  controller.Wait(milliseconds(10000));

  const auto rows = ReadRows(dir + "/out/trajectory.csv");
  ASSERT_GT(rows.size(), 1000U) << plant.Log();
  // THEN every step applies one phase's measured torque or zero, never the timed-out sample's,
  int before = 0, after = 0, timed_out = 0, other = 0;
  for (const auto& r : rows) {
    const double t = RowTorque(r);
    if (Near(t, kBeforeNm)) ++before;
    else if (Near(t, kAfterNm)) ++after;
    else if (Near(t, kTimeoutNm)) ++timed_out;
    else if (t != 0.0) ++other;
  }
  EXPECT_GT(before, 0);
  EXPECT_GT(after, 0) << "fresh telemetry after the fault must be applied again";
  EXPECT_EQ(timed_out, 0) << "a sample reporting a wheel timeout reached the body";
  EXPECT_EQ(other, 0);
  // and between the last step of phase 1 and the first of phase 4 the body torque is zero for
  // at least kMinZeroRun_s of plant time (the last 0.02 N m is not held through the silence).
  std::size_t last_before = 0, first_after = rows.size();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (Near(RowTorque(rows[i]), kBeforeNm)) last_before = i;
    if (first_after == rows.size() && Near(RowTorque(rows[i]), kAfterNm)) first_after = i;
  }
  ASSERT_LT(last_before, first_after);
  for (std::size_t i = last_before + 1; i < first_after; ++i) {
    ASSERT_EQ(RowTorque(rows[i]), 0.0) << "row at t = " << rows[i].t_s;
  }
  EXPECT_GE(rows[first_after].t_s - rows[last_before].t_s, kMinZeroRun_s);
  // The episode is counted and logged once, with the reason.
  const auto stats = nlohmann::json::parse(ReadFile(dir + "/out/plant_stats.json"));
  const auto& wheels = stats["measured_wheels"];
  EXPECT_GE(wheels["stale_episodes"].get<std::uint64_t>(), 1U) << stats.dump(2);
  EXPECT_GE(static_cast<double>(wheels["stale_steps"].get<std::uint64_t>()) * 0.001,
            kMinZeroRun_s) << stats.dump(2);
  EXPECT_NE(plant.Log().find("ZERO BODY TORQUE"), std::string::npos) << plant.Log();
}

}  // namespace
}  // namespace adcs::rigtest
