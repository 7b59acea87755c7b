// One simulated hour of each sim profile on the virtual clock, through the
// daemon's own code path (daemon::ProfileRun: the same bench, controller,
// pipeline, SPSC ring and CSV writer thread as `cmracd --clock virtual`).
// Wall time per hour is the figure (UseRealTime); the water brake's log is
// decimated to 100 Hz as in issue 4's acceptance, and also timed without a
// log to show what the CSV formatting costs.
//
//   build/bench/bench/simulated_hour_bench
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>
#include <vector>

#include "config/profile.hpp"
#include "daemon/profile_run.hpp"

namespace {

void simulated_hour(benchmark::State& state, const char* profile_file, std::vector<std::string> overrides,
                    bool with_log) {
  const std::string path = std::string(CMRACD_PROFILES_DIR) + "/" + profile_file;
  const cmracd::config::Profile profile = cmracd::config::load_profile(path, overrides);
  const std::string log = "/tmp/cmracd_simulated_hour_bench.csv";
  double ticks = 0.0;
  for (auto _ : state) {
    cmracd::daemon::ProfileRun run(profile);  // a fresh plant, controller and log each hour
    cmracd::daemon::ProfileRunOptions options;
    options.virtual_clock = true;
    options.duration_s = 3600.0;
    if (with_log) options.log_file = log;
    const auto r = run.run(options);
    ticks += static_cast<double>(r.stats.ticks);
    benchmark::DoNotOptimize(r.summary.rms_error());
  }
  if (with_log) std::remove(log.c_str());
  state.counters["ticks_per_s"] = benchmark::Counter(ticks, benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK_CAPTURE(simulated_hour, air_heater_4Hz_log, "air_heater_sim.yaml", {}, true)
    ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
BENCHMARK_CAPTURE(simulated_hour, water_brake_1kHz_log_100Hz, "water_brake_sim.yaml", {"log.decimation=10"}, true)
    ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK_CAPTURE(simulated_hour, water_brake_1kHz_no_log, "water_brake_sim.yaml", {}, false)
    ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK_CAPTURE(simulated_hour, water_brake_gain_change_1kHz_log_100Hz, "water_brake_sim_gain_change.yaml",
                  {"log.decimation=10"}, true)
    ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
