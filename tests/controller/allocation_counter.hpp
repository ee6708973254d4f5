#pragma once
// Counts heap allocations (global operator new) while an AllocationCounter is alive. The
// replacement operators live in test_allocation_counter.cpp.

#include <cstddef>

namespace hybridnav::test {

void start_counting_allocations();
std::size_t stop_counting_allocations();
std::size_t allocations_so_far();
/// False in sanitizer builds, where the global allocation functions cannot be replaced.
bool allocation_counting_available();

/// Counts operator new calls during its lifetime (single-threaded use).
class AllocationCounter {
 public:
  AllocationCounter() { start_counting_allocations(); }
  ~AllocationCounter() { stop_counting_allocations(); }
  std::size_t count() const { return allocations_so_far(); }
};

}  // namespace hybridnav::test
