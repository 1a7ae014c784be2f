/* Many instances of one clip on several threads: ga_sample_world_batch splits into disjoint instance
 * ranges, one per thread. The library starts no threads and allocates nothing per frame; each thread
 * gets its own range of poses, cursors and world matrices, the rig and clip are shared (immutable).
 * Usage: example_threads FILE.gltf|FILE.glb [INSTANCES [THREADS [FRAMES]]]   (default 1000 2 60) */
#include <gltfanim.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct job {
    const ga_sample_batch* batch;
    uint32_t first, end;
    ga_result result;
} job;

static void* run_job(void* argument) {
    job* j = (job*)argument;
    j->result = ga_sample_world_batch(j->batch, j->first, j->end);
    return NULL;
}

int main(int argc, char** argv) {
    ga_document* doc;
    ga_rig* rig;
    ga_clip* clip;
    if (argc < 2 || ga_load_file(NULL, argv[1], &doc) != GA_SUCCESS) return 1;
    if (doc->node_count == 0 || doc->animation_count == 0 || ga_rig_create(doc, NULL, &rig) != GA_SUCCESS ||
        ga_clip_create(doc, rig, 0, NULL, &clip) != GA_SUCCESS)
        return 1; /* (exits: no cleanup) */
    const uint32_t count = argc > 2 ? (uint32_t)strtoul(argv[2], NULL, 10) : 1000;
    uint32_t threads = argc > 3 ? (uint32_t)strtoul(argv[3], NULL, 10) : 2;
    const int frames = argc > 4 ? atoi(argv[4]) : 60;
    if (count == 0 || threads == 0 || threads > 64) return 1;
    if (threads > count) threads = count;
    const uint32_t nodes = ga_rig_node_count(rig);
    ga_pose* poses = calloc(count, sizeof *poses);
    float* times = calloc(count, sizeof *times);
    uint32_t* cursors = calloc((size_t)count * ga_clip_track_count(clip) + 1, sizeof *cursors);
    float* worlds = malloc(sizeof(float) * 16 * nodes * (size_t)count);
    if (!poses || !times || !cursors || !worlds) return 1;
    for (uint32_t i = 0; i < count; i++)
        if (ga_pose_create(rig, NULL, &poses[i]) != GA_SUCCESS) return 1;
    ga_sample_batch batch = {0};
    batch.clip = clip;
    batch.count = count;
    batch.times = times;
    batch.cursors = cursors;
    batch.poses = poses;
    batch.worlds = worlds;
    const float duration = ga_clip_duration(clip);
    for (int frame = 0; frame < frames; frame++) {
        for (uint32_t i = 0; i < count; i++) /* each instance at its own phase */
            times[i] = duration > 0.0f ? (float)fmod(frame / 60.0 + 0.37 * i, (double)duration) : 0.0f;
        pthread_t ids[64];
        job jobs[64];
        for (uint32_t t = 0; t < threads; t++) { /* contiguous, disjoint ranges */
            jobs[t].batch = &batch;
            jobs[t].first = (uint32_t)((uint64_t)count * t / threads);
            jobs[t].end = (uint32_t)((uint64_t)count * (t + 1) / threads);
            if (pthread_create(&ids[t], NULL, run_job, &jobs[t]) != 0) return 1;
        }
        for (uint32_t t = 0; t < threads; t++) {
            pthread_join(ids[t], NULL);
            if (jobs[t].result != GA_SUCCESS) return 1;
        }
    }
    const float* m = worlds + 16 * (size_t)nodes * (count - 1); /* the last instance, slot 0 */
    printf("%u instances x %u nodes on %u threads, %d frames; last instance, slot 0 world translation: %g %g %g\n",
           count, nodes, threads, frames, m[12], m[13], m[14]);
    for (uint32_t i = 0; i < count; i++) ga_pose_destroy(NULL, &poses[i]);
    free(poses);
    free(times);
    free(cursors);
    free(worlds);
    ga_clip_free(clip);
    ga_rig_free(rig);
    ga_document_free(doc);
    return 0;
}
