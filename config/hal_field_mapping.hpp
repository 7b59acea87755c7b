#pragma once
// Internal to the hal: section (config/hal_section.cpp, sim_section.cpp,
// socketcan_section.cpp): the bridge from hal/'s own validation to a
// ConfigError.
//
// hal/ validates its structs itself and names the broken field as a dotted
// path through the struct ("sim.plant.arx.b[0]", hal/config_error.hpp). The
// YAML keys are the struct fields' names, so that path is almost the YAML
// key path; the differences are listed in yaml_path_of_field(). Converting
// at one place keeps the rule text the HAL's own (one rule, one message)
// and adds what only config/ knows: the file and the line.
#include <optional>
#include <stdexcept>
#include <string>

#include "config/yaml_section.hpp"
#include "hal/config_error.hpp"

namespace cmracd::config::hal_detail {

// The 1-based line of `key` in `s` (of `s` itself when absent).
int key_line(const YamlSection& s, const std::string& key);

// "sim.plant.arx.b[0]" relative to its driver prefix ("sim"), as the YAML
// key path below the driver's section: "plant.b[0]" (the plant's
// kind-specific keys sit directly under plant:). "" for the prefix itself;
// nullopt when `field` is not below `prefix`.
std::optional<std::string> yaml_path_of_field(const std::string& field, const std::string& prefix);

// Throws the ConfigError for a HAL error on `field` (below `prefix`), at the
// YAML key it maps to below `section`, with that key's line. When the key is
// not in the file (a preset's value, a default, or a value derived from
// other keys) the error names the key and the line of the deepest section
// that is there, and says where the value came from (`origin`, e.g.
// "preset 'air_heater' or the built-in defaults").
[[noreturn]] void throw_at_field(const YamlSection& section, const std::string& prefix, const std::string& field,
                                 const std::string& rule, const std::string& origin);

// Runs `build` (which constructs a HAL object and so runs the HAL's
// validation); a hal::ConfigurationError becomes a ConfigError at its YAML
// key, any other std::invalid_argument one at `section`.
template <class Build>
void with_hal_errors_mapped(const YamlSection& section, const std::string& prefix, const std::string& origin,
                            Build&& build) {
  try {
    build();
  } catch (const hal::ConfigurationError& e) {
    throw_at_field(section, prefix, e.field(), e.rule(), origin);
  } catch (const std::invalid_argument& e) {
    section.fail("", e.what());
  }
}

}  // namespace cmracd::config::hal_detail
