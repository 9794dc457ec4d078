#include "multisat_plant_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "adcs/common/satellite_files.h"
#include "adcs/common/wheel_model.h"
#include "adcs/idl/topics.h"
#include "adcs/rt/clock.h"
#include "adcs/rt/stop_signal.h"

namespace adcs::plant_node {
namespace {

Eigen::Vector3d ToVector(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

}  // namespace

MultisatPlantNode::MultisatPlantNode(const PlantOptions& options, std::uint32_t satellites)
    : options_(options), count_(satellites) {
  const auto refuse = [&](const std::string& what) {
    throw std::invalid_argument("plant_sim --satellites " + std::to_string(satellites) + ": " +
                                what + " (deploy/RIG.md, \"Two layouts\")");
  };
  if (options.wheel_source != WheelSource::kModel) refuse("the plant's own wheel model only");
  const std::vector<std::string> files = SatelliteFiles(options.scenario_file, satellites);
  satellites_.resize(satellites);
  for (std::uint32_t i = 0; i < satellites; ++i) {
    Satellite& sat = satellites_[i];
    sat.id = options.rig.satellite_id + i;
    sat.scenario_file = files[i];
    plant::Scenario scenario = plant::LoadScenario(files[i]);
    scenario.SetControlRate(options.rig.rate_hz);
    if (options.duration_s > 0.0) scenario.duration_s = options.duration_s;
    if (!scenario.sensor_faults.empty()) refuse(files[i] + ": no sensor_faults");
    if (i == 0) {
      first_scenario_ = scenario;
    } else if (scenario.plant_step_s != first_scenario_.plant_step_s ||
               scenario.ControlPeriods() != first_scenario_.ControlPeriods()) {
      refuse(files[i] + ": every satellite's scenario needs the plant step and duration of the "
             "first (" + files[0] + ")");
    }
    const std::string dir = SatelliteDir(options.out_dir, sat.id);
    std::filesystem::create_directories(dir);
    sat.plant = std::make_unique<plant::ScenarioPlant>(scenario);
    sat.metrics = std::make_unique<plant::MetricsAccumulator>(scenario);
    sat.csv = std::make_unique<plant::TrajectoryCsvWriter>(dir + "/trajectory.csv",
                                                           scenario.plant_step_s, options.csv_every_s);
  }
  steps_per_period_ = first_scenario_.StepsPerControlPeriod();
  total_steps_ = first_scenario_.ControlPeriods() * steps_per_period_;
  plant_step_ns_ = static_cast<std::int64_t>(std::llround(first_scenario_.plant_step_s * 1e9));
  rows_ = std::make_unique<rt::SpscRing<Row, 65536>>();

  dds::ParticipantOptions participant = dds::EffectiveParticipant(options.rig, "plant_sim");
  for (std::uint32_t i = 1; i < satellites; ++i) {
    participant.more_partitions.push_back(dds::SatellitePartition(options.rig.satellite_id + i));
  }
  participant_ = std::make_unique<dds::Participant>(participant);
  const bool lockstep = Lockstep();
  const char* writer_profile = lockstep ? idl::qos::kLockstepWriter : idl::qos::kRtSensorWriter;
  attitude_writer_ = std::make_unique<dds::Writer<adcs::msg::AttitudePubSubType>>(
      *participant_, idl::kAttitudeTopic, writer_profile);
  rate_writer_ = std::make_unique<dds::Writer<adcs::msg::BodyRatePubSubType>>(
      *participant_, idl::kBodyRateTopic, writer_profile);
  wheel_writer_ = std::make_unique<dds::Writer<adcs::msg::WheelTelemetryPubSubType>>(
      *participant_, idl::kWheelTelemetryTopic, writer_profile);
  if (lockstep) {
    set_writer_ = std::make_unique<dds::Writer<adcs::msg::SensorSetPubSubType>>(
        *participant_, idl::kSensorSetTopic, writer_profile);
  }
  Commands::OnAdmitted on_command;
  if (lockstep) {
    on_command = [this](std::uint32_t i, const ReceivedTorqueCommand& c) { OnCommand(i, c); };
  }
  commands_ = std::make_unique<Commands>(
      *participant_, idl::kWheelTorqueCommandTopic,
      lockstep ? idl::qos::kLockstepReader : idl::qos::kRtCommandReader,
      dds::SatelliteRange{satellites, options.rig.satellite_id}, &dds::TorqueCommandOf,
      std::move(on_command));
  spdlog::info("plant_sim: satellites {}..{} in one process, scenarios {} ({} s, plant step {} s, "
               "{:.1f} Hz sensors/control, clock {})", satellites_.front().id,
               satellites_.back().id, options.scenario_file, first_scenario_.duration_s,
               first_scenario_.plant_step_s, options.rig.rate_hz, lockstep ? "lockstep" : "realtime");
}

MultisatPlantNode::~MultisatPlantNode() {
  harness_.reset();  // the loop joined before the state its cycle uses goes
}

void MultisatPlantNode::WaitForController() {
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::duration<double>(options_.rig.discovery_timeout_s);
  const auto matched = [this] {
    return commands_->matched() > 0 &&
           (set_writer_ ? set_writer_->matched() > 0
                        : attitude_writer_->matched() > 0 && rate_writer_->matched() > 0 &&
                              wheel_writer_->matched() > 0);
  };
  while (!matched()) {
    if (rt::StopRequested().load()) return;
    if (std::chrono::steady_clock::now() > end) {
      throw dds::DiscoveryTimeout(fmt::format(
          "no controller appeared on DDS domain {} within {:.1f} s (command writers matched: {}, "
          "attitude, rate, wheel readers matched: {}, {}, {})", options_.rig.participant.domain_id,
          options_.rig.discovery_timeout_s, commands_->matched(), attitude_writer_->matched(),
          rate_writer_->matched(), wheel_writer_->matched()));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  spdlog::info("plant_sim: controller matched");
}

dds::Outcome MultisatPlantNode::Run() {
  WaitForController();
  if (rt::StopRequested().load()) return dds::Outcome::kStopped;
  harness_ = std::make_unique<dds::NodeHarness>(*participant_, "plant_sim",
                                                options_.rig.satellite_id, options_.rig.rt);
  const auto start = std::chrono::steady_clock::now();
  const bool completed = Lockstep() ? RunLockstep() : RunRealtime();
  const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - start;
  Finish(completed, wall.count());
  return completed ? dds::Outcome::kDone : dds::Outcome::kStopped;
}

void MultisatPlantNode::Record(Satellite& sat, const plant::TrajectorySample& s) {
  sat.metrics->Add(s);
  sat.csv->Add(s);
  ++sat.recorded;
}

void MultisatPlantNode::OnCommand(std::uint32_t /*index*/, const ReceivedTorqueCommand& c) {
  {
    const std::lock_guard<std::mutex> lock(answer_mutex_);
    if (c.answers.seq != awaited_seq_ || ++answered_ < count_) return;
  }
  answer_cv_.notify_one();
}

// Each control period: every satellite's sensor set, then all M answers, then the period's
// plant steps of each satellite with its answer held (PlantNode::RunLockstep, M times).
bool MultisatPlantNode::RunLockstep() {
  harness_->LockMemory();
  const auto timeout = std::chrono::duration<double>(options_.answer_timeout_s);
  const long periods = total_steps_ / steps_per_period_;
  for (long k = 0; k < periods; ++k) {
    const auto seq = static_cast<std::uint64_t>(k + 1);
    {
      const std::lock_guard<std::mutex> lock(answer_mutex_);
      awaited_seq_ = seq;
      answered_ = 0;
    }
    for (const Satellite& sat : satellites_) Publish(sat.id, seq, *sat.plant);
    std::unique_lock<std::mutex> lock(answer_mutex_);
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (answered_ < count_) {
      if (rt::StopRequested().load()) return false;
      if (std::chrono::steady_clock::now() > end) {
        std::string missing;
        for (std::uint32_t i = 0; i < count_; ++i) {
          const auto c = commands_->latest(i).Load();
          if (!c || c->answers.seq != seq) missing += (missing.empty() ? "" : ", ") + std::to_string(satellites_[i].id);
        }
        throw dds::PeerLost("controller", fmt::format(
            "the controller did not answer step {} (t = {:.3f} s) of satellite(s) {} within {:.1f} s",
            k, static_cast<double>(step_) * first_scenario_.plant_step_s, missing,
            options_.answer_timeout_s));
      }
      answer_cv_.wait_for(lock, std::chrono::milliseconds(50));
    }
    lock.unlock();
    for (std::uint32_t i = 0; i < count_; ++i) {
      Satellite& sat = satellites_[i];
      const auto c = commands_->latest(i).Load();  // answers seq: counted by OnCommand
      ++sat.commands_used;
      if (sat.first_cmd_rx_ns < 0) sat.first_cmd_rx_ns = c->rx_mono_ns;
      const Eigen::Vector3d cmd = ToVector(c->wheel_torque_cmd_nm);
      const Eigen::Vector3d s = ToVector(c->sliding_variable);
      for (int j = 0; j < steps_per_period_; ++j) {
        Record(sat, plant::SampleBeforeStep(*sat.plant, cmd, s));
        sat.plant->Advance(cmd);
      }
    }
    step_ += steps_per_period_;
  }
  return true;
}

bool MultisatPlantNode::RunRealtime() {
  harness_->OnChange(safe_episodes_, [this](std::uint64_t e) {
    spdlog::warn("plant_sim: ZERO WHEEL TORQUE: satellite {}'s torque commands missed their "
                 "deadline (episodes of all satellites: {}, t = {:.2f} s)",
                 last_safe_satellite_.load(std::memory_order_relaxed), e,
                 sim_time_s_.load(std::memory_order_relaxed));
  });
  harness_->OnChangeEverySecond(caught_up_steps_, [](std::uint64_t c, std::uint64_t before) {
    spdlog::warn("plant_sim: {} late plant step(s) integrated at once to keep the wall "
                 "clock's pace ({} in all)", c - before, c);
  });
  // As plant_sim: step 0, and so every sensor instant, on a multiple of the control period.
  const rt::LoopPhase sensor_instants{plant_step_ns_ * steps_per_period_, 0};
  harness_->StartLoop({plant_step_ns_, sensor_instants, static_cast<std::size_t>(total_steps_),
                       [this](std::int64_t now_ns) { return Cycle(now_ns); }});
  dds::NodeHarness::Supervision supervision;
  supervision.tick = std::chrono::milliseconds(20);
  supervision.drain = [this] {
    while (const auto row = rows_->TryPop()) Record(satellites_[row->index], row->sample);
  };
  supervision.report = [this] { commands_->ReportChanges(); };
  supervision.deadline_misses = [this] { return commands_->matched_deadline_misses(); };
  harness_->Supervise(supervision);
  harness_->Stop();
  if (rows_->dropped() != 0) {
    spdlog::error("plant_sim: {} trajectory samples were dropped (writer thread behind); the "
                  "metrics miss them", rows_->dropped());
  }
  return step_ >= total_steps_;
}

// The loop thread: every satellite's plant steps due by intended_ns (after a late cycle more
// than one, as plant_sim: simulated time keeps the wall clock's pace).
bool MultisatPlantNode::Cycle(std::int64_t intended_ns) noexcept {
  if (first_cycle_ns_ < 0) first_cycle_ns_ = intended_ns;
  const long due_steps =
      std::min(total_steps_, static_cast<long>((intended_ns - first_cycle_ns_) / plant_step_ns_) + 1);
  if (due_steps - step_ > 1) {
    caught_up_steps_.fetch_add(static_cast<std::uint64_t>(due_steps - step_ - 1),
                               std::memory_order_relaxed);
  }
  while (step_ < due_steps) {
    for (std::uint32_t i = 0; i < count_; ++i) Step(satellites_[i], i, intended_ns);
    ++step_;
  }
  sim_time_s_.store(static_cast<double>(step_) * first_scenario_.plant_step_s,
                    std::memory_order_relaxed);
  return step_ >= total_steps_ || rt::StopRequested().load(std::memory_order_relaxed);
}

void MultisatPlantNode::Step(Satellite& sat, std::uint32_t index, std::int64_t now_ns) noexcept {
  if (step_ % steps_per_period_ == 0) {
    Publish(sat.id, static_cast<std::uint64_t>(step_ / steps_per_period_ + 1), *sat.plant);
  }
  if (const std::uint64_t misses = commands_->deadline_misses(index); misses != sat.misses_seen) {
    sat.misses_seen = misses;
    sat.miss_time_ns = now_ns;
  }
  const auto cmd = commands_->latest(index).Load();
  const bool fresh = cmd && now_ns - cmd->rx_mono_ns <= commands_->deadline_ns() &&
                     cmd->rx_mono_ns > sat.miss_time_ns;
  if (fresh) {
    if (cmd->rx_mono_ns != sat.last_cmd_rx_ns) {  // each received command once
      sat.last_cmd_rx_ns = cmd->rx_mono_ns;
      if (sat.first_cmd_rx_ns < 0) sat.first_cmd_rx_ns = cmd->rx_mono_ns;
      ++sat.commands_used;
    }
    sat.held_cmd_nm = ToVector(cmd->wheel_torque_cmd_nm);
    sat.held_s = ToVector(cmd->sliding_variable);
    sat.had_command = true;
    sat.safe = false;
    sat.safe_run_steps = 0;
  } else {
    if (sat.had_command && !sat.safe) {
      ++sat.safe_episodes;
      last_safe_satellite_.store(sat.id, std::memory_order_relaxed);
      safe_episodes_.fetch_add(1, std::memory_order_relaxed);
    }
    sat.safe = sat.had_command;
    sat.held_cmd_nm.setZero();  // no fresh command: zero wheel torque
    sat.held_s.setZero();
    if (sat.had_command) {
      ++sat.safe_steps;
      sat.longest_safe_steps = std::max(sat.longest_safe_steps, ++sat.safe_run_steps);
    }
  }
  Row row;
  row.index = index;
  row.sample = plant::SampleBeforeStep(*sat.plant, sat.held_cmd_nm, sat.held_s);
  row.sample.commanded = fresh && !cmd->safe_mode;
  rows_->TryPush(row);
  sat.plant->Advance(sat.held_cmd_nm);
}

// Satellite `id`'s measurement `seq` (perfect sensors, as plant_sim), one instance per writer.
void MultisatPlantNode::Publish(std::uint32_t id, std::uint64_t seq,
                                const plant::ScenarioPlant& p) noexcept {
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
    w.speed_radps(adcs::WheelSpeed(state.h_w_B()(e), p.scenario().plant.wheel_rotor_inertia_kgm2));
    w.applied_torque_nm(state.hdot_w_B()(e));
    w.status(adcs::msg::WHEEL_STATUS_ENABLED);
    w.telemetry_tx(seq);
  }
  if (set_writer_) {  // lockstep: the controller's input; the three topics for observers only
    set_.satellite_id(id);
    set_.stamp() = attitude_.stamp();
    set_.sim_time_s(p.time_s());
    for (std::size_t k = 0; k < 4; ++k) set_.q_IB()[k] = attitude_.q_IB()[k];
    for (std::size_t k = 0; k < 3; ++k) {
      set_.w_IB_B()[k] = rate_.w_IB_B()[k];
      set_.h_w_B()[k] = wheels_.wheels()[k].momentum_nms();
    }
    set_writer_->Write(set_);
  }
  const auto wanted = [this](const auto& writer) { return !set_writer_ || writer.matched() > 0; };
  if (wanted(*wheel_writer_)) wheel_writer_->Write(wheels_);
  if (wanted(*rate_writer_)) rate_writer_->Write(rate_);
  if (wanted(*attitude_writer_)) attitude_writer_->Write(attitude_);
}

void MultisatPlantNode::Finish(bool completed, double wall_s) {
  nlohmann::json per = nlohmann::json::array();
  std::uint64_t closed = 0, episodes = 0, safe_steps = 0;
  std::int64_t last_closed_ns = -1;
  std::vector<nlohmann::json> sat_stats;
  for (std::uint32_t i = 0; i < count_; ++i) {
    const Satellite& sat = satellites_[i];
    nlohmann::json s = {{"process", "plant_sim"},
                        {"satellite_id", sat.id},
                        {"completed", completed},
                        {"plant_steps", sat.plant->step_count()},
                        {"recorded_steps", sat.recorded},
                        {"control_steps", sat.plant->step_count() / steps_per_period_},
                        {"commands_used", sat.commands_used},
                        {"commands_received", commands_->admitted(i)},
                        {"zero_torque_episodes", sat.safe_episodes},
                        {"zero_torque_steps", sat.safe_steps},
                        {"zero_torque_longest_steps", sat.longest_safe_steps},
                        {"command_deadline_misses", commands_->deadline_misses(i)},
                        {"wheel_source", "model"},
                        {"shared_process", "../plant_stats.json"}};
    per.push_back({{"id", sat.id},
                   {"commands_received", commands_->admitted(i)},
                   {"commands_used", sat.commands_used},
                   {"zero_torque_steps", sat.safe_steps},
                   {"zero_torque_episodes", sat.safe_episodes},
                   {"deadline_misses", commands_->deadline_misses(i)}});
    sat_stats.push_back(std::move(s));
    episodes += sat.safe_episodes;
    safe_steps += sat.safe_steps;
    if (sat.first_cmd_rx_ns >= 0) {
      ++closed;
      last_closed_ns = std::max(last_closed_ns, sat.first_cmd_rx_ns);
    }
  }
  nlohmann::json stats = {
      {"process", "plant_sim"},
      {"satellites", count_},
      {"first_id", options_.rig.satellite_id},
      {"completed", completed},
      {"plant_steps", step_},
      {"control_steps", step_ / steps_per_period_},
      {"wall_time_s", wall_s},
      {"caught_up_steps", caught_up_steps_.load()},
      {"zero_torque_episodes", episodes},
      {"zero_torque_steps", safe_steps},
      {"command_deadline_misses", commands_->matched_deadline_misses()},
      {"foreign_commands", commands_->foreign()},
      {"rejected_commands", commands_->faults().total()},
      {"failed_writes", attitude_writer_->failed_writes() + rate_writer_->failed_writes() +
                            wheel_writer_->failed_writes() +
                            (set_writer_ ? set_writer_->failed_writes() : 0)},
      {"clock", Lockstep() ? "lockstep" : "realtime"},
      {"dropped_trajectory_samples", rows_->dropped()},
      {"loops_closed", closed},
      // The last satellite's first command, CLOCK_REALTIME [s]: the launch-to-closed time.
      {"last_loop_closed_real_s",
       last_closed_ns < 0 ? 0.0
                          : static_cast<double>(rt::RealNowNs() - (rt::NowNs() - last_closed_ns)) * 1e-9},
      {"per_satellite", per}};
  // Leave the controller's topics before the slow work (as plant_sim).
  commands_.reset();
  attitude_writer_.reset();
  rate_writer_.reset();
  wheel_writer_.reset();
  set_writer_.reset();
  stats["sched"] = harness_->rt_report().Describe();
  stats["memory_locked"] = harness_->rt_report().memory_locked;
  if (harness_->has_loop()) stats["timing"] = harness_->TimingJson();
  harness_.reset();
  participant_.reset();
  stats.update(dds::ProcessUsageJson());

  double worst_error_deg = 0.0;
  for (std::uint32_t i = 0; i < count_; ++i) {
    Satellite& sat = satellites_[i];
    const plant::Metrics metrics = sat.metrics->Finish(sat.plant->state(), wall_s);
    worst_error_deg = std::max(worst_error_deg, metrics.final_attitude_error_deg);
    nlohmann::json report = plant::ToJson(metrics);
    report["scenario"] = {{"name", sat.plant->scenario().name}, {"file", sat.scenario_file}};
    report["rig"] = {{"clock", Lockstep() ? "lockstep" : "realtime"},
                     {"rate_hz", options_.rig.rate_hz},
                     {"transport", options_.rig.participant.profile},
                     {"wheel_source", "model"},
                     {"layout", "shared"},
                     {"completed", completed}};
    const std::string dir = SatelliteDir(options_.out_dir, sat.id);
    sat.csv.reset();  // flushed and closed
    dds::WriteJsonFile(dir + "/metrics.json", report);
    dds::WriteJsonFile(dir + "/plant_stats.json", sat_stats[i]);
  }
  dds::WriteJsonFile(options_.out_dir + "/plant_stats.json", stats);
  dds::OutputsWritten(dds::ExitCodeOf(completed ? dds::Outcome::kDone : dds::Outcome::kStopped));
  spdlog::info("plant_sim: {} satellites {} at t = {:.3f} s after {:.2f} s wall; worst final "
               "attitude error {:.3g} deg; {} of {} loops closed; {} zero-torque episode(s)",
               count_, completed ? "finished" : "stopped",
               static_cast<double>(step_) * first_scenario_.plant_step_s, wall_s, worst_error_deg,
               closed, count_, episodes);
}

}  // namespace adcs::plant_node
