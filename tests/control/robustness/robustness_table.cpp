// Prints the table of docs/control.md, "Robustness against a tuned PI":
// every robustness case under the robust default of the shipped profile and
// under the PI tuned on the nominal plant (pi_tuning.cpp), side by side, with
// the same bounds measured for both. Markdown on stdout.
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "tests/control/robustness/case_checks.hpp"

namespace rb = cmracd::robustness;

namespace {

std::string measured(const rb::Case& c, const rb::CaseResult& r) {
  char buf[64];
  switch (c.bound) {
    case rb::Bound::reference_run: return "-";
    case rb::Bound::rms_ratio: std::snprintf(buf, sizeof buf, "%.2f x", r.measured); break;
    case rb::Bound::recovery:
      if (std::isinf(r.measured)) return "never";
      std::snprintf(buf, sizeof buf, "%.3g s", r.measured);
      break;
    case rb::Bound::noise_rms: std::snprintf(buf, sizeof buf, "%+.2f sigma", r.measured); break;
  }
  return buf;
}

std::string first_failure(const rb::CaseResult& r) {
  for (const rb::Check& ch : r.checks)
    if (!ch.ok) return ch.name;
  return "";
}

}  // namespace

int main() {
  for (const rb::BenchKind b : {rb::BenchKind::heater, rb::BenchKind::water_brake})
    std::printf("PI %s: %s\n", b == rb::BenchKind::heater ? "heater" : "water brake", rb::tuned_pi_description(b).c_str());
  std::printf("\n| bench | case | bound | robust default: RMS e | measured | activity /s | verdict | tuned PI: RMS e | measured | activity /s | verdict |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const rb::Case& c : rb::all_cases()) {
    rb::CaseResult a, p;
    try {
      a = rb::evaluate(c, rb::Law::robust_default);
      p = rb::evaluate(c, rb::Law::tuned_pi);
    } catch (const std::exception& e) {  // e.g. the profile refuses the case's initial model
      std::printf("| %s | %s | %s | refused: %s |\n", c.bench == rb::BenchKind::heater ? "heater" : "brake",
                  c.case_class.c_str(), c.bound_text.c_str(), e.what());
      continue;
    }
    const auto verdict = [](const rb::CaseResult& r) { return r.pass() ? std::string("pass") : "FAIL (" + first_failure(r) + ")"; };
    std::printf("| %s | %s | %s | %.4g | %s | %.4g | %s | %.4g | %s | %.4g | %s |\n",
                c.bench == rb::BenchKind::heater ? "heater" : "brake", c.case_class.c_str(), c.bound_text.c_str(), a.run.rms,
                measured(c, a).c_str(), a.run.tv_per_s, verdict(a).c_str(), p.run.rms, measured(c, p).c_str(), p.run.tv_per_s,
                verdict(p).c_str());
    std::fflush(stdout);
  }
  return 0;
}
