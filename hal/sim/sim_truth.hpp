#pragma once
// The truth boundary. A SimDriver knows the plant's true output and true
// parameters; a controller must not. They are therefore not part of the
// HalDriver interface: the loop and the controllers hold a HalDriver& and
// see only the measured channels (with noise, quantization, faults, as on
// the bench). Only code that holds the concrete SimDriver (the daemon's
// logger, tests) reads SimDriver::truth(), e.g. to log y_true next to y.
// Nothing in control/ or ident/ includes this header.
#include <cstdint>

#include "hal/sim/plant_parameters.hpp"

namespace cmracd::hal::sim {

struct SimTruth {
  std::int64_t tick = 0;  // world ticks since the first read
  double time_s = 0.0;    // tick * period_s, since the first read
  // The input chain that drove the plant into this tick (plant input units
  // except u_raw): the write happens after the read, so this tick's command
  // shows up in the next tick's record.
  double u_raw = 0.0;       // what the actuator channel holds (V, mA)
  double u_command = 0.0;   // u_raw through the actuator's transducer
  double u_actuator = 0.0;  // after the actuator model
  double u_plant = 0.0;     // after the input delay: the plant's input
  double y_true = 0.0;      // plant output at this tick, engineering units, offset included
  double y_sensor_raw = 0.0;  // the sensor model's output, before any fault
  PlantParameters parameters{};  // in effect for the step from this tick on
  PlantTruth plant{};            // true model and state of the plant at this tick
  std::uint32_t active_faults = 0;     // fault_bit() mask
  // The hardware-watchdog output as an external relay sees it.
  std::uint64_t watchdog_toggles = 0;
  std::int64_t watchdog_last_toggle_tick = -1;
  double stalled_s = 0.0;              // total time the `stall` faults slept
  std::uint64_t catch_up_slips = 0;    // ticks the world skipped (read() came too late)
  std::uint64_t clock_regressions = 0; // reads with t earlier than the world's time
};

}  // namespace cmracd::hal::sim
