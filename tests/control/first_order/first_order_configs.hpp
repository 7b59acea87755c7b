#pragma once
// The controller configurations the first-order tests share, and the metrics
// they report. Every number the controller gets here is "knowledge" a user
// would have (sign and rough bounds of b_p, ranges), never the true plant.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "control/first_order/cmrac.hpp"
#include "control/first_order/mrac.hpp"
#include "tests/control/support/first_order_plants.hpp"

namespace cmracd::test {

using control::AdaptationForm;
using control::IdentifierKind;

// Heater: ranges 20-50 degC (ambient to the 5 V steady state) and 0-5 V,
// reference model of time constant 20 s (y_m(t+1) = 0.987578 y_m + 0.012422 r),
// |b_p| known to lie in [0.01, 0.2] degC/V per tick (true 0.0498). Per-unit
// |b_p|max = 0.2 * 5 / 30 = 0.0333, so the stability condition is gamma < 60;
// gamma = 30 uses half of it. (A 0-100 degC range also works but leaves the
// regressor [Y, R, 1] so close to collinear that MRAC needs > 400 000 ticks.)
template <bool HasOffset = true>
control::FirstOrderLawConfig<HasOffset> heater_law(AdaptationForm form = AdaptationForm::robust) {
  control::FirstOrderLawConfig<HasOffset> c;
  c.form = form;
  c.reference_model = control::FirstOrderReferenceModel::from_time_constant(20.0, 0.25);
  c.plant = {1, 0.01, 0.2};
  c.gamma = form == AdaptationForm::robust ? 30.0 : 1e-4;  // seed: its Table B.6 / 4.17 value
  c.scaling.output = {20.0, 50.0};
  c.scaling.input = {0.0, 5.0};
  c.theta0 = control::FirstOrderParameters<HasOffset>::Zero();
  c.theta0(control::kGain) = 0.1;  // a cold start: 0.1 V per degC of reference
  c.bounds.lower(control::kTheta) = -5.0;
  c.bounds.upper(control::kTheta) = 5.0;
  c.bounds.lower(control::kGain) = 1e-3;
  c.bounds.upper(control::kGain) = 5.0;
  if constexpr (HasOffset) {
    c.bounds.lower(control::kOffset) = -50.0;
    c.bounds.upper(control::kOffset) = 50.0;
  }
  return c;
}

// Identifier of the heater CMRAC: initial guess pole 0.9, gain 0.1 degC/V per
// tick, no offset ([-a_p, b_p, c] = [0.9, 0.1, 0]), P0 = 1e6 I (engineering
// units). The seed's P0 = 1000 I (Table 4.17) is, in per-unit, a prior so
// tight on c (P_cc = 1000 / 30^2) that RLS needs ~5 000 ticks instead of ~400.
template <bool HasOffset = true>
typename control::CmracFirstOrder<HasOffset>::Config heater_cmrac(IdentifierKind kind,
                                                                  AdaptationForm form = AdaptationForm::robust) {
  typename control::CmracFirstOrder<HasOffset>::Config c;
  c.law = heater_law<HasOffset>(form);
  c.identifier.kind = kind;
  auto theta0 = control::FirstOrderParameters<HasOffset>::Zero().eval();
  theta0(0) = 0.9;
  theta0(1) = 0.1;
  c.identifier.rls.theta0 = theta0;
  c.identifier.riv.theta0 = theta0;
  c.identifier.sl.theta0 = theta0;
  c.identifier.rls.p0 = 1e6 * ident::Matrix<control::kFirstOrderParameters<HasOffset>>::Identity();
  c.identifier.riv.p0 = c.identifier.rls.p0;
  c.identifier.instruments.source = ident::InstrumentSource::external;  // y_m, r: noise-free
  c.gamma_indirect = 0.1;
  c.indirect_warmup_updates = 20;
  return c;
}

// Literature plant (Åström & Wittenmark ch. 5, sampled at 0.1 s), no
// offset, signals already of order 1: identity per-unit ranges. |b_p| in
// [0.01, 0.2] (true 0.0476): gamma < 10; gamma = 5.
inline control::FirstOrderLawConfig<false> literature_law() {
  control::FirstOrderLawConfig<false> c;
  c.reference_model = literature_reference_model();
  c.plant = {1, 0.01, 0.2};
  c.gamma = 5.0;
  c.theta0 = {0.0, 1.0};
  c.bounds.lower = {-50.0, 1e-3};
  c.bounds.upper = {50.0, 50.0};
  return c;
}

inline control::CmracFirstOrder<false>::Config literature_cmrac(IdentifierKind kind) {
  control::CmracFirstOrder<false>::Config c;
  c.law = literature_law();
  c.identifier.kind = kind;
  const ident::Vector<2> theta0{0.5, 0.1};
  c.identifier.rls.theta0 = theta0;
  c.identifier.riv.theta0 = theta0;
  c.identifier.sl.theta0 = theta0;
  c.identifier.instruments.source = ident::InstrumentSource::external;
  c.gamma_indirect = 0.1;
  c.indirect_warmup_updates = 20;
  return c;
}

// Largest relative error of any controller parameter: max_i |p_i - p*_i| / |p*_i|.
template <class V>
double relative_parameter_error(const V& p, const V& p_star) {
  return ((p - p_star).array().abs() / p_star.array().abs()).maxCoeff();
}

// First tick from which the error stays <= tol to the end; n if never.
inline std::uint64_t settle_step(const std::vector<double>& err, double tol) {
  std::uint64_t last_bad = 0;
  bool any_bad = false;
  for (std::uint64_t t = 0; t < err.size(); ++t)
    if (!(err[t] <= tol)) {
      last_bad = t;
      any_bad = true;
    }
  return any_bad ? last_bad + 1 : 0;
}

inline double rms(const std::vector<double>& x, std::size_t from, std::size_t to) {
  double acc = 0.0;
  for (std::size_t i = from; i < to; ++i) acc += x[i] * x[i];
  return std::sqrt(acc / static_cast<double>(to - from));
}

}  // namespace cmracd::test
