#pragma once
// CLOCK_MONOTONIC in nanoseconds. Async-signal-safe (clock_gettime is, by
// POSIX), so a signal handler and the loop thread can stamp the same clock:
// the stop's latency is measured from the signal's arrival to the safe write.
#include <cstdint>
#include <ctime>

namespace cmracd::daemon {

inline std::int64_t monotonic_ns() {
  timespec ts{};
  (void)clock_gettime(CLOCK_MONOTONIC, &ts);  // cannot fail for CLOCK_MONOTONIC with a valid pointer
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

}  // namespace cmracd::daemon
