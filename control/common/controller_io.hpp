#pragma once
// What every controller takes and shows each tick. One call per tick:
//   u(t) = step(state, {r(t), y(t), u_applied(t-1), limited(t-1), adapt})
// The controller is told the value actually applied last tick (after
// saturation and rate limit, DESIGN.md), so its filters and adaptive laws
// see the truth and can freeze while the actuator was limited.
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace cmracd::control {

struct ControlInput {
  double r = 0.0;                  // reference at t (after any prefilter), engineering units
  double y = 0.0;                  // measured plant output at t, engineering units
  double u_applied_prev = 0.0;     // actuator value applied over (t-1, t]
  bool actuator_limited_prev = false;  // that value was saturated or rate-limited
  bool adaptation_enabled = true;  // false: hold parameters (operator freeze command)
  // false: hold the identifier's estimates too (the operator's Freeze). The
  // second-order CMRAC holds them whenever adaptation is off; the first
  // order identifies on through the supervisor's short holds (refill,
  // blend) and stops only for this.
  bool identification_enabled = true;
};

// A tick whose y, r or applied value is not finite would poison every filter
// and estimate for good: each law ignores it (kInputRejected) and repeats its
// last command.
inline bool inputs_finite(const ControlInput& in) {
  return std::isfinite(in.y) && std::isfinite(in.r) && std::isfinite(in.u_applied_prev);
}

// Why adaptation did not run, or what a robust modification did, this tick.
enum ControlFlag : std::uint32_t {
  kFrozenExternal = 1u << 0,    // operator freeze
  kFrozenSaturation = 1u << 1,  // actuator limited last tick
  kFrozenExcitation = 1u << 2,  // identifier reports lost excitation
  kInDeadZone = 1u << 3,        // |error| inside the dead zone (seed eq. 2.52)
  kProjected = 1u << 4,         // a parameter was held at its bound
  kIdentifierSkipped = 1u << 5, // identifier update rejected or guarded
  kIndirectSkipped = 1u << 6,   // CMRAC: estimates unusable (e.g. b^ at its bound), direct part only
  kInputRejected = 1u << 7,     // y, r or u_applied not finite: tick ignored, state held, last command repeated
  kPlantChangeDetected = 1u << 8,  // the identifier's change detector alarmed: P increased (ident/change_detector.hpp)
};

// CMRAC's indirect (certainty-equivalence) step this tick: taken, skipped and
// why, or not due (no update this tick, or no indirect step in this law). The
// run summary counts them (issue 10: a step skipped on every tick was silent).
enum class IndirectStep : std::uint8_t {
  not_due = 0,          // no adaptation update this tick, frozen, or not a CMRAC
  taken,                // the step was applied
  skipped_warmup,       // the identifier has not yet made enough updates
  skipped_untrusted,    // the identifier's trust measure is below its threshold (ident/)
  skipped_at_bound,     // an estimate sits on the admissible set's boundary
  skipped_outside,      // the certainty-equivalence parameters contradict the known bounds
  skipped_nonfinite,    // the estimates or the step are not finite (e.g. k^_p = 0)
};
inline constexpr int kIndirectStepKinds = 7;

inline const char* to_string(IndirectStep s) {
  switch (s) {
    case IndirectStep::not_due: return "not_due";
    case IndirectStep::taken: return "taken";
    case IndirectStep::skipped_warmup: return "skipped_warmup";
    case IndirectStep::skipped_untrusted: return "skipped_untrusted";
    case IndirectStep::skipped_at_bound: return "skipped_at_bound";
    case IndirectStep::skipped_outside: return "skipped_outside";
    case IndirectStep::skipped_nonfinite: return "skipped_nonfinite";
  }
  return "?";
}

inline constexpr int kMaxTelemetryParameters = 6;

// A fixed-size snapshot of one tick for telemetry: no allocation, copyable.
struct ControlTelemetry {
  double u = 0.0;    // command before the output chain
  double ym = 0.0;   // reference-model output
  double e_c = 0.0;  // control error y - y_m (seed eq. 2.18)
  double e_i = 0.0;  // identification error y_i - y (seed eq. 2.19); 0 without identifier
  double adaptation_error = 0.0;  // the error the adaptive law used (e_c, or the augmented error)
  std::array<double, kMaxTelemetryParameters> theta{};               // controller parameters
  std::array<double, kMaxTelemetryParameters> estimates{};           // identifier estimates
  std::array<double, kMaxTelemetryParameters> closed_loop_errors{};  // e_theta, e_k, ... (seed eq. 2.20-2.21, 2.32-2.35)
  std::uint8_t n_theta = 0;
  std::uint8_t n_estimates = 0;
  std::uint8_t n_closed_loop_errors = 0;
  std::uint32_t flags = 0;
  IndirectStep indirect = IndirectStep::not_due;  // set by CMRAC laws on each update tick
};

// The log's column names for ControlTelemetry's arrays, in their order: each
// law names its own (Law::telemetry_columns()), so that the daemon's log and
// the law cannot disagree on what theta[i] is. Built at configure time only.
struct TelemetryColumns {
  std::vector<std::string> parameters;
  std::vector<std::string> estimates;
  std::vector<std::string> closed_loop_errors;
};

}  // namespace cmracd::control
