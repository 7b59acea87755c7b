#pragma once
// The seed form of the second-order laws: the thesis's equations exactly, per
// tick, in engineering units, Euler-discretized as the seed does for eq. 2.52
// (theta(t) = theta(t-1) + [right-hand side at t]):
//   MRAC-2  (2.10)-(2.13):  theta <- theta - gamma sgn(k_p) e_c(t) varpi(t),
//           varpi = [r, omega1, omega2, y_p]
//   CMRAC-2 (2.40)-(2.43):  theta_j <- theta_j - gamma sgn(k_p) e_c omega_bar_j / (k_m N_c) - gamma s_j e_cl_j,
//           omega_bar = [y_m, W_m omega1, W_m omega2, W_m y_p] (= zeta), N_c = 1 + omega_bar^T omega_bar,
//           s = (sgn k_p, 1, sgn k_p, sgn k_p): the theta1 row of (2.41) has no sgn(k_p)
//   dead zone (2.52): no step on the e_c term while |e_c| <= Delta (Delta > 0)
// (2.52) writes "0 if |e_c| < Delta" for the update: the parameter is held.
// The offset entry (not in the seed) follows the k, theta2, theta0 rows.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "control/common/controller_io.hpp"
#include "control/second_order/matching.hpp"

namespace cmracd::control {

struct SeedLawConfig {
  double gamma = 1e-4;        // per tick; the thesis's gamma (Tables 5.3-5.6: 1e-4 ... 1e-9)
  double dead_zone = 0.0;     // Delta of eq. 2.52 on |e_c|, engineering units; 0 = off
  double gamma_couple = 0.0;  // CMRAC: coupling of e_cl into the identifier (eq. 2.36-2.39); 0 = off
};

inline void validate(const SeedLawConfig& c, const std::string& who) {
  if (!(c.gamma > 0.0) || !std::isfinite(c.gamma))
    throw std::invalid_argument(who + ": seed.gamma must be finite and > 0, got " + std::to_string(c.gamma));
  if (!(c.dead_zone >= 0.0) || !std::isfinite(c.dead_zone))
    throw std::invalid_argument(who + ": seed.dead_zone must be finite and >= 0 (Delta of eq. 2.52)");
  if (!(c.gamma_couple >= 0.0) || !std::isfinite(c.gamma_couple))
    throw std::invalid_argument(who + ": seed.gamma_couple must be finite and >= 0");
}

inline bool seed_in_dead_zone(const SeedLawConfig& c, double e_c) {
  return c.dead_zone > 0.0 && std::fabs(e_c) <= c.dead_zone;
}

// MRAC-2, eq. (2.10)-(2.13). Returns kInDeadZone when held by (2.52).
template <int N>
std::uint32_t seed_mrac_step(const SeedLawConfig& c, double k_p_sign, double e_c, const ident::Vector<N>& varpi,
                             ident::Vector<N>& theta) {
  if (seed_in_dead_zone(c, e_c)) return kInDeadZone;
  theta -= (c.gamma * k_p_sign * e_c) * varpi;
  return 0;
}

// CMRAC-2, eq. (2.40)-(2.43), with N_c = 1 + zeta^T zeta. Returns kInDeadZone
// when (2.52) held the e_c term (the closed-loop-error terms still act).
template <int N>
std::uint32_t seed_cmrac_step(const SeedLawConfig& c, double k_p_sign, double k_m, double e_c,
                              const ident::Vector<N>& zeta, const ident::Vector<N>& e_cl, ident::Vector<N>& theta) {
  ident::Vector<N> s = ident::Vector<N>::Constant(k_p_sign);
  s(kTheta1) = 1.0;
  std::uint32_t flags = 0;
  if (seed_in_dead_zone(c, e_c)) {
    flags |= kInDeadZone;
  } else {
    const double n_c = 1.0 + zeta.squaredNorm();
    theta -= (c.gamma * k_p_sign * e_c / (k_m * n_c)) * zeta;
  }
  theta -= c.gamma * s.cwiseProduct(e_cl);
  return flags;
}

// N_i of the seed (after eq. 2.39), beta = b^_p0 - b_m0 (spec parametrization):
//   N_i = 1 + (beta omega_bar1 + u_bar_c)^2 + omega_bar1^2 + y_bar_p^2 + omega_bar2^2.
// It normalizes the seed's own gradient identifier, which RLS / RIV / SL replace
// here, so it is reported, not used.
template <int N>
double seed_n_i(double beta, const ident::Vector<N>& zeta, double u_f) {
  const double a = beta * zeta(kTheta1) + u_f;
  return 1.0 + a * a + zeta(kTheta1) * zeta(kTheta1) + zeta(kTheta0) * zeta(kTheta0) + zeta(kTheta2) * zeta(kTheta2);
}

}  // namespace cmracd::control
