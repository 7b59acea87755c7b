#include "config/hal_section.hpp"

#include <memory>
#include <sstream>
#include <optional>
#include <vector>

#include "config/channel_section.hpp"
#include "config/exact_numbers.hpp"
#include "config/hal_field_mapping.hpp"
#include "config/sim_section.hpp"
#include "config/socketcan_section.hpp"

namespace cmracd::config {

const KeyTable<hal::NullDriverConfig>& null_driver_keys() {
  static const KeyTable<hal::NullDriverConfig> t = [] {
    KeyTable<hal::NullInputConfig> input;
    input.merge(&hal::NullInputConfig::channel, input_channel_keys());
    input.number("value", &hal::NullInputConfig::value, Range::any(), "engineering",
                 "the constant reading");  // converted to raw once, read every tick
    KeyTable<hal::NullDriverConfig> k;
    k.list("inputs", &hal::NullDriverConfig::inputs, input, hal::kMaxInputChannels, "channels, names unique")
        .about("input channels, each with `value`: the constant reading, engineering units (default 0)");
    k.list("outputs", &hal::NullDriverConfig::outputs, output_channel_keys(), hal::kMaxOutputChannels,
           "channels, names unique")
        .about("output channels; writes are accepted and counted");
    return k;
  }();
  return t;
}

namespace {

DriverKind read_driver(const YamlSection& hal) {
  const std::vector<std::string> kinds = {to_string(DriverKind::sim), to_string(DriverKind::null),
                                          to_string(DriverKind::socketcan)};
  if (hal.has("driver")) {
    try {
      (void)hal.text("driver");
    } catch (const ConfigError& e) {
      const bool bare_null = e.rule().size() >= 9 && e.rule().compare(e.rule().size() - 9, 9, "got empty") == 0;
      if (!bare_null) throw;
      throw ConfigError(e.file(), e.line(), e.key_path(),
                        "must be one of sim, null_driver, socketcan; got no value (YAML reads a bare null as no "
                        "value: the null driver is spelled null_driver)");
    }
  }
  const std::string d = hal.choice("driver", kinds);
  if (d == kinds[0]) return DriverKind::sim;
  if (d == kinds[1]) return DriverKind::null;
  return DriverKind::socketcan;
}

hal::NullDriverConfig parse_null_driver(const YamlSection& s) {
  hal::NullDriverConfig c;
  null_driver_keys().read(s, c);
  // Unique names, scalings, safe values in range: hal's rules.
  hal_detail::with_hal_errors_mapped(s, "null_driver", "the built-in defaults",
                                     [&] { (void)std::make_unique<hal::NullDriver>(c); });
  return c;
}

}  // namespace

const char* to_string(DriverKind k) {
  switch (k) {
    case DriverKind::sim: return "sim";
    case DriverKind::null: return "null_driver";
    case DriverKind::socketcan: return "socketcan";
  }
  return "?";
}

HalSelection parse_hal(const YamlSection& hal, double loop_period_s) {
  HalSelection out;
  out.driver = read_driver(hal);
  const std::optional<YamlSection> sim = hal.section_if("sim");
  const std::optional<YamlSection> null_driver = hal.section_if(to_string(DriverKind::null));
  const std::optional<YamlSection> socketcan = hal.section_if(to_string(DriverKind::socketcan));
  hal.finish();  // a misspelt section first: it would otherwise surface as a missing one

  if (out.driver == DriverKind::sim && !sim) hal.fail("sim", "is required when driver is sim (a mapping)");
  if (out.driver == DriverKind::null && !null_driver)
    hal.fail("null_driver", "is required when driver is null_driver (a mapping)");
  if (out.driver == DriverKind::socketcan && !socketcan)
    hal.fail("socketcan", "is required when driver is socketcan (a mapping)");
  if (sim) out.sim = parse_sim(*sim, loop_period_s);
  if (null_driver) out.null_driver = parse_null_driver(*null_driver);
  if (socketcan) out.socketcan = parse_socketcan(*socketcan);
  return out;
}

void write_hal(std::ostream& out, const HalSelection& h) {
  std::ostringstream os;
  use_exact_numbers(os);  // the shortest text that reads back as the same double
  os << "hal:\n  driver: " << to_string(h.driver) << "\n";
  if (h.driver == DriverKind::sim) {
    os << "  sim:\n";
    sim_keys().write(os, h.sim, 4);
  }
  if (h.driver == DriverKind::null) {
    os << "  null_driver:\n";
    null_driver_keys().write(os, h.null_driver, 4);
  }
  if (h.driver == DriverKind::socketcan) {
    os << "  socketcan:\n";
    socketcan_keys().write(os, h.socketcan, 4);
  }
  out << os.str();
}

}  // namespace cmracd::config
