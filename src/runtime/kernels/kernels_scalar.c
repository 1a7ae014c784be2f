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

const ga__kernels ga__kernels_scalar = {GA__SIMD_SCALAR,        "scalar",         ga__lerp_run_scalar,
                                        ga__slerp_batch_scalar, ga__world_scalar, NULL};
