/* The document parser and loader: schema codes and JSON pointers as the Khronos validator reports them,
 * buffers from data: URIs and GLB, limits, allocation failure. */
#include "test_support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define ASSET "\"asset\":{\"version\":\"2.0\"}"

static void expect(const char* json, ga_result expected, const char* code, const char* pointer) {
    ts_diags d;
    ga_document* doc = NULL;
    ga_result r = ts_load_json(json, &d, &doc);
    int found = code ? (pointer ? ts_has_at(&d, code, pointer) : ts_has(&d, code)) : 1;
    if (r != expected || !found) {
        printf("input: %s\nresult %s, wanted %s with %s at %s\n", json, ga_result_string(r), ga_result_string(expected),
               code ? code : "-", pointer ? pointer : "-");
        ts_print(&d);
    }
    assert_int_equal(r, expected);
    assert_true(found);
    ga_document_free(doc);
}

static void fails(const char* json, const char* code, const char* pointer) {
    expect(json, GA_ERROR_INVALID_GLTF, code, pointer);
}
/* Loads, and reports `code` (a warning, or an error that does not block loading: EMPTY_ENTITY). */
static void warns(const char* json, const char* code, const char* pointer) { expect(json, GA_SUCCESS, code, pointer); }

static void test_asset(void** state) {
    (void)state;
    fails("{}", "UNDEFINED_PROPERTY", "");
    fails("{\"asset\":{}}", "UNDEFINED_PROPERTY", "/asset");
    fails("{\"asset\":{\"version\":\"1.0\"}}", "UNKNOWN_ASSET_MAJOR_VERSION", "/asset/version");
    warns("{\"asset\":{\"version\":\"2.1\"}}", "UNKNOWN_ASSET_MINOR_VERSION", "/asset/version");
    fails("{\"asset\":{\"version\":\"x\"}}", "PATTERN_MISMATCH", "/asset/version");
    fails("{\"asset\":{\"version\":\"2.0\",\"minVersion\":\"2.1\"}}", "ASSET_MIN_VERSION_GREATER_THAN_VERSION",
          "/asset/minVersion");
    fails("{\"asset\":{\"version\":2}}", "TYPE_MISMATCH", "/asset/version");
    warns("{" ASSET ",\"custom\":1}", "UNEXPECTED_PROPERTY", "/custom");
}

static void test_collections(void** state) {
    (void)state;
    fails("{" ASSET ",\"nodes\":{}}", "TYPE_MISMATCH", "/nodes");
    fails("{" ASSET ",\"nodes\":[1]}", "TYPE_MISMATCH", "/nodes/0");
    warns("{" ASSET ",\"animations\":[]}", "EMPTY_ENTITY", "/animations");
    warns("{" ASSET ",\"nodes\":[{\"children\":[]}]}", "EMPTY_ENTITY", "/nodes/0/children");
    warns("{" ASSET ",\"nodes\":[{}],\"skins\":[{\"joints\":[]}]}", "EMPTY_ENTITY", "/skins/0/joints");
    fails("{" ASSET ",\"nodes\":[{},{}],\"scenes\":[{\"nodes\":[0,0]}]}", "DUPLICATE_ELEMENTS", "/scenes/0/nodes/1");
}

static void test_indices(void** state) {
    (void)state;
    fails("{" ASSET ",\"nodes\":[{}],\"scenes\":[{\"nodes\":[1.5]}]}", "INVALID_INDEX", "/scenes/0/nodes/0");
    fails("{" ASSET ",\"nodes\":[{}],\"scenes\":[{\"nodes\":[-1]}]}", "INVALID_INDEX", "/scenes/0/nodes/0");
    fails("{" ASSET ",\"nodes\":[{}],\"scenes\":[{\"nodes\":[4294967297]}]}", "UNRESOLVED_REFERENCE",
          "/scenes/0/nodes/0");
    fails("{" ASSET ",\"scene\":5,\"scenes\":[{}]}", "UNRESOLVED_REFERENCE", "/scene");
    fails("{" ASSET ",\"nodes\":[{\"children\":[7]}]}", "UNRESOLVED_REFERENCE", "/nodes/0/children/0");
    fails("{" ASSET ",\"nodes\":[{\"mesh\":0}]}", "UNRESOLVED_REFERENCE", "/nodes/0/mesh");
    /* 1e0 and 2.0 are integers; -0 is index 0. */
    expect("{" ASSET ",\"nodes\":[{},{}],\"scenes\":[{\"nodes\":[1e0,-0]}],\"scene\":0.0}", GA_SUCCESS, NULL, NULL);
}

static void test_nodes(void** state) {
    (void)state;
    fails("{" ASSET ",\"nodes\":[{\"translation\":[1,2]}]}", "ARRAY_LENGTH_NOT_IN_LIST", "/nodes/0/translation");
    fails("{" ASSET ",\"nodes\":[{\"rotation\":[0,0,0,1,0]}]}", "ARRAY_LENGTH_NOT_IN_LIST", "/nodes/0/rotation");
    fails("{" ASSET ",\"nodes\":[{\"matrix\":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,0]}]}", "ARRAY_LENGTH_NOT_IN_LIST",
          "/nodes/0/matrix");
    fails("{" ASSET ",\"nodes\":[{\"translation\":[1e309,0,0]}]}", "VALUE_NOT_IN_RANGE", "/nodes/0/translation/0");
    fails("{" ASSET ",\"nodes\":[{\"translation\":[\"a\",0,0]}]}", "ARRAY_TYPE_MISMATCH", "/nodes/0/translation/0");
    fails("{" ASSET ",\"nodes\":[{\"matrix\":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1],\"translation\":[0,0,0]}]}",
          "NODE_MATRIX_TRS", "/nodes/0/matrix");
    fails("{" ASSET ",\"nodes\":[{\"skin\":0}],\"skins\":[{\"joints\":[0]}]}", "UNSATISFIED_DEPENDENCY",
          "/nodes/0/skin");
    fails("{" ASSET ",\"nodes\":[{\"weights\":[1]}]}", "UNSATISFIED_DEPENDENCY", "/nodes/0/weights");
    fails("{" ASSET ",\"nodes\":[{\"children\":[1]},{\"children\":[0]}]}", "NODE_LOOP", "/nodes/0");
    fails("{" ASSET ",\"nodes\":[{\"children\":[2]},{\"children\":[2]},{}]}", "NODE_PARENT_OVERRIDE",
          "/nodes/1/children/0");
    fails("{" ASSET ",\"nodes\":[{\"children\":[1]},{}],\"scenes\":[{\"nodes\":[1]}]}", "SCENE_NON_ROOT_NODE",
          "/scenes/0/nodes/0");
}

static void test_node_values(void** state) {
    (void)state;
    ga_document* doc = NULL;
    ts_diags d;
    assert_int_equal(ts_load_json("{" ASSET ",\"nodes\":[{\"name\":\"n\",\"children\":[1],\"translation\":[1,2,3]},"
                                  "{\"matrix\":[2,0,0,0,0,2,0,0,0,0,2,0,5,6,7,1],\"extras\":{\"k\":[1, 2]}}]}",
                                  &d, &doc),
                     GA_SUCCESS);
    assert_int_equal(doc->node_count, 2);
    assert_int_equal(doc->nodes[1].parent, 0);
    assert_int_equal(doc->nodes[0].parent, -1);
    assert_true(doc->nodes[0].translation[2] == 3.0f);
    assert_true(doc->nodes[0].rotation[3] == 1.0f && doc->nodes[0].scale[0] == 1.0f);
    assert_true(doc->nodes[1].has_matrix);
    assert_true(doc->nodes[1].translation[0] == 5.0f && doc->nodes[1].scale[1] == 2.0f);
    assert_string_equal(doc->nodes[1].extras.data, "{\"k\":[1, 2]}");
    assert_int_equal(doc->node_order[0], 0);
    assert_int_equal(doc->node_order[1], 1);
    ga_document_free(doc);
}

static void test_extensions(void** state) {
    (void)state;
    expect("{" ASSET ",\"extensionsUsed\":[\"EXT_unknown\"],\"extensionsRequired\":[\"EXT_unknown\"]}",
           GA_ERROR_UNSUPPORTED, "UNSUPPORTED_EXTENSION_REQUIRED", "/extensionsRequired/0");
    fails("{" ASSET ",\"extensionsRequired\":[\"KHR_mesh_quantization\"]}", "UNUSED_EXTENSION_REQUIRED",
          "/extensionsRequired/0");
    expect("{" ASSET
           ",\"extensionsUsed\":[\"KHR_mesh_quantization\"],\"extensionsRequired\":[\"KHR_mesh_quantization\"]}",
           GA_SUCCESS, NULL, NULL);
}

static char* with_buffer(const char* uri, unsigned byte_length, const char* rest) {
    return ts_format("{" ASSET ",\"buffers\":[{\"uri\":\"%s\",\"byteLength\":%u}]%s}", uri, byte_length, rest);
}

static void test_buffers(void** state) {
    (void)state;
    const unsigned char bytes[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    char* uri = ts_data_uri(bytes, sizeof bytes);
    char* json = with_buffer(uri, 8, ",\"bufferViews\":[{\"buffer\":0,\"byteOffset\":4,\"byteLength\":4}]");
    ga_document* doc = NULL;
    ts_diags d;
    assert_int_equal(ts_load_json(json, &d, &doc), GA_SUCCESS);
    assert_non_null(doc->buffers[0].data);
    assert_int_equal(doc->buffer_views[0].data[0], 5);
    ga_document_free(doc);
    free(json);

    json = with_buffer(uri, 9, "");
    expect(json, GA_ERROR_INVALID_DATA, "BUFFER_BYTE_LENGTH_MISMATCH", "/buffers/0");
    free(json);
    json = with_buffer(uri, 8, ",\"bufferViews\":[{\"buffer\":0,\"byteOffset\":4,\"byteLength\":5}]");
    fails(json, "BUFFER_VIEW_TOO_LONG", "/bufferViews/0/byteLength");
    free(json);
    json = with_buffer("data:image/png;base64,AAAA", 3, "");
    fails(json, "BUFFER_DATA_URI_MIME_TYPE_INVALID", "/buffers/0/uri");
    free(json);
    json = with_buffer("data:application/octet-stream;base64,AA=A", 1, "");
    fails(json, "INVALID_URI", "/buffers/0/uri");
    free(json);
    /* A huge declared length on a tiny payload must not allocate the declared size. */
    json = ts_format("{" ASSET ",\"buffers\":[{\"uri\":\"%s\",\"byteLength\":18446744073709551615}]}", uri);
    expect(json, GA_ERROR_INVALID_DATA, "BUFFER_BYTE_LENGTH_MISMATCH", "/buffers/0");
    free(json);
    fails("{" ASSET ",\"buffers\":[{\"byteLength\":0}]}", "VALUE_NOT_IN_RANGE", "/buffers/0/byteLength");
    free(uri);
}

static void test_uri_policy(void** state) {
    (void)state;
    ts_diags d;
    ga_document* doc = NULL;
    const char* escaping = "{" ASSET ",\"buffers\":[{\"uri\":\"../../../../etc/passwd\",\"byteLength\":4}]}";
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.diagnostic = ts_collect;
    options.diagnostic_user = &d;
    memset(&d, 0, sizeof d);
    assert_int_equal(ga_load_memory(&options, escaping, strlen(escaping), "/tmp", &doc), GA_ERROR_PATH_POLICY);
    assert_true(ts_has_at(&d, "URI_OUTSIDE_BASE_DIR", "/buffers/0/uri"));
    const char* absolute = "{" ASSET ",\"buffers\":[{\"uri\":\"/etc/passwd\",\"byteLength\":4}]}";
    memset(&d, 0, sizeof d);
    assert_int_equal(ga_load_memory(&options, absolute, strlen(absolute), "/tmp", &doc), GA_ERROR_PATH_POLICY);
    assert_true(ts_has_at(&d, "URI_ABSOLUTE_OR_SCHEME", "/buffers/0/uri"));
    const char* scheme = "{" ASSET ",\"buffers\":[{\"uri\":\"http://example.com/x.bin\",\"byteLength\":4}]}";
    memset(&d, 0, sizeof d);
    assert_int_equal(ga_load_memory(&options, scheme, strlen(scheme), "/tmp", &doc), GA_ERROR_PATH_POLICY);
    assert_null(doc);
}

static void test_accessor_schema(void** state) {
    (void)state;
    fails("{" ASSET ",\"accessors\":[{}]}", "UNDEFINED_PROPERTY", "/accessors/0");
    fails("{" ASSET ",\"accessors\":[{\"componentType\":5126,\"count\":0,\"type\":\"SCALAR\"}]}", "VALUE_NOT_IN_RANGE",
          "/accessors/0/count");
    fails("{" ASSET ",\"accessors\":[{\"componentType\":5126,\"count\":1,\"type\":\"SCALAR\",\"byteOffset\":4}]}",
          "UNSATISFIED_DEPENDENCY", "/accessors/0/byteOffset");
    warns("{" ASSET ",\"accessors\":[{\"componentType\":5126,\"count\":1,\"type\":\"VEC5\"}]}", "VALUE_NOT_IN_LIST",
          "/accessors/0/type");
    fails("{" ASSET ",\"accessors\":[{\"componentType\":5126,\"count\":1,\"type\":\"SCALAR\",\"bufferView\":0}]}",
          "UNRESOLVED_REFERENCE", "/accessors/0/bufferView");
}

static void test_animation_schema(void** state) {
    (void)state;
    fails("{" ASSET ",\"animations\":[{}]}", "UNDEFINED_PROPERTY", "/animations/0");
    warns("{" ASSET ",\"animations\":[{\"channels\":[],\"samplers\":[]}]}", "EMPTY_ENTITY", "/animations/0/channels");
    fails("{" ASSET ",\"animations\":[{\"channels\":[{}],\"samplers\":[{}]}]}", "UNDEFINED_PROPERTY",
          "/animations/0/channels/0");
    fails("{" ASSET ",\"animations\":[{\"channels\":[{\"sampler\":1,\"target\":{\"path\":\"rotation\"}}],\"samplers\":["
          "{\"input\":0,\"output\":0}]}]}",
          "UNRESOLVED_REFERENCE", "/animations/0/channels/0/sampler");
}

/* NaN and infinities are found wherever they sit (the check reads four floats at a time). */
static void test_non_finite_floats(void** state) {
    (void)state;
    const uint32_t patterns[3] = {0x7FC00000u, 0x7F800000u, 0xFF800000u}; /* NaN, +Inf, -Inf */
    for (int k = 0; k < 3; k++) {
        for (unsigned at = 0; at < 11; at++) {
            float values[11];
            for (unsigned i = 0; i < 11; i++) values[i] = (float)i - 5.0f;
            memcpy(&values[at], &patterns[k], 4);
            char* uri = ts_data_uri(values, sizeof values);
            char* json =
                ts_format("{" ASSET ",\"buffers\":[{\"uri\":\"%s\",\"byteLength\":44}],"
                          "\"bufferViews\":[{\"buffer\":0,\"byteLength\":44}],"
                          "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":11,\"type\":\"SCALAR\"}]}",
                          uri);
            expect(json, GA_ERROR_INVALID_DATA, "ACCESSOR_INVALID_FLOAT", "/accessors/0");
            free(json);
            free(uri);
        }
    }
    /* The largest finite values are not flagged. */
    float edge[5] = {3.4028235e38f, -3.4028235e38f, 1e-45f, -0.0f, 0.0f};
    char* uri = ts_data_uri(edge, sizeof edge);
    char* json = ts_format("{" ASSET ",\"buffers\":[{\"uri\":\"%s\",\"byteLength\":20}],"
                           "\"bufferViews\":[{\"buffer\":0,\"byteLength\":20}],"
                           "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":5,\"type\":\"SCALAR\"}]}",
                           uri);
    expect(json, GA_SUCCESS, NULL, NULL);
    free(json);
    free(uri);
}

/* Every allocation failure gives a clean error and leaks nothing (checked by the sanitizer build). */
typedef struct failing {
    int remaining;
    int allocations;
} failing;
static void* failing_alloc(void* user, size_t size) {
    failing* f = (failing*)user;
    f->allocations++;
    if (f->remaining-- <= 0) return NULL;
    return malloc(size);
}
static void failing_free(void* user, void* p) {
    (void)user;
    free(p);
}

static void test_allocation_failures(void** state) {
    (void)state;
    const unsigned char bytes[8] = {0};
    char* uri = ts_data_uri(bytes, sizeof bytes);
    char* json = with_buffer(uri, 8, ",\"nodes\":[{\"name\":\"a\",\"children\":[1]},{}],\"scenes\":[{\"nodes\":[0]}]");
    for (int n = 0; n < 64; n++) {
        failing f = {n, 0};
        ga_load_options options;
        memset(&options, 0, sizeof options);
        options.allocator.alloc = failing_alloc;
        options.allocator.free = failing_free;
        options.allocator.user = &f;
        ga_document* doc = NULL;
        ga_result r = ga_load_memory(&options, json, strlen(json), NULL, &doc);
        if (r == GA_SUCCESS) {
            ga_document_free(doc);
            break;
        }
        assert_int_equal(r, GA_ERROR_OUT_OF_MEMORY);
        assert_null(doc);
    }
    free(json);
    free(uri);
}

static void test_glb(void** state) {
    (void)state;
    const char* json = "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":4}],\"bufferViews\":[{\"buffer\":"
                       "0,\"byteLength\":4}]}";
    size_t json_length = strlen(json);
    size_t padded = (json_length + 3) & ~(size_t)3;
    size_t total = 12 + 8 + padded + 8 + 4;
    unsigned char* glb = calloc(1, total);
    memcpy(glb, "glTF", 4);
    uint32_t v = 2;
    memcpy(glb + 4, &v, 4);
    v = (uint32_t)total;
    memcpy(glb + 8, &v, 4);
    v = (uint32_t)padded;
    memcpy(glb + 12, &v, 4);
    memcpy(glb + 16, "JSON", 4);
    memset(glb + 20, ' ', padded);
    memcpy(glb + 20, json, json_length);
    v = 4;
    memcpy(glb + 20 + padded, &v, 4);
    memcpy(glb + 24 + padded, "BIN\0", 4);
    memcpy(glb + 28 + padded, "\x0a\x0b\x0c\x0d", 4);
    ts_diags d;
    ga_document* doc = NULL;
    assert_int_equal(ts_load_bytes(glb, total, &d, &doc), GA_SUCCESS);
    assert_true(doc->is_glb);
    /* The BIN chunk is referenced in place, not copied. */
    assert_ptr_equal(doc->buffers[0].data, glb + 28 + padded);
    assert_int_equal(doc->buffer_views[0].data[3], 0x0d);
    ga_document_free(doc);
    free(glb);
}

/* Every ga_string of a loaded document is a valid NUL-terminated string, "" when absent (the header's
 * promise): strcmp on each must not crash. The document has every object kind and no optional string. */
static void expect_empty(const ga_string* s, const char* what) {
    if (!s->data) printf("%s: data is NULL\n", what);
    assert_non_null(s->data);
    assert_int_equal(s->length, 0);
    assert_int_equal(strcmp(s->data, ""), 0);
}

static void test_absent_strings_are_empty(void** state) {
    (void)state;
    char* uri = ts_data_uri("\0\0\0\0\0\0\0\0\0\0\0\0", 12);
    char* json =
        ts_format("{" ASSET ",\"scene\":0,\"scenes\":[{\"nodes\":[0,1]}],\"nodes\":[{\"mesh\":0,\"skin\":0},{}],"
                  "\"buffers\":[{\"byteLength\":12,\"uri\":\"%s\"},{\"byteLength\":4}],"
                  "\"bufferViews\":[{\"buffer\":0,\"byteLength\":12}],"
                  "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":1,\"type\":\"VEC3\",\"min\":[0,0,"
                  "0],\"max\":[0,0,0]},"
                  "{\"componentType\":5126,\"count\":1,\"type\":\"SCALAR\",\"min\":[0],\"max\":[0]}],"
                  "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,\"JOINTS_0\":0}}]}],"
                  "\"skins\":[{\"joints\":[1]}],"
                  "\"animations\":[{\"samplers\":[{\"input\":1,\"output\":0}],\"channels\":[{\"sampler\":0,\"target\":{"
                  "\"node\":1,\"path\":\"translation\"}}]}]}",
                  uri);
    ts_diags d;
    ga_document* doc = NULL;
    ga_result r = ts_load_json(json, &d, &doc);
    if (r != GA_SUCCESS) ts_print(&d);
    assert_int_equal(r, GA_SUCCESS);
    assert_string_equal(doc->asset.version.data, "2.0");
    expect_empty(&doc->asset.min_version, "asset.minVersion");
    expect_empty(&doc->asset.generator, "asset.generator");
    expect_empty(&doc->asset.copyright, "asset.copyright");
    expect_empty(&doc->extras, "extras");
    assert_int_equal(doc->buffer_count, 2);
    expect_empty(&doc->buffers[0].name, "buffer name");
    expect_empty(&doc->buffers[1].name, "buffer name");
    expect_empty(&doc->buffers[1].uri, "buffer uri");
    expect_empty(&doc->buffer_views[0].name, "bufferView name");
    for (uint32_t i = 0; i < doc->accessor_count; i++) expect_empty(&doc->accessors[i].name, "accessor name");
    for (uint32_t i = 0; i < doc->node_count; i++) {
        expect_empty(&doc->nodes[i].name, "node name");
        expect_empty(&doc->nodes[i].extras, "node extras");
    }
    expect_empty(&doc->meshes[0].name, "mesh name");
    expect_empty(&doc->meshes[0].extras, "mesh extras");
    assert_string_equal(doc->meshes[0].primitives[0].attributes[0].name.data, "POSITION");
    expect_empty(&doc->skins[0].name, "skin name");
    expect_empty(&doc->skins[0].extras, "skin extras");
    expect_empty(&doc->scenes[0].name, "scene name");
    expect_empty(&doc->animations[0].name, "animation name");
    expect_empty(&doc->animations[0].extras, "animation extras");
    expect_empty(&doc->animations[0].channels[0].pointer, "channel pointer");
    ga_document_free(doc);
    free(json);
    free(uri);
}

/* Validator codes that gltfanim missed or named differently (issue 10), each as the Khronos
 * validator reports it for its own test input (glTF-Validator test/base/data/..., rewritten). */
static void test_validator_extension_and_uri_codes(void** state) {
    (void)state;
    /* buffer_view/invalid_stride_wrong_target.gltf: an index buffer view cannot have a stride. */
    char* uri = ts_data_uri("\0\0\0\0", 4);
    char* json = ts_format("{" ASSET ",\"buffers\":[{\"uri\":\"%s\",\"byteLength\":4}],"
                           "\"bufferViews\":[{\"buffer\":0,\"byteLength\":4,\"byteStride\":4,\"target\":34963}]}",
                           uri);
    warns(json, "BUFFER_VIEW_INVALID_BYTE_STRIDE", "/bufferViews/0/byteStride");
    free(json);
    json = ts_format("{" ASSET ",\"buffers\":[{\"uri\":\"%s\",\"byteLength\":4}],"
                     "\"bufferViews\":[{\"buffer\":0,\"byteLength\":4,\"target\":34963,\"byteStride\":4}]}",
                     uri);
    warns(json, "BUFFER_VIEW_INVALID_BYTE_STRIDE", "/bufferViews/0/byteStride"); /* either member order */
    free(json);
    free(uri);
    /* root/extensions_non_objects.gltf */
    warns("{" ASSET ",\"extensionsUsed\":[\"KHR_a\",\"KHR_b\"],\"extensions\":{\"KHR_a\":42,\"KHR_b\":[]}}",
          "TYPE_MISMATCH", "/extensions/KHR_a");
    warns("{" ASSET ",\"extensionsUsed\":[\"KHR_a\",\"KHR_b\"],\"extensions\":{\"KHR_a\":42,\"KHR_b\":null}}",
          "TYPE_MISMATCH", "/extensions/KHR_b");
    /* root/extensions_undeclared_wrong_pointer.gltf, and on a node */
    warns("{" ASSET ",\"extensions\":{\"EXT_undeclared_extension\":{}}}", "UNDECLARED_EXTENSION",
          "/extensions/EXT_undeclared_extension");
    warns("{" ASSET ",\"nodes\":[{\"extensions\":{\"EXT_x\":{}}}]}", "UNDECLARED_EXTENSION",
          "/nodes/0/extensions/EXT_x");
    /* KHR_mesh_quantization/primitive/non_required.gltf; it defines no extension objects */
    warns("{" ASSET ",\"extensionsUsed\":[\"KHR_mesh_quantization\"]}", "NON_REQUIRED_EXTENSION", "/extensionsUsed/0");
    warns("{" ASSET
          ",\"extensionsUsed\":[\"KHR_mesh_quantization\"],\"extensionsRequired\":[\"KHR_mesh_quantization\"],"
          "\"nodes\":[{\"extensions\":{\"KHR_mesh_quantization\":{}}}]}",
          "UNEXPECTED_EXTENSION_OBJECT", "/nodes/0/extensions/KHR_mesh_quantization");
    /* buffer/invalid_uri_scheme.gltf */
    fails("{" ASSET ",\"buffers\":[{\"uri\":\":\",\"byteLength\":1}]}", "INVALID_URI", "/buffers/0/uri");
    fails("{" ASSET ",\"buffers\":[{\"uri\":\"1a:b\",\"byteLength\":1}]}", "INVALID_URI", "/buffers/0/uri");
    /* mesh/empty_object.gltf */
    fails("{" ASSET ",\"meshes\":[{}]}", "UNDEFINED_PROPERTY", "/meshes/0");
    fails("{" ASSET ",\"meshes\":[{\"primitives\":[[]]}]}", "ARRAY_TYPE_MISMATCH", "/meshes/0/primitives");
    warns("{" ASSET ",\"meshes\":[{\"primitives\":[{\"attributes\":{}}]}]}", "EMPTY_ENTITY",
          "/meshes/0/primitives/0/attributes");
    warns("{" ASSET ",\"meshes\":[{\"primitives\":[{\"attributes\":{},\"targets\":[{}]}]}]}", "EMPTY_ENTITY",
          "/meshes/0/primitives/0/targets/0");
    /* root/undefined_used_extensions.gltf: the validator's code, not ours (UNSUPPORTED_EXTENSION_REQUIRED) */
    expect("{" ASSET ",\"extensionsRequired\":[\"KHR_extension\"]}", GA_ERROR_UNSUPPORTED, "UNSATISFIED_DEPENDENCY",
           "/extensionsRequired");
    expect("{" ASSET ",\"extensionsRequired\":[\"KHR_extension\"]}", GA_ERROR_UNSUPPORTED, "UNUSED_EXTENSION_REQUIRED",
           "/extensionsRequired/0");
    ts_diags d;
    ga_document* doc = NULL;
    ts_load_json("{" ASSET ",\"extensionsRequired\":[\"KHR_extension\"]}", &d, &doc);
    assert_false(ts_has(&d, "UNSUPPORTED_EXTENSION_REQUIRED"));
    /* a used, required, unsupported extension keeps gltfanim's code */
    expect("{" ASSET ",\"extensionsUsed\":[\"KHR_x\"],\"extensionsRequired\":[\"KHR_x\"]}", GA_ERROR_UNSUPPORTED,
           "UNSUPPORTED_EXTENSION_REQUIRED", "/extensionsRequired/0");
}

/* Referenced images (base/data/image/not_found.gltf and friends): a missing file is IO_ERROR, a bad
 * data: or scheme INVALID_URI, all at /images/i/uri and none blocking the load. */
static void test_image_uris(void** state) {
    (void)state;
    char path[1024];
    snprintf(path, sizeof path, "%s/images.gltf", GA_TEST_DATA_DIR);
    ts_diags d;
    memset(&d, 0, sizeof d);
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.diagnostic = ts_collect;
    options.diagnostic_user = &d;
    ga_document* doc = NULL;
    /* Off by default: a runtime load does not look at images. */
    assert_int_equal(ga_load_file(&options, path, &doc), GA_SUCCESS);
    assert_int_equal(d.errors, 0);
    ga_document_free(doc);
    memset(&d, 0, sizeof d);
    options.check_images = 1;
    assert_int_equal(ga_load_file(&options, path, &doc), GA_SUCCESS);
    assert_true(ts_has_at(&d, "IO_ERROR", "/images/0/uri"));
    assert_false(ts_has_at(&d, "IO_ERROR", "/images/1/uri")); /* exists */
    assert_false(ts_has_at(&d, "INVALID_URI", "/images/2/uri"));
    assert_true(ts_has_at(&d, "INVALID_URI", "/images/3/uri"));
    assert_int_equal(d.errors, 2);
    assert_int_equal(doc->error_count, 2);
    ga_document_free(doc);
    /* Not checked when told not to touch external files. */
    memset(&d, 0, sizeof d);
    options.skip_external_buffers = 1;
    assert_int_equal(ga_load_file(&options, path, &doc), GA_SUCCESS);
    assert_false(ts_has(&d, "IO_ERROR"));
    ga_document_free(doc);
    /* From memory (no base folder): data: and scheme checks still run. */
    const char* bad_scheme = "{" ASSET ",\"images\":[{\"uri\":\":\"}]}";
    memset(&d, 0, sizeof d);
    options.skip_external_buffers = 0;
    assert_int_equal(ga_load_memory(&options, bad_scheme, strlen(bad_scheme), NULL, &doc), GA_SUCCESS);
    assert_true(ts_has_at(&d, "INVALID_URI", "/images/0/uri"));
    ga_document_free(doc);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_asset),
        cmocka_unit_test(test_collections),
        cmocka_unit_test(test_indices),
        cmocka_unit_test(test_nodes),
        cmocka_unit_test(test_node_values),
        cmocka_unit_test(test_extensions),
        cmocka_unit_test(test_buffers),
        cmocka_unit_test(test_uri_policy),
        cmocka_unit_test(test_accessor_schema),
        cmocka_unit_test(test_animation_schema),
        cmocka_unit_test(test_allocation_failures),
        cmocka_unit_test(test_glb),
        cmocka_unit_test(test_non_finite_floats),
        cmocka_unit_test(test_absent_strings_are_empty),
        cmocka_unit_test(test_validator_extension_and_uri_codes),
        cmocka_unit_test(test_image_uris),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
