// The admissible set (ident/arx_admissible_set.hpp) and the projection onto
// it in the P^-1 metric (ident/admissible_set.hpp). The reference minimizer is
// found independently, by enumerating every active set and solving its
// equality-constrained problem in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "ident/admissible_set.hpp"
#include "ident/arx_admissible_set.hpp"

namespace cmracd::ident {
namespace {

template <int N>
double cost(const Vector<N>& x, const Vector<N>& theta, const Matrix<N>& p) {
  const Vector<N> d = x - theta;
  return d.dot(p.llt().solve(d));
}

// argmin (x-theta)^T P^-1 (x-theta) s.t. G x <= h, by enumeration of active sets.
template <int N, int M>
Vector<N> brute_force_minimizer(const AdmissibleSet<N, M>& set, const Vector<N>& theta, const Matrix<N>& p) {
  const int m = set.size();
  Vector<N> best = theta;
  double best_cost = std::numeric_limits<double>::infinity();
  for (unsigned mask = 0; mask < (1u << m); ++mask) {
    Eigen::MatrixXd g(0, N);
    Eigen::VectorXd h(0);
    for (int i = 0; i < m; ++i) {
      if (!(mask & (1u << i))) continue;
      g.conservativeResize(g.rows() + 1, Eigen::NoChange);
      h.conservativeResize(h.size() + 1);
      g.row(g.rows() - 1) = set.row(i);
      h(h.size() - 1) = set.bound(i);
    }
    Vector<N> x = theta;
    if (g.rows() > 0) {
      const Eigen::MatrixXd hess = g * p * g.transpose();
      Eigen::FullPivLU<Eigen::MatrixXd> lu(hess);
      if (lu.rank() < hess.rows()) continue;
      const Eigen::VectorXd mu = lu.solve(g * theta - h);
      x = theta - p * g.transpose() * mu;
    }
    // The reference's own rounding under cond(P) = 1e6 is ~1e-10: a candidate
    // is feasible to 1e-8 here (the projection under test is held to 1e-12).
    if (set.max_violation(x) > 1e-8) continue;
    const double c = cost<N>(x, theta, p);
    if (c < best_cost) {
      best_cost = c;
      best = x;
    }
  }
  return best;
}

// KKT at x: feasible, and P^-1 (theta - x) = G_A^T mu for some mu >= 0 on the
// active rows. Active rows can be dependent (a vertex shared by the triangle
// and the pole range), so mu is searched over every subset of them.
template <int N, int M>
void expect_kkt(const AdmissibleSet<N, M>& set, const Vector<N>& x, const Vector<N>& theta, const Matrix<N>& p) {
  EXPECT_LE(set.max_violation(x), 1e-12 * (1.0 + theta.cwiseAbs().maxCoeff()));
  const Vector<N> grad = p.llt().solve(theta - x);
  std::vector<int> active;
  for (int i = 0; i < set.size(); ++i)
    if (std::fabs(set.row(i).dot(x) - set.bound(i)) <= 1e-10) active.push_back(i);
  bool found = grad.norm() <= 1e-9 * (1.0 + theta.norm());
  for (unsigned mask = 1; !found && mask < (1u << active.size()); ++mask) {
    Eigen::MatrixXd ga(N, 0);
    for (std::size_t k = 0; k < active.size(); ++k) {
      if (!(mask & (1u << k))) continue;
      ga.conservativeResize(Eigen::NoChange, ga.cols() + 1);
      ga.col(ga.cols() - 1) = set.row(active[k]).transpose();
    }
    const Eigen::VectorXd mu = ga.colPivHouseholderQr().solve(grad);
    found = (ga * mu - grad).norm() <= 1e-7 * (1.0 + grad.norm()) &&
            mu.minCoeff() >= -1e-7 * (1.0 + mu.cwiseAbs().maxCoeff());
  }
  EXPECT_TRUE(found) << "no mu >= 0 with P^-1 (theta - x) = G_A^T mu at x = " << x.transpose();
}

template <int N>
Matrix<N> random_spd(std::mt19937_64& rng, double condition) {
  std::normal_distribution<double> nd;
  Eigen::Matrix<double, N, N> a;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) a(i, j) = nd(rng);
  const Eigen::HouseholderQR<Eigen::Matrix<double, N, N>> qr(a);
  const Eigen::Matrix<double, N, N> q = qr.householderQ();
  Vector<N> d;
  for (int i = 0; i < N; ++i) d(i) = std::pow(condition, static_cast<double>(i) / (N - 1));
  return q * d.asDiagonal() * q.transpose();
}

ArxAdmissibleSpec heater_like_spec() {
  ArxAdmissibleSpec s;
  s.enabled = true;
  s.pole_radius_max = 0.995;
  s.gain_sign = 1;
  s.gain_abs_min = 0.01;
  s.gain_abs_max = 0.2;
  return s;
}

TEST(ArxAdmissibleSet, FirstOrderRows) {
  const auto set = arx_admissible_set<1, 1>(heater_like_spec());
  EXPECT_EQ(set.size(), 4);
  EXPECT_TRUE(set.contains(Vector<2>(0.9, 0.1)));
  EXPECT_FALSE(set.contains(Vector<2>(1.06, 0.1)));   // the unstable fit
  EXPECT_FALSE(set.contains(Vector<2>(-0.996, 0.1)));
  EXPECT_FALSE(set.contains(Vector<2>(0.9, 0.005)));  // |b| below b_min
  EXPECT_FALSE(set.contains(Vector<2>(0.9, -0.1)));   // wrong sign
  EXPECT_FALSE(set.contains(Vector<2>(0.9, 0.25)));
}

TEST(ArxAdmissibleSet, SecondOrderTriangleIsThePoleRadius) {
  // Sample (theta_1, theta_2) widely: inside the set exactly when both roots of
  // z^2 - theta_1 z - theta_2 have modulus <= r.
  ArxAdmissibleSpec s;
  s.enabled = true;
  s.pole_radius_max = 0.9;
  const auto set = arx_admissible_set<2, 2>(s);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ud(-2.5, 2.5);
  int inside = 0;
  for (int k = 0; k < 20000; ++k) {
    const double t1 = ud(rng), t2 = ud(rng);
    const std::complex<double> disc = std::sqrt(std::complex<double>(t1 * t1 + 4.0 * t2, 0.0));
    const double radius = std::max(std::abs(0.5 * (t1 + disc)), std::abs(0.5 * (t1 - disc)));
    if (std::fabs(radius - 0.9) < 1e-9) continue;
    const bool in = set.contains(Vector<4>(t1, t2, 1.0, 0.0), 0.0);
    EXPECT_EQ(in, radius < 0.9) << t1 << " " << t2 << " radius " << radius;
    inside += in;
  }
  EXPECT_GT(inside, 500);  // the sample did test the inside as well
}

TEST(ArxAdmissibleSet, SecondOrderPoleRangeKeepsEveryRealPairInside) {
  ArxAdmissibleSpec s;
  s.enabled = true;
  s.pole_min = 0.6;
  s.pole_max = 0.999;
  const auto set = arx_admissible_set<2, 2>(s);
  for (double p = 0.6; p <= 0.999; p += 0.01)
    for (double q = 0.6; q <= 0.999; q += 0.01) EXPECT_TRUE(set.contains(Vector<4>(p + q, -p * q, 1.0, 0.0), 1e-12));
  EXPECT_FALSE(set.contains(Vector<4>(0.5 + 0.9, -0.45, 1.0, 0.0)));    // a pole at 0.5
  EXPECT_FALSE(set.contains(Vector<4>(1.0005 + 0.7, -0.70035, 1, 0)));  // a pole at 1.0005
}

TEST(ArxAdmissibleSet, RefusesContradictions) {
  ArxAdmissibleSpec s = heater_like_spec();
  s.gain_abs_max = 0.005;
  EXPECT_THROW((arx_admissible_set<1, 1>(s)), std::invalid_argument);
  s = heater_like_spec();
  s.pole_radius_max = 1.2;
  EXPECT_THROW((arx_admissible_set<1, 1>(s)), std::invalid_argument);
  s = heater_like_spec();
  s.gain_sign = 0;
  EXPECT_THROW((arx_admissible_set<1, 1>(s)), std::invalid_argument);  // bounds without a sign
  s = heater_like_spec();
  s.pole_min = 0.5;  // pole_max missing
  EXPECT_THROW((arx_admissible_set<2, 2>(s)), std::invalid_argument);
}

TEST(AdmissibleProjection, FeasibleEstimateIsUnchanged) {
  const auto set = arx_admissible_set<1, 1>(heater_like_spec());
  Vector<2> x(0.95, 0.05);
  const Vector<2> before = x;
  const ProjectionResult r = set.project(x, Matrix<2>::Identity());
  EXPECT_FALSE(r.projected);
  EXPECT_EQ(x, before);
}

TEST(AdmissibleProjection, FirstOrderIsFeasibleAndTheConstrainedMinimizer) {
  const auto set = arx_admissible_set<1, 1>(heater_like_spec());
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pole(0.7, 1.2), gain(-0.1, 0.4);
  int projected = 0;
  for (int k = 0; k < 500; ++k) {
    const Vector<2> theta(pole(rng), gain(rng));
    const Matrix<2> p = random_spd<2>(rng, 1e4);
    Vector<2> x = theta;
    const ProjectionResult r = set.project(x, p);
    if (!r.projected) continue;
    ++projected;
    EXPECT_TRUE(r.exact);
    EXPECT_FALSE(r.euclidean_fallback);
    expect_kkt(set, x, theta, p);
    EXPECT_LE((x - brute_force_minimizer(set, theta, p)).norm(), 1e-8) << theta.transpose();
  }
  EXPECT_GT(projected, 200);
}

TEST(AdmissibleProjection, SecondOrderIsFeasibleAndTheConstrainedMinimizer) {
  ArxAdmissibleSpec s;
  s.enabled = true;
  s.pole_radius_max = 0.9995;
  s.pole_min = 0.5;
  s.pole_max = 0.9995;
  s.gain_sign = 1;
  s.gain_abs_min = 0.5;
  s.gain_abs_max = 5.0;
  const auto set = arx_admissible_set<2, 2>(s);
  ASSERT_EQ(set.size(), 8);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> nd;
  int projected = 0, two_or_more_active = 0;
  for (int k = 0; k < 500; ++k) {
    // Around the water brake's theta* = [1.699, -0.6996, 1.597, -1.292].
    const Vector<4> theta(1.699 + 0.2 * nd(rng), -0.6996 + 0.2 * nd(rng), 1.597 + 2.0 * nd(rng), -1.292 + nd(rng));
    const Matrix<4> p = random_spd<4>(rng, k % 2 ? 1e6 : 10.0);
    Vector<4> x = theta;
    const ProjectionResult r = set.project(x, p);
    if (!r.projected) continue;
    ++projected;
    two_or_more_active += __builtin_popcount(r.active) >= 2;
    EXPECT_TRUE(r.exact) << theta.transpose();
    expect_kkt(set, x, theta, p);
    EXPECT_LE((x - brute_force_minimizer(set, theta, p)).norm(), 1e-6 * (1.0 + theta.norm())) << theta.transpose();
  }
  EXPECT_GT(projected, 250);
  EXPECT_GT(two_or_more_active, 20);  // vertices were exercised too
}

TEST(AdmissibleProjection, TheMetricMatters) {
  // Only the gain is out of range; a P correlating the pole with the gain moves
  // the pole as well, the Euclidean projection does not.
  const auto set = arx_admissible_set<1, 1>(heater_like_spec());
  const Vector<2> theta(0.9, 0.3);
  Matrix<2> p;
  p << 1.0, 0.8, 0.8, 1.0;
  Vector<2> x = theta;
  set.project(x, p);
  EXPECT_NEAR(x(1), 0.2, 1e-12);
  EXPECT_NEAR(x(0), 0.9 - 0.8 * 0.1, 1e-12);  // x = theta - P g mu, g = (0, 1), mu = 0.1
  Vector<2> e = theta;
  set.project(e, Matrix<2>::Identity());
  EXPECT_NEAR(e(1), 0.2, 1e-12);
  EXPECT_EQ(e(0), 0.9);
  // And the P^-1 projection is the one that does not increase the Lyapunov
  // distance to any admissible point (Goodwin & Sin §3.7): test against the truth-like point.
  const Vector<2> truth(0.81, 0.19);
  EXPECT_LE(cost<2>(x, truth, p), cost<2>(theta, truth, p));
}

TEST(AdmissibleProjection, UnusableCovarianceFallsBackToEuclidean) {
  const auto set = arx_admissible_set<1, 1>(heater_like_spec());
  Vector<2> x(1.2, 0.1);
  Matrix<2> p;
  p << 1.0, 2.0, 2.0, 1.0;  // indefinite
  const ProjectionResult r = set.project(x, p);
  EXPECT_TRUE(r.projected);
  EXPECT_TRUE(r.euclidean_fallback);
  EXPECT_NEAR(x(0), 0.995, 1e-12);
  EXPECT_EQ(x(1), 0.1);
}

TEST(AdmissibleProjection, NonSymmetricCovarianceUsesItsSymmetricPart) {
  const auto set = arx_admissible_set<1, 1>(heater_like_spec());
  Matrix<2> p;
  p << 1.0, 1.4, 0.2, 1.0;  // symmetric part [[1, 0.8], [0.8, 1]]
  Vector<2> x(0.9, 0.3), y = x;
  set.project(x, p);
  set.project(y, 0.5 * (p + p.transpose()));
  EXPECT_LE((x - y).norm(), 1e-14);
}

}  // namespace
}  // namespace cmracd::ident
