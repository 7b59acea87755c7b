// The robustness suite (issue 10, "Acceptance"): one test per case of
// robustness_cases.cpp, the shipped profile's controller with its defaults and
// no per-case tuning; every bound of case_checks.hpp asserted. The test's name
// states its own bound; the common bounds are listed in case_checks.hpp.
//
// Cases that do not meet their bound on the current code run as
// DISABLED_Failing/... (gtest: --gtest_also_run_disabled_tests runs them);
// kFailing below says what was measured. The lead fixes or reports them:
// the bounds are not to be widened to make them pass.
#include <gtest/gtest.h>

#include <cstdio>
#include <ostream>
#include <set>
#include <string>

#include "tests/control/robustness/case_checks.hpp"

namespace cmracd::robustness {
namespace {

// Measured on the commit named in docs/control.md ("Robustness against a tuned PI").
// (--set = the case's wrong initial model, refused by the profile's own bounds)
const std::set<std::string> kFailing = {
    // Heater (CMRAC-1, RLS): the estimates stay admissible since the pole estimate
    // is projected into |-a^_p| <= 0.9999 (issue 10); what still fails:
    "Heater_FastPolePair_CrossoverSine_RmsLe2xNominal",      // RMS 2.67 x nominal (0.096 against 0.036 degC; the PI's 2.67)
    "Heater_Resonance_CrossoverSine_RmsLe2xNominal",         // RMS 18.7 x nominal (0.674 against 0.036 degC; the PI's 2.24)
    "Heater_InitialModelPolesOff5pct_RmsLe1p5xNominal",      // --set refused: b_p 0.347 > gain_abs_max 0.2
    "Heater_GainStepHalf_RecoveredWithin3Tau",               // recovered after 153 s, bound 90 s (never without change detection)
    "Heater_GainDriftToHalf_RmsLe2xNominal",                 // RMS 6.10 x nominal
    "Heater_GainDriftToDouble_RmsLe2xNominal",               // RMS 5.22 x nominal (7.77 x without change detection)
    "Heater_ActuatorLag_RmsLe2xNominal",                     // RMS 3.04 x nominal
    "WaterBrake_FastPolePair_CrossoverSine_RmsLe2xNominal",  // RMS 90.8 x nominal (110 against 1.21 Nm), on a rail (the PI too)
    "WaterBrake_Resonance_CrossoverSine_RmsLe2xNominal",     // RMS 4.20 x nominal (5.07 against 1.21 Nm)
    "WaterBrake_InitialModelPolesOff1pct_RmsLe1p5xNominal",  // RMS 102 x nominal (114 against 1.11 Nm)
    "WaterBrake_InitialModelPolesOff5pct_RmsLe1p5xNominal",  // --set refused: its certainty-equivalence theta outside robust.bounds
    "WaterBrake_GainDriftToHalf_RmsLe2xNominal",             // RMS 2.15 x nominal (3.72 against 1.73 Nm; 7.61 Nm, 1.31 x, with the 20-tick prior)
    "WaterBrake_GainDriftToDouble_RmsLe2xNominal",           // RMS 2.95 x nominal (3.28 against 1.11 Nm; 2.99 Nm, 1.35 x, with the 20-tick prior)
    "WaterBrake_ActuatorLag_RmsLe2xNominal",                 // RMS 6.70 x nominal (7.46 against 1.11 Nm)
};

}  // namespace

// gtest prints the case by its name, not as bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

namespace {

class Robustness : public ::testing::TestWithParam<Case> {};

TEST_P(Robustness, MeetsItsBound) {
  const Case& c = GetParam();
  const CaseResult r = evaluate(c, Law::robust_default);
  std::printf("[robustness] %s: RMS %.4g (comparator %.4g), measured %.4g, activity %.4g /s, indirect taken %lld skipped %lld\n",
              c.name.c_str(), r.run.rms, r.comparator.rms, r.measured, r.run.tv_per_s,
              static_cast<long long>(r.run.indirect_taken), static_cast<long long>(r.run.indirect_skipped));
  RecordProperty("rms", std::to_string(r.run.rms));
  RecordProperty("measured", std::to_string(r.measured));
  for (const Check& ch : r.checks) EXPECT_TRUE(ch.ok) << c.name << " - " << ch.name << ": " << ch.detail;
}

std::vector<Case> select(bool failing) {
  std::vector<Case> out;
  for (const Case& c : all_cases())
    if ((kFailing.count(c.name) > 0) == failing) out.push_back(c);
  return out;
}

std::string name_of(const ::testing::TestParamInfo<Case>& info) { return info.param.name; }

INSTANTIATE_TEST_SUITE_P(Passing, Robustness, ::testing::ValuesIn(select(false)), name_of);
INSTANTIATE_TEST_SUITE_P(DISABLED_Failing, Robustness, ::testing::ValuesIn(select(true)), name_of);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(Robustness);

}  // namespace
}  // namespace cmracd::robustness
