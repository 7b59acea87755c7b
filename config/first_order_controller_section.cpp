// `controller: {type: mrac | cmrac, order: 1, offset: true | false, ...}`: the
// first-order adaptive laws. Keys and ranges: docs/configuration_controller.md.
#include "config/first_order_controller_section.hpp"

#include <cmath>
#include <cstdint>
#include <optional>
#include <sstream>
#include <string>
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

const Range kZeroToTwo{0.0, 2.0, true, true};      // (0, 2)

// A vector of the law's length: [theta, k (, d)] or [-a_p, b_p (, c)].
template <bool HasOffset>
control::FirstOrderParameters<HasOffset> vector_n(const YamlSection& s, const std::string& key) {
  constexpr int n = control::kFirstOrderParameters<HasOffset>;
  const std::vector<double> v = s.numbers(key, n, n);
  control::FirstOrderParameters<HasOffset> out;
  for (int i = 0; i < n; ++i) out(i) = v[static_cast<std::size_t>(i)];
  return out;
}

template <class Vector>
std::string list_text(const Vector& v) {
  std::ostringstream os;
  use_exact_numbers(os);
  os << yaml_list(v);
  return os.str();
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

template const KeyTable<control::FirstOrderLawConfig<false>>& robust_keys_first_order<false>();
template const KeyTable<control::FirstOrderLawConfig<true>>& robust_keys_first_order<true>();

namespace {

// The direct law MRAC-1 and CMRAC-1 share: form, reference model, plant
// knowledge, scaling, theta0, and the robust: or seed: section.
// `mods` receives the robust: or seed: section (if given) for the caller to read its own keys from and finish.
template <bool HasOffset>
control::FirstOrderLawConfig<HasOffset> parse_law(const YamlSection& c, double period_s,
                                                  std::optional<YamlSection>& mods) {
  control::FirstOrderLawConfig<HasOffset> law;
  law.form = control::adaptation_form_from_string(c.choice("form", {"robust", "seed"}));
  const ReferenceModelChoice rm = parse_reference_model(c, period_s);
  if (rm.order != control::ReferenceModelOrder::first)
    c.fail("reference_model", "a first-order law needs reference_model.order: 1");
  law.reference_model = rm.first;
  c.refuse_renamed("k_p_sign", "plant.gain_sign");
  const bool robust = law.form == control::AdaptationForm::robust;

  // What is known of b_p (engineering units: output units per input unit per tick).
  // Required with the robust form (gain_abs_max); the seed form needs only the sign (default +1).
  if (const auto plant = robust ? std::optional<YamlSection>(c.section("plant")) : c.section_if("plant")) {
    const YamlSection& p = *plant;
    law.plant.gain_sign = parse_gain_sign(p);
    if (robust) {
      p.refuse_renamed("b_abs_max", "plant.gain_abs_max");
      p.refuse_renamed("b_abs_min", "plant.gain_abs_min");
      // gain_abs_min <= gain_abs_max, and CMRAC's need of gain_abs_min: the law's rules (check_law).
      law.plant.gain_abs_max = p.number("gain_abs_max", Range::positive());
      if (p.has("gain_abs_min")) law.plant.gain_abs_min = p.number("gain_abs_min", Range::positive());
    }
    p.finish();
  }

  if (robust) law.scaling = parse_law_scaling(c);
  const bool theta0_given = c.has("theta0");
  if (theta0_given) law.theta0 = vector_n<HasOffset>(c, "theta0");

  if (robust) {
    if (c.has("seed")) c.fail("seed", "the seed: section applies to form: seed only");
    // sgn(k*) = sgn(b_m) sgn(b_p): the side of zero the bounds keep k on.
    const double k_sign = (law.reference_model.b_m > 0.0 ? 1.0 : -1.0) * static_cast<double>(law.plant.gain_sign);
    // Defaults that agree with each other: the law's default bounds keep k > 0,
    // so with sgn(k*) = -1 they are mirrored (bounds: given replaces both
    // ends); the default theta0 (zeros) is projected into the bounds (k = 1e-12
    // by default: a cold start).
    if (k_sign < 0.0) {
      law.bounds.lower(control::kGain) = -law.bounds.upper(control::kGain);
      law.bounds.upper(control::kGain) = -control::FirstOrderLawConfig<HasOffset>::default_bounds().lower(control::kGain);
    }
    mods = c.section_if("robust");
    if (mods) robust_keys_first_order<HasOffset>().read(*mods, law);
    if (!theta0_given) law.theta0 = law.theta0.cwiseMax(law.bounds.lower).cwiseMin(law.bounds.upper);
  } else {
    if (c.has("robust")) c.fail("robust", "the robust: section applies to form: robust only");
    mods = c.section_if("seed");
    if (const auto& s = mods) {
      law.gamma = s->number_or("gamma", law.gamma, Range::positive());
      law.dead_zone.absolute = s->number_or("dead_zone", 0.0, Range::non_negative());
    }
  }
  return law;
}

template <bool HasOffset>
void describe_direct(std::ostream& os, const control::FirstOrderLawConfig<HasOffset>& c) {
  const bool robust = c.form == control::AdaptationForm::robust;
  os << "  order: 1\n  offset: " << (HasOffset ? "true" : "false") << "\n  form: " << control::to_string(c.form)
     << "\n";
  describe_reference_model(os, c.reference_model);
  os << "  plant: {gain_sign: " << c.plant.gain_sign;
  // gain_abs_min is unset (NaN) for MRAC, which does not use it: never written as "nan".
  if (robust && std::isfinite(c.plant.gain_abs_min)) os << ", gain_abs_min: " << c.plant.gain_abs_min;
  if (robust) os << ", gain_abs_max: " << c.plant.gain_abs_max;
  os << "}\n";
  if (robust) describe_scaling(os, c.scaling);
  os << "  theta0: ";
  os << yaml_list(c.theta0);
  os << "\n";
}

template <bool HasOffset>
void describe_modifications(std::ostream& os, const control::FirstOrderLawConfig<HasOffset>& c) {
  if (c.form == control::AdaptationForm::robust) {
    os << "  robust:\n";
    robust_keys_first_order<HasOffset>().write(os, c, 4);
  } else {
    os << "  seed: {gamma: " << c.gamma << ", dead_zone: " << c.dead_zone.absolute;
  }
}

template <bool HasOffset>
void describe_mrac(std::ostream& os, const control::FirstOrderLawConfig<HasOffset>& c) {
  describe_direct(os, c);
  describe_modifications(os, c);
  if (c.form == control::AdaptationForm::seed) os << "}\n";
}

template <bool HasOffset>
void describe_cmrac(std::ostream& os, const control::CmracFirstOrderConfig<HasOffset>& c) {
  describe_direct(os, c.law);
  os << "  start_at_certainty_equivalence: " << (c.start_at_certainty_equivalence ? "true" : "false") << "\n";
  describe_identifier<typename control::CmracFirstOrderConfig<HasOffset>::Identifier>(os, c.identifier);
  describe_modifications(os, c.law);
  if (c.law.form == control::AdaptationForm::robust)
    os << "  gamma_indirect: " << c.gamma_indirect << "\n  indirect_warmup_updates: " << c.indirect_warmup_updates
       << "\n";
  else
    os << ", gamma_couple: " << c.gamma_couple << "}\n";
}

// The values of the law's cross-key rules that no key gave (check_law names them).
template <bool HasOffset>
std::vector<DefaultUsed> defaults_used(const YamlSection& c, const control::FirstOrderLawConfig<HasOffset>& law) {
  const bool robust = law.form == control::AdaptationForm::robust;
  const std::string mods = robust ? "robust" : "seed";
  const std::optional<YamlSection> m = c.section_if(mods);
  std::vector<DefaultUsed> d;
  std::ostringstream gamma;
  use_exact_numbers(gamma);
  gamma << law.gamma;
  if (!m || !m->has("gamma")) d.push_back({mods + ".gamma", "gamma = ", gamma.str()});
  if (robust && (!m || !m->has("bounds")))
    d.push_back({"robust.bounds", "bounds", "lower " + list_text(law.bounds.lower) + ", upper " + list_text(law.bounds.upper)});
  if (!c.has("theta0")) d.push_back({"theta0", "theta0 must", list_text(law.theta0)});
  return d;
}

}  // namespace

template <bool HasOffset>
control::FirstOrderLawConfig<HasOffset> parse_mrac_first_order(const YamlSection& c, double period_s) {
  std::optional<YamlSection> mods;
  control::FirstOrderLawConfig<HasOffset> m = parse_law<HasOffset>(c, period_s, mods);
  if (mods) mods->finish();
  check_law<control::MracFirstOrder<HasOffset>>(c, m, defaults_used(c, m));
  return m;
}

template <bool HasOffset>
control::CmracFirstOrderConfig<HasOffset> parse_cmrac_first_order(const YamlSection& c, double period_s) {
  using Identifier = typename control::CmracFirstOrderConfig<HasOffset>::Identifier;
  control::CmracFirstOrderConfig<HasOffset> m;
  std::optional<YamlSection> mods;
  m.law = parse_law<HasOffset>(c, period_s, mods);
  const bool robust = m.law.form == control::AdaptationForm::robust;
  // The robust CMRAC keeps |b^| in [gain_abs_min, gain_abs_max]: no default would be right for every
  // plant, so the law requires it (check_law); the default identifier theta0 below starts at it.
  m.start_at_certainty_equivalence = c.boolean_or("start_at_certainty_equivalence", false);
  // identifier.theta0 [-a_p, b_p (, c)] by default: zeros, but b_p at the nearest value
  // the robust law admits (sgn(b_p) gain_abs_min), so that the default meets its rule.
  ident::Vector<Identifier::kParameters> theta0 = ident::Vector<Identifier::kParameters>::Zero();
  if (robust) theta0(1) = static_cast<double>(m.law.plant.gain_sign) * m.law.plant.gain_abs_min;
  m.identifier = parse_identifier<Identifier>(c, theta0, robust);
  if (m.start_at_certainty_equivalence && !robust && !c.section("identifier").has("theta0"))
    c.section("identifier").fail("theta0", "is required with start_at_certainty_equivalence: true: its default "
                                           "(zeros) has b_p = 0, which has no certainty-equivalence parameters");
  if (m.law.form == control::AdaptationForm::robust) {
    // At the controller level, as gamma_indirect of the second-order CMRAC.
    m.gamma_indirect = c.number_or("gamma_indirect", m.gamma_indirect, kZeroToTwo);
    m.indirect_warmup_updates =
        static_cast<std::uint32_t>(c.integer_or("indirect_warmup_updates", 0, 0, 1000000000));
  } else if (mods) {
    m.gamma_couple = mods->number_or("gamma_couple", 0.0, Range::non_negative());
  }
  if (mods) mods->finish();
  std::vector<DefaultUsed> defaults = defaults_used(c, m.law);
  if (!c.section("identifier").has("theta0"))
    defaults.push_back({"identifier.theta0", "identifier theta0", list_text(theta0)});
  check_law<control::CmracFirstOrder<HasOffset>>(c, m, defaults);
  return m;
}

template control::FirstOrderLawConfig<false> parse_mrac_first_order<false>(const YamlSection&, double);
template control::FirstOrderLawConfig<true> parse_mrac_first_order<true>(const YamlSection&, double);
template control::CmracFirstOrderConfig<false> parse_cmrac_first_order<false>(const YamlSection&, double);
template control::CmracFirstOrderConfig<true> parse_cmrac_first_order<true>(const YamlSection&, double);

void describe_law(std::ostream& os, const control::FirstOrderLawConfig<false>& c) { describe_mrac(os, c); }
void describe_law(std::ostream& os, const control::FirstOrderLawConfig<true>& c) { describe_mrac(os, c); }
void describe_law(std::ostream& os, const control::CmracFirstOrderConfig<false>& c) { describe_cmrac(os, c); }
void describe_law(std::ostream& os, const control::CmracFirstOrderConfig<true>& c) { describe_cmrac(os, c); }

}  // namespace cmracd::config
