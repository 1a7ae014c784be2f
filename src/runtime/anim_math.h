/* Small math kernels of the runtime: quaternions, interpolation, column-major matrices.
 * Everything is static inline so the sampler and world loops get them inlined. */
#ifndef GA_ANIM_MATH_H
#define GA_ANIM_MATH_H

#include <math.h>
#include <stdint.h>
#include <string.h>

static inline float ga__quat_dot(const float* a, const float* b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
}

/* Inner kernels that must be inlined into their loop. */
#if defined(__GNUC__) || defined(__clang__)
#    define GA__ALWAYS_INLINE static inline __attribute__((always_inline))
#else
#    define GA__ALWAYS_INLINE static inline
#endif

/* Slerp weights come from the series sin(u*a)/sin(a) = u * sum_i c_i(u) (d - 1)^i with d = cos(a),
 * c_i = c_{i-1} (u^2 - i^2) / (i (2i + 1)), evaluated in Horner form:
 * r = 1 + (d - 1) * k_i * r for i = 6 .. 1 with k_i = (u^2 - i^2) / (i (2i + 1)). The k_i depend on u
 * only, so a sampler computes them once for all the tracks of a time group. It needs no acos/sin and
 * is exact at u = 0 and u = 1. Six terms keep the error below 3e-7 for d >= 0.7 (angles between the
 * quaternions up to ~45.6 degrees, i.e. rotations up to ~91 degrees apart); wider intervals take the
 * libm path. */
#define GA__SLERP_SERIES_MIN_DOT 0.7f

typedef struct ga__slerp_coefficients {
    float u0, u1;       /* 1 - u and u: the weights of the first and the second key */
    float k0[6], k1[6]; /* k_i of u0 and of u1, i = 1 .. 6 at index i - 1 */
} ga__slerp_coefficients;

static inline void ga__slerp_coefficients_init(float u, ga__slerp_coefficients* c) {
    static const float inverse_denominator[6] = {1.0f / 3.0f,  1.0f / 10.0f, 1.0f / 21.0f,
                                                 1.0f / 36.0f, 1.0f / 55.0f, 1.0f / 78.0f};
    c->u0 = 1.0f - u;
    c->u1 = u;
    const float u0_squared = c->u0 * c->u0, u1_squared = u * u;
    for (int i = 0; i < 6; i++) {
        const float i_squared = (float)((i + 1) * (i + 1));
        c->k0[i] = (u0_squared - i_squared) * inverse_denominator[i];
        c->k1[i] = (u1_squared - i_squared) * inverse_denominator[i];
    }
}

static inline float ga__sin_ratio_series(float u, const float* k, float d_minus_one) {
    float r = 1.0f;
    for (int i = 5; i >= 0; i--) r = 1.0f + d_minus_one * k[i] * r;
    return u * r;
}

/* The libm weights for |d| < GA__SLERP_SERIES_MIN_DOT. */
static inline void ga__slerp_weights_libm(float d, float u0, float u1, float* w0, float* w1) {
    const float angle = acosf(d);
    const float inverse_sin = 1.0f / sinf(angle);
    *w0 = sinf(angle * u0) * inverse_sin;
    *w1 = sinf(angle * u1) * inverse_sin;
}

/* q / |q| into out[4]; a zero (or non-finite length) quaternion becomes the identity. Already-unit
 * values stay bit-exact. Same operations as the SIMD normalization of the sampler. */
static inline void ga__quat_normalize4(float x, float y, float z, float w, float* out) {
    const float length_squared = x * x + y * y + z * z + w * w;
    if (!(length_squared > 0.0f) || !(length_squared <= 3.40282347e38f)) {
        out[0] = out[1] = out[2] = 0.0f;
        out[3] = 1.0f;
        return;
    }
    const float inverse = length_squared == 1.0f ? 1.0f : 1.0f / sqrtf(length_squared);
    out[0] = x * inverse;
    out[1] = y * inverse;
    out[2] = z * inverse;
    out[3] = w * inverse;
}

/* Writes q / |q| to out (may equal q); a zero (or non-finite length) quaternion becomes the identity. */
static inline void ga__quat_normalize_to(const float* q, float* out) {
    ga__quat_normalize4(q[0], q[1], q[2], q[3], out);
}

static inline void ga__quat_normalize(float* q) { ga__quat_normalize_to(q, q); }

/* Spec slerp (Appendix C) of two stored keys a, b (x y z w) at the u of `c`: short path by the sign
 * of the dot product, result renormalized (removes the residual error of the weights and of non-unit
 * inputs). The scalar reference of the sampler's SIMD slerp. */
static inline void ga__quat_slerp_lane(float a0, float a1, float a2, float a3, float b0, float b1, float b2, float b3,
                                       const ga__slerp_coefficients* c, float* out) {
    const float d = a0 * b0 + a1 * b1 + a2 * b2 + a3 * b3;
    const float sign = signbit(d) ? -1.0f : 1.0f;
    const float abs_d = d * sign;
    float w0, w1;
    if (abs_d < GA__SLERP_SERIES_MIN_DOT) {
        ga__slerp_weights_libm(abs_d, c->u0, c->u1, &w0, &w1);
    } else {
        w0 = ga__sin_ratio_series(c->u0, c->k0, abs_d - 1.0f);
        w1 = ga__sin_ratio_series(c->u1, c->k1, abs_d - 1.0f);
    }
    w1 *= sign;
    ga__quat_normalize4(w0 * a0 + w1 * b0, w0 * a1 + w1 * b1, w0 * a2 + w1 * b2, w0 * a3 + w1 * b3, out);
}

static inline void ga__quat_slerp(const float* a, const float* b, float u, float* out) {
    ga__slerp_coefficients c;
    ga__slerp_coefficients_init(u, &c);
    ga__quat_slerp_lane(a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3], &c, out);
}

/* Hermite basis of Appendix C with the tangent terms already multiplied by t_d = t_{k+1} - t_k. */
typedef struct ga__hermite {
    float value0, tangent0, value1, tangent1;
} ga__hermite;

static inline ga__hermite ga__hermite_basis(float u, float segment_duration) {
    const float u2 = u * u, u3 = u2 * u;
    ga__hermite h;
    h.value0 = 2.0f * u3 - 3.0f * u2 + 1.0f;
    h.tangent0 = segment_duration * (u3 - 2.0f * u2 + u);
    h.value1 = -2.0f * u3 + 3.0f * u2;
    h.tangent1 = segment_duration * (u3 - u2);
    return h;
}

/* out = v0 * h.value0 + b0 * h.tangent0 + v1 * h.value1 + a1 * h.tangent1 (n components). */
static inline void ga__hermite_eval(const float* v0, const float* b0, const float* v1, const float* a1, ga__hermite h,
                                    uint32_t n, float* out) {
    for (uint32_t i = 0; i < n; i++)
        out[i] = h.value0 * v0[i] + h.tangent0 * b0[i] + h.value1 * v1[i] + h.tangent1 * a1[i];
}

/* T * R * S as its 12 non-constant entries l[0..11] (column-major: the rotation-scale columns, matrix
 * entries 0..2, 4..6, 8..10, then the translation). The quaternion need not be unit: 2 / |q|^2 makes
 * the rotation that of the normalized quaternion (a zero quaternion counts as the identity). */
static inline void ga__trs_to_affine12(const float* restrict t, const float* restrict q, const float* restrict s,
                                       float* restrict l) {
    const float x = q[0], y = q[1], z = q[2], w = q[3];
    const float length_squared = x * x + y * y + z * z + w * w;
    const float k = length_squared > 0.0f ? 2.0f / length_squared : 0.0f;
    const float xx = k * x * x, yy = k * y * y, zz = k * z * z;
    const float xy = k * x * y, xz = k * x * z, yz = k * y * z;
    const float wx = k * w * x, wy = k * w * y, wz = k * w * z;
    const float s0 = s[0], s1 = s[1], s2 = s[2];
    l[0] = (1.0f - yy - zz) * s0;
    l[1] = (xy + wz) * s0;
    l[2] = (xz - wy) * s0;
    l[3] = (xy - wz) * s1;
    l[4] = (1.0f - xx - zz) * s1;
    l[5] = (yz + wx) * s1;
    l[6] = (xz + wy) * s2;
    l[7] = (yz - wx) * s2;
    l[8] = (1.0f - xx - yy) * s2;
    l[9] = t[0];
    l[10] = t[1];
    l[11] = t[2];
}

/* The column-major 4x4 matrix of 12 affine entries (last row 0 0 0 1). */
static inline void ga__affine12_to_matrix(const float* l, float* m) {
    for (int column = 0; column < 4; column++) {
        m[4 * column + 0] = l[3 * column + 0];
        m[4 * column + 1] = l[3 * column + 1];
        m[4 * column + 2] = l[3 * column + 2];
        m[4 * column + 3] = column == 3 ? 1.0f : 0.0f;
    }
}

/* Column-major 4x4 T * R * S (see ga__trs_to_affine12). */
static inline void ga__trs_to_matrix(const float* t, const float* q, const float* s, float* m) {
    float l[12];
    ga__trs_to_affine12(t, q, s, l);
    ga__affine12_to_matrix(l, m);
}

/* out = a * L for an affine 4x4 `a` (column-major) and the 12 affine entries `l` of L
 * (ga__trs_to_affine12 order); out is 4x4 with the last row written as constants 0 0 0 1 and must not
 * alias a. Everything is read into locals and written with scalar stores: mixing scalar stores with
 * vector reloads of a scratch array stalls store forwarding. Row r of column c is
 * (a_r0 L_0c + a_r1 L_1c) + a_r2 L_2c, and of the translation column
 * (a_r0 L_03 + a_r1 L_13) + (a_r2 L_23 + a_r3): the operations, in the order, of the SIMD world pass. */
static inline void ga__affine_mul12(const float* a, const float* l, float* out) {
    const float a0 = a[0], a1 = a[1], a2 = a[2], a4 = a[4], a5 = a[5], a6 = a[6];
    const float a8 = a[8], a9 = a[9], a10 = a[10], a12 = a[12], a13 = a[13], a14 = a[14];
    for (int c = 0; c < 3; c++) {
        const float b0 = l[3 * c], b1 = l[3 * c + 1], b2 = l[3 * c + 2];
        out[4 * c] = (a0 * b0 + a4 * b1) + a8 * b2;
        out[4 * c + 1] = (a1 * b0 + a5 * b1) + a9 * b2;
        out[4 * c + 2] = (a2 * b0 + a6 * b1) + a10 * b2;
        out[4 * c + 3] = 0.0f;
    }
    const float b12 = l[9], b13 = l[10], b14 = l[11];
    out[12] = (a0 * b12 + a4 * b13) + (a8 * b14 + a12);
    out[13] = (a1 * b12 + a5 * b13) + (a9 * b14 + a13);
    out[14] = (a2 * b12 + a6 * b13) + (a10 * b14 + a14);
    out[15] = 1.0f;
}

/* out = a * b for general column-major 4x4 matrices. `out` must not alias a or b. */
static inline void ga__mat4_mul(const float* a, const float* b, float* out) {
    for (int c = 0; c < 4; c++)
        for (int r = 0; r < 4; r++)
            out[4 * c + r] =
                a[r] * b[4 * c] + a[4 + r] * b[4 * c + 1] + a[8 + r] * b[4 * c + 2] + a[12 + r] * b[4 * c + 3];
}

/* Inverse of an affine matrix (last row 0 0 0 1). Returns 0 when singular or not finite. */
static inline int ga__affine_inverse_f64(const double* m, double* out) {
    const double a = m[0], b = m[4], c = m[8], d = m[1], e = m[5], f = m[9], g = m[2], h = m[6], i = m[10];
    const double co00 = e * i - f * h, co01 = f * g - d * i, co02 = d * h - e * g;
    const double det = a * co00 + b * co01 + c * co02;
    if (!(det != 0.0) || !isfinite(det)) return 0;
    const double k = 1.0 / det;
    double r[9]; /* row-major inverse of the 3x3 part */
    r[0] = co00 * k;
    r[1] = (c * h - b * i) * k;
    r[2] = (b * f - c * e) * k;
    r[3] = co01 * k;
    r[4] = (a * i - c * g) * k;
    r[5] = (c * d - a * f) * k;
    r[6] = co02 * k;
    r[7] = (b * g - a * h) * k;
    r[8] = (a * e - b * d) * k;
    for (int row = 0; row < 3; row++) {
        for (int col = 0; col < 3; col++) out[4 * col + row] = r[3 * row + col];
        out[12 + row] = -(r[3 * row] * m[12] + r[3 * row + 1] * m[13] + r[3 * row + 2] * m[14]);
    }
    out[3] = out[7] = out[11] = 0.0;
    out[15] = 1.0;
    return 1;
}

/* The same inverse for a float matrix: computed in double (ga__affine_inverse_f64), rounded once. */
static inline int ga__affine_inverse(const float* m, float* out) {
    double wide[16], inverse[16];
    for (int e = 0; e < 16; e++) wide[e] = m[e];
    if (!ga__affine_inverse_f64(wide, inverse)) return 0;
    for (int e = 0; e < 16; e++) out[e] = (float)inverse[e];
    return 1;
}

#endif /* GA_ANIM_MATH_H */
