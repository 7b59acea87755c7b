// load_profile: file -> strict YAML -> overrides -> typed, validated Profile.
#include <cmath>
#include <limits>
#include <sstream>

#include "config/exact_numbers.hpp"
#include "config/profile.hpp"
#include "config/profile_file.hpp"
#include "config/profile_keys.hpp"
#include "config/program_section.hpp"
#include "config/quoted_text.hpp"
#include "config/set_override.hpp"
#include "config/strict_yaml.hpp"
#include "config/yaml_section.hpp"

namespace cmracd::config {

namespace {

// `text` has passed check_strict_yaml: one document, a mapping, no repeated keys.
YAML::Node load_yaml(const std::string& text, const std::string& file) {
  try {
    YAML::Node doc = YAML::Load(text);
    if (!doc.IsMap()) throw ConfigError(file, 1, "", "a profile must be a YAML mapping of sections");
    return doc;
  } catch (const YAML::Exception& e) {
    throw ConfigError(file, e.mark.is_null() ? 1 : e.mark.line + 1, "", "not valid YAML: " + e.msg);
  }
}

// The document with the overrides applied in order, all but overrides[skip].
YAML::Node with_overrides(const std::string& text, const std::string& file, const std::vector<SetOverride>& overrides,
                          std::size_t skip) {
  YAML::Node doc = load_yaml(text, file);
  for (std::size_t i = 0; i < overrides.size(); ++i)
    if (i != skip) apply_override(doc, overrides[i]);
  return doc;
}

// `key` is `path` or lies below it.
bool covers(const std::string& path, const std::string& key) {
  return key == path || key.rfind(path + ".", 0) == 0 || key.rfind(path + "[", 0) == 0;
}

// Where every key of the document is written (list items as key[i]): its
// line, or 0 for what --set made.
void note_origins(const YAML::Node& n, const std::string& path, const std::string& file,
                  std::map<std::string, KeyOrigin>& out) {
  const auto line = [](const YAML::Node& x) { return x.Mark().is_null() ? 0 : x.Mark().line + 1; };
  if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (!it->first.IsScalar()) continue;
      const std::string key = path.empty() ? it->first.Scalar() : path + "." + it->first.Scalar();
      out.emplace(key, KeyOrigin{file, line(it->first)});
      note_origins(it->second, key, file, out);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string key = path + "[" + std::to_string(i) + "]";
      out.emplace(key, KeyOrigin{file, line(n[i])});
      note_origins(n[i], key, file, out);
    }
  }
}

int line_at(const std::string& text, std::size_t offset) {
  int line = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) line += text[i] == '\n' ? 1 : 0;
  return line;
}

control::OutputChainConfig parse_output(const YamlSection& o, double period_s) {
  control::OutputChainConfig c;
  output_keys().read(o, c);
  if (!(c.u_max > c.u_min)) o.fail("max", "must be greater than output.min");
  c.period_s = period_s;
  return c;
}

}  // namespace

namespace {
Profile parse_document(const YAML::Node& doc, const std::string& file);
}

namespace {

// The profile of `text` with the overrides but overrides[skip], its key
// origins noted (the last override that covers a key gave it), then `check`ed.
Profile parse_checked(const std::string& text, const std::string& file, const std::vector<SetOverride>& overrides,
                      std::size_t skip, const ProfileCheck& check) {
  const YAML::Node doc = with_overrides(text, file, overrides, skip);
  Profile p = parse_document(doc, file);
  note_origins(doc, "", file, p.origins);
  for (auto& [key, origin] : p.origins)
    for (std::size_t i = 0; i < overrides.size(); ++i)
      if (i != skip && covers(overrides[i].key_path, key)) origin = KeyOrigin{set_source(overrides[i]), 0};
  if (check) check(p);
  return p;
}

// An error of the overridden document, said where it came from. A key that
// an override set (or a mapping above it) is that override's; otherwise an
// override may have broken another key's rule (--set output.min=10 against
// the file's max: 5): each override is left out in turn, and those without
// which the error goes away are named. None: it is the file's own error.
ConfigError attribute(const ConfigError& e, const std::string& text, const std::string& file,
                      const std::vector<SetOverride>& overrides, const ProfileCheck& check) {
  for (auto o = overrides.rbegin(); o != overrides.rend(); ++o)  // the last one is what the document holds
    if (covers(o->key_path, e.key_path())) return ConfigError(set_source(*o), 0, e.key_path(), e.rule());
  std::string culprits;
  for (std::size_t i = 0; i < overrides.size(); ++i) {
    bool same = false;
    try {
      (void)parse_checked(text, file, overrides, i, check);
    } catch (const ConfigError& without) {
      same = std::string(without.what()) == e.what();
    }
    if (!same) culprits += (culprits.empty() ? "" : " ") + set_source(overrides[i]);
  }
  if (culprits.empty()) return e;
  const std::string where =
      e.line() > 0 ? " (" + e.key_path() + " is at " + file + ":" + std::to_string(e.line()) + ")" : "";
  return ConfigError(culprits, 0, e.key_path(), e.rule() + where);
}

}  // namespace

Profile parse_profile(const std::string& text, const std::string& file, const std::vector<std::string>& overrides,
                      const ProfileCheck& check) {
  if (text.size() > kMaxProfileBytes)
    throw ConfigError(file, line_at(text, kMaxProfileBytes), "",
                      "the profile is larger than " + std::to_string(kMaxProfileBytes) +
                          " bytes (1 MiB), the most a profile may have; this line is past it");
  check_strict_yaml(text, StrictYamlSource{file, "", true, true});
  std::vector<SetOverride> applied;
  for (const auto& o : overrides) applied.push_back(parse_set_argument(o));
  try {
    return parse_checked(text, file, applied, applied.size(), check);
  } catch (const ConfigError& e) {
    if (applied.empty() || e.file() != file) throw;  // no overrides, or an override's own error
    throw attribute(e, text, file, applied, check);
  }
}

void fail_at(const Profile& p, const std::string& key_path, const std::string& rule) {
  // The key, or the nearest mapping above it that the document has.
  for (std::string k = key_path; !k.empty();) {
    const auto it = p.origins.find(k);
    if (it != p.origins.end()) throw ConfigError(it->second.file, it->second.line, key_path, rule);
    const std::size_t cut = k.find_last_of(".[");
    k = cut == std::string::npos ? std::string() : k.substr(0, cut);
  }
  throw ConfigError(p.file, 1, key_path, rule);
}

namespace {
Profile parse_document(const YAML::Node& doc, const std::string& file) {
  const YamlSection root = YamlSection::root(doc, file);
  Profile p;
  p.file = file;
  p.name = root.text_or("profile", file);

  loop_keys().read(root.section("loop"), p);

  p.hal = parse_hal(root.section("hal"), p.period_s);
  const ReferenceSettings ref = parse_reference(root.section("reference"), p.period_s);
  p.program = ref.program;
  p.prefilter = ref.prefilter;
  if (p.program.kind == control::ProgramKind::propeller && p.speed_channel.empty())
    root.fail("reference", "the propeller law needs loop.speed_channel (the shaft speed input)");
  p.controller = parse_controller(root.section("controller"), p.period_s);
  p.output = parse_output(root.section("output"), p.period_s);
  p.supervisor = parse_supervisor(root.section_if("supervisor"), p.period_s);

  if (const auto log = root.section_if("log")) log_keys().read(*log, p.log);
  if (const auto s = root.section_if("summary")) summary_keys().read(*s, p.summary);
  root.finish();
  return p;
}
}  // namespace

Profile load_profile(const std::string& file, const std::vector<std::string>& overrides, const ProfileCheck& check) {
  return parse_profile(read_profile_file(file), file, overrides, check);
}

std::string describe(const Profile& p) {
  std::ostringstream os;
  use_exact_numbers(os);
  // Texts quoted and escaped (quoted_text.hpp): a name with a line break
  // or a '#' cannot end the comment or add a key of its own.
  os << "# resolved profile " << quoted_text(p.name) << " (from " << quoted_text(p.file) << ")\nprofile: "
     << quoted_text(p.name) << "\n";
  os << "loop:\n";
  loop_keys().write(os, p, 2);
  write_hal(os, p.hal);
  describe_reference(os, p.program, p.prefilter);
  os << describe(p.controller);
  os << "output:\n";
  output_keys().write(os, p.output, 2);
  os << describe(p.supervisor);
  os << "log:\n";
  log_keys().write(os, p.log, 2);
  os << "summary:\n";
  summary_keys().write(os, p.summary, 2);
  return os.str();
}

}  // namespace cmracd::config
