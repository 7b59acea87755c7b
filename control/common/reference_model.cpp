#include "control/common/reference_model.hpp"

#include <complex>

namespace cmracd::control {

FirstOrderReferenceModel FirstOrderReferenceModel::from_time_constant(double tau_s, double period_s) {
  if (!(tau_s > 0.0) || !(period_s > 0.0))
    throw std::invalid_argument("reference model: time constant and period must be > 0");
  const double pole = std::exp(-period_s / tau_s);
  return FirstOrderReferenceModel{-pole, 1.0 - pole};
}

void FirstOrderReferenceModel::validate() const {
  if (!std::isfinite(a_m) || !std::isfinite(b_m))
    throw std::invalid_argument("reference model: a_m and b_m must be finite");
  if (!(std::fabs(a_m) < 1.0))
    throw std::invalid_argument("reference model: pole -a_m must lie inside the unit circle, got a_m = " +
                                std::to_string(a_m));
  if (b_m == 0.0) throw std::invalid_argument("reference model: b_m must not be zero");
}

SecondOrderReferenceModel SecondOrderReferenceModel::from_natural_frequency(double omega_rad_s, double zeta,
                                                                           double period_s, double b_m0) {
  if (!(omega_rad_s > 0.0) || !(zeta > 0.0) || !(period_s > 0.0))
    throw std::invalid_argument("reference model: natural frequency, damping and period must be > 0");
  // Roots of s^2 + 2 zeta omega s + omega^2; z = exp(s T); the monic
  // denominator z^2 + a_m1 z + a_m2 has a_m1 = -(z1 + z2), a_m2 = z1 z2.
  const std::complex<double> disc = std::sqrt(std::complex<double>(zeta * zeta - 1.0, 0.0));
  const std::complex<double> s1 = omega_rad_s * (-zeta + disc), s2 = omega_rad_s * (-zeta - disc);
  const std::complex<double> z1 = std::exp(s1 * period_s), z2 = std::exp(s2 * period_s);
  SecondOrderReferenceModel m;
  m.a_m1 = -(z1 + z2).real();
  m.a_m2 = (z1 * z2).real();
  m.b_m0 = b_m0;
  m.k_m = (1.0 + m.a_m1 + m.a_m2) / (1.0 + b_m0);
  m.validate();
  return m;
}

void SecondOrderReferenceModel::validate() const {
  if (!std::isfinite(a_m1) || !std::isfinite(a_m2) || !std::isfinite(k_m) || !std::isfinite(b_m0))
    throw std::invalid_argument("reference model: coefficients must be finite");
  // Jury conditions for z^2 + a1 z + a2: |a2| < 1, 1 + a1 + a2 > 0, 1 - a1 + a2 > 0.
  if (!(std::fabs(a_m2) < 1.0 && 1.0 + a_m1 + a_m2 > 0.0 && 1.0 - a_m1 + a_m2 > 0.0))
    throw std::invalid_argument("reference model: z^2 + a_m1 z + a_m2 must be stable (Jury test)");
  if (!(std::fabs(b_m0) < 1.0))
    throw std::invalid_argument(
        "reference model: |b_m0| must be < 1: the MRAC-2 sensitivity filters have their pole at -b_m0");
  if (k_m == 0.0) throw std::invalid_argument("reference model: k_m must not be zero");
}

}  // namespace cmracd::control
