#pragma once
/// @file
/// The per-satellite files of a process that serves several satellites (plant_sim and
/// controller with --satellites M), from one comma-separated list: satellite index i takes
/// entry i mod the list's length, as deploy/hil's --scenario list.

#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace adcs {

/// `count` file names from `list` ("a.yaml,b.yaml"): entry i mod the number of entries.
/// Throws std::invalid_argument on an empty list or an empty entry.
inline std::vector<std::string> SatelliteFiles(const std::string& list, std::uint32_t count) {
  std::vector<std::string> entries;
  std::stringstream in(list);
  for (std::string entry; std::getline(in, entry, ',');) {
    if (entry.empty()) throw std::invalid_argument("empty entry in the file list '" + list + "'");
    entries.push_back(entry);
  }
  if (entries.empty()) throw std::invalid_argument("no file in the list '" + list + "'");
  std::vector<std::string> files;
  files.reserve(count);
  for (std::uint32_t i = 0; i < count; ++i) files.push_back(entries[i % entries.size()]);
  return files;
}

/// The folder of satellite `id`'s files under `dir`: DIR/satellite-ID.
inline std::string SatelliteDir(const std::string& dir, std::uint32_t id) {
  return dir + "/satellite-" + std::to_string(id);
}

}  // namespace adcs
