// A process killed mid-run: the other side fails safe; a restarted controller resumes control.
#include <gtest/gtest.h>
#include <signal.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>
#include <thread>

#include "child_process.h"
#include "fake_plant.h"

namespace adcs::rigtest {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

std::vector<std::string> ControllerArgs(std::uint32_t domain, const std::string& stats) {
  return {BinPath("controller"), "--domain", std::to_string(domain), "--priority", "0",
          "--scenario", SourcePath("deploy/scenarios/nominal.yaml"), "--controller",
          SourcePath("deploy/controllers/pd_smc.yaml"), "--stats", stats,
          "--discovery-timeout", "20"};
}

// Wheel command x [N m] per CSV row time [s].
std::vector<std::pair<double, double>> CommandColumn(const std::string& csv_path) {
  std::ifstream in(csv_path);
  std::string line;
  std::getline(in, line);  // header: t_s first, tw_cmd_x_nm the 15th column
  std::vector<std::pair<double, double>> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    if (v.size() > 14) rows.emplace_back(v[0], v[14]);
  }
  return rows;
}

TEST(RestartTest, KilledControllerMeansZeroTorqueAndARestartedOneResumes) {
  // GIVEN plant_sim and controller in realtime for 10 s
  const std::string dir = FreshDir("restart");
  ChildProcess plant({BinPath("plant_sim"), "--domain", "112", "--priority", "0", "--scenario",
                      SourcePath("deploy/scenarios/nominal.yaml"), "--duration", "10",
                      "--csv-every", "0.01", "--out", dir, "--discovery-timeout", "20"},
                     dir + "/plant.log");
  auto first = std::make_unique<ChildProcess>(ControllerArgs(112, dir + "/c1.json"), dir + "/c1.log");
  // WHEN the controller is killed after 3 s and a new one starts 2 s later
  std::this_thread::sleep_for(seconds(3));
  first->Signal(SIGKILL);
  first->Wait(seconds(5));
  std::this_thread::sleep_for(seconds(2));
  ChildProcess second(ControllerArgs(112, dir + "/c2.json"), dir + "/c2.log");
  ASSERT_EQ(plant.Wait(seconds(60)), 0) << plant.Log();
  second.Signal(SIGTERM);
  second.Wait(seconds(10));

  // THEN the plant logged and counted one zero-torque episode,
  const auto stats = nlohmann::json::parse(ReadFile(dir + "/plant_stats.json"));
  EXPECT_EQ(stats["zero_torque_episodes"], 1) << stats.dump(2);
  EXPECT_GT(stats["zero_torque_steps"].get<int>(), 1000) << stats.dump(2);
  EXPECT_NE(plant.Log().find("ZERO WHEEL TORQUE"), std::string::npos) << plant.Log();
  // applied zero torque while no controller ran, and torque again after the restart.
  bool zero_in_gap = false;
  bool torque_after = false;
  double t_kill = -1.0;
  for (const auto& [t, cmd] : CommandColumn(dir + "/trajectory.csv")) {
    if (t_kill < 0.0 && t > 2.0 && cmd == 0.0) t_kill = t;
    if (t_kill > 0.0 && t > t_kill + 0.5 && t < t_kill + 1.5) zero_in_gap = zero_in_gap || cmd == 0.0;
    if (t_kill > 0.0 && t > t_kill + 3.0 && cmd != 0.0) torque_after = true;
  }
  EXPECT_GT(t_kill, 2.0);
  EXPECT_TRUE(zero_in_gap);
  EXPECT_TRUE(torque_after) << "the restarted controller did not resume control";
}

TEST(RestartTest, KilledPlantPutsTheControllerInSafeMode) {
  // GIVEN plant_sim and controller in realtime, and a test participant watching the commands
  const std::string dir = FreshDir("plant_killed");
  ChildProcess controller(ControllerArgs(113, dir + "/c.json"), dir + "/c.log");
  ChildProcess plant({BinPath("plant_sim"), "--domain", "113", "--priority", "0", "--scenario",
                      SourcePath("deploy/scenarios/nominal.yaml"), "--duration", "30", "--out",
                      dir, "--discovery-timeout", "20"},
                     dir + "/plant.log");
  FakePlant observer(113);  // only its command reader is used; it never publishes
  std::this_thread::sleep_for(seconds(3));
  const auto before = observer.Commands();
  ASSERT_TRUE(std::any_of(before.begin(), before.end(),
                          [](const SeenCommand& c) { return !IsZero(c) && !c.safe_mode; }))
      << controller.Log() << plant.Log();
  // WHEN the plant is killed
  plant.Signal(SIGKILL);
  plant.Wait(seconds(5));
  observer.ClearCommands();
  std::this_thread::sleep_for(milliseconds(1000));
  // THEN within the deadline the controller commands zero torque, flagged as safe mode,
  const auto after = observer.Commands();
  ASSERT_GT(after.size(), 50U);
  for (std::size_t i = after.size() / 2; i < after.size(); ++i) {
    EXPECT_TRUE(IsZero(after[i]));
    EXPECT_TRUE(after[i].safe_mode);
  }
  controller.Signal(SIGTERM);
  ASSERT_EQ(controller.Wait(seconds(10)), 0) << controller.Log();
  // and counted and logged the episode.
  const auto stats = nlohmann::json::parse(ReadFile(dir + "/c.json"));
  EXPECT_EQ(stats["safe_mode_episodes"], 1) << stats.dump(2);
  EXPECT_NE(controller.Log().find("SAFE MODE"), std::string::npos);
}

}  // namespace
}  // namespace adcs::rigtest
