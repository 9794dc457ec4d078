// latency_probe: a controller-shaped periodic loop on common/rt's CyclicLoop (the controller's
// loop) that measures its own wake-up latency as cyclictest does, reading attitude and
// publishing torque commands over DDS each cycle. Writes probe_wake.csv (per cycle, up to
// --raw-limit) and probe_summary.json, and publishes adcs/loop_timing once a second.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "adcs/common/cli_parse.h"
#include "adcs/common/control_rate.h"
#include "adcs/dds/qos_file.h"
#include "adcs/idl/topics.h"
#include "adcs/monitor/probe_loop.h"
#include "adcs/rt/clock.h"
#include "adcs/rt/cyclic_loop.h"
#include "adcs/rt/stop_signal.h"

namespace {

struct ProbeOptions {
  std::string qos, out{"."}, name{"latency_probe"};
  adcs::dds::ParticipantOptions participant;
  adcs::rt::RtOptions rt;
  std::uint32_t satellite_id{1};
  double rate_hz{1000.0}, seconds{10.0};
  double spin_us{0.0};  // busy work per cycle [µs], standing in for a control law
  std::int64_t phase_us{500};  // deadlines this long after multiples of the period (the controller's)
  std::size_t raw_limit{1'000'000};
};

nlohmann::json ToJson(const adcs::rt::Percentiles& p) {
  return {{"count", p.count}, {"p50", p.p50_ns}, {"p99", p.p99_ns}, {"p999", p.p999_ns}, {"max", p.max_ns}};
}

// One LoopTiming sample for the window since the previous one (non-RT thread).
void PublishTiming(adcs::dds::Writer<adcs::msg::LoopTimingPubSubType>& writer, adcs::msg::LoopTiming& s,
                   const adcs::rt::TimingStats::Window& w, std::uint64_t cycles, std::uint64_t overruns) {
  adcs::msg::SourceStamp stamp;
  stamp.seq(s.stamp().seq() + 1);
  stamp.mono_ns(adcs::rt::NowNs());
  stamp.real_ns(adcs::rt::RealNowNs());
  s.stamp(stamp);
  s.cycles(cycles);
  s.overruns(overruns);
  s.wake_latency_last_ns(w.wake_latency.last_ns);
  s.wake_latency_p50_ns(w.wake_latency.p50_ns);
  s.wake_latency_p99_ns(w.wake_latency.p99_ns);
  s.wake_latency_max_ns(w.wake_latency.max_ns);
  s.exec_last_ns(w.exec.last_ns);
  s.exec_p50_ns(w.exec.p50_ns);
  s.exec_p99_ns(w.exec.p99_ns);
  s.exec_max_ns(w.exec.max_ns);
  writer.Write(s);
}

int Run(const ProbeOptions& o) {
  adcs::dds::LoadQosFile(adcs::dds::ResolveQosFile(o.qos));
  adcs::rt::InstallStopHandlers();
  std::filesystem::create_directories(o.out);
  adcs::dds::Participant dds(o.participant);  // before the RT thread: DDS threads stay SCHED_OTHER
  adcs::monitor::ProbeCycle cycle(dds, o.satellite_id);
  adcs::dds::Writer<adcs::msg::LoopTimingPubSubType> timing(dds, adcs::idl::kLoopTimingTopic, adcs::idl::qos::kTimingWriter);
  const auto period_ns = adcs::ControlPeriodNs(o.rate_hz);
  const auto total_cycles = static_cast<std::uint64_t>(o.seconds * o.rate_hz);
  adcs::rt::CyclicLoop loop(period_ns, o.rt, {period_ns, o.phase_us * 1000});
  std::uint64_t run_cycles = 0;
  const auto spin_ns = static_cast<std::int64_t>(std::llround(o.spin_us * 1e3));
  const adcs::rt::RtReport got = loop.Start([&](std::int64_t) {
    cycle.Run();
    for (const std::int64_t until_ns = adcs::rt::NowNs() + spin_ns; adcs::rt::NowNs() < until_ns;) {
    }
    return ++run_cycles >= total_cycles || adcs::rt::StopRequested().load(std::memory_order_relaxed);
  });
  spdlog::info("latency_probe: {} Hz for {} s, loop thread {}, memory locked {}", o.rate_hz, o.seconds,
               got.Describe(), got.memory_locked);
  adcs::msg::LoopTiming sample;
  sample.satellite_id(o.satellite_id);
  sample.process(o.name);
  sample.period_ns(period_ns);
  sample.sched_policy(got.policy);
  sample.sched_priority(got.priority);
  adcs::rt::TimingStats stats(total_cycles);
  std::FILE* csv = std::fopen((o.out + "/probe_wake.csv").c_str(), "w");
  if (csv == nullptr) throw std::runtime_error("cannot open " + o.out + "/probe_wake.csv");
  std::fprintf(csv, "cycle,t_s,wake_latency_ns,exec_ns,overruns\n");
  std::uint64_t drained = 0, overruns = 0;
  std::int64_t next_report = adcs::rt::NowNs() + adcs::rt::kNsPerSecond;
  const auto drain = [&] {
    while (const auto r = loop.records().TryPop()) {
      stats.Add(*r);
      overruns += r->overruns;
      if (drained < o.raw_limit) {
        std::fprintf(csv, "%llu,%.6f,%lld,%lld,%u\n", static_cast<unsigned long long>(drained),
                     static_cast<double>(drained) / o.rate_hz, static_cast<long long>(r->wake_latency_ns),
                     static_cast<long long>(r->exec_ns), r->overruns);
      }
      ++drained;
    }
  };
  while (!loop.finished()) {
    adcs::rt::SleepUntil(adcs::rt::NowNs() + 50'000'000);
    drain();
    if (adcs::rt::NowNs() >= next_report) {
      PublishTiming(timing, sample, stats.TakeWindow(), drained, overruns);
      next_report += adcs::rt::kNsPerSecond;
    }
  }
  loop.Join();
  drain();
  std::fclose(csv);
  const adcs::rt::TimingStats::Window run = stats.Run();
  const nlohmann::json summary = {
      {"process", o.name}, {"rate_hz", o.rate_hz}, {"period_ns", period_ns}, {"transport", o.participant.profile},
      {"sched", got.Describe()}, {"memory_locked", got.memory_locked},
      {"timer_slack_ns", got.timer_slack_ns}, {"fair_slice_ns", got.fair_slice_ns}, {"cycles", run.cycles},
      {"overruns", run.overruns}, {"ring_dropped", loop.records().dropped()},
      {"commands_written", cycle.commands()}, {"attitude_samples_seen", cycle.attitude_samples()},
      {"wake_latency_ns", ToJson(run.wake_latency)}, {"exec_ns", ToJson(run.exec)}};
  std::ofstream(o.out + "/probe_summary.json") << summary.dump(2) << '\n';
  spdlog::info("latency_probe: {} cycles, wake-up latency p50 {} ns p99 {} ns max {} ns, {} overruns",
               run.cycles, run.wake_latency.p50_ns, run.wake_latency.p99_ns, run.wake_latency.max_ns, run.overruns);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Controller-shaped periodic loop (common/rt CyclicLoop) measuring its wake-up latency"};
  ProbeOptions o;
  o.participant.name = "latency_probe";
  app.add_option("--qos", o.qos, "rig QoS profile file");
  app.add_option("--transport", o.participant.profile, "participant profile (adcs_shm, adcs_udp_loopback, adcs_udp)")->capture_default_str();
  app.add_option("--domain", o.participant.domain_id, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--satellite", o.satellite_id, "satellite id")->capture_default_str();
  app.add_option("--rate-hz", o.rate_hz, "loop rate [Hz]")->check(CLI::Range(1.0, 10000.0))->capture_default_str();
  app.add_option("--seconds", o.seconds, "run time [s]")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--priority", o.rt.fifo_priority, "SCHED_FIFO priority 1..99, 0 = SCHED_OTHER")->check(CLI::Range(0, 99))->capture_default_str();
  app.add_option("--cpu", o.rt.cpu, "pin the loop thread to this CPU (-1 = no pinning)")->capture_default_str();
  app.add_option("--fair-slice-ns", o.rt.fair_slice_ns, "SCHED_OTHER: fair-scheduler slice to ask for [ns], 0 = kernel default")->check(CLI::Range(std::int64_t{0}, std::int64_t{100'000'000}))->capture_default_str();
  app.add_option("--phase-us", o.phase_us, "wake this long after each multiple of the period on CLOCK_MONOTONIC [us], as the controller does")->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--spin-us", o.spin_us, "busy work per cycle after the DDS write [us] (a control law's compute)")->check(CLI::Range(0.0, 1e6))->capture_default_str();
  app.add_flag("--require-rt", o.rt.require_rt, "fail instead of warning when SCHED_FIFO/mlockall is refused");
  app.add_option("--raw-limit", o.raw_limit, "cycles written to probe_wake.csv")->capture_default_str();
  app.add_option("--name", o.name, "process name in adcs/loop_timing")->capture_default_str();
  app.add_option("--out", o.out, "output folder")->capture_default_str();
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;
  o.participant.partition = adcs::dds::SatellitePartition(o.satellite_id);
  try {
    return Run(o);
  } catch (const std::exception& e) {
    spdlog::error("latency_probe: {}", e.what());
    return 1;
  }
}
