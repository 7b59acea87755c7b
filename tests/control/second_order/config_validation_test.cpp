// Every configuration rule of MRAC-2 and CMRAC-2 is enforced in the constructor
// with a std::invalid_argument that names the field and the rule.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "control/second_order/cmrac.hpp"
#include "control/second_order/mrac.hpp"
#include "control/second_order/prior.hpp"
#include "testing/water_brake_configs.hpp"

namespace cmracd::control {
namespace {

// Runs make() and expects std::invalid_argument whose message contains `part`.
void expect_rejected(const std::function<void()>& make, const std::string& part) {
  try {
    make();
    ADD_FAILURE() << "accepted; expected a message containing '" << part << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << "message: " << e.what();
  }
}

template <class Edit>
void mrac_rejects(Edit edit, const std::string& part) {
  auto c = test::water_brake_mrac_robust();
  edit(c);
  expect_rejected([&] { MracSecondOrder<false> m(c); }, part);
}

template <class Edit>
void cmrac_rejects(Edit edit, const std::string& part) {
  auto c = test::water_brake_cmrac_robust();
  edit(c);
  expect_rejected([&] { CmracSecondOrder<false> m(c); }, part);
}

TEST(SecondOrderConfigValidation, DefaultConfigurationsAreValid) {
  EXPECT_NO_THROW(MracSecondOrder<false>(MracSecondOrderConfig<false>{}));
  EXPECT_NO_THROW(MracSecondOrder<true>(MracSecondOrderConfig<true>{}));
  EXPECT_NO_THROW(CmracSecondOrder<false>(CmracSecondOrderConfig<false>{}));
  EXPECT_NO_THROW(CmracSecondOrder<true>(CmracSecondOrderConfig<true>{}));
}

TEST(SecondOrderConfigValidation, DefaultsOfTheWaterBrakeAreAccepted) {
  EXPECT_NO_THROW(MracSecondOrder<false>(test::water_brake_mrac_robust()));
  EXPECT_NO_THROW(CmracSecondOrder<false>(test::water_brake_cmrac_robust()));
  for (auto kind : {IdentifierKind::riv, IdentifierKind::sl})
    EXPECT_NO_THROW(CmracSecondOrder<false>(test::water_brake_cmrac_robust(kind)));
}

TEST(SecondOrderConfigValidation, PoleRadiusOfTheAdmissibleEstimates) {
  cmrac_rejects([](auto& c) { c.pole_radius_max = 1.0; }, "pole_radius_max must be in (0, 1)");
  cmrac_rejects([](auto& c) { c.pole_radius_max = 0.0; }, "pole_radius_max must be in (0, 1)");
  auto seed = test::water_brake_cmrac_robust();
  seed.form = AdaptationForm::seed;
  seed.pole_radius_max = 2.0;  // the seed form projects nothing: the field is not read
  EXPECT_NO_THROW(CmracSecondOrder<false> m(seed));
}

TEST(SecondOrderConfigValidation, CommonFields) {
  mrac_rejects([](auto& c) { c.reference_model.a_m2 = 1.5; }, "reference_model");
  mrac_rejects([](auto& c) { c.plant.gain_sign = 0; }, "plant.gain_sign must be +1 or -1");
  mrac_rejects([](auto& c) { c.theta0(1) = std::nan(""); }, "theta0 must be finite");
  mrac_rejects([](auto& c) { c.scaling.output.max = c.scaling.output.min; }, "scaling");
  cmrac_rejects([](auto& c) { c.reference_model.b_m0 = 1.0; }, "reference_model");
}

TEST(SecondOrderConfigValidation, RobustLaw) {
  mrac_rejects([](auto& c) { c.robust.gamma = 0.0; }, "robust.gamma must be finite and > 0");
  mrac_rejects([](auto& c) { c.robust.rho_min = 5.0; }, "rho_min");
  mrac_rejects([](auto& c) { c.robust.gamma = 0.6; }, "robust.gamma * robust.rho_max must be < 2");
  mrac_rejects([](auto& c) { c.robust.bounds.lower(kThetaK) = 0.0; }, "robust.bounds.lower[k] must be > 0");
  mrac_rejects([](auto& c) { c.robust.bounds.lower(kTheta2) = 60.0; }, "robust.bounds");
  mrac_rejects([](auto& c) {
    c.robust.leakage.kind = LeakageKind::sigma;
    c.robust.leakage.rate = 1.5;
  }, "robust.leakage");
  mrac_rejects([](auto& c) { c.robust.dead_zone.absolute = -1.0; }, "robust.dead_zone");
  mrac_rejects([](auto& c) { c.robust.adaptation_period_ticks = 0; }, "adaptation_period_ticks must be in [1");
  mrac_rejects([](auto& c) { c.gamma_rho = 2.0; }, "gamma_rho must be in [0, 2)");
  mrac_rejects([](auto& c) { c.rho0 = -0.5; }, "rho0 must lie in");
  mrac_rejects([](auto& c) { c.theta0(kTheta0) = -60.0; }, "theta0 must lie inside robust.bounds");
  cmrac_rejects([](auto& c) { c.robust.gamma = 0.6; }, "robust.gamma * robust.rho_max must be < 2");
  // sgn(k_p) = -1 with k_m > 0: k* < 0, so the box must keep k below zero.
  mrac_rejects([](auto& c) { c.plant.gain_sign = -1; }, "robust.bounds.upper[k] must be < 0");
}

TEST(SecondOrderConfigValidation, SeedLaw) {
  mrac_rejects([](auto& c) {
    c.form = AdaptationForm::seed;
    c.seed.gamma = 0.0;
  }, "seed.gamma must be finite and > 0");
  mrac_rejects([](auto& c) {
    c.form = AdaptationForm::seed;
    c.seed.dead_zone = -1.0;
  }, "seed.dead_zone");
  cmrac_rejects([](auto& c) {
    c.form = AdaptationForm::seed;
    c.seed.gamma_couple = -1.0;
  }, "seed.gamma_couple");
}

TEST(SecondOrderConfigValidation, CmracFields) {
  cmrac_rejects([](auto& c) { c.identifier.nk = 2; }, "identifier.nk must be 1");
  cmrac_rejects([](auto& c) { c.identifier.rls.lambda = 1.5; }, "identifier: RLS");
  cmrac_rejects([](auto& c) { c.gamma_indirect = 2.0; }, "gamma_indirect must be in (0, 2)");
  cmrac_rejects([](auto& c) { c.gamma_indirect = 0.0; }, "gamma_indirect must be in (0, 2)");
  cmrac_rejects([](auto& c) { c.b_p0_max = 1.0; }, "b_p0_max must be in (0, 1)");
  cmrac_rejects([](auto& c) { c.identifier.rls.theta0(2) = 0.0; }, "start_at_certainty_equivalence");
  cmrac_rejects([](auto& c) { c.identifier.rls.theta0(2) *= 0.01; }, "must lie inside robust.bounds");
}

TEST(SecondOrderConfigValidation, StructuredPrior) {
  const auto x0 = ident::to_arx(test::seed_water_brake_per_unit().plant());
  StructuredPriorSpec bad;
  bad.other_sigma = 0.0;
  EXPECT_THROW(structured_prior_covariance<false>(x0, bad), std::invalid_argument);
  SecondOrderTheta<false> complex_poles(1.0, -0.5, 0.1, 0.0);  // z^2 - z + 0.5
  EXPECT_THROW(structured_prior_covariance<false>(complex_poles, StructuredPriorSpec{}), std::invalid_argument);
  // The shape: the gain direction [0, 0, k_p, k_p b_p0] carries gain_sigma_rel^2 / s_e^2.
  StructuredPriorSpec spec;
  spec.equation_noise_sigma = 0.5;
  const auto p = structured_prior_covariance<false>(x0, spec);
  SecondOrderTheta<false> d_g(0.0, 0.0, x0(2), x0(3));
  EXPECT_NEAR(d_g.dot(p * d_g) / (d_g.squaredNorm() * d_g.squaredNorm()), 1.0 / 0.25, 1e-3);
}

}  // namespace
}  // namespace cmracd::control
