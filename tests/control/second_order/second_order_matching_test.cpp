// The explicit matching solution and closed-loop estimation errors of
// control/second_order/matching.hpp against the polynomial matching equation
// solved numerically here, and their gradients against finite differences.
#include "control/second_order/matching.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <vector>

#include "control/second_order/detail/sensitivity_filters.hpp"
#include "testing/water_brake_plant.hpp"

namespace cmracd::control {
namespace {

using Poly = std::vector<double>;  // coefficients, highest power of z first

Poly mul(const Poly& a, const Poly& b) {
  Poly c(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  return c;
}
// a padded at the front (high powers) to length n.
Poly pad(const Poly& a, std::size_t n) {
  Poly p(n - a.size(), 0.0);
  p.insert(p.end(), a.begin(), a.end());
  return p;
}

struct Case {
  ident::SecondOrderPlant plant;
  SecondOrderReferenceModel model;
};

SecondOrderReferenceModel model_from_poles(double p1, double p2, double b_m0) {
  SecondOrderReferenceModel m;
  m.a_m1 = -(p1 + p2);
  m.a_m2 = p1 * p2;
  m.b_m0 = b_m0;
  m.k_m = (1.0 + m.a_m1 + m.a_m2) / (1.0 + b_m0);
  return m;
}

std::vector<Case> cases() {
  return {
      {test::seed_water_brake_per_unit().plant(), model_from_poles(0.70, 0.98, 0.0)},
      {test::seed_water_brake_nm_per_v().plant(), model_from_poles(0.70, 0.98, -0.5)},
      {{-1.2, 0.5, 0.8, 0.3, 0.0}, SecondOrderReferenceModel::from_natural_frequency(20.0, 0.8, 0.01, 0.2)},
      {{0.4, -0.3, -2.0, -0.6, 0.0}, model_from_poles(0.5, -0.2, 0.6)},  // k_p < 0, unstable open loop
  };
}

// Solves (z + b_m0 - theta1) R_p - k_p Z_p (theta2 + theta0 (z + b_m0)) = Z_p R_m for
// (theta1, theta2, theta0): both sides are monic cubics, so the z^2, z^1, z^0
// coefficients give three linear equations in the unknowns.
Eigen::Vector3d solve_matching_numerically(const ident::SecondOrderPlant& p, const SecondOrderReferenceModel& m) {
  const Poly rp{1.0, p.a_p1, p.a_p2}, zp{1.0, p.b_p0}, rm{1.0, m.a_m1, m.a_m2}, zl{1.0, m.b_m0};
  const Poly base = mul(zl, rp);                                 // (z + b_m0) R_p
  const Poly c1 = pad(rp, 4);                                    // coefficient of -theta1
  const Poly c2 = pad(Poly{p.k_p * zp[0], p.k_p * zp[1]}, 4);    // coefficient of -theta2
  const Poly c0 = mul(Poly{p.k_p * zp[0], p.k_p * zp[1]}, zl);   // coefficient of -theta0
  const Poly rhs = mul(zp, rm);
  Eigen::Matrix3d a;
  Eigen::Vector3d b;
  for (int row = 0; row < 3; ++row) {
    const std::size_t k = static_cast<std::size_t>(row) + 1;  // skip z^3
    a(row, 0) = -c1[k];
    a(row, 1) = -c2[k];
    a(row, 2) = -pad(c0, 4)[k];
    b(row) = rhs[k] - base[k];
  }
  return a.fullPivLu().solve(b);
}

TEST(SecondOrderMatching, ExplicitThetaEqualsNumericalSolutionOfPolynomialEquation) {
  for (const auto& c : cases()) {
    const auto theta = matching_theta<false>(c.plant, c.model);
    const Eigen::Vector3d numeric = solve_matching_numerically(c.plant, c.model);
    const double scale = 1.0 + theta.cwiseAbs().maxCoeff();
    EXPECT_NEAR(theta(kTheta1), numeric(0), 1e-10 * scale);
    EXPECT_NEAR(theta(kTheta2), numeric(1), 1e-10 * scale);
    EXPECT_NEAR(theta(kTheta0), numeric(2), 1e-10 * scale);
    EXPECT_NEAR(c.plant.k_p * theta(kThetaK), c.model.k_m, 1e-15);  // k_p k = k_m
  }
}

TEST(SecondOrderMatching, WaterBrakePerUnitThetaStarByHand) {
  // Per unit: k_p = 1.597 / 500 = 0.003194, b_p0 = -0.80902, a_p1 = -1.699, a_p2 = 0.6996.
  // W_m poles 0.70, 0.98, b_m0 = 0: a_m1 = -1.68, a_m2 = 0.686, k_m = 0.006.
  // k* = 0.006 / 0.003194 = 1.87852; theta1* = 0.80902; theta0* = -0.019 / 0.003194 = -5.94865;
  // theta2* = 0.0136 / 0.003194 = 4.25798.
  const auto c = cases()[0];
  const auto theta = matching_theta<false>(c.plant, c.model);
  EXPECT_NEAR(theta(kThetaK), 1.87852, 1e-5);
  EXPECT_NEAR(theta(kTheta1), 0.80902, 1e-5);
  EXPECT_NEAR(theta(kTheta2), 4.25798, 1e-5);
  EXPECT_NEAR(theta(kTheta0), -5.94865, 1e-5);
}

TEST(SecondOrderMatching, ResidualsVanishAtTruePlantAndThetaStar) {
  for (auto c : cases()) {
    c.plant.offset = 0.37;
    const auto theta = matching_theta<true>(c.plant, c.model);
    const auto e = closed_loop_errors<true>(theta, c.plant, c.model);
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(e(i), 0.0, 1e-15) << "residual " << i;
    // Away from theta* each residual is its own parameter's error times its gradient.
    auto off = theta;
    off(kTheta2) += 0.5;
    const auto e2 = closed_loop_errors<true>(off, c.plant, c.model);
    EXPECT_NEAR(e2(kTheta2), 0.5 * c.plant.k_p, 1e-14);
  }
}

TEST(SecondOrderMatching, GradientsMatchFiniteDifferences) {
  const double h = 1e-6;
  for (auto c : cases()) {
    c.plant.offset = -0.2;
    SecondOrderTheta<true> theta;
    theta << 0.7, -0.2, 1.3, -0.4, 0.1;
    const auto g = closed_loop_error_gradient<true>(c.plant, c.model);
    for (int j = 0; j < 5; ++j) {
      auto tp = theta, tm = theta;
      tp(j) += h;
      tm(j) -= h;
      const SecondOrderTheta<true> d = (closed_loop_errors<true>(tp, c.plant, c.model) - closed_loop_errors<true>(tm, c.plant, c.model)) / (2 * h);
      for (int i = 0; i < 5; ++i) EXPECT_NEAR(d(i), i == j ? g(j) : 0.0, 1e-8) << i << "," << j;
    }
    // d e_cl / d x for x = [-a_p1, -a_p2, k_p, k_p b_p0, c].
    SecondOrderTheta<true> x;
    x << -c.plant.a_p1, -c.plant.a_p2, c.plant.k_p, c.plant.k_p * c.plant.b_p0, c.plant.offset;
    const auto jac = closed_loop_error_arx_jacobian<true>(theta, x, c.model);
    for (int j = 0; j < 5; ++j) {
      auto xp = x, xm = x;
      const double hj = h * (1.0 + std::fabs(x(j)));
      xp(j) += hj;
      xm(j) -= hj;
      const SecondOrderTheta<true> d = (closed_loop_errors<true>(theta, plant_from_estimate<true>(xp), c.model) -
                      closed_loop_errors<true>(theta, plant_from_estimate<true>(xm), c.model)) / (2 * hj);
      for (int i = 0; i < 5; ++i) EXPECT_NEAR(d(i), jac(i, j), 1e-6 * (1.0 + std::fabs(jac(i, j)))) << i << "," << j;
    }
  }
}

TEST(SensitivityFilters, StepAndSteadyStateByHand) {
  const SensitivityFilters f(0.5, 1.0);
  SensitivityFilterState s;
  f.advance(s, 2.0, -1.0);  // omega(1) = 0.5 * 0 + u(0)
  EXPECT_DOUBLE_EQ(s.omega1, 2.0);
  EXPECT_DOUBLE_EQ(s.omega2, -1.0);
  f.advance(s, 2.0, -1.0);  // 0.5 * 2 + 2 = 3
  EXPECT_DOUBLE_EQ(s.omega1, 3.0);
  const auto ss = f.steady_state(2.0, -1.0);  // 2 / (1 - 0.5) = 4
  EXPECT_DOUBLE_EQ(ss.omega1, 4.0);
  EXPECT_DOUBLE_EQ(ss.omega2, -2.0);
  EXPECT_THROW(SensitivityFilters(1.0, 1.0), std::invalid_argument);
  EXPECT_DOUBLE_EQ(SensitivityFilters::for_model(model_from_poles(0.7, 0.9, -0.3)).lambda(), 0.3);
}

}  // namespace
}  // namespace cmracd::control
