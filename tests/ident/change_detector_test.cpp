// The score-test change detector (ident/change_detector.hpp) on the heater's
// first-order ARX in open loop (tau 30 s at 0.25 s, 6 degC/V, 20 degC ambient,
// u held at random levels), RLS with directional forgetting lambda 0.999, as
// the robust CMRAC-1 runs it: a gain step is detected once and soon, a long
// run on the unchanged plant gives no alarm, and an alarm multiplies P.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "ident/change_detector.hpp"
#include "ident/rls.hpp"
#include "tests/support/allocation_counter.hpp"

namespace cmracd::ident {
namespace {

struct Outcome {
  std::uint64_t alarms = 0;
  long first_alarm = -1;  // update index
};

Outcome run(double gain_after, long change_at, long updates, double sigma, std::uint64_t seed) {
  const double a = std::exp(-0.25 / 30.0), b = 6.0 * (1.0 - a), c = 20.0 * (1.0 - a);
  RlsConfig<3> rc;
  rc.lambda = 0.999;
  rc.theta0 = Vector<3>(0.9, 0.1, 0.0);
  rc.p0 = 1e6 * Matrix<3>::Identity();
  const Rls<3> rls(rc);
  ChangeDetectorConfig dc;
  dc.enabled = true;
  const ChangeDetector<3> detector(dc);
  auto s = rls.initial_state();
  auto d = detector.initial_state();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::uniform_real_distribution<double> level(0.0, 5.0);
  double x = 20.0, u = 2.5, y_prev = 20.0, u_prev = 2.5;
  Outcome o;
  for (long t = 1; t < updates; ++t) {
    const double g = t >= change_at ? gain_after : 1.0;
    x = a * x + g * b * u_prev + c;
    const double y = x + noise(rng);
    const Vector<3> phi(y_prev, u_prev, 1.0);
    const UpdateResult r = rls.update(s, phi, y);
    if (r.status == UpdateStatus::applied && detector.observe(d, phi, r.prediction_error)) {
      const double trace_before = s.p.trace();
      s.p = inflate(s.p, rc.p0, dc.inflation);
      EXPECT_NEAR(s.p.trace(), std::min(dc.inflation * trace_before, rc.p0.trace()), 1e-9 * rc.p0.trace());
      if (o.alarms++ == 0) o.first_alarm = t;
    }
    if (t % 80 == 0) u = level(rng);
    y_prev = y;
    u_prev = u;
  }
  EXPECT_EQ(d.alarms, o.alarms);
  return o;
}

TEST(ChangeDetector, AGainStepIsDetectedOnceWithinAMinute) {
  for (const double g : {0.5, 0.6, 1.5, 2.0}) {
    const long change_at = 15000;
    const Outcome o = run(g, change_at, 30000, 0.05, 1);
    std::printf("gain x%.1f at update %ld: %llu alarms, first %ld updates (%.1f s) after the step\n", g, change_at,
                static_cast<unsigned long long>(o.alarms), o.first_alarm - change_at,
                0.25 * static_cast<double>(o.first_alarm - change_at));
    EXPECT_GE(o.first_alarm, change_at) << "an alarm before the change is a false alarm";
    EXPECT_LE(o.first_alarm - change_at, 240) << "60 s";
    EXPECT_LE(o.alarms, 2u);
  }
}

TEST(ChangeDetector, ObservingAndAnAlarmAllocateNothing) {
  // The whole run, the update with its alarm and P's increase included (the
  // test's own simulation allocates nothing either).
  const test::AllocationScope scope;
  const Outcome o = run(0.5, 15000, 30000, 0.05, 1);
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_GE(o.alarms, 1u);
}

TEST(ChangeDetector, NoAlarmInHoursOnTheUnchangedPlant) {
  // 4 x the heater profile's sensor noise, three seeds of 100 000 updates (6.9 h each).
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const Outcome o = run(1.0, 1L << 40, 100000, 0.2, seed);
    EXPECT_EQ(o.alarms, 0u) << "seed " << seed << ", first at update " << o.first_alarm;
  }
}

TEST(ChangeDetector, OffItNeverAlarmsAndItsRulesAreChecked) {
  ChangeDetectorConfig off;
  const ChangeDetector<3> detector(off);
  auto d = detector.initial_state();
  for (int t = 0; t < 5000; ++t) EXPECT_FALSE(detector.observe(d, Vector<3>(1.0, 1.0, 1.0), 1e3));
  ChangeDetectorConfig bad;
  bad.enabled = true;
  bad.long_updates = 3.0 * bad.short_updates;
  EXPECT_THROW(ChangeDetector<3>{bad}, std::invalid_argument);
  bad = {};
  bad.enabled = true;
  bad.inflation = 1.0;
  EXPECT_THROW(ChangeDetector<3>{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace cmracd::ident
