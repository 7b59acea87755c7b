// With the parameters held at theta* (adaptation disabled) and no saturation or
// noise, the closed loop is W_m exactly (matching.hpp): y follows
// y_m to rounding, here 1e-9 per unit of full scale, for MRAC-2 and CMRAC-2 in
// both forms, with and without the offset parameter.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "control/second_order/cmrac.hpp"
#include "control/second_order/mrac.hpp"
#include "testing/second_order_closed_loop.hpp"
#include "testing/water_brake_configs.hpp"

namespace cmracd::control {
namespace {

constexpr double kExact = 1e-9;  // |y - y_m| / full scale

test::WaterBrakeOptions noiseless(const test::SecondOrderArx& m) {
  test::WaterBrakeOptions o;
  o.model = m;
  o.saturate = false;
  return o;
}

test::RunSpec short_staircase() {
  test::RunSpec spec;
  spec.ticks = 12000;  // six set-point steps
  spec.model = test::water_brake_reference_model();
  spec.adapt = false;
  spec.warmup_ticks = 0;
  return spec;
}

// Runs a controller frozen at theta* from equilibrium at the first set-point and returns
// max |y_true - y_m| / full scale; also checks the controller's own y_m against the runner's.
template <class Controller>
double frozen_max_error(const Controller& c, const test::SecondOrderArx& plant_model, double full_scale) {
  test::WaterBrakePlant plant(noiseless(plant_model));
  const test::RunSpec spec = short_staircase();
  const double y0 = spec.levels.front(), u0 = (y0 - plant_model.c / (1.0 + plant_model.a1 + plant_model.a2)) /
                                                  plant_model.dc_gain();
  plant.reset_steady(u0);
  auto s = c.initial_state(y0, u0, y0);
  double worst_ym_mismatch = 0.0;
  const auto res = test::run_closed_loop(c, s, plant, u0, spec, [&](std::size_t, double, double ym, double) {
    worst_ym_mismatch = std::fmax(worst_ym_mismatch, std::fabs(s.telemetry.ym - ym));
  });
  EXPECT_TRUE(res.finite);
  EXPECT_LT(worst_ym_mismatch, 1e-9 * full_scale) << "controller's y_m differs from W_m r";
  std::cout << "[ matching ] max |y - y_m| / FS = " << res.max_abs_error / full_scale << "\n";
  return res.max_abs_error / full_scale;
}

TEST(SecondOrderExactMatching, MracRobustFrozenAtThetaStarFollowsModel) {
  const MracSecondOrder<false> c(test::water_brake_mrac_robust());
  EXPECT_LT(frozen_max_error(c, test::seed_water_brake_nm_per_v(), test::kTorqueFullScaleNm), kExact);
}

TEST(SecondOrderExactMatching, MracSeedFrozenAtThetaStarFollowsModel) {
  // Seed form, engineering units: theta* of the Nm/V model.
  MracSecondOrderConfig<false> cfg;
  cfg.form = AdaptationForm::seed;
  cfg.reference_model = test::water_brake_reference_model();
  cfg.theta0 = matching_theta<false>(test::seed_water_brake_nm_per_v().plant(), cfg.reference_model);
  const MracSecondOrder<false> c(cfg);
  EXPECT_LT(frozen_max_error(c, test::seed_water_brake_nm_per_v(), test::kTorqueFullScaleNm), kExact);
}

TEST(SecondOrderExactMatching, CmracBothFormsWithAdaptationOffFollowModel) {
  // Robust: starts at the certainty-equivalence theta of the (exact) warm-start estimate.
  const CmracSecondOrder<false> robust(test::water_brake_cmrac_robust());
  EXPECT_LT((robust.initial_theta() - test::water_brake_theta_star()).norm(), 1e-12);
  EXPECT_LT(frozen_max_error(robust, test::seed_water_brake_nm_per_v(), test::kTorqueFullScaleNm), kExact);

  auto cfg = test::water_brake_cmrac_robust();
  cfg.form = AdaptationForm::seed;
  cfg.identifier.kind = IdentifierKind::sl;
  cfg.identifier.sl.theta0 = ident::to_arx(test::seed_water_brake_nm_per_v().plant());
  const CmracSecondOrder<false> seed(cfg);
  EXPECT_LT(frozen_max_error(seed, test::seed_water_brake_nm_per_v(), test::kTorqueFullScaleNm), kExact);
}

TEST(SecondOrderExactMatching, OffsetParameterCancelsPlantOffset) {
  // A y = B u + c with c = 0.3 Nm per tick: the offset shifts the DC output by
  // c / A(1) = 0.3 / 0.0006 = 500 Nm. d* = -c / (k_p (1 + b_m0)) cancels it.
  test::SecondOrderArx plant = test::seed_water_brake_nm_per_v();
  plant.c = 0.3;
  MracSecondOrderConfig<true> cfg;
  cfg.form = AdaptationForm::seed;
  cfg.reference_model = test::water_brake_reference_model();
  cfg.theta0 = matching_theta<true>(plant.plant(), cfg.reference_model);
  const MracSecondOrder<true> c(cfg);
  EXPECT_LT(frozen_max_error(c, plant, test::kTorqueFullScaleNm), kExact);

  // Without d the same loop is off by the offset's steady-state effect.
  cfg.theta0(kThetaOffset) = 0.0;
  const MracSecondOrder<true> no_offset(cfg);
  EXPECT_GT(frozen_max_error(no_offset, plant, test::kTorqueFullScaleNm), 1e-3);
}

TEST(SecondOrderExactMatching, CmracRobustWithOffsetStartsAtItsCertaintyEquivalence) {
  // The 5-parameter identifier warm-started at the true per-unit model with its offset
  // (c_pu = 0.3 Nm / 5000 Nm): theta(0) = theta* including d*, and with adaptation off the
  // loop is exactly W_m.
  test::SecondOrderArx plant = test::seed_water_brake_nm_per_v();
  plant.c = 0.3;
  CmracSecondOrderConfig<true> cfg;
  cfg.form = AdaptationForm::robust;
  cfg.reference_model = test::water_brake_reference_model();
  cfg.scaling = test::water_brake_scaling();
  SecondOrderTheta<true> x0;
  x0 << 1.699, -0.6996, 1.597 / 500.0, -1.292 / 500.0, 0.3 / test::kTorqueFullScaleNm;
  cfg.identifier.rls.theta0 = x0;
  cfg.identifier.rls.p0 = 1e-6 * ident::Matrix<5>::Identity();
  cfg.start_at_certainty_equivalence = true;
  cfg.robust.bounds.lower << 0.05, -2, -50, -50, -10;
  cfg.robust.bounds.upper << 20, 2, 50, 50, 10;
  cfg.robust.rho_max = 4.0;
  const CmracSecondOrder<true> c(cfg);
  EXPECT_NEAR(c.initial_theta()(kThetaOffset), -x0(4) / x0(2), 1e-12);  // d* = -c / (k_p (1 + b_m0)), b_m0 = 0
  EXPECT_LT(frozen_max_error(c, plant, test::kTorqueFullScaleNm), kExact);
}

}  // namespace
}  // namespace cmracd::control
