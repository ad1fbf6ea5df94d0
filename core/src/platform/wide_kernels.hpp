// The wide (AVX2) kernels of the wind: each is a copy of a plain loop doing the same operations in
// the same order eight values at a time, so it gives the plain loop's values to the bit (no fused
// multiply-add: -ffp-contract=off; no reassociation: no -ffast-math). They are compiled for the
// AVX2 target function by function and run only where the CPU has it, so the binary still runs
// on any x86-64 (and elsewhere the plain loops run).
#pragma once

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define KENKA_AVX2_KERNELS 1
#else
#define KENKA_AVX2_KERNELS 0
#endif

// The chains' loops (double precision, through Eigen) compiled twice, for AVX2 and for any
// x86-64, the one the CPU can run picked at load time: the same operations in the same order
// either way (no fused multiply-add, no reassociation), so the same bits; the AVX2 copy runs
// fewer instructions (three-operand encodings, wider packed loops). Left out under clang and the
// sanitizers: the sanitizer build then checks the plain copy, the one every other CPU runs.
#if KENKA_AVX2_KERNELS && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define KENKA_CHAIN_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define KENKA_CHAIN_CLONES
#endif
// A part of such a function, split out to be read apart: compiled into each copy of its caller,
// as it was before the split (a call of its own would run the plain copy from the AVX2 one).
#if defined(__GNUC__)
#define KENKA_PART_OF_CLONES __attribute__((always_inline)) inline
#else
#define KENKA_PART_OF_CLONES inline
#endif

namespace kenka::detail {

#if KENKA_AVX2_KERNELS
inline bool cpu_has_avx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}
#endif

}  // namespace kenka::detail
