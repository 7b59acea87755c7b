#pragma once
// Plants that are NOT the design's, for the closed-loop robustness suite
// (tests/control/robustness, issue 10 "Acceptance"). Known only to the test:
// the controller sees the measured y and the applied u, never these objects.
//
// One plant = a nominal ARX model of at most second order (the heater of
// first_order_plants.hpp, the seed's water brake of water_brake_plant.hpp)
// preceded by an input chain and followed by a sensor:
//
//   u_applied -> delay (d ticks) -> actuator lag -> unmodelled dynamics
//             -> gain g(t) -> nominal ARX -> y_true -> + white + AR(1) -> y_measured
//
// Every element in front of the ARX has unity DC gain, so an added pole or
// resonance changes the dynamics and not the static gain (the classic
// multiplicative uncertainty of Rohrs et al. 1985, IEEE TAC 30(9)); g(t) is the
// plant-gain change (steps and drifts). The lag and unmodelled sections are
// continuous-time filters mapped by the bilinear (Tustin) transform, which
// keeps their DC gain exactly 1 and their poles stable for any period.
#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <random>
#include <utility>
#include <vector>

namespace cmracd::test {

// y(t+1) = a1' y(t) + a2' y(t-1) + g (b1 u(t) + b2 u(t-1)) + c, with a1' = -a1,
// a2' = -a2 (the ARX sign convention A = 1 + a1 q^-1 + a2 q^-2).
struct NominalArx {
  double a1 = 0.0, a2 = 0.0;
  double b1 = 0.0, b2 = 0.0;
  double c = 0.0;
  double dc_gain() const { return (b1 + b2) / (1.0 + a1 + a2); }
  double equilibrium(double u) const { return ((b1 + b2) * u + c) / (1.0 + a1 + a2); }
};

// A continuous section K(s) with K(0) = 1, Tustin-mapped at period T:
//   first order   1 / (tau s + 1)
//   second order  w^2 / (s^2 + 2 zeta w s + w^2)   (zeta = 1: a real double pole at 1/w)
// as y(t) = b0 x(t) + b1 x(t-1) + b2 x(t-2) - a1 y(t-1) - a2 y(t-2).
class UnitySection {
 public:
  static UnitySection first_order(double tau_s, double period_s) {
    const double k = 2.0 * tau_s / period_s;  // s -> k (1 - z^-1) / (1 + z^-1)
    UnitySection f;
    f.b_ = {1.0 / (k + 1.0), 1.0 / (k + 1.0), 0.0};
    f.a_ = {(1.0 - k) / (k + 1.0), 0.0};
    return f;
  }
  static UnitySection second_order(double omega_rad_s, double zeta, double period_s) {
    const double k = 2.0 / period_s, w2 = omega_rad_s * omega_rad_s;
    const double d0 = k * k + 2.0 * zeta * omega_rad_s * k + w2;
    UnitySection f;
    f.b_ = {w2 / d0, 2.0 * w2 / d0, w2 / d0};
    f.a_ = {(2.0 * w2 - 2.0 * k * k) / d0, (k * k - 2.0 * zeta * omega_rad_s * k + w2) / d0};
    return f;
  }
  // In equilibrium at the constant input x0 (output x0: unity DC gain).
  void settle(double x0) { x_ = {x0, x0}, y_ = {x0, x0}; }
  double step(double x) {
    const double y = b_[0] * x + b_[1] * x_[0] + b_[2] * x_[1] - a_[0] * y_[0] - a_[1] * y_[1];
    x_ = {x, x_[0]};
    y_ = {y, y_[0]};
    return y;
  }

 private:
  std::array<double, 3> b_{1.0, 0.0, 0.0};
  std::array<double, 2> a_{0.0, 0.0};
  std::array<double, 2> x_{}, y_{};
};

// The plant gain over time: 1 until the change, then a step to `after`, or a
// linear drift from 1 to `after` between from_tick and to_tick.
struct GainChange {
  double after = 1.0;
  std::int64_t from_tick = -1;  // -1: none
  std::int64_t to_tick = -1;    // > from_tick: a drift; otherwise a step
  double at(std::int64_t t) const {
    if (from_tick < 0 || t < from_tick) return 1.0;
    if (to_tick <= from_tick || t >= to_tick) return after;
    const double s = static_cast<double>(t - from_tick) / static_cast<double>(to_tick - from_tick);
    return 1.0 + s * (after - 1.0);
  }
};

// Sensor noise: white (the profile's) plus AR(1) low-pass noise
// n(t) = phi n(t-1) + sqrt(1 - phi^2) sigma w(t), stationary sigma.
struct SensorNoise {
  double white_sigma = 0.0;
  double coloured_sigma = 0.0;
  double coloured_pole = 0.0;  // phi in [0, 1)
  std::uint64_t seed = 1;
};

struct PlantVariantSpec {
  NominalArx nominal{};
  double period_s = 1.0;
  int delay_ticks = 0;
  double lag_tau_s = 0.0;                   // 0: none
  std::vector<UnitySection> unmodelled{};   // in series, after the lag
  GainChange gain{};
  SensorNoise noise{};
};

class VariantPlant {
 public:
  explicit VariantPlant(PlantVariantSpec s) : s_(std::move(s)), rng_(s_.noise.seed) {
    if (s_.lag_tau_s > 0.0) lag_ = UnitySection::first_order(s_.lag_tau_s, s_.period_s);
  }

  // In equilibrium at the constant applied command u0 (gain of tick 0).
  void settle(double u0) {
    delay_.assign(static_cast<std::size_t>(s_.delay_ticks), u0);
    lag_.settle(u0);
    for (auto& f : s_.unmodelled) f.settle(u0);
    const double v = s_.gain.at(0) * u0;
    y_ = y_prev_ = (s_.nominal.b1 + s_.nominal.b2) * v / (1.0 + s_.nominal.a1 + s_.nominal.a2) +
                   s_.nominal.c / (1.0 + s_.nominal.a1 + s_.nominal.a2);
    v_prev_ = v;
    tick_ = 0;
    coloured_ = 0.0;
  }

  double y_true() const { return y_; }
  double measure() {
    double n = 0.0;
    if (s_.noise.white_sigma > 0.0) n += s_.noise.white_sigma * normal_(rng_);
    if (s_.noise.coloured_sigma > 0.0) {
      const double phi = s_.noise.coloured_pole;
      coloured_ = phi * coloured_ + std::sqrt(1.0 - phi * phi) * s_.noise.coloured_sigma * normal_(rng_);
      n += coloured_;
    }
    return y_ + n;
  }

  // Applies u over (t, t+1]: y(t+1).
  void advance(double u_applied) {
    double x = u_applied;
    if (!delay_.empty()) {
      delay_.push_back(x);
      x = delay_.front();
      delay_.pop_front();
    }
    if (s_.lag_tau_s > 0.0) x = lag_.step(x);
    for (auto& f : s_.unmodelled) x = f.step(x);
    const double v = s_.gain.at(tick_) * x;
    const NominalArx& m = s_.nominal;
    const double next = -m.a1 * y_ - m.a2 * y_prev_ + m.b1 * v + m.b2 * v_prev_ + m.c;
    y_prev_ = y_;
    y_ = next;
    v_prev_ = v;
    ++tick_;
  }

 private:
  PlantVariantSpec s_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::deque<double> delay_;
  UnitySection lag_{};
  double y_ = 0.0, y_prev_ = 0.0, v_prev_ = 0.0, coloured_ = 0.0;
  std::int64_t tick_ = 0;
};

}  // namespace cmracd::test
