// load_profile: file -> YAML -> overrides -> typed, validated Profile.
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "config/exact_numbers.hpp"
#include "config/profile.hpp"
#include "config/program_section.hpp"
#include "config/set_override.hpp"
#include "config/yaml_section.hpp"

namespace cmracd::config {

namespace {

YAML::Node load_yaml(const std::string& text, const std::string& file) {
  try {
    YAML::Node doc = YAML::Load(text);
    if (!doc.IsMap()) throw ConfigError(file, 1, "", "a profile must be a YAML mapping of sections");
    return doc;
  } catch (const YAML::Exception& e) {
    throw ConfigError(file, e.mark.is_null() ? 0 : e.mark.line + 1, "", "not valid YAML: " + e.msg);
  }
}

control::OutputChainConfig parse_output(const YamlSection& o, double period_s) {
  control::OutputChainConfig c;
  c.u_min = o.number("min", Range::any());
  c.u_max = o.number("max", Range::any());
  if (!(c.u_max > c.u_min)) o.fail("max", "must be greater than output.min");
  c.rate_limit_per_s = o.number_or("rate_limit_per_s", std::numeric_limits<double>::infinity(), Range::positive());
  c.period_s = period_s;
  o.finish();
  return c;
}

}  // namespace

namespace {
Profile parse_document(const YAML::Node& doc, const std::string& file);
}

Profile parse_profile(const std::string& text, const std::string& file, const std::vector<std::string>& overrides) {
  YAML::Node doc = load_yaml(text, file);
  std::vector<SetOverride> applied;
  for (const auto& o : overrides) {
    applied.push_back(parse_set_argument(o));
    apply_override(doc, applied.back());
  }
  try {
    return parse_document(doc, file);
  } catch (const ConfigError& e) {
    // A value that came from --set has no line in the file: say where it came from.
    for (const auto& o : applied) {
      const std::string& k = e.key_path();
      if (k == o.key_path || k.rfind(o.key_path + ".", 0) == 0 || k.rfind(o.key_path + "[", 0) == 0)
        throw ConfigError("--set " + o.key_path + "=" + o.value, 0, k, e.rule());
    }
    throw;
  }
}

namespace {
Profile parse_document(const YAML::Node& doc, const std::string& file) {
  const YamlSection root = YamlSection::root(doc, file);
  Profile p;
  p.file = file;
  p.name = root.text_or("profile", file);

  const YamlSection loop = root.section("loop");
  p.period_s = loop.number("period_s", Range::closed(1e-5, 60.0));
  p.measured_channel = loop.text("measured_channel");
  p.actuator_channel = loop.text("actuator_channel");
  p.speed_channel = loop.text_or("speed_channel", "");
  if (const auto rt = loop.section_if("realtime")) {
    p.realtime.priority = static_cast<int>(rt->integer_or("priority", 0, 0, 99));
    p.realtime.lock_memory = rt->boolean_or("lock_memory", false);
    p.realtime.cpu = static_cast<int>(rt->integer_or("cpu", -1, -1, 1023));
    p.realtime.cpu_dma_latency_us = static_cast<int>(rt->integer_or("cpu_dma_latency_us", -1, -1, 100000));
    rt->finish();
  }
  loop.finish();

  p.hal = parse_hal(root.section("hal"), p.period_s);
  const ReferenceSettings ref = parse_reference(root.section("reference"), p.period_s);
  p.program = ref.program;
  p.prefilter = ref.prefilter;
  if (p.program.kind == control::ProgramKind::propeller && p.speed_channel.empty())
    root.fail("reference", "the propeller law needs loop.speed_channel (the shaft speed input)");
  p.controller = parse_controller(root.section("controller"), p.period_s);
  p.output = parse_output(root.section("output"), p.period_s);
  p.supervisor = parse_supervisor(root.section_if("supervisor"), p.period_s);

  if (const auto log = root.section_if("log")) {
    p.log.decimation = static_cast<int>(log->integer_or("decimation", 1, 1, 1000000));
    p.log.ring_capacity = static_cast<std::size_t>(log->integer_or("ring_capacity", 1 << 16, 16, 1 << 24));
    log->finish();
  }
  if (const auto s = root.section_if("summary")) {
    p.summary.warmup_s = s->number_or("warmup_s", 0.0, Range::non_negative());
    p.summary.settling_band = s->number_or("settling_band", 0.02, Range::open(0.0, 1.0));
    s->finish();
  }
  root.finish();
  return p;
}
}  // namespace

Profile load_profile(const std::string& file, const std::vector<std::string>& overrides) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file, 0, "", "cannot open the profile for reading");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_profile(ss.str(), file, overrides);
}

std::string describe(const Profile& p) {
  std::ostringstream os;
  use_exact_numbers(os);
  os << "# resolved profile " << p.name << " (from " << p.file << ")\nprofile: " << p.name << "\n";
  os << "loop:\n  period_s: " << p.period_s << "\n  measured_channel: " << p.measured_channel
     << "\n  actuator_channel: " << p.actuator_channel << "\n";
  if (!p.speed_channel.empty()) os << "  speed_channel: " << p.speed_channel << "\n";
  os << "  realtime: {priority: " << p.realtime.priority << ", lock_memory: " << (p.realtime.lock_memory ? "true" : "false")
     << ", cpu: " << p.realtime.cpu << ", cpu_dma_latency_us: " << p.realtime.cpu_dma_latency_us << "}\n";
  YAML::Node hal_doc;
  hal_doc["hal"] = hal_to_yaml(p.hal);
  os << hal_doc << "\n";
  describe_reference(os, p.program, p.prefilter);
  os << describe(p.controller);
  os << "output:\n  min: " << p.output.u_min << "\n  max: " << p.output.u_max << "\n";
  if (std::isfinite(p.output.rate_limit_per_s)) os << "  rate_limit_per_s: " << p.output.rate_limit_per_s << "\n";
  os << describe(p.supervisor);
  os << "log:\n  decimation: " << p.log.decimation << "\n  ring_capacity: " << p.log.ring_capacity << "\n";
  os << "summary:\n  warmup_s: " << p.summary.warmup_s << "\n  settling_band: " << p.summary.settling_band << "\n";
  return os.str();
}

}  // namespace cmracd::config
