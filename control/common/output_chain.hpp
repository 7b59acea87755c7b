#pragma once
// The actuator conditioning after the controller (DESIGN.md "output chain"):
// saturation to [u_min, u_max] and a rate limit in units per second. It
// reports what it did, so the controller can freeze adaptation while limited.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cmracd::control {

struct OutputChainConfig {
  double u_min = 0.0;
  double u_max = 1.0;
  double rate_limit_per_s = std::numeric_limits<double>::infinity();  // |du/dt| bound
  double period_s = 1.0;

  void validate() const {
    if (!std::isfinite(u_min) || !std::isfinite(u_max) || !(u_max > u_min))
      throw std::invalid_argument("output chain: needs finite u_min < u_max");
    if (!(rate_limit_per_s > 0.0)) throw std::invalid_argument("output chain: rate limit must be > 0");
    if (!(period_s > 0.0)) throw std::invalid_argument("output chain: period must be > 0");
  }
};

struct OutputChainState {
  double u_prev = 0.0;  // value applied last tick
};

struct ConditionedOutput {
  double u = 0.0;  // value to apply
  bool saturated = false;
  bool rate_limited = false;
  bool limited() const { return saturated || rate_limited; }
};

// A non-finite command is replaced by the previous applied value and
// reported as saturated: the chain never passes NaN to an actuator.
inline ConditionedOutput condition(const OutputChainConfig& c, OutputChainState& s, double u_cmd) {
  ConditionedOutput out;
  double u = u_cmd;
  if (!std::isfinite(u)) {
    u = s.u_prev;
    out.saturated = true;
  }
  const double step = c.rate_limit_per_s * c.period_s;
  if (std::isfinite(step)) {
    const double lo = s.u_prev - step, hi = s.u_prev + step;
    if (u < lo || u > hi) {
      u = std::clamp(u, lo, hi);
      out.rate_limited = true;
    }
  }
  if (u < c.u_min || u > c.u_max) {
    u = std::clamp(u, c.u_min, c.u_max);
    out.saturated = true;
  }
  out.u = u;
  s.u_prev = u;
  return out;
}

}  // namespace cmracd::control
