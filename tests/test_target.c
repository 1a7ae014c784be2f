/* Target resolver (model/target.c): classic channels and KHR_animation_pointer pointers become
 * typed targets; every failure has its status and reason. Hand-built documents, no files. */
#include "test_support.h"

#include "core/internal.h"
#include "model/property.h"
#include "model/target.h"

#include <string.h>

/* Nodes: 0 with mesh 0 (3 morph targets), 1 without mesh, 2 with mesh 1 (no morph targets).
 * Material 0, camera 0 and light 0 have every enclosing object (all textureInfos with
 * KHR_texture_transform, every extension, perspective and orthographic, spot) and define the
 * properties without defaults; node 1 has KHR_node_visibility. */
typedef struct fixture {
    ga_document doc;
    ga_node nodes[3];
    ga_mesh meshes[2];
    ga_material materials[1];
    ga_material_extensions extensions;
    ga_texture_info textures[20];
    ga_camera cameras[1];
    ga_light lights[1];
    ga_node_extensions node_extensions[3];
} fixture;

static const ga_texture_info* next_texture(fixture* f, uint32_t* used) {
    ga_texture_info* info = &f->textures[(*used)++];
    info->scale = 1.0f;
    info->has_transform = 1;
    info->transform.scale[0] = info->transform.scale[1] = 1.0f;
    return info;
}

static void fixture_objects(fixture* f) {
    uint32_t used = 0;
    ga_material* m = &f->materials[0];
    m->has_pbr_metallic_roughness = 1;
    m->base_color_texture = next_texture(f, &used);
    m->metallic_roughness_texture = next_texture(f, &used);
    m->normal_texture = next_texture(f, &used);
    m->occlusion_texture = next_texture(f, &used);
    m->emissive_texture = next_texture(f, &used);
    ga_material_extensions* x = &f->extensions;
    x->anisotropy.present = x->clearcoat.present = x->dispersion.present = x->emissive_strength.present = 1;
    x->ior.present = x->iridescence.present = x->sheen.present = x->specular.present = 1;
    x->transmission.present = x->volume.present = x->clearcoat_specular.present = x->clearcoat_tint.present = 1;
    x->anisotropy.texture = next_texture(f, &used);
    x->clearcoat.texture = next_texture(f, &used);
    x->clearcoat.roughness_texture = next_texture(f, &used);
    x->clearcoat.normal_texture = next_texture(f, &used);
    x->iridescence.texture = next_texture(f, &used);
    x->iridescence.thickness_texture = next_texture(f, &used);
    x->sheen.color_texture = next_texture(f, &used);
    x->sheen.roughness_texture = next_texture(f, &used);
    x->specular.texture = next_texture(f, &used);
    x->specular.color_texture = next_texture(f, &used);
    x->transmission.texture = next_texture(f, &used);
    x->volume.thickness_texture = next_texture(f, &used);
    x->clearcoat_specular.texture = next_texture(f, &used);
    x->clearcoat_tint.texture = next_texture(f, &used);
    m->extensions = x;
    ga_camera* c = &f->cameras[0];
    c->perspective.present = c->orthographic.present = 1;
    c->perspective.has_zfar = c->perspective.has_aspect_ratio = 1;
    c->perspective.has_yfov = c->perspective.has_znear = 1;
    c->orthographic.has_xmag = c->orthographic.has_ymag = c->orthographic.has_znear = c->orthographic.has_zfar = 1;
    c->perspective.zfar = 100.0f;
    f->lights[0].has_spot = 1;
    f->lights[0].has_range = 1;
    f->lights[0].range = 7.0f;
    for (int i = 0; i < 3; i++) {
        f->node_extensions[i].light = -1;
        f->node_extensions[i].visible = 1;
    }
    f->node_extensions[1].has_visibility = 1;
    f->doc.materials = f->materials;
    f->doc.material_count = 1;
    f->doc.cameras = f->cameras;
    f->doc.camera_count = 1;
    f->doc.lights = f->lights;
    f->doc.light_count = 1;
    f->doc.node_extensions = f->node_extensions;
}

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
    fixture_objects(f);
}

static ga_resolved_target resolve_in(const ga_document* doc, const char* pointer) {
    ga_resolved_target t;
    memset(&t, 0xA5, sizeof t); /* every field must be written */
    ga__target_resolve_pointer(doc, pointer, strlen(pointer), &t);
    return t;
}

static ga_resolved_target resolve(const fixture* f, const char* pointer) { return resolve_in(&f->doc, pointer); }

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

    /* mesh weights are not in the glTF Object Model */
    assert_unresolved(&f, "/meshes/0/weights", "not in the glTF Object Model");
    assert_unresolved(&f, "/meshes/0/weights/0", "not in the glTF Object Model");
    assert_unresolved(&f, "/nodes/0/weights/3", "weight index out of range");
    assert_unresolved(&f, "/nodes/0/weights/x", "invalid weights element");
    assert_unresolved(&f, "/nodes/0/weights/01", "invalid weights element");
    assert_unresolved(&f, "/nodes/0/weights/0/0", "invalid weights element");
    assert_unresolved(&f, "/meshes/1/weights", "not in the glTF Object Model");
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
    assert_status(&f, "/nodes/0/extensions/EXT_lights_ies/multiplier", GA_TARGET_UNMODELLED);
    assert_status(&f, "/extensions/EXT_lights_image_based/lights/0/intensity", GA_TARGET_UNMODELLED);
    assert_status(&f, "/materials/0/extensions/KHR_materials_unknown/x", GA_TARGET_UNMODELLED);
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
        if (row->object == GA_TARGET_OBJECT_NODE && row->location.holder == GA_HOLDER_NODE_EXTENSIONS)
            pointer[7] = '1'; /* "/nodes/1/...": the node with the extension */
        ga_resolved_target t = resolve(&f, pointer);
        if (row->flags & GA_TEMPLATE_UNMODELLED) {
            if (t.status != GA_TARGET_UNMODELLED || t.row != row) fail_msg("row %s not matched", row->pointer);
            assert_int_equal(t.object, GA_TARGET_OBJECT_NONE);
            continue;
        }
        if (row->flags & GA_TEMPLATE_NOT_IN_OBJECT_MODEL) {
            if (t.status != GA_TARGET_UNRESOLVED || strcmp(t.reason, "not in the glTF Object Model") != 0)
                fail_msg("row %s outside the Object Model resolved", row->pointer);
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

/* Materials, cameras, lights and node visibility are checked against the document: the object
 * index, the property, and that it is defined or defaulted with its enclosing object present. */
static void test_modelled_rows(void** state) {
    (void)state;
    fixture f;
    fixture_init(&f);
    ga_resolved_target t = resolve(&f, "/materials/0/pbrMetallicRoughness/baseColorFactor");
    assert_int_equal(t.status, GA_TARGET_RESOLVED);
    assert_int_equal(t.object, GA_TARGET_OBJECT_MATERIAL);
    assert_int_equal(t.value_type, GA_VALUE_TYPE_FLOAT4);
    assert_int_equal(t.components, 4);
    assert_false(t.slerp);
    assert_int_equal(ga__target_accessor_type(&t), GA_TYPE_VEC4);
    assert_unresolved(&f, "/materials/1/pbrMetallicRoughness/baseColorFactor", "material index out of range");
    assert_unresolved(&f, "/materials/0/doubleSided", "read-only material property");
    assert_unresolved(&f, "/materials/0/normalTexture/offset", "not a material property");
    assert_unresolved(&f, "/materials/0/pbrMetallicRoughness/baseColorFactor/1", "not a material property");
    assert_unresolved(&f, "/materials/0/normalTexture/extensions/KHR_texture_transform/texCoord",
                      "not in the glTF Object Model");
    assert_unresolved(&f, "/cameras/1/perspective/yfov", "camera index out of range");
    assert_unresolved(&f, "/extensions/KHR_lights_punctual/lights/1/color", "light index out of range");
    assert_unresolved(&f, "/nodes/3/extensions/KHR_node_visibility/visible", "node index out of range");

    t = resolve(&f, "/nodes/1/extensions/KHR_node_visibility/visible");
    assert_int_equal(t.status, GA_TARGET_RESOLVED);
    assert_int_equal(t.value_type, GA_VALUE_TYPE_BOOL);
    assert_true(t.interpolations == 1u << GA_INTERPOLATION_STEP);
    assert_false(ga__target_allows(&t, GA_INTERPOLATION_LINEAR));

    /* enclosing objects absent: undefined, still typed */
    t = resolve(&f, "/nodes/0/extensions/KHR_node_visibility/visible");
    assert_int_equal(t.status, GA_TARGET_UNDEFINED);
    assert_string_equal(t.reason, "its enclosing object is absent");
    assert_int_equal(t.object, GA_TARGET_OBJECT_NODE);
    assert_int_equal(ga__target_accessor_type(&t), GA_TYPE_SCALAR);
    f.textures[2].has_transform = 0; /* normalTexture */
    assert_int_equal(resolve(&f, "/materials/0/normalTexture/extensions/KHR_texture_transform/offset").status,
                     GA_TARGET_UNDEFINED);
    assert_int_equal(resolve(&f, "/materials/0/normalTexture/scale").status, GA_TARGET_RESOLVED);
    f.materials[0].normal_texture = NULL;
    assert_int_equal(resolve(&f, "/materials/0/normalTexture/scale").status, GA_TARGET_UNDEFINED);
    f.materials[0].has_pbr_metallic_roughness = 0;
    assert_int_equal(resolve(&f, "/materials/0/pbrMetallicRoughness/metallicFactor").status, GA_TARGET_UNDEFINED);
    f.materials[0].has_metallic_factor = 1; /* defined values need no check of the parent */
    assert_int_equal(resolve(&f, "/materials/0/pbrMetallicRoughness/metallicFactor").status, GA_TARGET_RESOLVED);
    assert_int_equal(resolve(&f, "/materials/0/alphaCutoff").status, GA_TARGET_RESOLVED);
    f.extensions.ior.present = 0;
    assert_int_equal(resolve(&f, "/materials/0/extensions/KHR_materials_ior/ior").status, GA_TARGET_UNDEFINED);
    f.materials[0].extensions = NULL;
    assert_int_equal(resolve(&f, "/materials/0/extensions/KHR_materials_volume/thicknessFactor").status,
                     GA_TARGET_UNDEFINED);
    f.lights[0].has_spot = 0;
    assert_int_equal(resolve(&f, "/extensions/KHR_lights_punctual/lights/0/spot/innerConeAngle").status,
                     GA_TARGET_UNDEFINED);
    f.doc.node_extensions = NULL;
    assert_int_equal(resolve(&f, "/nodes/1/extensions/KHR_node_visibility/visible").status, GA_TARGET_UNDEFINED);

    /* no default: defined or undefined */
    assert_int_equal(resolve(&f, "/extensions/KHR_lights_punctual/lights/0/range").status, GA_TARGET_RESOLVED);
    f.lights[0].has_range = 0;
    t = resolve(&f, "/extensions/KHR_lights_punctual/lights/0/range");
    assert_int_equal(t.status, GA_TARGET_UNDEFINED);
    assert_string_equal(t.reason, "not defined and without a default");
    f.cameras[0].perspective.has_aspect_ratio = 0;
    assert_int_equal(resolve(&f, "/cameras/0/perspective/aspectRatio").status, GA_TARGET_UNDEFINED);
    assert_int_equal(resolve(&f, "/cameras/0/perspective/zfar").status, GA_TARGET_RESOLVED);
    f.cameras[0].orthographic.present = 0;
    f.cameras[0].orthographic.has_xmag = 0;
    assert_int_equal(resolve(&f, "/cameras/0/orthographic/xmag").status, GA_TARGET_UNDEFINED);

    /* unmodelled rows stay typed and unchecked */
    t = resolve(&f, "/nodes.length");
    assert_int_equal(t.status, GA_TARGET_UNMODELLED);
    assert_int_equal(t.row->object, GA_TARGET_OBJECT_ROOT);
    assert_true(t.row->flags & GA_TEMPLATE_READ_ONLY);
    t = resolve(&f, "/extensions/EXT_lights_image_based/lights/9/rotation");
    assert_int_equal(t.status, GA_TARGET_UNMODELLED);
    assert_int_equal(t.value_type, GA_VALUE_TYPE_FLOAT4);
    assert_null(resolve(&f, "/scene/0").row);
}

/* Every modelled row's rest value on an object where nothing is defined but every enclosing object
 * exists is the row's default: the parser's defaults (loaded from JSON) agree with the table. */
static void test_defaults_agree_with_table(void** state) {
    (void)state;
    static const char json[] =
        "{\"asset\":{\"version\":\"2.0\"},\"extensionsUsed\":[\"KHR_node_visibility\",\"KHR_lights_punctual\","
        "\"KHR_texture_transform\",\"KHR_materials_anisotropy\",\"KHR_materials_clearcoat\",\"KHR_materials_"
        "dispersion\",\"KHR_materials_emissive_strength\",\"KHR_materials_ior\",\"KHR_materials_iridescence\","
        "\"KHR_materials_sheen\",\"KHR_materials_specular\",\"KHR_materials_transmission\",\"KHR_materials_volume\","
        "\"ADOBE_materials_clearcoat_specular\",\"ADOBE_materials_clearcoat_tint\"],"
        "\"textures\":[{}],\"nodes\":[{\"extensions\":{\"KHR_node_visibility\":{}}}],"
        "\"extensions\":{\"KHR_lights_punctual\":{\"lights\":[{\"type\":\"spot\",\"spot\":{}}]}},"
        "\"materials\":[{\"pbrMetallicRoughness\":{\"baseColorTexture\":{\"index\":0,\"texCoord\":2,"
        "\"extensions\":{\"KHR_texture_transform\":{}}}},"
        "\"extensions\":{\"KHR_materials_anisotropy\":{},\"KHR_materials_clearcoat\":{\"clearcoatNormalTexture\":"
        "{\"index\":0}},\"KHR_materials_dispersion\":{},\"KHR_materials_emissive_strength\":{},"
        "\"KHR_materials_ior\":{},\"KHR_materials_iridescence\":{},\"KHR_materials_sheen\":{},"
        "\"KHR_materials_specular\":{},\"KHR_materials_transmission\":{},\"KHR_materials_volume\":{},"
        "\"ADOBE_materials_clearcoat_specular\":{},\"ADOBE_materials_clearcoat_tint\":{}}}]}";
    ga_load_options options;
    memset(&options, 0, sizeof options);
    ga_document* doc = NULL;
    assert_int_equal(ga_load_memory(&options, json, sizeof json - 1, NULL, &doc), GA_SUCCESS);
    uint32_t count = 0, checked = 0;
    const ga_target_template* rows = ga__target_templates(&count);
    for (uint32_t i = 0; i < count; i++) {
        const ga_target_template* row = &rows[i];
        if (row->location.holder == GA_HOLDER_NONE || row->default_kind != GA_DEFAULT_CONSTANT) continue;
        bool textured = row->location.texture != GA_NO_TEXTURE;
        if (textured && !strstr(row->pointer, "/baseColorTexture/") &&
            !strstr(row->pointer, "clearcoatNormalTexture/scale"))
            continue; /* the other textureInfos are absent here */
        char pointer[160];
        instantiate(row->pointer, pointer, sizeof pointer);
        ga_resolved_target t = resolve_in(doc, pointer);
        if (t.status != GA_TARGET_RESOLVED) fail_msg("%s: status %d", pointer, (int)t.status);
        float v[4] = {-7, -7, -7, -7};
        assert_true(ga__target_rest_value(doc, &t, v));
        for (uint32_t k = 0; k < t.components; k++)
            if (!(v[k] == row->default_value[k]))
                fail_msg("%s[%u]: %g, table %g", pointer, k, v[k], row->default_value[k]);
        checked++;
    }
    if (checked < 36) fail_msg("only %u rows checked", checked);
    /* the texCoord fallback: the textureInfo's texCoord */
    const ga_texture_info* info = doc->materials[0].base_color_texture;
    assert_non_null(info);
    assert_int_equal(info->transform.tex_coord, 2);
    assert_false(info->transform.has_tex_coord);
    assert_true(info->has_transform);
    assert_null(doc->materials[0].normal_texture);
    assert_int_equal(doc->lights[0].type, GA_LIGHT_SPOT);
    assert_false(doc->lights[0].has_range);
    ga_resolved_target t = resolve_in(doc, "/extensions/KHR_lights_punctual/lights/0/range");
    assert_int_equal(t.status, GA_TARGET_UNDEFINED);
    ga_document_free(doc);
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
    /* modelled objects: the document's value (the parser stores defaults) */
    f.materials[0].base_color_factor[1] = 0.5f;
    t = resolve(&f, "/materials/0/pbrMetallicRoughness/baseColorFactor");
    assert_true(ga__target_rest_value(&f.doc, &t, v));
    assert_true(v[0] == 0.0f && v[1] == 0.5f && v[2] == 0.0f && v[3] == 0.0f);
    t = resolve(&f, "/extensions/KHR_lights_punctual/lights/0/range");
    assert_true(ga__target_rest_value(&f.doc, &t, v));
    assert_true(v[0] == 7.0f);
    f.node_extensions[1].visible = 0;
    t = resolve(&f, "/nodes/1/extensions/KHR_node_visibility/visible");
    assert_true(ga__target_rest_value(&f.doc, &t, v));
    assert_true(v[0] == 0.0f);
    f.node_extensions[1].visible = 1;
    assert_true(ga__target_rest_value(&f.doc, &t, v));
    assert_true(v[0] == 1.0f);
    f.lights[0].has_range = 0; /* undefined without default: no value */
    t = resolve(&f, "/extensions/KHR_lights_punctual/lights/0/range");
    assert_false(ga__target_rest_value(&f.doc, &t, v));

    /* not resolved: no value */
    t = resolve(&f, "/nodes/7/translation");
    assert_false(ga__target_rest_value(&f.doc, &t, v));
    t = resolve(&f, "/nodes/0/matrix");
    assert_false(ga__target_rest_value(&f.doc, &t, v));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_classic_channels),    cmocka_unit_test(test_pointer_equals_classic),
        cmocka_unit_test(test_pointer_weights),     cmocka_unit_test(test_pointer_failures),
        cmocka_unit_test(test_pointer_unmodelled),  cmocka_unit_test(test_template_table),
        cmocka_unit_test(test_interpolation_rules), cmocka_unit_test(test_template_metadata),
        cmocka_unit_test(test_modelled_rows),       cmocka_unit_test(test_defaults_agree_with_table),
        cmocka_unit_test(test_read_only_node_rows), cmocka_unit_test(test_rest_values),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
