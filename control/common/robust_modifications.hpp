#pragma once
// The robust modifications of an adaptive law (seed §2.2 and §6.2), each a
// small piece the controllers compose:
//   dead zone (seed eq. 2.52), absolute or normalized by the law's m;
//   leakage towards a prior: sigma-modification  -sigma (theta - theta_prior)
//                            e-modification      -nu |eps| (theta - theta_prior);
//   projection onto box bounds (known sign of the high-frequency gain is a
//   bound that excludes zero, e.g. k >= k_min > 0).
// The formulas are those of Ioannou & Sun, Robust Adaptive Control, ch. 8.
#include <cmath>
#include <stdexcept>
#include <string>

#include "ident/linear_algebra.hpp"

namespace cmracd::control {

template <int N>
using Vector = ident::Vector<N>;

struct DeadZone {
  double absolute = 0.0;    // no adaptation while |eps| <= absolute (seed Delta, eq. 2.52)
  double normalized = 0.0;  // no adaptation while |eps| / m <= normalized

  bool contains(double eps, double m) const {
    const double a = std::fabs(eps);
    return (absolute > 0.0 && a <= absolute) || (normalized > 0.0 && a <= normalized * m);
  }
  void validate() const {
    if (!(absolute >= 0.0) || !(normalized >= 0.0) || !std::isfinite(absolute) || !std::isfinite(normalized))
      throw std::invalid_argument("dead zone sizes must be finite and >= 0");
  }
};

enum class LeakageKind { none, sigma, e_modification };

template <int N>
struct Leakage {
  LeakageKind kind = LeakageKind::none;
  double rate = 0.0;  // sigma, or nu for the e-modification
  Vector<N> prior = Vector<N>::Zero();

  // The leakage term to add to the parameter step (already negative-feedback).
  Vector<N> step(const Vector<N>& theta, double eps) const {
    switch (kind) {
      case LeakageKind::none: return Vector<N>::Zero();
      case LeakageKind::sigma: return -rate * (theta - prior);
      case LeakageKind::e_modification: return -rate * std::fabs(eps) * (theta - prior);
    }
    return Vector<N>::Zero();
  }
  void validate() const {
    // A per-tick leakage of 1 or more would overshoot the prior in one step.
    if (kind != LeakageKind::none && !(rate > 0.0 && rate < 1.0))
      throw std::invalid_argument("leakage rate must be in (0, 1) per tick, got " + std::to_string(rate));
    if (!prior.allFinite()) throw std::invalid_argument("leakage prior must be finite");
  }
};

template <int N>
struct ParameterBox {
  Vector<N> lower = Vector<N>::Constant(-1e300);
  Vector<N> upper = Vector<N>::Constant(1e300);

  // Clips theta into the box; true if any element was moved.
  bool project(Vector<N>& theta) const {
    bool moved = false;
    for (int i = 0; i < N; ++i) {
      if (theta(i) < lower(i)) {
        theta(i) = lower(i);
        moved = true;
      } else if (theta(i) > upper(i)) {
        theta(i) = upper(i);
        moved = true;
      }
    }
    return moved;
  }
  bool contains(const Vector<N>& theta) const {
    return (theta.array() >= lower.array()).all() && (theta.array() <= upper.array()).all();
  }
  // Largest |value| the box allows for element i (used in stability checks).
  double magnitude_bound(int i) const { return std::fmax(std::fabs(lower(i)), std::fabs(upper(i))); }
  void validate(const char* what) const {
    if (!lower.allFinite() || !upper.allFinite() || !(lower.array() <= upper.array()).all())
      throw std::invalid_argument(std::string(what) + ": bounds need finite lower <= upper");
  }
};

}  // namespace cmracd::control
