// The README's claim "lockstep reproduces adcs_sim bit for bit", as a user would check it: each
// of the 8 presets, at 100 Hz over the paper's 200 s and at 1 kHz over its first 50 s (50 000
// steps; the whole 200 s at 1 kHz took ~57 s per preset, 4 min of the suite), once through
// `deploy/hil run --clock lockstep` (plant_sim and controller as processes over Fast DDS) and once
// through `adcs_sim --rate-hz`, both with the same --duration. The trajectory CSVs are equal byte
// for byte, and so is every metric but wall time. The 100 Hz nominal case of
// pd_beta_smc_modified is deploy/run.sh's default job.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <ostream>
#include <string>
#include <vector>

#include "child_process.h"

namespace adcs::rigtest {
namespace {

struct Case {
  const char* preset;
  int rate_hz;
  int domain;
};

// Every row the plant keeps at 0.01 s: 20001 rows of 200 s, 5001 of 50 s.
constexpr const char* kCsvEvery_s = "0.01";
std::string Duration_s(int rate_hz) { return rate_hz < 1000 ? "200" : "50"; }
int Rows(int rate_hz) { return rate_hz < 1000 ? 20001 : 5001; }

// For gtest's and ctest's test names: "pd_smc at 100 Hz", not the bytes of the struct.
void PrintTo(const Case& c, std::ostream* os) { *os << c.preset << " at " << c.rate_hz << " Hz"; }

class LockstepPresetTest : public ::testing::TestWithParam<Case> {};

TEST_P(LockstepPresetTest, RigInLockstepEqualsAdcsSimByteForByte) {
  const Case& c = GetParam();
  const std::string dir =
      FreshDir(std::string("lockstep_") + c.preset + "_" + std::to_string(c.rate_hz));
  const std::string scenario = SourcePath("deploy/scenarios/nominal.yaml");
  const std::string preset = SourcePath(std::string("deploy/controllers/") + c.preset + ".yaml");
  const std::string rate = std::to_string(c.rate_hz);

  // GIVEN the offline simulator's run of the preset at the rate
  ChildProcess sim({BinPath("adcs_sim"), "--scenario", scenario, "--controller", preset,
                    "--rate-hz", rate, "--duration", Duration_s(c.rate_hz), "--csv",
                    dir + "/offline.csv", "--csv-every", kCsvEvery_s, "--metrics",
                    dir + "/offline_metrics.json"},
                   dir + "/adcs_sim.log");
  ASSERT_EQ(sim.Wait(std::chrono::seconds(120)), 0) << sim.Log();

  // WHEN the rig runs the same in lockstep
  ChildProcess hil({SourcePath("deploy/hil"), "run", "--scenario", scenario, "--controller", preset,
                    "--clock", "lockstep", "--rate-hz", rate, "--duration", Duration_s(c.rate_hz),
                    "--csv-every", kCsvEvery_s,
                    "--domain", std::to_string(c.domain), "--out", dir, "--build-dir",
                    ADCS_BIN_DIR},
                   dir + "/hil.log");
  ASSERT_EQ(hil.Wait(std::chrono::seconds(280)), 0) << hil.Log();
  const std::string run = RunFolderOf(hil.Log());
  ASSERT_FALSE(run.empty()) << hil.Log();

  // THEN the trajectories are the same bytes
  const std::string rig_csv = ReadFile(run + "/trajectory.csv");
  const std::string offline_csv = ReadFile(dir + "/offline.csv");
  EXPECT_EQ(std::count(rig_csv.begin(), rig_csv.end(), '\n'), Rows(c.rate_hz));
  EXPECT_TRUE(rig_csv == offline_csv) << "the rig's trajectory differs from adcs_sim's: diff "
                                      << run << "/trajectory.csv " << dir << "/offline.csv";
  // and every metric is the same number (or did not happen, for the same reason)
  EXPECT_EQ(ComparableMetrics(run + "/metrics.json"),
            ComparableMetrics(dir + "/offline_metrics.json"));
}

std::string Name(const ::testing::TestParamInfo<Case>& info) {
  return std::string(info.param.preset) + "_" + std::to_string(info.param.rate_hz) + "Hz";
}

// One DDS domain per case (201..216), so ctest -j runs them side by side.
INSTANTIATE_TEST_SUITE_P(
    EveryPreset, LockstepPresetTest,
    ::testing::Values(Case{"pd_smc", 100, 201}, Case{"pd_smc", 1000, 202},
                      Case{"pd_smc_sat", 100, 203}, Case{"pd_smc_sat", 1000, 204},
                      Case{"pd_smc_modified", 100, 205}, Case{"pd_smc_modified", 1000, 206},
                      Case{"pd_smc_modified_sat", 100, 207},
                      Case{"pd_smc_modified_sat", 1000, 208},
                      Case{"pd_beta_smc", 100, 209}, Case{"pd_beta_smc", 1000, 210},
                      Case{"pd_beta_smc_sat", 100, 211}, Case{"pd_beta_smc_sat", 1000, 212},
                      Case{"pd_beta_smc_modified", 100, 213},
                      Case{"pd_beta_smc_modified", 1000, 214},
                      Case{"pd_beta_smc_modified_sat", 100, 215},
                      Case{"pd_beta_smc_modified_sat", 1000, 216}),
    Name);

}  // namespace
}  // namespace adcs::rigtest
