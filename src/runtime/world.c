/* World matrices (one forward pass over the slots, which are in level order: parents first) and skin
 * joint matrices. */
#include "runtime/anim_math.h"
#include "runtime/runtime.h"

void ga_pose_local_matrix(const ga_pose* pose, uint32_t slot, float* out) {
    if (!pose || !out) return;
    ga__trs_to_matrix(pose->translations + 3 * (size_t)slot, pose->rotations + 4 * (size_t)slot,
                      pose->scales + 3 * (size_t)slot, out);
}

/* ---- the pass ---------------------------------------------------------------------------------
 * M_world(slot) = M_world(parent) x (T x R x S), in slot order (parents come first). Three versions
 * give bit-identical results: the scalar reference (any compiler, GA_NO_SIMD), SSE2 (the x86-64
 * baseline) and AVX-512 (chosen at run time when the CPU has AVX-512F and VL). They perform the same
 * float operations in the same order: column j of the product is (P0 L0j + P1 L1j) + P2 L2j, and the
 * translation column (P0 L03 + P1 L13) + (P2 L23 + P3), P the parent's columns; the last row is
 * written as the constants 0 0 0 1.
 *
 * Each product waits for its parent's, so chains are latency-bound. Level order (rig.c) makes the
 * products of one level independent of each other; where a slot still is the child of the slot just
 * before, the SIMD versions take the parent from registers (no store-to-load round trip). They mask
 * the w row only in what they store (the x, y, z lanes of a product never read the w lanes of its
 * inputs), so the chain from a parent to its child is one multiply and two adds. */

static void ga__world_scalar(const int32_t* parents, const float* translations, const float* rotations,
                             const float* scales, uint32_t n, float* out) {
    for (uint32_t slot = 0; slot < n; slot++) {
        float matrix[16];
        ga__trs_to_matrix(translations + 3 * (size_t)slot, rotations + 4 * (size_t)slot, scales + 3 * (size_t)slot, matrix);
        const int32_t parent = parents[slot];
        if (parent < 0)
            memcpy(out + 16 * (size_t)slot, matrix, sizeof matrix);
        else
            ga__affine_mul(out + 16 * (size_t)parent, matrix, out + 16 * (size_t)slot);
    }
}

#ifdef GA__SSE2
typedef struct ga__columns {
    __m128 c0, c1, c2, c3;
} ga__columns;

/* parent x local, local entry e (the ga__trs_to_affine12 order) at m[e * stride]; w lanes unmasked. */
GA__ALWAYS_INLINE ga__columns ga__columns_mul(ga__columns p, const float* m, size_t stride) {
#define GA__TERM(column, e) _mm_mul_ps(p.column, _mm_set1_ps(m[(e) * stride]))
    ga__columns r;
    r.c0 = _mm_add_ps(_mm_add_ps(GA__TERM(c0, 0), GA__TERM(c1, 1)), GA__TERM(c2, 2));
    r.c1 = _mm_add_ps(_mm_add_ps(GA__TERM(c0, 3), GA__TERM(c1, 4)), GA__TERM(c2, 5));
    r.c2 = _mm_add_ps(_mm_add_ps(GA__TERM(c0, 6), GA__TERM(c1, 7)), GA__TERM(c2, 8));
    r.c3 = _mm_add_ps(_mm_add_ps(GA__TERM(c0, 9), GA__TERM(c1, 10)), _mm_add_ps(GA__TERM(c2, 11), p.c3));
#undef GA__TERM
    return r;
}

/* The local matrix itself (a root slot). */
GA__ALWAYS_INLINE ga__columns ga__columns_local(const float* m, size_t stride) {
    ga__columns r;
    r.c0 = _mm_setr_ps(m[0], m[stride], m[2 * stride], 0.0f);
    r.c1 = _mm_setr_ps(m[3 * stride], m[4 * stride], m[5 * stride], 0.0f);
    r.c2 = _mm_setr_ps(m[6 * stride], m[7 * stride], m[8 * stride], 0.0f);
    r.c3 = _mm_setr_ps(m[9 * stride], m[10 * stride], m[11 * stride], 1.0f);
    return r;
}

GA__ALWAYS_INLINE ga__columns ga__columns_load(const float* m) {
    ga__columns r;
    r.c0 = _mm_loadu_ps(m);
    r.c1 = _mm_loadu_ps(m + 4);
    r.c2 = _mm_loadu_ps(m + 8);
    r.c3 = _mm_loadu_ps(m + 12);
    return r;
}

/* Stores with the last row forced to 0 0 0 1. */
GA__ALWAYS_INLINE void ga__columns_store(ga__columns c, float* out) {
    const __m128 xyz = _mm_castsi128_ps(_mm_set_epi32(0, -1, -1, -1)), w_one = _mm_set_ps(1.0f, 0.0f, 0.0f, 0.0f);
    _mm_storeu_ps(out, _mm_and_ps(c.c0, xyz));
    _mm_storeu_ps(out + 4, _mm_and_ps(c.c1, xyz));
    _mm_storeu_ps(out + 8, _mm_and_ps(c.c2, xyz));
    _mm_storeu_ps(out + 12, _mm_or_ps(_mm_and_ps(c.c3, xyz), w_one));
}

/* World of `slot` from its local entries; `previous` holds the world of slot - 1 and is replaced. */
GA__ALWAYS_INLINE void ga__world_slot(ga__columns* previous, const float* m, size_t stride, uint32_t slot, int32_t parent,
                                      float* out) {
    ga__columns world;
    if (parent < 0) {
        world = ga__columns_local(m, stride);
    } else {
        const ga__columns p = parent == (int32_t)slot - 1 ? *previous : ga__columns_load(out + 16 * (size_t)parent);
        world = ga__columns_mul(p, m, stride);
    }
    ga__columns_store(world, out + 16 * (size_t)slot);
    *previous = world;
}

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

/* Local matrices 4 slots at a time (SIMD across slots), then each slot times its parent. */
static void ga__world_sse2(const int32_t* parents, const float* translations, const float* rotations,
                           const float* scales, uint32_t n, float* out) {
    ga__columns previous = {_mm_setzero_ps(), _mm_setzero_ps(), _mm_setzero_ps(), _mm_setzero_ps()};
    float block[48];
    uint32_t slot = 0;
    for (; slot + 4 <= n; slot += 4) {
        ga__local_x4(translations + 3 * (size_t)slot, rotations + 4 * (size_t)slot, scales + 3 * (size_t)slot, block);
        for (uint32_t j = 0; j < 4; j++) ga__world_slot(&previous, block + j, 4, slot + j, parents[slot + j], out);
    }
    for (; slot < n; slot++) {
        float local[12];
        ga__trs_to_affine12(translations + 3 * (size_t)slot, rotations + 4 * (size_t)slot, scales + 3 * (size_t)slot, local);
        ga__world_slot(&previous, local, 1, slot, parents[slot], out);
    }
}
#endif

#ifdef GA__AVX512
/* 16 slots at a time: the local entries in SoA with 16-lane vectors (masked loads for the last
 * chunk), transposed to per-slot rows, then per slot one 16-lane product (all 4 columns). */
#define GA__AVX512_INLINE static inline __attribute__((always_inline, target("avx512f,avx512vl")))

/* Lanes j = 0..count-1 of v[3 * j + c], c = 0, 1, 2 (count <= 16 xyz triples). */
GA__AVX512_INLINE void ga__load_xyz_x16(const float* v, uint32_t count, __m512* x, __m512* y, __m512* z) {
    const uint32_t floats = 3 * count;
    const __mmask16 m0 = (__mmask16)(floats >= 16 ? 0xFFFFu : (1u << floats) - 1u);
    const __mmask16 m1 = (__mmask16)(floats >= 32 ? 0xFFFFu : floats <= 16 ? 0u : (1u << (floats - 16)) - 1u);
    const __mmask16 m2 = (__mmask16)(floats <= 32 ? 0u : (1u << (floats - 32)) - 1u);
    const __m512 a = _mm512_maskz_loadu_ps(m0, v), b = _mm512_maskz_loadu_ps(m1, v + 16), c = _mm512_maskz_loadu_ps(m2, v + 32);
    /* element 3j + k lies in a|b (permutex2var: index mod 32) or, from 32 on, in c (index mod 16) */
    const __m512i three_j = _mm512_setr_epi32(0, 3, 6, 9, 12, 15, 18, 21, 24, 27, 30, 33, 36, 39, 42, 45);
    const __m512i index0 = three_j, index1 = _mm512_add_epi32(three_j, _mm512_set1_epi32(1)),
                  index2 = _mm512_add_epi32(three_j, _mm512_set1_epi32(2));
    *x = _mm512_mask_permutexvar_ps(_mm512_permutex2var_ps(a, index0, b), (__mmask16)0xF800u, index0, c);
    *y = _mm512_mask_permutexvar_ps(_mm512_permutex2var_ps(a, index1, b), (__mmask16)0xF800u, index1, c);
    *z = _mm512_mask_permutexvar_ps(_mm512_permutex2var_ps(a, index2, b), (__mmask16)0xFC00u, index2, c);
}

/* The ga__trs_to_affine12 entries of `count` (1..16) consecutive slots: out[16 * e + j] = entry e of slot j. */
GA__AVX512_INLINE void ga__local_x16(const float* t, const float* q, const float* s, uint32_t count, float* out) {
    const uint32_t floats = 4 * count;
    __m512 quaternions[4];
    for (uint32_t i = 0; i < 4; i++) {
        const uint32_t available = floats > 16 * i ? floats - 16 * i : 0;
        const __mmask16 mask = (__mmask16)(available >= 16 ? 0xFFFFu : (1u << available) - 1u);
        quaternions[i] = _mm512_maskz_loadu_ps(mask, q + 16 * i);
    }
    const __m512i four_j = _mm512_setr_epi32(0, 4, 8, 12, 16, 20, 24, 28, 32, 36, 40, 44, 48, 52, 56, 60);
    __m512 component[4];
    for (int c = 0; c < 4; c++) { /* slots 0..7 from quaternions 0|1, slots 8..15 from 2|3 (index mod 32) */
        const __m512i index = _mm512_add_epi32(four_j, _mm512_set1_epi32(c));
        component[c] = _mm512_mask_blend_ps((__mmask16)0xFF00u, _mm512_permutex2var_ps(quaternions[0], index, quaternions[1]),
                                            _mm512_permutex2var_ps(quaternions[2], index, quaternions[3]));
    }
    const __m512 x = component[0], y = component[1], z = component[2], w = component[3];
    const __m512 one = _mm512_set1_ps(1.0f);
    const __m512 length_squared = _mm512_add_ps(_mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(x, x), _mm512_mul_ps(y, y)),
                                                              _mm512_mul_ps(z, z)),
                                                _mm512_mul_ps(w, w));
    const __m512 k = _mm512_maskz_div_ps(_mm512_cmp_ps_mask(length_squared, _mm512_setzero_ps(), _CMP_GT_OQ),
                                         _mm512_set1_ps(2.0f), length_squared);
    const __m512 kx = _mm512_mul_ps(k, x), ky = _mm512_mul_ps(k, y), kz = _mm512_mul_ps(k, z), kw = _mm512_mul_ps(k, w);
    const __m512 xx = _mm512_mul_ps(kx, x), yy = _mm512_mul_ps(ky, y), zz = _mm512_mul_ps(kz, z);
    const __m512 xy = _mm512_mul_ps(kx, y), xz = _mm512_mul_ps(kx, z), yz = _mm512_mul_ps(ky, z);
    const __m512 wx = _mm512_mul_ps(kw, x), wy = _mm512_mul_ps(kw, y), wz = _mm512_mul_ps(kw, z);
    __m512 s0, s1, s2, t0, t1, t2;
    ga__load_xyz_x16(s, count, &s0, &s1, &s2);
    ga__load_xyz_x16(t, count, &t0, &t1, &t2);
    _mm512_storeu_ps(out, _mm512_mul_ps(_mm512_sub_ps(_mm512_sub_ps(one, yy), zz), s0));
    _mm512_storeu_ps(out + 16, _mm512_mul_ps(_mm512_add_ps(xy, wz), s0));
    _mm512_storeu_ps(out + 32, _mm512_mul_ps(_mm512_sub_ps(xz, wy), s0));
    _mm512_storeu_ps(out + 48, _mm512_mul_ps(_mm512_sub_ps(xy, wz), s1));
    _mm512_storeu_ps(out + 64, _mm512_mul_ps(_mm512_sub_ps(_mm512_sub_ps(one, xx), zz), s1));
    _mm512_storeu_ps(out + 80, _mm512_mul_ps(_mm512_add_ps(yz, wx), s1));
    _mm512_storeu_ps(out + 96, _mm512_mul_ps(_mm512_add_ps(xz, wy), s2));
    _mm512_storeu_ps(out + 112, _mm512_mul_ps(_mm512_sub_ps(yz, wx), s2));
    _mm512_storeu_ps(out + 128, _mm512_mul_ps(_mm512_sub_ps(_mm512_sub_ps(one, xx), yy), s2));
    _mm512_storeu_ps(out + 144, t0);
    _mm512_storeu_ps(out + 160, t1);
    _mm512_storeu_ps(out + 176, t2);
}

/* One slot's world matrix as a 16-lane vector (the 4 columns). E_k holds row k of the local matrix
 * with each entry spread over the 4 lanes of its column: E_k[4c + r] = L(k, c); P_k is the parent's
 * column k repeated in every column, P_k[4c + r] = P(r, k). The product is
 * (P_0 E_0 + P_1 E_1) + (P_2 E_2 + [0 0 0 P_3]) on 16 lanes: the ga__affine_mul operations. */
GA__AVX512_INLINE __m512 ga__world_x16(__m512 parent, __m512 e0, __m512 e1, __m512 e2) {
    const __m512 p0 = _mm512_shuffle_f32x4(parent, parent, 0x00), p1 = _mm512_shuffle_f32x4(parent, parent, 0x55),
                 p2 = _mm512_shuffle_f32x4(parent, parent, 0xAA);
    const __m512 third = _mm512_mul_ps(p2, e2);
    return _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(p0, e0), _mm512_mul_ps(p1, e1)),
                         _mm512_mask_add_ps(third, (__mmask16)0xF000u, third, parent));
}

/* Slot `slot` whose local rows are in 128-bit block `block` of g0, g1, g2 (entries L(k, 0..3) of row
 * k, from ga__world_avx512's transpose); `spread` selects that block. `previous` is the unmasked
 * world of slot - 1 (kept in a register for chains). */
GA__AVX512_INLINE void ga__world_slot_x16(__m512* previous, __m512 g0, __m512 g1, __m512 g2, __m512i spread,
                                          uint32_t slot, int32_t parent, float* out) {
    const __m512 e0 = _mm512_permutexvar_ps(spread, g0), e1 = _mm512_permutexvar_ps(spread, g1),
                 e2 = _mm512_permutexvar_ps(spread, g2);
    __m512 world;
    if (parent < 0) /* the local matrix itself: lane 4c + r is E_r's */
        world = _mm512_mask_blend_ps((__mmask16)0x4444u, _mm512_mask_blend_ps((__mmask16)0x2222u, e0, e1), e2);
    else
        world = ga__world_x16(parent == (int32_t)slot - 1 ? *previous : _mm512_loadu_ps(out + 16 * (size_t)parent), e0, e1, e2);
    const __m512 last_row = _mm512_setr_ps(0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1.0f);
    _mm512_storeu_ps(out + 16 * (size_t)slot, _mm512_mask_blend_ps((__mmask16)0x8888u, world, last_row));
    *previous = world;
}

__attribute__((target("avx512f,avx512vl"))) static void ga__world_avx512(const int32_t* parents, const float* translations,
                                                                         const float* rotations, const float* scales,
                                                                         uint32_t n, float* out) {
    float block[16 * 12];
    __m512 previous = _mm512_setzero_ps();
    const __m512i spread0 = _mm512_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3);
    for (uint32_t slot = 0; slot < n; slot += 16) {
        const uint32_t count = n - slot < 16 ? n - slot : 16;
        ga__local_x16(translations + 3 * (size_t)slot, rotations + 4 * (size_t)slot, scales + 3 * (size_t)slot, count, block);
        /* Row k of slot j's local matrix, L(k, 0..3) = entries k, 3 + k, 6 + k, 9 + k: a 4 x 16 transpose
         * per k; g[k][i] holds the rows of slots 4b + i in its 128-bit blocks b. */
        __m512 g[3][4];
        for (int k = 0; k < 3; k++) {
            const __m512 a = _mm512_loadu_ps(block + 16 * k), b = _mm512_loadu_ps(block + 16 * (3 + k)),
                         c = _mm512_loadu_ps(block + 16 * (6 + k)), d = _mm512_loadu_ps(block + 16 * (9 + k));
            const __m512d ab_low = _mm512_castps_pd(_mm512_unpacklo_ps(a, b)), ab_high = _mm512_castps_pd(_mm512_unpackhi_ps(a, b));
            const __m512d cd_low = _mm512_castps_pd(_mm512_unpacklo_ps(c, d)), cd_high = _mm512_castps_pd(_mm512_unpackhi_ps(c, d));
            g[k][0] = _mm512_castpd_ps(_mm512_unpacklo_pd(ab_low, cd_low));
            g[k][1] = _mm512_castpd_ps(_mm512_unpackhi_pd(ab_low, cd_low));
            g[k][2] = _mm512_castpd_ps(_mm512_unpacklo_pd(ab_high, cd_high));
            g[k][3] = _mm512_castpd_ps(_mm512_unpackhi_pd(ab_high, cd_high));
        }
        for (uint32_t b = 0; 4 * b < count; b++) {
            const __m512i spread = _mm512_add_epi32(spread0, _mm512_set1_epi32((int)(4 * b)));
            const uint32_t first = slot + 4 * b, left = count - 4 * b;
            ga__world_slot_x16(&previous, g[0][0], g[1][0], g[2][0], spread, first, parents[first], out);
            if (left > 1) ga__world_slot_x16(&previous, g[0][1], g[1][1], g[2][1], spread, first + 1, parents[first + 1], out);
            if (left > 2) ga__world_slot_x16(&previous, g[0][2], g[1][2], g[2][2], spread, first + 2, parents[first + 2], out);
            if (left > 3) ga__world_slot_x16(&previous, g[0][3], g[1][3], g[2][3], spread, first + 3, parents[first + 3], out);
        }
    }
}
#undef GA__AVX512_INLINE
#endif

void ga__pose_world_using(const ga_rig* rig, const ga_pose* pose, float* out, int simd) {
    const int32_t* parents = rig->parents;
    const uint32_t n = rig->node_count;
    switch (simd) {
#ifdef GA__AVX512
    case GA__SIMD_AVX512:
        ga__world_avx512(parents, pose->translations, pose->rotations, pose->scales, n, out);
        return;
#endif
#ifdef GA__SSE2
    case GA__SIMD_SSE2:
        ga__world_sse2(parents, pose->translations, pose->rotations, pose->scales, n, out);
        return;
#endif
    default:
        ga__world_scalar(parents, pose->translations, pose->rotations, pose->scales, n, out);
        return;
    }
}

void ga_pose_world(const ga_rig* rig, const ga_pose* pose, float* out) {
    if (!rig || !pose || !out) return;
    ga__pose_world_using(rig, pose, out, (int)ga__simd_best());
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
