// Lockstep through the launcher (two processes over Fast DDS) reproduces the offline simulator.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>

#include "adcs/control/controller_config.h"
#include "adcs/offline/closed_loop.h"
#include "adcs/plant/scenario.h"
#include "child_process.h"

namespace adcs::rigtest {
namespace {

// The same arithmetic on the same doubles: the two runs must agree to the last printed digit.
constexpr double kMetricRelTol = 1e-12;

std::string Hil(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> argv{SourcePath("deploy/hil"), "run"};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildProcess hil(argv, log);
  const auto rc = hil.Wait(std::chrono::seconds(200));
  EXPECT_EQ(rc, 0) << hil.Log();
  return RunFolderOf(hil.Log());
}

TEST(LockstepTest, DistributedRunEqualsOfflineSimulator) {
  // GIVEN the nominal scenario, shortened to 20 s, at 100 Hz control, and PD-SMC
  const std::string dir = FreshDir("lockstep");
  plant::Scenario scenario = plant::LoadScenario(SourcePath("deploy/scenarios/nominal.yaml"));
  scenario.duration_s = 20.0;
  scenario.control_period_s = 0.01;
  const auto preset = control::LoadControllerConfig(SourcePath("deploy/controllers/pd_smc.yaml"));
  const auto law = control::MakeLaw(preset, offline::ReferenceOf(scenario), scenario.control_period_s);
  offline::ClosedLoopOptions offline_options;
  offline_options.csv_path = dir + "/offline.csv";
  offline_options.csv_every_s = 0.0;
  const plant::Metrics offline = offline::RunClosedLoop(scenario, *law, offline_options);

  // WHEN the rig runs it in lockstep: plant_sim and controller as processes over Fast DDS
  const std::string run = Hil({"--scenario", SourcePath("deploy/scenarios/nominal.yaml"),
                               "--controller", SourcePath("deploy/controllers/pd_smc.yaml"),
                               "--clock", "lockstep", "--rate-hz", "100", "--duration", "20",
                               "--csv-every", "0", "--domain", "106", "--out", dir,
                               "--build-dir", ADCS_BIN_DIR},
                              dir + "/hil.log");
  ASSERT_FALSE(run.empty());

  // THEN every plant step of the trajectory is identical to the offline one
  const std::string rig_csv = ReadFile(run + "/trajectory.csv");
  const std::string offline_csv = ReadFile(dir + "/offline.csv");
  EXPECT_EQ(std::count(rig_csv.begin(), rig_csv.end(), '\n'), 20001);
  EXPECT_TRUE(rig_csv == offline_csv) << "lockstep trajectory differs from the offline one";
  // and so are the metrics.
  const auto metrics = nlohmann::json::parse(ReadFile(run + "/metrics.json"))["values"];
  const double rig_final = metrics["final_attitude_error_deg"].get<double>();
  EXPECT_NEAR(rig_final, offline.final_attitude_error_deg,
              kMetricRelTol * std::abs(offline.final_attitude_error_deg));
  EXPECT_NEAR(metrics["cost_eq30"].get<double>(), offline.cost_eq30, kMetricRelTol * offline.cost_eq30);
  // The run folder holds the manifest, logs and copied configs.
  const auto manifest = nlohmann::json::parse(ReadFile(run + "/manifest.json"));
  EXPECT_EQ(manifest["result"], "completed");
  EXPECT_EQ(manifest["clock"], "lockstep");
  for (const char* f : {"plant_sim.log", "controller.log", "config/scenario.yaml",
                        "config/controller.yaml", "config/qos.xml", "plant_stats.json",
                        "controller_stats.json"}) {
    EXPECT_TRUE(std::filesystem::exists(run + "/" + f)) << f;
  }
}

}  // namespace
}  // namespace adcs::rigtest
