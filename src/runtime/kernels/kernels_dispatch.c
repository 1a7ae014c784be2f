/* Picks the kernel table once per rig: the CPU is asked here, never per call. */
#include "runtime/kernels/kernels.h"

#include <stddef.h>

/* Whether this CPU runs the instructions of `simd` (compiled-in paths only). */
static int ga__cpu_has(int simd) {
    switch (simd) {
    case GA__SIMD_SCALAR: return 1;
#ifdef GA__KERNELS_SSE2
    case GA__SIMD_SSE2: return 1; /* compiled for a target that has it */
#endif
#ifdef GA__KERNELS_AVX2
    case GA__SIMD_AVX2: return __builtin_cpu_supports("avx2");
#endif
#ifdef GA__KERNELS_AVX512
    case GA__SIMD_AVX512: return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
#endif
    default: return 0;
    }
}

const ga__kernels* ga__kernels_get(int simd) {
    if (!ga__cpu_has(simd)) return NULL;
    switch (simd) {
#ifdef GA__KERNELS_SSE2
    case GA__SIMD_SSE2: return &ga__kernels_sse2;
#endif
#ifdef GA__KERNELS_AVX2
    case GA__SIMD_AVX2: return &ga__kernels_avx2;
#endif
#ifdef GA__KERNELS_AVX512
    case GA__SIMD_AVX512: return &ga__kernels_avx512;
#endif
    default: return &ga__kernels_scalar;
    }
}

const ga__kernels* ga__kernels_best(void) {
    for (int simd = GA__SIMD_COUNT - 1; simd > GA__SIMD_SCALAR; simd--) {
        const ga__kernels* kernels = ga__kernels_get(simd);
        if (kernels) return kernels;
    }
    return &ga__kernels_scalar;
}

ga__simd ga__simd_best(void) { return ga__kernels_best()->simd; }
