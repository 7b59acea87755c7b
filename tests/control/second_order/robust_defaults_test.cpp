// The robust second-order forms' defaults (issue 10): a bumpless start, the
// identifier and the indirect step running while the actuator saturates, the
// indirect step's telemetry, the scaling rule without an offset, e-modification
// normalized by m, leakage on by default towards the start.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "control/second_order/cmrac.hpp"
#include "control/second_order/mrac.hpp"
#include "control/common/prefilter.hpp"
#include "testing/water_brake_configs.hpp"

namespace cmracd::control {
namespace {

using Theta = SecondOrderTheta<false>;

const double kNmPerV = test::seed_water_brake_nm_per_v().dc_gain();

// The brake starts empty (y0 = 0 Nm, valve 0 V) and the operator's first set-point is
// 1000 Nm, passed as r0. The reference through the seed's prefilter (0.25 s) starts
// at the measured 0 Nm. Before: y_m(0) = r0 = 1000 Nm, e_c = -1000 Nm on the first tick.
template <class Controller>
void expect_bumpless_from_empty(const Controller& c, const char* what) {
  test::WaterBrakePlant plant(test::WaterBrakeOptions{});
  plant.reset_steady(0.0);
  auto s = c.initial_state(0.0, 0.0, 1000.0);
  EXPECT_EQ(s.telemetry.ym, 0.0) << what;
  const Prefilter prefilter({0.25, test::kWaterBrakePeriodS});
  auto pf = prefilter.steady_state(0.0);
  double u_prev = 0.0, worst_e = 0.0, worst_du = 0.0;
  for (int t = 0; t < 200; ++t) {
    const double r = prefilter.step(pf, 1000.0);
    const double u = plant.applicable(c.step(s, {r, plant.measure(), u_prev, false, true}));
    worst_e = std::max(worst_e, std::fabs(s.telemetry.e_c));
    worst_du = std::max(worst_du, std::fabs(u - u_prev));
    plant.advance(u);
    u_prev = u;
  }
  std::cout << "[ bumpless " << what << " ] first 200 ticks: max |e_c| " << worst_e << " Nm, max |du| " << worst_du
            << " V\n";
  // theta(0) = theta* of the offline model (the true one here): y follows y_m to rounding.
  EXPECT_LT(worst_e, 1e-6) << what;
  // The prefilter's first step is 4 Nm; k* = 0.93 per unit maps it to < 0.01 V.
  EXPECT_LT(worst_du, 0.05) << what;
}

TEST(SecondOrderBumplessStart, CmracStartsAtTheMeasuredOutputNotTheReference) {
  expect_bumpless_from_empty(CmracSecondOrder<false>(test::water_brake_cmrac_robust()), "CMRAC-2");
}

TEST(SecondOrderBumplessStart, MracStartsAtTheMeasuredOutputNotTheReference) {
  expect_bumpless_from_empty(MracSecondOrder<false>(test::water_brake_mrac_robust()), "MRAC-2");
}

TEST(SecondOrderBumplessStart, AtAnOperatingPointTheFirstCommandIsTheAppliedOne) {
  // At 2000 Nm, valve at its equilibrium, first reference 1000 Nm passed as r0: y_m(0) = 2000
  // Nm, and with r(0) = y0 (a prefilter started at the measurement) u(0) = u0 at theta*.
  const CmracSecondOrder<false> c(test::water_brake_cmrac_robust());
  const double y0 = 2000.0, u0 = y0 / kNmPerV;
  auto s = c.initial_state(y0, u0, 1000.0);
  const double u = c.step(s, {y0, y0, u0, false, true});
  EXPECT_NEAR(s.telemetry.ym, y0, 1e-9);
  EXPECT_NEAR(s.telemetry.e_c, 0.0, 1e-9);
  EXPECT_NEAR(u, u0, 1e-9);
}

// The plant's gain is 0.6 of what the identifier starts with, and the set-point
// 4500 Nm needs 14.8 V on it: the valve sits at 10 V for the whole run. The direct
// step is frozen (robust.saturation: freeze), but the identifier sees the applied 10 V and
// the indirect step moves theta towards theta* of the true plant. Before (issue 10),
// the indirect step was skipped on every limited block and theta never moved.
TEST(SecondOrderSaturation, IdentificationAndTheIndirectStepGoOnWhileLimited) {
  const CmracSecondOrder<false> c(test::water_brake_cmrac_robust());
  test::WaterBrakeOptions o;
  o.gain_schedule = {{0, 0.6}};
  test::WaterBrakePlant plant(o);
  const double y0 = 1000.0, u0 = y0 / (0.6 * kNmPerV);
  plant.reset_steady(u0);
  auto s = c.initial_state(y0, u0, y0);
  const Theta truth = test::water_brake_theta_star(0.6);
  const Theta start = s.theta;
  const double k_p_true = 0.6 * test::seed_water_brake_per_unit().b1;
  const double k_p_start = c.identifier().theta(s.identifier)(2);
  double u_prev = u0;
  bool limited = false;
  int limited_ticks = 0, taken_while_limited = 0, skipped = 0;
  for (int t = 0; t < 3000; ++t) {
    const double u_cmd = c.step(s, {4500.0, plant.measure(), u_prev, limited, true});
    if (s.telemetry.flags & kFrozenSaturation) taken_while_limited += s.telemetry.indirect == IndirectStep::taken;
    if (s.telemetry.flags & kIndirectSkipped) ++skipped;
    const double u = plant.applicable(u_cmd);
    limited = u != u_cmd;
    limited_ticks += limited;
    plant.advance(u);
    u_prev = u;
  }
  const double k_p_end = c.identifier().theta(s.identifier)(2);
  const double before = (start - truth).norm(), after = (s.theta - truth).norm();
  std::cout << "[ saturated 3 s ] limited ticks " << limited_ticks << ", indirect steps while limited "
            << taken_while_limited << ", k^_p " << k_p_start << " -> " << k_p_end << " (true " << k_p_true
            << "), |theta - theta*| " << before << " -> " << after << "\n";
  EXPECT_GT(limited_ticks, 2900);
  EXPECT_GT(taken_while_limited, 100);
  EXPECT_EQ(skipped, 0);
  EXPECT_LT(std::fabs(k_p_end - k_p_true), 0.5 * std::fabs(k_p_start - k_p_true));
  EXPECT_LT(after, 0.5 * before);
}

// telemetry.indirect on every tick: not_due between updates, taken on an update,
// skipped_at_bound while the gain estimate is held on its bound, skipped_outside
// while the certainty-equivalence theta lies outside the box.
TEST(SecondOrderIndirectTelemetry, TakenSkippedAndWhy) {
  const double y0 = 2000.0, u0 = y0 / kNmPerV;
  const auto count = [&](const CmracSecondOrderConfig<false>& cfg) {
    const CmracSecondOrder<false> c(cfg);
    auto s = c.initial_state(y0, u0, y0);
    std::array<int, kIndirectStepKinds> n{};
    for (int t = 0; t < 200; ++t) {
      c.step(s, {y0, y0, u0, false, true});
      ++n[static_cast<std::size_t>(s.telemetry.indirect)];
    }
    return n;
  };
  auto nominal = count(test::water_brake_cmrac_robust());  // M = 20: 10 updates
  EXPECT_EQ(nominal[static_cast<std::size_t>(IndirectStep::taken)], 10);
  EXPECT_EQ(nominal[static_cast<std::size_t>(IndirectStep::not_due)], 190);

  // rho_max below the true rho = 0.53: k^_p is clipped on every update.
  auto capped = test::water_brake_cmrac_robust();
  capped.robust.rho_max = 0.3;
  capped.start_at_certainty_equivalence = false;
  capped.theta0 = test::water_brake_theta_star();
  auto n = count(capped);
  EXPECT_EQ(n[static_cast<std::size_t>(IndirectStep::skipped_at_bound)], 10);

  // A box whose k range excludes k* = 0.93: the certainty-equivalence theta is outside.
  auto narrow = test::water_brake_cmrac_robust();
  narrow.start_at_certainty_equivalence = false;
  narrow.robust.bounds.upper(kThetaK) = 0.8;
  narrow.theta0 = test::water_brake_theta_star();
  narrow.theta0(kThetaK) = 0.8;
  n = count(narrow);
  EXPECT_EQ(n[static_cast<std::size_t>(IndirectStep::skipped_outside)], 10);

  // Operator freeze: no update of theta, nothing due.
  const CmracSecondOrder<false> c(test::water_brake_cmrac_robust());
  auto s = c.initial_state(y0, u0, y0);
  for (int t = 0; t < 40; ++t) c.step(s, {y0, y0, u0, false, false});
  EXPECT_EQ(s.telemetry.indirect, IndirectStep::not_due);
}

TEST(SecondOrderScaling, ShiftedRangeWithoutOffsetIsRefusedWithTheRuleAndTheFix) {
  auto cfg = test::water_brake_cmrac_robust();
  cfg.scaling.output.min = 1000.0;
  try {
    const CmracSecondOrder<false> c(cfg);
    FAIL() << "a 1000-5000 Nm range without an offset parameter was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scaling.output_min"), std::string::npos) << what;
    EXPECT_NE(what.find("offset"), std::string::npos) << what;
  }
  auto mrac = test::water_brake_mrac_robust();
  mrac.scaling.input.min = 1.0;
  EXPECT_THROW(MracSecondOrder<false>{mrac}, std::invalid_argument);
  // The offset form matches the constant: accepted.
  MracSecondOrderConfig<true> with_offset;
  with_offset.scaling.output = {1000.0, 5000.0};
  EXPECT_NO_THROW(MracSecondOrder<true>{with_offset});
}

// One augmented-error step with e-modification, on the numbers of
// robust_mechanics_test's OneAugmentedErrorStepByHand: eps = 0.05, m^2 = 1.9125,
// zeta = [0.5, 0.4, 0.5, 0.5]; leakage -nu |eps| / m (theta - prior), nu = 0.2, prior 0.
TEST(SecondOrderLeakage, EModificationIsNormalizedByM) {
  MracSecondOrderConfig<false> c = test::unit_mrac_robust();
  c.robust.leakage.kind = LeakageKind::e_modification;
  c.robust.leakage.rate = 0.2;
  c.robust.leakage_towards_start = false;
  c.robust.leakage.prior = Theta::Zero();
  const MracSecondOrder<false> law(c);
  auto s = law.initial_state(0.5, 0.4, 0.5);
  law.step(s, {0.5, 0.6, 0.4, false, true});
  const Theta expected = (1.0 - 0.2 * 0.05 / std::sqrt(1.9125)) * c.theta0 -
                         (0.5 * 0.05 / 1.9125) * Theta(0.5, 0.4, 0.5, 0.5);
  EXPECT_LT((s.theta - expected).norm(), 1e-14);
}

TEST(SecondOrderLeakage, OnByDefaultTowardsTheStart) {
  const RobustLawConfig<4> defaults;
  EXPECT_EQ(defaults.leakage.kind, LeakageKind::e_modification);
  EXPECT_GT(defaults.leakage.rate, 0.0);
  EXPECT_TRUE(defaults.leakage_towards_start);
  const CmracSecondOrder<false> c(test::water_brake_cmrac_robust());
  EXPECT_EQ(c.config().robust.leakage.prior, c.initial_theta());
  const MracSecondOrder<false> m(test::water_brake_mrac_robust());
  EXPECT_EQ(m.config().robust.leakage.prior, test::water_brake_mrac_robust().theta0);
}

}  // namespace
}  // namespace cmracd::control
