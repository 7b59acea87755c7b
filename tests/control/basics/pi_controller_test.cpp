#include "control/common/pi_controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "control/common/output_chain.hpp"

namespace cmracd::control {
namespace {

// The heater of issue 3: T = 0.25 s, time constant 30 s, 6 degC/V above a
// 20 degC ambient, command 0-5 V. Exact ZOH discretization:
//   y(t+1) = p y(t) + (1 - p)(20 + 6 u(t)),  p = exp(-0.25/30).
struct Heater {
  double p = std::exp(-0.25 / 30.0);
  double y = 20.0;
  double step(double u) {
    y = p * y + (1.0 - p) * (20.0 + 6.0 * u);
    return y;
  }
};

PiConfig heater_pi() {
  // lambda = 10 s, no dead time: K_p = 30 / (6 * 10) = 0.5 V/degC, T_i = 30 s.
  auto c = PiConfig::lambda_tuned(6.0, 30.0, 0.0, 10.0, 0.25);
  c.reference_order = ReferenceModelOrder::first;
  c.first = FirstOrderReferenceModel::from_time_constant(10.0, 0.25);
  return c;
}

TEST(PiController, LambdaTuningFormula) {
  const auto c = heater_pi();
  EXPECT_DOUBLE_EQ(c.kp, 0.5);
  EXPECT_DOUBLE_EQ(c.ki_per_s, 0.5 / 30.0);
}

struct RunResult {
  double final_error;
  double max_overshoot;
};

RunResult run_step(const PiController& pi, double setpoint, int ticks, double rate_limit) {
  Heater plant;
  OutputChainConfig oc{0.0, 5.0, rate_limit, 0.25};
  OutputChainState os{0.0};
  auto s = pi.initial_state(20.0, 0.0);
  double u_applied = 0.0;
  bool limited = false;
  RunResult r{0.0, 0.0};
  for (int t = 0; t < ticks; ++t) {
    const double y = plant.y;
    const double u = pi.step(s, ControlInput{setpoint, y, u_applied, limited, true});
    const auto out = condition(oc, os, u);
    u_applied = out.u;
    limited = out.limited();
    plant.step(u_applied);
    r.max_overshoot = std::max(r.max_overshoot, plant.y - setpoint);
    r.final_error = s.telemetry.e_c;
  }
  return r;
}

TEST(PiController, TracksTheReferenceModelWithoutSteadyStateError) {
  const PiController pi(heater_pi());
  // 40 degC needs u = 20/6 = 3.3 V: inside the range; 10 minutes = 2400 ticks.
  const auto r = run_step(pi, 40.0, 2400, 1e9);
  EXPECT_LT(std::fabs(r.final_error), 1e-3);
}

TEST(PiController, AntiWindupLimitsOvershootAfterSaturation) {
  // 48 degC needs 4.67 V; the step asks for far more at first, so u sits at
  // 5 V for a while. Without anti-windup (T_t huge) the integral winds up
  // and the temperature overshoots; with T_t = T_i it does not as much.
  auto c = heater_pi();
  c.first = FirstOrderReferenceModel::from_time_constant(1.0, 0.25);  // a fast target: long saturation
  const auto with = run_step(PiController(c), 48.0, 4800, 1e9);
  c.tracking_time_s = 1e12;
  const auto without = run_step(PiController(c), 48.0, 4800, 1e9);
  EXPECT_LT(with.max_overshoot, 0.5 * without.max_overshoot)
      << "with anti-windup " << with.max_overshoot << " degC, without " << without.max_overshoot;
  EXPECT_LT(std::fabs(with.final_error), 1e-3);
}

TEST(PiController, RejectsBadConfig) {
  auto c = heater_pi();
  c.ki_per_s = 0.0;
  EXPECT_THROW(PiController{c}, std::invalid_argument);
  c = heater_pi();
  c.ki_per_s = -0.1;  // opposite sign to kp
  EXPECT_THROW(PiController{c}, std::invalid_argument);
  c = heater_pi();
  c.tracking_time_s = 0.1;  // shorter than the period
  EXPECT_THROW(PiController{c}, std::invalid_argument);
}

}  // namespace
}  // namespace cmracd::control
