#pragma once
// The tick's hand-over of the adapted state to the persistence thread
// (daemon/adaptation_saver.hpp): one buffer sized at start and a flag. The
// tick fills the buffer only while the saver is not reading it and never
// waits for it; the saver copies it out and hands it back. A save requested
// while the saver is busy is offered again on the next tick.
#include <atomic>
#include <cstdint>
#include <vector>

#include "daemon/controller_slot.hpp"

namespace cmracd::daemon {

class AdaptationExport {
 public:
  explicit AdaptationExport(std::size_t size) : values_(size) {}

  // Tick side: copies the slot's adapted state (no allocation). False when
  // the saver still holds the last one.
  bool offer(const ControllerSlot& slot, std::uint64_t tick) {
    if (full_.load(std::memory_order_acquire)) return false;
    slot.export_adapted(values_.data());
    tick_ = tick;
    full_.store(true, std::memory_order_release);
    return true;
  }

  // Saver side: the offered values and their tick; false when none is waiting.
  bool take(std::vector<double>& out, std::uint64_t& tick) {
    if (!full_.load(std::memory_order_acquire)) return false;
    out = values_;
    tick = tick_;
    full_.store(false, std::memory_order_release);
    return true;
  }

  std::size_t size() const { return values_.size(); }
  // Saves that reached the disk (the saver counts, the status reports).
  std::atomic<std::uint64_t> saved{0};

 private:
  std::vector<double> values_;
  std::uint64_t tick_ = 0;
  std::atomic<bool> full_{false};
};

}  // namespace cmracd::daemon
