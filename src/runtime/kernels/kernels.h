/* The runtime's inner loops, one file per instruction set, behind one table of function pointers.
 * A rig picks its table once, at creation (ga__kernels_select), and ga_sample / ga_pose_world call
 * through it: no CPU test per call and no global state. Every table gives the same bits: each kernel
 * performs the float operations of the scalar reference (kernels_scalar.c) in the same order, and the
 * kernel files are compiled without FMA contraction (-ffp-contract=off; the intrinsics are separate
 * multiplies and adds).
 *
 * Adding an instruction set (WASM SIMD128, NEON) means adding kernels_NAME.c defining
 * `const ga__kernels ga__kernels_NAME`, a GA__KERNELS_NAME switch below, an entry in ga__simd and a
 * line in kernels_dispatch.c. */
#ifndef GA_KERNELS_H
#define GA_KERNELS_H

#include <stdint.h>

/* Which kernel files are compiled in. SSE2 is the x86-64 baseline; AVX2 and AVX-512 (F and VL) are
 * compiled with target attributes and chosen at run time, so the library runs on any x86-64.
 * GA_NO_SIMD leaves only the scalar reference; GA_NO_AVX2 / GA_NO_AVX512 leave one wide path out. */
#if defined(__SSE2__) && !defined(GA_NO_SIMD)
#    define GA__KERNELS_SSE2 1
#endif
#if defined(GA__KERNELS_SSE2) && defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) &&                   \
    (defined(__clang__) ? __clang_major__ >= 8 : __GNUC__ >= 8)
#    if !defined(GA_NO_AVX2)
#        define GA__KERNELS_AVX2 1
#    endif
#    if !defined(GA_NO_AVX512)
#        define GA__KERNELS_AVX512 1
#    endif
#endif

/* The instruction sets, in order of preference (the tests compare every one against the scalar). */
typedef enum ga__simd {
    GA__SIMD_SCALAR = 0,
    GA__SIMD_SSE2 = 1,
    GA__SIMD_AVX2 = 2,
    GA__SIMD_AVX512 = 3,
    GA__SIMD_COUNT = 4
} ga__simd;

/* out[i] = v0[i] + u * (v1[i] - v0[i]) for i < count (LINEAR translations and scales). */
typedef void (*ga__lerp_run_fn)(const float* v0, const float* v1, uint32_t count, float u, float* out);

/* `count` LINEAR rotations between component-major keys a (key k) and b (key k + 1): component c of
 * rotation i at a[c * count + i]. exact = 0: spec slerp at u, renormalized (ga__quat_slerp_lane);
 * exact = 1: key a normalized (b is not read). Rotation i is written to rotations + targets[i]. */
typedef void (*ga__slerp_batch_fn)(const float* a, const float* b, uint32_t count, float u, int exact,
                                   const uint32_t* targets, float* rotations);

/* World matrices of `count` slots in parent-first order: out[16 * slot] = out[16 * parent] x T R S
 * (column-major 4x4, last row written as 0 0 0 1); parents[slot] < slot or -1. */
typedef void (*ga__world_fn)(const int32_t* parents, const float* translations, const float* rotations,
                             const float* scales, uint32_t count, float* out);

/* The world pass of 8 instances of one rig at once (instance-major: SIMD lane i is instance i): the
 * bits of ga__world_fn for each. translations[i] .. outs[i] are instance i's arrays. */
typedef void (*ga__world_x8_fn)(const int32_t* parents, uint32_t count, const float* const* translations,
                                const float* const* rotations, const float* const* scales, float* const* outs);

typedef struct ga__kernels {
    ga__simd simd;
    const char* name; /* "scalar", "sse2", "avx2", "avx512" */
    ga__lerp_run_fn lerp_run;
    ga__slerp_batch_fn slerp_batch;
    ga__world_fn world;
    ga__world_x8_fn world_x8; /* NULL: batches run `world` per instance */
} ga__kernels;

extern const ga__kernels ga__kernels_scalar;
#ifdef GA__KERNELS_SSE2
extern const ga__kernels ga__kernels_sse2;
#endif
#ifdef GA__KERNELS_AVX2
extern const ga__kernels ga__kernels_avx2;
#endif
#ifdef GA__KERNELS_AVX512
extern const ga__kernels ga__kernels_avx512;
#endif

/* The table of `simd`, or NULL when it is not compiled in or this CPU lacks the instructions. */
const ga__kernels* ga__kernels_get(int simd);
/* The best table this CPU runs (never NULL). */
const ga__kernels* ga__kernels_best(void);
/* The best instruction set this CPU runs (ga__kernels_best()->simd). */
ga__simd ga__simd_best(void);

#endif /* GA_KERNELS_H */
