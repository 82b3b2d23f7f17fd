// Counting replacements of the global allocation functions, to show that hot
// paths allocate nothing. Replacement operators cannot be inline: include
// this header in exactly one source file of a test program.
#ifndef PATHWARP_TESTS_PLANNER_ALLOCATION_COUNTER_H_
#define PATHWARP_TESTS_PLANNER_ALLOCATION_COUNTER_H_

#include <atomic>
#include <cstdlib>
#include <new>

namespace pathwarp::testing {
inline std::atomic<long> g_allocations{0};
// out of line, so that GCC does not pair an inlined operator new with free
[[gnu::noinline]] inline void ReleaseAllocation(void* p) noexcept { std::free(p); }
// allocations so far in this program
inline long AllocationCount() { return g_allocations.load(); }
}  // namespace pathwarp::testing

void* operator new(std::size_t size) {
  ++pathwarp::testing::g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { pathwarp::testing::ReleaseAllocation(p); }
void operator delete[](void* p) noexcept { pathwarp::testing::ReleaseAllocation(p); }
void operator delete(void* p, std::size_t) noexcept { pathwarp::testing::ReleaseAllocation(p); }
void operator delete[](void* p, std::size_t) noexcept { pathwarp::testing::ReleaseAllocation(p); }

#endif  // PATHWARP_TESTS_PLANNER_ALLOCATION_COUNTER_H_
