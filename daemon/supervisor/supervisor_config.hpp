#pragma once
// The supervisor's configuration: plain structs, filled by config/ from the
// profile's `supervisor:` section (docs/supervisor.md, docs/configuration.md).
// Every detector has the same response block; its thresholds are its own.
// Defaults are chosen for both shipped benches: persistences that are not
// given in the profile are given in ticks, which scale with the loop period
// as the two benches' plants do (heater: 0.25 s and 30 s; brake: 1 ms and
// 0.1 s), and thresholds are fractions of the measured channel's span.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "daemon/supervisor/supervisor_state.hpp"

namespace cmracd::daemon::supervisor {

inline constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

// How a detector answers once its condition has held for its persistence.
struct Response {
  bool enabled = true;
  // The condition must hold this long before the fault is raised; NaN: the
  // detector's default number of ticks.
  double persistence_s = kUnset;
  bool latched = true;  // false: self-clearing (back to running once the condition is gone)
  Reaction reaction = Reaction::safe;
};

struct MeasurementLostSettings {
  Response response{true, 0.0, false, Reaction::safe};
};

struct MeasurementRangeSettings {
  double margin_fraction = 0.05;  // beyond [low, high] of the channel by this fraction of its span
  Response response{true, 0.0, false, Reaction::safe};
};

struct MeasurementRateSettings {
  // |dy/dt| limit, engineering units per second; NaN: 20 % of the span per tick.
  double max_rate_per_s = kUnset;
  Response response{true, 0.0, true, Reaction::safe};
};

struct MeasurementStuckSettings {
  double window_s = kUnset;         // NaN: 1000 ticks
  double min_std_fraction = 1e-6;   // y's standard deviation over the window below this x span: frozen
  double actuator_move_fraction = 0.01;  // ... while u moved more than this x the output range
  Response response{true, 0.0, true, Reaction::safe};
};

struct ControlNonfiniteSettings {
  Response response{true, 0.0, true, Reaction::ramp};
};

struct ControlPinnedSettings {
  Response response{true, kUnset, true, Reaction::ramp};  // NaN: 20000 ticks
};

struct ControlIdentifierSettings {
  Response response{true, kUnset, true, Reaction::ramp};  // NaN: 20000 ticks
};

struct ControlTrackingSettings {
  double band_fraction = 0.2;  // |y - y_m| beyond this x the measured span
  Response response{true, kUnset, true, Reaction::ramp};  // NaN: 2000 ticks
};

struct ControlLatchSettings {
  double min_error_fraction = 0.05;  // only an error larger than this x span can be a latch-up
  double shrink_fraction = 0.1;      // per persistence the error must shrink, or y move towards y_m, by this fraction of it
  Response response{true, kUnset, true, Reaction::ramp};  // NaN: 200 ticks
};

struct OverrunSettings {
  int max_consecutive = 3;      // this many overrun ticks in a row
  int max_in_window = 10;       // or this many ...
  int window_ticks = 1000;      // ... within this many ticks
  Response response{true, 0.0, true, Reaction::safe};
};

struct HalReadSettings {
  Response response{true, 0.0, false, Reaction::safe};
};

struct HalWriteSettings {
  Response response{true, 0.0, true, Reaction::safe};
};

struct EstopSettings {
  std::string channel;       // an input channel; empty: no e-stop input
  bool active_low = true;    // pressed (or wire broken) reads low
  double threshold = 0.5;    // engineering units between released and pressed
  Response response{true, 0.0, true, Reaction::safe};
};

struct PlantLimitSettings {
  std::string channel;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  Response response{true, 0.0, true, Reaction::safe};
};

struct WatchdogSettings {
  std::string channel;          // an output channel; empty: no hardware-watchdog output
  double toggle_period_s = kUnset;  // NaN: every tick
  double low = 0.0, high = 1.0;     // engineering values of the two levels
};

struct ScriptedCommand {
  double t_s = 0.0;
  Command command = Command::arm;
};

inline constexpr std::size_t kMaxPlantLimits = 8;
inline constexpr std::size_t kMaxScriptedCommands = 64;

struct SupervisorConfig {
  bool auto_arm = true;  // arm at the first tick (sim, CI); false: wait for an arm command
  // Safe-value ramp of the `ramp` reaction; NaN: the output range per second.
  double ramp_rate_per_s = kUnset;
  // The orderly stop: the safe value at once (false), or a ramp to it at
  // ramp_rate_per_s, tick by tick, before the final write (true).
  bool stop_ramp = false;
  // A self-clearing fault's condition must have been absent this long; NaN: 10 ticks.
  double clear_s = kUnset;
  // Re-entry (arm, resume, recovery): the command is blended from the applied
  // value to the controller's over this time; NaN: 200 ticks (at least 1).
  double reentry_ramp_s = kUnset;
  // Adaptation stays frozen this many ticks after re-entry, so that the
  // regressors hold only fresh samples; -1: the law's own need (controller slot).
  int refill_ticks = -1;

  MeasurementLostSettings measurement_lost;
  MeasurementRangeSettings measurement_range;
  MeasurementRateSettings measurement_rate;
  MeasurementStuckSettings measurement_stuck;
  ControlNonfiniteSettings control_nonfinite;
  ControlPinnedSettings control_pinned;
  ControlIdentifierSettings control_identifier;
  ControlTrackingSettings control_tracking;
  ControlLatchSettings control_latch;
  OverrunSettings overrun;
  HalReadSettings hal_read;
  HalWriteSettings hal_write;
  EstopSettings estop;
  std::vector<PlantLimitSettings> plant_limits;
  WatchdogSettings watchdog;
  std::vector<ScriptedCommand> commands;  // sorted by t_s at configure time
};

}  // namespace cmracd::daemon::supervisor
