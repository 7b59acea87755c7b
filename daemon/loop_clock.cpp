#include "daemon/loop_clock.hpp"

#include <cerrno>
#include <ctime>

namespace cmracd::daemon {

namespace {
std::int64_t to_ns(const timespec& ts) { return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec; }
}  // namespace

std::int64_t RealClock::now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return to_ns(ts);
}

std::int64_t RealClock::sleep_until(std::int64_t deadline_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / 1000000000LL);
  ts.tv_nsec = static_cast<long>(deadline_ns % 1000000000LL);
  // Absolute deadline: an interrupted sleep is resumed, unless it was a stop.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    if (interrupt_ && interrupt_->load()) break;
  }
  return now_ns();
}

}  // namespace cmracd::daemon
