// The robust CMRAC-1 runs its identifier per unit. With P0 mapped as
// S_y^2 J P0 J^T (first_order_units.hpp) and RIV's instruments mapped like the
// regressor entries they stand in for, the per-unit RLS and RIV are the
// engineering estimators in other coordinates: fed the same data they give the
// same estimates, mapped back. The map J P0 J^T (the covariance of the affine
// map alone) is shown to differ, so the test can tell them apart.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "control/cmrac_first_order.hpp"
#include "tests/control/first_order/first_order_configs.hpp"

namespace cmracd::test {
namespace {

using Cmrac = control::CmracFirstOrder<true>;
using Identifier = Cmrac::Identifier;
using Params = Cmrac::Params;

struct Comparison {
  double max_rel_diff = 0.0;  // max over ticks and elements, relative to max(1, |x|)
  Params engineering = Params::Zero();
  Params law_mapped = Params::Zero();
};

// 400 ticks of the heater (engineering ARX [0.991701, 0.049793, 0.165976]) driven
// by random 0-5 V levels, 0.05 degC noise; the instruments y_m, r of a 20 s model.
Comparison compare(IdentifierKind kind, bool scaled_p0, std::uint64_t bootstrap) {
  Cmrac::Config c = heater_cmrac<true>(kind);
  c.identifier.rls.forgetting = ident::Forgetting::directional;
  c.identifier.rls.lambda = 0.999;
  // A prior that matters over 400 ticks (not the weak 1e6 I), with correlations.
  ident::Matrix<3> p0;
  p0 << 1e-3, 0.0, 2e-3, 0.0, 1e-4, 0.0, 2e-3, 0.0, 1.0;
  c.identifier.rls.p0 = p0;
  c.identifier.riv.p0 = p0;
  c.identifier.riv.lambda = 0.999;
  c.identifier.riv.bootstrap_ls_updates = bootstrap;
  const control::FirstOrderUnits<true> units(c.law.scaling);
  Identifier::Config law_cfg = Cmrac::identifier_in_law_units(c, units);
  if (!scaled_p0) {  // the map before the fix: J P0 J^T
    const auto j = units.arx_jacobian();
    law_cfg.rls.p0 = j * p0 * j.transpose();
    law_cfg.riv.p0 = 0.5 * (law_cfg.rls.p0 + law_cfg.rls.p0.transpose());
  }
  const Identifier eng(c.identifier);
  const Identifier law(law_cfg);
  auto se = eng.initial_state(20.0, 0.0);
  auto sl = law.initial_state(units.output(20.0), units.input(0.0));

  std::mt19937 rng(7);
  std::uniform_real_distribution<double> level(0.0, 5.0);
  std::normal_distribution<double> noise(0.0, 0.05);
  const auto model = control::FirstOrderReferenceModel::from_time_constant(20.0, 0.25);
  double x = 20.0, u = 0.0, ym = 20.0, r = 30.0, y_prev = 20.0;
  Comparison out;
  for (int t = 0; t < 400; ++t) {
    if (t > 0) {
      eng.push(se, y_prev, u, ym, r);
      law.push(sl, units.output(y_prev), units.input(u), units.output(ym), units.input(r));
    }
    const double y = x + noise(rng);
    eng.update(se, y);
    law.update(sl, units.output(y));
    const Params a = eng.theta(se);
    const Params b = units.arx_to_engineering(law.theta(sl));
    for (int i = 0; i < 3; ++i)
      out.max_rel_diff = std::fmax(out.max_rel_diff, std::fabs(a(i) - b(i)) / std::fmax(1.0, std::fabs(a(i))));
    out.engineering = a;
    out.law_mapped = b;
    y_prev = y;
    if (t % 40 == 0) u = level(rng);
    if (t % 100 == 0) r = r == 30.0 ? 40.0 : 30.0;
    ym = -model.a_m * ym + model.b_m * r;
    x = 0.991701 * x + 0.049793 * u + 0.165976;
  }
  return out;
}

TEST(FirstOrderIdentifierUnits, PerUnitRlsAndRivEqualTheEngineeringEstimators) {
  constexpr double kTol = 1e-8;  // rounding of 400 recursive updates in two coordinate systems
  for (const IdentifierKind kind : {IdentifierKind::rls, IdentifierKind::riv}) {
    for (const std::uint64_t bootstrap : {std::uint64_t{0}, std::uint64_t{20}}) {
      if (kind == IdentifierKind::rls && bootstrap > 0) continue;
      const Comparison ok = compare(kind, true, bootstrap);
      const Comparison old = compare(kind, false, bootstrap);
      std::printf("[first-order] per-unit vs engineering %s (bootstrap %llu): max rel diff %.2e with S_y^2 J P0 J^T, "
                  "%.2e with J P0 J^T; final b^ %.6f / %.6f\n",
                  kind == IdentifierKind::rls ? "RLS" : "RIV", static_cast<unsigned long long>(bootstrap),
                  ok.max_rel_diff, old.max_rel_diff, ok.engineering(1), ok.law_mapped(1));
      EXPECT_LT(ok.max_rel_diff, kTol);
      EXPECT_GT(old.max_rel_diff, 100.0 * kTol);  // the test distinguishes the maps
    }
  }
}

}  // namespace
}  // namespace cmracd::test
