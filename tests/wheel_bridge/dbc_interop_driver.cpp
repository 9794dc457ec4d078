// dbc_interop_driver: the controller's and the plant's side of the DBC interop test
// (dbc_interop_vcan_test.sh). Against a wheel_bridge in lockstep (--clock lockstep) it publishes
// N torque commands, one at a time, and waits for the telemetry sample answering each, so that
// every command becomes exactly one command frame per wheel and every answer is the bridge's
// decoding of the wheels' frames that echo it. It writes what it sent and what the bridge
// published to a JSON file, which the checker compares with a candump capture decoded by
// canmatrix from the DBC.
//
// The torques are drawn without repetition (fixed seed) from a grid three quantisation steps of
// TorqueCmd apart, plus 0.3 step: a decoded frame identifies the one command it carries, and
// the bridge's rounding is exercised.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <numeric>
#include <random>
#include <thread>
#include <vector>

#include "adcs/common/cli_parse.h"
#include "adcs/dds/endpoints.h"
#include "adcs/dds/qos_file.h"
#include "adcs/idl/topics.h"
#include "adcs/rt/clock.h"
#include "adcs/wheel/protocol/signal_table.h"

namespace {

using adcs::wheel::kWheelCount;

// Grid of command torques: 3 TorqueCmd steps apart, within ±grid_max (below the profile's limit).
std::vector<std::array<double, kWheelCount>> CommandTorques(int n, std::uint32_t seed, int grid_max) {
  const double step = adcs::wheel::sig::kTorqueCmd.scale;
  std::mt19937 rng(seed);
  std::vector<std::array<double, kWheelCount>> out(static_cast<std::size_t>(n));
  for (int k = 0; k < kWheelCount; ++k) {
    std::vector<int> grid(static_cast<std::size_t>(2 * grid_max + 1));
    std::iota(grid.begin(), grid.end(), -grid_max);
    std::shuffle(grid.begin(), grid.end(), rng);
    for (std::size_t i = 0; i < out.size(); ++i) {
      out[i][static_cast<std::size_t>(k)] = (3.0 * grid[i] + 0.3) * step;
    }
  }
  return out;
}

nlohmann::json SampleJson(const adcs::msg::WheelTelemetry& t) {
  nlohmann::json wheels = nlohmann::json::array();
  for (const adcs::msg::WheelState& w : t.wheels()) {
    wheels.push_back({{"speed_radps", w.speed_radps()}, {"applied_torque_nm", w.applied_torque_nm()},
                      {"momentum_nms", w.momentum_nms()}, {"temperature_c", w.temperature_c()},
                      {"status", w.status()}, {"faults", w.faults()},
                      {"answers_seq", w.answers_seq()}, {"telemetry_tx", w.telemetry_tx()}});
  }
  return {{"seq", t.stamp().seq()}, {"answers_seq", t.answers().seq()},
          {"bus_state", t.bus_state()}, {"frames_rejected", t.frames_rejected()},
          {"wheels", wheels}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DBC interop test driver: lockstep torque commands to wheel_bridge, its telemetry back"};
  std::string qos, out_path, transport{adcs::idl::qos::kUdpLoopback};
  std::uint32_t domain{162}, seed{12};
  int commands{300};
  double answer_wait_s{60.0}, discovery_s{60.0};
  app.add_option("--qos", qos, "rig QoS profile file")->required();
  app.add_option("--transport", transport, "participant profile")->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--commands", commands, "commands to send")->check(CLI::Range(1, 6000))->capture_default_str();
  app.add_option("--seed", seed, "seed of the command torques")->capture_default_str();
  app.add_option("--answer-wait", answer_wait_s, "longest wait for one answer [s]")->capture_default_str();
  app.add_option("--discovery-timeout", discovery_s, "longest wait for the bridge [s]")->capture_default_str();
  app.add_option("--out", out_path, "JSON output file")->required();
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;

  adcs::dds::LoadQosFile(qos);
  adcs::dds::Participant participant(adcs::dds::ParticipantOptions{domain, transport, "dbc_interop_driver"});
  std::mutex mutex;
  std::condition_variable arrived;
  std::vector<adcs::msg::WheelTelemetry> samples;
  adcs::dds::Writer<adcs::msg::WheelTorqueCommandPubSubType> writer(
      participant, adcs::idl::kWheelTorqueCommandTopic, adcs::idl::qos::kLockstepWriter);
  adcs::dds::Reader<adcs::msg::WheelTelemetryPubSubType> reader(
      participant, adcs::idl::kWheelTelemetryTopic, adcs::idl::qos::kLockstepReader,
      [&](const adcs::msg::WheelTelemetry& s, const adcs::dds::fdds::SampleInfo&, std::int64_t) {
        const std::lock_guard<std::mutex> lock(mutex);
        samples.push_back(s);
        arrived.notify_all();
      });
  const auto discovery = std::chrono::milliseconds(static_cast<std::int64_t>(discovery_s * 1e3));
  if (!writer.WaitForMatch(1, discovery)) {
    spdlog::error("dbc_interop_driver: no wheel_bridge reader matched within {} s", discovery_s);
    return 2;
  }
  const auto end_discovery = std::chrono::steady_clock::now() + discovery;
  while (reader.matched() < 1 && std::chrono::steady_clock::now() < end_discovery) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (reader.matched() < 1) {
    spdlog::error("dbc_interop_driver: no wheel_bridge telemetry writer matched within {} s", discovery_s);
    return 2;
  }

  const auto torques = CommandTorques(commands, seed, 3000);  // |T| <= 0.9 N m
  nlohmann::json sent = nlohmann::json::array();
  adcs::msg::WheelTorqueCommand command;
  command.satellite_id(adcs::idl::kDefaultSatelliteId);
  int rc = 0;
  const auto answer_wait = std::chrono::milliseconds(static_cast<std::int64_t>(answer_wait_s * 1e3));
  for (int i = 0; i < commands; ++i) {
    const auto seq = static_cast<std::uint64_t>(i + 1);
    const auto& t = torques[static_cast<std::size_t>(i)];
    command.stamp().seq(seq);
    command.stamp().mono_ns(adcs::rt::NowNs());
    command.stamp().real_ns(adcs::rt::RealNowNs());
    command.wheel_torque_cmd_nm({t[0], t[1], t[2]});
    writer.Write(command);
    sent.push_back({{"seq", seq}, {"torque_nm", {t[0], t[1], t[2]}}});
    std::unique_lock<std::mutex> lock(mutex);
    const bool answered = arrived.wait_for(lock, answer_wait, [&] {
      return !samples.empty() && samples.back().answers().seq() == seq;
    });
    if (!answered) {
      spdlog::error("dbc_interop_driver: command {} not answered within {} s", seq, answer_wait_s);
      rc = 1;
      break;
    }
  }
  nlohmann::json telemetry = nlohmann::json::array();
  {
    const std::lock_guard<std::mutex> lock(mutex);
    for (const auto& s : samples) telemetry.push_back(SampleJson(s));
  }
  std::ofstream out(out_path);
  out << nlohmann::json{{"domain", domain}, {"seed", seed}, {"commands", sent},
                        {"telemetry", telemetry}}.dump(1) << "\n";
  if (!out) {
    spdlog::error("dbc_interop_driver: cannot write {}", out_path);
    return 1;
  }
  spdlog::info("dbc_interop_driver: {} command(s) sent, {} telemetry sample(s) received",
               sent.size(), telemetry.size());
  return rc;
}
