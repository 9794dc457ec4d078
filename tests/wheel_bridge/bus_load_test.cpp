#include "adcs/wheel/protocol/bus_load.h"

#include <gtest/gtest.h>

namespace adcs::wheel {
namespace {

TEST(BusLoadTest, FrameBitsMatchCanSpecification) {
  // GIVEN classic standard frames THEN 8 bytes take 111 bits unstuffed and 135 at worst;
  // an empty frame 47 and 55
  EXPECT_EQ(ClassicFrameBits(8, false), 111);
  EXPECT_EQ(ClassicFrameBits(8, true), 135);
  EXPECT_EQ(ClassicFrameBits(0, false), 47);
  EXPECT_EQ(ClassicFrameBits(0, true), 55);
}

TEST(BusLoadTest, ThreeWheelsAtOneKilohertzOnOneMegabit) {
  // GIVEN 3 commands + 3 motion frames at 1 kHz, 3 health + 1 heartbeat at 10 Hz, 1 Mbit/s
  const BusLoad load = WheelBusLoad(1000.0, 1e6);
  // THEN 6040 frames/s, 67.0 % nominal and 81.5 % worst-case load
  EXPECT_DOUBLE_EQ(load.frames_per_s, 6040.0);
  EXPECT_DOUBLE_EQ(load.nominal_bits_per_s, 6040.0 * 111);
  EXPECT_NEAR(load.nominal_fraction, 0.670, 1e-3);
  EXPECT_NEAR(load.worst_fraction, 0.815, 1e-3);
}

}  // namespace
}  // namespace adcs::wheel
