#pragma once
// Re-entry after a gap (a fault, a hold, skipped ticks): what the supervisor
// asks of a law when it hands the actuator back (docs/supervisor.md,
// "Re-entry"). The adapted part of the state — controller parameters,
// identifier estimates and covariance, counters — is kept; the signal part
// — reference model, filters, regressor histories, adaptation blocks — is
// re-seated in equilibrium at the present operating point (y0, u0, r0), as
// initial_state() does at the start. No adaptation update can then span the
// gap: every block starts empty, and the caller keeps adaptation frozen for
// refill_ticks() ticks so that the regressors hold fresh samples only.
#include <cstdint>

#include "control/first_order/cmrac.hpp"
#include "control/second_order/cmrac.hpp"
#include "control/first_order/mrac.hpp"
#include "control/second_order/mrac.hpp"
#include "control/common/pi_controller.hpp"

namespace cmracd::control {

namespace detail {
// The identifier's learned part; its regressor and instrument histories are new.
template <class IdentifierState>
void keep_estimates(IdentifierState& fresh, const IdentifierState& old) {
  fresh.rls = old.rls;
  fresh.riv = old.riv;
  fresh.sl = old.sl;
  fresh.instruments.theta_aux = old.instruments.theta_aux;
  fresh.instruments.have_auxiliary_model = old.instruments.have_auxiliary_model;
  fresh.instruments.unstable_refreshes = old.instruments.unstable_refreshes;
}
}  // namespace detail

inline PiState resume_state(const PiController& law, const PiState&, double y0, double u0, double r0) {
  return law.initial_state(y0, u0, r0);  // the integral takes the applied command: bumpless
}

template <bool O>
typename MracFirstOrder<O>::State resume_state(const MracFirstOrder<O>& law, const typename MracFirstOrder<O>::State& old,
                                               double y0, double u0, double r0) {
  auto s = law.initial_state(y0, u0, r0);
  s.law.theta = old.law.theta;
  s.telemetry.theta = old.telemetry.theta;
  s.telemetry.n_theta = old.telemetry.n_theta;
  return s;
}

template <bool O>
typename CmracFirstOrder<O>::State resume_state(const CmracFirstOrder<O>& law,
                                                const typename CmracFirstOrder<O>::State& old, double y0, double u0,
                                                double r0) {
  auto s = law.initial_state(y0, u0, r0);
  s.law.theta = old.law.theta;
  detail::keep_estimates(s.identifier, old.identifier);
  s.identifier_updates = old.identifier_updates;
  s.telemetry.theta = old.telemetry.theta;
  s.telemetry.estimates = old.telemetry.estimates;
  return s;
}

template <bool O>
typename MracSecondOrder<O>::State resume_state(const MracSecondOrder<O>& law,
                                                const typename MracSecondOrder<O>::State& old, double y0, double u0,
                                                double r0) {
  auto s = law.initial_state(y0, u0, r0);
  s.theta = old.theta;
  s.rho = old.rho;
  s.ticks = old.ticks;
  s.updates = old.updates;
  s.telemetry.theta = old.telemetry.theta;
  return s;
}

template <bool O>
typename CmracSecondOrder<O>::State resume_state(const CmracSecondOrder<O>& law,
                                                 const typename CmracSecondOrder<O>::State& old, double y0, double u0,
                                                 double r0) {
  auto s = law.initial_state(y0, u0, r0);
  s.theta = old.theta;
  detail::keep_estimates(s.identifier, old.identifier);
  s.rho = old.rho;
  s.e_cl = old.e_cl;
  s.ticks = old.ticks;
  s.updates = old.updates;
  s.telemetry.theta = old.telemetry.theta;
  s.telemetry.estimates = old.telemetry.estimates;
  return s;
}

// Ticks of fresh samples a law needs after re-entry before it may adapt: two
// of its adaptation blocks (the error model and the identifier's block
// averages) plus its regressor depth (at most 4 for ARX(2, 2) with nk = 1).
inline std::int64_t refill_ticks(const PiController&) { return 0; }
template <bool O>
std::int64_t refill_ticks(const MracFirstOrder<O>& law) {
  return 2 * static_cast<std::int64_t>(law.config().adaptation_period_ticks) + 4;
}
template <bool O>
std::int64_t refill_ticks(const CmracFirstOrder<O>& law) {
  return 2 * static_cast<std::int64_t>(law.config().law.adaptation_period_ticks) + 4;
}
template <bool O>
std::int64_t refill_ticks(const MracSecondOrder<O>& law) {
  return 2 * static_cast<std::int64_t>(law.config().robust.adaptation_period_ticks) + 4;
}
template <bool O>
std::int64_t refill_ticks(const CmracSecondOrder<O>& law) {
  return 2 * static_cast<std::int64_t>(law.config().robust.adaptation_period_ticks) + 4;
}

}  // namespace cmracd::control
