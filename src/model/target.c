/* Channel target resolution (see target.h). A pointer is split into RFC 6901 reference tokens and
 * matched against a table of Object Model templates; adding an animatable property is adding a
 * row (and, for a new kind of object, a row in the object table). */
#include "model/target.h"

/* ---- tables --------------------------------------------------------------------------------- */

static const ga_target_template ga__templates[] = {
    { "/nodes/{}/translation", GA_TARGET_OBJECT_NODE, GA_VALUE_TYPE_FLOAT3, GA_PATH_TRANSLATION, 0 },
    { "/nodes/{}/rotation", GA_TARGET_OBJECT_NODE, GA_VALUE_TYPE_QUATERNION, GA_PATH_ROTATION, 0 },
    { "/nodes/{}/scale", GA_TARGET_OBJECT_NODE, GA_VALUE_TYPE_FLOAT3, GA_PATH_SCALE, 0 },
    { "/nodes/{}/weights", GA_TARGET_OBJECT_NODE, GA_VALUE_TYPE_FLOAT_ARRAY, GA_PATH_WEIGHTS, 0 },
    { "/nodes/{}/matrix", GA_TARGET_OBJECT_NODE, GA_VALUE_TYPE_NONE, GA_PATH_POINTER, GA_TEMPLATE_READ_ONLY },
    { "/nodes/{}/globalMatrix", GA_TARGET_OBJECT_NODE, GA_VALUE_TYPE_NONE, GA_PATH_POINTER, GA_TEMPLATE_READ_ONLY },
    { "/meshes/{}/weights", GA_TARGET_OBJECT_MESH, GA_VALUE_TYPE_FLOAT_ARRAY, GA_PATH_WEIGHTS, 0 },
};

/* How each kind of object is found and how failures are worded (the reasons of
 * KHR_ANIMATION_POINTER_UNRESOLVED_TARGET). Objects without template rows stay unmodelled. */
typedef struct ga_target_object_info {
    ga_target_object object;
    const char* collection;        /* "/nodes": the tokens before the object index */
    const char* out_of_range;      /* the index names no object */
    const char* not_property;      /* a property path of the wrong length */
    const char* not_animatable;    /* an unknown single-token property */
    const char* read_only;         /* a GA_TEMPLATE_READ_ONLY row */
    const char* empty_array;       /* a FLOAT_ARRAY row of an object without elements */
    ga_target_status empty_status; /* UNRESOLVED (with empty_array) or NO_MORPHS */
} ga_target_object_info;

static const ga_target_object_info ga__objects[] = {
    { GA_TARGET_OBJECT_NODE, "/nodes", "node index out of range", "not a node property",
      "not an animatable node property", "read-only node property", NULL, GA_TARGET_NO_MORPHS },
    { GA_TARGET_OBJECT_MESH, "/meshes", "mesh index out of range", "not an animatable mesh property",
      "not an animatable mesh property", "not an animatable mesh property", "the mesh has no morph targets",
      GA_TARGET_UNRESOLVED },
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
        if (row->object != info->object) continue;
        const char* part = ga__t_property_part(row, info);
        uint32_t matched = ga__t_match_prefix(part, t, property);
        if (matched == 0) continue;
        if (row->value_type == GA_VALUE_TYPE_FLOAT_ARRAY) {
            ga__t_resolve_array(d, info, row, t, property, index, out);
            return;
        }
        if (property + matched == t->count) {
            if (row->flags & GA_TEMPLATE_READ_ONLY)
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
    ga__t_clear(out, GA_TARGET_UNMODELLED);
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
        if (row->object != GA_TARGET_OBJECT_NODE || row->path != channel->path) continue;
        uint32_t node = (uint32_t)channel->node;
        /* classic weights resolve even without morph targets (0 components): the validator
         * reports that case on the channel itself */
        ga__t_fill(out, row, node, -1, ga__t_array_length(d, GA_TARGET_OBJECT_NODE, node));
        return;
    }
}

ga_accessor_type ga__target_accessor_type(const ga_resolved_target* target) {
    if (target->status != GA_TARGET_RESOLVED) return GA_TYPE_NONE;
    switch (target->value_type) {
    case GA_VALUE_TYPE_FLOAT2: return GA_TYPE_VEC2;
    case GA_VALUE_TYPE_FLOAT3: return GA_TYPE_VEC3;
    case GA_VALUE_TYPE_FLOAT4:
    case GA_VALUE_TYPE_QUATERNION: return GA_TYPE_VEC4;
    case GA_VALUE_TYPE_NONE: return GA_TYPE_NONE;
    default: return GA_TYPE_SCALAR; /* float, int, bool, and arrays: one scalar per element */
    }
}

bool ga__target_allows(const ga_resolved_target* target, ga_interpolation interpolation) {
    if (target->status != GA_TARGET_RESOLVED || (unsigned)interpolation > GA_INTERPOLATION_CUBICSPLINE) return false;
    return (target->interpolations >> (unsigned)interpolation) & 1u;
}
