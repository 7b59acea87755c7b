#pragma once
// The `supervisor:` section of a profile onto daemon/supervisor's plain
// config (docs/supervisor.md has every key and its default, generated from
// the declarations in supervisor_section.cpp). Optional: a
// profile without it gets the defaults, which suit both shipped benches.
//
//   supervisor:
//     arm: auto                  # auto | operator
//     ramp_rate_per_s: 10        # the `ramp` reaction
//     control_latch: {persistence_s: 0.2, reaction: ramp}
//     estop: {channel: estop, active_low: true}
//     watchdog: {channel: watchdog_out, toggle_period_s: 0.01}
//     plant_limits: [{channel: torque_nm, max: 4800}]
//     commands: [{t_s: 30, command: hold}, {t_s: 31, command: resume}]
//     fallback: {type: pi, ...}  # a controller, as in `controller:`
#include <optional>
#include <string>

#include "config/controller_spec.hpp"
#include "config/key_table.hpp"
#include "config/yaml_section.hpp"
#include "daemon/supervisor/supervisor_config.hpp"

namespace cmracd::config {

struct SupervisorSection {
  daemon::supervisor::SupervisorConfig config;
  std::optional<ControllerSpec> fallback;
};

// Reads and finishes `supervisor` (absent: the defaults).
SupervisorSection parse_supervisor(const std::optional<YamlSection>& supervisor, double period_s);

// The resolved section as YAML text for --check-config; loads back to the same structs.
std::string describe(const SupervisorSection& s);

// Every key of the section, for its table in docs/supervisor.md (config/doc_tables.cpp).
std::vector<KeyRow> supervisor_key_rows();

}  // namespace cmracd::config
