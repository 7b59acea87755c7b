#pragma once
// The coordinates a first-order law adapts in (common/per_unit.hpp), with the
// first-order parameter maps. The seed form works on raw engineering values
// (identity); the robust form on per-unit signals (signal_scaling.hpp):
// Y = (y - m_y) / S_y for y, r, y_m and U = (u - m_u) / S_u.
//
// The plant y(t+1) = -a_p y + b_p u + c seen in per-unit is again first order,
// with the same pole and
//   B = b_p S_u / S_y,   C = (-a_p m_y + b_p m_u + c - m_y) / S_y,
// and the reference model gains the constant c_m = (b_m - 1 - a_m) m_y / S_y
// (zero at unity DC gain). The control law U = theta' Y + k' R (+ d') is the
// engineering law u = theta y + k r (+ d) exactly when
//   theta = theta' S_u / S_y,  k = k' S_u / S_y,  d = m_u + S_u d' - m_y (theta + k).
// Without an offset parameter nothing can absorb the constants C and c_m, so
// the ranges must then start at zero (checked by the laws' configuration).
#include "control/common/per_unit.hpp"
#include "control/first_order/matching.hpp"

namespace cmracd::control {

template <bool HasOffset>
class FirstOrderUnits : public PerUnit {
 public:
  static constexpr int kN = kFirstOrderParameters<HasOffset>;
  using Params = FirstOrderParameters<HasOffset>;  // [theta, k (, d)] or [-a_p, b_p (, c)]
  using Jacobian = ident::Matrix<kN>;

  explicit FirstOrderUnits(const SignalScaling& s) : PerUnit(s) {}

  // c_m of the reference model in these coordinates.
  double model_offset(const FirstOrderReferenceModel& m) const { return (m.b_m - 1.0 - m.a_m) * m_y_ / s_y_; }

  // varpi(t) = [Y(t), R(t) (, 1)] from engineering y and r.
  Params regressor(double y, double r) const {
    Params v;
    v(kTheta) = output(y);
    v(kGain) = output(r);
    if constexpr (HasOffset) v(kOffset) = 1.0;
    return v;
  }

  Params parameters_to_law(const Params& eng) const {
    Params p;
    p(kTheta) = eng(kTheta) * s_y_ / s_u_;
    p(kGain) = eng(kGain) * s_y_ / s_u_;
    if constexpr (HasOffset) p(kOffset) = (eng(kOffset) - m_u_ + m_y_ * (eng(kTheta) + eng(kGain))) / s_u_;
    return p;
  }
  Params parameters_to_engineering(const Params& law) const {
    Params p;
    p(kTheta) = law(kTheta) * s_u_ / s_y_;
    p(kGain) = law(kGain) * s_u_ / s_y_;
    if constexpr (HasOffset) p(kOffset) = m_u_ + s_u_ * law(kOffset) - m_y_ * (p(kTheta) + p(kGain));
    return p;
  }

  // ARX vector [-a_p, b_p (, c)]: law = J eng + j0 (the map above).
  Jacobian arx_jacobian() const {
    Jacobian j = Jacobian::Zero();
    j(0, 0) = 1.0;
    j(1, 1) = s_u_ / s_y_;
    if constexpr (HasOffset) {
      j(2, 0) = m_y_ / s_y_;
      j(2, 1) = m_u_ / s_y_;
      j(2, 2) = 1.0 / s_y_;
    }
    return j;
  }
  Params arx_to_law(const Params& eng) const {
    Params p = arx_jacobian() * eng;
    if constexpr (HasOffset) p(2) -= m_y_ / s_y_;
    return p;
  }
  Params arx_to_engineering(const Params& law) const {
    Params p;
    p(0) = law(0);
    p(1) = law(1) * s_y_ / s_u_;
    if constexpr (HasOffset) p(2) = law(2) * s_y_ + m_y_ - m_y_ * p(0) - m_u_ * p(1);
    return p;
  }
  // An identifier's P in law coordinates: S_y^2 J P J^T. P of RLS/RIV is not
  // the covariance but (P0^-1 + sum v phi^T)^-1, the covariance over the
  // equation-noise variance, and that variance shrinks by S_y^2 in per unit
  // (Y = (y - m_y) / S_y). With phi_eng = A phi_law (A = S_y J^T) the
  // per-unit estimator started at J theta0 + j0 with P0' = A^T P0 A keeps
  // P' = A^T P A and theta' = J theta + j0 at every step: the same estimator.
  // J P0 J^T alone weights an engineering prior S_y^2 times tighter.
  Jacobian estimator_p_to_law(const Jacobian& p_eng) const {
    const Jacobian j = arx_jacobian();
    return s_y_ * s_y_ * (j * p_eng * j.transpose());
  }
};

}  // namespace cmracd::control
