/* Load a glTF file, sample its first animation at time T and print node 0's world translation.
 * Usage: example_hello FILE.gltf|FILE.glb [T]   (limitations: first animation only, no skins) */
#include <gltfanim.h>
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char** argv) {
    ga_document* doc;
    ga_rig* rig;
    ga_clip* clip;
    ga_pose pose;
    if (argc < 2 || ga_load_file(NULL, argv[1], &doc) != GA_SUCCESS) return 1;
    if (doc->node_count == 0 || doc->animation_count == 0 || ga_rig_create(doc, NULL, &rig) != GA_SUCCESS ||
        ga_clip_create(doc, rig, 0, NULL, &clip) != GA_SUCCESS)
        return 1;                                                 /* (exits: no cleanup) */
    if (ga_pose_create(rig, NULL, &pose) != GA_SUCCESS) return 1; /* the pose: caller-owned */
    float* world = malloc(sizeof(float) * 16 * ga_rig_node_count(rig));
    ga_sample(clip, argc > 2 ? strtof(argv[2], NULL) : 0.0f, NULL, &pose);
    ga_pose_world(rig, &pose, world);
    const float* m = world + 16 * ga_rig_node_slot(rig, 0); /* column-major: translation is m[12..14] */
    printf("node 0 world translation: %g %g %g\n", m[12], m[13], m[14]);
    free(world);
    ga_pose_destroy(NULL, &pose);
    ga_clip_free(clip);
    ga_rig_free(rig);
    ga_document_free(doc);
    return 0;
}
