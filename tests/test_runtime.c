/* Runtime API behaviour: rig layout and accessors, poses, clip building (skipped channels,
 * duration, allocations), argument checks. */
#include "test_support.h"
#include "rt_fixture.h"

#include "runtime/anim_math.h"
#include "runtime/kernels/kernels.h"
#include "runtime/runtime.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- a counting allocator -------------------------------------------------------------------- */

typedef struct counting {
    int live, total;
} counting;

static void* counting_alloc(void* user, size_t size) {
    counting* c = (counting*)user;
    c->live++;
    c->total++;
    return aligned_alloc(16, (size + 15u) & ~(size_t)15u);
}

static void counting_free(void* user, void* ptr) {
    counting* c = (counting*)user;
    if (ptr) c->live--;
    free(ptr);
}

/* ---- documents --------------------------------------------------------------------------------- */

/* Node 0 -> children 2, 1; node 3 is a root. One valid translation channel on node 1 (keys 0..2)
 * and a scale channel on node 3 with keys up to 4. */
static ga_document* small_document(const char* more_channels, const char* more_samplers) {
    rt_builder* b = calloc(1, sizeof *b);
    const float times[] = {0.0f, 1.0f, 2.0f}, late[] = {0.5f, 4.0f};
    const float values[] = {0, 0, 0, 1, 0, 0, 2, 0, 0}, scales[] = {1, 1, 1, 3, 3, 3};
    int in = rt_floats(b, times, 3, "SCALAR"), out = rt_floats(b, values, 3, "VEC3");
    int in2 = rt_floats(b, late, 2, "SCALAR"), out2 = rt_floats(b, scales, 2, "VEC3");
    char* rest =
        ts_format("\"extensionsUsed\":[\"KHR_animation_pointer\"],"
                  "\"nodes\":[{\"children\":[2,1]},{\"translation\":[7,8,9]},{},{}],\"scenes\":[{\"nodes\":[0,3]}],"
                  "\"animations\":[{\"samplers\":[{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d}%s],"
                  "\"channels\":[{\"sampler\":0,\"target\":{\"node\":1,\"path\":\"translation\"}},"
                  "{\"sampler\":1,\"target\":{\"node\":3,\"path\":\"scale\"}}%s]}]",
                  in, out, in2, out2, more_samplers, more_channels);
    ga_document* doc = rt_load(b, rest);
    free(rest);
    free(b);
    return doc;
}

/* ---- rig ---------------------------------------------------------------------------------------- */

static void test_rig_slots_are_parent_first(void** state) {
    (void)state;
    rt_runtime r;
    rt_start(&r, small_document("", ""));
    assert_int_equal(ga_rig_node_count(r.rig), 4);
    const int32_t* parents = ga_rig_parents(r.rig);
    for (uint32_t slot = 0; slot < 4; slot++) {
        const int32_t node_index = ga_rig_slot_node(r.rig, slot);
        assert_true(node_index >= 0);
        const uint32_t node = (uint32_t)node_index;
        assert_int_equal(ga_rig_node_slot(r.rig, node), (int32_t)slot);
        assert_true(parents[slot] < (int32_t)slot);
        int32_t parent_node = r.doc->nodes[node].parent;
        assert_int_equal(parents[slot], parent_node < 0 ? -1 : ga_rig_node_slot(r.rig, (uint32_t)parent_node));
    }
    assert_int_equal(ga_rig_node_slot(r.rig, 4), -1);
    assert_int_equal(ga_rig_slot_node(r.rig, 4), -1);
    assert_int_equal(ga_rig_total_weights(r.rig), 0);
    assert_int_equal(ga_rig_skin_count(r.rig), 0);
    assert_int_equal(ga_rig_skin_joint_count(r.rig, 0), 0);
    rt_stop(&r);
}

static void test_pose_init_checks_memory(void** state) {
    (void)state;
    rt_runtime r;
    rt_start(&r, small_document("", ""));
    size_t bytes = ga_pose_bytes(r.rig);
    assert_true(bytes >= 4 * 10 * sizeof(float) && bytes % 16 == 0);
    unsigned char* memory = aligned_alloc(16, bytes + 16);
    ga_pose pose;
    assert_int_equal(ga_pose_init(r.rig, memory, bytes - 1, &pose), GA_ERROR_BUFFER_TOO_SMALL);
    assert_int_equal(ga_pose_init(r.rig, memory + 4, bytes, &pose), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_pose_init(r.rig, memory, bytes, &pose), GA_SUCCESS);
    assert_null(pose.weights); /* no morph targets */
    assert_true(((uintptr_t)pose.rotations & 15u) == 0 && ((uintptr_t)pose.scales & 15u) == 0);
    const float* t = pose.translations + 3 * ga_rig_node_slot(r.rig, 1);
    assert_true(t[0] == 7.0f && t[1] == 8.0f && t[2] == 9.0f);
    free(memory);
    rt_stop(&r);
}

/* ---- clips -------------------------------------------------------------------------------------- */

static void test_clip_duration_and_rest_for_unanimated_nodes(void** state) {
    (void)state;
    rt_runtime r;
    rt_start(&r, small_document("", ""));
    assert_int_equal(ga_clip_track_count(r.clip), 2);
    assert_ptr_equal(ga_clip_rig(r.clip), r.rig);
    assert_true(ga_clip_duration(r.clip) == 4.0f); /* the longest input */
    r.pose.translations[0] = 123.0f;               /* garbage from earlier use is overwritten */
    ga_sample(r.clip, 1.5f, NULL, &r.pose);
    assert_true(rt_translation(&r, 1)[0] == 1.5f);
    assert_true(rt_translation(&r, 0)[0] == 0.0f);
    RT_ASSERT_NEAR(rt_scale(&r, 3)[0], 1.0 + 2.0 / 3.5, 1e-6);
    ga_sample(r.clip, 3.0f, NULL, &r.pose); /* node 1's channel ended: holds its last key */
    assert_true(rt_translation(&r, 1)[0] == 2.0f);
    rt_stop(&r);
}

static void test_clip_skips_unusable_channels(void** state) {
    (void)state;
    const char* channels = ",{\"sampler\":0,\"target\":{\"path\":\"translation\"}}" /* no node */
                           ",{\"sampler\":0,\"target\":{\"path\":\"pointer\",\"extensions\":{\"KHR_animation_pointer\":"
                           "{\"pointer\":\"/nodes/2/translation\"}}}}" /* pointer: node 2's translation, played */
                           ",{\"sampler\":2,\"target\":{\"node\":2,\"path\":\"weights\"}}"   /* no morph targets */
                           ",{\"sampler\":3,\"target\":{\"node\":2,\"path\":\"rotation\"}}"; /* VEC3 for rotation */
    const char* samplers = ",{\"input\":0,\"output\":0},{\"input\":0,\"output\":1}";
    ga_document* doc = small_document(channels, samplers);
    ga_rig* rig = NULL;
    assert_int_equal(ga_rig_create(doc, NULL, &rig), GA_SUCCESS);
    ts_diags* diags = calloc(1, sizeof *diags);
    ga_runtime_options options;
    memset(&options, 0, sizeof options);
    options.diagnostic = ts_collect;
    options.diagnostic_user = diags;
    ga_clip* clip = NULL;
    assert_int_equal(ga_clip_create(doc, rig, 0, &options, &clip), GA_SUCCESS);
    assert_int_equal(ga_clip_track_count(clip), 3);
    assert_true(ts_has_at(diags, "RUNTIME_CHANNEL_NO_NODE", "/animations/0/channels/2"));
    assert_false(ts_has_at(diags, "RUNTIME_CHANNEL_UNSUPPORTED_PATH", "/animations/0/channels/3"));
    assert_true(ts_has_at(diags, "RUNTIME_CHANNEL_INVALID", "/animations/0/channels/4"));
    assert_true(ts_has_at(diags, "RUNTIME_CHANNEL_INVALID", "/animations/0/channels/5"));
    ga_clip_free(clip);
    ga_rig_free(rig);
    ga_document_free(doc);
    free(diags);
}

/* Key times that are not increasing (only possible with skip_validation) drop the channel. */
static void test_clip_skips_unordered_key_times(void** state) {
    (void)state;
    rt_builder* b = calloc(1, sizeof *b);
    const float times[] = {0.0f, 2.0f, 1.0f}, values[] = {0, 0, 0, 1, 1, 1, 2, 2, 2};
    int in = rt_floats(b, times, 3, "SCALAR"), out = rt_floats(b, values, 3, "VEC3");
    char* rest =
        ts_format("\"nodes\":[{}],\"scenes\":[{\"nodes\":[0]}],\"animations\":[{\"samplers\":[{\"input\":%d,"
                  "\"output\":%d}],\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"scale\"}}]}]",
                  in, out);
    ga_document* doc = rt_load(b, rest);
    ga_rig* rig = NULL;
    ga_clip* clip = NULL;
    assert_int_equal(ga_rig_create(doc, NULL, &rig), GA_SUCCESS);
    assert_int_equal(ga_clip_create(doc, rig, 0, NULL, &clip), GA_SUCCESS);
    assert_int_equal(ga_clip_track_count(clip), 0);
    assert_true(ga_clip_duration(clip) == 0.0f);
    ga_clip_free(clip);
    ga_rig_free(rig);
    ga_document_free(doc);
    free(rest);
    free(b);
}

/* Two channels on the same target (invalid, but loadable without validation): the later one wins. */
static void test_later_channel_wins(void** state) {
    (void)state;
    ga_document* doc = small_document(",{\"sampler\":2,\"target\":{\"node\":1,\"path\":\"translation\"}}",
                                      ",{\"input\":2,\"output\":3}");
    rt_runtime r;
    rt_start(&r, doc);
    ga_sample(r.clip, 0.0f, NULL, &r.pose);
    assert_true(rt_translation(&r, 1)[0] == 1.0f); /* the later channel's first key (1,1,1), not 0 */
    rt_stop(&r);
}

static void test_allocations_use_the_allocator(void** state) {
    (void)state;
    ga_document* doc = small_document("", "");
    counting c = {0, 0};
    ga_runtime_options options;
    memset(&options, 0, sizeof options);
    options.allocator.alloc = counting_alloc;
    options.allocator.free = counting_free;
    options.allocator.user = &c;
    ga_rig* rig = NULL;
    ga_clip* clip = NULL;
    assert_int_equal(ga_rig_create(doc, &options, &rig), GA_SUCCESS);
    assert_int_equal(c.live, 1); /* one block per rig */
    assert_int_equal(ga_clip_create(doc, rig, 0, &options, &clip), GA_SUCCESS);
    assert_int_equal(c.live, 2); /* one block per clip; temporaries are freed */
    ga_clip_free(clip);
    ga_rig_free(rig);
    assert_int_equal(c.live, 0);
    assert_true(c.total >= 2);
    ga_document_free(doc);
}

static void test_invalid_arguments(void** state) {
    (void)state;
    ga_document* doc = small_document("", "");
    ga_rig* rig = (ga_rig*)1;
    assert_int_equal(ga_rig_create(NULL, NULL, &rig), GA_ERROR_INVALID_ARGUMENT);
    assert_null(rig);
    assert_int_equal(ga_rig_create(doc, NULL, &rig), GA_SUCCESS);
    ga_clip* clip = (ga_clip*)1;
    assert_int_equal(ga_clip_create(doc, rig, 1, NULL, &clip), GA_ERROR_INVALID_ARGUMENT);
    assert_null(clip);
    assert_int_equal(ga_clip_create(doc, NULL, 0, NULL, &clip), GA_ERROR_INVALID_ARGUMENT);
    float world[64], joints[16];
    memset(world, 0, sizeof world);
    assert_int_equal(ga_skin_joint_matrices(rig, 0, world, -1, joints), GA_ERROR_INVALID_ARGUMENT);
    ga_rig_free(NULL);
    ga_clip_free(NULL);
    assert_int_equal(ga_rig_node_count(NULL), 0);
    assert_int_equal(ga_clip_track_count(NULL), 0);
    assert_true(ga_clip_duration(NULL) == 0.0f);
    ga_sample(NULL, 0.0f, NULL, NULL);
    ga_rig_free(rig);
    ga_document_free(doc);
}

/* A stale or garbage cursor is only a hint. */
static void test_garbage_cursor(void** state) {
    (void)state;
    rt_runtime r;
    rt_start(&r, small_document("", ""));
    uint32_t cursor[2] = {UINT32_MAX, 77};
    ga_sample(r.clip, 1.25f, cursor, &r.pose);
    assert_true(rt_translation(&r, 1)[0] == 1.25f);
    ga_sample(r.clip, 0.25f, cursor, &r.pose);
    assert_true(rt_translation(&r, 1)[0] == 0.25f);
    rt_stop(&r);
}

/* A skinned mesh node with a zero scale has no inverse. */
static void test_singular_mesh_node(void** state) {
    (void)state;
    rt_builder* b = calloc(1, sizeof *b);
    const float positions[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    int p = rt_floats(b, positions, 3, "VEC3");
    char* rest = ts_format("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":%d}}]}],"
                           "\"nodes\":[{\"mesh\":0,\"skin\":0,\"scale\":[0,0,0]},{}],\"skins\":[{\"joints\":[1]}],"
                           "\"scenes\":[{\"nodes\":[0,1]}]",
                           p);
    rt_runtime r;
    rt_start(&r, rt_load(b, rest));
    float world[32], joints[16];
    ga_pose_world(r.rig, &r.pose, world);
    assert_int_equal(ga_skin_joint_matrices(r.rig, 0, world, 0, joints), GA_ERROR_INVALID_DATA);
    assert_int_equal(ga_skin_joint_matrices(r.rig, 0, world, -1, joints), GA_SUCCESS);
    assert_true(joints[0] == 1.0f && joints[15] == 1.0f && joints[12] == 0.0f); /* no IBMs: identity */
    rt_stop(&r);
    free(rest);
    free(b);
}

/* ---- world pass: every instruction-set path gives the scalar reference's bits ------------------ */

static uint32_t next_random(uint32_t* state) {
    *state = *state * 1664525u + 1013904223u;
    return *state >> 8;
}

static float random_float(uint32_t* state, float low, float high) {
    return low + (high - low) * (float)next_random(state) / 16777216.0f;
}

/* A hierarchy of `count` nodes mixing chains (parent = previous node), branches to any earlier
 * node and extra roots; parents come first in glTF order so rig slots follow it. */
static ga_document* random_hierarchy(uint32_t count, uint32_t seed) {
    int32_t* parents = malloc(count * sizeof *parents);
    uint32_t state = seed;
    for (uint32_t i = 0; i < count; i++) {
        uint32_t choice = next_random(&state) % 10;
        parents[i] = i == 0 || choice == 0 ? -1 : choice < 7 ? (int32_t)i - 1 : (int32_t)(next_random(&state) % i);
    }
    size_t capacity = 64 + (size_t)count * 40, used = 0;
    char* nodes = malloc(capacity);
    for (uint32_t i = 0; i < count; i++) {
        used += (size_t)snprintf(nodes + used, capacity - used, "%s{", i ? "," : "");
        int first = 1;
        for (uint32_t c = i + 1; c < count; c++)
            if (parents[c] == (int32_t)i) {
                used += (size_t)snprintf(nodes + used, capacity - used, first ? "\"children\":[%u" : ",%u", c);
                first = 0;
            }
        used += (size_t)snprintf(nodes + used, capacity - used, first ? "}" : "]}");
    }
    char* rest = ts_format("\"nodes\":[%s],\"scenes\":[{\"nodes\":[0]}]", nodes);
    rt_builder* b = calloc(1, sizeof *b);
    ga_document* doc = rt_load(b, rest);
    free(b);
    free(rest);
    free(nodes);
    free(parents);
    return doc;
}

static int same_float_bits(float a, float b) { return memcmp(&a, &b, sizeof a) == 0 || (isnan(a) && isnan(b)); }

static void test_world_paths_agree_bit_for_bit(void** state) {
    (void)state;
    const uint32_t sizes[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 14, 15, 16, 17, 31, 33, 47, 64, 300};
    for (size_t size_index = 0; size_index < sizeof sizes / sizeof sizes[0]; size_index++) {
        const uint32_t n = sizes[size_index];
        rt_runtime r;
        rt_start(&r, random_hierarchy(n, 77u + n));
        assert_int_equal(ga_rig_node_count(r.rig), n);
        uint32_t random = 5u * n + 1u;
        for (uint32_t slot = 0; slot < n; slot++) {
            float* t = r.pose.translations + 3 * slot;
            float* q = r.pose.rotations + 4 * slot;
            float* s = r.pose.scales + 3 * slot;
            for (int c = 0; c < 3; c++) {
                t[c] = random_float(&random, -10.0f, 10.0f);
                s[c] = random_float(&random, -2.0f, 2.0f);
            }
            for (int c = 0; c < 4; c++) q[c] = random_float(&random, -1.5f, 1.5f); /* not unit on purpose */
            if (slot % 13 == 5) memset(q, 0, 4 * sizeof(float));                   /* zero: the identity */
            if (slot % 29 == 11) t[1] = INFINITY;                                  /* non-finite: w row stays 0 0 0 1 */
            if (slot % 7 == 3) s[2] = -0.0f; /* signed zeros in a column: a path adding +0 for -0 differs */
            if (slot % 7 == 4) s[0] = -0.0f, s[1] = 0.0f;
        }
        float* expected = malloc(64 * (size_t)n);
        float* actual = malloc(64 * (size_t)n);
        ga__pose_world_using(r.rig, &r.pose, expected, GA__SIMD_SCALAR);
        for (int simd = GA__SIMD_SSE2; simd < GA__SIMD_COUNT; simd++) {
            if (!ga__kernels_get(simd)) continue; /* not in this build or on this CPU */
            memset(actual, 0x55, 64 * (size_t)n);
            ga__pose_world_using(r.rig, &r.pose, actual, simd);
            for (uint32_t i = 0; i < 16 * n; i++) {
                if (!same_float_bits(actual[i], expected[i]))
                    fail_msg("nodes %u, simd %d: entry %u of slot %u is %.9g, scalar %.9g", n, simd, i % 16, i / 16,
                             (double)actual[i], (double)expected[i]);
            }
            /* `out` needs only float alignment */
            float* unaligned = malloc(64 * (size_t)n + sizeof(float));
            ga__pose_world_using(r.rig, &r.pose, unaligned + 1, simd);
            for (uint32_t i = 0; i < 16 * n; i++) assert_true(same_float_bits(unaligned[1 + i], expected[i]));
            free(unaligned);
        }
        for (uint32_t slot = 0; slot < n; slot++) { /* the last row, whatever the inputs */
            const float* m = expected + 16 * slot;
            assert_true(m[3] == 0.0f && m[7] == 0.0f && m[11] == 0.0f && m[15] == 1.0f);
        }
        /* and the public entry point is the best path */
        ga_pose_world(r.rig, &r.pose, actual);
        for (uint32_t i = 0; i < 16 * n; i++) assert_true(same_float_bits(actual[i], expected[i]));
        /* the scalar reference against double precision, on slots whose chain is finite */
        const int32_t* parents = ga_rig_parents(r.rig);
        double* world = malloc(16 * sizeof(double) * n);
        for (uint32_t slot = 0; slot < n; slot++) {
            float local[16];
            ga__trs_to_matrix(r.pose.translations + 3 * slot, r.pose.rotations + 4 * slot, r.pose.scales + 3 * slot,
                              local);
            double* w = world + 16 * slot;
            for (int c = 0; c < 4; c++)
                for (int row = 0; row < 4; row++) {
                    if (parents[slot] < 0) {
                        w[4 * c + row] = local[4 * c + row];
                        continue;
                    }
                    const double* p = world + 16 * parents[slot];
                    double sum = 0.0;
                    for (int k = 0; k < 4; k++) sum += p[4 * k + row] * (double)local[4 * c + k];
                    w[4 * c + row] = sum;
                }
            for (int i = 0; i < 16; i++) {
                if (!isfinite(w[i])) continue;
                double scale = 1.0;
                for (int k = 0; k < 16; k++) scale = fmax(scale, fabs(w[k]));
                assert_true(fabs(expected[16 * slot + (uint32_t)i] - w[i]) <= 1e-5 * scale);
            }
        }
        free(world);
        free(expected);
        free(actual);
        rt_stop(&r);
    }
}

/* ga_runtime_options.kernel_path: each compiled-in path the CPU runs is taken and named, the others
 * (and unknown values) fail with GA_ERROR_UNSUPPORTED and a diagnostic; every forced rig gives the
 * world matrices of the automatic one. */
static void test_forced_kernel_paths(void** state) {
    (void)state;
    static const char* const names[] = {"", "scalar", "sse2", "avx2", "avx512"};
    ga_document* doc = random_hierarchy(37, 5u);
    ga_rig* automatic = NULL;
    assert_int_equal(ga_rig_create(doc, NULL, &automatic), GA_SUCCESS);
    assert_string_equal(ga_rig_kernel_path(automatic), ga__kernels_best()->name);
    assert_string_equal(ga_rig_kernel_path(NULL), "");
    const uint32_t n = ga_rig_node_count(automatic);
    const size_t bytes = ga_pose_bytes(automatic);
    void* memory = aligned_alloc(16, (bytes + 15u) & ~(size_t)15u);
    ga_pose pose;
    assert_int_equal(ga_pose_init(automatic, memory, bytes, &pose), GA_SUCCESS);
    for (uint32_t i = 0; i < 3 * n; i++) pose.translations[i] = (float)(i % 7) - 2.5f;
    for (uint32_t i = 0; i < 4 * n; i++) pose.rotations[i] = (float)(i % 5) * 0.3f - 0.4f;
    float* expected = malloc(64 * (size_t)n);
    float* actual = malloc(64 * (size_t)n);
    ga_pose_world(automatic, &pose, expected);
    int taken = 0;
    for (uint32_t path = GA_KERNEL_PATH_SCALAR; path <= GA_KERNEL_PATH_AVX512 + 1; path++) {
        ga_runtime_options options;
        memset(&options, 0, sizeof options);
        options.kernel_path = path;
        static ts_diags diags;
        memset(&diags, 0, sizeof diags);
        options.diagnostic = ts_collect;
        options.diagnostic_user = &diags;
        ga_rig* rig = NULL;
        const int available = path <= GA_KERNEL_PATH_AVX512 && ga__kernels_get((int)path - 1) != NULL;
        if (!available) {
            assert_int_equal(ga_rig_create(doc, &options, &rig), GA_ERROR_UNSUPPORTED);
            assert_null(rig);
            assert_true(ts_has(&diags, "RUNTIME_KERNEL_PATH_UNSUPPORTED"));
            continue;
        }
        assert_int_equal(ga_rig_create(doc, &options, &rig), GA_SUCCESS);
        assert_string_equal(ga_rig_kernel_path(rig), names[path]);
        memset(actual, 0x55, 64 * (size_t)n);
        ga_pose_world(rig, &pose, actual);
        assert_memory_equal(actual, expected, 64 * (size_t)n);
        ga_rig_free(rig);
        taken++;
    }
    assert_true(taken >= 1);
    free(actual);
    free(expected);
    free(memory);
    ga_rig_free(automatic);
    ga_document_free(doc);
}

/* Slots are in level order: depth never decreases along the slots, and within a level the order is
 * the document's depth-first order. */
static void test_rig_slots_are_level_order(void** state) {
    (void)state;
    rt_runtime r;
    rt_start(&r, random_hierarchy(200, 9u));
    const uint32_t n = ga_rig_node_count(r.rig);
    const int32_t* parents = ga_rig_parents(r.rig);
    uint32_t* depth = calloc(n, sizeof *depth);
    uint32_t* position = calloc(n, sizeof *position); /* of each node in the document's node_order */
    for (uint32_t i = 0; i < n; i++) position[r.doc->node_order[i]] = i;
    uint32_t levels = 0;
    for (uint32_t slot = 0; slot < n; slot++) {
        assert_true(parents[slot] < (int32_t)slot);
        depth[slot] = parents[slot] < 0 ? 0 : depth[parents[slot]] + 1;
        if (slot == 0) continue;
        assert_true(depth[slot] >= depth[slot - 1]);
        if (depth[slot] == depth[slot - 1])
            assert_true(position[ga_rig_slot_node(r.rig, slot)] > position[ga_rig_slot_node(r.rig, slot - 1)]);
        else levels++;
    }
    assert_true(levels > 5); /* the generated tree is deep enough for this to mean something */
    free(position);
    free(depth);
    rt_stop(&r);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rig_slots_are_parent_first),
        cmocka_unit_test(test_pose_init_checks_memory),
        cmocka_unit_test(test_clip_duration_and_rest_for_unanimated_nodes),
        cmocka_unit_test(test_clip_skips_unusable_channels),
        cmocka_unit_test(test_clip_skips_unordered_key_times),
        cmocka_unit_test(test_later_channel_wins),
        cmocka_unit_test(test_allocations_use_the_allocator),
        cmocka_unit_test(test_invalid_arguments),
        cmocka_unit_test(test_garbage_cursor),
        cmocka_unit_test(test_singular_mesh_node),
        cmocka_unit_test(test_world_paths_agree_bit_for_bit),
        cmocka_unit_test(test_forced_kernel_paths),
        cmocka_unit_test(test_rig_slots_are_level_order),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
