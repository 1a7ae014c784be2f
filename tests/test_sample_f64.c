/* The double-precision reference sampler (ga_sample_raw_f64, ga_pose_f64_world): it agrees with the
 * float sampler within float rounding on a clip of every track kind (classic and pointer, LINEAR,
 * STEP, CUBICSPLINE, slerp, normalized integers, bool), matches analytic values where the float
 * path cannot (a long chain under a large scale, where float locals lose the digits that cancel),
 * and keeps and leaves out the same tracks as ga_clip_create_from_raw. */
#include "rt_fixture.h"

#include <math.h>

#define P_BASE_COLOR "/materials/0/pbrMetallicRoughness/baseColorFactor"
#define P_ROUGHNESS "/materials/0/pbrMetallicRoughness/roughnessFactor"
#define P_OFFSET "/materials/0/pbrMetallicRoughness/baseColorTexture/extensions/KHR_texture_transform/offset"
#define P_VISIBLE "/nodes/0/extensions/KHR_node_visibility/visible"
#define P_ROTATION "/nodes/1/rotation"
#define P_WEIGHT1 "/nodes/1/weights/1"

static const double unit_roundoff = 1.0 / 16777216.0; /* 2^-24 */

static char* pointer_channel(int sampler, const char* pointer) {
    return ts_format("{\"sampler\":%d,\"target\":{\"path\":\"pointer\",\"extensions\":{\"KHR_animation_pointer\":"
                     "{\"pointer\":\"%s\"}}}}",
                     sampler, pointer);
}

static char* classic_channel(int sampler, int node, const char* path) {
    return ts_format("{\"sampler\":%d,\"target\":{\"node\":%d,\"path\":\"%s\"}}", sampler, node, path);
}

/* Node 0 (visible, the root) with child node 1 (a mesh of 2 morph targets), a material with a
 * transformed base colour texture. Animation 0 has a track of every kind; animation 1 animates one
 * weight by pointer (it makes /nodes/1/weights/1 a rig property for the overlap test). */
static ga_document* mixed_document(rt_builder* b) {
    const float positions[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const float times[] = {0.0f, 0.7f, 2.0f}, times2[] = {0.25f, 1.75f};
    const float translations[] = {0, 0, 0, 1.5f, -2.0f, 0.25f, -3.0f, 4.0f, 1.0f};
    /* 0, 80 degrees about z, then 160 more about x: a small and a wide slerp (the series and libm paths) */
    const float rotations[] = {0,           0,           0,           1,           0,           0,
                               0.64278761f, 0.76604444f, 0.75440651f, 0.13302222f, 0.49240388f, 0.41317591f};
    const float scales[] = {0, 0, 0, 1, 1, 1, 0.5f, -1, 2, 0.2f, 0.1f, 0, 2, 3, 0.5f, 0, 0, 0}; /* cubic VEC3 */
    const float weights[] = {0.25f, 0.5f, 1.0f, 0.0f, 0.3f, 0.9f};
    const float steps[] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
    const float base_color[] = {1, 0, 0, 1, 0, 1, 0.5f, 0.25f, 0.1f, 0.2f, 1, 1};
    const float offset[] = {0, 0, 1, 2, 3, -4, -1, -2, 0.5f, 0.25f, 0, 0}; /* cubic VEC2 */
    const unsigned short roughness[] = {0, 65535, 12345};
    const unsigned char visible[] = {1, 0, 255};
    /* /nodes/1/rotation CUBICSPLINE: in-tangent, value, out-tangent per key */
    const float cubic_rotation[] = {0, 0, 0, 0, 0,    0, 0, 1,          0.3f, 0.1f, 0, 0,
                                    0, 0, 0, 0, 0.5f, 0, 0, 0.8660254f, 0,    0,    0, 0};
    const float one_weight[] = {0.0f, 1.0f};
    int p = rt_floats(b, positions, 3, "VEC3");
    int in = rt_floats(b, times, 3, "SCALAR"), in2 = rt_floats(b, times2, 2, "SCALAR");
    int a_t = rt_floats(b, translations, 3, "VEC3"), a_r = rt_floats(b, rotations, 3, "VEC4");
    int a_s = rt_floats(b, scales, 6, "VEC3"), a_w = rt_floats(b, weights, 6, "SCALAR");
    int a_step = rt_floats(b, steps, 3, "VEC3"), a_base = rt_floats(b, base_color, 3, "VEC4");
    int a_offset = rt_floats(b, offset, 6, "VEC2");
    int a_rough = rt_accessor(b, roughness, sizeof roughness, 5123, 3, "SCALAR", "\"normalized\":true");
    int a_visible = rt_accessor(b, visible, sizeof visible, 5121, 3, "SCALAR", "");
    int a_cubic_r = rt_floats(b, cubic_rotation, 6, "VEC4"), a_one = rt_floats(b, one_weight, 2, "SCALAR");
    char channels[4096] = "";
    char* list[] = {classic_channel(0, 0, "translation"), classic_channel(1, 0, "rotation"),
                    classic_channel(2, 1, "scale"),       classic_channel(3, 1, "weights"),
                    classic_channel(4, 1, "translation"), pointer_channel(5, P_BASE_COLOR),
                    pointer_channel(6, P_OFFSET),         pointer_channel(7, P_ROUGHNESS),
                    pointer_channel(8, P_VISIBLE),        pointer_channel(9, P_ROTATION)};
    for (int i = 0; i < 10; i++) {
        rt_append(channels, sizeof channels, list[i]);
        free(list[i]);
    }
    char* weight_channel = pointer_channel(0, P_WEIGHT1);
    char* rest = ts_format(
        "\"extensionsUsed\":[\"KHR_animation_pointer\",\"KHR_texture_transform\",\"KHR_node_visibility\"],"
        "\"textures\":[{}],"
        "\"materials\":[{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0,\"extensions\":"
        "{\"KHR_texture_transform\":{}}}}}],"
        "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":%d},\"material\":0,\"targets\":[{\"POSITION\":%d},"
        "{\"POSITION\":%d}]}],\"weights\":[0.1,0.2]}],"
        "\"nodes\":[{\"children\":[1],\"extensions\":{\"KHR_node_visibility\":{\"visible\":true}}},"
        "{\"mesh\":0,\"translation\":[1,2,3]}],\"scenes\":[{\"nodes\":[0]}],"
        "\"animations\":[{\"channels\":[%s],\"samplers\":["
        "{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d},"
        "{\"input\":%d,\"output\":%d,\"interpolation\":\"CUBICSPLINE\"},{\"input\":%d,\"output\":%d},"
        "{\"input\":%d,\"output\":%d,\"interpolation\":\"STEP\"},{\"input\":%d,\"output\":%d},"
        "{\"input\":%d,\"output\":%d,\"interpolation\":\"CUBICSPLINE\"},{\"input\":%d,\"output\":%d},"
        "{\"input\":%d,\"output\":%d,\"interpolation\":\"STEP\"},"
        "{\"input\":%d,\"output\":%d,\"interpolation\":\"CUBICSPLINE\"}]},"
        "{\"channels\":[%s],\"samplers\":[{\"input\":%d,\"output\":%d}]}]",
        p, p, p, channels, in, a_t, in, a_r, in2, a_s, in, a_w, in, a_step, in, a_base, in2, a_offset, in, a_rough, in,
        a_visible, in2, a_cubic_r, weight_channel, in2, a_one);
    ga_document* doc = rt_load(b, rest);
    free(weight_channel);
    free(rest);
    return doc;
}

/* Largest |float - double| / max(1, |double|) over every float of the two poses. */
static double pose_difference(const ga_rig* rig, const ga_pose* pose, const ga_pose_f64* pose64) {
    const float* banks[GA_BANK_COUNT] = {pose->translations, pose->rotations, pose->scales, pose->weights,
                                         pose->properties};
    const double* banks64[GA_BANK_COUNT] = {pose64->translations, pose64->rotations, pose64->scales, pose64->weights,
                                            pose64->properties};
    double worst = 0.0;
    for (uint32_t bank = 0; bank < GA_BANK_COUNT; bank++)
        for (uint32_t i = 0; i < ga_rig_bank_floats(rig, (ga_bank)bank); i++) {
            const double d = banks64[bank][i], error = fabs((double)banks[bank][i] - d) / fmax(1.0, fabs(d));
            if (!(error <= worst)) worst = error; /* NaN counts as the worst */
        }
    return worst;
}

static void test_agrees_with_float_path(void** state) {
    (void)state;
    rt_builder* b = calloc(1, sizeof *b);
    assert_non_null(b);
    rt_runtime r;
    rt_start(&r, mixed_document(b));
    ga_raw_clip* raw = NULL;
    assert_int_equal(ga_raw_clip_create(r.doc, 0, NULL, &raw), GA_SUCCESS);
    assert_int_equal(raw->track_count, 10);
    assert_int_equal(ga_clip_track_count(r.clip), 10);
    ga_pose_f64 pose64;
    assert_int_equal(ga_pose_f64_create(r.rig, NULL, &pose64), GA_SUCCESS);
    const uint32_t n = ga_rig_node_count(r.rig);
    double* world = malloc(16 * n * sizeof(double));
    double* world64 = malloc(16 * n * sizeof(double));
    assert_non_null(world);
    assert_non_null(world64);
    double worst_pose = 0.0, worst_world = 0.0;
    const int visible = ga_rig_find_property(r.rig, P_VISIBLE);
    assert_true(visible >= 0);
    ga_property_info info;
    assert_int_equal(ga_rig_property(r.rig, (uint32_t)visible, &info), GA_SUCCESS);
    /* the key times, and 301 times over [-0.5, 2.5] */
    const float key_times[] = {0.0f, 0.25f, 0.7f, 1.75f, 2.0f};
    for (int i = 0; i < 5 + 301; i++) {
        const float t = i < 5 ? key_times[i] : -0.5f + 0.01f * (float)(i - 5);
        ga_sample(r.clip, t, NULL, &r.pose);
        assert_int_equal(ga_sample_raw_f64(r.rig, raw, (double)t, &pose64), GA_SUCCESS);
        worst_pose = fmax(worst_pose, pose_difference(r.rig, &r.pose, &pose64));
        /* bool: the same value, 0 or 1 */
        assert_true(pose64.properties[info.offset] == (double)r.pose.properties[info.offset]);
        assert_true(pose64.properties[info.offset] == 0.0 || pose64.properties[info.offset] == 1.0);
        ga_pose_world_f64(r.rig, &r.pose, world);
        ga_pose_f64_world(r.rig, &pose64, world64);
        for (size_t e = 0; e < 16 * (size_t)n; e++)
            worst_world = fmax(worst_world, fabs(world[e] - world64[e]) / fmax(1.0, fabs(world64[e])));
    }
    printf("float vs double: locals %.3g, world %.3g (relative above 1)\n", worst_pose, worst_world);
    /* within float rounding: a few units of 2^-24 (the float slerp series adds up to 3e-7; measured 4.1e-7) */
    assert_true(worst_pose <= 12 * unit_roundoff);
    assert_true(worst_world <= 32 * unit_roundoff);
    /* the rest pose: the float rest values widened */
    ga_pose_reset(r.rig, &r.pose);
    ga_pose_f64_reset(r.rig, &pose64);
    assert_true(pose_difference(r.rig, &r.pose, &pose64) == 0.0);
    free(world);
    free(world64);
    ga_pose_f64_destroy(NULL, &pose64);
    assert_null(pose64.translations);
    ga_raw_clip_free(raw);
    rt_stop(&r);
    free(b);
}

/* ---- analytic values ---------------------------------------------------------------------------- */

/* Root node 0 scales by 100; nodes 1..8 form a chain below it. Odd chain nodes translate LINEAR from
 * x = 1000 to 1001 over [0, 1], even ones sit at x = -1000 (static), so at time u the end of the
 * chain is at 100 * 4 * u exactly: each odd local is 1000 + u, which float cannot hold (its spacing
 * at 1000 is 6.1e-5) and the large terms cancel. Node 9 (a child of the root) rotates LINEAR about z
 * from 0 to 180 degrees and node 10 scales CUBICSPLINE from 0 to 1 with zero tangents. */
static ga_document* chain_document(rt_builder* b) {
    const float times[] = {0.0f, 1.0f};
    const float moves[] = {1000, 0, 0, 1001, 0, 0};
    const float turn[] = {0, 0, 0, 1, 0, 0, 1, 0}; /* exact keys: the identity and 180 degrees about z */
    const float grow[] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 0, 0, 0};
    int in = rt_floats(b, times, 2, "SCALAR"), a_move = rt_floats(b, moves, 2, "VEC3");
    int a_turn = rt_floats(b, turn, 2, "VEC4"), a_grow = rt_floats(b, grow, 6, "VEC3");
    char nodes[4096] = "{\"scale\":[100,100,100],\"children\":[1,9,10]}";
    char channels[1024] = "";
    for (int k = 1; k <= 8; k++) {
        char* node = k < 8 ? ts_format("{\"translation\":[%d,0,0],\"children\":[%d]}", k % 2 ? 1000 : -1000, k + 1)
                           : ts_format("{\"translation\":[-1000,0,0]}");
        rt_append(nodes, sizeof nodes, node);
        free(node);
        if (k % 2) {
            char* channel = classic_channel(0, k, "translation");
            rt_append(channels, sizeof channels, channel);
            free(channel);
        }
    }
    rt_append(nodes, sizeof nodes, "{},{}");
    char* turn_channel = classic_channel(1, 9, "rotation");
    char* grow_channel = classic_channel(2, 10, "scale");
    rt_append(channels, sizeof channels, turn_channel);
    rt_append(channels, sizeof channels, grow_channel);
    char* rest = ts_format("\"nodes\":[%s],\"scenes\":[{\"nodes\":[0]}],\"animations\":[{\"channels\":[%s],"
                           "\"samplers\":[{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d},"
                           "{\"input\":%d,\"output\":%d,\"interpolation\":\"CUBICSPLINE\"}]}]",
                           nodes, channels, in, a_move, in, a_turn, in, a_grow);
    ga_document* doc = rt_load(b, rest);
    free(turn_channel);
    free(grow_channel);
    free(rest);
    return doc;
}

static void test_analytic_where_float_is_not(void** state) {
    (void)state;
    rt_builder* b = calloc(1, sizeof *b);
    assert_non_null(b);
    rt_runtime r;
    rt_start(&r, chain_document(b));
    ga_raw_clip* raw = NULL;
    assert_int_equal(ga_raw_clip_create(r.doc, 0, NULL, &raw), GA_SUCCESS);
    ga_pose_f64 pose64;
    assert_int_equal(ga_pose_f64_create(r.rig, NULL, &pose64), GA_SUCCESS);
    const uint32_t n = ga_rig_node_count(r.rig);
    assert_int_equal(n, 11);
    double world[11 * 16], world64[11 * 16];
    const double pi = 3.14159265358979323846;
    for (int i = 1; i < 10; i++) {
        const double u = 0.1 * i;
        ga_sample(r.clip, (float)u, NULL, &r.pose);
        ga_pose_world_f64(r.rig, &r.pose, world); /* float locals, composed in double */
        assert_int_equal(ga_sample_raw_f64(r.rig, raw, u, &pose64), GA_SUCCESS);
        ga_pose_f64_world(r.rig, &pose64, world64);
        const double* end = world64 + 16 * ga_rig_node_slot(r.rig, 8);
        const double* end32 = world + 16 * ga_rig_node_slot(r.rig, 8);
        assert_true(fabs(end[12] - 400.0 * u) <= 1e-9);
        assert_true(end[13] == 0.0 && end[14] == 0.0 && end[0] == 100.0);
        /* float locals (even correctly rounded ones) are off by up to 4 * 100 * 3e-5; 1000.5 is a float */
        if (i != 5) assert_true(fabs(end32[12] - 400.0 * u) > 1e-4);
        /* slerp: the rotation by u * 180 degrees about z */
        const double* q = pose64.rotations + 4 * ga_rig_node_slot(r.rig, 9);
        const double angle = u * pi / 2.0; /* half angle */
        assert_true(fabs(q[2] - sin(angle)) <= 1e-15 && fabs(q[3] - cos(angle)) <= 1e-15);
        assert_true(q[0] == 0.0 && q[1] == 0.0);
        /* Hermite with zero tangents: 3u^2 - 2u^3 */
        const double* s = pose64.scales + 3 * ga_rig_node_slot(r.rig, 10);
        const double smooth = 3 * u * u - 2 * u * u * u;
        assert_true(fabs(s[0] - smooth) <= 1e-15 && s[1] == s[0] && s[2] == s[0]);
    }
    /* clamped: before the first key, NaN, and after the last key */
    const double outside[] = {-1.0, NAN, 5.0};
    for (int i = 0; i < 3; i++) {
        assert_int_equal(ga_sample_raw_f64(r.rig, raw, outside[i], &pose64), GA_SUCCESS);
        ga_pose_f64_world(r.rig, &pose64, world64);
        assert_true(world64[16 * ga_rig_node_slot(r.rig, 8) + 12] == (i < 2 ? 0.0 : 400.0));
    }
    ga_pose_f64_destroy(NULL, &pose64);
    ga_raw_clip_free(raw);
    rt_stop(&r);
    free(b);
}

/* ---- the clip's track rules and argument checks -------------------------------------------------- */

/* Tracks the clip leaves out are left out here too; of a node's weights and a later pointer to one of
 * them, the clip keeps the later track only (the other weights stay at rest), and so does this path. */
static void test_same_tracks_as_the_clip(void** state) {
    (void)state;
    rt_builder* b = calloc(1, sizeof *b);
    assert_non_null(b);
    rt_runtime r;
    rt_start(&r, mixed_document(b));
    ga_raw_clip *raw = NULL, *weight = NULL;
    assert_int_equal(ga_raw_clip_create(r.doc, 0, NULL, &raw), GA_SUCCESS);
    assert_int_equal(ga_raw_clip_create(r.doc, 1, NULL, &weight), GA_SUCCESS);
    assert_int_equal(weight->track_count, 1);
    /* raw tracks: the 10 of animation 0, three of them broken, then the single weight of animation 1 */
    ga_raw_track tracks[11];
    memcpy(tracks, raw->tracks, 10 * sizeof *tracks);
    tracks[10] = weight->tracks[0];
    tracks[4].node = 7;                                /* no such node */
    tracks[5].components = 3;                          /* baseColorFactor has 4 */
    tracks[8].interpolation = GA_INTERPOLATION_LINEAR; /* bool needs STEP */
    ga_raw_clip edited = {raw->name, raw->duration, 11, tracks};
    ga_clip* clip = NULL;
    assert_int_equal(ga_clip_create_from_raw(r.rig, &edited, NULL, &clip), GA_SUCCESS);
    assert_int_equal(ga_clip_track_count(clip), 7); /* 3 broken, the whole weights overridden */
    ga_pose_f64 pose64;
    assert_int_equal(ga_pose_f64_create(r.rig, NULL, &pose64), GA_SUCCESS);
    const uint32_t weights_offset = ga_rig_weights_offset(r.rig, (uint32_t)ga_rig_node_slot(r.rig, 1));
    for (int i = 0; i <= 20; i++) {
        const float t = 0.1f * (float)i;
        ga_sample(clip, t, NULL, &r.pose);
        assert_int_equal(ga_sample_raw_f64(r.rig, &edited, (double)t, &pose64), GA_SUCCESS);
        assert_true(pose_difference(r.rig, &r.pose, &pose64) <= 8 * unit_roundoff);
        assert_true(pose64.weights[weights_offset] == (double)0.1f); /* at rest */
    }
    /* a raw clip without tracks gives the rest pose */
    ga_raw_clip empty = {raw->name, 0.0f, 0, NULL};
    pose64.translations[0] = 42.0;
    assert_int_equal(ga_sample_raw_f64(r.rig, &empty, 0.5, &pose64), GA_SUCCESS);
    ga_pose_reset(r.rig, &r.pose);
    assert_true(pose_difference(r.rig, &r.pose, &pose64) == 0.0);
    /* arguments */
    assert_int_equal(ga_sample_raw_f64(NULL, raw, 0.0, &pose64), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_sample_raw_f64(r.rig, NULL, 0.0, &pose64), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_sample_raw_f64(r.rig, raw, 0.0, NULL), GA_ERROR_INVALID_ARGUMENT);
    ga_raw_clip broken = {raw->name, 1.0f, 3, NULL};
    assert_int_equal(ga_sample_raw_f64(r.rig, &broken, 0.0, &pose64), GA_ERROR_INVALID_ARGUMENT);
    ga_pose_f64 none;
    assert_int_equal(ga_pose_f64_create(NULL, NULL, &none), GA_ERROR_INVALID_ARGUMENT);
    assert_null(none.translations);
    assert_int_equal(ga_pose_f64_create(r.rig, NULL, NULL), GA_ERROR_INVALID_ARGUMENT);
    ga_pose_f64_world(NULL, &pose64, NULL); /* no crash */
    ga_pose_f64_reset(NULL, &pose64);
    ga_pose_f64_destroy(NULL, NULL);
    ga_pose_f64_destroy(NULL, &pose64);
    ga_pose_f64_destroy(NULL, &pose64); /* zeroed: a no-op */
    ga_clip_free(clip);
    ga_raw_clip_free(weight);
    ga_raw_clip_free(raw);
    rt_stop(&r);
    free(b);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_agrees_with_float_path),
        cmocka_unit_test(test_analytic_where_float_is_not),
        cmocka_unit_test(test_same_tracks_as_the_clip),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
