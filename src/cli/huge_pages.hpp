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
/// A second start costs what the first did (≈ 28 ms here, most of it the dynamic loader binding
/// PostgreSQL's, assimp's and Ipopt's libraries), more than a small part's whole analysis, so it
/// is paid only when worth_huge_pages says so.
void reexec_with_huge_pages(char** argv);

/// Input of at least this many bytes repays the second start (measured on noisy xyz clouds, one
/// thread): 20 000 points (0.7 MB) save 17 ms of page faults with huge pages, less than the 28 ms
/// the exec costs; 40 000 (1.5 MB) save 45 ms, 100 000 (3.7 MB) 85 ms, 200 000 0.3 s.
inline constexpr unsigned long long kHugePagesMinBytes = 1ull << 20;

/// Whether the arguments name a folder (a batch) or files of kHugePagesMinBytes or more in all.
bool worth_huge_pages(char** argv);

}  // namespace reuleaux::cli
