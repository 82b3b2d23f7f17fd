// Process-wide settings of glibc's malloc for pathwarp's executables.
//
// A plan allocates and frees a few large blocks: the global search's
// obstacle grid and node pool, the dense check's integrators, the exchange
// method's finer problems. With glibc's defaults each block above the
// (dynamic) mmap threshold comes fresh from the kernel and goes back to it
// when freed, and the heap's top is trimmed, so the next plan touches new
// pages again. On the virtual machines measured, TuneAllocator took 15 ms
// off the 41 ms of building and running one global search, and 23 % off
// the randomized benchmark's median plan (docs/performance.md, "Memory from
// the kernel"). It keeps blocks up to the largest mmap threshold glibc
// accepts (32 MB on 64-bit) in the heap, and the heap's freed memory in the
// process (trim threshold 1 GB), so repeated plans reuse pages the process
// already has. The price: freed memory is not returned to the system, up to
// the threshold in each of malloc's arenas (one per thread that allocated,
// as in `batch -j N` or `validate -j N`).
//
// Called first thing by the pathwarp executables and benchmarks; a program
// linking the libraries may call it too (it changes only how memory is
// obtained, never a result). The libraries never call it themselves.
#ifndef PATHWARP_TOOLS_ALLOCATOR_H_
#define PATHWARP_TOOLS_ALLOCATOR_H_

namespace pathwarp {

// true when every setting took effect (false on a C library other than
// glibc, where it does nothing).
bool TuneAllocator();

}  // namespace pathwarp

#endif  // PATHWARP_TOOLS_ALLOCATOR_H_
