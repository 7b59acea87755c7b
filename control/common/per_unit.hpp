#pragma once
// The coordinates every adaptive law works in (both orders). The seed form
// works on raw engineering values (identity scaling: the thesis's gammas are
// for raw torque and volts); the robust form on per-unit signals over the
// profile's ranges (signal_scaling.hpp):
//   Y = (y - m_y) / S_y  for y, r, y_m;   U = (u - m_u) / S_u  for u.
// With identity scaling (m = 0, S = 1) every map returns its argument.
// Parameter maps are order-specific (first_order/detail/units.hpp).
#include "control/common/adaptation_form.hpp"
#include "control/common/signal_scaling.hpp"

namespace cmracd::control {

class PerUnit {
 public:
  explicit PerUnit(const SignalScaling& s)
      : m_y_(s.output.min), s_y_(s.output.span()), m_u_(s.input.min), s_u_(s.input.span()) {}
  // The coordinates of `form`: per unit for the robust form, raw for the seed's.
  static PerUnit for_form(AdaptationForm form, const SignalScaling& s) {
    return PerUnit(form == AdaptationForm::robust ? s : SignalScaling::identity());
  }

  double output(double y) const { return (y - m_y_) / s_y_; }  // y, r, y_m
  double output_to_engineering(double y) const { return m_y_ + s_y_ * y; }
  double error(double e) const { return e / s_y_; }             // differences of outputs
  double error_to_engineering(double e) const { return e * s_y_; }
  double input(double u) const { return (u - m_u_) / s_u_; }
  double input_to_engineering(double u) const { return m_u_ + s_u_ * u; }
  double gain(double b) const { return b * s_u_ / s_y_; }  // an output-per-input gain

 protected:
  double m_y_, s_y_, m_u_, s_u_;
};

}  // namespace cmracd::control
