// `controller.identifier:` for every CMRAC (keys: docs/configuration_controller.md).
#include "config/identifier_section.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Cholesky>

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
    os << "    p0: {diagonal: ";
    os << yaml_list(p0.diagonal());
  } else {
    os << "    p0: {matrix: ";
    const Eigen::Matrix<double, 1, N * N> flat = Eigen::Map<const Eigen::Matrix<double, 1, N * N>>(
        ident::Matrix<N>(p0.transpose()).data());  // column-major storage of the transpose = row-major
    os << yaml_list(flat.transpose());
  }
  os << "}\n";
}

// forgetting, lambda, theta0 and p0: the keys RLS and RIV share.
template <class EstimatorConfig>
void describe_estimator(std::ostream& os, const EstimatorConfig& c) {
  os << "    forgetting: " << ident::to_string(c.forgetting) << "\n";
  if (c.forgetting != ident::Forgetting::none) os << "    lambda: " << c.lambda << "\n";
  os << "    theta0: ";
  os << yaml_list(c.theta0);
  os << "\n";
  describe_p0(os, c.p0);
}

// `change_detection:` (ident/change_detector.hpp): on by default in the
// robust forms, off in the seed forms (the thesis's laws as written). The
// cross-field rule (long_updates >= 4 short_updates) is the detector's own.
ident::ChangeDetectorConfig parse_change_detection(const YamlSection& identifier, bool enabled_by_default) {
  ident::ChangeDetectorConfig c;
  c.enabled = enabled_by_default;
  const auto d = identifier.section_if("change_detection");
  if (!d) return c;
  c.enabled = d->boolean_or("enabled", c.enabled);
  c.short_updates = d->number_or("short_updates", c.short_updates, Range::closed(2.0, 1e9));
  c.long_updates = d->number_or("long_updates", c.long_updates, Range::closed(8.0, 1e12));
  c.threshold = d->number_or("threshold", c.threshold, Range::positive());
  c.inflation = d->number_or("inflation", c.inflation, Range::open(1.0, 1e12));
  d->finish();
  return c;
}

}  // namespace

template <class Identifier>
typename Identifier::Config parse_identifier(const YamlSection& controller,
                                             const ident::Vector<Identifier::kParameters>& default_theta0,
                                             bool change_detection_by_default) {
  constexpr int n = Identifier::kParameters;
  typename Identifier::Config id;
  const YamlSection s = controller.section("identifier");
  id.kind = control::identifier_kind_from_string(s.choice_or("kind", "rls", {"rls", "riv", "sl"}));
  const ident::Vector<n> theta0 = s.has("theta0") ? vector_of<n>(s, "theta0") : default_theta0;
  id.min_excitation_ratio = s.number_or("min_excitation_ratio", 0.0, kUnitHalfOpen);
  id.change = parse_change_detection(s, change_detection_by_default && id.kind != control::IdentifierKind::sl);
  switch (id.kind) {
    case control::IdentifierKind::rls:
      id.rls.forgetting = ident::forgetting_from_string(
          s.choice_or("forgetting", "directional", {"none", "exponential", "directional"}));
      if (id.rls.forgetting != ident::Forgetting::none)
        id.rls.lambda = s.number_or("lambda", id.rls.lambda, Range::open_closed(0.0, 1.0));
      id.rls.theta0 = theta0;
      if (s.has("p0")) id.rls.p0 = parse_p0<Identifier>(s, theta0);
      break;
    case control::IdentifierKind::riv: {
      id.riv.forgetting = ident::forgetting_from_string(s.choice_or("forgetting", "exponential", {"none", "exponential"}));
      if (id.riv.forgetting != ident::Forgetting::none)
        id.riv.lambda = s.number_or("lambda", id.riv.lambda, Range::open_closed(0.0, 1.0));
      id.riv.theta0 = theta0;
      if (s.has("p0")) id.riv.p0 = parse_p0<Identifier>(s, theta0);
      id.riv.bootstrap_ls_updates =
          static_cast<std::uint64_t>(s.integer_or("bootstrap_ls_updates", 0, 0, 1000000000L));
      const std::string src = s.choice_or("instruments", "external", {"external", "auxiliary_estimates"});
      id.instruments.source =
          src == "external" ? ident::InstrumentSource::external : ident::InstrumentSource::auxiliary_estimates;
      break;
    }
    case control::IdentifierKind::sl:
      id.sl.theta0 = theta0;
      if (const auto sl = s.section_if("sl")) {
        id.sl.alpha = sl->number_or("alpha", id.sl.alpha, kZeroToTwo);
        id.sl.beta = sl->number_or("beta", id.sl.beta, Range::positive());
        sl->finish();
      }
      break;
  }
  s.finish();
  return id;
}

template <class Identifier>
void describe_identifier(std::ostream& os, const typename Identifier::Config& id) {
  os << "  identifier:\n    kind: " << control::to_string(id.kind)
     << "\n    min_excitation_ratio: " << id.min_excitation_ratio << "\n";
  if (id.kind != control::IdentifierKind::sl)
    os << "    change_detection: {enabled: " << (id.change.enabled ? "true" : "false")
       << ", short_updates: " << id.change.short_updates << ", long_updates: " << id.change.long_updates
       << ", threshold: " << id.change.threshold << ", inflation: " << id.change.inflation << "}\n";
  switch (id.kind) {
    case control::IdentifierKind::rls: describe_estimator(os, id.rls); break;
    case control::IdentifierKind::riv:
      describe_estimator(os, id.riv);
      os << "    bootstrap_ls_updates: " << id.riv.bootstrap_ls_updates << "\n    instruments: "
         << (id.instruments.source == ident::InstrumentSource::external ? "external" : "auxiliary_estimates") << "\n";
      break;
    case control::IdentifierKind::sl:
      os << "    theta0: ";
      os << yaml_list(id.sl.theta0);
      os << "\n    sl: {alpha: " << id.sl.alpha << ", beta: " << id.sl.beta << "}\n";
      break;
  }
}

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
