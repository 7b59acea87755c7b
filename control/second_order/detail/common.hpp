#pragma once
// Pieces MRAC-2 and CMRAC-2 share: the checks of the configuration fields
// they have in common and the telemetry record. Their units are those of
// every law (common/per_unit.hpp):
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
#include "control/common/per_unit.hpp"
#include "control/common/plant_knowledge.hpp"
#include "control/common/signal_scaling.hpp"
#include "ident/linear_algebra.hpp"

namespace cmracd::control {

template <int N>
void validate_common(const std::string& who, AdaptationForm form, const SecondOrderReferenceModel& model,
                     int k_p_sign, const SignalScaling& scaling, const ident::Vector<N>& theta0) {
  try {
    model.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(who + ": reference_model: " + e.what());
  }
  if (!(k_p_sign == 1 || k_p_sign == -1))
    throw std::invalid_argument(who + ": plant.gain_sign must be +1 or -1 (the known sign of k_p), got " +
                                std::to_string(k_p_sign));
  if (!theta0.allFinite()) throw std::invalid_argument(who + ": theta0 must be finite");
  // Without the offset parameter (N = 4), [k, theta1, theta2, theta0] cannot match
  // the constant a shifted range adds to eq. 2.27 (201 Nm off the reference model on
  // a 1000-5000 Nm range); the offset form (d* of docs section 2) matches it.
  if (form == AdaptationForm::robust) check_scaling_rules(scaling, N == 5, who);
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
