/* Pose banks and pose operations: bank sizes and arrays, create/destroy, reset, copy, ga_sample_ex
 * (flags 0 is ga_sample; GA_SAMPLE_TARGETS_ONLY writes exactly the clip's targets), the node <-> slot
 * maps in both directions, and the name lookups. Public API only. */
#include "test_support.h"
#include "rt_fixture.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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

/* Nodes: 0 "root" (mesh with 3 morph targets, children 1, 2), 1 "arm" (translation + rotation
 * animated), 2 "leg" (static, with rest TRS), 3 "lone" (weights-free root, scale animated). */
static ga_document* pose_document(void) {
    rt_builder* b = calloc(1, sizeof *b);
    const float times[] = { 0.0f, 1.0f };
    const float translations[] = { 0, 0, 0, 2, 4, 6 };
    const float rotations[] = { 0, 0, 0, 1, 0, 0.70710678f, 0, 0.70710678f };
    const float weights[] = { 0, 0, 0, 1, 0.5f, 0.25f };
    const float scales[] = { 1, 1, 1, 3, 3, 3 };
    int in = rt_floats(b, times, 2, "SCALAR"), t = rt_floats(b, translations, 2, "VEC3");
    int r = rt_floats(b, rotations, 2, "VEC4"), w = rt_floats(b, weights, 6, "SCALAR"),
        s = rt_floats(b, scales, 2, "VEC3");
    /* A morph target needs an attribute to count (an empty one is EMPTY_ENTITY and no target). */
    int p = rt_floats(b, translations, 2, "VEC3");
    char* rest = ts_format(
        "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":%d},\"targets\":[{\"POSITION\":%d},"
        "{\"POSITION\":%d},{\"POSITION\":%d}]}],\"weights\":[0.1,0.2,0.3]}],"
        "\"nodes\":[{\"name\":\"root\",\"mesh\":0,\"children\":[1,2]},{\"name\":\"arm\"},"
        "{\"name\":\"leg\",\"translation\":[1,2,3],\"scale\":[2,2,2]},{\"name\":\"lone\"}],"
        "\"scenes\":[{\"nodes\":[0,3]}],"
        "\"animations\":[{\"name\":\"walk\",\"samplers\":[{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d},"
        "{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d}],"
        "\"channels\":[{\"sampler\":0,\"target\":{\"node\":1,\"path\":\"translation\"}},"
        "{\"sampler\":1,\"target\":{\"node\":1,\"path\":\"rotation\"}},"
        "{\"sampler\":2,\"target\":{\"node\":0,\"path\":\"weights\"}},"
        "{\"sampler\":3,\"target\":{\"node\":3,\"path\":\"scale\"}}]},"
        "{\"name\":\"walk\",\"samplers\":[{\"input\":%d,\"output\":%d}],"
        "\"channels\":[{\"sampler\":0,\"target\":{\"node\":2,\"path\":\"scale\"}}]},"
        "{\"samplers\":[{\"input\":%d,\"output\":%d}],"
        "\"channels\":[{\"sampler\":0,\"target\":{\"node\":2,\"path\":\"scale\"}}]}]",
        p, p, p, p, in, t, in, r, in, w, in, s, in, s, in, s);
    ga_document* doc = rt_load(b, rest);
    free(rest);
    free(b);
    return doc;
}

static void test_banks(void** state) {
    (void)state;
    rt_runtime r;
    rt_start(&r, pose_document());
    assert_int_equal(ga_rig_bank_floats(r.rig, GA_BANK_TRANSLATION), 12);
    assert_int_equal(ga_rig_bank_floats(r.rig, GA_BANK_ROTATION), 16);
    assert_int_equal(ga_rig_bank_floats(r.rig, GA_BANK_SCALE), 12);
    assert_int_equal(ga_rig_bank_floats(r.rig, GA_BANK_WEIGHTS), 3);
    assert_int_equal(ga_rig_bank_floats(r.rig, GA_BANK_PROPERTY), 0);
    assert_int_equal(ga_rig_bank_floats(r.rig, GA_BANK_COUNT), 0);
    assert_int_equal(ga_rig_bank_floats(NULL, GA_BANK_ROTATION), 0);
    assert_ptr_equal(ga_pose_bank(&r.pose, GA_BANK_TRANSLATION), r.pose.translations);
    assert_ptr_equal(ga_pose_bank(&r.pose, GA_BANK_ROTATION), r.pose.rotations);
    assert_ptr_equal(ga_pose_bank(&r.pose, GA_BANK_SCALE), r.pose.scales);
    assert_ptr_equal(ga_pose_bank(&r.pose, GA_BANK_WEIGHTS), r.pose.weights);
    assert_null(ga_pose_bank(&r.pose, GA_BANK_PROPERTY)); /* empty today */
    assert_null(r.pose.properties);
    assert_null(ga_pose_bank(&r.pose, GA_BANK_COUNT));
    assert_null(ga_pose_bank(NULL, GA_BANK_ROTATION));
    /* banks are 16-byte aligned and do not overlap */
    for (uint32_t bank = 0; bank < GA_BANK_WEIGHTS; bank++) {
        const float* a = ga_pose_bank(&r.pose, (ga_bank)bank);
        const float* next = ga_pose_bank(&r.pose, (ga_bank)(bank + 1));
        assert_int_equal((uintptr_t)a & 15u, 0);
        assert_true(a + ga_rig_bank_floats(r.rig, (ga_bank)bank) <= next);
    }
    const float* weights = ga_pose_bank(&r.pose, GA_BANK_WEIGHTS);
    assert_true((const char*)(weights + 3) <= (const char*)r.memory + ga_pose_bytes(r.rig));
    rt_stop(&r);
}

static void test_create_reset_copy_destroy(void** state) {
    (void)state;
    rt_runtime r;
    rt_start(&r, pose_document());
    counting c = { 0, 0 };
    ga_allocator allocator;
    memset(&allocator, 0, sizeof allocator);
    allocator.alloc = counting_alloc;
    allocator.free = counting_free;
    allocator.user = &c;
    ga_pose a, b;
    assert_int_equal(ga_pose_create(r.rig, &allocator, &a), GA_SUCCESS);
    assert_int_equal(c.total, 1); /* one allocation */
    assert_int_equal(ga_pose_create(r.rig, NULL, &b), GA_SUCCESS);
    /* created at rest: the same floats as ga_pose_init's pose */
    for (uint32_t bank = 0; bank < GA_BANK_COUNT; bank++) {
        const uint32_t n = ga_rig_bank_floats(r.rig, (ga_bank)bank);
        if (n)
            assert_memory_equal(ga_pose_bank(&a, (ga_bank)bank), ga_pose_bank(&r.pose, (ga_bank)bank),
                                n * sizeof(float));
    }
    const uint32_t leg = (uint32_t)ga_rig_node_slot(r.rig, 2);
    assert_true(a.translations[3 * leg + 2] == 3.0f);
    assert_true(a.weights[1] == 0.2f); /* mesh.weights */
    ga_sample(r.clip, 0.5f, NULL, &a);
    assert_true(a.weights[0] == 0.5f);
    ga_pose_copy(r.rig, &a, &b);
    for (uint32_t bank = 0; bank < GA_BANK_COUNT; bank++) {
        const uint32_t n = ga_rig_bank_floats(r.rig, (ga_bank)bank);
        if (n) assert_memory_equal(ga_pose_bank(&a, (ga_bank)bank), ga_pose_bank(&b, (ga_bank)bank), n * sizeof(float));
    }
    ga_pose_reset(r.rig, &a);
    assert_true(a.weights[0] == 0.1f);
    assert_true(b.weights[0] == 0.5f);
    ga_pose_copy(r.rig, &a, &a); /* to itself: no change */
    assert_true(a.weights[0] == 0.1f);
    ga_pose_destroy(&allocator, &a);
    assert_int_equal(c.live, 0);
    assert_null(a.translations);
    ga_pose_destroy(&allocator, &a); /* a zeroed pose: nothing */
    ga_pose_destroy(NULL, &b);
    ga_pose_destroy(NULL, NULL);
    assert_int_equal(ga_pose_create(NULL, NULL, &a), GA_ERROR_INVALID_ARGUMENT);
    assert_null(a.translations);
    assert_int_equal(ga_pose_create(r.rig, NULL, NULL), GA_ERROR_INVALID_ARGUMENT);
    rt_stop(&r);
}

/* A rig without nodes: an empty pose, no allocation. */
static void test_create_empty(void** state) {
    (void)state;
    ga_document* doc = NULL;
    assert_int_equal(ts_load_json("{\"asset\":{\"version\":\"2.0\"}}", NULL, &doc), GA_SUCCESS);
    ga_rig* rig = NULL;
    assert_int_equal(ga_rig_create(doc, NULL, &rig), GA_SUCCESS);
    counting c = { 0, 0 };
    ga_allocator allocator;
    memset(&allocator, 0, sizeof allocator);
    allocator.alloc = counting_alloc;
    allocator.free = counting_free;
    allocator.user = &c;
    ga_pose pose;
    assert_int_equal(ga_pose_create(rig, &allocator, &pose), GA_SUCCESS);
    assert_int_equal(c.total, 0);
    for (uint32_t bank = 0; bank < GA_BANK_COUNT; bank++) assert_null(ga_pose_bank(&pose, (ga_bank)bank));
    ga_pose_destroy(&allocator, &pose);
    ga_rig_free(rig);
    ga_document_free(doc);
}

static void fill(ga_pose* pose, const ga_rig* rig, float value) {
    for (uint32_t bank = 0; bank < GA_BANK_COUNT; bank++) {
        float* data = ga_pose_bank(pose, (ga_bank)bank);
        for (uint32_t i = 0; i < ga_rig_bank_floats(rig, (ga_bank)bank); i++) data[i] = value;
    }
}

static void test_sample_ex(void** state) {
    (void)state;
    rt_runtime r;
    rt_start(&r, pose_document());
    ga_pose full, ex, only;
    assert_int_equal(ga_pose_create(r.rig, NULL, &full), GA_SUCCESS);
    assert_int_equal(ga_pose_create(r.rig, NULL, &ex), GA_SUCCESS);
    assert_int_equal(ga_pose_create(r.rig, NULL, &only), GA_SUCCESS);
    const ga_clip_target* targets = ga_clip_targets(r.clip);
    const uint32_t target_count = ga_clip_target_count(r.clip);
    assert_int_equal(target_count, 4);
    const float sentinel = -12345.5f;
    for (int step = 0; step <= 12; step++) {
        const float time = (float)step / 10.0f;
        fill(&full, r.rig, 7.0f);
        fill(&ex, r.rig, 9.0f);
        fill(&only, r.rig, sentinel);
        ga_sample(r.clip, time, NULL, &full);
        ga_sample_ex(r.clip, time, NULL, 0, &ex);
        ga_sample_ex(r.clip, time, NULL, GA_SAMPLE_TARGETS_ONLY, &only);
        for (uint32_t bank = 0; bank < GA_BANK_COUNT; bank++) {
            const uint32_t n = ga_rig_bank_floats(r.rig, (ga_bank)bank);
            const float* f = ga_pose_bank(&full, (ga_bank)bank);
            const float* e = ga_pose_bank(&ex, (ga_bank)bank);
            const float* o = ga_pose_bank(&only, (ga_bank)bank);
            if (n) assert_memory_equal(f, e, n * sizeof(float)); /* flags 0 == ga_sample */
            for (uint32_t i = 0; i < n; i++) {
                int targeted = 0;
                for (uint32_t t = 0; t < target_count; t++)
                    if (targets[t].bank == bank && i >= targets[t].offset && i < targets[t].offset + targets[t].width)
                        targeted = 1;
                if (targeted)
                    assert_true(memcmp(&o[i], &f[i], sizeof(float)) == 0);
                else
                    assert_true(o[i] == sentinel);
            }
        }
    }
    /* with a cursor, sequentially: the same */
    uint32_t cursor[8] = { 0 };
    fill(&only, r.rig, sentinel);
    ga_sample_ex(r.clip, 0.25f, cursor, GA_SAMPLE_TARGETS_ONLY, &only);
    ga_sample(r.clip, 0.25f, NULL, &full);
    const uint32_t arm = (uint32_t)ga_rig_node_slot(r.rig, 1), leg = (uint32_t)ga_rig_node_slot(r.rig, 2);
    assert_memory_equal(only.translations + 3 * arm, full.translations + 3 * arm, 3 * sizeof(float));
    assert_true(only.translations[3 * leg] == sentinel);
    ga_sample_ex(NULL, 0.0f, NULL, 0, &only);
    ga_sample_ex(r.clip, 0.0f, NULL, 0, NULL);
    ga_pose_destroy(NULL, &full);
    ga_pose_destroy(NULL, &ex);
    ga_pose_destroy(NULL, &only);
    rt_stop(&r);
}

static void test_slot_node_maps(void** state) {
    (void)state;
    rt_runtime r;
    rt_start(&r, pose_document());
    const uint32_t n = ga_rig_node_count(r.rig);
    for (uint32_t slot = 0; slot < n; slot++) {
        const int32_t node = ga_rig_slot_node(r.rig, slot);
        assert_true(node >= 0 && (uint32_t)node < n);
        assert_int_equal(ga_rig_node_slot(r.rig, (uint32_t)node), (int32_t)slot);
    }
    assert_int_equal(ga_rig_slot_node(r.rig, n), -1);
    assert_int_equal(ga_rig_node_slot(r.rig, n), -1);
    assert_int_equal(ga_rig_slot_node(NULL, 0), -1);
    assert_int_equal(ga_rig_node_slot(NULL, 0), -1);
    rt_stop(&r);
}

static void test_find_by_name(void** state) {
    (void)state;
    ga_document* doc = pose_document();
    assert_int_equal(ga_document_find_node(doc, "root"), 0);
    assert_int_equal(ga_document_find_node(doc, "leg"), 2);
    assert_int_equal(ga_document_find_node(doc, "lone"), 3);
    assert_int_equal(ga_document_find_node(doc, "le"), -1);
    assert_int_equal(ga_document_find_node(doc, "legs"), -1);
    assert_int_equal(ga_document_find_node(doc, "LEG"), -1);
    assert_int_equal(ga_document_find_animation(doc, "walk"), 0); /* the first of two */
    assert_int_equal(ga_document_find_animation(doc, "run"), -1);
    assert_int_equal(ga_document_find_animation(doc, ""), 2); /* the unnamed one */
    assert_int_equal(ga_document_find_node(doc, ""), -1);     /* every node is named */
    assert_int_equal(ga_document_find_node(doc, NULL), -1);
    assert_int_equal(ga_document_find_node(NULL, "root"), -1);
    assert_int_equal(ga_document_find_animation(NULL, "walk"), -1);
    ga_document_free(doc);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_banks),          cmocka_unit_test(test_create_reset_copy_destroy),
        cmocka_unit_test(test_create_empty),   cmocka_unit_test(test_sample_ex),
        cmocka_unit_test(test_slot_node_maps), cmocka_unit_test(test_find_by_name),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
