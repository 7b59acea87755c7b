#include "daemon/profile_run.hpp"

#include <cmath>
#include <limits>

#include "daemon/csv_log_writer.hpp"
#include "daemon/loop_clock.hpp"
#include "daemon/realtime_setup.hpp"
#include "daemon/spsc_ring.hpp"
#include "daemon/tick_pipeline.hpp"

namespace cmracd::daemon {

ProfileRun::ProfileRun(const config::Profile& profile)
    : profile_(profile),
      bench_(make_bench(profile)),
      controller_(make_controller(profile.controller)),
      pipeline_config_(make_pipeline_config(profile, *bench_.driver)) {}

ProfileRunResult ProfileRun::run(const ProfileRunOptions& options) {
  std::unique_ptr<SpscRing<TelemetryRecord>> ring;
  std::unique_ptr<CsvLogWriter> writer;
  if (!options.log_file.empty()) {
    ring = std::make_unique<SpscRing<TelemetryRecord>>(profile_.log.ring_capacity);
    const auto& n = controller_->names();
    writer = std::make_unique<CsvLogWriter>(
        options.log_file, CsvColumns{bench_.truth != nullptr, n.parameters, n.estimates, n.closed_loop_errors}, *ring);
  }
  if (bench_.driver->activate() != hal::HalStatus::ok && !bench_.driver->active())
    throw ActivationError("the HAL driver could not be activated: " + bench_.driver->activation_error());

  PipelineConfig run_config = pipeline_config_;
  // On the virtual clock there is no deadline to protect: the log ring waits
  // instead of dropping, so a tuning log is whole. The real clock drops and counts.
  run_config.lossless_log = options.virtual_clock;
  TickPipeline pipeline(run_config, *bench_.driver, *controller_, ring.get(), bench_.truth);
  if (writer) writer->start();

  const std::int64_t ticks = options.duration_s
                                 ? static_cast<std::int64_t>(std::llround(*options.duration_s / profile_.period_s))
                                 : std::numeric_limits<std::int64_t>::max();
  VirtualClock virtual_clock;
  RealClock real_clock;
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
      throw;
    }
  }
  result.stats = run_loop(pipeline, clock, profile_.period_s, ticks, options.stop, result.latency.get());
  bench_.driver->deactivate();
  if (writer) writer->stop();

  const double simulated_s = static_cast<double>(result.stats.ticks) * profile_.period_s;
  pipeline.summary().finish(simulated_s);
  result.summary = pipeline.summary();
  result.extra.dropped_records = ring ? ring->dropped() : 0;
  result.extra.wall_time_s = result.stats.wall_time_s;
  result.extra.simulated_s = simulated_s;
  result.fault_ticks = pipeline.fault_ticks();
  result.extra.latency = result.latency.get();
  result.extra.overruns = result.stats.overruns;
  return result;
}

}  // namespace cmracd::daemon
