// The heater's square-wave run of convergence_test.cpp with Gaussian
// measurement noise of 0.2 degC (a plain thermocouple channel), reported and
// checked: what the per-tick robust law does, what the multi-tick error model
// (adaptation_period_ticks) changes, and how far each identifier's closed-loop bias
// carries into CMRAC. e_c here includes the noise itself, so its RMS cannot
// fall below 0.2 degC.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>

#include "tests/control/first_order/first_order_configs.hpp"

namespace cmracd::test {
namespace {

constexpr double kSigmaDegc = 0.2;
constexpr std::uint64_t kTicks = 100000;  // 6.9 h

struct NoisyRun {
  double rms_second_half = 0.0;  // RMS e_c over the second half, degC
  double final_error = 0.0;      // max relative parameter error at the end
  std::uint64_t limited = 0;
};

template <class Ctrl>
NoisyRun run_noisy(const Ctrl& ctrl, const control::FirstOrderReferenceModel& m) {
  auto plant = heater();
  const auto star = control::matching_parameters<true>(plant.truth(), m);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, kSigmaDegc);
  LoopSignals sig;
  sig.reference = [](std::uint64_t t) { return square(t, 800, 30.0, 40.0); };
  sig.measurement_noise = [&](std::uint64_t) { return noise(rng); };
  auto s = ctrl.initial_state(20.0);
  std::vector<double> ec;
  NoisyRun r;
  run_loop(ctrl, s, plant, heater_output_chain(), sig, kTicks, [&](const LoopSample& x, const auto& st) {
    ec.push_back(st.telemetry.e_c);
    r.limited += x.limited ? 1 : 0;
  });
  r.rms_second_half = rms(ec, kTicks / 2, kTicks);
  r.final_error = relative_parameter_error(ctrl.parameters(s), star);
  return r;
}

void print(const std::string& name, const NoisyRun& r) {
  std::printf("[first-order] noise 0.2 degC, %-22s RMS e_c (2nd half) = %.3f degC, final parameter error = %.3f, "
              "limited ticks = %llu\n",
              name.c_str(), r.rms_second_half, r.final_error, static_cast<unsigned long long>(r.limited));
}

TEST(FirstOrderNoise, PerTickRobustMracDriftsIntoSaturation) {
  // eps(t) = e(t) + a_m e(t-1) with a_m = -0.9876 is a difference of e: its
  // signal is (1 + a_m) = 1.2 % of a slow error, its noise (1 + |a_p|) ~ 2
  // times the sensor's. The noise-driven drift of the parameters wins.
  const auto law = heater_law<true>();
  const control::MracFirstOrder<true> mrac(law);
  const NoisyRun r = run_noisy(mrac, law.reference_model);
  print("MRAC, every tick:", r);
  EXPECT_GT(r.rms_second_half, 1.0);  // measured 6.2 degC, at the 5 V limit nearly all the time
}

TEST(FirstOrderNoise, MultiTickErrorModelKeepsMracAtTheNoiseFloor) {
  // D = 10 ticks (2.5 s): the error's signal grows ~10-fold, its noise does not.
  auto law = heater_law<true>();
  law.adaptation_period_ticks = 10;
  const control::MracFirstOrder<true> mrac(law);
  const NoisyRun r = run_noisy(mrac, law.reference_model);
  print("MRAC, D = 10:", r);
  EXPECT_LT(r.rms_second_half, 2.0 * kSigmaDegc);  // measured 0.217
  EXPECT_LT(r.final_error, 0.1);                   // measured 0.054
  EXPECT_EQ(r.limited, 0u);
}

TEST(FirstOrderNoise, CmracInheritsItsIdentifiersClosedLoopBias) {
  // Each identifier runs every tick on the noisy y inside the loop. RLS
  // (equation error with output noise, and u correlated with the noise
  // through the feedback) is biased; RIV with the noise-free y_m, r as
  // instruments is not; SL's gradient drifts.
  for (const auto kind : {IdentifierKind::rls, IdentifierKind::riv, IdentifierKind::sl}) {
    auto cfg = heater_cmrac<true>(kind);
    cfg.law.adaptation_period_ticks = 10;
    const control::CmracFirstOrder<true> cmrac(cfg);
    const NoisyRun r = run_noisy(cmrac, cfg.law.reference_model);
    print(std::string("CMRAC-") + control::to_string(kind) + ", D = 10:", r);
    if (kind == IdentifierKind::riv) {
      EXPECT_LT(r.rms_second_half, 2.0 * kSigmaDegc);  // measured 0.223
      EXPECT_LT(r.final_error, 0.2);                   // measured 0.066
    }
    if (kind == IdentifierKind::rls) {
      EXPECT_GT(r.final_error, 0.5);  // measured 1.14: the RLS bias, carried over
      EXPECT_LT(r.rms_second_half, 1.0);  // measured 0.45: it still regulates
    }
    if (kind == IdentifierKind::sl) {
      EXPECT_GT(r.final_error, 1.0);  // measured 14.5, saturated
    }
  }
}

}  // namespace
}  // namespace cmracd::test
