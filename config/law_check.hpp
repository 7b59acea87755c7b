#pragma once
// The last step of parsing a controller section: construct the law once from
// its parsed configuration. A rule only the law itself checks (its
// constructor throws std::invalid_argument) becomes a ConfigError at the
// `controller` section, so nothing half-checked reaches the run.
//
// A rule between two values may be broken by a value nobody wrote (a key
// left to its default): the message then says which of the values it names
// are defaults, e.g. "gamma = 0.5 ... (robust.gamma is not given: 0.5 is
// its default)".
#include <stdexcept>
#include <string>
#include <vector>

#include "config/yaml_section.hpp"

namespace cmracd::config {

// A value the law got by default, and the word by which its messages name it.
struct DefaultUsed {
  std::string key;    // as the profile would write it, e.g. "robust.gamma"
  std::string named;  // as the law's message names it, e.g. "gamma"
  std::string value;  // e.g. "0.5"
};

template <class Law, class Config>
void check_law(const YamlSection& controller, const Config& config, const std::vector<DefaultUsed>& defaults = {}) {
  try {
    const Law law(config);
    (void)law;
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    std::string notes;
    for (const DefaultUsed& d : defaults)
      if (message.find(d.named) != std::string::npos)
        notes += (notes.empty() ? "" : "; ") + d.key + " is not given: " + d.value + " is its default";
    controller.fail("", notes.empty() ? message : message + " (" + notes + ")");
  }
}

}  // namespace cmracd::config
