/* Channel target resolution (see target.h). A pointer is split into RFC 6901 reference tokens and
 * matched against a table of Object Model templates; adding an animatable property is adding a
 * row (and, for a new kind of object, a row in the object table). */
#include "model/target.h"

#include <math.h>

/* ---- tables --------------------------------------------------------------------------------- */

/* clang-format off */
/* (one table row per template reads better than one field per line) */
/* Row builders. U: the document does not model the object yet (GA_TEMPLATE_UNMODELLED). */
#define GA_U GA_TEMPLATE_UNMODELLED
#define GA_RO GA_TEMPLATE_READ_ONLY
#define GA_EXTRA GA_TEMPLATE_NOT_IN_OBJECT_MODEL
/* An animatable property with a constant default. */
#define GA_PROP(pointer, object, type, flags, parent, source, ...)                                                     \
    { pointer, GA_TARGET_OBJECT_##object, GA_VALUE_TYPE_##type, GA_PATH_POINTER, flags, parent, GA_DEFAULT_CONSTANT,   \
      { __VA_ARGS__ }, source }
/* An animatable property without a default: valid only when the JSON defines it. */
#define GA_REQUIRED(pointer, object, type, flags, parent, source)                                                      \
    { pointer, GA_TARGET_OBJECT_##object, GA_VALUE_TYPE_##type, GA_PATH_POINTER, flags, parent, GA_DEFAULT_NONE,       \
      { 0 }, source }
/* A read-only runtime property. */
#define GA_READ_ONLY(pointer, object, type, flags, parent, source)                                                     \
    { pointer, GA_TARGET_OBJECT_##object, GA_VALUE_TYPE_##type, GA_PATH_POINTER, (flags) | GA_RO, parent,              \
      GA_DEFAULT_RUNTIME, { 0 }, source }
/* KHR_texture_transform on the textureInfo `info`: offset, rotation, scale (the Object Model's
 * rows) and texCoord (a property of the extension that the Object Model does not list; int, so
 * STEP only). */
#define GA_TEXTURE_TRANSFORM(info, source)                                                                             \
    GA_PROP(info "/extensions/KHR_texture_transform/offset", MATERIAL, FLOAT2, GA_U,                                   \
            info "/extensions/KHR_texture_transform", source, 0.0f, 0.0f),                                             \
        GA_PROP(info "/extensions/KHR_texture_transform/rotation", MATERIAL, FLOAT, GA_U,                              \
                info "/extensions/KHR_texture_transform", source, 0.0f),                                               \
        GA_PROP(info "/extensions/KHR_texture_transform/scale", MATERIAL, FLOAT2, GA_U,                                \
                info "/extensions/KHR_texture_transform", source, 1.0f, 1.0f),                                         \
    { info "/extensions/KHR_texture_transform/texCoord", GA_TARGET_OBJECT_MATERIAL, GA_VALUE_TYPE_INT,                 \
      GA_PATH_POINTER, GA_U | GA_EXTRA, info "/extensions/KHR_texture_transform", GA_DEFAULT_TEXCOORD, { 0 },          \
      "KHR_texture_transform" }

#define GA_MAT "/materials/{}"
#define GA_PBR GA_MAT "/pbrMetallicRoughness"
#define GA_MEXT(name) GA_MAT "/extensions/" name
#define GA_LIGHT "/extensions/KHR_lights_punctual/lights/{}"
#define GA_IBL "/extensions/EXT_lights_image_based/lights/{}"
#define GA_PI_4 0.785398163397448309616f

/* Rows of one object kind are matched in order; an array row precedes its element row. */
static const ga_target_template ga__templates[] = {
    /* core: nodes (modelled) */
    { "/nodes/{}/translation", GA_TARGET_OBJECT_NODE, GA_VALUE_TYPE_FLOAT3, GA_PATH_TRANSLATION, 0, "/nodes/{}",
      GA_DEFAULT_CONSTANT, { 0.0f, 0.0f, 0.0f }, "core" },
    { "/nodes/{}/rotation", GA_TARGET_OBJECT_NODE, GA_VALUE_TYPE_QUATERNION, GA_PATH_ROTATION, 0, "/nodes/{}",
      GA_DEFAULT_CONSTANT, { 0.0f, 0.0f, 0.0f, 1.0f }, "core" },
    { "/nodes/{}/scale", GA_TARGET_OBJECT_NODE, GA_VALUE_TYPE_FLOAT3, GA_PATH_SCALE, 0, "/nodes/{}",
      GA_DEFAULT_CONSTANT, { 1.0f, 1.0f, 1.0f }, "core" },
    { "/nodes/{}/weights", GA_TARGET_OBJECT_NODE, GA_VALUE_TYPE_FLOAT_ARRAY, GA_PATH_WEIGHTS, 0, "/nodes/{}",
      GA_DEFAULT_MESH_WEIGHTS, { 0 }, "core" },
    { "/nodes/{}/weights/{}", GA_TARGET_OBJECT_NODE, GA_VALUE_TYPE_FLOAT, GA_PATH_WEIGHTS, GA_TEMPLATE_ARRAY_ELEMENT,
      "/nodes/{}", GA_DEFAULT_MESH_WEIGHTS, { 0 }, "core" },
    GA_READ_ONLY("/nodes/{}/matrix", NODE, FLOAT4X4, 0, "/nodes/{}", "core"),
    GA_READ_ONLY("/nodes/{}/globalMatrix", NODE, FLOAT4X4, 0, "/nodes/{}", "core"),
    GA_READ_ONLY("/nodes/{}/camera", NODE, INT, 0, "/nodes/{}", "core"),
    GA_READ_ONLY("/nodes/{}/children.length", NODE, INT, 0, "/nodes/{}", "core"),
    GA_READ_ONLY("/nodes/{}/children/{}", NODE, INT, 0, "/nodes/{}", "core"),
    GA_READ_ONLY("/nodes/{}/mesh", NODE, INT, 0, "/nodes/{}", "core"),
    GA_READ_ONLY("/nodes/{}/parent", NODE, INT, 0, "/nodes/{}", "core"),
    GA_READ_ONLY("/nodes/{}/skin", NODE, INT, 0, "/nodes/{}", "core"),
    GA_READ_ONLY("/nodes/{}/weights.length", NODE, INT, 0, "/nodes/{}", "core"),
    /* node extensions (not modelled yet) */
    GA_PROP("/nodes/{}/extensions/KHR_node_visibility/visible", NODE, BOOL, GA_U,
            "/nodes/{}/extensions/KHR_node_visibility", "KHR_node_visibility", 1.0f),
    GA_READ_ONLY("/nodes/{}/extensions/KHR_lights_punctual/light", NODE, INT, GA_U,
                 "/nodes/{}/extensions/KHR_lights_punctual", "KHR_lights_punctual"),
    GA_PROP("/nodes/{}/extensions/EXT_lights_ies/multiplier", NODE, FLOAT, GA_U, "/nodes/{}/extensions/EXT_lights_ies",
            "EXT_lights_ies", 1.0f),
    GA_PROP("/nodes/{}/extensions/EXT_lights_ies/color", NODE, FLOAT3, GA_U, "/nodes/{}/extensions/EXT_lights_ies",
            "EXT_lights_ies", 1.0f, 1.0f, 1.0f),

    /* meshes (modelled). Mesh weights are not in the Object Model's tables; glTF-Validator and
       UnityGLTF's assets animate them like node weights. */
    { "/meshes/{}/weights", GA_TARGET_OBJECT_MESH, GA_VALUE_TYPE_FLOAT_ARRAY, GA_PATH_WEIGHTS, GA_EXTRA, "/meshes/{}",
      GA_DEFAULT_MESH_WEIGHTS, { 0 }, "glTF-Validator" },
    { "/meshes/{}/weights/{}", GA_TARGET_OBJECT_MESH, GA_VALUE_TYPE_FLOAT, GA_PATH_WEIGHTS,
      GA_EXTRA | GA_TEMPLATE_ARRAY_ELEMENT, "/meshes/{}", GA_DEFAULT_MESH_WEIGHTS, { 0 }, "glTF-Validator" },
    GA_READ_ONLY("/meshes/{}/primitives.length", MESH, INT, 0, "/meshes/{}", "core"),
    GA_READ_ONLY("/meshes/{}/primitives/{}/material", MESH, INT, 0, "/meshes/{}/primitives/{}", "core"),

    /* cameras: yfov, znear (perspective) and all orthographic values are required by the schema,
       zfar and aspectRatio are optional without a default */
    GA_REQUIRED("/cameras/{}/orthographic/xmag", CAMERA, FLOAT, GA_U, "/cameras/{}/orthographic", "core"),
    GA_REQUIRED("/cameras/{}/orthographic/ymag", CAMERA, FLOAT, GA_U, "/cameras/{}/orthographic", "core"),
    GA_REQUIRED("/cameras/{}/orthographic/zfar", CAMERA, FLOAT, GA_U, "/cameras/{}/orthographic", "core"),
    GA_REQUIRED("/cameras/{}/orthographic/znear", CAMERA, FLOAT, GA_U, "/cameras/{}/orthographic", "core"),
    GA_REQUIRED("/cameras/{}/perspective/aspectRatio", CAMERA, FLOAT, GA_U, "/cameras/{}/perspective", "core"),
    GA_REQUIRED("/cameras/{}/perspective/yfov", CAMERA, FLOAT, GA_U, "/cameras/{}/perspective", "core"),
    GA_REQUIRED("/cameras/{}/perspective/zfar", CAMERA, FLOAT, GA_U, "/cameras/{}/perspective", "core"),
    GA_REQUIRED("/cameras/{}/perspective/znear", CAMERA, FLOAT, GA_U, "/cameras/{}/perspective", "core"),

    /* core materials */
    GA_PROP(GA_MAT "/alphaCutoff", MATERIAL, FLOAT, GA_U, GA_MAT, "core", 0.5f),
    GA_PROP(GA_MAT "/emissiveFactor", MATERIAL, FLOAT3, GA_U, GA_MAT, "core", 0.0f, 0.0f, 0.0f),
    GA_PROP(GA_MAT "/normalTexture/scale", MATERIAL, FLOAT, GA_U, GA_MAT "/normalTexture", "core", 1.0f),
    GA_PROP(GA_MAT "/occlusionTexture/strength", MATERIAL, FLOAT, GA_U, GA_MAT "/occlusionTexture", "core", 1.0f),
    GA_PROP(GA_PBR "/baseColorFactor", MATERIAL, FLOAT4, GA_U, GA_PBR, "core", 1.0f, 1.0f, 1.0f, 1.0f),
    GA_PROP(GA_PBR "/metallicFactor", MATERIAL, FLOAT, GA_U, GA_PBR, "core", 1.0f),
    GA_PROP(GA_PBR "/roughnessFactor", MATERIAL, FLOAT, GA_U, GA_PBR, "core", 1.0f),
    GA_READ_ONLY(GA_MAT "/doubleSided", MATERIAL, BOOL, GA_U, GA_MAT, "core"),
    GA_TEXTURE_TRANSFORM(GA_MAT "/normalTexture", "KHR_texture_transform"),
    GA_TEXTURE_TRANSFORM(GA_MAT "/occlusionTexture", "KHR_texture_transform"),
    GA_TEXTURE_TRANSFORM(GA_MAT "/emissiveTexture", "KHR_texture_transform"),
    GA_TEXTURE_TRANSFORM(GA_PBR "/baseColorTexture", "KHR_texture_transform"),
    GA_TEXTURE_TRANSFORM(GA_PBR "/metallicRoughnessTexture", "KHR_texture_transform"),

    /* KHR_materials_* (defaults from the extensions' schemas) */
    GA_PROP(GA_MEXT("KHR_materials_anisotropy") "/anisotropyStrength", MATERIAL, FLOAT, GA_U,
            GA_MEXT("KHR_materials_anisotropy"), "KHR_materials_anisotropy", 0.0f),
    GA_PROP(GA_MEXT("KHR_materials_anisotropy") "/anisotropyRotation", MATERIAL, FLOAT, GA_U,
            GA_MEXT("KHR_materials_anisotropy"), "KHR_materials_anisotropy", 0.0f),
    GA_TEXTURE_TRANSFORM(GA_MEXT("KHR_materials_anisotropy") "/anisotropyTexture", "KHR_materials_anisotropy"),
    GA_PROP(GA_MEXT("KHR_materials_clearcoat") "/clearcoatFactor", MATERIAL, FLOAT, GA_U,
            GA_MEXT("KHR_materials_clearcoat"), "KHR_materials_clearcoat", 0.0f),
    GA_PROP(GA_MEXT("KHR_materials_clearcoat") "/clearcoatRoughnessFactor", MATERIAL, FLOAT, GA_U,
            GA_MEXT("KHR_materials_clearcoat"), "KHR_materials_clearcoat", 0.0f),
    GA_PROP(GA_MEXT("KHR_materials_clearcoat") "/clearcoatNormalTexture/scale", MATERIAL, FLOAT, GA_U,
            GA_MEXT("KHR_materials_clearcoat") "/clearcoatNormalTexture", "KHR_materials_clearcoat", 1.0f),
    GA_TEXTURE_TRANSFORM(GA_MEXT("KHR_materials_clearcoat") "/clearcoatTexture", "KHR_materials_clearcoat"),
    GA_TEXTURE_TRANSFORM(GA_MEXT("KHR_materials_clearcoat") "/clearcoatRoughnessTexture", "KHR_materials_clearcoat"),
    GA_TEXTURE_TRANSFORM(GA_MEXT("KHR_materials_clearcoat") "/clearcoatNormalTexture", "KHR_materials_clearcoat"),
    GA_PROP(GA_MEXT("KHR_materials_dispersion") "/dispersion", MATERIAL, FLOAT, GA_U,
            GA_MEXT("KHR_materials_dispersion"), "KHR_materials_dispersion", 0.0f),
    GA_PROP(GA_MEXT("KHR_materials_emissive_strength") "/emissiveStrength", MATERIAL, FLOAT, GA_U,
            GA_MEXT("KHR_materials_emissive_strength"), "KHR_materials_emissive_strength", 1.0f),
    GA_PROP(GA_MEXT("KHR_materials_ior") "/ior", MATERIAL, FLOAT, GA_U, GA_MEXT("KHR_materials_ior"),
            "KHR_materials_ior", 1.5f),
    GA_PROP(GA_MEXT("KHR_materials_iridescence") "/iridescenceFactor", MATERIAL, FLOAT, GA_U,
            GA_MEXT("KHR_materials_iridescence"), "KHR_materials_iridescence", 0.0f),
    GA_PROP(GA_MEXT("KHR_materials_iridescence") "/iridescenceIor", MATERIAL, FLOAT, GA_U,
            GA_MEXT("KHR_materials_iridescence"), "KHR_materials_iridescence", 1.3f),
    GA_PROP(GA_MEXT("KHR_materials_iridescence") "/iridescenceThicknessMinimum", MATERIAL, FLOAT, GA_U,
            GA_MEXT("KHR_materials_iridescence"), "KHR_materials_iridescence", 100.0f),
    GA_PROP(GA_MEXT("KHR_materials_iridescence") "/iridescenceThicknessMaximum", MATERIAL, FLOAT, GA_U,
            GA_MEXT("KHR_materials_iridescence"), "KHR_materials_iridescence", 400.0f),
    GA_TEXTURE_TRANSFORM(GA_MEXT("KHR_materials_iridescence") "/iridescenceTexture", "KHR_materials_iridescence"),
    GA_TEXTURE_TRANSFORM(GA_MEXT("KHR_materials_iridescence") "/iridescenceThicknessTexture",
                         "KHR_materials_iridescence"),
    GA_PROP(GA_MEXT("KHR_materials_sheen") "/sheenColorFactor", MATERIAL, FLOAT3, GA_U, GA_MEXT("KHR_materials_sheen"),
            "KHR_materials_sheen", 0.0f, 0.0f, 0.0f),
    GA_PROP(GA_MEXT("KHR_materials_sheen") "/sheenRoughnessFactor", MATERIAL, FLOAT, GA_U,
            GA_MEXT("KHR_materials_sheen"), "KHR_materials_sheen", 0.0f),
    GA_TEXTURE_TRANSFORM(GA_MEXT("KHR_materials_sheen") "/sheenColorTexture", "KHR_materials_sheen"),
    GA_TEXTURE_TRANSFORM(GA_MEXT("KHR_materials_sheen") "/sheenRoughnessTexture", "KHR_materials_sheen"),
    GA_PROP(GA_MEXT("KHR_materials_specular") "/specularFactor", MATERIAL, FLOAT, GA_U,
            GA_MEXT("KHR_materials_specular"), "KHR_materials_specular", 1.0f),
    GA_PROP(GA_MEXT("KHR_materials_specular") "/specularColorFactor", MATERIAL, FLOAT3, GA_U,
            GA_MEXT("KHR_materials_specular"), "KHR_materials_specular", 1.0f, 1.0f, 1.0f),
    GA_TEXTURE_TRANSFORM(GA_MEXT("KHR_materials_specular") "/specularTexture", "KHR_materials_specular"),
    GA_TEXTURE_TRANSFORM(GA_MEXT("KHR_materials_specular") "/specularColorTexture", "KHR_materials_specular"),
    GA_PROP(GA_MEXT("KHR_materials_transmission") "/transmissionFactor", MATERIAL, FLOAT, GA_U,
            GA_MEXT("KHR_materials_transmission"), "KHR_materials_transmission", 0.0f),
    GA_TEXTURE_TRANSFORM(GA_MEXT("KHR_materials_transmission") "/transmissionTexture", "KHR_materials_transmission"),
    GA_PROP(GA_MEXT("KHR_materials_volume") "/thicknessFactor", MATERIAL, FLOAT, GA_U, GA_MEXT("KHR_materials_volume"),
            "KHR_materials_volume", 0.0f),
    /* +Infinity: no attenuation */
    GA_PROP(GA_MEXT("KHR_materials_volume") "/attenuationDistance", MATERIAL, FLOAT, GA_U,
            GA_MEXT("KHR_materials_volume"), "KHR_materials_volume", INFINITY),
    GA_PROP(GA_MEXT("KHR_materials_volume") "/attenuationColor", MATERIAL, FLOAT3, GA_U,
            GA_MEXT("KHR_materials_volume"), "KHR_materials_volume", 1.0f, 1.0f, 1.0f),
    GA_TEXTURE_TRANSFORM(GA_MEXT("KHR_materials_volume") "/thicknessTexture", "KHR_materials_volume"),
    GA_PROP(GA_MEXT("ADOBE_materials_clearcoat_specular") "/clearcoatIor", MATERIAL, FLOAT, GA_U,
            GA_MEXT("ADOBE_materials_clearcoat_specular"), "ADOBE_materials_clearcoat_specular", 1.5f),
    GA_PROP(GA_MEXT("ADOBE_materials_clearcoat_specular") "/clearcoatSpecularFactor", MATERIAL, FLOAT, GA_U,
            GA_MEXT("ADOBE_materials_clearcoat_specular"), "ADOBE_materials_clearcoat_specular", 1.0f),
    GA_TEXTURE_TRANSFORM(GA_MEXT("ADOBE_materials_clearcoat_specular") "/clearcoatSpecularTexture",
                         "ADOBE_materials_clearcoat_specular"),
    GA_PROP(GA_MEXT("ADOBE_materials_clearcoat_tint") "/clearcoatTintFactor", MATERIAL, FLOAT3, GA_U,
            GA_MEXT("ADOBE_materials_clearcoat_tint"), "ADOBE_materials_clearcoat_tint", 1.0f, 1.0f, 1.0f),
    GA_TEXTURE_TRANSFORM(GA_MEXT("ADOBE_materials_clearcoat_tint") "/clearcoatTintTexture",
                         "ADOBE_materials_clearcoat_tint"),

    /* KHR_lights_punctual: range has no default (undefined means infinite) */
    GA_PROP(GA_LIGHT "/color", LIGHT, FLOAT3, GA_U, GA_LIGHT, "KHR_lights_punctual", 1.0f, 1.0f, 1.0f),
    GA_PROP(GA_LIGHT "/intensity", LIGHT, FLOAT, GA_U, GA_LIGHT, "KHR_lights_punctual", 1.0f),
    GA_REQUIRED(GA_LIGHT "/range", LIGHT, FLOAT, GA_U, GA_LIGHT, "KHR_lights_punctual"),
    GA_PROP(GA_LIGHT "/spot/innerConeAngle", LIGHT, FLOAT, GA_U, GA_LIGHT "/spot", "KHR_lights_punctual", 0.0f),
    GA_PROP(GA_LIGHT "/spot/outerConeAngle", LIGHT, FLOAT, GA_U, GA_LIGHT "/spot", "KHR_lights_punctual", GA_PI_4),

    /* EXT_lights_image_based: rotation is a quaternion but the Object Model types it float4 (per
       component, no slerp) */
    GA_PROP(GA_IBL "/rotation", IMAGE_BASED_LIGHT, FLOAT4, GA_U, GA_IBL, "EXT_lights_image_based", 0.0f, 0.0f, 0.0f,
            1.0f),
    GA_PROP(GA_IBL "/intensity", IMAGE_BASED_LIGHT, FLOAT, GA_U, GA_IBL, "EXT_lights_image_based", 1.0f),

    /* scenes and skins: read-only */
    GA_READ_ONLY("/scenes/{}/nodes.length", SCENE, INT, GA_U, "/scenes/{}", "core"),
    GA_READ_ONLY("/scenes/{}/nodes/{}", SCENE, INT, GA_U, "/scenes/{}", "core"),
    GA_READ_ONLY("/skins/{}/joints.length", SKIN, INT, GA_U, "/skins/{}", "core"),
    GA_READ_ONLY("/skins/{}/joints/{}", SKIN, INT, GA_U, "/skins/{}", "core"),
    GA_READ_ONLY("/skins/{}/skeleton", SKIN, INT, GA_U, "/skins/{}", "core"),

    /* the document root: read-only */
    GA_READ_ONLY("/animations.length", ROOT, INT, GA_U, "", "core"),
    GA_READ_ONLY("/cameras.length", ROOT, INT, GA_U, "", "core"),
    GA_READ_ONLY("/materials.length", ROOT, INT, GA_U, "", "core"),
    GA_READ_ONLY("/meshes.length", ROOT, INT, GA_U, "", "core"),
    GA_READ_ONLY("/nodes.length", ROOT, INT, GA_U, "", "core"),
    GA_READ_ONLY("/scene", ROOT, INT, GA_U, "", "core"),
    GA_READ_ONLY("/scenes.length", ROOT, INT, GA_U, "", "core"),
    GA_READ_ONLY("/skins.length", ROOT, INT, GA_U, "", "core"),
    GA_READ_ONLY("/extensions/KHR_lights_punctual/lights.length", ROOT, INT, GA_U, "", "KHR_lights_punctual"),
    GA_READ_ONLY("/extensions/EXT_lights_ies/lights.length", ROOT, INT, GA_U, "", "EXT_lights_ies"),
    GA_READ_ONLY("/extensions/EXT_lights_image_based/lights.length", ROOT, INT, GA_U, "", "EXT_lights_image_based"),
};
/* clang-format on */

/* How each kind of object is found and how failures are worded (the reasons of
 * KHR_ANIMATION_POINTER_UNRESOLVED_TARGET). Objects that are not `modelled` are never checked:
 * their pointers resolve to GA_TARGET_UNMODELLED (with the row when one matches). */
typedef struct ga_target_object_info {
    ga_target_object object;
    const char* collection;        /* "/nodes": the tokens before the object index */
    bool modelled;                 /* the document has these objects (count, properties) */
    const char* out_of_range;      /* the index names no object */
    const char* not_property;      /* a property path of the wrong length */
    const char* not_animatable;    /* an unknown single-token property */
    const char* read_only;         /* a GA_TEMPLATE_READ_ONLY row */
    const char* empty_array;       /* a FLOAT_ARRAY row of an object without elements */
    ga_target_status empty_status; /* UNRESOLVED (with empty_array) or NO_MORPHS */
} ga_target_object_info;

static const ga_target_object_info ga__objects[] = {
    { GA_TARGET_OBJECT_NODE, "/nodes", true, "node index out of range", "not a node property",
      "not an animatable node property", "read-only node property", NULL, GA_TARGET_NO_MORPHS },
    { GA_TARGET_OBJECT_MESH, "/meshes", true, "mesh index out of range", "not an animatable mesh property",
      "not an animatable mesh property", "not an animatable mesh property", "the mesh has no morph targets",
      GA_TARGET_UNRESOLVED },
    { GA_TARGET_OBJECT_MATERIAL, "/materials", false, NULL, NULL, NULL, NULL, NULL, GA_TARGET_UNMODELLED },
    { GA_TARGET_OBJECT_CAMERA, "/cameras", false, NULL, NULL, NULL, NULL, NULL, GA_TARGET_UNMODELLED },
    { GA_TARGET_OBJECT_LIGHT, "/extensions/KHR_lights_punctual/lights", false, NULL, NULL, NULL, NULL, NULL,
      GA_TARGET_UNMODELLED },
    { GA_TARGET_OBJECT_SCENE, "/scenes", false, NULL, NULL, NULL, NULL, NULL, GA_TARGET_UNMODELLED },
    { GA_TARGET_OBJECT_SKIN, "/skins", false, NULL, NULL, NULL, NULL, NULL, GA_TARGET_UNMODELLED },
    { GA_TARGET_OBJECT_IMAGE_BASED_LIGHT, "/extensions/EXT_lights_image_based/lights", false, NULL, NULL, NULL, NULL,
      NULL, GA_TARGET_UNMODELLED },
};

#define GA_COUNT_OF(array) ((uint32_t)(sizeof(array) / sizeof((array)[0])))

const ga_target_template* ga__target_templates(uint32_t* count) {
    if (count) *count = GA_COUNT_OF(ga__templates);
    return ga__templates;
}

/* Objects of a kind that exist in the document. */
static uint32_t ga__t_object_count(const ga_document* d, ga_target_object object) {
    switch (object) {
    case GA_TARGET_OBJECT_NODE: return d->nodes ? d->node_count : 0;
    case GA_TARGET_OBJECT_MESH: return d->meshes ? d->mesh_count : 0;
    default: return 0;
    }
}

/* Elements of a FLOAT_ARRAY property of object `index`: the morph target count. */
static uint32_t ga__t_array_length(const ga_document* d, ga_target_object object, uint32_t index) {
    if (object == GA_TARGET_OBJECT_NODE) {
        int32_t mesh = d->nodes[index].mesh;
        if (mesh < 0 || !d->meshes || (uint32_t)mesh >= d->mesh_count) return 0;
        return d->meshes[mesh].target_count;
    }
    if (object == GA_TARGET_OBJECT_MESH) return d->meshes[index].target_count;
    return 0;
}

/* ---- tokens --------------------------------------------------------------------------------- */

enum { GA_TARGET_MAX_TOKENS = 8, GA_TARGET_TOKEN_CAPACITY = 64 };

typedef struct ga_tokens {
    char items[GA_TARGET_MAX_TOKENS][GA_TARGET_TOKEN_CAPACITY];
    uint32_t count; /* all tokens; only the first GA_TARGET_MAX_TOKENS are kept */
    bool bad;       /* not a JSON pointer */
} ga_tokens;

/* Next reference token of [*cursor, end), unescaped into `out` (truncated past its capacity: a
 * truncated token matches no template). False at the end or on a bad escape (*bad set). */
static bool ga__t_next_token(const char** cursor, const char* end, char* out, size_t capacity, bool* bad) {
    const char* p = *cursor;
    if (p >= end || *p != '/') return false;
    p++;
    size_t n = 0;
    while (p < end && *p != '/') {
        char ch = *p++;
        if (ch == '~') {
            if (p >= end || (*p != '0' && *p != '1')) {
                *bad = true;
                return false;
            }
            ch = *p++ == '0' ? '~' : '/';
        }
        if (n + 1 < capacity) out[n++] = ch;
    }
    out[n] = 0;
    *cursor = p;
    return true;
}

static void ga__t_tokenize(const char* pointer, size_t length, ga_tokens* t) {
    memset(t, 0, sizeof *t);
    const char* p = pointer;
    const char* end = pointer + length;
    while (p < end) {
        char scratch[GA_TARGET_TOKEN_CAPACITY];
        char* out = t->count < GA_TARGET_MAX_TOKENS ? t->items[t->count] : scratch;
        if (!ga__t_next_token(&p, end, out, sizeof scratch, &t->bad)) {
            t->bad = true;
            return;
        }
        t->count++;
    }
}

/* An array index token: "0" or [1-9][0-9]* within uint32. */
static bool ga__t_parse_index(const char* token, uint32_t* out) {
    if (!token[0] || (token[0] == '0' && token[1])) return false;
    uint64_t value = 0;
    for (const char* p = token; *p; p++) {
        if (*p < '0' || *p > '9') return false;
        value = value * 10u + (uint64_t)(*p - '0');
        if (value > UINT32_MAX) return false;
    }
    *out = (uint32_t)value;
    return true;
}

/* Token k of the pointer, "" past the kept ones (they match nothing but "{}" checks fail too). */
static const char* ga__t_token(const ga_tokens* t, uint32_t k) {
    return k < GA_TARGET_MAX_TOKENS && k < t->count ? t->items[k] : "";
}

/* Compares template text `path` (unescaped literal tokens and "{}") with pointer tokens from
 * `first`. Returns the number of template tokens when all of them match (the pointer may be
 * longer), else 0. Template tokens never contain '~'. */
static uint32_t ga__t_match_prefix(const char* path, const ga_tokens* t, uint32_t first) {
    uint32_t k = first;
    const char* p = path;
    while (*p == '/') {
        const char* start = ++p;
        while (*p && *p != '/') p++;
        size_t n = (size_t)(p - start);
        if (k >= t->count) return 0;
        const char* token = ga__t_token(t, k);
        uint32_t ignored;
        if (n == 2 && start[0] == '{' && start[1] == '}') {
            if (!ga__t_parse_index(token, &ignored)) return 0;
        } else if (strlen(token) != n || memcmp(token, start, n) != 0) {
            return 0;
        }
        k++;
    }
    return k - first;
}

/* The template text after "/collection/{}": the property part ("/translation"). */
static const char* ga__t_property_part(const ga_target_template* row, const ga_target_object_info* info) {
    return row->pointer + strlen(info->collection) + 3;
}

/* ---- resolution ----------------------------------------------------------------------------- */

static void ga__t_clear(ga_resolved_target* out, ga_target_status status) {
    memset(out, 0, sizeof *out);
    out->status = status;
    out->element = -1;
    out->path = GA_PATH_POINTER;
}

static void ga__t_unresolved(ga_resolved_target* out, const char* reason) {
    ga__t_clear(out, GA_TARGET_UNRESOLVED);
    out->reason = reason;
}

static uint32_t ga__t_value_components(ga_value_type type) {
    switch (type) {
    case GA_VALUE_TYPE_FLOAT2: return 2;
    case GA_VALUE_TYPE_FLOAT3: return 3;
    case GA_VALUE_TYPE_FLOAT4:
    case GA_VALUE_TYPE_QUATERNION: return 4;
    case GA_VALUE_TYPE_FLOAT4X4: return 16;
    case GA_VALUE_TYPE_NONE: return 0;
    default: return 1;
    }
}

static void ga__t_fill(ga_resolved_target* out, const ga_target_template* row, uint32_t index, int32_t element,
                       uint32_t array_length) {
    ga__t_clear(out, GA_TARGET_RESOLVED);
    out->object = row->object;
    out->index = index;
    out->element = element;
    out->row = row;
    out->path = row->path;
    out->value_type = row->value_type;
    out->components = ga__t_value_components(row->value_type);
    if (row->value_type == GA_VALUE_TYPE_FLOAT_ARRAY) {
        if (element >= 0)
            out->value_type = GA_VALUE_TYPE_FLOAT;
        else
            out->components = array_length;
    }
    bool discrete = row->value_type == GA_VALUE_TYPE_INT || row->value_type == GA_VALUE_TYPE_BOOL;
    out->interpolations = discrete ? 1u << GA_INTERPOLATION_STEP
                                   : (1u << GA_INTERPOLATION_LINEAR) | (1u << GA_INTERPOLATION_STEP) |
                                         (1u << GA_INTERPOLATION_CUBICSPLINE);
    out->slerp = row->value_type == GA_VALUE_TYPE_QUATERNION;
}

/* A pointer the document cannot check yet; `row` (may be NULL) is the template it matches, so the
 * caller still learns the type. The object stays NONE (nothing was checked). */
static void ga__t_unmodelled(ga_resolved_target* out, const ga_target_template* row) {
    if (!row) {
        ga__t_clear(out, GA_TARGET_UNMODELLED);
        return;
    }
    ga__t_fill(out, row, 0, -1, 0);
    out->status = GA_TARGET_UNMODELLED;
    out->object = GA_TARGET_OBJECT_NONE;
}

/* The row of `object`'s kind whose property part (from token `property`) matches the whole rest of
 * the pointer; a FLOAT_ARRAY row also matches one more index token. NULL when none does. */
static const ga_target_template* ga__t_find_row(const ga_target_object_info* info, const ga_tokens* t,
                                                uint32_t property) {
    for (uint32_t i = 0; i < GA_COUNT_OF(ga__templates); i++) {
        const ga_target_template* row = &ga__templates[i];
        if (row->object != info->object || (row->flags & GA_TEMPLATE_ARRAY_ELEMENT)) continue;
        uint32_t matched = ga__t_match_prefix(ga__t_property_part(row, info), t, property);
        if (matched == 0) continue;
        uint32_t ignored;
        if (property + matched == t->count) return row;
        if (row->value_type == GA_VALUE_TYPE_FLOAT_ARRAY && property + matched + 1 == t->count &&
            ga__t_parse_index(ga__t_token(t, property + matched), &ignored))
            return row;
    }
    return NULL;
}

/* A pointer into an object kind the document does not model: never checked, typed when a row
 * matches (the index must be an index token for that). */
static void ga__t_resolve_unmodelled(const ga_target_object_info* info, const ga_tokens* t, uint32_t collection,
                                     ga_resolved_target* out) {
    uint32_t index = 0;
    if (t->count < collection + 2 || !ga__t_parse_index(ga__t_token(t, collection), &index)) {
        ga__t_unmodelled(out, NULL);
        return;
    }
    ga__t_unmodelled(out, ga__t_find_row(info, t, collection + 1));
}

/* Rows without an object index (GA_TARGET_OBJECT_ROOT) matching the whole pointer. */
static const ga_target_template* ga__t_find_root_row(const ga_tokens* t) {
    for (uint32_t i = 0; i < GA_COUNT_OF(ga__templates); i++) {
        const ga_target_template* row = &ga__templates[i];
        if (row->object == GA_TARGET_OBJECT_ROOT && ga__t_match_prefix(row->pointer, t, 0) == t->count) return row;
    }
    return NULL;
}

/* A FLOAT_ARRAY row whose first property token matched: the whole array or one element. */
static void ga__t_resolve_array(const ga_document* d, const ga_target_object_info* info, const ga_target_template* row,
                                const ga_tokens* t, uint32_t property, uint32_t index, ga_resolved_target* out) {
    uint32_t length = ga__t_array_length(d, info->object, index);
    if (length == 0) {
        ga__t_unresolved(out, info->empty_array);
        out->status = info->empty_status;
        return;
    }
    uint32_t element = 0;
    if (t->count == property + 1) {
        ga__t_fill(out, row, index, -1, length);
    } else if (t->count != property + 2 || !ga__t_parse_index(ga__t_token(t, property + 1), &element)) {
        ga__t_unresolved(out, "invalid weights element");
    } else if (element >= length) {
        ga__t_unresolved(out, "weight index out of range");
    } else {
        ga__t_fill(out, row, index, (int32_t)element, length);
    }
}

/* The property tokens (from `property`) of object `index` of `info`'s kind. */
static void ga__t_resolve_property(const ga_document* d, const ga_target_object_info* info, const ga_tokens* t,
                                   uint32_t property, uint32_t index, ga_resolved_target* out) {
    const ga_target_template* family = NULL; /* a row sharing the first property token */
    for (uint32_t i = 0; i < GA_COUNT_OF(ga__templates); i++) {
        const ga_target_template* row = &ga__templates[i];
        if (row->object != info->object || (row->flags & GA_TEMPLATE_ARRAY_ELEMENT)) continue;
        const char* part = ga__t_property_part(row, info);
        uint32_t matched = ga__t_match_prefix(part, t, property);
        if (matched == 0) continue;
        if (row->value_type == GA_VALUE_TYPE_FLOAT_ARRAY) {
            ga__t_resolve_array(d, info, row, t, property, index, out);
            return;
        }
        if (property + matched == t->count) {
            if (row->flags & GA_TEMPLATE_UNMODELLED) /* e.g. node extensions: not checked yet */
                ga__t_unmodelled(out, row);
            else if (row->flags & GA_TEMPLATE_READ_ONLY)
                ga__t_unresolved(out, info->read_only);
            else
                ga__t_fill(out, row, index, -1, 0);
            return;
        }
        if (matched >= 1) family = row;
    }
    const char* first = ga__t_token(t, property);
    if (strcmp(first, "extensions") == 0 || strcmp(first, "extras") == 0) {
        ga__t_clear(out, GA_TARGET_UNMODELLED);
        return;
    }
    ga__t_unresolved(out, family || t->count != property + 1 ? info->not_property : info->not_animatable);
}

void ga__target_resolve_pointer(const ga_document* d, const char* pointer, size_t length, ga_resolved_target* out) {
    ga__t_clear(out, GA_TARGET_ABSENT);
    if (!pointer || length == 0) return;
    ga_tokens t;
    ga__t_tokenize(pointer, length, &t);
    if (t.bad || t.count == 0) {
        ga__t_clear(out, GA_TARGET_INVALID_SYNTAX);
        return;
    }
    for (uint32_t i = 0; i < GA_COUNT_OF(ga__objects); i++) {
        const ga_target_object_info* info = &ga__objects[i];
        uint32_t collection = ga__t_match_prefix(info->collection, &t, 0);
        if (collection == 0) continue;
        if (!info->modelled) {
            ga__t_resolve_unmodelled(info, &t, collection, out);
            return;
        }
        uint32_t index = 0;
        if (t.count < collection + 2 || !ga__t_parse_index(ga__t_token(&t, collection), &index)) {
            ga__t_unresolved(out, "not a property path");
            return;
        }
        if (index >= ga__t_object_count(d, info->object)) {
            ga__t_unresolved(out, info->out_of_range);
            return;
        }
        ga__t_resolve_property(d, info, &t, collection + 1, index, out);
        return;
    }
    ga__t_unmodelled(out, ga__t_find_root_row(&t));
}

void ga__target_resolve_channel(const ga_document* d, const ga_animation_channel* channel, ga_resolved_target* out) {
    if (channel->path == GA_PATH_POINTER) {
        ga__target_resolve_pointer(d, channel->pointer.data, channel->pointer.length, out);
        return;
    }
    ga__t_clear(out, GA_TARGET_ABSENT);
    if (channel->path > GA_PATH_WEIGHTS || channel->node < 0 ||
        (uint32_t)channel->node >= ga__t_object_count(d, GA_TARGET_OBJECT_NODE))
        return;
    for (uint32_t i = 0; i < GA_COUNT_OF(ga__templates); i++) {
        const ga_target_template* row = &ga__templates[i];
        if (row->object != GA_TARGET_OBJECT_NODE || row->path != channel->path ||
            (row->flags & GA_TEMPLATE_ARRAY_ELEMENT))
            continue;
        uint32_t node = (uint32_t)channel->node;
        /* classic weights resolve even without morph targets (0 components): the validator
         * reports that case on the channel itself */
        ga__t_fill(out, row, node, -1, ga__t_array_length(d, GA_TARGET_OBJECT_NODE, node));
        return;
    }
}

/* A target whose type is known: resolved, or unmodelled with a matching row. */
static bool ga__t_typed(const ga_resolved_target* target) {
    return target->status == GA_TARGET_RESOLVED || (target->status == GA_TARGET_UNMODELLED && target->row);
}

ga_accessor_type ga__target_accessor_type(const ga_resolved_target* target) {
    if (!ga__t_typed(target)) return GA_TYPE_NONE;
    switch (target->value_type) {
    case GA_VALUE_TYPE_FLOAT2: return GA_TYPE_VEC2;
    case GA_VALUE_TYPE_FLOAT3: return GA_TYPE_VEC3;
    case GA_VALUE_TYPE_FLOAT4:
    case GA_VALUE_TYPE_QUATERNION: return GA_TYPE_VEC4;
    case GA_VALUE_TYPE_FLOAT4X4: return GA_TYPE_MAT4;
    case GA_VALUE_TYPE_NONE: return GA_TYPE_NONE;
    default: return GA_TYPE_SCALAR; /* float, int, bool, and arrays: one scalar per element */
    }
}

bool ga__target_allows(const ga_resolved_target* target, ga_interpolation interpolation) {
    if (!ga__t_typed(target) || (unsigned)interpolation > GA_INTERPOLATION_CUBICSPLINE) return false;
    return (target->interpolations >> (unsigned)interpolation) & 1u;
}
