// The PI baseline on the first-order verification cases of
// docs/control_first_order.md §6 (same plants, references, reference
// models, output chain, warm-up and noise), so that every adaptive figure
// there has the industrial controller's figure beside it. The PI tracks the
// same y_m; it is lambda-tuned (IMC, K_p = tau / (K lambda), T_i = tau) and
// "tuned" means the closed-loop lambda from a grid that gives the smallest
// RMS e_c on the case itself. Printed lines start with "[first-order] PI".
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "control/common/pi_controller.hpp"
#include "tests/control/support/first_order_plants.hpp"

namespace cmracd::control {
namespace {

struct PiRun {
  double rms = 0.0;           // e_c after the warm-up
  double plateau_error = 0.0;  // |y - r| at the end of the last half-period
};

PiRun run_pi(const PiConfig& c, test::FirstOrderPlantSim plant, const OutputChainConfig& chain, std::uint64_t period,
             double lo, double hi, std::uint64_t n, std::uint64_t warmup, double noise_sigma) {
  const PiController pi(c);
  auto s = pi.initial_state(plant.y, 0.0);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, noise_sigma > 0 ? noise_sigma : 1.0);
  test::LoopSignals sig;
  sig.reference = [&](std::uint64_t t) { return test::square(t, period, lo, hi); };
  if (noise_sigma > 0) sig.measurement_noise = [&](std::uint64_t) { return noise_sigma * noise(rng); };
  double sum = 0.0;
  std::uint64_t count = 0;
  PiRun out;
  test::run_loop(pi, s, plant, chain, sig, n, [&](const test::LoopSample& x, const PiState& st) {
    if (x.t >= warmup) {
      sum += st.telemetry.e_c * st.telemetry.e_c;
      ++count;
    }
    out.plateau_error = std::fabs(plant.y - x.r);
  });
  out.rms = std::sqrt(sum / static_cast<double>(count));
  return out;
}

struct Tuned {
  double lambda_s = 0.0;
  PiRun run;
};

// The best lambda of the grid for this case (plant gain k, time constant tau).
template <class Run>
Tuned tune(double k, double tau, double period_s, const FirstOrderReferenceModel& model, Run run) {
  Tuned best{0.0, PiRun{1e300, 0.0}};
  for (double lambda : {0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0}) {
    if (lambda < 2.0 * period_s) continue;  // faster than two samples is not a PI tuning
    auto c = PiConfig::lambda_tuned(k, tau, 0.0, lambda * tau, period_s);  // lambda as a fraction of tau
    c.first = model;
    const PiRun r = run(c);
    if (r.rms < best.run.rms) best = {lambda * tau, r};
  }
  return best;
}

TEST(FirstOrderPiBaseline, LiteraturePlant) {
  // G = 0.5/(s + 1) at 0.1 s, model 2/(s + 2), +-1 square of period 20 s.
  const auto best = tune(0.5, 1.0, 0.1, test::literature_reference_model(), [](const PiConfig& c) {
    return run_pi(c, test::literature_plant(), test::unlimited_chain(), 200, -1.0, 1.0, 20000, 2000, 0.0);
  });
  std::printf("[first-order] PI literature plant (lambda %.3g s): RMS e_c after warm-up %.4g, |y - r| at the end %.3g\n",
              best.lambda_s, best.run.rms, best.run.plateau_error);
  // Integral action: each 10 s plateau ends settled, to 1e-4 of the step of 2.
  EXPECT_LT(best.run.plateau_error, 2e-4);
  EXPECT_GT(best.run.rms, 1e-3);  // but a PI does not reproduce the model's transient
}

TEST(FirstOrderPiBaseline, HeaterNoiseFreeAndNoisy) {
  // tau = 30 s, 6 degC/V, 0-5 V; model tau_m = 20 s; 30 <-> 40 degC square of period 200 s.
  const auto model = FirstOrderReferenceModel::from_time_constant(20.0, 0.25);
  const auto clean = tune(6.0, 30.0, 0.25, model, [](const PiConfig& c) {
    return run_pi(c, test::heater(), test::heater_output_chain(), 800, 30.0, 40.0, 40000, 8000, 0.0);
  });
  std::printf("[first-order] PI heater noise-free (lambda %.3g s): RMS e_c after warm-up %.4g degC, |y - r| at the end %.3g\n",
              clean.lambda_s, clean.run.rms, clean.run.plateau_error);
  // A one-degree-of-freedom PI follows the moving y_m with its own closed-loop
  // lag (lambda) on top: measured 1.76 degC RMS and 0.23 degC still left at
  // the end of each 100 s plateau. It must at least track: well under the
  // 10 degC step, and closer at the plateau's end than at its start.
  EXPECT_LT(clean.run.rms, 5.0);
  EXPECT_LT(clean.run.plateau_error, 1.0);
  const auto noisy = tune(6.0, 30.0, 0.25, model, [](const PiConfig& c) {
    return run_pi(c, test::heater(), test::heater_output_chain(), 800, 30.0, 40.0, 100000, 50000, 0.2);
  });
  std::printf("[first-order] PI heater 0.2 degC noise (lambda %.3g s): RMS e_c second half %.4g degC\n",
              noisy.lambda_s, noisy.run.rms);
  EXPECT_GT(noisy.run.rms, 0.2);  // the noise itself is 0.2 degC RMS
}

}  // namespace
}  // namespace cmracd::control
