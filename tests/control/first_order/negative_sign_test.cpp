// A plant with b_p < 0 (sgn(b_p) = -1 configured) in closed loop, for MRAC-1 and
// CMRAC-1 in the seed and the robust form. The loop with -b_p, b_sign -1 and
// mirrored parameters is the loop with b_p mirrored through u -> -u: every
// signal but u is the same tick for tick and the parameters are negated. A
// sign handled wrongly anywhere (the gradient, k's side of zero, the
// projection of b^, the certainty-equivalence step) breaks the mirror; the
// mirrored run must also track (the literature plant, no limit).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "tests/control/first_order/first_order_configs.hpp"

namespace cmracd::test {
namespace {

struct Trace {
  std::vector<double> e_c, u;
  std::vector<control::FirstOrderParameters<false>> theta;
};

template <class Ctrl>
Trace run(const Ctrl& ctrl, FirstOrderPlantSim plant, std::uint64_t n) {
  auto s = ctrl.initial_state(0.0);
  LoopSignals sig;
  sig.reference = [](std::uint64_t t) { return square(t, 200, -1.0, 1.0); };
  Trace tr;
  run_loop(ctrl, s, plant, unlimited_chain(), sig, n, [&](const LoopSample& x, const auto& st) {
    tr.e_c.push_back(st.telemetry.e_c);
    tr.u.push_back(x.u_cmd);
    tr.theta.push_back(ctrl.parameters(st));
  });
  return tr;
}

control::FirstOrderLawConfig<false> mirrored(control::FirstOrderLawConfig<false> c) {
  c.plant.b_sign = -c.plant.b_sign;
  c.theta0 = -c.theta0;
  const auto lower = c.bounds.lower;
  c.bounds.lower = -c.bounds.upper;
  c.bounds.upper = -lower;
  c.leakage.prior = -c.leakage.prior;
  return c;
}

control::CmracFirstOrder<false>::Config mirrored(control::CmracFirstOrder<false>::Config c) {
  c.law = mirrored(c.law);
  c.identifier.rls.theta0(1) = -c.identifier.rls.theta0(1);
  c.identifier.riv.theta0(1) = -c.identifier.riv.theta0(1);
  c.identifier.sl.theta0(1) = -c.identifier.sl.theta0(1);
  return c;  // P0 = p I is unchanged by the mirror of one coordinate
}

// exact = false for RIV with external instruments: r does not flip with u, so
// its prior term weighs the mirrored estimate differently (a small difference).
template <class Ctrl>
void expect_mirror(const typename Ctrl::Config& positive, const std::string& name, bool exact = true) {
  constexpr std::uint64_t n = 8000;  // 800 s, 40 reference periods
  const FirstOrderPlantSim plant = literature_plant();
  FirstOrderPlantSim negative = plant;
  negative.b_p = -plant.b_p;
  const Trace p = run(Ctrl(positive), plant, n);
  const Trace m = run(Ctrl(mirrored(positive)), negative, n);
  double max_diff = 0.0;
  for (std::uint64_t t = 0; t < n; ++t) {
    max_diff = std::fmax(max_diff, std::fabs(p.e_c[t] - m.e_c[t]));
    max_diff = std::fmax(max_diff, std::fabs(p.u[t] + m.u[t]));
    max_diff = std::fmax(max_diff, (p.theta[t] + m.theta[t]).cwiseAbs().maxCoeff());
  }
  const double rms_last = rms(m.e_c, n - 2000, n);
  std::printf("[first-order] b_p < 0, %s: max mirror difference %.2e, RMS e_c last 200 s %.2e\n", name.c_str(),
              max_diff, rms_last);
  if (exact) {
    EXPECT_LT(max_diff, 1e-9) << name;  // rounding only: the sign flips are exact in floating point
  }
  EXPECT_LT(rms_last, 0.05) << name;  // tracks a +-1 square: e_c a few % of the step at most
  EXPECT_LT(m.theta.back()(control::kGain), 0.0) << name;  // k on its known side, sgn(k*) = -1
}

TEST(FirstOrderNegativePlantSign, RobustMracAndCmrac) {
  expect_mirror<control::MracFirstOrder<false>>(literature_law(), "MRAC robust");
  for (const IdentifierKind k : {IdentifierKind::rls, IdentifierKind::riv, IdentifierKind::sl})
    expect_mirror<control::CmracFirstOrder<false>>(
        literature_cmrac(k), std::string("CMRAC robust ") + control::to_string(k), k != IdentifierKind::riv);
}

TEST(FirstOrderNegativePlantSign, SeedMracAndCmrac) {
  control::FirstOrderLawConfig<false> law = literature_law();
  law.form = AdaptationForm::seed;
  law.gamma = 0.5;  // raw gain of (2.4) on signals of order 1
  expect_mirror<control::MracFirstOrder<false>>(law, "MRAC seed");
  control::CmracFirstOrder<false>::Config c = literature_cmrac(IdentifierKind::rls);
  c.law = law;
  c.identifier.rls.forgetting = ident::Forgetting::exponential;
  c.identifier.rls.lambda = 0.99;  // seed Table 4.17
  expect_mirror<control::CmracFirstOrder<false>>(c, "CMRAC seed RLS");
}

}  // namespace
}  // namespace cmracd::test
