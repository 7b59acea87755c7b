#include "config/set_override.hpp"

#include <vector>

#include "config/config_error.hpp"
#include "config/strict_yaml.hpp"

namespace cmracd::config {

namespace {
// Messages name the whole argument, as it was typed: "--set loop.period_s=x".
std::string source_of(const std::string& argument) { return "--set " + argument; }

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : path) {
    if (c == '.') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}
}  // namespace

SetOverride parse_set_argument(const std::string& argument) {
  const auto eq = argument.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(source_of(argument), 0, "", "an override must look like key.path=value");
  SetOverride o{argument.substr(0, eq), argument.substr(eq + 1)};
  for (const auto& part : split_path(o.key_path)) {
    if (part.empty()) throw ConfigError(source_of(argument), 0, o.key_path, "key path has an empty component");
    if (part.find_first_of("[]") != std::string::npos)
      throw ConfigError(source_of(argument), 0, o.key_path, "list elements cannot be overridden; override the whole list");
  }
  return o;
}

std::string set_source(const SetOverride& o) { return source_of(o.key_path + "=" + o.value); }

void apply_override(YAML::Node& document, const SetOverride& o) {
  const std::string source = set_source(o);
  // The value meets the file's rules: one document, no duplicate keys, tags or aliases.
  check_strict_yaml(o.value, StrictYamlSource{source, o.key_path, false, false});
  YAML::Node value;
  try {
    value = YAML::Load(o.value.empty() ? std::string("''") : o.value);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source, 0, o.key_path, "value '" + o.value + "' is not valid YAML: " + e.msg);
  }
  const auto parts = split_path(o.key_path);
  if (!document.IsMap()) throw ConfigError(source, 0, o.key_path, "the profile is not a mapping");
  YAML::Node cur = document;
  std::string walked;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    walked += (walked.empty() ? "" : ".") + parts[i];
    YAML::Node next = cur[parts[i]];
    if (!next || next.IsNull()) {
      cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = cur[parts[i]];
    } else if (!next.IsMap()) {
      throw ConfigError(source, 0, o.key_path, "'" + walked + "' is a value, not a mapping, so it has no key '" +
                                                     parts[i + 1] + "'");
    }
    cur.reset(next);  // reset, not '=': assignment would overwrite the node's content
  }
  cur[parts.back()] = value;
}

}  // namespace cmracd::config
