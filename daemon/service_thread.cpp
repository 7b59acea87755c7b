#include "daemon/service_thread.hpp"

#include <chrono>
#include <cstring>
#include <string>

#include <systemd/sd-daemon.h>

#include "daemon/daemon_log.hpp"
#include "daemon/monotonic_ns.hpp"
#include "daemon/stop_signals.hpp"
#include "daemon/supervisor/fault_class.hpp"
#include "daemon/supervisor/supervisor_state.hpp"

namespace cmracd::daemon {

namespace {
constexpr std::int64_t kMaxPollNs = 50'000'000;  // SIGHUP and state changes seen within 50 ms
constexpr std::int64_t kGraceNs = 100'000'000;

std::string faults_text(std::uint32_t bits) {
  std::string s;
  for (int i = 0; i < supervisor::kFaultClassCount; ++i)
    if (bits & (1u << i)) s += (s.empty() ? "" : ", ") + std::string(supervisor::to_string(static_cast<supervisor::FaultClass>(i)));
  return s.empty() ? "none" : s;
}

// sd_notify's errors (a socket gone) are logged, not fatal: the bench runs on.
void notify(const std::shared_ptr<spdlog::logger>& log, const std::string& what) {
  const int r = sd_notify(0, what.c_str());
  if (r < 0) log->warn("sd_notify({}) failed: {}", what.substr(0, what.find('\n')), std::string(strerror(-r)));
}
}  // namespace

ServiceThread::ServiceThread(op::LoopPort& port, double period_s, std::shared_ptr<spdlog::logger> log,
                             std::function<std::string()> check_reload)
    : port_(port),
      period_ns_(static_cast<std::int64_t>(period_s * 1e9)),
      log_(std::move(log)),
      check_reload_(std::move(check_reload)) {
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) > 0) watchdog_ns_ = static_cast<std::int64_t>(usec) * 1000;
}

ServiceThread::~ServiceThread() { stop(); }

void ServiceThread::start() {
  last_advance_ns_ = monotonic_ns();
  std::int64_t poll = kMaxPollNs;
  if (watchdog_ns_ > 0 && watchdog_ns_ / 4 < poll) poll = watchdog_ns_ / 4;
  thread_.start(std::chrono::nanoseconds(poll), [this] { step(); }, /*final_pass=*/false);
}

void ServiceThread::stop() { thread_.stop(); }

void ServiceThread::notify_ready() {
  notify(log_, "READY=1\nSTATUS=READY (disarmed)");
}
void ServiceThread::notify_stopping() { notify(log_, "STOPPING=1\nSTATUS=stopping: the safe value is being written"); }
void ServiceThread::notify_reloading() { notify(log_, "RELOADING=1\nSTATUS=reloading the profile"); }

void ServiceThread::step() {
  watch_loop(monotonic_ns());
  update_status();
  if (StopSignals::take_reload_request()) handle_reload();
  if (reload_waiting_) follow_reload();
}

void ServiceThread::watch_loop(std::int64_t now) {
  const std::uint64_t ticks = port_.ticks.load(std::memory_order_acquire);
  if (ticks != last_ticks_) {
    last_ticks_ = ticks;
    last_advance_ns_ = now;
    if (stalled_) log_->warn("the loop advances again (tick {})", ticks);
    stalled_ = false;
  }
  if (watchdog_ns_ <= 0) return;
  const bool advancing = now - last_advance_ns_ <= period_ns_ + watchdog_ns_ / 2 + kGraceNs;
  if (!advancing) {
    if (!stalled_) log_->error("the loop has not ticked for {:.3f} s: systemd's watchdog pings stop", 1e-9 * static_cast<double>(now - last_advance_ns_));
    stalled_ = true;
    return;
  }
  if (now - last_ping_ns_ >= watchdog_ns_ / 2) {
    notify(log_, "WATCHDOG=1");
    last_ping_ns_ = now;
    pings_.fetch_add(1);
  }
}

void ServiceThread::update_status() {
  op::StatusSnapshot st;
  if (!port_.status.load(st)) return;
  const int state = static_cast<int>(st.state);
  if (state == last_state_ && st.active_faults == last_faults_) return;
  last_state_ = state;
  last_faults_ = st.active_faults;
  std::string s = "STATUS=";
  s += supervisor::to_string(st.state);
  s += ", faults: " + faults_text(st.active_faults);
  if (st.latched_faults) s += " (latched: acknowledge to re-arm)";
  notify(log_, s);
}

void ServiceThread::handle_reload() {
  if (reload_waiting_) {
    log_->warn("SIGHUP: a reload is already waiting for the loop; this one is ignored");
    return;
  }
  log_->info("SIGHUP: reloading the profile");
  const std::string err = check_reload_ ? check_reload_() : std::string("reload is not available");
  if (!err.empty()) {
    log_->error("reload refused, the running profile is kept: {}", err);
    return;
  }
  port_.reload.store(op::LoopPort::reload_pending, std::memory_order_release);
  reload_waiting_ = true;
}

void ServiceThread::follow_reload() {
  const int r = port_.reload.load(std::memory_order_acquire);
  if (r == op::LoopPort::reload_accepted) {
    reload_waiting_ = false;  // the run ends at this tick; ServiceRun logs it, as this thread may be stopped first
  } else if (r == op::LoopPort::reload_refused) {
    reload_waiting_ = false;
    const auto s = static_cast<supervisor::State>(port_.reload_refused_in.load());
    log_->error("reload refused: the supervisor is {}; a new profile is applied only when disarmed (READY)",
                supervisor::to_string(s));
    port_.reload.store(op::LoopPort::reload_none, std::memory_order_release);
  }
}

}  // namespace cmracd::daemon
