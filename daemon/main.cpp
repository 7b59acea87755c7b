// cmracd: runs one profile's loop on the real or the virtual clock
// (DESIGN.md "Command line", "Exit codes": 0 done, 2 bad configuration or
// arguments, 1 runtime failure; faults during a run are states, not crashes).
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "config/config_error.hpp"
#include "config/profile.hpp"
#include "daemon/bench_factory.hpp"
#include "daemon/command_line.hpp"
#include "daemon/csv_log_writer.hpp"
#include "daemon/loop_runner.hpp"

#ifndef CMRACD_VERSION
#define CMRACD_VERSION "unknown"
#endif

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

int run(const cmracd::daemon::CommandLine& cli) {
  using namespace cmracd;
  const config::Profile profile = config::load_profile(cli.config_file, cli.overrides);
  daemon::Bench bench = daemon::make_bench(profile);
  auto controller = daemon::make_controller(profile.controller);
  const daemon::PipelineConfig pipeline_config = daemon::make_pipeline_config(profile, *bench.driver);
  if (cli.check_config) {
    std::cout << config::describe(profile);
    std::cout << "# configuration is valid\n";
    return 0;
  }

  std::unique_ptr<daemon::SpscRing<daemon::TelemetryRecord>> ring;
  std::unique_ptr<daemon::CsvLogWriter> writer;
  if (!cli.log_file.empty()) {
    ring = std::make_unique<daemon::SpscRing<daemon::TelemetryRecord>>(profile.log.ring_capacity);
    const auto& n = controller->names();
    writer = std::make_unique<daemon::CsvLogWriter>(
        cli.log_file, daemon::CsvColumns{bench.truth != nullptr, n.parameters, n.estimates, n.closed_loop_errors}, *ring);
  }
  if (bench.driver->activate() != hal::HalStatus::ok && !bench.driver->active()) {
    std::cerr << "cmracd: the HAL driver could not be activated: " << bench.driver->activation_error() << "\n";
    return 1;
  }
  daemon::PipelineConfig run_config = pipeline_config;
  run_config.lossless_log = cli.virtual_clock;
  daemon::TickPipeline pipeline(run_config, *bench.driver, *controller, ring.get(), bench.truth);
  if (writer) writer->start();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  const std::int64_t ticks = cli.duration_s ? static_cast<std::int64_t>(std::llround(*cli.duration_s / profile.period_s))
                                            : std::numeric_limits<std::int64_t>::max();
  daemon::VirtualClock virtual_clock;
  daemon::RealClock real_clock;
  daemon::LoopClock& clock = cli.virtual_clock ? static_cast<daemon::LoopClock&>(virtual_clock) : real_clock;
  const daemon::LoopStats stats = daemon::run_loop(pipeline, clock, profile.period_s, ticks, &g_stop);
  bench.driver->deactivate();
  if (writer) writer->stop();

  pipeline.summary().finish(static_cast<double>(stats.ticks) * profile.period_s);
  daemon::RunSummary::Extra extra;
  extra.dropped_records = ring ? ring->dropped() : 0;
  extra.wall_time_s = stats.wall_time_s;
  extra.simulated_s = static_cast<double>(stats.ticks) * profile.period_s;
  std::cout << "cmracd: profile " << profile.name << ", " << (cli.virtual_clock ? "virtual" : "real") << " clock\n"
            << pipeline.summary().to_text(extra);
  if (pipeline.fault_ticks() > 0) std::cout << "measurement faults: " << pipeline.fault_ticks() << " ticks at the safe value\n";
  if (!cli.virtual_clock)
    std::cout << "wake-up latency: mean " << stats.mean_latency_ns / 1000.0 << " us, max " << static_cast<double>(stats.max_latency_ns) / 1000.0
              << " us, overruns " << stats.overruns << "\n";
  if (!cli.summary_file.empty()) {
    std::ofstream out(cli.summary_file);
    if (!out) {
      std::cerr << "cmracd: cannot write the summary to '" << cli.summary_file << "'\n";
      return 1;
    }
    out << pipeline.summary().to_json(extra);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace cmracd;
  try {
    const daemon::CommandLine cli = daemon::parse_command_line(argc, argv);
    if (cli.help) {
      std::cout << daemon::usage_text();
      return 0;
    }
    if (cli.version) {
      std::cout << "cmracd " << CMRACD_VERSION << "\n";
      return 0;
    }
    return run(cli);
  } catch (const daemon::UsageError& e) {
    std::cerr << "cmracd: " << e.what() << "\n" << daemon::usage_text();
    return 2;
  } catch (const config::ConfigError& e) {
    std::cerr << "cmracd: configuration error: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "cmracd: configuration error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cmracd: " << e.what() << "\n";
    return 1;
  }
}
