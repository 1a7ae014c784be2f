/* ga_sample: the pose values no track writes from the rest pose, then every track evaluated at one time
 * exactly per glTF Appendix C. Allocation-free. All decisions that depend on the data (component
 * types, paths, key spacing) were made when the clip was built; the key search runs once per time
 * group, not per track, and the common kinds run as batches: LINEAR translations/scales of
 * consecutive slots as one lerp over contiguous floats, LINEAR rotations 4 at a time. */
#include "runtime/anim_math.h"
#include "runtime/runtime.h"

/* Where a time falls in a group's keys: copy key k as-is, or interpolate k -> k+1 at u. */
typedef struct ga__key_span {
    uint32_t k;
    int exact;        /* before the first key, after the last, exactly on a key, or a single key */
    float u;          /* (time - t_k) / t_d in (0, 1) when not exact */
    float segment;    /* t_d = t_k+1 - t_k */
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
    const float* key1 = key0 + track->stride;                       /* a_k+1, v_k+1, b_k+1 */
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

/* ---- batches ---- */

/* LERP3 run: out[i] = v0[i] + u * (v1[i] - v0[i]) over `count` contiguous floats. */
static void ga__lerp_run(const float* restrict v0, const float* restrict v1, uint32_t count, float u,
                         float* restrict out) {
    uint32_t i = 0;
#ifdef GA__SSE2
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
#endif
    for (; i < count; i++) out[i] = v0[i] + u * (v1[i] - v0[i]);
}

#ifdef GA__SSE2
/* 4-lane normalization, the operations of ga__quat_normalize4. */
GA__ALWAYS_INLINE void ga__normalize_x4(__m128* x, __m128* y, __m128* z, __m128* w) {
    const __m128 one = _mm_set1_ps(1.0f);
    const __m128 length_squared =
        _mm_add_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(*x, *x), _mm_mul_ps(*y, *y)), _mm_mul_ps(*z, *z)), _mm_mul_ps(*w, *w));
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
GA__ALWAYS_INLINE void ga__store_quats_x4(__m128 x, __m128 y, __m128 z, __m128 w, const uint32_t* targets, uint32_t lanes,
                                      float* rotations) {
    _MM_TRANSPOSE4_PS(x, y, z, w);
    _mm_storeu_ps(rotations + targets[0], x);
    if (lanes > 1) _mm_storeu_ps(rotations + targets[1], y);
    if (lanes > 2) _mm_storeu_ps(rotations + targets[2], z);
    if (lanes > 3) _mm_storeu_ps(rotations + targets[3], w);
}

/* Slerp (exact = 0) or normalized copy of key a (exact = 1) of 4 rotations: component c of lane j at
 * a[c * stride + j], b[c * stride + j]. The operations of ga__quat_slerp_lane. */
GA__ALWAYS_INLINE void ga__slerp_x4(const float* a, const float* b, size_t stride, const ga__slerp_coefficients* c,
                                    const ga__slerp_coefficients_x4* v, int exact, const uint32_t* targets, uint32_t lanes,
                                    float* rotations) {
    const __m128 ax = _mm_loadu_ps(a), ay = _mm_loadu_ps(a + stride), az = _mm_loadu_ps(a + 2 * stride),
                 aw = _mm_loadu_ps(a + 3 * stride);
    __m128 x = ax, y = ay, z = az, w = aw;
    if (!exact) {
        const __m128 bx = _mm_loadu_ps(b), by = _mm_loadu_ps(b + stride), bz = _mm_loadu_ps(b + 2 * stride),
                     bw = _mm_loadu_ps(b + 3 * stride);
        const __m128 d =
            _mm_add_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(ax, bx), _mm_mul_ps(ay, by)), _mm_mul_ps(az, bz)), _mm_mul_ps(aw, bw));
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
#endif

/* SLERP batch: `count` rotations, component-major keys a (key k) and b (key k+1). */
static void ga__slerp_batch(const float* a, const float* b, uint32_t count, const ga__key_span* span,
                            const uint32_t* targets, float* rotations) {
    ga__slerp_coefficients c;
    ga__slerp_coefficients_init(span->u, &c);
    const int exact = span->exact;
    uint32_t i = 0;
#ifdef GA__SSE2
    ga__slerp_coefficients_x4 v;
    ga__slerp_coefficients_x4_init(&c, &v);
    for (; i + 4 <= count; i += 4) ga__slerp_x4(a + i, b + i, count, &c, &v, exact, targets + i, 4, rotations);
    if (i < count) { /* the last 1-3 rotations through a padded copy (identity lanes) */
        float pa[16], pb[16];
        for (uint32_t comp = 0; comp < 4; comp++)
            for (uint32_t j = 0; j < 4; j++) {
                const int used = i + j < count;
                pa[4 * comp + j] = used ? a[comp * count + i + j] : (comp == 3 ? 1.0f : 0.0f);
                pb[4 * comp + j] = used && !exact ? b[comp * count + i + j] : (comp == 3 ? 1.0f : 0.0f);
            }
        ga__slerp_x4(pa, pb, 4, &c, &v, exact, targets + i, count - i, rotations);
    }
#else
    for (; i < count; i++) {
        float* out = rotations + targets[i];
        if (exact)
            ga__quat_normalize4(a[i], a[count + i], a[2 * count + i], a[3 * count + i], out);
        else
            ga__quat_slerp_lane(a[i], a[count + i], a[2 * count + i], a[3 * count + i], b[i], b[count + i],
                                b[2 * count + i], b[3 * count + i], &c, out);
    }
#endif
}

#ifdef GA__AVX512
/* AVX-512 versions of the two batch kernels, 16 lanes, chosen at run time. Same operations in the
 * same order as the scalar and SSE2 code (identical bits); the last partial vector uses masked loads
 * and stores instead of a scalar tail. */
#define GA__AVX512_INLINE static inline __attribute__((always_inline, target("avx512f,avx512vl")))

static __attribute__((target("avx512f,avx512vl"))) void ga__lerp_run_avx512(const float* restrict v0, const float* restrict v1,
                                                                          uint32_t count, float u, float* restrict out) {
    const __m512 uu = _mm512_set1_ps(u);
    uint32_t i = 0;
    for (; i + 16 <= count; i += 16) {
        const __m512 a = _mm512_loadu_ps(v0 + i);
        _mm512_storeu_ps(out + i, _mm512_add_ps(a, _mm512_mul_ps(uu, _mm512_sub_ps(_mm512_loadu_ps(v1 + i), a))));
    }
    if (i < count) {
        const __mmask16 m = (__mmask16)((1u << (count - i)) - 1u);
        const __m512 a = _mm512_maskz_loadu_ps(m, v0 + i);
        _mm512_mask_storeu_ps(out + i, m, _mm512_add_ps(a, _mm512_mul_ps(uu, _mm512_sub_ps(_mm512_maskz_loadu_ps(m, v1 + i), a))));
    }
}

GA__AVX512_INLINE __m512 ga__series_x16(__m512 u, const float* k, __m512 d_minus_one) {
    const __m512 one = _mm512_set1_ps(1.0f);
    __m512 r = one;
    for (int i = 5; i >= 0; i--) r = _mm512_add_ps(one, _mm512_mul_ps(_mm512_mul_ps(d_minus_one, _mm512_set1_ps(k[i])), r));
    return _mm512_mul_ps(u, r);
}

/* 16-lane ga__normalize_x4. */
GA__AVX512_INLINE void ga__normalize_x16(__m512* x, __m512* y, __m512* z, __m512* w) {
    const __m512 one = _mm512_set1_ps(1.0f);
    const __m512 length_squared = _mm512_add_ps(
        _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(*x, *x), _mm512_mul_ps(*y, *y)), _mm512_mul_ps(*z, *z)), _mm512_mul_ps(*w, *w));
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
GA__AVX512_INLINE void ga__store_quats_x16(__m512 x, __m512 y, __m512 z, __m512 w, const uint32_t* targets, uint32_t lanes,
                                           float* rotations) {
    const __m512 xy_low = _mm512_unpacklo_ps(x, y), xy_high = _mm512_unpackhi_ps(x, y);
    const __m512 zw_low = _mm512_unpacklo_ps(z, w), zw_high = _mm512_unpackhi_ps(z, w);
    __m512 q[4]; /* q[i] holds the quaternions of lanes i, i + 4, i + 8, i + 12 in its 128-bit blocks */
    q[0] = _mm512_castpd_ps(_mm512_unpacklo_pd(_mm512_castps_pd(xy_low), _mm512_castps_pd(zw_low)));
    q[1] = _mm512_castpd_ps(_mm512_unpackhi_pd(_mm512_castps_pd(xy_low), _mm512_castps_pd(zw_low)));
    q[2] = _mm512_castpd_ps(_mm512_unpacklo_pd(_mm512_castps_pd(xy_high), _mm512_castps_pd(zw_high)));
    q[3] = _mm512_castpd_ps(_mm512_unpackhi_pd(_mm512_castps_pd(xy_high), _mm512_castps_pd(zw_high)));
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

static __attribute__((target("avx512f,avx512vl"))) void ga__slerp_batch_avx512(const float* a, const float* b, uint32_t count,
                                                                             const ga__key_span* span, const uint32_t* targets,
                                                                             float* rotations) {
    ga__slerp_coefficients c;
    ga__slerp_coefficients_init(span->u, &c);
    const __m512 zero = _mm512_setzero_ps(), one = _mm512_set1_ps(1.0f), u0 = _mm512_set1_ps(c.u0), u1 = _mm512_set1_ps(c.u1);
    for (uint32_t i = 0; i < count; i += 16) {
        const uint32_t lanes = count - i < 16 ? count - i : 16;
        const __mmask16 used = (__mmask16)(lanes == 16 ? 0xFFFFu : (1u << lanes) - 1u);
        /* unused lanes hold the identity, so they never take the libm path */
        const __m512 ax = _mm512_mask_loadu_ps(zero, used, a + i), ay = _mm512_mask_loadu_ps(zero, used, a + count + i),
                     az = _mm512_mask_loadu_ps(zero, used, a + 2 * (size_t)count + i),
                     aw = _mm512_mask_loadu_ps(one, used, a + 3 * (size_t)count + i);
        __m512 x = ax, y = ay, z = az, w = aw;
        if (!span->exact) {
            const __m512 bx = _mm512_mask_loadu_ps(zero, used, b + i), by = _mm512_mask_loadu_ps(zero, used, b + count + i),
                         bz = _mm512_mask_loadu_ps(zero, used, b + 2 * (size_t)count + i),
                         bw = _mm512_mask_loadu_ps(one, used, b + 3 * (size_t)count + i);
            const __m512 d = _mm512_add_ps(
                _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(ax, bx), _mm512_mul_ps(ay, by)), _mm512_mul_ps(az, bz)),
                _mm512_mul_ps(aw, bw));
            const __m512 sign = _mm512_castsi512_ps(
                _mm512_and_si512(_mm512_castps_si512(d), _mm512_set1_epi32((int32_t)0x80000000u)));
            const __m512 abs_d = _mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(d), _mm512_castps_si512(sign)));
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
#undef GA__AVX512_INLINE
#endif

void ga__sample_ex_using(const ga_clip* clip, float time, uint32_t* cursor, uint32_t flags, ga_pose* pose, int simd) {
#ifndef GA__AVX512
    (void)simd;
#endif
    const ga_rig* rig = clip->rig;
    float* targets[GA_BANK_COUNT];
    ga__pose_banks(pose, targets);
    for (uint32_t r = 0; !(flags & GA_SAMPLE_TARGETS_ONLY) && r < clip->rest_span_count; r++) { /* what no track writes */
        const ga__rest_span* span = &clip->rest_spans[r];
        if (targets[span->bank]) memcpy(targets[span->bank] + span->offset, rig->rest_banks[span->bank] + span->offset,
                                        span->count * sizeof(float));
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
            for (size_t offset = 0; offset < (size_t)group->key_floats * sizeof(float); offset += 64) __builtin_prefetch(ahead + offset);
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
                    memcpy(targets[batch->bank] + batch->target, key0 + batch->offset, batch->count * sizeof(float));
#ifdef GA__AVX512
                else if (simd == GA__SIMD_AVX512)
                    ga__lerp_run_avx512(key0 + batch->offset, key1 + batch->offset, batch->count, span.u,
                                        targets[batch->bank] + batch->target);
#endif
                else
                    ga__lerp_run(key0 + batch->offset, key1 + batch->offset, batch->count, span.u,
                                 targets[batch->bank] + batch->target);
                break;
            case GA__BATCH_SLERP:
#ifdef GA__AVX512
                if (simd == GA__SIMD_AVX512) {
                    ga__slerp_batch_avx512(key0 + batch->offset, key1 + batch->offset, batch->count, &span,
                                           clip->slerp_targets + batch->target, pose->rotations);
                    break;
                }
#endif
                ga__slerp_batch(key0 + batch->offset, key1 + batch->offset, batch->count, &span,
                                clip->slerp_targets + batch->target, pose->rotations);
                break;
            case GA__BATCH_TRACKS: {
                const ga__track* track = clip->tracks + batch->offset;
                const ga__track* last = track + batch->count;
                for (; track < last; track++) ga__eval_track(track, &span, targets[track->bank] + track->target);
                break;
            }
            }
        }
    }
}

void ga__sample_using(const ga_clip* clip, float time, uint32_t* cursor, ga_pose* pose, int simd) {
    ga__sample_ex_using(clip, time, cursor, 0, pose, simd);
}

void ga_sample_ex(const ga_clip* clip, float time, uint32_t* cursor, uint32_t flags, ga_pose* pose) {
    if (!clip || !pose) return;
    ga__sample_ex_using(clip, time, cursor, flags, pose, (int)ga__simd_best());
}

void ga_sample(const ga_clip* clip, float time, uint32_t* cursor, ga_pose* pose) {
    if (!clip || !pose) return;
    ga__sample_ex_using(clip, time, cursor, 0, pose, (int)ga__simd_best());
}
