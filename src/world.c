/* World matrices (one forward pass over the parent-first slots) and skin joint matrices. */
#include "anim_math.h"
#include "runtime.h"

void ga_pose_local_matrix(const ga_pose* pose, uint32_t slot, float* out) {
    if (!pose || !out) return;
    ga__trs_to_matrix(pose->translations + 3 * (size_t)slot, pose->rotations + 4 * (size_t)slot,
                      pose->scales + 3 * (size_t)slot, out);
}

void ga_pose_world(const ga_rig* rig, const ga_pose* pose, float* out) {
    if (!rig || !pose || !out) return;
    const int32_t* parents = rig->parents;
    const float* translations = pose->translations;
    const float* rotations = pose->rotations;
    const float* scales = pose->scales;
    for (uint32_t slot = 0; slot < rig->node_count; slot++) {
        float local[16];
        ga__trs_to_matrix(translations + 3 * (size_t)slot, rotations + 4 * (size_t)slot, scales + 3 * (size_t)slot, local);
        float* world = out + 16 * (size_t)slot;
        const int32_t parent = parents[slot];
        if (parent < 0)
            memcpy(world, local, sizeof local);
        else
            ga__affine_mul(out + 16 * (size_t)parent, local, world); /* parent < slot: already final */
    }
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
