#pragma once
// Model matching of the first-order MRAC and the closed-loop estimation
// errors of the first-order CMRAC (docs/control.md).
//
// Plant (seed eq. 2.1 / 2.15), with an optional offset c (the heater's
// ambient), reference model (2.2 / 2.16) and control law (2.3 / 2.17):
//   y(t+1)   = -a_p y(t) + b_p u(t) + c
//   y_m(t+1) = -a_m y_m(t) + b_m r(t) + c_m        (c_m = 0 in engineering units)
//   u(t)     = theta y(t) + k r(t) (+ d)
// Closed loop: y(t+1) = (-a_p + b_p theta) y + b_p k r + b_p d + c, which is
// the reference model exactly when
//   theta* = (a_p - a_m) / b_p,   k* = b_m / b_p,   d* = (c_m - c) / b_p.
// The same formula applied to an estimate [-a^, b^ (, c^)] is the
// certainty-equivalence (indirect MRAC) solution. The residuals of matching at
// the estimates are the seed's closed-loop estimation errors (2.20)-(2.21)
// once b_p phi is expanded (n_a = a^ - a_p, n_b = b^ - b_p, phi = theta - theta*):
//   e_theta = a_m - a^ + b^ theta  (= -n_a + theta n_b + b_p phi_theta,  2.20)
//   e_k     = b^ k - b_m           (=  k n_b + b_p phi_k,                 2.21)
//   e_d     = b^ d + c^ - c_m      (offset extension, same construction)
// All vanish at the true plant and theta*.
#include "control/common/reference_model.hpp"
#include "control/common/robust_modifications.hpp"
#include "ident/transfer_forms.hpp"

namespace cmracd::control {

// Number of controller (and ARX) parameters: [theta, k (, d)] and [-a_p, b_p (, c)].
template <bool HasOffset>
inline constexpr int kFirstOrderParameters = HasOffset ? 3 : 2;

template <bool HasOffset>
using FirstOrderParameters = Vector<kFirstOrderParameters<HasOffset>>;

// Index of each controller parameter in FirstOrderParameters.
inline constexpr int kTheta = 0;
inline constexpr int kGain = 1;    // k
inline constexpr int kOffset = 2;  // d (HasOffset only)

// theta* (and k*, d*) for a known plant: the matching solution above.
template <bool HasOffset>
FirstOrderParameters<HasOffset> matching_parameters(const ident::FirstOrderPlant& p, const FirstOrderReferenceModel& m,
                                                    double model_offset = 0.0) {
  FirstOrderParameters<HasOffset> theta;
  theta(kTheta) = (p.a_p - m.a_m) / p.b_p;
  theta(kGain) = m.b_m / p.b_p;
  if constexpr (HasOffset) theta(kOffset) = (model_offset - p.offset) / p.b_p;
  return theta;
}

// Certainty-equivalence parameters of an ARX estimate [-a^, b^ (, c^)].
template <bool HasOffset>
FirstOrderParameters<HasOffset> certainty_equivalence(const FirstOrderParameters<HasOffset>& arx,
                                                      const FirstOrderReferenceModel& m, double model_offset = 0.0) {
  return matching_parameters<HasOffset>(ident::first_order_from_arx(arx), m, model_offset);
}

// [e_theta, e_k (, e_d)] at the estimate arx and the controller parameters theta.
template <bool HasOffset>
FirstOrderParameters<HasOffset> closed_loop_errors(const FirstOrderParameters<HasOffset>& arx,
                                                   const FirstOrderParameters<HasOffset>& theta,
                                                   const FirstOrderReferenceModel& m, double model_offset = 0.0) {
  const double a_hat = -arx(0), b_hat = arx(1);
  FirstOrderParameters<HasOffset> e;
  e(kTheta) = m.a_m - a_hat + b_hat * theta(kTheta);  // (2.20)
  e(kGain) = b_hat * theta(kGain) - m.b_m;            // (2.21)
  if constexpr (HasOffset) e(kOffset) = b_hat * theta(kOffset) + arx(2) - model_offset;
  return e;
}

}  // namespace cmracd::control
