/* Strict JSON: everything jsmn lets through that RFC 8259 forbids must be INVALID_JSON. */
#include "test_support.h"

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

static void invalid(const char* json) { assert_load_code(json, strlen(json), GA_ERROR_INVALID_JSON, "INVALID_JSON", ""); }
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
    assert_int_equal(ts_load_json("{" MINIMAL ",\"nodes\":[{\"name\":\"a\\\"b\\u00e9\\ud83d\\ude00\\ud800\"}]}", &d, &doc), GA_SUCCESS);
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

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_syntax_errors), cmocka_unit_test(test_nul_bytes), cmocka_unit_test(test_valid_json),
        cmocka_unit_test(test_string_decoding), cmocka_unit_test(test_root_not_object), cmocka_unit_test(test_deep_nesting),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
