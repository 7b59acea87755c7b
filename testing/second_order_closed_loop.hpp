#pragma once
// Closed-loop runner for the second-order tests: a staircase of set-points
// through the seed's first-order prefilter (§5.1.1) gives r; the controller sees
// only r, the measured y and the applied u; the plant saturates the command.
// Tracking error = true torque - y_m, with y_m = W_m r computed here, apart from
// the controller, so every controller (PI included) is scored against the same
// desired response.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cmath>
#include <cstddef>
#include <functional>
#include <vector>

#include "control/common/controller_io.hpp"
#include "control/common/prefilter.hpp"
#include "control/common/reference_model.hpp"
#include "testing/water_brake_plant.hpp"

namespace cmracd::test {

struct RunSpec {
  std::size_t ticks = 60000;
  double period_s = kWaterBrakePeriodS;
  std::vector<double> levels{1000.0, 3000.0, 2000.0, 4000.0, 1500.0, 3500.0, 2500.0};  // set-points, y units
  std::size_t hold_ticks = 2000;   // each level held 2 s at 1 ms
  double prefilter_tau_s = 0.25;
  control::SecondOrderReferenceModel model{};  // W_m for the score (the controllers' own)
  std::size_t warmup_ticks = 2000;
  std::size_t score_from = 0;  // score also from this tick on (e.g. after a gain change), 0 = warm-up only
  bool adapt = true;
};

struct RunResult {
  double rms_error = 0.0;        // true y - y_m over [warmup, end)
  double rms_error_late = 0.0;   // over [score_from, end) when score_from > 0
  double rms_error_vs_r = 0.0;   // true y - r (prefiltered set-point) over [warmup, end)
  double max_abs_error = 0.0;
  double max_abs_u_step = 0.0;   // largest |u(t) - u(t-1)| of the applied command after warm-up
  double rms_u_step = 0.0;       // RMS of u(t) - u(t-1) after warm-up: the valve activity noise causes
  std::size_t limited_ticks = 0;
  bool finite = true;
  std::size_t ticks_run = 0;
};

using TickObserver = std::function<void(std::size_t t, double y_true, double ym, double u)>;

// Controller: step(State&, const control::ControlInput&) -> command, engineering units.
// u0: the command applied before tick 0 (the plant's equilibrium command).
template <class Controller, class State>
RunResult run_closed_loop(const Controller& c, State& s, WaterBrakePlant& plant, double u0, const RunSpec& spec,
                          const TickObserver& observe = {}) {
  const control::Prefilter prefilter({spec.prefilter_tau_s, spec.period_s});
  auto pf = prefilter.steady_state(spec.levels.front());
  auto ym_state = control::steady_state(spec.model, spec.levels.front());
  double u_prev = plant.applicable(u0);
  bool limited_prev = false;
  RunResult res;
  double se = 0.0, se_late = 0.0, se_r = 0.0, sdu = 0.0;
  std::size_t n = 0, n_late = 0;
  for (std::size_t t = 0; t < spec.ticks; ++t) {
    const double sp = spec.levels[(t / spec.hold_ticks) % spec.levels.size()];
    const double r = prefilter.step(pf, sp);
    const double ym = ym_state.y;  // y_m(t) from r up to t-1
    const double y = plant.measure();
    const double u_cmd = c.step(s, {r, y, u_prev, limited_prev, spec.adapt});
    const double u = plant.applicable(u_cmd);
    const bool limited = u != u_cmd;
    const double y_true = plant.y_true();
    if (!std::isfinite(u_cmd) || !std::isfinite(y_true)) res.finite = false;
    if (t >= spec.warmup_ticks) {
      const double e = y_true - ym;
      se += e * e;
      se_r += (y_true - r) * (y_true - r);
      ++n;
      res.max_abs_error = std::max(res.max_abs_error, std::fabs(e));
      res.max_abs_u_step = std::max(res.max_abs_u_step, std::fabs(u - u_prev));
      sdu += (u - u_prev) * (u - u_prev);
      if (limited) ++res.limited_ticks;
    }
    if (spec.score_from > 0 && t >= spec.score_from) {
      const double e = y_true - ym;
      se_late += e * e;
      ++n_late;
    }
    if (observe) observe(t, y_true, ym, u);
    plant.advance(u);
    control::advance(spec.model, ym_state, r);
    u_prev = u;
    limited_prev = limited;
    res.ticks_run = t + 1;
    if (!res.finite) break;
  }
  res.rms_error = n > 0 ? std::sqrt(se / static_cast<double>(n)) : 0.0;
  res.rms_u_step = n > 0 ? std::sqrt(sdu / static_cast<double>(n)) : 0.0;
  res.rms_error_vs_r = n > 0 ? std::sqrt(se_r / static_cast<double>(n)) : 0.0;
  res.rms_error_late = n_late > 0 ? std::sqrt(se_late / static_cast<double>(n_late)) : 0.0;
  return res;
}

// The water-brake cases of the second-order tests: the staircase of RunSpec at 1 ms
// from equilibrium at its first set-point (1000 Nm, 1.97 V), output noise, and B
// multiplied by gain_after from change_tick on (seed §4.1.1's gain change).
struct WaterBrakeCase {
  double noise_nm = 0.0;  // 10 Nm = 0.2 % of the 5000 Nm full scale
  double gain_after = 1.0;
  std::size_t change_tick = 0;  // 0: no change
  std::size_t ticks = 60000;
  bool adapt = true;
  std::uint64_t noise_seed = 1;
};

struct CaseResult {
  RunResult run;
  std::array<double, control::kMaxTelemetryParameters> theta_end{};
  double max_abs_theta = 0.0;  // over the whole run
  std::uint32_t flags_seen = 0;  // OR of every tick's telemetry flags
};

inline WaterBrakePlant make_water_brake(const WaterBrakeCase& k) {
  WaterBrakeOptions o;
  o.noise_sigma = k.noise_nm;
  o.noise_seed = k.noise_seed;
  if (k.change_tick > 0) o.gain_schedule = {{k.change_tick, k.gain_after}};
  return WaterBrakePlant(o);
}

inline RunSpec water_brake_spec(const WaterBrakeCase& k, const control::SecondOrderReferenceModel& model) {
  RunSpec spec;
  spec.ticks = k.ticks;
  spec.model = model;
  spec.adapt = k.adapt;
  spec.score_from = k.change_tick > 0 ? k.change_tick + 20000 : 0;  // the last part, 20 s after a change
  return spec;
}

// For the adaptive controllers: initial_state(y0, u0, r0) and s.telemetry.theta.
template <class Controller>
CaseResult run_case(const Controller& c, const WaterBrakeCase& k, const control::SecondOrderReferenceModel& model) {
  WaterBrakePlant plant = make_water_brake(k);
  const RunSpec spec = water_brake_spec(k, model);
  const double y0 = spec.levels.front(), u0 = y0 / seed_water_brake_nm_per_v().dc_gain();
  plant.reset_steady(u0);
  auto s = c.initial_state(y0, u0, y0);
  CaseResult out;
  out.run = run_closed_loop(c, s, plant, u0, spec, [&](std::size_t, double, double, double) {
    for (int i = 0; i < s.telemetry.n_theta; ++i)
      out.max_abs_theta = std::max(out.max_abs_theta, std::fabs(s.telemetry.theta[static_cast<std::size_t>(i)]));
    out.flags_seen |= s.telemetry.flags;
  });
  out.theta_end = s.telemetry.theta;
  return out;
}

}  // namespace cmracd::test
