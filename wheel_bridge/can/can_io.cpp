#include "adcs/wheel/can/can_io.h"

#include <linux/sock_diag.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <string_view>

#include "adcs/wheel/can/can_error.h"

namespace adcs::wheel {
namespace {

[[noreturn]] void ThrowErrno(std::string_view operation, const std::string& interface) {
  const int err = errno;
  throw CanError(std::string{operation} + "(" + interface + "): " + std::strerror(err));
}

void SetOption(int fd, int level, int name, const void* value, socklen_t size,
               std::string_view operation) {
  if (setsockopt(fd, level, name, value, size) != 0) ThrowErrno(operation, "fd " + std::to_string(fd));
}

}  // namespace

int OpenCanRaw() {
  const int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) ThrowErrno("socket", "PF_CAN, SOCK_RAW, CAN_RAW");
  return fd;
}

int InterfaceIndex(const std::string& interface) {
  if (interface.empty() || interface.size() >= IFNAMSIZ) {
    throw CanError("if_nametoindex(" + interface + "): interface name must have 1.." +
                   std::to_string(IFNAMSIZ - 1) + " characters");
  }
  const unsigned index = if_nametoindex(interface.c_str());
  if (index == 0) ThrowErrno("if_nametoindex", interface);
  return static_cast<int>(index);
}

void BindCan(int fd, int ifindex, const std::string& interface) {
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
    ThrowErrno("bind", interface);
  }
}

void SetReceiveFilters(int fd, std::span<const can_filter> filters) {
  SetOption(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
            static_cast<socklen_t>(filters.size_bytes()), "setsockopt CAN_RAW_FILTER");
}

void SetErrorFilter(int fd, can_err_mask_t mask) {
  SetOption(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof(mask),
            "setsockopt CAN_RAW_ERR_FILTER");
}

void EnableReceiveTimestamps(int fd) {
  const int on = 1;
  SetOption(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on), "setsockopt SO_TIMESTAMPNS");
}

void SetSendBuffer(int fd, int bytes) {
  SetOption(fd, SOL_SOCKET, SO_SNDBUF, &bytes, sizeof(bytes), "setsockopt SO_SNDBUF");
}

int SetReceiveBuffer(int fd, int bytes) {
  if (setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &bytes, sizeof(bytes)) != 0) {
    SetOption(fd, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof(bytes), "setsockopt SO_RCVBUF");
  }
  int set = 0;
  socklen_t len = sizeof(set);
  if (getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &set, &len) != 0) {
    ThrowErrno("getsockopt SO_RCVBUF", "fd " + std::to_string(fd));
  }
  return set;
}

std::uint64_t ReceiveQueueDrops(int fd) noexcept {
  std::uint32_t info[SK_MEMINFO_VARS]{};
  socklen_t len = sizeof(info);
  if (getsockopt(fd, SOL_SOCKET, SO_MEMINFO, info, &len) != 0 ||
      len < (SK_MEMINFO_DROPS + 1) * sizeof(std::uint32_t)) {
    return 0;
  }
  return info[SK_MEMINFO_DROPS];
}

SendStatus WriteFrame(int fd, const can_frame& frame) noexcept {
  const ssize_t n = send(fd, &frame, sizeof(frame), MSG_DONTWAIT);
  if (n == static_cast<ssize_t>(sizeof(frame))) return SendStatus::kSent;
  if (n >= 0) return SendStatus::kError;  // short write: never happens on CAN_RAW
  switch (errno) {
    case ENOBUFS:
    case EAGAIN:
      return SendStatus::kQueueFull;
    case ENETDOWN:
    case ENXIO:
    case ENODEV:
      return SendStatus::kDown;
    default:
      return SendStatus::kError;
  }
}

ReceiveStatus ReadFrame(int fd, ReceivedFrame& out) noexcept {
  iovec iov{&out.frame, sizeof(out.frame)};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof(control);
  const ssize_t n = recvmsg(fd, &msg, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK) return ReceiveStatus::kEmpty;
    return errno == ENETDOWN ? ReceiveStatus::kDown : ReceiveStatus::kError;
  }
  if (n != static_cast<ssize_t>(sizeof(out.frame))) return ReceiveStatus::kError;
  out.kernel_stamp_ns = 0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
      out.kernel_stamp_ns = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
    }
  }
  return (out.frame.can_id & CAN_ERR_FLAG) != 0 ? ReceiveStatus::kErrorFrame
                                                : ReceiveStatus::kFrame;
}

bool WaitReadable(int fd, std::chrono::nanoseconds timeout) noexcept {
  pollfd p{fd, POLLIN, 0};
  const timespec ts{static_cast<time_t>(timeout.count() / 1'000'000'000),
                    static_cast<long>(timeout.count() % 1'000'000'000)};
  const int r = ppoll(&p, 1, &ts, nullptr);
  return r > 0;
}

}  // namespace adcs::wheel
