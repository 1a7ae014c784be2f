/* Sampling the compact batches of a GA_CLIP_KEYS_COMPACT clip (clip_compact.c): both keys decoded
 * to float by the rig's kernels (the decode is exact integer-to-float conversion, one multiply and
 * add, or the smallest-three square root: the same bits on every path), then the float clip's
 * interpolation: the lerp of ga__lerp_run_fn, and the rig's slerp kernel on the decoded rotations.
 * Allocation-free: decoded rotations go through a fixed stack buffer in chunks. */
#include "runtime/anim_math.h"
#include "runtime/kernels/kernels.h"
#include "runtime/runtime.h"

/* Rotations decoded per slerp kernel call. */
enum { GA__COMPACT_CHUNK = 128 };

static void ga__sample_compact_rotations(const ga_clip* clip, const ga__batch* batch, const int16_t* key0,
                                         const int16_t* key1, int exact, float u, float* rotations,
                                         const ga__kernels* kernels) {
    float a[4 * GA__COMPACT_CHUNK], b[4 * GA__COMPACT_CHUNK];
    const uint32_t count = batch->count;
    const uint32_t chunks = (count + GA__COMPACT_CHUNK - 1) / GA__COMPACT_CHUNK;
    const uint32_t size = (count + chunks - 1) / chunks; /* even chunks: no short tail for the wide kernels */
    for (uint32_t first = 0; first < count; first += size) {
        const uint32_t n = count - first < size ? count - first : size;
        kernels->compact_rotations(key0, count, first, n, a);
        if (!exact) kernels->compact_rotations(key1, count, first, n, b);
        kernels->slerp_batch(a, exact ? a : b, n, u, exact, clip->slerp_targets + batch->target + first, rotations);
    }
}

void ga__sample_compact_batch(const ga_clip* clip, const ga__time_group* group, const ga__batch* batch, uint32_t k,
                              int exact, float u, float* const* banks, const ga__kernels* kernels) {
    const int16_t* key0 = group->compact_keys + (size_t)k * group->compact_lanes + batch->offset;
    const int16_t* key1 = exact ? key0 : key0 + group->compact_lanes; /* k + 1 exists unless exact */
    switch ((ga__batch_type)batch->type) {
    case GA__BATCH_COMPACT_LERP3:
        kernels->compact_lerp(clip->compact_ranges + batch->range, key0, key1, batch->count, exact, u,
                              banks[batch->bank] + batch->target);
        break;
    case GA__BATCH_COMPACT_STEP3:
        kernels->compact_lerp(clip->compact_ranges + batch->range, key0, key0, batch->count, 1, u,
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
