#include "adcs/wheel/can/can_socket.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/can/error.h>

#include <chrono>
#include <cmath>

#include "adcs/rt/clock.h"
#include "adcs/wheel/can/can_error.h"
#include "adcs/wheel/protocol/codec.h"
#include "adcs/wheel/protocol/signal_table.h"
#include "vcan_peer.h"

namespace adcs::wheel {
namespace {

using std::chrono::milliseconds;
constexpr auto kWait = milliseconds(2000);
constexpr double kStampTol_s = 5.0;  // kernel stamp vs. CLOCK_REALTIME read after it

TEST(CanSocketTest, UnknownInterfaceNamesOperationAndInterface) {
  // GIVEN an interface that does not exist WHEN a socket is opened THEN the error names
  // if_nametoindex, the interface and strerror
  CanSocketOptions o{};
  o.interface = "nosuchcan7";
  try {
    CanSocket s(o);
    FAIL() << "opened a socket on a missing interface";
  } catch (const CanError& e) {
    EXPECT_STREQ(e.what(), "if_nametoindex(nosuchcan7): No such device");
  }
}

TEST(CanSocketTest, IsNonBlocking) {
  // GIVEN a socket on vcan0 THEN its descriptor is O_NONBLOCK (writes never block the loop)
  CanSocket s(CanSocketOptions{});
  EXPECT_NE(fcntl(s.fd(), F_GETFL) & O_NONBLOCK, 0);
  ReceivedFrame rx{};
  EXPECT_EQ(s.Receive(rx), ReceiveStatus::kEmpty);
}

TEST(CanSocketTest, ReceivesCansendFrameWithKernelTimestampThroughFilter) {
  // GIVEN a socket that only accepts wheel 1's motion id
  CanSocketOptions o{};
  o.filters = {can_filter{kWheelMotionMsg.base_id + 1, CAN_SFF_MASK}};
  CanSocket s(o);
  // WHEN cansend puts another id and then a motion frame of wheel 1 on the bus
  can_frame other{};
  other.can_id = 0x200;
  other.len = 1;
  ASSERT_EQ(test::CanSend(other), 0);
  const can_frame sent = EncodeWheelMotion(WheelMotion{1, 321.5, -0.125}, 17);
  ASSERT_EQ(test::CanSend(sent), 0);
  // THEN only the motion frame arrives, decodes to the sent values, with a kernel stamp
  const ReceivedFrame rx = s.ReceiveDataOrThrow(kWait);
  EXPECT_EQ(rx.frame.can_id, sent.can_id);
  const auto d = DecodeTelemetry(rx.frame);
  ASSERT_TRUE(d.ok()) << ToString(d.status);
  EXPECT_NEAR(std::get<WheelMotion>(d.value).speed_radps, 321.5, 1e-3);
  EXPECT_NEAR(std::get<WheelMotion>(d.value).torque_nm, -0.125, 1e-4);
  EXPECT_EQ(d.counter, 17);
  EXPECT_GT(rx.kernel_stamp_ns, 0);
  EXPECT_NEAR(static_cast<double>(rx.kernel_stamp_ns) * 1e-9,
              static_cast<double>(rt::RealNowNs()) * 1e-9, kStampTol_s);
  ReceivedFrame none{};
  EXPECT_EQ(s.Receive(none), ReceiveStatus::kEmpty);
}

TEST(CanSocketTest, ErrorFramesArriveOnlyWithErrorFilter) {
  // GIVEN one socket with all error classes and one with none
  CanSocket with(CanSocketOptions{});
  CanSocketOptions o{};
  o.error_mask = 0;
  CanSocket without(o);
  // WHEN a bus-off error frame (CAN_ERR_FLAG | CAN_ERR_BUSOFF) is put on vcan0
  ASSERT_EQ(test::Run({"cansend", test::kVcan, "20000040#0000000000000000"}), 0);
  // THEN the first reports it as an error frame, the second sees nothing
  ReceivedFrame rx{};
  EXPECT_EQ(with.ReceiveFor(rx, kWait), ReceiveStatus::kErrorFrame);
  EXPECT_NE(rx.frame.can_id & CAN_ERR_BUSOFF, 0U);
  EXPECT_EQ(without.ReceiveFor(rx, milliseconds(200)), ReceiveStatus::kEmpty);
  EXPECT_EQ(with.counters().error_frames, 1U);
}

TEST(CanSocketTest, ReceiveDataOrThrowTimesOutWithCanTimeout) {
  // GIVEN a quiet id filter WHEN waiting 50 ms THEN CanTimeout naming the interface
  CanSocketOptions o{};
  o.filters = {can_filter{0x7FE, CAN_SFF_MASK}};
  CanSocket s(o);
  try {
    s.ReceiveDataOrThrow(milliseconds(50));
    FAIL() << "no timeout";
  } catch (const CanTimeout& e) {
    EXPECT_STREQ(e.what(), "receive(vcan0): no frame within 50 ms");
  }
}

// Sends n frames of id 0x3A0 and returns how many the sender's socket sent.
std::uint64_t Flood(int n) {
  CanSocket tx(CanSocketOptions{});
  can_frame f{};
  f.can_id = 0x3A0;
  f.can_dlc = 8;
  for (int i = 0; i < n; ++i) {
    f.data[0] = static_cast<std::uint8_t>(i);
    while (tx.Send(f) == SendStatus::kQueueFull) {
    }
  }
  return tx.counters().sent;
}

// Reads every queued frame; returns how many.
std::uint64_t Drain(CanSocket& s) {
  ReceivedFrame rx{};
  std::uint64_t n = 0;
  while (s.ReceiveFor(rx, milliseconds(200)) == ReceiveStatus::kFrame) ++n;
  return n;
}

TEST(CanSocketTest, CountsTheFramesTheKernelDroppedForAFullReceiveQueue) {
  // GIVEN a receiver with a small receive queue that nobody reads WHEN 2000 frames are sent
  // THEN every frame is either read or counted as dropped by the kernel (SO_MEMINFO), and
  // some were dropped (a 4 KiB queue holds a few dozen frames)
  CanSocketOptions o{};
  o.filters = {can_filter{0x3A0, CAN_SFF_MASK}};
  o.receive_buffer_bytes = 2048;  // the kernel doubles it
  CanSocket small(o);
  const std::uint64_t sent = Flood(2000);
  ASSERT_EQ(sent, 2000U);
  const std::uint64_t read = Drain(small);
  EXPECT_GT(small.receive_queue_drops(), 0U);
  EXPECT_EQ(read + small.receive_queue_drops(), sent);
  EXPECT_EQ(small.counters().received, read);
}

TEST(CanSocketTest, ALargeReceiveQueueHoldsABurst) {
  // GIVEN a receiver with the recorder's 16 MiB queue WHEN 2000 frames are sent before it reads
  // THEN it reads all of them and the kernel dropped none
  CanSocketOptions o{};
  o.filters = {can_filter{0x3A0, CAN_SFF_MASK}};
  o.receive_buffer_bytes = 16 << 20;
  CanSocket large(o);
  const std::uint64_t sent = Flood(2000);
  EXPECT_EQ(Drain(large), sent);
  EXPECT_EQ(large.receive_queue_drops(), 0U);
}

}  // namespace
}  // namespace adcs::wheel
