#include "controller_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <thread>

#include "adcs/common/control_rate.h"
#include "adcs/config/scenario_reference.h"
#include "adcs/control/controller_config.h"
#include "adcs/idl/topics.h"
#include "adcs/rt/clock.h"
#include "adcs/rt/stop_signal.h"
#include "adcs/rt/timing_stats.h"

namespace adcs::controller {

control::ControlInput InputOf(const MeasuredAttitude& a, const MeasuredRate& r,
                              const MeasuredWheels& w) {
  control::ControlInput in;
  in.q_IB = QuatXyzw(a.values[0], a.values[1], a.values[2], a.values[3]);
  in.w_IB_B = Eigen::Vector3d(r.values[0], r.values[1], r.values[2]);
  in.h_w_B = Eigen::Vector3d(w.values[0], w.values[1], w.values[2]);
  return in;
}

namespace {

bool Lockstep(const ControllerOptions& o) { return o.rig.clock == dds::ClockMode::kLockstep; }

const char* ProcessName(const ControllerOptions& o) {
  return o.standby ? "controller_standby" : "controller";
}

nlohmann::json FaultJson(const dds::FaultCounters& f) {
  nlohmann::json j;
  for (auto fault : {dds::SampleFault::kWrongSatellite, dds::SampleFault::kNonFinite,
                     dds::SampleFault::kNotUnitQuaternion, dds::SampleFault::kStaleSequence}) {
    j[std::string(dds::Describe(fault))] = f.count(fault);
  }
  return j;
}

}  // namespace

ControllerNode::ControllerNode(const ControllerOptions& options) : options_(options) {
  if (const std::int64_t period_ns = ControlPeriodNs(options.rig.rate_hz);
      options.phase_us * 1000 >= period_ns) {
    throw std::invalid_argument(fmt::format(
        "--phase-us {} must be less than the control period ({} us at {} Hz)",
        options.phase_us, period_ns / 1000, options.rig.rate_hz));
  }
  if (!options.record_file.empty()) {
    if (!Lockstep(options)) {
      throw std::invalid_argument("--record needs --clock lockstep (in realtime the recorder "
                                  "process records: deploy/hil run --record)");
    }
    const std::filesystem::path dir = std::filesystem::absolute(options.record_file).parent_path();
    if (!std::filesystem::is_directory(dir)) {
      throw std::invalid_argument("--record " + options.record_file + ": no folder " + dir.string());
    }
  }
  if (options.standby && Lockstep(options)) {
    throw std::invalid_argument(
        "--standby needs --clock realtime (in lockstep the plant waits for the answer to each "
        "step; a handover would lose it)");
  }
  const control::ControllerConfig preset = control::LoadControllerConfig(options.controller_file);
  const config::ScenarioReference reference = config::LoadReference(options.scenario_file);
  const double period_s = ControlPeriodS(options.rig.rate_hz);
  law_ = control::MakeLaw(preset, {reference.q_IR, reference.w_IR_B}, period_s);
  spdlog::info("controller: law {} ({}), {:.1f} Hz, clock {}{}", preset.name, law_->name(),
               options.rig.rate_hz, Lockstep(options) ? "lockstep" : "realtime",
               options.standby ? fmt::format(", hot standby (ownership strength {})",
                                             idl::qos::kStandbyOwnershipStrength)
                               : std::string());

  participant_ =
      std::make_unique<dds::Participant>(dds::EffectiveParticipant(options.rig, ProcessName(options)));
  command_writer_ = std::make_unique<dds::Writer<adcs::msg::WheelTorqueCommandPubSubType>>(
      *participant_, idl::kWheelTorqueCommandTopic,
      Lockstep(options) ? adcs::idl::qos::kLockstepWriter : adcs::idl::qos::kRtCommandWriter,
      options.standby ? std::optional<std::uint32_t>(idl::qos::kStandbyOwnershipStrength)
                      : std::nullopt);
  command_.satellite_id(options.rig.satellite_id);
  age_ring_ = std::make_unique<rt::SpscRing<std::int64_t, 4096>>();
  ages_ns_.reserve(std::size_t{1} << 16);
  if (!options.record_file.empty()) StartRecorder();
  if (Lockstep(options)) {
    lockstep_input_ = std::make_unique<LockstepInput>(
        *participant_, options.rig.satellite_id,
        [this](const MeasuredSet& m) { LockstepStep(m.attitude, m.rate, m.wheels); });
  } else {
    inputs_ = std::make_unique<SensorInputs>(*participant_, options.rig.satellite_id);
  }
}

ControllerNode::~ControllerNode() {
  harness_.reset();  // the loop stopped and joined: no cycle may read the inputs past this point
  lockstep_input_.reset();  // no listener may call LockstepStep past this point
  inputs_.reset();
}

void FillCommand(adcs::msg::WheelTorqueCommand& command, std::uint64_t seq,
                 const control::ControlOutput& out, const MeasuredAttitude& answered,
                 std::uint64_t rate_seq, bool safe) noexcept {
  command.stamp().seq(seq);
  command.stamp().mono_ns(rt::NowNs());
  command.stamp().real_ns(rt::RealNowNs());
  command.answers().seq(answered.seq);
  command.answers().mono_ns(answered.source_mono_ns);
  command.answers().real_ns(answered.source_real_ns);
  command.answers_rx_mono_ns(answered.seq != 0 ? answered.rx_mono_ns : 0);
  command.rate_seq(rate_seq);
  for (int i = 0; i < 3; ++i) {
    command.wheel_torque_cmd_nm()[static_cast<std::size_t>(i)] = safe ? 0.0 : out.wheel_torque_cmd_nm(i);
    command.sliding_variable()[static_cast<std::size_t>(i)] = safe ? 0.0 : out.sliding_variable(i);
  }
  command.safe_mode(safe);
}

void ControllerNode::Publish(const control::ControlOutput& out, const MeasuredAttitude& answered,
                             std::uint64_t rate_seq, bool safe) noexcept {
  FillCommand(command_, command_.stamp().seq() + 1, out, answered, rate_seq, safe);
  command_writer_->Write(command_);
  commands_.fetch_add(1, std::memory_order_relaxed);
  if (safe) safe_commands_.fetch_add(1, std::memory_order_relaxed);
}

bool ControllerNode::Cycle(std::int64_t intended_ns) noexcept {
  // Ages are judged when the cycle actually runs, not at its intended wake time: after a stall
  // (the host's, or SIGSTOP) the two differ by the stall, and samples from before it would
  // look fresh (the fault campaign's controller-sigstop).
  const std::int64_t now_ns = std::max(intended_ns, rt::NowNs());
  const auto a = inputs_->attitude().Load();
  const auto r = inputs_->rate().Load();
  const auto w = inputs_->wheels().Load();
  // A DDS deadline miss marks everything received before it as untrustworthy.
  if (const std::uint64_t misses = inputs_->deadline_misses(); misses != misses_seen_) {
    misses_seen_ = misses;
    miss_time_ns_ = now_ns;
  }
  const std::int64_t max_age_ns = inputs_->deadline_ns();
  const auto fresh = [&](const auto& m) {
    return m && now_ns - m->rx_mono_ns <= max_age_ns && m->rx_mono_ns > miss_time_ns_;
  };
  const bool ok = fresh(a) && fresh(r) && fresh(w);
  if (options_.phase_lock == ControllerOptions::PhaseLock::kArrival && fresh(a)) {
    LockPhaseTo(*a, intended_ns);
  }
  if (ok) {
    if (safe_) {
      if (controlled_once_) safe_exits_.fetch_add(1, std::memory_order_relaxed);
      law_->Reset();  // the memory from before the outage does not describe the present
      safe_ = false;
      in_safe_mode_.store(false, std::memory_order_relaxed);
    }
    controlled_once_ = true;
    age_ring_->TryPush(now_ns - a->rx_mono_ns);
    Publish(law_->Update(InputOf(*a, *r, *w)), *a, r->seq, false);
  } else {
    if (!safe_) {
      safe_ = true;
      safe_episodes_.fetch_add(1, std::memory_order_relaxed);
      in_safe_mode_.store(true, std::memory_order_relaxed);
    }
    Publish({}, a.value_or(MeasuredAttitude{}), 0, true);
  }
  return rt::StopRequested().load(std::memory_order_relaxed);
}

void ControllerNode::LockPhaseTo(const MeasuredAttitude& a, std::int64_t intended_ns) noexcept {
  // How far this wake-up was from phase_us after the newest sample's arrival, modulo the
  // period: the arrivals keep the plant's period, so an older sample (this one's not in yet:
  // woke too early) tells the same phase.
  const std::int64_t period_ns = ControlPeriodNs(options_.rig.rate_hz);
  std::int64_t error_ns = (intended_ns - a.rx_mono_ns - options_.phase_us * 1000) % period_ns;
  if (error_ns >= period_ns / 2) error_ns -= period_ns;
  if (error_ns < -period_ns / 2) error_ns += period_ns;
  // An eighth of it each sample: settles in tens of periods, and averages the arrival jitter.
  harness_->ShiftLoopDeadlines(-error_ns / 8);
}

void ControllerNode::LockstepStep(const MeasuredAttitude& a, const MeasuredRate& r,
                                  const MeasuredWheels& w) {
  const std::lock_guard<std::mutex> lock(lockstep_mutex_);
  if (a.seq == 1) law_->Reset();  // a (re)started plant begins at t = 0
  Publish(law_->Update(InputOf(a, r, w)), a, r.seq, false);
}

void ControllerNode::StartRecorder() {
  recorder::RecorderOptions r;
  r.clock = dds::ClockMode::kLockstep;
  r.out_path = options_.record_file;
  r.lockstep_loop_topics_only = true;
  r.shared_participant = participant_.get();
  r.recorded_in = fmt::format("the controller process of satellite {} (controller --record: its "
                              "own participant's readers)", options_.rig.satellite_id);
  recorder_ = std::make_unique<recorder::Recorder>(r);
  const std::vector<recorder::ChannelCounts> channels = recorder_->counts();
  const auto matched_on = [&](std::string_view topic) {
    const std::vector<int> m = recorder_->matched();
    for (std::size_t i = 0; i < channels.size(); ++i) {
      if (channels[i].topic == topic) return m[i] > 0;
    }
    return false;
  };
  // The recorder's command reader matches this process's writer (delivered in-process).
  const auto own_end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!matched_on(idl::kWheelTorqueCommandTopic) && std::chrono::steady_clock::now() < own_end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  // Its best-effort sensor-set reader must have matched the plant's writer before this
  // controller's own set reader exists: the plant sends its first set once its writer has
  // matched both readers (plant_sim --wait-for-set-observers 1), and a reader that has not yet
  // matched the writer on its own side drops what comes (seen: 3999 of 4000 sets under ASan).
  const auto plant_end = std::chrono::steady_clock::now() +
                         std::chrono::duration<double>(options_.rig.discovery_timeout_s);
  while (!matched_on(idl::kSensorSetTopic)) {
    if (rt::StopRequested().load()) break;
    if (std::chrono::steady_clock::now() > plant_end) {
      throw dds::DiscoveryTimeout(fmt::format(
          "no plant_sim's sensor set on DDS domain {} reached the recorder within {:.1f} s",
          options_.rig.participant.domain_id, options_.rig.discovery_timeout_s));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  spdlog::info("controller: recording the loop's topics into {}{}", options_.record_file,
               matched_on(idl::kWheelTorqueCommandTopic)
                   ? "" : " (warning: its command reader has not matched this controller's "
                          "writer after 5 s)");
}

void ControllerNode::WaitForPlant() {
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::duration<double>(options_.rig.discovery_timeout_s);
  const auto matched = [this] { return WithInputs([](auto& in) { return in.AllMatched(); }); };
  const auto summary = [this] { return WithInputs([](auto& in) { return in.MatchSummary(); }); };
  while (!matched() || command_writer_->matched() == 0) {
    if (rt::StopRequested().load()) return;
    if (std::chrono::steady_clock::now() > end) {
      throw dds::DiscoveryTimeout(fmt::format(
          "no plant_sim appeared on DDS domain {} within {:.1f} s (matched writers: {}; "
          "command readers: {})", options_.rig.participant.domain_id,
          options_.rig.discovery_timeout_s, summary(), command_writer_->matched()));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  spdlog::info("controller: plant matched ({})", summary());
}

dds::Outcome ControllerNode::Run() {
  WaitForPlant();
  harness_ = std::make_unique<dds::NodeHarness>(*participant_, ProcessName(options_),
                                                options_.rig.satellite_id, options_.rig.rt);
  // Safe-mode transitions: one line per episode, from the counters (never from the loop).
  harness_->OnChange(safe_episodes_, [this](std::uint64_t e) {
    spdlog::warn("controller: SAFE MODE (zero wheel torque): inputs missing, late or invalid "
                 "(episode {}; deadline misses {}, rejected samples {})", e,
                 DeadlineMisses(), Rejected());
  });
  harness_->OnChange(safe_exits_, [](std::uint64_t x) {
    spdlog::info("controller: fresh valid data again, control resumed (after episode {})", x);
  });
  if (!Lockstep(options_)) {
    const std::int64_t period_ns = ControlPeriodNs(options_.rig.rate_hz);
    // kClock: the plant samples at multiples of the period (same host, same CLOCK_MONOTONIC):
    // waking phase_us after each, the loop reads a sample of known age and never races its
    // write. kArrival: the deadlines start anywhere and follow the arrivals (LockPhaseTo).
    const rt::LoopPhase after_sensors =
        options_.phase_lock == ControllerOptions::PhaseLock::kClock
            ? rt::LoopPhase{period_ns, options_.phase_us * 1000}
            : rt::LoopPhase{};
    harness_->StartLoop({period_ns, after_sensors, std::size_t{1} << 20,
                         [this](std::int64_t now_ns) { return Cycle(now_ns); }});
  } else {
    harness_->LockMemory();
  }
  dds::NodeHarness::Supervision supervision;
  supervision.duration_s = options_.duration_s;
  supervision.tick = std::chrono::milliseconds(50);
  supervision.report = [this] {
    WithInputs([](auto& in) { in.ReportChanges(); });
  };
  supervision.deadline_misses = [this] { return DeadlineMisses(); };
  supervision.drain = [this] {
    while (const auto age = age_ring_->TryPop()) ages_ns_.push_back(*age);
  };
  harness_->Supervise(supervision);
  harness_->Stop();
  if (recorder_) recorder_->Stop();  // closes the file; logs its totals
  spdlog::info("controller: stopped after {} commands ({} in safe mode, {} safe episodes, "
               "{} rejected samples, {} deadline misses)", commands_.load(), safe_commands_.load(),
               safe_episodes_.load(), Rejected(), DeadlineMisses());
  if (!options_.stats_file.empty()) dds::WriteJsonFile(options_.stats_file, Stats());
  dds::OutputsWritten();  // the rest is teardown
  return dds::Outcome::kDone;
}

std::uint64_t ControllerNode::DeadlineMisses() const {
  return WithInputs([](auto& in) { return in.deadline_misses(); });
}

std::uint64_t ControllerNode::Rejected() const {
  return WithInputs([](auto& in) {
    std::uint64_t total = 0;
    for (auto [key, counters] : in.fault_counters()) total += counters->total();
    return total;
  });
}

nlohmann::json ControllerNode::Stats() const {
  nlohmann::json j;
  j["process"] = ProcessName(options_);
  j["standby"] = options_.standby;
  j["clock"] = Lockstep(options_) ? "lockstep" : "realtime";
  j["rate_hz"] = options_.rig.rate_hz;
  j["commands"] = commands_.load();
  j["safe_mode_commands"] = safe_commands_.load();
  j["safe_mode_episodes"] = safe_episodes_.load();
  j["deadline_misses"] = DeadlineMisses();
  j["foreign_deadline_misses"] = WithInputs([](auto& in) { return in.foreign_deadline_misses(); });
  j["sensor_handovers"] = WithInputs([](auto& in) { return in.handovers(); });
  j["sensor_writers_matched"] = WithInputs([](auto& in) { return in.writers_matched_total(); });
  j["rejected"] = WithInputs([](auto& in) {
    nlohmann::json rejected;
    for (auto [key, counters] : in.fault_counters()) rejected[key] = FaultJson(*counters);
    return rejected;
  });
  j["sched"] = harness_->rt_report().Describe();
  j["memory_locked"] = harness_->rt_report().memory_locked;
  if (recorder_) {
    nlohmann::json rec;
    for (const recorder::ChannelCounts& c : recorder_->counts()) {
      rec[c.topic] = {{"received", c.received}, {"written", c.written}, {"dropped", c.dropped}};
    }
    j["recording"] = {{"file", options_.record_file}, {"channels", rec}};
  }
  if (harness_->has_loop()) {
    j["timing"] = harness_->TimingJson();
    std::vector<std::int64_t> ages = ages_ns_;
    const rt::Percentiles p = rt::Summarize(ages);
    j["phase_lock"] = options_.phase_lock == ControllerOptions::PhaseLock::kClock ? "clock" : "arrival";
    j["phase_us"] = options_.phase_us;
    j["sample_age_ns"] = {{"p50", p.p50_ns}, {"p99", p.p99_ns}, {"max", p.max_ns},
                          {"count", p.count}, {"dropped", age_ring_->dropped()}};
  }
  return j;
}

}  // namespace adcs::controller
