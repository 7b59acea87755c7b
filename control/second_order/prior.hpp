#pragma once
// A structured initial covariance for warm-starting a CMRAC-2 identifier at a
// nominal (offline-identified) ARX model x0 = [-a_p1, -a_p2, k_p, k_p b_p0 (, c)].
//
// Why: at 1 ms the water brake's fast pole (0.70) and zero (0.81) leave almost no
// trace in closed-loop data driven by smooth set-points. Measured (docs/
// control_second_order.md): a cold-started RLS converges, even without noise, to
// a model with the right DC gain and dominant pole but a fast pole at -0.5,
// whose certainty-equivalence theta0 is -155 instead of -5.9. With an isotropic
// P0 around x0, a doubling of the gain is explained by the cheapest direction,
// a 0.03 % shift of the A coefficients (A(1) = 6e-4), not by B. What the data
// do determine are the DC gain and the dominant pole, so P0 says that:
//   P0 = (s_g^2 d_g d_g^T + s_p^2 d_p d_p^T + s_o^2 I (+ s_c^2 e_c e_c^T)) / s_e^2
//   d_g = [0, 0, k_p, k_p b_p0]  (all of B scaled: a relative gain change)
//   d_p = [1, -p_fast, 0, 0]     (the dominant pole p moved by 1, p_fast fixed)
// With directional forgetting (P only forgets along excited directions) this
// shape persists; exponential forgetting would inflate every direction and is
// measured to lose it. The defaults are the water brake's, measured on its gain
// doubling: with dominant_pole_sigma = 2e-4 or other_sigma = 1e-5 (after the
// 1 / s_e^2 scaling) the doubling was still taken up by the poles (k^_p reached
// 86 % of the truth and stalled); at 2e-6 and 1e-7 the estimate converges to the
// new gain within 0.3 %. RLS treats its P as covariance / noise variance, so the
// prior is divided by s_e^2, the variance of one update's equation error (for
// block averages of M ticks of white output noise sigma_v: ~3 sigma_v / M). Too
// small a P0 is slow to grow back: directional forgetting inflates P along phi
// by only 1 / lambda' per update, 1 % at lambda' = 0.99.
#include <cmath>
#include <stdexcept>
#include <string>

#include "control/second_order/matching.hpp"

namespace cmracd::control {

struct StructuredPriorSpec {
  double gain_sigma_rel = 1.0;       // prior std of the relative gain change
  double dominant_pole_sigma = 2e-6; // prior std of the dominant pole (absolute, per loop period)
  double other_sigma = 1e-7;         // isotropic remainder (keeps P0 positive definite)
  double offset_sigma = 0.0;         // std of the offset c (HasOffset only)
  double equation_noise_sigma = 1.0; // std of one update's equation error: P0 = prior / sigma^2
};

template <bool HasOffset>
ident::Matrix<kSecondOrderParameters<HasOffset>> structured_prior_covariance(const SecondOrderTheta<HasOffset>& x0,
                                                                            const StructuredPriorSpec& spec) {
  constexpr int n = kSecondOrderParameters<HasOffset>;
  if (!(spec.gain_sigma_rel >= 0.0) || !(spec.dominant_pole_sigma >= 0.0) || !(spec.other_sigma > 0.0) ||
      !(spec.offset_sigma >= 0.0) || !(spec.equation_noise_sigma > 0.0))
    throw std::invalid_argument("structured prior: sigmas must be >= 0, other_sigma and equation_noise_sigma > 0");
  // Poles of z^2 - x1 z - x2: real roots are needed to tell the fast from the dominant one.
  const double disc = x0(0) * x0(0) + 4.0 * x0(1);
  if (!(disc >= 0.0))
    throw std::invalid_argument("structured prior: the nominal model needs real poles, discriminant " +
                                std::to_string(disc));
  const double r1 = 0.5 * (x0(0) + std::sqrt(disc)), r2 = 0.5 * (x0(0) - std::sqrt(disc));
  const double p_fast = std::fabs(r1) < std::fabs(r2) ? r1 : r2;
  ident::Vector<n> d_g = ident::Vector<n>::Zero(), d_p = ident::Vector<n>::Zero();
  d_g(2) = x0(2);
  d_g(3) = x0(3);
  d_p(0) = 1.0;
  d_p(1) = -p_fast;
  ident::Matrix<n> p = spec.gain_sigma_rel * spec.gain_sigma_rel * d_g * d_g.transpose() +
                       spec.dominant_pole_sigma * spec.dominant_pole_sigma * d_p * d_p.transpose() +
                       spec.other_sigma * spec.other_sigma * ident::Matrix<n>::Identity();
  if constexpr (HasOffset) p(4, 4) += spec.offset_sigma * spec.offset_sigma;
  return p / (spec.equation_noise_sigma * spec.equation_noise_sigma);
}

}  // namespace cmracd::control
