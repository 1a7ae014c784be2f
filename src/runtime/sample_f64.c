/* Double-precision reference sampling: a raw clip's float keys interpolated in double into a double
 * pose (ga_pose_f64), for tools and checks. The float sampler (sample.c) rounds every local value to
 * float; on long chains under large scales those roundings add up to more than 1e-5 in the world
 * matrices, where a spec reference that interpolates and composes in double does not. This path
 * follows the clip builder's track rules (clip.c) and the sampler's semantics (sample.c), in plain
 * scalar double code: no batches, no kernels, a binary search per track. */
#include "runtime/anim_math.h"
#include "runtime/runtime.h"

#include <math.h>

/* Where one track writes, after the checks ga_clip_create_from_raw makes. */
typedef struct ga__track_f64 {
    uint32_t bank;       /* ga_bank */
    uint32_t offset;     /* first double in the bank */
    uint32_t components; /* doubles per value */
    bool rotation;       /* a node rotation: slerp, renormalized results */
} ga__track_f64;

static double* ga__pose_f64_bank(const ga_pose_f64* pose, uint32_t bank) {
    switch (bank) {
    case GA_BANK_TRANSLATION: return pose->translations;
    case GA_BANK_ROTATION: return pose->rotations;
    case GA_BANK_SCALE: return pose->scales;
    case GA_BANK_WEIGHTS: return pose->weights;
    case GA_BANK_PROPERTY: return pose->properties;
    default: return NULL;
    }
}

/* The doubles of every bank, then one uint32_t per morph weight (the scratch of ga_sample_raw_f64). */
static size_t ga__pose_f64_doubles(const ga_rig* rig) {
    size_t total = 0;
    for (uint32_t bank = 0; bank < GA_BANK_COUNT; bank++) total += rig->bank_floats[bank];
    return total + ((size_t)rig->total_weights + 1) / 2;
}

void ga_pose_f64_reset(const ga_rig* rig, ga_pose_f64* pose) {
    if (!rig || !pose) return;
    for (uint32_t bank = 0; bank < GA_BANK_COUNT; bank++) {
        double* out = ga__pose_f64_bank(pose, bank);
        const float* rest = rig->rest_banks[bank];
        if (!out) continue;
        for (uint32_t i = 0; i < rig->bank_floats[bank]; i++) out[i] = rest ? (double)rest[i] : 0.0;
    }
}

ga_result ga_pose_f64_create(const ga_rig* rig, const ga_allocator* allocator, ga_pose_f64* out_pose) {
    if (!out_pose) return GA_ERROR_INVALID_ARGUMENT;
    memset(out_pose, 0, sizeof *out_pose);
    if (!rig) return GA_ERROR_INVALID_ARGUMENT;
    const ga_allocator a = ga__allocator_or_default(allocator); /* NULL: malloc/free */
    double* block = (double*)ga__calloc_array(&a, ga__pose_f64_doubles(rig), sizeof(double));
    if (!block) return GA_ERROR_OUT_OF_MEMORY;
    /* one block, banks in ga_bank order; translations first (ga_pose_f64_destroy frees it) */
    double* next = block;
    double** banks[GA_BANK_COUNT] = {&out_pose->translations, &out_pose->rotations, &out_pose->scales,
                                     &out_pose->weights, &out_pose->properties};
    for (uint32_t bank = 0; bank < GA_BANK_COUNT; bank++) {
        const uint32_t count = rig->bank_floats[bank];
        *banks[bank] = count || bank == GA_BANK_TRANSLATION ? next : NULL;
        next += count;
    }
    out_pose->weight_owners = rig->total_weights ? (uint32_t*)(void*)next : NULL;
    ga_pose_f64_reset(rig, out_pose);
    return GA_SUCCESS;
}

void ga_pose_f64_destroy(const ga_allocator* allocator, ga_pose_f64* pose) {
    if (!pose) return;
    const ga_allocator a = ga__allocator_or_default(allocator); /* NULL: malloc/free */
    ga__free(&a, pose->translations);
    memset(pose, 0, sizeof *pose);
}

/* ---- the clip builder's track checks (clip.c: ga__plan_track) ---- */

/* False when ga_clip_create_from_raw leaves the track out (it reports why; this path is silent). The key
 * times are not checked here (that is O(keys) per call): ga_raw_clip_create makes them valid. */
static bool ga__plan_track_f64(const ga_rig* rig, const ga_raw_track* track, ga__track_f64* out) {
    ga_path path = track->path;
    uint32_t slot = 0;
    out->rotation = false;
    if (path == GA_PATH_POINTER) {
        const int32_t index =
            track->pointer.data ? ga__rig_find_property(rig, track->pointer.data, track->pointer.length) : -1;
        if (index < 0) return false;
        const ga__rig_property* property = &rig->properties[index];
        if (property->bank != GA_BANK_PROPERTY && property->type != GA_PROPERTY_FLOAT) {
            path = (ga_path)property->bank; /* a node's whole T, R, S or weights: the classic track */
            slot = (uint32_t)property->slot;
        } else {
            const bool discrete = property->type == GA_PROPERTY_INT || property->type == GA_PROPERTY_BOOL;
            if (discrete && track->interpolation != GA_INTERPOLATION_STEP) return false;
            out->bank = property->bank;
            out->offset = property->offset;
            out->components = property->width;
        }
    } else if ((uint32_t)path > GA_PATH_WEIGHTS || track->node < 0 || (uint32_t)track->node >= rig->node_count) {
        return false;
    } else {
        slot = (uint32_t)rig->node_slot[track->node];
    }
    if (path != GA_PATH_POINTER) {
        out->bank = (uint32_t)path; /* node banks are numbered as the paths */
        out->rotation = path == GA_PATH_ROTATION;
        switch (path) {
        case GA_PATH_ROTATION:
            out->offset = 4 * slot;
            out->components = 4;
            break;
        case GA_PATH_WEIGHTS:
            out->offset = rig->weights_offset[slot];
            out->components = rig->weights_count[slot];
            break;
        default:
            out->offset = 3 * slot;
            out->components = 3;
            break;
        }
    }
    return out->components != 0 && track->components == out->components &&
           (uint32_t)track->interpolation <= GA_INTERPOLATION_CUBICSPLINE && track->key_count != 0 && track->times &&
           track->values;
}

/* Of overlapping tracks the clip keeps the later one and leaves the earlier one's floats at rest.
 * ga_raw_clip_create already drops channels with the same target, and equal targets written in order
 * give the later values anyway; what remains is a partial overlap of morph weights (a node's weights
 * and one of them, /nodes/N/weights/K). owners[f] = the last track writing weight f. */
static void ga__weight_owners_f64(const ga_rig* rig, const ga_raw_clip* raw, uint32_t* owners) {
    for (uint32_t t = 0; t < raw->track_count; t++) {
        ga__track_f64 plan;
        if (!ga__plan_track_f64(rig, &raw->tracks[t], &plan) || plan.bank != GA_BANK_WEIGHTS) continue;
        for (uint32_t f = plan.offset; f < plan.offset + plan.components; f++) owners[f] = t;
    }
}

static bool ga__overridden_f64(const uint32_t* owners, uint32_t t, const ga__track_f64* plan) {
    if (plan->bank != GA_BANK_WEIGHTS) return false;
    for (uint32_t f = plan->offset; f < plan->offset + plan->components; f++)
        if (owners[f] != t) return true;
    return false;
}

/* ---- evaluation in double (sample.c's semantics) ---- */

/* q / |q|; a zero or non-finite length gives the identity (as ga__quat_normalize4). */
static void ga__quat_normalize_f64(const double* q, double* out) {
    const double length_squared = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    if (!(length_squared > 0.0) || !isfinite(length_squared)) {
        out[0] = out[1] = out[2] = 0.0;
        out[3] = 1.0;
        return;
    }
    const double inverse = 1.0 / sqrt(length_squared);
    for (int i = 0; i < 4; i++) out[i] = q[i] * inverse;
}

/* Spec slerp of the stored keys: short path by the sign of the dot product, weights
 * sin((1 - u) a) / sin a and sin(u a) / sin a, the result renormalized (as ga__quat_slerp_lane). */
static void ga__quat_slerp_f64(const float* a, const float* b, double u, double* out) {
    const double d = (double)a[0] * b[0] + (double)a[1] * b[1] + (double)a[2] * b[2] + (double)a[3] * b[3];
    const double sign = signbit(d) ? -1.0 : 1.0;
    const double abs_d = fmin(d * sign, 1.0);
    const double angle = acos(abs_d);
    const double sin_angle = sin(angle);
    double w0 = 1.0 - u, w1 = u;
    if (sin_angle > 1e-12) { /* below, both weights equal the linear ones to double precision */
        w0 = sin((1.0 - u) * angle) / sin_angle;
        w1 = sin(u * angle) / sin_angle;
    }
    w1 *= sign;
    double q[4];
    for (int i = 0; i < 4; i++) q[i] = w0 * a[i] + w1 * b[i];
    ga__quat_normalize_f64(q, out);
}

/* Interval of `time` in the track's keys (sample.c: ga__locate): key k as-is (exact), or k -> k+1 at u. */
typedef struct ga__span_f64 {
    uint32_t k;
    bool exact;
    double u, segment;
} ga__span_f64;

static ga__span_f64 ga__locate_f64(const float* times, uint32_t count, double time) {
    ga__span_f64 span = {0, true, 0.0, 0.0};
    if (time <= times[0]) return span;
    if (time >= times[count - 1]) {
        span.k = count - 1;
        return span;
    }
    uint32_t low = 0, size = count - 1; /* largest k with times[k] <= time, in [low, low + size) */
    while (size > 1) {
        const uint32_t half = size / 2;
        if (times[low + half] <= time) low += half;
        size -= half;
    }
    span.k = low;
    span.segment = (double)times[low + 1] - (double)times[low];
    span.u = (time - (double)times[low]) / span.segment;
    span.exact = span.u == 0.0;
    return span;
}

static void ga__eval_track_f64(const ga_raw_track* track, const ga__track_f64* plan, double time, double* out) {
    const uint32_t n = plan->components;
    const bool cubic = track->interpolation == GA_INTERPOLATION_CUBICSPLINE;
    const size_t stride = cubic ? 3 * (size_t)n : n;
    const ga__span_f64 span = ga__locate_f64(track->times, track->key_count, time);
    const float* key0 = track->values + span.k * stride;
    if (span.exact || track->interpolation == GA_INTERPOLATION_STEP) {
        const float* value = key0 + (cubic ? n : 0); /* STEP holds v_k on [t_k, t_k+1) */
        double q[4];
        for (uint32_t i = 0; i < n; i++) (plan->rotation ? q : out)[i] = value[i];
        if (plan->rotation) ga__quat_normalize_f64(q, out);
        return;
    }
    const float* key1 = key0 + stride;
    const double u = span.u;
    if (!cubic) {
        if (plan->rotation) ga__quat_slerp_f64(key0, key1, u, out);
        else
            for (uint32_t i = 0; i < n; i++) out[i] = (double)key0[i] + u * ((double)key1[i] - (double)key0[i]);
        return;
    }
    /* Hermite of Appendix C: v_k, b_k (out-tangent of k), v_k+1, a_k+1 (in-tangent of k+1), the
     * tangents multiplied by t_k+1 - t_k */
    const double u2 = u * u, u3 = u2 * u;
    const double h_value0 = 2.0 * u3 - 3.0 * u2 + 1.0, h_tangent0 = span.segment * (u3 - 2.0 * u2 + u);
    const double h_value1 = -2.0 * u3 + 3.0 * u2, h_tangent1 = span.segment * (u3 - u2);
    const float *v0 = key0 + n, *b0 = key0 + 2 * (size_t)n, *a1 = key1, *v1 = key1 + n;
    double q[4];
    for (uint32_t i = 0; i < n; i++)
        (plan->rotation ? q : out)[i] = h_value0 * v0[i] + h_tangent0 * b0[i] + h_value1 * v1[i] + h_tangent1 * a1[i];
    if (plan->rotation) ga__quat_normalize_f64(q, out);
}

ga_result ga_sample_raw_f64(const ga_rig* rig, const ga_raw_clip* raw, double time, ga_pose_f64* pose) {
    if (!rig || !raw || !pose || (raw->track_count && !raw->tracks) || (rig->total_weights && !pose->weight_owners))
        return GA_ERROR_INVALID_ARGUMENT;
    ga_pose_f64_reset(rig, pose);
    if (rig->total_weights) ga__weight_owners_f64(rig, raw, pose->weight_owners);
    const double t = time > 0.0 ? time : 0.0; /* ga_sample clamps to [0, duration]; NaN counts as 0. Past
                                               * the duration every track holds its last key anyway. */
    for (uint32_t i = 0; i < raw->track_count; i++) {
        const ga_raw_track* track = &raw->tracks[i];
        ga__track_f64 plan;
        if (!ga__plan_track_f64(rig, track, &plan) || ga__overridden_f64(pose->weight_owners, i, &plan)) continue;
        double* bank = ga__pose_f64_bank(pose, plan.bank);
        if (bank) ga__eval_track_f64(track, &plan, t, bank + plan.offset);
    }
    return GA_SUCCESS;
}
