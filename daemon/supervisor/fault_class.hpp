#pragma once
// The fault classes the supervisor detects (docs/supervisor.md, "Detectors").
// One bit each, so a tick's active faults are one integer in the log
// (`active_faults`); the numbering is part of the log format: append only.
#include <cstdint>

namespace cmracd::daemon::supervisor {

enum class FaultClass : std::uint8_t {
  measurement_lost,          // y non-finite, failed, never sampled, or stale past stale_timeout_s
  measurement_range,         // y outside the channel's range by more than the margin
  measurement_rate,          // y changed faster than the physical limit
  measurement_stuck,         // y frozen (variance below a floor) while the actuator moved
  control_nonfinite,         // command or a controller parameter not finite
  control_pinned,            // parameters held at their projection bounds too long
  control_identifier,        // identifier updates refused by its guard too long (covariance unhealthy)
  control_tracking,          // |y - y_m| beyond its band too long
  control_latch,             // actuator at a rail too long while the error does not shrink
  timing_overrun,            // consecutive overruns, or too many in a window
  hal_read,                  // the driver's read failed, or its link is down / bus-off
  hal_write,                 // the driver refused the actuator write
  operator_estop,            // the e-stop input is active (or unreadable)
  plant_limit,               // a plant limit on an input channel was exceeded
};

inline constexpr int kFaultClassCount = 14;

inline constexpr std::uint32_t bit(FaultClass c) { return 1u << static_cast<unsigned>(c); }

const char* to_string(FaultClass c);

// Control faults are the only ones a fallback controller may answer: the
// plant is still measured and the actuator still obeys.
inline constexpr bool is_control_fault(FaultClass c) {
  return c == FaultClass::control_nonfinite || c == FaultClass::control_pinned ||
         c == FaultClass::control_identifier || c == FaultClass::control_tracking || c == FaultClass::control_latch;
}

}  // namespace cmracd::daemon::supervisor
