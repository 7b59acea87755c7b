#include "control/first_order/cmrac.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "control/first_order/detail/identifier_units.hpp"

namespace cmracd::control {

namespace {

[[noreturn]] void reject(const std::string& what) { throw std::invalid_argument("first-order CMRAC: " + what); }

std::string num(double v) { return std::to_string(v); }

// The initial ARX estimate of the configured identifier kind.
template <class IdentifierConfig>
auto initial_estimate(const IdentifierConfig& c) {
  switch (c.kind) {
    case IdentifierKind::rls: return c.rls.theta0;
    case IdentifierKind::riv: return c.riv.theta0;
    case IdentifierKind::sl: break;
  }
  return c.sl.theta0;
}

}  // namespace

template <bool HasOffset>
typename CmracFirstOrder<HasOffset>::Identifier::Config CmracFirstOrder<HasOffset>::identifier_in_law_units(
    const Config& c, const FirstOrderUnits<HasOffset>& u) {
  if (c.law.form == AdaptationForm::seed) return c.identifier;  // raw units
  return identifier_config_to_law<HasOffset>(c.identifier, u);
}

template <bool HasOffset>
CmracFirstOrder<HasOffset>::CmracFirstOrder(const Config& c)
    : config_(c), law_(c.law), identifier_(identifier_in_law_units(c, law_.units())) {
  const auto& units = law_.units();
  b_min_law_ = units.gain(c.law.plant.gain_abs_min);
  b_max_law_ = units.gain(c.law.plant.gain_abs_max);
  theta0_eng_ = c.law.theta0;
  if (c.start_at_certainty_equivalence) {
    const Params arx0 = units.arx_to_law(initial_estimate(c.identifier));
    theta0_eng_ =
        law_.to_engineering(certainty_equivalence<HasOffset>(arx0, c.law.reference_model, law_.model_offset()));
  }
  validate();
  if (law_.robust()) {
    if (!(c.pole_radius_max > 0.0 && c.pole_radius_max < 1.0))
      reject("pole_radius_max must be in (0, 1): the pole estimate is kept stable with a margin, got " +
             num(c.pole_radius_max));
    // What is known of the plant, in law coordinates (the pole is the same in
    // every unit): a stable pole with a margin, b^ on its known side within
    // [gain_abs_min, gain_abs_max]. Refused here if the limits contradict each other.
    ident::ArxAdmissibleSpec spec;
    spec.enabled = true;
    spec.pole_radius_max = c.pole_radius_max;
    spec.gain_sign = law_.sign() > 0 ? 1 : -1;
    spec.gain_abs_min = b_min_law_;
    spec.gain_abs_max = b_max_law_;
    try {
      admissible_set_ = ident::arx_admissible_set<1, 1, HasOffset>(spec);
    } catch (const std::invalid_argument& e) {
      reject(std::string("pole_radius_max / law.plant: ") + e.what());
    }
    const Params arx0 = units.arx_to_law(initial_estimate(c.identifier));
    if (!admissible_set_.contains(arx0, 1e-12 * (1.0 + arx0.cwiseAbs().maxCoeff())))
      reject("identifier theta0 must lie in the admissible set: |theta0[0]| (the pole -a_p) <= pole_radius_max = " +
             num(c.pole_radius_max) + " and theta0[1] (b_p) on plant.gain_sign's side within [gain_abs_min, gain_abs_max]");
  }
}

template <bool HasOffset>
void CmracFirstOrder<HasOffset>::validate() const {
  const Config& c = config_;
  if (c.identifier.nk != 1)
    reject("identifier.nk must be 1: the first-order plant b_p / (z + a_p) of eq. 2.15 has a one-tick delay, got " +
           std::to_string(c.identifier.nk));
  if (!std::isfinite(c.gamma_couple) || !(c.gamma_couple >= 0.0))
    reject("gamma_couple must be finite and >= 0, got " + num(c.gamma_couple));
  const Params arx0 = initial_estimate(c.identifier);
  const double b0 = arx0(1);
  if (c.start_at_certainty_equivalence && !(std::fabs(b0) > 0.0))
    reject("start_at_certainty_equivalence needs the identifier's initial b_p estimate (theta0[1]) to be non-zero");
  if (c.law.form == AdaptationForm::seed) return;

  if (c.gamma_couple != 0.0)
    reject("gamma_couple is the seed form's coupling (eq. 2.22-2.23); the robust form's indirect step replaces it: "
           "set it to 0");
  if (!(c.gamma_indirect > 0.0 && c.gamma_indirect < 2.0))
    reject("gamma_indirect must be in (0, 2): each closed-loop error shrinks by (1 - gamma_indirect) per tick, got " +
           num(c.gamma_indirect));
  const auto& p = c.law.plant;
  if (!std::isfinite(p.gain_abs_min) || !(p.gain_abs_min > 0.0) || !(p.gain_abs_min <= p.gain_abs_max))
    throw RuleViolation("plant.gain_abs_min",
                        "first-order CMRAC: plant.gain_abs_min is required with 0 < gain_abs_min <= gain_abs_max: "
                        "projection keeps b^ on its known side away from zero, got " + num(p.gain_abs_min) +
                        " (gain_abs_max " + num(p.gain_abs_max) + ")");
  const double b0_signed = static_cast<double>(p.gain_sign) * b0;
  if (!(b0_signed >= p.gain_abs_min && b0_signed <= p.gain_abs_max))
    reject("identifier theta0[1] (initial b_p estimate) must have sign plant.gain_sign and magnitude in [gain_abs_min, "
           "gain_abs_max], got " + num(b0));
  if (!theta0_eng_.allFinite() || !c.law.bounds.contains(theta0_eng_))
    reject("the certainty-equivalence start parameters must be finite and lie inside law.bounds");
}

template <bool HasOffset>
typename CmracFirstOrder<HasOffset>::State CmracFirstOrder<HasOffset>::initial_state(double y0, double u0, double) const {
  const auto& units = law_.units();
  State s;
  s.law = law_.initial_state(y0, theta0_eng_);
  s.identifier = identifier_.initial_state(units.output(y0), units.input(u0));
  s.telemetry.ym = y0;
  fill_parameters<HasOffset>(s.telemetry, theta0_eng_);
  return s;
}

template <bool HasOffset>
bool CmracFirstOrder<HasOffset>::project_estimate(State& s) const {
  // The estimate onto the admissible set in the metric of P^-1 (all of its
  // entries move, by their correlation with the ones that left the set).
  const ident::ProjectionResult r = identifier_.project(s.identifier, admissible_set_);
  // b^ exactly inside its bounds: the set's tolerance (and the solver's
  // rounding) can leave it past a bound by ~1e-13, and if the solver gave up
  // (its iteration cap) b^ is at least put on its known side. Inside them
  // this does nothing.
  const bool clipped = project_gain_estimate(s);
  return r.projected || clipped;
}

template <bool HasOffset>
bool CmracFirstOrder<HasOffset>::project_gain_estimate(State& s) const {
  Params& arx = identifier_.theta(s.identifier);
  const double sgn = law_.sign();
  const double magnitude = sgn * arx(1);
  double target = arx(1);
  if (magnitude < b_min_law_) target = sgn * b_min_law_;
  if (magnitude > b_max_law_) target = sgn * b_max_law_;
  if (target == arx(1)) return false;
  // Least-squares estimates are correlated: clipping b^ alone leaves the data
  // unexplained, and the next updates push a^, c^ along P's correlation
  // without end. The projection in the metric of P^-1 (the minimum of
  // (x - theta)^T P^-1 (x - theta) with x_b = target) moves the others by
  // their regression on b^: x = theta + P e_b (target - b^) / P_bb.
  ident::Matrix<kN> p = ident::Matrix<kN>::Identity();
  if (identifier_.kind() == IdentifierKind::rls) p = s.identifier.rls.p;
  if (identifier_.kind() == IdentifierKind::riv) p = 0.5 * (s.identifier.riv.p + s.identifier.riv.p.transpose());
  if (p(1, 1) > 0.0 && p.allFinite()) arx += p.col(1) * ((target - arx(1)) / p(1, 1));
  arx(1) = target;
  return true;
}

// Whether the estimate may enter the certainty-equivalence step, and if not
// why (the run summary counts each reason): not before the warm-up, not from
// an estimate the admissible-set projection had to move (a fit that wanted an
// unstable pole or the wrong gain is not a model to match), and not when the
// matching parameters contradict law.bounds.
template <bool HasOffset>
IndirectStep CmracFirstOrder<HasOffset>::indirect_gate(const State& s, const Params& arx, bool b_at_bound) const {
  if (s.identifier_updates < config_.indirect_warmup_updates) return IndirectStep::skipped_warmup;
  if (!identifier_.trusted(s.identifier)) return IndirectStep::skipped_untrusted;
  if (!arx.allFinite()) return IndirectStep::skipped_nonfinite;
  if (b_at_bound) return IndirectStep::skipped_at_bound;
  const Params ce = law_.to_engineering(
      certainty_equivalence<HasOffset>(arx, law_.config().reference_model, law_.model_offset()));
  if (!ce.allFinite()) return IndirectStep::skipped_nonfinite;
  return law_.config().bounds.contains(ce) ? IndirectStep::taken : IndirectStep::skipped_outside;
}

template <bool HasOffset>
void CmracFirstOrder<HasOffset>::indirect_step(State& s, const Params& arx, std::uint32_t& flags) const {
  // e_theta = a_m - a^ + b^ theta is linear in theta with slope b^: the step
  // -gamma_i e_theta b^ / b^2 leaves e_theta (1 - gamma_i), i.e. it moves
  // theta a fraction gamma_i of the way to the certainty-equivalence value.
  const Params e = closed_loop_errors<HasOffset>(arx, s.law.theta, law_.config().reference_model, law_.model_offset());
  Params next = s.law.theta - (config_.gamma_indirect / arx(1)) * e;
  if (law_.project(next)) flags |= kProjected;
  if (next.allFinite()) s.law.theta = next;
}

template <bool HasOffset>
void CmracFirstOrder<HasOffset>::couple(State& s, const Params& theta_before, const Params& e_cl) const {
  // Descent of 1/2 |e_cl|^2 on the estimate [-a^, b^ (, c^)]: d e_theta / d(-a^) = 1,
  // d e_cl / d b^ = theta, d e_d / d c^ = 1. This is (2.22)-(2.23) without the
  // e_i terms, which are the identifier's own update.
  Params& arx = identifier_.theta(s.identifier);
  Params grad;
  grad(0) = e_cl(kTheta);
  grad(1) = theta_before.dot(e_cl);
  if constexpr (HasOffset) grad(2) = e_cl(kOffset);
  const Params next = arx - config_.gamma_couple * grad;
  if (next.allFinite()) arx = next;
}

template <bool HasOffset>
double CmracFirstOrder<HasOffset>::step(State& s, const ControlInput& in) const {
  const auto& units = law_.units();
  const bool robust = law_.robust();
  ControlTelemetry& t = s.telemetry;
  t.indirect = IndirectStep::not_due;
  if (!law_.finite(in)) return law_.reject_tick(s.law, t);
  t.flags = 0;
  const bool have_previous = s.law.ticks > 0;

  // 1. The applied u(t-1) and y(t-1) into the identifier; RIV's external
  //    instruments are the noise-free y_m(t-1) and r(t-1), both scaled as
  //    outputs. r stands in u's slot, so the engineering estimator this equals
  //    is RIV fed r' = m_u + (S_u / S_y)(r - m_y) there
  //    (first_order_identifier_units.hpp). Scaling r as an input instead is
  //    the same IV solution but not the same recursion: measured, the heater's
  //    CMRAC-RIV then lost its estimate (0.39 error after 40 000 ticks) and
  //    the RIV-bootstrap e2e profile latched.
  if (have_previous)
    identifier_.push(s.identifier, units.output(s.law.y_prev), units.input(in.u_applied_prev),
                     units.output(s.law.ym_prev), units.output(s.law.r_prev));
  // 2. y_m(t), e_c(t).
  const double e_c = law_.begin(s.law, in);
  // 3. Identifier update with y(t).
  bool b_at_bound = false;
  t.e_i = 0.0;
  if (have_previous && in.identification_enabled) {
    const auto alarms_before = identifier_.change(s.identifier).alarms;
    const ident::UpdateResult r = identifier_.update(s.identifier, units.output(in.y));
    if (identifier_.change(s.identifier).alarms != alarms_before) t.flags |= kPlantChangeDetected;
    if (r.status == ident::UpdateStatus::applied) {
      ++s.identifier_updates;
    } else {
      t.flags |= kIdentifierSkipped;
    }
    if (std::isfinite(r.prediction_error)) t.e_i = -units.error_to_engineering(r.prediction_error);  // (2.19)
    if (robust && project_estimate(s)) {
      b_at_bound = true;
      t.flags |= kProjected;
    }
  }
  const Params arx = identifier_.theta(s.identifier);
  const Params e_cl =
      closed_loop_errors<HasOffset>(arx, s.law.theta, law_.config().reference_model, law_.model_offset());

  // 4. Adaptive law.
  bool frozen = !in.adaptation_enabled;
  if (frozen) t.flags |= kFrozenExternal;
  if (!robust) {
    const Params theta_before = s.law.theta;
    t.adaptation_error = law_.adapt(s.law, in, e_c, frozen, e_cl, t.flags);  // (2.24)-(2.25)
    const bool adapted = have_previous && !frozen && (t.flags & kInDeadZone) == 0;
    if (adapted && config_.gamma_couple > 0.0) couple(s, theta_before, e_cl);
  } else {
    if (identifier_.excitation_lost(s.identifier)) {
      t.flags |= kFrozenExcitation;
      frozen = true;
    }
    // A limited actuator holds the direct step only (law.saturation).
    t.adaptation_error = law_.adapt(s.law, in, e_c, frozen, Params::Zero(), t.flags);
    if (have_previous && !frozen && s.law.block_end) {  // theta is held within a block
      t.indirect = indirect_gate(s, arx, b_at_bound);
      if (t.indirect == IndirectStep::taken) {
        indirect_step(s, arx, t.flags);
      } else {
        t.flags |= kIndirectSkipped;
      }
    }
  }

  // 5. u(t).
  const double u = law_.finish(s.law, in);
  t.u = u;
  t.ym = s.law.ym.y;
  t.e_c = e_c;
  fill_parameters<HasOffset>(t, law_.to_engineering(s.law.theta));
  const Params est = estimates(s);
  for (int i = 0; i < kN; ++i) {
    t.estimates[static_cast<std::size_t>(i)] = est(i);
    t.closed_loop_errors[static_cast<std::size_t>(i)] = e_cl(i);
  }
  t.n_estimates = static_cast<std::uint8_t>(kN);
  t.n_closed_loop_errors = static_cast<std::uint8_t>(kN);
  return u;
}

template <bool HasOffset>
TelemetryColumns CmracFirstOrder<HasOffset>::telemetry_columns() {
  if constexpr (HasOffset)
    return {{"theta", "k", "d"}, {"est_neg_a_p", "est_b_p", "est_c"}, {"e_theta", "e_k", "e_d"}};
  else
    return {{"theta", "k"}, {"est_neg_a_p", "est_b_p"}, {"e_theta", "e_k"}};
}

template class CmracFirstOrder<false>;
template class CmracFirstOrder<true>;

}  // namespace cmracd::control
