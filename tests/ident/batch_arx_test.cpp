// Batch ARX least squares, seed eq. (2.59)-(2.62), on data whose true model
// the test knows: the seed's water-brake ARX (§3.1.4) at 1 ms,
//   A(q) = 1 - 1.699 q^-1 + 0.6996 q^-2,  B(q) = 1.597 q^-1 - 1.292 q^-2,
// theta = [1.699, -0.6996, 1.597, -1.292], poles 0.998 and 0.701.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "ident/arx_regressor.hpp"
#include "ident/batch_arx.hpp"
#include "ident/transfer_forms.hpp"
#include "testing/test_signals.hpp"

namespace cmracd::ident {
namespace {

using test::prbs;
using test::seed_water_brake_theta;
using test::simulate_arx;
using test::white_noise;

const ArxOrders kWaterBrakeOrders{2, 2, 1};

double relative_error(const Eigen::VectorXd& estimate, const Eigen::VectorXd& truth) {
  return (estimate - truth).norm() / truth.norm();
}

// Runs f, expects std::invalid_argument whose message contains `part`.
template <typename F>
void expect_invalid(F f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning '" << part << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << "message: " << e.what();
  }
}

TEST(batch_arx, RecoversNoiseFreeWaterBrake) {
  // Noise-free data satisfy y = X theta exactly, so LS returns theta up to
  // rounding: measured 9e-14 relative (6e-16 without the 5 V offset; the
  // offset makes the u columns nearly parallel to each other and to y's).
  // 1e-6 is the required recovery.
  // u = 5 V +- 1 V: a valve command around an operating point, which the
  // offset-free ARX describes exactly from zero initial conditions.
  std::vector<double> u = prbs(5000, 1, 7);
  for (auto& x : u) x = 5.0 + x;
  const std::vector<double> y = simulate_arx(seed_water_brake_theta(), 2, 2, 1, u);
  const BatchArxResult r = estimate_arx(u, y, kWaterBrakeOrders);
  const double err = relative_error(r.theta, seed_water_brake_theta());
  std::cout << "[ batch LS ] noise-free water brake: relative error " << err << "\n";
  EXPECT_LT(err, 1e-6) << r.theta.transpose();
  EXPECT_EQ(r.first_sample, 2);  // t0 = max(na, nk + nb - 1) = max(2, 2)
  EXPECT_EQ(r.rows, 5000 - 2);
  EXPECT_LT(r.loss, 1e-20);  // residuals are rounding only
}

TEST(batch_arx, RegressionRowsMatchTheOnlineRegressor) {
  // X's row for sample t must be the online phi(t) of arx_regressor.hpp,
  // with nk = 3 so that the u lags are t-3, t-4: t0 = max(2, 3 + 2 - 1) = 4.
  const ArxOrders orders{2, 2, 3};
  std::vector<double> u(12), y(12);
  for (std::size_t t = 0; t < u.size(); ++t) {
    u[t] = 100.0 + static_cast<double>(t);  // u(t) = 100 + t, y(t) = -t: every lag is recognizable
    y[t] = -static_cast<double>(t);
  }
  const ArxRegression reg = build_arx_regression(u, y, orders);
  ASSERT_EQ(reg.first_sample, 4);
  ASSERT_EQ(reg.x.rows(), 8);
  // Row 0 is t = 4: [y(3), y(2), u(1), u(0)] = [-3, -2, 101, 100], target y(4) = -4.
  EXPECT_EQ(reg.x.row(0), Eigen::RowVector4d(-3.0, -2.0, 101.0, 100.0));
  EXPECT_EQ(reg.y(0), -4.0);
  const ArxRegressor<2, 2> online(3);
  auto h = online.steady_history(0.0, 0.0);
  for (std::size_t t = 0; t < u.size(); ++t) {
    if (t >= 4) {
      EXPECT_EQ(online.phi(h).transpose(), reg.x.row(static_cast<Eigen::Index>(t) - 4)) << "t = " << t;
    }
    online.push(h, y[t], u[t]);
  }
}

TEST(batch_arx, AgreesWithIndependentNormalEquations) {
  // The same noisy data solved by seed eq. (2.62) written out: X^T X and
  // X^T y accumulated with plain loops straight from u and y (no shared
  // regression code), solved by LDLT. cond(X^T X) = 2e5 here (measured),
  // so the normal equations carry errors of order 2e5 * eps ~ 5e-11 plus
  // the accumulation of 20000 products: measured agreement 1.7e-10, and
  // 1e-9 relative is the required one.
  const std::size_t n = 20000;
  const std::vector<double> u = prbs(n, 3, 21);
  const std::vector<double> e = white_noise(n, 0.03, 22);
  const std::vector<double> y = simulate_arx(seed_water_brake_theta(), 2, 2, 1, u, e);
  const BatchArxResult r = estimate_arx(u, y, kWaterBrakeOrders);

  Eigen::Matrix4d xtx = Eigen::Matrix4d::Zero();
  Eigen::Vector4d xty = Eigen::Vector4d::Zero();
  for (std::size_t t = 2; t < n; ++t) {
    const double phi[4] = {y[t - 1], y[t - 2], u[t - 1], u[t - 2]};
    for (int i = 0; i < 4; ++i) {
      xty(i) += phi[i] * y[t];
      for (int j = 0; j < 4; ++j) xtx(i, j) += phi[i] * phi[j];
    }
  }
  const Eigen::Vector4d theta_ne = xtx.ldlt().solve(xty);
  const double diff = relative_error(r.theta, theta_ne);
  std::cout << "[ batch LS ] QR vs normal equations: relative difference " << diff << "\n";
  EXPECT_LT(diff, 1e-9) << "QR " << r.theta.transpose() << "\nNE " << theta_ne.transpose();
}

TEST(batch_arx, LossAndFpeOnEquationErrorNoise) {
  // Equation-error noise e ~ N(0, 0.03^2), the seed's loss 0.000896: the LS
  // residuals estimate e, so V = (1/N) sum e^2 ~ sigma^2 = 9e-4 with a
  // relative standard deviation sqrt(2/N) = 1 % at N = 20000 (plus a
  // downward bias d/N = 0.02 %): 5 % is a five-sigma band.
  const std::size_t n = 20000;
  const double sigma = 0.03;
  const std::vector<double> u = prbs(n, 3, 5);
  const std::vector<double> e = white_noise(n, sigma, 6);
  const std::vector<double> y = simulate_arx(seed_water_brake_theta(), 2, 2, 1, u, e);
  const BatchArxResult r = estimate_arx(u, y, kWaterBrakeOrders);
  std::cout << "[ batch LS ] loss " << r.loss << " (sigma^2 = " << sigma * sigma << "), FPE " << r.fpe
            << ", theta " << r.theta.transpose() << "\n";
  EXPECT_NEAR(r.loss, sigma * sigma, 0.05 * sigma * sigma);
  // FPE = V (1 + d/N) / (1 - d/N), d = 4, N = 19998 rows: the exact formula.
  const double d = 4.0, rows = 19998.0;
  ASSERT_EQ(r.rows, 19998);
  EXPECT_DOUBLE_EQ(r.fpe, r.loss * (1.0 + d / rows) / (1.0 - d / rows));
  // With white equation error LS is consistent: the estimate lies within a
  // few of its own reported standard deviations of the truth (measured
  // sd ~ [1e-3, 1e-3, 5e-4, 1.5e-3]); 5 sd per coefficient.
  const Eigen::Vector4d truth = seed_water_brake_theta();
  for (int k = 0; k < 4; ++k)
    EXPECT_NEAR(r.theta(k), truth(k), 5.0 * r.std_errors(k)) << "coefficient " << k << " sd " << r.std_errors(k);
}

TEST(batch_arx, ReportedStdErrorsMatchTheSpreadOverRealizations) {
  // The "(+-...)" of MATLAB's display: sqrt(diag(V (X^T X)^-1)). Over 100
  // noise realizations (same input) the sample standard deviation of each
  // coefficient must match the reported one; the sample sd of 100 draws has
  // a relative standard deviation 1/sqrt(2*99) = 7 %, so +-25 % is a
  // 3.5-sigma band. (Measured ratios observed/reported with 400 runs:
  // 0.98, 0.98, 0.99, 0.98.)
  const std::size_t n = 4000;
  const std::vector<double> u = prbs(n, 3, 9);
  const Eigen::Vector4d truth = seed_water_brake_theta();
  Eigen::Vector4d sum = Eigen::Vector4d::Zero(), sum_sq = Eigen::Vector4d::Zero();
  Eigen::Vector4d reported = Eigen::Vector4d::Zero();
  const int runs = 100;
  for (int k = 0; k < runs; ++k) {
    const std::vector<double> e = white_noise(n, 0.03, 1000 + static_cast<std::uint64_t>(k));
    const BatchArxResult r = estimate_arx(u, simulate_arx(truth, 2, 2, 1, u, e), kWaterBrakeOrders);
    const Eigen::Vector4d dev = r.theta - truth;
    sum += dev;
    sum_sq += dev.cwiseProduct(dev);
    reported += r.std_errors / runs;
  }
  const Eigen::Vector4d mean = sum / runs;
  const Eigen::Vector4d spread = ((sum_sq - runs * mean.cwiseProduct(mean)) / (runs - 1)).cwiseSqrt();
  std::cout << "[ batch LS ] sd reported " << reported.transpose() << ", observed " << spread.transpose() << "\n";
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(spread(k) / reported(k), 1.0, 0.25) << "coefficient " << k;
}

TEST(batch_arx, PolesAndDcGainOfTheSeedModel) {
  // z^2 - 1.699 z + 0.6996: (1.699 +- sqrt(2.886601 - 2.7984)) / 2
  // = (1.699 +- 0.296987) / 2 = 0.997993 and 0.701007.
  const Eigen::VectorXd theta = seed_water_brake_theta();
  const auto p = arx_poles(theta, 2);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NEAR(p[0].real(), 0.997993, 1e-6);
  EXPECT_NEAR(p[1].real(), 0.701007, 1e-6);
  EXPECT_EQ(p[0].imag(), 0.0);
  EXPECT_TRUE(arx_stable(theta, 2));
  // B(1)/A(1) = 0.305 / 0.0006 = 508.33
  EXPECT_NEAR(arx_dc_gain(theta, 2, 2), 508.333, 1e-3);
  EXPECT_FALSE(arx_stable(Eigen::Vector2d(1.0, 1.0), 1));  // pole exactly at 1: an integrator
}

TEST(batch_arx, RejectsBadInput) {
  const std::vector<double> u = prbs(100, 1, 3);
  const std::vector<double> y = simulate_arx(seed_water_brake_theta(), 2, 2, 1, u);
  expect_invalid([&] { estimate_arx(u, std::vector<double>(99, 0.0), kWaterBrakeOrders); },
                 "u and y must have the same length, got 100 and 99");
  // 6 samples, t0 = 2: 4 rows for 4 parameters, no degree of freedom left.
  expect_invalid([&] { estimate_arx(std::span(u).first(6), std::span(y).first(6), kWaterBrakeOrders); },
                 "too few samples for the orders (na=2, nb=2, nk=1): 6 samples give 4 regression rows");
  expect_invalid([&] { estimate_arx(std::span(u).first(1), std::span(y).first(1), kWaterBrakeOrders); },
                 "at least 7 samples");
  std::vector<double> bad = y;
  bad[17] = std::numeric_limits<double>::quiet_NaN();
  expect_invalid([&] { estimate_arx(u, bad, kWaterBrakeOrders); }, "y[17] is not finite");
  std::vector<double> bad_u = u;
  bad_u[42] = std::numeric_limits<double>::infinity();
  expect_invalid([&] { estimate_arx(bad_u, y, kWaterBrakeOrders); }, "u[42] is not finite (inf)");
  expect_invalid([&] { estimate_arx(u, y, ArxOrders{2, 0, 1}); }, "nb must be >= 1");
  expect_invalid([&] { estimate_arx(u, y, ArxOrders{2, 2, 0}); }, "nk must be >= 1");
}

TEST(batch_arx, RejectsDataThatAreNotExciting) {
  // A constant input makes the columns u(t-1) and u(t-2) identical: X has
  // rank 3 of 4, and b1, b2 are not separately identifiable (only b1 + b2).
  const std::vector<double> u(500, 2.0);
  const std::vector<double> y = simulate_arx(seed_water_brake_theta(), 2, 2, 1, u);
  expect_invalid([&] { estimate_arx(u, y, kWaterBrakeOrders); }, "not exciting enough for na=2, nb=2, nk=1");
  expect_invalid([&] { estimate_arx(u, y, kWaterBrakeOrders); }, "rank-deficient");
  // All zero: the y(t-1) column is empty, named in the message.
  const std::vector<double> zero(500, 0.0);
  expect_invalid([&] { estimate_arx(zero, zero, kWaterBrakeOrders); }, "column y(t-1) is identically zero");
}

}  // namespace
}  // namespace cmracd::ident
