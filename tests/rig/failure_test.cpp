// Bad configuration and absent peers, with the real executables: clear message, non-zero exit.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <map>
#include <thread>

#include <nlohmann/json.hpp>

#include "child_process.h"
#include "fake_plant.h"

namespace adcs::rigtest {
namespace {

using std::chrono::seconds;

struct Outcome {
  std::optional<int> rc;
  std::string log;
};

Outcome RunToEnd(const std::vector<std::string>& argv, const std::string& name) {
  ChildProcess p(argv, FreshDir(name) + "/out.log");
  Outcome o;
  o.rc = p.Wait(seconds(30));
  o.log = p.Log();
  return o;
}

TEST(RigFailureTest, UnknownProfileFileIsAClearErrorForBothProcesses) {
  // GIVEN a QoS profile file that does not exist, WHEN each process starts with it,
  for (const char* exe : {"controller", "plant_sim"}) {
    const Outcome o = RunToEnd({BinPath(exe), "--qos", "/nonexistent/qos.xml", "--domain", "108"},
                               std::string("bad_qos_") + exe);
    // THEN it exits non-zero naming the file.
    EXPECT_EQ(o.rc, 1) << exe << ": " << o.log;
    EXPECT_NE(o.log.find("QoS profile file '/nonexistent/qos.xml' does not exist"),
              std::string::npos) << o.log;
  }
}

TEST(RigFailureTest, UnknownTransportProfileIsAClearError) {
  const Outcome o = RunToEnd({BinPath("controller"), "--transport", "no_such_profile", "--domain",
                              "108", "--scenario", SourcePath("deploy/scenarios/nominal.yaml"),
                              "--controller", SourcePath("deploy/controllers/pd_smc.yaml")},
                             "bad_transport");
  EXPECT_EQ(o.rc, 1) << o.log;
  EXPECT_NE(o.log.find("participant profile 'no_such_profile' not found"), std::string::npos)
      << o.log;
}

TEST(RigFailureTest, ADeadlineUnderTwoControlPeriodsIsAClearErrorForEveryProcess) {
  // GIVEN the rig's QoS file with the sensor readers' deadline cut from 50 to 15 ms
  const std::string dir = FreshDir("short_deadline");
  const std::string qos = dir + "/qos.xml";
  std::string text = ReadFile(SourcePath("deploy/qos/adcs_qos.xml"));
  const std::string reader = "<data_reader profile_name=\"rt_sensor_reader\">";
  const std::string deadline = "<nanosec>50000000</nanosec>";
  const auto at = text.find(deadline, text.find(reader));
  ASSERT_NE(at, std::string::npos);
  text.replace(at, deadline.size(), "<nanosec>15000000</nanosec>");
  std::ofstream(qos) << text;
  // WHEN each process starts with it at 100 Hz (10 ms: 15 ms is under two periods)
  const std::vector<std::string> scenario{"--scenario", SourcePath("deploy/scenarios/nominal.yaml")};
  const std::vector<std::string> preset{"--controller", SourcePath("deploy/controllers/pd_smc.yaml")};
  const std::map<std::string, std::vector<std::string>> own_args{
      {"controller", {scenario[0], scenario[1], preset[0], preset[1]}},
      {"plant_sim", scenario}, {"wheel_bridge", {}}, {"monitor", {}}};
  for (const auto& [exe, args] : own_args) {
    std::vector<std::string> argv{BinPath(exe), "--qos", qos, "--rate-hz", "100", "--domain", "108"};
    argv.insert(argv.end(), args.begin(), args.end());
    const Outcome o = RunToEnd(argv, "short_deadline_" + exe);
    // THEN it exits 1 before any discovery, naming the file, the profile and both durations.
    EXPECT_EQ(o.rc, 1) << exe << ": " << o.log;
    EXPECT_NE(o.log.find(qos + ": profile 'rt_sensor_reader': deadline 15 ms is less than two "
                         "control periods (2 x 10 ms)"), std::string::npos) << exe << ": " << o.log;
  }
  // and at 200 Hz (5 ms) the same file is taken.
  const Outcome ok = RunToEnd({BinPath("controller"), "--qos", qos, "--rate-hz", "200", "--domain",
                               "108", "--discovery-timeout", "1", "--scenario",
                               SourcePath("deploy/scenarios/nominal.yaml"), "--controller",
                               SourcePath("deploy/controllers/pd_smc.yaml")},
                              "short_deadline_200hz");
  EXPECT_EQ(ok.log.find("deadline"), std::string::npos) << ok.log;
}

TEST(RigFailureTest, AScenarioWhoseControlPeriodDisagreesWithTheRigIsRefused) {
  // GIVEN nominal.yaml stating a 1 ms control period, WHEN plant_sim runs it at 100 Hz
  const std::string dir = FreshDir("stated_period");
  std::string text = ReadFile(SourcePath("deploy/scenarios/nominal.yaml"));
  text.replace(text.find("duration_s:"), 0, "control_period_s: 0.001\n");
  std::ofstream(dir + "/scenario.yaml") << text;
  const Outcome o = RunToEnd({BinPath("plant_sim"), "--rate-hz", "100", "--domain", "108",
                              "--scenario", dir + "/scenario.yaml", "--out", dir + "/out"},
                             "stated_period_plant");
  // THEN it exits 1 at start naming the file and the key.
  EXPECT_EQ(o.rc, 1) << o.log;
  EXPECT_NE(o.log.find(dir + "/scenario.yaml: key 'control_period_s': 0.001 s (1000 Hz) "
                       "disagrees with --rate-hz 100"), std::string::npos) << o.log;
}

TEST(RigFailureTest, APhaseNotLessThanThePeriodIsAClearError) {
  // GIVEN a 1 kHz controller asked to wake 1000 µs after each sensor instant (a whole period)
  const Outcome o = RunToEnd({BinPath("controller"), "--rate-hz", "1000", "--phase-us", "1000",
                              "--domain", "108", "--scenario",
                              SourcePath("deploy/scenarios/nominal.yaml"), "--controller",
                              SourcePath("deploy/controllers/pd_smc.yaml")},
                             "bad_phase");
  // THEN it refuses at start, before any discovery, naming the limit.
  EXPECT_EQ(o.rc, 1) << o.log;
  EXPECT_NE(o.log.find("--phase-us 1000 must be less than the control period (1000 us at 1000 Hz)"),
            std::string::npos) << o.log;
}

TEST(RigFailureTest, MissingScenarioIsAClearError) {
  const Outcome o = RunToEnd({BinPath("plant_sim"), "--scenario", "/nonexistent/scenario.yaml",
                              "--domain", "108", "--out", FreshDir("missing_scenario_out")},
                             "missing_scenario");
  EXPECT_EQ(o.rc, 1) << o.log;
  EXPECT_NE(o.log.find("/nonexistent/scenario.yaml"), std::string::npos) << o.log;
}

TEST(RigFailureTest, ControllerWithoutPlantTimesOutWithAClearMessage) {
  // GIVEN no plant on domain 109, WHEN the controller waits 1 s for one
  const Outcome o = RunToEnd({BinPath("controller"), "--domain", "109", "--discovery-timeout", "1",
                              "--priority", "0", "--scenario",
                              SourcePath("deploy/scenarios/nominal.yaml"), "--controller",
                              SourcePath("deploy/controllers/pd_smc.yaml")},
                             "no_plant");
  // THEN it gives up with exit code 2 and says what it waited for.
  EXPECT_EQ(o.rc, 2) << o.log;
  EXPECT_NE(o.log.find("no plant_sim appeared on DDS domain 109 within 1.0 s"), std::string::npos)
      << o.log;
}

TEST(RigFailureTest, PlantWithoutControllerTimesOutWithAClearMessage) {
  const Outcome o = RunToEnd({BinPath("plant_sim"), "--domain", "110", "--discovery-timeout", "1",
                              "--priority", "0", "--scenario",
                              SourcePath("deploy/scenarios/nominal.yaml"), "--out",
                              FreshDir("no_controller_out")},
                             "no_controller");
  EXPECT_EQ(o.rc, 2) << o.log;
  EXPECT_NE(o.log.find("no controller appeared on DDS domain 110 within 1.0 s"), std::string::npos)
      << o.log;
}

TEST(RigFailureTest, LockstepPlantGivesUpWhenTheControllerStopsAnswering) {
  // GIVEN a lockstep rig on domain 118 whose plant waits at most 1 s for each answer
  const std::string dir = FreshDir("answer_timeout");
  const std::string scenario = SourcePath("deploy/scenarios/nominal.yaml");
  ChildProcess controller({BinPath("controller"), "--clock", "lockstep", "--domain", "118",
                           "--priority", "0", "--scenario", scenario, "--controller",
                           SourcePath("deploy/controllers/pd_smc.yaml")},
                          dir + "/controller.log");
  ChildProcess plant({BinPath("plant_sim"), "--clock", "lockstep", "--domain", "118",
                      "--priority", "0", "--answer-timeout", "1", "--scenario", scenario,
                      "--out", dir + "/out"},
                     dir + "/plant.log");
  // WHEN the controller stops (SIGSTOP) once the run is under way
  const auto until = std::chrono::steady_clock::now() + seconds(30);
  while (plant.Log().find("controller matched") == std::string::npos &&
         std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_NE(plant.Log().find("controller matched"), std::string::npos) << plant.Log();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  controller.Signal(SIGSTOP);
  // THEN the plant gives up with exit code 3, naming the step it waited for and the timeout
  // (the 200 s scenario cannot have ended in the 0.5 s it ran).
  const std::optional<int> rc = plant.Wait(seconds(60));
  controller.Signal(SIGCONT);
  EXPECT_EQ(rc, 3) << plant.Log();
  EXPECT_NE(plant.Log().find("controller lost"), std::string::npos) << plant.Log();
  EXPECT_NE(plant.Log().find("within 1.0 s"), std::string::npos) << plant.Log();
}

// The controller as a process without the privileges real time needs: no CAP_SYS_NICE or
// CAP_IPC_LOCK (dropped from the bounding set, so root loses them at exec) and rlimits that
// allow neither SCHED_FIFO nor locking its memory.
std::vector<std::string> Unprivileged(const std::string& dir, int domain,
                                      std::vector<std::string> extra) {
  std::vector<std::string> argv{"/usr/bin/prlimit", "--rtprio=0", "--memlock=65536",
                                "/usr/bin/setpriv", "--inh-caps=-all",
                                "--bounding-set=-sys_nice,-ipc_lock", BinPath("controller"),
                                "--domain", std::to_string(domain), "--priority", "80", "--scenario",
                                SourcePath("deploy/scenarios/nominal.yaml"), "--controller",
                                SourcePath("deploy/controllers/pd_smc.yaml"), "--stats",
                                dir + "/stats.json", "--discovery-timeout", "20"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(RigFailureTest, WithoutRtPrivilegesTheControllerWarnsOnceAndStillControls) {
  // GIVEN an unprivileged controller asking for SCHED_FIFO 80 and locked memory
  const std::string dir = FreshDir("unprivileged");
  ChildProcess controller(Unprivileged(dir, 119, {}), dir + "/controller.log");
  FakePlant plant(119);
  ASSERT_TRUE(plant.WaitForController(std::chrono::milliseconds(20000))) << controller.Log();
  // WHEN it runs on valid data (until it commands torque, at most 20 s)
  std::uint64_t seq = plant.Stream(1, std::chrono::milliseconds(1000), {});
  const auto controlling = [&plant] {
    const auto seen = plant.Commands();
    return std::any_of(seen.begin(), seen.end(),
                       [](const SeenCommand& c) { return !IsZero(c) && !c.safe_mode; });
  };
  for (int i = 0; i < 95 && !controlling(); ++i) {
    seq = plant.Stream(seq, std::chrono::milliseconds(200), {});
  }
  EXPECT_TRUE(controlling()) << controller.Log();
  controller.Signal(SIGTERM);
  ASSERT_EQ(controller.Wait(seconds(10)), 0) << controller.Log();
  // THEN each refusal is one warning that says what to do, and the stats say what it got.
  const std::string log = controller.Log();
  EXPECT_EQ(Count(log, "SCHED_FIFO priority 80 refused"), 1U) << log;
  EXPECT_NE(log.find("CAP_SYS_NICE"), std::string::npos) << log;
  const auto stats = nlohmann::json::parse(ReadFile(dir + "/stats.json"));
  EXPECT_EQ(stats["sched"], "SCHED_OTHER 0") << stats.dump(2);
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
  // (the sanitizers' mlockall interceptor does nothing and returns 0: their builds cannot see this.)
  EXPECT_EQ(Count(log, "mlockall refused"), 1U) << log;
  EXPECT_EQ(stats["memory_locked"], false) << stats.dump(2);
#endif
}

TEST(RigFailureTest, WithoutRtPrivilegesRequireRtIsAClearError) {
  // GIVEN the same unprivileged controller with --require-rt, and a plant so that it starts
  // its loop (domain 121: ctest -j runs the test above beside this one)
  const std::string dir = FreshDir("unprivileged_require_rt");
  ChildProcess controller(Unprivileged(dir, 121, {"--require-rt"}), dir + "/controller.log");
  FakePlant plant(121);
  // Sensor data until it has gone: not WaitForController, which can miss a controller that
  // matched and exited at once (its endpoints unmatch again; seen under ctest -j2).
  std::uint64_t seq = 1;
  const auto until = std::chrono::steady_clock::now() + seconds(30);
  while (controller.running() && std::chrono::steady_clock::now() < until) {
    seq = plant.Stream(seq, std::chrono::milliseconds(100), {});
  }
  // THEN it exits 1 before controlling, naming what was refused and why it is fatal.
  EXPECT_EQ(controller.Wait(seconds(20)), 1) << controller.Log();
  EXPECT_NE(controller.Log().find(" refused: "), std::string::npos) << controller.Log();
  EXPECT_NE(controller.Log().find("(--require-rt set)"), std::string::npos) << controller.Log();
  for (const auto& c : plant.Commands()) EXPECT_TRUE(IsZero(c)) << "torque from command " << c.seq;
}

TEST(RigFailureTest, LauncherNamesTheProcessThatDied) {
  // GIVEN a launcher run whose controller cannot start (missing preset is caught by the
  // launcher itself, so use a bad transport, which only the process detects)
  const std::string dir = FreshDir("launcher_death");
  ChildProcess hil({SourcePath("deploy/hil"), "run", "--clock", "lockstep", "--duration", "5",
                    "--domain", "111", "--transport", "no_such_profile", "--out", dir,
                    "--build-dir", ADCS_BIN_DIR},
                   dir + "/hil.log");
  // THEN the launcher fails and names the process that exited.
  EXPECT_EQ(hil.Wait(seconds(60)), 2) << hil.Log();
  EXPECT_NE(hil.Log().find("exited with code 1"), std::string::npos) << hil.Log();
}

}  // namespace
}  // namespace adcs::rigtest
