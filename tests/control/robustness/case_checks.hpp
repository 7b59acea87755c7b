#pragma once
// The bounds of a robustness case, one Check each, so that the test asserts
// them (EXPECT per check) and the table reports them from the same code.
//
// Every case, besides its own bound (Case::bound):
//   finite            no NaN or Inf in the command, the parameters or the error
//   admissible        the identifier's estimates stable with the known gain sign on every tick
//   no divergence     |y - y_m| after the warm-up <= BenchFacts::divergence_error
//   not latched       share of ticks on a rail <= the comparator's + 5 %
//   bounded           the largest |parameter| <= 10 x the comparator's
#include <string>
#include <vector>

#include "tests/control/robustness/closed_loop_run.hpp"

namespace cmracd::robustness {

struct Check {
  std::string name;
  bool ok = true;
  std::string detail;  // the measured number against its bound
};

struct CaseResult {
  RunMetrics run, comparator;
  double measured = 0.0;  // the case's own figure: RMS ratio, recovery time (s), noise excess (sigma), RMS
  std::vector<Check> checks;
  bool pass() const;
};

// Runs the case and its comparator under `law` and checks them. With
// Law::tuned_pi the same bounds are measured for the table (not asserted).
CaseResult evaluate(const Case& c, Law law);

}  // namespace cmracd::robustness
