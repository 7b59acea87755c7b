#pragma once
// The last step of parsing a controller section: construct the law once from
// its parsed configuration. A rule only the law itself checks (its
// constructor throws std::invalid_argument) becomes a ConfigError at the
// `controller` section, so nothing half-checked reaches the run.
#include <stdexcept>

#include "config/yaml_section.hpp"

namespace cmracd::config {

template <class Law, class Config>
void check_law(const YamlSection& controller, const Config& config) {
  try {
    const Law law(config);
    (void)law;
  } catch (const std::invalid_argument& e) {
    controller.fail("", e.what());
  }
}

}  // namespace cmracd::config
