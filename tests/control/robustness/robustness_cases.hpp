#pragma once
// The cases of the closed-loop robustness suite (issue 10, "Acceptance"):
// the shipped sim profiles, loaded through the config loader as the daemon
// loads them, each run on a plant that is not the design's. Only the plant is
// replaced; a case may add --set overrides a user would give (a reference
// that excites the loop near its crossover, a reference the weakened plant can
// reach, a wrong initial model in identifier.theta0), never a controller
// tuning. Each case names the bound it must meet; robustness_test.cpp
// asserts it, robustness_table.cpp prints the table of docs/control.md.
#include <string>
#include <vector>

namespace cmracd::robustness {

enum class BenchKind { heater, water_brake };

// What the bench is, as the test knows it (the controllers do not).
struct BenchFacts {
  const char* profile;      // file under config/profiles/
  double period_s;
  double plant_tau_s;       // dominant time constant of the nominal plant
  double crossover_rad_s;   // the loop's design bandwidth: 1 / the reference model's time constant
  double duration_s;        // simulated per run
  double divergence_error;  // |y - y_m| after warm-up above this is divergence (y units)
  double step_at_s;         // gain steps: mid-plateau, after the adaptive start has settled
  double window_s;          // recovery window: one reference period (heater) / two levels (brake)
};
const BenchFacts& facts(BenchKind b);

// The plant's deviation from the nominal model (tests/control/support/plant_variants.hpp).
struct Variation {
  int delay_ticks = 0;
  double lag_tau_s = 0.0;
  double fast_pole_pair_tau_s = 0.0;  // a real double pole at 1/tau: 0 = none
  double resonance_rad_s = 0.0;       // a lightly damped pair: 0 = none
  double resonance_zeta = 0.0;
  double gain_after = 1.0;            // plant gain (B of the ARX) after the change
  double change_at_s = -1.0;          // -1: no change
  double drift_until_s = -1.0;        // > change_at_s: a linear drift, else a step
  double coloured_sigma = 0.0;        // AR(1) sensor noise, stationary sigma, y units
  double coloured_corner_rad_s = 0.0;
};

// The identifier's initial model, relative to the TRUE plant: poles moved
// towards 0 by pole_error (0.01 = 1 %) with the static gain kept, and the
// gain (B, or b_p) scaled by gain_scale. pole_error 0, gain_scale 1 and
// wrong = false: the profile's own theta0.
struct InitialModel {
  bool wrong = false;
  double pole_error = 0.0;
  double gain_scale = 1.0;
};

enum class Bound {
  reference_run,  // the nominal case: finite, admissible, no divergence (the others' comparator)
  rms_ratio,      // RMS e after warm-up <= factor x the comparator's
  recovery,       // after a gain step: back within factor x the comparator's window RMS within 3 plant tau
  noise_rms,      // RMS of the true error <= the comparator's + factor x the coloured noise's sigma
};

struct Case {
  std::string name;        // the test's name
  std::string case_class;  // the row of the table
  BenchKind bench = BenchKind::heater;
  Variation plant{};
  Variation comparator{};  // the plant of the comparator run (nominal, or the final gain throughout)
  InitialModel model{};
  std::vector<std::string> reference{};  // --set overrides shared with the comparator
  Bound bound = Bound::reference_run;
  double factor = 1.0;
  std::string bound_text;  // the bound in words, for the failure message and the table
};

std::vector<Case> all_cases();

// The identifier.theta0 override of a wrong initial model, in the profile's
// units (the heater: [-a_p, b_p, c] degC and V; the brake: per unit
// [-a_p1, -a_p2, k_p, k_p b_p0] over the profile's scaling).
std::string theta0_override(BenchKind b, const InitialModel& m);

}  // namespace cmracd::robustness
