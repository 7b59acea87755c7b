#pragma once
// Control detectors with memory (docs/supervisor.md): the latch-up of an
// adaptive law at an actuator rail, and overruns of the loop. Fixed-size
// state, O(1) per tick.
#include <array>
#include <cmath>
#include <cstdint>

namespace cmracd::daemon::supervisor {

// The actuator held at a rail while a significant error neither shrinks nor
// is being worked off: what a wrong model frozen by the saturation looks like
// (issue 8: the brake's valve latched at 10 V at full load, the torque above
// the model and still rising). Every `ticks` ticks at the rail, the error
// e = y - y_m must have shrunk by `shrink` of its value at the start of that
// stretch, or y must have moved towards y_m by that much (a saturated but
// right-way actuator slewing after a step, whose model is faster than the
// plant: the error plateaus while y climbs), or the loop is latched.
class LatchDetector {
 public:
  LatchDetector() = default;
  LatchDetector(std::int64_t ticks, double min_error, double shrink)
      : need_(ticks < 1 ? 1 : ticks), min_error_(min_error), shrink_(shrink) {}

  bool update(bool at_rail, double error, double y) {
    const double e = std::abs(error);
    if (!at_rail || !std::isfinite(e) || !std::isfinite(y) || e <= min_error_) {
      run_ = 0;
      return false;
    }
    if (run_ == 0) {
      e_start_ = error;
      y_start_ = y;
    }
    if (++run_ < need_) return false;
    const double shrunk = std::abs(e_start_) - e;
    const double towards = (e_start_ > 0.0 ? y_start_ - y : y - y_start_);  // y - y_m < 0: y must rise
    const double needed = shrink_ * std::abs(e_start_);
    run_ = 0;  // judge the next stretch from here
    return shrunk < needed && towards < needed;
  }
  void reset() { run_ = 0; }

 private:
  std::int64_t need_ = 200;
  double min_error_ = 0.0, shrink_ = 0.1;
  std::int64_t run_ = 0;
  double e_start_ = 0.0, y_start_ = 0.0;
};

// Missed deadlines: N in a row, or M within the last W ticks (an exact
// sliding window over the tick numbers of the last M misses). The loop skips
// the deadlines it missed (loop_runner.cpp) and reports how many: a stall of
// 300 ms at 1 ms is 299 missed deadlines in a row, at 0.25 s it is one.
class OverrunDetector {
 public:
  static constexpr int kMaxWindowCount = 64;

  OverrunDetector() = default;
  OverrunDetector(int max_consecutive, int max_in_window, std::int64_t window_ticks)
      : max_consecutive_(max_consecutive < 1 ? 1 : max_consecutive),
        max_in_window_(max_in_window < 1 ? 1 : (max_in_window > kMaxWindowCount ? kMaxWindowCount : max_in_window)),
        window_(window_ticks) {}

  // k: this tick's number; missed: deadlines skipped just before it.
  bool update(std::int64_t k, std::int64_t missed) {
    if (missed <= 0) {
      consecutive_ = 0;
      return false;
    }
    consecutive_ += missed;
    // Only the last M misses matter for the window: ticks k - missed .. k - 1.
    const std::int64_t first = missed > max_in_window_ ? k - max_in_window_ : k - missed;
    for (std::int64_t j = first; j < k; ++j) {
      recent_[static_cast<std::size_t>(next_)] = j;
      next_ = (next_ + 1) % max_in_window_;
      if (seen_ < max_in_window_) ++seen_;
    }
    // With M misses recorded, next_ points at the oldest of them.
    const bool window_full = seen_ == max_in_window_ && k - recent_[static_cast<std::size_t>(next_)] <= window_;
    return consecutive_ >= max_consecutive_ || window_full;
  }

 private:
  std::int64_t max_consecutive_ = 3;
  int max_in_window_ = 10;
  std::int64_t window_ = 1000;
  std::int64_t consecutive_ = 0;
  int next_ = 0, seen_ = 0;
  std::array<std::int64_t, kMaxWindowCount> recent_{};
};

}  // namespace cmracd::daemon::supervisor
