#pragma once
/// @file
/// What the netns tests share: the namespaces that exist, a generated three-host rig, the
/// launcher's command line, and lockstep against adcs_sim (tests/netns/*_test.cpp).

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "child_process.h"

namespace adcs::rigtest {

using std::chrono::seconds;

// The output of a shell command (ip netns list, ip netns pids).
inline std::string Output(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  char buf[4096];
  while (const size_t n = fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  pclose(pipe);
  return out;
}

inline std::set<std::string> Namespaces() {
  std::set<std::string> names;
  const std::string out = Output("ip netns list");
  size_t at = 0;
  while (at < out.size()) {
    const size_t end = out.find('\n', at);
    const std::string line = out.substr(at, end - at);
    if (!line.empty()) names.insert(line.substr(0, line.find(' ')));
    if (end == std::string::npos) break;
    at = end + 1;
  }
  return names;
}

// A three-host test rig whose namespaces start with `adcs-<tag>-`, with the rig file's
// `discovery` line and its `security` line ("" for none: the default).
inline std::string WriteThreeHostRig(const std::string& dir, const std::string& name,
                                     const std::string& tag, int subnet,
                                     const std::string& discovery, const std::string& security) {
  const std::string net = "10.77." + std::to_string(subnet) + ".";
  const std::string path = dir + "/" + name + ".yaml";
  std::ofstream(path) << "name: " << name << "\n"
                      << "network: {subnet: " << net << "0/24}\n"
                      << "hosts:\n"
                      << "  sim:    {address: " << net << "11, namespace: adcs-" << tag << "-sim}\n"
                      << "  flight: {address: " << net << "12, namespace: adcs-" << tag << "-flight}\n"
                      << "  ground: {address: " << net << "13, namespace: adcs-" << tag << "-ground}\n"
                      << discovery
                      << "place: {plant_sim: sim, controller: flight, monitor: ground}\n"
                      << security;
  return path;
}

// The same with one discovery server. Plain (security: off): a Discovery Server rig cannot be
// secure with Fast DDS 2.9.1, and says so.
inline std::string WriteRig(const std::string& dir, const std::string& name,
                            const std::string& tag, int subnet) {
  return WriteThreeHostRig(dir, name, tag, subnet,
                           "discovery: {servers: [{host: ground, port: 11811}]}\n",
                           "security: off\n");
}

inline std::vector<std::string> Hil(std::vector<std::string> args, const std::string& out) {
  std::vector<std::string> argv{SourcePath("deploy/hil"), "run", "--out", out, "--build-dir",
                                ADCS_BIN_DIR};
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

// Waits until `path` holds `text` (a log line); false after `timeout`.
inline bool WaitFor(const std::string& path, const std::string& text, seconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    try {
      if (ReadFile(path).find(text) != std::string::npos) return true;
    } catch (const std::runtime_error&) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

inline nlohmann::json Json(const std::string& path) { return nlohmann::json::parse(ReadFile(path)); }

// deploy/run.sh's default job (the paper's 200 s, 100 Hz, PD^β-SMC modified; duration_s > 0:
// that long instead) through adcs_sim and through the rig in lockstep with `rig_args` (--rig
// FILE, ...): expects the same trajectory bytes and the same metrics. Returns the rig's run
// folder, "" when a run failed.
inline std::string ExpectLockstepEqualsAdcsSim(const std::string& dir,
                                               const std::vector<std::string>& rig_args,
                                               double duration_s = 0.0) {
  const std::string scenario = SourcePath("deploy/scenarios/nominal.yaml");
  const std::string preset = SourcePath("deploy/controllers/pd_beta_smc_modified.yaml");
  std::vector<std::string> duration;
  if (duration_s > 0.0) duration = {"--duration", std::to_string(duration_s)};
  std::vector<std::string> sim_argv{BinPath("adcs_sim"), "--scenario", scenario, "--controller",
                                    preset, "--rate-hz", "100", "--csv", dir + "/offline.csv",
                                    "--csv-every", "0.01", "--metrics",
                                    dir + "/offline_metrics.json"};
  sim_argv.insert(sim_argv.end(), duration.begin(), duration.end());
  ChildProcess sim(sim_argv, dir + "/adcs_sim.log");
  const auto sim_rc = sim.Wait(seconds(120));
  EXPECT_EQ(sim_rc, 0) << sim.Log();
  std::vector<std::string> args{"--scenario", scenario, "--controller", preset, "--clock",
                                "lockstep", "--rate-hz", "100", "--csv-every", "0.01"};
  args.insert(args.end(), duration.begin(), duration.end());
  args.insert(args.end(), rig_args.begin(), rig_args.end());
  ChildProcess hil(Hil(args, dir), dir + "/hil.log");
  const auto hil_rc = hil.Wait(seconds(280));
  EXPECT_EQ(hil_rc, 0) << hil.Log();
  const std::string run = RunFolderOf(hil.Log());
  if (sim_rc != 0 || hil_rc != 0 || run.empty()) return "";
  EXPECT_TRUE(ReadFile(run + "/trajectory.csv") == ReadFile(dir + "/offline.csv"))
      << "diff " << run << "/trajectory.csv " << dir << "/offline.csv";
  EXPECT_EQ(ComparableMetrics(run + "/metrics.json"),
            ComparableMetrics(dir + "/offline_metrics.json"));
  return run;
}

}  // namespace adcs::rigtest
