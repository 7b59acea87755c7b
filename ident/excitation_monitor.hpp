#pragma once
// Excitation measure shared by every online identifier: the exponentially
// windowed mean and covariance of the regressor about that mean
//   m(t) = mu m(t-1) + (1 - mu) phi(t)
//   S(t) = mu S(t-1) + (1 - mu) phi(t) phi(t)^T,   C = S - m m^T,   mu = 1 - 1/window_steps,
// and a scale-free excitation ratio: the smallest eigenvalue of the
// correlation matrix D^-1/2 C D^-1/2 (D = diag C), which
// lies in [0, 1] whatever the units of the regressor's entries (torque in Nm
// next to a valve command in V would otherwise make any threshold on
// lambda_min(C) meaningless). Deviations from the window's mean are used so
// that an operating point (a 5 V valve command, 2500 Nm) is not mistaken for
// excitation. Trailing entries that are constant by construction (the offset
// regressor's 1) are left out: set constant_trailing_entries. Persistent excitation (seed App. C) means C
// stays uniformly positive definite; when the ratio falls, a controller can
// freeze adaptation (seed §2.2: parameter drift comes from signals that are
// not persistently exciting).
#include <cstdint>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "ident/linear_algebra.hpp"

namespace cmracd::ident {

struct ExcitationConfig {
  // false: the monitor does nothing at all (no window, no eigenvalue; ratio
  // stays 0). An identifier whose ratio nobody reads turns it off: the
  // evaluation is the most expensive thing an update can do (below), and a
  // tick that pays for it is the loop's worst tick.
  bool enabled = true;
  double window_steps = 200.0;  // effective window length of C, in updates (>= 1)
  // The eigenvalue is recomputed every eval_every updates; C itself is
  // updated every time. An evaluation at n = 4 (centring, correlation, one
  // symmetric eigen-solve) costs ~730 ns (bench/identifier_bench),
  // so every 50th update keeps its share of a tick under 20 ns on average;
  // a 200-step window changes little in 50 steps.
  int eval_every = 50;
  int constant_trailing_entries = 0;  // e.g. 1 for an ARX model with offset
  // An entry whose windowed variance falls below this fraction of its
  // windowed mean square counts as not varying (ratio 0). The correlation
  // matrix alone cannot see a variation that dies out, since the window's
  // shape persists while it decays: after the signals go flat, detection
  // takes about window_steps * ln(relative variance before / this floor)
  // updates (5 100 on the heater at 1e-12, ~1 000 at 1e-4).
  double min_relative_variance = 1e-12;
};

template <int N>
struct ExcitationState {
  Vector<N> mean = Vector<N>::Zero();
  Matrix<N> second_moment = Matrix<N>::Zero();
  Matrix<N> covariance = Matrix<N>::Zero();  // second_moment - mean mean^T, at the last evaluation
  double ratio = 0.0;  // smallest eigenvalue of the correlation matrix, in [0, 1]
  std::uint32_t since_eval = 0;
  bool started = false;  // the window starts at the first sample, not at zero
};

inline void validate(const ExcitationConfig& c) {
  if (!(c.window_steps >= 1.0))
    throw std::invalid_argument("excitation window_steps must be >= 1, got " + std::to_string(c.window_steps));
  if (c.eval_every < 1)
    throw std::invalid_argument("excitation eval_every must be >= 1, got " + std::to_string(c.eval_every));
  if (c.constant_trailing_entries < 0)
    throw std::invalid_argument("excitation constant_trailing_entries must be >= 0");
  if (!(c.min_relative_variance > 0.0 && c.min_relative_variance < 1.0))
    throw std::invalid_argument("excitation min_relative_variance must be in (0, 1)");
}

template <int N>
double smallest_eigenvalue(const Matrix<N>& m) {
  Eigen::SelfAdjointEigenSolver<Matrix<N>> es;
  if constexpr (N == 2 || N == 3) {
    es.computeDirect(m, Eigen::EigenvaluesOnly);
  } else {
    es.compute(m, Eigen::EigenvaluesOnly);
  }
  const double l = es.eigenvalues()(0);
  return l > 0.0 ? l : 0.0;
}

template <int N>
void update_excitation(ExcitationState<N>& s, const ExcitationConfig& c, const Vector<N>& phi) {
  if (!c.enabled) return;
  const double mu = 1.0 - 1.0 / c.window_steps;
  if (!s.started) {
    // Starting from zero would make a constant entry look as if it varied.
    s.mean = phi;
    s.second_moment = phi * phi.transpose();
    s.started = true;
  }
  s.mean = mu * s.mean + (1.0 - mu) * phi;
  s.second_moment = mu * s.second_moment + (1.0 - mu) * (phi * phi.transpose());
  if (++s.since_eval < static_cast<std::uint32_t>(c.eval_every)) return;
  s.since_eval = 0;
  s.covariance = s.second_moment - s.mean * s.mean.transpose();
  // Constant entries are decoupled with unit variance: they add an
  // eigenvalue 1 to the correlation matrix, never its minimum.
  for (int i = N - c.constant_trailing_entries; i < N; ++i) {
    s.covariance.row(i).setZero();
    s.covariance.col(i).setZero();
    s.covariance(i, i) = 1.0;
  }
  const Vector<N> d = s.covariance.diagonal();
  // An entry whose variance is rounding noise relative to its square has not
  // varied over the window: no excitation in that direction.
  const Vector<N> floor = c.min_relative_variance * s.second_moment.diagonal().cwiseMax(1e-300);
  if (!(d.array() > floor.array()).all()) {
    s.ratio = 0.0;
    return;
  }
  const Vector<N> inv_sqrt = d.cwiseSqrt().cwiseInverse();
  const Matrix<N> correlation = inv_sqrt.asDiagonal() * s.covariance * inv_sqrt.asDiagonal();
  s.ratio = smallest_eigenvalue(correlation);
}

}  // namespace cmracd::ident
