#pragma once
// The industrial baseline every adaptive result is compared against: a
// discrete PI on the error y_m - y, where y_m is the output of the same
// reference model the adaptive controllers track (so the comparison is of
// tracking the same trajectory), with back-calculation anti-windup driven by
// the value actually applied (Åström & Hägglund, Advanced PID Control §3.5):
//   v(t) = K_p e(t) + I(t),   I(t+1) = I(t) + K_i T e(t) + (T / T_t)(u_applied(t) - v(t))
// The correction for tick t is applied at t+1, when u_applied(t) is known.
#include <stdexcept>
#include <string>

#include "control/common/controller_io.hpp"
#include "control/common/reference_model.hpp"

namespace cmracd::control {

enum class ReferenceModelOrder { none, first, second };

struct PiConfig {
  double kp = 1.0;             // proportional gain, u units per y unit
  double ki_per_s = 0.1;       // integral gain K_i = K_p / T_i, per second
  double tracking_time_s = 0;  // anti-windup T_t; 0 means T_t = T_i = K_p / K_i
  double period_s = 1.0;
  ReferenceModelOrder reference_order = ReferenceModelOrder::first;
  FirstOrderReferenceModel first{};
  SecondOrderReferenceModel second{};

  // Lambda (IMC) tuning from a first-order-plus-dead-time model
  // K e^{-theta s} / (tau s + 1): K_p = tau / (K (lambda + theta)), T_i = tau.
  static PiConfig lambda_tuned(double plant_gain, double tau_s, double dead_time_s, double lambda_s,
                               double period_s);
  void validate() const;
};

struct PiState {
  double integral = 0.0;
  double v_prev = 0.0;   // unsaturated command of the last tick
  double r_prev = 0.0;   // reference of the last tick (drives the reference model)
  FirstOrderFilterState ym1{};
  SecondOrderFilterState ym2{};
  ControlTelemetry telemetry{};
};

class PiController {
 public:
  using Config = PiConfig;
  using State = PiState;

  explicit PiController(const PiConfig& config);

  const PiConfig& config() const { return config_; }

  // The start contract of every law (y0, u0, r0): a bumpless start with the
  // reference model in equilibrium at the measured output y0 (so y_m starts
  // where the plant is) and the integral at the command u0. r0 is not needed.
  PiState initial_state(double y0 = 0.0, double u0 = 0.0, double r0 = 0.0) const;

  // kp, ki and the integral: ControlTelemetry's theta.
  static TelemetryColumns telemetry_columns() { return {{"kp", "ki_per_s", "integral"}, {}, {}}; }

  double step(PiState& s, const ControlInput& in) const;

 private:
  PiConfig config_;
  double tracking_time_s_;
};

}  // namespace cmracd::control
