#pragma once
// Deterministic test signals and an ARX simulator written straight from the
// difference equation, so that data generators share no code with the
// estimators under test:
//   prbs(n, hold, seed)      +-1 from a 31-bit maximal-length LFSR, each level held
//                            for `hold` samples (hold = 1: white, flat spectrum)
//   white_noise(n, sigma, seed)  N(0, sigma^2) from std::mt19937_64
//   simulate_arx(theta, na, nb, nk, u, e, v)
//        A(q) y0(t) = B(q) u(t) + e(t),  y(t) = y0(t) + v(t)
//        from zero initial conditions (every signal is 0 before t = 0);
//        e is equation-error noise (ARX), v white output noise (output error).
// theta follows the ARX convention of ident/arx_regressor.hpp:
//   theta = [-a1 ... -a_na, b1 ... b_nb], y0(t) = sum -a_i y0(t-i) + sum b_j u(t-nk-j+1) + e(t).
#include <cstddef>
#include <cstdint>
#include <random>
#include <span>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

namespace cmracd::test {

// PRBS31 (ITU-T O.150): x^31 + x^28 + 1, period 2^31 - 1 register steps.
// `seed` selects the starting register (0 is mapped to 1: the all-zero
// register is the one state an LFSR never leaves).
inline std::vector<double> prbs(std::size_t n, int hold_samples = 1, std::uint32_t seed = 1) {
  if (hold_samples < 1) throw std::invalid_argument("prbs: hold_samples must be >= 1");
  std::uint32_t reg = seed & 0x7fffffffu;
  if (reg == 0) reg = 1;
  std::vector<double> out(n);
  double level = 1.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (k % static_cast<std::size_t>(hold_samples) == 0) {
      const std::uint32_t bit = ((reg >> 30) ^ (reg >> 27)) & 1u;
      reg = ((reg << 1) | bit) & 0x7fffffffu;
      level = bit != 0 ? 1.0 : -1.0;
    }
    out[k] = level;
  }
  return out;
}

inline std::vector<double> white_noise(std::size_t n, double sigma, std::uint64_t seed = 1) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> dist(0.0, sigma);
  std::vector<double> out(n);
  for (auto& x : out) x = dist(rng);
  return out;
}

// Empty e or v means zero. Accepts any Eigen vector (fixed or dynamic) as theta.
template <typename Derived>
std::vector<double> simulate_arx(const Eigen::DenseBase<Derived>& theta, int na, int nb, int nk,
                                 std::span<const double> u, std::span<const double> e_equation = {},
                                 std::span<const double> v_output = {}) {
  if (theta.size() != na + nb) throw std::invalid_argument("simulate_arx: theta must have na + nb entries");
  if ((!e_equation.empty() && e_equation.size() != u.size()) || (!v_output.empty() && v_output.size() != u.size()))
    throw std::invalid_argument("simulate_arx: noise signals must have the length of u");
  const std::size_t n = u.size();
  std::vector<double> y0(n, 0.0);
  std::vector<double> y(n, 0.0);
  for (std::size_t t = 0; t < n; ++t) {
    double acc = e_equation.empty() ? 0.0 : e_equation[t];
    for (int i = 1; i <= na; ++i)
      if (t >= static_cast<std::size_t>(i)) acc += theta(i - 1) * y0[t - static_cast<std::size_t>(i)];
    for (int j = 0; j < nb; ++j) {
      const auto lag = static_cast<std::size_t>(nk + j);
      if (t >= lag) acc += theta(na + j) * u[t - lag];
    }
    y0[t] = acc;
    y[t] = acc + (v_output.empty() ? 0.0 : v_output[t]);
  }
  return y;
}

// The seed's water-brake model, §3.1.4 (MATLAB arx on the bench data, 1 ms):
//   A(q) = 1 - 1.699 q^-1 + 0.6996 q^-2,  B(q) = 1.597 q^-1 - 1.292 q^-2
// poles 0.998 and 0.701, DC gain (1.597 - 1.292) / (1 - 1.699 + 0.6996) = 508.3.
inline Eigen::Vector4d seed_water_brake_theta() { return {1.699, -0.6996, 1.597, -1.292}; }

}  // namespace cmracd::test
