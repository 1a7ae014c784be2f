/* Matrix decomposition into translation, rotation (unit quaternion) and scale. */
#include "core/internal.h"

#include <math.h>

#define GA_AFFINE_TOLERANCE 1e-6   /* bottom row must be (0, 0, 0, 1) within this */
#define GA_SHEAR_TOLERANCE 1e-4    /* |cos| of the angle between two axes */
#define GA_MIN_AXIS_LENGTH 1e-20   /* below this an axis counts as collapsed */

typedef struct ga_vec3d {
    double x, y, z;
} ga_vec3d;

static ga_vec3d ga__column(const float m[16], int c)
{
    ga_vec3d v = {m[4 * c], m[4 * c + 1], m[4 * c + 2]};
    return v;
}

static double ga__dot3(ga_vec3d a, ga_vec3d b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

static ga_vec3d ga__cross3(ga_vec3d a, ga_vec3d b)
{
    ga_vec3d v = {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
    return v;
}

static ga_vec3d ga__scaled(ga_vec3d v, double factor)
{
    ga_vec3d r = {v.x * factor, v.y * factor, v.z * factor};
    return r;
}

static bool ga__all_finite(const float m[16])
{
    for (int i = 0; i < 16; i++)
        if (!isfinite(m[i])) return false;
    return true;
}

static bool ga__is_affine(const float m[16])
{
    return fabs((double)m[3]) <= GA_AFFINE_TOLERANCE && fabs((double)m[7]) <= GA_AFFINE_TOLERANCE &&
           fabs((double)m[11]) <= GA_AFFINE_TOLERANCE && fabs((double)m[15] - 1.0) <= GA_AFFINE_TOLERANCE;
}

static bool ga__orthogonal(ga_vec3d a, double length_a, ga_vec3d b, double length_b)
{
    return fabs(ga__dot3(a, b)) <= GA_SHEAR_TOLERANCE * length_a * length_b;
}

/* Shepperd's method: take the largest of w, x, y, z from the diagonal first so the division is by
 * the biggest possible value (stable for every rotation, including 180 degrees). rc[col] are the
 * columns of an orthonormal matrix with determinant +1. */
static void ga__rotation_to_quaternion(const ga_vec3d rc[3], double q[4])
{
    double r00 = rc[0].x, r11 = rc[1].y, r22 = rc[2].z;
    double r01 = rc[1].x, r02 = rc[2].x, r10 = rc[0].y, r12 = rc[2].y, r20 = rc[0].z, r21 = rc[1].z;
    double trace = r00 + r11 + r22, s;
    if (trace >= r00 && trace >= r11 && trace >= r22) {
        s = 2.0 * sqrt(1.0 + trace);
        q[3] = 0.25 * s, q[0] = (r21 - r12) / s, q[1] = (r02 - r20) / s, q[2] = (r10 - r01) / s;
    } else if (r00 >= r11 && r00 >= r22) {
        s = 2.0 * sqrt(1.0 + r00 - r11 - r22);
        q[3] = (r21 - r12) / s, q[0] = 0.25 * s, q[1] = (r01 + r10) / s, q[2] = (r02 + r20) / s;
    } else if (r11 >= r22) {
        s = 2.0 * sqrt(1.0 + r11 - r00 - r22);
        q[3] = (r02 - r20) / s, q[0] = (r01 + r10) / s, q[1] = 0.25 * s, q[2] = (r12 + r21) / s;
    } else {
        s = 2.0 * sqrt(1.0 + r22 - r00 - r11);
        q[3] = (r10 - r01) / s, q[0] = (r02 + r20) / s, q[1] = (r12 + r21) / s, q[2] = 0.25 * s;
    }
}

/* Unit length, w >= 0 (q and -q are the same rotation; one canonical sign keeps results stable). */
static void ga__store_quaternion(const double q[4], float r[4])
{
    double length = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    double sign = q[3] < 0.0 ? -1.0 : 1.0;
    for (int i = 0; i < 4; i++) r[i] = (float)(sign * q[i] / length);
}

bool ga__matrix_decompose(const float m[16], float t[3], float r[4], float s[3])
{
    ga_vec3d axes[3] = {ga__column(m, 0), ga__column(m, 1), ga__column(m, 2)};
    double lengths[3], q[4];
    ga_vec3d rotation[3];
    if (!ga__all_finite(m) || !ga__is_affine(m)) return false;
    for (int i = 0; i < 3; i++) {
        lengths[i] = sqrt(ga__dot3(axes[i], axes[i]));
        if (!(lengths[i] >= GA_MIN_AXIS_LENGTH)) return false;
    }
    if (!ga__orthogonal(axes[0], lengths[0], axes[1], lengths[1]) || !ga__orthogonal(axes[0], lengths[0], axes[2], lengths[2]) ||
        !ga__orthogonal(axes[1], lengths[1], axes[2], lengths[2]))
        return false;
    /* a mirror (det < 0) is expressed as a negative x scale */
    if (ga__dot3(axes[0], ga__cross3(axes[1], axes[2])) < 0.0) lengths[0] = -lengths[0];
    for (int i = 0; i < 3; i++) rotation[i] = ga__scaled(axes[i], 1.0 / lengths[i]);
    ga__rotation_to_quaternion(rotation, q);
    ga__store_quaternion(q, r);
    for (int i = 0; i < 3; i++) {
        t[i] = m[12 + i];
        s[i] = (float)lengths[i];
    }
    return true;
}
