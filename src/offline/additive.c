/* Additive clips, built once: three.js's AnimationUtils.makeClipAdditive(clip, t, clip, 1) on a raw clip.
 * Every key value becomes its difference to the clip's pose at the reference time: conj(normalize(
 * q_ref)) * q for rotations, v - v_ref for translation, scale and weights. CUBICSPLINE tangents are left
 * as they are, as three does. The reference pose is sampled from a runtime clip of the raw clip. */
#include <math.h>

#include "runtime/runtime.h"

ga_result ga_raw_clip_make_additive(const ga_rig* rig, ga_raw_clip* raw, float reference_time,
                                    const ga_runtime_options* options) {
    if (!rig || !raw || (raw->track_count && !raw->tracks) || !isfinite(reference_time))
        return GA_ERROR_INVALID_ARGUMENT;
    ga_clip* clip = NULL;
    ga_result result = ga_clip_create_from_raw(rig, raw, options, &clip);
    if (result != GA_SUCCESS) return result;
    ga_allocator allocator = ga__runtime_allocator(options);
    ga_pose reference;
    result = ga_pose_create(rig, &allocator, &reference);
    if (result != GA_SUCCESS) {
        ga_clip_free(clip);
        return result;
    }
    ga_sample(clip, reference_time, NULL, &reference);
    for (uint32_t i = 0; i < raw->track_count; i++) {
        ga_raw_track* track = &raw->tracks[i];
        const int32_t slot = track->node >= 0 ? ga_rig_node_slot(rig, (uint32_t)track->node) : -1;
        if (slot < 0 || !track->values || !track->key_count) continue;
        const uint32_t n = track->components;
        const int cubic = track->interpolation == GA_INTERPOLATION_CUBICSPLINE;
        const size_t stride = cubic ? 3u * (size_t)n : n, value_offset = cubic ? n : 0;
        const float* ref;
        switch (track->path) {
        case GA_PATH_TRANSLATION: ref = reference.translations + 3 * (size_t)slot; break;
        case GA_PATH_ROTATION: ref = reference.rotations + 4 * (size_t)slot; break;
        case GA_PATH_SCALE: ref = reference.scales + 3 * (size_t)slot; break;
        case GA_PATH_WEIGHTS:
            if (ga_rig_weights_count(rig, (uint32_t)slot) != n) continue;
            ref = reference.weights + ga_rig_weights_offset(rig, (uint32_t)slot);
            break;
        default: continue;
        }
        if (track->path == GA_PATH_ROTATION && n != 4) continue;
        for (uint32_t k = 0; k < track->key_count; k++) {
            float* v = track->values + (size_t)k * stride + value_offset;
            if (track->path == GA_PATH_ROTATION) {
                /* the sampled reference is unit length; conj(ref) * q */
                const float x = -ref[0], y = -ref[1], z = -ref[2], w = ref[3];
                const float qx = v[0], qy = v[1], qz = v[2], qw = v[3];
                v[0] = x * qw + w * qx + y * qz - z * qy;
                v[1] = y * qw + w * qy + z * qx - x * qz;
                v[2] = z * qw + w * qz + x * qy - y * qx;
                v[3] = w * qw - x * qx - y * qy - z * qz;
            } else {
                for (uint32_t c = 0; c < n; c++) v[c] -= ref[c];
            }
        }
    }
    ga_pose_destroy(&allocator, &reference);
    ga_clip_free(clip);
    return GA_SUCCESS;
}
