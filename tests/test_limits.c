/* Resource limits and hostile-input robustness (reliability goals R6, R7, R10, R13):
 *   chain_*         a 10^6-node parent chain loads, rigs, samples and gives exact world matrices
 *                   (everything iterative: tests/limits.sh reruns these under `ulimit -s 256`)
 *   deep_json       10^6 nested arrays in extras fail cleanly with LIMIT_JSON_DEPTH
 *   peak_memory_*   a counting allocator: peak <= 8 x input bytes + 1 MiB on the shared corpus and
 *                   on generated hostile inputs; the worst ratio is printed
 *   fault_*         the Nth allocation fails, for every N until the operation succeeds: each attempt
 *                   returns a clean error and leaves no live allocation
 *   path_policy     URIs escaping the asset folder are refused before any file is opened
 *   fuzz_regression inputs found by fuzzing (fuzz/fuzz_load.c), rebuilt here by code
 * Usage: test_limits [CMOCKA_TEST_FILTER]   e.g. test_limits 'chain*' */
#include "test_support.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- counting / failing allocator -------------------------------------------------------------- */

typedef struct counting {
    size_t live_bytes, peak_bytes, live_blocks;
    uint64_t calls;     /* allocation calls so far */
    uint64_t fail_at;   /* 1-based call number that returns NULL; 0 = never */
    uint64_t failures;  /* NULLs returned */
    size_t failed_size; /* size of the refused request */
} counting;

#define COUNT_HEADER 16u /* keeps the 16-byte alignment the allocator contract asks for */

static void* counting_alloc(void* user, size_t size) {
    counting* c = (counting*)user;
    c->calls++;
    if (c->fail_at && c->calls == c->fail_at) {
        c->failures++;
        c->failed_size = size;
        return NULL;
    }
    if (size > SIZE_MAX - COUNT_HEADER) return NULL;
    unsigned char* p = (unsigned char*)malloc(size + COUNT_HEADER);
    if (!p) return NULL;
    memcpy(p, &size, sizeof size);
    c->live_bytes += size;
    c->live_blocks++;
    if (c->live_bytes > c->peak_bytes) c->peak_bytes = c->live_bytes;
    return p + COUNT_HEADER;
}

static void counting_free(void* user, void* ptr) {
    counting* c = (counting*)user;
    if (!ptr) return;
    unsigned char* p = (unsigned char*)ptr - COUNT_HEADER;
    size_t size;
    memcpy(&size, p, sizeof size);
    assert_true(c->live_blocks > 0 && c->live_bytes >= size);
    c->live_bytes -= size;
    c->live_blocks--;
    free(p);
}

static ga_allocator counting_allocator(counting* c) {
    ga_allocator a;
    a.alloc = counting_alloc;
    a.free = counting_free;
    a.user = c;
    return a;
}

/* ---- helpers ----------------------------------------------------------------------------------- */

/* A growable string. */
typedef struct text {
    char* data;
    size_t length, capacity;
} text;

static void text_reserve(text* t, size_t extra) {
    if (t->length + extra + 1 <= t->capacity) return;
    size_t capacity = t->capacity ? t->capacity : 4096;
    while (capacity < t->length + extra + 1) capacity *= 2;
    char* data = (char*)realloc(t->data, capacity);
    assert_non_null(data);
    t->data = data;
    t->capacity = capacity;
}

static void text_add(text* t, const char* s) {
    size_t n = strlen(s);
    text_reserve(t, n);
    memcpy(t->data + t->length, s, n + 1);
    t->length += n;
}

static void text_addf(text* t, const char* format, ...) {
    char buffer[512];
    va_list args;
    va_start(args, format);
    int n = vsnprintf(buffer, sizeof buffer, format, args);
    va_end(args);
    assert_true(n >= 0 && (size_t)n < sizeof buffer);
    text_add(t, buffer);
}

static void text_repeat(text* t, const char* s, size_t times) {
    size_t n = strlen(s);
    text_reserve(t, n * times);
    for (size_t i = 0; i < times; i++) memcpy(t->data + t->length + i * n, s, n);
    t->length += n * times;
    t->data[t->length] = '\0';
}

static void put_f32(unsigned char* p, float f) { memcpy(p, &f, 4); }

/* The node chain: node i has child i + 1 and translation (1, 0, 0); an animation moves the deepest
 * node from (0, 0, 0) at t = 0 to (4, 2, 0) at t = 1. */
static char* chain_json(uint32_t nodes) {
    unsigned char bin[32];
    put_f32(bin + 0, 0.0f);
    put_f32(bin + 4, 1.0f);
    const float values[6] = {0, 0, 0, 4, 2, 0};
    for (int i = 0; i < 6; i++) put_f32(bin + 8 + 4 * i, values[i]);
    char* uri = ts_data_uri(bin, sizeof bin);
    text t = {0};
    text_addf(&t,
              "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],"
              "\"buffers\":[{\"byteLength\":32,\"uri\":\"%s\"}],",
              uri);
    text_add(&t, "\"bufferViews\":[{\"buffer\":0,\"byteLength\":8},{\"buffer\":0,\"byteOffset\":8,\"byteLength\":24}],"
                 "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":2,\"type\":\"SCALAR\",\"min\":[0],"
                 "\"max\":[1]},"
                 "{\"bufferView\":1,\"componentType\":5126,\"count\":2,\"type\":\"VEC3\"}],");
    text_addf(&t,
              "\"animations\":[{\"channels\":[{\"sampler\":0,\"target\":{\"node\":%u,\"path\":\"translation\"}}],"
              "\"samplers\":[{\"input\":0,\"output\":1}]}],\"nodes\":[",
              nodes - 1);
    for (uint32_t i = 0; i < nodes; i++) {
        if (i + 1 < nodes) text_addf(&t, "{\"translation\":[1,0,0],\"children\":[%u]},", i + 1);
        else text_add(&t, "{\"translation\":[1,0,0]}]}");
    }
    free(uri);
    return t.data;
}

/* GA_TEST_QUICK=1 (set by the valgrind job of .ci/run) shrinks the big generated inputs 50x / 10x. */
static int quick_mode(void) {
    const char* env = getenv("GA_TEST_QUICK");
    return env && *env && strcmp(env, "0") != 0;
}

static void chain_million_nodes(void** state) {
    (void)state;
    const uint32_t CHAIN_NODES = quick_mode() ? 20000u : 1000000u;
    char* json = chain_json(CHAIN_NODES);
    ts_diags* diags = (ts_diags*)calloc(1, sizeof *diags);
    ga_document* doc = NULL;
    ga_result r = ts_load_json(json, diags, &doc);
    if (r != GA_SUCCESS) ts_print(diags);
    assert_int_equal(r, GA_SUCCESS);
    assert_int_equal(doc->node_count, CHAIN_NODES);
    assert_int_equal(doc->nodes[CHAIN_NODES - 1].parent, (int32_t)(CHAIN_NODES - 2));

    ga_rig* rig = NULL;
    assert_int_equal(ga_rig_create(doc, NULL, &rig), GA_SUCCESS);
    assert_int_equal(ga_rig_node_count(rig), CHAIN_NODES);
    ga_clip* clip = NULL;
    assert_int_equal(ga_clip_create(doc, rig, 0, NULL, &clip), GA_SUCCESS);
    assert_int_equal(ga_clip_track_count(clip), 1);

    size_t bytes = ga_pose_bytes(rig);
    void* memory = aligned_alloc(16, (bytes + 15) & ~(size_t)15);
    float* world = (float*)malloc(sizeof(float) * 16 * (size_t)CHAIN_NODES);
    assert_non_null(memory);
    assert_non_null(world);
    ga_pose pose;
    assert_int_equal(ga_pose_init(rig, memory, bytes, &pose), GA_SUCCESS);
    int32_t deepest = ga_rig_node_slot(rig, CHAIN_NODES - 1);
    assert_true(deepest >= 0);

    uint32_t cursor[1] = {0};
    const float times[3] = {0.0f, 0.5f, 1.0f};
    for (int k = 0; k < 3; k++) {
        ga_sample(clip, times[k], cursor, &pose);
        ga_pose_world(rig, &pose, world);
        const float* m = world + 16 * (size_t)deepest;
        /* Every ancestor adds exactly 1 to x (integers below 2^24 are exact in float). */
        float expect_x = (float)(CHAIN_NODES - 1) + 4.0f * times[k];
        float expect_y = 2.0f * times[k];
        assert_float_equal(m[12], expect_x, 0.0);
        assert_float_equal(m[13], expect_y, 0.0);
        assert_float_equal(m[14], 0.0f, 0.0);
        assert_float_equal(m[0], 1.0f, 0.0);
        assert_float_equal(m[15], 1.0f, 0.0);
        /* The root is unaffected. */
        const float* root = world + 16 * (size_t)ga_rig_node_slot(rig, 0);
        assert_float_equal(root[12], 1.0f, 0.0);
    }
    free(world);
    free(memory);
    ga_clip_free(clip);
    ga_rig_free(rig);
    ga_document_free(doc);
    free(diags);
    free(json);
}

/* 10^6 nested arrays inside "extras": refused with LIMIT_JSON_DEPTH, nothing allocated survives. */
static char* deep_json(size_t depth) {
    text t = {0};
    text_add(&t, "{\"asset\":{\"version\":\"2.0\"},\"extras\":");
    text_repeat(&t, "[", depth);
    text_repeat(&t, "]", depth);
    text_add(&t, "}");
    return t.data;
}

static void deep_json_depth_limit(void** state) {
    (void)state;
    char* json = deep_json(1000000);
    counting c = {0};
    ts_diags* diags = (ts_diags*)calloc(1, sizeof *diags);
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.allocator = counting_allocator(&c);
    options.diagnostic = ts_collect;
    options.diagnostic_user = diags;
    ga_document* doc = (ga_document*)(uintptr_t)1;
    ga_result r = ga_load_memory(&options, json, strlen(json), NULL, &doc);
    assert_true(r == GA_ERROR_LIMIT_EXCEEDED || r == GA_ERROR_INVALID_JSON);
    assert_null(doc);
    assert_true(ts_has(diags, "LIMIT_JSON_DEPTH"));
    assert_int_equal(c.live_blocks, 0);
    /* Just inside the (default 512) limit loads. */
    free(json);
    json = deep_json(500);
    r = ga_load_memory(&options, json, strlen(json), NULL, &doc);
    assert_int_equal(r, GA_SUCCESS);
    ga_document_free(doc);
    assert_int_equal(c.live_blocks, 0);
    free(json);
    free(diags);
}

/* ---- peak memory --------------------------------------------------------------------------------- */

typedef struct peak_stats {
    double worst_ratio;
    char worst_name[512];
    size_t files, loaded;
    size_t failures;      /* inputs over the bound */
    size_t known;         /* inputs over the 8x bound but under their documented known_ceiling */
    double known_ceiling; /* 0: the 8x bound is strict; else the accepted (peak - 1 MiB) / input ratio */
} peak_stats;

static const size_t PEAK_SLACK = (size_t)1 << 20;

/* Peak over load + rig + every clip, all through one counting allocator. */
static void peak_check(peak_stats* stats, const char* name, const char* path, const void* data, size_t size) {
    counting c = {0};
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.allocator = counting_allocator(&c);
    ga_runtime_options runtime;
    memset(&runtime, 0, sizeof runtime);
    runtime.allocator = options.allocator;
    ga_document* doc = NULL;
    ga_result r = path ? ga_load_file(&options, path, &doc) : ga_load_memory(&options, data, size, NULL, &doc);
    size_t input = size;
    size_t load_peak = c.peak_bytes;
    if (r == GA_SUCCESS) {
        stats->loaded++;
        /* External files count as input (R6: + the external bytes loaded). */
        for (uint32_t b = 0; b < doc->buffer_count; b++) {
            const ga_buffer* buffer = &doc->buffers[b];
            if (buffer->data && buffer->uri.length && strncmp(buffer->uri.data, "data:", 5) != 0)
                input += (size_t)buffer->byte_length;
        }
        ga_rig* rig = NULL;
        if (ga_rig_create(doc, &runtime, &rig) == GA_SUCCESS) {
            for (uint32_t a = 0; a < doc->animation_count; a++) {
                ga_clip* clip = NULL;
                if (ga_clip_create(doc, rig, a, &runtime, &clip) == GA_SUCCESS) ga_clip_free(clip);
            }
            ga_rig_free(rig);
        }
        ga_document_free(doc);
    }
    assert_int_equal(c.live_blocks, 0);
    stats->files++;
    double bound = 8.0 * (double)input + (double)PEAK_SLACK;
    double ratio = (double)c.peak_bytes / (double)(input ? input : 1);
    /* The worst ratio among inputs large enough for the 1 MiB slack not to dominate. */
    double effective =
        (double)(c.peak_bytes > PEAK_SLACK ? c.peak_bytes - PEAK_SLACK : 0) / (double)(input ? input : 1);
    if ((double)c.peak_bytes > bound) {
        bool known = stats->known_ceiling > 0 && effective <= stats->known_ceiling;
        if (known) stats->known++;
        else stats->failures++;
        printf("%s: %s: peak %zu bytes (load alone %zu), input %zu bytes (%.1fx), 8x bound %.0f\n",
               known ? "KNOWN R6 DEVIATION (over 8x, under the documented ceiling)" : "OVER BOUND", name, c.peak_bytes,
               load_peak, input, ratio, bound);
    }
    if (effective > stats->worst_ratio) {
        stats->worst_ratio = effective;
        snprintf(stats->worst_name, sizeof stats->worst_name, "%s (peak %zu, input %zu)", name, c.peak_bytes, input);
    }
}

static int has_suffix(const char* s, const char* suffix) {
    size_t n = strlen(s), m = strlen(suffix);
    return n >= m && strcmp(s + n - m, suffix) == 0;
}

/* Recursively (the corpus is shallow) visits every .gltf / .glb file. */
static void peak_walk(peak_stats* stats, const char* dir) {
    DIR* d = opendir(dir);
    if (!d) return;
    struct dirent* e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.') continue;
        char* path = ts_format("%s/%s", dir, e->d_name);
        struct stat st;
        if (stat(path, &st) == 0) {
            if (S_ISDIR(st.st_mode)) peak_walk(stats, path);
            else if (S_ISREG(st.st_mode) && (has_suffix(path, ".gltf") || has_suffix(path, ".glb")))
                peak_check(stats, path, path, NULL, (size_t)st.st_size);
        }
        free(path);
    }
    closedir(d);
}

static void peak_memory_corpus(void** state) {
    (void)state;
    if (!ts_corpus_available()) {
        printf("SKIP: corpus not found at %s\n", ts_corpus_dir());
        skip();
    }
    peak_stats stats;
    memset(&stats, 0, sizeof stats);
    const char* subdirs[3] = {"real", "variants", "validator"};
    for (int i = 0; i < 3; i++) {
        char* dir = ts_format("%s/%s", ts_corpus_dir(), subdirs[i]);
        peak_walk(&stats, dir);
        free(dir);
    }
    printf("peak memory, corpus: %zu files (%zu loaded), worst (peak - 1 MiB) / input = %.2fx: %s\n", stats.files,
           stats.loaded, stats.worst_ratio, stats.worst_name);
    assert_true(stats.files > 0);
    assert_int_equal(stats.failures, 0);
}

/* Hostile documents, built in memory. */
static void peak_memory_hostile(void** state) {
    (void)state;
    peak_stats stats;
    memset(&stats, 0, sizeof stats);
    unsigned char four[4] = {0, 0, 0x80, 0x3f};
    char* uri4 = ts_data_uri(four, 4);
    text t;

    /* count 10^9 on a 4-byte view (and as sparse count, and without a view). */
    char* json =
        ts_format("{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":4,\"uri\":\"%s\"}],"
                  "\"bufferViews\":[{\"buffer\":0,\"byteLength\":4}],"
                  "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":1000000000,\"type\":\"MAT4\"},"
                  "{\"componentType\":5126,\"count\":1000000000,\"type\":\"MAT4\"},"
                  "{\"componentType\":5126,\"count\":4000000000,\"type\":\"SCALAR\",\"sparse\":{\"count\":1000000000,"
                  "\"indices\":{\"bufferView\":0,\"componentType\":5125},\"values\":{\"bufferView\":0}}}],"
                  "\"animations\":[{\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"translation\"}}],"
                  "\"samplers\":[{\"input\":1,\"output\":0}]}],\"nodes\":[{}]}",
                  uri4);
    peak_check(&stats, "count 10^9 on a 4-byte view", NULL, json, strlen(json));
    free(json);

    /* byteLength 2^64 - 1 (and 2^53) on a 4-byte data URI. */
    json =
        ts_format("{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":18446744073709551615,\"uri\":\"%s\"},"
                  "{\"byteLength\":9007199254740992,\"uri\":\"%s\"}],"
                  "\"bufferViews\":[{\"buffer\":0,\"byteLength\":18446744073709551615}]}",
                  uri4, uri4);
    peak_check(&stats, "byteLength 2^64-1 data URI", NULL, json, strlen(json));
    free(json);

    /* A GLB whose chunk header claims 4 GiB. */
    unsigned char glb[28] = {'g',  'l',  'T', 'F', 2,   0,   0,   0,   28,  0,   0,   0,   0xf0, 0xff,
                             0xff, 0xff, 'J', 'S', 'O', 'N', '{', '}', ' ', ' ', ' ', ' ', ' ',  ' '};
    peak_check(&stats, "GLB chunk length 2^32-16", NULL, glb, sizeof glb);

    /* A data URI much shorter than its byteLength, and a bufferView range far past it. */
    json = ts_format("{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":4294967295,\"uri\":\"%s\"}],"
                     "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":4294967000,\"byteLength\":4294967295}],"
                     "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":268435455,\"type\":\"VEC4\"}]}",
                     uri4);
    peak_check(&stats, "byteOffset/byteLength near 2^32", NULL, json, strlen(json));
    free(json);

    printf("peak memory, hostile (untrusted counts and lengths): %zu inputs, all within 8x + 1 MiB\n", stats.files);
    assert_int_equal(stats.failures, 0);

    /* Dense element lists: each parsed element costs far more than its few bytes of JSON ("{}," is 3
     * bytes; a JSON token is 20, a ga_node 128). They are held to the same strict 8x + 1 MiB bound:
     * the memory budget (ga_limits.max_memory_ratio, counting nodes and tokens) refuses the floods up
     * front, and what loads (the escaped names: 7.95x) fits. */
    stats.known_ceiling = 0.0;

    const uint32_t many = quick_mode() ? 10000u : 100000u;
    /* 10^5 empty nodes, accessors, animations, meshes, skins. */
    const char* empties[5][2] = {
        {"nodes", "{}"}, {"accessors", "{}"}, {"animations", "{}"}, {"meshes", "{}"}, {"skins", "{}"}};
    for (int k = 0; k < 5; k++) {
        memset(&t, 0, sizeof t);
        text_addf(&t, "{\"asset\":{\"version\":\"2.0\"},\"%s\":[", empties[k][0]);
        text_repeat(&t, "{},", many - 1);
        text_add(&t, "{}]}");
        char* name = ts_format("10^5 empty %s", empties[k][0]);
        peak_check(&stats, name, NULL, t.data, t.length);
        free(name);
        free(t.data);
    }

    /* 10^5 nodes that are all children of node 0 and all in the scene; a skin with 10^5 joints. */
    memset(&t, 0, sizeof t);
    text_add(&t, "{\"asset\":{\"version\":\"2.0\"},\"scenes\":[{\"nodes\":[0]}],\"skins\":[{\"joints\":[");
    for (uint32_t i = 0; i < many; i++) text_addf(&t, "%s%u", i ? "," : "", i);
    text_add(&t, "]}],\"nodes\":[{\"children\":[");
    for (uint32_t i = 1; i < many; i++) text_addf(&t, "%s%u", i > 1 ? "," : "", i);
    text_add(&t, "]}");
    text_repeat(&t, ",{}", many - 1);
    text_add(&t, "]}");
    peak_check(&stats, "10^5 children + 10^5 joints", NULL, t.data, t.length);
    free(t.data);

    /* 10^5 channels all targeting node 0 through one sampler; 10^5 samplers sharing one accessor. */
    memset(&t, 0, sizeof t);
    text_addf(&t,
              "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":4,\"uri\":\"%s\"}],"
              "\"bufferViews\":[{\"buffer\":0,\"byteLength\":4}],"
              "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":1,\"type\":\"SCALAR\",\"min\":[1],"
              "\"max\":[1]}],"
              "\"nodes\":[{}],\"animations\":[{\"samplers\":[",
              uri4);
    text_repeat(&t, "{\"input\":0,\"output\":0},", many - 1);
    text_add(&t, "{\"input\":0,\"output\":0}],\"channels\":[");
    text_repeat(&t, "{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"weights\"}},", many - 1);
    text_add(&t, "{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"rotation\"}}]}]}");
    peak_check(&stats, "10^5 channels on one node", NULL, t.data, t.length);
    free(t.data);

    /* A million numbers: node weights, and a 10^6-element extras array. */
    memset(&t, 0, sizeof t);
    text_add(&t, "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{\"weights\":[0");
    text_repeat(&t, ",0", 10 * many - 1);
    text_add(&t, "]}],\"extras\":[1");
    text_repeat(&t, ",1", 10 * many - 1);
    text_add(&t, "]}");
    peak_check(&stats, "10^6 weights + 10^6 extras", NULL, t.data, t.length);
    free(t.data);

    /* A bare parent chain ({"children":[i+1]} per node): valid, but 5 tokens and a ga_node per 21 bytes. */
    memset(&t, 0, sizeof t);
    text_add(&t, "{\"asset\":{\"version\":\"2.0\"},\"scenes\":[{\"nodes\":[0]}],\"nodes\":[");
    for (uint32_t i = 1; i < many; i++) text_addf(&t, "{\"children\":[%u]},", i);
    text_add(&t, "{}]}");
    peak_check(&stats, "10^5-node bare chain", NULL, t.data, t.length);
    free(t.data);

    /* Many short strings with escapes and a long key. */
    memset(&t, 0, sizeof t);
    text_add(&t, "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{\"name\":\"\\u0041\"}");
    text_repeat(&t, ",{\"name\":\"\\ud83d\\ude00\"}", many / 2);
    text_add(&t, "]}");
    peak_check(&stats, "5*10^4 escaped names", NULL, t.data, t.length);
    free(t.data);

    free(uri4);
    printf("peak memory, hostile: %zu inputs (%zu loaded), %zu known deviations, worst (peak - 1 MiB) / input = %.2fx: "
           "%s\n",
           stats.files, stats.loaded, stats.known, stats.worst_ratio, stats.worst_name);
    assert_int_equal(stats.failures, 0);
}

/* The memory budget counts the JSON tokens and the nodes; a valid but dense file it refuses by default
 * loads once ga_limits.max_memory_ratio is raised. */
static void memory_budget_can_be_raised(void** state) {
    (void)state;
    const uint32_t nodes = quick_mode() ? 5000u : 100000u;
    text t = {0};
    text_add(&t, "{\"asset\":{\"version\":\"2.0\"},\"scenes\":[{\"nodes\":[0]}],\"nodes\":[");
    for (uint32_t i = 1; i < nodes; i++) text_addf(&t, "{\"children\":[%u]},", i);
    text_add(&t, "{}]}");
    for (int raised = 0; raised < 2; raised++) {
        counting c = {0};
        ga_load_options options;
        memset(&options, 0, sizeof options);
        options.allocator = counting_allocator(&c);
        options.limits.max_memory_ratio = raised ? 64 : 0; /* 0: the default, 8 */
        ts_diags* diags = (ts_diags*)calloc(1, sizeof *diags);
        options.diagnostic = ts_collect;
        options.diagnostic_user = diags;
        ga_document* doc = NULL;
        ga_result r = ga_load_memory(&options, t.data, t.length, NULL, &doc);
        if (raised) {
            assert_int_equal(r, GA_SUCCESS);
            assert_int_equal(doc->nodes[nodes - 1].parent, (int32_t)(nodes - 2));
            ga_document_free(doc);
        } else if (nodes >= 100000u) { /* small inputs fit the 1 MiB slack */
            assert_int_equal(r, GA_ERROR_LIMIT_EXCEEDED);
            assert_true(ts_has(diags, "LIMIT_MEMORY"));
            assert_true(c.peak_bytes <= 8 * t.length + ((size_t)1 << 20));
        } else {
            ga_document_free(doc);
        }
        assert_int_equal(c.live_blocks, 0);
        free(diags);
    }
    free(t.data);
}

/* ---- fault injection ------------------------------------------------------------------------------ */

typedef enum pipeline { LOAD_ONLY, FULL_PIPELINE } pipeline;

/* One attempt with the Nth allocation failing; returns the result of the first failing step. */
static ga_result fault_attempt(const char* path, const void* data, size_t size, pipeline what, counting* c) {
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.allocator = counting_allocator(c);
    ga_runtime_options runtime;
    memset(&runtime, 0, sizeof runtime);
    runtime.allocator = options.allocator;
    ga_document* doc = (ga_document*)(uintptr_t)1;
    ga_result r = path ? ga_load_file(&options, path, &doc) : ga_load_memory(&options, data, size, NULL, &doc);
    if (r != GA_SUCCESS) {
        assert_null(doc);
        return r;
    }
    if (what == FULL_PIPELINE) {
        ga_rig* rig = (ga_rig*)(uintptr_t)1;
        r = ga_rig_create(doc, &runtime, &rig);
        if (r != GA_SUCCESS) assert_null(rig);
        for (uint32_t a = 0; r == GA_SUCCESS && a < doc->animation_count; a++) {
            ga_clip* clip = (ga_clip*)(uintptr_t)1;
            r = ga_clip_create(doc, rig, a, &runtime, &clip);
            if (r != GA_SUCCESS) {
                assert_null(clip);
                break;
            }
            /* Sampling allocates nothing: the pose lives in caller memory. */
            size_t bytes = ga_pose_bytes(rig);
            void* memory = bytes ? aligned_alloc(16, (bytes + 15) & ~(size_t)15) : NULL;
            ga_pose pose;
            assert_int_equal(ga_pose_init(rig, memory, bytes, &pose), GA_SUCCESS);
            uint64_t before = c->calls;
            ga_sample(clip, ga_clip_duration(clip) * 0.5f, NULL, &pose);
            assert_true(c->calls == before);
            free(memory);
            ga_clip_free(clip);
        }
        ga_rig_free(rig);
    }
    ga_document_free(doc);
    return r;
}

typedef struct fault_summary {
    uint64_t attempts, oom, other;
    uint64_t swallowed; /* an allocation failed, yet the operation reported success */
} fault_summary;

/* Fails allocation N = 1, 2, ... until an attempt succeeds without hitting the failure. */
static fault_summary fault_sweep(const char* name, const char* path, const void* data, size_t size, pipeline what) {
    fault_summary s = {0, 0, 0, 0};
    const bool trace = getenv("GA_FAULT_TRACE") != NULL; /* names the attempt before a crash */
    counting base = {0};
    const ga_result baseline = fault_attempt(path, data, size, what, &base); /* no failure injected */
    assert_int_equal(base.live_blocks, 0);
    if (baseline != GA_SUCCESS)
        printf("note: %s fails without fault injection: %s\n", name, ga_result_string(baseline));
    for (uint64_t n = 1;; n++) {
        counting c = {0};
        c.fail_at = n;
        if (trace) fprintf(stderr, "fault injection %s: failing allocation %llu\n", name, (unsigned long long)n);
        ga_result r = fault_attempt(path, data, size, what, &c);
        if (c.live_blocks != 0)
            printf("LEAK: %s: failing allocation %llu left %zu blocks\n", name, (unsigned long long)n, c.live_blocks);
        assert_int_equal(c.live_blocks, 0);
        s.attempts++;
        if (c.failures == 0) {
            /* The operation needed fewer than n allocations: it must end as without injection. */
            assert_int_equal(r, baseline);
            break;
        }
        if (r == GA_SUCCESS) {
            /* A refused allocation must surface as an error: success here means some step (e.g.
             * validation) was silently skipped and the caller got an unchecked document. */
            if (s.swallowed++ == 0 || trace)
                printf("SWALLOWED: %s: allocation %llu (%zu bytes) failed, yet the result is success\n", name,
                       (unsigned long long)n, c.failed_size);
            continue;
        }
        if (r == GA_ERROR_OUT_OF_MEMORY) s.oom++;
        else s.other++;
        if (r != GA_ERROR_OUT_OF_MEMORY && r != baseline)
            printf("note: %s: failing allocation %llu gave %s\n", name, (unsigned long long)n, ga_result_string(r));
        assert_true(r > GA_SUCCESS && r < GA_RESULT_COUNT);
        assert_int_not_equal(r, GA_ERROR_INVALID_ARGUMENT);
    }
    printf("fault injection %s (%s): %llu attempts, %llu out-of-memory, %llu other errors, %llu swallowed, 0 leaks\n",
           name, what == FULL_PIPELINE ? "load+rig+clips" : "load", (unsigned long long)s.attempts,
           (unsigned long long)s.oom, (unsigned long long)s.other, (unsigned long long)s.swallowed);
    return s;
}

/* The first corpus file (recursive) whose name ends with `suffix`, or NULL. */
static char* find_corpus_file(const char* dir, const char* suffix) {
    DIR* d = opendir(dir);
    if (!d) return NULL;
    char* found = NULL;
    struct dirent* e;
    while (!found && (e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.') continue;
        char* path = ts_format("%s/%s", dir, e->d_name);
        struct stat st;
        if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) found = find_corpus_file(path, suffix);
        else if (has_suffix(path, suffix)) {
            found = path;
            path = NULL;
        }
        free(path);
    }
    closedir(d);
    return found;
}

static void fault_corpus_files(void** state) {
    (void)state;
    if (!ts_corpus_available()) {
        printf("SKIP: corpus not found at %s\n", ts_corpus_dir());
        skip();
    }
    /* .gltf files with an external .bin, a .glb with meshopt, skinned assets, a data-URI morph asset. */
    const char* picks[6][2] = {
        {"real", "AnimatedMorphCube.gltf"},
        {"real", "interpolation_test.gltf"},
#if GA_TEST_WITH_MESHOPT
        {"variants", "gt_meshopt.glb"},
#else
        {"variants", "gp.glb"}, /* no meshopt decoder in this build */
#endif
        {"real", "rigged_simple.gltf"},
        {"real", "cesium_man.gltf"},
        {"real", "SimpleMorph.gltf"}
    };
    int found = 0;
    uint64_t swallowed = 0;
    for (int i = 0; i < 6; i++) {
        char* dir = ts_format("%s/%s", ts_corpus_dir(), picks[i][0]);
        char* path = find_corpus_file(dir, picks[i][1]);
        free(dir);
        if (!path) {
            printf("note: no corpus file *%s\n", picks[i][1]);
            continue;
        }
        found++;
        swallowed += fault_sweep(path, path, NULL, 0, LOAD_ONLY).swallowed;
        swallowed += fault_sweep(path, path, NULL, 0, FULL_PIPELINE).swallowed;
        free(path);
    }
    assert_true(found > 0);
    assert_int_equal(swallowed, 0);
}

/* Generated inputs cover every feature even without the corpus. */
static void fault_generated(void** state) {
    (void)state;
    char* json = chain_json(50);
    fault_summary s = fault_sweep("chain of 50 nodes", NULL, json, strlen(json), FULL_PIPELINE);
    free(json);
    json = deep_json(600);
    counting c = {0};
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.allocator = counting_allocator(&c);
    for (uint64_t n = 1; n < 64; n++) {
        c.fail_at = n;
        c.calls = 0;
        ga_document* doc = NULL;
        ga_result r = ga_load_memory(&options, json, strlen(json), NULL, &doc);
        assert_true(r == GA_ERROR_OUT_OF_MEMORY || r == GA_ERROR_LIMIT_EXCEEDED || r == GA_ERROR_INVALID_JSON);
        assert_int_equal(c.live_blocks, 0);
    }
    free(json);
    assert_int_equal(s.swallowed, 0);
}

/* ---- path policy --------------------------------------------------------------------------------- */

static void write_file(const char* path, const void* data, size_t size) {
    FILE* f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, size, f), size);
    assert_int_equal(fclose(f), 0);
}

static char* buffer_asset(const char* uri) {
    return ts_format("{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":8,\"uri\":\"%s\"}]}", uri);
}

static void path_policy(void** state) {
    (void)state;
    char root[] = "/tmp/ga_limits_XXXXXX";
    assert_non_null(mkdtemp(root));
    char* base = ts_format("%s/base", root);
    char* sub = ts_format("%s/base/sub", root);
    char* secret = ts_format("%s/secret.bin", root);
    char* link = ts_format("%s/base/link.bin", root);
    char* sublink = ts_format("%s/base/sub/up", root);
    char* inside = ts_format("%s/base/sub/ok.bin", root);
    assert_int_equal(mkdir(base, 0700), 0);
    assert_int_equal(mkdir(sub, 0700), 0);
    write_file(secret, "SECRET!!", 8);
    write_file(inside, "12345678", 8);
    assert_int_equal(symlink(secret, link), 0);     /* absolute target outside */
    assert_int_equal(symlink("../..", sublink), 0); /* a directory link climbing out */

    struct {
        const char* uri;
        ga_result result;
        const char* code;
    } cases[] = {
        {"../secret.bin", GA_ERROR_PATH_POLICY, "URI_OUTSIDE_BASE_DIR"},
        {"%2e%2e/secret.bin", GA_ERROR_PATH_POLICY, "URI_OUTSIDE_BASE_DIR"},
        {"%2E%2E%2Fsecret.bin", GA_ERROR_PATH_POLICY, "URI_OUTSIDE_BASE_DIR"},
        {"sub/../../secret.bin", GA_ERROR_PATH_POLICY, "URI_OUTSIDE_BASE_DIR"},
        {"/etc/passwd", GA_ERROR_PATH_POLICY, "URI_ABSOLUTE_OR_SCHEME"},
        {"file:///etc/passwd", GA_ERROR_PATH_POLICY, "URI_ABSOLUTE_OR_SCHEME"},
        {"link.bin", GA_ERROR_PATH_POLICY, "URI_OUTSIDE_BASE_DIR"},
        {"sub/up/secret.bin", GA_ERROR_PATH_POLICY, "URI_OUTSIDE_BASE_DIR"},
        {"sub/ok.bin", GA_SUCCESS, NULL},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char* json = buffer_asset(cases[i].uri);
        char* asset = ts_format("%s/asset%zu.gltf", base, i);
        write_file(asset, json, strlen(json));
        ts_diags* diags = (ts_diags*)calloc(1, sizeof *diags);
        ga_load_options options;
        memset(&options, 0, sizeof options);
        options.diagnostic = ts_collect;
        options.diagnostic_user = diags;
        ga_document* doc = NULL;
        ga_result r = ga_load_file(&options, asset, &doc);
        if (r != cases[i].result || (cases[i].code && !ts_has(diags, cases[i].code))) {
            printf("path policy: uri '%s' gave %s\n", cases[i].uri, ga_result_string(r));
            ts_print(diags);
        }
        assert_int_equal(r, cases[i].result);
        if (cases[i].code) {
            assert_null(doc);
            assert_true(ts_has(diags, cases[i].code));
        } else {
            assert_non_null(doc);
            assert_memory_equal(doc->buffers[0].data, "12345678", 8);
        }
        ga_document_free(doc);
        free(diags);
        unlink(asset);
        free(asset);
        free(json);
    }
    unlink(sublink);
    unlink(link);
    unlink(inside);
    unlink(secret);
    rmdir(sub);
    rmdir(base);
    rmdir(root);
    free(base);
    free(sub);
    free(secret);
    free(link);
    free(sublink);
    free(inside);
}

/* ---- fuzz regressions -------------------------------------------------------------------------- */

/* Runs an input through the fuzz_load pipeline (validated and unvalidated) without a crash. */
static void fuzz_pipeline(const void* data, size_t size) {
    for (int skip = 0; skip < 2; skip++) {
        ga_load_options options;
        memset(&options, 0, sizeof options);
        options.skip_validation = skip;
        ga_document* doc = NULL;
        if (ga_load_memory(&options, data, size, NULL, &doc) != GA_SUCCESS) continue;
        for (uint32_t a = 0; a < doc->accessor_count; a++) {
            size_t n = 0;
            if (ga_accessor_unpack_floats(doc, a, NULL, &n) != GA_SUCCESS || n == 0 || n > ((size_t)1 << 20)) continue;
            float* v = (float*)malloc(n * sizeof(float));
            assert_non_null(v);
            assert_int_equal(ga_accessor_unpack_floats(doc, a, v, &n), GA_SUCCESS);
            free(v);
        }
        ga_rig* rig = NULL;
        if (ga_rig_create(doc, NULL, &rig) == GA_SUCCESS) {
            size_t bytes = ga_pose_bytes(rig);
            void* memory = bytes ? aligned_alloc(16, (bytes + 15) & ~(size_t)15) : NULL;
            uint32_t nodes = ga_rig_node_count(rig);
            float* world = (float*)malloc(16 * sizeof(float) * (nodes ? nodes : 1));
            ga_pose pose;
            assert_int_equal(ga_pose_init(rig, memory, bytes, &pose), GA_SUCCESS);
            for (uint32_t a = 0; a < doc->animation_count; a++) {
                ga_clip* clip = NULL;
                if (ga_clip_create(doc, rig, a, NULL, &clip) != GA_SUCCESS) continue;
                const float d = ga_clip_duration(clip);
                const float times[7] = {-1.0f, 0.0f, d * 0.5f, d, NAN, INFINITY, -INFINITY};
                uint32_t* cursor = (uint32_t*)calloc(ga_clip_track_count(clip) + 1u, sizeof(uint32_t));
                for (int k = 0; k < 7; k++) {
                    ga_sample(clip, times[k], NULL, &pose);
                    ga_sample(clip, times[k], cursor, &pose);
                    ga_pose_world(rig, &pose, world);
                }
                free(cursor);
                ga_clip_free(clip);
            }
            for (uint32_t s = 0; s < ga_rig_skin_count(rig); s++) {
                uint32_t j = ga_rig_skin_joint_count(rig, s);
                float* out = (float*)malloc(16 * sizeof(float) * (j ? j : 1));
                (void)ga_skin_joint_matrices(rig, s, world, -1, out);
                free(out);
            }
            free(world);
            free(memory);
            ga_rig_free(rig);
        }
        ga_document_free(doc);
    }
}

static void fuzz_regression(void** state) {
    (void)state;
    /* Every seed shape of fuzz/make_seeds.py must at least not crash; the found crashers follow. */
    char* json = chain_json(3);
    fuzz_pipeline(json, strlen(json));
    free(json);
    /* FUZZ_REGRESSIONS_BEGIN (inputs minimized from fuzz_load crashes) */
    /* FUZZ_REGRESSIONS_END */
}

int main(int argc, char** argv) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(chain_million_nodes),   cmocka_unit_test(memory_budget_can_be_raised),
        cmocka_unit_test(deep_json_depth_limit), cmocka_unit_test(peak_memory_corpus),
        cmocka_unit_test(peak_memory_hostile),   cmocka_unit_test(fault_corpus_files),
        cmocka_unit_test(fault_generated),       cmocka_unit_test(path_policy),
        cmocka_unit_test(fuzz_regression),
    };
    if (argc > 1) cmocka_set_test_filter(argv[1]);
    return cmocka_run_group_tests(tests, NULL, NULL);
}
