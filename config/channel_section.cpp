#include "config/channel_section.hpp"

namespace cmracd::config {

namespace {

// Channel names become CSV column names, telemetry keys and --set targets
// in the daemon; a comma or a dot in one would corrupt all three.
std::string identifier_rule(const std::string& name) {
  const auto letter = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  bool ok = !name.empty() && letter(name.front());
  for (char c : name) ok = ok && (letter(c) || digit(c));
  return ok ? "" : "must be an identifier (letters, digits and _, not starting with a digit), got '" + name + "'";
}

// name and scaling, the keys input and output channels share.
template <class C>
void common_keys(KeyTable<C>& t, const std::string& scaling_meaning) {
  t.text("name", &C::name, "an identifier: letters, digits, `_`, not starting with a digit; unique",
         "the name the profile, the log and telemetry use", Presence::unless_preset)
      .rule([](const C& c) { return identifier_rule(c.name); });
  t.custom(
      "scaling",
      [](const YamlSection& s, C& c, Over over) {
        if (over == Over::defaults) c.scaling = parse_scaling(s.section("scaling"));
        else if (const auto given = s.section_if("scaling")) c.scaling = parse_scaling(*given);
      },
      [](std::ostream& os, const C& c, int indent) { write_scaling(os, "scaling", c.scaling, indent); },
      {{"scaling", "scaling", "—", "preset's; required without", "a scaling (below)", scaling_meaning}});
}

}  // namespace

const std::vector<std::string>& scaling_kinds() {
  static const std::vector<std::string> kinds = {"linear",           "load_cell_0_10v", "percent_to_0_10v",
                                                 "percent_to_4_20ma", "volts",           "thermocouple_linear"};
  return kinds;
}

hal::LinearScaling parse_scaling(const YamlSection& s) {
  const std::string kind = s.choice_or("kind", "linear", scaling_kinds());
  hal::LinearScaling m;
  if (kind == "linear") {
    // Either direction is allowed (a reverse-acting map); equal ends are
    // refused by hal's LinearScaling::validate, with this key's line.
    m.raw_min = s.number("raw_min", Range::any());
    m.raw_max = s.number("raw_max", Range::any());
    m.eng_min = s.number("eng_min", Range::any());
    m.eng_max = s.number("eng_max", Range::any());
  } else if (kind == "load_cell_0_10v") {
    m = hal::LinearScaling::load_cell_0_10v(s.number_or("full_scale_nm", 5000.0, Range::positive()));
  } else if (kind == "percent_to_0_10v") {
    m = hal::LinearScaling::percent_to_0_10v();
  } else if (kind == "percent_to_4_20ma") {
    m = hal::LinearScaling::percent_to_4_20ma();
  } else if (kind == "volts") {
    const double lo = s.number("min_v", Range::any());
    m = hal::LinearScaling::volts(lo, s.number("max_v", Range{lo, 1e308, true, false}));
  } else {  // thermocouple_linear
    const double sensitivity = s.number("sensitivity_mv_per_degc", Range::positive());
    const double cold_junction = s.number_or("cold_junction_degc", 0.0, Range{-273.15, 1e308, false, false});
    const double t_min = s.number("min_degc", Range{-273.15, 1e308, false, false});
    const double t_max = s.number("max_degc", Range{t_min, 1e308, true, false});
    m = hal::LinearScaling::thermocouple_linear(sensitivity, cold_junction, t_min, t_max);
  }
  m.tolerance_raw = s.number_or("tolerance_raw", 0.0, Range::non_negative());
  s.finish();
  return m;
}

const KeyTable<hal::InputChannelConfig>& input_channel_keys() {
  using C = hal::InputChannelConfig;
  static const KeyTable<C> t = [] {
    KeyTable<C> k;
    common_keys(k, "raw ↔ engineering");
    k.number("stale_timeout_s", &C::stale_timeout_s, Range::non_negative(), "s",
             "a missing sample is held as stale this long, then the channel is a fault");
    return k;
  }();
  return t;
}

const KeyTable<hal::OutputChannelConfig>& output_channel_keys() {
  using C = hal::OutputChannelConfig;
  static const KeyTable<C> t = [] {
    KeyTable<C> k;
    common_keys(k, "engineering range = the admissible command range");
    // Inside the engineering range: hal's OutputChannelConfig::validate, whose message states the range.
    k.number("safe_value", &C::safe_value, Range::any(), "engineering",
             "written on safe state and on a non-finite command")
        .allowed("inside the scaling's engineering range");
    return k;
  }();
  return t;
}

void write_scaling(std::ostream& os, const std::string& key, const hal::LinearScaling& s, int indent) {
  os << std::string(static_cast<std::size_t>(indent), ' ') << key << ": {raw_min: " << s.raw_min
     << ", raw_max: " << s.raw_max << ", eng_min: " << s.eng_min << ", eng_max: " << s.eng_max
     << ", tolerance_raw: " << s.tolerance_raw << "}\n";
}

}  // namespace cmracd::config
