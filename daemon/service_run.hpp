#pragma once
// One run of a profile with the service around it (docs/service.md): the
// pieces a bench needs besides the loop, started before its first tick and
// stopped after its orderly stop, each only when asked for:
//   the operator socket (--socket)        daemon/operator/control_server.hpp
//   saved adaptation (--state-dir)        daemon/adaptation_saver.hpp
//   systemd notify, watchdog, SIGHUP      daemon/service_thread.hpp (real clock)
//   the supervisor's events in the log    daemon/event_logger.hpp (real clock)
// then the printed summary, the summary file and the outcome, as cmracd
// has always ended a run.
#include <memory>
#include <mutex>
#include <string>

#include "config/profile.hpp"
#include "daemon/command_line.hpp"
#include "daemon/exit_code.hpp"
#include "daemon/output_files.hpp"
#include "daemon/profile_run.hpp"

namespace cmracd::daemon {

struct ServiceRunEnd {
  RunOutcome outcome;
  std::unique_ptr<config::Profile> next_profile;  // set when SIGHUP's reload was accepted
};

class ServiceRun {
 public:
  // `log` null: no service log (a virtual-clock simulation).
  ServiceRun(const CommandLine& cli, const config::Profile& profile, ProfileRun& run,
             std::shared_ptr<spdlog::logger> log, std::string version);
  // Throws what ProfileRun::run throws, and std::runtime_error when the socket cannot be bound.
  ServiceRunEnd run(OutputFiles& outputs);

 private:
  std::string check_reload();  // the service thread's: loads and checks the profile again

  const CommandLine& cli_;
  const config::Profile& profile_;
  ProfileRun& run_;
  std::shared_ptr<spdlog::logger> log_;
  std::string version_;
  std::mutex next_mutex_;
  std::unique_ptr<config::Profile> next_;
};

// The log file of the n-th run after reloads: log.csv -> log.reload1.csv.
std::string reload_log_path(const std::string& log_path, int n);

}  // namespace cmracd::daemon
