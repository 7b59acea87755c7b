#include "tests/control/robustness/case_checks.hpp"

#include <cmath>
#include <cstdio>

namespace cmracd::robustness {

namespace {

std::string fmt(const char* f, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

}  // namespace

bool CaseResult::pass() const {
  for (const Check& c : checks)
    if (!c.ok) return false;
  return true;
}

CaseResult evaluate(const Case& c, Law law) {
  const BenchFacts& f = facts(c.bench);
  CaseResult r;
  r.run = run_case(c, false, law);
  // The nominal case is its own comparator; a PI has no initial model, so
  // its wrong-model cases are its nominal run.
  r.comparator = c.bound == Bound::reference_run ? r.run : run_case(c, true, law);
  const RunMetrics& m = r.run;
  const RunMetrics& k = r.comparator;
  r.checks.push_back({"finite", m.finite, m.finite ? "" : "a non-finite command, parameter or error"});
  if (law == Law::robust_default)
    r.checks.push_back({"admissible", m.inadmissible_ticks == 0,
                        m.inadmissible_ticks == 0 ? ""
                                                  : std::to_string(m.inadmissible_ticks) + " ticks outside, first at " +
                                                        m.first_inadmissible});
  r.checks.push_back({"no divergence", m.max_abs_error <= f.divergence_error,
                      fmt("max |y - y_m| after warm-up %.4g, bound %.4g", m.max_abs_error, f.divergence_error)});
  r.checks.push_back({"not latched", m.rail_fraction <= k.rail_fraction + 0.05,
                      fmt("share of ticks on a rail %.4g, bound %.4g", m.rail_fraction, k.rail_fraction + 0.05)});
  if (c.bound != Bound::reference_run && law == Law::robust_default)
    r.checks.push_back({"bounded", m.max_abs_theta <= 10.0 * k.max_abs_theta,
                        fmt("max |theta| %.4g, bound %.4g", m.max_abs_theta, 10.0 * k.max_abs_theta)});
  switch (c.bound) {
    case Bound::reference_run: r.measured = m.rms; break;
    case Bound::rms_ratio:
      r.measured = m.rms / k.rms;
      r.checks.push_back({c.bound_text, r.measured <= c.factor,
                          fmt("RMS ratio %.4g, bound %.4g", r.measured, c.factor) +
                              fmt(" (RMS %.4g against %.4g)", m.rms, k.rms)});
      break;
    case Bound::recovery: {
      const double recovered = recovery_time_s(m, k, c.plant.change_at_s, f.window_s, c.factor, f.plant_tau_s / 10.0);
      r.measured = recovered;
      const double at3 = c.plant.change_at_s + 3.0 * f.plant_tau_s;
      r.checks.push_back({c.bound_text, recovered <= 3.0 * f.plant_tau_s + 1e-9,
                          fmt("recovered after %.4g s, bound %.4g s", recovered, 3.0 * f.plant_tau_s) +
                              fmt(" (window RMS 3 tau after the step %.4g against %.4g)", m.window_rms(at3, at3 + f.window_s),
                                  k.window_rms(at3, at3 + f.window_s))});
      break;
    }
    case Bound::noise_rms:
      r.measured = (m.rms - k.rms) / c.plant.coloured_sigma;
      r.checks.push_back({c.bound_text, r.measured <= c.factor,
                          fmt("(RMS - nominal RMS) / sigma %.4g, bound %.4g", r.measured, c.factor) +
                              fmt(" (RMS %.4g against %.4g)", m.rms, k.rms)});
      break;
  }
  return r;
}

}  // namespace cmracd::robustness
