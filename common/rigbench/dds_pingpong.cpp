// adcs_dds_pingpong: a bare Fast DDS ping-pong with the rig's types and lockstep QoS. The ping
// side publishes an Attitude sample from its main thread and waits for the answer; the pong
// side answers each one with a WheelTorqueCommand from its listener thread (as the controller
// does in lockstep). Prints round-trip percentiles [ns] and the rate as JSON.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <condition_variable>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "adcs/common/cli_parse.h"
#include "adcs/dds/endpoints.h"
#include "adcs/dds/rig_options.h"
#include "adcs/idl/topics.h"
#include "adcs/rt/clock.h"
#include "adcs/rt/stop_signal.h"
#include "adcs/rt/timing_stats.h"

namespace {

constexpr const char* kPingTopic = "bench/ping";
constexpr const char* kPongTopic = "bench/pong";

int RunPong(adcs::dds::Participant& participant) {
  adcs::dds::Writer<adcs::msg::WheelTorqueCommandPubSubType> writer(participant, kPongTopic,
                                                                    adcs::idl::qos::kLockstepWriter);
  adcs::msg::WheelTorqueCommand answer;
  adcs::dds::Reader<adcs::msg::AttitudePubSubType> reader(
      participant, kPingTopic, adcs::idl::qos::kLockstepReader,
      [&](const adcs::msg::Attitude& a, const adcs::dds::fdds::SampleInfo&, std::int64_t) {
        answer.stamp().seq(a.stamp().seq());
        answer.answers(a.stamp());
        writer.Write(answer);
      });
  while (!adcs::rt::StopRequested().load()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return 0;
}

int RunPing(adcs::dds::Participant& participant, long count, long warmup, double timeout_s) {
  std::mutex mutex;
  std::condition_variable cv;
  std::uint64_t answered = 0;
  std::int64_t answered_rx_ns = 0;
  adcs::dds::Writer<adcs::msg::AttitudePubSubType> writer(participant, kPingTopic, adcs::idl::qos::kLockstepWriter);
  adcs::dds::Reader<adcs::msg::WheelTorqueCommandPubSubType> reader(
      participant, kPongTopic, adcs::idl::qos::kLockstepReader,
      [&](const adcs::msg::WheelTorqueCommand& c, const adcs::dds::fdds::SampleInfo&, std::int64_t rx) {
        {
          const std::lock_guard<std::mutex> lock(mutex);
          answered = c.answers().seq();
          answered_rx_ns = rx;
        }
        cv.notify_one();
      });
  const auto match_deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (writer.matched() == 0 || reader.matched() == 0) {
    if (std::chrono::steady_clock::now() > match_deadline) {
      spdlog::error("adcs_dds_pingpong: no pong appeared within {:.1f} s", timeout_s);
      return 2;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  adcs::msg::Attitude ping;
  ping.satellite_id(1);
  ping.q_IB({0.5, 0.5, 0.5, 0.5});
  std::vector<std::int64_t> rtt;
  rtt.reserve(static_cast<std::size_t>(count));
  std::int64_t start_ns = 0;
  for (long i = 1; i <= count + warmup; ++i) {
    if (i == warmup + 1) start_ns = adcs::rt::NowNs();
    const auto seq = static_cast<std::uint64_t>(i);
    ping.stamp().seq(seq);
    ping.stamp().mono_ns(adcs::rt::NowNs());
    writer.Write(ping);
    std::unique_lock<std::mutex> lock(mutex);
    if (!cv.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return answered == seq; })) {
      spdlog::error("adcs_dds_pingpong: ping {} not answered within {:.1f} s", i, timeout_s);
      return 3;
    }
    if (i > warmup) rtt.push_back(answered_rx_ns - ping.stamp().mono_ns());
  }
  const double elapsed_s = static_cast<double>(adcs::rt::NowNs() - start_ns) * 1e-9;
  const adcs::rt::Percentiles p = adcs::rt::Summarize(rtt);
  std::cout << nlohmann::json{{"round_trip_ns", {{"p50", p.p50_ns}, {"p99", p.p99_ns},
                                                 {"p999", p.p999_ns}, {"max", p.max_ns}}},
                              {"count", p.count}, {"rate_per_s", static_cast<double>(count) / elapsed_s}}
                   .dump()
            << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"adcs_dds_pingpong: bare Fast DDS round trip of the rig's payload (baseline)"};
  adcs::dds::RigOptions rig;
  std::string role = "ping";
  long count = 2000;
  long warmup = 100;
  adcs::dds::AddRigOptions(app, rig);
  app.add_option("--role", role, "ping (measures) or pong (answers until SIGTERM)")
      ->check(CLI::IsMember({"ping", "pong"}))->capture_default_str();
  app.add_option("--count", count, "measured round trips")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--warmup", warmup, "round trips before measuring")->capture_default_str();
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;
  adcs::rt::InstallStopHandlers();
  try {
    adcs::dds::SetUpRig(rig);
    // Same participant set-up as the rig processes (Fast DDS threads at --dds-priority).
    adcs::dds::Participant participant(adcs::dds::EffectiveParticipant(rig, "pingpong_" + role));
    return role == "pong" ? RunPong(participant)
                          : RunPing(participant, count, warmup, rig.discovery_timeout_s);
  } catch (const std::exception& e) {
    spdlog::error("adcs_dds_pingpong: {}", e.what());
    return 1;
  }
}
