// The wheel chain across hosts (issue #13): the wheel host of a namespaced rig is a user-mode
// Linux guest (`hosts.wheels.guest: uml`), since this machine's kernel has no vcan. Its eth0 is
// a TAP device in the wheel host's namespace, bridged to that namespace's link into the rig's
// switch; wheel_bridge and wheel_emulator run in the guest on its vcan0, and plant_sim, the
// controller and the discovery server in their own namespaces. Needs root (CI runs as root):
// never skipped. Rig t_wheels, subnet 10.77.72.0/24, namespaces adcs-tw2-*.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "netns_helpers.h"

namespace adcs::rigtest {
namespace {

// The processes whose command line mentions `text` (the guest's job folder: user-mode Linux
// and its helper processes name it in uml_dir= or their arguments).
std::vector<std::string> ProcessesMentioning(const std::string& text) {
  std::vector<std::string> found;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string pid = e.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(e.path() / "cmdline");
    std::string cmdline((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (cmdline.find(text) != std::string::npos) found.push_back(pid);
  }
  return found;
}

constexpr const char* kNamespacePrefix = "adcs-tw2-";
// 10 s at 100 Hz: 1000 lockstep steps, each answered by the wheels in the guest.
constexpr int kDurationS = 10;
constexpr int kRateHz = 100;
constexpr long kSteps = long{kDurationS} * kRateHz;

// The four hosts: the wheel host a user-mode Linux guest running the wheel chain. The refusal
// test writes its own namespace prefix, so that ctest -j may run it beside the run's test.
std::string WriteWheelRig(const std::string& dir, const std::string& ns = kNamespacePrefix) {
  const std::string net = "10.77.72.";
  const std::string path = dir + "/t_wheels.yaml";
  std::ofstream(path) << "name: t_wheels\n"
                      << "network: {subnet: " << net << "0/24}\n"
                      << "hosts:\n"
                      << "  sim:    {address: " << net << "11, namespace: " << ns << "sim}\n"
                      << "  flight: {address: " << net << "12, namespace: " << ns << "flight}\n"
                      << "  ground: {address: " << net << "13, namespace: " << ns << "ground}\n"
                      << "  wheels: {address: " << net << "14, namespace: " << ns
                      << "wheels, guest: uml}\n"
                      << "discovery: {servers: [{host: ground, port: 11811}]}\n"
                      << "place: {plant_sim: sim, controller: flight, monitor: ground,\n"
                      << "        wheel_bridge: wheels, wheel_emulator: wheels}\n";
  return path;
}

// The options both runs share: the wheel chain in lockstep, every control step in the CSV.
// --discovery-timeout 60: inside user-mode Linux on a loaded machine each process takes
// seconds to start and discover (as in the vcan wheel-chain test); not a figure under test.
// --answer-timeout 60 likewise: how long one lockstep step may take before the plant gives up.
std::vector<std::string> ChainRun(const std::string& out) {
  return {SourcePath("deploy/hil"), "run", "--out", out, "--build-dir", ADCS_BIN_DIR,
          "--wheels", "emulator", "--clock", "lockstep", "--rate-hz", std::to_string(kRateHz),
          "--duration", std::to_string(kDurationS), "--controller",
          SourcePath("deploy/controllers/pd_smc_modified.yaml"), "--csv-every", "0.01",
          "--discovery-timeout", "60", "--answer-timeout", "60"};
}

// In lockstep across four hosts, the wheel host a user-mode Linux guest linked to the rig's
// switch: the run is the same run as on one host (the whole chain inside one guest, through
// deploy/vcan/with-vcan.sh), and every step's command crossed the wheel host's link.
TEST(WheelHostTest, LockstepWithTheWheelsInAGuestEqualsTheChainOnOneHost) {
  const std::string dir = FreshDir("netns_wheel_host");
  const std::string rig = WriteWheelRig(dir);
  // GIVEN the chain on one host: plant_sim, controller, wheel_bridge and wheel_emulator in one
  // user-mode Linux guest (this kernel has no vcan), the reference; it runs beside the rig,
  // in its own guest and network stack
  std::vector<std::string> one_host = ChainRun(dir + "/one_host");
  one_host.insert(one_host.begin(), SourcePath("deploy/vcan/with-vcan.sh"));
  one_host.insert(one_host.end(), {"--priority", "0", "--plant-priority", "0"});
  ChildProcess reference(one_host, dir + "/one_host.log");
  // WHEN the same run goes across the rig's four hosts, the wheels in the rig's guest
  std::vector<std::string> across = ChainRun(dir + "/rig");
  across.insert(across.end(), {"--rig", rig, "--monitor"});
  ChildProcess hil(across, dir + "/rig.log");
  // (bounds for a hung run only: on this 2-core machine the rig takes about 45 s, the one-host
  // chain 3 to 4 minutes, more under load)
  const auto hil_rc = hil.Wait(seconds(600));
  const auto reference_rc = reference.Wait(seconds(800));
  ASSERT_EQ(hil_rc, 0) << hil.Log();
  ASSERT_EQ(reference_rc, 0) << reference.Log();
  const std::string run = RunFolderOf(hil.Log());
  const std::string ref = RunFolderOf(reference.Log());
  ASSERT_FALSE(run.empty()) << hil.Log();
  ASSERT_FALSE(ref.empty()) << reference.Log();

  // THEN the trajectory is the one-host chain's, byte for byte, and so is every metric
  EXPECT_TRUE(ReadFile(run + "/trajectory.csv") == ReadFile(ref + "/trajectory.csv"))
      << "diff " << run << "/trajectory.csv " << ref << "/trajectory.csv";
  EXPECT_EQ(ComparableMetrics(run + "/metrics.json"), ComparableMetrics(ref + "/metrics.json"));
  // and every step used the wheels' answer to its own command, from the bus
  const auto plant = Json(run + "/plant_stats.json");
  EXPECT_EQ(plant["wheel_source"], "bus") << plant.dump(2);
  EXPECT_EQ(plant["control_steps"].get<long>(), kSteps) << plant.dump(2);
  EXPECT_EQ(plant["measured_wheels"]["samples_used"].get<long>(), kSteps) << plant.dump(2);
  const auto bridge = Json(run + "/bridge_stats.json");
  EXPECT_EQ(bridge["lockstep"]["unanswered"].get<long>(), 0) << bridge["lockstep"].dump();
  EXPECT_GE(bridge["lockstep"]["answered"].get<long>(), kSteps) << bridge["lockstep"].dump();
  EXPECT_GE(bridge["bus"]["tx_sent"].get<long>(), 3 * kSteps) << bridge["bus"].dump();

  // and the commands reached the guest over the wheel host's link (the veth into the switch,
  // bridged to the guest's TAP): at least a datagram per step in, and one telemetry sample
  // per step out
  const auto network = Json(run + "/network.json");
  EXPECT_GE(network["wheels"]["rx_packets"].get<long>(), kSteps) << network.dump(2);
  EXPECT_GE(network["wheels"]["tx_packets"].get<long>(), kSteps) << network.dump(2);
  EXPECT_GE(network["flight"]["tx_packets"].get<long>(), kSteps) << network.dump(2);

  // and the wheel chain ran in the guest, started in the wheel host's namespace; the others in
  // theirs
  const auto manifest = Json(run + "/manifest.json");
  EXPECT_EQ(manifest["wheel_host"]["guest"], "uml") << manifest.dump(2);
  EXPECT_EQ(manifest["wheel_host"]["address"], "10.77.72.14/24") << manifest.dump(2);
  const std::string guest = manifest["commands"]["wheel_host"];
  EXPECT_EQ(guest.rfind(std::string("ip netns exec ") + kNamespacePrefix + "wheels ", 0), 0u)
      << guest;
  for (const auto& [process, host] :
       {std::pair{"plant_sim", "sim "}, {"controller", "flight "}, {"monitor", "ground "}}) {
    const std::string command = manifest["commands"][process];
    EXPECT_EQ(command.rfind(std::string("ip netns exec ") + kNamespacePrefix + host, 0), 0u)
        << process << ": " << command;
  }
  const std::string bridge_command = manifest["commands"]["wheel_bridge"];
  EXPECT_NE(bridge_command.find("--transport adcs_rig_wheel_bridge"), std::string::npos)
      << bridge_command;
  const std::string guest_log = ReadFile(run + "/wheel_host.log");
  EXPECT_NE(guest_log.find("wheel-host: eth0 10.77.72.14/24"), std::string::npos) << guest_log;
  EXPECT_NE(guest_log.find("booting user-mode Linux in namespace adcs-tw2-wheels"),
            std::string::npos)
      << guest_log;

  // and nothing is left: no namespace of the rig, no process of its guest
  for (const auto& n : Namespaces()) EXPECT_NE(n.rfind(kNamespacePrefix, 0), 0u) << n;
  EXPECT_EQ(ProcessesMentioning(run + "/wheel_host"), std::vector<std::string>{});
}

// A guest host the rig cannot have, and a wheel chain the rig cannot place: exit 1 (usage),
// the file and the key named, before anything is created.
TEST(WheelHostTest, BadGuestRigFilesAreRefusedNamingTheFileAndKey) {
  const std::string dir = FreshDir("netns_wheel_host_bad");
  const std::string prefix = "adcs-tw3-";
  const std::string text = ReadFile(WriteWheelRig(dir, prefix));
  struct Bad {
    std::string from, to, key;
  };
  const std::vector<Bad> bad{
      {"guest: uml", "guest: kvm", "hosts.wheels.guest"},
      {"monitor: ground", "monitor: wheels", "place.monitor"},
      {"wheel_emulator: wheels", "wheel_emulator: sim", "place.wheel_emulator"},
      {"{host: ground, port", "{host: wheels, port", "discovery.servers[0].host"},
      {"wheels, guest: uml}", "wheels}", "place.wheel_bridge"},
  };
  for (size_t i = 0; i < bad.size(); ++i) {
    SCOPED_TRACE(bad[i].key);
    std::string t = text;
    const auto at = t.find(bad[i].from);
    ASSERT_NE(at, std::string::npos) << bad[i].from;
    t.replace(at, bad[i].from.size(), bad[i].to);
    const std::string path = dir + "/bad" + std::to_string(i) + ".yaml";
    std::ofstream(path) << t;
    ChildProcess hil({SourcePath("deploy/hil"), "run", "--rig", path, "--wheels", "emulator",
                      "--clock", "lockstep", "--duration", "1", "--build-dir", ADCS_BIN_DIR,
                      "--out", dir},
                     dir + "/bad" + std::to_string(i) + ".log");
    EXPECT_EQ(hil.Wait(seconds(30)), 1) << hil.Log();
    EXPECT_NE(hil.Log().find("rig file '" + path + "': " + bad[i].key + ":"), std::string::npos)
        << hil.Log();
  }
  // and the wheel chain on a rig with no guest host is refused by name
  ChildProcess none({SourcePath("deploy/hil"), "run", "--rig",
                     SourcePath("deploy/rigs/three_hosts.yaml"), "--wheels", "emulator",
                     "--clock", "lockstep", "--duration", "1", "--build-dir", ADCS_BIN_DIR,
                     "--out", dir},
                    dir + "/none.log");
  EXPECT_EQ(none.Wait(seconds(30)), 1) << none.Log();
  EXPECT_NE(none.Log().find("has no guest host (hosts.NAME.guest: uml)"), std::string::npos)
      << none.Log();
  for (const auto& n : Namespaces()) EXPECT_NE(n.rfind(prefix, 0), 0u) << n;
}

}  // namespace
}  // namespace adcs::rigtest
