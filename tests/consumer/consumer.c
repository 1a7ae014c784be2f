/* A tiny program that uses gltfanim the way an application does; built by tests/consumers.sh through
 * add_subdirectory, find_package(gltfanim CONFIG) and pkg-config. It loads an embedded glTF (node 0 at
 * (10,0,0) with child node 1 animated from (0,0,0) to (2,4,6) over one second), samples at t = 0.5 and
 * checks that node 1's world translation is (11,2,3). Exits 0 on success. */
#include <gltfanim.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char gltf[] =
    "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],"
    "\"nodes\":[{\"children\":[1],\"translation\":[10,0,0]},{\"name\":\"child\"}],"
    "\"buffers\":[{\"byteLength\":32,"
    "\"uri\":\"data:application/octet-stream;base64,AAAAAAAAgD8AAAAAAAAAAAAAAAAAAABAAACAQAAAwEA=\"}],"
    "\"bufferViews\":[{\"buffer\":0,\"byteLength\":8},{\"buffer\":0,\"byteOffset\":8,\"byteLength\":24}],"
    "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":2,\"type\":\"SCALAR\",\"min\":[0],\"max\":[1]},"
    "{\"bufferView\":1,\"componentType\":5126,\"count\":2,\"type\":\"VEC3\"}],"
    "\"animations\":[{\"channels\":[{\"sampler\":0,\"target\":{\"node\":1,\"path\":\"translation\"}}],"
    "\"samplers\":[{\"input\":0,\"output\":1}]}]}";

static int fail(const char* what, ga_result result) {
    fprintf(stderr, "consumer: %s: %s\n", what, ga_result_string(result));
    return 1;
}

int main(void) {
    ga_document* doc = NULL;
    ga_rig* rig = NULL;
    ga_clip* clip = NULL;
    ga_result r = ga_load_memory(NULL, gltf, sizeof gltf - 1, NULL, &doc);
    if (r != GA_SUCCESS) return fail("ga_load_memory", r);
    if ((r = ga_rig_create(doc, NULL, &rig)) != GA_SUCCESS) return fail("ga_rig_create", r);
    if ((r = ga_clip_create(doc, rig, 0, NULL, &clip)) != GA_SUCCESS) return fail("ga_clip_create", r);

    size_t bytes = (ga_pose_bytes(rig) + 15u) & ~(size_t)15u;
    void* memory = aligned_alloc(16, bytes);
    float* world = malloc(16 * sizeof(float) * ga_rig_node_count(rig));
    ga_pose pose;
    if (!memory || !world) return fail("allocation", GA_ERROR_OUT_OF_MEMORY);
    if ((r = ga_pose_init(rig, memory, bytes, &pose)) != GA_SUCCESS) return fail("ga_pose_init", r);
    ga_sample(clip, 0.5f, NULL, &pose);
    ga_pose_world(rig, &pose, world);

    const float* m = world + 16 * ga_rig_node_slot(rig, 1);
    int ok = fabsf(m[12] - 11.0f) < 1e-5f && fabsf(m[13] - 2.0f) < 1e-5f && fabsf(m[14] - 3.0f) < 1e-5f;
    printf("gltfanim %s: node 1 world translation at t=0.5: %g %g %g (%s)\n", ga_version(), (double)m[12],
           (double)m[13], (double)m[14], ok ? "ok" : "WRONG, expected 11 2 3");

    free(world);
    free(memory);
    ga_clip_free(clip);
    ga_rig_free(rig);
    ga_document_free(doc);
    return ok ? 0 : 1;
}
