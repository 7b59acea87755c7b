#include "control/common/reference_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

namespace cmracd::control {
namespace {

TEST(FirstOrderReferenceModel, FromTimeConstantHasUnityGainAndExactStepResponse) {
  // tau = 2 s at T = 0.25 s: pole p = exp(-0.125), a_m = -p, b_m = 1 - p.
  const auto m = FirstOrderReferenceModel::from_time_constant(2.0, 0.25);
  const double p = std::exp(-0.125);
  EXPECT_DOUBLE_EQ(m.a_m, -p);
  EXPECT_DOUBLE_EQ(m.dc_gain(), 1.0);
  FirstOrderFilterState s;
  for (int t = 1; t <= 40; ++t) {
    const double y = advance(m, s, 1.0);
    EXPECT_NEAR(y, 1.0 - std::pow(p, t), 1e-14) << "t = " << t;  // sampled 1 - e^{-tT/tau}
  }
}

TEST(SecondOrderReferenceModel, PolesAreExponentialsOfContinuousPoles) {
  const double w = 20.0, zeta = 0.7, period = 0.001;
  const auto m = SecondOrderReferenceModel::from_natural_frequency(w, zeta, period, -0.5);
  const std::complex<double> s1(-zeta * w, w * std::sqrt(1 - zeta * zeta));
  const std::complex<double> z1 = std::exp(s1 * period);
  // z^2 + a_m1 z + a_m2 = (z - z1)(z - conj z1): a_m1 = -2 Re z1, a_m2 = |z1|^2.
  EXPECT_NEAR(m.a_m1, -2.0 * z1.real(), 1e-14);
  EXPECT_NEAR(m.a_m2, std::norm(z1), 1e-14);
  EXPECT_NEAR(m.dc_gain(), 1.0, 1e-12);
  SecondOrderFilterState s;
  double y = 0.0;
  for (int t = 0; t < 2000; ++t) y = advance(m, s, 1.0);  // 2 s = 40 / (zeta w) time constants
  EXPECT_NEAR(y, 1.0, 1e-9);
}

TEST(SecondOrderReferenceModel, OverdampedPolesAreReal) {
  const auto m = SecondOrderReferenceModel::from_natural_frequency(10.0, 2.0, 0.01);
  const double r1 = std::exp(-10.0 * (2.0 - std::sqrt(3.0)) * 0.01);
  const double r2 = std::exp(-10.0 * (2.0 + std::sqrt(3.0)) * 0.01);
  EXPECT_NEAR(m.a_m1, -(r1 + r2), 1e-14);
  EXPECT_NEAR(m.a_m2, r1 * r2, 1e-14);
}

TEST(ReferenceModels, SteadyStateIsAnEquilibrium) {
  const auto m1 = FirstOrderReferenceModel::from_time_constant(1.0, 0.1);
  auto s1 = steady_state(m1, 3.0);
  EXPECT_NEAR(advance(m1, s1, 3.0), 3.0, 1e-14);
  const auto m2 = SecondOrderReferenceModel::from_natural_frequency(5.0, 0.8, 0.01, 0.3);
  auto s2 = steady_state(m2, 3.0);
  EXPECT_NEAR(advance(m2, s2, 3.0), 3.0, 1e-13);
}

TEST(ReferenceModels, ValidationNamesTheRule) {
  EXPECT_THROW(FirstOrderReferenceModel::from_time_constant(0.0, 0.1), std::invalid_argument);
  EXPECT_THROW((FirstOrderReferenceModel{-1.0, 0.1}.validate()), std::invalid_argument);
  EXPECT_THROW((SecondOrderReferenceModel{-2.0, 1.01, 0.1, 0.0}.validate()), std::invalid_argument);
  try {
    SecondOrderReferenceModel{-1.6, 0.64, 0.04, 1.0}.validate();
    FAIL() << "b_m0 = 1 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("b_m0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cmracd::control
