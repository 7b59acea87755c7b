#pragma once
// The control sensitivity signals of the second-order MRAC and CMRAC, seed
// §2.1.3 (after eq. 2.9) in their discrete form:
//   omega1(t+1) = Lambda omega1(t) + h u(t),   omega1 = h / (z - Lambda) u
//   omega2(t+1) = Lambda omega2(t) + h y(t),   omega2 = h / (z - Lambda) y
// with the seed's choice Lambda = -b_m0 (the reference model's zero), h = 1,
// so omega = u / (z + b_m0): strictly proper, so that u(t) = theta^T varpi(t)
// with varpi(t) = [r(t), omega1(t), omega2(t), y(t)] is causal.
// Fed the value actually applied (DESIGN.md), not the controller's command.
#include <cmath>
#include <stdexcept>
#include <string>

#include "control/common/reference_model.hpp"

namespace cmracd::control {

struct SensitivityFilterState {
  double omega1 = 0.0;  // filtered input at t
  double omega2 = 0.0;  // filtered output at t
};

class SensitivityFilters {
 public:
  SensitivityFilters(double lambda, double h) : lambda_(lambda), h_(h) {
    if (!(std::fabs(lambda) < 1.0))
      throw std::invalid_argument("sensitivity filters: |Lambda| must be < 1 (stable filter), got " +
                                  std::to_string(lambda));
    if (!std::isfinite(h) || h == 0.0) throw std::invalid_argument("sensitivity filters: h must be finite and nonzero");
  }
  // The seed's choice: Lambda = -b_m0, h = 1.
  static SensitivityFilters for_model(const SecondOrderReferenceModel& m) { return {-m.b_m0, 1.0}; }

  double lambda() const { return lambda_; }
  double h() const { return h_; }

  // From the state at t and the inputs at t to the state at t+1.
  void advance(SensitivityFilterState& s, double u, double y) const {
    s.omega1 = lambda_ * s.omega1 + h_ * u;
    s.omega2 = lambda_ * s.omega2 + h_ * y;
  }

  // Equilibrium at constant u, y: omega = h u / (1 - Lambda).
  SensitivityFilterState steady_state(double u, double y) const {
    return {h_ * u / (1.0 - lambda_), h_ * y / (1.0 - lambda_)};
  }

 private:
  double lambda_;
  double h_;
};

}  // namespace cmracd::control
