#include "daemon/run_summary.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "daemon/csv_log_writer.hpp"

namespace cmracd::daemon {
namespace {

TEST(RunSummary, RmsIaeAndMaxAfterWarmup) {
  RunSummary s(SummaryConfig{1.0, 1e-9, 0.02});
  // e_c = 10 during the warm-up (ignored), then alternating +-2: RMS 2.
  for (int k = 0; k < 200; ++k) {
    const double t = 0.01 * k;
    s.add(t, 0.0, 0.0, t < 1.0 ? 10.0 : (k % 2 ? 2.0 : -2.0), false, nullptr, 0);
  }
  EXPECT_NEAR(s.rms_error(), 2.0, 1e-12);
  EXPECT_NEAR(s.max_abs_error(), 2.0, 1e-12);
  EXPECT_NEAR(s.iae(), 2.0 * 0.01 * 100, 1e-9);  // 100 counted ticks of |2| * 0.01 s
}

TEST(RunSummary, IndirectStepsAreCountedByOutcome) {
  RunSummary none;
  none.add_indirect(control::IndirectStep::not_due);
  EXPECT_EQ(none.indirect_due(), 0u);
  EXPECT_NE(none.to_json({}).find("\"indirect_step\": null"), std::string::npos);
  EXPECT_EQ(none.to_text({}).find("indirect step"), std::string::npos);

  RunSummary s;
  for (int i = 0; i < 3; ++i) s.add_indirect(control::IndirectStep::taken);
  s.add_indirect(control::IndirectStep::skipped_untrusted);
  s.add_indirect(control::IndirectStep::not_due);  // no update this tick: neither taken nor skipped
  EXPECT_EQ(s.indirect_due(), 4u);
  const std::string j = s.to_json({});
  EXPECT_NE(j.find("\"indirect_step\": {\"taken\": 3, \"skipped_warmup\": 0, \"skipped_untrusted\": 1,"),
            std::string::npos) << j;
  const std::string t = s.to_text({});
  EXPECT_NE(t.find("indirect step: taken 3 of 4 updates (75.0 %), skipped_untrusted 1"), std::string::npos) << t;
}

TEST(RunSummary, ActuatorStepsAfterWarmup) {
  RunSummary s(SummaryConfig{1.0, 1e-9, 0.02});
  // u = 0 ... 9 V ramp in the warm-up (ignored), then 5, 6, 5, 6, ...: every
  // counted step is +-1 V, so the RMS step is 1 V. The first counted step,
  // from the warm-up's last value, is included: u(1.0 s) - u(0.99 s) = 5 - 4.95.
  for (int k = 0; k < 200; ++k) {
    const double t = 0.01 * k;
    s.add_actuation(t, t < 1.0 ? 0.05 * k : (k % 2 ? 6.0 : 5.0));
  }
  // 100 counted steps: one of 0.05, 99 of 1.
  EXPECT_NEAR(s.u_step_rms(), std::sqrt((0.05 * 0.05 + 99.0) / 100.0), 1e-12);
  EXPECT_NE(s.to_json({}).find("\"u_step_rms\": 0.99"), std::string::npos) << s.to_json({});
  s.add_actuation(2.0, std::nan(""));  // a NaN is not an actuation; nothing changes
  EXPECT_NEAR(s.u_step_rms(), std::sqrt((0.05 * 0.05 + 99.0) / 100.0), 1e-12);
}

TEST(RunSummary, FirstOrderStepSettlesAtTauLn50WithoutOvershoot) {
  // y = 1 - exp(-t/tau) after a unit step at t = 0.5 s: the 2 % band is
  // entered at t - 0.5 = tau ln(50) = 1.9560 s for tau = 0.5 s.
  RunSummary s;
  const double dt = 0.001, tau = 0.5;
  for (int k = 0; k < 8000; ++k) {
    const double t = dt * k;
    const double r = t >= 0.5 ? 1.0 : 0.0;
    const double y = t >= 0.5 ? 1.0 - std::exp(-(t - 0.5) / tau) : 0.0;
    s.add(t, r, y, y - r, false, nullptr, 0);
  }
  s.finish(8.0);
  ASSERT_EQ(s.steps_recorded(), 1);
  EXPECT_NEAR(s.step(0).overshoot_pct, 0.0, 1e-12);
  EXPECT_NEAR(s.step(0).settling_time_s, tau * std::log(50.0), 2 * dt);
}

TEST(RunSummary, OvershootAndParameterRanges) {
  RunSummary s;
  const double theta_a[] = {1.0, -2.0}, theta_b[] = {3.0, -1.0};
  s.add(0.0, 0.0, 0.0, 0.0, false, theta_a, 2);
  s.add(0.1, 2.0, 2.5, 0.5, true, theta_b, 2);  // 0.5 beyond a step of 2: 25 %
  s.add(0.2, 2.0, 2.0, 0.0, false, theta_a, 2);
  s.finish(0.3);
  EXPECT_NEAR(s.step(0).overshoot_pct, 25.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.theta_min(0), 1.0);
  EXPECT_DOUBLE_EQ(s.theta_max(0), 3.0);
  EXPECT_DOUBLE_EQ(s.theta_min(1), -2.0);
  EXPECT_NEAR(s.saturated_fraction(), 1.0 / 3.0, 1e-12);
  const auto json = s.to_json({});
  EXPECT_NE(json.find("\"overshoot_pct\": 25"), std::string::npos) << json;
  EXPECT_NE(json.find("\"parameter_ranges\": [[1, 3], [-2, -1]]"), std::string::npos) << json;
}

// Issue 9 item 5: no number is made up for "no data".
TEST(RunSummary, AllNaNRunReportsNullMetricsNotZero) {
  // A sensor that read NaN the whole run: 100 ticks after the 0.5 s warm-up,
  // none valid. RMS, IAE and max are unknown, not 0.
  RunSummary s(SummaryConfig{0.5, 1e-9, 0.02});
  const double nan = std::nan("");
  for (int k = 0; k < 150; ++k) s.add(0.01 * k, 1.0, nan, nan, false, nullptr, 0);
  s.finish(1.5);
  EXPECT_EQ(s.valid_samples(), 0u);
  EXPECT_EQ(s.invalid_samples(), 100u);  // t = 0.50 .. 1.49
  EXPECT_TRUE(std::isnan(s.rms_error()));
  EXPECT_TRUE(std::isnan(s.iae()));
  EXPECT_TRUE(std::isnan(s.max_abs_error()));
  const auto json = s.to_json({});
  EXPECT_NE(json.find("\"valid_samples\": 0,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"invalid_samples\": 100,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"rms_error\": null,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"iae\": null,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"max_abs_error\": null,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"u_step_rms\": null,"), std::string::npos) << json;  // no actuation either
  const auto text = s.to_text({});
  EXPECT_NE(text.find("no valid samples (100 invalid)"), std::string::npos) << text;
  EXPECT_EQ(text.find("RMS"), std::string::npos) << text;
}

TEST(RunSummary, MetricsAreOverTheValidSamplesWithTheirCount) {
  // 100 ticks of 0.01 s: e_c = 3 on the even ticks, NaN on the odd ones
  // (and, on ticks 10 and 20, a finite e_c with a NaN y: invalid too).
  // Valid: 48 samples of 3 -> RMS 3, max 3; IAE 47 * 3 * 0.01 = 1.41 (the
  // first tick, k = 0, has no interval before it).
  RunSummary s;
  for (int k = 0; k < 100; ++k) {
    const bool nan_y = k == 10 || k == 20;
    const double e = k % 2 ? std::nan("") : 3.0;
    s.add(0.01 * k, 0.0, nan_y ? std::nan("") : 0.0, e, false, nullptr, 0);
  }
  EXPECT_EQ(s.valid_samples(), 48u);
  EXPECT_EQ(s.invalid_samples(), 52u);
  EXPECT_NEAR(s.rms_error(), 3.0, 1e-12);
  EXPECT_NEAR(s.max_abs_error(), 3.0, 1e-12);
  EXPECT_NEAR(s.iae(), 47 * 3.0 * 0.01, 1e-9);
  const auto json = s.to_json({});
  EXPECT_NE(json.find("\"valid_samples\": 48,\n  \"invalid_samples\": 52,"), std::string::npos) << json;
  EXPECT_NE(s.to_text({}).find("48 valid samples (52 invalid): RMS 3,"), std::string::npos) << s.to_text({});
}

TEST(RunSummary, AStepWithNaNMeasurementsIsInvalidNotSettled) {
  // Step 1 (0 -> 1 at 1 s): y NaN from 1.2 s to 1.3 s, then at the target.
  // Before the fix a NaN y was never "outside the band", so a step measured
  // through NaN reported "settling 0.001 s". Step 2 (1 -> 2 at 3 s): y
  // jumps to 2.25 (25 % overshoot) then sits at 2: valid, settled after one tick.
  RunSummary s;
  const double dt = 0.01;
  for (int k = 0; k < 500; ++k) {
    const double t = dt * k;
    const double r = t < 1.0 - 1e-9 ? 0.0 : (t < 3.0 - 1e-9 ? 1.0 : 2.0);
    double y = r;
    if (t > 1.2 - 1e-9 && t < 1.3 - 1e-9) y = std::nan("");
    if (k == 300) y = 2.25;
    s.add(t, r, y, y - r, false, nullptr, 0);
  }
  s.finish(5.0);
  ASSERT_EQ(s.steps_recorded(), 2);
  EXPECT_FALSE(s.step(0).valid);
  EXPECT_EQ(s.step(0).invalid_ticks, 10u);  // t = 1.20 .. 1.29
  EXPECT_LT(s.step(0).settling_time_s, 0.0);
  EXPECT_TRUE(std::isnan(s.step(0).overshoot_pct));
  EXPECT_TRUE(s.step(1).valid);
  EXPECT_NEAR(s.step(1).overshoot_pct, 25.0, 1e-9);
  EXPECT_NEAR(s.step(1).settling_time_s, dt, 1e-9);
  const auto json = s.to_json({});
  EXPECT_NE(json.find("\"valid\": false, \"invalid_ticks\": 10, \"overshoot_pct\": null, \"settling_time_s\": null"),
            std::string::npos)
      << json;
  EXPECT_NE(json.find("\"valid\": true, \"invalid_ticks\": 0, \"overshoot_pct\": 25"), std::string::npos) << json;
  const auto text = s.to_text({});
  EXPECT_NE(text.find("step 1 at 1.000 s: 0 -> 1, invalid: measurement not valid for 10 ticks"), std::string::npos)
      << text;
  EXPECT_NE(text.find("step 2 at 3.000 s: 1 -> 2, overshoot 25.00 %, settling 0.010000 s"), std::string::npos) << text;
}

TEST(RunSummary, LatencyPercentilesInTheOverflowBinAreNamed) {
  // 97 wake-ups at 5.5 us (bin 5), 3 at 12 ms (the overflow bin, >= 10 ms):
  // p50 < 6 us; p99 needs 99 samples, only 97 lie in the bins -> overflow.
  LatencyHistogram h;
  for (int i = 0; i < 97; ++i) h.add(5'500);
  for (int i = 0; i < 3; ++i) h.add(12'000'000);
  RunSummary s;
  s.add(0.0, 0.0, 0.0, 0.0, false, nullptr, 0);
  RunSummary::Extra x;
  x.latency = &h;
  const auto json = s.to_json(x);
  EXPECT_NE(json.find("\"p50\": 5, \"p50_overflow\": false, \"p99\": null, \"p99_overflow\": true, \"p99_9\": null, "
                      "\"p99_9_overflow\": true, \"overflow_samples\": 3, \"overflow_from_us\": 10000, \"max\": 12000,"),
            std::string::npos)
      << json;
  const auto text = s.to_text(x);
  EXPECT_NE(text.find("p50 < 6 us, p99 >= 10 ms, p99.9 >= 10 ms, max 12000.00 us; 3 wake-ups >= 10 ms;"),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find("< 0 us"), std::string::npos) << text;
  // No samples at all: null, not 0.
  LatencyHistogram empty;
  x.latency = &empty;
  EXPECT_NE(s.to_json(x).find("\"mean\": null, \"p50\": null, \"p50_overflow\": false"), std::string::npos)
      << s.to_json(x);
  EXPECT_NE(s.to_text(x).find("wake-up latency: no samples"), std::string::npos) << s.to_text(x);
}

TEST(RunSummary, LogRowsWrittenLostAndTheErrorAreReported) {
  RunSummary s;
  s.add(0.0, 0.0, 0.0, 0.0, false, nullptr, 0);
  RunSummary::Extra x;
  // No log: the keys are there, null.
  auto json = s.to_json(x);
  EXPECT_NE(json.find("\"log_rows_written\": null,\n  \"log_rows_lost\": null,\n  \"log_error\": null,"),
            std::string::npos)
      << json;
  EXPECT_EQ(s.to_text(x).find("log:"), std::string::npos);
  // A whole log.
  x.log = LogOutcome{20000, 0, ""};
  json = s.to_json(x);
  EXPECT_NE(json.find("\"log_rows_written\": 20000,\n  \"log_rows_lost\": 0,\n  \"log_error\": null,"),
            std::string::npos)
      << json;
  EXPECT_NE(s.to_text(x).find("log: 20000 rows written, 0 lost\n"), std::string::npos) << s.to_text(x);
  // A failed one; the path's quote, backslash and newline are escaped.
  x.log = LogOutcome{791, 19209, "writing the log 'a\"b\\c\nd.csv': File too large"};
  json = s.to_json(x);
  EXPECT_NE(json.find("\"log_rows_written\": 791,\n  \"log_rows_lost\": 19209,\n"
                      "  \"log_error\": \"writing the log 'a\\\"b\\\\c\\nd.csv': File too large\","),
            std::string::npos)
      << json;
  EXPECT_NE(s.to_text(x).find("log: 791 rows written, 19209 lost: writing the log 'a\"b\\c\\x0ad.csv': File too large\n"),
            std::string::npos)
      << s.to_text(x);
}

TEST(CsvLogWriter, WritesHeaderAndEveryRecordPushed) {
  const std::string path = ::testing::TempDir() + "cmracd_csv_test.csv";
  SpscRing<TelemetryRecord> ring(1024);
  CsvColumns cols{true, {"theta", "k"}, {"neg_a_p", "b_p"}, {"e_theta", "e_k"}};
  {
    CsvLogWriter w(path, cols, ring);
    w.start();
    for (int i = 0; i < 500; ++i) {
      TelemetryRecord r;
      r.t_s = 0.25 * i;
      r.y = i;
      r.theta[1] = 2.0 * i;
      ring.try_push(r);
    }
    w.stop();
    EXPECT_EQ(w.written(), 500u);
  }
  std::ifstream in(path);
  std::string header, line, last;
  std::getline(in, header);
  EXPECT_EQ(header,
            "t,r,ym,y,u,y_true,u_command,e_c,e_i,adaptation_error,theta,k,neg_a_p,b_p,e_theta,e_k,saturated,rate_limited,"
            "control_flags,supervisor_state,active_faults");
  int rows = 0;
  while (std::getline(in, line)) {
    last = line;
    ++rows;
  }
  EXPECT_EQ(rows, 500);
  // Last row: t = 124.75, y = 499, y_true NaN, k = 998.
  EXPECT_EQ(last.substr(0, 28), "124.750000,0,0,499,0,nan,0,0");
  EXPECT_NE(last.find(",998,"), std::string::npos) << last;
  std::remove(path.c_str());
}

// The log's number format is a contract (PlotJuggler, pandas, MATLAB read it):
// the to_chars formatter must write what printf's "%.6f" (t) and "%.9g" (the
// rest) write, for ordinary, tiny, huge, negative, signed-zero and non-finite values.
TEST(CsvLogWriter, LineFormatIsPrintfs) {
  const double values[] = {0.0, -0.0, 1.0, -1.5, 1000.0, 123456789.0, 1234567891.0, 0.1, 1.0 / 3.0, -2.0 / 3.0,
                           1e-5, 1.23456789e-12, 6.02e23, -4.4e-300, 1e300, 5e-324,
                           std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN()};
  const CsvColumns cols{true, {"a"}, {"b"}, {"c"}};
  for (const double v : values) {
    TelemetryRecord r;
    r.t_s = std::isfinite(v) && std::fabs(v) < 1e12 ? v : 12.5;
    r.r = r.ym = r.y = r.u = r.y_true = r.u_command = r.e_c = r.e_i = r.adaptation_error = v;
    r.theta[0] = r.estimates[0] = r.closed_loop_errors[0] = v;
    r.saturated = true;
    r.control_flags = 4294967295u;
    r.supervisor_state = 2;
    r.active_faults = 4097;
    char got[2048];
    const int n = format_csv_line(cols, r, got, static_cast<int>(sizeof got));
    char want[2048];
    int m = std::snprintf(want, sizeof want, "%.6f", r.t_s);
    for (int i = 0; i < 12; ++i) m += std::snprintf(want + m, sizeof want - static_cast<std::size_t>(m), ",%.9g", v);
    m += std::snprintf(want + m, sizeof want - static_cast<std::size_t>(m), ",1,0,4294967295,2,4097\n");
    EXPECT_EQ(std::string(got, static_cast<std::size_t>(n)), std::string(want, static_cast<std::size_t>(m))) << v;
  }
}

TEST(CsvLogWriter, UnwritablePathIsAClearError) {
  SpscRing<TelemetryRecord> ring(4);
  try {
    CsvLogWriter w("/nonexistent-dir/x.csv", {}, ring);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.csv"), std::string::npos);
  }
}

}  // namespace
}  // namespace cmracd::daemon
