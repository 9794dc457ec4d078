#include "adcs/wheel/core/command_watchdog.h"

#include <gtest/gtest.h>

namespace adcs::wheel {
namespace {

constexpr std::int64_t kDeadline_ns = 50'000'000;

TEST(CommandWatchdogTest, StartsExpired) {
  // GIVEN a new watchdog WHEN no command ever arrived THEN it is expired, with no trip counted
  CommandWatchdog w(kDeadline_ns);
  EXPECT_TRUE(w.Expired(0));
  EXPECT_TRUE(w.Expired(kDeadline_ns * 10));
  EXPECT_EQ(w.trips(), 0U);
}

TEST(CommandWatchdogTest, ExpiresJustAfterDeadlineAndRecovers) {
  // GIVEN a command at t = 1 s
  CommandWatchdog w(kDeadline_ns);
  const std::int64_t t0 = 1'000'000'000;
  w.Feed(t0);
  // THEN healthy up to and at the deadline, expired 1 ns later, one trip
  EXPECT_FALSE(w.Expired(t0));
  EXPECT_FALSE(w.Expired(t0 + kDeadline_ns));
  EXPECT_TRUE(w.Expired(t0 + kDeadline_ns + 1));
  EXPECT_TRUE(w.Expired(t0 + 2 * kDeadline_ns));
  EXPECT_EQ(w.trips(), 1U);
  // WHEN commands return THEN healthy again and one recovery
  w.Feed(t0 + 3 * kDeadline_ns);
  EXPECT_FALSE(w.Expired(t0 + 3 * kDeadline_ns));
  EXPECT_EQ(w.recoveries(), 1U);
}

}  // namespace
}  // namespace adcs::wheel
