#include "adcs/linkemu/delay_line.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace adcs::linkemu {

DelayLine::DelayLine(const Impairment& impairment, std::size_t capacity_frames,
                     std::uint64_t seed)
    : impairment_(impairment), rng_(seed) {
  const Impairment& i = impairment;
  if (i.delay_ns < 0 || i.jitter_ns < 0 || i.jitter_ns > i.delay_ns) {
    throw std::invalid_argument("delay and jitter must satisfy 0 <= jitter <= delay");
  }
  if (!(i.dup >= 0.0 && i.dup <= 1.0) || !(i.reorder >= 0.0 && i.reorder <= 1.0)) {
    throw std::invalid_argument("dup and reorder are probabilities in [0, 1]");
  }
  if (i.reorder > 0.0 && i.delay_ns == 0) {
    throw std::invalid_argument("reorder needs a delay (the frames not reordered get it)");
  }
  if (capacity_frames == 0 || capacity_frames > (1u << 24)) {
    throw std::invalid_argument("the queue holds 1 .. 16777216 frames");
  }
  pool_.resize(capacity_frames * kSlotBytes);
  length_.resize(capacity_frames);
  free_slots_.reserve(capacity_frames);
  for (std::size_t s = capacity_frames; s-- > 0;) free_slots_.push_back(static_cast<std::uint32_t>(s));
  heap_.reserve(capacity_frames);
}

bool DelayLine::Later(const Entry& a, const Entry& b) noexcept {
  return a.release_ns != b.release_ns ? a.release_ns > b.release_ns : a.arrival > b.arrival;
}

double DelayLine::Uniform01() noexcept {
  return static_cast<double>(rng_() >> 11) * 0x1.0p-53;
}

void DelayLine::Admit(std::span<const std::uint8_t> frame, std::int64_t arrival_ns) noexcept {
  ++counters_.received;
  const std::uint64_t arrival = arrivals_++;
  if (frame.size() > kSlotBytes) {
    ++counters_.dropped_oversize;
    return;
  }
  const bool twice = impairment_.dup > 0.0 && Uniform01() < impairment_.dup;
  Hold(frame, arrival_ns, arrival);
  if (twice) {
    ++counters_.duplicated;
    Hold(frame, arrival_ns, arrival);
  }
}

void DelayLine::Hold(std::span<const std::uint8_t> frame, std::int64_t arrival_ns,
                     std::uint64_t arrival) noexcept {
  // Each copy draws its own fate, as netem's duplicate goes through the qdisc again.
  std::int64_t delay_ns = impairment_.delay_ns;
  if (impairment_.reorder > 0.0 && Uniform01() < impairment_.reorder) {
    delay_ns = 0;
    ++counters_.reordered;
  } else if (impairment_.jitter_ns > 0) {
    const double span_ns = static_cast<double>(2 * impairment_.jitter_ns + 1);
    delay_ns += static_cast<std::int64_t>(Uniform01() * span_ns) - impairment_.jitter_ns;
  }
  if (free_slots_.empty()) {
    ++counters_.dropped_queue_full;
    return;
  }
  if (delay_ns > 0) ++counters_.delayed;
  const std::uint32_t slot = free_slots_.back();
  free_slots_.pop_back();
  std::memcpy(&pool_[slot * kSlotBytes], frame.data(), frame.size());
  length_[slot] = static_cast<std::uint16_t>(frame.size());
  heap_.push_back(Entry{arrival_ns + delay_ns, arrival, slot});  // within the reserved capacity
  std::push_heap(heap_.begin(), heap_.end(), Later);
  counters_.max_queued = std::max<std::uint64_t>(counters_.max_queued, heap_.size());
}

std::int64_t DelayLine::next_release_ns() const noexcept {
  return heap_.empty() ? -1 : heap_.front().release_ns;
}

std::span<const std::uint8_t> DelayLine::Due(std::int64_t now_ns) const noexcept {
  if (heap_.empty() || heap_.front().release_ns > now_ns) return {};
  const Entry& e = heap_.front();
  return {&pool_[e.slot * kSlotBytes], length_[e.slot]};
}

void DelayLine::Pop(bool sent) noexcept {
  if (heap_.empty()) return;
  std::pop_heap(heap_.begin(), heap_.end(), Later);
  const Entry e = heap_.back();
  heap_.pop_back();
  free_slots_.push_back(e.slot);
  if (!sent) {
    ++counters_.send_failed;
    return;
  }
  ++counters_.forwarded;
  if (e.arrival + 1 < newest_sent_) ++counters_.out_of_order;
  newest_sent_ = std::max(newest_sent_, e.arrival + 1);
}

void DelayLine::CountHeldAtExit() noexcept {
  counters_.queued_at_exit += heap_.size();
  while (!heap_.empty()) {
    free_slots_.push_back(heap_.back().slot);
    heap_.pop_back();
  }
}

}  // namespace adcs::linkemu
