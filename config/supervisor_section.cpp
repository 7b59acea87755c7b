#include "config/supervisor_section.hpp"

#include <cmath>
#include <sstream>

#include "config/exact_numbers.hpp"
#include "config/quoted_text.hpp"

namespace cmracd::config {

namespace sup = daemon::supervisor;

namespace {

const std::vector<std::string> kReactions{"safe", "ramp", "fallback"};
const std::vector<std::string> kCommands{"arm", "disarm", "hold", "resume", "acknowledge"};

sup::Reaction reaction_from(const std::string& s) {
  if (s == "ramp") return sup::Reaction::ramp;
  if (s == "fallback") return sup::Reaction::fallback;
  return sup::Reaction::safe;
}

sup::Command command_from(const std::string& s) {
  for (std::size_t i = 0; i < kCommands.size(); ++i)
    if (kCommands[i] == s) return static_cast<sup::Command>(i);
  return sup::Command::arm;
}

// The response keys every detector shares; `base` holds the detector's defaults.
void read_response(const YamlSection& s, sup::Response& r) {
  r.enabled = s.boolean_or("enabled", r.enabled);
  if (s.has("persistence_s")) r.persistence_s = s.number("persistence_s", Range::non_negative());
  r.latched = s.boolean_or("latched", r.latched);
  r.reaction = reaction_from(s.choice_or("reaction", sup::to_string(r.reaction), kReactions));
}

template <class Settings, class Extra>
void read_detector(const YamlSection& parent, const std::string& key, Settings& d, Extra extra) {
  const auto s = parent.section_if(key);
  if (!s) return;
  read_response(*s, d.response);
  extra(*s, d);
  s->finish();
}

void read_detector(const YamlSection& parent, const std::string& key, sup::Response& r) {
  const auto s = parent.section_if(key);
  if (!s) return;
  read_response(*s, r);
  s->finish();
}

void write_response(std::ostream& os, const sup::Response& r) {
  os << "enabled: " << (r.enabled ? "true" : "false");
  if (!std::isnan(r.persistence_s)) os << ", persistence_s: " << r.persistence_s;
  os << ", latched: " << (r.latched ? "true" : "false") << ", reaction: " << sup::to_string(r.reaction);
}

}  // namespace

SupervisorSection parse_supervisor(const std::optional<YamlSection>& section, double period_s) {
  SupervisorSection out;
  sup::SupervisorConfig& c = out.config;
  if (!section) return out;
  const YamlSection& s = *section;
  c.auto_arm = s.choice_or("arm", "auto", {"auto", "operator"}) == "auto";
  if (s.has("ramp_rate_per_s")) c.ramp_rate_per_s = s.number("ramp_rate_per_s", Range::positive());
  if (s.has("clear_s")) c.clear_s = s.number("clear_s", Range::non_negative());
  if (s.has("reentry_ramp_s")) c.reentry_ramp_s = s.number("reentry_ramp_s", Range::non_negative());
  c.refill_ticks = static_cast<int>(s.integer_or("refill_ticks", -1, -1, 1000000));

  read_detector(s, "measurement_lost", c.measurement_lost.response);
  read_detector(s, "measurement_range", c.measurement_range, [](const YamlSection& d, auto& m) {
    m.margin_fraction = d.number_or("margin_fraction", m.margin_fraction, Range::closed(0.0, 10.0));
  });
  read_detector(s, "measurement_rate", c.measurement_rate, [](const YamlSection& d, auto& m) {
    if (d.has("max_rate_per_s")) m.max_rate_per_s = d.number("max_rate_per_s", Range::positive());
  });
  read_detector(s, "measurement_stuck", c.measurement_stuck, [period_s](const YamlSection& d, auto& m) {
    if (d.has("window_s")) m.window_s = d.number("window_s", Range::closed(2.0 * period_s, 1e7));
    m.min_std_fraction = d.number_or("min_std_fraction", m.min_std_fraction, Range::closed(0.0, 1.0));
    m.actuator_move_fraction = d.number_or("actuator_move_fraction", m.actuator_move_fraction, Range::closed(0.0, 1.0));
  });
  read_detector(s, "control_nonfinite", c.control_nonfinite.response);
  read_detector(s, "control_pinned", c.control_pinned.response);
  read_detector(s, "control_identifier", c.control_identifier.response);
  read_detector(s, "control_tracking", c.control_tracking, [](const YamlSection& d, auto& m) {
    m.band_fraction = d.number_or("band_fraction", m.band_fraction, Range::open_closed(0.0, 10.0));
  });
  read_detector(s, "control_latch", c.control_latch, [](const YamlSection& d, auto& m) {
    m.min_error_fraction = d.number_or("min_error_fraction", m.min_error_fraction, Range::closed(0.0, 10.0));
    m.shrink_fraction = d.number_or("shrink_fraction", m.shrink_fraction, Range::closed(0.0, 1.0));
  });
  read_detector(s, "overrun", c.overrun, [](const YamlSection& d, auto& m) {
    m.max_consecutive = static_cast<int>(d.integer_or("max_consecutive", m.max_consecutive, 1, 1000000));
    m.max_in_window = static_cast<int>(d.integer_or("max_in_window", m.max_in_window, 1, 64));
    m.window_ticks = static_cast<int>(d.integer_or("window_ticks", m.window_ticks, 1, 100000000));
  });
  read_detector(s, "hal_read", c.hal_read.response);
  read_detector(s, "hal_write", c.hal_write.response);
  read_detector(s, "estop", c.estop, [](const YamlSection& d, auto& m) {
    m.channel = d.text("channel");
    m.active_low = d.boolean_or("active_low", m.active_low);
    m.threshold = d.number_or("threshold", m.threshold, Range::any());
  });
  for (const YamlSection& l : s.sections("plant_limits")) {
    sup::PlantLimitSettings p;
    p.channel = l.text("channel");
    if (l.has("min")) p.min = l.number("min", Range::any());
    if (l.has("max")) p.max = l.number("max", Range::any());
    if (!l.has("min") && !l.has("max")) l.fail("", "a plant limit needs min, max or both");
    if (!(p.max > p.min)) l.fail("max", "must be greater than min");
    read_response(l, p.response);
    l.finish();
    c.plant_limits.push_back(p);
  }
  if (c.plant_limits.size() > sup::kMaxPlantLimits)
    s.fail("plant_limits", "at most " + std::to_string(sup::kMaxPlantLimits) + " limits");
  if (const auto w = s.section_if("watchdog")) {
    c.watchdog.channel = w->text("channel");
    if (w->has("toggle_period_s")) c.watchdog.toggle_period_s = w->number("toggle_period_s", Range::closed(period_s, 3600.0));
    c.watchdog.low = w->number_or("low", 0.0, Range::any());
    c.watchdog.high = w->number_or("high", 1.0, Range::any());
    if (c.watchdog.low == c.watchdog.high) w->fail("high", "must differ from low (the relay sees a toggle)");
    w->finish();
  }
  for (const YamlSection& e : s.sections("commands")) {
    sup::ScriptedCommand cmd;
    cmd.t_s = e.number("t_s", Range::non_negative());
    cmd.command = command_from(e.choice("command", kCommands));
    e.finish();
    c.commands.push_back(cmd);
  }
  if (c.commands.size() > sup::kMaxScriptedCommands)
    s.fail("commands", "at most " + std::to_string(sup::kMaxScriptedCommands) + " commands");
  if (const auto f = s.section_if("fallback")) out.fallback = parse_controller(*f, period_s);
  // A reaction that needs the fallback without one is refused here, at its key.
  const auto needs_fallback = [&](const std::string& key, const sup::Response& r) {
    if (r.reaction == sup::Reaction::fallback && !out.fallback)
      s.section(key).fail("reaction", "fallback needs a supervisor.fallback controller");
  };
  needs_fallback("control_nonfinite", c.control_nonfinite.response);
  needs_fallback("control_pinned", c.control_pinned.response);
  needs_fallback("control_identifier", c.control_identifier.response);
  needs_fallback("control_tracking", c.control_tracking.response);
  needs_fallback("control_latch", c.control_latch.response);
  // Only control faults may be answered by the fallback: the measurement or the actuator is what failed otherwise.
  const auto control_only = [&](const std::string& key, const sup::Response& r) {
    if (r.reaction == sup::Reaction::fallback)
      s.section(key).fail("reaction", "fallback answers control faults only; use safe or ramp");
  };
  control_only("measurement_lost", c.measurement_lost.response);
  control_only("measurement_range", c.measurement_range.response);
  control_only("measurement_rate", c.measurement_rate.response);
  control_only("measurement_stuck", c.measurement_stuck.response);
  control_only("overrun", c.overrun.response);
  control_only("hal_read", c.hal_read.response);
  control_only("hal_write", c.hal_write.response);
  if (s.has("estop")) control_only("estop", c.estop.response);
  s.finish();
  return out;
}

std::string describe(const SupervisorSection& section) {
  const sup::SupervisorConfig& c = section.config;
  std::ostringstream os;
  use_exact_numbers(os);
  os << "supervisor:\n  arm: " << (c.auto_arm ? "auto" : "operator") << "\n";
  if (!std::isnan(c.ramp_rate_per_s)) os << "  ramp_rate_per_s: " << c.ramp_rate_per_s << "\n";
  if (!std::isnan(c.clear_s)) os << "  clear_s: " << c.clear_s << "\n";
  if (!std::isnan(c.reentry_ramp_s)) os << "  reentry_ramp_s: " << c.reentry_ramp_s << "\n";
  os << "  refill_ticks: " << c.refill_ticks << "\n";
  const auto line = [&os](const char* key, const sup::Response& r, const std::string& extra = "") {
    os << "  " << key << ": {" << extra;
    write_response(os, r);
    os << "}\n";
  };
  const auto num = [](const char* key, double v) {
    std::ostringstream o;
    use_exact_numbers(o);
    o << key << ": " << v << ", ";
    return o.str();
  };
  line("measurement_lost", c.measurement_lost.response);
  line("measurement_range", c.measurement_range.response, num("margin_fraction", c.measurement_range.margin_fraction));
  line("measurement_rate", c.measurement_rate.response,
       std::isnan(c.measurement_rate.max_rate_per_s) ? "" : num("max_rate_per_s", c.measurement_rate.max_rate_per_s));
  const auto& st = c.measurement_stuck;
  line("measurement_stuck", st.response,
       (std::isnan(st.window_s) ? std::string() : num("window_s", st.window_s)) +
           num("min_std_fraction", st.min_std_fraction) + num("actuator_move_fraction", st.actuator_move_fraction));
  line("control_nonfinite", c.control_nonfinite.response);
  line("control_pinned", c.control_pinned.response);
  line("control_identifier", c.control_identifier.response);
  line("control_tracking", c.control_tracking.response, num("band_fraction", c.control_tracking.band_fraction));
  line("control_latch", c.control_latch.response,
       num("min_error_fraction", c.control_latch.min_error_fraction) +
           num("shrink_fraction", c.control_latch.shrink_fraction));
  line("overrun", c.overrun.response,
       "max_consecutive: " + std::to_string(c.overrun.max_consecutive) +
           ", max_in_window: " + std::to_string(c.overrun.max_in_window) +
           ", window_ticks: " + std::to_string(c.overrun.window_ticks) + ", ");
  line("hal_read", c.hal_read.response);
  line("hal_write", c.hal_write.response);
  if (!c.estop.channel.empty())
    line("estop", c.estop.response,
         "channel: " + quoted_text(c.estop.channel) + ", active_low: " + (c.estop.active_low ? "true" : "false") + ", " +
             num("threshold", c.estop.threshold));
  if (!c.plant_limits.empty()) {
    os << "  plant_limits:\n";
    for (const auto& l : c.plant_limits) {
      os << "    - {channel: " << quoted_text(l.channel) << ", ";
      if (std::isfinite(l.min)) os << "min: " << l.min << ", ";
      if (std::isfinite(l.max)) os << "max: " << l.max << ", ";
      write_response(os, l.response);
      os << "}\n";
    }
  }
  if (!c.watchdog.channel.empty()) {
    os << "  watchdog: {channel: " << quoted_text(c.watchdog.channel);
    if (!std::isnan(c.watchdog.toggle_period_s)) os << ", toggle_period_s: " << c.watchdog.toggle_period_s;
    os << ", low: " << c.watchdog.low << ", high: " << c.watchdog.high << "}\n";
  }
  if (!c.commands.empty()) {
    os << "  commands:\n";
    for (const auto& cmd : c.commands) os << "    - {t_s: " << cmd.t_s << ", command: " << sup::to_string(cmd.command) << "}\n";
  }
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

}  // namespace cmracd::config
