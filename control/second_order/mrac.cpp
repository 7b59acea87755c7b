#include "control/second_order/mrac.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cmracd::control {

namespace {

template <bool HasOffset>
const MracSecondOrderConfig<HasOffset>& validated(const MracSecondOrderConfig<HasOffset>& c) {
  const std::string who = "MRAC-2 config";
  validate_common(who, c.form, c.reference_model, c.plant.gain_sign, c.scaling, c.theta0);
  if (c.form == AdaptationForm::seed) {
    validate(c.seed, who);
    return c;
  }
  validate(c.robust, rho_sign(c.reference_model, c.plant.gain_sign), who);
  if (!(c.gamma_rho >= 0.0 && c.gamma_rho < 2.0))
    throw std::invalid_argument(who + ": gamma_rho must be in [0, 2) (stability of the augmented-error law), got " +
                                std::to_string(c.gamma_rho));
  const double mag = rho_sign(c.reference_model, c.plant.gain_sign) * c.rho0;
  if (!(mag >= c.robust.rho_min && mag <= c.robust.rho_max))
    throw std::invalid_argument(who + ": rho0 must lie in sgn(k_p / k_m) * [robust.rho_min, robust.rho_max], got " +
                                std::to_string(c.rho0));
  if (!c.robust.bounds.contains(c.theta0)) throw std::invalid_argument(who + ": theta0 must lie inside robust.bounds");
  return c;
}

}  // namespace

template <bool HasOffset>
MracSecondOrder<HasOffset>::MracSecondOrder(const Config& config)
    : config_(validated(config)),
      units_(PerUnit::for_form(config.form, config.scaling)),
      signals_(config.reference_model),
      rho_sign_(rho_sign(config.reference_model, config.plant.gain_sign)) {
  // Leakage towards the start (the default): theta0 is what the profile vouches for.
  if (config_.robust.leakage_towards_start) config_.robust.leakage.prior = config_.theta0;
}

template <bool HasOffset>
typename MracSecondOrder<HasOffset>::State MracSecondOrder<HasOffset>::initial_state(double y0, double u0,
                                                                                       double) const {
  State s;
  s.theta = config_.theta0;
  s.rho = config_.rho0;
  s.signals = signals_.steady_state(units_.output(y0), units_.input(u0));  // y_m(0) = y0: bumpless
  s.telemetry.ym = y0;
  s.telemetry.u = u0;
  copy_to(s.telemetry.theta, s.telemetry.n_theta, s.theta);
  return s;
}

template <bool HasOffset>
double MracSecondOrder<HasOffset>::step(State& s, const ControlInput& in) const {
  ++s.ticks;
  // A non-finite input would poison every filter for good: hold the last command.
  if (!inputs_finite(in)) {
    s.telemetry.flags = kInputRejected;
    return s.telemetry.u;
  }
  return config_.form == AdaptationForm::seed ? step_seed(s, in) : step_robust(s, in);
}

// Seed form, eq. (2.9)-(2.13) and (2.52), engineering units, per tick.
template <bool HasOffset>
double MracSecondOrder<HasOffset>::step_seed(State& s, const ControlInput& in) const {
  signals_.advance(s.signals, in.u_applied_prev);
  const Theta varpi = signals_.varpi(s.signals, in.r, in.y);
  const double ym = Signals::y_m(s.signals);
  const double e_c = in.y - ym;  // (2.18)
  std::uint32_t flags = 0;
  if (!in.adaptation_enabled) {
    flags |= kFrozenExternal;
  } else {
    flags |= seed_mrac_step(config_.seed, config_.plant.gain_sign, e_c, varpi, s.theta);
    if ((flags & kInDeadZone) == 0) ++s.updates;
  }
  const double u = s.theta.dot(varpi);  // (2.9)
  Signals::store(s.signals, varpi, in.y);
  finish(s, u, in.y, ym, e_c, flags);
  return u;
}

// Robust form: per unit, augmented error on block averages of M ticks.
template <bool HasOffset>
double MracSecondOrder<HasOffset>::step_robust(State& s, const ControlInput& in) const {
  const auto& rc = config_.robust;
  const double y = units_.output(in.y), r = units_.output(in.r), u_prev = units_.input(in.u_applied_prev);
  signals_.advance(s.signals, u_prev);
  const Theta varpi = signals_.varpi(s.signals, r, y);
  const Theta zeta = signals_.zeta(s.signals);
  const double ym = Signals::y_m(s.signals);
  std::uint32_t flags = 0;
  if (!in.adaptation_enabled) flags |= kFrozenExternal;
  if (in.actuator_limited_prev && rc.saturation == SaturationHandling::freeze) flags |= kFrozenSaturation;
  s.block.add(y - ym, zeta, Signals::u_f(s.signals), in.actuator_limited_prev, !in.adaptation_enabled);
  double eps = s.telemetry.adaptation_error;
  if (s.block.count >= rc.adaptation_period_ticks) {
    const double inv = 1.0 / s.block.count;
    const Theta z = s.block.zeta * inv;
    const AugmentedError a = augmented_error(s.block.e * inv, z, s.block.u_f * inv, s.theta, s.rho);
    eps = a.eps;
    if (s.block.held) {
      flags |= kFrozenExternal;
    } else if (s.block.limited && rc.saturation == SaturationHandling::freeze) {
      flags |= kFrozenSaturation;
    } else {
      const std::uint32_t f = direct_step(rc, rho_sign_, a, z, s.theta);
      flags |= f;
      if (f == 0) {
        s.rho += config_.gamma_rho * a.eps * a.xi / a.m2;
        if (project_rho(s.rho, rho_sign_, rc.rho_min, rc.rho_max)) flags |= kProjected;
        if (rc.bounds.project(s.theta)) flags |= kProjected;
        ++s.updates;
      }
    }
    s.block.reset();
  }
  const double u = s.theta.dot(varpi);
  Signals::store(s.signals, varpi, y);
  finish(s, u, y, ym, eps, flags);
  return units_.input_to_engineering(u);
}

template <bool HasOffset>
void MracSecondOrder<HasOffset>::finish(State& s, double u_work, double y_work, double ym_work, double eps,
                                        std::uint32_t flags) const {
  ControlTelemetry& t = s.telemetry;
  t.u = units_.input_to_engineering(u_work);
  t.ym = units_.output_to_engineering(ym_work);
  t.e_c = units_.error_to_engineering(y_work - ym_work);
  t.e_i = 0.0;
  t.adaptation_error = eps;
  copy_to(t.theta, t.n_theta, s.theta);
  t.n_estimates = 0;
  t.n_closed_loop_errors = 0;
  t.flags = flags;
}

template <bool HasOffset>
TelemetryColumns MracSecondOrder<HasOffset>::telemetry_columns() {
  if constexpr (HasOffset) return {{"k", "theta1", "theta2", "theta0", "d"}, {}, {}};
  else return {{"k", "theta1", "theta2", "theta0"}, {}, {}};
}

template class MracSecondOrder<false>;
template class MracSecondOrder<true>;

}  // namespace cmracd::control
