#pragma once
// The robust modifications of an adaptive law (seed §2.2 and §6.2), each a
// small piece the controllers compose:
//   dead zone (seed eq. 2.52), absolute or normalized by the law's m;
//   leakage towards a prior: sigma-modification  -sigma (theta - theta_prior)
//                            e-modification      -nu |eps| (theta - theta_prior);
//   projection onto box bounds (known sign of the high-frequency gain is a
//   bound that excludes zero, e.g. k >= k_min > 0).
// The formulas are those of Ioannou & Sun, Robust Adaptive Control, ch. 8.
#include <cmath>
#include <stdexcept>
#include <string>

#include "ident/linear_algebra.hpp"

#include "control/common/rule_violation.hpp"

namespace cmracd::control {

template <int N>
using Vector = ident::Vector<N>;

struct DeadZone {
  double absolute = 0.0;    // no adaptation while |eps| <= absolute (seed Delta, eq. 2.52)
  double normalized = 0.0;  // no adaptation while |eps| / m <= normalized

  bool contains(double eps, double m) const {
    const double a = std::fabs(eps);
    return (absolute > 0.0 && a <= absolute) || (normalized > 0.0 && a <= normalized * m);
  }
  void validate() const {
    if (!(absolute >= 0.0) || !(normalized >= 0.0) || !std::isfinite(absolute) || !std::isfinite(normalized))
      throw std::invalid_argument("dead zone sizes must be finite and >= 0");
  }
};

enum class LeakageKind { none, sigma, e_modification };

template <int N>
struct Leakage {
  LeakageKind kind = LeakageKind::none;
  double rate = 0.0;  // sigma, or nu for the e-modification
  Vector<N> prior = Vector<N>::Zero();

  // The leakage term to add to the parameter step (already negative-feedback).
  Vector<N> step(const Vector<N>& theta, double eps) const {
    switch (kind) {
      case LeakageKind::none: return Vector<N>::Zero();
      case LeakageKind::sigma: return -rate * (theta - prior);
      case LeakageKind::e_modification: return -rate * std::fabs(eps) * (theta - prior);
    }
    return Vector<N>::Zero();
  }
  void validate() const {
    // A per-tick leakage of 1 or more would overshoot the prior in one step.
    if (kind != LeakageKind::none && !(rate > 0.0 && rate < 1.0))
      throw std::invalid_argument("leakage rate must be in (0, 1) per tick, got " + std::to_string(rate));
    if (!prior.allFinite()) throw std::invalid_argument("leakage prior must be finite");
  }
};

template <int N>
struct ParameterBox {
  Vector<N> lower = Vector<N>::Constant(-1e300);
  Vector<N> upper = Vector<N>::Constant(1e300);

  // Clips theta into the box; true if any element was moved.
  bool project(Vector<N>& theta) const {
    bool moved = false;
    for (int i = 0; i < N; ++i) {
      if (theta(i) < lower(i)) {
        theta(i) = lower(i);
        moved = true;
      } else if (theta(i) > upper(i)) {
        theta(i) = upper(i);
        moved = true;
      }
    }
    return moved;
  }
  bool contains(const Vector<N>& theta) const {
    return (theta.array() >= lower.array()).all() && (theta.array() <= upper.array()).all();
  }
  // Largest |value| the box allows for element i (used in stability checks).
  double magnitude_bound(int i) const { return std::fmax(std::fabs(lower(i)), std::fabs(upper(i))); }
};

// The projection box of a robust law (`robust.bounds`, both orders): finite,
// lower <= upper, and the gain k (element `k`) strictly on the side of zero
// that sgn(k*) = `k_sign` puts it, so that projection keeps it away from zero.
template <int N>
void check_bounds_rules(const ParameterBox<N>& b, int k, double k_sign, const std::string& who) {
  if (!b.lower.allFinite() || !b.upper.allFinite() || !(b.lower.array() <= b.upper.array()).all())
    throw RuleViolation("robust.bounds.upper", who + ": robust.bounds: bounds need finite lower <= upper");
  if (k_sign > 0.0 && !(b.lower(k) > 0.0))
    throw RuleViolation("robust.bounds.lower", who + ": robust.bounds.lower[k] must be > 0: sgn(k*) = +1 is known (from "
                        "plant.gain_sign and the reference model's gain), got " + std::to_string(b.lower(k)));
  if (k_sign < 0.0 && !(b.upper(k) < 0.0))
    throw RuleViolation("robust.bounds.upper", who + ": robust.bounds.upper[k] must be < 0: sgn(k*) = -1 is known (from "
                        "plant.gain_sign and the reference model's gain), got " + std::to_string(b.upper(k)));
}

// What a robust direct step (either order) does while the last command was limited
// (ControlInput::actuator_limited_prev). Then u(t-1) = theta^T varpi + du with
// du = u_applied - u_computed known, and eps = b_p (phi^T varpi + du): the
// limiter's share b_p du winds the parameters up if adapted on.
enum class SaturationHandling {
  adapt,   // ignore the limit (shows the wind-up; not for use)
  freeze,  // hold the direct step while limited (kFrozenSaturation)
  // hold only while the sign of the unlimited error is unknown: if
  // sgn(b_p) eps du < 0, then b_p phi^T varpi = eps - b_p du has the sign of
  // eps and a larger magnitude, so the step is a shortened correct step (still
  // a contraction). Lets the loop leave a limit that frozen parameters hold it in.
  freeze_unless_sign_certain,
};

}  // namespace cmracd::control
