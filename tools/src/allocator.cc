#include "pathwarp/tools/allocator.h"

#include <cstdlib>  // defines __GLIBC__ on glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace pathwarp {

bool TuneAllocator() {
#if defined(__GLIBC__)
  // blocks up to glibc's largest mmap threshold (DEFAULT_MMAP_THRESHOLD_MAX:
  // 32 MB on 64-bit, 16 MB on 32-bit) from the heap; freed memory stays in
  // the process up to 1 GB above the heap's top
  constexpr int kMmapThreshold = static_cast<int>(4 * 1024 * 1024 * sizeof(long));
  constexpr int kTrimThreshold = 1 << 30;
  const bool mmap_ok = mallopt(M_MMAP_THRESHOLD, kMmapThreshold) == 1;
  const bool trim_ok = mallopt(M_TRIM_THRESHOLD, kTrimThreshold) == 1;
  return mmap_ok && trim_ok;
#else
  return false;
#endif
}

}  // namespace pathwarp
