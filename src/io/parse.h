/* The JSON-to-document parser (parse.c), used by the loader (load.c). */
#ifndef GA_PARSE_H
#define GA_PARSE_H

#include "io/json.h"

/* EXT_meshopt_compression / KHR_meshopt_compression data of one buffer view. */
typedef struct ga_meshopt_view {
    bool present; /* the extension is there and complete */
    int32_t buffer;
    uint64_t byte_offset, byte_length;
    uint32_t byte_stride, count;
    char mode[16], filter[16];
} ga_meshopt_view;

/* What the parser produces besides the public document: mutable views for the loader. */
typedef struct ga_parsed {
    ga_document* doc;
    ga_node* nodes;           /* = doc->nodes, writable */
    bool* accessor_usable;    /* per accessor: structure complete (type, component, count) */
    ga_meshopt_view* meshopt; /* per buffer view */
    ga_string* data_uris;     /* per buffer: a whole unescaped data: URI in the JSON text, or empty */
    ga_string* image_uris;    /* per image: its "uri" (data NULL when absent), for the loader's checks */
    uint32_t image_count;
    uint32_t counts[13]; /* element counts of every top-level collection */
    bool unsupported;    /* an unsupported extension is required */
} ga_parsed;

/* Fills out->doc from the tokens. Reports every schema problem; returns GA_ERROR_INVALID_GLTF when
 * one was an error (the document is still as complete as possible), GA_ERROR_OUT_OF_MEMORY,
 * GA_ERROR_LIMIT_EXCEEDED or GA_ERROR_UNSUPPORTED. */
ga_result ga__parse_document(const ga_json* json, ga_arena* arena, const ga_limits* limits, ga_diag_sink* sink,
                             ga_parsed* out);

/* Value tokens of the collections parse_objects.c reads (0 when absent or not an array). */
typedef struct ga_object_tokens {
    uint32_t materials, cameras, nodes;
    uint32_t root_extensions; /* the root "extensions" object */
    uint32_t texture_count;   /* for textureInfo.index */
} ga_object_tokens;

/* Materials, cameras, KHR_lights_punctual lights and node extensions into `doc` (parse_objects.c):
 * leniently, reporting wrong types without failing. Needs doc->node_count and extensionsUsed.
 * Returns GA_SUCCESS, GA_ERROR_OUT_OF_MEMORY or GA_ERROR_LIMIT_EXCEEDED (memory budget). */
ga_result ga__parse_animatable_objects(const ga_json* json, ga_arena* arena, const ga_limits* limits,
                                       ga_diag_sink* sink, const ga_object_tokens* tokens, ga_document* doc);

/* Gives every absent string of the document (data NULL during parsing and loading) the empty string. */
void ga__parse_fill_absent_strings(ga_parsed* parsed);

#endif
