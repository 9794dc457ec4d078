#include "adcs/wheel/can/can_socket.h"

#include <unistd.h>

#include <utility>

#include "adcs/rt/clock.h"
#include "adcs/wheel/can/can_error.h"

namespace adcs::wheel {

CanSocket::CanSocket(const CanSocketOptions& options)
    : interface_(options.interface), fd_(OpenCanRaw()) {
  try {
    if (!options.filters.empty()) SetReceiveFilters(fd_, options.filters);
    SetErrorFilter(fd_, options.error_mask);
    if (options.timestamps) EnableReceiveTimestamps(fd_);
    if (options.send_buffer_bytes > 0) SetSendBuffer(fd_, options.send_buffer_bytes);
    if (options.receive_buffer_bytes > 0) SetReceiveBuffer(fd_, options.receive_buffer_bytes);
    BindCan(fd_, InterfaceIndex(interface_), interface_);
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

CanSocket::~CanSocket() noexcept {
  if (fd_ >= 0) ::close(fd_);
}

CanSocket::CanSocket(CanSocket&& other) noexcept
    : interface_(std::move(other.interface_)),
      fd_(std::exchange(other.fd_, -1)),
      counters_(other.counters_) {}

SendStatus CanSocket::Send(const can_frame& frame) noexcept {
  const SendStatus s = WriteFrame(fd_, frame);
  switch (s) {
    case SendStatus::kSent: ++counters_.sent; break;
    case SendStatus::kQueueFull: ++counters_.tx_queue_full; break;
    case SendStatus::kDown: ++counters_.tx_down; break;
    case SendStatus::kError: ++counters_.tx_errors; break;
  }
  return s;
}

ReceiveStatus CanSocket::Receive(ReceivedFrame& out) noexcept {
  const ReceiveStatus s = ReadFrame(fd_, out);
  switch (s) {
    case ReceiveStatus::kFrame: ++counters_.received; break;
    case ReceiveStatus::kErrorFrame: ++counters_.error_frames; break;
    case ReceiveStatus::kDown: ++counters_.rx_down; break;
    case ReceiveStatus::kError: ++counters_.rx_errors; break;
    case ReceiveStatus::kEmpty: break;
  }
  return s;
}

std::uint64_t CanSocket::receive_queue_drops() const noexcept { return ReceiveQueueDrops(fd_); }

ReceiveStatus CanSocket::ReceiveFor(ReceivedFrame& out, std::chrono::nanoseconds timeout) noexcept {
  const ReceiveStatus first = Receive(out);
  if (first != ReceiveStatus::kEmpty) return first;
  if (!WaitReadable(fd_, timeout)) return ReceiveStatus::kEmpty;
  return Receive(out);
}

ReceivedFrame CanSocket::ReceiveDataOrThrow(std::chrono::nanoseconds timeout) {
  const std::int64_t deadline = rt::NowNs() + timeout.count();
  ReceivedFrame out{};
  for (;;) {
    const std::int64_t left = deadline - rt::NowNs();
    if (left <= 0) {
      throw CanTimeout("receive(" + interface_ + "): no frame within " +
                       std::to_string(timeout.count() / 1'000'000) + " ms");
    }
    switch (ReceiveFor(out, std::chrono::nanoseconds(left))) {
      case ReceiveStatus::kFrame: return out;
      case ReceiveStatus::kErrorFrame:
      case ReceiveStatus::kEmpty: break;
      case ReceiveStatus::kDown: throw CanError("receive(" + interface_ + "): interface down");
      case ReceiveStatus::kError: throw CanError("receive(" + interface_ + "): read failed");
    }
  }
}

}  // namespace adcs::wheel
