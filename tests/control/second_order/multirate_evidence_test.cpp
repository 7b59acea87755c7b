// The measurements behind the robust CMRAC-2's choices for the 1-ms water brake
// (docs/control_second_order.md, "The 1 ms problem"):
//  1. In closed loop with smooth set-points the 1-ms ARX model is not identifiable
//     beyond its DC gain and dominant pole, even without noise: hence the warm start
//     with a structured prior (control/second_order/prior.hpp).
//  2. With 0.2 % FS noise a per-tick identifier is biased; block averages of the
//     exact 1-ms regression (adaptation_period_ticks M) remove the bias: hence M = 20.
//  3. Of RLS, RIV (external instruments y_m, r) and SL, only RLS with directional
//     forgetting keeps the prior's structure: hence RLS.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <iostream>
#include <vector>

#include "control/second_order/cmrac.hpp"
#include "control/second_order/mrac.hpp"
#include "ident/plant_identifier.hpp"
#include "testing/second_order_closed_loop.hpp"
#include "testing/water_brake_configs.hpp"

namespace cmracd::control {
namespace {

const auto kModel = test::water_brake_reference_model();

double dominant_pole(const ident::SecondOrderPlant& p) {
  const std::complex<double> d = std::sqrt(std::complex<double>(p.a_p1 * p.a_p1 - 4.0 * p.a_p2, 0.0));
  const std::complex<double> r1 = 0.5 * (-p.a_p1 + d), r2 = 0.5 * (-p.a_p1 - d);
  return std::abs(r1) > std::abs(r2) ? r1.real() : r2.real();
}

TEST(WaterBrakeIdentifiability, ClosedLoopDataFixOnlyDcGainAndDominantPole) {
  // Noise-free closed loop (MRAC-2 frozen at theta*, 60 s of staircase); a cold RLS
  // (theta0 = 0, P0 = 1e4 I, no forgetting) on the 1-ms ARX regression per tick.
  // Measured: DC gain 1.0167 (true 1.0167), dominant pole 0.99799 (0.998), but the fast
  // pole at -0.5 instead of 0.70 and the CE theta0 about -150 instead of -2.80.
  std::vector<double> y, u;
  const MracSecondOrder<false> c(test::water_brake_mrac_robust());
  test::WaterBrakeCase k{0.0, 1.0, 0, 60000, false, 1};
  test::WaterBrakePlant plant = test::make_water_brake(k);
  const test::RunSpec spec = test::water_brake_spec(k, kModel);
  const double y0 = spec.levels.front(), u0 = y0 / test::seed_water_brake_nm_per_v().dc_gain();
  plant.reset_steady(u0);
  auto s = c.initial_state(y0, u0, y0);
  test::run_closed_loop(c, s, plant, u0, spec, [&](std::size_t, double yt, double, double ut) {
    y.push_back(yt / test::kTorqueFullScaleNm);
    u.push_back(ut / test::kValveFullScaleV);
  });
  PlantIdentifier<2, 2>::Config ic;
  ic.kind = IdentifierKind::rls;
  ic.rls.forgetting = ident::Forgetting::none;
  ic.rls.p0 = 1e4 * ident::Matrix<4>::Identity();
  ic.rls.guard.trace_max = 1e12;
  const PlantIdentifier<2, 2> id(ic);
  auto is = id.initial_state(y.front(), u.front());
  for (std::size_t t = 0; t < y.size(); ++t) {
    id.update(is, y[t]);
    id.push(is, y[t], u[t]);
  }
  const auto p = ident::second_order_from_arx(id.theta(is));
  const double dc = ident::arx_dc_gain(id.theta(is), 2, 2);
  const double pd = dominant_pole(p), pf = -p.a_p1 - pd;
  const auto ce = matching_theta<false>(p, kModel);
  const auto star = test::water_brake_theta_star();
  std::cout << "[ identifiability ] DC gain " << dc << ", dominant pole " << pd << ", fast pole " << pf
            << ", b_p0 " << p.b_p0 << ", CE theta [" << ce.transpose() << "] vs theta* [" << star.transpose() << "]\n";
  EXPECT_NEAR(dc, test::seed_water_brake_per_unit().dc_gain(), 0.005 * 1.0167);
  EXPECT_NEAR(pd, 0.998, 1e-4);
  EXPECT_GT(std::fabs(pf - 0.701), 0.3);                                // the fast pole is not seen
  EXPECT_GT(std::fabs(ce(kTheta0) - star(kTheta0)), 10.0 * std::fabs(star(kTheta0)));  // CE theta useless
}

// CMRAC-2 robust with decimation M, forgetting memory held at ~0.4 s of data and the
// prior scaled for the block's equation noise (~3 sigma_v / M).
CmracSecondOrder<false> cmrac_at(int m, IdentifierKind kind = IdentifierKind::rls) {
  auto c = test::water_brake_cmrac_robust(kind, m);
  c.identifier.rls.lambda = 1.0 - 0.05 * m / 20.0;
  StructuredPriorSpec prior;
  prior.equation_noise_sigma = 3.0 * 0.002 / m;
  c.identifier.rls.p0 = structured_prior_covariance<false>(c.identifier.rls.theta0, prior);
  return CmracSecondOrder<false>(c);
}

struct Measured {
  double k_p_error = 0.0;  // bias: |mean k^_p over 60-120 s - k_p| / k_p
  double k_p_jitter = 0.0; // std of k^_p over 60-120 s / k_p
  double rms_late = 0.0;   // RMS from 40 s to 120 s
  double rms = 0.0;
};

Measured measure(const CmracSecondOrder<false>& c) {
  const test::WaterBrakeCase k{10.0, 2.0, 20000, 120000, true, 1};
  test::WaterBrakePlant plant = test::make_water_brake(k);
  const test::RunSpec spec = test::water_brake_spec(k, kModel);
  const double y0 = spec.levels.front(), u0 = y0 / test::seed_water_brake_nm_per_v().dc_gain();
  plant.reset_steady(u0);
  auto s = c.initial_state(y0, u0, y0);
  double sum = 0.0, sum2 = 0.0, n = 0.0;
  const auto r = test::run_closed_loop(c, s, plant, u0, spec, [&](std::size_t t, double, double, double) {
    if (t < 60000) return;
    const double kp = c.identifier().theta(s.identifier)(2);
    sum += kp;
    sum2 += kp * kp;
    n += 1.0;
  });
  const double k_p_true = 2.0 * test::seed_water_brake_per_unit().b1;
  const double mean = sum / n, var = std::fmax(0.0, sum2 / n - mean * mean);
  return {std::fabs(mean - k_p_true) / k_p_true, std::sqrt(var) / k_p_true, r.rms_error_late, r.rms_error};
}

TEST(WaterBrakeMultirate, BlockAveragingRemovesTheNoiseBiasOfThePerTickIdentifier) {
  // Noisy gain doubling, 120 s; bias = mean k^_p over 60-120 s against 2 k_p. Measured:
  // M = 1: 85 % (b^_p0 on its bound), RMS 40-120 s 40 Nm; M = 5: 3.6 %, 4.6 Nm; M = 10:
  // 0.95 %, 1.6 Nm; M = 20: 0.28 %, 0.98 Nm; M = 50: 0.06 %, 0.88 Nm (jitter ~2.5 % each,
  // from the 0.4-s forgetting memory), but a slower first reaction to the change.
  std::vector<Measured> m;
  for (const int decimation : {1, 5, 10, 20, 50}) {
    m.push_back(measure(cmrac_at(decimation)));
    std::cout << "[ decimation M = " << decimation << " ] k^_p bias " << m.back().k_p_error << ", jitter "
              << m.back().k_p_jitter << ", RMS "
              << m.back().rms << " Nm, RMS 40-120 s " << m.back().rms_late << " Nm\n";
  }
  EXPECT_GT(m[0].k_p_error, 0.3);
  EXPECT_LT(m[3].k_p_error, 0.02);
  EXPECT_GT(m[0].k_p_error, m[1].k_p_error);
  EXPECT_GT(m[1].k_p_error, m[3].k_p_error);
  EXPECT_GT(m[0].rms_late, 10.0 * m[3].rms_late);
}

TEST(WaterBrakeMultirate, OnlyRlsWithDirectionalForgettingKeepsThePrior) {
  // Same case, M = 20. RIV (external instruments y_m, r; exponential forgetting 0.999,
  // the only kind RIV allows besides none) inflates every direction of its P, so the
  // structure is lost; SL has no P at all and moves the A coefficients. Measured late RMS:
  // RLS 0.98 Nm, RIV 6.4 Nm, SL 23.5 Nm (k^_p bias 0.28 %, 2.4 %, 40 %).
  const Measured rls = measure(cmrac_at(20, IdentifierKind::rls));
  const Measured riv = measure(cmrac_at(20, IdentifierKind::riv));
  const Measured sl = measure(cmrac_at(20, IdentifierKind::sl));
  std::cout << "[ identifier kinds, M = 20 ] late RMS: RLS " << rls.rms_late << ", RIV " << riv.rms_late << ", SL "
            << sl.rms_late << " Nm; k^_p bias: RLS " << rls.k_p_error << ", RIV " << riv.k_p_error << ", SL "
            << sl.k_p_error << "\n";
  EXPECT_LT(rls.rms_late, 3.0);
  EXPECT_LT(rls.rms_late, 0.5 * riv.rms_late);
  EXPECT_LT(rls.rms_late, 0.5 * sl.rms_late);
}

}  // namespace
}  // namespace cmracd::control
