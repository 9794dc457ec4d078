// adcs_multisat_controller: issue #15's alternative layout, the controller side. One
// participant and one realtime loop thread run M attitude laws (adcs_control's, from the
// preset, default the controller's pd_smc.yaml): one reader per sensor topic, demultiplexed by
// satellite_id into each satellite's latest-value slots, and one writer of M keyed command
// instances. A satellite whose inputs are missing, older than the readers' deadline or than its
// last DDS deadline miss gets a safe-mode command (zero torque), and its law is reset when
// fresh data returns (as the controller). Stops after --seconds or when the plant left. Prints
// one JSON line at the end (deploy/RIG.md "Two layouts").
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <iostream>
#include <memory>
#include <thread>

#include "adcs/common/cli_parse.h"
#include "adcs/common/control_rate.h"
#include "adcs/config/scenario_reference.h"
#include "adcs/control/controller_config.h"
#include "adcs/dds/node_harness.h"
#include "adcs/idl/topics.h"
#include "adcs/rt/clock.h"
#include "multisat.h"
#include "controller_node.h"

namespace adcs::multisat {
namespace {

using controller::AttitudeOf;
using controller::MeasuredAttitude;
using controller::MeasuredRate;
using controller::MeasuredWheels;
using controller::RateOf;
using controller::WheelsOf;

struct ControllerOptions {
  MultisatOptions common;
  std::string controller_file{"deploy/controllers/pd_smc.yaml"};
  /// Wake this long after each sensor instant of the plant on this host [µs] (as the controller).
  std::int64_t phase_us{500};
};

class MultisatController {
 public:
  explicit MultisatController(const ControllerOptions& options)
      : o_(options.common),
        phase_us_(options.phase_us),
        period_ns_(ControlPeriodNs(o_.rig.rate_hz)),
        participant_(MultisatParticipant(o_, "multisat_controller")),
        command_writer_(participant_, idl::kWheelTorqueCommandTopic, idl::qos::kRtCommandWriter),
        attitude_(participant_, idl::kAttitudeTopic, idl::qos::kRtSensorReader,
                  {o_.satellites, o_.first_id}, &AttitudeOf),
        rate_(participant_, idl::kBodyRateTopic, idl::qos::kRtSensorReader,
              {o_.satellites, o_.first_id}, &RateOf),
        wheels_(participant_, idl::kWheelTelemetryTopic, idl::qos::kRtSensorReader,
                {o_.satellites, o_.first_id}, &WheelsOf) {
    if (phase_us_ * 1000 >= period_ns_) {
      throw std::invalid_argument("--phase-us must be less than the control period");
    }
    const control::ControllerConfig preset = control::LoadControllerConfig(options.controller_file);
    const config::ScenarioReference reference = config::LoadReference(o_.scenario_file);
    satellites_ = std::make_unique<Satellite[]>(o_.satellites);
    for (std::uint32_t i = 0; i < o_.satellites; ++i) {
      satellites_[i].law = control::MakeLaw(preset, {reference.q_IR, reference.w_IR_B},
                                            ControlPeriodS(o_.rig.rate_hz));
    }
    max_age_ns_ = std::min({attitude_.deadline_ns(), rate_.deadline_ns(), wheels_.deadline_ns()});
    spdlog::info("multisat_controller: satellites {}..{}, law {} ({}), {:.1f} Hz", o_.first_id,
                 o_.first_id + o_.satellites - 1, preset.name, satellites_[0].law->name(),
                 o_.rig.rate_hz);
  }

  ~MultisatController() { harness_.reset(); }  // the loop joined before the state it uses goes

  dds::Outcome Run() {
    if (!WaitForPeer(o_, [this] { return PlantMatched() && command_writer_.matched() > 0; },
                     "multisat_plant")) {
      return dds::Outcome::kStopped;
    }
    harness_ = std::make_unique<dds::NodeHarness>(participant_, "multisat_controller",
                                                  o_.first_id, o_.rig.rt);
    // As the controller's --phase-lock clock: phase_us after each of the plant's sensor instants.
    harness_->StartLoop({period_ns_, rt::LoopPhase{period_ns_, phase_us_ * 1000},
                         static_cast<std::size_t>(o_.seconds * 1e9 / static_cast<double>(period_ns_)) + 16,
                         [this](std::int64_t now_ns) { return Cycle(now_ns); }});
    dds::NodeHarness::Supervision supervision;
    supervision.duration_s = o_.seconds;
    supervision.tick = std::chrono::milliseconds(20);
    supervision.wait = [this] {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (!PlantMatched()) plant_gone_.store(true, std::memory_order_relaxed);
    };
    supervision.deadline_misses = [this] { return MatchedDeadlineMisses(); };
    harness_->Supervise(supervision);
    harness_->Stop();
    std::cout << Json().dump() << std::endl;
    return dds::Outcome::kDone;
  }

 private:
  struct Satellite {
    std::unique_ptr<control::AttitudeLaw> law;
    bool safe{true};
    std::uint64_t misses_seen{0};
    std::int64_t miss_time_ns{0};
    std::uint64_t seq{0};
    std::uint64_t sent{0};
    std::uint64_t safe_commands{0};
    std::uint64_t safe_episodes{0};  // entries into safe mode after control began
    bool controlled_once{false};
  };

  bool PlantMatched() const {
    return attitude_.matched() > 0 && rate_.matched() > 0 && wheels_.matched() > 0;
  }
  std::uint64_t MatchedDeadlineMisses() const {
    return attitude_.matched_deadline_misses() + rate_.matched_deadline_misses() +
           wheels_.matched_deadline_misses();
  }

  // The loop thread: every satellite's law once, on its newest samples.
  bool Cycle(std::int64_t intended_ns) noexcept {
    // Ages are judged when the cycle actually runs (as the controller).
    const std::int64_t now_ns = std::max(intended_ns, rt::NowNs());
    for (std::uint32_t i = 0; i < o_.satellites; ++i) ControlOne(i, now_ns);
    return plant_gone_.load(std::memory_order_relaxed);
  }

  void ControlOne(std::uint32_t i, std::int64_t now_ns) noexcept {
    Satellite& sat = satellites_[i];
    const auto a = attitude_.latest(i).Load();
    const auto r = rate_.latest(i).Load();
    const auto w = wheels_.latest(i).Load();
    if (const std::uint64_t misses = attitude_.deadline_misses(i) + rate_.deadline_misses(i) +
                                     wheels_.deadline_misses(i);
        misses != sat.misses_seen) {
      sat.misses_seen = misses;
      sat.miss_time_ns = now_ns;
    }
    const auto fresh = [&](const auto& m) {
      return m && now_ns - m->rx_mono_ns <= max_age_ns_ && m->rx_mono_ns > sat.miss_time_ns;
    };
    control::ControlOutput out;
    const bool ok = fresh(a) && fresh(r) && fresh(w);
    if (ok) {
      if (sat.safe) sat.law->Reset();  // the memory from before the outage is not the present
      sat.safe = false;
      sat.controlled_once = true;
      control::ControlInput in;
      in.q_IB = QuatXyzw(a->values[0], a->values[1], a->values[2], a->values[3]);
      in.w_IB_B = Eigen::Vector3d(r->values[0], r->values[1], r->values[2]);
      in.h_w_B = Eigen::Vector3d(w->values[0], w->values[1], w->values[2]);
      out = sat.law->Update(in);
    } else {
      if (!sat.safe && sat.controlled_once) ++sat.safe_episodes;
      sat.safe = true;
      ++sat.safe_commands;
    }
    const MeasuredAttitude answered = a.value_or(MeasuredAttitude{});
    command_.satellite_id(o_.first_id + i);
    controller::FillCommand(command_, ++sat.seq, out, answered, ok ? r->seq : 0, !ok);
    if (command_writer_.Write(command_)) ++sat.sent;
  }

  nlohmann::json Json() const {
    const nlohmann::json timing = harness_->TimingJson();
    nlohmann::json per = nlohmann::json::array();
    std::uint64_t misses = 0, safe = 0, episodes = 0;
    for (std::uint32_t i = 0; i < o_.satellites; ++i) {
      const Satellite& sat = satellites_[i];
      const std::uint64_t m = attitude_.deadline_misses(i) + rate_.deadline_misses(i) +
                              wheels_.deadline_misses(i);
      per.push_back({{"id", o_.first_id + i},
                     {"commands_sent", sat.sent},
                     {"safe_commands", sat.safe_commands},
                     {"safe_episodes", sat.safe_episodes},
                     {"deadline_misses", m}});
      misses += m;
      safe += sat.safe_commands;
      episodes += sat.safe_episodes;
    }
    nlohmann::json j = {
        {"process", "multisat_controller"},
        {"satellites", o_.satellites},
        {"first_id", o_.first_id},
        {"rate_hz", o_.rig.rate_hz},
        {"loop_period_ns", period_ns_},
        {"cycles", timing.value("cycles", 0)},
        {"overruns", timing.value("overruns", 0)},
        {"wake_latency_p99_us", timing["wake_latency_ns"].value("p99", 0) * 1e-3},
        {"wake_latency_max_us", timing["wake_latency_ns"].value("max", 0) * 1e-3},
        {"sched", timing.value("sched", "")},
        {"deadline_misses", misses},
        {"deadline_misses_matched", MatchedDeadlineMisses()},
        {"safe_commands", safe},
        {"safe_episodes", episodes},
        {"foreign_samples", attitude_.foreign() + rate_.foreign() + wheels_.foreign()},
        {"rejected_samples",
         attitude_.faults().total() + rate_.faults().total() + wheels_.faults().total()},
        {"failed_writes", command_writer_.failed_writes()},
        {"per_satellite", per}};
    j.update(ProcessUsageJson());
    return j;
  }

  MultisatOptions o_;
  std::int64_t phase_us_;
  std::int64_t period_ns_;
  dds::Participant participant_;
  dds::Writer<adcs::msg::WheelTorqueCommandPubSubType> command_writer_;
  SatelliteDemux<adcs::msg::AttitudePubSubType, MeasuredAttitude> attitude_;
  SatelliteDemux<adcs::msg::BodyRatePubSubType, MeasuredRate> rate_;
  SatelliteDemux<adcs::msg::WheelTelemetryPubSubType, MeasuredWheels> wheels_;
  std::unique_ptr<dds::NodeHarness> harness_;
  std::int64_t max_age_ns_{0};  // the readers' smallest deadline: older data is stale
  std::atomic<bool> plant_gone_{false};
  // The loop thread's (read by Json() after the loop was joined).
  std::unique_ptr<Satellite[]> satellites_;
  adcs::msg::WheelTorqueCommand command_;
};

}  // namespace
}  // namespace adcs::multisat

int main(int argc, char** argv) {
  CLI::App app{"adcs_multisat_controller: M satellites' laws in one process and one loop (benchmark)"};
  adcs::multisat::ControllerOptions options;
  adcs::multisat::AddMultisatOptions(app, options.common);
  app.add_option("-c,--controller", options.controller_file, "controller preset YAML")
      ->capture_default_str();
  app.add_option("--phase-us", options.phase_us,
                 "wake this long after each sensor instant of the plant [µs]")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;
  return adcs::dds::RunMain("multisat_controller", [&] {
    adcs::dds::SetUpRig(options.common.rig);
    adcs::multisat::MultisatController controller(options);
    return controller.Run();
  });
}
