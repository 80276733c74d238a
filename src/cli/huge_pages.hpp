// The program's memory on kernels that give transparent huge pages only to those who ask.
#pragma once

namespace reuleaux::cli {

/// Normals of a large scan touch a few hundred MB of fresh memory, and with 4 KiB pages every
/// first touch is a page fault: a quarter of the time of a 200 000-point scan on a virtual machine
/// (measured: 33 000 faults, 0.80 s; with huge pages 4 400 faults, 0.55 s). glibc backs its heap
/// with huge pages when the tunable glibc.malloc.hugetlb=1 is set, which it reads only at start-up:
/// so, when the kernel's transparent huge pages are "madvise" (they are then given to whoever asks)
/// and the user has set no GLIBC_TUNABLES of their own, the program executes itself again once
/// with it set. Nothing changes when the exec fails, on "always" or "never", or off Linux.
void reexec_with_huge_pages(char** argv);

}  // namespace reuleaux::cli
