// The link emulator (common/linkemu, deploy/rigs/README.md "Network faults"): delay, jitter,
// duplication and reordering on a rig host's link, in user space, as this kernel has no
// sch_netem. Its delay line alone, the program's refusals, and the rig through it: lockstep
// still adcs_sim's bytes, and a realtime loop whose round trip carries the delay. Every
// emulator here runs in a namespace of the test's own (adcs-tq-, adcs-tw-, adcs-ta-).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "adcs/linkemu/delay_line.h"
#include "adcs/linkemu/frame_checksum.h"
#include "child_process.h"
#include "netns_helpers.h"

namespace adcs::rigtest {
namespace {

using linkemu::DelayLine;
using linkemu::Impairment;

constexpr std::int64_t kMs_ns = 1'000'000;

std::vector<std::uint8_t> Frame(std::uint8_t tag) { return std::vector<std::uint8_t>(60, tag); }

// GIVEN a delay of 2 ms ± 1 ms, WHEN frames arrive 0.1 ms apart, THEN each leaves between 1 and
// 3 ms after it arrived, or at once when reordered; and jitter alone sends some out of order.
TEST(DelayLineTest, EachFrameLeavesWithinDelayPlusMinusJitterOrAtOnce) {
  DelayLine line({2 * kMs_ns, 1 * kMs_ns, 0.0, 0.1}, 4096, 7);
  std::vector<std::int64_t> arrival_ns;
  for (int i = 0; i < 1000; ++i) {
    arrival_ns.push_back(i * kMs_ns / 10);
    const auto f = Frame(0);
    std::vector<std::uint8_t> tagged = f;
    tagged[0] = static_cast<std::uint8_t>(i & 0xFF);
    tagged[1] = static_cast<std::uint8_t>(i >> 8);
    line.Admit(tagged, arrival_ns.back());
  }
  int at_once = 0;
  for (std::int64_t now_ns = 0; line.held() > 0; now_ns += 1000) {
    for (auto f = line.Due(now_ns); !f.empty(); f = line.Due(now_ns)) {
      const int i = f[0] | (f[1] << 8);
      const std::int64_t waited_ns = now_ns - arrival_ns[i];
      if (waited_ns < 1000) {
        ++at_once;
      } else {
        EXPECT_GE(waited_ns, 1 * kMs_ns - 1000) << i;  // released on the first 1 µs tick after
        EXPECT_LE(waited_ns, 3 * kMs_ns + 1000) << i;
      }
      line.Pop(true);
    }
  }
  const auto& c = line.counters();
  EXPECT_EQ(c.forwarded, 1000u);
  EXPECT_EQ(c.reordered, static_cast<std::uint64_t>(at_once));
  EXPECT_EQ(c.delayed + c.reordered, 1000u);
  EXPECT_GT(c.reordered, 50u);  // about 100 of 1000
  EXPECT_GT(c.out_of_order, 0u);
}

// The same seed and the same frames give the same duplicates; another seed other ones.
TEST(DelayLineTest, TheSeedDecidesWhichFramesAreDuplicated) {
  const auto duplicated = [](std::uint64_t seed) {
    DelayLine line({1 * kMs_ns, 0, 0.2, 0.0}, 4096, seed);
    std::vector<int> copies;
    for (int i = 0; i < 500; ++i) {
      const std::uint64_t before = line.counters().duplicated;
      line.Admit(Frame(1), i * kMs_ns);
      copies.push_back(static_cast<int>(line.counters().duplicated - before));
    }
    return copies;
  };
  EXPECT_EQ(duplicated(3), duplicated(3));
  EXPECT_NE(duplicated(3), duplicated(4));
  int twice = 0;
  for (const int c : duplicated(3)) twice += c;
  EXPECT_GT(twice, 50);  // about 100 of 500
}

// A full pool drops and counts; a frame longer than a slot is dropped and counted; and the
// books balance: received + duplicated = forwarded + drops + held at exit.
TEST(DelayLineTest, FullQueueAndOversizeFramesAreCountedAndTheBooksBalance) {
  DelayLine line({5 * kMs_ns, 0, 1.0, 0.0}, 16, 1);
  for (int i = 0; i < 10; ++i) line.Admit(Frame(2), 0);  // 20 copies for 16 slots
  line.Admit(std::vector<std::uint8_t>(DelayLine::kSlotBytes + 1, 0), 0);
  for (int i = 0; i < 3; ++i) {
    ASSERT_FALSE(line.Due(5 * kMs_ns).empty());
    line.Pop(true);
  }
  line.Pop(false);
  line.CountHeldAtExit();
  const auto& c = line.counters();
  EXPECT_EQ(c.received, 11u);
  EXPECT_EQ(c.duplicated, 10u);
  EXPECT_EQ(c.dropped_queue_full, 4u);
  EXPECT_EQ(c.dropped_oversize, 1u);
  EXPECT_EQ(c.forwarded, 3u);
  EXPECT_EQ(c.send_failed, 1u);
  EXPECT_EQ(c.queued_at_exit, 12u);
  EXPECT_EQ(c.max_queued, 16u);
  EXPECT_EQ(c.received + c.duplicated, c.forwarded + c.dropped_queue_full + c.dropped_oversize +
                                           c.send_failed + c.queued_at_exit);
}

// A UDP/IPv4 frame whose checksum was left to the hardware gets the right one: the one's-
// complement sum over the pseudo-header and the datagram, checksum included, is 0xFFFF.
TEST(FrameChecksumTest, FillsTheUdpChecksumOfAnIpv4Frame) {
  std::vector<std::uint8_t> f(14 + 20 + 8 + 11, 0);
  f[12] = 0x08;                                     // IPv4
  f[14] = 0x45;                                     // version 4, 20-byte header
  f[16] = 0;
  f[17] = 20 + 8 + 11;                              // total length
  f[23] = 17;                                       // UDP
  const std::array<std::uint8_t, 8> addresses{10, 77, 68, 11, 10, 77, 68, 12};
  std::copy(addresses.begin(), addresses.end(), f.begin() + 26);
  f[34] = 0x1C; f[35] = 0xE9; f[36] = 0x1C; f[37] = 0xEA;  // ports 7401 → 7402
  f[39] = 8 + 11;                                           // UDP length
  f[40] = 0xAB; f[41] = 0xCD;                               // a partial sum, as offload leaves
  for (int i = 0; i < 11; ++i) f[42 + i] = static_cast<std::uint8_t>('a' + i);  // odd length
  ASSERT_TRUE(linkemu::FillTransportChecksum(f));
  std::uint32_t sum = 17 + 19;
  for (size_t i = 26; i < 34; i += 2) sum += (f[i] << 8) | f[i + 1];
  for (size_t i = 34; i < f.size(); i += 2) sum += (f[i] << 8) | (i + 1 < f.size() ? f[i + 1] : 0);
  while (sum >> 16) sum = (sum & 0xFFFF) + (sum >> 16);
  EXPECT_EQ(sum, 0xFFFFu);
  // an ARP frame is not touched
  std::vector<std::uint8_t> arp(60, 0);
  arp[12] = 0x08;
  arp[13] = 0x06;
  EXPECT_FALSE(linkemu::FillTransportChecksum(arp));
}

// The program refuses a bad command line, running outside a rig's namespace, and interfaces
// that are missing or not veths: exit 1 and one line naming what is wrong.
TEST(LinkEmulatorTest, BadArgumentsAndMissingInterfacesAreRefused) {
  const std::string dir = FreshDir("netns_linkemu_args");
  const std::string ns = "adcs-ta-emu";
  std::system(("ip netns del " + ns + " 2>/dev/null").c_str());
  ASSERT_EQ(std::system(("ip netns add " + ns).c_str()), 0);
  ASSERT_EQ(std::system(("ip -n " + ns + " link add va type veth peer name vb").c_str()), 0);
  const std::string emulator = BinPath("adcs_link_emulator");
  struct Case {
    std::vector<std::string> argv;
    std::string message;
  };
  const std::vector<std::string> in_ns{"/usr/sbin/ip", "netns", "exec", ns, emulator};
  const auto inside = [&](std::vector<std::string> args) {
    std::vector<std::string> argv = in_ns;
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  };
  const std::vector<Case> cases{
      {{emulator}, "--port-a is required"},
      {{emulator, "--port-a", "va", "--port-b", "vb", "--dup-pct", "150"}, "--dup-pct: Value 150"},
      {{emulator, "--port-a", "va", "--port-b", "vb", "--delay-us", "1000", "--jitter-us", "2000"},
       "--jitter-us 2000 is larger than --delay-us 1000"},
      {{emulator, "--port-a", "va", "--port-b", "vb", "--reorder-pct", "5"},
       "--reorder-pct needs --delay-us"},
      {{emulator, "--port-a", "va", "--port-b", "va"}, "name the same interface"},
      // in the test's own (root) namespace: never
      {{emulator, "--port-a", "va", "--port-b", "vb"},
       "refusing to run outside a rig's network namespace"},
      {inside({"--port-a", "nope0", "--port-b", "vb"}),
       "--port-a: no interface 'nope0' in this network namespace"},
      {inside({"--port-a", "va", "--port-b", "lo"}), "--port-b: 'lo' is not a veth"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(i);
    ChildProcess emu(cases[i].argv, dir + "/case" + std::to_string(i) + ".log");
    EXPECT_EQ(emu.Wait(seconds(10)), 1) << emu.Log();
    EXPECT_NE(emu.Log().find(cases[i].message), std::string::npos) << emu.Log();
  }
  std::system(("ip netns del " + ns).c_str());
}

// The emulator's books for one direction: what it read, plus the copies it made, is what it
// sent, dropped or still held when stopped; and it delayed, duplicated and reordered frames.
void ExpectEmulatorDidItsWork(const nlohmann::json& d) {
  const auto n = [&](const char* key) { return d[key].get<long>(); };
  const long drops = n("dropped_queue_full") + n("dropped_oversize") + n("send_failed");
  EXPECT_EQ(n("received") + n("duplicated"), n("forwarded") + drops + n("queued_at_exit"))
      << d.dump(2);
  EXPECT_GE(n("forwarded"), n("received") - drops - n("queued_at_exit")) << d.dump(2);
  EXPECT_GT(n("delayed"), 0) << d.dump(2);
}

// delay 2 ms ± 1 ms, 2 % duplicated, 25 % reordered on the flight computer's link, lockstep
// across three hosts through the discovery server: reliable lockstep QoS drops the duplicates
// and puts the frames back in order, so the run is still adcs_sim's, byte for byte.
TEST(LinkEmulatorTest, LockstepThroughDelayJitterDupReorderEqualsAdcsSim) {
  const std::string dir = FreshDir("netns_linkemu_lockstep");
  const std::string rig = WriteRig(dir, "t_emu", "tq", 68);
  const std::string run = ExpectLockstepEqualsAdcsSim(
      dir, {"--rig", rig, "--impair", "flight:delay=2ms,jitter=1ms,dup=2%,reorder=25%"}, 30.0);
  ASSERT_FALSE(run.empty());
  // The emulator ran in the switch namespace, between the flight computer's port and the bridge
  const auto manifest = Json(run + "/manifest.json");
  const std::string command = manifest["commands"]["link_emulator_flight"];
  EXPECT_EQ(command.rfind("ip netns exec adcs-t-emu-switch ", 0), 0u) << command;
  const auto network = Json(run + "/network.json");
  const auto flight = network["flight"];
  const auto from_host = flight["emulator"]["from_host"];
  const auto to_host = flight["emulator"]["to_host"];
  ExpectEmulatorDidItsWork(from_host);
  ExpectEmulatorDidItsWork(to_host);
  // 3 000 commands and 3 000 sensor sets at least crossed it each way: 60 copies and 750
  // frames sent at once expected each way at the least; none has a probability below 1e-26
  for (const auto& d : {from_host, to_host}) {
    EXPECT_GT(d["duplicated"].get<long>(), 0) << d.dump(2);
    EXPECT_GT(d["reordered"].get<long>(), 0) << d.dump(2);
  }
  // and its counts agree with the flight computer's own: every frame it read came from the
  // flight computer's interface (which sent some before the emulator started), every command
  // among them; every frame it sent towards the flight computer arrived there
  const auto controller = Json(run + "/controller_stats.json");
  EXPECT_LE(from_host["received"].get<long>(), flight["tx_packets"].get<long>()) << flight.dump(2);
  EXPECT_GE(from_host["received"].get<long>(), controller["commands"].get<long>())
      << flight.dump(2);
  EXPECT_GE(flight["rx_packets"].get<long>() + flight["rx_dropped"].get<long>(),
            to_host["forwarded"].get<long>())
      << flight.dump(2);
  EXPECT_GE(controller["commands"].get<long>(), 3000);
  for (const auto& n : Namespaces()) {
    EXPECT_NE(n.rfind("adcs-tq-", 0), 0u) << n;
    EXPECT_NE(n, "adcs-t-emu-switch");
  }
}

// delay 2 ms ± 1 ms on the flight computer's link, realtime at 100 Hz: the loop still closes,
// and its round trip on the plant's clock (sensor instant → the command answering it, back at
// the plant) is at least 2 ms at the median: the sample and the command each cross the link
// once, each delayed at least delay − jitter = 1 ms. (How long the controller holds a sample
// before its answer, which depends on its phase, comes on top.)
TEST(LinkEmulatorTest, RealtimeDelayShowsInTheLoopRoundTrip) {
  const std::string dir = FreshDir("netns_linkemu_realtime");
  const std::string rig = WriteRig(dir, "t_emrt", "tw", 69);
  ChildProcess hil(Hil({"--rig", rig, "--clock", "realtime", "--rate-hz", "100", "--duration",
                        "40", "--controller", SourcePath("deploy/controllers/pd_smc_modified.yaml"),
                        "--impair", "flight:delay=2ms,jitter=1ms"},
                       dir),
                   dir + "/hil.log");
  ASSERT_EQ(hil.Wait(seconds(120)), 0) << hil.Log();
  const std::string run = RunFolderOf(hil.Log());
  ASSERT_FALSE(run.empty()) << hil.Log();
  const auto plant = Json(run + "/plant_stats.json");
  constexpr double kMinRoundTrip_ns = 2.0 * 1e6;  // 2 × (delay − jitter)
  EXPECT_GE(plant["loop_round_trip_ns"]["p50"].get<double>(), kMinRoundTrip_ns) << plant.dump(2);
  // the commands were used (40 s at 100 Hz: 4 000 periods), and control converged: the clean
  // 40 s run ends at ~0.01 deg; 2 deg is the 2 % band of the 120 deg manoeuvre
  EXPECT_GE(plant["commands_used"].get<int>(), 3500) << plant.dump(2);
  const auto metrics = Json(run + "/metrics.json")["values"];
  EXPECT_LT(metrics["final_attitude_error_deg"].get<double>(), 2.0);
  const auto emulator = Json(run + "/network.json")["flight"]["emulator"];
  ExpectEmulatorDidItsWork(emulator["from_host"]);
  ExpectEmulatorDidItsWork(emulator["to_host"]);
  for (const auto& n : Namespaces()) EXPECT_NE(n.rfind("adcs-tw-", 0), 0u) << n;
}

}  // namespace
}  // namespace adcs::rigtest
