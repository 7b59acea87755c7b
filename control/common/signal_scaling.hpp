#pragma once
// Per-unit scaling: the robust laws adapt on signals mapped to [0, 1] over
// the profile's ranges, so that one set of gains carries from plant to plant
// (the seed needed gamma = 1e-9 on raw torque; §5.1.2). Identity scaling
// (offset 0, span 1) reproduces the seed's raw-unit laws.
#include <cmath>
#include <stdexcept>
#include <string>

namespace cmracd::control {

struct LinearRange {
  double min = 0.0;
  double max = 1.0;

  double span() const { return max - min; }
  double to_pu(double v) const { return (v - min) / span(); }
  double from_pu(double pu) const { return min + pu * span(); }
  void validate(const char* what) const {
    if (!std::isfinite(min) || !std::isfinite(max) || !(max > min))
      throw std::invalid_argument(std::string(what) + ": range needs finite min < max");
  }
};

struct SignalScaling {
  LinearRange output{0.0, 1.0};  // y, r, y_m (e.g. 0-5000 Nm)
  LinearRange input{0.0, 1.0};   // u (e.g. 0-10 V)

  static SignalScaling identity() { return {}; }
  void validate() const {
    output.validate("output scaling");
    input.validate("input scaling");
  }
};

}  // namespace cmracd::control
