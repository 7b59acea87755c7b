// `controller: {type: mrac | cmrac, order: 2, ...}`: the second-order adaptive laws.
// Keys and ranges: docs/configuration_controller.md (tables generated from here).
#include "config/second_order_controller_section.hpp"

#include <string>
#include <type_traits>
#include <vector>

#include "config/identifier_section.hpp"
#include "config/law_check.hpp"
#include "config/reference_model_section.hpp"
#include "config/robust_modifications_section.hpp"
#include "config/yaml_list.hpp"
#include "config/yaml_section.hpp"

namespace cmracd::config {

namespace {

const Range kZeroToTwo{0.0, 2.0, true, true};         // (0, 2)
const Range kZeroToTwoClosed{0.0, 2.0, false, true};  // [0, 2)

template <class C>
constexpr bool kIsCmrac = requires(C c) { c.identifier; };

template <class C>
bool robust(const C& c) {
  return c.form == control::AdaptationForm::robust;
}

// sgn(k*) = sgn(k_m) sgn(k_p): the side of zero k (theta0's, rho0, the bounds) starts on.
template <class C>
double k_sign(const C& c) {
  return control::rho_sign(c.reference_model, c.plant.gain_sign);
}

// Keys MRAC-2 and CMRAC-2 share: form, reference model, sign, scaling, theta0.
// The reference model is read by parse_second_order first (it needs the
// loop period); the table writes it back and documents it.
template <class C>
void add_head_keys(KeyTable<C>& k) {
  constexpr int n = C::kParameters;
  k.choice("form", &C::form, {{"robust", control::AdaptationForm::robust}, {"seed", control::AdaptationForm::seed}},
           "robust (per unit, normalized laws with projection etc.) or the thesis's equations", Presence::required);
  k.custom(  // read by parse_controller (it picks the law), written by describe_second_order
      "offset", [](const YamlSection&, C&, Over) {}, [](std::ostream&, const C&, int) {},
      {{"offset", "boolean", "—", "false", "",
        "`HasOffset`, as in order 1: the constant d in the law (theta = `[k, theta1, theta2, theta0, d]`) and c in "
        "the ARX model (`[-a_p1, -a_p2, k_p, k_p b_p0, c]`): every vector has 5 elements"}});
  k.custom(
      "reference_model", [](const YamlSection&, C&, Over) {},
      [](std::ostream& os, const C& c, int) { describe_reference_model(os, c.reference_model); },
      {{"reference_model", "mapping", "—", "required", "order 2 (below)", "W_m of eq. 2.8"}});
  k.renamed("k_p_sign", "plant.gain_sign");
  KeyTable<control::PlantKnowledge> plant;
  add_gain_sign_key(plant, "the known sign of the plant's high-frequency gain k_p (the same key as the first order's)");
  for (const char* key : {"gain_abs_min", "gain_abs_max"})
    plant.refused(key, "applies to the first order; the second order bounds its gain relative to the model's: "
                       "robust.rho_min, robust.rho_max");
  k.section("plant", &C::plant, plant);
  k.section("scaling", &C::scaling, scaling_keys(), Presence::required).applies_if(robust<C>);
  k.custom(
      "theta0",
      [](const YamlSection& s, C& c, Over) {
        // The default (u = r, k = 1) on the side of zero sgn(k*) puts k: u = -r when it is -1.
        if (!s.has("theta0") && robust(c)) c.theta0(control::kThetaK) = k_sign(c);
        if (const auto t = s.numbers_if("theta0", n, n))
          for (int i = 0; i < n; ++i) c.theta0(i) = (*t)[static_cast<std::size_t>(i)];
      },
      [](std::ostream& os, const C& c, int indent) {
        os << std::string(static_cast<std::size_t>(indent), ' ') << "theta0: " << yaml_list(c.theta0) << "\n";
      },
      {{"theta0", "list of " + std::to_string(n) + " numbers", "form units",
        "`[1, 0, 0, 0]` (u = r); with `robust` and sgn(k_m k_p) = -1, `[-1, 0, 0, 0]`", "finite",
        "initial `[k, theta1, theta2, theta0 (, d)]`; CMRAC ignores it with `start_at_certainty_equivalence`"}});
}

// robust: (its own table) and seed:, each only in its form.
template <class C>
void add_form_sections(KeyTable<C>& k) {
  constexpr int n = C::kParameters;
  k.custom(
       "robust",
       [](const YamlSection& s, C& c, Over) {
         // The law's default bounds keep k > 0; with sgn(k*) = -1 the default is its mirror image.
         if (k_sign(c) < 0.0) {
           c.robust.bounds.lower(control::kThetaK) = -c.robust.bounds.upper(control::kThetaK);
           c.robust.bounds.upper(control::kThetaK) = -control::default_second_order_box<n>().lower(control::kThetaK);
         }
         if (const auto r = s.section_if("robust")) robust_keys_second_order<n>().read(*r, c.robust);
       },
       [](std::ostream& os, const C& c, int indent) {
         os << std::string(static_cast<std::size_t>(indent), ' ') << "robust:\n";
         robust_keys_second_order<n>().write(os, c.robust, indent + 2);
       },
       {{"robust", "mapping", "—", "defaults below", "`form: robust` only", "the robust law"}})
      .applies_if(robust<C>);
  k.custom(
       "seed",
       [](const YamlSection& s, C& c, Over) {
         if (const auto r = s.section_if("seed")) seed_keys_second_order(kIsCmrac<C>).read(*r, c.seed);
       },
       [](std::ostream& os, const C& c, int indent) {
         os << std::string(static_cast<std::size_t>(indent), ' ') << "seed:\n";
         seed_keys_second_order(kIsCmrac<C>).write(os, c.seed, indent + 2);
       },
       {{"seed", "mapping", "—", "defaults below", "`form: seed` only", "the seed law"}})
      .applies_if([](const C& c) { return !robust(c); });
}

template <bool HasOffset>
const KeyTable<control::MracSecondOrderConfig<HasOffset>>& mrac_keys() {
  using C = control::MracSecondOrderConfig<HasOffset>;
  static const KeyTable<C> t = [] {
    KeyTable<C> k;
    add_head_keys(k);
    add_form_sections(k);
    k.number("gamma_rho", &C::gamma_rho, kZeroToTwoClosed, "per update", "gain of rho^ (0 holds `rho0`)")
        .applies_if(robust<C>);
    k.custom(
         "rho0",
         [](const YamlSection& s, C& c, Over) {
           // The default rho^(0) (1) on the sign's side, like theta0's k.
           c.rho0 = s.number_or("rho0", k_sign(c) * c.rho0, Range::any());
         },
         [](std::ostream& os, const C& c, int indent) {
           os << std::string(static_cast<std::size_t>(indent), ' ') << "rho0: " << c.rho0 << "\n";
         },
         {{"rho0", "number", "per unit", "sgn(k_p / k_m) · 1",
           "in sgn(k_p / k_m) · [`rho_min`, `rho_max`] (checked by the law)", "initial rho^ = k_p / k_m"}})
        .applies_if(robust<C>);
    return k;
  }();
  return t;
}

template <bool HasOffset>
const KeyTable<control::CmracSecondOrderConfig<HasOffset>>& cmrac_keys() {
  using C = control::CmracSecondOrderConfig<HasOffset>;
  using Identifier = typename C::Identifier;
  static const KeyTable<C> t = [] {
    KeyTable<C> k;
    add_head_keys(k);
    k.boolean("start_at_certainty_equivalence", &C::start_at_certainty_equivalence,
              "theta(0) = theta* of `identifier.theta0`");
    k.custom(
        "identifier",
        [](const YamlSection& s, C& c, Over) {
          c.identifier = parse_identifier<Identifier>(s, ident::Vector<Identifier::kParameters>::Zero(), robust(c));
          if (c.start_at_certainty_equivalence && !s.section("identifier").has("theta0"))
            s.section("identifier").fail("theta0", "is required with start_at_certainty_equivalence: true: its "
                                                   "default (zeros) has k_p = 0, which has no certainty-equivalence "
                                                   "parameters");
        },
        [](std::ostream& os, const C& c, int) { describe_identifier<Identifier>(os, c.identifier); },
        {{"identifier", "mapping", "—", "required", "below", "the online identifier of the ARX model"}});
    add_form_sections(k);
    k.number("gamma_indirect", &C::gamma_indirect, kZeroToTwo, "per update", "indirect (Gauss-Newton) gain")
        .applies_if(robust<C>)
        .allowed("in (0, 2); `robust` only");
    k.number("b_p0_max", &C::b_p0_max, Range::open(0.0, 1.0), "", "|b^_p0| ≤ b_p0_max (zero cancellation)")
        .applies_if(robust<C>)
        .allowed("in (0, 1); `robust` only");
    k.boolean("freeze_on_lost_excitation", &C::freeze_on_lost_excitation,
              "hold theta while the identifier reports lost excitation (needs `min_excitation_ratio` > 0)")
        .applies_if(robust<C>)
        .allowed("`robust` only");
    return k;
  }();
  return t;
}

template <class C>
const KeyTable<C>& keys_of() {
  if constexpr (kIsCmrac<C>) return cmrac_keys<C::kParameters == 5>();
  else return mrac_keys<C::kParameters == 5>();
}

// The reference model first (it needs the loop period), then the declarations,
// then the law's own rules (check_law).
template <class Law, class C>
C parse_second_order(const YamlSection& c, double period_s) {
  C m;
  const ReferenceModelChoice rm = parse_reference_model(c, period_s);
  if (rm.order != control::ReferenceModelOrder::second)
    c.fail("reference_model", "a second-order law needs reference_model.order: 2");
  m.reference_model = rm.second;
  keys_of<C>().read_keys(c, m);  // parse_controller finishes the section
  check_law<Law>(c, m);
  return m;
}

template <class C>
void describe_second_order(std::ostream& os, const C& c) {
  os << "  order: 2\n  offset: " << (C::kParameters == 5 ? "true" : "false") << "\n";
  keys_of<C>().write(os, c, 2);
}

}  // namespace

template <int N>
const KeyTable<control::RobustLawConfig<N>>& robust_keys_second_order() {
  using R = control::RobustLawConfig<N>;
  static const KeyTable<R> t = [] {
    KeyTable<R> k;
    add_robust_keys<R, N>(k, 2,
                          {"direct adaptation gain; `gamma * rho_max` < 2", "form units",
                           "k in [1e-9, 1e9] (in [-1e9, -1e-9] when sgn(k_m k_p) = -1), others ±1e9",
                           "`e_modification`, rate 0.01, towards the start (absent `leakage:`; `kind: none` turns it "
                           "off)"});
    // rho_min <= rho_max, gamma * rho_max < 2 and the bounds' rules are the law's (check_law).
    k.number("rho_min", &R::rho_min, Range::positive(), "per unit",
             "lower bound on |rho| = |k_p / k_m| (projection and the stability check)")
        .allowed("> 0, ≤ `rho_max`");
    k.number("rho_max", &R::rho_max, Range::positive(), "per unit", "upper bound on |rho|");
    return k;
  }();
  return t;
}

const KeyTable<control::SeedLawConfig>& seed_keys_second_order(bool cmrac) {
  using S = control::SeedLawConfig;
  const auto make = [](bool with_couple) {
    KeyTable<S> k;
    k.number("gamma", &S::gamma, Range::positive(), "per tick", "the thesis's gamma (eq. 2.10-2.13, 2.40-2.43)");
    k.number("dead_zone", &S::dead_zone, Range::non_negative(), "y (engineering)", "Delta of eq. 2.52 on |e_c|")
        .default_means("off");
    if (with_couple)
      k.number("gamma_couple", &S::gamma_couple, Range::non_negative(), "",
               "coupling of e_cl into the identifier (eq. 2.36-2.39); `cmrac` only")
          .default_means("off");
    return k;
  };
  static const KeyTable<S> mrac = make(false);
  static const KeyTable<S> with_couple = make(true);
  return cmrac ? with_couple : mrac;
}

std::vector<KeyRow> second_order_rows(bool cmrac) {
  return cmrac ? cmrac_keys<false>().rows() : mrac_keys<false>().rows();
}

template <bool HasOffset>
control::MracSecondOrderConfig<HasOffset> parse_mrac_second_order(const YamlSection& c, double period_s) {
  return parse_second_order<control::MracSecondOrder<HasOffset>, control::MracSecondOrderConfig<HasOffset>>(c, period_s);
}

template <bool HasOffset>
control::CmracSecondOrderConfig<HasOffset> parse_cmrac_second_order(const YamlSection& c, double period_s) {
  return parse_second_order<control::CmracSecondOrder<HasOffset>, control::CmracSecondOrderConfig<HasOffset>>(c,
                                                                                                             period_s);
}

template const KeyTable<control::RobustLawConfig<4>>& robust_keys_second_order<4>();
template const KeyTable<control::RobustLawConfig<5>>& robust_keys_second_order<5>();
template control::MracSecondOrderConfig<false> parse_mrac_second_order<false>(const YamlSection&, double);
template control::MracSecondOrderConfig<true> parse_mrac_second_order<true>(const YamlSection&, double);
template control::CmracSecondOrderConfig<false> parse_cmrac_second_order<false>(const YamlSection&, double);
template control::CmracSecondOrderConfig<true> parse_cmrac_second_order<true>(const YamlSection&, double);

void describe_law(std::ostream& os, const control::MracSecondOrderConfig<false>& c) { describe_second_order(os, c); }
void describe_law(std::ostream& os, const control::MracSecondOrderConfig<true>& c) { describe_second_order(os, c); }
void describe_law(std::ostream& os, const control::CmracSecondOrderConfig<false>& c) { describe_second_order(os, c); }
void describe_law(std::ostream& os, const control::CmracSecondOrderConfig<true>& c) { describe_second_order(os, c); }

}  // namespace cmracd::config
