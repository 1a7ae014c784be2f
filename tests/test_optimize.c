/* Tests of ga_optimize: round trips over the shared corpus (the output loads without new validation
 * errors, ga_diff stays within the bound, everything that is not animation is unchanged: top-level
 * JSON text, accessors and bufferView bytes that other content uses; a second run stays within the
 * bound), the fixes on small built assets (constant tracks, dropped tracks, quaternion signs), and
 * bad options. Uses the internal JSON tokenizer (io/json.h, ga__json_parse) to compare JSON text. */
#include "test_support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/json.h"

static unsigned char* read_file(const char* path, size_t* size) {
    FILE* f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char* data = malloc((size_t)n + 1);
    assert_non_null(data);
    assert_int_equal(fread(data, 1, (size_t)n, f), (size_t)n);
    fclose(f);
    *size = (size_t)n;
    return data;
}

/* The JSON text of a .gltf or .glb. */
static void json_of(const uint8_t* data, size_t size, const char** text, size_t* length) {
    if (size >= 20 && memcmp(data, "glTF", 4) == 0) {
        uint32_t n;
        memcpy(&n, data + 12, 4);
        *text = (const char*)data + 20;
        *length = n;
        return;
    }
    *text = (const char*)data;
    *length = size;
}

static uint32_t member(const ga_json* j, uint32_t object, const char* key) {
    uint32_t k = object + 1;
    for (uint32_t m = 0; m < j->tokens[object].size; m++) {
        if (ga__json_equals(j, k, key)) return k + 1;
        k = j->tokens[k + 1].next;
    }
    return 0;
}
static uint32_t element(const ga_json* j, uint32_t array, uint32_t index) {
    uint32_t k = array + 1;
    for (uint32_t i = 0; i < index; i++) k = j->tokens[k].next;
    return k;
}
/* Exact source text of a value (strings with quotes). */
static void value_text(const ga_json* j, uint32_t t, const char** s, size_t* n) {
    const ga_json_token* tok = &j->tokens[t];
    size_t q = tok->type == GA_JSON_STRING ? 1 : 0;
    *s = j->text + tok->start - q;
    *n = tok->end - tok->start + 2 * q;
}
static int same_text(const ga_json* a, uint32_t ta, const ga_json* b, uint32_t tb) {
    const char *sa, *sb;
    size_t na, nb;
    value_text(a, ta, &sa, &na);
    value_text(b, tb, &sb, &nb);
    return na == nb && memcmp(sa, sb, na) == 0;
}

static int is_rewritten_member(const ga_json* j, uint32_t key) {
    static const char* names[] = {"animations", "accessors",      "bufferViews",
                                  "buffers",    "extensionsUsed", "extensionsRequired"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (ga__json_equals(j, key, names[i])) return 1;
    return 0;
}

/* Accessors that animation samplers use. */
static uint8_t* animation_accessors(const ga_document* d) {
    uint8_t* used = calloc(d->accessor_count + 1, 1);
    for (uint32_t a = 0; a < d->animation_count; a++)
        for (uint32_t s = 0; s < d->animations[a].sampler_count; s++) {
            const ga_animation_sampler* sm = &d->animations[a].samplers[s];
            if (sm->input >= 0) used[sm->input] = 1;
            if (sm->output >= 0) used[sm->output] = 1;
        }
    return used;
}

/* Non-animation content of `out` equals that of `in`. */
static void check_unchanged(const uint8_t* in_data, size_t in_size, const ga_document* in, const uint8_t* out_data,
                            size_t out_size, const ga_document* out) {
    const char *ta, *tb;
    size_t na, nb;
    json_of(in_data, in_size, &ta, &na);
    json_of(out_data, out_size, &tb, &nb);
    ga_json a, b;
    ga_allocator al = ga__allocator_or_default(NULL);
    ga_diag_sink sink;
    ga__sink_init(&sink, NULL, NULL, 0);
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    assert_int_equal(ga__json_parse(ta, na, &al, NULL, &sink, &a), GA_SUCCESS);
    assert_int_equal(ga__json_parse(tb, nb, &al, NULL, &sink, &b), GA_SUCCESS);
    /* every top-level member but the rewritten ones: same text, and nothing new */
    uint32_t k = 1;
    for (uint32_t m = 0; m < a.tokens[0].size; m++) {
        if (!is_rewritten_member(&a, k)) {
            char key[128];
            snprintf(key, sizeof key, "%.*s", (int)(a.tokens[k].end - a.tokens[k].start), a.text + a.tokens[k].start);
            uint32_t v = member(&b, 0, key);
            if (!v || !same_text(&a, k + 1, &b, v)) fail_msg("top-level \"%s\" changed", key);
        }
        k = a.tokens[k + 1].next;
    }
    k = 1;
    for (uint32_t m = 0; m < b.tokens[0].size; m++) {
        if (!is_rewritten_member(&b, k)) {
            char key[128];
            snprintf(key, sizeof key, "%.*s", (int)(b.tokens[k].end - b.tokens[k].start), b.text + b.tokens[k].start);
            assert_true(member(&a, 0, key) != 0);
        }
        k = b.tokens[k + 1].next;
    }
    /* accessors other content uses: same text at the same index; their views: same bytes */
    uint8_t* anim = animation_accessors(in);
    uint8_t* anim_view = calloc(in->buffer_view_count + 1, 1);
    for (uint32_t i = 0; i < in->accessor_count; i++)
        if (anim[i] && in->accessors[i].buffer_view >= 0) anim_view[in->accessors[i].buffer_view] = 1;
    uint32_t acc_a = member(&a, 0, "accessors"), acc_b = member(&b, 0, "accessors");
    for (uint32_t i = 0; i < in->accessor_count; i++) {
        if (anim[i]) continue;
        assert_true(i < out->accessor_count);
        if (!same_text(&a, element(&a, acc_a, i), &b, element(&b, acc_b, i))) fail_msg("accessor %u changed", i);
    }
    for (uint32_t v = 0; v < in->buffer_view_count; v++) {
        if (anim_view[v]) continue;
        assert_true(v < out->buffer_view_count);
        const ga_buffer_view *x = &in->buffer_views[v], *y = &out->buffer_views[v];
        assert_int_equal(x->byte_length, y->byte_length);
        assert_int_equal(x->byte_stride, y->byte_stride);
        assert_int_equal(x->target, y->target);
        if (x->data && (!y->data || memcmp(x->data, y->data, (size_t)x->byte_length) != 0))
            fail_msg("bufferView %u bytes changed", v);
    }
    free(anim);
    free(anim_view);
    ga__json_free(&a, &al);
    ga__json_free(&b, &al);
}

static uint32_t validation_errors(const ga_document* d) {
    ts_diags* diags = calloc(1, sizeof *diags);
    ga_validate(d, NULL, ts_collect, diags);
    uint32_t n = (uint32_t)diags->errors;
    free(diags);
    return n;
}

/* Files of a .gltf output served from memory. */
static ga_result serve_files(void* user, const ga_allocator* alloc, const char* base_dir, const char* uri,
                             uint64_t max_size, void** data, size_t* size) {
    (void)base_dir;
    const ga_optimize_output* r = (const ga_optimize_output*)user;
    for (uint32_t i = 0; i < r->file_count; i++) {
        if (strcmp(r->files[i].uri, uri) != 0) continue;
        size_t n = r->files[i].size < max_size ? r->files[i].size : (size_t)max_size;
        *data = alloc && alloc->alloc ? alloc->alloc(alloc->user, n ? n : 1) : malloc(n ? n : 1);
        if (n) memcpy(*data, r->files[i].data, n);
        *size = n;
        return GA_SUCCESS;
    }
    return GA_ERROR_IO;
}

static ga_document* load_output(const ga_optimize_output* r) {
    ga_load_options lo;
    memset(&lo, 0, sizeof lo);
    lo.read_file = serve_files;
    lo.read_file_user = (void*)r;
    ga_document* d = NULL;
    assert_int_equal(ga_load_memory(&lo, r->data, r->size, "", &d), GA_SUCCESS);
    return d;
}

static double diff_max(const ga_document* a, const ga_document* b, uint32_t animation, double* weights) {
    ga_diff_report* report = NULL;
    assert_int_equal(ga_diff(a, (int32_t)animation, b, (int32_t)animation, NULL, &report), GA_SUCCESS);
    double m = report->stats[GA_DIFF_POSITION].max;
    *weights = report->stats[GA_DIFF_WEIGHTS].max;
    ga_diff_report_free(report);
    return m;
}

/* Every LINEAR rotation track of `d` keeps neighbouring keys in one hemisphere, as decoded (meshopt
 * filters included): engines with a naive slerp or nlerp take the short way. */
static void check_rotation_signs(const ga_document* d, const char* relative) {
    for (uint32_t a = 0; a < d->animation_count; a++) {
        const ga_animation* an = &d->animations[a];
        for (uint32_t c = 0; c < an->channel_count; c++) {
            const ga_animation_sampler* s = &an->samplers[an->channels[c].sampler];
            if (an->channels[c].path != GA_PATH_ROTATION || s->interpolation != GA_INTERPOLATION_LINEAR) continue;
            float prev[4] = {0}, q[4];
            for (uint32_t k = 0; k < d->accessors[s->output].count; k++) {
                assert_int_equal(ga_accessor_read_float(d, (uint32_t)s->output, k, q, 4), GA_SUCCESS);
                double dot = prev[0] * q[0] + prev[1] * q[1] + prev[2] * q[2] + prev[3] * q[3];
                if (k && dot < 0)
                    fail_msg("%s animation %u channel %u: keys %u and %u flip sign", relative, a, c, k - 1, k);
                memcpy(prev, q, sizeof prev);
            }
        }
    }
}

static void round_trip_at(const char* relative, int meshopt, int twice, double resample) {
    char path[1024], dir[1024];
    snprintf(path, sizeof path, "%s/%s", ts_corpus_dir(), relative);
    snprintf(dir, sizeof dir, "%s", path);
    *strrchr(dir, '/') = 0;
    size_t size = 0;
    unsigned char* data = read_file(path, &size);
    if (!data) {
        skip();
        return;
    }
    const double bound = 1e-4;
    ga_optimize_options o;
    memset(&o, 0, sizeof o);
    o.max_error = bound;
    o.meshopt = meshopt;
    o.resample = resample;
    ga_optimize_output* r = NULL;
    ga_result res = ga_optimize(&o, data, size, dir, &r);
    if (res != GA_SUCCESS) fail_msg("%s: %s", relative, ga_result_string(res));
    ga_document* in = NULL;
    ga_load_options lo;
    memset(&lo, 0, sizeof lo);
    assert_int_equal(ga_load_memory(&lo, data, size, dir, &in), GA_SUCCESS);
    ga_document* out = load_output(r);
    assert_int_equal(r->is_glb, in->is_glb);
    assert_true(validation_errors(out) <= validation_errors(in));
    assert_int_equal(out->animation_count, in->animation_count);
    assert_int_equal(r->clip_count, in->animation_count);
    for (uint32_t a = 0; a < in->animation_count; a++) {
        double w = 0, m = diff_max(in, out, a, &w);
        if (m > bound || w > bound) fail_msg("%s animation %u: error %g m, weights %g", relative, a, m, w);
        assert_true(r->clips[a].max_error <= bound);
        if (resample == 0) assert_true(r->clips[a].keys_after <= r->clips[a].keys_before + 1);
    }
    check_unchanged(data, size, in, r->data, r->size, out);
    check_rotation_signs(out, relative);
    if (twice) {
        ga_optimize_output* r2 = NULL;
        assert_int_equal(ga_optimize(&o, r->data, r->size, NULL, &r2), r->file_count ? GA_ERROR_IO : GA_SUCCESS);
        if (r2) {
            ga_document* out2 = load_output(r2);
            for (uint32_t a = 0; a < in->animation_count; a++) {
                double w = 0, m = diff_max(out, out2, a, &w);
                if (m > bound || w > bound) fail_msg("%s second run, animation %u: %g m", relative, a, m);
            }
            assert_true(r2->bytes_after <= r->bytes_after + 64);
            ga_document_free(out2);
            ga_optimize_output_free(r2);
        }
    }
    ga_document_free(out);
    ga_document_free(in);
    ga_optimize_output_free(r);
    free(data);
}

static void round_trip(const char* relative, int meshopt, int twice) { round_trip_at(relative, meshopt, twice, 0); }

/* --resample: the uniform-grid candidate holds the bound, validates, keeps the rest and the signs */
static void test_corpus_resample(void** state) {
    (void)state;
    round_trip_at("real/pab/pab_run.glb", 0, 0, 30);
    round_trip_at("real/ozz_interpolation_test/interpolation_test.gltf", 0, 0, 24); /* CUBICSPLINE, STEP */
    if (GA_TEST_WITH_MESHOPT) round_trip_at("real/ozz_cesium_man/cesium_man.gltf", 1, 0, 30);
}

static void test_corpus_real(void** state) {
    (void)state;
    round_trip("real/ozz_box_animated/box_animated.gltf", 0, 0);
    round_trip("real/ozz_cesium_man/cesium_man.gltf", 0, 0);
    round_trip("real/ozz_interpolation_test/interpolation_test.gltf", 0, 0);
    round_trip("real/ozz_rigged_simple/rigged_simple.gltf", 0, 0);
    round_trip("real/ozz_triangle/triangle.gltf", 0, 0);
    round_trip("real/assimp_AnimatedMorphCube/AnimatedMorphCube.gltf", 0, 0);
    round_trip("real/assimp_simple_skin/simple_skin.gltf", 0, 0);
    round_trip("real/khr_AnimatedTriangle/AnimatedTriangle.gltf", 0, 0);
    round_trip("real/khr_SimpleMorph/SimpleMorph.gltf", 0, 0);
    round_trip("real/pab/pab_run.glb", 0, 1);
}

static void test_corpus_variants(void** state) {
    (void)state;
    round_trip("variants/CesiumMan/cesium_man.gp.glb", 0, 1);         /* quantized, resampled */
    round_trip("variants/CesiumMan/cesium_man.gp_c.glb", 0, 0);       /* meshopt input */
    round_trip("variants/CesiumMan/cesium_man.gt_meshopt.glb", 0, 0); /* meshopt input (gltf-transform) */
    round_trip("variants/CesiumMan/cesium_man.gp_noq.gltf", 0, 0);    /* .gltf + .bin */
    round_trip("variants/CesiumMan/cesium_man.gt_sparse.glb", 0, 0);
    round_trip("variants/InterpolationTest/interpolation_test.gt_copy.glb", 0, 1); /* CUBICSPLINE, STEP */
    round_trip("variants/AnimatedMorphCube/AnimatedMorphCube.gp_af0_q8.glb", 0, 0);
    round_trip("variants/SimpleSkin/simple_skin.gp_c.glb", 0, 0);
}

static void test_corpus_meshopt(void** state) {
    (void)state;
    if (!GA_TEST_WITH_MESHOPT) return;
    round_trip("real/pab/pab_run.glb", 1, 1);
    round_trip("real/ozz_cesium_man/cesium_man.gltf", 1, 0);
    round_trip("variants/CesiumMan/cesium_man.gp_c.glb", 1, 1);
    round_trip("variants/InterpolationTest/interpolation_test.gt_meshopt.glb", 1, 0);
    round_trip("real/assimp_AnimatedMorphCube/AnimatedMorphCube.gltf", 1, 0);
}

/* ---- small built assets -------------------------------------------------------------------------- */

/* One node (translation 1 2 3 at rest) with three tracks over `keys` keys: a translation equal to the
 * rest value, a constant scale 2 2 2, and rotations about Y whose signs alternate. */
static char* fixture(void) {
    enum { KEYS = 8 };
    float buffer[KEYS + KEYS * 3 + KEYS * 3 + KEYS * 4];
    float* times = buffer;
    float* translation = times + KEYS;
    float* scale = translation + KEYS * 3;
    float* rotation = scale + KEYS * 3;
    for (int k = 0; k < KEYS; k++) {
        times[k] = (float)k / 4.0f;
        translation[3 * k] = 1, translation[3 * k + 1] = 2, translation[3 * k + 2] = 3;
        scale[3 * k] = scale[3 * k + 1] = scale[3 * k + 2] = 2;
        double angle = 0.3 * k, sign = k % 2 ? -1 : 1;
        rotation[4 * k] = 0;
        rotation[4 * k + 1] = (float)(sign * sin(angle / 2));
        rotation[4 * k + 2] = 0;
        rotation[4 * k + 3] = (float)(sign * cos(angle / 2));
    }
    char* uri = ts_data_uri(buffer, sizeof buffer);
    char* json = ts_format(
        "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],"
        "\"nodes\":[{\"name\":\"n\",\"translation\":[1,2,3],\"children\":[1]},{\"translation\":[0,1,0]}],"
        "\"extras\":{\"keep\":[1, 2,  3]},"
        "\"animations\":[{\"name\":\"a\",\"channels\":["
        "{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"translation\"}},"
        "{\"sampler\":1,\"target\":{\"node\":0,\"path\":\"scale\"}},"
        "{\"sampler\":2,\"target\":{\"node\":0,\"path\":\"rotation\"}}],"
        "\"samplers\":[{\"input\":0,\"output\":1},{\"input\":0,\"output\":2},{\"input\":0,\"output\":3}]}],"
        "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":%d,\"type\":\"SCALAR\",\"min\":[0],"
        "\"max\":[1.75]},"
        "{\"bufferView\":1,\"componentType\":5126,\"count\":%d,\"type\":\"VEC3\"},"
        "{\"bufferView\":2,\"componentType\":5126,\"count\":%d,\"type\":\"VEC3\"},"
        "{\"bufferView\":3,\"componentType\":5126,\"count\":%d,\"type\":\"VEC4\"}],"
        "\"bufferViews\":[{\"buffer\":0,\"byteLength\":%d},{\"buffer\":0,\"byteOffset\":%d,\"byteLength\":%d},"
        "{\"buffer\":0,\"byteOffset\":%d,\"byteLength\":%d},{\"buffer\":0,\"byteOffset\":%d,\"byteLength\":%d}],"
        "\"buffers\":[{\"byteLength\":%zu,\"uri\":\"%s\"}]}",
        KEYS, KEYS, KEYS, KEYS, KEYS * 4, KEYS * 4, KEYS * 12, KEYS * 16, KEYS * 12, KEYS * 28, KEYS * 16,
        sizeof buffer, uri);
    free(uri);
    return json;
}

static void test_fixes(void** state) {
    (void)state;
    char* json = fixture();
    ga_optimize_options o;
    memset(&o, 0, sizeof o);
    o.max_error = 1e-4;
    ga_optimize_output* r = NULL;
    assert_int_equal(ga_optimize(&o, json, strlen(json), NULL, &r), GA_SUCCESS);
    assert_int_equal(r->clip_count, 1);
    assert_int_equal(r->clips[0].optimized, 1);
    /* the translation equals the rest value: dropped; scale constant: one key (+ the end key) */
    assert_int_equal(r->clips[0].channels_before, 3);
    assert_int_equal(r->clips[0].channels_after, 2);
    assert_true(r->clips[0].keys_after < r->clips[0].keys_before);
    assert_false(r->is_glb);
    assert_int_equal(r->file_count, 0); /* the data: URI buffer stays embedded */
    ga_document* in = NULL;
    assert_int_equal(ts_load_json(json, NULL, &in), GA_SUCCESS);
    ga_document* out = load_output(r);
    check_unchanged((const uint8_t*)json, strlen(json), in, r->data, r->size, out);
    double w, m = diff_max(in, out, 0, &w);
    assert_true(m <= 1e-4);
    /* rotation keys: consecutive keys in one hemisphere, unit length */
    const ga_animation* an = &out->animations[0];
    int found_rotation = 0, found_scale = 0;
    for (uint32_t c = 0; c < an->channel_count; c++) {
        const ga_animation_sampler* s = &an->samplers[an->channels[c].sampler];
        const ga_accessor* acc = &out->accessors[s->output];
        if (an->channels[c].path == GA_PATH_SCALE) {
            found_scale = 1;
            assert_true(acc->count <= 2);
        }
        if (an->channels[c].path != GA_PATH_ROTATION) continue;
        found_rotation = 1;
        assert_true(acc->count >= 2);
        float prev[4] = {0}, q[4];
        for (uint32_t k = 0; k < acc->count; k++) {
            assert_int_equal(ga_accessor_read_float(out, (uint32_t)s->output, k, q, 4), GA_SUCCESS);
            double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
            assert_true(fabs(n - 1) < 1e-3);
            if (k) assert_true(prev[0] * q[0] + prev[1] * q[1] + prev[2] * q[2] + prev[3] * q[3] >= 0);
            memcpy(prev, q, sizeof prev);
        }
    }
    assert_true(found_rotation && found_scale);
    ga_document_free(in);
    ga_document_free(out);
    ga_optimize_output_free(r);
    free(json);
}

static int diag_has(void* user, const char* code) {
    ts_diags* d = (ts_diags*)user;
    return ts_has(d, code);
}

static void test_bad_options(void** state) {
    (void)state;
    char* json = fixture();
    const double bad_errors[] = {0, -1, 1e-12, 1e4, NAN, INFINITY};
    for (size_t i = 0; i < sizeof bad_errors / sizeof bad_errors[0]; i++) {
        ga_optimize_options o;
        memset(&o, 0, sizeof o);
        o.max_error = bad_errors[i];
        ts_diags* diags = calloc(1, sizeof *diags);
        o.diagnostic = ts_collect;
        o.diagnostic_user = diags;
        ga_optimize_output* r = (ga_optimize_output*)1;
        assert_int_equal(ga_optimize(&o, json, strlen(json), NULL, &r), GA_ERROR_INVALID_ARGUMENT);
        assert_null(r);
        assert_true(diag_has(diags, "OPTIMIZE_OPTIONS"));
        free(diags);
    }
    const double bad_shells[] = {-0.03, 1e4, NAN, -INFINITY};
    for (size_t i = 0; i < sizeof bad_shells / sizeof bad_shells[0]; i++) {
        ga_optimize_options o;
        memset(&o, 0, sizeof o);
        o.max_error = 1e-3;
        o.shell = bad_shells[i];
        ga_optimize_output* r = NULL;
        assert_int_equal(ga_optimize(&o, json, strlen(json), NULL, &r), GA_ERROR_INVALID_ARGUMENT);
        assert_null(r);
    }
    const double bad_rates[] = {-1, 0.5, 1e5, NAN, INFINITY};
    for (size_t i = 0; i < sizeof bad_rates / sizeof bad_rates[0]; i++) {
        ga_optimize_options o;
        memset(&o, 0, sizeof o);
        o.max_error = 1e-3;
        o.resample = bad_rates[i];
        ts_diags* diags = calloc(1, sizeof *diags);
        o.diagnostic = ts_collect;
        o.diagnostic_user = diags;
        ga_optimize_output* r = (ga_optimize_output*)1;
        assert_int_equal(ga_optimize(&o, json, strlen(json), NULL, &r), GA_ERROR_INVALID_ARGUMENT);
        assert_null(r);
        assert_true(diag_has(diags, "OPTIMIZE_OPTIONS"));
        free(diags);
    }
    ga_optimize_options o;
    memset(&o, 0, sizeof o);
    o.max_error = 1e-3;
    o.bin_name = "../x.bin";
    ga_optimize_output* r = NULL;
    assert_int_equal(ga_optimize(&o, json, strlen(json), NULL, &r), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_optimize(NULL, json, strlen(json), NULL, &r), GA_ERROR_INVALID_ARGUMENT);
    o.bin_name = NULL;
    assert_int_equal(ga_optimize(&o, "{", 1, NULL, &r), GA_ERROR_INVALID_JSON);
    assert_null(r);
    free(json);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bad_options),    cmocka_unit_test(test_fixes),
        cmocka_unit_test(test_corpus_real),    cmocka_unit_test(test_corpus_variants),
        cmocka_unit_test(test_corpus_meshopt), cmocka_unit_test(test_corpus_resample),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
