/* The mixer (ga_mixer, ga_action_*): blending against values computed here by hand from ga_sample,
 * fractional masks, subtree masks, events at every loop boundary for any dt, no allocation per
 * update, and the blend kernels' instruction-set paths giving the scalar reference's bits (kernel by kernel
 * on edge cases, and whole mixer updates on the Pab character). The three.js parity itself is checked by
 * tests/play.sh over the shared scenarios. */
#include "rt_fixture.h"

#include "runtime/kernels/kernels.h"

#include <math.h>

/* Three nodes: 0 -> 1 -> 2, rest translations (5,5,5), (6,6,6), (7,7,7).
 * Animation 0 ("slide", 1 s): translations of all three from 0 to (1,2,3) (LINEAR), node 1 rotation.
 * Animation 1 ("lift", 2 s): translation of node 0 from (0,0,0) to (0,4,0). */
static ga_document* mixer_document(void) {
    rt_builder* b = calloc(1, sizeof *b);
    assert_non_null(b);
    const float t1[] = {0.0f, 1.0f}, t2[] = {0.0f, 2.0f};
    const float slide[] = {0, 0, 0, 1, 2, 3};
    const float lift[] = {0, 0, 0, 0, 4, 0};
    const float turn[] = {0, 0, 0, 1, 0, 0.70710678f, 0, 0.70710678f};
    int in1 = rt_floats(b, t1, 2, "SCALAR");
    int in2 = rt_floats(b, t2, 2, "SCALAR");
    int out_slide = rt_floats(b, slide, 2, "VEC3");
    int out_lift = rt_floats(b, lift, 2, "VEC3");
    int out_turn = rt_floats(b, turn, 2, "VEC4");
    char* rest = ts_format(
        "\"scene\":0,\"scenes\":[{\"nodes\":[0]}],"
        "\"nodes\":[{\"name\":\"root\",\"children\":[1],\"translation\":[5,5,5]},"
        "{\"name\":\"mid\",\"children\":[2],\"translation\":[6,6,6]},{\"name\":\"tip\",\"translation\":[7,7,7]}],"
        "\"animations\":[{\"name\":\"slide\",\"samplers\":[{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d}],"
        "\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"translation\"}},"
        "{\"sampler\":0,\"target\":{\"node\":1,\"path\":\"translation\"}},"
        "{\"sampler\":0,\"target\":{\"node\":2,\"path\":\"translation\"}},"
        "{\"sampler\":1,\"target\":{\"node\":1,\"path\":\"rotation\"}}]},"
        "{\"name\":\"lift\",\"samplers\":[{\"input\":%d,\"output\":%d}],"
        "\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"translation\"}}]}]",
        in1, out_slide, in1, out_turn, in2, out_lift);
    ga_document* doc = rt_load(b, rest);
    free(rest);
    free(b);
    return doc;
}

typedef struct fixture {
    rt_runtime rt; /* rig, clip of animation 0 ("slide"), a scratch pose for ga_sample */
    ga_clip* lift;
    ga_mixer* mixer;
} fixture;

static void fixture_start(fixture* f) {
    rt_start(&f->rt, mixer_document());
    assert_int_equal(ga_clip_create(f->rt.doc, f->rt.rig, 1, NULL, &f->lift), GA_SUCCESS);
    assert_int_equal(ga_mixer_create(f->rt.rig, NULL, &f->mixer), GA_SUCCESS);
}

static void fixture_stop(fixture* f) {
    ga_mixer_free(f->mixer);
    ga_clip_free(f->lift);
    rt_stop(&f->rt);
}

static uint32_t add(fixture* f, const ga_clip* clip, ga_blend_mode blend, const float* mask) {
    ga_action_desc desc;
    memset(&desc, 0, sizeof desc);
    desc.clip = clip;
    desc.blend = blend;
    desc.mask = mask;
    uint32_t index = 99;
    assert_int_equal(ga_mixer_add_action(f->mixer, &desc, &index), GA_SUCCESS);
    return index;
}

static const float* mixed_translation(const fixture* f, unsigned node) {
    return ga_mixer_pose(f->mixer)->translations + 3 * ga_rig_node_slot(f->rt.rig, node);
}

static void test_one_action_equals_sample(void** state) {
    (void)state;
    fixture f;
    fixture_start(&f);
    uint32_t a = add(&f, f.rt.clip, GA_BLEND_NORMAL, NULL);
    ga_action_play(f.mixer, a);
    ga_mixer_update(f.mixer, 0.25);
    ga_sample(f.rt.clip, 0.25f, NULL, &f.rt.pose);
    for (unsigned node = 0; node < 3; node++)
        for (int c = 0; c < 3; c++)
            RT_ASSERT_NEAR(mixed_translation(&f, node)[c], rt_translation(&f.rt, node)[c], 1e-6);
    const float* q = ga_mixer_pose(f.mixer)->rotations + 4 * ga_rig_node_slot(f.rt.rig, 1);
    for (int c = 0; c < 4; c++) RT_ASSERT_NEAR(q[c], rt_rotation(&f.rt, 1)[c], 1e-6);
    RT_ASSERT_NEAR(ga_action_time(f.mixer, a), 0.25, 1e-12);
    assert_true(ga_action_is_running(f.mixer, a));
    fixture_stop(&f);
}

/* Weight 0.3: 0.3 x clip + 0.7 x the original (rest) value. */
static void test_rest_fill_below_one(void** state) {
    (void)state;
    fixture f;
    fixture_start(&f);
    uint32_t a = add(&f, f.rt.clip, GA_BLEND_NORMAL, NULL);
    ga_action_set_weight(f.mixer, a, 0.3);
    ga_action_play(f.mixer, a);
    ga_mixer_update(f.mixer, 0.5);
    /* the clip at 0.5 s: (0.5, 1, 1.5) */
    const float expected_root[3] = {0.3f * 0.5f + 0.7f * 5, 0.3f * 1.0f + 0.7f * 5, 0.3f * 1.5f + 0.7f * 5};
    for (int c = 0; c < 3; c++) RT_ASSERT_NEAR(mixed_translation(&f, 0)[c], expected_root[c], 1e-5);
    /* stop: the original comes back */
    ga_action_stop(f.mixer, a);
    for (int c = 0; c < 3; c++) RT_ASSERT_NEAR(mixed_translation(&f, 2)[c], 7.0, 0);
    fixture_stop(&f);
}

/* Two layers 0.5 + 1.5 (sum 2): the weighted average, no rest. */
static void test_two_layers_weighted_average(void** state) {
    (void)state;
    fixture f;
    fixture_start(&f);
    uint32_t a = add(&f, f.rt.clip, GA_BLEND_NORMAL, NULL);
    uint32_t b = add(&f, f.lift, GA_BLEND_NORMAL, NULL);
    ga_action_set_weight(f.mixer, a, 0.5);
    ga_action_set_weight(f.mixer, b, 1.5);
    ga_action_play(f.mixer, a);
    ga_action_play(f.mixer, b);
    ga_mixer_update(f.mixer, 0.5);
    /* root: slide (0.5, 1, 1.5), lift (0, 1, 0) */
    RT_ASSERT_NEAR(mixed_translation(&f, 0)[0], (0.5 * 0.5 + 1.5 * 0) / 2, 1e-6);
    RT_ASSERT_NEAR(mixed_translation(&f, 0)[1], (0.5 * 1 + 1.5 * 1) / 2, 1e-6);
    RT_ASSERT_NEAR(mixed_translation(&f, 0)[2], (0.5 * 1.5 + 1.5 * 0) / 2, 1e-6);
    /* node 1 is driven by slide alone at weight 0.5: rest fill */
    RT_ASSERT_NEAR(mixed_translation(&f, 1)[0], 0.5 * 0.5 + 0.5 * 6, 1e-6);
    fixture_stop(&f);
}

/* Fractional masks: per-node weight multiplies the action's weight; 0 leaves the node undriven. */
static void test_fractional_mask(void** state) {
    (void)state;
    fixture f;
    fixture_start(&f);
    float mask[3];
    const uint32_t mid = 1, tip = 2;
    assert_int_equal(ga_mask_subtrees(f.rt.rig, &mid, 1, &tip, 1, mask), GA_SUCCESS);
    assert_true(mask[ga_rig_node_slot(f.rt.rig, 0)] == 0.0f);
    assert_true(mask[ga_rig_node_slot(f.rt.rig, 1)] == 1.0f);
    assert_true(mask[ga_rig_node_slot(f.rt.rig, 2)] == 0.0f);
    assert_int_equal(ga_mask_subtrees(f.rt.rig, NULL, 0, &mid, 1, mask), GA_SUCCESS); /* all minus mid's subtree */
    assert_true(mask[ga_rig_node_slot(f.rt.rig, 0)] == 1.0f && mask[ga_rig_node_slot(f.rt.rig, 2)] == 0.0f);
    const uint32_t bad = 3;
    assert_int_equal(ga_mask_subtrees(f.rt.rig, &bad, 1, NULL, 0, mask), GA_ERROR_INVALID_ARGUMENT);

    mask[ga_rig_node_slot(f.rt.rig, 0)] = 1.0f;
    mask[ga_rig_node_slot(f.rt.rig, 1)] = 0.0f;
    mask[ga_rig_node_slot(f.rt.rig, 2)] = 0.25f;
    uint32_t a = add(&f, f.rt.clip, GA_BLEND_NORMAL, mask);
    ga_action_set_weight(f.mixer, a, 0.8);
    ga_action_play(f.mixer, a);
    ga_mixer_update(f.mixer, 1.0 / 3.0);
    const double t = 1.0 / 3.0;
    RT_ASSERT_NEAR(mixed_translation(&f, 0)[1], 0.8 * 2 * t + 0.2 * 5, 1e-5);
    for (int c = 0; c < 3; c++) RT_ASSERT_NEAR(mixed_translation(&f, 1)[c], 6.0, 0); /* weight 0: not driven */
    RT_ASSERT_NEAR(mixed_translation(&f, 2)[2], 0.2 * 3 * t + 0.8 * 7, 1e-5);        /* 0.8 x 0.25 */
    /* the masked-out rotation of node 1 stays at rest too */
    const float* q = ga_mixer_pose(f.mixer)->rotations + 4 * ga_rig_node_slot(f.rt.rig, 1);
    RT_ASSERT_NEAR(q[3], 1.0, 0);

    float out_of_range[3] = {1.0f, 1.5f, 0.0f};
    ga_action_desc desc;
    memset(&desc, 0, sizeof desc);
    desc.clip = f.rt.clip;
    desc.mask = out_of_range;
    assert_int_equal(ga_mixer_add_action(f.mixer, &desc, NULL), GA_ERROR_INVALID_ARGUMENT);
    fixture_stop(&f);
}

/* Additive against reference time 0: rest + weight x (clip(t) - clip(0)) for vectors. */
static void test_additive_on_rest(void** state) {
    (void)state;
    fixture f;
    fixture_start(&f);
    uint32_t a = add(&f, f.rt.clip, GA_BLEND_ADDITIVE, NULL);
    ga_action_set_weight(f.mixer, a, 0.5);
    ga_action_play(f.mixer, a);
    ga_mixer_update(f.mixer, 0.5);
    RT_ASSERT_NEAR(mixed_translation(&f, 2)[0], 7 + 0.5 * 0.5, 1e-6);
    RT_ASSERT_NEAR(mixed_translation(&f, 2)[2], 7 + 0.5 * 1.5, 1e-6);
    fixture_stop(&f);
}

/* An additive clip built once from a raw clip (makeClipAdditive) blends as the sampled difference
 * for LINEAR channels; its keys hold v - v_ref and conj(q_ref) * q. */
static void test_additive_clip_built_once(void** state) {
    (void)state;
    fixture f;
    fixture_start(&f);
    ga_raw_clip* raw = NULL;
    assert_int_equal(ga_raw_clip_create(f.rt.doc, 0, NULL, &raw), GA_SUCCESS);
    assert_int_equal(ga_raw_clip_make_additive(f.rt.rig, raw, 0.25f, NULL), GA_SUCCESS);
    for (uint32_t i = 0; i < raw->track_count; i++) {
        const ga_raw_track* t = &raw->tracks[i];
        if (t->path == GA_PATH_TRANSLATION) { /* keys 0 and (1,2,3) minus the value at 0.25 s */
            RT_ASSERT_NEAR(t->values[0], -0.25, 1e-6);
            RT_ASSERT_NEAR(t->values[5], 3 - 0.75, 1e-6);
        }
        if (t->path == GA_PATH_ROTATION) { /* first key identity: conj(q_ref), w of q_ref > 0 */
            assert_true(t->values[1] < 0.0f);
            RT_ASSERT_NEAR(t->values[0] * t->values[0] + t->values[1] * t->values[1] + t->values[3] * t->values[3], 1,
                           1e-6);
        }
    }
    ga_clip* additive = NULL;
    assert_int_equal(ga_clip_create_from_raw(f.rt.rig, raw, NULL, &additive), GA_SUCCESS);
    ga_raw_clip_free(raw);
    ga_mixer* other = NULL;
    assert_int_equal(ga_mixer_create(f.rt.rig, NULL, &other), GA_SUCCESS);
    ga_action_desc desc;
    memset(&desc, 0, sizeof desc);
    desc.clip = additive;
    desc.blend = GA_BLEND_ADDITIVE_CLIP;
    uint32_t a = 0, b = 0;
    assert_int_equal(ga_mixer_add_action(other, &desc, &a), GA_SUCCESS);
    desc.clip = f.rt.clip;
    desc.blend = GA_BLEND_ADDITIVE;
    desc.reference_time = 0.25f;
    assert_int_equal(ga_mixer_add_action(f.mixer, &desc, &b), GA_SUCCESS);
    ga_action_set_weight(other, a, 0.7);
    ga_action_set_weight(f.mixer, b, 0.7);
    ga_action_play(other, a);
    ga_action_play(f.mixer, b);
    for (int u = 0; u < 20; u++) {
        ga_mixer_update(other, 0.09);
        ga_mixer_update(f.mixer, 0.09);
        const ga_pose* p = ga_mixer_pose(other);
        const ga_pose* q = ga_mixer_pose(f.mixer);
        for (uint32_t i = 0; i < 9; i++) RT_ASSERT_NEAR(p->translations[i], q->translations[i], 1e-5);
        for (uint32_t i = 0; i < 12; i++) RT_ASSERT_NEAR(p->rotations[i], q->rotations[i], 1e-5);
    }
    ga_mixer_free(other);
    ga_clip_free(additive);
    fixture_stop(&f);
}

/* Every loop boundary crossed gives exactly one "loop" unit: per update, the sum of loop_delta equals
 * floor(t_after / d) - floor(t_before / d) of the unwrapped clip time, for any dt (also longer than
 * the clip), forwards, backwards and ping-pong. */
static void check_loop_events(fixture* f, ga_loop_mode mode, double time_scale, double dt) {
    ga_mixer_free(f->mixer);
    assert_int_equal(ga_mixer_create(f->rt.rig, NULL, &f->mixer), GA_SUCCESS);
    uint32_t a = add(f, f->lift, GA_BLEND_NORMAL, NULL); /* duration 2 */
    ga_action_set_loop(f->mixer, a, mode, GA_REPEAT_FOREVER);
    ga_action_set_time_scale(f->mixer, a, time_scale);
    ga_action_set_time(f->mixer, a, 0.3137); /* no update lands within 1e-3 of a boundary */
    ga_action_play(f->mixer, a);
    double unwrapped = 0.3137, total_delta = 0;
    for (int u = 0; u < 400; u++) {
        const double before = unwrapped;
        unwrapped += dt * time_scale;
        ga_mixer_update(f->mixer, dt);
        uint32_t count = 0, dropped = 0;
        const ga_mixer_event* events = ga_mixer_events(f->mixer, &count, &dropped);
        assert_int_equal(dropped, 0);
        long expected = (long)floor(unwrapped / 2.0) - (long)floor(before / 2.0);
        long sum = 0;
        for (uint32_t e = 0; e < count; e++) {
            assert_int_equal(events[e].type, GA_MIXER_EVENT_LOOP);
            assert_int_equal(events[e].action, a);
            assert_true(events[e].loop_delta != 0);
            sum += events[e].loop_delta;
        }
        assert_true(count <= 1);
        if (sum != expected)
            fail_msg("dt %g scale %g update %d: loop_delta %ld, expected %ld", dt, time_scale, u, sum, expected);
        total_delta += (double)sum;
        /* the clip time stays in range */
        const double t = ga_action_time(f->mixer, a);
        assert_true(t >= 0 && t < 2.0);
    }
    RT_ASSERT_NEAR(total_delta, floor(unwrapped / 2.0) - floor(0.3137 / 2.0), 0);
}

static void test_loop_events_every_boundary(void** state) {
    (void)state;
    fixture f;
    fixture_start(&f);
    const double dts[] = {1.0 / 60.0, 0.013, 0.1, 0.7, 2.0 / 3.0, 2.5, 4.1, 9.9};
    const double scales[] = {1.0, -1.0, 1.7, -0.35};
    for (size_t i = 0; i < sizeof dts / sizeof dts[0]; i++)
        for (size_t k = 0; k < sizeof scales / sizeof scales[0]; k++) {
            check_loop_events(&f, GA_LOOP_REPEAT, scales[k], dts[i]);
            check_loop_events(&f, GA_LOOP_PINGPONG, scales[k], dts[i]);
        }
    fixture_stop(&f);
}

/* LoopOnce + clamp: one "finished" (direction 1), then held at the end, paused, not running. */
static void test_once_clamp_finishes_once(void** state) {
    (void)state;
    fixture f;
    fixture_start(&f);
    uint32_t a = add(&f, f.lift, GA_BLEND_NORMAL, NULL);
    ga_action_set_loop(f.mixer, a, GA_LOOP_ONCE, GA_REPEAT_FOREVER);
    ga_action_set_clamp_when_finished(f.mixer, a, 1);
    ga_action_play(f.mixer, a);
    int finished = 0;
    for (int u = 0; u < 50; u++) {
        ga_mixer_update(f.mixer, 0.1);
        uint32_t count = 0;
        const ga_mixer_event* events = ga_mixer_events(f.mixer, &count, NULL);
        for (uint32_t e = 0; e < count; e++) {
            assert_int_equal(events[e].type, GA_MIXER_EVENT_FINISHED);
            assert_int_equal(events[e].direction, 1);
            finished++;
        }
    }
    assert_int_equal(finished, 1);
    assert_false(ga_action_is_running(f.mixer, a));
    assert_true(ga_action_is_paused(f.mixer, a));
    RT_ASSERT_NEAR(ga_action_effective_time_scale(f.mixer, a), 0, 0);
    RT_ASSERT_NEAR(mixed_translation(&f, 0)[1], 4.0, 1e-6);
    fixture_stop(&f);
}

/* Cross-fade: weights follow the float32 ramps; at the end the faded-out action is disabled. */
static void test_cross_fade(void** state) {
    (void)state;
    fixture f;
    fixture_start(&f);
    uint32_t a = add(&f, f.rt.clip, GA_BLEND_NORMAL, NULL);
    uint32_t b = add(&f, f.lift, GA_BLEND_NORMAL, NULL);
    ga_action_play(f.mixer, a);
    ga_action_play(f.mixer, b);
    ga_action_cross_fade(f.mixer, a, b, 1.0, 0);
    ga_mixer_update(f.mixer, 0.25);
    RT_ASSERT_NEAR(ga_action_effective_weight(f.mixer, a), 0.75, 1e-7);
    RT_ASSERT_NEAR(ga_action_effective_weight(f.mixer, b), 0.25, 1e-7);
    for (int u = 0; u < 4; u++) ga_mixer_update(f.mixer, 0.25);
    assert_false(ga_action_is_enabled(f.mixer, a));
    RT_ASSERT_NEAR(ga_action_effective_weight(f.mixer, a), 0, 0);
    RT_ASSERT_NEAR(ga_action_effective_weight(f.mixer, b), 1, 0);
    fixture_stop(&f);
}

/* ---- root motion ---- */

/* A fresh mixer with one "lift" action (node 0 y: 0 -> 4 over 2 s, so the root's motion is 2 per
 * second of clip time) and root motion on node 0's y axis. */
static uint32_t root_motion_mixer(fixture* f, ga_loop_mode mode, double time_scale, double start) {
    ga_mixer_free(f->mixer);
    assert_int_equal(ga_mixer_create(f->rt.rig, NULL, &f->mixer), GA_SUCCESS);
    uint32_t a = add(f, f->lift, GA_BLEND_NORMAL, NULL);
    assert_int_equal(ga_mixer_set_root_motion(f->mixer, ga_rig_node_slot(f->rt.rig, 0), GA_AXIS_Y, 0), GA_SUCCESS);
    ga_action_set_loop(f->mixer, a, mode, GA_REPEAT_FOREVER);
    ga_action_set_time_scale(f->mixer, a, time_scale);
    ga_action_set_time(f->mixer, a, start);
    ga_action_play(f->mixer, a);
    return a;
}

/* Repeat: the summed deltas are 2 x the clip time played, whatever dt (also longer than the clip:
 * several loops in one update) and sign; so over k whole loops k x (end - start) = 4k. */
static void test_root_motion_repeat_any_dt(void** state) {
    (void)state;
    fixture f;
    fixture_start(&f);
    const double dts[] = {1.0 / 60.0, 0.013, 0.7, 2.0, 2.5, 4.1, 9.9};
    const double scales[] = {1.0, -1.0, 1.7, -0.35};
    for (size_t i = 0; i < sizeof dts / sizeof dts[0]; i++)
        for (size_t k = 0; k < sizeof scales / sizeof scales[0]; k++) {
            root_motion_mixer(&f, GA_LOOP_REPEAT, scales[k], 0.3137);
            double sum = 0, played = 0;
            const int updates = 150;
            for (int u = 0; u < updates; u++) {
                ga_mixer_update(f.mixer, dts[i]);
                played += dts[i] * scales[k];
                ga_root_motion motion;
                ga_mixer_root_motion(f.mixer, &motion);
                assert_true(motion.translation[0] == 0.0f && motion.translation[2] == 0.0f && motion.yaw == 0.0f);
                sum += motion.translation[1];
                /* the pose keeps the root in place on y (the rest value), x and z are animated (0 here) */
                RT_ASSERT_NEAR(mixed_translation(&f, 0)[1], 5.0, 0);
                RT_ASSERT_NEAR(mixed_translation(&f, 0)[0], 0.0, 0);
            }
            const double expected = 2.0 * played;
            if (!(fabs(sum - expected) <= 1e-5 * fmax(1.0, fabs(expected))))
                fail_msg("dt %g scale %g: summed %.9g, expected %.9g", dts[i], scales[k], sum, expected);
        }
    /* exactly k whole loops: 30 updates of 1/15 s = 1 loop at scale 1 -> 4 */
    root_motion_mixer(&f, GA_LOOP_REPEAT, 1.0, 0.0);
    double sum = 0;
    for (int u = 0; u < 90; u++) {
        ga_mixer_update(f.mixer, 1.0 / 15.0);
        ga_root_motion motion;
        ga_mixer_root_motion(f.mixer, &motion);
        sum += motion.translation[1];
    }
    RT_ASSERT_NEAR(sum, 3 * 4.0, 1e-5 * 12);
    fixture_stop(&f);
}

/* Ping-pong: the motion follows the shown clip time (a triangle wave): back to the start after two
 * rounds; also after switching to a negative time scale. */
static double triangle(double unwrapped) {
    double x = fmod(unwrapped, 4.0);
    return x < 2.0 ? x : 4.0 - x;
}

static void test_root_motion_pingpong(void** state) {
    (void)state;
    fixture f;
    fixture_start(&f);
    const double dts[] = {1.0 / 60.0, 0.013, 0.7, 2.5, 4.1};
    for (size_t i = 0; i < sizeof dts / sizeof dts[0]; i++) {
        uint32_t a = root_motion_mixer(&f, GA_LOOP_PINGPONG, 1.3, 0.3137);
        double sum = 0, unwrapped = 0.3137, scale = 1.3;
        for (int u = 0; u < 200; u++) {
            if (u == 120) {
                scale = -0.4;
                ga_action_set_time_scale(f.mixer, a, scale);
            }
            ga_mixer_update(f.mixer, dts[i]);
            unwrapped += dts[i] * scale;
            ga_root_motion motion;
            ga_mixer_root_motion(f.mixer, &motion);
            sum += motion.translation[1];
        }
        const double expected = 2.0 * (triangle(unwrapped) - triangle(0.3137));
        if (!(fabs(sum - expected) <= 1e-5 * fmax(1.0, fabs(expected))))
            fail_msg("ping-pong dt %g: summed %.9g, expected %.9g", dts[i], sum, expected);
    }
    fixture_stop(&f);
}

/* Two layers: the weighted mean of their motions (weights summing above 1 are normalized). */
static void test_root_motion_blend(void** state) {
    (void)state;
    fixture f;
    fixture_start(&f);
    uint32_t a = root_motion_mixer(&f, GA_LOOP_REPEAT, 1.0, 0.0);
    uint32_t b = add(&f, f.lift, GA_BLEND_NORMAL, NULL);
    ga_action_set_time_scale(f.mixer, b, 3.0);
    ga_action_set_weight(f.mixer, a, 1.0);
    ga_action_set_weight(f.mixer, b, 3.0);
    ga_action_play(f.mixer, b);
    ga_mixer_update(f.mixer, 0.1); /* a moves 0.2, b 0.6 */
    ga_root_motion motion;
    ga_mixer_root_motion(f.mixer, &motion);
    RT_ASSERT_NEAR(motion.translation[1], (1.0 * 0.2 + 3.0 * 0.6) / 4.0, 1e-6);
    assert_int_equal(ga_mixer_set_root_motion(f.mixer, 3, GA_AXIS_X, 0), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_mixer_set_root_motion(f.mixer, 0, 8, 0), GA_ERROR_INVALID_ARGUMENT);
    fixture_stop(&f);
}

/* ---- sync groups ---- */

/* slide (1 s) and lift (2 s) in one group at weights w and 1 - w: one normalized phase after every
 * update, for every weight and dt; the heavier action leads (its time advances by dt, it alone fires
 * the loop events: one unit per phase boundary); switching weights hands over the lead in phase. */
static void test_sync_group_phase(void** state) {
    (void)state;
    fixture f;
    fixture_start(&f);
    const double weights[] = {0.1, 0.3, 0.7, 0.9};
    const double dts[] = {1.0 / 60.0, 0.013, 0.7, 2.5};
    for (size_t wi = 0; wi < sizeof weights / sizeof weights[0]; wi++)
        for (size_t di = 0; di < sizeof dts / sizeof dts[0]; di++) {
            ga_mixer_free(f.mixer);
            assert_int_equal(ga_mixer_create(f.rt.rig, NULL, &f.mixer), GA_SUCCESS);
            uint32_t slide = add(&f, f.rt.clip, GA_BLEND_NORMAL, NULL), lift = add(&f, f.lift, GA_BLEND_NORMAL, NULL);
            ga_action_set_sync_group(f.mixer, slide, 1);
            ga_action_set_sync_group(f.mixer, lift, 1);
            ga_action_set_weight(f.mixer, slide, weights[wi]);
            ga_action_set_weight(f.mixer, lift, 1 - weights[wi]);
            ga_action_set_time(f.mixer, slide, 0.1234);
            ga_action_set_time(f.mixer, lift, 0.2468); /* same phase */
            ga_action_play(f.mixer, slide);
            ga_action_play(f.mixer, lift);
            double leader_unwrapped = weights[wi] > 0.5 ? 0.1234 : 0.2468 / 2.0; /* in phase units */
            long boundaries = 0, loop_units = 0;
            for (int u = 0; u < 120; u++) {
                if (u == 60) { /* hand over the lead */
                    ga_action_set_weight(f.mixer, slide, 1 - weights[wi]);
                    ga_action_set_weight(f.mixer, lift, weights[wi]);
                }
                /* the leader of this update: the heavier one (weights are set before the update) */
                const int slide_leads =
                    ga_action_effective_weight(f.mixer, slide) > ga_action_effective_weight(f.mixer, lift);
                const double before = leader_unwrapped;
                leader_unwrapped += dts[di] / (slide_leads ? 1.0 : 2.0);
                boundaries += (long)floor(leader_unwrapped) - (long)floor(before);
                ga_mixer_update(f.mixer, dts[di]);
                const double phase_slide = ga_action_time(f.mixer, slide) / 1.0;
                const double phase_lift = ga_action_time(f.mixer, lift) / 2.0;
                if (!(fabs(phase_slide - phase_lift) <= 1e-9))
                    fail_msg("w %g dt %g update %d: phases %.12g and %.12g", weights[wi], dts[di], u, phase_slide,
                             phase_lift);
                RT_ASSERT_NEAR(phase_slide, leader_unwrapped - floor(leader_unwrapped), 1e-9);
                uint32_t count = 0;
                const ga_mixer_event* events = ga_mixer_events(f.mixer, &count, NULL);
                assert_true(count <= 1);
                for (uint32_t e = 0; e < count; e++) {
                    assert_int_equal(events[e].action, slide_leads ? slide : lift);
                    loop_units += events[e].loop_delta;
                }
            }
            assert_int_equal(loop_units, boundaries);
        }
    fixture_stop(&f);
}

/* ---- allocation: setup only ---- */

typedef struct counting {
    size_t allocations;
} counting;

static void* counting_alloc(void* user, size_t size) {
    ((counting*)user)->allocations++;
    return aligned_alloc(16, (size + 15u) & ~(size_t)15u);
}

static void counting_free(void* user, void* ptr) {
    (void)user;
    free(ptr);
}

static void test_update_allocates_nothing(void** state) {
    (void)state;
    fixture f;
    fixture_start(&f);
    counting c = {0};
    ga_mixer_options options;
    memset(&options, 0, sizeof options);
    options.allocator.alloc = counting_alloc;
    options.allocator.free = counting_free;
    options.allocator.user = &c;
    options.max_actions = 2;
    ga_mixer* m = NULL;
    assert_int_equal(ga_mixer_create(f.rt.rig, &options, &m), GA_SUCCESS);
    ga_action_desc desc;
    memset(&desc, 0, sizeof desc);
    desc.clip = f.rt.clip;
    assert_int_equal(ga_mixer_add_action(m, &desc, NULL), GA_SUCCESS);
    desc.clip = f.lift;
    desc.blend = GA_BLEND_ADDITIVE;
    assert_int_equal(ga_mixer_add_action(m, &desc, NULL), GA_SUCCESS);
    assert_int_equal(ga_mixer_add_action(m, &desc, NULL), GA_ERROR_LIMIT_EXCEEDED);
    const size_t after_setup = c.allocations;
    ga_action_play(m, 0);
    ga_action_play(m, 1);
    ga_action_cross_fade(m, 0, 1, 0.5, 1);
    for (int u = 0; u < 100; u++) ga_mixer_update(m, 0.037);
    ga_action_stop(m, 0);
    ga_mixer_update(m, 0.037);
    assert_int_equal(c.allocations, after_setup);
    ga_mixer_free(m);
    fixture_stop(&f);
}

static void test_bad_arguments(void** state) {
    (void)state;
    fixture f;
    fixture_start(&f);
    ga_mixer* m = NULL;
    assert_int_equal(ga_mixer_create(NULL, NULL, &m), GA_ERROR_INVALID_ARGUMENT);
    assert_null(m);
    ga_action_desc desc;
    memset(&desc, 0, sizeof desc);
    assert_int_equal(ga_mixer_add_action(f.mixer, &desc, NULL), GA_ERROR_INVALID_ARGUMENT); /* no clip */
    /* a clip of another rig */
    ga_rig* other = NULL;
    assert_int_equal(ga_rig_create(f.rt.doc, NULL, &other), GA_SUCCESS);
    ga_clip* foreign = NULL;
    assert_int_equal(ga_clip_create(f.rt.doc, other, 0, NULL, &foreign), GA_SUCCESS);
    desc.clip = foreign;
    assert_int_equal(ga_mixer_add_action(f.mixer, &desc, NULL), GA_ERROR_INVALID_ARGUMENT);
    ga_clip_free(foreign);
    ga_rig_free(other);
    /* out-of-range actions are ignored */
    ga_action_play(f.mixer, 7);
    ga_mixer_update(f.mixer, 0.1);
    assert_false(ga_action_is_active(f.mixer, 7));
    RT_ASSERT_NEAR(mixed_translation(&f, 0)[0], 5.0, 0);
    ga_mixer_free(NULL);
    fixture_stop(&f);
}

/* ---- the blend kernels (kernels.h ga__mix_fn): every path gives the scalar reference's bits ---- */

static uint32_t lcg(uint32_t* state) {
    *state = *state * 1664525u + 1013904223u;
    return *state >> 8;
}

static float lcg_float(uint32_t* state) { return (float)lcg(state) / 16777216.0f * 2.0f - 1.0f; } /* [-1, 1) */

/* Quaternion i of a set with every case of slerpFlat: equal, nearly equal (lerp), opposite
 * hemispheres, more than 91 degrees apart (libm weights), ordinary. `other` is the partner set. */
static void kernel_quat(uint32_t* state, uint32_t i, const float* other, float* q) {
    for (int c = 0; c < 4; c++) q[c] = lcg_float(state);
    switch (i % 5) {
    case 0: memcpy(q, other, 4 * sizeof(float)); return; /* equal */
    case 1:
        for (int c = 0; c < 4; c++) q[c] = other[c] + 0.001f * q[c]; /* dot > 0.9995 after normalizing */
        break;
    case 2:
        for (int c = 0; c < 4; c++) q[c] = -other[c] + 0.2f * q[c]; /* negative dot */
        break;
    case 3:
        for (int c = 0; c < 4; c++) q[c] = other[c] + 0.035f * q[c]; /* dot near the 0.9995 switch */
        break;
    default: break; /* random: often more than 91 degrees apart */
    }
    float length = sqrtf(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int c = 0; c < 4; c++) q[c] /= length;
}

enum { KERNEL_ITEMS = 37 }; /* four 8-lane steps and a partial one */

typedef struct kernel_data {
    float value[4 * KERNEL_ITEMS], incoming[4 * KERNEL_ITEMS], reference[4 * KERNEL_ITEMS];
    float original[4 * KERNEL_ITEMS], additive[4 * KERNEL_ITEMS];
    float weights[4 * KERNEL_ITEMS], weights_additive[4 * KERNEL_ITEMS];
} kernel_data;

static void kernel_data_fill(kernel_data* d, uint32_t seed) {
    uint32_t state = seed;
    for (uint32_t i = 0; i < KERNEL_ITEMS; i++) {
        float* v = d->value + 4 * i;
        for (int c = 0; c < 4; c++) v[c] = lcg_float(&state);
        kernel_quat(&state, 4, v, v); /* a random unit quaternion */
        kernel_quat(&state, i, v, d->incoming + 4 * i);
        kernel_quat(&state, i + 1, v, d->original + 4 * i);
        kernel_quat(&state, i + 2, d->incoming + 4 * i, d->additive + 4 * i);
        kernel_quat(&state, i + 3, v, d->reference + 4 * i);
    }
    for (uint32_t i = 0; i < 4 * KERNEL_ITEMS; i++) {
        /* weight sums: 0 (the first layer), below 1 (rest fill), 1 and above */
        const uint32_t pick = lcg(&state) % 4;
        d->weights[i] = pick == 0   ? 0.0f
                        : pick == 1 ? 0.25f + 0.5f * (lcg_float(&state) + 1.0f) * 0.5f
                                    : 1.0f + (float)pick;
        d->weights_additive[i] = lcg(&state) % 3 == 0 ? 0.0f : 0.6f;
    }
}

/* Runs every blend kernel on `d` with one table, on runs of every length 1..KERNEL_ITEMS. */
static void kernel_run_all(const ga__kernels* k, kernel_data* d, float weight) {
    for (uint32_t count = 1; count <= KERNEL_ITEMS; count += 6) {
        k->mix_lerp(d->value, d->incoming, weight, d->weights, 4 * count);
        k->mix_slerp(d->value, d->incoming, weight, d->weights, count);
        k->mix_additive_lerp(d->additive, d->incoming, d->reference, weight, d->weights_additive, 4 * count);
        k->mix_additive_slerp(d->additive, d->incoming, d->reference, weight, d->weights_additive, count);
        k->mix_additive_slerp(d->additive, d->incoming, d->reference, 1.0f, d->weights_additive, count);
        k->mix_apply_slerp(d->value, d->original, d->additive, d->weights, d->weights_additive, count);
        k->mix_apply_lerp(d->value, d->original, d->additive, d->weights, d->weights_additive, 4 * count);
        /* the segment kernels (one t or weight for the whole run; quaternions in a scattered order) */
        uint32_t at[KERNEL_ITEMS];
        for (uint32_t j = 0; j < KERNEL_ITEMS; j++) at[j] = 4 * ((j * 7 + count) % KERNEL_ITEMS);
        const float t = 0.9f * weight; /* in (0, 1) */
        k->mix_blend_lerp(d->value, d->incoming, t, 4 * count);
        k->mix_blend_slerp(d->value, d->incoming, at, t, count);
        k->mix_blend_slerp(d->original, d->value, at, 1.0f - t, count);
        k->mix_add_lerp(d->value, d->incoming, d->reference, weight, 4 * count);
        k->mix_add_slerp(d->value, d->incoming, d->reference, at, weight, count);
        k->mix_add_slerp(d->original, d->incoming, d->reference, at, 1.0f, count);
        k->mix_accumulate_additive_slerp(d->additive, d->incoming, d->reference, at, weight, 1, count);
        k->mix_accumulate_additive_slerp(d->additive, d->original, d->reference, at, weight, 0, count);
        k->mix_accumulate_additive_lerp(d->additive, d->incoming, d->reference, weight, (int)(count & 1), 4 * count);
        k->mix_combine_slerp(d->value, d->additive, at, count);
        k->mix_combine_lerp(d->original, d->additive, 4 * count);
        for (uint32_t i = 0; i < 4 * KERNEL_ITEMS; i++) { /* the next round starts with fresh weight sums */
            d->weights[i] = (float)((i * 7u + count) % 4) * 0.4f;
            d->weights_additive[i] = (float)((i + count) % 2) * 0.7f;
        }
    }
}

static void test_blend_kernels_agree_bit_for_bit(void** state) {
    (void)state;
    int compared = 0;
    for (uint32_t seed = 1; seed <= 8; seed++) {
        const float weight = 0.125f * (float)seed; /* 0.125 .. 1 */
        kernel_data reference;
        kernel_data_fill(&reference, seed);
        kernel_run_all(&ga__kernels_scalar, &reference, weight);
        for (int simd = GA__SIMD_SCALAR + 1; simd < GA__SIMD_COUNT; simd++) {
            const ga__kernels* k = ga__kernels_get(simd);
            if (!k) continue; /* not in this build or on this CPU */
            kernel_data d;
            kernel_data_fill(&d, seed);
            kernel_run_all(k, &d, weight);
            assert_memory_equal(&d, &reference, sizeof d);
            compared++;
        }
    }
#ifdef GA__KERNELS_SSE2
    assert_true(compared > 0);
#endif
}

/* The scalar reference against the formulas themselves: the first layer copies, a second one lerps
 * by w / sum, rest fill mixes the original in by 1 - sum, additive layers add. */
static void test_blend_kernels_semantics(void** state) {
    (void)state;
    float value[3] = {9, 9, 9}, sums[3] = {0, 0, 0};
    const float first[3] = {1, 2, 3}, second[3] = {3, 6, 9};
    ga__kernels_scalar.mix_lerp(value, first, 0.2f, sums, 3); /* copies */
    assert_memory_equal(value, first, sizeof first);
    ga__kernels_scalar.mix_lerp(value, second, 0.6f, sums, 3); /* (0.2 * first + 0.6 * second) / 0.8 */
    for (int i = 0; i < 3; i++) {
        RT_ASSERT_NEAR(value[i], (0.2 * first[i] + 0.6 * second[i]) / 0.8, 1e-6);
        RT_ASSERT_NEAR(sums[i], 0.8, 1e-7);
    }
    const float original[3] = {0, 0, 0}, additive[3] = {1, 1, 1};
    float additive_sums[3] = {0.5f, 0.0f, 0.5f};
    const float before[3] = {value[0], value[1], value[2]};
    ga__kernels_scalar.mix_apply_lerp(value, original, additive, sums, additive_sums, 3);
    RT_ASSERT_NEAR(value[0], before[0] * 0.8 + 1, 1e-6); /* 0.2 of the original (0), plus the additive */
    RT_ASSERT_NEAR(value[1], before[1] * 0.8, 1e-6);
    assert_true(sums[0] == 0.0f && additive_sums[0] == 0.0f); /* reset for the next update */
    /* quaternions: the first layer copies; slerp halfway between identity and 90 degrees about z */
    float q[4] = {0, 0, 0, 1}, q_sum = 0;
    const float identity[4] = {0, 0, 0, 1}, quarter[4] = {0, 0, 0.70710678f, 0.70710678f};
    ga__kernels_scalar.mix_slerp(q, identity, 0.5f, &q_sum, 1);
    ga__kernels_scalar.mix_slerp(q, quarter, 0.5f, &q_sum, 1);
    RT_ASSERT_NEAR(q[2], sin(3.14159265358979 / 8), 1e-6);
    RT_ASSERT_NEAR(q[3], cos(3.14159265358979 / 8), 1e-6);
}

/* Whole updates of three layers, a masked additive layer, a cross-fade and a stop on the Pab character
 * give the same pose bits on every kernel path. */
static void test_mixer_paths_agree_bit_for_bit(void** state) {
    (void)state;
    if (!ts_corpus_available()) {
        skip();
        return;
    }
    char* path = ts_format("%s/real/pab/pab_character.glb", ts_corpus_dir());
    ga_load_options load;
    memset(&load, 0, sizeof load);
    ga_document* doc = NULL;
    assert_int_equal(ga_load_file(&load, path, &doc), GA_SUCCESS);
    free(path);
    const char* names[4] = {"walk", "jog", "crossarms", "run"};
    uint32_t animations[4];
    for (int i = 0; i < 4; i++) {
        int found = -1;
        for (uint32_t a = 0; a < doc->animation_count; a++)
            if (strcmp(doc->animations[a].name.data, names[i]) == 0) found = (int)a;
        assert_true(found >= 0);
        animations[i] = (uint32_t)found;
    }
    float* reference = NULL;
    size_t floats = 0;
    int compared = 0;
    for (uint32_t kernel = GA_KERNEL_PATH_SCALAR; kernel <= GA_KERNEL_PATH_AVX512; kernel++) {
        ga_runtime_options options;
        memset(&options, 0, sizeof options);
        options.kernel_path = kernel;
        ga_rig* rig = NULL;
        const ga_result made = ga_rig_create(doc, &options, &rig);
        if (made == GA_ERROR_UNSUPPORTED) continue; /* not in this build or on this CPU */
        assert_int_equal(made, GA_SUCCESS);
        ga_clip* clips[4];
        for (int i = 0; i < 4; i++)
            assert_int_equal(ga_clip_create(doc, rig, animations[i], NULL, &clips[i]), GA_SUCCESS);
        const uint32_t nodes = ga_rig_node_count(rig);
        float* mask = calloc(nodes, sizeof(float));
        assert_non_null(mask);
        uint32_t spine = 0;
        while (spine < doc->node_count && strcmp(doc->nodes[spine].name.data, "Spine1") != 0) spine++;
        assert_int_equal(ga_mask_subtrees(rig, &spine, 1, NULL, 0, mask), GA_SUCCESS);
        mask[ga_rig_node_slot(rig, spine)] = 0.5f; /* fractional too */
        ga_mixer* m = NULL;
        assert_int_equal(ga_mixer_create(rig, NULL, &m), GA_SUCCESS);
        const double weights[4] = {0.5, 0.3, 0.6, 0.4};
        for (uint32_t i = 0; i < 4; i++) {
            ga_action_desc desc;
            memset(&desc, 0, sizeof desc);
            desc.clip = clips[i];
            desc.blend = i == 3 ? GA_BLEND_ADDITIVE : GA_BLEND_NORMAL;
            desc.mask = i == 3 ? mask : NULL;
            assert_int_equal(ga_mixer_add_action(m, &desc, NULL), GA_SUCCESS);
            ga_action_set_weight(m, i, weights[i]);
            ga_action_play(m, i);
        }
        floats = 10u * nodes;
        float* poses = malloc(60 * floats * sizeof(float));
        assert_non_null(poses);
        for (size_t u = 0; u < 60; u++) {
            if (u == 20) ga_action_cross_fade(m, 0, 1, 0.5, 1);
            if (u == 40) ga_action_stop(m, 2);
            ga_mixer_update(m, 1.0 / 30);
            const ga_pose* pose = ga_mixer_pose(m);
            memcpy(poses + u * floats, pose->translations, 3 * nodes * sizeof(float));
            memcpy(poses + u * floats + 3 * nodes, pose->rotations, 4 * nodes * sizeof(float));
            memcpy(poses + u * floats + 7 * nodes, pose->scales, 3 * nodes * sizeof(float));
        }
        if (!reference) reference = poses;
        else {
            assert_memory_equal(poses, reference, 60 * floats * sizeof(float));
            compared++;
            free(poses);
        }
        ga_mixer_free(m);
        free(mask);
        for (int i = 0; i < 4; i++) ga_clip_free(clips[i]);
        ga_rig_free(rig);
    }
    free(reference);
    ga_document_free(doc);
#ifdef GA__KERNELS_SSE2
    assert_true(compared > 0);
#endif
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_action_equals_sample),
        cmocka_unit_test(test_rest_fill_below_one),
        cmocka_unit_test(test_two_layers_weighted_average),
        cmocka_unit_test(test_fractional_mask),
        cmocka_unit_test(test_additive_on_rest),
        cmocka_unit_test(test_additive_clip_built_once),
        cmocka_unit_test(test_loop_events_every_boundary),
        cmocka_unit_test(test_once_clamp_finishes_once),
        cmocka_unit_test(test_cross_fade),
        cmocka_unit_test(test_root_motion_repeat_any_dt),
        cmocka_unit_test(test_root_motion_pingpong),
        cmocka_unit_test(test_root_motion_blend),
        cmocka_unit_test(test_sync_group_phase),
        cmocka_unit_test(test_update_allocates_nothing),
        cmocka_unit_test(test_bad_arguments),
        cmocka_unit_test(test_blend_kernels_agree_bit_for_bit),
        cmocka_unit_test(test_blend_kernels_semantics),
        cmocka_unit_test(test_mixer_paths_agree_bit_for_bit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
