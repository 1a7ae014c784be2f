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

/* ---- the mixer's blending (mixer.c), three.js PropertyMixer semantics over runs of a pose bank ----
 * A run is `count` consecutive items one layer drives with one weight (> 0): floats for vectors, x y z w
 * quaternions for rotations. `cumulative` holds the weight sum of item i at cumulative[i] (for
 * quaternions one float each, contiguous).
 * Quaternions mix as three's slerpFlat: unchanged when equal, lerp + normalize at |dot| >= 0.9995, else
 * the runtime's slerp (ga__quat_slerp_lane at t; within 3e-7 of sin-based slerp). */

/* Normal layer (PropertyMixer.accumulate): c = cumulative + weight, t = weight / c; value := lerp or
 * slerp(value, incoming, t) (t == 1, the first layer: a copy), cumulative := c. */
typedef void (*ga__mix_fn)(float* value, const float* incoming, float weight, float* cumulative, uint32_t count);

/* Additive layer (accumulateAdditive), additive := identity first (cumulative == 0), then vectors
 * additive += (incoming - reference) * weight, quaternions additive := slerp(additive,
 * additive * (reference * incoming), weight) (reference: the conjugated reference rotation; weight 1:
 * the product); cumulative += weight. */
typedef void (*ga__mix_additive_fn)(float* additive, const float* incoming, const float* reference, float weight,
                                    float* cumulative, uint32_t count);

/* PropertyMixer.apply: below a weight sum of GA__MIX_FULL, value := mix(value, original, 1 - sum);
 * with additive weight > 0, value := value + additive (quaternions value * additive); then both
 * weight sums := 0. */
typedef void (*ga__mix_apply_fn)(float* value, const float* original, const float* additive, float* cumulative,
                                 float* cumulative_additive, uint32_t count);

/* ---- the same over a *segment*: items every layer drives with one weight, so that the weight sums
 * are scalars the mixer keeps (mixer.c), not per-item arrays ---- */

/* Normal layer or rest fill with t in (0, 1) (t == 1 is a copy, done by the caller): vectors
 * value := value * (1 - t) + incoming * t, quaternions value := slerpFlat(value, incoming, t).
 * Quaternion segments need not be contiguous: quaternion j is at float at[j] of each bank pointer. */
typedef void (*ga__mix_blend_fn)(float* value, const float* incoming, float t, uint32_t count);
typedef void (*ga__mix_blend_quats_fn)(float* value, const float* incoming, const uint32_t* at, float t,
                                       uint32_t count);

/* The only additive layer of a segment, applied at once (after rest fill): vectors value := value +
 * (incoming - reference) * weight; quaternions value := value * A with delta = reference * incoming and
 * A = delta at weight 1, else slerpFlat(identity, delta, weight). */
typedef void (*ga__mix_add_fn)(float* value, const float* incoming, const float* reference, float weight,
                               uint32_t count);
typedef void (*ga__mix_add_quats_fn)(float* value, const float* incoming, const float* reference, const uint32_t* at,
                                     float weight, uint32_t count);

/* One of several additive layers of a segment: first: additive := the A (or (incoming - reference) *
 * weight) of ga__mix_add_fn; else vectors additive += (incoming - reference) * weight, quaternions
 * additive := slerpFlat(additive, additive * delta, weight) (weight 1: the product). */
typedef void (*ga__mix_accumulate_additive_fn)(float* additive, const float* incoming, const float* reference,
                                               float weight, int first, uint32_t count);
typedef void (*ga__mix_accumulate_additive_quats_fn)(float* additive, const float* incoming, const float* reference,
                                                     const uint32_t* at, float weight, int first, uint32_t count);

/* Applies an accumulated additive: value := value + additive (quaternions value * additive). */
typedef void (*ga__mix_combine_fn)(float* value, const float* additive, uint32_t count);
typedef void (*ga__mix_combine_quats_fn)(float* value, const float* additive, const uint32_t* at, uint32_t count);

/* A weight sum from here on counts as 1 (1 - 6e-8 in float): the rest fill of a cross-fade whose
 * float32 weights sum to 1 within rounding changes nothing and is skipped. */
#define GA__MIX_FULL 0.99999994f
/* The world pass of 8 instances of one rig at once (instance-major: SIMD lane i is instance i): the
 * bits of ga__world_fn for each. translations[i] .. outs[i] are instance i's arrays. */
typedef void (*ga__world_x8_fn)(const int32_t* parents, uint32_t count, const float* const* translations,
                                const float* const* rotations, const float* const* scales, float* const* outs);

/* ---- GA_CLIP_KEYS_COMPACT keys (runtime/clip_compact.c) ---- */

/* A smallest-three rotation lane (runtime.h) with its low bit cleared, to float: the lane times this. */
#define GA__COMPACT_ROTATION_SCALE (0.70710678118654752440f / 32766.0f)

/* `count` LINEAR (or, exact, STEP) rotations between two keys' smallest-three lanes a[count] b[count]
 * c[count] (runtime.h): each decoded (ga__compact_rotations_scalar), then ga__slerp_batch_fn on them. */
typedef void (*ga__compact_slerp_fn)(const int16_t* a, const int16_t* b, uint32_t count, float u, int exact,
                                     const uint32_t* targets, float* rotations);

/* `count` compact translation or scale floats of two keys: value i = mid[i] + (float)lane[i] * step[i]
 * (ranges = mid[count], then step[count]); exact: out = key0's values (key1 is not read), else
 * mid[i] + lane * step[i] with lane = l0 + u * (l1 - l0) of the two keys' lanes as floats (the lerp in
 * lane space: one decode per value, and finite where the float lerp of keys +-FLT_MAX overflows). */
typedef void (*ga__compact_lerp_fn)(const float* ranges, const int16_t* key0, const int16_t* key1, uint32_t count,
                                    int exact, float u, float* out);

typedef struct ga__kernels {
    ga__simd simd;
    const char* name; /* "scalar", "sse2", "avx2", "avx512" */
    ga__lerp_run_fn lerp_run;
    ga__slerp_batch_fn slerp_batch;
    ga__world_fn world;
    ga__mix_fn mix_lerp, mix_slerp;
    ga__mix_additive_fn mix_additive_lerp, mix_additive_slerp;
    ga__mix_apply_fn mix_apply_lerp, mix_apply_slerp;
    ga__world_x8_fn world_x8; /* NULL: batches run `world` per instance */
    /* the mixer's blending over segments of one weight (see ga__mix_blend_fn) */
    ga__mix_blend_fn mix_blend_lerp;
    ga__mix_blend_quats_fn mix_blend_slerp;
    ga__mix_add_fn mix_add_lerp;
    ga__mix_add_quats_fn mix_add_slerp;
    ga__mix_accumulate_additive_fn mix_accumulate_additive_lerp;
    ga__mix_accumulate_additive_quats_fn mix_accumulate_additive_slerp;
    ga__mix_combine_fn mix_combine_lerp;
    ga__mix_combine_quats_fn mix_combine_slerp;
    ga__compact_slerp_fn compact_slerp; /* GA_CLIP_KEYS_COMPACT rotations */
    ga__compact_lerp_fn compact_lerp;   /* GA_CLIP_KEYS_COMPACT translations and scales */
} ga__kernels;

/* Mixer kernels shared by several tables: SSE2 runs the scalar ones; AVX-512 the AVX2 per-float ones
 * (the property bank only) and its own segment kernels. */
#define GA__MIX_DECLARE(suffix)                                                                                        \
    void ga__mix_lerp_##suffix(float* value, const float* incoming, float weight, float* cumulative, uint32_t count);  \
    void ga__mix_slerp_##suffix(float* value, const float* incoming, float weight, float* cumulative, uint32_t count); \
    void ga__mix_additive_lerp_##suffix(float* additive, const float* incoming, const float* reference, float weight,  \
                                        float* cumulative, uint32_t count);                                            \
    void ga__mix_additive_slerp_##suffix(float* additive, const float* incoming, const float* reference, float weight, \
                                         float* cumulative, uint32_t count);                                           \
    void ga__mix_apply_lerp_##suffix(float* value, const float* original, const float* additive, float* cumulative,    \
                                     float* cumulative_additive, uint32_t count);                                      \
    void ga__mix_apply_slerp_##suffix(float* value, const float* original, const float* additive, float* cumulative,   \
                                      float* cumulative_additive, uint32_t count);
GA__MIX_DECLARE(scalar)
#define GA__MIX_SEGMENT_DECLARE(suffix)                                                                                \
    void ga__mix_blend_lerp_##suffix(float* value, const float* incoming, float t, uint32_t count);                    \
    void ga__mix_blend_slerp_##suffix(float* value, const float* incoming, const uint32_t* at, float t,                \
                                      uint32_t count);                                                                 \
    void ga__mix_add_lerp_##suffix(float* value, const float* incoming, const float* reference, float weight,          \
                                   uint32_t count);                                                                    \
    void ga__mix_add_slerp_##suffix(float* value, const float* incoming, const float* reference, const uint32_t* at,   \
                                    float weight, uint32_t count);
GA__MIX_SEGMENT_DECLARE(scalar)
/* Several additive layers on one segment are rare: every table runs these. */
void ga__mix_accumulate_additive_lerp_scalar(float* additive, const float* incoming, const float* reference,
                                             float weight, int first, uint32_t count);
void ga__mix_accumulate_additive_slerp_scalar(float* additive, const float* incoming, const float* reference,
                                              const uint32_t* at, float weight, int first, uint32_t count);
void ga__mix_combine_lerp_scalar(float* value, const float* additive, uint32_t count);
void ga__mix_combine_slerp_scalar(float* value, const float* additive, const uint32_t* at, uint32_t count);
/* Rotations [first, first + n) of one key's lanes a[count] b[count] c[count] decoded to x[n] y[n] z[n]
 * w[n] at out: a, b, c = lane (low bit cleared) * GA__COMPACT_ROTATION_SCALE, the largest component
 * sqrt(max(0, 1 - ((a a + b b) + c c))), negated by lane c's low bit, placed by the index in the low
 * bits of lanes a and b. */
void ga__compact_rotations_scalar(const int16_t* lanes, uint32_t count, uint32_t first, uint32_t n, float* out);
void ga__compact_slerp_batch_scalar(const int16_t* a, const int16_t* b, uint32_t count, float u, int exact,
                                    const uint32_t* targets, float* rotations);

/* Rotations decoded per slerp call by ga__compact_slerp_chunks. */
enum { GA__COMPACT_CHUNK = 128 };

/* ga__compact_slerp_fn from a decode (ga__compact_rotations_scalar or a wide one) and a table's slerp:
 * both keys decoded in even chunks (no short tail for the wide kernels) to a stack buffer, then slerped. */
typedef void (*ga__compact_rotations_fn)(const int16_t* lanes, uint32_t count, uint32_t first, uint32_t n, float* out);
static inline void ga__compact_slerp_chunks(ga__compact_rotations_fn decode, ga__slerp_batch_fn slerp, const int16_t* a,
                                            const int16_t* b, uint32_t count, float u, int exact,
                                            const uint32_t* targets, float* rotations) {
    float qa[4 * GA__COMPACT_CHUNK], qb[4 * GA__COMPACT_CHUNK];
    const uint32_t chunks = (count + GA__COMPACT_CHUNK - 1) / GA__COMPACT_CHUNK;
    const uint32_t size = chunks ? (count + chunks - 1) / chunks : 0;
    for (uint32_t first = 0; first < count; first += size) {
        const uint32_t n = count - first < size ? count - first : size;
        decode(a, count, first, n, qa);
        if (!exact) decode(b, count, first, n, qb);
        slerp(qa, exact ? qa : qb, n, u, exact, targets + first, rotations);
    }
}
void ga__compact_lerp_scalar(const float* ranges, const int16_t* key0, const int16_t* key1, uint32_t count, int exact,
                             float u, float* out);

extern const ga__kernels ga__kernels_scalar;
#ifdef GA__KERNELS_SSE2
extern const ga__kernels ga__kernels_sse2;
#endif
#ifdef GA__KERNELS_AVX2
GA__MIX_DECLARE(avx2)
GA__MIX_SEGMENT_DECLARE(avx2)
void ga__compact_rotations_avx2(const int16_t* lanes, uint32_t count, uint32_t first, uint32_t n, float* out);
void ga__compact_slerp_batch_avx2(const int16_t* a, const int16_t* b, uint32_t count, float u, int exact,
                                  const uint32_t* targets, float* rotations);
void ga__compact_lerp_avx2(const float* ranges, const int16_t* key0, const int16_t* key1, uint32_t count, int exact,
                           float u, float* out);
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
