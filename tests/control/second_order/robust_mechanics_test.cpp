// The robust form's mechanics one piece at a time, on small hand-checkable
// numbers: one augmented-error step, block decimation, the freezes (operator,
// saturation, lost excitation), the dead zone, projection of theta and of the
// estimates, the indirect step, leakage, non-finite inputs, warm starts.
#include <gtest/gtest.h>

#include <cmath>

#include "control/second_order/cmrac.hpp"
#include "control/second_order/mrac.hpp"
#include "testing/water_brake_configs.hpp"

namespace cmracd::control {
namespace {

using Theta = SecondOrderTheta<false>;

MracSecondOrderConfig<false> unit_mrac() { return test::unit_mrac_robust(); }

// At equilibrium y0 = r0 = 0.5, u0 = 0.4 (b_m0 = 0: omega1 = u(t-1), omega2 = y(t-1)):
//   zeta = W_m [r, omega1, omega2, y] = [0.5, 0.4, 0.5, 0.5], u_f = 0.4, y_m = 0.5.
// One tick with y = 0.6: e = 0.1, xi = u_f - theta^T zeta = 0.4 - 0.35 = 0.05,
//   eps = e - rho^ xi = 0.05, m^2 = 1 + 0.91 + 0.0025 = 1.9125,
//   theta -= 0.5 * 0.05 / 1.9125 * zeta = 0.0130719 zeta, rho^ += 0.5 * 0.05 * 0.05 / 1.9125.
TEST(SecondOrderRobustLaw, OneAugmentedErrorStepByHand) {
  const MracSecondOrder<false> c(unit_mrac());
  auto s = c.initial_state(0.5, 0.4, 0.5);
  c.step(s, {0.5, 0.6, 0.4, false, true});
  const Theta zeta(0.5, 0.4, 0.5, 0.5);
  const Theta expected = unit_mrac().theta0 - (0.5 * 0.05 / 1.9125) * zeta;
  EXPECT_LT((s.theta - expected).norm(), 1e-14);
  EXPECT_NEAR(s.rho, 1.0 + 0.5 * 0.05 * 0.05 / 1.9125, 1e-15);
  EXPECT_NEAR(s.telemetry.adaptation_error, 0.05, 1e-15);
  EXPECT_NEAR(s.telemetry.e_c, 0.1, 1e-15);
  // u(t) = theta(t)^T varpi(t), varpi = [r, omega1, omega2, y] = [0.5, 0.4, 0.5, 0.6].
  EXPECT_NEAR(s.telemetry.u, expected.dot(Theta(0.5, 0.4, 0.5, 0.6)), 1e-14);
}

TEST(SecondOrderRobustLaw, DecimationAdaptsOncePerBlockOnAverages) {
  auto cfg = unit_mrac();
  cfg.robust.adaptation_period_ticks = 4;
  const MracSecondOrder<false> c(cfg);
  auto s = c.initial_state(0.5, 0.4, 0.5);
  for (int t = 1; t <= 12; ++t) {
    const Theta before = s.theta;
    c.step(s, {0.5, 0.6, s.telemetry.u, false, true});
    EXPECT_EQ(s.theta == before, t % 4 != 0) << "tick " << t;
  }
  EXPECT_EQ(s.updates, 3u);
}

TEST(SecondOrderRobustLaw, FreezesOnOperatorCommandAndSaturation) {
  auto cfg = unit_mrac();
  cfg.robust.adaptation_period_ticks = 3;
  const MracSecondOrder<false> c(cfg);
  auto s = c.initial_state(0.5, 0.4, 0.5);
  c.step(s, {0.5, 0.6, 0.4, false, false});  // held on the first tick of the block
  c.step(s, {0.5, 0.6, 0.4, false, true});
  c.step(s, {0.5, 0.6, 0.4, false, true});
  EXPECT_EQ(s.theta, cfg.theta0);
  EXPECT_TRUE(s.telemetry.flags & kFrozenExternal);
  c.step(s, {0.5, 0.6, 0.4, true, true});  // limited once in the next block
  c.step(s, {0.5, 0.6, 0.4, false, true});
  c.step(s, {0.5, 0.6, 0.4, false, true});
  EXPECT_EQ(s.theta, cfg.theta0);
  EXPECT_TRUE(s.telemetry.flags & kFrozenSaturation);
  c.step(s, {0.5, 0.6, 0.4, false, true});
  c.step(s, {0.5, 0.6, 0.4, false, true});
  c.step(s, {0.5, 0.6, 0.4, false, true});
  EXPECT_NE(s.theta, cfg.theta0);  // a clean block adapts
}

TEST(SecondOrderRobustLaw, DeadZoneHoldsAndProjectionBounds) {
  auto cfg = unit_mrac();
  cfg.robust.dead_zone.absolute = 0.06;  // |eps| = 0.05 of the hand step is inside
  const MracSecondOrder<false> dz(cfg);
  auto s = dz.initial_state(0.5, 0.4, 0.5);
  dz.step(s, {0.5, 0.6, 0.4, false, true});
  EXPECT_EQ(s.theta, cfg.theta0);
  EXPECT_TRUE(s.telemetry.flags & kInDeadZone);

  cfg = unit_mrac();
  cfg.robust.bounds.lower = cfg.theta0;  // theta may only fall: every step is clipped back
  cfg.robust.bounds.upper = cfg.theta0 + Theta::Constant(1.0);
  const MracSecondOrder<false> box(cfg);
  s = box.initial_state(0.5, 0.4, 0.5);
  box.step(s, {0.5, 0.6, 0.4, false, true});
  EXPECT_EQ(s.theta, cfg.theta0);
  EXPECT_TRUE(s.telemetry.flags & kProjected);
}

TEST(SecondOrderRobustLaw, SigmaLeakagePullsTowardsThePrior) {
  auto cfg = unit_mrac();
  cfg.robust.leakage.kind = LeakageKind::sigma;
  cfg.robust.leakage.rate = 0.1;
  cfg.robust.leakage.prior = Theta::Zero();
  cfg.robust.leakage_towards_start = false;  // the default replaces the prior by theta0
  const MracSecondOrder<false> c(cfg);
  auto s = c.initial_state(0.5, 0.4, 0.5);
  c.step(s, {0.5, 0.6, 0.4, false, true});
  // The hand step plus -0.1 (theta - 0) of the theta before it.
  const Theta expected = 0.9 * cfg.theta0 - (0.5 * 0.05 / 1.9125) * Theta(0.5, 0.4, 0.5, 0.5);
  EXPECT_LT((s.theta - expected).norm(), 1e-14);
}

TEST(SecondOrderRobustLaw, NonFiniteInputIsRejectedAndStateHeld) {
  const MracSecondOrder<false> c(unit_mrac());
  auto s = c.initial_state(0.5, 0.4, 0.5);
  const auto before = s.signals.zeta[0].y;
  EXPECT_DOUBLE_EQ(c.step(s, {0.5, std::nan(""), 0.4, false, true}), 0.4);  // the last command
  EXPECT_EQ(s.telemetry.flags, kInputRejected);
  EXPECT_EQ(s.theta, unit_mrac().theta0);
  EXPECT_EQ(s.signals.zeta[0].y, before);
}

// CMRAC-2 on the per-unit water brake with a perfect warm-start estimate.
CmracSecondOrderConfig<false> exact_cmrac() {
  auto c = test::water_brake_cmrac_robust(IdentifierKind::rls, 1);
  c.start_at_certainty_equivalence = false;
  c.theta0 = test::water_brake_theta_star() + Theta(0.3, -0.2, 0.5, -0.5);  // wrong on purpose
  return c;
}

TEST(SecondOrderCmracRobust, IndirectStepWithUnitGainJumpsToCertaintyEquivalence) {
  // gamma_indirect = 1: theta <- theta - e_cl ./ grad = theta* of the estimate, after any
  // direct step. At equilibrium with y = y_m the direct step is zero.
  auto cfg = exact_cmrac();
  cfg.gamma_indirect = 1.0;
  const CmracSecondOrder<false> c(cfg);
  const double y0 = 2000.0, u0 = y0 / test::seed_water_brake_nm_per_v().dc_gain();
  auto s = c.initial_state(y0, u0, y0);
  c.step(s, {y0, y0, u0, false, true});
  const auto ce = matching_theta<false>(plant_from_estimate<false>(c.identifier().theta(s.identifier)),
                                        cfg.reference_model);
  EXPECT_LT((s.theta - ce).norm(), 1e-9);
  EXPECT_LT((ce - test::water_brake_theta_star()).norm(), 1e-6);
  // The reported e_cl are those of the theta before the update: k^_p (k - k*) for k.
  EXPECT_NEAR(s.telemetry.closed_loop_errors[kThetaK], test::seed_water_brake_per_unit().b1 * 0.3, 1e-7);
}

// Adaptation disabled (the supervisor's refill after a gap, whose regressors
// span it; later the operator's freeze): both steps and the identifier hold,
// since the block's data are not the plant's (issue 8: a 0.5 s dropout
// collapsed the gain estimate by 95 %). Saturation does not hold the
// identifier (it is told the applied u): see RobustDefaults.
TEST(SecondOrderCmracRobust, FreezesOnLostExcitationAndOnAHeldBlockTheIdentifierHoldsToo) {
  auto cfg = exact_cmrac();
  cfg.identifier.min_excitation_ratio = 0.99;  // a constant regressor never reaches it
  cfg.identifier.rls.excitation.eval_every = 1;
  const CmracSecondOrder<false> c(cfg);
  const double y0 = 2000.0, u0 = y0 / test::seed_water_brake_nm_per_v().dc_gain();
  auto s = c.initial_state(y0, u0, y0);
  c.step(s, {y0, y0 + 50.0, u0, false, true});
  EXPECT_TRUE(s.telemetry.flags & kFrozenExcitation);
  EXPECT_EQ(s.theta, cfg.theta0);

  const CmracSecondOrder<false> held(exact_cmrac());
  s = held.initial_state(y0, u0, y0);
  const auto x0 = held.identifier().theta(s.identifier);
  held.step(s, {y0, y0 + 50.0, u0, false, false});
  EXPECT_EQ(held.identifier().theta(s.identifier), x0);
  EXPECT_EQ(s.theta, exact_cmrac().theta0);
  EXPECT_TRUE(s.telemetry.flags & kFrozenExternal);
}

TEST(SecondOrderCmracRobust, ExcitationMonitorRunsOnlyWhenItsRatioIsRead) {
  // min_excitation_ratio 0 (the profiles' default): nobody reads the ratio, so
  // the monitor is off and no tick pays for its eigen-solve; > 0: it runs.
  for (const double min_ratio : {0.0, 1e-6}) {
    auto cfg = exact_cmrac();
    cfg.identifier.min_excitation_ratio = min_ratio;
    cfg.identifier.rls.excitation.eval_every = 1;
    const CmracSecondOrder<false> c(cfg);
    EXPECT_EQ(c.identifier().config().rls.excitation.enabled, min_ratio > 0.0);
    const double y0 = 2000.0, u0 = y0 / test::seed_water_brake_nm_per_v().dc_gain();
    auto s = c.initial_state(y0, u0, y0);
    for (int k = 0; k < 200; ++k) c.step(s, {y0 + 100.0 * (k % 7), y0 + 50.0 * (k % 5), u0 + 0.1 * (k % 3), false, true});
    EXPECT_EQ(s.identifier.rls.excitation.started, min_ratio > 0.0);
    if (min_ratio > 0.0) {
      EXPECT_GT(s.identifier.rls.excitation.ratio, 0.0);
    }
  }
}

TEST(SecondOrderCmracRobust, EstimatesAreProjectedForAStableZeroCancellation) {
  // Warm start with b^_p0 = -1.5 (zero outside the unit circle: the cancellation would be
  // unstable), then with k^_p below rho_min |k_m|: after one update |b^_p0| <= b_p0_max
  // and k^_p >= rho_min |k_m|.
  for (const bool low_gain : {false, true}) {
    auto cfg = exact_cmrac();
    cfg.identifier.rls.theta0(2) = low_gain ? 1e-6 : 0.003;
    cfg.identifier.rls.theta0(3) = low_gain ? -0.5e-6 : -1.5 * 0.003;
    cfg.identifier.rls.p0 = 1e-12 * ident::Matrix<4>::Identity();  // the update itself moves nothing
    const CmracSecondOrder<false> c(cfg);
    auto s = c.initial_state(2000.0, 3.9, 2000.0);
    c.step(s, {2000.0, 2000.0, 3.9, false, true});
    const auto x = c.identifier().theta(s.identifier);
    EXPECT_GE(x(2), cfg.robust.rho_min * cfg.reference_model.k_m * (1 - 1e-12)) << low_gain;
    EXPECT_LE(std::fabs(x(3) / x(2)), cfg.b_p0_max * (1 + 1e-12)) << low_gain;
    EXPECT_TRUE(s.telemetry.flags & kProjected) << low_gain;
  }
}

TEST(SecondOrderCmracRobust, WarmStartOfEstimatesAndCovarianceFromConfig) {
  const auto cfg = test::water_brake_cmrac_robust();
  const CmracSecondOrder<false> c(cfg);
  const auto s = c.initial_state(1000.0, 1.97, 1000.0);
  EXPECT_EQ(s.identifier.rls.theta, cfg.identifier.rls.theta0);
  EXPECT_EQ(s.identifier.rls.p, cfg.identifier.rls.p0);
  EXPECT_LT((c.initial_theta() - test::water_brake_theta_star()).norm(), 1e-12);
  EXPECT_EQ(s.telemetry.n_estimates, 4);
}

TEST(SecondOrderSeedLaw, MracDeadZoneHoldsSmallErrors) {
  // Seed eq. (2.52): no step while |e_c| <= Delta. One tick 40 Nm off y_m: held with
  // Delta = 50 Nm, stepped by -gamma e_c varpi without it.
  MracSecondOrderConfig<false> cfg;
  cfg.form = AdaptationForm::seed;
  cfg.reference_model = test::water_brake_reference_model();
  cfg.theta0 = matching_theta<false>(test::seed_water_brake_nm_per_v().plant(), cfg.reference_model);
  cfg.seed.gamma = 1e-11;
  cfg.seed.dead_zone = 50.0;
  const double y0 = 2000.0, u0 = y0 / test::seed_water_brake_nm_per_v().dc_gain();
  const MracSecondOrder<false> held(cfg);
  auto s = held.initial_state(y0, u0, y0);
  held.step(s, {y0, y0 + 40.0, u0, false, true});
  EXPECT_EQ(s.theta, cfg.theta0);
  EXPECT_TRUE(s.telemetry.flags & kInDeadZone);
  cfg.seed.dead_zone = 0.0;
  const MracSecondOrder<false> free(cfg);
  s = free.initial_state(y0, u0, y0);
  free.step(s, {y0, y0 + 40.0, u0, false, true});
  // varpi = [r, omega1, omega2, y] = [2000, u0, 2000, 2040] (b_m0 = 0: omega = previous value).
  const Theta varpi(y0, u0, y0, y0 + 40.0);
  EXPECT_LT((s.theta - (cfg.theta0 - 1e-11 * 40.0 * varpi)).norm(), 1e-15);
}

TEST(SecondOrderSeedLaw, CmracCouplingDescendsTheClosedLoopErrorsInTheEstimates) {
  // Seed eq. (2.36)-(2.39) as implemented: x -= gamma_couple J^T e_cl. SL with a negligible
  // gain (alpha = 1e-12) isolates the coupling: the estimate moves by exactly that step.
  auto cfg = test::water_brake_cmrac_robust(IdentifierKind::sl);
  cfg.form = AdaptationForm::seed;
  cfg.identifier.sl.alpha = 1e-12;
  cfg.identifier.sl.theta0 = ident::to_arx(test::seed_water_brake_nm_per_v().plant());
  cfg.start_at_certainty_equivalence = false;
  cfg.theta0 = matching_theta<false>(test::seed_water_brake_nm_per_v().plant(), cfg.reference_model) +
               Theta(1e-4, 0.05, 1e-4, -1e-4);
  cfg.seed.gamma = 1e-12;
  const double y0 = 2000.0, u0 = y0 / test::seed_water_brake_nm_per_v().dc_gain();
  const CmracSecondOrder<false> plain(cfg);
  auto s0 = plain.initial_state(y0, u0, y0);
  plain.step(s0, {y0, y0, u0, false, true});
  cfg.seed.gamma_couple = 1e-3;
  const CmracSecondOrder<false> coupled(cfg);
  auto s1 = coupled.initial_state(y0, u0, y0);
  coupled.step(s1, {y0, y0, u0, false, true});
  const auto x_plain = plain.identifier().theta(s0.identifier);
  const Theta expected = x_plain - 1e-3 * closed_loop_error_arx_jacobian<false>(cfg.theta0, x_plain, cfg.reference_model)
                                              .transpose() * s0.e_cl;
  EXPECT_LT((coupled.identifier().theta(s1.identifier) - expected).norm(), 1e-15);
  const auto e_after = closed_loop_errors<false>(cfg.theta0, plant_from_estimate<false>(expected), cfg.reference_model);
  EXPECT_LT(e_after.norm(), s0.e_cl.norm());
}

}  // namespace
}  // namespace cmracd::control
