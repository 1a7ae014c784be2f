/* Sampling benchmark: ns per node per sample for ga_sample alone and ga_sample + ga_pose_world,
 * sequential playback (1/60 s steps, wrapping at the clip end) and random times, with 1 instance and
 * with 1000 instances sharing one clip (each with its own pose, cursor and world matrices).
 *   bench_sample [--reps N] [--samples N] [--only TEXT] [--kernel PATH] [--threads N] [--seq-only] [--pointer]
 *   [--compact] [--json] [CORPUS_DIR]
 *   (CORPUS_DIR defaults to ../shared/corpus, relative to the current directory; --help explains)
 * Assets: the corpus' CesiumMan, pab run and the pab character's 15 s atlas clip (animation 0), a generated 67-node character-like rig
 * with a 60 s clip at 30 fps, and a generated 1000-node rig (10 s at 30 fps); every generated node
 * has LINEAR translation, rotation and scale tracks. --pointer adds the KHR_animation_pointer case
 * (bench_pointer_case): per node a material whose baseColorFactor and base colour texture offset
 * (KHR_texture_transform) are animated by pointer, reported as ns per property next to ns per node.
 * Prints a table; it is not a test. */
#include "gltfanim.h"
#include "bench_common.h"

#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { RANDOM_TIMES = 4096, MAX_REPEATS = 99, MANY = 1000 };

static const char usage[] =
    "usage: bench_sample [--reps N] [--samples N] [--only TEXT] [--kernel PATH] [--threads N] [--seq-only] [--pointer] "
    "[--compact] [--json] [CORPUS_DIR]\n"
    "  --reps N       median of N measurements per cell (default 5)\n"
    "  --samples N    node samples per measurement (default 3e6; small values for callgrind)\n"
    "  --only TEXT    only the assets whose label contains TEXT\n"
    "  --kernel PATH  auto (default), scalar, sse2, avx2 or avx512: the rigs' ga_runtime_options.kernel_path\n"
    "  --pointer      also the KHR_animation_pointer case: ns per property (material + texture transform per\n"
    "                 node) next to ns per node, on generated 67- and 1000-node rigs\n"
    "  --threads N    instead of the table: 1000 instances, seq + world, through ga_sample_world_batch on 1 and\n"
    "                 on N pthreads (disjoint instance ranges), wall time per frame, and the scaling\n"
    "  --seq-only     skip the random-time cells (they print 0): instruction counts of playback under callgrind\n"
    "  --compact      every cell also with the clip built with GA_CLIP_KEYS_COMPACT, right after the float one,\n"
    "                 and the ratio compact / float\n"
    "  --json         one JSON object on stdout (CPU model, kernel path, ns per node per cell) instead of the table\n"
    "  CORPUS_DIR     the shared corpus (default ../shared/corpus)\n";

/* Command-line settings (see usage). */
static int repeats = 5;
static double node_samples = 3e6;
static const char* only = NULL;
static unsigned kernel_path = GA_KERNEL_PATH_AUTO;
static int json_output = 0;
static int pointer_case = 0;
static int json_rows = 0;
static int seq_only = 0;     /* --seq-only: skip the random-time cells (they print 0) */
static int thread_count = 0; /* --threads: the batch scaling rows instead of the table */
static int compact_case = 0; /* --compact: every cell also with GA_CLIP_KEYS_COMPACT */

typedef struct instance {
    ga_pose pose;
    void* memory;
    uint32_t* cursor;
    float* world;
    float time;
} instance;

typedef struct bench_asset {
    const char* label;
    ga_document* doc;
    ga_rig* rig;
    ga_clip* clip;
    ga_clip* compact; /* --compact: the same animation with GA_CLIP_KEYS_COMPACT */
} bench_asset;

static double now_seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts); /* CPU time: the shared VM is often oversubscribed */
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static void print_error(void* user, const ga_diagnostic* d) {
    (void)user;
    if (d->severity == GA_SEVERITY_ERROR)
        fprintf(stderr, "  %s at %s: %s\n", d->code, d->pointer ? d->pointer : "", d->message);
}

/* Benchmarks measure sampling: validator-level findings (e.g. CesiumMan's old skin weights) are ignored. */
static ga_load_options bench_load_options(void) {
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.skip_validation = 1;
    options.diagnostic = print_error;
    return options;
}

/* ---- a generated rig as an in-memory GLB --------------------------------------------------- */

typedef struct growing {
    char* data;
    size_t size, capacity;
} growing;

static void grow_append(growing* g, const void* bytes, size_t n) {
    if (g->size + n > g->capacity) {
        size_t capacity = g->capacity ? g->capacity : 4096;
        while (capacity < g->size + n) capacity *= 2;
        char* data = (char*)realloc(g->data, capacity);
        if (!data) {
            fputs("out of memory\n", stderr);
            exit(1);
        }
        g->data = data;
        g->capacity = capacity;
    }
    memcpy(g->data + g->size, bytes, n);
    g->size += n;
}

static void grow_printf(growing* g, const char* format, ...) __attribute__((format(printf, 2, 3)));
static void grow_printf(growing* g, const char* format, ...) {
    char text[1024];
    va_list args;
    va_start(args, format);
    int n = vsnprintf(text, sizeof text, format, args);
    va_end(args);
    grow_append(g, text, (size_t)n);
}

/* Parent of node i in a character-like tree: a spine, then limbs as chains of 4 to 8 bones. */
static int generated_parent(int i) {
    if (i == 0) return -1;
    if (i < 6) return i - 1; /* hips -> spine -> neck -> head */
    int chain = (i - 6) % 6;
    return chain == 0 ? (i * 7) % 6 : i - 1; /* a new limb starts on a spine bone */
}

static void write_keys(growing* bin, int nodes, int keys) {
    for (int k = 0; k < keys; k++) {
        float t = (float)(k / 30.0);
        grow_append(bin, &t, sizeof t);
    }
    for (int n = 0; n < nodes; n++) { /* translations */
        for (int k = 0; k < keys; k++) {
            float v[3] = {sinf((float)k * 0.05f + (float)n), 0.1f * (float)n, cosf((float)k * 0.03f)};
            grow_append(bin, v, sizeof v);
        }
    }
    for (int n = 0; n < nodes; n++) { /* rotations: smooth, with a sign flip every 50 keys */
        for (int k = 0; k < keys; k++) {
            float a = 0.5f * sinf((float)k * 0.07f + (float)n), s = (k / 50) % 2 ? -1.0f : 1.0f;
            float q[4] = {s * sinf(a) * 0.6f, s * sinf(a) * 0.8f, 0.0f, s * cosf(a)};
            grow_append(bin, q, sizeof q);
        }
    }
    for (int n = 0; n < nodes; n++) { /* scales */
        for (int k = 0; k < keys; k++) {
            float v[3] = {1.0f + 0.1f * sinf((float)k * 0.02f), 1.0f, 1.0f};
            grow_append(bin, v, sizeof v);
        }
    }
}

static void write_json(growing* json, int nodes, int keys, size_t bin_size) {
    const size_t time_bytes = (size_t)keys * 4, vec3_bytes = (size_t)keys * 12, vec4_bytes = (size_t)keys * 16;
    grow_printf(json, "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":%zu}],\"bufferViews\":[",
                bin_size);
    grow_printf(json, "{\"buffer\":0,\"byteOffset\":0,\"byteLength\":%zu}", bin_size);
    grow_printf(json,
                "],\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":%d,\"type\":\"SCALAR\","
                "\"min\":[0],\"max\":[%.9g]}",
                keys, (double)(float)((keys - 1) / 30.0));
    size_t offset = time_bytes;
    const char* types[3] = {"VEC3", "VEC4", "VEC3"};
    const size_t sizes[3] = {vec3_bytes, vec4_bytes, vec3_bytes};
    for (int path = 0; path < 3; path++)
        for (int n = 0; n < nodes; n++, offset += sizes[path])
            grow_printf(json,
                        ",{\"bufferView\":0,\"byteOffset\":%zu,\"componentType\":5126,\"count\":%d,\"type\":\"%s\"}",
                        offset, keys, types[path]);
    grow_printf(json, "],\"nodes\":[");
    for (int n = 0; n < nodes; n++) {
        grow_printf(json, "%s{", n ? "," : "");
        int first = 1;
        for (int c = n + 1; c < nodes; c++)
            if (generated_parent(c) == n) {
                grow_printf(json, first ? "\"children\":[%d" : ",%d", c);
                first = 0;
            }
        grow_printf(json, first ? "}" : "]}");
    }
    grow_printf(json, "],\"scenes\":[{\"nodes\":[0]}],\"animations\":[{\"samplers\":[");
    for (int s = 0; s < 3 * nodes; s++) grow_printf(json, "%s{\"input\":0,\"output\":%d}", s ? "," : "", s + 1);
    grow_printf(json, "],\"channels\":[");
    const char* paths[3] = {"translation", "rotation", "scale"};
    for (int s = 0; s < 3 * nodes; s++)
        grow_printf(json, "%s{\"sampler\":%d,\"target\":{\"node\":%d,\"path\":\"%s\"}}", s ? "," : "", s, s % nodes,
                    paths[s / nodes]);
    grow_printf(json, "]}]}");
}

static void put_u32(growing* g, uint32_t v) { grow_append(g, &v, 4); }

static ga_document* generated_document(int nodes, double seconds) {
    int keys = (int)(seconds * 30.0) + 1;
    growing bin = {0}, json = {0}, glb = {0};
    write_keys(&bin, nodes, keys);
    write_json(&json, nodes, keys, bin.size);
    while (json.size % 4) grow_append(&json, " ", 1);
    while (bin.size % 4) grow_append(&bin, "", 1);
    put_u32(&glb, 0x46546C67u);
    put_u32(&glb, 2);
    put_u32(&glb, (uint32_t)(12 + 8 + json.size + 8 + bin.size));
    put_u32(&glb, (uint32_t)json.size);
    put_u32(&glb, 0x4E4F534Au);
    grow_append(&glb, json.data, json.size);
    put_u32(&glb, (uint32_t)bin.size);
    put_u32(&glb, 0x004E4942u);
    grow_append(&glb, bin.data, bin.size);
    free(bin.data);
    free(json.data);
    ga_document* doc = NULL;
    ga_load_options options = bench_load_options();
    options.skip_validation = 0;
    ga_result result = ga_load_memory(&options, glb.data, glb.size, NULL, &doc);
    if (result != GA_SUCCESS) fprintf(stderr, "generated rig: %s\n", ga_result_string(result));
    /* The GLB BIN chunk is referenced by the document: keep glb.data alive (leaked on purpose). */
    return doc;
}

/* ---- measurement ------------------------------------------------------------------------------ */

static int instance_init(instance* in, const bench_asset* a, float time) {
    size_t bytes = ga_pose_bytes(a->rig);
    in->memory = aligned_alloc(64, (bytes + 63u) & ~(size_t)63u);
    in->cursor = (uint32_t*)calloc(ga_clip_track_count(a->clip) + 1u, sizeof(uint32_t));
    in->world = (float*)aligned_alloc(64, 64 * (size_t)ga_rig_node_count(a->rig) + 64); /* one cache line per matrix */
    in->time = time;
    return in->memory && in->cursor && in->world && ga_pose_init(a->rig, in->memory, bytes, &in->pose) == GA_SUCCESS;
}

static void instance_free(instance* in) {
    free(in->memory);
    free(in->cursor);
    free(in->world);
}

typedef struct run_config {
    int random_times, with_world;
    const float* randoms;
} run_config;

/* One frame of one instance; returns nothing, advances the instance's time. */
static void step(const bench_asset* a, instance* in, const run_config* c, uint32_t frame, float duration) {
    float t = in->time;
    if (c->random_times) {
        t = c->randoms[frame % RANDOM_TIMES];
    } else {
        in->time += 1.0f / 60.0f;
        if (in->time > duration) in->time -= duration;
    }
    ga_sample(a->clip, t, in->cursor, &in->pose);
    if (c->with_world) ga_pose_world(a->rig, &in->pose, in->world);
}

/* Median over `repeats` of ns per node per sample. */
static double measure(const bench_asset* a, instance* instances, int count, const run_config* c) {
    const float duration = ga_clip_duration(a->clip);
    const double nodes = ga_rig_node_count(a->rig);
    const uint32_t frames = (uint32_t)fmax(2.0, node_samples / (nodes * count)); /* ~3 M node samples */
    double results[MAX_REPEATS];
    for (int r = 0; r < repeats; r++) {
        double start = now_seconds();
        for (uint32_t f = 0; f < frames; f++)
            for (int i = 0; i < count; i++) step(a, &instances[i], c, f * 131u + (uint32_t)i, duration);
        results[r] = (now_seconds() - start) * 1e9 / ((double)frames * count * nodes);
    }
    for (int i = 1; i < repeats; i++) /* insertion sort for the median */
        for (int j = i; j > 0 && results[j] < results[j - 1]; j--) {
            double x = results[j];
            results[j] = results[j - 1];
            results[j - 1] = x;
        }
    return results[repeats / 2];
}

static void bench_row(const bench_asset* a, const float* randoms) {
    static instance many[MANY];
    srand(5);
    const float duration = ga_clip_duration(a->clip);
    for (int i = 0; i < MANY; i++)
        if (!instance_init(&many[i], a, duration * (float)((double)rand() / RAND_MAX))) {
            fputs("out of memory\n", stderr);
            exit(1);
        }
    double v[8], w[8] = {0}; /* float clip, compact clip (--compact) */
    bench_asset compact = *a;
    compact.clip = a->compact;
    for (int m = 0; m < 4; m++) {
        if (seq_only && m >= 2) {
            v[m] = v[4 + m] = 0.0;
            continue;
        }
        run_config c = {m >= 2, m % 2, randoms};
        v[m] = measure(a, many, 1, &c);
        if (a->compact) w[m] = measure(&compact, many, 1, &c); /* interleaved with the float cells */
        v[4 + m] = measure(a, many, MANY, &c);
        if (a->compact) w[4 + m] = measure(&compact, many, MANY, &c);
    }
    if (json_output) {
        static const char* const cells[8] = {"1_seq",  "1_seq_world",  "1_rnd",  "1_rnd_world",
                                             "1k_seq", "1k_seq_world", "1k_rnd", "1k_rnd_world"};
        printf("%s\n    {\"asset\":", json_rows++ ? "," : "");
        bench_json_string(stdout, a->label);
        printf(",\"nodes\":%u,\"tracks\":%u,\"duration_s\":%.3f,\"ns_per_node\":{", ga_rig_node_count(a->rig),
               ga_clip_track_count(a->clip), (double)duration);
        for (int m = 0; m < 8; m++) printf("%s\"%s\":%.3f", m ? "," : "", cells[m], v[m]);
        if (a->compact) {
            printf("},\"compact_ns_per_node\":{");
            for (int m = 0; m < 8; m++) printf("%s\"%s\":%.3f", m ? "," : "", cells[m], w[m]);
            printf("},\"compact_ratio\":{");
            for (int m = 0; m < 8; m++) printf("%s\"%s\":%.3f", m ? "," : "", cells[m], v[m] > 0 ? w[m] / v[m] : 0.0);
        }
        printf("}}");
    } else {
        printf("| %-24s | %5u | %6u | %6.2f | %6.1f | %6.1f | %6.1f | %6.1f | %6.1f | %6.1f | %6.1f | %6.1f |\n",
               a->label, ga_rig_node_count(a->rig), ga_clip_track_count(a->clip), (double)duration, v[0], v[1], v[2],
               v[3], v[4], v[5], v[6], v[7]);
        if (a->compact) {
            printf("| %-24s | %5s | %6s | %6s | %6.1f | %6.1f | %6.1f | %6.1f | %6.1f | %6.1f | %6.1f | %6.1f |\n",
                   "  compact keys", "", "", "", w[0], w[1], w[2], w[3], w[4], w[5], w[6], w[7]);
            printf("| %-24s | %5s | %6s | %6s |", "  compact / float", "", "", "");
            for (int m = 0; m < 8; m++) printf(" %6.3f |", v[m] > 0 ? w[m] / v[m] : 0.0);
            printf("\n");
        }
    }
    fflush(stdout);
    for (int i = 0; i < MANY; i++) instance_free(&many[i]);
}

/* ---- --threads: ga_sample_world_batch over pthreads ---------------------------------------------- */

enum { MAX_THREADS = 64 };

typedef struct batch_job {
    const ga_sample_batch* batch;
    uint32_t first, end;
} batch_job;

static void* batch_job_run(void* argument) {
    const batch_job* j = (const batch_job*)argument;
    if (ga_sample_world_batch(j->batch, j->first, j->end) != GA_SUCCESS) abort();
    return NULL;
}

static double wall_seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* Median wall ns per node of frames of the whole batch (sequential playback) on `threads` threads
 * (1: the calling thread, no pthread). The threads are created per frame, as a simple job system
 * would hand out ranges; at 1000 x 68 nodes a frame is about a millisecond, so the creation cost is
 * part of what the scaling shows. */
static double measure_batch(const bench_asset* a, ga_sample_batch* batch, float* times, uint32_t threads) {
    const float duration = ga_clip_duration(a->clip);
    const double nodes = ga_rig_node_count(a->rig), count = batch->count;
    const uint32_t frames = (uint32_t)fmax(2.0, node_samples / (nodes * count));
    double results[MAX_REPEATS];
    for (int r = 0; r < repeats; r++) {
        const double start = wall_seconds();
        for (uint32_t f = 0; f < frames; f++) {
            for (uint32_t i = 0; i < batch->count; i++) {
                times[i] += 1.0f / 60.0f;
                if (times[i] > duration) times[i] -= duration;
            }
            if (threads == 1) {
                if (ga_sample_world_batch(batch, 0, batch->count) != GA_SUCCESS) abort();
                continue;
            }
            pthread_t ids[MAX_THREADS];
            batch_job jobs[MAX_THREADS];
            for (uint32_t t = 0; t < threads; t++) {
                jobs[t].batch = batch;
                jobs[t].first = (uint32_t)((uint64_t)batch->count * t / threads);
                jobs[t].end = (uint32_t)((uint64_t)batch->count * (t + 1) / threads);
                if (pthread_create(&ids[t], NULL, batch_job_run, &jobs[t]) != 0) abort();
            }
            for (uint32_t t = 0; t < threads; t++) pthread_join(ids[t], NULL);
        }
        results[r] = (wall_seconds() - start) * 1e9 / ((double)frames * count * nodes);
    }
    for (int i = 1; i < repeats; i++)
        for (int j = i; j > 0 && results[j] < results[j - 1]; j--) {
            double x = results[j];
            results[j] = results[j - 1];
            results[j - 1] = x;
        }
    return results[repeats / 2];
}

static void bench_threads_row(const bench_asset* a) {
    static ga_pose poses[MANY];
    static float times[MANY];
    static void* memory[MANY];
    const size_t bytes = ga_pose_bytes(a->rig), matrices = 16 * (size_t)ga_rig_node_count(a->rig);
    const size_t tracks = ga_clip_track_count(a->clip);
    uint32_t* cursors = (uint32_t*)calloc(tracks * MANY + 1, sizeof(uint32_t));
    float* worlds = (float*)aligned_alloc(64, sizeof(float) * matrices * MANY);
    if (!cursors || !worlds) abort();
    srand(5);
    const float duration = ga_clip_duration(a->clip);
    for (int i = 0; i < MANY; i++) {
        memory[i] = aligned_alloc(64, (bytes + 63u) & ~(size_t)63u);
        if (!memory[i] || ga_pose_init(a->rig, memory[i], bytes, &poses[i]) != GA_SUCCESS) abort();
        times[i] = duration * (float)((double)rand() / RAND_MAX);
    }
    ga_sample_batch batch;
    memset(&batch, 0, sizeof batch);
    batch.clip = a->clip;
    batch.count = MANY;
    batch.times = times;
    batch.cursors = cursors;
    batch.poses = poses;
    batch.worlds = worlds;
    const double one = measure_batch(a, &batch, times, 1);
    const double many = measure_batch(a, &batch, times, (uint32_t)thread_count);
    if (json_output) {
        printf("%s\n    {\"asset\":", json_rows++ ? "," : "");
        bench_json_string(stdout, a->label);
        printf(
            ",\"nodes\":%u,\"instances\":%d,\"threads\":%d,\"wall_ns_per_node\":{\"1_thread\":%.3f,\"n_threads\":%.3f},"
            "\"scaling\":%.3f}",
            ga_rig_node_count(a->rig), MANY, thread_count, one, many, one / many);
    } else {
        printf("| %-24s | %5u | %8.2f | %8.2f | %6.2fx |\n", a->label, ga_rig_node_count(a->rig), one, many,
               one / many);
    }
    fflush(stdout);
    for (int i = 0; i < MANY; i++) free(memory[i]);
    free(cursors);
    free(worlds);
}

static int asset_open(bench_asset* a, const char* label, ga_document* doc) {
    memset(a, 0, sizeof *a);
    a->label = label;
    a->doc = doc;
    ga_runtime_options options;
    memset(&options, 0, sizeof options);
    options.kernel_path = kernel_path;
    if (!doc || ga_rig_create(doc, &options, &a->rig) != GA_SUCCESS || doc->animation_count == 0 ||
        ga_clip_create(doc, a->rig, 0, NULL, &a->clip) != GA_SUCCESS) {
        fprintf(stderr, "skipping %s\n", label);
        return 0;
    }
    options.clip_keys = GA_CLIP_KEYS_COMPACT;
    if (compact_case && ga_clip_create(doc, a->rig, 0, &options, &a->compact) != GA_SUCCESS) {
        fprintf(stderr, "skipping %s (no compact clip)\n", label);
        return 0;
    }
    return 1;
}

static void asset_close(bench_asset* a) {
    ga_clip_free(a->compact);
    ga_clip_free(a->clip);
    ga_rig_free(a->rig);
    ga_document_free(a->doc);
}

static void run_asset(const char* label, ga_document* (*open)(const char*, const char*), const char* corpus,
                      const char* what, float* randoms) {
    if (only && !strstr(label, only)) return;
    ga_document* doc = open(corpus, what);
    bench_asset a;
    if (asset_open(&a, label, doc)) {
        float duration = ga_clip_duration(a.clip);
        for (int i = 0; i < RANDOM_TIMES; i++) randoms[i] = duration * (float)((double)rand() / RAND_MAX);
        if (thread_count) bench_threads_row(&a);
        else bench_row(&a, randoms);
    }
    asset_close(&a);
}

static ga_document* corpus_document(const char* corpus, const char* relative) {
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", corpus, relative);
    ga_document* doc = NULL;
    ga_load_options options = bench_load_options();
    if (ga_load_file(&options, path, &doc) != GA_SUCCESS) fprintf(stderr, "cannot load %s\n", path);
    return doc;
}

/* "NODES SECONDS" -> a generated rig. */
static ga_document* generated_open(const char* corpus, const char* what) {
    (void)corpus;
    int nodes = 0;
    double seconds = 0.0;
    if (sscanf(what, "%d %lf", &nodes, &seconds) != 2) return NULL;
    return generated_document(nodes, seconds);
}

/* ---- KHR_animation_pointer: ns per property ------------------------------------------------ */

/* The generated rig of generated_document, plus one material per node with a transformed base colour
 * texture, and two animations over the same key times: 0 the nodes' TRS, 1 per node the material's
 * baseColorFactor (VEC4) and texture offset (VEC2) by pointer. */
static ga_document* pointer_document(int nodes, double seconds) {
    const int keys = (int)(seconds * 30.0) + 1;
    growing bin = {0}, json = {0};
    write_keys(&bin, nodes, keys);
    const size_t colors_at = bin.size;
    for (int n = 0; n < nodes; n++)
        for (int k = 0; k < keys; k++) {
            const float c[4] = {0.5f + 0.5f * sinf((float)k * 0.05f + (float)n), 0.5f, 0.25f, 1.0f};
            grow_append(&bin, c, sizeof c);
        }
    const size_t offsets_at = bin.size;
    for (int n = 0; n < nodes; n++)
        for (int k = 0; k < keys; k++) {
            const float o[2] = {(float)k / (float)keys, 0.1f * (float)n};
            grow_append(&bin, o, sizeof o);
        }
    write_json(&json, nodes, keys, bin.size);
    json.size -= 4;                 /* reopen the animations array: drop the closing "]}]}" */
    for (int n = 0; n < nodes; n++) /* accessors 1 + 3N + n: colours; 1 + 4N + n: offsets */
        grow_printf(&json, "%s{\"input\":0,\"output\":%d},{\"input\":0,\"output\":%d}", n ? "," : "]},{\"samplers\":[",
                    1 + 3 * nodes + n, 1 + 4 * nodes + n);
    grow_printf(&json, "],\"channels\":[");
    for (int n = 0; n < nodes; n++)
        grow_printf(
            &json,
            "%s{\"sampler\":%d,\"target\":{\"path\":\"pointer\",\"extensions\":{\"KHR_animation_pointer\":"
            "{\"pointer\":\"/materials/%d/pbrMetallicRoughness/baseColorFactor\"}}}},{\"sampler\":%d,\"target\":"
            "{\"path\":\"pointer\",\"extensions\":{\"KHR_animation_pointer\":{\"pointer\":\"/materials/%d/"
            "pbrMetallicRoughness/baseColorTexture/extensions/KHR_texture_transform/offset\"}}}}",
            n ? "," : "", 2 * n, n, 2 * n + 1, n);
    grow_printf(&json, "]}]");
    /* accessors of the property keys, textures and materials: appended as JSON members after the
       animations (object members may come in any order) */
    grow_printf(&json, ",\"extensionsUsed\":[\"KHR_animation_pointer\",\"KHR_texture_transform\"],\"textures\":[{}],"
                       "\"materials\":[");
    for (int n = 0; n < nodes; n++)
        grow_printf(&json,
                    "%s{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0,\"extensions\":"
                    "{\"KHR_texture_transform\":{}}}}}",
                    n ? "," : "");
    grow_printf(&json, "]}");
    /* the property accessors must follow the node accessors: splice them into "accessors" */
    growing accessors = {0};
    for (int n = 0; n < nodes; n++)
        grow_printf(&accessors,
                    ",{\"bufferView\":0,\"byteOffset\":%zu,\"componentType\":5126,\"count\":%d,\"type\":\"VEC4\"}",
                    colors_at + (size_t)n * (size_t)keys * 16, keys);
    for (int n = 0; n < nodes; n++)
        grow_printf(&accessors,
                    ",{\"bufferView\":0,\"byteOffset\":%zu,\"componentType\":5126,\"count\":%d,\"type\":\"VEC2\"}",
                    offsets_at + (size_t)n * (size_t)keys * 8, keys);
    grow_append(&json, "", 1); /* NUL for strstr */
    const char* end_of_accessors = strstr(json.data, "],\"nodes\":[");
    growing text = {0};
    grow_append(&text, json.data, (size_t)(end_of_accessors - json.data));
    grow_append(&text, accessors.data, accessors.size);
    grow_append(&text, end_of_accessors, strlen(end_of_accessors));
    free(accessors.data);
    free(json.data);
    /* a GLB around it, as generated_document */
    growing glb = {0};
    while (text.size % 4) grow_append(&text, " ", 1);
    while (bin.size % 4) grow_append(&bin, "", 1);
    put_u32(&glb, 0x46546C67u);
    put_u32(&glb, 2);
    put_u32(&glb, (uint32_t)(12 + 8 + text.size + 8 + bin.size));
    put_u32(&glb, (uint32_t)text.size);
    put_u32(&glb, 0x4E4F534Au);
    grow_append(&glb, text.data, text.size);
    put_u32(&glb, (uint32_t)bin.size);
    put_u32(&glb, 0x004E4942u);
    grow_append(&glb, bin.data, bin.size);
    free(bin.data);
    free(text.data);
    ga_document* doc = NULL;
    ga_load_options options = bench_load_options();
    ga_result result = ga_load_memory(&options, glb.data, glb.size, NULL, &doc);
    if (result != GA_SUCCESS) fprintf(stderr, "generated pointer rig: %s\n", ga_result_string(result));
    return doc; /* glb.data stays referenced by the document (leaked on purpose) */
}

/* Median ns per sample of ga_sample_ex over `clip`, sequential 1/60 s steps, `count` instances. Only
 * the clip's targets are written (GA_SAMPLE_TARGETS_ONLY), so the properties clip is not charged for
 * copying the nodes' rest pose. */
/* noinline: callgrind can count it alone (--toggle-collect=pointer_measure --dump-after=pointer_measure) */
static __attribute__((noinline)) double pointer_measure(const ga_rig* rig, const ga_clip* clip, instance* instances,
                                                        int count) {
    const float duration = ga_clip_duration(clip);
    const double floats = (double)ga_clip_track_count(clip) + 1.0;
    const uint32_t frames = (uint32_t)fmax(2.0, node_samples / (floats * count));
    double results[MAX_REPEATS];
    (void)rig;
    for (int r = 0; r < repeats; r++) {
        for (int i = 0; i < count; i++) memset(instances[i].cursor, 0, (ga_clip_track_count(clip) + 1u) * 4u);
        const double start = now_seconds();
        for (uint32_t f = 0; f < frames; f++)
            for (int i = 0; i < count; i++) {
                instance* in = &instances[i];
                in->time += 1.0f / 60.0f;
                if (in->time > duration) in->time -= duration;
                ga_sample_ex(clip, in->time, in->cursor, GA_SAMPLE_TARGETS_ONLY, &in->pose);
            }
        results[r] = (now_seconds() - start) * 1e9 / ((double)frames * count);
    }
    for (int i = 1; i < repeats; i++)
        for (int j = i; j > 0 && results[j] < results[j - 1]; j--) {
            const double x = results[j];
            results[j] = results[j - 1];
            results[j - 1] = x;
        }
    return results[repeats / 2];
}

/* One row: the TRS clip (ns per node), the properties clip (ns per property), 1 and 1000 instances. */
static void bench_pointer_case(int nodes, double seconds) {
    char label[64];
    snprintf(label, sizeof label, "pointer %d nodes, %g s", nodes, seconds);
    if (only && !strstr(label, only)) return;
    ga_document* doc = pointer_document(nodes, seconds);
    ga_rig* rig = NULL;
    ga_clip* clips[2] = {NULL, NULL};
    ga_runtime_options options;
    memset(&options, 0, sizeof options);
    options.kernel_path = kernel_path;
    if (!doc || ga_rig_create(doc, &options, &rig) != GA_SUCCESS || doc->animation_count < 2 ||
        ga_clip_create(doc, rig, 0, NULL, &clips[0]) != GA_SUCCESS ||
        ga_clip_create(doc, rig, 1, NULL, &clips[1]) != GA_SUCCESS ||
        ga_clip_track_count(clips[1]) != 2u * (uint32_t)nodes) {
        fprintf(stderr, "skipping %s\n", label);
    } else {
        static instance many[MANY];
        double ns[2][2]; /* [clip][1 or 1000 instances] */
        bench_asset a = {label, doc, rig, clips[1], NULL};
        for (int c = 0; c < 2; c++) {
            a.clip = clips[c];
            for (int i = 0; i < MANY; i++)
                if (!instance_init(&many[i], &a, ga_clip_duration(clips[c]) * (float)i / MANY)) {
                    fputs("out of memory\n", stderr);
                    exit(1);
                }
            ns[c][0] = pointer_measure(rig, clips[c], many, 1);
            ns[c][1] = pointer_measure(rig, clips[c], many, MANY);
            for (int i = 0; i < MANY; i++) instance_free(&many[i]);
        }
        const double properties = 2.0 * nodes;
        if (json_output) {
            printf("%s\n    {\"asset\":", json_rows++ ? "," : "");
            bench_json_string(stdout, label);
            printf(",\"nodes\":%d,\"properties\":%.0f,\"ns_per_node\":{\"1_seq\":%.3f,\"1k_seq\":%.3f},"
                   "\"ns_per_property\":{\"1_seq\":%.3f,\"1k_seq\":%.3f}}",
                   nodes, properties, ns[0][0] / nodes, ns[0][1] / nodes, ns[1][0] / properties, ns[1][1] / properties);
        } else {
            printf("| %-26s | %5d | %10.0f | %11.2f | %11.2f | %15.2f | %15.2f |\n", label, nodes, properties,
                   ns[0][0] / nodes, ns[0][1] / nodes, ns[1][0] / properties, ns[1][1] / properties);
        }
        fflush(stdout);
    }
    ga_clip_free(clips[0]);
    ga_clip_free(clips[1]);
    ga_rig_free(rig);
    ga_document_free(doc);
}

static void bench_pointer_rows(void) {
    if (!json_output)
        printf(
            "\nKHR_animation_pointer: ga_sample_ex (GA_SAMPLE_TARGETS_ONLY) ns per node (TRS clip) and per property\n"
            "(clip of a baseColorFactor and a KHR_texture_transform offset per node, LINEAR), sequential playback,\n"
            "1 and 1000 instances\n\n"
            "| %-26s | %5s | %10s | %11s | %11s | %15s | %15s |\n"
            "|----------------------------|-------|------------|-------------|-------------|-----------------|"
            "-----------------|\n",
            "asset", "nodes", "properties", "1 ns/node", "1k ns/node", "1 ns/property", "1k ns/property");
    bench_pointer_case(67, 60.0);
    bench_pointer_case(1000, 10.0);
}

int main(int argc, char** argv) {
    const char* corpus = "../shared/corpus";
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--reps") && i + 1 < argc) {
            repeats = atoi(argv[++i]);
            if (repeats < 1) repeats = 1;
            if (repeats > MAX_REPEATS) repeats = MAX_REPEATS;
        } else if (!strcmp(argv[i], "--samples") && i + 1 < argc) {
            node_samples = atof(argv[++i]);
        } else if (!strcmp(argv[i], "--only") && i + 1 < argc) {
            only = argv[++i];
        } else if (!strcmp(argv[i], "--kernel") && i + 1 < argc) {
            const int path = bench_kernel_path(argv[++i]);
            if (path < 0) {
                fprintf(stderr, "unknown kernel path '%s'\n%s", argv[i], usage);
                return 2;
            }
            kernel_path = (unsigned)path;
        } else if (!strcmp(argv[i], "--threads") && i + 1 < argc) {
            thread_count = atoi(argv[++i]);
            if (thread_count < 1) thread_count = 1;
            if (thread_count > MAX_THREADS) thread_count = MAX_THREADS;
        } else if (!strcmp(argv[i], "--seq-only")) {
            seq_only = 1;
        } else if (!strcmp(argv[i], "--json")) {
            json_output = 1;
        } else if (!strcmp(argv[i], "--pointer")) {
            pointer_case = 1;
        } else if (!strcmp(argv[i], "--compact")) {
            compact_case = 1;
        } else if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            fputs(usage, stdout);
            return 0;
        } else if (argv[i][0] == '-') {
            fprintf(stderr, "unknown option '%s'\n%s", argv[i], usage);
            return 2;
        } else {
            corpus = argv[i];
        }
    }
    const char* path_name = bench_kernel_path_name(kernel_path);
    if (!strcmp(path_name, "unsupported")) {
        fprintf(stderr, "kernel path %u is not available in this build or on this CPU\n", kernel_path);
        return 1;
    }
    static float randoms[RANDOM_TIMES];
    if (json_output) {
        printf("{");
        bench_json_header(stdout, "sample", path_name);
        printf(",\"reps\":%d,\"node_samples\":%.0f,\"clock\":\"%s\",\"rows\":[", repeats, node_samples,
               thread_count ? "wall" : "thread_cpu");
    } else {
        char cpu[256];
        bench_cpu_model(cpu, sizeof cpu);
        printf("gltfanim %s: ns per node per sample (median of %d), %s, %s, kernel path %s\n\n", ga_version(), repeats,
               thread_count ? "pthreads" : "1 core", cpu, path_name);
        if (thread_count) {
            printf("ga_sample_world_batch, %d instances, seq + world, wall ns per node per sample:\n\n", MANY);
            printf("| %-24s | %5s | %8s | %8s | %7s |\n|---|---|---|---|---|\n", "asset", "nodes", "1 thread",
                   thread_count == 1 ? "1 thread" : "threads", "scaling");
        } else {
            printf("| %-24s | %5s | %6s | %6s | %6s | %6s | %6s | %6s | %6s | %6s | %6s | %6s |\n", "asset", "nodes",
                   "tracks", "dur s", "1 seq", "1 seq+w", "1 rnd", "1 rnd+w", "1k seq", "1k sq+w", "1k rnd", "1k rd+w");
            printf("|%s|\n",
                   "--------------------------|-------|--------|--------|--------|--------|--------|--------|----"
                   "----|--------|--------|--------");
        }
    }
    run_asset("cesium_man (corpus)", corpus_document, corpus, "real/ozz_cesium_man/cesium_man.gltf", randoms);
    run_asset("pab_run (corpus)", corpus_document, corpus, "real/pab/pab_run.glb", randoms);
    run_asset("pab_character atlas 15 s", corpus_document, corpus, "real/pab/pab_character.glb", randoms);
    run_asset("generated 67 nodes, 60 s", generated_open, corpus, "67 60", randoms);
    run_asset("generated 1000 nodes, 10 s", generated_open, corpus, "1000 10", randoms);
    if (pointer_case) bench_pointer_rows();
    if (json_output) {
        printf("\n]}\n");
    } else if (!thread_count) {
        printf("\nseq: t += 1/60 s with a per-instance cursor; rnd: uniform random times; +w: with ga_pose_world.\n"
               "1k: 1000 instances sharing the clip, each with its own pose, cursor and world matrices.\n");
    }
    return 0;
}
