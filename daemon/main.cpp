// cmracd: runs one profile's loop on the real or the virtual clock
// (DESIGN.md "Command line"; the exit codes in daemon/exit_code.hpp; faults
// during a run are states, not crashes; signals end it the orderly way of
// daemon/stop_signals.hpp). On the real clock it is also the bench service
// (docs/service.md): systemd notify and watchdog, the journal, the operator
// socket, saved adaptation and SIGHUP's reload (daemon/service_run.hpp).
#include <iostream>
#include <memory>

#include "config/config_error.hpp"
#include "config/profile.hpp"
#include "daemon/command_line.hpp"
#include "daemon/daemon_log.hpp"
#include "daemon/exit_code.hpp"
#include "daemon/output_files.hpp"
#include "daemon/profile_run.hpp"
#include "daemon/service_run.hpp"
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
  auto profile = std::make_unique<config::Profile>(config::load_profile(
      cli.config_file, cli.overrides, [](const config::Profile& p) { const daemon::ProfileRun check(p); }));
  daemon::check_duration(cli, profile->period_s);
  auto run = std::make_unique<daemon::ProfileRun>(*profile);  // builds and checks every part before anything starts
  if (cli.check_config) {
    std::cout << config::describe(*profile);
    std::cout << "# configuration is valid\n";
    return 0;
  }
  // Opened before the run: an unwritable path or one file for both fails now,
  // not after an hour on the bench; the summary file appears whole or not at all.
  daemon::OutputFiles outputs = daemon::open_output_files(cli.log_file, cli.summary_file);
  // The service's log: the real clock is a bench (journal or stderr); a
  // virtual-clock simulation keeps its console to the summary alone.
  const bool service = !cli.virtual_clock || !cli.socket_path.empty() || !cli.state_dir.empty();
  std::shared_ptr<spdlog::logger> log = service ? daemon::make_daemon_logger(profile->name) : nullptr;

  daemon::RunOutcome total;
  for (int reloads = 0;; ++reloads) {
    daemon::ServiceRun service_run(cli, *profile, *run, log, CMRACD_VERSION);
    daemon::ServiceRunEnd end = service_run.run(outputs);
    total.faults = total.faults || end.outcome.faults;
    total.data_lost = total.data_lost || end.outcome.data_lost;
    total.unexpected_signal = total.unexpected_signal || end.outcome.unexpected_signal;
    total.safe_state_confirmed = end.outcome.safe_state_confirmed && (reloads == 0 || total.safe_state_confirmed);
    if (!end.next_profile) break;
    // SIGHUP's reload was accepted while disarmed: the old run has stopped
    // the orderly way (safe value written and confirmed, log closed, state
    // saved); the new profile starts, its log in a file of its own.
    profile = std::move(end.next_profile);
    run = std::make_unique<daemon::ProfileRun>(*profile);
    outputs.log = daemon::open_output_files(daemon::reload_log_path(cli.log_file, reloads + 1), "").log;
  }
  return daemon::exit_code(total);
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
