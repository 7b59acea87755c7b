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

constexpr int kN = 4;  // [k, theta1, theta2, theta0]; ARX [-a_p1, -a_p2, k_p, k_p b_p0]
using Vec = ident::Vector<kN>;
using Identifier = control::CmracSecondOrderConfig<false>::Identifier;

Vec to_vector(const std::vector<double>& v) {
  Vec out;
  for (int i = 0; i < kN; ++i) out(i) = v[static_cast<std::size_t>(i)];
  return out;
}

Vec vector4(const YamlSection& s, const std::string& key) { return to_vector(s.numbers(key, kN, kN)); }

const Range kZeroToTwo{0.0, 2.0, true, true};           // (0, 2)
const Range kZeroToTwoClosed{0.0, 2.0, false, true};    // [0, 2)

// What MRAC-2 and CMRAC-2 share: form, reference model, sign, scaling, theta0.
struct Common {
  control::AdaptationForm form = control::AdaptationForm::robust;
  control::SecondOrderReferenceModel model{};
  double k_p_sign = 1.0;
  control::SignalScaling scaling{};
  std::optional<Vec> theta0;
};

Common parse_common(const YamlSection& c, double period_s) {
  Common out;
  out.form = control::adaptation_form_from_string(c.choice("form", {"robust", "seed"}));
  const ReferenceModelChoice rm = parse_reference_model(c, period_s);
  if (rm.order != control::ReferenceModelOrder::second)
    c.fail("reference_model", "a second-order law needs reference_model.order: 2");
  out.model = rm.second;
  const long sign = c.integer_or("k_p_sign", 1, -1, 1);
  if (sign == 0) c.fail("k_p_sign", "must be +1 or -1 (the known sign of the plant's high-frequency gain k_p)");
  out.k_p_sign = static_cast<double>(sign);
  if (out.form == control::AdaptationForm::robust) {
    // The robust form adapts per unit over these ranges (the seed form runs on raw units).
    const YamlSection s = c.section("scaling");
    out.scaling.output.min = s.number("output_min", Range::any());
    out.scaling.output.max = s.number("output_max", Range::any());
    if (!(out.scaling.output.max > out.scaling.output.min)) s.fail("output_max", "must be greater than output_min");
    out.scaling.input.min = s.number("input_min", Range::any());
    out.scaling.input.max = s.number("input_max", Range::any());
    if (!(out.scaling.input.max > out.scaling.input.min)) s.fail("input_max", "must be greater than input_min");
    // The YAML laws have no offset parameter (docs/control_second_order.md section 4).
    if (out.scaling.output.min != 0.0 || out.scaling.input.min != 0.0)
      s.fail(out.scaling.output.min != 0.0 ? "output_min" : "input_min",
             "must be 0 without an offset parameter: a shifted range adds a constant to the plant that "
             "theta^T varpi cannot match (at theta* the loop sits off the reference model)");
    s.finish();
  }
  if (const auto t = c.numbers_if("theta0", kN, kN)) out.theta0 = to_vector(*t);
  return out;
}

// The keys MRAC-2 and CMRAC-2 share, into either law's configuration.
template <class LawConfig>
void apply(const Common& common, LawConfig& m) {
  m.form = common.form;
  m.reference_model = common.model;
  m.k_p_sign = common.k_p_sign;
  m.scaling = common.scaling;
  if (common.theta0) m.theta0 = *common.theta0;
}

// k_sign = sgn(k*) = sgn(k_m) sgn(k_p): the side of zero the bounds must keep k on.
control::RobustLawConfig<kN> parse_robust(const YamlSection& c, double k_sign) {
  control::RobustLawConfig<kN> r;
  // The law's default box keeps k > 0; with sgn(k*) = -1 the default is its mirror image.
  if (k_sign < 0.0) {
    r.box.lower(control::kThetaK) = -r.box.upper(control::kThetaK);
    r.box.upper(control::kThetaK) = -control::default_second_order_box<kN>().lower(control::kThetaK);
  }
  const auto s = c.section_if("robust");
  if (!s) return r;
  r.gamma = s->number_or("gamma", r.gamma, Range::positive());
  r.rho_min = s->number_or("rho_min", r.rho_min, Range::positive());
  r.rho_max = s->number_or("rho_max", r.rho_max, Range::positive());
  // A default in these rules is said to be one.
  const auto given = [&](const char* key, double v) {
    std::ostringstream os;
    use_exact_numbers(os);
    os << v;
    return s->has(key) ? os.str() : os.str() + ", its default: robust." + key + " is not given";
  };
  if (r.rho_min > r.rho_max) s->fail("rho_min", "must be <= rho_max (" + given("rho_max", r.rho_max) + ")");
  if (!(r.gamma * r.rho_max < 2.0))
    s->fail("gamma", "gamma * rho_max must be < 2 (stability of the normalized augmented-error law), got " +
                         std::to_string(r.gamma * r.rho_max) + " (gamma " + given("gamma", r.gamma) + "; rho_max " +
                         given("rho_max", r.rho_max) + ")");
  if (const auto b = s->section_if("bounds")) {
    r.box.lower = vector4(*b, "lower");
    r.box.upper = vector4(*b, "upper");
    for (int i = 0; i < kN; ++i)
      if (!(r.box.lower(i) <= r.box.upper(i)))
        b->fail("upper", "must be >= lower element by element (element " + std::to_string(i) + ")");
    if (k_sign > 0.0 && !(r.box.lower(control::kThetaK) > 0.0))
      b->fail("lower", "lower[0] (k) must be > 0: sgn(k*) = sgn(k_m) sgn(k_p) = +1 is known");
    if (k_sign < 0.0 && !(r.box.upper(control::kThetaK) < 0.0))
      b->fail("upper", "upper[0] (k) must be < 0: sgn(k*) = sgn(k_m) sgn(k_p) = -1 is known");
    b->finish();
  }
  r.adaptation_decimation = static_cast<int>(
      s->integer_or("adaptation_decimation", 1, 1, control::kMaxAdaptationDecimation));
  // Absent: the law's default (e-modification towards the start). Given without a
  // prior: towards the start as well; a given prior is used as it is.
  if (s->has("leakage")) {
    r.leakage = parse_leakage<kN>(*s);
    r.leakage_towards_start = !s->section("leakage").has("prior");
  }
  r.dead_zone = parse_dead_zone(*s);
  r.freeze_on_saturation = s->boolean_or("freeze_on_saturation", true);
  s->finish();
  return r;
}

control::SeedLawConfig parse_seed(const YamlSection& c, bool cmrac) {
  control::SeedLawConfig seed;
  const auto s = c.section_if("seed");
  if (!s) return seed;
  seed.gamma = s->number_or("gamma", seed.gamma, Range::positive());
  seed.dead_zone = s->number_or("dead_zone", 0.0, Range::non_negative());
  if (cmrac) seed.gamma_couple = s->number_or("gamma_couple", 0.0, Range::non_negative());
  s->finish();
  return seed;
}

void describe_common(std::ostream& os, control::AdaptationForm form, const control::SecondOrderReferenceModel& m,
                     double k_p_sign, const control::SignalScaling& sc, const Vec& theta0) {
  os << "  order: 2\n  form: " << control::to_string(form) << "\n";
  describe_reference_model(os, m);
  os << "  k_p_sign: " << k_p_sign << "\n";
  if (form == control::AdaptationForm::robust)
    os << "  scaling: {output_min: " << sc.output.min << ", output_max: " << sc.output.max
       << ", input_min: " << sc.input.min << ", input_max: " << sc.input.max << "}\n";
  os << "  theta0: " << yaml_list(theta0) << "\n";
}

void describe_robust(std::ostream& os, const control::RobustLawConfig<kN>& r) {
  os << "  robust:\n    gamma: " << r.gamma << "\n    rho_min: " << r.rho_min << "\n    rho_max: " << r.rho_max
     << "\n    bounds: {lower: " << yaml_list(r.box.lower)
     << ", upper: " << yaml_list(r.box.upper) << "}\n    adaptation_decimation: "
     << r.adaptation_decimation << "\n";
  // As describe_leakage_and_dead_zone, but a prior at the start is written as no prior.
  os << "    leakage: {kind: " << to_string(r.leakage.kind);
  if (r.leakage.kind != control::LeakageKind::none) {
    os << ", rate: " << r.leakage.rate;
    if (!r.leakage_towards_start) os << ", prior: " << yaml_list(r.leakage.prior);
  }
  os << "}\n    dead_zone: {absolute: " << r.dead_zone.absolute << ", normalized: " << r.dead_zone.normalized << "}\n";
  os << "    freeze_on_saturation: " << (r.freeze_on_saturation ? "true" : "false") << "\n";
}

void describe_seed(std::ostream& os, const control::SeedLawConfig& s, bool cmrac) {
  os << "  seed: {gamma: " << s.gamma << ", dead_zone: " << s.dead_zone;
  if (cmrac) os << ", gamma_couple: " << s.gamma_couple;  // parse_seed reads it for CMRAC only
  os << "}\n";
}

}  // namespace

// The default theta0 (u = r, k = 1) on the side of zero sgn(k*) puts k: u = -r when it is -1.
template <class LawConfig>
void default_theta0_sign(const YamlSection& c, LawConfig& m) {
  if (!c.has("theta0")) m.theta0(control::kThetaK) = control::rho_sign(m.reference_model, m.k_p_sign);
}

control::MracSecondOrderConfig<false> parse_mrac_second_order(const YamlSection& c, double period_s) {
  control::MracSecondOrderConfig<false> m;
  apply(parse_common(c, period_s), m);
  if (m.form == control::AdaptationForm::robust) {
    default_theta0_sign(c, m);
    m.robust = parse_robust(c, control::rho_sign(m.reference_model, m.k_p_sign));
    m.gamma_rho = c.number_or("gamma_rho", m.gamma_rho, kZeroToTwoClosed);
    // The default rho^(0) (1) on the sign's side, like theta0's k.
    m.rho0 = c.number_or("rho0", control::rho_sign(m.reference_model, m.k_p_sign) * m.rho0, Range::any());
  } else {
    m.seed = parse_seed(c, false);
  }
  check_law<control::MracSecondOrder<false>>(c, m);
  return m;
}

control::CmracSecondOrderConfig<false> parse_cmrac_second_order(const YamlSection& c, double period_s) {
  control::CmracSecondOrderConfig<false> m;
  apply(parse_common(c, period_s), m);
  m.start_at_certainty_equivalence = c.boolean_or("start_at_certainty_equivalence", false);
  m.identifier = parse_identifier<Identifier>(c, ident::Vector<Identifier::kParameters>::Zero(),
                                              m.form == control::AdaptationForm::robust);
  if (m.start_at_certainty_equivalence && !c.section("identifier").has("theta0"))
    c.section("identifier").fail("theta0", "is required with start_at_certainty_equivalence: true: its default "
                                           "(zeros) has k_p = 0, which has no certainty-equivalence parameters");
  if (m.form == control::AdaptationForm::robust) {
    default_theta0_sign(c, m);
    m.robust = parse_robust(c, control::rho_sign(m.reference_model, m.k_p_sign));
    m.gamma_indirect = c.number_or("gamma_indirect", m.gamma_indirect, kZeroToTwo);
    m.b_p0_max = c.number_or("b_p0_max", m.b_p0_max, Range::open(0.0, 1.0));
    m.freeze_on_lost_excitation = c.boolean_or("freeze_on_lost_excitation", true);
  } else {
    m.seed = parse_seed(c, true);
  }
  check_law<control::CmracSecondOrder<false>>(c, m);
  return m;
}

void describe_law(std::ostream& os, const control::MracSecondOrderConfig<false>& c) {
  describe_common(os, c.form, c.reference_model, c.k_p_sign, c.scaling, c.theta0);
  if (c.form == control::AdaptationForm::robust) {
    describe_robust(os, c.robust);
    os << "  gamma_rho: " << c.gamma_rho << "\n  rho0: " << c.rho0 << "\n";
  } else {
    describe_seed(os, c.seed, false);
  }
}

void describe_law(std::ostream& os, const control::CmracSecondOrderConfig<false>& c) {
  describe_common(os, c.form, c.reference_model, c.k_p_sign, c.scaling, c.theta0);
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

}  // namespace cmracd::config
