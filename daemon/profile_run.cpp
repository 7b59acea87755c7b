#include "daemon/profile_run.hpp"

#include <cmath>
#include <limits>

#include "daemon/command_line.hpp"
#include "daemon/csv_log_writer.hpp"
#include "daemon/event_logger.hpp"
#include "daemon/loop_clock.hpp"
#include "daemon/realtime_setup.hpp"
#include "daemon/spsc_ring.hpp"
#include "daemon/stop_signals.hpp"
#include "daemon/tick_pipeline.hpp"

namespace cmracd::daemon {

namespace {
constexpr std::size_t kEventRingCapacity = 4096;
constexpr double kStopLogWaitS = 0.05;    // room for the stop's row in a full log ring
constexpr double kLogFlushTimeoutS = 0.05; // what is left for the writer to flush at the stop
}

ProfileRun::ProfileRun(const config::Profile& profile)
    : profile_(profile),
      bench_(make_bench(profile)),
      controller_(make_controller(profile.controller)),
      fallback_(profile.supervisor.fallback ? make_controller(*profile.supervisor.fallback) : nullptr),
      pipeline_config_(make_pipeline_config(profile, *bench_.driver)) {
  // Build the pipeline once now (its supervisor too), so that a rule they check fails at configure time.
  (void)TickPipeline(pipeline_config_, *bench_.driver, *controller_, fallback_.get(), nullptr, nullptr, nullptr);
}

ProfileRunResult ProfileRun::run(const ProfileRunOptions& options) {
  std::unique_ptr<SpscRing<TelemetryRecord>> ring;
  std::unique_ptr<CsvLogWriter> writer;
  const bool have_log = (options.log_output && options.log_output->is_open()) || !options.log_file.empty();
  if (have_log) {
    ring = std::make_unique<SpscRing<TelemetryRecord>>(profile_.log.ring_capacity);
    const auto& n = controller_->names();
    CsvColumns columns{bench_.truth != nullptr, n.parameters, n.estimates, n.closed_loop_errors};
    writer = options.log_output && options.log_output->is_open()
                 ? std::make_unique<CsvLogWriter>(std::move(*options.log_output), std::move(columns), *ring)
                 : std::make_unique<CsvLogWriter>(options.log_file, std::move(columns), *ring);
    // A stalled pipe must not hold the stop past a period (+ 100 ms) on the real clock.
    writer->set_flush_timeout(kLogFlushTimeoutS);
  }
  if (bench_.driver->activate() != hal::HalStatus::ok && !bench_.driver->active())
    throw ActivationError("the HAL driver could not be activated: " + bench_.driver->activation_error());

  PipelineConfig run_config = pipeline_config_;
  // On the virtual clock there is no deadline to protect: the log ring waits
  // instead of dropping, so a tuning log is whole. The real clock drops and counts.
  run_config.lossless_log = options.virtual_clock;
  run_config.stop = options.stop;
  // Supervisor events: drained into the summary after the run (a full ring drops and counts).
  SpscRing<supervisor::Event> events(kEventRingCapacity);
  TickPipeline pipeline(run_config, *bench_.driver, *controller_, fallback_.get(), ring.get(), &events, bench_.truth);
  pipeline.attach_operator(options.port, options.exports, options.save_period_ticks);
  std::unique_ptr<EventLogger> event_logger;
  if (options.log) event_logger = std::make_unique<EventLogger>(events, options.log);
  // The writer thread blocks the stop signals (it inherits the mask): they
  // reach the loop thread, whose sleep they interrupt (stop_signals.hpp).
  StopSignals::block();
  if (writer) writer->start();
  StopSignals::unblock();
  if (event_logger) event_logger->start();
  if (options.on_active) options.on_active();

  const std::int64_t ticks = options.duration_s ? duration_ticks(*options.duration_s, profile_.period_s)
                                                 : std::numeric_limits<std::int64_t>::max();
  VirtualClock virtual_clock;
  RealClock real_clock(options.stop);
  LoopClock& clock = options.virtual_clock ? static_cast<LoopClock&>(virtual_clock) : real_clock;
  ProfileRunResult result;
  RealtimeSession realtime;  // held until the loop has ended
  if (!options.virtual_clock) {
    result.latency = std::make_unique<LatencyHistogram>();  // before the loop: the tick allocates nothing
    try {
      realtime = apply_realtime(profile_.realtime);  // after the writer thread started: it keeps the normal scheduler
    } catch (const RealtimeError&) {
      bench_.driver->deactivate();
      if (writer) writer->stop();
      if (event_logger) event_logger->stop();
      throw;
    }
  }
  result.stats = run_loop(pipeline, clock, profile_.period_s, ticks, options.stop, result.latency.get());
  if (run_config.supervisor.stop_ramp && !pipeline.end_requested()) {
    // The stop's ramp (supervisor.stop: ramp), tick by tick on the same
    // clock, bounded by the time the whole output range takes at the rate.
    const auto period_ns = static_cast<std::int64_t>(std::llround(profile_.period_s * 1e9));
    const double range = run_config.output.u_max - run_config.output.u_min;
    const std::int64_t most = 2 + static_cast<std::int64_t>(std::ceil(range / pipeline.supervisor().ramp_rate() / profile_.period_s));
    std::int64_t deadline = clock.now_ns();
    for (std::int64_t n = 0; n < most; ++n) {
      deadline += period_ns;
      (void)clock.sleep_until(deadline);
      if (pipeline.ramp_to_safe(result.stats.next_tick++)) break;
    }
  }
  // The orderly stop, however the loop ended: the safe value written and
  // logged, the driver's confirmation of it, then the log flushed and closed.
  result.stopped_by_signal = options.stop && options.stop->load();
  result.reload_accepted = pipeline.end_requested();
  result.supervisor.final_state = pipeline.supervisor().state();  // what the run ended in, before the stop disarms
  result.stop_write = pipeline.stop(result.stats.next_tick, kStopLogWaitS);
  result.safe_written_at_ns = pipeline.stop_written_at_ns();
  result.safe_state_confirmed = bench_.driver->deactivate();
  if (writer) {
    writer->stop();
    result.extra.log = writer->outcome();
  }
  bench_.driver->describe_counters(result.hal_counters);

  // The loop's time: the ticks run and the deadlines it skipped.
  const double simulated_s = static_cast<double>(result.stats.next_tick) * profile_.period_s;
  pipeline.summary().finish(simulated_s);
  result.summary = pipeline.summary();
  result.extra.dropped_records = ring ? ring->dropped() : 0;
  result.extra.wall_time_s = result.stats.wall_time_s;
  result.extra.simulated_s = simulated_s;
  result.fault_ticks = pipeline.fault_ticks();
  result.extra.latency = result.latency.get();
  result.extra.overruns = result.stats.overruns;
  const supervisor::Supervisor& sup = pipeline.supervisor();
  result.supervisor.tally = sup.tally();
  result.supervisor.active_at_end = sup.active_faults();
  result.supervisor.missed_deadlines = result.stats.skipped_ticks;
  if (event_logger) {
    event_logger->stop();  // logs what is left in the ring
    result.supervisor.events = event_logger->take_events();
  }
  supervisor::Event e;
  while (events.try_pop(e)) result.supervisor.events.push_back(e);
  result.supervisor.events_dropped = events.dropped();
  return result;
}

}  // namespace cmracd::daemon
