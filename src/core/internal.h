/* Internal declarations shared by the library's translation units. Not installed. */
#ifndef GA_INTERNAL_H
#define GA_INTERNAL_H

#include "gltfanim.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

/* ---- allocation (core/alloc.c) ------------------------------------------------------------------- */

/* The caller's allocator with defaults filled in. */
ga_allocator ga__allocator_or_default(const ga_allocator* allocator);
void* ga__alloc(const ga_allocator* a, size_t size);             /* NULL on failure; size 0 asks for 1 byte */
void* ga__alloc_array(const ga_allocator* a, size_t count, size_t size); /* overflow-checked */
void* ga__calloc_array(const ga_allocator* a, size_t count, size_t size);
void ga__free(const ga_allocator* a, void* ptr);                 /* ptr may be NULL */

/* Checked 64-bit arithmetic: return false on overflow. */
static inline bool ga__add_u64(uint64_t a, uint64_t b, uint64_t* out) { return !__builtin_add_overflow(a, b, out); }
static inline bool ga__mul_u64(uint64_t a, uint64_t b, uint64_t* out) { return !__builtin_mul_overflow(a, b, out); }

/* A bump arena: many small allocations freed at once. Blocks come from the allocator. */
typedef struct ga_arena_block ga_arena_block;
typedef struct ga_arena {
    ga_allocator allocator;
    ga_arena_block* head;
    size_t used, capacity;    /* in the head block */
    uint64_t total_bytes;     /* bytes obtained from the allocator */
} ga_arena;

void ga__arena_init(ga_arena* arena, const ga_allocator* allocator);
void* ga__arena_alloc(ga_arena* arena, size_t size);             /* 16-byte aligned, zeroed; NULL on OOM */
void* ga__arena_array(ga_arena* arena, size_t count, size_t size); /* overflow-checked, zeroed */
char* ga__arena_strndup(ga_arena* arena, const char* s, size_t n); /* NUL-terminated copy */
void ga__arena_free(ga_arena* arena);

/* Working memory allowed for an input of `input_bytes`: max_memory_ratio x input + 1 MiB. */
static inline uint64_t ga__memory_budget(const ga_limits* limits, uint64_t input_bytes) {
    uint64_t ratio = limits && limits->max_memory_ratio ? limits->max_memory_ratio : 8;
    uint64_t budget;
    if (__builtin_mul_overflow(input_bytes, ratio, &budget) || __builtin_add_overflow(budget, (uint64_t)1 << 20, &budget))
        return UINT64_MAX;
    return budget;
}

/* Value of a hexadecimal digit, or -1 (JSON \u escapes and URI percent escapes). */
static inline int ga__hex_value(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

/* ---- diagnostics (core/diag.c) ------------------------------------------------------------------- */

typedef struct ga_diag_sink {
    ga_diagnostic_fn fn;
    void* user;
    uint64_t max;             /* max diagnostics delivered (0 = default 1000) */
    uint64_t delivered;
    uint32_t errors, warnings, infos;  /* counts of everything reported, even dropped ones */
    uint32_t blocking_errors;          /* errors that fail ga_load_* (ga__code_blocks_loading) */
} ga_diag_sink;

void ga__sink_init(ga_diag_sink* sink, ga_diagnostic_fn fn, void* user, uint64_t max);

/* The load policy (one table in diag.c, documented in docs/VALIDATION.md): true when an error with
 * this code at this JSON pointer (may be NULL) makes ga_load_* fail; false when it is only reported.
 * Unknown codes block. */
bool ga__code_blocks_loading(const char* code, const char* pointer);
bool ga__code_policy_table_sorted(void);   /* for tests: the table is sorted for bsearch */

/* Reports an issue at a JSON pointer given as printf format (e.g. "/animations/%u/samplers/%u/input").
 * `message` is a printf format applied to the trailing arguments after the pointer arguments:
 * use ga__report_ptr with a pre-formatted pointer for clarity. */
void ga__report(ga_diag_sink* sink, ga_severity severity, const char* code, const char* pointer,
                const char* message_format, ...) __attribute__((format(printf, 5, 6)));
void ga__report_offset(ga_diag_sink* sink, ga_severity severity, const char* code, int64_t offset,
                       const char* message_format, ...) __attribute__((format(printf, 5, 6)));

/* Both a JSON pointer and a byte offset (JSON syntax errors: pointer "" plus where in the text). */
void ga__report_pointer_offset(ga_diag_sink* sink, ga_severity severity, const char* code, const char* pointer,
                               int64_t offset, const char* message_format, ...) __attribute__((format(printf, 6, 7)));

/* A small JSON pointer builder on the stack: "/a/0/b". Truncates silently past its capacity.
 * ga__ptr_set formats at once; ga__ptr_defer only records a format with two %u arguments, and the
 * text is made by the first ga__ptr_text: checks that run for every channel or sampler pay for a
 * pointer only when they report something. */
typedef struct ga_ptr {
    char text[256];
    size_t length;
    const char* deferred;   /* format still to apply, or NULL when text is ready */
    uint32_t args[2];
} ga_ptr;
void ga__ptr_set(ga_ptr* p, const char* format, ...) __attribute__((format(printf, 2, 3)));
static inline void ga__ptr_defer(ga_ptr* p, const char* format_two_u, uint32_t a, uint32_t b) {
    p->deferred = format_two_u;
    p->args[0] = a;
    p->args[1] = b;
    p->text[0] = 0;
    p->length = 0;
}
/* The pointer text (formatting a deferred pointer once; `p` is a non-const object of the caller). */
const char* ga__ptr_text(const ga_ptr* p);

/* ---- GLB container (io/glb.c) ------------------------------------------------------------------ */

typedef struct ga_glb_view {
    const uint8_t* json;      /* JSON chunk */
    size_t json_size;
    const uint8_t* bin;       /* BIN chunk, NULL when absent */
    size_t bin_size;
    uint64_t bin_offset;      /* file offset of the BIN chunk data (for diagnostics) */
} ga_glb_view;

bool ga__is_glb(const void* data, size_t size);   /* starts with the magic "glTF" */
/* Parses the container. Every issue is reported with its byte offset. Returns GA_ERROR_INVALID_GLB
 * when the container is unusable. */
ga_result ga__glb_parse(const uint8_t* data, size_t size, ga_diag_sink* sink, ga_glb_view* out);

/* ---- base64 and URIs (io/base64.c, io/uri.c) ------------------------------------------------------ */

/* Exact decoded size of a strict RFC 4648 base64 string (padding required when length % 4 != 0 is
 * not allowed: the length must be a multiple of 4). Returns false if `length` is not valid. */
bool ga__base64_decoded_size(const char* text, size_t length, size_t* out_size);
/* Decodes strictly (alphabet, padding only at the end, zero pad bits not required). Writes
 * at most `capacity` bytes. Returns false on any invalid input. */
bool ga__base64_decode(const char* text, size_t length, uint8_t* out, size_t capacity, size_t* out_size);

typedef enum ga_uri_kind {
    GA_URI_RELATIVE,          /* a relative path reference */
    GA_URI_DATA,              /* data: */
    GA_URI_ABSOLUTE_PATH,     /* "/x", "C:\x", "\\server\x" */
    GA_URI_OTHER_SCHEME       /* http:, file:, ... */
} ga_uri_kind;

ga_uri_kind ga__uri_classify(const char* uri, size_t length);

/* Parses "data:[<mediatype>][;base64],<payload>". Sets media type and payload ranges.
 * Returns false when it is not a well-formed data URI. */
bool ga__data_uri_split(const char* uri, size_t length, const char** media, size_t* media_length,
                        bool* is_base64, const char** payload, size_t* payload_length);

/* Percent-decodes a relative URI into `out` (capacity bytes incl. NUL), turns '\' into '/',
 * normalizes "." and ".." segments and rejects: NUL after decoding, a result that escapes its base
 * ("../x"), an absolute result. Returns GA_SUCCESS, GA_ERROR_PATH_POLICY or GA_ERROR_INVALID_GLTF
 * (malformed percent escape). */
ga_result ga__uri_to_relative_path(const char* uri, size_t length, char* out, size_t capacity);

/* The default ga_read_file_fn (io/file_io.c). */
ga_result ga__default_read_file(void* user, const ga_allocator* alloc, const char* base_dir,
                                const char* uri_path, uint64_t max_size, void** data, size_t* size);

/* Reads a whole file (for ga_load_file). Memory from `alloc`. */
ga_result ga__read_whole_file(const ga_allocator* alloc, const char* path, uint64_t max_size,
                              void** data, size_t* size);

/* ---- meshopt (io/meshopt.c) -------------------------------------------------------------------- */

/* Decodes an EXT/KHR_meshopt_compression bufferView. `mode` "ATTRIBUTES"/"TRIANGLES"/"INDICES",
 * `filter` "NONE"/"OCTAHEDRAL"/"QUATERNION"/"EXPONENTIAL". out holds count * stride bytes.
 * Returns false when the data is malformed. */
bool ga__meshopt_decode(const char* mode, const char* filter, uint32_t count, uint32_t stride,
                        const uint8_t* source, size_t source_size, uint8_t* out);
/* Whether this build decodes meshopt views (CMake GA_WITH_MESHOPT, default ON); without it every
 * ga__meshopt_decode returns false. */
bool ga__meshopt_supported(void);
#ifndef GA_WITH_MESHOPT
#define GA_WITH_MESHOPT 0
#endif

/* ---- the document (io/load.c, model/accessor.c, model/hierarchy.c, model/matrix.c) ----------- */

/* The document with its owner data. Allocated as one struct; `public_doc` is what the user sees. */
typedef struct ga_document_impl {
    ga_document doc;          /* must be first: (ga_document*) casts */
    ga_arena arena;           /* every array and string of the document */
    ga_allocator allocator;
    void* owned_file;         /* the whole file read by ga_load_file, or NULL */
    void** owned_blocks;      /* external buffers and decoded meshopt views */
    uint32_t owned_block_count, owned_block_capacity;
} ga_document_impl;

/* Returns a pointer to element 0 of accessor data (before sparse substitution) and its stride, or
 * NULL when the accessor has no buffer view or its data is not loaded. */
const uint8_t* ga__accessor_base(const ga_document* document, const ga_accessor* accessor, uint32_t* stride);

/* Hierarchy (model/hierarchy.c): computes parents from children, checks one parent / no cycle / scene
 * roots, and fills node_order (parents first) iteratively. Reports NODE_PARENT_OVERRIDE, NODE_LOOP,
 * SCENE_NON_ROOT_NODE. Returns GA_ERROR_INVALID_GLTF on any of them. */
ga_result ga__build_hierarchy(ga_document* document, ga_node* nodes, ga_arena* arena, ga_diag_sink* sink);

/* Decomposes a column-major affine matrix into T, R (unit quaternion) and S. Returns false when it is
 * not decomposable (zero scale axis, shear, projective row). */
bool ga__matrix_decompose(const float m[16], float t[3], float r[4], float s[3]);

/* Checks accessor bounds/structure against buffer views; called by load.c. */
ga_result ga__check_accessors(const ga_document* document, ga_diag_sink* sink);

/* ---- mesh validation (model/validate_mesh.c) ------------------------------------------------------ */

/* The validator's mesh checks, called by ga_validate: morph target attributes
 * (MESH_PRIMITIVE_MORPH_TARGET_NO_BASE_ACCESSOR, _INVALID_ATTRIBUTE_COUNT), POSITION bounds
 * (MESH_PRIMITIVE_POSITION_ACCESSOR_WITHOUT_BOUNDS), vertex/index bufferView usage
 * (BUFFER_VIEW_TARGET_OVERRIDE) and the skinning influence data (ACCESSOR_JOINTS_*,
 * ACCESSOR_WEIGHTS_*). Issues go to `sink` (its error count tells whether errors were found).
 * Returns GA_SUCCESS, or GA_ERROR_OUT_OF_MEMORY. Safe on partly built documents. */
ga_result ga__validate_mesh_data(const ga_document* document, ga_diag_sink* sink);

#endif /* GA_INTERNAL_H */
