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
#include "daemon/command_line.hpp"
#include "daemon/profile_run.hpp"

#ifndef CMRACD_VERSION
#define CMRACD_VERSION "unknown"
#endif

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

int run(const cmracd::daemon::CommandLine& cli) {
  using namespace cmracd;
  const config::Profile profile = config::load_profile(cli.config_file, cli.overrides);
  daemon::ProfileRun run(profile);  // builds and checks every part before anything starts
  if (cli.check_config) {
    std::cout << config::describe(profile);
    std::cout << "# configuration is valid\n";
    return 0;
  }
  // Opened before the run: an unwritable path fails now, not after an hour on the bench.
  std::ofstream summary_out;
  if (!cli.summary_file.empty()) {
    summary_out.open(cli.summary_file);
    if (!summary_out) {
      std::cerr << "cmracd: cannot write the summary to '" << cli.summary_file << "'\n";
      return 1;
    }
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  daemon::ProfileRunOptions options;
  options.virtual_clock = cli.virtual_clock;
  options.duration_s = cli.duration_s;
  options.log_file = cli.log_file;
  options.stop = &g_stop;
  // An ActivationError or RealtimeError reaches main's handler: its message, exit code 1.
  daemon::ProfileRunResult r = run.run(options);
  r.extra.supervisor = &r.supervisor;

  std::cout << "cmracd: profile " << profile.name << ", " << (cli.virtual_clock ? "virtual" : "real") << " clock\n"
            << r.summary.to_text(r.extra);
  if (summary_out.is_open()) {
    summary_out << r.summary.to_json(r.extra);
    if (!summary_out.flush()) {
      std::cerr << "cmracd: writing the summary to '" << cli.summary_file << "' failed\n";
      return 1;
    }
  }
  // A run that went through a fault never exits 0 (docs/supervisor.md, "Exit codes").
  return r.supervisor.went_wrong() ? 3 : 0;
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
