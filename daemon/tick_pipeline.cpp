#include "daemon/tick_pipeline.hpp"

#include <cmath>
#include <thread>

#include "hal/sim/sim_truth.hpp"

namespace cmracd::daemon {

TickPipeline::TickPipeline(const PipelineConfig& config, hal::HalDriver& hal, ControllerSlot& controller,
                           SpscRing<TelemetryRecord>* log, const hal::sim::SimTruth* truth)
    : config_(config),
      hal_(hal),
      controller_(controller),
      log_(log),
      truth_(truth),
      prefilter_(config.prefilter),
      program_state_(control::initial_state(config.program)),
      summary_(config.summary) {
  config_.program.validate();
  config_.output.validate();
  if (config_.log_decimation < 1) throw std::invalid_argument("log decimation must be >= 1");
  if (config_.measured_input >= hal.input_count()) throw std::invalid_argument("measured input channel out of range");
  if (config_.actuator_output >= hal.output_count()) throw std::invalid_argument("actuator output channel out of range");
  output_state_.u_prev = config_.safe_output;
}

void TickPipeline::tick(std::int64_t k) {
  const double dt = config_.period_s;
  const double t = static_cast<double>(k) * dt;
  const hal::HalStatus status = hal_.read(t, dt);
  const hal::InputReading& y_in = hal_.input(config_.measured_input);
  const bool usable = status != hal::HalStatus::fault && status != hal::HalStatus::inactive &&
                      y_in.status == hal::ChannelStatus::fresh && !y_in.out_of_range && std::isfinite(y_in.value);

  const double speed = config_.speed_input ? hal_.input(*config_.speed_input).value : 0.0;
  const double setpoint = control::program_value(config_.program, program_state_, t, speed);
  if (!started_) {
    // Bumpless start: prefilter and controller at the first measured state.
    prefilter_state_ = prefilter_.steady_state(setpoint);
    controller_.reset(usable ? y_in.value : setpoint, output_state_.u_prev, setpoint);
    started_ = true;
  }
  const double r = prefilter_.step(prefilter_state_, setpoint);

  double u = config_.safe_output;
  control::ConditionedOutput conditioned{};
  if (usable) {
    const control::ControlInput in{r, y_in.value, output_state_.u_prev, limited_prev_, true};
    const double u_cmd = controller_.step(in);
    conditioned = control::condition(config_.output, output_state_, u_cmd);
    u = conditioned.u;
    record_.supervisor_state = kRunning;
  } else {
    // The measurement cannot be trusted: the safe value now, this tick.
    ++fault_ticks_;
    output_state_.u_prev = u;
    conditioned.u = u;
    record_.supervisor_state = kMeasurementFault;
  }
  limited_prev_ = conditioned.limited();
  hal_.set_output(config_.actuator_output, u);
  hal_.write(t, dt);

  record_.t_s = t;
  record_.r = r;
  record_.y = y_in.value;
  record_.u = hal_.output(config_.actuator_output).applied;
  record_.y_true = truth_ ? truth_->y_true : std::numeric_limits<double>::quiet_NaN();
  fill_from_controller(record_, controller_.telemetry());
  if (!usable) record_.e_c = std::numeric_limits<double>::quiet_NaN();
  record_.saturated = conditioned.saturated;
  record_.rate_limited = conditioned.rate_limited;
  const auto& tm = controller_.telemetry();
  summary_.add(t, setpoint, y_in.value, record_.e_c, conditioned.limited(), tm.theta.data(), tm.n_theta);
  summary_.add_actuation(t, record_.u);
  if (log_ && k % config_.log_decimation == 0) {
    if (config_.lossless_log)
      while (log_->full()) std::this_thread::yield();
    log_->try_push(record_);
  }
}

}  // namespace cmracd::daemon
