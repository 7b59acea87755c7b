// Every configuration rule of the first-order controllers is rejected at
// construction with a message naming the field and the rule.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include "tests/control/first_order/first_order_configs.hpp"

namespace cmracd::test {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

template <class Make>
std::string rejection(Make make) {
  try {
    make();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

using MracOffset = control::MracFirstOrder<true>;
using LawOffset = control::FirstOrderLawConfig<true>;

void expect_law_rejected(const std::function<void(LawOffset&)>& edit, const std::string& message,
                         AdaptationForm form = AdaptationForm::robust) {
  LawOffset c = heater_law<true>(form);
  edit(c);
  EXPECT_NE(rejection([&] { MracOffset m(c); }).find(message), std::string::npos)
      << "expected '" << message << "', got '" << rejection([&] { MracOffset m(c); }) << "'";
}

TEST(FirstOrderConfig, TheSharedConfigurationsAreValid) {
  EXPECT_EQ(rejection([] { MracOffset m(heater_law<true>()); }), "(accepted)");
  EXPECT_EQ(rejection([] { MracOffset m(heater_law<true>(AdaptationForm::seed)); }), "(accepted)");
  EXPECT_EQ(rejection([] { control::MracFirstOrder<false> m(literature_law()); }), "(accepted)");
  for (const auto k : {IdentifierKind::rls, IdentifierKind::riv, IdentifierKind::sl})
    EXPECT_EQ(rejection([&] { control::CmracFirstOrder<true> m(heater_cmrac<true>(k)); }), "(accepted)");
}

TEST(FirstOrderConfig, CommonRules) {
  for (const auto form : {AdaptationForm::seed, AdaptationForm::robust}) {
    expect_law_rejected([](LawOffset& c) { c.reference_model.a_m = -1.0; }, "reference_model: ", form);
    expect_law_rejected([](LawOffset& c) { c.gamma = 0.0; }, "gamma must be finite and > 0", form);
    expect_law_rejected([](LawOffset& c) { c.gamma = kNan; }, "gamma must be finite and > 0", form);
    expect_law_rejected([](LawOffset& c) { c.plant.gain_sign = 0; }, "plant.gain_sign must be +1 or -1", form);
    expect_law_rejected([](LawOffset& c) { c.theta0(0) = kNan; }, "theta0 must be finite", form);
    expect_law_rejected([](LawOffset& c) { c.dead_zone.absolute = -1.0; }, "dead_zone: ", form);
  }
}

TEST(FirstOrderConfig, SeedFormRules) {
  expect_law_rejected([](LawOffset& c) { c.dead_zone.normalized = 0.1; },
                      "dead_zone.normalized applies to the robust form only", AdaptationForm::seed);
  expect_law_rejected(
      [](LawOffset& c) {
        c.leakage.kind = control::LeakageKind::sigma;
        c.leakage.rate = 0.01;
      },
      "leakage is a robust-form modification", AdaptationForm::seed);
  expect_law_rejected([](LawOffset& c) { c.adaptation_period_ticks = 10; }, "adaptation_period_ticks must be 1 in the seed form",
                      AdaptationForm::seed);
}

TEST(FirstOrderConfig, RobustFormRules) {
  expect_law_rejected([](LawOffset& c) { c.scaling.output = {50.0, 20.0}; }, "scaling: output_max must be finite and greater than output_min");
  expect_law_rejected([](LawOffset& c) { c.plant.gain_abs_max = kNan; }, "plant.gain_abs_max must be set");
  expect_law_rejected([](LawOffset& c) { c.plant.gain_abs_max = -0.1; }, "plant.gain_abs_max must be set");
  // |b_p|max per-unit = 0.2 * 5 / 30 = 0.0333; gamma = 60 gives exactly 2.
  expect_law_rejected([](LawOffset& c) { c.gamma = 60.0; }, "stability condition 0 < gamma * |b_p|max (per-unit) < 2");
  expect_law_rejected([](LawOffset& c) { c.bounds.lower(0) = 10.0; }, "bounds: bounds need finite lower <= upper");
  expect_law_rejected(
      [](LawOffset& c) {
        c.leakage.kind = control::LeakageKind::sigma;
        c.leakage.rate = 1.5;
      },
      "leakage rate must be in (0, 1)");
  expect_law_rejected([](LawOffset& c) { c.bounds.lower(1) = 0.0; }, "bounds.lower[k] must be > 0");
  expect_law_rejected([](LawOffset& c) { c.plant.gain_sign = -1; }, "bounds.upper[k] must be < 0");
  expect_law_rejected([](LawOffset& c) { c.theta0(1) = 10.0; }, "theta0 must lie inside robust.bounds");
  expect_law_rejected([](LawOffset& c) { c.adaptation_period_ticks = 0; }, "adaptation_period_ticks must be >= 1");
  // Without an offset parameter a shifted range cannot be matched.
  auto no_offset = literature_law();
  no_offset.scaling.output = {-1.0, 1.0};
  EXPECT_NE(rejection([&] { control::MracFirstOrder<false> m(no_offset); })
                .find("scaling.output_min and scaling.input_min must be 0 without an offset parameter"),
            std::string::npos);
}

using CmracOffset = control::CmracFirstOrder<true>;
using CmracConfig = CmracOffset::Config;

void expect_cmrac_rejected(const std::function<void(CmracConfig&)>& edit, const std::string& message,
                           AdaptationForm form = AdaptationForm::robust) {
  CmracConfig c = heater_cmrac<true>(IdentifierKind::rls, form);
  edit(c);
  const std::string got = rejection([&] { CmracOffset m(c); });
  EXPECT_NE(got.find(message), std::string::npos) << "expected '" << message << "', got '" << got << "'";
}

TEST(FirstOrderConfig, CmracRules) {
  expect_cmrac_rejected([](CmracConfig& c) { c.law.gamma = -1.0; }, "first-order law: gamma must be finite and > 0");
  expect_cmrac_rejected([](CmracConfig& c) { c.identifier.nk = 2; }, "identifier.nk must be 1");
  expect_cmrac_rejected([](CmracConfig& c) { c.gamma_couple = -0.1; }, "gamma_couple must be finite and >= 0",
                        AdaptationForm::seed);
  expect_cmrac_rejected([](CmracConfig& c) { c.gamma_couple = 0.1; }, "gamma_couple is the seed form's coupling");
  expect_cmrac_rejected([](CmracConfig& c) { c.gamma_indirect = 2.0; }, "gamma_indirect must be in (0, 2)");
  expect_cmrac_rejected([](CmracConfig& c) { c.gamma_indirect = 0.0; }, "gamma_indirect must be in (0, 2)");
  expect_cmrac_rejected([](CmracConfig& c) { c.law.plant.gain_abs_min = 0.0; }, "plant.gain_abs_min must be > 0 and <= gain_abs_max");
  expect_cmrac_rejected([](CmracConfig& c) { c.law.plant.gain_abs_min = 0.3; }, "plant.gain_abs_min must be > 0 and <= gain_abs_max");
  expect_cmrac_rejected([](CmracConfig& c) { c.law.plant.gain_abs_min = kNan; }, "plant.gain_abs_min is required");
  expect_cmrac_rejected([](CmracConfig& c) { c.identifier.rls.theta0(1) = -0.05; },
                        "identifier theta0[1] (initial b_p estimate) must have sign plant.gain_sign");
  expect_cmrac_rejected(
      [](CmracConfig& c) {
        c.identifier.rls.theta0(1) = 0.0;
        c.start_at_certainty_equivalence = true;
      },
      "start_at_certainty_equivalence needs the identifier's initial b_p estimate", AdaptationForm::seed);
  // Estimate [0.9, 0.01, 0]: k_ce = b_m / b^ = 1.24, theta_ce = (a^ - a_m) / b^
  // = (-0.9 + 0.9876) / 0.01 = 8.76 > bounds.upper[theta] = 5.
  expect_cmrac_rejected(
      [](CmracConfig& c) {
        c.identifier.rls.theta0(1) = 0.01;
        c.start_at_certainty_equivalence = true;
      },
      "certainty-equivalence start parameters must be finite and lie inside law.bounds");
  // The identifier's own rules surface unchanged.
  expect_cmrac_rejected([](CmracConfig& c) { c.identifier.rls.lambda = 1.5; }, "lambda must be in (0, 1]");
  expect_cmrac_rejected([](CmracConfig& c) { c.identifier.min_excitation_ratio = 1.0; }, "min_excitation_ratio");
}

TEST(FirstOrderConfig, CertaintyEquivalenceStartUsesTheInitialEstimate) {
  // Estimate = the true heater [0.991701, 0.0497922, 0.165974]: the start is theta*.
  auto c = heater_cmrac<true>(IdentifierKind::rls);
  const auto plant = heater();
  c.identifier.rls.theta0 = control::FirstOrderParameters<true>{-plant.a_p, plant.b_p, plant.c};
  c.start_at_certainty_equivalence = true;
  const CmracOffset m(c);
  const auto star = control::matching_parameters<true>(plant.truth(), c.law.reference_model);
  EXPECT_LT(relative_parameter_error(m.initial_parameters(), star), 1e-12);
  const auto s = m.initial_state(20.0);
  EXPECT_LT(relative_parameter_error(m.parameters(s), star), 1e-12);
}

}  // namespace
}  // namespace cmracd::test
