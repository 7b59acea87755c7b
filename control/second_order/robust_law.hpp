#pragma once
// The robust form's adaptive laws for MRAC-2 and CMRAC-2 (docs/control_second_order.md).
//
// Error model (spec, exact for any applied u): with zeta = W_m varpi, u_f = W_m u_applied,
//   e = y - y_m = rho (u_f - theta*^T zeta),  rho = k_p / k_m.
// Augmented error (Ioannou & Sun §6.3.4 / §7.4): xi = u_f - theta^T zeta,
//   eps = e - rho^ xi = rho phi^T zeta + (rho - rho^) xi,  phi = theta - theta*,
//   theta <- theta - gamma sgn(rho) eps zeta / m^2,  rho^ <- rho^ + gamma_rho eps xi / m^2,
//   m^2 = 1 + |zeta|^2 + xi^2.
// With V = |rho| |phi|^2 / gamma + (rho - rho^)^2 / gamma_rho one update changes V by
//   -eps^2 / m^2 (2 - (gamma |rho| |zeta|^2 + gamma_rho xi^2) / m^2),
// negative for every signal exactly when gamma |rho|_max < 2 and gamma_rho < 2: the
// stability condition checked at configure time (|rho|_max = rho_max).
//
// Multi-rate (adaptation_period_ticks M): the error model is linear and static in
// (e, u_f, zeta), so it holds for their averages over a block of M ticks as well;
// the law runs once per block on the averages. Averaging divides the variance of
// white measurement noise by M while the (slow) signals pass: at 1 ms this is
// what keeps the water brake's adaptation unbiased (docs: measurements).
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "control/common/controller_io.hpp"
#include "control/common/robust_modifications.hpp"
#include "control/second_order/matching.hpp"

namespace cmracd::control {

// k within [1e-9, 1e9] (sgn(k*) = +1), the others within +-1e9: wide, but valid.
template <int N>
ParameterBox<N> default_second_order_box() {
  ParameterBox<N> b;
  b.lower = ident::Vector<N>::Constant(-1e9);
  b.upper = ident::Vector<N>::Constant(1e9);
  b.lower(kThetaK) = 1e-9;
  return b;
}

// The default leakage: e-modification -nu |eps|/m (theta - theta_start), nu = 0.01
// per update (docs/control_second_order.md, "Leakage"). It vanishes with eps, so a
// matched loop is not biased, and it bounds the drift that unmodelled dynamics and
// bounded disturbances cause (Ioannou & Sun §8.5.3).
inline constexpr double kDefaultEModificationRate = 0.01;

template <int N>
Leakage<N> default_second_order_leakage() {
  Leakage<N> l;
  l.kind = LeakageKind::e_modification;
  l.rate = kDefaultEModificationRate;
  return l;
}

template <int N>
struct RobustLawConfig {
  double gamma = 0.1;     // direct gain per adaptation update
  double rho_min = 0.05;  // bounds on |rho| = |k_p / k_m| (per unit): projection and the stability check
  double rho_max = 10.0;
  ParameterBox<N> bounds = default_second_order_box<N>();  // k's bound must exclude zero on sgn(k*)'s side
  // sigma- or e-modification (normalized: |eps|/m) towards leakage.prior, per update.
  Leakage<N> leakage = default_second_order_leakage<N>();
  // true: the controller replaces leakage.prior by its initial theta (theta0 or the
  // certainty-equivalence theta), the value the profile vouches for.
  bool leakage_towards_start = true;
  DeadZone dead_zone{};   // on |eps| (absolute) or |eps| / m (normalized)
  // freeze or adapt (freeze_unless_sign_certain is derived for the first order only).
  SaturationHandling saturation = SaturationHandling::freeze;
  int adaptation_period_ticks = 1;  // M: adapt once every M ticks on block averages
};

inline constexpr int kMaxAdaptationPeriodTicks = 100000;

// k_sign = sgn(k*) = sgn(k_m) sgn(k_p): the side of zero the box must keep k on.
template <int N>
void validate(const RobustLawConfig<N>& c, double k_sign, const std::string& who) {
  if (!(c.gamma > 0.0) || !std::isfinite(c.gamma))
    throw std::invalid_argument(who + ": robust.gamma must be finite and > 0, got " + std::to_string(c.gamma));
  if (!(c.rho_min > 0.0 && c.rho_min <= c.rho_max) || !std::isfinite(c.rho_max))
    throw RuleViolation("robust.rho_min", who + ": robust.rho_min, rho_max need 0 < rho_min <= rho_max < inf, got " +
                                              std::to_string(c.rho_min) + ", " + std::to_string(c.rho_max));
  if (!(c.gamma * c.rho_max < 2.0))
    throw RuleViolation("robust.gamma", who + ": robust.gamma * robust.rho_max must be < 2 (stability of the "
                                        "normalized augmented-error law), got " + std::to_string(c.gamma) + " * " +
                                        std::to_string(c.rho_max) + " = " + std::to_string(c.gamma * c.rho_max));
  check_bounds_rules(c.bounds, kThetaK, k_sign, who);
  try {
    c.leakage.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(who + ": robust.leakage: " + e.what());
  }
  try {
    c.dead_zone.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(who + ": robust.dead_zone: " + e.what());
  }
  if (c.saturation == SaturationHandling::freeze_unless_sign_certain)
    throw std::invalid_argument(who + ": robust.saturation: freeze_unless_sign_certain is derived for the first " +
                                "order only (the augmented error's sign argument does not carry over); use " +
                                "freeze or adapt");
  if (c.adaptation_period_ticks < 1 || c.adaptation_period_ticks > kMaxAdaptationPeriodTicks)
    throw std::invalid_argument(who + ": robust.adaptation_period_ticks must be in [1, " +
                                std::to_string(kMaxAdaptationPeriodTicks) + "], got " +
                                std::to_string(c.adaptation_period_ticks));
}

// Sums over the current block of ticks of what the direct law needs.
template <int N>
struct DirectBlock {
  double e = 0.0;
  ident::Vector<N> zeta = ident::Vector<N>::Zero();
  double u_f = 0.0;
  int count = 0;
  bool limited = false;  // the actuator was limited on some tick of the block
  bool held = false;     // adaptation was disabled (operator freeze) on some tick of the block

  void add(double e_t, const ident::Vector<N>& zeta_t, double u_f_t, bool limited_t, bool held_t) {
    e += e_t;
    zeta += zeta_t;
    u_f += u_f_t;
    limited = limited || limited_t;
    held = held || held_t;
    ++count;
  }
  void reset() { *this = DirectBlock{}; }
};

struct AugmentedError {
  double eps = 0.0;  // e - rho^ xi
  double xi = 0.0;   // u_f - theta^T zeta
  double m2 = 1.0;   // 1 + |zeta|^2 + xi^2
};

template <int N>
AugmentedError augmented_error(double e, const ident::Vector<N>& zeta, double u_f, const ident::Vector<N>& theta,
                               double rho) {
  AugmentedError a;
  a.xi = u_f - theta.dot(zeta);
  a.eps = e - rho * a.xi;
  a.m2 = 1.0 + zeta.squaredNorm() + a.xi * a.xi;
  return a;
}

// The normalized gradient step with leakage, outside the dead zone. Returns
// kInDeadZone if it did nothing. Projection is the caller's (after all steps).
// rho_sign = sgn(rho) = sgn(k_p) sgn(k_m): the spec's sgn(k_p) for the usual k_m > 0.
template <int N>
std::uint32_t direct_step(const RobustLawConfig<N>& c, double rho_sign, const AugmentedError& a,
                          const ident::Vector<N>& zeta, ident::Vector<N>& theta) {
  const double m = std::sqrt(a.m2);
  if (c.dead_zone.contains(a.eps, m)) return kInDeadZone;
  // e-modification on |eps|/m, as in the first order: the normalized error is what
  // the gradient step is scaled by, so nu means the same on any signal level.
  const ident::Vector<N> leak = c.leakage.step(theta, a.eps / m);
  theta -= (c.gamma * rho_sign * a.eps / a.m2) * zeta;
  theta += leak;
  return 0;
}

// rho^ onto sign * [rho_min, rho_max]; true if it was moved.
inline bool project_rho(double& rho, double sign, double rho_min, double rho_max) {
  const double mag = sign * rho;
  if (mag < rho_min || !std::isfinite(rho)) {
    rho = sign * rho_min;
    return true;
  }
  if (mag > rho_max) {
    rho = sign * rho_max;
    return true;
  }
  return false;
}

// CMRAC's indirect step: descend 1/2 |e_cl|^2, e_cl = D theta - c with D =
// diag(grad) (matching.hpp), along the gradient D e_cl normalized
// by D^T D (Gauss-Newton): theta <- theta - gamma_i e_cl ./ grad, i.e. every e_cl
// component is multiplied by (1 - gamma_i): a descent step iff 0 < gamma_i < 2.
// It moves theta a fraction gamma_i of the way to the certainty-equivalence theta.
template <int N>
void indirect_step(double gamma_i, const ident::Vector<N>& e_cl, const ident::Vector<N>& grad,
                   ident::Vector<N>& theta) {
  theta -= gamma_i * e_cl.cwiseQuotient(grad);
}

}  // namespace cmracd::control
