#pragma once
/// @file
/// The paper's published numbers (Section 4.2's settling times, Table 4's control effort and
/// reaching time), read from their one data file, deploy/report/paper_values.yaml.

#include <map>
#include <optional>
#include <string>

namespace adcs::tuning {

/// What the paper reports for one preset (e.g. "pd_smc_sat") in case 1 (no disturbance).
struct PaperEntry {
  std::optional<double> settling_s;          ///< Section 4.2 [s]
  std::optional<double> control_effort;      ///< Table 4 [paper's unit, undefined]
  std::optional<double> reaching_time_s;     ///< Table 4 [s]
};

struct PaperValues {
  std::string scenario{"nominal"};             ///< the case the numbers belong to
  std::map<std::string, PaperEntry> presets;  ///< by preset name

  /// The entry of a preset, if the paper reports one.
  const PaperEntry* Find(const std::string& preset) const;
};

/// Reads the file. Throws std::runtime_error naming the file and the bad key.
PaperValues LoadPaperValues(const std::string& path);

}  // namespace adcs::tuning
