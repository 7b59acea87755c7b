#include "daemon/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "daemon/json_number.hpp"

namespace cmracd::daemon {

void RunSummary::add(double t_s, double setpoint, double y, double e_c, bool limited, const double* theta,
                     int n_theta) {
  if (ticks_ > 0) dt_ = t_s - last_t_;
  last_t_ = t_s;
  ++ticks_;
  if (limited) ++limited_;
  if (t_s >= config_.warmup_s && std::isfinite(e_c)) {
    ++counted_;
    sum_sq_ += e_c * e_c;
    iae_ += std::fabs(e_c) * dt_;
    max_abs_ = std::max(max_abs_, std::fabs(e_c));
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
    const StepResponse& s = steps_[static_cast<std::size_t>(n_steps_)];
    const double size = s.r_to - s.r_from;
    const double beyond = (y - s.r_to) * (size > 0 ? 1.0 : -1.0);
    peak_beyond_ = std::max(peak_beyond_, beyond);
    if (std::fabs(y - s.r_to) > config_.settling_band * std::fabs(size)) last_outside_t_ = t_s;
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

double RunSummary::u_step_rms() const {
  return u_steps_ ? std::sqrt(u_step_sum_sq_ / static_cast<double>(u_steps_)) : 0.0;
}

void RunSummary::close_step(double t_s) {
  StepResponse& s = steps_[static_cast<std::size_t>(n_steps_)];
  const double size = std::fabs(s.r_to - s.r_from);
  s.overshoot_pct = size > 0 ? 100.0 * peak_beyond_ / size : 0.0;
  // Settled if the response stayed in the band for the last part of the step.
  s.settling_time_s = (last_outside_t_ + dt_ < t_s) ? last_outside_t_ + dt_ - s.t_start_s : -1.0;
  ++n_steps_;
  in_step_ = false;
}

void RunSummary::finish(double t_end_s) {
  if (in_step_) close_step(t_end_s);
}

double RunSummary::rms_error() const { return counted_ ? std::sqrt(sum_sq_ / static_cast<double>(counted_)) : 0.0; }

namespace {
std::string num(double v) { return json_number(v); }
}  // namespace

std::string RunSummary::to_json(const Extra& x) const {
  std::string j = "{\n";
  j += "  \"ticks\": " + std::to_string(ticks_) + ",\n";
  j += "  \"simulated_s\": " + num(x.simulated_s) + ",\n";
  j += "  \"wall_time_s\": " + num(x.wall_time_s) + ",\n";
  j += "  \"dropped_records\": " + std::to_string(x.dropped_records) + ",\n";
  j += "  \"warmup_s\": " + num(config_.warmup_s) + ",\n";
  j += "  \"rms_error\": " + num(rms_error()) + ",\n";
  j += "  \"iae\": " + num(iae_) + ",\n";
  j += "  \"max_abs_error\": " + num(max_abs_) + ",\n";
  j += "  \"saturated_fraction\": " + num(saturated_fraction()) + ",\n";
  j += "  \"u_step_rms\": " + num(u_step_rms()) + ",\n";
  j += "  \"steps_seen\": " + std::to_string(steps_seen_) + ",\n";
  j += "  \"steps\": [";
  for (int i = 0; i < n_steps_; ++i) {
    const auto& s = steps_[static_cast<std::size_t>(i)];
    j += std::string(i ? "," : "") + "\n    {\"t_s\": " + num(s.t_start_s) + ", \"from\": " + num(s.r_from) +
         ", \"to\": " + num(s.r_to) + ", \"overshoot_pct\": " + num(s.overshoot_pct) +
         ", \"settling_time_s\": " + (s.settling_time_s < 0 ? std::string("null") : num(s.settling_time_s)) + "}";
  }
  j += n_steps_ ? "\n  ],\n" : "],\n";
  if (x.latency) {
    const LatencyHistogram& h = *x.latency;
    j += "  \"wake_up_latency_us\": {\"samples\": " + std::to_string(h.samples()) + ", \"mean\": " +
         num(h.mean_ns() / 1000.0) + ", \"p50\": " + std::to_string(h.percentile_us(0.5)) + ", \"p99\": " +
         std::to_string(h.percentile_us(0.99)) + ", \"p99_9\": " + std::to_string(h.percentile_us(0.999)) +
         ", \"max\": " + num(static_cast<double>(h.max_ns()) / 1000.0) + ", \"overruns\": " +
         std::to_string(x.overruns) + "},\n";
  }
  if (x.supervisor) j += "  \"supervisor\": " + x.supervisor->to_json() + ",\n";
  j += "  \"parameter_ranges\": [";
  for (int i = 0; i < n_theta_; ++i)
    j += std::string(i ? ", " : "") + "[" + num(theta_min(i)) + ", " + num(theta_max(i)) + "]";
  j += "]\n}\n";
  return j;
}

std::string RunSummary::to_text(const Extra& x) const {
  char b[512];
  std::snprintf(b, sizeof b,
                "ticks %llu (%.3f s simulated, %.3f s wall), dropped log records %llu\n"
                "e_c after %.3g s warm-up: RMS %.6g, IAE %.6g, max |e_c| %.6g; saturated %.2f %% of ticks; "
                "RMS u step %.4g per tick\n",
                static_cast<unsigned long long>(ticks_), x.simulated_s, x.wall_time_s,
                static_cast<unsigned long long>(x.dropped_records), config_.warmup_s, rms_error(), iae_, max_abs_,
                100.0 * saturated_fraction(), u_step_rms());
  std::string t = b;
  if (x.latency) {
    const LatencyHistogram& h = *x.latency;
    std::snprintf(b, sizeof b,
                  "wake-up latency: mean %.2f us, p50 < %lld us, p99 < %lld us, p99.9 < %lld us, max %.2f us; "
                  "overruns %lld\n",
                  h.mean_ns() / 1000.0, static_cast<long long>(h.percentile_us(0.5) + 1),
                  static_cast<long long>(h.percentile_us(0.99) + 1), static_cast<long long>(h.percentile_us(0.999) + 1),
                  static_cast<double>(h.max_ns()) / 1000.0, static_cast<long long>(x.overruns));
    t += b;
  }
  if (x.supervisor) t += x.supervisor->to_text();
  for (int i = 0; i < n_steps_; ++i) {
    const auto& s = steps_[static_cast<std::size_t>(i)];
    std::snprintf(b, sizeof b, "step %d at %.3f s: %.6g -> %.6g, overshoot %.2f %%, settling %s\n", i + 1, s.t_start_s,
                  s.r_from, s.r_to, s.overshoot_pct,
                  s.settling_time_s < 0 ? "not settled" : (std::to_string(s.settling_time_s) + " s").c_str());
    t += b;
  }
  return t;
}

}  // namespace cmracd::daemon
