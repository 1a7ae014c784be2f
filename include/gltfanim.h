/*
 * gltfanim: a glTF 2.0 animation runtime.
 *
 * Data flow:  file/memory --ga_load_*--> ga_document (immutable, parsed, validated)
 *             ga_document --ga_rig_create--> runtime rig (immutable)
 *             ga_document --ga_raw_clip_create--> ga_raw_clip (decoded keys, plain editable data)
 *             ga_raw_clip --ga_clip_create_from_raw--> runtime clip (immutable; ga_clip_create does both)
 *             ga_clip --ga_sample--> ga_pose (caller-owned banks: local TRS, weights, properties)
 *             ga_pose --ga_pose_world--> world matrices --ga_skin_joint_matrices--> joint matrices
 *
 * Conventions: every function returning ga_result returns GA_SUCCESS (0) on success. Pointers marked
 * "may be NULL" accept NULL; all others must not be NULL. Nothing here prints, exits or keeps global
 * state; all const objects may be shared between threads. Matrices are column-major float[16] as in
 * glTF; quaternions are (x, y, z, w).
 *
 * The header compiles as C99 and C++.
 */
#ifndef GLTFANIM_H
#define GLTFANIM_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define GA_VERSION_MAJOR 0
#define GA_VERSION_MINOR 1
#define GA_VERSION_PATCH 0
#define GA_VERSION_STRING "0.1.0"

#if defined(_WIN32) && defined(GA_SHARED_LIBRARY)
#    ifdef GA_BUILDING_LIBRARY
#        define GA_API __declspec(dllexport)
#    else
#        define GA_API __declspec(dllimport)
#    endif
#elif defined(__GNUC__) && defined(GA_BUILDING_LIBRARY)
#    define GA_API __attribute__((visibility("default")))
#else
#    define GA_API
#endif

/* "MAJOR.MINOR.PATCH" of the linked library (may differ from GA_VERSION_STRING of the header). */
GA_API const char* ga_version(void);

/* ------------------------------------------------------------------------------------------------
 * Results and diagnostics
 * ---------------------------------------------------------------------------------------------- */

typedef enum ga_result {
    GA_SUCCESS = 0,
    GA_ERROR_INVALID_ARGUMENT, /* a NULL or out-of-range argument from the caller */
    GA_ERROR_OUT_OF_MEMORY,    /* the allocator returned NULL */
    GA_ERROR_IO,               /* a file could not be opened or read */
    GA_ERROR_INVALID_JSON,     /* not strict RFC 8259 JSON */
    GA_ERROR_INVALID_GLB,      /* broken GLB container */
    GA_ERROR_INVALID_GLTF,     /* schema, reference or semantic error (see diagnostics) */
    GA_ERROR_INVALID_DATA,     /* binary data violates the spec (bounds, NaN, key order, ...) */
    GA_ERROR_UNSUPPORTED,      /* an extensionsRequired entry gltfanim does not implement */
    GA_ERROR_LIMIT_EXCEEDED,   /* a ga_limits value was exceeded */
    GA_ERROR_PATH_POLICY,      /* a URI escapes the asset folder or is absolute / non-data scheme */
    GA_ERROR_BUFFER_TOO_SMALL, /* a caller-provided output buffer is too small */
    GA_RESULT_COUNT
} ga_result;

/* Static English name of a result, e.g. "GA_ERROR_INVALID_JSON: invalid JSON". Never NULL. */
GA_API const char* ga_result_string(ga_result result);

typedef enum ga_severity {
    GA_SEVERITY_ERROR = 0, /* same numbering as the Khronos validator report */
    GA_SEVERITY_WARNING = 1,
    GA_SEVERITY_INFO = 2,
    GA_SEVERITY_HINT = 3
} ga_severity;

/* One issue. All strings are valid only during the callback (copy them to keep them). */
typedef struct ga_diagnostic {
    const char* code; /* Khronos validator code where one exists ("ACCESSOR_TOO_LONG"), else ours */
    ga_severity severity;
    const char* pointer; /* RFC 6901 JSON pointer ("" = the root), or NULL when offset is used */
    int64_t offset;      /* byte offset for GLB container issues (pointer NULL) and JSON syntax errors
                              (pointer ""; offset into the JSON text), else -1 */
    const char* message; /* one line, no trailing newline */
} ga_diagnostic;

typedef void (*ga_diagnostic_fn)(void* user, const ga_diagnostic* diagnostic);

/* ------------------------------------------------------------------------------------------------
 * Options: a zero-initialised struct means all defaults.
 * ---------------------------------------------------------------------------------------------- */

typedef struct ga_allocator {
    void* (*alloc)(void* user, size_t size); /* default: malloc; must return 16-byte aligned memory */
    void (*free)(void* user, void* ptr);     /* default: free; set both or neither */
    void* user;                              /* passed to alloc/free (default: NULL) */
} ga_allocator;

/* Reads a whole external file. `uri_path` is the percent-decoded relative URI, `base_dir` the asset's
 * folder ("" for memory loads without base). On success sets *data and *size (memory from `alloc`)
 * and returns GA_SUCCESS. `max_size` is how many bytes the loader needs (the buffer's byteLength,
 * within the remaining ga_limits budget): a reader may return just the first max_size bytes.
 * The default reader opens base_dir/uri_path with stdio, reads at most max_size bytes, and refuses
 * paths that are absolute or escape base_dir (GA_ERROR_PATH_POLICY). A custom reader decides its own
 * policy; the library still rejects non-data URI schemes unless allow_any_uri is set. */
typedef ga_result (*ga_read_file_fn)(void* user, const ga_allocator* alloc, const char* base_dir, const char* uri_path,
                                     uint64_t max_size, void** data, size_t* size);

typedef struct ga_limits {
    uint64_t max_json_bytes;   /* default: 256 MiB */
    uint64_t max_json_depth;   /* default: 512 nesting levels */
    uint64_t max_nodes;        /* default: 2^24 */
    uint64_t max_elements;     /* default: 2^26 array/object entries per collection */
    uint64_t max_buffer_bytes; /* default: 4 GiB, total over all buffers */
    uint64_t max_diagnostics;  /* default: 1000; further ones are dropped (counted) */
    uint64_t max_memory_ratio; /* default: 8: the JSON tokens may take at most this many times the
                                      JSON size + 1 MiB, and the tokens plus every collection array
                                      (nodes, accessors, ...) this many times + 64 KiB, else LIMIT_MEMORY.
                                      Keeps peak memory within ratio x JSON + 1 MiB; very dense files
                                      (a bare 10^6-node chain needs about 11) need a higher ratio. */
} ga_limits;

typedef struct ga_load_options {
    ga_allocator allocator;      /* default: malloc/free */
    ga_read_file_fn read_file;   /* default: stdio reader confined to the asset's folder */
    void* read_file_user;        /* passed to read_file (default: NULL) */
    ga_limits limits;            /* zero fields take their defaults */
    ga_diagnostic_fn diagnostic; /* called for every issue found while loading (default: none) */
    void* diagnostic_user;       /* passed to diagnostic (default: NULL) */
    int skip_validation;         /* 1: skip ga_validate's semantic checks (default: 0 = validate) */
    int allow_any_uri;           /* 1: hand absolute / escaping URIs to read_file (default: 0) */
    int skip_external_buffers;   /* 1: do not load external buffer files (default: 0) */
    int check_images;            /* 1: check, as the Khronos validator does, that every image URI is a
                                      valid data: URI or an existing file (IO_ERROR / INVALID_URI at
                                      /images/i/uri, never failing the load; default: 0, images are not
                                      looked at) */
} ga_load_options;

/* ------------------------------------------------------------------------------------------------
 * The document: a faithful, read-only model of what animation needs. Indices are -1 when absent.
 * All pointers are owned by the document and stay valid until ga_document_free.
 * ---------------------------------------------------------------------------------------------- */

typedef struct ga_string {
    const char* data; /* UTF-8, NUL-terminated, may contain "\u0000" as 0 bytes; never NULL in a loaded
                          document: an absent string is "" (length 0) */
    size_t length;    /* bytes, without the terminating NUL */
} ga_string;

typedef enum ga_component_type {
    GA_COMPONENT_NONE = 0,
    GA_COMPONENT_BYTE = 5120,
    GA_COMPONENT_UNSIGNED_BYTE = 5121,
    GA_COMPONENT_SHORT = 5122,
    GA_COMPONENT_UNSIGNED_SHORT = 5123,
    GA_COMPONENT_UNSIGNED_INT = 5125,
    GA_COMPONENT_FLOAT = 5126
} ga_component_type;

typedef enum ga_accessor_type {
    GA_TYPE_NONE = 0,
    GA_TYPE_SCALAR = 1,
    GA_TYPE_VEC2 = 2,
    GA_TYPE_VEC3 = 3,
    GA_TYPE_VEC4 = 4,
    GA_TYPE_MAT2 = 5,
    GA_TYPE_MAT3 = 6,
    GA_TYPE_MAT4 = 7
} ga_accessor_type;

typedef enum ga_interpolation {
    GA_INTERPOLATION_LINEAR = 0,
    GA_INTERPOLATION_STEP = 1,
    GA_INTERPOLATION_CUBICSPLINE = 2,
    GA_INTERPOLATION_UNKNOWN = 3 /* not in the spec (reported as VALUE_NOT_IN_LIST): channels using it are ignored */
} ga_interpolation;

typedef enum ga_path {
    GA_PATH_TRANSLATION = 0,
    GA_PATH_ROTATION = 1,
    GA_PATH_SCALE = 2,
    GA_PATH_WEIGHTS = 3,
    GA_PATH_POINTER = 4, /* KHR_animation_pointer: see ga_animation_channel.pointer */
    GA_PATH_UNKNOWN = 5  /* a path from an unknown extension: the channel is ignored */
} ga_path;

typedef struct ga_asset {
    ga_string version;     /* "2.0" */
    ga_string min_version; /* empty when absent */
    ga_string generator;   /* empty when absent */
    ga_string copyright;   /* empty when absent */
} ga_asset;

typedef struct ga_buffer {
    const uint8_t* data;  /* resolved bytes (GLB BIN, data: URI or external file); NULL if unloaded */
    uint64_t byte_length; /* declared byteLength; data holds at least this many bytes when non-NULL */
    ga_string uri;        /* empty for the GLB BIN buffer; for a data: URI only its header up to the comma */
    ga_string name;
} ga_buffer;

typedef struct ga_buffer_view {
    int32_t buffer;
    uint64_t byte_offset;
    uint64_t byte_length;
    uint32_t byte_stride;   /* 0 = tightly packed */
    uint32_t target;        /* 34962 / 34963 or 0 */
    const uint8_t* data;    /* byte_length bytes: the buffer range, or the meshopt-decoded bytes */
    int meshopt_compressed; /* 1 when EXT/KHR_meshopt_compression was decoded into data */
    ga_string name;
} ga_buffer_view;

typedef struct ga_accessor_sparse {
    uint32_t count; /* 0 = not sparse */
    int32_t indices_buffer_view;
    uint64_t indices_byte_offset;
    ga_component_type indices_component_type;
    int32_t values_buffer_view;
    uint64_t values_byte_offset;
} ga_accessor_sparse;

typedef struct ga_accessor {
    int32_t buffer_view; /* -1: all zeros (plus sparse) */
    uint64_t byte_offset;
    uint32_t count;
    ga_component_type component_type;
    ga_accessor_type type;
    int normalized;
    int has_min, has_max;
    double min[16], max[16]; /* first ga_accessor_components(type) entries used */
    ga_accessor_sparse sparse;
    ga_string name;
} ga_accessor;

typedef struct ga_node { /* 128 bytes on 64-bit targets */
    int32_t parent;      /* computed from children; -1 for roots */
    uint32_t children_count;
    const uint32_t* children;
    int32_t mesh, skin, camera;
    uint32_t weights_count;
    const float* matrix;  /* 16 floats, column-major, when has_matrix; else NULL */
    const float* weights; /* node.weights, NULL when absent */
    float translation[3]; /* default 0,0,0 */
    float rotation[4];    /* x,y,z,w as stored (not renormalized); default 0,0,0,1 */
    float scale[3];       /* default 1,1,1 */
    uint8_t has_matrix;   /* 1: `matrix` was given; translation/rotation/scale hold its decomposition */
    uint8_t has_translation, has_rotation, has_scale;
    ga_string name;
    ga_string extras; /* raw JSON text of "extras", empty when absent */
} ga_node;

typedef struct ga_attribute {
    ga_string name;   /* "POSITION", "JOINTS_0", ... */
    int32_t accessor; /* -1 when the index was invalid */
} ga_attribute;

typedef struct ga_morph_target {
    const ga_attribute* attributes;
    uint32_t attribute_count;
} ga_morph_target;

/* Mesh primitives are kept for validation and skinning consumers; gltfanim reads no geometry. */
typedef struct ga_primitive {
    const ga_attribute* attributes;
    uint32_t attribute_count;
    const ga_morph_target* targets;
    uint32_t target_count;
    int32_t indices;  /* accessor, -1 when absent */
    int32_t material; /* -1 when absent */
    uint32_t mode;    /* default 4 (triangles) */
} ga_primitive;

typedef struct ga_mesh {
    const ga_primitive* primitives;
    uint32_t primitive_count;
    uint32_t target_count; /* morph targets (of the first primitive) */
    int has_joints;        /* some primitive has JOINTS_0 (a skinned mesh) */
    const float* weights;  /* mesh.weights, NULL when absent */
    uint32_t weights_count;
    ga_string name;
    ga_string extras;
} ga_mesh;

typedef struct ga_skin {
    int32_t inverse_bind_matrices; /* accessor, -1 = identities */
    int32_t skeleton;              /* node, -1 when absent */
    const uint32_t* joints;
    uint32_t joint_count;
    ga_string name;
    ga_string extras;
} ga_skin;

typedef struct ga_animation_sampler {
    int32_t input;  /* accessor of key times */
    int32_t output; /* accessor of values */
    ga_interpolation interpolation;
} ga_animation_sampler;

typedef struct ga_animation_channel {
    int32_t sampler;
    int32_t node; /* -1 when absent (ignored, or KHR_animation_pointer) */
    ga_path path;
    ga_string pointer; /* KHR_animation_pointer JSON pointer, empty otherwise */
} ga_animation_channel;

typedef struct ga_animation {
    const ga_animation_channel* channels;
    uint32_t channel_count;
    const ga_animation_sampler* samplers;
    uint32_t sampler_count;
    ga_string name;
    ga_string extras;
} ga_animation;

typedef struct ga_scene {
    const uint32_t* nodes;
    uint32_t node_count;
    ga_string name;
} ga_scene;

/* Animatable objects (KHR_animation_pointer targets). Every value holds its default when the JSON
 * does not give it (or gives a wrong type, reported as an error that does not block loading); the
 * has_* flags say what the JSON defines, and a NULL pointer or a zero `present` says that an
 * enclosing object is absent. */

typedef struct ga_texture_transform {                           /* KHR_texture_transform on a textureInfo */
    float offset[2];                                            /* default 0, 0 */
    float rotation;                                             /* radians, default 0 */
    float scale[2];                                             /* default 1, 1 */
    uint32_t tex_coord;                                         /* the extension's texCoord, else the textureInfo's */
    uint8_t has_offset, has_rotation, has_scale, has_tex_coord; /* given in the JSON */
} ga_texture_transform;

typedef struct ga_texture_info {
    int32_t index;                    /* texture, -1 when absent or invalid */
    uint32_t tex_coord;               /* default 0 */
    float scale;                      /* `scale` of normal textures, `strength` of occlusionTexture; default 1 */
    uint8_t has_tex_coord, has_scale; /* given in the JSON */
    uint8_t has_transform;            /* the KHR_texture_transform object exists */
    uint8_t reserved_;
    ga_texture_transform transform; /* defaults when !has_transform */
} ga_texture_info;

typedef enum ga_alpha_mode { GA_ALPHA_OPAQUE = 0, GA_ALPHA_MASK = 1, GA_ALPHA_BLEND = 2 } ga_alpha_mode;

/* The KHR_materials_* (and ADOBE_materials_*) extensions with Object Model properties. Each has
 * `present` (the extension object exists); textures are NULL when absent. */
typedef struct ga_material_anisotropy {
    float strength, rotation;       /* anisotropyStrength, anisotropyRotation: default 0, 0 */
    const ga_texture_info* texture; /* anisotropyTexture */
    uint8_t present, has_strength, has_rotation;
} ga_material_anisotropy;

typedef struct ga_material_clearcoat {
    float factor, roughness_factor;           /* clearcoatFactor, clearcoatRoughnessFactor: default 0, 0 */
    const ga_texture_info* texture;           /* clearcoatTexture */
    const ga_texture_info* roughness_texture; /* clearcoatRoughnessTexture */
    const ga_texture_info* normal_texture;    /* clearcoatNormalTexture (its `scale`) */
    uint8_t present, has_factor, has_roughness_factor;
} ga_material_clearcoat;

typedef struct ga_material_scalar_extension { /* dispersion, emissive_strength, ior: one value */
    float value;                              /* dispersion (default 0), emissiveStrength (1), ior (1.5) */
    uint8_t present, has_value;
} ga_material_scalar_extension;

typedef struct ga_material_iridescence {
    float factor, ior;                          /* iridescenceFactor (default 0), iridescenceIor (1.3) */
    float thickness_minimum, thickness_maximum; /* default 100, 400 (nanometres) */
    const ga_texture_info* texture;             /* iridescenceTexture */
    const ga_texture_info* thickness_texture;   /* iridescenceThicknessTexture */
    uint8_t present, has_factor, has_ior, has_thickness_minimum, has_thickness_maximum;
} ga_material_iridescence;

typedef struct ga_material_sheen {
    float color_factor[3];                    /* sheenColorFactor, default 0, 0, 0 */
    float roughness_factor;                   /* sheenRoughnessFactor, default 0 */
    const ga_texture_info* color_texture;     /* sheenColorTexture */
    const ga_texture_info* roughness_texture; /* sheenRoughnessTexture */
    uint8_t present, has_color_factor, has_roughness_factor;
} ga_material_sheen;

typedef struct ga_material_specular {
    float factor;                         /* specularFactor, default 1 */
    float color_factor[3];                /* specularColorFactor, default 1, 1, 1 */
    const ga_texture_info* texture;       /* specularTexture */
    const ga_texture_info* color_texture; /* specularColorTexture */
    uint8_t present, has_factor, has_color_factor;
} ga_material_specular;

typedef struct ga_material_transmission {
    float factor;                   /* transmissionFactor, default 0 */
    const ga_texture_info* texture; /* transmissionTexture */
    uint8_t present, has_factor;
} ga_material_transmission;

typedef struct ga_material_volume {
    float thickness_factor;     /* default 0 */
    float attenuation_distance; /* default +infinity */
    float attenuation_color[3]; /* default 1, 1, 1 */
    const ga_texture_info* thickness_texture;
    uint8_t present, has_thickness_factor, has_attenuation_distance, has_attenuation_color;
} ga_material_volume;

typedef struct ga_material_clearcoat_specular { /* ADOBE_materials_clearcoat_specular */
    float ior, specular_factor;                 /* clearcoatIor (default 1.5), clearcoatSpecularFactor (1) */
    const ga_texture_info* texture;             /* clearcoatSpecularTexture */
    uint8_t present, has_ior, has_specular_factor;
} ga_material_clearcoat_specular;

typedef struct ga_material_clearcoat_tint { /* ADOBE_materials_clearcoat_tint */
    float factor[3];                        /* clearcoatTintFactor, default 1, 1, 1 */
    const ga_texture_info* texture;         /* clearcoatTintTexture */
    uint8_t present, has_factor;
} ga_material_clearcoat_tint;

typedef struct ga_material_extensions {
    ga_material_anisotropy anisotropy;
    ga_material_clearcoat clearcoat;
    ga_material_scalar_extension dispersion, emissive_strength, ior;
    ga_material_iridescence iridescence;
    ga_material_sheen sheen;
    ga_material_specular specular;
    ga_material_transmission transmission;
    ga_material_volume volume;
    ga_material_clearcoat_specular clearcoat_specular;
    ga_material_clearcoat_tint clearcoat_tint;
} ga_material_extensions;

typedef struct ga_material {
    float base_color_factor[4];              /* pbrMetallicRoughness; default 1, 1, 1, 1 */
    float metallic_factor, roughness_factor; /* default 1, 1 */
    float emissive_factor[3];                /* default 0, 0, 0 */
    float alpha_cutoff;                      /* default 0.5 */
    ga_alpha_mode alpha_mode;                /* default OPAQUE */
    uint8_t double_sided;                    /* default 0 */
    uint8_t has_pbr_metallic_roughness;      /* the pbrMetallicRoughness object exists */
    uint8_t has_base_color_factor, has_metallic_factor, has_roughness_factor;
    uint8_t has_emissive_factor, has_alpha_cutoff, has_alpha_mode, has_double_sided;
    const ga_texture_info* base_color_texture;         /* NULL when absent */
    const ga_texture_info* metallic_roughness_texture; /* NULL when absent */
    const ga_texture_info* normal_texture;             /* `scale` in ga_texture_info.scale; NULL when absent */
    const ga_texture_info* occlusion_texture;          /* `strength` in ga_texture_info.scale; NULL when absent */
    const ga_texture_info* emissive_texture;           /* NULL when absent */
    const ga_material_extensions* extensions;          /* NULL when the material uses none of them */
    ga_string name;
} ga_material;

typedef enum ga_camera_type {
    GA_CAMERA_INVALID = 0,
    GA_CAMERA_PERSPECTIVE = 1,
    GA_CAMERA_ORTHOGRAPHIC = 2
} ga_camera_type;

typedef struct ga_camera_perspective {
    float yfov, znear;        /* required (0 when missing, reported) */
    float zfar, aspect_ratio; /* no default: meaningful only when has_zfar / has_aspect_ratio */
    uint8_t present, has_yfov, has_znear, has_zfar, has_aspect_ratio;
} ga_camera_perspective;

typedef struct ga_camera_orthographic {
    float xmag, ymag, znear, zfar; /* all required (0 when missing, reported) */
    uint8_t present, has_xmag, has_ymag, has_znear, has_zfar;
} ga_camera_orthographic;

typedef struct ga_camera {
    ga_camera_type type; /* INVALID when `type` is missing or unknown (reported) */
    ga_camera_perspective perspective;
    ga_camera_orthographic orthographic;
    ga_string name;
} ga_camera;

typedef enum ga_light_type {
    GA_LIGHT_INVALID = 0,
    GA_LIGHT_DIRECTIONAL = 1,
    GA_LIGHT_POINT = 2,
    GA_LIGHT_SPOT = 3
} ga_light_type;

typedef struct ga_light {                     /* KHR_lights_punctual */
    ga_light_type type;                       /* INVALID when missing or unknown (reported) */
    float color[3];                           /* default 1, 1, 1 */
    float intensity;                          /* default 1 */
    float range;                              /* no default (infinite): meaningful only when has_range */
    float inner_cone_angle, outer_cone_angle; /* spot; default 0, pi/4 */
    uint8_t has_color, has_intensity, has_range;
    uint8_t has_spot; /* the `spot` object exists */
    uint8_t has_inner_cone_angle, has_outer_cone_angle;
    ga_string name;
} ga_light;

typedef struct ga_node_extensions { /* per node: KHR_lights_punctual and KHR_node_visibility */
    int32_t light;                  /* KHR_lights_punctual light, -1 when absent */
    uint8_t visible;                /* KHR_node_visibility `visible`, default 1 */
    uint8_t has_visibility;         /* the KHR_node_visibility object exists */
    uint8_t has_visible;            /* `visible` is in the JSON */
    uint8_t reserved_;
} ga_node_extensions;

typedef struct ga_document {
    ga_asset asset;
    int32_t scene; /* default scene, -1 when absent */
    const ga_scene* scenes;
    uint32_t scene_count;
    const ga_node* nodes;
    uint32_t node_count;
    const ga_mesh* meshes;
    uint32_t mesh_count;
    const ga_skin* skins;
    uint32_t skin_count;
    const ga_accessor* accessors;
    uint32_t accessor_count;
    const ga_buffer_view* buffer_views;
    uint32_t buffer_view_count;
    const ga_buffer* buffers;
    uint32_t buffer_count;
    const ga_animation* animations;
    uint32_t animation_count;
    const ga_material* materials;
    uint32_t material_count;
    const ga_camera* cameras;
    uint32_t camera_count;
    const ga_light* lights;
    uint32_t light_count;                      /* KHR_lights_punctual */
    const ga_node_extensions* node_extensions; /* node_count entries; NULL when extensionsUsed has neither
                                             KHR_lights_punctual nor KHR_node_visibility (then no node has a
                                             light and every node is visible) */
    const ga_string* extensions_used;
    uint32_t extensions_used_count;
    const ga_string* extensions_required;
    uint32_t extensions_required_count;
    const uint32_t* node_order; /* node_count node indices, every parent before its children */
    ga_string extras;
    int is_glb;             /* 1 when loaded from a GLB container */
    uint64_t json_bytes;    /* size of the JSON text */
    uint64_t binary_bytes;  /* total bytes of resolved buffers */
    uint32_t warning_count; /* warnings reported while loading */
    uint32_t error_count;   /* errors reported while loading that did not block it
                                             (docs/VALIDATION.md, load policy); 0 for a valid file */
    uint32_t info_count;    /* infos + hints reported while loading */
} ga_document;

/* Load from memory (.gltf JSON or .glb, detected by the magic). `data` must stay valid and unchanged
 * until ga_document_free: GLB BIN chunks are referenced, not copied. `base_dir` is the folder external
 * URIs are resolved against (may be NULL: external URIs then fail with GA_ERROR_IO).
 * `options` may be NULL (defaults). On failure *out_document is NULL and nothing leaks. */
GA_API ga_result ga_load_memory(const ga_load_options* options, const void* data, size_t size, const char* base_dir,
                                ga_document** out_document);

/* Load a .gltf or .glb file; external URIs are resolved against its folder. `options` may be NULL. */
GA_API ga_result ga_load_file(const ga_load_options* options, const char* path, ga_document** out_document);

/* Frees everything the document owns. `document` may be NULL. */
GA_API void ga_document_free(ga_document* document);

/* Runs the semantic (validator-level) checks on a loaded document: animation samplers and channels,
 * skins, nodes, meshes (morph targets, joint and weight data), accessor data. Reports every issue
 * through `diagnostic` (may be NULL) and returns GA_ERROR_INVALID_GLTF / GA_ERROR_INVALID_DATA when
 * an error was found. ga_load_* calls it unless skip_validation is set; there, every issue is reported
 * with its validator severity, but only errors that block loading fail the load (the load policy,
 * ga_diagnostic_blocks_loading; e.g. vertex data or a byteStride on an animation accessor do not).
 * `limits` may be NULL (defaults; only max_diagnostics is used). */
GA_API ga_result ga_validate(const ga_document* document, const ga_limits* limits, ga_diagnostic_fn diagnostic,
                             void* diagnostic_user);

/* 1 when this diagnostic is an error that makes ga_load_* fail, 0 when it is a warning/info/hint or
 * an error that is only reported (the load policy of docs/VALIDATION.md). `diagnostic` may be NULL (0). */
GA_API int ga_diagnostic_blocks_loading(const ga_diagnostic* diagnostic);

/* What a KHR_animation_pointer JSON pointer addresses in the document (docs/POINTER.md). */
typedef enum ga_pointer_status {
    GA_POINTER_RESOLVED = 0,       /* an animatable property with a value: every field is set */
    GA_POINTER_ABSENT = 1,         /* no pointer (empty) */
    GA_POINTER_UNMODELLED = 2,     /* well-formed, into objects or extensions gltfanim does not model: unchecked */
    GA_POINTER_INVALID_SYNTAX = 3, /* not an RFC 6901 JSON pointer */
    GA_POINTER_UNRESOLVED = 4,     /* no such object or no animatable property (`reason`) */
    GA_POINTER_NO_MORPHS = 5,      /* node weights of a node whose mesh has no morph targets */
    GA_POINTER_UNDEFINED = 6       /* an animatable property that is not defined and has no default, or whose
                                      enclosing object is absent (`reason`) */
} ga_pointer_status;

typedef struct ga_pointer_target {
    ga_pointer_status status;
    const char* object;      /* "node", "mesh", "material", "camera", "light", ... ; "" when not known */
    int32_t index;           /* object index, -1 when not known */
    int32_t element;         /* -1: the whole property; k: element k of an array (/nodes/N/weights/k) */
    const char* property;    /* the Object Model template ("/materials/{}/emissiveFactor"); "" when none matched */
    const char* type;        /* "float", "float2", "float3", "float4", "quaternion", "int", "bool", "float[]"; "" */
    uint32_t components;     /* floats per value (an array: its element count; one element: 1) */
    uint32_t interpolations; /* bit (1u << ga_interpolation) per allowed interpolation (int, bool: STEP) */
    const char* reason;      /* UNRESOLVED / UNDEFINED: why, else "" */
} ga_pointer_target;

/* Resolves `pointer` (`length` bytes, need not be NUL-terminated) against the document, as
 * validation and the runtime do. All strings are static. GA_ERROR_INVALID_ARGUMENT when `document` or
 * `out` is NULL (or `pointer` is NULL with length > 0). */
GA_API ga_result ga_document_resolve_pointer(const ga_document* document, const char* pointer, size_t length,
                                             ga_pointer_target* out);
/* "resolved", "absent", "unmodelled", "invalid syntax", "unresolved", "no morph targets", "undefined". */
GA_API const char* ga_pointer_status_name(ga_pointer_status status);

/* ------------------------------------------------------------------------------------------------
 * Accessors
 * ---------------------------------------------------------------------------------------------- */

/* Components per element: SCALAR 1, VEC2 2, VEC3 3, VEC4 4, MAT2 4, MAT3 9, MAT4 16; 0 for NONE. */
GA_API uint32_t ga_accessor_components(ga_accessor_type type);
/* Bytes per component: 1, 2, 4; 0 for NONE. */
GA_API uint32_t ga_component_size(ga_component_type type);
/* "SCALAR", "VEC3", ... and "BYTE", "FLOAT", ...; never NULL. */
GA_API const char* ga_accessor_type_name(ga_accessor_type type);
GA_API const char* ga_component_type_name(ga_component_type type);
GA_API const char* ga_path_name(ga_path path);
GA_API const char* ga_interpolation_name(ga_interpolation interpolation);

/* Decodes one component per the spec: floats as-is, normalized integers per the spec table
 * (signed: max(c / 127, -1), max(c / 32767, -1); unsigned: c / 255, c / 65535), other integers as
 * their numeric value. */
GA_API float ga_decode_component(const void* component, ga_component_type type, int normalized);

/* Reads element `index` of `accessor` (sparse applied) into out[0 .. components-1] as floats.
 * `out_count` must be >= ga_accessor_components. Bounds were checked at load; returns
 * GA_ERROR_INVALID_ARGUMENT for an index >= count. */
GA_API ga_result ga_accessor_read_float(const ga_document* document, uint32_t accessor, uint32_t index, float* out,
                                        size_t out_count);

/* Unpacks every element as floats (count * components values, sparse applied).
 * Pass out = NULL to get the required float count in *out_count. Otherwise *out_count is the
 * capacity in floats on entry and the number written on return (GA_ERROR_BUFFER_TOO_SMALL if short). */
GA_API ga_result ga_accessor_unpack_floats(const ga_document* document, uint32_t accessor, float* out,
                                           size_t* out_count);

/* Byte size of element data (with matrix column padding) for an accessor's type/component type. */
GA_API uint32_t ga_accessor_element_size(const ga_accessor* accessor);

/* ------------------------------------------------------------------------------------------------
 * Runtime: rig (hierarchy + rest pose) and clips, both immutable and shareable between threads.
 * ---------------------------------------------------------------------------------------------- */

typedef struct ga_rig ga_rig;
typedef struct ga_clip ga_clip;

/* The instruction set of a rig's inner loops (ga_sample's batches, ga_pose_world). Every path gives
 * the same bits; forcing one is for benchmarks and for comparing paths. */
typedef enum ga_kernel_path {
    GA_KERNEL_PATH_AUTO = 0,   /* the best this build and CPU run */
    GA_KERNEL_PATH_SCALAR = 1, /* portable C (the only path with GA_NO_SIMD or off x86-64) */
    GA_KERNEL_PATH_SSE2 = 2,
    GA_KERNEL_PATH_AVX2 = 3,
    GA_KERNEL_PATH_AVX512 = 4 /* AVX-512 F and VL */
} ga_kernel_path;

typedef struct ga_runtime_options {
    ga_allocator allocator;      /* default: malloc/free */
    ga_diagnostic_fn diagnostic; /* notes about ignored channels etc. (default: none) */
    void* diagnostic_user;       /* (default: NULL) */
    uint64_t max_bytes;          /* default: 0 = max_memory_ratio x (the document's JSON + binary
                                      bytes) + 1 MiB: the most the data decoded from accessors may take
                                      in ga_rig_create (inverse bind matrices, rest weights) and
                                      ga_raw_clip_create / ga_clip_create (key times and values), checked
                                      before allocating: GA_ERROR_LIMIT_EXCEEDED with a LIMIT_MEMORY
                                      diagnostic at the accessor. When set, it also bounds the clip
                                      ga_clip_create_from_raw allocates (its input is in memory already). */
    uint64_t max_memory_ratio;   /* default: 8, as ga_limits.max_memory_ratio (used when max_bytes is 0) */
    uint32_t kernel_path;        /* ga_kernel_path of ga_rig_create (default: GA_KERNEL_PATH_AUTO); one the
                                    * build or CPU lacks fails with GA_ERROR_UNSUPPORTED. Clips use their rig's. */
    uint32_t clip_keys;            /* ga_clip_keys of ga_clip_create / ga_clip_create_from_raw
                                    * (default: GA_CLIP_KEYS_FLOAT); another value: GA_ERROR_INVALID_ARGUMENT */
} ga_runtime_options;

/* How a runtime clip keeps its key values in memory (ga_runtime_options.clip_keys). */
typedef enum ga_clip_keys {
    GA_CLIP_KEYS_FLOAT = 0,   /* the keys as float32, sampled exactly per glTF Appendix C */
    GA_CLIP_KEYS_COMPACT = 1  /* LINEAR and STEP translations, rotations and scales quantized and sampled
                                 without expanding them, 6 bytes per key: rotations in smallest-three
                                 form (15 bits per component, normalized first; within 1.5e-4 rad of the
                                 key), translations and scales 16 bits per component over the track's
                                 range (within range / 65534 / 2 per component, plus float rounding).
                                 Weights, CUBICSPLINE and pointer-property tracks stay float. A compact
                                 track with a NaN or infinite value fails the clip with
                                 GA_ERROR_INVALID_DATA (COMPACT_KEY_NOT_FINITE). */
} ga_clip_keys;

/* Builds the rig of every node of the document: slots in level order (every root, then their
 * children, and so on; parents always first), rest pose (static TRS, a static matrix decomposed),
 * morph weight layout. `options` may be NULL. */
GA_API ga_result ga_rig_create(const ga_document* document, const ga_runtime_options* options, ga_rig** out_rig);
GA_API void ga_rig_free(ga_rig* rig); /* rig may be NULL */

GA_API uint32_t ga_rig_node_count(const ga_rig* rig);
/* parents[slot] = parent slot or -1; parent slot < slot always. Array of ga_rig_node_count entries. */
GA_API const int32_t* ga_rig_parents(const ga_rig* rig);
/* glTF node index of a slot / slot of a glTF node index; -1 when out of range. */
GA_API int32_t ga_rig_slot_node(const ga_rig* rig, uint32_t slot);
GA_API int32_t ga_rig_node_slot(const ga_rig* rig, uint32_t node);
/* Morph weights of a slot live at pose.weights[offset .. offset + count - 1]; count 0 = none. */
GA_API uint32_t ga_rig_weights_offset(const ga_rig* rig, uint32_t slot);
GA_API uint32_t ga_rig_weights_count(const ga_rig* rig, uint32_t slot);
GA_API uint32_t ga_rig_total_weights(const ga_rig* rig);
/* The rig's kernel path as text: "scalar", "sse2", "avx2" or "avx512" (static storage; "" for NULL). */
GA_API const char* ga_rig_kernel_path(const ga_rig* rig);

/* First index of `name` (byte-exact; "" finds the first one without a name) among the document's
 * animations / nodes; -1 if none or when an argument is NULL. */
GA_API int32_t ga_document_find_animation(const ga_document* document, const char* name);
GA_API int32_t ga_document_find_node(const ga_document* document, const char* name);

/* A pose is a table of float banks; a track writes `width` floats at `offset` of one bank. */
typedef enum ga_bank {
    GA_BANK_TRANSLATION = 0, /* 3 floats per slot */
    GA_BANK_ROTATION = 1,    /* 4 floats per slot, x y z w */
    GA_BANK_SCALE = 2,       /* 3 floats per slot */
    GA_BANK_WEIGHTS = 3,     /* ga_rig_total_weights floats (ga_rig_weights_offset per slot) */
    GA_BANK_PROPERTY = 4,    /* KHR_animation_pointer properties other than node TRS and weights
                                 (ga_rig_property), in order of first appearance */
    GA_BANK_COUNT = 5
} ga_bank;

/* Floats in `bank` of a pose of this rig (0 for an unknown bank or a NULL rig). */
GA_API uint32_t ga_rig_bank_floats(const ga_rig* rig, ga_bank bank);

/* A pose: local TRS per slot (structure of arrays), morph weights and property values, one array per
 * bank. The caller owns the memory. */
typedef struct ga_pose {
    float* translations; /* bank GA_BANK_TRANSLATION: 3 * node_count */
    float* rotations;    /* bank GA_BANK_ROTATION: 4 * node_count, x y z w, unit length after
                              ga_sample / ga_pose_reset */
    float* scales;       /* bank GA_BANK_SCALE: 3 * node_count */
    float* weights;      /* bank GA_BANK_WEIGHTS: ga_rig_total_weights floats (NULL when that is 0) */
    float* properties;   /* bank GA_BANK_PROPERTY (NULL when empty) */
} ga_pose;

/* The array of `bank` (NULL for an empty or unknown bank). */
GA_API float* ga_pose_bank(const ga_pose* pose, ga_bank bank);

/* Bytes needed by ga_pose_init for this rig. */
GA_API size_t ga_pose_bytes(const ga_rig* rig);
/* Lays a pose out in caller memory (>= ga_pose_bytes, 16-byte aligned) and sets it to the rest pose. */
GA_API ga_result ga_pose_init(const ga_rig* rig, void* memory, size_t bytes, ga_pose* out_pose);
/* Writes the rest pose (static node values; weights: node.weights, else mesh.weights, else 0). */
GA_API void ga_pose_reset(const ga_rig* rig, ga_pose* pose);
/* ga_pose_bytes from `allocator` (may be NULL: malloc/free) + ga_pose_init, in one call. On failure
 * *out_pose is all NULL. Free with ga_pose_destroy and the same allocator. */
GA_API ga_result ga_pose_create(const ga_rig* rig, const ga_allocator* allocator, ga_pose* out_pose);
/* Frees a pose of ga_pose_create and zeroes it. `pose` may be NULL or zeroed. */
GA_API void ga_pose_destroy(const ga_allocator* allocator, ga_pose* pose);
/* Copies every bank of `from` to `to` (poses of the same rig). */
GA_API void ga_pose_copy(const ga_rig* rig, const ga_pose* from, ga_pose* to);

/* KHR_animation_pointer properties. ga_rig_create gives every distinct pointer that a channel of any
 * animation targets, and that resolves to an animatable glTF Object Model property, one property:
 * where its value lives in the pose. Pointers to a node's translation, rotation, scale and weights
 * (also one weight: /nodes/N/weights/K) address the node banks, the floats classic channels write, so
 * both give the same bits; every other property has `width` floats of GA_BANK_PROPERTY, set to its
 * value in the document (or its default) by ga_pose_reset. */
typedef enum ga_property_type {
    GA_PROPERTY_FLOAT = 1,
    GA_PROPERTY_FLOAT2 = 2,
    GA_PROPERTY_FLOAT3 = 3,
    GA_PROPERTY_FLOAT4 = 4,     /* interpolated per component (baseColorFactor) */
    GA_PROPERTY_QUATERNION = 5, /* x y z w, slerped and renormalized: /nodes/N/rotation */
    GA_PROPERTY_INT = 6,        /* the integer as a float; STEP only */
    GA_PROPERTY_BOOL = 7,       /* 0 or 1; STEP only */
    GA_PROPERTY_FLOAT_ARRAY = 8 /* one float per element: /nodes/N/weights (per morph target) */
} ga_property_type;

typedef struct ga_property_info {
    const char* pointer;   /* the JSON pointer, NUL-terminated, owned by the rig */
    size_t pointer_length; /* bytes, without the NUL */
    uint32_t type;         /* ga_property_type */
    uint32_t kind;         /* ga_value_kind: how it interpolates and blends */
    uint32_t bank;         /* ga_bank */
    uint32_t offset;       /* first float in the bank */
    uint32_t width;        /* floats: 1..4, or the element count of a FLOAT_ARRAY */
    int32_t slot;          /* rig slot of the node for node properties, -1 for others */
} ga_property_info;

/* Properties of the rig (0 for NULL). */
GA_API uint32_t ga_rig_property_count(const ga_rig* rig);
/* Describes property `property` (< ga_rig_property_count); GA_ERROR_INVALID_ARGUMENT otherwise. */
GA_API ga_result ga_rig_property(const ga_rig* rig, uint32_t property, ga_property_info* out);
/* Index of the property with exactly this pointer text (NUL-terminated), -1 if none or NULL. */
GA_API int32_t ga_rig_find_property(const ga_rig* rig, const char* pointer);
/* Copies the `width` floats of a property from a pose of the rig to out[0 .. width - 1].
 * GA_ERROR_BUFFER_TOO_SMALL (nothing written) when capacity < width. */
GA_API ga_result ga_pose_property(const ga_rig* rig, const ga_pose* pose, uint32_t property, float* out,
                                  uint32_t capacity);

/* ------------------------------------------------------------------------------------------------
 * Raw clips: the decoded keys of one animation, plain data that callers may read, edit or build
 * themselves; ga_clip_create_from_raw turns one into a runtime clip.
 * ---------------------------------------------------------------------------------------------- */

typedef struct ga_raw_track {
    uint32_t channel;               /* channel index in the document animation */
    int32_t node;                   /* target node; -1 for targets that are not a node's property */
    ga_path path;                   /* GA_PATH_TRANSLATION / ROTATION / SCALE / WEIGHTS of `node`, or
                                         GA_PATH_POINTER: the property `pointer` (ga_rig_find_property) */
    ga_interpolation interpolation; /* LINEAR, STEP or CUBICSPLINE (int and bool properties: STEP) */
    uint32_t key_count;             /* >= 1 (>= 2 for CUBICSPLINE) */
    uint32_t components;            /* floats per value: 3 (T, S), 4 (R), the morph target count (W);
                                         a property's width (ga_property_info.width) */
    ga_string pointer;              /* the KHR_animation_pointer text of the channel ("" for classic
                                         channels). A pointer to a node's whole translation, rotation,
                                         scale or weights gives a classic track (node and path set, the
                                         pointer kept); others give GA_PATH_POINTER tracks */
    float* times;                   /* key_count seconds, finite, strictly increasing */
    float* values;                  /* key_count * components floats (CUBICSPLINE: 3 * key_count *
                                         components, per key in-tangent, value, out-tangent); normalized
                                         integers decoded, sparse applied; plain integers as the equal
                                         float; bool properties 0 or 1 (any value but 0 is 1) */
} ga_raw_track;

typedef struct ga_raw_clip {
    ga_string name; /* the animation's name; always a valid NUL-terminated string */
    float duration; /* the clip length: the largest last key time (or input accessor
                                         max, when larger) over the tracks; 0 without tracks */
    uint32_t track_count;
    ga_raw_track* tracks; /* track_count entries, in channel order */
} ga_raw_clip;

/* Decodes the usable channels of document animation `animation` into one allocation (`options`
 * may be NULL). KHR_animation_pointer channels whose pointer resolves to an animatable property are
 * decoded too. Channels without a target, with an unknown path, unreadable or
 * inconsistent data, or overridden by a later channel with the same target are left out and
 * reported, as ga_clip_create does. GA_ERROR_LIMIT_EXCEEDED (before allocating) when the decoded
 * keys exceed options->max_bytes (default: the document's memory budget). */
GA_API ga_result ga_raw_clip_create(const ga_document* document, uint32_t animation, const ga_runtime_options* options,
                                    ga_raw_clip** out_raw);
/* A deep copy of any raw clip (also one the caller built) in one allocation, to edit. */
GA_API ga_result ga_raw_clip_copy(const ga_raw_clip* raw, const ga_runtime_options* options, ga_raw_clip** out_raw);
/* Frees a raw clip from ga_raw_clip_create / ga_raw_clip_copy (only those). `raw` may be NULL. */
GA_API void ga_raw_clip_free(ga_raw_clip* raw);

/* Builds the runtime clip of `raw` for `rig` (the raw clip may be freed afterwards). Every track is
 * checked against the rig (node, path, interpolation, component count, key count, times finite and
 * strictly increasing; a GA_PATH_POINTER track's pointer must be a property of the rig,
 * ga_rig_find_property, with its width); a track that fails is left out and reported, and of two
 * tracks with overlapping targets the later one wins. Duration: the larger of raw->duration and
 * every last key time. */
GA_API ga_result ga_clip_create_from_raw(const ga_rig* rig, const ga_raw_clip* raw, const ga_runtime_options* options,
                                         ga_clip** out_clip);

/* Builds the runtime clip of document animation `animation` for `rig`: per-track key times and
 * values decoded once. Channels without a node or with an unknown path are ignored (reported).
 * Same as ga_raw_clip_create + ga_clip_create_from_raw + ga_raw_clip_free. */
GA_API ga_result ga_clip_create(const ga_document* document, const ga_rig* rig, uint32_t animation,
                                const ga_runtime_options* options, ga_clip** out_clip);
GA_API void ga_clip_free(ga_clip* clip); /* clip may be NULL */
/* Largest input max over the clip's channels (0 for a clip without channels). */
GA_API float ga_clip_duration(const ga_clip* clip);
GA_API uint32_t ga_clip_track_count(const ga_clip* clip);
GA_API const ga_rig* ga_clip_rig(const ga_clip* clip);

/* Memory of a clip's keys, per pose bank (ga_bank: translation, rotation, scale, weights, property).
 * Bytes per key of a bank: value_bytes / keys. */
typedef struct ga_clip_memory {
    uint32_t clip_keys;                    /* ga_clip_keys the clip was built with */
    uint64_t total_bytes;                  /* the clip's one allocation */
    uint64_t time_bytes;                   /* key times (one array per set of equal times) */
    uint64_t range_bytes;                  /* compact clips: the translations' and scales' ranges */
    uint64_t keys[GA_BANK_COUNT];          /* keys of the tracks writing each bank (sum over tracks) */
    uint64_t value_bytes[GA_BANK_COUNT];   /* bytes of those keys' values (CUBICSPLINE with tangents) */
    uint64_t compact_keys[GA_BANK_COUNT];  /* how many of those keys are quantized (6 bytes each) */
} ga_clip_memory;

/* Fills *out. GA_ERROR_INVALID_ARGUMENT when clip or out is NULL. */
GA_API ga_result ga_clip_memory_get(const ga_clip* clip, ga_clip_memory* out);

/* How a target's values combine (for mixing). */
typedef enum ga_value_kind {
    GA_VALUE_VECTOR = 0,     /* width floats, blended per component (translation, scale, weights) */
    GA_VALUE_QUATERNION = 1, /* 4 floats x y z w, blended by slerp, renormalized */
    GA_VALUE_DISCRETE = 2    /* int / bool properties: never interpolated (STEP) */
} ga_value_kind;

/* What one track of a clip writes: `width` floats at `offset` of pose bank `bank`. */
typedef struct ga_clip_target {
    uint32_t bank;    /* ga_bank */
    uint32_t offset;  /* first float in the bank */
    uint32_t width;   /* floats */
    uint32_t kind;    /* ga_value_kind */
    int32_t slot;     /* rig slot of the node (also for node properties such as visibility),
                                 -1 for other targets */
    uint32_t channel; /* channel index in the animation (ga_raw_track.channel) */
} ga_clip_target;

/* The targets of the clip, one per track, in channel order; no two overlap. */
GA_API uint32_t ga_clip_target_count(const ga_clip* clip);         /* == ga_clip_track_count */
GA_API const ga_clip_target* ga_clip_targets(const ga_clip* clip); /* NULL when there are none */

/* Samples the clip at `time` (seconds, clamped to [0, duration]; NaN is treated as 0) into `pose`:
 * every slot is written: animated tracks from the clip, everything else from the rest pose.
 * `cursor` may be NULL (binary search), or an array of ga_clip_track_count uint32_t, zeroed before
 * first use, kept per playing instance: sequential playback then finds keys in amortized O(1).
 * Rotations are renormalized. No allocation, thread-safe for distinct poses/cursors. */
GA_API void ga_sample(const ga_clip* clip, float time, uint32_t* cursor, ga_pose* pose);

/* ga_sample_ex flags. */
enum {
    GA_SAMPLE_TARGETS_ONLY = 1 /* write only the clip's targets (ga_clip_targets); leave every
                                    other float of the pose as it is (no rest pose fill) */
};
/* ga_sample with `flags` (0 = ga_sample). */
GA_API void ga_sample_ex(const ga_clip* clip, float time, uint32_t* cursor, uint32_t flags, ga_pose* pose);

/* World matrices: out[16 * slot] = world(parent) * T * R * S, one forward pass. `out` holds
 * 16 * ga_rig_node_count floats (64-byte alignment is fastest: one cache line per matrix). The
 * quaternion is renormalized before building the matrix. Runs on the rig's kernel path (by default
 * AVX-512, AVX2 or SSE2, the best the CPU has); every path gives the same bits. */
GA_API void ga_pose_world(const ga_rig* rig, const ga_pose* pose, float* out);

/* N instances of one clip for ga_sample_world_batch. Instance i samples times[i] into poses[i] (with
 * the cursor array cursors + i * ga_clip_track_count(clip) when cursors is not NULL) and, when worlds
 * is not NULL, writes its ga_pose_world matrices to worlds + i * world_stride. Zero-initialised
 * fields are the defaults. */
typedef struct ga_sample_batch {
    const ga_clip* clip; /* required */
    uint32_t count;      /* instances */
    uint32_t flags;      /* ga_sample_ex flags (default 0) */
    const float* times;  /* count times in seconds (required) */
    uint32_t* cursors;   /* default NULL: binary search; else count * ga_clip_track_count(clip) entries,
                             zeroed before first use and kept between calls */
    ga_pose* poses;      /* count poses of the clip's rig (required) */
    float* worlds;       /* default NULL: sample only; else count blocks of world_stride floats */
    size_t world_stride; /* floats from one instance's matrices to the next (default 0: 16 * node count) */
} ga_sample_batch;

/* Samples and composes instances [first, end) of `batch` (end is clamped to count): per instance the
 * bits of ga_sample_ex(clip, times[i], cursor, flags, &poses[i]) followed by ga_pose_world. The library
 * starts no threads: split [0, count) into disjoint ranges and call this from the caller's threads
 * (examples/threads.c). No allocation. GA_ERROR_INVALID_ARGUMENT when batch, clip, times or poses is
 * NULL, or world_stride is below 16 * node count; nothing is written then. */
GA_API ga_result ga_sample_world_batch(const ga_sample_batch* batch, uint32_t first, uint32_t end);

/* Local matrix of one slot (T * R * S) into out[16]. */
GA_API void ga_pose_local_matrix(const ga_pose* pose, uint32_t slot, float* out);

/* Joint matrices of document skin `skin`: out[16 * j] = world(joint j) * inverseBind(j) (identity
 * when the skin has none). When mesh_node >= 0, each is premultiplied by inverse(world(mesh_node)).
 * `world` is ga_pose_world output. `out` holds 16 * joint_count floats. */
GA_API ga_result ga_skin_joint_matrices(const ga_rig* rig, uint32_t skin, const float* world, int32_t mesh_node,
                                        float* out);
GA_API uint32_t ga_rig_skin_count(const ga_rig* rig);
GA_API uint32_t ga_rig_skin_joint_count(const ga_rig* rig, uint32_t skin);

/* Double-precision reference of ga_pose_world: the pose's float values composed in double,
 * out[16 * slot] = world(parent) * T * R * S. `out` holds 16 * ga_rig_node_count doubles. Scalar,
 * about 4x the time of the float pass; meant for tools and checks, not per frame. The float pass stays
 * within 16 * 2^-24 * depth * extent of it per entry (docs/SAMPLE_FORMAT.md, "Precision"). */
GA_API void ga_pose_world_f64(const ga_rig* rig, const ga_pose* pose, double* out);
/* Joint matrices in double, as ga_skin_joint_matrices: out[16 * j] = world(joint j) * inverseBind(j),
 * premultiplied by inverse(world(mesh_node)) when mesh_node >= 0. `world` is ga_pose_world_f64
 * output; `out` holds 16 * joint_count doubles. */
GA_API ga_result ga_skin_joint_matrices_f64(const ga_rig* rig, uint32_t skin, const double* world, int32_t mesh_node,
                                            double* out);

/* Double-precision reference sampling (tools and checks, not per frame): the keys of a raw clip
 * (floats) interpolated in double, then composed in double, as a spec reference implementation does.
 * A double pose has the banks of ga_pose (ga_rig_bank_floats doubles each). */
typedef struct ga_pose_f64 {
    double* translations; /* 3 * node_count */
    double* rotations;    /* 4 * node_count, x y z w, unit length */
    double* scales;       /* 3 * node_count */
    double* weights;      /* ga_rig_total_weights (NULL when 0) */
    double* properties;   /* GA_BANK_PROPERTY floats of the rig (NULL when empty) */
    uint32_t* weight_owners; /* scratch of ga_sample_raw_f64: ga_rig_total_weights entries (NULL when 0) */
} ga_pose_f64;

/* Allocates a double pose from `allocator` (may be NULL: malloc/free) set to the rest pose. On failure
 * *out_pose is all NULL. Free with ga_pose_f64_destroy and the same allocator. */
GA_API ga_result ga_pose_f64_create(const ga_rig* rig, const ga_allocator* allocator, ga_pose_f64* out_pose);
/* Frees a pose of ga_pose_f64_create and zeroes it. `pose` may be NULL or zeroed. */
GA_API void ga_pose_f64_destroy(const ga_allocator* allocator, ga_pose_f64* pose);
/* The rest pose (the float rest values of ga_pose_reset, widened exactly). */
GA_API void ga_pose_f64_reset(const ga_rig* rig, ga_pose_f64* pose);
/* ga_sample of the clip ga_clip_create_from_raw(rig, raw) would build, in double: rest pose, then every
 * track that clip keeps (the same checks; of overlapping tracks the later one) evaluated at `time`
 * (clamped to [0, duration], NaN as 0) with u = (time - t_k) / (t_k+1 - t_k), lerp, slerp (short path,
 * libm weights) and Hermite in double; rotations renormalized. Key times must be finite and strictly
 * increasing, as ga_raw_clip_create makes them (they are not checked per call; other times give
 * unspecified values, never a fault). A binary search per track, no allocation. `pose` is from
 * ga_pose_f64_create for this rig. GA_ERROR_INVALID_ARGUMENT for a NULL argument. */
GA_API ga_result ga_sample_raw_f64(const ga_rig* rig, const ga_raw_clip* raw, double time, ga_pose_f64* pose);
/* ga_pose_world_f64 of a double pose: out[16 * slot] = world(parent) * T * R * S, all in double. */
GA_API void ga_pose_f64_world(const ga_rig* rig, const ga_pose_f64* pose, double* out);

/* ---- gltfanim-writer (section owned by src/writer.c) ---- */

/* ------------------------------------------------------------------------------------------------
 * Writer: builds a small glTF 2.0 asset (named nodes with TRS, hierarchy, scenes, node animations)
 * and writes it as GLB. Every ga_writer_add_* call checks its arguments and copies what it needs,
 * so the caller's arrays may be reused at once and a successful write is a valid glTF 2.0 asset.
 * Indices are handed out in call order from 0 and are the indices in the written arrays.
 * Not thread-safe for one writer; distinct writers are independent.
 * ---------------------------------------------------------------------------------------------- */

typedef struct ga_writer ga_writer;

/* Creates an empty writer. `allocator` may be NULL (malloc/free); it is used for everything,
 * including the memory returned by ga_writer_write_glb_memory. */
GA_API ga_result ga_writer_create(const ga_allocator* allocator, ga_writer** out_writer);
GA_API void ga_writer_free(ga_writer* writer); /* writer may be NULL */

/* Adds a node. `name` may be NULL (no name), else valid UTF-8. `translation`, `rotation` (x, y, z, w,
 * unit length within 1e-3) and `scale` may be NULL (not written: the defaults). Values must be
 * finite. `out_node` may be NULL. */
GA_API ga_result ga_writer_add_node(ga_writer* writer, const char* name, const float translation[3],
                                    const float rotation[4], const float scale[3], uint32_t* out_node);

/* Makes `child` the next child of `parent`. GA_ERROR_INVALID_ARGUMENT when an index is out of range
 * or `child` already has a parent, is a scene root, or is `parent` or one of its ancestors. */
GA_API ga_result ga_writer_add_child(ga_writer* writer, uint32_t parent, uint32_t child);

/* Adds a scene of `root_count` distinct root nodes (nodes without a parent; `roots` may be NULL when
 * root_count is 0). `name` may be NULL. The first scene is the default one unless
 * ga_writer_set_default_scene picks another. `out_scene` may be NULL. */
GA_API ga_result ga_writer_add_scene(ga_writer* writer, const char* name, const uint32_t* roots, uint32_t root_count,
                                     uint32_t* out_scene);
GA_API ga_result ga_writer_set_default_scene(ga_writer* writer, uint32_t scene);

/* Adds an animation without channels; it needs at least one before writing (else the write fails
 * with GA_ERROR_INVALID_GLTF). `name` may be NULL. `out_animation` may be NULL. */
GA_API ga_result ga_writer_add_animation(ga_writer* writer, const char* name, uint32_t* out_animation);

/* One channel with its sampler. Zero-initialise it and set the fields: zero means the first enum
 * value (translation, LINEAR) and float storage. */
typedef struct ga_writer_channel {
    uint32_t node; /* target node */
    ga_path path;  /* GA_PATH_TRANSLATION, GA_PATH_ROTATION or GA_PATH_SCALE */
    ga_interpolation interpolation;
    const float* times;               /* key_count seconds: finite, >= 0, strictly increasing */
    uint32_t key_count;               /* >= 1 (>= 2 for CUBICSPLINE) */
    const float* values;              /* key_count elements of 3 (T, S) or 4 (R: x y z w, unit
                                        * length within 1e-3) floats; CUBICSPLINE: 3 * key_count
                                        * elements, per key in-tangent, value, out-tangent. Finite. */
    ga_component_type component_type; /* storage: GA_COMPONENT_FLOAT (NONE = FLOAT); rotations also
                                        * normalized GA_COMPONENT_BYTE / SHORT (values in [-1, 1])
                                        * or UNSIGNED_BYTE / UNSIGNED_SHORT (values in [0, 1]) */
} ga_writer_channel;

/* Adds a channel to `animation`: an input accessor (with min/max) for the times, shared with earlier
 * channels whose times are identical, and an output accessor for the values, each in its own
 * 4-byte aligned bufferView of the GLB BIN buffer. Normalized integers are rounded to nearest; a
 * rotation keeps the rounding closest to unit length. GA_ERROR_INVALID_ARGUMENT for bad values or
 * a (node, path) target the animation already has; GA_ERROR_UNSUPPORTED for weights and pointer
 * paths (the writer has no meshes yet). `out_channel` (index within the animation) may be NULL. */
GA_API ga_result ga_writer_add_channel(ga_writer* writer, uint32_t animation, const ga_writer_channel* channel,
                                       uint32_t* out_channel);

/* Receives the GLB in order, in pieces. Return GA_SUCCESS to go on; any other result stops the
 * write and is returned by ga_writer_write_glb_to. */
typedef ga_result (*ga_write_fn)(void* user, const void* data, size_t size);

/* Writes the GLB (asset.version "2.0", generator "gltfanim X.Y.Z"; JSON chunk padded with spaces,
 * BIN chunk with zeros) through `write`. GA_ERROR_LIMIT_EXCEEDED when it would exceed 4 GiB. */
GA_API ga_result ga_writer_write_glb_to(const ga_writer* writer, ga_write_fn write, void* user);

/* Writes the GLB into memory from the writer's allocator: free it with ga_writer_free_memory. */
GA_API ga_result ga_writer_write_glb_memory(const ga_writer* writer, void** out_data, size_t* out_size);

/* Frees memory from ga_writer_write_glb_memory. `allocator` is the one given to ga_writer_create
 * (may be NULL); `data` may be NULL. The writer itself may already be freed. */
GA_API void ga_writer_free_memory(const ga_allocator* allocator, void* data);

/* Writes the GLB to `path` atomically: into "path.tmp.XXXXXX" (mkstemp) in the same folder, flushed
 * and fsync'ed, then renamed over `path`. On failure (GA_ERROR_IO) the temporary file is removed and
 * an existing `path` is untouched. A new file gets mode 0644, a replaced one keeps its mode.
 * GA_ERROR_UNSUPPORTED on platforms without POSIX files (use ga_writer_write_glb_to). */
GA_API ga_result ga_writer_write_glb(const ga_writer* writer, const char* path);

/* Writes size bytes to `path` with the same atomic procedure (for any file: SVG, JSON reports...).
 * `data` may be NULL when size is 0. GA_ERROR_UNSUPPORTED without POSIX files. Public because the
 * library holds the project's one implementation of the procedure (its platform layer), which the
 * CLI and callers' tools need for their non-GLB outputs as well. */
GA_API ga_result ga_write_file_atomic(const char* path, const void* data, size_t size);

/* ---- gltfanim-mixer (section owned by src/runtime/mixer.c) ---- */

/* ------------------------------------------------------------------------------------------------
 * Mixer: plays actions (a clip plus its playback state) and blends them into one pose with the
 * semantics of three.js r187's AnimationMixer / AnimationAction / PropertyMixer (docs/PLAYBACK.md).
 * Per property, normal actions accumulate in activation order (a running weighted slerp / lerp);
 * a weight sum below 1 is filled with the property's original value; additive actions are applied
 * on top; a property no active action uses any more gets its original value back.
 * Setup (ga_mixer_create, ga_mixer_add_action) allocates; ga_mixer_update and every ga_action_*
 * call allocate nothing. A mixer is not thread-safe, but distinct mixers may update concurrently on
 * shared (const) rigs and clips. Actions are numbered 0, 1, ... in ga_mixer_add_action order; an
 * out-of-range action index makes the ga_action_* calls do nothing (getters return 0).
 * Times are seconds in double precision; fade and warp interpolants are float32 as in three.js.
 * ---------------------------------------------------------------------------------------------- */

typedef struct ga_mixer ga_mixer;

typedef enum ga_loop_mode {
    GA_LOOP_REPEAT = 0,  /* three.js LoopRepeat (the default) */
    GA_LOOP_ONCE = 1,    /* LoopOnce */
    GA_LOOP_PINGPONG = 2 /* LoopPingPong */
} ga_loop_mode;

typedef enum ga_blend_mode {
    GA_BLEND_NORMAL = 0,       /* NormalAnimationBlendMode */
    GA_BLEND_ADDITIVE = 1,     /* AdditiveAnimationBlendMode on the clip made additive against reference_time
                              (the difference is taken after sampling: exact for STEP and LINEAR
                              channels and CUBICSPLINE vectors) */
    GA_BLEND_ADDITIVE_CLIP = 2 /* AdditiveAnimationBlendMode on a clip that already holds differences
                              (ga_raw_clip_make_additive): three.js's makeClipAdditive exactly */
} ga_blend_mode;

/* Repetitions value meaning "loop forever" (three.js: Infinity, the default). */
#define GA_REPEAT_FOREVER 0xFFFFFFFFu

typedef struct ga_mixer_options {
    ga_allocator allocator; /* default: malloc/free */
    uint32_t max_actions;   /* default: 16 */
    uint32_t max_events;    /* events kept per update; default: 64 (more are counted, not kept) */
} ga_mixer_options;

typedef struct ga_action_desc {
    const ga_clip* clip;  /* required, built for the mixer's rig; must outlive the mixer */
    ga_blend_mode blend;  /* default: GA_BLEND_NORMAL */
    float reference_time; /* GA_BLEND_ADDITIVE: clip time of the subtracted reference pose (default 0) */
    const float* mask;    /* may be NULL (every slot 1): ga_rig_node_count weights in [0, 1] per rig
                                slot, copied; tracks of slots with weight 0 are not bound at all (as a
                                three.js clip without those tracks), others blend with weight * mask;
                                targets of no node (GA_BANK_PROPERTY values) always use 1 */
} ga_action_desc;

typedef enum ga_mixer_event_type {
    GA_MIXER_EVENT_LOOP = 0,    /* three.js "loop": loop_delta = floor(time / duration) (can be 2 or -1) */
    GA_MIXER_EVENT_FINISHED = 1 /* "finished": direction 1 or -1 */
} ga_mixer_event_type;

typedef struct ga_mixer_event {
    uint32_t type;      /* ga_mixer_event_type */
    uint32_t action;    /* action index */
    int32_t loop_delta; /* LOOP only, else 0 */
    int32_t direction;  /* FINISHED only, else 0 */
} ga_mixer_event;

/* Creates a mixer for `rig` (which must outlive it). Its pose starts at the rest pose. `options` may
 * be NULL (defaults). */
GA_API ga_result ga_mixer_create(const ga_rig* rig, const ga_mixer_options* options, ga_mixer** out_mixer);
GA_API void ga_mixer_free(ga_mixer* mixer); /* mixer may be NULL */

/* Adds an inactive action (three.js mixer.clipAction on a clone of the clip): weight 1, time scale 1,
 * repeat forever, time 0. Additive actions sample their reference pose once here.
 * GA_ERROR_LIMIT_EXCEEDED past max_actions. `out_action` may be NULL. */
GA_API ga_result ga_mixer_add_action(ga_mixer* mixer, const ga_action_desc* desc, uint32_t* out_action);
GA_API uint32_t ga_mixer_action_count(const ga_mixer* mixer);

/* Advances the mixer by delta * time scale seconds (three.js mixer.update), updates every active
 * action in activation order, dispatches events and writes the blended pose. Allocation-free. */
GA_API void ga_mixer_update(ga_mixer* mixer, double delta);
/* The blended pose, valid until the next update; feed it to ga_pose_world. Never NULL for a mixer. */
GA_API const ga_pose* ga_mixer_pose(const ga_mixer* mixer);
/* Events of the last update in dispatch order (*out_count of them; out_count may be NULL);
 * *out_dropped (may be NULL) counts those beyond max_events. */
GA_API const ga_mixer_event* ga_mixer_events(const ga_mixer* mixer, uint32_t* out_count, uint32_t* out_dropped);
GA_API double ga_mixer_time(const ga_mixer* mixer);
GA_API double ga_mixer_time_scale(const ga_mixer* mixer);
GA_API void ga_mixer_set_time_scale(ga_mixer* mixer, double time_scale); /* mixer.timeScale */

/* Playback control, as the three.js AnimationAction methods of the same names. */
GA_API void ga_action_play(ga_mixer* mixer, uint32_t action);  /* activate (appended to the blend order) */
GA_API void ga_action_stop(ga_mixer* mixer, uint32_t action);  /* deactivate + reset */
GA_API void ga_action_reset(ga_mixer* mixer, uint32_t action); /* enabled, unpaused, time 0, no fades/warps */
GA_API void ga_action_set_paused(ga_mixer* mixer, uint32_t action, int paused);
GA_API void ga_action_set_enabled(ga_mixer* mixer, uint32_t action, int enabled);
GA_API void ga_action_set_time(ga_mixer* mixer, uint32_t action, double time);             /* action.time = */
GA_API void ga_action_set_weight(ga_mixer* mixer, uint32_t action, double weight);         /* setEffectiveWeight */
GA_API void ga_action_set_time_scale(ga_mixer* mixer, uint32_t action, double time_scale); /* setEffectiveTimeScale */
/* setLoop(mode, repetitions); repetitions GA_REPEAT_FOREVER = Infinity. */
GA_API void ga_action_set_loop(ga_mixer* mixer, uint32_t action, ga_loop_mode mode, uint32_t repetitions);
GA_API void ga_action_set_clamp_when_finished(ga_mixer* mixer, uint32_t action, int clamp);
GA_API void ga_action_start_at(ga_mixer* mixer, uint32_t action, double mixer_time);
GA_API void ga_action_fade_in(ga_mixer* mixer, uint32_t action, double duration);
GA_API void ga_action_fade_out(ga_mixer* mixer, uint32_t action, double duration);
/* from.crossFadeTo(to, duration, warp): fades `from` out and `to` in; warp also warps both time scales. */
GA_API void ga_action_cross_fade(ga_mixer* mixer, uint32_t from, uint32_t to, double duration, int warp);
GA_API void ga_action_warp(ga_mixer* mixer, uint32_t action, double start_time_scale, double end_time_scale,
                           double duration);
GA_API void ga_action_halt(ga_mixer* mixer, uint32_t action, double duration);
GA_API void ga_action_sync_with(ga_mixer* mixer, uint32_t action, uint32_t other); /* copies time, time scale */

/* Phase-synced groups (beyond three.js): actions with the same non-zero `group` play at one normalized
 * phase. Each update the enabled active member with the largest effective weight leads (advances as
 * usual and fires the group's loop / finished events); the others show the leader's phase
 * (leader clip time / leader duration) x their own duration and fire no events. 0 leaves the group. */
GA_API void ga_action_set_sync_group(ga_mixer* mixer, uint32_t action, uint32_t group);

GA_API double ga_action_time(const ga_mixer* mixer, uint32_t action);
GA_API double ga_action_effective_weight(const ga_mixer* mixer, uint32_t action);
GA_API double ga_action_effective_time_scale(const ga_mixer* mixer, uint32_t action);
GA_API int ga_action_is_running(const ga_mixer* mixer, uint32_t action); /* three.js isRunning() */
GA_API int ga_action_is_active(const ga_mixer* mixer, uint32_t action);  /* isScheduled() */
GA_API int ga_action_is_enabled(const ga_mixer* mixer, uint32_t action);
GA_API int ga_action_is_paused(const ga_mixer* mixer, uint32_t action);

/* Makes `raw` (a copy to edit: ga_raw_clip_copy) additive once, as three.js's
 * AnimationUtils.makeClipAdditive(clip, reference_time, clip, 1): each key value becomes
 * conj(normalize(q_ref)) * q (rotations) or v - v_ref (translation, scale, weights), with the reference
 * the clip's pose at `reference_time` on `rig`; CUBICSPLINE tangents stay as they are (as in three).
 * Build the runtime clip with ga_clip_create_from_raw and play it with GA_BLEND_ADDITIVE_CLIP. */
GA_API ga_result ga_raw_clip_make_additive(const ga_rig* rig, ga_raw_clip* raw, float reference_time,
                                           const ga_runtime_options* options);

/* Root motion (beyond three.js). For rig slot `slot` (-1: off) the mixer extracts the translation
 * components in `axes` (GA_AXIS_* bits) and, with `yaw` set, the rotation about the parent's +Y: each
 * update's pose keeps the root at its rest value on those components, and ga_mixer_root_motion gives
 * the motion the blended normal layers made during the update, in the root's parent space: per layer
 * the change of its root value plus, for every loop boundary of a repeat it passed, end - start of
 * its clip (negative backwards); a ping-pong follows the shown clip time (it moves back in the "pong"
 * rounds). Layers combine with their weights (x mask), normalized when they sum above 1. Additive
 * layers add no motion. Call at setup time (it samples each clip's ends); GA_ERROR_INVALID_ARGUMENT
 * for a slot out of range or unknown axis bits. */
enum { GA_AXIS_X = 1, GA_AXIS_Y = 2, GA_AXIS_Z = 4 };
typedef struct ga_root_motion {
    float translation[3]; /* delta in the root's parent space (0 on axes not extracted) */
    float yaw;            /* radians about the parent's +Y (0 when yaw is not extracted) */
} ga_root_motion;
GA_API ga_result ga_mixer_set_root_motion(ga_mixer* mixer, int32_t slot, uint32_t axes, int yaw);
/* The root motion of the last update (zero without root motion). */
GA_API void ga_mixer_root_motion(const ga_mixer* mixer, ga_root_motion* out);

/* A mask for ga_action_desc.mask: out_weights[slot] = 1 for the slots of the glTF nodes `nodes` and
 * their descendants (node_count 0: every slot), minus `exclude` and their descendants, else 0.
 * `nodes` / `exclude` may be NULL when their count is 0. `out_weights` holds ga_rig_node_count
 * floats. GA_ERROR_INVALID_ARGUMENT for a node index out of range. Fractional weights may be
 * written on top by the caller. */
GA_API ga_result ga_mask_subtrees(const ga_rig* rig, const uint32_t* nodes, uint32_t node_count,
                                  const uint32_t* exclude, uint32_t exclude_count, float* out_weights);

/* ---- gltfanim-diff (section owned by src/offline/diff.c) ---- */

/* ------------------------------------------------------------------------------------------------
 * Diff: how far two animations are apart in world space, measured the way ACL measures compression
 * error (docs/COMPRESSION.md). Each side is sampled by its own document's rig and clip (ga_sample),
 * world matrices are composed in double (ga_pose_world_f64), and every matched node is compared at
 * every time of the union of both clips' key times, the midpoints between them, 0, both durations
 * and an optional fps grid. The errors of every (node, time) sample are kept in the report.
 * ---------------------------------------------------------------------------------------------- */

typedef enum ga_diff_match {
    GA_DIFF_MATCH_INDEX = 0, /* node i of A with node i of B; the node counts must be equal */
    GA_DIFF_MATCH_NAME = 1   /* by name: every node whose non-empty name is unique in A and in B
                                  pairs with B's node of that name; the others are unmatched */
} ga_diff_match;

/* What is measured per (node, time) sample. */
typedef enum ga_diff_measure {
    GA_DIFF_POSITION = 0, /* metres: the largest distance over the node origin and its three shell
                                  points (origin + shell * world axis k: the world matrix applied to
                                  (shell, 0, 0), (0, shell, 0), (0, 0, shell), ACL's virtual vertices) */
    GA_DIFF_ORIGIN = 1,   /* metres: distance between the world origins of the node */
    GA_DIFF_ROTATION = 2, /* degrees: angle of Ra^T Rb, R the rotation of the world matrix's 3x3
                                  (polar decomposition; 0 when either 3x3 is singular) */
    GA_DIFF_SCALE = 3,    /* relative: max over the three world axes of |la - lb| / max(la, lb),
                                  l the length of the world matrix column (0 when both are 0) */
    GA_DIFF_WEIGHTS = 4,  /* absolute: max |wa - wb| over the node's morph weights (a weight one
                                  side lacks counts as 0); 0 for nodes without morph weights */
    GA_DIFF_MEASURE_COUNT = 5
} ga_diff_measure;

typedef struct ga_diff_options {
    ga_allocator allocator;      /* default: malloc/free; also frees the report */
    double shell;                /* metres, finite > 0 (default: 0 = 0.03, ACL's shell distance) */
    double threshold;            /* metres, finite > 0: the report counts the share of samples whose
                                     position error is <= threshold (default: 0 = 0.0001, 0.01 cm) */
    double fps;                  /* also sample 0, 1/fps, 2/fps, ... up to the longer duration; finite,
                                     0 .. 1e6 (default: 0 = no grid) */
    uint32_t match;              /* ga_diff_match (default: GA_DIFF_MATCH_INDEX) */
    uint64_t max_samples;        /* times x matched nodes above this fail with GA_ERROR_LIMIT_EXCEEDED
                                     before the report is allocated (default: 0 = 10^7; a sample keeps
                                     GA_DIFF_MEASURE_COUNT floats) */
    ga_diagnostic_fn diagnostic; /* why a call failed (codes DIFF_*, pointer ""), and the notes of
                                     building the rigs and clips (default: none) */
    void* diagnostic_user;       /* passed to diagnostic (default: NULL) */
} ga_diff_options;

/* Statistics of one measure over samples (a node's times, or every node and time). */
typedef struct ga_diff_stats {
    double max; /* 0 without samples */
    double p99; /* 99th percentile, nearest rank: the ceil(0.99 n)-th smallest */
    double mean;
    float max_time;   /* time of the first sample with the max (0 without samples) */
    int32_t max_node; /* A's node index of that sample (-1 without samples) */
} ga_diff_stats;

typedef struct ga_diff_node {
    int32_t node_a, node_b;                     /* the matched pair: glTF node indices in A and B */
    ga_diff_stats stats[GA_DIFF_MEASURE_COUNT]; /* over this node's times, indexed by ga_diff_measure */
    double under_threshold;                     /* share of its times with position error <= threshold, 0 .. 1 */
} ga_diff_node;

typedef struct ga_diff_report {
    double shell, threshold, fps;               /* the options used, defaults filled in */
    uint32_t match;                             /* ga_diff_match used */
    float duration_a, duration_b;               /* the clips' durations (0 for the rest pose) */
    uint32_t time_count;                        /* >= 1 */
    const float* times;                         /* time_count sample times in seconds, strictly increasing */
    uint32_t node_count;                        /* matched pairs */
    const ga_diff_node* nodes;                  /* node_count pairs in A's node index order */
    const float* errors;                        /* every sample: errors[((size_t)pair * time_count + time) *
                                     GA_DIFF_MEASURE_COUNT + measure] (or ga_diff_error) */
    ga_diff_stats stats[GA_DIFF_MEASURE_COUNT]; /* over every (pair, time) sample: the worst node and
                                     time of a measure are stats[m].max_node and stats[m].max_time */
    double under_threshold;                     /* share of every sample with position error <= threshold (1 when
                                     there are no samples) */
    uint32_t unmatched_a;                       /* nodes of A without a partner (0 with GA_DIFF_MATCH_INDEX) */
    uint32_t unmatched_b;                       /* nodes of B without a partner */
    ga_allocator allocator;                     /* the report's allocator (ga_diff_report_free uses it) */
} ga_diff_report;

/* Compares animation `animation_a` of `a` with `animation_b` of `b` (-1: the rest pose, sampled at
 * time 0 and the grid). `a` and `b` may be the same document. `options` may be NULL (defaults). On
 * success *out_report is a report in one allocation, freed with ga_diff_report_free; on failure it is
 * NULL and a diagnostic says why: GA_ERROR_INVALID_ARGUMENT for NULL arguments, an animation index
 * out of range, bad options (NaN, infinite, negative or out-of-range values, an unknown match),
 * or node counts that differ under GA_DIFF_MATCH_INDEX; GA_ERROR_LIMIT_EXCEEDED over max_samples;
 * errors of ga_rig_create / ga_raw_clip_create / ga_clip_create_from_raw as they are. */
GA_API ga_result ga_diff(const ga_document* a, int32_t animation_a, const ga_document* b, int32_t animation_b,
                         const ga_diff_options* options, ga_diff_report** out_report);

/* ga_diff of two raw clips (each targets the nodes of its document; NULL: the rest pose), e.g. an
 * original and an edited copy (ga_raw_clip_copy) on one document, without writing a file. The times
 * are the raw clips' key times, midpoints, 0, durations and the grid, as for ga_diff. */
GA_API ga_result ga_diff_raw_clips(const ga_document* a, const ga_raw_clip* clip_a, const ga_document* b,
                                   const ga_raw_clip* clip_b, const ga_diff_options* options,
                                   ga_diff_report** out_report);

/* The error of measure `measure` of pair `pair` at time index `time`; NaN when an index is out of
 * range or `report` is NULL. */
GA_API float ga_diff_error(const ga_diff_report* report, uint32_t pair, uint32_t time, ga_diff_measure measure);

/* "position", "origin", "rotation", "scale", "weights" ("" for others); static storage. */
GA_API const char* ga_diff_measure_name(ga_diff_measure measure);

/* Frees a report of ga_diff / ga_diff_raw_clips. `report` may be NULL. */
GA_API void ga_diff_report_free(ga_diff_report* report);

/* ---- gltfanim-optimize (section owned by src/offline/optimize.c) ---- */

/* ------------------------------------------------------------------------------------------------
 * Optimize: rewrites only the animation data of an asset under a world-space error bound
 * (docs/COMPRESSION.md). Quaternion signs are made continuous and rotations normalized; constant
 * tracks get one key (a track equal to the node's static value is dropped); keys are removed
 * greedily per track under a tolerance split along each node's chain, then the whole hierarchy is
 * checked in world space (node origins and shell points, as ga_diff) and tightened where needed;
 * rotations and weights are quantized (normalized integers) where the bound allows, and with
 * `meshopt` every stream is EXT_meshopt_compression encoded. Everything else in the JSON is kept
 * byte for byte; accessors and bufferViews that other content uses keep their indices and bytes.
 * The result is loaded back, validated and compared with the input before it is returned.
 * ---------------------------------------------------------------------------------------------- */

typedef struct ga_optimize_options {
    ga_allocator allocator;      /* default: malloc/free; also frees the output */
    double max_error;            /* metres, finite, 1e-9 .. 1e3: the bound at every node origin and
                                     shell point, and the absolute bound of morph weights (required) */
    double shell;                /* metres, finite > 0 (default: 0 = 0.03, ACL's shell distance) */
    int meshopt;                 /* 1: EXT_meshopt_compression for every animation stream (default: 0) */
    double resample;             /* Hz, 0 or finite in [1, 10000]: also try each clip's LINEAR and
                                     CUBICSPLINE tracks on a uniform grid of this rate (keys k / resample
                                     and each track's end), reduced under the same bound; the smaller
                                     of the two clips is written (default: 0 = keys are never moved) */
    const char* bin_name;        /* .gltf output: file name (no folder) of the first external buffer
                                     rewritten; further ones get "_1", "_2" before the extension
                                     (default: NULL = "optimized.bin") */
    ga_diagnostic_fn diagnostic; /* why a call failed (codes OPTIMIZE_*), and load notes (default: none) */
    void* diagnostic_user;       /* passed to diagnostic (default: NULL) */
} ga_optimize_options;

/* One animation before and after. */
typedef struct ga_optimize_clip {
    ga_string name; /* the animation's name */
    int optimized;  /* 1: rewritten; 0: copied as it was (channels the runtime does not
                                     decode, e.g. KHR_animation_pointer) */
    uint32_t channels_before, channels_after;
    uint64_t keys_before, keys_after;   /* sum of the samplers' input counts */
    uint64_t bytes_before, bytes_after; /* bytes of the bufferViews its samplers' accessors use (the
                                           compressed size for meshopt views), each view once */
    double max_error;                   /* metres: largest position error (origin and shell points) of the
                                     output against the input, measured on the written file */
    double max_weight_error;            /* absolute: largest morph weight error */
} ga_optimize_clip;

/* An external file of a .gltf output, to be written next to it under `uri`. */
typedef struct ga_optimize_file {
    const char* uri;
    const uint8_t* data;
    size_t size;
} ga_optimize_file;

typedef struct ga_optimize_output {
    const uint8_t* data; /* the whole .glb, or the .gltf JSON text */
    size_t size;
    int is_glb;          /* same container as the input */
    uint32_t file_count; /* .gltf only: external buffers (data: URIs stay data: URIs) */
    const ga_optimize_file* files;
    uint32_t clip_count; /* == the input's animation count, in order */
    const ga_optimize_clip* clips;
    double max_error; /* max over clips */
    double max_weight_error;
    uint64_t bytes_before, bytes_after; /* animation bytes over every clip (views counted once) */
    ga_allocator allocator;
} ga_optimize_output;

/* Optimizes the asset in data[0..size) (.gltf or .glb; external buffers resolved against `base_dir`,
 * may be NULL). Nothing is written to disk: on success *out holds the new file and its external
 * buffers (free it with ga_optimize_output_free). On failure *out is NULL and a diagnostic says why:
 * GA_ERROR_INVALID_ARGUMENT for bad options (code OPTIMIZE_OPTIONS), load errors as ga_load_memory
 * reports them (only those that block loading are passed on), GA_ERROR_INVALID_GLTF when the output
 * would have a validation error the input did not have or exceeds max_error after the retries with
 * tighter tolerances (OPTIMIZE_CHECK_FAILED). Thread-safe on distinct inputs; no global state. */
GA_API ga_result ga_optimize(const ga_optimize_options* options, const void* data, size_t size, const char* base_dir,
                             ga_optimize_output** out);
GA_API void ga_optimize_output_free(ga_optimize_output* output); /* output may be NULL */

/* ---- end of public API ---- */

#ifdef __cplusplus
}
#endif

#endif /* GLTFANIM_H */
