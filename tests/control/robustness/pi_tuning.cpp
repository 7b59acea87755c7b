// The PI the robust default is compared with: tuned once per bench on the
// NOMINAL case (the shipped profile's reference, the nominal plant, the
// profile's output chain and noise) and then run unchanged on every case, as
// an engineer would commission a PI on the plant as it is on the day.
//
// Tuning: a grid (lambda tuning of the nominal first-order heater,
// K 6 degC/V, tau 30 s, as tests/control/first_order/pi_baseline_test.cpp;
// K_p x T_i for the brake, as tests/control/second_order/pi_comparison_test.cpp),
// scored by the RMS of y - y_m, y_m from the profile's own reference model,
// among the tunings whose actuator activity (total variation of u per second)
// is at most the robust default's on the same nominal run: the comparison is
// at equal actuator activity (a PI that feeds the sensor noise to the
// actuator buys its RMS with the actuator's wear; pi_comparison_test.cpp).
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <variant>
#include <vector>

#include "tests/control/robustness/closed_loop_run.hpp"

namespace cmracd::robustness {

namespace {

struct Tuning {
  control::PiConfig config;
  std::string text;
};

Tuning tune(BenchKind b) {
  Case nominal;
  for (const Case& c : all_cases())
    if (c.bench == b && c.bound == Bound::reference_run) nominal = c;
  const config::Profile p = load_case_profile(nominal, false);
  const RunMetrics adaptive = run_case(nominal, false, Law::robust_default);
  control::PiConfig base;
  base.period_s = p.period_s;
  std::visit(
      [&](const auto& c) {
        if constexpr (requires { c.law.reference_model; }) {
          base.reference_order = control::ReferenceModelOrder::first;
          base.first = c.law.reference_model;
        } else if constexpr (requires { c.reference_model.a_m2; }) {
          base.reference_order = control::ReferenceModelOrder::second;
          base.second = c.reference_model;
        }
      },
      p.controller.law);
  std::vector<std::pair<control::PiConfig, std::string>> grid;
  if (b == BenchKind::heater) {
    for (const double lambda : {3.0, 5.0, 7.5, 10.0, 15.0, 20.0, 30.0, 45.0, 60.0}) {
      control::PiConfig c = control::PiConfig::lambda_tuned(6.0, 30.0, 0.0, lambda, p.period_s);
      c.reference_order = base.reference_order;
      c.first = base.first;
      std::ostringstream os;
      os << "lambda " << lambda << " s (K_p " << c.kp << " V/degC, T_i 30 s)";
      grid.push_back({c, os.str()});
    }
  } else {
    for (double kp = 0.0005; kp < 0.2; kp *= 1.5)
      for (const double ti : {0.05, 0.1, 0.2, 0.35, 0.5, 0.8, 1.2, 2.0}) {
        control::PiConfig c = base;
        c.kp = kp;
        c.ki_per_s = kp / ti;
        std::ostringstream os;
        os << "K_p " << kp << " V/Nm, T_i " << ti << " s";
        grid.push_back({c, os.str()});
      }
  }
  Tuning best{grid.front().first, ""};
  double best_rms = std::numeric_limits<double>::infinity(), least_tv = best_rms;
  Tuning calmest = best;
  for (const auto& [c, text] : grid) {
    const RunMetrics r = run_with_pi(nominal, false, c);
    if (!r.finite) continue;
    if (r.tv_per_s <= adaptive.tv_per_s && r.rms < best_rms) {
      best_rms = r.rms;
      best = {c, text};
    }
    if (r.tv_per_s < least_tv) {
      least_tv = r.tv_per_s;
      calmest = {c, text};
    }
  }
  if (!std::isfinite(best_rms)) {  // no tuning as calm as the adaptive law: the calmest one
    calmest.text += " (the calmest of the grid; none at the adaptive law's activity)";
    return calmest;
  }
  best.text += " (best nominal RMS at <= the robust default's activity)";
  return best;
}

const Tuning& cached(BenchKind b) {
  static std::mutex mu;
  static std::map<BenchKind, Tuning> cache;
  const std::lock_guard<std::mutex> lock(mu);
  auto it = cache.find(b);
  if (it == cache.end()) it = cache.emplace(b, tune(b)).first;
  return it->second;
}

}  // namespace

const control::PiConfig& tuned_pi(BenchKind b) { return cached(b).config; }
std::string tuned_pi_description(BenchKind b) { return cached(b).text; }

}  // namespace cmracd::robustness
