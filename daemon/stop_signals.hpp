#pragma once
// Every way a signal can end cmracd ends it the same orderly way
// (docs/supervisor.md, "Stopping"): a handler records the signal and raises
// the stop flag; the loop's sleep is interrupted (no waiting for the next
// deadline); the loop thread writes the safe value, logs that row, flushes
// and closes the log and writes the summary, which names the signal.
//   TERM, INT               a request to stop (exit 0 when nothing else went wrong)
//   HUP                     not a stop: reload the profile (applied only while
//                           disarmed; daemon/service_thread.hpp)
//   QUIT, USR1, USR2, ALRM  not a request cmracd knows: stop the same way,
//                           exit code 5 (kExitUnexpectedSignal)
//   PIPE, XFSZ              an output failed (a closed pipe, the file size
//                           limit): stop the same way, exit code 4
//                           (kExitDataLost); the write itself returns EPIPE /
//                           EFBIG and the log writer counts the rows it lost
// Process-directed signals reach the loop thread only: other threads (the
// log writer) block them, so that the loop's clock_nanosleep is what they
// interrupt. PIPE and XFSZ are sent to the thread whose write failed (the
// writer): its handler passes them on to the loop thread, to wake it.
#include <atomic>
#include <cstdint>

namespace cmracd::daemon {

class StopSignals {
 public:
  // Installs the handlers (sigaction without SA_RESTART); the calling thread is the loop's.
  static void install();
  // The flag the handlers raise; the loop and the clock watch it.
  static const std::atomic<bool>& flag();
  // The signal that stopped the run, 0 if none, and when it arrived
  // (monotonic_ns(), 0 if none): the stop's latency is measured from it.
  static int received();
  static std::int64_t received_at_ns();
  // Blocks the stop signals in the calling thread (and the threads it creates
  // from now on); unblock() undoes it. Used around the start of worker threads.
  static void block();
  static void unblock();
  // "SIGTERM" etc.
  static const char* name(int signo);
  // TERM and INT ask cmracd to stop; the others did not mean to.
  static bool is_request(int signo);
  // SIGHUP arrived since the last call (the reload's request); clears it.
  static bool take_reload_request();
  // PIPE and XFSZ: an output failed.
  static bool is_output_failure(int signo);
};

}  // namespace cmracd::daemon
