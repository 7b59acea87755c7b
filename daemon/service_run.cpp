#include "daemon/service_run.hpp"

#include <cmath>
#include <iostream>

#include <spdlog/logger.h>

#include "daemon/adaptation_saver.hpp"
#include "daemon/adaptation_setup.hpp"
#include "daemon/operator/control_server.hpp"
#include "daemon/operator_program.hpp"
#include "daemon/service_thread.hpp"
#include "daemon/stop_signals.hpp"

namespace cmracd::daemon {

namespace {

op::ServiceInfo service_info(const config::Profile& profile, ProfileRun& run, const CommandLine& cli,
                             const std::string& version) {
  op::ServiceInfo info;
  info.version = version;
  info.profile = profile.name;
  info.profile_file = cli.config_file;
  info.period_s = profile.period_s;
  // SwitchController's names: the profile's controller, and its supervisor.fallback if it has one.
  info.controllers.push_back("primary");
  info.parameter_names_of.push_back(run.controller().names().parameters);
  info.estimate_names_of.push_back(run.controller().names().estimates);
  if (run.fallback()) {
    info.controllers.push_back("fallback");
    info.parameter_names_of.push_back(run.fallback()->names().parameters);
    info.estimate_names_of.push_back(run.fallback()->names().estimates);
  }
  return info;
}

}  // namespace

std::string reload_log_path(const std::string& log_path, int n) {
  if (log_path.empty() || n == 0) return log_path;
  const std::size_t slash = log_path.find_last_of('/');
  const std::size_t dot = log_path.find_last_of('.');
  const bool has_ext = dot != std::string::npos && (slash == std::string::npos || dot > slash + 1);
  const std::string tag = ".reload" + std::to_string(n);
  return has_ext ? log_path.substr(0, dot) + tag + log_path.substr(dot) : log_path + tag;
}

ServiceRun::ServiceRun(const CommandLine& cli, const config::Profile& profile, ProfileRun& run,
                       std::shared_ptr<spdlog::logger> log, std::string version)
    : cli_(cli), profile_(profile), run_(run), log_(std::move(log)), version_(std::move(version)) {}

std::string ServiceRun::check_reload() {
  try {
    auto p = std::make_unique<config::Profile>(config::load_profile(
        cli_.config_file, cli_.overrides, [](const config::Profile& q) { const ProfileRun check(q); }));
    check_duration(cli_, p->period_s);
    const ProfileRun check(*p);
    const std::lock_guard<std::mutex> lock(next_mutex_);
    next_ = std::move(p);
    return {};
  } catch (const std::exception& e) {
    return e.what();
  }
}

ServiceRunEnd ServiceRun::run(OutputFiles& outputs) {
  const bool real = !cli_.virtual_clock;
  ServiceRunEnd end;

  // The loop's end for the operator and the watchdog.
  std::unique_ptr<op::LoopPort> port;
  if (log_) port = std::make_unique<op::LoopPort>();

  // Saved adaptation: restored now, saved periodically, on request and at the stop.
  std::unique_ptr<AdaptationExport> exports;
  std::unique_ptr<AdaptationSaver> saver;
  std::string state_path;
  if (!cli_.state_dir.empty()) {
    state_path = adaptation_path(cli_.state_dir);
    AdaptationRecord record = adaptation_record(profile_, run_.controller());
    AdaptationStatus status = AdaptationStatus::absent;
    const std::string line = restore_adaptation(state_path, record, run_.controller(), &status);
    if (status != AdaptationStatus::ignored)
      log_->info("{}", line);
    else
      log_->warn("{}", line);
    exports = std::make_unique<AdaptationExport>(run_.controller().adapted_size());
    saver = std::make_unique<AdaptationSaver>(*exports, state_path, std::move(record), log_);
  }

  std::unique_ptr<ServiceThread> service;
  if (real && port)
    service = std::make_unique<ServiceThread>(*port, profile_.period_s, log_, [this] { return check_reload(); });

  std::unique_ptr<op::ControlServer> server;
  if (!cli_.socket_path.empty()) {
    op::ControlServerOptions o;
    o.socket_path = cli_.socket_path;
    const double period = profile_.period_s;
    o.parse_program = [period](const nlohmann::json& j) { return parse_operator_program(j, period); };
    auto log = log_;
    o.log = [log](const std::string& line) { log->info("{}", line); };
    server = std::make_unique<op::ControlServer>(*port, service_info(profile_, run_, cli_, version_), std::move(o));
    server->start();  // throws naming the path: before the driver is activated
    log_->info("operator interface on {}", cli_.socket_path);
  }

  ProfileRunOptions options;
  options.virtual_clock = cli_.virtual_clock;
  options.duration_s = cli_.duration_s;
  options.log_output = &outputs.log;
  options.stop = &StopSignals::flag();
  options.port = port.get();
  options.exports = exports.get();
  if (exports && cli_.save_period_s > 0.0)
    options.save_period_ticks = std::max<std::int64_t>(1, std::llround(cli_.save_period_s / profile_.period_s));
  if (real) options.log = log_;
  ServiceThread* svc = service.get();
  auto log = log_;
  const std::string name = profile_.name;
  const double period = profile_.period_s;
  options.on_active = [svc, log, name, period] {
    if (log) log->info("profile {}: the HAL is active, the loop starts at {} s", name, period);
    if (svc) svc->notify_ready();
  };
  if (service) service->start();
  if (saver) saver->start();

  // An ActivationError or RealtimeError reaches main's handler: its message, exit code 1.
  ProfileRunResult r;
  try {
    r = run_.run(options);
  } catch (...) {
    if (server) server->stop();
    if (service) service->stop();
    if (saver) saver->stop();
    throw;
  }
  if (r.reload_accepted && log_) log_->info("reload accepted: this run ends here, the new profile starts");
  if (service) {
    if (r.reload_accepted)
      service->notify_reloading();
    else
      service->notify_stopping();
  }
  if (server) server->stop();
  if (service) service->stop();

  // The adaptation at the stop: the loop has ended, so it is read here.
  bool save_failed = false;
  if (saver) {
    saver->stop();
    std::vector<double> values(run_.controller().adapted_size());
    run_.controller().export_adapted(values.data());
    const std::string err = saver->save_now(values, static_cast<std::uint64_t>(r.stats.next_tick));
    if (err.empty()) {
      log_->info("adapted parameters saved to {}", state_path);
    } else {
      log_->error("saving the adapted parameters at the stop failed: {}", err);
      save_failed = true;
    }
  }

  const int signo = StopSignals::received();
  r.supervisor.ended_by = r.reload_accepted                 ? "reload"
                          : r.stopped_by_signal && signo ? StopSignals::name(signo)
                                                         : "duration";
  r.supervisor.safe_state_confirmed = r.safe_state_confirmed;
  if (r.stopped_by_signal && signo)
    r.supervisor.stop_latency_s = 1e-9 * static_cast<double>(r.safe_written_at_ns - StopSignals::received_at_ns());
  r.extra.supervisor = &r.supervisor;
  r.extra.hal_counters = &r.hal_counters;

  RunOutcome& outcome = end.outcome;
  outcome.faults = r.supervisor.went_wrong();
  outcome.safe_state_confirmed = r.safe_state_confirmed;
  const bool by_signal = r.stopped_by_signal && signo;
  outcome.data_lost = save_failed || r.extra.dropped_records > 0 ||
                      (by_signal && StopSignals::is_output_failure(signo)) ||
                      (r.extra.log && (r.extra.log->rows_lost > 0 || r.extra.log->failed()));
  outcome.unexpected_signal = by_signal && !StopSignals::is_request(signo);

  std::cout << "cmracd: profile " << profile_.name << ", " << (cli_.virtual_clock ? "virtual" : "real") << " clock\n"
            << r.summary.to_text(r.extra);
  if (r.extra.log && r.extra.log->failed()) std::cerr << "cmracd: the log failed: " << r.extra.log->error << "\n";
  if (r.reload_accepted) {
    const std::lock_guard<std::mutex> lock(next_mutex_);
    end.next_profile = std::move(next_);
  }
  // The summary file holds the last run's (a reload's runs print theirs above).
  if (!end.next_profile && outputs.summary.is_open()) {
    const std::string err = outputs.summary.commit(r.summary.to_json(r.extra));
    if (!err.empty()) {
      std::cerr << "cmracd: " << err << "\n";
      outcome.data_lost = true;
    }
  }
  if (!std::cout.flush()) outcome.data_lost = true;
  if (log_) log_->info("run ended ({}), exit status so far {}", r.supervisor.ended_by, exit_code(outcome));
  return end;
}

}  // namespace cmracd::daemon
