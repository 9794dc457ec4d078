// Bad samples injected at a real controller process by a real Fast DDS participant: each is
// rejected, counted and never turned into torque; valid data afterwards resumes control.
#include <gtest/gtest.h>
#include <signal.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

#include "adcs/rt/clock.h"
#include "child_process.h"
#include "fake_plant.h"

namespace adcs::rigtest {
namespace {

using std::chrono::milliseconds;

// Inputs older than the reader's 50 ms deadline put the controller in safe mode; after this
// long into a bad phase every command must be zero (margin for the 2-core VM's stalls).
constexpr std::int64_t kSafeWithin_ns = 300'000'000;
// Best effort on loopback may lose a sample now and then: at least this share must be counted.
constexpr double kMinCountedShare = 0.8;

struct BadPhaseResult {
  std::vector<SeenCommand> commands;   // during the bad phase
  std::int64_t bad_start_ns{0};
  std::uint64_t first_bad_seq{0};
  std::uint64_t sent{0};
  std::vector<SeenCommand> recovered;  // during the valid phase after it
  nlohmann::json stats;
  std::string log;
};

// GIVEN a controller closing the loop on valid data, WHEN `edit` makes 1 s of samples bad,
// THEN (checked by the caller) ... ; finally valid data again for 1 s.
BadPhaseResult RunBadPhase(std::uint32_t domain, const std::string& name,
                           const std::function<void(SensorSet&)>& edit, std::uint64_t bad_first_seq) {
  const std::string dir = FreshDir(name);
  ChildProcess controller({BinPath("controller"), "--domain", std::to_string(domain),
                           "--priority", "0", "--controller",
                           SourcePath("deploy/controllers/pd_smc.yaml"), "--scenario",
                           SourcePath("deploy/scenarios/nominal.yaml"), "--stats",
                           dir + "/stats.json", "--discovery-timeout", "20"},
                          dir + "/controller.log");
  FakePlant plant(domain);
  EXPECT_TRUE(plant.WaitForController(milliseconds(20000))) << controller.Log();
  // Valid data until the controller commands torque: at least 1 s, at most 20 s (its readers
  // match one topic after another; under a sanitizer or a loaded machine that can take seconds).
  std::uint64_t seq = plant.Stream(1, milliseconds(1000), {});
  const auto controlling = [&plant] {
    const auto seen = plant.Commands();
    return std::any_of(seen.begin(), seen.end(),
                       [](const SeenCommand& c) { return !IsZero(c) && !c.safe_mode; });
  };
  for (int i = 0; i < 95 && !controlling(); ++i) seq = plant.Stream(seq, milliseconds(200), {});
  const auto good = plant.Commands();
  EXPECT_TRUE(std::any_of(good.begin(), good.end(),
                          [](const SeenCommand& c) { return !IsZero(c) && !c.safe_mode; }))
      << "valid data must produce torque before the bad phase\n" << controller.Log();

  BadPhaseResult r;
  plant.ClearCommands();
  r.bad_start_ns = rt::NowNs();
  r.first_bad_seq = bad_first_seq == 0 ? seq : bad_first_seq;
  const std::uint64_t after = plant.Stream(r.first_bad_seq, milliseconds(1000), edit);
  r.sent = after - r.first_bad_seq;
  r.commands = plant.Commands();

  plant.ClearCommands();
  plant.Stream(std::max(seq, after) + 1'000'000, milliseconds(1000), {});
  r.recovered = plant.Commands();
  controller.Signal(SIGTERM);
  EXPECT_EQ(controller.Wait(milliseconds(10000)), 0) << controller.Log();
  r.stats = nlohmann::json::parse(ReadFile(dir + "/stats.json"));
  r.log = controller.Log();
  return r;
}

void ExpectFailSafe(const BadPhaseResult& r, const std::string& topic, const std::string& reason) {
  // THEN no command answers a bad attitude sample,
  for (const auto& c : r.commands) {
    if (c.rx_mono_ns - r.bad_start_ns > kSafeWithin_ns) {
      // and once the last valid data is older than the deadline, torque is zero (safe mode).
      EXPECT_TRUE(IsZero(c)) << "command " << c.seq << " carries torque during bad input";
      EXPECT_TRUE(c.safe_mode);
    }
  }
  // the rejections are counted by reason and logged,
  const auto counted = r.stats["rejected"][topic][reason].get<std::uint64_t>();
  EXPECT_GE(static_cast<double>(counted), kMinCountedShare * static_cast<double>(r.sent - 1))
      << r.stats.dump(2);
  EXPECT_NE(r.log.find("rejected"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("SAFE MODE"), std::string::npos) << r.log;
  // and fresh valid data afterwards resumes control.
  EXPECT_TRUE(std::any_of(r.recovered.begin(), r.recovered.end(),
                          [](const SeenCommand& c) { return !IsZero(c) && !c.safe_mode; }));
}

void ExpectNoAnswerToBadSeqs(const BadPhaseResult& r) {
  for (const auto& c : r.commands) {
    if (!IsZero(c)) {
      EXPECT_LT(c.answers_seq, r.first_bad_seq) << "torque computed from a bad sample";
    }
  }
}

TEST(BadInputTest, NanAttitudeIsRejectedCountedAndNeverTorque) {
  const auto r = RunBadPhase(100, "nan_attitude", [](SensorSet& s) {
    s.attitude.q_IB()[0] = std::numeric_limits<double>::quiet_NaN();
  }, 0);
  ExpectNoAnswerToBadSeqs(r);
  ExpectFailSafe(r, "attitude", "NaN/Inf value");
}

TEST(BadInputTest, InfBodyRateIsRejectedCountedAndNeverTorque) {
  const auto r = RunBadPhase(101, "inf_rate", [](SensorSet& s) {
    s.rate.w_IB_B()[1] = std::numeric_limits<double>::infinity();
  }, 0);
  ExpectFailSafe(r, "body_rate", "NaN/Inf value");
}

TEST(BadInputTest, NonUnitQuaternionIsRejectedCountedAndNeverTorque) {
  const auto r = RunBadPhase(102, "non_unit_q", [](SensorSet& s) {
    s.attitude.q_IB({0.0, 0.0, 0.0, 1.5});
  }, 0);
  ExpectNoAnswerToBadSeqs(r);
  ExpectFailSafe(r, "attitude", "quaternion far from unit norm");
}

TEST(BadInputTest, StaleSequenceNumbersAreRejectedCountedAndNeverTorque) {
  // Old sequence numbers (1..40) come back, all below the last accepted one (a replay).
  const auto r = RunBadPhase(103, "stale_seq", [](SensorSet& s) {
    const std::uint64_t old = s.attitude.stamp().seq() % 40 + 1;
    for (auto* st : {&s.attitude.stamp(), &s.rate.stamp(), &s.wheels.stamp()}) st->seq(old);
  }, 0);
  for (const auto& c : r.commands) {
    if (!IsZero(c)) {
      EXPECT_GT(c.answers_seq, 50U) << "torque from a replayed sample";
    }
  }
  ExpectFailSafe(r, "attitude", "stale or repeated sequence number");
}

TEST(BadInputTest, RepeatedSequenceNumberIsRejectedCountedAndNeverTorque) {
  // Every sample of the phase repeats one sequence number; only its first copy is new.
  const auto r = RunBadPhase(104, "repeated_seq", [](SensorSet& s) {
    for (auto* st : {&s.attitude.stamp(), &s.rate.stamp(), &s.wheels.stamp()}) st->seq(500'000);
  }, 0);
  ExpectFailSafe(r, "wheel_telemetry", "stale or repeated sequence number");
}

TEST(BadInputTest, OtherSatelliteIsRejectedCountedAndNeverTorque) {
  const auto r = RunBadPhase(105, "other_satellite", [](SensorSet& s) {
    s.attitude.satellite_id(2);
    s.rate.satellite_id(2);
    s.wheels.satellite_id(2);
  }, 0);
  ExpectNoAnswerToBadSeqs(r);
  ExpectFailSafe(r, "attitude", "wrong satellite id");
  EXPECT_GT(r.stats["rejected"]["body_rate"]["wrong satellite id"].get<std::uint64_t>(), 0U);
}

TEST(BadInputTest, ASilentRateStreamIsADeadlineMissAndZeroTorque) {
  // GIVEN valid attitude and wheel telemetry, WHEN the body rate stops for 1 s (20 deadlines of
  // 50 ms), nothing is bad: no sample is rejected, only the deadline is missed
  const auto r = RunBadPhase(117, "silent_rate", [](SensorSet& s) { s.publish_rate = false; }, 0);
  // THEN the controller fails safe on the deadline miss alone
  for (const auto& c : r.commands) {
    if (c.rx_mono_ns - r.bad_start_ns > kSafeWithin_ns) {
      EXPECT_TRUE(IsZero(c)) << "command " << c.seq << " carries torque without a rate sample";
      EXPECT_TRUE(c.safe_mode);
    }
  }
  EXPECT_GE(r.stats["deadline_misses"].get<std::uint64_t>(), 1U) << r.stats.dump(2);
  for (const auto& [reason, count] : r.stats["rejected"]["body_rate"].items()) {
    EXPECT_EQ(count.get<std::uint64_t>(), 0U) << reason;
  }
  EXPECT_NE(r.log.find("SAFE MODE"), std::string::npos) << r.log;
  // and resumes when the rate comes back.
  EXPECT_TRUE(std::any_of(r.recovered.begin(), r.recovered.end(),
                          [](const SeenCommand& c) { return !IsZero(c) && !c.safe_mode; }));
}

}  // namespace
}  // namespace adcs::rigtest
