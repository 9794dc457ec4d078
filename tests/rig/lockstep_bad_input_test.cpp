// Bad sensor sets injected at a real controller process in lockstep by a real Fast DDS
// participant: each is rejected, counted by reason and never answered; the next valid set is.
#include <gtest/gtest.h>
#include <signal.h>

#include <nlohmann/json.hpp>

#include <condition_variable>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>

#include "adcs/dds/endpoints.h"
#include "adcs/dds/qos_file.h"
#include "adcs/idl/topics.h"
#include "adcs/rt/clock.h"
#include "child_process.h"

namespace adcs::rigtest {
namespace {

using std::chrono::milliseconds;

// A valid set is answered within milliseconds on a quiet loopback; the wait returns on the
// answer, so its bound is generous for a loaded machine. A rejected set must stay unanswered for
// kSilenceWait (reliable QoS: nothing is lost, so silence means rejection). A late answer could
// only make that check pass wrongly, and the exact counters below (reliable, so exact) would
// then fail: an answered bad set adds a command.
constexpr milliseconds kAnswerWait{10000};
constexpr milliseconds kSilenceWait{500};

// The plant's side of lockstep: writes sensor sets, waits for the command answering each.
class LockstepPeer {
 public:
  explicit LockstepPeer(std::uint32_t domain) {
    dds::LoadQosFile(SourcePath("deploy/qos/adcs_qos.xml"));
    participant_ = std::make_unique<dds::Participant>(
        dds::ParticipantOptions{domain, adcs::idl::qos::kUdpLoopback, "lockstep_peer"});
    writer_ = std::make_unique<dds::Writer<adcs::msg::SensorSetPubSubType>>(
        *participant_, idl::kSensorSetTopic, adcs::idl::qos::kLockstepWriter);
    reader_ = std::make_unique<dds::Reader<adcs::msg::WheelTorqueCommandPubSubType>>(
        *participant_, idl::kWheelTorqueCommandTopic, adcs::idl::qos::kLockstepReader,
        [this](const adcs::msg::WheelTorqueCommand& c, const dds::fdds::SampleInfo&, std::int64_t) {
          const std::lock_guard<std::mutex> lock(mutex_);
          last_ = c;
          arrived_.notify_all();
        });
  }
  ~LockstepPeer() {
    reader_.reset();
    writer_.reset();
    participant_.reset();
  }

  bool WaitForController() {
    const auto end = std::chrono::steady_clock::now() + milliseconds(20000);
    while (writer_->matched() == 0 || reader_->matched() == 0) {
      if (std::chrono::steady_clock::now() > end) return false;
      std::this_thread::sleep_for(milliseconds(10));
    }
    return true;
  }

  /// Table 1's initial attitude and rate: the law answers with clearly non-zero torque.
  static adcs::msg::SensorSet ValidSet(std::uint64_t seq) {
    adcs::msg::SensorSet s;
    s.satellite_id(1);
    s.stamp().seq(seq);
    s.stamp().mono_ns(rt::NowNs());
    s.q_IB({0.5, 0.5, 0.5, 0.5});
    s.w_IB_B({0.02, -0.07, 0.05});
    return s;
  }

  /// Writes `set`; the command answering its seq, or nothing within `wait`.
  std::optional<adcs::msg::WheelTorqueCommand> Send(adcs::msg::SensorSet set, milliseconds wait) {
    std::unique_lock<std::mutex> lock(mutex_);
    last_.reset();
    lock.unlock();
    writer_->Write(set);
    lock.lock();
    const std::uint64_t seq = set.stamp().seq();
    arrived_.wait_for(lock, wait, [&] { return last_ && last_->answers().seq() == seq; });
    if (last_ && last_->answers().seq() == seq) return last_;
    return std::nullopt;
  }

 private:
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<adcs::msg::SensorSetPubSubType>> writer_;
  std::unique_ptr<dds::Reader<adcs::msg::WheelTorqueCommandPubSubType>> reader_;
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::optional<adcs::msg::WheelTorqueCommand> last_;
};

bool CarriesTorque(const adcs::msg::WheelTorqueCommand& c) {
  const auto& t = c.wheel_torque_cmd_nm();
  return !c.safe_mode() && (t[0] != 0.0 || t[1] != 0.0 || t[2] != 0.0);
}

TEST(LockstepBadInputTest, BadSensorSetsAreCountedAndNeverAnswered) {
  // GIVEN a controller in lockstep that answered a valid set
  const std::string dir = FreshDir("lockstep_bad_input");
  ChildProcess controller({BinPath("controller"), "--domain", "116", "--clock", "lockstep",
                           "--controller", SourcePath("deploy/controllers/pd_smc.yaml"),
                           "--scenario", SourcePath("deploy/scenarios/nominal.yaml"), "--stats",
                           dir + "/stats.json", "--discovery-timeout", "20"},
                          dir + "/controller.log");
  LockstepPeer plant(116);
  ASSERT_TRUE(plant.WaitForController()) << controller.Log();
  const auto first = plant.Send(LockstepPeer::ValidSet(1), kAnswerWait);
  ASSERT_TRUE(first.has_value()) << controller.Log();
  EXPECT_TRUE(CarriesTorque(*first));

  // WHEN sets with a NaN wheel momentum, another satellite's id, a non-unit quaternion and a
  // repeated seq arrive
  auto nan_momentum = LockstepPeer::ValidSet(2);
  nan_momentum.h_w_B()[1] = std::numeric_limits<double>::quiet_NaN();
  auto other_satellite = LockstepPeer::ValidSet(2);
  other_satellite.satellite_id(2);
  auto non_unit = LockstepPeer::ValidSet(2);
  non_unit.q_IB({0.0, 0.0, 0.0, 1.5});
  // THEN none of them is answered,
  EXPECT_FALSE(plant.Send(nan_momentum, kSilenceWait).has_value());
  EXPECT_FALSE(plant.Send(other_satellite, kSilenceWait).has_value());
  EXPECT_FALSE(plant.Send(non_unit, kSilenceWait).has_value());
  EXPECT_FALSE(plant.Send(LockstepPeer::ValidSet(1), kSilenceWait).has_value());
  // the next valid set is,
  const auto resumed = plant.Send(LockstepPeer::ValidSet(2), kAnswerWait);
  ASSERT_TRUE(resumed.has_value()) << controller.Log();
  EXPECT_TRUE(CarriesTorque(*resumed));

  // and each rejection is counted by reason and logged.
  controller.Signal(SIGTERM);
  ASSERT_EQ(controller.Wait(milliseconds(10000)), 0) << controller.Log();
  const auto stats = nlohmann::json::parse(ReadFile(dir + "/stats.json"));
  const auto& rejected = stats["rejected"]["sensor_set"];
  EXPECT_EQ(rejected["NaN/Inf value"].get<std::uint64_t>(), 1U) << stats.dump(2);
  EXPECT_EQ(rejected["wrong satellite id"].get<std::uint64_t>(), 1U) << stats.dump(2);
  EXPECT_EQ(rejected["quaternion far from unit norm"].get<std::uint64_t>(), 1U) << stats.dump(2);
  EXPECT_EQ(rejected["stale or repeated sequence number"].get<std::uint64_t>(), 1U) << stats.dump(2);
  EXPECT_EQ(stats["commands"].get<std::uint64_t>(), 2U) << stats.dump(2);
  EXPECT_NE(controller.Log().find("rejected"), std::string::npos) << controller.Log();
}

}  // namespace
}  // namespace adcs::rigtest
