/* Compact clips (GA_CLIP_KEYS_COMPACT) against the float clip of the same raw clip: per track, the
 * compact sample stays within the quantization bound computed here from the raw keys (translations
 * and scales: half a step of range / 65534 per component plus float rounding; rotations: the
 * smallest-three angular bound), tracks that stay float give the float clip's bits, every kernel path
 * gives the same bits, and the memory report counts 6 bytes per compact key. Corpus: the Pab
 * character's clips and CesiumMan; synthetic: constant tracks, one key, huge ranges, negative w,
 * quaternions at the smallest-three index boundaries, STEP, non-finite keys (refused). */
#include "test_support.h"
#include "rt_fixture.h"

#include "runtime/kernels/kernels.h"
#include "runtime/runtime.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The rotation bound: components step 1 / (16383 sqrt 2), error at most half a step each; the
 * reconstructed largest component moves at most sqrt(3) times their distance (it is >= 1/2), so the
 * quaternion moves at most 2 * (sqrt(3) / 2) step and the rotation angle (twice the quaternion angle)
 * at most 2 sqrt(3) step = 1.495e-4 rad; slerp keeps it (both keys within it). Plus float rounding of
 * the two samplers (the float clip's own error is about 3e-7). */
static const double ROTATION_BOUND = 2.0 * 1.7320508075688772 / (16383.0 * 1.4142135623730951) + 2e-6;

typedef struct clip_pair {
    ga_clip* exact;   /* GA_CLIP_KEYS_FLOAT */
    ga_clip* compact; /* GA_CLIP_KEYS_COMPACT */
    void* memory[3];
    ga_pose pose[3]; /* float, compact, compact on another kernel path */
} clip_pair;

static ga_result make_pair(const ga_rig* rig, const ga_raw_clip* raw, clip_pair* pair, ts_diags* diags) {
    memset(pair, 0, sizeof *pair);
    ga_runtime_options options;
    memset(&options, 0, sizeof options);
    options.diagnostic = ts_collect;
    options.diagnostic_user = diags;
    assert_int_equal(ga_clip_create_from_raw(rig, raw, &options, &pair->exact), GA_SUCCESS);
    options.clip_keys = GA_CLIP_KEYS_COMPACT;
    const ga_result result = ga_clip_create_from_raw(rig, raw, &options, &pair->compact);
    if (result != GA_SUCCESS) return result;
    for (int i = 0; i < 3; i++) {
        const size_t bytes = ga_pose_bytes(rig);
        pair->memory[i] = aligned_alloc(16, (bytes + 15u) & ~(size_t)15u);
        assert_int_equal(ga_pose_init(rig, pair->memory[i], bytes, &pair->pose[i]), GA_SUCCESS);
    }
    return GA_SUCCESS;
}

static void free_pair(clip_pair* pair) {
    ga_clip_free(pair->exact);
    ga_clip_free(pair->compact);
    for (int i = 0; i < 3; i++) free(pair->memory[i]);
}

/* The compact clip at `time` gives the same bits on every kernel path as on the scalar one. */
static void check_paths(const clip_pair* pair, float time) {
    const ga_rig* rig = ga_clip_rig(pair->compact);
    const size_t nodes = ga_rig_node_count(rig);
    ga_pose* reference = (ga_pose*)&pair->pose[1];
    ga_pose* other = (ga_pose*)&pair->pose[2];
    ga__sample_using(pair->compact, time, NULL, reference, GA__SIMD_SCALAR);
    for (int simd = GA__SIMD_SSE2; simd < GA__SIMD_COUNT; simd++) {
        if (!ga__kernels_get(simd)) continue;
        ga__sample_using(pair->compact, time, NULL, other, simd);
        assert_memory_equal(reference->translations, other->translations, 3 * nodes * sizeof(float));
        assert_memory_equal(reference->rotations, other->rotations, 4 * nodes * sizeof(float));
        assert_memory_equal(reference->scales, other->scales, 3 * nodes * sizeof(float));
    }
}

static const ga_raw_track* raw_track_of(const ga_raw_clip* raw, uint32_t channel) {
    for (uint32_t i = 0; i < raw->track_count; i++)
        if (raw->tracks[i].channel == channel) return &raw->tracks[i];
    return NULL;
}

/* Rotation angle in radians between two unit quaternions (sign-blind). */
static double rotation_angle(const float* a, const float* b) {
    double dot = 0.0, plus = 0.0, minus = 0.0;
    for (int c = 0; c < 4; c++) dot += (double)a[c] * b[c];
    const double sign = dot < 0.0 ? -1.0 : 1.0;
    for (int c = 0; c < 4; c++) {
        const double d = (double)a[c] - sign * b[c], s = (double)a[c] + sign * b[c];
        minus += d * d;
        plus += s * s;
    }
    return 4.0 * atan2(sqrt(minus), sqrt(plus)); /* twice the angle between the 4-vectors */
}

static double ulp_of(double magnitude) {
    const float m = (float)fabs(magnitude);
    return (double)nextafterf(m, FLT_MAX) - (double)m;
}

typedef struct pair_stats {
    double rotation;     /* worst angle / bound */
    double vector;       /* worst component error / bound */
    uint32_t compared;   /* values compared */
    uint32_t overflowed; /* values where the float clip's lerp overflowed (compact finite) */
} pair_stats;

/* Per target: the bound of each of its three components (translations and scales). */
typedef struct vector_bounds {
    double component[3];
} vector_bounds;

/* The bound from the raw keys of each component: half a step of the range over 65534 steps, plus the
 * float rounding of decoding and interpolating values of that magnitude. */
static vector_bounds* compute_bounds(const ga_clip* clip, const ga_raw_clip* raw) {
    const uint32_t count = ga_clip_target_count(clip);
    vector_bounds* bounds = calloc(count ? count : 1, sizeof *bounds);
    for (uint32_t t = 0; t < count; t++) {
        const ga_clip_target* target = &ga_clip_targets(clip)[t];
        const ga_raw_track* track = raw_track_of(raw, target->channel);
        assert_non_null(track);
        if (target->width != 3 || track->interpolation == GA_INTERPOLATION_CUBICSPLINE) continue;
        for (uint32_t c = 0; c < 3; c++) {
            double low = track->values[c], high = track->values[c];
            for (uint32_t k = 0; k < track->key_count; k++) {
                const double v = track->values[(size_t)k * 3 + c];
                low = v < low ? v : low;
                high = v > high ? v : high;
            }
            bounds[t].component[c] = (high - low) / 65534.0 / 2.0 + 4.0 * ulp_of(fmax(fabs(low), fabs(high)));
        }
    }
    return bounds;
}

/* Samples both clips at `time` and checks every target against its bound. */
static void check_time(const clip_pair* pair, const ga_raw_clip* raw, const vector_bounds* bounds, float time,
                       pair_stats* stats) {
    check_paths(pair, time);
    ga_sample(pair->exact, time, NULL, (ga_pose*)&pair->pose[0]);
    ga_sample(pair->compact, time, NULL, (ga_pose*)&pair->pose[1]);
    const ga_clip_target* targets = ga_clip_targets(pair->exact);
    const ga_clip_target* compact_targets = ga_clip_targets(pair->compact);
    const uint32_t count = ga_clip_target_count(pair->exact);
    assert_int_equal(ga_clip_target_count(pair->compact), count);
    for (uint32_t t = 0; t < count; t++) {
        const ga_clip_target* target = &targets[t];
        assert_memory_equal(target, &compact_targets[t], sizeof *target);
        const ga_raw_track* track = raw_track_of(raw, target->channel);
        assert_non_null(track);
        float* banks[2][GA_BANK_COUNT];
        ga__pose_banks(&pair->pose[0], banks[0]);
        ga__pose_banks(&pair->pose[1], banks[1]);
        const float* exact = banks[0][target->bank] + target->offset;
        const float* compact = banks[1][target->bank] + target->offset;
        const int node_path = target->bank <= GA_BANK_SCALE && target->bank != GA_BANK_WEIGHTS;
        const int quantized = node_path && track->interpolation != GA_INTERPOLATION_CUBICSPLINE;
        stats->compared++;
        if (!quantized) { /* weights, cubic, properties stay float: the float clip's bits */
            assert_memory_equal(exact, compact, target->width * sizeof(float));
            continue;
        }
        if (target->bank == GA_BANK_ROTATION) {
            const double angle = rotation_angle(exact, compact);
            if (!(angle <= ROTATION_BOUND))
                fail_msg("channel %u at t=%.9g: rotation error %.3g rad > %.3g", target->channel, (double)time, angle,
                         ROTATION_BOUND);
            if (angle / ROTATION_BOUND > stats->rotation) stats->rotation = angle / ROTATION_BOUND;
            continue;
        }
        for (uint32_t c = 0; c < 3; c++) {
            const double bound = bounds[t].component[c];
            /* the float clip's own lerp overflows between keys -FLT_MAX and FLT_MAX (v1 - v0 = inf); the
             * compact clip lerps in lane space and stays finite, which is all that can be compared */
            if (!isfinite(exact[c])) {
                if (!isfinite(compact[c]))
                    fail_msg("channel %u component %u at t=%.9g: compact value %.9g is not finite", target->channel, c,
                             (double)time, (double)compact[c]);
                stats->overflowed++;
                continue;
            }
            const double error = fabs((double)exact[c] - (double)compact[c]);
            if (!(error <= bound))
                fail_msg("channel %u component %u at t=%.9g: error %.3g > bound %.3g (%.9g vs %.9g)", target->channel,
                         c, (double)time, error, bound, (double)exact[c], (double)compact[c]);
            if (bound > 0 && error / bound > stats->vector) stats->vector = error / bound;
        }
    }
}

/* Every key time, the midpoints, and random times (plus before and after the clip). */
static pair_stats check_clip(const ga_rig* rig, const ga_raw_clip* raw) {
    ts_diags* diags = calloc(1, sizeof *diags);
    clip_pair pair;
    assert_int_equal(make_pair(rig, raw, &pair, diags), GA_SUCCESS);
    pair_stats stats = {0, 0, 0, 0};
    vector_bounds* bounds = compute_bounds(pair.exact, raw);
    const float duration = ga_clip_duration(pair.exact);
    assert_true(ga_clip_duration(pair.compact) == duration);
    check_time(&pair, raw, bounds, -1.0f, &stats);
    check_time(&pair, raw, bounds, duration + 1.0f, &stats);
    for (uint32_t i = 0; i < raw->track_count; i++) { /* the key times of every distinct time array */
        const ga_raw_track* track = &raw->tracks[i];
        int seen = 0;
        for (uint32_t j = 0; j < i && !seen; j++)
            seen = raw->tracks[j].key_count == track->key_count &&
                   memcmp(raw->tracks[j].times, track->times, track->key_count * sizeof(float)) == 0;
        for (uint32_t k = 0; !seen && k < track->key_count; k++) {
            check_time(&pair, raw, bounds, track->times[k], &stats);
            if (k + 1 < track->key_count)
                check_time(&pair, raw, bounds, 0.5f * (track->times[k] + track->times[k + 1]), &stats);
        }
    }
    srand(14);
    for (int i = 0; i < 64; i++) check_time(&pair, raw, bounds, duration * (float)rand() / (float)RAND_MAX, &stats);
    free(bounds);
    free_pair(&pair);
    free(diags);
    return stats;
}

static ga_document* load_corpus(const char* relative) {
    char* path = ts_format("%s/%s", ts_corpus_dir(), relative);
    ga_load_options load;
    memset(&load, 0, sizeof load);
    ga_document* doc = NULL;
    assert_int_equal(ga_load_file(&load, path, &doc), GA_SUCCESS);
    free(path);
    return doc;
}

/* The Pab character with animation 0 as a float and as a compact clip (the corpus tests). */
typedef struct pab_fixture {
    ga_document* doc;
    ga_rig* rig;
    ga_clip* exact;   /* GA_CLIP_KEYS_FLOAT */
    ga_clip* compact; /* GA_CLIP_KEYS_COMPACT */
} pab_fixture;

static void pab_open(pab_fixture* pab) {
    memset(pab, 0, sizeof *pab);
    pab->doc = load_corpus("real/pab/pab_character.glb");
    assert_int_equal(ga_rig_create(pab->doc, NULL, &pab->rig), GA_SUCCESS);
    ga_runtime_options options;
    memset(&options, 0, sizeof options);
    assert_int_equal(ga_clip_create(pab->doc, pab->rig, 0, &options, &pab->exact), GA_SUCCESS);
    options.clip_keys = GA_CLIP_KEYS_COMPACT;
    assert_int_equal(ga_clip_create(pab->doc, pab->rig, 0, &options, &pab->compact), GA_SUCCESS);
}

static void pab_close(pab_fixture* pab) {
    ga_clip_free(pab->exact);
    ga_clip_free(pab->compact);
    ga_rig_free(pab->rig);
    ga_document_free(pab->doc);
}

static void check_document(const char* relative, int* quantized_rotations) {
    ga_document* doc = load_corpus(relative);
    ga_rig* rig = NULL;
    assert_int_equal(ga_rig_create(doc, NULL, &rig), GA_SUCCESS);
    assert_true(doc->animation_count > 0);
    for (uint32_t a = 0; a < doc->animation_count; a++) {
        ga_raw_clip* raw = NULL;
        assert_int_equal(ga_raw_clip_create(doc, a, NULL, &raw), GA_SUCCESS);
        const pair_stats stats = check_clip(rig, raw);
        assert_true(stats.compared > 0);
        if (stats.rotation > 0.0) (*quantized_rotations)++;
        printf("  %s animation %u: worst rotation %.2f of the bound, worst vector %.2f of the bound\n", relative, a,
               stats.rotation, stats.vector);
        ga_raw_clip_free(raw);
    }
    ga_rig_free(rig);
    ga_document_free(doc);
}

static void test_pab_character_within_bound(void** state) {
    (void)state;
    if (!ts_corpus_available()) {
        skip();
        return;
    }
    int quantized = 0;
    check_document("real/pab/pab_character.glb", &quantized);
    assert_true(quantized > 0); /* the compact clips differ from the float ones: the test can fail */
}

static void test_cesium_man_within_bound(void** state) {
    (void)state;
    if (!ts_corpus_available()) {
        skip();
        return;
    }
    int quantized = 0;
    check_document("real/ozz_cesium_man/cesium_man.gltf", &quantized);
    assert_true(quantized > 0);
}

/* ---- synthetic raw clips on a rig of `nodes` nodes ---- */

enum { NODES = 12, MAX_KEYS = 64 };

typedef struct synthetic {
    ga_document* doc;
    ga_rig* rig;
    ga_raw_clip raw;
    ga_raw_track tracks[16];
    float times[16][MAX_KEYS];
    float values[16][MAX_KEYS * 12];
} synthetic;

static synthetic* synthetic_start(void) {
    synthetic* s = calloc(1, sizeof *s);
    rt_builder* b = calloc(1, sizeof *b);
    s->doc = rt_load(b, "\"nodes\":[{\"children\":[1]},{\"children\":[2]},{},{},{},{},{},{},{},{},{},{}],"
                        "\"scenes\":[{\"nodes\":[0,3,4,5,6,7,8,9,10,11]}]");
    free(b);
    assert_int_equal(ga_rig_create(s->doc, NULL, &s->rig), GA_SUCCESS);
    s->raw.tracks = s->tracks;
    return s;
}

static void synthetic_stop(synthetic* s) {
    ga_rig_free(s->rig);
    ga_document_free(s->doc);
    free(s);
}

/* Adds a track of `keys` keys 1/30 s apart; returns its values to fill. */
static float* add_track(synthetic* s, int node, ga_path path, ga_interpolation interpolation, uint32_t keys) {
    const uint32_t i = s->raw.track_count++;
    ga_raw_track* t = &s->tracks[i];
    memset(t, 0, sizeof *t);
    t->channel = i;
    t->node = node;
    t->path = path;
    t->interpolation = interpolation;
    t->key_count = keys;
    t->components = path == GA_PATH_ROTATION ? 4 : 3;
    for (uint32_t k = 0; k < keys; k++) s->times[i][k] = (float)k / 30.0f;
    t->times = s->times[i];
    t->values = s->values[i];
    return s->values[i];
}

static void normalize(float* q) {
    const double n = sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2] + (double)q[3] * q[3]);
    for (int c = 0; c < 4; c++) q[c] = (float)(q[c] / n);
}

static void test_constant_and_single_key_tracks_are_exact(void** state) {
    (void)state;
    synthetic* s = synthetic_start();
    float* v = add_track(s, 0, GA_PATH_TRANSLATION, GA_INTERPOLATION_LINEAR, 10);
    for (int k = 0; k < 10; k++) v[3 * k] = 1.25f, v[3 * k + 1] = -3.5e7f, v[3 * k + 2] = 0.1f; /* extent 0 */
    v = add_track(s, 1, GA_PATH_SCALE, GA_INTERPOLATION_LINEAR, 1);                             /* one key */
    v[0] = 2.0f, v[1] = 1e-30f, v[2] = -7.0f;
    v = add_track(s, 2, GA_PATH_TRANSLATION, GA_INTERPOLATION_LINEAR, 4);
    for (int k = 0; k < 4; k++) v[3 * k] = (float)k, v[3 * k + 1] = 5.0f, v[3 * k + 2] = -(float)k;
    s->raw.duration = 0.2f;
    clip_pair pair;
    ts_diags diags;
    memset(&diags, 0, sizeof diags);
    assert_int_equal(make_pair(s->rig, &s->raw, &pair, &diags), GA_SUCCESS);
    for (int i = 0; i <= 40; i++) {
        const float time = 0.2f * (float)i / 40.0f;
        ga_sample(pair.compact, time, NULL, &pair.pose[1]);
        const float* t0 = pair.pose[1].translations + 3 * ga_rig_node_slot(s->rig, 0);
        assert_true(t0[0] == 1.25f && t0[1] == -3.5e7f && t0[2] == 0.1f); /* constant: bit-exact */
        const float* s1 = pair.pose[1].scales + 3 * ga_rig_node_slot(s->rig, 1);
        assert_true(s1[0] == 2.0f && s1[1] == 1e-30f && s1[2] == -7.0f);
        const float* t2 = pair.pose[1].translations + 3 * ga_rig_node_slot(s->rig, 2);
        assert_true(t2[1] == 5.0f); /* the constant component of a moving track */
    }
    free_pair(&pair);
    check_clip(s->rig, &s->raw); /* the moving track within its bound */
    synthetic_stop(s);
}

static void test_huge_ranges_within_bound(void** state) {
    (void)state;
    synthetic* s = synthetic_start();
    float* v = add_track(s, 0, GA_PATH_TRANSLATION, GA_INTERPOLATION_LINEAR, 32);
    srand(3);
    for (int k = 0; k < 32; k++) {
        v[3 * k] = k % 2 ? FLT_MAX : -FLT_MAX; /* the whole float range */
        v[3 * k + 1] = (float)((double)rand() / RAND_MAX * 2e30 - 1e30);
        v[3 * k + 2] = 1e20f + (float)k * 1e14f; /* far from 0, narrow */
    }
    v = add_track(s, 3, GA_PATH_SCALE, GA_INTERPOLATION_LINEAR, 32);
    for (int k = 0; k < 32; k++) v[3 * k] = 1e-38f * (float)k, v[3 * k + 1] = 3e38f, v[3 * k + 2] = -1e-3f * (float)k;
    const pair_stats stats = check_clip(s->rig, &s->raw);
    assert_true(stats.vector > 0.0);   /* the keys do move */
    assert_true(stats.overflowed > 0); /* the float clip overflows between -FLT_MAX and FLT_MAX */
    synthetic_stop(s);
}

/* Quaternions whose largest component is each of x y z w with either sign, ties and near-ties
 * between components (the smallest-three index boundaries), w < 0, and a zero key. */
static void test_rotation_index_boundaries_within_bound(void** state) {
    (void)state;
    synthetic* s = synthetic_start();
    static const float cases[][4] = {
        {1, 0, 0, 0},
        {0, -1, 0, 0},
        {0, 0, 1, 0},
        {0, 0, 0, -1},
        {0.5f, 0.5f, 0.5f, 0.5f},
        {-0.5f, 0.5f, -0.5f, 0.5f},
        {0.70710678f, 0.70710678f, 0, 0},
        {0, 0, -0.70710678f, 0.70710678f},
        {0.5f, 0.5000001f, 0.4999999f, -0.5f},
        {0.7f, -0.1f, 0.1f, -0.7000001f},
        {0.3f, -0.9f, 0.2f, -0.24f},
        {-0.1f, -0.2f, -0.3f, -0.927f},
        {0.57735f, 0.57735f, -0.57735f, 0.0001f},
    };
    const int n = (int)(sizeof cases / sizeof cases[0]);
    for (int node = 0; node < 11; node++) { /* LINEAR tracks: a slerp batch of 11 (8 lanes, then the last 8) */
        /* key 2j: a case, key 2j + 1: the midpoint to the next case on the short path, so that no
         * interval has keys 180 degrees apart (dot 0: the short path is undefined, either sampler may
         * go either way) */
        float* v = add_track(s, node, GA_PATH_ROTATION, GA_INTERPOLATION_LINEAR, (uint32_t)(2 * n - 1));
        for (int j = 0; j < n; j++) {
            float a[4], b[4];
            memcpy(a, cases[(j + node * 3) % n], sizeof a);
            memcpy(b, cases[(j + 1 + node * 3) % n], sizeof b);
            normalize(a);
            normalize(b);
            memcpy(v + 8 * j, a, sizeof a);
            if (j + 1 == n) break;
            const float sign = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] < 0.0f ? -1.0f : 1.0f;
            for (int c = 0; c < 4; c++) v[8 * j + 4 + c] = a[c] + sign * b[c];
            normalize(v + 8 * j + 4);
            if (node == 1) /* sign flips between neighbouring keys (the short path) */
                for (int c = 0; c < 4; c++) v[8 * j + 4 + c] = -v[8 * j + 4 + c];
        }
    }
    float* v = add_track(s, 11, GA_PATH_ROTATION, GA_INTERPOLATION_STEP, (uint32_t)n); /* compact STEP */
    for (int k = 0; k < n; k++) {
        memcpy(v + 4 * k, cases[n - 1 - k], 4 * sizeof(float));
        normalize(v + 4 * k);
    }
    const pair_stats stats = check_clip(s->rig, &s->raw);
    assert_true(stats.rotation > 0.0);

    /* Exact keys decode within the bound and keep their sign (w < 0 stays w < 0). */
    clip_pair pair;
    ts_diags diags;
    memset(&diags, 0, sizeof diags);
    assert_int_equal(make_pair(s->rig, &s->raw, &pair, &diags), GA_SUCCESS);
    for (int k = 0; k < n; k++) {
        ga_sample(pair.compact, (float)(2 * k) / 30.0f, NULL, &pair.pose[1]);
        float expected[4];
        memcpy(expected, cases[(k + 3 * 3) % n], sizeof expected);
        normalize(expected);
        const float* q = pair.pose[1].rotations + 4 * ga_rig_node_slot(s->rig, 3);
        assert_true(rotation_angle(q, expected) <= ROTATION_BOUND);
        for (int c = 0; c < 4; c++) /* the sign of every component survives (ties aside) */
            if (fabsf(expected[c]) > 1e-3f) assert_true((q[c] < 0) == (expected[c] < 0));
    }
    free_pair(&pair);
    synthetic_stop(s);
}

static void test_zero_rotation_key_is_identity(void** state) {
    (void)state;
    synthetic* s = synthetic_start();
    float* v = add_track(s, 0, GA_PATH_ROTATION, GA_INTERPOLATION_STEP, 2);
    memset(v, 0, 8 * sizeof(float));
    clip_pair pair;
    ts_diags diags;
    memset(&diags, 0, sizeof diags);
    assert_int_equal(make_pair(s->rig, &s->raw, &pair, &diags), GA_SUCCESS);
    ga_sample(pair.exact, 0.0f, NULL, &pair.pose[0]);
    ga_sample(pair.compact, 0.0f, NULL, &pair.pose[1]);
    const float* q = pair.pose[1].rotations + 4 * ga_rig_node_slot(s->rig, 0);
    assert_true(q[0] == 0.0f && q[1] == 0.0f && q[2] == 0.0f && q[3] == 1.0f);
    assert_memory_equal(pair.pose[0].rotations, pair.pose[1].rotations, 4 * NODES * sizeof(float));
    free_pair(&pair);
    synthetic_stop(s);
}

/* STEP translations and scales are compact too: held keys within the bound; cubic tracks stay float
 * (their bits are the float clip's, checked by check_time). */
static void test_step_and_cubic_tracks(void** state) {
    (void)state;
    synthetic* s = synthetic_start();
    float* v = add_track(s, 0, GA_PATH_TRANSLATION, GA_INTERPOLATION_STEP, 20);
    for (int k = 0; k < 60; k++) v[k] = sinf((float)k) * 3.0f;
    v = add_track(s, 1, GA_PATH_TRANSLATION, GA_INTERPOLATION_STEP, 20); /* next slot: one STEP3 run */
    for (int k = 0; k < 60; k++) v[k] = cosf((float)k) * 100.0f;
    v = add_track(s, 2, GA_PATH_SCALE, GA_INTERPOLATION_STEP, 20);
    for (int k = 0; k < 60; k++) v[k] = 1.0f + 0.01f * (float)k;
    v = add_track(s, 3, GA_PATH_TRANSLATION, GA_INTERPOLATION_CUBICSPLINE, 20);
    for (int k = 0; k < 180; k++) v[k] = sinf(0.1f * (float)k);
    v = add_track(s, 4, GA_PATH_ROTATION, GA_INTERPOLATION_CUBICSPLINE, 20);
    for (int k = 0; k < 60; k++) {
        for (int c = 0; c < 4; c++) v[12 * (k / 3) + 4 * (k % 3) + c] = (float)((k + c) % 5) * 0.25f;
        normalize(v + 12 * (k / 3) + 4 * (k % 3));
    }
    v = add_track(s, 5, GA_PATH_SCALE, GA_INTERPOLATION_LINEAR, 20);
    for (int k = 0; k < 60; k++) v[k] = 2.0f - 0.03f * (float)k;
    const pair_stats stats = check_clip(s->rig, &s->raw);
    assert_true(stats.vector > 0.0);
    ga_clip_memory memory;
    clip_pair pair;
    ts_diags diags;
    memset(&diags, 0, sizeof diags);
    assert_int_equal(make_pair(s->rig, &s->raw, &pair, &diags), GA_SUCCESS);
    assert_int_equal(ga_clip_memory_get(pair.compact, &memory), GA_SUCCESS);
    assert_int_equal(memory.compact_keys[GA_BANK_TRANSLATION], 40); /* the two STEP tracks, not the cubic one */
    assert_int_equal(memory.keys[GA_BANK_TRANSLATION], 60);
    assert_int_equal(memory.compact_keys[GA_BANK_SCALE], 40);
    assert_int_equal(memory.compact_keys[GA_BANK_ROTATION], 0);
    assert_int_equal(memory.value_bytes[GA_BANK_TRANSLATION], 40 * 6 + 20 * 36);
    free_pair(&pair);
    synthetic_stop(s);
}

static void test_non_finite_keys_are_refused(void** state) {
    (void)state;
    const float bad[3] = {NAN, INFINITY, -INFINITY};
    for (int path = 0; path < 3; path++) {
        for (int which = 0; which < 3; which++) {
            for (int step = 0; step < 2; step++) {
                synthetic* s = synthetic_start();
                float* v = add_track(s, 0, GA_PATH_TRANSLATION, GA_INTERPOLATION_LINEAR, 3);
                for (int k = 0; k < 9; k++) v[k] = (float)k;
                const ga_path p = (ga_path)path;
                v = add_track(s, 1, p, step ? GA_INTERPOLATION_STEP : GA_INTERPOLATION_LINEAR, 3);
                const int components = p == GA_PATH_ROTATION ? 4 : 3;
                for (int k = 0; k < 3 * components; k++) v[k] = p == GA_PATH_ROTATION ? 0.5f : 1.0f;
                v[components + 1] = bad[which];
                ts_diags diags;
                memset(&diags, 0, sizeof diags);
                ga_runtime_options options;
                memset(&options, 0, sizeof options);
                options.diagnostic = ts_collect;
                options.diagnostic_user = &diags;
                ga_clip* clip = NULL;
                assert_int_equal(ga_clip_create_from_raw(s->rig, &s->raw, &options, &clip), GA_SUCCESS);
                ga_clip_free(clip); /* the float clip keeps them */
                options.clip_keys = GA_CLIP_KEYS_COMPACT;
                clip = (ga_clip*)&options; /* must be reset to NULL */
                assert_int_equal(ga_clip_create_from_raw(s->rig, &s->raw, &options, &clip), GA_ERROR_INVALID_DATA);
                assert_null(clip);
                assert_true(ts_has(&diags, "COMPACT_KEY_NOT_FINITE"));
                int named = 0; /* the message names the bad track's channel (1), not its run's first (0) */
                for (size_t d = 0; d < diags.count; d++) named |= strstr(diags.items[d].message, "channel 1 ") != NULL;
                assert_true(named);
                synthetic_stop(s);
            }
        }
    }
}

static void test_invalid_option_is_refused(void** state) {
    (void)state;
    synthetic* s = synthetic_start();
    float* v = add_track(s, 0, GA_PATH_TRANSLATION, GA_INTERPOLATION_LINEAR, 2);
    memset(v, 0, 6 * sizeof(float));
    ga_runtime_options options;
    memset(&options, 0, sizeof options);
    options.clip_keys = 2;
    ga_clip* clip = NULL;
    assert_int_equal(ga_clip_create_from_raw(s->rig, &s->raw, &options, &clip), GA_ERROR_INVALID_ARGUMENT);
    assert_null(clip);
    assert_int_equal(ga_clip_memory_get(NULL, NULL), GA_ERROR_INVALID_ARGUMENT);
    synthetic_stop(s);
}

/* The compact clip gives the same bits on every kernel path, with and without cursors, and through
 * ga_sample_world_batch. */
static void test_kernel_paths_agree_bit_for_bit(void** state) {
    (void)state;
    if (!ts_corpus_available()) {
        skip();
        return;
    }
    pab_fixture pab;
    pab_open(&pab);
    ga_rig* rig = pab.rig;
    ga_clip* clip = pab.compact;
    const size_t bytes = ga_pose_bytes(rig);
    void* memory[2] = {aligned_alloc(16, (bytes + 15u) & ~(size_t)15u),
                       aligned_alloc(16, (bytes + 15u) & ~(size_t)15u)};
    ga_pose reference, pose;
    assert_int_equal(ga_pose_init(rig, memory[0], bytes, &reference), GA_SUCCESS);
    assert_int_equal(ga_pose_init(rig, memory[1], bytes, &pose), GA_SUCCESS);
    uint32_t* cursor = calloc(ga_clip_track_count(clip), sizeof(uint32_t));
    const uint32_t nodes = ga_rig_node_count(rig);
    int paths = 0;
    for (int simd = GA__SIMD_SSE2; simd < GA__SIMD_COUNT; simd++) {
        if (!ga__kernels_get(simd)) continue;
        paths++;
        memset(cursor, 0, ga_clip_track_count(clip) * sizeof(uint32_t));
        for (int i = 0; i <= 300; i++) {
            const float time = ga_clip_duration(clip) * (float)i / 300.0f;
            ga__sample_using(clip, time, NULL, &reference, GA__SIMD_SCALAR);
            ga__sample_using(clip, time, cursor, &pose, simd);
            assert_memory_equal(reference.translations, pose.translations, 3 * nodes * sizeof(float));
            assert_memory_equal(reference.rotations, pose.rotations, 4 * nodes * sizeof(float));
            assert_memory_equal(reference.scales, pose.scales, 3 * nodes * sizeof(float));
        }
    }
    printf("  %d SIMD paths compared with the scalar one\n", paths);
    /* ga_sample_world_batch: 9 instances (one group of 8 on AVX2, one alone) = ga_sample + ga_pose_world */
    enum { INSTANCES = 9 };
    ga_pose poses[INSTANCES];
    void* pose_memory[INSTANCES];
    float times[INSTANCES];
    float* worlds = malloc(INSTANCES * 16 * (size_t)nodes * sizeof(float));
    float* world = malloc(16 * (size_t)nodes * sizeof(float));
    for (int i = 0; i < INSTANCES; i++) {
        pose_memory[i] = aligned_alloc(16, (bytes + 15u) & ~(size_t)15u);
        assert_int_equal(ga_pose_init(rig, pose_memory[i], bytes, &poses[i]), GA_SUCCESS);
        times[i] = 0.37f * (float)i;
    }
    ga_sample_batch batch;
    memset(&batch, 0, sizeof batch);
    batch.clip = clip;
    batch.count = INSTANCES;
    batch.times = times;
    batch.poses = poses;
    batch.worlds = worlds;
    assert_int_equal(ga_sample_world_batch(&batch, 0, INSTANCES), GA_SUCCESS);
    for (int i = 0; i < INSTANCES; i++) {
        ga_sample(clip, times[i], NULL, &pose);
        ga_pose_world(rig, &pose, world);
        assert_memory_equal(world, worlds + (size_t)i * 16 * nodes, 16 * (size_t)nodes * sizeof(float));
        free(pose_memory[i]);
    }
    free(world);
    free(worlds);
    free(cursor);
    free(memory[0]);
    free(memory[1]);
    pab_close(&pab);
}

/* The mixer plays a compact clip: one action at weight 1 gives ga_sample's pose of that clip. */
static void test_mixer_plays_compact_clip(void** state) {
    (void)state;
    if (!ts_corpus_available()) {
        skip();
        return;
    }
    pab_fixture pab;
    pab_open(&pab);
    ga_rig* rig = pab.rig;
    ga_clip* clip = pab.compact;
    ga_mixer* mixer = NULL;
    assert_int_equal(ga_mixer_create(rig, NULL, &mixer), GA_SUCCESS);
    ga_action_desc desc;
    memset(&desc, 0, sizeof desc);
    desc.clip = clip;
    uint32_t action = 0;
    assert_int_equal(ga_mixer_add_action(mixer, &desc, &action), GA_SUCCESS);
    ga_action_play(mixer, action);
    ga_mixer_update(mixer, 0.375); /* a float time: the action's time is exactly 0.375 */
    const ga_pose* mixed = ga_mixer_pose(mixer);
    const size_t bytes = ga_pose_bytes(rig);
    void* memory = aligned_alloc(16, (bytes + 15u) & ~(size_t)15u);
    ga_pose pose;
    assert_int_equal(ga_pose_init(rig, memory, bytes, &pose), GA_SUCCESS);
    ga_sample(clip, 0.375f, NULL, &pose);
    const uint32_t nodes = ga_rig_node_count(rig);
    for (uint32_t f = 0; f < 3 * nodes; f++) {
        assert_true(fabsf(mixed->translations[f] - pose.translations[f]) <=
                    1e-6f * (1.0f + fabsf(pose.translations[f])));
        assert_true(fabsf(mixed->scales[f] - pose.scales[f]) <= 1e-6f * (1.0f + fabsf(pose.scales[f])));
    }
    for (uint32_t slot = 0; slot < nodes; slot++)
        assert_true(rotation_angle(mixed->rotations + 4 * slot, pose.rotations + 4 * slot) <= 1e-5);
    free(memory);
    ga_mixer_free(mixer);
    pab_close(&pab);
}

/* Bytes per key: 6 for every compact key, the float clip's 12 and 16. */
static void test_memory_report(void** state) {
    (void)state;
    if (!ts_corpus_available()) {
        skip();
        return;
    }
    pab_fixture pab;
    pab_open(&pab);
    const ga_clip *exact = pab.exact, *compact = pab.compact;
    ga_clip_memory f, c;
    assert_int_equal(ga_clip_memory_get(exact, &f), GA_SUCCESS);
    assert_int_equal(ga_clip_memory_get(compact, &c), GA_SUCCESS);
    assert_int_equal(f.clip_keys, GA_CLIP_KEYS_FLOAT);
    assert_int_equal(c.clip_keys, GA_CLIP_KEYS_COMPACT);
    for (int bank = GA_BANK_TRANSLATION; bank <= GA_BANK_SCALE; bank++) {
        assert_true(f.keys[bank] > 0);
        assert_int_equal(f.keys[bank], c.keys[bank]);
        assert_int_equal(c.compact_keys[bank], c.keys[bank]); /* pab: all LINEAR */
        assert_int_equal(f.compact_keys[bank], 0);
        assert_int_equal(c.value_bytes[bank], 6 * c.keys[bank]);
        assert_int_equal(f.value_bytes[bank], (bank == GA_BANK_ROTATION ? 16 : 12) * f.keys[bank]);
    }
    assert_int_equal(f.time_bytes, c.time_bytes);
    assert_int_equal(f.range_bytes, 0);
    assert_true(c.range_bytes > 0);
    assert_true(c.total_bytes < f.total_bytes);
    printf("  pab animation 0: float clip %llu bytes, compact %llu bytes\n", (unsigned long long)f.total_bytes,
           (unsigned long long)c.total_bytes);
    pab_close(&pab);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pab_character_within_bound),
        cmocka_unit_test(test_cesium_man_within_bound),
        cmocka_unit_test(test_constant_and_single_key_tracks_are_exact),
        cmocka_unit_test(test_huge_ranges_within_bound),
        cmocka_unit_test(test_rotation_index_boundaries_within_bound),
        cmocka_unit_test(test_zero_rotation_key_is_identity),
        cmocka_unit_test(test_step_and_cubic_tracks),
        cmocka_unit_test(test_non_finite_keys_are_refused),
        cmocka_unit_test(test_invalid_option_is_refused),
        cmocka_unit_test(test_kernel_paths_agree_bit_for_bit),
        cmocka_unit_test(test_mixer_plays_compact_clip),
        cmocka_unit_test(test_memory_report),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
