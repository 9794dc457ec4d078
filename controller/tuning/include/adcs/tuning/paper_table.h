#pragma once
/// @file
/// The paper-reproduction table: runs presets × scenarios in the offline closed loop, keeps
/// their metrics, and renders Markdown with the paper's numbers and the ratio beside ours, the
/// ranking check between the tuning step and 1 ms, the disturbance-hold comparison, and the
/// figure index. One function per step so that a test can run and check one small case.

#include <string>
#include <vector>

#include "adcs/control/controller_config.h"
#include "adcs/plant/metrics.h"
#include "adcs/plant/scenario.h"
#include "adcs/tuning/paper_values.h"

namespace adcs::tuning {

/// One run of the report.
struct ReportRun {
  std::string gain_set;       ///< e.g. "Table 3" or "tuned"
  std::string preset_file;    ///< controller YAML
  std::string scenario_file;  ///< scenario YAML
  std::string csv_path;       ///< "" = no time series
  double csv_every_s{0.1};    ///< CSV row spacing [s]; 0 = every plant step
};

/// Its result.
struct ReportRow {
  ReportRun run;
  std::string controller;  ///< the preset's name without a "_tuned" suffix, e.g. "pd_smc_sat"
  control::ControllerConfig config;
  plant::Scenario scenario;
  plant::Metrics metrics;
};

/// Runs one case. Throws what loading or the run throws (bad file, unbuildable law).
ReportRow RunReportCase(const ReportRun& run);

/// Runs every case on `threads` threads (0 = all cores); rows in the order of `runs`.
std::vector<ReportRow> RunReport(const std::vector<ReportRun>& runs, int threads = 0);

/// Section 1: the paper's case (paper.scenario) with the paper's numbers and ratio ours/paper.
/// Section 2: every case, Table 3 and tuned gains side by side. Section 3: disturbance hold.
/// Each metric's definition is written under its table.
std::string RenderMarkdown(const std::vector<ReportRow>& rows, const PaperValues& paper);

/// The ranking check: eq. (30) cost and rank of each (controller, gain set) in the tuning
/// scenario and in the final scenario. Empty string if either has no rows.
std::string RenderRanking(const std::vector<ReportRow>& rows, const std::string& tuning_scenario,
                          const std::string& final_scenario);

/// The figure index: for every row with a CSV, its two PNGs (the CSV's stem + "_rates.png"
/// and "_torque.png"), paths relative to the index page in `figure_dir_rel`.
std::string RenderFigureIndex(const std::vector<ReportRow>& rows,
                              const std::string& figure_dir_rel);

/// One line per row with a CSV, tab separated, for the plotting script: csv path, PNG stem,
/// title, disturbance start and end [s] (−1 if none), inertia step time [s] (−1 if none).
std::string RenderFigureManifest(const std::vector<ReportRow>& rows,
                                 const std::string& figure_dir);

}  // namespace adcs::tuning
