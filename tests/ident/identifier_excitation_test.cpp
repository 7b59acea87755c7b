// A non-exciting (constant) input for 10^6 steps after convergence. The
// regressor then points in one fixed direction: directional forgetting
// (seed eq. 2.81-2.82) forgets only along it and keeps P bounded, while
// exponential forgetting divides all of P by lambda every step and winds it
// up (seed §6.2 names exactly this). The guard keeps the estimates finite.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include "ident/rls.hpp"
#include "ident/sl.hpp"
#include "tests/ident/online_runner.hpp"
#include "tests/ident/water_brake_fixture.hpp"

namespace cmracd::ident {
namespace {

constexpr std::size_t kExcitedSteps = 5000;
constexpr std::size_t kConstantSteps = 1000000;

// PRBS for kExcitedSteps, then u = 1 held for kConstantSteps.
test::PlantRun excited_then_constant() {
  test::PlantRunSpec spec;
  spec.steps = kExcitedSteps + kConstantSteps;
  auto run = test::simulate_water_brake(spec);
  // Re-simulate with the tail of u held constant: regenerate y directly.
  const auto th = test::water_brake_theta();
  for (std::size_t t = kExcitedSteps; t < run.u.size(); ++t) run.u[t] = 1.0;
  for (std::size_t t = 2; t < run.u.size(); ++t)
    run.y[t] = th(0) * run.y[t - 1] + th(1) * run.y[t - 2] + th(2) * run.u[t - 1] + th(3) * run.u[t - 2];
  return run;
}

struct Excursion {
  double max_trace_after_excitation = 0.0;
  double final_trace = 0.0;
  double excitation_ratio_excited = 0.0;   // at the end of the PRBS part
  double excitation_ratio_constant = 0.0;  // at the end of the constant part
  Vector<4> theta;
  IdentifierCounters counters;
};

Excursion run_rls(const RlsConfig<4>& config) {
  const Rls<4> rls(config);
  auto s = rls.initial_state();
  Excursion e;
  const auto run = excited_then_constant();
  test::run_online(rls, s, run.u, run.y, [&](std::size_t t, const auto& st) {
    if (t + 1 == kExcitedSteps) e.excitation_ratio_excited = st.excitation.ratio;
    if (t >= kExcitedSteps) e.max_trace_after_excitation = std::max(e.max_trace_after_excitation, st.p.trace());
  });
  e.final_trace = s.p.trace();
  e.excitation_ratio_constant = s.excitation.ratio;
  e.theta = s.theta;
  e.counters = s.counters;
  return e;
}

RlsConfig<4> config(Forgetting f, double trace_max) {
  RlsConfig<4> c;
  c.forgetting = f;
  c.lambda = 0.99;
  c.p0 = 1e6 * Matrix<4>::Identity();
  c.guard.trace_max = trace_max;
  return c;
}

TEST(IdentifierExcitation, DirectionalForgettingKeepsCovarianceBounded) {
  const auto e = run_rls(config(Forgetting::directional, 1e9));
  std::cout << "[ excitation ] directional: max trace(P) over 1e6 constant steps " << e.max_trace_after_excitation
            << ", guard skips " << e.counters.guard_skips << "\n";
  // Directional forgetting never increases P outside the regressor's
  // direction, and along it P settles at (1 - lambda) / (lambda |phi|^2):
  // trace(P) stays below trace(P0) = 4e6 throughout.
  EXPECT_LT(e.max_trace_after_excitation, 4e6);
  EXPECT_EQ(e.counters.guard_skips, 0u);
  EXPECT_LT(test::relative_error(e.theta, test::water_brake_theta()), 1e-6);

  // The excitation measure of the same run (one 10^6-step run serves both).
  std::cout << "[ excitation ] smallest eigenvalue of the regressor correlation matrix: PRBS "
            << e.excitation_ratio_excited << ", constant input " << e.excitation_ratio_constant << "\n";
  // A constant regressor gives a rank-one windowed covariance: ratio ~ 0.
  // Under PRBS the ratio is small too (3.2e-4): at 1 ms y(t-1) ~ y(t-2).
  EXPECT_GT(e.excitation_ratio_excited, 1e-6);
  EXPECT_LT(e.excitation_ratio_constant, 1e-9);
}

TEST(IdentifierExcitation, ExponentialForgettingWindsUpAndGuardKeepsEstimatesFinite) {
  // No trace bound: P grows as lambda^-t in the unexcited directions while it
  // shrinks along phi, until its condition number passes ~1e16 and the
  // Cholesky check refuses the numerically indefinite candidate (measured:
  // trace 4.4e10, against 0.09 under directional forgetting).
  const auto unbounded = run_rls(config(Forgetting::exponential, std::numeric_limits<double>::max()));
  std::cout << "[ excitation ] exponential, no trace bound: max trace(P) " << unbounded.max_trace_after_excitation
            << ", guard skips " << unbounded.counters.guard_skips << "\n";
  EXPECT_GT(unbounded.max_trace_after_excitation, 1e10);  // the wind-up, shown
  EXPECT_GT(unbounded.counters.guard_skips, 0u);
  EXPECT_TRUE(unbounded.theta.allFinite());

  // With the default bound the trace never passes 1e9 and updates that would
  // push it further are skipped and counted.
  const auto bounded = run_rls(config(Forgetting::exponential, 1e9));
  std::cout << "[ excitation ] exponential, trace_max 1e9: max trace(P) " << bounded.max_trace_after_excitation
            << ", guard skips " << bounded.counters.guard_skips << "\n";
  EXPECT_LE(bounded.max_trace_after_excitation, 1e9);
  EXPECT_GT(bounded.counters.guard_skips, 0u);
  EXPECT_TRUE(bounded.theta.allFinite());
  EXPECT_LT(test::relative_error(bounded.theta, test::water_brake_theta()), 1e-6);
}


}  // namespace
}  // namespace cmracd::ident

namespace cmracd::ident {
namespace {

TEST(ExcitationMonitor, OperatingPointIsNotExcitationAndOffsetEntryIsIgnored) {
  // phi = [w(t) + 100, w(t-1) + 100, 1] with w a +-1 white sequence: about
  // the window mean the first two entries are uncorrelated with unit
  // variance, so the correlation matrix is ~I (ratio ~ 1) once the constant
  // third entry is left out; with it, that entry never varies (ratio 0).
  ExcitationConfig with_offset;
  with_offset.constant_trailing_entries = 1;
  with_offset.eval_every = 1;
  ExcitationConfig plain = with_offset;
  plain.constant_trailing_entries = 0;
  ExcitationState<3> a, b;
  const auto w = test::lfsr_prbs(5000, 1, 12345);
  for (std::size_t t = 1; t < w.size(); ++t) {
    const Vector<3> phi{w[t] + 100.0, w[t - 1] + 100.0, 1.0};
    update_excitation(a, with_offset, phi);
    update_excitation(b, plain, phi);
  }
  EXPECT_GT(a.ratio, 0.7);
  EXPECT_EQ(b.ratio, 0.0);
}

TEST(ExcitationMonitor, DisabledMonitorTouchesNothing) {
  // The same white regressor that gives a ratio > 0.7 above: with enabled =
  // false no window is kept and no eigenvalue computed.
  ExcitationConfig off;
  off.enabled = false;
  off.eval_every = 1;
  ExcitationState<2> s;
  const auto w = test::lfsr_prbs(500, 1, 12345);
  for (std::size_t t = 1; t < w.size(); ++t) update_excitation(s, off, Vector<2>{w[t], w[t - 1]});
  EXPECT_FALSE(s.started);
  EXPECT_EQ(s.ratio, 0.0);
  EXPECT_EQ(s.since_eval, 0u);
  EXPECT_EQ(s.second_moment, (Matrix<2>::Zero()));
}

}  // namespace
}  // namespace cmracd::ident

namespace cmracd::ident {
namespace {

TEST(ExcitationMonitor, RelativeVarianceFloorDetectsVariationThatDiesOut) {
  // +-1 PRBS around 10 for 2000 updates, then constant 10. With a floor of
  // 1e-4 the ratio drops to 0 within ~window * ln(0.01 / 1e-4) = 920 updates
  // of the signal going flat; with 1e-12 it still reads as excited then.
  auto run = [](double floor) {
    ExcitationConfig c;
    c.eval_every = 1;
    c.min_relative_variance = floor;
    ExcitationState<2> s;
    const auto w = test::lfsr_prbs(2001, 1, 99);
    for (std::size_t t = 1; t < 2001; ++t) update_excitation(s, c, Vector<2>{10.0 + w[t], 10.0 + w[t - 1]});
    for (int t = 0; t < 1200; ++t) update_excitation(s, c, Vector<2>{10.0, 10.0});
    return s.ratio;
  };
  EXPECT_EQ(run(1e-4), 0.0);
  EXPECT_GT(run(1e-12), 0.5);
}

}  // namespace
}  // namespace cmracd::ident
