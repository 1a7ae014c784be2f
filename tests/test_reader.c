/* The one accessor element reader (model/accessor_reader.c): resolution and refusals, the three
 * ways of reading (random, bulk, sequential) agreeing element for element, the float and double
 * decoders, and the validator's data checks skipping what the Khronos validator cannot read. */
#include "test_support.h"

#include "core/internal.h"
#include "model/accessor_reader.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- a hand-built document ------------------------------------------------------------------ */

typedef struct fixture {
    ga_document doc;
    ga_buffer_view views[8];
    ga_accessor accessors[4];
    uint8_t bytes[8][256];
} fixture;

static fixture* fixture_new(void) {
    fixture* f = calloc(1, sizeof *f);
    assert_non_null(f);
    f->doc.buffer_views = f->views;
    f->doc.accessors = f->accessors;
    return f;
}

/* A view of `length` bytes (copied) with `stride`; returns its index. */
static int32_t add_view(fixture* f, const void* data, size_t length, uint32_t stride) {
    uint32_t i = f->doc.buffer_view_count++;
    assert_true(i < 8 && length <= sizeof f->bytes[i]);
    memcpy(f->bytes[i], data, length);
    f->views[i].data = f->bytes[i];
    f->views[i].byte_length = length;
    f->views[i].byte_stride = stride;
    return (int32_t)i;
}

static ga_accessor* add_accessor(fixture* f, int32_t view, uint64_t offset, uint32_t count, ga_component_type ct,
                                 ga_accessor_type type, int normalized) {
    uint32_t i = f->doc.accessor_count++;
    assert_true(i < 4);
    ga_accessor* a = &f->accessors[i];
    memset(a, 0, sizeof *a);
    a->buffer_view = view;
    a->byte_offset = offset;
    a->count = count;
    a->component_type = ct;
    a->type = type;
    a->normalized = normalized;
    a->sparse.indices_buffer_view = -1;
    a->sparse.values_buffer_view = -1;
    return a;
}

static void set_sparse(ga_accessor* a, uint32_t count, int32_t indices, ga_component_type index_type, int32_t values) {
    a->sparse.count = count;
    a->sparse.indices_buffer_view = indices;
    a->sparse.indices_component_type = index_type;
    a->sparse.values_buffer_view = values;
}

/* Reads every element the three ways and checks they agree; returns the bulk result (malloc'ed). */
static float* read_all_ways(const fixture* f, const ga_accessor* a) {
    ga_accessor_reader r;
    assert_int_equal(ga__reader_init(&r, &f->doc, a), GA_SUCCESS);
    float* bulk = calloc((size_t)r.count * r.components + 1, sizeof(float));
    assert_non_null(bulk);
    assert_int_equal(ga__reader_unpack(&r, bulk), GA_SUCCESS);
    ga_reader_cursor cursor = {0, 0};
    for (uint32_t e = 0; e < r.count; e++) {
        float random_access[16], sequential[16];
        ga__reader_read(&r, e, random_access);
        ga__reader_next_float(&r, &cursor, 0, sequential);
        assert_memory_equal(random_access, bulk + (size_t)e * r.components, r.components * sizeof(float));
        assert_memory_equal(sequential, bulk + (size_t)e * r.components, r.components * sizeof(float));
    }
    assert_int_equal(cursor.next, r.count);
    return bulk;
}

/* ---- resolution ----------------------------------------------------------------------------- */

static void test_strided_float_vectors(void** state) {
    (void)state;
    fixture* f = fixture_new();
    float data[12]; /* 3 elements of VEC3 at stride 16, after 4 bytes */
    for (int i = 0; i < 12; i++) data[i] = (float)(i * 10);
    add_view(f, data, sizeof data, 16);
    const ga_accessor* a = add_accessor(f, 0, 4, 3, GA_COMPONENT_FLOAT, GA_TYPE_VEC3, 0);
    ga_accessor_reader r;
    assert_int_equal(ga__reader_init(&r, &f->doc, a), GA_SUCCESS);
    assert_int_equal(r.components, 3);
    assert_int_equal(r.stride, 16);
    assert_ptr_equal(r.base, f->bytes[0] + 4);
    assert_ptr_equal(ga__reader_float_base(&r), f->bytes[0] + 4);
    float* out = read_all_ways(f, a);
    static const float expected[9] = {10, 20, 30, 50, 60, 70, 90, 100, 110};
    assert_memory_equal(out, expected, sizeof expected);
    free(out);
    free(f);
}

/* MAT3 of bytes: every column padded to 4 bytes; reads give the 9 components only. */
static void test_padded_matrix_columns(void** state) {
    (void)state;
    fixture* f = fixture_new();
    uint8_t data[24];
    memset(data, 0xEE, sizeof data); /* padding bytes must never be read */
    for (int e = 0; e < 2; e++)
        for (int c = 0; c < 3; c++)
            for (int k = 0; k < 3; k++) data[12 * e + 4 * c + k] = (uint8_t)(100 * e + 10 * c + k);
    add_view(f, data, sizeof data, 0);
    const ga_accessor* a = add_accessor(f, 0, 0, 2, GA_COMPONENT_UNSIGNED_BYTE, GA_TYPE_MAT3, 0);
    float* out = read_all_ways(f, a);
    for (int e = 0; e < 2; e++)
        for (int c = 0; c < 3; c++)
            for (int k = 0; k < 3; k++) assert_true(out[9 * e + 3 * c + k] == (float)(100 * e + 10 * c + k));
    free(out);
    free(f);
}

/* Sparse substitution with each index size, over data and over zeros (no bufferView). */
static void test_sparse_every_index_size(void** state) {
    (void)state;
    static const ga_component_type types[3] = {GA_COMPONENT_UNSIGNED_BYTE, GA_COMPONENT_UNSIGNED_SHORT,
                                               GA_COMPONENT_UNSIGNED_INT};
    for (int with_base = 0; with_base < 2; with_base++) {
        for (int t = 0; t < 3; t++) {
            fixture* f = fixture_new();
            int16_t base[10];
            for (int i = 0; i < 10; i++) base[i] = (int16_t)(1000 * i);
            uint8_t indices[12] = {0};
            uint32_t size = ga_component_size(types[t]);
            static const uint32_t at[3] = {1, 4, 9};
            for (uint32_t k = 0; k < 3; k++) memcpy(indices + k * size, &at[k], size); /* little endian host */
            int16_t values[3] = {-32768, -7, 32767};
            int32_t base_view = add_view(f, base, sizeof base, 0);
            int32_t index_view = add_view(f, indices, 3 * size, 0);
            int32_t value_view = add_view(f, values, sizeof values, 0);
            ga_accessor* a = add_accessor(f, with_base ? base_view : -1, 0, 10, GA_COMPONENT_SHORT, GA_TYPE_SCALAR, 1);
            set_sparse(a, 3, index_view, types[t], value_view);
            float* out = read_all_ways(f, a);
            for (uint32_t i = 0; i < 10; i++) {
                float want = with_base ? ga_decode_component(&base[i], GA_COMPONENT_SHORT, 1) : 0.0f;
                if (i == 1) want = -1.0f;
                if (i == 4) want = -7.0f / 32767.0f;
                if (i == 9) want = 1.0f;
                if (out[i] != want)
                    fail_msg("base %d index type %d element %u: %.9g != %.9g", with_base, t, i, (double)out[i],
                             (double)want);
            }
            free(out);
            free(f);
        }
    }
}

/* Doubles: raw values, or the validator's normalization computed in double. */
static void test_double_decoding(void** state) {
    (void)state;
    fixture* f = fixture_new();
    uint8_t data[4] = {51, 255, 0, 128};
    add_view(f, data, sizeof data, 0);
    const ga_accessor* a = add_accessor(f, 0, 0, 1, GA_COMPONENT_UNSIGNED_BYTE, GA_TYPE_VEC4, 1);
    ga_accessor_reader r;
    assert_int_equal(ga__reader_init(&r, &f->doc, a), GA_SUCCESS);
    double normalized[4], raw[4];
    float single[4];
    ga_reader_cursor c1 = {0, 0}, c2 = {0, 0}, c3 = {0, 0};
    ga__reader_next_double(&r, &c1, 0, normalized);
    ga__reader_next_double(&r, &c2, GA_READ_RAW, raw);
    ga__reader_next_float(&r, &c3, 0, single);
    assert_true(normalized[0] == 51.0 / 255.0);
    assert_true(normalized[1] == 1.0 && normalized[2] == 0.0 && normalized[3] == 128.0 / 255.0);
    assert_true(single[0] == 51.0f / 255.0f);
    assert_true((double)single[0] != normalized[0]); /* float and double normalization differ */
    assert_true(raw[0] == 51.0 && raw[1] == 255.0 && raw[3] == 128.0);
    int8_t s = -128;
    assert_true(ga__component_double((const uint8_t*)&s, GA_COMPONENT_BYTE, true) == -1.0);
    assert_true(ga__component_float((const uint8_t*)&s, GA_COMPONENT_BYTE, true) == -1.0f);
    assert_true(ga__component_raw((const uint8_t*)&s, GA_COMPONENT_BYTE) == -128.0);
    uint32_t big = 4000000000u;
    assert_true(ga__component_double((const uint8_t*)&big, GA_COMPONENT_UNSIGNED_INT, true) == 4000000000.0);
    free(f);
}

/* GA_READ_NORMALIZE normalizes integers the accessor does not declare normalized. */
static void test_forced_normalization(void** state) {
    (void)state;
    fixture* f = fixture_new();
    int16_t data[4] = {32767, -32767, 0, 16384};
    add_view(f, data, sizeof data, 0);
    const ga_accessor* a = add_accessor(f, 0, 0, 1, GA_COMPONENT_SHORT, GA_TYPE_VEC4, 0);
    ga_accessor_reader r;
    assert_int_equal(ga__reader_init(&r, &f->doc, a), GA_SUCCESS);
    float plain[4], forced[4];
    ga_reader_cursor c1 = {0, 0}, c2 = {0, 0};
    ga__reader_next_float(&r, &c1, 0, plain);
    ga__reader_next_float(&r, &c2, GA_READ_NORMALIZE, forced);
    assert_true(plain[0] == 32767.0f && plain[1] == -32767.0f);
    assert_true(forced[0] == 1.0f && forced[1] == -1.0f && forced[3] == 16384.0f / 32767.0f);
    free(f);
}

/* Sparse indices out of order: the cursor reads safely and never goes back. */
static void test_cursor_unsorted_sparse(void** state) {
    (void)state;
    fixture* f = fixture_new();
    float base[4] = {0, 1, 2, 3};
    uint8_t indices[3] = {2, 0, 3};
    float values[3] = {20, 100, 30};
    int32_t bv = add_view(f, base, sizeof base, 0);
    int32_t iv = add_view(f, indices, sizeof indices, 0);
    int32_t vv = add_view(f, values, sizeof values, 0);
    ga_accessor* a = add_accessor(f, bv, 0, 4, GA_COMPONENT_FLOAT, GA_TYPE_SCALAR, 0);
    set_sparse(a, 3, iv, GA_COMPONENT_UNSIGNED_BYTE, vv);
    ga_accessor_reader r;
    assert_int_equal(ga__reader_init(&r, &f->doc, a), GA_SUCCESS);
    assert_null(ga__reader_float_base(&r)); /* sparse: must be decoded */
    ga_reader_cursor cursor = {0, 0};
    float got[4];
    for (int e = 0; e < 4; e++) ga__reader_next_float(&r, &cursor, 0, &got[e]);
    assert_true(got[0] == 0.0f && got[1] == 1.0f && got[2] == 20.0f && got[3] == 30.0f);
    free(f);
}

/* What init refuses, with the range and stride rules in one place. */
static void test_refusals(void** state) {
    (void)state;
    uint8_t data[64] = {0};
    ga_accessor_reader r;

    fixture* f = fixture_new();
    add_view(f, data, 24, 8); /* stride 8 < VEC3 float (12) */
    ga_accessor* a = add_accessor(f, 0, 0, 2, GA_COMPONENT_FLOAT, GA_TYPE_VEC3, 0);
    assert_int_equal(ga__reader_init(&r, &f->doc, a), GA_ERROR_INVALID_DATA);
    f->views[0].byte_stride = 12;
    assert_int_equal(ga__reader_init(&r, &f->doc, a), GA_SUCCESS);
    a->count = 3; /* 36 bytes > 24 */
    assert_int_equal(ga__reader_init(&r, &f->doc, a), GA_ERROR_INVALID_DATA);
    a->count = 2;
    a->byte_offset = UINT64_MAX - 4; /* offset + length overflows */
    assert_int_equal(ga__reader_init(&r, &f->doc, a), GA_ERROR_INVALID_DATA);
    a->byte_offset = 0;
    f->views[0].data = NULL; /* buffer not loaded */
    assert_int_equal(ga__reader_init(&r, &f->doc, a), GA_ERROR_INVALID_DATA);
    assert_null(ga__reader_base(&f->doc, a, NULL));
    f->views[0].data = f->bytes[0];
    a->buffer_view = 5; /* no such view */
    assert_int_equal(ga__reader_init(&r, &f->doc, a), GA_ERROR_INVALID_DATA);
    a->buffer_view = 0;
    a->type = GA_TYPE_NONE;
    assert_int_equal(ga__reader_init(&r, &f->doc, a), GA_ERROR_INVALID_DATA);
    free(f);

    f = fixture_new();
    add_view(f, data, 16, 0);
    add_view(f, data, 16, 0);
    a = add_accessor(f, -1, 0, 2, GA_COMPONENT_FLOAT, GA_TYPE_SCALAR, 0);
    set_sparse(a, 3, 0, GA_COMPONENT_UNSIGNED_BYTE, 1); /* more overrides than elements */
    assert_int_equal(ga__reader_init(&r, &f->doc, a), GA_ERROR_INVALID_DATA);
    set_sparse(a, 2, 0, GA_COMPONENT_BYTE, 1); /* not an index type */
    assert_int_equal(ga__reader_init(&r, &f->doc, a), GA_ERROR_INVALID_DATA);
    set_sparse(a, 2, 0, GA_COMPONENT_UNSIGNED_INT, 1);
    assert_int_equal(ga__reader_init(&r, &f->doc, a), GA_SUCCESS);
    f->views[1].byte_length = 7; /* values need 8 bytes */
    assert_int_equal(ga__reader_init(&r, &f->doc, a), GA_ERROR_INVALID_DATA);
    free(f);

    /* the view range check itself */
    f = fixture_new();
    add_view(f, data, 16, 0);
    assert_ptr_equal(ga__view_range(&f->doc, 0, 16, 0), f->bytes[0] + 16);
    assert_ptr_equal(ga__view_range(&f->doc, 0, 4, 12), f->bytes[0] + 4);
    assert_null(ga__view_range(&f->doc, 0, 4, 13));
    assert_null(ga__view_range(&f->doc, 0, UINT64_MAX, 2));
    assert_null(ga__view_range(&f->doc, -1, 0, 0));
    assert_null(ga__view_range(&f->doc, 1, 0, 0));
    free(f);
}

/* A sparse index >= count is refused by the bulk read (init only bounds the arrays). */
static void test_unpack_sparse_index_out_of_range(void** state) {
    (void)state;
    fixture* f = fixture_new();
    uint8_t indices[1] = {2};
    float values[1] = {5};
    int32_t iv = add_view(f, indices, 1, 0);
    int32_t vv = add_view(f, values, 4, 0);
    ga_accessor* a = add_accessor(f, -1, 0, 2, GA_COMPONENT_FLOAT, GA_TYPE_SCALAR, 0);
    set_sparse(a, 1, iv, GA_COMPONENT_UNSIGNED_BYTE, vv);
    ga_accessor_reader r;
    assert_int_equal(ga__reader_init(&r, &f->doc, a), GA_SUCCESS);
    float out[2];
    assert_int_equal(ga__reader_unpack(&r, out), GA_ERROR_INVALID_DATA);
    float one = -1.0f;
    ga__reader_read(&r, 1, &one);
    assert_true(one == 0.0f);
    free(f);
}

/* ---- the validator's data checks use the same reader ---------------------------------------- */

/* Times 0, 1 and a rotation output of two VEC4 floats of length 2 (not unit). */
static char* rotation_document(uint32_t output_stride, const char* output_sparse) {
    float data[2 + 8 + 2] = {0, 1, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0};
    char* uri = ts_data_uri(data, sizeof data);
    char stride[32] = "";
    if (output_stride) snprintf(stride, sizeof stride, ",\"byteStride\":%u", output_stride);
    char* json = ts_format(
        "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"uri\":\"%s\",\"byteLength\":48}],"
        "\"bufferViews\":[{\"buffer\":0,\"byteLength\":8},{\"buffer\":0,\"byteOffset\":8,\"byteLength\":32%s},"
        "{\"buffer\":0,\"byteOffset\":40,\"byteLength\":8},{\"buffer\":0,\"byteLength\":48}],"
        "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":2,\"type\":\"SCALAR\",\"min\":[0],"
        "\"max\":[1]},{\"bufferView\":1,\"componentType\":5126,\"count\":2,\"type\":\"VEC4\"%s}],"
        "\"nodes\":[{}],\"scenes\":[{\"nodes\":[0]}],\"scene\":0,"
        "\"animations\":[{\"samplers\":[{\"input\":0,\"output\":1}],"
        "\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"rotation\"}}]}]}",
        uri, stride, output_sparse);
    free(uri);
    return json;
}

static int count_code(const ts_diags* d, const char* code) {
    int n = 0;
    for (size_t i = 0; i < d->count && i < 256; i++) n += strcmp(d->items[i].code, code) == 0;
    return n;
}

static const char* const NON_UNIT = "ACCESSOR_ANIMATION_SAMPLER_OUTPUT_NON_NORMALIZED_QUATERNION";

static void test_validator_reads_rotations(void** state) {
    (void)state;
    ts_diags* d = calloc(1, sizeof *d);
    ga_document* doc = NULL;
    char* json = rotation_document(0, "");
    ts_load_json(json, d, &doc);
    assert_int_equal(count_code(d, NON_UNIT), 2); /* control: both keys have length 2 */
    ga_document_free(doc);
    free(json);
    free(d);
}

/* A stride smaller than an element: ACCESSOR_SMALL_BYTESTRIDE, and no data checks on it (the
 * Khronos validator's getElements yields nothing when byteStride < elementLength). */
static void test_validator_skips_small_stride(void** state) {
    (void)state;
    ts_diags* d = calloc(1, sizeof *d);
    ga_document* doc = NULL;
    char* json = rotation_document(8, "");
    assert_int_not_equal(ts_load_json(json, d, &doc), GA_SUCCESS);
    assert_true(ts_has_at(d, "ACCESSOR_SMALL_BYTESTRIDE", "/accessors/1"));
    assert_int_equal(count_code(d, NON_UNIT), 0);
    ga_document_free(doc);
    free(json);
    free(d);
}

/* More sparse overrides than elements: ACCESSOR_SPARSE_COUNT_OUT_OF_RANGE and no data checks
 * (getElements returns when sparse.count > count). */
static void test_validator_skips_sparse_overflow(void** state) {
    (void)state;
    ts_diags* d = calloc(1, sizeof *d);
    ga_document* doc = NULL;
    char* json = rotation_document(0, ",\"sparse\":{\"count\":3,\"indices\":{\"bufferView\":2,"
                                      "\"componentType\":5121},\"values\":{\"bufferView\":3}}");
    assert_int_not_equal(ts_load_json(json, d, &doc), GA_SUCCESS);
    assert_true(ts_has(d, "ACCESSOR_SPARSE_COUNT_OUT_OF_RANGE"));
    assert_int_equal(count_code(d, NON_UNIT), 0);
    ga_document_free(doc);
    free(json);
    free(d);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_strided_float_vectors),
        cmocka_unit_test(test_padded_matrix_columns),
        cmocka_unit_test(test_sparse_every_index_size),
        cmocka_unit_test(test_double_decoding),
        cmocka_unit_test(test_forced_normalization),
        cmocka_unit_test(test_cursor_unsorted_sparse),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_unpack_sparse_index_out_of_range),
        cmocka_unit_test(test_validator_reads_rotations),
        cmocka_unit_test(test_validator_skips_small_stride),
        cmocka_unit_test(test_validator_skips_sparse_overflow),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
