#include "config/sim_section.hpp"

#include <climits>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <tuple>

#include "config/channel_section.hpp"
#include "config/hal_field_mapping.hpp"
#include "config/sim_plant_section.hpp"
#include "hal/sim/bench_presets.hpp"

namespace cmracd::config {

namespace sim = hal::sim;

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

// The YAML spells enumerators as hal's to_string() does; the options are
// built from it so that a renamed or added enumerator cannot drift apart.
template <class E>
std::vector<std::pair<std::string, E>> options_of(E last) {
  std::vector<std::pair<std::string, E>> options;
  for (int i = 0; i <= static_cast<int>(last); ++i) options.emplace_back(sim::to_string(static_cast<E>(i)), static_cast<E>(i));
  return options;
}

// A scheduled value's range is its parameter's.
std::string schedule_value_rule(const sim::ScheduleEntry& e) {
  Range rule = Range::any();  // gain_scale, output_offset
  if (e.parameter == sim::ScheduledParameter::time_constant_scale) rule = Range::positive();
  if (e.parameter == sim::ScheduledParameter::ambient_degc) rule = Range{-273.15, 1e308, false, false};
  if (e.parameter == sim::ScheduledParameter::speed_rpm) rule = Range::non_negative();
  return rule.contains(e.value) ? "" : rule.describe() + ", got " + hal::format_value(e.value);
}

KeyTable<sim::ScheduleEntry> schedule_entry_keys() {
  using E = sim::ScheduleEntry;
  KeyTable<E> k;
  k.number("time_s", &E::time_s, Range::non_negative(), "s since the run's first read", "when", Presence::required)
      .allowed("≥ 0, ≥ the previous entry's");  // non-decreasing: hal's check
  k.choice("parameter", &E::parameter, options_of(sim::ScheduledParameter::speed_rpm), "what changes",
           Presence::required)
      .allowed("`gain_scale`, `output_offset` (every plant); `time_constant_scale`, `ambient_degc` "
               "(`first_order_thermal`); `speed_rpm` (`water_brake`)");
  k.number("value", &E::value, Range::any(), "the parameter's", "the new value (a scale is absolute, not cumulative)",
           Presence::required)
      .allowed("`time_constant_scale` > 0; `speed_rpm` ≥ 0; `ambient_degc` ≥ −273.15; others finite")
      .rule(schedule_value_rule);
  return k;
}

// A fault's value: raw units, or seconds for a stall; what it needs depends on the kind.
void read_fault_value(const YamlSection& e, sim::FaultEvent& f, Over) {
  using K = sim::FaultKind;
  if (f.kind == K::out_of_range || f.kind == K::spike) f.value = e.number("value", Range::any());
  else if (f.kind == K::stall) f.value = e.number("value", Range::open_closed(0.0, 60.0));
  else if (f.kind == K::stuck) f.value = e.number_or("value", f.value, Range::any());  // absent: its first sample
  else if (e.has("value")) e.fail("value", "applies only to faults of kind stuck, out_of_range, spike and stall");
}

KeyTable<sim::FaultEvent> fault_keys() {
  using F = sim::FaultEvent;
  KeyTable<F> k;
  k.choice("kind", &F::kind, options_of(sim::FaultKind::stall), "the fault", Presence::required);
  k.number("start_s", &F::start_s, Range::non_negative(), "s since the run's first read", "when it starts",
           Presence::required);
  k.bound("duration_s", &F::duration_s, Range::positive(), kInf, "s", "how long (at least one tick)")
      .default_means("to the end");
  k.custom(
      "value", read_fault_value,
      [](std::ostream& os, const F& f, int indent) {
        if (!std::isnan(f.value)) os << std::string(static_cast<std::size_t>(indent), ' ') << "value: " << f.value << "\n";
      },
      {{"value", "number", "raw (`stall`: s)",
        "`stuck`: the sample of the first faulty tick; `out_of_range`, `spike`, `stall`: required",
        "finite (`stall`: (0, 60]); only for `stuck`, `out_of_range`, `spike`, `stall`",
        "the raw value the sample freezes at / reads / jumps by; a stall's length"}});
  return k;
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

const KeyTable<sim::ActuatorModelConfig>& actuator_keys() {
  using C = sim::ActuatorModelConfig;
  static const KeyTable<C> t = [] {
    KeyTable<C> k;
    // Equal lengths, order: hal's LookupTable. [] and [] remove a preset's table.
    k.numbers("lut_input", &C::lut_input, 0, sim::kMaxLookupPoints, "plant input", "the table's breakpoints")
        .allowed("0 .. 128 finite numbers, strictly increasing; with `lut_output`");
    k.numbers("lut_output", &C::lut_output, 0, sim::kMaxLookupPoints, "plant input",
              "the values at the breakpoints (held beyond the ends)")
        .allowed("as many as `lut_input`; with it");
    k.custom(
        "lut_power_electronics",
        [](const YamlSection& s, C& c, Over) {
          const bool has_in = s.has("lut_input");
          const bool has_out = s.has("lut_output");
          const auto pe = s.section_if("lut_power_electronics");
          if (pe && (has_in || has_out))
            s.fail(has_in ? "lut_input" : "lut_output", "cannot be given with lut_power_electronics (both set the table)");
          if (has_in != has_out)
            s.fail(has_in ? "lut_input" : "lut_output",
                   std::string("needs ") + (has_in ? "lut_output" : "lut_input") + " too (a table is given whole)");
          if (pe) read_power_electronics(*pe, c);
        },
        [](std::ostream&, const C&, int) {},  // written as the table it gives
        {{"lut_power_electronics", "mapping", "—", "—", "not with `lut_input`/`lut_output`",
          "the heater's table, generated (below)"}});
    k.number("lag_time_constant_s", &C::lag_time_constant_s, Range::non_negative(), "s", "first-order lag")
        .default_means("none");
    k.bound("rate_limit_per_s", &C::rate_limit_per_s, Range::positive(), kInf, "plant input / s", "travel speed");
    k.number("dead_band", &C::dead_band, Range::non_negative(), "plant input", "total width of the backlash band");
    k.bound("min", &C::min, Range::any(), -kInf, "plant input", "lower travel limit").allowed("finite");
    k.bound("max", &C::max, Range::any(), kInf, "plant input", "upper travel limit")
        .allowed("finite, > `min`");  // hal's check, at this key
    return k;
  }();
  return t;
}

const KeyTable<sim::SensorModelConfig>& sensor_keys() {
  using C = sim::SensorModelConfig;
  static const KeyTable<C> t = [] {
    KeyTable<C> k;
    k.number("lag_time_constant_s", &C::lag_time_constant_s, Range::non_negative(), "s", "sensor lag")
        .default_means("none");
    k.number("bias_raw", &C::bias_raw, Range::any(), "raw", "constant offset");
    k.number("white_sigma_raw", &C::white_sigma_raw, Range::non_negative(), "raw", "std of the white noise");
    k.number("coloured_sigma_raw", &C::coloured_sigma_raw, Range::non_negative(), "raw",
             "σ of the AR(1) driving noise, c(k) = a c(k−1) + σ w(k)");
    k.number("coloured_pole", &C::coloured_pole, Range::open(-1.0, 1.0), "—",
             "a of the AR(1) (stationary variance σ²/(1 − a²))");  // a stable AR(1)
    k.bound("clip_min_raw", &C::clip_min_raw, Range::any(), -kInf, "raw", "lower amplifier rail").allowed("finite");
    k.bound("clip_max_raw", &C::clip_max_raw, Range::any(), kInf, "raw", "upper amplifier rail")
        .allowed("finite, > `clip_min_raw`");
    k.integer("adc_bits", &C::adc_bits, 0, 24, "bits", "ADC resolution").default_means("no quantization");
    k.number("adc_min_raw", &C::adc_min_raw, Range::any(), "raw", "ADC range low end");
    k.number("adc_max_raw", &C::adc_max_raw, Range::any(), "raw", "ADC range high end")
        .allowed("finite, > `adc_min_raw` (with `adc_bits` > 0)");
    return k;
  }();
  return t;
}

namespace {

// An optional channel or transducer: read over `base` when written, and
// written back when present.
template <class T>
void optional_key(KeyTable<sim::SimDriverConfig>& k, const std::string& name, std::optional<T> sim::SimDriverConfig::*field,
                  std::function<void(const YamlSection&, std::optional<T>&)> read,
                  std::function<void(std::ostream&, const T&, int)> write, KeyRow row) {
  k.custom(
      name,
      [=](const YamlSection& s, sim::SimDriverConfig& c, Over) {
        if (const auto section = s.section_if(name)) read(*section, c.*field);
      },
      [=](std::ostream& os, const sim::SimDriverConfig& c, int indent) {
        if (c.*field) write(os, *(c.*field), indent);
      },
      {std::move(row)});
}

// A digital channel of the bench for the supervisor: read over the sim's
// own (`digital`) when written, written back when present.
template <class Channel>
void optional_channel_key(KeyTable<sim::SimDriverConfig>& k, const std::string& name,
                          std::optional<Channel> sim::SimDriverConfig::*field, const KeyTable<Channel>& keys,
                          Channel digital, const std::string& allowed, const std::string& meaning) {
  optional_key<Channel>(
      k, name, field,
      [&keys, digital](const YamlSection& s, std::optional<Channel>& c) {
        Channel channel = c.value_or(digital);
        keys.read(s, channel, Over::preset);
        c = channel;
      },
      [name, &keys](std::ostream& os, const Channel& c, int indent) {
        os << std::string(static_cast<std::size_t>(indent), ' ') << name << ":\n";
        keys.write(os, c, indent + 2);
      },
      {name, "mapping", "—", "none", allowed, meaning});
}

}  // namespace

const KeyTable<sim::SimDriverConfig>& sim_keys() {
  using C = sim::SimDriverConfig;
  static const KeyTable<C> t = [] {
    KeyTable<C> k;
    k.custom(
        "preset", [](const YamlSection&, C&, Over) {}, [](std::ostream&, const C&, int) {},  // read by parse_sim
        {{"preset", "word", "—", "`none`", "`none`, `air_heater`, `water_brake`, `water_brake_arx`",
          "the bench to start from (below)"}});
    k.integer("seed", &C::seed, 0, LONG_MAX, "", "the random streams' seed; same seed, same run bit for bit")
        .allowed("0 .. 2⁶³−1");
    k.number("initial_input", &C::initial_input, Range::any(), "plant input",
             "the command at which actuator, delay and plant start at rest");
    k.integer("input_delay_samples", &C::input_delay_samples, 0, sim::kMaxDelaySamples, "ticks",
              "pure delay between actuator and plant");
    k.integer("max_catch_up_ticks", &C::max_catch_up_ticks, 1, 1'000'000, "ticks",
              "a read later than this skips ahead (counted)");
    k.custom(
        "plant",
        [](const YamlSection& s, C& c, Over over) {
          if (over == Over::defaults) c.plant = parse_plant(s.section("plant"), nullptr);
          else if (const auto p = s.section_if("plant")) c.plant = parse_plant(*p, &c.plant);
        },
        [](std::ostream& os, const C& c, int indent) {
          os << std::string(static_cast<std::size_t>(indent), ' ') << "plant:\n";
          plant_keys().write(os, c.plant, indent + 2);
        },
        {{"plant", "mapping", "—", "preset's; required without", "below", "the plant"}});
    k.section("actuator", &C::actuator, actuator_keys()).about("actuator dynamics").default_is("preset's, else ideal");
    k.section("sensor", &C::sensor, sensor_keys()).about("measurement chain").default_is("preset's, else ideal");
    k.list("schedule", &C::schedule, schedule_entry_keys(), sim::kMaxScheduleEntries)
        .about("parameter changes during the run")
        .default_is("preset's, else none");
    k.list("faults", &C::faults, fault_keys(), sim::kMaxFaultEvents, "events")
        .about("scripted faults")
        .default_is("preset's, else none");
    // The channels the loop sees, whose names the rest of the profile refers to.
    k.section("measurement", &C::measurement, input_channel_keys(), Presence::unless_preset)
        .about("the measured channel (input 0)")
        .allowed("an input channel");
    k.section("command", &C::command, output_channel_keys(), Presence::unless_preset)
        .about("the actuator channel (output 0)")
        .allowed("an output channel");
    // The bench's digital channels for the supervisor (e-stop in, watchdog out): optional.
    optional_channel_key(k, "estop", &C::estop, input_channel_keys(), sim::SimDriver::digital_input("estop"),
                         "an input channel", "the e-stop input (0/1) for the supervisor");
    optional_channel_key(k, "watchdog", &C::watchdog, output_channel_keys(),
                         sim::SimDriver::digital_output("watchdog"), "an output channel",
                         "the hardware-watchdog output for the supervisor");
    for (const auto& [name, field, meaning] :
         {std::tuple{"actuator_transducer", &C::actuator_transducer,
                     "the physics raw → plant input, if it differs from the command's calibration"},
          std::tuple{"sensor_transducer", &C::sensor_transducer,
                     "the physics plant output → raw, if it differs from the measurement's calibration"}}) {
      const std::string key = name;
      optional_key<hal::LinearScaling>(
          k, key, field, [](const YamlSection& s, std::optional<hal::LinearScaling>& c) { c = parse_scaling(s); },
          [key](std::ostream& os, const hal::LinearScaling& s, int indent) { write_scaling(os, key, s, indent); },
          {key, "scaling", "—", "the channel's scaling", "a scaling", meaning});
    }
    return k;
  }();
  return t;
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
  // Every key written next to a preset replaces that one value of it (sim_section.hpp).
  sim_keys().read_keys(s, c, from_preset ? Over::preset : Over::defaults);
  check_arx_preset_period(s, preset, c.plant, period_s);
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
