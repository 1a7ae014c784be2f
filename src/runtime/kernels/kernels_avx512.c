/* AVX-512 (F and VL) kernels, 16 lanes, compiled with target attributes and chosen at run time. The
 * operations of kernels_scalar.c in the same order (identical bits); the last partial vector uses
 * masked loads and stores instead of a scalar tail. */
#include "runtime/kernels/kernels.h"

#ifdef GA__KERNELS_AVX512
#    include "runtime/anim_math.h"

#    include <immintrin.h>

#    define GA__AVX512_INLINE static inline __attribute__((always_inline, target("avx512f,avx512vl")))
#    define GA__AVX512_FUNCTION static __attribute__((target("avx512f,avx512vl")))

GA__AVX512_FUNCTION void ga__lerp_run_avx512(const float* restrict v0, const float* restrict v1, uint32_t count,
                                             float u, float* restrict out) {
    const __m512 uu = _mm512_set1_ps(u);
    uint32_t i = 0;
    for (; i + 16 <= count; i += 16) {
        const __m512 a = _mm512_loadu_ps(v0 + i);
        _mm512_storeu_ps(out + i, _mm512_add_ps(a, _mm512_mul_ps(uu, _mm512_sub_ps(_mm512_loadu_ps(v1 + i), a))));
    }
    if (i < count) {
        const __mmask16 m = (__mmask16)((1u << (count - i)) - 1u);
        const __m512 a = _mm512_maskz_loadu_ps(m, v0 + i);
        _mm512_mask_storeu_ps(out + i, m,
                              _mm512_add_ps(a, _mm512_mul_ps(uu, _mm512_sub_ps(_mm512_maskz_loadu_ps(m, v1 + i), a))));
    }
}

GA__AVX512_INLINE __m512 ga__series_x16(__m512 u, const float* k, __m512 d_minus_one) {
    const __m512 one = _mm512_set1_ps(1.0f);
    __m512 r = one;
    for (int i = 5; i >= 0; i--)
        r = _mm512_add_ps(one, _mm512_mul_ps(_mm512_mul_ps(d_minus_one, _mm512_set1_ps(k[i])), r));
    return _mm512_mul_ps(u, r);
}

/* 16-lane ga__normalize_x4. */
GA__AVX512_INLINE void ga__normalize_x16(__m512* x, __m512* y, __m512* z, __m512* w) {
    const __m512 one = _mm512_set1_ps(1.0f);
    const __m512 length_squared =
        _mm512_add_ps(_mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(*x, *x), _mm512_mul_ps(*y, *y)), _mm512_mul_ps(*z, *z)),
                      _mm512_mul_ps(*w, *w));
    const __mmask16 valid = _mm512_cmp_ps_mask(length_squared, _mm512_setzero_ps(), _CMP_GT_OQ) &
                            _mm512_cmp_ps_mask(length_squared, _mm512_set1_ps(3.40282347e38f), _CMP_LE_OQ);
    const __mmask16 is_unit = _mm512_cmp_ps_mask(length_squared, one, _CMP_EQ_OQ);
    const __m512 inverse = _mm512_mask_blend_ps(is_unit, _mm512_div_ps(one, _mm512_sqrt_ps(length_squared)), one);
    *x = _mm512_maskz_mul_ps(valid, *x, inverse);
    *y = _mm512_maskz_mul_ps(valid, *y, inverse);
    *z = _mm512_maskz_mul_ps(valid, *z, inverse);
    *w = _mm512_mask_mul_ps(one, valid, *w, inverse);
}

/* Stores `lanes` (1..16) quaternions given as x, y, z, w lanes to rotations + targets[j]. */
GA__AVX512_INLINE void ga__store_quats_x16(__m512 x, __m512 y, __m512 z, __m512 w, const uint32_t* targets,
                                           uint32_t lanes, float* rotations) {
    const __m512 xy_low = _mm512_unpacklo_ps(x, y), xy_high = _mm512_unpackhi_ps(x, y);
    const __m512 zw_low = _mm512_unpacklo_ps(z, w), zw_high = _mm512_unpackhi_ps(z, w);
    __m512 q[4]; /* q[i] holds the quaternions of lanes i, i + 4, i + 8, i + 12 in its 128-bit blocks */
    q[0] = _mm512_castpd_ps(_mm512_unpacklo_pd(_mm512_castps_pd(xy_low), _mm512_castps_pd(zw_low)));
    q[1] = _mm512_castpd_ps(_mm512_unpackhi_pd(_mm512_castps_pd(xy_low), _mm512_castps_pd(zw_low)));
    q[2] = _mm512_castpd_ps(_mm512_unpacklo_pd(_mm512_castps_pd(xy_high), _mm512_castps_pd(zw_high)));
    q[3] = _mm512_castpd_ps(_mm512_unpackhi_pd(_mm512_castps_pd(xy_high), _mm512_castps_pd(zw_high)));
    if (lanes == 16) { /* the common case, unrolled: no per-lane branch */
        for (uint32_t j = 0; j < 4; j++) {
            _mm_storeu_ps(rotations + targets[j], _mm512_castps512_ps128(q[j]));
            _mm_storeu_ps(rotations + targets[4 + j], _mm512_extractf32x4_ps(q[j], 1));
            _mm_storeu_ps(rotations + targets[8 + j], _mm512_extractf32x4_ps(q[j], 2));
            _mm_storeu_ps(rotations + targets[12 + j], _mm512_extractf32x4_ps(q[j], 3));
        }
        return;
    }
    for (uint32_t j = 0; j < lanes; j++) {
        const __m512 v = q[j & 3];
        __m128 quaternion;
        switch (j >> 2) {
        case 0: quaternion = _mm512_castps512_ps128(v); break;
        case 1: quaternion = _mm512_extractf32x4_ps(v, 1); break;
        case 2: quaternion = _mm512_extractf32x4_ps(v, 2); break;
        default: quaternion = _mm512_extractf32x4_ps(v, 3); break;
        }
        _mm_storeu_ps(rotations + targets[j], quaternion);
    }
}

GA__AVX512_FUNCTION void ga__slerp_batch_avx512(const float* a, const float* b, uint32_t count, float u, int exact,
                                                const uint32_t* targets, float* rotations) {
    ga__slerp_coefficients c;
    ga__slerp_coefficients_init(u, &c);
    const __m512 zero = _mm512_setzero_ps(), one = _mm512_set1_ps(1.0f), u0 = _mm512_set1_ps(c.u0),
                 u1 = _mm512_set1_ps(c.u1);
    for (uint32_t next = 0; next < count;) {
        /* a partial last vector is the last 16 again when there are 16 (lanes are independent and
         * rewriting a rotation gives its bits); masked lanes only for batches of fewer than 16 */
        const uint32_t i = count - next < 16 && count >= 16 ? count - 16 : next;
        const uint32_t lanes = count - i < 16 ? count - i : 16;
        next = i + lanes;
        const __mmask16 used = (__mmask16)(lanes == 16 ? 0xFFFFu : (1u << lanes) - 1u);
        /* unused lanes hold the identity, so they never take the libm path */
        const __m512 ax = _mm512_mask_loadu_ps(zero, used, a + i), ay = _mm512_mask_loadu_ps(zero, used, a + count + i),
                     az = _mm512_mask_loadu_ps(zero, used, a + 2 * (size_t)count + i),
                     aw = _mm512_mask_loadu_ps(one, used, a + 3 * (size_t)count + i);
        __m512 x = ax, y = ay, z = az, w = aw;
        if (!exact) {
            const __m512 bx = _mm512_mask_loadu_ps(zero, used, b + i),
                         by = _mm512_mask_loadu_ps(zero, used, b + count + i),
                         bz = _mm512_mask_loadu_ps(zero, used, b + 2 * (size_t)count + i),
                         bw = _mm512_mask_loadu_ps(one, used, b + 3 * (size_t)count + i);
            const __m512 d = _mm512_add_ps(
                _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(ax, bx), _mm512_mul_ps(ay, by)), _mm512_mul_ps(az, bz)),
                _mm512_mul_ps(aw, bw));
            const __m512 sign =
                _mm512_castsi512_ps(_mm512_and_si512(_mm512_castps_si512(d), _mm512_set1_epi32((int32_t)0x80000000u)));
            const __m512 abs_d =
                _mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(d), _mm512_castps_si512(sign)));
            const __m512 d_minus_one = _mm512_sub_ps(abs_d, one);
            __m512 w0 = ga__series_x16(u0, c.k0, d_minus_one);
            __m512 w1 = ga__series_x16(u1, c.k1, d_minus_one);
            const __mmask16 wide = _mm512_cmp_ps_mask(abs_d, _mm512_set1_ps(GA__SLERP_SERIES_MIN_DOT), _CMP_LT_OQ);
            if (wide) { /* rare: keys more than ~91 degrees apart */
                float dots[16], weights0[16], weights1[16];
                _mm512_storeu_ps(dots, abs_d);
                _mm512_storeu_ps(weights0, w0);
                _mm512_storeu_ps(weights1, w1);
                for (int j = 0; j < 16; j++)
                    if (wide & (1u << j)) ga__slerp_weights_libm(dots[j], c.u0, c.u1, &weights0[j], &weights1[j]);
                w0 = _mm512_loadu_ps(weights0);
                w1 = _mm512_loadu_ps(weights1);
            }
            w1 = _mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(w1), _mm512_castps_si512(sign)));
            x = _mm512_add_ps(_mm512_mul_ps(w0, ax), _mm512_mul_ps(w1, bx));
            y = _mm512_add_ps(_mm512_mul_ps(w0, ay), _mm512_mul_ps(w1, by));
            z = _mm512_add_ps(_mm512_mul_ps(w0, az), _mm512_mul_ps(w1, bz));
            w = _mm512_add_ps(_mm512_mul_ps(w0, aw), _mm512_mul_ps(w1, bw));
        }
        ga__normalize_x16(&x, &y, &z, &w);
        ga__store_quats_x16(x, y, z, w, targets + i, lanes, rotations);
    }
}

/* ---- world pass: 16 slots at a time: the local entries in SoA with 16-lane vectors (masked loads
 * for the last chunk), transposed to per-slot rows, then per slot one 16-lane product (all 4 columns). */

/* Lanes j = 0..count-1 of v[3 * j + c], c = 0, 1, 2 (count <= 16 xyz triples). */
GA__AVX512_INLINE void ga__load_xyz_x16(const float* v, uint32_t count, __m512* x, __m512* y, __m512* z) {
    const uint32_t floats = 3 * count;
    const __mmask16 m0 = (__mmask16)(floats >= 16 ? 0xFFFFu : (1u << floats) - 1u);
    const __mmask16 m1 = (__mmask16)(floats >= 32 ? 0xFFFFu : floats <= 16 ? 0u : (1u << (floats - 16)) - 1u);
    const __mmask16 m2 = (__mmask16)(floats <= 32 ? 0u : (1u << (floats - 32)) - 1u);
    const __m512 a = _mm512_maskz_loadu_ps(m0, v), b = _mm512_maskz_loadu_ps(m1, v + 16),
                 c = _mm512_maskz_loadu_ps(m2, v + 32);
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
        component[c] =
            _mm512_mask_blend_ps((__mmask16)0xFF00u, _mm512_permutex2var_ps(quaternions[0], index, quaternions[1]),
                                 _mm512_permutex2var_ps(quaternions[2], index, quaternions[3]));
    }
    const __m512 x = component[0], y = component[1], z = component[2], w = component[3];
    const __m512 one = _mm512_set1_ps(1.0f);
    const __m512 length_squared =
        _mm512_add_ps(_mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(x, x), _mm512_mul_ps(y, y)), _mm512_mul_ps(z, z)),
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
 * (P_0 E_0 + P_1 E_1) + (P_2 E_2 + [0 0 0 P_3]) on 16 lanes: the ga__affine_mul12 operations. */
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
        world = ga__world_x16(parent == (int32_t)slot - 1 ? *previous : _mm512_loadu_ps(out + 16 * (size_t)parent), e0,
                              e1, e2);
    const __m512 last_row = _mm512_setr_ps(0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1.0f);
    _mm512_storeu_ps(out + 16 * (size_t)slot, _mm512_mask_blend_ps((__mmask16)0x8888u, world, last_row));
    *previous = world;
}

GA__AVX512_FUNCTION void ga__world_avx512(const int32_t* parents, const float* translations, const float* rotations,
                                          const float* scales, uint32_t n, float* out) {
    float block[16 * 12];
    __m512 previous = _mm512_setzero_ps();
    const __m512i spread0 = _mm512_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3);
    for (uint32_t slot = 0; slot < n; slot += 16) {
        const uint32_t count = n - slot < 16 ? n - slot : 16;
        ga__local_x16(translations + 3 * (size_t)slot, rotations + 4 * (size_t)slot, scales + 3 * (size_t)slot, count,
                      block);
        /* Row k of slot j's local matrix, L(k, 0..3) = entries k, 3 + k, 6 + k, 9 + k: a 4 x 16 transpose
         * per k; g[k][i] holds the rows of slots 4b + i in its 128-bit blocks b. */
        __m512 g[3][4];
        for (int k = 0; k < 3; k++) {
            const __m512 a = _mm512_loadu_ps(block + 16 * k), b = _mm512_loadu_ps(block + 16 * (3 + k)),
                         c = _mm512_loadu_ps(block + 16 * (6 + k)), d = _mm512_loadu_ps(block + 16 * (9 + k));
            const __m512d ab_low = _mm512_castps_pd(_mm512_unpacklo_ps(a, b)),
                          ab_high = _mm512_castps_pd(_mm512_unpackhi_ps(a, b));
            const __m512d cd_low = _mm512_castps_pd(_mm512_unpacklo_ps(c, d)),
                          cd_high = _mm512_castps_pd(_mm512_unpackhi_ps(c, d));
            g[k][0] = _mm512_castpd_ps(_mm512_unpacklo_pd(ab_low, cd_low));
            g[k][1] = _mm512_castpd_ps(_mm512_unpackhi_pd(ab_low, cd_low));
            g[k][2] = _mm512_castpd_ps(_mm512_unpacklo_pd(ab_high, cd_high));
            g[k][3] = _mm512_castpd_ps(_mm512_unpackhi_pd(ab_high, cd_high));
        }
        for (uint32_t b = 0; 4 * b < count; b++) {
            const __m512i spread = _mm512_add_epi32(spread0, _mm512_set1_epi32((int)(4 * b)));
            const uint32_t first = slot + 4 * b, left = count - 4 * b;
            ga__world_slot_x16(&previous, g[0][0], g[1][0], g[2][0], spread, first, parents[first], out);
            if (left > 1)
                ga__world_slot_x16(&previous, g[0][1], g[1][1], g[2][1], spread, first + 1, parents[first + 1], out);
            if (left > 2)
                ga__world_slot_x16(&previous, g[0][2], g[1][2], g[2][2], spread, first + 2, parents[first + 2], out);
            if (left > 3)
                ga__world_slot_x16(&previous, g[0][3], g[1][3], g[2][3], spread, first + 3, parents[first + 3], out);
        }
    }
}

/* ---- the mixer's segment kernels (see ga__mix_blend_fn): 16 items per step, quaternions as x, y, z,
 * w lanes; the operations of kernels_scalar.c in the same order ---- */

GA__AVX512_INLINE __mmask16 ga__first_lanes_x16(uint32_t lanes) {
    return (__mmask16)(lanes >= 16 ? 0xFFFFu : (1u << lanes) - 1u);
}

GA__AVX512_INLINE __m512 ga__negate_x16(__m512 v) {
    return _mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(v), _mm512_set1_epi32((int32_t)0x80000000u)));
}

/* (x, y, z, w) := a * b on 16 lanes: the operations of ga__quat_multiply_scalar. */
GA__AVX512_INLINE void ga__quat_multiply_x16(const __m512* a, const __m512* b, __m512* out) {
#    define GA__M(i, j) _mm512_mul_ps(a[i], b[j])
    out[0] = _mm512_sub_ps(_mm512_add_ps(_mm512_add_ps(GA__M(0, 3), GA__M(3, 0)), GA__M(1, 2)), GA__M(2, 1));
    out[1] = _mm512_sub_ps(_mm512_add_ps(_mm512_add_ps(GA__M(1, 3), GA__M(3, 1)), GA__M(2, 0)), GA__M(0, 2));
    out[2] = _mm512_sub_ps(_mm512_add_ps(_mm512_add_ps(GA__M(2, 3), GA__M(3, 2)), GA__M(0, 1)), GA__M(1, 0));
    out[3] = _mm512_sub_ps(_mm512_sub_ps(_mm512_sub_ps(GA__M(3, 3), GA__M(0, 0)), GA__M(1, 1)), GA__M(2, 2));
#    undef GA__M
}

/* ga__slerp_flat_scalar on 16 lanes at the t of `c` (the same in every lane): q0 := slerpFlat(q0, q1, t)
 * in the lanes of `active`. Both scalar branches end in normalize(a * q0 + b * q1), so the lanes pick
 * their pair (sine ratios, or 1 - t and +-t) and share one combination. */
GA__AVX512_INLINE void ga__slerp_flat_x16(__m512* q0, const __m512* q1, const ga__slerp_coefficients* c,
                                          __mmask16 active) {
    const __m512 one = _mm512_set1_ps(1.0f), t = _mm512_set1_ps(c->u1);
    const __mmask16 equal = _mm512_cmp_ps_mask(q0[0], q1[0], _CMP_EQ_OQ) &
                            _mm512_cmp_ps_mask(q0[1], q1[1], _CMP_EQ_OQ) &
                            _mm512_cmp_ps_mask(q0[2], q1[2], _CMP_EQ_OQ) & _mm512_cmp_ps_mask(q0[3], q1[3], _CMP_EQ_OQ);
    const __mmask16 change = (__mmask16)(active & ~equal);
    if (!change) return;
    const __m512 d =
        _mm512_add_ps(_mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(q0[0], q1[0]), _mm512_mul_ps(q0[1], q1[1])),
                                    _mm512_mul_ps(q0[2], q1[2])),
                      _mm512_mul_ps(q0[3], q1[3]));
    const __m512 sign =
        _mm512_castsi512_ps(_mm512_and_si512(_mm512_castps_si512(d), _mm512_set1_epi32((int32_t)0x80000000u)));
    const __m512 abs_d = _mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(d), _mm512_castps_si512(sign)));
    const __mmask16 use_slerp = change & _mm512_cmp_ps_mask(abs_d, _mm512_set1_ps(0.9995f), _CMP_LT_OQ);
    /* lerp on the short path: (1 - t, +-t) */
    __m512 w0 = _mm512_sub_ps(one, t);
    __m512 w1 = _mm512_mask_blend_ps(_mm512_cmp_ps_mask(d, _mm512_setzero_ps(), _CMP_LT_OQ), t, ga__negate_x16(t));
    if (use_slerp) {
        const __m512 d_minus_one = _mm512_sub_ps(abs_d, one);
        __m512 s0 = ga__series_x16(_mm512_set1_ps(c->u0), c->k0, d_minus_one);
        __m512 s1 = ga__series_x16(t, c->k1, d_minus_one);
        const __mmask16 wide =
            use_slerp & _mm512_cmp_ps_mask(abs_d, _mm512_set1_ps(GA__SLERP_SERIES_MIN_DOT), _CMP_LT_OQ);
        if (wide) { /* rare: more than ~91 degrees apart */
            float dots[16], weights0[16], weights1[16];
            _mm512_storeu_ps(dots, abs_d);
            _mm512_storeu_ps(weights0, s0);
            _mm512_storeu_ps(weights1, s1);
            for (unsigned lanes = wide; lanes; lanes &= lanes - 1) {
                const int j = __builtin_ctz(lanes);
                ga__slerp_weights_libm(dots[j], c->u0, c->u1, &weights0[j], &weights1[j]);
            }
            s0 = _mm512_loadu_ps(weights0);
            s1 = _mm512_loadu_ps(weights1);
        }
        w0 = _mm512_mask_blend_ps(use_slerp, w0, s0);
        w1 = _mm512_mask_blend_ps(
            use_slerp, w1, _mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(s1), _mm512_castps_si512(sign))));
    }
    __m512 m[4];
    for (int k = 0; k < 4; k++) m[k] = _mm512_add_ps(_mm512_mul_ps(w0, q0[k]), _mm512_mul_ps(w1, q1[k]));
    ga__normalize_x16(&m[0], &m[1], &m[2], &m[3]);
    for (int k = 0; k < 4; k++) q0[k] = _mm512_mask_blend_ps(change, q0[k], m[k]);
}

/* Quaternions base + at[j], j < lanes (1..16), as x, y, z, w lanes (0 beyond): the inverse of
 * ga__store_quats_x16's layout (register j holds lanes j, j + 4, j + 8, j + 12). */
GA__AVX512_INLINE void ga__gather_quats_x16(const float* base, const uint32_t* at, uint32_t lanes, __m512* out) {
    __m512 q[4];
    for (uint32_t j = 0; j < 4; j++) {
        __m128 blocks[4];
        if (lanes == 16) /* the common case, without a test per quaternion */
            for (uint32_t b = 0; b < 4; b++) blocks[b] = _mm_loadu_ps(base + at[j + 4 * b]);
        else
            for (uint32_t b = 0; b < 4; b++)
                blocks[b] = j + 4 * b < lanes ? _mm_loadu_ps(base + at[j + 4 * b]) : _mm_setzero_ps();
        __m512 v = _mm512_castps128_ps512(blocks[0]);
        v = _mm512_insertf32x4(v, blocks[1], 1);
        v = _mm512_insertf32x4(v, blocks[2], 2);
        q[j] = _mm512_insertf32x4(v, blocks[3], 3);
    }
    const __m512d xy01 = _mm512_castps_pd(_mm512_unpacklo_ps(q[0], q[1])),
                  xy23 = _mm512_castps_pd(_mm512_unpacklo_ps(q[2], q[3]));
    const __m512d zw01 = _mm512_castps_pd(_mm512_unpackhi_ps(q[0], q[1])),
                  zw23 = _mm512_castps_pd(_mm512_unpackhi_ps(q[2], q[3]));
    out[0] = _mm512_castpd_ps(_mm512_unpacklo_pd(xy01, xy23));
    out[1] = _mm512_castpd_ps(_mm512_unpackhi_pd(xy01, xy23));
    out[2] = _mm512_castpd_ps(_mm512_unpacklo_pd(zw01, zw23));
    out[3] = _mm512_castpd_ps(_mm512_unpackhi_pd(zw01, zw23));
}

GA__AVX512_FUNCTION void ga__mix_blend_lerp_avx512(float* value, const float* incoming, float t, uint32_t count) {
    const __m512 tt = _mm512_set1_ps(t), ss = _mm512_set1_ps(1.0f - t);
    for (uint32_t i = 0; i < count; i += 16) {
        const __mmask16 m = ga__first_lanes_x16(count - i);
        _mm512_mask_storeu_ps(value + i, m,
                              _mm512_add_ps(_mm512_mul_ps(_mm512_maskz_loadu_ps(m, value + i), ss),
                                            _mm512_mul_ps(_mm512_maskz_loadu_ps(m, incoming + i), tt)));
    }
}

GA__AVX512_FUNCTION void ga__mix_blend_slerp_avx512(float* value, const float* incoming, const uint32_t* at, float t,
                                                    uint32_t count) {
    ga__slerp_coefficients c;
    ga__slerp_coefficients_init(t, &c);
    for (uint32_t i = 0; i < count; i += 16) {
        const uint32_t lanes = count - i < 16 ? count - i : 16;
        __m512 q0[4], q1[4];
        ga__gather_quats_x16(value, at + i, lanes, q0);
        ga__gather_quats_x16(incoming, at + i, lanes, q1);
        ga__slerp_flat_x16(q0, q1, &c, ga__first_lanes_x16(lanes));
        ga__store_quats_x16(q0[0], q0[1], q0[2], q0[3], at + i, lanes, value);
    }
}

GA__AVX512_FUNCTION void ga__mix_add_lerp_avx512(float* value, const float* incoming, const float* reference,
                                                 float weight, uint32_t count) {
    const __m512 w = _mm512_set1_ps(weight);
    for (uint32_t i = 0; i < count; i += 16) {
        const __mmask16 m = ga__first_lanes_x16(count - i);
        const __m512 delta =
            _mm512_sub_ps(_mm512_maskz_loadu_ps(m, incoming + i), _mm512_maskz_loadu_ps(m, reference + i));
        _mm512_mask_storeu_ps(value + i, m,
                              _mm512_add_ps(_mm512_maskz_loadu_ps(m, value + i), _mm512_mul_ps(delta, w)));
    }
}

GA__AVX512_FUNCTION void ga__mix_add_slerp_avx512(float* value, const float* incoming, const float* reference,
                                                  const uint32_t* at, float weight, uint32_t count) {
    ga__slerp_coefficients c;
    ga__slerp_coefficients_init(weight, &c);
    for (uint32_t i = 0; i < count; i += 16) {
        const uint32_t lanes = count - i < 16 ? count - i : 16;
        __m512 in[4], ref[4], a[4], q[4], work[4];
        ga__gather_quats_x16(incoming, at + i, lanes, in);
        ga__gather_quats_x16(reference, at + i, lanes, ref);
        ga__quat_multiply_x16(ref, in, work);
        if (weight == 1.0f) {
            for (int k = 0; k < 4; k++) a[k] = work[k];
        } else {
            a[0] = a[1] = a[2] = _mm512_setzero_ps();
            a[3] = _mm512_set1_ps(1.0f);
            ga__slerp_flat_x16(a, work, &c, ga__first_lanes_x16(lanes));
        }
        ga__gather_quats_x16(value, at + i, lanes, q);
        ga__quat_multiply_x16(q, a, work);
        ga__store_quats_x16(work[0], work[1], work[2], work[3], at + i, lanes, value);
    }
}

#    ifdef GA__KERNELS_AVX2
/* ga__compact_lerp_scalar 16 at a time (the last 16 again for a partial tail; fewer than 16: AVX2). */
GA__AVX512_INLINE void ga__compact_lerp_x16(const float* mid, const float* step, const int16_t* key0,
                                            const int16_t* key1, int exact, __m512 u, float* out) {
    const __m512 m = _mm512_loadu_ps(mid), s = _mm512_loadu_ps(step);
    const __m512 l0 = _mm512_cvtepi32_ps(_mm512_cvtepi16_epi32(_mm256_loadu_si256((const __m256i*)key0)));
    if (exact) {
        _mm512_storeu_ps(out, _mm512_add_ps(m, _mm512_mul_ps(l0, s)));
        return;
    }
    const __m512 l1 = _mm512_cvtepi32_ps(_mm512_cvtepi16_epi32(_mm256_loadu_si256((const __m256i*)key1)));
    const __m512 lane = _mm512_add_ps(l0, _mm512_mul_ps(u, _mm512_sub_ps(l1, l0))); /* lerp in lane space */
    _mm512_storeu_ps(out, _mm512_add_ps(m, _mm512_mul_ps(lane, s)));
}

GA__AVX512_FUNCTION void ga__compact_lerp_avx512(const float* ranges, const int16_t* key0, const int16_t* key1,
                                                 uint32_t count, int exact, float u, float* out) {
    if (count < 16) {
        ga__compact_lerp_avx2(ranges, key0, key1, count, exact, u, out);
        return;
    }
    const float* mid = ranges;
    const float* step = ranges + count;
    const __m512 uu = _mm512_set1_ps(u);
    uint32_t i = 0;
    for (; i + 16 <= count; i += 16) ga__compact_lerp_x16(mid + i, step + i, key0 + i, key1 + i, exact, uu, out + i);
    if (i < count) { /* the last 16 again (out does not alias the keys) */
        i = count - 16;
        ga__compact_lerp_x16(mid + i, step + i, key0 + i, key1 + i, exact, uu, out + i);
    }
}

/* GA_CLIP_KEYS_COMPACT rotations: the AVX2 decode, then this file's slerp. */
static void ga__compact_slerp_batch_avx512(const int16_t* a, const int16_t* b, uint32_t count, float u, int exact,
                                           const uint32_t* targets, float* rotations) {
    ga__compact_slerp_chunks(ga__compact_rotations_avx2, ga__slerp_batch_avx512, a, b, count, u, exact, targets,
                             rotations);
}

const ga__kernels ga__kernels_avx512 = {GA__SIMD_AVX512,
                                        "avx512",
                                        ga__lerp_run_avx512,
                                        ga__slerp_batch_avx512,
                                        ga__world_avx512,
                                        ga__mix_lerp_avx2,
                                        ga__mix_slerp_avx2,
                                        ga__mix_additive_lerp_avx2,
                                        ga__mix_additive_slerp_avx2,
                                        ga__mix_apply_lerp_avx2,
                                        ga__mix_apply_slerp_avx2,
                                        NULL,
                                        ga__mix_blend_lerp_avx512,
                                        ga__mix_blend_slerp_avx512,
                                        ga__mix_add_lerp_avx512,
                                        ga__mix_add_slerp_avx512,
                                        ga__mix_accumulate_additive_lerp_scalar,
                                        ga__mix_accumulate_additive_slerp_scalar,
                                        ga__mix_combine_lerp_scalar,
                                        ga__mix_combine_slerp_scalar,
                                        ga__compact_slerp_batch_avx512,
                                        ga__compact_lerp_avx512};
#    else /* built with GA_NO_AVX2: the scalar blend */
static void ga__compact_slerp_batch_avx512_scalar_decode(const int16_t* a, const int16_t* b, uint32_t count, float u,
                                                         int exact, const uint32_t* targets, float* rotations) {
    ga__compact_slerp_chunks(ga__compact_rotations_scalar, ga__slerp_batch_avx512, a, b, count, u, exact, targets,
                             rotations);
}

const ga__kernels ga__kernels_avx512 = {GA__SIMD_AVX512,
                                        "avx512",
                                        ga__lerp_run_avx512,
                                        ga__slerp_batch_avx512,
                                        ga__world_avx512,
                                        ga__mix_lerp_scalar,
                                        ga__mix_slerp_scalar,
                                        ga__mix_additive_lerp_scalar,
                                        ga__mix_additive_slerp_scalar,
                                        ga__mix_apply_lerp_scalar,
                                        ga__mix_apply_slerp_scalar,
                                        NULL,
                                        ga__mix_blend_lerp_avx512,
                                        ga__mix_blend_slerp_avx512,
                                        ga__mix_add_lerp_avx512,
                                        ga__mix_add_slerp_avx512,
                                        ga__mix_accumulate_additive_lerp_scalar,
                                        ga__mix_accumulate_additive_slerp_scalar,
                                        ga__mix_combine_lerp_scalar,
                                        ga__mix_combine_slerp_scalar,
                                        ga__compact_slerp_batch_avx512_scalar_decode,
                                        ga__compact_lerp_scalar};
#    endif
#    undef GA__AVX512_INLINE
#    undef GA__AVX512_FUNCTION
#endif /* GA__KERNELS_AVX512 */
