// `controller.identifier:` for every CMRAC (keys: docs/configuration_controller.md).
#include "config/identifier_section.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Cholesky>

#include "config/key_table.hpp"
#include "config/yaml_list.hpp"
#include "config/yaml_section.hpp"
#include "control/second_order/prior.hpp"

namespace cmracd::config {

namespace {

const Range kZeroToTwo{0.0, 2.0, true, true};      // (0, 2)
const Range kUnitHalfOpen{0.0, 1.0, false, true};  // [0, 1)

template <int N>
ident::Vector<N> vector_of(const YamlSection& s, const std::string& key) {
  const std::vector<double> v = s.numbers(key, N, N);
  ident::Vector<N> out;
  for (int i = 0; i < N; ++i) out(i) = v[static_cast<std::size_t>(i)];
  return out;
}

template <class Identifier>
ident::Matrix<Identifier::kParameters> structured_prior(const YamlSection& p,
                                                        const ident::Vector<Identifier::kParameters>& theta0) {
  constexpr bool offset = std::is_same_v<Identifier, SecondOrderOffsetIdentifier>;
  if constexpr (std::is_same_v<Identifier, SecondOrderIdentifier> || offset) {
    const YamlSection s = p.section("structured_prior");
    control::StructuredPriorSpec spec;
    spec.gain_sigma_rel = s.number_or("gain_sigma_rel", spec.gain_sigma_rel, Range::non_negative());
    spec.dominant_pole_sigma = s.number_or("dominant_pole_sigma", spec.dominant_pole_sigma, Range::non_negative());
    spec.other_sigma = s.number_or("other_sigma", spec.other_sigma, Range::positive());
    spec.equation_noise_sigma = s.number("equation_noise_sigma", Range::positive());
    s.finish();
    try {
      return control::structured_prior_covariance<offset>(theta0, spec);
    } catch (const std::invalid_argument& e) {
      s.fail("", std::string(e.what()) + " (around identifier.theta0)");
    }
  } else {
    (void)theta0;
    p.fail("structured_prior", "exists only for the second-order identifier (it is built from a second-order "
                               "model's poles and zero); give diagonal or matrix");
  }
}

// P0: exactly one of diagonal (N numbers > 0), matrix (N*N, row-major,
// symmetric positive definite) or structured_prior (order 2).
template <class Identifier>
ident::Matrix<Identifier::kParameters> parse_p0(const YamlSection& id,
                                                const ident::Vector<Identifier::kParameters>& theta0) {
  constexpr int n = Identifier::kParameters;
  const YamlSection p = id.section("p0");
  const int given = int{p.has("diagonal")} + int{p.has("matrix")} + int{p.has("structured_prior")};
  if (given != 1) p.fail("", "give exactly one of diagonal, matrix or structured_prior");
  ident::Matrix<n> p0;
  if (p.has("diagonal")) {
    const ident::Vector<n> d = vector_of<n>(p, "diagonal");
    for (int i = 0; i < n; ++i)
      if (!(d(i) > 0.0)) p.fail("diagonal", "every element must be > 0 (a positive definite P0)");
    p0 = d.asDiagonal();
  } else if (p.has("matrix")) {
    const std::vector<double> m = p.numbers("matrix", n * n, n * n);
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) p0(r, c) = m[static_cast<std::size_t>(r * n + c)];
    if (!p0.isApprox(p0.transpose(), 1e-12))
      p.fail("matrix", "must be symmetric (P0 is a covariance; row-major, " + std::to_string(n * n) + " numbers)");
    if (Eigen::LLT<ident::Matrix<n>>(p0).info() != Eigen::Success)
      p.fail("matrix", "must be positive definite (P0 is a covariance)");
  } else {
    p0 = structured_prior<Identifier>(p, theta0);
  }
  p.finish();
  return p0;
}

template <int N>
void describe_p0(std::ostream& os, const ident::Matrix<N>& p0) {
  const ident::Matrix<N> diagonal = p0.diagonal().asDiagonal();
  if (p0 == diagonal) {
    os << "p0: {diagonal: ";
    os << yaml_list(p0.diagonal());
  } else {
    os << "p0: {matrix: ";
    const Eigen::Matrix<double, 1, N * N> flat = Eigen::Map<const Eigen::Matrix<double, 1, N * N>>(
        ident::Matrix<N>(p0.transpose()).data());  // column-major storage of the transpose = row-major
    os << yaml_list(flat.transpose());
  }
  os << "}\n";
}

std::vector<KeyRow> p0_rows(int n) {
  const std::string count = std::to_string(n);
  return {{"p0", "mapping", "—", "1000 I", "exactly one of the three below; rls, riv", "initial covariance"},
          {"p0.diagonal", "list of " + count + " numbers", "—", "—", "each > 0", "P0 = diag(...)"},
          {"p0.matrix", "list of " + std::to_string(n * n) + " numbers", "—", "—", "row-major, symmetric, positive definite",
           "P0 in full (what `--check-config` prints for a structured prior)"},
          {"p0.structured_prior", "mapping", "—", "—", "order 2 only; the nominal `theta0` must have real poles",
           "P0 of `control/second_order/prior.hpp` around `theta0`"},
          {"…structured_prior.equation_noise_sigma", "number", "form units of y", "required", "> 0",
           "std of one update's equation error (~3 σ_v / M)"},
          {"…structured_prior.gain_sigma_rel", "number", "—", "1", ">= 0", "prior std of a relative gain change"},
          {"…structured_prior.dominant_pole_sigma", "number", "—", "2e-06", ">= 0", "prior std of the dominant pole"},
          {"…structured_prior.other_sigma", "number", "—", "1e-07", "> 0", "isotropic remainder"}};
}

// p0 read and written for RLS and RIV: `p0` gives it in one of three forms
// (parse_p0), --check-config writes it as diagonal or matrix.
template <class Identifier, class Estimator>
void p0_key(KeyTable<Estimator>& k) {
  k.custom(
      "p0",
      [](const YamlSection& s, Estimator& e, Over) {
        if (s.has("p0")) e.p0 = parse_p0<Identifier>(s, e.theta0);
      },
      [](std::ostream& os, const Estimator& e, int indent) {
        os << std::string(static_cast<std::size_t>(indent), ' ');
        describe_p0(os, e.p0);
      },
      p0_rows(Identifier::kParameters));
}

// forgetting and lambda (only with forgetting), then p0: the keys RLS and RIV share.
template <class Identifier, class Estimator>
KeyTable<Estimator> estimator_keys(std::vector<std::pair<std::string, ident::Forgetting>> forgetting,
                                   const std::string& which) {
  KeyTable<Estimator> k;
  k.choice("forgetting", &Estimator::forgetting, std::move(forgetting), "how old data are discounted (" + which + ")");
  k.number("lambda", &Estimator::lambda, Range::open_closed(0.0, 1.0), "per update",
           "forgetting factor (lambda' for directional); not with `forgetting: none` (" + which + ")")
      .applies_if([](const Estimator& e) { return e.forgetting != ident::Forgetting::none; });
  p0_key<Identifier>(k);
  return k;
}

KeyTable<ident::ChangeDetectorConfig> change_detection_keys() {
  using C = ident::ChangeDetectorConfig;
  KeyTable<C> k;
  k.boolean("enabled", &C::enabled,
            "plant-change detection with a covariance increase (`ident/change_detector.hpp`, `docs/identification.md`)")
      .default_is("true in the robust forms, false in the seed forms")
      .allowed("rls, riv (not sl)");
  k.number("short_updates", &C::short_updates, Range::closed(2.0, 1e9), "updates",
           "memory of the score's mean g; also how long T must stay above the threshold, and how long the indirect "
           "step is skipped after an alarm");
  // >= 4 short_updates: the detector's own rule.
  k.number("long_updates", &C::long_updates, Range::closed(8.0, 1e12), "updates",
           "memory of the score's covariance R; the detector rests half of it after the start and after an alarm")
      .allowed("≥ 4 × `short_updates`");
  k.number("threshold", &C::threshold, Range::positive(), "",
           "on T = gᵀR⁻¹g (2−a)/a ~ χ²_N (40: p ≈ 1e-8 for N = 3, 4)");
  k.number("inflation", &C::inflation, Range::open(1.0, 1e12), "", "P × inflation at an alarm (never past P0's trace)");
  return k;
}

template <int N>
KeyTable<ident::SlConfig<N>> sl_keys() {
  KeyTable<ident::SlConfig<N>> k;
  k.number("alpha", &ident::SlConfig<N>::alpha, kZeroToTwo, "", "step size (seed eq. 2.78)");
  k.number("beta", &ident::SlConfig<N>::beta, Range::positive(), "", "normalization (seed eq. 2.78)");
  return k;
}

// The initial estimate, one key for whichever estimator runs.
template <class Config>
auto& active_theta0(Config& c) {
  return c.kind == control::IdentifierKind::rls ? c.rls.theta0 : c.kind == control::IdentifierKind::riv ? c.riv.theta0 : c.sl.theta0;
}

}  // namespace

template <class Identifier>
const KeyTable<typename Identifier::Config>& identifier_keys() {
  using C = typename Identifier::Config;
  using K = control::IdentifierKind;
  constexpr int n = Identifier::kParameters;
  static const KeyTable<C> t = [] {
    KeyTable<C> k;
    k.choice("kind", &C::kind, {{"rls", K::rls}, {"riv", K::riv}, {"sl", K::sl}}, "the estimator (`ident/`)");
    k.custom(
        "theta0",
        [](const YamlSection& s, C& c, Over) {
          if (s.has("theta0")) active_theta0(c) = vector_of<n>(s, "theta0");
          else (void)s.numbers_if("theta0", n, n);  // known here
        },
        [](std::ostream& os, const C& c, int indent) {
          os << std::string(static_cast<std::size_t>(indent), ' ') << "theta0: " << yaml_list(active_theta0(c))
             << "\n";
        },
        {{"theta0", "list of " + std::to_string(n) + " numbers", "the law's units", "zeros (order 1, `robust`: b_p = `gain_sign` × `gain_abs_min`)",
          "finite; required with `start_at_certainty_equivalence` (zeros have no gain)",
          "initial ARX estimate (order 2: `[-a_p1, -a_p2, k_p, k_p b_p0 (, c)]`; order 1: `[-a_p, b_p (, c)]`)"}});
    k.number("min_excitation_ratio", &C::min_excitation_ratio, kUnitHalfOpen, "",
             "below it the identifier reports lost excitation")
        .default_means("never lost");
    k.section("change_detection", &C::change, change_detection_keys()).applies_if([](const C& c) {
      return c.kind != K::sl;  // SL keeps no covariance to increase
    });
    using F = ident::Forgetting;
    k.merge(&C::rls, estimator_keys<Identifier, ident::RlsConfig<n>>(
                         {{"none", F::none}, {"exponential", F::exponential}, {"directional", F::directional}}, "rls"))
        .applies_if([](const C& c) { return c.kind == K::rls; });
    k.merge(&C::riv, estimator_keys<Identifier, ident::RivConfig<n>>(
                         {{"none", F::none}, {"exponential", F::exponential}}, "riv"))
        .applies_if([](const C& c) { return c.kind == K::riv; });
    // The profile's default is external (InstrumentConfig's own is auxiliary_estimates): parse_identifier.
    using S = ident::InstrumentSource;
    KeyTable<ident::InstrumentConfig> instruments;
    instruments.choice("instruments", &ident::InstrumentConfig::source,
                       {{"external", S::external}, {"auxiliary_estimates", S::auxiliary_estimates}},
                       "RIV instruments: y_m and r, or an auxiliary model of the estimates (riv)")
        .default_is("`external`");
    k.merge(&C::instruments, instruments).applies_if([](const C& c) { return c.kind == K::riv; });
    KeyTable<ident::RivConfig<n>> bootstrap;
    bootstrap.integer("bootstrap_ls_updates", &ident::RivConfig<n>::bootstrap_ls_updates, 0, 1000000000L, "updates",
                      "the first N updates are least squares (v = φ), then the instruments take over; 10-200 keeps "
                      "RIV from freezing after a large P0 (riv; `docs/identification.md`)")
        .default_means("the seed's RIV");
    k.merge(&C::riv, bootstrap).applies_if([](const C& c) { return c.kind == K::riv; });
    k.section("sl", &C::sl, sl_keys<n>()).applies_if([](const C& c) { return c.kind == K::sl; });
    return k;
  }();
  return t;
}

template <class Identifier>
typename Identifier::Config parse_identifier(const YamlSection& controller,
                                             const ident::Vector<Identifier::kParameters>& default_theta0,
                                             bool change_detection_by_default) {
  typename Identifier::Config id;
  const YamlSection s = controller.section("identifier");
  // The defaults that depend on the kind, before the declarations read over them.
  id.kind = control::identifier_kind_from_string(s.choice_or("kind", "rls", {"rls", "riv", "sl"}));
  active_theta0(id) = default_theta0;
  id.change.enabled = change_detection_by_default && id.kind != control::IdentifierKind::sl;
  if (id.kind == control::IdentifierKind::riv) id.instruments.source = ident::InstrumentSource::external;
  identifier_keys<Identifier>().read(s, id);
  return id;
}

template <class Identifier>
void describe_identifier(std::ostream& os, const typename Identifier::Config& id) {
  os << "  identifier:\n";
  identifier_keys<Identifier>().write(os, id, 4);
}

std::vector<KeyRow> identifier_rows() { return identifier_keys<SecondOrderIdentifier>().rows(); }

template FirstOrderIdentifier::Config parse_identifier<FirstOrderIdentifier>(const YamlSection&,
                                                                            const ident::Vector<2>&, bool);
template FirstOrderOffsetIdentifier::Config parse_identifier<FirstOrderOffsetIdentifier>(const YamlSection&,
                                                                                        const ident::Vector<3>&, bool);
template SecondOrderIdentifier::Config parse_identifier<SecondOrderIdentifier>(const YamlSection&,
                                                                              const ident::Vector<4>&, bool);
template SecondOrderOffsetIdentifier::Config parse_identifier<SecondOrderOffsetIdentifier>(
    const YamlSection&, const ident::Vector<5>&, bool);
template void describe_identifier<FirstOrderIdentifier>(std::ostream&, const FirstOrderIdentifier::Config&);
template void describe_identifier<FirstOrderOffsetIdentifier>(std::ostream&, const FirstOrderOffsetIdentifier::Config&);
template void describe_identifier<SecondOrderIdentifier>(std::ostream&, const SecondOrderIdentifier::Config&);
template void describe_identifier<SecondOrderOffsetIdentifier>(std::ostream&, const SecondOrderOffsetIdentifier::Config&);

}  // namespace cmracd::config
