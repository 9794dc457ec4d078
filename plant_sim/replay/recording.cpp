#include "recording.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "adcs/idl/cdr.h"
#include "adcs/idl/names.h"
#include "adcs/mcap/reader.h"

namespace adcs::replay {
namespace {

// Decodes one message's CDR bytes (encapsulation header first) into a sample.
template <typename PubSubT>
typename PubSubT::type Decode(const mcap::MessageView& m, const std::string& path) {
  std::optional<typename PubSubT::type> sample = idl::FromCdr<PubSubT>(m.data);
  if (!sample) {
    throw std::runtime_error(path + ": message " + std::to_string(m.sequence) + " of channel " +
                             std::to_string(m.channel_id) + " (chunk at byte " +
                             std::to_string(m.record_offset) + ") does not decode as " +
                             PubSubT().getName());
  }
  return *sample;
}

// The channel's schema must be the rig's type, as IDL, and its messages CDR.
template <typename PubSubT>
void CheckChannel(const mcap::Reader& reader, const mcap::Channel& channel,
                  const std::string& path) {
  const std::string expected = PubSubT().getName();
  const auto schema = reader.schemas().find(channel.schema_id);
  const std::string name = schema == reader.schemas().end() ? "" : schema->second.name;
  const std::string encoding = schema == reader.schemas().end() ? "" : schema->second.encoding;
  if (name != expected || encoding != "omgidl" || channel.message_encoding != "cdr") {
    throw std::runtime_error(path + ": channel " + std::to_string(channel.id) + " '" +
                             channel.topic + "' has schema '" + name + "' (" + encoding +
                             "), messages '" + channel.message_encoding + "': expected '" +
                             expected + "' (omgidl) in cdr");
  }
}

// The replayed topics, each channel checked (CheckChannel) when first met.
enum class Kind { kOther, kSensorSet, kCommand, kAttitude, kBodyRate, kWheelTelemetry };

class ChannelKinds {
 public:
  ChannelKinds(const mcap::Reader& reader, const std::string& path) : reader_(reader), path_(path) {}
  Kind Of(std::uint16_t id) {
    if (const auto k = kinds_.find(id); k != kinds_.end()) return k->second;
    const auto c = reader_.channels().find(id);
    Kind k = Kind::kOther;
    if (c != reader_.channels().end()) {
      const std::string& topic = c->second.topic;
      if (topic == idl::kSensorSetTopic) {
        k = Checked<adcs::msg::SensorSetPubSubType>(c->second, Kind::kSensorSet);
      } else if (topic == idl::kWheelTorqueCommandTopic) {
        k = Checked<adcs::msg::WheelTorqueCommandPubSubType>(c->second, Kind::kCommand);
      } else if (topic == idl::kAttitudeTopic) {
        k = Checked<adcs::msg::AttitudePubSubType>(c->second, Kind::kAttitude);
      } else if (topic == idl::kBodyRateTopic) {
        k = Checked<adcs::msg::BodyRatePubSubType>(c->second, Kind::kBodyRate);
      } else if (topic == idl::kWheelTelemetryTopic) {
        k = Checked<adcs::msg::WheelTelemetryPubSubType>(c->second, Kind::kWheelTelemetry);
      }
    }
    kinds_[id] = k;
    return k;
  }

 private:
  template <typename PubSubT>
  Kind Checked(const mcap::Channel& channel, Kind kind) {
    CheckChannel<PubSubT>(reader_, channel, path_);
    return kind;
  }
  const mcap::Reader& reader_;
  const std::string& path_;
  std::map<std::uint16_t, Kind> kinds_;
};

std::string SatelliteList(const std::set<std::uint32_t>& satellites) {
  std::string ids;
  for (const auto s : satellites) ids += (ids.empty() ? "" : ", ") + std::to_string(s);
  return ids.empty() ? std::string("none") : "satellite(s) " + ids;
}

}  // namespace

Recording ReadRecording(const std::string& path, std::uint32_t satellite_id) {
  mcap::Reader reader(path);  // throws naming the file when it cannot be opened
  Recording out;
  std::set<std::uint32_t> satellites;
  ChannelKinds kinds(reader, path);
  mcap::ReadResult result;
  try {
    result = reader.ReadMessages([&](const mcap::MessageView& m) {
      const Kind k = kinds.Of(m.channel_id);
      if (k == Kind::kSensorSet) {
        auto set = Decode<adcs::msg::SensorSetPubSubType>(m, path);
        satellites.insert(set.satellite_id());
        if (set.satellite_id() != satellite_id) { ++out.other_satellites; return; }
        out.sensor_sets.push_back(set);
      } else if (k == Kind::kCommand) {
        auto command = Decode<adcs::msg::WheelTorqueCommandPubSubType>(m, path);
        satellites.insert(command.satellite_id());
        if (command.satellite_id() != satellite_id) { ++out.other_satellites; return; }
        out.commands.emplace(command.answers().seq(), command);
      }
    });
  } catch (const mcap::Error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  out.complete = result.complete;
  out.damage = result.reason;
  bool has_set_channel = false;
  for (const auto& [id, channel] : reader.channels()) {
    has_set_channel = has_set_channel || channel.topic == idl::kSensorSetTopic;
  }
  if (!has_set_channel) {
    throw std::runtime_error(path + ": no '" + std::string(idl::kSensorSetTopic) +
                             "' channel" + (out.complete ? "" : " before the damage (" +
                             out.damage + ")") + ": not a lockstep recording");
  }
  if (out.sensor_sets.empty()) {
    throw std::runtime_error(path + ": no sensor set of satellite " +
                             std::to_string(satellite_id) + " (the recording has " +
                             SatelliteList(satellites) +
                             (out.complete ? ")" : " before the damage: " + out.damage + ")"));
  }
  return out;
}

Comparison Compare(const Recording& recording, const std::vector<ReplayedStep>& replayed) {
  Comparison c;
  for (const ReplayedStep& step : replayed) {
    const auto rec = recording.commands.find(step.seq);
    if (rec == recording.commands.end()) { ++c.missing_recorded; continue; }
    ++c.compared;
    bool differs = false;
    const auto note = [&](int axis, double recorded, double replayed_value) {
      differs = true;
      if (!c.first) c.first = Divergence{step.seq, step.sim_time_s, axis, recorded, replayed_value};
    };
    for (int axis = 0; axis < 3; ++axis) {
      const double a = rec->second.wheel_torque_cmd_nm()[axis];
      const double b = step.command.wheel_torque_cmd_nm()[axis];
      if (a != b) {
        note(axis, a, b);
        c.max_abs_difference_nm = std::max(c.max_abs_difference_nm, std::fabs(a - b));
      }
    }
    if (rec->second.safe_mode() != step.command.safe_mode()) {
      note(-1, rec->second.safe_mode(), step.command.safe_mode());
    }
    if (differs) ++c.differing_steps;
  }
  return c;
}

RealtimeRecording ReadRealtimeRecording(const std::string& path, std::uint32_t satellite_id) {
  mcap::Reader reader(path);
  RealtimeRecording out;
  std::set<std::uint32_t> satellites;
  ChannelKinds kinds(reader, path);
  std::vector<std::pair<std::int64_t, adcs::msg::WheelTorqueCommand>> commands;
  // Keeps the sample of the followed satellite; true when kept.
  const auto keep = [&](const auto& sample) {
    satellites.insert(sample.satellite_id());
    if (sample.satellite_id() == satellite_id) return true;
    ++out.other_satellites;
    return false;
  };
  // A sensor sample of the followed satellite, in; its instant's first send noted. True when kept.
  const auto add_sample = [&](const auto& sample, std::int64_t publish_ns) {
    if (!keep(sample)) return false;
    const auto [it, added] = out.instant_sent_ns.emplace(sample.stamp().seq(), publish_ns);
    if (!added) it->second = std::min(it->second, publish_ns);
    out.samples.push_back({publish_ns, sample});
    return true;
  };
  mcap::ReadResult result;
  try {
    result = reader.ReadMessages([&](const mcap::MessageView& m) {
      const auto publish_ns = static_cast<std::int64_t>(m.publish_time_ns);
      switch (kinds.Of(m.channel_id)) {
        case Kind::kAttitude: {
          const auto a = Decode<adcs::msg::AttitudePubSubType>(m, path);
          if (add_sample(a, publish_ns)) out.attitude_sim_time_s.emplace(a.stamp().seq(), a.sim_time_s());
          return;
        }
        case Kind::kBodyRate:
          add_sample(Decode<adcs::msg::BodyRatePubSubType>(m, path), publish_ns);
          return;
        case Kind::kWheelTelemetry:
          add_sample(Decode<adcs::msg::WheelTelemetryPubSubType>(m, path), publish_ns);
          return;
        case Kind::kCommand: {
          auto c = Decode<adcs::msg::WheelTorqueCommandPubSubType>(m, path);
          if (keep(c)) commands.emplace_back(publish_ns, c);
          return;
        }
        default: return;
      }
    });
  } catch (const mcap::Error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  out.complete = result.complete;
  out.damage = result.reason;
  const std::string before_damage = out.complete ? "" : " before the damage (" + out.damage + ")";
  if (out.attitude_sim_time_s.empty()) {
    throw std::runtime_error(path + ": no '" + std::string(idl::kAttitudeTopic) +
                             "' sample of satellite " + std::to_string(satellite_id) +
                             " (the recording has " + SatelliteList(satellites) + ")" +
                             before_damage);
  }
  std::stable_sort(out.samples.begin(), out.samples.end(),
                   [](const auto& a, const auto& b) { return a.publish_time_ns < b.publish_time_ns; });
  std::stable_sort(commands.begin(), commands.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  bool answers_one = false;
  for (auto& [publish_ns, command] : commands) {
    answers_one = answers_one || out.attitude_sim_time_s.contains(command.answers().seq());
    out.commands.push_back(std::move(command));
  }
  if (!answers_one) {
    throw std::runtime_error(path + ": no '" + std::string(idl::kWheelTorqueCommandTopic) +
                             "' sample of satellite " + std::to_string(satellite_id) +
                             " answers a recorded attitude sample (" +
                             std::to_string(out.commands.size()) + " commands)" + before_damage +
                             ": nothing to compare");
  }
  return out;
}

std::vector<std::int64_t> SendOffsetsNs(const RealtimeRecording& recording) {
  std::vector<std::int64_t> offsets;
  offsets.reserve(recording.samples.size());
  for (const RealtimeSample& s : recording.samples) {
    offsets.push_back(s.publish_time_ns - recording.samples.front().publish_time_ns);
  }
  return offsets;
}

namespace {

// The first command answering each seq in [first, last], and the answered sequence (see
// RealtimeComparison) of `commands`.
struct Answered {
  std::map<std::uint64_t, adcs::msg::WheelTorqueCommand> first;  // of one instant's inputs
  std::vector<std::uint64_t> sequence;
  std::uint64_t before_first_sample{0};
  std::uint64_t mixed_inputs{0};
  std::uint64_t safe_mode{0};
};

// sent_ns: each instant's first send by seq, on the clock `stamp_ns` reads from a command.
template <typename StampNs>
Answered AnsweredOf(const std::vector<adcs::msg::WheelTorqueCommand>& commands,
                    std::uint64_t first, std::uint64_t last,
                    const std::map<std::uint64_t, std::int64_t>& sent_ns, StampNs stamp_ns) {
  Answered a;
  for (const auto& c : commands) {
    const std::uint64_t seq = c.answers().seq();
    if (seq == 0) { ++a.before_first_sample; continue; }
    if (seq < first || seq > last) continue;
    const auto next = sent_ns.upper_bound(seq);
    if (c.safe_mode()) {
      ++a.safe_mode;
    } else if (c.rate_seq() == seq && (next == sent_ns.end() || stamp_ns(c) < next->second)) {
      a.first.emplace(seq, c);
    } else {
      ++a.mixed_inputs;
    }
    if (seq == last && !a.sequence.empty() && a.sequence.back() == last) continue;
    a.sequence.push_back(seq);
  }
  return a;
}

}  // namespace

RealtimeComparison CompareRealtime(const RealtimeRecording& recording,
                                   const std::vector<adcs::msg::WheelTorqueCommand>& replayed,
                                   const std::map<std::uint64_t, std::int64_t>& replayed_sent_mono_ns) {
  RealtimeComparison out;
  if (recording.attitude_sim_time_s.empty()) return out;
  const std::uint64_t first = recording.attitude_sim_time_s.begin()->first;
  const std::uint64_t last = recording.attitude_sim_time_s.rbegin()->first;
  // The recorded publish times are the writers' CLOCK_REALTIME: the command's real_ns stamp.
  Answered rec = AnsweredOf(recording.commands, first, last, recording.instant_sent_ns,
                            [](const auto& c) { return c.stamp().real_ns(); });
  const Answered rep = AnsweredOf(replayed, first, last, replayed_sent_mono_ns,
                                  [](const auto& c) { return c.stamp().mono_ns(); });
  Recording by_seq;
  by_seq.commands = std::move(rec.first);
  std::vector<ReplayedStep> steps;
  for (const auto& [seq, c] : rep.first) {
    const auto t = recording.attitude_sim_time_s.find(seq);
    steps.push_back({seq, t == recording.attitude_sim_time_s.end() ? 0.0 : t->second, c});
  }
  out.commands = Compare(by_seq, steps);
  out.seqs_answered_recorded = by_seq.commands.size();
  out.seqs_answered_replayed = rep.first.size();
  out.seqs_replayed_only = out.commands.missing_recorded;
  out.seqs_recorded_only = out.seqs_answered_recorded - out.commands.compared;
  out.before_first_sample_recorded = rec.before_first_sample;
  out.before_first_sample_replayed = rep.before_first_sample;
  out.mixed_inputs_recorded = rec.mixed_inputs;
  out.mixed_inputs_replayed = rep.mixed_inputs;
  out.safe_mode_recorded = rec.safe_mode;
  out.safe_mode_replayed = rep.safe_mode;
  out.answered_recorded = std::move(rec.sequence);
  out.answered_replayed = rep.sequence;
  out.first_recorded = std::move(by_seq.commands);
  out.first_replayed = std::move(steps);
  const auto& a = out.answered_recorded;
  const auto& b = out.answered_replayed;
  const auto [ia, ib] = std::mismatch(a.begin(), a.end(), b.begin(), b.end());
  out.answered_sequence_identical = ia == a.end() && ib == b.end();
  if (!out.answered_sequence_identical) {
    out.answered_sequence_first_difference = static_cast<std::size_t>(ia - a.begin());
  }
  return out;
}

}  // namespace adcs::replay
