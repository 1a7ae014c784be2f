/* Unit tests of the mesh checks (src/validate_mesh.c): morph targets, POSITION bounds, bufferView
 * usage and the JOINTS_n / WEIGHTS_n influence data. Each test builds a small document (JSON plus a
 * data: URI buffer), loads it with skip_validation = 1 and runs ga_validate, asserting code and JSON
 * pointer. The last tests check the load policy (vertex-data errors do not fail ga_load_*) and the
 * count on the corpus CesiumMan against the Khronos validator's 210. */
#include "test_support.h"

#include "core/internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* ---- document builder: one buffer, one bufferView per accessor unless told otherwise ----------- */

typedef struct doc_builder {
    unsigned char* bin;
    size_t bin_size, bin_capacity;
    char views[8192];
    char accessors[8192];
    int view_count, accessor_count;
} doc_builder;

static void append(char* dst, size_t capacity, const char* format, ...) {
    size_t used = strlen(dst);
    va_list args;
    va_start(args, format);
    vsnprintf(dst + used, capacity - used, format, args);
    va_end(args);
}

enum { FLOAT = 5126, UBYTE = 5121, USHORT = 5123, UINT = 5125 };

static doc_builder* builder_new(void) {
    doc_builder* b = calloc(1, sizeof *b);
    assert_non_null(b);
    return b;
}

static void builder_free(doc_builder* b) {
    free(b->bin);
    free(b);
}

/* Adds a bufferView over a copy of `data`; `extra` is appended JSON members ("target":34963). */
static int add_view(doc_builder* b, const void* data, size_t bytes, const char* extra) {
    b->bin_size = (b->bin_size + 3u) & ~(size_t)3u;
    if (b->bin_size + bytes > b->bin_capacity) {
        b->bin_capacity = (b->bin_size + bytes) * 2;
        b->bin = realloc(b->bin, b->bin_capacity);
        assert_non_null(b->bin);
    }
    memset(b->bin + b->bin_size, 0, b->bin_capacity - b->bin_size);
    memcpy(b->bin + b->bin_size, data, bytes);
    append(b->views, sizeof b->views, "%s{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":%zu%s%s}",
           b->view_count ? "," : "", b->bin_size, bytes, extra && *extra ? "," : "", extra ? extra : "");
    b->bin_size += bytes;
    return b->view_count++;
}

/* Adds an accessor; view -1 = none. `extra` is appended JSON members. */
static int add_accessor(doc_builder* b, int view, int component, int normalized, const char* type, unsigned count,
                        const char* extra) {
    char view_member[32] = "";
    if (view >= 0) snprintf(view_member, sizeof view_member, "\"bufferView\":%d,", view);
    append(b->accessors, sizeof b->accessors, "%s{%s\"componentType\":%d,\"count\":%u,\"type\":\"%s\"%s%s%s}",
           b->accessor_count ? "," : "", view_member, component, count, type, normalized ? ",\"normalized\":true" : "",
           extra && *extra ? "," : "", extra ? extra : "");
    return b->accessor_count++;
}

/* A VEC3 float POSITION accessor of `count` zero vertices, with or without min/max. */
static int add_positions(doc_builder* b, unsigned count, int bounds) {
    float* zeros = calloc(count * 3u, sizeof(float));
    assert_non_null(zeros);
    int view = add_view(b, zeros, count * 3u * sizeof(float), NULL);
    free(zeros);
    return add_accessor(b, view, FLOAT, 0, "VEC3", count, bounds ? "\"min\":[0,0,0],\"max\":[0,0,0]" : NULL);
}

static int add_joints_u8(doc_builder* b, const unsigned char* joints, unsigned vertices) {
    int view = add_view(b, joints, vertices * 4u, NULL);
    return add_accessor(b, view, UBYTE, 0, "VEC4", vertices, NULL);
}

static int add_weights_f32(doc_builder* b, const float* weights, unsigned vertices) {
    int view = add_view(b, weights, vertices * 4u * sizeof(float), NULL);
    return add_accessor(b, view, FLOAT, 0, "VEC4", vertices, NULL);
}

/* The whole document: asset, buffer, views, accessors, then `rest` (more top-level members). */
static char* build(const doc_builder* b, const char* rest) {
    char* uri = ts_data_uri(b->bin ? b->bin : (const unsigned char*)"", b->bin_size);
    assert_non_null(uri);
    char* json = ts_format("{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":%zu,\"uri\":\"%s\"}],"
                           "\"bufferViews\":[%s],\"accessors\":[%s],%s}",
                           b->bin_size, uri, b->views, b->accessors, rest);
    free(uri);
    assert_non_null(json);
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
        printf("load failed (%s):\n", ga_result_string(r));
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

static int count_code(const ts_diags* d, const char* code) {
    int n = 0;
    for (size_t i = 0; i < d->count; i++) n += strcmp(d->items[i].code, code) == 0;
    return n;
}

static const char* message_of(const ts_diags* d, const char* code) {
    for (size_t i = 0; i < d->count; i++)
        if (strcmp(d->items[i].code, code) == 0) return d->items[i].message;
    return "";
}

/* Asserts that some `code` diagnostic's message contains `text`. */
static void expect_message(const ts_diags* d, const char* code, const char* text) {
    for (size_t i = 0; i < d->count; i++)
        if (strcmp(d->items[i].code, code) == 0 && strstr(d->items[i].message, text)) return;
    printf("expected %s with '%s', got:\n", code, text);
    ts_print(d);
    fail();
}

static int severity_of(const ts_diags* d, const char* code) {
    for (size_t i = 0; i < d->count; i++)
        if (strcmp(d->items[i].code, code) == 0) return d->items[i].severity;
    return -1;
}

/* ---- morph targets and POSITION bounds --------------------------------------------------------- */

/* A mesh whose primitive has `attributes` and one morph target `target` (JSON objects). */
static char* morph_doc(const doc_builder* b, const char* attributes, const char* target) {
    char* rest = ts_format("\"meshes\":[{\"primitives\":[{\"attributes\":%s,\"targets\":[%s]}]}]", attributes, target);
    char* json = build(b, rest);
    free(rest);
    return json;
}

static void test_morph_no_base_accessor(void** state) {
    (void)state;
    doc_builder* b = builder_new();
    int position = add_positions(b, 3, 1), normal = add_positions(b, 3, 0);
    char attributes[64], target[64];
    snprintf(attributes, sizeof attributes, "{\"POSITION\":%d}", position);
    snprintf(target, sizeof target, "{\"NORMAL\":%d}", normal);
    char* json = morph_doc(b, attributes, target);
    ts_diags d;
    assert_int_equal(validate_json(json, &d), GA_ERROR_INVALID_GLTF);
    expect_at(&d, "MESH_PRIMITIVE_MORPH_TARGET_NO_BASE_ACCESSOR", "/meshes/0/primitives/0/targets/0/NORMAL");
    free(json);
    builder_free(b);
}

static void test_morph_invalid_attribute_count(void** state) {
    (void)state;
    doc_builder* b = builder_new();
    int position = add_positions(b, 3, 1), moved = add_positions(b, 2, 1);
    char attributes[64], target[64];
    snprintf(attributes, sizeof attributes, "{\"POSITION\":%d}", position);
    snprintf(target, sizeof target, "{\"POSITION\":%d}", moved);
    char* json = morph_doc(b, attributes, target);
    ts_diags d;
    assert_int_equal(validate_json(json, &d), GA_ERROR_INVALID_GLTF);
    expect_at(&d, "MESH_PRIMITIVE_MORPH_TARGET_INVALID_ATTRIBUTE_COUNT", "/meshes/0/primitives/0/targets/0/POSITION");
    expect_none(&d, "MESH_PRIMITIVE_MORPH_TARGET_NO_BASE_ACCESSOR");
    free(json);
    builder_free(b);
}

static void test_morph_valid(void** state) {
    (void)state;
    doc_builder* b = builder_new();
    int position = add_positions(b, 3, 1), normal = add_positions(b, 3, 0);
    int moved = add_positions(b, 3, 1), turned = add_positions(b, 3, 0);
    char attributes[64], target[64];
    snprintf(attributes, sizeof attributes, "{\"NORMAL\":%d,\"POSITION\":%d}", normal, position);
    snprintf(target, sizeof target, "{\"POSITION\":%d,\"NORMAL\":%d}", moved, turned);
    char* json = morph_doc(b, attributes, target);
    ts_diags d;
    assert_int_equal(validate_json(json, &d), GA_SUCCESS);
    assert_int_equal(d.errors, 0);
    free(json);
    builder_free(b);
}

static void test_position_without_bounds(void** state) {
    (void)state;
    doc_builder* b = builder_new();
    int position = add_positions(b, 3, 0), moved = add_positions(b, 3, 0);
    char attributes[64], target[64];
    snprintf(attributes, sizeof attributes, "{\"POSITION\":%d}", position);
    snprintf(target, sizeof target, "{\"POSITION\":%d}", moved);
    char* json = morph_doc(b, attributes, target);
    ts_diags d;
    assert_int_equal(validate_json(json, &d), GA_ERROR_INVALID_GLTF);
    expect_at(&d, "MESH_PRIMITIVE_POSITION_ACCESSOR_WITHOUT_BOUNDS", "/meshes/0/primitives/0/targets/0/POSITION");
    expect_at(&d, "MESH_PRIMITIVE_POSITION_ACCESSOR_WITHOUT_BOUNDS", "/meshes/0/primitives/0/attributes/POSITION");
    free(json);
    builder_free(b);
}

/* ---- bufferView usage --------------------------------------------------------------------------- */

static void test_target_override_declared(void** state) {
    (void)state;
    doc_builder* b = builder_new();
    int position = add_positions(b, 4, 1);
    static const float zeros[12] = {0};
    int view = add_view(b, zeros, sizeof zeros, "\"target\":34963");
    int indices = add_accessor(b, view, UINT, 0, "SCALAR", 3, NULL);
    int moved = add_accessor(b, view, FLOAT, 0, "VEC3", 1, "\"min\":[0,0,0],\"max\":[0,0,0]");
    char* rest = ts_format("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":%d},\"indices\":%d,"
                           "\"targets\":[{\"POSITION\":%d}]}]}]", position, indices, moved);
    char* json = build(b, rest);
    ts_diags d;
    assert_int_equal(validate_json(json, &d), GA_ERROR_INVALID_GLTF);
    expect_at(&d, "BUFFER_VIEW_TARGET_OVERRIDE", "/meshes/0/primitives/0/targets/0/POSITION");
    assert_int_equal(count_code(&d, "BUFFER_VIEW_TARGET_OVERRIDE"), 1);
    assert_non_null(strstr(message_of(&d, "BUFFER_VIEW_TARGET_OVERRIDE"), "Initial: 'IndexBuffer', new: 'VertexBuffer'"));
    free(rest);
    free(json);
    builder_free(b);
}

/* Without a declared target the first use sets the usage: indices of mesh 0, then a vertex
 * attribute of mesh 1 on the same view. */
static void test_target_override_by_use(void** state) {
    (void)state;
    doc_builder* b = builder_new();
    static const float zeros[12] = {0};
    int view = add_view(b, zeros, sizeof zeros, NULL);
    int indices = add_accessor(b, view, UINT, 0, "SCALAR", 3, NULL);
    int position = add_accessor(b, view, FLOAT, 0, "VEC3", 3, "\"min\":[0,0,0],\"max\":[0,0,0]");
    int other = add_positions(b, 3, 1);
    char* rest = ts_format("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":%d},\"indices\":%d}]},"
                           "{\"primitives\":[{\"attributes\":{\"POSITION\":%d}}]}]", other, indices, position);
    char* json = build(b, rest);
    ts_diags d;
    validate_json(json, &d);
    expect_at(&d, "BUFFER_VIEW_TARGET_OVERRIDE", "/meshes/1/primitives/0/attributes/POSITION");
    assert_int_equal(count_code(&d, "BUFFER_VIEW_TARGET_OVERRIDE"), 1);
    free(rest);
    free(json);
    builder_free(b);
}

/* ---- influences --------------------------------------------------------------------------------- */

/* Nodes 0..J-1 are joints (1..J-1 children of 0, J = the largest skin), then one skinned node per
 * skin (joint counts in `skins`), each using mesh 0 whose primitive has `attributes`. */
static char* skinned_doc(const doc_builder* b, const char* attributes, const unsigned* skins, unsigned skin_count) {
    unsigned joints = 0;
    for (unsigned s = 0; s < skin_count; s++) if (skins[s] > joints) joints = skins[s];
    char nodes[8192] = "{\"children\":[", skin_list[4096] = "";
    for (unsigned j = 1; j < joints; j++) append(nodes, sizeof nodes, "%s%u", j > 1 ? "," : "", j);
    append(nodes, sizeof nodes, "]}");
    for (unsigned j = 1; j < joints; j++) append(nodes, sizeof nodes, ",{}");
    for (unsigned s = 0; s < skin_count; s++) {
        append(nodes, sizeof nodes, ",{\"mesh\":0,\"skin\":%u}", s);
        append(skin_list, sizeof skin_list, "%s{\"joints\":[", s ? "," : "");
        for (unsigned j = 0; j < skins[s]; j++) append(skin_list, sizeof skin_list, "%s%u", j ? "," : "", j);
        append(skin_list, sizeof skin_list, "]}");
    }
    char* rest = ts_format("\"nodes\":[%s],\"skins\":[%s],\"meshes\":[{\"primitives\":[{\"attributes\":%s}]}]", nodes,
                           skin_list, attributes);
    char* json = build(b, rest);
    free(rest);
    return json;
}

/* One influence set (JOINTS_0/WEIGHTS_0) over `vertices` vertices, validated against skins. */
static ga_result validate_influences(const unsigned char* joints, const float* weights, unsigned vertices,
                                     const unsigned* skins, unsigned skin_count, ts_diags* d) {
    doc_builder* b = builder_new();
    int position = add_positions(b, vertices, 1);
    int j = add_joints_u8(b, joints, vertices), w = add_weights_f32(b, weights, vertices);
    char attributes[128];
    snprintf(attributes, sizeof attributes, "{\"POSITION\":%d,\"JOINTS_0\":%d,\"WEIGHTS_0\":%d}", position, j, w);
    char* json = skinned_doc(b, attributes, skins, skin_count);
    ga_result r = validate_json(json, d);
    free(json);
    builder_free(b);
    return r;
}

static const char* const joints0 = "/meshes/0/primitives/0/attributes/JOINTS_0";
static const char* const weights0 = "/meshes/0/primitives/0/attributes/WEIGHTS_0";

static void test_influences_valid(void** state) {
    (void)state;
    static const unsigned char joints[] = {0, 1, 0, 0, 2, 1, 3, 0};
    static const float weights[] = {0.25f, 0.75f, 0, 0, 0.5f, 0.25f, 0.125f, 0.125f};
    static const unsigned skins[] = {4};
    ts_diags d;
    assert_int_equal(validate_influences(joints, weights, 2, skins, 1, &d), GA_SUCCESS);
    assert_int_equal(d.count, 0);
}

static void test_joints_index_oob(void** state) {
    (void)state;
    static const unsigned char joints[] = {0, 1, 0, 0, 0, 2, 0, 0};
    static const float weights[] = {0.5f, 0.5f, 0, 0, 0.5f, 0.5f, 0, 0};
    static const unsigned skins[] = {3, 2};   /* the smallest skin (1) limits the joint index to 1 */
    ts_diags d;
    assert_int_equal(validate_influences(joints, weights, 2, skins, 2, &d), GA_ERROR_INVALID_GLTF);
    expect_at(&d, "ACCESSOR_JOINTS_INDEX_OOB", joints0);
    assert_int_equal(count_code(&d, "ACCESSOR_JOINTS_INDEX_OOB"), 1);
    assert_string_equal(message_of(&d, "ACCESSOR_JOINTS_INDEX_OOB"),
                        "Joints accessor element at index 5 (component index 1) has value 2 that is greater than the "
                        "maximum joint index (1) set by skin 1.");
    /* the out-of-range joint's weight is not counted: the sum is 0.5 */
    expect_at(&d, "ACCESSOR_WEIGHTS_NON_NORMALIZED", weights0);
}

static void test_joints_index_duplicate(void** state) {
    (void)state;
    static const unsigned char joints[] = {1, 1, 0, 0};
    static const float weights[] = {0.5f, 0.5f, 0, 0};
    static const unsigned skins[] = {2};
    ts_diags d;
    assert_int_equal(validate_influences(joints, weights, 1, skins, 1, &d), GA_ERROR_INVALID_GLTF);
    expect_at(&d, "ACCESSOR_JOINTS_INDEX_DUPLICATE", joints0);
    assert_string_equal(message_of(&d, "ACCESSOR_JOINTS_INDEX_DUPLICATE"),
                        "Joints accessor element at index 1 (component index 1) has value 1 that is already in use "
                        "for the vertex.");
}

static void test_joints_used_zero_weight(void** state) {
    (void)state;
    static const unsigned char joints[] = {0, 1, 2, 0};
    static const float weights[] = {1, 0, 0, 0};
    static const unsigned skins[] = {3};
    ts_diags d;
    assert_int_equal(validate_influences(joints, weights, 1, skins, 1, &d), GA_SUCCESS);   /* a warning only */
    expect_at(&d, "ACCESSOR_JOINTS_USED_ZERO_WEIGHT", joints0);
    assert_int_equal(count_code(&d, "ACCESSOR_JOINTS_USED_ZERO_WEIGHT"), 2);
    assert_int_equal(severity_of(&d, "ACCESSOR_JOINTS_USED_ZERO_WEIGHT"), GA_SEVERITY_WARNING);
}

static void test_weights_negative(void** state) {
    (void)state;
    static const unsigned char joints[] = {0, 1, 2, 0};
    static const float weights[] = {1, 0.5f, -0.5f, 0};
    static const unsigned skins[] = {3};
    ts_diags d;
    assert_int_equal(validate_influences(joints, weights, 1, skins, 1, &d), GA_ERROR_INVALID_GLTF);
    expect_at(&d, "ACCESSOR_WEIGHTS_NEGATIVE", weights0);
    assert_string_equal(message_of(&d, "ACCESSOR_WEIGHTS_NEGATIVE"),
                        "Weights accessor element at index 2 (component index 2) has negative value -0.5.");
    /* negative weights are not summed: 1 + 0.5 */
    assert_string_equal(message_of(&d, "ACCESSOR_WEIGHTS_NON_NORMALIZED"),
                        "Weights accessor elements (at indices 0..3) have non-normalized sum: 1.5.");
}

static void test_weights_non_normalized(void** state) {
    (void)state;
    static const unsigned char joints[] = {0, 1, 0, 0, 0, 1, 2, 3};
    static const float weights[] = {0.25f, 0.25f, 0, 0, 0.25f, 0.25f, 0.25f, 0.2f};
    static const unsigned skins[] = {4};
    ts_diags d;
    assert_int_equal(validate_influences(joints, weights, 2, skins, 1, &d), GA_ERROR_INVALID_GLTF);
    expect_at(&d, "ACCESSOR_WEIGHTS_NON_NORMALIZED", weights0);
    assert_int_equal(count_code(&d, "ACCESSOR_WEIGHTS_NON_NORMALIZED"), 2);
    expect_message(&d, "ACCESSOR_WEIGHTS_NON_NORMALIZED", "(at indices 0..3) have non-normalized sum: 0.5.");
    expect_message(&d, "ACCESSOR_WEIGHTS_NON_NORMALIZED", "(at indices 4..7) have non-normalized sum: 0.94999998");
}

/* 2e-7 per counted weight absorbs float32 rounding: 1 - 1 ulp passes, 1 - 3e-7 with one weight fails. */
static void test_weights_sum_tolerance(void** state) {
    (void)state;
    float below_one = 1.0f - 5.9604645e-8f;   /* the float below 1 */
    float weights[8] = {0.5f, 0, 0, 0, 1.0f - 3e-7f, 0, 0, 0};
    weights[1] = below_one - 0.5f;
    static const unsigned char joints[] = {0, 1, 0, 0, 0, 0, 0, 0};
    static const unsigned skins[] = {2};
    ts_diags d;
    validate_influences(joints, weights, 2, skins, 1, &d);
    assert_int_equal(count_code(&d, "ACCESSOR_WEIGHTS_NON_NORMALIZED"), 1);
    expect_message(&d, "ACCESSOR_WEIGHTS_NON_NORMALIZED", "(at indices 4..7)");
}

/* Joints are checked across every JOINTS_n set of a vertex; the sum report goes to every WEIGHTS_n. */
static void test_two_sets(void** state) {
    (void)state;
    static const unsigned char joints_a[] = {0, 1, 2, 3}, joints_b[] = {4, 1, 0, 0};
    static const float weights_a[] = {0.25f, 0.25f, 0.25f, 0.25f}, weights_b[] = {0.125f, 0.125f, 0, 0};
    doc_builder* b = builder_new();
    int position = add_positions(b, 1, 1);
    int ja = add_joints_u8(b, joints_a, 1), jb = add_joints_u8(b, joints_b, 1);
    int wa = add_weights_f32(b, weights_a, 1), wb = add_weights_f32(b, weights_b, 1);
    char attributes[160];
    snprintf(attributes, sizeof attributes,
             "{\"POSITION\":%d,\"JOINTS_0\":%d,\"JOINTS_1\":%d,\"WEIGHTS_0\":%d,\"WEIGHTS_1\":%d}", position, ja, jb, wa, wb);
    static const unsigned skins[] = {5};
    char* json = skinned_doc(b, attributes, skins, 1);
    ts_diags d;
    assert_int_equal(validate_json(json, &d), GA_ERROR_INVALID_GLTF);
    expect_at(&d, "ACCESSOR_JOINTS_INDEX_DUPLICATE", "/meshes/0/primitives/0/attributes/JOINTS_1");
    expect_at(&d, "ACCESSOR_WEIGHTS_NON_NORMALIZED", "/meshes/0/primitives/0/attributes/WEIGHTS_0");
    expect_at(&d, "ACCESSOR_WEIGHTS_NON_NORMALIZED", "/meshes/0/primitives/0/attributes/WEIGHTS_1");
    expect_message(&d, "ACCESSOR_WEIGHTS_NON_NORMALIZED", "sum: 1.125.");   /* the duplicate is not summed */
    free(json);
    builder_free(b);
}

/* Normalized UNSIGNED_BYTE weights are divided by 255 in double: 128/255 + 127/255 is 1. */
static void test_normalized_weights(void** state) {
    (void)state;
    static const unsigned char joints[] = {0, 1, 0, 0, 0, 1, 0, 0};
    static const unsigned char weights[] = {128, 127, 0, 0, 128, 128, 0, 0};
    doc_builder* b = builder_new();
    int position = add_positions(b, 2, 1), j = add_joints_u8(b, joints, 2);
    int w = add_accessor(b, add_view(b, weights, sizeof weights, NULL), UBYTE, 1, "VEC4", 2, NULL);
    char attributes[128];
    snprintf(attributes, sizeof attributes, "{\"POSITION\":%d,\"JOINTS_0\":%d,\"WEIGHTS_0\":%d}", position, j, w);
    static const unsigned skins[] = {2};
    char* json = skinned_doc(b, attributes, skins, 1);
    ts_diags d;
    validate_json(json, &d);
    assert_int_equal(count_code(&d, "ACCESSOR_WEIGHTS_NON_NORMALIZED"), 1);
    expect_message(&d, "ACCESSOR_WEIGHTS_NON_NORMALIZED", "(at indices 4..7)");
    free(json);
    builder_free(b);
}

/* Sparse weights: vertex 1 of an all-zero accessor gets (0.5, 0.25, 0, 0) substituted. */
static void test_sparse_weights(void** state) {
    (void)state;
    static const unsigned char joints[] = {0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0};
    static const float values[] = {0.5f, 0.25f, 0, 0};
    static const unsigned char sparse_index[] = {1, 0, 0, 0};
    doc_builder* b = builder_new();
    int position = add_positions(b, 3, 1), j = add_joints_u8(b, joints, 3);
    int index_view = add_view(b, sparse_index, sizeof sparse_index, NULL);
    int value_view = add_view(b, values, sizeof values, NULL);
    char sparse[160];
    snprintf(sparse, sizeof sparse,
             "\"sparse\":{\"count\":1,\"indices\":{\"bufferView\":%d,\"componentType\":5121},\"values\":{\"bufferView\":%d}}",
             index_view, value_view);
    int w = add_accessor(b, -1, FLOAT, 0, "VEC4", 3, sparse);
    char attributes[128];
    snprintf(attributes, sizeof attributes, "{\"POSITION\":%d,\"JOINTS_0\":%d,\"WEIGHTS_0\":%d}", position, j, w);
    static const unsigned skins[] = {2};
    char* json = skinned_doc(b, attributes, skins, 1);
    ts_diags d;
    validate_json(json, &d);
    /* vertices 0 and 2 have no weight at all (sum 0), vertex 1 sums to 0.75 */
    assert_int_equal(count_code(&d, "ACCESSOR_WEIGHTS_NON_NORMALIZED"), 3);
    expect_message(&d, "ACCESSOR_WEIGHTS_NON_NORMALIZED", "(at indices 4..7) have non-normalized sum: 0.75.");
    free(json);
    builder_free(b);
}

/* Like the validator: no skinned node, or a set whose count differs from the vertex count, skips
 * the data checks. */
static void test_influences_skipped(void** state) {
    (void)state;
    static const unsigned char joints[] = {9, 9, 9, 9};
    static const float weights[] = {2, 0, 0, 0};
    doc_builder* b = builder_new();
    int position = add_positions(b, 1, 1), j = add_joints_u8(b, joints, 1), w = add_weights_f32(b, weights, 1);
    char* rest = ts_format("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":%d,\"JOINTS_0\":%d,\"WEIGHTS_0\":%d}}]}]",
                           position, j, w);
    char* json = build(b, rest);
    ts_diags d;
    validate_json(json, &d);
    expect_none(&d, "ACCESSOR_JOINTS_INDEX_OOB");
    expect_none(&d, "ACCESSOR_WEIGHTS_NON_NORMALIZED");
    free(rest);
    free(json);
    int more = add_positions(b, 2, 1);
    char attributes[128];
    snprintf(attributes, sizeof attributes, "{\"POSITION\":%d,\"JOINTS_0\":%d,\"WEIGHTS_0\":%d}", more, j, w);
    static const unsigned skins[] = {2};
    json = skinned_doc(b, attributes, skins, 1);
    validate_json(json, &d);
    expect_none(&d, "ACCESSOR_JOINTS_INDEX_OOB");
    free(json);
    builder_free(b);
}

static void test_mesh_data_codes(void** state) {
    (void)state;
    /* Vertex data: reported, never blocking (the load policy table in diag.c). */
    assert_false(ga__code_blocks_loading("ACCESSOR_WEIGHTS_NON_NORMALIZED", "/meshes/0/primitives/0/attributes/WEIGHTS_0"));
    assert_false(ga__code_blocks_loading("ACCESSOR_WEIGHTS_NEGATIVE", ""));
    assert_false(ga__code_blocks_loading("ACCESSOR_JOINTS_INDEX_OOB", ""));
    assert_false(ga__code_blocks_loading("ACCESSOR_JOINTS_INDEX_DUPLICATE", ""));
    assert_false(ga__code_blocks_loading("ACCESSOR_JOINTS_USED_ZERO_WEIGHT", ""));
    assert_true(ga__code_blocks_loading("ACCESSOR_INVALID_FLOAT", "/accessors/0"));
    assert_true(ga__code_blocks_loading(NULL, NULL));
    assert_true(ga__code_policy_table_sorted());   /* looked up with bsearch */
}

/* ---- load policy ------------------------------------------------------------------------------- */

/* Vertex-data errors are reported by ga_load_* but do not fail it; ga_validate still fails. */
static void test_load_keeps_mesh_data_errors(void** state) {
    (void)state;
    static const unsigned char joints[] = {0, 1, 0, 0};
    static const float weights[] = {0.5f, 0.25f, 0, 0};
    doc_builder* b = builder_new();
    int position = add_positions(b, 1, 1), j = add_joints_u8(b, joints, 1), w = add_weights_f32(b, weights, 1);
    char attributes[128];
    snprintf(attributes, sizeof attributes, "{\"POSITION\":%d,\"JOINTS_0\":%d,\"WEIGHTS_0\":%d}", position, j, w);
    static const unsigned skins[] = {2};
    char* json = skinned_doc(b, attributes, skins, 1);
    ts_diags d;
    ga_document* doc = NULL;
    assert_int_equal(ts_load_json(json, &d, &doc), GA_SUCCESS);
    assert_non_null(doc);
    expect_at(&d, "ACCESSOR_WEIGHTS_NON_NORMALIZED", weights0);
    assert_int_equal(d.errors, 1);
    assert_int_equal(ga_validate(doc, NULL, NULL, NULL), GA_ERROR_INVALID_GLTF);
    ga_document_free(doc);
    free(json);
    builder_free(b);
}

/* Morph target attribute errors are geometry: reported with severity error, the load goes on (the
 * morph target count, all animation needs, comes from the targets array), ga_validate fails. */
static void test_load_reports_morph_errors(void** state) {
    (void)state;
    doc_builder* b = builder_new();
    int position = add_positions(b, 3, 1), normal = add_positions(b, 3, 0);
    char attributes[64], target[64];
    snprintf(attributes, sizeof attributes, "{\"POSITION\":%d}", position);
    snprintf(target, sizeof target, "{\"NORMAL\":%d}", normal);
    char* json = morph_doc(b, attributes, target);
    ts_diags d;
    ga_document* doc = NULL;
    assert_int_equal(ts_load_json(json, &d, &doc), GA_SUCCESS);
    assert_non_null(doc);
    expect_at(&d, "MESH_PRIMITIVE_MORPH_TARGET_NO_BASE_ACCESSOR", "/meshes/0/primitives/0/targets/0/NORMAL");
    assert_int_equal(doc->error_count, d.errors);
    assert_int_equal(doc->meshes[0].target_count, 1);
    assert_int_equal(ga_validate(doc, NULL, NULL, NULL), GA_ERROR_INVALID_GLTF);
    ga_document_free(doc);
    free(json);
    builder_free(b);
}

/* ---- corpus and scale ---------------------------------------------------------------------------- */

typedef struct code_counter {
    const char* code;
    unsigned matching, errors;
} code_counter;

static void count_diagnostic(void* user, const ga_diagnostic* d) {
    code_counter* c = (code_counter*)user;
    if (d->severity == GA_SEVERITY_ERROR) c->errors++;
    if (strcmp(d->code, c->code) == 0) c->matching++;
}

/* The Khronos validator (2.0.0-dev.3.10) reports 210 ACCESSOR_WEIGHTS_NON_NORMALIZED errors on the
 * corpus CesiumMan and its gltf-transform copies; the asset must still load. */
static void check_cesium(const char* relative) {
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", ts_corpus_dir(), relative);
    code_counter counter = {"ACCESSOR_WEIGHTS_NON_NORMALIZED", 0, 0};
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.diagnostic = count_diagnostic;
    options.diagnostic_user = &counter;
    ga_document* doc = NULL;
    ga_result r = ga_load_file(&options, path, &doc);
    printf("%s: %s, %u ACCESSOR_WEIGHTS_NON_NORMALIZED (validator: 210), %u errors\n", relative, ga_result_string(r),
           counter.matching, counter.errors);
    assert_int_equal(r, GA_SUCCESS);
    assert_int_equal(counter.matching, 210);
    assert_int_equal(counter.errors, 210);
    code_counter again = {"ACCESSOR_WEIGHTS_NON_NORMALIZED", 0, 0};
    assert_int_equal(ga_validate(doc, NULL, count_diagnostic, &again), GA_ERROR_INVALID_GLTF);
    assert_int_equal(again.matching, 210);
    ga_document_free(doc);
}

static void test_corpus_cesium_man(void** state) {
    (void)state;
    if (!ts_corpus_available()) {
        printf("SKIP: corpus not found at %s (set GA_CORPUS_DIR)\n", ts_corpus_dir());
        skip();
    }
    check_cesium("real/ozz_cesium_man/cesium_man.gltf");
    check_cesium("variants/CesiumMan/cesium_man.gt_copy.glb");
    check_cesium("variants/CesiumMan/cesium_man.gt_resample.glb");
    check_cesium("variants/CesiumMan/cesium_man.gt_sparse.glb");
}

/* Linear time: 200,000 vertices with two sets, every diagnostic counted (no cap); only the last
 * vertex is off. */
static void test_many_vertices(void** state) {
    (void)state;
    enum { N = 200000 };
    unsigned char* joints_a = malloc(N * 4);
    unsigned char* joints_b = malloc(N * 4);
    float* weights = malloc(N * 4 * sizeof(float));
    assert_true(joints_a && joints_b && weights);
    for (unsigned i = 0; i < N * 4; i++) {
        joints_a[i] = (unsigned char)(i % 4);
        joints_b[i] = (unsigned char)(4 + i % 4);
        weights[i] = 0.125f;
    }
    doc_builder* b = builder_new();
    int position = add_positions(b, N, 1);
    int ja = add_joints_u8(b, joints_a, N), jb = add_joints_u8(b, joints_b, N), wa = add_weights_f32(b, weights, N);
    weights[N * 4 - 1] = 0.25f;
    int wb = add_weights_f32(b, weights, N);
    char attributes[160];
    snprintf(attributes, sizeof attributes,
             "{\"POSITION\":%d,\"JOINTS_0\":%d,\"JOINTS_1\":%d,\"WEIGHTS_0\":%d,\"WEIGHTS_1\":%d}", position, ja, jb, wa, wb);
    static const unsigned skins[] = {8};
    char* json = skinned_doc(b, attributes, skins, 1);
    ts_diags d;
    clock_t start = clock();
    assert_int_equal(validate_json(json, &d), GA_ERROR_INVALID_GLTF);
    double seconds = (double)(clock() - start) / CLOCKS_PER_SEC;
    printf("%d vertices x 2 sets: %zu errors, %.3f s load + validate\n", N, d.errors, seconds);
    assert_int_equal(d.errors, 2);
    expect_message(&d, "ACCESSOR_WEIGHTS_NON_NORMALIZED", "(at indices 799996..799999) have non-normalized sum: 1.125.");
    free(json);
    builder_free(b);
    free(joints_a);
    free(joints_b);
    free(weights);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_morph_no_base_accessor),
        cmocka_unit_test(test_morph_invalid_attribute_count),
        cmocka_unit_test(test_morph_valid),
        cmocka_unit_test(test_position_without_bounds),
        cmocka_unit_test(test_target_override_declared),
        cmocka_unit_test(test_target_override_by_use),
        cmocka_unit_test(test_influences_valid),
        cmocka_unit_test(test_joints_index_oob),
        cmocka_unit_test(test_joints_index_duplicate),
        cmocka_unit_test(test_joints_used_zero_weight),
        cmocka_unit_test(test_weights_negative),
        cmocka_unit_test(test_weights_non_normalized),
        cmocka_unit_test(test_weights_sum_tolerance),
        cmocka_unit_test(test_two_sets),
        cmocka_unit_test(test_normalized_weights),
        cmocka_unit_test(test_sparse_weights),
        cmocka_unit_test(test_influences_skipped),
        cmocka_unit_test(test_mesh_data_codes),
        cmocka_unit_test(test_load_keeps_mesh_data_errors),
        cmocka_unit_test(test_load_reports_morph_errors),
        cmocka_unit_test(test_corpus_cesium_man),
        cmocka_unit_test(test_many_vertices),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
