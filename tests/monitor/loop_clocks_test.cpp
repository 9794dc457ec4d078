// LoopClocks and ClockPlan: the round trip, the controller's dwell and the clock offset from the
// plant's command receipts, against receipts built from known clocks and known leg delays.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>

#include "adcs/monitor/clock_plan.h"
#include "adcs/monitor/loop_clocks.h"

namespace adcs::monitor {
namespace {

// One round trip: sensor instant t1 (plant clock), legs up/down and dwell [ns]; the
// controller's clock reads the plant's + offset_ns.
ReceiptEvent Receipt(std::uint64_t seq, std::int64_t t1, std::int64_t up, std::int64_t dwell,
                     std::int64_t down, std::int64_t offset_ns) {
  ReceiptEvent r;
  r.satellite_id = 1;
  r.sensor_seq = seq;
  r.sensor_mono_ns = t1;
  r.sensor_rx_mono_ns = t1 + up + offset_ns;
  r.command_mono_ns = t1 + up + dwell + offset_ns;
  r.receipt_mono_ns = t1 + up + dwell + down;
  r.sensor_real_ns = r.sensor_mono_ns + 1'000'000'000'000;
  r.command_real_ns = r.command_mono_ns + 1'000'000'000'000 - offset_ns;  // synchronised
  r.receipt_real_ns = r.receipt_mono_ns + 1'000'000'000'000;
  return r;
}

TEST(LoopClocksTest, OffsetLiesWithinItsUncertaintyWhichIsHalfTheFastestLegs) {
  constexpr std::int64_t kOffset = 3'123'456'789;
  LoopClocks clocks(ClockBasis::kEstimated);
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::int64_t> leg(80'000, 2'000'000);  // 80 us .. 2 ms
  std::int64_t fastest_up = INT64_MAX, fastest_down = INT64_MAX;
  for (std::uint64_t k = 1; k <= 500; ++k) {
    const std::int64_t up = leg(rng), down = leg(rng);
    fastest_up = std::min(fastest_up, up);
    fastest_down = std::min(fastest_down, down);
    clocks.Observe(Receipt(k, static_cast<std::int64_t>(k) * 10'000'000, up, 400'000, down, kOffset));
    ASSERT_LE(std::llabs(clocks.offset_ns() - kOffset), clocks.offset_uncertainty_ns()) << k;
  }
  EXPECT_EQ(clocks.receipts(), 500u);
  EXPECT_EQ(clocks.offset_restarts(), 0u);
  // The interval is [θ − fastest down, θ + fastest up]: half its width, exactly.
  EXPECT_EQ(clocks.offset_uncertainty_ns(), (fastest_up + fastest_down) / 2);
  // Round trip and dwell each on one clock: the offset is not in them.
  EXPECT_EQ(clocks.controller_dwell().min(), 400'000);
  EXPECT_EQ(clocks.controller_dwell().max(), 400'000);
  EXPECT_GE(clocks.round_trip().min(), 400'000 + 2 * 80'000);
  EXPECT_LE(clocks.round_trip().max(), 400'000 + 2 * 2'000'000);
  EXPECT_EQ(clocks.network().count(), 500u);
  // Legs corrected by the estimate, after the settling receipts: within the uncertainty.
  EXPECT_EQ(clocks.plant_to_controller().count(), 500u - LoopClocks::kSettleReceipts + 1);
  EXPECT_GE(clocks.plant_to_controller().min(), 80'000 - clocks.offset_uncertainty_ns());
}

// Corrected by the interval's middle, a leg is never below the uncertainty (the fastest legs
// of each way set the interval's ends): here every up leg is 100 us and every down leg 5 ms,
// so each corrected up leg reads the uncertainty, 2.55 ms, and no figure is made up before
// the estimate has settled.
TEST(LoopClocksTest, CorrectedLegsAreNeverBelowTheUncertaintyAndWaitForTheEstimate) {
  LoopClocks clocks(ClockBasis::kEstimated);
  for (std::uint64_t k = 1; k < LoopClocks::kSettleReceipts; ++k) {
    clocks.Observe(Receipt(k, static_cast<std::int64_t>(k) * 10'000'000, 100'000, 300'000,
                           5'000'000, 777));
  }
  EXPECT_EQ(clocks.plant_to_controller().count(), 0u);
  EXPECT_FALSE(clocks.OneWayComparable(clocks.plant_to_controller()));
  for (std::uint64_t k = LoopClocks::kSettleReceipts; k <= 100; ++k) {
    clocks.Observe(Receipt(k, static_cast<std::int64_t>(k) * 10'000'000, 100'000, 300'000,
                           5'000'000, 777));
  }
  EXPECT_EQ(clocks.offset_uncertainty_ns(), 2'550'000);
  EXPECT_EQ(clocks.plant_to_controller().min(), 2'550'000);
  EXPECT_EQ(clocks.plant_to_controller().max(), 2'550'000);
  EXPECT_EQ(clocks.controller_to_plant().min(), 2'550'000);
  EXPECT_TRUE(clocks.OneWayComparable(clocks.plant_to_controller()));
}

TEST(LoopClocksTest, OnOneHostOrSynchronisedTheLegsAreExact) {
  LoopClocks one_host(ClockBasis::kSameHost), synced(ClockBasis::kSynchronised);
  for (std::uint64_t k = 1; k <= 10; ++k) {
    const auto t1 = static_cast<std::int64_t>(k) * 10'000'000;
    one_host.Observe(Receipt(k, t1, 150'000, 300'000, 250'000, 0));
    synced.Observe(Receipt(k, t1, 150'000, 300'000, 250'000, 5'000'000'000));
  }
  for (const LoopClocks* c : {&one_host, &synced}) {
    EXPECT_EQ(c->plant_to_controller().min(), 150'000);
    EXPECT_EQ(c->plant_to_controller().max(), 150'000);
    EXPECT_EQ(c->controller_to_plant().max(), 250'000);
    EXPECT_TRUE(c->OneWayComparable(c->plant_to_controller()));
  }
}

TEST(LoopClocksTest, AStepOfTheClockRestartsTheEstimateAndIsCounted) {
  LoopClocks clocks(ClockBasis::kEstimated);
  for (std::uint64_t k = 1; k <= 50; ++k) {
    clocks.Observe(Receipt(k, static_cast<std::int64_t>(k) * 10'000'000, 200'000, 300'000, 200'000,
                           k <= 25 ? 0 : 40'000'000));  // the controller's clock steps 40 ms
  }
  EXPECT_EQ(clocks.offset_restarts(), 1u);
  EXPECT_LE(std::llabs(clocks.offset_ns() - 40'000'000), clocks.offset_uncertainty_ns());
}

TEST(LoopClocksTest, ReceiptsWithoutTheFourInstantsAreCountedNotUsed) {
  LoopClocks clocks(ClockBasis::kSameHost);
  ReceiptEvent none = Receipt(1, 10'000'000, 1, 1, 1, 0);
  none.sensor_seq = 0;
  ReceiptEvent no_arrival = Receipt(2, 20'000'000, 1, 1, 1, 0);
  no_arrival.sensor_rx_mono_ns = 0;
  clocks.Observe(none);
  clocks.Observe(no_arrival);
  EXPECT_EQ(clocks.incomplete(), 2u);
  EXPECT_EQ(clocks.receipts(), 0u);
  EXPECT_EQ(clocks.round_trip().count(), 0u);
}

TEST(ClockPlanTest, StampsCompareOnOneHostOrAcrossSynchronisedHosts) {
  ClockPlan plan;
  EXPECT_EQ(plan.Between("plant_sim", "controller"), ClockBasis::kSameHost);  // all on one host
  plan.host_of = {{"plant_sim", "sim"}, {"controller", "flight"}, {"monitor", "ground"}};
  EXPECT_EQ(plan.Between("plant_sim", "controller"), ClockBasis::kNone);
  EXPECT_EQ(plan.Between("wheel_bridge", "monitor"), ClockBasis::kSameHost);  // unnamed: monitor's
  plan.synchronised = true;
  EXPECT_EQ(plan.Between("plant_sim", "controller"), ClockBasis::kSynchronised);
  EXPECT_EQ(LoopClocks(ClockBasis::kNone).basis(), ClockBasis::kEstimated);
}

}  // namespace
}  // namespace adcs::monitor
