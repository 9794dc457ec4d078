// adcs_multisat_plant: issue #15's alternative layout, the plant side. One participant and one
// realtime loop thread integrate M satellites' plants (adcs_plant's ScenarioPlant of the
// scenario) and publish each one's attitude, body rate and wheel telemetry (the controller's
// law needs h_w) as one keyed instance per satellite on one writer per topic; one reader takes
// the torque commands of all M, demultiplexed by satellite_id. A satellite whose command is
// older than the reader's deadline, or older than its last DDS deadline miss, gets zero torque
// (as plant_sim). Prints one JSON line at the end (deploy/RIG.md "Two layouts").
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include "adcs/common/cli_parse.h"
#include "adcs/common/wheel_model.h"
#include "adcs/dds/node_harness.h"
#include "adcs/dds/received.h"
#include "adcs/idl/topics.h"
#include "adcs/plant/scenario.h"
#include "adcs/plant/scenario_plant.h"
#include "adcs/rt/clock.h"
#include "multisat.h"

namespace adcs::multisat {
namespace {

class MultisatPlant {
 public:
  explicit MultisatPlant(const MultisatOptions& o)
      : o_(o),
        scenario_(plant::LoadScenario(o.scenario_file)),
        participant_(MultisatParticipant(o, "multisat_plant")),
        attitude_writer_(participant_, idl::kAttitudeTopic, idl::qos::kRtSensorWriter),
        rate_writer_(participant_, idl::kBodyRateTopic, idl::qos::kRtSensorWriter),
        wheel_writer_(participant_, idl::kWheelTelemetryTopic, idl::qos::kRtSensorWriter),
        commands_(participant_, idl::kWheelTorqueCommandTopic, idl::qos::kRtCommandReader,
                  {o.satellites, o.first_id}, &dds::TorqueCommandOf) {
    scenario_.SetControlRate(o.rig.rate_hz);
    steps_per_period_ = scenario_.StepsPerControlPeriod();
    plant_step_ns_ = static_cast<std::int64_t>(std::llround(scenario_.plant_step_s * 1e9));
    command_deadline_ns_ = commands_.deadline_ns();
    satellites_ = std::make_unique<Satellite[]>(o.satellites);
    for (std::uint32_t i = 0; i < o.satellites; ++i) {
      satellites_[i].plant = std::make_unique<plant::ScenarioPlant>(scenario_);
    }
    spdlog::info("multisat_plant: satellites {}..{}, scenario {}, plant step {} s, {:.1f} Hz",
                 o.first_id, o.first_id + o.satellites - 1, scenario_.name,
                 scenario_.plant_step_s, o.rig.rate_hz);
  }

  ~MultisatPlant() { harness_.reset(); }  // the loop joined before the state it uses goes

  dds::Outcome Run() {
    if (!WaitForPeer(o_, [this] {
          return commands_.matched() > 0 && attitude_writer_.matched() > 0 &&
                 rate_writer_.matched() > 0 && wheel_writer_.matched() > 0;
        }, "controller")) {
      return dds::Outcome::kStopped;
    }
    harness_ = std::make_unique<dds::NodeHarness>(participant_, "multisat_plant", o_.first_id,
                                                  o_.rig.rt);
    // As plant_sim: step 0, and so every sensor instant, on a multiple of the control period.
    const rt::LoopPhase sensor_instants{plant_step_ns_ * steps_per_period_, 0};
    const auto cycles = static_cast<std::size_t>(o_.seconds * 1e9 / static_cast<double>(plant_step_ns_));
    harness_->StartLoop({plant_step_ns_, sensor_instants, cycles,
                         [this](std::int64_t now_ns) { return Cycle(now_ns); }});
    dds::NodeHarness::Supervision supervision;
    supervision.duration_s = o_.seconds;
    supervision.tick = std::chrono::milliseconds(20);
    supervision.deadline_misses = [this] { return commands_.matched_deadline_misses(); };
    harness_->Supervise(supervision);
    harness_->Stop();
    std::cout << Json().dump() << std::endl;
    return dds::Outcome::kDone;
  }

 private:
  struct Satellite {
    std::unique_ptr<plant::ScenarioPlant> plant;
    Eigen::Vector3d held_cmd_nm{Eigen::Vector3d::Zero()};
    std::int64_t last_cmd_rx_ns{-1};
    std::int64_t first_cmd_rx_ns{-1};  // the loop closed [ns, CLOCK_MONOTONIC]
    std::uint64_t misses_seen{0};
    std::int64_t miss_time_ns{0};
    std::uint64_t commands_used{0};
    std::uint64_t stale_steps{0};  // zero torque after the first command
  };

  // The loop thread: every satellite's plant steps due by intended_ns (one, after a late cycle
  // more: the plants keep the wall clock's pace, as plant_sim's).
  bool Cycle(std::int64_t intended_ns) noexcept {
    if (first_cycle_ns_ < 0) first_cycle_ns_ = intended_ns;
    const long due_steps = static_cast<long>((intended_ns - first_cycle_ns_) / plant_step_ns_) + 1;
    while (step_ < due_steps) {
      for (std::uint32_t i = 0; i < o_.satellites; ++i) Step(i, intended_ns);
      ++step_;
    }
    return false;
  }

  void Step(std::uint32_t i, std::int64_t now_ns) noexcept {
    Satellite& sat = satellites_[i];
    if (step_ % steps_per_period_ == 0) {
      Publish(o_.first_id + i, static_cast<std::uint64_t>(step_ / steps_per_period_ + 1), *sat.plant);
    }
    if (const std::uint64_t misses = commands_.deadline_misses(i); misses != sat.misses_seen) {
      sat.misses_seen = misses;
      sat.miss_time_ns = now_ns;
    }
    const auto cmd = commands_.latest(i).Load();
    const bool fresh = cmd && now_ns - cmd->rx_mono_ns <= command_deadline_ns_ &&
                       cmd->rx_mono_ns > sat.miss_time_ns;
    if (fresh) {
      if (cmd->rx_mono_ns != sat.last_cmd_rx_ns) {
        sat.last_cmd_rx_ns = cmd->rx_mono_ns;
        if (sat.first_cmd_rx_ns < 0) sat.first_cmd_rx_ns = cmd->rx_mono_ns;
        ++sat.commands_used;
      }
      for (int k = 0; k < 3; ++k) sat.held_cmd_nm(k) = cmd->wheel_torque_cmd_nm[static_cast<std::size_t>(k)];
    } else {
      sat.held_cmd_nm.setZero();  // no fresh command: zero wheel torque
      if (sat.first_cmd_rx_ns >= 0) ++sat.stale_steps;
    }
    sat.plant->Advance(sat.held_cmd_nm);
  }

  // Satellite `id`'s measurement `seq` (perfect sensors), one instance of each writer.
  void Publish(std::uint32_t id, std::uint64_t seq, const plant::ScenarioPlant& p) noexcept {
    const std::int64_t mono_ns = rt::NowNs();
    const std::int64_t real_ns = rt::RealNowNs();
    const plant::PlantState& state = p.state();
    for (auto* stamp : {&attitude_.stamp(), &rate_.stamp(), &wheels_.stamp()}) {
      stamp->seq(seq);
      stamp->mono_ns(mono_ns);
      stamp->real_ns(real_ns);
    }
    attitude_.satellite_id(id);
    rate_.satellite_id(id);
    wheels_.satellite_id(id);
    attitude_.sim_time_s(p.time_s());
    rate_.sim_time_s(p.time_s());
    wheels_.sim_time_s(p.time_s());
    for (std::size_t k = 0; k < 4; ++k) attitude_.q_IB()[k] = state.q_IB()(static_cast<Eigen::Index>(k));
    for (std::size_t k = 0; k < 3; ++k) {
      const auto e = static_cast<Eigen::Index>(k);
      rate_.w_IB_B()[k] = state.w_IB_B()(e);
      auto& w = wheels_.wheels()[k];
      w.momentum_nms(state.h_w_B()(e));
      w.speed_radps(adcs::WheelSpeed(state.h_w_B()(e), scenario_.plant.wheel_rotor_inertia_kgm2));
      w.applied_torque_nm(state.hdot_w_B()(e));
      w.status(adcs::msg::WHEEL_STATUS_ENABLED);
      w.telemetry_tx(seq);
    }
    wheel_writer_.Write(wheels_);
    rate_writer_.Write(rate_);
    attitude_writer_.Write(attitude_);
  }

  nlohmann::json Json() const {
    const nlohmann::json timing = harness_->TimingJson();
    nlohmann::json per = nlohmann::json::array();
    std::uint64_t misses = 0, stale = 0, closed = 0;
    std::int64_t last_closed_ns = -1;
    for (std::uint32_t i = 0; i < o_.satellites; ++i) {
      const Satellite& sat = satellites_[i];
      per.push_back({{"id", o_.first_id + i},
                     {"commands_received", commands_.admitted(i)},
                     {"commands_used", sat.commands_used},
                     {"stale_steps", sat.stale_steps},
                     {"deadline_misses", commands_.deadline_misses(i)}});
      misses += commands_.deadline_misses(i);
      stale += sat.stale_steps;
      if (sat.first_cmd_rx_ns >= 0) {
        ++closed;
        last_closed_ns = std::max(last_closed_ns, sat.first_cmd_rx_ns);
      }
    }
    // The last satellite's first command as CLOCK_REALTIME [s], for the launch-to-closed time.
    const double last_closed_real_s =
        last_closed_ns < 0 ? 0.0
                           : static_cast<double>(rt::RealNowNs() - (rt::NowNs() - last_closed_ns)) * 1e-9;
    nlohmann::json j = {{"process", "multisat_plant"},
                        {"satellites", o_.satellites},
                        {"first_id", o_.first_id},
                        {"rate_hz", o_.rig.rate_hz},
                        {"loop_period_ns", plant_step_ns_},
                        {"cycles", timing.value("cycles", 0)},
                        {"overruns", timing.value("overruns", 0)},
                        {"wake_latency_p99_us", timing["wake_latency_ns"].value("p99", 0) * 1e-3},
                        {"sched", timing.value("sched", "")},
                        {"deadline_misses", misses},
                        {"deadline_misses_matched", commands_.matched_deadline_misses()},
                        {"stale_steps", stale},
                        {"foreign_commands", commands_.foreign()},
                        {"rejected_commands", commands_.faults().total()},
                        {"loops_closed", closed},
                        {"last_loop_closed_real_s", last_closed_real_s},
                        {"failed_writes", attitude_writer_.failed_writes() + rate_writer_.failed_writes() + wheel_writer_.failed_writes()},
        {"per_satellite", per}};
    j.update(ProcessUsageJson());
    return j;
  }

  MultisatOptions o_;
  plant::Scenario scenario_;
  dds::Participant participant_;
  dds::Writer<adcs::msg::AttitudePubSubType> attitude_writer_;
  dds::Writer<adcs::msg::BodyRatePubSubType> rate_writer_;
  dds::Writer<adcs::msg::WheelTelemetryPubSubType> wheel_writer_;
  SatelliteDemux<adcs::msg::WheelTorqueCommandPubSubType, ReceivedTorqueCommand> commands_;
  std::unique_ptr<dds::NodeHarness> harness_;
  int steps_per_period_{1};
  std::int64_t plant_step_ns_{0};
  std::int64_t command_deadline_ns_{0};  // the command reader's: an older command is stale
  // The loop thread's (read by Json() after the loop was joined).
  std::unique_ptr<Satellite[]> satellites_;
  adcs::msg::Attitude attitude_;
  adcs::msg::BodyRate rate_;
  adcs::msg::WheelTelemetry wheels_;
  std::int64_t first_cycle_ns_{-1};
  long step_{0};
};

}  // namespace
}  // namespace adcs::multisat

int main(int argc, char** argv) {
  CLI::App app{"adcs_multisat_plant: M satellites' plants in one process and one loop (benchmark)"};
  adcs::multisat::MultisatOptions options;
  adcs::multisat::AddMultisatOptions(app, options);
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;
  return adcs::dds::RunMain("multisat_plant", [&] {
    adcs::dds::SetUpRig(options.rig);
    adcs::multisat::MultisatPlant plant(options);
    return plant.Run();
  });
}
