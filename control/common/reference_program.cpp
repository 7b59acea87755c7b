#include "control/common/reference_program.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace cmracd::control {

namespace {
struct Named {
  ProgramKind kind;
  const char* name;
};
constexpr Named kNames[] = {{ProgramKind::constant, "constant"}, {ProgramKind::step, "step"},
                            {ProgramKind::staircase, "staircase"}, {ProgramKind::square, "square"},
                            {ProgramKind::sine, "sine"},         {ProgramKind::prbs, "prbs"},
                            {ProgramKind::chirp, "chirp"},       {ProgramKind::ramp, "ramp"},
                            {ProgramKind::propeller, "propeller"}};
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}  // namespace

ProgramKind program_kind_from_string(const std::string& s) {
  std::string list;
  for (const auto& n : kNames) {
    if (s == n.name) return n.kind;
    list += (list.empty() ? "" : ", ") + std::string(n.name);
  }
  throw std::invalid_argument("reference program must be one of " + list + "; got '" + s + "'");
}

const char* to_string(ProgramKind k) {
  for (const auto& n : kNames)
    if (n.kind == k) return n.name;
  return "?";
}

void ReferenceProgramConfig::validate() const {
  auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(offset) || !finite(amplitude) || !finite(start_s))
    throw std::invalid_argument("reference program: offset, amplitude and start_s must be finite");
  const bool needs_period = kind == ProgramKind::staircase || kind == ProgramKind::square ||
                            kind == ProgramKind::sine || kind == ProgramKind::chirp || kind == ProgramKind::ramp;
  if (needs_period && !(period_s > 0.0)) throw std::invalid_argument("reference program: period_s must be > 0");
  if (kind == ProgramKind::staircase && (n_levels < 1 || n_levels > kMaxStaircaseLevels))
    throw std::invalid_argument("reference program: a staircase needs 1 to " + std::to_string(kMaxStaircaseLevels) +
                                " levels");
  if (kind == ProgramKind::prbs && !(hold_s > 0.0)) throw std::invalid_argument("reference program: hold_s must be > 0");
  if (kind == ProgramKind::chirp && !(f0_hz > 0.0 && f1_hz > 0.0))
    throw std::invalid_argument("reference program: chirp frequencies f0_hz, f1_hz must be > 0");
  if (kind == ProgramKind::propeller && !(propeller_k > 0.0))
    throw std::invalid_argument("reference program: propeller_k must be > 0");
}

ReferenceProgramState initial_state(const ReferenceProgramConfig& c) {
  // Mix the seed (a splitmix step) so that small seeds do not start the LFSR
  // in its sparse transient (state 1 gives thousands of mostly-low bits).
  std::uint64_t z = static_cast<std::uint64_t>(c.seed) + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  ReferenceProgramState s;
  s.lfsr = static_cast<std::uint32_t>(z & 0x7fffffffu);
  if (s.lfsr == 0) s.lfsr = 1;
  return s;
}

double program_value(const ReferenceProgramConfig& c, ReferenceProgramState& s, double t_s, double speed_rpm) {
  const double tau = t_s - c.start_s;
  switch (c.kind) {
    case ProgramKind::constant: return c.offset;
    case ProgramKind::step: return c.offset + (tau >= 0.0 ? c.amplitude : 0.0);
    case ProgramKind::staircase: {
      long i = tau < 0.0 ? 0 : static_cast<long>(std::floor(tau / c.period_s));
      if (i >= c.n_levels) i = c.n_levels - 1;
      return c.offset + c.levels[static_cast<std::size_t>(i)];
    }
    case ProgramKind::square: {
      const double phase = tau < 0.0 ? 0.0 : std::fmod(tau, c.period_s) / c.period_s;
      return c.offset + (phase < 0.5 ? c.amplitude : -c.amplitude);
    }
    case ProgramKind::sine: return c.offset + c.amplitude * std::sin(kTwoPi * (tau < 0 ? 0 : tau) / c.period_s);
    case ProgramKind::prbs: {
      const auto slot = tau < 0.0 ? 0 : static_cast<std::int64_t>(std::floor(tau / c.hold_s));
      while (s.prbs_slot < slot) {  // one LFSR step per new bit (x^31 + x^28 + 1)
        const std::uint32_t bit = ((s.lfsr >> 30) ^ (s.lfsr >> 27)) & 1u;
        s.lfsr = ((s.lfsr << 1) | bit) & 0x7fffffffu;
        s.prbs_level = bit ? 1.0 : -1.0;
        ++s.prbs_slot;
      }
      return c.offset + c.amplitude * s.prbs_level;
    }
    case ProgramKind::chirp: {
      const double x = tau < 0.0 ? 0.0 : std::fmin(tau, c.period_s);
      return c.offset + c.amplitude * std::sin(kTwoPi * (c.f0_hz * x + (c.f1_hz - c.f0_hz) * x * x / (2.0 * c.period_s)));
    }
    case ProgramKind::ramp: {
      const double x = tau < 0.0 ? 0.0 : std::fmin(tau / c.period_s, 1.0);
      return c.offset + c.amplitude * x;
    }
    case ProgramKind::propeller: return c.offset + c.propeller_k * speed_rpm * speed_rpm;
  }
  return c.offset;
}

}  // namespace cmracd::control
