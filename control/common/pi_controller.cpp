#include "control/common/pi_controller.hpp"

#include <cmath>

namespace cmracd::control {

PiConfig PiConfig::lambda_tuned(double plant_gain, double tau_s, double dead_time_s, double lambda_s,
                                double period_s) {
  if (plant_gain == 0.0 || !(tau_s > 0.0) || !(dead_time_s >= 0.0) || !(lambda_s > 0.0))
    throw std::invalid_argument("PI lambda tuning: needs gain != 0, tau > 0, dead time >= 0, lambda > 0");
  PiConfig c;
  c.kp = tau_s / (plant_gain * (lambda_s + dead_time_s));
  c.ki_per_s = c.kp / tau_s;
  c.period_s = period_s;
  return c;
}

void PiConfig::validate() const {
  if (!std::isfinite(kp) || !std::isfinite(ki_per_s)) throw std::invalid_argument("PI: kp and ki must be finite");
  if (!(ki_per_s != 0.0 && (kp == 0.0 || (kp > 0.0) == (ki_per_s > 0.0))))
    throw std::invalid_argument("PI: ki must be non-zero and of the same sign as kp");
  if (!(tracking_time_s >= 0.0)) throw std::invalid_argument("PI: tracking_time_s must be >= 0");
  if (!(period_s > 0.0)) throw std::invalid_argument("PI: period_s must be > 0");
  if (reference_order == ReferenceModelOrder::first) first.validate();
  if (reference_order == ReferenceModelOrder::second) second.validate();
}

PiController::PiController(const PiConfig& config) : config_(config) {
  config_.validate();
  tracking_time_s_ = config.tracking_time_s > 0.0 ? config.tracking_time_s
                                                  : std::fabs(config.kp / config.ki_per_s);
  if (!(tracking_time_s_ >= config.period_s))
    throw std::invalid_argument("PI: anti-windup tracking time must be >= the period, or the correction overshoots");
}

PiState PiController::initial_state(double y0, double u0, double) const {
  PiState s;
  s.r_prev = y0;
  s.ym1 = steady_state(config_.first, y0);
  s.ym2 = steady_state(config_.second, y0);
  s.integral = u0;  // e = 0 at equilibrium: the integral carries the whole command
  s.v_prev = u0;
  return s;
}

double PiController::step(PiState& s, const ControlInput& in) const {
  const double t = config_.period_s;
  // Anti-windup: pull the integral towards what the actuator really did.
  s.integral += (t / tracking_time_s_) * (in.u_applied_prev - s.v_prev);
  double ym = in.r;
  switch (config_.reference_order) {
    case ReferenceModelOrder::none: break;
    case ReferenceModelOrder::first: ym = advance(config_.first, s.ym1, s.r_prev); break;
    case ReferenceModelOrder::second: ym = advance(config_.second, s.ym2, s.r_prev); break;
  }
  const double e = ym - in.y;
  const double v = config_.kp * e + s.integral;
  if (in.adaptation_enabled) s.integral += config_.ki_per_s * t * e;  // "freeze" holds the integral
  s.v_prev = v;
  s.r_prev = in.r;

  ControlTelemetry& tm = s.telemetry;
  tm = ControlTelemetry{};
  tm.u = v;
  tm.ym = ym;
  tm.e_c = in.y - ym;
  tm.adaptation_error = tm.e_c;
  tm.theta[0] = config_.kp;
  tm.theta[1] = config_.ki_per_s;
  tm.theta[2] = s.integral;
  tm.n_theta = 3;
  if (!in.adaptation_enabled) tm.flags |= kFrozenExternal;
  if (in.actuator_limited_prev) tm.flags |= kFrozenSaturation;
  return v;
}

}  // namespace cmracd::control
