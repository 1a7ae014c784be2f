/* Strict JSON (RFC 8259) in one pass: a tokenizer that checks the grammar as it goes (separators,
 * trailing commas, numbers, literals, escapes, control characters, UTF-8, nesting depth) and writes
 * ga_json_token records in document order, each container's subtree end included for O(1) skipping.
 * Everything is iterative: nesting costs heap (an explicit stack bounded by max_depth), never C stack,
 * and no step costs more than O(1) per byte. The first error in document order is reported. */
#include "io/json.h"

#include <locale.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>

#if defined(__SSE2__) && !defined(GA_NO_SIMD)
#    include <emmintrin.h>
#    define GA_JSON_SSE2 1
#endif

enum { GA_DEFAULT_MAX_DEPTH = 512 };

static bool ga__is_ws(unsigned char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

/* ---- token bound ------------------------------------------------------------------------------ */

/* Every value but the root follows one of [ { , : outside strings, so 1 + their count bounds the
 * token count. Counting them everywhere (strings included) is a looser bound that needs no string
 * tracking, so it runs at vector speed; the exact count below is used only when the loose one
 * does not fit the memory budget. */
static size_t ga__count_structural_bytes(const unsigned char* s, size_t n) {
    size_t count = 0, i = 0;
#ifdef GA_JSON_SSE2
    const __m128i comma = _mm_set1_epi8(','), colon = _mm_set1_epi8(':'), bracket = _mm_set1_epi8('{');
    const __m128i case_bit = _mm_set1_epi8(0x20); /* '[' | 0x20 == '{'; ',' and ':' have the bit */
    const __m128i zero = _mm_setzero_si128();
    while (i + 16 <= n) {
        /* Per-byte counters of at most 255 blocks, then summed with psadbw. */
        __m128i acc = zero;
        size_t blocks = (n - i) / 16;
        if (blocks > 255) blocks = 255;
        for (size_t b = 0; b < blocks; b++, i += 16) {
            __m128i v = _mm_or_si128(_mm_loadu_si128((const __m128i*)(const void*)(s + i)), case_bit);
            __m128i hit = _mm_or_si128(_mm_or_si128(_mm_cmpeq_epi8(v, comma), _mm_cmpeq_epi8(v, colon)),
                                       _mm_cmpeq_epi8(v, bracket));
            acc = _mm_sub_epi8(acc, hit);
        }
        __m128i sums = _mm_sad_epu8(acc, zero);
        count += (size_t)_mm_cvtsi128_si32(sums) + (size_t)_mm_cvtsi128_si32(_mm_srli_si128(sums, 8));
    }
#endif
    for (; i < n; i++) {
        unsigned char c = s[i];
        count += c == ',' || c == ':' || c == '[' || c == '{';
    }
    return count;
}

/* The exact bound (strings skipped) and the deepest nesting, for inputs whose loose bound is over
 * the memory budget: the depth limit is then reported before the memory limit, as the depth is
 * what makes such an input big. */
typedef struct prescan_result {
    size_t token_bound;
    size_t max_depth;
    size_t deep_offset; /* where max_depth + 1 was first reached */
} prescan_result;

static prescan_result ga__prescan(const char* text, size_t size, size_t depth_limit) {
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

/* ---- scalar checks ---------------------------------------------------------------------------- */

typedef struct tokenizer {
    const unsigned char* s;
    size_t n;
    ga_json_token* tokens;
    uint32_t count, capacity;
    uint32_t* stack; /* token index of every open container */
    size_t depth, stack_capacity;
    uint64_t max_depth;
    const ga_allocator* allocator;
    size_t error_offset;
    const char* error;
} tokenizer;

static bool ga__fail(tokenizer* t, size_t offset, const char* message) {
    if (!t->error) {
        t->error = message;
        t->error_offset = offset;
    }
    return false;
}

static bool ga__is_digit(unsigned char c) { return (unsigned)(c - '0') < 10u; }

/* RFC 8259 number grammar: -?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?  Returns the end of the
 * longest valid number at `i`, or `i` when none starts there. */
/* Index of the first byte at or after i that is not an ASCII digit (or n). Sixteen bytes per step
 * where the input has them: glTF numbers carry up to 9 or 17 significant digits. */
static inline __attribute__((always_inline)) size_t ga__skip_digits(const unsigned char* s, size_t n, size_t i) {
#ifdef GA_JSON_SSE2
    if (i + 16 <= n) {
        const __m128i below = _mm_set1_epi8('0' - 1), above = _mm_set1_epi8('9' + 1);
        for (;;) {
            __m128i v = _mm_loadu_si128((const __m128i*)(const void*)(s + i));
            /* signed compares: bytes >= 0x80 are negative, so not digits */
            int digits = _mm_movemask_epi8(_mm_and_si128(_mm_cmpgt_epi8(v, below), _mm_cmplt_epi8(v, above)));
            if (digits != 0xFFFF) return i + (size_t)__builtin_ctz(~(unsigned)digits);
            i += 16;
            if (i + 16 > n) break;
        }
    }
#endif
    while (i < n && ga__is_digit(s[i])) i++;
    return i;
}

static inline __attribute__((always_inline)) size_t ga__scan_number(const unsigned char* s, size_t n, size_t i) {
    size_t start = i;
    if (i < n && s[i] == '-') i++;
    if (i >= n) return start;
    if (s[i] == '0') i++;
    else if (s[i] >= '1' && s[i] <= '9') i = ga__skip_digits(s, n, i + 1);
    else return start;
    if (i + 1 < n && s[i] == '.' && ga__is_digit(s[i + 1])) i = ga__skip_digits(s, n, i + 2);
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        size_t j = i + 1;
        if (j < n && (s[j] == '+' || s[j] == '-')) j++;
        if (j < n && ga__is_digit(s[j])) {
            while (j < n && ga__is_digit(s[j])) j++;
            i = j;
        }
    }
    return i;
}

/* ---- numbers converted while they are scanned ------------------------------------------------ */

/* 10^0 .. 10^22: the powers of ten that are exact doubles (the fast paths need plain double
 * evaluation, FLT_EVAL_METHOD 0: SSE2, NEON; not x87). */
#if defined(FLT_EVAL_METHOD) && FLT_EVAL_METHOD == 0
static const double ga__exact_powers_of_ten[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                                   1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                                   1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
#endif

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
#    define GA_JSON_SWAR 1
/* The decimal value of the first k (1..8) bytes at p, all ASCII digits, with 8 bytes readable: the
 * digits are shifted to the top of a 64-bit word, which leaves zero bytes (leading zeros) in front,
 * and the 8 bytes are combined pairwise (little-endian byte order). */
static inline uint64_t ga__digits_value8(const unsigned char* p, unsigned k) {
    uint64_t x;
    memcpy(&x, p, 8);
    /* a borrow starts in a byte past the k digits and is shifted out with it */
    x = (x - 0x3030303030303030u) << (64 - 8 * k);
    x = x * 10 + (x >> 8); /* pairs: byte 2k holds digits 2k, 2k+1 */
    return ((x & 0x000000FF000000FFu) * (100 + (1000000ull << 32)) +
            ((x >> 16) & 0x000000FF000000FFu) * (1 + (10000ull << 32))) >>
           32;
}
#endif

/* The decimal value of the `count` (<= 19) ASCII digits at s + i, continuing `w`. */
static inline uint64_t ga__digits_value(const unsigned char* s, size_t n, size_t i, size_t count, uint64_t w) {
#ifdef GA_JSON_SWAR
    for (; count >= 8; count -= 8, i += 8) w = w * 100000000u + ga__digits_value8(s + i, 8);
    if (count && i + 8 <= n) {
        static const uint32_t scale[8] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000};
        return w * scale[count] + ga__digits_value8(s + i, (unsigned)count);
    }
#endif
    for (; count; count--, i++) w = w * 10 + (uint64_t)(s[i] - '0');
    return w;
}

/* ga__scan_number (the same grammar and extent) that also converts what it can: plain integers below
 * 2^32, and the numbers of the exact fast path (see ga__number_fast) as the float of their double.
 * Numbers of more significant digits than that path takes are only scanned. */
static inline __attribute__((always_inline)) size_t
ga__scan_number_converting(const unsigned char* s, size_t n, size_t i, uint16_t* kind, uint32_t* value) {
    size_t start = i;
    *kind = GA_JSON_NUMBER_TEXT;
    bool negative = i < n && s[i] == '-';
    i += negative;
    if (i >= n) return start;
    uint64_t w = 0;
    size_t digits = 0; /* significant digits and zeros, integer and fraction */
    bool convertible = true;
    if (s[i] == '0') i++;
    else if (s[i] >= '1' && s[i] <= '9') {
        size_t first = i;
        w = (uint64_t)(s[i++] - '0');
        /* integer parts are short: indices, counts, the "12" of 12.5 */
        while (i < n && ga__is_digit(s[i]) && i - first < 19) w = w * 10 + (uint64_t)(s[i++] - '0');
        if (i < n && ga__is_digit(s[i])) i = ga__skip_digits(s, n, i);
        digits = i - first;
        convertible = digits <= 19;
    } else return start;
    long e = 0;
    bool plain = !negative;
    if (i + 1 < n && s[i] == '.' && ga__is_digit(s[i + 1])) {
        size_t fraction = i + 1;
        i = ga__skip_digits(s, n, fraction + 1);
        size_t length = i - fraction;
        /* 17 digits after a non-zero digit are >= 10^16 > 2^53: not for the fast path */
        if (convertible && digits + length <= (w ? 16u : 19u)) w = ga__digits_value(s, n, fraction, length, w);
        else convertible = false;
        digits += length;
        e = -(long)length;
        plain = false;
    }
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        size_t j = i + 1;
        bool exp_negative = false;
        if (j < n && (s[j] == '+' || s[j] == '-')) exp_negative = s[j++] == '-';
        if (j < n && ga__is_digit(s[j])) {
            long x = 0;
            for (; j < n && ga__is_digit(s[j]); j++)
                if (x < 100000) x = x * 10 + (s[j] - '0');
            e += exp_negative ? -x : x;
            i = j;
            plain = false;
        }
    }
    if (!convertible) return i;
    if (plain && w <= UINT32_MAX) {
        *kind = GA_JSON_NUMBER_U32;
        *value = (uint32_t)w;
        return i;
    }
#if defined(FLT_EVAL_METHOD) && FLT_EVAL_METHOD == 0
    double d;
    if (w == 0) d = 0.0;
    else if (w <= ((uint64_t)1 << 53) && e >= -22 && e <= 22)
        d = e < 0 ? (double)w / ga__exact_powers_of_ten[-e] : (double)w * ga__exact_powers_of_ten[e];
    else return i;
    float f = (float)(negative ? -d : d);
    memcpy(value, &f, sizeof f);
    *kind = GA_JSON_NUMBER_FLOAT;
#else
    (void)e;
#endif
    return i;
}

static bool ga__check_literal(tokenizer* t, size_t start, size_t end, ga_json_type* type) {
    size_t n = end - start;
    const char* s = (const char*)t->s + start;
    if (n == 4 && memcmp(s, "true", 4) == 0) {
        *type = GA_JSON_TRUE;
        return true;
    }
    if (n == 5 && memcmp(s, "false", 5) == 0) {
        *type = GA_JSON_FALSE;
        return true;
    }
    if (n == 4 && memcmp(s, "null", 4) == 0) {
        *type = GA_JSON_NULL;
        return true;
    }
    if (n > 0 && (s[0] == '-' || (s[0] >= '0' && s[0] <= '9'))) {
        *type = GA_JSON_NUMBER;
        if (ga__scan_number(t->s, end, start) != end) return ga__fail(t, start, "invalid number");
        return true;
    }
    return ga__fail(t, start, "invalid literal");
}

/* Length of a valid UTF-8 sequence at s (shortest form, no surrogates, <= U+10FFFF), or 0. */
static size_t ga__utf8_sequence(const unsigned char* s, size_t available) {
    unsigned char b = s[0];
    if (b < 0x80) return 1;
    size_t n;
    uint32_t min;
    uint32_t cp;
    if ((b & 0xE0) == 0xC0) {
        n = 2;
        min = 0x80;
        cp = b & 0x1Fu;
    } else if ((b & 0xF0) == 0xE0) {
        n = 3;
        min = 0x800;
        cp = b & 0x0Fu;
    } else if ((b & 0xF8) == 0xF0) {
        n = 4;
        min = 0x10000;
        cp = b & 0x07u;
    } else return 0;
    if (n > available) return 0;
    for (size_t i = 1; i < n; i++) {
        if ((s[i] & 0xC0) != 0x80) return 0;
        cp = (cp << 6) | (s[i] & 0x3Fu);
    }
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
    return n;
}

static bool ga__is_hex(unsigned char c) { return ga__is_digit(c) || (unsigned)((c | 0x20) - 'a') < 6u; }

/* Index of the first byte at or after i that is '"', '\\', a control character or non-ASCII. */
static size_t ga__skip_plain_string_bytes(const unsigned char* s, size_t n, size_t i) {
#ifdef GA_JSON_SSE2
    const __m128i quote = _mm_set1_epi8('"'), backslash = _mm_set1_epi8('\\'), space = _mm_set1_epi8(' ');
    while (i + 16 <= n) {
        __m128i v = _mm_loadu_si128((const __m128i*)(const void*)(s + i));
        /* signed compare: bytes >= 0x80 are negative, so "< ' '" also catches non-ASCII */
        __m128i stop = _mm_or_si128(_mm_or_si128(_mm_cmpeq_epi8(v, quote), _mm_cmpeq_epi8(v, backslash)),
                                    _mm_cmplt_epi8(v, space));
        int mask = _mm_movemask_epi8(stop);
        if (mask) return i + (size_t)__builtin_ctz((unsigned)mask);
        i += 16;
    }
#endif
    while (i < n && s[i] != '"' && s[i] != '\\' && s[i] >= 0x20 && s[i] < 0x80) i++;
    return i;
}

/* A string whose opening quote is at `quote`. Sets *end to the closing quote. Offsets of the errors:
 * a bad escape at the opening quote, a control character or bad UTF-8 at that byte, an
 * unterminated string where the input (or a NUL byte) ends. */
static inline __attribute__((always_inline)) bool ga__scan_string(tokenizer* t, size_t quote, size_t* end,
                                                                  uint16_t* escaped) {
    const unsigned char* s = t->s;
    size_t n = t->n;
    size_t i = quote + 1;
    for (;;) {
        i = ga__skip_plain_string_bytes(s, n, i);
        if (i >= n) return ga__fail(t, n, "unexpected end of JSON");
        unsigned char c = s[i];
        if (c == '"') {
            *end = i;
            return true;
        }
        if (c == '\\') {
            *escaped = 1;
            if (i + 1 >= n) return ga__fail(t, n, "unexpected end of JSON");
            unsigned char e = s[i + 1];
            if (e == 'u') {
                for (size_t k = i + 2; k < i + 6; k++) {
                    if (k >= n) return ga__fail(t, n, "unexpected end of JSON");
                    if (s[k] == 0) return ga__fail(t, k, "unexpected end of JSON");
                    if (!ga__is_hex(s[k])) return ga__fail(t, quote, "invalid escape in string");
                }
                i += 6;
            } else if (e == '"' || e == '\\' || e == '/' || e == 'b' || e == 'f' || e == 'n' || e == 'r' || e == 't') {
                i += 2;
            } else {
                return ga__fail(t, quote, "invalid escape in string");
            }
            continue;
        }
        if (c == 0) return ga__fail(t, i, "unexpected end of JSON");
        if (c < 0x20) return ga__fail(t, i, "control character in string");
        size_t len = ga__utf8_sequence(s + i, n - i);
        if (len == 0) return ga__fail(t, i, "invalid UTF-8 in string");
        i += len;
    }
}

/* A number or literal at `start`. Its extent runs to the next whitespace, ',', ']' or '}': bytes
 * up to there that are not part of it make the whole value invalid (reported at its start). */
static bool ga__scan_primitive(tokenizer* t, size_t start, size_t* end, ga_json_type* type) {
    const unsigned char* s = t->s;
    size_t n = t->n;
    unsigned char c = s[start];
    size_t i;
    if (c == '-' || ga__is_digit(c)) {
        i = ga__scan_number(s, n, start);
        if (i < n && (s[i] == ',' || s[i] == ']' || s[i] == '}' || ga__is_ws(s[i])) && i > start) {
            *end = i;
            *type = GA_JSON_NUMBER;
            return true;
        }
    }
    for (i = start; i < n; i++) {
        unsigned char b = s[i];
        if (b == ',' || b == ']' || b == '}' || ga__is_ws(b)) break;
        if (b == 0) return ga__fail(t, i, "unexpected end of JSON");
        if (b < 0x20 || b >= 0x7F) return ga__fail(t, start, "invalid literal");
    }
    if (i >= n) return ga__fail(t, n, "unexpected end of JSON");
    *end = i;
    return ga__check_literal(t, start, i, type);
}

/* ---- structure -------------------------------------------------------------------------------- */

static bool ga__starts_value(unsigned char c) {
    return c == '"' || c == '{' || c == '[' || c == '-' || ga__is_digit(c) || c == 't' || c == 'f' || c == 'n';
}

static inline __attribute__((always_inline)) size_t ga__skip_ws(const unsigned char* s, size_t n, size_t i) {
    if (i < n && s[i] > ' ') return i; /* the common case: no whitespace */
    while (i < n && ga__is_ws(s[i])) i++;
    return i;
}

/* What an unexpected byte at i means: the input ended, or a syntax error. */
static bool ga__fail_at(tokenizer* t, size_t i, const char* message) {
    if (i >= t->n) return ga__fail(t, t->n, "unexpected end of JSON");
    if (t->s[i] == 0) return ga__fail(t, i, "unexpected end of JSON");
    return ga__fail(t, i, message);
}

static void ga__put_token(ga_json_token* tok, uint32_t type, size_t start, size_t end, uint32_t next) {
    tok->start = (uint32_t)start;
    tok->end = (uint32_t)end;
    tok->size = 0;
    tok->next = next;
    tok->type = (uint16_t)type;
    tok->escaped = 0;
}

/* The state machine. The open container (`parent`, NULL at the root) and the token count live in
 * locals; the stack holds the token index of every enclosing container. */
static ga_result ga__tokenize(tokenizer* t) {
    const unsigned char* s = t->s;
    const size_t n = t->n;
    ga_json_token* const tokens = t->tokens;
    const uint32_t capacity = t->capacity;
    uint32_t count = 0;
    ga_json_token* parent = NULL;
    bool in_object = false;
    size_t i = 0;
    size_t comma = 0; /* offset of the last ',' (for a trailing comma error) */
    ga_result result = GA_SUCCESS;
    /* State: a value is expected (at the root, after '[', ',' in an array, or ':'). */
value:
    i = ga__skip_ws(s, n, i);
    if (i >= n) {
        ga__fail_at(t, i, "");
        result = GA_ERROR_INVALID_JSON;
        goto out;
    }
    if (count >= capacity) {
        ga__fail(t, i, "malformed JSON (too many values)");
        result = GA_ERROR_INVALID_JSON;
        goto out;
    }
    {
        unsigned char c = s[i];
        if (c == '-' || ga__is_digit(c)) {
            uint16_t kind;
            uint32_t number = 0;
            size_t end = ga__scan_number_converting(s, n, i, &kind, &number);
            if (end < n && end > i && (s[end] == ',' || s[end] == ']' || s[end] == '}' || ga__is_ws(s[end]))) {
                ga__put_token(&tokens[count], GA_JSON_NUMBER, i, end, count + 1);
                tokens[count].number = number;
                tokens[count].number_kind = kind;
                count++;
                i = end;
            } else {
                ga_json_type type;
                if (!ga__scan_primitive(t, i, &end, &type)) {
                    result = GA_ERROR_INVALID_JSON;
                    goto out;
                }
                ga__put_token(&tokens[count], (uint32_t)type, i, end, count + 1);
                count++;
                i = end;
            }
        } else if (c == '"') {
            size_t end;
            uint16_t escaped = 0;
            if (!ga__scan_string(t, i, &end, &escaped)) {
                result = GA_ERROR_INVALID_JSON;
                goto out;
            }
            ga__put_token(&tokens[count], GA_JSON_STRING, i + 1, end, count + 1);
            tokens[count].escaped = escaped;
            count++;
            i = end + 1;
        } else if (c == '{' || c == '[') {
            if (t->depth >= t->max_depth) {
                ga__fail(t, i, "nesting deeper than the limit");
                result = GA_ERROR_LIMIT_EXCEEDED;
                goto out;
            }
            if (t->depth == t->stack_capacity) {
                size_t grown_capacity = t->stack_capacity * 2;
                uint32_t* grown = (uint32_t*)ga__alloc_array(t->allocator, grown_capacity, sizeof *grown);
                if (!grown) {
                    result = GA_ERROR_OUT_OF_MEMORY;
                    goto out;
                }
                memcpy(grown, t->stack, t->depth * sizeof *grown);
                ga__free(t->allocator, t->stack);
                t->stack = grown;
                t->stack_capacity = grown_capacity;
            }
            if (parent && !in_object) parent->size++;
            t->stack[t->depth++] = count;
            parent = &tokens[count];
            in_object = c == '{';
            ga__put_token(parent, in_object ? GA_JSON_OBJECT : GA_JSON_ARRAY, i, i + 1, count + 1);
            count++;
            i = ga__skip_ws(s, n, i + 1);
            if (i < n && s[i] == (in_object ? '}' : ']')) goto close;
            if (in_object) goto key;
            goto value;
        } else if (ga__starts_value(c)) { /* true, false, null */
            size_t end;
            ga_json_type type;
            if (!ga__scan_primitive(t, i, &end, &type)) {
                result = GA_ERROR_INVALID_JSON;
                goto out;
            }
            ga__put_token(&tokens[count], (uint32_t)type, i, end, count + 1);
            count++;
            i = end;
        } else if (parent && c == (in_object ? '}' : ']')) {
            /* '[1,]' or '{"a":}' */
            if (in_object) ga__fail(t, i, "missing value after key");
            else ga__fail(t, comma, "unexpected character between values");
            result = GA_ERROR_INVALID_JSON;
            goto out;
        } else {
            ga__fail_at(t, i, c == ',' || c == ':' ? "unexpected character between values" : "invalid JSON syntax");
            result = GA_ERROR_INVALID_JSON;
            goto out;
        }
        if (parent && !in_object) parent->size++; /* object members count keys */
    }
    /* State: a value ended at i. */
after_value:
    if (!parent) goto done;
    i = ga__skip_ws(s, n, i);
    if (i >= n) {
        ga__fail_at(t, i, "");
        result = GA_ERROR_INVALID_JSON;
        goto out;
    }
    {
        unsigned char c = s[i];
        if (c == ',') {
            comma = i++;
            if (in_object) goto key;
            goto value;
        }
        if (c == (in_object ? '}' : ']')) goto close;
        ga__fail_at(t, i,
                    ga__starts_value(c) ? "missing ','"
                    : c == ':'          ? "unexpected character between values"
                                        : "invalid JSON syntax");
        result = GA_ERROR_INVALID_JSON;
        goto out;
    }
    /* State: the open container closes at i. */
close:
    parent->end = (uint32_t)(i + 1);
    parent->next = count;
    i++;
    t->depth--;
    if (t->depth) {
        parent = &tokens[t->stack[t->depth - 1]];
        in_object = parent->type == GA_JSON_OBJECT;
    } else {
        parent = NULL;
        in_object = false;
    }
    goto after_value;
    /* State: an object member's key is expected (after '{' or ','). */
key:
    i = ga__skip_ws(s, n, i);
    if (i >= n) {
        ga__fail_at(t, i, "");
        result = GA_ERROR_INVALID_JSON;
        goto out;
    }
    if (count >= capacity) {
        ga__fail(t, i, "malformed JSON (too many values)");
        result = GA_ERROR_INVALID_JSON;
        goto out;
    }
    {
        unsigned char c = s[i];
        if (c != '"') {
            if (c == '}') ga__fail(t, comma, "unexpected character between values");
            else
                ga__fail_at(t, i,
                            ga__starts_value(c)    ? "object key is not a string"
                            : c == ',' || c == ':' ? "unexpected character between values"
                                                   : "invalid JSON syntax");
            result = GA_ERROR_INVALID_JSON;
            goto out;
        }
        size_t end;
        uint16_t escaped = 0;
        if (!ga__scan_string(t, i, &end, &escaped)) {
            result = GA_ERROR_INVALID_JSON;
            goto out;
        }
        ga__put_token(&tokens[count], GA_JSON_STRING, i + 1, end, count + 1);
        tokens[count].escaped = escaped;
        tokens[count].size = 1; /* a key's child is its value */
        count++;
        parent->size++;
        i = ga__skip_ws(s, n, end + 1);
        if (i < n && s[i] == ':') {
            i = ga__skip_ws(s, n, i + 1);
            if (i < n && s[i] == '}') {
                ga__fail(t, i, "missing value after key");
                result = GA_ERROR_INVALID_JSON;
                goto out;
            }
            goto value;
        }
        if (i < n && s[i] == '}') ga__fail(t, i, "missing value after key");
        else ga__fail_at(t, i, i < n && ga__starts_value(s[i]) ? "missing ':'" : "unexpected character between values");
        result = GA_ERROR_INVALID_JSON;
        goto out;
    }
done:
    i = ga__skip_ws(s, n, i);
    if (i < n) {
        ga__fail(t, i, ga__starts_value(s[i]) ? "data after the root value" : "unexpected character between values");
        result = GA_ERROR_INVALID_JSON;
    }
out:
    t->count = count;
    return result;
}

static ga_result ga__report_invalid(ga_diag_sink* sink, const char* error, size_t offset, ga_result result) {
    ga__report_pointer_offset(sink, GA_SEVERITY_ERROR,
                              result == GA_ERROR_LIMIT_EXCEEDED ? "LIMIT_JSON_DEPTH" : "INVALID_JSON", "",
                              (int64_t)offset, "Invalid JSON data. Parser output: %s at byte %zu.", error, offset);
    return result;
}

ga_result ga__json_parse(const char* text, size_t size, const ga_allocator* allocator, const ga_limits* limits,
                         ga_diag_sink* sink, ga_json* out) {
    uint64_t max_depth = limits ? limits->max_json_depth : 0;
    memset(out, 0, sizeof *out);
    if (max_depth == 0) max_depth = GA_DEFAULT_MAX_DEPTH;
    const unsigned char* s = (const unsigned char*)text;
    if (size >= 3 && s[0] == 0xEF && s[1] == 0xBB && s[2] == 0xBF)
        return ga__report_invalid(sink, "BOM found at the beginning of UTF-8 stream", 0, GA_ERROR_INVALID_JSON);
    if (size > 0x7FFFFFF0u) return ga__report_invalid(sink, "JSON larger than 2 GiB", 0, GA_ERROR_LIMIT_EXCEEDED);
    tokenizer t;
    memset(&t, 0, sizeof t);
    t.s = s;
    t.n = size;
    t.max_depth = max_depth;
    t.allocator = allocator;
    /* A number or literal as the whole document ("1", "1 2"): its extent is everything but the
     * surrounding whitespace. */
    size_t first = ga__skip_ws(s, size, 0), last = size;
    while (last > first && ga__is_ws(s[last - 1])) last--;
    if (first == last) return ga__report_invalid(sink, "no value", size, GA_ERROR_INVALID_JSON);
    if (s[first] != '{' && s[first] != '[' && s[first] != '"') {
        ga_json_type type;
        if (!ga__check_literal(&t, first, last, &type))
            return ga__report_invalid(sink, t.error, t.error_offset, GA_ERROR_INVALID_JSON);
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
    const uint64_t budget = ga__memory_budget(limits, size);
    size_t capacity = ga__count_structural_bytes(s, size) + 1;
    if ((uint64_t)capacity * sizeof(ga_json_token) > budget) {
        prescan_result scan = ga__prescan(text, size, (size_t)max_depth);
        if (scan.max_depth > max_depth)
            return ga__report_invalid(sink, "nesting deeper than the limit", scan.deep_offset, GA_ERROR_LIMIT_EXCEEDED);
        capacity = scan.token_bound;
        if (capacity > 0xFFFFFFF0u) capacity = 0xFFFFFFF0u;
        if ((uint64_t)capacity * sizeof(ga_json_token) > budget) {
            ga__report(
                sink, GA_SEVERITY_ERROR, "LIMIT_MEMORY", "",
                "Up to %zu JSON values need more than %llu times the %zu JSON bytes (ga_limits.max_memory_ratio).",
                capacity, (unsigned long long)(limits && limits->max_memory_ratio ? limits->max_memory_ratio : 8),
                size);
            return GA_ERROR_LIMIT_EXCEEDED;
        }
    }
    if (capacity > 0xFFFFFFF0u) capacity = 0xFFFFFFF0u;
    t.capacity = (uint32_t)capacity;
    t.tokens = (ga_json_token*)ga__alloc_array(allocator, capacity, sizeof(ga_json_token));
    t.stack_capacity = 64;
    t.stack = (uint32_t*)ga__alloc_array(allocator, t.stack_capacity, sizeof(uint32_t));
    if (!t.tokens || !t.stack) {
        ga__free(allocator, t.tokens);
        ga__free(allocator, t.stack);
        return GA_ERROR_OUT_OF_MEMORY;
    }
    ga_result result = ga__tokenize(&t);
    ga__free(allocator, t.stack);
    if (result != GA_SUCCESS) {
        ga__free(allocator, t.tokens);
        if (result == GA_ERROR_OUT_OF_MEMORY) return result;
        return ga__report_invalid(sink, t.error, t.error_offset, result);
    }
    out->text = text;
    out->size = size;
    out->tokens = t.tokens;
    out->count = t.count;
    return GA_SUCCESS;
}

void ga__json_free(ga_json* json, const ga_allocator* allocator) {
    ga__free(allocator, json->tokens);
    json->tokens = NULL;
    json->count = 0;
}

/* Eight ASCII digits at p as a number, or false if any of the 8 bytes is not a digit: the bytes
 * are checked and combined in a 64-bit register (little-endian byte order). */
static bool ga__eight_digits(const char* p, uint64_t* value) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    uint64_t x;
    memcpy(&x, p, 8);
    /* every byte 0x30..0x39: high nibble 3, and adding 6 does not carry out of the low nibble */
    if (((x & 0xF0F0F0F0F0F0F0F0u) | (((x + 0x0606060606060606u) & 0xF0F0F0F0F0F0F0F0u) >> 4)) != 0x3333333333333333u)
        return false;
    x -= 0x3030303030303030u;
    x = x * 10 + (x >> 8); /* pairs: byte 2k holds digits 2k, 2k+1 */
    x = ((x & 0x000000FF000000FFu) * (100 + (1000000ull << 32)) +
         ((x >> 16) & 0x000000FF000000FFu) * (1 + (10000ull << 32))) >>
        32;
    *value = x;
    return true;
#else
    (void)p;
    (void)value;
    return false;
#endif
}

/* Exact fast path for the usual glTF numbers ("12", "-0.123456789", "1.5e-3"): the value is
 * w * 10^e with an integer w <= 2^53 and |e| <= 22, so w and 10^e are exact doubles and one IEEE
 * multiply or divide gives the correctly rounded result, the same as strtod. Needs plain double
 * evaluation (FLT_EVAL_METHOD 0: SSE2, NEON; not x87). The tokenizer checked the grammar, so
 * digits are where the grammar puts them. Returns false when the number needs strtod (more than
 * 19 digits, w > 2^53, |e| > 22). */
static bool ga__number_fast(const char* s, size_t n, double* out) {
#if defined(FLT_EVAL_METHOD) && FLT_EVAL_METHOD == 0
    const double* powers = ga__exact_powers_of_ten;
    const char* p = s;
    const char* end = s + n;
    bool negative = *p == '-';
    p += negative;
    const char* digits = p;
    uint64_t w = 0;
    while (p < end && ga__is_digit((unsigned char)*p)) w = w * 10 + (uint64_t)(*p++ - '0');
    long e = 0;
    size_t digit_count = (size_t)(p - digits);
    if (p < end && *p == '.') {
        const char* fraction = ++p;
        uint64_t eight;
        while (end - p >= 8 && ga__eight_digits(p, &eight)) {
            w = w * 100000000u + eight;
            p += 8;
        }
        while (p < end && ga__is_digit((unsigned char)*p)) w = w * 10 + (uint64_t)(*p++ - '0');
        e = -(long)(p - fraction);
        digit_count += (size_t)(p - fraction);
    }
    if (digit_count > 19) return false; /* w may have wrapped */
    if (p < end) {                      /* exponent: [eE][+-]?[0-9]+ */
        bool exp_negative = false;
        long x = 0;
        p++;
        if (*p == '+' || *p == '-') exp_negative = *p++ == '-';
        for (; p < end; p++)
            if (x < 100000) x = x * 10 + (*p - '0');
        e += exp_negative ? -x : x;
    }
    if (w > ((uint64_t)1 << 53)) return false;
    if (w == 0) {
        *out = negative ? -0.0 : 0.0;
        return true;
    }
    if (e < -22 || e > 22) return false;
    double v = (double)w;
    v = e < 0 ? v / powers[-e] : v * powers[e];
    *out = negative ? -v : v;
    return true;
#else
    (void)s;
    (void)n;
    (void)out;
    return false;
#endif
}

/* strtod for the numbers the fast path hands on; out of line, so that its stack buffer and call do
 * not cost the fast path a frame. */
#if defined(__GNUC__) || defined(__clang__)
__attribute__((noinline))
#endif
static bool
ga__number_slow(const char* s, size_t n, double* out) {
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

bool ga__json_number(const ga_json* json, uint32_t token, double* out) {
    const ga_json_token* t = &json->tokens[token];
    if (t->type != GA_JSON_NUMBER) return false;
    if (t->number_kind == GA_JSON_NUMBER_U32) {
        *out = (double)t->number;
        return true;
    }
    const char* s = json->text + t->start;
    size_t n = t->end - t->start;
    if (ga__number_fast(s, n, out)) return true;
    return ga__number_slow(s, n, out);
}

static uint32_t ga__read_hex4(const char* s) {
    uint32_t v = 0;
    for (int i = 0; i < 4; i++) v = (v << 4) | (uint32_t)ga__hex_value(s[i]);
    return v;
}

static size_t ga__put_utf8(char* out, uint32_t cp) {
    if (cp < 0x80) {
        out[0] = (char)cp;
        return 1;
    }
    if (cp < 0x800) {
        out[0] = (char)(0xC0 | (cp >> 6));
        out[1] = (char)(0x80 | (cp & 0x3F));
        return 2;
    }
    if (cp < 0x10000) {
        out[0] = (char)(0xE0 | (cp >> 12));
        out[1] = (char)(0x80 | ((cp >> 6) & 0x3F));
        out[2] = (char)(0x80 | (cp & 0x3F));
        return 3;
    }
    out[0] = (char)(0xF0 | (cp >> 18));
    out[1] = (char)(0x80 | ((cp >> 12) & 0x3F));
    out[2] = (char)(0x80 | ((cp >> 6) & 0x3F));
    out[3] = (char)(0x80 | (cp & 0x3F));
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
        if (s[i] != '\\') {
            buffer[o++] = s[i++];
            continue;
        }
        char e = s[i + 1];
        i += 2;
        switch (e) {
        case 'b': buffer[o++] = '\b'; break;
        case 'f': buffer[o++] = '\f'; break;
        case 'n': buffer[o++] = '\n'; break;
        case 'r': buffer[o++] = '\r'; break;
        case 't': buffer[o++] = '\t'; break;
        case 'u': {
            uint32_t cp = ga__read_hex4(s + i);
            i += 4;
            if (cp >= 0xD800 && cp <= 0xDBFF && i + 6 <= n && s[i] == '\\' && s[i + 1] == 'u') {
                uint32_t low = ga__read_hex4(s + i + 2);
                if (low >= 0xDC00 && low <= 0xDFFF) {
                    cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
                    i += 6;
                }
            }
            if (cp >= 0xD800 && cp <= 0xDFFF) cp = 0xFFFD; /* lone surrogate */
            o += ga__put_utf8(buffer + o, cp);
            break;
        }
        default: buffer[o++] = e; break; /* " \ / */
        }
    }
    buffer[o] = 0;
    out->data = buffer;
    out->length = o;
    return true;
}
