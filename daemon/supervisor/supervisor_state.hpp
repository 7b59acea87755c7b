#pragma once
// The supervisor's states (docs/supervisor.md has the transition table).
// The numbers are logged in the `supervisor_state` column: append only.
#include <cstdint>

namespace cmracd::daemon::supervisor {

enum class State : std::uint8_t {
  init = 0,     // before the first tick
  ready = 1,    // disarmed: actuator at the safe value, controller not driving
  running = 2,  // the controller (or, after a control fault, the fallback) drives
  hold = 3,     // operator hold: output held, adaptation frozen
  tripped = 4,  // a self-clearing fault's reaction is in force; back to running when it clears
  fault = 5,    // latched: reaction in force until acknowledged (then ready)
};

const char* to_string(State s);

// What an operator (or the profile's scripted event list) can ask for.
enum class Command : std::uint8_t { arm, disarm, hold, resume, acknowledge };

const char* to_string(Command c);

// How a fault is answered (per detector, in the profile).
enum class Reaction : std::uint8_t {
  safe,      // the safe value at once
  ramp,      // from the applied value to the safe value at supervisor.ramp_rate_per_s
  fallback,  // control faults only: the fallback controller takes over bumplessly
};

const char* to_string(Reaction r);

}  // namespace cmracd::daemon::supervisor
