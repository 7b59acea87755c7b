#include "config/yaml_section.hpp"

#include <cmath>
#include <sstream>

namespace cmracd::config {

namespace {

std::string format_number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

int mark_line(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.is_null() ? 0 : m.line + 1;
}

// A scalar as a message shows it: at most 60 bytes (cut at a character boundary).
std::string shown(const std::string& s) {
  if (s.size() <= 60) return "'" + s + "'";
  std::size_t cut = 60;
  while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
  return "'" + s.substr(0, cut) + "...' (" + std::to_string(s.size()) + " bytes)";
}

std::string kind_of(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Scalar: return shown(n.Scalar());
    case YAML::NodeType::Null: return "empty";
    case YAML::NodeType::Undefined: break;
  }
  return "undefined";
}

// A quoted scalar carries YAML's non-specific tag "!" (yaml-cpp keeps it);
// a plain one "?". Explicit tags never get here (strict_yaml.cpp).
bool quoted(const YAML::Node& n) { return n.IsScalar() && n.Tag() == "!"; }

std::string not_quoted(const char* what, const YAML::Node& n) {
  return std::string("must be ") + what + ", not a quoted string, got " + shown(n.Scalar());
}

}  // namespace

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (min_open ? !(v > min) : !(v >= min)) return false;
  if (max_open ? !(v < max) : !(v <= max)) return false;
  return true;
}

std::string Range::describe() const {
  const bool has_min = min > -1e307, has_max = max < 1e307;
  if (!has_min && !has_max) return "must be a finite number";
  if (has_min && !has_max) return std::string("must be ") + (min_open ? "> " : ">= ") + format_number(min);
  if (!has_min) return std::string("must be ") + (max_open ? "< " : "<= ") + format_number(max);
  return "must be in " + std::string(min_open ? "(" : "[") + format_number(min) + ", " + format_number(max) +
         (max_open ? ")" : "]");
}

YamlSection::YamlSection(YAML::Node node, std::string file, std::string path, int line)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)), line_(line >= 0 ? line : mark_line(node_)) {
  if (!node_.IsMap()) {
    if (node_.IsNull()) node_ = YAML::Node(YAML::NodeType::Map);  // "key:" with nothing below
    else throw ConfigError(file_, mark_line(node_), path_, "must be a mapping of keys to values, got " + kind_of(node_));
  }
}

YamlSection YamlSection::root(const YAML::Node& doc, const std::string& file) { return YamlSection(doc, file, ""); }

bool YamlSection::has(const std::string& key) const { return static_cast<bool>(node_[key]); }

std::string YamlSection::key_path(const std::string& key) const {
  if (key.empty()) return path_;
  return path_.empty() ? key : path_ + "." + key;
}

int YamlSection::key_line(const std::string& key) const {
  // The key's own line: a section's value (its first key) starts on the next one.
  for (auto it = node_.begin(); it != node_.end(); ++it)
    if (it->first.IsScalar() && it->first.Scalar() == key) return mark_line(it->first);
  return line();
}

void YamlSection::fail(const std::string& key, const std::string& rule) const {
  throw ConfigError(file_, key.empty() ? line() : key_line(key), key_path(key), rule);
}

void YamlSection::refuse_renamed(const std::string& old_key, const std::string& renamed_to) const {
  if (has(old_key))
    fail(old_key, "was renamed: write " + renamed_to + " (one vocabulary for both controller orders, "
                  "docs/configuration_controller.md)");
}

YAML::Node YamlSection::child(const std::string& key) const {
  used_.insert(key);
  return node_[key];
}

double YamlSection::number(const std::string& key, const Range& rule) const {
  const YAML::Node n = child(key);
  if (!n) fail(key, "is required (" + rule.describe() + ")");
  double v = 0.0;
  if (quoted(n)) fail(key, not_quoted("a number", n));
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v)) fail(key, "must be a number, got " + kind_of(n));
  if (!rule.contains(v)) fail(key, rule.describe() + ", got " + format_number(v));
  return v;
}

double YamlSection::number_or(const std::string& key, double fallback, const Range& rule) const {
  return has(key) ? number(key, rule) : (used_.insert(key), fallback);
}

long YamlSection::integer(const std::string& key, long min, long max) const {
  const YAML::Node n = child(key);
  const std::string rule = "must be an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (!n) fail(key, "is required (" + rule + ")");
  long v = 0;
  if (quoted(n)) fail(key, not_quoted("an integer", n));
  if (!n.IsScalar() || !YAML::convert<long>::decode(n, v)) fail(key, rule + ", got " + kind_of(n));
  if (v < min || v > max) fail(key, rule + ", got " + std::to_string(v));
  return v;
}

long YamlSection::integer_or(const std::string& key, long fallback, long min, long max) const {
  return has(key) ? integer(key, min, max) : (used_.insert(key), fallback);
}

bool YamlSection::boolean_or(const std::string& key, bool fallback) const {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  const YAML::Node n = child(key);
  bool v = false;
  if (quoted(n)) fail(key, not_quoted("true or false", n));
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) fail(key, "must be true or false, got " + kind_of(n));
  return v;
}

std::string YamlSection::text(const std::string& key) const {
  const YAML::Node n = child(key);
  if (!n) fail(key, "is required");
  if (!n.IsScalar()) fail(key, "must be a text value, got " + kind_of(n));
  return n.Scalar();
}

std::string YamlSection::text_or(const std::string& key, const std::string& fallback) const {
  return has(key) ? text(key) : (used_.insert(key), fallback);
}

std::string YamlSection::choice(const std::string& key, const std::vector<std::string>& choices) const {
  const std::string v = text(key);
  for (const auto& c : choices)
    if (v == c) return v;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  fail(key, "must be one of " + list + "; got " + shown(v));
}

std::string YamlSection::choice_or(const std::string& key, const std::string& fallback,
                                   const std::vector<std::string>& choices) const {
  return has(key) ? choice(key, choices) : (used_.insert(key), fallback);
}

std::vector<double> YamlSection::numbers(const std::string& key, std::size_t min_count, std::size_t max_count) const {
  const YAML::Node n = child(key);
  const std::string rule = "must be a list of " + std::to_string(min_count) +
                           (max_count != min_count ? " to " + std::to_string(max_count) : std::string()) + " numbers";
  if (!n) fail(key, "is required (" + rule + ")");
  if (!n.IsSequence()) fail(key, rule + ", got " + kind_of(n));
  if (n.size() < min_count || n.size() > max_count) fail(key, rule + ", got " + std::to_string(n.size()));
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    double v = 0.0;
    const bool ok = !quoted(n[i]) && n[i].IsScalar() && YAML::convert<double>::decode(n[i], v) && std::isfinite(v);
    if (!ok)
      throw ConfigError(file_, mark_line(n[i]), key_path(key) + "[" + std::to_string(i) + "]",
                        quoted(n[i]) ? not_quoted("a finite number", n[i]) : "must be a finite number, got " + kind_of(n[i]));
    out.push_back(v);
  }
  return out;
}

std::optional<std::vector<double>> YamlSection::numbers_if(const std::string& key, std::size_t min_count,
                                                           std::size_t max_count) const {
  if (!has(key)) {
    used_.insert(key);
    return std::nullopt;
  }
  return numbers(key, min_count, max_count);
}

YamlSection YamlSection::section(const std::string& key) const {
  const YAML::Node n = child(key);
  if (!n) fail(key, "is required (a mapping)");
  return YamlSection(n, file_, key_path(key), key_line(key));
}

std::optional<YamlSection> YamlSection::section_if(const std::string& key) const {
  if (!has(key)) {
    used_.insert(key);
    return std::nullopt;
  }
  return section(key);
}

std::vector<YamlSection> YamlSection::sections(const std::string& key) const {
  const YAML::Node n = child(key);
  std::vector<YamlSection> out;
  if (!n || n.IsNull()) return out;
  if (!n.IsSequence()) fail(key, "must be a list, got " + kind_of(n));
  for (std::size_t i = 0; i < n.size(); ++i) {
    const int item_line = mark_line(n[i]);  // an empty item ("- ") has no mapping of its own
    out.emplace_back(n[i], file_, key_path(key) + "[" + std::to_string(i) + "]", item_line > 0 ? item_line : key_line(key));
  }
  return out;
}

void YamlSection::finish() const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (used_.count(key) == 0) {
      std::string known;
      for (const auto& k : used_) known += (known.empty() ? "" : ", ") + k;
      throw ConfigError(file_, mark_line(it->first), key_path(key),
                        "unknown key" + (known.empty() ? std::string() : " (known here: " + known + ")"));
    }
  }
}

}  // namespace cmracd::config
