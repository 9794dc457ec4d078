// adcs_udp_pingpong: a raw UDP ping-pong on 127.0.0.1 with a payload of the rig's sample size
// (blocking sockets, no middleware): the floor under any DDS round trip. Prints JSON.
#include <CLI/CLI.hpp>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cstring>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

#include "adcs/common/cli_parse.h"
#include "adcs/rt/clock.h"
#include "adcs/rt/stop_signal.h"
#include "adcs/rt/timing_stats.h"

namespace {

sockaddr_in Loopback(int port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

int BoundSocket(int port) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  const sockaddr_in a = Loopback(port);
  if (bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) != 0) {
    throw std::runtime_error("bind 127.0.0.1:" + std::to_string(port) + ": " + std::strerror(errno));
  }
  timeval tv{1, 0};  // so a stop request is seen within a second
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
  return fd;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"adcs_udp_pingpong: raw UDP round trip on loopback (baseline)"};
  std::string role = "ping";
  int port = 47810;
  long count = 2000;
  std::size_t payload = 100;
  app.add_option("--role", role, "ping or pong")->check(CLI::IsMember({"ping", "pong"}))->capture_default_str();
  app.add_option("--port", port, "pong's port; ping uses port + 1")->capture_default_str();
  app.add_option("--count", count, "measured round trips")->capture_default_str();
  app.add_option("--payload", payload, "bytes per datagram")->capture_default_str()->check(CLI::Range(8, 1400));
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;
  adcs::rt::InstallStopHandlers();
  try {
    std::array<char, 1500> buf{};
    const int fd = BoundSocket(role == "pong" ? port : port + 1);
    if (role == "pong") {
      while (!adcs::rt::StopRequested().load()) {
        sockaddr_in from{};
        socklen_t len = sizeof(from);
        const ssize_t n = recvfrom(fd, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
        if (n > 0) sendto(fd, buf.data(), static_cast<std::size_t>(n), 0, reinterpret_cast<sockaddr*>(&from), len);
      }
      close(fd);
      return 0;
    }
    const sockaddr_in to = Loopback(port);
    std::vector<std::int64_t> rtt;
    rtt.reserve(static_cast<std::size_t>(count));
    const std::int64_t start = adcs::rt::NowNs();
    for (long i = 0; i < count; ++i) {
      const std::int64_t t0 = adcs::rt::NowNs();
      sendto(fd, buf.data(), payload, 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to));
      if (recv(fd, buf.data(), buf.size(), 0) <= 0) throw std::runtime_error("no answer from pong");
      rtt.push_back(adcs::rt::NowNs() - t0);
    }
    const double elapsed_s = static_cast<double>(adcs::rt::NowNs() - start) * 1e-9;
    close(fd);
    const adcs::rt::Percentiles p = adcs::rt::Summarize(rtt);
    std::cout << nlohmann::json{{"round_trip_ns", {{"p50", p.p50_ns}, {"p99", p.p99_ns},
                                                   {"p999", p.p999_ns}, {"max", p.max_ns}}},
                                {"count", p.count}, {"rate_per_s", static_cast<double>(count) / elapsed_s}}
                     .dump()
              << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "adcs_udp_pingpong: " << e.what() << "\n";
    return 1;
  }
}
