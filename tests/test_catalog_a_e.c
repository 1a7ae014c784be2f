/* Catalog rows A-E of /work/shared/research/reliability.md section 4 (JSON syntax, schema, index
 * ranges, accessor/buffer bounds, strides/alignment): one test per row, inputs generated in code.
 *
 * Rows where the library does not (yet) do what the catalog's "Runtime must" column says are listed
 * in known_gaps[]. For those the test checks the current behaviour is a clean result (no crash, a
 * valid ga_result, an error diagnostic for every failure) and FAILS if the row starts conforming, so
 * the list has to be kept honest. */
#include "test_support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define ASSET "\"asset\":{\"version\":\"2.0\"}"

typedef struct known_gap {
    const char* row;
    const char* reason;
} known_gap;

static const known_gap known_gaps[] = {
    /* Deliberate: the Khronos validator reports ROTATION_NON_UNIT as an error and gltfanim agrees with
     * it; with skip_validation the runtime normalises (a zero quaternion becomes the identity). */
    {"B11", "ROTATION_NON_UNIT is an error (validator behaviour), not a warning with normalisation"},
};

static size_t g_rows, g_passed, g_gaps;

static const known_gap* find_gap(const char* row) {
    for (size_t i = 0; i < sizeof known_gaps / sizeof known_gaps[0]; i++)
        if (strcmp(known_gaps[i].row, row) == 0) return &known_gaps[i];
    return NULL;
}

/* ---- one row: several inputs, each checked without aborting, verdict at the end ---------------- */

static const char* g_row;   /* current row id */
static int g_row_ok;        /* all inputs of the row behaved as the catalog says */
static int g_row_clean;     /* every result was a valid ga_result; every failure had an error diagnostic */
static ts_diags g_d;        /* diagnostics of the last load */

static void row_begin(const char* row) {
    g_row = row;
    g_row_ok = 1;
    g_row_clean = 1;
}

static void row_end(void) {
    const known_gap* gap = find_gap(g_row);
    g_rows++;
    if (gap) {
        if (g_row_ok) printf("%s: known gap now behaves as the catalog says: remove it from known_gaps[]\n", g_row);
        assert_false(g_row_ok);
        assert_true(g_row_clean);
        printf("%s: known gap (%s)\n", g_row, gap->reason);
        g_gaps++;
    } else {
        assert_true(g_row_ok);
        g_passed++;
    }
}

/* Records the outcome of one input. */
static void note(int ok, const char* input, size_t input_length, ga_result r, ga_result want, const char* code,
                 const char* pointer) {
    if (r < 0 || r >= GA_RESULT_COUNT) g_row_clean = 0;
    if (r != GA_SUCCESS && g_d.errors == 0) g_row_clean = 0;
    if (ok) return;
    g_row_ok = 0;
    if (find_gap(g_row)) {   /* expected: one line per deviating input */
        printf("%s [known gap] input %.*s\n  result %s, catalog wants %s with %s at %s\n", g_row,
               (int)(input_length > 160 ? 160 : input_length), input, ga_result_string(r), ga_result_string(want),
               code ? code : "-", pointer ? pointer : "-");
        return;
    }
    printf("%s: input %.*s\n  result %s, wanted %s with %s at %s\n", g_row, (int)(input_length > 300 ? 300 : input_length),
           input, ga_result_string(r), ga_result_string(want), code ? code : "-", pointer ? pointer : "-");
    ts_print(&g_d);
}

static ga_result load_with(const void* data, size_t size, const ga_limits* limits) {
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.diagnostic = ts_collect;
    options.diagnostic_user = &g_d;
    if (limits) options.limits = *limits;
    memset(&g_d, 0, sizeof g_d);
    ga_document* doc = NULL;
    ga_result r = ga_load_memory(&options, data, size, NULL, &doc);
    if (r != GA_SUCCESS && doc) g_row_clean = 0;   /* on failure *out_document must be NULL */
    ga_document_free(doc);
    return r;
}

static int diag_found(const char* code, const char* pointer) {
    if (!code) return 1;
    return pointer ? ts_has_at(&g_d, code, pointer) : ts_has(&g_d, code);
}

/* Loads `size` bytes; expects result `want` and diagnostic `code` at `pointer` (NULL: anywhere). */
static void bytes_expect(const void* data, size_t size, const ga_limits* limits, ga_result want, const char* code,
                         const char* pointer) {
    ga_result r = load_with(data, size, limits);
    note(r == want && diag_found(code, pointer), (const char*)data, size, r, want, code, pointer);
}

static void expect(const char* json, ga_result want, const char* code, const char* pointer) {
    bytes_expect(json, strlen(json), NULL, want, code, pointer);
}

static void fails(const char* json, const char* code, const char* pointer) { expect(json, GA_ERROR_INVALID_GLTF, code, pointer); }
static void warns(const char* json, const char* code, const char* pointer) { expect(json, GA_SUCCESS, code, pointer); }
static void json_fails(const char* json) { expect(json, GA_ERROR_INVALID_JSON, "INVALID_JSON", ""); }
static void accepts(const char* json) { expect(json, GA_SUCCESS, NULL, NULL); }

/* expect() for a malloc'ed JSON string, which it frees. */
static void expect_owned(char* json, ga_result want, const char* code, const char* pointer) {
    assert_non_null(json);
    expect(json, want, code, pointer);
    free(json);
}

/* Fails with any error result and one of the codes (NULL-terminated list) at `pointer` (NULL: anywhere). */
static void fails_any(const char* json, const char* const* codes, const char* pointer) {
    ga_result r = load_with(json, strlen(json), NULL);
    int found = 0;
    for (size_t i = 0; codes[i]; i++) found |= diag_found(codes[i], pointer);
    note(r != GA_SUCCESS && found, json, strlen(json), r, GA_ERROR_INVALID_GLTF, codes[0], pointer);
}

static int message_has(const char* code, const char* text) {
    for (size_t i = 0; i < g_d.count; i++)
        if (strcmp(g_d.items[i].code, code) == 0 && strstr(g_d.items[i].message, text)) return 1;
    return 0;
}

/* A document with one buffer of `bytes` bytes (a data: URI of zeros, or of `data`
 * when not NULL), the bufferViews `views` and accessors `accessors` (the arrays' insides), plus
 * `extra` root members (e.g. ",\"animations\":[...]"). */
static char* views_doc(size_t bytes, const void* data, const char* views, const char* accessors, const char* extra) {
    unsigned char pattern[4096];
    assert_true(bytes <= sizeof pattern);
    memset(pattern, 0, bytes);
    char* uri = ts_data_uri(data ? data : pattern, bytes);
    assert_non_null(uri);
    char* json = ts_format("{" ASSET ",\"buffers\":[{\"byteLength\":%zu,\"uri\":\"%s\"}],\"bufferViews\":[%s],"
                           "\"accessors\":[%s]%s}", bytes, uri, views, accessors, extra);
    free(uri);
    return json;
}

/* views_doc with one bufferView over the whole buffer, with the extra members `view` (e.g.
 * ",\"byteStride\":8" or ""). */
static char* accessor_doc(size_t bytes, const char* view, const char* accessors, const char* extra) {
    char* views = ts_format("{\"buffer\":0,\"byteLength\":%zu%s}", bytes, view);
    assert_non_null(views);
    char* json = views_doc(bytes, NULL, views, accessors, extra);
    free(views);
    return json;
}

/* ---- A. JSON syntax and encoding --------------------------------------------------------------- */

static void test_A1_empty_file(void** state) {
    (void)state;
    row_begin("A1");
    ga_result r = load_with("", 0, NULL);
    /* offset 0: in the diagnostic's offset or its message */
    int offset_ok = ts_has_offset(&g_d, "INVALID_JSON", 0) || message_has("INVALID_JSON", "at byte 0");
    note(r == GA_ERROR_INVALID_JSON && ts_has_at(&g_d, "INVALID_JSON", "") && offset_ok, "(0 bytes)", 9, r,
         GA_ERROR_INVALID_JSON, "INVALID_JSON (offset 0)", "");
    row_end();
}

static void test_A2_bom(void** state) {
    (void)state;
    row_begin("A2");
    json_fails("\xEF\xBB\xBF{" ASSET "}");
    row_end();
}

static void test_A3_truncated(void** state) {
    (void)state;
    row_begin("A3");
    static const char* inputs[] = {"{\"asset\":{\"version\":\"2.0\"", "{\"asset\":{\"version\":\"2.0"};
    for (size_t i = 0; i < 2; i++) {
        size_t n = strlen(inputs[i]);
        ga_result r = load_with(inputs[i], n, NULL);
        char at[64];
        snprintf(at, sizeof at, "at byte %zu", n);
        /* the byte offset of EOF: in the diagnostic's offset or its message */
        int offset_ok = ts_has_offset(&g_d, "INVALID_JSON", (int64_t)n) || message_has("INVALID_JSON", at);
        note(r == GA_ERROR_INVALID_JSON && ts_has_at(&g_d, "INVALID_JSON", "") && offset_ok, inputs[i], n, r,
             GA_ERROR_INVALID_JSON, "INVALID_JSON (EOF offset)", "");
    }
    row_end();
}

static void test_A4_non_strict_json(void** state) {
    (void)state;
    row_begin("A4");
    json_fails("{" ASSET ",}");
    json_fails("{" ASSET ",\"nodes\":[{},]}");
    json_fails("{/* comment */" ASSET "}");
    json_fails("{" ASSET " // comment\n}");
    json_fails("{" ASSET ",\"nodes\":[{\"translation\":[NaN,0,0]}]}");
    json_fails("{" ASSET ",\"nodes\":[{\"translation\":[Infinity,0,0]}]}");
    json_fails("{'asset':{'version':'2.0'}}");
    json_fails("{" ASSET ",\"nodes\":[{\"name\":'x'}]}");
    row_end();
}

static void test_A5_trailing_garbage(void** state) {
    (void)state;
    row_begin("A5");
    json_fails("{" ASSET "} x");
    json_fails("{" ASSET "}{}");
    json_fails("{" ASSET "} 1");
    row_end();
}

static void test_A6_nul_and_invalid_utf8(void** state) {
    (void)state;
    row_begin("A6");
    static const char nul[] = "{" ASSET ",\"nodes\":[{\"name\":\"a\0b\"}]}";
    bytes_expect(nul, sizeof nul - 1, NULL, GA_ERROR_INVALID_JSON, "INVALID_JSON", "");
    static const char nul_key[] = "{" ASSET ",\"no\0des\":[]}";
    bytes_expect(nul_key, sizeof nul_key - 1, NULL, GA_ERROR_INVALID_JSON, "INVALID_JSON", "");
    json_fails("{" ASSET ",\"nodes\":[{\"name\":\"\xff\xfe\"}]}");
    json_fails("{" ASSET ",\"nodes\":[{\"name\":\"\xc0\xaf\"}]}");   /* overlong '/' */
    json_fails("{" ASSET ",\"nodes\":[{\"name\":\"\xed\xa0\x80\"}]}");   /* encoded surrogate */
    row_end();
}

static void test_A7_lone_surrogate(void** state) {
    (void)state;
    row_begin("A7");
    accepts("{" ASSET ",\"nodes\":[{\"name\":\"\\ud800\"}]}");
    accepts("{" ASSET ",\"nodes\":[{\"name\":\"a\\udc00b\\ud800\"}]}");
    accepts("{" ASSET ",\"nodes\":[{\"name\":\"\\ud800\\u0041\"}]}");
    row_end();
}

static void test_A8_root_not_object(void** state) {
    (void)state;
    row_begin("A8");
    fails("[]", "TYPE_MISMATCH", "");
    fails("\"x\"", "TYPE_MISMATCH", "");
    fails("1", "TYPE_MISMATCH", "");
    fails("null", "TYPE_MISMATCH", "");
    row_end();
}

static void test_A9_duplicate_key(void** state) {
    (void)state;
    row_begin("A9");
    static const char json[] = "{" ASSET ",\"nodes\":[{},{}],\"nodes\":[{}]}";
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.diagnostic = ts_collect;
    options.diagnostic_user = &g_d;
    memset(&g_d, 0, sizeof g_d);
    ga_document* doc = NULL;
    ga_result r = ga_load_memory(&options, json, sizeof json - 1, NULL, &doc);
    int last_wins = r == GA_SUCCESS && doc && doc->node_count == 1;
    note(last_wins, json, sizeof json - 1, r, GA_SUCCESS, "(last value wins: 1 node)", NULL);
    ga_document_free(doc);
    accepts("{" ASSET ",\"nodes\":[{\"name\":\"a\",\"name\":\"b\"}]}");
    row_end();
}

/* Nesting `depth` levels of `open`/`close` inside extras. */
static char* deep_extras(size_t depth, const char* open, const char* close) {
    size_t o = strlen(open), c = strlen(close);
    const char* head = "{" ASSET ",\"extras\":";
    size_t h = strlen(head);
    char* json = malloc(h + depth * (o + c) + 3);   /* "1", "}" and the NUL */
    assert_non_null(json);
    char* p = json;
    memcpy(p, head, h);
    p += h;
    for (size_t i = 0; i < depth; i++, p += o) memcpy(p, open, o);
    *p++ = '1';
    for (size_t i = 0; i < depth; i++, p += c) memcpy(p, close, c);
    *p++ = '}';
    *p = 0;
    return json;
}

static void test_A10_deep_nesting(void** state) {
    (void)state;
    row_begin("A10");
    static const size_t depths[] = {1000, 100000, 1000000};
    for (size_t i = 0; i < 3; i++) {
        char* arrays = deep_extras(depths[i], "[", "]");
        expect(arrays, GA_ERROR_LIMIT_EXCEEDED, "LIMIT_JSON_DEPTH", NULL);
        free(arrays);
        char* objects = deep_extras(depths[i], "{\"a\":", "}");
        expect(objects, GA_ERROR_LIMIT_EXCEEDED, "LIMIT_JSON_DEPTH", NULL);
        free(objects);
    }
    /* 100 levels are within the default limit */
    char* ok = deep_extras(100, "[", "]");
    accepts(ok);
    free(ok);
    row_end();
}

static void test_A11_input_size_limit(void** state) {
    (void)state;
    row_begin("A11");
    ga_limits limits;
    memset(&limits, 0, sizeof limits);
    limits.max_json_bytes = 64;
    limits.max_buffer_bytes = 64;
    char* big = ts_format("{" ASSET ",\"extras\":\"%0200d\"}", 0);
    assert_non_null(big);
    bytes_expect(big, strlen(big), &limits, GA_ERROR_LIMIT_EXCEEDED, "LIMIT_JSON_BYTES", "");
    /* the same through a file: refused by its size */
    const char* path = "catalog_a11.gltf";
    FILE* f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(big, 1, strlen(big), f), strlen(big));
    fclose(f);
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.diagnostic = ts_collect;
    options.diagnostic_user = &g_d;
    options.limits = limits;
    memset(&g_d, 0, sizeof g_d);
    ga_document* doc = NULL;
    ga_result r = ga_load_file(&options, path, &doc);
    note(r == GA_ERROR_LIMIT_EXCEEDED && ts_has(&g_d, "LIMIT_INPUT_SIZE") && !doc, path, strlen(path), r,
         GA_ERROR_LIMIT_EXCEEDED, "LIMIT_INPUT_SIZE", NULL);
    ga_document_free(doc);
    remove(path);
    free(big);
    row_end();
}

static void test_A12_integers_as_floats(void** state) {
    (void)state;
    row_begin("A12");
    accepts("{" ASSET ",\"nodes\":[{},{}],\"scenes\":[{\"nodes\":[1e0]}],\"scene\":0.0}");
    accepts("{" ASSET ",\"nodes\":[{},{},{}],\"scenes\":[{\"nodes\":[2.0]}]}");
    accepts("{" ASSET ",\"nodes\":[{}],\"scenes\":[{\"nodes\":[-0]}],\"scene\":-0}");
    accepts("{" ASSET ",\"nodes\":[{\"children\":[1E0]},{}],\"scenes\":[{\"nodes\":[0.0e0]}]}");
    row_end();
}

static void test_A13_infinite_numbers(void** state) {
    (void)state;
    row_begin("A13");
    fails("{" ASSET ",\"nodes\":[{\"translation\":[1e309,0,0]}]}", "VALUE_NOT_IN_RANGE", "/nodes/0/translation/0");
    fails("{" ASSET ",\"nodes\":[{\"translation\":[0,-1e309,0]}]}", "VALUE_NOT_IN_RANGE", "/nodes/0/translation/1");
    char* json = accessor_doc(12, "", "{\"bufferView\":0,\"componentType\":5126,\"count\":1,\"type\":\"VEC3\","
                                      "\"min\":[0,0,0],\"max\":[1e400,0,0]}", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "VALUE_NOT_IN_RANGE", "/accessors/0/max/0");
    row_end();
}

static void test_A14_huge_integers(void** state) {
    (void)state;
    row_begin("A14");
    static const char* const codes[] = {"VALUE_NOT_IN_RANGE", "ACCESSOR_TOO_LONG", "LIMIT_ELEMENTS", NULL};
    static const char* const counts[] = {"18446744073709551616", "18446744073709551617", "9007199254740993",
                                         "4294967297", "1e30"};
    for (size_t i = 0; i < sizeof counts / sizeof counts[0]; i++) {
        char* accessor = ts_format("{\"bufferView\":0,\"componentType\":5126,\"count\":%s,\"type\":\"SCALAR\"}", counts[i]);
        char* json = accessor_doc(16, "", accessor, "");
        fails_any(json, codes, NULL);
        free(json);
        free(accessor);
    }
    /* without a bufferView too: the count must not wrap to a small value */
    fails_any("{" ASSET ",\"accessors\":[{\"componentType\":5126,\"count\":18446744073709551617,\"type\":\"SCALAR\"}]}", codes, NULL);
    fails_any("{" ASSET ",\"accessors\":[{\"componentType\":5126,\"count\":4294967297,\"type\":\"SCALAR\"}]}", codes, NULL);
    row_end();
}

/* ---- B. Schema and type errors ----------------------------------------------------------------- */

/* One node, one animation whose sampler 0 reads accessor 0 (times 0, 1) and accessor 1 (`output`, by
 * default two VEC3), with `samplers` and `channels` as the arrays' insides. */
static char* anim_doc(const char* output, const char* samplers, const char* channels) {
    static const float data[8] = {0.0f, 1.0f, 0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f};
    char* uri = ts_data_uri(data, sizeof data);
    assert_non_null(uri);
    char* json = ts_format(
        "{" ASSET ",\"nodes\":[{}],\"buffers\":[{\"byteLength\":32,\"uri\":\"%s\"}],"
        "\"bufferViews\":[{\"buffer\":0,\"byteLength\":8},{\"buffer\":0,\"byteOffset\":8,\"byteLength\":24}],"
        "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":2,\"type\":\"SCALAR\",\"min\":[0],\"max\":[1]},%s],"
        "\"animations\":[{\"samplers\":[%s],\"channels\":[%s]}]}",
        uri, output ? output : "{\"bufferView\":1,\"componentType\":5126,\"count\":2,\"type\":\"VEC3\"}", samplers, channels);
    free(uri);
    return json;
}

#define SAMPLER "{\"input\":0,\"output\":1}"
#define CHANNEL "{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"translation\"}}"

static void test_B1_missing_asset(void** state) {
    (void)state;
    row_begin("B1");
    fails("{}", "UNDEFINED_PROPERTY", "");
    fails("{\"nodes\":[{}]}", "UNDEFINED_PROPERTY", "");
    fails("{\"asset\":{}}", "UNDEFINED_PROPERTY", "/asset");
    fails("{\"asset\":{\"generator\":\"x\"}}", "UNDEFINED_PROPERTY", "/asset");
    fails("{\"asset\":[]}", "TYPE_MISMATCH", "/asset");
    row_end();
}

static void test_B2_asset_version(void** state) {
    (void)state;
    row_begin("B2");
    fails("{\"asset\":{\"version\":\"1.0\"}}", "UNKNOWN_ASSET_MAJOR_VERSION", "/asset/version");
    fails("{\"asset\":{\"version\":\"3.0\"}}", "UNKNOWN_ASSET_MAJOR_VERSION", "/asset/version");
    warns("{\"asset\":{\"version\":\"2.1\"}}", "UNKNOWN_ASSET_MINOR_VERSION", "/asset/version");
    fails("{\"asset\":{\"version\":\"x\"}}", "PATTERN_MISMATCH", "/asset/version");
    fails("{\"asset\":{\"version\":\"2.0\",\"minVersion\":\"2.1\"}}", "ASSET_MIN_VERSION_GREATER_THAN_VERSION", "/asset/minVersion");
    accepts("{\"asset\":{\"version\":\"2.0\",\"minVersion\":\"2.0\"}}");
    row_end();
}

static void test_B3_collection_types(void** state) {
    (void)state;
    row_begin("B3");
    fails("{" ASSET ",\"nodes\":{}}", "TYPE_MISMATCH", "/nodes");
    fails("{" ASSET ",\"animations\":\"x\"}", "TYPE_MISMATCH", "/animations");
    fails("{" ASSET ",\"nodes\":[1]}", "TYPE_MISMATCH", "/nodes/0");
    fails("{" ASSET ",\"nodes\":[{},[]]}", "TYPE_MISMATCH", "/nodes/1");
    fails("{" ASSET ",\"accessors\":[null]}", "TYPE_MISMATCH", "/accessors/0");
    row_end();
}

static void test_B4_empty_arrays(void** state) {
    (void)state;
    row_begin("B4");
    /* Lenient loading: an empty array is an error for the validator (reported with its severity)
     * but reads unambiguously as "none", so the load succeeds (docs/VALIDATION.md, load policy). */
    warns("{" ASSET ",\"animations\":[]}", "EMPTY_ENTITY", "/animations");
    warns("{" ASSET ",\"nodes\":[]}", "EMPTY_ENTITY", "/nodes");
    warns("{" ASSET ",\"nodes\":[{\"children\":[]}]}", "EMPTY_ENTITY", "/nodes/0/children");
    warns("{" ASSET ",\"nodes\":[{}],\"skins\":[{\"joints\":[]}]}", "EMPTY_ENTITY", "/skins/0/joints");
    warns("{" ASSET ",\"nodes\":[{}],\"animations\":[{\"samplers\":[],\"channels\":[]}]}", "EMPTY_ENTITY", "/animations/0/samplers");
    row_end();
}

static void test_B5_required_property(void** state) {
    (void)state;
    row_begin("B5");
    char* json = anim_doc(NULL, "{\"output\":1}", CHANNEL);
    expect_owned(json, GA_ERROR_INVALID_GLTF, "UNDEFINED_PROPERTY", "/animations/0/samplers/0");
    json = anim_doc(NULL, "{\"input\":0}", CHANNEL);
    expect_owned(json, GA_ERROR_INVALID_GLTF, "UNDEFINED_PROPERTY", "/animations/0/samplers/0");
    json = anim_doc(NULL, SAMPLER, "{\"sampler\":0}");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "UNDEFINED_PROPERTY", "/animations/0/channels/0");
    json = anim_doc(NULL, SAMPLER, "{\"target\":{\"node\":0,\"path\":\"translation\"}}");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "UNDEFINED_PROPERTY", "/animations/0/channels/0");
    json = anim_doc(NULL, SAMPLER, "{\"sampler\":0,\"target\":{\"node\":0}}");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "UNDEFINED_PROPERTY", "/animations/0/channels/0/target");
    json = anim_doc("{\"bufferView\":1,\"componentType\":5126,\"type\":\"VEC3\"}", SAMPLER, CHANNEL);
    expect_owned(json, GA_ERROR_INVALID_GLTF, "UNDEFINED_PROPERTY", "/accessors/1");
    json = anim_doc("{\"bufferView\":1,\"count\":2,\"type\":\"VEC3\"}", SAMPLER, CHANNEL);
    expect_owned(json, GA_ERROR_INVALID_GLTF, "UNDEFINED_PROPERTY", "/accessors/1");
    json = anim_doc("{\"bufferView\":1,\"componentType\":5126,\"count\":2}", SAMPLER, CHANNEL);
    expect_owned(json, GA_ERROR_INVALID_GLTF, "UNDEFINED_PROPERTY", "/accessors/1");
    fails("{" ASSET ",\"nodes\":[{}],\"animations\":[{\"samplers\":[{}],\"channels\":[{}]}]}", "UNDEFINED_PROPERTY",
          "/animations/0/channels/0");
    row_end();
}

static void test_B6_unknown_enums(void** state) {
    (void)state;
    row_begin("B6");
    /* an unknown accessor type / componentType: an error for its user (the sampler output) */
    char* json = anim_doc("{\"bufferView\":1,\"componentType\":5126,\"count\":2,\"type\":\"VEC5\"}", SAMPLER, CHANNEL);
    expect_owned(json, GA_ERROR_INVALID_GLTF, "VALUE_NOT_IN_LIST", "/accessors/1/type");
    json = anim_doc("{\"bufferView\":1,\"componentType\":5127,\"count\":2,\"type\":\"VEC3\"}", SAMPLER, CHANNEL);
    expect_owned(json, GA_ERROR_INVALID_GLTF, "VALUE_NOT_IN_LIST", "/accessors/1/componentType");
    /* An unknown interpolation is an error for that sampler (sampler scope): the asset loads with the
     * validator's VALUE_NOT_IN_LIST warning and the runtime refuses the sampler (its channel is skipped). */
    json = anim_doc(NULL, "{\"input\":0,\"output\":1,\"interpolation\":\"QUADRATIC\"}", CHANNEL);
    {
        ga_document* doc = NULL;
        ts_diags d;
        ga_result r = ts_load_json(json, &d, &doc);
        int sampler_refused = 0;
        if (r == GA_SUCCESS && ts_has_at(&d, "VALUE_NOT_IN_LIST", "/animations/0/samplers/0/interpolation")) {
            ga_rig* rig = NULL;
            ga_clip* clip = NULL;
            if (ga_rig_create(doc, NULL, &rig) == GA_SUCCESS && ga_clip_create(doc, rig, 0, NULL, &clip) == GA_SUCCESS)
                sampler_refused = ga_clip_track_count(clip) == 0;
            ga_clip_free(clip);
            ga_rig_free(rig);
        }
        note(sampler_refused, json, strlen(json), r, GA_SUCCESS, "VALUE_NOT_IN_LIST", "/animations/0/samplers/0/interpolation");
        ga_document_free(doc);
        free(json);
    }
    /* an unknown path: a warning, the channel is skipped */
    json = anim_doc(NULL, SAMPLER, "{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"color\"}}");
    expect_owned(json, GA_SUCCESS, "VALUE_NOT_IN_LIST", "/animations/0/channels/0/target/path");
    row_end();
}

static void test_B7_bad_indices(void** state) {
    (void)state;
    row_begin("B7");
    fails("{" ASSET ",\"nodes\":[{}],\"scenes\":[{\"nodes\":[1.5]}]}", "INVALID_INDEX", "/scenes/0/nodes/0");
    fails("{" ASSET ",\"nodes\":[{}],\"scenes\":[{\"nodes\":[-1]}]}", "INVALID_INDEX", "/scenes/0/nodes/0");
    fails("{" ASSET ",\"nodes\":[{}],\"scenes\":[{\"nodes\":[4294967296]}]}", "UNRESOLVED_REFERENCE", "/scenes/0/nodes/0");
    fails("{" ASSET ",\"nodes\":[{}],\"scene\":1.5,\"scenes\":[{}]}", "INVALID_INDEX", "/scene");
    fails("{" ASSET ",\"nodes\":[{\"children\":[-1]},{}]}", "INVALID_INDEX", "/nodes/0/children/0");
    fails("{" ASSET ",\"nodes\":[{\"mesh\":\"0\"}]}", "TYPE_MISMATCH", "/nodes/0/mesh");
    row_end();
}

static void test_B8_array_lengths(void** state) {
    (void)state;
    row_begin("B8");
    fails("{" ASSET ",\"nodes\":[{\"matrix\":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,0]}]}", "ARRAY_LENGTH_NOT_IN_LIST", "/nodes/0/matrix");
    fails("{" ASSET ",\"nodes\":[{\"matrix\":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1,0]}]}", "ARRAY_LENGTH_NOT_IN_LIST", "/nodes/0/matrix");
    fails("{" ASSET ",\"nodes\":[{\"translation\":[1,2]}]}", "ARRAY_LENGTH_NOT_IN_LIST", "/nodes/0/translation");
    fails("{" ASSET ",\"nodes\":[{\"rotation\":[0,0,0,1,0]}]}", "ARRAY_LENGTH_NOT_IN_LIST", "/nodes/0/rotation");
    fails("{" ASSET ",\"nodes\":[{\"scale\":[]}]}", "ARRAY_LENGTH_NOT_IN_LIST", "/nodes/0/scale");
    row_end();
}

static void test_B9_matrix_and_trs(void** state) {
    (void)state;
    row_begin("B9");
    fails("{" ASSET ",\"nodes\":[{\"matrix\":[2,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1],\"translation\":[1,0,0]}]}", "NODE_MATRIX_TRS", "/nodes/0/matrix");
    fails("{" ASSET ",\"nodes\":[{\"matrix\":[2,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1],\"rotation\":[0,0,0,1]}]}", "NODE_MATRIX_TRS", "/nodes/0/matrix");
    fails("{" ASSET ",\"nodes\":[{\"scale\":[2,2,2],\"matrix\":[2,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1]}]}", "NODE_MATRIX_TRS", "/nodes/0/matrix");
    row_end();
}

static void test_B10_matrix_not_trs(void** state) {
    (void)state;
    row_begin("B10");
    static const char* const matrices[] = {
        "[1,0,0,0,1,1,0,0,0,0,1,0,0,0,0,1]",   /* shear */
        "[0,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1]",   /* zero scale */
        "[0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0]",   /* all zero */
        "[1,0,0,1,0,1,0,0,0,0,1,0,0,0,0,1]",   /* projective row */
    };
    for (size_t i = 0; i < sizeof matrices / sizeof matrices[0]; i++) {
        char* json = ts_format("{" ASSET ",\"nodes\":[{\"matrix\":%s}]}", matrices[i]);
        expect_owned(json, GA_ERROR_INVALID_GLTF, "NODE_MATRIX_NON_TRS", "/nodes/0/matrix");
        /* the runtime must not divide by zero decomposing it */
        json = ts_format("{" ASSET ",\"nodes\":[{\"matrix\":%s}]}", matrices[i]);
        assert_non_null(json);
        ga_load_options options;
        memset(&options, 0, sizeof options);
        options.skip_validation = 1;
        ga_document* doc = NULL;
        ga_result r = ga_load_memory(&options, json, strlen(json), NULL, &doc);
        int finite = r == GA_SUCCESS;
        if (doc) {
            ga_rig* rig = NULL;
            if (ga_rig_create(doc, NULL, &rig) == GA_SUCCESS) {
                float world[16];
                size_t bytes = ga_pose_bytes(rig);
                void* memory = malloc(bytes);
                ga_pose pose;
                if (memory && ga_pose_init(rig, memory, bytes, &pose) == GA_SUCCESS) {
                    ga_pose_reset(rig, &pose);
                    ga_pose_world(rig, &pose, world);
                    for (int k = 0; k < 16; k++) finite &= world[k] == world[k] && world[k] - world[k] == 0.0f;
                    for (int k = 0; k < 4; k++) finite &= pose.rotations[k] == pose.rotations[k];
                } else {
                    finite = 0;
                }
                free(memory);
                ga_rig_free(rig);
            } else {
                finite = 0;
            }
        }
        g_d.count = 0;
        g_d.errors = 0;
        note(finite, json, strlen(json), r, GA_SUCCESS, "(finite rest pose with skip_validation)", NULL);
        ga_document_free(doc);
        free(json);
    }
    row_end();
}

/* Rest-pose rotation of node 0 after ga_pose_reset, loaded with skip_validation; 0 on failure. */
static int rest_rotation(const char* json, float out[4]) {
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.skip_validation = 1;
    ga_document* doc = NULL;
    int ok = 0;
    if (ga_load_memory(&options, json, strlen(json), NULL, &doc) != GA_SUCCESS) return 0;
    ga_rig* rig = NULL;
    if (ga_rig_create(doc, NULL, &rig) == GA_SUCCESS) {
        size_t bytes = ga_pose_bytes(rig);
        void* memory = malloc(bytes);
        ga_pose pose;
        if (memory && ga_pose_init(rig, memory, bytes, &pose) == GA_SUCCESS) {
            ga_pose_reset(rig, &pose);
            memcpy(out, pose.rotations + 4 * ga_rig_node_slot(rig, 0), 4 * sizeof(float));
            ok = 1;
        }
        free(memory);
        ga_rig_free(rig);
    }
    ga_document_free(doc);
    return ok;
}

static int near(float a, float b) { return a - b < 1e-5f && b - a < 1e-5f; }

static void test_B11_rotation_not_unit(void** state) {
    (void)state;
    row_begin("B11");
    warns("{" ASSET ",\"nodes\":[{\"rotation\":[0,0,0,2]}]}", "ROTATION_NON_UNIT", "/nodes/0/rotation");
    warns("{" ASSET ",\"nodes\":[{\"rotation\":[0,0,0,0]}]}", "ROTATION_NON_UNIT", "/nodes/0/rotation");
    /* the runtime normalises; a zero quaternion becomes the identity */
    float q[4];
    const char* scaled = "{" ASSET ",\"nodes\":[{\"rotation\":[0,0,3,4]}]}";
    int ok = rest_rotation(scaled, q) && near(q[0], 0.0f) && near(q[1], 0.0f) && near(q[2], 0.6f) && near(q[3], 0.8f);
    memset(&g_d, 0, sizeof g_d);
    note(ok, scaled, strlen(scaled), GA_SUCCESS, GA_SUCCESS, "(rest rotation normalised to 0,0,0.6,0.8)", NULL);
    const char* zero = "{" ASSET ",\"nodes\":[{\"rotation\":[0,0,0,0]}]}";
    ok = rest_rotation(zero, q) && near(q[0], 0.0f) && near(q[1], 0.0f) && near(q[2], 0.0f) && near(q[3], 1.0f);
    note(ok, zero, strlen(zero), GA_SUCCESS, GA_SUCCESS, "(zero rest rotation becomes identity)", NULL);
    row_end();
}

static void test_B12_unsupported_required_extension(void** state) {
    (void)state;
    row_begin("B12");
    expect("{" ASSET ",\"extensionsUsed\":[\"EXT_unknown\"],\"extensionsRequired\":[\"EXT_unknown\"]}", GA_ERROR_UNSUPPORTED,
           "UNSUPPORTED_EXTENSION_REQUIRED", "/extensionsRequired/0");
    expect("{" ASSET ",\"extensionsUsed\":[\"KHR_texture_transform\",\"EXT_x\"],\"extensionsRequired\":[\"EXT_x\"]}",
           GA_ERROR_UNSUPPORTED, "UNSUPPORTED_EXTENSION_REQUIRED", "/extensionsRequired/0");
    row_end();
}

static void test_B13_skin_weights_without_mesh(void** state) {
    (void)state;
    row_begin("B13");
    fails("{" ASSET ",\"nodes\":[{\"skin\":0},{}],\"skins\":[{\"joints\":[1]}]}", "UNSATISFIED_DEPENDENCY", "/nodes/0/skin");
    fails("{" ASSET ",\"nodes\":[{\"weights\":[1]}]}", "UNSATISFIED_DEPENDENCY", "/nodes/0/weights");
    row_end();
}

/* ---- C. Index out of range --------------------------------------------------------------------- */

static void test_C1_scene_index(void** state) {
    (void)state;
    row_begin("C1");
    fails("{" ASSET ",\"scene\":5,\"scenes\":[{}]}", "UNRESOLVED_REFERENCE", "/scene");
    fails("{" ASSET ",\"scene\":1,\"scenes\":[{}]}", "UNRESOLVED_REFERENCE", "/scene");
    fails("{" ASSET ",\"scene\":0}", "UNRESOLVED_REFERENCE", "/scene");
    row_end();
}

static void test_C2_node_index(void** state) {
    (void)state;
    row_begin("C2");
    fails("{" ASSET ",\"nodes\":[{\"children\":[7]},{},{}]}", "UNRESOLVED_REFERENCE", "/nodes/0/children/0");
    fails("{" ASSET ",\"nodes\":[{},{},{\"children\":[0,3]}]}", "UNRESOLVED_REFERENCE", "/nodes/2/children/1");
    fails("{" ASSET ",\"nodes\":[{},{},{}],\"scenes\":[{\"nodes\":[9]}]}", "UNRESOLVED_REFERENCE", "/scenes/0/nodes/0");
    row_end();
}

static void test_C3_buffer_indices(void** state) {
    (void)state;
    row_begin("C3");
    char* json = accessor_doc(16, "", "{\"bufferView\":5,\"componentType\":5126,\"count\":1,\"type\":\"SCALAR\"}", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "UNRESOLVED_REFERENCE", "/accessors/0/bufferView");
    fails("{" ASSET ",\"buffers\":[{\"byteLength\":4,\"uri\":\"data:application/octet-stream;base64,AAAAAA==\"}],"
          "\"bufferViews\":[{\"buffer\":3,\"byteLength\":4}]}", "UNRESOLVED_REFERENCE", "/bufferViews/0/buffer");
    json = accessor_doc(16, "", "{\"bufferView\":0,\"componentType\":5126,\"count\":2,\"type\":\"SCALAR\",\"sparse\":{\"count\":1,"
                                "\"indices\":{\"bufferView\":9,\"componentType\":5121},\"values\":{\"bufferView\":0}}}", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "UNRESOLVED_REFERENCE", "/accessors/0/sparse/indices/bufferView");
    json = accessor_doc(16, "", "{\"bufferView\":0,\"componentType\":5126,\"count\":2,\"type\":\"SCALAR\",\"sparse\":{\"count\":1,"
                                "\"indices\":{\"bufferView\":0,\"componentType\":5121},\"values\":{\"bufferView\":9}}}", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "UNRESOLVED_REFERENCE", "/accessors/0/sparse/values/bufferView");
    row_end();
}

static void test_C4_animation_indices(void** state) {
    (void)state;
    row_begin("C4");
    char* json = anim_doc(NULL, SAMPLER, "{\"sampler\":3,\"target\":{\"node\":0,\"path\":\"translation\"}}");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "UNRESOLVED_REFERENCE", "/animations/0/channels/0/sampler");
    json = anim_doc(NULL, "{\"input\":9,\"output\":1}", CHANNEL);
    expect_owned(json, GA_ERROR_INVALID_GLTF, "UNRESOLVED_REFERENCE", "/animations/0/samplers/0/input");
    json = anim_doc(NULL, "{\"input\":0,\"output\":9}", CHANNEL);
    expect_owned(json, GA_ERROR_INVALID_GLTF, "UNRESOLVED_REFERENCE", "/animations/0/samplers/0/output");
    json = anim_doc(NULL, SAMPLER, "{\"sampler\":0,\"target\":{\"node\":4,\"path\":\"translation\"}}");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "UNRESOLVED_REFERENCE", "/animations/0/channels/0/target/node");
    row_end();
}

static void test_C5_skin_indices(void** state) {
    (void)state;
    row_begin("C5");
    fails("{" ASSET ",\"nodes\":[{}],\"skins\":[{\"joints\":[5]}]}", "UNRESOLVED_REFERENCE", "/skins/0/joints/0");
    fails("{" ASSET ",\"nodes\":[{}],\"skins\":[{\"joints\":[0],\"skeleton\":5}]}", "UNRESOLVED_REFERENCE", "/skins/0/skeleton");
    fails("{" ASSET ",\"nodes\":[{}],\"skins\":[{\"joints\":[0],\"inverseBindMatrices\":5}]}", "UNRESOLVED_REFERENCE",
          "/skins/0/inverseBindMatrices");
    row_end();
}

static void test_C6_index_truncation(void** state) {
    (void)state;
    row_begin("C6");
    fails("{" ASSET ",\"nodes\":[{},{}],\"scenes\":[{\"nodes\":[4294967297]}]}", "UNRESOLVED_REFERENCE", "/scenes/0/nodes/0");
    fails("{" ASSET ",\"nodes\":[{\"children\":[4294967297]},{}]}", "UNRESOLVED_REFERENCE", "/nodes/0/children/0");
    fails("{" ASSET ",\"scene\":4294967296,\"scenes\":[{}]}", "UNRESOLVED_REFERENCE", "/scene");
    fails("{" ASSET ",\"nodes\":[{},{}],\"skins\":[{\"joints\":[4294967297]}]}", "UNRESOLVED_REFERENCE", "/skins/0/joints/0");
    fails("{" ASSET ",\"nodes\":[{},{}],\"scenes\":[{\"nodes\":[18446744073709551617]}]}", "UNRESOLVED_REFERENCE", "/scenes/0/nodes/0");
    char* json = accessor_doc(16, "", "{\"bufferView\":4294967296,\"componentType\":5126,\"count\":1,\"type\":\"SCALAR\"}", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "UNRESOLVED_REFERENCE", "/accessors/0/bufferView");
    json = anim_doc(NULL, SAMPLER, "{\"sampler\":4294967296,\"target\":{\"node\":4294967296,\"path\":\"translation\"}}");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "UNRESOLVED_REFERENCE", "/animations/0/channels/0/target/node");
    row_end();
}

/* ---- D. Accessor and buffer bounds, integer overflow ------------------------------------------- */

/* An allocator that tracks the peak of live bytes. */
static size_t g_live, g_peak;

static void* peak_alloc(void* user, size_t size) {
    (void)user;
    if (size > SIZE_MAX - 16) return NULL;
    unsigned char* p = malloc(size + 16);
    if (!p) return NULL;
    memcpy(p, &size, sizeof size);
    g_live += size;
    if (g_live > g_peak) g_peak = g_live;
    return p + 16;
}

static void peak_free(void* user, void* ptr) {
    (void)user;
    if (!ptr) return;
    unsigned char* p = (unsigned char*)ptr - 16;
    size_t size;
    memcpy(&size, p, sizeof size);
    g_live -= size;
    free(p);
}

/* Loads with the peak-tracking allocator; returns the result and keeps *out (may be NULL). */
static ga_result load_peak(const char* json, ga_document** out) {
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.allocator.alloc = peak_alloc;
    options.allocator.free = peak_free;
    options.diagnostic = ts_collect;
    options.diagnostic_user = &g_d;
    memset(&g_d, 0, sizeof g_d);
    g_live = g_peak = 0;
    ga_document* doc = NULL;
    ga_result r = ga_load_memory(&options, json, strlen(json), NULL, &doc);
    if (out) *out = doc;
    else ga_document_free(doc);
    return r;
}

#define FLOATS(n) "{\"bufferView\":0,\"componentType\":5126,\"count\":" #n ",\"type\":\"SCALAR\"}"

static void test_D1_accessor_too_long(void** state) {
    (void)state;
    row_begin("D1");
    char* json = accessor_doc(16, "", FLOATS(5), "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "ACCESSOR_TOO_LONG", "/accessors/0");
    json = accessor_doc(24, ",\"byteStride\":16", "{\"bufferView\":0,\"componentType\":5126,\"count\":2,\"type\":\"VEC3\"}", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "ACCESSOR_TOO_LONG", "/accessors/0");
    json = accessor_doc(16, "", "{\"bufferView\":0,\"byteOffset\":4,\"componentType\":5126,\"count\":4,\"type\":\"SCALAR\"}", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "ACCESSOR_TOO_LONG", "/accessors/0");
    /* exactly fitting: fine */
    json = accessor_doc(28, ",\"byteStride\":16", "{\"bufferView\":0,\"componentType\":5126,\"count\":2,\"type\":\"VEC3\"}", "");
    expect_owned(json, GA_SUCCESS, NULL, NULL);
    row_end();
}

static void test_D2_accessor_offset_past_view(void** state) {
    (void)state;
    row_begin("D2");
    char* json = accessor_doc(16, "", "{\"bufferView\":0,\"byteOffset\":20,\"componentType\":5126,\"count\":1,\"type\":\"SCALAR\"}", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "ACCESSOR_TOO_LONG", "/accessors/0/byteOffset");
    json = accessor_doc(16, "", "{\"bufferView\":0,\"byteOffset\":17,\"componentType\":5121,\"count\":1,\"type\":\"SCALAR\"}", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "ACCESSOR_TOO_LONG", "/accessors/0/byteOffset");
    row_end();
}

static void test_D3_view_past_buffer(void** state) {
    (void)state;
    row_begin("D3");
    /* reported at the member that makes it too long, as the validator does */
    char* json = views_doc(16, NULL, "{\"buffer\":0,\"byteOffset\":8,\"byteLength\":16}", FLOATS(1), "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "BUFFER_VIEW_TOO_LONG", "/bufferViews/0/byteLength");
    json = views_doc(16, NULL, "{\"buffer\":0,\"byteLength\":17}", FLOATS(1), "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "BUFFER_VIEW_TOO_LONG", "/bufferViews/0/byteLength");
    json = views_doc(16, NULL, "{\"buffer\":0,\"byteOffset\":18446744073709551612,\"byteLength\":8}", FLOATS(1), "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "BUFFER_VIEW_TOO_LONG", "/bufferViews/0/byteOffset");
    row_end();
}

/* A GLB of `json` (padded with spaces) and a BIN chunk of `bin_size` bytes (pattern 0,1,2,...); malloc'ed. */
static unsigned char* make_glb(const char* json, size_t bin_size, size_t* out_size) {
    size_t json_size = strlen(json), json_padded = (json_size + 3) & ~(size_t)3, bin_padded = (bin_size + 3) & ~(size_t)3;
    size_t total = 12 + 8 + json_padded + (bin_size ? 8 + bin_padded : 0);
    unsigned char* glb = calloc(1, total);
    assert_non_null(glb);
    uint32_t words[5] = {0x46546C67u, 2u, (uint32_t)total, (uint32_t)json_padded, 0x4E4F534Au};
    memcpy(glb, words, sizeof words);   /* little-endian hosts only, as the GLB layout */
    memcpy(glb + 20, json, json_size);
    memset(glb + 20 + json_size, ' ', json_padded - json_size);
    if (bin_size) {
        uint32_t bin_header[2] = {(uint32_t)bin_padded, 0x004E4942u};
        memcpy(glb + 20 + json_padded, bin_header, sizeof bin_header);
        for (size_t i = 0; i < bin_size; i++) glb[28 + json_padded + i] = (unsigned char)i;
    }
    *out_size = total;
    return glb;
}

static void test_D4_buffer_shorter_than_declared(void** state) {
    (void)state;
    row_begin("D4");
    /* a data: URI of 16 bytes declared as 32, read through a 32-byte view */
    unsigned char bytes[16] = {0};
    char* uri = ts_data_uri(bytes, sizeof bytes);
    char* json = ts_format("{" ASSET ",\"buffers\":[{\"byteLength\":32,\"uri\":\"%s\"}],"
                           "\"bufferViews\":[{\"buffer\":0,\"byteLength\":32}],\"accessors\":[" FLOATS(8) "]}", uri);
    static const char* const codes[] = {"BUFFER_BYTE_LENGTH_MISMATCH", NULL};
    assert_non_null(json);
    fails_any(json, codes, "/buffers/0");
    free(json);
    free(uri);
    /* a BIN chunk of 16 bytes declared as 32 */
    const char* glb_json = "{" ASSET ",\"buffers\":[{\"byteLength\":32}],\"bufferViews\":[{\"buffer\":0,\"byteLength\":32}],"
                           "\"accessors\":[" FLOATS(8) "]}";
    size_t glb_size = 0;
    unsigned char* glb = make_glb(glb_json, 16, &glb_size);
    ga_result r = load_with(glb, glb_size, NULL);
    note(r != GA_SUCCESS && ts_has(&g_d, "BUFFER_BYTE_LENGTH_MISMATCH"), glb_json, strlen(glb_json), r,
         GA_ERROR_INVALID_GLTF, "BUFFER_BYTE_LENGTH_MISMATCH", NULL);
    free(glb);
    row_end();
}

static void test_D5_count_zero(void** state) {
    (void)state;
    row_begin("D5");
    char* json = accessor_doc(16, "", FLOATS(0), "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "VALUE_NOT_IN_RANGE", "/accessors/0/count");
    fails("{" ASSET ",\"accessors\":[{\"componentType\":5126,\"count\":0,\"type\":\"MAT4\"}]}", "VALUE_NOT_IN_RANGE", "/accessors/0/count");
    row_end();
}

static void test_D6_count_overflow(void** state) {
    (void)state;
    row_begin("D6");
    static const char* const codes[] = {"ACCESSOR_TOO_LONG", NULL};
    char* json = accessor_doc(16, ",\"byteStride\":4", FLOATS(4611686018427387904), "");
    fails_any(json, codes, NULL);
    free(json);
    json = accessor_doc(16, "", "{\"bufferView\":0,\"componentType\":5126,\"count\":4611686018427387904,\"type\":\"MAT4\"}", "");
    fails_any(json, codes, NULL);
    free(json);
    /* count * 64 wraps to 0 modulo 2^64 for count = 2^58 */
    json = accessor_doc(16, "", "{\"bufferView\":0,\"componentType\":5126,\"count\":288230376151711744,\"type\":\"MAT4\"}", "");
    fails_any(json, codes, NULL);
    free(json);
    row_end();
}

static void test_D7_offset_overflow(void** state) {
    (void)state;
    row_begin("D7");
    char* json = accessor_doc(16, "", "{\"bufferView\":0,\"byteOffset\":18446744073709551608,\"componentType\":5126,\"count\":1,\"type\":\"SCALAR\"}", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "ACCESSOR_TOO_LONG", "/accessors/0/byteOffset");
    json = accessor_doc(16, "", "{\"bufferView\":0,\"byteOffset\":18446744073709551612,\"componentType\":5126,\"count\":2,\"type\":\"SCALAR\"}", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "ACCESSOR_TOO_LONG", "/accessors/0/byteOffset");
    row_end();
}

static void test_D8_huge_count_small_view(void** state) {
    (void)state;
    row_begin("D8");
    char* json = accessor_doc(16, "", FLOATS(1000000000), "");
    assert_non_null(json);
    ga_result r = load_peak(json, NULL);
    int ok = r == GA_ERROR_INVALID_GLTF && ts_has_at(&g_d, "ACCESSOR_TOO_LONG", "/accessors/0") && g_peak < 1024 * 1024;
    if (!ok) printf("D8: peak heap %zu bytes\n", g_peak);
    note(ok, json, strlen(json), r, GA_ERROR_INVALID_GLTF, "ACCESSOR_TOO_LONG (peak heap < 1 MiB)", "/accessors/0");
    free(json);
    row_end();
}

static void test_D9_huge_zero_accessor(void** state) {
    (void)state;
    row_begin("D9");
    const char* json = "{" ASSET ",\"accessors\":[{\"componentType\":5126,\"count\":1000000000,\"type\":\"MAT4\"}]}";
    ga_document* doc = NULL;
    ga_result r = load_peak(json, &doc);
    int ok = r == GA_SUCCESS && g_d.errors == 0 && g_peak < 1024 * 1024;
    if (ok) {
        float m[16];
        memset(m, 0xff, sizeof m);
        ok = ga_accessor_read_float(doc, 0, 999999999u, m, 16) == GA_SUCCESS;
        for (int k = 0; k < 16; k++) ok &= m[k] == 0.0f;
        /* eager expansion must be refused by a limit, not attempted */
        size_t needed = 0;
        ga_result u = ga_accessor_unpack_floats(doc, 0, NULL, &needed);
        ok &= u != GA_SUCCESS || needed == (size_t)16000000000ull;
        float small[16];
        size_t capacity = 16;
        u = ga_accessor_unpack_floats(doc, 0, small, &capacity);
        ok &= u != GA_SUCCESS;
    }
    if (!ok) printf("D9: peak heap %zu bytes\n", g_peak);
    note(ok, json, strlen(json), r, GA_SUCCESS, "(valid, lazily zero, peak heap < 1 MiB)", NULL);
    ga_document_free(doc);
    row_end();
}

static void test_D10_offset_without_view(void** state) {
    (void)state;
    row_begin("D10");
    fails("{" ASSET ",\"accessors\":[{\"byteOffset\":4,\"componentType\":5126,\"count\":1,\"type\":\"SCALAR\"}]}",
          "UNSATISFIED_DEPENDENCY", "/accessors/0/byteOffset");
    fails("{" ASSET ",\"accessors\":[{\"byteOffset\":0,\"componentType\":5126,\"count\":1,\"type\":\"SCALAR\"}]}",
          "UNSATISFIED_DEPENDENCY", "/accessors/0/byteOffset");
    row_end();
}

static void test_D11_normalized_invalid(void** state) {
    (void)state;
    row_begin("D11");
    char* json = accessor_doc(16, "", "{\"bufferView\":0,\"componentType\":5126,\"normalized\":true,\"count\":1,\"type\":\"SCALAR\"}", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "ACCESSOR_NORMALIZED_INVALID", "/accessors/0/normalized");
    json = accessor_doc(16, "", "{\"bufferView\":0,\"componentType\":5125,\"normalized\":true,\"count\":1,\"type\":\"SCALAR\"}", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "ACCESSOR_NORMALIZED_INVALID", "/accessors/0/normalized");
    json = accessor_doc(16, "", "{\"bufferView\":0,\"componentType\":5121,\"normalized\":true,\"count\":4,\"type\":\"SCALAR\"}", "");
    expect_owned(json, GA_SUCCESS, NULL, NULL);
    row_end();
}

/* Sparse accessor 0 (SCALAR float, `count` elements, base view 0 = bytes 0..15) with `sparse_count`
 * entries whose indices (u32 `indices`, view 1 = bytes 16..31) and values (view 2 = bytes 32..47)
 * carry `indices_extra` / `sparse_extra` members; `views_extra` is appended to views 1 and 2. */
static char* sparse_doc(const uint32_t indices[4], unsigned count, unsigned sparse_count, unsigned index_type,
                        const char* index_view_extra, const char* views_tail) {
    unsigned char data[48];
    float base[4] = {1.0f, 2.0f, 3.0f, 4.0f}, values[4] = {10.0f, 20.0f, 30.0f, 40.0f};
    memcpy(data, base, sizeof base);
    memcpy(data + 16, indices, 4 * sizeof(uint32_t));
    memcpy(data + 32, values, sizeof values);
    char* views = ts_format("{\"buffer\":0,\"byteLength\":16},{\"buffer\":0,\"byteOffset\":16,\"byteLength\":16%s},"
                            "{\"buffer\":0,\"byteOffset\":32,\"byteLength\":16}%s", index_view_extra, views_tail);
    char* accessor = ts_format("{\"bufferView\":0,\"componentType\":5126,\"count\":%u,\"type\":\"SCALAR\",\"sparse\":{\"count\":%u,"
                               "\"indices\":{\"bufferView\":1,\"componentType\":%u},\"values\":{\"bufferView\":2}}}",
                               count, sparse_count, index_type);
    assert_non_null(views);
    assert_non_null(accessor);
    char* json = views_doc(sizeof data, data, views, accessor, "");
    free(views);
    free(accessor);
    return json;
}

static void test_D12_sparse_count(void** state) {
    (void)state;
    row_begin("D12");
    static const uint32_t indices[4] = {0, 1, 2, 3};
    char* json = sparse_doc(indices, 2, 3, 5125, "", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "ACCESSOR_SPARSE_COUNT_OUT_OF_RANGE", "/accessors/0/sparse/count");
    json = sparse_doc(indices, 4, 0, 5125, "", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "VALUE_NOT_IN_RANGE", "/accessors/0/sparse/count");
    row_end();
}

/* Unpacks accessor 0 of `json` (loaded without validation) into a buffer with canaries after it;
 * 1 when nothing past the reported size was written. */
static int unpack_in_bounds(const char* json) {
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.skip_validation = 1;
    ga_document* doc = NULL;
    if (ga_load_memory(&options, json, strlen(json), NULL, &doc) != GA_SUCCESS) return 1;   /* refused: fine */
    size_t needed = 0;
    int ok = 1;
    if (ga_accessor_unpack_floats(doc, 0, NULL, &needed) == GA_SUCCESS && needed < 1024) {
        float out[1024 + 16];
        for (size_t k = 0; k < sizeof out / sizeof out[0]; k++) out[k] = -12345.0f;
        size_t capacity = needed;
        (void)ga_accessor_unpack_floats(doc, 0, out, &capacity);
        for (size_t k = needed; k < needed + 16; k++) ok &= out[k] == -12345.0f;
    }
    ga_document_free(doc);
    return ok;
}

static void test_D13_sparse_index_oob(void** state) {
    (void)state;
    row_begin("D13");
    static const uint32_t big[4] = {0, 0xFFFFFFFFu, 0, 0};
    static const uint32_t edge[4] = {0, 4, 0, 0};
    char* json = sparse_doc(big, 4, 2, 5125, "", "");
    assert_non_null(json);
    bytes_expect(json, strlen(json), NULL, GA_ERROR_INVALID_DATA, "ACCESSOR_SPARSE_INDEX_OOB", "/accessors/0/sparse");
    note(unpack_in_bounds(json), json, strlen(json), GA_SUCCESS, GA_SUCCESS, "(unpack with skip_validation writes in bounds)", NULL);
    free(json);
    json = sparse_doc(edge, 4, 2, 5125, "", "");
    assert_non_null(json);
    bytes_expect(json, strlen(json), NULL, GA_ERROR_INVALID_DATA, "ACCESSOR_SPARSE_INDEX_OOB", "/accessors/0/sparse");
    note(unpack_in_bounds(json), json, strlen(json), GA_SUCCESS, GA_SUCCESS, "(unpack with skip_validation writes in bounds)", NULL);
    free(json);
    row_end();
}

static void test_D14_sparse_non_increasing(void** state) {
    (void)state;
    row_begin("D14");
    static const uint32_t duplicate[4] = {1, 1, 0, 0};
    static const uint32_t decreasing[4] = {2, 1, 0, 0};
    char* json = sparse_doc(duplicate, 4, 2, 5125, "", "");
    expect_owned(json, GA_ERROR_INVALID_DATA, "ACCESSOR_SPARSE_INDICES_NON_INCREASING", "/accessors/0/sparse");
    json = sparse_doc(decreasing, 4, 2, 5125, "", "");
    expect_owned(json, GA_ERROR_INVALID_DATA, "ACCESSOR_SPARSE_INDICES_NON_INCREASING", "/accessors/0/sparse");
    row_end();
}

static void test_D15_sparse_regions(void** state) {
    (void)state;
    row_begin("D15");
    static const uint32_t indices[4] = {0, 1, 2, 3};
    static const char* const too_long[] = {"ACCESSOR_TOO_LONG", NULL};
    /* 8 u32 indices need 32 bytes in a 16-byte view; 8 values likewise */
    char* json = sparse_doc(indices, 16, 8, 5125, "", "");
    fails_any(json, too_long, "/accessors/0/sparse/indices");
    fails_any(json, too_long, "/accessors/0/sparse/values");
    free(json);
    /* values view of 16 bytes, sparse count 4 u8 indices: indices fit, values fit; 5 do not */
    json = sparse_doc(indices, 8, 5, 5121, "", "");
    fails_any(json, too_long, "/accessors/0/sparse/values");
    free(json);
    json = sparse_doc(indices, 4, 2, 5126, "", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "VALUE_NOT_IN_LIST", "/accessors/0/sparse/indices/componentType");
    /* values are tightly packed even when the base view has a stride */
    unsigned char data[48];
    float base[4] = {1.0f, 0.0f, 2.0f, 0.0f}, values[2] = {10.0f, 20.0f};
    uint32_t idx[2] = {0, 1};
    memset(data, 0, sizeof data);
    memcpy(data, base, sizeof base);
    memcpy(data + 16, idx, sizeof idx);
    memcpy(data + 32, values, sizeof values);
    json = views_doc(48, data, "{\"buffer\":0,\"byteLength\":16,\"byteStride\":8},{\"buffer\":0,\"byteOffset\":16,\"byteLength\":8},"
                               "{\"buffer\":0,\"byteOffset\":32,\"byteLength\":8}",
                     "{\"bufferView\":0,\"componentType\":5126,\"count\":2,\"type\":\"SCALAR\",\"sparse\":{\"count\":2,"
                     "\"indices\":{\"bufferView\":1,\"componentType\":5125},\"values\":{\"bufferView\":2}}}", "");
    assert_non_null(json);
    ga_document* doc = NULL;
    memset(&g_d, 0, sizeof g_d);
    ga_result r = ts_load_json(json, &g_d, &doc);
    float v0 = 0.0f, v1 = 0.0f;
    int ok = r == GA_SUCCESS && ga_accessor_read_float(doc, 0, 0, &v0, 1) == GA_SUCCESS &&
             ga_accessor_read_float(doc, 0, 1, &v1, 1) == GA_SUCCESS && v0 == 10.0f && v1 == 20.0f;
    note(ok, json, strlen(json), r, GA_SUCCESS, "(sparse values 10, 20 read tightly packed)", NULL);
    ga_document_free(doc);
    free(json);
    row_end();
}

static void test_D16_sparse_view_stride(void** state) {
    (void)state;
    row_begin("D16");
    static const uint32_t indices[4] = {0, 1, 2, 3};
    char* json = sparse_doc(indices, 4, 2, 5125, ",\"byteStride\":4", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "BUFFER_VIEW_INVALID_BYTE_STRIDE", "/accessors/0/sparse/indices/bufferView");
    /* a strided values view */
    unsigned char data[48] = {0};
    json = views_doc(48, data, "{\"buffer\":0,\"byteLength\":16},{\"buffer\":0,\"byteOffset\":16,\"byteLength\":8},"
                               "{\"buffer\":0,\"byteOffset\":32,\"byteLength\":16,\"byteStride\":8}",
                     "{\"bufferView\":0,\"componentType\":5126,\"count\":4,\"type\":\"SCALAR\",\"sparse\":{\"count\":2,"
                     "\"indices\":{\"bufferView\":1,\"componentType\":5125},\"values\":{\"bufferView\":2}}}", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "BUFFER_VIEW_INVALID_BYTE_STRIDE", "/accessors/0/sparse/values/bufferView");
    row_end();
}

/* ---- E. Strides and alignment ------------------------------------------------------------------ */

static void test_E1_small_stride(void** state) {
    (void)state;
    row_begin("E1");
    char* json = accessor_doc(32, ",\"byteStride\":8", "{\"bufferView\":0,\"componentType\":5126,\"count\":2,\"type\":\"VEC3\"}", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "ACCESSOR_SMALL_BYTESTRIDE", "/accessors/0");
    json = accessor_doc(64, ",\"byteStride\":60", "{\"bufferView\":0,\"componentType\":5126,\"count\":1,\"type\":\"MAT4\"}", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "ACCESSOR_SMALL_BYTESTRIDE", "/accessors/0");
    row_end();
}

static void test_E2_stride_range(void** state) {
    (void)state;
    row_begin("E2");
    static const char* const codes[] = {"VALUE_MULTIPLE_OF", "VALUE_NOT_IN_RANGE", "TYPE_MISMATCH", NULL};
    static const char* const strides[] = {"6", "2", "256", "32769", "0", "253", "4294967300", "8.5"};
    for (size_t i = 0; i < sizeof strides / sizeof strides[0]; i++) {
        char* view = ts_format(",\"byteStride\":%s", strides[i]);
        char* json = accessor_doc(64, view, FLOATS(1), "");
        fails_any(json, codes, "/bufferViews/0/byteStride");
        free(json);
        free(view);
    }
    char* json = accessor_doc(64, ",\"byteStride\":6", FLOATS(1), "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "VALUE_MULTIPLE_OF", "/bufferViews/0/byteStride");
    json = accessor_doc(1024, ",\"byteStride\":256", FLOATS(1), "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "VALUE_NOT_IN_RANGE", "/bufferViews/0/byteStride");
    json = accessor_doc(1024, ",\"byteStride\":252", FLOATS(2), "");
    expect_owned(json, GA_SUCCESS, NULL, NULL);
    row_end();
}

static void test_E3_stride_bigger_than_view(void** state) {
    (void)state;
    row_begin("E3");
    char* json = accessor_doc(8, ",\"byteStride\":12", FLOATS(1), "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "BUFFER_VIEW_TOO_BIG_BYTE_STRIDE", "/bufferViews/0/byteStride");
    row_end();
}

static void test_E4_stride_on_animation_and_ibm(void** state) {
    (void)state;
    row_begin("E4");
    /* Lenient loading: reported as errors (as the validator does), but the data reads unambiguously
     * through the stride, so the load succeeds (tests/test_lenient.c checks the sampled values). */
    float data[24];
    memset(data, 0, sizeof data);
    data[1] = 1.0f;   /* times 0, 1 with stride 8: floats 0 and 2 */
    data[0] = 0.0f;
    data[2] = 1.0f;
    char* json = views_doc(sizeof data, data,
                           "{\"buffer\":0,\"byteLength\":16,\"byteStride\":8},{\"buffer\":0,\"byteOffset\":16,\"byteLength\":24}",
                           "{\"bufferView\":0,\"componentType\":5126,\"count\":2,\"type\":\"SCALAR\",\"min\":[0],\"max\":[1]},"
                           "{\"bufferView\":1,\"componentType\":5126,\"count\":2,\"type\":\"VEC3\"}",
                           ",\"nodes\":[{}],\"animations\":[{\"samplers\":[" SAMPLER "],\"channels\":[" CHANNEL "]}]");
    expect_owned(json, GA_SUCCESS, "ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE", "/animations/0/samplers/0/input");
    json = views_doc(sizeof data, data,
                     "{\"buffer\":0,\"byteLength\":8},{\"buffer\":0,\"byteOffset\":8,\"byteLength\":28,\"byteStride\":16}",
                     "{\"bufferView\":0,\"componentType\":5126,\"count\":2,\"type\":\"SCALAR\",\"min\":[0],\"max\":[1]},"
                     "{\"bufferView\":1,\"componentType\":5126,\"count\":2,\"type\":\"VEC3\"}",
                     ",\"nodes\":[{}],\"animations\":[{\"samplers\":[" SAMPLER "],\"channels\":[" CHANNEL "]}]");
    expect_owned(json, GA_SUCCESS, "ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE", "/animations/0/samplers/0/output");
    float ibm[32];
    memset(ibm, 0, sizeof ibm);
    for (int k = 0; k < 4; k++) ibm[k * 5] = 1.0f;
    json = views_doc(sizeof ibm, ibm, "{\"buffer\":0,\"byteLength\":128,\"byteStride\":64}",
                     "{\"bufferView\":0,\"componentType\":5126,\"count\":1,\"type\":\"MAT4\"}",
                     ",\"nodes\":[{}],\"skins\":[{\"joints\":[0],\"inverseBindMatrices\":0}]");
    expect_owned(json, GA_SUCCESS, "SKIN_IBM_ACCESSOR_WITH_BYTESTRIDE", "/skins/0/inverseBindMatrices");
    row_end();
}

static void test_E5_offset_alignment(void** state) {
    (void)state;
    row_begin("E5");
    unsigned char data[16];
    float one = 1.0f;
    memset(data, 0, sizeof data);
    memcpy(data + 5, &one, sizeof one);
    char* json = views_doc(16, data, "{\"buffer\":0,\"byteLength\":16}",
                           "{\"bufferView\":0,\"byteOffset\":1,\"componentType\":5126,\"count\":1,\"type\":\"SCALAR\"}", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "ACCESSOR_OFFSET_ALIGNMENT", "/accessors/0/byteOffset");
    json = views_doc(16, data, "{\"buffer\":0,\"byteOffset\":2,\"byteLength\":12}",
                     "{\"bufferView\":0,\"byteOffset\":1,\"componentType\":5126,\"count\":1,\"type\":\"SCALAR\"}", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "ACCESSOR_TOTAL_OFFSET_ALIGNMENT", "/accessors/0");
    json = views_doc(16, data, "{\"buffer\":0,\"byteOffset\":1,\"byteLength\":12}",
                     "{\"bufferView\":0,\"byteOffset\":4,\"componentType\":5126,\"count\":1,\"type\":\"SCALAR\"}", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "ACCESSOR_TOTAL_OFFSET_ALIGNMENT", "/accessors/0");
    /* element reads use memcpy: a valid GLB placed at an odd address makes every float misaligned in memory */
    const char* glb_json = "{" ASSET ",\"buffers\":[{\"byteLength\":8}],\"bufferViews\":[{\"buffer\":0,\"byteLength\":8}],"
                           "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":2,\"type\":\"SCALAR\"}]}";
    size_t glb_size = 0;
    unsigned char* glb = make_glb(glb_json, 8, &glb_size);
    float pair[2] = {1.0f, -2.5f};
    memcpy(glb + glb_size - 8, pair, sizeof pair);
    unsigned char* odd = malloc(glb_size + 1);
    assert_non_null(odd);
    memcpy(odd + 1, glb, glb_size);
    ga_document* doc = NULL;
    ga_result r = ts_load_bytes(odd + 1, glb_size, &g_d, &doc);
    float v0 = 0.0f, v1 = 0.0f;
    int ok = r == GA_SUCCESS && ga_accessor_read_float(doc, 0, 0, &v0, 1) == GA_SUCCESS &&
             ga_accessor_read_float(doc, 0, 1, &v1, 1) == GA_SUCCESS && v0 == 1.0f && v1 == -2.5f;
    note(ok, glb_json, strlen(glb_json), r, GA_SUCCESS, "(GLB at an odd address reads 1.0, -2.5)", NULL);
    ga_document_free(doc);
    free(odd);
    free(glb);
    row_end();
}

static void test_E6_matrix_column_padding(void** state) {
    (void)state;
    row_begin("E6");
    /* validator accessor/matrix_alignment: a byte MAT2 at byteOffset 1 */
    char* json = accessor_doc(16, "", "{\"bufferView\":0,\"byteOffset\":1,\"componentType\":5121,\"count\":1,\"type\":\"MAT2\"}", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "ACCESSOR_MATRIX_ALIGNMENT", "/accessors/0/byteOffset");
    json = accessor_doc(64, "", "{\"bufferView\":0,\"byteOffset\":2,\"componentType\":5123,\"count\":1,\"type\":\"MAT3\"}", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "ACCESSOR_MATRIX_ALIGNMENT", "/accessors/0/byteOffset");
    /* tightly packed (unpadded) MAT2 bytes: two elements need 8 + 6 = 14 bytes with padding, not 8 */
    json = accessor_doc(8, "", "{\"bufferView\":0,\"componentType\":5121,\"count\":2,\"type\":\"MAT2\"}", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "ACCESSOR_TOO_LONG", "/accessors/0");
    json = accessor_doc(20, "", "{\"bufferView\":0,\"componentType\":5121,\"count\":2,\"type\":\"MAT3\"}", "");
    expect_owned(json, GA_ERROR_INVALID_GLTF, "ACCESSOR_TOO_LONG", "/accessors/0");
    /* element sizes with column padding: 8 / 12 / 24, and the reader skips the padding */
    ga_accessor a;
    memset(&a, 0, sizeof a);
    a.type = GA_TYPE_MAT2;
    a.component_type = GA_COMPONENT_UNSIGNED_BYTE;
    int sizes_ok = ga_accessor_element_size(&a) == 8;
    a.type = GA_TYPE_MAT3;
    sizes_ok &= ga_accessor_element_size(&a) == 12;
    a.component_type = GA_COMPONENT_SHORT;
    sizes_ok &= ga_accessor_element_size(&a) == 24;
    memset(&g_d, 0, sizeof g_d);
    note(sizes_ok, "(element sizes)", 15, GA_SUCCESS, GA_SUCCESS, "(MAT2 u8 8, MAT3 u8 12, MAT3 i16 24 bytes)", NULL);
    unsigned char data[14] = {1, 2, 0xEE, 0xEE, 3, 4, 0xEE, 0xEE, 5, 6, 0xEE, 0xEE, 7, 8};
    json = views_doc(14, data, "{\"buffer\":0,\"byteLength\":14}",
                     "{\"bufferView\":0,\"componentType\":5121,\"count\":2,\"type\":\"MAT2\"}", "");
    assert_non_null(json);
    ga_document* doc = NULL;
    ga_result r = ts_load_json(json, &g_d, &doc);
    float m0[4] = {0}, m1[4] = {0};
    int ok = r == GA_SUCCESS && ga_accessor_read_float(doc, 0, 0, m0, 4) == GA_SUCCESS &&
             ga_accessor_read_float(doc, 0, 1, m1, 4) == GA_SUCCESS;
    ok = ok && m0[0] == 1.0f && m0[1] == 2.0f && m0[2] == 3.0f && m0[3] == 4.0f && m1[0] == 5.0f && m1[1] == 6.0f &&
         m1[2] == 7.0f && m1[3] == 8.0f;
    note(ok, json, strlen(json), r, GA_SUCCESS, "(padded MAT2 u8 reads 1..4, 5..8)", NULL);
    ga_document_free(doc);
    free(json);
    row_end();
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_A1_empty_file),
        cmocka_unit_test(test_A2_bom),
        cmocka_unit_test(test_A3_truncated),
        cmocka_unit_test(test_A4_non_strict_json),
        cmocka_unit_test(test_A5_trailing_garbage),
        cmocka_unit_test(test_A6_nul_and_invalid_utf8),
        cmocka_unit_test(test_A7_lone_surrogate),
        cmocka_unit_test(test_A8_root_not_object),
        cmocka_unit_test(test_A9_duplicate_key),
        cmocka_unit_test(test_A10_deep_nesting),
        cmocka_unit_test(test_A11_input_size_limit),
        cmocka_unit_test(test_A12_integers_as_floats),
        cmocka_unit_test(test_A13_infinite_numbers),
        cmocka_unit_test(test_A14_huge_integers),
        cmocka_unit_test(test_B1_missing_asset),
        cmocka_unit_test(test_B2_asset_version),
        cmocka_unit_test(test_B3_collection_types),
        cmocka_unit_test(test_B4_empty_arrays),
        cmocka_unit_test(test_B5_required_property),
        cmocka_unit_test(test_B6_unknown_enums),
        cmocka_unit_test(test_B7_bad_indices),
        cmocka_unit_test(test_B8_array_lengths),
        cmocka_unit_test(test_B9_matrix_and_trs),
        cmocka_unit_test(test_B10_matrix_not_trs),
        cmocka_unit_test(test_B11_rotation_not_unit),
        cmocka_unit_test(test_B12_unsupported_required_extension),
        cmocka_unit_test(test_B13_skin_weights_without_mesh),
        cmocka_unit_test(test_C1_scene_index),
        cmocka_unit_test(test_C2_node_index),
        cmocka_unit_test(test_C3_buffer_indices),
        cmocka_unit_test(test_C4_animation_indices),
        cmocka_unit_test(test_C5_skin_indices),
        cmocka_unit_test(test_C6_index_truncation),
        cmocka_unit_test(test_D1_accessor_too_long),
        cmocka_unit_test(test_D2_accessor_offset_past_view),
        cmocka_unit_test(test_D3_view_past_buffer),
        cmocka_unit_test(test_D4_buffer_shorter_than_declared),
        cmocka_unit_test(test_D5_count_zero),
        cmocka_unit_test(test_D6_count_overflow),
        cmocka_unit_test(test_D7_offset_overflow),
        cmocka_unit_test(test_D8_huge_count_small_view),
        cmocka_unit_test(test_D9_huge_zero_accessor),
        cmocka_unit_test(test_D10_offset_without_view),
        cmocka_unit_test(test_D11_normalized_invalid),
        cmocka_unit_test(test_D12_sparse_count),
        cmocka_unit_test(test_D13_sparse_index_oob),
        cmocka_unit_test(test_D14_sparse_non_increasing),
        cmocka_unit_test(test_D15_sparse_regions),
        cmocka_unit_test(test_D16_sparse_view_stride),
        cmocka_unit_test(test_E1_small_stride),
        cmocka_unit_test(test_E2_stride_range),
        cmocka_unit_test(test_E3_stride_bigger_than_view),
        cmocka_unit_test(test_E4_stride_on_animation_and_ibm),
        cmocka_unit_test(test_E5_offset_alignment),
        cmocka_unit_test(test_E6_matrix_column_padding),
    };
    int failed = cmocka_run_group_tests(tests, NULL, NULL);
    printf("catalog A-E: %zu rows, %zu passed, %zu known gaps\n", g_rows, g_passed, g_gaps);
    for (size_t i = 0; i < sizeof known_gaps / sizeof known_gaps[0]; i++)
        if (strcmp(known_gaps[i].row, "-") != 0) printf("  known gap %s: %s\n", known_gaps[i].row, known_gaps[i].reason);
    return failed;
}
