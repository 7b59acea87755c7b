// `controller: {type: mrac | cmrac, order: 1, offset: true | false, ...}`: the
// first-order adaptive laws. Keys and ranges: docs/configuration_controller.md
// (tables generated from here).
#include "config/first_order_controller_section.hpp"

#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "config/exact_numbers.hpp"
#include "config/identifier_section.hpp"
#include "config/law_check.hpp"
#include "config/reference_model_section.hpp"
#include "config/robust_modifications_section.hpp"
#include "config/yaml_list.hpp"
#include "config/yaml_section.hpp"

namespace cmracd::config {

namespace {

const Range kZeroToTwo{0.0, 2.0, true, true};  // (0, 2)

template <class Vector>
std::string list_text(const Vector& v) {
  std::ostringstream os;
  use_exact_numbers(os);
  os << yaml_list(v);
  return os.str();
}

template <bool HasOffset>
bool robust(const control::FirstOrderLawConfig<HasOffset>& law) {
  return law.form == control::AdaptationForm::robust;
}

// identifier.theta0 [-a_p, b_p (, c)] by default: zeros, but b_p at the nearest value the
// robust law admits (sgn(b_p) gain_abs_min), so that the default meets its rule.
template <bool HasOffset>
auto default_identifier_theta0(const control::CmracFirstOrderConfig<HasOffset>& m) {
  using Identifier = typename control::CmracFirstOrderConfig<HasOffset>::Identifier;
  ident::Vector<Identifier::kParameters> theta0 = ident::Vector<Identifier::kParameters>::Zero();
  // Without gain_abs_min (the law requires it and says so) the default stays at zero.
  if (robust(m.law) && std::isfinite(m.law.plant.gain_abs_min))
    theta0(1) = static_cast<double>(m.law.plant.gain_sign) * m.law.plant.gain_abs_min;
  return theta0;
}

std::string pad(int indent) { return std::string(static_cast<std::size_t>(indent), ' '); }

// What is known of b_p (engineering units: output units per input unit per
// tick): the robust form needs gain_abs_max (and CMRAC gain_abs_min), the
// seed form only the sign. gain_abs_min <= gain_abs_max and CMRAC's need
// of gain_abs_min are the law's rules (check_law).
KeyTable<control::PlantKnowledge> plant_keys(bool robust_form) {
  using P = control::PlantKnowledge;
  KeyTable<P> k;
  add_gain_sign_key(k, "the known sign of b_p");
  if (!robust_form) return k;
  k.renamed("b_abs_max", "plant.gain_abs_max");
  k.renamed("b_abs_min", "plant.gain_abs_min");
  k.number("gain_abs_max", &P::gain_abs_max, Range::positive(), "y per u per tick",
           "bound on |b_p| (stability of the robust law); `robust` only", Presence::required)
      .allowed("> 0; `gamma` |b_p|max per unit < 2 (checked by the law)");
  k.number("gain_abs_min", &P::gain_abs_min, Range::positive(), "y per u per tick",
           "CMRAC: |b^| is kept ≥ this; **required with `cmrac`, `robust`**")
      .allowed("> 0, ≤ `gain_abs_max`; `robust` only")
      .default_shown_as("unset (MRAC does not use it)");
  return k;
}

// The direct law MRAC-1 and CMRAC-1 share: form, reference model (read
// first: it needs the loop period), plant knowledge, scaling, theta0, and
// robust: (seed: is the caller's: CMRAC's has gamma_couple).
template <bool HasOffset>
KeyTable<control::FirstOrderLawConfig<HasOffset>> law_keys() {
  using L = control::FirstOrderLawConfig<HasOffset>;
  KeyTable<L> k;
  k.custom(  // read by parse_controller (it picks the law), written by describe_law
      "offset", [](const YamlSection&, L&, Over) {}, [](std::ostream&, const L&, int) {},
      {{"offset", "boolean", "—", "false", "", "`HasOffset`: the constant d in the law (and c in the ARX model)"}});
  k.choice("form", &L::form, {{"robust", control::AdaptationForm::robust}, {"seed", control::AdaptationForm::seed}},
           "as for order 2", Presence::required);
  k.custom(
      "reference_model", [](const YamlSection&, L&, Over) {},
      [](std::ostream& os, const L& law, int) { describe_reference_model(os, law.reference_model); },
      {{"reference_model", "mapping", "—", "required", "order 1 only", "W_m = b_m / (z + a_m)"}});
  k.renamed("k_p_sign", "plant.gain_sign");
  k.section("plant", &L::plant, plant_keys(true), Presence::required).applies_if(robust<HasOffset>);
  k.section("plant", &L::plant, plant_keys(false)).applies_if([](const L& law) { return !robust(law); });
  k.section("scaling", &L::scaling, scaling_keys(), Presence::required).applies_if(robust<HasOffset>);
  k.vector("theta0", &L::theta0, "engineering", "initial `[theta, k (, d)]`")
      .default_is("zeros; with `robust`, zeros moved into `robust.bounds` (k = 1e-12 with the default bounds)")
      .allowed("finite; with `robust` inside `robust.bounds`");
  k.custom(
       "robust",
       [](const YamlSection& c, L& law, Over) {
         // Defaults that agree with each other: the law's default bounds keep
         // k > 0, so with sgn(k*) = sgn(b_m) sgn(b_p) = -1 they are mirrored
         // (bounds: given replaces both ends); the default theta0 (zeros) is
         // projected into the bounds (k = 1e-12 by default: a cold start).
         const double k_sign = (law.reference_model.b_m > 0.0 ? 1.0 : -1.0) * static_cast<double>(law.plant.gain_sign);
         if (k_sign < 0.0) mirror_gain_bound(law.bounds, control::kGain);
         if (const auto r = c.section_if("robust")) robust_keys_first_order<HasOffset>().read(*r, law);
         if (!c.has("theta0")) law.theta0 = law.theta0.cwiseMax(law.bounds.lower).cwiseMin(law.bounds.upper);
       },
       [](std::ostream& os, const L& law, int indent) {
         os << pad(indent) << "robust:\n";
         robust_keys_first_order<HasOffset>().write(os, law, indent + 2);
       },
       {{"robust", "mapping", "—", "defaults below", "`form: robust` only", "the robust law"}})
      .applies_if(robust<HasOffset>);
  return k;
}

// `seed: {gamma, dead_zone (, gamma_couple)}`: S is the law (MRAC-1) or CMRAC-1's
// configuration, whose `law_of` is the direct law's.
template <class S, class LawOf>
void add_seed_key(KeyTable<S>& k, LawOf law_of, double S::*gamma_couple) {
  k.custom(
       "seed",
       [=](const YamlSection& c, S& v, Over) {
         const auto s = c.section_if("seed");
         if (!s) return;
         auto& law = law_of(v);
         law.gamma = s->number_or("gamma", law.gamma, Range::positive());
         law.dead_zone.absolute = s->number_or("dead_zone", 0.0, Range::non_negative());
         if (gamma_couple) v.*gamma_couple = s->number_or("gamma_couple", 0.0, Range::non_negative());
         s->finish();
       },
       [=](std::ostream& os, const S& v, int indent) {
         const auto& law = law_of(v);
         os << pad(indent) << "seed: {gamma: " << law.gamma << ", dead_zone: " << law.dead_zone.absolute;
         if (gamma_couple) os << ", gamma_couple: " << v.*gamma_couple;
         os << "}\n";
       },
       {{"seed", "mapping", "—", "defaults below", "`form: seed` only", "the seed law"}})
      .applies_if([=](const S& v) { return !robust(law_of(v)); });
}

template <bool HasOffset>
const KeyTable<control::FirstOrderLawConfig<HasOffset>>& mrac_keys() {
  using L = control::FirstOrderLawConfig<HasOffset>;
  static const KeyTable<L> t = [] {
    KeyTable<L> k = law_keys<HasOffset>();
    add_seed_key<L>(k, [](auto& law) -> auto& { return law; }, nullptr);
    return k;
  }();
  return t;
}

template <bool HasOffset>
const KeyTable<control::CmracFirstOrderConfig<HasOffset>>& cmrac_keys() {
  using C = control::CmracFirstOrderConfig<HasOffset>;
  using Identifier = typename C::Identifier;
  const auto is_robust = [](const C& c) { return robust(c.law); };
  static const KeyTable<C> t = [&] {
    KeyTable<C> k;
    k.merge(&C::law, law_keys<HasOffset>());
    add_seed_key<C>(k, [](auto& c) -> auto& { return c.law; }, &C::gamma_couple);
    k.boolean("start_at_certainty_equivalence", &C::start_at_certainty_equivalence,
              "theta(0) = the CE parameters of `identifier.theta0`; `cmrac` only");
    k.custom(
        "identifier",
        [](const YamlSection& c, C& m, Over) {
          m.identifier = parse_identifier<Identifier>(c, default_identifier_theta0(m), robust(m.law));
          if (m.start_at_certainty_equivalence && !robust(m.law) && !c.section("identifier").has("theta0"))
            c.section("identifier").fail("theta0", "is required with start_at_certainty_equivalence: true: its default "
                                                   "(zeros) has b_p = 0, which has no certainty-equivalence parameters");
        },
        [](std::ostream& os, const C& m, int) { describe_identifier<Identifier>(os, m.identifier); },
        {{"identifier", "mapping", "—", "required", "`cmrac` only", "as for order 2 (below)"}});
    // At the controller level, as gamma_indirect of the second-order CMRAC.
    k.number("gamma_indirect", &C::gamma_indirect, kZeroToTwo, "per update", "gain of the indirect step")
        .applies_if(is_robust)
        .allowed("in (0, 2); `cmrac`, `robust` only");
    k.integer("indirect_warmup_updates", &C::indirect_warmup_updates, 0, 1000000000L, "updates",
              "identifier updates before the indirect step runs")
        .applies_if(is_robust)
        .allowed("0 .. 1e9; `cmrac`, `robust` only");
    return k;
  }();
  return t;
}

// The values of the law's cross-key rules that no key gave (check_law names them).
template <bool HasOffset>
std::vector<DefaultUsed> defaults_used(const YamlSection& c, const control::FirstOrderLawConfig<HasOffset>& law) {
  const std::string mods = robust(law) ? "robust" : "seed";
  const std::optional<YamlSection> m = c.section_if(mods);
  std::vector<DefaultUsed> d;
  std::ostringstream gamma;
  use_exact_numbers(gamma);
  gamma << law.gamma;
  if (!m || !m->has("gamma")) d.push_back({mods + ".gamma", "gamma = ", gamma.str()});
  if (robust(law) && (!m || !m->has("bounds")))
    d.push_back({"robust.bounds", "bounds", "lower " + list_text(law.bounds.lower) + ", upper " + list_text(law.bounds.upper)});
  if (!c.has("theta0")) d.push_back({"theta0", "theta0 must", list_text(law.theta0)});
  return d;
}

control::FirstOrderReferenceModel reference_model_of(const YamlSection& c, double period_s) {
  const ReferenceModelChoice rm = parse_reference_model(c, period_s);
  if (rm.order != control::ReferenceModelOrder::first)
    c.fail("reference_model", "a first-order law needs reference_model.order: 1");
  return rm.first;
}

// The direct law's configuration: MRAC-1's is the whole, CMRAC-1's its `law`.
template <class C>
const auto& direct_law_of(const C& c) {
  if constexpr (requires { c.law; }) return c.law;
  else return c;
}

// The law's table: MRAC-1's for its configuration, CMRAC-1's for its.
template <bool HasOffset>
const auto& keys_of(const control::FirstOrderLawConfig<HasOffset>&) { return mrac_keys<HasOffset>(); }
template <bool HasOffset>
const auto& keys_of(const control::CmracFirstOrderConfig<HasOffset>&) { return cmrac_keys<HasOffset>(); }

template <class C>
void describe_first_order(std::ostream& os, const C& c) {
  using Law = std::decay_t<decltype(direct_law_of(c))>;
  os << "  order: 1\n  offset: " << (Law::kN == 3 ? "true" : "false") << "\n";
  keys_of(c).write(os, c, 2);
}

}  // namespace

template <bool HasOffset>
const KeyTable<control::FirstOrderLawConfig<HasOffset>>& robust_keys_first_order() {
  using L = control::FirstOrderLawConfig<HasOffset>;
  static const KeyTable<L> t = [] {
    KeyTable<L> k;
    add_robust_keys<L, L::kN>(k, 1,
                             {"normalized direct gain; `gamma` |b_p|max (per unit) < 2 (checked by the law)",
                              "engineering",
                              "k in [1e-12, 1e9] (in [-1e9, -1e-12] when sgn(b_m b_p) = -1), others ±1e9", "`none`"});
    return k;
  }();
  return t;
}

std::vector<KeyRow> first_order_rows() { return cmrac_keys<false>().rows(); }

template <bool HasOffset>
control::FirstOrderLawConfig<HasOffset> parse_mrac_first_order(const YamlSection& c, double period_s) {
  control::FirstOrderLawConfig<HasOffset> m;
  m.reference_model = reference_model_of(c, period_s);
  mrac_keys<HasOffset>().read_keys(c, m);  // parse_controller finishes the section
  check_law<control::MracFirstOrder<HasOffset>>(c, m, defaults_used(c, m));
  return m;
}

template <bool HasOffset>
control::CmracFirstOrderConfig<HasOffset> parse_cmrac_first_order(const YamlSection& c, double period_s) {
  control::CmracFirstOrderConfig<HasOffset> m;
  m.law.reference_model = reference_model_of(c, period_s);
  cmrac_keys<HasOffset>().read_keys(c, m);
  std::vector<DefaultUsed> defaults = defaults_used(c, m.law);
  if (!c.section("identifier").has("theta0"))
    defaults.push_back({"identifier.theta0", "identifier theta0", list_text(default_identifier_theta0(m))});
  check_law<control::CmracFirstOrder<HasOffset>>(c, m, defaults);
  return m;
}

template const KeyTable<control::FirstOrderLawConfig<false>>& robust_keys_first_order<false>();
template const KeyTable<control::FirstOrderLawConfig<true>>& robust_keys_first_order<true>();
template control::FirstOrderLawConfig<false> parse_mrac_first_order<false>(const YamlSection&, double);
template control::FirstOrderLawConfig<true> parse_mrac_first_order<true>(const YamlSection&, double);
template control::CmracFirstOrderConfig<false> parse_cmrac_first_order<false>(const YamlSection&, double);
template control::CmracFirstOrderConfig<true> parse_cmrac_first_order<true>(const YamlSection&, double);

void describe_law(std::ostream& os, const control::FirstOrderLawConfig<false>& c) { describe_first_order(os, c); }
void describe_law(std::ostream& os, const control::FirstOrderLawConfig<true>& c) { describe_first_order(os, c); }
void describe_law(std::ostream& os, const control::CmracFirstOrderConfig<false>& c) { describe_first_order(os, c); }
void describe_law(std::ostream& os, const control::CmracFirstOrderConfig<true>& c) { describe_first_order(os, c); }

}  // namespace cmracd::config
