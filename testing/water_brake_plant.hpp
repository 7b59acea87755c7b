#pragma once
// The seed's water-brake model (§3.1.4, MATLAB arx on bench data at 1 ms), simulated
// straight from its difference equation so that no controller code is shared:
//   A(q) = 1 - 1.699 q^-1 + 0.6996 q^-2,  B(q) = 1.597 q^-1 - 1.292 q^-2
//   torque_nm(t+1) = 1.699 y(t) - 0.6996 y(t-1) + g(t) (1.597 u(t) - 1.292 u(t-1)),  u in V
// Poles 0.998 and 0.701, zero 0.809, DC gain 0.305 / 0.0006 = 508.3 Nm/V, so
// 0-10 V spans ~0-5000 Nm. Per unit over 0-5000 Nm and 0-10 V: B / 500, DC gain 1.0167,
// k_p = 1.597 / 500 = 0.003194, b_p0 = -1.292 / 1.597 = -0.809 (seed eq. 2.7 form).
// Options: white output noise (the load cell's), a gain schedule g(t) (B scaled,
// seed §4.1.1), and the valve command saturated to [0, 10] V.
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "ident/transfer_forms.hpp"

namespace cmracd::test {

inline constexpr double kTorqueFullScaleNm = 5000.0;
inline constexpr double kValveFullScaleV = 10.0;
inline constexpr double kWaterBrakePeriodS = 0.001;
inline constexpr double kPerUnitGainDivisor = 500.0;  // B_pu = B * 10 V / 5000 Nm

// ARX form A y = B u, A = 1 + a1 q^-1 + a2 q^-2, B = b1 q^-1 + b2 q^-2.
struct SecondOrderArx {
  double a1 = -1.699;
  double a2 = 0.6996;
  double b1 = 1.597;
  double b2 = -1.292;
  double c = 0.0;  // offset: A y = B u + c

  double dc_gain() const { return (b1 + b2) / (1.0 + a1 + a2); }
  // In the seed's eq. 2.7 form: k_p = b1, b_p0 = b2 / b1.
  ident::SecondOrderPlant plant() const { return {a1, a2, b1, b2 / b1, c}; }
  SecondOrderArx scaled_b(double g) const { return {a1, a2, g * b1, g * b2, c}; }
};

inline SecondOrderArx seed_water_brake_nm_per_v() { return {}; }
inline SecondOrderArx seed_water_brake_per_unit() {
  return {-1.699, 0.6996, 1.597 / kPerUnitGainDivisor, -1.292 / kPerUnitGainDivisor, 0.0};
}

struct WaterBrakeOptions {
  SecondOrderArx model = seed_water_brake_nm_per_v();
  double noise_sigma = 0.0;  // white output noise, units of y (0.2 % FS = 10 Nm)
  bool saturate = true;
  double u_min = 0.0, u_max = kValveFullScaleV;
  // Gain schedule: from tick first on, B is multiplied by second (last entry that applies wins).
  std::vector<std::pair<std::size_t, double>> gain_schedule{};
  std::uint64_t noise_seed = 1;
};

class WaterBrakePlant {
 public:
  explicit WaterBrakePlant(WaterBrakeOptions o) : o_(std::move(o)), rng_(o_.noise_seed) {}

  // Equilibrium at the constant command u0 (at the gain of tick 0).
  void reset_steady(double u0) {
    const double g = gain_at(0);
    const SecondOrderArx m = o_.model;
    y_ = y_prev_ = (g * (m.b1 + m.b2) * u0 + m.c) / (1.0 + m.a1 + m.a2);
    u_prev_ = u0;
    tick_ = 0;
  }

  // The command the actuator can apply.
  double applicable(double u_cmd) const {
    if (!std::isfinite(u_cmd)) return u_prev_;
    if (!o_.saturate) return u_cmd;
    return u_cmd < o_.u_min ? o_.u_min : (u_cmd > o_.u_max ? o_.u_max : u_cmd);
  }
  bool limits(double u_cmd) const { return applicable(u_cmd) != u_cmd; }

  double y_true() const { return y_; }
  double measure() { return y_ + (o_.noise_sigma > 0.0 ? o_.noise_sigma * normal_(rng_) : 0.0); }

  // Applies u over (t, t+1]: y(t+1) from y(t), y(t-1), u(t), u(t-1).
  void advance(double u_applied) {
    const double g = gain_at(tick_);
    const SecondOrderArx& m = o_.model;
    const double next = -m.a1 * y_ - m.a2 * y_prev_ + g * (m.b1 * u_applied + m.b2 * u_prev_) + m.c;
    y_prev_ = y_;
    y_ = next;
    u_prev_ = u_applied;
    ++tick_;
  }

  double gain_at(std::size_t tick) const {
    double g = 1.0;
    for (const auto& [from, factor] : o_.gain_schedule)
      if (tick >= from) g = factor;
    return g;
  }
  std::size_t tick() const { return tick_; }

 private:
  WaterBrakeOptions o_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double y_ = 0.0, y_prev_ = 0.0, u_prev_ = 0.0;
  std::size_t tick_ = 0;
};

}  // namespace cmracd::test
