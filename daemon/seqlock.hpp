#pragma once
// A single-writer sequence lock for a plain struct: the writer (the tick)
// never waits; readers (the operator socket's thread) retry until they copy
// a version that no write overlapped. Used for the status the tick publishes
// (daemon/operator/status_snapshot.hpp). T must be trivially copyable.
#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace cmracd::daemon {

template <typename T>
class Seqlock {
  static_assert(std::is_trivially_copyable_v<T>, "Seqlock holds plain data only");

 public:
  // Writer side (one thread): wait-free.
  void store(const T& value) {
    const std::uint64_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);  // odd: a write is under way
    std::atomic_thread_fence(std::memory_order_release);
    copy_in(value);
    seq_.store(s + 2, std::memory_order_release);
  }

  // Reader side: false when no value was ever stored.
  bool load(T& out) const {
    for (;;) {
      const std::uint64_t before = seq_.load(std::memory_order_acquire);
      if (before == 0) return false;
      if (before & 1u) continue;
      copy_out(out);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (seq_.load(std::memory_order_relaxed) == before) return true;
    }
  }

  // How many values were stored (0: none yet).
  std::uint64_t version() const { return seq_.load(std::memory_order_acquire) / 2; }

 private:
  // Word by word through relaxed atomics: the copy may race with a write
  // (the sequence tells the reader to retry), which plain memcpy may not.
  static constexpr std::size_t kWords = (sizeof(T) + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);
  void copy_in(const T& value) {
    std::uint64_t tmp[kWords] = {};
    std::memcpy(tmp, &value, sizeof(T));
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(tmp[i], std::memory_order_relaxed);
  }
  void copy_out(T& out) const {
    std::uint64_t tmp[kWords];
    for (std::size_t i = 0; i < kWords; ++i) tmp[i] = words_[i].load(std::memory_order_relaxed);
    std::memcpy(&out, tmp, sizeof(T));
  }

  alignas(64) std::atomic<std::uint64_t> seq_{0};
  std::atomic<std::uint64_t> words_[kWords] = {};
};

}  // namespace cmracd::daemon
