#pragma once
// The loop's clock (DESIGN.md "Clock"): the loop asks for "sleep until the
// next deadline". The real clock sleeps with clock_nanosleep on absolute
// CLOCK_MONOTONIC deadlines, so lateness in one tick does not shift the
// next; the virtual clock returns at once and advances its own time, so the
// same binary and the same code path run the bench and the simulation.
#include <atomic>
#include <cstdint>

namespace cmracd::daemon {

class LoopClock {
 public:
  virtual ~LoopClock() = default;
  // Nanoseconds on this clock's time line.
  virtual std::int64_t now_ns() = 0;
  // Blocks (real) or jumps (virtual) until deadline_ns. Returns the time
  // at which it returned, so the loop can measure wake-up latency.
  virtual std::int64_t sleep_until(std::int64_t deadline_ns) = 0;
};

class RealClock final : public LoopClock {
 public:
  // `interrupt`: a signal that interrupts the sleep while this flag is set
  // ends the sleep at once (a stop request must not wait for the deadline,
  // which may be 10 s away); otherwise an interrupted sleep is resumed.
  explicit RealClock(const std::atomic<bool>* interrupt = nullptr) : interrupt_(interrupt) {}
  std::int64_t now_ns() override;
  std::int64_t sleep_until(std::int64_t deadline_ns) override;

 private:
  const std::atomic<bool>* interrupt_;
};

class VirtualClock final : public LoopClock {
 public:
  explicit VirtualClock(std::int64_t start_ns = 0) : now_(start_ns) {}
  std::int64_t now_ns() override { return now_; }
  std::int64_t sleep_until(std::int64_t deadline_ns) override {
    if (deadline_ns > now_) now_ = deadline_ns;
    return now_;
  }

 private:
  std::int64_t now_;
};

}  // namespace cmracd::daemon
