/* Double-precision world and joint matrices: the reference pass for tools (the CLI prints these by
 * default) and for checking the float pass. The local values are the pose's floats, converted
 * exactly; every product is then composed in double, so the large terms of world(joint) *
 * inverseBind that cancel on rigs with big translations keep their digits. Not a per-frame path:
 * plain scalar code, no SIMD variants. */
#include "runtime/anim_math.h"
#include "runtime/runtime.h"

#include <math.h>

/* Column-major T * R * S in double. As the float pass, a non-unit quaternion gives the rotation of
 * the normalized one (2 / |q|^2), a zero quaternion the identity. */
static void ga__trs_to_matrix_f64(const float* t, const float* q, const float* s, double* m) {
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

void ga_pose_world_f64(const ga_rig* rig, const ga_pose* pose, double* out) {
    if (!rig || !pose || !out) return;
    for (uint32_t slot = 0; slot < rig->node_count; slot++) {
        double local[16];
        ga__trs_to_matrix_f64(pose->translations + 3 * (size_t)slot, pose->rotations + 4 * (size_t)slot,
                              pose->scales + 3 * (size_t)slot, local);
        const int32_t parent = rig->parents[slot]; /* < slot: already composed */
        if (parent < 0) memcpy(out + 16 * (size_t)slot, local, sizeof local);
        else ga__mat4_mul_f64(out + 16 * (size_t)parent, local, out + 16 * (size_t)slot);
    }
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
