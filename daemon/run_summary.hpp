#pragma once
// Run summary (issue 4 item 6): tracking metrics of e_c after a warm-up,
// per-step overshoot and 2 % settling time, saturation fraction, parameter
// ranges, tick and drop counts. Accumulated in the tick with fixed storage
// (no allocation); formatted as text or JSON at exit.
//
// It never makes up a number for "no data" (issue 9 item 5): RMS, IAE and
// max |e_c| are over the valid samples after the warm-up (e_c and y finite;
// the pipeline sets e_c NaN when the measurement is unusable), reported with
// their count (valid_samples, invalid_samples), and null in JSON / "no valid
// samples" in text when there is none. A step during which any tick's
// measurement was invalid is marked invalid, its overshoot and settling
// null. A latency percentile in the overflow bin is named: JSON "p99": null
// with "p99_overflow": true (the _overflow keys are always there), text
// "p99 >= 10 ms".
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "control/common/controller_io.hpp"
#include "daemon/latency_histogram.hpp"
#include "daemon/supervisor/fault_report.hpp"
#include "hal/hal_driver.hpp"

namespace cmracd::daemon {

struct StepResponse {
  double t_start_s = 0.0;
  double r_from = 0.0;
  double r_to = 0.0;
  double overshoot_pct = 0.0;   // beyond r_to, in % of |r_to - r_from|
  double settling_time_s = -1;  // last exit from the 2 % band, from t_start; -1: never settled
  // False when the measurement (y or e_c) was not finite for at least one
  // tick of the step's window: overshoot and settling are then unknown.
  bool valid = true;
  std::uint64_t invalid_ticks = 0;
};

// What became of the CSV log (CsvLogWriter::outcome(), after its stop()).
struct LogOutcome {
  std::uint64_t rows_written = 0;  // rows the output accepted whole
  std::uint64_t rows_lost = 0;     // rows not (wholly) written after an I/O error
  std::string error;               // the first error, with the path; empty: none
  bool failed() const { return !error.empty(); }
};

struct SummaryConfig {
  double warmup_s = 0.0;          // metrics ignore e_c before this
  double step_threshold = 1e-9;   // a change of the raw set-point larger than this starts a step
  double settling_band = 0.02;    // fraction of the step size
};

class RunSummary {
 public:
  static constexpr int kMaxSteps = 64;

  explicit RunSummary(const SummaryConfig& c = {}) : config_(c) {}

  // One tick. setpoint is the raw program value (steps are detected on it);
  // y the measured output; e_c the control error.
  void add(double t_s, double setpoint, double y, double e_c, bool limited, const double* theta, int n_theta);
  // The value applied to the actuator this tick (engineering units). Its
  // tick-to-tick steps after the warm-up measure actuator activity: what a
  // controller feeds of the sensor noise to the valve (wear), the price a
  // high-gain PI pays for its tracking.
  void add_actuation(double t_s, double u);
  // The primary law's indirect (certainty-equivalence) step on a tick it
  // drove: taken, skipped and why (issue 10 item 2: a CMRAC whose indirect
  // step was skipped on every tick ran as a plain MRAC, silently).
  void add_indirect(control::IndirectStep s) { ++indirect_[static_cast<std::size_t>(s)]; }
  std::uint64_t indirect_count(control::IndirectStep s) const { return indirect_[static_cast<std::size_t>(s)]; }
  // Steps taken or skipped: 0 for a law without an indirect step.
  std::uint64_t indirect_due() const;
  // The primary law's identifier saw a plant change (control::kPlantChangeDetected).
  void add_plant_change(double t_s) {
    if (plant_changes_++ == 0) first_plant_change_s_ = t_s;
    last_plant_change_s_ = t_s;
  }
  std::uint64_t plant_changes() const { return plant_changes_; }
  void finish(double t_end_s);  // closes the last step

  std::uint64_t ticks() const { return ticks_; }
  // After the warm-up: samples with a finite e_c and y, and the others.
  std::uint64_t valid_samples() const { return counted_; }
  std::uint64_t invalid_samples() const { return invalid_; }
  // Over the valid samples; NaN (JSON null) when there is none.
  double rms_error() const;
  double iae() const;
  double max_abs_error() const;
  double u_step_rms() const;  // RMS of u(t) - u(t-1) after the warm-up; NaN without one
  double saturated_fraction() const;  // NaN without a tick
  int steps_recorded() const { return n_steps_; }
  int steps_seen() const { return steps_seen_; }
  const StepResponse& step(int i) const { return steps_[static_cast<std::size_t>(i)]; }
  int n_theta() const { return n_theta_; }
  double theta_min(int i) const { return theta_min_[static_cast<std::size_t>(i)]; }
  double theta_max(int i) const { return theta_max_[static_cast<std::size_t>(i)]; }

  struct Extra {
    std::uint64_t dropped_records = 0;
    double wall_time_s = 0.0;
    double simulated_s = 0.0;
    // Real clock only: the loop's wake-up latencies and the ticks that began
    // after the next deadline had passed.
    const LatencyHistogram* latency = nullptr;
    std::int64_t overruns = 0;
    const supervisor::FaultReport* supervisor = nullptr;  // the supervisor's part, when given
    const hal::CounterList* hal_counters = nullptr;       // the driver's counters by name, when given
    // The CSV log's rows written and lost and its first error; none: no log
    // (the summary's log_* keys are then null).
    std::optional<LogOutcome> log;
  };
  std::string to_json(const Extra& extra) const;
  std::string to_text(const Extra& extra) const;

 private:
  void close_step(double t_s);

  SummaryConfig config_;
  std::uint64_t ticks_ = 0, counted_ = 0, invalid_ = 0, limited_ = 0;
  double sum_sq_ = 0.0, iae_ = 0.0, max_abs_ = 0.0, last_t_ = 0.0, dt_ = 0.0;
  double prev_setpoint_ = 0.0;
  bool have_prev_ = false;
  // The step being watched.
  bool in_step_ = false;
  double peak_beyond_ = 0.0, last_outside_t_ = -1.0;
  std::array<StepResponse, kMaxSteps> steps_{};
  int n_steps_ = 0, steps_seen_ = 0;
  std::array<double, control::kMaxTelemetryParameters> theta_min_{}, theta_max_{};
  int n_theta_ = 0;
  std::uint64_t u_steps_ = 0;
  double u_prev_ = 0.0, u_step_sum_sq_ = 0.0;
  bool have_u_ = false;
  std::array<std::uint64_t, control::kIndirectStepKinds> indirect_{};
  std::uint64_t plant_changes_ = 0;
  double first_plant_change_s_ = 0.0;
  double last_plant_change_s_ = 0.0;
};

}  // namespace cmracd::daemon
