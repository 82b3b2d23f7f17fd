#include "pathwarp/tools/allocator.h"

#include <cstdlib>  // defines __GLIBC__ on glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace pathwarp {

bool TuneAllocator() {
#if defined(__GLIBC__)
  // blocks up to 32 MB (glibc's largest mmap threshold on 64-bit) from the
  // heap; freed memory stays in the process up to 1 GB above the heap's top
  constexpr int kMmapThreshold = 32 << 20;
  constexpr int kTrimThreshold = 1 << 30;
  const bool mmap_ok = mallopt(M_MMAP_THRESHOLD, kMmapThreshold) == 1;
  const bool trim_ok = mallopt(M_TRIM_THRESHOLD, kTrimThreshold) == 1;
  return mmap_ok && trim_ok;
#else
  return false;
#endif
}

}  // namespace pathwarp
