// Replacement global operator new/delete that count allocations on request (tests only).

#include "allocation_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<bool> counting{false};
std::atomic<std::size_t> allocations{0};
}  // namespace

namespace hybridnav::test {
void start_counting_allocations() {
  allocations = 0;
  counting = true;
}
std::size_t stop_counting_allocations() {
  counting = false;
  return allocations.load();
}
std::size_t allocations_so_far() { return allocations.load(); }
}  // namespace hybridnav::test

// AddressSanitizer replaces the global allocation functions itself; there the counter counts nothing.
#if !defined(__SANITIZE_ADDRESS__)
namespace hybridnav::test {
bool allocation_counting_available() { return true; }
}  // namespace hybridnav::test

void* operator new(std::size_t size) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#else
namespace hybridnav::test {
bool allocation_counting_available() { return false; }
}  // namespace hybridnav::test
#endif
