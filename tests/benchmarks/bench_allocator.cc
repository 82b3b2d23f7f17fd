// pathwarp_bench (Google Benchmark's own main) runs with the malloc settings
// of the pathwarp executables (pathwarp/tools/allocator.h): set here, before
// main, by a static initializer of this file, which the executable lists
// directly (tests/benchmarks/CMakeLists.txt).
#include "pathwarp/tools/allocator.h"

namespace {
const bool kAllocatorTuned = pathwarp::TuneAllocator();
}  // namespace
