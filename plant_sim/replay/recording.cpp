#include "recording.h"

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

}  // namespace

Recording ReadRecording(const std::string& path, std::uint32_t satellite_id) {
  mcap::Reader reader(path);  // throws naming the file when it cannot be opened
  Recording out;
  std::set<std::uint32_t> satellites;
  std::map<std::uint16_t, int> kind;  // channel id -> 1 sensor set, 2 command (checked)
  const auto kind_of = [&](std::uint16_t id) {
    if (const auto k = kind.find(id); k != kind.end()) return k->second;
    const auto c = reader.channels().find(id);
    int k = 0;
    if (c != reader.channels().end()) {
      if (c->second.topic == idl::kSensorSetTopic) {
        CheckChannel<adcs::msg::SensorSetPubSubType>(reader, c->second, path);
        k = 1;
      } else if (c->second.topic == idl::kWheelTorqueCommandTopic) {
        CheckChannel<adcs::msg::WheelTorqueCommandPubSubType>(reader, c->second, path);
        k = 2;
      }
    }
    kind[id] = k;
    return k;
  };
  mcap::ReadResult result;
  try {
    result = reader.ReadMessages([&](const mcap::MessageView& m) {
      const int k = kind_of(m.channel_id);
      if (k == 1) {
        auto set = Decode<adcs::msg::SensorSetPubSubType>(m, path);
        satellites.insert(set.satellite_id());
        if (set.satellite_id() != satellite_id) { ++out.other_satellites; return; }
        out.sensor_sets.push_back(set);
      } else if (k == 2) {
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
    std::string ids;
    for (const auto s : satellites) ids += (ids.empty() ? "" : ", ") + std::to_string(s);
    throw std::runtime_error(path + ": no sensor set of satellite " +
                             std::to_string(satellite_id) + " (the recording has " +
                             (ids.empty() ? std::string("none") : "satellite(s) " + ids) +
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

}  // namespace adcs::replay
