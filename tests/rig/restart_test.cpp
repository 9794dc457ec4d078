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

// A stretch of trajectory rows whose wheel command is exactly zero on all three axes: the
// plant's fail safe, or a controller in safe mode.
struct ZeroRun {
  double start_s{0.0};
  double end_s{0.0};
  bool ended{false};  // a row with torque follows
  double length_s() const { return end_s - start_s; }
};

// The zero-command runs of a trajectory CSV that start after its first row with torque (before
// that row no controller had answered yet).
std::vector<ZeroRun> ZeroRunsAfterControl(const std::string& csv_path) {
  std::ifstream in(csv_path);
  std::string line;
  std::getline(in, line);  // header: t_s first, tw_cmd_{x,y,z}_nm the 15th to 17th columns
  std::vector<ZeroRun> runs;
  bool controlled = false;
  bool in_run = false;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    if (v.size() < 17) continue;
    const bool zero = v[14] == 0.0 && v[15] == 0.0 && v[16] == 0.0;
    if (!zero) {
      if (in_run) runs.back().ended = true;
      controlled = true;
      in_run = false;
    } else if (controlled) {
      if (!in_run) runs.push_back({v[0], v[0], false});
      runs.back().end_s = v[0];
      in_run = true;
    }
  }
  return runs;
}

// The last N of "(after episode N)" in a controller log: episodes it left (0 if none).
int ResumedEpisodes(const std::string& log) {
  const std::string key = "control resumed (after episode ";
  const auto at = log.rfind(key);
  return at == std::string::npos ? 0 : std::stoi(log.substr(at + key.size()));
}

TEST(RestartTest, KilledControllerMeansZeroTorqueAndARestartedOneResumes) {
  // GIVEN plant_sim and controller in realtime for 15 s, the controller in control
  const std::string dir = FreshDir("restart");
  ChildProcess plant({BinPath("plant_sim"), "--domain", "112", "--priority", "0", "--scenario",
                      SourcePath("deploy/scenarios/nominal.yaml"), "--duration", "15",
                      "--csv-every", "0.01", "--out", dir, "--discovery-timeout", "20"},
                     dir + "/plant.log");
  auto first = std::make_unique<ChildProcess>(ControllerArgs(112, dir + "/c1.json"), dir + "/c1.log");
  FakePlant observer(112);  // only its command reader is used; it never publishes
  // Waited for, not assumed after a fixed time: start-up and discovery take seconds under a
  // sanitizer or on a loaded machine (at most 20 s here).
  const auto controlling = [&observer] {
    const auto seen = observer.Commands();
    return std::any_of(seen.begin(), seen.end(),
                       [](const SeenCommand& c) { return !IsZero(c) && !c.safe_mode; });
  };
  for (int i = 0; i < 200 && !controlling(); ++i) std::this_thread::sleep_for(milliseconds(100));
  ASSERT_TRUE(controlling()) << first->Log() << plant.Log();
  // WHEN the controller is killed after 1 s of control and a new one starts 2 s later
  std::this_thread::sleep_for(seconds(1));
  first->Signal(SIGKILL);
  first->Wait(seconds(5));
  std::this_thread::sleep_for(seconds(2));
  ChildProcess second(ControllerArgs(112, dir + "/c2.json"), dir + "/c2.log");
  ASSERT_EQ(plant.Wait(seconds(60)), 0) << plant.Log();
  second.Signal(SIGTERM);
  second.Wait(seconds(10));

  // THEN the plant logged and counted at least one zero-torque episode: the kill's. The
  // processes run SCHED_OTHER, so on a loaded machine a command can also arrive later than the
  // 50 ms deadline now and then, each such one an episode of its own: the count has no upper
  // bound that holds under load, so the kill's episode is checked by its time window below.
  const auto stats = nlohmann::json::parse(ReadFile(dir + "/plant_stats.json"));
  EXPECT_GE(stats["zero_torque_episodes"].get<int>(), 1) << stats.dump(2);
  EXPECT_GT(stats["zero_torque_steps"].get<int>(), 1000) << stats.dump(2);
  EXPECT_NE(plant.Log().find("ZERO WHEEL TORQUE"), std::string::npos) << plant.Log();
  // The plant applied zero torque all the while no controller ran, and torque again after the
  // restart: in its trajectory, after control began, exactly one run of zero commands is longer
  // than 1 s, and it lasts at least kGap_s. The plant's time keeps the wall clock's pace, and
  // the test waited 2 s between the kill and the new start; less the 50 ms deadline, the 10 ms
  // rows and a plant stall integrated late against the new command, 1.5 s is left. A live
  // controller's late command makes a run of one stall (tens of ms at most), far below 1 s.
  constexpr double kGap_s = 1.5;
  std::vector<ZeroRun> long_runs;
  for (const ZeroRun& r : ZeroRunsAfterControl(dir + "/trajectory.csv")) {
    if (r.length_s() > 1.0) long_runs.push_back(r);
  }
  ASSERT_EQ(long_runs.size(), 1U) << "zero-command runs longer than 1 s";
  EXPECT_GE(long_runs[0].length_s(), kGap_s) << "from t = " << long_runs[0].start_s << " s";
  EXPECT_TRUE(long_runs[0].ended) << "the restarted controller did not resume control";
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
  // THEN within the deadline the controller commands zero torque, flagged as safe mode (it
  // publishes every 10 ms, safe or not: more than half of the 100 is a bound with room for
  // stalls and best-effort loss),
  const auto after = observer.Commands();
  ASSERT_GT(after.size(), 50U);
  for (std::size_t i = after.size() / 2; i < after.size(); ++i) {
    EXPECT_TRUE(IsZero(after[i]));
    EXPECT_TRUE(after[i].safe_mode);
  }
  controller.Signal(SIGTERM);
  ASSERT_EQ(controller.Wait(seconds(10)), 0) << controller.Log();
  // and counted and logged the episode. On a loaded machine late sensor samples of the
  // SCHED_OTHER plant can put the controller in safe mode for a moment before the kill too, so
  // there is at least one episode, not exactly one. Each of those ended when fresh data came
  // back ("control resumed"); the kill's never did: every episode but the last ended.
  const auto stats = nlohmann::json::parse(ReadFile(dir + "/c.json"));
  EXPECT_GE(stats["safe_mode_episodes"].get<int>(), 1) << stats.dump(2);
  EXPECT_EQ(stats["safe_mode_episodes"].get<int>(), ResumedEpisodes(controller.Log()) + 1)
      << stats.dump(2) << controller.Log();
  EXPECT_NE(controller.Log().find("SAFE MODE"), std::string::npos);
}

}  // namespace
}  // namespace adcs::rigtest
