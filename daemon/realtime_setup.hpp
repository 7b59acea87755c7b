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

void apply_realtime(const config::RealtimeSettings& settings);

}  // namespace cmracd::daemon
