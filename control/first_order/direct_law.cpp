#include "control/first_order/direct_law.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cmracd::control {

namespace {

const std::string kWho = "first-order law";

[[noreturn]] void reject(const std::string& what) { throw std::invalid_argument(kWho + ": " + what); }

std::string num(double v) { return std::to_string(v); }

template <class Vector>
std::string list(const Vector& v) {
  std::string out = "[";
  for (int i = 0; i < v.size(); ++i) out += (i ? ", " : "") + num(v(i));
  return out + "]";
}

}  // namespace

template <bool HasOffset>
FirstOrderDirectLaw<HasOffset>::FirstOrderDirectLaw(const Config& c)
    : config_(c), units_(c.form == AdaptationForm::robust ? c.scaling : SignalScaling::identity()) {
  validate();
  leakage_law_ = config_.leakage;
  leakage_law_.prior = units_.parameters_to_law(config_.leakage.prior);
  model_offset_ = units_.model_offset(config_.reference_model);
  pole_power_ = std::pow(-config_.reference_model.a_m, static_cast<double>(config_.adaptation_period_ticks));
}

template <bool HasOffset>
void FirstOrderDirectLaw<HasOffset>::validate() const {
  const Config& c = config_;
  try {
    c.reference_model.validate();
  } catch (const std::invalid_argument& e) {
    reject(std::string("reference_model: ") + e.what());
  }
  if (!std::isfinite(c.gamma) || !(c.gamma > 0.0)) reject("gamma must be finite and > 0, got " + num(c.gamma));
  if (c.plant.gain_sign != 1 && c.plant.gain_sign != -1)
    reject("plant.gain_sign must be +1 or -1 (the known sign of b_p, seed eq. 2.4), got " +
           std::to_string(c.plant.gain_sign));
  if (!c.theta0.allFinite()) reject("theta0 must be finite");
  try {
    c.dead_zone.validate();
  } catch (const std::invalid_argument& e) {
    reject(std::string("dead_zone: ") + e.what());
  }

  if (c.form == AdaptationForm::seed) {
    if (c.dead_zone.normalized != 0.0)
      reject("dead_zone.normalized applies to the robust form only; the seed's dead zone (eq. 2.52) is "
             "dead_zone.absolute on |e_c|");
    if (c.leakage.kind != LeakageKind::none)
      reject("leakage is a robust-form modification; the seed form (eq. 2.4-2.5) has none");
    if (c.adaptation_period_ticks != 1) reject("adaptation_period_ticks must be 1 in the seed form (it adapts every tick)");
    return;
  }
  if (c.adaptation_period_ticks < 1) reject("adaptation_period_ticks must be >= 1");

  check_scaling_rules(c.scaling, HasOffset, kWho);
  if (!std::isfinite(c.plant.gain_abs_max) || !(c.plant.gain_abs_max > 0.0))
    throw RuleViolation("plant.gain_abs_max", kWho + ": plant.gain_abs_max must be set, finite and > 0: the robust "
                        "law's stability condition needs a bound on |b_p|, got " + num(c.plant.gain_abs_max));
  // Unset (NaN) for MRAC, which does not use it; CMRAC requires it (first_order/cmrac.cpp).
  if (std::isfinite(c.plant.gain_abs_min) && !(c.plant.gain_abs_min > 0.0 && c.plant.gain_abs_min <= c.plant.gain_abs_max))
    throw RuleViolation("plant.gain_abs_min", kWho + ": plant.gain_abs_min must be > 0 and <= gain_abs_max (" +
                        num(c.plant.gain_abs_max) + "), got " + num(c.plant.gain_abs_min));
  const double b_max_pu = units_.gain(c.plant.gain_abs_max);
  if (!(c.gamma * b_max_pu < 2.0))
    throw RuleViolation("robust.gamma", kWho + ": stability condition 0 < gamma * |b_p|max (per-unit) < 2 violated: "
                        "gamma = " + num(c.gamma) + ", |b_p|max per-unit = " + num(b_max_pu) + ", product = " +
                        num(c.gamma * b_max_pu));
  // k* = b_m / b_p: its sign is known from b_m and plant.gain_sign.
  const double k_sign = (c.reference_model.b_m > 0.0 ? 1.0 : -1.0) * static_cast<double>(c.plant.gain_sign);
  check_bounds_rules(c.bounds, kGain, k_sign, kWho);
  try {
    c.leakage.validate();
  } catch (const std::invalid_argument& e) {
    reject(e.what());
  }
  if (!c.bounds.contains(c.theta0))
    throw RuleViolation("theta0", kWho + ": theta0 must lie inside robust.bounds (lower " + list(c.bounds.lower) +
                        ", upper " + list(c.bounds.upper) + "), got " + list(c.theta0));
}

template <bool HasOffset>
typename FirstOrderDirectLaw<HasOffset>::State FirstOrderDirectLaw<HasOffset>::initial_state(
    double y0, const Params& theta0_eng) const {
  State s;
  s.theta = units_.parameters_to_law(theta0_eng);
  s.ym.y = y0;
  s.y_prev = y0;
  s.ym_prev = y0;
  return s;
}

template <bool HasOffset>
double FirstOrderDirectLaw<HasOffset>::begin(State& s, const ControlInput& in) const {
  if (s.ticks > 0) advance(config_.reference_model, s.ym, s.r_prev);  // y_m(t) = W_m r, from r(t-1)
  return in.y - s.ym.y;                                               // (2.18)
}

template <bool HasOffset>
double FirstOrderDirectLaw<HasOffset>::adapt(State& s, const ControlInput& in, double e_c, bool frozen,
                                             const Params& extra, std::uint32_t& flags) const {
  if (s.ticks == 0) {  // no previous tick: nothing to learn from yet
    s.e_block = units_.error(e_c);
    return 0.0;
  }
  if (robust()) {
    // Extend the block by the tick (t-1, t]; D = 1 gives z = varpi(t-1),
    // du = du(t-1) and eps = e(t) + a_m e(t-1).
    const double p = -config_.reference_model.a_m;
    s.z = p * s.z + s.varpi_prev;
    s.du = p * s.du + (units_.input(in.u_applied_prev) - units_.input(s.u_prev));
    s.limited_in_block = s.limited_in_block || in.actuator_limited_prev;
    s.block_end = ++s.in_block >= config_.adaptation_period_ticks;
    if (!s.block_end) return s.last_eps;
    const double e = units_.error(e_c);
    const double eps = e - pole_power_ * s.e_block;  // = b_p phi^T z + b_p du
    const Params z = s.z;
    const double du = s.du;
    const bool limited = s.limited_in_block;
    s.z.setZero();
    s.du = 0.0;
    s.in_block = 0;
    s.limited_in_block = false;
    s.e_block = e;
    s.last_eps = eps;
    const double m2 = 1.0 + z.squaredNorm();
    const double m = std::sqrt(m2);
    if (frozen) return eps;
    if (limited && config_.saturation != SaturationHandling::adapt) {
      const bool sign_certain = config_.saturation == SaturationHandling::freeze_unless_sign_certain &&
                                sign() * eps * du < 0.0;
      if (!sign_certain) {
        flags |= kFrozenSaturation;
        return eps;
      }
    }
    if (config_.dead_zone.contains(eps, m)) {
      flags |= kInDeadZone;
      return eps;
    }
    Params next = s.theta + (-config_.gamma * sign() * eps / m2) * z + leakage_law_.step(s.theta, eps / m);
    if (project(next)) flags |= kProjected;
    if (next.allFinite()) s.theta = next;
    return eps;
  }
  if (frozen) return e_c;
  if (config_.dead_zone.contains(e_c, 1.0)) {  // (2.52): no change while |e_c| <= Delta
    flags |= kInDeadZone;
    return e_c;
  }
  const Params varpi = units_.regressor(in.y, in.r);  // [y(t), r(t) (, 1)], raw
  const Params next = s.theta - (config_.gamma * sign()) * (e_c * varpi + extra);  // (2.4)-(2.5), (2.24)-(2.25)
  if (next.allFinite()) s.theta = next;  // an overflow is not applied (the seed form has no bounds)
  return e_c;
}

template <bool HasOffset>
double FirstOrderDirectLaw<HasOffset>::finish(State& s, const ControlInput& in) const {
  const Params varpi = units_.regressor(in.y, in.r);
  const double u = units_.input_to_engineering(s.theta.dot(varpi));  // (2.3)
  s.varpi_prev = varpi;
  s.u_prev = u;
  s.y_prev = in.y;
  s.r_prev = in.r;
  s.ym_prev = s.ym.y;
  ++s.ticks;
  return u;
}

template <bool HasOffset>
bool FirstOrderDirectLaw<HasOffset>::project(Params& theta_law) const {
  // Enforced in engineering units, where the box is stated. With m_y = 0 the
  // map to per-unit is a positive diagonal scaling, under which clipping each
  // element is the orthogonal projection onto the box.
  Params eng = units_.parameters_to_engineering(theta_law);
  if (!config_.bounds.project(eng)) return false;
  theta_law = units_.parameters_to_law(eng);
  return true;
}

template class FirstOrderDirectLaw<false>;
template class FirstOrderDirectLaw<true>;

}  // namespace cmracd::control
