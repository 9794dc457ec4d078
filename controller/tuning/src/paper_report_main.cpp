// adcs_paper_report: the paper's Table 4 / Section 4.2 numbers regenerated next to the
// published ones, with Table 3's and the tuned gains, plus the time series for the figures.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "adcs/common/cli_parse.h"
#include "adcs/control/law_registry.h"
#include "adcs/tuning/paper_table.h"

namespace {

namespace fs = std::filesystem;
using adcs::tuning::ReportRun;

// The two presets of every law (law_registry.h): sgn, then sat.
std::vector<std::string> EveryPreset() {
  std::vector<std::string> presets;
  for (const auto& law : adcs::control::Laws()) {
    presets.emplace_back(law.name);
    presets.push_back(std::string(law.name) + "_sat");
  }
  return presets;
}

struct Options {
  std::vector<std::string> presets = EveryPreset();
  std::vector<std::string> scenarios;
  std::string table3_dir{"deploy/controllers"}, tuned_dir{"deploy/controllers/tuned"};
  std::string tuning_scenario{"deploy/tuning/tuning_nominal_20ms.yaml"};
  std::string paper{"deploy/report/paper_values.yaml"}, out{"reports/paper"};
  double csv_every_s{0.1};
  int threads{0};
};

void WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f) throw std::runtime_error("cannot write '" + path.string() + "'");
}

// The main runs (every preset × scenario × gain set, with CSV) and the ranking runs.
std::vector<ReportRun> BuildRuns(const Options& o) {
  std::vector<ReportRun> runs;
  const std::vector<std::pair<std::string, std::string>> sets = {{"Table 3", o.table3_dir},
                                                                 {"tuned", o.tuned_dir}};
  for (const auto& preset : o.presets) {
    for (const auto& scenario : o.scenarios) {
      for (const auto& [label, dir] : sets) {
        const fs::path file = fs::path(dir) / (preset + ".yaml");
        if (!fs::exists(file)) {
          // A report with a row missing would look complete: refuse it, naming the file.
          throw std::runtime_error("preset '" + preset + "' has no " + label + " file '" +
                                   file.string() + "' (--presets, --table3-dir, --tuned-dir)");
        }
        const std::string tag = label == "tuned" ? "tuned" : "table3";
        const std::string stem = tag + "_" + preset + "_" + fs::path(scenario).stem().string();
        runs.push_back({label, file.string(), scenario,
                        (fs::path(o.out) / "csv" / (stem + ".csv")).string(), o.csv_every_s});
      }
      if (!o.tuning_scenario.empty() && scenario == o.scenarios.front()) {
        for (const auto& [label, dir] : sets) {
          const fs::path file = fs::path(dir) / (preset + ".yaml");
          runs.push_back({label, file.string(), o.tuning_scenario, "", 0.0});
        }
      }
    }
  }
  return runs;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"adcs_paper_report: Table 4 and Section 4.2 regenerated beside the paper's numbers"};
  Options o;
  o.scenarios = {"deploy/scenarios/nominal.yaml", "deploy/scenarios/disturbance.yaml",
                 "deploy/scenarios/disturbance_hold100ms.yaml", "deploy/scenarios/inertia40.yaml",
                 "deploy/scenarios/inertia60.yaml", "deploy/scenarios/inertia40_t0.yaml",
                 "deploy/scenarios/inertia60_t0.yaml"};
  app.add_option("--presets", o.presets, "preset names (files <dir>/<name>.yaml)")
      ->capture_default_str();
  app.add_option("--scenarios", o.scenarios, "scenario files; the first is the paper's case 1")
      ->capture_default_str();
  app.add_option("--table3-dir", o.table3_dir, "Table 3 presets")->capture_default_str();
  app.add_option("--tuned-dir", o.tuned_dir, "tuned presets")->capture_default_str();
  app.add_option("--tuning-scenario", o.tuning_scenario, "for the ranking check; '' = none")
      ->capture_default_str();
  app.add_option("--paper", o.paper, "the paper's numbers")->capture_default_str();
  app.add_option("-o,--out", o.out, "output folder")->capture_default_str();
  app.add_option("--csv-every", o.csv_every_s, "CSV row spacing [s]")->capture_default_str();
  app.add_option("--threads", o.threads, "0 = all cores")->capture_default_str();
  if (const int rc = adcs::cli::Parse(app, argc, argv); rc >= 0) return rc;
  try {
    const auto paper = adcs::tuning::LoadPaperValues(o.paper);
    fs::create_directories(fs::path(o.out) / "csv");
    fs::create_directories(fs::path(o.out) / "figures");
    const auto runs = BuildRuns(o);
    spdlog::info("{} runs on {} threads (0 = all cores)", runs.size(), o.threads);
    const auto rows = adcs::tuning::RunReport(runs, o.threads);
    std::string table = "# adcs-hil against the paper\n\n" +
                        adcs::tuning::RenderMarkdown(rows, paper);
    if (!o.tuning_scenario.empty()) {
      const std::string tuning_name = adcs::plant::LoadScenario(o.tuning_scenario).name;
      table += "\n" + adcs::tuning::RenderRanking(rows, tuning_name, paper.scenario);
    }
    WriteFile(fs::path(o.out) / "table.md", table);
    WriteFile(fs::path(o.out) / "index.md", adcs::tuning::RenderFigureIndex(rows, "figures"));
    WriteFile(fs::path(o.out) / "figures.tsv",
              adcs::tuning::RenderFigureManifest(rows, (fs::path(o.out) / "figures").string()));
    spdlog::info("wrote {}/table.md, index.md, figures.tsv", o.out);
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
