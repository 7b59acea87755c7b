#pragma once
// What the loop publishes after every tick for GetStatus, Watch and
// GetTiming (daemon/operator/): plain numbers only; the names that go with
// them (parameters, controllers, fault classes) are fixed at start and come
// from ServiceInfo.
#include <array>
#include <cstdint>

#include "control/common/controller_io.hpp"
#include "daemon/supervisor/supervisor_state.hpp"

namespace cmracd::daemon::op {

struct TimingFigures {
  double period_s = 0.0;
  std::int64_t last_latency_ns = 0;   // wake-up latency of the last tick (real clock)
  std::int64_t max_latency_ns = 0;
  double mean_latency_ns = 0.0;
  std::int64_t overruns = 0;          // ticks that woke a period or more late
  std::int64_t skipped_ticks = 0;     // deadlines skipped
  std::int64_t last_tick_work_ns = 0; // the last tick's own run time
  std::int64_t max_tick_work_ns = 0;
};

struct StatusSnapshot {
  std::uint64_t tick = 0;
  double t_s = 0.0;
  supervisor::State state = supervisor::State::init;
  std::uint32_t active_faults = 0;   // bit per supervisor::FaultClass
  std::uint32_t latched_faults = 0;
  double setpoint = 0.0;             // the program's (or the operator's) set-point
  double setpoint_target = 0.0;      // where an operator ramp is going (= setpoint when none)
  double r = 0.0, y = 0.0, u = 0.0, e_c = 0.0;
  int controller = 0;                // the selected controller (ServiceInfo::controllers)
  int driving = 0;                   // 0 none, 1 the selected controller, 2 the supervisor's fallback
  bool frozen = false;
  bool operator_setpoint = false;    // true once SetSetpoint replaced the program
  std::uint8_t n_theta = 0, n_estimates = 0;
  std::array<double, control::kMaxTelemetryParameters> theta{};
  std::array<double, control::kMaxTelemetryParameters> estimates{};
  TimingFigures timing{};
  std::uint64_t fault_ticks = 0;
  std::uint64_t commands_applied = 0, commands_refused = 0;
  std::uint64_t log_rows_dropped = 0, events_dropped = 0;
  std::uint64_t parameters_saved = 0;  // successful saves to the state directory
};

}  // namespace cmracd::daemon::op
