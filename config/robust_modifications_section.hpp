#pragma once
// What the first- and the second-order laws read alike (one vocabulary,
// docs/configuration_controller.md), read and written in one place:
// `plant.gain_sign`, and under `controller.robust:` the `saturation:` choice
// and the `leakage:` and `dead_zone:` mappings (control/common/robust_modifications.hpp).
//
//   leakage: {kind: sigma, rate: 1.0e-4, prior: [...]}   # kind none: no other keys
//   dead_zone: {absolute: 0.01, normalized: 0}
#include <ostream>
#include <string>
#include <vector>

#include "config/yaml_list.hpp"
#include "config/yaml_section.hpp"
#include "control/common/plant_knowledge.hpp"
#include "control/common/robust_modifications.hpp"

namespace cmracd::config {

inline const char* to_string(control::LeakageKind k) {
  switch (k) {
    case control::LeakageKind::none: return "none";
    case control::LeakageKind::sigma: return "sigma";
    case control::LeakageKind::e_modification: return "e_modification";
  }
  return "?";
}

// `plant.gain_sign` (default +1); the earlier spelling b_sign is refused.
inline int parse_gain_sign(const YamlSection& plant) {
  plant.refuse_renamed("b_sign", "plant.gain_sign");
  const long sign = plant.integer_or("gain_sign", 1, -1, 1);
  if (sign == 0)
    plant.fail("gain_sign", "must be +1 or -1 (the known sign of the plant's high-frequency gain: b_p of seed "
                            "eq. 2.4, k_p of eq. 2.27)");
  return static_cast<int>(sign);
}

inline const char* to_string(control::SaturationHandling s) {
  switch (s) {
    case control::SaturationHandling::adapt: return "adapt";
    case control::SaturationHandling::freeze: return "freeze";
    case control::SaturationHandling::freeze_unless_sign_certain: return "freeze_unless_sign_certain";
  }
  return "?";
}

// `robust.saturation` (default freeze). freeze_unless_sign_certain is derived
// for the first order only, so the second order does not offer it.
inline control::SaturationHandling parse_saturation(const YamlSection& robust, int order) {
  robust.refuse_renamed("freeze_on_saturation", "robust.saturation (freeze | adapt)");
  const std::vector<std::string> choices =
      order == 1 ? std::vector<std::string>{"freeze", "freeze_unless_sign_certain", "adapt"}
                 : std::vector<std::string>{"freeze", "adapt"};
  const std::string s = robust.choice_or("saturation", "freeze", choices);
  return s == "adapt"    ? control::SaturationHandling::adapt
         : s == "freeze" ? control::SaturationHandling::freeze
                         : control::SaturationHandling::freeze_unless_sign_certain;
}

// `scaling: {output_min, output_max, input_min, input_max}` (required by the
// robust forms). Its rules (max > min; minima 0 without an offset) are the
// laws' own (control::check_scaling_rules), reported at their key by check_law.
inline control::SignalScaling parse_law_scaling(const YamlSection& controller) {
  const YamlSection s = controller.section("scaling");
  control::SignalScaling out;
  out.output.min = s.number("output_min", Range::any());
  out.output.max = s.number("output_max", Range::any());
  out.input.min = s.number("input_min", Range::any());
  out.input.max = s.number("input_max", Range::any());
  s.finish();
  return out;
}

inline void describe_scaling(std::ostream& os, const control::SignalScaling& sc) {
  os << "  scaling: {output_min: " << sc.output.min << ", output_max: " << sc.output.max
     << ", input_min: " << sc.input.min << ", input_max: " << sc.input.max << "}\n";
}

// `robust.bounds: {lower: [...], upper: [...]}` of N numbers each, into `box`;
// false (box untouched) when absent. Its rules are the laws' (control::check_bounds_rules).
template <int N>
bool parse_bounds(const YamlSection& robust, control::ParameterBox<N>& box) {
  const auto b = robust.section_if("bounds");
  if (!b) return false;
  for (const char* key : {"lower", "upper"}) {
    const std::vector<double> v = b->numbers(key, N, N);
    for (int i = 0; i < N; ++i) (key[0] == 'l' ? box.lower : box.upper)(i) = v[static_cast<std::size_t>(i)];
  }
  b->finish();
  return true;
}

// `robust` is the robust: section; the defaults (no leakage) when `leakage` is absent.
template <int N>
control::Leakage<N> parse_leakage(const YamlSection& robust) {
  control::Leakage<N> leakage;
  const auto l = robust.section_if("leakage");
  if (!l) return leakage;
  const std::string kind = l->choice("kind", {"none", "sigma", "e_modification"});
  leakage.kind = kind == "sigma"            ? control::LeakageKind::sigma
                 : kind == "e_modification" ? control::LeakageKind::e_modification
                                            : control::LeakageKind::none;
  // rate and prior mean nothing without leakage: with kind none they are unknown keys.
  if (leakage.kind != control::LeakageKind::none) {
    leakage.rate = l->number("rate", Range::open(0.0, 1.0));
    if (const auto prior = l->numbers_if("prior", N, N))
      for (int i = 0; i < N; ++i) leakage.prior(i) = (*prior)[static_cast<std::size_t>(i)];
  }
  l->finish();
  return leakage;
}

inline control::DeadZone parse_dead_zone(const YamlSection& robust) {
  control::DeadZone dz;
  if (const auto d = robust.section_if("dead_zone")) {
    dz.absolute = d->number_or("absolute", 0.0, Range::non_negative());
    dz.normalized = d->number_or("normalized", 0.0, Range::non_negative());
    d->finish();
  }
  return dz;
}

// "    leakage: {...}\n    dead_zone: {...}\n", indented under `robust:`.
template <int N>
void describe_leakage_and_dead_zone(std::ostream& os, const control::Leakage<N>& l, const control::DeadZone& dz) {
  os << "    leakage: {kind: " << to_string(l.kind);
  if (l.kind != control::LeakageKind::none)
    os << ", rate: " << l.rate << ", prior: " << yaml_list(l.prior);
  os << "}\n    dead_zone: {absolute: " << dz.absolute << ", normalized: " << dz.normalized << "}\n";
}

}  // namespace cmracd::config
