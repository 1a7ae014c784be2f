/* SSE2 kernels (the x86-64 baseline): 4 lanes. The operations of kernels_scalar.c in the same order. */
#include "runtime/kernels/kernels.h"

#ifdef GA__KERNELS_SSE2
#    include "runtime/anim_math.h"
#    include "runtime/kernels/columns_x4.h"

#    include <emmintrin.h>

/* LERP3 run: out[i] = v0[i] + u * (v1[i] - v0[i]) over `count` contiguous floats. */
static void ga__lerp_run_sse2(const float* restrict v0, const float* restrict v1, uint32_t count, float u,
                              float* restrict out) {
    uint32_t i = 0;
    const __m128 uu = _mm_set1_ps(u);
    for (; i + 8 <= count; i += 8) {
        const __m128 a = _mm_loadu_ps(v0 + i), b = _mm_loadu_ps(v0 + i + 4);
        _mm_storeu_ps(out + i, _mm_add_ps(a, _mm_mul_ps(uu, _mm_sub_ps(_mm_loadu_ps(v1 + i), a))));
        _mm_storeu_ps(out + i + 4, _mm_add_ps(b, _mm_mul_ps(uu, _mm_sub_ps(_mm_loadu_ps(v1 + i + 4), b))));
    }
    for (; i + 4 <= count; i += 4) {
        const __m128 a = _mm_loadu_ps(v0 + i);
        _mm_storeu_ps(out + i, _mm_add_ps(a, _mm_mul_ps(uu, _mm_sub_ps(_mm_loadu_ps(v1 + i), a))));
    }
    if (i < count && count >= 4) { /* the last 4 floats again (out does not alias the keys) */
        i = count - 4;
        const __m128 a = _mm_loadu_ps(v0 + i);
        _mm_storeu_ps(out + i, _mm_add_ps(a, _mm_mul_ps(uu, _mm_sub_ps(_mm_loadu_ps(v1 + i), a))));
        return;
    }
    for (; i < count; i++) out[i] = v0[i] + u * (v1[i] - v0[i]);
}

/* 4-lane normalization, the operations of ga__quat_normalize4. */
GA__ALWAYS_INLINE void ga__normalize_x4(__m128* x, __m128* y, __m128* z, __m128* w) {
    const __m128 one = _mm_set1_ps(1.0f);
    const __m128 length_squared = _mm_add_ps(
        _mm_add_ps(_mm_add_ps(_mm_mul_ps(*x, *x), _mm_mul_ps(*y, *y)), _mm_mul_ps(*z, *z)), _mm_mul_ps(*w, *w));
    const __m128 valid = _mm_and_ps(_mm_cmpgt_ps(length_squared, _mm_setzero_ps()),
                                    _mm_cmple_ps(length_squared, _mm_set1_ps(3.40282347e38f)));
    const __m128 is_unit = _mm_cmpeq_ps(length_squared, one);
    __m128 inverse = _mm_div_ps(one, _mm_sqrt_ps(length_squared));
    inverse = _mm_or_ps(_mm_and_ps(is_unit, one), _mm_andnot_ps(is_unit, inverse));
    *x = _mm_and_ps(valid, _mm_mul_ps(*x, inverse));
    *y = _mm_and_ps(valid, _mm_mul_ps(*y, inverse));
    *z = _mm_and_ps(valid, _mm_mul_ps(*z, inverse));
    *w = _mm_or_ps(_mm_and_ps(valid, _mm_mul_ps(*w, inverse)), _mm_andnot_ps(valid, one));
}

/* ga__slerp_coefficients broadcast to 4 lanes, once per batch. */
typedef struct ga__slerp_coefficients_x4 {
    __m128 u0, u1, k0[6], k1[6];
} ga__slerp_coefficients_x4;

static void ga__slerp_coefficients_x4_init(const ga__slerp_coefficients* c, ga__slerp_coefficients_x4* v) {
    v->u0 = _mm_set1_ps(c->u0);
    v->u1 = _mm_set1_ps(c->u1);
    for (int i = 0; i < 6; i++) {
        v->k0[i] = _mm_set1_ps(c->k0[i]);
        v->k1[i] = _mm_set1_ps(c->k1[i]);
    }
}

/* Horner steps of ga__sin_ratio_series on 4 lanes. */
GA__ALWAYS_INLINE __m128 ga__series_x4(__m128 u, const __m128* k, __m128 d_minus_one) {
    const __m128 one = _mm_set1_ps(1.0f);
    __m128 r = one;
    for (int i = 5; i >= 0; i--) r = _mm_add_ps(one, _mm_mul_ps(_mm_mul_ps(d_minus_one, k[i]), r));
    return _mm_mul_ps(u, r);
}

/* Stores 4 quaternions given as x, y, z, w lanes to rotations + targets[j] for j < lanes. */
GA__ALWAYS_INLINE void ga__store_quats_x4(__m128 x, __m128 y, __m128 z, __m128 w, const uint32_t* targets,
                                          uint32_t lanes, float* rotations) {
    _MM_TRANSPOSE4_PS(x, y, z, w);
    _mm_storeu_ps(rotations + targets[0], x);
    if (lanes > 1) _mm_storeu_ps(rotations + targets[1], y);
    if (lanes > 2) _mm_storeu_ps(rotations + targets[2], z);
    if (lanes > 3) _mm_storeu_ps(rotations + targets[3], w);
}

/* Slerp (exact = 0) or normalized copy of key a (exact = 1) of 4 rotations: component c of lane j at
 * a[c * stride + j], b[c * stride + j]. The operations of ga__quat_slerp_lane. */
GA__ALWAYS_INLINE void ga__slerp_x4(const float* a, const float* b, size_t stride, const ga__slerp_coefficients* c,
                                    const ga__slerp_coefficients_x4* v, int exact, const uint32_t* targets,
                                    uint32_t lanes, float* rotations) {
    const __m128 ax = _mm_loadu_ps(a), ay = _mm_loadu_ps(a + stride), az = _mm_loadu_ps(a + 2 * stride),
                 aw = _mm_loadu_ps(a + 3 * stride);
    __m128 x = ax, y = ay, z = az, w = aw;
    if (!exact) {
        const __m128 bx = _mm_loadu_ps(b), by = _mm_loadu_ps(b + stride), bz = _mm_loadu_ps(b + 2 * stride),
                     bw = _mm_loadu_ps(b + 3 * stride);
        const __m128 d = _mm_add_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(ax, bx), _mm_mul_ps(ay, by)), _mm_mul_ps(az, bz)),
                                    _mm_mul_ps(aw, bw));
        const __m128 sign = _mm_and_ps(d, _mm_set1_ps(-0.0f));
        const __m128 abs_d = _mm_xor_ps(d, sign);
        const __m128 d_minus_one = _mm_sub_ps(abs_d, _mm_set1_ps(1.0f));
        __m128 w0 = ga__series_x4(v->u0, v->k0, d_minus_one);
        __m128 w1 = ga__series_x4(v->u1, v->k1, d_minus_one);
        const int wide = _mm_movemask_ps(_mm_cmplt_ps(abs_d, _mm_set1_ps(GA__SLERP_SERIES_MIN_DOT)));
        if (wide) { /* rare: keys more than ~91 degrees apart */
            float dots[4], weights0[4], weights1[4];
            _mm_storeu_ps(dots, abs_d);
            _mm_storeu_ps(weights0, w0);
            _mm_storeu_ps(weights1, w1);
            for (int j = 0; j < 4; j++)
                if (wide & (1 << j)) ga__slerp_weights_libm(dots[j], c->u0, c->u1, &weights0[j], &weights1[j]);
            w0 = _mm_loadu_ps(weights0);
            w1 = _mm_loadu_ps(weights1);
        }
        w1 = _mm_xor_ps(w1, sign);
        x = _mm_add_ps(_mm_mul_ps(w0, ax), _mm_mul_ps(w1, bx));
        y = _mm_add_ps(_mm_mul_ps(w0, ay), _mm_mul_ps(w1, by));
        z = _mm_add_ps(_mm_mul_ps(w0, az), _mm_mul_ps(w1, bz));
        w = _mm_add_ps(_mm_mul_ps(w0, aw), _mm_mul_ps(w1, bw));
    }
    ga__normalize_x4(&x, &y, &z, &w);
    ga__store_quats_x4(x, y, z, w, targets, lanes, rotations);
}

/* SLERP batch: `count` rotations, component-major keys a (key k) and b (key k+1). */
static void ga__slerp_batch_sse2(const float* a, const float* b, uint32_t count, float u, int exact,
                                 const uint32_t* targets, float* rotations) {
    ga__slerp_coefficients c;
    ga__slerp_coefficients_init(u, &c);
    uint32_t i = 0;
    ga__slerp_coefficients_x4 v;
    ga__slerp_coefficients_x4_init(&c, &v);
    for (; i + 4 <= count; i += 4) ga__slerp_x4(a + i, b + i, count, &c, &v, exact, targets + i, 4, rotations);
    if (i < count && count >= 4) { /* the last 4 again: lanes are independent, rewriting a rotation gives its bits */
        i = count - 4;
        ga__slerp_x4(a + i, b + i, count, &c, &v, exact, targets + i, 4, rotations);
    } else if (i < count) { /* fewer than 4 in all: a padded copy (identity lanes) */
        float pa[16], pb[16];
        for (uint32_t comp = 0; comp < 4; comp++)
            for (uint32_t j = 0; j < 4; j++) {
                const int used = i + j < count;
                pa[4 * comp + j] = used ? a[comp * count + i + j] : (comp == 3 ? 1.0f : 0.0f);
                pb[4 * comp + j] = used && !exact ? b[comp * count + i + j] : (comp == 3 ? 1.0f : 0.0f);
            }
        ga__slerp_x4(pa, pb, 4, &c, &v, exact, targets + i, count - i, rotations);
    }
}

/* ---- world pass: local matrices 4 slots at a time (SIMD across slots), then each slot times its
 * parent (columns_x4.h). */

/* Lanes j = 0..3 of v[3 * j + c] for c = 0, 1, 2 (12 contiguous floats, 4 xyz triples). */
GA__ALWAYS_INLINE void ga__load_xyz_x4(const float* v, __m128* x, __m128* y, __m128* z) {
    const __m128 a = _mm_loadu_ps(v), b = _mm_loadu_ps(v + 4), c = _mm_loadu_ps(v + 8);
    /* a = x0 y0 z0 x1, b = y1 z1 x2 y2, c = z2 x3 y3 z3 */
    const __m128 bc_x = _mm_shuffle_ps(b, c, _MM_SHUFFLE(1, 1, 2, 2)); /* x2 x2 x3 x3 */
    *x = _mm_shuffle_ps(a, bc_x, _MM_SHUFFLE(2, 0, 3, 0));             /* x0 x1 x2 x3 */
    const __m128 ab_y = _mm_shuffle_ps(a, b, _MM_SHUFFLE(0, 0, 1, 1)); /* y0 y0 y1 y1 */
    const __m128 bc_y = _mm_shuffle_ps(b, c, _MM_SHUFFLE(2, 2, 3, 3)); /* y2 y2 y3 y3 */
    *y = _mm_shuffle_ps(ab_y, bc_y, _MM_SHUFFLE(2, 0, 2, 0));          /* y0 y1 y2 y3 */
    const __m128 ab_z = _mm_shuffle_ps(a, b, _MM_SHUFFLE(1, 1, 2, 2)); /* z0 z0 z1 z1 */
    *z = _mm_shuffle_ps(ab_z, c, _MM_SHUFFLE(3, 0, 2, 0));             /* z0 z1 z2 z3 */
}

/* The ga__trs_to_affine12 entries of 4 consecutive slots, 4 lanes each: out[4 * e + j] = entry e of slot j. */
static inline void ga__local_x4(const float* t, const float* q, const float* s, float* out) {
    __m128 x = _mm_loadu_ps(q), y = _mm_loadu_ps(q + 4), z = _mm_loadu_ps(q + 8), w = _mm_loadu_ps(q + 12);
    _MM_TRANSPOSE4_PS(x, y, z, w);
    const __m128 one = _mm_set1_ps(1.0f);
    const __m128 length_squared =
        _mm_add_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(x, x), _mm_mul_ps(y, y)), _mm_mul_ps(z, z)), _mm_mul_ps(w, w));
    const __m128 k =
        _mm_and_ps(_mm_cmpgt_ps(length_squared, _mm_setzero_ps()), _mm_div_ps(_mm_set1_ps(2.0f), length_squared));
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
        ga__trs_to_affine12(translations + 3 * (size_t)slot, rotations + 4 * (size_t)slot, scales + 3 * (size_t)slot,
                            local);
        ga__world_slot(&previous, local, 1, slot, parents[slot], out);
    }
}

/* ---- GA_CLIP_KEYS_COMPACT keys: ga__compact_rotations_scalar and ga__compact_lerp_scalar 4 at a time ---- */

/* 4 int16 lanes sign-extended to int32 (SSE2 has no cvtepi16: unpack, then arithmetic shift). */
static inline __m128i ga__lanes_to_int32_x4(const int16_t* lanes) {
    const __m128i v = _mm_loadl_epi64((const __m128i*)lanes);
    return _mm_srai_epi32(_mm_unpacklo_epi16(v, v), 16);
}

/* b where mask is all ones, else a. */
static inline __m128 ga__select_x4(__m128 a, __m128 b, __m128 mask) {
    return _mm_or_ps(_mm_and_ps(mask, b), _mm_andnot_ps(mask, a));
}

/* 4 smallest-three rotations to x y z w lanes (ga__compact_rotations_scalar): the same operations in
 * the same order; the flag bits become full-lane masks for the placement. */
static inline void ga__compact_decode_x4(const int16_t* la, const int16_t* lb, const int16_t* lc, __m128* x, __m128* y,
                                         __m128* z, __m128* w) {
    const __m128i clear = _mm_set1_epi32(~1);
    const __m128i wa = ga__lanes_to_int32_x4(la), wb = ga__lanes_to_int32_x4(lb), wc = ga__lanes_to_int32_x4(lc);
    const __m128 scale = _mm_set1_ps(GA__COMPACT_ROTATION_SCALE);
    const __m128 a = _mm_mul_ps(_mm_cvtepi32_ps(_mm_and_si128(wa, clear)), scale);
    const __m128 b = _mm_mul_ps(_mm_cvtepi32_ps(_mm_and_si128(wb, clear)), scale);
    const __m128 c = _mm_mul_ps(_mm_cvtepi32_ps(_mm_and_si128(wc, clear)), scale);
    const __m128 rest =
        _mm_sub_ps(_mm_set1_ps(1.0f), _mm_add_ps(_mm_add_ps(_mm_mul_ps(a, a), _mm_mul_ps(b, b)), _mm_mul_ps(c, c)));
    const __m128 root = _mm_sqrt_ps(_mm_max_ps(rest, _mm_setzero_ps()));
    const __m128 d = _mm_xor_ps(root, _mm_castsi128_ps(_mm_slli_epi32(wc, 31)));      /* lane c's bit: sign */
    const __m128 bit0 = _mm_castsi128_ps(_mm_srai_epi32(_mm_slli_epi32(wa, 31), 31)); /* index bit 0 */
    const __m128 bit1 = _mm_castsi128_ps(_mm_srai_epi32(_mm_slli_epi32(wb, 31), 31)); /* index bit 1 */
    *x = ga__select_x4(d, a, _mm_or_ps(bit0, bit1));                                  /* index 0: d */
    *y = ga__select_x4(ga__select_x4(a, d, bit0), b, bit1);                           /* 0: a, 1: d, 2 and 3: b */
    *z = ga__select_x4(b, ga__select_x4(d, c, bit0), bit1);                           /* 0 and 1: b, 2: d, 3: c */
    *w = ga__select_x4(c, d, _mm_and_ps(bit0, bit1));                                 /* index 3: d */
}

/* ga__compact_rotations_scalar 4 at a time (the last 4 again for a partial tail; fewer than 4: the
 * scalar decode). */
static void ga__compact_rotations_sse2(const int16_t* lanes, uint32_t count, uint32_t first, uint32_t n, float* out) {
    if (n < 4) {
        ga__compact_rotations_scalar(lanes, count, first, n, out);
        return;
    }
    const int16_t* la = lanes + first;
    const int16_t* lb = lanes + count + first;
    const int16_t* lc = lanes + 2 * (size_t)count + first;
    for (uint32_t i = 0;; i += 4) {
        if (i + 4 > n) i = n - 4; /* each output depends on its own lanes only: rewriting gives its bits */
        __m128 x, y, z, w;
        ga__compact_decode_x4(la + i, lb + i, lc + i, &x, &y, &z, &w);
        _mm_storeu_ps(out + i, x);
        _mm_storeu_ps(out + n + i, y);
        _mm_storeu_ps(out + 2 * (size_t)n + i, z);
        _mm_storeu_ps(out + 3 * (size_t)n + i, w);
        if (i + 4 >= n) break;
    }
}

static void ga__compact_slerp_batch_sse2(const int16_t* a, const int16_t* b, uint32_t count, float u, int exact,
                                         const uint32_t* targets, float* rotations) {
    ga__compact_slerp_chunks(ga__compact_rotations_sse2, ga__slerp_batch_sse2, a, b, count, u, exact, targets,
                             rotations);
}

/* mid + lane * step for 4 floats, then the lerp (ga__compact_lerp_scalar's operations). */
static inline void ga__compact_lerp_x4(const float* mid, const float* step, const int16_t* key0, const int16_t* key1,
                                       int exact, __m128 u, float* out) {
    const __m128 m = _mm_loadu_ps(mid), s = _mm_loadu_ps(step);
    const __m128 l0 = _mm_cvtepi32_ps(ga__lanes_to_int32_x4(key0));
    if (exact) {
        _mm_storeu_ps(out, _mm_add_ps(m, _mm_mul_ps(l0, s)));
        return;
    }
    const __m128 l1 = _mm_cvtepi32_ps(ga__lanes_to_int32_x4(key1));
    const __m128 lane = _mm_add_ps(l0, _mm_mul_ps(u, _mm_sub_ps(l1, l0)));
    _mm_storeu_ps(out, _mm_add_ps(m, _mm_mul_ps(lane, s)));
}

static void ga__compact_lerp_sse2(const float* ranges, const int16_t* key0, const int16_t* key1, uint32_t count,
                                  int exact, float u, float* out) {
    if (count < 4) {
        ga__compact_lerp_scalar(ranges, key0, key1, count, exact, u, out);
        return;
    }
    const float* mid = ranges;
    const float* step = ranges + count;
    const __m128 uu = _mm_set1_ps(u);
    uint32_t i = 0;
    for (; i + 4 <= count; i += 4) ga__compact_lerp_x4(mid + i, step + i, key0 + i, key1 + i, exact, uu, out + i);
    if (i < count) { /* the last 4 again (out does not alias the keys) */
        i = count - 4;
        ga__compact_lerp_x4(mid + i, step + i, key0 + i, key1 + i, exact, uu, out + i);
    }
}

/* The mixer's blending runs the scalar reference here (kernels.h, GA__MIX_DECLARE). */
const ga__kernels ga__kernels_sse2 = {GA__SIMD_SSE2,
                                      "sse2",
                                      ga__lerp_run_sse2,
                                      ga__slerp_batch_sse2,
                                      ga__world_sse2,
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
                                      ga__compact_slerp_batch_sse2,
                                      ga__compact_lerp_sse2};
#endif /* GA__KERNELS_SSE2 */
