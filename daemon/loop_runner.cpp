#include "daemon/loop_runner.hpp"

#include <chrono>
#include <cmath>

#include "daemon/monotonic_ns.hpp"

namespace cmracd::daemon {

LoopStats run_loop(TickPipeline& pipeline, LoopClock& clock, double period_s, std::int64_t ticks,
                   const std::atomic<bool>* stop, LatencyHistogram* histogram) {
  LoopStats st;
  const auto wall_start = std::chrono::steady_clock::now();
  const auto period_ns = static_cast<std::int64_t>(std::llround(period_s * 1e9));
  std::int64_t start_ns = clock.now_ns() + period_ns;  // first tick one period from now
  double latency_sum = 0.0;
  op::TimingFigures timing;
  timing.period_s = period_s;
  std::int64_t k = 0;
  while (k < ticks) {
    if (stop && stop->load(std::memory_order_relaxed)) break;
    const std::int64_t deadline = start_ns + k * period_ns;
    const std::int64_t woke = clock.sleep_until(deadline);
    if (stop && stop->load(std::memory_order_relaxed)) break;  // woken by the stop: no tick, the orderly stop now
    // The loop's time begins when its first tick really ran: a late first
    // wake-up (page faults of a cold start) moves the start, it misses no deadline.
    if (k == 0 && woke > deadline + period_ns) start_ns = woke;
    const std::int64_t latency = woke - (start_ns + k * period_ns);
    latency_sum += static_cast<double>(latency);
    if (latency > st.max_latency_ns) st.max_latency_ns = latency;
    if (histogram) histogram->add(latency);
    // Skip the deadlines that passed while we were late; never past the run's end.
    std::int64_t missed = latency >= period_ns ? latency / period_ns : 0;
    if (missed > ticks - 1 - k) missed = ticks - 1 - k;
    if (missed > 0) {
      ++st.overruns;
      st.skipped_ticks += missed;
      k += missed;
    }
    if (pipeline.has_operator()) {
      // The operator interface's figures: this tick's latency and run time.
      const std::int64_t began = monotonic_ns();
      pipeline.tick(k, missed);
      const std::int64_t work = monotonic_ns() - began;
      timing.last_latency_ns = latency;
      timing.max_latency_ns = st.max_latency_ns;
      timing.mean_latency_ns = latency_sum / static_cast<double>(st.ticks + 1);
      timing.overruns = st.overruns;
      timing.skipped_ticks = st.skipped_ticks;
      timing.last_tick_work_ns = work;
      if (work > timing.max_tick_work_ns) timing.max_tick_work_ns = work;
      pipeline.publish_status(timing);
    } else {
      pipeline.tick(k, missed);
    }
    ++st.ticks;
    ++k;
    if (pipeline.end_requested()) break;  // an accepted reload: the orderly stop, then the new profile
  }
  st.next_tick = k;
  st.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  st.mean_latency_ns = st.ticks ? latency_sum / static_cast<double>(st.ticks) : 0.0;
  return st;
}

}  // namespace cmracd::daemon
