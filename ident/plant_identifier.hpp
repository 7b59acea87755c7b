#pragma once
// The identifier inside a CMRAC (seed §2.1.2: "any system identification
// algorithm appropriate for the plant"): one of RLS, RIV or SL on an ARX
// model of orders (NA, NB, nk), optionally with an offset parameter, behind
// one interface so the control law does not care which. Holds its regressor
// history and (for RIV) its instruments in State; no allocation.
//
// Per tick, with y(t) measured:   update(state, y)  -> prediction error
// once u(t) is known (next tick): push(state, y, u, zy, zw)
// zy, zw are the external instrument signals (RIV with source external), e.g.
// the reference-model output and the reference.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "ident/admissible_set.hpp"
#include "ident/arx_regressor.hpp"
#include "ident/change_detector.hpp"
#include "ident/instrument_builder.hpp"
#include "ident/riv.hpp"
#include "ident/rls.hpp"
#include "ident/sl.hpp"

namespace cmracd::control {

enum class IdentifierKind { rls, riv, sl };

inline IdentifierKind identifier_kind_from_string(const std::string& s) {
  if (s == "rls") return IdentifierKind::rls;
  if (s == "riv") return IdentifierKind::riv;
  if (s == "sl") return IdentifierKind::sl;
  throw std::invalid_argument("identifier must be one of rls, riv, sl; got '" + s + "'");
}

inline const char* to_string(IdentifierKind k) {
  switch (k) {
    case IdentifierKind::rls: return "rls";
    case IdentifierKind::riv: return "riv";
    case IdentifierKind::sl: return "sl";
  }
  return "?";
}

template <int NA, int NB, bool HasOffset = false>
class PlantIdentifier {
 public:
  using Regressor = ident::ArxRegressor<NA, NB, HasOffset>;
  static constexpr int kParameters = Regressor::kParameters;
  using Vector = ident::Vector<kParameters>;
  using Instruments = ident::InstrumentBuilder<NA, NB, HasOffset>;

  struct Config {
    IdentifierKind kind = IdentifierKind::rls;
    int nk = 1;
    ident::RlsConfig<kParameters> rls{};
    ident::RivConfig<kParameters> riv{};
    ident::InstrumentConfig instruments{};
    ident::SlConfig<kParameters> sl{};
    // Below this excitation ratio (ident/excitation_monitor.hpp) the
    // identifier reports lost excitation; 0 never does.
    double min_excitation_ratio = 0.0;
    // Plant-change detection with a covariance increase (ident/change_detector.hpp);
    // RLS and RIV (SL keeps no covariance to increase).
    ident::ChangeDetectorConfig change{};
  };

  struct State {
    typename Regressor::History history{};
    ident::RlsState<kParameters> rls{};
    ident::RivState<kParameters> riv{};
    ident::SlState<kParameters> sl{};
    typename Instruments::State instruments{};
    ident::ChangeDetectorState<kParameters> change{};
  };

  explicit PlantIdentifier(const Config& c)
      : config_(with_excitation_settings(c)),
        regressor_(c.nk),
        rls_(config_.rls),
        riv_(config_.riv),
        sl_(config_.sl),
        instruments_(c.instruments, c.nk),
        change_(with_change_settings(c)) {
    if (!(c.min_excitation_ratio >= 0.0 && c.min_excitation_ratio < 1.0))
      throw std::invalid_argument("identifier min_excitation_ratio must be in [0, 1)");
  }

  const Config& config() const { return config_; }
  IdentifierKind kind() const { return config_.kind; }

  // A state whose history is in equilibrium at (y0, u0) (bumpless start).
  State initial_state(double y0 = 0.0, double u0 = 0.0) const {
    State s;
    s.history = regressor_.steady_history(y0, u0);
    s.rls = rls_.initial_state();
    s.riv = riv_.initial_state();
    s.sl = sl_.initial_state();
    s.instruments = instruments_.initial_state();
    s.change = change_.initial_state();
    return s;
  }

  Vector phi(const State& s) const { return regressor_.phi(s.history); }

  ident::UpdateResult update(State& s, double y) const {
    return update_regression(s, regressor_.phi(s.history), instruments_.instrument(s.instruments), y);
  }

  // An update whose regressor, instrument and output the caller supplies instead
  // of the history: e.g. block averages of phi(t), v(t), y(t) for a multi-rate
  // identifier (y = phi^T theta is linear, so it holds for averages as well).
  // v is read by RIV only. update(s, y) == update_regression(s, phi(s), instrument(s), y).
  ident::UpdateResult update_regression(State& s, const Vector& phi, const Vector& v, double y) const {
    ident::UpdateResult r{};
    switch (config_.kind) {
      case IdentifierKind::rls: r = rls_.update(s.rls, phi, y); break;
      case IdentifierKind::riv: r = riv_.update(s.riv, phi, v, y); break;
      case IdentifierKind::sl: return sl_.update(s.sl, phi, y);
    }
    if (r.status == ident::UpdateStatus::applied &&
        change_.observe(s.change, config_.kind == IdentifierKind::riv ? v : phi, r.prediction_error))
      increase_covariance(s);
    return r;
  }

  // The change detector's state: alarms, updates since the last one, T.
  const ident::ChangeDetectorState<kParameters>& change(const State& s) const { return s.change; }
  // False while the estimate re-forms after a detected change (ChangeDetector::settling).
  bool trusted(const State& s) const { return !change_.settling(s.change); }

  // The RIV instrument vector v(t); meaningful for RIV only (RLS and SL keep no instrument history).
  Vector instrument(const State& s) const { return instruments_.instrument(s.instruments); }

  void push(State& s, double y, double u, double zy = 0.0, double zw = 0.0) const {
    regressor_.push(s.history, y, u);
    if (config_.kind == IdentifierKind::riv) instruments_.push(s.instruments, y, u, s.riv.theta, zy, zw);
  }

  // Projects the estimate onto an admissible set (ident/admissible_set.hpp)
  // in the metric of the estimator's P^-1: RLS its P, RIV the symmetric part
  // of its P (the set does that), SL the Euclidean metric (it keeps no P).
  // P is left as it is (Goodwin & Sin 1984 §3.7: the projection cannot
  // increase the distance (x - theta*)^T P^-1 (x - theta*) to an admissible
  // truth, so the estimator's convergence argument survives it).
  ident::ProjectionResult project(State& s, const ident::AdmissibleSet<kParameters>& set) const {
    switch (config_.kind) {
      case IdentifierKind::rls: return set.project(s.rls.theta, s.rls.p);
      case IdentifierKind::riv: return set.project(s.riv.theta, s.riv.p);
      case IdentifierKind::sl: break;
    }
    return set.project(s.sl.theta, ident::Matrix<kParameters>::Identity());
  }

  const Vector& theta(const State& s) const {
    switch (config_.kind) {
      case IdentifierKind::rls: return s.rls.theta;
      case IdentifierKind::riv: return s.riv.theta;
      case IdentifierKind::sl: break;
    }
    return s.sl.theta;
  }
  // Write access, for projection of the estimates and the seed's coupling
  // of the closed-loop errors into the identifier (eq. 2.22-2.23, 2.36-2.39).
  Vector& theta(State& s) const { return const_cast<Vector&>(theta(static_cast<const State&>(s))); }

  double predict(const State& s) const { return regressor_.phi(s.history).dot(theta(s)); }

  // 0 when the monitor is off (min_excitation_ratio 0, see with_excitation_settings).
  double excitation_ratio(const State& s) const {
    switch (config_.kind) {
      case IdentifierKind::rls: return s.rls.excitation.ratio;
      case IdentifierKind::riv: return s.riv.excitation.ratio;
      case IdentifierKind::sl: break;
    }
    return s.sl.excitation.ratio;
  }

  bool excitation_lost(const State& s) const {
    return config_.min_excitation_ratio > 0.0 && excitation_ratio(s) < config_.min_excitation_ratio;
  }

  const ident::IdentifierCounters& counters(const State& s) const {
    switch (config_.kind) {
      case IdentifierKind::rls: return s.rls.counters;
      case IdentifierKind::riv: return s.riv.counters;
      case IdentifierKind::sl: break;
    }
    return s.sl.counters;
  }

 private:
  // The excitation monitor as this identifier needs it: the offset
  // regressor's constant 1 is not excitation; and the ratio is read only by
  // excitation_lost(), so with min_excitation_ratio 0 the monitor is off and
  // no update pays for its eigen-solve (~0.7 us at n = 4, every 50th update:
  // the loop's worst tick otherwise).
  static Config with_excitation_settings(Config c) {
    const bool needed = c.min_excitation_ratio > 0.0;
    c.rls.excitation.enabled = c.riv.excitation.enabled = c.sl.excitation.enabled = needed;
    if constexpr (HasOffset) {
      c.rls.excitation.constant_trailing_entries = 1;
      c.riv.excitation.constant_trailing_entries = 1;
      c.sl.excitation.constant_trailing_entries = 1;
    }
    return c;
  }

  // SL has no covariance: its detector stays off.
  static ident::ChangeDetectorConfig with_change_settings(const Config& c) {
    ident::ChangeDetectorConfig d = c.change;
    if (c.kind == IdentifierKind::sl) d.enabled = false;
    return d;
  }

  void increase_covariance(State& s) const {
    if (config_.kind == IdentifierKind::rls) s.rls.p = ident::inflate(s.rls.p, config_.rls.p0, config_.change.inflation);
    if (config_.kind == IdentifierKind::riv) s.riv.p = ident::inflate(s.riv.p, config_.riv.p0, config_.change.inflation);
  }

  Config config_;
  Regressor regressor_;
  ident::Rls<kParameters> rls_;
  ident::Riv<kParameters> riv_;
  ident::Sl<kParameters> sl_;
  Instruments instruments_;
  ident::ChangeDetector<kParameters> change_;
};

}  // namespace cmracd::control
