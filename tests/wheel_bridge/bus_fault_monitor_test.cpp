#include "adcs/wheel/core/bus_fault_monitor.h"

#include <gtest/gtest.h>
#include <linux/can/error.h>

namespace adcs::wheel {
namespace {

can_frame ErrorFrame(canid_t classes, std::uint8_t ctrl = 0) {
  can_frame f{};
  f.can_id = CAN_ERR_FLAG | classes;
  f.len = CAN_ERR_DLC;
  f.data[1] = ctrl;
  return f;
}

TEST(BusFaultMonitorTest, BusOffThenRestartRecovers) {
  // GIVEN an active bus WHEN a bus-off error frame arrives THEN state bus_off, counted once
  BusFaultMonitor m;
  m.OnErrorFrame(ErrorFrame(CAN_ERR_BUSOFF));
  m.OnErrorFrame(ErrorFrame(CAN_ERR_BUSOFF));
  EXPECT_EQ(m.state(), BusState::kBusOff);
  EXPECT_EQ(m.counters().bus_off, 1U);
  EXPECT_EQ(m.counters().error_frames, 2U);
  // WHEN the controller restarts THEN active again, one recovery
  m.OnErrorFrame(ErrorFrame(CAN_ERR_RESTARTED));
  EXPECT_EQ(m.state(), BusState::kActive);
  EXPECT_EQ(m.counters().recoveries, 1U);
  EXPECT_EQ(m.counters().restarts, 1U);
}

TEST(BusFaultMonitorTest, BusOffRecoversOnTraffic) {
  // GIVEN bus-off WHEN a valid data frame arrives THEN active and one recovery
  BusFaultMonitor m;
  m.OnErrorFrame(ErrorFrame(CAN_ERR_BUSOFF));
  m.OnSend(SendStatus::kSent);  // a write into a queue does not prove the bus is back
  EXPECT_EQ(m.state(), BusState::kBusOff);
  m.OnValidFrame();
  EXPECT_EQ(m.state(), BusState::kActive);
  EXPECT_EQ(m.counters().recoveries, 1U);
}

TEST(BusFaultMonitorTest, ErrorPassiveAndBackToActive) {
  // GIVEN controller error frames WHEN TX passive then active THEN the state follows
  BusFaultMonitor m;
  m.OnErrorFrame(ErrorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE));
  EXPECT_EQ(m.state(), BusState::kErrorPassive);
  m.OnErrorFrame(ErrorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE));
  EXPECT_EQ(m.state(), BusState::kActive);
  EXPECT_EQ(m.counters().error_passive, 1U);
  EXPECT_EQ(m.counters().recoveries, 0U);
}

TEST(BusFaultMonitorTest, WarningThenPassiveThenWarningThenActive) {
  // GIVEN an active bus WHEN the controller reports RX warning (error counter >= 96)
  BusFaultMonitor m;
  m.OnErrorFrame(ErrorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING));
  // THEN error warning, counted once
  EXPECT_EQ(m.state(), BusState::kErrorWarning);
  EXPECT_EQ(m.counters().error_warning, 1U);
  EXPECT_STREQ(ToString(m.state()), "error_warning");
  // WHEN TX passive THEN passive; WHEN the counters fall back to warning THEN warning again
  m.OnErrorFrame(ErrorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE | CAN_ERR_CRTL_RX_WARNING));
  EXPECT_EQ(m.state(), BusState::kErrorPassive);
  m.OnErrorFrame(ErrorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING));
  EXPECT_EQ(m.state(), BusState::kErrorWarning);
  EXPECT_EQ(m.counters().error_warning, 2U);
  EXPECT_EQ(m.counters().error_passive, 1U);
  // WHEN error active is reported THEN active; not a recovery (never bus-off or down)
  m.OnErrorFrame(ErrorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE));
  EXPECT_EQ(m.state(), BusState::kActive);
  EXPECT_EQ(m.counters().recoveries, 0U);
  EXPECT_EQ(m.counters().error_frames, 4U);
}

TEST(BusFaultMonitorTest, WarningDoesNotLeaveBusOff) {
  // GIVEN bus-off WHEN a warning error frame arrives THEN still bus-off (only a restart or
  // traffic ends it)
  BusFaultMonitor m;
  m.OnErrorFrame(ErrorFrame(CAN_ERR_BUSOFF));
  m.OnErrorFrame(ErrorFrame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING));
  EXPECT_EQ(m.state(), BusState::kBusOff);
  EXPECT_EQ(m.counters().error_warning, 0U);
}

TEST(BusFaultMonitorTest, InterfaceDownAndQueueFull) {
  // GIVEN writes WHEN the queue is full THEN counted, state unchanged; WHEN down THEN kDown;
  // WHEN a write succeeds again THEN recovered
  BusFaultMonitor m;
  m.OnSend(SendStatus::kQueueFull);
  EXPECT_EQ(m.state(), BusState::kActive);
  EXPECT_EQ(m.counters().tx_queue_full, 1U);
  m.OnSend(SendStatus::kDown);
  m.OnReceive(ReceiveStatus::kDown);
  EXPECT_EQ(m.state(), BusState::kDown);
  EXPECT_EQ(m.counters().down, 1U);
  EXPECT_EQ(m.counters().tx_down, 1U);
  m.OnSend(SendStatus::kError);
  EXPECT_EQ(m.counters().tx_failed, 1U);
  EXPECT_EQ(m.counters().dropped_on_write(), 3U);  // queue full + down + other
  m.OnSend(SendStatus::kSent);
  EXPECT_EQ(m.state(), BusState::kActive);
  EXPECT_EQ(m.counters().recoveries, 1U);
}

TEST(BusFaultMonitorTest, CountsBusErrors) {
  // GIVEN protocol and ACK error frames THEN each counts as a bus error, state stays active
  BusFaultMonitor m;
  m.OnErrorFrame(ErrorFrame(CAN_ERR_PROT | CAN_ERR_BUSERROR));
  m.OnErrorFrame(ErrorFrame(CAN_ERR_ACK));
  EXPECT_EQ(m.counters().bus_errors, 2U);
  EXPECT_EQ(m.state(), BusState::kActive);
}

}  // namespace
}  // namespace adcs::wheel
