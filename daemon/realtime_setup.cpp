#include "daemon/realtime_setup.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace cmracd::daemon {

namespace {
std::string reason(int err) { return std::string(std::strerror(err)) + " (errno " + std::to_string(err) + ")"; }
}  // namespace

void apply_realtime(const config::RealtimeSettings& s) {
  if (s.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    const int err = errno;
    throw RealtimeError("loop.realtime.lock_memory: mlockall(MCL_CURRENT | MCL_FUTURE) failed: " + reason(err) +
                        ": run as root, or raise the memlock limit (systemd: LimitMEMLOCK=infinity)");
  }
  if (s.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<std::size_t>(s.cpu), &set);
    const int err = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    if (err != 0)
      throw RealtimeError("loop.realtime.cpu: pinning the loop thread to CPU " + std::to_string(s.cpu) +
                          " failed: " + reason(err) + ": is there such a CPU (nproc), and is it in the allowed set?");
  }
  if (s.priority > 0) {
    sched_param param{};
    param.sched_priority = s.priority;
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    if (err != 0)
      throw RealtimeError("loop.realtime.priority: SCHED_FIFO at priority " + std::to_string(s.priority) +
                          " failed: " + reason(err) +
                          ": run as root, or grant CAP_SYS_NICE (systemd: LimitRTPRIO=99 or AmbientCapabilities)");
  }
}

}  // namespace cmracd::daemon
