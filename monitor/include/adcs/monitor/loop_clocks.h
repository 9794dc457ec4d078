#pragma once
/// @file
/// The loop's clocks across hosts, from the plant's command receipts (adcs/command_receipt,
/// idl/TOPICS.md "Clocks across hosts"). Each receipt carries one round trip's four instants:
/// t1 the sensor instant and t4 the command's arrival (plant's CLOCK_MONOTONIC), t2 the
/// sample's arrival and t3 the command (controller's CLOCK_MONOTONIC). Exactly:
///  - round trip        = t4 − t1 (one clock: always comparable);
///  - controller dwell  = t3 − t2 (one clock);
///  - network           = round trip − dwell (both legs together);
///  - offset θ of the controller's clock from the plant's: every receipt bounds it to
///    [t3 − t4, t2 − t1] (each leg takes ≥ 0); the intersection over the receipts gives the
///    estimate (its middle) and the uncertainty (half its width), NTP's four-timestamp method.
///    An empty intersection (a clock stepped or drifted by more than the bound) restarts it
///    from the receipt at hand and is counted;
///  - one-way legs plant → controller = t2 − t1 and controller → plant = t4 − t3: on one host
///    as they are; with synchronised clocks from the CLOCK_REALTIME stamps; otherwise corrected
///    by the estimate, from kSettleReceipts receipts on, and comparable only when the
///    uncertainty is not larger than the leg's median. (Corrected by the interval's middle, a
///    leg is never below the uncertainty: read it as median ± uncertainty.)
/// Fixed memory; Observe never allocates.

#include <cstdint>

#include "adcs/monitor/clock_plan.h"
#include "adcs/monitor/events.h"
#include "adcs/monitor/log_histogram.h"

namespace adcs::monitor {

class LoopClocks {
 public:
  /// Receipts the estimate must have seen before one-way legs are corrected by it.
  static constexpr std::uint64_t kSettleReceipts = 32;

  /// @param basis  how the plant's and the controller's clocks relate (ClockPlan::Between).
  explicit LoopClocks(ClockBasis basis) noexcept
      : basis_(basis == ClockBasis::kNone ? ClockBasis::kEstimated : basis) {}

  void Observe(const ReceiptEvent& receipt) noexcept;

  ClockBasis basis() const noexcept { return basis_; }
  const LogHistogram& round_trip() const noexcept { return round_trip_; }
  const LogHistogram& controller_dwell() const noexcept { return dwell_; }
  const LogHistogram& network() const noexcept { return network_; }
  const LogHistogram& plant_to_controller() const noexcept { return plant_to_controller_; }
  const LogHistogram& controller_to_plant() const noexcept { return controller_to_plant_; }

  /// Receipts used, and those without the four instants (answering nothing, t2 unknown).
  std::uint64_t receipts() const noexcept { return receipts_; }
  std::uint64_t incomplete() const noexcept { return incomplete_; }
  /// Times the offset interval was restarted (see the file comment).
  std::uint64_t offset_restarts() const noexcept { return restarts_; }
  /// The controller's clock minus the plant's [ns], and half the width of its interval [ns].
  /// Meaningful when receipts() > 0.
  std::int64_t offset_ns() const noexcept { return lo_ns_ + (hi_ns_ - lo_ns_) / 2; }
  std::int64_t offset_uncertainty_ns() const noexcept { return (hi_ns_ - lo_ns_) / 2; }
  /// Whether a one-way leg's figures may be read as a latency (see the file comment).
  bool OneWayComparable(const LogHistogram& leg) const noexcept;

 private:
  ClockBasis basis_;
  LogHistogram round_trip_;
  LogHistogram dwell_;
  LogHistogram network_;
  LogHistogram plant_to_controller_;
  LogHistogram controller_to_plant_;
  std::uint64_t receipts_{0};
  std::uint64_t incomplete_{0};
  std::uint64_t restarts_{0};
  std::int64_t lo_ns_{0};
  std::int64_t hi_ns_{0};
};

}  // namespace adcs::monitor
