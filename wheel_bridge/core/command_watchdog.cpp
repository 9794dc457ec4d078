#include "adcs/wheel/core/command_watchdog.h"

namespace adcs::wheel {

void CommandWatchdog::Feed(std::int64_t now_ns) noexcept {
  last_feed_ns_ = now_ns;
  fed_ = true;
}

bool CommandWatchdog::Expired(std::int64_t now_ns) noexcept {
  const bool expired = !fed_ || now_ns - last_feed_ns_ > deadline_ns_;
  if (expired && !expired_ && ever_healthy_) ++trips_;
  if (!expired && expired_) {
    if (ever_healthy_) ++recoveries_;
    ever_healthy_ = true;
  }
  expired_ = expired;
  return expired;
}

}  // namespace adcs::wheel
