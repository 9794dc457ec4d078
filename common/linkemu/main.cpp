// adcs_link_emulator: forwards Ethernet frames between two interfaces of one network namespace
// (AF_PACKET raw sockets), each direction on its own thread, delaying, duplicating and
// reordering them as netem would (the DelayLine), for the rig's links on a kernel without
// sch_netem. deploy/rigs/rig.py wires it between a host's port and the bridge; deploy/hil runs it
// inside the rig's switch namespace. It runs only in a namespace /run/netns/adcs-* and only
// between veths, so nothing it sends leaves the rig.
// On SIGINT/SIGTERM it writes its counters (--counters FILE) and exits 0; a bad command line
// or a missing interface exits 1 with one line naming it.
#include <arpa/inet.h>
#include <linux/ethtool.h>
#include <linux/if_packet.h>
#include <linux/sockios.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <sys/eventfd.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/timerfd.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>

#include "adcs/common/cli_parse.h"
#include "adcs/linkemu/delay_line.h"
#include "adcs/linkemu/frame_checksum.h"
#include "adcs/rt/clock.h"

namespace {

using adcs::linkemu::DelayLine;
using adcs::linkemu::DirectionCounters;

constexpr const char* kName = "adcs_link_emulator";
constexpr int kReceiveBufferBytes = 4 << 20;  // a few ms of a saturated veth
constexpr int kBatchFrames = 64;              // read at most this many before sending again

// An error in the command line or the environment (exit 1, one line).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string Errno(const std::string& what) { return what + ": " + std::strerror(errno); }

// The name of this process's network namespace when it is a named one of a rig
// (/run/netns/adcs-*, as `ip netns add` makes them); empty otherwise (the root one, say).
std::string RigNamespaceName() {
  struct stat self {};
  if (stat("/proc/self/ns/net", &self) != 0) return "";
  std::error_code none;
  for (const auto& e : std::filesystem::directory_iterator("/run/netns", none)) {
    const std::string name = e.path().filename().string();
    struct stat ns {};
    if (name.rfind("adcs-", 0) == 0 && stat(e.path().c_str(), &ns) == 0 &&
        ns.st_ino == self.st_ino && ns.st_dev == self.st_dev) {
      return name;
    }
  }
  return "";
}

// The driver of `iface` ("veth"), from the ethtool ioctl.
std::string DriverOf(const std::string& iface) {
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return "";
  ethtool_drvinfo info{};
  info.cmd = ETHTOOL_GDRVINFO;
  ifreq req{};
  std::snprintf(req.ifr_name, sizeof req.ifr_name, "%s", iface.c_str());
  req.ifr_data = reinterpret_cast<char*>(&info);
  const bool ok = ioctl(fd, SIOCETHTOOL, &req) == 0;
  close(fd);
  return ok ? std::string(info.driver) : "";
}

// A raw socket that sees every frame arriving on `iface` (not those it or anyone here sends).
// Created with protocol 0, which receives nothing, and bound with ETH_P_ALL to the interface,
// so it never holds a frame of another interface.
int OpenPort(const std::string& option, const std::string& iface) {
  const unsigned index = if_nametoindex(iface.c_str());
  if (index == 0) {
    throw UsageError(option + ": no interface '" + iface + "' in this network namespace");
  }
  // Only virtual links: a frame sent on a veth reaches its peer and nothing else.
  if (const std::string driver = DriverOf(iface); driver != "veth") {
    throw UsageError(option + ": '" + iface + "' is not a veth (driver '" + driver + "')");
  }
  const int fd = socket(AF_PACKET, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error(Errno("socket(AF_PACKET)"));
  const int one = 1;
  if (setsockopt(fd, SOL_PACKET, PACKET_IGNORE_OUTGOING, &one, sizeof one) != 0 ||
      setsockopt(fd, SOL_PACKET, PACKET_AUXDATA, &one, sizeof one) != 0) {
    throw std::runtime_error(Errno("setsockopt(" + iface + ")"));
  }
  setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &kReceiveBufferBytes, sizeof kReceiveBufferBytes);
  sockaddr_ll at{};
  at.sll_family = AF_PACKET;
  at.sll_protocol = htons(ETH_P_ALL);
  at.sll_ifindex = static_cast<int>(index);
  if (bind(fd, reinterpret_cast<const sockaddr*>(&at), sizeof at) != 0) {
    throw std::runtime_error(Errno("bind(" + iface + ")"));
  }
  packet_mreq promisc{};
  promisc.mr_ifindex = static_cast<int>(index);
  promisc.mr_type = PACKET_MR_PROMISC;
  if (setsockopt(fd, SOL_PACKET, PACKET_ADD_MEMBERSHIP, &promisc, sizeof promisc) != 0) {
    throw std::runtime_error(Errno("promiscuous " + iface));
  }
  return fd;
}

void ArmAt(int timer_fd, std::int64_t at_ns) {
  itimerspec spec{};  // at_ns < 0: disarmed
  if (at_ns >= 0) {
    spec.it_value.tv_sec = static_cast<time_t>(at_ns / adcs::rt::kNsPerSecond);
    spec.it_value.tv_nsec = static_cast<long>(at_ns % adcs::rt::kNsPerSecond);
    if (at_ns == 0) spec.it_value.tv_nsec = 1;  // 0 would disarm
  }
  timerfd_settime(timer_fd, TFD_TIMER_ABSTIME, &spec, nullptr);
}

// One direction: frames read on rx_fd go into `line` and leave on tx_fd at their release
// time (an absolute CLOCK_MONOTONIC timer), until stop_fd is readable.
void Forward(int rx_fd, int tx_fd, DelayLine& line, int stop_fd) {
  const int timer_fd = timerfd_create(CLOCK_MONOTONIC, TFD_CLOEXEC | TFD_NONBLOCK);
  std::array<std::uint8_t, DelayLine::kSlotBytes + 1> frame{};  // one more: oversize shows
  alignas(cmsghdr) std::array<char, CMSG_SPACE(sizeof(tpacket_auxdata))> control{};
  DirectionCounters& counters = line.mutable_counters();
  std::int64_t armed_ns = -1;
  for (;;) {
    const std::int64_t now_ns = adcs::rt::NowNs();
    for (auto f = line.Due(now_ns); !f.empty(); f = line.Due(now_ns)) {
      const ssize_t n = send(tx_fd, f.data(), f.size(), MSG_DONTWAIT);
      line.Pop(n == static_cast<ssize_t>(f.size()));
    }
    if (const std::int64_t next_ns = line.next_release_ns(); next_ns != armed_ns) {
      ArmAt(timer_fd, next_ns);
      armed_ns = next_ns;
    }
    std::array<pollfd, 3> fds{pollfd{rx_fd, POLLIN, 0}, pollfd{timer_fd, POLLIN, 0},
                              pollfd{stop_fd, POLLIN, 0}};
    if (poll(fds.data(), fds.size(), -1) < 0 && errno != EINTR) break;
    if (fds[2].revents != 0) break;
    if (fds[1].revents != 0) {
      std::uint64_t expirations = 0;
      if (read(timer_fd, &expirations, sizeof expirations) < 0) expirations = 0;
      armed_ns = -1;  // fired: arm again for the next one
    }
    if (fds[0].revents == 0) continue;
    for (int k = 0; k < kBatchFrames; ++k) {
      iovec io{frame.data(), frame.size()};
      msghdr msg{};
      msg.msg_iov = &io;
      msg.msg_iovlen = 1;
      msg.msg_control = control.data();
      msg.msg_controllen = control.size();
      // MSG_TRUNC: the frame's real length, so a longer one is counted, not cut.
      const ssize_t n = recvmsg(rx_fd, &msg, MSG_DONTWAIT | MSG_TRUNC);
      if (n < 0) break;  // EAGAIN, or ENETDOWN once while the link is down
      const std::int64_t arrival_ns = adcs::rt::NowNs();
      const std::size_t length = std::min(static_cast<std::size_t>(n), frame.size());
      for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level != SOL_PACKET || c->cmsg_type != PACKET_AUXDATA) continue;
        tpacket_auxdata aux{};
        std::memcpy(&aux, CMSG_DATA(c), sizeof aux);
        if ((aux.tp_status & TP_STATUS_CSUMNOTREADY) != 0 && length <= DelayLine::kSlotBytes &&
            adcs::linkemu::FillTransportChecksum({frame.data(), length})) {
          ++counters.checksums_filled;
        }
      }
      line.Admit({frame.data(), length}, arrival_ns);
    }
  }
  line.CountHeldAtExit();
  close(timer_fd);
}

nlohmann::json ToJson(const DirectionCounters& c) {
  return {{"received", c.received},
          {"forwarded", c.forwarded},
          {"delayed", c.delayed},
          {"duplicated", c.duplicated},
          {"reordered", c.reordered},
          {"out_of_order", c.out_of_order},
          {"checksums_filled", c.checksums_filled},
          {"dropped_queue_full", c.dropped_queue_full},
          {"dropped_oversize", c.dropped_oversize},
          {"send_failed", c.send_failed},
          {"queued_at_exit", c.queued_at_exit},
          {"max_queued", c.max_queued}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"adcs_link_emulator: delay, jitter, duplication and reordering between two "
               "interfaces of a rig's switch namespace (deploy/rigs/README.md)"};
  std::string port_a, port_b, counters_path;
  std::int64_t delay_us = 0, jitter_us = 0;
  double dup_pct = 0.0, reorder_pct = 0.0;
  std::uint64_t seed = 1;
  std::size_t queue_frames = 4096;
  int priority = 0;
  app.add_option("--port-a", port_a, "one interface (deploy/rigs: the host's port)")->required();
  app.add_option("--port-b", port_b, "the other (deploy/rigs: the bridge's side)")->required();
  app.add_option("--delay-us", delay_us, "fixed delay each way [µs]")->capture_default_str()
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{10'000'000}));
  app.add_option("--jitter-us", jitter_us, "each frame delayed delay ± jitter, uniform [µs]; "
                 "<= delay")->capture_default_str()
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{10'000'000}));
  app.add_option("--dup-pct", dup_pct, "probability a frame is sent twice [%]")
      ->capture_default_str()->check(CLI::Range(0.0, 100.0));
  app.add_option("--reorder-pct", reorder_pct, "probability a frame is sent at once, ahead of "
                 "the delayed ones [%]; needs a delay")->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--seed", seed, "seed of the decisions (direction b→a: seed + 1)")
      ->capture_default_str();
  app.add_option("--queue-frames", queue_frames, "frames held at most per direction; more are "
                 "dropped and counted")->capture_default_str()
      ->check(CLI::Range(std::size_t{16}, std::size_t{1} << 20));
  app.add_option("--priority", priority, "SCHED_FIFO priority, 0 = SCHED_OTHER")
      ->capture_default_str()->check(CLI::Range(0, 99));
  app.add_option("--counters", counters_path, "write the counters here as JSON on SIGINT/SIGTERM");
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;

  try {
    if (port_a == port_b) throw UsageError("--port-a and --port-b name the same interface");
    if (jitter_us > delay_us) {
      throw UsageError("--jitter-us " + std::to_string(jitter_us) + " is larger than --delay-us " +
                       std::to_string(delay_us) + " (each frame is delayed delay ± jitter)");
    }
    if (reorder_pct > 0.0 && delay_us == 0) {
      throw UsageError("--reorder-pct needs --delay-us (the frames not reordered get the delay)");
    }
    const std::string ns = RigNamespaceName();
    if (ns.empty()) {
      throw UsageError("refusing to run outside a rig's network namespace (none of "
                       "/run/netns/adcs-*; run it with ip netns exec in the rig's switch "
                       "namespace)");
    }
    const adcs::linkemu::Impairment impairment{delay_us * 1000, jitter_us * 1000,
                                               dup_pct / 100.0, reorder_pct / 100.0};
    DelayLine a_to_b(impairment, queue_frames, seed);
    DelayLine b_to_a(impairment, queue_frames, seed + 1);
    const int fd_a = OpenPort("--port-a", port_a);
    const int fd_b = OpenPort("--port-b", port_b);
    const int stop_fd = eventfd(0, EFD_CLOEXEC);
    if (stop_fd < 0) throw std::runtime_error(Errno("eventfd"));
    if (priority > 0) {  // the threads inherit it
      const sched_param p{priority};
      if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
        std::fprintf(stderr, "%s: warning: SCHED_FIFO %d refused (%s); running SCHED_OTHER\n",
                     kName, priority, std::strerror(errno));
      }
    }
    // SIGINT/SIGTERM are taken by sigwait below, never by the forwarding threads.
    sigset_t stop_signals;
    sigemptyset(&stop_signals);
    sigaddset(&stop_signals, SIGINT);
    sigaddset(&stop_signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
    std::thread forward_ab(Forward, fd_a, fd_b, std::ref(a_to_b), stop_fd);
    std::thread forward_ba(Forward, fd_b, fd_a, std::ref(b_to_a), stop_fd);
    std::printf("%s: in %s, forwarding %s <-> %s: delay %lld us ± %lld us, dup %g %%, reorder %g %%, "
                "seed %llu\n", kName, ns.c_str(), port_a.c_str(), port_b.c_str(),
                static_cast<long long>(delay_us), static_cast<long long>(jitter_us), dup_pct,
                reorder_pct, static_cast<unsigned long long>(seed));
    std::fflush(stdout);
    int sig = 0;
    sigwait(&stop_signals, &sig);
    const std::uint64_t one = 1;
    if (write(stop_fd, &one, sizeof one) < 0) std::abort();  // the threads could not stop
    forward_ab.join();
    forward_ba.join();
    if (!counters_path.empty()) {
      const nlohmann::json out{
          {"port_a", port_a}, {"port_b", port_b}, {"delay_us", delay_us},
          {"jitter_us", jitter_us}, {"dup_pct", dup_pct}, {"reorder_pct", reorder_pct},
          {"seed", seed}, {"queue_frames", queue_frames},
          {"a_to_b", ToJson(a_to_b.counters())}, {"b_to_a", ToJson(b_to_a.counters())}};
      const std::string tmp = counters_path + ".tmp";
      std::ofstream(tmp) << out.dump(2) << "\n";
      if (std::rename(tmp.c_str(), counters_path.c_str()) != 0) {
        std::fprintf(stderr, "%s: cannot write %s: %s\n", kName, counters_path.c_str(),
                     std::strerror(errno));
        return 1;
      }
    }
    std::printf("%s: stopped by signal %d\n", kName, sig);
    return 0;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: %s\n", kName, e.what());
    return adcs::cli::kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", kName, e.what());
    return 1;
  }
}
