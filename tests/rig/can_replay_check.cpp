// Checks a CAN replay of the wheel bridge's telemetry path (tests/wheel_bridge/can_replay_guest.sh)
// against the run it came from. Both recordings hold the bridge's adcs/wheel_telemetry_bus: the
// original from the lockstep chain (one sample per command, once the wheels answered it), the
// replay from a realtime bridge fed by canplayer with the original's wheel telemetry frames and
// no commands (one sample per loop cycle, fail safe).
//
// Why samples are matched by frame count, not one for one: the replay bridge publishes once per
// cycle, whatever frames arrived in it, so which states it publishes depends on how canplayer
// and the bridge were scheduled; and its stamps, command answers, commands_rx and SAFE bit are
// its own (no command ever came). What only the frames determine is each wheel's state after its
// n-th used frame: speed, momentum, torque, temperature, the ENABLED bit, the OVERTEMP and
// OVERSPEED faults and the error total, with telemetry_tx = n. So:
//   - every replayed wheel state whose telemetry_tx an original sample has equals that sample's
//     wheel state, value for value (doubles exactly; NaN temperature before any health frame);
//   - replayed samples come in order: seq increasing, each wheel's telemetry_tx never falling;
//   - the last replayed sample carries every frame the bridge used (its --stats) and equals, in
//     all three wheels, the original sample made after the same frames (the play log ends with
//     a wheel 2 motion frame answering a command, after which the original bridge published);
//   - what the replay bridge says of itself holds throughout: answers nothing, no command, fail
//     safe, bus error active, nothing rejected;
//   - its counters against canplayer's: it received exactly the frames canplayer sent, and used
//     or held back (the presence run, as the original did) every one of them.
//
// The play log (mode `frames`): the recording's wheel telemetry frames (ids 0x180-0x19F, the
// bridge's receive filter) that the original bridge received, as candump -L text. The recorder
// and the emulator start before the bridge, so the recording begins with idle frames the bridge
// never saw; replayed, they would shift every frame count. The bridge received a contiguous run
// (it lost none), so the frames of wheel k it missed are the first d_k of that wheel, with
// d_k = (wheel k's frames up to the one after which the first recorded sample was published) -
// (that sample's telemetry_tx + the frames the bridge held back). That frame is wheel 2's first
// motion frame after the command frame of the sample's seq (lockstep: one command, one sample).
// The log holds the first MAX_FRAMES of the rest, cut after the last wheel 2 motion frame that
// answers a command (its first after a wheel 2 command frame; the emulator also sends idle
// frames, answering nothing, while no command comes for 100 ms).
//
// Usage: can_replay_check frames ORIGINAL_MCAP ORIGINAL_BRIDGE_STATS MAX_FRAMES  > PLAY_LOG
//        can_replay_check compare ORIGINAL_MCAP ORIGINAL_BRIDGE_STATS REPLAY_MCAP
//                                 REPLAY_BRIDGE_STATS CANPLAYER_SENT
// Exit 0 when all holds, 1 otherwise.
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "adcs/idl/cdr.h"
#include "adcs/idl/topics.h"
#include "adcs/mcap/can_frame.h"
#include "adcs/mcap/reader.h"
#include "adcs/wheel/protocol/signal_table.h"

namespace {

using adcs::msg::WheelState;
using adcs::msg::WheelTelemetry;
constexpr std::size_t kWheels = 3;
using FrameCounts = std::array<std::uint64_t, kWheels>;  // telemetry_tx of each wheel

int failures = 0;

void Expect(bool ok, const std::string& what) {
  if (!ok) {
    std::cerr << "can_replay_check: " << what << "\n";
    ++failures;
  }
}

// The bridge's telemetry samples in a recording, in file order (a best-effort reader drops but
// never reorders).
std::vector<WheelTelemetry> TelemetryOf(const std::string& path) {
  adcs::mcap::Reader reader(path);
  std::vector<WheelTelemetry> samples;
  std::uint64_t undecodable = 0;
  const adcs::mcap::ReadResult result = reader.ReadMessages([&](const adcs::mcap::MessageView& m) {
    if (reader.channels().at(m.channel_id).topic != adcs::idl::kMeasuredWheelTelemetryTopic) return;
    if (auto s = adcs::idl::FromCdr<adcs::msg::WheelTelemetryPubSubType>(m.data)) {
      samples.push_back(*s);
    } else {
      ++undecodable;
    }
  });
  Expect(result.complete, path + " does not read completely: " + result.reason);
  Expect(undecodable == 0, path + ": " + std::to_string(undecodable) + " samples do not decode");
  Expect(!samples.empty(), path + ": no " + std::string(adcs::idl::kMeasuredWheelTelemetryTopic) + " samples");
  return samples;
}

FrameCounts CountsOf(const WheelTelemetry& t) {
  FrameCounts n{};
  for (std::size_t k = 0; k < kWheels; ++k) n[k] = t.wheels()[k].telemetry_tx();
  return n;
}

bool SameValue(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

// "" when the wheel states agree in what the frames determine, else the first difference.
std::string Difference(const WheelState& want, const WheelState& got) {
  constexpr std::uint32_t kFrameFaults = adcs::msg::WHEEL_FAULT_OVERTEMP | adcs::msg::WHEEL_FAULT_OVERSPEED;
  const auto num = [](const char* name, double w, double g) {
    return SameValue(w, g) ? std::string{} : std::string(name) + " " + std::to_string(g) + " instead of " + std::to_string(w);
  };
  for (const std::string& d : {num("speed_radps", want.speed_radps(), got.speed_radps()),
                               num("momentum_nms", want.momentum_nms(), got.momentum_nms()),
                               num("applied_torque_nm", want.applied_torque_nm(), got.applied_torque_nm()),
                               num("temperature_c", want.temperature_c(), got.temperature_c())}) {
    if (!d.empty()) return d;
  }
  if ((want.status() & adcs::msg::WHEEL_STATUS_ENABLED) != (got.status() & adcs::msg::WHEEL_STATUS_ENABLED)) {
    return "ENABLED bit differs";
  }
  if ((want.faults() & kFrameFaults) != (got.faults() & kFrameFaults)) return "OVERTEMP/OVERSPEED differ";
  if (want.errors() != got.errors()) {
    return "errors " + std::to_string(got.errors()) + " instead of " + std::to_string(want.errors());
  }
  return {};
}

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  Expect(in.good(), "cannot read " + path);
  return in.good() ? nlohmann::json::parse(in, nullptr, false) : nlohmann::json{};
}

using Ptr = nlohmann::json::json_pointer;

std::uint64_t Get(const nlohmann::json& j, const Ptr& p) {
  return j.contains(p) && j.at(p).is_number_unsigned() ? j.at(p).get<std::uint64_t>() : UINT64_MAX;
}

Ptr WheelKey(std::size_t k, const char* key) { return Ptr("/wheels/" + std::to_string(k)) / key; }

// The wire ids (the protocol's table, adcs/wheel/protocol/signal_table.h): wheel k's motion,
// health, torque and speed command frames are base_id + k.
constexpr std::uint32_t kMotionId = adcs::wheel::kWheelMotionMsg.base_id,
                        kHealthId = adcs::wheel::kWheelHealthMsg.base_id,
                        kTorqueCommandId = adcs::wheel::kTorqueCommandMsg.base_id,
                        kSpeedCommandId = adcs::wheel::kSpeedCommandMsg.base_id;
bool IsTelemetry(std::uint32_t id) { return (id & 0x7E0U) == kMotionId; }  // the bridge's filter
// The wheel a telemetry id belongs to; kWheels for none.
std::size_t WheelOf(std::uint32_t id) {
  for (std::size_t k = 0; k < kWheels; ++k) {
    if (id == kMotionId + k || id == kHealthId + k) return k;
  }
  return kWheels;
}

struct RecordedFrame {
  std::uint64_t log_time_ns{0};
  adcs::mcap::CanFrame frame{};
};

// Mode `frames`: the play log on stdout (see the file comment).
int WriteFrames(const std::string& original_path, const std::string& original_stats_path,
                std::uint64_t max_frames) {
  adcs::mcap::Reader reader(original_path);
  std::vector<RecordedFrame> frames;
  std::string ifname;
  std::optional<WheelTelemetry> first_sample;
  const adcs::mcap::ReadResult result = reader.ReadMessages([&](const adcs::mcap::MessageView& m) {
    const adcs::mcap::Channel& c = reader.channels().at(m.channel_id);
    if (c.message_encoding == adcs::mcap::kCanMessageEncoding) {
      if (const auto f = adcs::mcap::DecodeCanFrame(m.data)) frames.push_back({m.log_time_ns, *f});
      ifname = c.metadata.count(adcs::mcap::kCanIfnameKey) ? c.metadata.at(adcs::mcap::kCanIfnameKey) : "";
    } else if (c.topic == adcs::idl::kMeasuredWheelTelemetryTopic && !first_sample) {
      first_sample = adcs::idl::FromCdr<adcs::msg::WheelTelemetryPubSubType>(m.data);
    }
  });
  Expect(result.complete, original_path + " does not read completely: " + result.reason);
  Expect(!ifname.empty(), original_path + ": no CAN channel");
  Expect(first_sample.has_value(), original_path + ": no bridge telemetry sample");
  const nlohmann::json stats = ReadJson(original_stats_path);
  if (failures > 0) return 1;

  // The frame after which the first recorded sample was published: wheel 2's first motion
  // frame after the command frame of the sample's seq.
  const std::uint64_t seq = first_sample->stamp().seq();
  std::uint64_t commands = 0;
  std::optional<std::size_t> answer;
  for (std::size_t i = 0; i < frames.size() && !answer; ++i) {
    const std::uint32_t id = frames[i].frame.can_id;
    if (commands < seq && (id == kTorqueCommandId + 2 || id == kSpeedCommandId + 2)) ++commands;
    if (commands == seq && id == kMotionId + 2) answer = i;
  }
  Expect(answer.has_value(), "no wheel 2 motion frame after command frame " + std::to_string(seq));
  std::array<std::uint64_t, kWheels> skip{};
  for (std::size_t k = 0; k < kWheels && answer; ++k) {
    std::uint64_t recorded = 0;
    for (std::size_t i = 0; i <= *answer; ++i) recorded += WheelOf(frames[i].frame.can_id) == k ? 1 : 0;
    const std::uint64_t received = first_sample->wheels()[k].telemetry_tx() + Get(stats, WheelKey(k, "held_frames"));
    Expect(recorded >= received, "wheel " + std::to_string(k) + ": the bridge received " +
                                     std::to_string(received) + " frames, the recording has " +
                                     std::to_string(recorded) + " by then");
    skip[k] = recorded - received;
  }
  if (failures > 0) return 1;

  std::vector<std::string> lines;
  std::size_t cut = 0;  // lines kept: up to wheel 2's last motion frame that answers a command
  bool commanded = false;  // a wheel 2 command frame since its last motion frame
  for (const RecordedFrame& f : frames) {
    if (lines.size() == max_frames) break;
    const std::uint32_t id = f.frame.can_id;
    commanded = commanded || id == kTorqueCommandId + 2 || id == kSpeedCommandId + 2;
    if (!IsTelemetry(id)) continue;
    if (const std::size_t k = WheelOf(f.frame.can_id); k < kWheels && skip[k] > 0) {
      --skip[k];
      continue;
    }
    lines.push_back(adcs::mcap::CandumpLine(f.log_time_ns, ifname, f.frame));
    if (id == kMotionId + 2 && commanded) cut = lines.size();
    if (id == kMotionId + 2) commanded = false;
  }
  for (std::size_t i = 0; i < cut; ++i) std::cout << lines[i] << "\n";
  std::cerr << "can_replay_check: " << cut << " wheel telemetry frames, from the first the original bridge received\n";
  return cut > 0 ? 0 : 1;
}

// Mode `compare` (see the file comment).
int Compare(const std::string& original_path, const std::string& original_stats_path,
            const std::string& replay_path, const std::string& replay_stats_path, std::uint64_t sent) {
  const std::vector<WheelTelemetry> original = TelemetryOf(original_path);
  const nlohmann::json original_stats = ReadJson(original_stats_path);
  const std::vector<WheelTelemetry> replay = TelemetryOf(replay_path);
  const nlohmann::json stats = ReadJson(replay_stats_path);
  if (original.empty() || replay.empty()) return 1;

  // The original's wheel states by frame count, and its samples by their three counts.
  std::array<std::map<std::uint64_t, std::size_t>, kWheels> original_at;
  std::map<FrameCounts, std::size_t> original_sample_at;
  for (std::size_t i = 0; i < original.size(); ++i) {
    const FrameCounts n = CountsOf(original[i]);
    original_sample_at.emplace(n, i);
    for (std::size_t k = 0; k < kWheels; ++k) original_at[k].emplace(n[k], i);
  }

  std::array<std::set<std::uint64_t>, kWheels> states_matched;  // their telemetry_tx
  std::uint64_t mismatches = 0;
  std::optional<std::size_t> last_matched;
  std::vector<bool> reached(original.size(), false);
  for (std::size_t i = 0; i < replay.size(); ++i) {
    const WheelTelemetry& r = replay[i];
    const std::string at = "replayed sample " + std::to_string(i + 1) + " (seq " + std::to_string(r.stamp().seq()) + ")";
    if (i > 0) {
      Expect(r.stamp().seq() > replay[i - 1].stamp().seq(), at + ": seq not increasing");
      for (std::size_t k = 0; k < kWheels; ++k) {
        Expect(r.wheels()[k].telemetry_tx() >= replay[i - 1].wheels()[k].telemetry_tx(),
               at + ": wheel " + std::to_string(k) + " telemetry_tx falls");
      }
    }
    // The replay bridge's own state: no command, so fail safe and answering nothing.
    Expect(r.answers().seq() == 0 && r.command_frame_tx_mono_ns() == 0, at + ": answers a command");
    Expect(r.bus_state() == adcs::msg::BUS_STATE_ERROR_ACTIVE, at + ": bus state " + std::to_string(r.bus_state()));
    Expect(r.frames_rejected() == 0, at + ": " + std::to_string(r.frames_rejected()) + " frames rejected");
    for (std::size_t k = 0; k < kWheels; ++k) {
      const WheelState& w = r.wheels()[k];
      Expect(w.commands_rx() == 0 && w.answers_seq() == 0, at + ": wheel " + std::to_string(k) + " has a command");
      Expect((w.status() & adcs::msg::WHEEL_STATUS_SAFE) != 0, at + ": wheel " + std::to_string(k) + " not SAFE");
      const auto o = original_at[k].find(w.telemetry_tx());
      if (o == original_at[k].end()) continue;  // a state between two of the original's samples
      const std::string d = Difference(original[o->second].wheels()[k], w);
      if (d.empty()) {
        states_matched[k].insert(w.telemetry_tx());
      } else if (++mismatches <= 10) {
        Expect(false, at + ", wheel " + std::to_string(k) + " after " + std::to_string(w.telemetry_tx()) +
                          " frames: " + d + " (original sample seq " +
                          std::to_string(original[o->second].stamp().seq()) + ")");
      }
    }
    if (const auto o = original_sample_at.find(CountsOf(r)); o != original_sample_at.end()) {
      Expect(!last_matched || o->second >= *last_matched, at + ": matches an earlier original sample");
      last_matched = o->second;
      reached[o->second] = true;
    }
  }
  Expect(mismatches == 0, std::to_string(mismatches) + " replayed wheel states differ from the original's");

  // The last replayed sample: every frame the bridge used, equal to the original after them.
  const WheelTelemetry& last = replay.back();
  std::uint64_t used = 0, held = 0;
  for (std::size_t k = 0; k < kWheels; ++k) {
    const std::uint64_t n = Get(stats, WheelKey(k, "motion_frames")) + Get(stats, WheelKey(k, "health_frames"));
    used += n;
    held += Get(stats, WheelKey(k, "held_frames"));
    Expect(last.wheels()[k].telemetry_tx() == n, "the last replayed sample has " +
               std::to_string(last.wheels()[k].telemetry_tx()) + " frames of wheel " + std::to_string(k) +
               ", the bridge used " + std::to_string(n));
    // The same presence run as the original: its first frames held back, nothing lost.
    Expect(Get(stats, WheelKey(k, "held_frames")) == Get(original_stats, WheelKey(k, "held_frames")),
           "wheel " + std::to_string(k) + ": " + std::to_string(Get(stats, WheelKey(k, "held_frames"))) +
               " frames held back, the original held " +
               std::to_string(Get(original_stats, WheelKey(k, "held_frames"))));
    for (const char* zero : {"lost_frames", "timeouts", "implausible_speed", "run_restarts"}) {
      Expect(Get(stats, WheelKey(k, zero)) == 0,
             "wheel " + std::to_string(k) + ": " + zero + " " + std::to_string(Get(stats, WheelKey(k, zero))));
    }
  }
  const auto final_match = original_sample_at.find(CountsOf(last));
  Expect(final_match != original_sample_at.end(),
         "no original sample was made after the frames of the last replayed sample");

  // Counters against canplayer's own.
  const std::uint64_t rx = Get(stats, Ptr("/bus/rx_frames"));
  Expect(rx == sent, "the bridge received " + std::to_string(rx) + " frames, canplayer sent " + std::to_string(sent));
  Expect(used + held == sent, "the bridge used " + std::to_string(used) + " and held back " +
                                  std::to_string(held) + " frames, canplayer sent " + std::to_string(sent));
  std::uint64_t rejected = 0;
  const nlohmann::json rejected_by_reason = stats.value("rejected_frames", nlohmann::json::object());
  for (const auto& [reason, n] : rejected_by_reason.items()) {
    rejected += n.get<std::uint64_t>();
  }
  Expect(rejected == 0, "the bridge rejected " + std::to_string(rejected) + " frames");

  // How much of the original the played frames cover, and how much was seen sample for sample.
  std::uint64_t covered = 0, seen = 0;
  for (std::size_t i = 0; i < original.size(); ++i) {
    const FrameCounts n = CountsOf(original[i]);
    bool in = true;
    for (std::size_t k = 0; k < kWheels; ++k) in = in && n[k] <= last.wheels()[k].telemetry_tx();
    covered += in ? 1 : 0;
    seen += reached[i] ? 1 : 0;
  }
  std::cout << "can replay: canplayer sent " << sent << " frames, the bridge received " << rx << " (used "
            << used << ", held back " << held << "); " << replay.size() << " replayed samples; of the "
            << covered << " original samples the frames cover, " << seen
            << " reproduced in all three wheels, and " << states_matched[0].size() << "/"
            << states_matched[1].size() << "/" << states_matched[2].size()
            << " of their wheel states, none different; the last replayed sample equals original seq "
            << (final_match != original_sample_at.end() ? std::to_string(original[final_match->second].stamp().seq()) : "-")
            << "\n";
  if (failures > 0) return 1;
  std::cout << "PASS: the replayed frames drove the bridge's telemetry to the original's values, in order\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  try {
    if (mode == "frames" && argc == 5) return WriteFrames(argv[2], argv[3], std::stoull(argv[4]));
    if (mode == "compare" && argc == 7) return Compare(argv[2], argv[3], argv[4], argv[5], std::stoull(argv[6]));
  } catch (const std::exception& e) {
    std::cerr << "can_replay_check: " << e.what() << "\n";
    return 1;
  }
  std::cerr << "usage: can_replay_check frames ORIGINAL_MCAP ORIGINAL_BRIDGE_STATS MAX_FRAMES\n"
               "       can_replay_check compare ORIGINAL_MCAP ORIGINAL_BRIDGE_STATS REPLAY_MCAP "
               "REPLAY_BRIDGE_STATS CANPLAYER_SENT\n";
  return 2;
}
