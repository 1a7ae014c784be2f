/* ga_sample: the pose values no track writes from the rest pose, then every track evaluated at one time
 * exactly per glTF Appendix C. Allocation-free. All decisions that depend on the data (component
 * types, paths, key spacing) were made when the clip was built; the key search runs once per time
 * group, not per track, and the common kinds run as batches: LINEAR translations/scales of
 * consecutive slots as one lerp over contiguous floats, LINEAR rotations as one slerp batch, both run by
 * the rig's kernels (runtime/kernels/). */
#include "runtime/anim_math.h"
#include "runtime/kernels/kernels.h"
#include "runtime/runtime.h"
#include "runtime/sample_compact.h"

/* Where a time falls in a group's keys: copy key k as-is, or interpolate k -> k+1 at u. */
typedef struct ga__key_span {
    uint32_t k;
    int exact;     /* before the first key, after the last, exactly on a key, or a single key */
    float u;       /* (time - t_k) / t_d in (0, 1) when not exact */
    float segment; /* t_d = t_k+1 - t_k */
} ga__key_span;

/* Time clamped to [0, duration]; NaN counts as 0. */
static float ga__clamp_time(float time, float duration) {
    if (!(time > 0.0f)) return 0.0f;
    return time < duration ? time : duration;
}

/* Largest k in [0, count - 2] with times[k] <= time, given times[0] <= time < times[count - 1]. */
static uint32_t ga__binary_search(const float* times, uint32_t count, float time) {
    uint32_t low = 0, size = count - 1; /* the answer is in [low, low + size) */
    while (size > 1) {
        uint32_t half = size / 2;
        if (times[low + half] <= time) low += half;
        size -= half;
    }
    return low;
}

/* The O(1) guess of a uniformly spaced group, corrected by the one step the clip builder guarantees. */
static uint32_t ga__uniform_search(const ga__time_group* group, float time) {
    const float* times = group->times;
    uint32_t k = ga__uniform_guess(time, times[0], group->inverse_spacing, group->key_count - 2);
    if (times[k] > time) return k - 1;
    if (times[k + 1] <= time) return k + 1;
    return k;
}

/* Interval k with times[k] <= time < times[k + 1] for a time strictly inside the key range.
 * The cursor (this group's last interval) is tried first, then the next interval. */
static uint32_t ga__find_interval(const ga__time_group* group, float time, uint32_t* cursor) {
    const float* times = group->times;
    const uint32_t last = group->key_count - 2;
    if (cursor) {
        uint32_t k = *cursor;
        if (k <= last && times[k] <= time) {
            if (time < times[k + 1]) return k;
            if (k < last && time < times[k + 2]) return *cursor = k + 1;
        }
    }
    uint32_t k = group->uniform ? ga__uniform_search(group, time) : ga__binary_search(times, group->key_count, time);
    if (cursor) *cursor = k;
    return k;
}

static ga__key_span ga__locate(const ga__time_group* group, float time, uint32_t* cursor) {
    const float* times = group->times;
    const uint32_t last_key = group->key_count - 1;
    ga__key_span span = {0, 1, 0.0f, 0.0f};
    if (time <= times[0]) return span; /* before (or at) the first key: hold it */
    if (time >= times[last_key]) {
        span.k = last_key; /* after (or at) the last key; also single-key groups */
        return span;
    }
    span.k = ga__find_interval(group, time, cursor);
    span.segment = times[span.k + 1] - times[span.k];
    span.u = (time - times[span.k]) / span.segment;
    span.exact = span.u == 0.0f; /* exactly at t_k: the key's value as-is */
    return span;
}

/* ---- per-track evaluation ---- */

static void ga__copy_key(const ga__track* track, uint32_t key, float* out) {
    const float* value = track->values + (size_t)key * track->stride + track->value_offset;
    if (track->components == 3) {
        const float x = value[0], y = value[1], z = value[2];
        out[0] = x;
        out[1] = y;
        out[2] = z;
    } else if (track->normalize) {
        ga__quat_normalize_to(value, out); /* stored rotations need not be unit */
    } else {
        memcpy(out, value, track->components * sizeof(float));
    }
}

static void ga__eval_lerp3(const float* v0, const float* v1, float u, float* out) {
    const float x = v0[0], y = v0[1], z = v0[2], dx = v1[0] - x, dy = v1[1] - y, dz = v1[2] - z;
    out[0] = x + u * dx;
    out[1] = y + u * dy;
    out[2] = z + u * dz;
}

static void ga__eval_lerp(const float* v0, const float* v1, uint32_t n, float u, float* out) {
    for (uint32_t i = 0; i < n; i++) out[i] = v0[i] + u * (v1[i] - v0[i]);
}

static void ga__eval_cubic(const ga__track* track, uint32_t k, const ga__key_span* span, float* out) {
    const uint32_t n = track->components;
    const float* key0 = track->values + (size_t)k * track->stride; /* a_k, v_k, b_k */
    const float* key1 = key0 + track->stride;                      /* a_k+1, v_k+1, b_k+1 */
    const ga__hermite h = ga__hermite_basis(span->u, span->segment);
    if (track->kind == GA__KIND_CUBIC_ROTATION) {
        float q[4];
        ga__hermite_eval(key0 + 4, key0 + 8, key1 + 4, key1, h, 4, q);
        ga__quat_normalize_to(q, out);
        return;
    }
    ga__hermite_eval(key0 + n, key0 + 2 * n, key1 + n, key1, h, n, out);
}

static void ga__eval_track(const ga__track* track, const ga__key_span* span, float* out) {
    const uint32_t k = span->k;
    if (span->exact || track->kind == GA__KIND_STEP) {
        ga__copy_key(track, k, out); /* STEP holds v_k on [t_k, t_k+1) */
        return;
    }
    const float* v0 = track->values + (size_t)k * track->stride;
    const float* v1 = v0 + track->stride;
    switch ((ga__track_kind)track->kind) {
    case GA__KIND_LERP3: ga__eval_lerp3(v0, v1, span->u, out); break;
    case GA__KIND_LERP: ga__eval_lerp(v0, v1, track->components, span->u, out); break;
    case GA__KIND_SLERP: break; /* component-major keys: evaluated by the SLERP batch only */
    case GA__KIND_CUBIC:
    case GA__KIND_CUBIC_ROTATION: ga__eval_cubic(track, k, span, out); break;
    case GA__KIND_STEP: break;
    }
}

/* memcpy of n floats; the spans are mostly a few floats, where a library call costs more than the
 * copy: 8 and 4 floats per fixed-size memcpy (vector moves), the last 4 overlapping the previous ones
 * (in and out do not alias, so copying a float twice is harmless), 1-3 floats one by one. */
static inline void ga__copy_floats(float* restrict out, const float* restrict in, uint32_t n) {
    if (n < 4) {
        for (uint32_t i = 0; i < n; i++) out[i] = in[i];
        return;
    }
    uint32_t i = 0;
    for (; i + 8 <= n; i += 8) memcpy(out + i, in + i, 8 * sizeof(float));
    if (i + 4 < n) memcpy(out + i, in + i, 4 * sizeof(float));
    if (i < n) memcpy(out + n - 4, in + n - 4, 4 * sizeof(float));
}

/* The batches run on `kernels`, everything else is shared by every instruction set. */
static void ga__sample_with(const ga_clip* clip, float time, uint32_t* cursor, uint32_t flags, ga_pose* pose,
                            const ga__kernels* kernels) {
    const ga_rig* rig = clip->rig;
    float* targets[GA_BANK_COUNT];
    ga__pose_banks(pose, targets);
    for (uint32_t r = 0; !(flags & GA_SAMPLE_TARGETS_ONLY) && r < clip->rest_span_count;
         r++) { /* what no track writes */
        const ga__rest_span* span = &clip->rest_spans[r];
        if (targets[span->bank])
            ga__copy_floats(targets[span->bank] + span->offset, rig->rest_banks[span->bank] + span->offset,
                            span->count);
    }
    const float t = ga__clamp_time(time, clip->duration);
    for (uint32_t g = 0; g < clip->group_count; g++) {
        const ga__time_group* group = &clip->groups[g];
        const uint32_t cursor_before = cursor ? cursor[g] : 0;
        const ga__key_span span = ga__locate(group, t, cursor ? cursor + g : NULL);
#if defined(__GNUC__) || defined(__clang__)
        if (cursor && cursor[g] != cursor_before && span.k + 2 < group->key_count) {
            /* sequential playback moved to a new interval: fetch the key after the next one early */
            const char* ahead = (const char*)(group->values + (size_t)(span.k + 2) * group->key_floats);
            for (size_t offset = 0; offset < (size_t)group->key_floats * sizeof(float); offset += 256) {
                /* 4 lines per step; a prefetch past the key block is harmless (it never faults) */
                __builtin_prefetch(ahead + offset);
                __builtin_prefetch(ahead + offset + 64);
                __builtin_prefetch(ahead + offset + 128);
                __builtin_prefetch(ahead + offset + 192);
            }
        }
#endif
        const float* key0 = group->values + (size_t)span.k * group->key_floats;
        const float* key1 = span.exact ? key0 : key0 + group->key_floats; /* k + 1 exists unless exact */
        const ga__batch* batch = clip->batches + group->first_batch;
        const ga__batch* end = batch + group->batch_count;
        for (; batch < end; batch++) {
            switch ((ga__batch_type)batch->type) {
            case GA__BATCH_LERP3:
                if (span.exact)
                    ga__copy_floats(targets[batch->bank] + batch->target, key0 + batch->offset, batch->count);
                else
                    kernels->lerp_run(key0 + batch->offset, key1 + batch->offset, batch->count, span.u,
                                      targets[batch->bank] + batch->target);
                break;
            case GA__BATCH_SLERP:
                kernels->slerp_batch(key0 + batch->offset, key1 + batch->offset, batch->count, span.u, span.exact,
                                     clip->slerp_targets + batch->target, pose->rotations);
                break;
            case GA__BATCH_TRACKS: {
                const ga__track* track = clip->tracks + batch->offset;
                const ga__track* last = track + batch->count;
                for (; track < last; track++) ga__eval_track(track, &span, targets[track->bank] + track->target);
                break;
            }
            case GA__BATCH_COMPACT_LERP3:
            case GA__BATCH_COMPACT_STEP3:
            case GA__BATCH_COMPACT_SLERP:
            case GA__BATCH_COMPACT_STEP_ROTATION:
                ga__sample_compact_batch(clip, group, batch, span.k, span.exact, span.u, targets, kernels);
                break;
            }
        }
    }
}

void ga__sample_using(const ga_clip* clip, float time, uint32_t* cursor, ga_pose* pose, int simd) {
    ga__sample_ex_using(clip, time, cursor, 0, pose, simd);
}

void ga__sample_ex_using(const ga_clip* clip, float time, uint32_t* cursor, uint32_t flags, ga_pose* pose, int simd) {
    const ga__kernels* kernels = ga__kernels_get(simd);
    ga__sample_with(clip, time, cursor, flags, pose, kernels ? kernels : &ga__kernels_scalar);
}

void ga_sample_ex(const ga_clip* clip, float time, uint32_t* cursor, uint32_t flags, ga_pose* pose) {
    if (!clip || !pose) return;
    ga__sample_with(clip, time, cursor, flags, pose, clip->rig->kernels);
}

void ga_sample(const ga_clip* clip, float time, uint32_t* cursor, ga_pose* pose) {
    if (!clip || !pose) return;
    ga__sample_with(clip, time, cursor, 0, pose, clip->rig->kernels);
}

/* The rig, its kernels and the strides are looked up once per call. Where the kernels have an
 * instance-major world pass (AVX2), groups of 8 instances are sampled one by one, then composed
 * together; the rest run ga_sample + ga_pose_world per instance. */
ga_result ga_sample_world_batch(const ga_sample_batch* batch, uint32_t first, uint32_t end) {
    if (!batch || !batch->clip || !batch->times || !batch->poses) return GA_ERROR_INVALID_ARGUMENT;
    const ga_clip* clip = batch->clip;
    const ga_rig* rig = clip->rig;
    const ga__kernels* kernels = rig->kernels;
    const size_t matrices = 16 * (size_t)rig->node_count;
    const size_t world_stride = batch->world_stride ? batch->world_stride : matrices;
    if (world_stride < matrices) return GA_ERROR_INVALID_ARGUMENT;
    const size_t cursor_stride = clip->track_count;
    if (end > batch->count) end = batch->count;
    uint32_t i = first;
    if (kernels->world_x8 && batch->worlds) { /* 8 instances at a time, the world pass instance-major */
        for (; i + 8 <= end; i += 8) {
            const float *translations[8], *rotations[8], *scales[8];
            float* outs[8];
            for (uint32_t j = 0; j < 8; j++) {
                ga_pose* pose = &batch->poses[i + j];
                ga__sample_with(clip, batch->times[i + j],
                                batch->cursors ? batch->cursors + (i + j) * cursor_stride : NULL, batch->flags, pose,
                                kernels);
                translations[j] = pose->translations;
                rotations[j] = pose->rotations;
                scales[j] = pose->scales;
                outs[j] = batch->worlds + (i + j) * world_stride;
            }
            kernels->world_x8(rig->parents, rig->node_count, translations, rotations, scales, outs);
        }
    }
    for (; i < end; i++) {
        uint32_t* cursor = batch->cursors ? batch->cursors + i * cursor_stride : NULL;
        ga_pose* pose = &batch->poses[i];
        ga__sample_with(clip, batch->times[i], cursor, batch->flags, pose, kernels);
        if (batch->worlds)
            kernels->world(rig->parents, pose->translations, pose->rotations, pose->scales, rig->node_count,
                           batch->worlds + i * world_stride);
    }
    return GA_SUCCESS;
}
