#include "bridge_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>

#include "adcs/common/control_rate.h"
#include "adcs/idl/topics.h"
#include "adcs/rt/clock.h"
#include "adcs/rt/stop_signal.h"
#include "adcs/rt/timing_stats.h"
#include "adcs/wheel/profile/wheel_profile.h"
#include "telemetry_sample.h"

namespace adcs::wheel {
namespace {

CanSocketOptions SocketOptions(const BridgeOptions& options) {
  CanSocketOptions o{};
  o.interface = options.interface;
  o.receive_buffer_bytes = options.can_receive_buffer_bytes;
  o.filters = {can_filter{kWheelMotionMsg.base_id, 0x7E0U}};  // 0x180..0x19F: wheel telemetry
  o.error_mask = CAN_ERR_MASK;
  o.timestamps = true;
  return o;
}

std::int64_t Ms(double ms) { return static_cast<std::int64_t>(ms * 1e6); }

bool Lockstep(const BridgeOptions& o) { return o.rig.clock == dds::ClockMode::kLockstep; }

nlohmann::json PercentileJson(std::vector<std::int64_t>& samples) {
  const rt::Percentiles p = rt::Summarize(samples);
  return {{"count", p.count}, {"p50", p.p50_ns}, {"p99", p.p99_ns}, {"p999", p.p999_ns},
          {"max", p.max_ns}};
}

}  // namespace

BridgeNode::BridgeNode(const BridgeOptions& options)
    : options_(options), profile_(LoadWheelProfile(options.profile_file)) {
  const std::int64_t period_ns = ControlPeriodNs(options.rig.rate_hz);
  BridgeCoreConfig config{};
  config.command_period_ns = period_ns;
  config.watchdog_deadline_ns = Ms(options.watchdog_ms);
  config.telemetry_timeout_ns = Ms(options.telemetry_timeout_ms);
  if (Lockstep(options)) {
    config.watchdog_deadline_ns = std::max(config.watchdog_deadline_ns, Ms(options.answer_timeout_s * 1e3));
    config.telemetry_timeout_ns = std::max(config.telemetry_timeout_ns, Ms(options.answer_timeout_s * 1e3));
  }
  socket_ = std::make_unique<CanSocket>(SocketOptions(options));
  core_ = std::make_unique<BridgeCore>(config, profile_, rt::NowNs());
  participant_ = std::make_unique<dds::Participant>(dds::EffectiveParticipant(options.rig, "wheel_bridge"));
  commands_ = std::make_unique<CommandInput>(
      *participant_, idl::kWheelTorqueCommandTopic,
      Lockstep(options) ? adcs::idl::qos::kLockstepReader : adcs::idl::qos::kRtCommandReader,
      options.rig.satellite_id, &dds::TorqueCommandOf, command_wakeup_);
  telemetry_writer_ = std::make_unique<dds::Writer<adcs::msg::WheelTelemetryPubSubType>>(
      *participant_, options.telemetry_topic,
      Lockstep(options) ? adcs::idl::qos::kLockstepWriter : adcs::idl::qos::kRtSensorWriter);
  sample_.satellite_id(options.rig.satellite_id);
  command_to_frame_ns_.reserve(1 << 20);
  frame_to_sample_ns_.reserve(1 << 20);
  spdlog::info("wheel_bridge: {} profile '{}' ({} mode), {:.1f} Hz, {}, watchdog {} ms, "
               "telemetry on '{}'", options.interface, profile_.name, ToString(profile_.mode),
               options.rig.rate_hz, Lockstep(options) ? "lockstep" : "realtime",
               static_cast<double>(config.watchdog_deadline_ns) * 1e-6, options.telemetry_topic);
}

BridgeNode::~BridgeNode() {
  harness_.reset();  // the loop stopped and joined before the state its cycle uses goes
}

void BridgeNode::TakeNewCommand(std::int64_t now_ns) noexcept {
  const std::uint64_t stores = commands_->latest().stores();
  if (stores == command_stores_seen_) return;
  command_stores_seen_ = stores;
  if (auto c = commands_->latest().Load()) {
    // The DDS gate already checked the seq per writer; the slot's store count is the
    // bridge's own strictly increasing order (a restarted controller starts at 1 again).
    c->order = stores;
    if (core_->OnCommand(*c, now_ns) == CommandVerdict::kAccepted) {
      unwritten_command_rx_ns_ = c->rx_mono_ns;
      accepted_seq_ = c->stamp.seq;
    }
  }
}

void BridgeNode::RecordCommandWritten(bool wheel_frames_written, LatencyRecord& latency) noexcept {
  if (!wheel_frames_written || unwritten_command_rx_ns_ < 0) return;
  latency.command_to_frame_ns = rt::NowNs() - unwritten_command_rx_ns_;
  unwritten_command_rx_ns_ = -1;
}

void BridgeNode::OnCommandEvent(std::int64_t now_ns) noexcept {
  TakeNewCommand(now_ns);
  if (unwritten_command_rx_ns_ < 0) return;
  LatencyRecord latency{};
  RecordCommandWritten(core_->RunCommand(*socket_, now_ns), latency);
  if (latency.command_to_frame_ns >= 0) latency_ring_.TryPush(latency);
}

bool BridgeNode::Cycle(std::int64_t now_ns) noexcept {
  LatencyRecord latency{};
  TakeNewCommand(now_ns);
  RecordCommandWritten(core_->RunCycle(*socket_, now_ns), latency);
  PublishTelemetry(latency);
  PublishMirror();
  return rt::StopRequested().load(std::memory_order_relaxed);
}

void BridgeNode::PublishTelemetry(LatencyRecord& latency) noexcept {
  sample_.stamp().seq(sample_.stamp().seq() + 1);
  sample_.stamp().mono_ns(rt::NowNs());
  sample_.stamp().real_ns(rt::RealNowNs());
  rejected_seen_ = FillTelemetrySample(*core_, rejected_seen_, sample_);
  telemetry_writer_->Write(sample_);

  std::uint64_t motion = 0;
  std::int64_t newest_stamp = 0;
  for (const WheelReading& w : core_->telemetry().wheels) {
    motion += w.motion_frames;
    newest_stamp = std::max(newest_stamp, w.motion_kernel_stamp_ns);
  }
  if (motion != motion_frames_seen_ && newest_stamp > 0) {
    latency.frame_to_sample_ns = rt::RealNowNs() - newest_stamp;
  }
  motion_frames_seen_ = motion;
  if (latency.command_to_frame_ns >= 0 || latency.frame_to_sample_ns >= 0) {
    latency_ring_.TryPush(latency);
  }
}

void BridgeNode::DrainReceived(std::int64_t now_ns) noexcept {
  ReceivedFrame rx{};
  for (int n = 0; n < 64; ++n) {
    const ReceiveStatus s = socket_->Receive(rx);
    if (s == ReceiveStatus::kEmpty) return;
    core_->OnReceive(s, rx, now_ns);
  }
}

bool BridgeNode::AwaitAnswer(std::uint64_t seq, std::int64_t deadline_ns) noexcept {
  const auto answered = [&] {
    const WheelTelemetrySet& t = core_->telemetry();
    return core_->answers().command.seq == seq &&
           std::all_of(t.wheels.begin(), t.wheels.end(), [](const WheelReading& w) { return w.fresh; });
  };
  // A wheel that had its frame answers within ms; one still silent after kResendNs lost or
  // dropped it and gets it again. The emulator's idle telemetry (every 100 ms) repeats a lost
  // answer by itself.
  constexpr std::int64_t kResendNs = 1'000'000'000;
  std::int64_t resend_ns = rt::NowNs() + kResendNs;
  while (!answered()) {
    const std::int64_t now_ns = rt::NowNs();
    if (now_ns >= deadline_ns || rt::StopRequested().load()) return false;
    if (now_ns >= resend_ns) {
      const int n = core_->ResendUnanswered(*socket_, seq);
      lockstep_resent_.fetch_add(static_cast<std::uint64_t>(n), std::memory_order_relaxed);
      resend_ns = now_ns + kResendNs;
    }
    ReceivedFrame rx{};
    const auto wait = std::chrono::nanoseconds(
        std::min<std::int64_t>({deadline_ns - now_ns, resend_ns - now_ns, 50'000'000}));
    const ReceiveStatus s = socket_->ReceiveFor(rx, wait);
    if (s != ReceiveStatus::kEmpty) core_->OnReceive(s, rx, rt::NowNs());
  }
  return true;
}

void BridgeNode::LockstepTick() {
  const std::int64_t answer_timeout_ns = Ms(options_.answer_timeout_s * 1e3);
  command_wakeup_.WaitUntil(lockstep_seen_, rt::NowNs() + 20'000'000);
  // Before the slot is read: a later command ends the next wait.
  lockstep_seen_ = command_wakeup_.count();
  const std::int64_t now_ns = rt::NowNs();
  DrainReceived(now_ns);
  TakeNewCommand(now_ns);
  if (unwritten_command_rx_ns_ >= 0) {
    LatencyRecord latency{};
    RecordCommandWritten(core_->RunCycle(*socket_, now_ns), latency);
    if (AwaitAnswer(accepted_seq_, now_ns + answer_timeout_ns)) {
      ++lockstep_answered_;
      PublishTelemetry(latency);
    } else {
      lockstep_unanswered_.fetch_add(1, std::memory_order_relaxed);
    }
  }
  PublishMirror();
}

void BridgeNode::PublishMirror() noexcept {
  const BridgeStatus s = core_->status();
  const WheelTelemetrySet& t = core_->telemetry();
  for (std::size_t k = 0; k < t.rejected.size(); ++k) {
    mirror_.rejected[k].store(t.rejected[k], std::memory_order_relaxed);
  }
  std::uint64_t timeouts = 0;
  for (const WheelReading& w : t.wheels) timeouts += w.timeouts;
  mirror_.bus_state.store(static_cast<int>(s.bus_state), std::memory_order_relaxed);
  mirror_.error_frames.store(s.bus.error_frames, std::memory_order_relaxed);
  mirror_.tx_dropped.store(s.bus.dropped_on_write(), std::memory_order_relaxed);
  mirror_.wheel_timeouts.store(timeouts, std::memory_order_relaxed);
  failsafe_.store(s.failsafe, std::memory_order_relaxed);
}

void BridgeNode::WatchChanges() {
  for (int k = 1; k < kFrameStatusCount; ++k) {
    harness_->OnChangeEverySecond(
        mirror_.rejected[static_cast<std::size_t>(k)], [k](std::uint64_t n, std::uint64_t before) {
          spdlog::warn("wheel_bridge: {} CAN frames rejected ({}), {} in total", n - before,
                       ToString(static_cast<FrameStatus>(k)), n);
        });
  }
  harness_->OnChangeEverySecond(mirror_.bus_state, [](int b, int before) {
    spdlog::warn("wheel_bridge: CAN bus {} -> {}", ToString(static_cast<BusState>(before)),
                 ToString(static_cast<BusState>(b)));
  });
  harness_->OnChangeEverySecond(mirror_.error_frames, [](std::uint64_t e, std::uint64_t before) {
    spdlog::warn("wheel_bridge: {} CAN error frames ({} in total)", e - before, e);
  });
  harness_->OnChangeEverySecond(mirror_.tx_dropped, [](std::uint64_t d, std::uint64_t before) {
    spdlog::warn("wheel_bridge: {} frames could not be queued and were dropped ({} in total)",
                 d - before, d);
  });
  harness_->OnChangeEverySecond(mirror_.wheel_timeouts, [](std::uint64_t w, std::uint64_t before) {
    spdlog::warn("wheel_bridge: wheel telemetry timed out {} time(s) ({} in total)", w - before, w);
  });
}

void BridgeNode::DrainLatencies() {
  while (const auto r = latency_ring_.TryPop()) {
    if (r->command_to_frame_ns >= 0) command_to_frame_ns_.push_back(r->command_to_frame_ns);
    if (r->frame_to_sample_ns >= 0) frame_to_sample_ns_.push_back(r->frame_to_sample_ns);
  }
}

dds::Outcome BridgeNode::Run() {
  harness_ = std::make_unique<dds::NodeHarness>(*participant_, "wheel_bridge",
                                                options_.rig.satellite_id, options_.rig.rt);
  WatchChanges();
  dds::NodeHarness::Supervision supervision;
  supervision.duration_s = options_.duration_s;
  supervision.tick = std::chrono::milliseconds(50);
  supervision.drain = [this] { DrainLatencies(); };
  supervision.report = [this] { commands_->ReportChanges(); };
  if (Lockstep(options_)) {
    spdlog::info("wheel_bridge: lockstep: one telemetry sample per command, once the wheels "
                 "answered it (answer timeout {:.1f} s)", options_.answer_timeout_s);
    lockstep_seen_ = command_wakeup_.count();
    supervision.wait = [this] { LockstepTick(); };
    harness_->OnChangeEverySecond(lockstep_unanswered_, [this](std::uint64_t n,
                                                               std::uint64_t before) {
      spdlog::warn("wheel_bridge: the wheels did not answer {} command(s) within {:.1f} s "
                   "({} in total)", n - before, options_.answer_timeout_s, n);
    });
    harness_->OnChangeEverySecond(lockstep_resent_, [](std::uint64_t n, std::uint64_t before) {
      spdlog::warn("wheel_bridge: lockstep: {} wheel frame(s) written again, unanswered after "
                   "1 s ({} in total)", n - before, n);
    });
    harness_->Supervise(supervision);
    harness_->Stop();
  } else {
    harness_->OnChange(failsafe_, [this](bool f) {
      if (f) {
        spdlog::warn("wheel_bridge: WATCHDOG: no valid torque command for {} ms, zero torque sent",
                     options_.watchdog_ms);
      } else {
        spdlog::info("wheel_bridge: torque commands valid, wheels commanded");
      }
    }, true);
    harness_->StartLoop({ControlPeriodNs(options_.rig.rate_hz), {}, std::size_t{1} << 20,
                         [this](std::int64_t now_ns) { return Cycle(now_ns); },
                         [this](std::int64_t now_ns) { OnCommandEvent(now_ns); },
                         &command_wakeup_});
    supervision.deadline_misses = [this] { return commands_->deadline_misses(); };
    harness_->Supervise(supervision);
    harness_->Stop();
    const BridgeStatus s = core_->status();
    spdlog::info("wheel_bridge: stopped: {} cycles, {} commands accepted, {} watchdog trips, "
                 "{} rejected frames, bus {} ({} error frames, {} bus-off, {} recoveries, "
                 "{} tx dropped)", s.cycles, s.commands_accepted, s.watchdog_trips,
                 core_->telemetry().rejected_total(), ToString(s.bus_state), s.bus.error_frames,
                 s.bus.bus_off, s.bus.recoveries, s.bus.dropped_on_write());
  }
  if (!options_.stats_file.empty()) dds::WriteJsonFile(options_.stats_file, Stats());
  dds::OutputsWritten();  // the rest is teardown
  return dds::Outcome::kDone;
}

nlohmann::json BridgeNode::Stats() const {
  const BridgeStatus s = core_->status();
  const WheelTelemetrySet& t = core_->telemetry();
  nlohmann::json j;
  j["process"] = "wheel_bridge";
  j["interface"] = options_.interface;
  j["profile"] = profile_.name;
  j["mode"] = ToString(profile_.mode);
  j["rate_hz"] = options_.rig.rate_hz;
  j["cycles"] = s.cycles;
  j["early_sends"] = s.early_sends;
  j["clock"] = Lockstep(options_) ? "lockstep" : "realtime";
  if (Lockstep(options_)) {
    j["lockstep"] = {{"answered", lockstep_answered_}, {"unanswered", lockstep_unanswered_.load()},
                     {"resent_frames", lockstep_resent_.load()}};
  }
  j["commands_accepted"] = s.commands_accepted;
  j["failsafe_at_exit"] = s.failsafe;
  j["watchdog"] = {{"trips", s.watchdog_trips}, {"recoveries", s.watchdog_recoveries}};
  nlohmann::json rejected;
  for (int k = 1; k < kFrameStatusCount; ++k) {
    rejected[std::string(ToString(static_cast<FrameStatus>(k)))] =
        t.rejected[static_cast<std::size_t>(k)];
  }
  j["rejected_frames"] = rejected;
  nlohmann::json wheels = nlohmann::json::array();
  for (std::size_t k = 0; k < t.wheels.size(); ++k) {
    const WheelReading& w = t.wheels[k];
    const PresenceCounters& p = core_->presence(k);
    wheels.push_back({{"speed_radps", w.speed_radps}, {"torque_nm", w.torque_nm},
                      {"fresh", w.fresh}, {"motion_frames", w.motion_frames},
                      {"health_frames", w.health_frames}, {"lost_frames", w.lost_frames},
                      {"timeouts", w.timeouts}, {"wheel_rx_errors", w.wheel_rx_errors},
                      {"presences", p.presences}, {"held_frames", p.held_frames},
                      {"run_restarts", p.run_restarts}, {"implausible_speed", p.implausible_speed},
                      {"seeds_rejected", core_->encoder().seeds_rejected()[k]}});
  }
  j["wheels"] = wheels;
  // A wheel counts as present only after a run of in-sequence frames (telemetry_receiver.h).
  j["presence"] = {{"wheel_presences", s.wheel_presences}, {"frames_held", s.frames_held},
                   {"run_restarts", s.presence_run_restarts},
                   {"implausible_speeds", s.implausible_speeds}, {"seeds_rejected", s.seeds_rejected}};
  const CanSocketCounters& c = socket_->counters();
  j["bus"] = {{"state", ToString(s.bus_state)}, {"error_frames", s.bus.error_frames},
              {"bus_off", s.bus.bus_off}, {"down", s.bus.down},
              {"error_warning", s.bus.error_warning}, {"error_passive", s.bus.error_passive},
              {"bus_errors", s.bus.bus_errors}, {"dropped_on_write", s.bus.dropped_on_write()},
              {"restarts", s.bus.restarts}, {"recoveries", s.bus.recoveries},
              {"tx_sent", c.sent}, {"tx_queue_full", c.tx_queue_full}, {"tx_down", c.tx_down},
              {"tx_errors", c.tx_errors}, {"rx_frames", c.received},
              {"rx_queue_drops", socket_->receive_queue_drops()}};
  j["rejected_commands"] = commands_->faults().total();
  j["command_foreign_deadline_misses"] = commands_->foreign_deadline_misses();
  j["command_handovers"] = commands_->handovers();
  j["command_writers_matched"] = commands_->writers_matched_total();
  auto a = command_to_frame_ns_;
  auto b = frame_to_sample_ns_;
  j["latency_ns"] = {{"command_to_frame", PercentileJson(a)},
                     {"frame_to_sample", PercentileJson(b)},
                     {"ring_dropped", latency_ring_.dropped()}};
  j["sched"] = harness_->rt_report().Describe();
  if (harness_->has_loop()) j["timing"] = harness_->TimingJson();
  return j;
}

}  // namespace adcs::wheel
