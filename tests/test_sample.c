/* Sampling per glTF Appendix C against hand-computed values: STEP, LINEAR, slerp, CUBICSPLINE,
 * clamping, decoding, defaults, world and joint matrices, cursor vs. binary search. */
#include "test_support.h"
#include "rt_fixture.h"

#include "runtime/anim_math.h"
#include "runtime/kernels/kernels.h"
#include "runtime/runtime.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double PI = 3.14159265358979323846;

static float random01(void) { return (float)((double)rand() / RAND_MAX); }

/* One node, one channel: `values` (floats) keyed at `times` with `interpolation` on `path`. */
static ga_document* one_channel(const float* times, unsigned keys, const float* values, unsigned value_count,
                                const char* type, const char* path, const char* interpolation) {
    rt_builder* b = calloc(1, sizeof *b);
    int in = rt_floats(b, times, keys, "SCALAR");
    int out = rt_floats(b, values, value_count, type);
    char* rest =
        ts_format("\"nodes\":[{}],\"scenes\":[{\"nodes\":[0]}],\"animations\":[{\"samplers\":[{\"input\":%d,"
                  "\"output\":%d,\"interpolation\":\"%s\"}],\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,"
                  "\"path\":\"%s\"}}]}]",
                  in, out, interpolation, path);
    ga_document* doc = rt_load(b, rest);
    free(rest);
    free(b);
    return doc;
}

static float sample_x(rt_runtime* r, float time) {
    ga_sample(r->clip, time, NULL, &r->pose);
    return rt_translation(r, 0)[0];
}

/* ---- STEP ------------------------------------------------------------------------------------ */

static void test_step_holds_and_switches_exactly_at_keys(void** state) {
    (void)state;
    const float times[] = {0.0f, 1.0f, 2.0f};
    const float values[] = {0, 0, 0, 10, 0, 0, 20, 0, 0};
    rt_runtime r;
    rt_start(&r, one_channel(times, 3, values, 3, "VEC3", "translation", "STEP"));
    assert_true(sample_x(&r, 0.0f) == 0.0f);
    assert_true(sample_x(&r, nextafterf(1.0f, 0.0f)) == 0.0f); /* just before the key: v_k-1 */
    assert_true(sample_x(&r, 1.0f) == 10.0f);                  /* exactly at t_k: v_k (KS/Filament give v_k-1) */
    assert_true(sample_x(&r, 1.5f) == 10.0f);
    assert_true(sample_x(&r, 2.0f) == 20.0f);
    rt_stop(&r);
}

/* A key written as 1/3 is float32 0.333333343; a float32 sample time of 1/3 is that key. */
static void test_step_float32_key_times(void** state) {
    (void)state;
    float times[61], values[61 * 3];
    for (int k = 0; k <= 60; k++) {
        times[k] = (float)(k / 30.0);
        values[3 * k] = (float)k;
        values[3 * k + 1] = values[3 * k + 2] = 0.0f;
    }
    rt_runtime r;
    rt_start(&r, one_channel(times, 61, values, 61, "VEC3", "translation", "STEP"));
    for (int k = 0; k <= 60; k++) {
        assert_true(sample_x(&r, (float)(k / 30.0)) == (float)k);
        if (k > 0) assert_true(sample_x(&r, nextafterf((float)(k / 30.0), 0.0f)) == (float)(k - 1));
    }
    rt_stop(&r);
}

/* ---- LINEAR and clamping ------------------------------------------------------------------------ */

static void test_linear_clamps_and_first_key_after_zero(void** state) {
    (void)state;
    const float times[] = {1.0f, 2.0f};
    const float values[] = {5, 0, 0, 7, 0, 0};
    rt_runtime r;
    rt_start(&r, one_channel(times, 2, values, 2, "VEC3", "translation", "LINEAR"));
    assert_true(ga_clip_duration(r.clip) == 2.0f);
    assert_true(sample_x(&r, 0.0f) == 5.0f); /* first key at 1 s holds from 0 */
    assert_true(sample_x(&r, 0.5f) == 5.0f);
    assert_true(sample_x(&r, -3.0f) == 5.0f);
    assert_true(sample_x(&r, NAN) == 5.0f);
    assert_true(sample_x(&r, 1.25f) == 5.5f);
    assert_true(sample_x(&r, 1.5f) == 6.0f);
    assert_true(sample_x(&r, 2.0f) == 7.0f);
    assert_true(sample_x(&r, 99.0f) == 7.0f);
    assert_true(sample_x(&r, INFINITY) == 7.0f);
    rt_stop(&r);
}

static void test_single_key_is_constant(void** state) {
    (void)state;
    const float times[] = {0.5f};
    const float values[] = {4, 0, 0};
    rt_runtime r;
    rt_start(&r, one_channel(times, 1, values, 1, "VEC3", "translation", "LINEAR"));
    assert_true(ga_clip_duration(r.clip) == 0.5f);
    assert_true(sample_x(&r, 0.0f) == 4.0f);
    assert_true(sample_x(&r, 0.5f) == 4.0f);
    assert_true(sample_x(&r, 10.0f) == 4.0f);
    rt_stop(&r);
}

/* ---- slerp ------------------------------------------------------------------------------------- */

static void test_slerp_takes_the_short_path(void** state) {
    (void)state;
    const float h = 0.70710678f;
    const float times[] = {0.0f, 1.0f};
    const float values[] = {0, 0, 0, 1, 0, 0, -h, -h}; /* dot < 0: the second key is -(90 deg about z) */
    rt_runtime r;
    rt_start(&r, one_channel(times, 2, values, 2, "VEC4", "rotation", "LINEAR"));
    ga_sample(r.clip, 0.5f, NULL, &r.pose);
    const float* q = rt_rotation(&r, 0);
    const double s = sin(PI / 8), c = cos(PI / 8); /* 45 deg about z, the short way */
    double sign = q[3] < 0 ? -1.0 : 1.0;
    RT_ASSERT_NEAR(q[0] * sign, 0.0, 1e-7);
    RT_ASSERT_NEAR(q[1] * sign, 0.0, 1e-7);
    RT_ASSERT_NEAR(q[2] * sign, s, 1e-6);
    RT_ASSERT_NEAR(q[3] * sign, c, 1e-6);
    rt_stop(&r);
}

/* Reference: the spec formula in double precision. */
static void slerp_reference(const double* a, const double* b, double u, double* out) {
    double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    double s = d < 0 ? -1.0 : 1.0, angle = acos(fmin(fabs(d), 1.0));
    double w0 = 1.0 - u, w1 = u;
    if (angle > 1e-9) {
        w0 = sin(angle * (1.0 - u)) / sin(angle);
        w1 = sin(angle * u) / sin(angle);
    }
    double length = 0.0;
    for (int i = 0; i < 4; i++) {
        out[i] = w0 * a[i] + s * w1 * b[i];
        length += out[i] * out[i];
    }
    for (int i = 0; i < 4; i++) out[i] /= sqrt(length);
}

static void random_unit_quaternion(double* q) {
    double length = 0.0;
    for (int i = 0; i < 4; i++) {
        q[i] = (double)random01() * 2.0 - 1.0;
        length += q[i] * q[i];
    }
    for (int i = 0; i < 4; i++) q[i] /= sqrt(length);
}

/* The acos/sin-free series must stay within 1e-6 of the exact formula for every angle. */
static void test_fast_slerp_matches_exact_slerp(void** state) {
    (void)state;
    srand(7);
    double worst = 0.0;
    for (int n = 0; n < 200000; n++) {
        double a[4], b[4], expected[4];
        random_unit_quaternion(a);
        random_unit_quaternion(b);
        if (n % 2) { /* half of the pairs close together, as consecutive keys are */
            double spread = (double)random01() * 0.8;
            for (int i = 0; i < 4; i++) b[i] = a[i] + spread * (b[i] - a[i]);
            double length = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3]);
            for (int i = 0; i < 4; i++) b[i] /= length;
        }
        double u = (double)random01();
        float fa[4], fb[4], out[4];
        for (int i = 0; i < 4; i++) {
            fa[i] = (float)a[i];
            fb[i] = (float)b[i];
            a[i] = fa[i];
            b[i] = fb[i];
        }
        slerp_reference(a, b, (float)u, expected);
        ga__quat_slerp(fa, fb, (float)u, out);
        for (int i = 0; i < 4; i++) worst = fmax(worst, fabs(out[i] - expected[i]));
    }
    printf("fast slerp: worst error %.3g\n", worst);
    assert_true(worst < 1e-6);
}

/* Many rotation tracks on one input, evaluated as one batch (4 at a time, then a 1-3 rotation tail):
 * every result within 1e-6 of the exact slerp, including wide intervals (the libm lanes), sign flips
 * and non-unit keys; exact keys give the normalized key. Nodes 0..N-1 form a chain; the translation
 * and scale tracks of every other node are LINEAR runs. */
enum { BATCH_NODES = 37, BATCH_KEYS = 9 }; /* 37 rotations: full and partial vectors of 4, 8 and 16 */

static ga_document* batch_document(float (*keys)[BATCH_KEYS][4], float* times) {
    rt_builder* b = calloc(1, sizeof *b);
    srand(3);
    for (int k = 0; k < BATCH_KEYS; k++) times[k] = 0.25f * (float)k + (k % 3 == 1 ? 0.05f : 0.0f);
    for (int n = 0; n < BATCH_NODES; n++) {
        double q[4];
        random_unit_quaternion(q);
        for (int k = 0; k < BATCH_KEYS; k++) {
            double next[4];
            random_unit_quaternion(next);
            double spread = (n + k) % 3 == 0 ? 1.0 : 0.15; /* some intervals wide, most narrow */
            for (int i = 0; i < 4; i++) q[i] += spread * (next[i] - q[i]);
            double length = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
            for (int i = 0; i < 4; i++) q[i] /= length;
            double sign = (n * 7 + k) % 5 == 0 ? -1.0 : 1.0, scale = n == 3 ? 1.01 : 1.0; /* flips, non-unit */
            for (int i = 0; i < 4; i++) keys[n][k][i] = (float)(q[i] * sign * scale);
        }
    }
    float moves[BATCH_KEYS * 3];
    for (int k = 0; k < BATCH_KEYS * 3; k++) moves[k] = (float)k * 0.5f - 3.0f;
    int in = rt_floats(b, times, BATCH_KEYS, "SCALAR");
    int move = rt_floats(b, moves, BATCH_KEYS, "VEC3");
    char samplers[8192] = "", channels[8192] = "", nodes[4096] = "";
    int sampler = 0;
    for (int n = 0; n < BATCH_NODES; n++) {
        int out = rt_floats(b, &keys[n][0][0], BATCH_KEYS, "VEC4");
        char item[256];
        snprintf(item, sizeof item, "{\"input\":%d,\"output\":%d}", in, out);
        rt_append(samplers, sizeof samplers, item);
        snprintf(item, sizeof item, "{\"sampler\":%d,\"target\":{\"node\":%d,\"path\":\"rotation\"}}", sampler++, n);
        rt_append(channels, sizeof channels, item);
        if (n % 2 == 0) {
            snprintf(item, sizeof item,
                     "{\"sampler\":%d,\"target\":{\"node\":%d,\"path\":\"translation\"}},"
                     "{\"sampler\":%d,\"target\":{\"node\":%d,\"path\":\"scale\"}}",
                     BATCH_NODES, n, BATCH_NODES, n);
            rt_append(channels, sizeof channels, item);
        }
        if (n + 1 < BATCH_NODES) snprintf(item, sizeof item, "{\"children\":[%d],\"translation\":[0,1,0]}", n + 1);
        else snprintf(item, sizeof item, "{\"translation\":[0,1,0],\"scale\":[1,2,3]}");
        rt_append(nodes, sizeof nodes, item);
    }
    char item[128];
    snprintf(item, sizeof item, "{\"input\":%d,\"output\":%d}", in, move);
    rt_append(samplers, sizeof samplers, item);
    char* rest = ts_format("\"nodes\":[%s],\"scenes\":[{\"nodes\":[0]}],\"animations\":[{\"samplers\":[%s],"
                           "\"channels\":[%s]}]",
                           nodes, samplers, channels);
    ga_document* doc = rt_load(b, rest);
    free(rest);
    free(b);
    return doc;
}

static void test_rotation_batch_matches_exact_slerp(void** state) {
    (void)state;
    static float keys[BATCH_NODES][BATCH_KEYS][4];
    float times[BATCH_KEYS];
    rt_runtime r;
    rt_start(&r, batch_document(keys, times));
    assert_int_equal(ga_clip_track_count(r.clip), BATCH_NODES + 2 * ((BATCH_NODES + 1) / 2));
    double worst = 0.0;
    for (int i = 0; i < 4000; i++) {
        float time = i < 2000 ? times[BATCH_KEYS - 1] * (float)i / 2000.0f : times[i % BATCH_KEYS];
        if (i == 3999) time = 100.0f;
        ga_sample(r.clip, time, NULL, &r.pose);
        int k = 0;
        while (k + 1 < BATCH_KEYS && times[k + 1] <= time) k++;
        for (int n = 0; n < BATCH_NODES; n++) {
            double a[4], bq[4], expected[4];
            for (int c = 0; c < 4; c++) {
                a[c] = keys[n][k][c];
                bq[c] = keys[n][k + 1 < BATCH_KEYS ? k + 1 : k][c];
            }
            double u = k + 1 < BATCH_KEYS ? ((double)time - times[k]) / ((double)times[k + 1] - times[k]) : 0.0;
            if (time == times[k] || k + 1 == BATCH_KEYS) { /* exact: the key, normalized */
                double length = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + a[3] * a[3]);
                for (int c = 0; c < 4; c++) expected[c] = a[c] / length;
            } else {
                slerp_reference(a, bq, u, expected);
            }
            const float* q = rt_rotation(&r, (unsigned)n);
            for (int c = 0; c < 4; c++) { /* node 3 has non-unit keys: the spec formula differs from the reference */
                if (n == 3) RT_ASSERT_NEAR(q[c], expected[c], 1e-3);
                else worst = fmax(worst, fabs(q[c] - expected[c]));
            }
            RT_ASSERT_NEAR(ga__quat_dot(q, q), 1.0, 1e-6);
            if (n % 2 == 0) {
                double v0 = times[0] <= time ? -3.0 + 1.5 * k : -3.0; /* x of the moves track */
                double x = k + 1 < BATCH_KEYS ? v0 + u * 1.5 : v0;
                RT_ASSERT_NEAR(rt_translation(&r, (unsigned)n)[0], x, 1e-5);
                RT_ASSERT_NEAR(rt_scale(&r, (unsigned)n)[0], x, 1e-5);
            } else {
                assert_true(rt_translation(&r, (unsigned)n)[1] == 1.0f); /* rest */
                assert_true(rt_scale(&r, (unsigned)n)[0] == 1.0f);
            }
        }
    }
    printf("rotation batch: worst error %.3g\n", worst);
    assert_true(worst < 1e-6);
    rt_stop(&r);
}

/* ga_sample's instruction-set paths (SSE2 and, where the CPU has them, AVX2 and AVX-512) write identical bits,
 * between keys, exactly on keys, outside the key range and on the wide (libm) intervals. */
static void test_sample_paths_agree_bit_for_bit(void** state) {
    (void)state;
    static float keys[BATCH_NODES][BATCH_KEYS][4];
    float times[BATCH_KEYS];
    rt_runtime r;
    rt_start(&r, batch_document(keys, times));
    const size_t bytes = ga_pose_bytes(r.rig);
    unsigned char* reference = malloc(bytes);
    const int best = (int)ga__simd_best();
    int compared = 0;
    for (int i = 0; i < 600; i++) {
        const float time = i < 500 ? -0.1f + times[BATCH_KEYS - 1] * (float)i / 450.0f : times[i % BATCH_KEYS];
        memset(r.memory, 0xff, bytes);
        ga__sample_using(r.clip, time, NULL, &r.pose, GA__SIMD_SCALAR);
        memcpy(reference, r.memory, bytes);
        for (int simd = GA__SIMD_SSE2; simd < GA__SIMD_COUNT; simd++) {
            if (!ga__kernels_get(simd)) continue; /* not in this build or on this CPU */
            memset(r.memory, 0xff, bytes);
            ga__sample_using(r.clip, time, NULL, &r.pose, simd);
            if (memcmp(reference, r.memory, bytes) != 0) fail_msg("time %.9g: path %d differs", (double)time, simd);
            compared++;
        }
    }
    printf("sample paths: %d comparisons (best path %d)\n", compared, best);
    free(reference);
    rt_stop(&r);
}

/* ga_sample_world_batch gives, per instance, the bits of ga_sample (with the instance's cursor) and
 * ga_pose_world, on every kernel path (rigs forced to each path, compared against the scalar rig),
 * whether the batch runs in one call or in disjoint ranges, with a world stride, with worlds NULL. */
enum { BATCH_INSTANCES = 19 }; /* two groups of 8 (the instance-major world pass) and a tail */

static void check_batch_matches_per_instance(ga_document* doc) {
    float* reference = NULL; /* scalar rig, per-instance calls: BATCH_INSTANCES x (pose floats + matrices) */
    size_t pose_floats = 0, matrices = 0;
    int paths = 0;
    for (unsigned path = GA_KERNEL_PATH_SCALAR; path <= GA_KERNEL_PATH_AVX512; path++) {
        ga_runtime_options options;
        memset(&options, 0, sizeof options);
        options.kernel_path = path;
        ga_rig* rig = NULL;
        if (ga_rig_create(doc, &options, &rig) != GA_SUCCESS) continue; /* not in this build or on this CPU */
        ga_clip* clip = NULL;
        assert_int_equal(ga_clip_create(doc, rig, 0, NULL, &clip), GA_SUCCESS);
        const uint32_t nodes = ga_rig_node_count(rig), tracks = ga_clip_track_count(clip);
        matrices = 16 * (size_t)nodes;
        const size_t stride = matrices + 5, pose_bytes = ga_pose_bytes(rig);
        pose_floats = pose_bytes / sizeof(float);
        ga_pose poses[BATCH_INSTANCES], single;
        unsigned char* memory = calloc(BATCH_INSTANCES + 1, pose_bytes); /* zeroed: the padding compares equal */
        uint32_t* cursors = calloc((size_t)tracks * BATCH_INSTANCES, sizeof(uint32_t));
        uint32_t* single_cursors = calloc((size_t)tracks * BATCH_INSTANCES, sizeof(uint32_t));
        float* worlds = malloc(sizeof(float) * stride * BATCH_INSTANCES);
        float* single_world = malloc(sizeof(float) * matrices);
        if (!reference) reference = malloc(sizeof(float) * (pose_floats + matrices) * BATCH_INSTANCES * 40);
        for (int i = 0; i < BATCH_INSTANCES; i++)
            assert_int_equal(ga_pose_init(rig, memory + pose_bytes * (size_t)i, pose_bytes, &poses[i]), GA_SUCCESS);
        assert_int_equal(ga_pose_init(rig, memory + pose_bytes * BATCH_INSTANCES, pose_bytes, &single), GA_SUCCESS);
        ga_sample_batch batch;
        memset(&batch, 0, sizeof batch);
        batch.clip = clip;
        batch.count = BATCH_INSTANCES;
        batch.cursors = cursors;
        batch.poses = poses;
        batch.worlds = worlds;
        batch.world_stride = stride;
        float instance_times[BATCH_INSTANCES];
        batch.times = instance_times;
        for (int frame = 0; frame < 40; frame++) {
            for (int i = 0; i < BATCH_INSTANCES; i++) /* sequential, phase-shifted, some outside the range */
                instance_times[i] = -0.2f + 0.037f * (float)frame + 0.31f * (float)i;
            if (frame == 5) instance_times[2] = NAN;
            if (frame % 2) {
                assert_int_equal(ga_sample_world_batch(&batch, 0, 3), GA_SUCCESS);    /* 3 + 16 */
                assert_int_equal(ga_sample_world_batch(&batch, 3, 1000), GA_SUCCESS); /* end clamped */
            } else {
                assert_int_equal(ga_sample_world_batch(&batch, 0, BATCH_INSTANCES), GA_SUCCESS);
            }
            for (int i = 0; i < BATCH_INSTANCES; i++) {
                ga_sample(clip, instance_times[i], single_cursors + (size_t)tracks * (size_t)i, &single);
                ga_pose_world(rig, &single, single_world);
                const unsigned char* single_pose = memory + pose_bytes * BATCH_INSTANCES;
                if (memcmp(single_pose, memory + pose_bytes * (size_t)i, pose_bytes) != 0)
                    fail_msg("path %u frame %d instance %d: batch pose differs", path, frame, i);
                if (memcmp(single_world, worlds + stride * (size_t)i, sizeof(float) * matrices) != 0)
                    fail_msg("path %u frame %d instance %d: batch world differs", path, frame, i);
                float* expected = reference + (pose_floats + matrices) * (size_t)(frame * BATCH_INSTANCES + i);
                if (path == GA_KERNEL_PATH_SCALAR) {
                    memcpy(expected, single_pose, pose_bytes);
                    memcpy(expected + pose_floats, single_world, sizeof(float) * matrices);
                } else if (memcmp(expected, single_pose, pose_bytes) != 0 ||
                           memcmp(expected + pose_floats, single_world, sizeof(float) * matrices) != 0) {
                    fail_msg("path %u frame %d instance %d differs from the scalar path", path, frame, i);
                }
            }
        }
        /* worlds NULL: sample only (the matrices stay as they are) */
        memset(worlds, 0x55, sizeof(float) * stride * BATCH_INSTANCES);
        batch.worlds = NULL;
        assert_int_equal(ga_sample_world_batch(&batch, 0, BATCH_INSTANCES), GA_SUCCESS);
        for (size_t f = 0; f < stride * BATCH_INSTANCES; f++) {
            uint32_t bits;
            memcpy(&bits, &worlds[f], sizeof bits);
            assert_int_equal(bits, 0x55555555u);
        }
        /* bad arguments: nothing written */
        batch.worlds = worlds;
        batch.world_stride = matrices - 1;
        assert_int_equal(ga_sample_world_batch(&batch, 0, BATCH_INSTANCES), GA_ERROR_INVALID_ARGUMENT);
        assert_int_equal(((uint32_t*)(void*)worlds)[0], 0x55555555u);
        batch.world_stride = 0; /* default: packed */
        batch.times = NULL;
        assert_int_equal(ga_sample_world_batch(&batch, 0, BATCH_INSTANCES), GA_ERROR_INVALID_ARGUMENT);
        assert_int_equal(ga_sample_world_batch(NULL, 0, 1), GA_ERROR_INVALID_ARGUMENT);
        batch.times = instance_times;
        assert_int_equal(ga_sample_world_batch(&batch, 5, 2), GA_SUCCESS); /* empty range */
        assert_int_equal(((uint32_t*)(void*)worlds)[0], 0x55555555u);
        assert_int_equal(ga_sample_world_batch(&batch, 0, BATCH_INSTANCES), GA_SUCCESS);
        ga_pose_world(rig, &poses[BATCH_INSTANCES - 1], single_world);
        assert_memory_equal(single_world, worlds + matrices * (BATCH_INSTANCES - 1), sizeof(float) * matrices);
        free(memory);
        free(cursors);
        free(single_cursors);
        free(worlds);
        free(single_world);
        ga_clip_free(clip);
        ga_rig_free(rig);
        paths++;
    }
    printf("batch: %d kernel paths\n", paths);
    assert_true(paths >= 1);
    free(reference);
    ga_document_free(doc);
}

static void test_sample_world_batch_matches_per_instance(void** state) {
    (void)state;
    static float keys[BATCH_NODES][BATCH_KEYS][4];
    float times[BATCH_KEYS];
    check_batch_matches_per_instance(batch_document(keys, times)); /* a chain: each parent is the slot before */
}

/* The same on a real branching hierarchy (parents read back from the instances' matrices). */
static void test_sample_world_batch_matches_per_instance_branching(void** state) {
    (void)state;
    if (!ts_corpus_available()) {
        skip();
        return;
    }
    char* path = ts_format("%s/real/pab/pab_run.glb", ts_corpus_dir());
    ga_document* doc = NULL;
    assert_int_equal(ga_load_file(NULL, path, &doc), GA_SUCCESS);
    free(path);
    check_batch_matches_per_instance(doc);
}

/* The world pass (4 slots at a time, then the tail) against the double-precision product of each
 * parent's world matrix and the local matrix; also after garbage in the pose memory: ga_sample
 * rewrites every value. */
static void test_world_batch_matches_reference(void** state) {
    (void)state;
    static float keys[BATCH_NODES][BATCH_KEYS][4];
    float times[BATCH_KEYS];
    rt_runtime r;
    rt_start(&r, batch_document(keys, times));
    const uint32_t n = ga_rig_node_count(r.rig);
    const int32_t* parents = ga_rig_parents(r.rig);
    float world[16 * BATCH_NODES];
    double expected[16];
    for (int i = 0; i < 50; i++) {
        memset(r.memory, 0xff, ga_pose_bytes(r.rig)); /* NaN everywhere */
        ga_sample(r.clip, 0.043f * (float)i, NULL, &r.pose);
        if (i == 7) r.pose.rotations[4] *= 3.0f; /* a non-unit quaternion: normalized by the world pass */
        ga_pose_world(r.rig, &r.pose, world);
        for (uint32_t slot = 0; slot < n; slot++) {
            float local[16];
            ga_pose_local_matrix(&r.pose, slot, local);
            double *out = expected, magnitude[16];
            for (int c = 0; c < 4; c++)
                for (int row = 0; row < 4; row++) {
                    double v = local[4 * c + row], m = fabs(v);
                    if (parents[slot] >= 0) {
                        const float* p = world + 16 * parents[slot];
                        v = m = 0.0;
                        for (int e = 0; e < 4; e++) {
                            v += (double)p[4 * e + row] * local[4 * c + e];
                            m += fabs((double)p[4 * e + row] * local[4 * c + e]);
                        }
                    }
                    out[4 * c + row] = v;
                    magnitude[4 * c + row] = m;
                }
            for (uint32_t e = 0; e < 16; e++) {
                double tolerance = 1e-6 * (1.0 + magnitude[e]);
                if (!(fabs(world[16 * slot + e] - out[e]) <= tolerance))
                    fail_msg("slot %u entry %u: %.9g, expected %.9g", slot, e, (double)world[16 * slot + e], out[e]);
            }
            assert_true(world[16 * slot + 3] == 0.0f && world[16 * slot + 7] == 0.0f && world[16 * slot + 11] == 0.0f &&
                        world[16 * slot + 15] == 1.0f);
        }
    }
    rt_stop(&r);
}

/* ---- CUBICSPLINE -------------------------------------------------------------------------------- */

/* Keys at 0 and 2 (t_d = 2): v0 = 1, b0 = 1, a1 = -1, v1 = 3 on x. */
static ga_document* cubic_document(void) {
    const float times[] = {0.0f, 2.0f};
    const float values[] = {9,  0, 0, 1, 0, 0, 1, 0, 0,  /* a0 (unused), v0, b0 */
                            -1, 0, 0, 3, 0, 0, 9, 0, 0}; /* a1, v1, b1 (unused) */
    return one_channel(times, 2, values, 6, "VEC3", "translation", "CUBICSPLINE");
}

static double hermite(double u, double td, double v0, double b0, double v1, double a1) {
    return (2 * u * u * u - 3 * u * u + 1) * v0 + td * (u * u * u - 2 * u * u + u) * b0 +
           (-2 * u * u * u + 3 * u * u) * v1 + td * (u * u * u - u * u) * a1;
}

static void test_cubic_tangents_are_scaled_by_segment_duration(void** state) {
    (void)state;
    rt_runtime r;
    rt_start(&r, cubic_document());
    const double u = 0.5, td = 2.0;
    const double ours = hermite(u, td, 1, 1, 3, -1);      /* spec: tangents * t_d -> 2.5 */
    const double filament = hermite(u, u, 1, 1, 3, -1);   /* tangents * t -> 2.125 */
    const double unscaled = hermite(u, 1.0, 1, 1, 3, -1); /* raylib vec3 -> 2.25 */
    assert_true(fabs(ours - 2.5) < 1e-12);
    assert_true(fabs(ours - filament) > 0.1 && fabs(ours - unscaled) > 0.1);
    RT_ASSERT_NEAR(sample_x(&r, 1.0f), 2.5, 1e-6);
    RT_ASSERT_NEAR(sample_x(&r, 0.5f), hermite(0.25, td, 1, 1, 3, -1), 1e-6); /* 1.6875 */
    assert_true(sample_x(&r, 0.0f) == 1.0f); /* at a key: the value element, not a tangent */
    assert_true(sample_x(&r, 2.0f) == 3.0f);
    assert_true(sample_x(&r, 5.0f) == 3.0f);
    rt_stop(&r);
}

static void test_cubic_rotation_is_normalized(void** state) {
    (void)state;
    const float h = 0.70710678f;
    const float times[] = {0.0f, 1.0f};
    const float values[] = {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0,  /* a0, v0 = identity, b0 = 0 */
                            0, 0, 0, 0, 0, 0, h, h, 0, 0, 0, 0}; /* a1 = 0, v1 = 90 deg about z, b1 */
    rt_runtime r;
    rt_start(&r, one_channel(times, 2, values, 6, "VEC4", "rotation", "CUBICSPLINE"));
    ga_sample(r.clip, 0.5f, NULL, &r.pose);
    const float* q = rt_rotation(&r, 0);
    RT_ASSERT_NEAR(ga__quat_dot(q, q), 1.0, 1e-6);
    RT_ASSERT_NEAR(q[2], sin(PI / 8), 1e-6); /* zero tangents, symmetric: the half-way rotation */
    rt_stop(&r);
}

/* Morph weights: per key a1..an, v1..vn, b1..bn (not interleaved per target). */
static void test_cubic_weights_layout(void** state) {
    (void)state;
    rt_builder* b = calloc(1, sizeof *b);
    const float positions[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const float times[] = {0.0f, 2.0f};
    const float weights[] = {9, 9,  0, 1, 1, 0,  /* key 0: a = (9, 9) unused, v = (0, 1), b = (1, 0) */
                             0, -1, 1, 0, 9, 9}; /* key 1: a = (0, -1), v = (1, 0), b unused */
    int p = rt_floats(b, positions, 3, "VEC3");
    int t0 = rt_floats(b, positions, 3, "VEC3");
    int t1 = rt_floats(b, positions, 3, "VEC3");
    int in = rt_floats(b, times, 2, "SCALAR");
    int out = rt_floats(b, weights, 12, "SCALAR");
    char* rest =
        ts_format("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":%d},\"targets\":[{\"POSITION\":%d},"
                  "{\"POSITION\":%d}]}]}],\"nodes\":[{\"mesh\":0}],\"scenes\":[{\"nodes\":[0]}],"
                  "\"animations\":[{\"samplers\":[{\"input\":%d,\"output\":%d,\"interpolation\":\"CUBICSPLINE\"}],"
                  "\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"weights\"}}]}]",
                  p, t0, t1, in, out);
    rt_runtime r;
    rt_start(&r, rt_load(b, rest));
    ga_sample(r.clip, 1.0f, NULL, &r.pose);
    RT_ASSERT_NEAR(rt_weights(&r, 0)[0], hermite(0.5, 2, 0, 1, 1, 0), 1e-6);  /* 0.75 */
    RT_ASSERT_NEAR(rt_weights(&r, 0)[1], hermite(0.5, 2, 1, 0, 0, -1), 1e-6); /* 0.75 */
    ga_sample(r.clip, 0.5f, NULL, &r.pose);
    RT_ASSERT_NEAR(rt_weights(&r, 0)[0], 0.4375, 1e-6);
    RT_ASSERT_NEAR(rt_weights(&r, 0)[1], 0.9375, 1e-6);
    ga_sample(r.clip, 2.0f, NULL, &r.pose);
    assert_true(rt_weights(&r, 0)[0] == 1.0f && rt_weights(&r, 0)[1] == 0.0f);
    rt_stop(&r);
    free(rest);
    free(b);
}

/* ---- decoding ---------------------------------------------------------------------------------- */

/* A node whose mesh has two morph targets, weights keyed by a normalized integer accessor. */
static ga_document* quantized_weights(const void* data, size_t bytes, int component_type) {
    rt_builder* b = calloc(1, sizeof *b);
    const float positions[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const float times[] = {0.0f, 1.0f};
    int p = rt_floats(b, positions, 3, "VEC3");
    int in = rt_floats(b, times, 2, "SCALAR");
    int out = rt_accessor(b, data, bytes, component_type, 4, "SCALAR", "\"normalized\":true");
    char* rest =
        ts_format("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":%d},\"targets\":[{\"POSITION\":%d},"
                  "{\"POSITION\":%d}]}]}],\"nodes\":[{\"mesh\":0}],\"scenes\":[{\"nodes\":[0]}],"
                  "\"animations\":[{\"samplers\":[{\"input\":%d,\"output\":%d}],"
                  "\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"weights\"}}]}]",
                  p, p, p, in, out);
    ga_document* doc = rt_load(b, rest);
    free(rest);
    free(b);
    return doc;
}

static void check_decoded_weights(ga_document* doc) {
    rt_runtime r;
    rt_start(&r, doc);
    ga_sample(r.clip, 0.0f, NULL, &r.pose);
    assert_true(rt_weights(&r, 0)[0] == -1.0f); /* max(c / max, -1): exactly -1, not -1.0079 */
    assert_true(rt_weights(&r, 0)[1] == 1.0f);
    ga_sample(r.clip, 1.0f, NULL, &r.pose);
    assert_true(rt_weights(&r, 0)[0] == 0.0f);
    assert_true(rt_weights(&r, 0)[1] == -1.0f);
    ga_sample(r.clip, 0.5f, NULL, &r.pose);
    RT_ASSERT_NEAR(rt_weights(&r, 0)[0], -0.5, 1e-7);
    rt_stop(&r);
}

static void test_signed_normalized_minimum_decodes_to_minus_one(void** state) {
    (void)state;
    const int8_t bytes[] = {-128, 127, 0, -127};
    check_decoded_weights(quantized_weights(bytes, sizeof bytes, 5120));
    const int16_t shorts[] = {-32768, 32767, 0, -32767};
    check_decoded_weights(quantized_weights(shorts, sizeof shorts, 5122));
}

/* An output without a buffer view is zeros; sparse values replace key 1. */
static void test_sparse_outputs(void** state) {
    (void)state;
    rt_builder* b = calloc(1, sizeof *b);
    const float times[] = {0.0f, 1.0f, 2.0f};
    const uint32_t index = 1;
    const float value[] = {6, 0, 0};
    int in = rt_floats(b, times, 3, "SCALAR");
    int indices = rt_view(b, &index, sizeof index);
    int values = rt_view(b, value, sizeof value);
    char* accessor =
        ts_format("{\"componentType\":5126,\"count\":3,\"type\":\"VEC3\",\"sparse\":{\"count\":1,"
                  "\"indices\":{\"bufferView\":%d,\"componentType\":5125},\"values\":{\"bufferView\":%d}}}",
                  indices, values);
    int out = rt_raw_accessor(b, accessor);
    char* rest =
        ts_format("\"nodes\":[{}],\"scenes\":[{\"nodes\":[0]}],\"animations\":[{\"samplers\":[{\"input\":%d,"
                  "\"output\":%d}],\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"translation\"}}]}]",
                  in, out);
    rt_runtime r;
    rt_start(&r, rt_load(b, rest));
    assert_true(sample_x(&r, 0.0f) == 0.0f);
    assert_true(sample_x(&r, 0.5f) == 3.0f);
    assert_true(sample_x(&r, 1.0f) == 6.0f);
    assert_true(sample_x(&r, 2.0f) == 0.0f);
    rt_stop(&r);
    free(rest);
    free(accessor);
    free(b);
}

/* ---- rest pose and defaults ---------------------------------------------------------------------- */

static void test_rest_pose_and_weight_defaults(void** state) {
    (void)state;
    rt_builder* b = calloc(1, sizeof *b);
    const float positions[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    int p = rt_floats(b, positions, 3, "VEC3");
    char* rest =
        ts_format("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":%d},\"targets\":[{\"POSITION\":%d},{"
                  "\"POSITION\":%d}]}],"
                  "\"weights\":[0.25,0.5]},{\"primitives\":[{\"attributes\":{\"POSITION\":%d},\"targets\":[{"
                  "\"POSITION\":%d}]}]}],"
                  "\"nodes\":[{\"mesh\":0,\"translation\":[1,2,3],\"scale\":[4,5,6]},{\"mesh\":0,\"weights\":[0.75,1]},"
                  "{\"mesh\":1,\"rotation\":[0,0,0,0.5]},{}],\"scenes\":[{\"nodes\":[0,1,2,3]}]",
                  p, p, p, p, p);
    rt_runtime r;
    rt_start(&r, rt_load(b, rest));
    assert_int_equal(ga_rig_total_weights(r.rig), 5);
    assert_true(rt_weights(&r, 0)[0] == 0.25f && rt_weights(&r, 0)[1] == 0.5f); /* mesh.weights */
    assert_true(rt_weights(&r, 1)[0] == 0.75f && rt_weights(&r, 1)[1] == 1.0f); /* node.weights win */
    assert_true(rt_weights(&r, 2)[0] == 0.0f);                                  /* neither: 0 */
    assert_int_equal(ga_rig_weights_count(r.rig, (uint32_t)ga_rig_node_slot(r.rig, 3)), 0);
    assert_true(rt_translation(&r, 0)[0] == 1.0f && rt_translation(&r, 0)[2] == 3.0f);
    assert_true(rt_scale(&r, 0)[1] == 5.0f);
    assert_true(rt_rotation(&r, 2)[3] == 1.0f); /* stored (0,0,0,0.5) renormalized */
    assert_true(rt_rotation(&r, 3)[3] == 1.0f && rt_scale(&r, 3)[0] == 1.0f);
    rt_stop(&r);
    free(rest);
    free(b);
}

static void assert_matrix_near(const float* actual, const float* expected, double tolerance) {
    for (int i = 0; i < 16; i++) RT_ASSERT_NEAR(actual[i], expected[i], tolerance);
}

static void test_matrix_node_rest_pose(void** state) {
    (void)state;
    rt_builder* b = calloc(1, sizeof *b);
    /* T(1,2,3) * Rz(90) * S(2) */
    ga_document* doc =
        rt_load(b, "\"nodes\":[{\"matrix\":[0,2,0,0,-2,0,0,0,0,0,2,0,1,2,3,1]}],\"scenes\":[{\"nodes\":[0]}]");
    rt_runtime r;
    rt_start(&r, doc);
    const float* t = rt_translation(&r, 0);
    const float* q = rt_rotation(&r, 0);
    const float* s = rt_scale(&r, 0);
    assert_true(t[0] == 1.0f && t[1] == 2.0f && t[2] == 3.0f);
    RT_ASSERT_NEAR(fabs(q[2]), 0.70710678, 1e-6);
    RT_ASSERT_NEAR(fabs(q[3]), 0.70710678, 1e-6);
    RT_ASSERT_NEAR(s[0], 2.0, 1e-6);
    float world[16];
    ga_pose_world(r.rig, &r.pose, world);
    assert_matrix_near(world, doc->nodes[0].matrix, 1e-6);
    rt_stop(&r);
    free(b);
}

/* Node 1 (root) -> node 2 -> node 0: not parent-first in glTF order. */
static void test_world_through_three_levels(void** state) {
    (void)state;
    rt_builder* b = calloc(1, sizeof *b);
    const float h = 0.70710678f;
    char* rest =
        ts_format("\"nodes\":[{\"translation\":[1,0,0]},{\"children\":[2],\"translation\":[1,0,0],"
                  "\"rotation\":[0,0,%.9g,%.9g]},{\"children\":[0],\"translation\":[1,0,0],\"scale\":[2,2,2]}],"
                  "\"scenes\":[{\"nodes\":[1]}]",
                  (double)h, (double)h);
    rt_runtime r;
    rt_start(&r, rt_load(b, rest));
    const int32_t* parents = ga_rig_parents(r.rig);
    for (uint32_t slot = 0; slot < 3; slot++) assert_true(parents[slot] < (int32_t)slot);
    float world[48];
    ga_pose_world(r.rig, &r.pose, world);
    const float expected[16] = {0, 2, 0, 0, -2, 0, 0, 0, 0, 0, 2, 0, 1, 3, 0, 1};
    assert_matrix_near(world + 16 * ga_rig_node_slot(r.rig, 0), expected, 1e-6);
    const float mid[16] = {0, 2, 0, 0, -2, 0, 0, 0, 0, 0, 2, 0, 1, 1, 0, 1};
    assert_matrix_near(world + 16 * ga_rig_node_slot(r.rig, 2), mid, 1e-6);
    rt_stop(&r);
    free(rest);
    free(b);
}

static void test_non_unit_quaternion_does_not_scale(void** state) {
    (void)state;
    float m[16];
    const float t[3] = {0, 0, 0}, s[3] = {1, 1, 1};
    const float doubled[4] = {0, 0, 2, 2}; /* 90 deg about z, length 2*sqrt(2) */
    ga__trs_to_matrix(t, doubled, s, m);
    const float expected[16] = {0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    assert_matrix_near(m, expected, 1e-6);
    const float zero[4] = {0, 0, 0, 0};
    ga__trs_to_matrix(t, zero, s, m);
    const float identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    assert_matrix_near(m, identity, 0.0);
}

/* Mesh node 0 at T(0,5,0); joints 1 -> 2 at T(1,0,0), T(0,1,0); IBMs = inverse bind worlds. */
static void test_joint_matrices(void** state) {
    (void)state;
    rt_builder* b = calloc(1, sizeof *b);
    const float ibm[32] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -1, 0,  0, 1,
                           1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -1, -1, 0, 1};
    const float times[] = {0.0f, 1.0f};
    const float h = 0.70710678f;
    const float rotations[] = {0, 0, 0, 1, 0, 0, h, h};
    const float positions[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    int p = rt_floats(b, positions, 3, "VEC3");
    int ibm_accessor = rt_floats(b, ibm, 2, "MAT4");
    int in = rt_floats(b, times, 2, "SCALAR");
    int out = rt_floats(b, rotations, 2, "VEC4");
    char* rest = ts_format(
        "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":%d}}]}],"
        "\"nodes\":[{\"mesh\":0,\"skin\":0,\"translation\":[0,5,0]},{\"children\":[2],\"translation\":[1,0,0]},"
        "{\"translation\":[0,1,0]}],\"skins\":[{\"joints\":[1,2],\"inverseBindMatrices\":%d}],"
        "\"scenes\":[{\"nodes\":[0,1]}],\"animations\":[{\"samplers\":[{\"input\":%d,\"output\":%d}],"
        "\"channels\":[{\"sampler\":0,\"target\":{\"node\":1,\"path\":\"rotation\"}}]}]",
        p, ibm_accessor, in, out);
    rt_runtime r;
    rt_start(&r, rt_load(b, rest));
    assert_int_equal(ga_rig_skin_count(r.rig), 1);
    assert_int_equal(ga_rig_skin_joint_count(r.rig, 0), 2);
    float world[48], joints[32];
    const float identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    ga_sample(r.clip, 0.0f, NULL, &r.pose);
    ga_pose_world(r.rig, &r.pose, world);
    assert_int_equal(ga_skin_joint_matrices(r.rig, 0, world, -1, joints), GA_SUCCESS);
    assert_matrix_near(joints, identity, 1e-6); /* bind pose: identities */
    assert_matrix_near(joints + 16, identity, 1e-6);
    assert_int_equal(ga_skin_joint_matrices(r.rig, 0, world, 0, joints), GA_SUCCESS);
    const float down[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -5, 0, 1}; /* inverse(world(mesh node)) */
    assert_matrix_near(joints + 16, down, 1e-6);
    ga_sample(r.clip, 1.0f, NULL, &r.pose); /* joint 1 turned 90 deg about z around (1,0,0) */
    ga_pose_world(r.rig, &r.pose, world);
    assert_int_equal(ga_skin_joint_matrices(r.rig, 0, world, -1, joints), GA_SUCCESS);
    const float turned[16] = {0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 1, -1, 0, 1}; /* T(1,0,0) Rz T(-1,0,0) */
    assert_matrix_near(joints, turned, 1e-6);
    assert_matrix_near(joints + 16, turned, 1e-6); /* the child follows rigidly */
    assert_int_equal(ga_skin_joint_matrices(r.rig, 1, world, -1, joints), GA_ERROR_INVALID_ARGUMENT);
    rt_stop(&r);
    free(rest);
    free(b);
}

/* ---- key lookup --------------------------------------------------------------------------------- */

/* Three tracks: uniform 30 fps translation, irregular rotation keys, cubic scale. */
static ga_document* lookup_document(void) {
    rt_builder* b = calloc(1, sizeof *b);
    enum { UNIFORM = 301, IRREGULAR = 97 };
    static float uniform_times[UNIFORM], irregular_times[IRREGULAR], translations[UNIFORM * 3];
    static float rotations[IRREGULAR * 4], scales[IRREGULAR * 9];
    srand(3);
    float t = 0.0f;
    for (int k = 0; k < UNIFORM; k++) {
        uniform_times[k] = (float)(k / 30.0);
        for (int c = 0; c < 3; c++) translations[3 * k + c] = random01();
    }
    for (int k = 0; k < IRREGULAR; k++) {
        irregular_times[k] = t;
        t += 0.01f + random01() * 0.2f;
        for (int c = 0; c < 4; c++) rotations[4 * k + c] = random01() - 0.5f;
        for (int c = 0; c < 9; c++) scales[9 * k + c] = random01();
    }
    int tu = rt_floats(b, uniform_times, UNIFORM, "SCALAR");
    int ti = rt_floats(b, irregular_times, IRREGULAR, "SCALAR");
    int ot = rt_floats(b, translations, UNIFORM, "VEC3");
    int orr = rt_floats(b, rotations, IRREGULAR, "VEC4");
    int os = rt_floats(b, scales, IRREGULAR * 3, "VEC3");
    char* rest = ts_format("\"nodes\":[{}],\"scenes\":[{\"nodes\":[0]}],\"animations\":[{\"samplers\":["
                           "{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d},"
                           "{\"input\":%d,\"output\":%d,\"interpolation\":\"CUBICSPLINE\"}],\"channels\":["
                           "{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"translation\"}},"
                           "{\"sampler\":1,\"target\":{\"node\":0,\"path\":\"rotation\"}},"
                           "{\"sampler\":2,\"target\":{\"node\":0,\"path\":\"scale\"}}]}]",
                           tu, ot, ti, orr, ti, os);
    ga_document* doc = rt_load(b, rest);
    free(rest);
    free(b);
    return doc;
}

static void test_cursor_matches_binary_search(void** state) {
    (void)state;
    rt_runtime r;
    rt_start(&r, lookup_document());
    assert_int_equal(ga_clip_track_count(r.clip), 3);
    size_t bytes = ga_pose_bytes(r.rig);
    void* memory = aligned_alloc(16, (bytes + 15u) & ~(size_t)15u);
    ga_pose reference;
    assert_int_equal(ga_pose_init(r.rig, memory, bytes, &reference), GA_SUCCESS);
    uint32_t cursor[3] = {0, 0, 0};
    const float duration = ga_clip_duration(r.clip);
    srand(11);
    for (int i = 0; i < 20000; i++) {
        float time;
        if (i < 10000) time = (float)i / 600.0f - (i % 50 == 0 ? 0.3f : 0.0f); /* forward, sometimes back */
        else time = (random01() * 1.2f - 0.1f) * duration;                     /* random, beyond both ends */
        if (i % 97 == 0) time = (float)((i % 301) / 30.0);                     /* exact keys */
        ga_sample(r.clip, time, cursor, &r.pose);
        ga_sample(r.clip, time, NULL, &reference);
        assert_memory_equal(r.pose.translations, reference.translations, 3 * sizeof(float));
        assert_memory_equal(r.pose.rotations, reference.rotations, 4 * sizeof(float));
        assert_memory_equal(r.pose.scales, reference.scales, 3 * sizeof(float));
        RT_ASSERT_NEAR(ga__quat_dot(r.pose.rotations, r.pose.rotations), 1.0, 1e-6);
    }
    free(memory);
    rt_stop(&r);
}

/* Linear and exact values on the uniform track, found through the O(1) lookup. */
static void test_uniform_lookup_hits_every_key(void** state) {
    (void)state;
    float times[901], values[901 * 3];
    for (int k = 0; k <= 900; k++) {
        times[k] = (float)(k / 30.0);
        values[3 * k] = (float)k;
        values[3 * k + 1] = values[3 * k + 2] = 0.0f;
    }
    rt_runtime r;
    rt_start(&r, one_channel(times, 901, values, 901, "VEC3", "translation", "LINEAR"));
    for (int k = 0; k < 900; k++) {
        assert_true(sample_x(&r, times[k]) == (float)k);
        float mid = (float)(((double)times[k] + times[k + 1]) / 2);
        RT_ASSERT_NEAR(sample_x(&r, mid), k + 0.5, 1e-3);
    }
    rt_stop(&r);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_step_holds_and_switches_exactly_at_keys),
        cmocka_unit_test(test_step_float32_key_times),
        cmocka_unit_test(test_linear_clamps_and_first_key_after_zero),
        cmocka_unit_test(test_single_key_is_constant),
        cmocka_unit_test(test_slerp_takes_the_short_path),
        cmocka_unit_test(test_fast_slerp_matches_exact_slerp),
        cmocka_unit_test(test_rotation_batch_matches_exact_slerp),
        cmocka_unit_test(test_world_batch_matches_reference),
        cmocka_unit_test(test_sample_paths_agree_bit_for_bit),
        cmocka_unit_test(test_sample_world_batch_matches_per_instance),
        cmocka_unit_test(test_sample_world_batch_matches_per_instance_branching),
        cmocka_unit_test(test_cubic_tangents_are_scaled_by_segment_duration),
        cmocka_unit_test(test_cubic_rotation_is_normalized),
        cmocka_unit_test(test_cubic_weights_layout),
        cmocka_unit_test(test_signed_normalized_minimum_decodes_to_minus_one),
        cmocka_unit_test(test_sparse_outputs),
        cmocka_unit_test(test_rest_pose_and_weight_defaults),
        cmocka_unit_test(test_matrix_node_rest_pose),
        cmocka_unit_test(test_world_through_three_levels),
        cmocka_unit_test(test_non_unit_quaternion_does_not_scale),
        cmocka_unit_test(test_joint_matrices),
        cmocka_unit_test(test_cursor_matches_binary_search),
        cmocka_unit_test(test_uniform_lookup_hits_every_key),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
