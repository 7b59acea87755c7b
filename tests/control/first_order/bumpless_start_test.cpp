// Bumpless start of the first-order laws (issue 10): the reference model
// starts at the measured output, so the first ticks see no control error and
// nothing is adapted on the first tick. What the first order cannot do: make
// the first command equal the applied one. u(0) = theta0^T varpi(0) has no
// filter or integrator state to seat; only a parameter (d) could absorb the
// difference (docs/control_first_order.md §1).
#include <gtest/gtest.h>

#include <cmath>

#include "tests/control/first_order/first_order_configs.hpp"

namespace cmracd::test {
namespace {

template <class Ctrl>
void expect_bumpless(const Ctrl& ctrl, typename Ctrl::State s, double y0, const control::FirstOrderReferenceModel& m) {
  const auto p0 = ctrl.parameters(s);
  control::ControlInput in;
  in.y = y0;
  in.r = 35.0;  // a set-point away from y0: y_m moves only from the next tick on
  in.u_applied_prev = 1.0;
  const double u0 = ctrl.step(s, in);
  EXPECT_EQ(s.telemetry.e_c, 0.0);
  EXPECT_EQ(s.telemetry.ym, y0);
  EXPECT_EQ(ctrl.parameters(s), p0);  // no adaptation on the first tick
  // The first command is theta0^T [y0, r, 1], whatever was applied before.
  EXPECT_NEAR(u0, p0(0) * y0 + p0(1) * 35.0 + p0(2), 1e-12);
  // The second tick: y_m(1) = -a_m y0 + b_m r(0); with y unchanged e_c is the model's step only.
  in.u_applied_prev = u0;
  ctrl.step(s, in);
  EXPECT_NEAR(s.telemetry.ym, -m.a_m * y0 + m.b_m * 35.0, 1e-12);
}

TEST(FirstOrderBumplessStart, ReferenceModelStartsAtTheMeasuredOutput) {
  const double y0 = 27.3;
  const control::MracFirstOrder<true> mrac(heater_law<true>());
  expect_bumpless(mrac, mrac.initial_state(y0), y0, mrac.config().reference_model);
  const control::MracFirstOrder<true> seed(heater_law<true>(AdaptationForm::seed));
  expect_bumpless(seed, seed.initial_state(y0), y0, seed.config().reference_model);
  for (const IdentifierKind k : {IdentifierKind::rls, IdentifierKind::riv, IdentifierKind::sl}) {
    const control::CmracFirstOrder<true> cmrac(heater_cmrac<true>(k));
    expect_bumpless(cmrac, cmrac.initial_state(y0, 1.0), y0, cmrac.config().law.reference_model);
  }
}

}  // namespace
}  // namespace cmracd::test
