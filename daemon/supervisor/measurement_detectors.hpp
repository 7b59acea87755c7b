#pragma once
// The measurement detectors that need memory (docs/supervisor.md): rate of
// change and stuck. Non-finite, lost and out-of-range need none and are
// evaluated in the supervisor. Fixed-size state, O(1) per tick.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace cmracd::daemon::supervisor {

// |dy/dt| between consecutive fresh samples beyond a physical limit: a
// broken wire or a loose connector jumps, a plant does not.
class RateDetector {
 public:
  explicit RateDetector(double max_rate_per_s = std::numeric_limits<double>::infinity()) : max_rate_(max_rate_per_s) {}
  // True when this fresh sample moved faster than the limit from the last one.
  bool update(double t_s, double y, bool fresh) {
    if (!fresh || !std::isfinite(y)) return false;
    const bool have = have_;
    const double dt = t_s - t_prev_, dy = y - y_prev_;
    have_ = true;
    t_prev_ = t_s;
    y_prev_ = y;
    return have && dt > 0.0 && std::abs(dy) > max_rate_ * dt;
  }
  // After a gap the next sample may legitimately be far away.
  void forget() { have_ = false; }

 private:
  double max_rate_;
  double t_prev_ = 0.0, y_prev_ = 0.0;
  bool have_ = false;
};

// A frozen sensor looks healthy to a driver (fresh, finite, in range). Over
// consecutive windows of N ticks: y's standard deviation below a floor while
// the applied actuator value moved more than a threshold means the sensor
// does not follow the plant. The verdict changes at window ends only.
class StuckDetector {
 public:
  StuckDetector() = default;
  StuckDetector(std::int64_t window_ticks, double min_std, double min_actuator_move)
      : window_(std::max<std::int64_t>(window_ticks, 2)), min_std_(min_std), min_move_(min_actuator_move) {}

  bool update(double y, bool fresh, double u_applied) {
    if (fresh && std::isfinite(y)) {
      // Sums of y - y(first) (no division per tick; the shift keeps them
      // small, so the variance does not cancel at a 2000 Nm operating point).
      if (n_ == 0) y0_ = y;
      const double d = y - y0_;
      ++n_;
      sum_ += d;
      sum_sq_ += d * d;
    }
    if (std::isfinite(u_applied)) {
      u_lo_ = std::min(u_lo_, u_applied);
      u_hi_ = std::max(u_hi_, u_applied);
    }
    if (++ticks_ >= window_) {
      // At least half the window must have been fresh samples to judge.
      const bool judged = 2 * n_ >= window_;
      const double n = static_cast<double>(n_);
      const double var = n_ > 1 ? std::max(0.0, (sum_sq_ - sum_ * sum_ / n) / (n - 1.0)) : 0.0;
      stuck_ = judged && std::sqrt(var) < min_std_ && u_hi_ - u_lo_ > min_move_;
      restart();
    }
    return stuck_;
  }
  void forget() {
    restart();
    stuck_ = false;
  }

 private:
  void restart() {
    ticks_ = n_ = 0;
    sum_ = sum_sq_ = 0.0;
    u_lo_ = std::numeric_limits<double>::infinity();
    u_hi_ = -std::numeric_limits<double>::infinity();
  }

  std::int64_t window_ = 2000;
  double min_std_ = 0.0, min_move_ = 0.0;
  std::int64_t ticks_ = 0, n_ = 0;
  double y0_ = 0.0, sum_ = 0.0, sum_sq_ = 0.0;
  double u_lo_ = std::numeric_limits<double>::infinity(), u_hi_ = -std::numeric_limits<double>::infinity();
  bool stuck_ = false;
};

}  // namespace cmracd::daemon::supervisor
