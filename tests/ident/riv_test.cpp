// RIV steps worked out by hand, the instrument sources, and validation.
#include "ident/riv.hpp"

#include <gtest/gtest.h>

#include "ident/instrument_builder.hpp"

namespace cmracd::ident {
namespace {

RivConfig<2> config() {
  RivConfig<2> c;
  c.forgetting = Forgetting::none;
  c.p0 = 10.0 * Matrix<2>::Identity();
  c.guard.trace_max = 1e6;
  return c;
}

TEST(Riv, StepMatchesHandComputation) {
  const Riv<2> riv(config());
  auto s = riv.initial_state();
  // phi = [1, 0], v = [2, 0], y = 2: d = 1 + phi^T P v = 21;
  // K = P v / d = [20/21, 0]; P11 = 10 - (20/21) 10 = 10/21; theta1 = 40/21.
  const auto r = riv.update(s, Vector<2>{1.0, 0.0}, Vector<2>{2.0, 0.0}, 2.0);
  EXPECT_EQ(r.status, UpdateStatus::applied);
  EXPECT_NEAR(s.theta(0), 40.0 / 21.0, 1e-14);
  EXPECT_NEAR(s.p(0, 0), 10.0 / 21.0, 1e-14);
  EXPECT_DOUBLE_EQ(s.p(1, 1), 10.0);
}

TEST(Riv, NonPositiveDenominatorIsSkipped) {
  const Riv<2> riv(config());
  auto s = riv.initial_state();
  // v anti-correlated with phi: d = 1 + 1 * 10 * (-1) = -9.
  EXPECT_EQ(riv.update(s, Vector<2>{1.0, 0.0}, Vector<2>{-1.0, 0.0}, 2.0).status, UpdateStatus::skipped_by_guard);
  EXPECT_EQ(s.theta, Vector<2>::Zero());
  EXPECT_EQ(s.counters.guard_skips, 1u);
}

TEST(Riv, BootstrapUpdatesAreLeastSquaresThenTheInstrumentsTakeOver) {
  auto c = config();
  c.bootstrap_ls_updates = 1;
  const Riv<2> riv(c);
  auto s = riv.initial_state();
  // Update 1 uses v = phi = [1, 0] although v = [-1, 0] is given (which plain
  // RIV skips, see above): d = 1 + 10 = 11, K = [10/11, 0], theta1 = 2 * 10/11,
  // P11 = 10 - (10/11) 10 = 10/11.
  EXPECT_EQ(riv.update(s, Vector<2>{1.0, 0.0}, Vector<2>{-1.0, 0.0}, 2.0).status, UpdateStatus::applied);
  EXPECT_NEAR(s.theta(0), 20.0 / 11.0, 1e-14);
  EXPECT_NEAR(s.p(0, 0), 10.0 / 11.0, 1e-14);
  // Update 2 is instrumental, v = [-1, 0]: d = 1 - 10/11 = 1/11, K = -(10/11) / (1/11) = -10,
  // eps = 2 - 20/11 = 2/11, theta1 = 20/11 - 10 * 2/11 = 0, P11 = 10/11 + 10 * 10/11 = 10.
  EXPECT_EQ(riv.update(s, Vector<2>{1.0, 0.0}, Vector<2>{-1.0, 0.0}, 2.0).status, UpdateStatus::applied);
  EXPECT_NEAR(s.theta(0), 0.0, 1e-13);
  EXPECT_NEAR(s.p(0, 0), 10.0, 1e-12);
}

TEST(Riv, RefusesDirectionalForgetting) {
  auto c = config();
  c.forgetting = Forgetting::directional;
  EXPECT_THROW(Riv<2>{c}, std::invalid_argument);
}

TEST(InstrumentBuilder, ExternalSignalsFillTheInstrumentVector) {
  InstrumentConfig c;
  c.source = InstrumentSource::external;
  const InstrumentBuilder<2, 2> b(c, 1);
  auto s = b.initial_state();
  b.push(s, 99.0, 99.0, Vector<4>::Zero(), 1.0, 10.0);
  b.push(s, 99.0, 99.0, Vector<4>::Zero(), 2.0, 20.0);
  // v = [zy(t-1), zy(t-2), zw(t-1), zw(t-2)]; y and u are not used.
  EXPECT_EQ(b.instrument(s), (Vector<4>{2.0, 1.0, 20.0, 10.0}));
}

TEST(InstrumentBuilder, FixedAuxiliaryFilterFollowsItsDifferenceEquation) {
  InstrumentConfig c;
  c.source = InstrumentSource::auxiliary_fixed;
  c.nr = 1;
  c.r = {0.0, 1.0};
  c.nq = 2;
  c.q = {-0.5, 0.0};
  const InstrumentBuilder<2, 2> b(c, 1);
  auto s = b.initial_state();
  // z(t) = u(t-1) + 0.5 z(t-1); impulse u(0) = 1: z = 0, 1, 0.5.
  const double u[] = {1.0, 0.0, 0.0};
  for (double uk : u) b.push(s, 0.0, uk, Vector<4>::Zero());
  EXPECT_EQ(b.instrument(s), (Vector<4>{0.5, 1.0, 0.0, 0.0}));
}

TEST(InstrumentBuilder, FixedAuxiliaryFilterNeedsOrderNa) {
  InstrumentConfig c;
  c.source = InstrumentSource::auxiliary_fixed;
  c.nr = 1;
  c.r = {0.0, 1.0};
  c.nq = 1;
  c.q = {-0.9};
  EXPECT_THROW((InstrumentBuilder<2, 2>(c, 1)), std::invalid_argument);
  c.nq = 2;
  c.q = {-2.0, 1.01};  // unstable Q
  EXPECT_THROW((InstrumentBuilder<2, 2>(c, 1)), std::invalid_argument);
}

TEST(InstrumentBuilder, EstimatedAuxiliaryModelOnlyWhenStable) {
  InstrumentConfig c;
  c.source = InstrumentSource::auxiliary_estimates;
  c.warmup_steps = 1;
  const InstrumentBuilder<1, 1> b(c, 1);
  auto s = b.initial_state();
  b.push(s, 5.0, 1.0, Vector<2>{0.5, 1.0});  // warm-up: z = y = 5
  EXPECT_EQ(b.instrument(s), (Vector<2>{5.0, 1.0}));
  b.push(s, 7.0, 1.0, Vector<2>{1.5, 1.0});  // a pole at 1.5 is refused: z = y = 7
  EXPECT_EQ(s.unstable_refreshes, 1u);
  EXPECT_EQ(b.instrument(s), (Vector<2>{7.0, 1.0}));
  b.push(s, 9.0, 1.0, Vector<2>{0.5, 2.0});  // stable: z = 0.5 z(t-1) + 2 u(t-1) = 5.5
  EXPECT_EQ(b.instrument(s), (Vector<2>{5.5, 1.0}));
}

}  // namespace
}  // namespace cmracd::ident
