#pragma once
// The `leakage:` and `dead_zone:` mappings under `controller.robust:`, the
// same for the first- and the second-order laws (control/common/robust_modifications.hpp;
// keys: docs/configuration_controller.md), read and written in one place.
//
//   leakage: {kind: sigma, rate: 1.0e-4, prior: [...]}   # kind none: no other keys
//   dead_zone: {absolute: 0.01, normalized: 0}
#include <ostream>
#include <string>
#include <vector>

#include "config/yaml_list.hpp"
#include "config/yaml_section.hpp"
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
