// TuneAllocator (pathwarp/tools/allocator.h): on glibc the settings take
// effect, and a large block freed stays in the process's heap for the next
// one instead of going back to the kernel.
#include "pathwarp/tools/allocator.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

// the sanitizers replace malloc: mallopt does not reach their allocators
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || defined(__SANITIZE_HWADDRESS__)
#define PATHWARP_TEST_OWN_MALLOC 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer) || __has_feature(hwaddress_sanitizer)
#define PATHWARP_TEST_OWN_MALLOC 1
#endif
#endif

namespace pathwarp {
namespace {

#if defined(__GLIBC__) && !defined(PATHWARP_TEST_OWN_MALLOC)
#if __GLIBC_PREREQ(2, 33)
#define PATHWARP_TEST_GLIBC_MALLOC 1
#endif
#endif

#if defined(PATHWARP_TEST_GLIBC_MALLOC)
TEST(TuneAllocator, LargeBlocksStayInTheProcess) {
  ASSERT_TRUE(TuneAllocator());
  constexpr size_t kBytes = size_t{8} << 20;  // above glibc's default mmap threshold
  const size_t mapped_before = mallinfo2().hblkhd;
  char* block = static_cast<char*>(std::malloc(kBytes));
  ASSERT_NE(block, nullptr);
  std::memset(block, 1, kBytes);
  EXPECT_EQ(mallinfo2().hblkhd, mapped_before) << "the block came from the heap, not mmap";
  std::free(block);
  EXPECT_GE(mallinfo2().fordblks, kBytes) << "its pages stayed in the heap, free for reuse";
}
#else
TEST(TuneAllocator, LargeBlocksStayInTheProcess) {
  GTEST_SKIP() << "glibc's malloc (2.33 or later, for mallinfo2) is not the allocator here (a "
                  "sanitizer's, or another C library's)";
}
#endif

}  // namespace
}  // namespace pathwarp
