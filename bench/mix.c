/* Mixer benchmark: ns per node per frame for ga_mixer_update + ga_pose_world on the Pab character
 * (../shared/corpus/real/pab/pab_character.glb), 1 and 1000 instances (each its own mixer, all sharing
 * one rig and the clips), 1/60 s per frame:
 *   base  ga_sample + ga_pose_world of the walk clip (no mixer): the reference for (a)
 *   (a)   one action (walk)
 *   (b)   a cross-fade walk -> run in progress (two layers)
 *   (c)   three normal layers (walk 0.5, jog 0.3, crossarms 0.6) plus an additive run (0.4) masked to
 *         the upper body (the Spine1 subtree)
 *   bench_mix [--json] [--reps N] [--frames N] [--case base|a|b|c] [--instances 1|1000] [CORPUS_DIR]
 *   (default ../shared/corpus; --case / --instances run one measurement, e.g. under callgrind)
 * Prints the CPU model and the rig's kernel path (ga_rig_kernel_path). Cases not run print 0. A benchmark,
 * never a test. */
#include "gltfanim.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { MANY = 1000, MAX_REPS = 99 };

typedef enum bench_case { CASE_BASE, CASE_ONE, CASE_CROSS_FADE, CASE_LAYERS, CASE_COUNT } bench_case;
static const char* const case_names[CASE_COUNT] = {"base: ga_sample + ga_pose_world", "(a) one action",
                                                   "(b) cross-fade (2 layers)", "(c) 3 layers + masked additive"};
static const char* const case_keys[CASE_COUNT] = {"base", "a_one_action", "b_cross_fade", "c_layers_additive"};

typedef struct instance {
    ga_mixer* mixer;
    void* pose_memory;
    ga_pose pose;
    uint32_t* cursor;
    float* world;
    double time;
} instance;

typedef struct assets {
    ga_document* doc;
    ga_rig* rig;
    ga_clip* walk;
    ga_clip* run;
    ga_clip* jog;
    ga_clip* arms;
    float* upper_body;
} assets;

static double now_seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts); /* CPU time: the shared machine is oversubscribed */
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static void cpu_model(char* out, size_t size) {
    snprintf(out, size, "unknown");
    FILE* f = fopen("/proc/cpuinfo", "r");
    if (!f) return;
    char line[512];
    while (fgets(line, sizeof line, f)) {
        if (strncmp(line, "model name", 10) != 0) continue;
        const char* colon = strchr(line, ':');
        if (!colon) break;
        snprintf(out, size, "%s", colon + 2);
        out[strcspn(out, "\n")] = '\0';
        break;
    }
    fclose(f);
}

static int find_animation(const ga_document* doc, const char* name) {
    for (uint32_t i = 0; i < doc->animation_count; i++)
        if (strcmp(doc->animations[i].name.data, name) == 0) return (int)i;
    return -1;
}

static int find_node(const ga_document* doc, const char* name) {
    for (uint32_t i = 0; i < doc->node_count; i++)
        if (strcmp(doc->nodes[i].name.data, name) == 0) return (int)i;
    return -1;
}

static int load_assets(const char* corpus, assets* a) {
    char path[4096];
    snprintf(path, sizeof path, "%s/real/pab/pab_character.glb", corpus);
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.skip_validation = 1;
    if (ga_load_file(&options, path, &a->doc) != GA_SUCCESS) {
        fprintf(stderr, "bench_mix: cannot load %s\n", path);
        return 0;
    }
    if (ga_rig_create(a->doc, NULL, &a->rig) != GA_SUCCESS) return 0;
    const char* names[4] = {"walk", "run", "jog", "crossarms"};
    ga_clip** clips[4] = {&a->walk, &a->run, &a->jog, &a->arms};
    for (int i = 0; i < 4; i++) {
        int index = find_animation(a->doc, names[i]);
        if (index < 0 || ga_clip_create(a->doc, a->rig, (uint32_t)index, NULL, clips[i]) != GA_SUCCESS) {
            fprintf(stderr, "bench_mix: no animation '%s'\n", names[i]);
            return 0;
        }
    }
    int spine = find_node(a->doc, "Spine1");
    a->upper_body = (float*)calloc(ga_rig_node_count(a->rig), sizeof(float));
    if (spine < 0 || !a->upper_body) return 0;
    uint32_t root = (uint32_t)spine;
    return ga_mask_subtrees(a->rig, &root, 1, NULL, 0, a->upper_body) == GA_SUCCESS;
}

static void free_assets(assets* a) {
    ga_clip_free(a->walk);
    ga_clip_free(a->run);
    ga_clip_free(a->jog);
    ga_clip_free(a->arms);
    free(a->upper_body);
    ga_rig_free(a->rig);
    ga_document_free(a->doc);
}

static uint32_t add_action(ga_mixer* m, const ga_clip* clip, ga_blend_mode blend, const float* mask, double weight) {
    ga_action_desc desc;
    memset(&desc, 0, sizeof desc);
    desc.clip = clip;
    desc.blend = blend;
    desc.mask = mask;
    uint32_t index = 0;
    if (ga_mixer_add_action(m, &desc, &index) != GA_SUCCESS) {
        fprintf(stderr, "bench_mix: ga_mixer_add_action failed\n");
        exit(1);
    }
    ga_action_set_weight(m, index, weight);
    ga_action_play(m, index);
    return index;
}

static int setup_instance(const assets* a, bench_case c, instance* in, double phase) {
    memset(in, 0, sizeof *in);
    const uint32_t nodes = ga_rig_node_count(a->rig);
    in->world = (float*)aligned_alloc(64, ((size_t)nodes * 64 + 63) & ~(size_t)63);
    in->time = phase;
    if (!in->world) return 0;
    if (c == CASE_BASE) {
        size_t bytes = (ga_pose_bytes(a->rig) + 15) & ~(size_t)15;
        in->pose_memory = aligned_alloc(16, bytes);
        in->cursor = (uint32_t*)calloc(ga_clip_track_count(a->walk) + 1u, sizeof(uint32_t));
        return in->pose_memory && in->cursor && ga_pose_init(a->rig, in->pose_memory, bytes, &in->pose) == GA_SUCCESS;
    }
    if (ga_mixer_create(a->rig, NULL, &in->mixer) != GA_SUCCESS) return 0;
    if (c == CASE_ONE) {
        uint32_t walk = add_action(in->mixer, a->walk, GA_BLEND_NORMAL, NULL, 1);
        ga_action_set_time(in->mixer, walk, phase);
    } else if (c == CASE_CROSS_FADE) {
        uint32_t walk = add_action(in->mixer, a->walk, GA_BLEND_NORMAL, NULL, 1);
        uint32_t run = add_action(in->mixer, a->run, GA_BLEND_NORMAL, NULL, 1);
        ga_action_set_time(in->mixer, walk, phase);
        ga_action_cross_fade(in->mixer, walk, run, 1e6, 0); /* stays in progress: both layers blend */
        ga_mixer_update(in->mixer, 1e5);                    /* halfway-ish through the fade */
    } else {
        add_action(in->mixer, a->walk, GA_BLEND_NORMAL, NULL, 0.5);
        add_action(in->mixer, a->jog, GA_BLEND_NORMAL, NULL, 0.3);
        add_action(in->mixer, a->arms, GA_BLEND_NORMAL, NULL, 0.6);
        add_action(in->mixer, a->run, GA_BLEND_ADDITIVE, a->upper_body, 0.4);
        ga_mixer_update(in->mixer, phase);
    }
    return 1;
}

static void free_instance(instance* in) {
    ga_mixer_free(in->mixer);
    free(in->pose_memory);
    free(in->cursor);
    free(in->world);
}

static void frame(const assets* a, bench_case c, instance* in, double dt) {
    if (c == CASE_BASE) {
        double duration = ga_clip_duration(a->walk);
        in->time = fmod(in->time + dt, duration); /* as the action's repeat: every instance at its own phase */
        ga_sample(a->walk, (float)in->time, in->cursor, &in->pose);
        ga_pose_world(a->rig, &in->pose, in->world);
        return;
    }
    ga_mixer_update(in->mixer, dt);
    ga_pose_world(a->rig, ga_mixer_pose(in->mixer), in->world);
}

static int compare_doubles(const void* x, const void* y) {
    double a = *(const double*)x, b = *(const double*)y;
    return a < b ? -1 : a > b;
}

/* The timed loop, apart (callgrind --toggle-collect=run_frames counts the frames alone). */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
static void
run_frames(const assets* a, bench_case c, instance* instances, uint32_t count, int frames, double dt) {
    for (int f = 0; f < frames; f++)
        for (uint32_t i = 0; i < count; i++) frame(a, c, &instances[i], dt);
}

/* Median ns per node per frame over `reps` measurements of `frames` frames of every instance. */
static double measure(const assets* a, bench_case c, uint32_t count, int frames, int reps) {
    instance* instances = (instance*)calloc(count, sizeof(instance));
    if (!instances) exit(1);
    for (uint32_t i = 0; i < count; i++)
        if (!setup_instance(a, c, &instances[i], 0.37 * i)) {
            fprintf(stderr, "bench_mix: setup failed\n");
            exit(1);
        }
    const double dt = 1.0 / 60.0, nodes = ga_rig_node_count(a->rig);
    for (uint32_t i = 0; i < count; i++) frame(a, c, &instances[i], dt); /* warm up */
    double results[MAX_REPS];
    for (int r = 0; r < reps; r++) {
        double start = now_seconds();
        run_frames(a, c, instances, count, frames, dt);
        results[r] = (now_seconds() - start) * 1e9 / ((double)frames * count * nodes);
    }
    qsort(results, (size_t)reps, sizeof(double), compare_doubles);
    for (uint32_t i = 0; i < count; i++) free_instance(&instances[i]);
    free(instances);
    return results[reps / 2];
}

static double ratio(double x, double y) { return x > 0 && y > 0 ? x / y : 0; }

int main(int argc, char** argv) {
    const char* corpus = "../shared/corpus";
    int json = 0, reps = 5, only_case = -1, only_count = -1;
    long frames_total = 0;
    static const char* const case_options[CASE_COUNT] = {"base", "a", "b", "c"};
    int usage = 0;
    for (int i = 1; i < argc && !usage; i++) {
        const int has_value = i + 1 < argc;
        if (strcmp(argv[i], "--json") == 0) json = 1;
        else if (strcmp(argv[i], "--reps") == 0 && has_value) reps = atoi(argv[++i]);
        else if (strcmp(argv[i], "--frames") == 0 && has_value) frames_total = atol(argv[++i]);
        else if (strcmp(argv[i], "--case") == 0 && has_value) {
            const char* name = argv[++i];
            for (int c = 0; c < CASE_COUNT; c++)
                if (strcmp(name, case_options[c]) == 0) only_case = c;
            usage = only_case < 0;
        } else if (strcmp(argv[i], "--instances") == 0 && has_value) {
            const long count = atol(argv[++i]);
            only_count = count == 1 ? 0 : count == MANY ? 1 : -1;
            usage = only_count < 0;
        } else if (argv[i][0] == '-') usage = 1;
        else corpus = argv[i];
    }
    if (usage) {
        fprintf(stderr, "usage: bench_mix [--json] [--reps N] [--frames N] [--case base|a|b|c] [--instances 1|1000] "
                        "[CORPUS_DIR]\n");
        return 2;
    }
    if (reps < 1 || reps > MAX_REPS) reps = 5;
    assets a;
    memset(&a, 0, sizeof a);
    if (!load_assets(corpus, &a)) {
        free_assets(&a);
        return 1;
    }
    char cpu[256];
    cpu_model(cpu, sizeof cpu);
    const uint32_t counts[2] = {1, MANY};
    double ns[CASE_COUNT][2];
    memset(ns, 0, sizeof ns);
    for (int c = 0; c < CASE_COUNT; c++)
        for (int k = 0; k < 2; k++) {
            if ((only_case >= 0 && c != only_case) || (only_count >= 0 && k != only_count)) continue;
            /* about 2e6 node updates per measurement */
            int frames =
                frames_total > 0 ? (int)frames_total : (int)(2e6 / ((double)counts[k] * ga_rig_node_count(a.rig)) + 1);
            ns[c][k] = measure(&a, (bench_case)c, counts[k], frames, reps);
        }
    const uint32_t nodes = ga_rig_node_count(a.rig);
    if (json) {
        printf("{\"benchmark\":\"mix\",\"cpu\":\"%s\",\"kernel\":\"%s\",\"asset\":\"real/pab/pab_character.glb\","
               "\"nodes\":%u,\"unit\":\"ns per node per frame (update + world matrices)\",\"results\":{",
               cpu, ga_rig_kernel_path(a.rig), nodes);
        for (int c = 0; c < CASE_COUNT; c++)
            printf("%s\"%s\":{\"instances_1\":%.3f,\"instances_1000\":%.3f}", c ? "," : "", case_keys[c], ns[c][0],
                   ns[c][1]);
        printf("},\"ratios\":{\"a_over_base_1\":%.3f,\"a_over_base_1000\":%.3f,\"c_over_a_1\":%.3f,\"c_over_a_1000\":%."
               "3f}}\n",
               ratio(ns[CASE_ONE][0], ns[CASE_BASE][0]), ratio(ns[CASE_ONE][1], ns[CASE_BASE][1]),
               ratio(ns[CASE_LAYERS][0], ns[CASE_ONE][0]), ratio(ns[CASE_LAYERS][1], ns[CASE_ONE][1]));
    } else {
        printf("bench_mix: Pab character, %u nodes; CPU %s; kernels %s\n", nodes, cpu, ga_rig_kernel_path(a.rig));
        printf("ns per node per frame (mixer update + ga_pose_world; median of %d)\n", reps);
        printf("  %-34s %12s %14s\n", "case", "1 instance", "1000 instances");
        for (int c = 0; c < CASE_COUNT; c++) printf("  %-34s %12.2f %14.2f\n", case_names[c], ns[c][0], ns[c][1]);
        printf("  (a) / base: %.3f (1), %.3f (1000);  (c) / (a): %.3f (1), %.3f (1000)\n",
               ratio(ns[CASE_ONE][0], ns[CASE_BASE][0]), ratio(ns[CASE_ONE][1], ns[CASE_BASE][1]),
               ratio(ns[CASE_LAYERS][0], ns[CASE_ONE][0]), ratio(ns[CASE_LAYERS][1], ns[CASE_ONE][1]));
    }
    free_assets(&a);
    return 0;
}
