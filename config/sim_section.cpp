#include "config/sim_section.hpp"

#include <climits>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "config/channel_section.hpp"
#include "config/hal_field_mapping.hpp"
#include "config/sim_plant_section.hpp"
#include "hal/sim/bench_presets.hpp"

namespace cmracd::config {

namespace sim = hal::sim;
using hal_detail::bound_or;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

const std::vector<std::string> kPresets = {"none", "air_heater", "water_brake", "water_brake_arx"};

sim::SimDriverConfig preset_config(const std::string& name) {
  if (name == "air_heater") return sim::air_heater_bench();
  if (name == "water_brake") return sim::water_brake_bench(false);
  if (name == "water_brake_arx") return sim::water_brake_bench(true);
  return sim::SimDriverConfig{};
}

// The seed's ARX model of the brake was identified at 1 ms (seed §3.1.4); at
// any other period its coefficients describe a different plant. The
// nonlinear brake (preset water_brake) is continuous-time and runs at any.
void check_arx_preset_period(const YamlSection& s, const std::string& preset, const sim::PlantConfig& plant,
                             double period_s) {
  if (preset != "water_brake_arx" || plant.kind != sim::PlantKind::arx) return;
  const auto p = s.section_if("plant");
  if (p && p->has("a") && p->has("b")) return;  // the profile's own model, at its own period
  if (std::fabs(period_s - 1e-3) > 1e-12)
    s.fail("preset", "water_brake_arx is the seed's ARX model identified at a 1 ms period, but the loop period "
                     "(loop.period_s) is " + hal::format_value(period_s) +
                         " s; use preset water_brake (the continuous-time brake) or give plant a and b");
}

// The YAML spells enumerators as hal's to_string() does; the lists are
// built from it so that a renamed or added enumerator cannot drift apart.
template <class E>
std::vector<std::string> names_of(int count) {
  std::vector<std::string> names;
  for (int i = 0; i < count; ++i) names.emplace_back(sim::to_string(static_cast<E>(i)));
  return names;
}

template <class E>
E enum_from(const std::vector<std::string>& names, const std::string& name) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<E>(i);
  return E{};  // unreachable: choice() admits only the names
}

const std::vector<std::string>& parameter_names() {
  static const std::vector<std::string> names =
      names_of<sim::ScheduledParameter>(static_cast<int>(sim::ScheduledParameter::speed_rpm) + 1);
  return names;
}

const std::vector<std::string>& fault_names() {
  static const std::vector<std::string> names =
      names_of<sim::FaultKind>(static_cast<int>(sim::FaultKind::stall) + 1);
  return names;
}

void read_power_electronics(const YamlSection& pe, sim::ActuatorModelConfig& c) {
  const double step_v = pe.number_or("step_v", 0.5, Range::positive());
  const double bump_v = pe.number_or("bump_v", 0.1, Range::open(-step_v / 2.0, step_v / 2.0));
  const double max_v = pe.number_or("max_v", 5.0, Range{step_v, 1e308, false, false});
  pe.finish();
  // One breakpoint every step_v / 2 from 0 V, plus the end (actuator_model.cpp).
  const double points = std::floor(max_v / (step_v / 2.0) + 1e-9) + 2.0;
  if (points > static_cast<double>(sim::kMaxLookupPoints))
    pe.fail("max_v", "gives " + hal::format_value(points) + " table points at step_v " + hal::format_value(step_v) +
                         "; at most " + std::to_string(sim::kMaxLookupPoints));
  try {
    const sim::ActuatorModelConfig lut = sim::power_electronics_lut(step_v, bump_v, max_v);
    c.lut_input = lut.lut_input;
    c.lut_output = lut.lut_output;
  } catch (const hal::ConfigurationError& e) {
    pe.fail("", e.rule());
  }
}

}  // namespace

sim::ActuatorModelConfig parse_actuator(const YamlSection& s, const sim::ActuatorModelConfig& base) {
  sim::ActuatorModelConfig c = base;
  const bool has_in = s.has("lut_input");
  const bool has_out = s.has("lut_output");
  const auto pe = s.section_if("lut_power_electronics");
  if (pe && (has_in || has_out))
    s.fail(has_in ? "lut_input" : "lut_output", "cannot be given with lut_power_electronics (both set the table)");
  if (has_in != has_out)
    s.fail(has_in ? "lut_input" : "lut_output",
           std::string("needs ") + (has_in ? "lut_output" : "lut_input") + " too (a table is given whole)");
  // [] and [] remove a preset's table. Equal lengths, order: hal's LookupTable.
  c.lut_input = s.numbers_if("lut_input", 0, sim::kMaxLookupPoints).value_or(c.lut_input);
  c.lut_output = s.numbers_if("lut_output", 0, sim::kMaxLookupPoints).value_or(c.lut_output);
  if (pe) read_power_electronics(*pe, c);
  c.lag_time_constant_s = s.number_or("lag_time_constant_s", base.lag_time_constant_s, Range::non_negative());
  c.rate_limit_per_s = bound_or(s, "rate_limit_per_s", base.rate_limit_per_s, Range::positive(), kInf);
  c.dead_band = s.number_or("dead_band", base.dead_band, Range::non_negative());
  c.min = bound_or(s, "min", base.min, Range::any(), -kInf);
  c.max = bound_or(s, "max", base.max, Range::any(), kInf);  // > min: hal's check, at this key
  s.finish();
  return c;
}

sim::SensorModelConfig parse_sensor(const YamlSection& s, const sim::SensorModelConfig& base) {
  sim::SensorModelConfig c;
  c.lag_time_constant_s = s.number_or("lag_time_constant_s", base.lag_time_constant_s, Range::non_negative());
  c.bias_raw = s.number_or("bias_raw", base.bias_raw, Range::any());
  c.white_sigma_raw = s.number_or("white_sigma_raw", base.white_sigma_raw, Range::non_negative());
  c.coloured_sigma_raw = s.number_or("coloured_sigma_raw", base.coloured_sigma_raw, Range::non_negative());
  c.coloured_pole = s.number_or("coloured_pole", base.coloured_pole, Range::open(-1.0, 1.0));  // a stable AR(1)
  c.clip_min_raw = bound_or(s, "clip_min_raw", base.clip_min_raw, Range::any(), -kInf);
  c.clip_max_raw = bound_or(s, "clip_max_raw", base.clip_max_raw, Range::any(), kInf);
  c.adc_bits = static_cast<int>(s.integer_or("adc_bits", base.adc_bits, 0, 24));
  c.adc_min_raw = s.number_or("adc_min_raw", base.adc_min_raw, Range::any());
  c.adc_max_raw = s.number_or("adc_max_raw", base.adc_max_raw, Range::any());
  s.finish();
  return c;
}

std::vector<sim::ScheduleEntry> parse_schedule(const YamlSection& simsec) {
  const std::vector<YamlSection> entries = simsec.sections("schedule");
  if (entries.size() > sim::kMaxScheduleEntries)
    simsec.fail("schedule", "at most " + std::to_string(sim::kMaxScheduleEntries) + " entries, got " +
                                std::to_string(entries.size()));
  std::vector<sim::ScheduleEntry> out;
  for (const YamlSection& e : entries) {
    sim::ScheduleEntry entry;
    entry.time_s = e.number("time_s", Range::non_negative());  // non-decreasing: hal's check
    const std::string name = e.choice("parameter", parameter_names());
    Range rule = Range::any();  // gain_scale, output_offset
    if (name == "time_constant_scale") rule = Range::positive();
    if (name == "ambient_degc") rule = Range{-273.15, 1e308, false, false};
    if (name == "speed_rpm") rule = Range::non_negative();
    entry.value = e.number("value", rule);
    entry.parameter = enum_from<sim::ScheduledParameter>(parameter_names(), name);
    e.finish();
    out.push_back(entry);
  }
  return out;
}

std::vector<sim::FaultEvent> parse_faults(const YamlSection& simsec) {
  const std::vector<YamlSection> events = simsec.sections("faults");
  if (events.size() > sim::kMaxFaultEvents)
    simsec.fail("faults", "at most " + std::to_string(sim::kMaxFaultEvents) + " events, got " +
                              std::to_string(events.size()));
  std::vector<sim::FaultEvent> out;
  for (const YamlSection& e : events) {
    sim::FaultEvent event;
    event.kind = enum_from<sim::FaultKind>(fault_names(), e.choice("kind", fault_names()));
    event.start_s = e.number("start_s", Range::non_negative());
    event.duration_s = bound_or(e, "duration_s", kInf, Range::positive(), kInf);  // absent or none: to the end
    // Raw units. stuck: absent holds the sample of the fault's first tick.
    if (event.kind == sim::FaultKind::out_of_range || event.kind == sim::FaultKind::spike)
      event.value = e.number("value", Range::any());
    else if (event.kind == sim::FaultKind::stall) event.value = e.number("value", Range::open_closed(0.0, 60.0));
    else if (event.kind == sim::FaultKind::stuck) event.value = e.number_or("value", event.value, Range::any());
    else if (e.has("value")) e.fail("value", "applies only to faults of kind stuck, out_of_range, spike and stall");
    e.finish();
    out.push_back(event);
  }
  return out;
}

sim::SimDriverConfig parse_sim(const YamlSection& s, double period_s) {
  if (!(period_s > 0.0) || !std::isfinite(period_s))
    s.fail("", "runs at the loop period (loop.period_s), which must be finite and > 0, got " +
                   hal::format_value(period_s));
  const std::string preset = s.choice_or("preset", "none", kPresets);
  const bool from_preset = preset != "none";
  const sim::SimDriverConfig base = preset_config(preset);

  sim::SimDriverConfig c = base;
  c.period_s = period_s;
  c.seed = static_cast<std::uint64_t>(s.integer_or("seed", static_cast<long>(base.seed), 0, LONG_MAX));
  c.initial_input = s.number_or("initial_input", base.initial_input, Range::any());
  c.input_delay_samples =
      static_cast<int>(s.integer_or("input_delay_samples", base.input_delay_samples, 0, sim::kMaxDelaySamples));
  c.max_catch_up_ticks = static_cast<int>(s.integer_or("max_catch_up_ticks", base.max_catch_up_ticks, 1, 1'000'000));

  if (!from_preset) c.plant = parse_plant(s.section("plant"), nullptr);
  else if (const auto p = s.section_if("plant")) c.plant = parse_plant(*p, &base.plant);
  check_arx_preset_period(s, preset, c.plant, period_s);

  if (const auto a = s.section_if("actuator")) c.actuator = parse_actuator(*a, base.actuator);
  if (const auto n = s.section_if("sensor")) c.sensor = parse_sensor(*n, base.sensor);
  if (s.has("schedule")) c.schedule = parse_schedule(s);
  else (void)s.sections("schedule");  // known key, for finish()'s list
  if (s.has("faults")) c.faults = parse_faults(s);
  else (void)s.sections("faults");

  // The channels the loop sees: required without a preset, whose names the
  // rest of the profile refers to.
  if (const auto m = from_preset ? s.section_if("measurement") : std::optional(s.section("measurement"))) {
    c.measurement = read_input_channel(*m, from_preset ? &base.measurement : nullptr);
    m->finish();
  }
  if (const auto m = from_preset ? s.section_if("command") : std::optional(s.section("command"))) {
    c.command = read_output_channel(*m, from_preset ? &base.command : nullptr);
    m->finish();
  }
  // The bench's digital channels for the supervisor (e-stop in, watchdog out): optional.
  if (const auto m = s.section_if("estop")) {
    const hal::InputChannelConfig base_estop = c.estop.value_or(sim::SimDriver::digital_input("estop"));
    c.estop = read_input_channel(*m, &base_estop);
    m->finish();
  }
  if (const auto m = s.section_if("watchdog")) {
    const hal::OutputChannelConfig base_watchdog = c.watchdog.value_or(sim::SimDriver::digital_output("watchdog"));
    c.watchdog = read_output_channel(*m, &base_watchdog);
    m->finish();
  }
  if (const auto t = s.section_if("actuator_transducer")) c.actuator_transducer = parse_scaling(*t);
  if (const auto t = s.section_if("sensor_transducer")) c.sensor_transducer = parse_scaling(*t);
  s.finish();

  // Cross-field rules (limits in order, schedule parameters that apply to
  // the plant, safe value in range, an equilibrium at initial_input, a
  // finite ZOH) are hal's: run them all by building the driver once.
  const std::string origin =
      from_preset ? "preset '" + preset + "' or the built-in defaults" : std::string("the built-in defaults");
  hal_detail::with_hal_errors_mapped(s, "sim", origin, [&] { (void)std::make_unique<sim::SimDriver>(c); });
  return c;
}

}  // namespace cmracd::config
