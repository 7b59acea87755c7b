#pragma once
// `--set key.path=value` (DESIGN.md command line): overrides one key of the
// parsed profile before it is validated, so an override is checked by the
// same rules, with the same messages, as the file itself. The value is read
// as YAML: `--set loop.period_s=0.001`, `--set controller.form=seed`,
// `--set sim.plant.numerator=[1.0,0.5]`.
#include <string>

#include <yaml-cpp/yaml.h>

namespace cmracd::config {

struct SetOverride {
  std::string key_path;
  std::string value;
};

// Parses "key.path=value"; throws ConfigError naming the argument otherwise.
SetOverride parse_set_argument(const std::string& argument);

// "--set key.path=value": the source its messages name in place of a file.
std::string set_source(const SetOverride& override_);

// Applies one override to a document (a mapping). Missing intermediate
// mappings are created; passing through a value that is not a mapping, or
// an unparsable value, throws ConfigError (file "--set key.path=value", line 0).
void apply_override(YAML::Node& document, const SetOverride& override_);

}  // namespace cmracd::config
