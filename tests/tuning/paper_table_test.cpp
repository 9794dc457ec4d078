#include "adcs/tuning/paper_table.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace adcs::tuning {
namespace {

namespace fs = std::filesystem;
const std::string kSource = ADCS_SOURCE_DIR;

// Cell rounding of the table: 2 decimals for times and effort, 3 for reaching times.
constexpr double kTwoDecimalTol = 0.0051;
constexpr double kThreeDecimalTol = 0.00051;

// A small case: 60 s of case 1 on a 10 ms step, so that the CSV can hold every step.
std::string WriteSmallScenario(const fs::path& dir) {
  const fs::path path = dir / "small_case.yaml";
  std::ofstream f(path);
  f << "name: small_case\nduration_s: 60.0\nplant_step_s: 0.01\ncontrol_period_s: 0.01\n"
       "plant:\n  inertia_kgm2: [50.0, 75.0, 100.0]\n  wheel_time_constant_s: 0.1\n"
       "  wheel_torque_limit_nm: 1.0\n  wheel_rotor_inertia_kgm2: 0.7259e-4\n"
       "initial:\n  q_IB: [0.5, 0.5, 0.5, 0.5]\n  w_IB_B_radps: [0.02, -0.07, 0.05]\n"
       "  h_w_B_nms: [0.0, 0.0, 0.0]\nreference:\n  q_IR: [0.0, 0.0, 0.0, 1.0]\n"
       "  w_IR_B_radps: [0.0, 0.0, 0.0]\n";
  return path.string();
}

// The CSV as columns by header name.
std::map<std::string, std::vector<double>> ReadCsv(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(f, line)) {
    std::stringstream ls(line);
    std::size_t i = 0;
    for (std::string c; std::getline(ls, c, ',') && i < names.size(); ++i) {
      cols[names[i]].push_back(std::stod(c));
    }
  }
  return cols;
}

// The metrics from the CSV, by their written definitions (controller/README.md, "Case 1 against
// the paper"), independently of metrics.cpp.
struct CsvMetrics {
  double effort{0.0}, cost{0.0}, reaching{-1.0}, reaching_band{0.0}, settle2{0.0}, settle5{0.0};
};

CsvMetrics FromCsv(std::map<std::string, std::vector<double>>& c, double dt) {
  const std::array<std::string, 3> ax{"x", "y", "z"};
  const std::size_t n = c["t_s"].size();
  CsvMetrics m;
  double itae_w = 0.0, ise_w = 0.0, itae_q = 0.0, w_peak = 0.0, q0 = 0.0;
  std::array<double, 3> first{-1.0, -1.0, -1.0};
  for (std::size_t k = 0; k < n; ++k) {
    const double t = c["t_s"][k];
    for (int i = 0; i < 3; ++i) {
      const double T = c["tw_applied_" + ax[i] + "_nm"][k];
      const double w = c["we_" + ax[i] + "_radps"][k], q = c["qe_" + ax[i]][k];
      const double s = std::abs(c["s_" + ax[i]][k]);
      m.effort += T * T * dt;
      itae_w += t * std::abs(w) * dt;
      ise_w += w * w * dt;
      itae_q += t * std::abs(q) * dt;
      w_peak = std::max(w_peak, std::abs(w));
      if (k == 0) q0 = std::max(q0, std::abs(q));
      if (first[i] < 0.0 && s < 1e-3) first[i] = t;
      if (s > 0.01 * std::abs(c["s_" + ax[i]][0])) m.reaching_band = std::max(m.reaching_band, t + dt);
    }
  }
  m.cost = 0.31 * itae_w + 0.15 * m.effort + 0.18 * ise_w + 0.36 * itae_q;
  if (*std::min_element(first.begin(), first.end()) >= 0.0) {
    m.reaching = *std::max_element(first.begin(), first.end());
  }
  const auto settle = [&](double p) {
    for (std::size_t k = n; k-- > 0;) {
      for (const auto& a : ax) {
        if (std::abs(c["qe_" + a][k]) > p * q0 || std::abs(c["we_" + a + "_radps"][k]) > p * w_peak) {
          return static_cast<double>(k + 1) * dt;
        }
      }
    }
    return 0.0;
  };
  m.settle2 = settle(0.02);
  m.settle5 = settle(0.05);
  return m;
}

std::vector<std::string> Cells(const std::string& row) {
  std::vector<std::string> cells;
  std::stringstream s(row);
  std::string c;
  std::getline(s, c, '|');  // before the first '|'
  while (std::getline(s, c, '|')) {
    const auto b = c.find_first_not_of(' '), e = c.find_last_not_of(' ');
    cells.push_back(b == std::string::npos ? "" : c.substr(b, e - b + 1));
  }
  return cells;
}

TEST(PaperTableTest, SmallCaseRowMatchesMetricsComputedFromTheCsv) {
  // GIVEN Table 3's PD-SMC with saturation in a 60 s case-1 scenario, CSV at every step
  const fs::path dir = fs::temp_directory_path() / "adcs_paper_table_test";
  fs::create_directories(dir);
  ReportRun run{"Table 3", kSource + "/deploy/controllers/pd_smc_sat.yaml",
                WriteSmallScenario(dir), (dir / "small.csv").string(), 0.0};
  PaperValues paper;
  paper.scenario = "small_case";
  paper.presets["pd_smc_sat"] = {25.15, 17.09, 66.251};
  // WHEN the table generator runs the case and renders the table
  const std::vector<ReportRow> rows = RunReport({run}, 1);
  const std::string md = RenderMarkdown(rows, paper);
  // THEN the case-1 row carries the numbers computed here from the CSV
  const auto at = md.find("| PD-SMC | sat");
  ASSERT_NE(at, std::string::npos) << md;
  const auto cells = Cells(md.substr(at, md.find('\n', at) - at));
  ASSERT_EQ(cells.size(), 15u);
  auto csv = ReadCsv(run.csv_path);
  ASSERT_EQ(csv["t_s"].size(), 6000u);
  const CsvMetrics m = FromCsv(csv, 0.01);
  EXPECT_NEAR(std::stod(cells[3]), m.settle2, kTwoDecimalTol);
  EXPECT_NEAR(std::stod(cells[4]), m.settle5, kTwoDecimalTol);
  EXPECT_EQ(cells[5], "25.15");
  EXPECT_NEAR(std::stod(cells[6]), m.settle2 / 25.15, kTwoDecimalTol);
  EXPECT_NEAR(std::stod(cells[7]), m.effort, kTwoDecimalTol);
  EXPECT_NEAR(std::stod(cells[9]), m.effort / 17.09, kTwoDecimalTol);
  ASSERT_GT(m.reaching, 0.0) << "the small case should reach the surface";
  EXPECT_NEAR(std::stod(cells[10]), m.reaching, kThreeDecimalTol);
  EXPECT_NEAR(std::stod(cells[11]), m.reaching_band, kThreeDecimalTol);
  EXPECT_NEAR(std::stod(cells[13]), m.reaching / 66.251, kTwoDecimalTol);
  EXPECT_NEAR(std::stod(cells[14]), m.cost, kTwoDecimalTol + 1e-6 * m.cost);
}

TEST(PaperTableTest, PaperValuesFileHoldsThePublishedNumbers) {
  // GIVEN the one data file of the paper's numbers WHEN read
  const PaperValues v = LoadPaperValues(kSource + "/deploy/report/paper_values.yaml");
  // THEN it has Table 4 and Section 4.2's values, and no Table 4 row for PD^β-SMC modified
  EXPECT_EQ(v.scenario, "nominal");
  ASSERT_NE(v.Find("pd_smc"), nullptr);
  EXPECT_DOUBLE_EQ(*v.Find("pd_smc")->control_effort, 309.7);
  EXPECT_DOUBLE_EQ(*v.Find("pd_beta_smc")->reaching_time_s, 109.092);
  EXPECT_DOUBLE_EQ(*v.Find("pd_beta_smc_modified")->settling_s, 18.13);
  EXPECT_FALSE(v.Find("pd_beta_smc_modified")->control_effort.has_value());
  EXPECT_EQ(v.Find("pd_beta_smc_modified_sat"), nullptr);
}

TEST(PaperTableTest, UnknownKeyInPaperValuesIsNamed) {
  // GIVEN a paper-values file with a misspelt key
  const fs::path path = fs::temp_directory_path() / "adcs_bad_paper_values.yaml";
  std::ofstream(path) << "presets:\n  pd_smc: {settling: 24.87}\n";
  // WHEN read THEN the error names the file, the preset and the key
  try {
    LoadPaperValues(path.string());
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ": presets.pd_smc: unknown key 'settling'");
  }
}

TEST(PaperTableTest, RankingCountsSwappedPairs) {
  // GIVEN two controllers whose costs swap order between the tuning and the final scenario
  ReportRow a, b, a2, b2;
  for (ReportRow* r : {&a, &b, &a2, &b2}) r->run.gain_set = "Table 3";
  a.config.law = a2.config.law = control::LawKind::kPdSmc;
  b.config.law = b2.config.law = control::LawKind::kPdSmcModified;
  a.scenario.name = b.scenario.name = "coarse";
  a2.scenario.name = b2.scenario.name = "fine";
  a.metrics.cost_eq30 = 1.0;
  b.metrics.cost_eq30 = 2.0;
  a2.metrics.cost_eq30 = 3.0;
  b2.metrics.cost_eq30 = 2.5;
  // WHEN the ranking is rendered THEN it reports the one swapped pair
  const std::string md = RenderRanking({a, b, a2, b2}, "coarse", "fine");
  EXPECT_NE(md.find("Pairs whose order differs between the two steps: 1 of 1."), std::string::npos)
      << md;
}

}  // namespace
}  // namespace adcs::tuning
