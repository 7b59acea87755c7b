// Closed-loop convergence of MRAC and CMRAC-RLS / -RIV / -SL (robust form)
// on the literature plant and the heater, on a square reference (which is
// sufficiently rich: its harmonics excite [y, r (, 1)] in every direction).
// Measured: RMS tracking error after warm-up, |e_c| over the last period,
// the tick after which every controller parameter stays within 1 % of
// theta*, and the final parameter error. The numbers are printed (and
// recorded as test properties) for docs/control_first_order.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "tests/control/first_order/first_order_configs.hpp"

namespace cmracd::test {
namespace {

struct Convergence {
  std::uint64_t settle_1pct = 0;  // ticks until the parameter error stays <= 1 %
  double final_error = 0.0;       // max_i |p_i - p*_i| / |p*_i| at the end
  double rms_after_warmup = 0.0;  // RMS of e_c from the warm-up to the end
  double max_ec_last_period = 0.0;
  std::uint64_t limited = 0;      // ticks the output chain limited the command
};

struct Scenario {
  FirstOrderPlantSim plant;
  control::OutputChainConfig chain;
  double lo, hi;
  std::uint64_t period, n, warmup;
};

template <class Ctrl>
Convergence run_square(const Ctrl& ctrl, typename Ctrl::State s, const Scenario& sc,
                       const control::FirstOrderReferenceModel& m) {
  constexpr bool kOffset = Ctrl::Params::RowsAtCompileTime == 3;
  const auto star = control::matching_parameters<kOffset>(sc.plant.truth(), m);
  auto plant = sc.plant;
  LoopSignals sig;
  sig.reference = [&](std::uint64_t t) { return square(t, sc.period, sc.lo, sc.hi); };
  std::vector<double> err, ec;
  Convergence c;
  run_loop(ctrl, s, plant, sc.chain, sig, sc.n, [&](const LoopSample& x, const auto& st) {
    err.push_back(relative_parameter_error(ctrl.parameters(st), star));
    ec.push_back(st.telemetry.e_c);
    c.limited += x.limited ? 1 : 0;
  });
  c.settle_1pct = settle_step(err, 0.01);
  c.final_error = err.back();
  c.rms_after_warmup = rms(ec, sc.warmup, sc.n);
  for (std::size_t t = sc.n - sc.period; t < sc.n; ++t)
    c.max_ec_last_period = std::fmax(c.max_ec_last_period, std::fabs(ec[t]));
  return c;
}

void report(const std::string& plant, const std::string& name, const Convergence& c, std::uint64_t mrac_settle) {
  std::printf("[first-order] %-10s %-10s settle(1%%) = %7llu ticks (%.1fx MRAC), final error = %.2e, "
              "RMS e_c after warm-up = %.3e, max|e_c| last period = %.1e, limited ticks = %llu\n",
              plant.c_str(), name.c_str(), static_cast<unsigned long long>(c.settle_1pct),
              static_cast<double>(mrac_settle) / static_cast<double>(c.settle_1pct), c.final_error, c.rms_after_warmup,
              c.max_ec_last_period, static_cast<unsigned long long>(c.limited));
  ::testing::Test::RecordProperty(plant + "_" + name + "_settle_1pct", std::to_string(c.settle_1pct));
  ::testing::Test::RecordProperty(plant + "_" + name + "_rms_ec", std::to_string(c.rms_after_warmup));
}

// Both must converge: parameters within 1 % before the end and staying there,
// e_c at rounding level over the last period.
void expect_converged(const Convergence& c, const Scenario& sc, double ec_tol) {
  EXPECT_LT(c.settle_1pct, sc.n);
  EXPECT_LT(c.final_error, 1e-3);
  EXPECT_LT(c.max_ec_last_period, ec_tol);
}

TEST(FirstOrderConvergence, LiteraturePlant) {
  // Åström & Wittenmark's first-order MRAS example sampled at 0.1 s, r = +-1 with a 20 s period,
  // warm-up 10 periods; no actuator limit.
  const Scenario sc{literature_plant(), unlimited_chain(), -1.0, 1.0, 200, 20000, 2000};
  const control::MracFirstOrder<false> mrac(literature_law());
  const Convergence base = run_square(mrac, mrac.initial_state(0.0), sc, literature_law().reference_model);
  report("literature", "MRAC", base, base.settle_1pct);
  expect_converged(base, sc, 1e-6);
  // RMS after warm-up: the step response of W_m is what y should do, so e_c
  // is the adaptation transient only; 5 % of the +-1 amplitude is generous.
  EXPECT_LT(base.rms_after_warmup, 0.05);
  for (const auto kind : {IdentifierKind::rls, IdentifierKind::riv, IdentifierKind::sl}) {
    const control::CmracFirstOrder<false> cmrac(literature_cmrac(kind));
    const Convergence c = run_square(cmrac, cmrac.initial_state(0.0), sc, literature_law().reference_model);
    report("literature", std::string("CMRAC-") + control::to_string(kind), c, base.settle_1pct);
    expect_converged(c, sc, 1e-6);
    EXPECT_LT(c.rms_after_warmup, 0.05);
    // RLS and RIV identify [-a_p, b_p] within a few steps of r, so CMRAC must
    // be faster than MRAC; SL's gradient is slower than MRAC here (measured,
    // see docs) and is only required to converge.
    if (kind != IdentifierKind::sl) {
      EXPECT_LT(2 * c.settle_1pct, base.settle_1pct) << control::to_string(kind);
    }
  }
}

TEST(FirstOrderConvergence, Heater) {
  // 30 <-> 40 degC square with a 200 s period, 0-5 V actuator through
  // control::condition, from ambient (20 degC) and a cold start
  // theta0 = [0, 0.1, 0]; warm-up 10 periods (33 min); 200 000 ticks = 13.9 h.
  const Scenario sc{heater(), heater_output_chain(), 30.0, 40.0, 800, 200000, 8000};
  const auto law = heater_law<true>();
  const control::MracFirstOrder<true> mrac(law);
  const Convergence base = run_square(mrac, mrac.initial_state(20.0), sc, law.reference_model);
  report("heater", "MRAC", base, base.settle_1pct);
  expect_converged(base, sc, 1e-3);
  EXPECT_LT(base.rms_after_warmup, 0.5);  // 5 % of the 10 degC step
  // RLS and RIV are run for 40 000 ticks (2.8 h) only: they settle within
  // ~600 and the sanitizer build of CI pays ~100 us per CMRAC tick.
  Scenario short_sc = sc;
  short_sc.n = 40000;
  for (const auto kind : {IdentifierKind::rls, IdentifierKind::riv, IdentifierKind::sl}) {
    const control::CmracFirstOrder<true> cmrac(heater_cmrac<true>(kind));
    const Scenario& run_sc = kind == IdentifierKind::sl ? sc : short_sc;
    const Convergence c = run_square(cmrac, cmrac.initial_state(20.0), run_sc, law.reference_model);
    report("heater", std::string("CMRAC-") + control::to_string(kind), c, base.settle_1pct);
    expect_converged(c, run_sc, 1e-3);
    EXPECT_LT(c.rms_after_warmup, 0.5);
    if (kind != IdentifierKind::sl) {
      EXPECT_LT(10 * c.settle_1pct, base.settle_1pct) << control::to_string(kind);
    }
  }
}

TEST(FirstOrderConvergence, HeaterWithTheMultiTickErrorModel) {
  // adaptation_period_ticks = 10, the setting noise_test.cpp needs: noise-free it
  // must still converge, and CMRAC-RLS must keep its lead over MRAC.
  const Scenario sc{heater(), heater_output_chain(), 30.0, 40.0, 800, 200000, 8000};
  auto law = heater_law<true>();
  law.adaptation_period_ticks = 10;
  const control::MracFirstOrder<true> mrac(law);
  const Convergence base = run_square(mrac, mrac.initial_state(20.0), sc, law.reference_model);
  report("heater-D10", "MRAC", base, base.settle_1pct);
  expect_converged(base, sc, 1e-3);
  auto cfg = heater_cmrac<true>(IdentifierKind::rls);
  cfg.law = law;
  const control::CmracFirstOrder<true> cmrac(cfg);
  Scenario short_sc = sc;
  short_sc.n = 40000;
  const Convergence c = run_square(cmrac, cmrac.initial_state(20.0), short_sc, law.reference_model);
  report("heater-D10", "CMRAC-rls", c, base.settle_1pct);
  expect_converged(c, short_sc, 1e-3);
  EXPECT_LT(10 * c.settle_1pct, base.settle_1pct);
}

}  // namespace
}  // namespace cmracd::test
