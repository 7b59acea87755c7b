#pragma once
// What leaves the tick about the supervisor: one fixed-size record per state
// transition, fault raised or cleared, and command, through a bounded SPSC
// ring (never logged from the tick; a full ring drops and counts). The run's
// summary lists them; the service's logger thread will forward them.
#include <cstdint>

#include "daemon/supervisor/fault_class.hpp"
#include "daemon/supervisor/supervisor_state.hpp"

namespace cmracd::daemon::supervisor {

enum class EventKind : std::uint8_t { transition, fault_raised, fault_cleared, command_applied, command_refused };

const char* to_string(EventKind k);

struct Event {
  EventKind kind = EventKind::transition;
  std::int64_t tick = 0;
  double t_s = 0.0;
  State from = State::init;  // transition: before and after; otherwise the state at the time
  State to = State::init;
  FaultClass fault = FaultClass::measurement_lost;  // fault_raised / fault_cleared
  double value = 0.0;                               // the detector's value at the time (y, e, count, ...)
  Reaction reaction = Reaction::safe;               // fault_raised
  bool latched = false;                             // fault_raised
  Command command = Command::arm;                   // command_*
};

// Per fault class: how often raised, the first tick, the ticks it was active.
struct FaultTally {
  std::uint64_t raised[kFaultClassCount] = {};
  std::int64_t first_tick[kFaultClassCount] = {};
  double first_t_s[kFaultClassCount] = {};
  std::uint64_t active_ticks[kFaultClassCount] = {};
  std::uint64_t transitions = 0;
  std::uint64_t latched_raised = 0;  // raised faults that latch
  std::uint64_t total_raised() const {
    std::uint64_t n = 0;
    for (auto r : raised) n += r;
    return n;
  }
};

}  // namespace cmracd::daemon::supervisor
