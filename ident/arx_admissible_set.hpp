#pragma once
// What is physically known about an ARX plant, as the linear inequalities of
// an AdmissibleSet (ident/admissible_set.hpp) on the estimate
//   theta = [-a1 ... -a_na, b1 ... b_nb (, c)]       (ident/arx_regressor.hpp)
// Note the sign: the regressor holds +y, so theta holds -a.
//
// Poles, A(z) = z^na + a1 z^(na-1) + ... :
//  - na = 1, pole p = -a1 = theta_1:     |theta_1| <= r_max.
//  - na = 2, A(z) = z^2 + a1 z + a2: both roots in |z| <= r exactly when the
//    roots of w^2 + (a1/r) w + a2/r^2 (z = r w) are in the closed unit disc,
//    i.e. (Jury's / the Schur-Cohn conditions for degree 2, Åström &
//    Wittenmark, "Computer-Controlled Systems", 3rd ed., §3.2, the
//    "stability triangle"): |a2/r^2| <= 1 and |a1/r| <= 1 + a2/r^2.
//    Multiplied by r^2 > 0 it is linear in (a1, a2):
//        a2 <= r^2,   r a1 - a2 <= r^2,   -r a1 - a2 <= r^2
//    (a2 >= -r^2 follows from the last two), a triangle with vertices
//    (a1, a2) = (-2r, r^2), (2r, r^2), (0, -r^2). In theta = (-a1, -a2):
//        -theta_2 <= r^2,   -r theta_1 + theta_2 <= r^2,   r theta_1 + theta_2 <= r^2.
//  - A known range of real poles [p_lo, p_hi]: na = 1: p_lo <= theta_1 <= p_hi.
//    na = 2: the set of (a1, a2) = (-(p+q), pq) with p, q in [p_lo, p_hi] is
//    not convex (its lower edge is the parabola a2 = a1^2/4 of double roots);
//    its convex hull is the triangle
//        A(p_lo) >= 0,  A(p_hi) >= 0   (both roots on the same side of each end),
//        a2 + (p_lo + p_hi)/2 a1 + p_lo p_hi <= 0   (the chord of the parabola),
//    which admits, beyond the real pairs, complex pairs of real part in
//    [p_lo, p_hi] and modulus <= max(|p_lo|, |p_hi|). The convex hull is the
//    tightest convex set that keeps every admissible real pair.
// Gain: the known sign s of the leading coefficient b1 and its magnitude:
//        b_min <= s b1 <= b_max.
#include <cmath>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "ident/admissible_set.hpp"

namespace cmracd::ident {

struct ArxAdmissibleSpec {
  bool enabled = false;  // off: no constraint, the identifier runs as before
  // Both poles (every root of A) in |z| <= pole_radius_max; 0 = no stability constraint.
  double pole_radius_max = 0.0;
  // A known range of real poles; both NaN = unknown.
  double pole_min = std::numeric_limits<double>::quiet_NaN();
  double pole_max = std::numeric_limits<double>::quiet_NaN();
  // Sign of b1: +1, -1, or 0 (unknown: no gain constraint).
  int gain_sign = 0;
  double gain_abs_min = 0.0;                                       // |b1| >= this
  double gain_abs_max = std::numeric_limits<double>::infinity();  // |b1| <= this
};

inline bool has_pole_range(const ArxAdmissibleSpec& s) { return !std::isnan(s.pole_min) || !std::isnan(s.pole_max); }

// Throws std::invalid_argument naming the field and the rule.
inline void validate(const ArxAdmissibleSpec& s) {
  if (!s.enabled) return;
  if (!(s.pole_radius_max == 0.0 || (s.pole_radius_max > 0.0 && s.pole_radius_max <= 1.0)))
    throw std::invalid_argument("admissible pole_radius_max must be 0 (off) or in (0, 1], got " +
                                std::to_string(s.pole_radius_max));
  if (has_pole_range(s)) {
    if (!(std::isfinite(s.pole_min) && std::isfinite(s.pole_max) && s.pole_min <= s.pole_max))
      throw std::invalid_argument("admissible pole_min and pole_max must both be given, finite, with pole_min <= pole_max");
    if (s.pole_radius_max > 0.0 && (std::fabs(s.pole_min) > s.pole_radius_max || std::fabs(s.pole_max) > s.pole_radius_max))
      throw std::invalid_argument("admissible pole_min and pole_max must lie within +-pole_radius_max");
  }
  if (!(s.gain_sign == -1 || s.gain_sign == 0 || s.gain_sign == 1))
    throw std::invalid_argument("admissible gain_sign must be -1, 0 or 1, got " + std::to_string(s.gain_sign));
  if (!(s.gain_abs_min >= 0.0 && std::isfinite(s.gain_abs_min)))
    throw std::invalid_argument("admissible gain_abs_min must be finite and >= 0");
  if (!(s.gain_abs_max > s.gain_abs_min))
    throw std::invalid_argument("admissible gain_abs_max must be > gain_abs_min");
  if (s.gain_sign == 0 && (s.gain_abs_min > 0.0 || std::isfinite(s.gain_abs_max)))
    throw std::invalid_argument("admissible gain_abs_min / gain_abs_max need a known gain_sign (+1 or -1)");
}

template <int NA, int NB, bool HasOffset = false>
AdmissibleSet<NA + NB + (HasOffset ? 1 : 0)> arx_admissible_set(const ArxAdmissibleSpec& s) {
  static_assert(NA == 1 || NA == 2, "admissible poles are derived for na = 1 and na = 2");
  static_assert(NB >= 1, "the gain constraint is on b1");
  constexpr int n = NA + NB + (HasOffset ? 1 : 0);
  using Row = typename AdmissibleSet<n>::Row;
  validate(s);
  AdmissibleSet<n> set;
  if (!s.enabled) return set;
  const auto row = [](std::initializer_list<std::pair<int, double>> entries) {
    Row g = Row::Zero();
    for (const auto& [i, v] : entries) g(i) = v;
    return g;
  };
  const double r = s.pole_radius_max;
  if constexpr (NA == 1) {
    if (r > 0.0) {
      set.add(row({{0, 1.0}}), r);
      set.add(row({{0, -1.0}}), r);
    }
    if (has_pole_range(s)) {
      set.add(row({{0, 1.0}}), s.pole_max);
      set.add(row({{0, -1.0}}), -s.pole_min);
    }
  } else {
    if (r > 0.0) {  // the stability triangle in theta = (-a1, -a2)
      set.add(row({{1, -1.0}}), r * r);
      set.add(row({{0, -r}, {1, 1.0}}), r * r);
      set.add(row({{0, r}, {1, 1.0}}), r * r);
    }
    if (has_pole_range(s)) {
      const double lo = s.pole_min, hi = s.pole_max;
      // A(p) = p^2 + a1 p + a2 = p^2 - p theta_1 - theta_2 >= 0  <=>  p theta_1 + theta_2 <= p^2
      set.add(row({{0, lo}, {1, 1.0}}), lo * lo);
      set.add(row({{0, hi}, {1, 1.0}}), hi * hi);
      // the chord: a2 + (lo+hi)/2 a1 + lo hi <= 0  <=>  -theta_2 - (lo+hi)/2 theta_1 <= -lo hi
      set.add(row({{0, -0.5 * (lo + hi)}, {1, -1.0}}), -lo * hi);
    }
  }
  if (s.gain_sign != 0) {
    const double sg = s.gain_sign;
    set.add(row({{NA, -sg}}), -s.gain_abs_min);  // s b1 >= b_min (>= 0: the sign alone)
    if (std::isfinite(s.gain_abs_max)) set.add(row({{NA, sg}}), s.gain_abs_max);
  }
  return set;
}

}  // namespace cmracd::ident
