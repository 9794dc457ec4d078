// The rig across hosts (issue #13), with network namespaces standing in for the hosts:
// `deploy/hil run --rig FILE` creates them, runs each process in its host's namespace, and
// removes them. Every process of these tests runs inside namespaces the test's launcher made;
// their addresses (10.77.x.y) exist only there. Needs root (CI runs as root): never skipped.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "child_process.h"
#include "netns_helpers.h"

namespace adcs::rigtest {
namespace {

constexpr int kServerToControllerKill_s = 5;

// The pid the launcher recorded for `name` in <run>/pids, or -1.
int PidOf(const std::string& run, const std::string& name) {
  std::ifstream in(run + "/pids");
  std::string n;
  int pid = -1;
  while (in >> n >> pid) {
    if (n == name) return pid;
  }
  return -1;
}

// The run folder the launcher created under `out` (before it prints it at the end).
std::string OnlyRunIn(const std::string& out) {
  for (int i = 0; i < 300; ++i) {
    std::error_code missing;  // until the launcher has made `out`
    for (const auto& e : std::filesystem::directory_iterator(out, missing)) {
      if (e.is_directory()) return e.path().string();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return "";
}

// The run folder of a launcher started with --out `out`, once plant_sim's loop runs; "" if it
// does not within a minute (start-up and discovery).
std::string RunOnceLoopRuns(const std::string& out) {
  const std::string run = OnlyRunIn(out);
  if (run.empty() || !WaitFor(run + "/plant_sim.log", "plant_sim: loop thread", seconds(60))) {
    return "";
  }
  return run;
}

// The monitor's count of the controller's commands against the controller's own: each one
// received, counted lost (a gap in seq) or sent before the monitor's first (before_first: the
// monitor's reader of the commands can match after the loop started, later with security's
// handshake), but for losses after its last received command, which no gap shows: at most
// kUnseenTailLosses of them, or 1 % of the commands if more: a best-effort reader on a loaded
// host loses in bursts (it lost a quarter of 20 000 in a fresh-clone run beside the other
// tests, and 11 after its last), so no fixed count bounds the tail; 1 % still catches a monitor
// that stopped counting early.
constexpr long kUnseenTailLosses = 10;
void ExpectMonitorAccountsForEveryCommand(const nlohmann::json& torque, long commands) {
  const long seen = torque["received"].get<long>() + torque["lost"].get<long>() +
                    torque["before_first"].get<long>();
  EXPECT_LE(seen, commands) << torque.dump(2);
  EXPECT_GE(seen, commands - std::max(kUnseenTailLosses, commands / 100)) << torque.dump(2);
}

struct RigCase {
  const char* file;
  const char* label;
  const char* namespace_prefix;
  bool secure;  // the rig file's security (static peers across hosts: on by default)
};
void PrintTo(const RigCase& c, std::ostream* os) { *os << c.label; }

class LockstepAcrossHostsTest : public ::testing::TestWithParam<RigCase> {};

// plant_sim, controller and monitor on three namespaced hosts, in lockstep for the paper's
// 200 s (deploy/run.sh's default job): the same bytes as adcs_sim, through a discovery server
// or static peers alike.
TEST_P(LockstepAcrossHostsTest, EqualsAdcsSimByteForByte) {
  const RigCase& c = GetParam();
  const std::string dir = FreshDir(std::string("netns_lockstep_") + c.label);
  // WHEN the rig runs it in lockstep across the three hosts, watched by the monitor, THEN the
  // trajectory and every metric are adcs_sim's
  const std::string run = ExpectLockstepEqualsAdcsSim(
      dir, {"--rig", SourcePath(std::string("deploy/rigs/") + c.file), "--monitor"});
  ASSERT_FALSE(run.empty());
  // and with the rig's security: the static rig's default (on across hosts), each process with
  // its own role of the run's PKI; the Discovery Server rig plain (security: off, Fast DDS 2.9.1)
  const auto manifest = Json(run + "/manifest.json");
  EXPECT_EQ(manifest["security"]["on"].get<bool>(), c.secure) << manifest["security"].dump();
  for (const char* process : {"plant_sim", "controller", "monitor"}) {
    const std::string command = manifest["commands"][process];
    EXPECT_EQ(command.find("--security-dir " + run + "/security") != std::string::npos, c.secure)
        << process << ": " << command;
  }
  // and each process ran in its host's namespace
  for (const auto& [process, ns] :
       {std::pair{"plant_sim", "-sim "}, {"controller", "-flight "}, {"monitor", "-ground "}}) {
    const std::string command = manifest["commands"][process];
    EXPECT_EQ(command.rfind("ip netns exec adcs-", 0), 0u) << process << ": " << command;
    EXPECT_NE(command.find(ns), std::string::npos) << process << ": " << command;
  }
  // and every step's command crossed the flight computer's link, and every sample the ground
  // station's: a datagram each at least (shared memory would have bypassed the links)
  const auto network = Json(run + "/network.json");
  const auto controller = Json(run + "/controller_stats.json");
  EXPECT_GE(network["flight"]["tx_packets"].get<long>(), controller["commands"].get<long>())
      << network.dump(2);
  EXPECT_GE(controller["commands"].get<long>(), 20000);
  EXPECT_GE(network["ground"]["rx_packets"].get<long>(), 20000) << network.dump(2);
  // and the monitor, on the ground station, accounted for every command the controller sent:
  // received or counted lost (its readers are best effort, so as never to hold the loop back,
  // and a busy machine drops some); and it did follow the run, most of it at least
  const auto torque = Json(run + "/monitor/monitor_summary.json")["topics"]["torque_cmd"];
  ExpectMonitorAccountsForEveryCommand(torque, controller["commands"].get<long>());
  EXPECT_GE(torque["received"].get<long>(), controller["commands"].get<long>() / 2)
      << torque.dump(2);
  // and nothing of the rig's network is left
  for (const auto& n : Namespaces()) EXPECT_NE(n.rfind(c.namespace_prefix, 0), 0u) << n;
}

INSTANTIATE_TEST_SUITE_P(Discovery, LockstepAcrossHostsTest,
                         ::testing::Values(
                             RigCase{"three_hosts.yaml", "discovery_server", "adcs-3h-", false},
                             RigCase{"three_hosts_static.yaml", "static_peers", "adcs-3s-", true}),
                         [](const auto& test_info) { return std::string(test_info.param.label); });

// A bad rig file: exit 1 (usage) with the file and the key named, and no namespace created.
TEST(RigFileTest, BadRigFilesAreRefusedNamingTheFileAndKey) {
  const std::string dir = FreshDir("netns_bad_rig");
  const std::string good = WriteRig(dir, "t_bad", "tb", 61);
  const std::string text = ReadFile(good);
  struct Bad {
    std::string from, to, key;
  };
  const std::vector<Bad> bad{
      {"namespace: adcs-tb-sim", "namespace: tb-sim", "hosts.sim.namespace"},
      {"10.77.61.12,", "10.78.0.12,", "hosts.flight.address"},
      {"controller: flight", "controller: moon", "place.controller"},
      {"plant_sim: sim, ", "", "place.plant_sim"},
      {"name: t_bad", "name: t_bad\nclock: {}", "clock"},
      {"port: 11811", "port: 80", "discovery.servers[0].port"},
  };
  for (size_t i = 0; i < bad.size(); ++i) {
    std::string t = text;
    const auto at = t.find(bad[i].from);
    ASSERT_NE(at, std::string::npos) << bad[i].from;
    t.replace(at, bad[i].from.size(), bad[i].to);
    const std::string path = dir + "/bad" + std::to_string(i) + ".yaml";
    std::ofstream(path) << t;
    ChildProcess hil(Hil({"--rig", path, "--clock", "lockstep", "--duration", "1"}, dir),
                     dir + "/bad" + std::to_string(i) + ".log");
    EXPECT_EQ(hil.Wait(seconds(30)), 1) << hil.Log();
    EXPECT_NE(hil.Log().find("rig file '" + path + "': " + bad[i].key + ":"), std::string::npos)
        << hil.Log();
  }
  // and a malformed impairment is refused by name, saying what is accepted
  const std::vector<std::pair<std::string, std::string>> bad_impairments{
      {"delay=abc", "impairment 'delay=abc': delay=T with T a whole number of µs"},
      {"delay=1ms,jitter=2ms", "jitter 2000 µs is larger than delay 1000 µs"},
      {"dup=150%", "impairment 'dup=150%': dup=P% with P in (0, 100]"},
      {"rate=1mbit", "impairment 'rate=1mbit': unknown (known: loss=N%, delay=T"},
  };
  for (size_t i = 0; i < bad_impairments.size(); ++i) {
    const auto& [spec, message] = bad_impairments[i];
    ChildProcess impaired(Hil({"--rig", good, "--clock", "lockstep", "--duration", "1",
                               "--impair", "flight:" + spec},
                              dir),
                          dir + "/impair" + std::to_string(i) + ".log");
    EXPECT_EQ(impaired.Wait(seconds(60)), 1) << impaired.Log();
    EXPECT_NE(impaired.Log().find(message), std::string::npos) << impaired.Log();
  }
  for (const auto& n : Namespaces()) EXPECT_NE(n.rfind("adcs-tb-", 0), 0u) << n;
}

// A run that fails, and one stopped by SIGINT, remove the rig's network and everything in it; a
// run refused because the rig is in use leaves the run that holds it alone.
TEST(LeftoverTest, FailedAndInterruptedRunsRemoveTheNetwork) {
  const std::string dir = FreshDir("netns_ends");
  const std::string rig = WriteRig(dir, "t_end", "te", 64);
  {
    // a plant_sim that refuses its options (a negative duration): the run fails, exit 2
    ChildProcess hil(Hil({"--rig", rig, "--clock", "lockstep", "--duration", "-5"}, dir + "/f"),
                     dir + "/f.log");
    EXPECT_EQ(hil.Wait(seconds(60)), 2) << hil.Log();
    EXPECT_NE(hil.Log().find("plant_sim exited with code 1"), std::string::npos) << hil.Log();
  }
  {
    // SIGINT mid-run: stopped, exit 130
    const std::string out = dir + "/i";
    ChildProcess hil(Hil({"--rig", rig, "--clock", "realtime", "--duration", "60", "--priority",
                          "0", "--plant-priority", "0"},
                         out),
                     out + ".log");
    const std::string run = RunOnceLoopRuns(out);
    ASSERT_FALSE(run.empty()) << hil.Log();
    // a second run of the same rig meanwhile is refused, and leaves the first one running
    ChildProcess second(Hil({"--rig", rig, "--clock", "lockstep", "--duration", "1"}, dir + "/s"),
                        dir + "/s.log");
    EXPECT_EQ(second.Wait(seconds(60)), 2) << second.Log();
    EXPECT_NE(second.Log().find("is in use by the run of pid"), std::string::npos) << second.Log();
    const int plant = PidOf(run, "plant_sim");
    EXPECT_GT(plant, 0);
    EXPECT_EQ(kill(plant, 0), 0) << "the refused run stopped the first run's plant_sim";
    hil.Signal(SIGINT);
    EXPECT_EQ(hil.Wait(seconds(30)), 130) << hil.Log();
  }
  for (const auto& n : Namespaces()) EXPECT_NE(n.rfind("adcs-te-", 0), 0u) << n;
}

// A launcher killed by SIGKILL leaves its namespaces and the processes in them: `deploy/hil
// clean` removes both, and so does the next run of the same rig.
TEST(LeftoverTest, KilledLauncherIsCleanedByCleanAndByTheNextRun) {
  const std::string dir = FreshDir("netns_leftover");
  const std::string rig = WriteRig(dir, "t_left", "tl", 62);
  for (const std::string how : {"clean", "next run"}) {
    SCOPED_TRACE(how);
    const std::string out = dir + "/" + (how == "clean" ? "a" : "b");
    ChildProcess hil(Hil({"--rig", rig, "--clock", "realtime", "--duration", "60",
                          "--priority", "0", "--plant-priority", "0"},
                         out),
                     out + ".log");
    const std::string run = RunOnceLoopRuns(out);
    ASSERT_FALSE(run.empty()) << hil.Log();
    hil.Signal(SIGKILL);
    ASSERT_EQ(hil.Wait(seconds(10)), 128 + SIGKILL);
    // GIVEN the leftover: the namespaces, with the rig's processes still running in them
    EXPECT_EQ(Namespaces().count("adcs-tl-sim"), 1u);
    const std::string pids = Output("ip netns pids adcs-tl-sim");
    EXPECT_FALSE(pids.empty()) << "plant_sim should still run in adcs-tl-sim";
    if (how == "clean") {
      // WHEN deploy/hil clean runs
      ChildProcess clean({SourcePath("deploy/hil"), "clean"}, dir + "/clean.log");
      EXPECT_EQ(clean.Wait(seconds(30)), 0) << clean.Log();
      EXPECT_NE(clean.Log().find("rig 't_left'"), std::string::npos) << clean.Log();
    } else {
      // WHEN the same rig runs again
      const std::string again = dir + "/c";
      ChildProcess next(Hil({"--rig", rig, "--clock", "lockstep", "--duration", "2"}, again),
                        again + ".log");
      EXPECT_EQ(next.Wait(seconds(60)), 0) << next.Log();
      EXPECT_NE(next.Log().find("cleaned a leftover"), std::string::npos) << next.Log();
    }
    // THEN no namespace of the rig is left, nor any process that ran in them
    for (const auto& n : Namespaces()) EXPECT_NE(n.rfind("adcs-tl-", 0), 0u) << n;
    for (size_t at = 0; at < pids.size();) {
      const size_t end = pids.find('\n', at);
      const std::string pid = pids.substr(at, end - at);
      if (!pid.empty()) {
        EXPECT_FALSE(std::filesystem::exists("/proc/" + pid)) << "pid " << pid;
      }
      if (end == std::string::npos) break;
      at = end + 1;
    }
  }
}

// The discovery server killed mid-run and started again (--restart discovery): the loop
// already established runs on, and a controller started after the restart (--restart
// controller) finds the plant through the restarted server and brings the satellite home.
// Server: kill at loop start + 3 s; controller: kill 5 s after the server's restart.
TEST(DiscoveryServerTest, KilledAndRestartedMidRunTheLoopRunsOnAndNewcomersFindPeers) {
  const std::string dir = FreshDir("netns_discovery_restart");
  const std::string rig = WriteRig(dir, "t_dsr", "td", 63);
  ChildProcess hil(Hil({"--rig", rig, "--clock", "realtime", "--duration", "40", "--controller",
                        SourcePath("deploy/controllers/pd_smc_modified.yaml"), "--restart",
                        "controller,discovery"},
                       dir),
                   dir + "/hil.log");
  const std::string run = RunOnceLoopRuns(dir);
  ASSERT_FALSE(run.empty()) << hil.Log();
  std::this_thread::sleep_for(seconds(3));
  // GIVEN the server killed while the loop runs, and started again by the launcher
  const int server = PidOf(run, "discovery_0");
  ASSERT_GT(server, 0);
  kill(server, SIGKILL);
  ASSERT_TRUE(WaitFor(run + "/events.log", "discovery_0 restarted", seconds(10)));
  std::this_thread::sleep_for(seconds(kServerToControllerKill_s));
  // WHEN the controller is killed, and a new one started, after the server's restart
  const int controller = PidOf(run, "controller");
  ASSERT_GT(controller, 0);
  kill(controller, SIGKILL);
  ASSERT_EQ(hil.Wait(seconds(120)), 0) << hil.Log();

  // THEN the new controller closed the loop through the restarted server: the clean 40 s run
  // ends at ~0.01 deg; 2 deg is the 2 % band of the 120 deg manoeuvre
  const auto metrics = Json(run + "/metrics.json")["values"];
  EXPECT_LT(metrics["final_attitude_error_deg"].get<double>(), 2.0);
  const std::string events = ReadFile(run + "/events.log");
  EXPECT_NE(events.find("controller restarted"), std::string::npos) << events;
  // and the server's death did not break the running loop: had it, the plant would have had
  // zero torque from then on until the new controller, at least the 5 s between the kills
  // (5000 steps at 1 kHz). The controller's kill costs zero torque until its successor
  // matches and answers, ~1 s here.
  const auto plant = Json(run + "/plant_stats.json");
  EXPECT_GE(plant["zero_torque_episodes"].get<int>(), 1) << plant.dump(2);
  EXPECT_LT(plant["zero_torque_steps"].get<int>(), kServerToControllerKill_s * 1000 * 4 / 5)
      << plant.dump(2);
}

// deploy/rigs/three_hosts_standby.yaml: the primary controller on flight, the hot standby on a
// host of its own (spare), secure (static peers across hosts). The primary killed mid-run.
TEST(StandbyAcrossHostsTest, PrimaryKilledTheStandbyOnItsOwnHostTakesTheCommandStream) {
  const std::string dir = FreshDir("netns_standby");
  ChildProcess hil(Hil({"--rig", SourcePath("deploy/rigs/three_hosts_standby.yaml"), "--clock",
                        "realtime", "--duration", "40", "--standby", "--controller",
                        SourcePath("deploy/controllers/pd_smc_modified.yaml")},
                       dir),
                   dir + "/hil.log");
  const std::string run = RunOnceLoopRuns(dir);
  ASSERT_FALSE(run.empty()) << hil.Log();
  std::this_thread::sleep_for(seconds(5));
  // WHEN the primary controller is killed
  const int controller = PidOf(run, "controller");
  ASSERT_GT(controller, 0);
  kill(controller, SIGKILL);
  // THEN the run completes on the standby's commands
  ASSERT_EQ(hil.Wait(seconds(120)), 0) << hil.Log();
  const std::string events = ReadFile(run + "/events.log");
  EXPECT_NE(events.find("controller_standby's commands are used now"), std::string::npos) << events;
  const auto manifest = Json(run + "/manifest.json");
  const std::string standby = manifest["commands"]["controller_standby"];
  EXPECT_EQ(standby.rfind("ip netns exec adcs-sb-spare ", 0), 0u) << standby;
  for (const char* arg : {"--standby", "--phase-lock arrival", "--security-dir "}) {
    EXPECT_NE(standby.find(arg), std::string::npos) << arg << ": " << standby;
  }
  EXPECT_TRUE(manifest["security"]["on"].get<bool>()) << manifest["security"].dump();
  // and the plant counted the handover, and the primary's silence as its own satellite's
  // deadline miss, not another's: on a protected topic Fast DDS hashes the key (MD5) for the
  // instance handle, which the reader once took for a stranger's
  const auto plant = Json(run + "/plant_stats.json");
  EXPECT_GE(plant["command_handovers"].get<int>(), 1) << plant.dump(2);
  EXPECT_EQ(plant["command_foreign_deadline_misses"].get<int>(), 0) << plant.dump(2);
  EXPECT_GE(plant["command_writers_matched"].get<int>(), 2) << plant.dump(2);
  // and the standby's commands were used: without them the plant would have had zero torque
  // for the 30 s after the kill (30 000 steps at 1 kHz); allow 5 s of a stalled machine
  EXPECT_LT(plant["zero_torque_steps"].get<int>(), 5000) << plant.dump(2);
  EXPECT_GT(Json(run + "/controller_standby_stats.json")["commands"].get<long>(), 0);
  // and the satellite converged: the clean 40 s run ends at ~0.01 deg; 2 deg is the 2 % band
  EXPECT_LT(Json(run + "/metrics.json")["values"]["final_attitude_error_deg"].get<double>(), 2.0);
  for (const auto& n : Namespaces()) EXPECT_NE(n.rfind("adcs-sb-", 0), 0u) << n;
}

// 5 % of the packets lost each way on the flight computer's link, discovery included:
// reliable lockstep QoS sends each lost one again (the first sample too: TRANSIENT_LOCAL), and
// the run is still adcs_sim's, byte for byte.
TEST(NetworkFaultTest, LockstepWithFivePercentLossEqualsAdcsSim) {
  const std::string dir = FreshDir("netns_lockstep_loss");
  const std::string rig = WriteRig(dir, "t_loss", "tx", 65);
  const std::string run =
      ExpectLockstepEqualsAdcsSim(dir, {"--rig", rig, "--impair", "flight:loss=5%"});
  ASSERT_FALSE(run.empty());
  // The loss was real: 20 000 commands and 20 000 sensor sets at least crossed the link, so
  // about 2 000 drops are expected; fewer than 500 has a probability below 1e-300.
  const auto network = Json(run + "/network.json");
  EXPECT_GE(network["flight"]["impairment_dropped"].get<long>(), 500) << network.dump(2);
}

// A 200 ms partition of the flight computer (its link down) in realtime: both ends fall back
// to their fail-safe (the plant to zero torque, the controller to safe mode), each counts the
// deadline misses, and control comes back once the link is up.
TEST(NetworkFaultTest, RealtimePartitionGivesSafeModeAtBothEndsAndRecovers) {
  const std::string dir = FreshDir("netns_partition");
  const std::string rig = WriteRig(dir, "t_part", "tp", 66);
  ChildProcess hil(Hil({"--rig", rig, "--clock", "realtime", "--duration", "40", "--controller",
                        SourcePath("deploy/controllers/pd_smc_modified.yaml")},
                       dir),
                   dir + "/hil.log");
  const std::string run = RunOnceLoopRuns(dir);
  ASSERT_FALSE(run.empty()) << hil.Log();
  std::this_thread::sleep_for(seconds(8));
  const std::string link = "python3 " + SourcePath("deploy/rigs/rig.py") + " link " + rig +
                           " flight ";
  ASSERT_EQ(std::system((link + "down").c_str()), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_EQ(std::system((link + "up").c_str()), 0);
  ASSERT_EQ(hil.Wait(seconds(120)), 0) << hil.Log();

  // The partition (200 ms at least) outlasts the 50 ms deadlines at both ends.
  const auto plant = Json(run + "/plant_stats.json");
  const auto controller = Json(run + "/controller_stats.json");
  EXPECT_GE(plant["command_deadline_misses"].get<int>(), 1) << plant.dump(2);
  EXPECT_GE(plant["zero_torque_episodes"].get<int>(), 1) << plant.dump(2);
  EXPECT_GE(controller["deadline_misses"].get<int>(), 1) << controller.dump(2);
  // the partition's safe-mode episode, and the one of the run's end
  EXPECT_GE(controller["safe_mode_episodes"].get<int>(), 2) << controller.dump(2);
  // and control came back: the clean 40 s run ends at ~0.01 deg; 2 deg is the 2 % band
  const auto metrics = Json(run + "/metrics.json")["values"];
  EXPECT_LT(metrics["final_attitude_error_deg"].get<double>(), 2.0);
  EXPECT_GE(plant["commands_used"].get<int>(), 3500) << plant.dump(2);
}

// 5 % loss each way on the flight computer's link in realtime, watched by the monitor on the
// ground station: the lost commands are counted (received + lost = sent), and the loop rides
// through (best effort: the next sample replaces a lost one 10 ms later).
TEST(NetworkFaultTest, RealtimeLossIsCountedAndRiddenThrough) {
  const std::string dir = FreshDir("netns_realtime_loss");
  const std::string rig = WriteRig(dir, "t_rloss", "tr", 67);
  ChildProcess hil(Hil({"--rig", rig, "--clock", "realtime", "--duration", "40", "--controller",
                        SourcePath("deploy/controllers/pd_smc_modified.yaml"), "--monitor",
                        "--impair", "flight:loss=5%"},
                       dir),
                   dir + "/hil.log");
  ASSERT_EQ(hil.Wait(seconds(120)), 0) << hil.Log();
  const std::string run = RunFolderOf(hil.Log());
  ASSERT_FALSE(run.empty()) << hil.Log();
  const auto controller = Json(run + "/controller_stats.json");
  const auto torque = Json(run + "/monitor/monitor_summary.json")["topics"]["torque_cmd"];
  ExpectMonitorAccountsForEveryCommand(torque, controller["commands"].get<long>());
  // about 200 of 4 000 lost; fewer than 50 has a probability below 1e-40
  EXPECT_GE(torque["lost"].get<long>(), 50) << torque.dump(2);
  const auto metrics = Json(run + "/metrics.json")["values"];
  EXPECT_LT(metrics["final_attitude_error_deg"].get<double>(), 2.0);
}

// `deploy/hil units` for the real machines of deploy/rigs/lab.yaml: each host gets the units of
// the processes placed on it, which systemd-analyze verify accepts without a warning, with
// the scheduling, limits, restart policy and profile files the rig needs; nothing is started.
TEST(UnitsTest, EachHostGetsVerifiedUnitsOfItsOwnProcesses) {
  const std::string dir = FreshDir("netns_units");
  const std::string rig = SourcePath("deploy/rigs/lab.yaml");
  const std::vector<std::pair<std::string, std::vector<std::string>>> hosts{
      {"sim", {"plant-sim", "discovery-1"}},
      {"flight", {"controller"}},
      {"ground", {"discovery-0", "monitor"}}};
  for (const auto& [host, processes] : hosts) {
    SCOPED_TRACE(host);
    const std::string out = dir + "/" + host;
    ChildProcess units({SourcePath("deploy/hil"), "units", "--rig", rig, "--host", host, "--out",
                        out, "--build-dir", ADCS_BIN_DIR, "--cpu-affinity", "1"},
                       out + ".log");
    ASSERT_EQ(units.Wait(seconds(60)), 0) << units.Log();
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(out)) {
      if (e.path().extension() == ".service") files.push_back(e.path().filename().string());
    }
    std::sort(files.begin(), files.end());
    std::vector<std::string> expected;
    for (const auto& p : processes) expected.push_back("adcs-lab-" + p + ".service");
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(files, expected);
    // nothing ran: no process log, no pids
    EXPECT_FALSE(std::filesystem::exists(out + "/pids"));
    // systemd's own check, offline: every key known, every ExecStart executable
    const std::string verify = Output("systemd-analyze verify " + out + "/*.service 2>&1; echo rc=$?");
    EXPECT_EQ(verify, "rc=0\n");
    for (const auto& f : files) {
      const std::string unit = ReadFile(out + "/" + f);
      EXPECT_EQ(unit.find("ip netns"), std::string::npos) << unit;
      EXPECT_NE(unit.find("LimitMEMLOCK=infinity"), std::string::npos) << unit;
      EXPECT_NE(unit.find("CPUAffinity=1"), std::string::npos) << unit;
      EXPECT_NE(unit.find("WantedBy=multi-user.target"), std::string::npos) << unit;
    }
  }
  const std::string controller = ReadFile(dir + "/flight/adcs-lab-controller.service");
  EXPECT_NE(controller.find("CPUSchedulingPolicy=fifo"), std::string::npos) << controller;
  EXPECT_NE(controller.find("LimitRTPRIO=80"), std::string::npos) << controller;
  EXPECT_NE(controller.find("Restart=on-failure"), std::string::npos) << controller;
  EXPECT_NE(controller.find("--transport adcs_rig_controller"), std::string::npos) << controller;
  EXPECT_NE(controller.find("--qos " + dir + "/flight/config/qos.xml"), std::string::npos)
      << controller;
  const std::string plant = ReadFile(dir + "/sim/adcs-lab-plant-sim.service");
  EXPECT_NE(plant.find("Restart=no"), std::string::npos) << plant;  // plant_sim is the run
  EXPECT_NE(plant.find("LimitRTPRIO=70"), std::string::npos) << plant;
  const std::string server = ReadFile(dir + "/ground/adcs-lab-discovery-0.service");
  EXPECT_NE(server.find("-l 192.168.50.13 -p 11811 -b"), std::string::npos) << server;
  // the profile file names the controller's host address and both servers
  const std::string qos = ReadFile(dir + "/flight/config/qos.xml");
  EXPECT_NE(qos.find("<address>192.168.50.12</address>"), std::string::npos);
  EXPECT_NE(qos.find("44.53.01.5f.45.50.52.4f.53.49.4d.41"), std::string::npos);
  // --record: the monitor's host also gets the recorder, not restarted (a new one would start
  // its file again), which systemd accepts too
  const std::string rec = dir + "/ground-record";
  ChildProcess record({SourcePath("deploy/hil"), "units", "--rig", rig, "--host", "ground", "--out",
                       rec, "--build-dir", ADCS_BIN_DIR, "--record"},
                      rec + ".log");
  ASSERT_EQ(record.Wait(seconds(60)), 0) << record.Log();
  const std::string recorder = ReadFile(rec + "/adcs-lab-recorder.service");
  EXPECT_NE(recorder.find("Restart=no"), std::string::npos) << recorder;
  EXPECT_NE(recorder.find("--out " + rec + "/recording.mcap"), std::string::npos) << recorder;
  EXPECT_NE(recorder.find("--transport adcs_rig_monitor"), std::string::npos) << recorder;
  EXPECT_EQ(Output("systemd-analyze verify " + rec + "/*.service 2>&1; echo rc=$?"), "rc=0\n");
  // a host with no process of the rig is refused
  ChildProcess none({SourcePath("deploy/hil"), "units", "--rig", rig, "--host", "moon", "--out",
                     dir + "/moon", "--build-dir", ADCS_BIN_DIR},
                    dir + "/moon.log");
  EXPECT_EQ(none.Wait(seconds(30)), 1) << none.Log();
}

// Clocks across hosts (issue #13): the controller's clocks shifted by a known offset, as on a
// flight computer of its own (deploy/hil --test-clock-offset, $ADCS_TEST_CLOCK_OFFSET_NS).
// The monitor, on the ground station, must recover the offset within its stated uncertainty,
// report the loop's round trip on the plant's clock alone (unchanged by the offset), and
// withhold the one-way figures whose two clocks do not compare. The controller, locked to its
// samples' arrival, uses each sample within about one phase of its arrival.
struct ClockCase {
  const char* label;
  std::int64_t offset_ns;
  int subnet;
  const char* tag;
};
void PrintTo(const ClockCase& c, std::ostream* os) { *os << c.label; }
class ClockAcrossHostsTest : public ::testing::TestWithParam<ClockCase> {};

TEST_P(ClockAcrossHostsTest, OffsetRecoveredRoundTripKeptOneWayRefused) {
  const ClockCase c = GetParam();
  const std::string dir = FreshDir(std::string("netns_clock_") + c.label);
  const std::string rig = WriteRig(dir, std::string("t_clk_") + c.tag, c.tag, c.subnet);
  std::vector<std::string> args{"--rig", rig, "--clock", "realtime", "--duration", "40",
                                "--controller", SourcePath("deploy/controllers/pd_smc_modified.yaml"),
                                "--monitor"};
  if (c.offset_ns != 0) {
    args.insert(args.end(), {"--test-clock-offset", "controller=" + std::to_string(c.offset_ns)});
  }
  ChildProcess hil(Hil(args, dir), dir + "/hil.log");
  ASSERT_EQ(hil.Wait(seconds(150)), 0) << hil.Log();
  const std::string run = RunFolderOf(hil.Log());
  ASSERT_FALSE(run.empty()) << hil.Log();
  const auto summary = Json(run + "/monitor/monitor_summary.json");
  const auto clocks = summary["clocks"];
  const auto plant = Json(run + "/plant_stats.json");
  const auto controller = Json(run + "/controller_stats.json");

  // The namespaces share one kernel clock: the controller's runs exactly offset_ns ahead, and
  // every receipt bounds it causally, so the estimate's interval holds it whatever the load.
  ASSERT_GE(clocks["receipts"].get<long>(), 1000) << clocks.dump(2);  // of ~4000 commands
  const auto offset = clocks["controller_offset"];
  const auto estimate_ns = offset["offset_ns"].get<std::int64_t>();
  const auto uncertainty_ns = offset["uncertainty_ns"].get<std::int64_t>();
  EXPECT_LE(std::llabs(estimate_ns - c.offset_ns), uncertainty_ns) << offset.dump(2);
  EXPECT_EQ(offset["restarts"].get<int>(), 0) << offset.dump(2);
  // half the fastest legs of ~4000 round trips: far below a period even on a busy machine
  EXPECT_LT(uncertainty_ns, 10'000'000) << offset.dump(2);

  // The round trip is the plant's clock minus the plant's clock: the monitor's figure is the
  // plant's own (the same receipts, within the histogram's 1/64 and a few best-effort losses),
  // nowhere near the offset (a leak of it would read 3.1 s).
  const auto rtt = clocks["round_trip"];
  const double plant_p50 = plant["loop_round_trip_ns"]["p50"].get<double>();
  EXPECT_NEAR(rtt["p50"].get<double>(), plant_p50, 0.05 * plant_p50 + 20'000) << rtt.dump(2);
  EXPECT_GT(rtt["p50"].get<double>(), 0.0);
  EXPECT_LT(rtt["p50"].get<double>(), 1e9) << rtt.dump(2);

  // One-way figures between two hosts' CLOCK_MONOTONIC are withheld, not printed wrong:
  const auto made = summary["end_to_end"]["sensor_to_command_made"];
  EXPECT_FALSE(made["comparable"].get<bool>()) << made.dump(2);
  EXPECT_FALSE(made.contains("p50")) << made.dump(2);
  const auto age = summary["topics"]["torque_cmd"]["age"];
  EXPECT_FALSE(age["comparable"].get<bool>()) << age.dump(2);
  EXPECT_FALSE(age.contains("p50")) << age.dump(2);
  // and a leg corrected by the estimate is comparable only when its uncertainty is smaller
  for (const char* leg : {"plant_to_controller", "controller_to_plant"}) {
    const auto l = clocks["one_way"][leg];
    if (l["comparable"].get<bool>()) {
      EXPECT_GE(l["p50"].get<std::int64_t>(), uncertainty_ns) << l.dump(2);
    } else {
      EXPECT_FALSE(l.contains("p50")) << l.dump(2);
    }
  }

  // The controller, on another host than its plant, locks to its samples' arrival: the median
  // sample is used within one phase (500 us) of the wake-up after its arrival. Unlocked, the
  // shifted controller would wake 3.5 ms + 0.5 ms after the sensor instants instead.
  EXPECT_EQ(controller["phase_lock"], "arrival");
  const auto sample_age = controller["sample_age_ns"];
  EXPECT_GE(sample_age["count"].get<long>(), 3000) << sample_age.dump(2);
  EXPECT_LE(sample_age["p50"].get<std::int64_t>(), 2 * 500'000) << sample_age.dump(2);
  // and the loop converged (the clean 40 s run ends at ~0.01 deg; 2 deg is the 2 % band)
  const auto metrics = Json(run + "/metrics.json")["values"];
  EXPECT_LT(metrics["final_attitude_error_deg"].get<double>(), 2.0);
}

INSTANTIATE_TEST_SUITE_P(Clocks, ClockAcrossHostsTest,
                         ::testing::Values(ClockCase{"shifted", 3'123'456'789, 70, "tk"},
                                           ClockCase{"unshifted", 0, 71, "tu"}),
                         [](const auto& test_info) { return std::string(test_info.param.label); });

}  // namespace
}  // namespace adcs::rigtest
