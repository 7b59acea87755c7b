// Two ticks of the seed CMRAC-2 law, eq. (2.40)-(2.43), worked by hand from the
// thesis's equations (values below computed from the seed's text, not by the code
// under test). The identifier is warm-started at the true plant and fed the
// plant's own equilibrium, so its prediction error is 0 and its estimate stays.
//
// Plant (2.27): k_p = 0.5, b_p0 = 0.2, a_p1 = -1.0, a_p2 = 0.21 (poles 0.7, 0.3);
//   ARX estimate x = [-a_p1, -a_p2, k_p, k_p b_p0] = [1.0, -0.21, 0.5, 0.1].
// Model (2.28): a_m1 = -1, a_m2 = 0.25, k_m = 0.25, b_m0 = 0 (poles 0.5, 0.5; DC gain 1);
//   filters omega = (.) / (z + b_m0) = (.) / z: omega1(t) = u(t-1), omega2(t) = y(t-1).
// Matching: k* = k_m / k_p = 0.5, theta1* = b_m0 - b_p0 = -0.2,
//   theta2* = (a_p2 - a_m2) / k_p = -0.08, theta0* = (a_p1 - a_m1) / k_p = 0.
// theta(0) = theta* + [0.1, 0.05, -0.02, 0.04] = [0.6, -0.15, -0.1, 0.04]; gamma = 0.1, sgn(k_p) = +1.
// Equilibrium y0 = 0.6, u0 = 0.21 (y0 = k_p (1 + b_p0) / (1 + a_p1 + a_p2) u0 = 0.6 / 0.21 u0).
//
// Tick 1 (r = 1, y = 0.6, applied u = 0.21): y_m(1) = 0.6 (bumpless start), e_c = 0, so only the
// e_cl terms act. (2.32)-(2.35) with k^_p = k_p, b^_p0 = b_p0, a^ = a:
//   e_k = k^_p k - k_m = 0.3 - 0.25 = 0.05;  e_theta1 = theta1 + b^_p0 - b_m0 = 0.05;
//   e_theta2 = k^_p theta2 - (a^_p2 - a_m2) = -0.05 + 0.04 = -0.01;  e_theta0 = k^_p theta0 - (a^_p1 - a_m1) = 0.02.
//   theta(1) = theta(0) - gamma [e_k, e_theta1, e_theta2, e_theta0] = [0.595, -0.155, -0.099, 0.038].
//   u(1) = theta(1)^T [r, omega1, omega2, y] = 0.595 - 0.155 * 0.21 - 0.099 * 0.6 + 0.038 * 0.6 = 0.52585.
// Tick 2 (r = 1, y = 0.6, applied u = 0.21 again, the valve held):
//   y_m(2) = -a_m1 y_m(1) - a_m2 y_m(0) + k_m r(1) = 0.6 - 0.15 + 0.25 = 0.7, e_c = 0.6 - 0.7 = -0.1;
//   omega_bar = [y_m, W_m omega1, W_m omega2, W_m y] = [0.7, 0.21, 0.6, 0.6] (the last three at rest);
//   N_c = 1 + 0.49 + 0.0441 + 0.36 + 0.36 = 2.2541;
//   direct part -gamma e_c omega_bar / (k_m N_c) = 0.01 / 0.563525 omega_bar = 0.0177454416 omega_bar;
//   e_cl at theta(1): e_k = 0.2975 - 0.25 = 0.0475, e_theta1 = 0.045, e_theta2 = -0.0495 + 0.04 = -0.0095,
//   e_theta0 = 0.019;
//   theta(2) = theta(1) + 0.0177454416 [0.7, 0.21, 0.6, 0.6] - 0.1 [0.0475, 0.045, -0.0095, 0.019]
//            = [0.6026718091, -0.1557734573, -0.0874027350, 0.0467472650].
#include <gtest/gtest.h>

#include "control/second_order/cmrac.hpp"

namespace cmracd::control {
namespace {

using Theta = SecondOrderTheta<false>;

CmracSecondOrder<false> hand_cmrac() {
  CmracSecondOrderConfig<false> c;
  c.form = AdaptationForm::seed;
  c.reference_model.a_m1 = -1.0;
  c.reference_model.a_m2 = 0.25;
  c.reference_model.k_m = 0.25;
  c.reference_model.b_m0 = 0.0;
  c.plant.gain_sign = 1;
  c.identifier.kind = IdentifierKind::rls;
  c.identifier.rls.forgetting = ident::Forgetting::none;
  c.identifier.rls.theta0 << 1.0, -0.21, 0.5, 0.1;
  c.identifier.rls.p0 = ident::Matrix<4>::Identity();
  c.theta0 << 0.6, -0.15, -0.1, 0.04;
  c.seed.gamma = 0.1;
  return CmracSecondOrder<false>(c);
}

TEST(SeedCmracHandStep, TwoTicksOfEquations240To243) {
  const auto c = hand_cmrac();
  auto s = c.initial_state(0.6, 0.21, 1.0);

  const double u1 = c.step(s, {1.0, 0.6, 0.21, false, true});
  EXPECT_NEAR(s.telemetry.ym, 0.6, 1e-15);
  EXPECT_NEAR(s.telemetry.e_c, 0.0, 1e-15);
  EXPECT_LT((s.theta - Theta(0.595, -0.155, -0.099, 0.038)).norm(), 1e-12);
  EXPECT_NEAR(u1, 0.52585, 1e-12);
  EXPECT_EQ(s.telemetry.indirect, IndirectStep::taken);

  const double u2 = c.step(s, {1.0, 0.6, 0.21, false, true});
  EXPECT_NEAR(s.telemetry.ym, 0.7, 1e-15);
  EXPECT_NEAR(s.telemetry.e_c, -0.1, 1e-15);
  EXPECT_NEAR(s.n_c, 2.2541, 1e-12);
  const Theta theta2(0.6026718091, -0.1557734573, -0.0874027350, 0.0467472650);
  EXPECT_LT((s.theta - theta2).norm(), 1e-9);
  EXPECT_NEAR(u2, theta2.dot(Theta(1.0, 0.21, 0.6, 0.6)), 1e-9);
  // The identifier saw its own prediction: the estimate did not move.
  EXPECT_LT((c.identifier().theta(s.identifier) - Theta(1.0, -0.21, 0.5, 0.1)).norm(), 1e-12);
}

}  // namespace
}  // namespace cmracd::control
