/* Double-precision world and joint matrices: the reference pass for tools (the CLI prints these by
 * default, from a double pose: ga_sample_raw_f64) and for checking the float pass. The local values are
 * a float pose's values converted exactly, or a double pose's; every product is then composed in
 * double, so the large terms of world(joint) * inverseBind that cancel on rigs with big translations
 * keep their digits. Not a per-frame path: plain scalar code, no SIMD variants. */
#include "runtime/anim_math.h"
#include "runtime/runtime.h"

#include <math.h>

/* Column-major T * R * S in double. As the float pass, a non-unit quaternion gives the rotation of
 * the normalized one (2 / |q|^2), a zero quaternion the identity. */
static void ga__trs_to_matrix_f64(const double* t, const double* q, const double* s, double* m) {
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    const double length_squared = x * x + y * y + z * z + w * w;
    const double k = length_squared > 0.0 ? 2.0 / length_squared : 0.0;
    const double xx = k * x * x, yy = k * y * y, zz = k * z * z;
    const double xy = k * x * y, xz = k * x * z, yz = k * y * z;
    const double wx = k * w * x, wy = k * w * y, wz = k * w * z;
    const double s0 = s[0], s1 = s[1], s2 = s[2];
    m[0] = (1.0 - yy - zz) * s0;
    m[1] = (xy + wz) * s0;
    m[2] = (xz - wy) * s0;
    m[3] = 0.0;
    m[4] = (xy - wz) * s1;
    m[5] = (1.0 - xx - zz) * s1;
    m[6] = (yz + wx) * s1;
    m[7] = 0.0;
    m[8] = (xz + wy) * s2;
    m[9] = (yz - wx) * s2;
    m[10] = (1.0 - xx - yy) * s2;
    m[11] = 0.0;
    m[12] = t[0];
    m[13] = t[1];
    m[14] = t[2];
    m[15] = 1.0;
}

/* out = a * b (4x4, column-major); out must not alias a or b. */
static void ga__mat4_mul_f64(const double* a, const double* b, double* out) {
    for (int c = 0; c < 4; c++)
        for (int r = 0; r < 4; r++)
            out[4 * c + r] =
                a[r] * b[4 * c] + a[4 + r] * b[4 * c + 1] + a[8 + r] * b[4 * c + 2] + a[12 + r] * b[4 * c + 3];
}

/* world(parent) * local per slot, parents first; `local` gives a slot's local matrix. */
static void ga__compose_world_f64(const ga_rig* rig, const void* pose,
                                  void (*local_of)(const void* pose, uint32_t slot, double* m), double* out) {
    for (uint32_t slot = 0; slot < rig->node_count; slot++) {
        double local[16];
        local_of(pose, slot, local);
        const int32_t parent = rig->parents[slot]; /* < slot: already composed */
        if (parent < 0) memcpy(out + 16 * (size_t)slot, local, sizeof local);
        else ga__mat4_mul_f64(out + 16 * (size_t)parent, local, out + 16 * (size_t)slot);
    }
}

static void ga__local_of_float_pose(const void* pose, uint32_t slot, double* m) {
    const ga_pose* p = (const ga_pose*)pose;
    double t[3], q[4], s[3];
    for (int i = 0; i < 3; i++) {
        t[i] = p->translations[3 * (size_t)slot + (size_t)i];
        s[i] = p->scales[3 * (size_t)slot + (size_t)i];
    }
    for (int i = 0; i < 4; i++) q[i] = p->rotations[4 * (size_t)slot + (size_t)i];
    ga__trs_to_matrix_f64(t, q, s, m);
}

static void ga__local_of_double_pose(const void* pose, uint32_t slot, double* m) {
    const ga_pose_f64* p = (const ga_pose_f64*)pose;
    ga__trs_to_matrix_f64(p->translations + 3 * (size_t)slot, p->rotations + 4 * (size_t)slot,
                          p->scales + 3 * (size_t)slot, m);
}

void ga_pose_world_f64(const ga_rig* rig, const ga_pose* pose, double* out) {
    if (!rig || !pose || !out) return;
    ga__compose_world_f64(rig, pose, ga__local_of_float_pose, out);
}

void ga_pose_f64_world(const ga_rig* rig, const ga_pose_f64* pose, double* out) {
    if (!rig || !pose || !out) return;
    ga__compose_world_f64(rig, pose, ga__local_of_double_pose, out);
}

ga_result ga_skin_joint_matrices_f64(const ga_rig* rig, uint32_t skin, const double* world, int32_t mesh_node,
                                     double* out) {
    if (!rig || !world || !out || skin >= rig->skin_count) return GA_ERROR_INVALID_ARGUMENT;
    if (mesh_node >= (int32_t)rig->node_count) return GA_ERROR_INVALID_ARGUMENT;
    const ga__rig_skin* s = &rig->skins[skin];
    double mesh_inverse[16];
    const bool premultiply = mesh_node >= 0;
    if (premultiply && !ga__affine_inverse_f64(world + 16 * (size_t)rig->node_slot[mesh_node], mesh_inverse))
        return GA_ERROR_INVALID_DATA; /* a singular mesh node world matrix has no inverse */
    for (uint32_t j = 0; j < s->joint_count; j++) {
        double inverse_bind[16], joint[16];
        for (int e = 0; e < 16; e++) inverse_bind[e] = s->inverse_binds[16 * (size_t)j + (size_t)e];
        double* result = out + 16 * (size_t)j;
        ga__mat4_mul_f64(world + 16 * (size_t)s->joint_slots[j], inverse_bind, premultiply ? joint : result);
        if (premultiply) ga__mat4_mul_f64(mesh_inverse, joint, result);
    }
    return GA_SUCCESS;
}
