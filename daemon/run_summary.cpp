#include "daemon/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "daemon/json_number.hpp"

namespace cmracd::daemon {

void RunSummary::add(double t_s, double setpoint, double y, double e_c, bool limited, const double* theta,
                     int n_theta) {
  if (ticks_ > 0) dt_ = t_s - last_t_;
  last_t_ = t_s;
  ++ticks_;
  if (limited) ++limited_;
  // A sample is valid when both the measurement and the error are finite (the
  // pipeline sets e_c NaN when the measurement is unusable); IAE integrates
  // the valid samples only, each over the interval since the previous tick.
  const bool valid = std::isfinite(e_c) && std::isfinite(y);
  if (t_s >= config_.warmup_s) {
    if (valid) {
      ++counted_;
      sum_sq_ += e_c * e_c;
      iae_ += std::fabs(e_c) * dt_;
      max_abs_ = std::max(max_abs_, std::fabs(e_c));
    } else {
      ++invalid_;
    }
  }
  if (n_theta > 0) {
    if (n_theta_ == 0) {
      n_theta_ = std::min(n_theta, control::kMaxTelemetryParameters);
      for (int i = 0; i < n_theta_; ++i) theta_min_[static_cast<std::size_t>(i)] = theta_max_[static_cast<std::size_t>(i)] = theta[i];
    }
    for (int i = 0; i < n_theta_; ++i) {
      auto k = static_cast<std::size_t>(i);
      theta_min_[k] = std::min(theta_min_[k], theta[i]);
      theta_max_[k] = std::max(theta_max_[k], theta[i]);
    }
  }
  // Step detection on the raw set-point.
  if (have_prev_ && std::fabs(setpoint - prev_setpoint_) > config_.step_threshold) {
    if (in_step_) close_step(t_s);
    ++steps_seen_;
    if (n_steps_ < kMaxSteps) {
      steps_[static_cast<std::size_t>(n_steps_)] = StepResponse{t_s, prev_setpoint_, setpoint, 0.0, -1.0};
      in_step_ = true;
      peak_beyond_ = 0.0;
      last_outside_t_ = t_s;
    }
  }
  have_prev_ = true;
  prev_setpoint_ = setpoint;
  if (in_step_) {
    StepResponse& s = steps_[static_cast<std::size_t>(n_steps_)];
    if (!valid) {  // the response is unknown this tick: the step's metrics would be made up
      s.valid = false;
      ++s.invalid_ticks;
    } else {
      const double size = s.r_to - s.r_from;
      const double beyond = (y - s.r_to) * (size > 0 ? 1.0 : -1.0);
      peak_beyond_ = std::max(peak_beyond_, beyond);
      if (std::fabs(y - s.r_to) > config_.settling_band * std::fabs(size)) last_outside_t_ = t_s;
    }
  }
}

void RunSummary::add_actuation(double t_s, double u) {
  if (!std::isfinite(u)) return;
  if (have_u_ && t_s >= config_.warmup_s) {
    const double du = u - u_prev_;
    u_step_sum_sq_ += du * du;
    ++u_steps_;
  }
  u_prev_ = u;
  have_u_ = true;
}

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

double RunSummary::u_step_rms() const {
  return u_steps_ ? std::sqrt(u_step_sum_sq_ / static_cast<double>(u_steps_)) : kNaN;
}

double RunSummary::saturated_fraction() const {
  return ticks_ ? static_cast<double>(limited_) / static_cast<double>(ticks_) : kNaN;
}

void RunSummary::close_step(double t_s) {
  StepResponse& s = steps_[static_cast<std::size_t>(n_steps_)];
  const double size = std::fabs(s.r_to - s.r_from);
  if (!s.valid) {
    s.overshoot_pct = kNaN;
    s.settling_time_s = -1.0;
  } else {
    s.overshoot_pct = size > 0 ? 100.0 * peak_beyond_ / size : 0.0;
    // Settled if the response stayed in the band for the last part of the step.
    s.settling_time_s = (last_outside_t_ + dt_ < t_s) ? last_outside_t_ + dt_ - s.t_start_s : -1.0;
  }
  ++n_steps_;
  in_step_ = false;
}

void RunSummary::finish(double t_end_s) {
  if (in_step_) close_step(t_end_s);
}

double RunSummary::rms_error() const { return counted_ ? std::sqrt(sum_sq_ / static_cast<double>(counted_)) : kNaN; }
double RunSummary::iae() const { return counted_ ? iae_ : kNaN; }
double RunSummary::max_abs_error() const { return counted_ ? max_abs_ : kNaN; }

namespace {

std::string num(double v) { return json_number(v); }
std::string count(std::uint64_t v) { return std::to_string(v); }

// A JSON string: quotes, backslashes and control characters escaped (an
// error message carries a path, which may hold any of them).
std::string json_string(const std::string& s) {
  std::string j = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      j += '\\';
      j += ch;
    } else if (ch == '\n') {
      j += "\\n";
    } else if (c < 0x20 || c == 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      j += b;
    } else {
      j += ch;
    }
  }
  return j + "\"";
}

// The same for the printed summary: one line stays one line.
std::string text_escaped(const std::string& s) {
  std::string t;
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", c);
      t += b;
    } else {
      t += ch;
    }
  }
  return t;
}

// "10 ms": where the histogram's overflow bin begins.
std::string overflow_bin_text() {
  char b[32];
  std::snprintf(b, sizeof b, "%g ms", static_cast<double>(LatencyHistogram::kBins) / 1000.0);
  return b;
}

// One percentile's JSON pair: the bin (µs; the latency is below its upper
// edge, bin + 1) or null with _overflow true when it lies in the overflow bin.
std::string json_percentile(const LatencyHistogram& h, const char* key, double q) {
  const std::string k = std::string("\"") + key;
  if (h.samples() == 0) return k + "\": null, " + k + "_overflow\": false";
  const std::int64_t b = h.percentile_us(q);
  if (b == LatencyHistogram::kOverflowBin) return k + "\": null, " + k + "_overflow\": true";
  return k + "\": " + std::to_string(b) + ", " + k + "_overflow\": false";
}

std::string text_percentile(const LatencyHistogram& h, const char* label, double q) {
  const std::int64_t b = h.percentile_us(q);
  if (b == LatencyHistogram::kOverflowBin) return std::string(label) + " >= " + overflow_bin_text();
  return std::string(label) + " < " + std::to_string(b + 1) + " us";
}

}  // namespace

std::uint64_t RunSummary::indirect_due() const {
  std::uint64_t n = 0;
  for (int i = 1; i < control::kIndirectStepKinds; ++i) n += indirect_[static_cast<std::size_t>(i)];
  return n;
}

std::string RunSummary::to_json(const Extra& x) const {
  std::string j = "{\n";
  j += "  \"ticks\": " + count(ticks_) + ",\n";
  j += "  \"simulated_s\": " + num(x.simulated_s) + ",\n";
  j += "  \"wall_time_s\": " + num(x.wall_time_s) + ",\n";
  j += "  \"dropped_records\": " + count(x.dropped_records) + ",\n";
  // The log's own I/O: null without a log.
  j += "  \"log_rows_written\": " + (x.log ? count(x.log->rows_written) : "null") + ",\n";
  j += "  \"log_rows_lost\": " + (x.log ? count(x.log->rows_lost) : "null") + ",\n";
  j += "  \"log_error\": " + (x.log && x.log->failed() ? json_string(x.log->error) : "null") + ",\n";
  j += "  \"warmup_s\": " + num(config_.warmup_s) + ",\n";
  j += "  \"valid_samples\": " + count(counted_) + ",\n";
  j += "  \"invalid_samples\": " + count(invalid_) + ",\n";
  j += "  \"rms_error\": " + num(rms_error()) + ",\n";
  j += "  \"iae\": " + num(iae()) + ",\n";
  j += "  \"max_abs_error\": " + num(max_abs_error()) + ",\n";
  j += "  \"saturated_fraction\": " + num(saturated_fraction()) + ",\n";
  j += "  \"u_step_rms\": " + num(u_step_rms()) + ",\n";
  // CMRAC's indirect step by outcome; null for a law without one.
  j += "  \"indirect_step\": ";
  if (indirect_due() == 0) {
    j += "null,\n";
  } else {
    j += "{";
    for (int i = 1; i < control::kIndirectStepKinds; ++i)
      j += std::string(i > 1 ? ", " : "") + "\"" + control::to_string(static_cast<control::IndirectStep>(i)) +
           "\": " + count(indirect_[static_cast<std::size_t>(i)]);
    j += "},\n";
  }
  j += "  \"plant_changes_detected\": " + count(plant_changes_) + ",\n";
  if (plant_changes_ > 0)
    j += "  \"plant_change_first_s\": " + num(first_plant_change_s_) + ",\n  \"plant_change_last_s\": " +
         num(last_plant_change_s_) + ",\n";
  j += "  \"steps_seen\": " + std::to_string(steps_seen_) + ",\n";
  j += "  \"steps\": [";
  for (int i = 0; i < n_steps_; ++i) {
    const auto& s = steps_[static_cast<std::size_t>(i)];
    j += std::string(i ? "," : "") + "\n    {\"t_s\": " + num(s.t_start_s) + ", \"from\": " + num(s.r_from) +
         ", \"to\": " + num(s.r_to) + ", \"valid\": " + (s.valid ? "true" : "false") +
         ", \"invalid_ticks\": " + count(s.invalid_ticks) +
         ", \"overshoot_pct\": " + (s.valid ? num(s.overshoot_pct) : std::string("null")) +
         ", \"settling_time_s\": " + (!s.valid || s.settling_time_s < 0 ? std::string("null") : num(s.settling_time_s)) +
         "}";
  }
  j += n_steps_ ? "\n  ],\n" : "],\n";
  if (x.latency) {
    const LatencyHistogram& h = *x.latency;
    const bool any = h.samples() > 0;
    j += "  \"wake_up_latency_us\": {\"samples\": " + count(h.samples()) +
         ", \"mean\": " + (any ? num(h.mean_ns() / 1000.0) : "null") + ", " + json_percentile(h, "p50", 0.5) + ", " +
         json_percentile(h, "p99", 0.99) + ", " + json_percentile(h, "p99_9", 0.999) +
         ", \"overflow_samples\": " + count(h.overflow()) +
         ", \"overflow_from_us\": " + std::to_string(LatencyHistogram::kBins) +
         ", \"max\": " + (any ? num(static_cast<double>(h.max_ns()) / 1000.0) : "null") +
         ", \"overruns\": " + std::to_string(x.overruns) + "},\n";
  }
  if (x.supervisor) j += "  \"supervisor\": " + x.supervisor->to_json() + ",\n";
  if (x.hal_counters) {
    j += "  \"hal_counters\": {";
    for (std::size_t i = 0; i < x.hal_counters->size(); ++i)
      j += std::string(i ? ", " : "") + "\"" + (*x.hal_counters)[i].first + "\": " + std::to_string((*x.hal_counters)[i].second);
    j += "},\n";
  }
  j += "  \"parameter_ranges\": [";
  for (int i = 0; i < n_theta_; ++i)
    j += std::string(i ? ", " : "") + "[" + num(theta_min(i)) + ", " + num(theta_max(i)) + "]";
  j += "]\n}\n";
  return j;
}

std::string RunSummary::to_text(const Extra& x) const {
  char b[512];
  std::snprintf(b, sizeof b, "ticks %llu (%.3f s simulated, %.3f s wall), dropped log records %llu\n",
                static_cast<unsigned long long>(ticks_), x.simulated_s, x.wall_time_s,
                static_cast<unsigned long long>(x.dropped_records));
  std::string t = b;
  if (x.log) {
    std::snprintf(b, sizeof b, "log: %llu rows written, %llu lost", static_cast<unsigned long long>(x.log->rows_written),
                  static_cast<unsigned long long>(x.log->rows_lost));
    t += b;
    t += x.log->failed() ? ": " + text_escaped(x.log->error) + "\n" : "\n";
  }
  if (counted_) {
    std::snprintf(b, sizeof b,
                  "e_c after %.3g s warm-up, %llu valid samples (%llu invalid): RMS %.6g, IAE %.6g, max |e_c| %.6g",
                  config_.warmup_s, static_cast<unsigned long long>(counted_),
                  static_cast<unsigned long long>(invalid_), rms_error(), iae(), max_abs_error());
  } else {
    std::snprintf(b, sizeof b, "e_c after %.3g s warm-up: no valid samples (%llu invalid)", config_.warmup_s,
                  static_cast<unsigned long long>(invalid_));
  }
  t += b;
  if (ticks_) {
    std::snprintf(b, sizeof b, "; saturated %.2f %% of ticks", 100.0 * saturated_fraction());
    t += b;
  }
  if (u_steps_) {
    std::snprintf(b, sizeof b, "; RMS u step %.4g per tick", u_step_rms());
    t += b;
  }
  t += "\n";
  if (x.latency) {
    const LatencyHistogram& h = *x.latency;
    if (h.samples() == 0) {
      std::snprintf(b, sizeof b, "wake-up latency: no samples; overruns %lld\n", static_cast<long long>(x.overruns));
      t += b;
    } else {
      std::snprintf(b, sizeof b, "wake-up latency: mean %.2f us, ", h.mean_ns() / 1000.0);
      t += b;
      t += text_percentile(h, "p50", 0.5) + ", " + text_percentile(h, "p99", 0.99) + ", " +
           text_percentile(h, "p99.9", 0.999);
      std::snprintf(b, sizeof b, ", max %.2f us; ", static_cast<double>(h.max_ns()) / 1000.0);
      t += b;
      if (h.overflow()) {
        std::snprintf(b, sizeof b, "%llu wake-ups >= ", static_cast<unsigned long long>(h.overflow()));
        t += b + overflow_bin_text() + "; ";
      }
      t += "overruns " + std::to_string(x.overruns) + "\n";
    }
  }
  if (indirect_due() > 0) {
    const auto taken = indirect_count(control::IndirectStep::taken);
    std::snprintf(b, sizeof b, "indirect step: taken %llu of %llu updates (%.1f %%)",
                  static_cast<unsigned long long>(taken), static_cast<unsigned long long>(indirect_due()),
                  100.0 * static_cast<double>(taken) / static_cast<double>(indirect_due()));
    t += b;
    for (int i = 2; i < control::kIndirectStepKinds; ++i) {
      const auto n = indirect_[static_cast<std::size_t>(i)];
      if (n == 0) continue;
      std::snprintf(b, sizeof b, ", %s %llu", control::to_string(static_cast<control::IndirectStep>(i)),
                    static_cast<unsigned long long>(n));
      t += b;
    }
    t += "\n";
  }
  if (plant_changes_ > 0) {
    std::snprintf(b, sizeof b, "plant changes detected: %llu (first at %.3f s, last at %.3f s), identifier covariance increased\n",
                  static_cast<unsigned long long>(plant_changes_), first_plant_change_s_, last_plant_change_s_);
    t += b;
  }
  if (x.supervisor) t += x.supervisor->to_text();
  if (x.hal_counters) {
    // The driver's counters, those that are not zero (all of them are in the JSON).
    std::string c;
    for (const auto& [name, value] : *x.hal_counters)
      if (value) c += (c.empty() ? "" : ", ") + name + " " + std::to_string(value);
    t += "hal: " + (c.empty() ? std::string("all counters 0") : c) + "\n";
  }
  for (int i = 0; i < n_steps_; ++i) {
    const auto& s = steps_[static_cast<std::size_t>(i)];
    if (!s.valid) {
      std::snprintf(b, sizeof b,
                    "step %d at %.3f s: %.6g -> %.6g, invalid: measurement not valid for %llu ticks, overshoot and "
                    "settling not measured\n",
                    i + 1, s.t_start_s, s.r_from, s.r_to, static_cast<unsigned long long>(s.invalid_ticks));
    } else {
      std::snprintf(b, sizeof b, "step %d at %.3f s: %.6g -> %.6g, overshoot %.2f %%, settling %s\n", i + 1,
                    s.t_start_s, s.r_from, s.r_to, s.overshoot_pct,
                    s.settling_time_s < 0 ? "not settled" : (std::to_string(s.settling_time_s) + " s").c_str());
    }
    t += b;
  }
  return t;
}

}  // namespace cmracd::daemon
