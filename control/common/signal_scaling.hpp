#pragma once
// Per-unit scaling: the robust laws adapt on signals mapped to [0, 1] over
// the profile's ranges, so that one set of gains carries from plant to plant
// (the seed needed gamma = 1e-9 on raw torque; §5.1.2). Identity scaling
// (offset 0, span 1) reproduces the seed's raw-unit laws.
#include <cmath>
#include <stdexcept>
#include <string>

#include "control/common/rule_violation.hpp"

namespace cmracd::control {

struct LinearRange {
  double min = 0.0;
  double max = 1.0;

  double span() const { return max - min; }
};

struct SignalScaling {
  LinearRange output{0.0, 1.0};  // y, r, y_m (e.g. 0-5000 Nm)
  LinearRange input{0.0, 1.0};   // u (e.g. 0-10 V)

  static SignalScaling identity() { return {}; }
};

// The rules of a robust law's per-unit ranges, the same in both orders, with
// the broken key named (`who` starts the message). Without an offset
// parameter both ranges must start at 0: per unit, a nonzero minimum adds a
// constant to the plant (c = (R_p(1) m_y - k_p Z_p(1) m_u) / S_y for eq. 2.27,
// C of first_order/detail/units.hpp) that no parameter can absorb, and at
// theta* the loop would sit off the reference model.
inline void check_scaling_rules(const SignalScaling& s, bool has_offset, const std::string& who) {
  const auto range_ok = [](const LinearRange& r) { return std::isfinite(r.min) && std::isfinite(r.max) && r.max > r.min; };
  if (!range_ok(s.output))
    throw RuleViolation("scaling.output_max", who + ": scaling: output_max must be finite and greater than output_min");
  if (!range_ok(s.input))
    throw RuleViolation("scaling.input_max", who + ": scaling: input_max must be finite and greater than input_min");
  if (!has_offset && (s.output.min != 0.0 || s.input.min != 0.0))
    throw RuleViolation(s.output.min != 0.0 ? "scaling.output_min" : "scaling.input_min",
                        who + ": scaling.output_min and scaling.input_min must be 0 without an offset parameter " +
                            "(offset: false): a shifted per-unit range adds a constant to the plant that the law " +
                            "cannot match (use offset: true)");
}

}  // namespace cmracd::control
