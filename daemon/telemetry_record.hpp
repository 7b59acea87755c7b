#pragma once
// One tick as the log sees it (DESIGN.md "Log"): fixed size and trivially
// copyable, so the tick pushes it into the SPSC ring without allocating.
#include <array>
#include <cstdint>
#include <limits>

#include "control/common/controller_io.hpp"

namespace cmracd::daemon {

struct TelemetryRecord {
  double t_s = 0.0;
  double r = 0.0;   // reference after the prefilter, engineering units
  double ym = 0.0;  // reference-model output
  double y = 0.0;   // measured output
  double u = 0.0;   // value applied to the actuator
  double y_true = std::numeric_limits<double>::quiet_NaN();  // sim only: the true plant output
  double u_command = 0.0;  // controller command before the output chain
  double e_c = 0.0;
  double e_i = 0.0;
  double adaptation_error = 0.0;
  std::array<double, control::kMaxTelemetryParameters> theta{};
  std::array<double, control::kMaxTelemetryParameters> estimates{};
  std::array<double, control::kMaxTelemetryParameters> closed_loop_errors{};
  std::uint32_t control_flags = 0;
  std::uint32_t supervisor_state = 0;  // supervisor::State (docs/supervisor.md)
  std::uint32_t active_faults = 0;     // one bit per supervisor::FaultClass
  bool saturated = false;
  bool rate_limited = false;
};

inline void fill_from_controller(TelemetryRecord& rec, const control::ControlTelemetry& c) {
  rec.ym = c.ym;
  rec.u_command = c.u;
  rec.e_c = c.e_c;
  rec.e_i = c.e_i;
  rec.adaptation_error = c.adaptation_error;
  rec.theta = c.theta;
  rec.estimates = c.estimates;
  rec.closed_loop_errors = c.closed_loop_errors;
  rec.control_flags = c.flags;
}

}  // namespace cmracd::daemon
