/* ga_diff (src/offline/diff.c): identical animations give 0; known perturbations give their analytic
 * errors (a root moved by d, a joint turned by theta, a leaf turned about its own origin that only the
 * shell points see, a scale, morph weights); the sample times and the statistics; matching by name
 * across reordered and extra nodes; raw clips; bad options and arguments. Fixtures are written with
 * ga_writer (or JSON for morph weights) and loaded back. */
#include "test_support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TD_PI 3.14159265358979323846

/* |actual - expected| <= tolerance, printing both on failure (in double: cmocka's float assert is float). */
static void near_at(double actual, double expected, double tolerance, const char* file, int line) {
    if (fabs(actual - expected) <= tolerance) return;
    print_error("%.17g is not within %g of %.17g\n", actual, tolerance, expected);
    _fail(file, line);
}
#define assert_near(actual, expected, tolerance) near_at((actual), (expected), (tolerance), __FILE__, __LINE__)

static void unused_free(void* user, void* ptr) {
    (void)user;
    (void)ptr;
}

/* ---- fixture: root -> joint -> leaf ---------------------------------------------------------- */

typedef struct chain_params {
    float root_offset[3]; /* added to every root translation key */
    float root_scale;     /* static root scale (0: none) */
    float root_scale3[3]; /* a non-uniform (or mirroring) static root scale instead (x 0: none) */
    double joint_extra;   /* degrees added to the joint's rotation keys (about z) */
    double leaf_extra;    /* degrees added to the leaf's rotation keys (about x, its own axis) */
    int reversed;         /* nodes written leaf, joint, root instead of root, joint, leaf */
    int extra_parent;     /* an unnamed identity node above the root (as gltfpack's dequantization nodes) */
    uint32_t root_keys;   /* root translation keys at t = 0, 1, 2, ... (0: 2) */
    int spike_key;        /* when >= 0, root_offset is added to this root key only */
} chain_params;

typedef struct chain {
    void* glb;
    ga_document* doc;
    uint32_t root, joint, leaf;
} chain;

static void axis_rotation(int axis, double degrees, float* q) {
    q[0] = q[1] = q[2] = 0.0f;
    q[axis] = (float)sin(degrees * TD_PI / 360.0);
    q[3] = (float)cos(degrees * TD_PI / 360.0);
}

static void build_chain(const chain_params* p, chain* c) {
    ga_writer* w = NULL;
    assert_int_equal(ga_writer_create(NULL, &w), GA_SUCCESS);
    const float up[3] = {0.0f, 1.0f, 0.0f};
    float scale[3] = {p->root_scale, p->root_scale, p->root_scale};
    if (p->root_scale3[0] != 0) memcpy(scale, p->root_scale3, sizeof scale);
    const int scaled = p->root_scale > 0 || p->root_scale3[0] != 0;
    uint32_t extra = 0;
    if (p->extra_parent) assert_int_equal(ga_writer_add_node(w, NULL, NULL, NULL, NULL, &extra), GA_SUCCESS);
    if (p->reversed) {
        assert_int_equal(ga_writer_add_node(w, "leaf", up, NULL, NULL, &c->leaf), GA_SUCCESS);
        assert_int_equal(ga_writer_add_node(w, "joint", up, NULL, NULL, &c->joint), GA_SUCCESS);
        assert_int_equal(ga_writer_add_node(w, "root", NULL, NULL, scaled ? scale : NULL, &c->root), GA_SUCCESS);
    } else {
        assert_int_equal(ga_writer_add_node(w, "root", NULL, NULL, scaled ? scale : NULL, &c->root), GA_SUCCESS);
        assert_int_equal(ga_writer_add_node(w, "joint", up, NULL, NULL, &c->joint), GA_SUCCESS);
        assert_int_equal(ga_writer_add_node(w, "leaf", up, NULL, NULL, &c->leaf), GA_SUCCESS);
    }
    assert_int_equal(ga_writer_add_child(w, c->root, c->joint), GA_SUCCESS);
    assert_int_equal(ga_writer_add_child(w, c->joint, c->leaf), GA_SUCCESS);
    uint32_t top = c->root;
    if (p->extra_parent) {
        assert_int_equal(ga_writer_add_child(w, extra, c->root), GA_SUCCESS);
        top = extra;
    }
    assert_int_equal(ga_writer_add_scene(w, NULL, &top, 1, NULL), GA_SUCCESS);
    uint32_t animation = 0;
    assert_int_equal(ga_writer_add_animation(w, "move", &animation), GA_SUCCESS);

    enum { MAX_KEYS = 128 };
    const uint32_t n = p->root_keys ? p->root_keys : 2;
    assert_true(n <= MAX_KEYS);
    float times[MAX_KEYS], moves[3 * MAX_KEYS];
    for (uint32_t k = 0; k < n; k++) {
        times[k] = (float)k;
        const int offset = p->spike_key < 0 || (uint32_t)p->spike_key == k;
        moves[3 * k] = 0.5f * (float)k + (offset ? p->root_offset[0] : 0.0f);
        moves[3 * k + 1] = offset ? p->root_offset[1] : 0.0f;
        moves[3 * k + 2] = offset ? p->root_offset[2] : 0.0f;
    }
    ga_writer_channel t = {c->root, GA_PATH_TRANSLATION, GA_INTERPOLATION_LINEAR, times, n, moves, GA_COMPONENT_FLOAT};
    assert_int_equal(ga_writer_add_channel(w, animation, &t, NULL), GA_SUCCESS);
    float joint_keys[8], leaf_keys[8];
    axis_rotation(2, 20.0 + p->joint_extra, joint_keys);
    axis_rotation(2, 40.0 + p->joint_extra, joint_keys + 4);
    axis_rotation(0, 10.0 + p->leaf_extra, leaf_keys);
    axis_rotation(0, 30.0 + p->leaf_extra, leaf_keys + 4);
    ga_writer_channel r = {c->joint, GA_PATH_ROTATION, GA_INTERPOLATION_LINEAR, times,
                           2,        joint_keys,       GA_COMPONENT_FLOAT};
    assert_int_equal(ga_writer_add_channel(w, animation, &r, NULL), GA_SUCCESS);
    r.node = c->leaf;
    r.values = leaf_keys;
    assert_int_equal(ga_writer_add_channel(w, animation, &r, NULL), GA_SUCCESS);

    size_t size = 0;
    assert_int_equal(ga_writer_write_glb_memory(w, &c->glb, &size), GA_SUCCESS);
    ga_writer_free(w);
    ts_diags diags;
    c->doc = NULL;
    const ga_result result = ts_load_bytes(c->glb, size, &diags, &c->doc);
    if (result != GA_SUCCESS) ts_print(&diags);
    assert_int_equal(result, GA_SUCCESS);
}

static void free_chain(chain* c) {
    ga_document_free(c->doc);
    ga_writer_free_memory(NULL, c->glb);
}

static chain_params base_params(void) {
    chain_params p;
    memset(&p, 0, sizeof p);
    p.spike_key = -1;
    return p;
}

/* The report's pair of A's node `node`. */
static const ga_diff_node* pair_of(const ga_diff_report* r, uint32_t node) {
    for (uint32_t i = 0; i < r->node_count; i++)
        if (r->nodes[i].node_a == (int32_t)node) return &r->nodes[i];
    fail_msg("node %u is not matched", node);
    return NULL;
}

static ga_diff_report* run_diff(const chain* a, const chain* b, const ga_diff_options* options) {
    ga_diff_report* report = NULL;
    ts_diags diags;
    memset(&diags, 0, sizeof diags);
    ga_diff_options o;
    memset(&o, 0, sizeof o);
    if (options) o = *options;
    o.diagnostic = ts_collect;
    o.diagnostic_user = &diags;
    const ga_result result = ga_diff(a->doc, 0, b->doc, 0, &o, &report);
    if (result != GA_SUCCESS) ts_print(&diags);
    assert_int_equal(result, GA_SUCCESS);
    assert_non_null(report);
    return report;
}

/* ---- identical ------------------------------------------------------------------------------- */

static void test_identical_is_zero(void** state) {
    (void)state;
    chain_params p = base_params();
    chain a, b;
    build_chain(&p, &a);
    build_chain(&p, &b);
    ga_diff_report* r = run_diff(&a, &b, NULL);
    assert_int_equal(r->node_count, 3);
    assert_int_equal(r->unmatched_a, 0);
    assert_int_equal(r->unmatched_b, 0);
    assert_true(r->time_count >= 3);
    for (int m = 0; m < GA_DIFF_MEASURE_COUNT; m++) {
        assert_true(r->stats[m].max == 0.0);
        assert_true(r->stats[m].p99 == 0.0);
        assert_true(r->stats[m].mean == 0.0);
    }
    assert_true(r->under_threshold == 1.0);
    for (uint32_t i = 0; i < r->node_count; i++)
        for (uint32_t t = 0; t < r->time_count; t++)
            for (int m = 0; m < GA_DIFF_MEASURE_COUNT; m++)
                assert_true(ga_diff_error(r, i, t, (ga_diff_measure)m) == 0.0f);
    assert_true(r->shell == 0.03 && r->threshold == 0.0001 && r->fps == 0.0);
    ga_diff_report_free(r);
    /* the same document against itself, also the rest pose */
    ga_diff_report* self = NULL;
    assert_int_equal(ga_diff(a.doc, 0, a.doc, 0, NULL, &self), GA_SUCCESS);
    assert_true(self->stats[GA_DIFF_POSITION].max == 0.0);
    ga_diff_report_free(self);
    assert_int_equal(ga_diff(a.doc, -1, b.doc, -1, NULL, &self), GA_SUCCESS);
    assert_int_equal(self->time_count, 1);
    assert_true(self->times[0] == 0.0f);
    assert_true(self->stats[GA_DIFF_POSITION].max == 0.0);
    ga_diff_report_free(self);
    free_chain(&a);
    free_chain(&b);
}

/* ---- known perturbations --------------------------------------------------------------------- */

/* The root moved by d = (0.3, 0, -0.4): every node, origin and shell points, is |d| = 0.5 away; no
 * rotation or scale error. */
static void test_root_translation(void** state) {
    (void)state;
    chain_params p = base_params();
    chain a, b;
    build_chain(&p, &a);
    p.root_offset[0] = 0.3f;
    p.root_offset[2] = -0.4f;
    build_chain(&p, &b);
    ga_diff_report* r = run_diff(&a, &b, NULL);
    const double d = sqrt((double)0.3f * 0.3f + (double)0.4f * 0.4f);
    for (uint32_t i = 0; i < 3; i++) {
        const ga_diff_node* n = &r->nodes[i];
        assert_near(n->stats[GA_DIFF_ORIGIN].max, d, 1e-6);
        assert_near(n->stats[GA_DIFF_ORIGIN].mean, d, 1e-6);
        assert_near(n->stats[GA_DIFF_POSITION].max, d, 1e-6);
        assert_near(n->stats[GA_DIFF_POSITION].p99, d, 1e-6);
        assert_true(n->stats[GA_DIFF_ROTATION].max < 1e-4);
        assert_true(n->stats[GA_DIFF_SCALE].max < 1e-6);
        assert_true(n->under_threshold == 0.0);
    }
    assert_near(r->stats[GA_DIFF_POSITION].max, d, 1e-6);
    assert_true(r->under_threshold == 0.0);
    ga_diff_report_free(r);
    free_chain(&a);
    free_chain(&b);
}

/* The joint turned by theta about z: the joint's origin stays, its child's origin (1 m away) moves by
 * the chord 2 sin(theta / 2); both world rotations are theta off. */
static void test_joint_rotation(void** state) {
    (void)state;
    const double theta = 12.0;
    chain_params p = base_params();
    chain a, b;
    build_chain(&p, &a);
    p.joint_extra = theta;
    build_chain(&p, &b);
    ga_diff_report* r = run_diff(&a, &b, NULL);
    const double chord = 2.0 * sin(theta * TD_PI / 360.0);
    const ga_diff_node* root = pair_of(r, a.root);
    const ga_diff_node* joint = pair_of(r, a.joint);
    const ga_diff_node* leaf = pair_of(r, a.leaf);
    assert_true(root->stats[GA_DIFF_POSITION].max < 1e-6);
    assert_true(joint->stats[GA_DIFF_ORIGIN].max < 1e-6);
    assert_near(joint->stats[GA_DIFF_ROTATION].max, theta, 1e-4);
    assert_near(joint->stats[GA_DIFF_ROTATION].mean, theta, 1e-4);
    /* the joint's shell points: its x and y axes turn about z, 0.03 m out */
    assert_near(joint->stats[GA_DIFF_POSITION].max, 0.03 * chord, 1e-7);
    assert_near(leaf->stats[GA_DIFF_ORIGIN].max, chord, 1e-6);
    assert_near(leaf->stats[GA_DIFF_ORIGIN].mean, chord, 1e-6);
    assert_near(leaf->stats[GA_DIFF_ROTATION].max, theta, 1e-4);
    assert_true(leaf->stats[GA_DIFF_POSITION].max >= chord - 1e-6);
    assert_true(leaf->stats[GA_DIFF_SCALE].max < 1e-6);
    /* the worst sample is the leaf's */
    assert_int_equal(r->stats[GA_DIFF_ORIGIN].max_node, (int32_t)a.leaf);
    assert_near(r->stats[GA_DIFF_ORIGIN].max, chord, 1e-6);
    ga_diff_report_free(r);
    free_chain(&a);
    free_chain(&b);
}

/* The leaf turned about its own origin: no origin moves, only the shell points do, by
 * 2 shell sin(phi / 2) (its y and z axes turn about x). */
static void test_shell_catches_leaf_rotation(void** state) {
    (void)state;
    const double phi = 5.0;
    chain_params p = base_params();
    chain a, b;
    build_chain(&p, &a);
    p.leaf_extra = phi;
    build_chain(&p, &b);
    ga_diff_report* r = run_diff(&a, &b, NULL);
    assert_true(r->stats[GA_DIFF_ORIGIN].max < 1e-6);
    const ga_diff_node* leaf = pair_of(r, a.leaf);
    const double expected = 2.0 * 0.03 * sin(phi * TD_PI / 360.0);
    assert_near(leaf->stats[GA_DIFF_POSITION].max, expected, 1e-7);
    assert_near(leaf->stats[GA_DIFF_ROTATION].max, phi, 1e-4);
    assert_true(pair_of(r, a.joint)->stats[GA_DIFF_POSITION].max < 1e-7);
    assert_int_equal(r->stats[GA_DIFF_POSITION].max_node, (int32_t)a.leaf);
    assert_true(expected > 0.0001); /* over the default threshold: seen */
    assert_true(r->under_threshold < 1.0);
    ga_diff_report_free(r);
    /* a larger shell scales it */
    ga_diff_options o;
    memset(&o, 0, sizeof o);
    o.shell = 0.5;
    r = run_diff(&a, &b, &o);
    assert_near(pair_of(r, a.leaf)->stats[GA_DIFF_POSITION].max, 2.0 * 0.5 * sin(phi * TD_PI / 360.0), 1e-6);
    assert_true(r->shell == 0.5);
    ga_diff_report_free(r);
    free_chain(&a);
    free_chain(&b);
}

/* The root scaled by 1.25: every world axis is 25 % longer, relative error 0.25 / 1.25; the joint
 * (1 m up) is 0.25 m off. */
static void test_scale(void** state) {
    (void)state;
    chain_params p = base_params();
    chain a, b;
    p.root_scale = 1.0f;
    build_chain(&p, &a);
    p.root_scale = 1.25f;
    build_chain(&p, &b);
    ga_diff_report* r = run_diff(&a, &b, NULL);
    for (uint32_t i = 0; i < 3; i++) assert_near(r->nodes[i].stats[GA_DIFF_SCALE].max, 0.2, 1e-6);
    assert_true(pair_of(r, a.root)->stats[GA_DIFF_ORIGIN].max < 1e-7);
    assert_near(pair_of(r, a.joint)->stats[GA_DIFF_ORIGIN].max, 0.25, 1e-6);
    assert_true(r->stats[GA_DIFF_ROTATION].max < 1e-4); /* uniform scale: no rotation */
    ga_diff_report_free(r);
    free_chain(&a);
    free_chain(&b);
}

/* Under a non-uniform parent scale (2, 0.5, 1) the world 3x3 of the joint is S R: its polar rotation is
 * still R, so the rotation error stays theta (the axis lengths do change: S scales the turned axes). */
static void test_rotation_under_nonuniform_scale(void** state) {
    (void)state;
    const double theta = 7.5;
    chain_params p = base_params();
    p.root_scale3[0] = 2.0f;
    p.root_scale3[1] = 0.5f;
    p.root_scale3[2] = 1.0f;
    chain a, b;
    build_chain(&p, &a);
    p.joint_extra = theta;
    build_chain(&p, &b);
    ga_diff_report* r = run_diff(&a, &b, NULL);
    assert_near(pair_of(r, a.joint)->stats[GA_DIFF_ROTATION].max, theta, 1e-4);
    assert_near(pair_of(r, a.joint)->stats[GA_DIFF_ROTATION].mean, theta, 1e-4);
    assert_near(pair_of(r, a.leaf)->stats[GA_DIFF_ROTATION].max, theta, 1e-4);
    assert_true(pair_of(r, a.root)->stats[GA_DIFF_ROTATION].max < 1e-6);
    /* the joint's world axes are rotated, then scaled by (2, 0.5, 1): their lengths change */
    assert_true(pair_of(r, a.joint)->stats[GA_DIFF_SCALE].max > 0.01);
    ga_diff_report_free(r);
    free_chain(&a);
    free_chain(&b);
    /* a mirrored parent (scale -1, 1, 1: a reflection, taken as -1 x a rotation) changes nothing */
    p.root_scale3[0] = -1.0f;
    p.root_scale3[1] = 1.0f;
    p.joint_extra = 0.0;
    build_chain(&p, &a);
    p.joint_extra = theta;
    build_chain(&p, &b);
    r = run_diff(&a, &b, NULL);
    assert_near(pair_of(r, a.joint)->stats[GA_DIFF_ROTATION].max, theta, 1e-4);
    assert_near(pair_of(r, a.leaf)->stats[GA_DIFF_ROTATION].max, theta, 1e-4);
    assert_near(pair_of(r, a.leaf)->stats[GA_DIFF_ORIGIN].max, 2.0 * sin(theta * TD_PI / 360.0), 1e-6);
    ga_diff_report_free(r);
    free_chain(&a);
    free_chain(&b);
}

/* ---- times and statistics -------------------------------------------------------------------- */

/* A has root keys at 0, 1; B at 0, 1, 2 (same values where both have them): the times are the union
 * {0, 1, 2}, the midpoints and the durations; fps adds its grid. */
static void test_times(void** state) {
    (void)state;
    chain_params p = base_params();
    chain a, b;
    build_chain(&p, &a);
    p.root_keys = 3;
    build_chain(&p, &b);
    ga_diff_report* r = run_diff(&a, &b, NULL);
    const float expected[] = {0.0f, 0.5f, 1.0f, 1.5f, 2.0f};
    assert_int_equal(r->time_count, 5);
    for (uint32_t i = 0; i < 5; i++) assert_true(r->times[i] == expected[i]);
    assert_true(r->duration_a == 1.0f && r->duration_b == 2.0f);
    /* after 1 s, A holds its last root key (x 0.5), B goes on to x 1 at 2 s */
    const ga_diff_node* root = pair_of(r, a.root);
    assert_near(root->stats[GA_DIFF_ORIGIN].max, 0.5, 1e-6);
    assert_true(root->stats[GA_DIFF_ORIGIN].max_time == 2.0f);
    assert_near(ga_diff_error(r, 0, 3, GA_DIFF_ORIGIN), 0.25, 1e-6);
    assert_true(isnan(ga_diff_error(r, 3, 0, GA_DIFF_ORIGIN)));
    assert_true(isnan(ga_diff_error(r, 0, 5, GA_DIFF_ORIGIN)));
    assert_true(isnan(ga_diff_error(r, 0, 0, GA_DIFF_MEASURE_COUNT)));
    assert_true(isnan(ga_diff_error(NULL, 0, 0, GA_DIFF_ORIGIN)));
    ga_diff_report_free(r);

    ga_diff_options o;
    memset(&o, 0, sizeof o);
    o.fps = 4.0;
    r = run_diff(&a, &b, &o);
    /* grid 0, 0.25, ... 2 (9 times) plus the midpoints between them: 17 */
    assert_int_equal(r->time_count, 17);
    for (uint32_t i = 0; i < 17; i++) assert_true(r->times[i] == 0.125f * (float)i);
    ga_diff_report_free(r);
    free_chain(&a);
    free_chain(&b);
}

/* One root key of 100 moved by d: the error is d at that key, d / 2 at the two midpoints beside it and
 * 0 elsewhere, over 199 times: max d, p99 (the 198th smallest of 199) d / 2, mean 2d / 199, and 196
 * of 199 samples within the threshold. */
static void test_statistics(void** state) {
    (void)state;
    chain_params p = base_params();
    chain a, b;
    p.root_keys = 100;
    build_chain(&p, &a);
    p.spike_key = 50;
    p.root_offset[1] = 0.125f;
    build_chain(&p, &b);
    ga_diff_report* r = run_diff(&a, &b, NULL);
    assert_int_equal(r->time_count, 199);
    const double d = 0.125;
    for (uint32_t i = 0; i < 3; i++) {
        const ga_diff_stats* s = &r->nodes[i].stats[GA_DIFF_ORIGIN];
        assert_near(s->max, d, 1e-9);
        assert_true(s->max_time == 50.0f);
        assert_near(s->p99, d / 2, 1e-9);
        assert_near(s->mean, 2.0 * d / 199.0, 1e-9);
        assert_near(r->nodes[i].under_threshold, 196.0 / 199.0, 1e-12);
    }
    assert_near(r->stats[GA_DIFF_ORIGIN].p99, d / 2, 1e-9);
    assert_near(r->stats[GA_DIFF_ORIGIN].mean, 2.0 * d / 199.0, 1e-9);
    assert_near(r->under_threshold, 196.0 / 199.0, 1e-12);
    assert_int_equal(r->stats[GA_DIFF_ORIGIN].max_node, (int32_t)a.root); /* first of the equal maxima */
    ga_diff_report_free(r);
    /* a threshold above d: every sample within */
    ga_diff_options o;
    memset(&o, 0, sizeof o);
    o.threshold = 0.2;
    r = run_diff(&a, &b, &o);
    assert_true(r->under_threshold == 1.0);
    ga_diff_report_free(r);
    free_chain(&a);
    free_chain(&b);
}

/* ---- matching -------------------------------------------------------------------------------- */

static void test_match_by_name(void** state) {
    (void)state;
    chain_params p = base_params();
    chain a, b, c;
    build_chain(&p, &a);
    p.reversed = 1;
    build_chain(&p, &b); /* same animation, nodes in another order */
    p.reversed = 0;
    p.extra_parent = 1;
    build_chain(&p, &c); /* an extra unnamed node above the root */
    ga_diff_options o;
    memset(&o, 0, sizeof o);
    o.match = GA_DIFF_MATCH_NAME;
    ga_diff_report* r = run_diff(&a, &b, &o);
    assert_int_equal(r->node_count, 3);
    assert_int_equal(r->match, GA_DIFF_MATCH_NAME);
    assert_true(r->stats[GA_DIFF_POSITION].max < 1e-12);
    assert_true(r->stats[GA_DIFF_ROTATION].max < 1e-9);
    assert_int_equal(pair_of(r, a.root)->node_b, (int32_t)b.root);
    assert_int_equal(pair_of(r, a.leaf)->node_b, (int32_t)b.leaf);
    ga_diff_report_free(r);
    /* by index the same files pair the wrong nodes */
    r = run_diff(&a, &b, NULL);
    assert_true(r->stats[GA_DIFF_POSITION].max > 0.5);
    ga_diff_report_free(r);
    /* the extra node is unmatched; the rest is identical */
    r = run_diff(&a, &c, &o);
    assert_int_equal(r->node_count, 3);
    assert_int_equal(r->unmatched_a, 0);
    assert_int_equal(r->unmatched_b, 1);
    assert_true(r->stats[GA_DIFF_POSITION].max < 1e-12);
    ga_diff_report_free(r);
    /* by index the node counts differ: a clear error */
    ts_diags diags;
    memset(&diags, 0, sizeof diags);
    memset(&o, 0, sizeof o);
    o.diagnostic = ts_collect;
    o.diagnostic_user = &diags;
    r = (ga_diff_report*)&o;
    assert_int_equal(ga_diff(a.doc, 0, c.doc, 0, &o, &r), GA_ERROR_INVALID_ARGUMENT);
    assert_null(r);
    assert_true(ts_has(&diags, "DIFF_NODE_COUNT_MISMATCH"));
    assert_non_null(strstr(diags.items[0].message, "by name"));
    free_chain(&a);
    free_chain(&b);
    free_chain(&c);
}

/* Duplicate and empty names do not match. */
static void test_match_duplicates(void** state) {
    (void)state;
    ga_writer* w = NULL;
    assert_int_equal(ga_writer_create(NULL, &w), GA_SUCCESS);
    uint32_t n[4];
    assert_int_equal(ga_writer_add_node(w, "twin", NULL, NULL, NULL, &n[0]), GA_SUCCESS);
    assert_int_equal(ga_writer_add_node(w, "twin", NULL, NULL, NULL, &n[1]), GA_SUCCESS);
    assert_int_equal(ga_writer_add_node(w, NULL, NULL, NULL, NULL, &n[2]), GA_SUCCESS);
    assert_int_equal(ga_writer_add_node(w, "single", NULL, NULL, NULL, &n[3]), GA_SUCCESS);
    assert_int_equal(ga_writer_add_scene(w, NULL, n, 4, NULL), GA_SUCCESS);
    void* glb = NULL;
    size_t size = 0;
    assert_int_equal(ga_writer_write_glb_memory(w, &glb, &size), GA_SUCCESS);
    ga_writer_free(w);
    ga_document* doc = NULL;
    assert_int_equal(ts_load_bytes(glb, size, NULL, &doc), GA_SUCCESS);
    ga_diff_options o;
    memset(&o, 0, sizeof o);
    o.match = GA_DIFF_MATCH_NAME;
    ga_diff_report* r = NULL;
    assert_int_equal(ga_diff(doc, -1, doc, -1, &o, &r), GA_SUCCESS);
    assert_int_equal(r->node_count, 1);
    assert_int_equal(r->nodes[0].node_a, (int32_t)n[3]);
    assert_int_equal(r->unmatched_a, 3);
    assert_int_equal(r->unmatched_b, 3);
    ga_diff_report_free(r);
    ga_document_free(doc);
    ga_writer_free_memory(NULL, glb);
}

/* ---- raw clips ------------------------------------------------------------------------------- */

/* An edited copy of a document's clip, compared without writing a file (what an optimizer does). */
static void test_raw_clips(void** state) {
    (void)state;
    chain_params p = base_params();
    chain a;
    build_chain(&p, &a);
    ga_raw_clip *raw = NULL, *edited = NULL;
    assert_int_equal(ga_raw_clip_create(a.doc, 0, NULL, &raw), GA_SUCCESS);
    assert_int_equal(ga_raw_clip_copy(raw, NULL, &edited), GA_SUCCESS);
    for (uint32_t i = 0; i < edited->track_count; i++) {
        ga_raw_track* t = &edited->tracks[i];
        if (t->path != GA_PATH_TRANSLATION) continue;
        for (uint32_t k = 0; k < t->key_count; k++) t->values[3 * k + 2] += 0.0625f;
    }
    ga_diff_report* r = NULL;
    assert_int_equal(ga_diff_raw_clips(a.doc, raw, a.doc, raw, NULL, &r), GA_SUCCESS);
    assert_true(r->stats[GA_DIFF_POSITION].max == 0.0);
    ga_diff_report_free(r);
    assert_int_equal(ga_diff_raw_clips(a.doc, raw, a.doc, edited, NULL, &r), GA_SUCCESS);
    assert_near(r->stats[GA_DIFF_POSITION].max, 0.0625, 1e-7);
    assert_near(r->stats[GA_DIFF_POSITION].mean, 0.0625, 1e-7);
    ga_diff_report_free(r);
    /* against the rest pose: the root's rest translation is 0, its keys go to x 0.5 */
    assert_int_equal(ga_diff_raw_clips(a.doc, NULL, a.doc, raw, NULL, &r), GA_SUCCESS);
    assert_near(pair_of(r, a.root)->stats[GA_DIFF_ORIGIN].max, 0.5, 1e-7);
    ga_diff_report_free(r);
    ga_raw_clip_free(edited);
    ga_raw_clip_free(raw);
    free_chain(&a);
}

/* ---- morph weights (JSON: the writer has no meshes) ------------------------------------------ */

static ga_document* load_morph(float last_weight, char** json_out) {
    struct {
        float positions[9], target[9], times[2], weights[2];
    } data = {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 1, 0, 0, 1, 0, 0, 1}, {0, 1}, {0, last_weight}};
    char* uri = ts_data_uri(&data, sizeof data);
    char* json = ts_format(
        "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],"
        "\"nodes\":[{\"name\":\"blob\",\"mesh\":0}],"
        "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"targets\":[{\"POSITION\":1}]}]}],"
        "\"buffers\":[{\"byteLength\":%u,\"uri\":\"%s\"}],"
        "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36},{\"buffer\":0,\"byteOffset\":36,\"byteLength\":36},"
        "{\"buffer\":0,\"byteOffset\":72,\"byteLength\":8},{\"buffer\":0,\"byteOffset\":80,\"byteLength\":8}],"
        "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\","
        "\"min\":[0,0,0],\"max\":[1,1,0]},"
        "{\"bufferView\":1,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\",\"min\":[0,0,1],\"max\":[0,0,1]},"
        "{\"bufferView\":2,\"componentType\":5126,\"count\":2,\"type\":\"SCALAR\",\"min\":[0],\"max\":[1]},"
        "{\"bufferView\":3,\"componentType\":5126,\"count\":2,\"type\":\"SCALAR\"}],"
        "\"animations\":[{\"samplers\":[{\"input\":2,\"output\":3}],"
        "\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"weights\"}}]}]}",
        (unsigned)sizeof data, uri);
    free(uri);
    ts_diags diags;
    ga_document* doc = NULL;
    const ga_result result = ts_load_json(json, &diags, &doc);
    if (result != GA_SUCCESS) ts_print(&diags);
    assert_int_equal(result, GA_SUCCESS);
    *json_out = json; /* the document references it */
    return doc;
}

static void test_weights(void** state) {
    (void)state;
    char *json_a = NULL, *json_b = NULL;
    ga_document* a = load_morph(1.0f, &json_a);
    ga_document* b = load_morph(0.75f, &json_b);
    ga_diff_report* r = NULL;
    assert_int_equal(ga_diff(a, 0, b, 0, NULL, &r), GA_SUCCESS);
    assert_int_equal(r->time_count, 3); /* 0, 0.5, 1 */
    const ga_diff_stats* w = &r->nodes[0].stats[GA_DIFF_WEIGHTS];
    assert_near(w->max, 0.25, 1e-7);
    assert_true(w->max_time == 1.0f);
    assert_near(w->mean, 0.125, 1e-7);
    assert_true(r->stats[GA_DIFF_POSITION].max == 0.0); /* weights move vertices, not nodes */
    ga_diff_report_free(r);
    ga_document_free(a);
    ga_document_free(b);
    free(json_a);
    free(json_b);
}

/* ---- bad arguments and options --------------------------------------------------------------- */

static void expect_bad_option(const chain* a, ga_diff_options o, const char* code, const char* word) {
    ts_diags diags;
    memset(&diags, 0, sizeof diags);
    o.diagnostic = ts_collect;
    o.diagnostic_user = &diags;
    ga_diff_report* r = (ga_diff_report*)&diags; /* must become NULL */
    assert_int_equal(ga_diff(a->doc, 0, a->doc, 0, &o, &r), GA_ERROR_INVALID_ARGUMENT);
    assert_null(r);
    assert_true(ts_has(&diags, code));
    assert_non_null(strstr(diags.items[0].message, word));
}

static void test_bad_options(void** state) {
    (void)state;
    chain_params p = base_params();
    chain a;
    build_chain(&p, &a);
    ga_diff_options o;
    memset(&o, 0, sizeof o);
    o.shell = NAN;
    expect_bad_option(&a, o, "DIFF_INVALID_OPTION", "shell");
    o.shell = -0.01;
    expect_bad_option(&a, o, "DIFF_INVALID_OPTION", "shell");
    o.shell = INFINITY;
    expect_bad_option(&a, o, "DIFF_INVALID_OPTION", "shell");
    o.shell = 0.0;
    o.threshold = -1.0;
    expect_bad_option(&a, o, "DIFF_INVALID_OPTION", "threshold");
    o.threshold = NAN;
    expect_bad_option(&a, o, "DIFF_INVALID_OPTION", "threshold");
    o.threshold = 0.0;
    o.fps = -30.0;
    expect_bad_option(&a, o, "DIFF_INVALID_OPTION", "fps");
    o.fps = 1e7;
    expect_bad_option(&a, o, "DIFF_INVALID_OPTION", "fps");
    o.fps = 0.0;
    o.match = 7;
    expect_bad_option(&a, o, "DIFF_INVALID_OPTION", "match");
    o.match = 0;
    o.allocator.alloc = NULL;
    o.allocator.free = unused_free;
    expect_bad_option(&a, o, "DIFF_INVALID_OPTION", "allocator");
    o.allocator.free = NULL;

    /* animations that do not exist, NULL arguments */
    ts_diags diags;
    memset(&diags, 0, sizeof diags);
    o.diagnostic = ts_collect;
    o.diagnostic_user = &diags;
    ga_diff_report* r = NULL;
    assert_int_equal(ga_diff(a.doc, 1, a.doc, 0, &o, &r), GA_ERROR_INVALID_ARGUMENT);
    assert_true(ts_has(&diags, "DIFF_INVALID_ANIMATION"));
    assert_non_null(strstr(diags.items[0].message, "animation 1 of A"));
    assert_int_equal(ga_diff(a.doc, 0, a.doc, -2, &o, &r), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_diff(NULL, 0, a.doc, 0, &o, &r), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_diff(a.doc, 0, NULL, 0, NULL, &r), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_diff(a.doc, 0, a.doc, 0, NULL, NULL), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_diff_raw_clips(a.doc, NULL, NULL, NULL, NULL, &r), GA_ERROR_INVALID_ARGUMENT);
    assert_null(r);
    ga_diff_report_free(NULL);

    /* more samples than allowed: refused before allocating */
    memset(&diags, 0, sizeof diags);
    o.max_samples = 8; /* 3 times x 3 nodes = 9 */
    assert_int_equal(ga_diff(a.doc, 0, a.doc, 0, &o, &r), GA_ERROR_LIMIT_EXCEEDED);
    assert_true(ts_has(&diags, "DIFF_TOO_MANY_SAMPLES"));
    o.max_samples = 1000;
    o.fps = 1e6;
    assert_int_equal(ga_diff(a.doc, 0, a.doc, 0, &o, &r), GA_ERROR_LIMIT_EXCEEDED);
    assert_null(r);
    free_chain(&a);
}

static void test_measure_names(void** state) {
    (void)state;
    assert_string_equal(ga_diff_measure_name(GA_DIFF_POSITION), "position");
    assert_string_equal(ga_diff_measure_name(GA_DIFF_ORIGIN), "origin");
    assert_string_equal(ga_diff_measure_name(GA_DIFF_ROTATION), "rotation");
    assert_string_equal(ga_diff_measure_name(GA_DIFF_SCALE), "scale");
    assert_string_equal(ga_diff_measure_name(GA_DIFF_WEIGHTS), "weights");
    assert_string_equal(ga_diff_measure_name(GA_DIFF_MEASURE_COUNT), "");
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_identical_is_zero),
        cmocka_unit_test(test_root_translation),
        cmocka_unit_test(test_joint_rotation),
        cmocka_unit_test(test_shell_catches_leaf_rotation),
        cmocka_unit_test(test_scale),
        cmocka_unit_test(test_rotation_under_nonuniform_scale),
        cmocka_unit_test(test_times),
        cmocka_unit_test(test_statistics),
        cmocka_unit_test(test_match_by_name),
        cmocka_unit_test(test_match_duplicates),
        cmocka_unit_test(test_raw_clips),
        cmocka_unit_test(test_weights),
        cmocka_unit_test(test_bad_options),
        cmocka_unit_test(test_measure_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
