#pragma once
// The `hal.sim:` section onto hal::sim::SimDriverConfig
// (docs/configuration_hal.md, "The simulated bench").
//
// Presets. `preset:` names one of hal/sim/bench_presets.hpp's benches; every
// key written next to it replaces that one value of the preset:
//   - mappings (plant, actuator, sensor, measurement, command) merge key by
//     key: `sensor: {white_sigma_raw: 0.01}` keeps the preset's ADC;
//   - lists (schedule, faults, lut_input/lut_output, a, b, numerator,
//     denominator) and scalings replace the preset's whole;
//   - a plant `kind` other than the preset's drops the preset's plant
//     parameters (those of another physics mean nothing for this one).
// Without a preset the base is hal/'s struct defaults (an ideal actuator and
// sensor, no schedule, no faults) and the plant and both channels must be
// given.
#include "config/key_table.hpp"
#include "config/yaml_section.hpp"
#include "hal/sim/sim_driver.hpp"

namespace cmracd::config {

// Reads and finishes `s`, then validates the result with hal/'s own rules
// (by constructing the SimDriver once) and reports any broken one at its
// YAML key. period_s: the loop's period, which is the sim's.
hal::sim::SimDriverConfig parse_sim(const YamlSection& s, double period_s);

// The section's keys (`preset` is read by parse_sim first): for
// --check-config and the docs tables.
const KeyTable<hal::sim::SimDriverConfig>& sim_keys();
const KeyTable<hal::sim::ActuatorModelConfig>& actuator_keys();
const KeyTable<hal::sim::SensorModelConfig>& sensor_keys();

}  // namespace cmracd::config
