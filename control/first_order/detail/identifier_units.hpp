#pragma once
// The first-order identifier's configuration in the robust law's per-unit
// coordinates (detail/units.hpp): the same estimator, so that a profile's
// engineering theta0 / P0 mean what they say whatever the scaling.
//
// RLS and RIV are equivariant under the affine map theta' = J theta + j0 when
// P0' = S_y^2 J P0 J^T and every regressor slot, instruments included, is
// scaled as the signal it stands for (y-slots as outputs, u-slots as inputs);
// tests/control/first_order/identifier_units_test.cpp checks the estimates
// agree at every step. (CMRAC-1 feeds RIV's external instrument r in u's slot
// scaled as an output: the engineering twin then sees r' = m_u + (S_u/S_y)
// (r - m_y), first_order/cmrac.cpp says why.)
// The covariance guard's limits are on trace(P), which the map scales: they are
// scaled by trace(P0') / trace(P0), so a P0 the guard accepts in engineering is
// accepted in per unit. SL (normalized gradient, seed eq. 2.64) is not
// equivariant under a non-orthogonal map; its theta0 is mapped, its gains are
// per-unit gains.
#include "control/first_order/detail/units.hpp"
#include "ident/plant_identifier.hpp"

namespace cmracd::control {

template <bool HasOffset>
typename PlantIdentifier<1, 1, HasOffset>::Config identifier_config_to_law(
    const typename PlantIdentifier<1, 1, HasOffset>::Config& engineering, const FirstOrderUnits<HasOffset>& units) {
  using Jacobian = typename FirstOrderUnits<HasOffset>::Jacobian;
  auto c = engineering;
  const auto map_p0 = [&units](const Jacobian& p0, ident::CovarianceGuardConfig& guard) {
    Jacobian p = units.estimator_p_to_law(p0);
    p = Jacobian(0.5 * (p + p.transpose()));  // exact symmetry after rounding
    const double ratio = p.trace() / p0.trace();
    if (std::isfinite(ratio) && ratio > 0.0) {
      guard.trace_max *= ratio;
      guard.reset_trace_below *= ratio;
    }
    return p;
  };
  c.rls.theta0 = units.arx_to_law(c.rls.theta0);
  c.rls.p0 = map_p0(c.rls.p0, c.rls.guard);
  c.riv.theta0 = units.arx_to_law(c.riv.theta0);
  c.riv.p0 = map_p0(c.riv.p0, c.riv.guard);
  c.sl.theta0 = units.arx_to_law(c.sl.theta0);
  return c;
}

}  // namespace cmracd::control
