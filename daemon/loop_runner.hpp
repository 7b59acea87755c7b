#pragma once
// Runs the tick pipeline on a clock: tick k is due at start + k * period
// (absolute deadlines, so a late tick does not shift the ones after it).
// Overrun policy (docs/supervisor.md, "Timing"): a tick that wakes a period
// or more late skips the deadlines it missed — it runs as the latest tick
// whose deadline has passed, told how many it skipped — instead of running
// them back-to-back at their nominal times. With the real clock it measures
// wake-up latency (woke - deadline); with the virtual clock it never sleeps,
// on the same code path.
#include <atomic>
#include <cstdint>

#include "daemon/latency_histogram.hpp"
#include "daemon/loop_clock.hpp"
#include "daemon/tick_pipeline.hpp"

namespace cmracd::daemon {

struct LoopStats {
  std::int64_t ticks = 0;             // ticks run
  std::int64_t skipped_ticks = 0;     // deadlines missed and skipped (not run)
  std::int64_t next_tick = 0;         // the number the next tick would have had (the stop's)
  double wall_time_s = 0.0;
  std::int64_t max_latency_ns = 0;    // worst wake-up latency (real clock)
  double mean_latency_ns = 0.0;
  std::int64_t overruns = 0;          // ticks that woke a period or more late (each skipped >= 1 deadline)
};

// Runs until tick number `ticks` is reached (skipped ticks count towards it:
// a run lasts its duration) or *stop becomes true. `latency`, when given,
// receives every tick's wake-up latency (woke - deadline).
LoopStats run_loop(TickPipeline& pipeline, LoopClock& clock, double period_s, std::int64_t ticks,
                   const std::atomic<bool>* stop, LatencyHistogram* latency = nullptr);

}  // namespace cmracd::daemon
