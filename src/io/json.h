/* Strict JSON (RFC 8259): a one-pass tokenizer that checks separators, trailing commas, numbers,
 * literals, string escapes, control characters, UTF-8 and nesting depth as it goes. */
#ifndef GA_JSON_H
#define GA_JSON_H

#include "core/internal.h"

typedef enum ga_json_type {
    GA_JSON_OBJECT,
    GA_JSON_ARRAY,
    GA_JSON_STRING,
    GA_JSON_NUMBER,
    GA_JSON_TRUE,
    GA_JSON_FALSE,
    GA_JSON_NULL
} ga_json_type;

/* What the tokenizer already converted of a number token (its `number_kind`; `number` holds it). */
enum {
    GA_JSON_NUMBER_TEXT = 0, /* nothing: convert the text (ga__json_number) */
    GA_JSON_NUMBER_U32 = 1,  /* plain digits (no sign, fraction or exponent) < 2^32: the value */
    GA_JSON_NUMBER_FLOAT = 2 /* the bits of (float)strtod(text), found by the exact fast path */
};

/* One token in document order. For strings, [start, end) excludes the quotes. */
typedef struct ga_json_token {
    uint32_t start, end;
    union {
        uint32_t size;   /* children: members of an object, elements of an array; keys: 1 */
        uint32_t number; /* numbers: the value number_kind says */
    };
    uint32_t next; /* index of the token after this value's subtree */
    uint16_t type; /* ga_json_type */
    union {
        uint16_t escaped;     /* strings: contains backslash escapes */
        uint16_t number_kind; /* numbers: GA_JSON_NUMBER_TEXT, _U32 or _FLOAT */
    };
} ga_json_token;

typedef struct ga_json {
    const char* text;
    size_t size;
    ga_json_token* tokens;
    uint32_t count;
} ga_json;

/* Tokenizes and checks `text`. Reports the first error in document order as INVALID_JSON or
 * LIMIT_JSON_DEPTH (pointer "", offset = the offending byte; the input's end when it is truncated),
 * or LIMIT_MEMORY, and returns GA_ERROR_INVALID_JSON / GA_ERROR_LIMIT_EXCEEDED /
 * GA_ERROR_OUT_OF_MEMORY on failure. The token array is sized up front by an upper bound. */
ga_result ga__json_parse(const char* text, size_t size, const ga_allocator* allocator, const ga_limits* limits,
                         ga_diag_sink* sink, ga_json* out);
void ga__json_free(ga_json* json, const ga_allocator* allocator);

/* Compares a string token with a C string (raw bytes; keys with escapes never match). Inline so
 * that strlen of the literal key names folds to a constant at every call site. */
static inline bool ga__json_equals(const ga_json* json, uint32_t token, const char* s) {
    const ga_json_token* t = &json->tokens[token];
    size_t n = strlen(s);
    return t->type == GA_JSON_STRING && t->end - t->start == n && memcmp(json->text + t->start, s, n) == 0;
}
/* Iterates the members of an object token: after each true ga__json_next_member, `key` and `value`
 * are the member's tokens. */
typedef struct ga_json_members {
    uint32_t key, value, next, remaining;
} ga_json_members;

static inline ga_json_members ga__json_members(const ga_json* json, uint32_t object) {
    ga_json_members it = {0, 0, object + 1, json->tokens[object].size};
    return it;
}

static inline bool ga__json_next_member(const ga_json* json, ga_json_members* it) {
    if (it->remaining == 0) return false;
    it->remaining--;
    it->key = it->next;
    it->value = it->key + 1;
    it->next = json->tokens[it->value].next;
    return true;
}

/* Number value of a number token. Returns false for a non-number token. */
bool ga__json_number(const ga_json* json, uint32_t token, double* out);

/* (float) of the number value of a number token, from what the tokenizer converted when it can. */
static inline bool ga__json_float(const ga_json* json, uint32_t token, float* out) {
    const ga_json_token* t = &json->tokens[token];
    if (t->type == GA_JSON_NUMBER && t->number_kind == GA_JSON_NUMBER_FLOAT) {
        memcpy(out, &t->number, sizeof *out);
        return true;
    }
    if (t->type == GA_JSON_NUMBER && t->number_kind == GA_JSON_NUMBER_U32) {
        *out = (float)t->number;
        return true;
    }
    double d;
    if (!ga__json_number(json, token, &d)) return false;
    *out = (float)d;
    return true;
}
/* Decoded string (escapes resolved, lone surrogates -> U+FFFD) copied into the arena. */
bool ga__json_string(const ga_json* json, uint32_t token, ga_arena* arena, ga_string* out);

#endif
