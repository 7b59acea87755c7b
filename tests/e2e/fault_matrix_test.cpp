// The fault matrix (issue 8): one closed-loop run of a shipped sim profile
// per detector, with the fault injected by the sim's fault script, judged
// from the per-tick CSV log the daemon writes (log.decimation = 1):
//   - in the row where the fault first shows in `active_faults`, the
//     actuator is at the safe value (reaction safe), has started its ramp
//     (ramp), or is driven by the fallback (fallback);
//   - latched faults stay until acknowledged; self-clearing ones re-enter
//     with a first command step of at most (u_max - u_min) / blend_ticks
//     and with the identifier's estimates unchanged across the gap and the
//     refill (no update spans it).
// The runs go through daemon::ProfileRun, the code path of `cmracd`.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "config/profile.hpp"
#include "daemon/profile_run.hpp"
#include "daemon/supervisor/fault_class.hpp"
#include "daemon/supervisor/supervisor_state.hpp"

namespace cmracd {
namespace {

namespace sup = daemon::supervisor;

const std::string kBrake = std::string(CMRACD_PROFILES_DIR) + "/water_brake_sim.yaml";
const std::string kHeater = std::string(CMRACD_PROFILES_DIR) + "/air_heater_sim.yaml";

struct Log {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  std::size_t col(const std::string& n) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return i;
    ADD_FAILURE() << "no column " << n;
    return 0;
  }
  double at(std::size_t row, const std::string& n) const { return rows.at(row)[col(n)]; }
  sup::State state(std::size_t row) const { return static_cast<sup::State>(static_cast<int>(at(row, "supervisor_state"))); }
  std::uint32_t faults(std::size_t row) const { return static_cast<std::uint32_t>(at(row, "active_faults")); }
  // The first row (at or after `from`) where class c is active; rows.size() if none.
  std::size_t first_with(sup::FaultClass c, std::size_t from = 0) const {
    for (std::size_t i = from; i < rows.size(); ++i)
      if (faults(i) & sup::bit(c)) return i;
    return rows.size();
  }
};

Log read_log(const std::string& path) {
  Log log;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::stringstream h(line);
  for (std::string n; std::getline(h, n, ',');) log.names.push_back(n);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream s(line);
    for (std::string f; std::getline(s, f, ',');) row.push_back(std::strtod(f.c_str(), nullptr));
    EXPECT_EQ(row.size(), log.names.size()) << line;
    log.rows.push_back(std::move(row));
  }
  return log;
}

struct Outcome {
  daemon::ProfileRunResult result;
  Log log;                      // one row per tick
  std::vector<double> stop_row;  // the orderly stop's row
  const sup::FaultReport& report() const { return result.supervisor; }
};

// expect_confirmed: the driver confirms the safe value at the stop (not so when its writes are refused).
Outcome run(const std::string& profile_file, std::vector<std::string> overrides, double duration_s,
            bool expect_confirmed = true) {
  overrides.push_back("log.decimation=1");
  const config::Profile profile = config::load_profile(profile_file, overrides);
  daemon::ProfileRun run(profile);
  daemon::ProfileRunOptions options;
  options.virtual_clock = true;
  options.duration_s = duration_s;
  // One file per test and process: ctest runs the matrix's tests in parallel.
  options.log_file = ::testing::TempDir() + "cmracd_fault_matrix_" +
                     ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
                     std::to_string(::getpid()) + ".csv";
  Outcome o{run.run(options), {}, {}};
  o.log = read_log(options.log_file);
  std::remove(options.log_file.c_str());
  // The orderly stop's row is the last: the safe value (0 on both benches). The checks below are on the ticks.
  EXPECT_FALSE(o.log.rows.empty());
  if (!o.log.rows.empty()) {
    o.stop_row = o.log.rows.back();
    o.log.rows.pop_back();
    EXPECT_EQ(o.stop_row[o.log.col("u")], 0.0);
  }
  EXPECT_EQ(o.result.safe_state_confirmed, expect_confirmed);
  return o;
}

constexpr double kBrakeSafe = 0.0;   // valve 0 V: the brake drains
constexpr double kHeaterSafe = 0.0;  // heater off
constexpr double kBrakeRange = 10.0; // output.max - output.min (V)

// The reaction in the detection row i: the safe value at once.
void expect_safe_at(const Log& log, std::size_t i, double safe) {
  ASSERT_LT(i, log.rows.size()) << "the fault was never raised";
  EXPECT_DOUBLE_EQ(log.at(i, "u"), safe) << "row " << i << " t " << log.at(i, "t");
}

// The ramp: in the detection row the value moved towards the safe value by
// at most the ramp rate (default: the output range per second) in one tick.
void expect_ramp_start_at(const Log& log, std::size_t i, double safe, double rate_per_tick) {
  ASSERT_LT(i, log.rows.size()) << "the fault was never raised";
  ASSERT_GT(i, 0u);
  const double before = log.at(i - 1, "u"), now = log.at(i, "u");
  if (before == safe) {
    EXPECT_DOUBLE_EQ(now, safe);
    return;
  }
  EXPECT_NEAR(std::abs(before - now), std::min(rate_per_tick, std::abs(before - safe)), 1e-9)
      << "row " << i << ": " << before << " -> " << now;
  EXPECT_LT(std::abs(now - safe), std::abs(before - safe));
}

// Self-clearing: back to RUNNING after the fault, bumpless, no adaptation across the gap:
// the controller's parameters hold from the last tick before the fault through the
// refill; the identifier's estimates through the gap and up to its first update
// whose regressor is all fresh (first order: the tick after the re-entry; the
// second order's block averages: after the refill).
void expect_bumpless_reentry(const Outcome& o, std::size_t detected, double range, std::int64_t blend_ticks,
                             std::int64_t refill_ticks, const std::vector<std::string>& parameters,
                             const std::vector<std::string>& estimates, std::int64_t estimates_hold_ticks) {
  const Log& log = o.log;
  std::size_t re = detected;
  while (re < log.rows.size() && log.state(re) != sup::State::running) ++re;
  ASSERT_LT(re, log.rows.size()) << "never re-entered RUNNING";
  const double first_step = std::abs(log.at(re, "u") - log.at(re - 1, "u"));
  EXPECT_LE(first_step, range / static_cast<double>(blend_ticks) + 1e-12) << "t " << log.at(re, "t");
  const auto unchanged = [&](const std::vector<std::string>& columns, std::int64_t hold) {
    const std::size_t until = re + static_cast<std::size_t>(hold) - 1;
    ASSERT_LT(until, log.rows.size());
    for (const std::string& e : columns)
      for (std::size_t r = detected; r <= until; ++r)
        ASSERT_EQ(log.at(r, e), log.at(detected - 1, e)) << e << " changed at t " << log.at(r, "t");
  };
  unchanged(parameters, refill_ticks);
  unchanged(estimates, estimates_hold_ticks);
}

const std::vector<std::string> kBrakeParameters{"k", "theta1", "theta2", "theta0"};
const std::vector<std::string> kBrakeEstimates{"est_neg_a_p1", "est_neg_a_p2", "est_k_p", "est_k_p_b_p0"};
const std::vector<std::string> kHeaterParameters{"theta", "k", "d"};
const std::vector<std::string> kHeaterEstimates{"est_neg_a_p", "est_b_p", "est_c"};
// Brake: blend 200 ticks (0.2 s), refill 2 x 20 + 4 ticks (control/law_resume.hpp).
constexpr std::int64_t kBrakeBlend = 200, kBrakeRefill = 44;

TEST(FaultMatrix, MeasurementLostOnTheBrakeIsSafeAtOnceAndReentersBumplessly) {
  const Outcome o = run(kBrake, {"hal.sim.faults=[{kind: nan, start_s: 3, duration_s: 0.5}]"}, 6);
  const std::size_t i = o.log.first_with(sup::FaultClass::measurement_lost);
  EXPECT_NEAR(o.log.at(i, "t"), 3.0, 1e-9);
  expect_safe_at(o.log, i, kBrakeSafe);
  EXPECT_EQ(o.log.state(i), sup::State::tripped);
  expect_bumpless_reentry(o, i, kBrakeRange, kBrakeBlend, kBrakeRefill, kBrakeParameters, kBrakeEstimates, kBrakeRefill);
  EXPECT_EQ(o.report().final_state, sup::State::running);
  EXPECT_TRUE(o.report().went_wrong()) << "a run with a fault never reports success";
  // Adaptation resumed: the estimates move again within a second of the re-entry.
  const std::size_t end = o.log.rows.size() - 1;
  EXPECT_NE(o.log.at(end, "est_k_p"), o.log.at(i - 1, "est_k_p"));
  // Tracking recovered: the last second within 3x the sensor noise.
  double sq = 0.0;
  for (std::size_t r = end - 999; r <= end; ++r) sq += std::pow(o.log.at(r, "e_c"), 2);
  EXPECT_LT(std::sqrt(sq / 1000.0), 30.0);
}

TEST(FaultMatrix, MeasurementLostOnTheHeaterReentersBumplessly) {
  // 20 s without a reading at 0.25 s (the channel's 1 s stale timeout passes first).
  const Outcome o = run(kHeater, {"hal.sim.faults=[{kind: dropout, start_s: 300, duration_s: 20}]"}, 600);
  const std::size_t i = o.log.first_with(sup::FaultClass::measurement_lost);
  // The last fresh sample at 299.75 s; stale while its age is <= 1 s (300.0 .. 300.75), lost at 301.0.
  EXPECT_NEAR(o.log.at(i, "t"), 301.0, 1e-9);
  expect_safe_at(o.log, i, kHeaterSafe);
  // Heater: blend 200 ticks, refill 2 x 10 + 4 = 24 ticks, output range 5 V.
  expect_bumpless_reentry(o, i, 5.0, 200, 24, kHeaterParameters, kHeaterEstimates, 1);
  // While stale (1 s) the loop ran on the held value with adaptation frozen, not at the safe value.
  const std::size_t stale = i - 4;
  EXPECT_GT(o.log.at(stale, "u"), 0.0);
}

TEST(FaultMatrix, AShortDropoutWithinTheStaleTimeoutIsNoFault) {
  const Outcome o = run(kBrake, {"hal.sim.faults=[{kind: dropout, start_s: 3, duration_s: 0.003}]"}, 5);
  EXPECT_EQ(o.report().tally.total_raised(), 0u);
  for (std::size_t r = 2999; r < 3004; ++r) EXPECT_GT(o.log.at(r, "u"), 1.0) << "t " << o.log.at(r, "t");
}

TEST(FaultMatrix, MeasurementOutOfRangeBeyondTheMargin) {
  const Outcome o = run(kBrake, {"hal.sim.faults=[{kind: out_of_range, start_s: 3, duration_s: 0.2, value: 12}]"}, 5);
  const std::size_t i = o.log.first_with(sup::FaultClass::measurement_range);
  EXPECT_NEAR(o.log.at(i, "t"), 3.0, 1e-9);
  expect_safe_at(o.log, i, kBrakeSafe);
  expect_bumpless_reentry(o, i, kBrakeRange, kBrakeBlend, kBrakeRefill, kBrakeParameters, kBrakeEstimates, kBrakeRefill);
}

TEST(FaultMatrix, MeasurementRateIsLatchedUntilAcknowledged) {
  // A 3 V (1500 Nm) jump in one tick; the limit is 20 % of 5000 Nm per tick.
  const Outcome o = run(kBrake,
                        {"hal.sim.faults=[{kind: spike, start_s: 3, duration_s: 0.01, value: 3}]",
                         "supervisor.commands=[{t_s: 4, command: acknowledge}, {t_s: 4.5, command: arm}]"},
                        6);
  const std::size_t i = o.log.first_with(sup::FaultClass::measurement_rate);
  EXPECT_NEAR(o.log.at(i, "t"), 3.0, 1e-9);
  expect_safe_at(o.log, i, kBrakeSafe);
  for (std::size_t r = i; r < 4000; ++r) ASSERT_EQ(o.log.state(r), sup::State::fault) << "t " << o.log.at(r, "t");
  for (std::size_t r = 4000; r < 4500; ++r) ASSERT_EQ(o.log.state(r), sup::State::ready);
  for (std::size_t r = 4000; r < 4500; ++r) ASSERT_DOUBLE_EQ(o.log.at(r, "u"), kBrakeSafe);
  EXPECT_EQ(o.log.state(4500), sup::State::running);
  EXPECT_LE(std::abs(o.log.at(4500, "u") - o.log.at(4499, "u")), kBrakeRange / kBrakeBlend + 1e-12);
  EXPECT_EQ(o.report().final_state, sup::State::running);
  EXPECT_GE(o.report().tally.latched_raised, 1u);
}

TEST(FaultMatrix, StuckLoadCell) {
  const Outcome o = run(kBrake, {"hal.sim.faults=[{kind: stuck, start_s: 3}]"}, 8);
  const std::size_t i = o.log.first_with(sup::FaultClass::measurement_stuck);
  ASSERT_LT(i, o.log.rows.size());
  EXPECT_LE(o.log.at(i, "t"), 3.0 + 2 * 1.0) << "within two 1000-tick windows";
  expect_safe_at(o.log, i, kBrakeSafe);
  EXPECT_EQ(o.report().final_state, sup::State::fault);
}

// A profile whose gain sign is wrong (a valve wired inverse-acting, written
// as plant.gain_sign -1 with its bounds): the law drives the valve to a rail and the
// error does not shrink. Issue 8's latch came from a wrong model frozen by
// saturation; since issue 10 the identifier learns through saturation and
// its estimates stay admissible, so that case no longer latches (below): a
// sign error is what still does.
const std::vector<std::string> kWrongSign{"controller.plant.gain_sign=-1",
                                          "controller.robust.bounds={lower: [-20, -2, -50, -50], upper: [-0.05, 2, 50, 50]}",
                                          "controller.start_at_certainty_equivalence=false",
                                          "controller.theta0=[-0.4, 0, 0, 0]"};

TEST(FaultMatrix, LatchUpOfAWrongSignEndsInFaultWithinASecond) {
  const Outcome o = run(kBrake, kWrongSign, 5);
  const std::size_t i = o.log.first_with(sup::FaultClass::control_latch);
  ASSERT_LT(i, o.log.rows.size());
  // The detector's stretch: the ticks before i with the valve at a rail and |e_c| above its
  // 5 % of 5000 Nm; the fault on the stretch's 200th tick (0.2 s).
  std::size_t latched_from = i;
  while (latched_from > 0 && o.log.at(latched_from - 1, "saturated") == 1.0 &&
         std::abs(o.log.at(latched_from - 1, "e_c")) > 250.0)
    --latched_from;
  ASSERT_LT(latched_from, i);
  EXPECT_EQ(i - latched_from, 199u) << "the 200th tick of the stretch trips (t " << o.log.at(latched_from, "t") << ")";
  EXPECT_LT(o.log.at(i, "t"), 1.0) << "the wrong sign shows within the first second";
  expect_ramp_start_at(o.log, i, kBrakeSafe, kBrakeRange * 0.001);
  EXPECT_EQ(o.report().final_state, sup::State::fault);
  // Ramped to the safe value within the range / rate = 1 s, and held there.
  const std::size_t safe_from = i + 1000;
  for (std::size_t r = safe_from; r < o.log.rows.size(); ++r) ASSERT_DOUBLE_EQ(o.log.at(r, "u"), kBrakeSafe);
}

TEST(FaultMatrix, IssueEightsWrongModelNoLongerLatches) {
  // Issue 8: the identifier's poles a few percent off the true ones (1.699 -> 1.72,
  // -0.6996 -> -0.7196) with that report's tight structured prior: the valve went to
  // 10 V within 10 ms and stayed. The robust defaults of issue 10 hold it.
  const Outcome o = run(kBrake, {"controller.identifier.theta0=[1.72, -0.7196, 0.003194, -0.002584]",
                                 "controller.identifier.p0={structured_prior: {equation_noise_sigma: 3.0e-4}}"},
                        5);
  EXPECT_EQ(o.log.first_with(sup::FaultClass::control_latch), o.log.rows.size());
  EXPECT_EQ(o.report().final_state, sup::State::running);
  std::size_t saturated = 0;
  double sq = 0.0;
  for (std::size_t r = 0; r < o.log.rows.size(); ++r) {
    saturated += o.log.at(r, "saturated") == 1.0;
    if (o.log.at(r, "t") >= 2.0) sq += std::pow(o.log.at(r, "e_c"), 2);
  }
  EXPECT_LT(saturated, o.log.rows.size() / 100) << "at a rail on more than 1 % of the ticks";
  // Measured 49.9 Nm (the nominal model: 10.0 Nm); the latch was ~2000 Nm.
  EXPECT_LT(std::sqrt(sq / 3000.0), 100.0);
}

TEST(FaultMatrix, LatchUpHandedToTheFallbackPiIsRescued) {
  std::vector<std::string> overrides = kWrongSign;
  overrides.insert(overrides.end(),
                   {"supervisor.control_latch={reaction: fallback}",
                    // The trials' PI grid's kp 0.005 V/Nm, T_i 0.05 s, on the same reference model.
                    "supervisor.fallback={type: pi, kp: 0.005, ki_per_s: 0.1, tracking_time_s: 0.05, "
                    "reference_model: {order: 2, poles: [0.70, 0.990049833749168], b_m0: 0}}"});
  const Outcome o = run(kBrake, overrides, 10);
  const std::size_t i = o.log.first_with(sup::FaultClass::control_latch);
  ASSERT_LT(i, o.log.rows.size());
  EXPECT_EQ(o.log.state(i), sup::State::fault);
  // The fallback drives from the detection tick: bumpless (blend) from the applied value.
  EXPECT_LE(std::abs(o.log.at(i, "u") - o.log.at(i - 1, "u")), kBrakeRange / kBrakeBlend + 1e-12);
  // Never a run at a rail to the end: the last 4 s track the staircase within 10 % of its span.
  const std::size_t end = o.log.rows.size() - 1;
  double worst = 0.0, least = 10.0;
  for (std::size_t r = end - 2000; r <= end; ++r) {
    worst = std::max(worst, o.log.at(r, "u"));
    least = std::min(least, o.log.at(r, "u"));
  }
  EXPECT_LT(worst, 9.5);
  EXPECT_GT(least, 0.5);
  double sq = 0.0;
  for (std::size_t r = end - 3999; r <= end; ++r) sq += std::pow(o.log.at(r, "y") - o.log.at(r, "r"), 2);
  EXPECT_LT(std::sqrt(sq / 4000.0), 500.0);
}

TEST(FaultMatrix, ParametersPinnedAtTheirBounds) {
  // k bounded to [0.05, 0.5] while the plant needs ~0.93: held at its bound.
  const Outcome o = run(kBrake,
                        {"controller.robust.bounds={lower: [0.05, -2, -50, -50], upper: [0.5, 2, 50, 50]}",
                         "controller.start_at_certainty_equivalence=false",
                         "controller.theta0=[0.4, 0, 0, 0]",
                         "supervisor.control_pinned={persistence_s: 1}",
                         "supervisor.control_tracking={enabled: false}", "supervisor.control_latch={enabled: false}"},
                        4);
  const std::size_t i = o.log.first_with(sup::FaultClass::control_pinned);
  ASSERT_LT(i, o.log.rows.size());
  // The start is bumpless (y_m(0) = y(0)): k reaches its bound once the error has grown.
  std::size_t pinned_from = 0;
  while (pinned_from < i && o.log.at(pinned_from, "k") < 0.5) ++pinned_from;
  ASSERT_LT(pinned_from, i);
  EXPECT_NEAR(o.log.at(i, "t") - o.log.at(pinned_from, "t"), 1.0, 0.1);
  expect_ramp_start_at(o.log, i, kBrakeSafe, kBrakeRange * 0.001);
}

TEST(FaultMatrix, TrackingLostWithAStuckActuator) {
  const Outcome o = run(kBrake,
                        {"hal.sim.faults=[{kind: actuator_stuck, start_s: 3}]",
                         "supervisor.control_tracking={band_fraction: 0.1, persistence_s: 0.5}",
                         // The stuck valve also latches the law at the rail: judged here is the tracking detector.
                         "supervisor.control_latch={enabled: false}"},
                        8);
  const std::size_t i = o.log.first_with(sup::FaultClass::control_tracking);
  ASSERT_LT(i, o.log.rows.size());
  // The staircase steps 2000 -> 3000 Nm at 4 s; the prefilter makes the error pass 500 Nm ~0.2 s later.
  EXPECT_GT(o.log.at(i, "t"), 4.0);
  EXPECT_LT(o.log.at(i, "t"), 5.0);
  expect_ramp_start_at(o.log, i, kBrakeSafe, kBrakeRange * 0.001);
}

TEST(FaultMatrix, HalReadFailureIsSafeAndSelfClearing) {
  const Outcome o = run(kBrake, {"hal.sim.faults=[{kind: read_error, start_s: 3, duration_s: 0.05}]"}, 5);
  const std::size_t i = o.log.first_with(sup::FaultClass::hal_read);
  EXPECT_NEAR(o.log.at(i, "t"), 3.0, 1e-9);
  expect_safe_at(o.log, i, kBrakeSafe);
  expect_bumpless_reentry(o, i, kBrakeRange, kBrakeBlend, kBrakeRefill, kBrakeParameters, kBrakeEstimates, kBrakeRefill);
}

TEST(FaultMatrix, RefusedWriteIsLatchedAndTheSafeStateReportedUnconfirmed) {
  const Outcome o = run(kBrake, {"hal.sim.faults=[{kind: write_error, start_s: 3}]"}, 5, false);
  const std::size_t i = o.log.first_with(sup::FaultClass::hal_write);
  EXPECT_NEAR(o.log.at(i, "t"), 3.0, 1e-9);
  EXPECT_EQ(o.log.state(i), sup::State::fault);
  EXPECT_EQ(o.report().final_state, sup::State::fault);
  // The supervisor commands the safe value from the detection tick on (the DAC refuses it: the relay's job).
  for (std::size_t r = i; r < o.log.rows.size(); ++r) ASSERT_DOUBLE_EQ(o.log.at(r, "u"), kBrakeSafe);
}

TEST(FaultMatrix, EstopIsLatchedSafeAtOnceAndRearmable) {
  const Outcome o = run(kBrake,
                        {"hal.sim.estop={}", "supervisor.estop={channel: estop}",
                         "hal.sim.faults=[{kind: estop, start_s: 3, duration_s: 0.5}]",
                         "supervisor.commands=[{t_s: 3.2, command: acknowledge}, {t_s: 4, command: acknowledge}, "
                         "{t_s: 4.1, command: arm}]"},
                        6);
  const std::size_t i = o.log.first_with(sup::FaultClass::operator_estop);
  EXPECT_NEAR(o.log.at(i, "t"), 3.0, 1e-9);
  expect_safe_at(o.log, i, kBrakeSafe);
  // Acknowledged while still pressed: READY, then FAULT again in the same tick's inputs.
  EXPECT_EQ(o.log.state(3200), sup::State::fault);
  EXPECT_EQ(o.log.state(4000), sup::State::ready);
  EXPECT_EQ(o.log.state(4100), sup::State::running);
  EXPECT_EQ(o.report().final_state, sup::State::running);
}

TEST(FaultMatrix, PlantLimitOnTheTorque) {
  const Outcome o = run(kBrake, {"supervisor.plant_limits=[{channel: torque_nm, max: 3500}]"}, 8);
  const std::size_t i = o.log.first_with(sup::FaultClass::plant_limit);
  ASSERT_LT(i, o.log.rows.size());
  EXPECT_GT(o.log.at(i - 1 > 0 ? i - 1 : 0, "y"), 3000.0);
  EXPECT_GT(o.log.at(i, "y"), 3500.0);
  expect_safe_at(o.log, i, kBrakeSafe);
}

TEST(FaultMatrix, TheShippedProfilesRaiseNoFault) {
  for (const auto& [file, duration] : {std::pair{kBrake, 60.0}, std::pair{kHeater, 3600.0}}) {
    const Outcome o = run(file, {}, duration);
    EXPECT_EQ(o.report().tally.total_raised(), 0u) << file;
    EXPECT_EQ(o.report().final_state, sup::State::running) << file;
  }
}

}  // namespace
}  // namespace cmracd
