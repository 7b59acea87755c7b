// Batch instrumental variables, seed eq. (2.66)-(2.71). With white OUTPUT
// noise, y = B/A u + v, the equation error A v is coloured and correlated
// with y(t-1), y(t-2) in phi, so LS (2.62) is biased; instruments built from
// u only (2.68)-(2.69) are uncorrelated with v, so IV is consistent.
//
// Measured before the thresholds below were set (200 seeds each, PRBS and
// noise seeds varied; relative error = |theta^ - theta| / |theta|):
//   water brake, N = 20000, PRBS hold 10, sigma_v = 0.5 (rms of B/A u ~ 120,
//   so the noise is ~0.4 % of the signal):
//     LS                      min 0.664  median 0.675             (a1^ ~ 0.66 for 1.699)
//     two-step IV (1 solve)   median 0.024  p90 0.057  max 0.106
//     IV, 2 solves            median 0.0076 p90 0.016  max 0.025
//     IV, 3 solves            median 0.0076 p90 0.016  max 0.023
//     |mean of 200 IV estimates - theta| / |theta| = 0.0011 (1 solve),
//     6e-5 (3 solves): IV's error is variance, not bias.
//   At sigma_v = 2 (1.5 % of the signal) the two-step IV's error grows to a
//   median ~0.15 and max ~0.5 (still unbiased on average), and iterated
//   solves can meet an unstable intermediate estimate: on this plant
//   (poles 0.998, 0.70 at 1 ms) IV needs a high signal-to-noise ratio.
//   Better-conditioned plant (Söderström & Stoica's classic
//   A = 1 - 1.5 q^-1 + 0.7 q^-2, B = q^-1 + 0.5 q^-2), N = 20000, PRBS
//   hold 1, sigma_v = 1:
//     LS min 0.385 median 0.403;  two-step IV median 0.011 p90 0.021 max 0.037
#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <vector>

#include "ident/batch_arx.hpp"
#include "ident/batch_iv.hpp"
#include "testing/test_signals.hpp"

namespace cmracd::ident {
namespace {

using test::prbs;
using test::seed_water_brake_theta;
using test::simulate_arx;
using test::white_noise;

const ArxOrders kOrders{2, 2, 1};

Eigen::Vector4d astrom_theta() { return {1.5, -0.7, 1.0, 0.5}; }

double relative_error(const Eigen::VectorXd& estimate, const Eigen::VectorXd& truth) {
  return (estimate - truth).norm() / truth.norm();
}

template <typename F>
void expect_invalid(F f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning '" << part << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << "message: " << e.what();
  }
}

struct OutputErrorData {
  std::vector<double> u, y;
};

OutputErrorData output_error_data(const Eigen::Vector4d& theta, std::size_t n, int hold, double sigma,
                                  std::uint32_t seed) {
  OutputErrorData d;
  d.u = prbs(n, hold, seed);
  const std::vector<double> v = white_noise(n, sigma, seed + 1000u);
  d.y = simulate_arx(theta, 2, 2, 1, d.u, {}, v);
  return d;
}

TEST(batch_iv, RecoversNoiseFreeWaterBrake) {
  // Without noise y = X theta exactly, and any instruments with V^T X
  // invertible return theta (2.71): measured ~1e-15.
  const std::vector<double> u = prbs(5000, 1, 7);
  const std::vector<double> y = simulate_arx(seed_water_brake_theta(), 2, 2, 1, u);
  const BatchIvResult r = estimate_iv(u, y, kOrders);
  EXPECT_LT(relative_error(r.theta, seed_water_brake_theta()), 1e-6) << r.theta.transpose();
  EXPECT_EQ(r.iterations, 1);
  EXPECT_EQ(r.rows, 4998);
}

TEST(batch_iv, WaterBrakeOutputNoiseBiasesLsButNotIv) {
  // One realization of the measured setting above (water brake, N = 20000,
  // hold 10, sigma_v = 0.5). Thresholds from the 200-seed distribution:
  // LS > 0.5 (its minimum was 0.664); two-step IV < 0.12 (max 0.106);
  // IV with 3 solves < 0.03 (max 0.023).
  const OutputErrorData d = output_error_data(seed_water_brake_theta(), 20000, 10, 0.5, 2024);
  const BatchArxResult ls = estimate_arx(d.u, d.y, kOrders);
  const BatchIvResult iv = estimate_iv(d.u, d.y, kOrders);
  BatchIvOptions three;
  three.iterations = 3;
  const BatchIvResult iv3 = estimate_iv(d.u, d.y, kOrders, three);
  const double e_ls = relative_error(ls.theta, seed_water_brake_theta());
  const double e_iv = relative_error(iv.theta, seed_water_brake_theta());
  const double e_iv3 = relative_error(iv3.theta, seed_water_brake_theta());
  std::cout << "[ bias ] water brake, output noise 0.5, N 20000: LS rel. error " << e_ls << " (theta "
            << ls.theta.transpose() << "), two-step IV " << e_iv << " (theta " << iv.theta.transpose()
            << "), IV x3 " << e_iv3 << " (theta " << iv3.theta.transpose() << ")\n";
  RecordProperty("water_brake_ls_error", std::to_string(e_ls));
  RecordProperty("water_brake_iv_error", std::to_string(e_iv));
  RecordProperty("water_brake_iv3_error", std::to_string(e_iv3));
  EXPECT_GT(e_ls, 0.5);
  EXPECT_LT(e_iv, 0.12);
  EXPECT_LT(e_iv3, 0.03);
  // LS minimizes the loss, so IV's loss (same residual definition) is larger.
  EXPECT_GE(iv.loss, ls.loss);
  EXPECT_EQ(iv3.iterations, 3);
}

TEST(batch_iv, WaterBrakeIvIsUnbiasedOverRealizations) {
  // Bias proper: the mean over 20 realizations. The two-step IV's single-run
  // error (median 0.024) averages down as 1/sqrt(20) to ~0.005 if it is
  // variance, while LS's 0.67 stays. Thresholds: IV mean error < 0.015
  // (three times the expected 0.005), LS mean error > 0.5.
  const int runs = 20;
  Eigen::Vector4d mean_ls = Eigen::Vector4d::Zero(), mean_iv = Eigen::Vector4d::Zero();
  for (int k = 0; k < runs; ++k) {
    const OutputErrorData d =
        output_error_data(seed_water_brake_theta(), 20000, 10, 0.5, 300u + static_cast<std::uint32_t>(k));
    mean_ls += estimate_arx(d.u, d.y, kOrders).theta / runs;
    mean_iv += estimate_iv(d.u, d.y, kOrders).theta / runs;
  }
  const double bias_ls = relative_error(mean_ls, seed_water_brake_theta());
  const double bias_iv = relative_error(mean_iv, seed_water_brake_theta());
  std::cout << "[ bias ] water brake, mean of " << runs << ": LS " << bias_ls << " (" << mean_ls.transpose()
            << "), two-step IV " << bias_iv << " (" << mean_iv.transpose() << ")\n";
  RecordProperty("water_brake_ls_bias", std::to_string(bias_ls));
  RecordProperty("water_brake_iv_bias", std::to_string(bias_iv));
  EXPECT_GT(bias_ls, 0.5);
  EXPECT_LT(bias_iv, 0.015);
}

TEST(batch_iv, WellConditionedPlantOutputNoise) {
  // Söderström & Stoica's plant, N = 20000, hold 1, sigma_v = 1 (measured
  // above): LS > 0.3 (min 0.385), two-step IV < 0.05 (max 0.037).
  const OutputErrorData d = output_error_data(astrom_theta(), 20000, 1, 1.0, 77);
  const double e_ls = relative_error(estimate_arx(d.u, d.y, kOrders).theta, astrom_theta());
  const double e_iv = relative_error(estimate_iv(d.u, d.y, kOrders).theta, astrom_theta());
  std::cout << "[ bias ] 1 - 1.5q^-1 + 0.7q^-2, output noise 1: LS rel. error " << e_ls << ", two-step IV " << e_iv
            << "\n";
  RecordProperty("astrom_ls_error", std::to_string(e_ls));
  RecordProperty("astrom_iv_error", std::to_string(e_iv));
  EXPECT_GT(e_ls, 0.3);
  EXPECT_LT(e_iv, 0.05);
}

TEST(batch_iv, GivenAuxiliaryModelIsUsed) {
  // With the true model as auxiliary model, z is the noise-free output B/A u
  // itself (seed eq. 2.68 with R/Q = B/A). Check the instruments directly:
  // simulate_arx_model of the truth equals the test's own simulation.
  const OutputErrorData d = output_error_data(astrom_theta(), 3000, 1, 1.0, 5);
  const std::vector<double> z = simulate_arx_model(astrom_theta(), kOrders, d.u);
  const std::vector<double> y0 = simulate_arx(astrom_theta(), 2, 2, 1, d.u);
  for (std::size_t t = 0; t < z.size(); t += 97) EXPECT_NEAR(z[t], y0[t], 1e-9 * (1.0 + std::abs(y0[t]))) << t;
  BatchIvOptions o;
  o.auxiliary_theta = Eigen::VectorXd(astrom_theta());
  const BatchIvResult given = estimate_iv(d.u, d.y, kOrders, o);
  EXPECT_EQ(given.auxiliary_theta, Eigen::VectorXd(astrom_theta()));
  // ... and equals the external form with zy = B/A u, zw = u.
  const BatchIvResult external = estimate_iv_external(d.u, d.y, y0, d.u, kOrders);
  EXPECT_LT(relative_error(given.theta, external.theta), 1e-9);
  EXPECT_LT(relative_error(given.theta, astrom_theta()), 0.1);
}

TEST(batch_iv, IterationUsesThePreviousEstimate) {
  // Solve 2 of a 2-iteration run is a 1-iteration run whose auxiliary model
  // is solve 1's estimate.
  const OutputErrorData d = output_error_data(astrom_theta(), 3000, 1, 1.0, 8);
  const BatchIvResult one = estimate_iv(d.u, d.y, kOrders);
  BatchIvOptions two;
  two.iterations = 2;
  const BatchIvResult r2 = estimate_iv(d.u, d.y, kOrders, two);
  BatchIvOptions from_one;
  from_one.auxiliary_theta = one.theta;
  const BatchIvResult r1 = estimate_iv(d.u, d.y, kOrders, from_one);
  EXPECT_LT(relative_error(r2.auxiliary_theta, one.theta), 1e-12);
  EXPECT_LT(relative_error(r2.theta, r1.theta), 1e-12);
  // The default auxiliary model is the batch LS estimate.
  EXPECT_LT(relative_error(one.auxiliary_theta, estimate_arx(d.u, d.y, kOrders).theta), 1e-12);
}

TEST(batch_iv, ExternalInstrumentsInClosedLoop) {
  // Closed loop u = r - 0.2 y (noisy y) on the well-conditioned plant
  // (closed-loop poles of A + 0.2 B = 1 - 1.3 q^-1 + 0.8 q^-2, |p| = 0.89):
  // u is correlated with the output noise, so even IV with z from u is
  // biased; the reference r and the noise-free loop response to it are not.
  // Instruments: zy = closed-loop noise-free response to r, zw = r.
  // Measured over 100 seeds (N = 20000, PRBS r, sigma_v = 1): LS min 0.29
  // median 0.31; IV on u min 0.145 median 0.17; external IV median 0.0086
  // p90 0.018 max 0.026. Thresholds: LS > 0.2, IV on u > 0.1, external < 0.04.
  const std::size_t n = 20000;
  const std::vector<double> r = prbs(n, 1, 31);
  const std::vector<double> v = white_noise(n, 1.0, 3200);
  const Eigen::Vector4d th = astrom_theta();
  std::vector<double> u(n, 0.0), y(n, 0.0), y0(n, 0.0), zy(n, 0.0), zu(n, 0.0);
  for (std::size_t t = 0; t < n; ++t) {
    auto step = [&](const std::vector<double>& out, const std::vector<double>& in) {
      double acc = 0.0;
      if (t >= 1) acc += th(0) * out[t - 1] + th(2) * in[t - 1];
      if (t >= 2) acc += th(1) * out[t - 2] + th(3) * in[t - 2];
      return acc;
    };
    y0[t] = step(y0, u);
    y[t] = y0[t] + v[t];
    u[t] = r[t] - 0.2 * y[t];  // feedback of the noisy measurement
    zy[t] = step(zy, zu);      // the same loop without noise
    zu[t] = r[t] - 0.2 * zy[t];
  }
  const double e_ls = relative_error(estimate_arx(u, y, kOrders).theta, th);
  const double e_iv_u = relative_error(estimate_iv(u, y, kOrders).theta, th);
  const double e_ext = relative_error(estimate_iv_external(u, y, zy, r, kOrders).theta, th);
  std::cout << "[ closed loop ] LS rel. error " << e_ls << ", IV on u " << e_iv_u << ", external-instrument IV "
            << e_ext << "\n";
  RecordProperty("closed_loop_ls_error", std::to_string(e_ls));
  RecordProperty("closed_loop_external_iv_error", std::to_string(e_ext));
  EXPECT_GT(e_ls, 0.2);
  EXPECT_GT(e_iv_u, 0.1);
  EXPECT_LT(e_ext, 0.04);
}

TEST(batch_iv, RejectsBadInput) {
  const OutputErrorData d = output_error_data(astrom_theta(), 400, 1, 0.1, 3);
  BatchIvOptions unstable;
  unstable.auxiliary_theta = Eigen::Vector4d(2.5, -1.2, 1.0, 0.5);  // z^2 - 2.5 z + 1.2: poles (2.5 +- 1.204) / 2 = 1.852, 0.648
  expect_invalid([&] { estimate_iv(d.u, d.y, kOrders, unstable); },
                 "the given auxiliary model is unstable (pole 1.852, |p| = 1.852 >= 1)");
  BatchIvOptions wrong_size;
  wrong_size.auxiliary_theta = Eigen::Vector3d(0.5, 1.0, 0.5);
  expect_invalid([&] { estimate_iv(d.u, d.y, kOrders, wrong_size); }, "has 3 coefficients");
  BatchIvOptions zero_iterations;
  zero_iterations.iterations = 0;
  expect_invalid([&] { estimate_iv(d.u, d.y, kOrders, zero_iterations); }, "iterations must be >= 1");
  expect_invalid([&] { estimate_iv(d.u, std::span(d.y).first(399), kOrders); }, "same length");
  expect_invalid([&] { estimate_iv(std::span(d.u).first(6), std::span(d.y).first(6), kOrders); },
                 "batch IV: too few samples");
  std::vector<double> bad = d.y;
  bad[5] = std::numeric_limits<double>::quiet_NaN();
  expect_invalid([&] { estimate_iv(d.u, bad, kOrders); }, "y[5] is not finite");
  expect_invalid([&] { estimate_iv_external(d.u, d.y, d.y, bad, kOrders); }, "zw[5] is not finite");
  expect_invalid([&] { estimate_iv_external(d.u, d.y, std::span(d.y).first(300), d.u, kOrders); },
                 "zy and zw must have the length of y");
  expect_invalid([&] { estimate_iv_external(d.u, d.y, d.y, std::vector<double>(400, 0.0), kOrders); },
                 "instrument column w(t-1) is identically zero");
  expect_invalid([&] { estimate_iv_external(d.u, d.y, d.y, std::vector<double>(400, 1.0), kOrders); },
                 "instrument matrix V is rank-deficient");
  expect_invalid([&] { simulate_arx_model(Eigen::Vector2d(1.0, 1.0), ArxOrders{1, 1, 1}, d.u); }, "unstable");
}

TEST(batch_iv, RejectsInstrumentsUncorrelatedWithRegressors) {
  // FIR model (na = 0): X = [u(t-1), u(t-2)], V = [w(t-1), w(t-2)]. u lives
  // on samples 0..189, w on 195..399: every product u(t-i) w(t-j), i, j in
  // {1, 2}, is zero, so V^T X = 0 exactly although V and X each have full rank.
  const ArxOrders fir{0, 2, 1};
  const std::size_t n = 400;
  const std::vector<double> p = prbs(n, 1, 4);
  std::vector<double> u(n, 0.0), w(n, 0.0);
  for (std::size_t t = 0; t < n; ++t) {
    if (t < 190) u[t] = p[t];
    if (t >= 195) w[t] = p[t];
  }
  const std::vector<double> y = simulate_arx(Eigen::Vector2d(1.0, 0.5), 0, 2, 1, u);
  expect_invalid([&] { estimate_iv_external(u, y, y, w, fir); }, "uncorrelated with the regressors");
}

}  // namespace
}  // namespace cmracd::ident
