/* World matrices (one forward pass over the parent-first slots) and skin joint matrices. */
#include "anim_math.h"
#include "runtime.h"

void ga_pose_local_matrix(const ga_pose* pose, uint32_t slot, float* out) {
    if (!pose || !out) return;
    ga__trs_to_matrix(pose->translations + 3 * (size_t)slot, pose->rotations + 4 * (size_t)slot,
                      pose->scales + 3 * (size_t)slot, out);
}

/* out = parent * local (parent NULL: the local matrix). Column j of the product is
 * P0 * L0j + P1 * L1j + P2 * L2j (+ P3 for the translation column), P the parent's columns: the
 * operations of ga__affine_mul; the last row is written as the constants 0 0 0 1. */
GA__ALWAYS_INLINE void ga__world_store(const float* m, size_t stride, const float* restrict parent, float* restrict out) {
    /* m[e * stride], e = 0 .. 11: the entries of ga__trs_to_affine12 in order */
    if (!parent) {
        const float local[16] = {m[0],          m[stride],      m[2 * stride],  0.0f, m[3 * stride], m[4 * stride],
                                 m[5 * stride], 0.0f,           m[6 * stride],  m[7 * stride],  m[8 * stride], 0.0f,
                                 m[9 * stride], m[10 * stride], m[11 * stride], 1.0f};
        memcpy(out, local, sizeof local);
        return;
    }
#ifdef GA__SSE2
    const __m128 p0 = _mm_loadu_ps(parent), p1 = _mm_loadu_ps(parent + 4), p2 = _mm_loadu_ps(parent + 8),
                 p3 = _mm_loadu_ps(parent + 12);
    const __m128 xyz = _mm_castsi128_ps(_mm_set_epi32(0, -1, -1, -1)), w_one = _mm_set_ps(1.0f, 0.0f, 0.0f, 0.0f);
#define GA__COLUMN(e)                                                                                  \
    _mm_add_ps(_mm_add_ps(_mm_mul_ps(p0, _mm_set1_ps(m[(e)*stride])), _mm_mul_ps(p1, _mm_set1_ps(m[((e) + 1) * stride]))), \
               _mm_mul_ps(p2, _mm_set1_ps(m[((e) + 2) * stride])))
    _mm_storeu_ps(out, _mm_and_ps(GA__COLUMN(0), xyz));
    _mm_storeu_ps(out + 4, _mm_and_ps(GA__COLUMN(3), xyz));
    _mm_storeu_ps(out + 8, _mm_and_ps(GA__COLUMN(6), xyz));
    _mm_storeu_ps(out + 12, _mm_or_ps(_mm_and_ps(_mm_add_ps(GA__COLUMN(9), p3), xyz), w_one));
#undef GA__COLUMN
#else
    const float local[16] = {m[0],          m[stride],      m[2 * stride],  0.0f, m[3 * stride], m[4 * stride],
                             m[5 * stride], 0.0f,           m[6 * stride],  m[7 * stride],  m[8 * stride], 0.0f,
                             m[9 * stride], m[10 * stride], m[11 * stride], 1.0f};
    ga__affine_mul(parent, local, out);
#endif
}

#ifdef GA__SSE2
/* Lanes j = 0..3 of v[3 * j + c] for c = 0, 1, 2 (12 contiguous floats, 4 xyz triples). */
GA__ALWAYS_INLINE void ga__load_xyz_x4(const float* v, __m128* x, __m128* y, __m128* z) {
    const __m128 a = _mm_loadu_ps(v), b = _mm_loadu_ps(v + 4), c = _mm_loadu_ps(v + 8);
    /* a = x0 y0 z0 x1, b = y1 z1 x2 y2, c = z2 x3 y3 z3 */
    const __m128 bc_x = _mm_shuffle_ps(b, c, _MM_SHUFFLE(1, 1, 2, 2));  /* x2 x2 x3 x3 */
    *x = _mm_shuffle_ps(a, bc_x, _MM_SHUFFLE(2, 0, 3, 0));               /* x0 x1 x2 x3 */
    const __m128 ab_y = _mm_shuffle_ps(a, b, _MM_SHUFFLE(0, 0, 1, 1));  /* y0 y0 y1 y1 */
    const __m128 bc_y = _mm_shuffle_ps(b, c, _MM_SHUFFLE(2, 2, 3, 3));  /* y2 y2 y3 y3 */
    *y = _mm_shuffle_ps(ab_y, bc_y, _MM_SHUFFLE(2, 0, 2, 0));           /* y0 y1 y2 y3 */
    const __m128 ab_z = _mm_shuffle_ps(a, b, _MM_SHUFFLE(1, 1, 2, 2));  /* z0 z0 z1 z1 */
    *z = _mm_shuffle_ps(ab_z, c, _MM_SHUFFLE(3, 0, 2, 0));              /* z0 z1 z2 z3 */
}

/* The ga__trs_to_affine12 entries of 4 consecutive slots, 4 lanes each: out[4 * e + j] = entry e of slot j. */
static inline void ga__local_x4(const float* t, const float* q, const float* s, float* out) {
    __m128 x = _mm_loadu_ps(q), y = _mm_loadu_ps(q + 4), z = _mm_loadu_ps(q + 8), w = _mm_loadu_ps(q + 12);
    _MM_TRANSPOSE4_PS(x, y, z, w);
    const __m128 one = _mm_set1_ps(1.0f);
    const __m128 length_squared = _mm_add_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(x, x), _mm_mul_ps(y, y)), _mm_mul_ps(z, z)),
                                             _mm_mul_ps(w, w));
    const __m128 k = _mm_and_ps(_mm_cmpgt_ps(length_squared, _mm_setzero_ps()),
                                _mm_div_ps(_mm_set1_ps(2.0f), length_squared));
    const __m128 kx = _mm_mul_ps(k, x), ky = _mm_mul_ps(k, y), kz = _mm_mul_ps(k, z), kw = _mm_mul_ps(k, w);
    const __m128 xx = _mm_mul_ps(kx, x), yy = _mm_mul_ps(ky, y), zz = _mm_mul_ps(kz, z);
    const __m128 xy = _mm_mul_ps(kx, y), xz = _mm_mul_ps(kx, z), yz = _mm_mul_ps(ky, z);
    const __m128 wx = _mm_mul_ps(kw, x), wy = _mm_mul_ps(kw, y), wz = _mm_mul_ps(kw, z);
    __m128 s0, s1, s2, t0, t1, t2;
    ga__load_xyz_x4(s, &s0, &s1, &s2);
    ga__load_xyz_x4(t, &t0, &t1, &t2);
    _mm_storeu_ps(out, _mm_mul_ps(_mm_sub_ps(_mm_sub_ps(one, yy), zz), s0));
    _mm_storeu_ps(out + 4, _mm_mul_ps(_mm_add_ps(xy, wz), s0));
    _mm_storeu_ps(out + 8, _mm_mul_ps(_mm_sub_ps(xz, wy), s0));
    _mm_storeu_ps(out + 12, _mm_mul_ps(_mm_sub_ps(xy, wz), s1));
    _mm_storeu_ps(out + 16, _mm_mul_ps(_mm_sub_ps(_mm_sub_ps(one, xx), zz), s1));
    _mm_storeu_ps(out + 20, _mm_mul_ps(_mm_add_ps(yz, wx), s1));
    _mm_storeu_ps(out + 24, _mm_mul_ps(_mm_add_ps(xz, wy), s2));
    _mm_storeu_ps(out + 28, _mm_mul_ps(_mm_sub_ps(yz, wx), s2));
    _mm_storeu_ps(out + 32, _mm_mul_ps(_mm_sub_ps(_mm_sub_ps(one, xx), yy), s2));
    _mm_storeu_ps(out + 36, t0);
    _mm_storeu_ps(out + 40, t1);
    _mm_storeu_ps(out + 44, t2);
}
#endif

/* Local matrices 4 slots at a time (SIMD across slots), then each slot times its parent in slot order
 * (parent < slot: already final). */
void ga_pose_world(const ga_rig* rig, const ga_pose* pose, float* out) {
    if (!rig || !pose || !out) return;
    const int32_t* parents = rig->parents;
    const float* translations = pose->translations;
    const float* rotations = pose->rotations;
    const float* scales = pose->scales;
    const uint32_t n = rig->node_count;
    uint32_t slot = 0;
#ifdef GA__SSE2
    float block[48];
    for (; slot + 4 <= n; slot += 4) {
        ga__local_x4(translations + 3 * (size_t)slot, rotations + 4 * (size_t)slot, scales + 3 * (size_t)slot, block);
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC unroll 4
#endif
        for (uint32_t j = 0; j < 4; j++) {
            const int32_t parent = parents[slot + j];
            ga__world_store(block + j, 4, parent < 0 ? NULL : out + 16 * (size_t)parent, out + 16 * (size_t)(slot + j));
        }
    }
#endif
    for (; slot < n; slot++) {
        float local[12];
        ga__trs_to_affine12(translations + 3 * (size_t)slot, rotations + 4 * (size_t)slot, scales + 3 * (size_t)slot, local);
        const int32_t parent = parents[slot];
        ga__world_store(local, 1, parent < 0 ? NULL : out + 16 * (size_t)parent, out + 16 * (size_t)slot);
    }
}

ga_result ga_skin_joint_matrices(const ga_rig* rig, uint32_t skin, const float* world, int32_t mesh_node, float* out) {
    if (!rig || !world || !out || skin >= rig->skin_count) return GA_ERROR_INVALID_ARGUMENT;
    if (mesh_node >= (int32_t)rig->node_count) return GA_ERROR_INVALID_ARGUMENT;
    const ga__rig_skin* s = &rig->skins[skin];
    float mesh_inverse[16];
    const bool premultiply = mesh_node >= 0;
    if (premultiply && !ga__affine_inverse(world + 16 * (size_t)rig->node_slot[mesh_node], mesh_inverse))
        return GA_ERROR_INVALID_DATA; /* a singular mesh node world matrix has no inverse */
    for (uint32_t j = 0; j < s->joint_count; j++) {
        float joint[16];
        float* result = out + 16 * (size_t)j;
        ga__mat4_mul(world + 16 * (size_t)s->joint_slots[j], s->inverse_binds + 16 * (size_t)j, premultiply ? joint : result);
        if (premultiply) ga__mat4_mul(mesh_inverse, joint, result);
    }
    return GA_SUCCESS;
}
