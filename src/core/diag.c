/* Diagnostics: formats issues and hands them to the caller's callback, with a cap. */
#include "core/internal.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

enum { GA_DEFAULT_MAX_DIAGNOSTICS = 1000 };

void ga__sink_init(ga_diag_sink* sink, ga_diagnostic_fn fn, void* user, uint64_t max) {
    memset(sink, 0, sizeof *sink);
    sink->fn = fn;
    sink->user = user;
    sink->max = max ? max : GA_DEFAULT_MAX_DIAGNOSTICS;
}

static void ga__count_severity(ga_diag_sink* sink, ga_severity severity, const char* code, const char* pointer) {
    if (severity == GA_SEVERITY_ERROR && ga__code_blocks_loading(code, pointer)) sink->blocking_errors++;
    if (severity == GA_SEVERITY_ERROR) sink->errors++;
    else if (severity == GA_SEVERITY_WARNING) sink->warnings++;
    else sink->infos++;
}

static void ga__deliver(ga_diag_sink* sink, ga_severity severity, const char* code, const char* pointer, int64_t offset,
                        const char* format, va_list args) {
    if (!sink) return;
    ga__count_severity(sink, severity, code, pointer);
    if (!sink->fn || sink->delivered >= sink->max) return;
    sink->delivered++;
    char message[512];
    vsnprintf(message, sizeof message, format, args);
    ga_diagnostic d;
    d.code = code;
    d.severity = severity;
    d.pointer = pointer;
    d.offset = offset;
    d.message = message;
    sink->fn(sink->user, &d);
}

void ga__report(ga_diag_sink* sink, ga_severity severity, const char* code, const char* pointer,
                const char* message_format, ...) {
    va_list args;
    va_start(args, message_format);
    ga__deliver(sink, severity, code, pointer ? pointer : "", -1, message_format, args);
    va_end(args);
}

void ga__report_offset(ga_diag_sink* sink, ga_severity severity, const char* code, int64_t offset,
                       const char* message_format, ...) {
    va_list args;
    va_start(args, message_format);
    ga__deliver(sink, severity, code, NULL, offset, message_format, args);
    va_end(args);
}

void ga__report_pointer_offset(ga_diag_sink* sink, ga_severity severity, const char* code, const char* pointer,
                               int64_t offset, const char* message_format, ...) {
    va_list args;
    va_start(args, message_format);
    ga__deliver(sink, severity, code, pointer ? pointer : "", offset, message_format, args);
    va_end(args);
}

static void ga__ptr_set_length(ga_ptr* p, int n) {
    p->length = n < 0 ? 0 : ((size_t)n < sizeof p->text ? (size_t)n : sizeof p->text - 1);
}

void ga__ptr_set(ga_ptr* p, const char* format, ...) {
    va_list args;
    va_start(args, format);
    int n = vsnprintf(p->text, sizeof p->text, format, args);
    va_end(args);
    ga__ptr_set_length(p, n);
    p->deferred = NULL;
}

const char* ga__ptr_text(const ga_ptr* p) {
    if (p->deferred) {
        ga_ptr* m = (ga_ptr*)(uintptr_t)p; /* a cache inside the caller's (non-const) object */
#if defined(__GNUC__)
#    pragma GCC diagnostic push
#    pragma GCC diagnostic ignored "-Wformat-nonliteral"
#endif
        int n = snprintf(m->text, sizeof m->text, p->deferred, p->args[0], p->args[1]);
#if defined(__GNUC__)
#    pragma GCC diagnostic pop
#endif
        ga__ptr_set_length(m, n);
        m->deferred = NULL;
    }
    return p->text;
}

/* ---- load policy ----------------------------------------------------------------------------- */

/* Whether an error stops ga_load_*. Every error code the library can emit is listed (sorted, for
 * bsearch); docs/VALIDATION.md explains each row. An error blocks loading when the document cannot
 * be read unambiguously or safely with it; the others are reported with their Khronos severity and
 * the load goes on. Warnings and infos never block. Codes missing from the table block. */
typedef enum ga_load_policy {
    GA_POLICY_BLOCKS = 0,
    GA_POLICY_CONTINUES,              /* data gltfanim reads the same either way, or never reads */
    GA_POLICY_CONTINUES_AT_EXTENSION, /* continues at .../extensions/NAME unless gltfanim reads NAME */
    GA_POLICY_CONTINUES_UNDER,        /* continues when the pointer starts with `under`, else blocks */
    GA_POLICY_CONTINUES_IN_OBJECTS,   /* continues inside an animatable object (materials, cameras, lights,
                                         node KHR_lights_punctual / KHR_node_visibility), else blocks */
    GA_POLICY_CONTINUES_AT_EXTENSION_OR_IN_OBJECTS
} ga_load_policy;

typedef struct ga_code_policy {
    const char* code;
    ga_load_policy policy;
    const char* under; /* for GA_POLICY_CONTINUES_UNDER */
} ga_code_policy;

static const ga_code_policy ga__policies[] = {
    {"ACCESSOR_ANIMATION_INPUT_NEGATIVE", GA_POLICY_BLOCKS, NULL},
    {"ACCESSOR_ANIMATION_INPUT_NON_INCREASING", GA_POLICY_BLOCKS, NULL},
    {"ACCESSOR_ANIMATION_SAMPLER_OUTPUT_NON_NORMALIZED_QUATERNION", GA_POLICY_BLOCKS, NULL},
    {"ACCESSOR_ELEMENT_OUT_OF_MAX_BOUND", GA_POLICY_BLOCKS, NULL},
    {"ACCESSOR_ELEMENT_OUT_OF_MIN_BOUND", GA_POLICY_BLOCKS, NULL},
    {"ACCESSOR_INVALID_FLOAT", GA_POLICY_BLOCKS, NULL},
    {"ACCESSOR_INVALID_IBM", GA_POLICY_BLOCKS, NULL},
    {"ACCESSOR_JOINTS_INDEX_DUPLICATE", GA_POLICY_CONTINUES, NULL},
    {"ACCESSOR_JOINTS_INDEX_OOB", GA_POLICY_CONTINUES, NULL},
    {"ACCESSOR_JOINTS_USED_ZERO_WEIGHT", GA_POLICY_CONTINUES, NULL},
    {"ACCESSOR_MATRIX_ALIGNMENT", GA_POLICY_BLOCKS, NULL},
    {"ACCESSOR_MAX_MISMATCH", GA_POLICY_BLOCKS, NULL},
    {"ACCESSOR_MIN_MISMATCH", GA_POLICY_BLOCKS, NULL},
    {"ACCESSOR_NORMALIZED_INVALID", GA_POLICY_BLOCKS, NULL},
    {"ACCESSOR_OFFSET_ALIGNMENT", GA_POLICY_BLOCKS, NULL},
    {"ACCESSOR_SMALL_BYTESTRIDE", GA_POLICY_BLOCKS, NULL},
    {"ACCESSOR_SPARSE_COUNT_OUT_OF_RANGE", GA_POLICY_BLOCKS, NULL},
    {"ACCESSOR_SPARSE_INDEX_OOB", GA_POLICY_BLOCKS, NULL},
    {"ACCESSOR_SPARSE_INDICES_NON_INCREASING", GA_POLICY_BLOCKS, NULL},
    {"ACCESSOR_TOO_LONG", GA_POLICY_BLOCKS, NULL},
    {"ACCESSOR_TOTAL_OFFSET_ALIGNMENT", GA_POLICY_BLOCKS, NULL},
    {"ACCESSOR_WEIGHTS_NEGATIVE", GA_POLICY_CONTINUES, NULL},
    {"ACCESSOR_WEIGHTS_NON_NORMALIZED", GA_POLICY_CONTINUES, NULL},
    {"ANIMATION_CHANNEL_TARGET_NODE_MATRIX", GA_POLICY_BLOCKS, NULL},
    {"ANIMATION_CHANNEL_TARGET_NODE_WEIGHTS_NO_MORPHS", GA_POLICY_BLOCKS, NULL},
    {"ANIMATION_DUPLICATE_TARGETS", GA_POLICY_BLOCKS, NULL},
    {"ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE", GA_POLICY_CONTINUES, NULL},
    {"ANIMATION_SAMPLER_INPUT_ACCESSOR_INVALID_FORMAT", GA_POLICY_BLOCKS, NULL},
    {"ANIMATION_SAMPLER_INPUT_ACCESSOR_TOO_FEW_ELEMENTS", GA_POLICY_BLOCKS, NULL},
    {"ANIMATION_SAMPLER_INPUT_ACCESSOR_WITHOUT_BOUNDS", GA_POLICY_BLOCKS, NULL},
    {"ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT", GA_POLICY_BLOCKS, NULL},
    {"ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_FORMAT", GA_POLICY_BLOCKS, NULL},
    {"ARRAY_LENGTH_NOT_IN_LIST", GA_POLICY_CONTINUES_IN_OBJECTS, NULL},
    {"ARRAY_TYPE_MISMATCH", GA_POLICY_CONTINUES_IN_OBJECTS, NULL},
    {"ASSET_MIN_VERSION_GREATER_THAN_VERSION", GA_POLICY_BLOCKS, NULL},
    {"BUFFER_BYTE_LENGTH_MISMATCH", GA_POLICY_BLOCKS, NULL},
    {"BUFFER_DATA_URI_MIME_TYPE_INVALID", GA_POLICY_BLOCKS, NULL},
    {"BUFFER_MISSING_GLB_DATA", GA_POLICY_BLOCKS, NULL},
    {"BUFFER_VIEW_INVALID_BYTE_STRIDE", GA_POLICY_CONTINUES_UNDER, "/bufferViews/"},
    {"BUFFER_VIEW_TARGET_OVERRIDE", GA_POLICY_CONTINUES, NULL},
    {"BUFFER_VIEW_TOO_BIG_BYTE_STRIDE", GA_POLICY_BLOCKS, NULL},
    {"BUFFER_VIEW_TOO_LONG", GA_POLICY_BLOCKS, NULL},
    {"DUPLICATE_ELEMENTS", GA_POLICY_BLOCKS, NULL},
    {"EMPTY_ENTITY", GA_POLICY_CONTINUES, NULL},
    {"GLB_CHUNK_LENGTH_UNALIGNED", GA_POLICY_BLOCKS, NULL},
    {"GLB_CHUNK_TOO_BIG", GA_POLICY_BLOCKS, NULL},
    {"GLB_DUPLICATE_CHUNK", GA_POLICY_BLOCKS, NULL},
    {"GLB_EMPTY_CHUNK", GA_POLICY_BLOCKS, NULL},
    {"GLB_INVALID_MAGIC", GA_POLICY_BLOCKS, NULL},
    {"GLB_INVALID_VERSION", GA_POLICY_BLOCKS, NULL},
    {"GLB_LENGTH_MISMATCH", GA_POLICY_BLOCKS, NULL},
    {"GLB_LENGTH_TOO_SMALL", GA_POLICY_BLOCKS, NULL},
    {"GLB_UNEXPECTED_BIN_CHUNK", GA_POLICY_BLOCKS, NULL},
    {"GLB_UNEXPECTED_END_OF_CHUNK_DATA", GA_POLICY_BLOCKS, NULL},
    {"GLB_UNEXPECTED_END_OF_CHUNK_HEADER", GA_POLICY_BLOCKS, NULL},
    {"GLB_UNEXPECTED_END_OF_HEADER", GA_POLICY_BLOCKS, NULL},
    {"GLB_UNEXPECTED_FIRST_CHUNK", GA_POLICY_BLOCKS, NULL},
    {"INVALID_IBM_ACCESSOR_COUNT", GA_POLICY_BLOCKS, NULL},
    {"INVALID_INDEX", GA_POLICY_CONTINUES_IN_OBJECTS, NULL},
    {"INVALID_JSON", GA_POLICY_BLOCKS, NULL},
    {"INVALID_URI", GA_POLICY_CONTINUES_UNDER, "/images/"},
    {"IO_ERROR", GA_POLICY_CONTINUES_UNDER, "/images/"},
    {"KHR_ANIMATION_POINTER_ANIMATION_CHANNEL_TARGET_NODE", GA_POLICY_BLOCKS, NULL},
    {"KHR_ANIMATION_POINTER_ANIMATION_CHANNEL_TARGET_PATH", GA_POLICY_BLOCKS, NULL},
    {"KHR_ANIMATION_POINTER_INTERPOLATION", GA_POLICY_BLOCKS, NULL},
    {"KHR_ANIMATION_POINTER_TARGET_UNDEFINED", GA_POLICY_BLOCKS, NULL},
    {"KHR_ANIMATION_POINTER_TYPE_MISMATCH", GA_POLICY_BLOCKS, NULL},
    {"KHR_ANIMATION_POINTER_UNRESOLVED_TARGET", GA_POLICY_BLOCKS, NULL},
    {"LIMIT_BUFFER_BYTES", GA_POLICY_BLOCKS, NULL},
    {"LIMIT_ELEMENTS", GA_POLICY_BLOCKS, NULL},
    {"LIMIT_INPUT_SIZE", GA_POLICY_BLOCKS, NULL},
    {"LIMIT_JSON_BYTES", GA_POLICY_BLOCKS, NULL},
    {"LIMIT_JSON_DEPTH", GA_POLICY_BLOCKS, NULL},
    {"LIMIT_MEMORY", GA_POLICY_BLOCKS, NULL},
    {"LIMIT_NODES", GA_POLICY_BLOCKS, NULL},
    {"MESHOPT_DECODE_FAILED", GA_POLICY_BLOCKS, NULL},
    {"MESHOPT_INVALID_SIZE", GA_POLICY_BLOCKS, NULL},
    {"MESH_INVALID_WEIGHTS_COUNT", GA_POLICY_BLOCKS, NULL},
    {"MESH_PRIMITIVES_UNEQUAL_TARGETS_COUNT", GA_POLICY_BLOCKS, NULL},
    {"MESH_PRIMITIVE_MORPH_TARGET_INVALID_ATTRIBUTE_COUNT", GA_POLICY_CONTINUES, NULL},
    {"MESH_PRIMITIVE_MORPH_TARGET_NO_BASE_ACCESSOR", GA_POLICY_CONTINUES, NULL},
    {"MESH_PRIMITIVE_POSITION_ACCESSOR_WITHOUT_BOUNDS", GA_POLICY_CONTINUES, NULL},
    {"NODE_LOOP", GA_POLICY_BLOCKS, NULL},
    {"NODE_MATRIX_NON_TRS", GA_POLICY_BLOCKS, NULL},
    {"NODE_MATRIX_TRS", GA_POLICY_BLOCKS, NULL},
    {"NODE_PARENT_OVERRIDE", GA_POLICY_BLOCKS, NULL},
    {"NODE_SKIN_NO_SCENE", GA_POLICY_BLOCKS, NULL},
    {"NODE_SKIN_WITH_NON_SKINNED_MESH", GA_POLICY_BLOCKS, NULL},
    {"NODE_WEIGHTS_INVALID", GA_POLICY_BLOCKS, NULL},
    {"NON_REQUIRED_EXTENSION", GA_POLICY_CONTINUES, NULL},
    {"PATTERN_MISMATCH", GA_POLICY_BLOCKS, NULL},
    {"ROTATION_NON_UNIT", GA_POLICY_BLOCKS, NULL},
    {"SCENE_NON_ROOT_NODE", GA_POLICY_BLOCKS, NULL},
    {"SKIN_IBM_ACCESSOR_WITH_BYTESTRIDE", GA_POLICY_CONTINUES, NULL},
    {"SKIN_IBM_INVALID_FORMAT", GA_POLICY_BLOCKS, NULL},
    {"SKIN_NO_COMMON_ROOT", GA_POLICY_BLOCKS, NULL},
    {"SKIN_SKELETON_INVALID", GA_POLICY_CONTINUES, NULL},
    {"TYPE_MISMATCH", GA_POLICY_CONTINUES_AT_EXTENSION_OR_IN_OBJECTS, NULL},
    {"UNDECLARED_EXTENSION", GA_POLICY_CONTINUES, NULL},
    {"UNDEFINED_PROPERTY", GA_POLICY_CONTINUES_IN_OBJECTS, NULL},
    {"UNEXPECTED_EXTENSION_OBJECT", GA_POLICY_CONTINUES, NULL},
    {"UNKNOWN_ASSET_MAJOR_VERSION", GA_POLICY_BLOCKS, NULL},
    {"UNRESOLVED_REFERENCE", GA_POLICY_CONTINUES_IN_OBJECTS, NULL},
    {"UNSATISFIED_DEPENDENCY", GA_POLICY_BLOCKS, NULL},
    {"UNSUPPORTED_EXTENSION_REQUIRED", GA_POLICY_BLOCKS, NULL},
    {"UNUSED_EXTENSION_REQUIRED", GA_POLICY_BLOCKS, NULL},
    {"URI_ABSOLUTE_OR_SCHEME", GA_POLICY_BLOCKS, NULL},
    {"URI_OUTSIDE_BASE_DIR", GA_POLICY_BLOCKS, NULL},
    {"VALUE_MULTIPLE_OF", GA_POLICY_BLOCKS, NULL},
    {"VALUE_NOT_IN_LIST", GA_POLICY_CONTINUES_IN_OBJECTS, NULL},
    {"VALUE_NOT_IN_RANGE", GA_POLICY_CONTINUES_IN_OBJECTS, NULL},
};

static int ga__policy_compare(const void* key, const void* entry) {
    return strcmp((const char*)key, ((const ga_code_policy*)entry)->code);
}

/* ".../extensions/NAME": an extension object itself, of an extension gltfanim does not read. */
static bool ga__is_unread_extension_pointer(const char* pointer) {
    static const char* const read_by_gltfanim[] = {"KHR_animation_pointer", "EXT_meshopt_compression",
                                                   "KHR_meshopt_compression"};
    static const char segment[] = "/extensions/";
    const char* name = pointer ? strrchr(pointer, '/') : NULL;
    if (!name || !name[1]) return false;
    size_t prefix = (size_t)(name - pointer) + 1; /* up to and including the last '/' */
    if (prefix < sizeof segment - 1 || memcmp(name + 1 - (sizeof segment - 1), segment, sizeof segment - 1) != 0)
        return false;
    for (size_t i = 0; i < sizeof read_by_gltfanim / sizeof read_by_gltfanim[0]; i++)
        if (strcmp(name + 1, read_by_gltfanim[i]) == 0) return false;
    return true;
}

/* `pointer` is `prefix` or below it. */
static bool ga__pointer_within(const char* pointer, const char* prefix) {
    size_t n = strlen(prefix);
    return strncmp(pointer, prefix, n) == 0 && (pointer[n] == '/' || pointer[n] == 0);
}

/* Inside the objects parse_objects.c reads leniently: a wrong value there keeps its default. */
static bool ga__is_animatable_object_pointer(const char* pointer) {
    if (!pointer) return false;
    if (strncmp(pointer, "/materials/", 11) == 0 || strncmp(pointer, "/cameras/", 9) == 0 ||
        ga__pointer_within(pointer, "/extensions/KHR_lights_punctual"))
        return true;
    if (strncmp(pointer, "/nodes/", 7) != 0) return false;
    const char* rest = strchr(pointer + 7, '/'); /* after the node index */
    return rest && (ga__pointer_within(rest, "/extensions/KHR_lights_punctual") ||
                    ga__pointer_within(rest, "/extensions/KHR_node_visibility"));
}

bool ga__code_blocks_loading(const char* code, const char* pointer) {
    if (!code) return true;
    const ga_code_policy* entry = (const ga_code_policy*)bsearch(
        code, ga__policies, sizeof ga__policies / sizeof ga__policies[0], sizeof ga__policies[0], ga__policy_compare);
    if (!entry) return true;
    switch (entry->policy) {
    case GA_POLICY_CONTINUES: return false;
    case GA_POLICY_CONTINUES_AT_EXTENSION: return !ga__is_unread_extension_pointer(pointer);
    case GA_POLICY_CONTINUES_UNDER: return !(pointer && strncmp(pointer, entry->under, strlen(entry->under)) == 0);
    case GA_POLICY_CONTINUES_IN_OBJECTS: return !ga__is_animatable_object_pointer(pointer);
    case GA_POLICY_CONTINUES_AT_EXTENSION_OR_IN_OBJECTS:
        return !ga__is_unread_extension_pointer(pointer) && !ga__is_animatable_object_pointer(pointer);
    case GA_POLICY_BLOCKS: break;
    }
    return true;
}

bool ga__code_policy_table_sorted(void) {
    for (size_t i = 1; i < sizeof ga__policies / sizeof ga__policies[0]; i++)
        if (strcmp(ga__policies[i - 1].code, ga__policies[i].code) >= 0) return false;
    return true;
}

GA_API int ga_diagnostic_blocks_loading(const ga_diagnostic* diagnostic) {
    if (!diagnostic || diagnostic->severity != GA_SEVERITY_ERROR) return 0;
    return ga__code_blocks_loading(diagnostic->code, diagnostic->pointer) ? 1 : 0;
}
