#include "daemon/realtime_setup.hpp"

#include <pthread.h>
#include <sched.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

namespace cmracd::daemon {

namespace {
std::string reason(int err) { return std::string(std::strerror(err)) + " (errno " + std::to_string(err) + ")"; }
}  // namespace

RealtimeSession::~RealtimeSession() {
  if (dma_fd_ >= 0) ::close(dma_fd_);
}

RealtimeSession& RealtimeSession::operator=(RealtimeSession&& o) noexcept {
  if (this != &o) {
    if (dma_fd_ >= 0) ::close(dma_fd_);
    dma_fd_ = o.dma_fd_;
    o.dma_fd_ = -1;
  }
  return *this;
}

RealtimeSession apply_realtime(const config::RealtimeSettings& s) {
  RealtimeSession session;
  if (s.cpu_dma_latency_us >= 0) {
    // The kernel's PM QoS interface: a binary int32 in microseconds, valid while the file stays open.
    const int fd = ::open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
    if (fd < 0) {
      const int err = errno;
      throw RealtimeError("loop.realtime.cpu_dma_latency_us: opening /dev/cpu_dma_latency failed: " + reason(err) +
                          ": run as root (the file is root-only)");
    }
    session = RealtimeSession(fd);
    const std::int32_t value = s.cpu_dma_latency_us;
    if (::write(fd, &value, sizeof value) != static_cast<ssize_t>(sizeof value)) {
      const int err = errno;
      throw RealtimeError("loop.realtime.cpu_dma_latency_us: writing " + std::to_string(value) +
                          " to /dev/cpu_dma_latency failed: " + reason(err));
    }
  }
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
  return session;
}

}  // namespace cmracd::daemon
