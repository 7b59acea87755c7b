#include "daemon/tick_pipeline.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

#include "daemon/monotonic_ns.hpp"
#include "hal/sim/sim_truth.hpp"

namespace cmracd::daemon {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The supervisor's view of this loop: what the profile named (config.bindings:
// e-stop, plant limits, watchdog) plus what the driver, the output chain and
// the controllers say.
supervisor::Bindings bind(const PipelineConfig& c, const hal::HalDriver& hal, const ControllerSlot& controller,
                          const ControllerSlot* fallback) {
  if (c.measured_input >= hal.input_count()) throw std::invalid_argument("measured input channel out of range");
  supervisor::Bindings b = c.bindings;
  b.period_s = c.period_s;
  b.measured_input = c.measured_input;
  const hal::LinearScaling& ys = hal.input_config(c.measured_input).scaling;
  b.y_low = ys.eng_low();
  b.y_high = ys.eng_high();
  b.u_min = c.output.u_min;
  b.u_max = c.output.u_max;
  b.safe_output = c.safe_output;
  b.law_refill_ticks = static_cast<int>(controller.refill_ticks());
  b.has_fallback = fallback != nullptr;
  return b;
}
}  // namespace

TickPipeline::TickPipeline(const PipelineConfig& config, hal::HalDriver& hal, ControllerSlot& controller,
                           ControllerSlot* fallback, SpscRing<TelemetryRecord>* log,
                           SpscRing<supervisor::Event>* events, const hal::sim::SimTruth* truth)
    : config_(config),
      hal_(hal),
      controller_(controller),
      fallback_(fallback),
      log_(log),
      truth_(truth),
      supervisor_(config.supervisor, bind(config, hal, controller, fallback), events),
      prefilter_(config.prefilter),
      program_state_(control::initial_state(config.program)),
      summary_(config.summary) {
  config_.program.validate();
  config_.output.validate();
  if (config_.log_decimation < 1) throw std::invalid_argument("log decimation must be >= 1");
  if (config_.measured_input >= hal.input_count()) throw std::invalid_argument("measured input channel out of range");
  if (config_.actuator_output >= hal.output_count()) throw std::invalid_argument("actuator output channel out of range");
  output_state_.u_prev = config_.safe_output;
  u_applied_prev_ = config_.safe_output;
  selected_ = &controller_;
  events_ = events;
  record_.r = record_.y = kNaN;  // a stop before the first tick logs no made-up measurement
}

TickPipeline::Commanded TickPipeline::control(const supervisor::Plan& plan, const supervisor::InputVerdict& in,
                                              double r) {
  Commanded c;
  ControllerSlot& law = plan.drive == supervisor::Drive::fallback ? *fallback_ : *selected_;
  if (plan.reseat) {
    // Re-seated at the operating point: the applied value and the measured
    // output (docs/supervisor.md, "Re-entry"); the rate limit goes on from there.
    if (plan.reset)
      law.reset(in.y, u_applied_prev_, r);
    else
      law.resume(in.y, u_applied_prev_, in.y);  // in equilibrium at y: y_m(t) = y(t), as the reference restarts there
    output_state_.u_prev = u_applied_prev_;
    supervisor_.reseated();
  }
  const control::ControlInput ci{r, in.y, u_applied_prev_, limited_prev_, plan.adapt, !frozen_};
  c.u_command = law.step(ci);
  c.conditioned = control::condition(config_.output, output_state_, c.u_command);
  c.drove = plan.drive;
  return c;
}

void TickPipeline::write(double t, double dt, double u) {
  hal_.set_output(config_.actuator_output, u);
  if (config_.watchdog_output) hal_.set_output(*config_.watchdog_output, supervisor_.watchdog_level());
  const hal::HalStatus ws = hal_.write(t, dt);
  if (supervisor_.check_write(ws, hal_.output(config_.actuator_output))) {
    // Refused: the fault is latched and the safe value goes out again now,
    // with the watchdog output no longer toggling (the relay's cue).
    hal_.set_output(config_.actuator_output, config_.safe_output);
    if (config_.watchdog_output) hal_.set_output(*config_.watchdog_output, supervisor_.watchdog_level());
    (void)hal_.write(t, dt);  // its result is the next tick's concern: the fault stays latched
  }
  const hal::OutputRecord& out = hal_.output(config_.actuator_output);
  // A refused write left the actuator where it was: the last confirmed value.
  if (out.status != hal::ChannelStatus::fault) u_applied_prev_ = out.applied;
}

void TickPipeline::tick(std::int64_t k, std::int64_t missed) {
  const double t = static_cast<double>(k) * config_.period_s;
  const double dt = static_cast<double>(missed + 1) * config_.period_s;
  k_ = k;
  supervisor_.begin_tick(k, t, missed);

  // read -> check inputs
  const std::uint64_t failures_before = hal_.counters().transfer_failures;
  const hal::HalStatus status = hal_.read(t, dt);
  const bool transfer_failed = hal_.counters().transfer_failures != failures_before;
  const supervisor::InputVerdict in = supervisor_.check_inputs(hal_, status, transfer_failed);
  // The operator's commands, at this tick boundary (after the read: a
  // set-point ramp starts from the present measurement's tick).
  if (port_) apply_operator_commands(k, in.y);

  // reference
  supervisor::Plan plan = supervisor_.plan();
  if (frozen_) plan.adapt = false;
  const double speed = config_.speed_input ? hal_.input(*config_.speed_input).value : 0.0;
  double setpoint = control::program_value(config_.program, program_state_, t - program_t0_, speed);
  if (operator_sp_.active) setpoint = operator_setpoint(setpoint, dt);
  setpoint_ = setpoint;
  if (!started_) {
    prefilter_state_ = prefilter_.steady_state(setpoint);
    started_ = true;
  } else if (plan.reseat && !plan.reset && in.usable) {
    // Re-entry: the reference restarts from where the plant is and moves to
    // the set-point through the prefilter, so that y_m starts at y too.
    prefilter_state_ = prefilter_.steady_state(in.y);
  }
  const double r = prefilter_.step(prefilter_state_, setpoint);

  // control -> output chain -> supervise
  Commanded c{kNaN, {}, supervisor::Drive::none};
  if (plan.drive != supervisor::Drive::none && in.usable) c = control(plan, in, r);
  supervisor_.check_control(selected_->telemetry(), c.u_command, c.conditioned, c.drove);
  // A control fault raised just now may hand the actuator to the fallback in this very tick.
  supervisor::Plan after = supervisor_.plan();
  if (frozen_) after.adapt = false;
  if (after.drive == supervisor::Drive::fallback && c.drove != supervisor::Drive::fallback && in.usable)
    c = control(after, in, r);
  const bool drove = c.drove != supervisor::Drive::none;
  driving_ = static_cast<int>(c.drove);
  const double u = supervisor_.output(drove ? c.conditioned.u : kNaN, u_applied_prev_, dt);
  output_state_.u_prev = u;
  limited_prev_ = !drove || c.conditioned.limited() || supervisor_.overriding_command() || u != c.conditioned.u;

  // write
  write(t, dt, u);

  // telemetry
  if (supervisor_.active_faults() != 0) ++fault_ticks_;
  record(t, r, in.y, c, in.usable);
  const auto& tm = selected_->telemetry();
  summary_.add(t, setpoint, in.y, record_.e_c, c.conditioned.limited(), tm.theta.data(), tm.n_theta);
  summary_.add_actuation(t, record_.u);
  if (c.drove == supervisor::Drive::primary) {
    summary_.add_indirect(tm.indirect);
    if (tm.flags & control::kPlantChangeDetected) summary_.add_plant_change(t);
  }
  if (exports_ && (save_requested_ || (save_period_ticks_ > 0 && k > 0 && k % save_period_ticks_ == 0)))
    save_requested_ = !exports_->offer(controller_, static_cast<std::uint64_t>(k)) && save_requested_;
  if (log_ && k % config_.log_decimation == 0) {
    if (config_.lossless_log)
      while (log_->full() && !(config_.stop && config_.stop->load(std::memory_order_relaxed))) std::this_thread::yield();
    log_->try_push(record_);
  }
}

void TickPipeline::record(double t, double r, double y, const Commanded& c, bool usable) {
  record_.t_s = t;
  record_.r = r;
  record_.y = y;
  record_.u = hal_.output(config_.actuator_output).applied;
  record_.y_true = truth_ ? truth_->y_true : kNaN;
  fill_from_controller(record_, selected_->telemetry());
  if (c.drove == supervisor::Drive::fallback) record_.u_command = c.u_command;
  if (!usable) record_.e_c = kNaN;
  record_.saturated = c.conditioned.saturated;
  record_.rate_limited = c.conditioned.rate_limited;
  record_.supervisor_state = static_cast<std::uint32_t>(supervisor_.state());
  record_.active_faults = supervisor_.active_faults();
}

void TickPipeline::disarm_for_stop() {
  const supervisor::State s = supervisor_.state();
  if (s == supervisor::State::running || s == supervisor::State::hold || s == supervisor::State::tripped)
    (void)supervisor_.command(supervisor::Command::disarm);  // READY is already; FAULT stays FAULT, which is as safe
}

bool TickPipeline::ramp_to_safe(std::int64_t k) {
  const double t = static_cast<double>(k) * config_.period_s;
  const double dt = config_.period_s;
  disarm_for_stop();
  const double safe = config_.safe_output;
  const double from = u_applied_prev_;
  if (from == safe || !std::isfinite(from)) return true;
  (void)hal_.read(t, dt);  // the log goes on showing the plant
  const double step = supervisor_.ramp_rate() * dt;
  const double u = std::fabs(safe - from) <= step ? safe : from + std::copysign(step, safe - from);
  write(t, dt, u);
  record(t, record_.r, hal_.input(config_.measured_input).value, Commanded{kNaN, {}, supervisor::Drive::none}, false);
  record_.e_c = kNaN;
  if (log_) (void)log_->try_push(record_);
  return u_applied_prev_ == safe || u_applied_prev_ == from;  // there, or the actuator does not follow (stop trying)
}

hal::HalStatus TickPipeline::stop(std::int64_t k, double log_wait_s) {
  const double t = static_cast<double>(k) * config_.period_s;
  disarm_for_stop();
  hal_.set_output(config_.actuator_output, config_.safe_output);
  if (config_.watchdog_output) hal_.set_output(*config_.watchdog_output, supervisor_.watchdog_level());
  const hal::HalStatus ws = hal_.write(t, config_.period_s);
  stop_written_at_ns_ = monotonic_ns();
  // The last row: what the loop left the actuator at, with y as last read.
  record(t, record_.r, record_.y, Commanded{kNaN, {}, supervisor::Drive::none}, false);
  record_.e_c = kNaN;
  if (log_) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(log_wait_s);
    while (log_->full() && std::chrono::steady_clock::now() < give_up) std::this_thread::yield();
    (void)log_->try_push(record_);  // a full ring counts the drop: the summary reports it
  }
  return ws;
}

}  // namespace cmracd::daemon
