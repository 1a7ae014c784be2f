/* The objects KHR_animation_pointer can animate: materials (core, KHR_texture_transform and the
 * KHR_materials_* of the Object Model), cameras, KHR_lights_punctual lights, and the node extensions
 * KHR_lights_punctual and KHR_node_visibility. A lenient reader: a wrong type is reported with the
 * validator's code and JSON pointer, the value keeps its default, and loading goes on (the load
 * policy lets these codes continue under these objects, see core/diag.c). Only animatable values and
 * what decides their presence are read; everything else of these objects is left to renderers. */
#include "io/parse.h"

#include <math.h>
#include <stdio.h>

typedef struct ga_op {
    const ga_json* json;
    ga_arena* arena;
    ga_diag_sink* sink;
    uint64_t budget; /* arena bytes allowed (the memory ratio budget) */
    uint32_t texture_count, light_count;
    bool out_of_memory, limit_hit;
    size_t length;
    char path[384];
} ga_op;

static const ga_json_token* ga__op_tok(const ga_op* op, uint32_t i) { return &op->json->tokens[i]; }
static ga_json_type ga__op_type(const ga_op* op, uint32_t i) { return (ga_json_type)op->json->tokens[i].type; }

/* Appends "/segment" (truncated to the buffer); returns the length to restore. */
static size_t ga__op_push(ga_op* op, const char* segment) {
    size_t saved = op->length;
    int n = snprintf(op->path + op->length, sizeof op->path - op->length, "/%s", segment);
    if (n > 0) op->length += (size_t)n < sizeof op->path - op->length ? (size_t)n : sizeof op->path - 1 - op->length;
    return saved;
}

static size_t ga__op_push_index(ga_op* op, uint32_t index) {
    char text[16];
    snprintf(text, sizeof text, "%u", index);
    return ga__op_push(op, text);
}

static void ga__op_pop(ga_op* op, size_t saved) {
    op->length = saved;
    op->path[saved] = 0;
}

#define GA_OP_ERROR(op, leaf, code, ...)                                                                               \
    do {                                                                                                               \
        char pointer_[448];                                                                                            \
        snprintf(pointer_, sizeof pointer_, (leaf)[0] ? "%s/%s" : "%s%s", (op)->path, leaf);                           \
        ga__report((op)->sink, GA_SEVERITY_ERROR, code, pointer_, __VA_ARGS__);                                        \
    } while (0)

static const char* ga__op_type_name(ga_json_type type) {
    switch (type) {
    case GA_JSON_OBJECT: return "object";
    case GA_JSON_ARRAY: return "array";
    case GA_JSON_STRING: return "string";
    case GA_JSON_NUMBER: return "number";
    case GA_JSON_TRUE:
    case GA_JSON_FALSE: return "boolean";
    case GA_JSON_NULL: return "null";
    }
    return "value";
}

static void ga__op_type_mismatch(ga_op* op, uint32_t value, const char* leaf, const char* expected) {
    GA_OP_ERROR(op, leaf, "TYPE_MISMATCH", "Type mismatch. Property value of type '%s' is not a '%s'.",
                ga__op_type_name(ga__op_type(op, value)), expected);
}

typedef ga_json_members ga_op_members;

static ga_op_members ga__op_members(const ga_op* op, uint32_t object) { return ga__json_members(op->json, object); }
static bool ga__op_next(const ga_op* op, ga_op_members* it) { return ga__json_next_member(op->json, it); }

static bool ga__op_key(const ga_op* op, const ga_op_members* it, const char* name) {
    return ga__json_equals(op->json, it->key, name);
}

static void* ga__op_alloc(ga_op* op, size_t size) {
    if (op->arena->total_bytes + size > op->budget) {
        if (!op->limit_hit)
            ga__report(op->sink, GA_SEVERITY_ERROR, "LIMIT_MEMORY", op->path,
                       "Materials, cameras and lights need more than the memory budget of %llu bytes "
                       "(ga_limits.max_memory_ratio).",
                       (unsigned long long)op->budget);
        op->limit_hit = true;
        return NULL;
    }
    void* p = ga__arena_alloc(op->arena, size);
    if (!p) op->out_of_memory = true;
    return p;
}

/* ---- values ------------------------------------------------------------------------------------ */

/* A finite number into *out (kept on error). */
static bool ga__op_number(ga_op* op, uint32_t value, const char* leaf, float* out, uint8_t* has) {
    if (ga__op_type(op, value) != GA_JSON_NUMBER) {
        ga__op_type_mismatch(op, value, leaf, "number");
        return false;
    }
    double d = 0;
    ga__json_number(op->json, value, &d);
    if (!isfinite(d) || fabs(d) > 3.4028234663852886e38) {
        const ga_json_token* t = ga__op_tok(op, value);
        GA_OP_ERROR(op, leaf, "VALUE_NOT_IN_RANGE", "Value %.*s is out of range.", (int)(t->end - t->start),
                    op->json->text + t->start);
        return false;
    }
    *out = (float)d;
    if (has) *has = 1;
    return true;
}

/* An array of exactly `length` numbers into out (all kept on any error). */
static bool ga__op_numbers(ga_op* op, uint32_t value, const char* leaf, uint32_t length, float* out, uint8_t* has) {
    if (ga__op_type(op, value) != GA_JSON_ARRAY) {
        ga__op_type_mismatch(op, value, leaf, "array");
        return false;
    }
    if (ga__op_tok(op, value)->size != length) {
        GA_OP_ERROR(op, leaf, "ARRAY_LENGTH_NOT_IN_LIST", "Invalid array length %u. Valid lengths are: (%u).",
                    ga__op_tok(op, value)->size, length);
        return false;
    }
    float values[4];
    bool ok = true;
    size_t saved = ga__op_push(op, leaf);
    uint32_t token = value + 1;
    for (uint32_t i = 0; i < length; i++) {
        char index[16];
        snprintf(index, sizeof index, "%u", i);
        if (ga__op_type(op, token) != GA_JSON_NUMBER) {
            GA_OP_ERROR(op, index, "ARRAY_TYPE_MISMATCH", "Type mismatch. Array element is not a 'number'.");
            ok = false;
        } else if (!ga__op_number(op, token, index, &values[i], NULL)) {
            ok = false;
        }
        token = ga__op_tok(op, token)->next;
    }
    ga__op_pop(op, saved);
    if (!ok) return false;
    memcpy(out, values, length * sizeof(float));
    if (has) *has = 1;
    return true;
}

/* A non-negative integer: an index into `count` objects, or any (texCoord) when count is UINT32_MAX. */
static bool ga__op_integer(ga_op* op, uint32_t value, const char* leaf, uint32_t count, uint32_t* out) {
    if (ga__op_type(op, value) != GA_JSON_NUMBER) {
        ga__op_type_mismatch(op, value, leaf, "integer");
        return false;
    }
    double d = 0;
    ga__json_number(op->json, value, &d);
    if (d != floor(d)) {
        ga__op_type_mismatch(op, value, leaf, "integer");
        return false;
    }
    const ga_json_token* t = ga__op_tok(op, value);
    if (d < 0 || d > 4294967295.0) {
        if (count != UINT32_MAX) GA_OP_ERROR(op, leaf, "INVALID_INDEX", "Index must be a non-negative integer.");
        else
            GA_OP_ERROR(op, leaf, "VALUE_NOT_IN_RANGE", "Value %.*s is out of range.", (int)(t->end - t->start),
                        op->json->text + t->start);
        return false;
    }
    if (count != UINT32_MAX && d >= (double)count) {
        GA_OP_ERROR(op, leaf, "UNRESOLVED_REFERENCE", "Unresolved reference: %.*s.", (int)(t->end - t->start),
                    op->json->text + t->start);
        return false;
    }
    *out = (uint32_t)d;
    return true;
}

static bool ga__op_bool(ga_op* op, uint32_t value, const char* leaf, uint8_t* out, uint8_t* has) {
    ga_json_type type = ga__op_type(op, value);
    if (type != GA_JSON_TRUE && type != GA_JSON_FALSE) {
        ga__op_type_mismatch(op, value, leaf, "boolean");
        return false;
    }
    *out = type == GA_JSON_TRUE;
    if (has) *has = 1;
    return true;
}

static bool ga__op_object(ga_op* op, uint32_t value, const char* leaf) {
    if (ga__op_type(op, value) == GA_JSON_OBJECT) return true;
    ga__op_type_mismatch(op, value, leaf, "object");
    return false;
}

/* A string compared against `names` (index + 1, 0 when it is none of them: VALUE_NOT_IN_LIST). */
static int ga__op_enum(ga_op* op, uint32_t value, const char* leaf, const char* const* names, int count) {
    if (ga__op_type(op, value) != GA_JSON_STRING) {
        ga__op_type_mismatch(op, value, leaf, "string");
        return 0;
    }
    for (int i = 0; i < count; i++)
        if (ga__json_equals(op->json, value, names[i])) return i + 1;
    const ga_json_token* t = ga__op_tok(op, value);
    GA_OP_ERROR(op, leaf, "VALUE_NOT_IN_LIST", "Invalid value '%.*s'.", (int)(t->end - t->start),
                op->json->text + t->start);
    return 0;
}

static void ga__op_name(ga_op* op, uint32_t value, ga_string* out) {
    if (ga__op_type(op, value) != GA_JSON_STRING) {
        ga__op_type_mismatch(op, value, "name", "string");
        return;
    }
    if (!ga__json_string(op->json, value, op->arena, out)) op->out_of_memory = true;
}

/* ---- textureInfo ------------------------------------------------------------------------------ */

static void ga__op_texture_transform(ga_op* op, uint32_t value, ga_texture_info* info) {
    if (!ga__op_object(op, value, "KHR_texture_transform")) return;
    info->has_transform = 1;
    ga_texture_transform* t = &info->transform;
    size_t saved = ga__op_push(op, "KHR_texture_transform");
    ga_op_members it = ga__op_members(op, value);
    while (ga__op_next(op, &it)) {
        if (ga__op_key(op, &it, "offset")) ga__op_numbers(op, it.value, "offset", 2, t->offset, &t->has_offset);
        else if (ga__op_key(op, &it, "rotation"))
            ga__op_number(op, it.value, "rotation", &t->rotation, &t->has_rotation);
        else if (ga__op_key(op, &it, "scale")) ga__op_numbers(op, it.value, "scale", 2, t->scale, &t->has_scale);
        else if (ga__op_key(op, &it, "texCoord") && ga__op_integer(op, it.value, "texCoord", UINT32_MAX, &t->tex_coord))
            t->has_tex_coord = 1;
    }
    ga__op_pop(op, saved);
}

/* A textureInfo object at member `leaf`; `scale_key` is "scale", "strength" or NULL. NULL when it
 * is not an object (reported). */
static const ga_texture_info* ga__op_texture(ga_op* op, uint32_t value, const char* leaf, const char* scale_key) {
    if (!ga__op_object(op, value, leaf)) return NULL;
    ga_texture_info* info = (ga_texture_info*)ga__op_alloc(op, sizeof *info);
    if (!info) return NULL;
    info->index = -1;
    info->scale = 1.0f;
    info->transform.scale[0] = info->transform.scale[1] = 1.0f;
    size_t saved = ga__op_push(op, leaf);
    uint32_t extensions = 0;
    bool has_index = false;
    ga_op_members it = ga__op_members(op, value);
    while (ga__op_next(op, &it)) {
        uint32_t index = 0;
        if (ga__op_key(op, &it, "index")) {
            has_index = true;
            if (ga__op_integer(op, it.value, "index", op->texture_count, &index)) info->index = (int32_t)index;
        } else if (ga__op_key(op, &it, "texCoord")) {
            if (ga__op_integer(op, it.value, "texCoord", UINT32_MAX, &info->tex_coord)) info->has_tex_coord = 1;
        } else if (scale_key && ga__op_key(op, &it, scale_key)) {
            ga__op_number(op, it.value, scale_key, &info->scale, &info->has_scale);
        } else if (ga__op_key(op, &it, "extensions")) {
            if (ga__op_object(op, it.value, "extensions")) extensions = it.value;
        }
    }
    if (!has_index) GA_OP_ERROR(op, "", "UNDEFINED_PROPERTY", "Property 'index' must be defined.");
    if (extensions) {
        size_t at = ga__op_push(op, "extensions");
        ga_op_members e = ga__op_members(op, extensions);
        while (ga__op_next(op, &e))
            if (ga__op_key(op, &e, "KHR_texture_transform")) ga__op_texture_transform(op, e.value, info);
        ga__op_pop(op, at);
    }
    if (!info->transform.has_tex_coord) info->transform.tex_coord = info->tex_coord;
    ga__op_pop(op, saved);
    return info;
}

/* ---- materials -------------------------------------------------------------------------------- */

static void ga__op_pbr(ga_op* op, uint32_t value, ga_material* m) {
    if (!ga__op_object(op, value, "pbrMetallicRoughness")) return;
    m->has_pbr_metallic_roughness = 1;
    size_t saved = ga__op_push(op, "pbrMetallicRoughness");
    ga_op_members it = ga__op_members(op, value);
    while (ga__op_next(op, &it)) {
        if (ga__op_key(op, &it, "baseColorFactor"))
            ga__op_numbers(op, it.value, "baseColorFactor", 4, m->base_color_factor, &m->has_base_color_factor);
        else if (ga__op_key(op, &it, "metallicFactor"))
            ga__op_number(op, it.value, "metallicFactor", &m->metallic_factor, &m->has_metallic_factor);
        else if (ga__op_key(op, &it, "roughnessFactor"))
            ga__op_number(op, it.value, "roughnessFactor", &m->roughness_factor, &m->has_roughness_factor);
        else if (ga__op_key(op, &it, "baseColorTexture"))
            m->base_color_texture = ga__op_texture(op, it.value, "baseColorTexture", NULL);
        else if (ga__op_key(op, &it, "metallicRoughnessTexture"))
            m->metallic_roughness_texture = ga__op_texture(op, it.value, "metallicRoughnessTexture", NULL);
    }
    ga__op_pop(op, saved);
}

/* One member of a KHR_materials_* object: a number, a float3 or a textureInfo. */
typedef enum ga_op_kind { GA_OP_FLOAT, GA_OP_FLOAT3, GA_OP_TEXTURE, GA_OP_NORMAL_TEXTURE } ga_op_kind;

typedef struct ga_op_field {
    const char* key;
    ga_op_kind kind;
    size_t value; /* offsetof in ga_material_extensions: float, float[3] or const ga_texture_info* */
    size_t has;   /* offsetof of the uint8_t has_ flag (unused for textures) */
} ga_op_field;

typedef struct ga_op_extension {
    const char* name;
    size_t present; /* offsetof of the extension's `present` */
    const ga_op_field* fields;
    uint32_t field_count;
} ga_op_extension;

#define GA_OPX(member) offsetof(ga_material_extensions, member)
#define GA_OP_F(key, member, has)                                                                                      \
    { key, GA_OP_FLOAT, GA_OPX(member), GA_OPX(has) }
#define GA_OP_F3(key, member, has)                                                                                     \
    { key, GA_OP_FLOAT3, GA_OPX(member), GA_OPX(has) }
#define GA_OP_T(key, member)                                                                                           \
    { key, GA_OP_TEXTURE, GA_OPX(member), 0 }
#define GA_OP_COUNT(a) ((uint32_t)(sizeof(a) / sizeof((a)[0])))

static const ga_op_field ga__op_anisotropy[] = {
    GA_OP_F("anisotropyStrength", anisotropy.strength, anisotropy.has_strength),
    GA_OP_F("anisotropyRotation", anisotropy.rotation, anisotropy.has_rotation),
    GA_OP_T("anisotropyTexture", anisotropy.texture)};
static const ga_op_field ga__op_clearcoat[] = {
    GA_OP_F("clearcoatFactor", clearcoat.factor, clearcoat.has_factor),
    GA_OP_F("clearcoatRoughnessFactor", clearcoat.roughness_factor, clearcoat.has_roughness_factor),
    GA_OP_T("clearcoatTexture", clearcoat.texture),
    GA_OP_T("clearcoatRoughnessTexture", clearcoat.roughness_texture),
    {"clearcoatNormalTexture", GA_OP_NORMAL_TEXTURE, GA_OPX(clearcoat.normal_texture), 0}};
static const ga_op_field ga__op_dispersion[] = {GA_OP_F("dispersion", dispersion.value, dispersion.has_value)};
static const ga_op_field ga__op_emissive_strength[] = {
    GA_OP_F("emissiveStrength", emissive_strength.value, emissive_strength.has_value)};
static const ga_op_field ga__op_ior[] = {GA_OP_F("ior", ior.value, ior.has_value)};
static const ga_op_field ga__op_iridescence[] = {
    GA_OP_F("iridescenceFactor", iridescence.factor, iridescence.has_factor),
    GA_OP_F("iridescenceIor", iridescence.ior, iridescence.has_ior),
    GA_OP_F("iridescenceThicknessMinimum", iridescence.thickness_minimum, iridescence.has_thickness_minimum),
    GA_OP_F("iridescenceThicknessMaximum", iridescence.thickness_maximum, iridescence.has_thickness_maximum),
    GA_OP_T("iridescenceTexture", iridescence.texture),
    GA_OP_T("iridescenceThicknessTexture", iridescence.thickness_texture)};
static const ga_op_field ga__op_sheen[] = {
    GA_OP_F3("sheenColorFactor", sheen.color_factor, sheen.has_color_factor),
    GA_OP_F("sheenRoughnessFactor", sheen.roughness_factor, sheen.has_roughness_factor),
    GA_OP_T("sheenColorTexture", sheen.color_texture), GA_OP_T("sheenRoughnessTexture", sheen.roughness_texture)};
static const ga_op_field ga__op_specular[] = {
    GA_OP_F("specularFactor", specular.factor, specular.has_factor),
    GA_OP_F3("specularColorFactor", specular.color_factor, specular.has_color_factor),
    GA_OP_T("specularTexture", specular.texture), GA_OP_T("specularColorTexture", specular.color_texture)};
static const ga_op_field ga__op_transmission[] = {
    GA_OP_F("transmissionFactor", transmission.factor, transmission.has_factor),
    GA_OP_T("transmissionTexture", transmission.texture)};
static const ga_op_field ga__op_volume[] = {
    GA_OP_F("thicknessFactor", volume.thickness_factor, volume.has_thickness_factor),
    GA_OP_F("attenuationDistance", volume.attenuation_distance, volume.has_attenuation_distance),
    GA_OP_F3("attenuationColor", volume.attenuation_color, volume.has_attenuation_color),
    GA_OP_T("thicknessTexture", volume.thickness_texture)};
static const ga_op_field ga__op_clearcoat_specular[] = {
    GA_OP_F("clearcoatIor", clearcoat_specular.ior, clearcoat_specular.has_ior),
    GA_OP_F("clearcoatSpecularFactor", clearcoat_specular.specular_factor, clearcoat_specular.has_specular_factor),
    GA_OP_T("clearcoatSpecularTexture", clearcoat_specular.texture)};
static const ga_op_field ga__op_clearcoat_tint[] = {
    GA_OP_F3("clearcoatTintFactor", clearcoat_tint.factor, clearcoat_tint.has_factor),
    GA_OP_T("clearcoatTintTexture", clearcoat_tint.texture)};

#define GA_OP_EXT(name, member, fields)                                                                                \
    { name, GA_OPX(member.present), fields, GA_OP_COUNT(fields) }
static const ga_op_extension ga__op_extensions[] = {
    GA_OP_EXT("KHR_materials_anisotropy", anisotropy, ga__op_anisotropy),
    GA_OP_EXT("KHR_materials_clearcoat", clearcoat, ga__op_clearcoat),
    GA_OP_EXT("KHR_materials_dispersion", dispersion, ga__op_dispersion),
    GA_OP_EXT("KHR_materials_emissive_strength", emissive_strength, ga__op_emissive_strength),
    GA_OP_EXT("KHR_materials_ior", ior, ga__op_ior),
    GA_OP_EXT("KHR_materials_iridescence", iridescence, ga__op_iridescence),
    GA_OP_EXT("KHR_materials_sheen", sheen, ga__op_sheen),
    GA_OP_EXT("KHR_materials_specular", specular, ga__op_specular),
    GA_OP_EXT("KHR_materials_transmission", transmission, ga__op_transmission),
    GA_OP_EXT("KHR_materials_volume", volume, ga__op_volume),
    GA_OP_EXT("ADOBE_materials_clearcoat_specular", clearcoat_specular, ga__op_clearcoat_specular),
    GA_OP_EXT("ADOBE_materials_clearcoat_tint", clearcoat_tint, ga__op_clearcoat_tint),
};

/* The schemas' defaults of every KHR_materials_* value (target.c's table holds the same numbers;
 * test_target checks that they agree). */
static void ga__op_extension_defaults(ga_material_extensions* x) {
    x->emissive_strength.value = 1.0f;
    x->ior.value = 1.5f;
    x->iridescence.ior = 1.3f;
    x->iridescence.thickness_minimum = 100.0f;
    x->iridescence.thickness_maximum = 400.0f;
    x->specular.factor = 1.0f;
    x->specular.color_factor[0] = x->specular.color_factor[1] = x->specular.color_factor[2] = 1.0f;
    x->volume.attenuation_distance = INFINITY;
    x->volume.attenuation_color[0] = x->volume.attenuation_color[1] = x->volume.attenuation_color[2] = 1.0f;
    x->clearcoat_specular.ior = 1.5f;
    x->clearcoat_specular.specular_factor = 1.0f;
    x->clearcoat_tint.factor[0] = x->clearcoat_tint.factor[1] = x->clearcoat_tint.factor[2] = 1.0f;
}

static void ga__op_material_extension(ga_op* op, uint32_t value, const ga_op_extension* e, ga_material_extensions* x) {
    uint8_t* base = (uint8_t*)x;
    base[e->present] = 1;
    size_t saved = ga__op_push(op, e->name);
    ga_op_members it = ga__op_members(op, value);
    while (ga__op_next(op, &it)) {
        for (uint32_t f = 0; f < e->field_count; f++) {
            const ga_op_field* field = &e->fields[f];
            if (!ga__op_key(op, &it, field->key)) continue;
            float* floats = (float*)(void*)(base + field->value);
            switch (field->kind) {
            case GA_OP_FLOAT: ga__op_number(op, it.value, field->key, floats, base + field->has); break;
            case GA_OP_FLOAT3: ga__op_numbers(op, it.value, field->key, 3, floats, base + field->has); break;
            case GA_OP_TEXTURE:
            case GA_OP_NORMAL_TEXTURE: {
                const ga_texture_info* info =
                    ga__op_texture(op, it.value, field->key, field->kind == GA_OP_NORMAL_TEXTURE ? "scale" : NULL);
                memcpy(base + field->value, &info, sizeof info);
                break;
            }
            }
            break;
        }
    }
    ga__op_pop(op, saved);
}

static void ga__op_material_extensions(ga_op* op, uint32_t value, ga_material* m) {
    if (!ga__op_object(op, value, "extensions")) return;
    ga_material_extensions* x = NULL;
    size_t saved = ga__op_push(op, "extensions");
    ga_op_members it = ga__op_members(op, value);
    while (ga__op_next(op, &it)) {
        for (uint32_t i = 0; i < GA_OP_COUNT(ga__op_extensions); i++) {
            if (!ga__op_key(op, &it, ga__op_extensions[i].name)) continue;
            if (!ga__op_object(op, it.value, ga__op_extensions[i].name)) break;
            if (!x) {
                x = (ga_material_extensions*)ga__op_alloc(op, sizeof *x);
                if (!x) break;
                ga__op_extension_defaults(x);
            }
            ga__op_material_extension(op, it.value, &ga__op_extensions[i], x);
            break;
        }
    }
    ga__op_pop(op, saved);
    m->extensions = x;
}

static void ga__op_material(ga_op* op, uint32_t value, ga_material* m) {
    static const char* const alpha_modes[] = {"OPAQUE", "MASK", "BLEND"};
    ga_op_members it = ga__op_members(op, value);
    while (ga__op_next(op, &it)) {
        if (ga__op_key(op, &it, "pbrMetallicRoughness")) ga__op_pbr(op, it.value, m);
        else if (ga__op_key(op, &it, "normalTexture"))
            m->normal_texture = ga__op_texture(op, it.value, "normalTexture", "scale");
        else if (ga__op_key(op, &it, "occlusionTexture"))
            m->occlusion_texture = ga__op_texture(op, it.value, "occlusionTexture", "strength");
        else if (ga__op_key(op, &it, "emissiveTexture"))
            m->emissive_texture = ga__op_texture(op, it.value, "emissiveTexture", NULL);
        else if (ga__op_key(op, &it, "emissiveFactor"))
            ga__op_numbers(op, it.value, "emissiveFactor", 3, m->emissive_factor, &m->has_emissive_factor);
        else if (ga__op_key(op, &it, "alphaCutoff"))
            ga__op_number(op, it.value, "alphaCutoff", &m->alpha_cutoff, &m->has_alpha_cutoff);
        else if (ga__op_key(op, &it, "alphaMode")) {
            int mode = ga__op_enum(op, it.value, "alphaMode", alpha_modes, 3);
            if (mode) {
                m->alpha_mode = (ga_alpha_mode)(mode - 1);
                m->has_alpha_mode = 1;
            }
        } else if (ga__op_key(op, &it, "doubleSided"))
            ga__op_bool(op, it.value, "doubleSided", &m->double_sided, &m->has_double_sided);
        else if (ga__op_key(op, &it, "extensions")) ga__op_material_extensions(op, it.value, m);
        else if (ga__op_key(op, &it, "name")) ga__op_name(op, it.value, &m->name);
    }
}

static void ga__op_material_defaults(ga_material* m) {
    for (int i = 0; i < 4; i++) m->base_color_factor[i] = 1.0f;
    m->metallic_factor = m->roughness_factor = 1.0f;
    m->alpha_cutoff = 0.5f;
    m->alpha_mode = GA_ALPHA_OPAQUE;
    m->name.data = ""; /* absent strings are "" in the document */
}

/* ---- cameras ---------------------------------------------------------------------------------- */

static void ga__op_camera_values(ga_op* op, uint32_t value, const char* leaf, bool perspective, ga_camera* c) {
    if (!ga__op_object(op, value, leaf)) return;
    ga_camera_perspective* p = &c->perspective;
    ga_camera_orthographic* o = &c->orthographic;
    if (perspective) p->present = 1;
    else o->present = 1;
    size_t saved = ga__op_push(op, leaf);
    ga_op_members it = ga__op_members(op, value);
    while (ga__op_next(op, &it)) {
        if (perspective) {
            if (ga__op_key(op, &it, "yfov")) ga__op_number(op, it.value, "yfov", &p->yfov, &p->has_yfov);
            else if (ga__op_key(op, &it, "znear")) ga__op_number(op, it.value, "znear", &p->znear, &p->has_znear);
            else if (ga__op_key(op, &it, "zfar")) ga__op_number(op, it.value, "zfar", &p->zfar, &p->has_zfar);
            else if (ga__op_key(op, &it, "aspectRatio"))
                ga__op_number(op, it.value, "aspectRatio", &p->aspect_ratio, &p->has_aspect_ratio);
        } else {
            if (ga__op_key(op, &it, "xmag")) ga__op_number(op, it.value, "xmag", &o->xmag, &o->has_xmag);
            else if (ga__op_key(op, &it, "ymag")) ga__op_number(op, it.value, "ymag", &o->ymag, &o->has_ymag);
            else if (ga__op_key(op, &it, "znear")) ga__op_number(op, it.value, "znear", &o->znear, &o->has_znear);
            else if (ga__op_key(op, &it, "zfar")) ga__op_number(op, it.value, "zfar", &o->zfar, &o->has_zfar);
        }
    }
    /* required by the schema (a present but mistyped value was reported as such) */
    static const char* const perspective_required[] = {"yfov", "znear"};
    static const char* const orthographic_required[] = {"xmag", "ymag", "zfar", "znear"};
    const char* const* required = perspective ? perspective_required : orthographic_required;
    for (int k = 0; k < (perspective ? 2 : 4); k++) {
        bool found = false;
        ga_op_members again = ga__op_members(op, value);
        while (ga__op_next(op, &again)) found |= ga__op_key(op, &again, required[k]);
        if (!found) GA_OP_ERROR(op, "", "UNDEFINED_PROPERTY", "Property '%s' must be defined.", required[k]);
    }
    ga__op_pop(op, saved);
}

static void ga__op_camera(ga_op* op, uint32_t value, ga_camera* c) {
    static const char* const types[] = {"perspective", "orthographic"};
    bool has_type = false;
    ga_op_members it = ga__op_members(op, value);
    while (ga__op_next(op, &it)) {
        if (ga__op_key(op, &it, "type")) {
            has_type = true;
            c->type = (ga_camera_type)ga__op_enum(op, it.value, "type", types, 2);
        } else if (ga__op_key(op, &it, "perspective")) {
            ga__op_camera_values(op, it.value, "perspective", true, c);
        } else if (ga__op_key(op, &it, "orthographic")) {
            ga__op_camera_values(op, it.value, "orthographic", false, c);
        } else if (ga__op_key(op, &it, "name")) {
            ga__op_name(op, it.value, &c->name);
        }
    }
    if (!has_type) GA_OP_ERROR(op, "", "UNDEFINED_PROPERTY", "Property 'type' must be defined.");
}

/* ---- lights ----------------------------------------------------------------------------------- */

static void ga__op_spot(ga_op* op, uint32_t value, ga_light* l) {
    if (!ga__op_object(op, value, "spot")) return;
    l->has_spot = 1;
    size_t saved = ga__op_push(op, "spot");
    ga_op_members it = ga__op_members(op, value);
    while (ga__op_next(op, &it)) {
        if (ga__op_key(op, &it, "innerConeAngle"))
            ga__op_number(op, it.value, "innerConeAngle", &l->inner_cone_angle, &l->has_inner_cone_angle);
        else if (ga__op_key(op, &it, "outerConeAngle"))
            ga__op_number(op, it.value, "outerConeAngle", &l->outer_cone_angle, &l->has_outer_cone_angle);
    }
    ga__op_pop(op, saved);
}

static void ga__op_light(ga_op* op, uint32_t value, ga_light* l) {
    static const char* const types[] = {"directional", "point", "spot"};
    l->name.data = "";
    l->color[0] = l->color[1] = l->color[2] = 1.0f;
    l->intensity = 1.0f;
    l->outer_cone_angle = 0.785398163397448309616f;
    bool has_type = false;
    ga_op_members it = ga__op_members(op, value);
    while (ga__op_next(op, &it)) {
        if (ga__op_key(op, &it, "type")) {
            has_type = true;
            l->type = (ga_light_type)ga__op_enum(op, it.value, "type", types, 3);
        } else if (ga__op_key(op, &it, "color")) {
            ga__op_numbers(op, it.value, "color", 3, l->color, &l->has_color);
        } else if (ga__op_key(op, &it, "intensity")) {
            ga__op_number(op, it.value, "intensity", &l->intensity, &l->has_intensity);
        } else if (ga__op_key(op, &it, "range")) {
            ga__op_number(op, it.value, "range", &l->range, &l->has_range);
        } else if (ga__op_key(op, &it, "spot")) {
            ga__op_spot(op, it.value, l);
        } else if (ga__op_key(op, &it, "name")) {
            ga__op_name(op, it.value, &l->name);
        }
    }
    if (!has_type) GA_OP_ERROR(op, "", "UNDEFINED_PROPERTY", "Property 'type' must be defined.");
}

/* Root extensions.KHR_lights_punctual.lights: the array token, 0 when absent or mistyped. */
static uint32_t ga__op_lights_array(ga_op* op, uint32_t root_extensions) {
    if (!root_extensions || ga__op_type(op, root_extensions) != GA_JSON_OBJECT) return 0;
    uint32_t lights = 0;
    ga_op_members it = ga__op_members(op, root_extensions);
    while (ga__op_next(op, &it)) {
        if (!ga__op_key(op, &it, "KHR_lights_punctual") || ga__op_type(op, it.value) != GA_JSON_OBJECT) continue;
        ga__op_push(op, "extensions");
        ga__op_push(op, "KHR_lights_punctual");
        ga_op_members k = ga__op_members(op, it.value);
        while (ga__op_next(op, &k)) {
            if (!ga__op_key(op, &k, "lights")) continue;
            if (ga__op_type(op, k.value) == GA_JSON_ARRAY) lights = k.value;
            else ga__op_type_mismatch(op, k.value, "lights", "array");
        }
        ga__op_pop(op, 0);
    }
    return lights;
}

/* ---- node extensions -------------------------------------------------------------------------- */

static void ga__op_node_extensions(ga_op* op, uint32_t extensions, ga_node_extensions* n) {
    ga_op_members it = ga__op_members(op, extensions);
    while (ga__op_next(op, &it)) {
        bool lights = ga__op_key(op, &it, "KHR_lights_punctual");
        bool visibility = !lights && ga__op_key(op, &it, "KHR_node_visibility");
        if ((!lights && !visibility) || ga__op_type(op, it.value) != GA_JSON_OBJECT) continue;
        size_t saved = ga__op_push(op, lights ? "KHR_lights_punctual" : "KHR_node_visibility");
        if (visibility) n->has_visibility = 1;
        ga_op_members m = ga__op_members(op, it.value);
        uint32_t light = 0;
        bool has_light = false;
        while (ga__op_next(op, &m)) {
            if (visibility && ga__op_key(op, &m, "visible")) {
                ga__op_bool(op, m.value, "visible", &n->visible, &n->has_visible);
            } else if (lights && ga__op_key(op, &m, "light")) {
                has_light = true;
                if (ga__op_integer(op, m.value, "light", op->light_count, &light)) n->light = (int32_t)light;
            }
        }
        if (lights && !has_light) GA_OP_ERROR(op, "", "UNDEFINED_PROPERTY", "Property 'light' must be defined.");
        ga__op_pop(op, saved);
    }
}

static bool ga__op_declared(const ga_document* doc, const char* name) {
    size_t n = strlen(name);
    for (uint32_t i = 0; i < doc->extensions_used_count; i++)
        if (doc->extensions_used[i].length == n && memcmp(doc->extensions_used[i].data, name, n) == 0) return true;
    return false;
}

/* ---- entry ------------------------------------------------------------------------------------ */

/* Allocates `count` records of `size` bytes (zeroed) within the budget. */
static void* ga__op_records(ga_op* op, uint32_t count, size_t size) {
    if (!count) return NULL;
    uint64_t bytes;
    if (!ga__mul_u64(count, size, &bytes) || bytes > SIZE_MAX / 2) bytes = SIZE_MAX / 2; /* fails the budget */
    return ga__op_alloc(op, (size_t)bytes);
}

ga_result ga__parse_animatable_objects(const ga_json* json, ga_arena* arena, const ga_limits* limits,
                                       ga_diag_sink* sink, const ga_object_tokens* tokens, ga_document* doc) {
    ga_op op;
    memset(&op, 0, sizeof op);
    op.json = json;
    op.arena = arena;
    op.sink = sink;
    op.texture_count = tokens->texture_count;
    uint64_t budget = ga__memory_budget(limits, json->size);
    op.budget = budget;

    uint32_t material_count = tokens->materials ? ga__op_tok(&op, tokens->materials)->size : 0;
    ga_material* materials = (ga_material*)ga__op_records(&op, material_count, sizeof(ga_material));
    if (materials) {
        ga__op_push(&op, "materials");
        uint32_t token = tokens->materials + 1;
        for (uint32_t i = 0; i < material_count; i++, token = ga__op_tok(&op, token)->next) {
            ga__op_material_defaults(&materials[i]);
            if (ga__op_type(&op, token) != GA_JSON_OBJECT) continue; /* reported with the collection */
            size_t saved = ga__op_push_index(&op, i);
            ga__op_material(&op, token, &materials[i]);
            ga__op_pop(&op, saved);
        }
        ga__op_pop(&op, 0);
        doc->materials = materials;
        doc->material_count = material_count;
    }

    uint32_t camera_count = tokens->cameras ? ga__op_tok(&op, tokens->cameras)->size : 0;
    ga_camera* cameras = (ga_camera*)ga__op_records(&op, camera_count, sizeof(ga_camera));
    if (cameras) {
        ga__op_push(&op, "cameras");
        uint32_t token = tokens->cameras + 1;
        for (uint32_t i = 0; i < camera_count; i++, token = ga__op_tok(&op, token)->next) {
            cameras[i].name.data = "";
            if (ga__op_type(&op, token) != GA_JSON_OBJECT) continue;
            size_t saved = ga__op_push_index(&op, i);
            ga__op_camera(&op, token, &cameras[i]);
            ga__op_pop(&op, saved);
        }
        ga__op_pop(&op, 0);
        doc->cameras = cameras;
        doc->camera_count = camera_count;
    }

    bool lights_used = ga__op_declared(doc, "KHR_lights_punctual");
    uint32_t lights = lights_used ? ga__op_lights_array(&op, tokens->root_extensions) : 0;
    uint32_t light_count = lights ? ga__op_tok(&op, lights)->size : 0;
    ga_light* light_records = (ga_light*)ga__op_records(&op, light_count, sizeof(ga_light));
    if (light_records) {
        ga__op_push(&op, "extensions");
        ga__op_push(&op, "KHR_lights_punctual");
        ga__op_push(&op, "lights");
        uint32_t token = lights + 1;
        for (uint32_t i = 0; i < light_count; i++, token = ga__op_tok(&op, token)->next) {
            size_t saved = ga__op_push_index(&op, i);
            light_records[i].name.data = "";
            if (ga__op_type(&op, token) != GA_JSON_OBJECT) ga__op_type_mismatch(&op, token, "", "object");
            else ga__op_light(&op, token, &light_records[i]);
            ga__op_pop(&op, saved);
        }
        ga__op_pop(&op, 0);
        doc->lights = light_records;
        doc->light_count = light_count;
    }
    op.light_count = doc->light_count;

    bool visibility_used = ga__op_declared(doc, "KHR_node_visibility");
    if ((lights_used || visibility_used) && doc->node_count && tokens->nodes) {
        ga_node_extensions* nodes =
            (ga_node_extensions*)ga__op_records(&op, doc->node_count, sizeof(ga_node_extensions));
        if (nodes) {
            ga__op_push(&op, "nodes");
            uint32_t token = tokens->nodes + 1;
            for (uint32_t i = 0; i < doc->node_count; i++, token = ga__op_tok(&op, token)->next) {
                nodes[i].light = -1;
                nodes[i].visible = 1;
                if (ga__op_type(&op, token) != GA_JSON_OBJECT) continue;
                ga_op_members it = ga__op_members(&op, token);
                while (ga__op_next(&op, &it)) {
                    if (!ga__op_key(&op, &it, "extensions") || ga__op_type(&op, it.value) != GA_JSON_OBJECT) continue;
                    size_t saved = ga__op_push_index(&op, i);
                    ga__op_push(&op, "extensions");
                    ga__op_node_extensions(&op, it.value, &nodes[i]);
                    ga__op_pop(&op, saved);
                }
            }
            ga__op_pop(&op, 0);
            doc->node_extensions = nodes;
        }
    }
    if (op.out_of_memory) return GA_ERROR_OUT_OF_MEMORY;
    if (op.limit_hit) return GA_ERROR_LIMIT_EXCEEDED;
    return GA_SUCCESS;
}
