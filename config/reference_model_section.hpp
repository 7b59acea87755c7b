#pragma once
// The `reference_model:` key of a controller section, shared by every law:
//   reference_model: {order: 1, time_constant_s: 10}
//   reference_model: {order: 2, natural_frequency_rad_s: 20, damping: 0.8, b_m0: 0}
//   reference_model: {order: 2, poles: [0.70, 0.99005], b_m0: 0}       # real poles, unity DC gain
//   reference_model: {order: 1, a_m: -0.99, b_m: 0.01}          # seed coefficients (eq. 2.2)
//   reference_model: {order: 2, a_m1: .., a_m2: .., k_m: .., b_m0: ..}  # eq. 2.8
#include <ostream>

#include "control/common/pi_controller.hpp"
#include "control/common/reference_model.hpp"

namespace cmracd::config {

class YamlSection;

struct ReferenceModelChoice {
  control::ReferenceModelOrder order = control::ReferenceModelOrder::first;
  control::FirstOrderReferenceModel first{};
  control::SecondOrderReferenceModel second{};
};

// Reads controller.reference_model (required).
ReferenceModelChoice parse_reference_model(const YamlSection& controller, double period_s);

// "  reference_model: {...}\n" in coefficient form (eq. 2.2 / 2.8), indented
// under `controller:`; parse_reference_model reads it back to the same model.
void describe_reference_model(std::ostream& os, const control::FirstOrderReferenceModel& m);
void describe_reference_model(std::ostream& os, const control::SecondOrderReferenceModel& m);

}  // namespace cmracd::config
