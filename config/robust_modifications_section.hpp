#pragma once
// The keys the first- and the second-order laws share (one vocabulary,
// docs/configuration_controller.md), declared once: `plant.gain_sign`,
// `scaling:`, and under `controller.robust:` gamma, the adaptation period,
// `bounds:`, `leakage:`, `dead_zone:` and `saturation:`
// (control/common/robust_modifications.hpp).
//
//   leakage: {kind: sigma, rate: 1.0e-4, prior: [...]}   # kind none: no other keys
//   dead_zone: {absolute: 0.01, normalized: 0}
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "config/key_table.hpp"
#include "config/yaml_list.hpp"
#include "config/yaml_section.hpp"
#include "control/common/plant_knowledge.hpp"
#include "control/common/robust_modifications.hpp"
#include "control/second_order/robust_law.hpp"

namespace cmracd::config {

// The YAML words of the leakage kinds.
inline const std::vector<std::pair<std::string, control::LeakageKind>>& leakage_kinds() {
  static const std::vector<std::pair<std::string, control::LeakageKind>> kinds = {
      {"none", control::LeakageKind::none},
      {"sigma", control::LeakageKind::sigma},
      {"e_modification", control::LeakageKind::e_modification}};
  return kinds;
}

// `plant.gain_sign` (default +1) in either order's plant: mapping; the
// earlier spelling b_sign is refused.
inline void add_gain_sign_key(KeyTable<control::PlantKnowledge>& k, const std::string& meaning) {
  k.renamed("b_sign", "plant.gain_sign");
  k.integer("gain_sign", &control::PlantKnowledge::gain_sign, -1, 1, "", meaning)
      .allowed("`1`, `-1`")
      .rule([](const control::PlantKnowledge& p) {
        return p.gain_sign != 0 ? std::string()
                                : "must be +1 or -1 (the known sign of the plant's high-frequency gain: b_p of seed "
                                  "eq. 2.4, k_p of eq. 2.27)";
      });
}

// `scaling: {output_min, output_max, input_min, input_max}` (required by the
// robust forms), both orders. Its rules (max > min; minima 0 without an
// offset) are the laws' own (control::check_scaling_rules), reported at
// their key by check_law.
inline KeyTable<control::SignalScaling> scaling_keys() {
  const auto range = [](const std::string& signal, const std::string& unit, const std::string& of) {
    KeyTable<control::LinearRange> r;
    r.number(signal + "_min", &control::LinearRange::min, Range::any(), unit, "low end of the range of " + of + " (`robust` only)",
             Presence::required)
        .allowed("finite; 0 with `offset: false`");
    r.number(signal + "_max", &control::LinearRange::max, Range::any(), unit, "high end of the range of " + of + " (`robust` only)",
             Presence::required)
        .allowed("finite, > `" + signal + "_min`");
    return r;
  };
  KeyTable<control::SignalScaling> k;
  k.merge(&control::SignalScaling::output, range("output", "y (Nm, °C)", "y, r, y_m"));
  k.merge(&control::SignalScaling::input, range("input", "u (V)", "u"));
  return k;
}

// `robust.bounds: {lower: [...], upper: [...]}`, both given. Their rules are
// the laws' (control::check_bounds_rules, reported at the key by check_law).
template <int N>
KeyTable<control::ParameterBox<N>> bounds_keys(const std::string& units, const std::string& default_box) {
  using B = control::ParameterBox<N>;
  KeyTable<B> k;
  k.vector("lower", &B::lower, units, "projection box of theta: lower ends", Presence::required)
      .allowed("finite; both given; lower ≤ upper; k's bound excludes zero on sgn(k*)'s side")
      .default_is(default_box);
  k.vector("upper", &B::upper, units, "projection box of theta: upper ends", Presence::required)
      .default_is("(with `lower`)");
  return k;
}

// The laws' default boxes keep k > 0; when sgn(k*) = -1 the default is
// their mirror image on k (both orders, before robust.bounds is read over it).
template <int N>
void mirror_gain_bound(control::ParameterBox<N>& box, int k) {
  const double lower = box.lower(k);
  box.lower(k) = -box.upper(k);
  box.upper(k) = -lower;
}

// What the docs say of the robust keys where the orders differ.
struct RobustKeyDocs {
  std::string gamma_meaning;
  std::string units;            // of theta: "form units" (order 2), "engineering" (order 1)
  std::string default_box;      // robust.bounds absent
  std::string leakage_default;  // robust.leakage absent
};

// `leakage: {kind: sigma, rate: 1.0e-4, prior: [...]}`; with kind none no
// other key. Order 2 (which has `leakage_towards_start`) leaks towards its
// initial theta unless a prior is given.
template <class S, int N>
void add_leakage_key(KeyTable<S>& k, const std::string& default_text, const std::string& units) {
  constexpr bool has_start = requires(S s) { s.leakage_towards_start; };
  k.custom(
      "leakage",
      [](const YamlSection& s, S& v, Over) {
        const auto l = s.section_if("leakage");
        if (!l) return;
        control::Leakage<N> leakage;
        const std::string kind = l->choice("kind", {"none", "sigma", "e_modification"});
        for (const auto& [word, value] : leakage_kinds())
          if (word == kind) leakage.kind = value;
        // rate and prior mean nothing without leakage: with kind none they are unknown keys.
        if (leakage.kind != control::LeakageKind::none) {
          leakage.rate = l->number("rate", Range::open(0.0, 1.0));
          if (const auto prior = l->numbers_if("prior", N, N))
            for (int i = 0; i < N; ++i) leakage.prior(i) = (*prior)[static_cast<std::size_t>(i)];
        }
        l->finish();
        v.leakage = leakage;
        if constexpr (has_start) v.leakage_towards_start = !l->has("prior");
      },
      [](std::ostream& os, const S& v, int indent) {
        std::string kind;
        for (const auto& [word, value] : leakage_kinds())
          if (value == v.leakage.kind) kind = word;
        os << std::string(static_cast<std::size_t>(indent), ' ') << "leakage: {kind: " << kind;
        if (v.leakage.kind != control::LeakageKind::none) {
          os << ", rate: " << v.leakage.rate;
          bool prior = true;
          if constexpr (has_start) prior = !v.leakage_towards_start;  // a prior at the start is written as none
          if (prior) os << ", prior: " << yaml_list(v.leakage.prior);
        }
        os << "}\n";
      },
      {{"leakage.kind", "word", "—", default_text, "`none`, `sigma`, `e_modification`",
        "leakage towards `prior` (`docs/control_second_order.md` §4 \"Leakage\")"},
       {"leakage.rate", "number", "per update", "required unless `none`", "in (0, 1)",
        "sigma, or nu of the e-modification (-nu |eps|/m (theta - prior))"},
       {"leakage.prior", "list of " + std::to_string(N) + " numbers", units,
        has_start ? "the initial theta (`theta0`, or the certainty-equivalence theta with `start_at_certainty_equivalence`)"
                  : "zeros",
        "finite", "the theta leaked towards; given, it is used as it is"}});
}

inline KeyTable<control::DeadZone> dead_zone_keys() {
  KeyTable<control::DeadZone> k;
  k.number("absolute", &control::DeadZone::absolute, Range::non_negative(), "form units of y",
           "no direct step while |eps| ≤ absolute (CMRAC's indirect step still runs)")
      .default_means("off");
  k.number("normalized", &control::DeadZone::normalized, Range::non_negative(), "",
           "no direct step while |eps| / m ≤ normalized")
      .default_means("off");
  return k;
}

// The keys of `controller.robust:` both orders share, into S (order 2's
// RobustLawConfig, order 1's FirstOrderLawConfig): gamma, the adaptation
// period, the projection box, leakage, dead zone and saturation handling.
// `order` picks the saturation choices (freeze_unless_sign_certain is derived
// for the first order only) and the renamed keys of each order.
template <class S, int N>
void add_robust_keys(KeyTable<S>& k, int order, const RobustKeyDocs& docs) {
  k.number("gamma", &S::gamma, Range::positive(), "per update", docs.gamma_meaning);
  k.renamed(order == 1 ? "law_period_ticks" : "adaptation_decimation", "robust.adaptation_period_ticks");
  k.integer("adaptation_period_ticks", &S::adaptation_period_ticks, 1, control::kMaxAdaptationPeriodTicks, "ticks",
            "adapt once every M ticks on block averages (against sensor noise)");
  k.section("bounds", &S::bounds, bounds_keys<N>(docs.units, docs.default_box));
  add_leakage_key<S, N>(k, docs.leakage_default, docs.units);
  k.section("dead_zone", &S::dead_zone, dead_zone_keys());
  k.renamed("freeze_on_saturation", "robust.saturation (freeze | adapt)");
  using H = control::SaturationHandling;
  std::vector<std::pair<std::string, H>> choices = {{"freeze", H::freeze}, {"adapt", H::adapt}};
  if (order == 1) choices.insert(choices.begin() + 1, {"freeze_unless_sign_certain", H::freeze_unless_sign_certain});
  k.choice("saturation", &S::saturation, choices,
           "`freeze`: hold the direct step on blocks where the actuator was limited; the identifier and CMRAC's "
           "indirect step go on");
}

}  // namespace cmracd::config
