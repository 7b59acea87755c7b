#pragma once
// HAL channels and their scalings from YAML, shared by the sim and the null
// driver's sections (docs/configuration_hal.md, "Channels" and "Scaling").
//
// A scaling is one mapping whose `kind` picks one of the LinearScaling forms
// hal/ offers (default `linear`: the four range ends as keys), plus
// `tolerance_raw` for every kind:
//   scaling: {raw_min: 4, raw_max: 20, eng_min: 0, eng_max: 100}
//   scaling: {kind: load_cell_0_10v, full_scale_nm: 5000, tolerance_raw: 0.1}
// A scaling is always given whole: it replaces a preset's scaling, it is
// never merged with it (a load-cell map with a preset's raw_min would be a
// third map nobody wrote).
#include <string>
#include <vector>

#include <ostream>

#include "config/key_table.hpp"
#include "config/yaml_section.hpp"
#include "hal/channel.hpp"

namespace cmracd::config {

// The scaling kinds, in the order the docs list them.
const std::vector<std::string>& scaling_kinds();

// Reads and finishes a scaling mapping.
hal::LinearScaling parse_scaling(const YamlSection& s);

// A channel's own keys (name, scaling, stale_timeout_s / safe_value), to
// merge into the mapping that holds the channel (a null input adds `value`,
// a CAN channel `frame`). Read over a preset's channel (Over::preset) every
// key keeps the preset's value; without one, name and scaling are required.
const KeyTable<hal::InputChannelConfig>& input_channel_keys();
const KeyTable<hal::OutputChannelConfig>& output_channel_keys();

// "scaling: {raw_min: .., raw_max: .., eng_min: .., eng_max: .., tolerance_raw: ..}"
// at `indent`: every kind resolved to its linear form, which reads back the same.
void write_scaling(std::ostream& os, const std::string& key, const hal::LinearScaling& s, int indent);

}  // namespace cmracd::config
