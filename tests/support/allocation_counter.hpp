#pragma once
// Counts every call of the global operator new in this test program (the
// replacement lives in allocation_counter.cpp). Tests assert that a span of
// tick-path code leaves the count unchanged.
#include <cstdint>

namespace cmracd::test {

std::uint64_t allocation_count();
std::uint64_t thread_allocation_count();  // the calling thread's allocations only

// Allocations made between construction and allocations().
class AllocationScope {
 public:
  AllocationScope() : start_(allocation_count()) {}
  std::uint64_t allocations() const { return allocation_count() - start_; }

 private:
  std::uint64_t start_;
};

// The same, counting the calling thread's allocations only.
class ThreadAllocationScope {
 public:
  ThreadAllocationScope() : start_(thread_allocation_count()) {}
  std::uint64_t allocations() const { return thread_allocation_count() - start_; }

 private:
  std::uint64_t start_;
};

}  // namespace cmracd::test
