/* GLB container parsing (ga__glb_parse) against hand-built containers and the validator's glb corpus,
 * plus the meshopt buffer-view decoder (ga__meshopt_decode), the other binary payload path. */
#include "test_support.h"
#include "core/internal.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- building containers ---------------------------------------------------------------------- */

typedef struct glb_bytes {
    uint8_t data[512];
    size_t size;
} glb_bytes;

static void put_u32(glb_bytes* b, uint32_t v) {
    for (int i = 0; i < 4; i++) b->data[b->size++] = (uint8_t)(v >> (8 * i));
}

static void put_raw(glb_bytes* b, const void* bytes, size_t n) {
    memcpy(b->data + b->size, bytes, n);
    b->size += n;
}

static void put_chunk(glb_bytes* b, uint32_t type, const void* bytes, uint32_t length) {
    put_u32(b, length);
    put_u32(b, type);
    put_raw(b, bytes, length);
}

#define JSON_TYPE 0x4E4F534Au
#define BIN_TYPE 0x004E4942u
#define MINIMAL_JSON "{\"asset\":{\"version\":\"2.0\"}}" /* 28 bytes: already 4-aligned */

/* Header with a placeholder length that finish_length() patches to the real size. */
static void put_header(glb_bytes* b, uint32_t declared_length) {
    b->size = 0;
    put_raw(b, "glTF", 4);
    put_u32(b, 2);
    put_u32(b, declared_length);
}

static void finish_length(glb_bytes* b) {
    uint32_t n = (uint32_t)b->size;
    for (int i = 0; i < 4; i++) b->data[8 + i] = (uint8_t)(n >> (8 * i));
}

static ga_result parse(const glb_bytes* b, ts_diags* diags, ga_glb_view* view) {
    memset(diags, 0, sizeof *diags);
    ga_diag_sink sink;
    ga__sink_init(&sink, ts_collect, diags, 0);
    return ga__glb_parse(b->data, b->size, &sink, view);
}

static void assert_only(const ts_diags* d, const char* code, int64_t offset) {
    if (d->count != 1 || !ts_has_offset(d, code, offset)) {
        printf("expected only %s at %lld, got:\n", code, (long long)offset);
        ts_print(d);
        fail();
    }
}

/* ---- valid containers ------------------------------------------------------------------------- */

static void test_is_glb(void** state) {
    (void)state;
    assert_true(ga__is_glb("glTF\x02", 5));
    assert_true(ga__is_glb("glTF", 4));
    assert_false(ga__is_glb("glT", 3));
    assert_false(ga__is_glb("{\"asset\":{}}", 12));
    assert_false(ga__is_glb(NULL, 0));
}

static void test_json_only(void** state) {
    (void)state;
    glb_bytes b;
    put_header(&b, 0);
    put_chunk(&b, JSON_TYPE, MINIMAL_JSON, 28);
    finish_length(&b);
    ts_diags d;
    ga_glb_view view;
    assert_int_equal(parse(&b, &d, &view), GA_SUCCESS);
    assert_int_equal(d.count, 0);
    assert_ptr_equal(view.json, b.data + 20);
    assert_int_equal(view.json_size, 28);
    assert_null(view.bin);
    assert_int_equal(view.bin_size, 0);
}

static void test_bin_referenced_in_place(void** state) {
    (void)state;
    glb_bytes b;
    put_header(&b, 0);
    put_chunk(&b, JSON_TYPE, MINIMAL_JSON, 28);
    put_chunk(&b, BIN_TYPE, "\x01\x02\x03\x04\x05\x06\x07\x08", 8);
    finish_length(&b);
    ts_diags d;
    ga_glb_view view;
    assert_int_equal(parse(&b, &d, &view), GA_SUCCESS);
    assert_int_equal(d.count, 0);
    assert_ptr_equal(view.bin, b.data + 56); /* a pointer into the input, not a copy */
    assert_int_equal(view.bin_size, 8);
    assert_int_equal(view.bin_offset, 56);
}

static void test_unknown_chunk_after_bin_is_skipped(void** state) {
    (void)state;
    glb_bytes b;
    put_header(&b, 0);
    put_chunk(&b, JSON_TYPE, MINIMAL_JSON, 28);
    put_chunk(&b, BIN_TYPE, "\xff\xff\xff\xff", 4);
    put_chunk(&b, 0x12345678u, "abcd", 4);
    finish_length(&b);
    ts_diags d;
    ga_glb_view view;
    assert_int_equal(parse(&b, &d, &view), GA_SUCCESS); /* spec: unknown chunks MUST be ignored */
    assert_only(&d, "GLB_UNKNOWN_CHUNK_TYPE", 60);
    assert_int_equal(d.items[0].severity, GA_SEVERITY_WARNING);
    assert_ptr_equal(view.bin, b.data + 56);
}

static void test_empty_bin_chunk_is_info(void** state) {
    (void)state;
    glb_bytes b;
    put_header(&b, 0);
    put_chunk(&b, JSON_TYPE, MINIMAL_JSON, 28);
    put_chunk(&b, BIN_TYPE, "", 0);
    finish_length(&b);
    ts_diags d;
    ga_glb_view view;
    assert_int_equal(parse(&b, &d, &view), GA_SUCCESS);
    assert_only(&d, "GLB_EMPTY_BIN_CHUNK", 48);
    assert_int_equal(d.items[0].severity, GA_SEVERITY_INFO);
}

static void test_extra_data_is_warning(void** state) {
    (void)state;
    glb_bytes b;
    put_header(&b, 0);
    put_chunk(&b, JSON_TYPE, MINIMAL_JSON, 28);
    finish_length(&b);
    put_raw(&b, "\0\0\0\0\0\0\0\0\0", 9); /* after the declared end: even a full chunk header is ignored */
    ts_diags d;
    ga_glb_view view;
    assert_int_equal(parse(&b, &d, &view), GA_SUCCESS);
    assert_only(&d, "GLB_EXTRA_DATA", 48);
    assert_int_equal(d.items[0].severity, GA_SEVERITY_WARNING);
}

static void test_null_sink(void** state) {
    (void)state;
    glb_bytes b;
    put_header(&b, 0);
    put_chunk(&b, BIN_TYPE, "abcd", 4);
    finish_length(&b);
    ga_glb_view view;
    assert_int_equal(ga__glb_parse(b.data, b.size, NULL, &view), GA_ERROR_INVALID_GLB);
    assert_int_equal(ga__glb_parse(NULL, 0, NULL, &view), GA_ERROR_INVALID_GLB);
    assert_int_equal(ga__glb_parse(b.data, b.size, NULL, NULL), GA_ERROR_INVALID_ARGUMENT);
}

/* ---- broken headers ---------------------------------------------------------------------------- */

static void test_short_header(void** state) {
    (void)state;
    glb_bytes b;
    put_header(&b, 48);
    ts_diags d;
    ga_glb_view view;
    for (size_t size = 0; size < 12; size++) {
        b.size = size;
        assert_int_equal(parse(&b, &d, &view), GA_ERROR_INVALID_GLB);
        assert_only(&d, "GLB_UNEXPECTED_END_OF_HEADER", (int64_t)size);
    }
}

static void test_bad_magic_and_version(void** state) {
    (void)state;
    glb_bytes b;
    put_header(&b, 0);
    put_chunk(&b, JSON_TYPE, MINIMAL_JSON, 28);
    finish_length(&b);
    ts_diags d;
    ga_glb_view view;
    b.data[0] = 'G';
    assert_int_equal(parse(&b, &d, &view), GA_ERROR_INVALID_GLB);
    assert_only(&d, "GLB_INVALID_MAGIC", 0);
    b.data[0] = 'g';
    for (uint8_t version = 0; version < 4; version++) {
        if (version == 2) continue;
        b.data[4] = version;
        assert_int_equal(parse(&b, &d, &view), GA_ERROR_INVALID_GLB);
        assert_only(&d, "GLB_INVALID_VERSION", 4);
    }
}

static void test_declared_length_mismatch(void** state) {
    (void)state;
    glb_bytes b;
    put_header(&b, 0xFFFFFFF0u); /* never trusted for allocation or reading */
    put_chunk(&b, JSON_TYPE, MINIMAL_JSON, 28);
    ts_diags d;
    ga_glb_view view;
    assert_int_equal(parse(&b, &d, &view), GA_ERROR_INVALID_GLB);
    assert_only(&d, "GLB_LENGTH_MISMATCH", 48);
    assert_ptr_equal(view.json, b.data + 20); /* still handed out for JSON diagnostics */
}

static void test_declared_length_too_small(void** state) {
    (void)state;
    glb_bytes b;
    put_header(&b, 12);
    ts_diags d;
    ga_glb_view view;
    assert_int_equal(parse(&b, &d, &view), GA_ERROR_INVALID_GLB);
    assert_only(&d, "GLB_LENGTH_TOO_SMALL", 8);
}

/* ---- broken chunks ----------------------------------------------------------------------------- */

static void test_huge_chunk_length(void** state) {
    (void)state;
    glb_bytes b;
    put_header(&b, 0);
    put_u32(&b, 0xFFFFFFFCu); /* aligned, so only the size errors fire */
    put_u32(&b, JSON_TYPE);
    put_raw(&b, "{}  ", 4);
    finish_length(&b);
    ts_diags d;
    ga_glb_view view;
    assert_int_equal(parse(&b, &d, &view), GA_ERROR_INVALID_GLB);
    assert_true(ts_has_offset(&d, "GLB_CHUNK_TOO_BIG", 12));
    assert_true(ts_has_offset(&d, "GLB_UNEXPECTED_END_OF_CHUNK_DATA", 24));
    assert_int_equal(d.count, 2);
    assert_null(view.json); /* an incomplete chunk is never handed out */
}

static void test_truncated_chunk_header(void** state) {
    (void)state;
    glb_bytes b;
    put_header(&b, 0);
    put_chunk(&b, JSON_TYPE, MINIMAL_JSON, 28);
    put_u32(&b, 4); /* half a chunk header */
    finish_length(&b);
    ts_diags d;
    ga_glb_view view;
    assert_int_equal(parse(&b, &d, &view), GA_ERROR_INVALID_GLB);
    assert_only(&d, "GLB_UNEXPECTED_END_OF_CHUNK_HEADER", 52);
    assert_ptr_equal(view.json, b.data + 20); /* the complete JSON chunk stays available */
}

static void test_unaligned_and_empty_chunks(void** state) {
    (void)state;
    glb_bytes b;
    ts_diags d;
    ga_glb_view view;
    put_header(&b, 0);
    put_chunk(&b, JSON_TYPE, "{}", 2);
    finish_length(&b);
    assert_int_equal(parse(&b, &d, &view), GA_ERROR_INVALID_GLB);
    assert_only(&d, "GLB_CHUNK_LENGTH_UNALIGNED", 12);

    put_header(&b, 0);
    put_chunk(&b, JSON_TYPE, "", 0);
    finish_length(&b);
    assert_int_equal(parse(&b, &d, &view), GA_ERROR_INVALID_GLB);
    assert_only(&d, "GLB_EMPTY_CHUNK", 12);
}

static void test_chunk_order(void** state) {
    (void)state;
    glb_bytes b;
    ts_diags d;
    ga_glb_view view;
    put_header(&b, 0); /* BIN first */
    put_chunk(&b, BIN_TYPE, "abcd", 4);
    put_chunk(&b, JSON_TYPE, "{}  ", 4);
    finish_length(&b);
    assert_int_equal(parse(&b, &d, &view), GA_ERROR_INVALID_GLB);
    assert_only(&d, "GLB_UNEXPECTED_FIRST_CHUNK", 12);

    put_header(&b, 0); /* two JSON chunks */
    put_chunk(&b, JSON_TYPE, "{}  ", 4);
    put_chunk(&b, JSON_TYPE, "{}  ", 4);
    finish_length(&b);
    assert_int_equal(parse(&b, &d, &view), GA_ERROR_INVALID_GLB);
    assert_only(&d, "GLB_DUPLICATE_CHUNK", 24);
    assert_ptr_equal(view.json, b.data + 20); /* the first one wins */

    put_header(&b, 0); /* JSON, BIN, BIN */
    put_chunk(&b, JSON_TYPE, "{}  ", 4);
    put_chunk(&b, BIN_TYPE, "abcd", 4);
    put_chunk(&b, BIN_TYPE, "efgh", 4);
    finish_length(&b);
    assert_int_equal(parse(&b, &d, &view), GA_ERROR_INVALID_GLB);
    assert_only(&d, "GLB_DUPLICATE_CHUNK", 36);
    assert_ptr_equal(view.bin, b.data + 32);

    put_header(&b, 0); /* JSON, unknown, BIN */
    put_chunk(&b, JSON_TYPE, "{}  ", 4);
    put_chunk(&b, 0x4B4E55u, "abcd", 4);
    put_chunk(&b, BIN_TYPE, "efgh", 4);
    finish_length(&b);
    assert_int_equal(parse(&b, &d, &view), GA_ERROR_INVALID_GLB);
    assert_int_equal(d.count, 2);
    assert_true(ts_has_offset(&d, "GLB_UNKNOWN_CHUNK_TYPE", 24));
    assert_true(ts_has_offset(&d, "GLB_UNEXPECTED_BIN_CHUNK", 36));
}

/* ---- the validator corpus ---------------------------------------------------------------------- */

typedef struct expected_issue {
    char code[64];
    int64_t offset;
    int severity;
} expected_issue;

/* Reads the GLB_* messages of a validator report: "code": "GLB_…" then its "severity" and "offset". */
static size_t read_expected_glb_issues(const char* report, expected_issue* out, size_t capacity) {
    size_t n = 0;
    for (const char* p = strstr(report, "\"GLB_"); p && n < capacity; p = strstr(p + 1, "\"GLB_")) {
        const char* end = strchr(p + 1, '"');
        const char* object_end = strchr(p, '}');
        if (!end || !object_end || (size_t)(end - p - 1) >= sizeof out[n].code) continue;
        memcpy(out[n].code, p + 1, (size_t)(end - p - 1));
        out[n].code[end - p - 1] = '\0';
        const char* offset = strstr(p, "\"offset\":");
        const char* severity = strstr(p, "\"severity\":");
        out[n].offset = offset && offset < object_end ? strtoll(offset + 9, NULL, 10) : -1;
        out[n].severity = severity && severity < object_end ? atoi(severity + 11) : -1;
        n++;
    }
    return n;
}

static int expected_has(const expected_issue* e, size_t n, const char* code, int64_t offset) {
    for (size_t i = 0; i < n; i++)
        if (strcmp(e[i].code, code) == 0 && e[i].offset == offset) return 1;
    return 0;
}

/* Every GLB_* issue of the report is ours (code + offset + severity) and we report no other GLB_* issue. */
static int check_corpus_file(const char* folder, const char* name) {
    char* glb_path = ts_format("%s/%s", folder, name);
    char* report_path = ts_format("%s/%s.report.json", folder, name);
    size_t glb_size = 0, report_size = 0;
    uint8_t* glb = ts_read_file(glb_path, &glb_size);
    char* report = ts_read_file(report_path, &report_size);
    int ok = glb && report;
    if (ok) {
        expected_issue expected[32];
        size_t expected_count = read_expected_glb_issues(report, expected, 32);
        int expect_error = 0;
        ts_diags d;
        memset(&d, 0, sizeof d);
        ga_diag_sink sink;
        ga__sink_init(&sink, ts_collect, &d, 0);
        ga_glb_view view;
        ga_result result = ga__glb_parse(glb, glb_size, &sink, &view);
        for (size_t i = 0; i < expected_count; i++) {
            if (expected[i].severity == GA_SEVERITY_ERROR) expect_error = 1;
            int found = 0;
            for (size_t j = 0; j < d.count; j++)
                found |= strcmp(d.items[j].code, expected[i].code) == 0 && d.items[j].offset == expected[i].offset &&
                         d.items[j].severity == expected[i].severity;
            if (!found)
                printf("%s: missing %s at %lld\n", name, expected[i].code, (long long)expected[i].offset), ok = 0;
        }
        for (size_t j = 0; j < d.count; j++)
            if (!expected_has(expected, expected_count, d.items[j].code, d.items[j].offset))
                printf("%s: unexpected %s at %lld\n", name, d.items[j].code, (long long)d.items[j].offset), ok = 0;
        if ((result == GA_ERROR_INVALID_GLB) != expect_error)
            printf("%s: result %d but report errors %d\n", name, (int)result, expect_error), ok = 0;
    } else {
        printf("%s: cannot read the file or its report\n", name);
    }
    free(glb);
    free(report);
    free(glb_path);
    free(report_path);
    return ok;
}

static void test_validator_glb_corpus(void** state) {
    (void)state;
    char* folder = ts_format("%s/validator/base/data/glb", ts_corpus_dir());
    DIR* dir = opendir(folder);
    if (!dir) {
        printf("skipping the validator GLB corpus: %s not found\n", folder);
        free(folder);
        skip();
    }
    int files = 0, failures = 0;
    for (struct dirent* entry; (entry = readdir(dir)) != NULL;) {
        size_t n = strlen(entry->d_name);
        if (n < 4 || strcmp(entry->d_name + n - 4, ".glb") != 0) continue;
        files++;
        failures += !check_corpus_file(folder, entry->d_name);
    }
    closedir(dir);
    free(folder);
    printf("validator GLB corpus: %d files, %d mismatching\n", files, failures);
    assert_true(files > 0);
    assert_int_equal(failures, 0);
}

/* ---- meshopt ---------------------------------------------------------------------------------- */
/* Streams below were produced once with meshoptimizer 0.18's encoders (meshopt_encodeVertexBuffer etc.)
 * from the values given in each test. */

static const uint8_t attributes_4x8[91] = {
    /* 4 vertices of 4 uint16: value i*100 for i = 0..15 */
    0xa0, 0x01, 0x3f, 0x00, 0x00, 0x00, 0xdf, 0xdf, 0xdf, 0x01, 0x2e, 0x00, 0x00, 0x00, 0x04, 0x01, 0x3f, 0x00, 0x00,
    0x00, 0xdf, 0xdf, 0xdf, 0x01, 0x2f, 0x00, 0x00, 0x00, 0x04, 0x04, 0x01, 0x3f, 0x00, 0x00, 0x00, 0xdf, 0xdf, 0xdf,
    0x01, 0x3b, 0x00, 0x00, 0x00, 0x04, 0x04, 0x01, 0x3f, 0x00, 0x00, 0x00, 0xdf, 0xdf, 0xdf, 0x01, 0x2e, 0x00, 0x00,
    0x00, 0x04, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x64, 0x00, 0xc8, 0x00, 0x2c, 0x01,
};
static const uint8_t triangles_6[19] = {
    /* {0,1,2, 2,1,3} */
    0xe0, 0xf0, 0x10, 0x00, 0x76, 0x87, 0x56, 0x67, 0x78, 0xa9, 0x86, 0x65, 0x89, 0x68, 0x98, 0x01, 0x69, 0x00, 0x00,
};
static const uint8_t indices_5[10] = {
    /* {0,1,2,3,7} */
    0xd0, 0x00, 0x04, 0x04, 0x04, 0x10, 0x00, 0x00, 0x00, 0x00,
};
static const uint8_t quat_2[55] = {
    /* (0,0,0,1) and (0,0.7071,0,0.7071), 12-bit quaternion filter */
    0xa0, 0x00, 0x00, 0x01, 0x10, 0x00, 0x00, 0x00, 0x01, 0x30, 0x00, 0x00, 0x00, 0x0e, 0x00, 0x00, 0x01, 0x30, 0x00,
    0x00, 0x00, 0x03, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xff, 0x07,
};
static const uint8_t exp_1x16[49] = {
    /* {1.5, -2.25, 1000, 0.125}, exponential filter, 23-bit mantissa */
    0xa0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
    0x18, 0x00, 0xf4, 0x00, 0xdc, 0xff, 0xf4, 0x00, 0x80, 0x3e, 0xf4, 0x00, 0x02, 0x00, 0xf4,
};

#if GA_TEST_WITH_MESHOPT
static void test_meshopt_attributes(void** state) {
    (void)state;
    assert_true(ga__meshopt_supported());
    uint16_t out[16];
    assert_true(ga__meshopt_decode("ATTRIBUTES", "NONE", 4, 8, attributes_4x8, sizeof attributes_4x8, (uint8_t*)out));
    for (int i = 0; i < 16; i++) assert_int_equal(out[i], i * 100);
    memset(out, 0, sizeof out);
    assert_true(ga__meshopt_decode("ATTRIBUTES", NULL, 4, 8, attributes_4x8, sizeof attributes_4x8, (uint8_t*)out));
    assert_int_equal(out[15], 1500);
}

static void test_meshopt_indices(void** state) {
    (void)state;
    uint32_t tri[6];
    static const uint32_t expected_tri[6] = {0, 1, 2, 2, 1, 3};
    assert_true(ga__meshopt_decode("TRIANGLES", "NONE", 6, 4, triangles_6, sizeof triangles_6, (uint8_t*)tri));
    assert_memory_equal(tri, expected_tri, sizeof tri);
    uint16_t tri16[6];
    assert_true(ga__meshopt_decode("TRIANGLES", NULL, 6, 2, triangles_6, sizeof triangles_6, (uint8_t*)tri16));
    for (int i = 0; i < 6; i++) assert_int_equal(tri16[i], expected_tri[i]);
    uint32_t seq[5];
    static const uint32_t expected_seq[5] = {0, 1, 2, 3, 7};
    assert_true(ga__meshopt_decode("INDICES", "NONE", 5, 4, indices_5, sizeof indices_5, (uint8_t*)seq));
    assert_memory_equal(seq, expected_seq, sizeof seq);
}

static void test_meshopt_filters(void** state) {
    (void)state;
    int16_t q[8];
    assert_true(ga__meshopt_decode("ATTRIBUTES", "QUATERNION", 2, 8, quat_2, sizeof quat_2, (uint8_t*)q));
    assert_true(abs(q[3] - 32767) <= 8);                             /* identity: w = 1 */
    assert_true(abs(q[5] - 23170) <= 16 && abs(q[7] - 23170) <= 16); /* 0.7071 in snorm16 */
    float e[4];
    assert_true(ga__meshopt_decode("ATTRIBUTES", "EXPONENTIAL", 1, 16, exp_1x16, sizeof exp_1x16, (uint8_t*)e));
    assert_true(fabsf(e[0] - 1.5f) < 1e-6f && fabsf(e[1] + 2.25f) < 1e-6f);
    assert_true(fabsf(e[2] - 1000.0f) < 1e-3f && fabsf(e[3] - 0.125f) < 1e-7f);
}

static void test_meshopt_rejects(void** state) {
    (void)state;
    uint8_t out[256 * 4];
    /* corrupt or truncated streams */
    assert_false(ga__meshopt_decode("ATTRIBUTES", "NONE", 4, 8, attributes_4x8, sizeof attributes_4x8 - 1, out));
    assert_false(ga__meshopt_decode("ATTRIBUTES", "NONE", 4, 8, attributes_4x8, 8, out));
    assert_false(ga__meshopt_decode("TRIANGLES", "NONE", 6, 4, triangles_6, 3, out));
    assert_false(ga__meshopt_decode("INDICES", "NONE", 5, 4, indices_5, 2, out));
    uint8_t bad_header[91];
    memcpy(bad_header, attributes_4x8, sizeof bad_header);
    bad_header[0] = 0x55;
    assert_false(ga__meshopt_decode("ATTRIBUTES", "NONE", 4, 8, bad_header, sizeof bad_header, out));
    /* layouts the extension forbids: never reach the library's asserts */
    assert_false(ga__meshopt_decode("ATTRIBUTES", "NONE", 4, 6, attributes_4x8, sizeof attributes_4x8, out));
    assert_false(ga__meshopt_decode("ATTRIBUTES", "NONE", 1, 260, attributes_4x8, sizeof attributes_4x8, out));
    assert_false(ga__meshopt_decode("ATTRIBUTES", "NONE", 1, 0, attributes_4x8, sizeof attributes_4x8, out));
    assert_false(ga__meshopt_decode("TRIANGLES", "NONE", 5, 4, triangles_6, sizeof triangles_6, out));
    assert_false(ga__meshopt_decode("TRIANGLES", "NONE", 6, 1, triangles_6, sizeof triangles_6, out));
    assert_false(ga__meshopt_decode("INDICES", "NONE", 5, 8, indices_5, sizeof indices_5, out));
    assert_false(ga__meshopt_decode("INDICES", "OCTAHEDRAL", 5, 4, indices_5, sizeof indices_5, out));
    assert_false(ga__meshopt_decode("ATTRIBUTES", "OCTAHEDRAL", 2, 12, quat_2, sizeof quat_2, out));
    assert_false(ga__meshopt_decode("ATTRIBUTES", "QUATERNION", 4, 4, quat_2, sizeof quat_2, out));
    assert_false(ga__meshopt_decode("ATTRIBUTES", "COLOR", 2, 8, quat_2, sizeof quat_2, out));
    assert_false(ga__meshopt_decode("ATTRIBUTES", "none", 4, 8, attributes_4x8, sizeof attributes_4x8, out));
    assert_false(ga__meshopt_decode("VERTICES", "NONE", 4, 8, attributes_4x8, sizeof attributes_4x8, out));
    assert_false(ga__meshopt_decode(NULL, "NONE", 4, 8, attributes_4x8, sizeof attributes_4x8, out));
    assert_false(ga__meshopt_decode("ATTRIBUTES", "NONE", 4, 8, NULL, 0, out));
}
#else
/* Built without libmeshoptimizer: the decoder says so and decodes nothing, even a valid stream. */
static void test_meshopt_unsupported(void** state) {
    (void)state;
    assert_false(ga__meshopt_supported());
    uint8_t out[32];
    assert_false(ga__meshopt_decode("ATTRIBUTES", "NONE", 4, 8, attributes_4x8, sizeof attributes_4x8, out));
    assert_false(ga__meshopt_decode("TRIANGLES", "NONE", 6, 4, triangles_6, sizeof triangles_6, out));
    assert_false(ga__meshopt_decode("INDICES", "NONE", 5, 4, indices_5, sizeof indices_5, out));
    assert_false(ga__meshopt_decode("ATTRIBUTES", "QUATERNION", 2, 8, quat_2, sizeof quat_2, out));
    assert_false(ga__meshopt_decode("ATTRIBUTES", "EXPONENTIAL", 1, 16, exp_1x16, sizeof exp_1x16, out));
}
#endif

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_is_glb),
        cmocka_unit_test(test_json_only),
        cmocka_unit_test(test_bin_referenced_in_place),
        cmocka_unit_test(test_unknown_chunk_after_bin_is_skipped),
        cmocka_unit_test(test_empty_bin_chunk_is_info),
        cmocka_unit_test(test_extra_data_is_warning),
        cmocka_unit_test(test_null_sink),
        cmocka_unit_test(test_short_header),
        cmocka_unit_test(test_bad_magic_and_version),
        cmocka_unit_test(test_declared_length_mismatch),
        cmocka_unit_test(test_declared_length_too_small),
        cmocka_unit_test(test_huge_chunk_length),
        cmocka_unit_test(test_truncated_chunk_header),
        cmocka_unit_test(test_unaligned_and_empty_chunks),
        cmocka_unit_test(test_chunk_order),
        cmocka_unit_test(test_validator_glb_corpus),
#if GA_TEST_WITH_MESHOPT
        cmocka_unit_test(test_meshopt_attributes),
        cmocka_unit_test(test_meshopt_indices),
        cmocka_unit_test(test_meshopt_filters),
        cmocka_unit_test(test_meshopt_rejects),
#else
        cmocka_unit_test(test_meshopt_unsupported),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
