#pragma once
/// @file
/// SocketCAN system calls as free functions (the CanSocket class only owns the descriptor).
/// Set-up functions throw CanError naming the operation and strerror(errno). The I/O
/// functions are noexcept, never block and return a status: they run in periodic loops.

#include <linux/can.h>
#include <linux/can/raw.h>

#include <chrono>
#include <cstdint>
#include <span>
#include <string>

namespace adcs::wheel {

/// A frame as received, with the kernel's receive time.
struct ReceivedFrame {
  can_frame frame{};
  /// Kernel receive timestamp (SO_TIMESTAMPNS, CLOCK_REALTIME) [ns]; 0 when the kernel gave
  /// none (timestamps disabled).
  std::int64_t kernel_stamp_ns{0};
};

/// Result of one non-blocking write.
enum class SendStatus : std::uint8_t {
  kSent,       ///< Queued to the interface.
  kQueueFull,  ///< ENOBUFS / EAGAIN: TX queue or socket buffer full; the frame is dropped.
  kDown,       ///< ENETDOWN / ENXIO / ENODEV: interface down or gone; the frame is dropped.
  kError,      ///< Any other errno; the frame is dropped.
};

/// Result of one non-blocking read.
enum class ReceiveStatus : std::uint8_t {
  kFrame,       ///< A data frame.
  kErrorFrame,  ///< An error frame (CAN_ERR_FLAG): bus errors, bus-off, restart.
  kEmpty,       ///< Nothing queued.
  kDown,        ///< ENETDOWN reported by the socket (interface went down).
  kError,       ///< Any other errno, or a short read.
};

/// socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW). Throws CanError.
int OpenCanRaw();
/// if_nametoindex(interface). Throws CanError ("if_nametoindex(can9): No such device").
int InterfaceIndex(const std::string& interface);
/// bind() to the interface. Throws CanError.
void BindCan(int fd, int ifindex, const std::string& interface);
/// CAN_RAW_FILTER: receive only frames matching one of the filters (none: receive nothing).
void SetReceiveFilters(int fd, std::span<const can_filter> filters);
/// CAN_RAW_ERR_FILTER: the error classes (CAN_ERR_* bits) delivered as error frames.
void SetErrorFilter(int fd, can_err_mask_t mask);
/// SO_TIMESTAMPNS: the kernel stamps every received frame.
void EnableReceiveTimestamps(int fd);
/// SO_SNDBUF [bytes] (the kernel doubles it); a small buffer makes a full queue visible early.
void SetSendBuffer(int fd, int bytes);
/// The receive queue [bytes] (the kernel doubles it): SO_RCVBUFFORCE, which may exceed
/// net.core.rmem_max (CAP_NET_ADMIN), else SO_RCVBUF, capped there. Returns the size the kernel
/// set (getsockopt). Throws CanError.
int SetReceiveBuffer(int fd, int bytes);
/// The frames the kernel dropped so far because the socket's receive queue was full
/// (SO_MEMINFO, SK_MEMINFO_DROPS); 0 if the kernel does not say. One system call.
std::uint64_t ReceiveQueueDrops(int fd) noexcept;

/// One non-blocking write (MSG_DONTWAIT). Never blocks, never throws.
SendStatus WriteFrame(int fd, const can_frame& frame) noexcept;
/// One non-blocking read with its kernel timestamp (recvmsg, MSG_DONTWAIT).
ReceiveStatus ReadFrame(int fd, ReceivedFrame& out) noexcept;
/// Waits up to `timeout` for the socket to become readable (or report an error): poll().
/// True when readable (or an error is pending), false on timeout.
bool WaitReadable(int fd, std::chrono::nanoseconds timeout) noexcept;

}  // namespace adcs::wheel
