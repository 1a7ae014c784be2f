/* The glTF writer (src/writer.c): GLB bytes, round trip through the loader and runtime, argument
 * checks, atomic file output, allocators, and the `gltfanim demo` output. */
#include "test_support.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#define TW_PI 3.14159265358979323846

/* ---- helpers -------------------------------------------------------------------------------- */

static uint32_t read_u32(const uint8_t* p) {
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void x_rotation(double degrees, float out[4]) {
    out[0] = (float)sin(degrees * TW_PI / 360.0);
    out[1] = 0.0f;
    out[2] = 0.0f;
    out[3] = (float)cos(degrees * TW_PI / 360.0);
}

/* A fresh folder under the build dir (or /tmp). malloc'ed path. */
static char* make_temp_dir(void) {
    char* path = ts_format("%s/test_writer.XXXXXX", GA_BUILD_DIR);
    if (!mkdtemp(path)) {
        free(path);
        path = ts_format("/tmp/test_writer.XXXXXX");
        assert_non_null(mkdtemp(path));
    }
    return path;
}

/* Removes the plain files in `dir`, then `dir`. */
static void remove_dir(const char* dir) {
    DIR* d = opendir(dir);
    if (d) {
        struct dirent* e;
        while ((e = readdir(d)) != NULL) {
            if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
            char* path = ts_format("%s/%s", dir, e->d_name);
            if (remove(path) != 0) rmdir(path);
            free(path);
        }
        closedir(d);
    }
    rmdir(dir);
}

/* Number of entries of `dir` whose name contains `part`. */
static int count_entries(const char* dir, const char* part) {
    int count = 0;
    DIR* d = opendir(dir);
    if (!d) return -1;
    struct dirent* e;
    while ((e = readdir(d)) != NULL) {
        if (strstr(e->d_name, part)) count++;
    }
    closedir(d);
    return count;
}

/* ---- the fixture: every interpolation, float and int16 rotations ---------------------------- */

static const float TIMES3[3] = {0.0f, 0.5f, 2.0f};
static const float TIMES2[2] = {0.25f, 1.0f};

typedef struct fixture {
    ga_writer* writer;
    uint32_t root, arm, hand, anim, second_anim;
    float move[9];   /* arm translation, LINEAR, 3 keys */
    float steps[12]; /* hand rotation, STEP, 3 keys, float */
    float turns[12]; /* root rotation, LINEAR, 3 keys, int16 normalized */
    float grow[18];  /* hand scale, CUBICSPLINE, 2 keys (in, value, out) */
} fixture;

static void build_fixture(fixture* f) {
    memset(f, 0, sizeof *f);
    const float arm_t[3] = {1.0f, 2.0f, 3.0f}, root_s[3] = {2.0f, 2.0f, 2.0f};
    float hand_r[4];
    x_rotation(90.0, hand_r);
    assert_int_equal(ga_writer_create(NULL, &f->writer), GA_SUCCESS);
    ga_writer* w = f->writer;
    assert_int_equal(ga_writer_add_node(w, "Root", NULL, NULL, root_s, &f->root), GA_SUCCESS);
    assert_int_equal(ga_writer_add_node(w, "Arm", arm_t, NULL, NULL, &f->arm), GA_SUCCESS);
    assert_int_equal(ga_writer_add_node(w, "Hand", NULL, hand_r, NULL, &f->hand), GA_SUCCESS);
    assert_int_equal(ga_writer_add_child(w, f->root, f->arm), GA_SUCCESS);
    assert_int_equal(ga_writer_add_child(w, f->arm, f->hand), GA_SUCCESS);
    assert_int_equal(ga_writer_add_scene(w, "Scene", &f->root, 1, NULL), GA_SUCCESS);
    assert_int_equal(ga_writer_add_animation(w, "Main", &f->anim), GA_SUCCESS);
    assert_int_equal(ga_writer_add_animation(w, NULL, &f->second_anim), GA_SUCCESS);

    const float move[9] = {0, 0, 0, 1, 2, 3, -4, 0.1f, 1e-7f};
    memcpy(f->move, move, sizeof move);
    for (int k = 0; k < 3; ++k) x_rotation(30.0 * k, f->steps + 4 * k);
    for (int k = 0; k < 3; ++k) x_rotation(-45.0 * k, f->turns + 4 * k);
    const float grow[18] = {0, 0, 0, 1, 1, 1, 0.5f, 0.5f, 0.5f, -1, -1, -1, 3, 3, 3, 0, 0, 0};
    memcpy(f->grow, grow, sizeof grow);

    ga_writer_channel c = {f->arm,  GA_PATH_TRANSLATION, GA_INTERPOLATION_LINEAR, TIMES3, 3,
                           f->move, GA_COMPONENT_FLOAT};
    uint32_t index = 99;
    assert_int_equal(ga_writer_add_channel(w, f->anim, &c, &index), GA_SUCCESS);
    assert_int_equal(index, 0);
    ga_writer_channel r = {f->hand, GA_PATH_ROTATION, GA_INTERPOLATION_STEP, TIMES3, 3, f->steps, GA_COMPONENT_NONE};
    assert_int_equal(ga_writer_add_channel(w, f->anim, &r, &index), GA_SUCCESS);
    assert_int_equal(index, 1);
    ga_writer_channel q = {f->root, GA_PATH_ROTATION, GA_INTERPOLATION_LINEAR, TIMES3, 3, f->turns, GA_COMPONENT_SHORT};
    assert_int_equal(ga_writer_add_channel(w, f->anim, &q, NULL), GA_SUCCESS);
    ga_writer_channel s = {f->hand, GA_PATH_SCALE,     GA_INTERPOLATION_CUBICSPLINE, TIMES2, 2,
                           f->grow, GA_COMPONENT_FLOAT};
    assert_int_equal(ga_writer_add_channel(w, f->anim, &s, NULL), GA_SUCCESS);
    ga_writer_channel again = c; /* same target, other animation: fine; same times: shared input */
    assert_int_equal(ga_writer_add_channel(w, f->second_anim, &again, NULL), GA_SUCCESS);
}

/* Writes the fixture to memory and loads it, expecting no errors or warnings. */
static ga_document* load_fixture(fixture* f, void** glb, size_t* size) {
    ts_diags diags;
    ga_document* doc = NULL;
    assert_int_equal(ga_writer_write_glb_memory(f->writer, glb, size), GA_SUCCESS);
    ga_result result = ts_load_bytes(*glb, *size, &diags, &doc);
    if (result != GA_SUCCESS || diags.errors || doc->warning_count) ts_print(&diags);
    assert_int_equal(result, GA_SUCCESS);
    assert_int_equal(doc->warning_count, 0);
    return doc;
}

static void free_fixture(fixture* f, ga_document* doc, void* glb) {
    ga_document_free(doc);
    ga_writer_free_memory(NULL, glb);
    ga_writer_free(f->writer);
}

/* ---- GLB container bytes -------------------------------------------------------------------- */

static void test_glb_container(void** state) {
    (void)state;
    fixture f;
    void* data;
    size_t size;
    build_fixture(&f);
    assert_int_equal(ga_writer_write_glb_memory(f.writer, &data, &size), GA_SUCCESS);
    const uint8_t* p = (const uint8_t*)data;
    assert_true(size >= 28 && size % 4 == 0);
    assert_memory_equal(p, "glTF", 4);
    assert_int_equal(read_u32(p + 4), 2);
    assert_int_equal(read_u32(p + 8), size);
    uint32_t json_length = read_u32(p + 12);
    assert_int_equal(json_length % 4, 0);
    assert_int_equal(read_u32(p + 16), 0x4E4F534Au);
    const char* json = (const char*)p + 20;
    size_t end = json_length;
    while (end > 0 && json[end - 1] == ' ') end--;
    assert_true(json_length - end < 4);
    assert_int_equal(json[0], '{');
    assert_int_equal(json[end - 1], '}');
    assert_non_null(strstr(json, "\"generator\":\"gltfanim " GA_VERSION_STRING "\""));
    assert_non_null(strstr(json, "\"version\":\"2.0\""));
    assert_null(strstr(json, "byteStride"));
    const uint8_t* bin = p + 20 + json_length;
    uint32_t bin_length = read_u32(bin);
    assert_int_equal(read_u32(bin + 4), 0x004E4942u);
    assert_int_equal(20 + json_length + 8 + bin_length, size);
    ga_writer_free_memory(NULL, data);
    ga_writer_free(f.writer);
}

static void test_empty_writer(void** state) {
    (void)state;
    ga_writer* w;
    void* data;
    size_t size;
    ga_document* doc = NULL;
    assert_int_equal(ga_writer_create(NULL, &w), GA_SUCCESS);
    assert_int_equal(ga_writer_write_glb_memory(w, &data, &size), GA_SUCCESS);
    assert_int_equal(size, 12 + 8 + read_u32((const uint8_t*)data + 12)); /* no BIN chunk */
    assert_int_equal(ts_load_bytes(data, size, NULL, &doc), GA_SUCCESS);
    assert_int_equal(doc->node_count, 0);
    assert_int_equal(doc->buffer_count, 0);
    assert_int_equal(doc->scene, -1);
    ga_document_free(doc);
    ga_writer_free_memory(NULL, data);
    ga_writer_free(w);
}

/* ---- round trip through the loader ---------------------------------------------------------- */

static void check_nodes(const ga_document* doc, const fixture* f) {
    assert_int_equal(doc->node_count, 3);
    assert_string_equal(doc->nodes[f->root].name.data, "Root");
    assert_string_equal(doc->nodes[f->hand].name.data, "Hand");
    assert_int_equal(doc->nodes[f->root].parent, -1);
    assert_int_equal(doc->nodes[f->arm].parent, (int32_t)f->root);
    assert_int_equal(doc->nodes[f->hand].parent, (int32_t)f->arm);
    assert_true(doc->nodes[f->arm].has_translation && !doc->nodes[f->arm].has_rotation);
    assert_true(doc->nodes[f->root].has_scale && !doc->nodes[f->root].has_translation);
    assert_true(doc->nodes[f->arm].translation[2] == 3.0f);
    assert_true(doc->nodes[f->hand].has_rotation);
    assert_int_equal(doc->scene_count, 1);
    assert_int_equal(doc->scene, 0);
    assert_int_equal(doc->scenes[0].node_count, 1);
    assert_int_equal(doc->scenes[0].nodes[0], f->root);
}

/* Accessor `index` is float SCALAR key times equal to times[0..count). */
static void check_input(const ga_document* doc, int32_t index, const float* times, uint32_t count) {
    const ga_accessor* a = &doc->accessors[index];
    assert_int_equal(a->type, GA_TYPE_SCALAR);
    assert_int_equal(a->component_type, GA_COMPONENT_FLOAT);
    assert_int_equal(a->count, count);
    assert_true(a->has_min && a->has_max);
    assert_true(a->min[0] == (double)times[0] && a->max[0] == (double)times[count - 1]);
    for (uint32_t k = 0; k < count; ++k) {
        float value = -1.0f;
        assert_int_equal(ga_accessor_read_float(doc, (uint32_t)index, k, &value, 1), GA_SUCCESS);
        assert_true(value == times[k]);
    }
}

/* Accessor `index` holds count elements of `components` values close to expected (exact: 0). */
static void check_output(const ga_document* doc, int32_t index, const float* expected, uint32_t count,
                         uint32_t components, double tolerance) {
    const ga_accessor* a = &doc->accessors[index];
    assert_int_equal(a->count, count);
    assert_int_equal(ga_accessor_components(a->type), components);
    for (uint32_t e = 0; e < count; ++e) {
        float value[4];
        assert_int_equal(ga_accessor_read_float(doc, (uint32_t)index, e, value, 4), GA_SUCCESS);
        for (uint32_t i = 0; i < components; ++i) {
            if (tolerance == 0.0) assert_true(value[i] == expected[e * components + i]);
            else assert_true(fabs(value[i] - expected[e * components + i]) <= tolerance);
        }
    }
}

static void check_animation(const ga_document* doc, const fixture* f) {
    assert_int_equal(doc->animation_count, 2);
    const ga_animation* anim = &doc->animations[f->anim];
    assert_string_equal(anim->name.data, "Main");
    assert_int_equal(anim->channel_count, 4);
    assert_int_equal(anim->sampler_count, 4);
    const ga_animation_sampler* s = anim->samplers;
    assert_int_equal(anim->channels[0].node, (int32_t)f->arm);
    assert_int_equal(anim->channels[0].path, GA_PATH_TRANSLATION);
    assert_int_equal(anim->channels[3].path, GA_PATH_SCALE);
    assert_int_equal(s[0].interpolation, GA_INTERPOLATION_LINEAR);
    assert_int_equal(s[1].interpolation, GA_INTERPOLATION_STEP);
    assert_int_equal(s[3].interpolation, GA_INTERPOLATION_CUBICSPLINE);
    check_input(doc, s[0].input, TIMES3, 3);
    check_input(doc, s[3].input, TIMES2, 2);
    assert_int_equal(s[1].input, s[0].input); /* identical times share one accessor */
    assert_int_equal(doc->animations[f->second_anim].samplers[0].input, s[0].input);
    assert_int_equal(doc->accessors[s[0].output].type, GA_TYPE_VEC3);
    check_output(doc, s[0].output, f->move, 3, 3, 0.0);
    check_output(doc, s[1].output, f->steps, 3, 4, 0.0);
    check_output(doc, s[3].output, f->grow, 6, 3, 0.0);
    const ga_accessor* q = &doc->accessors[s[2].output];
    assert_int_equal(q->component_type, GA_COMPONENT_SHORT);
    assert_true(q->normalized);
    assert_int_equal(q->type, GA_TYPE_VEC4);
    check_output(doc, s[2].output, f->turns, 3, 4, 1.0 / 32767.0);
}

static void check_buffer_views(const ga_document* doc) {
    assert_int_equal(doc->buffer_count, 1);
    assert_true(doc->is_glb);
    for (uint32_t i = 0; i < doc->buffer_view_count; ++i) {
        assert_int_equal(doc->buffer_views[i].byte_stride, 0);
        assert_int_equal(doc->buffer_views[i].byte_offset % 4, 0);
        assert_true(doc->buffer_views[i].byte_offset + doc->buffer_views[i].byte_length <= doc->buffers[0].byte_length);
    }
}

static void test_round_trip(void** state) {
    (void)state;
    fixture f;
    void* glb;
    size_t size;
    build_fixture(&f);
    ga_document* doc = load_fixture(&f, &glb, &size);
    assert_string_equal(doc->asset.version.data, "2.0");
    assert_string_equal(doc->asset.generator.data, "gltfanim " GA_VERSION_STRING);
    check_nodes(doc, &f);
    check_animation(doc, &f);
    check_buffer_views(doc);
    free_fixture(&f, doc, glb);
}

/* ---- sampling the written file -------------------------------------------------------------- */

typedef struct sampler_run {
    ga_rig* rig;
    ga_clip* clip;
    void* memory;
    ga_pose pose;
} sampler_run;

static void open_sampler(const ga_document* doc, uint32_t animation, sampler_run* run) {
    assert_int_equal(ga_rig_create(doc, NULL, &run->rig), GA_SUCCESS);
    assert_int_equal(ga_clip_create(doc, run->rig, animation, NULL, &run->clip), GA_SUCCESS);
    size_t bytes = (ga_pose_bytes(run->rig) + 15) & ~(size_t)15;
    run->memory = aligned_alloc(16, bytes);
    assert_non_null(run->memory);
    assert_int_equal(ga_pose_init(run->rig, run->memory, bytes, &run->pose), GA_SUCCESS);
}

static void close_sampler(sampler_run* run) {
    free(run->memory);
    ga_clip_free(run->clip);
    ga_rig_free(run->rig);
}

static void assert_near(const float* actual, const float* expected, int count, double tolerance) {
    for (int i = 0; i < count; ++i) {
        if (fabs(actual[i] - expected[i]) > tolerance) {
            print_message("component %d: %.9g, expected %.9g\n", i, (double)actual[i], (double)expected[i]);
            fail();
        }
    }
}

/* Rotations compare up to sign. */
static void assert_rotation_near(const float* actual, const float* expected, double tolerance) {
    float negated[4] = {-expected[0], -expected[1], -expected[2], -expected[3]};
    double dot = 0.0;
    for (int i = 0; i < 4; ++i) dot += (double)actual[i] * expected[i];
    assert_near(actual, dot >= 0.0 ? expected : negated, 4, tolerance);
}

static void test_sampling_key_times(void** state) {
    (void)state;
    fixture f;
    void* glb;
    size_t size;
    sampler_run run;
    build_fixture(&f);
    ga_document* doc = load_fixture(&f, &glb, &size);
    open_sampler(doc, f.anim, &run);
    int32_t arm = ga_rig_node_slot(run.rig, f.arm), hand = ga_rig_node_slot(run.rig, f.hand);
    int32_t root = ga_rig_node_slot(run.rig, f.root);
    assert_true(fabsf(ga_clip_duration(run.clip) - 2.0f) < 1e-6f);
    for (int k = 0; k < 3; ++k) {
        ga_sample(run.clip, TIMES3[k], NULL, &run.pose);
        assert_near(run.pose.translations + 3 * arm, f.move + 3 * k, 3, 1e-6);
        assert_rotation_near(run.pose.rotations + 4 * hand, f.steps + 4 * k, 1e-6);
        assert_rotation_near(run.pose.rotations + 4 * root, f.turns + 4 * k, 1e-4);
    }
    ga_sample(run.clip, 0.25f, NULL, &run.pose); /* LINEAR halfway, STEP holds key 0 */
    const float half[3] = {0.5f, 1.0f, 1.5f};
    assert_near(run.pose.translations + 3 * arm, half, 3, 1e-6);
    assert_rotation_near(run.pose.rotations + 4 * hand, f.steps, 1e-6);
    for (int k = 0; k < 2; ++k) {
        ga_sample(run.clip, TIMES2[k], NULL, &run.pose);
        assert_near(run.pose.scales + 3 * hand, f.grow + 9 * k + 3, 3, 1e-6);
    }
    close_sampler(&run);
    free_fixture(&f, doc, glb);
}

/* ---- names and numbers ---------------------------------------------------------------------- */

static void test_names_escaped(void** state) {
    (void)state;
    const char* name = "quote\" back\\slash\n tab\t bell\x07 caf\xc3\xa9 \xf0\x9f\x9a\x80 </script>";
    ga_writer* w;
    void* data;
    size_t size;
    ga_document* doc = NULL;
    const float t[3] = {0.1f, -1e-30f, 3.4028235e38f};
    assert_int_equal(ga_writer_create(NULL, &w), GA_SUCCESS);
    assert_int_equal(ga_writer_add_node(w, name, t, NULL, NULL, NULL), GA_SUCCESS);
    assert_int_equal(ga_writer_add_node(w, "bad \xc3(", NULL, NULL, NULL, NULL), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_writer_add_node(w, "surrogate \xed\xa0\x80", NULL, NULL, NULL, NULL),
                     GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_writer_add_node(w, "overlong \xc0\xaf", NULL, NULL, NULL, NULL), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_writer_write_glb_memory(w, &data, &size), GA_SUCCESS);
    assert_int_equal(ts_load_bytes(data, size, NULL, &doc), GA_SUCCESS);
    assert_int_equal(doc->node_count, 1);
    assert_string_equal(doc->nodes[0].name.data, name);
    for (int i = 0; i < 3; ++i) assert_true(doc->nodes[0].translation[i] == t[i]); /* %.9g is exact */
    ga_document_free(doc);
    ga_writer_free_memory(NULL, data);
    ga_writer_free(w);
}

/* ---- argument checks ------------------------------------------------------------------------ */

static void test_hierarchy_rules(void** state) {
    (void)state;
    ga_writer* w;
    uint32_t a, b, c;
    assert_int_equal(ga_writer_create(NULL, &w), GA_SUCCESS);
    assert_int_equal(ga_writer_add_node(w, "a", NULL, NULL, NULL, &a), GA_SUCCESS);
    assert_int_equal(ga_writer_add_node(w, "b", NULL, NULL, NULL, &b), GA_SUCCESS);
    assert_int_equal(ga_writer_add_node(w, "c", NULL, NULL, NULL, &c), GA_SUCCESS);
    assert_int_equal(ga_writer_add_child(w, a, a), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_writer_add_child(w, a, b), GA_SUCCESS);
    assert_int_equal(ga_writer_add_child(w, c, b), GA_ERROR_INVALID_ARGUMENT); /* second parent */
    assert_int_equal(ga_writer_add_child(w, b, a), GA_ERROR_INVALID_ARGUMENT); /* cycle */
    assert_int_equal(ga_writer_add_child(w, a, 7), GA_ERROR_INVALID_ARGUMENT);
    uint32_t roots[2] = {a, a};
    assert_int_equal(ga_writer_add_scene(w, NULL, roots, 2, NULL), GA_ERROR_INVALID_ARGUMENT); /* twice */
    assert_int_equal(ga_writer_add_scene(w, NULL, &b, 1, NULL), GA_ERROR_INVALID_ARGUMENT);    /* not a root */
    assert_int_equal(ga_writer_add_scene(w, NULL, NULL, 1, NULL), GA_ERROR_INVALID_ARGUMENT);
    roots[1] = c;
    assert_int_equal(ga_writer_add_scene(w, NULL, roots, 2, NULL), GA_SUCCESS);
    assert_int_equal(ga_writer_add_scene(w, "empty", NULL, 0, NULL), GA_SUCCESS);
    assert_int_equal(ga_writer_add_child(w, a, c), GA_ERROR_INVALID_ARGUMENT); /* c is a scene root */
    assert_int_equal(ga_writer_set_default_scene(w, 1), GA_SUCCESS);
    assert_int_equal(ga_writer_set_default_scene(w, 2), GA_ERROR_INVALID_ARGUMENT);
    const float bad_rotation[4] = {0, 0, 0, 2}, nan_translation[3] = {0, NAN, 0};
    assert_int_equal(ga_writer_add_node(w, NULL, NULL, bad_rotation, NULL, NULL), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_writer_add_node(w, NULL, nan_translation, NULL, NULL, NULL), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_writer_add_node(NULL, NULL, NULL, NULL, NULL, NULL), GA_ERROR_INVALID_ARGUMENT);
    ga_document* doc = NULL;
    void* data;
    size_t size;
    assert_int_equal(ga_writer_write_glb_memory(w, &data, &size), GA_SUCCESS);
    assert_int_equal(ts_load_bytes(data, size, NULL, &doc), GA_SUCCESS);
    assert_int_equal(doc->scene, 1);
    assert_int_equal(doc->scene_count, 2);
    assert_int_equal(doc->node_count, 3);
    ga_document_free(doc);
    ga_writer_free_memory(NULL, data);
    ga_writer_free(w);
}

/* Expects `result` for a channel that differs from a valid one by `edit`. */
typedef void (*channel_edit)(ga_writer_channel* c);

static void edit_unsorted(ga_writer_channel* c) {
    static const float t[2] = {1, 1};
    c->times = t;
}
static void edit_negative(ga_writer_channel* c) {
    static const float t[2] = {-1, 1};
    c->times = t;
}
static void edit_nan_time(ga_writer_channel* c) {
    static const float t[2] = {0, NAN};
    c->times = t;
}
static void edit_no_keys(ga_writer_channel* c) { c->key_count = 0; }
static void edit_null_values(ga_writer_channel* c) { c->values = NULL; }
static void edit_bad_node(ga_writer_channel* c) { c->node = 42; }
static void edit_weights(ga_writer_channel* c) { c->path = GA_PATH_WEIGHTS; }
static void edit_pointer(ga_writer_channel* c) { c->path = GA_PATH_POINTER; }
static void edit_bad_path(ga_writer_channel* c) { c->path = (ga_path)77; }
static void edit_bad_interpolation(ga_writer_channel* c) { c->interpolation = (ga_interpolation)9; }
static void edit_short_translation(ga_writer_channel* c) { c->path = GA_PATH_TRANSLATION; }
static void edit_uint_type(ga_writer_channel* c) { c->component_type = GA_COMPONENT_UNSIGNED_INT; }
static void edit_non_unit(ga_writer_channel* c) {
    static const float v[8] = {0, 0, 0, 1, 0, 0, 0, 0.5f};
    c->values = v;
    c->component_type = GA_COMPONENT_FLOAT;
}
static void edit_unsigned_negative(ga_writer_channel* c) {
    static const float v[8] = {0, 0, 0, 1, -0.6f, 0, 0, 0.8f};
    c->values = v;
    c->component_type = GA_COMPONENT_UNSIGNED_SHORT;
}
static void edit_cubic_one_key(ga_writer_channel* c) {
    c->interpolation = GA_INTERPOLATION_CUBICSPLINE;
    c->key_count = 1;
}

static void test_channel_rules(void** state) {
    (void)state;
    static const struct {
        channel_edit edit;
        ga_result expected;
    } cases[] = {
        {edit_unsorted, GA_ERROR_INVALID_ARGUMENT},
        {edit_negative, GA_ERROR_INVALID_ARGUMENT},
        {edit_nan_time, GA_ERROR_INVALID_ARGUMENT},
        {edit_no_keys, GA_ERROR_INVALID_ARGUMENT},
        {edit_null_values, GA_ERROR_INVALID_ARGUMENT},
        {edit_bad_node, GA_ERROR_INVALID_ARGUMENT},
        {edit_weights, GA_ERROR_UNSUPPORTED},
        {edit_pointer, GA_ERROR_UNSUPPORTED},
        {edit_bad_path, GA_ERROR_INVALID_ARGUMENT},
        {edit_bad_interpolation, GA_ERROR_INVALID_ARGUMENT},
        {edit_short_translation, GA_ERROR_INVALID_ARGUMENT},
        {edit_uint_type, GA_ERROR_INVALID_ARGUMENT},
        {edit_non_unit, GA_ERROR_INVALID_ARGUMENT},
        {edit_unsigned_negative, GA_ERROR_INVALID_ARGUMENT},
        {edit_cubic_one_key, GA_ERROR_INVALID_ARGUMENT},
    };
    static const float times[2] = {0, 1}, values[8] = {0, 0, 0, 1, 0.6f, 0, 0, 0.8f};
    ga_writer* w;
    uint32_t node, anim;
    assert_int_equal(ga_writer_create(NULL, &w), GA_SUCCESS);
    assert_int_equal(ga_writer_add_node(w, "n", NULL, NULL, NULL, &node), GA_SUCCESS);
    assert_int_equal(ga_writer_add_animation(w, "a", &anim), GA_SUCCESS);
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        ga_writer_channel c = {node, GA_PATH_ROTATION, GA_INTERPOLATION_LINEAR, times, 2, values, GA_COMPONENT_SHORT};
        cases[i].edit(&c);
        if (ga_writer_add_channel(w, anim, &c, NULL) != cases[i].expected) {
            print_message("case %zu\n", i);
            fail();
        }
    }
    /* An animation without channels cannot be written. */
    void* data = (void*)1;
    size_t size = 1;
    assert_int_equal(ga_writer_write_glb_memory(w, &data, &size), GA_ERROR_INVALID_GLTF);
    assert_null(data);
    assert_int_equal(size, 0);
    ga_writer_channel ok = {node, GA_PATH_ROTATION, GA_INTERPOLATION_LINEAR, times, 2, values, GA_COMPONENT_BYTE};
    assert_int_equal(ga_writer_add_channel(w, anim, &ok, NULL), GA_SUCCESS);
    assert_int_equal(ga_writer_add_channel(w, anim, &ok, NULL), GA_ERROR_INVALID_ARGUMENT); /* same target */
    assert_int_equal(ga_writer_add_channel(w, 5, &ok, NULL), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_writer_add_channel(w, anim, NULL, NULL), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_writer_write_glb_memory(w, &data, &size), GA_SUCCESS);
    ga_document* doc = NULL;
    assert_int_equal(ts_load_bytes(data, size, NULL, &doc), GA_SUCCESS);
    assert_int_equal(doc->animations[0].channel_count, 1);
    assert_int_equal(doc->accessors[doc->animations[0].samplers[0].output].component_type, GA_COMPONENT_BYTE);
    ga_document_free(doc);
    ga_writer_free_memory(NULL, data);
    ga_writer_free(w);
}

/* int8 rotations are rounded so that each stays a unit quaternion for the validator. */
static void test_byte_rotation_unit_length(void** state) {
    (void)state;
    ga_writer* w;
    uint32_t node, anim;
    float times[64], values[256];
    for (int k = 0; k < 64; ++k) {
        times[k] = (float)k;
        double a = k * 0.37, b = k * 0.11;
        double q[4] = {sin(a) * cos(b), sin(a) * sin(b), cos(a) * 0.6, cos(a) * 0.8};
        for (int i = 0; i < 4; ++i) values[4 * k + i] = (float)q[i];
    }
    assert_int_equal(ga_writer_create(NULL, &w), GA_SUCCESS);
    assert_int_equal(ga_writer_add_node(w, "n", NULL, NULL, NULL, &node), GA_SUCCESS);
    assert_int_equal(ga_writer_add_animation(w, "a", &anim), GA_SUCCESS);
    ga_writer_channel c = {node, GA_PATH_ROTATION, GA_INTERPOLATION_LINEAR, times, 64, values, GA_COMPONENT_BYTE};
    assert_int_equal(ga_writer_add_channel(w, anim, &c, NULL), GA_SUCCESS);
    void* data;
    size_t size;
    ga_document* doc = NULL;
    assert_int_equal(ga_writer_write_glb_memory(w, &data, &size), GA_SUCCESS);
    assert_int_equal(ts_load_bytes(data, size, NULL, &doc), GA_SUCCESS);
    for (uint32_t k = 0; k < 64; ++k) {
        float q[4];
        assert_int_equal(ga_accessor_read_float(doc, (uint32_t)doc->animations[0].samplers[0].output, k, q, 4),
                         GA_SUCCESS);
        double length = sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2] + (double)q[3] * q[3]);
        assert_true(fabs(length - 1.0) < 5e-3);
        for (uint32_t i = 0; i < 4; ++i) assert_true(fabs(q[i] - values[4 * k + i]) <= 1.0 / 127.0 + 1e-6);
    }
    ga_document_free(doc);
    ga_writer_free_memory(NULL, data);
    ga_writer_free(w);
}

/* ---- output paths --------------------------------------------------------------------------- */

typedef struct chunk_sink {
    size_t calls, bytes;
    size_t fail_at; /* call number that fails (0 = never) */
} chunk_sink;

static ga_result sink_write(void* user, const void* data, size_t size) {
    chunk_sink* sink = (chunk_sink*)user;
    (void)data;
    sink->calls++;
    if (sink->calls == sink->fail_at) return GA_ERROR_IO;
    sink->bytes += size;
    return GA_SUCCESS;
}

static void test_callback_output(void** state) {
    (void)state;
    fixture f;
    void* data;
    size_t size;
    build_fixture(&f);
    assert_int_equal(ga_writer_write_glb_memory(f.writer, &data, &size), GA_SUCCESS);
    chunk_sink sink = {0, 0, 0};
    assert_int_equal(ga_writer_write_glb_to(f.writer, sink_write, &sink), GA_SUCCESS);
    assert_int_equal(sink.bytes, size);
    for (size_t fail_at = 1; fail_at <= sink.calls; ++fail_at) {
        chunk_sink failing = {0, 0, fail_at};
        assert_int_equal(ga_writer_write_glb_to(f.writer, sink_write, &failing), GA_ERROR_IO);
        assert_int_equal(failing.calls, fail_at);
    }
    assert_int_equal(ga_writer_write_glb_to(f.writer, NULL, NULL), GA_ERROR_INVALID_ARGUMENT);
    ga_writer_free_memory(NULL, data);
    ga_writer_free(f.writer);
}

static void test_atomic_file(void** state) {
    (void)state;
    fixture f;
    void* data;
    size_t size, file_size;
    build_fixture(&f);
    assert_int_equal(ga_writer_write_glb_memory(f.writer, &data, &size), GA_SUCCESS);
    char* dir = make_temp_dir();
    char* path = ts_format("%s/out.glb", dir);
    FILE* old = fopen(path, "wb");
    assert_non_null(old);
    fputs("old contents", old);
    fclose(old);
    assert_int_equal(chmod(path, 0640), 0);
    assert_int_equal(ga_writer_write_glb(f.writer, path), GA_SUCCESS); /* replaces the old file */
    void* written = ts_read_file(path, &file_size);
    assert_non_null(written);
    assert_int_equal(file_size, size);
    assert_memory_equal(written, data, size);
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    assert_int_equal(st.st_mode & 0777, 0640);
    assert_int_equal(count_entries(dir, ".tmp."), 0);
    assert_int_equal(ga_write_file_atomic(path, "svg", 3), GA_SUCCESS);
    free(written);
    written = ts_read_file(path, &file_size);
    assert_int_equal(file_size, 3);
    assert_memory_equal(written, "svg", 3);
    free(written);
    free(path);
    remove_dir(dir);
    free(dir);
    ga_writer_free_memory(NULL, data);
    ga_writer_free(f.writer);
}

static void test_atomic_failure_leaves_nothing(void** state) {
    (void)state;
    fixture f;
    build_fixture(&f);
    char* dir = make_temp_dir();
    char* missing = ts_format("%s/no/such/dir/out.glb", dir);
    assert_int_equal(ga_writer_write_glb(f.writer, missing), GA_ERROR_IO);
    /* The target is a folder: the temporary file is written, the rename fails, the file is removed. */
    char* folder = ts_format("%s/taken.glb", dir);
    assert_int_equal(mkdir(folder, 0755), 0);
    assert_int_equal(ga_writer_write_glb(f.writer, folder), GA_ERROR_IO);
    assert_int_equal(ga_write_file_atomic(folder, "x", 1), GA_ERROR_IO);
    assert_int_equal(count_entries(dir, ".tmp."), 0);
    if (geteuid() != 0) { /* root may write anywhere */
        char* locked = ts_format("%s/locked", dir);
        assert_int_equal(mkdir(locked, 0555), 0);
        char* inside = ts_format("%s/out.glb", locked);
        assert_int_equal(ga_writer_write_glb(f.writer, inside), GA_ERROR_IO);
        assert_int_equal(count_entries(locked, ".tmp."), 0);
        chmod(locked, 0755);
        free(inside);
        free(locked);
    }
    assert_int_equal(ga_writer_write_glb(f.writer, ""), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_writer_write_glb(NULL, folder), GA_ERROR_INVALID_ARGUMENT);
    rmdir(folder);
    free(folder);
    free(missing);
    remove_dir(dir);
    free(dir);
    ga_writer_free(f.writer);
}

/* ---- allocators ----------------------------------------------------------------------------- */

typedef struct counting_allocator {
    long live;
    long allocations;
    long fail_after; /* allocations that succeed before failures start (-1 = never) */
} counting_allocator;

static void* counting_alloc(void* user, size_t size) {
    counting_allocator* c = (counting_allocator*)user;
    if (c->fail_after >= 0 && c->allocations >= c->fail_after) return NULL;
    c->allocations++;
    c->live++;
    return aligned_alloc(16, (size + 15) & ~(size_t)15);
}

static void counting_free(void* user, void* ptr) {
    counting_allocator* c = (counting_allocator*)user;
    c->live--;
    free(ptr);
}

/* Builds a small asset and writes it to memory with the allocator; returns the first failure. */
static ga_result build_with(const ga_allocator* allocator) {
    static const float times[3] = {0, 1, 2}, values[9] = {0, 0, 0, 1, 1, 1, 2, 2, 2};
    ga_writer* w = NULL;
    uint32_t node = 0, anim = 0;
    void* data = NULL;
    size_t size;
    ga_result r = ga_writer_create(allocator, &w);
    for (int i = 0; i < 20 && r == GA_SUCCESS; ++i)
        r = ga_writer_add_node(w, "node with a name", NULL, NULL, NULL, &node);
    if (r == GA_SUCCESS) r = ga_writer_add_scene(w, "scene", &node, 1, NULL);
    if (r == GA_SUCCESS) r = ga_writer_add_animation(w, "anim", &anim);
    ga_writer_channel c = {node, GA_PATH_SCALE, GA_INTERPOLATION_LINEAR, times, 3, values, GA_COMPONENT_FLOAT};
    if (r == GA_SUCCESS) r = ga_writer_add_channel(w, anim, &c, NULL);
    if (r == GA_SUCCESS) r = ga_writer_write_glb_memory(w, &data, &size);
    ga_writer_free(w);
    ga_writer_free_memory(allocator, data); /* after the writer: the allocator alone is enough */
    return r;
}

static void test_allocator_and_out_of_memory(void** state) {
    (void)state;
    counting_allocator counter = {0, 0, -1};
    ga_allocator allocator = {counting_alloc, counting_free, &counter};
    assert_int_equal(build_with(&allocator), GA_SUCCESS);
    assert_int_equal(counter.live, 0);
    long needed = counter.allocations;
    assert_true(needed > 3);
    for (long n = 0; n < needed; ++n) {
        counting_allocator failing = {0, 0, n};
        ga_allocator a = {counting_alloc, counting_free, &failing};
        assert_int_equal(build_with(&a), GA_ERROR_OUT_OF_MEMORY);
        assert_int_equal(failing.live, 0);
    }
}

/* ---- the demo ------------------------------------------------------------------------------- */

/* Runs `gltfanim demo ARGS > OUT 2> ERR` from the build folder; returns the exit status or -1 when
 * the tool is not built. */
static int run_demo(const char* args, const char* out, const char* err) {
    char* tool = ts_format("%s/gltfanim", GA_BUILD_DIR);
    int available = access(tool, X_OK) == 0;
    char* command = ts_format("'%s' demo %s > '%s' 2> '%s'", tool, args, out, err);
    int status = available ? system(command) : -1;
    free(command);
    free(tool);
    if (!available) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -2;
}

/* Value element `element` of accessor `accessor` (CUBICSPLINE: the value of key `element`). */
static void read_key(const ga_document* doc, const ga_animation_sampler* s, uint32_t key, float* out) {
    uint32_t element = s->interpolation == GA_INTERPOLATION_CUBICSPLINE ? 3 * key + 1 : key;
    assert_int_equal(ga_accessor_read_float(doc, (uint32_t)s->output, element, out, 4), GA_SUCCESS);
}

/* The last key value of the channel targeting (node, path). */
static void last_key(const ga_document* doc, uint32_t node, ga_path path, float* out) {
    const ga_animation* anim = &doc->animations[0];
    for (uint32_t i = 0; i < anim->channel_count; ++i) {
        if (anim->channels[i].node != (int32_t)node || anim->channels[i].path != path) continue;
        const ga_animation_sampler* s = &anim->samplers[anim->channels[i].sampler];
        read_key(doc, s, doc->accessors[s->input].count - 1, out);
        return;
    }
    fail_msg("no channel for node %u", node);
}

/* v rotated by unit quaternion q: v + 2w (u x v) + 2 u x (u x v). */
static void rotate(const float q[4], const float v[3], double out[3]) {
    double u[3] = {q[0], q[1], q[2]}, w = q[3];
    double c1[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    double c2[3] = {u[1] * c1[2] - u[2] * c1[1], u[2] * c1[0] - u[0] * c1[2], u[0] * c1[1] - u[1] * c1[0]};
    for (int i = 0; i < 3; ++i) out[i] = v[i] + 2.0 * w * c1[i] + 2.0 * c2[i];
}

static uint32_t node_named(const ga_document* doc, const char* name) {
    for (uint32_t i = 0; i < doc->node_count; ++i) {
        if (doc->nodes[i].name.data && strcmp(doc->nodes[i].name.data, name) == 0) return i;
    }
    fail_msg("no node %s", name);
    return 0;
}

/* At the end of the takeoff each exhaust tip is at parent translation + mount + rotated tip offset. */
static void check_demo_end_pose(const ga_document* doc) {
    static const char* labels[4] = {"Front", "Back", "Left", "Right"};
    sampler_run run;
    open_sampler(doc, 0, &run);
    uint32_t parent = node_named(doc, "Thruster_Parent");
    float lift[4], world[16 * 16];
    last_key(doc, parent, GA_PATH_TRANSLATION, lift);
    assert_true(fabsf(lift[1] - 10.0f) < 1e-6f);
    assert_true(ga_rig_node_count(run.rig) <= 16);
    ga_sample(run.clip, ga_clip_duration(run.clip), NULL, &run.pose);
    ga_pose_world(run.rig, &run.pose, world);
    for (int i = 0; i < 4; ++i) {
        char* name = ts_format("Thruster_Nozzle_%s", labels[i]);
        char* tip_name = ts_format("%s_Exhaust", name);
        uint32_t nozzle = node_named(doc, name), tip = node_named(doc, tip_name);
        float q[4];
        double offset[3], expected[3];
        last_key(doc, nozzle, GA_PATH_ROTATION, q);
        assert_true(fabs(q[0] - sin(TW_PI / 8)) < 1e-4 && fabs(q[3] - cos(TW_PI / 8)) < 1e-4); /* 45 deg about X */
        rotate(q, doc->nodes[tip].translation, offset);
        for (int k = 0; k < 3; ++k) expected[k] = lift[k] + doc->nodes[nozzle].translation[k] + offset[k];
        const float* actual = world + 16 * ga_rig_node_slot(run.rig, tip) + 12;
        for (int k = 0; k < 3; ++k) assert_true(fabs(actual[k] - expected[k]) < 1e-4);
        double tip_length = -doc->nodes[tip].translation[1]; /* and the same, in closed form */
        assert_true(fabs(expected[1] - (10.0 + doc->nodes[nozzle].translation[1] - tip_length * cos(TW_PI / 4))) <
                    1e-4);
        assert_true(fabs(expected[2] - (doc->nodes[nozzle].translation[2] - tip_length * sin(TW_PI / 4))) < 1e-4);
        free(tip_name);
        free(name);
    }
    close_sampler(&run);
}

static void check_svg(const char* path) {
    size_t size;
    char* text = (char*)ts_read_file(path, &size);
    assert_non_null(text);
    char* terminated = ts_format("%.*s", (int)size, text);
    assert_non_null(strstr(terminated, "<svg xmlns=\"http://www.w3.org/2000/svg\""));
    assert_non_null(strstr(terminated, "</svg>\n"));
    int polylines = 0;
    for (const char* p = terminated; (p = strstr(p, "<polyline")) != NULL; ++p) polylines++;
    assert_int_equal(polylines, 5); /* four nozzle tips and the ship */
    free(terminated);
    free(text);
}

static void test_demo_output(void** state) {
    (void)state;
    char* dir = make_temp_dir();
    char* out = ts_format("%s/stdout.txt", dir);
    char* err = ts_format("%s/stderr.txt", dir);
    char* args = ts_format("--out '%s'", dir);
    int status = run_demo(args, out, err);
    if (status == -1) {
        print_message("gltfanim is not built: skipping the demo test\n");
        remove_dir(dir);
        free(args), free(err), free(out), free(dir);
        skip();
    }
    assert_int_equal(status, 0);
    char* glb = ts_format("%s/cargo_ship.glb", dir);
    char* svg = ts_format("%s/cargo_ship_arcs.svg", dir);
    size_t size;
    char* printed = (char*)ts_read_file(out, &size);
    assert_non_null(printed);
    assert_non_null(strstr(printed, glb));
    assert_non_null(strstr(printed, svg));
    free(printed);
    ga_document* doc = NULL;
    assert_int_equal(ga_load_file(NULL, glb, &doc), GA_SUCCESS);
    assert_int_equal(doc->warning_count, 0);
    check_demo_end_pose(doc);
    check_svg(svg);
    ga_document_free(doc);
    char* bad = ts_format("--out '%s/missing'", dir);
    assert_int_equal(run_demo(bad, out, err), 1);
    char* message = (char*)ts_read_file(err, &size);
    assert_non_null(message);
    assert_true(strncmp(message, "error: ", 7) == 0);
    free(message);
    assert_int_equal(run_demo("--bogus", out, err), 2);
    assert_int_equal(run_demo("--help", out, err), 0);
    free(bad), free(svg), free(glb), free(args), free(err), free(out);
    remove_dir(dir);
    free(dir);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_glb_container),
        cmocka_unit_test(test_empty_writer),
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_sampling_key_times),
        cmocka_unit_test(test_names_escaped),
        cmocka_unit_test(test_hierarchy_rules),
        cmocka_unit_test(test_channel_rules),
        cmocka_unit_test(test_byte_rotation_unit_length),
        cmocka_unit_test(test_callback_output),
        cmocka_unit_test(test_atomic_file),
        cmocka_unit_test(test_atomic_failure_leaves_nothing),
        cmocka_unit_test(test_allocator_and_out_of_memory),
        cmocka_unit_test(test_demo_output),
    };
    return cmocka_run_group_tests_name("writer", tests, NULL, NULL);
}
