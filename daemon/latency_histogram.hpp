#pragma once
// Wake-up latency histogram of the real-clock loop: 1 µs bins from 0 to
// kBins - 1 µs plus an overflow bin, the exact maximum, the mean, and
// percentiles, as cyclictest reports them (its -h histogram is also 1 µs
// bins), so that the two can be compared bin for bin. The storage is
// allocated once at construction; add() allocates nothing, locks nothing.
#include <algorithm>
#include <cstdint>
#include <vector>

namespace cmracd::daemon {

class LatencyHistogram {
 public:
  static constexpr std::int64_t kBins = 10000;  // 0 .. 9999 µs; later wake-ups go to the overflow bin
  static constexpr std::int64_t kOverflowBin = -1;  // percentile_us() when q falls in the overflow bin

  LatencyHistogram() : counts_(static_cast<std::size_t>(kBins), 0) {}

  void add(std::int64_t latency_ns) {
    // A wake-up before the deadline (clock granularity) counts as 0.
    const std::int64_t us = std::max<std::int64_t>(latency_ns, 0) / 1000;
    if (us < kBins)
      ++counts_[static_cast<std::size_t>(us)];
    else
      ++overflow_;
    ++samples_;
    sum_ns_ += static_cast<double>(latency_ns);
    max_ns_ = std::max(max_ns_, latency_ns);
  }

  std::uint64_t samples() const { return samples_; }
  std::uint64_t overflow() const { return overflow_; }
  std::int64_t max_ns() const { return max_ns_; }
  double mean_ns() const { return samples_ ? sum_ns_ / static_cast<double>(samples_) : 0.0; }
  std::uint64_t count(std::int64_t bin_us) const { return counts_.at(static_cast<std::size_t>(bin_us)); }

  // The smallest bin b (µs) with at least q of the samples at or below b's
  // upper edge: the latency is < b + 1 µs for a fraction q of the ticks.
  // kOverflowBin when q falls in the overflow bin (>= kBins µs), which
  // callers must name, never print as a bin; 0 without samples (check
  // samples() first: the summary prints null then).
  std::int64_t percentile_us(double q) const {
    if (samples_ == 0) return 0;
    const double need = q * static_cast<double>(samples_);
    std::uint64_t seen = 0;
    for (std::int64_t b = 0; b < kBins; ++b) {
      seen += counts_[static_cast<std::size_t>(b)];
      if (static_cast<double>(seen) >= need) return b;
    }
    return kOverflowBin;
  }

 private:
  std::vector<std::uint64_t> counts_;
  std::uint64_t overflow_ = 0, samples_ = 0;
  double sum_ns_ = 0.0;
  std::int64_t max_ns_ = 0;
};

}  // namespace cmracd::daemon
