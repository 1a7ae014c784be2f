/* Node hierarchy (parents, loops, scene roots, parent-first order) and matrix decomposition. */
#include "test_support.h"

#include "core/internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* ---- a hand-built node graph ---------------------------------------------------------------- */

typedef struct graph {
    ga_document doc;
    ga_node* nodes;
    uint32_t* children; /* children_of[i] stored consecutively */
    ga_scene scene;
    uint32_t scene_nodes[8];
    ga_arena arena;
    ts_diags diags;
    ga_diag_sink sink;
} graph;

/* `links` is a list of (parent, child) pairs in listed order. */
static graph* graph_new(uint32_t node_count, const uint32_t (*links)[2], uint32_t link_count) {
    graph* g = calloc(1, sizeof *g);
    assert_non_null(g);
    g->nodes = calloc(node_count ? node_count : 1, sizeof(ga_node));
    g->children = calloc(link_count ? link_count : 1, sizeof(uint32_t));
    assert_non_null(g->nodes);
    assert_non_null(g->children);
    uint32_t written = 0;
    for (uint32_t p = 0; p < node_count; p++) {
        g->nodes[p].parent = -1;
        g->nodes[p].children = g->children + written;
        for (uint32_t k = 0; k < link_count; k++)
            if (links[k][0] == p) g->children[written++] = links[k][1];
        g->nodes[p].children_count = (uint32_t)(g->children + written - g->nodes[p].children);
    }
    g->doc.nodes = g->nodes;
    g->doc.node_count = node_count;
    ga__arena_init(&g->arena, NULL);
    ga__sink_init(&g->sink, ts_collect, &g->diags, 0);
    return g;
}

static void graph_set_scene(graph* g, const uint32_t* nodes, uint32_t count) {
    memcpy(g->scene_nodes, nodes, count * sizeof(uint32_t));
    g->scene.nodes = g->scene_nodes;
    g->scene.node_count = count;
    g->doc.scenes = &g->scene;
    g->doc.scene_count = 1;
}

static void graph_free(graph* g) {
    ga__arena_free(&g->arena);
    free(g->nodes);
    free(g->children);
    free(g);
}

static ga_result build(graph* g) { return ga__build_hierarchy(&g->doc, g->nodes, &g->arena, &g->sink); }

static void expect_at(const graph* g, const char* code, const char* pointer) {
    if (!ts_has_at(&g->diags, code, pointer)) {
        ts_print(&g->diags);
        fail_msg("missing %s at %s", code, pointer);
    }
}

/* node_order is a permutation and every parent comes before its children. */
static void expect_parent_first(const graph* g) {
    uint32_t n = g->doc.node_count;
    uint32_t* position = malloc(n * sizeof(uint32_t));
    assert_non_null(position);
    assert_non_null(g->doc.node_order);
    for (uint32_t i = 0; i < n; i++) position[i] = UINT32_MAX;
    for (uint32_t i = 0; i < n; i++) {
        uint32_t node = g->doc.node_order[i];
        assert_true(node < n);
        assert_int_equal(position[node], UINT32_MAX);
        position[node] = i;
    }
    for (uint32_t i = 0; i < n; i++)
        if (g->nodes[i].parent >= 0) assert_true(position[g->nodes[i].parent] < position[i]);
    free(position);
}

/* ---- hierarchy ------------------------------------------------------------------------------ */

static void test_tree_parents_and_order(void** state) {
    (void)state;
    /* children listed before their parents' indices, to exercise the ordering */
    const uint32_t links[][2] = {{4, 0}, {4, 2}, {0, 1}, {2, 3}, {5, 4}};
    graph* g = graph_new(7, links, 5);
    const uint32_t roots[] = {5, 6};
    graph_set_scene(g, roots, 2);
    assert_int_equal(build(g), GA_SUCCESS);
    assert_int_equal(g->diags.count, 0);
    assert_int_equal(g->nodes[0].parent, 4);
    assert_int_equal(g->nodes[1].parent, 0);
    assert_int_equal(g->nodes[3].parent, 2);
    assert_int_equal(g->nodes[4].parent, 5);
    assert_int_equal(g->nodes[5].parent, -1);
    assert_int_equal(g->nodes[6].parent, -1);
    expect_parent_first(g);
    /* depth-first from the roots in index order, children in listed order */
    const uint32_t expected[] = {5, 4, 0, 1, 2, 3, 6};
    assert_memory_equal(g->doc.node_order, expected, sizeof expected);
    graph_free(g);
}

static void test_two_cycle(void** state) {
    (void)state;
    const uint32_t links[][2] = {{0, 1}, {1, 0}, {2, 0 + 3}};
    graph* g = graph_new(4, links, 3);
    assert_int_equal(build(g), GA_ERROR_INVALID_GLTF);
    expect_at(g, "NODE_LOOP", "/nodes/0");
    expect_at(g, "NODE_LOOP", "/nodes/1");
    assert_int_equal(g->diags.count, 2);
    /* the order array stays complete, a permutation */
    uint32_t seen = 0;
    for (uint32_t i = 0; i < 4; i++) seen |= 1u << g->doc.node_order[i];
    assert_int_equal(seen, 0xf);
    graph_free(g);
}

/* node_loop.gltf: 0 -> 1 -> 2 -> 0 */
static void test_three_cycle_like_validator(void** state) {
    (void)state;
    const uint32_t links[][2] = {{0, 1}, {1, 2}, {2, 0}};
    graph* g = graph_new(3, links, 3);
    assert_int_equal(build(g), GA_ERROR_INVALID_GLTF);
    expect_at(g, "NODE_LOOP", "/nodes/0");
    expect_at(g, "NODE_LOOP", "/nodes/1");
    expect_at(g, "NODE_LOOP", "/nodes/2");
    assert_int_equal(g->diags.count, 3);
    graph_free(g);
}

static void test_self_loop(void** state) {
    (void)state;
    const uint32_t links[][2] = {{1, 1}, {1, 2}};
    graph* g = graph_new(3, links, 2);
    assert_int_equal(build(g), GA_ERROR_INVALID_GLTF);
    expect_at(g, "NODE_LOOP", "/nodes/1");
    assert_int_equal(g->diags.count, 1); /* node 2 hangs below the loop but is not on it */
    graph_free(g);
}

/* node_parent_override.gltf: nodes 0 and 1 both list node 2. */
static void test_two_parents(void** state) {
    (void)state;
    const uint32_t links[][2] = {{0, 2}, {1, 2}};
    graph* g = graph_new(3, links, 2);
    assert_int_equal(build(g), GA_ERROR_INVALID_GLTF);
    expect_at(g, "NODE_PARENT_OVERRIDE", "/nodes/1/children/0");
    assert_int_equal(g->diags.count, 1);
    assert_int_equal(g->nodes[2].parent, 1); /* the later parent wins, as in the validator */
    expect_parent_first(g);
    graph_free(g);
}

static void test_duplicate_child(void** state) {
    (void)state;
    const uint32_t links[][2] = {{0, 1}, {0, 2}, {0, 1}};
    graph* g = graph_new(3, links, 3);
    assert_int_equal(build(g), GA_ERROR_INVALID_GLTF);
    expect_at(g, "NODE_PARENT_OVERRIDE", "/nodes/0/children/2");
    assert_int_equal(g->diags.count, 1);
    expect_parent_first(g); /* node 1 appears once */
    graph_free(g);
}

/* node_loop_scene.gltf, with the validator's exact report. */
static void test_loop_scene_like_validator(void** state) {
    (void)state;
    const uint32_t links[][2] = {{0, 0}, {1, 2}, {2, 1}, {3, 4}, {4, 5}, {5, 4}};
    graph* g = graph_new(6, links, 6);
    const uint32_t scene[] = {0, 1, 3};
    graph_set_scene(g, scene, 3);
    assert_int_equal(build(g), GA_ERROR_INVALID_GLTF);
    const char* expected[][2] = {
        {"NODE_PARENT_OVERRIDE", "/nodes/5/children/0"},
        {"SCENE_NON_ROOT_NODE", "/scenes/0/nodes/0"},
        {"SCENE_NON_ROOT_NODE", "/scenes/0/nodes/1"},
        {"NODE_LOOP", "/nodes/0"},
        {"NODE_LOOP", "/nodes/1"},
        {"NODE_LOOP", "/nodes/2"},
        {"NODE_LOOP", "/nodes/4"},
        {"NODE_LOOP", "/nodes/5"},
    };
    assert_int_equal(g->diags.count, 8);
    for (size_t i = 0; i < 8; i++) {
        assert_string_equal(g->diags.items[i].code, expected[i][0]);
        assert_string_equal(g->diags.items[i].pointer, expected[i][1]);
        assert_int_equal(g->diags.items[i].severity, GA_SEVERITY_ERROR);
    }
    graph_free(g);
}

static void test_scene_non_root(void** state) {
    (void)state;
    const uint32_t links[][2] = {{0, 1}};
    graph* g = graph_new(2, links, 1);
    const uint32_t scene[] = {0, 1, 9}; /* 9: unresolved, the parser's business */
    graph_set_scene(g, scene, 3);
    assert_int_equal(build(g), GA_ERROR_INVALID_GLTF);
    expect_at(g, "SCENE_NON_ROOT_NODE", "/scenes/0/nodes/1");
    assert_int_equal(g->diags.count, 1);
    graph_free(g);
}

static void test_unresolved_child_ignored(void** state) {
    (void)state;
    const uint32_t links[][2] = {{0, 7}, {0, 1}};
    graph* g = graph_new(2, links, 2);
    assert_int_equal(build(g), GA_SUCCESS);
    assert_int_equal(g->nodes[1].parent, 0);
    expect_parent_first(g);
    graph_free(g);
}

static void test_no_nodes(void** state) {
    (void)state;
    graph* g = graph_new(0, NULL, 0);
    assert_int_equal(build(g), GA_SUCCESS);
    assert_null(g->doc.node_order);
    graph_free(g);
}

static double seconds_now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

/* A 10^6-deep chain listed child-before-parent: linear time, no recursion. */
static void test_million_chain(void** state) {
    (void)state;
    const uint32_t n = 1000000;
    graph* g = graph_new(0, NULL, 0);
    free(g->nodes);
    free(g->children);
    g->nodes = calloc(n, sizeof(ga_node));
    g->children = malloc(n * sizeof(uint32_t));
    assert_non_null(g->nodes);
    assert_non_null(g->children);
    for (uint32_t i = 0; i < n; i++) {
        /* node i's parent is i + 1; node n - 1 is the root */
        g->nodes[i].parent = -1;
        g->children[i] = i ? i - 1 : 0;
        g->nodes[i].children = &g->children[i];
        g->nodes[i].children_count = i ? 1 : 0;
    }
    g->doc.nodes = g->nodes;
    g->doc.node_count = n;
    double start = seconds_now();
    assert_int_equal(build(g), GA_SUCCESS);
    /* Linear time is not asserted by a timer (speed belongs to bench/): a quadratic walk would run
     * for hours and hit the ctest timeout. */
    printf("10^6-node chain: %.3f s\n", seconds_now() - start);
    assert_int_equal(g->doc.node_order[0], n - 1);
    assert_int_equal(g->doc.node_order[n - 1], 0);
    expect_parent_first(g);

    /* close the chain into one big loop: every node is reported */
    g->children[0] = n - 1;
    g->nodes[0].children_count = 1;
    memset(&g->diags, 0, sizeof g->diags);
    ga__sink_init(&g->sink, ts_collect, &g->diags, 0);
    assert_int_equal(build(g), GA_ERROR_INVALID_GLTF);
    assert_int_equal(g->sink.errors, n);
    graph_free(g);
}

/* ---- matrix decomposition ------------------------------------------------------------------- */

/* T * R * S, column-major, from the quaternion (x, y, z, w). */
static void compose(const float t[3], const float q[4], const float s[3], float m[16]) {
    float x = q[0], y = q[1], z = q[2], w = q[3];
    float r[9] = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),
                  2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
                  2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y)};
    for (int c = 0; c < 3; c++) {
        for (int row = 0; row < 3; row++) m[4 * c + row] = r[3 * c + row] * s[c];
        m[4 * c + 3] = 0;
    }
    m[12] = t[0], m[13] = t[1], m[14] = t[2], m[15] = 1;
}

static void expect_roundtrip(const float m[16]) {
    float t[3], r[4], s[3], back[16];
    assert_true(ga__matrix_decompose(m, t, r, s));
    assert_true(fabsf(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3] - 1.0f) < 1e-6f);
    assert_true(r[3] >= 0.0f);
    compose(t, r, s, back);
    for (int i = 0; i < 16; i++) assert_true(fabsf(back[i] - m[i]) < 1e-5f * (1.0f + fabsf(m[i])));
}

static void test_decompose_identity_and_trs(void** state) {
    (void)state;
    const float identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    float t[3], r[4], s[3];
    assert_true(ga__matrix_decompose(identity, t, r, s));
    assert_true(t[0] == 0 && t[1] == 0 && t[2] == 0);
    assert_true(r[0] == 0 && r[1] == 0 && r[2] == 0 && r[3] == 1);
    assert_true(s[0] == 1 && s[1] == 1 && s[2] == 1);

    /* matrix_trs.gltf's matrix: scale (2, 1, 1) */
    const float scale2[16] = {2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    assert_true(ga__matrix_decompose(scale2, t, r, s));
    assert_true(s[0] == 2 && s[1] == 1 && s[2] == 1 && r[3] == 1);

    const float tq[3] = {1.5f, -2, 3}, sq[3] = {0.5f, 2, 3};
    const float q[4] = {0.18257419f, 0.36514837f, 0.54772256f, 0.73029674f};
    float m[16];
    compose(tq, q, sq, m);
    assert_true(ga__matrix_decompose(m, t, r, s));
    for (int i = 0; i < 3; i++) assert_true(fabsf(t[i] - tq[i]) < 1e-6f && fabsf(s[i] - sq[i]) < 1e-5f);
    for (int i = 0; i < 4; i++) assert_true(fabsf(r[i] - q[i]) < 1e-5f);
}

/* Rotations near 180 degrees take the non-trace branches of Shepperd's method. */
static void test_decompose_half_turns(void** state) {
    (void)state;
    const float quats[][4] = {
        {1, 0, 0, 0},      {0, 1, 0, 0}, {0, 0, 1, 0}, {0.70710677f, 0.70710677f, 0, 0}, {0.6f, 0, 0.8f, 0.0001f},
        {0, 0.8f, 0.6f, 0}};
    const float t[3] = {0, 0, 0}, s[3] = {1, 2, 4};
    for (size_t i = 0; i < sizeof quats / sizeof quats[0]; i++) {
        float m[16];
        compose(t, quats[i], s, m);
        expect_roundtrip(m);
    }
}

static void test_decompose_mirror(void** state) {
    (void)state;
    const float mirror[16] = {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, 6, 7, 1};
    float t[3], r[4], s[3];
    assert_true(ga__matrix_decompose(mirror, t, r, s));
    assert_true(s[0] == -1 && s[1] == 1 && s[2] == 1);
    assert_true(t[0] == 5 && t[1] == 6 && t[2] == 7);
    expect_roundtrip(mirror);
    const float flip_y[16] = {1, 0, 0, 0, 0, -3, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    assert_true(ga__matrix_decompose(flip_y, t, r, s));
    assert_true(s[0] < 0); /* det < 0 is always expressed on x */
    expect_roundtrip(flip_y);
}

static void test_decompose_rejects(void** state) {
    (void)state;
    float t[3], r[4], s[3];
    /* matrix_indecomposable.gltf: all ones */
    const float ones[16] = {1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1};
    assert_false(ga__matrix_decompose(ones, t, r, s));
    const float projective[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.5f, 0, 0, 0, 1};
    assert_false(ga__matrix_decompose(projective, t, r, s));
    const float w2[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 2};
    assert_false(ga__matrix_decompose(w2, t, r, s));
    const float zero_axis[16] = {1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    assert_false(ga__matrix_decompose(zero_axis, t, r, s));
    const float shear[16] = {1, 0, 0, 0, 0.5f, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    assert_false(ga__matrix_decompose(shear, t, r, s));
    const float tiny_shear[16] = {1, 0, 0, 0, 1e-3f, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    assert_false(ga__matrix_decompose(tiny_shear, t, r, s));
    const float nan_m[16] = {NAN, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    assert_false(ga__matrix_decompose(nan_m, t, r, s));
    /* within tolerance: float rounding noise is still TRS */
    const float noisy[16] = {1, 1e-7f, 0, 1e-7f, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    assert_true(ga__matrix_decompose(noisy, t, r, s));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tree_parents_and_order),
        cmocka_unit_test(test_two_cycle),
        cmocka_unit_test(test_three_cycle_like_validator),
        cmocka_unit_test(test_self_loop),
        cmocka_unit_test(test_two_parents),
        cmocka_unit_test(test_duplicate_child),
        cmocka_unit_test(test_loop_scene_like_validator),
        cmocka_unit_test(test_scene_non_root),
        cmocka_unit_test(test_unresolved_child_ignored),
        cmocka_unit_test(test_no_nodes),
        cmocka_unit_test(test_million_chain),
        cmocka_unit_test(test_decompose_identity_and_trs),
        cmocka_unit_test(test_decompose_half_turns),
        cmocka_unit_test(test_decompose_mirror),
        cmocka_unit_test(test_decompose_rejects),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
