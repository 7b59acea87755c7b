// `controller: {type: mrac | cmrac, order: 2, ...}`: the second-order adaptive laws.
// Keys and ranges: docs/configuration_controller.md.
#include "config/second_order_controller_section.hpp"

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

// N = 4: [k, theta1, theta2, theta0], ARX [-a_p1, -a_p2, k_p, k_p b_p0];
// N = 5 with `offset: true`: d and the ARX constant c appended.
template <int N>
using Vec = ident::Vector<N>;

template <int N>
Vec<N> to_vector(const std::vector<double>& v) {
  Vec<N> out;
  for (int i = 0; i < N; ++i) out(i) = v[static_cast<std::size_t>(i)];
  return out;
}

template <int N>
Vec<N> vector_n(const YamlSection& s, const std::string& key) {
  return to_vector<N>(s.numbers(key, N, N));
}

const Range kZeroToTwo{0.0, 2.0, true, true};           // (0, 2)
const Range kZeroToTwoClosed{0.0, 2.0, false, true};    // [0, 2)

// What MRAC-2 and CMRAC-2 share: form, reference model, sign, scaling, theta0.
template <int N>
struct Common {
  control::AdaptationForm form = control::AdaptationForm::robust;
  control::SecondOrderReferenceModel model{};
  control::PlantKnowledge plant{};
  control::SignalScaling scaling{};
  std::optional<Vec<N>> theta0;
};

template <int N>
Common<N> parse_common(const YamlSection& c, double period_s) {
  Common<N> out;
  out.form = control::adaptation_form_from_string(c.choice("form", {"robust", "seed"}));
  const ReferenceModelChoice rm = parse_reference_model(c, period_s);
  if (rm.order != control::ReferenceModelOrder::second)
    c.fail("reference_model", "a second-order law needs reference_model.order: 2");
  out.model = rm.second;
  c.refuse_renamed("k_p_sign", "plant.gain_sign");
  if (const auto plant = c.section_if("plant")) {
    for (const char* key : {"gain_abs_min", "gain_abs_max"})
      if (plant->has(key))
        plant->fail(key, "applies to the first order; the second order bounds its gain relative to the "
                         "model's: robust.rho_min, robust.rho_max");
    out.plant.gain_sign = parse_gain_sign(*plant);
    plant->finish();
  }
  if (out.form == control::AdaptationForm::robust) out.scaling = parse_law_scaling(c);
  if (const auto t = c.numbers_if("theta0", N, N)) out.theta0 = to_vector<N>(*t);
  return out;
}

// The keys MRAC-2 and CMRAC-2 share, into either law's configuration.
template <int N, class LawConfig>
void apply(const Common<N>& common, LawConfig& m) {
  m.form = common.form;
  m.reference_model = common.model;
  m.plant = common.plant;
  m.scaling = common.scaling;
  if (common.theta0) m.theta0 = *common.theta0;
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
  static const KeyTable<S> cmrac_keys = make(true);
  return cmrac ? cmrac_keys : mrac;
}

namespace {

// k_sign = sgn(k*) = sgn(k_m) sgn(k_p): the side of zero the bounds must keep k on.
template <int N>
control::RobustLawConfig<N> parse_robust(const YamlSection& c, double k_sign) {
  control::RobustLawConfig<N> r;
  // The law's default bounds keep k > 0; with sgn(k*) = -1 the default is its mirror image.
  if (k_sign < 0.0) {
    r.bounds.lower(control::kThetaK) = -r.bounds.upper(control::kThetaK);
    r.bounds.upper(control::kThetaK) = -control::default_second_order_box<N>().lower(control::kThetaK);
  }
  if (const auto s = c.section_if("robust")) robust_keys_second_order<N>().read(*s, r);
  return r;
}

control::SeedLawConfig parse_seed(const YamlSection& c, bool cmrac) {
  control::SeedLawConfig seed;
  if (const auto s = c.section_if("seed")) seed_keys_second_order(cmrac).read(*s, seed);
  return seed;
}

template <int N>
void describe_common(std::ostream& os, control::AdaptationForm form, const control::SecondOrderReferenceModel& m,
                     int gain_sign, const control::SignalScaling& sc, const Vec<N>& theta0) {
  os << "  order: 2\n  offset: " << (N == 5 ? "true" : "false") << "\n  form: " << control::to_string(form) << "\n";
  describe_reference_model(os, m);
  os << "  plant: {gain_sign: " << gain_sign << "}\n";
  if (form == control::AdaptationForm::robust) describe_scaling(os, sc);
  os << "  theta0: " << yaml_list(theta0) << "\n";
}

template <int N>
void describe_robust(std::ostream& os, const control::RobustLawConfig<N>& r) {
  os << "  robust:\n";
  robust_keys_second_order<N>().write(os, r, 4);
}

void describe_seed(std::ostream& os, const control::SeedLawConfig& s, bool cmrac) {
  os << "  seed:\n";
  seed_keys_second_order(cmrac).write(os, s, 4);
}

}  // namespace

// The default theta0 (u = r, k = 1) on the side of zero sgn(k*) puts k: u = -r when it is -1.
template <class LawConfig>
void default_theta0_sign(const YamlSection& c, LawConfig& m) {
  if (!c.has("theta0")) m.theta0(control::kThetaK) = control::rho_sign(m.reference_model, m.plant.gain_sign);
}

template <bool HasOffset>
control::MracSecondOrderConfig<HasOffset> parse_mrac_second_order(const YamlSection& c, double period_s) {
  constexpr int N = control::kSecondOrderParameters<HasOffset>;
  control::MracSecondOrderConfig<HasOffset> m;
  apply(parse_common<N>(c, period_s), m);
  if (m.form == control::AdaptationForm::robust) {
    default_theta0_sign(c, m);
    m.robust = parse_robust<N>(c, control::rho_sign(m.reference_model, m.plant.gain_sign));
    m.gamma_rho = c.number_or("gamma_rho", m.gamma_rho, kZeroToTwoClosed);
    // The default rho^(0) (1) on the sign's side, like theta0's k.
    m.rho0 = c.number_or("rho0", control::rho_sign(m.reference_model, m.plant.gain_sign) * m.rho0, Range::any());
  } else {
    m.seed = parse_seed(c, false);
  }
  check_law<control::MracSecondOrder<HasOffset>>(c, m);
  return m;
}

template <bool HasOffset>
control::CmracSecondOrderConfig<HasOffset> parse_cmrac_second_order(const YamlSection& c, double period_s) {
  constexpr int N = control::kSecondOrderParameters<HasOffset>;
  using Identifier = typename control::CmracSecondOrderConfig<HasOffset>::Identifier;
  control::CmracSecondOrderConfig<HasOffset> m;
  apply(parse_common<N>(c, period_s), m);
  m.start_at_certainty_equivalence = c.boolean_or("start_at_certainty_equivalence", false);
  m.identifier = parse_identifier<Identifier>(c, ident::Vector<Identifier::kParameters>::Zero(),
                                              m.form == control::AdaptationForm::robust);
  if (m.start_at_certainty_equivalence && !c.section("identifier").has("theta0"))
    c.section("identifier").fail("theta0", "is required with start_at_certainty_equivalence: true: its default "
                                           "(zeros) has k_p = 0, which has no certainty-equivalence parameters");
  if (m.form == control::AdaptationForm::robust) {
    default_theta0_sign(c, m);
    m.robust = parse_robust<N>(c, control::rho_sign(m.reference_model, m.plant.gain_sign));
    m.gamma_indirect = c.number_or("gamma_indirect", m.gamma_indirect, kZeroToTwo);
    m.b_p0_max = c.number_or("b_p0_max", m.b_p0_max, Range::open(0.0, 1.0));
    m.freeze_on_lost_excitation = c.boolean_or("freeze_on_lost_excitation", true);
  } else {
    m.seed = parse_seed(c, true);
  }
  check_law<control::CmracSecondOrder<HasOffset>>(c, m);
  return m;
}

namespace {

template <bool HasOffset>
void describe_mrac(std::ostream& os, const control::MracSecondOrderConfig<HasOffset>& c) {
  describe_common(os, c.form, c.reference_model, c.plant.gain_sign, c.scaling, c.theta0);
  if (c.form == control::AdaptationForm::robust) {
    describe_robust(os, c.robust);
    os << "  gamma_rho: " << c.gamma_rho << "\n  rho0: " << c.rho0 << "\n";
  } else {
    describe_seed(os, c.seed, false);
  }
}

template <bool HasOffset>
void describe_cmrac(std::ostream& os, const control::CmracSecondOrderConfig<HasOffset>& c) {
  using Identifier = typename control::CmracSecondOrderConfig<HasOffset>::Identifier;
  describe_common(os, c.form, c.reference_model, c.plant.gain_sign, c.scaling, c.theta0);
  os << "  start_at_certainty_equivalence: " << (c.start_at_certainty_equivalence ? "true" : "false") << "\n";
  describe_identifier<Identifier>(os, c.identifier);
  if (c.form == control::AdaptationForm::robust) {
    describe_robust(os, c.robust);
    os << "  gamma_indirect: " << c.gamma_indirect << "\n  b_p0_max: " << c.b_p0_max
       << "\n  freeze_on_lost_excitation: " << (c.freeze_on_lost_excitation ? "true" : "false") << "\n";
  } else {
    describe_seed(os, c.seed, true);
  }
}

}  // namespace

template const KeyTable<control::RobustLawConfig<4>>& robust_keys_second_order<4>();
template const KeyTable<control::RobustLawConfig<5>>& robust_keys_second_order<5>();
template control::MracSecondOrderConfig<false> parse_mrac_second_order<false>(const YamlSection&, double);
template control::MracSecondOrderConfig<true> parse_mrac_second_order<true>(const YamlSection&, double);
template control::CmracSecondOrderConfig<false> parse_cmrac_second_order<false>(const YamlSection&, double);
template control::CmracSecondOrderConfig<true> parse_cmrac_second_order<true>(const YamlSection&, double);

void describe_law(std::ostream& os, const control::MracSecondOrderConfig<false>& c) { describe_mrac(os, c); }
void describe_law(std::ostream& os, const control::MracSecondOrderConfig<true>& c) { describe_mrac(os, c); }
void describe_law(std::ostream& os, const control::CmracSecondOrderConfig<false>& c) { describe_cmrac(os, c); }
void describe_law(std::ostream& os, const control::CmracSecondOrderConfig<true>& c) { describe_cmrac(os, c); }

}  // namespace cmracd::config
