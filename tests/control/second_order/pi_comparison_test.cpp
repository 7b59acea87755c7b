// The product goal: robust CMRAC-2's RMS tracking error on the noisy (0.2 % FS),
// gain-doubling water brake at most half a tuned PI's. The PI is the shared
// control/common/pi_controller.hpp, tracking the same y_m (its second-order reference
// model is W_m), with back-calculation anti-windup on the applied value.
//
// "Tuned" is a grid search over K_p and T_i on this very case (the PI is given
// the test's answers). What it may spend on the valve decides the winner, so three
// tunings are reported:
//   equal activity  - the best PI whose RMS tick-to-tick valve step (the noise it
//                     feeds to the E/P valve) is at most CMRAC's;
//   no saturation   - the best PI that never drives the valve to 0 or 10 V;
//   unconstrained   - the best RMS at any cost.
// Measured: CMRAC 16.9 Nm with RMS du 0.054 V. Equal-activity PI 78.6 Nm (K_p 0.0038 V/Nm,
// T_i 0.05 s; ratio 0.21), no-saturation PI 65.7 Nm (K_p 0.0128, T_i 0.35 s; ratio 0.26).
// The unconstrained PI reaches 4.6 Nm (K_p 0.097 V/Nm = 49 per unit, T_i 0.05 s; ratio 3.6:
// the goal is NOT met against it) by feeding the load-cell noise to the valve 28 times
// over (RMS du 1.49 V per 1-ms tick, 5 % of the ticks on a rail).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>

#include "control/second_order/cmrac.hpp"
#include "control/common/pi_controller.hpp"
#include "testing/second_order_closed_loop.hpp"
#include "testing/water_brake_configs.hpp"

namespace cmracd::control {
namespace {

const test::WaterBrakeCase kCase{10.0, 2.0, 20000, 60000, true, 1};

test::RunResult run_pi(double kp_v_per_nm, double ti_s) {
  PiConfig cfg;
  cfg.kp = kp_v_per_nm;
  cfg.ki_per_s = kp_v_per_nm / ti_s;
  cfg.period_s = test::kWaterBrakePeriodS;
  cfg.reference_order = ReferenceModelOrder::second;
  cfg.second = test::water_brake_reference_model();
  const PiController pi(cfg);
  test::WaterBrakePlant plant = test::make_water_brake(kCase);
  const test::RunSpec spec = test::water_brake_spec(kCase, cfg.second);
  const double y0 = spec.levels.front(), u0 = y0 / test::seed_water_brake_nm_per_v().dc_gain();
  plant.reset_steady(u0);
  auto s = pi.initial_state(y0, u0);
  return test::run_closed_loop(pi, s, plant, u0, spec);
}

struct Tuned {
  double rms = std::numeric_limits<double>::infinity();
  double kp = 0.0, ti = 0.0, rms_du = 0.0;
  std::size_t limited = 0;
  void offer(const test::RunResult& r, double kp_, double ti_) {
    if (r.finite && r.rms_error < rms) *this = {r.rms_error, kp_, ti_, r.rms_u_step, r.limited_ticks};
  }
};

void print(const char* what, const Tuned& t, double cmrac_rms) {
  std::cout << "[ PI " << what << " ] K_p " << t.kp << " V/Nm, T_i " << t.ti << " s: RMS " << t.rms
            << " Nm, RMS du " << t.rms_du << " V, limited ticks " << t.limited << "; CMRAC / PI = "
            << cmrac_rms / t.rms << "\n";
}

TEST(WaterBrakePiComparison, RobustCmracHalvesTunedPiErrorAtEqualValveActivity) {
  const CmracSecondOrder<false> cmrac(test::water_brake_cmrac_robust());
  const auto c = test::run_case(cmrac, kCase, test::water_brake_reference_model());
  ASSERT_TRUE(c.run.finite);
  std::cout << "[ CMRAC-2 robust ] RMS " << c.run.rms_error << " Nm, RMS du " << c.run.rms_u_step << " V\n";

  Tuned equal_activity, no_saturation, unconstrained;
  for (double kp = 0.0005; kp < 0.2; kp *= 1.5) {
    for (const double ti : {0.05, 0.1, 0.2, 0.35, 0.5, 0.8, 1.2, 2.0, 3.0}) {
      const auto r = run_pi(kp, ti);
      unconstrained.offer(r, kp, ti);
      if (r.limited_ticks == 0) no_saturation.offer(r, kp, ti);
      if (r.rms_u_step <= c.run.rms_u_step) equal_activity.offer(r, kp, ti);
    }
  }
  print("equal activity", equal_activity, c.run.rms_error);
  print("no saturation", no_saturation, c.run.rms_error);
  print("unconstrained", unconstrained, c.run.rms_error);
  RecordProperty("cmrac_rms_nm", std::to_string(c.run.rms_error));
  RecordProperty("pi_equal_activity_rms_nm", std::to_string(equal_activity.rms));
  RecordProperty("pi_unconstrained_rms_nm", std::to_string(unconstrained.rms));

  // The goal, at equal valve activity and without saturating the valve:
  EXPECT_LE(c.run.rms_error, 0.5 * equal_activity.rms);
  EXPECT_LE(c.run.rms_error, 0.5 * no_saturation.rms);
  // Not met against the unconstrained PI; what it pays for that is valve activity.
  if (unconstrained.rms < 2.0 * c.run.rms_error) {
    EXPECT_GT(unconstrained.rms_du, 10.0 * c.run.rms_u_step);
  }
}

}  // namespace
}  // namespace cmracd::control
