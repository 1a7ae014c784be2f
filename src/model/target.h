/* Channel target resolution: a classic channel (node + path) or a KHR_animation_pointer JSON
 * pointer becomes a typed target (object kind and index, property, value type, component count,
 * interpolation rules). Pure lookups on a document: no diagnostics, no allocation, thread-safe.
 * Used by validation (validate.c reports the failures) and by clip building. */
#ifndef GA_MODEL_TARGET_H
#define GA_MODEL_TARGET_H

#include "core/internal.h"

/* The kinds of object a pointer can address (the first "{}" of a template is its index). Nodes,
 * meshes, materials, cameras and KHR_lights_punctual lights are checked against the document;
 * pointers into the others are "unmodelled" (accepted, not checked) even when a row describes them. */
typedef enum ga_target_object {
    GA_TARGET_OBJECT_NONE = 0,
    GA_TARGET_OBJECT_NODE,
    GA_TARGET_OBJECT_MESH,
    GA_TARGET_OBJECT_MATERIAL,
    GA_TARGET_OBJECT_CAMERA,
    GA_TARGET_OBJECT_LIGHT, /* /extensions/KHR_lights_punctual/lights/{} */
    GA_TARGET_OBJECT_SCENE,
    GA_TARGET_OBJECT_SKIN,
    GA_TARGET_OBJECT_IMAGE_BASED_LIGHT, /* /extensions/EXT_lights_image_based/lights/{} */
    GA_TARGET_OBJECT_ROOT,              /* the document itself, no index: /scene, /nodes.length */
    GA_TARGET_OBJECT_COUNT
} ga_target_object;

/* The Object Model's value types. FLOAT_ARRAY has one float per element (morph weights: the
 * object's morph target count). */
typedef enum ga_value_type {
    GA_VALUE_TYPE_NONE = 0,
    GA_VALUE_TYPE_FLOAT,
    GA_VALUE_TYPE_FLOAT2,
    GA_VALUE_TYPE_FLOAT3,
    GA_VALUE_TYPE_FLOAT4,
    GA_VALUE_TYPE_QUATERNION, /* float4 x y z w, interpolated by slerp */
    GA_VALUE_TYPE_INT,        /* STEP only */
    GA_VALUE_TYPE_BOOL,       /* STEP only */
    GA_VALUE_TYPE_FLOAT_ARRAY,
    GA_VALUE_TYPE_FLOAT4X4 /* read-only matrices (node matrix, globalMatrix) */
} ga_value_type;

typedef enum ga_target_status {
    GA_TARGET_RESOLVED = 0,   /* a modelled, animatable property: every field below is set */
    GA_TARGET_ABSENT,         /* no target: a classic channel without a valid node or path, or no pointer */
    GA_TARGET_UNMODELLED,     /* a well-formed pointer into objects or extensions not modelled yet */
    GA_TARGET_INVALID_SYNTAX, /* not an RFC 6901 JSON pointer (the validator's PATTERN_MISMATCH) */
    GA_TARGET_UNRESOLVED,     /* does not resolve to an animatable property: `reason` says why */
    GA_TARGET_NO_MORPHS,      /* node weights when the node's mesh has no morph targets */
    GA_TARGET_UNDEFINED       /* an animatable property of an existing object that is not defined and has no value:
                                 no default, or its enclosing object is absent (`reason`; row, object, index set) */
} ga_target_status;

/* One row per pointer template of the glTF Object Model (ObjectModel.adoc, core and extension
 * tables, mutable and read-only) and of the extension specs that add pointers (KHR_node_visibility).
 * "{}" stands for an array index; the first "{}" is the index of `object`, which must exist. A
 * FLOAT_ARRAY row also accepts one more "{}" token: one element of the array (its element row,
 * flagged GA_TEMPLATE_ARRAY_ELEMENT, documents it and is not matched itself). */
enum {
    GA_TEMPLATE_READ_ONLY = 1u,          /* exists but cannot be animated (matrices, indices, lengths) */
    GA_TEMPLATE_ARRAY_ELEMENT = 2u,      /* "/nodes/{}/weights/{}": resolved through the array row before it */
    GA_TEMPLATE_UNMODELLED = 4u,         /* the document does not model the object yet: GA_TARGET_UNMODELLED */
    GA_TEMPLATE_NOT_IN_OBJECT_MODEL = 8u /* in no spec's pointer table: `source` says where it comes from */
};

/* Which document struct holds a row's value (see ga_property_location). */
typedef enum ga_property_holder {
    GA_HOLDER_NONE = 0,            /* nodes and meshes (their own fields), and unmodelled rows */
    GA_HOLDER_MATERIAL,            /* ga_material */
    GA_HOLDER_MATERIAL_EXTENSIONS, /* *ga_material.extensions (NULL: every extension absent) */
    GA_HOLDER_CAMERA,              /* ga_camera */
    GA_HOLDER_LIGHT,               /* ga_light */
    GA_HOLDER_NODE_EXTENSIONS      /* ga_document.node_extensions[node] (NULL array: all absent) */
} ga_property_holder;

enum { GA_NO_TEXTURE = 0xFFFFu, GA_SELF = 0xFFFFu };

/* Where a modelled property lives: in the holder, or (texture != GA_NO_TEXTURE) in the
 * ga_texture_info that the holder's `const ga_texture_info*` at offset `texture` points to (NULL:
 * the textureInfo is absent). Offsets are in bytes within that final struct: the value (float[n],
 * uint32_t for int, uint8_t for bool), its uint8_t has_ flag, and the uint8_t flag saying that the
 * enclosing object exists (GA_SELF: the final struct itself, which then exists). */
typedef struct ga_property_location {
    uint8_t holder; /* ga_property_holder */
    uint16_t texture;
    uint16_t value, defined, parent;
} ga_property_location;

/* Where a property's value comes from when the JSON does not define it. */
typedef enum ga_default_kind {
    GA_DEFAULT_NONE = 0,     /* no default: valid only when defined (camera zfar, aspectRatio, light range) */
    GA_DEFAULT_CONSTANT,     /* `default_value` (the spec's / schema's default) */
    GA_DEFAULT_MESH_WEIGHTS, /* the mesh's `weights`, zeros when it has none */
    GA_DEFAULT_TEXCOORD,     /* the enclosing textureInfo's texCoord (itself 0 by default) */
    GA_DEFAULT_RUNTIME       /* read-only: derived from the document (lengths, indices, matrices) */
} ga_default_kind;

typedef struct ga_target_template {
    const char* pointer; /* "/nodes/{}/translation" */
    ga_target_object object;
    ga_value_type value_type;
    ga_path path;   /* the classic path it equals, GA_PATH_POINTER for other properties */
    uint32_t flags; /* GA_TEMPLATE_* */
    /* template of the object that must exist for the pointer to be valid when the property is not
       defined: "/materials/{}/pbrMetallicRoughness"; "" for the document root */
    const char* parent;
    ga_default_kind default_kind;
    float default_value[4]; /* GA_DEFAULT_CONSTANT: components in order (bool: 0 or 1), rest 0 */
    const char* source;     /* the spec section that lists it: "core" or an extension's name */
    ga_property_location location;
} ga_target_template;

/* `row` and the type fields are also set for GA_TARGET_UNMODELLED when a template row matched
 * (the object itself is not checked), and for GA_TARGET_UNDEFINED (object and index too), else
 * `row` is NULL. */
typedef struct ga_resolved_target {
    ga_target_status status;
    const char* reason;            /* GA_TARGET_UNRESOLVED: e.g. "node index out of range"; else NULL */
    ga_target_object object;       /* GA_TARGET_OBJECT_NONE unless RESOLVED */
    uint32_t index;                /* node / mesh / ... index */
    int32_t element;               /* -1: the whole property; k: element k of a FLOAT_ARRAY (/weights/k) */
    const ga_target_template* row; /* the matched template (RESOLVED, or UNMODELLED); NULL for classic channels */
    ga_path path;                  /* TRANSLATION/ROTATION/SCALE/WEIGHTS for node and mesh TRS/weights
                                   targets, GA_PATH_POINTER for other properties */
    ga_value_type value_type;      /* of the element when `element` >= 0 (FLOAT) */
    uint32_t components;           /* floats per key value: 3, 4, 1, or the morph target count (may be 0) */
    uint32_t interpolations;       /* bit (1u << ga_interpolation) per allowed interpolation */
    bool slerp;                    /* quaternions: spherical interpolation */
} ga_resolved_target;

/* Resolves a channel: its pointer when path is GA_PATH_POINTER, else node + path. `document` and
 * `channel` must not be NULL. Never fails: the status says what the target is. */
void ga__target_resolve_channel(const ga_document* document, const ga_animation_channel* channel,
                                ga_resolved_target* out);

/* Resolves a JSON pointer (`length` bytes, need not be NUL-terminated). length 0: GA_TARGET_ABSENT. */
void ga__target_resolve_pointer(const ga_document* document, const char* pointer, size_t length,
                                ga_resolved_target* out);

/* The accessor type a key value of this target has ("{VEC3, *}"), GA_TYPE_NONE when unknown. Also
 * answers for GA_TARGET_UNMODELLED targets with a row (as does ga__target_allows). */
ga_accessor_type ga__target_accessor_type(const ga_resolved_target* target);

/* True when `interpolation` may animate the target (int and bool: STEP only). */
bool ga__target_allows(const ga_resolved_target* target, ga_interpolation interpolation);
/* The Object Model name of a value type ("float3", "float[]", ...); "" for none. */
const char* ga__target_type_name(ga_value_type type);

/* The bytes of a modelled property in the document (see ga_property_location), NULL when its
 * holder or textureInfo is absent or the row is not modelled. *defined: the JSON gives it;
 * *parent_present: its enclosing object exists. `index` must name an existing object. */
const uint8_t* ga__target_locate(const ga_document* document, const ga_target_template* row, uint32_t index,
                                 bool* defined, bool* parent_present);

/* The KHR_animation_pointer rules of validate_pointer.c (materials, cameras, lights, visibility:
 * undefined targets, output types, STEP for int/bool, duplicates); called by ga_validate. */
ga_result ga__validate_pointers(const ga_document* document, ga_diag_sink* sink, const ga_allocator* allocator);

/* Every template row (for tests and tools). */
const ga_target_template* ga__target_templates(uint32_t* count);

#endif
