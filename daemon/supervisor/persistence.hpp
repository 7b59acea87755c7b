#pragma once
// Persistence counters for detectors: a condition becomes a fault only once
// it has held for N ticks (N = 0 or 1: at once). Plain values, no allocation.
#include <cstdint>

namespace cmracd::daemon::supervisor {

// A condition that must hold on consecutive ticks.
class Persistence {
 public:
  Persistence() = default;
  explicit Persistence(std::int64_t ticks) : need_(ticks < 1 ? 1 : ticks) {}
  // True once the condition has held `ticks` ticks in a row.
  bool update(bool condition) {
    run_ = condition ? run_ + 1 : 0;
    return run_ >= need_;
  }
  void reset() { run_ = 0; }
  std::int64_t ticks() const { return need_; }

 private:
  std::int64_t need_ = 1;
  std::int64_t run_ = 0;
};

// A condition reported only on some ticks (a law's flags are set on its
// update ticks, every M-th tick): it counts as holding while it was seen
// within the last `gap` ticks, and as persistent once such a run has lasted
// `ticks` ticks.
class SparsePersistence {
 public:
  SparsePersistence() = default;
  SparsePersistence(std::int64_t ticks, std::int64_t gap) : need_(ticks < 1 ? 1 : ticks), gap_(gap < 1 ? 1 : gap) {}
  bool update(std::int64_t k, bool seen) {
    if (seen) {
      if (!any_ || k - last_ > gap_) start_ = k;
      last_ = k;
      any_ = true;
    }
    return any_ && k - last_ <= gap_ && k - start_ + 1 >= need_;
  }
  void reset() { any_ = false; }

 private:
  std::int64_t need_ = 1, gap_ = 1;
  std::int64_t start_ = 0, last_ = 0;
  bool any_ = false;
};

}  // namespace cmracd::daemon::supervisor
