// `supervisor:` read, written and documented from its declarations
// (key_table.hpp). The defaults are daemon/supervisor/supervisor_config.hpp's:
// each detector's own, so its docs row shows them. Rules that need the loop
// period or another key are checked after the table has read the section.
#include "config/supervisor_section.hpp"

#include <cmath>
#include <sstream>

#include "config/exact_numbers.hpp"
#include "config/key_table.hpp"

namespace cmracd::config {

namespace sup = daemon::supervisor;

namespace {

const std::vector<std::pair<std::string, sup::Reaction>> kReactions{
    {"safe", sup::Reaction::safe}, {"ramp", sup::Reaction::ramp}, {"fallback", sup::Reaction::fallback}};

// The response keys every detector shares.
KeyTable<sup::Response> response_keys() {
  KeyTable<sup::Response> t;
  t.boolean("enabled", &sup::Response::enabled, "the detector runs");
  t.number("persistence_s", &sup::Response::persistence_s, Range::non_negative(), "s",
           "the condition must hold this long before the fault is raised")
      .default_shown_as("the detector's, in ticks (docs/supervisor.md)");
  t.boolean("latched", &sup::Response::latched, "latched until acknowledged; false: self-clearing");
  t.choice("reaction", &sup::Response::reaction, kReactions,
           "the safe value, a ramp to it, or the fallback controller (control faults only)");
  return t;
}

// A detector's table: its own thresholds (`extra`), then the response keys.
template <class D>
KeyTable<D> detector(const std::function<void(KeyTable<D>&)>& extra = {}) {
  KeyTable<D> t;
  if (extra) extra(t);
  t.merge(&D::response, response_keys());
  return t;
}

const KeyTable<sup::SupervisorConfig>& supervisor_keys() {
  using C = sup::SupervisorConfig;
  static const KeyTable<C> t = [] {
    KeyTable<C> k;
    k.choice("arm", &C::auto_arm, {{"auto", true}, {"operator", false}},
             "arm at the first tick, or wait for an arm command");
    k.number("ramp_rate_per_s", &C::ramp_rate_per_s, Range::positive(), "actuator unit / s",
             "the `ramp` reaction's rate to the safe value")
        .default_shown_as("the output range per second");
    k.choice("stop", &C::stop_ramp, {{"step", false}, {"ramp", true}},
             "the orderly stop (SIGTERM, SIGINT, the end of --duration) writes the safe value at once, or ramps to it at `ramp_rate_per_s`");
    k.number("clear_s", &C::clear_s, Range::non_negative(), "s",
             "a self-clearing fault's condition must have been absent this long")
        .default_shown_as("10 ticks");
    k.number("reentry_ramp_s", &C::reentry_ramp_s, Range::non_negative(), "s",
             "after a re-entry the command blends from the held value to the controller's over this time")
        .default_shown_as("200 ticks");
    k.integer("refill_ticks", &C::refill_ticks, -1, 1000000, "ticks",
              "adaptation frozen this long after a gap, so the regressors hold fresh samples only")
        .default_means("the law's own need");
    k.section("measurement_lost", &C::measurement_lost, detector<sup::MeasurementLostSettings>());
    k.section("measurement_range", &C::measurement_range, detector<sup::MeasurementRangeSettings>([](auto& d) {
      d.number("margin_fraction", &sup::MeasurementRangeSettings::margin_fraction, Range::closed(0.0, 10.0), "span",
               "y beyond the channel's range by more than this fraction of its span");
    }));
    k.section("measurement_rate", &C::measurement_rate, detector<sup::MeasurementRateSettings>([](auto& d) {
      d.number("max_rate_per_s", &sup::MeasurementRateSettings::max_rate_per_s, Range::positive(), "y unit / s",
               "|dy/dt| between consecutive fresh samples above this")
          .default_shown_as("20 % of the span per tick");
    }));
    k.section("measurement_stuck", &C::measurement_stuck, detector<sup::MeasurementStuckSettings>([](auto& d) {
      using M = sup::MeasurementStuckSettings;
      d.number("window_s", &M::window_s, Range::open_closed(0.0, 1e7), "s", "the window (at least 2 periods)")
          .default_shown_as("1000 ticks");
      d.number("min_std_fraction", &M::min_std_fraction, Range::closed(0.0, 1.0), "span",
               "std(y) over the window below this x span ...");
      d.number("actuator_move_fraction", &M::actuator_move_fraction, Range::closed(0.0, 1.0), "output range",
               "... while u moved more than this x the output range: stuck");
    }));
    k.section("control_nonfinite", &C::control_nonfinite, detector<sup::ControlNonfiniteSettings>());
    k.section("control_pinned", &C::control_pinned, detector<sup::ControlPinnedSettings>());
    k.section("control_identifier", &C::control_identifier, detector<sup::ControlIdentifierSettings>());
    k.section("control_tracking", &C::control_tracking, detector<sup::ControlTrackingSettings>([](auto& d) {
      d.number("band_fraction", &sup::ControlTrackingSettings::band_fraction, Range::open_closed(0.0, 10.0), "span",
               "|y - y_m| beyond this x the measured span");
    }));
    k.section("control_latch", &C::control_latch, detector<sup::ControlLatchSettings>([](auto& d) {
      using L = sup::ControlLatchSettings;
      d.number("min_error_fraction", &L::min_error_fraction, Range::closed(0.0, 10.0), "span",
               "only an error larger than this x span can be a latch-up");
      d.number("shrink_fraction", &L::shrink_fraction, Range::closed(0.0, 1.0), "",
               "per persistence the error must shrink by this fraction of it");
    }));
    k.section("overrun", &C::overrun, detector<sup::OverrunSettings>([](auto& d) {
      using O = sup::OverrunSettings;
      d.integer("max_consecutive", &O::max_consecutive, 1, 1000000, "ticks", "missed deadlines in a row");
      d.integer("max_in_window", &O::max_in_window, 1, 64, "ticks", "or this many missed deadlines ...");
      d.integer("window_ticks", &O::window_ticks, 1, 100000000, "ticks", "... within this many ticks");
    }));
    k.section("hal_read", &C::hal_read, detector<sup::HalReadSettings>());
    k.section("hal_write", &C::hal_write, detector<sup::HalWriteSettings>());
    k.section("estop", &C::estop, detector<sup::EstopSettings>([](auto& d) {
      using E = sup::EstopSettings;
      d.text("channel", &E::channel, "an input of the driver", "the e-stop input", Presence::required);
      d.boolean("active_low", &E::active_low, "pressed (or a broken wire) reads low");
      d.number("threshold", &E::threshold, Range::any(), "input unit", "between released and pressed");
    }))
        .written_if([](const C& c) { return !c.estop.channel.empty(); });
    KeyTable<sup::PlantLimitSettings> limit = detector<sup::PlantLimitSettings>([](auto& d) {
      using P = sup::PlantLimitSettings;
      d.text("channel", &P::channel, "an input of the driver", "the limited input", Presence::required);
      d.number("min", &P::min, Range::any(), "input unit", "lower limit").default_shown_as("none");
      d.number("max", &P::max, Range::any(), "input unit", "upper limit (min, max or both)").default_shown_as("none");
    });
    k.list("plant_limits", &C::plant_limits, limit, sup::kMaxPlantLimits);
    KeyTable<sup::WatchdogSettings> watchdog;
    watchdog.text("channel", &sup::WatchdogSettings::channel, "an output of the driver",
                  "the hardware-watchdog output, toggled while healthy", Presence::required);
    watchdog.number("toggle_period_s", &sup::WatchdogSettings::toggle_period_s, Range::closed(0.0, 3600.0), "s",
                    "time between toggles (at least one period)")
        .default_shown_as("every tick");
    watchdog.number("low", &sup::WatchdogSettings::low, Range::any(), "output unit", "the low level");
    watchdog.number("high", &sup::WatchdogSettings::high, Range::any(), "output unit", "the high level (not low)");
    k.section("watchdog", &C::watchdog, watchdog).written_if([](const C& c) { return !c.watchdog.channel.empty(); });
    KeyTable<sup::ScriptedCommand> command;
    command.number("t_s", &sup::ScriptedCommand::t_s, Range::non_negative(), "s", "when", Presence::required);
    command.choice("command", &sup::ScriptedCommand::command,
                   {{"arm", sup::Command::arm},
                    {"disarm", sup::Command::disarm},
                    {"hold", sup::Command::hold},
                    {"resume", sup::Command::resume},
                    {"acknowledge", sup::Command::acknowledge}},
                   "the operator command given then");
    k.list("commands", &C::commands, command, sup::kMaxScriptedCommands);
    return k;
  }();
  return t;
}

// The rules between keys, and those that need the loop period.
void check_rules(const YamlSection& s, const SupervisorSection& out, double period_s) {
  const sup::SupervisorConfig& c = out.config;
  if (!std::isnan(c.measurement_stuck.window_s) && c.measurement_stuck.window_s < 2.0 * period_s)
    s.section("measurement_stuck").fail("window_s", "must be at least 2 loop periods (" + std::to_string(2.0 * period_s) + " s)");
  if (!std::isnan(c.watchdog.toggle_period_s) && c.watchdog.toggle_period_s < period_s)
    s.section("watchdog").fail("toggle_period_s", "must be at least the loop period (" + std::to_string(period_s) + " s)");
  if (!c.watchdog.channel.empty() && c.watchdog.low == c.watchdog.high)
    s.section("watchdog").fail("high", "must differ from low (the relay sees a toggle)");
  const std::vector<YamlSection> limits = s.has("plant_limits") ? s.sections("plant_limits") : std::vector<YamlSection>{};
  for (std::size_t i = 0; i < limits.size(); ++i) {
    if (!limits[i].has("min") && !limits[i].has("max")) limits[i].fail("", "a plant limit needs min, max or both");
    if (!(c.plant_limits[i].max > c.plant_limits[i].min)) limits[i].fail("max", "must be greater than min");
  }
  // The fallback reaction needs a fallback controller, and answers control faults only
  // (otherwise the measurement or the actuator is what failed).
  const auto reaction = [&](const std::string& key, const sup::Response& r, bool control_fault) {
    if (r.reaction != sup::Reaction::fallback) return;
    if (!control_fault) s.section(key).fail("reaction", "fallback answers control faults only; use safe or ramp");
    if (!out.fallback) s.section(key).fail("reaction", "fallback needs a supervisor.fallback controller");
  };
  reaction("control_nonfinite", c.control_nonfinite.response, true);
  reaction("control_pinned", c.control_pinned.response, true);
  reaction("control_identifier", c.control_identifier.response, true);
  reaction("control_tracking", c.control_tracking.response, true);
  reaction("control_latch", c.control_latch.response, true);
  reaction("measurement_lost", c.measurement_lost.response, false);
  reaction("measurement_range", c.measurement_range.response, false);
  reaction("measurement_rate", c.measurement_rate.response, false);
  reaction("measurement_stuck", c.measurement_stuck.response, false);
  reaction("overrun", c.overrun.response, false);
  reaction("hal_read", c.hal_read.response, false);
  reaction("hal_write", c.hal_write.response, false);
  if (s.has("estop")) reaction("estop", c.estop.response, false);
}

}  // namespace

SupervisorSection parse_supervisor(const std::optional<YamlSection>& section, double period_s) {
  SupervisorSection out;
  if (!section) return out;
  const YamlSection& s = *section;
  if (const auto f = s.section_if("fallback")) out.fallback = parse_controller(*f, period_s);
  supervisor_keys().read(s, out.config);
  check_rules(s, out, period_s);
  return out;
}

std::string describe(const SupervisorSection& section) {
  std::ostringstream os;
  use_exact_numbers(os);
  os << "supervisor:\n";
  supervisor_keys().write(os, section.config, 2);
  if (section.fallback) {
    // The controller's own describe, one level deeper.
    std::istringstream in(describe(*section.fallback));
    std::string l;
    bool first = true;
    while (std::getline(in, l)) {
      os << (first ? "  fallback:" : "  " + l) << "\n";
      first = false;
    }
  }
  return os.str();
}

std::vector<KeyRow> supervisor_key_rows() { return supervisor_keys().rows(); }

}  // namespace cmracd::config
