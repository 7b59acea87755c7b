// Robustness to unmodelled dynamics (issue 10; Rohrs et al. 1985, Ioannou &
// Sun ch. 8): a first-order design applied to the heater with dynamics the
// design does not know, a fast pole pair or a lightly damped resonance in the
// actuator path, excited by a reference with a component near the frequency
// where plant + unmodelled dynamics reach -180 deg. The robust MRAC-1 and
// CMRAC-1 run with the library defaults / the heater profile and only what a user
// knows (ranges, sgn(b_p) and |b_p| bounds); the controller never sees the
// truth. Asserted: finite, bounded parameters and a tracking bound.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "control/cmrac_first_order.hpp"
#include "control/mrac_first_order.hpp"
#include "control/output_chain.hpp"
#include "tests/control/first_order/first_order_configs.hpp"

namespace cmracd::test {
namespace {

// tau dy/dt = -(y - 20) + 6 x,  x'' + 2 zeta w x' + w^2 x = w^2 u  (tau = 30 s),
// integrated by RK4 with 25 substeps of each 0.25 s tick (u held).
struct HigherOrderHeater {
  double w = 0.5, zeta = 0.7;
  std::array<double, 3> s{20.0, 0.0, 0.0};  // y, x, x'
  std::array<double, 3> f(const std::array<double, 3>& q, double u) const {
    return {(-(q[0] - 20.0) + 6.0 * q[1]) / 30.0, q[2], w * w * (u - q[1]) - 2.0 * zeta * w * q[2]};
  }
  void step(double u) {
    const double h = 0.25 / 25.0;
    for (int i = 0; i < 25; ++i) {
      const auto k1 = f(s, u);
      std::array<double, 3> q;
      for (int j = 0; j < 3; ++j) q[j] = s[j] + 0.5 * h * k1[j];
      const auto k2 = f(q, u);
      for (int j = 0; j < 3; ++j) q[j] = s[j] + 0.5 * h * k2[j];
      const auto k3 = f(q, u);
      for (int j = 0; j < 3; ++j) q[j] = s[j] + h * k3[j];
      const auto k4 = f(q, u);
      for (int j = 0; j < 3; ++j) s[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    }
  }
  double y() const { return s[0]; }
};

struct Case {
  const char* name;
  double w, zeta;
  double w_180;  // rad/s where heater + unmodelled part have -180 deg phase
  // RMS e_c (degC) over the second hour each must stay below. The fixed
  // theta* of the design model (no adaptation) gives 0.18 / 1.06 degC: the
  // resonance excited at its peak costs even the ideal first-order design.
  double mrac_bound, cmrac_bound;
};

// Phase -180: atan(30 w) + phase of the pair = 180 deg (computed offline from
// the same transfer functions; the exact value only sets where r excites).
constexpr Case kCases[] = {
    {"fast pole pair w 0.5 rad/s zeta 0.7", 0.5, 0.7, 0.55, 2.0, 1.0},
    {"resonance w 0.5 rad/s zeta 0.05", 0.5, 0.05, 0.50, 2.0, 3.0},
};

struct Outcome {
  double max_abs_param = 0.0;  // max over the run of max_i |theta_i| (engineering)
  double rms_ec_last_half = 0.0;
  bool finite = true;
  std::uint64_t taken = 0, skipped = 0;
  std::array<std::uint64_t, control::kIndirectStepKinds> reasons{};
};

// r = 35 + 3 sgn-square (period 400 s) + 1 degC at w_180: 7200 s (2 h).
template <class Ctrl>
Outcome run(const Ctrl& ctrl, typename Ctrl::State s, const Case& k, bool adapt = true) {
  HigherOrderHeater plant;
  plant.w = k.w;
  plant.zeta = k.zeta;
  const control::OutputChainConfig chain = heater_output_chain();
  control::OutputChainState cs{};
  double u_prev = 0.0;
  bool limited_prev = false;
  constexpr std::uint64_t n = 28800;
  Outcome o;
  double acc = 0.0;
  for (std::uint64_t t = 0; t < n; ++t) {
    const double time = 0.25 * static_cast<double>(t);
    control::ControlInput in;
    in.r = 35.0 + square(t, 1600, -3.0, 3.0) + 1.0 * std::sin(k.w_180 * time);
    in.y = plant.y();
    in.u_applied_prev = u_prev;
    in.actuator_limited_prev = limited_prev;
    in.adaptation_enabled = adapt;
    const double u = ctrl.step(s, in);
    const control::ConditionedOutput out = control::condition(chain, cs, u);
    const auto p = ctrl.parameters(s);
    if (!p.allFinite() || !std::isfinite(u)) o.finite = false;
    o.max_abs_param = std::fmax(o.max_abs_param, p.cwiseAbs().maxCoeff());
    if (t >= n / 2) acc += s.telemetry.e_c * s.telemetry.e_c;
    ++o.reasons[static_cast<std::size_t>(s.telemetry.indirect)];
    if (s.telemetry.indirect == control::IndirectStep::taken) ++o.taken;
    if (s.telemetry.indirect != control::IndirectStep::taken && s.telemetry.indirect != control::IndirectStep::not_due)
      ++o.skipped;
    plant.step(out.u);
    u_prev = out.u;
    limited_prev = out.limited();
  }
  o.rms_ec_last_half = std::sqrt(acc / static_cast<double>(n / 2));
  return o;
}

// What a user knows of the heater, on top of the library defaults.
template <class LawConfig>
void user_knowledge(LawConfig& c) {
  c.reference_model = control::FirstOrderReferenceModel::from_time_constant(20.0, 0.25);
  c.plant = {1, 0.01, 0.2};
  c.scaling.output = {20.0, 50.0};
  c.scaling.input = {0.0, 5.0};
}

// theta* of the heater alone (the design's model class): [-0.0828, 0.2495, -3.333].
constexpr double kParamBound = 10.0;  // max |theta_i| over the run: 3x |d*|, 40x |k*|

TEST(FirstOrderUnmodelledDynamics, RobustMracWithLibraryDefaultsStaysBounded) {
  control::FirstOrderLawConfig<true> c;  // library defaults: gamma 0.5, no leakage, bounds, D = 1
  user_knowledge(c);
  c.theta0(control::kGain) = 0.1;  // a cold start (the default k = 0 is outside the default bounds)
  {
    auto fixed = c;
    const auto star = control::matching_parameters<true>(heater().truth(), c.reference_model);
    fixed.theta0 = star;
    const control::MracFirstOrder<true> f(fixed);
    for (const Case& k : kCases) {
      const Outcome o = run(f, f.initial_state(20.0), k, false);
      std::printf("[first-order] unmodelled %s, fixed theta* of the design model: RMS e_c second hour %.3f degC\n",
                  k.name, o.rms_ec_last_half);
    }
  }
  const control::MracFirstOrder<true> ctrl(c);
  for (const Case& k : kCases) {
    const Outcome o = run(ctrl, ctrl.initial_state(20.0), k);
    std::printf("[first-order] unmodelled %s, MRAC-1 defaults: max |theta| %.3f, RMS e_c second hour %.3f degC\n",
                k.name, o.max_abs_param, o.rms_ec_last_half);
    EXPECT_TRUE(o.finite) << k.name;
    EXPECT_LT(o.max_abs_param, kParamBound) << k.name;
    EXPECT_LT(o.rms_ec_last_half, k.mrac_bound) << k.name;
  }
}

TEST(FirstOrderUnmodelledDynamics, RobustCmracWithProfileDefaultsStaysBounded) {
  // The shipped heater profile's controller (config/profiles/air_heater_sim.yaml:
  // 30 s model, gamma 7.5 by the rule of docs/control_first_order.md §4.3, D = 10,
  // RLS directional 0.999, P0 = 1000 I, default leakage); RIV as the profile's
  // comment suggests (bootstrap 20).
  for (const IdentifierKind kind : {IdentifierKind::rls, IdentifierKind::riv}) {
    control::CmracFirstOrder<true>::Config c = heater_cmrac<true>(kind);
    c.law.reference_model = control::FirstOrderReferenceModel::from_time_constant(30.0, 0.25);
    c.law.gamma = 7.5;
    c.law.leakage = control::FirstOrderLawConfig<true>::default_leakage();
    c.law.law_period_ticks = 10;
    c.identifier.rls.lambda = 0.999;
    c.identifier.rls.p0 = 1000.0 * ident::Matrix<3>::Identity();
    c.identifier.riv.p0 = c.identifier.rls.p0;
    c.identifier.riv.bootstrap_ls_updates = 20;
    const control::CmracFirstOrder<true> ctrl(c);
    for (const Case& k : kCases) {
      const Outcome o = run(ctrl, ctrl.initial_state(20.0), k);
      std::printf("[first-order] unmodelled %s, CMRAC-1 %s profile: max |theta| %.3f, RMS e_c second hour %.3f degC, "
                  "indirect taken %llu skipped %llu\n",
                  k.name, kind == IdentifierKind::rls ? "RLS" : "RIV", o.max_abs_param, o.rms_ec_last_half,
                  static_cast<unsigned long long>(o.taken), static_cast<unsigned long long>(o.skipped));
      std::printf("   skipped: outside %llu, at_bound %llu, nonfinite %llu, warmup %llu\n",
                  static_cast<unsigned long long>(o.reasons[static_cast<std::size_t>(control::IndirectStep::skipped_outside)]),
                  static_cast<unsigned long long>(o.reasons[static_cast<std::size_t>(control::IndirectStep::skipped_at_bound)]),
                  static_cast<unsigned long long>(o.reasons[static_cast<std::size_t>(control::IndirectStep::skipped_nonfinite)]),
                  static_cast<unsigned long long>(o.reasons[static_cast<std::size_t>(control::IndirectStep::skipped_warmup)]));
      EXPECT_TRUE(o.finite) << k.name;
      EXPECT_LT(o.max_abs_param, kParamBound) << k.name;
      EXPECT_LT(o.rms_ec_last_half, k.cmrac_bound) << k.name;
    }
  }
}

}  // namespace
}  // namespace cmracd::test
