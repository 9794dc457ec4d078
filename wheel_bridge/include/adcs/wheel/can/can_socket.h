#pragma once
/// @file
/// RAII owner of one CAN_RAW socket bound to one interface (vcan0, can0, ...). The descriptor
/// is opened and configured in the constructor (which throws CanError naming the failed
/// operation) and closed in a noexcept destructor. Writes never block: a frame the kernel
/// cannot queue (ENOBUFS/EAGAIN) is dropped and counted, so the caller's next cycle sends a
/// fresh frame instead of a stale one.

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "adcs/wheel/can/can_io.h"

namespace adcs::wheel {

/// How to open the socket.
struct CanSocketOptions {
  std::string interface{"vcan0"};
  /// Frames received; empty = all data frames.
  std::vector<can_filter> filters{};
  /// Error classes received as error frames (CAN_ERR_MASK = all, 0 = none).
  can_err_mask_t error_mask{CAN_ERR_MASK};
  /// Kernel receive timestamps (SO_TIMESTAMPNS).
  bool timestamps{true};
  /// SO_SNDBUF [bytes]; 0 keeps the kernel default.
  int send_buffer_bytes{0};
  /// Receive queue [bytes] (SetReceiveBuffer); 0 keeps the kernel default.
  int receive_buffer_bytes{0};
};

/// Counters of one socket since it was opened.
struct CanSocketCounters {
  std::uint64_t sent{0};
  std::uint64_t tx_queue_full{0};  ///< ENOBUFS/EAGAIN: frame dropped.
  std::uint64_t tx_down{0};        ///< Interface down: frame dropped.
  std::uint64_t tx_errors{0};      ///< Other write errors: frame dropped.
  std::uint64_t received{0};       ///< Data frames.
  std::uint64_t error_frames{0};
  std::uint64_t rx_down{0};        ///< ENETDOWN reported on read.
  std::uint64_t rx_errors{0};
};

class CanSocket {
 public:
  /// Opens, binds and configures. Throws CanError naming the operation and interface.
  explicit CanSocket(const CanSocketOptions& options);
  ~CanSocket() noexcept;
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;
  CanSocket(CanSocket&& other) noexcept;
  CanSocket& operator=(CanSocket&&) = delete;

  /// Non-blocking send; counts the result.
  SendStatus Send(const can_frame& frame) noexcept;
  /// Non-blocking receive; counts the result.
  ReceiveStatus Receive(ReceivedFrame& out) noexcept;
  /// Waits up to `timeout` for a frame, then receives it. kEmpty on timeout.
  ReceiveStatus ReceiveFor(ReceivedFrame& out, std::chrono::nanoseconds timeout) noexcept;
  /// Waits for the next data frame (skipping error frames) for up to `timeout` in total.
  /// Throws CanTimeout when none arrives, CanError when the socket fails. Tools and tests.
  ReceivedFrame ReceiveDataOrThrow(std::chrono::nanoseconds timeout);

  const CanSocketCounters& counters() const noexcept { return counters_; }
  /// Frames the kernel dropped so far for a full receive queue (ReceiveQueueDrops: a system
  /// call, not for the loop).
  std::uint64_t receive_queue_drops() const noexcept;
  const std::string& interface() const noexcept { return interface_; }
  int fd() const noexcept { return fd_; }

 private:
  std::string interface_;
  int fd_{-1};
  CanSocketCounters counters_{};
};

}  // namespace adcs::wheel
