/* KHR_animation_pointer at runtime: rig properties, pointer tracks in raw clips and clips, sampling
 * per value type and interpolation, pointers and classic channels on the same node giving the same
 * bits, NaN and out-of-range key values, the property API's argument checks, and the mixer blending
 * property clips. Expected values are
 * computed here from the glTF formulas (Appendix C), independently of the library. */
#include "rt_fixture.h"

#include <math.h>

#define P_METALLIC "/materials/0/pbrMetallicRoughness/metallicFactor"
#define P_ROUGHNESS "/materials/0/pbrMetallicRoughness/roughnessFactor"
#define P_BASE_COLOR "/materials/0/pbrMetallicRoughness/baseColorFactor"
#define P_EMISSIVE "/materials/0/emissiveFactor"
#define P_TRANSFORM "/materials/0/pbrMetallicRoughness/baseColorTexture/extensions/KHR_texture_transform"
#define P_OFFSET P_TRANSFORM "/offset"
#define P_COLOR "/extensions/KHR_lights_punctual/lights/0/color"
#define P_ANISOTROPY "/materials/0/extensions/KHR_materials_anisotropy/anisotropyRotation"
#define P_YFOV "/cameras/0/perspective/yfov"
#define P_INTENSITY "/extensions/KHR_lights_punctual/lights/0/intensity"
#define P_VISIBLE "/nodes/0/extensions/KHR_node_visibility/visible"

/* The objects the pointers address: a material with a transformed base colour texture and
 * anisotropy, a perspective camera, a point light, a visible node 0 (camera + light) and node 1 with a
 * mesh of 3 morph targets (weights 0.1 0.2 0.3). `animations` is the JSON array text. */
static ga_document* objects_document(rt_builder* b, const char* animations) {
    const float positions[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    int p = rt_floats(b, positions, 3, "VEC3");
    char* rest = ts_format(
        "\"extensionsUsed\":[\"KHR_animation_pointer\",\"KHR_texture_transform\",\"KHR_materials_anisotropy\","
        "\"KHR_lights_punctual\",\"KHR_node_visibility\"],"
        "\"extensions\":{\"KHR_lights_punctual\":{\"lights\":[{\"type\":\"point\"}]}},"
        "\"textures\":[{}],"
        "\"materials\":[{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0,\"extensions\":"
        "{\"KHR_texture_transform\":{}}}},\"emissiveFactor\":[0,0,0],"
        "\"extensions\":{\"KHR_materials_anisotropy\":{}}}],"
        "\"cameras\":[{\"type\":\"perspective\",\"perspective\":{\"yfov\":0.8,\"znear\":0.1}}],"
        "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":%d},\"material\":0,\"targets\":[{\"POSITION\":%d},"
        "{\"POSITION\":%d},{\"POSITION\":%d}]}],\"weights\":[0.1,0.2,0.3]}],"
        "\"nodes\":[{\"camera\":0,\"children\":[1],\"extensions\":{\"KHR_node_visibility\":{\"visible\":true},"
        "\"KHR_lights_punctual\":{\"light\":0}}},{\"mesh\":0,\"translation\":[1,2,3]},"
        "{\"matrix\":[2,0,0,0,0,2,0,0,0,0,2,0,5,6,7,1]}],"
        "\"scenes\":[{\"nodes\":[0,2]}],\"animations\":%s",
        p, p, p, p, animations);
    ga_document* doc = rt_load(b, rest);
    free(rest);
    return doc;
}

/* A pointer channel (JSON text) of sampler `sampler`. */
static char* pointer_channel(int sampler, const char* pointer) {
    return ts_format("{\"sampler\":%d,\"target\":{\"path\":\"pointer\",\"extensions\":{\"KHR_animation_pointer\":"
                     "{\"pointer\":\"%s\"}}}}",
                     sampler, pointer);
}

/* The value of `pointer` in the pose; returns its width (fails the test when not a rig property). */
static uint32_t property(const rt_runtime* r, const char* pointer, float* out, uint32_t capacity) {
    const int32_t index = ga_rig_find_property(r->rig, pointer);
    if (index < 0) fail_msg("%s is not a rig property", pointer);
    ga_property_info info;
    assert_int_equal(ga_rig_property(r->rig, (uint32_t)index, &info), GA_SUCCESS);
    assert_int_equal(ga_pose_property(r->rig, &r->pose, (uint32_t)index, out, capacity), GA_SUCCESS);
    return info.width;
}

static float property1(const rt_runtime* r, const char* pointer) {
    float value[4];
    assert_int_equal(property(r, pointer, value, 4), 1);
    return value[0];
}

/* Hermite spline of Appendix C in double: tangents scaled by the segment duration. */
static double hermite(double v0, double b0, double v1, double a1, double u, double segment) {
    const double u2 = u * u, u3 = u2 * u;
    return (2 * u3 - 3 * u2 + 1) * v0 + segment * (u3 - 2 * u2 + u) * b0 + (-2 * u3 + 3 * u2) * v1 +
           segment * (u3 - u2) * a1;
}

/* ---- value types and interpolation modes ---------------------------------------------------- */

/* One animation over material, texture transform, camera, light and visibility properties: every
 * float kind with LINEAR, STEP and CUBICSPLINE, normalized outputs (u16, i8 with -128), plain
 * unsigned bytes for a float3 (STEP), bool from unsigned bytes 0 / 2 / 255. (The Object Model has
 * no animatable int property: KHR_texture_transform texCoord is not in it.) */
static ga_document* typed_document(void) {
    rt_builder* b = calloc(1, sizeof *b);
    const float times[] = {0.0f, 1.0f, 2.0f}, times2[] = {0.5f, 1.5f};
    const float metallic[] = {0.0f, 1.0f, 0.5f};
    const float base_color[] = {1, 0, 0, 1, 0, 1, 0.5f, 0, 0, 0, 1, 1};
    const float emissive[] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    /* cubic offset: per key in-tangent, value, out-tangent (VEC2) */
    const float offset[] = {0, 0, 1, 2, 3, 4, -1, -2, 0.5f, 0.25f, 0, 0};
    const unsigned short roughness[] = {0, 65535, 32768};
    const signed char anisotropy[] = {-128, 127};
    const unsigned char color[] = {0, 3, 1, 2, 2, 2, 255, 0, 7}; /* plain integers */
    const unsigned char visible[] = {0, 2, 255};
    /* yfov: CUBICSPLINE over keys 0.5 and 1.5 (in-tangent, value, out-tangent per key) */
    const float yfov[] = {0, 0.5f, 1.0f, -1.0f, 0.75f, 0}, intensity[] = {10.0f, 20.0f};
    int in = rt_floats(b, times, 3, "SCALAR"), in2 = rt_floats(b, times2, 2, "SCALAR");
    int a_metallic = rt_floats(b, metallic, 3, "SCALAR"), a_base = rt_floats(b, base_color, 3, "VEC4");
    int a_emissive = rt_floats(b, emissive, 3, "VEC3"), a_offset = rt_floats(b, offset, 6, "VEC2");
    int a_rough = rt_accessor(b, roughness, sizeof roughness, 5123, 3, "SCALAR", "\"normalized\":true");
    int a_aniso = rt_accessor(b, anisotropy, sizeof anisotropy, 5120, 2, "SCALAR", "\"normalized\":true");
    int a_color = rt_accessor(b, color, sizeof color, 5121, 3, "VEC3", "");
    int a_visible = rt_accessor(b, visible, sizeof visible, 5121, 3, "SCALAR", "");
    int a_yfov = rt_floats(b, yfov, 6, "SCALAR"), a_intensity = rt_floats(b, intensity, 2, "SCALAR");
    const char* pointers[] = {P_METALLIC,   P_BASE_COLOR, P_EMISSIVE, P_OFFSET, P_ROUGHNESS,
                              P_ANISOTROPY, P_COLOR,      P_VISIBLE,  P_YFOV,   P_INTENSITY};
    char channels[4096] = "";
    for (int i = 0; i < 10; i++) {
        char* channel = pointer_channel(i, pointers[i]);
        rt_append(channels, sizeof channels, channel);
        free(channel);
    }
    char* samplers = ts_format(
        "{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d,\"interpolation\":"
        "\"STEP\"},{\"input\":%d,\"output\":%d,\"interpolation\":\"CUBICSPLINE\"},{\"input\":%d,\"output\":%d},"
        "{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d,\"interpolation\":\"STEP\"},"
        "{\"input\":%d,\"output\":%d,\"interpolation\":\"STEP\"},{\"input\":%d,\"output\":%d,\"interpolation\":"
        "\"CUBICSPLINE\"},{\"input\":%d,\"output\":%d}",
        in, a_metallic, in, a_base, in, a_emissive, in2, a_offset, in, a_rough, in2, a_aniso, in, a_color, in,
        a_visible, in2, a_yfov, in2, a_intensity);
    char* animations = ts_format("[{\"name\":\"typed\",\"samplers\":[%s],\"channels\":[%s]}]", samplers, channels);
    ga_document* doc = objects_document(b, animations);
    free(animations);
    free(samplers);
    free(b);
    return doc;
}

static void test_rig_lists_the_pointers(void** state) {
    (void)state;
    rt_runtime r;
    rt_start(&r, typed_document());
    assert_int_equal(ga_rig_property_count(r.rig), 10);
    const struct {
        const char* pointer;
        uint32_t type, kind, width;
    } expected[] = {
        {P_METALLIC, GA_PROPERTY_FLOAT, GA_VALUE_VECTOR, 1},  {P_BASE_COLOR, GA_PROPERTY_FLOAT4, GA_VALUE_VECTOR, 4},
        {P_EMISSIVE, GA_PROPERTY_FLOAT3, GA_VALUE_VECTOR, 3}, {P_OFFSET, GA_PROPERTY_FLOAT2, GA_VALUE_VECTOR, 2},
        {P_ROUGHNESS, GA_PROPERTY_FLOAT, GA_VALUE_VECTOR, 1}, {P_ANISOTROPY, GA_PROPERTY_FLOAT, GA_VALUE_VECTOR, 1},
        {P_COLOR, GA_PROPERTY_FLOAT3, GA_VALUE_VECTOR, 3},    {P_VISIBLE, GA_PROPERTY_BOOL, GA_VALUE_DISCRETE, 1},
        {P_YFOV, GA_PROPERTY_FLOAT, GA_VALUE_VECTOR, 1},      {P_INTENSITY, GA_PROPERTY_FLOAT, GA_VALUE_VECTOR, 1}};
    uint32_t next_offset = 0;
    for (uint32_t i = 0; i < 10; i++) {
        ga_property_info info;
        assert_int_equal(ga_rig_property(r.rig, i, &info), GA_SUCCESS); /* order of first appearance */
        assert_string_equal(info.pointer, expected[i].pointer);
        assert_int_equal(info.pointer_length, strlen(expected[i].pointer));
        assert_int_equal(info.type, expected[i].type);
        assert_int_equal(info.kind, expected[i].kind);
        assert_int_equal(info.width, expected[i].width);
        assert_int_equal(info.bank, GA_BANK_PROPERTY);
        assert_int_equal(info.offset, next_offset); /* packed in order */
        next_offset += info.width;
        assert_int_equal(ga_rig_find_property(r.rig, expected[i].pointer), (int32_t)i);
    }
    assert_int_equal(ga_rig_bank_floats(r.rig, GA_BANK_PROPERTY), next_offset);
    assert_non_null(r.pose.properties);
    /* clip targets: bank, offset and kind of each track */
    const ga_clip_target* targets = ga_clip_targets(r.clip);
    assert_int_equal(ga_clip_target_count(r.clip), 10);
    for (uint32_t i = 0; i < 10; i++) {
        ga_property_info info;
        ga_rig_property(r.rig, (uint32_t)ga_rig_find_property(r.rig, expected[i].pointer), &info);
        assert_int_equal(targets[i].channel, i);
        assert_int_equal(targets[i].bank, GA_BANK_PROPERTY);
        assert_int_equal(targets[i].offset, info.offset);
        assert_int_equal(targets[i].width, info.width);
        assert_int_equal(targets[i].kind, expected[i].kind);
    }
    /* lookups that find nothing */
    assert_int_equal(ga_rig_find_property(r.rig, "/materials/0/pbrMetallicRoughness/metallicFactor/0"), -1);
    assert_int_equal(ga_rig_find_property(r.rig, "/materials/0/pbrMetallicRoughness"), -1);
    assert_int_equal(ga_rig_find_property(r.rig, ""), -1);
    assert_int_equal(ga_rig_find_property(r.rig, NULL), -1);
    assert_int_equal(ga_rig_find_property(NULL, P_METALLIC), -1);
    rt_stop(&r);
}

static void test_sampling_per_type_and_interpolation(void** state) {
    (void)state;
    rt_runtime r;
    rt_start(&r, typed_document());
    float v[4];
    assert_true(ga_clip_duration(r.clip) == 2.0f);

    ga_sample(r.clip, 0.25f, NULL, &r.pose);
    RT_ASSERT_NEAR(property1(&r, P_METALLIC), 0.25, 1e-7); /* LINEAR float */
    assert_int_equal(property(&r, P_BASE_COLOR, v, 4), 4); /* LINEAR float4: per component, not slerp */
    RT_ASSERT_NEAR(v[0], 0.75, 1e-7);
    RT_ASSERT_NEAR(v[1], 0.25, 1e-7);
    RT_ASSERT_NEAR(v[2], 0.125, 1e-7);
    RT_ASSERT_NEAR(v[3], 0.75, 1e-7);
    assert_int_equal(property(&r, P_EMISSIVE, v, 4), 3); /* STEP float3 holds key 0 */
    assert_true(v[0] == 1.0f && v[1] == 0.0f && v[2] == 0.0f);
    assert_int_equal(property(&r, P_OFFSET, v, 4), 2); /* before the first key (0.5): its value */
    assert_true(v[0] == 1.0f && v[1] == 2.0f);
    RT_ASSERT_NEAR(property1(&r, P_ROUGHNESS), 0.25, 1e-6); /* normalized u16: 0 -> 65535 */
    RT_ASSERT_NEAR(property1(&r, P_ANISOTROPY), -1.0, 0);   /* i8 -128 decodes to -1, held before 0.5 */
    assert_int_equal(property(&r, P_COLOR, v, 4), 3);       /* STEP over plain unsigned bytes */
    assert_true(v[0] == 0.0f && v[1] == 3.0f && v[2] == 1.0f);
    assert_true(property1(&r, P_VISIBLE) == 0.0f);
    RT_ASSERT_NEAR(property1(&r, P_YFOV), 0.5, 0);
    RT_ASSERT_NEAR(property1(&r, P_INTENSITY), 10.0, 0);

    ga_sample(r.clip, 1.0f, NULL, &r.pose); /* exactly on keys */
    assert_true(property1(&r, P_METALLIC) == 1.0f);
    property(&r, P_EMISSIVE, v, 4);
    assert_true(v[0] == 0.0f && v[1] == 1.0f && v[2] == 0.0f);
    assert_true(property1(&r, P_ROUGHNESS) == 1.0f);
    property(&r, P_COLOR, v, 4); /* plain integers as the equal floats */
    assert_true(v[0] == 2.0f && v[1] == 2.0f && v[2] == 2.0f);
    assert_true(property1(&r, P_VISIBLE) == 1.0f); /* 2 is true */

    ga_sample(r.clip, 1.25f, NULL, &r.pose);
    const double u = 0.75;        /* offset and yfov: keys 0.5, 1.5 */
    property(&r, P_OFFSET, v, 4); /* CUBICSPLINE float2 */
    RT_ASSERT_NEAR(v[0], hermite(1, 3, 0.5, -1, u, 1.0), 1e-6);
    RT_ASSERT_NEAR(v[1], hermite(2, 4, 0.25, -2, u, 1.0), 1e-6);
    RT_ASSERT_NEAR(property1(&r, P_YFOV), hermite(0.5, 1.0, 0.75, -1.0, u, 1.0), 1e-6); /* CUBICSPLINE float */
    RT_ASSERT_NEAR(property1(&r, P_ANISOTROPY), -1.0 + u * 2.0, 1e-6);                  /* LINEAR i8 */
    RT_ASSERT_NEAR(property1(&r, P_INTENSITY), 10.0 + u * 10.0, 1e-5);
    property(&r, P_COLOR, v, 4); /* STEP holds */
    assert_true(v[0] == 2.0f && v[1] == 2.0f && v[2] == 2.0f);

    ga_sample(r.clip, 1.75f, NULL, &r.pose);
    RT_ASSERT_NEAR(property1(&r, P_METALLIC), 1.0 - 0.75 * 0.5, 1e-7);
    RT_ASSERT_NEAR(property1(&r, P_ROUGHNESS), 1.0 + 0.75 * (32768.0 / 65535.0 - 1.0), 1e-6);
    assert_true(property1(&r, P_VISIBLE) == 1.0f);

    ga_sample(r.clip, 5.0f, NULL, &r.pose); /* clamped to the end: last keys */
    RT_ASSERT_NEAR(property1(&r, P_METALLIC), 0.5, 0);
    property(&r, P_COLOR, v, 4);
    assert_true(v[0] == 255.0f && v[1] == 0.0f && v[2] == 7.0f);
    assert_true(property1(&r, P_VISIBLE) == 1.0f); /* 255 is true */
    property(&r, P_OFFSET, v, 4);
    assert_true(v[0] == 0.5f && v[1] == 0.25f);
    rt_stop(&r);
}

/* Raw tracks of pointer channels: GA_PATH_POINTER with the pointer text; bool values are 0 or 1. */
static void test_raw_pointer_tracks(void** state) {
    (void)state;
    ga_document* doc = typed_document();
    ga_raw_clip* raw = NULL;
    assert_int_equal(ga_raw_clip_create(doc, 0, NULL, &raw), GA_SUCCESS);
    assert_int_equal(raw->track_count, 10);
    assert_true(raw->duration == 2.0f);
    const ga_raw_track* visible = &raw->tracks[7];
    assert_int_equal(visible->path, GA_PATH_POINTER);
    assert_string_equal(visible->pointer.data, P_VISIBLE);
    assert_int_equal(visible->components, 1);
    assert_true(visible->values[0] == 0.0f && visible->values[1] == 1.0f && visible->values[2] == 1.0f);
    assert_int_equal(raw->tracks[0].node, -1); /* a material property */
    assert_string_equal(raw->tracks[3].pointer.data, P_OFFSET);
    assert_int_equal(raw->tracks[3].components, 2);
    assert_int_equal(raw->tracks[3].interpolation, GA_INTERPOLATION_CUBICSPLINE);

    ga_raw_clip* copy = NULL; /* a deep copy keeps its own pointer texts */
    assert_int_equal(ga_raw_clip_copy(raw, NULL, &copy), GA_SUCCESS);
    for (uint32_t t = 0; t < raw->track_count; t++) {
        assert_ptr_not_equal(copy->tracks[t].pointer.data, raw->tracks[t].pointer.data);
        assert_string_equal(copy->tracks[t].pointer.data, raw->tracks[t].pointer.data);
        assert_int_equal(copy->tracks[t].pointer.length, raw->tracks[t].pointer.length);
    }
    ga_raw_clip_free(raw);
    ga_rig* rig = NULL; /* the copy builds the same clip */
    ga_clip* clip = NULL;
    assert_int_equal(ga_rig_create(doc, NULL, &rig), GA_SUCCESS);
    assert_int_equal(ga_clip_create_from_raw(rig, copy, NULL, &clip), GA_SUCCESS);
    assert_int_equal(ga_clip_track_count(clip), 10);
    ga_clip_free(clip);
    ga_rig_free(rig);
    ga_raw_clip_free(copy);
    ga_document_free(doc);
}

/* ---- the same motion by pointer and by classic channel ----------------------------------------- */

/* Animation 0: classic channels on node 1 (LINEAR translation, LINEAR rotation, CUBICSPLINE scale,
 * LINEAR weights) and a translation of the matrix node 2; animation 1: the same samplers through
 * pointers; animation 2: one weight by pointer (/nodes/1/weights/1, its own accessor with the same
 * values as element 1 of the weights). */
static ga_document* twin_document(void) {
    rt_builder* b = calloc(1, sizeof *b);
    const float times[] = {0.0f, 0.7f, 1.9f};
    const float translations[] = {0, 0, 0, 1.5f, -2, 3, 4, 5.25f, -6};
    const float rotations[] = {0, 0, 0, 1, 0.3f, 0.1f, -0.2f, 0.9f, -0.5f, 0.5f, 0.5f, 0.5f};
    const float scales[] = {0, 0,    0,    1,    1,    1,    0.5f, 0.5f, 0.5f, 1, 2, 3, 2, 3,
                            4, 0.1f, 0.2f, 0.3f, 0.5f, 0.5f, 0.5f, 3,    2,    1, 0, 0, 0};
    const float weights[] = {0, 0.5f, 1, 0.25f, 0.125f, 0.75f, 1, 0, 0.5f};
    const float weight1[] = {0.5f, 0.125f, 0};
    int in = rt_floats(b, times, 3, "SCALAR"), t = rt_floats(b, translations, 3, "VEC3");
    int r = rt_floats(b, rotations, 3, "VEC4"), s = rt_floats(b, scales, 9, "VEC3");
    int w = rt_floats(b, weights, 9, "SCALAR"), w1 = rt_floats(b, weight1, 3, "SCALAR");
    char* samplers = ts_format("{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d,"
                               "\"interpolation\":\"CUBICSPLINE\"},{\"input\":%d,\"output\":%d}",
                               in, t, in, r, in, s, in, w);
    char pointers[2048] = "";
    const char* targets[] = {"/nodes/1/translation", "/nodes/1/rotation", "/nodes/1/scale", "/nodes/1/weights",
                             "/nodes/2/translation"};
    for (int i = 0; i < 5; i++) {
        char* channel = pointer_channel(i < 4 ? i : 0, targets[i]);
        rt_append(pointers, sizeof pointers, channel);
        free(channel);
    }
    char* element = pointer_channel(0, "/nodes/1/weights/1");
    char* animations =
        ts_format("[{\"samplers\":[%s],\"channels\":[{\"sampler\":0,\"target\":{\"node\":1,\"path\":\"translation\"}},"
                  "{\"sampler\":1,\"target\":{\"node\":1,\"path\":\"rotation\"}},{\"sampler\":2,\"target\":{\"node\":1,"
                  "\"path\":\"scale\"}},{\"sampler\":3,\"target\":{\"node\":1,\"path\":\"weights\"}},{\"sampler\":0,"
                  "\"target\":{\"node\":2,\"path\":\"translation\"}}]},"
                  "{\"samplers\":[%s],\"channels\":[%s]},"
                  "{\"samplers\":[{\"input\":%d,\"output\":%d}],\"channels\":[%s]}]",
                  samplers, samplers, pointers, in, w1, element);
    ga_document* doc = objects_document(b, animations);
    free(animations);
    free(element);
    free(samplers);
    free(b);
    return doc;
}

static void test_pointer_and_classic_give_the_same_bits(void** state) {
    (void)state;
    rt_runtime r;
    rt_start(&r, twin_document());
    ga_clip* by_pointer = NULL;
    ga_clip* one_weight = NULL;
    assert_int_equal(ga_clip_create(r.doc, r.rig, 1, NULL, &by_pointer), GA_SUCCESS);
    assert_int_equal(ga_clip_create(r.doc, r.rig, 2, NULL, &one_weight), GA_SUCCESS);
    assert_int_equal(ga_clip_track_count(by_pointer), 5);
    ga_property_info info; /* node pointers address the node banks */
    assert_int_equal(ga_rig_property(r.rig, (uint32_t)ga_rig_find_property(r.rig, "/nodes/1/rotation"), &info),
                     GA_SUCCESS);
    assert_int_equal(info.bank, GA_BANK_ROTATION);
    assert_int_equal(info.type, GA_PROPERTY_QUATERNION);
    assert_int_equal(info.kind, GA_VALUE_QUATERNION);
    assert_int_equal(info.slot, ga_rig_node_slot(r.rig, 1));
    assert_int_equal(info.offset, 4 * (uint32_t)info.slot);
    assert_int_equal(ga_rig_property(r.rig, (uint32_t)ga_rig_find_property(r.rig, "/nodes/1/weights/1"), &info),
                     GA_SUCCESS);
    assert_int_equal(info.bank, GA_BANK_WEIGHTS);
    assert_int_equal(info.width, 1);
    assert_int_equal(info.offset, ga_rig_weights_offset(r.rig, (uint32_t)info.slot) + 1);
    assert_int_equal(ga_rig_bank_floats(r.rig, GA_BANK_PROPERTY), 0); /* nothing outside the node banks */
    const ga_clip_target* classic = ga_clip_targets(r.clip);
    const ga_clip_target* pointer = ga_clip_targets(by_pointer);
    for (uint32_t i = 0; i < 5; i++) {
        assert_int_equal(pointer[i].bank, classic[i].bank);
        assert_int_equal(pointer[i].offset, classic[i].offset);
        assert_int_equal(pointer[i].width, classic[i].width);
        assert_int_equal(pointer[i].kind, classic[i].kind);
        assert_int_equal(pointer[i].slot, classic[i].slot);
    }

    ga_pose other;
    assert_int_equal(ga_pose_create(r.rig, NULL, &other), GA_SUCCESS);
    const size_t node_floats[] = {3, 4, 3};
    const float times[] = {0.0f, 0.1f, 0.35f, 0.7f, 1.0f, 1.3f, 1.8999f, 1.9f, 2.5f};
    for (size_t i = 0; i < sizeof times / sizeof times[0]; i++) {
        ga_sample(r.clip, times[i], NULL, &r.pose);
        ga_sample(by_pointer, times[i], NULL, &other);
        for (int bank = 0; bank < 3; bank++)
            assert_memory_equal(ga_pose_bank(&r.pose, (ga_bank)bank), ga_pose_bank(&other, (ga_bank)bank),
                                node_floats[bank] * 3 * sizeof(float));
        assert_memory_equal(r.pose.weights, other.weights, 3 * sizeof(float));
        /* the matrix node's translation follows the pointer; its rotation and scale stay the matrix's */
        assert_memory_equal(rt_translation(&r, 2), other.translations + 3 * ga_rig_node_slot(r.rig, 2),
                            3 * sizeof(float));
        const float* scale = other.scales + 3 * ga_rig_node_slot(r.rig, 2);
        assert_true(scale[0] == 2.0f && scale[1] == 2.0f && scale[2] == 2.0f);
        /* one weight by pointer: the bits of the classic weight 1, the others at rest (mesh weights) */
        ga_sample(one_weight, times[i], NULL, &other);
        const float* w = other.weights + ga_rig_weights_offset(r.rig, (uint32_t)ga_rig_node_slot(r.rig, 1));
        assert_memory_equal(&w[1], &rt_weights(&r, 1)[1], sizeof(float));
        assert_true(w[0] == 0.1f && w[2] == 0.3f);
    }
    ga_pose_destroy(NULL, &other);
    ga_clip_free(one_weight);
    ga_clip_free(by_pointer);
    rt_stop(&r);
}

/* ---- invalid data ------------------------------------------------------------------------------ */

/* NaN and out-of-range key values in a property track behave as in a node track: they are sampled
 * as given (no clamping, NaN spreads only to the intervals that use the key). The same values drive a
 * translation's x and a metallicFactor through hand-built raw tracks (a loaded file with NaN is
 * refused by accessor validation, ACCESSOR_INVALID_FLOAT). */
static void test_nan_and_out_of_range_values(void** state) {
    (void)state;
    rt_runtime r;
    rt_start(&r, typed_document());
    float times[] = {0.0f, 1.0f, 2.0f, 3.0f};
    float metallic[] = {2.5f, NAN, -1.0f, 0.25f};
    float translation[] = {2.5f, 0, 0, NAN, 0, 0, -1.0f, 0, 0, 0.25f, 0, 0};
    ga_raw_track tracks[2];
    memset(tracks, 0, sizeof tracks);
    tracks[0].channel = 0;
    tracks[0].node = -1;
    tracks[0].path = GA_PATH_POINTER;
    tracks[0].interpolation = GA_INTERPOLATION_LINEAR;
    tracks[0].key_count = 4;
    tracks[0].components = 1;
    tracks[0].times = times;
    tracks[0].values = metallic;
    tracks[0].pointer.data = P_METALLIC;
    tracks[0].pointer.length = strlen(P_METALLIC);
    tracks[1] = tracks[0];
    tracks[1].channel = 1;
    tracks[1].node = 1;
    tracks[1].path = GA_PATH_TRANSLATION;
    tracks[1].components = 3;
    tracks[1].values = translation;
    tracks[1].pointer.data = "";
    tracks[1].pointer.length = 0;
    ga_raw_clip raw;
    memset(&raw, 0, sizeof raw);
    raw.name.data = "";
    raw.track_count = 2;
    raw.tracks = tracks;
    ga_clip* clip = NULL;
    assert_int_equal(ga_clip_create_from_raw(r.rig, &raw, NULL, &clip), GA_SUCCESS);
    assert_int_equal(ga_clip_track_count(clip), 2);
    const float at[] = {0.0f, 0.5f, 1.0f, 1.5f, 2.0f, 2.5f, 3.0f, 4.0f};
    for (size_t i = 0; i < sizeof at / sizeof at[0]; i++) {
        ga_sample(clip, at[i], NULL, &r.pose);
        const float value = property1(&r, P_METALLIC), x = rt_translation(&r, 1)[0];
        assert_true(isnan(value) == isnan(x));
        if (!isnan(x)) assert_memory_equal(&value, &x, sizeof value);
        assert_true(isnan(value) == (at[i] > 0.0f && at[i] < 2.0f)); /* the intervals around the NaN key */
    }
    ga_sample(clip, 0.0f, NULL, &r.pose);
    assert_true(property1(&r, P_METALLIC) == 2.5f); /* out of range [0, 1]: as given */
    ga_sample(clip, 2.0f, NULL, &r.pose);
    assert_true(property1(&r, P_METALLIC) == -1.0f);
    ga_clip_free(clip);
    rt_stop(&r);
}

/* int and bool properties need STEP: a LINEAR visibility channel is left out (reported) and the
 * property keeps its rest value; a pointer that is no property of the rig drops a raw track. */
static void test_discrete_needs_step(void** state) {
    (void)state;
    rt_builder* b = calloc(1, sizeof *b);
    const float times[] = {0.0f, 1.0f};
    const unsigned char visible[] = {0, 1};
    int in = rt_floats(b, times, 2, "SCALAR");
    int out = rt_accessor(b, visible, sizeof visible, 5121, 2, "SCALAR", "");
    char* channel = pointer_channel(0, P_VISIBLE);
    char* animations = ts_format("[{\"samplers\":[{\"input\":%d,\"output\":%d}],\"channels\":[%s]}]", in, out, channel);
    ga_document* doc = objects_document(b, animations);
    free(animations);
    free(channel);
    free(b);
    ts_diags* diags = calloc(1, sizeof *diags);
    ga_runtime_options options;
    memset(&options, 0, sizeof options);
    options.diagnostic = ts_collect;
    options.diagnostic_user = diags;
    rt_runtime r;
    rt_start(&r, doc);
    assert_int_equal(ga_clip_track_count(r.clip), 0);
    ga_clip* clip = NULL;
    assert_int_equal(ga_clip_create(doc, r.rig, 0, &options, &clip), GA_SUCCESS);
    assert_true(ts_has_at(diags, "RUNTIME_CHANNEL_INVALID", "/animations/0/channels/0"));
    ga_sample(clip, 0.5f, NULL, &r.pose);
    assert_true(property1(&r, P_VISIBLE) == 1.0f); /* the default: visible */

    ga_raw_clip* raw = NULL; /* a hand-edited raw track: LINEAR bool, then an unknown pointer */
    float values[] = {0.0f, 1.0f};
    ga_raw_track track;
    memset(&track, 0, sizeof track);
    track.node = -1;
    track.path = GA_PATH_POINTER;
    track.interpolation = GA_INTERPOLATION_LINEAR;
    track.key_count = 2;
    track.components = 1;
    track.times = (float*)times;
    track.values = values;
    track.pointer.data = P_VISIBLE;
    track.pointer.length = strlen(P_VISIBLE);
    ga_raw_clip hand;
    memset(&hand, 0, sizeof hand);
    hand.name.data = "";
    hand.track_count = 1;
    hand.tracks = &track;
    ga_clip_free(clip);
    clip = NULL;
    diags->count = 0;
    assert_int_equal(ga_clip_create_from_raw(r.rig, &hand, &options, &clip), GA_SUCCESS);
    assert_int_equal(ga_clip_track_count(clip), 0);
    assert_true(ts_has(diags, "RUNTIME_TRACK_INVALID"));
    ga_clip_free(clip);
    track.interpolation = GA_INTERPOLATION_STEP;
    track.pointer.data = P_METALLIC; /* not targeted by the document: not a rig property */
    track.pointer.length = strlen(P_METALLIC);
    assert_int_equal(ga_clip_create_from_raw(r.rig, &hand, NULL, &clip), GA_SUCCESS);
    assert_int_equal(ga_clip_track_count(clip), 0);
    ga_clip_free(clip);
    track.pointer.data = NULL;
    assert_int_equal(ga_clip_create_from_raw(r.rig, &hand, NULL, &clip), GA_SUCCESS);
    assert_int_equal(ga_clip_track_count(clip), 0);
    ga_clip_free(clip);
    (void)raw;
    free(diags);
    rt_stop(&r);
}

/* Two channels on one property: the later wins (as for node channels); so does a later whole
 * weights channel over an earlier single weight, and a later single weight over the whole (the
 * earlier track is dropped: the other weights rest). */
static void test_overlapping_targets(void** state) {
    (void)state;
    rt_builder* b = calloc(1, sizeof *b);
    const float times[] = {0.0f, 1.0f};
    const float first[] = {0.25f, 0.25f}, second[] = {0.75f, 0.75f};
    int in = rt_floats(b, times, 2, "SCALAR"), a1 = rt_floats(b, first, 2, "SCALAR");
    int a2 = rt_floats(b, second, 2, "SCALAR");
    const float all_scalar[] = {0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f};
    int a4 = rt_floats(b, all_scalar, 6, "SCALAR");
    char* c0 = pointer_channel(0, P_METALLIC);
    char* c1 = pointer_channel(1, P_METALLIC);
    char* c2 = pointer_channel(0, "/nodes/1/weights/2");
    char* c3 = pointer_channel(2, "/nodes/1/weights");
    char* c4 = pointer_channel(1, "/nodes/1/weights/0");
    char* animations = ts_format("[{\"samplers\":[{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d},"
                                 "{\"input\":%d,\"output\":%d}],\"channels\":[%s,%s,%s,%s,%s]}]",
                                 in, a1, in, a2, in, a4, c0, c1, c2, c3, c4);
    ga_document* doc = objects_document(b, animations);
    free(animations);
    free(c0);
    free(c1);
    free(c2);
    free(c3);
    free(c4);
    free(b);
    rt_runtime r;
    rt_start(&r, doc);
    ga_sample(r.clip, 0.5f, NULL, &r.pose);
    assert_true(property1(&r, P_METALLIC) == 0.75f);
    const float* w = rt_weights(&r, 1);
    assert_true(w[0] == 0.75f); /* the last channel: one weight over the whole */
    assert_true(w[1] == 0.2f && w[2] == 0.3f);
    assert_int_equal(ga_clip_track_count(r.clip), 2); /* second metallic, weight 0 */
    const ga_clip_target* targets = ga_clip_targets(r.clip);
    assert_int_equal(targets[0].channel, 1);
    assert_int_equal(targets[1].channel, 4);
    for (uint32_t i = 0; i < 2; i++) /* no two targets overlap */
        for (uint32_t j = i + 1; j < 2; j++)
            assert_true(targets[i].bank != targets[j].bank ||
                        targets[i].offset + targets[i].width <= targets[j].offset ||
                        targets[j].offset + targets[j].width <= targets[i].offset);
    rt_stop(&r);
}

/* Rest values, the API's argument checks, an animation with only property channels. */
static void test_rest_values_and_arguments(void** state) {
    (void)state;
    rt_runtime r;
    rt_start(&r, typed_document());
    float v[4] = {-7, -7, -7, -7};
    ga_pose_reset(r.rig, &r.pose);
    assert_true(property1(&r, P_VISIBLE) == 1.0f);  /* KHR_node_visibility default */
    assert_true(property1(&r, P_METALLIC) == 1.0f); /* not in the JSON: the default */
    property(&r, P_BASE_COLOR, v, 4);
    assert_true(v[0] == 1.0f && v[1] == 1.0f && v[2] == 1.0f && v[3] == 1.0f);
    assert_true(property1(&r, P_INTENSITY) == 1.0f);
    assert_true(property1(&r, P_YFOV) == 0.8f); /* defined in the JSON: that value */
    property(&r, P_OFFSET, v, 4);
    assert_true(v[0] == 0.0f && v[1] == 0.0f);
    /* ga_sample writes properties no track of the clip writes from the rest values */
    ga_clip* empty = NULL;
    ga_raw_clip none;
    memset(&none, 0, sizeof none);
    none.name.data = "";
    assert_int_equal(ga_clip_create_from_raw(r.rig, &none, NULL, &empty), GA_SUCCESS);
    for (uint32_t i = 0; i < ga_rig_bank_floats(r.rig, GA_BANK_PROPERTY); i++) r.pose.properties[i] = -3.0f;
    ga_sample(empty, 0.0f, NULL, &r.pose);
    assert_true(property1(&r, P_METALLIC) == 1.0f);
    for (uint32_t i = 0; i < ga_rig_bank_floats(r.rig, GA_BANK_PROPERTY); i++) r.pose.properties[i] = -3.0f;
    ga_sample_ex(empty, 0.0f, NULL, GA_SAMPLE_TARGETS_ONLY, &r.pose); /* only the clip's targets */
    assert_true(property1(&r, P_METALLIC) == -3.0f);
    ga_clip_free(empty);

    const uint32_t base = (uint32_t)ga_rig_find_property(r.rig, P_BASE_COLOR);
    ga_property_info info;
    assert_int_equal(ga_rig_property(r.rig, 99, &info), GA_ERROR_INVALID_ARGUMENT);
    assert_null(info.pointer); /* zeroed on failure */
    assert_int_equal(ga_rig_property(NULL, 0, &info), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_rig_property(r.rig, 0, NULL), GA_ERROR_INVALID_ARGUMENT);
    v[0] = -7;
    assert_int_equal(ga_pose_property(r.rig, &r.pose, base, v, 3), GA_ERROR_BUFFER_TOO_SMALL);
    assert_true(v[0] == -7.0f); /* nothing written */
    assert_int_equal(ga_pose_property(r.rig, &r.pose, 99, v, 4), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_pose_property(NULL, &r.pose, base, v, 4), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_pose_property(r.rig, NULL, base, v, 4), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_pose_property(r.rig, &r.pose, base, NULL, 4), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_rig_property_count(NULL), 0);
    rt_stop(&r);

    /* a rig of a document without pointer channels has no properties */
    rt_builder* b = calloc(1, sizeof *b);
    ga_document* doc = objects_document(b, "[]");
    free(b);
    rt_start(&r, doc);
    assert_int_equal(ga_rig_property_count(r.rig), 0);
    assert_int_equal(ga_rig_bank_floats(r.rig, GA_BANK_PROPERTY), 0);
    assert_null(r.pose.properties);
    assert_int_equal(ga_rig_find_property(r.rig, P_METALLIC), -1);
    rt_stop(&r);
}

/* ---- the mixer ----------------------------------------------------------------------------------- */

/* Two pointer clips mixed as three.js's PropertyMixer mixes numbers: a float property lerps by the
 * layers' weights (and the original fills a weight sum below 1), a bool takes the heaviest layer's
 * value (the original when the weights leave more than that). */
static void test_mixer_blends_properties(void** state) {
    (void)state;
    rt_builder* b = calloc(1, sizeof *b);
    const float times[] = {0.0f, 1.0f}, low[] = {0.2f, 0.2f}, high[] = {0.6f, 0.6f};
    const unsigned char hidden[] = {0, 0}, shown[] = {1, 1};
    int in = rt_floats(b, times, 2, "SCALAR"), a_low = rt_floats(b, low, 2, "SCALAR");
    int a_high = rt_floats(b, high, 2, "SCALAR");
    int a_hidden = rt_accessor(b, hidden, sizeof hidden, 5121, 2, "SCALAR", "");
    int a_shown = rt_accessor(b, shown, sizeof shown, 5121, 2, "SCALAR", "");
    char* metallic0 = pointer_channel(0, P_METALLIC);
    char* visible1 = pointer_channel(1, P_VISIBLE);
    char* animations =
        ts_format("[{\"samplers\":[{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d,"
                  "\"interpolation\":\"STEP\"}],\"channels\":[%s,%s]},"
                  "{\"samplers\":[{\"input\":%d,\"output\":%d},{\"input\":%d,\"output\":%d,"
                  "\"interpolation\":\"STEP\"}],\"channels\":[%s,%s]}]",
                  in, a_low, in, a_hidden, metallic0, visible1, in, a_high, in, a_shown, metallic0, visible1);
    ga_document* doc = objects_document(b, animations);
    free(animations);
    free(metallic0);
    free(visible1);
    free(b);
    rt_runtime r;
    rt_start(&r, doc);
    ga_clip* second = NULL;
    assert_int_equal(ga_clip_create(doc, r.rig, 1, NULL, &second), GA_SUCCESS);
    ga_mixer* mixer = NULL;
    assert_int_equal(ga_mixer_create(r.rig, NULL, &mixer), GA_SUCCESS);
    ga_action_desc desc;
    memset(&desc, 0, sizeof desc);
    uint32_t actions[2];
    desc.clip = r.clip;
    assert_int_equal(ga_mixer_add_action(mixer, &desc, &actions[0]), GA_SUCCESS);
    desc.clip = second;
    assert_int_equal(ga_mixer_add_action(mixer, &desc, &actions[1]), GA_SUCCESS);
    ga_action_play(mixer, actions[0]);
    ga_action_play(mixer, actions[1]);
    const int32_t metallic = ga_rig_find_property(r.rig, P_METALLIC), visible = ga_rig_find_property(r.rig, P_VISIBLE);
    assert_true(metallic >= 0 && visible >= 0);
    float v = 0;
    const struct {
        double w0, w1, metallic, visible;
    } cases[] = {
        {0.25, 0.75, 0.2 * 0.25 + 0.6 * 0.75, 1}, /* the heavier layer shows the node */
        {0.75, 0.25, 0.2 * 0.75 + 0.6 * 0.25, 0}, /* the heavier layer hides it */
        {0.25, 0.0, 0.2 * 0.25 + 1.0 * 0.75, 1},  /* weight 0.25: the original (metallic 1, visible) fills */
        {0.6, 0.0, 0.2 * 0.6 + 1.0 * 0.4, 0},     /* 0.6 outweighs the remaining 0.4 */
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ga_action_set_weight(mixer, actions[0], cases[i].w0);
        ga_action_set_weight(mixer, actions[1], cases[i].w1);
        ga_mixer_update(mixer, 0.1);
        const ga_pose* pose = ga_mixer_pose(mixer);
        assert_int_equal(ga_pose_property(r.rig, pose, (uint32_t)metallic, &v, 1), GA_SUCCESS);
        RT_ASSERT_NEAR(v, cases[i].metallic, 1e-6);
        assert_int_equal(ga_pose_property(r.rig, pose, (uint32_t)visible, &v, 1), GA_SUCCESS);
        assert_true(v == (float)cases[i].visible);
    }
    ga_mixer_free(mixer);
    ga_clip_free(second);
    rt_stop(&r);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rig_lists_the_pointers),
        cmocka_unit_test(test_sampling_per_type_and_interpolation),
        cmocka_unit_test(test_raw_pointer_tracks),
        cmocka_unit_test(test_pointer_and_classic_give_the_same_bits),
        cmocka_unit_test(test_nan_and_out_of_range_values),
        cmocka_unit_test(test_discrete_needs_step),
        cmocka_unit_test(test_overlapping_targets),
        cmocka_unit_test(test_rest_values_and_arguments),
        cmocka_unit_test(test_mixer_blends_properties),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
