// The node harness every rig process runs on (common/dds/node_harness.h) and the exit codes
// (common/dds/exit_codes.h): the "log when this changes" watches, the stats file, the exit code
// of each outcome and exception, and a real CyclicLoop supervised until the duration, a stop
// request or the loop's own end. One participant on DDS domain 229 (the timing writer); the
// loops run SCHED_OTHER, and cycle counts are lower bounds (the machine is shared).
#include "adcs/dds/node_harness.h"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "adcs/dds/exit_codes.h"
#include "adcs/dds/qos_file.h"
#include "adcs/rt/stop_signal.h"
#include "child_process.h"

namespace adcs::dds {
namespace {

using rigtest::FreshDir;
using rigtest::ReadFile;
using rigtest::SourcePath;
using std::chrono::milliseconds;

constexpr std::uint32_t kDomain = 229;

rt::RtOptions PlainThread() {
  rt::RtOptions o;
  o.fifo_priority = 0;
  o.lock_memory = false;
  return o;
}

// Captures what spdlog logs while it lives.
class LogCapture {
 public:
  LogCapture()
      : previous_(spdlog::default_logger()),
        logger_(std::make_shared<spdlog::logger>(
            "capture", std::make_shared<spdlog::sinks::ostream_sink_mt>(out_))) {
    logger_->set_pattern("%v");
    spdlog::set_default_logger(logger_);
  }
  ~LogCapture() { spdlog::set_default_logger(previous_); }
  std::string text() const { return out_.str(); }

 private:
  std::ostringstream out_;
  std::shared_ptr<spdlog::logger> previous_;
  std::shared_ptr<spdlog::logger> logger_;
};

TEST(ChangeLogTest, CallsItsLogOncePerChangeWithTheNewAndThePreviousValue) {
  // GIVEN a watched counter and a watched flag that starts true
  std::atomic<std::uint64_t> episodes{0};
  std::atomic<bool> failsafe{true};
  std::vector<std::pair<std::uint64_t, std::uint64_t>> counter_calls;
  std::vector<bool> flag_calls;
  ChangeLog log;
  log.Watch(episodes, [&](std::uint64_t now, std::uint64_t before) {
    counter_calls.emplace_back(now, before);
  });
  log.Watch(failsafe, [&](bool now) { flag_calls.push_back(now); }, true);
  // WHEN nothing changed, THEN nothing is logged
  log.Poll();
  EXPECT_TRUE(counter_calls.empty());
  EXPECT_TRUE(flag_calls.empty());
  // WHEN each changes (the counter by two between polls), THEN one call each, however often polled
  episodes.store(2);
  failsafe.store(false);
  log.Poll();
  log.Poll();
  episodes.store(3);
  log.Poll();
  failsafe.store(true);
  log.Poll();
  log.Poll();
  const std::vector<std::pair<std::uint64_t, std::uint64_t>> expected{{2, 0}, {3, 2}};
  EXPECT_EQ(counter_calls, expected);
  EXPECT_EQ(flag_calls, (std::vector<bool>{false, true}));
}

TEST(WriteJsonFileTest, WritesTheJsonAndNamesTheFileItCannotWrite) {
  const std::string path = FreshDir("node_harness_stats") + "/stats.json";
  WriteJsonFile(path, {{"process", "test"}, {"cycles", 3}});
  EXPECT_EQ(nlohmann::json::parse(ReadFile(path))["cycles"], 3);
  const std::string bad = "/nonexistent/folder/stats.json";
  try {
    WriteJsonFile(bad, {{"process", "test"}});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write '" + bad + "'");
  }
}

TEST(ExitCodeTest, EachOutcomeAndExceptionHasItsCodeAndOneLogLine) {
  EXPECT_EQ(kExitUsage, cli::kExitUsage);
  EXPECT_EQ(RunMain("p", [] { return Outcome::kDone; }), 0);
  EXPECT_EQ(RunMain("p", [] { return Outcome::kStopped; }), 130);
  const auto code_and_log = [](auto thrower) {
    LogCapture capture;
    const int code = RunMain("plant_sim", [&]() -> Outcome { thrower(); return Outcome::kDone; });
    return std::make_pair(code, capture.text());
  };
  EXPECT_EQ(code_and_log([] { throw DiscoveryTimeout("no controller appeared"); }),
            std::make_pair(2, std::string("plant_sim: discovery timeout: no controller "
                                          "appeared\n")));
  EXPECT_EQ(code_and_log([] { throw PeerLost("controller", "no answer to step 3"); }),
            std::make_pair(3, std::string("plant_sim: controller lost: no answer to step 3\n")));
  EXPECT_EQ(code_and_log([] { throw std::invalid_argument("bad --phase-us"); }),
            std::make_pair(1, std::string("plant_sim: bad --phase-us\n")));
  EXPECT_EQ(code_and_log([] { throw 42; }),
            std::make_pair(1, std::string("plant_sim: unknown exception\n")));
}

// The stop watchdog, in a forked child whose run never returns after SIGTERM (a hung DDS
// teardown): it ends the child with the code OutputsWritten() named (130 here), with 4 before
// that, and logs its threads. Exit codes only: the deadline (0.2 s) is a lower bound on when it fires.
int ExitOfHungChild(bool outputs_written, std::string& log) {
  int ready[2], logs[2];
  if (pipe(ready) != 0 || pipe(logs) != 0) return -1;
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(logs[1], STDOUT_FILENO);
    dup2(logs[1], STDERR_FILENO);
    setenv("ADCS_STOP_WATCHDOG_S", "0.2", 1);
    spdlog::set_default_logger(spdlog::stdout_color_mt("hung_child"));
    const int code = RunMain("hung", [&]() -> Outcome {
      if (outputs_written) OutputsWritten(kExitStopped);
      const char byte = 1;
      if (write(ready[1], &byte, 1) != 1) _exit(90);
      for (;;) std::this_thread::sleep_for(std::chrono::milliseconds(10));  // SIGTERM ignored
    });
    _exit(100 + code);  // never: the watchdog ends the process
  }
  close(ready[1]);
  close(logs[1]);
  char byte = 0;
  if (read(ready[0], &byte, 1) != 1) return -2;
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  char buffer[4096];
  for (ssize_t n; (n = read(logs[0], buffer, sizeof buffer)) > 0;) log.append(buffer, static_cast<std::size_t>(n));
  close(ready[0]);
  close(logs[0]);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -3;
}

TEST(StopWatchdogTest, EndsAHungProcessWithItsCodeOnceItsOutputsAreWrittenFourBefore) {
  std::string written_log, unwritten_log;
  EXPECT_EQ(ExitOfHungChild(true, written_log), kExitStopped) << written_log;  // the code it named
  EXPECT_NE(written_log.find("hung: stop watchdog: still running 0.2 s after SIGTERM; its outputs "
                             "are written, so it exits 130"), std::string::npos) << written_log;
  EXPECT_NE(written_log.find("wchan="), std::string::npos) << written_log;  // the threads listed
  EXPECT_EQ(ExitOfHungChild(false, unwritten_log), kExitStopWatchdog) << unwritten_log;
  EXPECT_NE(unwritten_log.find("its outputs are not written: exit code 4"), std::string::npos)
      << unwritten_log;
}

TEST(StopWatchdogTest, ABadDeadlineIsAClearErrorAndARunThatReturnsDisarmsIt) {
  setenv("ADCS_STOP_WATCHDOG_S", "soon", 1);
  LogCapture capture;
  EXPECT_EQ(RunMain("p", [] { return Outcome::kDone; }), kExitError);
  EXPECT_NE(capture.text().find("ADCS_STOP_WATCHDOG_S must be a positive number of seconds, not "
                                "'soon'"), std::string::npos) << capture.text();
  // A run that returned leaves no watchdog behind: a later stop request ends nothing.
  setenv("ADCS_STOP_WATCHDOG_S", "0.05", 1);
  EXPECT_EQ(RunMain("p", [] { return Outcome::kDone; }), kExitDone);
  unsetenv("ADCS_STOP_WATCHDOG_S");
  rt::StopRequested().store(true);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // still alive to get here
  rt::StopRequested().store(false);
}

class NodeHarnessTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { LoadQosFile(SourcePath("deploy/qos/adcs_qos.xml")); }
  void SetUp() override {
    rt::StopRequested().store(false);
    participant_ = std::make_unique<Participant>(
        ParticipantOptions{kDomain, adcs::idl::qos::kUdpLoopback, "node_harness_test"});
  }
  void TearDown() override { rt::StopRequested().store(false); }

  std::unique_ptr<Participant> participant_;
};

TEST_F(NodeHarnessTest, RunsTheLoopUntilTheDurationAndReportsOnceASecond) {
  // GIVEN a harness running a 1 ms loop that counts its cycles and flips a flag once
  NodeHarness harness(*participant_, "harness_test", 1, PlainThread());
  std::atomic<std::uint64_t> cycles{0};
  std::atomic<std::uint64_t> episodes{0};
  std::vector<std::thread::id> log_threads;
  std::thread::id loop_thread;
  harness.OnChange(episodes,
                   [&](std::uint64_t) { log_threads.push_back(std::this_thread::get_id()); });
  harness.StartLoop({1'000'000, {}, 4096, [&](std::int64_t) noexcept {
                       if (cycles.fetch_add(1) == 10) {
                         loop_thread = std::this_thread::get_id();
                         episodes.store(1);
                       }
                       return false;
                     }});
  int reports = 0;
  int drains = 0;
  int miss_queries = 0;
  NodeHarness::Supervision supervision;
  supervision.duration_s = 1.3;
  supervision.tick = milliseconds(20);
  supervision.drain = [&] { ++drains; };
  supervision.report = [&] { ++reports; };
  supervision.deadline_misses = [&] { ++miss_queries; return std::uint64_t{0}; };
  // WHEN it is supervised for 1.3 s, then stopped
  const auto start = std::chrono::steady_clock::now();
  harness.Supervise(supervision);
  const auto supervised = std::chrono::steady_clock::now() - start;
  harness.Stop();
  // THEN it returned after the duration, the loop ran and was timed, the hooks were called
  // every tick and once a second, and the episode was logged once, by the supervisor
  EXPECT_GE(supervised, milliseconds(1300));
  EXPECT_LT(supervised, milliseconds(10000));
  EXPECT_GE(cycles.load(), 100U);
  const nlohmann::json timing = harness.TimingJson();
  ASSERT_TRUE(timing.is_object());
  EXPECT_GE(timing["cycles"].get<std::uint64_t>(), 100U);
  EXPECT_LE(timing["cycles"].get<std::uint64_t>(), cycles.load());
  EXPECT_GE(drains, 10);
  EXPECT_GE(reports, 1);
  EXPECT_EQ(miss_queries, reports);
  ASSERT_EQ(log_threads.size(), 1U);
  EXPECT_EQ(log_threads[0], std::this_thread::get_id());
  EXPECT_NE(log_threads[0], loop_thread);
  EXPECT_TRUE(harness.has_loop());
}

TEST_F(NodeHarnessTest, StopsOnAStopRequestAndStopsTheLoop) {
  // GIVEN a loop that never ends by itself, supervised without a duration
  NodeHarness harness(*participant_, "harness_test", 1, PlainThread());
  std::atomic<std::uint64_t> cycles{0};
  harness.StartLoop({1'000'000, {}, 4096, [&](std::int64_t) noexcept {
                       cycles.fetch_add(1);
                       return false;
                     }});
  // WHEN SIGINT's flag is set after 200 ms
  std::thread stopper([] {
    std::this_thread::sleep_for(milliseconds(200));
    rt::StopRequested().store(true);
  });
  harness.Supervise({});
  stopper.join();
  harness.Stop();
  // THEN the supervisor returned and the loop stopped: no cycle after Stop()
  const std::uint64_t after_stop = cycles.load();
  EXPECT_GE(after_stop, 20U);
  std::this_thread::sleep_for(milliseconds(50));
  EXPECT_EQ(cycles.load(), after_stop);
}

TEST_F(NodeHarnessTest, StopsWhenTheLoopFinished) {
  // GIVEN a loop whose cycle asks to stop at its 20th cycle, WHEN supervised without a duration
  NodeHarness harness(*participant_, "harness_test", 1, PlainThread());
  std::atomic<int> cycles{0};
  harness.StartLoop({1'000'000, {}, 4096,
                     [&](std::int64_t) noexcept { return cycles.fetch_add(1) + 1 == 20; }});
  NodeHarness::Supervision supervision;
  supervision.tick = milliseconds(5);
  harness.Supervise(supervision);
  harness.Stop();
  // THEN the supervisor returned on the loop's end, after exactly 20 cycles
  EXPECT_EQ(cycles.load(), 20);
  EXPECT_EQ(harness.TimingJson()["cycles"], 20);
}

TEST_F(NodeHarnessTest, WithoutALoopTheNodesOwnWaitIsTheTick) {
  // GIVEN no loop (lockstep) and the node's own wait as the tick, WHEN supervised for 0.3 s
  NodeHarness harness(*participant_, "harness_test", 1, PlainThread());
  harness.LockMemory();
  int waits = 0;
  NodeHarness::Supervision supervision;
  supervision.duration_s = 0.3;
  supervision.wait = [&] {
    ++waits;
    std::this_thread::sleep_for(milliseconds(10));
  };
  harness.Supervise(supervision);
  harness.Stop();
  // THEN the wait ran tick after tick, and there is no loop timing
  EXPECT_GE(waits, 5);
  EXPECT_FALSE(harness.has_loop());
  EXPECT_TRUE(harness.TimingJson().is_null());
  EXPECT_FALSE(harness.rt_report().memory_locked);  // PlainThread: lock_memory off
}

}  // namespace
}  // namespace adcs::dds
