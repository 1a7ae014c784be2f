/* Target resolver (model/target.c): classic channels and KHR_animation_pointer pointers become
 * typed targets; every failure has its status and reason. Hand-built documents, no files. */
#include "test_support.h"

#include "core/internal.h"
#include "model/property.h"
#include "model/target.h"

#include <string.h>

/* Nodes: 0 with mesh 0 (3 morph targets), 1 without mesh, 2 with mesh 1 (no morph targets). */
typedef struct fixture {
    ga_document doc;
    ga_node nodes[3];
    ga_mesh meshes[2];
} fixture;

static void fixture_init(fixture* f) {
    memset(f, 0, sizeof *f);
    for (int i = 0; i < 3; i++) {
        f->nodes[i].mesh = -1;
        f->nodes[i].skin = -1;
        f->nodes[i].camera = -1;
        f->nodes[i].parent = -1;
    }
    f->nodes[0].mesh = 0;
    f->nodes[2].mesh = 1;
    f->meshes[0].target_count = 3;
    f->meshes[1].target_count = 0;
    f->doc.nodes = f->nodes;
    f->doc.node_count = 3;
    f->doc.meshes = f->meshes;
    f->doc.mesh_count = 2;
}

static ga_resolved_target resolve(const fixture* f, const char* pointer) {
    ga_resolved_target t;
    memset(&t, 0xA5, sizeof t); /* every field must be written */
    ga__target_resolve_pointer(&f->doc, pointer, strlen(pointer), &t);
    return t;
}

static ga_resolved_target resolve_classic(const fixture* f, int32_t node, ga_path path) {
    ga_animation_channel channel;
    memset(&channel, 0, sizeof channel);
    channel.node = node;
    channel.path = path;
    channel.pointer.data = "";
    ga_resolved_target t;
    memset(&t, 0xA5, sizeof t);
    ga__target_resolve_channel(&f->doc, &channel, &t);
    return t;
}

static void assert_unresolved(const fixture* f, const char* pointer, const char* reason) {
    ga_resolved_target t = resolve(f, pointer);
    if (t.status != GA_TARGET_UNRESOLVED || !t.reason || strcmp(t.reason, reason) != 0)
        fail_msg("%s: status %d reason '%s', expected '%s'", pointer, (int)t.status, t.reason ? t.reason : "(null)",
                 reason);
    assert_int_equal(t.object, GA_TARGET_OBJECT_NONE);
}

static void assert_status(const fixture* f, const char* pointer, ga_target_status status) {
    ga_resolved_target t = resolve(f, pointer);
    if (t.status != status) fail_msg("%s: status %d, expected %d", pointer, (int)t.status, (int)status);
    assert_null(t.reason);
}

static const uint32_t ALL_INTERPOLATIONS =
    (1u << GA_INTERPOLATION_LINEAR) | (1u << GA_INTERPOLATION_STEP) | (1u << GA_INTERPOLATION_CUBICSPLINE);

static void test_classic_channels(void** state) {
    (void)state;
    fixture f;
    fixture_init(&f);
    ga_resolved_target t = resolve_classic(&f, 1, GA_PATH_TRANSLATION);
    assert_int_equal(t.status, GA_TARGET_RESOLVED);
    assert_int_equal(t.object, GA_TARGET_OBJECT_NODE);
    assert_int_equal(t.index, 1);
    assert_int_equal(t.element, -1);
    assert_int_equal(t.path, GA_PATH_TRANSLATION);
    assert_int_equal(t.value_type, GA_VALUE_TYPE_FLOAT3);
    assert_int_equal(t.components, 3);
    assert_int_equal(t.interpolations, ALL_INTERPOLATIONS);
    assert_false(t.slerp);
    assert_string_equal(t.row->pointer, "/nodes/{}/translation");
    assert_int_equal(ga__target_accessor_type(&t), GA_TYPE_VEC3);

    t = resolve_classic(&f, 0, GA_PATH_ROTATION);
    assert_int_equal(t.value_type, GA_VALUE_TYPE_QUATERNION);
    assert_int_equal(t.components, 4);
    assert_true(t.slerp);
    assert_int_equal(ga__target_accessor_type(&t), GA_TYPE_VEC4);

    t = resolve_classic(&f, 2, GA_PATH_SCALE);
    assert_int_equal(t.path, GA_PATH_SCALE);
    assert_int_equal(t.components, 3);

    t = resolve_classic(&f, 0, GA_PATH_WEIGHTS);
    assert_int_equal(t.status, GA_TARGET_RESOLVED);
    assert_int_equal(t.value_type, GA_VALUE_TYPE_FLOAT_ARRAY);
    assert_int_equal(t.components, 3); /* mesh 0's morph targets */
    assert_int_equal(ga__target_accessor_type(&t), GA_TYPE_SCALAR);

    /* classic weights without morph targets still resolve (the validator reports it on the channel) */
    t = resolve_classic(&f, 1, GA_PATH_WEIGHTS);
    assert_int_equal(t.status, GA_TARGET_RESOLVED);
    assert_int_equal(t.components, 0);

    assert_int_equal(resolve_classic(&f, 3, GA_PATH_TRANSLATION).status, GA_TARGET_ABSENT);
    assert_int_equal(resolve_classic(&f, -1, GA_PATH_ROTATION).status, GA_TARGET_ABSENT);
    assert_int_equal(resolve_classic(&f, 0, GA_PATH_UNKNOWN).status, GA_TARGET_ABSENT);
    /* a pointer channel without a pointer */
    assert_int_equal(resolve_classic(&f, -1, GA_PATH_POINTER).status, GA_TARGET_ABSENT);
}

/* A pointer to a node's TRS or weights is the same target as the classic channel. */
static void test_pointer_equals_classic(void** state) {
    (void)state;
    fixture f;
    fixture_init(&f);
    static const struct {
        const char* pointer;
        int32_t node;
        ga_path path;
    } cases[] = {
        {"/nodes/0/translation", 0, GA_PATH_TRANSLATION},
        {"/nodes/1/rotation", 1, GA_PATH_ROTATION},
        {"/nodes/2/scale", 2, GA_PATH_SCALE},
        {"/nodes/0/weights", 0, GA_PATH_WEIGHTS},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ga_resolved_target p = resolve(&f, cases[i].pointer);
        ga_resolved_target c = resolve_classic(&f, cases[i].node, cases[i].path);
        assert_int_equal(p.status, GA_TARGET_RESOLVED);
        assert_int_equal(p.object, c.object);
        assert_int_equal(p.index, c.index);
        assert_int_equal(p.element, c.element);
        assert_ptr_equal(p.row, c.row);
        assert_int_equal(p.path, c.path);
        assert_int_equal(p.value_type, c.value_type);
        assert_int_equal(p.components, c.components);
        assert_int_equal(p.interpolations, c.interpolations);
        assert_int_equal(p.slerp, c.slerp);
    }
}

static void test_pointer_weights(void** state) {
    (void)state;
    fixture f;
    fixture_init(&f);
    ga_resolved_target t = resolve(&f, "/nodes/0/weights/2");
    assert_int_equal(t.status, GA_TARGET_RESOLVED);
    assert_int_equal(t.object, GA_TARGET_OBJECT_NODE);
    assert_int_equal(t.element, 2);
    assert_int_equal(t.path, GA_PATH_WEIGHTS);
    assert_int_equal(t.value_type, GA_VALUE_TYPE_FLOAT);
    assert_int_equal(t.components, 1);
    assert_int_equal(ga__target_accessor_type(&t), GA_TYPE_SCALAR);

    t = resolve(&f, "/meshes/0/weights");
    assert_int_equal(t.status, GA_TARGET_RESOLVED);
    assert_int_equal(t.object, GA_TARGET_OBJECT_MESH);
    assert_int_equal(t.index, 0);
    assert_int_equal(t.element, -1);
    assert_int_equal(t.components, 3);
    assert_string_equal(t.row->pointer, "/meshes/{}/weights");

    t = resolve(&f, "/meshes/0/weights/0");
    assert_int_equal(t.object, GA_TARGET_OBJECT_MESH);
    assert_int_equal(t.element, 0);

    assert_unresolved(&f, "/nodes/0/weights/3", "weight index out of range");
    assert_unresolved(&f, "/nodes/0/weights/x", "invalid weights element");
    assert_unresolved(&f, "/nodes/0/weights/01", "invalid weights element");
    assert_unresolved(&f, "/nodes/0/weights/0/0", "invalid weights element");
    assert_unresolved(&f, "/meshes/1/weights", "the mesh has no morph targets");
    assert_unresolved(&f, "/meshes/1/weights/0", "the mesh has no morph targets");
    t = resolve(&f, "/nodes/1/weights"); /* no mesh: the validator's own code, not a reason */
    assert_int_equal(t.status, GA_TARGET_NO_MORPHS);
    assert_int_equal(resolve(&f, "/nodes/2/weights/0").status, GA_TARGET_NO_MORPHS);
}

static void test_pointer_failures(void** state) {
    (void)state;
    fixture f;
    fixture_init(&f);
    assert_status(&f, "", GA_TARGET_ABSENT);
    assert_status(&f, "nodes/0/translation", GA_TARGET_INVALID_SYNTAX);
    assert_status(&f, "/nodes/0/trans~2lation", GA_TARGET_INVALID_SYNTAX);
    assert_status(&f, "/nodes/0/translation~", GA_TARGET_INVALID_SYNTAX);
    assert_unresolved(&f, "/nodes", "not a property path");
    assert_unresolved(&f, "/nodes/0", "not a property path");
    assert_unresolved(&f, "/nodes/x/translation", "not a property path");
    assert_unresolved(&f, "/nodes/00/translation", "not a property path");
    assert_unresolved(&f, "/nodes/4294967296/translation", "not a property path");
    assert_unresolved(&f, "/nodes/3/translation", "node index out of range");
    assert_unresolved(&f, "/meshes/2/weights", "mesh index out of range");
    assert_unresolved(&f, "/nodes/0/matrix", "read-only node property");
    assert_unresolved(&f, "/nodes/0/globalMatrix", "read-only node property");
    assert_unresolved(&f, "/nodes/0/matrix/0", "not a node property");
    assert_unresolved(&f, "/nodes/0/translation/0", "not a node property");
    assert_unresolved(&f, "/nodes/0/color/0", "not a node property");
    assert_unresolved(&f, "/nodes/0/color", "not an animatable node property");
    assert_unresolved(&f, "/nodes/0/", "not an animatable node property");
    assert_unresolved(&f, "/nodes/0/trans~1lation", "not an animatable node property");
    assert_unresolved(&f, "/meshes/0/primitives", "not an animatable mesh property");
    assert_unresolved(&f, "/meshes/0/primitives/0/targets", "not an animatable mesh property");
    /* deeper than the kept tokens: still counted */
    assert_unresolved(&f, "/nodes/0/translation/a/b/c/d/e/f/g/h", "not a node property");
}

/* Well-formed pointers into objects or extensions without template rows are accepted unchecked. */
static void test_pointer_unmodelled(void** state) {
    (void)state;
    fixture f;
    fixture_init(&f);
    assert_status(&f, "/materials/0/pbrMetallicRoughness/baseColorFactor", GA_TARGET_UNMODELLED);
    assert_status(&f, "/cameras/0/perspective/yfov", GA_TARGET_UNMODELLED);
    assert_status(&f, "/extensions/KHR_lights_punctual/lights/0/color", GA_TARGET_UNMODELLED);
    assert_status(&f, "/nodes/0/extensions/KHR_node_visibility/visible", GA_TARGET_UNMODELLED);
    assert_status(&f, "/nodes/0/extras", GA_TARGET_UNMODELLED);
    assert_status(&f, "/meshes/0/extensions/x", GA_TARGET_UNMODELLED);
    assert_status(&f, "/node~0s/0/translation", GA_TARGET_UNMODELLED); /* "node~s" */
    assert_status(&f, "/", GA_TARGET_UNMODELLED);
}

/* Template `pattern` with every "{}" replaced by "0". */
static void instantiate(const char* pattern, char* out, size_t capacity) {
    size_t n = 0;
    for (const char* p = pattern; *p && n + 2 < capacity; p++) {
        if (p[0] == '{' && p[1] == '}') {
            out[n++] = '0';
            p++;
        } else out[n++] = *p;
    }
    out[n] = 0;
}

/* Every template row is reachable: its pointer with indices 0 resolves to that row (an element row
 * to the array row before it), with the status its flags promise. */
static void test_template_table(void** state) {
    (void)state;
    fixture f;
    fixture_init(&f);
    uint32_t count = 0;
    const ga_target_template* rows = ga__target_templates(&count);
    assert_true(count >= 100);
    for (uint32_t i = 0; i < count; i++) {
        const ga_target_template* row = &rows[i];
        char pointer[160];
        instantiate(row->pointer, pointer, sizeof pointer);
        assert_true(strlen(pointer) + 1 < sizeof pointer);
        ga_resolved_target t = resolve(&f, pointer);
        if (row->flags & GA_TEMPLATE_UNMODELLED) {
            if (t.status != GA_TARGET_UNMODELLED || t.row != row) fail_msg("row %s not matched", row->pointer);
            assert_int_equal(t.object, GA_TARGET_OBJECT_NONE);
            continue;
        }
        if (row->flags & GA_TEMPLATE_READ_ONLY) {
            if (t.status != GA_TARGET_UNRESOLVED) fail_msg("read-only row %s resolved", row->pointer);
            continue;
        }
        if (row->flags & GA_TEMPLATE_ARRAY_ELEMENT) {
            assert_true(i > 0 && rows[i - 1].value_type == GA_VALUE_TYPE_FLOAT_ARRAY);
            if (t.status != GA_TARGET_RESOLVED || t.row != &rows[i - 1] || t.element != 0)
                fail_msg("element row %s not resolved through its array", row->pointer);
            assert_int_equal(t.value_type, row->value_type);
            continue;
        }
        if (t.status != GA_TARGET_RESOLVED || t.row != row) fail_msg("row %s not resolved", row->pointer);
        assert_int_equal(t.object, row->object);
        assert_int_equal(t.path, row->path);
        assert_true(ga__target_accessor_type(&t) != GA_TYPE_NONE);
    }
}

/* Each row names its source, the object that must exist (a template prefix of its own pointer) and
 * a default consistent with its type; read-only rows, and only they, are runtime-derived. */
static void test_template_metadata(void** state) {
    (void)state;
    uint32_t count = 0;
    const ga_target_template* rows = ga__target_templates(&count);
    for (uint32_t i = 0; i < count; i++) {
        const ga_target_template* row = &rows[i];
        assert_non_null(row->source);
        assert_non_null(row->parent);
        size_t parent = strlen(row->parent);
        if (strncmp(row->pointer, row->parent, parent) != 0 || row->pointer[parent] != '/')
            fail_msg("%s: parent %s is not its prefix", row->pointer, row->parent);
        if (row->object == GA_TARGET_OBJECT_ROOT) assert_int_equal(parent, 0);
        else assert_true(parent > 0);
        for (uint32_t j = 0; j < i; j++)
            if (strcmp(rows[j].pointer, row->pointer) == 0) fail_msg("%s listed twice", row->pointer);
        bool read_only = (row->flags & GA_TEMPLATE_READ_ONLY) != 0;
        if (read_only != (row->default_kind == GA_DEFAULT_RUNTIME)) fail_msg("%s: default kind", row->pointer);
        if (row->default_kind == GA_DEFAULT_TEXCOORD) assert_int_equal(row->value_type, GA_VALUE_TYPE_INT);
        if (row->default_kind == GA_DEFAULT_MESH_WEIGHTS) assert_int_equal(row->path, GA_PATH_WEIGHTS);
        if (row->default_kind != GA_DEFAULT_CONSTANT) {
            for (int k = 0; k < 4; k++) assert_true(row->default_value[k] == 0.0f);
            continue;
        }
        uint32_t components = row->value_type == GA_VALUE_TYPE_FLOAT2   ? 2u
                              : row->value_type == GA_VALUE_TYPE_FLOAT3 ? 3u
                              : row->value_type == GA_VALUE_TYPE_FLOAT4 || row->value_type == GA_VALUE_TYPE_QUATERNION
                                  ? 4u
                                  : 1u;
        for (uint32_t k = components; k < 4; k++)
            if (row->default_value[k] != 0.0f) fail_msg("%s: default has extra components", row->pointer);
        if (row->value_type == GA_VALUE_TYPE_BOOL)
            assert_true(row->default_value[0] == 0.0f || row->default_value[0] == 1.0f);
    }
}

/* Pointers into objects the document does not model yet carry their row's type and default, and
 * are never rejected, whatever their index. */
static void test_unmodelled_rows_typed(void** state) {
    (void)state;
    fixture f;
    fixture_init(&f);
    ga_resolved_target t = resolve(&f, "/materials/7/pbrMetallicRoughness/baseColorFactor");
    assert_int_equal(t.status, GA_TARGET_UNMODELLED);
    assert_non_null(t.row);
    assert_int_equal(t.value_type, GA_VALUE_TYPE_FLOAT4);
    assert_int_equal(t.components, 4);
    assert_int_equal(ga__target_accessor_type(&t), GA_TYPE_VEC4);
    assert_string_equal(t.row->parent, "/materials/{}/pbrMetallicRoughness");
    assert_true(t.row->default_value[0] == 1.0f && t.row->default_value[3] == 1.0f);

    t = resolve(&f, "/materials/0/normalTexture/extensions/KHR_texture_transform/texCoord");
    assert_int_equal(t.status, GA_TARGET_UNMODELLED);
    assert_int_equal(t.value_type, GA_VALUE_TYPE_INT);
    assert_int_equal(t.row->default_kind, GA_DEFAULT_TEXCOORD);
    assert_true(t.interpolations == 1u << GA_INTERPOLATION_STEP);
    assert_string_equal(t.row->parent, "/materials/{}/normalTexture/extensions/KHR_texture_transform");

    t = resolve(&f, "/extensions/KHR_lights_punctual/lights/3/spot/outerConeAngle");
    assert_int_equal(t.status, GA_TARGET_UNMODELLED);
    assert_string_equal(t.row->parent, "/extensions/KHR_lights_punctual/lights/{}/spot");
    assert_float_equal(t.row->default_value[0], 0.785398163f, 1e-7f);
    t = resolve(&f, "/cameras/0/perspective/zfar");
    assert_int_equal(t.row->default_kind, GA_DEFAULT_NONE);
    t = resolve(&f, "/nodes/1/extensions/KHR_node_visibility/visible");
    assert_int_equal(t.status, GA_TARGET_UNMODELLED);
    assert_int_equal(t.value_type, GA_VALUE_TYPE_BOOL);
    assert_true(t.row->default_value[0] == 1.0f);
    t = resolve(&f, "/nodes.length");
    assert_int_equal(t.status, GA_TARGET_UNMODELLED);
    assert_int_equal(t.row->object, GA_TARGET_OBJECT_ROOT);
    assert_true(t.row->flags & GA_TEMPLATE_READ_ONLY);

    /* no row, or not an index: unmodelled without a row */
    assert_null(resolve(&f, "/materials/0/pbrMetallicRoughness/colour").row);
    assert_null(resolve(&f, "/materials/x/alphaCutoff").row);
    assert_int_equal(resolve(&f, "/materials/x/alphaCutoff").status, GA_TARGET_UNMODELLED);
    assert_int_equal(resolve(&f, "/materials").status, GA_TARGET_UNMODELLED);
    assert_null(resolve(&f, "/scene/0").row);
    /* node extensions stay unchecked, the node index is */
    assert_unresolved(&f, "/nodes/3/extensions/KHR_node_visibility/visible", "node index out of range");
}

/* Node properties the Object Model lists as read-only are rejected as such. */
static void test_read_only_node_rows(void** state) {
    (void)state;
    fixture f;
    fixture_init(&f);
    assert_unresolved(&f, "/nodes/0/camera", "read-only node property");
    assert_unresolved(&f, "/nodes/0/children/0", "read-only node property");
    assert_unresolved(&f, "/nodes/0/children.length", "read-only node property");
    assert_unresolved(&f, "/nodes/0/weights.length", "read-only node property");
    assert_unresolved(&f, "/nodes/0/parent", "read-only node property");
    assert_unresolved(&f, "/nodes/0/camera/0", "not a node property");
    assert_unresolved(&f, "/meshes/0/primitives/0/material", "not an animatable mesh property");
}

static void test_interpolation_rules(void** state) {
    (void)state;
    fixture f;
    fixture_init(&f);
    ga_resolved_target t = resolve(&f, "/nodes/0/rotation");
    assert_true(ga__target_allows(&t, GA_INTERPOLATION_LINEAR));
    assert_true(ga__target_allows(&t, GA_INTERPOLATION_STEP));
    assert_true(ga__target_allows(&t, GA_INTERPOLATION_CUBICSPLINE));
    assert_false(ga__target_allows(&t, GA_INTERPOLATION_UNKNOWN));
    t = resolve(&f, "/nodes/0/matrix");
    assert_false(ga__target_allows(&t, GA_INTERPOLATION_STEP));
    assert_int_equal(ga__target_accessor_type(&t), GA_TYPE_NONE);
}

/* Rest values: node TRS as the rig holds them, weights from node, else mesh, else zeros. */
static void test_rest_values(void** state) {
    (void)state;
    fixture f;
    fixture_init(&f);
    static const float mesh_weights[2] = {0.25f, 0.5f};
    f.meshes[0].weights = mesh_weights;
    f.meshes[0].weights_count = 2;
    f.nodes[1].translation[0] = 2.0f;
    f.nodes[1].rotation[3] = 2.0f; /* not unit: the rest value is renormalized */
    f.nodes[1].scale[1] = 3.0f;
    float v[4] = {-1, -1, -1, -1};
    ga_resolved_target t = resolve(&f, "/nodes/1/translation");
    assert_true(ga__target_rest_value(&f.doc, &t, v));
    assert_true(v[0] == 2.0f && v[1] == 0.0f && v[2] == 0.0f);
    t = resolve(&f, "/nodes/1/rotation");
    assert_true(ga__target_rest_value(&f.doc, &t, v));
    assert_true(v[0] == 0.0f && v[1] == 0.0f && v[2] == 0.0f && v[3] == 1.0f);
    t = resolve(&f, "/nodes/1/scale");
    assert_true(ga__target_rest_value(&f.doc, &t, v));
    assert_true(v[0] == 0.0f && v[1] == 3.0f && v[2] == 0.0f);
    t = resolve_classic(&f, 1, GA_PATH_SCALE);
    assert_true(ga__target_rest_value(&f.doc, &t, v));
    assert_true(v[1] == 3.0f);

    float w[3] = {-1, -1, -1};
    t = resolve(&f, "/nodes/0/weights"); /* mesh weights padded with zeros */
    assert_true(ga__target_rest_value(&f.doc, &t, w));
    assert_true(w[0] == 0.25f && w[1] == 0.5f && w[2] == 0.0f);
    t = resolve(&f, "/nodes/0/weights/1");
    w[0] = -1;
    assert_true(ga__target_rest_value(&f.doc, &t, w));
    assert_true(w[0] == 0.5f && w[1] == 0.5f); /* one float written */
    static const float node_weights[1] = {0.75f};
    f.nodes[0].weights = node_weights; /* node weights win, padded with zeros */
    f.nodes[0].weights_count = 1;
    t = resolve(&f, "/nodes/0/weights");
    assert_true(ga__target_rest_value(&f.doc, &t, w));
    assert_true(w[0] == 0.75f && w[1] == 0.0f && w[2] == 0.0f);
    t = resolve(&f, "/meshes/0/weights/2");
    assert_true(ga__target_rest_value(&f.doc, &t, w));
    assert_true(w[0] == 0.0f);
    t = resolve(&f, "/meshes/0/weights/0");
    assert_true(ga__target_rest_value(&f.doc, &t, w));
    assert_true(w[0] == 0.25f);

    /* not resolved: no value */
    t = resolve(&f, "/nodes/7/translation");
    assert_false(ga__target_rest_value(&f.doc, &t, v));
    t = resolve(&f, "/nodes/0/matrix");
    assert_false(ga__target_rest_value(&f.doc, &t, v));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_classic_channels),      cmocka_unit_test(test_pointer_equals_classic),
        cmocka_unit_test(test_pointer_weights),       cmocka_unit_test(test_pointer_failures),
        cmocka_unit_test(test_pointer_unmodelled),    cmocka_unit_test(test_template_table),
        cmocka_unit_test(test_interpolation_rules),   cmocka_unit_test(test_template_metadata),
        cmocka_unit_test(test_unmodelled_rows_typed), cmocka_unit_test(test_read_only_node_rows),
        cmocka_unit_test(test_rest_values),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
