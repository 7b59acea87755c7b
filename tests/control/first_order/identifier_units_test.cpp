// The robust CMRAC-1's identifier runs in per unit (detail/units.hpp)
// but is configured in engineering units. identifier_config_to_law must give
// the same estimator (issue 10, 8a): fed the same data, the per-unit estimate
// mapped back equals the engineering one at every step. The heater's
// scaling (20-50 degC, 0-5 V) and an offset plant; an informative P0, so that
// a wrong prior weight shows (the J P0 J^T map of before fails this test:
// checked below as a negative control).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "control/first_order/detail/identifier_units.hpp"
#include "testing/test_signals.hpp"

namespace cmracd::control {
namespace {

using Identifier = PlantIdentifier<1, 1, true>;
using Vector3 = ident::Vector<3>;
using Matrix3 = ident::Matrix<3>;

SignalScaling heater_scaling() {
  SignalScaling s;
  s.output = {20.0, 50.0};
  s.input = {0.0, 5.0};
  return s;
}

struct Data {
  std::vector<double> y, u, zy, zw;
};

// y(t+1) = 0.95 y + 0.05 u + 1.2 + noise: pole 0.95, DC 20 + 1 degC/V.
Data heater_data(std::size_t n) {
  Data d;
  const std::vector<double> level = test::prbs(n, 40, 7);
  const std::vector<double> noise = test::white_noise(n, 0.05, 11);
  double y = 25.0, y_clean = 25.0;
  for (std::size_t t = 0; t < n; ++t) {
    const double u = 2.5 + 2.0 * level[t];
    d.y.push_back(y);
    d.u.push_back(u);
    d.zy.push_back(y_clean);          // a noise-free output: the y-slot instrument
    d.zw.push_back(30.0 + 5.0 * level[t]);  // a reference-like signal in degC: the u-slot instrument
    y = 0.95 * y + 0.05 * u + 1.2 + noise[t];
    y_clean = 0.95 * y_clean + 0.05 * u + 1.2;
  }
  return d;
}

Identifier::Config engineering_config(IdentifierKind kind, ident::Forgetting forgetting) {
  Identifier::Config c;
  c.kind = kind;
  const Vector3 theta0(0.9, 0.1, 0.5);  // [-a_p, b_p, c]: pole and gain off, offset off
  const Matrix3 p0 = Vector3(1e-3, 1e-4, 1e-1).asDiagonal();  // informative: the prior matters for ~100 ticks
  c.rls.forgetting = forgetting;
  c.rls.lambda = 0.995;
  c.rls.theta0 = theta0;
  c.rls.p0 = p0;
  c.riv.forgetting = ident::Forgetting::exponential;
  c.riv.lambda = 0.995;
  c.riv.theta0 = theta0;
  c.riv.p0 = p0;
  c.riv.bootstrap_ls_updates = 20;
  c.instruments.source = ident::InstrumentSource::external;
  return c;
}

// Largest relative difference over the run between the engineering estimate
// and the per-unit one mapped back, for the per-unit configuration `law`.
double largest_difference(const Identifier::Config& eng_config, const Identifier::Config& law_config,
                          const FirstOrderUnits<true>& units, const Data& d) {
  const Identifier eng(eng_config);
  const Identifier law(law_config);
  auto se = eng.initial_state(d.y[0], d.u[0]);
  auto sl = law.initial_state(units.output(d.y[0]), units.input(d.u[0]));
  const double s_u_over_s_y = 5.0 / 30.0;
  double worst = 0.0;
  for (std::size_t t = 1; t < d.y.size(); ++t) {
    // r in u's slot: per unit scaled as an output; its engineering twin r' (see the header).
    const double zw_eng = 0.0 + s_u_over_s_y * (d.zw[t - 1] - 20.0);
    eng.push(se, d.y[t - 1], d.u[t - 1], d.zy[t - 1], zw_eng);
    law.push(sl, units.output(d.y[t - 1]), units.input(d.u[t - 1]), units.output(d.zy[t - 1]),
             units.output(d.zw[t - 1]));
    const auto re = eng.update(se, d.y[t]);
    const auto rl = law.update(sl, units.output(d.y[t]));
    EXPECT_EQ(re.status, rl.status) << "t " << t;
    const Vector3 theta_eng = eng.theta(se);
    const Vector3 mapped = units.arx_to_engineering(law.theta(sl));
    worst = std::max(worst, (mapped - theta_eng).norm() / theta_eng.norm());
  }
  return worst;
}

class IdentifierUnits : public ::testing::TestWithParam<std::pair<IdentifierKind, ident::Forgetting>> {};

TEST_P(IdentifierUnits, PerUnitEstimateIsTheEngineeringOneAtEveryStep) {
  const auto [kind, forgetting] = GetParam();
  const FirstOrderUnits<true> units(heater_scaling());
  const Data d = heater_data(3000);
  const Identifier::Config eng = engineering_config(kind, forgetting);
  const double same = largest_difference(eng, identifier_config_to_law<true>(eng, units), units, d);

  // Negative control: the map of before, J P0 J^T (S_y^2 = 900 times tighter).
  Identifier::Config old_map = identifier_config_to_law<true>(eng, units);
  old_map.rls.p0 /= 900.0;
  old_map.riv.p0 /= 900.0;
  const double wrong = largest_difference(eng, old_map, units, d);
  std::printf("%s: largest relative difference %.3g (with J P0 J^T: %.3g)\n", to_string(kind), same, wrong);
  EXPECT_LE(same, 1e-9);
  EXPECT_GE(wrong, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(, IdentifierUnits,
                         ::testing::Values(std::pair{IdentifierKind::rls, ident::Forgetting::exponential},
                                           std::pair{IdentifierKind::rls, ident::Forgetting::directional},
                                           std::pair{IdentifierKind::riv, ident::Forgetting::exponential}));

TEST(IdentifierUnitsGuard, TheGuardAcceptsInPerUnitWhatItAcceptsInEngineering) {
  // P0 = 1e6 I in engineering (the heater profile's) maps to trace 1.3e9 in
  // per unit, past the default trace_max 1e9: the guard's limits are scaled too.
  const FirstOrderUnits<true> units(heater_scaling());
  Identifier::Config eng = engineering_config(IdentifierKind::rls, ident::Forgetting::directional);
  eng.rls.p0 = 1e6 * Matrix3::Identity();
  const Identifier::Config law = identifier_config_to_law<true>(eng, units);
  EXPECT_GT(law.rls.p0.trace(), ident::CovarianceGuardConfig{}.trace_max);
  EXPECT_NEAR(law.rls.guard.trace_max / law.rls.p0.trace(), eng.rls.guard.trace_max / eng.rls.p0.trace(), 1e-9);
  EXPECT_NO_THROW(Identifier{law});
}

}  // namespace
}  // namespace cmracd::control
