/* AVX2 kernels, 8 lanes, compiled with target attributes and chosen at run time. The operations of
 * kernels_scalar.c in the same order (identical bits): no FMA (the target is "avx2" alone, and the
 * file is built with -ffp-contract=off). A partial vector at the end is the last full vector again
 * (lanes are independent), or with fewer than 8 in all a zero-padded copy (identity quaternions, unit
 * scales); never a masked load past the caller's arrays. */
#include "runtime/kernels/kernels.h"

#ifdef GA__KERNELS_AVX2
#    include "runtime/anim_math.h"

#    include <immintrin.h>

#    define GA__AVX2_INLINE static inline __attribute__((always_inline, target("avx2")))
#    define GA__AVX2_FUNCTION static __attribute__((target("avx2")))
#    define GA__AVX2_SHARED __attribute__((target("avx2"))) /* also in the AVX-512 table (kernels.h) */

/* ---- LINEAR runs ---- */

GA__AVX2_FUNCTION void ga__lerp_run_avx2(const float* restrict v0, const float* restrict v1, uint32_t count, float u,
                                         float* restrict out) {
    const __m256 uu = _mm256_set1_ps(u);
    uint32_t i = 0;
    for (; i + 16 <= count; i += 16) {
        const __m256 a = _mm256_loadu_ps(v0 + i), b = _mm256_loadu_ps(v0 + i + 8);
        _mm256_storeu_ps(out + i, _mm256_add_ps(a, _mm256_mul_ps(uu, _mm256_sub_ps(_mm256_loadu_ps(v1 + i), a))));
        _mm256_storeu_ps(out + i + 8,
                         _mm256_add_ps(b, _mm256_mul_ps(uu, _mm256_sub_ps(_mm256_loadu_ps(v1 + i + 8), b))));
    }
    if (i + 8 <= count) {
        const __m256 a = _mm256_loadu_ps(v0 + i);
        _mm256_storeu_ps(out + i, _mm256_add_ps(a, _mm256_mul_ps(uu, _mm256_sub_ps(_mm256_loadu_ps(v1 + i), a))));
        i += 8;
    }
    if (i < count && count >= 8) { /* the last 8 floats again (out does not alias the keys) */
        i = count - 8;
        const __m256 a = _mm256_loadu_ps(v0 + i);
        _mm256_storeu_ps(out + i, _mm256_add_ps(a, _mm256_mul_ps(uu, _mm256_sub_ps(_mm256_loadu_ps(v1 + i), a))));
        return;
    }
    const __m128 u4 = _mm256_castps256_ps128(uu);
    if (i + 4 <= count) {
        const __m128 a = _mm_loadu_ps(v0 + i);
        _mm_storeu_ps(out + i, _mm_add_ps(a, _mm_mul_ps(u4, _mm_sub_ps(_mm_loadu_ps(v1 + i), a))));
        i += 4;
    }
    switch (count - i) { /* 1-3 floats, unrolled (a LINEAR run of one node is 3) */
    case 3: out[i + 2] = v0[i + 2] + u * (v1[i + 2] - v0[i + 2]); /* fall through */
    case 2: out[i + 1] = v0[i + 1] + u * (v1[i + 1] - v0[i + 1]); /* fall through */
    case 1: out[i] = v0[i] + u * (v1[i] - v0[i]); break;
    default: break;
    }
}

/* ---- LINEAR rotations ---- */

/* 8-lane ga__quat_normalize4. */
GA__AVX2_INLINE void ga__normalize_x8(__m256* x, __m256* y, __m256* z, __m256* w) {
    const __m256 one = _mm256_set1_ps(1.0f);
    const __m256 length_squared =
        _mm256_add_ps(_mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(*x, *x), _mm256_mul_ps(*y, *y)), _mm256_mul_ps(*z, *z)),
                      _mm256_mul_ps(*w, *w));
    const __m256 valid = _mm256_and_ps(_mm256_cmp_ps(length_squared, _mm256_setzero_ps(), _CMP_GT_OQ),
                                       _mm256_cmp_ps(length_squared, _mm256_set1_ps(3.40282347e38f), _CMP_LE_OQ));
    const __m256 is_unit = _mm256_cmp_ps(length_squared, one, _CMP_EQ_OQ);
    const __m256 inverse = _mm256_blendv_ps(_mm256_div_ps(one, _mm256_sqrt_ps(length_squared)), one, is_unit);
    *x = _mm256_and_ps(valid, _mm256_mul_ps(*x, inverse));
    *y = _mm256_and_ps(valid, _mm256_mul_ps(*y, inverse));
    *z = _mm256_and_ps(valid, _mm256_mul_ps(*z, inverse));
    *w = _mm256_blendv_ps(one, _mm256_mul_ps(*w, inverse), valid);
}

/* The slerp coefficients broadcast once per batch (not once per 8 rotations). */
typedef struct ga__slerp_coefficients_x8 {
    __m256 u0, u1, k0[6], k1[6];
} ga__slerp_coefficients_x8;

/* Horner steps of ga__sin_ratio_series on 8 lanes. */
GA__AVX2_INLINE __m256 ga__series_x8(__m256 u, const __m256* k, __m256 d_minus_one) {
    const __m256 one = _mm256_set1_ps(1.0f);
    __m256 r = one;
    for (int i = 5; i >= 0; i--) r = _mm256_add_ps(one, _mm256_mul_ps(_mm256_mul_ps(d_minus_one, k[i]), r));
    return _mm256_mul_ps(u, r);
}

/* Stores `lanes` (1..8) quaternions given as x, y, z, w lanes to rotations + targets[j]. */
GA__AVX2_INLINE void ga__store_quats_x8(__m256 x, __m256 y, __m256 z, __m256 w, const uint32_t* targets, uint32_t lanes,
                                        float* rotations) {
    const __m256 xy_low = _mm256_unpacklo_ps(x, y), xy_high = _mm256_unpackhi_ps(x, y);
    const __m256 zw_low = _mm256_unpacklo_ps(z, w), zw_high = _mm256_unpackhi_ps(z, w);
    __m256 q[4]; /* q[i] holds the quaternions of lanes i and i + 4 in its 128-bit halves */
    q[0] = _mm256_castpd_ps(_mm256_unpacklo_pd(_mm256_castps_pd(xy_low), _mm256_castps_pd(zw_low)));
    q[1] = _mm256_castpd_ps(_mm256_unpackhi_pd(_mm256_castps_pd(xy_low), _mm256_castps_pd(zw_low)));
    q[2] = _mm256_castpd_ps(_mm256_unpacklo_pd(_mm256_castps_pd(xy_high), _mm256_castps_pd(zw_high)));
    q[3] = _mm256_castpd_ps(_mm256_unpackhi_pd(_mm256_castps_pd(xy_high), _mm256_castps_pd(zw_high)));
    if (lanes == 8) { /* the common case, unrolled */
        _mm_storeu_ps(rotations + targets[0], _mm256_castps256_ps128(q[0]));
        _mm_storeu_ps(rotations + targets[1], _mm256_castps256_ps128(q[1]));
        _mm_storeu_ps(rotations + targets[2], _mm256_castps256_ps128(q[2]));
        _mm_storeu_ps(rotations + targets[3], _mm256_castps256_ps128(q[3]));
        _mm_storeu_ps(rotations + targets[4], _mm256_extractf128_ps(q[0], 1));
        _mm_storeu_ps(rotations + targets[5], _mm256_extractf128_ps(q[1], 1));
        _mm_storeu_ps(rotations + targets[6], _mm256_extractf128_ps(q[2], 1));
        _mm_storeu_ps(rotations + targets[7], _mm256_extractf128_ps(q[3], 1));
        return;
    }
    const uint32_t low = lanes < 4 ? lanes : 4;
    for (uint32_t j = 0; j < low; j++) _mm_storeu_ps(rotations + targets[j], _mm256_castps256_ps128(q[j]));
    for (uint32_t j = 4; j < lanes; j++) _mm_storeu_ps(rotations + targets[j], _mm256_extractf128_ps(q[j - 4], 1));
}

/* 8 rotations, component c of lane j at a[c * stride + j] (and b); see ga__slerp_batch_fn. */
GA__AVX2_INLINE void ga__slerp_x8(const float* a, const float* b, size_t stride, const ga__slerp_coefficients* c,
                                  const ga__slerp_coefficients_x8* v, int exact, const uint32_t* targets,
                                  uint32_t lanes, float* rotations) {
    const __m256 one = _mm256_set1_ps(1.0f);
    const __m256 ax = _mm256_loadu_ps(a), ay = _mm256_loadu_ps(a + stride), az = _mm256_loadu_ps(a + 2 * stride),
                 aw = _mm256_loadu_ps(a + 3 * stride);
    __m256 x = ax, y = ay, z = az, w = aw;
    if (!exact) {
        const __m256 bx = _mm256_loadu_ps(b), by = _mm256_loadu_ps(b + stride), bz = _mm256_loadu_ps(b + 2 * stride),
                     bw = _mm256_loadu_ps(b + 3 * stride);
        const __m256 d = _mm256_add_ps(
            _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(ax, bx), _mm256_mul_ps(ay, by)), _mm256_mul_ps(az, bz)),
            _mm256_mul_ps(aw, bw));
        const __m256 sign = _mm256_and_ps(d, _mm256_set1_ps(-0.0f));
        const __m256 abs_d = _mm256_xor_ps(d, sign);
        const __m256 d_minus_one = _mm256_sub_ps(abs_d, one);
        __m256 w0 = ga__series_x8(v->u0, v->k0, d_minus_one);
        __m256 w1 = ga__series_x8(v->u1, v->k1, d_minus_one);
        const int wide = _mm256_movemask_ps(_mm256_cmp_ps(abs_d, _mm256_set1_ps(GA__SLERP_SERIES_MIN_DOT), _CMP_LT_OQ));
        if (wide) { /* rare: keys more than ~91 degrees apart */
            float dots[8], weights0[8], weights1[8];
            _mm256_storeu_ps(dots, abs_d);
            _mm256_storeu_ps(weights0, w0);
            _mm256_storeu_ps(weights1, w1);
            for (int j = 0; j < 8; j++)
                if (wide & (1 << j)) ga__slerp_weights_libm(dots[j], c->u0, c->u1, &weights0[j], &weights1[j]);
            w0 = _mm256_loadu_ps(weights0);
            w1 = _mm256_loadu_ps(weights1);
        }
        w1 = _mm256_xor_ps(w1, sign);
        x = _mm256_add_ps(_mm256_mul_ps(w0, ax), _mm256_mul_ps(w1, bx));
        y = _mm256_add_ps(_mm256_mul_ps(w0, ay), _mm256_mul_ps(w1, by));
        z = _mm256_add_ps(_mm256_mul_ps(w0, az), _mm256_mul_ps(w1, bz));
        w = _mm256_add_ps(_mm256_mul_ps(w0, aw), _mm256_mul_ps(w1, bw));
    }
    ga__normalize_x8(&x, &y, &z, &w);
    ga__store_quats_x8(x, y, z, w, targets, lanes, rotations);
}

GA__AVX2_FUNCTION void ga__slerp_batch_avx2(const float* a, const float* b, uint32_t count, float u, int exact,
                                            const uint32_t* targets, float* rotations) {
    ga__slerp_coefficients c;
    ga__slerp_coefficients_init(u, &c);
    ga__slerp_coefficients_x8 v;
    v.u0 = _mm256_set1_ps(c.u0);
    v.u1 = _mm256_set1_ps(c.u1);
    for (int k = 0; k < 6; k++) {
        v.k0[k] = _mm256_set1_ps(c.k0[k]);
        v.k1[k] = _mm256_set1_ps(c.k1[k]);
    }
    uint32_t i = 0;
    for (; i + 8 <= count; i += 8) ga__slerp_x8(a + i, b + i, count, &c, &v, exact, targets + i, 8, rotations);
    if (i < count && count >= 8) { /* the last 8 again: lanes are independent, rewriting a rotation gives its bits */
        i = count - 8;
        ga__slerp_x8(a + i, b + i, count, &c, &v, exact, targets + i, 8, rotations);
    } else if (i < count) { /* fewer than 8 in all: a padded copy (identity lanes) */
        float pa[32], pb[32];
        for (uint32_t comp = 0; comp < 4; comp++)
            for (uint32_t j = 0; j < 8; j++) {
                const int used = i + j < count;
                pa[8 * comp + j] = used ? a[comp * count + i + j] : (comp == 3 ? 1.0f : 0.0f);
                pb[8 * comp + j] = used && !exact ? b[comp * count + i + j] : (comp == 3 ? 1.0f : 0.0f);
            }
        ga__slerp_x8(pa, pb, 8, &c, &v, exact, targets + i, count - i, rotations);
    }
}

/* ---- world pass: local matrices 8 slots at a time (SIMD across slots), then each slot times its
 * parent with two columns per 256-bit vector.
 *
 * A slot's world matrix is computed as two vectors [c0 | c1] and [c2 | c3], which is its column-major
 * layout: [c0 | c1] = (P0 E0 + P1 E1) + P2 E2, where P_i = [parent column i | parent column i] is one
 * 128-bit broadcast load of the parent's stored matrix and E_i = [L_i0 x4 | L_i1 x4] is one permute of
 * the local entry pair (L_i0, L_i1); likewise [c2 | c3] = (P0 E3 + P1 E4) + (P2 E5 + [-0 | P3]). Each
 * lane performs the operations of ga__affine_mul12 in its order (the c2 lanes add -0.0, which leaves
 * every value, -0.0 included, unchanged), so the bits are those of the scalar path; the last row is
 * blended in as 0 0 0 1. No shuffle of the parent and none on the way out. */

/* Lanes j = 0..7 of v[3 * j + c] for c = 0, 1, 2 (24 contiguous floats, 8 xyz triples). Each output
 * takes its elements from disjoint positions of the three loads: one blend pair, one permute. */
GA__AVX2_INLINE void ga__load_xyz_x8(const float* v, __m256* x, __m256* y, __m256* z) {
    const __m256 a = _mm256_loadu_ps(v), b = _mm256_loadu_ps(v + 8), c = _mm256_loadu_ps(v + 16);
    const __m256 x_mixed = _mm256_blend_ps(_mm256_blend_ps(a, b, 0x92), c, 0x24); /* a0 b1 c2 a3 b4 c5 a6 b7 */
    const __m256 y_mixed = _mm256_blend_ps(_mm256_blend_ps(a, b, 0x24), c, 0x49); /* c0 a1 b2 c3 a4 b5 c6 a7 */
    const __m256 z_mixed = _mm256_blend_ps(_mm256_blend_ps(a, b, 0x49), c, 0x92); /* b0 c1 a2 b3 c4 a5 b6 c7 */
    *x = _mm256_permutevar8x32_ps(x_mixed, _mm256_setr_epi32(0, 3, 6, 1, 4, 7, 2, 5));
    *y = _mm256_permutevar8x32_ps(y_mixed, _mm256_setr_epi32(1, 4, 7, 2, 5, 0, 3, 6));
    *z = _mm256_permutevar8x32_ps(z_mixed, _mm256_setr_epi32(2, 5, 0, 3, 6, 1, 4, 7));
}

/* The local entries of 8 slots are stored as 6 pairs of vectors: pair p (the entries (0, 3), (1, 4),
 * (2, 5), (6, 9), (7, 10), (8, 11) of the ga__trs_to_affine12 order, i.e. (L_r0, L_r1) and (L_r2, L_r3)
 * for r = 0, 1, 2) at block + 16 p, interleaved by unpacks: slots 0 1 4 5 in the first vector, 2 3 6 7
 * in the second, slot j's two entries at lanes ga__pair_lane(j) and + 1. */
GA__AVX2_INLINE uint32_t ga__pair_half(uint32_t j) { return (j >> 1) & 1u; }
GA__AVX2_INLINE int ga__pair_lane(uint32_t j) { return (int)(2 * (j & 1u) + 4 * (j >> 2)); }

GA__AVX2_INLINE void ga__store_pair_x8(__m256 a, __m256 b, float* out) {
    _mm256_storeu_ps(out, _mm256_unpacklo_ps(a, b));
    _mm256_storeu_ps(out + 8, _mm256_unpackhi_ps(a, b));
}

/* The ga__trs_to_affine12 entries of 8 consecutive slots as 6 interleaved pairs (ga__pair_lane). */
GA__AVX2_INLINE void ga__local_x8(const float* t, const float* q, const float* s, float* out) {
    /* quaternions j and j + 4 in the halves of one vector, then a 4 x 4 transpose per half; one
     * 128-bit load per quaternion, as the sampler stores them (a wider load spanning two of its
     * stores could not be forwarded from the store buffer) */
    const __m256 q04 = _mm256_loadu2_m128(q + 16, q), q15 = _mm256_loadu2_m128(q + 20, q + 4);
    const __m256 q26 = _mm256_loadu2_m128(q + 24, q + 8), q37 = _mm256_loadu2_m128(q + 28, q + 12);
    const __m256d xy01 = _mm256_castps_pd(_mm256_unpacklo_ps(q04, q15)),
                  xy23 = _mm256_castps_pd(_mm256_unpacklo_ps(q26, q37));
    const __m256d zw01 = _mm256_castps_pd(_mm256_unpackhi_ps(q04, q15)),
                  zw23 = _mm256_castps_pd(_mm256_unpackhi_ps(q26, q37));
    const __m256 x = _mm256_castpd_ps(_mm256_unpacklo_pd(xy01, xy23)),
                 y = _mm256_castpd_ps(_mm256_unpackhi_pd(xy01, xy23));
    const __m256 z = _mm256_castpd_ps(_mm256_unpacklo_pd(zw01, zw23)),
                 w = _mm256_castpd_ps(_mm256_unpackhi_pd(zw01, zw23));
    const __m256 one = _mm256_set1_ps(1.0f);
    const __m256 length_squared =
        _mm256_add_ps(_mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(x, x), _mm256_mul_ps(y, y)), _mm256_mul_ps(z, z)),
                      _mm256_mul_ps(w, w));
    const __m256 k = _mm256_and_ps(_mm256_cmp_ps(length_squared, _mm256_setzero_ps(), _CMP_GT_OQ),
                                   _mm256_div_ps(_mm256_set1_ps(2.0f), length_squared));
    const __m256 kx = _mm256_mul_ps(k, x), ky = _mm256_mul_ps(k, y), kz = _mm256_mul_ps(k, z), kw = _mm256_mul_ps(k, w);
    const __m256 xx = _mm256_mul_ps(kx, x), yy = _mm256_mul_ps(ky, y), zz = _mm256_mul_ps(kz, z);
    const __m256 xy = _mm256_mul_ps(kx, y), xz = _mm256_mul_ps(kx, z), yz = _mm256_mul_ps(ky, z);
    const __m256 wx = _mm256_mul_ps(kw, x), wy = _mm256_mul_ps(kw, y), wz = _mm256_mul_ps(kw, z);
    __m256 s0, s1, s2, t0, t1, t2;
    ga__load_xyz_x8(s, &s0, &s1, &s2);
    ga__load_xyz_x8(t, &t0, &t1, &t2);
    const __m256 e0 = _mm256_mul_ps(_mm256_sub_ps(_mm256_sub_ps(one, yy), zz), s0);
    const __m256 e1 = _mm256_mul_ps(_mm256_add_ps(xy, wz), s0);
    const __m256 e2 = _mm256_mul_ps(_mm256_sub_ps(xz, wy), s0);
    const __m256 e3 = _mm256_mul_ps(_mm256_sub_ps(xy, wz), s1);
    const __m256 e4 = _mm256_mul_ps(_mm256_sub_ps(_mm256_sub_ps(one, xx), zz), s1);
    const __m256 e5 = _mm256_mul_ps(_mm256_add_ps(yz, wx), s1);
    const __m256 e6 = _mm256_mul_ps(_mm256_add_ps(xz, wy), s2);
    const __m256 e7 = _mm256_mul_ps(_mm256_sub_ps(yz, wx), s2);
    const __m256 e8 = _mm256_mul_ps(_mm256_sub_ps(_mm256_sub_ps(one, xx), yy), s2);
    ga__store_pair_x8(e0, e3, out);
    ga__store_pair_x8(e1, e4, out + 16);
    ga__store_pair_x8(e2, e5, out + 32);
    ga__store_pair_x8(e6, t0, out + 48);
    ga__store_pair_x8(e7, t1, out + 64);
    ga__store_pair_x8(e8, t2, out + 80);
}

/* World matrix of slot j of a block into o from its local entry pairs and its parent's stored matrix.
 * E_p = [L_r0 x4 | L_r1 x4] is one permute of the whole stored pair vector (a load that matches the
 * store exactly, so it is forwarded from the store buffer). */
GA__AVX2_INLINE void ga__world_slot_x8(const float* block, uint32_t j, int32_t parent, float* o, const float* out) {
    const float* m = block + 8 * ga__pair_half(j);
    const __m256i spread =
        _mm256_add_epi32(_mm256_set1_epi32(ga__pair_lane(j)), _mm256_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1));
#    define GA__E(pair) _mm256_permutevar8x32_ps(_mm256_load_ps(m + 16 * (pair)), spread)
    __m256 c01, c23;
    if (parent < 0) { /* the local matrix itself: [L00 L10 L20 . | L01 L11 L21 .] and the same for c2 c3 */
        c01 = _mm256_blend_ps(_mm256_blend_ps(GA__E(0), GA__E(1), 0x22), GA__E(2), 0x44);
        c23 = _mm256_blend_ps(_mm256_blend_ps(GA__E(3), GA__E(4), 0x22), GA__E(5), 0x44);
    } else {
        const float* p = out + 16 * (size_t)parent;
        /* vbroadcastf128 needs no alignment (the cast is the usual unaligned-load idiom) */
        const __m256 p0 = _mm256_broadcast_ps((const __m128*)(const void*)p),
                     p1 = _mm256_broadcast_ps((const __m128*)(const void*)(p + 4)),
                     p2 = _mm256_broadcast_ps((const __m128*)(const void*)(p + 8));
        const __m256 t = _mm256_blend_ps(_mm256_set1_ps(-0.0f), _mm256_loadu_ps(p + 8), 0xF0); /* -0 x4 | P3 */
        c01 = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(p0, GA__E(0)), _mm256_mul_ps(p1, GA__E(1))),
                            _mm256_mul_ps(p2, GA__E(2)));
        c23 = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(p0, GA__E(3)), _mm256_mul_ps(p1, GA__E(4))),
                            _mm256_add_ps(_mm256_mul_ps(p2, GA__E(5)), t));
    }
#    undef GA__E
    const __m256 w_row = _mm256_setr_ps(0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f);
    _mm256_storeu_ps(o, _mm256_blend_ps(c01, _mm256_setzero_ps(), 0x88));
    _mm256_storeu_ps(o + 8, _mm256_blend_ps(c23, w_row, 0x88));
}

GA__AVX2_FUNCTION void ga__world_avx2(const int32_t* parents, const float* translations, const float* rotations,
                                      const float* scales, uint32_t n, float* out) {
    _Alignas(32) float block[96]; /* 6 pairs of 2 vectors */
    uint32_t slot = 0;
    for (; slot + 8 <= n; slot += 8) {
        ga__local_x8(translations + 3 * (size_t)slot, rotations + 4 * (size_t)slot, scales + 3 * (size_t)slot, block);
        float* o = out + 16 * (size_t)slot;
        const int32_t* parent = parents + slot;
#    if defined(__GNUC__) && !defined(__clang__)
#        pragma GCC unroll 8 /* constant pair offsets and output addresses */
#    endif
        for (uint32_t j = 0; j < 8; j++) ga__world_slot_x8(block, j, parent[j], o + 16 * j, out);
    }
    if (slot < n && n >= 8) { /* the local entries of the last 8 slots, of which the first 8 - left are done */
        const uint32_t start = n - 8;
        ga__local_x8(translations + 3 * (size_t)start, rotations + 4 * (size_t)start, scales + 3 * (size_t)start,
                     block);
        for (uint32_t j = slot - start; j < 8; j++)
            ga__world_slot_x8(block, j, parents[start + j], out + 16 * (size_t)(start + j), out);
    } else if (slot < n) { /* fewer than 8 slots in all: a padded copy */
        const uint32_t left = n - slot;
        float t[24] = {0}, q[32] = {0}, s[24] = {0};
        memcpy(t, translations + 3 * (size_t)slot, 3 * sizeof(float) * left);
        memcpy(q, rotations + 4 * (size_t)slot, 4 * sizeof(float) * left);
        memcpy(s, scales + 3 * (size_t)slot, 3 * sizeof(float) * left);
        ga__local_x8(t, q, s, block);
        for (uint32_t j = 0; j < left; j++)
            ga__world_slot_x8(block, j, parents[slot + j], out + 16 * (size_t)(slot + j), out);
    }
}

/* ---- world pass of 8 instances at once (batches): lane i is instance i, so every lane has the same
 * parent slot and the product is plain SoA arithmetic, 8 world matrices per 63 vector operations. The
 * inputs and outputs are per-instance AoS, transposed in and out 8 x 8. Each lane performs the
 * operations of ga__trs_to_affine12 and ga__affine_mul12 in their order: the bits of the scalar path. */

/* 8 x 8 transpose: lane i of out[k] = lane k of r[i]. */
GA__AVX2_INLINE void ga__transpose_8x8(const __m256 r[8], __m256 out[8]) {
    __m256 t[8], u[8];
    for (int k = 0; k < 8; k += 2) {
        t[k] = _mm256_unpacklo_ps(r[k], r[k + 1]);
        t[k + 1] = _mm256_unpackhi_ps(r[k], r[k + 1]);
    }
    for (int k = 0; k < 8; k += 4) {
        u[k] = _mm256_shuffle_ps(t[k], t[k + 2], 0x44);
        u[k + 1] = _mm256_shuffle_ps(t[k], t[k + 2], 0xEE);
        u[k + 2] = _mm256_shuffle_ps(t[k + 1], t[k + 3], 0x44);
        u[k + 3] = _mm256_shuffle_ps(t[k + 1], t[k + 3], 0xEE);
    }
    for (int k = 0; k < 4; k++) {
        out[k] = _mm256_permute2f128_ps(u[k], u[k + 4], 0x20);
        out[k + 4] = _mm256_permute2f128_ps(u[k], u[k + 4], 0x31);
    }
}

/* x, y, z of a 3-float vector and 0, reading exactly 3 floats (a 64-bit load that needs no 8-byte
 * alignment: _mm_load_sd would dereference a double pointer, misaligned for odd slots). */
GA__AVX2_INLINE __m128 ga__load3(const float* v) {
    const __m128 xy = _mm_castsi128_ps(_mm_loadl_epi64((const __m128i*)(const void*)v));
    return _mm_movelh_ps(xy, _mm_load_ss(v + 2));
}

/* A world matrix of 8 instances in SoA: e[3 * column + row] (the ga__trs_to_affine12 order). */
typedef struct ga__soa12 {
    __m256 e[12];
} ga__soa12;

GA__AVX2_FUNCTION void ga__world_x8_avx2(const int32_t* parents, uint32_t count, const float* const* translations,
                                         const float* const* rotations, const float* const* scales,
                                         float* const* outs) {
    const __m256 one = _mm256_set1_ps(1.0f), zero = _mm256_setzero_ps();
    ga__soa12 previous;
    for (int e = 0; e < 12; e++) previous.e[e] = zero;
    for (uint32_t slot = 0; slot < count; slot++) {
        /* local entries of the 8 instances */
        __m256 rows[8], soa[8];
        for (int i = 0; i < 8; i++)
            rows[i] = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(rotations[i] + 4 * (size_t)slot)),
                                           ga__load3(translations[i] + 3 * (size_t)slot), 1);
        ga__transpose_8x8(rows, soa); /* qx qy qz qw tx ty tz 0 */
        const __m256 x = soa[0], y = soa[1], z = soa[2], w = soa[3];
        for (int i = 0; i < 8; i++) rows[i] = _mm256_castps128_ps256(ga__load3(scales[i] + 3 * (size_t)slot));
        __m256 scale[8];
        ga__transpose_8x8(rows, scale); /* sx sy sz, then unused lanes */
        const __m256 length_squared =
            _mm256_add_ps(_mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(x, x), _mm256_mul_ps(y, y)), _mm256_mul_ps(z, z)),
                          _mm256_mul_ps(w, w));
        const __m256 k = _mm256_and_ps(_mm256_cmp_ps(length_squared, zero, _CMP_GT_OQ),
                                       _mm256_div_ps(_mm256_set1_ps(2.0f), length_squared));
        const __m256 kx = _mm256_mul_ps(k, x), ky = _mm256_mul_ps(k, y), kz = _mm256_mul_ps(k, z),
                     kw = _mm256_mul_ps(k, w);
        const __m256 xx = _mm256_mul_ps(kx, x), yy = _mm256_mul_ps(ky, y), zz = _mm256_mul_ps(kz, z);
        const __m256 xy = _mm256_mul_ps(kx, y), xz = _mm256_mul_ps(kx, z), yz = _mm256_mul_ps(ky, z);
        const __m256 wx = _mm256_mul_ps(kw, x), wy = _mm256_mul_ps(kw, y), wz = _mm256_mul_ps(kw, z);
        ga__soa12 local;
        local.e[0] = _mm256_mul_ps(_mm256_sub_ps(_mm256_sub_ps(one, yy), zz), scale[0]);
        local.e[1] = _mm256_mul_ps(_mm256_add_ps(xy, wz), scale[0]);
        local.e[2] = _mm256_mul_ps(_mm256_sub_ps(xz, wy), scale[0]);
        local.e[3] = _mm256_mul_ps(_mm256_sub_ps(xy, wz), scale[1]);
        local.e[4] = _mm256_mul_ps(_mm256_sub_ps(_mm256_sub_ps(one, xx), zz), scale[1]);
        local.e[5] = _mm256_mul_ps(_mm256_add_ps(yz, wx), scale[1]);
        local.e[6] = _mm256_mul_ps(_mm256_add_ps(xz, wy), scale[2]);
        local.e[7] = _mm256_mul_ps(_mm256_sub_ps(yz, wx), scale[2]);
        local.e[8] = _mm256_mul_ps(_mm256_sub_ps(_mm256_sub_ps(one, xx), yy), scale[2]);
        local.e[9] = soa[4];
        local.e[10] = soa[5];
        local.e[11] = soa[6];
        /* times the parent's world (the same slot in every lane) */
        const int32_t parent = parents[slot];
        ga__soa12 world;
        if (parent < 0) {
            world = local;
        } else {
            __m256 p[16]; /* p[4 * column + row] */
            if (parent == (int32_t)slot - 1) {
                for (int c = 0; c < 4; c++)
                    for (int r = 0; r < 3; r++) p[4 * c + r] = previous.e[3 * c + r];
            } else {
                for (int half = 0; half < 2; half++) {
                    for (int i = 0; i < 8; i++) rows[i] = _mm256_loadu_ps(outs[i] + 16 * (size_t)parent + 8 * half);
                    ga__transpose_8x8(rows, p + 8 * half);
                }
            }
            for (int c = 0; c < 3; c++)
                for (int r = 0; r < 3; r++)
                    world.e[3 * c + r] = _mm256_add_ps(
                        _mm256_add_ps(_mm256_mul_ps(p[r], local.e[3 * c]), _mm256_mul_ps(p[4 + r], local.e[3 * c + 1])),
                        _mm256_mul_ps(p[8 + r], local.e[3 * c + 2]));
            for (int r = 0; r < 3; r++)
                world.e[9 + r] =
                    _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(p[r], local.e[9]), _mm256_mul_ps(p[4 + r], local.e[10])),
                                  _mm256_add_ps(_mm256_mul_ps(p[8 + r], local.e[11]), p[12 + r]));
        }
        /* out: per instance [c0 | c1] and [c2 | c3], the last row 0 0 0 1 */
        __m256 columns[8], out_rows[8];
        for (int half = 0; half < 2; half++) {
            for (int c = 0; c < 2; c++) {
                for (int r = 0; r < 3; r++) columns[4 * c + r] = world.e[3 * (2 * half + c) + r];
                columns[4 * c + 3] = half && c ? one : zero;
            }
            ga__transpose_8x8(columns, out_rows);
            for (int i = 0; i < 8; i++) _mm256_storeu_ps(outs[i] + 16 * (size_t)slot + 8 * half, out_rows[i]);
        }
        previous = world;
    }
}

/* ---- the mixer's blending (see ga__mix_fn); 8 quaternions per step as x, y, z, w lanes ---- */

/* Lane masks of the first `lanes` (1..8) floats, and of the first `lanes` quaternions in each of
 * the four 8-float vectors of a 32-float quaternion block (2 quaternions per vector). Partial blocks
 * at the end of a run use masked loads and stores: masked-out elements are never accessed. */
GA__AVX2_INLINE __m256i ga__first_lanes_x8(uint32_t lanes) {
    return _mm256_cmpgt_epi32(_mm256_set1_epi32((int)lanes), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
}

GA__AVX2_INLINE __m256i ga__quat_lanes_x8(uint32_t lanes, int vector) {
    return _mm256_cmpgt_epi32(_mm256_set1_epi32((int)lanes),
                              _mm256_setr_epi32(2 * vector, 2 * vector, 2 * vector, 2 * vector, 2 * vector + 1,
                                                2 * vector + 1, 2 * vector + 1, 2 * vector + 1));
}

/* `lanes` quaternions at q (4 floats each) as x, y, z, w lanes: lane j is quaternion j (0 beyond). */
GA__AVX2_INLINE void ga__load_quats_x8(const float* q, uint32_t lanes, __m256* out) {
    __m256 v[4];
    for (int i = 0; i < 4; i++)
        v[i] = lanes == 8 ? _mm256_loadu_ps(q + 8 * i) : _mm256_maskload_ps(q + 8 * i, ga__quat_lanes_x8(lanes, i));
    const __m256 q04 = _mm256_permute2f128_ps(v[0], v[2], 0x20), q15 = _mm256_permute2f128_ps(v[0], v[2], 0x31);
    const __m256 q26 = _mm256_permute2f128_ps(v[1], v[3], 0x20), q37 = _mm256_permute2f128_ps(v[1], v[3], 0x31);
    const __m256d xy01 = _mm256_castps_pd(_mm256_unpacklo_ps(q04, q15)),
                  xy23 = _mm256_castps_pd(_mm256_unpacklo_ps(q26, q37));
    const __m256d zw01 = _mm256_castps_pd(_mm256_unpackhi_ps(q04, q15)),
                  zw23 = _mm256_castps_pd(_mm256_unpackhi_ps(q26, q37));
    out[0] = _mm256_castpd_ps(_mm256_unpacklo_pd(xy01, xy23));
    out[1] = _mm256_castpd_ps(_mm256_unpackhi_pd(xy01, xy23));
    out[2] = _mm256_castpd_ps(_mm256_unpacklo_pd(zw01, zw23));
    out[3] = _mm256_castpd_ps(_mm256_unpackhi_pd(zw01, zw23));
}

/* Stores lanes 0 .. lanes - 1 of x, y, z, w as quaternions at q. */
GA__AVX2_INLINE void ga__store_quats_contiguous_x8(const __m256* in, uint32_t lanes, float* q) {
    const __m256 xy_low = _mm256_unpacklo_ps(in[0], in[1]), xy_high = _mm256_unpackhi_ps(in[0], in[1]);
    const __m256 zw_low = _mm256_unpacklo_ps(in[2], in[3]), zw_high = _mm256_unpackhi_ps(in[2], in[3]);
    /* r0 = q0 | q4, r1 = q1 | q5, r2 = q2 | q6, r3 = q3 | q7 */
    const __m256 r0 = _mm256_castpd_ps(_mm256_unpacklo_pd(_mm256_castps_pd(xy_low), _mm256_castps_pd(zw_low)));
    const __m256 r1 = _mm256_castpd_ps(_mm256_unpackhi_pd(_mm256_castps_pd(xy_low), _mm256_castps_pd(zw_low)));
    const __m256 r2 = _mm256_castpd_ps(_mm256_unpacklo_pd(_mm256_castps_pd(xy_high), _mm256_castps_pd(zw_high)));
    const __m256 r3 = _mm256_castpd_ps(_mm256_unpackhi_pd(_mm256_castps_pd(xy_high), _mm256_castps_pd(zw_high)));
    __m256 v[4];
    v[0] = _mm256_permute2f128_ps(r0, r1, 0x20); /* q0 q1 */
    v[1] = _mm256_permute2f128_ps(r2, r3, 0x20); /* q2 q3 */
    v[2] = _mm256_permute2f128_ps(r0, r1, 0x31); /* q4 q5 */
    v[3] = _mm256_permute2f128_ps(r2, r3, 0x31); /* q6 q7 */
    for (int i = 0; i < 4; i++) {
        if (lanes == 8) _mm256_storeu_ps(q + 8 * i, v[i]);
        else if ((uint32_t)(2 * i) < lanes) _mm256_maskstore_ps(q + 8 * i, ga__quat_lanes_x8(lanes, i), v[i]);
    }
}

/* The weights of `lanes` quaternions (contiguous floats; 0 beyond). */
GA__AVX2_INLINE __m256 ga__load_weights_x8(const float* weights, uint32_t lanes) {
    return lanes == 8 ? _mm256_loadu_ps(weights) : _mm256_maskload_ps(weights, ga__first_lanes_x8(lanes));
}

GA__AVX2_INLINE void ga__store_weights_x8(__m256 weights, uint32_t lanes, float* out) {
    if (lanes == 8) _mm256_storeu_ps(out, weights);
    else _mm256_maskstore_ps(out, ga__first_lanes_x8(lanes), weights);
}

GA__AVX2_INLINE __m256 ga__select_x8(__m256 mask, __m256 when_set, __m256 otherwise) {
    return _mm256_blendv_ps(otherwise, when_set, mask);
}

/* (x, y, z, w) := a * b on 8 lanes: the operations of ga__quat_multiply_scalar. */
GA__AVX2_INLINE void ga__quat_multiply_x8(const __m256* a, const __m256* b, __m256* out) {
#    define GA__M(i, j) _mm256_mul_ps(a[i], b[j])
    out[0] = _mm256_sub_ps(_mm256_add_ps(_mm256_add_ps(GA__M(0, 3), GA__M(3, 0)), GA__M(1, 2)), GA__M(2, 1));
    out[1] = _mm256_sub_ps(_mm256_add_ps(_mm256_add_ps(GA__M(1, 3), GA__M(3, 1)), GA__M(2, 0)), GA__M(0, 2));
    out[2] = _mm256_sub_ps(_mm256_add_ps(_mm256_add_ps(GA__M(2, 3), GA__M(3, 2)), GA__M(0, 1)), GA__M(1, 0));
    out[3] = _mm256_sub_ps(_mm256_sub_ps(_mm256_sub_ps(GA__M(3, 3), GA__M(0, 0)), GA__M(1, 1)), GA__M(2, 2));
#    undef GA__M
}

/* ga__sin_ratio_series with per-lane coefficients of u (ga__slerp_coefficients_init's k_i). */
GA__AVX2_INLINE __m256 ga__series_lanes_x8(__m256 u, __m256 d_minus_one) {
    static const float inverse_denominator[6] = {1.0f / 3.0f,  1.0f / 10.0f, 1.0f / 21.0f,
                                                 1.0f / 36.0f, 1.0f / 55.0f, 1.0f / 78.0f};
    const __m256 one = _mm256_set1_ps(1.0f), u_squared = _mm256_mul_ps(u, u);
    __m256 r = one;
    for (int i = 5; i >= 0; i--) {
        const __m256 k = _mm256_mul_ps(_mm256_sub_ps(u_squared, _mm256_set1_ps((float)((i + 1) * (i + 1)))),
                                       _mm256_set1_ps(inverse_denominator[i]));
        r = _mm256_add_ps(one, _mm256_mul_ps(_mm256_mul_ps(d_minus_one, k), r));
    }
    return _mm256_mul_ps(u, r);
}

/* ga__slerp_flat_scalar on 8 lanes with per-lane t: q0 := slerpFlat(q0, q1, t) in the lanes of
 * `active` (the others may hold anything and are left as they are). Both branches of the scalar code
 * end in normalize(a * q0 + b * q1) (slerp: a, b the sine ratios; lerp: 1 - t and +-t; a product's
 * operands commute exactly), so the lanes pick their pair first and share one combination. With
 * `uniform` (the coefficients of t, the same in every lane) the series skips its per-lane k_i. */
GA__AVX2_INLINE void ga__slerp_flat_x8(__m256* q0, const __m256* q1, __m256 t, __m256 active,
                                       const ga__slerp_coefficients_x8* uniform) {
    const __m256 one = _mm256_set1_ps(1.0f), negative_zero = _mm256_set1_ps(-0.0f);
    const __m256 equal =
        _mm256_and_ps(_mm256_and_ps(_mm256_cmp_ps(q0[0], q1[0], _CMP_EQ_OQ), _mm256_cmp_ps(q0[1], q1[1], _CMP_EQ_OQ)),
                      _mm256_and_ps(_mm256_cmp_ps(q0[2], q1[2], _CMP_EQ_OQ), _mm256_cmp_ps(q0[3], q1[3], _CMP_EQ_OQ)));
    const __m256 change = _mm256_andnot_ps(equal, active);
    if (!_mm256_movemask_ps(change)) return;
    const __m256 d =
        _mm256_add_ps(_mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(q0[0], q1[0]), _mm256_mul_ps(q0[1], q1[1])),
                                    _mm256_mul_ps(q0[2], q1[2])),
                      _mm256_mul_ps(q0[3], q1[3]));
    const __m256 sign = _mm256_and_ps(d, negative_zero);
    const __m256 abs_d = _mm256_xor_ps(d, sign);
    const __m256 use_slerp = _mm256_and_ps(change, _mm256_cmp_ps(abs_d, _mm256_set1_ps(0.9995f), _CMP_LT_OQ));
    const __m256 u0 = _mm256_sub_ps(one, t);
    /* lerp on the short path: (1 - t, +-t) */
    __m256 w0 = u0,
           w1 = ga__select_x8(_mm256_cmp_ps(d, _mm256_setzero_ps(), _CMP_LT_OQ), _mm256_xor_ps(t, negative_zero), t);
    if (_mm256_movemask_ps(use_slerp)) {
        const __m256 d_minus_one = _mm256_sub_ps(abs_d, one);
        __m256 s0 =
            uniform ? ga__series_x8(uniform->u0, uniform->k0, d_minus_one) : ga__series_lanes_x8(u0, d_minus_one);
        __m256 s1 =
            uniform ? ga__series_x8(uniform->u1, uniform->k1, d_minus_one) : ga__series_lanes_x8(t, d_minus_one);
        const int wide = _mm256_movemask_ps(
            _mm256_and_ps(use_slerp, _mm256_cmp_ps(abs_d, _mm256_set1_ps(GA__SLERP_SERIES_MIN_DOT), _CMP_LT_OQ)));
        if (wide) { /* rare: more than ~91 degrees apart */
            float dots[8], u0s[8], u1s[8], weights0[8], weights1[8];
            _mm256_storeu_ps(dots, abs_d);
            _mm256_storeu_ps(u0s, u0);
            _mm256_storeu_ps(u1s, t);
            _mm256_storeu_ps(weights0, s0);
            _mm256_storeu_ps(weights1, s1);
            for (unsigned lanes = (unsigned)wide; lanes; lanes &= lanes - 1) {
                const int j = __builtin_ctz(lanes);
                ga__slerp_weights_libm(dots[j], u0s[j], u1s[j], &weights0[j], &weights1[j]);
            }
            s0 = _mm256_loadu_ps(weights0);
            s1 = _mm256_loadu_ps(weights1);
        }
        w0 = ga__select_x8(use_slerp, s0, w0);
        w1 = ga__select_x8(use_slerp, _mm256_xor_ps(s1, sign), w1);
    }
    __m256 m[4];
    for (int c = 0; c < 4; c++) m[c] = _mm256_add_ps(_mm256_mul_ps(w0, q0[c]), _mm256_mul_ps(w1, q1[c]));
    ga__normalize_x8(&m[0], &m[1], &m[2], &m[3]);
    for (int c = 0; c < 4; c++) q0[c] = ga__select_x8(change, m[c], q0[c]);
}

GA__AVX2_SHARED void ga__mix_lerp_avx2(float* value, const float* incoming, float weight, float* cumulative,
                                       uint32_t count) {
    const __m256 w = _mm256_set1_ps(weight), one = _mm256_set1_ps(1.0f);
    uint32_t i = 0;
    for (; i + 8 <= count; i += 8) {
        const __m256 c = _mm256_add_ps(_mm256_loadu_ps(cumulative + i), w), t = _mm256_div_ps(w, c),
                     s = _mm256_sub_ps(one, t);
        _mm256_storeu_ps(value + i, _mm256_add_ps(_mm256_mul_ps(_mm256_loadu_ps(value + i), s),
                                                  _mm256_mul_ps(_mm256_loadu_ps(incoming + i), t)));
        _mm256_storeu_ps(cumulative + i, c);
    }
    for (; i < count; i++) {
        const float c = cumulative[i] + weight, t = weight / c, s = 1.0f - t;
        value[i] = value[i] * s + incoming[i] * t;
        cumulative[i] = c;
    }
}

/* Quaternions [i, i + lanes) of a run through 8-lane steps: the last 1-7 through padded copies
 * (identity quaternions, weight 0), never past the caller's arrays. */
#    define GA__QUAT_STEPS(count, STEP)                                                                                \
        do {                                                                                                           \
            uint32_t i = 0;                                                                                            \
            for (; i + 8 <= (count); i += 8) STEP(i, 8);                                                               \
            if (i < (count)) STEP(i, (count)-i);                                                                       \
        } while (0)

GA__AVX2_INLINE void ga__mix_slerp_x8(float* value, const float* incoming, float weight, float* cumulative,
                                      uint32_t lanes) {
    __m256 q0[4], q1[4];
    ga__load_quats_x8(value, lanes, q0);
    ga__load_quats_x8(incoming, lanes, q1);
    const __m256 w = _mm256_set1_ps(weight);
    const __m256 c = _mm256_add_ps(ga__load_weights_x8(cumulative, lanes), w);
    const __m256 t = _mm256_div_ps(w, c);
    const __m256 first = _mm256_cmp_ps(t, _mm256_set1_ps(1.0f), _CMP_EQ_OQ);
    ga__slerp_flat_x8(q0, q1, t, _mm256_andnot_ps(first, _mm256_castsi256_ps(ga__first_lanes_x8(lanes))), NULL);
    for (int k = 0; k < 4; k++) q0[k] = ga__select_x8(first, q1[k], q0[k]);
    ga__store_quats_contiguous_x8(q0, lanes, value);
    ga__store_weights_x8(c, lanes, cumulative);
}

GA__AVX2_SHARED void ga__mix_slerp_avx2(float* value, const float* incoming, float weight, float* cumulative,
                                        uint32_t count) {
#    define GA__STEP(i, lanes)                                                                                         \
        ga__mix_slerp_x8(value + 4 * (size_t)(i), incoming + 4 * (size_t)(i), weight, cumulative + (i), lanes)
    GA__QUAT_STEPS(count, GA__STEP);
#    undef GA__STEP
}

GA__AVX2_SHARED void ga__mix_additive_lerp_avx2(float* additive, const float* incoming, const float* reference,
                                                float weight, float* cumulative, uint32_t count) {
    const __m256 w = _mm256_set1_ps(weight), zero = _mm256_setzero_ps();
    uint32_t i = 0;
    for (; i + 8 <= count; i += 8) {
        const __m256 c = _mm256_loadu_ps(cumulative + i);
        const __m256 base = _mm256_andnot_ps(_mm256_cmp_ps(c, zero, _CMP_EQ_OQ), _mm256_loadu_ps(additive + i));
        const __m256 delta = _mm256_sub_ps(_mm256_loadu_ps(incoming + i), _mm256_loadu_ps(reference + i));
        _mm256_storeu_ps(additive + i, _mm256_add_ps(base, _mm256_mul_ps(delta, w)));
        _mm256_storeu_ps(cumulative + i, _mm256_add_ps(c, w));
    }
    for (; i < count; i++) {
        const float base = cumulative[i] == 0.0f ? 0.0f : additive[i];
        additive[i] = base + (incoming[i] - reference[i]) * weight;
        cumulative[i] += weight;
    }
}

GA__AVX2_INLINE void ga__mix_additive_slerp_x8(float* additive, const float* incoming, const float* reference,
                                               float weight, float* cumulative, uint32_t lanes) {
    __m256 add[4], in[4], ref[4], delta[4], work[4];
    ga__load_quats_x8(additive, lanes, add);
    ga__load_quats_x8(incoming, lanes, in);
    ga__load_quats_x8(reference, lanes, ref);
    const __m256 c = ga__load_weights_x8(cumulative, lanes);
    const __m256 first = _mm256_cmp_ps(c, _mm256_setzero_ps(), _CMP_EQ_OQ);
    for (int k = 0; k < 3; k++) add[k] = _mm256_andnot_ps(first, add[k]);
    add[3] = ga__select_x8(first, _mm256_set1_ps(1.0f), add[3]);
    ga__quat_multiply_x8(ref, in, delta);
    ga__quat_multiply_x8(add, delta, work);
    if (weight == 1.0f) {
        for (int k = 0; k < 4; k++) add[k] = work[k];
    } else {
        ga__slerp_flat_x8(add, work, _mm256_set1_ps(weight), _mm256_castsi256_ps(ga__first_lanes_x8(lanes)), NULL);
    }
    ga__store_quats_contiguous_x8(add, lanes, additive);
    ga__store_weights_x8(_mm256_add_ps(c, _mm256_set1_ps(weight)), lanes, cumulative);
}

GA__AVX2_SHARED void ga__mix_additive_slerp_avx2(float* additive, const float* incoming, const float* reference,
                                                 float weight, float* cumulative, uint32_t count) {
#    define GA__STEP(i, lanes)                                                                                         \
        ga__mix_additive_slerp_x8(additive + 4 * (size_t)(i), incoming + 4 * (size_t)(i), reference + 4 * (size_t)(i), \
                                  weight, cumulative + (i), lanes)
    GA__QUAT_STEPS(count, GA__STEP);
#    undef GA__STEP
}

GA__AVX2_SHARED void ga__mix_apply_lerp_avx2(float* value, const float* original, const float* additive,
                                             float* cumulative, float* cumulative_additive, uint32_t count) {
    const __m256 one = _mm256_set1_ps(1.0f), full = _mm256_set1_ps(GA__MIX_FULL), zero = _mm256_setzero_ps();
    uint32_t i = 0;
    for (; i + 8 <= count; i += 8) {
        const __m256 c = _mm256_loadu_ps(cumulative + i), ca = _mm256_loadu_ps(cumulative_additive + i);
        const __m256 fill = _mm256_cmp_ps(c, full, _CMP_LT_OQ), add = _mm256_cmp_ps(ca, zero, _CMP_GT_OQ);
        if (_mm256_movemask_ps(_mm256_or_ps(fill, add))) {
            __m256 v = _mm256_loadu_ps(value + i);
            const __m256 t = _mm256_sub_ps(one, c), s = _mm256_sub_ps(one, t);
            v = ga__select_x8(fill, _mm256_add_ps(_mm256_mul_ps(v, s), _mm256_mul_ps(_mm256_loadu_ps(original + i), t)),
                              v);
            v = ga__select_x8(add, _mm256_add_ps(v, _mm256_loadu_ps(additive + i)), v);
            _mm256_storeu_ps(value + i, v);
        }
        _mm256_storeu_ps(cumulative + i, zero);
        _mm256_storeu_ps(cumulative_additive + i, zero);
    }
    for (; i < count; i++) {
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

GA__AVX2_INLINE void ga__mix_apply_slerp_x8(float* value, const float* original, const float* additive,
                                            float* cumulative, float* cumulative_additive, uint32_t lanes) {
    const __m256 one = _mm256_set1_ps(1.0f), used = _mm256_castsi256_ps(ga__first_lanes_x8(lanes));
    const __m256 c = ga__load_weights_x8(cumulative, lanes);
    const __m256 ca = ga__load_weights_x8(cumulative_additive, lanes);
    const __m256 fill = _mm256_and_ps(used, _mm256_cmp_ps(c, _mm256_set1_ps(GA__MIX_FULL), _CMP_LT_OQ));
    const __m256 add = _mm256_cmp_ps(ca, _mm256_setzero_ps(), _CMP_GT_OQ);
    if (_mm256_movemask_ps(_mm256_or_ps(fill, add))) {
        __m256 q[4];
        ga__load_quats_x8(value, lanes, q);
        if (_mm256_movemask_ps(fill)) {
            __m256 o[4];
            ga__load_quats_x8(original, lanes, o);
            const __m256 t = _mm256_sub_ps(one, c);
            const __m256 copy = _mm256_and_ps(fill, _mm256_cmp_ps(t, one, _CMP_EQ_OQ));
            ga__slerp_flat_x8(q, o, t, _mm256_andnot_ps(copy, fill), NULL);
            for (int k = 0; k < 4; k++) q[k] = ga__select_x8(copy, o[k], q[k]);
        }
        if (_mm256_movemask_ps(add)) {
            __m256 a[4], work[4];
            ga__load_quats_x8(additive, lanes, a);
            ga__quat_multiply_x8(q, a, work);
            for (int k = 0; k < 4; k++) q[k] = ga__select_x8(add, work[k], q[k]);
        }
        ga__store_quats_contiguous_x8(q, lanes, value);
    }
    ga__store_weights_x8(_mm256_setzero_ps(), lanes, cumulative);
    ga__store_weights_x8(_mm256_setzero_ps(), lanes, cumulative_additive);
}

GA__AVX2_SHARED void ga__mix_apply_slerp_avx2(float* value, const float* original, const float* additive,
                                              float* cumulative, float* cumulative_additive, uint32_t count) {
#    define GA__STEP(i, lanes)                                                                                         \
        ga__mix_apply_slerp_x8(value + 4 * (size_t)(i), original + 4 * (size_t)(i), additive + 4 * (size_t)(i),        \
                               cumulative + (i), cumulative_additive + (i), lanes)
    GA__QUAT_STEPS(count, GA__STEP);
#    undef GA__STEP
}

/* ---- segments of one weight (see ga__mix_blend_fn): t and the slerp coefficients broadcast once ---- */

GA__AVX2_INLINE void ga__coefficients_x8(float t, ga__slerp_coefficients_x8* v) {
    ga__slerp_coefficients c;
    ga__slerp_coefficients_init(t, &c);
    v->u0 = _mm256_set1_ps(c.u0);
    v->u1 = _mm256_set1_ps(c.u1);
    for (int k = 0; k < 6; k++) {
        v->k0[k] = _mm256_set1_ps(c.k0[k]);
        v->k1[k] = _mm256_set1_ps(c.k1[k]);
    }
}

GA__AVX2_SHARED void ga__mix_blend_lerp_avx2(float* value, const float* incoming, float t, uint32_t count) {
    const float s = 1.0f - t;
    const __m256 tt = _mm256_set1_ps(t), ss = _mm256_set1_ps(s);
    uint32_t i = 0;
    for (; i + 8 <= count; i += 8)
        _mm256_storeu_ps(value + i, _mm256_add_ps(_mm256_mul_ps(_mm256_loadu_ps(value + i), ss),
                                                  _mm256_mul_ps(_mm256_loadu_ps(incoming + i), tt)));
    if (i < count) {
        const __m256i m = ga__first_lanes_x8(count - i);
        _mm256_maskstore_ps(value + i, m,
                            _mm256_add_ps(_mm256_mul_ps(_mm256_maskload_ps(value + i, m), ss),
                                          _mm256_mul_ps(_mm256_maskload_ps(incoming + i, m), tt)));
    }
}

/* Quaternions value + at[j], j < lanes (1..8), as x, y, z, w lanes (0 beyond): the inverse of
 * ga__store_quats_x8's layout (register j holds lanes j and j + 4). */
GA__AVX2_INLINE void ga__gather_quats_x8(const float* base, const uint32_t* at, uint32_t lanes, __m256* out) {
    __m256 q[4];
    if (lanes == 8) { /* the common case, without a test per quaternion */
        for (uint32_t j = 0; j < 4; j++)
            q[j] = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(base + at[j])),
                                        _mm_loadu_ps(base + at[j + 4]), 1);
    } else {
        for (uint32_t j = 0; j < 4; j++) {
            const __m128 low = j < lanes ? _mm_loadu_ps(base + at[j]) : _mm_setzero_ps();
            const __m128 high = j + 4 < lanes ? _mm_loadu_ps(base + at[j + 4]) : _mm_setzero_ps();
            q[j] = _mm256_insertf128_ps(_mm256_castps128_ps256(low), high, 1);
        }
    }
    const __m256d xy01 = _mm256_castps_pd(_mm256_unpacklo_ps(q[0], q[1])),
                  xy23 = _mm256_castps_pd(_mm256_unpacklo_ps(q[2], q[3]));
    const __m256d zw01 = _mm256_castps_pd(_mm256_unpackhi_ps(q[0], q[1])),
                  zw23 = _mm256_castps_pd(_mm256_unpackhi_ps(q[2], q[3]));
    out[0] = _mm256_castpd_ps(_mm256_unpacklo_pd(xy01, xy23));
    out[1] = _mm256_castpd_ps(_mm256_unpackhi_pd(xy01, xy23));
    out[2] = _mm256_castpd_ps(_mm256_unpacklo_pd(zw01, zw23));
    out[3] = _mm256_castpd_ps(_mm256_unpackhi_pd(zw01, zw23));
}

GA__AVX2_SHARED void ga__mix_blend_slerp_avx2(float* value, const float* incoming, const uint32_t* at, float t,
                                              uint32_t count) {
    ga__slerp_coefficients_x8 v;
    ga__coefficients_x8(t, &v);
    const __m256 tt = _mm256_set1_ps(t);
    for (uint32_t i = 0; i < count; i += 8) {
        const uint32_t lanes = count - i < 8 ? count - i : 8;
        __m256 q0[4], q1[4];
        ga__gather_quats_x8(value, at + i, lanes, q0);
        ga__gather_quats_x8(incoming, at + i, lanes, q1);
        ga__slerp_flat_x8(q0, q1, tt, _mm256_castsi256_ps(ga__first_lanes_x8(lanes)), &v);
        ga__store_quats_x8(q0[0], q0[1], q0[2], q0[3], at + i, lanes, value);
    }
}

GA__AVX2_SHARED void ga__mix_add_lerp_avx2(float* value, const float* incoming, const float* reference, float weight,
                                           uint32_t count) {
    const __m256 w = _mm256_set1_ps(weight);
    uint32_t i = 0;
    for (; i + 8 <= count; i += 8) {
        const __m256 delta = _mm256_sub_ps(_mm256_loadu_ps(incoming + i), _mm256_loadu_ps(reference + i));
        _mm256_storeu_ps(value + i, _mm256_add_ps(_mm256_loadu_ps(value + i), _mm256_mul_ps(delta, w)));
    }
    if (i < count) {
        const __m256i m = ga__first_lanes_x8(count - i);
        const __m256 delta = _mm256_sub_ps(_mm256_maskload_ps(incoming + i, m), _mm256_maskload_ps(reference + i, m));
        _mm256_maskstore_ps(value + i, m, _mm256_add_ps(_mm256_maskload_ps(value + i, m), _mm256_mul_ps(delta, w)));
    }
}

GA__AVX2_SHARED void ga__mix_add_slerp_avx2(float* value, const float* incoming, const float* reference,
                                            const uint32_t* at, float weight, uint32_t count) {
    ga__slerp_coefficients_x8 v;
    ga__coefficients_x8(weight, &v);
    const __m256 w = _mm256_set1_ps(weight);
    for (uint32_t i = 0; i < count; i += 8) {
        const uint32_t lanes = count - i < 8 ? count - i : 8;
        __m256 in[4], ref[4], a[4], q[4], work[4];
        ga__gather_quats_x8(incoming, at + i, lanes, in);
        ga__gather_quats_x8(reference, at + i, lanes, ref);
        ga__quat_multiply_x8(ref, in, work);
        if (weight == 1.0f) {
            for (int k = 0; k < 4; k++) a[k] = work[k];
        } else {
            a[0] = a[1] = a[2] = _mm256_setzero_ps();
            a[3] = _mm256_set1_ps(1.0f);
            ga__slerp_flat_x8(a, work, w, _mm256_castsi256_ps(ga__first_lanes_x8(lanes)), &v);
        }
        ga__gather_quats_x8(value, at + i, lanes, q);
        ga__quat_multiply_x8(q, a, work);
        ga__store_quats_x8(work[0], work[1], work[2], work[3], at + i, lanes, value);
    }
}
#    undef GA__QUAT_STEPS

/* ---- GA_CLIP_KEYS_COMPACT keys: ga__compact_rotations_scalar and ga__compact_lerp_scalar 8 at a time ---- */

/* 8 int16 lanes as floats. */
GA__AVX2_INLINE __m256 ga__lanes_to_float_x8(__m128i lanes) { return _mm256_cvtepi32_ps(_mm256_cvtepi16_epi32(lanes)); }

/* 8 smallest-three rotations to x y z w lanes (ga__compact_rotations_scalar). The flag bits go to the
 * sign position, where blendv reads its mask: the index bits choose the placement in two levels. */
GA__AVX2_INLINE void ga__compact_decode_x8(const int16_t* la, const int16_t* lb, const int16_t* lc, __m256* x,
                                           __m256* y, __m256* z, __m256* w) {
    const __m256i clear = _mm256_set1_epi32(~1);
    const __m256i wa = _mm256_cvtepi16_epi32(_mm_loadu_si128((const __m128i*)la));
    const __m256i wb = _mm256_cvtepi16_epi32(_mm_loadu_si128((const __m128i*)lb));
    const __m256i wc = _mm256_cvtepi16_epi32(_mm_loadu_si128((const __m128i*)lc));
    const __m256 scale = _mm256_set1_ps(GA__COMPACT_ROTATION_SCALE);
    const __m256 a = _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_and_si256(wa, clear)), scale);
    const __m256 b = _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_and_si256(wb, clear)), scale);
    const __m256 c = _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_and_si256(wc, clear)), scale);
    const __m256 rest =
        _mm256_sub_ps(_mm256_set1_ps(1.0f),
                      _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(a, a), _mm256_mul_ps(b, b)), _mm256_mul_ps(c, c)));
    const __m256 root = _mm256_sqrt_ps(_mm256_max_ps(rest, _mm256_setzero_ps()));
    const __m256 d = _mm256_xor_ps(root, _mm256_castsi256_ps(_mm256_slli_epi32(wc, 31))); /* lane c's bit: sign */
    const __m256 bit0 = _mm256_castsi256_ps(_mm256_slli_epi32(wa, 31));                   /* index bit 0 */
    const __m256 bit1 = _mm256_castsi256_ps(_mm256_slli_epi32(wb, 31));                   /* index bit 1 */
    *x = _mm256_blendv_ps(d, a, _mm256_or_ps(bit0, bit1));                                /* index 0: d */
    *y = _mm256_blendv_ps(_mm256_blendv_ps(a, d, bit0), b, bit1);                         /* 0: a, 1: d, 2 and 3: b */
    *z = _mm256_blendv_ps(b, _mm256_blendv_ps(d, c, bit0), bit1);                         /* 0 and 1: b, 2: d, 3: c */
    *w = _mm256_blendv_ps(c, d, _mm256_and_ps(bit0, bit1));                               /* index 3: d */
}

/* ga__compact_rotations_scalar 8 at a time (the last 8 again for a partial tail; fewer than 8: the
 * scalar decode). */
GA__AVX2_SHARED void ga__compact_rotations_avx2(const int16_t* lanes, uint32_t count, uint32_t first, uint32_t n,
                                                float* out) {
    if (n < 8) {
        ga__compact_rotations_scalar(lanes, count, first, n, out);
        return;
    }
    const int16_t* la = lanes + first;
    const int16_t* lb = lanes + count + first;
    const int16_t* lc = lanes + 2 * (size_t)count + first;
    for (uint32_t i = 0;; i += 8) {
        if (i + 8 > n) i = n - 8; /* each output depends on its own lanes only: rewriting gives its bits */
        __m256 x, y, z, w;
        ga__compact_decode_x8(la + i, lb + i, lc + i, &x, &y, &z, &w);
        _mm256_storeu_ps(out + i, x);
        _mm256_storeu_ps(out + n + i, y);
        _mm256_storeu_ps(out + 2 * (size_t)n + i, z);
        _mm256_storeu_ps(out + 3 * (size_t)n + i, w);
        if (i + 8 >= n) break;
    }
}

/* Both keys decoded to a stack buffer first, then the float kernel: the decodes are short independent
 * chains that overlap well, which a decode fused into the long slerp chain did not (measured). */
GA__AVX2_SHARED void ga__compact_slerp_batch_avx2(const int16_t* a, const int16_t* b, uint32_t count, float u,
                                                  int exact, const uint32_t* targets, float* rotations) {
    ga__compact_slerp_chunks(ga__compact_rotations_avx2, ga__slerp_batch_avx2, a, b, count, u, exact, targets,
                             rotations);
}

GA__AVX2_INLINE void ga__compact_lerp_x8(const float* mid, const float* step, const int16_t* key0, const int16_t* key1,
                                         int exact, __m256 u, float* out) {
    const __m256 m = _mm256_loadu_ps(mid), s = _mm256_loadu_ps(step);
    const __m256 l0 = ga__lanes_to_float_x8(_mm_loadu_si128((const __m128i*)key0));
    if (exact) {
        _mm256_storeu_ps(out, _mm256_add_ps(m, _mm256_mul_ps(l0, s)));
        return;
    }
    const __m256 l1 = ga__lanes_to_float_x8(_mm_loadu_si128((const __m128i*)key1));
    const __m256 lane = _mm256_add_ps(l0, _mm256_mul_ps(u, _mm256_sub_ps(l1, l0))); /* lerp in lane space */
    _mm256_storeu_ps(out, _mm256_add_ps(m, _mm256_mul_ps(lane, s)));
}

/* ga__compact_lerp_scalar's 4 floats at once; the lanes past `count` are computed and dropped. */
GA__AVX2_INLINE __m128 ga__compact_lerp_x4(const float* mid, const float* step, const int16_t* key0,
                                           const int16_t* key1, int exact, float u) {
    const __m128 m = _mm_loadu_ps(mid), s = _mm_loadu_ps(step);
    const __m128 l0 = _mm_cvtepi32_ps(_mm_cvtepi16_epi32(_mm_loadl_epi64((const __m128i*)key0)));
    if (exact) return _mm_add_ps(m, _mm_mul_ps(l0, s));
    const __m128 l1 = _mm_cvtepi32_ps(_mm_cvtepi16_epi32(_mm_loadl_epi64((const __m128i*)key1)));
    const __m128 lane = _mm_add_ps(l0, _mm_mul_ps(_mm_set1_ps(u), _mm_sub_ps(l1, l0)));
    return _mm_add_ps(m, _mm_mul_ps(lane, s));
}

/* Fewer than 8 floats: 4 at a time (the last 4 again), or 3 (one vector over the clip block's spare
 * lanes, clip_compact.c; 3 floats stored), or the scalar reference. */
GA__AVX2_INLINE void ga__compact_lerp_short(const float* ranges, const int16_t* key0, const int16_t* key1,
                                            uint32_t count, int exact, float u, float* out) {
    const float* mid = ranges;
    const float* step = ranges + count;
    if (count >= 4) {
        _mm_storeu_ps(out, ga__compact_lerp_x4(mid, step, key0, key1, exact, u));
        const uint32_t i = count - 4;
        _mm_storeu_ps(out + i, ga__compact_lerp_x4(mid + i, step + i, key0 + i, key1 + i, exact, u));
    } else if (count == 3) {
        const __m128 v = ga__compact_lerp_x4(mid, step, key0, key1, exact, u);
        _mm_storel_pi((__m64*)out, v);
        _mm_store_ss(out + 2, _mm_movehl_ps(v, v));
    } else {
        ga__compact_lerp_scalar(ranges, key0, key1, count, exact, u, out);
    }
}

GA__AVX2_SHARED void ga__compact_lerp_avx2(const float* ranges, const int16_t* key0, const int16_t* key1,
                                           uint32_t count, int exact, float u, float* out) {
    if (count < 8) {
        ga__compact_lerp_short(ranges, key0, key1, count, exact, u, out);
        return;
    }
    const float* mid = ranges;
    const float* step = ranges + count;
    const __m256 uu = _mm256_set1_ps(u);
    uint32_t i = 0;
    for (; i + 8 <= count; i += 8) ga__compact_lerp_x8(mid + i, step + i, key0 + i, key1 + i, exact, uu, out + i);
    if (i < count) { /* the last 8 again (out does not alias the keys) */
        i = count - 8;
        ga__compact_lerp_x8(mid + i, step + i, key0 + i, key1 + i, exact, uu, out + i);
    }
}

#    undef GA__AVX2_INLINE
#    undef GA__AVX2_FUNCTION
#    undef GA__AVX2_SHARED

const ga__kernels ga__kernels_avx2 = {GA__SIMD_AVX2,
                                      "avx2",
                                      ga__lerp_run_avx2,
                                      ga__slerp_batch_avx2,
                                      ga__world_avx2,
                                      ga__mix_lerp_avx2,
                                      ga__mix_slerp_avx2,
                                      ga__mix_additive_lerp_avx2,
                                      ga__mix_additive_slerp_avx2,
                                      ga__mix_apply_lerp_avx2,
                                      ga__mix_apply_slerp_avx2,
                                      ga__world_x8_avx2,
                                      ga__mix_blend_lerp_avx2,
                                      ga__mix_blend_slerp_avx2,
                                      ga__mix_add_lerp_avx2,
                                      ga__mix_add_slerp_avx2,
                                      ga__mix_accumulate_additive_lerp_scalar,
                                      ga__mix_accumulate_additive_slerp_scalar,
                                      ga__mix_combine_lerp_scalar,
                                      ga__mix_combine_slerp_scalar,
                                      ga__compact_slerp_batch_avx2,
                                      ga__compact_lerp_avx2};
#endif /* GA__KERNELS_AVX2 */
