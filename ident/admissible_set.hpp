#pragma once
// A convex admissible set for a parameter estimate, as a small fixed-size
// set of linear inequalities G x <= h, and the projection of an estimate onto
// it in the metric of the estimator's P^-1:
//
//   x* = argmin (x - theta)^T P^-1 (x - theta)   s.t.  G x <= h.
//
// Why this metric, and why P is left as it is (Goodwin & Sin, "Adaptive
// Filtering, Prediction and Control", 1984, §3.7 and §3.3; Ljung &
// Söderström, "Theory and Practice of Recursive Identification", 1983, §6.6):
// the convergence proof of RLS (seed eq. 2.63-2.65) rests on the Lyapunov
// function V = (theta - theta0)^T P^-1 (theta - theta0). If the true theta0
// lies in the convex set C, the P^-1-orthogonal projection onto C is
// non-expansive in exactly that norm, so it cannot increase V: every property
// proved for the unprojected estimator (bounded estimates, convergence of the
// normalized prediction error) holds for the projected one. P carries the
// information content of the data and is not touched: the projection moves
// the estimate, not what the data said about it. In another metric (e.g. the
// Euclidean one under a correlated P) the projection can increase V.
//
// Method: least-distance programming solved by non-negative least squares
// (Lawson & Hanson, "Solving Least Squares Problems", 1974, ch. 23, with
// their NNLS algorithm of §23.3), a finite active-set method, exact up to
// rounding. With P = L L^T (Cholesky) and z = L^-1 (x - theta) the problem is
//   min |z|^2  s.t.  E z >= f,   E = -G L,  f = G theta - h;
// NNLS finds u >= 0 minimizing |M u - e|, M = [E^T; f^T], e = (0, ..., 0, 1),
// and with r = M u - e: z = -r_(1..N) / r_(N+1), x = theta + L z. The
// constraints with u_i > 0 are the active ones. Each inner step solves a
// least-squares problem of at most N+1 rows and MaxConstraints columns; an
// iteration cap (3 per constraint) bounds the work per tick. (Hildreth's
// dual coordinate ascent, tried first, stalled far from the minimizer under
// the correlated, ill-conditioned P of a converged ARX estimator: the test
// with cond(P) = 1e6 found it 2.2 off after 200 sweeps.) No allocation:
// fixed-size and fixed-max-size Eigen throughout.
//
// If P is not usable as a metric (not finite, or its symmetric part not
// positive definite) the Euclidean metric (P = I) is used and reported.
// For RIV, whose P is not symmetric, callers pass it as it is: the symmetric
// part is taken here, as the excitation monitor does.
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "ident/linear_algebra.hpp"

namespace cmracd::ident {

// Default capacity: 3 rows for the stability triangle, 3 for a known real
// pole region, 2 for the gain's range (ident/arx_admissible_set.hpp).
inline constexpr int kDefaultMaxConstraints = 8;

struct ProjectionResult {
  bool projected = false;           // theta was outside and was moved
  bool exact = true;                // solved within the cap and feasible (else x is left as it was)
  bool euclidean_fallback = false;  // P was not usable: the Euclidean metric was used
  int iterations = 0;               // NNLS outer iterations taken
  std::uint32_t active = 0;         // bit i: constraint i is active at the result
};

template <int N, int MaxConstraints = kDefaultMaxConstraints>
class AdmissibleSet {
  static_assert(MaxConstraints >= 1 && MaxConstraints <= 32, "the active set is a 32-bit mask");

 public:
  using Row = Eigen::Matrix<double, 1, N>;
  using Point = Vector<N>;
  static constexpr int kMaxConstraints = MaxConstraints;
  // Outer-iteration cap of NNLS: the work per tick is bounded by this.
  static constexpr int kMaxIterations = 3 * MaxConstraints;

  AdmissibleSet() = default;

  // Adds the constraint g x <= h. Configure time only.
  void add(const Row& g, double h) {
    if (count_ >= MaxConstraints)
      throw std::invalid_argument("admissible set: more than " + std::to_string(MaxConstraints) + " constraints");
    if (!g.allFinite() || !std::isfinite(h))
      throw std::invalid_argument("admissible set: a constraint must be finite");
    if (!(g.norm() > 0.0)) throw std::invalid_argument("admissible set: a constraint row must not be zero");
    // Rows are normalized so that one tolerance fits all constraints.
    const double n = g.norm();
    g_.row(count_) = g / n;
    h_(count_) = h / n;
    ++count_;
  }

  int size() const { return count_; }
  bool empty() const { return count_ == 0; }
  Row row(int i) const { return g_.row(i); }
  double bound(int i) const { return h_(i); }

  // max_i (G_i x - h_i); <= 0 means x is inside. -inf for an empty set.
  double max_violation(const Point& x) const {
    double worst = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < count_; ++i) worst = std::fmax(worst, g_.row(i).dot(x) - h_(i));
    return worst;
  }

  bool contains(const Point& x, double tolerance = 0.0) const { return !(max_violation(x) > tolerance); }

  // Projects x in place (see the top of the file); p is the estimator's covariance.
  ProjectionResult project(Point& x, const Matrix<N>& p) const {
    ProjectionResult r;
    if (count_ == 0 || !x.allFinite() || contains(x, tolerance(x))) return r;
    r.projected = true;
    Matrix<N> metric = 0.5 * (p + p.transpose());
    Eigen::LLT<Matrix<N>> llt(metric);
    if (!metric.allFinite() || llt.info() != Eigen::Success) {
      metric.setIdentity();
      r.euclidean_fallback = true;
      llt.compute(metric);
    } else {
      // Scale P to unit trace: the minimizer does not change, the tolerances become absolute.
      metric /= metric.trace();
      llt.compute(metric);
    }
    const Matrix<N> l = llt.matrixL();
    const Point theta = x;
    // M = [E^T; f^T] with E = -G L, f = G theta - h; unused columns stay zero.
    Eigen::Matrix<double, N + 1, MaxConstraints> m = Eigen::Matrix<double, N + 1, MaxConstraints>::Zero();
    for (int i = 0; i < count_; ++i) {
      m.col(i).template head<N>() = -(g_.row(i) * l).transpose();
      m(N, i) = g_.row(i).dot(theta) - h_(i);
    }
    Eigen::Matrix<double, N + 1, 1> e = Eigen::Matrix<double, N + 1, 1>::Zero();
    e(N) = 1.0;
    Eigen::Matrix<double, MaxConstraints, 1> u = Eigen::Matrix<double, MaxConstraints, 1>::Zero();
    std::uint32_t passive = 0;
    r.iterations = nnls(m, e, u, passive);
    const Eigen::Matrix<double, N + 1, 1> residual = m * u - e;
    const bool solved = std::fabs(residual(N)) > 1e-12 && residual.allFinite();
    if (solved) x = theta + l * (-residual.template head<N>() / residual(N));
    if (solved) clean_up(x, passive);
    const double tol = 1e-12 * (1.0 + theta.cwiseAbs().maxCoeff());
    r.exact = solved && r.iterations < kMaxIterations && contains(x, tol);
    if (!r.exact) x = theta;  // refuse a wrong answer: the estimate stays as the estimator left it
    r.active = 0;
    for (int i = 0; i < count_; ++i)
      if ((passive & (1u << i)) && std::fabs(g_.row(i).dot(x) - h_(i)) <= tol) r.active |= 1u << i;
    return r;
  }

 private:
  using Columns = Eigen::Matrix<double, N + 1, Eigen::Dynamic, Eigen::ColMajor, N + 1, MaxConstraints>;

  // Lawson & Hanson's NNLS (§23.3): min |M u - e| over u >= 0 on the first
  // count_ columns. Returns the outer iterations taken; `passive` the set P.
  int nnls(const Eigen::Matrix<double, N + 1, MaxConstraints>& m, const Eigen::Matrix<double, N + 1, 1>& e,
           Eigen::Matrix<double, MaxConstraints, 1>& u, std::uint32_t& passive) const {
    const double tol = 1e-13 * (1.0 + m.cwiseAbs().maxCoeff());
    int iterations = 0;
    Eigen::Matrix<double, MaxConstraints, 1> w = m.transpose() * (e - m * u);
    while (iterations < kMaxIterations) {
      int t = -1;
      double best = tol;
      for (int j = 0; j < count_; ++j)
        if (!(passive & (1u << j)) && w(j) > best) best = w(j), t = j;
      if (t < 0) break;
      ++iterations;
      passive |= 1u << t;
      for (int inner = 0; inner < MaxConstraints + 1; ++inner) {
        Eigen::Matrix<double, MaxConstraints, 1> z = least_squares_on(m, e, passive);
        bool positive = true;
        for (int j = 0; j < count_; ++j)
          if ((passive & (1u << j)) && !(z(j) > 0.0)) positive = false;
        if (positive) {
          u = z;
          break;
        }
        double alpha = 1.0;
        for (int j = 0; j < count_; ++j)
          if ((passive & (1u << j)) && !(z(j) > 0.0)) alpha = std::fmin(alpha, u(j) / (u(j) - z(j)));
        u += alpha * (z - u);
        for (int j = 0; j < count_; ++j)
          if ((passive & (1u << j)) && u(j) <= tol) {
            passive &= ~(1u << j);
            u(j) = 0.0;
          }
      }
      w = m.transpose() * (e - m * u);
    }
    return iterations;
  }

  // argmin |M_P z - e| with z = 0 off the passive set P.
  Eigen::Matrix<double, MaxConstraints, 1> least_squares_on(const Eigen::Matrix<double, N + 1, MaxConstraints>& m,
                                                             const Eigen::Matrix<double, N + 1, 1>& e,
                                                             std::uint32_t passive) const {
    int k = 0;
    int index[MaxConstraints];
    for (int j = 0; j < count_; ++j)
      if (passive & (1u << j)) index[k++] = j;
    Columns a(N + 1, k);
    for (int c = 0; c < k; ++c) a.col(c) = m.col(index[c]);
    const Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, MaxConstraints, 1> s =
        a.colPivHouseholderQr().solve(e);
    Eigen::Matrix<double, MaxConstraints, 1> z = Eigen::Matrix<double, MaxConstraints, 1>::Zero();
    for (int c = 0; c < k; ++c) z(index[c]) = s(c);
    return z;
  }

  // Under an ill-conditioned P (cond 1e6 is common) the LDP solution meets
  // its active constraints only to ~1e-10. The smallest Euclidean correction
  // that puts x exactly on them, x += G_A^T (G_A G_A^T)^-1 (h_A - G_A x), moves
  // x by that much and no more (G has unit rows, so G_A G_A^T is as well
  // conditioned as the constraints are distinct); kept only if it reduces the
  // largest violation.
  void clean_up(Point& x, std::uint32_t active) const {
    if (active == 0) return;
    Eigen::Matrix<double, MaxConstraints, MaxConstraints> gram =
        Eigen::Matrix<double, MaxConstraints, MaxConstraints>::Identity();
    Eigen::Matrix<double, MaxConstraints, 1> gap = Eigen::Matrix<double, MaxConstraints, 1>::Zero();
    for (int i = 0; i < count_; ++i) {
      if (!(active & (1u << i))) continue;
      gap(i) = h_(i) - g_.row(i).dot(x);
      for (int j = 0; j < count_; ++j)
        if (active & (1u << j)) gram(i, j) = g_.row(i).dot(g_.row(j));
    }
    const Eigen::Matrix<double, MaxConstraints, 1> nu = gram.ldlt().solve(gap);
    const Point candidate = x + g_.transpose() * nu;
    if (candidate.allFinite() && max_violation(candidate) < std::fmax(max_violation(x), 0.0)) x = candidate;
  }

  // Rows are unit vectors: a violation of 1e-12 of the point's scale is "on" the constraint.
  double tolerance(const Point& x) const { return 1e-12 * (1.0 + x.cwiseAbs().maxCoeff() + h_.cwiseAbs().maxCoeff()); }

  Eigen::Matrix<double, MaxConstraints, N> g_ = Eigen::Matrix<double, MaxConstraints, N>::Zero();
  Eigen::Matrix<double, MaxConstraints, 1> h_ = Eigen::Matrix<double, MaxConstraints, 1>::Zero();
  int count_ = 0;
};

}  // namespace cmracd::ident
