/* Unit tests of ga_validate: each check on a small document built here (JSON + a data: URI buffer),
 * asserting the code and the JSON pointer. Documents are loaded with skip_validation = 1 and then
 * validated directly, so these tests depend only on the parser accepting the document. */
#include "test_support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* ---- document builder: one buffer, one bufferView per accessor -------------------------------- */

typedef struct builder {
    unsigned char bin[1 << 16];
    size_t bin_size;
    char views[1 << 14];
    char accessors[1 << 14];
    int count;
} builder;

static void append(char* dst, size_t capacity, const char* format, ...) {
    size_t used = strlen(dst);
    va_list args;
    va_start(args, format);
    vsnprintf(dst + used, capacity - used, format, args);
    va_end(args);
}

enum { FLOAT = 5126, UBYTE = 5121, SHORT = 5122, BYTE = 5120 };

/* Adds an accessor over `bytes` bytes of data; returns its index. `extra` is appended JSON members. */
static int add_raw(builder* b, const void* data, size_t bytes, int component, int normalized, const char* type,
                   unsigned count, int stride, const char* extra) {
    b->bin_size = (b->bin_size + 3u) & ~(size_t)3u;
    assert_true(b->bin_size + bytes <= sizeof b->bin);
    memcpy(b->bin + b->bin_size, data, bytes);
    const char* sep = b->count ? "," : "";
    append(b->views, sizeof b->views, "%s{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":%zu", sep, b->bin_size, bytes);
    if (stride) append(b->views, sizeof b->views, ",\"byteStride\":%d", stride);
    append(b->views, sizeof b->views, "}");
    append(b->accessors, sizeof b->accessors,
           "%s{\"bufferView\":%d,\"componentType\":%d,\"count\":%u,\"type\":\"%s\"%s%s%s}", sep, b->count, component,
           count, type, normalized ? ",\"normalized\":true" : "", extra && *extra ? "," : "", extra ? extra : "");
    b->bin_size += bytes;
    return b->count++;
}

static unsigned type_components(const char* type) {
    if (strcmp(type, "SCALAR") == 0) return 1;
    if (strcmp(type, "VEC2") == 0) return 2;
    if (strcmp(type, "VEC3") == 0) return 3;
    if (strcmp(type, "MAT3") == 0) return 9;
    if (strcmp(type, "MAT4") == 0) return 16;
    return 4;
}

/* Float accessor of `n` values; with `bounds`, exact min/max are written. */
static int add_floats_ex(builder* b, const char* type, const float* values, unsigned n, int bounds, int stride) {
    unsigned comps = type_components(type);
    char extra[2048] = "";
    if (bounds) {
        char mins[512] = "", maxs[512] = "";
        for (unsigned c = 0; c < comps; c++) {
            float lo = values[c], hi = values[c];
            for (unsigned i = c; i < n; i += comps) {
                if (values[i] < lo) lo = values[i];
                if (values[i] > hi) hi = values[i];
            }
            append(mins, sizeof mins, "%s%.9g", c ? "," : "", (double)lo);
            append(maxs, sizeof maxs, "%s%.9g", c ? "," : "", (double)hi);
        }
        snprintf(extra, sizeof extra, "\"min\":[%s],\"max\":[%s]", mins, maxs);
    }
    return add_raw(b, values, n * sizeof(float), FLOAT, 0, type, n / comps, stride, extra);
}

static int add_floats(builder* b, const char* type, const float* values, unsigned n, int bounds) {
    return add_floats_ex(b, type, values, n, bounds, 0);
}

static int add_times(builder* b, const float* times, unsigned n) { return add_floats(b, "SCALAR", times, n, 1); }

/* The whole document: asset, buffer, views, accessors (when there are any), then `rest`. */
static char* build(const builder* b, const char* rest) {
    const char* sep = rest && *rest ? "," : "";
    if (b->count == 0) return ts_format("{\"asset\":{\"version\":\"2.0\"}%s%s}", sep, rest ? rest : "");
    char* uri = ts_data_uri(b->bin, b->bin_size);
    char* json = ts_format("{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":%zu,\"uri\":\"%s\"}],"
                           "\"bufferViews\":[%s],\"accessors\":[%s]%s%s}",
                           b->bin_size, uri, b->views, b->accessors, sep, rest ? rest : "");
    free(uri);
    return json;
}

/* Loads without semantic checks, then runs ga_validate into *d. */
static ga_result validate_json(const char* json, ts_diags* d) {
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.skip_validation = 1;
    options.diagnostic = ts_collect;
    options.diagnostic_user = d;
    memset(d, 0, sizeof *d);
    ga_document* doc = NULL;
    ga_result r = ga_load_memory(&options, json, strlen(json), NULL, &doc);
    if (r != GA_SUCCESS) {
        printf("load failed (%s):\n%s\n", ga_result_string(r), json);
        ts_print(d);
        fail();
    }
    memset(d, 0, sizeof *d);
    r = ga_validate(doc, NULL, ts_collect, d);
    ga_document_free(doc);
    return r;
}

static void expect_at(const ts_diags* d, const char* code, const char* pointer) {
    if (ts_has_at(d, code, pointer)) return;
    printf("expected %s at '%s', got:\n", code, pointer);
    ts_print(d);
    fail();
}

static void expect_none(const ts_diags* d, const char* code) {
    if (!ts_has(d, code)) return;
    printf("unexpected %s:\n", code);
    ts_print(d);
    fail();
}

static void expect_clean(const ts_diags* d, ga_result r) {
    if (r == GA_SUCCESS && d->errors == 0) return;
    printf("expected no errors, got:\n");
    ts_print(d);
    fail();
}

/* One animation, one sampler (input, output, interpolation), one channel on node 0 / `path`. */
static char* one_channel(const builder* b, const char* nodes, int input, int output, const char* interpolation,
                         const char* target, const char* more) {
    char* rest =
        ts_format("\"nodes\":%s,\"animations\":[{\"samplers\":[{\"input\":%d,\"output\":%d,\"interpolation\":\"%s\"}],"
                  "\"channels\":[{\"sampler\":0,\"target\":%s}]}]%s%s",
                  nodes, input, output, interpolation, target, more && *more ? "," : "", more ? more : "");
    char* json = build(b, rest);
    free(rest);
    return json;
}

static const float times2[] = {0.0f, 1.0f};
static const float vec3x2[] = {0, 0, 0, 1, 2, 3};
static const float quat2[] = {0, 0, 0, 1, 0, 0, 0, 1};

/* ---- samplers ---------------------------------------------------------------------------------- */

static void test_valid_animation(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    int in = add_times(b, times2, 2), out = add_floats(b, "VEC3", vec3x2, 6, 0);
    char* json = one_channel(b, "[{}]", in, out, "LINEAR", "{\"node\":0,\"path\":\"translation\"}", NULL);
    ts_diags d;
    expect_clean(&d, validate_json(json, &d));
    free(json);
    free(b);
}

static void test_input_format(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    static const float t[] = {0, 0, 1, 1};
    int in = add_floats(b, "VEC2", t, 4, 1), out = add_floats(b, "VEC3", vec3x2, 6, 0);
    char* json = one_channel(b, "[{}]", in, out, "LINEAR", "{\"node\":0,\"path\":\"translation\"}", NULL);
    ts_diags d;
    assert_int_equal(validate_json(json, &d), GA_ERROR_INVALID_GLTF);
    expect_at(&d, "ANIMATION_SAMPLER_INPUT_ACCESSOR_INVALID_FORMAT", "/animations/0/samplers/0/input");
    free(json);
    free(b);
}

static void test_input_without_bounds(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    int in = add_floats(b, "SCALAR", times2, 2, 0), out = add_floats(b, "VEC3", vec3x2, 6, 0);
    char* json = one_channel(b, "[{}]", in, out, "LINEAR", "{\"node\":0,\"path\":\"translation\"}", NULL);
    ts_diags d;
    validate_json(json, &d);
    expect_at(&d, "ANIMATION_SAMPLER_INPUT_ACCESSOR_WITHOUT_BOUNDS", "/animations/0/samplers/0/input");
    free(json);
    free(b);
}

static void test_input_values(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    static const float t[] = {-1, 0, 0, 1, 1};
    static const float o[15] = {0};
    int in = add_times(b, t, 5), out = add_floats(b, "VEC3", o, 15, 0);
    char* json = one_channel(b, "[{}]", in, out, "LINEAR", "{\"node\":0,\"path\":\"translation\"}", NULL);
    ts_diags d;
    validate_json(json, &d);
    expect_at(&d, "ACCESSOR_ANIMATION_INPUT_NEGATIVE", "/animations/0/samplers/0/input");
    expect_at(&d, "ACCESSOR_ANIMATION_INPUT_NON_INCREASING", "/animations/0/samplers/0/input");
    size_t non_increasing = 0;
    for (size_t i = 0; i < d.count; i++)
        if (strcmp(d.items[i].code, "ACCESSOR_ANIMATION_INPUT_NON_INCREASING") == 0) non_increasing++;
    assert_int_equal(non_increasing, 3); /* indices 1, 2 and 4: the previous value starts at 0 */
    free(json);
    free(b);
}

/* The messages of `code`, in order, joined by '|'. */
static void messages_of(const ts_diags* d, const char* code, char* out, size_t size) {
    out[0] = 0;
    for (size_t i = 0; i < d->count && i < 256; i++)
        if (strcmp(d->items[i].code, code) == 0) append(out, size, "%s%s", out[0] ? "|" : "", d->items[i].message);
}

/* Longer key arrays (past the vector pre-checks' widths): each flaw is reported once, at its own
 * index, in order, and the clean keys around it are not. */
static void test_long_inputs_and_rotations(void** state) {
    (void)state;
    char got[2048];
    for (int cubic = 0; cubic <= 1; cubic++) {
        builder* b = calloc(1, sizeof *b);
        enum { KEYS = 21 };
        float t[KEYS], q[KEYS * 3 * 4];
        for (int i = 0; i < KEYS; i++) t[i] = 0.5f * (float)i;
        t[9] = t[8];
        t[17] = -1.0f;
        const int elements = cubic ? KEYS * 3 : KEYS;
        for (int e = 0; e < elements; e++) {
            const int tangent = cubic && e % 3 != 1;
            const float w = tangent ? 5.0f : 1.0f; /* tangents have no unit-length rule */
            q[e * 4] = q[e * 4 + 1] = q[e * 4 + 2] = 0.0f;
            q[e * 4 + 3] = w;
        }
        const int key6 = cubic ? 19 : 6, key13 = cubic ? 40 : 13, key19 = cubic ? 58 : 19; /* element indices */
        q[key6 * 4 + 3] = 2.0f;
        q[key13 * 4 + 3] = 1.007f; /* within the tolerance */
        q[key19 * 4 + 3] = 0.99f;
        int in = add_times(b, t, KEYS), out = add_floats(b, "VEC4", q, (unsigned)elements * 4u, 0);
        char* json = one_channel(b, "[{}]", in, out, cubic ? "CUBICSPLINE" : "LINEAR",
                                 "{\"node\":0,\"path\":\"rotation\"}", NULL);
        ts_diags* d = calloc(1, sizeof *d);
        assert_int_equal(validate_json(json, d), GA_ERROR_INVALID_GLTF);
        messages_of(d, "ACCESSOR_ANIMATION_INPUT_NON_INCREASING", got, sizeof got);
        assert_string_equal(got,
                            "Animation input accessor element at index 9 is less than or equal to previous: 4 <= 4.");
        messages_of(d, "ACCESSOR_ANIMATION_INPUT_NEGATIVE", got, sizeof got);
        assert_string_equal(got, "Animation input accessor element at index 17 is negative: -1.");
        messages_of(d, "ACCESSOR_ANIMATION_SAMPLER_OUTPUT_NON_NORMALIZED_QUATERNION", got, sizeof got);
        char want[512];
        snprintf(want, sizeof want,
                 "Animation sampler output accessor element at indices %d..%d is not of unit length: 2.|"
                 "Animation sampler output accessor element at indices %d..%d is not of unit length: %.9g.",
                 key6 * 4, key6 * 4 + 3, key19 * 4, key19 * 4 + 3, (double)0.99f);
        assert_string_equal(got, want);
        free(d);
        free(json);
        free(b);
    }
}

static void test_sampler_bytestride(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    int in = add_floats_ex(b, "SCALAR", times2, 2, 1, 4), out = add_floats_ex(b, "VEC3", vec3x2, 6, 0, 12);
    char* json = one_channel(b, "[{}]", in, out, "LINEAR", "{\"node\":0,\"path\":\"translation\"}", NULL);
    ts_diags d;
    validate_json(json, &d);
    expect_at(&d, "ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE", "/animations/0/samplers/0/input");
    expect_at(&d, "ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE", "/animations/0/samplers/0/output");
    free(json);
    free(b);
}

static void test_cubic_too_few(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    static const float t[] = {0};
    static const float o[9] = {0};
    int in = add_times(b, t, 1), out = add_floats(b, "VEC3", o, 9, 0);
    char* json = one_channel(b, "[{}]", in, out, "CUBICSPLINE", "{\"node\":0,\"path\":\"translation\"}", NULL);
    ts_diags d;
    validate_json(json, &d);
    expect_at(&d, "ANIMATION_SAMPLER_INPUT_ACCESSOR_TOO_FEW_ELEMENTS", "/animations/0/samplers/0/input");
    expect_none(&d, "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT");
    free(json);
    free(b);
}

static void test_output_count(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    static const float o[9] = {0};
    int in = add_times(b, times2, 2), out = add_floats(b, "VEC3", o, 9, 0);
    char* json = one_channel(b, "[{}]", in, out, "LINEAR", "{\"node\":0,\"path\":\"translation\"}", NULL);
    ts_diags d;
    validate_json(json, &d);
    expect_at(&d, "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT", "/animations/0/channels/0/sampler");
    free(json);
    json = one_channel(b, "[{}]", in, out, "CUBICSPLINE", "{\"node\":0,\"path\":\"translation\"}", NULL);
    validate_json(json, &d);
    expect_at(&d, "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT", "/animations/0/channels/0/sampler");
    free(json);
    free(b);
}

static void test_output_format(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    int in = add_times(b, times2, 2), out = add_floats(b, "VEC4", quat2, 8, 0);
    char* json = one_channel(b, "[{}]", in, out, "LINEAR", "{\"node\":0,\"path\":\"scale\"}", NULL);
    ts_diags d;
    validate_json(json, &d);
    expect_at(&d, "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_FORMAT", "/animations/0/channels/0/sampler");
    free(json);
    /* normalized int16 rotation is valid; normalized int16 translation is not (R11/R12) */
    static const short q16[] = {0, 0, 0, 32767, 0, 0, 0, 32767};
    static const short t16[] = {0, 0, 0, 100, 100, 100};
    int rot = add_raw(b, q16, sizeof q16, SHORT, 1, "VEC4", 2, 0, NULL);
    int tra = add_raw(b, t16, sizeof t16, SHORT, 1, "VEC3", 2, 0, NULL);
    json = one_channel(b, "[{}]", in, rot, "LINEAR", "{\"node\":0,\"path\":\"rotation\"}", NULL);
    validate_json(json, &d);
    expect_none(&d, "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_FORMAT");
    expect_none(&d, "ACCESSOR_ANIMATION_SAMPLER_OUTPUT_NON_NORMALIZED_QUATERNION");
    free(json);
    json = one_channel(b, "[{}]", in, tra, "LINEAR", "{\"node\":0,\"path\":\"translation\"}", NULL);
    validate_json(json, &d);
    expect_at(&d, "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_FORMAT", "/animations/0/channels/0/sampler");
    free(json);
    free(b);
}

static void test_non_unit_quaternion(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    static const float q[] = {0, 0, 0, 1, 0, 0, 0, 0.5f};
    int in = add_times(b, times2, 2), out = add_floats(b, "VEC4", q, 8, 0);
    char* json = one_channel(b, "[{}]", in, out, "LINEAR", "{\"node\":0,\"path\":\"rotation\"}", NULL);
    ts_diags d;
    validate_json(json, &d);
    expect_at(&d, "ACCESSOR_ANIMATION_SAMPLER_OUTPUT_NON_NORMALIZED_QUATERNION", "/animations/0/channels/0/sampler");
    int found = 0;
    for (size_t i = 0; i < d.count; i++) found |= strstr(d.items[i].message, "indices 4..7") != NULL;
    assert_true(found);
    free(json);
    free(b);
}

static void test_non_unit_cubic_tangents_ignored(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    /* in-tangent, value, out-tangent per key: tangents are not unit and must be ignored */
    static const float q[] = {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0};
    int in = add_times(b, times2, 2), out = add_floats(b, "VEC4", q, 24, 0);
    char* json = one_channel(b, "[{}]", in, out, "CUBICSPLINE", "{\"node\":0,\"path\":\"rotation\"}", NULL);
    ts_diags d;
    expect_clean(&d, validate_json(json, &d));
    free(json);
    free(b);
}

/* ---- channels ---------------------------------------------------------------------------------- */

static void test_duplicate_targets(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    int in = add_times(b, times2, 2), out = add_floats(b, "VEC3", vec3x2, 6, 0);
    char* rest =
        ts_format("\"nodes\":[{},{}],\"animations\":[{\"samplers\":[{\"input\":%d,\"output\":%d}],\"channels\":["
                  "{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"translation\"}},"
                  "{\"sampler\":0,\"target\":{\"node\":1,\"path\":\"translation\"}},"
                  "{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"translation\"}}]},"
                  "{\"samplers\":[{\"input\":%d,\"output\":%d}],\"channels\":["
                  "{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"translation\"}}]}]",
                  in, out, in, out);
    char* json = build(b, rest);
    ts_diags d;
    validate_json(json, &d);
    expect_at(&d, "ANIMATION_DUPLICATE_TARGETS", "/animations/0/channels/0/target");
    assert_int_equal(d.errors, 1); /* the second animation is independent */
    free(rest);
    free(json);
    free(b);
}

static void test_target_node_matrix(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    int in = add_times(b, times2, 2), out = add_floats(b, "VEC3", vec3x2, 6, 0);
    char* json = one_channel(b, "[{\"matrix\":[2,0,0,0,0,2,0,0,0,0,2,0,0,0,0,1]}]", in, out, "LINEAR",
                             "{\"node\":0,\"path\":\"translation\"}", NULL);
    ts_diags d;
    validate_json(json, &d);
    expect_at(&d, "ANIMATION_CHANNEL_TARGET_NODE_MATRIX", "/animations/0/channels/0/target");
    free(json);
    free(b);
}

static void test_weights_without_morphs(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    int in = add_times(b, times2, 2), out = add_floats(b, "SCALAR", times2, 2, 0);
    char* json = one_channel(b, "[{}]", in, out, "LINEAR", "{\"node\":0,\"path\":\"weights\"}", NULL);
    ts_diags d;
    validate_json(json, &d);
    expect_at(&d, "ANIMATION_CHANNEL_TARGET_NODE_WEIGHTS_NO_MORPHS", "/animations/0/channels/0/target");
    free(json);
    free(b);
}

/* A mesh with `targets` morph targets (position accessors); returns the "meshes" member. */
static char* morph_mesh(builder* b, int targets, const char* mesh_extra) {
    static const float p[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    int pos = add_floats(b, "VEC3", p, 9, 1);
    char list[512] = "";
    for (int i = 0; i < targets; i++) {
        int t = add_floats(b, "VEC3", p, 9, 1);
        append(list, sizeof list, "%s{\"POSITION\":%d}", i ? "," : "", t);
    }
    return ts_format("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":%d},\"targets\":[%s]}]%s%s}]", pos,
                     list, mesh_extra ? "," : "", mesh_extra ? mesh_extra : "");
}

static void test_weights_output_count(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    static const float w[] = {0, 1, 1, 0};
    int in = add_times(b, times2, 2), out = add_floats(b, "SCALAR", w, 4, 0), bad = add_floats(b, "SCALAR", w, 3, 0);
    char* mesh = morph_mesh(b, 2, NULL);
    char* json = one_channel(b, "[{\"mesh\":0}]", in, out, "LINEAR", "{\"node\":0,\"path\":\"weights\"}", mesh);
    ts_diags d;
    expect_clean(&d, validate_json(json, &d));
    free(json);
    json = one_channel(b, "[{\"mesh\":0}]", in, bad, "LINEAR", "{\"node\":0,\"path\":\"weights\"}", mesh);
    validate_json(json, &d);
    expect_at(&d, "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT", "/animations/0/channels/0/sampler");
    free(json);
    free(mesh);
    free(b);
}

/* ---- nodes and meshes -------------------------------------------------------------------------- */

static void test_node_rotation_non_unit(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    char* json = build(b, "\"nodes\":[{\"rotation\":[0,0,0,0.5]},{\"rotation\":[0,0,0.70710678,0.70710678]}]");
    ts_diags d;
    validate_json(json, &d);
    expect_at(&d, "ROTATION_NON_UNIT", "/nodes/0/rotation");
    assert_int_equal(d.errors, 1);
    free(json);
    free(b);
}

static void test_node_matrix(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    char* json = build(b, "\"nodes\":[{\"matrix\":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1]},"
                          "{\"matrix\":[1,0,0,0,1,1,0,0,0,0,1,0,0,0,0,1]},"
                          "{\"matrix\":[0,1,0,0,-2,0,0,0,0,0,3,0,5,6,7,1]},"
                          "{\"matrix\":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,2]}]");
    ts_diags d;
    validate_json(json, &d);
    expect_at(&d, "NODE_MATRIX_DEFAULT", "/nodes/0/matrix");
    expect_at(&d, "NODE_MATRIX_NON_TRS", "/nodes/1/matrix");
    expect_at(&d, "NODE_MATRIX_NON_TRS", "/nodes/3/matrix");
    assert_false(ts_has_at(&d, "NODE_MATRIX_NON_TRS", "/nodes/2/matrix"));
    free(json);
    free(b);
}

static void test_weights_counts(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    char* mesh = morph_mesh(b, 1, "\"weights\":[0.5,0.5]");
    char* rest = ts_format("\"nodes\":[{\"mesh\":0,\"weights\":[1,0]},{\"mesh\":0,\"weights\":[1]}],%s", mesh);
    char* json = build(b, rest);
    ts_diags d;
    validate_json(json, &d);
    expect_at(&d, "MESH_INVALID_WEIGHTS_COUNT", "/meshes/0/weights");
    expect_at(&d, "NODE_WEIGHTS_INVALID", "/nodes/0/weights");
    assert_false(ts_has_at(&d, "NODE_WEIGHTS_INVALID", "/nodes/1/weights"));
    expect_at(&d, "UNUSED_MESH_WEIGHTS", "/meshes/0/weights");
    free(rest);
    free(json);
    free(mesh);
    free(b);
}

/* ---- skins ------------------------------------------------------------------------------------- */

/* A skinned mesh (POSITION, JOINTS_0, WEIGHTS_0 over 3 vertices); returns the "meshes" member.
 * Mesh 1 has no joints. */
static char* skinned_meshes(builder* b) {
    static const float p[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    static const unsigned char j[12] = {0};
    static const float w[] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    int pos = add_floats(b, "VEC3", p, 9, 1);
    int joints = add_raw(b, j, sizeof j, UBYTE, 0, "VEC4", 3, 0, NULL);
    int weights = add_floats(b, "VEC4", w, 12, 0);
    return ts_format(
        "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":%d,\"JOINTS_0\":%d,\"WEIGHTS_0\":%d}}]},"
        "{\"primitives\":[{\"attributes\":{\"POSITION\":%d}}]}]",
        pos, joints, weights, pos);
}

static void expect_skin_doc(builder* b, const char* nodes, const char* skins, const char* more, ts_diags* d) {
    char* meshes = skinned_meshes(b);
    char* rest = ts_format("\"nodes\":%s,%s,\"skins\":%s%s%s", nodes, meshes, skins, more ? "," : "", more ? more : "");
    char* json = build(b, rest);
    validate_json(json, d);
    free(json);
    free(rest);
    free(meshes);
}

static void test_skinned_mesh_nodes(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    ts_diags d;
    expect_skin_doc(b,
                    "[{\"mesh\":0,\"skin\":0,\"translation\":[1,0,0]},{\"mesh\":1,\"skin\":0},{\"mesh\":0},"
                    "{\"children\":[4],\"scale\":[2,2,2]},{\"mesh\":0,\"skin\":0},{}]",
                    "[{\"joints\":[5]}]", NULL, &d);
    expect_at(&d, "NODE_SKINNED_MESH_LOCAL_TRANSFORMS", "/nodes/0");
    expect_at(&d, "NODE_SKIN_WITH_NON_SKINNED_MESH", "/nodes/1");
    expect_at(&d, "NODE_SKINNED_MESH_WITHOUT_SKIN", "/nodes/2");
    expect_at(&d, "NODE_SKINNED_MESH_PARENT_TRANSFORMS", "/nodes/4");
    expect_at(&d, "NODE_SKINNED_MESH_NON_ROOT", "/nodes/4");
    assert_false(ts_has_at(&d, "NODE_SKINNED_MESH_LOCAL_TRANSFORMS", "/nodes/4"));
    free(b);
}

static void test_animated_skinned_node(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    int in = add_times(b, times2, 2), out = add_floats(b, "VEC3", vec3x2, 6, 0);
    char* more = ts_format("\"animations\":[{\"samplers\":[{\"input\":%d,\"output\":%d}],"
                           "\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"translation\"}}]}]",
                           in, out);
    ts_diags d;
    expect_skin_doc(b, "[{\"mesh\":0,\"skin\":0},{}]", "[{\"joints\":[1]}]", more, &d);
    expect_at(&d, "ANIMATION_CHANNEL_TARGET_NODE_SKIN", "/animations/0/channels/0/target/path");
    free(more);
    free(b);
}

static void test_skin_ibm(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    float ibm[32] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    int good = add_floats(b, "MAT4", ibm, 32, 0);
    ibm[16 + 3] = 5.0f;
    int bad_row = add_floats(b, "MAT4", ibm, 32, 0);
    int mat3 = add_floats(b, "MAT3", ibm, 18, 0);
    ts_diags d;
    char skins[512];
    snprintf(skins, sizeof skins,
             "[{\"joints\":[1,2],\"inverseBindMatrices\":%d},{\"joints\":[1,2],\"inverseBindMatrices\":%d},"
             "{\"joints\":[1,2],\"inverseBindMatrices\":%d},{\"joints\":[1],\"inverseBindMatrices\":%d}]",
             good, bad_row, mat3, good);
    expect_skin_doc(b, "[{\"mesh\":0,\"skin\":0},{\"children\":[2]},{}]", skins, NULL, &d);
    assert_false(ts_has_at(&d, "ACCESSOR_INVALID_IBM", "/skins/0/inverseBindMatrices"));
    expect_at(&d, "ACCESSOR_INVALID_IBM", "/skins/1/inverseBindMatrices");
    expect_at(&d, "SKIN_IBM_INVALID_FORMAT", "/skins/2/inverseBindMatrices");
    expect_at(&d, "INVALID_IBM_ACCESSOR_COUNT", "/skins/3/inverseBindMatrices");
    int found = 0;
    for (size_t i = 0; i < d.count; i++) found |= strstr(d.items[i].message, "index 19 (component index 3)") != NULL;
    assert_true(found);
    free(b);
}

static void test_skin_roots(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    ts_diags d;
    /* node 1 -> 2 -> {3, 4}; node 5 alone */
    expect_skin_doc(b, "[{\"mesh\":0,\"skin\":0},{\"children\":[2]},{\"children\":[3,4]},{},{},{}]",
                    "[{\"joints\":[3,4],\"skeleton\":1},{\"joints\":[3,4],\"skeleton\":3},{\"joints\":[3,5]},"
                    "{\"joints\":[2,3,4],\"skeleton\":2}]",
                    NULL, &d);
    assert_false(ts_has_at(&d, "SKIN_SKELETON_INVALID", "/skins/0/skeleton"));
    expect_at(&d, "SKIN_SKELETON_INVALID", "/skins/1/skeleton");
    expect_at(&d, "SKIN_NO_COMMON_ROOT", "/skins/2/joints");
    assert_false(ts_has_at(&d, "SKIN_NO_COMMON_ROOT", "/skins/0/joints"));
    assert_false(ts_has_at(&d, "SKIN_NO_COMMON_ROOT", "/skins/3/joints"));
    assert_false(ts_has_at(&d, "SKIN_SKELETON_INVALID", "/skins/3/skeleton"));
    free(b);
}

static void test_skin_no_scene(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    ts_diags d;
    expect_skin_doc(b, "[{\"mesh\":0,\"skin\":0},{\"children\":[2]},{}]", "[{\"joints\":[2]}]",
                    "\"scenes\":[{\"nodes\":[0]},{\"nodes\":[0,1]}]", &d);
    expect_at(&d, "NODE_SKIN_NO_SCENE", "/nodes/0");
    ts_diags ok;
    expect_skin_doc(b, "[{\"mesh\":0,\"skin\":0},{\"children\":[2]},{}]", "[{\"joints\":[2]}]",
                    "\"scenes\":[{\"nodes\":[0,1]}]", &ok);
    expect_none(&ok, "NODE_SKIN_NO_SCENE");
    free(b);
}

/* ---- KHR_animation_pointer --------------------------------------------------------------------- */

static char* pointer_doc(builder* b, const char* nodes, const char* channels, int in, int out, const char* more) {
    char* rest = ts_format("\"extensionsUsed\":[\"KHR_animation_pointer\"],\"nodes\":%s,"
                           "\"animations\":[{\"samplers\":[{\"input\":%d,\"output\":%d}],\"channels\":[%s]}]%s%s",
                           nodes, in, out, channels, more ? "," : "", more ? more : "");
    char* json = build(b, rest);
    free(rest);
    return json;
}

#define PTR_CHANNEL(p)                                                                                                 \
    "{\"sampler\":0,\"target\":{\"path\":\"pointer\",\"extensions\":{\"KHR_animation_pointer\":{\"pointer\":\"" p      \
    "\"}}}}"
#define PTR_AT(c) "/animations/0/channels/" #c "/target/extensions/KHR_animation_pointer/pointer"

static void test_pointer_valid(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    int in = add_times(b, times2, 2), out = add_floats(b, "VEC3", vec3x2, 6, 0);
    char* json = pointer_doc(b, "[{},{\"matrix\":[2,0,0,0,0,2,0,0,0,0,2,0,0,0,0,1]}]",
                             PTR_CHANNEL("/nodes/0/translation") "," PTR_CHANNEL(
                                 "/nodes/1/translation") "," PTR_CHANNEL("/materials/0/emissiveFactor"),
                             in, out, "\"materials\":[{}]");
    ts_diags d;
    expect_clean(&d, validate_json(json, &d));
    free(json);
    free(b);
}

static void test_pointer_shape(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    int in = add_times(b, times2, 2), out = add_floats(b, "VEC3", vec3x2, 6, 0);
    char* json = pointer_doc(b, "[{}]",
                             "{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"pointer\",\"extensions\":"
                             "{\"KHR_animation_pointer\":{\"pointer\":\"/nodes/0/translation\"}}}}," PTR_CHANNEL(
                                 "nodes/0/translation") "," PTR_CHANNEL("/nodes/~2/scale"),
                             in, out, NULL);
    ts_diags d;
    validate_json(json, &d);
    expect_at(&d, "KHR_ANIMATION_POINTER_ANIMATION_CHANNEL_TARGET_NODE",
              "/animations/0/channels/0/target/extensions/KHR_animation_pointer");
    expect_at(&d, "PATTERN_MISMATCH", PTR_AT(1));
    expect_at(&d, "PATTERN_MISMATCH", PTR_AT(2));
    free(json);
    free(b);
}

static void test_pointer_unresolved(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    int in = add_times(b, times2, 2), out = add_floats(b, "VEC3", vec3x2, 6, 0);
    char* mesh = morph_mesh(b, 2, NULL);
    char* json = pointer_doc(
        b, "[{\"mesh\":0},{\"matrix\":[2,0,0,0,0,2,0,0,0,0,2,0,0,0,0,1]}]",
        PTR_CHANNEL("/nodes/7/translation") "," PTR_CHANNEL("/nodes/0/matrix") "," PTR_CHANNEL(
            "/nodes/0/"
            "weights/2") "," PTR_CHANNEL("/nodes/1/scale") "," PTR_CHANNEL("/meshes/0/name") "," PTR_CHANNEL("/nodes/"
                                                                                                             "01/"
                                                                                                             "translati"
                                                                                                             "on"),
        in, out, mesh);
    ts_diags d;
    validate_json(json, &d);
    expect_at(&d, "KHR_ANIMATION_POINTER_UNRESOLVED_TARGET", PTR_AT(0));
    expect_at(&d, "KHR_ANIMATION_POINTER_UNRESOLVED_TARGET", PTR_AT(1));
    expect_at(&d, "KHR_ANIMATION_POINTER_UNRESOLVED_TARGET", PTR_AT(2));
    expect_at(&d, "ANIMATION_CHANNEL_TARGET_NODE_MATRIX", PTR_AT(3));
    expect_at(&d, "KHR_ANIMATION_POINTER_UNRESOLVED_TARGET", PTR_AT(4));
    expect_at(&d, "KHR_ANIMATION_POINTER_UNRESOLVED_TARGET", PTR_AT(5));
    free(json);
    free(mesh);
    free(b);
}

static void test_pointer_duplicates(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    static const float w[] = {0, 1, 1, 0};
    int in = add_times(b, times2, 2), out = add_floats(b, "VEC3", vec3x2, 6, 0);
    int wout = add_floats(b, "SCALAR", w, 4, 0), one = add_floats(b, "SCALAR", times2, 2, 0);
    char* mesh = morph_mesh(b, 2, NULL);
    char* rest = ts_format(
        "\"extensionsUsed\":[\"KHR_animation_pointer\"],\"nodes\":[{\"mesh\":0},{\"mesh\":0}],%s,\"animations\":["
        "{\"samplers\":[{\"input\":%d,\"output\":%d}],\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":"
        "\"translation\"}}," PTR_CHANNEL(
            "/nodes/0/translation") "]},"
                                    "{\"samplers\":[{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d}],"
                                    "\"channels\":["
                                    "{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"weights\"}},{\"sampler\":1,"
                                    "\"target\":{\"path\":\"pointer\","
                                    "\"extensions\":{\"KHR_animation_pointer\":{\"pointer\":\"/nodes/0/weights/1\"}}}},"
                                    "{\"sampler\":1,\"target\":{\"path\":\"pointer\",\"extensions\":{\"KHR_animation_"
                                    "pointer\":{\"pointer\":\"/nodes/1/weights/1\"}}}},"
                                    "{\"sampler\":1,\"target\":{\"path\":\"pointer\",\"extensions\":{\"KHR_animation_"
                                    "pointer\":{\"pointer\":\"/nodes/1/weights/1\"}}}},"
                                    "{\"sampler\":1,\"target\":{\"path\":\"pointer\",\"extensions\":{\"KHR_animation_"
                                    "pointer\":{\"pointer\":\"/meshes/0/weights/0\"}}}},"
                                    "{\"sampler\":0,\"target\":{\"path\":\"pointer\",\"extensions\":{\"KHR_animation_"
                                    "pointer\":{\"pointer\":\"/meshes/0/weights\"}}}}]}]",
        mesh, in, out, in, wout, in, one);
    char* json = build(b, rest);
    ts_diags d;
    validate_json(json, &d);
    expect_at(&d, "ANIMATION_DUPLICATE_TARGETS", "/animations/0/channels/0/target");
    expect_at(&d, "ANIMATION_DUPLICATE_TARGETS", "/animations/1/channels/0/target");
    expect_at(&d, "ANIMATION_DUPLICATE_TARGETS", "/animations/1/channels/2/target");
    /* mesh weights are not in the glTF Object Model: no target, hence no duplicate */
    expect_at(&d, "KHR_ANIMATION_POINTER_UNRESOLVED_TARGET",
              "/animations/1/channels/4/target/extensions/KHR_animation_pointer/pointer");
    expect_at(&d, "KHR_ANIMATION_POINTER_UNRESOLVED_TARGET",
              "/animations/1/channels/5/target/extensions/KHR_animation_pointer/pointer");
    assert_int_equal(d.errors, 5);
    free(rest);
    free(json);
    free(mesh);
    free(b);
}

static void test_pointer_output(void** state) {
    (void)state;
    builder* b = calloc(1, sizeof *b);
    static const float q[] = {0, 0, 0, 1, 0, 0, 0, 0.5f};
    static const float w[] = {0, 1, 1};
    int in = add_times(b, times2, 2), out = add_floats(b, "VEC3", vec3x2, 6, 0);
    int quat = add_floats(b, "VEC4", q, 8, 0), wrong = add_floats(b, "SCALAR", w, 3, 0);
    char* mesh = morph_mesh(b, 2, NULL);
    char* rest =
        ts_format("\"extensionsUsed\":[\"KHR_animation_pointer\"],\"nodes\":[{\"mesh\":0}],%s,\"animations\":["
                  "{\"samplers\":[{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%"
                  "d}],\"channels\":[" PTR_CHANNEL(
                      "/nodes/0/rotation") ","
                                           "{\"sampler\":1,\"target\":{\"path\":\"pointer\",\"extensions\":{\"KHR_"
                                           "animation_pointer\":{\"pointer\":\"/nodes/0/scale\"}}}},"
                                           "{\"sampler\":2,\"target\":{\"path\":\"pointer\",\"extensions\":{\"KHR_"
                                           "animation_pointer\":{\"pointer\":\"/nodes/0/weights\"}}}}]}]",
                  mesh, in, out, in, quat, in, wrong);
    char* json = build(b, rest);
    ts_diags d;
    validate_json(json, &d);
    expect_at(&d, "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_FORMAT", "/animations/0/channels/0/sampler");
    expect_at(&d, "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_FORMAT", "/animations/0/channels/1/sampler");
    expect_at(&d, "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT", "/animations/0/channels/2/sampler");
    free(json);
    free(rest);
    free(mesh);
    free(b);
}

/* ---- scale: 30,000 channels -------------------------------------------------------------------- */

static void test_many_channels(void** state) {
    (void)state;
    enum { N = 30000 };
    builder* b = calloc(1, sizeof *b);
    int in = add_times(b, times2, 2), out = add_floats(b, "VEC3", vec3x2, 6, 0);
    size_t capacity = (size_t)N * 80 + 4096;
    char* rest = malloc(capacity);
    assert_non_null(rest);
    size_t n = (size_t)snprintf(rest, capacity, "\"nodes\":[");
    for (int i = 0; i < N; i++) n += (size_t)snprintf(rest + n, capacity - n, "%s{}", i ? "," : "");
    n += (size_t)snprintf(rest + n, capacity - n,
                          "],\"animations\":[{\"samplers\":[{\"input\":%d,\"output\":%d}],\"channels\":[", in, out);
    for (int i = 0; i < N; i++)
        n += (size_t)snprintf(rest + n, capacity - n,
                              "%s{\"sampler\":0,\"target\":{\"node\":%d,\"path\":\"translation\"}}", i ? "," : "",
                              i == N - 1 ? 0 : i);
    snprintf(rest + n, capacity - n, "]}]");
    char* json = build(b, rest);
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.skip_validation = 1;
    ga_document* doc = NULL;
    assert_int_equal(ga_load_memory(&options, json, strlen(json), NULL, &doc), GA_SUCCESS);
    ts_diags d;
    memset(&d, 0, sizeof d);
    clock_t start = clock();
    assert_int_equal(ga_validate(doc, NULL, ts_collect, &d), GA_ERROR_INVALID_GLTF);
    double ms = 1000.0 * (double)(clock() - start) / CLOCKS_PER_SEC;
    printf("ga_validate on %d channels: %.2f ms (informational)\n", N, ms);
    assert_int_equal(d.errors, 1);
    expect_at(&d, "ANIMATION_DUPLICATE_TARGETS", "/animations/0/channels/0/target");
    ga_document_free(doc);
    free(json);
    free(rest);
    free(b);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_valid_animation),
        cmocka_unit_test(test_input_format),
        cmocka_unit_test(test_input_without_bounds),
        cmocka_unit_test(test_input_values),
        cmocka_unit_test(test_long_inputs_and_rotations),
        cmocka_unit_test(test_sampler_bytestride),
        cmocka_unit_test(test_cubic_too_few),
        cmocka_unit_test(test_output_count),
        cmocka_unit_test(test_output_format),
        cmocka_unit_test(test_non_unit_quaternion),
        cmocka_unit_test(test_non_unit_cubic_tangents_ignored),
        cmocka_unit_test(test_duplicate_targets),
        cmocka_unit_test(test_target_node_matrix),
        cmocka_unit_test(test_weights_without_morphs),
        cmocka_unit_test(test_weights_output_count),
        cmocka_unit_test(test_node_rotation_non_unit),
        cmocka_unit_test(test_node_matrix),
        cmocka_unit_test(test_weights_counts),
        cmocka_unit_test(test_skinned_mesh_nodes),
        cmocka_unit_test(test_animated_skinned_node),
        cmocka_unit_test(test_skin_ibm),
        cmocka_unit_test(test_skin_roots),
        cmocka_unit_test(test_skin_no_scene),
        cmocka_unit_test(test_pointer_valid),
        cmocka_unit_test(test_pointer_shape),
        cmocka_unit_test(test_pointer_unresolved),
        cmocka_unit_test(test_pointer_duplicates),
        cmocka_unit_test(test_pointer_output),
        cmocka_unit_test(test_many_channels),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
