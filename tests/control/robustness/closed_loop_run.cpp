#include "tests/control/robustness/closed_loop_run.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <variant>

#include "control/common/output_chain.hpp"
#include "control/common/prefilter.hpp"
#include "control/common/reference_model.hpp"
#include "control/common/reference_program.hpp"
#include "daemon/bench_factory.hpp"
#include "tests/control/support/first_order_plants.hpp"
#include "tests/control/support/plant_variants.hpp"
#include "testing/water_brake_plant.hpp"

namespace cmracd::robustness {

double RunMetrics::window_rms(double t0_s, double t1_s) const {
  const auto k0 = static_cast<std::size_t>(std::max(0.0, std::round(t0_s / period_s)));
  const auto k1 = std::min(e2.size(), static_cast<std::size_t>(std::round(t1_s / period_s)));
  if (k1 <= k0) return std::numeric_limits<double>::quiet_NaN();
  double s = 0.0;
  for (std::size_t k = k0; k < k1; ++k) s += e2[k];
  return std::sqrt(s / static_cast<double>(k1 - k0));
}

config::Profile load_case_profile(const Case& c, bool with_model) {
  std::vector<std::string> overrides = c.reference;
  if (with_model && c.model.wrong) overrides.push_back(theta0_override(c.bench, c.model));
  return config::load_profile(std::string(CMRACD_PROFILES_DIR) + "/" + facts(c.bench).profile, overrides);
}

namespace {

// The true nominal plants, as the other closed-loop tests simulate them.
test::NominalArx nominal_plant(BenchKind b) {
  if (b == BenchKind::heater) {
    const test::FirstOrderPlantSim h = test::heater();
    return {h.a_p, 0.0, h.b_p, 0.0, h.c};
  }
  const test::SecondOrderArx w = test::seed_water_brake_nm_per_v();
  return {w.a1, w.a2, w.b1, w.b2, w.c};
}

std::int64_t ticks(double s, double period) { return static_cast<std::int64_t>(std::llround(s / period)); }

test::PlantVariantSpec plant_spec(BenchKind b, const Variation& v, const config::Profile& p) {
  const BenchFacts& f = facts(b);
  test::PlantVariantSpec s;
  s.nominal = nominal_plant(b);
  s.period_s = f.period_s;
  s.delay_ticks = v.delay_ticks;
  s.lag_tau_s = v.lag_tau_s;
  if (v.fast_pole_pair_tau_s > 0.0)
    s.unmodelled.push_back(test::UnitySection::second_order(1.0 / v.fast_pole_pair_tau_s, 1.0, f.period_s));
  if (v.resonance_rad_s > 0.0)
    s.unmodelled.push_back(test::UnitySection::second_order(v.resonance_rad_s, v.resonance_zeta, f.period_s));
  if (v.change_at_s >= 0.0) {
    s.gain.after = v.gain_after;
    s.gain.from_tick = ticks(v.change_at_s, f.period_s);
    s.gain.to_tick = v.drift_until_s > v.change_at_s ? ticks(v.drift_until_s, f.period_s) : -1;
  }
  // The profile's sensor noise, in engineering units through its channel scaling.
  const hal::LinearScaling& sc = p.hal.sim.measurement.scaling;
  s.noise.white_sigma = p.hal.sim.sensor.white_sigma_raw * std::fabs((sc.eng_max - sc.eng_min) / (sc.raw_max - sc.raw_min));
  s.noise.coloured_sigma = v.coloured_sigma;
  s.noise.coloured_pole = v.coloured_sigma > 0.0 ? std::exp(-f.period_s * v.coloured_corner_rad_s) : 0.0;
  s.noise.seed = static_cast<std::uint64_t>(p.hal.sim.seed);
  return s;
}

// The profile's reference model, to score every controller against.
struct ScoreModel {
  int order = 1;
  control::FirstOrderReferenceModel first{};
  control::SecondOrderReferenceModel second{};
};

ScoreModel score_model(const config::ControllerSpec& spec) {
  ScoreModel m;
  std::visit(
      [&](const auto& c) {
        if constexpr (requires { c.law.reference_model; }) {
          m.first = c.law.reference_model;
        } else if constexpr (requires { c.reference_model.a_m2; }) {
          m.order = 2;
          m.second = c.reference_model;
        } else if constexpr (requires { c.reference_model.a_m; }) {
          m.first = c.reference_model;
        } else {
          m.order = c.reference_order == control::ReferenceModelOrder::second ? 2 : 1;
          m.first = c.first;
          m.second = c.second;
        }
      },
      spec.law);
  return m;
}

// Inside what is physically known of both benches: stable poles and a
// positive gain (plant.gain_sign 1 in both profiles). Estimates in the
// order of ControlTelemetry: [-a_p, b_p (, c)] or [-a_p1, -a_p2, k_p, k_p b_p0].
bool admissible(const control::ControlTelemetry& t, std::string& why) {
  const auto& e = t.estimates;
  for (int i = 0; i < t.n_estimates; ++i)
    if (!std::isfinite(e[static_cast<std::size_t>(i)])) return why = "a non-finite estimate", false;
  if (t.n_estimates == 2 || t.n_estimates == 3) {
    if (!(std::fabs(e[0]) < 1.0)) return why = "unstable pole -a_p = " + std::to_string(e[0]), false;
    if (!(e[1] > 0.0)) return why = "gain b_p = " + std::to_string(e[1]) + " <= 0", false;
  } else if (t.n_estimates == 4) {
    // z^2 - e0 z - e1 stable (Jury): |e1| < 1 and |e0| < 1 - e1.
    if (!(std::fabs(e[1]) < 1.0 && std::fabs(e[0]) < 1.0 - e[1]))
      return why = "unstable poles [-a_p1, -a_p2] = [" + std::to_string(e[0]) + ", " + std::to_string(e[1]) + "]", false;
    if (!(e[2] > 0.0)) return why = "gain k_p = " + std::to_string(e[2]) + " <= 0", false;
  }
  return true;
}

RunMetrics simulate(const Case& c, const Variation& v, const config::Profile& p, daemon::ControllerSlot& slot) {
  const BenchFacts& f = facts(c.bench);
  test::VariantPlant plant(plant_spec(c.bench, v, p));
  constexpr double kSafe = 0.0;  // both sim presets' safe command, the daemon's first applied value
  plant.settle(kSafe);
  const ScoreModel sm = score_model(p.controller);
  control::FirstOrderFilterState ym1{plant.y_true()};
  control::SecondOrderFilterState ym2{plant.y_true(), plant.y_true(), plant.y_true()};
  control::ReferenceProgramState ps = control::initial_state(p.program);
  const control::Prefilter prefilter(p.prefilter);
  control::Prefilter::State pf{};
  control::OutputChainState chain{kSafe};
  double u_prev = kSafe;
  bool limited_prev = false;

  RunMetrics m;
  m.period_s = f.period_s;
  const std::int64_t n = ticks(f.duration_s, f.period_s), warm = ticks(p.summary.warmup_s, f.period_s);
  m.e2.reserve(static_cast<std::size_t>(n));
  double se = 0.0, tv = 0.0;
  std::int64_t scored = 0, railed = 0;
  for (std::int64_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * f.period_s;
    const double sp = control::program_value(p.program, ps, t);
    if (k == 0) pf = prefilter.steady_state(sp);
    const double r = prefilter.step(pf, sp);
    const double y = plant.measure();
    if (k == 0) slot.reset(y, u_prev, r);
    const double u_cmd = slot.step({r, y, u_prev, limited_prev, true});
    const control::ConditionedOutput out = control::condition(p.output, chain, u_cmd);
    const double ym = sm.order == 2 ? ym2.y : ym1.y;
    const double e = plant.y_true() - ym;
    const control::ControlTelemetry& tel = slot.telemetry();
    for (int i = 0; i < tel.n_theta; ++i) {
      const double th = tel.theta[static_cast<std::size_t>(i)];
      if (!std::isfinite(th)) m.finite = false;
      m.max_abs_theta = std::max(m.max_abs_theta, std::fabs(th));
    }
    std::string why;
    if (!admissible(tel, why) && m.inadmissible_ticks++ == 0)
      m.first_inadmissible = "t = " + std::to_string(t) + " s: " + why;
    if (tel.indirect == control::IndirectStep::taken) ++m.indirect_taken;
    else if (tel.indirect != control::IndirectStep::not_due) ++m.indirect_skipped;
    if (!std::isfinite(e) || !std::isfinite(u_cmd)) m.finite = false;
    m.e2.push_back(e * e);
    if (k >= warm) {
      se += e * e;
      ++scored;
      m.max_abs_error = std::max(m.max_abs_error, std::fabs(e));
      if (k > warm) tv += std::fabs(out.u - u_prev);
      if (out.u <= p.output.u_min || out.u >= p.output.u_max) ++railed;
    }
    if (!m.finite) break;
    plant.advance(out.u);
    if (sm.order == 2) control::advance(sm.second, ym2, r);
    else control::advance(sm.first, ym1, r);
    u_prev = out.u;
    limited_prev = out.limited();
  }
  if (!m.finite) {
    m.rms = m.max_abs_error = std::numeric_limits<double>::infinity();
    return m;
  }
  m.rms = std::sqrt(se / static_cast<double>(std::max<std::int64_t>(scored, 1)));
  m.tv_per_s = tv / (static_cast<double>(std::max<std::int64_t>(scored - 1, 1)) * f.period_s);
  m.rail_fraction = static_cast<double>(railed) / static_cast<double>(std::max<std::int64_t>(scored, 1));
  return m;
}

}  // namespace

RunMetrics run_case(const Case& c, bool comparator, Law law) {
  if (law == Law::tuned_pi) return run_with_pi(c, comparator, tuned_pi(c.bench));
  const config::Profile p = load_case_profile(c, !comparator);
  const auto slot = daemon::make_controller(p.controller);
  return simulate(c, comparator ? c.comparator : c.plant, p, *slot);
}

RunMetrics run_with_pi(const Case& c, bool comparator, const control::PiConfig& pi) {
  const config::Profile p = load_case_profile(c, false);  // a PI has no initial model
  const auto slot = daemon::make_controller(config::ControllerSpec{config::ControllerType::pi, 0, pi});
  return simulate(c, comparator ? c.comparator : c.plant, p, *slot);
}

double recovery_time_s(const RunMetrics& run, const RunMetrics& comparator, double from_s, double window_s,
                       double factor, double step_s) {
  const double end = static_cast<double>(std::min(run.e2.size(), comparator.e2.size())) * run.period_s;
  double recovered = std::numeric_limits<double>::infinity();
  // Backwards: the earliest start from which every later window passes.
  for (double t = end - window_s; t >= from_s - 1e-9; t -= step_s) {
    if (!(run.window_rms(t, t + window_s) <= factor * comparator.window_rms(t, t + window_s))) break;
    recovered = t - from_s;
  }
  return recovered;
}

}  // namespace cmracd::robustness
