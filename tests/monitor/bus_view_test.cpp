// The wheel bus state as the monitor reads it from the wheel telemetry (BusView).
#include "adcs/monitor/bus_view.h"

#include <gtest/gtest.h>

namespace adcs::monitor {
namespace {

SampleEvent WithBus(BusStateCode state, std::uint64_t error_frames, std::uint64_t bus_off) {
  SampleEvent e;
  e.bus_state = static_cast<std::uint32_t>(state);
  e.bus_error_frames = error_frames;
  e.bus_off_episodes = bus_off;
  return e;
}

TEST(BusViewTest, FollowsTheStateAndKeepsTheNewestTotals) {
  // GIVEN active, then bus-off (one episode), then active again
  BusView v;
  v.Observe(WithBus(BusStateCode::kErrorActive, 0, 0));
  v.Observe(WithBus(BusStateCode::kBusOff, 1, 1));
  v.Observe(WithBus(BusStateCode::kBusOff, 1, 1));
  v.Observe(WithBus(BusStateCode::kErrorActive, 2, 1));
  // THEN the state is active, two changes, samples per state, the newest totals
  EXPECT_TRUE(v.seen());
  EXPECT_STREQ(BusStateLabel(v.state()), "error_active");
  EXPECT_EQ(v.changes(), 2U);
  EXPECT_EQ(v.samples_in(BusStateCode::kBusOff), 2U);
  EXPECT_EQ(v.samples_in(BusStateCode::kErrorActive), 2U);
  EXPECT_EQ(v.last().bus_error_frames, 2U);
  EXPECT_EQ(v.last().bus_off_episodes, 1U);
}

TEST(BusViewTest, ModelWheelsHaveNoBusAndBadStatesAreCounted) {
  // GIVEN samples from plant_sim (state none) and one with a state outside the table
  BusView v;
  v.Observe(WithBus(BusStateCode::kNone, 0, 0));
  SampleEvent bad;
  bad.bus_state = 42;
  v.Observe(bad);
  // THEN no bus was seen, the none samples are counted, the bad one too, and labels say so
  EXPECT_FALSE(v.seen());
  EXPECT_EQ(v.samples_in(BusStateCode::kNone), 1U);
  EXPECT_EQ(v.invalid(), 1U);
  EXPECT_STREQ(BusStateLabel(42), "invalid");
  EXPECT_STREQ(BusStateLabel(v.state()), "none");
}

}  // namespace
}  // namespace adcs::monitor
