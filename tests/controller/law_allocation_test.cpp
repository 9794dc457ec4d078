// A control step of every law allocates nothing once the law is built.
#include <gtest/gtest.h>

#include <filesystem>

#include "adcs/control/controller_config.h"
#include "allocation_counter.h"

namespace adcs::control {
namespace {

TEST(LawAllocationTest, UpdateDoesNotAllocate) {
  const std::string dir = std::string(ADCS_SOURCE_DIR) + "/deploy/controllers/";
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const auto law = MakeLaw(LoadControllerConfig(entry.path().string()), Reference{}, 1e-3);
    ControlInput in;
    in.q_IB << 0.5, 0.5, 0.5, 0.5;
    in.w_IB_B << 0.02, -0.07, 0.05;
    const test_support::AllocationCounter allocations;
    for (int k = 0; k < 2000; ++k) {
      const ControlOutput out = law->Update(in);
      in.w_IB_B += 1e-6 * out.body_torque_demand_nm;
    }
    EXPECT_EQ(allocations.count(), 0);
  }
}

}  // namespace
}  // namespace adcs::control
