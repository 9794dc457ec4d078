#include "adcs/dds/node_harness.h"

#include <spdlog/spdlog.h>

#include <sys/resource.h>

#include <fstream>
#include <stdexcept>
#include <thread>

#include "adcs/rt/clock.h"
#include "adcs/rt/stop_signal.h"

namespace adcs::dds {

void WriteJsonFile(const std::string& path, const nlohmann::json& j) {
  std::ofstream out(path);
  out << j.dump(2) << "\n";
  out.close();
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
}

nlohmann::json ProcessUsageJson() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) * 1e-6;
  };
  return {{"cpu_s", seconds(usage.ru_utime) + seconds(usage.ru_stime)},
          {"max_rss_kib", usage.ru_maxrss}};
}

NodeHarness::NodeHarness(Participant& participant, std::string process,
                         std::uint32_t satellite_id, const rt::RtOptions& rt)
    : participant_(participant),
      process_(std::move(process)),
      satellite_id_(satellite_id),
      rt_options_(rt) {
  if (const std::int64_t offset_ns = rt::TestClockOffsetNs(); offset_ns != 0) {
    if (offset_ns < 0) {
      throw std::invalid_argument(fmt::format("${} must be >= 0 (got {})",
                                              rt::kTestClockOffsetEnvVar, offset_ns));
    }
    spdlog::warn("{}: TEST ONLY: this process's clocks run {} ns ahead (${})", process_,
                 offset_ns, rt::kTestClockOffsetEnvVar);
  }
}

NodeHarness::~NodeHarness() {
  if (loop_) {
    loop_->RequestStop();
    loop_->Join();
  }
}

const rt::RtReport& NodeHarness::StartLoop(Loop loop) {
  if (loop_) throw std::logic_error(process_ + ": the loop was started twice");
  timing_ = std::make_unique<TimingReporter>(participant_, process_, satellite_id_,
                                             loop.period_ns, loop.expected_cycles);
  loop_ = std::make_unique<rt::CyclicLoop>(loop.period_ns, rt_options_, loop.phase);
  rt_report_ = loop.wakeup != nullptr
                   ? loop_->Start(std::move(loop.cycle), std::move(loop.on_event), *loop.wakeup)
                   : loop_->Start(std::move(loop.cycle));
  timing_->SetRtReport(rt_report_);
  spdlog::info("{}: loop thread {} ({}), memory {}", process_, rt_report_.Describe(),
               rt_options_.cpu >= 0 ? "pinned" : "not pinned",
               rt_report_.memory_locked ? "locked" : "not locked");
  return rt_report_;
}

const rt::RtReport& NodeHarness::LockMemory() {
  rt_report_.memory_locked = rt_options_.lock_memory && rt::LockMemory(rt_options_.require_rt);
  return rt_report_;
}

void NodeHarness::DrainAll() {
  if (loop_) timing_->Drain(loop_->records());
  if (drain_) drain_();
}

void NodeHarness::Supervise(const Supervision& s) {
  drain_ = s.drain;
  const auto start = std::chrono::steady_clock::now();
  auto next_report = start + std::chrono::seconds(1);
  const auto expired = [&] {
    return s.duration_s > 0.0 && std::chrono::steady_clock::now() - start >
                                     std::chrono::duration<double>(s.duration_s);
  };
  while (!rt::StopRequested().load() && !expired() && !(loop_ && loop_->finished())) {
    if (s.wait) {
      s.wait();
    } else {
      std::this_thread::sleep_for(s.tick);
    }
    DrainAll();
    every_tick_.Poll();
    if (std::chrono::steady_clock::now() >= next_report) {
      next_report += std::chrono::seconds(1);
      if (loop_) timing_->Report(s.deadline_misses ? s.deadline_misses() : 0);
      if (s.report) s.report();
      every_second_.Poll();
    }
  }
}

void NodeHarness::Stop() {
  if (loop_) {
    loop_->RequestStop();
    loop_->Join();
  }
  DrainAll();
  every_tick_.Poll();
}

nlohmann::json NodeHarness::TimingJson() const {
  if (!loop_) return nullptr;
  return timing_->RunJson(loop_->records().dropped());
}

}  // namespace adcs::dds
