#include "daemon/stop_signals.hpp"

#include "daemon/monotonic_ns.hpp"

#include <csignal>
#include <cstring>
#include <pthread.h>

namespace cmracd::daemon {

namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
std::atomic<std::int64_t> g_received_ns{0};  // CLOCK_MONOTONIC of the first signal
std::atomic<bool> g_reload{false};
pthread_t g_loop_thread;

// Blocked in worker threads: these are sent to the process, and must wake the loop.
constexpr int kStopSignals[] = {SIGTERM, SIGINT, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM};
// Sent to the thread whose write failed.
constexpr int kOutputSignals[] = {SIGPIPE, SIGXFSZ};

extern "C" void on_stop_signal(int signo) {
  int none = 0;
  if (g_signal.compare_exchange_strong(none, signo)) {  // the first one names the end
    g_received_ns.store(monotonic_ns());                 // async-signal-safe
  }
  g_stop.store(true);
  // Caught in another thread (a failed write of the log writer): wake the
  // loop thread's sleep too (pthread_kill is async-signal-safe).
  if (!pthread_equal(pthread_self(), g_loop_thread)) (void)pthread_kill(g_loop_thread, signo);
}

// SIGHUP: reload the profile (daemon/service_thread.cpp decides), never a stop.
extern "C" void on_reload_signal(int) { g_reload.store(true); }

sigset_t stop_set() {
  sigset_t set;
  sigemptyset(&set);
  for (const int s : kStopSignals) sigaddset(&set, s);
  return set;
}

}  // namespace

void StopSignals::install() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: the loop's sleep returns EINTR at once
  g_loop_thread = pthread_self();
  for (const int s : kStopSignals)
    if (s != SIGHUP) (void)sigaction(s, &sa, nullptr);
  for (const int s : kOutputSignals) (void)sigaction(s, &sa, nullptr);
  sa.sa_handler = on_reload_signal;
  (void)sigaction(SIGHUP, &sa, nullptr);
}

bool StopSignals::take_reload_request() { return g_reload.exchange(false); }

const std::atomic<bool>& StopSignals::flag() { return g_stop; }
int StopSignals::received() { return g_signal.load(); }
std::int64_t StopSignals::received_at_ns() { return g_received_ns.load(); }

void StopSignals::block() {
  const sigset_t set = stop_set();
  (void)pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

void StopSignals::unblock() {
  const sigset_t set = stop_set();
  (void)pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
}

const char* StopSignals::name(int signo) {
  switch (signo) {
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    case SIGHUP: return "SIGHUP";
    case SIGQUIT: return "SIGQUIT";
    case SIGUSR1: return "SIGUSR1";
    case SIGUSR2: return "SIGUSR2";
    case SIGALRM: return "SIGALRM";
    case SIGPIPE: return "SIGPIPE";
    case SIGXFSZ: return "SIGXFSZ";
    default: return "a signal";
  }
}

bool StopSignals::is_request(int signo) { return signo == SIGTERM || signo == SIGINT; }
bool StopSignals::is_output_failure(int signo) { return signo == SIGPIPE || signo == SIGXFSZ; }

}  // namespace cmracd::daemon
