// Closed loops the water brake does not exercise: a negative plant gain (k_p < 0,
// plant.gain_sign = -1, so sgn(k*) = -1 and the box keeps k < 0) and a reference-model
// zero b_m0 != 0 (sensitivity-filter pole Lambda = -b_m0, after eq. 2.9). A sign
// or a b_m0 term handled wrongly in the matching, the filters, the gradients or the
// laws makes these loops diverge or settle away from theta* (they did in scratch
// runs with the sign flipped: divergence within a few hundred ticks).
//
// Plant y = k_p (z + 0.2) / (z^2 - z + 0.21) u (poles 0.7, 0.3), noise-free, no
// saturation; robust forms on identity scaling; r a square wave 0.2 / 0.8 of 150
// ticks (sufficiently rich for the four parameters); theta(0) 30 % off theta*; the
// CMRAC's identifier starts with the gain 40 % off and the poles off as well.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "control/second_order/cmrac.hpp"
#include "control/second_order/mrac.hpp"
#include "testing/water_brake_configs.hpp"

namespace cmracd::control {
namespace {

using Theta = SecondOrderTheta<false>;

ident::SecondOrderPlant plant(double k_p) { return {-1.0, 0.21, k_p, 0.2, 0.0}; }

struct LoopResult {
  double rms_late = 0.0;   // e_c over the last 2000 ticks
  double rms_early = 0.0;  // e_c over the first 2000 ticks
  double theta_error = 0.0;  // max_i |theta_i - theta*_i| / max(|theta*_i|, 0.1) at the end
  bool finite = true;
};

template <class Controller>
LoopResult run(const Controller& c, const ident::SecondOrderPlant& p, const Theta& theta_star, int ticks = 40000) {
  auto s = c.initial_state(0.0, 0.0, 0.0);
  double y = 0.0, y_prev = 0.0, u_prev = 0.0;
  double se_early = 0.0, se_late = 0.0;
  LoopResult out;
  for (int t = 0; t < ticks; ++t) {
    const double r = (t / 150) % 2 == 0 ? 0.8 : 0.2;
    const double u = c.step(s, {r, y, u_prev, false, true});
    if (!std::isfinite(u) || !std::isfinite(y)) {
      out.finite = false;
      return out;
    }
    const double e = s.telemetry.e_c;
    if (t < 2000) se_early += e * e;
    if (t >= ticks - 2000) se_late += e * e;
    // y(t+1) = -a1 y(t) - a2 y(t-1) + k_p u(t) + k_p b_p0 u(t-1)
    const double next = -p.a_p1 * y - p.a_p2 * y_prev + p.k_p * u + p.k_p * p.b_p0 * u_prev;
    y_prev = y;
    y = next;
    u_prev = u;
  }
  out.rms_early = std::sqrt(se_early / 2000.0);
  out.rms_late = std::sqrt(se_late / 2000.0);
  for (int i = 0; i < 4; ++i)
    out.theta_error = std::fmax(out.theta_error, std::fabs(s.theta(i) - theta_star(i)) / std::fmax(std::fabs(theta_star(i)), 0.1));
  return out;
}

// Reports the loop, then: finite, the tracking error down to 5 % of its start,
// and theta within theta_bound of theta* (relative, see LoopResult).
void expect_converged(const char* what, const LoopResult& r, double theta_bound) {
  std::cout << "[ " << what << " ] RMS e_c first 2000 ticks " << r.rms_early << ", last 2000 " << r.rms_late
            << ", theta error " << r.theta_error << "\n";
  ASSERT_TRUE(r.finite) << what;
  EXPECT_LT(r.rms_late, 0.05 * r.rms_early) << what;
  EXPECT_LT(r.theta_error, theta_bound) << what;
}

template <class Config>
void common(Config& c, const SecondOrderReferenceModel& m, double k_p_sign, const Theta& theta_star) {
  c.form = AdaptationForm::robust;
  c.reference_model = m;
  c.plant.gain_sign = static_cast<int>(k_p_sign);
  c.scaling = SignalScaling::identity();
  c.theta0 = 1.3 * theta_star;
  c.theta0(kTheta1) = theta_star(kTheta1) + 0.1;
  // |rho| = |k_p| / k_m = 2.5 (b_m0 = 0) and 3.25 (b_m0 = 0.3); 1.3 times that at the start.
  c.robust.gamma = 0.3;
  c.robust.rho_min = 0.1;
  c.robust.rho_max = 6.0;  // gamma rho_max = 1.8 < 2
  const double ks = rho_sign(m, k_p_sign);
  c.robust.bounds.lower << (ks > 0 ? 0.01 : -20.0), -0.99, -20, -20;
  c.robust.bounds.upper << (ks > 0 ? 20.0 : -0.01), 0.99, 20, 20;
}

MracSecondOrder<false> mrac(const SecondOrderReferenceModel& m, double k_p) {
  MracSecondOrderConfig<false> c;
  const Theta ts = matching_theta<false>(plant(k_p), m);
  common(c, m, k_p > 0 ? 1.0 : -1.0, ts);
  c.rho0 = 1.3 * k_p / m.k_m;
  c.gamma_rho = 0.5;
  return MracSecondOrder<false>(c);
}

CmracSecondOrder<false> cmrac(const SecondOrderReferenceModel& m, double k_p) {
  CmracSecondOrderConfig<false> c;
  const Theta ts = matching_theta<false>(plant(k_p), m);
  common(c, m, k_p > 0 ? 1.0 : -1.0, ts);
  c.identifier.kind = IdentifierKind::rls;
  c.identifier.rls.forgetting = ident::Forgetting::none;
  // Wrong start: poles 0.75 / 0.25 (a_p1 = -1.0, a_p2 = 0.1875), gain 1.4 k_p, zero as known.
  c.identifier.rls.theta0 << 1.0, -0.1875, 1.4 * k_p, 1.4 * k_p * 0.2;
  c.identifier.rls.p0 = 100.0 * ident::Matrix<4>::Identity();
  c.gamma_indirect = 0.2;
  return CmracSecondOrder<false>(c);
}

const SecondOrderReferenceModel kModelNoZero = test::model_from_poles(0.5, 0.6, 0.0);
const SecondOrderReferenceModel kModelWithZero = test::model_from_poles(0.5, 0.6, 0.3);

TEST(SecondOrderClosedLoop, NegativePlantGainMrac) {
  const double k_p = -0.5;
  const Theta ts = matching_theta<false>(plant(k_p), kModelNoZero);
  ASSERT_LT(ts(kThetaK), 0.0);  // sgn(k*) = sgn(k_m) sgn(k_p) = -1
  const auto r = run(mrac(kModelNoZero, k_p), plant(k_p), ts, 200000);  // the direct law alone is slower
  expect_converged("MRAC-2 robust, k_p = -0.5", r, 0.1);
}

TEST(SecondOrderClosedLoop, NegativePlantGainCmrac) {
  const double k_p = -0.5;
  const Theta ts = matching_theta<false>(plant(k_p), kModelNoZero);
  const auto r = run(cmrac(kModelNoZero, k_p), plant(k_p), ts);
  expect_converged("CMRAC-2 robust, k_p = -0.5", r, 0.02);
}

TEST(SecondOrderClosedLoop, ModelZeroMrac) {
  const double k_p = 0.5;
  const Theta ts = matching_theta<false>(plant(k_p), kModelWithZero);
  const auto r = run(mrac(kModelWithZero, k_p), plant(k_p), ts, 200000);
  // The direct law alone does not bring theta to theta* here: its tracking error
  // goes on shrinking (x0.004 at 800 000 ticks) while theta stays 12-15 % off
  // (0.129 at 200 000 ticks, 0.148 at 800 000; 0.118 without the default
  // e-modification): weakly excited directions of the square wave. What a wrong
  // b_m0 term does (divergence or a settled error) is what this loop catches;
  // the CMRAC below, whose identifier sees the plant, is held to 2 %.
  expect_converged("MRAC-2 robust, b_m0 = 0.3", r, 0.2);
}

TEST(SecondOrderClosedLoop, ModelZeroCmrac) {
  const double k_p = 0.5;
  const Theta ts = matching_theta<false>(plant(k_p), kModelWithZero);
  const auto r = run(cmrac(kModelWithZero, k_p), plant(k_p), ts);
  expect_converged("CMRAC-2 robust, b_m0 = 0.3", r, 0.02);
}

TEST(SecondOrderClosedLoop, NegativeGainAndModelZeroSeedCmrac) {
  // The seed form (eq. 2.40-2.43, engineering units) on both at once.
  const double k_p = -0.5;
  CmracSecondOrderConfig<false> c;
  const Theta ts = matching_theta<false>(plant(k_p), kModelWithZero);
  c.form = AdaptationForm::seed;
  c.reference_model = kModelWithZero;
  c.plant.gain_sign = -1;
  c.theta0 = 1.3 * ts;
  c.identifier.kind = IdentifierKind::rls;
  c.identifier.rls.forgetting = ident::Forgetting::none;
  c.identifier.rls.theta0 << 1.0, -0.1875, 1.4 * k_p, 1.4 * k_p * 0.2;
  c.identifier.rls.p0 = 100.0 * ident::Matrix<4>::Identity();
  c.seed.gamma = 0.05;
  const auto r = run(CmracSecondOrder<false>(c), plant(k_p), ts);
  expect_converged("CMRAC-2 seed, k_p = -0.5, b_m0 = 0.3", r, 0.02);
}

}  // namespace
}  // namespace cmracd::control
