// Process-wide settings of glibc's malloc for pathwarp's executables.
//
// A plan allocates and frees a few large blocks: the global search's
// obstacle grid and node pool, the dense check's integrators, the exchange
// method's finer problems. With glibc's defaults each block above the
// (dynamic) mmap threshold comes fresh from the kernel and goes back to it
// when freed, and the heap's top is trimmed, so the next plan touches new
// pages again; on the virtual machines measured, those page faults took
// 18 of the 41 ms of building and running one global search and a tenth of
// the randomized benchmark's median plan (docs/performance.md, "Memory
// from the kernel"). TuneAllocator keeps blocks up to 32 MB in the heap and
// the heap's freed memory in the process, so repeated plans reuse pages the
// process already has.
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
