#include "config/sim_plant_section.hpp"

#include <stdexcept>
#include <vector>

#include "hal/sim/discrete_model.hpp"
#include "hal/sim/zoh.hpp"

namespace cmracd::config {

namespace sim = hal::sim;

namespace {

// The absolute zero bounds every temperature a profile may name.
const Range kTemperatureDegc{-273.15, 1e308, false, false};

std::vector<std::pair<std::string, sim::PlantKind>> kind_options() {
  std::vector<std::pair<std::string, sim::PlantKind>> options;
  for (auto k : {sim::PlantKind::arx, sim::PlantKind::transfer_function, sim::PlantKind::first_order_thermal,
                 sim::PlantKind::water_brake})
    options.emplace_back(sim::to_string(k), k);
  return options;
}

// A kind's keys, each required without a preset of that kind (a plant's
// physics has no neutral default).
KeyTable<sim::ArxPlantConfig> arx_keys() {
  using C = sim::ArxPlantConfig;
  KeyTable<C> k;
  // Coefficients at the loop period: an ARX model is discrete.
  k.numbers("a", &C::a, 0, sim::kMaxModelA, "—", "a1 .. a_na (`[]`: a FIR model)", Presence::unless_preset);
  k.numbers("b", &C::b, 1, sim::kMaxModelB, "—", "b1 .. b_nb", Presence::unless_preset);
  k.integer("nk", &C::nk, 1, sim::kMaxModelDelay, "ticks", "input delay of B");
  k.number("offset", &C::offset, Range::any(), "plant output", "the constant c of A y = B u + c");
  k.number("equation_noise_sigma", &C::equation_noise_sigma, Range::non_negative(), "plant output",
           "std of the equation noise e(t)");
  return k;
}

KeyTable<sim::TransferFunctionPlantConfig> transfer_function_keys() {
  using C = sim::TransferFunctionPlantConfig;
  // Up to order kMaxStateOrder: kMaxStateOrder + 1 coefficients. Properness
  // and order after leading zeros are hal's checks (zoh.cpp).
  const std::size_t max_count = static_cast<std::size_t>(sim::kMaxStateOrder) + 1;
  KeyTable<C> k;
  k.numbers("numerator", &C::numerator, 1, max_count, "—",
            "descending powers of s; strictly proper (degree < the denominator's)", Presence::unless_preset);
  k.numbers("denominator", &C::denominator, 2, max_count, "—",
            "descending powers of s; order 1 .. 4 after leading zeros", Presence::unless_preset);
  return k;
}

KeyTable<sim::ThermalPlantConfig> thermal_keys() {
  using C = sim::ThermalPlantConfig;
  KeyTable<C> k;
  k.number("time_constant_s", &C::time_constant_s, Range::positive(), "s", "τ", Presence::unless_preset);
  k.number("gain_degc_per_v", &C::gain_degc_per_v, Range::any(), "°C/V", "K", Presence::unless_preset);
  k.number("ambient_degc", &C::ambient_degc, kTemperatureDegc, "°C", "T_amb, where the air settles at 0 V",
           Presence::unless_preset);
  return k;
}

KeyTable<sim::WaterBrakePlantConfig> water_brake_keys() {
  using C = sim::WaterBrakePlantConfig;
  KeyTable<C> k;
  k.number("torque_coefficient_nm_per_rpm2", &C::torque_coefficient_nm_per_rpm2, Range::positive(), "Nm/rpm²", "c",
           Presence::unless_preset);
  k.number("speed_rpm", &C::speed_rpm, Range::non_negative(), "rpm",
           "shaft speed n (the operating point; c stays, so the gain moves with n²)", Presence::unless_preset);
  k.number("valve_time_constant_s", &C::valve_time_constant_s, Range::positive(), "s",
           "τ_v, E/P transducer and valve", Presence::unless_preset);
  k.number("fill_time_constant_s", &C::fill_time_constant_s, Range::positive(), "s", "τ_fill",
           Presence::unless_preset);
  // Without a preset: drains as fast as it fills (the symmetric brake whose
  // sampled model is exact), and no throughput share (the pure fill model): parse_plant.
  k.number("drain_time_constant_s", &C::drain_time_constant_s, Range::positive(), "s", "τ_drain")
      .default_is("preset's, else `fill_time_constant_s`");
  k.number("throughput_torque_fraction", &C::throughput_torque_fraction, Range{0.0, 1.0, false, true}, "—",
           "κ, the torque share that follows the valve without the fill lag")
      .default_is("preset's, else 0 (the pure fill model)");
  k.number("valve_empty_v", &C::valve_empty_v, Range::any(), "V", "valve command at which the brake drains empty",
           Presence::unless_preset);
  k.number("valve_full_v", &C::valve_full_v, Range::any(), "V", "… fills completely", Presence::unless_preset)
      .allowed("finite, ≠ `valve_empty_v`");
  return k;
}

bool is(const sim::PlantConfig& p, sim::PlantKind k) { return p.kind == k; }

}  // namespace

const KeyTable<sim::PlantConfig>& plant_keys() {
  using C = sim::PlantConfig;
  using K = sim::PlantKind;
  static const KeyTable<C> t = [] {
    KeyTable<C> k;
    k.choice("kind", &C::kind, kind_options(), "the plant model", Presence::unless_preset);
    k.merge(&C::arx, arx_keys()).applies_if([](const C& p) { return is(p, K::arx); });
    k.merge(&C::transfer_function, transfer_function_keys())
        .applies_if([](const C& p) { return is(p, K::transfer_function); });
    k.merge(&C::first_order_thermal, thermal_keys()).applies_if([](const C& p) { return is(p, K::first_order_thermal); });
    k.merge(&C::water_brake, water_brake_keys()).applies_if([](const C& p) { return is(p, K::water_brake); });
    return k;
  }();
  return t;
}

std::vector<KeyRow> plant_kind_rows(sim::PlantKind kind) {
  switch (kind) {
    case sim::PlantKind::arx: return arx_keys().rows();
    case sim::PlantKind::transfer_function: return transfer_function_keys().rows();
    case sim::PlantKind::first_order_thermal: return thermal_keys().rows();
    case sim::PlantKind::water_brake: break;
  }
  return water_brake_keys().rows();
}

sim::PlantKind plant_kind_from(const std::string& text) {
  for (const auto& [word, kind] : kind_options())
    if (word == text) return kind;
  throw std::invalid_argument("unknown plant kind '" + text + "'");  // choice() admits only the four
}

sim::PlantConfig parse_plant(const YamlSection& s, const sim::PlantConfig* base) {
  std::vector<std::string> kinds;
  for (const auto& option : kind_options()) kinds.push_back(option.first);
  sim::PlantConfig c = base ? *base : sim::PlantConfig{};
  c.kind = plant_kind_from(base ? s.choice_or("kind", sim::to_string(base->kind), kinds) : s.choice("kind", kinds));
  // A kind other than the preset's starts from nothing: its keys are
  // required, as without a preset; the brake then drains as fast as it
  // fills and has no throughput share (the pure fill model).
  const bool same = base && base->kind == c.kind;
  if (!same) {
    const sim::PlantKind kind = c.kind;
    c = sim::PlantConfig{};
    c.kind = kind;
    c.water_brake.throughput_torque_fraction = 0.0;
  }
  plant_keys().read(s, c, same ? Over::preset : Over::defaults);
  if (!same && !s.has("drain_time_constant_s")) c.water_brake.drain_time_constant_s = c.water_brake.fill_time_constant_s;
  return c;
}

}  // namespace cmracd::config
