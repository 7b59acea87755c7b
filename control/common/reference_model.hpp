#pragma once
// Reference models of seed eq. (2.2) and (2.8), as discrete filters at the
// loop period, with unity DC gain by default. The same objects filter any
// signal through W_m(z): CMRAC-2 needs W_m u_c, W_m omega_1, ... (seed
// after eq. 2.39), so a model's state is kept apart from its coefficients.
//
// First order  (2.2): y_m = b_m / (z + a_m) r            y_m(t+1) = -a_m y_m(t) + b_m r(t)
// Second order (2.8): y_m = k_m (z + b_m0) / (z^2 + a_m1 z + a_m2) r
//   y_m(t+1) = -a_m1 y_m(t) - a_m2 y_m(t-1) + k_m r(t) + k_m b_m0 r(t-1)
// Seed sign convention: a stable first-order pole at p means a_m = -p.
#include <cmath>
#include <stdexcept>
#include <string>

namespace cmracd::control {

struct FirstOrderReferenceModel {
  double a_m = -0.9;
  double b_m = 0.1;

  // Time constant tau_s at loop period period_s; b_m = 1 + a_m (unity DC gain).
  static FirstOrderReferenceModel from_time_constant(double tau_s, double period_s);
  double dc_gain() const { return b_m / (1.0 + a_m); }
  void validate() const;
};

struct SecondOrderReferenceModel {
  double a_m1 = -1.6;
  double a_m2 = 0.64;
  double k_m = 0.04;
  double b_m0 = 0.0;  // zero at -b_m0; the MRAC-2 filter pole Lambda = -b_m0 (seed §2.1.3)

  // Poles of s^2 + 2 zeta omega s + omega^2 mapped by z = exp(s T), zero at
  // -b_m0, k_m chosen for unity DC gain.
  static SecondOrderReferenceModel from_natural_frequency(double omega_rad_s, double zeta, double period_s,
                                                         double b_m0 = 0.0);
  double dc_gain() const { return k_m * (1.0 + b_m0) / (1.0 + a_m1 + a_m2); }
  void validate() const;
};

// State of one signal filtered by a reference model: the last input and outputs.
struct FirstOrderFilterState {
  double y = 0.0;  // output at t
};

struct SecondOrderFilterState {
  double y = 0.0;       // output at t
  double y_prev = 0.0;  // output at t-1
  double r_prev = 0.0;  // input at t-1
};

// Output at t+1 from the state at t and the input at t; advances the state.
inline double advance(const FirstOrderReferenceModel& m, FirstOrderFilterState& s, double r) {
  s.y = -m.a_m * s.y + m.b_m * r;
  return s.y;
}

inline double advance(const SecondOrderReferenceModel& m, SecondOrderFilterState& s, double r) {
  const double next = -m.a_m1 * s.y - m.a_m2 * s.y_prev + m.k_m * r + m.k_m * m.b_m0 * s.r_prev;
  s.y_prev = s.y;
  s.y = next;
  s.r_prev = r;
  return next;
}

// A state in equilibrium at constant input r (output = dc_gain * r).
inline FirstOrderFilterState steady_state(const FirstOrderReferenceModel& m, double r) { return {m.dc_gain() * r}; }

inline SecondOrderFilterState steady_state(const SecondOrderReferenceModel& m, double r) {
  const double y = m.dc_gain() * r;
  return {y, y, r};
}

}  // namespace cmracd::control
