// Robust MRAC-2 and CMRAC-2 on the seed's water brake at 1 ms in per unit
// (0-5000 Nm, 0-10 V): a staircase of torque set-points (1000 ... 4000 Nm, 2 s
// each) through the first-order prefilter of seed §5.1.1, without noise, with
// white output noise of 0.2 % FS (10 Nm), and with the plant gain doubling at
// t = 20 s. The controllers see only r, the measured torque and the applied
// valve command; the score is the true torque against y_m = W_m r.
//
// Both start from the nominal theta* (per unit k* = 0.9346, theta1* = 0.8090,
// theta2* = 2.0555, theta0* = -2.8022, water_brake_configs.hpp); after the doubling
// theta* = (0.4673, 0.8090, 1.0277, -1.4011). Held at the nominal theta*, the doubled
// plant is tracked with RMS 310 Nm over the last 20 s (measured, "frozen" below).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "control/second_order/cmrac.hpp"
#include "control/second_order/mrac.hpp"
#include "testing/second_order_closed_loop.hpp"
#include "testing/water_brake_configs.hpp"

namespace cmracd::control {
namespace {

constexpr std::size_t kChangeTick = 20000;  // t = 20 s, at a set-point step 2000 -> 4000 Nm

test::WaterBrakeCase nominal(double noise_nm) { return {noise_nm, 1.0, 0, 60000, true, 1}; }
test::WaterBrakeCase doubling(double noise_nm) { return {noise_nm, 2.0, kChangeTick, 60000, true, 1}; }

// Largest relative error of a parameter at the end of the run: max_i |theta_i - theta*_i| / |theta*_i|.
double theta_error(const test::CaseResult& r, const SecondOrderTheta<false>& truth) {
  double worst = 0.0;
  for (int i = 0; i < 4; ++i)
    worst = std::fmax(worst, std::fabs(r.theta_end[static_cast<std::size_t>(i)] - truth(i)) / std::fabs(truth(i)));
  return worst;
}

void report(const char* what, const test::CaseResult& r, const SecondOrderTheta<false>& truth) {
  std::cout << "[ " << what << " ] RMS " << r.run.rms_error << " Nm, last-20-s RMS " << r.run.rms_error_late
            << " Nm, max |e| " << r.run.max_abs_error << " Nm, theta error " << theta_error(r, truth)
            << ", max |theta| " << r.max_abs_theta << ", limited ticks " << r.run.limited_ticks
            << ", RMS du " << r.run.rms_u_step << " V\n";
}

const auto kModel = test::water_brake_reference_model();

// Frozen at the nominal theta*: the reference for "re-adapts".
double frozen_late_rms(double noise_nm) {
  const MracSecondOrder<false> c(test::water_brake_mrac_robust());
  auto k = doubling(noise_nm);
  k.adapt = false;
  return test::run_case(c, k, kModel).run.rms_error_late;
}

TEST(WaterBrakeMracRobust, TracksWithoutNoiseAtThetaStar) {
  // Started at theta* on the true plant, e = 0 to rounding, so eps = 0 and theta stays.
  const MracSecondOrder<false> c(test::water_brake_mrac_robust());
  const auto r = test::run_case(c, nominal(0.0), kModel);
  report("MRAC-2 robust, no noise", r, test::water_brake_theta_star());
  ASSERT_TRUE(r.run.finite);
  EXPECT_LT(r.run.rms_error, 1e-6);
  EXPECT_LT(theta_error(r, test::water_brake_theta_star()), 1e-9);
  EXPECT_EQ(r.run.limited_ticks, 0u);
}

TEST(WaterBrakeMracRobust, TracksWithNoiseAndParametersStayBounded) {
  // Noise of 10 Nm passes W_m's low-pass closed loop: measured RMS 0.81 Nm, theta error 7e-5.
  const MracSecondOrder<false> c(test::water_brake_mrac_robust());
  const auto r = test::run_case(c, nominal(10.0), kModel);
  report("MRAC-2 robust, noise 0.2 % FS", r, test::water_brake_theta_star());
  ASSERT_TRUE(r.run.finite);
  EXPECT_LT(r.run.rms_error, 3.0);
  EXPECT_LT(theta_error(r, test::water_brake_theta_star()), 0.05);
  EXPECT_LT(r.max_abs_theta, 2.0 * 2.8022);  // twice the largest |theta*_i|
}

TEST(WaterBrakeMracRobust, ReadaptsAfterGainDoubles) {
  // Without an identifier only the directions the staircase excites adapt: the steady
  // state is matched within a step, the transient directions slowly (measured: last 20 s
  // RMS 27.8 Nm vs 310 Nm frozen; k stays near 0.91 instead of 0.47, theta error 101 %).
  // Asserted: at least 5 times better than frozen, bounded parameters.
  const MracSecondOrder<false> c(test::water_brake_mrac_robust());
  for (const double noise : {0.0, 10.0}) {
    const auto r = test::run_case(c, doubling(noise), kModel);
    report(noise > 0 ? "MRAC-2 robust, doubling, noise" : "MRAC-2 robust, doubling", r,
           test::water_brake_theta_star(2.0));
    ASSERT_TRUE(r.run.finite);
    const double frozen = frozen_late_rms(noise);
    EXPECT_GT(frozen, 250.0);
    EXPECT_LT(r.run.rms_error_late, 0.2 * frozen);
    EXPECT_LT(r.max_abs_theta, 2.0 * 2.8022);
    EXPECT_EQ(r.run.limited_ticks, 0u);
  }
}

TEST(WaterBrakeCmracRobust, TracksWithoutNoiseAtThetaStar) {
  const CmracSecondOrder<false> c(test::water_brake_cmrac_robust());
  const auto r = test::run_case(c, nominal(0.0), kModel);
  report("CMRAC-2 robust RLS, no noise", r, test::water_brake_theta_star());
  ASSERT_TRUE(r.run.finite);
  EXPECT_LT(r.run.rms_error, 1e-6);
  EXPECT_LT(theta_error(r, test::water_brake_theta_star()), 1e-6);
}

TEST(WaterBrakeCmracRobust, TracksWithNoiseAndParametersStayBounded) {
  const CmracSecondOrder<false> c(test::water_brake_cmrac_robust());
  const auto r = test::run_case(c, nominal(10.0), kModel);
  report("CMRAC-2 robust RLS, noise 0.2 % FS", r, test::water_brake_theta_star());
  ASSERT_TRUE(r.run.finite);
  EXPECT_LT(r.run.rms_error, 3.0);
  EXPECT_LT(theta_error(r, test::water_brake_theta_star()), 0.05);
  EXPECT_LT(r.max_abs_theta, 2.0 * 2.8022);
}

TEST(WaterBrakeCmracRobust, ReadaptsToThetaStarAfterGainDoubles) {
  // The identifier sees the doubled gain within the first set-point step; theta follows
  // the certainty-equivalence theta*: measured theta error 0.025 % (no noise), 0.014 % (noise),
  // last-20-s RMS 0.015 / 0.90 Nm. The whole-run RMS (17.1 Nm) is the first step after the change.
  const CmracSecondOrder<false> c(test::water_brake_cmrac_robust());
  for (const double noise : {0.0, 10.0}) {
    const auto r = test::run_case(c, doubling(noise), kModel);
    report(noise > 0 ? "CMRAC-2 robust RLS, doubling, noise" : "CMRAC-2 robust RLS, doubling", r,
           test::water_brake_theta_star(2.0));
    ASSERT_TRUE(r.run.finite);
    EXPECT_LT(theta_error(r, test::water_brake_theta_star(2.0)), noise > 0 ? 0.02 : 0.002);
    EXPECT_LT(r.run.rms_error_late, noise > 0 ? 3.0 : 0.1);
    EXPECT_LT(r.max_abs_theta, 2.0 * 2.8022);
    EXPECT_EQ(r.run.limited_ticks, 0u);
  }
}

TEST(WaterBrakeCmracRobust, NoDriftOverFiveMinutesOfNoise) {
  // 300 s with the doubling at 20 s: the estimates are not biased by the noise at M = 20
  // (measured theta error 0.7 % at the end, RMS from 40 s on 1.0 Nm), nothing drifts.
  const CmracSecondOrder<false> c(test::water_brake_cmrac_robust());
  auto k = doubling(10.0);
  k.ticks = 300000;
  const auto r = test::run_case(c, k, kModel);
  report("CMRAC-2 robust RLS, 300 s", r, test::water_brake_theta_star(2.0));
  ASSERT_TRUE(r.run.finite);
  EXPECT_LT(theta_error(r, test::water_brake_theta_star(2.0)), 0.02);
  EXPECT_LT(r.run.rms_error_late, 3.0);
  EXPECT_LT(r.max_abs_theta, 2.0 * 2.8022);
}

}  // namespace
}  // namespace cmracd::control
