#pragma once
// One tick, as data (DESIGN.md), in named stages:
//   read -> check inputs -> reference -> control -> output chain -> supervise
//   -> write -> telemetry
// The supervisor (daemon/supervisor/) takes part in four of them: it checks
// the inputs after the read, decides who drives before the control stage,
// checks the controller and decides the value to write after the output
// chain, and checks the write. The controller is told the value the HAL
// actually applied. Everything here is preallocated; tick() allocates
// nothing, locks nothing shared, logs nothing
// (tests/daemon/tick_allocation_test.cpp). Telemetry and supervisor events
// leave through bounded SPSC rings that drop (and count) when full.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "control/common/output_chain.hpp"
#include "control/common/prefilter.hpp"
#include "control/common/reference_program.hpp"
#include "daemon/adaptation_export.hpp"
#include "daemon/controller_slot.hpp"
#include "daemon/operator/loop_port.hpp"
#include "daemon/run_summary.hpp"
#include "daemon/spsc_ring.hpp"
#include "daemon/supervisor/supervisor.hpp"
#include "daemon/telemetry_record.hpp"
#include "hal/hal_driver.hpp"

namespace cmracd::hal::sim {
struct SimTruth;
}

namespace cmracd::daemon {

struct PipelineConfig {
  double period_s = 1.0;
  std::size_t measured_input = 0;             // HAL input index of y
  std::size_t actuator_output = 0;            // HAL output index of u
  std::optional<std::size_t> speed_input;     // HAL input of the shaft speed (propeller law)
  std::optional<std::size_t> watchdog_output; // HAL output of the hardware-watchdog toggle
  control::ReferenceProgramConfig program{};
  control::PrefilterConfig prefilter{};
  control::OutputChainConfig output{};
  double safe_output = 0.0;  // engineering units: the actuator channel's safe value
  int log_decimation = 1;    // push every n-th tick into the log ring
  // Wait for room in the log ring instead of dropping. Only for the virtual
  // clock, where no deadline exists and a tuning run's log should be whole;
  // the real-time loop never waits (DESIGN.md).
  bool lossless_log = false;
  // ... unless this is raised: a stop request ends the wait (a stalled log
  // reader must not keep SIGTERM from stopping a virtual-clock run).
  const std::atomic<bool>* stop = nullptr;
  SummaryConfig summary{};
  supervisor::SupervisorConfig supervisor{};
  supervisor::Bindings bindings{};  // resolved against the driver (bench_factory.cpp)
};

class TickPipeline {
 public:
  // The HAL must be active. `fallback` (may be null) is the controller the
  // supervisor hands a control fault to. `truth` (sim only) is read for
  // logging y_true and never reaches a controller. `log` and `events` may be null.
  TickPipeline(const PipelineConfig& config, hal::HalDriver& hal, ControllerSlot& controller, ControllerSlot* fallback,
               SpscRing<TelemetryRecord>* log, SpscRing<supervisor::Event>* events, const hal::sim::SimTruth* truth);

  // Tick k at t = k * period; `missed`: deadlines the loop skipped just before
  // it (the time since the last tick is (missed + 1) periods).
  void tick(std::int64_t k, std::int64_t missed = 0);
  // The orderly stop at tick number k (after the loop): disarm, write the
  // safe value, and log that row (waiting up to `log_wait_s` for room in the
  // ring: the loop is over, no deadline is left to protect). Returns the
  // write's status; the driver's deactivate() confirms delivery after it.
  hal::HalStatus stop(std::int64_t k, double log_wait_s);
  // One tick of the stop's ramp (supervisor.stop: ramp), before stop():
  // disarmed, the applied value moves towards the safe value by the
  // supervisor's ramp rate; the row is logged. True once it is there.
  bool ramp_to_safe(std::int64_t k);
  // monotonic_ns() when stop() wrote the safe value; 0 before it.
  std::int64_t stop_written_at_ns() const { return stop_written_at_ns_; }

  const RunSummary& summary() const { return summary_; }
  RunSummary& summary() { return summary_; }
  // Ticks with any fault active.
  std::uint64_t fault_ticks() const { return fault_ticks_; }
  const TelemetryRecord& last_record() const { return record_; }

  // The operator interface (daemon/tick_operator.cpp). Attached before the
  // first tick; both may be null. Commands are applied at the start of each
  // tick; the status is published by publish_status() after it.
  // `save_period_ticks` (0: never) offers the adapted state to `exports`
  // periodically; SaveParameters offers it at once.
  void attach_operator(op::LoopPort* port, AdaptationExport* exports, std::int64_t save_period_ticks);
  void publish_status(const op::TimingFigures& timing);
  // The run should end at this tick boundary (an accepted reload).
  bool end_requested() const { return end_requested_; }
  bool has_operator() const { return port_ != nullptr; }
  // The controller the operator selected (0: the profile's, 1: supervisor.fallback).
  const ControllerSlot& selected_controller() const { return *selected_; }
  const supervisor::Supervisor& supervisor() const { return supervisor_; }
  supervisor::Supervisor& supervisor() { return supervisor_; }

 private:
  struct Commanded {
    double u_command = 0.0;
    control::ConditionedOutput conditioned{};
    supervisor::Drive drove = supervisor::Drive::none;
  };
  // The control and output-chain stages with the controller the plan names.
  Commanded control(const supervisor::Plan& plan, const supervisor::InputVerdict& in, double r);
  void write(double t, double dt, double u);
  void disarm_for_stop();  // the orderly stop's disarm, only where the supervisor allows it
  // Operator commands (daemon/tick_operator.cpp).
  void apply_operator_commands(std::int64_t k, double y);
  bool apply(const op::LoopCommand& c, double y, op::LoopReply& reply);
  double operator_setpoint(double program_setpoint, double dt);
  void record(double t, double r, double y, const Commanded& c, bool usable);

  PipelineConfig config_;
  hal::HalDriver& hal_;
  ControllerSlot& controller_;
  ControllerSlot* fallback_;
  SpscRing<TelemetryRecord>* log_;
  const hal::sim::SimTruth* truth_;
  supervisor::Supervisor supervisor_;
  std::int64_t stop_written_at_ns_ = 0;
  control::Prefilter prefilter_;
  control::Prefilter::State prefilter_state_{};
  control::ReferenceProgramState program_state_{};
  control::OutputChainState output_state_{};
  double u_applied_prev_ = 0.0;  // the last value the driver confirmed it applied
  bool limited_prev_ = false;
  bool started_ = false;
  std::uint64_t fault_ticks_ = 0;
  TelemetryRecord record_{};
  // The operator's part (all preallocated; plain values).
  ControllerSlot* selected_ = nullptr;  // the profile's controller or, switched, the fallback
  op::LoopPort* port_ = nullptr;
  AdaptationExport* exports_ = nullptr;
  std::int64_t save_period_ticks_ = 0;
  bool save_requested_ = false;
  bool frozen_ = false;
  bool end_requested_ = false;
  struct OperatorSetpoint {
    bool active = false;
    double value = 0.0, target = 0.0, rate_per_s = 0.0;  // rate 0: a step
  } operator_sp_;
  double program_t0_ = 0.0;  // a program set by the operator runs from its own t = 0
  double setpoint_ = 0.0;    // this tick's set-point, before the prefilter
  std::uint64_t commands_applied_ = 0, commands_refused_ = 0;
  std::int64_t k_ = 0;
  int driving_ = 0;  // 0 none, 1 the selected controller, 2 the fallback (this tick)
  SpscRing<supervisor::Event>* events_ = nullptr;
  RunSummary summary_;
};

}  // namespace cmracd::daemon
