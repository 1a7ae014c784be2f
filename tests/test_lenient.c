/* Lenient loading, strict validation: files that three.js plays but the Khronos validator reports
 * errors for load and sample, while the errors are still reported with the validator's codes,
 * severity and pointers (docs/VALIDATION.md, load policy). The assets are the files in tests/data; the
 * expected values are three.js r187's (../shared/tools/oracle.mjs --times 0.5,1.5), except for the
 * interleaved file, which three.js misreads (see there). Every test here failed on the loader that
 * refused any validator error. */
#include "test_support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct loaded {
    ts_diags diags;
    ga_document* doc;
    ga_rig* rig;
    ga_clip* clip;
    void* pose_memory;
    ga_pose pose;
} loaded;

static void load_data_file(const char* name, loaded* out) {
    memset(out, 0, sizeof *out);
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", GA_TEST_DATA_DIR, name);
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.diagnostic = ts_collect;
    options.diagnostic_user = &out->diags;
    ga_result r = ga_load_file(&options, path, &out->doc);
    if (r != GA_SUCCESS) {
        printf("%s: %s\n", name, ga_result_string(r));
        ts_print(&out->diags);
    }
    assert_int_equal(r, GA_SUCCESS);
    assert_non_null(out->doc);
    assert_int_equal(ga_rig_create(out->doc, NULL, &out->rig), GA_SUCCESS);
    assert_int_equal(ga_clip_create(out->doc, out->rig, 0, NULL, &out->clip), GA_SUCCESS);
    size_t bytes = ga_pose_bytes(out->rig);
    out->pose_memory = aligned_alloc(64, (bytes + 63) / 64 * 64);
    assert_non_null(out->pose_memory);
    assert_int_equal(ga_pose_init(out->rig, out->pose_memory, bytes, &out->pose), GA_SUCCESS);
}

static void loaded_free(loaded* l) {
    free(l->pose_memory);
    ga_clip_free(l->clip);
    ga_rig_free(l->rig);
    ga_document_free(l->doc);
}

/* Every error of the load is `code`, `count` of them, and the document counts them. For semantic
 * codes (`semantic`), ga_validate on the loaded document still fails, as the Khronos validator does
 * (schema codes such as EMPTY_ENTITY come from the parser, which ga_validate does not rerun). */
static void expect_only_nonblocking(const loaded* l, const char* code, size_t count, int semantic) {
    size_t errors = 0;
    for (size_t i = 0; i < l->diags.count; i++) {
        if (l->diags.items[i].severity != GA_SEVERITY_ERROR) continue;
        errors++;
        if (strcmp(l->diags.items[i].code, code) != 0) ts_print(&l->diags);
        assert_string_equal(l->diags.items[i].code, code);
    }
    assert_int_equal(errors, count);
    assert_int_equal(l->doc->error_count, count);
    if (semantic) assert_int_equal(ga_validate(l->doc, NULL, NULL, NULL), GA_ERROR_INVALID_GLTF);
}

static void expect_near(const float* got, const float* want, int n, const char* what, float time) {
    for (int i = 0; i < n; i++) {
        if (fabsf(got[i] - want[i]) > 1e-5f)
            printf("%s at t=%g: component %d is %.9g, want %.9g\n", what, (double)time, i, (double)got[i], (double)want[i]);
        assert_true(fabsf(got[i] - want[i]) <= 1e-5f);
    }
}

/* Slot of the node called `name`. */
static uint32_t slot_named(const loaded* l, const char* name) {
    for (uint32_t n = 0; n < l->doc->node_count; n++)
        if (strcmp(l->doc->nodes[n].name.data, name) == 0) return (uint32_t)ga_rig_node_slot(l->rig, n);
    fail_msg("no node %s", name);
    return 0;
}

static const float sample_times[2] = {0.5f, 1.5f};
static const float moving_t[2][3] = {{0.5f, 1.0f, 1.5f}, {2.5f, 3.0f, 3.5f}};
static const float moving_r[2][4] = {{0, 0, 0.382683427f, 0.923879529f}, {0, 0, 0.923879529f, 0.382683427f}};

/* Like Khronos's Fox.gltf: every animation buffer view defines a byteStride (equal to the element
 * size). ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE four times; three.js plays it. */
static void test_strided_sampler(void** state) {
    (void)state;
    loaded l;
    load_data_file("strided_sampler.gltf", &l);
    expect_only_nonblocking(&l, "ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE", 4, 1);
    assert_true(ts_has_at(&l.diags, "ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE", "/animations/0/samplers/1/output"));
    assert_true(fabsf(ga_clip_duration(l.clip) - 2.0f) < 1e-6f);
    uint32_t slot = slot_named(&l, "moving");
    for (int k = 0; k < 2; k++) {
        ga_sample(l.clip, sample_times[k], NULL, &l.pose);
        expect_near(l.pose.translations + 3 * slot, moving_t[k], 3, "translation", sample_times[k]);
        expect_near(l.pose.rotations + 4 * slot, moving_r[k], 4, "rotation", sample_times[k]);
    }
    loaded_free(&l);
}

/* Key times and values interleaved in one view ([t, x, y, z] per key, stride 16): read through the
 * stride, as the glTF spec defines accessors. (three.js r187 reads `accessor.array` of an interleaved
 * attribute, the whole interleaved view, and gets a 4 s clip with wrong values: we do not follow it.) */
static void test_interleaved_sampler(void** state) {
    (void)state;
    loaded l;
    load_data_file("interleaved_sampler.gltf", &l);
    expect_only_nonblocking(&l, "ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE", 2, 1);
    assert_true(fabsf(ga_clip_duration(l.clip) - 2.0f) < 1e-6f);
    uint32_t slot = slot_named(&l, "moving");
    for (int k = 0; k < 2; k++) {
        ga_sample(l.clip, sample_times[k], NULL, &l.pose);
        expect_near(l.pose.translations + 3 * slot, moving_t[k], 3, "translation", sample_times[k]);
    }
    loaded_free(&l);
}

/* skin.skeleton names a node that is not a common root of the joints: SKIN_SKELETON_INVALID. The
 * runtime never uses `skeleton`; joint matrices are three.js's. */
static void test_bad_skeleton(void** state) {
    (void)state;
    static const float joints[2][16] = {
        {0.707106789f, 0.707106769f, 0, 0, -0.707106769f, 0.707106789f, 0, 0, 0, 0, 1, 0, 0.707106769f, 0.292893211f, 0, 1},
        {-0.707106769f, 0.707106769f, 0, 0, -0.707106769f, -0.707106769f, 0, 0, 0, 0, 1, 0, 0.707106769f, 1.70710677f, 0, 1}};
    loaded l;
    load_data_file("bad_skeleton.gltf", &l);
    expect_only_nonblocking(&l, "SKIN_SKELETON_INVALID", 1, 1);
    assert_true(ts_has_at(&l.diags, "SKIN_SKELETON_INVALID", "/skins/0/skeleton"));
    assert_int_equal(ga_rig_skin_count(l.rig), 1);
    assert_int_equal(ga_rig_skin_joint_count(l.rig, 0), 2);
    uint32_t nodes = ga_rig_node_count(l.rig);
    float* world = (float*)aligned_alloc(64, sizeof(float) * 16 * nodes);
    float out[32];
    assert_non_null(world);
    for (int k = 0; k < 2; k++) {
        ga_sample(l.clip, sample_times[k], NULL, &l.pose);
        ga_pose_world(l.rig, &l.pose, world);
        assert_int_equal(ga_skin_joint_matrices(l.rig, 0, world, -1, out), GA_SUCCESS);
        expect_near(out, joints[k], 16, "joint 0", sample_times[k]);
        expect_near(out + 16, joints[k], 16, "joint 1", sample_times[k]);
    }
    free(world);
    loaded_free(&l);
}

/* "meshes": [], "cameras": [] and "children": []: EMPTY_ENTITY three times; nothing to index. */
static void test_empty_arrays(void** state) {
    (void)state;
    loaded l;
    load_data_file("empty_meshes.gltf", &l);
    expect_only_nonblocking(&l, "EMPTY_ENTITY", 3, 0);
    assert_true(ts_has_at(&l.diags, "EMPTY_ENTITY", "/meshes"));
    assert_true(ts_has_at(&l.diags, "EMPTY_ENTITY", "/nodes/0/children"));
    assert_int_equal(l.doc->mesh_count, 0);
    assert_null(l.doc->meshes);
    assert_int_equal(l.doc->nodes[0].children_count, 0);
    uint32_t slot = slot_named(&l, "moving");
    for (int k = 0; k < 2; k++) {
        ga_sample(l.clip, sample_times[k], NULL, &l.pose);
        expect_near(l.pose.translations + 3 * slot, moving_t[k], 3, "translation", sample_times[k]);
    }
    loaded_free(&l);
}

/* Empty arrays everywhere the schema has one: loads, and the rig, every clip and sampling cope. */
static void test_empty_arrays_everywhere(void** state) {
    (void)state;
    static const char* const inputs[] = {
        "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[],\"scenes\":[{\"nodes\":[]}],\"animations\":[],\"skins\":[],"
        "\"meshes\":[],\"accessors\":[],\"bufferViews\":[],\"buffers\":[],\"materials\":[],\"extensionsUsed\":[]}",
        "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{\"mesh\":0,\"children\":[],\"weights\":[]}],\"skins\":[{\"joints\":[]}],"
        "\"animations\":[{\"samplers\":[],\"channels\":[]}],\"meshes\":[{\"primitives\":[]}]}",
        "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{\"mesh\":0}],\"skins\":[{\"joints\":[]}],"
        "\"meshes\":[{\"primitives\":[{\"attributes\":{},\"targets\":[]}]}]}",
    };
    for (size_t i = 0; i < sizeof inputs / sizeof inputs[0]; i++) {
        ts_diags d;
        ga_document* doc = NULL;
        ga_result r = ts_load_json(inputs[i], &d, &doc);
        if (r != GA_SUCCESS) {
            printf("input %zu: %s\n", i, ga_result_string(r));
            ts_print(&d);
        }
        assert_int_equal(r, GA_SUCCESS);
        assert_true(ts_has(&d, "EMPTY_ENTITY"));
        for (size_t k = 0; k < d.count; k++)
            if (d.items[k].severity == GA_SEVERITY_ERROR) assert_string_equal(d.items[k].code, "EMPTY_ENTITY");
        ga_rig* rig = NULL;
        assert_int_equal(ga_rig_create(doc, NULL, &rig), GA_SUCCESS);
        size_t bytes = ga_pose_bytes(rig);
        void* memory = aligned_alloc(64, (bytes + 64) / 64 * 64);
        ga_pose pose;
        assert_int_equal(ga_pose_init(rig, memory, bytes, &pose), GA_SUCCESS);
        float* world = (float*)aligned_alloc(64, sizeof(float) * 16 * (ga_rig_node_count(rig) + 1));
        for (uint32_t a = 0; a < doc->animation_count; a++) {
            ga_clip* clip = NULL;
            assert_int_equal(ga_clip_create(doc, rig, a, NULL, &clip), GA_SUCCESS);
            assert_true(ga_clip_duration(clip) == 0.0f);
            ga_sample(clip, 0.5f, NULL, &pose);
            ga_clip_free(clip);
        }
        ga_pose_world(rig, &pose, world);
        for (uint32_t s = 0; s < ga_rig_skin_count(rig); s++) {
            float joint[16];
            assert_int_equal(ga_rig_skin_joint_count(rig, s), 0);
            assert_int_equal(ga_skin_joint_matrices(rig, s, world, -1, joint), GA_SUCCESS);
        }
        free(world);
        free(memory);
        ga_rig_free(rig);
        ga_document_free(doc);
    }
}

/* The policy as the public API tells it. */
static void test_blocks_loading(void** state) {
    (void)state;
    ga_diagnostic d;
    memset(&d, 0, sizeof d);
    d.severity = GA_SEVERITY_ERROR;
    d.pointer = "/animations/0/samplers/0/input";
    d.code = "ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE";
    assert_int_equal(ga_diagnostic_blocks_loading(&d), 0);
    d.code = "ACCESSOR_ANIMATION_INPUT_NON_INCREASING";
    assert_int_equal(ga_diagnostic_blocks_loading(&d), 1);
    d.code = "SOME_CODE_NOBODY_EMITS";
    assert_int_equal(ga_diagnostic_blocks_loading(&d), 1);
    d.code = "IO_ERROR";
    assert_int_equal(ga_diagnostic_blocks_loading(&d), 1);
    d.pointer = "/images/0/uri";
    assert_int_equal(ga_diagnostic_blocks_loading(&d), 0);
    d.code = "TYPE_MISMATCH";
    assert_int_equal(ga_diagnostic_blocks_loading(&d), 1);
    d.pointer = "/extensions/KHR_x";
    assert_int_equal(ga_diagnostic_blocks_loading(&d), 0);
    d.pointer = "/extensions/KHR_x/y";
    assert_int_equal(ga_diagnostic_blocks_loading(&d), 1);
    d.pointer = "/nodes/0/extensions/KHR_x";
    assert_int_equal(ga_diagnostic_blocks_loading(&d), 0);
    d.pointer = "/animations/0/channels/0/target/extensions/KHR_animation_pointer";
    assert_int_equal(ga_diagnostic_blocks_loading(&d), 1);
    d.pointer = "/bufferViews/0/extensions/EXT_meshopt_compression";
    assert_int_equal(ga_diagnostic_blocks_loading(&d), 1);
    d.pointer = "/extensions";
    assert_int_equal(ga_diagnostic_blocks_loading(&d), 1);
    d.code = "BUFFER_VIEW_INVALID_BYTE_STRIDE";
    d.pointer = "/bufferViews/0/byteStride";
    assert_int_equal(ga_diagnostic_blocks_loading(&d), 0);
    d.pointer = "/accessors/0/sparse/indices/bufferView";
    assert_int_equal(ga_diagnostic_blocks_loading(&d), 1);
    d.severity = GA_SEVERITY_WARNING;
    assert_int_equal(ga_diagnostic_blocks_loading(&d), 0);
    assert_int_equal(ga_diagnostic_blocks_loading(NULL), 0);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_strided_sampler),     cmocka_unit_test(test_interleaved_sampler),
        cmocka_unit_test(test_bad_skeleton),        cmocka_unit_test(test_empty_arrays),
        cmocka_unit_test(test_empty_arrays_everywhere), cmocka_unit_test(test_blocks_loading),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
