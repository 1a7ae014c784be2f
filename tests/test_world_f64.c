/* The double-precision world and joint pass (ga_pose_world_f64, ga_skin_joint_matrices_f64):
 * exact results on a rig with a large translation where the float pass loses digits, and the float
 * pass's documented error bound (docs/SAMPLE_FORMAT.md, "Precision") against it on every corpus rig. */
#include "rt_fixture.h"

#include <dirent.h>
#include <math.h>

/* The bound of docs/SAMPLE_FORMAT.md: |float - double| <= GA_BOUND_C * u * depth * extent per entry,
 * u = 2^-24 (float32 unit roundoff). */
#define BOUND_C 16.0
static const double unit_roundoff = 1.0 / 16777216.0;

/* ---- a rig with a root at x = 1e6 ------------------------------------------------------------ */

/* Root at x = 1e6, then three children each moved by 0.1f; one skin over the four nodes whose inverse
 * bind matrices move back by exactly -1e6 (representable in float). In exact arithmetic the joint
 * matrix of node k translates by k * 0.1f; in float, 1e6 + 0.1 rounds to 1000000.125. */
static ga_document* far_chain(rt_builder* b) {
    memset(b, 0, sizeof *b);
    float binds[4 * 16];
    for (int j = 0; j < 4; j++) {
        for (int e = 0; e < 16; e++) binds[16 * j + e] = (e % 5 == 0) ? 1.0f : 0.0f;
        binds[16 * j + 12] = -1e6f;
    }
    int accessor = rt_floats(b, binds, 4, "MAT4");
    char* rest = ts_format("\"nodes\":[{\"translation\":[1e6,0,0],\"children\":[1]},"
                           "{\"translation\":[0.1,0,0],\"children\":[2]},{\"translation\":[0.1,0,0],\"children\":[3]},"
                           "{\"translation\":[0.1,0,0]}],"
                           "\"skins\":[{\"joints\":[0,1,2,3],\"inverseBindMatrices\":%d}],\"scenes\":[{\"nodes\":[0]}]",
                           accessor);
    ga_document* doc = rt_load(b, rest);
    free(rest);
    return doc;
}

static void test_far_chain_is_exact_in_double(void** state) {
    (void)state;
    rt_builder* b = malloc(sizeof *b);
    assert_non_null(b);
    rt_runtime r;
    rt_start(&r, far_chain(b));
    double world[4 * 16], joints[4 * 16];
    float world32[4 * 16], joints32[4 * 16];
    ga_pose_world_f64(r.rig, &r.pose, world);
    ga_pose_world(r.rig, &r.pose, world32);
    assert_int_equal(ga_skin_joint_matrices_f64(r.rig, 0, world, -1, joints), GA_SUCCESS);
    assert_int_equal(ga_skin_joint_matrices(r.rig, 0, world32, -1, joints32), GA_SUCCESS);
    const double step = (double)0.1f;
    for (unsigned node = 0; node < 4; node++) {
        const double* w = world + 16 * ga_rig_node_slot(r.rig, node);
        assert_true(w[12] == 1e6 + node * step); /* exact: 1e6 + 0.3 needs 47 bits */
        assert_true(w[0] == 1.0 && w[5] == 1.0 && w[10] == 1.0 && w[15] == 1.0 && w[13] == 0.0);
        const double* j = joints + 16 * node; /* joint j is node j */
        assert_true(j[12] == node * step);
        /* The float pass is off by up to 0.0625 (float spacing at 1e6): the reason for the double pass. */
        if (node) assert_true(fabs((double)joints32[16 * node + 12] - node * step) > 1e-3);
    }
    /* Premultiplied by inverse(world(mesh node 0)): translation k * 0.1 - 1e6 (exact). */
    assert_int_equal(ga_skin_joint_matrices_f64(r.rig, 0, world, 0, joints), GA_SUCCESS);
    assert_true(joints[16 * 3 + 12] == 3 * step - 1e6);
    /* Argument checks as for the float version. */
    assert_int_equal(ga_skin_joint_matrices_f64(r.rig, 1, world, -1, joints), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_skin_joint_matrices_f64(r.rig, 0, world, 4, joints), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_skin_joint_matrices_f64(NULL, 0, world, -1, joints), GA_ERROR_INVALID_ARGUMENT);
    ga_pose_world_f64(NULL, &r.pose, world); /* no crash */
    rt_stop(&r);
    free(b);
}

/* Non-unit and zero quaternions build the rotation of the normalized one (identity for zero), as the
 * float pass does. */
static void test_quaternion_normalization_matches_float(void** state) {
    (void)state;
    rt_builder* b = malloc(sizeof *b);
    assert_non_null(b);
    memset(b, 0, sizeof *b);
    rt_runtime r;
    rt_start(&r, rt_load(b, "\"nodes\":[{\"children\":[1]},{}],\"scenes\":[{\"nodes\":[0]}]"));
    const float q[4] = {0.0f, 0.0f, 2.0f, 2.0f}; /* 90 degrees about z, length 2.83 */
    memcpy(r.pose.rotations, q, sizeof q);
    memset(r.pose.rotations + 4, 0, 4 * sizeof(float));
    double world[32];
    float world32[32];
    ga_pose_world_f64(r.rig, &r.pose, world);
    ga_pose_world(r.rig, &r.pose, world32);
    for (int e = 0; e < 32; e++) assert_true(fabs(world[e] - (double)world32[e]) < 1e-6);
    assert_true(fabs(world[4] + 1.0) < 1e-15 && fabs(world[1] - 1.0) < 1e-15);
    rt_stop(&r);
    free(b);
}

/* ---- the float pass's bound on the corpus rigs ------------------------------------------------ */

typedef struct bound_stats {
    double worst_world; /* max over entries of err / (u * depth * extent) */
    double worst_joint;
    double largest_error; /* absolute, joint matrices */
    unsigned files, samples, failures;
} bound_stats;

/* |L| of a local TRS (entrywise absolute), in double. */
static void absolute_local(const float* t, const float* q, const float* s, double* m) {
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    const double n = x * x + y * y + z * z + w * w, k = n > 0.0 ? 2.0 / n : 0.0;
    const double r[9] = {1.0 - k * (y * y + z * z), k * (x * y + w * z),       k * (x * z - w * y),
                         k * (x * y - w * z),       1.0 - k * (x * x + z * z), k * (y * z + w * x),
                         k * (x * z + w * y),       k * (y * z - w * x),       1.0 - k * (x * x + y * y)};
    for (int c = 0; c < 3; c++)
        for (int row = 0; row < 3; row++) m[4 * c + row] = fabs(r[3 * c + row] * s[c]);
    for (int row = 0; row < 3; row++) m[12 + row] = fabs((double)t[row]);
    m[3] = m[7] = m[11] = 0.0;
    m[15] = 1.0;
}

static void mul_abs(const double* a, const double* b, double* out) {
    for (int c = 0; c < 4; c++)
        for (int row = 0; row < 4; row++)
            out[4 * c + row] =
                a[row] * b[4 * c] + a[4 + row] * b[4 * c + 1] + a[8 + row] * b[4 * c + 2] + a[12 + row] * b[4 * c + 3];
}

/* Largest entry of the top three rows: the extent of one matrix. */
static double extent_of(const double* m) {
    double e = 0.0;
    for (int c = 0; c < 4; c++)
        for (int row = 0; row < 3; row++) e = fmax(e, m[4 * c + row]);
    return e;
}

typedef struct rig_buffers {
    float* world32;
    double* world64;
    double* absolute; /* |L_root| ... |L_slot| per slot */
    uint32_t* depth;  /* matrices in the chain, root = 1 */
    float* joints32;
    double* joints64;
    double* binds; /* |inverse bind| per joint */
} rig_buffers;

static void check_sample(const ga_document* doc, const ga_rig* rig, const ga_pose* pose, rig_buffers* k,
                         bound_stats* st, const char* path) {
    const uint32_t n = ga_rig_node_count(rig);
    const int32_t* parents = ga_rig_parents(rig);
    ga_pose_world(rig, pose, k->world32);
    ga_pose_world_f64(rig, pose, k->world64);
    for (uint32_t slot = 0; slot < n; slot++) {
        double local[16];
        absolute_local(pose->translations + 3 * slot, pose->rotations + 4 * slot, pose->scales + 3 * slot, local);
        if (parents[slot] < 0) {
            memcpy(k->absolute + 16 * slot, local, sizeof local);
            k->depth[slot] = 1;
        } else {
            mul_abs(k->absolute + 16 * (uint32_t)parents[slot], local, k->absolute + 16 * slot);
            k->depth[slot] = k->depth[parents[slot]] + 1;
        }
        const double scale = unit_roundoff * (double)k->depth[slot] * extent_of(k->absolute + 16 * slot);
        for (int e = 0; e < 16; e++) {
            double err = fabs((double)k->world32[16 * slot + (uint32_t)e] - k->world64[16 * slot + (uint32_t)e]);
            if (err == 0.0) continue;
            double ratio = scale > 0.0 ? err / scale : INFINITY;
            if (ratio > st->worst_world) st->worst_world = ratio;
            if (ratio > BOUND_C && st->failures++ < 5)
                printf("%s: world slot %u entry %d: error %g > bound %g\n", path, slot, e, err, BOUND_C * scale);
        }
    }
    for (uint32_t s = 0; s < doc->skin_count; s++) {
        const ga_skin* skin = &doc->skins[s];
        assert_int_equal(ga_skin_joint_matrices(rig, s, k->world32, -1, k->joints32), GA_SUCCESS);
        assert_int_equal(ga_skin_joint_matrices_f64(rig, s, k->world64, -1, k->joints64), GA_SUCCESS);
        for (uint32_t j = 0; j < skin->joint_count; j++) {
            float bind[16];
            double absolute_bind[16], product[16];
            if (skin->inverse_bind_matrices >= 0)
                assert_int_equal(ga_accessor_read_float(doc, (uint32_t)skin->inverse_bind_matrices, j, bind, 16),
                                 GA_SUCCESS);
            for (int e = 0; e < 16; e++)
                absolute_bind[e] = skin->inverse_bind_matrices >= 0 ? fabs((double)bind[e]) : (e % 5 == 0);
            uint32_t slot = (uint32_t)ga_rig_node_slot(rig, skin->joints[j]);
            mul_abs(k->absolute + 16 * slot, absolute_bind, product);
            const double scale = unit_roundoff * ((double)k->depth[slot] + 1.0) * extent_of(product);
            for (int e = 0; e < 16; e++) {
                double err = fabs((double)k->joints32[16 * j + (uint32_t)e] - k->joints64[16 * j + (uint32_t)e]);
                if (err > st->largest_error) st->largest_error = err;
                if (err == 0.0) continue;
                double ratio = scale > 0.0 ? err / scale : INFINITY;
                if (ratio > st->worst_joint) st->worst_joint = ratio;
                if (ratio > BOUND_C && st->failures++ < 5)
                    printf("%s: skin %u joint %u entry %d: error %g > bound %g\n", path, s, j, e, err, BOUND_C * scale);
            }
        }
    }
    st->samples++;
}

static void check_file(const char* path, bound_stats* st) {
    ga_document* doc = NULL;
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.skip_validation = 1;
    if (ga_load_file(&options, path, &doc) != GA_SUCCESS) return; /* loading is test_corpus_load's job */
    ga_rig* rig = NULL;
    assert_int_equal(ga_rig_create(doc, NULL, &rig), GA_SUCCESS);
    const uint32_t n = ga_rig_node_count(rig) ? ga_rig_node_count(rig) : 1;
    uint32_t joints = 1;
    for (uint32_t s = 0; s < doc->skin_count; s++)
        if (doc->skins[s].joint_count > joints) joints = doc->skins[s].joint_count;
    rig_buffers k;
    k.world32 = malloc(16 * sizeof(float) * n);
    k.world64 = malloc(16 * sizeof(double) * n);
    k.absolute = malloc(16 * sizeof(double) * n);
    k.depth = malloc(sizeof(uint32_t) * n);
    k.joints32 = malloc(16 * sizeof(float) * joints);
    k.joints64 = malloc(16 * sizeof(double) * joints);
    k.binds = NULL;
    size_t bytes = ga_pose_bytes(rig);
    void* memory = aligned_alloc(16, bytes ? (bytes + 15u) & ~(size_t)15u : 16);
    ga_pose pose;
    assert_true(memory && k.world32 && k.world64 && k.absolute && k.depth && k.joints32 && k.joints64);
    assert_int_equal(ga_pose_init(rig, memory, bytes, &pose), GA_SUCCESS);
    check_sample(doc, rig, &pose, &k, st, path); /* rest pose */
    for (uint32_t a = 0; a < doc->animation_count; a++) {
        ga_clip* clip = NULL;
        if (ga_clip_create(doc, rig, a, NULL, &clip) != GA_SUCCESS) continue;
        const float duration = ga_clip_duration(clip);
        for (int i = 0; i <= 24; i++) {
            ga_sample(clip, duration * (float)i / 24.0f, NULL, &pose);
            check_sample(doc, rig, &pose, &k, st, path);
        }
        ga_clip_free(clip);
    }
    st->files++;
    free(memory);
    free(k.world32), free(k.world64), free(k.absolute), free(k.depth), free(k.joints32), free(k.joints64);
    ga_rig_free(rig);
    ga_document_free(doc);
}

static void check_folder(const char* folder, bound_stats* st) {
    DIR* dir = opendir(folder);
    assert_non_null(dir);
    for (struct dirent* entry; (entry = readdir(dir)) != NULL;) {
        if (entry->d_name[0] == '.') continue;
        char* path = ts_format("%s/%s", folder, entry->d_name);
        size_t length = strlen(entry->d_name);
        DIR* sub = opendir(path);
        if (sub) {
            closedir(sub);
            check_folder(path, st);
        } else if ((length > 5 && strcmp(entry->d_name + length - 5, ".gltf") == 0) ||
                   (length > 4 && strcmp(entry->d_name + length - 4, ".glb") == 0)) {
            check_file(path, st);
        }
        free(path);
    }
    closedir(dir);
}

static void test_float_pass_within_bound_on_corpus(void** state) {
    (void)state;
    if (!ts_corpus_available()) {
        printf("corpus absent: %s (skipped)\n", ts_corpus_dir());
        skip();
    }
    bound_stats st;
    memset(&st, 0, sizeof st);
    char* real = ts_format("%s/real", ts_corpus_dir());
    char* variants = ts_format("%s/variants", ts_corpus_dir());
    check_folder(real, &st);
    check_folder(variants, &st);
    free(real);
    free(variants);
    printf("%u files, %u samples: worst world error %.3g, joint error %.3g (units of u * depth * extent; "
           "bound %g); largest joint error %.3g\n",
           st.files, st.samples, st.worst_world, st.worst_joint, BOUND_C, st.largest_error);
    assert_true(st.files >= 40);
    assert_int_equal(st.failures, 0);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_far_chain_is_exact_in_double),
        cmocka_unit_test(test_quaternion_normalization_matches_float),
        cmocka_unit_test(test_float_pass_within_bound_on_corpus),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
