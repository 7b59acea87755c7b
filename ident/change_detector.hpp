#pragma once
// Detection of a plant change from an identifier's residuals: a score test
// (Basseville & Nikiforov, "Detection of Abrupt Changes", 1993, ch. 4; the
// local asymptotic approach), the fast tracking the seed leaves as future
// work (ch. 6) done by change detection with a covariance increase rather
// than by faster forgetting, which would give up noise rejection all the time.
//
// While the model is right, the score z(t) = w(t) eps(t) has mean zero
// (w = phi for least squares: the normal equations; w = v for IV: the
// instrument condition E[v eps] = 0, so coloured noise does not alarm RIV). A
// persistent model error gives it a mean, whatever the signs of u and y. The
// test compares a short EWMA g of z (memory `short_updates`) with the
// covariance R of z, a long EWMA of z z^T (memory `long_updates`):
//   T = g^T R^-1 g (2 - a) / a,  a = 1 / short_updates,
// which is ~ chi^2_N while the model is right (the EWMA's variance is
// a / (2 - a) times that of one sample). When T has stayed above `threshold`
// for `short_updates` updates in a row (a persistent mismatch: a nonlinear
// plant's linear model is briefly wrong after every large set-point step, and
// the estimator follows that by itself; measured on the water brake's
// staircase, a single crossing alarmed every ~33 s and raised the valve
// activity by 46 %; with the persistence rule 5 alarms in 2 h and +1 %), an
// alarm: P is multiplied by `inflation`, at most up to P0 (the estimator
// forgets the old plant at once, its estimate is kept: `inflate` below), g is cleared,
// and the test rests `long_updates` / 2 updates, as after the start (R then
// again describes the plant). threshold 40 on chi^2_3 is a
// false-alarm probability ~1e-8 per update.
//
// Prototype and measurements: scripts/research/score_test_change_detection.py
// (open loop: every gain step x0.5 ... x2 alarmed once, ~11 s after it, no
// false alarm in 7-14 h at 4 x the sensor noise); closed loop:
// docs/control.md, robustness table. Fixed-size, no allocation.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "ident/linear_algebra.hpp"

namespace cmracd::ident {

struct ChangeDetectorConfig {
  // Off unless asked: an identifier is what it says. The robust CMRAC profiles
  // turn it on by default (config/identifier_section.cpp).
  bool enabled = false;
  double short_updates = 20.0;   // memory of g, in identifier updates (detection delay ~ this)
  double long_updates = 2000.0;  // memory of R; also the rest after start and after an alarm (half of it)
  double threshold = 40.0;       // on T ~ chi^2_N
  double inflation = 1000.0;     // P *= inflation at an alarm (at most P0, see inflate())
};

inline void validate(const ChangeDetectorConfig& c) {
  const auto fail = [](const std::string& what) { throw std::invalid_argument("change detection: " + what); };
  if (!(c.short_updates >= 2.0 && std::isfinite(c.short_updates)))
    fail("short_updates must be >= 2, got " + std::to_string(c.short_updates));
  if (!(c.long_updates >= 4.0 * c.short_updates && std::isfinite(c.long_updates)))
    fail("long_updates must be >= 4 x short_updates (R must change slower than g), got " +
         std::to_string(c.long_updates));
  if (!(c.threshold > 0.0 && std::isfinite(c.threshold))) fail("threshold must be > 0, got " + std::to_string(c.threshold));
  if (!(c.inflation > 1.0 && std::isfinite(c.inflation))) fail("inflation must be > 1, got " + std::to_string(c.inflation));
}

template <int N>
struct ChangeDetectorState {
  Vector<N> g = Vector<N>::Zero();  // short EWMA of the score
  Matrix<N> r = Matrix<N>::Zero();  // long EWMA of score score^T (unnormalized)
  double r_weight = 0.0;            // its total weight, for the bias correction of the start
  std::uint64_t resting = 0;        // updates left before the test is armed
  double statistic = 0.0;           // T of the last update (0 while resting)
  std::uint64_t above = 0;          // consecutive updates with T > threshold
  std::uint64_t alarms = 0;
  std::uint64_t updates_since_alarm = 0;  // counts from the start before any alarm
};

template <int N>
class ChangeDetector {
 public:
  using Config = ChangeDetectorConfig;
  using State = ChangeDetectorState<N>;

  explicit ChangeDetector(const Config& c) : config_(c) {
    if (c.enabled) validate(c);
    a_short_ = 1.0 / c.short_updates;
    a_long_ = 1.0 / c.long_updates;
  }

  const Config& config() const { return config_; }

  State initial_state() const {
    State s;
    s.resting = rest();
    return s;
  }

  // The estimate after an alarm is fitted to the first few samples of the new
  // plant (P was just increased): not a model to match until the estimator has
  // seen `short_updates` of them, the detector's own memory. The laws skip
  // their certainty-equivalence step meanwhile (IndirectStep::skipped_untrusted).
  bool settling(const State& s) const {
    return s.alarms > 0 && static_cast<double>(s.updates_since_alarm) < config_.short_updates;
  }

  // One applied identifier update with its score weight w (phi or the
  // instrument v) and a-priori prediction error eps. True at an alarm: the
  // caller increases P.
  bool observe(State& s, const Vector<N>& w, double eps) const {
    if (!config_.enabled) return false;
    ++s.updates_since_alarm;
    const Vector<N> z = w * eps;
    if (!z.allFinite()) return false;
    s.g = (1.0 - a_short_) * s.g + a_short_ * z;
    s.r = (1.0 - a_long_) * s.r + a_long_ * (z * z.transpose());
    s.r_weight = (1.0 - a_long_) * s.r_weight + a_long_;
    if (s.resting > 0) {
      --s.resting;
      s.statistic = 0.0;
      return false;
    }
    Matrix<N> r = s.r / s.r_weight;
    r.diagonal().array() += 1e-9 * r.trace() + 1e-300;  // a regressor entry without variation (the offset's 1) stays solvable
    const Eigen::LLT<Matrix<N>> llt(r);
    if (llt.info() != Eigen::Success) return false;
    s.statistic = s.g.dot(llt.solve(s.g)) * (2.0 - a_short_) / a_short_;
    s.above = s.statistic > config_.threshold ? s.above + 1 : 0;
    if (static_cast<double>(s.above) < config_.short_updates) return false;
    ++s.alarms;
    s.above = 0;
    s.updates_since_alarm = 0;
    s.g.setZero();
    s.resting = rest();
    return true;
  }

 private:
  std::uint64_t rest() const { return static_cast<std::uint64_t>(config_.long_updates / 2.0); }

  Config config_;
  double a_short_ = 0.0;
  double a_long_ = 0.0;
};

// The covariance increase of an alarm: P multiplied by `inflation`, as if the
// data before the alarm weighed 1 / inflation of what they did, in every
// direction alike (the directions the data never excited stay as uncertain
// relative to the others); never past P0's trace, which the guard accepted at
// the start (then P0 itself). Multiplying P rather than adding a share of P0:
// on the heater, whose P0 is diffuse, P + 1e-3 P0 was a reset to a diffuse
// prior and the next estimates came from a few seconds of nearly constant
// data; a 1 -> 2 gain drift then tracked at 14 x the nominal RMS (7.8 x with
// no detection), with P x 1000 at 5.2 x (docs/control.md).
template <int N>
Matrix<N> inflate(const Matrix<N>& p, const Matrix<N>& p0, double inflation) {
  const Matrix<N> inflated = inflation * p;
  return inflated.trace() <= p0.trace() ? inflated : p0;
}

}  // namespace cmracd::ident
