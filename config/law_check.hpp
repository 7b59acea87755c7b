#pragma once
// The last step of parsing a controller section: construct the law once from
// its parsed configuration. The law is the one place its rules are checked
// (issue 11: no rule is checked twice); its constructor throws. A
// control::RuleViolation names the broken field as a key path below
// `controller:` and becomes a ConfigError at that key's line (or, for a key
// left to its default, at the nearest section the profile has); any other
// std::invalid_argument one at the `controller` section. Nothing
// half-checked reaches the run.
//
// A rule between two values may be broken by a value nobody wrote (a key
// left to its default): the message then says which of the values it names
// are defaults, e.g. "gamma = 0.5 ... (robust.gamma is not given: 0.5 is
// its default)".
#include <stdexcept>
#include <string>
#include <vector>

#include "config/yaml_section.hpp"
#include "control/common/rule_violation.hpp"

namespace cmracd::config {

// A value the law got by default, and the word by which its messages name it.
struct DefaultUsed {
  std::string key;    // as the profile would write it, e.g. "robust.gamma"
  std::string named;  // as the law's message names it, e.g. "gamma"
  std::string value;  // e.g. "0.5"
};

// Fails at `field` ("robust.bounds.upper") below `controller`: at the key if
// the profile has it, else at the deepest section of the path it has.
[[noreturn]] void fail_at_field(const YamlSection& controller, const std::string& field, const std::string& rule);

template <class Law, class Config>
void check_law(const YamlSection& controller, const Config& config, const std::vector<DefaultUsed>& defaults = {}) {
  const auto with_notes = [&](const std::string& message) {
    std::string notes;
    for (const DefaultUsed& d : defaults)
      if (message.find(d.named) != std::string::npos)
        notes += (notes.empty() ? "" : "; ") + d.key + " is not given: " + d.value + " is its default";
    return notes.empty() ? message : message + " (" + notes + ")";
  };
  try {
    const Law law(config);
    (void)law;
  } catch (const control::RuleViolation& e) {
    fail_at_field(controller, e.field(), with_notes(e.what()));
  } catch (const std::invalid_argument& e) {
    controller.fail("", with_notes(e.what()));
  }
}

}  // namespace cmracd::config
