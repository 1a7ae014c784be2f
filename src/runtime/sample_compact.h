/* Sampling the compact batches of a GA_CLIP_KEYS_COMPACT clip (clip_compact.c): both keys decoded
 * to float by the rig's kernels (the decode is exact integer-to-float conversion, one multiply and
 * add, or the smallest-three square root: the same bits on every path). Translations and scales
 * are lerped in lane space, then mid + lane * step; rotations are decoded and slerped by
 * ga__slerp_batch_fn. Allocation-free. Inline in sample.c's batch loop (a call per batch cost more than
 * the switch). */
#ifndef GA_SAMPLE_COMPACT_H
#define GA_SAMPLE_COMPACT_H
#include "runtime/kernels/kernels.h"
#include "runtime/runtime.h"

/* Evaluates one GA__BATCH_COMPACT_* batch of `group` at key k (exact: k as-is; else k -> k+1 at u). */
static inline void ga__sample_compact_batch(const ga_clip* clip, const ga__time_group* group, const ga__batch* batch,
                                            uint32_t k, int exact, float u, float* const* banks,
                                            const ga__kernels* kernels) {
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
        kernels->compact_slerp(key0, key1, batch->count, u, exact, clip->slerp_targets + batch->target,
                               banks[GA_BANK_ROTATION]);
        break;
    case GA__BATCH_COMPACT_STEP_ROTATION:
        kernels->compact_slerp(key0, key0, batch->count, u, 1, clip->slerp_targets + batch->target,
                               banks[GA_BANK_ROTATION]);
        break;
    case GA__BATCH_TRACKS:
    case GA__BATCH_LERP3:
    case GA__BATCH_SLERP: break; /* float batches: sample.c */
    }
}

#endif /* GA_SAMPLE_COMPACT_H */
