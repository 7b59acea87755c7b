// The controller: section's adaptive laws: the water-brake and heater profiles
// parse to the tuned configurations of the control tests, and every class of
// error in the section names file, line, key path and rule.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/profile_text.hpp"

#include "config/profile.hpp"
#include "tests/control/first_order/first_order_configs.hpp"
#include "testing/water_brake_configs.hpp"

namespace cmracd::config {
namespace {

constexpr const char* kFile = "wb.yaml";

// Everything but the controller section (the water brake at 1 ms).
const std::string kBase = R"(profile: t
loop:
  period_s: 0.001
  measured_channel: torque_nm
  actuator_channel: valve_cmd_v
hal:
  driver: sim
  sim:
    preset: water_brake_arx
reference:
  program: {kind: staircase, period_s: 2, levels: [1000, 2000]}
output:
  min: 0
  max: 10
)";

// A valid robust CMRAC-2; tests replace one line of it.
const std::string kCmrac = R"(controller:
  type: cmrac
  order: 2
  form: robust
  reference_model: {order: 2, poles: [0.70, 0.99], b_m0: 0}
  scaling: {output_min: 0, output_max: 5000, input_min: 0, input_max: 10}
  start_at_certainty_equivalence: true
  identifier:
    kind: rls
    lambda: 0.95
    theta0: [1.699, -0.6996, 0.003194, -0.002584]
    p0:
      structured_prior: {equation_noise_sigma: 3.0e-4}
  robust:
    gamma: 0.4
    rho_max: 4
    bounds:
      lower: [0.05, -2, -50, -50]
      upper: [20, 2, 50, 50]
    adaptation_period_ticks: 20
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

using test::line_of;  // tests/support/profile_text.hpp

struct Expected {
  std::string key_path;
  std::string rule_part;
  std::string line_needle;  // the text on the line the error must point at
};

void expect_error(const std::string& controller, const Expected& x) {
  const std::string text = kBase + controller;
  try {
    parse_profile(text, kFile, {});
    ADD_FAILURE() << "no ConfigError for " << x.key_path;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), kFile);
    EXPECT_EQ(e.key_path(), x.key_path) << e.what();
    EXPECT_NE(e.rule().find(x.rule_part), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), line_of(text, x.line_needle)) << e.what();
  }
}

TEST(ControllerSection, ValidCmracParses) {
  const Profile p = parse_profile(kBase + kCmrac, kFile, {});
  EXPECT_EQ(p.controller.type, ControllerType::cmrac);
  EXPECT_EQ(p.controller.order, 2);
}

TEST(ControllerSection, WaterBrakeProfileIsTheTunedCmrac) {
  const Profile p = load_profile(std::string(CMRACD_PROFILES_DIR) + "/water_brake_sim.yaml", {});
  EXPECT_DOUBLE_EQ(p.period_s, 0.001);
  EXPECT_DOUBLE_EQ(p.prefilter.time_constant_s, 0.25);
  EXPECT_EQ(p.program.kind, control::ProgramKind::staircase);
  EXPECT_DOUBLE_EQ(p.program.period_s, 2.0);
  EXPECT_DOUBLE_EQ(p.output.u_min, 0.0);
  EXPECT_DOUBLE_EQ(p.output.u_max, 10.0);
  ASSERT_EQ(p.controller.type, ControllerType::cmrac);
  EXPECT_EQ(p.controller.order, 2);
  const auto* c = std::get_if<control::CmracSecondOrderConfig<false>>(&p.controller.law);
  ASSERT_NE(c, nullptr);
  const auto want = test::water_brake_cmrac_robust();
  EXPECT_EQ(c->form, control::AdaptationForm::robust);
  EXPECT_NEAR(c->reference_model.a_m1, want.reference_model.a_m1, 1e-12);
  EXPECT_NEAR(c->reference_model.a_m2, want.reference_model.a_m2, 1e-12);
  EXPECT_NEAR(c->reference_model.k_m, want.reference_model.k_m, 1e-12);
  EXPECT_DOUBLE_EQ(c->reference_model.b_m0, 0.0);
  EXPECT_EQ(c->plant.gain_sign, 1);
  EXPECT_DOUBLE_EQ(c->scaling.output.max, want.scaling.output.max);
  EXPECT_DOUBLE_EQ(c->scaling.input.max, want.scaling.input.max);
  EXPECT_EQ(c->identifier.kind, control::IdentifierKind::rls);
  EXPECT_EQ(c->identifier.rls.forgetting, ident::Forgetting::directional);
  EXPECT_DOUBLE_EQ(c->identifier.rls.lambda, 0.95);
  // theta0 and p0 are identified from data/water_brake_prbs.csv, not the tuned
  // configuration's true model (issue 10): tests/tools/profile_prior_test.cpp checks them.
  EXPECT_TRUE(c->start_at_certainty_equivalence);
  EXPECT_DOUBLE_EQ(c->robust.gamma, 0.4);
  EXPECT_DOUBLE_EQ(c->robust.rho_min, 0.05);
  EXPECT_DOUBLE_EQ(c->robust.rho_max, 4.0);
  EXPECT_EQ(c->robust.bounds.lower, want.robust.bounds.lower);
  EXPECT_EQ(c->robust.bounds.upper, want.robust.bounds.upper);
  EXPECT_EQ(c->robust.adaptation_period_ticks, 20);
  // Leakage is not in the profile: the law's default, e-modification towards the start.
  EXPECT_EQ(c->robust.leakage.kind, want.robust.leakage.kind);
  EXPECT_EQ(c->robust.leakage.kind, control::LeakageKind::e_modification);
  EXPECT_DOUBLE_EQ(c->robust.leakage.rate, want.robust.leakage.rate);
  EXPECT_TRUE(c->robust.leakage_towards_start);
  EXPECT_DOUBLE_EQ(c->gamma_indirect, 0.05);
  // The law builds: the certainty-equivalence start of the identified model lies
  // inside robust.bounds (the constructor checks it).
  const control::CmracSecondOrder<false> got(*c);
  EXPECT_TRUE(got.initial_theta().allFinite());
  EXPECT_NE(describe(p).find("type: cmrac"), std::string::npos);
}

TEST(ControllerSection, GainChangeProfileSchedulesTheDoubling) {
  const Profile p = load_profile(std::string(CMRACD_PROFILES_DIR) + "/water_brake_sim_gain_change.yaml", {});
  EXPECT_EQ(p.controller.type, ControllerType::cmrac);
  ASSERT_EQ(p.hal.sim.schedule.size(), 1u);
  EXPECT_DOUBLE_EQ(p.hal.sim.schedule[0].time_s, 30.0);
  EXPECT_EQ(p.hal.sim.schedule[0].parameter, hal::sim::ScheduledParameter::gain_scale);
  EXPECT_DOUBLE_EQ(p.hal.sim.schedule[0].value, 2.0);
  // The same through --set on the base profile.
  const Profile q = load_profile(std::string(CMRACD_PROFILES_DIR) + "/water_brake_sim.yaml",
                                 {"hal.sim.schedule=[{time_s: 30, parameter: gain_scale, value: 2}]"});
  ASSERT_EQ(q.hal.sim.schedule.size(), 1u);
  EXPECT_DOUBLE_EQ(q.hal.sim.schedule[0].value, 2.0);
}

TEST(ControllerSection, RobustMracParses) {
  const std::string mrac = replaced(replaced(replaced(kCmrac, "type: cmrac", "type: mrac"),
                                                      "  start_at_certainty_equivalence: true\n", ""),
                                             R"(  identifier:
    kind: rls
    lambda: 0.95
    theta0: [1.699, -0.6996, 0.003194, -0.002584]
    p0:
      structured_prior: {equation_noise_sigma: 3.0e-4}
)",
                                             "  rho0: 0.5\n  theta0: [1.9, 0.81, 4.3, -6]\n");
  const Profile p = parse_profile(kBase + mrac, kFile, {});
  const auto* c = std::get_if<control::MracSecondOrderConfig<false>>(&p.controller.law);
  ASSERT_NE(c, nullptr);
  EXPECT_DOUBLE_EQ(c->rho0, 0.5);
  EXPECT_DOUBLE_EQ(c->theta0(3), -6.0);
  // The law rejects rho0 outside [rho_min, rho_max]: reported at the controller section.
  expect_error(replaced(mrac, "rho0: 0.5", "rho0: 9"), {"controller", "rho0", "controller:"});
}

TEST(ControllerSection, FirstOrderNeedsAFirstOrderReferenceModel) {
  expect_error(replaced(kCmrac, "order: 2\n  form", "order: 1\n  form"),
               {"controller.reference_model", "needs reference_model.order: 1", "  reference_model:"});
}

// A valid robust MRAC-1 with an offset (the heater); tests replace one line of it.
const std::string kMrac1 = R"(controller:
  type: mrac
  order: 1
  offset: true
  form: robust
  reference_model: {order: 1, time_constant_s: 20}
  plant: {gain_sign: 1, gain_abs_max: 0.2}
  scaling: {output_min: 20, output_max: 50, input_min: 0, input_max: 5}
  theta0: [0, 0.1, 0]
  robust:
    gamma: 30
    adaptation_period_ticks: 10
    bounds:
      lower: [-5, 0.001, -50]
      upper: [5, 5, 50]
)";

TEST(ControllerSection, HeaterProfileIsTheFirstOrderCmrac) {
  const Profile p = load_profile(std::string(CMRACD_PROFILES_DIR) + "/air_heater_sim.yaml", {});
  ASSERT_EQ(p.controller.type, ControllerType::cmrac);
  EXPECT_EQ(p.controller.order, 1);
  const auto* c = std::get_if<control::CmracFirstOrderConfig<true>>(&p.controller.law);
  ASSERT_NE(c, nullptr);
  // The tests' heater CMRAC with the multi-tick error model of docs/control_first_order.md
  // §6.3 (D = 10), RLS with directional forgetting 0.999, and a model of the plant's own 30 s.
  auto want = test::heater_cmrac<true>(control::IdentifierKind::rls);
  want.law.reference_model = control::FirstOrderReferenceModel::from_time_constant(30.0, p.period_s);
  want.law.adaptation_period_ticks = 10;
  EXPECT_EQ(c->law.form, control::AdaptationForm::robust);
  EXPECT_NEAR(c->law.reference_model.a_m, want.law.reference_model.a_m, 1e-12);
  EXPECT_NEAR(c->law.reference_model.b_m, want.law.reference_model.b_m, 1e-12);
  EXPECT_EQ(c->law.plant.gain_sign, 1);
  EXPECT_DOUBLE_EQ(c->law.plant.gain_abs_min, want.law.plant.gain_abs_min);
  EXPECT_DOUBLE_EQ(c->law.plant.gain_abs_max, want.law.plant.gain_abs_max);
  EXPECT_DOUBLE_EQ(c->law.scaling.output.min, 20.0);
  EXPECT_DOUBLE_EQ(c->law.scaling.output.max, 50.0);
  EXPECT_DOUBLE_EQ(c->law.scaling.input.min, 0.0);
  EXPECT_DOUBLE_EQ(c->law.scaling.input.max, 5.0);
  EXPECT_EQ(c->law.theta0, want.law.theta0);
  EXPECT_DOUBLE_EQ(c->law.gamma, want.law.gamma);
  EXPECT_EQ(c->law.adaptation_period_ticks, 10u);
  EXPECT_EQ(c->law.bounds.lower, want.law.bounds.lower);
  EXPECT_EQ(c->law.bounds.upper, want.law.bounds.upper);
  EXPECT_EQ(c->law.leakage.kind, control::LeakageKind::none);
  EXPECT_EQ(c->law.saturation, control::SaturationHandling::freeze);
  EXPECT_EQ(c->identifier.kind, control::IdentifierKind::rls);
  EXPECT_EQ(c->identifier.rls.forgetting, ident::Forgetting::directional);
  EXPECT_DOUBLE_EQ(c->identifier.rls.lambda, 0.999);
  EXPECT_EQ(c->identifier.rls.theta0, want.identifier.rls.theta0);
  EXPECT_EQ(c->identifier.rls.p0, want.identifier.rls.p0);
  EXPECT_DOUBLE_EQ(c->gamma_indirect, want.gamma_indirect);
  EXPECT_EQ(c->indirect_warmup_updates, want.indirect_warmup_updates);
  EXPECT_FALSE(c->start_at_certainty_equivalence);
  EXPECT_NE(describe(p).find("offset: true"), std::string::npos);
}

TEST(ControllerSection, FirstOrderMracParsesWithAndWithoutOffset) {
  Profile p = parse_profile(kBase + kMrac1, kFile, {});
  EXPECT_EQ(p.controller.order, 1);
  EXPECT_NE(std::get_if<control::FirstOrderLawConfig<true>>(&p.controller.law), nullptr);
  std::string no_offset = replaced(kMrac1, "offset: true", "offset: false");
  no_offset = replaced(no_offset, "output_min: 20", "output_min: 0");
  no_offset = replaced(no_offset, "[-5, 0.001, -50]", "[-5, 0.001]");
  no_offset = replaced(no_offset, "[5, 5, 50]", "[5, 5]");
  no_offset = replaced(no_offset, "[0, 0.1, 0]", "[0, 0.1]");
  p = parse_profile(kBase + no_offset, kFile, {});
  const auto* c = std::get_if<control::FirstOrderLawConfig<false>>(&p.controller.law);
  ASSERT_NE(c, nullptr);
  EXPECT_DOUBLE_EQ(c->bounds.upper(control::kGain), 5.0);
}

TEST(ControllerSection, FirstOrderErrorsNameFileLineKeyAndRule) {
  // Read-time ranges, at the key's own line.
  expect_error(replaced(kMrac1, "adaptation_period_ticks: 10", "adaptation_period_ticks: 0"),
               {"controller.robust.adaptation_period_ticks", "", "adaptation_period_ticks: 0"});
  expect_error(replaced(kMrac1, "gain_abs_max: 0.2", "gain_abs_max: -0.2"),
               {"controller.plant.gain_abs_max", "", "  plant:"});
  // The vector length follows offset:.
  expect_error(replaced(kMrac1, "theta0: [0, 0.1, 0]", "theta0: [0, 0.1]"), {"controller.theta0", "", "theta0:"});
  // Without an offset the ranges must start at 0 (the law's rule, at the key).
  std::string no_offset = replaced(replaced(kMrac1, "offset: true", "offset: false"), "  theta0: [0, 0.1, 0]\n", "");
  no_offset = replaced(replaced(no_offset, "lower: [-5, 0.001, -50]", "lower: [-5, 0.001]"), "upper: [5, 5, 50]", "upper: [5, 5]");
  expect_error(no_offset, {"controller.scaling.output_min", "without an offset parameter", "  scaling:"});
  // k's known sign.
  expect_error(replaced(kMrac1, "[-5, 0.001, -50]", "[-5, -1, -50]"),
               {"controller.robust.bounds.lower", "must be > 0", "lower: [-5, -1, -50]"});
  // A rule the law checks (stability: gamma |b_p|max,pu = 90 * 0.2 * 5 / 30 = 3 >= 2), at the key it names.
  expect_error(replaced(kMrac1, "gamma: 30", "gamma: 90"), {"controller.robust.gamma", "stability condition", "gamma: 90"});
  // ... and a rule on a key the profile leaves to its default: at its section, saying so.
  // (default gamma 0.5: 0.5 * 30 * 5 / 30 = 2.5 >= 2).
  expect_error(replaced(replaced(kMrac1, "    gamma: 30\n", ""), "gain_abs_max: 0.2", "gain_abs_max: 30"),
               {"controller.robust.gamma", "robust.gamma is not given", "  robust:"});
  // Keys of CMRAC or of the other form are unknown keys.
  expect_error(replaced(kMrac1, "  offset: true\n", "  offset: true\n  gamma_indirect: 0.1\n"),
               {"controller.gamma_indirect", "unknown key", "gamma_indirect"});
  expect_error(replaced(kMrac1, "  offset: true\n", "  offset: true\n  identifier: {kind: rls}\n"),
               {"controller.identifier", "unknown key", "identifier"});
}

TEST(ControllerSection, FirstOrderCmracWithoutGainAbsMinNamesThatKey) {
  // The default identifier.theta0 starts at gain_abs_min; without it the
  // error must name plant.gain_abs_min, not the identifier's NaN theta0.
  const std::string cmrac1 = replaced(replaced(kMrac1, "type: mrac", "type: cmrac"), "  robust:\n",
                                      "  identifier: {kind: rls}\n  robust:\n");
  expect_error(cmrac1, {"controller.plant.gain_abs_min", "plant.gain_abs_min is required", "  plant:"});
}

TEST(ControllerSection, UnknownKeysAreRejected) {
  expect_error(replaced(kCmrac, "    gamma: 0.4\n", "    gamma: 0.4\n    gama: 1\n"),
               {"controller.robust.gama", "unknown key", "gama: 1"});
  expect_error(replaced(kCmrac, "  type: cmrac\n", "  type: cmrac\n  gamma_rho: 0.4\n"),
               {"controller.gamma_rho", "unknown key", "gamma_rho"});
  // Keys of the other form are unknown keys.
  expect_error(replaced(kCmrac, "form: robust", "form: seed"), {"controller.scaling", "unknown key", "  scaling:"});
}

TEST(ControllerSection, ValuesOutOfRangeAreRejected) {
  expect_error(replaced(kCmrac, "gamma: 0.4", "gamma: -0.4"), {"controller.robust.gamma", "must be", "gamma: -0.4"});
  expect_error(replaced(kCmrac, "lambda: 0.95", "lambda: 1.5"),
               {"controller.identifier.lambda", "must be in (0, 1]", "lambda: 1.5"});
  expect_error(replaced(kCmrac, "adaptation_period_ticks: 20", "adaptation_period_ticks: 0"),
               {"controller.robust.adaptation_period_ticks", "", "adaptation_period_ticks: 0"});
  expect_error(replaced(kCmrac, "poles: [0.70, 0.99]", "poles: [0.70, 1.2]"),
               {"controller.reference_model.poles", "(-1, 1)", "poles: [0.70, 1.2]"});
  expect_error(replaced(kCmrac, "  form: robust\n", "  form: robust\n  gamma_indirect: 2\n"),
               {"controller.gamma_indirect", "must be in (0, 2)", "gamma_indirect: 2"});
  expect_error(replaced(kCmrac, "  form: robust\n", "  form: robust\n  plant: {gain_sign: 0}\n"),
               {"controller.plant.gain_sign", "+1 or -1", "plant: {gain_sign: 0}"});
}

// One vocabulary for both orders (issue 11): the keys of the earlier, per-order
// vocabularies are refused at their line, and the message names the key that
// replaced them, so that an old profile never half-applies.
TEST(ControllerSection, KeysOfTheEarlierVocabularyAreRefusedNamingTheirReplacement) {
  expect_error(replaced(kCmrac, "  form: robust\n", "  form: robust\n  k_p_sign: 1\n"),
               {"controller.k_p_sign", "renamed: write plant.gain_sign", "k_p_sign: 1"});
  expect_error(replaced(kCmrac, "adaptation_period_ticks: 20", "adaptation_decimation: 20"),
               {"controller.robust.adaptation_decimation", "renamed: write robust.adaptation_period_ticks",
                "adaptation_decimation: 20"});
  expect_error(replaced(kCmrac, "adaptation_period_ticks: 20", "freeze_on_saturation: true"),
               {"controller.robust.freeze_on_saturation", "renamed: write robust.saturation",
                "freeze_on_saturation: true"});
}

TEST(ControllerSection, BothOrdersShareTheSignSaturationAndPeriodKeys) {
  const std::string two = replaced(replaced(kCmrac, "  form: robust\n", "  form: robust\n  plant: {gain_sign: 1}\n"),
                                   "adaptation_period_ticks: 20", "adaptation_period_ticks: 20\n    saturation: adapt");
  const Profile p2 = parse_profile(kBase + two, kFile, {});
  const auto& c2 = std::get<control::CmracSecondOrderConfig<false>>(p2.controller.law);
  EXPECT_EQ(c2.plant.gain_sign, 1);
  EXPECT_EQ(c2.robust.adaptation_period_ticks, 20);
  EXPECT_EQ(c2.robust.saturation, control::SaturationHandling::adapt);
  const std::string one = replaced(kMrac1, "adaptation_period_ticks: 10", "adaptation_period_ticks: 10\n    saturation: adapt");
  const Profile p1 = parse_profile(kBase + one, kFile, {});
  const auto& c1 = std::get<control::FirstOrderLawConfig<true>>(p1.controller.law);
  EXPECT_EQ(c1.plant.gain_sign, 1);
  EXPECT_EQ(c1.adaptation_period_ticks, 10u);
  EXPECT_EQ(c1.saturation, control::SaturationHandling::adapt);
  // What only one order has is refused in the other, saying why.
  expect_error(replaced(two, "saturation: adapt", "saturation: freeze_unless_sign_certain"),
               {"controller.robust.saturation", "freeze, adapt", "saturation: freeze_unless_sign_certain"});
  expect_error(replaced(kCmrac, "  form: robust\n", "  form: robust\n  plant: {gain_abs_max: 0.2}\n"),
               {"controller.plant.gain_abs_max", "robust.rho_min, robust.rho_max", "plant: {gain_abs_max: 0.2}"});
}

TEST(ControllerSection, CrossFieldRulesAreRejectedAtTheirKey) {
  expect_error(replaced(kCmrac, "rho_max: 4", "rho_max: 6"), {"controller.robust.gamma", "< 2", "gamma: 0.4"});
  expect_error(replaced(kCmrac, "lower: [0.05,", "lower: [-0.05,"),
               {"controller.robust.bounds.lower", "must be > 0", "lower: [-0.05"});
  expect_error(replaced(kCmrac, "output_max: 5000", "output_max: -1"),
               {"controller.scaling.output_max", "greater than output_min", "  scaling:"});
}

// `offset: true` selects the second-order laws with the offset parameter d
// (and the identifier's ARX constant c), which match a shifted per-unit
// range: 1000-5000 Nm parses, builds the law and prints a profile that loads
// back to the same law.
TEST(ControllerSection, SecondOrderOffsetLawsAreSelectableAndRoundTrip) {
  std::string text = replaced(kCmrac, "order: 2\n", "order: 2\n  offset: true\n");
  text = replaced(text, "output_min: 0, output_max: 5000", "output_min: 1000, output_max: 5000");
  text = replaced(text, "theta0: [1.699, -0.6996, 0.003194, -0.002584]", "theta0: [1.699, -0.6996, 0.003194, -0.002584, 0]");
  text = replaced(text, "lower: [0.05, -2, -50, -50]", "lower: [0.05, -2, -50, -50, -50]");
  text = replaced(text, "upper: [20, 2, 50, 50]", "upper: [20, 2, 50, 50, 50]");
  const Profile p = parse_profile(kBase + text, kFile, {});
  const auto* c = std::get_if<control::CmracSecondOrderConfig<true>>(&p.controller.law);
  ASSERT_NE(c, nullptr);
  EXPECT_DOUBLE_EQ(c->scaling.output.min, 1000.0);
  EXPECT_EQ(c->identifier.rls.theta0.size(), 5);
  const std::string printed = describe(p);
  EXPECT_NE(printed.find("  offset: true\n"), std::string::npos) << printed;
  const Profile q = parse_profile(printed, kFile, {});
  EXPECT_NE(std::get_if<control::CmracSecondOrderConfig<true>>(&q.controller.law), nullptr);
  EXPECT_EQ(describe(q), printed);
  // Without the offset the same range is refused (below), with a vector of the wrong length too.
  expect_error(replaced(text, "[1.699, -0.6996, 0.003194, -0.002584, 0]", "[1.699, -0.6996, 0.003194, -0.002584]"),
               {"controller.identifier.theta0", "5", "theta0: [1.699"});
}

// Second order: a shifted per-unit range has no offset parameter to match it
// (docs/control_second_order.md section 4); leakage defaults to e-modification
// towards the start and is written back without a prior, so that the printed
// profile runs identically; a given prior is kept.
TEST(ControllerSection, SecondOrderShiftedRangeIsRefusedAndLeakageDefaultsToTheStart) {
  expect_error(replaced(kCmrac, "output_min: 0, output_max: 5000", "output_min: 1000, output_max: 5000"),
               {"controller.scaling.output_min", "without an offset parameter", "  scaling:"});
  expect_error(replaced(kCmrac, "input_min: 0, input_max: 10", "input_min: 1, input_max: 10"),
               {"controller.scaling.input_min", "without an offset parameter", "  scaling:"});
  const Profile p = parse_profile(kBase + kCmrac, kFile, {});
  const auto* c = std::get_if<control::CmracSecondOrderConfig<false>>(&p.controller.law);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->robust.leakage.kind, control::LeakageKind::e_modification);
  EXPECT_TRUE(c->robust.leakage_towards_start);
  const std::string text = describe(p);
  EXPECT_NE(text.find("leakage: {kind: e_modification, rate: 0.01}"), std::string::npos) << text;
  const Profile q = parse_profile(
      kBase + replaced(kCmrac, "    gamma: 0.4\n",
                       "    gamma: 0.4\n    leakage: {kind: sigma, rate: 0.001, prior: [1, 0.8, 2, -2.8]}\n"),
      kFile, {});
  const auto* d = std::get_if<control::CmracSecondOrderConfig<false>>(&q.controller.law);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->robust.leakage.kind, control::LeakageKind::sigma);
  EXPECT_FALSE(d->robust.leakage_towards_start);
  EXPECT_DOUBLE_EQ(d->robust.leakage.prior(2), 2.0);
  EXPECT_NE(describe(q).find("prior: [1, 0.8, 2, -2.8]"), std::string::npos) << describe(q);
  const Profile off = parse_profile(
      kBase + replaced(kCmrac, "    gamma: 0.4\n", "    gamma: 0.4\n    leakage: {kind: none}\n"), kFile, {});
  EXPECT_EQ(std::get<control::CmracSecondOrderConfig<false>>(off.controller.law).robust.leakage.kind,
            control::LeakageKind::none);
}

TEST(ControllerSection, WrongTypesChoicesAndListsAreRejected) {
  expect_error(replaced(kCmrac, "kind: rls", "kind: kalman"), {"controller.identifier.kind", "rls", "kind: kalman"});
  expect_error(replaced(kCmrac, "form: robust", "form: fancy"), {"controller.form", "seed", "form: fancy"});
  expect_error(replaced(kCmrac, "lambda: 0.95", "lambda: fast"), {"controller.identifier.lambda", "", "lambda: fast"});
  expect_error(replaced(kCmrac, "upper: [20, 2, 50, 50]", "upper: [20, 2, 50]"),
               {"controller.robust.bounds.upper", "list of 4 numbers", "upper: [20, 2, 50]"});
  expect_error(replaced(kCmrac, "  scaling: {output_min: 0, output_max: 5000, input_min: 0, input_max: 10}\n", ""),
               {"controller.scaling", "required", "controller:"});
}

TEST(ControllerSection, IdentifierCovarianceRules) {
  expect_error(replaced(kCmrac, "structured_prior: {equation_noise_sigma: 3.0e-4}", "diagonal: [1, 1, 0, 1]"),
               {"controller.identifier.p0.diagonal", "> 0", "diagonal:"});
  // A nominal model with complex poles has no dominant pole for the structured prior.
  expect_error(replaced(kCmrac, "theta0: [1.699, -0.6996,", "theta0: [1.0, -0.9,"),
               {"controller.identifier.p0.structured_prior", "real poles", "structured_prior:"});
  expect_error(replaced(kCmrac, "kind: rls", "kind: riv\n    forgetting: directional"),
               {"controller.identifier.forgetting", "exponential", "forgetting: directional"});
}

// P0 given as a full matrix (what --check-config prints for a structured
// prior): 16 numbers, row-major, symmetric and positive definite.
TEST(ControllerSection, IdentifierMatrixCovarianceRules) {
  const std::string p0 = "structured_prior: {equation_noise_sigma: 3.0e-4}";
  // diag(1, 2, 3, 4) with P(0,1) = P(1,0) = 0.5: symmetric positive definite.
  const std::string spd = "matrix: [1, 0.5, 0, 0, 0.5, 2, 0, 0, 0, 0, 3, 0, 0, 0, 0, 4]";
  const Profile p = parse_profile(kBase + replaced(kCmrac, p0, spd), kFile, {});
  const auto* c = std::get_if<control::CmracSecondOrderConfig<false>>(&p.controller.law);
  ASSERT_NE(c, nullptr);
  EXPECT_DOUBLE_EQ(c->identifier.rls.p0(0, 1), 0.5);
  EXPECT_DOUBLE_EQ(c->identifier.rls.p0(1, 0), 0.5);
  EXPECT_DOUBLE_EQ(c->identifier.rls.p0(3, 3), 4.0);
  // P(0,1) = 0.5 but P(1,0) = 0: not a covariance.
  expect_error(replaced(kCmrac, p0, "matrix: [1, 0.5, 0, 0, 0, 2, 0, 0, 0, 0, 3, 0, 0, 0, 0, 4]"),
               {"controller.identifier.p0.matrix", "symmetric", "matrix:"});
  // [[1, 2], [2, 1]] in the top-left block has eigenvalues 3 and -1.
  expect_error(replaced(kCmrac, p0, "matrix: [1, 2, 0, 0, 2, 1, 0, 0, 0, 0, 3, 0, 0, 0, 0, 4]"),
               {"controller.identifier.p0.matrix", "positive definite", "matrix:"});
  expect_error(replaced(kCmrac, p0, "matrix: [1, 0, 0, 1]"),
               {"controller.identifier.p0.matrix", "16", "matrix:"});
  expect_error(replaced(kCmrac, p0, p0 + "\n      diagonal: [1, 1, 1, 1]"),
               {"controller.identifier.p0", "exactly one of diagonal, matrix or structured_prior", "p0:"});
}

// The first-order identifier reads the same keys as the second-order one; the
// structured prior, built from a second-order model, is refused with its reason.
TEST(ControllerSection, FirstOrderIdentifierSharesTheKeys) {
  const std::string file = std::string(CMRACD_PROFILES_DIR) + "/air_heater_sim.yaml";
  const Profile p = load_profile(file, {"controller.identifier.p0={matrix: [4, 1, 0, 1, 4, 0, 0, 0, 4]}"});
  const auto* c = std::get_if<control::CmracFirstOrderConfig<true>>(&p.controller.law);
  ASSERT_NE(c, nullptr);
  EXPECT_DOUBLE_EQ(c->identifier.rls.p0(0, 1), 1.0);
  EXPECT_DOUBLE_EQ(c->identifier.rls.p0(2, 2), 4.0);
  try {
    (void)load_profile(file, {"controller.identifier.p0={structured_prior: {equation_noise_sigma: 0.001}}"});
    ADD_FAILURE() << "a structured prior was accepted for the first-order identifier";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key_path(), "controller.identifier.p0.structured_prior") << e.what();
    EXPECT_NE(e.rule().find("only for the second-order identifier"), std::string::npos) << e.what();
  }
  try {
    (void)load_profile(file, {"controller.identifier.p0_diagonal=[1, 1, 1]"});
    ADD_FAILURE() << "the old p0_diagonal key was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key_path(), "controller.identifier.p0_diagonal") << e.what();
    EXPECT_NE(e.rule().find("unknown key"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cmracd::config

namespace cmracd::config {
namespace {

// identifier.change_detection (issue 10 item 5): on by default in the robust
// forms (off in the seed forms: their trials in docs/results.md are unchanged),
// its keys checked.
TEST(ControllerSection, ChangeDetectionIsOnInTheRobustFormOnlyByDefault) {
  const Profile robust = parse_profile(kBase + kCmrac, kFile, {});
  const auto& c = std::get<control::CmracSecondOrderConfig<false>>(robust.controller.law);
  EXPECT_TRUE(c.identifier.change.enabled);
  EXPECT_DOUBLE_EQ(c.identifier.change.threshold, 40.0);
  const Profile off = parse_profile(
      kBase + replaced(kCmrac, "    lambda: 0.95\n", "    lambda: 0.95\n    change_detection: {enabled: false}\n"), kFile, {});
  EXPECT_FALSE(std::get<control::CmracSecondOrderConfig<false>>(off.controller.law).identifier.change.enabled);
}

TEST(ControllerSection, ChangeDetectionKeysAreChecked) {
  const std::string with = replaced(kCmrac, "    lambda: 0.95\n", "    lambda: 0.95\n    change_detection: {inflation: 0.5}\n");
  expect_error(with, {"controller.identifier.change_detection.inflation", "(1,", "change_detection:"});
  const std::string crossed =
      replaced(kCmrac, "    lambda: 0.95\n", "    lambda: 0.95\n    change_detection: {short_updates: 50, long_updates: 100}\n");
  expect_error(crossed, {"controller", "long_updates must be >= 4 x short_updates", "controller:"});
}

}  // namespace
}  // namespace cmracd::config
