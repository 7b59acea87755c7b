#pragma once
// The supervisor's part of the run summary: the final state, per fault
// class how often it was raised, when first and for how many ticks, and the
// events drained from the ring after the run (text and JSON). Built after
// the loop, off the tick path; allocation is fine here.
#include <cstdint>
#include <string>
#include <vector>

#include "daemon/supervisor/supervisor_event.hpp"

namespace cmracd::daemon::supervisor {

struct FaultReport {
  State final_state = State::init;
  FaultTally tally{};
  std::uint32_t active_at_end = 0;
  std::vector<Event> events;
  std::uint64_t events_dropped = 0;  // the event ring was full
  std::int64_t missed_deadlines = 0;
  // How the run ended: "duration" (it ran its time) or the signal's name.
  std::string ended_by = "duration";
  bool safe_state_confirmed = false;  // the driver confirmed the safe value at the stop
  // Stopped by a signal: from its arrival to the write of the safe value (the
  // stop's own latency, without the log's flush and the process's exit); < 0 if not.
  double stop_latency_s = -1.0;

  // A run with any fault raised, or ending in FAULT, went wrong (exit code 3).
  bool went_wrong() const { return tally.total_raised() > 0 || final_state == State::fault; }

  std::string to_json() const;  // the value of the summary's "supervisor" key
  std::string to_text() const;  // lines for the printed summary
};

}  // namespace cmracd::daemon::supervisor
