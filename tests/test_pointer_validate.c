/* KHR_animation_pointer validation (model/validate_pointer.c, target.c, validate.c): every rule has
 * a failing and a passing document built here, asserting the code and the JSON pointer; the
 * corpus assets give their known results; wrong types inside animatable objects do not block
 * loading. */
#include "test_support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- documents: one buffer with fixed accessors ---------------------------------------------- */

/* Accessors: 0 times [0, 1] | 1 SCALAR x2 | 2 VEC2 x2 | 3 VEC3 x2 (with bounds, also POSITION) |
 * 4 VEC4 x2 | 5 SCALAR UNSIGNED_BYTE x2 | 6 SCALAR x6 (2 keys, CUBICSPLINE) | 7 SCALAR x4 (2 keys x 2
 * targets) | 8 SCALAR x3 | 9 SCALAR UNSIGNED_BYTE normalized x2 */
enum { TIMES, SCALAR2, VEC2, VEC3, VEC4, UBYTE2, SCALAR6, SCALAR4, SCALAR3, UBYTE_NORM2 };

static char* make_doc(const char* objects, const char* animations) {
    float data[64];
    memset(data, 0, sizeof data);
    data[1] = 1.0f;                                             /* times */
    for (int i = 2; i < 2 + 2 + 4 + 6 + 8; i++) data[i] = 0.5f; /* floats of accessors 1..4 */
    for (int i = 22; i < 22 + 6 + 4 + 3; i++) data[i] = 0.25f;  /* accessors 6..8 */
    unsigned char bytes[8] = {0, 1, 0, 255, 0, 0, 0, 0};
    unsigned char bin[64 * 4 + 8];
    memcpy(bin, data, sizeof data);
    memcpy(bin + sizeof data, bytes, sizeof bytes);
    char* uri = ts_data_uri(bin, sizeof bin);
    char* json = ts_format(
        "{\"asset\":{\"version\":\"2.0\"},\"extensionsUsed\":[\"KHR_animation_pointer\",\"KHR_lights_punctual\","
        "\"KHR_node_visibility\",\"KHR_texture_transform\",\"KHR_materials_ior\"],"
        "\"buffers\":[{\"byteLength\":%zu,\"uri\":\"%s\"}],"
        "\"bufferViews\":[{\"buffer\":0,\"byteLength\":256},{\"buffer\":0,\"byteOffset\":256,\"byteLength\":8}],"
        "\"accessors\":["
        "{\"bufferView\":0,\"byteOffset\":0,\"componentType\":5126,\"count\":2,\"type\":\"SCALAR\",\"min\":[0],"
        "\"max\":[1]},"
        "{\"bufferView\":0,\"byteOffset\":8,\"componentType\":5126,\"count\":2,\"type\":\"SCALAR\"},"
        "{\"bufferView\":0,\"byteOffset\":16,\"componentType\":5126,\"count\":2,\"type\":\"VEC2\"},"
        "{\"bufferView\":0,\"byteOffset\":32,\"componentType\":5126,\"count\":2,\"type\":\"VEC3\","
        "\"min\":[0.5,0.5,0.5],\"max\":[0.5,0.5,0.5]},"
        "{\"bufferView\":0,\"byteOffset\":56,\"componentType\":5126,\"count\":2,\"type\":\"VEC4\"},"
        "{\"bufferView\":1,\"componentType\":5121,\"count\":2,\"type\":\"SCALAR\"},"
        "{\"bufferView\":0,\"byteOffset\":88,\"componentType\":5126,\"count\":6,\"type\":\"SCALAR\"},"
        "{\"bufferView\":0,\"byteOffset\":112,\"componentType\":5126,\"count\":4,\"type\":\"SCALAR\"},"
        "{\"bufferView\":0,\"byteOffset\":128,\"componentType\":5126,\"count\":3,\"type\":\"SCALAR\"},"
        "{\"bufferView\":1,\"byteOffset\":2,\"componentType\":5121,\"normalized\":true,\"count\":2,"
        "\"type\":\"SCALAR\"}],"
        "%s%s\"animations\":[%s]}",
        sizeof bin, uri, objects, *objects ? "," : "", animations);
    free(uri);
    return json;
}

/* One animation with one sampler per channel: "pointer|accessor|interpolation" triples. */
static char* make_animation(const char* const* channels, int count) {
    char samplers[4096] = "", targets[8192] = "";
    for (int i = 0; i < count; i++) {
        char pointer[160], interpolation[16] = "LINEAR";
        int output = 0;
        const char* spec = channels[i];
        const char* bar = strchr(spec, '|');
        assert_non_null(bar);
        snprintf(pointer, sizeof pointer, "%.*s", (int)(bar - spec), spec);
        sscanf(bar + 1, "%d|%15s", &output, interpolation);
        char one[512];
        snprintf(one, sizeof one, "%s{\"input\":0,\"output\":%d,\"interpolation\":\"%s\"}", i ? "," : "", output,
                 interpolation);
        strcat(samplers, one);
        if (strncmp(pointer, "classic:", 8) == 0) { /* "classic:NODE:PATH" */
            int node = 0;
            char path[32] = "";
            sscanf(pointer + 8, "%d:%31s", &node, path);
            snprintf(one, sizeof one, "%s{\"sampler\":%d,\"target\":{\"node\":%d,\"path\":\"%s\"}}", i ? "," : "", i,
                     node, path);
        } else {
            snprintf(one, sizeof one,
                     "%s{\"sampler\":%d,\"target\":{\"path\":\"pointer\",\"extensions\":{\"KHR_animation_pointer\":"
                     "{\"pointer\":\"%s\"}}}}",
                     i ? "," : "", i, pointer);
        }
        strcat(targets, one);
    }
    return ts_format("{\"samplers\":[%s],\"channels\":[%s]}", samplers, targets);
}

/* Loads (lenient: loading may continue past errors) and validates; the diagnostics of ga_validate
 * land in *d. */
static void check(const char* objects, const char* const* channels, int count, ts_diags* d) {
    char* animation = make_animation(channels, count);
    char* json = make_doc(objects, animation);
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.skip_validation = 1;
    ts_diags load;
    memset(&load, 0, sizeof load);
    options.diagnostic = ts_collect;
    options.diagnostic_user = &load;
    ga_document* doc = NULL;
    ga_result r = ga_load_memory(&options, json, strlen(json), NULL, &doc);
    if (r != GA_SUCCESS || load.errors) {
        printf("load: %s\n%s\n", ga_result_string(r), json);
        ts_print(&load);
        fail();
    }
    memset(d, 0, sizeof *d);
    ga_validate(doc, NULL, ts_collect, d);
    ga_document_free(doc);
    free(json);
    free(animation);
}

#define PTR_AT(c) "/animations/0/channels/" #c "/target/extensions/KHR_animation_pointer/pointer"

static void expect_only(const ts_diags* d, const char* code, const char* pointer) {
    if (d->errors == 1 && ts_has_at(d, code, pointer)) return;
    printf("expected exactly %s at %s, got:\n", code, pointer);
    ts_print(d);
    fail();
}

static void expect_clean(const ts_diags* d) {
    if (d->errors == 0) return;
    printf("expected no errors, got:\n");
    ts_print(d);
    fail();
}

static const char* const MATERIALS =
    "\"textures\":[{}],\"materials\":[{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0,"
    "\"extensions\":{\"KHR_texture_transform\":{}}}},\"normalTexture\":{\"index\":0},"
    "\"extensions\":{\"KHR_materials_ior\":{}}},{}]";

/* ---- rules --------------------------------------------------------------------------------- */

/* The object exists and the pointer names an animatable property (KHR_ANIMATION_POINTER_UNRESOLVED_TARGET). */
static void test_target_not_found(void** state) {
    (void)state;
    ts_diags d;
    const char* const bad_index[] = {"/materials/2/alphaCutoff|1"};
    check(MATERIALS, bad_index, 1, &d);
    expect_only(&d, "KHR_ANIMATION_POINTER_UNRESOLVED_TARGET", PTR_AT(0));
    const char* const bad_property[] = {"/materials/0/normalTexture/offset|2"};
    check(MATERIALS, bad_property, 1, &d);
    expect_only(&d, "KHR_ANIMATION_POINTER_UNRESOLVED_TARGET", PTR_AT(0));
    const char* const read_only[] = {"/materials/0/doubleSided|5|STEP"};
    check(MATERIALS, read_only, 1, &d);
    expect_only(&d, "KHR_ANIMATION_POINTER_UNRESOLVED_TARGET", PTR_AT(0));
    const char* const component[] = {"/materials/0/pbrMetallicRoughness/baseColorFactor/1|1"};
    check(MATERIALS, component, 1, &d);
    expect_only(&d, "KHR_ANIMATION_POINTER_UNRESOLVED_TARGET", PTR_AT(0));
    const char* const mesh_weights[] = {"/meshes/0/weights|1"};
    check("\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":3},\"targets\":[{\"POSITION\":3}]}]}]",
          mesh_weights, 1, &d);
    expect_only(&d, "KHR_ANIMATION_POINTER_UNRESOLVED_TARGET", PTR_AT(0));
    const char* const camera[] = {"/cameras/1/perspective/yfov|1"};
    check("\"cameras\":[{\"type\":\"perspective\",\"perspective\":{\"yfov\":1,\"znear\":0.1}}]", camera, 1, &d);
    expect_only(&d, "KHR_ANIMATION_POINTER_UNRESOLVED_TARGET", PTR_AT(0));

    const char* const good[] = {"/materials/1/alphaCutoff|1", "/cameras/0/perspective/yfov|1",
                                "/materials/0/pbrMetallicRoughness/baseColorFactor|4"};
    check("\"materials\":[{},{}],\"cameras\":[{\"type\":\"perspective\",\"perspective\":{\"yfov\":1,\"znear\":0.1}}]",
          good, 3, &d);
    expect_clean(&d);
}

/* Defined, or defaulted with its enclosing object present (KHR_ANIMATION_POINTER_TARGET_UNDEFINED). */
static void test_target_undefined(void** state) {
    (void)state;
    ts_diags d;
    const char* const no_transform[] = {"/materials/0/normalTexture/extensions/KHR_texture_transform/offset|2"};
    check(MATERIALS, no_transform, 1, &d);
    expect_only(&d, "KHR_ANIMATION_POINTER_TARGET_UNDEFINED", PTR_AT(0));
    const char* const no_texture[] = {"/materials/1/occlusionTexture/strength|1"};
    check(MATERIALS, no_texture, 1, &d);
    expect_only(&d, "KHR_ANIMATION_POINTER_TARGET_UNDEFINED", PTR_AT(0));
    const char* const no_texture_info[] = {
        "/materials/1/pbrMetallicRoughness/baseColorTexture/extensions/KHR_texture_transform/rotation|1"};
    check(MATERIALS, no_texture_info, 1, &d);
    expect_only(&d, "KHR_ANIMATION_POINTER_TARGET_UNDEFINED", PTR_AT(0));
    const char* const no_extension[] = {"/materials/1/extensions/KHR_materials_ior/ior|1"};
    check(MATERIALS, no_extension, 1, &d);
    expect_only(&d, "KHR_ANIMATION_POINTER_TARGET_UNDEFINED", PTR_AT(0));
    static const char* const LIGHTS = "\"extensions\":{\"KHR_lights_punctual\":{\"lights\":[{\"type\":\"point\"},"
                                      "{\"type\":\"spot\",\"range\":4,\"spot\":{}}]}}";
    const char* const no_range[] = {"/extensions/KHR_lights_punctual/lights/0/range|1"};
    check(LIGHTS, no_range, 1, &d);
    expect_only(&d, "KHR_ANIMATION_POINTER_TARGET_UNDEFINED", PTR_AT(0));
    const char* const no_spot[] = {"/extensions/KHR_lights_punctual/lights/0/spot/outerConeAngle|1"};
    check(LIGHTS, no_spot, 1, &d);
    expect_only(&d, "KHR_ANIMATION_POINTER_TARGET_UNDEFINED", PTR_AT(0));
    static const char* const CAMERA =
        "\"cameras\":[{\"type\":\"perspective\",\"perspective\":{\"yfov\":1,\"znear\":0.1}}]";
    const char* const no_zfar[] = {"/cameras/0/perspective/zfar|1"};
    check(CAMERA, no_zfar, 1, &d);
    expect_only(&d, "KHR_ANIMATION_POINTER_TARGET_UNDEFINED", PTR_AT(0));
    const char* const no_visibility[] = {"/nodes/0/extensions/KHR_node_visibility/visible|5|STEP"};
    check("\"nodes\":[{}]", no_visibility, 1, &d);
    expect_only(&d, "KHR_ANIMATION_POINTER_TARGET_UNDEFINED", PTR_AT(0));

    const char* const good[] = {"/materials/0/pbrMetallicRoughness/baseColorTexture/extensions/"
                                "KHR_texture_transform/offset|2",
                                "/materials/0/normalTexture/scale|1",
                                "/materials/0/pbrMetallicRoughness/metallicFactor|1",
                                "/materials/1/pbrMetallicRoughness/roughnessFactor|1" /* its defaults apply */,
                                "/materials/0/extensions/KHR_materials_ior/ior|1",
                                "/extensions/KHR_lights_punctual/lights/1/range|1",
                                "/extensions/KHR_lights_punctual/lights/1/spot/outerConeAngle|1",
                                "/extensions/KHR_lights_punctual/lights/0/intensity|1",
                                "/nodes/0/extensions/KHR_node_visibility/visible|5|STEP"};
    check("\"nodes\":[{\"extensions\":{\"KHR_node_visibility\":{}}}],\"textures\":[{}],\"materials\":[{"
          "\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0,\"extensions\":{\"KHR_texture_transform\":{}}}},"
          "\"normalTexture\":{\"index\":0},\"extensions\":{\"KHR_materials_ior\":{}}},{}],"
          "\"extensions\":{\"KHR_lights_punctual\":{\"lights\":[{\"type\":\"point\"},"
          "{\"type\":\"spot\",\"range\":4,\"spot\":{}}]}}",
          good, 9, &d);
    expect_clean(&d);
    const char* const zfar[] = {"/cameras/0/perspective/zfar|1"};
    check("\"cameras\":[{\"type\":\"perspective\",\"perspective\":{\"yfov\":1,\"znear\":0.1,\"zfar\":9}}]", zfar, 1,
          &d);
    expect_clean(&d);
}

/* Output accessor type and component type (KHR_ANIMATION_POINTER_TYPE_MISMATCH). */
static void test_type_mismatch(void** state) {
    (void)state;
    ts_diags d;
    const char* const vec3[] = {"/materials/0/pbrMetallicRoughness/baseColorFactor|3"};
    check(MATERIALS, vec3, 1, &d);
    expect_only(&d, "KHR_ANIMATION_POINTER_TYPE_MISMATCH", "/animations/0/channels/0/sampler");
    const char* const scalar[] = {"/materials/0/emissiveFactor|1"};
    check(MATERIALS, scalar, 1, &d);
    expect_only(&d, "KHR_ANIMATION_POINTER_TYPE_MISMATCH", "/animations/0/channels/0/sampler");
    static const char* const VISIBLE = "\"nodes\":[{\"extensions\":{\"KHR_node_visibility\":{\"visible\":false}}}]";
    const char* const float_bool[] = {"/nodes/0/extensions/KHR_node_visibility/visible|1|STEP"};
    check(VISIBLE, float_bool, 1, &d);
    expect_only(&d, "KHR_ANIMATION_POINTER_TYPE_MISMATCH", "/animations/0/channels/0/sampler");

    const char* const good[] = {"/materials/0/pbrMetallicRoughness/baseColorFactor|4", "/materials/0/emissiveFactor|3",
                                "/materials/0/alphaCutoff|9" /* normalized u8 decodes to a float */};
    check(MATERIALS, good, 3, &d);
    expect_clean(&d);
    const char* const bools[] = {"/nodes/0/extensions/KHR_node_visibility/visible|5|STEP"};
    check(VISIBLE, bools, 1, &d);
    expect_clean(&d);
}

/* int and bool: STEP only (KHR_ANIMATION_POINTER_INTERPOLATION). */
static void test_interpolation(void** state) {
    (void)state;
    ts_diags d;
    static const char* const VISIBLE = "\"nodes\":[{\"extensions\":{\"KHR_node_visibility\":{}}}]";
    const char* const linear[] = {"/nodes/0/extensions/KHR_node_visibility/visible|5|LINEAR"};
    check(VISIBLE, linear, 1, &d);
    expect_only(&d, "KHR_ANIMATION_POINTER_INTERPOLATION", "/animations/0/channels/0/sampler");
    const char* const step[] = {"/nodes/0/extensions/KHR_node_visibility/visible|5|STEP",
                                "/materials/0/alphaCutoff|1|STEP", "/materials/0/emissiveFactor|3|LINEAR"};
    check("\"nodes\":[{\"extensions\":{\"KHR_node_visibility\":{}}}],\"materials\":[{}]", step, 3, &d);
    expect_clean(&d);
}

/* Output count: keys x components (x3 cubic); float[]: keys x morph targets
 * (ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT, from validate.c). */
static void test_output_count(void** state) {
    (void)state;
    ts_diags d;
    const char* const cubic_bad[] = {"/materials/0/alphaCutoff|1|CUBICSPLINE"};
    check("\"materials\":[{}]", cubic_bad, 1, &d);
    expect_only(&d, "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT", "/animations/0/channels/0/sampler");
    const char* const cubic_good[] = {"/materials/0/alphaCutoff|6|CUBICSPLINE"};
    check("\"materials\":[{}]", cubic_good, 1, &d);
    expect_clean(&d);
    static const char* const MORPH =
        "\"nodes\":[{\"mesh\":0}],\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":3},\"targets\":["
        "{\"POSITION\":3},{\"POSITION\":3}]}]}]";
    const char* const weights_bad[] = {"/nodes/0/weights|8"};
    check(MORPH, weights_bad, 1, &d);
    expect_only(&d, "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT", "/animations/0/channels/0/sampler");
    const char* const weights_one[] = {"/nodes/0/weights/1|1"};
    check(MORPH, weights_one, 1, &d);
    expect_clean(&d);
    const char* const weights_whole[] = {"/nodes/0/weights|7"};
    check(MORPH, weights_whole, 1, &d);
    expect_clean(&d);
}

/* No rotation or scale pointer on a node with `matrix` (ANIMATION_CHANNEL_TARGET_NODE_MATRIX, from
 * validate.c); translation stays allowed. */
static void test_matrix_node(void** state) {
    (void)state;
    ts_diags d;
    static const char* const NODE = "\"nodes\":[{\"matrix\":[2,0,0,0,0,2,0,0,0,0,2,0,0,0,0,1]}]";
    const char* const scale[] = {"/nodes/0/scale|3"};
    check(NODE, scale, 1, &d);
    expect_only(&d, "ANIMATION_CHANNEL_TARGET_NODE_MATRIX", PTR_AT(0));
    const char* const translation[] = {"/nodes/0/translation|3"};
    check(NODE, translation, 1, &d);
    expect_clean(&d);
}

/* One property per animation: identical pointers, an array and one of its elements, a pointer and a
 * classic channel (ANIMATION_DUPLICATE_TARGETS at the earlier channel's target). */
static void test_duplicate_targets(void** state) {
    (void)state;
    ts_diags d;
    const char* const same[] = {"/materials/0/alphaCutoff|1", "/materials/1/alphaCutoff|1",
                                "/materials/0/alphaCutoff|1"};
    check("\"materials\":[{},{}]", same, 3, &d);
    expect_only(&d, "ANIMATION_DUPLICATE_TARGETS", "/animations/0/channels/0/target");
    const char* const light[] = {"/extensions/KHR_lights_punctual/lights/0/color|3",
                                 "/extensions/KHR_lights_punctual/lights/0/color|3"};
    check("\"extensions\":{\"KHR_lights_punctual\":{\"lights\":[{\"type\":\"point\"}]}}", light, 2, &d);
    expect_only(&d, "ANIMATION_DUPLICATE_TARGETS", "/animations/0/channels/0/target");
    static const char* const MORPH =
        "\"nodes\":[{\"mesh\":0}],\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":3},\"targets\":["
        "{\"POSITION\":3},{\"POSITION\":3}]}]}]";
    const char* const array_element[] = {"/nodes/0/weights|7", "/nodes/0/weights/1|1"};
    check(MORPH, array_element, 2, &d);
    expect_only(&d, "ANIMATION_DUPLICATE_TARGETS", "/animations/0/channels/0/target");
    const char* const classic[] = {"classic:0:translation|3", "/nodes/0/translation|3"};
    check("\"nodes\":[{}]", classic, 2, &d);
    expect_only(&d, "ANIMATION_DUPLICATE_TARGETS", "/animations/0/channels/0/target");

    const char* const distinct[] = {"/materials/0/alphaCutoff|1", "/materials/1/alphaCutoff|1",
                                    "/materials/0/emissiveFactor|3"};
    check("\"materials\":[{},{}]", distinct, 3, &d);
    expect_clean(&d);
    const char* const elements[] = {"/nodes/0/weights/0|1", "/nodes/0/weights/1|1", "classic:0:rotation|4",
                                    "/nodes/0/translation|3"};
    check(MORPH, elements, 4, &d);
    expect_clean(&d);
}

/* A wrong type inside an animatable object is an error with its pointer, and the load goes on with
 * the default value. */
static void test_lenient_objects(void** state) {
    (void)state;
    static const char json[] =
        "{\"asset\":{\"version\":\"2.0\"},\"extensionsUsed\":[\"KHR_lights_punctual\",\"KHR_node_visibility\"],"
        "\"nodes\":[{\"extensions\":{\"KHR_node_visibility\":{\"visible\":1},\"KHR_lights_punctual\":{\"light\":3}}}],"
        "\"extensions\":{\"KHR_lights_punctual\":{\"lights\":[{\"type\":\"spot\",\"color\":[1,2],\"spot\":{"
        "\"outerConeAngle\":\"x\"}}]}},"
        "\"cameras\":[{\"type\":\"perspective\",\"perspective\":{\"yfov\":\"wide\",\"znear\":0.1}}],"
        "\"materials\":[{\"alphaMode\":\"SOMETIMES\",\"pbrMetallicRoughness\":{\"baseColorFactor\":[1,\"a\",1,1]},"
        "\"emissiveFactor\":2}]}";
    ts_diags d;
    memset(&d, 0, sizeof d);
    ga_document* doc = NULL;
    assert_int_equal(ts_load_json(json, &d, &doc), GA_SUCCESS);
    assert_non_null(doc);
    assert_true(ts_has_at(&d, "TYPE_MISMATCH", "/nodes/0/extensions/KHR_node_visibility/visible"));
    assert_true(ts_has_at(&d, "UNRESOLVED_REFERENCE", "/nodes/0/extensions/KHR_lights_punctual/light"));
    assert_true(ts_has_at(&d, "ARRAY_LENGTH_NOT_IN_LIST", "/extensions/KHR_lights_punctual/lights/0/color"));
    assert_true(ts_has_at(&d, "TYPE_MISMATCH", "/extensions/KHR_lights_punctual/lights/0/spot/outerConeAngle"));
    assert_true(ts_has_at(&d, "TYPE_MISMATCH", "/cameras/0/perspective/yfov"));
    assert_true(ts_has_at(&d, "VALUE_NOT_IN_LIST", "/materials/0/alphaMode"));
    assert_true(ts_has_at(&d, "ARRAY_TYPE_MISMATCH", "/materials/0/pbrMetallicRoughness/baseColorFactor/1"));
    assert_true(ts_has_at(&d, "TYPE_MISMATCH", "/materials/0/emissiveFactor"));
    assert_int_equal(doc->error_count, 8);
    /* defaults kept, presence says what the JSON defined */
    assert_int_equal(doc->node_extensions[0].visible, 1);
    assert_true(doc->node_extensions[0].has_visibility && !doc->node_extensions[0].has_visible);
    assert_int_equal(doc->node_extensions[0].light, -1);
    assert_int_equal(doc->light_count, 1);
    assert_true(doc->lights[0].color[1] == 1.0f && !doc->lights[0].has_color);
    assert_true(doc->lights[0].has_spot && !doc->lights[0].has_outer_cone_angle);
    assert_float_equal(doc->lights[0].outer_cone_angle, 0.785398163f, 1e-7f);
    assert_int_equal(doc->cameras[0].type, GA_CAMERA_PERSPECTIVE);
    assert_false(doc->cameras[0].perspective.has_yfov);
    assert_true(doc->cameras[0].perspective.has_znear);
    assert_true(doc->materials[0].base_color_factor[1] == 1.0f && !doc->materials[0].has_base_color_factor);
    assert_true(doc->materials[0].has_pbr_metallic_roughness);
    assert_int_equal(doc->materials[0].alpha_mode, GA_ALPHA_OPAQUE);
    assert_string_equal(doc->materials[0].name.data, "");
    ga_document_free(doc);

    /* the same codes elsewhere still block */
    static const char blocking[] = "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{\"translation\":[1,\"a\",1]}]}";
    memset(&d, 0, sizeof d);
    doc = NULL;
    assert_int_not_equal(ts_load_json(blocking, &d, &doc), GA_SUCCESS);
    assert_null(doc);
}

/* The public resolver answers as validation does. */
static void test_resolve_api(void** state) {
    (void)state;
    static const char json[] =
        "{\"asset\":{\"version\":\"2.0\"},\"extensionsUsed\":[\"KHR_node_visibility\"],\"nodes\":[{\"extensions\":"
        "{\"KHR_node_visibility\":{}}}],\"materials\":[{}],\"cameras\":[{\"type\":\"orthographic\","
        "\"orthographic\":{\"xmag\":1,\"ymag\":1,\"znear\":0,\"zfar\":9}}]}";
    ts_diags d;
    ga_document* doc = NULL;
    assert_int_equal(ts_load_json(json, &d, &doc), GA_SUCCESS);
    ga_pointer_target t;
    const char* p = "/materials/0/emissiveFactor";
    assert_int_equal(ga_document_resolve_pointer(doc, p, strlen(p), &t), GA_SUCCESS);
    assert_int_equal(t.status, GA_POINTER_RESOLVED);
    assert_string_equal(t.object, "material");
    assert_int_equal(t.index, 0);
    assert_string_equal(t.type, "float3");
    assert_int_equal(t.components, 3);
    assert_string_equal(t.property, "/materials/{}/emissiveFactor");
    assert_string_equal(t.reason, "");
    p = "/nodes/0/extensions/KHR_node_visibility/visible";
    assert_int_equal(ga_document_resolve_pointer(doc, p, strlen(p), &t), GA_SUCCESS);
    assert_int_equal(t.status, GA_POINTER_RESOLVED);
    assert_string_equal(t.type, "bool");
    assert_true(t.interpolations == 1u << GA_INTERPOLATION_STEP);
    p = "/cameras/0/orthographic/zfar";
    assert_int_equal(ga_document_resolve_pointer(doc, p, strlen(p), &t), GA_SUCCESS);
    assert_int_equal(t.status, GA_POINTER_RESOLVED);
    assert_string_equal(t.object, "camera");
    p = "/cameras/0/perspective/yfov";
    assert_int_equal(ga_document_resolve_pointer(doc, p, strlen(p), &t), GA_SUCCESS);
    assert_int_equal(t.status, GA_POINTER_UNDEFINED);
    assert_string_equal(t.reason, "its enclosing object is absent");
    p = "/materials/3/alphaCutoff";
    assert_int_equal(ga_document_resolve_pointer(doc, p, strlen(p), &t), GA_SUCCESS);
    assert_int_equal(t.status, GA_POINTER_UNRESOLVED);
    assert_string_equal(t.reason, "material index out of range");
    assert_int_equal(t.index, -1);
    assert_string_equal(ga_pointer_status_name(GA_POINTER_UNDEFINED), "undefined");
    assert_int_equal(ga_document_resolve_pointer(NULL, p, strlen(p), &t), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_document_resolve_pointer(doc, NULL, 3, &t), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_document_resolve_pointer(doc, NULL, 0, &t), GA_SUCCESS);
    assert_int_equal(t.status, GA_POINTER_ABSENT);
    ga_document_free(doc);
}

/* ---- corpus ------------------------------------------------------------------------------------ */

static void validate_file(const char* relative, ts_diags* d) {
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", ts_corpus_dir(), relative);
    size_t size = 0;
    void* data = ts_read_file(path, &size);
    if (!data) fail_msg("cannot read %s", path);
    char dir[1024];
    snprintf(dir, sizeof dir, "%s", path);
    char* slash = strrchr(dir, '/');
    if (slash) *slash = 0;
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.skip_validation = 1;
    ts_diags load;
    memset(&load, 0, sizeof load);
    options.diagnostic = ts_collect;
    options.diagnostic_user = &load;
    ga_document* doc = NULL;
    ga_result r = ga_load_memory(&options, data, size, dir, &doc);
    if (r != GA_SUCCESS) {
        ts_print(&load);
        fail_msg("%s: %s", relative, ga_result_string(r));
    }
    memset(d, 0, sizeof *d);
    ga_validate(doc, NULL, ts_collect, d);
    d->errors += load.errors;
    ga_document_free(doc);
    free(data);
}

static void test_corpus_assets(void** state) {
    (void)state;
    if (!ts_corpus_available()) skip();
    static const char* const valid[] = {"pointer/ptr_s201.gltf",
                                        "pointer/ptr_s201.glb",
                                        "pointer/ptr_s202.gltf",
                                        "pointer/ptr_s203.gltf",
                                        "pointer/ptr_s204.gltf",
                                        "pointer/ptr_s205.gltf",
                                        "pointer/ptr_s205.glb",
                                        "pointer/ptr_s206.gltf",
                                        "pointer/ptr_s207.gltf",
                                        "pointer/ptr_s208.gltf",
                                        "pointer/real/unitygltf_AnimateAllTheThings/AnimateAllTheThings_ratified.gltf"};
    ts_diags d;
    for (size_t i = 0; i < sizeof valid / sizeof valid[0]; i++) {
        validate_file(valid[i], &d);
        if (d.errors) {
            ts_print(&d);
            fail_msg("%s: %zu errors", valid[i], d.errors);
        }
    }
    /* the pre-ratification original: exactly its three known problems */
    validate_file("pointer/real/unitygltf_AnimateAllTheThings/24_animation_pointer.gltf", &d);
    if (d.errors != 3) ts_print(&d);
    assert_int_equal(d.errors, 3);
    assert_true(ts_has_at(&d, "KHR_ANIMATION_POINTER_UNRESOLVED_TARGET", PTR_AT(40)));
    assert_true(ts_has_at(&d, "ANIMATION_DUPLICATE_TARGETS", "/animations/0/channels/51/target"));
    assert_true(ts_has_at(&d, "KHR_ANIMATION_POINTER_UNRESOLVED_TARGET", PTR_AT(69)));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_target_not_found),  cmocka_unit_test(test_target_undefined),
        cmocka_unit_test(test_type_mismatch),     cmocka_unit_test(test_interpolation),
        cmocka_unit_test(test_output_count),      cmocka_unit_test(test_matrix_node),
        cmocka_unit_test(test_duplicate_targets), cmocka_unit_test(test_lenient_objects),
        cmocka_unit_test(test_resolve_api),       cmocka_unit_test(test_corpus_assets),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
