// The spellings of the supervisor's enums: in the profile (supervisor
// section), in the summary and in docs/supervisor.md.
#include "daemon/supervisor/fault_class.hpp"
#include "daemon/supervisor/supervisor_event.hpp"
#include "daemon/supervisor/supervisor_state.hpp"

namespace cmracd::daemon::supervisor {

const char* to_string(FaultClass c) {
  switch (c) {
    case FaultClass::measurement_lost: return "measurement_lost";
    case FaultClass::measurement_range: return "measurement_range";
    case FaultClass::measurement_rate: return "measurement_rate";
    case FaultClass::measurement_stuck: return "measurement_stuck";
    case FaultClass::control_nonfinite: return "control_nonfinite";
    case FaultClass::control_pinned: return "control_pinned";
    case FaultClass::control_identifier: return "control_identifier";
    case FaultClass::control_tracking: return "control_tracking";
    case FaultClass::control_latch: return "control_latch";
    case FaultClass::timing_overrun: return "overrun";
    case FaultClass::hal_read: return "hal_read";
    case FaultClass::hal_write: return "hal_write";
    case FaultClass::operator_estop: return "estop";
    case FaultClass::plant_limit: return "plant_limit";
  }
  return "?";
}

const char* to_string(State s) {
  switch (s) {
    case State::init: return "INIT";
    case State::ready: return "READY";
    case State::running: return "RUNNING";
    case State::hold: return "HOLD";
    case State::tripped: return "TRIPPED";
    case State::fault: return "FAULT";
  }
  return "?";
}

const char* to_string(Command c) {
  switch (c) {
    case Command::arm: return "arm";
    case Command::disarm: return "disarm";
    case Command::hold: return "hold";
    case Command::resume: return "resume";
    case Command::acknowledge: return "acknowledge";
  }
  return "?";
}

const char* to_string(Reaction r) {
  switch (r) {
    case Reaction::safe: return "safe";
    case Reaction::ramp: return "ramp";
    case Reaction::fallback: return "fallback";
  }
  return "?";
}

const char* to_string(EventKind k) {
  switch (k) {
    case EventKind::transition: return "transition";
    case EventKind::fault_raised: return "fault";
    case EventKind::fault_cleared: return "cleared";
    case EventKind::command_applied: return "command";
    case EventKind::command_refused: return "command_refused";
  }
  return "?";
}

}  // namespace cmracd::daemon::supervisor
