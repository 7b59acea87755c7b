#pragma once
// Applies loop.realtime to the calling thread (the loop's): SCHED_FIFO at the
// given priority, mlockall, CPU pinning -- what cyclictest does for its
// measuring thread, so the two measure the same thing. Called after the log
// writer thread has started, so that thread keeps the normal scheduler
// (threads inherit the policy of the thread that creates them).
#include <stdexcept>
#include <string>

#include "config/profile.hpp"

namespace cmracd::daemon {

// The kernel refused a request; what() names the call, the errno text and
// what to do (e.g. run as root or grant CAP_SYS_NICE / LimitRTPRIO).
class RealtimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Holds what must last for the run: the /dev/cpu_dma_latency request is
// kept only while its file descriptor is open.
class RealtimeSession {
 public:
  RealtimeSession() = default;
  explicit RealtimeSession(int dma_latency_fd) : dma_fd_(dma_latency_fd) {}
  ~RealtimeSession();
  RealtimeSession(RealtimeSession&& o) noexcept : dma_fd_(o.dma_fd_) { o.dma_fd_ = -1; }
  RealtimeSession& operator=(RealtimeSession&& o) noexcept;
  RealtimeSession(const RealtimeSession&) = delete;
  RealtimeSession& operator=(const RealtimeSession&) = delete;
  bool holds_dma_latency() const { return dma_fd_ >= 0; }

 private:
  int dma_fd_ = -1;
};

[[nodiscard]] RealtimeSession apply_realtime(const config::RealtimeSettings& settings);

}  // namespace cmracd::daemon
