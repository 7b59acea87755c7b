#pragma once
// One whole run of a validated profile, as `cmracd` does it: the bench, the
// controller and the pipeline are built at construction (configure time:
// every name resolved, every rule checked, a ConfigError on a bad profile);
// run() activates the driver, starts the CSV log (ring + writer thread) if
// asked, runs the loop on the real or the virtual clock, deactivates the
// driver (outputs to their safe values) and returns the summary. main() and
// the simulated-hour benchmark (bench/simulated_hour_bench.cpp) share it, so
// the benchmark measures the daemon's own code path.
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "config/profile.hpp"
#include "daemon/adaptation_export.hpp"
#include "daemon/bench_factory.hpp"
#include "daemon/loop_runner.hpp"
#include "daemon/output_files.hpp"
#include "daemon/run_summary.hpp"
#include "daemon/supervisor/fault_report.hpp"

namespace spdlog {
class logger;
}

namespace cmracd::daemon {

struct ProfileRunOptions {
  bool virtual_clock = true;
  std::optional<double> duration_s;     // none: until *stop
  std::string log_file;                 // empty: no log (used when log_output is null)
  // The log opened before the run (daemon/output_files.hpp); moved into the
  // writer. A pointer because run() takes the options as const.
  LogOutput* log_output = nullptr;
  // Raised (by a signal handler) to end the run: the loop's sleep is
  // interrupted and the orderly stop follows at once.
  const std::atomic<bool>* stop = nullptr;
  // The service's parts (daemon mode; all optional). `port`: the operator
  // interface's and the watchdog's end of the loop. `exports`: where the
  // tick offers the adapted state, every `save_period_ticks` (0: only on
  // request). `log`: the supervisor's events are logged as they happen
  // (daemon/event_logger.hpp) instead of only collected for the summary.
  // `on_active`: called once the HAL is active, before the first tick (READY=1).
  op::LoopPort* port = nullptr;
  AdaptationExport* exports = nullptr;
  std::int64_t save_period_ticks = 0;
  std::shared_ptr<spdlog::logger> log;
  std::function<void()> on_active;
};

struct ProfileRunResult {
  LoopStats stats;
  RunSummary summary;
  RunSummary::Extra extra;  // on the real clock extra.latency points at `latency` below
  std::uint64_t fault_ticks = 0;
  bool stopped_by_signal = false;       // options.stop was raised before the duration ended
  hal::HalStatus stop_write = hal::HalStatus::ok;  // the orderly stop's write of the safe value
  bool safe_state_confirmed = false;    // the driver confirmed the safe values at deactivate()
  std::int64_t safe_written_at_ns = 0;  // monotonic_ns() when the orderly stop wrote the safe value
  hal::CounterList hal_counters;        // the driver's counters by name, at the end
  // Final state, faults per class, events. extra.supervisor is left null:
  // point it here (after any move of the result) to have it in the summary.
  supervisor::FaultReport supervisor;
  std::unique_ptr<LatencyHistogram> latency;  // real clock only
  bool reload_accepted = false;  // the run ended for SIGHUP's new profile
};

// The HAL driver could not be activated; what() carries the driver's reason.
class ActivationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ProfileRun {
 public:
  // Throws config::ConfigError (a channel the driver lacks, a rule a part checks).
  explicit ProfileRun(const config::Profile& profile);

  // Throws ActivationError, RealtimeError (real clock: loop.realtime refused),
  // or std::runtime_error when the log file cannot be opened.
  ProfileRunResult run(const ProfileRunOptions& options);

  // The profile's controller: warm start before run(), adapted state after it.
  ControllerSlot& controller() { return *controller_; }
  const ControllerSlot* fallback() const { return fallback_.get(); }

 private:
  const config::Profile& profile_;
  Bench bench_;
  std::unique_ptr<ControllerSlot> controller_;
  std::unique_ptr<ControllerSlot> fallback_;  // supervisor.fallback, or null
  PipelineConfig pipeline_config_;
};

}  // namespace cmracd::daemon
