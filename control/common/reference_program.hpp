#pragma once
// Set-point programs (issue 4 item 3): what the bench is asked to follow.
// Each is offset + amplitude * shape(t - start), evaluated per tick without
// allocation; the first-order prefilter (prefilter.hpp) smooths the result.
//   constant  offset
//   step      offset + amplitude * [t >= start]
//   staircase offset + levels[i], i = floor((t - start) / period) (held at the last level)
//   square    offset +- amplitude, period `period_s`, starts high
//   sine      offset + amplitude sin(2 pi (t - start) / period)
//   prbs      offset +- amplitude, a new pseudo-random level every `hold_s` (31-bit LFSR)
//   chirp     offset + amplitude sin(2 pi (f0 t + (f1 - f0) t^2 / (2 period))), f0 -> f1 over period
//   ramp      offset + amplitude * (t - start) / period, held after one period
//   propeller k n^2 from a measured or simulated speed n (seed §1.1: the brake follows a propeller curve)
#include <array>
#include <cstdint>
#include <string>

namespace cmracd::control {

enum class ProgramKind { constant, step, staircase, square, sine, prbs, chirp, ramp, propeller };

ProgramKind program_kind_from_string(const std::string& s);  // throws std::invalid_argument listing the kinds
const char* to_string(ProgramKind k);

inline constexpr int kMaxStaircaseLevels = 32;

struct ReferenceProgramConfig {
  ProgramKind kind = ProgramKind::constant;
  double offset = 0.0;
  double amplitude = 1.0;
  double period_s = 10.0;  // square/sine period, staircase dwell, chirp and ramp duration
  double start_s = 0.0;
  std::array<double, kMaxStaircaseLevels> levels{};  // staircase
  int n_levels = 0;
  double hold_s = 1.0;    // prbs bit time
  std::uint32_t seed = 1;  // prbs
  double f0_hz = 0.01, f1_hz = 1.0;  // chirp
  double propeller_k = 0.0;  // Nm per rpm^2

  void validate() const;  // throws std::invalid_argument naming the field and rule
};

struct ReferenceProgramState {
  std::uint32_t lfsr = 1;
  std::int64_t prbs_slot = -1;
  double prbs_level = 1.0;
};

ReferenceProgramState initial_state(const ReferenceProgramConfig& c);

// The set-point at time t_s; speed_rpm is read by the propeller law only.
double program_value(const ReferenceProgramConfig& c, ReferenceProgramState& s, double t_s, double speed_rpm = 0.0);

}  // namespace cmracd::control
