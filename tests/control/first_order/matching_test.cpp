// Model matching (theta*), the closed-loop estimation errors and the
// per-unit coordinates, then the closed loop with the parameters held at
// theta*: y must follow y_m exactly (to 1e-9), with and without the offset.
#include <gtest/gtest.h>

#include <cmath>

#include "control/first_order/detail/units.hpp"
#include "tests/control/first_order/first_order_configs.hpp"

namespace cmracd::test {
namespace {

using control::FirstOrderParameters;

TEST(FirstOrderMatching, LiteraturePlantByHand) {
  // a_p = -e^-0.1 = -0.904837, b_p = 0.5 (1 - e^-0.1) = 0.0475813,
  // a_m = -e^-0.2 = -0.818731, b_m = 1 - e^-0.2 = 0.181269:
  // theta* = (a_p - a_m) / b_p = -0.0861067 / 0.0475813 = -1.809675,
  // k*     = b_m / b_p          =  0.181269  / 0.0475813 =  3.809675.
  const auto star = control::matching_parameters<false>(literature_plant().truth(), literature_reference_model());
  EXPECT_NEAR(star(0), -1.8096748, 1e-6);
  EXPECT_NEAR(star(1), 3.8096748, 1e-6);
}

TEST(FirstOrderMatching, HeaterByHand) {
  // a = e^(-0.25/30) = 0.991701, b_p = 6 (1 - a) = 0.0497922, c = 20 (1 - a);
  // tau_m = 20 s: a_m = -e^-0.0125 = -0.987578, b_m = 0.0124222.
  // theta* = (-0.991701 + 0.987578) / 0.0497922 = -0.0828139,
  // k* = 0.0124222 / 0.0497922 = 0.249481, d* = -c / b_p = -20 / 6 = -3.333333.
  const auto m = control::FirstOrderReferenceModel::from_time_constant(20.0, 0.25);
  const auto star = control::matching_parameters<true>(heater().truth(), m);
  EXPECT_NEAR(star(0), -0.08281394, 1e-7);
  EXPECT_NEAR(star(1), 0.24948061, 1e-7);
  EXPECT_NEAR(star(2), -10.0 / 3.0, 1e-12);
}

TEST(FirstOrderMatching, ClosedLoopErrorsVanishAtTheTruthAndMeasureTheMismatch) {
  const auto plant = heater();
  const auto m = control::FirstOrderReferenceModel::from_time_constant(20.0, 0.25);
  const auto star = control::matching_parameters<true>(plant.truth(), m);
  const FirstOrderParameters<true> arx{-plant.a_p, plant.b_p, plant.c};
  EXPECT_LT(control::closed_loop_errors<true>(arx, star, m).cwiseAbs().maxCoeff(), 1e-15);
  // Off theta* by dk = 0.1: e_k = b_p dk = 0.00497922 (2.21 with n_b = 0:
  // e_k = b_p phi_k), e_theta and e_d unchanged at 0.
  FirstOrderParameters<true> off = star;
  off(1) += 0.1;
  const auto e = control::closed_loop_errors<true>(arx, off, m);
  EXPECT_NEAR(e(1), 0.1 * plant.b_p, 1e-15);
  EXPECT_NEAR(e(0), 0.0, 1e-15);
  // A wrong estimate n_b = +0.01 at theta*: e_theta = theta* n_b, e_k = k* n_b,
  // e_d = d* n_b (2.20-2.21 with phi = 0).
  FirstOrderParameters<true> wrong = arx;
  wrong(1) += 0.01;
  const auto e2 = control::closed_loop_errors<true>(wrong, star, m);
  EXPECT_NEAR(e2(0), star(0) * 0.01, 1e-15);
  EXPECT_NEAR(e2(1), star(1) * 0.01, 1e-15);
  EXPECT_NEAR(e2(2), star(2) * 0.01, 1e-14);
  // Certainty equivalence of the true ARX vector is theta*.
  EXPECT_LT((control::certainty_equivalence<true>(arx, m) - star).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(FirstOrderUnits, ParameterAndEstimateMapsAreInverseAndConsistent) {
  control::SignalScaling sc;
  sc.output = {20.0, 50.0};
  sc.input = {0.0, 5.0};
  const control::FirstOrderUnits<true> u(sc);
  const FirstOrderParameters<true> p{-0.3, 0.7, 1.9};
  EXPECT_LT((u.parameters_to_engineering(u.parameters_to_law(p)) - p).cwiseAbs().maxCoeff(), 1e-14);
  const FirstOrderParameters<true> arx{0.99, 0.05, 0.17};
  EXPECT_LT((u.arx_to_engineering(u.arx_to_law(arx)) - arx).cwiseAbs().maxCoeff(), 1e-14);
  // The per-unit plant's matching solution must be the per-unit image of
  // theta*: both describe the same controller.
  const auto m = control::FirstOrderReferenceModel::from_time_constant(20.0, 0.25);
  const auto plant = heater();
  const FirstOrderParameters<true> arx_true{-plant.a_p, plant.b_p, plant.c};
  const auto star_eng = control::matching_parameters<true>(plant.truth(), m);
  const auto star_law = control::certainty_equivalence<true>(u.arx_to_law(arx_true), m, u.model_offset(m));
  EXPECT_LT((u.parameters_to_law(star_eng) - star_law).cwiseAbs().maxCoeff(), 1e-12);
  // And the law computes the same command: U = theta'^T [Y, R, 1] maps to
  // u = theta^T [y, r, 1]. At y = 33, r = 38: u = -0.3*33 + 0.7*38 + 1.9 = 18.6.
  const double u_law = u.parameters_to_law(p).dot(u.regressor(33.0, 38.0));
  EXPECT_NEAR(u.input_to_engineering(u_law), 18.6, 1e-12);
}

// Max |y - y_m| over n ticks of a square reference with the adaptation held.
template <class Ctrl>
double matched_tracking_error(const Ctrl& ctrl, typename Ctrl::State s, FirstOrderPlantSim plant, double lo,
                              double hi, std::uint64_t period, std::uint64_t n) {
  LoopSignals sig;
  sig.reference = [&](std::uint64_t t) { return square(t, period, lo, hi); };
  sig.adaptation_enabled = [](std::uint64_t) { return false; };
  double worst = 0.0;
  run_loop(ctrl, s, plant, unlimited_chain(), sig, n,
           [&](const LoopSample&, const auto& st) { worst = std::fmax(worst, std::fabs(st.telemetry.e_c)); });
  return worst;
}

// With theta = theta*, y(t+1) - y_m(t+1) = -a_m (y(t) - y_m(t)) exactly, and
// y_m(0) = y(0): the error stays at rounding level for every form.
TEST(FirstOrderMatching, HeaterWithOffsetFollowsTheModelExactly) {
  const auto plant = heater();
  for (const auto form : {AdaptationForm::seed, AdaptationForm::robust}) {
    auto law = heater_law<true>(form);
    law.theta0 = control::matching_parameters<true>(plant.truth(), law.reference_model);
    const control::MracFirstOrder<true> mrac(law);
    EXPECT_LT(matched_tracking_error(mrac, mrac.initial_state(plant.y), plant, 30.0, 40.0, 800, 8000), 1e-9)
        << to_string(form);
    for (const auto kind : {IdentifierKind::rls, IdentifierKind::riv, IdentifierKind::sl}) {
      auto cfg = heater_cmrac<true>(kind, form);
      cfg.law = law;
      const control::CmracFirstOrder<true> cmrac(cfg);
      EXPECT_LT(matched_tracking_error(cmrac, cmrac.initial_state(plant.y), plant, 30.0, 40.0, 800, 8000), 1e-9)
          << to_string(form) << " " << to_string(kind);
    }
  }
}

TEST(FirstOrderMatching, LiteraturePlantWithoutOffsetFollowsTheModelExactly) {
  const auto plant = literature_plant();
  for (const auto form : {AdaptationForm::seed, AdaptationForm::robust}) {
    auto law = literature_law();
    law.form = form;
    law.theta0 = control::matching_parameters<false>(plant.truth(), law.reference_model);
    const control::MracFirstOrder<false> mrac(law);
    EXPECT_LT(matched_tracking_error(mrac, mrac.initial_state(0.0), plant, -1.0, 1.0, 200, 4000), 1e-9);
    auto cfg = literature_cmrac(IdentifierKind::rls);
    cfg.law = law;
    const control::CmracFirstOrder<false> cmrac(cfg);
    EXPECT_LT(matched_tracking_error(cmrac, cmrac.initial_state(0.0), plant, -1.0, 1.0, 200, 4000), 1e-9);
  }
}

// Started at theta* with adaptation on, the robust law's eps is b_p phi^T
// varpi = 0 every tick (the time alignment is exact), so nothing moves; the
// same holds for the multi-tick error model e(t) - p^D e(t-D) = b_p phi^T z.
TEST(FirstOrderMatching, RobustLawAtThetaStarStaysThere) {
  const auto plant0 = heater();
  for (const std::uint32_t d : {1u, 10u, 37u}) {
    auto law = heater_law<true>();
    const auto star = control::matching_parameters<true>(plant0.truth(), law.reference_model);
    law.theta0 = star;
    law.adaptation_period_ticks = d;
    const control::MracFirstOrder<true> mrac(law);
    auto s = mrac.initial_state(plant0.y);
    auto plant = plant0;
    LoopSignals sig;
    sig.reference = [](std::uint64_t t) { return square(t, 800, 30.0, 40.0); };
    double max_eps = 0.0;
    run_loop(mrac, s, plant, heater_output_chain(), sig, 8000, [&](const LoopSample&, const auto& st) {
      max_eps = std::fmax(max_eps, std::fabs(st.telemetry.adaptation_error));
    });
    EXPECT_LT(relative_parameter_error(mrac.parameters(s), star), 1e-9) << "D = " << d;
    EXPECT_LT(max_eps, 1e-12) << "D = " << d;
  }
}

}  // namespace
}  // namespace cmracd::test
