/* The scalar reference kernels: portable C, the definition of every other path's bits. */
#include "runtime/anim_math.h"
#include "runtime/kernels/kernels.h"

static void ga__lerp_run_scalar(const float* restrict v0, const float* restrict v1, uint32_t count, float u,
                                float* restrict out) {
    for (uint32_t i = 0; i < count; i++) out[i] = v0[i] + u * (v1[i] - v0[i]);
}

static void ga__slerp_batch_scalar(const float* a, const float* b, uint32_t count, float u, int exact,
                                   const uint32_t* targets, float* rotations) {
    ga__slerp_coefficients c;
    ga__slerp_coefficients_init(u, &c);
    for (uint32_t i = 0; i < count; i++) {
        float* out = rotations + targets[i];
        if (exact) ga__quat_normalize4(a[i], a[count + i], a[2 * count + i], a[3 * count + i], out);
        else
            ga__quat_slerp_lane(a[i], a[count + i], a[2 * count + i], a[3 * count + i], b[i], b[count + i],
                                b[2 * count + i], b[3 * count + i], &c, out);
    }
}

/* M_world(slot) = M_world(parent) x (T x R x S), in slot order (parents come first). The local matrix
 * stays in its 12 affine entries. Column j of the product is (P0 L0j + P1 L1j) + P2 L2j, the
 * translation column (P0 L03 + P1 L13) + (P2 L23 + P3), P the parent's columns (ga__affine_mul12);
 * the last row is written as the constants 0 0 0 1. */
static void ga__world_scalar(const int32_t* parents, const float* translations, const float* rotations,
                             const float* scales, uint32_t count, float* out) {
    for (uint32_t slot = 0; slot < count; slot++) {
        float local[12];
        ga__trs_to_affine12(translations + 3 * (size_t)slot, rotations + 4 * (size_t)slot, scales + 3 * (size_t)slot,
                            local);
        const int32_t parent = parents[slot];
        if (parent < 0) ga__affine12_to_matrix(local, out + 16 * (size_t)slot);
        else ga__affine_mul12(out + 16 * (size_t)parent, local, out + 16 * (size_t)slot);
    }
}

/* ---- the mixer's blending (see ga__mix_fn) ---- */

/* three's slerpFlat(q, q1, t) into q for t in (0, 1): unchanged when equal; |dot| < 0.9995: the
 * runtime's slerp at t, else lerp on the short path and normalize. */
static void ga__slerp_flat_scalar(float* q, const float* q1, float t) {
    const float x0 = q[0], y0 = q[1], z0 = q[2], w0 = q[3], x1 = q1[0], y1 = q1[1], z1 = q1[2], w1 = q1[3];
    if (x0 == x1 && y0 == y1 && z0 == z1 && w0 == w1) return;
    const float dot = x0 * x1 + y0 * y1 + z0 * z1 + w0 * w1;
    if (fabsf(dot) < 0.9995f) {
        ga__slerp_coefficients c;
        ga__slerp_coefficients_init(t, &c);
        ga__quat_slerp_lane(x0, y0, z0, w0, x1, y1, z1, w1, &c, q);
        return;
    }
    const float s = 1.0f - t, u = dot < 0.0f ? -t : t;
    ga__quat_normalize4(x0 * s + x1 * u, y0 * s + y1 * u, z0 * s + z1 * u, w0 * s + w1 * u, q);
}

/* out = a * b (Hamilton product); out may alias neither. */
static void ga__quat_multiply_scalar(const float* a, const float* b, float* out) {
    out[0] = a[0] * b[3] + a[3] * b[0] + a[1] * b[2] - a[2] * b[1];
    out[1] = a[1] * b[3] + a[3] * b[1] + a[2] * b[0] - a[0] * b[2];
    out[2] = a[2] * b[3] + a[3] * b[2] + a[0] * b[1] - a[1] * b[0];
    out[3] = a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2];
}

void ga__mix_lerp_scalar(float* value, const float* incoming, float weight, float* cumulative, uint32_t count) {
    for (uint32_t i = 0; i < count; i++) {
        const float c = cumulative[i] + weight, t = weight / c, s = 1.0f - t;
        value[i] = value[i] * s + incoming[i] * t;
        cumulative[i] = c;
    }
}

void ga__mix_slerp_scalar(float* value, const float* incoming, float weight, float* cumulative, uint32_t count) {
    for (uint32_t i = 0; i < count; i++) {
        float* q = value + 4 * (size_t)i;
        const float c = cumulative[i] + weight, t = weight / c;
        if (t == 1.0f) memcpy(q, incoming + 4 * (size_t)i, 4 * sizeof(float));
        else ga__slerp_flat_scalar(q, incoming + 4 * (size_t)i, t);
        cumulative[i] = c;
    }
}

void ga__mix_additive_lerp_scalar(float* additive, const float* incoming, const float* reference, float weight,
                                  float* cumulative, uint32_t count) {
    for (uint32_t i = 0; i < count; i++) {
        const float base = cumulative[i] == 0.0f ? 0.0f : additive[i];
        additive[i] = base + (incoming[i] - reference[i]) * weight;
        cumulative[i] += weight;
    }
}

void ga__mix_additive_slerp_scalar(float* additive, const float* incoming, const float* reference, float weight,
                                   float* cumulative, uint32_t count) {
    for (uint32_t i = 0; i < count; i++) {
        float* add = additive + 4 * (size_t)i;
        float* c = cumulative + i;
        if (*c == 0.0f) add[0] = add[1] = add[2] = 0.0f, add[3] = 1.0f;
        float delta[4], work[4];
        ga__quat_multiply_scalar(reference + 4 * (size_t)i, incoming + 4 * (size_t)i, delta);
        ga__quat_multiply_scalar(add, delta, work);
        if (weight == 1.0f) memcpy(add, work, sizeof work);
        else ga__slerp_flat_scalar(add, work, weight);
        *c += weight;
    }
}

void ga__mix_apply_lerp_scalar(float* value, const float* original, const float* additive, float* cumulative,
                               float* cumulative_additive, uint32_t count) {
    for (uint32_t i = 0; i < count; i++) {
        float v = value[i];
        if (cumulative[i] < GA__MIX_FULL) {
            const float t = 1.0f - cumulative[i], s = 1.0f - t;
            v = v * s + original[i] * t;
        }
        if (cumulative_additive[i] > 0.0f) v = v + additive[i];
        value[i] = v;
        cumulative[i] = 0.0f;
        cumulative_additive[i] = 0.0f;
    }
}

void ga__mix_apply_slerp_scalar(float* value, const float* original, const float* additive, float* cumulative,
                                float* cumulative_additive, uint32_t count) {
    for (uint32_t i = 0; i < count; i++) {
        float* q = value + 4 * (size_t)i;
        const size_t f = 4 * (size_t)i;
        if (cumulative[i] < GA__MIX_FULL) {
            const float t = 1.0f - cumulative[i];
            if (t == 1.0f) memcpy(q, original + f, 4 * sizeof(float));
            else ga__slerp_flat_scalar(q, original + f, t);
        }
        if (cumulative_additive[i] > 0.0f) {
            float work[4];
            ga__quat_multiply_scalar(q, additive + f, work);
            memcpy(q, work, sizeof work);
        }
        cumulative[i] = 0.0f;
        cumulative_additive[i] = 0.0f;
    }
}

/* ---- segments of one weight (see ga__mix_blend_fn) ---- */

void ga__mix_blend_lerp_scalar(float* value, const float* incoming, float t, uint32_t count) {
    const float s = 1.0f - t;
    for (uint32_t i = 0; i < count; i++) value[i] = value[i] * s + incoming[i] * t;
}

void ga__mix_blend_slerp_scalar(float* value, const float* incoming, const uint32_t* at, float t, uint32_t count) {
    for (uint32_t i = 0; i < count; i++) ga__slerp_flat_scalar(value + at[i], incoming + at[i], t);
}

/* The A of ga__mix_add_fn: slerpFlat(identity, reference * incoming, weight). */
static void ga__additive_delta_scalar(const float* incoming, const float* reference, float weight, float* out) {
    ga__quat_multiply_scalar(reference, incoming, out);
    if (weight != 1.0f) {
        float a[4] = {0.0f, 0.0f, 0.0f, 1.0f};
        ga__slerp_flat_scalar(a, out, weight);
        memcpy(out, a, sizeof a);
    }
}

void ga__mix_add_lerp_scalar(float* value, const float* incoming, const float* reference, float weight,
                             uint32_t count) {
    for (uint32_t i = 0; i < count; i++) value[i] = value[i] + (incoming[i] - reference[i]) * weight;
}

void ga__mix_add_slerp_scalar(float* value, const float* incoming, const float* reference, const uint32_t* at,
                              float weight, uint32_t count) {
    for (uint32_t i = 0; i < count; i++) {
        const size_t f = at[i];
        float a[4], work[4];
        ga__additive_delta_scalar(incoming + f, reference + f, weight, a);
        ga__quat_multiply_scalar(value + f, a, work);
        memcpy(value + f, work, sizeof work);
    }
}

void ga__mix_accumulate_additive_lerp_scalar(float* additive, const float* incoming, const float* reference,
                                             float weight, int first, uint32_t count) {
    for (uint32_t i = 0; i < count; i++) {
        const float delta = (incoming[i] - reference[i]) * weight;
        additive[i] = first ? delta : additive[i] + delta;
    }
}

void ga__mix_accumulate_additive_slerp_scalar(float* additive, const float* incoming, const float* reference,
                                              const uint32_t* at, float weight, int first, uint32_t count) {
    for (uint32_t i = 0; i < count; i++) {
        const size_t f = at[i];
        float* add = additive + f;
        if (first) {
            ga__additive_delta_scalar(incoming + f, reference + f, weight, add);
            continue;
        }
        float delta[4], work[4];
        ga__quat_multiply_scalar(reference + f, incoming + f, delta);
        ga__quat_multiply_scalar(add, delta, work);
        if (weight == 1.0f) memcpy(add, work, sizeof work);
        else ga__slerp_flat_scalar(add, work, weight);
    }
}

void ga__mix_combine_lerp_scalar(float* value, const float* additive, uint32_t count) {
    for (uint32_t i = 0; i < count; i++) value[i] = value[i] + additive[i];
}

void ga__mix_combine_slerp_scalar(float* value, const float* additive, const uint32_t* at, uint32_t count) {
    for (uint32_t i = 0; i < count; i++) {
        float work[4];
        ga__quat_multiply_scalar(value + at[i], additive + at[i], work);
        memcpy(value + at[i], work, sizeof work);
    }
}

/* ---- GA_CLIP_KEYS_COMPACT keys (see ga__compact_rotations_fn, ga__compact_lerp_fn) ---- */

void ga__compact_rotations_scalar(const int16_t* lanes, uint32_t count, uint32_t first, uint32_t n, float* out) {
    const int16_t* la = lanes + first;
    const int16_t* lb = lanes + count + first;
    const int16_t* lc = lanes + 2 * (size_t)count + first;
    for (uint32_t i = 0; i < n; i++) {
        const float a = (float)(int16_t)(la[i] & ~1) * GA__COMPACT_ROTATION_SCALE;
        const float b = (float)(int16_t)(lb[i] & ~1) * GA__COMPACT_ROTATION_SCALE;
        const float c = (float)(int16_t)(lc[i] & ~1) * GA__COMPACT_ROTATION_SCALE;
        const float rest = 1.0f - ((a * a + b * b) + c * c);
        const float root = sqrtf(rest > 0.0f ? rest : 0.0f);
        const float d = (lc[i] & 1) ? -root : root;
        const int largest = (la[i] & 1) | ((lb[i] & 1) << 1);
        out[i] = largest == 0 ? d : a;
        out[n + i] = largest == 0 ? a : largest == 1 ? d : b;
        out[2 * (size_t)n + i] = largest <= 1 ? b : largest == 2 ? d : c;
        out[3 * (size_t)n + i] = largest == 3 ? d : c;
    }
}

void ga__compact_slerp_batch_scalar(const int16_t* a, const int16_t* b, uint32_t count, float u, int exact,
                                    const uint32_t* targets, float* rotations) {
    ga__compact_slerp_chunks(ga__compact_rotations_scalar, ga__slerp_batch_scalar, a, b, count, u, exact, targets,
                             rotations);
}

void ga__compact_lerp_scalar(const float* restrict ranges, const int16_t* restrict key0, const int16_t* restrict key1,
                             uint32_t count, int exact, float u, float* restrict out) {
    const float* mid = ranges;
    const float* step = ranges + count;
    if (exact) {
        for (uint32_t i = 0; i < count; i++) out[i] = mid[i] + (float)key0[i] * step[i];
        return;
    }
    for (uint32_t i = 0; i < count; i++) {
        const float l0 = (float)key0[i], lane = l0 + u * ((float)key1[i] - l0); /* lerp in lane space */
        out[i] = mid[i] + lane * step[i];
    }
}

const ga__kernels ga__kernels_scalar = {GA__SIMD_SCALAR,
                                        "scalar",
                                        ga__lerp_run_scalar,
                                        ga__slerp_batch_scalar,
                                        ga__world_scalar,
                                        ga__mix_lerp_scalar,
                                        ga__mix_slerp_scalar,
                                        ga__mix_additive_lerp_scalar,
                                        ga__mix_additive_slerp_scalar,
                                        ga__mix_apply_lerp_scalar,
                                        ga__mix_apply_slerp_scalar,
                                        NULL,
                                        ga__mix_blend_lerp_scalar,
                                        ga__mix_blend_slerp_scalar,
                                        ga__mix_add_lerp_scalar,
                                        ga__mix_add_slerp_scalar,
                                        ga__mix_accumulate_additive_lerp_scalar,
                                        ga__mix_accumulate_additive_slerp_scalar,
                                        ga__mix_combine_lerp_scalar,
                                        ga__mix_combine_slerp_scalar,
                                        ga__compact_slerp_batch_scalar,
                                        ga__compact_lerp_scalar};
