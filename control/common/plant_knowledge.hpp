#pragma once
// What is known of the plant before adaptation, in the profile's `plant:`
// section for both orders. The sign of the high-frequency gain is the one
// piece of prior knowledge every MRAC needs (seed §2.1.3: sgn(b_p) for the
// first order, sgn(k_p) for the second, eq. 2.27).
#include <limits>

namespace cmracd::control {

struct PlantKnowledge {
  int gain_sign = 1;  // sgn(b_p) (first order) or sgn(k_p) (second order): +1 or -1
  // First order only, engineering units (output units per input unit per tick).
  // The second order bounds its gain relative to the model's: robust.rho_min, rho_max.
  double gain_abs_min = std::numeric_limits<double>::quiet_NaN();  // CMRAC robust: |b^| kept >= this
  double gain_abs_max = std::numeric_limits<double>::quiet_NaN();  // robust: stability bound on |b_p|
};

}  // namespace cmracd::control
