#include "adcs/tuning/paper_values.h"

#include <stdexcept>
#include <yaml-cpp/yaml.h>

namespace adcs::tuning {
namespace {

std::optional<double> Optional(const YAML::Node& n, const std::string& key,
                               const std::string& where) {
  if (!n[key]) return std::nullopt;
  try {
    return n[key].as<double>();
  } catch (const YAML::Exception&) {
    throw std::runtime_error(where + "." + key + ": expected a number");
  }
}

}  // namespace

const PaperEntry* PaperValues::Find(const std::string& preset) const {
  const auto it = presets.find(preset);
  return it == presets.end() ? nullptr : &it->second;
}

PaperValues LoadPaperValues(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("cannot read paper values '" + path + "': " + e.what());
  }
  PaperValues v;
  if (root["scenario"]) v.scenario = root["scenario"].as<std::string>();
  const YAML::Node presets = root["presets"];
  if (!presets || !presets.IsMap()) {
    throw std::runtime_error(path + ": expected a map 'presets'");
  }
  for (const auto& kv : presets) {
    const std::string name = kv.first.as<std::string>();
    const std::string where = path + ": presets." + name;
    if (!kv.second.IsMap()) throw std::runtime_error(where + ": expected a map");
    for (const auto& field : kv.second) {
      const std::string key = field.first.as<std::string>();
      if (key != "settling_s" && key != "control_effort" && key != "reaching_time_s") {
        throw std::runtime_error(where + ": unknown key '" + key + "'");
      }
    }
    v.presets[name] = {Optional(kv.second, "settling_s", where),
                       Optional(kv.second, "control_effort", where),
                       Optional(kv.second, "reaching_time_s", where)};
  }
  return v;
}

}  // namespace adcs::tuning
