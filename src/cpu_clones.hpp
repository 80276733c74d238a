// Run-time dispatch for the hot loops (moment kernels, neighbourhood blocks): a function marked
// REULEAUX_CPU_CLONES is compiled three times, for the x86-64 baseline (SSE2), for Haswell-class
// CPUs (AVX2 + FMA, x86-64-v3) and for AVX-512 ones (x86-64-v4: the same 256-bit vectors, but 32
// registers instead of 16, which the two-rows-of-C passes need), and the loader picks one by the
// CPU it runs on (GCC function multi-versioning, an ifunc): the default build stays portable, no
// -march=native. Elsewhere there is one portable version. Private to src/.
#pragma once

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__gnu_linux__)
#define REULEAUX_CPU_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define REULEAUX_CPU_CLONES
#endif

namespace reuleaux::simd {

// Four lanes of doubles as a GCC/Clang vector: one AVX register in the AVX2 and AVX-512 clones,
// two SSE2 registers in the baseline one. `Quad` loads from any 8-byte aligned address. Helpers
// taking or returning it are always inlined, so -Wpsabi's warning about passing such vectors by
// value between differently compiled functions does not apply; the warning is silenced for the
// rest of any file that includes this header (only kernel files do).
#pragma GCC diagnostic ignored "-Wpsabi"
typedef double Quad __attribute__((vector_size(32), aligned(8)));
[[gnu::always_inline]] inline Quad load(const double* x) { return *reinterpret_cast<const Quad*>(x); }
[[gnu::always_inline]] inline void store(double* x, const Quad& v) { *reinterpret_cast<Quad*>(x) = v; }

}  // namespace reuleaux::simd
