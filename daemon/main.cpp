// cmracd: runs one profile's loop on the real or the virtual clock
// (DESIGN.md "Command line"; the exit codes in daemon/exit_code.hpp; faults
// during a run are states, not crashes; signals end it the orderly way of
// daemon/stop_signals.hpp).
#include <cmath>
#include <cstdio>
#include <iostream>

#include "config/config_error.hpp"
#include "config/profile.hpp"
#include "daemon/command_line.hpp"
#include "daemon/exit_code.hpp"
#include "daemon/output_files.hpp"
#include "daemon/profile_run.hpp"
#include "daemon/stop_signals.hpp"

#ifndef CMRACD_VERSION
#define CMRACD_VERSION "unknown"
#endif

namespace {

int run(const cmracd::daemon::CommandLine& cli) {
  using namespace cmracd;
  // The daemon's own checks (channels against the driver, the supervisor's
  // bindings) run inside the loader, so that their errors are blamed on the
  // --set that caused them as the loader's are.
  const config::Profile profile = config::load_profile(cli.config_file, cli.overrides,
                                                       [](const config::Profile& p) { const daemon::ProfileRun check(p); });
  daemon::check_duration(cli, profile.period_s);
  daemon::ProfileRun run(profile);  // builds and checks every part before anything starts
  if (cli.check_config) {
    std::cout << config::describe(profile);
    std::cout << "# configuration is valid\n";
    return 0;
  }
  // Opened before the run: an unwritable path or one file for both fails now,
  // not after an hour on the bench; the summary file appears whole or not at all.
  daemon::OutputFiles outputs = daemon::open_output_files(cli.log_file, cli.summary_file);
  daemon::ProfileRunOptions options;
  options.virtual_clock = cli.virtual_clock;
  options.duration_s = cli.duration_s;
  options.log_output = &outputs.log;
  options.stop = &daemon::StopSignals::flag();
  // An ActivationError or RealtimeError reaches main's handler: its message, exit code 1.
  daemon::ProfileRunResult r = run.run(options);
  const int signo = daemon::StopSignals::received();
  r.supervisor.ended_by = r.stopped_by_signal && signo ? daemon::StopSignals::name(signo) : "duration";
  r.supervisor.safe_state_confirmed = r.safe_state_confirmed;
  if (r.stopped_by_signal && signo)
    r.supervisor.stop_latency_s = 1e-9 * static_cast<double>(r.safe_written_at_ns - daemon::StopSignals::received_at_ns());
  r.extra.supervisor = &r.supervisor;
  r.extra.hal_counters = &r.hal_counters;

  daemon::RunOutcome outcome;
  outcome.faults = r.supervisor.went_wrong();
  outcome.safe_state_confirmed = r.safe_state_confirmed;
  const bool by_signal = r.stopped_by_signal && signo;
  outcome.data_lost = r.extra.dropped_records > 0 || (by_signal && daemon::StopSignals::is_output_failure(signo)) ||
                      (r.extra.log && (r.extra.log->rows_lost > 0 || r.extra.log->failed()));
  outcome.unexpected_signal = by_signal && !daemon::StopSignals::is_request(signo);

  std::cout << "cmracd: profile " << profile.name << ", " << (cli.virtual_clock ? "virtual" : "real") << " clock\n"
            << r.summary.to_text(r.extra);
  if (r.extra.log && r.extra.log->failed()) std::cerr << "cmracd: the log failed: " << r.extra.log->error << "\n";
  if (outputs.summary.is_open()) {
    const std::string err = outputs.summary.commit(r.summary.to_json(r.extra));
    if (!err.empty()) {
      std::cerr << "cmracd: " << err << "\n";
      outcome.data_lost = true;
    }
  }
  if (!std::cout.flush()) outcome.data_lost = true;
  return daemon::exit_code(outcome);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace cmracd;
  // First of all: a stop signal during the start (loading, checking, opening
  // the outputs) must not be lost nor kill the process; it stops the run
  // before its first tick. Started in the background by a shell, SIGINT and
  // SIGQUIT would otherwise still be ignored (POSIX, no job control).
  daemon::StopSignals::install();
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
  } catch (const daemon::OutputConflictError& e) {
    std::cerr << "cmracd: " << e.what() << "\n";
    return daemon::kExitConfig;
  } catch (const daemon::UsageError& e) {
    std::cerr << "cmracd: " << e.what() << "\n" << daemon::usage_text();
    return daemon::kExitConfig;
  } catch (const config::ConfigError& e) {
    std::cerr << "cmracd: configuration error: " << e.what() << "\n";
    return daemon::kExitConfig;
  } catch (const std::invalid_argument& e) {
    std::cerr << "cmracd: configuration error: " << e.what() << "\n";
    return daemon::kExitConfig;
  } catch (const std::exception& e) {
    std::cerr << "cmracd: " << e.what() << "\n";
    return daemon::kExitRuntime;
  }
}
