#include "control/second_order/cmrac.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cmracd::control {

namespace {

const std::string kWho = "CMRAC-2 config";

template <bool HasOffset>
const CmracSecondOrderConfig<HasOffset>& validated(const CmracSecondOrderConfig<HasOffset>& c) {
  validate_common(kWho, c.form, c.reference_model, c.plant.gain_sign, c.scaling, c.theta0);
  if (c.identifier.nk != 1)
    throw std::invalid_argument(kWho + ": identifier.nk must be 1: the plant of eq. 2.27 has one tick of delay, got " +
                                std::to_string(c.identifier.nk));
  if (c.form == AdaptationForm::seed) {
    validate(c.seed, kWho);
    return c;
  }
  validate(c.robust, rho_sign(c.reference_model, c.plant.gain_sign), kWho);
  if (!(c.gamma_indirect > 0.0 && c.gamma_indirect < 2.0))
    throw std::invalid_argument(kWho + ": gamma_indirect must be in (0, 2) (descent of 1/2 |e_cl|^2), got " +
                                std::to_string(c.gamma_indirect));
  if (!(c.b_p0_max > 0.0 && c.b_p0_max < 1.0))
    throw std::invalid_argument(kWho + ": b_p0_max must be in (0, 1): the plant zero is cancelled, got " +
                                std::to_string(c.b_p0_max));
  if (c.freeze_on_lost_excitation && c.identifier.min_excitation_ratio < 0.0)
    throw std::invalid_argument(kWho + ": identifier.min_excitation_ratio must be >= 0");
  return c;
}

template <bool HasOffset>
PlantIdentifier<2, 2, HasOffset> make_identifier(const typename PlantIdentifier<2, 2, HasOffset>::Config& c) {
  try {
    return PlantIdentifier<2, 2, HasOffset>(c);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(kWho + ": identifier: " + e.what());
  }
}

}  // namespace

template <bool HasOffset>
CmracSecondOrder<HasOffset>::CmracSecondOrder(const Config& config)
    : config_(validated(config)),
      units_(PerUnit::for_form(config.form, config.scaling)),
      signals_(config.reference_model),
      identifier_(make_identifier<HasOffset>(config.identifier)),
      rho_sign_(rho_sign(config.reference_model, config.plant.gain_sign)),
      theta_init_(config.theta0) {
  if (config_.start_at_certainty_equivalence) {
    const auto x0 = identifier_.theta(identifier_.initial_state());
    theta_init_ = matching_theta<HasOffset>(plant_from_estimate<HasOffset>(x0), config_.reference_model);
    if (!theta_init_.allFinite())
      throw std::invalid_argument(kWho + ": start_at_certainty_equivalence: the identifier's initial estimate " +
                                  "gives a non-finite theta* (k^_p = 0?)");
  }
  if (config_.form == AdaptationForm::robust) admissible_set_ = build_admissible_set();
  if (config_.form == AdaptationForm::robust && !config_.robust.bounds.contains(theta_init_))
    throw std::invalid_argument(kWho + ": the initial theta (theta0 or the certainty-equivalence theta) must lie " +
                                "inside robust.bounds");
  // Leakage towards the start (the default): the initial theta is what the profile vouches for.
  if (config_.robust.leakage_towards_start) config_.robust.leakage.prior = theta_init_;
}

// x = [-a1, -a2, b1, b2 (, c)]: the stability triangle at pole_radius_max
// (ident/arx_admissible_set.hpp), k^_p = b1 on sgn(k_p)'s side within
// |k_m| [rho_min, rho_max], and the zero b_p0 = b2 / b1 inside
// |b_p0| <= b_p0_max: |b2| <= b_p0_max sgn(k_p) b1, two linear rows.
template <bool HasOffset>
ident::AdmissibleSet<CmracSecondOrder<HasOffset>::kParameters> CmracSecondOrder<HasOffset>::build_admissible_set()
    const {
  const auto& rc = config_.robust;
  if (!(config_.pole_radius_max > 0.0 && config_.pole_radius_max < 1.0))
    throw std::invalid_argument(kWho + ": pole_radius_max must be in (0, 1): the pole estimates are kept stable " +
                                "with a margin, got " + std::to_string(config_.pole_radius_max));
  const double km = std::fabs(config_.reference_model.k_m);
  ident::ArxAdmissibleSpec spec;
  spec.enabled = true;
  spec.pole_radius_max = config_.pole_radius_max;
  spec.gain_sign = config_.plant.gain_sign > 0 ? 1 : -1;
  spec.gain_abs_min = km * rc.rho_min;
  spec.gain_abs_max = km * rc.rho_max;
  ident::AdmissibleSet<kParameters> set = ident::arx_admissible_set<2, 2, HasOffset>(spec);
  typename ident::AdmissibleSet<kParameters>::Row g = ident::AdmissibleSet<kParameters>::Row::Zero();
  const double sc = config_.b_p0_max * config_.plant.gain_sign;
  g(3) = 1.0;
  g(2) = -sc;
  set.add(g, 0.0);
  g(3) = -1.0;
  set.add(g, 0.0);
  // theta0 outside the set (the library default theta0 = 0 has k^_p = 0) is
  // projected into it by the first update, as the bounds always were.
  return set;
}

template <bool HasOffset>
typename CmracSecondOrder<HasOffset>::State CmracSecondOrder<HasOffset>::initial_state(double y0, double u0,
                                                                                         double) const {
  State s;
  s.theta = theta_init_;
  const double y = units_.output(y0), u = units_.input(u0);
  s.signals = signals_.steady_state(y, u);  // y_m(0) = y0: bumpless (docs section 4)
  s.identifier = identifier_.initial_state(y, u);
  // Instrument history in equilibrium too: external instruments are (y_m, r), with
  // the reference the model's past was fed (y0 / W_m(1)).
  const typename Identifier::Instruments::Regressor instrument_regressor(config_.identifier.nk);
  const bool external = config_.identifier.instruments.source == ident::InstrumentSource::external;
  s.identifier.instruments.history =
      external ? instrument_regressor.steady_history(Signals::y_m(s.signals), s.signals.varpi_prev(0))
               : instrument_regressor.steady_history(y, u);
  const auto p = plant_from_estimate<HasOffset>(identifier_.theta(s.identifier));
  s.rho = p.k_p / config_.reference_model.k_m;
  s.e_cl = closed_loop_errors<HasOffset>(s.theta, p, config_.reference_model);
  s.telemetry.u = u0;
  s.telemetry.ym = y0;
  copy_to(s.telemetry.theta, s.telemetry.n_theta, s.theta);
  copy_to(s.telemetry.estimates, s.telemetry.n_estimates, identifier_.theta(s.identifier));
  return s;
}

template <bool HasOffset>
double CmracSecondOrder<HasOffset>::step(State& s, const ControlInput& in) const {
  ++s.ticks;
  if (!inputs_finite(in)) {
    s.telemetry.flags = kInputRejected;
    return s.telemetry.u;
  }
  return config_.form == AdaptationForm::seed ? step_seed(s, in) : step_robust(s, in);
}

// Seed form: (2.29)-(2.43) per tick in engineering units.
template <bool HasOffset>
double CmracSecondOrder<HasOffset>::step_seed(State& s, const ControlInput& in) const {
  const auto& m = config_.reference_model;
  // 1. u(t-1) into the identifier's history (with y_m(t-1), r(t-1) as RIV's external instruments) and the filters.
  identifier_.push(s.identifier, s.signals.y_prev, in.u_applied_prev, Signals::y_m(s.signals), s.signals.varpi_prev(0));
  signals_.advance(s.signals, in.u_applied_prev);
  const Theta varpi = signals_.varpi(s.signals, in.r, in.y);
  const Theta zeta = signals_.zeta(s.signals);  // omega_bar
  const double ym = Signals::y_m(s.signals);
  const double e_c = in.y - ym;  // (2.30)
  std::uint32_t flags = 0;
  s.telemetry.indirect = IndirectStep::not_due;
  if (!in.adaptation_enabled) {
    flags |= kFrozenExternal;
  } else {
    const ident::UpdateResult res = identifier_.update(s.identifier, in.y);
    if (res.status != ident::UpdateStatus::applied) flags |= kIdentifierSkipped;
    if (std::isfinite(res.prediction_error)) s.e_i = -res.prediction_error;  // (2.31): e_i = y_i - y
    Theta& x = identifier_.theta(s.identifier);
    const auto p = plant_from_estimate<HasOffset>(x);
    s.e_cl = closed_loop_errors<HasOffset>(s.theta, p, m);  // (2.32)-(2.35) at the estimates
    s.n_c = 1.0 + zeta.squaredNorm();
    s.n_i = seed_n_i(p.b_p0 - m.b_m0, zeta, Signals::u_f(s.signals));
    const bool usable = s.e_cl.allFinite();
    if (!usable) flags |= kIndirectSkipped;  // k^_p = 0: b^_p0 undefined, the e_cl terms are dropped
    s.telemetry.indirect = usable ? IndirectStep::taken : IndirectStep::skipped_nonfinite;
    const Theta theta_before = s.theta;
    flags |= seed_cmrac_step(config_.seed, config_.plant.gain_sign, m.k_m, e_c, zeta, usable ? s.e_cl : Theta::Zero().eval(),
                             s.theta);
    ++s.updates;
    if (config_.seed.gamma_couple > 0.0 && usable) {
      // (2.36)-(2.39): the estimates descend 1/2 |e_cl|^2 as well.
      const Theta dx = config_.seed.gamma_couple *
                       closed_loop_error_arx_jacobian<HasOffset>(theta_before, x, m).transpose() * s.e_cl;
      if (dx.allFinite()) x -= dx;
    }
  }
  const double u = s.theta.dot(varpi);  // (2.29)
  Signals::store(s.signals, varpi, in.y);
  finish(s, u, in.y, ym, s.e_i, e_c, flags);
  return u;
}

template <bool HasOffset>
double CmracSecondOrder<HasOffset>::step_robust(State& s, const ControlInput& in) const {
  const auto& rc = config_.robust;
  const double y = units_.output(in.y), r = units_.output(in.r), u_prev = units_.input(in.u_applied_prev);
  identifier_.push(s.identifier, s.signals.y_prev, u_prev, Signals::y_m(s.signals), s.signals.varpi_prev(0));
  signals_.advance(s.signals, u_prev);
  const Theta varpi = signals_.varpi(s.signals, r, y);
  const double ym = Signals::y_m(s.signals);
  std::uint32_t flags = 0;
  if (!in.adaptation_enabled) flags |= kFrozenExternal;
  if (in.actuator_limited_prev && rc.saturation == SaturationHandling::freeze) flags |= kFrozenSaturation;
  s.regression.add(identifier_.phi(s.identifier), identifier_.instrument(s.identifier), y);
  s.block.add(y - ym, signals_.zeta(s.signals), Signals::u_f(s.signals), in.actuator_limited_prev,
              !in.adaptation_enabled);
  s.telemetry.indirect = IndirectStep::not_due;
  if (s.block.count >= rc.adaptation_period_ticks) flags |= robust_update(s);
  const double u = s.theta.dot(varpi);
  Signals::store(s.signals, varpi, y);
  finish(s, u, y, ym, s.e_i, s.eps, flags);
  return units_.input_to_engineering(u);
}

// Once per block: identifier on the averaged regression, then direct + indirect steps.
// What may run (one rule with the first order, docs section 4 "Scopes"):
//   identifier        always: it is told the applied u, so saturation and an operator
//                     freeze do not make its data wrong (issue 10: a wrong model must
//                     not be frozen in exactly when the loop is in trouble);
//   direct step       not while limited (robust.saturation: freeze; the limiter's share of
//                     eps would wind theta up), in the dead zone, frozen or with lost excitation;
//   indirect step     whenever indirect_gate() allows it, also while limited and in the
//                     dead zone; not while frozen or with lost excitation.
template <bool HasOffset>
std::uint32_t CmracSecondOrder<HasOffset>::robust_update(State& s) const {
  const auto& rc = config_.robust;
  const auto& m = config_.reference_model;
  std::uint32_t flags = 0;
  const double inv = 1.0 / s.block.count;
  // A held block (adaptation disabled on some tick: the operator's freeze, or
  // the supervisor's refill after a gap, whose regressors span the gap) does
  // not reach the identifier: its data are not the plant's (issue 8: a 0.5 s
  // dropout collapsed the gain estimate by 95 %). A limited one does.
  if (!s.block.held) {
    const auto alarms_before = identifier_.change(s.identifier).alarms;
    const ident::UpdateResult res = identifier_.update_regression(s.identifier, s.regression.phi * inv,
                                                                  s.regression.v * inv, s.regression.y * inv);
    if (res.status != ident::UpdateStatus::applied) flags |= kIdentifierSkipped;
    if (identifier_.change(s.identifier).alarms != alarms_before) flags |= kPlantChangeDetected;
    if (std::isfinite(res.prediction_error)) s.e_i = -res.prediction_error;
  }
  // The estimates onto their admissible set (build_admissible_set(), project_estimate()).
  const bool at_bound = project_estimate(s);
  if (at_bound) flags |= kProjected;
  const auto p = plant_from_estimate<HasOffset>(identifier_.theta(s.identifier));
  s.rho = p.k_p / m.k_m;  // within sgn * [rho_min, rho_max] after the projection
  s.e_cl = closed_loop_errors<HasOffset>(s.theta, p, m);
  const Theta z = s.block.zeta * inv;
  const AugmentedError a = augmented_error(s.block.e * inv, z, s.block.u_f * inv, s.theta, s.rho);
  s.eps = a.eps;
  const bool held = s.block.held, limited = s.block.limited;
  const bool excitation_lost = config_.freeze_on_lost_excitation && identifier_.excitation_lost(s.identifier);
  s.block.reset();
  s.regression.reset();
  if (held || excitation_lost) {
    flags |= held ? kFrozenExternal : kFrozenExcitation;
    return flags;  // telemetry.indirect stays not_due
  }
  if (limited && rc.saturation == SaturationHandling::freeze) {
    flags |= kFrozenSaturation;
  } else {
    flags |= direct_step(rc, rho_sign_, a, z, s.theta);
  }
  // The indirect step descends from where the direct step left theta.
  const IndirectStep gate = indirect_gate(s, p, at_bound);
  s.telemetry.indirect = gate;
  if (gate == IndirectStep::taken) {
    indirect_step(config_.gamma_indirect, closed_loop_errors<HasOffset>(s.theta, p, m),
                  closed_loop_error_gradient<HasOffset>(p, m), s.theta);
  } else {
    flags |= kIndirectSkipped;
  }
  if (rc.bounds.project(s.theta)) flags |= kProjected;
  ++s.updates;
  return flags;
}

// Whether the certainty-equivalence pull may act on this update (the first order's
// rule, control/first_order/cmrac.cpp usable()): not from an estimate held on the
// boundary of its admissible set (the data then say something the set forbids, and
// the step would pull theta to the bound's theta*: issue 10, first order), not
// towards a theta* outside the box, not on non-finite values, and not while the
// identifier re-forms its estimate after a detected plant change (trusted()).
template <bool HasOffset>
IndirectStep CmracSecondOrder<HasOffset>::indirect_gate(const State& s, const ident::SecondOrderPlant& p,
                                                        bool at_bound) const {
  const auto& m = config_.reference_model;
  const Theta grad = closed_loop_error_gradient<HasOffset>(p, m);
  if (!s.theta.allFinite() || !grad.allFinite() || !(grad.array() != 0.0).all()) return IndirectStep::skipped_nonfinite;
  const Theta ce = matching_theta<HasOffset>(p, m);
  if (!ce.allFinite()) return IndirectStep::skipped_nonfinite;
  if (!identifier_.trusted(s.identifier)) return IndirectStep::skipped_untrusted;
  if (at_bound) return IndirectStep::skipped_at_bound;
  if (!config_.robust.bounds.contains(ce)) return IndirectStep::skipped_outside;
  return IndirectStep::taken;
}

// The admissible set of the estimates: k^_p onto sgn(k_p) |k_m| [rho_min, rho_max]
// (away from zero, on its known side) and |b^_p0| <= b_p0_max < 1, so that the
// cancelled zero is stable (spec: needs |b_p0| < 1). True if an estimate was moved.
template <bool HasOffset>
bool CmracSecondOrder<HasOffset>::project_estimate(State& s) const {
  // Onto the admissible set in the metric of P^-1 (all entries move, by their
  // correlation with those that left the set): stable poles with a margin,
  // k^_p in sgn(k_p) |k_m| [rho_min, rho_max], |b^_p0| <= b_p0_max < 1.
  Theta& x = identifier_.theta(s.identifier);
  const ident::ProjectionResult r = identifier_.project(s.identifier, admissible_set_);
  if (r.projected && r.exact) return true;
  // Inside, or the solver gave up (its iteration cap): the gain and the zero
  // clipped one at a time, so that they are on their known side at least.
  const auto& rc = config_.robust;
  const double km = std::fabs(config_.reference_model.k_m);
  const double lo = km * rc.rho_min, hi = km * rc.rho_max;
  bool moved = r.projected;
  const double mag = config_.plant.gain_sign * x(2);
  if (!(mag >= lo)) {
    x(2) = config_.plant.gain_sign * lo;
    moved = true;
  } else if (mag > hi) {
    x(2) = config_.plant.gain_sign * hi;
    moved = true;
  }
  const double bound = config_.b_p0_max * std::fabs(x(2));
  if (std::fabs(x(3)) > bound || !std::isfinite(x(3))) {
    x(3) = std::isfinite(x(3)) ? std::copysign(bound, x(3)) : 0.0;
    moved = true;
  }
  return moved;
}

template <bool HasOffset>
void CmracSecondOrder<HasOffset>::finish(State& s, double u_work, double y_work, double ym_work, double e_i,
                                         double eps, std::uint32_t flags) const {
  ControlTelemetry& t = s.telemetry;
  t.u = units_.input_to_engineering(u_work);
  t.ym = units_.output_to_engineering(ym_work);
  t.e_c = units_.error_to_engineering(y_work - ym_work);
  t.e_i = units_.error_to_engineering(e_i);
  t.adaptation_error = eps;
  copy_to(t.theta, t.n_theta, s.theta);
  copy_to(t.estimates, t.n_estimates, identifier_.theta(s.identifier));
  copy_to(t.closed_loop_errors, t.n_closed_loop_errors, s.e_cl);
  t.flags = flags;
}

template <bool HasOffset>
TelemetryColumns CmracSecondOrder<HasOffset>::telemetry_columns() {
  if constexpr (HasOffset)
    return {{"k", "theta1", "theta2", "theta0", "d"},
            {"est_neg_a_p1", "est_neg_a_p2", "est_k_p", "est_k_p_b_p0", "est_c"},
            {"e_k", "e_theta1", "e_theta2", "e_theta0", "e_d"}};
  else
    return {{"k", "theta1", "theta2", "theta0"},
            {"est_neg_a_p1", "est_neg_a_p2", "est_k_p", "est_k_p_b_p0"},
            {"e_k", "e_theta1", "e_theta2", "e_theta0"}};
}

template class CmracSecondOrder<false>;
template class CmracSecondOrder<true>;

}  // namespace cmracd::control
