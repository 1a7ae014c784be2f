/* Strict JSON: jsmn tokenizes; we then check everything jsmn is lax about and convert its tokens in
 * place into ga_json_token (same size), computing each value's subtree end for O(1) skipping.
 * Everything is iterative: nesting depth costs heap (bounded by max_depth), never stack. */
#define JSMN_STATIC
#define JSMN_PARENT_LINKS
#define JSMN_STRICT
#include <jsmn.h>

#include "io/json.h"

#include <assert.h>
#include <locale.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>

_Static_assert(sizeof(jsmntok_t) == sizeof(ga_json_token), "tokens are converted in place");

enum { GA_DEFAULT_MAX_DEPTH = 512 };

/* One pass before jsmn: an upper bound of the token count (every value but the root follows one of
 * [ { , : outside strings) and the deepest nesting. jsmn's closing-bracket search costs O(depth) per
 * bracket, so the depth limit must hold before jsmn runs. */
typedef struct prescan_result {
    size_t token_bound;
    size_t max_depth;
    size_t deep_offset;        /* where max_depth + 1 was first reached */
} prescan_result;

static prescan_result prescan(const char* text, size_t size, size_t depth_limit) {
    prescan_result r = {1, 0, 0};
    size_t depth = 0;
    bool in_string = false;
    for (size_t i = 0; i < size; i++) {
        char c = text[i];
        if (in_string) {
            if (c == '\\') i++;
            else if (c == '"') in_string = false;
            continue;
        }
        switch (c) {
        case '"': in_string = true; break;
        case '[':
        case '{':
            r.token_bound++;
            if (++depth > r.max_depth) {
                r.max_depth = depth;
                if (depth == depth_limit + 1) r.deep_offset = i;
            }
            break;
        case ']':
        case '}':
            if (depth) depth--;
            break;
        case ',':
        case ':': r.token_bound++; break;
        default: break;
        }
    }
    return r;
}

static bool is_ws(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

typedef struct checker {
    const char* text;
    size_t size;
    ga_diag_sink* sink;
    size_t error_offset;
    const char* error;
} checker;

static bool fail(checker* c, size_t offset, const char* message) {
    if (!c->error) {
        c->error = message;
        c->error_offset = offset;
    }
    return false;
}

/* Between two tokens only whitespace and exactly one expected separator (or none) may appear. */
static bool check_gap(checker* c, size_t from, size_t to, char separator) {
    bool seen = separator == 0;
    for (size_t i = from; i < to; i++) {
        char ch = c->text[i];
        if (is_ws(ch)) continue;
        if (!seen && ch == separator) { seen = true; continue; }
        return fail(c, i, "unexpected character between values");
    }
    if (!seen) return fail(c, to, separator == ',' ? "missing ','" : "missing ':'");
    return true;
}

/* RFC 8259 number grammar: -?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)? */
static bool check_number(checker* c, size_t start, size_t end) {
    const char* s = c->text;
    size_t i = start;
    if (i < end && s[i] == '-') i++;
    if (i >= end) return fail(c, start, "invalid number");
    if (s[i] == '0') i++;
    else if (s[i] >= '1' && s[i] <= '9') { while (i < end && s[i] >= '0' && s[i] <= '9') i++; }
    else return fail(c, start, "invalid number");
    if (i < end && s[i] == '.') {
        i++;
        size_t digits = i;
        while (i < end && s[i] >= '0' && s[i] <= '9') i++;
        if (i == digits) return fail(c, start, "invalid number");
    }
    if (i < end && (s[i] == 'e' || s[i] == 'E')) {
        i++;
        if (i < end && (s[i] == '+' || s[i] == '-')) i++;
        size_t digits = i;
        while (i < end && s[i] >= '0' && s[i] <= '9') i++;
        if (i == digits) return fail(c, start, "invalid number");
    }
    if (i != end) return fail(c, start, "invalid number");
    return true;
}

static bool check_literal(checker* c, size_t start, size_t end, ga_json_type* type) {
    size_t n = end - start;
    const char* s = c->text + start;
    if (n == 4 && memcmp(s, "true", 4) == 0) { *type = GA_JSON_TRUE; return true; }
    if (n == 5 && memcmp(s, "false", 5) == 0) { *type = GA_JSON_FALSE; return true; }
    if (n == 4 && memcmp(s, "null", 4) == 0) { *type = GA_JSON_NULL; return true; }
    if (n > 0 && (s[0] == '-' || (s[0] >= '0' && s[0] <= '9'))) {
        *type = GA_JSON_NUMBER;
        return check_number(c, start, end);
    }
    return fail(c, start, "invalid literal");
}

/* Length of a valid UTF-8 sequence at s (shortest form, no surrogates, <= U+10FFFF), or 0. */
static size_t utf8_sequence(const unsigned char* s, size_t available) {
    unsigned char b = s[0];
    if (b < 0x80) return 1;
    size_t n;
    uint32_t min;
    uint32_t cp;
    if ((b & 0xE0) == 0xC0) { n = 2; min = 0x80; cp = b & 0x1Fu; }
    else if ((b & 0xF0) == 0xE0) { n = 3; min = 0x800; cp = b & 0x0Fu; }
    else if ((b & 0xF8) == 0xF0) { n = 4; min = 0x10000; cp = b & 0x07u; }
    else return 0;
    if (n > available) return 0;
    for (size_t i = 1; i < n; i++) {
        if ((s[i] & 0xC0) != 0x80) return 0;
        cp = (cp << 6) | (s[i] & 0x3Fu);
    }
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
    return n;
}

/* jsmn checked the escapes; we check control characters and UTF-8. */
static bool check_string(checker* c, size_t start, size_t end, uint16_t* escaped) {
    const unsigned char* s = (const unsigned char*)c->text;
    size_t i = start;
    while (i < end) {
        unsigned char b = s[i];
        if (b < 0x20) return fail(c, i, "control character in string");
        if (b == '\\') { *escaped = 1; i += 2; continue; }
        if (b < 0x80) { i++; continue; }
        size_t n = utf8_sequence(s + i, end - i);
        if (n == 0) return fail(c, i, "invalid UTF-8 in string");
        i += n;
    }
    return true;
}

typedef struct open_container {
    uint32_t token;
    uint32_t children;        /* tokens seen directly inside (keys and values) */
    size_t last_end;          /* end of the last child, or just after the opening bracket */
} open_container;

/* Closes the container on top of the stack: only whitespace may precede its closing bracket. */
static bool close_container(checker* c, ga_json_token* tokens, open_container* top, uint32_t next) {
    ga_json_token* t = &tokens[top->token];
    t->next = next;
    if (t->type == GA_JSON_OBJECT && (top->children & 1)) return fail(c, (size_t)t->end - 1, "missing value after key");
    return check_gap(c, top->last_end, (size_t)t->end - 1, 0);
}

static const char* jsmn_error_text(int r) {
    if (r == JSMN_ERROR_PART) return "unexpected end of JSON";
    if (r == JSMN_ERROR_NOMEM) return "malformed JSON (too many values)";
    return "invalid JSON syntax";
}

static ga_result report_invalid(checker* c, ga_result result) {
    ga__report_pointer_offset(c->sink, GA_SEVERITY_ERROR, result == GA_ERROR_LIMIT_EXCEEDED ? "LIMIT_JSON_DEPTH" : "INVALID_JSON",
                              "", (int64_t)c->error_offset, "Invalid JSON data. Parser output: %s at byte %zu.", c->error,
                              c->error_offset);
    return result;
}

/* Walks the tokens in document order, checking separators with a stack of open containers, and
 * converts each jsmn token to a ga_json_token. */
static ga_result check_and_convert(checker* c, void* raw, uint32_t count, uint64_t max_depth,
                                   const ga_allocator* allocator) {
    ga_json_token* tokens = (ga_json_token*)raw;
    size_t stack_capacity = 64;
    open_container* stack = (open_container*)ga__alloc_array(allocator, stack_capacity, sizeof *stack);
    if (!stack) return GA_ERROR_OUT_OF_MEMORY;
    size_t depth = 0;
    ga_result result = GA_SUCCESS;
    for (uint32_t i = 0; i < count && result == GA_SUCCESS; i++) {
        jsmntok_t j;
        memcpy(&j, (char*)raw + (size_t)i * sizeof j, sizeof j);
        bool is_string = j.type == JSMN_STRING;
        size_t real_start = (size_t)j.start - (is_string ? 1 : 0);
        size_t real_end = (size_t)j.end + (is_string ? 1 : 0);
        /* Containers that ended before this token are complete. */
        while (depth > 0 && tokens[stack[depth - 1].token].end <= real_start) {
            if (!close_container(c, tokens, &stack[depth - 1], i)) { result = GA_ERROR_INVALID_JSON; break; }
            depth--;
            if (depth > 0) stack[depth - 1].last_end = tokens[stack[depth].token].end;
        }
        if (result != GA_SUCCESS) break;
        if (depth == 0) {
            if (i != 0) { fail(c, real_start, "data after the root value"); result = GA_ERROR_INVALID_JSON; break; }
            if (!check_gap(c, 0, real_start, 0)) { result = GA_ERROR_INVALID_JSON; break; }
        } else {
            open_container* parent = &stack[depth - 1];
            ga_json_token* pt = &tokens[parent->token];
            char separator;
            if (pt->type == GA_JSON_OBJECT) {
                bool is_key = (parent->children & 1) == 0;
                if (is_key && !is_string) { fail(c, real_start, "object key is not a string"); result = GA_ERROR_INVALID_JSON; break; }
                separator = is_key ? (parent->children ? ',' : 0) : ':';
            } else {
                separator = parent->children ? ',' : 0;
            }
            if (!check_gap(c, parent->last_end, real_start, separator)) { result = GA_ERROR_INVALID_JSON; break; }
            parent->children++;
            parent->last_end = real_end;
        }
        ga_json_token t;
        memset(&t, 0, sizeof t);
        t.start = (uint32_t)j.start;
        t.end = (uint32_t)j.end;
        t.size = (uint32_t)j.size;
        t.next = i + 1;
        ga_json_type type = GA_JSON_NULL;
        if (j.type == JSMN_OBJECT) type = GA_JSON_OBJECT;
        else if (j.type == JSMN_ARRAY) type = GA_JSON_ARRAY;
        else if (is_string) {
            type = GA_JSON_STRING;
            if (!check_string(c, (size_t)j.start, (size_t)j.end, &t.escaped)) { result = GA_ERROR_INVALID_JSON; break; }
        } else if (!check_literal(c, (size_t)j.start, (size_t)j.end, &type)) { result = GA_ERROR_INVALID_JSON; break; }
        t.type = (uint16_t)type;
        memcpy(&tokens[i], &t, sizeof t);
        if (type == GA_JSON_OBJECT || type == GA_JSON_ARRAY) {
            if (depth >= max_depth) {
                fail(c, real_start, "nesting deeper than the limit");
                result = GA_ERROR_LIMIT_EXCEEDED;
                break;
            }
            if (depth == stack_capacity) {
                open_container* grown = (open_container*)ga__alloc_array(allocator, stack_capacity * 2, sizeof *stack);
                if (!grown) { result = GA_ERROR_OUT_OF_MEMORY; break; }
                memcpy(grown, stack, depth * sizeof *stack);
                ga__free(allocator, stack);
                stack = grown;
                stack_capacity *= 2;
            }
            stack[depth].token = i;
            stack[depth].children = 0;
            stack[depth].last_end = (size_t)j.start + 1;
            depth++;
        }
    }
    while (result == GA_SUCCESS && depth > 0) {
        if (!close_container(c, tokens, &stack[depth - 1], count)) { result = GA_ERROR_INVALID_JSON; break; }
        depth--;
        if (depth > 0) stack[depth - 1].last_end = tokens[stack[depth].token].end;
    }
    if (result == GA_SUCCESS && count > 0) {
        ga_json_token* root = &tokens[0];
        size_t root_end = (size_t)root->end + (root->type == GA_JSON_STRING ? 1 : 0);
        if (!check_gap(c, root_end, c->size, 0)) result = GA_ERROR_INVALID_JSON;
    }
    ga__free(allocator, stack);
    return result;
}

ga_result ga__json_parse(const char* text, size_t size, const ga_allocator* allocator, const ga_limits* limits,
                         ga_diag_sink* sink, ga_json* out) {
    uint64_t max_depth = limits ? limits->max_json_depth : 0;
    memset(out, 0, sizeof *out);
    checker c = {text, size, sink, 0, NULL};
    if (max_depth == 0) max_depth = GA_DEFAULT_MAX_DEPTH;
    if (size >= 3 && (unsigned char)text[0] == 0xEF && (unsigned char)text[1] == 0xBB && (unsigned char)text[2] == 0xBF) {
        fail(&c, 0, "BOM found at the beginning of UTF-8 stream");
        return report_invalid(&c, GA_ERROR_INVALID_JSON);
    }
    if (size > 0x7FFFFFF0u) {   /* jsmn offsets are int */
        fail(&c, 0, "JSON larger than 2 GiB");
        return report_invalid(&c, GA_ERROR_LIMIT_EXCEEDED);
    }
    /* jsmn's strict mode cannot take a primitive as the whole document ("1"): check it here. */
    size_t first = 0, last = size;
    while (first < size && is_ws(text[first])) first++;
    while (last > first && is_ws(text[last - 1])) last--;
    if (first < last && text[first] != '{' && text[first] != '[' && text[first] != '"') {
        ga_json_type type;
        if (!check_literal(&c, first, last, &type)) return report_invalid(&c, GA_ERROR_INVALID_JSON);
        ga_json_token* single = (ga_json_token*)ga__alloc(allocator, sizeof *single);
        if (!single) return GA_ERROR_OUT_OF_MEMORY;
        memset(single, 0, sizeof *single);
        single->start = (uint32_t)first;
        single->end = (uint32_t)last;
        single->next = 1;
        single->type = (uint16_t)type;
        out->text = text;
        out->size = size;
        out->tokens = single;
        out->count = 1;
        return GA_SUCCESS;
    }
    prescan_result scan = prescan(text, size, (size_t)max_depth);
    if (scan.max_depth > max_depth) {
        fail(&c, scan.deep_offset, "nesting deeper than the limit");
        return report_invalid(&c, GA_ERROR_LIMIT_EXCEEDED);
    }
    size_t capacity = scan.token_bound;
    if (capacity > 0xFFFFFFF0u) capacity = 0xFFFFFFF0u;
    if ((uint64_t)capacity * sizeof(jsmntok_t) > ga__memory_budget(limits, size)) {
        ga__report(sink, GA_SEVERITY_ERROR, "LIMIT_MEMORY", "",
                   "Up to %zu JSON values need more than %llu times the %zu JSON bytes (ga_limits.max_memory_ratio).",
                   capacity, (unsigned long long)(limits && limits->max_memory_ratio ? limits->max_memory_ratio : 8), size);
        return GA_ERROR_LIMIT_EXCEEDED;
    }
    jsmntok_t* raw = (jsmntok_t*)ga__alloc_array(allocator, capacity, sizeof(jsmntok_t));
    if (!raw) return GA_ERROR_OUT_OF_MEMORY;
    jsmn_parser parser;
    jsmn_init(&parser);
    int r = jsmn_parse(&parser, text, size, raw, (unsigned int)capacity);
    if (r <= 0) {
        ga__free(allocator, raw);
        if (r == 0) fail(&c, size, "no value");
        else {
            /* jsmn stops at a NUL byte, and rewinds to the start of an unterminated string: an
             * incomplete document is reported where it ends (at the NUL, or at the end of input). */
            size_t at = parser.pos < size ? parser.pos : size;
            if (r == JSMN_ERROR_PART) {
                const char* nul = (const char*)memchr(text, 0, size);
                at = nul ? (size_t)(nul - text) : size;
            }
            fail(&c, at, jsmn_error_text(r));
        }
        return report_invalid(&c, GA_ERROR_INVALID_JSON);
    }
    ga_result result = check_and_convert(&c, raw, (uint32_t)r, max_depth, allocator);
    if (result != GA_SUCCESS) {
        ga__free(allocator, raw);
        if (result == GA_ERROR_OUT_OF_MEMORY) return result;
        return report_invalid(&c, result);
    }
    out->text = text;
    out->size = size;
    out->tokens = (ga_json_token*)(void*)raw;
    out->count = (uint32_t)r;
    return GA_SUCCESS;
}

void ga__json_free(ga_json* json, const ga_allocator* allocator) {
    ga__free(allocator, json->tokens);
    json->tokens = NULL;
    json->count = 0;
}

/* Exact fast path for the usual glTF numbers ("-0.123456789", "1.5e-3"): the value is w * 10^e with
 * an integer w <= 2^53 and |e| <= 22, so w and 10^e are exact doubles and one IEEE multiply or
 * divide gives the correctly rounded result, the same as strtod. Needs plain double evaluation
 * (FLT_EVAL_METHOD 0: SSE2, NEON; not x87). The token's grammar was checked by the tokenizer.
 * Returns false when the number needs the general (strtod) conversion. */
static bool number_fast(const char* s, size_t n, double* out) {
#if defined(FLT_EVAL_METHOD) && FLT_EVAL_METHOD == 0
    static const double powers[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                      1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    size_t i = 0;
    bool negative = n > 0 && s[0] == '-';
    uint64_t w = 0;
    unsigned significant = 0;
    long e = 0;
    if (negative) i++;
    for (; i < n && s[i] >= '0' && s[i] <= '9'; i++) {
        if (w == 0 && s[i] == '0') continue;
        if (++significant > 19) return false;
        w = w * 10 + (uint64_t)(s[i] - '0');
    }
    if (i < n && s[i] == '.') {
        for (i++; i < n && s[i] >= '0' && s[i] <= '9'; i++) {
            e--;
            if (w == 0 && s[i] == '0') continue;
            if (++significant > 19) return false;
            w = w * 10 + (uint64_t)(s[i] - '0');
        }
    }
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        bool exp_negative = false;
        long x = 0;
        i++;
        if (i < n && (s[i] == '+' || s[i] == '-')) exp_negative = s[i++] == '-';
        for (; i < n && s[i] >= '0' && s[i] <= '9'; i++)
            if (x < 100000) x = x * 10 + (s[i] - '0');
        e += exp_negative ? -x : x;
    }
    if (i != n || w > ((uint64_t)1 << 53)) return false;
    if (w == 0) { *out = negative ? -0.0 : 0.0; return true; }
    if (e < -22 || e > 22) return false;
    double v = (double)w;
    v = e < 0 ? v / powers[-e] : v * powers[e];
    *out = negative ? -v : v;
    return true;
#else
    (void)s; (void)n; (void)out;
    return false;
#endif
}

bool ga__json_number(const ga_json* json, uint32_t token, double* out) {
    const ga_json_token* t = &json->tokens[token];
    if (t->type != GA_JSON_NUMBER) return false;
    const char* s = json->text + t->start;
    size_t n = t->end - t->start;
    /* Fast path: small non-negative integers, the bulk of glTF numbers. */
    if (n <= 15) {
        uint64_t v = 0;
        size_t i = 0;
        while (i < n && s[i] >= '0' && s[i] <= '9') v = v * 10 + (uint64_t)(s[i++] - '0');
        if (i == n) { *out = (double)v; return true; }
    }
    if (number_fast(s, n, out)) return true;
    char buffer[512];
    if (n >= sizeof buffer) {
        /* Valid but absurdly long numbers: keep the significant prefix semantics of strtod by
         * copying to the heap would be unbounded; treat as out of range instead. */
        *out = HUGE_VAL;
        return true;
    }
    memcpy(buffer, s, n);
    buffer[n] = 0;
    /* strtod follows LC_NUMERIC: write the number with the current locale's decimal point. */
    char point = localeconv()->decimal_point[0];
    if (point != '.') {
        char* dot = memchr(buffer, '.', n);
        if (dot) *dot = point;
    }
    *out = strtod(buffer, NULL);
    return true;
}

static uint32_t read_hex4(const char* s) {
    uint32_t v = 0;
    for (int i = 0; i < 4; i++) v = (v << 4) | (uint32_t)ga__hex_value(s[i]);
    return v;
}

static size_t put_utf8(char* out, uint32_t cp) {
    if (cp < 0x80) { out[0] = (char)cp; return 1; }
    if (cp < 0x800) { out[0] = (char)(0xC0 | (cp >> 6)); out[1] = (char)(0x80 | (cp & 0x3F)); return 2; }
    if (cp < 0x10000) {
        out[0] = (char)(0xE0 | (cp >> 12)); out[1] = (char)(0x80 | ((cp >> 6) & 0x3F)); out[2] = (char)(0x80 | (cp & 0x3F));
        return 3;
    }
    out[0] = (char)(0xF0 | (cp >> 18)); out[1] = (char)(0x80 | ((cp >> 12) & 0x3F));
    out[2] = (char)(0x80 | ((cp >> 6) & 0x3F)); out[3] = (char)(0x80 | (cp & 0x3F));
    return 4;
}

bool ga__json_string(const ga_json* json, uint32_t token, ga_arena* arena, ga_string* out) {
    const ga_json_token* t = &json->tokens[token];
    if (t->type != GA_JSON_STRING) return false;
    const char* s = json->text + t->start;
    size_t n = t->end - t->start;
    if (!t->escaped) {
        char* copy = ga__arena_strndup(arena, s, n);
        if (!copy) return false;
        out->data = copy;
        out->length = n;
        return true;
    }
    /* Escapes never grow the text: \uXXXX (6 bytes) is at most 3 UTF-8 bytes, a pair 12 -> 4. */
    char* buffer = (char*)ga__arena_alloc(arena, n + 1);
    if (!buffer) return false;
    size_t o = 0;
    for (size_t i = 0; i < n;) {
        if (s[i] != '\\') { buffer[o++] = s[i++]; continue; }
        char e = s[i + 1];
        i += 2;
        switch (e) {
        case 'b': buffer[o++] = '\b'; break;
        case 'f': buffer[o++] = '\f'; break;
        case 'n': buffer[o++] = '\n'; break;
        case 'r': buffer[o++] = '\r'; break;
        case 't': buffer[o++] = '\t'; break;
        case 'u': {
            uint32_t cp = read_hex4(s + i);
            i += 4;
            if (cp >= 0xD800 && cp <= 0xDBFF && i + 6 <= n && s[i] == '\\' && s[i + 1] == 'u') {
                uint32_t low = read_hex4(s + i + 2);
                if (low >= 0xDC00 && low <= 0xDFFF) {
                    cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
                    i += 6;
                }
            }
            if (cp >= 0xD800 && cp <= 0xDFFF) cp = 0xFFFD;   /* lone surrogate */
            o += put_utf8(buffer + o, cp);
            break;
        }
        default: buffer[o++] = e; break;   /* " \ / */
        }
    }
    buffer[o] = 0;
    out->data = buffer;
    out->length = o;
    return true;
}
