#pragma once
// First-order reference prefilter of seed §5.1.1: smooths steps of the
// set-point so the closed loop is not over-excited. Unity DC gain.
#include <cmath>
#include <stdexcept>

namespace cmracd::control {

struct PrefilterConfig {
  double time_constant_s = 0.0;  // 0 disables (r passes through)
  double period_s = 1.0;
};

class Prefilter {
 public:
  explicit Prefilter(const PrefilterConfig& c) : pole_(c.time_constant_s > 0.0 ? std::exp(-c.period_s / c.time_constant_s) : 0.0) {
    if (!(c.time_constant_s >= 0.0) || !(c.period_s > 0.0))
      throw std::invalid_argument("prefilter: time constant must be >= 0 and period > 0");
  }
  struct State {
    double r = 0.0;
  };
  State steady_state(double r) const { return {r}; }
  double step(State& s, double r_raw) const {
    s.r = pole_ * s.r + (1.0 - pole_) * r_raw;
    return s.r;
  }

 private:
  double pole_;
};

}  // namespace cmracd::control
