/* Cross-fade with the mixer: plays animation A, then fades over to animation B in 0.5 s, and prints
 * the root node's translation and both weights every 0.1 s.
 *   example_crossfade FILE.glb [A] [B]      (animation indices; default 0 and 1) */
#include "gltfanim.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int main(int argc, char** argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: example_crossfade FILE.glb [A] [B]\n");
        return 2;
    }
    const uint32_t from_index = argc > 2 ? (uint32_t)atoi(argv[2]) : 0,
                   to_index = argc > 3 ? (uint32_t)atoi(argv[3]) : 1;
    ga_document* doc = NULL;
    ga_rig* rig = NULL;
    ga_clip* clips[2] = {NULL, NULL};
    ga_mixer* mixer = NULL;
    int code = 1;
    if (ga_load_file(NULL, argv[1], &doc) != GA_SUCCESS || ga_rig_create(doc, NULL, &rig) != GA_SUCCESS ||
        from_index >= doc->animation_count || to_index >= doc->animation_count ||
        ga_clip_create(doc, rig, from_index, NULL, &clips[0]) != GA_SUCCESS ||
        ga_clip_create(doc, rig, to_index, NULL, &clips[1]) != GA_SUCCESS ||
        ga_mixer_create(rig, NULL, &mixer) != GA_SUCCESS) {
        fprintf(stderr, "example_crossfade: cannot load %s or its animations %u and %u\n", argv[1], from_index,
                to_index);
        goto done;
    }
    uint32_t actions[2];
    for (int i = 0; i < 2; i++) {
        ga_action_desc desc;
        memset(&desc, 0, sizeof desc); /* zero = defaults: normal blend, no mask */
        desc.clip = clips[i];
        if (ga_mixer_add_action(mixer, &desc, &actions[i]) != GA_SUCCESS) goto done;
        ga_action_play(mixer, actions[i]);
    }
    ga_action_set_weight(mixer, actions[1], 0.0);
    const uint32_t root_slot = (uint32_t)ga_rig_node_slot(
        rig, doc->scene >= 0 && doc->scenes[doc->scene].node_count ? doc->scenes[doc->scene].nodes[0] : 0);
    for (int frame = 0; frame <= 20; frame++) {
        if (frame == 5) { /* at 0.5 s: weight 1 for B, then the cross-fade as in three.js */
            ga_action_set_weight(mixer, actions[1], 1.0);
            ga_action_cross_fade(mixer, actions[0], actions[1], 0.5, 0);
        }
        ga_mixer_update(mixer, 0.1);
        const float* t = ga_mixer_pose(mixer)->translations + 3 * root_slot;
        printf("t=%.1f  weights %.3f %.3f  root translation %.4f %.4f %.4f\n", ga_mixer_time(mixer),
               ga_action_effective_weight(mixer, actions[0]), ga_action_effective_weight(mixer, actions[1]),
               (double)t[0], (double)t[1], (double)t[2]);
    }
    code = 0;
done:
    ga_mixer_free(mixer);
    ga_clip_free(clips[0]);
    ga_clip_free(clips[1]);
    ga_rig_free(rig);
    ga_document_free(doc);
    return code;
}
