#pragma once
// Model matching of the second-order MRAC / CMRAC (docs/control.md,
// docs/control_second_order.md), in the seed's notation of eq. (2.7)-(2.9):
//   plant      y = k_p (z + b_p0) / (z^2 + a_p1 z + a_p2) u  (+ offset c: R_p y = k_p Z_p u + c)
//   model      y_m = k_m (z + b_m0) / (z^2 + a_m1 z + a_m2) r
//   control    u = k r + theta1 omega1 + theta2 omega2 + theta0 y (+ d),  omega = (.) / (z + b_m0)
// Parameter vectors are ordered [k, theta1, theta2, theta0 (, d)].
//
// Matching (z + b_m0 - theta1) R_p - k_p Z_p (theta2 + theta0 (z + b_m0)) = Z_p R_m, k_p k = k_m,
// solved explicitly (the plant zero is cancelled, so |b_p0| < 1 is needed):
//   k* = k_m / k_p,  theta1* = b_m0 - b_p0,  theta0* = (a_p1 - a_m1) / k_p,
//   theta2* = (a_p2 - a_m2 - (a_p1 - a_m1) b_m0) / k_p,  d* = -c / (k_p (1 + b_m0)).
// The offset line: the constants left over are (1 + b_p0)(k_p (1 + b_m0) d + c), zero at d*.
//
// Closed-loop estimation errors (the seed's eq. 2.32-2.35 evaluated at the
// current estimates, spec "Certainty-equivalence solutions"):
//   e_k = k^_p k - k_m,  e_theta1 = theta1 + b^_p0 - b_m0,
//   e_theta2 = k^_p theta2 - (a^_p2 - a_m2 - (a^_p1 - a_m1) b_m0),
//   e_theta0 = k^_p theta0 - (a^_p1 - a_m1),  e_d = k^_p (1 + b_m0) d + c^.
// Each is affine in its own parameter: de/dtheta = diag(k^_p, 1, k^_p, k^_p, k^_p (1 + b_m0)).
#include <cmath>

#include "control/common/reference_model.hpp"
#include "ident/linear_algebra.hpp"
#include "ident/transfer_forms.hpp"

namespace cmracd::control {

inline constexpr int kThetaK = 0;
inline constexpr int kTheta1 = 1;
inline constexpr int kTheta2 = 2;
inline constexpr int kTheta0 = 3;
inline constexpr int kThetaOffset = 4;

template <bool HasOffset>
inline constexpr int kSecondOrderParameters = HasOffset ? 5 : 4;

template <bool HasOffset>
using SecondOrderTheta = ident::Vector<kSecondOrderParameters<HasOffset>>;

// theta* of the plant p (explicit solution above). k_p = 0 gives non-finite values.
template <bool HasOffset>
SecondOrderTheta<HasOffset> matching_theta(const ident::SecondOrderPlant& p, const SecondOrderReferenceModel& m) {
  SecondOrderTheta<HasOffset> t;
  t(kThetaK) = m.k_m / p.k_p;
  t(kTheta1) = m.b_m0 - p.b_p0;
  t(kTheta2) = (p.a_p2 - m.a_m2 - (p.a_p1 - m.a_m1) * m.b_m0) / p.k_p;
  t(kTheta0) = (p.a_p1 - m.a_m1) / p.k_p;
  if constexpr (HasOffset) t(kThetaOffset) = -p.offset / (p.k_p * (1.0 + m.b_m0));
  return t;
}

// [e_k, e_theta1, e_theta2, e_theta0 (, e_d)] at the estimate p and the controller parameters theta.
template <bool HasOffset>
SecondOrderTheta<HasOffset> closed_loop_errors(const SecondOrderTheta<HasOffset>& theta,
                                               const ident::SecondOrderPlant& p, const SecondOrderReferenceModel& m) {
  SecondOrderTheta<HasOffset> e;
  e(kThetaK) = p.k_p * theta(kThetaK) - m.k_m;
  e(kTheta1) = theta(kTheta1) + p.b_p0 - m.b_m0;
  e(kTheta2) = p.k_p * theta(kTheta2) - (p.a_p2 - m.a_m2 - (p.a_p1 - m.a_m1) * m.b_m0);
  e(kTheta0) = p.k_p * theta(kTheta0) - (p.a_p1 - m.a_m1);
  if constexpr (HasOffset) e(kThetaOffset) = p.k_p * (1.0 + m.b_m0) * theta(kThetaOffset) + p.offset;
  return e;
}

// The diagonal of d e_cl / d theta: the seed's sgn(k_p) / 1 factors of eq. 2.40-2.43 are its signs.
template <bool HasOffset>
SecondOrderTheta<HasOffset> closed_loop_error_gradient(const ident::SecondOrderPlant& p,
                                                       const SecondOrderReferenceModel& m) {
  SecondOrderTheta<HasOffset> g;
  g(kThetaK) = p.k_p;
  g(kTheta1) = 1.0;
  g(kTheta2) = p.k_p;
  g(kTheta0) = p.k_p;
  if constexpr (HasOffset) g(kThetaOffset) = p.k_p * (1.0 + m.b_m0);
  return g;
}

// d e_cl / d x for the identifier's ARX vector x = [-a_p1, -a_p2, k_p, k_p b_p0 (, c)]
// (ident/transfer_forms.hpp). Rows are e_cl components, columns x components. With
//   e_theta1 = theta1 + x4 / x3 - b_m0,  e_theta2 = x3 theta2 + x2 + a_m2 - (x1 + a_m1) b_m0,
//   e_theta0 = x3 theta0 + x1 + a_m1,    e_k = x3 k - k_m,  e_d = x3 (1 + b_m0) d + x5.
// Used by the seed's coupling (eq. 2.36-2.39): x -= gamma_couple J^T e_cl.
template <bool HasOffset>
Eigen::Matrix<double, kSecondOrderParameters<HasOffset>, kSecondOrderParameters<HasOffset>> closed_loop_error_arx_jacobian(
    const SecondOrderTheta<HasOffset>& theta, const SecondOrderTheta<HasOffset>& x, const SecondOrderReferenceModel& m) {
  constexpr int n = kSecondOrderParameters<HasOffset>;
  Eigen::Matrix<double, n, n> j = Eigen::Matrix<double, n, n>::Zero();
  j(kThetaK, 2) = theta(kThetaK);
  j(kTheta1, 2) = -x(3) / (x(2) * x(2));
  j(kTheta1, 3) = 1.0 / x(2);
  j(kTheta2, 0) = -m.b_m0;
  j(kTheta2, 1) = 1.0;
  j(kTheta2, 2) = theta(kTheta2);
  j(kTheta0, 0) = 1.0;
  j(kTheta0, 2) = theta(kTheta0);
  if constexpr (HasOffset) {
    j(kThetaOffset, 2) = (1.0 + m.b_m0) * theta(kThetaOffset);
    j(kThetaOffset, 4) = 1.0;
  }
  return j;
}

// The plant of an ARX estimate vector of either size (with or without the offset c).
template <bool HasOffset>
ident::SecondOrderPlant plant_from_estimate(const SecondOrderTheta<HasOffset>& x) {
  return ident::second_order_from_arx(x);
}

}  // namespace cmracd::control
