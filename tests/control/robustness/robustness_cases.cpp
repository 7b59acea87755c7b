#include "tests/control/robustness/robustness_cases.hpp"

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>

namespace cmracd::robustness {

const BenchFacts& facts(BenchKind b) {
  // Heater: tau 30 s and a 30 s reference model (crossover 1/30 rad/s); the
  // profile's square 30 <-> 40 degC has a period of 400 s, so a 2000 s run
  // holds five periods and the recovery window is one of them.
  static const BenchFacts heater{"air_heater_sim.yaml", 0.25, 30.0, 1.0 / 30.0, 2000.0, 10.0, 1300.0, 400.0};
  // Brake: dominant pole 0.998 at 1 ms (tau 0.5 s), reference-model pole
  // exp(-1 ms / 0.1 s) (crossover 10 rad/s); staircase of 2 s levels; the
  // window is two levels.
  static const BenchFacts brake{"water_brake_sim.yaml", 0.001, 0.5, 10.0, 30.0, 2000.0, 15.5, 4.0};
  return b == BenchKind::heater ? heater : brake;
}

namespace {

std::string num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// A reference that excites the loop at its crossover: a sine of period
// 2 pi / omega_c around the middle of the working range.
std::vector<std::string> crossover_sine(BenchKind b) {
  const double period = 2.0 * std::numbers::pi / facts(b).crossover_rad_s;
  if (b == BenchKind::heater)
    return {"reference.program={kind: sine, offset: 35, amplitude: 5, period_s: " + num(period) + "}"};
  return {"reference.program={kind: sine, offset: 2500, amplitude: 1500, period_s: " + num(period) + "}"};
}

// The reference the plant can still reach at half its gain: the heater's
// 40 degC needs 3.3 V at gain 6 and 6.7 V (above the 5 V rail) at gain 3;
// the brake's 4000 Nm needs 7.9 V at gain 1 and 15.7 V at gain 0.5.
std::vector<std::string> reachable_at_half_gain(BenchKind b) {
  if (b == BenchKind::heater) return {"reference.program.offset=28", "reference.program.amplitude=4"};  // 24 <-> 32 degC: 4 V
  std::string levels = "reference.program.levels=[";
  for (int i = 0; i < 30; ++i) levels += (i ? ", " : "") + std::string(std::to_string(500 * (1 + (i % 6 < 4 ? i % 6 : 6 - i % 6))));
  return {levels + "]"};  // 500 1000 1500 2000 1500 1000 ...: 2000 Nm needs 7.9 V
}

const char* bench_name(BenchKind b) { return b == BenchKind::heater ? "Heater" : "WaterBrake"; }

void add_cases(BenchKind b, std::vector<Case>& out) {
  const BenchFacts& f = facts(b);
  const std::string B = bench_name(b);
  const double wc = f.crossover_rad_s;
  const double white_x4 = b == BenchKind::heater ? 0.2 : 40.0;  // 4 x the profile's white sigma (0.05 degC, 10 Nm)
  const double lag_tau = 1.0 / (5.0 * wc);                        // a pole 5 x beyond the crossover
  const int delay = b == BenchKind::heater ? 4 : 5;               // 1 s / 5 ms

  out.push_back({B + "_Nominal_FiniteAdmissibleBounded", "nominal", b, {}, {}, {}, {}, Bound::reference_run, 1.0,
                 "finite, estimates admissible, no divergence"});

  // Unmodelled dynamics, the loop excited at its crossover (comparator: the
  // nominal plant under the same sine).
  Variation fast;
  fast.fast_pole_pair_tau_s = 1.0 / (5.0 * wc);
  out.push_back({B + "_FastPolePair_CrossoverSine_RmsLe2xNominal", "unmodelled fast pole pair (5 x crossover)", b, fast,
                 {}, {}, crossover_sine(b), Bound::rms_ratio, 2.0, "RMS e <= 2 x nominal (same sine)"});
  Variation res;
  res.resonance_rad_s = 10.0 * wc;
  res.resonance_zeta = 0.1;
  out.push_back({B + "_Resonance_CrossoverSine_RmsLe2xNominal", "unmodelled resonance (10 x crossover, zeta 0.1)", b, res,
                 {}, {}, crossover_sine(b), Bound::rms_ratio, 2.0, "RMS e <= 2 x nominal (same sine)"});

  // Wrong initial models (comparator: the profile's own theta0).
  struct M {
    const char* tag;
    const char* cls;
    InitialModel m;
  };
  for (const M& m : {M{"PolesOff1pct", "initial model: poles 1 % off", {true, 0.01, 1.0}},
                     M{"PolesOff5pct", "initial model: poles 5 % off", {true, 0.05, 1.0}},
                     M{"GainHalf", "initial model: gain x0.5", {true, 0.0, 0.5}},
                     M{"GainDouble", "initial model: gain x2", {true, 0.0, 2.0}}})
    out.push_back({B + "_InitialModel" + m.tag + "_RmsLe1p5xNominal", m.cls, b, {}, {}, m.m, {}, Bound::rms_ratio, 1.5,
                   "RMS e <= 1.5 x nominal"});

  // Gain steps: back within 1.5 x the steady RMS of the plant at its new gain
  // (a run at that gain throughout, same reference) within 3 plant tau.
  for (const double g : {0.5, 2.0}) {
    Variation step;
    step.gain_after = g;
    step.change_at_s = f.step_at_s;
    Variation steady;
    steady.gain_after = g;
    steady.change_at_s = 0.0;
    out.push_back({B + (g < 1 ? "_GainStepHalf" : "_GainStepDouble") + "_RecoveredWithin3Tau",
                   g < 1 ? "plant gain step x0.5" : "plant gain step x2", b, step, steady, {},
                   g < 1 ? reachable_at_half_gain(b) : std::vector<std::string>{}, Bound::recovery, 1.5,
                   "window RMS <= 1.5 x steady (same gain) from 3 tau after the step on"});
  }
  // Gain drifts over the run after the warm-up (comparator: nominal, same reference).
  for (const double g : {0.5, 2.0}) {
    Variation drift;
    drift.gain_after = g;
    drift.change_at_s = 0.1 * f.duration_s;
    drift.drift_until_s = 0.9 * f.duration_s;
    out.push_back({B + (g < 1 ? "_GainDriftToHalf" : "_GainDriftToDouble") + "_RmsLe2xNominal",
                   g < 1 ? "plant gain drift 1 -> 0.5" : "plant gain drift 1 -> 2", b, drift, {}, {},
                   g < 1 ? reachable_at_half_gain(b) : std::vector<std::string>{}, Bound::rms_ratio, 2.0,
                   "RMS e <= 2 x nominal"});
  }
  // Coloured sensor noise, corner at the crossover (in band: the loop cannot
  // tell it from the output; it must not amplify it).
  Variation col;
  col.coloured_sigma = white_x4;
  col.coloured_corner_rad_s = wc;
  out.push_back({B + "_ColouredNoise_RmsLeNominalPlusSigma", "coloured sensor noise (AR(1), corner at crossover, 4 x white sigma)",
                 b, col, {}, {}, {}, Bound::noise_rms, 1.0, "RMS e <= nominal + sigma_coloured"});
  // Actuator lag and dead time.
  Variation lag;
  lag.lag_tau_s = lag_tau;
  out.push_back({B + "_ActuatorLag_RmsLe2xNominal", "actuator first-order lag (5 x crossover)", b, lag, {}, {}, {},
                 Bound::rms_ratio, 2.0, "RMS e <= 2 x nominal"});
  Variation dead;
  dead.delay_ticks = delay;
  out.push_back({B + "_ActuatorDelay_RmsLe2xNominal",
                 b == BenchKind::heater ? "actuator delay 4 ticks (1 s)" : "actuator delay 5 ticks (5 ms)", b, dead, {}, {},
                 {}, Bound::rms_ratio, 2.0, "RMS e <= 2 x nominal"});
}

}  // namespace

std::vector<Case> all_cases() {
  std::vector<Case> out;
  add_cases(BenchKind::heater, out);
  add_cases(BenchKind::water_brake, out);
  return out;
}

std::string theta0_override(BenchKind b, const InitialModel& m) {
  if (b == BenchKind::heater) {
    // The true heater (tests/control/support/first_order_plants.hpp): pole
    // exp(-0.25 / 30), 6 degC/V and 20 degC ambient at DC.
    const double p = std::exp(-0.25 / 30.0) * (1.0 - m.pole_error);
    return "controller.identifier.theta0=[" + num(p) + ", " + num(m.gain_scale * 6.0 * (1.0 - p)) + ", " +
           num(20.0 * (1.0 - p)) + "]";
  }
  // The seed's brake ARX (testing/water_brake_plant.hpp), per
  // unit over 0-5000 Nm / 0-10 V (B / 500); the poles scaled, B rescaled to
  // keep the static gain, the zero kept.
  const double a1 = -1.699, a2 = 0.6996;
  const std::complex<double> disc = std::sqrt(std::complex<double>(a1 * a1 - 4.0 * a2));
  const double p1 = (-a1 + disc.real()) / 2.0 * (1.0 - m.pole_error);
  const double p2 = (-a1 - disc.real()) / 2.0 * (1.0 - m.pole_error);
  const double s1 = p1 + p2, s2 = -p1 * p2;  // [-a_p1, -a_p2]
  const double dc_scale = (1.0 - s1 - s2) / (1.0 + a1 + a2);
  const double kp = m.gain_scale * dc_scale * 1.597 / 500.0;
  return "controller.identifier.theta0=[" + num(s1) + ", " + num(s2) + ", " + num(kp) + ", " + num(kp * (-1.292 / 1.597)) +
         "]";
}

}  // namespace cmracd::robustness
