#pragma once
// One closed-loop run of a robustness case, the daemon's tick without the
// HAL and the supervisor: the profile's reference program and prefilter, the
// controller (built from the profile by daemon::make_controller, or the tuned
// PI), the profile's output chain, and the case's plant. Started as the
// daemon starts a sim run: the plant at rest at the safe command 0, the
// controller reset at the first measurement. The supervisor is left out on
// purpose: it would stop a diverging run and hide what the law does.
//
// Score: e = y_true - y_m, with y_m the profile's reference model driven by
// r here, apart from the controller, so the adaptive law and the PI are
// judged against the same desired response.
#include <cstdint>
#include <string>
#include <vector>

#include "config/profile.hpp"
#include "control/common/pi_controller.hpp"
#include "tests/control/robustness/robustness_cases.hpp"

namespace cmracd::robustness {

struct RunMetrics {
  bool finite = true;
  double rms = 0.0;            // e after the profile's summary.warmup_s
  double max_abs_error = 0.0;  // after the warm-up
  double tv_per_s = 0.0;       // actuator activity: sum |u(t) - u(t-1)| per second, after the warm-up
  double rail_fraction = 0.0;  // ticks with the applied u on a rail, after the warm-up
  double max_abs_theta = 0.0;  // controller parameters, engineering units, over the run
  std::int64_t inadmissible_ticks = 0;  // identifier estimates outside the admissible set
  std::string first_inadmissible;       // when and what, for the failure message
  std::int64_t indirect_taken = 0, indirect_skipped = 0;
  std::vector<double> e2;      // e^2 per tick, for windows
  double period_s = 1.0;
  double window_rms(double t0_s, double t1_s) const;
};

// A case's profile: the shipped file with the case's overrides (the wrong
// initial model only when `with_model`).
config::Profile load_case_profile(const Case& c, bool with_model);

enum class Law { robust_default, tuned_pi };

// The case's plant (comparator = false) or its comparator's.
RunMetrics run_case(const Case& c, bool comparator, Law law);

// The PI tuned on the nominal plant for this bench (pi_tuning.cpp).
const control::PiConfig& tuned_pi(BenchKind b);
std::string tuned_pi_description(BenchKind b);

// The PI on a profile's loop (the profile's reference model as its y_m).
RunMetrics run_with_pi(const Case& c, bool comparator, const control::PiConfig& pi);

// First tick from which every later window [t, t + window) of the case has an
// RMS within factor x the comparator's over the same window; +inf if never.
double recovery_time_s(const RunMetrics& run, const RunMetrics& comparator, double from_s, double window_s,
                       double factor, double step_s);

}  // namespace cmracd::robustness
