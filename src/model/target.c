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
/* An animatable property with a constant default, its value at `loc` (a GA_AT_* location). */
#define GA_PROP(pointer, object, type, flags, parent, source, loc, ...)                                                \
    { pointer, GA_TARGET_OBJECT_##object, GA_VALUE_TYPE_##type, GA_PATH_POINTER, flags, parent, GA_DEFAULT_CONSTANT,   \
      { __VA_ARGS__ }, source, loc }
/* An animatable property without a default: valid only when the JSON defines it. */
#define GA_REQUIRED(pointer, object, type, flags, parent, source, loc)                                                 \
    { pointer, GA_TARGET_OBJECT_##object, GA_VALUE_TYPE_##type, GA_PATH_POINTER, flags, parent, GA_DEFAULT_NONE,       \
      { 0 }, source, loc }
/* A read-only runtime property. */
#define GA_READ_ONLY(pointer, object, type, flags, parent, source)                                                     \
    { pointer, GA_TARGET_OBJECT_##object, GA_VALUE_TYPE_##type, GA_PATH_POINTER, (flags) | GA_RO, parent,              \
      GA_DEFAULT_RUNTIME, { 0 }, source, GA_AT_NONE }

/* Locations (ga_property_location): the holder struct, the textureInfo pointer in it, then the
 * value, its has_ flag and the enclosing object's presence flag (GA_SELF: the holder or textureInfo
 * itself, which exists). */
#define GA_OFF(type, member) ((uint16_t)offsetof(type, member))
#define GA_AT_NONE { GA_HOLDER_NONE, GA_NO_TEXTURE, 0, 0, 0 }
#define GA_AT_M(value, has, parent) { GA_HOLDER_MATERIAL, GA_NO_TEXTURE, GA_OFF(ga_material, value), GA_OFF(ga_material, has), parent }
/* "When undefined, all the default values of pbrMetallicRoughness MUST apply" (material schema): its
 * factors exist without the object. */
#define GA_AT_PBR(value, has) GA_AT_M(value, has, GA_SELF)
#define GA_AT_X(ext, value, has) { GA_HOLDER_MATERIAL_EXTENSIONS, GA_NO_TEXTURE, GA_OFF(ga_material_extensions, ext.value), \
                                   GA_OFF(ga_material_extensions, ext.has), GA_OFF(ga_material_extensions, ext.present) }
#define GA_AT_TEX(holder, type, texture, value, has, parent) { holder, GA_OFF(type, texture), GA_OFF(ga_texture_info, value), \
                                                              GA_OFF(ga_texture_info, has), parent }
#define GA_AT_MTEX(texture, value, has) GA_AT_TEX(GA_HOLDER_MATERIAL, ga_material, texture, value, has, GA_SELF)
#define GA_AT_XTEX(texture, value, has) GA_AT_TEX(GA_HOLDER_MATERIAL_EXTENSIONS, ga_material_extensions, texture, value, has, GA_SELF)
#define GA_AT_CAMERA(part, value) { GA_HOLDER_CAMERA, GA_NO_TEXTURE, GA_OFF(ga_camera, part.value), GA_OFF(ga_camera, part.has_##value), \
                                    GA_OFF(ga_camera, part.present) }
#define GA_AT_VISIBLE { GA_HOLDER_NODE_EXTENSIONS, GA_NO_TEXTURE, GA_OFF(ga_node_extensions, visible), \
                        GA_OFF(ga_node_extensions, has_visible), GA_OFF(ga_node_extensions, has_visibility) }
#define GA_AT_LIGHT(value, parent) { GA_HOLDER_LIGHT, GA_NO_TEXTURE, GA_OFF(ga_light, value), GA_OFF(ga_light, has_##value), parent }

/* KHR_texture_transform on the textureInfo `info` (at `texture` of `holder`): offset, rotation, scale
 * (the Object Model's rows) and texCoord (a property of the extension that the Object Model does not
 * list: not animatable). */
#define GA_TT_AT(holder, type, texture, value) GA_AT_TEX(holder, type, texture, transform.value, transform.has_##value, \
                                                         GA_OFF(ga_texture_info, has_transform))
#define GA_TEXTURE_TRANSFORM(info, source, holder, type, texture)                                                      \
    GA_PROP(info "/extensions/KHR_texture_transform/offset", MATERIAL, FLOAT2, 0,                                      \
            info "/extensions/KHR_texture_transform", source, GA_TT_AT(holder, type, texture, offset), 0.0f, 0.0f),    \
        GA_PROP(info "/extensions/KHR_texture_transform/rotation", MATERIAL, FLOAT, 0,                                 \
                info "/extensions/KHR_texture_transform", source, GA_TT_AT(holder, type, texture, rotation), 0.0f),    \
        GA_PROP(info "/extensions/KHR_texture_transform/scale", MATERIAL, FLOAT2, 0,                                   \
                info "/extensions/KHR_texture_transform", source, GA_TT_AT(holder, type, texture, scale), 1.0f, 1.0f), \
    { info "/extensions/KHR_texture_transform/texCoord", GA_TARGET_OBJECT_MATERIAL, GA_VALUE_TYPE_INT,                 \
      GA_PATH_POINTER, GA_EXTRA, info "/extensions/KHR_texture_transform", GA_DEFAULT_TEXCOORD, { 0 },                 \
      "KHR_texture_transform", GA_TT_AT(holder, type, texture, tex_coord) }
#define GA_MTT(info, source, texture) GA_TEXTURE_TRANSFORM(info, source, GA_HOLDER_MATERIAL, ga_material, texture)
#define GA_XTT(info, source, texture) GA_TEXTURE_TRANSFORM(info, source, GA_HOLDER_MATERIAL_EXTENSIONS, ga_material_extensions, texture)

#define GA_MAT "/materials/{}"
#define GA_PBR GA_MAT "/pbrMetallicRoughness"
#define GA_MEXT(name) GA_MAT "/extensions/" name
#define GA_LIGHT "/extensions/KHR_lights_punctual/lights/{}"
#define GA_IBL "/extensions/EXT_lights_image_based/lights/{}"
#define GA_PI_4 0.785398163397448309616f
#define GA_SPOT GA_OFF(ga_light, has_spot)
#define GA_AC(name) GA_MEXT("KHR_materials_" #name)

/* Rows of one object kind are matched in order; an array row precedes its element row. */
static const ga_target_template ga__templates[] = {
    /* core: nodes */
    { "/nodes/{}/translation", GA_TARGET_OBJECT_NODE, GA_VALUE_TYPE_FLOAT3, GA_PATH_TRANSLATION, 0, "/nodes/{}",
      GA_DEFAULT_CONSTANT, { 0.0f, 0.0f, 0.0f }, "core", GA_AT_NONE },
    { "/nodes/{}/rotation", GA_TARGET_OBJECT_NODE, GA_VALUE_TYPE_QUATERNION, GA_PATH_ROTATION, 0, "/nodes/{}",
      GA_DEFAULT_CONSTANT, { 0.0f, 0.0f, 0.0f, 1.0f }, "core", GA_AT_NONE },
    { "/nodes/{}/scale", GA_TARGET_OBJECT_NODE, GA_VALUE_TYPE_FLOAT3, GA_PATH_SCALE, 0, "/nodes/{}",
      GA_DEFAULT_CONSTANT, { 1.0f, 1.0f, 1.0f }, "core", GA_AT_NONE },
    { "/nodes/{}/weights", GA_TARGET_OBJECT_NODE, GA_VALUE_TYPE_FLOAT_ARRAY, GA_PATH_WEIGHTS, 0, "/nodes/{}",
      GA_DEFAULT_MESH_WEIGHTS, { 0 }, "core", GA_AT_NONE },
    { "/nodes/{}/weights/{}", GA_TARGET_OBJECT_NODE, GA_VALUE_TYPE_FLOAT, GA_PATH_WEIGHTS, GA_TEMPLATE_ARRAY_ELEMENT,
      "/nodes/{}", GA_DEFAULT_MESH_WEIGHTS, { 0 }, "core", GA_AT_NONE },
    GA_READ_ONLY("/nodes/{}/matrix", NODE, FLOAT4X4, 0, "/nodes/{}", "core"),
    GA_READ_ONLY("/nodes/{}/globalMatrix", NODE, FLOAT4X4, 0, "/nodes/{}", "core"),
    GA_READ_ONLY("/nodes/{}/camera", NODE, INT, 0, "/nodes/{}", "core"),
    GA_READ_ONLY("/nodes/{}/children.length", NODE, INT, 0, "/nodes/{}", "core"),
    GA_READ_ONLY("/nodes/{}/children/{}", NODE, INT, 0, "/nodes/{}", "core"),
    GA_READ_ONLY("/nodes/{}/mesh", NODE, INT, 0, "/nodes/{}", "core"),
    GA_READ_ONLY("/nodes/{}/parent", NODE, INT, 0, "/nodes/{}", "core"),
    GA_READ_ONLY("/nodes/{}/skin", NODE, INT, 0, "/nodes/{}", "core"),
    GA_READ_ONLY("/nodes/{}/weights.length", NODE, INT, 0, "/nodes/{}", "core"),
    /* node extensions (EXT_lights_ies is not modelled) */
    GA_PROP("/nodes/{}/extensions/KHR_node_visibility/visible", NODE, BOOL, 0,
            "/nodes/{}/extensions/KHR_node_visibility", "KHR_node_visibility",
            GA_AT_VISIBLE, 1.0f),
    GA_READ_ONLY("/nodes/{}/extensions/KHR_lights_punctual/light", NODE, INT, 0,
                 "/nodes/{}/extensions/KHR_lights_punctual", "KHR_lights_punctual"),
    GA_PROP("/nodes/{}/extensions/EXT_lights_ies/multiplier", NODE, FLOAT, GA_U, "/nodes/{}/extensions/EXT_lights_ies",
            "EXT_lights_ies", GA_AT_NONE, 1.0f),
    GA_PROP("/nodes/{}/extensions/EXT_lights_ies/color", NODE, FLOAT3, GA_U, "/nodes/{}/extensions/EXT_lights_ies",
            "EXT_lights_ies", GA_AT_NONE, 1.0f, 1.0f, 1.0f),

    /* meshes. Mesh weights are not in the Object Model's tables (glTF-Validator and UnityGLTF's
       pre-ratification assets animate them like node weights): not animatable. */
    { "/meshes/{}/weights", GA_TARGET_OBJECT_MESH, GA_VALUE_TYPE_FLOAT_ARRAY, GA_PATH_WEIGHTS, GA_EXTRA, "/meshes/{}",
      GA_DEFAULT_MESH_WEIGHTS, { 0 }, "glTF-Validator", GA_AT_NONE },
    { "/meshes/{}/weights/{}", GA_TARGET_OBJECT_MESH, GA_VALUE_TYPE_FLOAT, GA_PATH_WEIGHTS,
      GA_EXTRA | GA_TEMPLATE_ARRAY_ELEMENT, "/meshes/{}", GA_DEFAULT_MESH_WEIGHTS, { 0 }, "glTF-Validator", GA_AT_NONE },
    GA_READ_ONLY("/meshes/{}/primitives.length", MESH, INT, 0, "/meshes/{}", "core"),
    GA_READ_ONLY("/meshes/{}/primitives/{}/material", MESH, INT, 0, "/meshes/{}/primitives/{}", "core"),

    /* cameras: yfov, znear (perspective) and all orthographic values are required by the schema,
       zfar and aspectRatio are optional without a default */
    GA_REQUIRED("/cameras/{}/orthographic/xmag", CAMERA, FLOAT, 0, "/cameras/{}/orthographic", "core", GA_AT_CAMERA(orthographic, xmag)),
    GA_REQUIRED("/cameras/{}/orthographic/ymag", CAMERA, FLOAT, 0, "/cameras/{}/orthographic", "core", GA_AT_CAMERA(orthographic, ymag)),
    GA_REQUIRED("/cameras/{}/orthographic/zfar", CAMERA, FLOAT, 0, "/cameras/{}/orthographic", "core", GA_AT_CAMERA(orthographic, zfar)),
    GA_REQUIRED("/cameras/{}/orthographic/znear", CAMERA, FLOAT, 0, "/cameras/{}/orthographic", "core", GA_AT_CAMERA(orthographic, znear)),
    GA_REQUIRED("/cameras/{}/perspective/aspectRatio", CAMERA, FLOAT, 0, "/cameras/{}/perspective", "core", GA_AT_CAMERA(perspective, aspect_ratio)),
    GA_REQUIRED("/cameras/{}/perspective/yfov", CAMERA, FLOAT, 0, "/cameras/{}/perspective", "core", GA_AT_CAMERA(perspective, yfov)),
    GA_REQUIRED("/cameras/{}/perspective/zfar", CAMERA, FLOAT, 0, "/cameras/{}/perspective", "core", GA_AT_CAMERA(perspective, zfar)),
    GA_REQUIRED("/cameras/{}/perspective/znear", CAMERA, FLOAT, 0, "/cameras/{}/perspective", "core", GA_AT_CAMERA(perspective, znear)),

    /* core materials */
    GA_PROP(GA_MAT "/alphaCutoff", MATERIAL, FLOAT, 0, GA_MAT, "core", GA_AT_M(alpha_cutoff, has_alpha_cutoff, GA_SELF), 0.5f),
    GA_PROP(GA_MAT "/emissiveFactor", MATERIAL, FLOAT3, 0, GA_MAT, "core", GA_AT_M(emissive_factor, has_emissive_factor, GA_SELF), 0.0f, 0.0f, 0.0f),
    GA_PROP(GA_MAT "/normalTexture/scale", MATERIAL, FLOAT, 0, GA_MAT "/normalTexture", "core", GA_AT_MTEX(normal_texture, scale, has_scale), 1.0f),
    GA_PROP(GA_MAT "/occlusionTexture/strength", MATERIAL, FLOAT, 0, GA_MAT "/occlusionTexture", "core", GA_AT_MTEX(occlusion_texture, scale, has_scale), 1.0f),
    GA_PROP(GA_PBR "/baseColorFactor", MATERIAL, FLOAT4, 0, GA_PBR, "core", GA_AT_PBR(base_color_factor, has_base_color_factor), 1.0f, 1.0f, 1.0f, 1.0f),
    GA_PROP(GA_PBR "/metallicFactor", MATERIAL, FLOAT, 0, GA_PBR, "core", GA_AT_PBR(metallic_factor, has_metallic_factor), 1.0f),
    GA_PROP(GA_PBR "/roughnessFactor", MATERIAL, FLOAT, 0, GA_PBR, "core", GA_AT_PBR(roughness_factor, has_roughness_factor), 1.0f),
    GA_READ_ONLY(GA_MAT "/doubleSided", MATERIAL, BOOL, 0, GA_MAT, "core"),
    GA_MTT(GA_MAT "/normalTexture", "KHR_texture_transform", normal_texture),
    GA_MTT(GA_MAT "/occlusionTexture", "KHR_texture_transform", occlusion_texture),
    GA_MTT(GA_MAT "/emissiveTexture", "KHR_texture_transform", emissive_texture),
    GA_MTT(GA_PBR "/baseColorTexture", "KHR_texture_transform", base_color_texture),
    GA_MTT(GA_PBR "/metallicRoughnessTexture", "KHR_texture_transform", metallic_roughness_texture),

    /* KHR_materials_* (defaults from the extensions' schemas) */
    GA_PROP(GA_AC(anisotropy) "/anisotropyStrength", MATERIAL, FLOAT, 0, GA_AC(anisotropy), "KHR_materials_anisotropy",
            GA_AT_X(anisotropy, strength, has_strength), 0.0f),
    GA_PROP(GA_AC(anisotropy) "/anisotropyRotation", MATERIAL, FLOAT, 0, GA_AC(anisotropy), "KHR_materials_anisotropy",
            GA_AT_X(anisotropy, rotation, has_rotation), 0.0f),
    GA_XTT(GA_AC(anisotropy) "/anisotropyTexture", "KHR_materials_anisotropy", anisotropy.texture),
    GA_PROP(GA_AC(clearcoat) "/clearcoatFactor", MATERIAL, FLOAT, 0, GA_AC(clearcoat), "KHR_materials_clearcoat",
            GA_AT_X(clearcoat, factor, has_factor), 0.0f),
    GA_PROP(GA_AC(clearcoat) "/clearcoatRoughnessFactor", MATERIAL, FLOAT, 0, GA_AC(clearcoat), "KHR_materials_clearcoat",
            GA_AT_X(clearcoat, roughness_factor, has_roughness_factor), 0.0f),
    GA_PROP(GA_AC(clearcoat) "/clearcoatNormalTexture/scale", MATERIAL, FLOAT, 0, GA_AC(clearcoat) "/clearcoatNormalTexture",
            "KHR_materials_clearcoat", GA_AT_XTEX(clearcoat.normal_texture, scale, has_scale), 1.0f),
    GA_XTT(GA_AC(clearcoat) "/clearcoatTexture", "KHR_materials_clearcoat", clearcoat.texture),
    GA_XTT(GA_AC(clearcoat) "/clearcoatRoughnessTexture", "KHR_materials_clearcoat", clearcoat.roughness_texture),
    GA_XTT(GA_AC(clearcoat) "/clearcoatNormalTexture", "KHR_materials_clearcoat", clearcoat.normal_texture),
    GA_PROP(GA_AC(dispersion) "/dispersion", MATERIAL, FLOAT, 0, GA_AC(dispersion), "KHR_materials_dispersion",
            GA_AT_X(dispersion, value, has_value), 0.0f),
    GA_PROP(GA_AC(emissive_strength) "/emissiveStrength", MATERIAL, FLOAT, 0, GA_AC(emissive_strength),
            "KHR_materials_emissive_strength", GA_AT_X(emissive_strength, value, has_value), 1.0f),
    GA_PROP(GA_AC(ior) "/ior", MATERIAL, FLOAT, 0, GA_AC(ior), "KHR_materials_ior", GA_AT_X(ior, value, has_value), 1.5f),
    GA_PROP(GA_AC(iridescence) "/iridescenceFactor", MATERIAL, FLOAT, 0, GA_AC(iridescence), "KHR_materials_iridescence",
            GA_AT_X(iridescence, factor, has_factor), 0.0f),
    GA_PROP(GA_AC(iridescence) "/iridescenceIor", MATERIAL, FLOAT, 0, GA_AC(iridescence), "KHR_materials_iridescence",
            GA_AT_X(iridescence, ior, has_ior), 1.3f),
    GA_PROP(GA_AC(iridescence) "/iridescenceThicknessMinimum", MATERIAL, FLOAT, 0, GA_AC(iridescence),
            "KHR_materials_iridescence", GA_AT_X(iridescence, thickness_minimum, has_thickness_minimum), 100.0f),
    GA_PROP(GA_AC(iridescence) "/iridescenceThicknessMaximum", MATERIAL, FLOAT, 0, GA_AC(iridescence),
            "KHR_materials_iridescence", GA_AT_X(iridescence, thickness_maximum, has_thickness_maximum), 400.0f),
    GA_XTT(GA_AC(iridescence) "/iridescenceTexture", "KHR_materials_iridescence", iridescence.texture),
    GA_XTT(GA_AC(iridescence) "/iridescenceThicknessTexture", "KHR_materials_iridescence", iridescence.thickness_texture),
    GA_PROP(GA_AC(sheen) "/sheenColorFactor", MATERIAL, FLOAT3, 0, GA_AC(sheen), "KHR_materials_sheen",
            GA_AT_X(sheen, color_factor, has_color_factor), 0.0f, 0.0f, 0.0f),
    GA_PROP(GA_AC(sheen) "/sheenRoughnessFactor", MATERIAL, FLOAT, 0, GA_AC(sheen), "KHR_materials_sheen",
            GA_AT_X(sheen, roughness_factor, has_roughness_factor), 0.0f),
    GA_XTT(GA_AC(sheen) "/sheenColorTexture", "KHR_materials_sheen", sheen.color_texture),
    GA_XTT(GA_AC(sheen) "/sheenRoughnessTexture", "KHR_materials_sheen", sheen.roughness_texture),
    GA_PROP(GA_AC(specular) "/specularFactor", MATERIAL, FLOAT, 0, GA_AC(specular), "KHR_materials_specular",
            GA_AT_X(specular, factor, has_factor), 1.0f),
    GA_PROP(GA_AC(specular) "/specularColorFactor", MATERIAL, FLOAT3, 0, GA_AC(specular), "KHR_materials_specular",
            GA_AT_X(specular, color_factor, has_color_factor), 1.0f, 1.0f, 1.0f),
    GA_XTT(GA_AC(specular) "/specularTexture", "KHR_materials_specular", specular.texture),
    GA_XTT(GA_AC(specular) "/specularColorTexture", "KHR_materials_specular", specular.color_texture),
    GA_PROP(GA_AC(transmission) "/transmissionFactor", MATERIAL, FLOAT, 0, GA_AC(transmission), "KHR_materials_transmission",
            GA_AT_X(transmission, factor, has_factor), 0.0f),
    GA_XTT(GA_AC(transmission) "/transmissionTexture", "KHR_materials_transmission", transmission.texture),
    GA_PROP(GA_AC(volume) "/thicknessFactor", MATERIAL, FLOAT, 0, GA_AC(volume), "KHR_materials_volume",
            GA_AT_X(volume, thickness_factor, has_thickness_factor), 0.0f),
    /* +Infinity: no attenuation */
    GA_PROP(GA_AC(volume) "/attenuationDistance", MATERIAL, FLOAT, 0, GA_AC(volume), "KHR_materials_volume",
            GA_AT_X(volume, attenuation_distance, has_attenuation_distance), INFINITY),
    GA_PROP(GA_AC(volume) "/attenuationColor", MATERIAL, FLOAT3, 0, GA_AC(volume), "KHR_materials_volume",
            GA_AT_X(volume, attenuation_color, has_attenuation_color), 1.0f, 1.0f, 1.0f),
    GA_XTT(GA_AC(volume) "/thicknessTexture", "KHR_materials_volume", volume.thickness_texture),
    GA_PROP(GA_MEXT("ADOBE_materials_clearcoat_specular") "/clearcoatIor", MATERIAL, FLOAT, 0,
            GA_MEXT("ADOBE_materials_clearcoat_specular"), "ADOBE_materials_clearcoat_specular",
            GA_AT_X(clearcoat_specular, ior, has_ior), 1.5f),
    GA_PROP(GA_MEXT("ADOBE_materials_clearcoat_specular") "/clearcoatSpecularFactor", MATERIAL, FLOAT, 0,
            GA_MEXT("ADOBE_materials_clearcoat_specular"), "ADOBE_materials_clearcoat_specular",
            GA_AT_X(clearcoat_specular, specular_factor, has_specular_factor), 1.0f),
    GA_XTT(GA_MEXT("ADOBE_materials_clearcoat_specular") "/clearcoatSpecularTexture",
           "ADOBE_materials_clearcoat_specular", clearcoat_specular.texture),
    GA_PROP(GA_MEXT("ADOBE_materials_clearcoat_tint") "/clearcoatTintFactor", MATERIAL, FLOAT3, 0,
            GA_MEXT("ADOBE_materials_clearcoat_tint"), "ADOBE_materials_clearcoat_tint",
            GA_AT_X(clearcoat_tint, factor, has_factor), 1.0f, 1.0f, 1.0f),
    GA_XTT(GA_MEXT("ADOBE_materials_clearcoat_tint") "/clearcoatTintTexture", "ADOBE_materials_clearcoat_tint",
           clearcoat_tint.texture),

    /* KHR_lights_punctual: range has no default (undefined means infinite) */
    GA_PROP(GA_LIGHT "/color", LIGHT, FLOAT3, 0, GA_LIGHT, "KHR_lights_punctual", GA_AT_LIGHT(color, GA_SELF), 1.0f, 1.0f, 1.0f),
    GA_PROP(GA_LIGHT "/intensity", LIGHT, FLOAT, 0, GA_LIGHT, "KHR_lights_punctual", GA_AT_LIGHT(intensity, GA_SELF), 1.0f),
    GA_REQUIRED(GA_LIGHT "/range", LIGHT, FLOAT, 0, GA_LIGHT, "KHR_lights_punctual", GA_AT_LIGHT(range, GA_SELF)),
    GA_PROP(GA_LIGHT "/spot/innerConeAngle", LIGHT, FLOAT, 0, GA_LIGHT "/spot", "KHR_lights_punctual",
            GA_AT_LIGHT(inner_cone_angle, GA_SPOT), 0.0f),
    GA_PROP(GA_LIGHT "/spot/outerConeAngle", LIGHT, FLOAT, 0, GA_LIGHT "/spot", "KHR_lights_punctual",
            GA_AT_LIGHT(outer_cone_angle, GA_SPOT), GA_PI_4),

    /* EXT_lights_image_based: rotation is a quaternion but the Object Model types it float4 (per
       component, no slerp) */
    GA_PROP(GA_IBL "/rotation", IMAGE_BASED_LIGHT, FLOAT4, GA_U, GA_IBL, "EXT_lights_image_based", GA_AT_NONE, 0.0f,
            0.0f, 0.0f, 1.0f),
    GA_PROP(GA_IBL "/intensity", IMAGE_BASED_LIGHT, FLOAT, GA_U, GA_IBL, "EXT_lights_image_based", GA_AT_NONE, 1.0f),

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
    {GA_TARGET_OBJECT_NODE, "/nodes", true, "node index out of range", "not a node property",
     "not an animatable node property", "read-only node property", NULL, GA_TARGET_NO_MORPHS},
    {GA_TARGET_OBJECT_MESH, "/meshes", true, "mesh index out of range", "not an animatable mesh property",
     "not an animatable mesh property", "not an animatable mesh property", "the mesh has no morph targets",
     GA_TARGET_UNRESOLVED},
    {GA_TARGET_OBJECT_MATERIAL, "/materials", true, "material index out of range", "not a material property",
     "not an animatable material property", "read-only material property", NULL, GA_TARGET_UNRESOLVED},
    {GA_TARGET_OBJECT_CAMERA, "/cameras", true, "camera index out of range", "not a camera property",
     "not an animatable camera property", "read-only camera property", NULL, GA_TARGET_UNRESOLVED},
    {GA_TARGET_OBJECT_LIGHT, "/extensions/KHR_lights_punctual/lights", true, "light index out of range",
     "not a light property", "not an animatable light property", "read-only light property", NULL,
     GA_TARGET_UNRESOLVED},
    {GA_TARGET_OBJECT_SCENE, "/scenes", false, NULL, NULL, NULL, NULL, NULL, GA_TARGET_UNMODELLED},
    {GA_TARGET_OBJECT_SKIN, "/skins", false, NULL, NULL, NULL, NULL, NULL, GA_TARGET_UNMODELLED},
    {GA_TARGET_OBJECT_IMAGE_BASED_LIGHT, "/extensions/EXT_lights_image_based/lights", false, NULL, NULL, NULL, NULL,
     NULL, GA_TARGET_UNMODELLED},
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
    case GA_TARGET_OBJECT_MATERIAL: return d->materials ? d->material_count : 0;
    case GA_TARGET_OBJECT_CAMERA: return d->cameras ? d->camera_count : 0;
    case GA_TARGET_OBJECT_LIGHT: return d->lights ? d->light_count : 0;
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

/* The struct holding a row's value for object `index`, NULL when absent. */
static const uint8_t* ga__t_holder(const ga_document* d, const ga_target_template* row, uint32_t index) {
    switch ((ga_property_holder)row->location.holder) {
    case GA_HOLDER_MATERIAL: return (const uint8_t*)&d->materials[index];
    case GA_HOLDER_MATERIAL_EXTENSIONS: return (const uint8_t*)d->materials[index].extensions;
    case GA_HOLDER_CAMERA: return (const uint8_t*)&d->cameras[index];
    case GA_HOLDER_LIGHT: return (const uint8_t*)&d->lights[index];
    case GA_HOLDER_NODE_EXTENSIONS: return d->node_extensions ? (const uint8_t*)&d->node_extensions[index] : NULL;
    case GA_HOLDER_NONE: break;
    }
    return NULL;
}

const uint8_t* ga__target_locate(const ga_document* d, const ga_target_template* row, uint32_t index, bool* defined,
                                 bool* parent_present) {
    *defined = *parent_present = false;
    const uint8_t* base = ga__t_holder(d, row, index);
    if (base && row->location.texture != GA_NO_TEXTURE) {
        const ga_texture_info* info;
        memcpy(&info, base + row->location.texture, sizeof info);
        base = (const uint8_t*)info;
    }
    if (!base) return NULL;
    *defined = base[row->location.defined] != 0;
    *parent_present = row->location.parent == GA_SELF || base[row->location.parent] != 0;
    return base + row->location.value;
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
        if (element >= 0) out->value_type = GA_VALUE_TYPE_FLOAT;
        else out->components = array_length;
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
    if (row->flags & GA_TEMPLATE_READ_ONLY) { /* never animatable, whether the object exists or not */
        ga__t_unresolved(out, "read-only property");
        return;
    }
    ga__t_fill(out, row, 0, -1, 0);
    out->status = GA_TARGET_UNMODELLED;
    out->object = GA_TARGET_OBJECT_NONE;
}

/* A matched animatable row of object `index`: resolved when the JSON defines the value, or when it
 * has a default and its enclosing object exists; else GA_TARGET_UNDEFINED. Node and mesh rows
 * (no holder) always have a value. */
static void ga__t_resolve_defined(const ga_document* d, const ga_target_template* row, uint32_t index,
                                  ga_resolved_target* out) {
    ga__t_fill(out, row, index, -1, 0);
    if (row->location.holder == GA_HOLDER_NONE) return;
    bool defined = false, parent = false;
    const uint8_t* value = ga__target_locate(d, row, index, &defined, &parent);
    if (value && (defined || (parent && row->default_kind != GA_DEFAULT_NONE))) return;
    out->status = GA_TARGET_UNDEFINED;
    out->reason = !value || !parent ? "its enclosing object is absent" : "not defined and without a default";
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
        bool whole = property + matched == t->count;
        if ((row->flags & GA_TEMPLATE_NOT_IN_OBJECT_MODEL) && (whole || row->value_type == GA_VALUE_TYPE_FLOAT_ARRAY)) {
            ga__t_unresolved(out, "not in the glTF Object Model");
            return;
        }
        if (row->value_type == GA_VALUE_TYPE_FLOAT_ARRAY) {
            ga__t_resolve_array(d, info, row, t, property, index, out);
            return;
        }
        if (whole) {
            if (row->flags & GA_TEMPLATE_UNMODELLED) /* e.g. EXT_lights_ies: not checked */
                ga__t_unmodelled(out, row);
            else if (row->flags & GA_TEMPLATE_READ_ONLY) ga__t_unresolved(out, info->read_only);
            else ga__t_resolve_defined(d, row, index, out);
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
    return target->status == GA_TARGET_RESOLVED ||
           ((target->status == GA_TARGET_UNMODELLED || target->status == GA_TARGET_UNDEFINED) && target->row);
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

/* ---- public ----------------------------------------------------------------------------------- */

static const char* ga__t_object_name(ga_target_object object) {
    switch (object) {
    case GA_TARGET_OBJECT_NODE: return "node";
    case GA_TARGET_OBJECT_MESH: return "mesh";
    case GA_TARGET_OBJECT_MATERIAL: return "material";
    case GA_TARGET_OBJECT_CAMERA: return "camera";
    case GA_TARGET_OBJECT_LIGHT: return "light";
    case GA_TARGET_OBJECT_SCENE: return "scene";
    case GA_TARGET_OBJECT_SKIN: return "skin";
    case GA_TARGET_OBJECT_IMAGE_BASED_LIGHT: return "imageBasedLight";
    case GA_TARGET_OBJECT_ROOT: return "root";
    default: return "";
    }
}

const char* ga__target_type_name(ga_value_type type) {
    switch (type) {
    case GA_VALUE_TYPE_FLOAT: return "float";
    case GA_VALUE_TYPE_FLOAT2: return "float2";
    case GA_VALUE_TYPE_FLOAT3: return "float3";
    case GA_VALUE_TYPE_FLOAT4: return "float4";
    case GA_VALUE_TYPE_QUATERNION: return "quaternion";
    case GA_VALUE_TYPE_INT: return "int";
    case GA_VALUE_TYPE_BOOL: return "bool";
    case GA_VALUE_TYPE_FLOAT_ARRAY: return "float[]";
    case GA_VALUE_TYPE_FLOAT4X4: return "float4x4";
    default: return "";
    }
}

_Static_assert((int)GA_POINTER_UNDEFINED == (int)GA_TARGET_UNDEFINED &&
                   (int)GA_POINTER_NO_MORPHS == (int)GA_TARGET_NO_MORPHS &&
                   (int)GA_POINTER_UNRESOLVED == (int)GA_TARGET_UNRESOLVED &&
                   (int)GA_POINTER_UNMODELLED == (int)GA_TARGET_UNMODELLED,
               "ga_pointer_status mirrors ga_target_status");

GA_API ga_result ga_document_resolve_pointer(const ga_document* document, const char* pointer, size_t length,
                                             ga_pointer_target* out) {
    if (!document || !out || (!pointer && length)) return GA_ERROR_INVALID_ARGUMENT;
    ga_resolved_target t;
    ga__target_resolve_pointer(document, pointer, length, &t);
    memset(out, 0, sizeof *out);
    out->status = (ga_pointer_status)t.status;
    out->reason = t.reason ? t.reason : "";
    bool located = t.status == GA_TARGET_RESOLVED || t.status == GA_TARGET_UNDEFINED;
    out->object = ga__t_object_name(located ? t.object : (t.row ? t.row->object : GA_TARGET_OBJECT_NONE));
    out->index = located ? (int32_t)t.index : -1;
    out->element = t.element;
    out->property = t.row ? t.row->pointer : "";
    out->type = t.row ? ga__target_type_name(t.value_type) : "";
    out->components = t.row ? t.components : 0;
    out->interpolations = t.row ? t.interpolations : 0;
    return GA_SUCCESS;
}

GA_API const char* ga_pointer_status_name(ga_pointer_status status) {
    switch (status) {
    case GA_POINTER_RESOLVED: return "resolved";
    case GA_POINTER_ABSENT: return "absent";
    case GA_POINTER_UNMODELLED: return "unmodelled";
    case GA_POINTER_INVALID_SYNTAX: return "invalid syntax";
    case GA_POINTER_UNRESOLVED: return "unresolved";
    case GA_POINTER_NO_MORPHS: return "no morph targets";
    case GA_POINTER_UNDEFINED: return "undefined";
    }
    return "unknown";
}
