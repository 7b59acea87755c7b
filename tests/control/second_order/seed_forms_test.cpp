// The seed forms (the thesis's equations exactly, raw Nm and V, per tick) on the
// same water-brake cases as the robust forms, with the thesis's own gains:
//   MRAC-2  gamma = 1e-4 (Table 5.5, simulation), 1e-6 (Table 5.6, bench);
//   CMRAC-2 gamma = 1e-6 (Table 5.3, simulation), 1e-9 (Table 5.4, bench), SL gamma_sl = 1,
//           theta^_0 = ones (the tables' I_41) or the nominal model, and RLS (Table 5.2).
// What they do is printed and the reliable part asserted: it is the thesis's own
// finding (§5.1.2, §5.2.2, §5.3) that these laws misbehave on the water brake.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "control/second_order/cmrac.hpp"
#include "control/second_order/mrac.hpp"
#include "testing/second_order_closed_loop.hpp"
#include "testing/water_brake_configs.hpp"

namespace cmracd::control {
namespace {

const auto kModel = test::water_brake_reference_model();
const test::WaterBrakeCase kNoiseless{0.0, 1.0, 0, 60000, true, 1};
const test::WaterBrakeCase kNoisy{10.0, 1.0, 0, 60000, true, 1};
const test::WaterBrakeCase kNoisyDoubling{10.0, 2.0, 20000, 60000, true, 1};
const double kPostWarmupTicks = 58000.0;  // RunSpec's default warm-up is 2 s

// theta* in engineering units (V/Nm): the per-unit one divided by 500 (k, theta2, theta0).
SecondOrderTheta<false> theta_star_raw() {
  return matching_theta<false>(test::seed_water_brake_nm_per_v().plant(), kModel);
}

MracSecondOrder<false> seed_mrac(double gamma) {
  MracSecondOrderConfig<false> c;
  c.form = AdaptationForm::seed;
  c.reference_model = kModel;
  c.theta0 = theta_star_raw();
  c.seed.gamma = gamma;
  return MracSecondOrder<false>(c);
}

CmracSecondOrder<false> seed_cmrac(IdentifierKind kind, double gamma, bool ones) {
  auto c = test::water_brake_cmrac_robust(kind);
  c.form = AdaptationForm::seed;
  auto x0 = ident::to_arx(test::seed_water_brake_nm_per_v().plant());
  if (ones) x0.setOnes();
  c.identifier.sl.theta0 = x0;  // Table 5.3: gamma_sl = 1 (alpha = 1, beta = 1)
  c.identifier.rls.theta0 = x0;
  c.identifier.rls.forgetting = ident::Forgetting::none;  // Table 5.2: lambda = 1
  c.identifier.rls.p0 = 100.0 * ident::Matrix<4>::Identity();
  c.start_at_certainty_equivalence = !ones;
  c.theta0 = ones ? SecondOrderTheta<false>::Zero().eval() : theta_star_raw();
  c.seed.gamma = gamma;
  return CmracSecondOrder<false>(c);
}

void report(const std::string& what, const test::CaseResult& r) {
  std::cout << "[ seed " << what << " ] RMS " << r.run.rms_error << " Nm, max |e| " << r.run.max_abs_error
            << " Nm, valve on a rail " << 100.0 * static_cast<double>(r.run.limited_ticks) / kPostWarmupTicks
            << " % of ticks, RMS du " << r.run.rms_u_step << " V, max |theta| " << r.max_abs_theta << ", theta_end ["
            << r.theta_end[0] << ", " << r.theta_end[1] << ", " << r.theta_end[2] << ", " << r.theta_end[3] << "]\n";
}

TEST(WaterBrakeSeedForms, MracWithTheThesisGainsChattersOnTheValveRails) {
  // The thesis's gamma is for its own time base; at 1 ms on raw torque the Euler MIT
  // rule acts as an integrator of gain gamma |varpi|^2 ~ 1e-4 * 3e7 per tick: the loop
  // turns into a relay between 0 and 10 V and theta grows (measured: rail 99.9 % of the
  // ticks; the V/Nm gains end at 0.68 ... 1080 (gamma 1e-4) and 1.6 ... 11 (1e-6) against
  // max |k*, theta2*, theta0*| = 0.0056 V/Nm).
  // The V/Nm gains k, theta2, theta0 (theta1 is dimensionless, 0.809).
  const auto star = theta_star_raw();
  const double gain_star_max = std::fmax(std::fabs(star(kThetaK)), std::fmax(std::fabs(star(kTheta2)), std::fabs(star(kTheta0))));
  for (const double gamma : {1e-4, 1e-6}) {
    for (const auto& k : {kNoiseless, kNoisy, kNoisyDoubling}) {
      const auto r = test::run_case(seed_mrac(gamma), k, kModel);
      report("MRAC-2 gamma " + std::to_string(gamma) + (k.noise_nm > 0 ? " noise" : "") +
                 (k.change_tick > 0 ? " doubling" : ""),
             r);
      EXPECT_GT(static_cast<double>(r.run.limited_ticks), 0.9 * kPostWarmupTicks);
      const double gain_end = std::fmax(std::fabs(r.theta_end[kThetaK]),
                                        std::fmax(std::fabs(r.theta_end[kTheta2]), std::fabs(r.theta_end[kTheta0])));
      EXPECT_GT(gain_end, 100.0 * gain_star_max);
    }
  }
}

TEST(WaterBrakeSeedForms, MracWorksOnlyWithAGainFarBelowTheThesis) {
  // Measured over gamma = 1e-8 ... 1e-12: 1e-10 still chatters (20 % of ticks on a rail),
  // 1e-11 does not (RMS 8.7 Nm on the noisy doubling) but never converges: theta ends
  // ~100 % away from theta* (an integral action on e_c rather than model matching).
  const auto r = test::run_case(seed_mrac(1e-11), kNoisyDoubling, kModel);
  report("MRAC-2 gamma 1e-11 noise doubling", r);
  EXPECT_EQ(r.run.limited_ticks, 0u);
  EXPECT_LT(r.run.rms_error, 20.0);
  const auto truth = matching_theta<false>(test::seed_water_brake_nm_per_v().scaled_b(2.0).plant(), kModel);
  // k ends near 0.0018 V/Nm, twice k* = 0.00094 of the doubled plant.
  EXPECT_GT(std::fabs(r.theta_end[kThetaK] - truth(kThetaK)) / truth(kThetaK), 0.5);
}

TEST(WaterBrakeSeedForms, CmracSlEndsAtWrongParametersAndRlsFails) {
  // SL estimates in the raw ARX coordinates move the A coefficients, not B (A(1) = 6e-4 is
  // the cheapest way to change the DC gain), so e_cl pulls theta2, theta0 to the wrong
  // signs (theta2* > 0 > theta0*): the thesis's "overestimated parameters" (§5.1.2).
  // RLS (lambda = 1, P0 = 100 I) diverges into the valve rails (§5.1.1: "unsatisfactory
  // and unstable"): measured RMS 136 Nm, 49 % of the ticks on a rail.
  const double robust_rms =
      test::run_case(CmracSecondOrder<false>(test::water_brake_cmrac_robust()), kNoisyDoubling, kModel).run.rms_error;
  for (const bool ones : {false, true}) {
    const auto r = test::run_case(seed_cmrac(IdentifierKind::sl, 1e-6, ones), kNoisyDoubling, kModel);
    report(std::string("CMRAC-2 SL gamma 1e-6 ") + (ones ? "theta^_0 = ones" : "warm start"), r);
    EXPECT_LT(r.theta_end[kTheta2], 0.0);
    EXPECT_GT(r.theta_end[kTheta0], 0.0);
  }
  for (const bool ones : {false, true}) {
    const auto r = test::run_case(seed_cmrac(IdentifierKind::sl, 1e-9, ones), kNoisyDoubling, kModel);
    report(std::string("CMRAC-2 SL gamma 1e-9 ") + (ones ? "theta^_0 = ones" : "warm start"), r);
    EXPECT_GT(r.run.rms_error, 3.0 * robust_rms);
  }
  const auto rls = test::run_case(seed_cmrac(IdentifierKind::rls, 1e-6, false), kNoisyDoubling, kModel);
  report("CMRAC-2 RLS gamma 1e-6 warm start", rls);
  EXPECT_GT(rls.run.rms_error, 5.0 * robust_rms);
  EXPECT_GT(static_cast<double>(rls.run.limited_ticks), 0.1 * kPostWarmupTicks);
}

}  // namespace
}  // namespace cmracd::control
