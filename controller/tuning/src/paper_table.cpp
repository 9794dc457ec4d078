#include "adcs/tuning/paper_table.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "adcs/control/law_registry.h"
#include "adcs/offline/closed_loop.h"
#include "adcs/tuning/gain_tuner.h"

namespace adcs::tuning {
namespace {

constexpr const char* kTunedSuffix = "_tuned";

std::string Num(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string Ratio(double ours, const std::optional<double>& paper) {
  if (!paper || *paper == 0.0) return "–";
  return Num(ours / *paper, 2);
}

// An event of the run: its time, or "never" / "not settled" when it did not happen.
std::string Event(const plant::EventTime& e, int decimals, const char* not_happened) {
  return e.happened() ? Num(*e.t_s, decimals) : not_happened;
}

std::string Ratio(const plant::EventTime& ours, const std::optional<double>& paper) {
  return ours.happened() ? Ratio(*ours.t_s, paper) : "–";
}

std::string Paper(const std::optional<double>& v, int decimals) {
  return v ? Num(*v, decimals) : "–";
}

std::string Settling(const plant::EventTime& e) { return Event(e, 2, "not settled"); }
std::string Reaching(const plant::EventTime& e) { return Event(e, 3, "never"); }

std::string LawLabel(control::LawKind law) { return control::Info(law).label; }

std::string SwitchingLabel(const control::ControllerConfig& c) {
  return c.switching.kind == control::SwitchingKind::kSign
             ? "sgn"
             : "sat (φ " + Num(c.switching.boundary_layer, 2) + ")";
}

std::string GainsLabel(const control::ControllerConfig& c) {
  const control::LawGains& g = c.gains;
  std::string s = "K_P " + Num(g.kp, 4) + ", K_D " + Num(g.kd, 4) + ", K " + Num(g.k, 4);
  if (control::IsFractional(c.law)) s += ", β " + Num(g.beta, 4);
  if (control::IsPowerRate(c.law)) s += ", α " + Num(g.alpha, 3);
  return s;
}

std::string Row(const std::vector<std::string>& cells) {
  std::string s = "|";
  for (const auto& c : cells) s += " " + c + " |";
  return s + "\n";
}

std::string Rule(std::size_t n) {
  std::string s = "|";
  for (std::size_t i = 0; i < n; ++i) s += "---|";
  return s + "\n";
}

const char* kDefinitions =
    "Definitions (plant_sim/src/metrics.cpp, truth at every plant step): *settling* = last time "
    "any |q_e,i| > p·max_i|q_e,i(0)| or any |ω_e,i| > p·max_t,i|ω_e,i|, p = 2 % or 5 % (\"not "
    "settled\" if still outside at the run's end); *reaching* = max over axes of the first "
    "time |S_i| < 1e-3 (\"never\" if an axis does not get there); *reaching band* = max over axes of the last time |S_i| > 1 % of |S_i(0)|, S(0) the "
    "first command's (\"never\" if still above at the end); "
    "*effort* = Σ_i ∫ T_w,i² dt over 200 s [N² m² s], T_w the limited wheel command held over "
    "each step; *cost* = eq. (30) with C = [0.31, 0.15, 0.18, 0.36], left-rectangle rule. "
    "Ratio = ours / paper.\n";

}  // namespace

ReportRow RunReportCase(const ReportRun& run) {
  ReportRow row;
  row.run = run;
  row.config = control::LoadControllerConfig(run.preset_file);
  row.scenario = plant::LoadScenario(run.scenario_file);
  row.controller = row.config.name;
  const std::string suffix = kTunedSuffix;
  if (row.controller.size() > suffix.size() &&
      row.controller.compare(row.controller.size() - suffix.size(), suffix.size(), suffix) == 0) {
    row.controller.resize(row.controller.size() - suffix.size());
  }
  offline::ClosedLoopOptions options;
  options.csv_path = run.csv_path;
  options.csv_every_s = run.csv_every_s;
  const auto law = control::MakeLaw(row.config, offline::ReferenceOf(row.scenario),
                                    row.scenario.control_period_s);
  row.metrics = offline::RunClosedLoop(row.scenario, *law, options);
  return row;
}

std::vector<ReportRow> RunReport(const std::vector<ReportRun>& runs, int threads) {
  std::vector<ReportRow> rows(runs.size());
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::exception_ptr error;
  const auto worker = [&] {
    for (std::size_t i = next++; i < runs.size(); i = next++) {
      try {
        rows[i] = RunReportCase(runs[i]);
      } catch (...) {
        const std::lock_guard lock(mutex);
        if (!error) error = std::current_exception();
        next = runs.size();
      }
    }
  };
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int n = std::clamp(threads > 0 ? threads : hw, 1,
                           std::max(1, static_cast<int>(runs.size())));
  std::vector<std::thread> pool;
  for (int i = 0; i < n; ++i) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return rows;
}

std::string RenderMarkdown(const std::vector<ReportRow>& rows, const PaperValues& paper) {
  std::ostringstream md;
  md << "## Case 1 (" << paper.scenario << ") against the paper\n\n";
  const std::vector<std::string> head1 = {
      "Controller", "Switching", "Gains", "Settling 2 % [s]", "Settling 5 % [s]",
      "Paper settling [s]", "Ratio (2 %)", "Effort [N² m² s]", "Paper effort", "Ratio",
      "Reaching [s]", "Reaching band [s]", "Paper reaching [s]", "Ratio", "Cost eq. (30)"};
  md << Row(head1) << Rule(head1.size());
  for (const ReportRow& r : rows) {
    if (r.scenario.name != paper.scenario) continue;
    const PaperEntry none;
    const PaperEntry* p = paper.Find(r.controller);
    const PaperEntry& e = p != nullptr ? *p : none;
    const plant::Metrics& m = r.metrics;
    md << Row({LawLabel(r.config.law), SwitchingLabel(r.config),
               r.run.gain_set + ": " + GainsLabel(r.config), Settling(m.settling_time_2pct_s),
               Settling(m.settling_time_5pct_s), Paper(e.settling_s, 2),
               Ratio(m.settling_time_2pct_s, e.settling_s), Num(m.control_effort_n2m2s, 2),
               Paper(e.control_effort, 2), Ratio(m.control_effort_n2m2s, e.control_effort),
               Reaching(m.reaching_time_s), Reaching(m.reaching_time_band_s),
               Paper(e.reaching_time_s, 3), Ratio(m.reaching_time_s, e.reaching_time_s),
               Num(m.cost_eq30, 2)});
  }
  md << "\n" << kDefinitions << "\n";

  md << "## Every case of Appendix B\n\n";
  const std::vector<std::string> head2 = {
      "Controller", "Switching", "Case", "Gains", "Settling 2 % [s]", "Settling 5 % [s]",
      "Effort [N² m² s]", "Reaching [s]", "Reaching band [s]", "Cost eq. (30)",
      "Final error [deg]"};
  md << Row(head2) << Rule(head2.size());
  for (const ReportRow& r : rows) {
    if (r.run.csv_path.empty()) continue;  // the ranking check's tuning-step runs
    const plant::Metrics& m = r.metrics;
    md << Row({LawLabel(r.config.law), SwitchingLabel(r.config), r.scenario.name,
               r.run.gain_set, Settling(m.settling_time_2pct_s), Settling(m.settling_time_5pct_s),
               Num(m.control_effort_n2m2s, 2), Reaching(m.reaching_time_s),
               Reaching(m.reaching_time_band_s), Num(m.cost_eq30, 2),
               Num(m.final_attitude_error_deg, 4)});
  }
  md << "\n" << kDefinitions << "\n";

  md << "## The disturbance's hold period\n\n";
  const std::vector<std::string> head3 = {"Controller", "Switching", "Gains", "Hold [s]",
                                          "Settling 2 % [s]", "ITAE(q_e)", "Effort [N² m² s]",
                                          "Cost eq. (30)"};
  md << Row(head3) << Rule(head3.size());
  for (const ReportRow& r : rows) {
    if (!r.scenario.disturbance.enabled) continue;
    const plant::Metrics& m = r.metrics;
    md << Row({LawLabel(r.config.law), SwitchingLabel(r.config), r.run.gain_set,
               Num(r.scenario.disturbance.hold_period_s, 3), Settling(m.settling_time_2pct_s),
               Num(m.itae_attitude, 2), Num(m.control_effort_n2m2s, 2), Num(m.cost_eq30, 2)});
  }
  md << "\nUniform random T_d within ±[5, 12, 7] N m from 60 s to 120 s, a new draw every hold "
        "period (seeded). Settling is measured over the whole run, so a value above 60 s means "
        "the disturbance moved the satellite out of the 2 % band.\n";
  return md.str();
}

std::string RenderRanking(const std::vector<ReportRow>& rows, const std::string& tuning_scenario,
                          const std::string& final_scenario) {
  struct Entry {
    std::string label;
    double tuning{-1.0}, final{-1.0};
  };
  std::vector<Entry> entries;
  std::map<std::string, std::size_t> index;
  for (const ReportRow& r : rows) {
    const bool is_tuning = r.scenario.name == tuning_scenario;
    if (!is_tuning && r.scenario.name != final_scenario) continue;
    const std::string key = LawLabel(r.config.law) + " " + SwitchingLabel(r.config) + ", " +
                            r.run.gain_set;
    if (!index.count(key)) {
      index[key] = entries.size();
      entries.push_back({key});
    }
    (is_tuning ? entries[index[key]].tuning : entries[index[key]].final) = r.metrics.cost_eq30;
  }
  std::erase_if(entries, [](const Entry& e) { return e.tuning < 0.0 || e.final < 0.0; });
  if (entries.empty()) return "";
  const auto rank = [&](double Entry::*field, const Entry& e) {
    return 1 + std::count_if(entries.begin(), entries.end(),
                             [&](const Entry& o) { return o.*field < e.*field; });
  };
  int swapped = 0;
  for (const Entry& a : entries) {
    for (const Entry& b : entries) {
      if ((a.tuning < b.tuning) != (a.final < b.final) && a.tuning < b.tuning) ++swapped;
    }
  }
  std::ostringstream md;
  md << "## Ranking at the tuning step (" << tuning_scenario << ") and at 1 ms ("
     << final_scenario << ")\n\n";
  const std::vector<std::string> head = {"Controller, gains", "Cost (" + tuning_scenario + ")",
                                         "Rank", "Cost (" + final_scenario + ")", "Rank"};
  md << Row(head) << Rule(head.size());
  for (const Entry& e : entries) {
    md << Row({e.label, Num(e.tuning, 2), std::to_string(rank(&Entry::tuning, e)),
               Num(e.final, 2), std::to_string(rank(&Entry::final, e))});
  }
  md << "\nPairs whose order differs between the two steps: " << swapped << " of "
     << entries.size() * (entries.size() - 1) / 2 << ".\n";
  return md.str();
}

std::string RenderFigureIndex(const std::vector<ReportRow>& rows,
                              const std::string& figure_dir_rel) {
  std::ostringstream md;
  md << "# Figures\n\nFor each controller, case and gain set: angular velocity and quaternion "
        "(the paper's Figs. 2, 4, 6, ...), wheel torque and sliding variable (Figs. 3, 5, 7, "
        "...). Shaded: the disturbance window; dashed line: the inertia step.\n\n";
  for (const ReportRow& r : rows) {
    if (r.run.csv_path.empty()) continue;
    const std::string stem = std::filesystem::path(r.run.csv_path).stem().string();
    md << "## " << LawLabel(r.config.law) << " " << SwitchingLabel(r.config) << ", "
       << r.scenario.name << ", " << r.run.gain_set << " gains\n\n"
       << "![rates and quaternion](" << figure_dir_rel << "/" << stem << "_rates.png)\n"
       << "![torque and sliding variable](" << figure_dir_rel << "/" << stem
       << "_torque.png)\n\n";
  }
  return md.str();
}

std::string RenderFigureManifest(const std::vector<ReportRow>& rows,
                                 const std::string& figure_dir) {
  std::ostringstream tsv;
  for (const ReportRow& r : rows) {
    if (r.run.csv_path.empty()) continue;
    const std::string stem = std::filesystem::path(r.run.csv_path).stem().string();
    const auto& d = r.scenario.disturbance;
    const auto& step = r.scenario.inertia_step;
    const bool has_step = step.delta != 0.0;
    tsv << r.run.csv_path << "\t" << figure_dir << "/" << stem << "\t" << LawLabel(r.config.law)
        << " " << SwitchingLabel(r.config) << ", " << r.scenario.name << ", " << r.run.gain_set
        << " gains\t" << (d.enabled ? d.start_s : -1.0) << "\t" << (d.enabled ? d.end_s : -1.0)
        << "\t" << (has_step ? step.time_s : -1.0) << "\n";
  }
  return tsv.str();
}

}  // namespace adcs::tuning
