// DDS Security across hosts (issue #14; deploy/security/README.md, "Across hosts"): a rig of
// namespaced hosts with static peers, each process with its role's identity from the run's
// PKI. Every process runs inside the namespaces the launcher (or this test, for the strangers)
// starts there; their addresses (10.77.8x.y) exist only inside them. DDS domains 51 and 52.
// Needs root (CI runs as root): never skipped.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "child_process.h"
#include "netns_helpers.h"

namespace adcs::rigtest {
namespace {

// A three-host rig with static peers (no server) whose namespaces start with `adcs-<tag>-`;
// `security` is the rig file's line for it ("" for none: the default).
std::string WriteStaticRig(const std::string& dir, const std::string& name, const std::string& tag,
                           int subnet, const std::string& security) {
  return WriteThreeHostRig(dir, name, tag, subnet, "discovery: {mode: static}\n", security);
}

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

// The run's QoS file plus a participant profile `adcs_rig_stranger`: the monitor's (UDPv4 on the
// ground station's address, every rig process an initial peer) on discovery port 7899, which no
// rig process has among its peers: the stranger announces itself to them, as static peers
// allow any participant that knows their addresses to do.
std::string WriteStrangerQos(const std::string& run_qos, const std::string& out) {
  const std::string text = ReadFile(run_qos);
  const std::string open = "<participant profile_name=\"adcs_rig_monitor\">";
  const auto at = text.find(open);
  const auto end = text.find("</participant>", at);
  if (at == std::string::npos || end == std::string::npos) return "";
  std::string profile = text.substr(at, end + std::string("</participant>").size() - at);
  profile.replace(0, open.size(), "<participant profile_name=\"adcs_rig_stranger\">");
  // the first port of the block is its own discovery port (metatrafficUnicastLocatorList)
  profile = std::regex_replace(profile, std::regex("<port>78[0-9][0-9]</port>"), "<port>7899</port>",
                               std::regex_constants::format_first_only);
  std::string qos = text;
  qos.insert(qos.rfind("  </profiles>"), "    " + profile + "\n");
  std::ofstream(out) << qos;
  return out;
}

struct StrangerCounts {
  long plant_used = 0, plant_rejected = 0, controller_sent = 0, controller_rejected = 0;
  long stranger_monitor_attitude = -1;
};

// A 10 s realtime run of `rig` (with `extra` options) on domain 52 beside two strangers on the
// ground station without the rig's identity: pattern_publisher, which writes satellite 1's
// torque commands at 500 Hz and sensor samples (the monitor's profile: its discovery port and
// peers) with ownership strength 1000, above the rig's 10 (exclusive ownership is arbitration,
// not protection: a stranger picks its strength), and a plain monitor (adcs_rig_stranger) that reads every topic for 6 s.
StrangerCounts RunBesideStrangers(const std::string& dir, const std::string& rig,
                                  const std::string& ground, std::vector<std::string> extra) {
  StrangerCounts counts;
  const std::string out = dir + "/runs";
  std::vector<std::string> args{"--rig", rig, "--clock", "realtime", "--duration", "10",
                                "--domain", "52", "--priority", "0", "--plant-priority", "0"};
  args.insert(args.end(), extra.begin(), extra.end());
  ChildProcess hil(Hil(args, out), dir + "/hil.log");
  const std::string run = OnlyRunIn(out);
  // the strangers start once the plant's loop runs: the network is up, the peers exist
  EXPECT_FALSE(run.empty()) << hil.Log();
  if (run.empty()) return counts;
  EXPECT_TRUE(WaitFor(run + "/plant_sim.log", "plant_sim: loop thread", seconds(60))) << hil.Log();
  const std::string qos = WriteStrangerQos(run + "/config/qos.xml", dir + "/stranger_qos.xml");
  EXPECT_FALSE(qos.empty());
  ChildProcess publisher({"/usr/sbin/ip", "netns", "exec", ground, BinPath("pattern_publisher"),
                          "--qos", qos, "--transport", "adcs_rig_monitor", "--domain", "52", "--satellite", "1",
                          "--rate-hz", "500", "--seconds", "60", "--with-commands",
                          "--ownership-strength", "1000"},
                         dir + "/stranger_publisher.log");
  ChildProcess monitor({"/usr/sbin/ip", "netns", "exec", ground, BinPath("monitor"), "--qos", qos,
                        "--transport", "adcs_rig_stranger", "--domain", "52", "--clock",
                        "realtime", "--duration", "6", "--out", dir + "/stranger_monitor",
                        "--quiet"},
                       dir + "/stranger_monitor.log");
  EXPECT_EQ(monitor.Wait(seconds(60)), 0) << monitor.Log();
  EXPECT_EQ(hil.Wait(seconds(120)), 0) << hil.Log();
  publisher.Signal(SIGTERM);
  publisher.Wait(seconds(10));
  const auto plant = Json(run + "/plant_stats.json");
  const auto controller = Json(run + "/controller_stats.json");
  counts.plant_used = plant["commands_used"].get<long>();
  counts.plant_rejected = plant["rejected_commands"].get<long>();
  counts.controller_sent = controller["commands"].get<long>();
  for (const auto& by_reason : controller["rejected"]) {  // topic → reason → count
    for (const auto& n : by_reason) counts.controller_rejected += n.get<long>();
  }
  counts.stranger_monitor_attitude =
      Json(dir + "/stranger_monitor/monitor_summary.json")["topics"]["attitude"]["received"]
          .get<long>();
  return counts;
}


// A stranger on a rig host, without the rig's identity: with the rig plain (security: off), its
// commands reach the plant (the plant uses more than the controller sent) and its monitor reads
// the plant's attitude, so the strangers do reach the rig; with --secure on the same rig file,
// the plant uses no command the controller did not send and rejects none, the controller
// rejects no sample, and the stranger's monitor receives no attitude sample.
TEST(SecureRigTest, StrangerOnARigHostGetsNothingInOrOut) {
  const std::string dir = FreshDir("netns_secure_stranger");
  const std::string rig = WriteStaticRig(dir, "t_secs", "sec-s", 81, "security: off\n");
  std::filesystem::create_directories(dir + "/plain");
  std::filesystem::create_directories(dir + "/secure");
  const auto plain = RunBesideStrangers(dir + "/plain", rig, "adcs-sec-s-ground", {});
  EXPECT_GT(plain.plant_used, plain.controller_sent)
      << "without security the stranger's commands did not reach the plant";
  EXPECT_GT(plain.stranger_monitor_attitude, 0)
      << "the plain rig's attitude did not reach the stranger";
  const auto secure = RunBesideStrangers(dir + "/secure", rig, "adcs-sec-s-ground", {"--secure"});
  EXPECT_GT(secure.controller_sent, 0) << "the secure rig did not close its loop";
  EXPECT_GT(secure.plant_used, 0) << "the secure rig did not close its loop";
  EXPECT_LE(secure.plant_used, secure.controller_sent) << "a stranger's command reached the plant";
  EXPECT_EQ(secure.plant_rejected, 0) << "someone else's commands got in";
  EXPECT_EQ(secure.controller_rejected, 0) << "someone else's samples got in";
  EXPECT_EQ(secure.stranger_monitor_attitude, 0) << "the stranger read the secure rig's attitude";
  for (const auto& n : Namespaces()) EXPECT_NE(n.rfind("adcs-sec-s-", 0), 0u) << n;
}

// A Discovery Server rig cannot be secure in Fast DDS 2.9.1 (deploy/security/README.md, "Across
// hosts"): `security: on` in its file and --secure are refused before anything is made (exit 1,
// the file and the reason named); without the key it runs plain, with a warning that says why.
TEST(SecureRigTest, DiscoveryServerRigsAreRefusedWithSecurity) {
  const std::string dir = FreshDir("netns_secure_ds");
  const std::string rig = WriteRig(dir, "t_secd", "sec-d", 82);
  const std::string text = ReadFile(rig);
  const std::string on = dir + "/on.yaml";
  std::ofstream(on) << std::regex_replace(text, std::regex("security: off"), "security: on");
  ChildProcess in_file(Hil({"--rig", on, "--clock", "lockstep", "--duration", "1"}, dir + "/a"),
                       dir + "/on.log");
  EXPECT_EQ(in_file.Wait(seconds(30)), 1) << in_file.Log();
  EXPECT_NE(in_file.Log().find("rig file '" + on + "': security: on with discovery mode server: "
                               "Fast DDS 2.9.1's Discovery Server cannot authenticate"),
            std::string::npos)
      << in_file.Log();
  ChildProcess forced(Hil({"--rig", rig, "--secure", "--clock", "lockstep", "--duration", "1"},
                          dir + "/b"),
                      dir + "/secure.log");
  EXPECT_EQ(forced.Wait(seconds(30)), 1) << forced.Log();
  EXPECT_NE(forced.Log().find("--secure with rig file '" + rig + "': its discovery mode is server"),
            std::string::npos)
      << forced.Log();
  // without the key: a rig across hosts through a server runs plain, and says so
  const std::string unset = dir + "/unset.yaml";
  std::ofstream(unset) << std::regex_replace(text, std::regex("security: off\n"), "");
  ChildProcess plain(Hil({"--rig", unset, "--clock", "lockstep", "--duration", "1", "--domain",
                          "51"},
                         dir + "/c"),
                     dir + "/unset.log");
  EXPECT_EQ(plain.Wait(seconds(120)), 0) << plain.Log();
  EXPECT_NE(plain.Log().find("security off: default across hosts, but off: Fast DDS 2.9.1's "
                             "Discovery Server cannot authenticate"),
            std::string::npos)
      << plain.Log();
  const std::string run = RunFolderOf(plain.Log());
  if (!run.empty()) {
    EXPECT_FALSE(Json(run + "/manifest.json")["security"]["on"].get<bool>());
  }
  for (const auto& n : Namespaces()) EXPECT_NE(n.rfind("adcs-sec-d-", 0), 0u) << n;
}

// `deploy/hil units` of a secure rig of real machines (static peers, no namespaces): each host's
// folder gets the CA certificate, the governance and its own roles' files, and no other key (not
// the CA's, not another role's); its units name that folder. Without --security-dir: refused.
TEST(SecureRigTest, UnitsOfEachHostGetOnlyTheirOwnRolesFiles) {
  const std::string dir = FreshDir("netns_secure_units");
  const std::string rig = dir + "/lab_static.yaml";
  std::ofstream(rig) << "name: lab_sec\n"
                     << "hosts:\n"
                     << "  sim:    {address: 192.168.50.11, interface: enp3s0}\n"
                     << "  flight: {address: 192.168.50.12}\n"
                     << "  ground: {address: 192.168.50.13}\n"
                     << "discovery: {mode: static}\n"
                     << "place: {plant_sim: sim, controller: flight, monitor: ground}\n";
  ChildProcess pki({SourcePath("deploy/security/make-pki.sh"), dir + "/pki"}, dir + "/pki.log");
  ASSERT_EQ(pki.Wait(seconds(60)), 0) << pki.Log();
  const std::vector<std::pair<std::string, std::string>> hosts{
      {"sim", "plant_sim"}, {"flight", "controller"}, {"ground", "monitor"}};
  for (const auto& [host, role] : hosts) {
    SCOPED_TRACE(host);
    const std::string out = dir + "/" + host;
    ChildProcess units({SourcePath("deploy/hil"), "units", "--rig", rig, "--host", host, "--out",
                        out, "--build-dir", ADCS_BIN_DIR, "--security-dir", dir + "/pki"},
                       out + ".log");
    ASSERT_EQ(units.Wait(seconds(60)), 0) << units.Log();
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::recursive_directory_iterator(out + "/security")) {
      if (e.is_regular_file()) {
        files.push_back(std::filesystem::relative(e.path(), out + "/security").string());
      }
    }
    std::sort(files.begin(), files.end());
    std::vector<std::string> expected{"ca/cert.pem", "governance.p7s", role + "/cert.pem",
                                      role + "/key.pem", role + "/permissions.p7s"};
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(files, expected);
    struct stat key {};
    ASSERT_EQ(stat((out + "/security/" + role + "/key.pem").c_str(), &key), 0);
    EXPECT_EQ(key.st_mode & 0777, 0600u);
    const std::string unit = ReadFile(out + "/adcs-lab-sec-" +
                                      std::regex_replace(role, std::regex("_"), "-") + ".service");
    EXPECT_NE(unit.find("--security-dir " + out + "/security"), std::string::npos) << unit;
  }
  ChildProcess refused({SourcePath("deploy/hil"), "units", "--rig", rig, "--host", "sim", "--out",
                        dir + "/nopki", "--build-dir", ADCS_BIN_DIR},
                       dir + "/nopki.log");
  EXPECT_EQ(refused.Wait(seconds(30)), 1) << refused.Log();
  EXPECT_NE(refused.Log().find("units: rig file '" + rig + "' has security on"), std::string::npos)
      << refused.Log();
  EXPECT_FALSE(std::filesystem::exists(dir + "/nopki")) << "refused, yet it wrote a folder";
}

}  // namespace
}  // namespace adcs::rigtest
