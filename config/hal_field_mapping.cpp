#include "config/hal_field_mapping.hpp"

#include <vector>

namespace cmracd::config::hal_detail {

namespace {

// One component of a field path: "schedule[1]" is {"schedule", 1}.
struct Step {
  std::string key;
  std::optional<std::size_t> index;
};

std::vector<Step> split_steps(const std::string& path) {
  std::vector<Step> steps;
  std::size_t begin = 0;
  while (begin <= path.size()) {
    const std::size_t dot = path.find('.', begin);
    const std::string part = path.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin);
    Step st{part, std::nullopt};
    const std::size_t open = part.find('[');
    if (open != std::string::npos && part.back() == ']') {
      st.key = part.substr(0, open);
      st.index = static_cast<std::size_t>(std::stoul(part.substr(open + 1, part.size() - open - 2)));
    }
    steps.push_back(st);
    if (dot == std::string::npos) break;
    begin = dot + 1;
  }
  return steps;
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

int key_line(const YamlSection& s, const std::string& key) {
  // YamlSection keeps lines private; its own error for the key carries it.
  try {
    s.fail(key, "");
  } catch (const ConfigError& e) {
    return e.line();
  }
  return s.line();
}

std::optional<std::string> yaml_path_of_field(const std::string& field, const std::string& prefix) {
  if (field == prefix) return std::string();
  if (!starts_with(field, prefix + ".")) return std::nullopt;
  std::string rest = field.substr(prefix.size() + 1);
  // PlantConfig holds one sub-struct per kind; the YAML puts the selected
  // kind's keys directly under plant: next to `kind`.
  for (const char* kind : {"arx", "transfer_function", "first_order_thermal", "water_brake"}) {
    const std::string sub = std::string("plant.") + kind;
    if (rest == sub) return std::string("plant");
    if (starts_with(rest, sub + ".")) return "plant." + rest.substr(sub.size() + 1);
  }
  return rest;
}

void throw_at_field(const YamlSection& section, const std::string& prefix, const std::string& field,
                    const std::string& rule, const std::string& origin) {
  const std::optional<std::string> rel = yaml_path_of_field(field, prefix);
  if (!rel) section.fail("", field + ": " + rule);  // not a field of this driver's struct
  if (rel->empty()) section.fail("", rule);
  // The sim's period is the loop's (parse_hal's argument), not a key here.
  if (*rel == "period_s") section.fail("", "the loop period (loop.period_s) " + rule);

  const std::string full = section.path().empty() ? *rel : section.path() + "." + *rel;
  const std::vector<Step> steps = split_steps(*rel);
  // Walk down as far as the file goes. A vector, not assignment: assigning
  // a YamlSection assigns its YAML::Node, which rewrites the document.
  std::vector<YamlSection> chain{section};
  bool complete = true;
  for (std::size_t i = 0; i + 1 < steps.size() && complete; ++i) {
    const YamlSection& cur = chain.back();
    const Step& st = steps[i];
    complete = cur.has(st.key);
    if (!complete) break;
    try {
      if (st.index) {
        const std::vector<YamlSection> list = cur.sections(st.key);
        complete = *st.index < list.size();
        if (complete) chain.push_back(list[*st.index]);
      } else {
        chain.push_back(cur.section(st.key));
      }
    } catch (const ConfigError&) {
      complete = false;  // not a mapping there; report at the enclosing section
    }
  }
  const YamlSection& deepest = chain.back();
  const std::string& last = steps.back().key;
  if (complete && deepest.has(last)) throw ConfigError(deepest.file(), key_line(deepest, last), full, rule);
  throw ConfigError(deepest.file(), deepest.line(), full,
                    rule + " (" + full + " is not in the file: its value comes from " + origin + ")");
}

}  // namespace cmracd::config::hal_detail
