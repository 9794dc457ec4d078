// Bad configuration and absent peers, with the real executables: clear message, non-zero exit.
#include <gtest/gtest.h>

#include "child_process.h"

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
