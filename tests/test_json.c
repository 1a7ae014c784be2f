/* Strict JSON: everything RFC 8259 forbids must be INVALID_JSON, reported at the first offending
 * byte; the tokens of valid input carry exact extents, child counts and subtree ends. */
#include "test_support.h"

#include "io/json.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MINIMAL "\"asset\":{\"version\":\"2.0\"}"

static void assert_load_code(const char* json, size_t size, ga_result expected, const char* code, const char* pointer) {
    ts_diags d;
    ga_document* doc = NULL;
    ga_result r = ts_load_bytes(json, size, &d, &doc);
    if (r != expected || (code && !(pointer ? ts_has_at(&d, code, pointer) : ts_has(&d, code)))) {
        printf("input: %.*s\nresult %s, wanted %s / %s at %s\n", (int)(size > 200 ? 200 : size), json,
               ga_result_string(r), ga_result_string(expected), code ? code : "-", pointer ? pointer : "-");
        ts_print(&d);
    }
    assert_int_equal(r, expected);
    if (code) assert_true(pointer ? ts_has_at(&d, code, pointer) : ts_has(&d, code));
    ga_document_free(doc);
}

static void invalid(const char* json) {
    assert_load_code(json, strlen(json), GA_ERROR_INVALID_JSON, "INVALID_JSON", "");
}
static void valid(const char* json) { assert_load_code(json, strlen(json), GA_SUCCESS, NULL, NULL); }

static void test_syntax_errors(void** state) {
    (void)state;
    invalid("");
    invalid("   ");
    invalid("\xEF\xBB\xBF{" MINIMAL "}");
    invalid("{" MINIMAL);
    invalid("{\"asset\":{\"version\":\"2.0");
    invalid("{" MINIMAL ",}");
    invalid("{" MINIMAL ",\"nodes\":[{},]}");
    invalid("{" MINIMAL ",\"nodes\":[{} {}]}");
    invalid("{" MINIMAL " \"scene\":0}");
    invalid("{\"asset\" {\"version\":\"2.0\"}}");
    invalid("{/* c */" MINIMAL "}");
    invalid("{" MINIMAL ",\"extras\":NaN}");
    invalid("{" MINIMAL ",\"extras\":'x'}");
    invalid("{" MINIMAL "} x");
    invalid("{" MINIMAL "} {}");
    invalid("{" MINIMAL ",\"extras\":01}");
    invalid("{" MINIMAL ",\"extras\":1.}");
    invalid("{" MINIMAL ",\"extras\":-}");
    invalid("{" MINIMAL ",\"extras\":1e}");
    invalid("{" MINIMAL ",\"extras\":tru}");
    invalid("{" MINIMAL ",\"extras\":\"a\tb\"}");
    invalid("{" MINIMAL ",\"extras\":\"\\x\"}");
    invalid("{" MINIMAL ",\"extras\":\"\xff\xfe\"}");
    invalid("{" MINIMAL ",\"extras\":\"\xc0\xaf\"}");
    invalid("{" MINIMAL ",\"extras\":[1,2}");
    invalid("{" MINIMAL ",\"extras\":{\"a\":1,}}");
    invalid("{" MINIMAL ",\"extras\":{\"a\"}}");
    invalid("{" MINIMAL ",\"extras\":{1:2}}");
}

static void test_nul_bytes(void** state) {
    (void)state;
    const char in_string[] = "{\"asset\":{\"version\":\"2.\0\"}}";
    assert_load_code(in_string, sizeof in_string - 1, GA_ERROR_INVALID_JSON, "INVALID_JSON", "");
    const char after[] = "{\"asset\":{\"version\":\"2.0\"}}\0";
    assert_load_code(after, sizeof after - 1, GA_ERROR_INVALID_JSON, "INVALID_JSON", "");
}

static void test_valid_json(void** state) {
    (void)state;
    valid("{" MINIMAL "}");
    valid(" \n\t{ " MINIMAL " } \r\n ");
    valid("{" MINIMAL ",\"extras\":{\"a\":[1,-0.5e+3,true,false,null,\"\\u00e9\\ud83d\\ude00\\n\"],\"b\":{}}}");
    valid("{" MINIMAL ",\"extras\":\"\\ud800 lone surrogate\"}");
    valid("{" MINIMAL ",\"extras\":\"caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80\"}");
    /* Duplicate keys: the last one wins (spec SHOULD), no error. */
    valid("{\"asset\":{\"version\":\"1.0\"}," MINIMAL "}");
}

static void test_string_decoding(void** state) {
    (void)state;
    ga_document* doc = NULL;
    ts_diags d;
    assert_int_equal(
        ts_load_json("{" MINIMAL ",\"nodes\":[{\"name\":\"a\\\"b\\u00e9\\ud83d\\ude00\\ud800\"}]}", &d, &doc),
        GA_SUCCESS);
    assert_string_equal(doc->nodes[0].name.data, "a\"b\xc3\xa9\xf0\x9f\x98\x80\xef\xbf\xbd");
    assert_int_equal(doc->nodes[0].name.length, strlen("a\"b\xc3\xa9\xf0\x9f\x98\x80\xef\xbf\xbd"));
    ga_document_free(doc);
}

static void test_root_not_object(void** state) {
    (void)state;
    assert_load_code("[]", 2, GA_ERROR_INVALID_GLTF, "TYPE_MISMATCH", "");
    assert_load_code("\"x\"", 3, GA_ERROR_INVALID_GLTF, "TYPE_MISMATCH", "");
    assert_load_code("1", 1, GA_ERROR_INVALID_GLTF, "TYPE_MISMATCH", "");
}

/* Nesting is bounded by the depth limit and costs no stack: 10^6 levels fail cleanly. */
static void test_deep_nesting(void** state) {
    (void)state;
    size_t depth = 1000000;
    size_t size = depth * 2 + 64;
    char* json = malloc(size);
    assert_non_null(json);
    size_t n = (size_t)sprintf(json, "{" MINIMAL ",\"extras\":");
    memset(json + n, '[', depth);
    n += depth;
    memset(json + n, ']', depth);
    n += depth;
    json[n++] = '}';
    assert_load_code(json, n, GA_ERROR_LIMIT_EXCEEDED, "LIMIT_JSON_DEPTH", "");
    free(json);
    /* 100 levels are fine. */
    char small[512];
    n = (size_t)sprintf(small, "{" MINIMAL ",\"extras\":");
    memset(small + n, '[', 100);
    memset(small + n + 100, ']', 100);
    small[n + 200] = '}';
    assert_load_code(small, n + 201, GA_SUCCESS, NULL, NULL);
}

/* ga__json_parse directly: the result, the first diagnostic's code and its byte offset. */
static ga_result parse_first_error(const char* json, size_t size, uint64_t max_depth, ts_diags* d) {
    ga_allocator allocator = ga__allocator_or_default(NULL);
    ga_limits limits;
    memset(&limits, 0, sizeof limits);
    limits.max_json_depth = max_depth;
    ga_diag_sink sink;
    memset(d, 0, sizeof *d);
    ga__sink_init(&sink, ts_collect, d, 0);
    ga_json out;
    ga_result r = ga__json_parse(json, size, &allocator, &limits, &sink, &out);
    if (r == GA_SUCCESS) ga__json_free(&out, &allocator);
    return r;
}

typedef struct offset_case {
    const char* json;
    const char* needle; /* the error is at the first occurrence of needle + delta ... */
    int delta;          /* ... or, with needle NULL, at the end of the input */
    ga_result result;
} offset_case;

/* One error per input, reported at the byte that makes the input invalid (the opening quote for a
 * bad escape, the start for a bad number or literal, the end for a truncated input). */
static void test_error_offsets(void** state) {
    (void)state;
    static const offset_case cases[] = {
        {"[1,]", ",]", 0, GA_ERROR_INVALID_JSON},
        {"{\"a\":1,}", ",}", 0, GA_ERROR_INVALID_JSON},
        {"{\"a\"}", "}", 0, GA_ERROR_INVALID_JSON},
        {"{\"a\":}", ":}", 1, GA_ERROR_INVALID_JSON},
        {"[1 2]", "2", 0, GA_ERROR_INVALID_JSON},
        {"{\"a\" 1}", "1", 0, GA_ERROR_INVALID_JSON},
        {"{\"a\":1 \"b\":2}", "\"b", 0, GA_ERROR_INVALID_JSON},
        {"{1:2}", "1", 0, GA_ERROR_INVALID_JSON},
        {"[1,,2]", ",2", 0, GA_ERROR_INVALID_JSON},
        {"[1}", "}", 0, GA_ERROR_INVALID_JSON},
        {"{\"a\":1} x", "x", 0, GA_ERROR_INVALID_JSON},
        {"{\"a\":1} {}", "{}", 0, GA_ERROR_INVALID_JSON},
        {"{\"a\":01}", "01", 0, GA_ERROR_INVALID_JSON},
        {"{\"a\":1.}", "1.", 0, GA_ERROR_INVALID_JSON},
        {"{\"a\":-}", "-", 0, GA_ERROR_INVALID_JSON},
        {"[1x]", "1x", 0, GA_ERROR_INVALID_JSON},
        {"[nul]", "nul", 0, GA_ERROR_INVALID_JSON},
        {"{\"a\\q\":1}", "\"a", 0, GA_ERROR_INVALID_JSON},
        {"{\"a\":\"\\u12G4\"}", "\"\\u", 0, GA_ERROR_INVALID_JSON},
        {"{\"a\":\"x\xffy\"}", "\xff", 0, GA_ERROR_INVALID_JSON},
        {"{\"a\":\"x\xed\xa0\x80\"}", "\xed", 0, GA_ERROR_INVALID_JSON},
        {"{\"a\":\"x\ty\"}", "\t", 0, GA_ERROR_INVALID_JSON},
        /* the control character, not the end of the (now unterminated) string */
        {"{\"a\x01:1}", "\x01", 0, GA_ERROR_INVALID_JSON},
        {"{\"a\":[1,2", NULL, 0, GA_ERROR_INVALID_JSON},
        {"{\"a\":\"xy", NULL, 0, GA_ERROR_INVALID_JSON},
        {"{\"a\":tru", NULL, 0, GA_ERROR_INVALID_JSON},
        {"{\"a\":\"\\u12", NULL, 0, GA_ERROR_INVALID_JSON},
        {"{\"a\":\"x\\", NULL, 0, GA_ERROR_INVALID_JSON},
        {" \n ", NULL, 0, GA_ERROR_INVALID_JSON},
        /* depth limit 3 below: the fourth bracket */
        {"[[[[1]]]]", "[1", 0, GA_ERROR_LIMIT_EXCEEDED},
        {"{\"a\":{\"b\":[{\"c\":1}]}}", "{\"c", 0, GA_ERROR_LIMIT_EXCEEDED},
        /* the first error in document order wins, even when deeper nesting follows */
        {"[1 2,[[[[[[]]]]]]]", "2", 0, GA_ERROR_INVALID_JSON},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const offset_case* c = &cases[i];
        size_t size = strlen(c->json);
        int64_t expected = c->needle ? (int64_t)(strstr(c->json, c->needle) - c->json) + c->delta : (int64_t)size;
        const char* code = c->result == GA_ERROR_LIMIT_EXCEEDED ? "LIMIT_JSON_DEPTH" : "INVALID_JSON";
        ts_diags d;
        ga_result r = parse_first_error(c->json, size, 3, &d);
        if (r != c->result || !ts_has_offset(&d, code, expected)) {
            printf("case %zu: %s\nresult %s, wanted %s at %lld\n", i, c->json, ga_result_string(r), code,
                   (long long)expected);
            ts_print(&d);
        }
        assert_int_equal(r, c->result);
        assert_true(ts_has_offset(&d, code, expected));
    }
}

/* Extents, child counts (an object counts its keys, a key has its value), subtree ends, escapes. */
static void test_token_structure(void** state) {
    (void)state;
    const char* text = "{\"a\":[1,{\"b\":null}],\"c\":\"x\\n\"}";
    ga_allocator allocator = ga__allocator_or_default(NULL);
    ga_diag_sink sink;
    ts_diags d;
    memset(&d, 0, sizeof d);
    ga__sink_init(&sink, ts_collect, &d, 0);
    ga_json json;
    assert_int_equal(ga__json_parse(text, strlen(text), &allocator, NULL, &sink, &json), GA_SUCCESS);
    static const ga_json_token expected[] = {
        /* start, end, size (numbers: the converted value), next, type, escaped (numbers: number_kind) */
        {0, 30, {2}, 9, GA_JSON_OBJECT, {0}},  {2, 3, {1}, 2, GA_JSON_STRING, {0}},
        {5, 19, {2}, 7, GA_JSON_ARRAY, {0}},   {6, 7, {1}, 4, GA_JSON_NUMBER, {GA_JSON_NUMBER_U32}},
        {8, 18, {1}, 7, GA_JSON_OBJECT, {0}},  {10, 11, {1}, 6, GA_JSON_STRING, {0}},
        {13, 17, {0}, 7, GA_JSON_NULL, {0}},   {21, 22, {1}, 8, GA_JSON_STRING, {0}},
        {25, 28, {0}, 9, GA_JSON_STRING, {1}},
    };
    assert_int_equal(json.count, 9);
    for (uint32_t i = 0; i < 9; i++) {
        const ga_json_token* t = &json.tokens[i];
        const ga_json_token* e = &expected[i];
        if (t->start != e->start || t->end != e->end || t->size != e->size || t->next != e->next ||
            t->type != e->type || t->escaped != e->escaped)
            printf("token %u: %u %u %u %u %u %u\n", i, t->start, t->end, t->size, t->next, t->type, t->escaped);
        assert_int_equal(t->start, e->start);
        assert_int_equal(t->end, e->end);
        assert_int_equal(t->size, e->size);
        assert_int_equal(t->next, e->next);
        assert_int_equal(t->type, e->type);
        assert_int_equal(t->escaped, e->escaped);
    }
    ga__json_free(&json, &allocator);
}

/* A string of 2^21 commas: counting ',' everywhere would bound 2^21 tokens (40 MiB, over the 8 x
 * budget); the exact, string-aware bound is 5 tokens, so the document loads. */
static void test_token_bound_ignores_strings(void** state) {
    (void)state;
    size_t commas = (size_t)1 << 21;
    const char* head = "{" MINIMAL ",\"extras\":\"";
    size_t n = strlen(head);
    char* json = malloc(n + commas + 3);
    assert_non_null(json);
    memcpy(json, head, n);
    memset(json + n, ',', commas);
    memcpy(json + n + commas, "\"}", 2);
    assert_load_code(json, n + commas + 2, GA_SUCCESS, NULL, NULL);
    free(json);
}

/* ga__json_number against strtod (the oracle, correctly rounded in glibc) on generated numbers of
 * every shape the fast path handles or hands on: integers, 1-20 significant digits, leading zeros,
 * exponents inside and outside +-22, negative zero. The bits must match. */
static void test_number_conversion(void** state) {
    (void)state;
    enum { COUNT = 20000 };
    char* text = malloc((size_t)COUNT * 48 + 16);
    assert_non_null(text);
    size_t n = 0;
    uint64_t x = 0x9E3779B97F4A7C15u;
    text[n++] = '[';
    for (int i = 0; i < COUNT; i++) {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        if (i) text[n++] = ',';
        if (x & 1) text[n++] = '-';
        unsigned int_digits = (unsigned)((x >> 1) % 4), frac_digits = (unsigned)((x >> 3) % 18),
                 zeros = (unsigned)((x >> 8) % 4);
        uint64_t y = x;
        if (int_digits == 0) text[n++] = '0';
        for (unsigned d = 0; d < int_digits; d++, y /= 10) text[n++] = (char)('0' + (d == 0 ? 1 + y % 9 : y % 10));
        if (frac_digits) {
            text[n++] = '.';
            for (unsigned d = 0; d < zeros; d++) text[n++] = '0';
            for (unsigned d = 0; d < frac_digits; d++) {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                text[n++] = (char)('0' + x % 10);
            }
        }
        if ((x >> 12) % 3 == 0)
            n += (size_t)sprintf(text + n, "e%s%d", (x >> 14) & 1 ? "-" : "", (int)((x >> 15) % 40));
    }
    text[n++] = ']';
    text[n] = 0;
    ga_allocator allocator = ga__allocator_or_default(NULL);
    ga_diag_sink sink;
    ts_diags d;
    memset(&d, 0, sizeof d);
    ga__sink_init(&sink, ts_collect, &d, 0);
    ga_json json;
    assert_int_equal(ga__json_parse(text, n, &allocator, NULL, &sink, &json), GA_SUCCESS);
    assert_int_equal(json.count, COUNT + 1);
    uint32_t converted = 0;
    for (uint32_t i = 1; i < json.count; i++) {
        char number[64];
        size_t length = json.tokens[i].end - json.tokens[i].start;
        memcpy(number, text + json.tokens[i].start, length);
        number[length] = 0;
        double expected = strtod(number, NULL), got = 0;
        assert_true(ga__json_number(&json, i, &got));
        if (memcmp(&expected, &got, sizeof got) != 0) printf("%s: %.17g, strtod %.17g\n", number, got, expected);
        assert_memory_equal(&expected, &got, sizeof got);
        /* what the tokenizer converted as it scanned: the same bits */
        float expected_float = (float)expected, got_float = 0;
        assert_true(ga__json_float(&json, i, &got_float));
        assert_memory_equal(&expected_float, &got_float, sizeof got_float);
        if (json.tokens[i].number_kind == GA_JSON_NUMBER_U32) assert_true((double)json.tokens[i].number == expected);
        converted += json.tokens[i].number_kind != GA_JSON_NUMBER_TEXT;
    }
    assert_true(converted > COUNT / 2); /* most shapes are on the fast path */
    ga__json_free(&json, &allocator);
    free(text);
}

/* Which numbers the tokenizer converts (and how), and which it leaves to ga__json_number. */
static void test_numbers_converted_while_scanning(void** state) {
    (void)state;
    static const struct {
        const char* text;
        uint16_t kind;
    } cases[] = {
        {"0", GA_JSON_NUMBER_U32},
        {"4294967295", GA_JSON_NUMBER_U32},
        {"4294967296", GA_JSON_NUMBER_FLOAT}, /* plain, but not a u32 */
        {"-1", GA_JSON_NUMBER_FLOAT},
        {"-0", GA_JSON_NUMBER_FLOAT},
        {"2.0", GA_JSON_NUMBER_FLOAT},
        {"1e0", GA_JSON_NUMBER_FLOAT},
        {"0.48312974", GA_JSON_NUMBER_FLOAT},
        {"-0.680179238", GA_JSON_NUMBER_FLOAT},
        {"1.5E-3", GA_JSON_NUMBER_FLOAT},
        {"1e22", GA_JSON_NUMBER_FLOAT},
        {"1e23", GA_JSON_NUMBER_TEXT},                 /* 10^23 is not an exact double */
        {"9007199254740993", GA_JSON_NUMBER_TEXT},     /* 2^53 + 1 */
        {"18.322420120239258", GA_JSON_NUMBER_TEXT},   /* 17 digits: over 2^53 */
        {"12345678901234567890", GA_JSON_NUMBER_TEXT}, /* 20 digits */
        {"0.0000000000000000000001", GA_JSON_NUMBER_TEXT},
    };
    ga_allocator allocator = ga__allocator_or_default(NULL);
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        char text[64];
        int n = snprintf(text, sizeof text, "[%s]", cases[c].text);
        ga_diag_sink sink;
        ga__sink_init(&sink, NULL, NULL, 0);
        ga_json json;
        assert_int_equal(ga__json_parse(text, (size_t)n, &allocator, NULL, &sink, &json), GA_SUCCESS);
        const ga_json_token* t = &json.tokens[1];
        if (t->number_kind != cases[c].kind) printf("%s: kind %u\n", cases[c].text, t->number_kind);
        assert_int_equal(t->number_kind, cases[c].kind);
        double expected = strtod(cases[c].text, NULL), got = 0;
        assert_true(ga__json_number(&json, 1, &got));
        assert_memory_equal(&expected, &got, sizeof got);
        float expected_float = (float)expected, got_float = 0;
        assert_true(ga__json_float(&json, 1, &got_float));
        assert_memory_equal(&expected_float, &got_float, sizeof got_float);
        ga__json_free(&json, &allocator);
    }
}

/* Number extents at every length around the tokenizer's 16-byte digit steps, with the input ending
 * right after the number (an exact-size heap copy, so ASan sees any read past the end): integer and
 * fraction digits, exponents, and a non-digit byte (also >= 0x80) right after the digits. */
static void test_number_extents(void** state) {
    (void)state;
    ga_allocator allocator = ga__allocator_or_default(NULL);
    static const char* const forms[] = {"[%s]", "[0.%s]", "[-%s.5e-7]", "[%s,1]", "[-0.%s ]", "%s"};
    for (size_t f = 0; f < sizeof forms / sizeof forms[0]; f++) {
        for (int length = 1; length <= 40; length++) {
            char digits[48], text[96];
            for (int k = 0; k < length; k++) digits[k] = (char)('1' + (k * 7) % 9);
            digits[length] = 0;
            int n = snprintf(text, sizeof text, forms[f], digits);
            char* exact = malloc((size_t)n);
            assert_non_null(exact);
            memcpy(exact, text, (size_t)n);
            ga_diag_sink sink;
            ga__sink_init(&sink, NULL, NULL, 0);
            ga_json json;
            assert_int_equal(ga__json_parse(exact, (size_t)n, &allocator, NULL, &sink, &json), GA_SUCCESS);
            const ga_json_token* number = &json.tokens[json.count > 1 ? 1 : 0];
            const char* start = text[0] == '[' ? text + 1 : text;
            size_t extent = strcspn(start, ",] ");
            assert_int_equal(number->type, GA_JSON_NUMBER);
            assert_int_equal(number->start, (uint32_t)(start - text));
            assert_int_equal(number->end - number->start, extent);
            ga__json_free(&json, &allocator);
            /* a byte that is no digit right after the digits makes the value invalid, at its start */
            static const char bad[3] = {'x', (char)0x80, ':'};
            for (int b = 0; b < 3 && text[0] == '[' && 1 + extent + 1 < (size_t)n; b++) {
                text[1 + extent] = bad[b];
                memcpy(exact, text, (size_t)n);
                ts_diags d;
                memset(&d, 0, sizeof d);
                ga__sink_init(&sink, ts_collect, &d, 0);
                assert_int_equal(ga__json_parse(exact, (size_t)n, &allocator, NULL, &sink, &json),
                                 GA_ERROR_INVALID_JSON);
                assert_true(ts_has_offset(&d, "INVALID_JSON", 1));
                ga__json_free(&json, &allocator);
            }
            free(exact);
        }
    }
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_syntax_errors),
        cmocka_unit_test(test_nul_bytes),
        cmocka_unit_test(test_valid_json),
        cmocka_unit_test(test_string_decoding),
        cmocka_unit_test(test_root_not_object),
        cmocka_unit_test(test_deep_nesting),
        cmocka_unit_test(test_error_offsets),
        cmocka_unit_test(test_token_structure),
        cmocka_unit_test(test_token_bound_ignores_strings),
        cmocka_unit_test(test_number_conversion),
        cmocka_unit_test(test_numbers_converted_while_scanning),
        cmocka_unit_test(test_number_extents),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
