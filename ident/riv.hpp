#pragma once
// Recursive instrumental variables, seed eq. (2.72)-(2.74), optionally with
// exponential forgetting:
//   eps(t)   = y(t) - phi^T theta(t-1)                                  (2.73)
//   K        = P v / (lambda + phi^T P v)
//   P(t)     = (P - K phi^T P) / lambda                                 (2.74), lambda = 1
//   theta(t) = theta(t-1) + K eps          (= P(t) v eps, as in (2.72))
// P approximates (sum v phi^T)^-1 and is not symmetric, so the guard checks
// finiteness, |trace| and the denominator instead of positive definiteness.
// Directional forgetting is defined for the symmetric RLS covariance only and
// is refused here at configure time. The instrument vector v comes from an
// InstrumentBuilder (instrument_builder.hpp).
#include <cmath>
#include <cstdint>
#include <limits>

#include "ident/covariance_guard.hpp"
#include "ident/excitation_monitor.hpp"
#include "ident/forgetting.hpp"
#include "ident/update_result.hpp"

namespace cmracd::ident {

// lambda + phi^T P v below this means v has (nearly) lost correlation with
// phi or P has gone bad: the update would blow up and is skipped.
inline constexpr double kMinRivDenominator = 1e-3;

template <int N>
struct RivConfig {
  Forgetting forgetting = Forgetting::exponential;  // none or exponential
  double lambda = 0.99;
  Vector<N> theta0 = Vector<N>::Zero();
  Matrix<N> p0 = 1000.0 * Matrix<N>::Identity();
  // The first `bootstrap_ls_updates` applied updates use v = phi, i.e. they
  // are recursive least squares: they turn a large, uninformative P0 into a
  // symmetric positive-definite estimate of (sum phi phi^T)^-1 before the
  // instruments take over (starting IV from LS is Soederstroem & Stoica's
  // advice, "System Identification", ch. 8). Without it, one instrumental
  // update from P0 = p I leaves P ~ p (I - v phi^T / phi^T v), a scaled
  // oblique projector, and lambda + phi^T P v of the next, nearly parallel
  // regressor is ~ p * (noise): it sits near zero or below and the guard
  // skips every later update (measured: the heater's CMRAC-RIV froze after
  // its first update). 0 = plain RIV from the start, as seed eq. 2.72-2.74.
  std::uint64_t bootstrap_ls_updates = 0;
  CovarianceGuardConfig guard{};
  ExcitationConfig excitation{};
};

template <int N>
struct RivState {
  Vector<N> theta;
  Matrix<N> p;
  ExcitationState<N> excitation;
  IdentifierCounters counters;
  double last_prediction_error = 0.0;
};

template <int N>
class Riv {
 public:
  static constexpr int kParameters = N;
  using Config = RivConfig<N>;
  using State = RivState<N>;

  explicit Riv(const Config& config) : config_(config) {
    if (config.forgetting == Forgetting::directional)
      throw std::invalid_argument("RIV: directional forgetting needs a symmetric covariance; use none or exponential");
    if (config.forgetting == Forgetting::exponential) validate_lambda(config.lambda, "RIV");
    validate(config.guard);
    validate(config.excitation);
    if (!config.theta0.allFinite()) throw std::invalid_argument("RIV: theta0 must be finite");
    validate_initial_covariance<N>(config.p0, config.guard, "RIV");
  }

  const Config& config() const { return config_; }

  State initial_state() const {
    State s;
    s.theta = config_.theta0;
    s.p = config_.p0;
    return s;
  }

  static double predict(const State& s, const Vector<N>& phi) { return phi.dot(s.theta); }

  UpdateResult update(State& s, const Vector<N>& phi, const Vector<N>& v, double y) const {
    UpdateResult r{std::numeric_limits<double>::quiet_NaN(), UpdateStatus::rejected_input};
    if (!phi.allFinite() || !v.allFinite() || !std::isfinite(y)) {
      count(s.counters, r.status);
      return r;
    }
    r.prediction_error = y - phi.dot(s.theta);  // (2.73)
    s.last_prediction_error = r.prediction_error;
    update_excitation(s.excitation, config_.excitation, phi);

    const double lambda = config_.forgetting == Forgetting::exponential ? config_.lambda : 1.0;
    const bool bootstrapping = s.counters.applied < config_.bootstrap_ls_updates;
    const Vector<N> p_v = s.p * (bootstrapping ? phi : v);
    const Eigen::Matrix<double, 1, N> phi_p = phi.transpose() * s.p;
    const double denominator = lambda + phi.dot(p_v);
    bool ok = denominator > kMinRivDenominator;
    const Vector<N> gain = p_v / denominator;
    const Matrix<N> p_next = (s.p - gain * phi_p) / lambda;  // (2.74)
    const Vector<N> theta_next = s.theta + gain * r.prediction_error;  // (2.72)
    ok = ok && p_next.allFinite() && theta_next.allFinite() && std::fabs(p_next.trace()) <= config_.guard.trace_max;
    r.status = ok ? UpdateStatus::applied : UpdateStatus::skipped_by_guard;
    count(s.counters, r.status);
    if (!ok) return r;
    s.theta = theta_next;
    s.p = p_next;
    if (config_.guard.reset_trace_below > 0.0 && std::fabs(s.p.trace()) < config_.guard.reset_trace_below)
      reset_covariance(s);
    return r;
  }

  void reset_covariance(State& s) const {
    s.p = config_.p0;
    ++s.counters.covariance_resets;
  }

 private:
  Config config_;
};

}  // namespace cmracd::ident
