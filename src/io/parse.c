/* JSON tokens -> ga_document. Schema checks (types, required properties, enums, ranges, references)
 * are reported with the Khronos validator's codes and JSON pointers. Parsing goes on after an error
 * so that one pass reports as much as possible; the loader fails if any error was reported. */
#include "io/parse.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* ---- parser state and JSON pointer path ------------------------------------------------------ */

typedef struct parser {
    const ga_json* json;
    ga_arena* arena;
    ga_diag_sink* sink;
    ga_parsed* out;
    const ga_limits* limits;
    /* The JSON pointer of the current value, as segments: written out only when something is
     * reported (ga__pointer_at), not for every element parsed. A text segment points at a string
     * that outlives its push (a literal, or the caller's buffer until the matching pop). */
    struct {
        const char* text; /* NULL: the decimal index */
        uint32_t index;
    } segments[64];
    unsigned depth;
    uint32_t* marks; /* scratch for duplicate detection (stamp per node) */
    uint32_t mark_stamp;
    uint32_t mark_size;
    bool out_of_memory;
    bool limit_hit;
} parser;

static const ga_json_token* ga__tok(const parser* p, uint32_t i) { return &p->json->tokens[i]; }
static ga_json_type ga__type_of(const parser* p, uint32_t i) { return (ga_json_type)ga__tok(p, i)->type; }

/* Decimal text of v into out (>= 11 bytes, NUL-terminated); far cheaper than snprintf, which ran
 * for every element of every array. */
static void ga__u32_text(char* out, uint32_t v) {
    char digits[10];
    size_t n = 0;
    do {
        digits[n++] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v);
    for (size_t i = 0; i < n; i++) out[i] = digits[n - 1 - i];
    out[n] = 0;
}

static void ga__path_push(parser* p, const char* segment) {
    if (p->depth < 64) {
        p->segments[p->depth].text = segment;
        p->segments[p->depth].index = 0;
    }
    p->depth++;
}

static void ga__path_push_index(parser* p, uint32_t index) {
    if (p->depth < 64) {
        p->segments[p->depth].text = NULL;
        p->segments[p->depth].index = index;
    }
    p->depth++;
}

static void ga__path_pop(parser* p) {
    if (p->depth) p->depth--;
}

/* Appends "/" + segment at *length, truncated to size - 1 bytes (as snprintf did). */
static void ga__path_append(char* buffer, size_t size, size_t* length, const char* segment) {
    size_t room = size - 1 - *length;
    size_t n = strlen(segment) + 1;
    if (n > room) n = room;
    if (n) {
        buffer[*length] = '/';
        memcpy(buffer + *length + 1, segment, n - 1);
        *length += n;
    }
    buffer[*length] = 0;
}

/* The current path with an optional extra segment: the path alone is at most 511 bytes, the
 * whole at most size - 1 (the bounds of the former eagerly built path). */
static const char* ga__pointer_at(parser* p, const char* leaf, char* buffer, size_t size) {
    char path[512];
    size_t length = 0;
    path[0] = 0;
    unsigned depth = p->depth < 64 ? p->depth : 64;
    for (unsigned i = 0; i < depth; i++) {
        char index[16];
        const char* segment = p->segments[i].text;
        if (!segment) {
            ga__u32_text(index, p->segments[i].index);
            segment = index;
        }
        ga__path_append(path, sizeof path, &length, segment);
    }
    if (leaf) snprintf(buffer, size, "%s/%s", path, leaf);
    else snprintf(buffer, size, "%s", path);
    return buffer;
}

#define REPORT(p, severity, code, leaf, ...)                                                                           \
    do {                                                                                                               \
        char report_pointer_[640];                                                                                     \
        ga__report((p)->sink, severity, code, ga__pointer_at(p, leaf, report_pointer_, sizeof report_pointer_),        \
                   __VA_ARGS__);                                                                                       \
    } while (0)
#define ERROR_AT(p, code, leaf, ...) REPORT(p, GA_SEVERITY_ERROR, code, leaf, __VA_ARGS__)

/* ---- iteration over objects and arrays ------------------------------------------------------- */

typedef ga_json_members member_iter;

static member_iter ga__members(const parser* p, uint32_t object) { return ga__json_members(p->json, object); }
static bool ga__members_next(const parser* p, member_iter* it) { return ga__json_next_member(p->json, it); }

typedef struct element_iter {
    uint32_t token, next, index, count;
} element_iter;

static element_iter ga__elements(const parser* p, uint32_t array) {
    element_iter it = {0, array + 1, 0, ga__tok(p, array)->size};
    return it;
}

static bool ga__elements_next(const parser* p, element_iter* it) {
    if (it->index >= it->count) return false;
    it->token = it->next;
    it->next = ga__tok(p, it->token)->next;
    it->index++;
    return true;
}

static bool ga__key_is(const parser* p, uint32_t key, const char* name) { return ga__json_equals(p->json, key, name); }

/* Index in `names` of an enum-like string value written without escapes, or -1 (then the caller
 * decodes the string: escapes, unknown values and their messages take the general path). No copy. */
static int ga__plain_string_index(const parser* p, uint32_t value, const char* const* names, int count) {
    const ga_json_token* t = ga__tok(p, value);
    if (t->type != GA_JSON_STRING || t->escaped) return -1;
    size_t n = t->end - t->start;
    for (int i = 0; i < count; i++)
        if (strlen(names[i]) == n && memcmp(p->json->text + t->start, names[i], n) == 0) return i;
    return -1;
}

/* Key text for messages (keys are short; truncated at 63 bytes). */
static const char* ga__key_text(const parser* p, uint32_t key, char* buffer, size_t size) {
    const ga_json_token* t = ga__tok(p, key);
    size_t n = t->end - t->start;
    if (n >= size) n = size - 1;
    memcpy(buffer, p->json->text + t->start, n);
    buffer[n] = 0;
    return buffer;
}

/* Value token of member `name` of an object (0 when absent). */
static uint32_t ga__find_member(const parser* p, uint32_t object, const char* name) {
    member_iter it = ga__members(p, object);
    uint32_t found = 0;
    while (ga__members_next(p, &it))
        if (ga__key_is(p, it.key, name)) found = it.value; /* last one wins, like the spec says */
    return found;
}

static void ga__unexpected_property(parser* p, uint32_t key) {
    char name[64];
    ga__key_text(p, key, name, sizeof name);
    REPORT(p, GA_SEVERITY_WARNING, "UNEXPECTED_PROPERTY", name, "Unexpected property.");
}

static void ga__missing_property(parser* p, const char* name) {
    ERROR_AT(p, "UNDEFINED_PROPERTY", NULL, "Property '%s' must be defined.", name);
}

static const char* ga__json_type_name(ga_json_type type) {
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

static void ga__type_mismatch(parser* p, uint32_t value, const char* leaf, const char* expected) {
    ERROR_AT(p, "TYPE_MISMATCH", leaf, "Type mismatch. Property value of type '%s' is not a '%s'.",
             ga__json_type_name(ga__type_of(p, value)), expected);
}

/* ---- scalar readers -------------------------------------------------------------------------- */

/* Exact unsigned integer value of a number token: digits parsed with overflow saturation; values with
 * fraction or exponent accepted when integral (spec: "1e0" and "2.0" are integers). */
typedef enum int_status { INT_OK, INT_NOT_INTEGER, INT_NEGATIVE, INT_TOO_BIG } int_status;

#if defined(__GNUC__) || defined(__clang__)
#    define GA__NOINLINE __attribute__((noinline))
#else
#    define GA__NOINLINE
#endif

/* Signs, overflow, exponents and fractions (out of line: the fast path below stays small). */
static GA__NOINLINE int_status ga__number_as_u64_slow(const parser* p, uint32_t token, uint64_t* out) {
    const ga_json_token* t = ga__tok(p, token);
    const char* s = p->json->text + t->start;
    size_t n = t->end - t->start;
    size_t i = 0;
    bool negative = n > 0 && s[0] == '-';
    if (negative) i = 1;
    uint64_t v = 0;
    bool overflow = false;
    size_t digits_start = i;
    while (i < n && s[i] >= '0' && s[i] <= '9') {
        uint64_t d = (uint64_t)(s[i] - '0');
        if (v > (UINT64_MAX - d) / 10) overflow = true;
        else v = v * 10 + d;
        i++;
    }
    if (i == n && i > digits_start) {
        if (negative) {
            *out = 0;
            return v == 0 ? INT_OK : INT_NEGATIVE;
        }
        *out = overflow ? UINT64_MAX : v;
        return overflow ? INT_TOO_BIG : INT_OK;
    }
    double d;
    ga__json_number(p->json, token, &d);
    if (!isfinite(d)) return INT_TOO_BIG;
    if (d != floor(d)) return INT_NOT_INTEGER;
    if (d < 0) return INT_NEGATIVE;
    if (d >= 18446744073709551616.0) {
        *out = UINT64_MAX;
        return INT_TOO_BIG;
    }
    *out = (uint64_t)d;
    return INT_OK;
}

static inline int_status ga__number_as_u64(const parser* p, uint32_t token, uint64_t* out) {
    const ga_json_token* t = ga__tok(p, token);
    if (t->number_kind == GA_JSON_NUMBER_U32) { /* converted by the tokenizer (callers checked the type) */
        *out = t->number;
        return INT_OK;
    }
    const char* s = p->json->text + t->start;
    size_t n = t->end - t->start;
    if (n - 1u < 19u) { /* the usual index or count: 1 to 19 plain digits, which cannot overflow */
        uint64_t v = 0;
        size_t k = 0;
        for (unsigned d; k < n && (d = (unsigned)(unsigned char)s[k] - '0') < 10u; k++) v = v * 10u + d;
        if (k == n) {
            *out = v;
            return INT_OK;
        }
    }
    return ga__number_as_u64_slow(p, token, out);
}

/* An index into a collection of `count` objects. Reports and returns false when invalid. */
static bool ga__read_index(parser* p, uint32_t value, const char* leaf, uint32_t count, int32_t* out) {
    *out = -1;
    if (ga__type_of(p, value) != GA_JSON_NUMBER) {
        ga__type_mismatch(p, value, leaf, "integer");
        return false;
    }
    uint64_t v;
    int_status status = ga__number_as_u64(p, value, &v);
    if (status == INT_NOT_INTEGER || status == INT_NEGATIVE) {
        ERROR_AT(p, "INVALID_INDEX", leaf, "Index must be a non-negative integer.");
        return false;
    }
    if (status == INT_TOO_BIG || v >= count) {
        const ga_json_token* t = ga__tok(p, value);
        ERROR_AT(p, "UNRESOLVED_REFERENCE", leaf, "Unresolved reference: %.*s.", (int)(t->end - t->start),
                 p->json->text + t->start);
        return false;
    }
    *out = (int32_t)v;
    return true;
}

/* Reports VALUE_NOT_IN_RANGE quoting the number as written; returns false. */
static bool ga__value_out_of_range(parser* p, uint32_t value, const char* leaf) {
    const ga_json_token* t = ga__tok(p, value);
    ERROR_AT(p, "VALUE_NOT_IN_RANGE", leaf, "Value %.*s is out of range.", (int)(t->end - t->start),
             p->json->text + t->start);
    return false;
}

/* A non-negative integer >= minimum. Saturates at UINT64_MAX (later bound checks then fail). */
static bool ga__read_u64(parser* p, uint32_t value, const char* leaf, uint64_t minimum, uint64_t* out) {
    if (ga__type_of(p, value) != GA_JSON_NUMBER) {
        ga__type_mismatch(p, value, leaf, "integer");
        return false;
    }
    uint64_t v = 0;
    int_status status = ga__number_as_u64(p, value, &v);
    if (status == INT_NOT_INTEGER) {
        ga__type_mismatch(p, value, leaf, "integer");
        return false;
    }
    if (status == INT_NEGATIVE || v < minimum) return ga__value_out_of_range(p, value, leaf);
    *out = v;
    return true;
}

static bool ga__read_number(parser* p, uint32_t value, const char* leaf, double* out) {
    if (ga__type_of(p, value) != GA_JSON_NUMBER) {
        ga__type_mismatch(p, value, leaf, "number");
        return false;
    }
    ga__json_number(p->json, value, out);
    if (!isfinite(*out)) return ga__value_out_of_range(p, value, leaf);
    return true;
}

static bool ga__read_bool(parser* p, uint32_t value, const char* leaf, int* out) {
    ga_json_type type = ga__type_of(p, value);
    if (type != GA_JSON_TRUE && type != GA_JSON_FALSE) {
        ga__type_mismatch(p, value, leaf, "boolean");
        return false;
    }
    *out = type == GA_JSON_TRUE;
    return true;
}

static bool ga__read_string(parser* p, uint32_t value, const char* leaf, ga_string* out) {
    if (ga__type_of(p, value) != GA_JSON_STRING) {
        ga__type_mismatch(p, value, leaf, "string");
        return false;
    }
    if (!ga__json_string(p->json, value, p->arena, out)) {
        p->out_of_memory = true;
        return false;
    }
    return true;
}

/* Raw JSON text of any value (for extras). */
static bool ga__read_raw(parser* p, uint32_t value, ga_string* out) {
    const ga_json_token* t = ga__tok(p, value);
    size_t start = t->start, end = t->end;
    if (t->type == GA_JSON_STRING) {
        start--;
        end++;
    }
    char* copy = ga__arena_strndup(p->arena, p->json->text + start, end - start);
    if (!copy) {
        p->out_of_memory = true;
        return false;
    }
    out->data = copy;
    out->length = end - start;
    return true;
}

static bool ga__expect_array(parser* p, uint32_t value, const char* leaf, bool non_empty) {
    if (ga__type_of(p, value) != GA_JSON_ARRAY) {
        ga__type_mismatch(p, value, leaf, "array");
        return false;
    }
    if (non_empty && ga__tok(p, value)->size == 0) {
        ERROR_AT(p, "EMPTY_ENTITY", leaf, "Entity cannot be empty.");
        return false;
    }
    if (p->limits->max_elements && ga__tok(p, value)->size > p->limits->max_elements) {
        ERROR_AT(p, "LIMIT_ELEMENTS", leaf, "Array of %u elements exceeds the limit of %llu.", ga__tok(p, value)->size,
                 (unsigned long long)p->limits->max_elements);
        p->limit_hit = true;
        return false;
    }
    return true;
}

static bool ga__expect_object(parser* p, uint32_t value, const char* leaf) {
    if (ga__type_of(p, value) != GA_JSON_OBJECT) {
        ga__type_mismatch(p, value, leaf, "object");
        return false;
    }
    return true;
}

/* Reads every element of a number array into out[]; non-numbers and non-finite values are reported
 * at their own index and leave their slot untouched. */
static bool ga__read_float_elements(parser* p, uint32_t value, const char* leaf, float* out) {
    /* The usual array: numbers the tokenizer converted, next to each other (no nested values), so
     * no path segment is pushed unless some element needs the general loop below. */
    uint32_t n = ga__tok(p, value)->size, k = 0;
    const ga_json_token* first = ga__tok(p, value + 1);
    for (; k < n; k++) {
        const ga_json_token* t = first + k;
        if (t->type != GA_JSON_NUMBER) break;
        if (t->number_kind == GA_JSON_NUMBER_FLOAT) memcpy(&out[k], &t->number, sizeof(float));
        else if (t->number_kind == GA_JSON_NUMBER_U32) out[k] = (float)t->number;
        else break;
    }
    if (k == n) return true;
    ga__path_push(p, leaf);
    bool ok = true;
    element_iter it = ga__elements(p, value);
    while (ga__elements_next(p, &it)) {
        const ga_json_token* t = ga__tok(p, it.token);
        if (t->type == GA_JSON_NUMBER && t->number_kind == GA_JSON_NUMBER_FLOAT) { /* converted by the tokenizer */
            memcpy(&out[it.index - 1], &t->number, sizeof(float));
            continue;
        }
        double d = 0;
        if (ga__type_of(p, it.token) == GA_JSON_NUMBER && ga__json_number(p->json, it.token, &d) && isfinite(d)) {
            out[it.index - 1] = (float)d;
            continue;
        }
        char index[16]; /* the pointer segment, only written when there is something to report */
        ga__u32_text(index, it.index - 1);
        if (ga__type_of(p, it.token) != GA_JSON_NUMBER) {
            ERROR_AT(p, "ARRAY_TYPE_MISMATCH", index, "Type mismatch. Array element is not a 'number'.");
            ok = false;
        } else if (ga__read_number(p, it.token, index, &d)) {
            out[it.index - 1] = (float)d;
        } else {
            ok = false;
        }
    }
    ga__path_pop(p);
    return ok;
}

/* A fixed-length float array (translation, rotation, scale, matrix). */
static bool ga__read_float_array(parser* p, uint32_t value, const char* leaf, uint32_t length, float* out) {
    if (!ga__expect_array(p, value, leaf, false)) return false;
    if (ga__tok(p, value)->size != length) {
        ERROR_AT(p, "ARRAY_LENGTH_NOT_IN_LIST", leaf, "Invalid array length %u. Valid lengths are: (%u).",
                 ga__tok(p, value)->size, length);
        return false;
    }
    return ga__read_float_elements(p, value, leaf, out);
}

/* A variable-length float array (weights). */
static bool ga__read_float_list(parser* p, uint32_t value, const char* leaf, const float** out, uint32_t* count) {
    if (!ga__expect_array(p, value, leaf, true)) return false;
    uint32_t n = ga__tok(p, value)->size;
    float* values = (float*)ga__arena_array(p->arena, n, sizeof(float));
    if (!values) {
        p->out_of_memory = true;
        return false;
    }
    *out = values;
    *count = n;
    return ga__read_float_elements(p, value, leaf, values);
}

/* An array of indices into a collection, optionally with unique elements (DUPLICATE_ELEMENTS).
 * Invalid entries are dropped (and reported). */
static bool ga__read_index_list(parser* p, uint32_t value, const char* leaf, uint32_t limit, bool unique,
                                const uint32_t** out, uint32_t* count) {
    *out = NULL;
    *count = 0;
    if (!ga__expect_array(p, value, leaf, true)) return false;
    uint32_t n = ga__tok(p, value)->size;
    uint32_t* indices = (uint32_t*)ga__arena_array(p->arena, n, sizeof(uint32_t));
    if (!indices) {
        p->out_of_memory = true;
        return false;
    }
    bool ok = true;
    uint32_t stamp = 0;
    if (unique && p->marks) stamp = ++p->mark_stamp;
    /* The usual list: valid indices the tokenizer converted, next to each other; the general loop
     * below (which pushes the path and reports) takes over at the first element that is not. */
    uint32_t kept = 0;
    const ga_json_token* first = ga__tok(p, value + 1);
    for (; kept < n; kept++) {
        const ga_json_token* t = first + kept;
        if (t->type != GA_JSON_NUMBER || t->number_kind != GA_JSON_NUMBER_U32 || t->number >= limit ||
            t->number > INT32_MAX)
            break;
        if (unique && p->marks && t->number < p->mark_size) {
            if (p->marks[t->number] == stamp) break;
            p->marks[t->number] = stamp;
        }
        indices[kept] = t->number;
    }
    if (kept == n) {
        *out = indices;
        *count = kept;
        return ok;
    }
    ga__path_push(p, leaf);
    element_iter it = ga__elements(p, value);
    for (uint32_t skipped = 0; skipped < kept; skipped++) ga__elements_next(p, &it);
    while (ga__elements_next(p, &it)) {
        char index[16];
        ga__u32_text(index, it.index - 1);
        int32_t v;
        if (!ga__read_index(p, it.token, index, limit, &v)) {
            ok = false;
            continue;
        }
        if (unique && p->marks && (uint32_t)v < p->mark_size) {
            if (p->marks[v] == stamp) {
                ERROR_AT(p, "DUPLICATE_ELEMENTS", index, "Duplicate element.");
                ok = false;
                continue;
            }
            p->marks[v] = stamp;
        }
        indices[kept++] = (uint32_t)v;
    }
    ga__path_pop(p);
    *out = indices;
    *count = kept;
    return ok;
}

static bool ga__string_in(const ga_string* list, uint32_t count, const char* s);

static bool ga__key_in_list(const parser* p, uint32_t key, const ga_string* list, uint32_t count) {
    const ga_json_token* t = ga__tok(p, key);
    size_t n = t->end - t->start;
    if (t->escaped) return false; /* extension names are plain ASCII */
    for (uint32_t i = 0; i < count; i++)
        if (list[i].length == n && memcmp(list[i].data, p->json->text + t->start, n) == 0) return true;
    return false;
}

/* The validator's checks of an "extensions" object (at the current path): each extension must be
 * declared in extensionsUsed (UNDECLARED_EXTENSION) and be an object (TYPE_MISMATCH; not for
 * `parsed_here`, whose parser reports it); KHR_mesh_quantization defines no extension objects
 * (UNEXPECTED_EXTENSION_OBJECT when it is declared). Returns false when `value` is not an object. */
static bool ga__check_extension_objects(parser* p, uint32_t value, const char* parsed_here_1,
                                        const char* parsed_here_2) {
    if (!ga__expect_object(p, value, "extensions")) return false;
    const ga_document* doc = p->out->doc;
    ga__path_push(p, "extensions");
    member_iter it = ga__members(p, value);
    while (ga__members_next(p, &it)) {
        char name[64];
        ga__key_text(p, it.key, name, sizeof name);
        bool declared = ga__key_in_list(p, it.key, doc->extensions_used, doc->extensions_used_count);
        if (!declared) ERROR_AT(p, "UNDECLARED_EXTENSION", name, "Extension is not declared in extensionsUsed.");
        bool parsed_here = (parsed_here_1 && ga__key_is(p, it.key, parsed_here_1)) ||
                           (parsed_here_2 && ga__key_is(p, it.key, parsed_here_2));
        if (!parsed_here && ga__type_of(p, it.value) != GA_JSON_OBJECT) ga__type_mismatch(p, it.value, name, "object");
        if (declared && ga__key_is(p, it.key, "KHR_mesh_quantization"))
            ERROR_AT(p, "UNEXPECTED_EXTENSION_OBJECT", name, "Unexpected location for this extension.");
    }
    ga__path_pop(p);
    return true;
}

/* Shared "name" / "extras" / "extensions" handling. Returns true when the key was consumed. */
static bool ga__common_member(parser* p, uint32_t key, uint32_t value, ga_string* name, ga_string* extras) {
    if (name && ga__key_is(p, key, "name")) {
        ga__read_string(p, value, "name", name);
        return true;
    }
    if (ga__key_is(p, key, "extras")) {
        if (extras) ga__read_raw(p, value, extras);
        return true;
    }
    if (ga__key_is(p, key, "extensions")) {
        ga__check_extension_objects(p, value, NULL, NULL);
        return true;
    }
    return false;
}

/* ---- top-level collections -------------------------------------------------------------------- */

enum collection {
    COL_SCENES,
    COL_NODES,
    COL_MESHES,
    COL_SKINS,
    COL_ACCESSORS,
    COL_BUFFER_VIEWS,
    COL_BUFFERS,
    COL_ANIMATIONS,
    COL_CAMERAS,
    COL_MATERIALS,
    COL_TEXTURES,
    COL_IMAGES,
    COL_SAMPLERS,
    COL_COUNT
};

static const char* const collection_names[COL_COUNT] = {"scenes",      "nodes",   "meshes",     "skins",   "accessors",
                                                        "bufferViews", "buffers", "animations", "cameras", "materials",
                                                        "textures",    "images",  "samplers"};

typedef struct root_tokens {
    uint32_t collection[COL_COUNT]; /* value token, 0 = absent (token 0 is the root itself) */
    uint32_t count[COL_COUNT];      /* usable element count (0 when absent or not an array) */
    uint32_t asset, scene, extensions_used, extensions_required, extensions, extras;
} root_tokens;

/* ---- asset ------------------------------------------------------------------------------------ */

static bool ga__parse_version(const ga_string* s, unsigned* major, unsigned* minor) {
    /* ^[0-9]+\.[0-9]+$ */
    const char* c = s->data;
    size_t i = 0, n = s->length;
    unsigned long a = 0, b = 0;
    size_t start = i;
    while (i < n && c[i] >= '0' && c[i] <= '9' && a < 100000) a = a * 10 + (unsigned long)(c[i++] - '0');
    if (i == start || i >= n || c[i] != '.') return false;
    i++;
    start = i;
    while (i < n && c[i] >= '0' && c[i] <= '9' && b < 100000) b = b * 10 + (unsigned long)(c[i++] - '0');
    if (i == start || i != n) return false;
    *major = (unsigned)a;
    *minor = (unsigned)b;
    return true;
}

static void ga__parse_asset(parser* p, uint32_t value) {
    ga_asset* asset = &p->out->doc->asset;
    ga__path_push(p, "asset");
    if (!ga__expect_object(p, value, NULL)) {
        ga__path_pop(p);
        return;
    }
    bool has_version = false;
    member_iter it = ga__members(p, value);
    while (ga__members_next(p, &it)) {
        if (ga__key_is(p, it.key, "version")) has_version = ga__read_string(p, it.value, "version", &asset->version);
        else if (ga__key_is(p, it.key, "minVersion")) ga__read_string(p, it.value, "minVersion", &asset->min_version);
        else if (ga__key_is(p, it.key, "generator")) ga__read_string(p, it.value, "generator", &asset->generator);
        else if (ga__key_is(p, it.key, "copyright")) ga__read_string(p, it.value, "copyright", &asset->copyright);
        else if (!ga__common_member(p, it.key, it.value, NULL, NULL)) ga__unexpected_property(p, it.key);
    }
    if (!has_version) {
        if (!asset->version.data) ga__missing_property(p, "version");
        ga__path_pop(p);
        return;
    }
    unsigned major = 0, minor = 0;
    if (!ga__parse_version(&asset->version, &major, &minor)) {
        ERROR_AT(p, "PATTERN_MISMATCH", "version", "Value '%s' does not match regexp pattern '^[0-9]+\\.[0-9]+$'.",
                 asset->version.data);
    } else if (major != 2) {
        ERROR_AT(p, "UNKNOWN_ASSET_MAJOR_VERSION", "version", "Unknown glTF major asset version: %u.", major);
    } else if (minor > 0) {
        REPORT(p, GA_SEVERITY_WARNING, "UNKNOWN_ASSET_MINOR_VERSION", "version",
               "Unknown glTF minor asset version: %u.", minor);
    }
    if (asset->min_version.data) {
        unsigned min_major = 0, min_minor = 0;
        if (!ga__parse_version(&asset->min_version, &min_major, &min_minor)) {
            ERROR_AT(p, "PATTERN_MISMATCH", "minVersion",
                     "Value '%s' does not match regexp pattern '^[0-9]+\\.[0-9]+$'.", asset->min_version.data);
        } else if (min_major > major || (min_major == major && min_minor > minor)) {
            ERROR_AT(p, "ASSET_MIN_VERSION_GREATER_THAN_VERSION", "minVersion",
                     "Asset minVersion '%s' is greater than version '%s'.", asset->min_version.data,
                     asset->version.data);
        }
    }
    ga__path_pop(p);
}

/* ---- extensions bookkeeping ------------------------------------------------------------------ */

static void ga__parse_extension_list(parser* p, uint32_t value, const char* leaf, const ga_string** out,
                                     uint32_t* count) {
    ga__path_push(p, leaf);
    if (!ga__expect_array(p, value, NULL, false)) {
        ga__path_pop(p);
        return;
    }
    uint32_t n = ga__tok(p, value)->size;
    ga_string* names = (ga_string*)ga__arena_array(p->arena, n, sizeof(ga_string));
    if (!names) {
        p->out_of_memory = true;
        ga__path_pop(p);
        return;
    }
    uint32_t kept = 0;
    element_iter it = ga__elements(p, value);
    while (ga__elements_next(p, &it)) {
        char index[16];
        ga__u32_text(index, it.index - 1);
        if (ga__type_of(p, it.token) != GA_JSON_STRING) {
            ERROR_AT(p, "ARRAY_TYPE_MISMATCH", index, "Type mismatch. Array element is not a 'string'.");
            continue;
        }
        ga_string name;
        if (!ga__read_string(p, it.token, index, &name)) continue;
        bool duplicate = false;
        for (uint32_t k = 0; k < kept && !duplicate; k++)
            duplicate = names[k].length == name.length && memcmp(names[k].data, name.data, name.length) == 0;
        if (duplicate) {
            ERROR_AT(p, "DUPLICATE_ELEMENTS", index, "Duplicate element.");
            continue;
        }
        names[kept++] = name;
    }
    *out = names;
    *count = kept;
    ga__path_pop(p);
}

static bool ga__string_in(const ga_string* list, uint32_t count, const char* s) {
    size_t n = strlen(s);
    for (uint32_t i = 0; i < count; i++)
        if (list[i].length == n && memcmp(list[i].data, s, n) == 0) return true;
    return false;
}

/* Extensions gltfanim implements, and ones that cannot change animation results (materials,
 * textures, lights, mesh geometry compression: gltfanim never reads those parts). */
static bool ga__extension_supported(const ga_string* name) {
    static const char* const supported[] = {
        "KHR_mesh_quantization", "EXT_meshopt_compression",    "KHR_meshopt_compression", "KHR_animation_pointer",
        "KHR_texture_transform", "KHR_texture_basisu",         "EXT_texture_webp",        "EXT_texture_avif",
        "KHR_lights_punctual",   "KHR_draco_mesh_compression", "KHR_materials_variants",  "EXT_mesh_gpu_instancing",
        "KHR_node_visibility"};
    for (size_t i = 0; i < sizeof supported / sizeof supported[0]; i++) {
        size_t n = strlen(supported[i]);
        if (name->length == n && memcmp(name->data, supported[i], n) == 0) return true;
    }
    return name->length > 14 && memcmp(name->data, "KHR_materials_", 14) == 0;
}

static void ga__check_extensions(parser* p) {
    ga_document* doc = p->out->doc;
    for (uint32_t i = 0; i < doc->extensions_required_count; i++) {
        const ga_string* name = &doc->extensions_required[i];
        char leaf[32];
        snprintf(leaf, sizeof leaf, "extensionsRequired/%u", i);
        bool used = ga__string_in(doc->extensions_used, doc->extensions_used_count, name->data);
        if (!used)
            ERROR_AT(p, "UNUSED_EXTENSION_REQUIRED", leaf, "Unused extension '%s' cannot be required.", name->data);
        /* An unused required extension is the validator's UNUSED_EXTENSION_REQUIRED alone; gltfanim
         * still cannot honour it, so the load fails as unsupported all the same. */
        if (!ga__extension_supported(name) && !used) p->out->unsupported = true;
        else if (!ga__extension_supported(name)) {
            ERROR_AT(p, "UNSUPPORTED_EXTENSION_REQUIRED", leaf,
                     "Extension '%s' is required but not supported by gltfanim.", name->data);
            p->out->unsupported = true;
        }
    }
    for (uint32_t i = 0; i < doc->extensions_used_count; i++) {
        const ga_string* name = &doc->extensions_used[i];
        char leaf[32];
        snprintf(leaf, sizeof leaf, "extensionsUsed/%u", i);
        if (!ga__extension_supported(name))
            REPORT(p, GA_SEVERITY_INFO, "UNSUPPORTED_EXTENSION", leaf,
                   "Cannot validate an extension as it is not supported: '%s'.", name->data);
        /* The validator's one extension that must be required (it changes how attributes are read). */
        if (strcmp(name->data, "KHR_mesh_quantization") == 0 &&
            !ga__string_in(doc->extensions_required, doc->extensions_required_count, name->data))
            ERROR_AT(p, "NON_REQUIRED_EXTENSION", leaf, "Extension '%s' cannot be optional.", name->data);
    }
}

/* ---- buffers and buffer views ----------------------------------------------------------------- */

/* A data: URI without escapes is decoded straight from the JSON text (no copy of a payload that may
 * be most of the file); the document keeps only its header up to the comma. */
static void ga__read_buffer_uri(parser* p, uint32_t value, uint32_t index, ga_buffer* buffer) {
    const ga_json_token* t = ga__tok(p, value);
    const char* text = p->json->text + t->start;
    size_t n = t->end - t->start;
    const char* comma = t->type == GA_JSON_STRING && !t->escaped && n > 5 && memcmp(text, "data:", 5) == 0
                            ? (const char*)memchr(text, ',', n)
                            : NULL;
    if (!comma) {
        ga__read_string(p, value, "uri", &buffer->uri);
        return;
    }
    size_t header = (size_t)(comma - text) + 1;
    char* copy = ga__arena_strndup(p->arena, text, header);
    if (!copy) {
        p->out_of_memory = true;
        return;
    }
    buffer->uri.data = copy;
    buffer->uri.length = header;
    p->out->data_uris[index].data = text;
    p->out->data_uris[index].length = n;
}

static void ga__parse_buffer(parser* p, uint32_t value, uint32_t index, ga_buffer* buffer) {
    bool has_length = false;
    member_iter it = ga__members(p, value);
    while (ga__members_next(p, &it)) {
        if (ga__key_is(p, it.key, "uri")) ga__read_buffer_uri(p, it.value, index, buffer);
        else if (ga__key_is(p, it.key, "byteLength"))
            has_length = ga__read_u64(p, it.value, "byteLength", 1, &buffer->byte_length);
        else if (!ga__common_member(p, it.key, it.value, &buffer->name, NULL)) ga__unexpected_property(p, it.key);
    }
    if (!has_length && !buffer->byte_length) {
        bool present = false;
        member_iter again = ga__members(p, value);
        while (ga__members_next(p, &again)) present |= ga__key_is(p, again.key, "byteLength");
        if (!present) ga__missing_property(p, "byteLength");
    }
}

static void ga__parse_meshopt_extension(parser* p, uint32_t value, uint32_t buffer_count, ga_meshopt_view* m) {
    if (!ga__expect_object(p, value, NULL)) return;
    bool has_buffer = false, has_length = false, has_stride = false, has_count = false, has_mode = false;
    member_iter it = ga__members(p, value);
    while (ga__members_next(p, &it)) {
        if (ga__key_is(p, it.key, "buffer"))
            has_buffer = ga__read_index(p, it.value, "buffer", buffer_count, &m->buffer);
        else if (ga__key_is(p, it.key, "byteOffset")) ga__read_u64(p, it.value, "byteOffset", 0, &m->byte_offset);
        else if (ga__key_is(p, it.key, "byteLength"))
            has_length = ga__read_u64(p, it.value, "byteLength", 1, &m->byte_length);
        else if (ga__key_is(p, it.key, "byteStride")) {
            uint64_t v = 0;
            has_stride = ga__read_u64(p, it.value, "byteStride", 1, &v);
            m->byte_stride = v > 256 ? 0 : (uint32_t)v;
        } else if (ga__key_is(p, it.key, "count")) {
            uint64_t v = 0;
            has_count = ga__read_u64(p, it.value, "count", 1, &v);
            if (v > UINT32_MAX) {
                ERROR_AT(p, "VALUE_NOT_IN_RANGE", "count", "Value is out of range.");
                has_count = false;
            }
            m->count = (uint32_t)v;
        } else if (ga__key_is(p, it.key, "mode")) {
            ga_string mode;
            if (ga__read_string(p, it.value, "mode", &mode)) {
                has_mode = true;
                snprintf(m->mode, sizeof m->mode, "%s", mode.data);
            }
        } else if (ga__key_is(p, it.key, "filter")) {
            ga_string filter;
            if (ga__read_string(p, it.value, "filter", &filter))
                snprintf(m->filter, sizeof m->filter, "%s", filter.data);
        } else if (!ga__common_member(p, it.key, it.value, NULL, NULL)) ga__unexpected_property(p, it.key);
    }
    if (!m->filter[0]) snprintf(m->filter, sizeof m->filter, "NONE");
    if (!has_buffer) ga__missing_property(p, "buffer");
    if (!has_length) ga__missing_property(p, "byteLength");
    if (!has_stride) ga__missing_property(p, "byteStride");
    if (!has_count) ga__missing_property(p, "count");
    if (!has_mode) ga__missing_property(p, "mode");
    m->present = has_buffer && has_length && has_stride && has_count && has_mode && m->byte_stride > 0;
}

static void ga__parse_buffer_view_extensions(parser* p, uint32_t value, uint32_t index) {
    if (!ga__check_extension_objects(p, value, "EXT_meshopt_compression", "KHR_meshopt_compression")) return;
    ga__path_push(p, "extensions");
    member_iter it = ga__members(p, value);
    while (ga__members_next(p, &it)) {
        if (ga__key_is(p, it.key, "EXT_meshopt_compression") || ga__key_is(p, it.key, "KHR_meshopt_compression")) {
            char name[64];
            ga__path_push(p, ga__key_text(p, it.key, name, sizeof name));
            ga__parse_meshopt_extension(p, it.value, p->out->doc->buffer_count, &p->out->meshopt[index]);
            ga__path_pop(p);
        }
    }
    ga__path_pop(p);
}

static void ga__parse_buffer_view(parser* p, uint32_t value, uint32_t index, ga_buffer_view* view) {
    bool has_buffer = false, has_length = false, has_stride = false;
    uint64_t target = 0;
    view->buffer = -1;
    member_iter it = ga__members(p, value);
    while (ga__members_next(p, &it)) {
        if (ga__key_is(p, it.key, "buffer"))
            has_buffer = ga__read_index(p, it.value, "buffer", p->out->doc->buffer_count, &view->buffer) || true;
        else if (ga__key_is(p, it.key, "byteOffset")) ga__read_u64(p, it.value, "byteOffset", 0, &view->byte_offset);
        else if (ga__key_is(p, it.key, "byteLength"))
            has_length = ga__read_u64(p, it.value, "byteLength", 1, &view->byte_length) || true;
        else if (ga__key_is(p, it.key, "byteStride")) {
            uint64_t stride = 0;
            if (ga__read_u64(p, it.value, "byteStride", 0, &stride)) {
                has_stride = stride >= 4 && stride <= 252;
                if (stride < 4 || stride > 252)
                    ERROR_AT(p, "VALUE_NOT_IN_RANGE", "byteStride", "Value %llu is out of range.",
                             (unsigned long long)stride);
                else if (stride % 4)
                    ERROR_AT(p, "VALUE_MULTIPLE_OF", "byteStride", "Value %llu is not a multiple of 4.",
                             (unsigned long long)stride);
                else view->byte_stride = (uint32_t)stride;
            }
        } else if (ga__key_is(p, it.key, "target")) {
            if (ga__read_u64(p, it.value, "target", 0, &target)) {
                if (target != 34962 && target != 34963)
                    REPORT(p, GA_SEVERITY_WARNING, "VALUE_NOT_IN_LIST", "target",
                           "Invalid value '%llu'. Valid values are ('34962', '34963').", (unsigned long long)target);
                else view->target = (uint32_t)target;
            }
        } else if (ga__key_is(p, it.key, "extensions")) ga__parse_buffer_view_extensions(p, it.value, index);
        else if (!ga__common_member(p, it.key, it.value, &view->name, NULL)) ga__unexpected_property(p, it.key);
    }
    if (!has_buffer) ga__missing_property(p, "buffer");
    if (!has_length) ga__missing_property(p, "byteLength");
    if (view->byte_stride && view->byte_length && view->byte_stride > view->byte_length)
        ERROR_AT(p, "BUFFER_VIEW_TOO_BIG_BYTE_STRIDE", "byteStride",
                 "Buffer view's byteStride (%u) is greater than byteLength (%llu).", view->byte_stride,
                 (unsigned long long)view->byte_length);
    if (has_stride && target == 34963)
        ERROR_AT(p, "BUFFER_VIEW_INVALID_BYTE_STRIDE", "byteStride",
                 "Only buffer views with raw vertex data can have byteStride.");
}

/* ---- accessors ------------------------------------------------------------------------------- */

static ga_accessor_type ga__accessor_type_from(const ga_string* s) {
    static const char* const names[] = {"SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"};
    for (int i = 0; i < 7; i++)
        if (strcmp(s->data, names[i]) == 0) return (ga_accessor_type)(i + 1);
    return GA_TYPE_NONE;
}

static bool ga__valid_component_type(uint64_t v) {
    return v == 5120 || v == 5121 || v == 5122 || v == 5123 || v == 5125 || v == 5126;
}

static void ga__read_min_max(parser* p, uint32_t value, const char* leaf, double* out, int* present) {
    if (!ga__expect_array(p, value, leaf, false)) return;
    uint32_t n = ga__tok(p, value)->size;
    if (n < 1 || n > 16) {
        ERROR_AT(p, "ARRAY_LENGTH_NOT_IN_LIST", leaf, "Invalid array length %u.", n);
        return;
    }
    /* The usual array: finite numbers next to each other; the general loop below (which pushes the
     * path and reports) runs only when some element is not. */
    uint32_t k = 0;
    for (; k < n; k++)
        if (ga__type_of(p, value + 1 + k) != GA_JSON_NUMBER || !ga__json_number(p->json, value + 1 + k, &out[k]) ||
            !isfinite(out[k]))
            break;
    if (k == n) {
        *present = (int)n;
        return;
    }
    ga__path_push(p, leaf);
    bool ok = true;
    element_iter it = ga__elements(p, value);
    while (ga__elements_next(p, &it)) {
        char index[16];
        ga__u32_text(index, it.index - 1);
        if (ga__type_of(p, it.token) != GA_JSON_NUMBER) {
            ERROR_AT(p, "ARRAY_TYPE_MISMATCH", index, "Type mismatch. Array element is not a 'number'.");
            ok = false;
        } else if (!ga__read_number(p, it.token, index, &out[it.index - 1])) ok = false;
    }
    ga__path_pop(p);
    *present = ok ? (int)n : 0;
}

static void ga__parse_sparse_part(parser* p, uint32_t value, const char* leaf, bool indices, ga_accessor_sparse* s) {
    ga__path_push(p, leaf);
    if (!ga__expect_object(p, value, NULL)) {
        ga__path_pop(p);
        return;
    }
    bool has_view = false, has_component = !indices;
    int32_t* view = indices ? &s->indices_buffer_view : &s->values_buffer_view;
    uint64_t* offset = indices ? &s->indices_byte_offset : &s->values_byte_offset;
    member_iter it = ga__members(p, value);
    while (ga__members_next(p, &it)) {
        if (ga__key_is(p, it.key, "bufferView"))
            has_view = ga__read_index(p, it.value, "bufferView", p->out->doc->buffer_view_count, view) || true;
        else if (ga__key_is(p, it.key, "byteOffset")) ga__read_u64(p, it.value, "byteOffset", 0, offset);
        else if (indices && ga__key_is(p, it.key, "componentType")) {
            uint64_t v = 0;
            has_component = true;
            if (ga__read_u64(p, it.value, "componentType", 0, &v)) {
                if (v != 5121 && v != 5123 && v != 5125)
                    ERROR_AT(p, "VALUE_NOT_IN_LIST", "componentType",
                             "Invalid value '%llu'. Valid values are ('5121', '5123', '5125').", (unsigned long long)v);
                else s->indices_component_type = (ga_component_type)v;
            }
        } else if (!ga__common_member(p, it.key, it.value, NULL, NULL)) ga__unexpected_property(p, it.key);
    }
    if (!has_view) ga__missing_property(p, "bufferView");
    if (!has_component) ga__missing_property(p, "componentType");
    ga__path_pop(p);
}

static void ga__parse_sparse(parser* p, uint32_t value, ga_accessor* accessor, bool* sparse_ok) {
    ga__path_push(p, "sparse");
    *sparse_ok = false;
    if (!ga__expect_object(p, value, NULL)) {
        ga__path_pop(p);
        return;
    }
    ga_accessor_sparse* s = &accessor->sparse;
    s->indices_buffer_view = s->values_buffer_view = -1;
    bool has_count = false, has_indices = false, has_values = false;
    uint64_t count = 0;
    member_iter it = ga__members(p, value);
    while (ga__members_next(p, &it)) {
        if (ga__key_is(p, it.key, "count")) has_count = ga__read_u64(p, it.value, "count", 1, &count);
        else if (ga__key_is(p, it.key, "indices")) {
            has_indices = true;
            ga__parse_sparse_part(p, it.value, "indices", true, s);
        } else if (ga__key_is(p, it.key, "values")) {
            has_values = true;
            ga__parse_sparse_part(p, it.value, "values", false, s);
        } else if (!ga__common_member(p, it.key, it.value, NULL, NULL)) ga__unexpected_property(p, it.key);
    }
    if (!has_count) ga__missing_property(p, "count");
    if (!has_indices) ga__missing_property(p, "indices");
    if (!has_values) ga__missing_property(p, "values");
    s->count = count > UINT32_MAX ? UINT32_MAX : (uint32_t)count;
    *sparse_ok = has_count && has_indices && has_values && s->indices_buffer_view >= 0 && s->values_buffer_view >= 0 &&
                 s->indices_component_type != GA_COMPONENT_NONE;
    if (!*sparse_ok) s->count = 0;
    ga__path_pop(p);
}

static void ga__parse_accessor(parser* p, uint32_t value, uint32_t index, ga_accessor* accessor) {
    bool has_component = false, has_count = false, has_type = false, has_offset = false, sparse_ok = true;
    bool type_known = false, has_view_key = false;
    uint64_t count = 0, component = 0;
    accessor->buffer_view = -1;
    member_iter it = ga__members(p, value);
    while (ga__members_next(p, &it)) {
        if (ga__key_is(p, it.key, "bufferView")) {
            has_view_key = true;
            ga__read_index(p, it.value, "bufferView", p->out->doc->buffer_view_count, &accessor->buffer_view);
        } else if (ga__key_is(p, it.key, "byteOffset"))
            has_offset = ga__read_u64(p, it.value, "byteOffset", 0, &accessor->byte_offset) || true;
        else if (ga__key_is(p, it.key, "componentType")) {
            has_component = true;
            if (ga__read_u64(p, it.value, "componentType", 0, &component)) {
                if (!ga__valid_component_type(component))
                    REPORT(p, GA_SEVERITY_WARNING, "VALUE_NOT_IN_LIST", "componentType",
                           "Invalid value '%llu'. Valid values are ('5120', '5121', '5122', '5123', '5125', '5126').",
                           (unsigned long long)component);
                else accessor->component_type = (ga_component_type)component;
            }
        } else if (ga__key_is(p, it.key, "normalized")) ga__read_bool(p, it.value, "normalized", &accessor->normalized);
        else if (ga__key_is(p, it.key, "count")) has_count = ga__read_u64(p, it.value, "count", 1, &count) || true;
        else if (ga__key_is(p, it.key, "type")) {
            static const char* const types[] = {"SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"};
            ga_string type;
            has_type = true;
            int known = ga__plain_string_index(p, it.value, types, 7);
            if (known >= 0) {
                accessor->type = (ga_accessor_type)(known + 1);
                type_known = true;
            } else if (ga__read_string(p, it.value, "type", &type)) {
                accessor->type = ga__accessor_type_from(&type);
                type_known = accessor->type != GA_TYPE_NONE;
                if (!type_known)
                    REPORT(p, GA_SEVERITY_WARNING, "VALUE_NOT_IN_LIST", "type",
                           "Invalid value '%s'. Valid values are ('SCALAR', 'VEC2', 'VEC3', 'VEC4', 'MAT2', 'MAT3', "
                           "'MAT4').",
                           type.data);
            }
        } else if (ga__key_is(p, it.key, "min"))
            ga__read_min_max(p, it.value, "min", accessor->min, &accessor->has_min);
        else if (ga__key_is(p, it.key, "max")) ga__read_min_max(p, it.value, "max", accessor->max, &accessor->has_max);
        else if (ga__key_is(p, it.key, "sparse")) ga__parse_sparse(p, it.value, accessor, &sparse_ok);
        else if (!ga__common_member(p, it.key, it.value, &accessor->name, NULL)) ga__unexpected_property(p, it.key);
    }
    if (!has_component) ga__missing_property(p, "componentType");
    if (!has_count) ga__missing_property(p, "count");
    if (!has_type) ga__missing_property(p, "type");
    if (has_offset && !has_view_key)
        ERROR_AT(p, "UNSATISFIED_DEPENDENCY", "byteOffset", "Dependency failed. 'bufferView' must be defined.");
    if (count > UINT32_MAX) {
        /* No buffer of the supported size can hold 2^32 elements: the validator's ACCESSOR_TOO_LONG. */
        if (accessor->buffer_view >= 0)
            ERROR_AT(p, "ACCESSOR_TOO_LONG", NULL, "Accessor count %llu does not fit any buffer view.",
                     (unsigned long long)count);
        else {
            ERROR_AT(p, "LIMIT_ELEMENTS", "count", "Accessor count %llu exceeds the supported 2^32-1.",
                     (unsigned long long)count);
            p->limit_hit = true;
        }
        count = 0;
    }
    accessor->count = (uint32_t)count;
    uint32_t components = ga_accessor_components(accessor->type);
    if (accessor->has_min && (uint32_t)accessor->has_min != components && type_known)
        ERROR_AT(p, "ARRAY_LENGTH_NOT_IN_LIST", "min", "Invalid array length %d. Valid lengths are: (%u).",
                 accessor->has_min, components);
    if (accessor->has_max && (uint32_t)accessor->has_max != components && type_known)
        ERROR_AT(p, "ARRAY_LENGTH_NOT_IN_LIST", "max", "Invalid array length %d. Valid lengths are: (%u).",
                 accessor->has_max, components);
    accessor->has_min = accessor->has_min && (uint32_t)accessor->has_min == components;
    accessor->has_max = accessor->has_max && (uint32_t)accessor->has_max == components;
    /* Usable only when its structure is complete: readers rely on this flag. */
    p->out->accessor_usable[index] = has_component && has_count && type_known && accessor->count > 0 &&
                                     accessor->component_type != GA_COMPONENT_NONE && sparse_ok;
}

/* ---- meshes ---------------------------------------------------------------------------------- */

/* An attribute map {"NAME": accessor, ...} of a primitive or morph target. */
static void ga__parse_attributes(parser* p, uint32_t value, const char* leaf, const ga_attribute** out,
                                 uint32_t* count) {
    if (!ga__expect_object(p, value, leaf)) return;
    uint32_t n = ga__tok(p, value)->size;
    if (n == 0) ERROR_AT(p, "EMPTY_ENTITY", leaf, "Entity cannot be empty.");
    ga_attribute* attributes = (ga_attribute*)ga__arena_array(p->arena, n ? n : 1, sizeof(ga_attribute));
    if (!attributes) {
        p->out_of_memory = true;
        return;
    }
    if (leaf) ga__path_push(p, leaf);
    member_iter a = ga__members(p, value);
    uint32_t i = 0;
    while (ga__members_next(p, &a)) {
        ga_attribute* attribute = &attributes[i++];
        char name[64];
        ga__key_text(p, a.key, name, sizeof name);
        if (!ga__json_string(p->json, a.key, p->arena, &attribute->name)) {
            p->out_of_memory = true;
            break;
        }
        ga__read_index(p, a.value, name, p->out->doc->accessor_count, &attribute->accessor);
    }
    if (leaf) ga__path_pop(p);
    *out = attributes;
    *count = i;
}

/* Reads the morph targets; every bad element is reported (ARRAY_TYPE_MISMATCH at the array,
 * EMPTY_ENTITY at an empty one). Returns the target count the validator compares between primitives
 * (MESH_PRIMITIVES_UNEQUAL_TARGETS_COUNT): 0 when an element is bad, as its getIndicesMapsList gives
 * none. The document keeps every element as a target (an empty one still has a weight). */
static uint32_t ga__parse_targets(parser* p, uint32_t value, ga_primitive* primitive) {
    if (!ga__expect_array(p, value, "targets", true)) return 0;
    uint32_t n = ga__tok(p, value)->size;
    ga_morph_target* targets = (ga_morph_target*)ga__arena_array(p->arena, n, sizeof(ga_morph_target));
    if (!targets) {
        p->out_of_memory = true;
        return 0;
    }
    bool valid = true;
    ga__path_push(p, "targets");
    element_iter e = ga__elements(p, value);
    while (ga__elements_next(p, &e)) {
        char index_text[16];
        snprintf(index_text, sizeof index_text, "%u", e.index - 1);
        if (ga__type_of(p, e.token) != GA_JSON_OBJECT) {
            ERROR_AT(p, "ARRAY_TYPE_MISMATCH", NULL, "Type mismatch. Array element of type '%s' is not a 'object'.",
                     ga__json_type_name(ga__type_of(p, e.token)));
            valid = false;
            continue;
        }
        if (ga__tok(p, e.token)->size == 0) valid = false;
        ga_morph_target* target = &targets[e.index - 1];
        ga__parse_attributes(p, e.token, index_text, &target->attributes, &target->attribute_count);
    }
    ga__path_pop(p);
    primitive->targets = targets;
    primitive->target_count = n;
    return valid ? n : 0;
}

/* `first_targets`: the validator's target count of primitive 0, compared with the others. */
static void ga__parse_primitive(parser* p, uint32_t value, ga_mesh* mesh, ga_primitive* primitive, uint32_t index,
                                uint32_t* first_targets) {
    bool has_attributes = false;
    uint32_t validator_targets = 0;
    primitive->indices = primitive->material = -1;
    primitive->mode = 4;
    member_iter it = ga__members(p, value);
    while (ga__members_next(p, &it)) {
        if (ga__key_is(p, it.key, "attributes")) {
            has_attributes = true;
            ga__parse_attributes(p, it.value, "attributes", &primitive->attributes, &primitive->attribute_count);
        } else if (ga__key_is(p, it.key, "targets")) validator_targets = ga__parse_targets(p, it.value, primitive);
        else if (ga__key_is(p, it.key, "indices"))
            ga__read_index(p, it.value, "indices", p->out->doc->accessor_count, &primitive->indices);
        else if (ga__key_is(p, it.key, "material"))
            ga__read_index(p, it.value, "material", p->out->counts[COL_MATERIALS], &primitive->material);
        else if (ga__key_is(p, it.key, "mode")) {
            uint64_t mode;
            if (ga__read_u64(p, it.value, "mode", 0, &mode)) {
                if (mode > 6)
                    REPORT(p, GA_SEVERITY_WARNING, "VALUE_NOT_IN_LIST", "mode", "Invalid value '%llu'.",
                           (unsigned long long)mode);
                else primitive->mode = (uint32_t)mode;
            }
        } else if (!ga__common_member(p, it.key, it.value, NULL, NULL)) ga__unexpected_property(p, it.key);
    }
    if (!has_attributes) ga__missing_property(p, "attributes");
    for (uint32_t a = 0; a < primitive->attribute_count; a++)
        if (strcmp(primitive->attributes[a].name.data, "JOINTS_0") == 0) mesh->has_joints = 1;
    if (index == 0) {
        mesh->target_count = primitive->target_count;
        *first_targets = validator_targets;
    } else if (*first_targets != validator_targets)
        ERROR_AT(p, "MESH_PRIMITIVES_UNEQUAL_TARGETS_COUNT", NULL,
                 "All primitives must have the same number of morph targets.");
}

static void ga__parse_mesh(parser* p, uint32_t value, ga_mesh* mesh) {
    bool has_primitives = false;
    uint32_t first_targets = 0;
    member_iter it = ga__members(p, value);
    while (ga__members_next(p, &it)) {
        if (ga__key_is(p, it.key, "primitives")) {
            has_primitives = true;
            if (!ga__expect_array(p, it.value, "primitives", true)) continue;
            uint32_t n = ga__tok(p, it.value)->size;
            ga_primitive* primitives = (ga_primitive*)ga__arena_array(p->arena, n, sizeof(ga_primitive));
            if (!primitives) {
                p->out_of_memory = true;
                return;
            }
            ga__path_push(p, "primitives");
            element_iter e = ga__elements(p, it.value);
            while (ga__elements_next(p, &e)) {
                char index_text[16];
                snprintf(index_text, sizeof index_text, "%u", e.index - 1);
                ga_primitive* primitive = &primitives[e.index - 1];
                primitive->indices = primitive->material = -1;
                primitive->mode = 4;
                if (ga__type_of(p, e.token) != GA_JSON_OBJECT) {
                    ERROR_AT(p, "ARRAY_TYPE_MISMATCH", NULL,
                             "Type mismatch. Array element of type '%s' is not a 'object'.",
                             ga__json_type_name(ga__type_of(p, e.token)));
                    continue;
                }
                ga__path_push(p, index_text);
                ga__parse_primitive(p, e.token, mesh, primitive, e.index - 1, &first_targets);
                ga__path_pop(p);
            }
            ga__path_pop(p);
            mesh->primitives = primitives;
            mesh->primitive_count = n;
        } else if (ga__key_is(p, it.key, "weights"))
            ga__read_float_list(p, it.value, "weights", &mesh->weights, &mesh->weights_count);
        else if (!ga__common_member(p, it.key, it.value, &mesh->name, &mesh->extras))
            ga__unexpected_property(p, it.key);
    }
    if (!has_primitives) ga__missing_property(p, "primitives");
}

/* ---- nodes ----------------------------------------------------------------------------------- */

static void ga__parse_node(parser* p, uint32_t value, ga_node* node) {
    const ga_document* doc = p->out->doc;
    uint32_t node_count = doc->node_count;
    node->parent = node->mesh = node->skin = node->camera = -1;
    bool has_skin = false, has_weights = false;
    member_iter it = ga__members(p, value);
    while (ga__members_next(p, &it)) {
        if (ga__key_is(p, it.key, "children"))
            ga__read_index_list(p, it.value, "children", node_count, true, &node->children, &node->children_count);
        else if (ga__key_is(p, it.key, "mesh")) ga__read_index(p, it.value, "mesh", doc->mesh_count, &node->mesh);
        else if (ga__key_is(p, it.key, "skin")) {
            has_skin = true;
            ga__read_index(p, it.value, "skin", doc->skin_count, &node->skin);
        } else if (ga__key_is(p, it.key, "camera"))
            ga__read_index(p, it.value, "camera", p->out->counts[COL_CAMERAS], &node->camera);
        else if (ga__key_is(p, it.key, "matrix")) {
            /* Stored apart: most nodes have none, and ga_node stays small for huge hierarchies. */
            float* matrix = (float*)ga__arena_array(p->arena, 16, sizeof(float));
            if (!matrix) {
                p->out_of_memory = true;
                continue;
            }
            node->has_matrix = ga__read_float_array(p, it.value, "matrix", 16, matrix);
            if (node->has_matrix) node->matrix = matrix;
        } else if (ga__key_is(p, it.key, "translation"))
            node->has_translation = ga__read_float_array(p, it.value, "translation", 3, node->translation);
        else if (ga__key_is(p, it.key, "rotation")) {
            node->has_rotation = ga__read_float_array(p, it.value, "rotation", 4, node->rotation);
            if (!node->has_rotation) {
                node->rotation[0] = node->rotation[1] = node->rotation[2] = 0;
                node->rotation[3] = 1;
            }
        } else if (ga__key_is(p, it.key, "scale")) {
            node->has_scale = ga__read_float_array(p, it.value, "scale", 3, node->scale);
            if (!node->has_scale) node->scale[0] = node->scale[1] = node->scale[2] = 1;
        } else if (ga__key_is(p, it.key, "weights")) {
            has_weights = true;
            ga__read_float_list(p, it.value, "weights", &node->weights, &node->weights_count);
        } else if (!ga__common_member(p, it.key, it.value, &node->name, &node->extras))
            ga__unexpected_property(p, it.key);
    }
    bool has_mesh_key = node->mesh >= 0;
    if (!has_mesh_key && (has_skin || has_weights)) {
        /* A present but invalid mesh index was already reported as such. */
        member_iter again = ga__members(p, value);
        while (ga__members_next(p, &again)) has_mesh_key |= ga__key_is(p, again.key, "mesh");
    }
    if (has_skin && !has_mesh_key)
        ERROR_AT(p, "UNSATISFIED_DEPENDENCY", "skin", "Dependency failed. 'mesh' must be defined.");
    if (has_weights && !has_mesh_key)
        ERROR_AT(p, "UNSATISFIED_DEPENDENCY", "weights", "Dependency failed. 'mesh' must be defined.");
    if (node->has_matrix && (node->has_translation || node->has_rotation || node->has_scale))
        ERROR_AT(p, "NODE_MATRIX_TRS", "matrix",
                 "A node can have either a matrix or any combination of translation/rotation/scale (TRS) properties.");
}

/* ---- skins, scenes --------------------------------------------------------------------------- */

static void ga__parse_skin(parser* p, uint32_t value, ga_skin* skin) {
    const ga_document* doc = p->out->doc;
    skin->inverse_bind_matrices = skin->skeleton = -1;
    bool has_joints = false;
    member_iter it = ga__members(p, value);
    while (ga__members_next(p, &it)) {
        if (ga__key_is(p, it.key, "joints")) {
            has_joints = true;
            uint32_t listed = ga__type_of(p, it.value) == GA_JSON_ARRAY ? ga__tok(p, it.value)->size : 0;
            ga__read_index_list(p, it.value, "joints", doc->node_count, true, &skin->joints, &skin->joint_count);
            /* A joint that is not a node cannot share a root with the others (as the validator says). */
            if (listed && skin->joint_count < listed && ga__tok(p, it.value)->size == listed && skin->joints)
                ERROR_AT(p, "SKIN_NO_COMMON_ROOT", "joints", "Joints do not have a common root.");
        } else if (ga__key_is(p, it.key, "inverseBindMatrices"))
            ga__read_index(p, it.value, "inverseBindMatrices", doc->accessor_count, &skin->inverse_bind_matrices);
        else if (ga__key_is(p, it.key, "skeleton"))
            ga__read_index(p, it.value, "skeleton", doc->node_count, &skin->skeleton);
        else if (!ga__common_member(p, it.key, it.value, &skin->name, &skin->extras))
            ga__unexpected_property(p, it.key);
    }
    if (!has_joints) ga__missing_property(p, "joints");
}

static void ga__parse_scene(parser* p, uint32_t value, ga_scene* scene) {
    member_iter it = ga__members(p, value);
    while (ga__members_next(p, &it)) {
        if (ga__key_is(p, it.key, "nodes"))
            ga__read_index_list(p, it.value, "nodes", p->out->doc->node_count, true, &scene->nodes, &scene->node_count);
        else if (!ga__common_member(p, it.key, it.value, &scene->name, NULL)) ga__unexpected_property(p, it.key);
    }
}

/* ---- animations ------------------------------------------------------------------------------ */

static void ga__parse_sampler(parser* p, uint32_t value, ga_animation_sampler* sampler) {
    uint32_t accessor_count = p->out->doc->accessor_count;
    bool has_input = false, has_output = false;
    sampler->input = sampler->output = -1;
    sampler->interpolation = GA_INTERPOLATION_LINEAR;
    member_iter it = ga__members(p, value);
    while (ga__members_next(p, &it)) {
        if (ga__key_is(p, it.key, "input")) {
            has_input = true;
            ga__read_index(p, it.value, "input", accessor_count, &sampler->input);
        } else if (ga__key_is(p, it.key, "output")) {
            has_output = true;
            ga__read_index(p, it.value, "output", accessor_count, &sampler->output);
        } else if (ga__key_is(p, it.key, "interpolation")) {
            static const char* const modes[] = {"LINEAR", "STEP", "CUBICSPLINE"};
            static const ga_interpolation values[] = {GA_INTERPOLATION_LINEAR, GA_INTERPOLATION_STEP,
                                                      GA_INTERPOLATION_CUBICSPLINE};
            int known = ga__plain_string_index(p, it.value, modes, 3);
            if (known >= 0) {
                sampler->interpolation = values[known];
                continue;
            }
            ga_string mode;
            if (!ga__read_string(p, it.value, "interpolation", &mode)) continue;
            if (strcmp(mode.data, "LINEAR") == 0) sampler->interpolation = GA_INTERPOLATION_LINEAR;
            else if (strcmp(mode.data, "STEP") == 0) sampler->interpolation = GA_INTERPOLATION_STEP;
            else if (strcmp(mode.data, "CUBICSPLINE") == 0) sampler->interpolation = GA_INTERPOLATION_CUBICSPLINE;
            else {
                sampler->interpolation = GA_INTERPOLATION_UNKNOWN;
                REPORT(p, GA_SEVERITY_WARNING, "VALUE_NOT_IN_LIST", "interpolation",
                       "Invalid value '%s'. Valid values are ('CUBICSPLINE', 'LINEAR', 'STEP').", mode.data);
            }
        } else if (!ga__common_member(p, it.key, it.value, NULL, NULL)) ga__unexpected_property(p, it.key);
    }
    if (!has_input) ga__missing_property(p, "input");
    if (!has_output) ga__missing_property(p, "output");
}

static void ga__parse_target_extensions(parser* p, uint32_t value, ga_animation_channel* channel) {
    if (!ga__check_extension_objects(p, value, "KHR_animation_pointer", NULL)) return;
    ga__path_push(p, "extensions");
    member_iter it = ga__members(p, value);
    while (ga__members_next(p, &it)) {
        if (!ga__key_is(p, it.key, "KHR_animation_pointer")) continue;
        ga__path_push(p, "KHR_animation_pointer");
        if (ga__expect_object(p, it.value, NULL)) {
            bool has_pointer = false;
            member_iter e = ga__members(p, it.value);
            while (ga__members_next(p, &e)) {
                if (ga__key_is(p, e.key, "pointer"))
                    has_pointer = ga__read_string(p, e.value, "pointer", &channel->pointer) || true;
                else if (!ga__common_member(p, e.key, e.value, NULL, NULL)) ga__unexpected_property(p, e.key);
            }
            if (!has_pointer) ga__missing_property(p, "pointer");
        }
        ga__path_pop(p);
    }
    ga__path_pop(p);
}

static void ga__parse_target(parser* p, uint32_t value, ga_animation_channel* channel) {
    ga__path_push(p, "target");
    if (!ga__expect_object(p, value, NULL)) {
        ga__path_pop(p);
        return;
    }
    bool has_path = false;
    member_iter it = ga__members(p, value);
    while (ga__members_next(p, &it)) {
        if (ga__key_is(p, it.key, "node")) ga__read_index(p, it.value, "node", p->out->doc->node_count, &channel->node);
        else if (ga__key_is(p, it.key, "path")) {
            static const char* const paths[] = {"translation", "rotation", "scale", "weights", "pointer"};
            static const ga_path values[] = {GA_PATH_TRANSLATION, GA_PATH_ROTATION, GA_PATH_SCALE, GA_PATH_WEIGHTS,
                                             GA_PATH_POINTER};
            ga_string path;
            has_path = true;
            int known = ga__plain_string_index(p, it.value, paths, 5);
            if (known >= 0) {
                channel->path = values[known];
                continue;
            }
            if (!ga__read_string(p, it.value, "path", &path)) continue;
            if (strcmp(path.data, "translation") == 0) channel->path = GA_PATH_TRANSLATION;
            else if (strcmp(path.data, "rotation") == 0) channel->path = GA_PATH_ROTATION;
            else if (strcmp(path.data, "scale") == 0) channel->path = GA_PATH_SCALE;
            else if (strcmp(path.data, "weights") == 0) channel->path = GA_PATH_WEIGHTS;
            else if (strcmp(path.data, "pointer") == 0) channel->path = GA_PATH_POINTER;
            else {
                channel->path = GA_PATH_UNKNOWN;
                REPORT(p, GA_SEVERITY_WARNING, "VALUE_NOT_IN_LIST", "path",
                       "Invalid value '%s'. Valid values are ('translation', 'rotation', 'scale', 'weights').",
                       path.data);
            }
        } else if (ga__key_is(p, it.key, "extensions")) ga__parse_target_extensions(p, it.value, channel);
        else if (!ga__common_member(p, it.key, it.value, NULL, NULL)) ga__unexpected_property(p, it.key);
    }
    if (!has_path) {
        ga__missing_property(p, "path");
        channel->path = GA_PATH_UNKNOWN;
    }
    ga__path_pop(p);
}

static void ga__parse_channel(parser* p, uint32_t value, uint32_t sampler_count, ga_animation_channel* channel) {
    bool has_sampler = false, has_target = false;
    channel->sampler = channel->node = -1;
    channel->path = GA_PATH_UNKNOWN;
    member_iter it = ga__members(p, value);
    while (ga__members_next(p, &it)) {
        if (ga__key_is(p, it.key, "sampler")) {
            has_sampler = true;
            ga__read_index(p, it.value, "sampler", sampler_count, &channel->sampler);
        } else if (ga__key_is(p, it.key, "target")) {
            has_target = true;
            ga__parse_target(p, it.value, channel);
        } else if (ga__key_is(p, it.key, "extensions") && ga__check_extension_objects(p, it.value, NULL, NULL)) {
            /* KHR_animation_pointer belongs on the target, not on the channel. */
            if (ga__find_member(p, it.value, "KHR_animation_pointer"))
                ERROR_AT(p, "UNEXPECTED_EXTENSION_OBJECT", "extensions/KHR_animation_pointer",
                         "Unexpected location for this extension.");
        } else if (!ga__common_member(p, it.key, it.value, NULL, NULL)) ga__unexpected_property(p, it.key);
    }
    if (!has_sampler) ga__missing_property(p, "sampler");
    if (!has_target) ga__missing_property(p, "target");
}

static void ga__parse_animation(parser* p, uint32_t value, ga_animation* animation) {
    uint32_t samplers_token = ga__find_member(p, value, "samplers");
    uint32_t channels_token = ga__find_member(p, value, "channels");
    uint32_t sampler_count = 0;
    member_iter it = ga__members(p, value);
    while (ga__members_next(p, &it)) {
        if (ga__key_is(p, it.key, "samplers") || ga__key_is(p, it.key, "channels")) continue;
        if (!ga__common_member(p, it.key, it.value, &animation->name, &animation->extras))
            ga__unexpected_property(p, it.key);
    }
    if (!samplers_token) ga__missing_property(p, "samplers");
    else if (ga__expect_array(p, samplers_token, "samplers", true)) {
        sampler_count = ga__tok(p, samplers_token)->size;
        ga_animation_sampler* samplers =
            (ga_animation_sampler*)ga__arena_array(p->arena, sampler_count, sizeof *samplers);
        if (!samplers) {
            p->out_of_memory = true;
            return;
        }
        ga__path_push(p, "samplers");
        element_iter e = ga__elements(p, samplers_token);
        while (ga__elements_next(p, &e)) {
            ga_animation_sampler* s = &samplers[e.index - 1];
            s->input = s->output = -1;
            ga__path_push_index(p, e.index - 1);
            if (ga__expect_object(p, e.token, NULL)) ga__parse_sampler(p, e.token, s);
            ga__path_pop(p);
        }
        ga__path_pop(p);
        animation->samplers = samplers;
        animation->sampler_count = sampler_count;
    }
    if (!channels_token) ga__missing_property(p, "channels");
    else if (ga__expect_array(p, channels_token, "channels", true)) {
        uint32_t n = ga__tok(p, channels_token)->size;
        ga_animation_channel* channels = (ga_animation_channel*)ga__arena_array(p->arena, n, sizeof *channels);
        if (!channels) {
            p->out_of_memory = true;
            return;
        }
        ga__path_push(p, "channels");
        element_iter e = ga__elements(p, channels_token);
        while (ga__elements_next(p, &e)) {
            ga_animation_channel* c = &channels[e.index - 1];
            c->sampler = c->node = -1;
            c->path = GA_PATH_UNKNOWN;
            ga__path_push_index(p, e.index - 1);
            if (ga__expect_object(p, e.token, NULL)) ga__parse_channel(p, e.token, sampler_count, c);
            ga__path_pop(p);
        }
        ga__path_pop(p);
        animation->channels = channels;
        animation->channel_count = n;
    }
}

/* ---- images ---------------------------------------------------------------------------------- */

/* Only the URIs: gltfanim never reads images, but the loader checks that a referenced file exists, as
 * the validator does. */
static void ga__parse_image_uris(parser* p, const root_tokens* root) {
    if (!p->out->image_count) return;
    ga__path_push(p, "images");
    element_iter e = ga__elements(p, root->collection[COL_IMAGES]);
    while (ga__elements_next(p, &e)) {
        if (ga__type_of(p, e.token) != GA_JSON_OBJECT) continue;
        uint32_t uri = ga__find_member(p, e.token, "uri");
        if (!uri) continue;
        ga__path_push_index(p, e.index - 1);
        ga__read_string(p, uri, "uri", &p->out->image_uris[e.index - 1]);
        ga__path_pop(p);
    }
    ga__path_pop(p);
}

/* ---- the root -------------------------------------------------------------------------------- */

static void ga__find_root_members(parser* p, root_tokens* root) {
    member_iter it = ga__members(p, 0);
    while (ga__members_next(p, &it)) {
        bool known = false;
        for (int c = 0; c < COL_COUNT; c++) {
            if (ga__key_is(p, it.key, collection_names[c])) {
                root->collection[c] = it.value;
                known = true;
            }
        }
        if (known) continue;
        if (ga__key_is(p, it.key, "asset")) root->asset = it.value;
        else if (ga__key_is(p, it.key, "scene")) root->scene = it.value;
        else if (ga__key_is(p, it.key, "extensionsUsed")) root->extensions_used = it.value;
        else if (ga__key_is(p, it.key, "extensionsRequired")) root->extensions_required = it.value;
        else if (ga__key_is(p, it.key, "extensions")) root->extensions = it.value;
        else if (ga__key_is(p, it.key, "extras")) root->extras = it.value;
        else ga__unexpected_property(p, it.key);
    }
}

/* Type-checks a top-level collection: an array of objects. Sets its usable count. */
static void ga__check_collection(parser* p, root_tokens* root, int c) {
    uint32_t value = root->collection[c];
    if (!value) return;
    const char* name = collection_names[c];
    if (!ga__expect_array(p, value, name, true)) return;
    ga__path_push(p, name);
    bool ok = true;
    element_iter it = ga__elements(p, value);
    while (ga__elements_next(p, &it)) {
        if (ga__type_of(p, it.token) != GA_JSON_OBJECT) {
            char index[16];
            ga__u32_text(index, it.index - 1);
            ga__type_mismatch(p, it.token, index, "object");
            ok = false;
        }
    }
    ga__path_pop(p);
    /* Elements that are not objects are reported; the collection keeps its size so indices stay
     * meaningful, and each non-object element is parsed as an empty object (its fields default). */
    (void)ok;
    root->count[c] = ga__tok(p, value)->size;
}

#define PARSE_COLLECTION(p, root, col, type, array_field, count_field, parse_call)                                     \
    do {                                                                                                               \
        uint32_t count_ = (root)->count[col];                                                                          \
        if (!count_) break;                                                                                            \
        type* items_ = (type*)ga__arena_array((p)->arena, count_, sizeof(type));                                       \
        if (!items_) {                                                                                                 \
            (p)->out_of_memory = true;                                                                                 \
            break;                                                                                                     \
        }                                                                                                              \
        (p)->out->doc->array_field = items_;                                                                           \
        (p)->out->doc->count_field = count_;                                                                           \
        ga__path_push(p, collection_names[col]);                                                                       \
        element_iter e_ = ga__elements(p, (root)->collection[col]);                                                    \
        while (ga__elements_next(p, &e_)) {                                                                            \
            uint32_t index_ = e_.index - 1;                                                                            \
            type* item_ = &items_[index_];                                                                             \
            (void)index_;                                                                                              \
            (void)item_;                                                                                               \
            if (ga__type_of(p, e_.token) != GA_JSON_OBJECT) continue;                                                  \
            ga__path_push_index(p, index_);                                                                            \
            parse_call;                                                                                                \
            ga__path_pop(p);                                                                                           \
        }                                                                                                              \
        ga__path_pop(p);                                                                                               \
    } while (0)

static void ga__init_node_defaults(ga_node* nodes, uint32_t count) {
    for (uint32_t i = 0; i < count; i++) {
        ga_node* n = &nodes[i];
        n->parent = n->mesh = n->skin = n->camera = -1;
        n->rotation[3] = 1;
        n->scale[0] = n->scale[1] = n->scale[2] = 1;
    }
}

static bool ga__allocate_collections(parser* p, const root_tokens* root) {
    ga_document* doc = p->out->doc;
    ga_parsed* out = p->out;
    /* Counts first: every reference check needs the size of the collection it points into. */
    doc->scene_count = root->count[COL_SCENES];
    doc->node_count = root->count[COL_NODES];
    doc->mesh_count = root->count[COL_MESHES];
    doc->skin_count = root->count[COL_SKINS];
    doc->accessor_count = root->count[COL_ACCESSORS];
    doc->buffer_view_count = root->count[COL_BUFFER_VIEWS];
    doc->buffer_count = root->count[COL_BUFFERS];
    doc->animation_count = root->count[COL_ANIMATIONS];
    memcpy(out->counts, root->count, sizeof out->counts);
    if (p->limits->max_nodes && doc->node_count > p->limits->max_nodes) {
        ga__report(p->sink, GA_SEVERITY_ERROR, "LIMIT_NODES", "/nodes", "%u nodes exceed the limit of %llu.",
                   doc->node_count, (unsigned long long)p->limits->max_nodes);
        p->limit_hit = true;
        return false;
    }
    /* An empty element costs a few JSON bytes but a full record (a ga_accessor is 344 bytes), while
     * the tokens are still alive: bound that amplification up front. The estimate covers the tokens
     * and every collection array; it gets only 64 KiB of slack, so the unestimated rest (strings,
     * per-element arrays, hierarchy and validation scratch) fits in the remainder of the 1 MiB. */
    const uint64_t estimate = (uint64_t)p->json->count * sizeof(ga_json_token) +
                              (uint64_t)doc->node_count * (sizeof(ga_node) + sizeof(uint32_t)) +
                              (uint64_t)doc->scene_count * sizeof(ga_scene) +
                              (uint64_t)doc->mesh_count * sizeof(ga_mesh) +
                              (uint64_t)doc->skin_count * sizeof(ga_skin) +
                              (uint64_t)doc->accessor_count * (sizeof(ga_accessor) + sizeof(bool)) +
                              (uint64_t)doc->buffer_view_count * (sizeof(ga_buffer_view) + sizeof(ga_meshopt_view)) +
                              (uint64_t)doc->buffer_count * (sizeof(ga_buffer) + sizeof(ga_string)) +
                              (uint64_t)doc->animation_count * sizeof(ga_animation);
    const uint64_t budget = ga__memory_budget(p->limits, p->json->size);
    const uint64_t up_front = budget == UINT64_MAX ? budget : budget - ((uint64_t)1 << 20) + ((uint64_t)64 << 10);
    if (estimate > up_front) {
        ga__report(p->sink, GA_SEVERITY_ERROR, "LIMIT_MEMORY", "",
                   "%u nodes, %u accessors, %u meshes, %u animations and %u JSON tokens need about %llu bytes, more "
                   "than %llu times the %zu JSON bytes (ga_limits.max_memory_ratio).",
                   doc->node_count, doc->accessor_count, doc->mesh_count, doc->animation_count, p->json->count,
                   (unsigned long long)estimate,
                   (unsigned long long)(p->limits->max_memory_ratio ? p->limits->max_memory_ratio : 8), p->json->size);
        p->limit_hit = true;
        return false;
    }
    ga_node* nodes = (ga_node*)ga__arena_array(p->arena, doc->node_count ? doc->node_count : 1, sizeof(ga_node));
    out->accessor_usable = (bool*)ga__arena_array(p->arena, doc->accessor_count + 1u, sizeof(bool));
    out->meshopt = (ga_meshopt_view*)ga__arena_array(p->arena, doc->buffer_view_count + 1u, sizeof(ga_meshopt_view));
    out->data_uris = (ga_string*)ga__arena_array(p->arena, doc->buffer_count + 1u, sizeof(ga_string));
    out->image_uris = (ga_string*)ga__arena_array(p->arena, root->count[COL_IMAGES] + 1u, sizeof(ga_string));
    out->image_count = root->count[COL_IMAGES];
    /* parse scratch, freed at the end of ga__parse_document: not kept in the document's arena */
    p->marks = (uint32_t*)ga__calloc_array(&p->arena->allocator, doc->node_count + 1u, sizeof(uint32_t));
    if (!nodes || !out->accessor_usable || !out->meshopt || !out->data_uris || !out->image_uris || !p->marks) {
        p->out_of_memory = true;
        return false;
    }
    p->mark_size = doc->node_count;
    ga__init_node_defaults(nodes, doc->node_count);
    out->nodes = nodes;
    doc->nodes = nodes;
    return true;
}

static void ga__parse_root_scalars(parser* p, const root_tokens* root) {
    ga_document* doc = p->out->doc;
    doc->scene = -1;
    if (root->scene) ga__read_index(p, root->scene, "scene", doc->scene_count, &doc->scene);
    if (root->extensions_used)
        ga__parse_extension_list(p, root->extensions_used, "extensionsUsed", &doc->extensions_used,
                                 &doc->extensions_used_count);
    if (root->extensions_required)
        ga__parse_extension_list(p, root->extensions_required, "extensionsRequired", &doc->extensions_required,
                                 &doc->extensions_required_count);
    if (root->extras) ga__read_raw(p, root->extras, &doc->extras);
    if (root->extensions) ga__check_extension_objects(p, root->extensions, NULL, NULL);
    /* glTF PR 1025: extensionsRequired needs extensionsUsed (the validator's check). */
    if (root->extensions_required && !root->extensions_used)
        ERROR_AT(p, "UNSATISFIED_DEPENDENCY", "extensionsRequired",
                 "Dependency failed. 'extensionsUsed' must be defined.");
}

static ga_result ga__parse_document_tokens(parser* p, const ga_json* json, ga_diag_sink* sink, ga_parsed* out) {
    uint32_t errors_before = sink->errors;
    if (json->count == 0 || json->tokens[0].type != GA_JSON_OBJECT) {
        ga__report(sink, GA_SEVERITY_ERROR, "TYPE_MISMATCH", "", "Type mismatch. The root is not a 'object'.");
        return GA_ERROR_INVALID_GLTF;
    }
    root_tokens root;
    memset(&root, 0, sizeof root);
    ga__find_root_members(p, &root);
    if (!root.asset) ga__missing_property(p, "asset");
    else ga__parse_asset(p, root.asset);
    for (int c = 0; c < COL_COUNT; c++) ga__check_collection(p, &root, c);
    if (!ga__allocate_collections(p, &root)) return p->out_of_memory ? GA_ERROR_OUT_OF_MEMORY : GA_ERROR_LIMIT_EXCEEDED;
    ga__parse_root_scalars(p, &root);

    ga_document* doc = out->doc;
    PARSE_COLLECTION(p, &root, COL_BUFFERS, ga_buffer, buffers, buffer_count,
                     ga__parse_buffer(p, e_.token, index_, item_));
    PARSE_COLLECTION(p, &root, COL_BUFFER_VIEWS, ga_buffer_view, buffer_views, buffer_view_count,
                     ga__parse_buffer_view(p, e_.token, index_, item_));
    PARSE_COLLECTION(p, &root, COL_ACCESSORS, ga_accessor, accessors, accessor_count,
                     ga__parse_accessor(p, e_.token, index_, item_));
    PARSE_COLLECTION(p, &root, COL_MESHES, ga_mesh, meshes, mesh_count, ga__parse_mesh(p, e_.token, item_));
    PARSE_COLLECTION(p, &root, COL_SKINS, ga_skin, skins, skin_count, ga__parse_skin(p, e_.token, item_));
    if (doc->node_count) {
        ga__path_push(p, "nodes");
        element_iter e = ga__elements(p, root.collection[COL_NODES]);
        while (ga__elements_next(p, &e)) {
            if (ga__type_of(p, e.token) != GA_JSON_OBJECT) continue;
            ga__path_push_index(p, e.index - 1);
            ga__parse_node(p, e.token, &out->nodes[e.index - 1]);
            ga__path_pop(p);
        }
        ga__path_pop(p);
    }
    PARSE_COLLECTION(p, &root, COL_SCENES, ga_scene, scenes, scene_count, ga__parse_scene(p, e_.token, item_));
    PARSE_COLLECTION(p, &root, COL_ANIMATIONS, ga_animation, animations, animation_count,
                     ga__parse_animation(p, e_.token, item_));
    ga__parse_image_uris(p, &root);
    ga_object_tokens objects = {root.count[COL_MATERIALS] ? root.collection[COL_MATERIALS] : 0,
                                root.count[COL_CAMERAS] ? root.collection[COL_CAMERAS] : 0,
                                root.count[COL_NODES] ? root.collection[COL_NODES] : 0, root.extensions,
                                root.count[COL_TEXTURES]};
    ga_result objects_result = ga__parse_animatable_objects(json, p->arena, p->limits, sink, &objects, doc);
    if (objects_result == GA_ERROR_OUT_OF_MEMORY) p->out_of_memory = true;
    else if (objects_result != GA_SUCCESS) p->limit_hit = true;
    ga__check_extensions(p);
    if (p->out_of_memory) return GA_ERROR_OUT_OF_MEMORY;
    if (p->limit_hit) return GA_ERROR_LIMIT_EXCEEDED;
    if (out->unsupported) return GA_ERROR_UNSUPPORTED;
    return sink->errors > errors_before ? GA_ERROR_INVALID_GLTF : GA_SUCCESS;
}

ga_result ga__parse_document(const ga_json* json, ga_arena* arena, const ga_limits* limits, ga_diag_sink* sink,
                             ga_parsed* out) {
    parser p;
    memset(&p, 0, sizeof p);
    p.json = json;
    p.arena = arena;
    p.sink = sink;
    p.out = out;
    p.limits = limits;
    ga_result result = ga__parse_document_tokens(&p, json, sink, out);
    ga__free(&arena->allocator, p.marks);
    return result;
}

/* ---- absent strings -------------------------------------------------------------------------- */

/* While parsing and loading, data == NULL marks an absent string (a buffer without "uri" differs
 * from "uri": ""). The public document promises a valid NUL-terminated string that is empty when
 * absent, so the loader calls this last. */
static void ga__fill_absent(ga_string* s) {
    if (!s->data) {
        s->data = "";
        s->length = 0;
    }
}

void ga__parse_fill_absent_strings(ga_parsed* parsed) {
    ga_document* doc = parsed->doc;
    ga__fill_absent(&doc->asset.version);
    ga__fill_absent(&doc->asset.min_version);
    ga__fill_absent(&doc->asset.generator);
    ga__fill_absent(&doc->asset.copyright);
    ga__fill_absent(&doc->extras);
    for (uint32_t i = 0; i < doc->buffer_count; i++) {
        ga_buffer* b = (ga_buffer*)(uintptr_t)&doc->buffers[i];
        ga__fill_absent(&b->uri);
        ga__fill_absent(&b->name);
    }
    for (uint32_t i = 0; i < doc->buffer_view_count; i++)
        ga__fill_absent(&((ga_buffer_view*)(uintptr_t)&doc->buffer_views[i])->name);
    for (uint32_t i = 0; i < doc->accessor_count; i++)
        ga__fill_absent(&((ga_accessor*)(uintptr_t)&doc->accessors[i])->name);
    for (uint32_t i = 0; i < doc->node_count; i++) {
        ga__fill_absent(&parsed->nodes[i].name);
        ga__fill_absent(&parsed->nodes[i].extras);
    }
    for (uint32_t i = 0; i < doc->mesh_count; i++) {
        ga_mesh* m = (ga_mesh*)(uintptr_t)&doc->meshes[i];
        ga__fill_absent(&m->name);
        ga__fill_absent(&m->extras);
        for (uint32_t p = 0; p < m->primitive_count; p++) {
            ga_primitive* prim = (ga_primitive*)(uintptr_t)&m->primitives[p];
            for (uint32_t a = 0; a < prim->attribute_count; a++)
                ga__fill_absent(&((ga_attribute*)(uintptr_t)&prim->attributes[a])->name);
            for (uint32_t t = 0; t < prim->target_count; t++) {
                const ga_morph_target* target = &prim->targets[t];
                for (uint32_t a = 0; a < target->attribute_count; a++)
                    ga__fill_absent(&((ga_attribute*)(uintptr_t)&target->attributes[a])->name);
            }
        }
    }
    for (uint32_t i = 0; i < doc->skin_count; i++) {
        ga_skin* k = (ga_skin*)(uintptr_t)&doc->skins[i];
        ga__fill_absent(&k->name);
        ga__fill_absent(&k->extras);
    }
    for (uint32_t i = 0; i < doc->scene_count; i++) ga__fill_absent(&((ga_scene*)(uintptr_t)&doc->scenes[i])->name);
    for (uint32_t i = 0; i < doc->animation_count; i++) {
        ga_animation* a = (ga_animation*)(uintptr_t)&doc->animations[i];
        ga__fill_absent(&a->name);
        ga__fill_absent(&a->extras);
        for (uint32_t c = 0; c < a->channel_count; c++)
            ga__fill_absent(&((ga_animation_channel*)(uintptr_t)&a->channels[c])->pointer);
    }
}
