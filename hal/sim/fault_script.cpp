#include "hal/sim/fault_script.hpp"

#include <cmath>

#include "hal/config_error.hpp"
#include "hal/sim/parameter_schedule.hpp"

namespace cmracd::hal::sim {

const char* to_string(FaultKind k) {
  switch (k) {
    case FaultKind::nan: return "nan";
    case FaultKind::stuck: return "stuck";
    case FaultKind::dropout: return "dropout";
    case FaultKind::out_of_range: return "out_of_range";
    case FaultKind::write_error: return "write_error";
    case FaultKind::actuator_stuck: return "actuator_stuck";
    case FaultKind::spike: return "spike";
    case FaultKind::read_error: return "read_error";
    case FaultKind::estop: return "estop";
    case FaultKind::stall: return "stall";
  }
  return "?";
}

FaultScript::FaultScript(const std::vector<FaultEvent>& events, double period_s, const std::string& field) {
  if (events.size() > kMaxFaultEvents)
    reject(field, "at most " + std::to_string(kMaxFaultEvents) + " events, got " + std::to_string(events.size()));
  for (std::size_t i = 0; i < events.size(); ++i) {
    const FaultEvent& e = events[i];
    const std::string f = field + "[" + std::to_string(i) + "]";
    require_non_negative(f + ".start_s", e.start_s);
    if (!(e.duration_s > 0.0)) reject(f + ".duration_s", "must be > 0 (inf = until the end)", e.duration_s);
    if (e.kind == FaultKind::out_of_range || e.kind == FaultKind::spike) require_finite(f + ".value", e.value);
    if (e.kind == FaultKind::stall && !(e.value > 0.0 && e.value <= 60.0))
      reject(f + ".value", "a stall lasts (0, 60] seconds", e.value);
    if (e.kind == FaultKind::stuck && std::isinf(e.value))
      reject(f + ".value", "must be finite, or NaN to hold the sample at the fault's start", e.value);
    events_[i] = e;
    start_[i] = tick_at_or_after(e.start_s, period_s);
    end_[i] = std::isinf(e.duration_s) ? std::numeric_limits<std::int64_t>::max()
                                       : tick_at_or_after(e.start_s + e.duration_s, period_s);
    if (end_[i] <= start_[i]) end_[i] = start_[i] + 1;  // a fault shorter than a tick still lasts one
  }
  count_ = events.size();
}

ActiveFaults FaultScript::active(std::int64_t tick) const {
  ActiveFaults a;
  for (std::size_t i = 0; i < count_; ++i) {
    if (tick < start_[i] || tick >= end_[i]) continue;
    const FaultEvent& e = events_[i];
    a.mask |= fault_bit(e.kind);
    if (e.kind == FaultKind::stuck) a.stuck_value = e.value;
    if (e.kind == FaultKind::out_of_range) a.out_of_range_value = e.value;
    if (e.kind == FaultKind::spike) a.spike_value += e.value;
    if (e.kind == FaultKind::stall && tick == start_[i]) {
      a.stall_s += e.value;
      a.stall_starts = true;
    }
  }
  return a;
}

}  // namespace cmracd::hal::sim
