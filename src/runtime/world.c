/* World matrices (one forward pass over the slots, which are in level order: parents first) and skin
 * joint matrices. */
#include "runtime/anim_math.h"
#include "runtime/kernels/kernels.h"
#include "runtime/runtime.h"

void ga_pose_local_matrix(const ga_pose* pose, uint32_t slot, float* out) {
    if (!pose || !out) return;
    ga__trs_to_matrix(pose->translations + 3 * (size_t)slot, pose->rotations + 4 * (size_t)slot,
                      pose->scales + 3 * (size_t)slot, out);
}

/* The pass itself is a kernel (runtime/kernels/): M_world(slot) = M_world(parent) x (T x R x S) in
 * slot order, parents first. */
void ga__pose_world_using(const ga_rig* rig, const ga_pose* pose, float* out, int simd) {
    const ga__kernels* kernels = ga__kernels_get(simd);
    if (!kernels) kernels = &ga__kernels_scalar;
    kernels->world(rig->parents, pose->translations, pose->rotations, pose->scales, rig->node_count, out);
}

void ga_pose_world(const ga_rig* rig, const ga_pose* pose, float* out) {
    if (!rig || !pose || !out) return;
    rig->kernels->world(rig->parents, pose->translations, pose->rotations, pose->scales, rig->node_count, out);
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
        ga__mat4_mul(world + 16 * (size_t)s->joint_slots[j], s->inverse_binds + 16 * (size_t)j,
                     premultiply ? joint : result);
        if (premultiply) ga__mat4_mul(mesh_inverse, joint, result);
    }
    return GA_SUCCESS;
}
