#pragma once
// The sim's plant: from YAML (docs/configuration_hal.md, "plant"). One
// mapping: `kind` plus that kind's keys, named as the fields of the kind's
// hal::sim config struct (ArxPlantConfig, TransferFunctionPlantConfig,
// ThermalPlantConfig, WaterBrakePlantConfig). Keys of another kind are
// unknown keys.
#include "config/key_table.hpp"
#include "config/yaml_section.hpp"
#include "hal/sim/plant.hpp"

namespace cmracd::config {

// `base` (a preset's plant, or nullptr) gives `kind` and, when the kind is
// the same, every parameter not written here. A different kind starts from
// nothing: its parameters are required, as they are without a preset (a
// plant's physics has no neutral default). Reads and finishes `s`.
hal::sim::PlantConfig parse_plant(const YamlSection& s, const hal::sim::PlantConfig* base);

// `kind` and every kind's keys (each read only under its kind): for
// --check-config and the docs tables.
const KeyTable<hal::sim::PlantConfig>& plant_keys();
// One kind's keys, for its docs table.
std::vector<KeyRow> plant_kind_rows(hal::sim::PlantKind kind);
// The plant kinds as YAML spells them (hal::sim::to_string(PlantKind)).
hal::sim::PlantKind plant_kind_from(const std::string& text);

}  // namespace cmracd::config
