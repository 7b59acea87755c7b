#pragma once
// Pieces MRAC-2 and CMRAC-2 share: the units their laws work in, the checks of
// the configuration fields they have in common, and the telemetry record.
//   seed form:   engineering units (the thesis's gammas are for raw torque and volts);
//   robust form: per unit over the profile's ranges (signal_scaling.hpp).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "control/common/adaptation_form.hpp"
#include "control/common/controller_io.hpp"
#include "control/common/reference_model.hpp"
#include "control/common/signal_scaling.hpp"
#include "ident/linear_algebra.hpp"

namespace cmracd::control {

class WorkUnits {
 public:
  WorkUnits(AdaptationForm form, const SignalScaling& scaling)
      : per_unit_(form == AdaptationForm::robust), scaling_(scaling) {}
  double y_in(double y_eng) const { return per_unit_ ? scaling_.output.to_pu(y_eng) : y_eng; }
  double u_in(double u_eng) const { return per_unit_ ? scaling_.input.to_pu(u_eng) : u_eng; }
  double y_out(double y_work) const { return per_unit_ ? scaling_.output.from_pu(y_work) : y_work; }
  double u_out(double u_work) const { return per_unit_ ? scaling_.input.from_pu(u_work) : u_work; }
  // An output difference (an error) from working to engineering units.
  double dy_out(double dy_work) const { return per_unit_ ? dy_work * scaling_.output.span() : dy_work; }

 private:
  bool per_unit_;
  SignalScaling scaling_;
};

template <int N>
void validate_common(const std::string& who, AdaptationForm form, const SecondOrderReferenceModel& model,
                     double k_p_sign, const SignalScaling& scaling, const ident::Vector<N>& theta0) {
  try {
    model.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(who + ": reference_model: " + e.what());
  }
  if (!(k_p_sign == 1.0 || k_p_sign == -1.0))
    throw std::invalid_argument(who + ": k_p_sign must be +1 or -1 (the known sign of k_p), got " +
                                std::to_string(k_p_sign));
  if (!theta0.allFinite()) throw std::invalid_argument(who + ": theta0 must be finite");
  if (form == AdaptationForm::robust) {
    try {
      scaling.validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(who + ": scaling: " + e.what());
    }
    // Per unit, y_pu = (y - y_min) / S_y and u_pu = (u - u_min) / S_u: a nonzero
    // minimum adds the constant c = (R_p(1) y_min - k_p Z_p(1) u_min) / S_y to the
    // plant of eq. 2.27, which [k, theta1, theta2, theta0] cannot match: at theta* the
    // loop would sit off the reference model (201 Nm on a 1000-5000 Nm range). The
    // offset form (HasOffset, d* of docs section 2) matches it.
    if (N == 4 && (scaling.output.min != 0.0 || scaling.input.min != 0.0))
      throw std::invalid_argument(who + ": scaling.output.min and scaling.input.min must be 0 without an offset " +
                                  "parameter: a shifted per-unit range adds a constant to the plant that theta^T " +
                                  "varpi cannot match (use the offset form, HasOffset = true)");
  }
}

// sgn(k*) = sgn(k_m) sgn(k_p) = sgn(rho), rho = k_p / k_m.
inline double rho_sign(const SecondOrderReferenceModel& m, double k_p_sign) { return m.k_m > 0.0 ? k_p_sign : -k_p_sign; }

template <int N>
void copy_to(std::array<double, kMaxTelemetryParameters>& dst, std::uint8_t& n, const ident::Vector<N>& v) {
  static_assert(N <= kMaxTelemetryParameters, "telemetry holds at most kMaxTelemetryParameters values");
  for (int i = 0; i < N; ++i) dst[static_cast<std::size_t>(i)] = v(i);
  n = static_cast<std::uint8_t>(N);
}

}  // namespace cmracd::control
