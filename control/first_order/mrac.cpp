#include "control/first_order/mrac.hpp"

namespace cmracd::control {

template <bool HasOffset>
typename MracFirstOrder<HasOffset>::State MracFirstOrder<HasOffset>::initial_state(double y0, double, double) const {
  State s;
  s.law = law_.initial_state(y0, law_.config().theta0);
  s.telemetry.ym = y0;
  fill_parameters<HasOffset>(s.telemetry, law_.config().theta0);
  return s;
}

template <bool HasOffset>
double MracFirstOrder<HasOffset>::step(State& s, const ControlInput& in) const {
  ControlTelemetry& t = s.telemetry;
  if (!law_.finite(in)) return law_.reject_tick(s.law, t);
  t.flags = 0;
  // The operator's freeze holds both forms; the robust law handles a limited
  // actuator itself (config.saturation).
  const bool frozen = !in.adaptation_enabled;
  if (frozen) t.flags |= kFrozenExternal;
  const double e_c = law_.begin(s.law, in);
  t.adaptation_error = law_.adapt(s.law, in, e_c, frozen, Params::Zero(), t.flags);
  const double u = law_.finish(s.law, in);
  t.u = u;
  t.ym = s.law.ym.y;
  t.e_c = e_c;
  t.e_i = 0.0;
  fill_parameters<HasOffset>(t, law_.to_engineering(s.law.theta));
  t.n_estimates = 0;
  t.n_closed_loop_errors = 0;
  return u;
}

template <bool HasOffset>
TelemetryColumns MracFirstOrder<HasOffset>::telemetry_columns() {
  if constexpr (HasOffset) return {{"theta", "k", "d"}, {}, {}};
  else return {{"theta", "k"}, {}, {}};
}

template class MracFirstOrder<false>;
template class MracFirstOrder<true>;

}  // namespace cmracd::control
