/* Edit an animation through its raw clip: play animation NAME (or the first) SPEED times faster by
 * scaling its key times and tangents, then print node 0's local translation at a few times.
 * Usage: example_retime FILE.gltf|FILE.glb [SPEED] [NAME] */
#include <gltfanim.h>
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char** argv) {
    ga_document* doc = NULL;
    ga_rig* rig = NULL;
    ga_raw_clip* raw = NULL;
    ga_clip* clip = NULL;
    ga_pose pose;
    const float speed = argc > 2 ? strtof(argv[2], NULL) : 2.0f;
    if (argc < 2 || !(speed > 0.0f) || ga_load_file(NULL, argv[1], &doc) != GA_SUCCESS) return 1;
    int32_t animation = argc > 3 ? ga_document_find_animation(doc, argv[3]) : 0;
    if (animation < 0 || (uint32_t)animation >= doc->animation_count || doc->node_count == 0 ||
        ga_rig_create(doc, NULL, &rig) != GA_SUCCESS ||
        ga_raw_clip_create(doc, (uint32_t)animation, NULL, &raw) != GA_SUCCESS)
        return 1; /* (exits: no cleanup) */
    for (uint32_t t = 0; t < raw->track_count; t++) {
        ga_raw_track* track = &raw->tracks[t];
        for (uint32_t k = 0; k < track->key_count; k++) track->times[k] /= speed;
        if (track->interpolation == GA_INTERPOLATION_CUBICSPLINE) /* tangents are per second: scale them */
            for (uint32_t k = 0; k < track->key_count; k++)
                for (uint32_t c = 0; c < track->components; c++) {
                    track->values[(3 * k + 0) * track->components + c] *= speed;
                    track->values[(3 * k + 2) * track->components + c] *= speed;
                }
    }
    raw->duration /= speed;
    if (ga_clip_create_from_raw(rig, raw, NULL, &clip) != GA_SUCCESS || ga_pose_create(rig, NULL, &pose) != GA_SUCCESS)
        return 1;
    ga_raw_clip_free(raw); /* the clip keeps its own copy of the keys */
    printf("'%s' at %gx: %g s\n", doc->animations[animation].name.data ? doc->animations[animation].name.data : "",
           (double)speed, (double)ga_clip_duration(clip));
    const float* t = pose.translations + 3 * ga_rig_node_slot(rig, 0);
    for (int i = 0; i <= 4; i++) {
        const float time = ga_clip_duration(clip) * (float)i / 4.0f;
        ga_sample(clip, time, NULL, &pose);
        printf("t = %-8g node 0 translation: %g %g %g\n", (double)time, (double)t[0], (double)t[1], (double)t[2]);
    }
    ga_pose_destroy(NULL, &pose);
    ga_clip_free(clip);
    ga_rig_free(rig);
    ga_document_free(doc);
    return 0;
}
