#include "plant_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <thread>

#include "adcs/idl/topics.h"
#include "adcs/common/wheel_model.h"
#include "adcs/rt/clock.h"
#include "adcs/rt/stop_signal.h"

namespace adcs::plant_node {
namespace {

bool Lockstep(const PlantOptions& o) { return o.rig.clock == dds::ClockMode::kLockstep; }

const char* WheelSourceName(const PlantOptions& o) {
  return o.wheel_source == WheelSource::kBus ? "bus" : "model";
}

Eigen::Vector3d ToVector(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

}  // namespace

PlantNode::PlantNode(const PlantOptions& options) : options_(options) {
  scenario_ = plant::LoadScenario(options.scenario_file);
  scenario_.SetControlRate(options.rig.rate_hz);
  if (options.duration_s > 0.0) scenario_.duration_s = options.duration_s;
  if (!scenario_.sensor_faults.empty() && Lockstep(options)) {
    throw std::runtime_error(options.scenario_file + ": key 'sensor_faults': sensor faults need "
                             "--clock realtime (in lockstep a sample the controller rejects is "
                             "never answered, which ends the run)");
  }
  steps_per_period_ = scenario_.StepsPerControlPeriod();
  total_steps_ = scenario_.ControlPeriods() * steps_per_period_;

  std::filesystem::create_directories(options.out_dir);
  plant_ = std::make_unique<plant::ScenarioPlant>(scenario_);
  metrics_ = std::make_unique<plant::MetricsAccumulator>(scenario_);
  csv_ = std::make_unique<plant::TrajectoryCsvWriter>(options.out_dir + "/trajectory.csv",
                                                      scenario_.plant_step_s, options.csv_every_s);
  trajectory_ring_ = std::make_unique<rt::SpscRing<plant::TrajectorySample, 16384>>();
  round_trip_ring_ = std::make_unique<rt::SpscRing<std::int64_t, 4096>>();
  round_trips_ns_.reserve(static_cast<std::size_t>(scenario_.ControlPeriods()));

  participant_ = std::make_unique<dds::Participant>(dds::EffectiveParticipant(options.rig, "plant_sim"));
  sensors_ = std::make_unique<SensorOutput>(*participant_,
                                            Lockstep(options) ? adcs::idl::qos::kLockstepWriter : adcs::idl::qos::kRtSensorWriter,
                                            options.rig.satellite_id, scenario_.plant,
                                            Lockstep(options), scenario_.sensor_faults);
  commands_ = std::make_unique<CommandInput>(
      *participant_, idl::kWheelTorqueCommandTopic,
      Lockstep(options) ? adcs::idl::qos::kLockstepReader : adcs::idl::qos::kRtCommandReader,
      options.rig.satellite_id, &dds::TorqueCommandOf);
  if (options.wheel_source == WheelSource::kBus) {
    wheels_ = std::make_unique<WheelInput>(
        *participant_, options.measured_wheel_topic,
        Lockstep(options) ? adcs::idl::qos::kLockstepReader : adcs::idl::qos::kRtSensorReader,
        options.rig.satellite_id, &MeasuredWheelsOf);
    spdlog::info("plant_sim: wheels measured on the bus, from '{}'", options.measured_wheel_topic);
  }
  spdlog::info("plant_sim: scenario {} ({} s, plant step {} s, {:.1f} Hz sensors/control, "
               "clock {})", scenario_.name, scenario_.duration_s, scenario_.plant_step_s,
               options.rig.rate_hz, Lockstep(options) ? "lockstep" : "realtime");
}

PlantNode::~PlantNode() {
  harness_.reset();  // the loop stopped and joined before the state its cycle uses goes
}

void PlantNode::WaitForController() {
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::duration<double>(options_.rig.discovery_timeout_s);
  const int observers = Lockstep(options_) ? options_.wait_for_observers : 0;
  const int set_observers = Lockstep(options_) ? options_.wait_for_set_observers : 0;
  const auto set_observed = [&] {
    return set_observers == 0 || sensors_->SetReadersMatched() >= commands_->matched() + set_observers;
  };
  while (!sensors_->ControllerMatched() || commands_->matched() == 0 ||
         (wheels_ && wheels_->matched() == 0) || !sensors_->ReadersMatched(observers, !wheels_) ||
         !set_observed()) {
    if (rt::StopRequested().load()) return;
    if (std::chrono::steady_clock::now() > end) {
      throw dds::DiscoveryTimeout(fmt::format(
          "no controller appeared on DDS domain {} within {:.1f} s (sensor readers matched: {}, "
          "command writers matched: {}{}{}{})", options_.rig.participant.domain_id,
          options_.rig.discovery_timeout_s, sensors_->ControllerMatched() ? "all" : "not all",
          commands_->matched(),
          wheels_ ? fmt::format(", measured-wheel writers on '{}' matched: {}",
                                options_.measured_wheel_topic, wheels_->matched())
                  : std::string(),
          sensors_->ReadersMatched(observers, !wheels_)
              ? std::string()
              : fmt::format("; fewer than {} observer(s) on the sensor topics", observers),
          set_observed() ? std::string()
                         : fmt::format("; fewer than {} observer(s) on the sensor set",
                                       set_observers)));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  spdlog::info("plant_sim: controller matched");
}

void PlantNode::Record(const plant::TrajectorySample& s) {
  metrics_->Add(s);
  csv_->Add(s);
  ++recorded_;
}

dds::Outcome PlantNode::Run() {
  WaitForController();
  if (rt::StopRequested().load()) return dds::Outcome::kStopped;
  harness_ = std::make_unique<dds::NodeHarness>(*participant_, "plant_sim",
                                                options_.rig.satellite_id, options_.rig.rt);
  const auto start = std::chrono::steady_clock::now();
  const bool completed = Lockstep(options_) ? RunLockstep() : RunRealtime();
  const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - start;
  Finish(completed, wall.count());
  return completed ? dds::Outcome::kDone : dds::Outcome::kStopped;
}

bool PlantNode::RunLockstep() {
  harness_->LockMemory();
  const auto timeout = std::chrono::milliseconds(
      static_cast<long>(std::llround(options_.answer_timeout_s * 1000.0)));
  const long periods = scenario_.ControlPeriods();
  for (long k = 0; k < periods; ++k) {
    const auto seq = static_cast<std::uint64_t>(k + 1);
    sensors_->Publish(seq, plant_->time_s(), plant_->state(), flags_);
    const auto answer = commands_->slot().WaitFor(
        [seq](const ReceivedTorqueCommand& c) { return c.answers.seq == seq; }, timeout,
        rt::StopRequested());
    if (!answer) {
      if (rt::StopRequested().load()) return false;
      throw dds::PeerLost("controller",
                          fmt::format("the controller did not answer step {} (t = {:.3f} s) "
                                      "within {:.1f} s", k, plant_->time_s(),
                                      options_.answer_timeout_s));
    }
    round_trips_ns_.push_back(answer->rx_mono_ns - answer->answers.mono_ns);
    sensors_->PublishReceipt(*answer);
    commands_used_.fetch_add(1, std::memory_order_relaxed);
    flags_.commands_rx = commands_used_.load();
    const Eigen::Vector3d cmd = ToVector(answer->wheel_torque_cmd_nm);
    const Eigen::Vector3d s = ToVector(answer->sliding_variable);
    std::optional<MeasuredWheels> measured;
    if (wheels_) {
      // The wheels on the bus: their state after applying this command drives the period.
      const std::uint64_t command_seq = answer->stamp.seq;
      measured = wheels_->slot().WaitFor(
          [command_seq](const MeasuredWheels& m) { return m.usable && m.answers_seq == command_seq; },
          timeout, rt::StopRequested());
      if (!measured) {
        if (rt::StopRequested().load()) return false;
        throw dds::PeerLost("wheels",
                            fmt::format("the wheels did not answer command {} (step {}, "
                                        "t = {:.3f} s) on '{}' within {:.1f} s", answer->stamp.seq, k,
                                        plant_->time_s(), options_.measured_wheel_topic,
                                        options_.answer_timeout_s));
      }
      wheel_samples_used_.fetch_add(1, std::memory_order_relaxed);
    }
    for (int j = 0; j < steps_per_period_; ++j) {
      Record(plant::SampleBeforeStep(*plant_, cmd, s));
      if (measured) {
        plant_->AdvanceWithMeasuredWheels(ToVector(measured->applied_torque_nm),
                                          ToVector(measured->momentum_nms));
      } else {
        plant_->Advance(cmd);
      }
    }
  }
  return true;
}

bool PlantNode::Cycle(std::int64_t intended_ns) noexcept {
  // The plant keeps the wall clock's pace: after a late cycle (the loop skipped whole periods)
  // it integrates the missed steps at once, so simulated time stays equal to the time since
  // step 0 and the sensor instants stay on the control-period grid the controller wakes on.
  if (first_cycle_ns_ < 0) first_cycle_ns_ = intended_ns;
  const long due_steps = static_cast<long>((intended_ns - first_cycle_ns_) / plant_step_ns_) + 1;
  if (const long behind = due_steps - plant_->step_count(); behind > 1) {
    caught_up_steps_.fetch_add(static_cast<std::uint64_t>(behind - 1), std::memory_order_relaxed);
  }
  bool done = false;
  while (!done && plant_->step_count() < due_steps) done = Step(intended_ns);
  sim_time_s_.store(plant_->time_s(), std::memory_order_relaxed);
  return done;
}

bool PlantNode::Step(std::int64_t now_ns) noexcept {
  const long step = plant_->step_count();
  if (step % steps_per_period_ == 0) {
    sensors_->Publish(static_cast<std::uint64_t>(step / steps_per_period_ + 1), plant_->time_s(),
                      plant_->state(), flags_);
  }
  if (const std::uint64_t misses = commands_->deadline_misses(); misses != misses_seen_) {
    misses_seen_ = misses;
    miss_time_ns_ = now_ns;
  }
  const auto cmd = commands_->latest().Load();
  const bool fresh = cmd && now_ns - cmd->rx_mono_ns <= commands_->deadline_ns() &&
                     cmd->rx_mono_ns > miss_time_ns_;
  if (fresh) {
    if (cmd->rx_mono_ns != last_cmd_rx_ns_) {  // each received command once (seqs are per writer)
      last_cmd_rx_ns_ = cmd->rx_mono_ns;
      commands_used_.fetch_add(1, std::memory_order_relaxed);
      if (cmd->answers.seq != 0) {
        round_trip_ring_->TryPush(cmd->rx_mono_ns - cmd->answers.mono_ns);
        sensors_->PublishReceipt(*cmd);
      }
      // A command with torque computed from an attitude or rate sample a sensor fault made
      // invalid: torque commanded from bad data (the fault campaign's column that must stay 0).
      if (!cmd->safe_mode && sensors_->Invalid(cmd->answers.seq, cmd->rate_seq) &&
          ToVector(cmd->wheel_torque_cmd_nm).squaredNorm() > 0.0) {
        torque_from_bad_data_.fetch_add(1, std::memory_order_relaxed);
      }
    }
    held_cmd_nm_ = ToVector(cmd->wheel_torque_cmd_nm);
    held_s_ = ToVector(cmd->sliding_variable);
    had_command_ = true;
    safe_ = false;
    safe_run_steps_ = 0;
  } else {
    if (had_command_ && !safe_) safe_episodes_.fetch_add(1, std::memory_order_relaxed);
    safe_ = had_command_;
    held_cmd_nm_.setZero();  // no fresh command: zero wheel torque
    held_s_.setZero();
    if (had_command_) {
      safe_steps_.fetch_add(1, std::memory_order_relaxed);
      longest_safe_steps_ = std::max(longest_safe_steps_, ++safe_run_steps_);
    }
  }
  flags_.safe = !fresh;
  flags_.commands_rx = commands_used_.load(std::memory_order_relaxed);
  for (int i = 0; i < 3; ++i) {
    flags_.saturated[static_cast<std::size_t>(i)] =
        std::abs(held_cmd_nm_(i)) > scenario_.plant.wheel_torque_limit_nm;
  }
  plant::TrajectorySample sample = plant::SampleBeforeStep(*plant_, held_cmd_nm_, held_s_);
  // S is the law's only from a fresh command that is not the controller's safe mode (S = 0).
  sample.commanded = fresh && !cmd->safe_mode;
  trajectory_ring_->TryPush(sample);
  if (wheels_) {
    AdvanceWithBusWheels(now_ns);
  } else {
    plant_->Advance(held_cmd_nm_);
  }
  return plant_->step_count() >= total_steps_ || rt::StopRequested().load(std::memory_order_relaxed);
}

void PlantNode::AdvanceWithBusWheels(std::int64_t now_ns) noexcept {
  const auto m = wheels_->latest().Load();
  const bool fresh = m && m->usable && now_ns - m->rx_mono_ns <= wheels_->deadline_ns();
  if (fresh) {
    if (m->rx_mono_ns != last_wheel_rx_ns_) {
      last_wheel_rx_ns_ = m->rx_mono_ns;
      wheel_samples_used_.fetch_add(1, std::memory_order_relaxed);
    }
    wheels_stale_ = false;
    plant_->AdvanceWithMeasuredWheels(ToVector(m->applied_torque_nm), ToVector(m->momentum_nms));
    return;
  }
  if (!wheels_stale_) wheel_stale_episodes_.fetch_add(1, std::memory_order_relaxed);
  wheels_stale_ = true;
  wheel_stale_steps_.fetch_add(1, std::memory_order_relaxed);
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  // No usable measurement: zero body torque, the wheel momentum left as it was.
  plant_->AdvanceWithMeasuredWheels(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(kNan));
}

bool PlantNode::RunRealtime() {
  const auto plant_step_ns = static_cast<std::int64_t>(std::llround(scenario_.plant_step_s * 1e9));
  plant_step_ns_ = plant_step_ns;
  harness_->OnChange(safe_episodes_, [this](std::uint64_t e) {
    spdlog::warn("plant_sim: ZERO WHEEL TORQUE: torque commands missed their deadline "
                 "(episode {}, t = {:.2f} s)", e, sim_time_s_.load(std::memory_order_relaxed));
  });
  harness_->OnChange(wheel_stale_episodes_, [this](std::uint64_t e) {
    spdlog::warn("plant_sim: ZERO BODY TORQUE: measured wheel telemetry on '{}' missing, "
                 "stale or timed out (episode {}, t = {:.2f} s)",
                 options_.measured_wheel_topic, e, sim_time_s_.load(std::memory_order_relaxed));
  });
  harness_->OnChangeEverySecond(caught_up_steps_, [](std::uint64_t c, std::uint64_t before) {
    spdlog::warn("plant_sim: {} late plant step(s) integrated at once to keep the wall "
                 "clock's pace ({} in all)", c - before, c);
  });
  // Step 0, and so every sensor instant, on a multiple of the control period: a controller on
  // this host with the same period wakes at a fixed phase after each sample.
  const rt::LoopPhase sensor_instants{plant_step_ns * steps_per_period_, 0};
  harness_->StartLoop({plant_step_ns, sensor_instants, static_cast<std::size_t>(total_steps_),
                       [this](std::int64_t now_ns) { return Cycle(now_ns); }});
  dds::NodeHarness::Supervision supervision;  // the scenario's end is the loop's: no duration
  supervision.tick = std::chrono::milliseconds(20);
  supervision.drain = [this] {
    while (const auto s = trajectory_ring_->TryPop()) Record(*s);
    while (const auto rtt = round_trip_ring_->TryPop()) round_trips_ns_.push_back(*rtt);
  };
  supervision.report = [this] {
    commands_->ReportChanges();
    if (wheels_) wheels_->ReportChanges();
  };
  supervision.deadline_misses = [this] { return commands_->deadline_misses(); };
  harness_->Supervise(supervision);
  harness_->Stop();
  if (trajectory_ring_->dropped() != 0) {
    spdlog::error("plant_sim: {} trajectory samples were dropped (writer thread behind); the "
                  "metrics miss them", trajectory_ring_->dropped());
  }
  return plant_->step_count() >= total_steps_;
}

void PlantNode::Finish(bool completed, double wall_s) {
  nlohmann::json stats;
  stats["process"] = "plant_sim";
  stats["completed"] = completed;
  stats["plant_steps"] = plant_->step_count();
  stats["recorded_steps"] = recorded_;
  stats["control_steps"] = plant_->step_count() / steps_per_period_;
  stats["wall_time_s"] = wall_s;
  stats["control_steps_per_s"] =
      wall_s > 0.0 ? static_cast<double>(plant_->step_count() / steps_per_period_) / wall_s : 0.0;
  stats["commands_used"] = commands_used_.load();
  stats["zero_torque_episodes"] = safe_episodes_.load();
  stats["zero_torque_steps"] = safe_steps_.load();
  stats["zero_torque_longest_steps"] = longest_safe_steps_;  // the loop was joined
  stats["caught_up_steps"] = caught_up_steps_.load();
  stats["command_deadline_misses"] = commands_->deadline_misses();
  stats["command_foreign_deadline_misses"] = commands_->foreign_deadline_misses();
  stats["command_handovers"] = commands_->handovers();
  stats["command_writers_matched"] = commands_->writers_matched_total();
  stats["sensor_offered_deadline_misses"] = sensors_->deadline_misses();
  stats["rejected_commands"] = commands_->faults().total();
  stats["wheel_source"] = wheels_ ? "bus" : "model";
  stats["sensor_faults"] = {{"configured", scenario_.sensor_faults.size()},
                            {"corrupted_samples", sensors_->faults().corrupted_samples()},
                            {"invalid_samples", sensors_->faults().invalid_samples()},
                            {"torque_from_bad_data", torque_from_bad_data_.load()}};
  if (wheels_) {
    stats["measured_wheels"] = {{"topic", options_.measured_wheel_topic},
                                {"samples_used", wheel_samples_used_.load()},
                                {"stale_episodes", wheel_stale_episodes_.load()},
                                {"stale_steps", wheel_stale_steps_.load()},
                                {"deadline_misses", wheels_->deadline_misses()},
                                {"rejected_samples", wheels_->faults().total()}};
  }
  // Leave the controller's topics before the slow work (percentiles over every cycle of the
  // run: 3.6 million in 1 h at 1 kHz, about a second; the output files), so the controller
  // sees its plant's writers go away at once instead of a silent, still-matched plant whose
  // deadline it would count as missed. The loop was joined (NodeHarness::Stop).
  commands_.reset();
  wheels_.reset();
  sensors_.reset();

  std::vector<std::int64_t> rtt = round_trips_ns_;
  const rt::Percentiles p = rt::Summarize(rtt);
  stats["loop_round_trip_ns"] = {{"p50", p.p50_ns}, {"p99", p.p99_ns}, {"p999", p.p999_ns},
                                 {"max", p.max_ns}, {"count", p.count}};
  stats["sched"] = harness_->rt_report().Describe();
  stats["memory_locked"] = harness_->rt_report().memory_locked;
  if (harness_->has_loop()) stats["timing"] = harness_->TimingJson();
  harness_.reset();
  participant_.reset();

  const plant::Metrics metrics = metrics_->Finish(plant_->state(), wall_s);
  nlohmann::json report = plant::ToJson(metrics);
  report["scenario"] = {{"name", scenario_.name}, {"file", options_.scenario_file}};
  report["rig"] = {{"clock", Lockstep(options_) ? "lockstep" : "realtime"},
                   {"rate_hz", options_.rig.rate_hz},
                   {"transport", options_.rig.participant.profile},
                   {"wheel_source", WheelSourceName(options_)},
                   {"completed", completed}};
  dds::WriteJsonFile(options_.out_dir + "/metrics.json", report);
  dds::WriteJsonFile(options_.out_dir + "/plant_stats.json", stats);
  dds::OutputsWritten(dds::ExitCodeOf(completed ? dds::Outcome::kDone : dds::Outcome::kStopped));
  spdlog::info("plant_sim: {} at t = {:.3f} s after {:.2f} s wall; final attitude error {:.3g} "
               "deg; {} zero-torque episode(s); round trip p50 {:.1f} us",
               completed ? "finished" : "stopped", plant_->time_s(), wall_s,
               metrics.final_attitude_error_deg, safe_episodes_.load(),
               static_cast<double>(p.p50_ns) * 1e-3);
}

}  // namespace adcs::plant_node
