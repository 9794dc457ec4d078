#include "adcs/monitor/loop_clocks.h"

#include <algorithm>

namespace adcs::monitor {

void LoopClocks::Observe(const ReceiptEvent& r) noexcept {
  if (r.sensor_seq == 0 || r.sensor_rx_mono_ns == 0) {
    ++incomplete_;
    return;
  }
  const std::int64_t t1 = r.sensor_mono_ns, t2 = r.sensor_rx_mono_ns;
  const std::int64_t t3 = r.command_mono_ns, t4 = r.receipt_mono_ns;
  round_trip_.Record(t4 - t1);
  dwell_.Record(t3 - t2);
  network_.Record((t4 - t1) - (t3 - t2));
  const std::int64_t lo = t3 - t4, hi = t2 - t1;
  if (receipts_ == 0) {
    lo_ns_ = lo;
    hi_ns_ = hi;
  } else if (std::max(lo_ns_, lo) > std::min(hi_ns_, hi)) {
    ++restarts_;
    lo_ns_ = lo;
    hi_ns_ = hi;
  } else {
    lo_ns_ = std::max(lo_ns_, lo);
    hi_ns_ = std::min(hi_ns_, hi);
  }
  ++receipts_;
  switch (basis_) {
    case ClockBasis::kSameHost:
      plant_to_controller_.Record(t2 - t1);
      controller_to_plant_.Record(t4 - t3);
      break;
    case ClockBasis::kSynchronised: {
      const std::int64_t t2_real = r.command_real_ns - (t3 - t2);  // the controller's two clocks
      plant_to_controller_.Record(t2_real - r.sensor_real_ns);
      controller_to_plant_.Record(r.receipt_real_ns - r.command_real_ns);
      break;
    }
    case ClockBasis::kEstimated:
    case ClockBasis::kNone:  // not constructed so: kEstimated
      if (receipts_ >= kSettleReceipts) {
        plant_to_controller_.Record(t2 - t1 - offset_ns());
        controller_to_plant_.Record(t4 - t3 + offset_ns());
      }
      break;
  }
}

bool LoopClocks::OneWayComparable(const LogHistogram& leg) const noexcept {
  if (basis_ == ClockBasis::kSameHost || basis_ == ClockBasis::kSynchronised) return true;
  return leg.count() > 0 && offset_uncertainty_ns() <= leg.Percentile(0.5);
}

}  // namespace adcs::monitor
