/* Sampling the compact batches of a GA_CLIP_KEYS_COMPACT clip (clip_compact.c): both keys decoded
 * to float, then the float clip's interpolation: the lerp of ga__lerp_run_fn, and the rig's slerp
 * kernel on the decoded rotations. The decode is the same C on every kernel path, so a compact clip
 * gives the same bits on all of them; it allocates nothing (decoded rotations go through a fixed
 * stack buffer in chunks). */
#include "runtime/anim_math.h"
#include "runtime/kernels/kernels.h"
#include "runtime/runtime.h"

/* Rotations decoded per slerp kernel call. */
enum { GA__COMPACT_CHUNK = 128 };

/* A smallest-three lane (runtime.h) without its flag bit, to float. */
GA__ALWAYS_INLINE float ga__rotation_lane(int16_t lane) {
    return (float)(int16_t)(lane & ~1) * GA__COMPACT_ROTATION_SCALE;
}

/* Rotations [first, first + n) of a key's lanes a[count] b[count] c[count] as x[n] y[n] z[n] w[n]. */
static void ga__decode_rotations(const int16_t* restrict lanes, uint32_t count, uint32_t first, uint32_t n,
                                 float* restrict out) {
    const int16_t* la = lanes + first;
    const int16_t* lb = lanes + count + first;
    const int16_t* lc = lanes + 2 * (size_t)count + first;
    for (uint32_t i = 0; i < n; i++) {
        const float a = ga__rotation_lane(la[i]), b = ga__rotation_lane(lb[i]), c = ga__rotation_lane(lc[i]);
        const float rest = 1.0f - ((a * a + b * b) + c * c);
        const float root = sqrtf(rest > 0.0f ? rest : 0.0f);
        const float d = (lc[i] & 1) ? -root : root;
        const int largest = (la[i] & 1) | ((lb[i] & 1) << 1);
        out[i] = largest == 0 ? d : a;
        out[n + i] = largest == 0 ? a : largest == 1 ? d : b;
        out[2 * n + i] = largest <= 1 ? b : largest == 2 ? d : c;
        out[3 * n + i] = largest == 3 ? d : c;
    }
}

static void ga__sample_compact_rotations(const ga_clip* clip, const ga__batch* batch, const int16_t* key0,
                                         const int16_t* key1, int exact, float u, float* rotations,
                                         const ga__kernels* kernels) {
    float a[4 * GA__COMPACT_CHUNK], b[4 * GA__COMPACT_CHUNK];
    const uint32_t count = batch->count;
    const uint32_t chunks = (count + GA__COMPACT_CHUNK - 1) / GA__COMPACT_CHUNK;
    const uint32_t size = (count + chunks - 1) / chunks; /* even chunks: no short tail for the wide kernels */
    for (uint32_t first = 0; first < count; first += size) {
        const uint32_t n = count - first < size ? count - first : size;
        ga__decode_rotations(key0, count, first, n, a);
        if (!exact) ga__decode_rotations(key1, count, first, n, b);
        kernels->slerp_batch(a, exact ? a : b, n, u, exact, clip->slerp_targets + batch->target + first, rotations);
    }
}

/* mid + lane * step per float, then ga__lerp_run_scalar's lerp. */
static void ga__sample_compact_vectors(const float* restrict ranges, const int16_t* restrict key0,
                                       const int16_t* restrict key1, uint32_t count, int exact, float u,
                                       float* restrict out) {
    const float* mid = ranges;
    const float* step = ranges + count;
    if (exact) {
        for (uint32_t i = 0; i < count; i++) out[i] = mid[i] + (float)key0[i] * step[i];
        return;
    }
    for (uint32_t i = 0; i < count; i++) {
        const float v0 = mid[i] + (float)key0[i] * step[i], v1 = mid[i] + (float)key1[i] * step[i];
        out[i] = v0 + u * (v1 - v0);
    }
}

void ga__sample_compact_batch(const ga_clip* clip, const ga__time_group* group, const ga__batch* batch, uint32_t k,
                              int exact, float u, float* const* banks, const ga__kernels* kernels) {
    const int16_t* key0 = group->compact_keys + (size_t)k * group->compact_lanes + batch->offset;
    const int16_t* key1 = exact ? key0 : key0 + group->compact_lanes; /* k + 1 exists unless exact */
    switch ((ga__batch_type)batch->type) {
    case GA__BATCH_COMPACT_LERP3:
        ga__sample_compact_vectors(clip->compact_ranges + batch->range, key0, key1, batch->count, exact, u,
                                   banks[batch->bank] + batch->target);
        break;
    case GA__BATCH_COMPACT_STEP3:
        ga__sample_compact_vectors(clip->compact_ranges + batch->range, key0, key0, batch->count, 1, u,
                                   banks[batch->bank] + batch->target);
        break;
    case GA__BATCH_COMPACT_SLERP:
        ga__sample_compact_rotations(clip, batch, key0, key1, exact, u, banks[GA_BANK_ROTATION], kernels);
        break;
    case GA__BATCH_COMPACT_STEP_ROTATION:
        ga__sample_compact_rotations(clip, batch, key0, key0, 1, u, banks[GA_BANK_ROTATION], kernels);
        break;
    case GA__BATCH_TRACKS:
    case GA__BATCH_LERP3:
    case GA__BATCH_SLERP: break; /* float batches: sample.c */
    }
}
