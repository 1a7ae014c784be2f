/* Accessor decoding, reading, unpacking and the accessor validation pass, on hand-built documents. */
#include "test_support.h"

#include "core/internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- a hand-built document ------------------------------------------------------------------ */

typedef struct fixture {
    ga_document doc;
    ga_buffer_view views[4];
    ga_accessor accessors[6];
    ts_diags diags;
    ga_diag_sink sink;
} fixture;

static fixture* fixture_new(void) {
    fixture* f = calloc(1, sizeof *f);
    assert_non_null(f);
    f->doc.buffer_views = f->views;
    f->doc.accessors = f->accessors;
    f->doc.node_order = NULL;
    ga__sink_init(&f->sink, ts_collect, &f->diags, 0);
    return f;
}

static ga_buffer_view* add_view(fixture* f, const void* data, uint64_t length, uint32_t stride) {
    ga_buffer_view* v = &f->views[f->doc.buffer_view_count++];
    v->buffer = 0;
    v->byte_length = length;
    v->byte_stride = stride;
    v->data = (const uint8_t*)data;
    return v;
}

static ga_accessor* add_accessor(fixture* f, int32_t view, uint64_t offset, uint32_t count, ga_component_type ct,
                                 ga_accessor_type type) {
    ga_accessor* a = &f->accessors[f->doc.accessor_count++];
    a->buffer_view = view;
    a->byte_offset = offset;
    a->count = count;
    a->component_type = ct;
    a->type = type;
    a->sparse.indices_buffer_view = -1;
    a->sparse.values_buffer_view = -1;
    return a;
}

static void set_sparse(ga_accessor* a, uint32_t count, int32_t indices_view, uint64_t indices_offset,
                       ga_component_type indices_type, int32_t values_view, uint64_t values_offset) {
    a->sparse.count = count;
    a->sparse.indices_buffer_view = indices_view;
    a->sparse.indices_byte_offset = indices_offset;
    a->sparse.indices_component_type = indices_type;
    a->sparse.values_buffer_view = values_view;
    a->sparse.values_byte_offset = values_offset;
}

static ga_result check(fixture* f) {
    memset(&f->diags, 0, sizeof f->diags);
    ga__sink_init(&f->sink, ts_collect, &f->diags, 0);
    return ga__check_accessors(&f->doc, &f->sink);
}

static void expect_at(const fixture* f, const char* code, const char* pointer) {
    if (!ts_has_at(&f->diags, code, pointer)) {
        ts_print(&f->diags);
        fail_msg("missing %s at %s", code, pointer);
    }
}

static void put_f32(uint8_t* p, float v) { memcpy(p, &v, 4); } /* tests run on little-endian hosts */

/* ---- metadata ------------------------------------------------------------------------------- */

static void test_names_and_sizes(void** state) {
    (void)state;
    assert_int_equal(ga_accessor_components(GA_TYPE_SCALAR), 1);
    assert_int_equal(ga_accessor_components(GA_TYPE_VEC3), 3);
    assert_int_equal(ga_accessor_components(GA_TYPE_MAT2), 4);
    assert_int_equal(ga_accessor_components(GA_TYPE_MAT3), 9);
    assert_int_equal(ga_accessor_components(GA_TYPE_MAT4), 16);
    assert_int_equal(ga_accessor_components(GA_TYPE_NONE), 0);
    assert_int_equal(ga_component_size(GA_COMPONENT_BYTE), 1);
    assert_int_equal(ga_component_size(GA_COMPONENT_UNSIGNED_SHORT), 2);
    assert_int_equal(ga_component_size(GA_COMPONENT_UNSIGNED_INT), 4);
    assert_int_equal(ga_component_size(GA_COMPONENT_FLOAT), 4);
    assert_int_equal(ga_component_size(GA_COMPONENT_NONE), 0);
    assert_string_equal(ga_accessor_type_name(GA_TYPE_VEC4), "VEC4");
    assert_string_equal(ga_accessor_type_name((ga_accessor_type)99), "NONE");
    assert_string_equal(ga_component_type_name(GA_COMPONENT_UNSIGNED_BYTE), "UNSIGNED_BYTE");
    assert_string_equal(ga_component_type_name(GA_COMPONENT_FLOAT), "FLOAT");
    assert_string_equal(ga_path_name(GA_PATH_TRANSLATION), "translation");
    assert_string_equal(ga_path_name(GA_PATH_WEIGHTS), "weights");
    assert_string_equal(ga_path_name(GA_PATH_POINTER), "pointer");
    assert_string_equal(ga_path_name(GA_PATH_UNKNOWN), "unknown");
    assert_string_equal(ga_interpolation_name(GA_INTERPOLATION_CUBICSPLINE), "CUBICSPLINE");
    assert_string_equal(ga_interpolation_name(GA_INTERPOLATION_STEP), "STEP");
}

static void test_element_size_with_matrix_padding(void** state) {
    ga_accessor a;
    (void)state;
    memset(&a, 0, sizeof a);
    struct {
        ga_component_type ct;
        ga_accessor_type type;
        uint32_t size;
    } cases[] = {
        {GA_COMPONENT_BYTE, GA_TYPE_MAT2, 8},          {GA_COMPONENT_UNSIGNED_BYTE, GA_TYPE_MAT3, 12},
        {GA_COMPONENT_BYTE, GA_TYPE_MAT4, 16},         {GA_COMPONENT_SHORT, GA_TYPE_MAT2, 8},
        {GA_COMPONENT_SHORT, GA_TYPE_MAT3, 24},        {GA_COMPONENT_UNSIGNED_SHORT, GA_TYPE_MAT4, 32},
        {GA_COMPONENT_FLOAT, GA_TYPE_MAT3, 36},        {GA_COMPONENT_FLOAT, GA_TYPE_MAT4, 64},
        {GA_COMPONENT_UNSIGNED_BYTE, GA_TYPE_VEC3, 3}, {GA_COMPONENT_SHORT, GA_TYPE_VEC3, 6},
        {GA_COMPONENT_FLOAT, GA_TYPE_VEC4, 16},        {GA_COMPONENT_NONE, GA_TYPE_VEC4, 0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        a.component_type = cases[i].ct;
        a.type = cases[i].type;
        assert_int_equal(ga_accessor_element_size(&a), cases[i].size);
    }
}

/* ---- decoding ------------------------------------------------------------------------------- */

static void test_decode_normalized_table(void** state) {
    (void)state;
    int8_t b[] = {-128, -127, 0, 127, 64};
    assert_true(ga_decode_component(&b[0], GA_COMPONENT_BYTE, 1) == -1.0f);
    assert_true(ga_decode_component(&b[1], GA_COMPONENT_BYTE, 1) == -1.0f);
    assert_true(ga_decode_component(&b[2], GA_COMPONENT_BYTE, 1) == 0.0f);
    assert_true(ga_decode_component(&b[3], GA_COMPONENT_BYTE, 1) == 1.0f);
    assert_true(ga_decode_component(&b[4], GA_COMPONENT_BYTE, 1) == 64.0f / 127.0f);
    uint8_t ub[] = {0, 255, 51};
    assert_true(ga_decode_component(&ub[0], GA_COMPONENT_UNSIGNED_BYTE, 1) == 0.0f);
    assert_true(ga_decode_component(&ub[1], GA_COMPONENT_UNSIGNED_BYTE, 1) == 1.0f);
    assert_true(ga_decode_component(&ub[2], GA_COMPONENT_UNSIGNED_BYTE, 1) == 0.2f);
    uint8_t s_min[] = {0x00, 0x80}, s_min1[] = {0x01, 0x80}, s_max[] = {0xff, 0x7f}; /* little endian */
    assert_true(ga_decode_component(s_min, GA_COMPONENT_SHORT, 1) == -1.0f);
    assert_true(ga_decode_component(s_min1, GA_COMPONENT_SHORT, 1) == -1.0f);
    assert_true(ga_decode_component(s_max, GA_COMPONENT_SHORT, 1) == 1.0f);
    uint8_t us_max[] = {0xff, 0xff}, us_mid[] = {0x00, 0x80};
    assert_true(ga_decode_component(us_max, GA_COMPONENT_UNSIGNED_SHORT, 1) == 1.0f);
    assert_true(ga_decode_component(us_mid, GA_COMPONENT_UNSIGNED_SHORT, 1) == 32768.0f / 65535.0f);
}

static void test_decode_numeric(void** state) {
    (void)state;
    int8_t b = -128;
    uint8_t ub = 200;
    uint8_t s[] = {0x00, 0x80}, us[] = {0x34, 0x12}, u32[] = {0x00, 0x28, 0x6b, 0xee}; /* 4000000000 */
    uint8_t f[4];
    put_f32(f, -2.5f);
    assert_true(ga_decode_component(&b, GA_COMPONENT_BYTE, 0) == -128.0f);
    assert_true(ga_decode_component(&ub, GA_COMPONENT_UNSIGNED_BYTE, 0) == 200.0f);
    assert_true(ga_decode_component(s, GA_COMPONENT_SHORT, 0) == -32768.0f);
    assert_true(ga_decode_component(us, GA_COMPONENT_UNSIGNED_SHORT, 0) == 4660.0f);
    assert_true(ga_decode_component(u32, GA_COMPONENT_UNSIGNED_INT, 0) == 4000000000.0f);
    assert_true(ga_decode_component(u32, GA_COMPONENT_UNSIGNED_INT, 1) == 4000000000.0f);
    assert_true(ga_decode_component(f, GA_COMPONENT_FLOAT, 0) == -2.5f);
    assert_true(ga_decode_component(f, GA_COMPONENT_FLOAT, 1) == -2.5f);
    assert_true(ga_decode_component(f, GA_COMPONENT_NONE, 0) == 0.0f);
}

/* ---- reading and unpacking ------------------------------------------------------------------ */

static void test_unpack_float_vec3_tight(void** state) {
    (void)state;
    fixture* f = fixture_new();
    float data[6] = {1, 2, 3, 4, 5, 6};
    add_view(f, data, sizeof data, 0);
    add_accessor(f, 0, 0, 2, GA_COMPONENT_FLOAT, GA_TYPE_VEC3);
    float out[6];
    size_t n = 6;
    assert_int_equal(ga_accessor_unpack_floats(&f->doc, 0, out, &n), GA_SUCCESS);
    assert_int_equal(n, 6);
    assert_memory_equal(out, data, sizeof data);
    assert_int_equal(check(f), GA_SUCCESS);
    assert_int_equal(f->diags.count, 0);
    free(f);
}

static void test_unpack_strided_and_offset(void** state) {
    (void)state;
    fixture* f = fixture_new();
    uint8_t bytes[64];
    memset(bytes, 0xcd, sizeof bytes);
    for (int e = 0; e < 3; e++)
        for (int c = 0; c < 3; c++) put_f32(bytes + 4 + 16 * e + 4 * c, (float)(10 * e + c));
    add_view(f, bytes, sizeof bytes, 16);
    add_accessor(f, 0, 4, 3, GA_COMPONENT_FLOAT, GA_TYPE_VEC3);
    float out[9];
    size_t n = 9;
    assert_int_equal(ga_accessor_unpack_floats(&f->doc, 0, out, &n), GA_SUCCESS);
    for (int e = 0; e < 3; e++)
        for (int c = 0; c < 3; c++) assert_true(out[3 * e + c] == (float)(10 * e + c));
    float one[3];
    assert_int_equal(ga_accessor_read_float(&f->doc, 0, 2, one, 3), GA_SUCCESS);
    assert_true(one[0] == 20.0f && one[1] == 21.0f && one[2] == 22.0f);
    uint32_t stride = 0;
    assert_ptr_equal(ga__accessor_base(&f->doc, &f->accessors[0], &stride), bytes + 4);
    assert_int_equal(stride, 16);
    assert_int_equal(check(f), GA_SUCCESS);
    free(f);
}

static void test_unpack_every_component_type(void** state) {
    (void)state;
    fixture* f = fixture_new();
    int8_t i8[] = {-128, 127};
    uint8_t u8[] = {0, 255};
    int16_t i16[] = {-32768, 32767};
    uint16_t u16[] = {0, 65535};
    uint32_t u32[] = {7, 100000};
    add_view(f, i8, 2, 0);
    add_view(f, u8, 2, 0);
    add_view(f, i16, 4, 0);
    add_view(f, u16, 4, 0);
    add_accessor(f, 0, 0, 2, GA_COMPONENT_BYTE, GA_TYPE_SCALAR)->normalized = 1;
    add_accessor(f, 1, 0, 2, GA_COMPONENT_UNSIGNED_BYTE, GA_TYPE_SCALAR)->normalized = 1;
    add_accessor(f, 2, 0, 2, GA_COMPONENT_SHORT, GA_TYPE_SCALAR)->normalized = 1;
    add_accessor(f, 3, 0, 2, GA_COMPONENT_UNSIGNED_SHORT, GA_TYPE_SCALAR)->normalized = 1;
    add_accessor(f, 2, 0, 2, GA_COMPONENT_SHORT, GA_TYPE_SCALAR);
    float expected[5][2] = {{-1, 1}, {0, 1}, {-1, 1}, {0, 1}, {-32768, 32767}};
    for (uint32_t i = 0; i < 5; i++) {
        float out[2];
        size_t n = 2;
        assert_int_equal(ga_accessor_unpack_floats(&f->doc, i, out, &n), GA_SUCCESS);
        assert_true(out[0] == expected[i][0] && out[1] == expected[i][1]);
    }
    f->views[0].data = (const uint8_t*)u32; /* reuse view 0 for UNSIGNED_INT */
    f->views[0].byte_length = 8;
    f->accessors[0].component_type = GA_COMPONENT_UNSIGNED_INT;
    f->accessors[0].normalized = 0;
    float out[2];
    size_t n = 2;
    assert_int_equal(ga_accessor_unpack_floats(&f->doc, 0, out, &n), GA_SUCCESS);
    assert_true(out[0] == 7.0f && out[1] == 100000.0f);
    assert_int_equal(check(f), GA_SUCCESS);
    free(f);
}

static void test_unpack_matrix_padding(void** state) {
    (void)state;
    fixture* f = fixture_new();
    /* byte MAT2: 2 columns of 2 bytes, each padded to 4 */
    int8_t mat2[16] = {1, 2, 99, 99, 3, 4, 99, 99, 5, 6, 99, 99, 7, 8, 99, 99};
    /* short MAT3: 3 columns of 6 bytes, each padded to 8 */
    int16_t mat3[12] = {1, 2, 3, 99, 4, 5, 6, 99, 7, 8, 9, 99};
    add_view(f, mat2, sizeof mat2, 0);
    add_view(f, mat3, sizeof mat3, 0);
    add_accessor(f, 0, 0, 2, GA_COMPONENT_BYTE, GA_TYPE_MAT2);
    add_accessor(f, 1, 0, 1, GA_COMPONENT_SHORT, GA_TYPE_MAT3);
    float out[9];
    size_t n = 8;
    assert_int_equal(ga_accessor_unpack_floats(&f->doc, 0, out, &n), GA_SUCCESS);
    for (int i = 0; i < 8; i++) assert_true(out[i] == (float)(i + 1));
    n = 9;
    assert_int_equal(ga_accessor_unpack_floats(&f->doc, 1, out, &n), GA_SUCCESS);
    for (int i = 0; i < 9; i++) assert_true(out[i] == (float)(i + 1));
    /* the last element needs only 6 (MAT2 byte) / 22 (MAT3 short) bytes: still in bounds */
    f->views[0].byte_length = 14;
    f->views[1].byte_length = 22;
    assert_int_equal(check(f), GA_SUCCESS);
    assert_int_equal(ga_accessor_read_float(&f->doc, 0, 1, out, 4), GA_SUCCESS);
    assert_true(out[0] == 5.0f && out[3] == 8.0f);
    f->views[0].byte_length = 13;
    assert_int_equal(check(f), GA_ERROR_INVALID_GLTF);
    expect_at(f, "ACCESSOR_TOO_LONG", "/accessors/0");
    assert_int_equal(ga_accessor_read_float(&f->doc, 0, 1, out, 4), GA_ERROR_INVALID_DATA);
    free(f);
}

static void test_unpack_size_query_and_too_small(void** state) {
    (void)state;
    fixture* f = fixture_new();
    float data[8] = {0};
    add_view(f, data, sizeof data, 0);
    add_accessor(f, 0, 0, 2, GA_COMPONENT_FLOAT, GA_TYPE_VEC4);
    size_t n = 0;
    assert_int_equal(ga_accessor_unpack_floats(&f->doc, 0, NULL, &n), GA_SUCCESS);
    assert_int_equal(n, 8);
    float out[8];
    n = 7;
    assert_int_equal(ga_accessor_unpack_floats(&f->doc, 0, out, &n), GA_ERROR_BUFFER_TOO_SMALL);
    assert_int_equal(n, 8);
    assert_int_equal(ga_accessor_unpack_floats(&f->doc, 1, out, &n), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_accessor_unpack_floats(&f->doc, 0, out, NULL), GA_ERROR_INVALID_ARGUMENT);
    free(f);
}

static void test_read_float_arguments_and_unloaded(void** state) {
    (void)state;
    fixture* f = fixture_new();
    float data[3] = {1, 2, 3};
    add_view(f, data, sizeof data, 0);
    add_accessor(f, 0, 0, 1, GA_COMPONENT_FLOAT, GA_TYPE_VEC3);
    float out[3];
    assert_int_equal(ga_accessor_read_float(&f->doc, 0, 1, out, 3), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_accessor_read_float(&f->doc, 0, 0, out, 2), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga_accessor_read_float(&f->doc, 5, 0, out, 3), GA_ERROR_INVALID_ARGUMENT);
    f->views[0].data = NULL; /* buffer not loaded */
    assert_int_equal(ga_accessor_read_float(&f->doc, 0, 0, out, 3), GA_ERROR_INVALID_DATA);
    size_t n = 3;
    assert_int_equal(ga_accessor_unpack_floats(&f->doc, 0, out, &n), GA_ERROR_INVALID_DATA);
    assert_null(ga__accessor_base(&f->doc, &f->accessors[0], NULL));
    assert_int_equal(check(f), GA_SUCCESS); /* no data: structure only */
    free(f);
}

static void test_no_buffer_view_is_zeros(void** state) {
    (void)state;
    fixture* f = fixture_new();
    add_accessor(f, -1, 0, 3, GA_COMPONENT_FLOAT, GA_TYPE_VEC2);
    float out[6];
    memset(out, 0xff, sizeof out);
    size_t n = 6;
    assert_int_equal(ga_accessor_unpack_floats(&f->doc, 0, out, &n), GA_SUCCESS);
    for (int i = 0; i < 6; i++) assert_true(out[i] == 0.0f);
    assert_null(ga__accessor_base(&f->doc, &f->accessors[0], NULL));
    free(f);
}

/* The validator's get_elements_sparse.gltf data, inline. */
static void test_sparse_substitution(void** state) {
    (void)state;
    fixture* f = fixture_new();
    static const uint8_t b0[10] = {0, 0, 0, 62, 0, 0, 128, 68, 0, 1};
    static const uint8_t b1[16] = {112, 17, 1, 0, 0, 0, 0, 0, 49, 212, 0, 0, 133, 26, 0, 0};
    static const uint8_t b2[16] = {1, 0, 0, 0, 3, 0, 0, 0, 161, 134, 1, 0, 66, 13, 3, 0};
    add_view(f, b0, 10, 0);
    add_view(f, b1, 16, 0);
    add_view(f, b2, 16, 0);
    add_accessor(f, -1, 0, 2, GA_COMPONENT_FLOAT, GA_TYPE_SCALAR);
    set_sparse(add_accessor(f, -1, 0, 2, GA_COMPONENT_FLOAT, GA_TYPE_SCALAR), 2, 0, 8, GA_COMPONENT_UNSIGNED_BYTE, 0,
               0);
    set_sparse(add_accessor(f, 1, 0, 4, GA_COMPONENT_UNSIGNED_INT, GA_TYPE_SCALAR), 2, 2, 0, GA_COMPONENT_UNSIGNED_INT,
               2, 8);
    float out[4];
    size_t n = 2;
    assert_int_equal(ga_accessor_unpack_floats(&f->doc, 0, out, &n), GA_SUCCESS);
    assert_true(out[0] == 0.0f && out[1] == 0.0f);
    assert_int_equal(ga_accessor_unpack_floats(&f->doc, 1, out, &n), GA_SUCCESS);
    assert_true(out[0] == 0.125f && out[1] == 1024.0f);
    n = 4;
    assert_int_equal(ga_accessor_unpack_floats(&f->doc, 2, out, &n), GA_SUCCESS);
    assert_true(out[0] == 70000.0f && out[1] == 100001.0f && out[2] == 54321.0f && out[3] == 200002.0f);
    float one;
    assert_int_equal(ga_accessor_read_float(&f->doc, 2, 3, &one, 1), GA_SUCCESS);
    assert_true(one == 200002.0f);
    assert_int_equal(ga_accessor_read_float(&f->doc, 2, 2, &one, 1), GA_SUCCESS);
    assert_true(one == 54321.0f);
    assert_int_equal(ga_accessor_read_float(&f->doc, 1, 0, &one, 1), GA_SUCCESS);
    assert_true(one == 0.125f);
    assert_int_equal(check(f), GA_SUCCESS);
    assert_int_equal(f->diags.count, 0);
    free(f);
}

static void test_sparse_index_oob_never_written(void** state) {
    (void)state;
    fixture* f = fixture_new();
    uint8_t indices[2] = {1, 7};
    float values[2] = {10, 70};
    add_view(f, indices, 2, 0);
    add_view(f, values, sizeof values, 0);
    set_sparse(add_accessor(f, -1, 0, 4, GA_COMPONENT_FLOAT, GA_TYPE_SCALAR), 2, 0, 0, GA_COMPONENT_UNSIGNED_BYTE, 1,
               0);
    float out[8];
    for (int i = 0; i < 8; i++) out[i] = -5.0f; /* canaries after the 4 outputs */
    size_t n = 4;
    assert_int_equal(ga_accessor_unpack_floats(&f->doc, 0, out, &n), GA_ERROR_INVALID_DATA);
    for (int i = 4; i < 8; i++) assert_true(out[i] == -5.0f);
    assert_int_equal(check(f), GA_ERROR_INVALID_DATA);
    expect_at(f, "ACCESSOR_SPARSE_INDEX_OOB", "/accessors/0/sparse");
    free(f);
}

static void test_sparse_matrix_values_tightly_packed(void** state) {
    (void)state;
    fixture* f = fixture_new();
    int8_t base[8] = {1, 1, 0, 0, 1, 1, 0, 0}; /* one padded byte MAT2 element */
    uint8_t index = 0;
    int8_t values[4] = {5, 6, 7, 8}; /* sparse values: no column padding */
    add_view(f, base, sizeof base, 0);
    add_view(f, &index, 1, 0);
    add_view(f, values, sizeof values, 0);
    set_sparse(add_accessor(f, 0, 0, 1, GA_COMPONENT_BYTE, GA_TYPE_MAT2), 1, 1, 0, GA_COMPONENT_UNSIGNED_BYTE, 2, 0);
    float out[4];
    size_t n = 4;
    assert_int_equal(ga_accessor_unpack_floats(&f->doc, 0, out, &n), GA_SUCCESS);
    assert_true(out[0] == 5.0f && out[1] == 6.0f && out[2] == 7.0f && out[3] == 8.0f);
    assert_int_equal(check(f), GA_SUCCESS);
    free(f);
}

/* ---- validation: structure (the validator's accessor tests, inline) ------------------------ */

static void test_check_alignment_like_validator(void** state) {
    (void)state;
    fixture* f = fixture_new();
    ga_buffer_view* v = add_view(f, NULL, 16, 0);
    v->byte_offset = 2;
    add_accessor(f, 0, 1, 1, GA_COMPONENT_FLOAT, GA_TYPE_VEC3);
    add_accessor(f, 0, 4, 1, GA_COMPONENT_FLOAT, GA_TYPE_VEC3);
    add_accessor(f, 0, 32, 1, GA_COMPONENT_FLOAT, GA_TYPE_VEC3);
    add_accessor(f, 0, 0, 10, GA_COMPONENT_SHORT, GA_TYPE_VEC3);
    assert_int_equal(check(f), GA_ERROR_INVALID_GLTF);
    expect_at(f, "ACCESSOR_OFFSET_ALIGNMENT", "/accessors/0/byteOffset");
    expect_at(f, "ACCESSOR_TOTAL_OFFSET_ALIGNMENT", "/accessors/0");
    expect_at(f, "ACCESSOR_TOTAL_OFFSET_ALIGNMENT", "/accessors/1");
    expect_at(f, "ACCESSOR_TOTAL_OFFSET_ALIGNMENT", "/accessors/2");
    expect_at(f, "ACCESSOR_TOO_LONG", "/accessors/2/byteOffset");
    expect_at(f, "ACCESSOR_TOO_LONG", "/accessors/3");
    assert_int_equal(f->diags.count, 6);
    free(f);
}

static void test_check_matrix_alignment_like_validator(void** state) {
    (void)state;
    fixture* f = fixture_new();
    add_view(f, NULL, 14, 0);
    add_accessor(f, 0, 1, 2, GA_COMPONENT_BYTE, GA_TYPE_MAT2);
    add_accessor(f, 0, 2, 2, GA_COMPONENT_UNSIGNED_BYTE, GA_TYPE_MAT3);
    add_accessor(f, 0, 2, 2, GA_COMPONENT_SHORT, GA_TYPE_MAT3);
    add_accessor(f, 0, 2, 2, GA_COMPONENT_BYTE, GA_TYPE_MAT4);
    add_accessor(f, 0, 2, 2, GA_COMPONENT_UNSIGNED_SHORT, GA_TYPE_MAT4);
    assert_int_equal(check(f), GA_ERROR_INVALID_GLTF);
    ga_ptr p;
    for (unsigned i = 0; i < 5; i++) {
        ga__ptr_set(&p, "/accessors/%u/byteOffset", i);
        expect_at(f, "ACCESSOR_MATRIX_ALIGNMENT", p.text);
        ga__ptr_set(&p, "/accessors/%u", i);
        expect_at(f, "ACCESSOR_TOO_LONG", p.text);
    }
    assert_int_equal(f->diags.count, 10);
    /* the validator's lengths: 14, 23, 46, 32, 64 */
    assert_non_null(strstr(f->diags.items[1].message, "length: 14"));
    assert_non_null(strstr(f->diags.items[3].message, "length: 23"));
    assert_non_null(strstr(f->diags.items[5].message, "length: 46"));
    free(f);
}

static void test_check_small_stride_and_normalized(void** state) {
    (void)state;
    fixture* f = fixture_new();
    add_view(f, NULL, 16, 4);
    add_accessor(f, 0, 0, 1, GA_COMPONENT_FLOAT, GA_TYPE_VEC4);
    add_accessor(f, -1, 0, 1, GA_COMPONENT_FLOAT, GA_TYPE_SCALAR)->normalized = 1;
    add_accessor(f, -1, 0, 1, GA_COMPONENT_UNSIGNED_INT, GA_TYPE_SCALAR)->normalized = 1;
    add_accessor(f, -1, 0, 1, GA_COMPONENT_UNSIGNED_SHORT, GA_TYPE_SCALAR)->normalized = 1;
    assert_int_equal(check(f), GA_ERROR_INVALID_GLTF);
    expect_at(f, "ACCESSOR_SMALL_BYTESTRIDE", "/accessors/0");
    expect_at(f, "ACCESSOR_NORMALIZED_INVALID", "/accessors/1/normalized");
    expect_at(f, "ACCESSOR_NORMALIZED_INVALID", "/accessors/2/normalized");
    assert_int_equal(f->diags.count, 3);
    free(f);
}

static void test_check_sparse_count_and_stride_like_validator(void** state) {
    (void)state;
    fixture* f = fixture_new();
    uint8_t bytes[12] = {0};
    ga_buffer_view* v = add_view(f, bytes, 12, 4);
    v->byte_offset = 16;
    set_sparse(add_accessor(f, -1, 0, 1, GA_COMPONENT_FLOAT, GA_TYPE_SCALAR), 2, 0, 4, GA_COMPONENT_UNSIGNED_SHORT, 0,
               0);
    assert_int_equal(check(f), GA_ERROR_INVALID_GLTF);
    expect_at(f, "ACCESSOR_SPARSE_COUNT_OUT_OF_RANGE", "/accessors/0/sparse/count");
    expect_at(f, "BUFFER_VIEW_INVALID_BYTE_STRIDE", "/accessors/0/sparse/indices/bufferView");
    expect_at(f, "BUFFER_VIEW_INVALID_BYTE_STRIDE", "/accessors/0/sparse/values/bufferView");
    assert_int_equal(f->diags.count, 3);
    float out[1];
    size_t n = 1;
    assert_int_equal(ga_accessor_unpack_floats(&f->doc, 0, out, &n), GA_ERROR_INVALID_DATA);
    free(f);
}

static void test_check_sparse_regions_too_long(void** state) {
    (void)state;
    fixture* f = fixture_new();
    uint8_t bytes[8] = {0};
    add_view(f, bytes, 8, 0);
    set_sparse(add_accessor(f, -1, 0, 4, GA_COMPONENT_FLOAT, GA_TYPE_SCALAR), 3, 0, 4, GA_COMPONENT_UNSIGNED_SHORT, 0,
               0);
    set_sparse(add_accessor(f, -1, 0, 4, GA_COMPONENT_FLOAT, GA_TYPE_SCALAR), 1, 0, 12, GA_COMPONENT_UNSIGNED_BYTE, 0,
               1);
    assert_int_equal(check(f), GA_ERROR_INVALID_GLTF);
    expect_at(f, "ACCESSOR_TOO_LONG", "/accessors/0/sparse/indices"); /* 4 + 6 > 8 */
    expect_at(f, "ACCESSOR_TOO_LONG", "/accessors/0/sparse/values");  /* 12 > 8 */
    expect_at(f, "ACCESSOR_TOO_LONG", "/accessors/1/sparse/indices/byteOffset");
    expect_at(f, "ACCESSOR_OFFSET_ALIGNMENT", "/accessors/1/sparse/values/byteOffset");
    expect_at(f, "ACCESSOR_TOTAL_OFFSET_ALIGNMENT", "/accessors/1/sparse/values");
    free(f);
}

static void test_check_overflow(void** state) {
    (void)state;
    fixture* f = fixture_new();
    add_view(f, NULL, 1024, 252);
    ga_buffer_view* huge = add_view(f, NULL, UINT64_MAX - 7, 252);
    add_accessor(f, 0, 0, 1u << 31, GA_COMPONENT_FLOAT, GA_TYPE_VEC4);
    add_accessor(f, 1, UINT64_MAX - 15, 1u << 31, GA_COMPONENT_FLOAT, GA_TYPE_VEC4); /* offset + length wraps */
    add_accessor(f, 0, UINT64_MAX - 3, 1, GA_COMPONENT_FLOAT, GA_TYPE_SCALAR);
    add_accessor(f, 1, 0, UINT32_MAX, GA_COMPONENT_FLOAT, GA_TYPE_MAT4); /* fits: 252 * (2^32 - 2) + 64 */
    (void)huge;
    assert_int_equal(check(f), GA_ERROR_INVALID_GLTF);
    expect_at(f, "ACCESSOR_TOO_LONG", "/accessors/0");
    expect_at(f, "ACCESSOR_TOO_LONG", "/accessors/1");
    expect_at(f, "ACCESSOR_TOO_LONG", "/accessors/2/byteOffset");
    for (size_t i = 0; i < f->diags.count; i++) assert_string_not_equal(f->diags.items[i].pointer, "/accessors/3");
    assert_int_equal(f->diags.count, 3);
    free(f);
}

/* ---- validation: data ----------------------------------------------------------------------- */

static void test_check_sparse_indices_order(void** state) {
    (void)state;
    fixture* f = fixture_new();
    uint8_t indices[3] = {2, 2, 9};
    float values[3] = {1, 2, 3};
    add_view(f, indices, 3, 0);
    add_view(f, values, sizeof values, 0);
    set_sparse(add_accessor(f, -1, 0, 5, GA_COMPONENT_FLOAT, GA_TYPE_SCALAR), 3, 0, 0, GA_COMPONENT_UNSIGNED_BYTE, 1,
               0);
    assert_int_equal(check(f), GA_ERROR_INVALID_DATA);
    expect_at(f, "ACCESSOR_SPARSE_INDICES_NON_INCREASING", "/accessors/0/sparse");
    expect_at(f, "ACCESSOR_SPARSE_INDEX_OOB", "/accessors/0/sparse");
    assert_int_equal(f->diags.count, 2);
    free(f);
}

static void test_check_invalid_float(void** state) {
    (void)state;
    fixture* f = fixture_new();
    float data[4] = {-INFINITY, NAN, INFINITY, 1.0f};
    add_view(f, data, sizeof data, 0);
    add_accessor(f, 0, 0, 4, GA_COMPONENT_FLOAT, GA_TYPE_SCALAR);
    assert_int_equal(check(f), GA_ERROR_INVALID_DATA);
    assert_int_equal(f->diags.count, 3);
    for (size_t i = 0; i < 3; i++) {
        assert_string_equal(f->diags.items[i].code, "ACCESSOR_INVALID_FLOAT");
        assert_string_equal(f->diags.items[i].pointer, "/accessors/0");
    }
    assert_non_null(strstr(f->diags.items[0].message, "index 0 is -Infinity"));
    assert_non_null(strstr(f->diags.items[1].message, "index 1 is NaN"));
    assert_non_null(strstr(f->diags.items[2].message, "index 2 is Infinity"));
    free(f);
}

static void set_bounds(ga_accessor* a, const double* min, const double* max, uint32_t n) {
    a->has_min = a->has_max = 1;
    for (uint32_t i = 0; i < n; i++) a->min[i] = min[i], a->max[i] = max[i];
}

static void expect_bounds_reports(const fixture* f) {
    ga_ptr p;
    for (unsigned c = 0; c < 3; c++) {
        ga__ptr_set(&p, "/accessors/0/min/%u", c);
        expect_at(f, "ACCESSOR_MIN_MISMATCH", p.text);
        expect_at(f, "ACCESSOR_ELEMENT_OUT_OF_MIN_BOUND", p.text);
        ga__ptr_set(&p, "/accessors/0/max/%u", c);
        expect_at(f, "ACCESSOR_MAX_MISMATCH", p.text);
        expect_at(f, "ACCESSOR_ELEMENT_OUT_OF_MAX_BOUND", p.text);
    }
    assert_int_equal(f->diags.count, 12);
    /* validator order: every min component, then every max component */
    assert_string_equal(f->diags.items[0].pointer, "/accessors/0/min/0");
    assert_string_equal(f->diags.items[6].pointer, "/accessors/0/max/0");
}

/* out_of_range_elements_float.gltf / _sint8.gltf, inline. */
static void test_check_min_max_mismatch(void** state) {
    (void)state;
    fixture* f = fixture_new();
    float data[6] = {-1, -2, -3, 2, 3, 4};
    const double min[3] = {0, 0, 0}, max[3] = {1, 1, 1};
    add_view(f, data, sizeof data, 0);
    set_bounds(add_accessor(f, 0, 0, 2, GA_COMPONENT_FLOAT, GA_TYPE_VEC3), min, max, 3);
    assert_int_equal(check(f), GA_ERROR_INVALID_DATA);
    expect_bounds_reports(f);

    static const uint8_t sint8[6] = {0xff, 0xfe, 0xfd, 0x02, 0x03, 0x04};
    f->views[0].data = sint8;
    f->views[0].byte_length = 6;
    f->accessors[0].component_type = GA_COMPONENT_BYTE;
    f->accessors[0].normalized = 1; /* compared as raw integers all the same */
    assert_int_equal(check(f), GA_ERROR_INVALID_DATA);
    expect_bounds_reports(f);
    free(f);
}

static void test_check_min_max_exact(void** state) {
    (void)state;
    fixture* f = fixture_new();
    float data[4] = {0.1f, 0.7f, -0.3f, 0.25f};
    const double min[2] = {-0.3, 0.25}, max[2] = {0.1, 0.7}; /* float32-rounded on comparison */
    add_view(f, data, sizeof data, 0);
    set_bounds(add_accessor(f, 0, 0, 2, GA_COMPONENT_FLOAT, GA_TYPE_VEC2), min, max, 2);
    int8_t bytes[2] = {-128, 127};
    const double bmin[1] = {-128}, bmax[1] = {127};
    add_view(f, bytes, 2, 0);
    ga_accessor* a = add_accessor(f, 1, 0, 2, GA_COMPONENT_BYTE, GA_TYPE_SCALAR);
    a->normalized = 1;
    set_bounds(a, bmin, bmax, 1);
    assert_int_equal(check(f), GA_SUCCESS);
    assert_int_equal(f->diags.count, 0);
    free(f);
}

static void test_check_min_max_with_sparse(void** state) {
    (void)state;
    fixture* f = fixture_new();
    float base[3] = {1, 2, 3};
    uint16_t index = 1;
    float value = 50;
    const double min[1] = {1}, max[1] = {3}; /* the sparse value 50 makes max wrong */
    add_view(f, base, sizeof base, 0);
    add_view(f, &index, 2, 0);
    add_view(f, &value, 4, 0);
    ga_accessor* a = add_accessor(f, 0, 0, 3, GA_COMPONENT_FLOAT, GA_TYPE_SCALAR);
    set_sparse(a, 1, 1, 0, GA_COMPONENT_UNSIGNED_SHORT, 2, 0);
    set_bounds(a, min, max, 1);
    assert_int_equal(check(f), GA_ERROR_INVALID_DATA);
    expect_at(f, "ACCESSOR_MAX_MISMATCH", "/accessors/0/max/0");
    expect_at(f, "ACCESSOR_ELEMENT_OUT_OF_MAX_BOUND", "/accessors/0/max/0");
    assert_int_equal(f->diags.count, 2);
    free(f);
}

/* ---- the float scan: every path, every position and lane ----------------------------------- */

#include "model/accessor_reader.h"

static const uint32_t scan_components[] = {1, 2, 3, 4, 9, 16};

/* Up to 104 floats: past three blocks of the widest path (32 floats) plus a tail, for every count. */
#define SCAN_FLOATS 104

/* Deterministic finite values with a per-component spread, so min and max sit at varied positions. */
static float scan_value(uint32_t flat) {
    uint32_t h = flat * 2654435761u;
    return (float)((int32_t)(h >> 8) % 2001 - 1000) * 0.125f;
}

static uint32_t scan_count_for(uint32_t components) { return SCAN_FLOATS / components; }

/* Each path's verdict on NaN, +Inf and -Inf at every flat position (every element and lane), with
 * and without bounds, tightly packed and strided; and on clean data the min/max of a naive loop. */
static void test_float_scan_every_position_every_path(void** state) {
    (void)state;
    static const float bad[3] = {NAN, INFINITY, -INFINITY};
    const int best = ga__float_scan_best();
    float data[SCAN_FLOATS + 2 * SCAN_FLOATS];
    unsigned verdicts = 0;
    printf("float scan: best path %d\n", best);
    for (size_t ci = 0; ci < sizeof scan_components / sizeof scan_components[0]; ci++) {
        const uint32_t c = scan_components[ci];
        for (uint32_t count = 1; count <= scan_count_for(c); count++) {
            for (uint32_t padding = 0; padding <= 2; padding += 2) { /* 0: packed; 2 floats: strided */
                const uint32_t stride = (c + padding) * 4u;
                float expect_lo[16], expect_hi[16];
                for (uint32_t e = 0; e < count; e++)
                    for (uint32_t j = 0; j < c + padding; j++) data[e * (c + padding) + j] = scan_value(e * c + j);
                for (uint32_t j = 0; j < c; j++) {
                    expect_lo[j] = expect_hi[j] = data[j];
                    for (uint32_t e = 1; e < count; e++) {
                        float v = data[e * (c + padding) + j];
                        if (v < expect_lo[j]) expect_lo[j] = v;
                        if (v > expect_hi[j]) expect_hi[j] = v;
                    }
                }
                for (int simd = GA__SCAN_SCALAR_PATH; simd <= best; simd++) {
                    float lo[16], hi[16];
                    assert_true(ga__float_scan_using((const uint8_t*)data, count, stride, c, false, lo, hi, simd));
                    assert_true(ga__float_scan_using((const uint8_t*)data, count, stride, c, true, lo, hi, simd));
                    for (uint32_t j = 0; j < c; j++) {
                        if (lo[j] != expect_lo[j] || hi[j] != expect_hi[j])
                            fail_msg("path %d, %u components, count %u, stride %u: component %u min/max %g %g, "
                                     "expected %g %g",
                                     simd, c, count, stride, j, (double)lo[j], (double)hi[j], (double)expect_lo[j],
                                     (double)expect_hi[j]);
                    }
                }
                for (uint32_t e = 0; e < count; e++) {
                    for (uint32_t j = 0; j < c; j++) {
                        float* slot = &data[e * (c + padding) + j];
                        const float saved = *slot;
                        for (int k = 0; k < 3; k++) {
                            *slot = bad[k];
                            for (int simd = GA__SCAN_SCALAR_PATH; simd <= best; simd++) {
                                for (int bounds = 0; bounds <= 1; bounds++) {
                                    float lo[16], hi[16];
                                    if (ga__float_scan_using((const uint8_t*)data, count, stride, c, bounds != 0, lo,
                                                             hi, simd))
                                        fail_msg("path %d missed %g at element %u lane %u (%u components, count %u, "
                                                 "stride %u, bounds %d)",
                                                 simd, (double)bad[k], e, j, c, count, stride, bounds);
                                    verdicts++;
                                }
                            }
                        }
                        *slot = saved;
                    }
                }
                /* the padding between strided elements is never read */
                if (padding) {
                    for (uint32_t e = 0; e < count; e++) data[e * (c + padding) + c] = NAN;
                    for (int simd = GA__SCAN_SCALAR_PATH; simd <= best; simd++) {
                        float lo[16], hi[16];
                        assert_true(ga__float_scan_using((const uint8_t*)data, count, stride, c, true, lo, hi, simd));
                    }
                }
            }
        }
    }
    printf("float scan: %u non-finite verdicts\n", verdicts);
}

/* Only the used items: the whole struct is 150 KB and this runs tens of thousands of times. */
static void copy_diags(ts_diags* to, const ts_diags* from) {
    to->count = from->count;
    to->errors = from->errors;
    memcpy(to->items, from->items, from->count * sizeof from->items[0]);
}

static void reset_diags(fixture* f) {
    f->diags.count = 0;
    f->diags.errors = 0;
    ga__sink_init(&f->sink, ts_collect, &f->diags, 0);
}

static void expect_same_diags(const ts_diags* expected, const ts_diags* actual, int simd, const char* what) {
    if (actual->count != expected->count) {
        ts_print(expected);
        ts_print(actual);
        fail_msg("%s: path %d gives %zu diagnostics, the scalar path %zu", what, simd, actual->count, expected->count);
    }
    for (size_t i = 0; i < expected->count; i++) {
        if (strcmp(expected->items[i].code, actual->items[i].code) != 0 ||
            strcmp(expected->items[i].pointer, actual->items[i].pointer) != 0 ||
            strcmp(expected->items[i].message, actual->items[i].message) != 0)
            fail_msg("%s: path %d, diagnostic %zu: %s %s \"%s\", scalar: %s %s \"%s\"", what, simd, i,
                     actual->items[i].code, actual->items[i].pointer, actual->items[i].message, expected->items[i].code,
                     expected->items[i].pointer, expected->items[i].message);
    }
}

/* Runs the check on every path: the same result and the same diagnostics as the scalar path,
 * which stay in f->diags. */
static ga_result check_every_path(fixture* f, ts_diags* scalar, const char* what) {
    const int best = ga__float_scan_best();
    ga_result expected;
    reset_diags(f);
    expected = ga__check_accessors_using(&f->doc, &f->sink, GA__SCAN_SCALAR_PATH);
    copy_diags(scalar, &f->diags);
    for (int simd = GA__SCAN_SSE2_PATH; simd <= best; simd++) {
        reset_diags(f);
        assert_int_equal(ga__check_accessors_using(&f->doc, &f->sink, simd), expected);
        expect_same_diags(scalar, &f->diags, simd, what);
    }
    return expected;
}

/* Through the whole check, on every path: clean float data with exact bounds passes; a NaN/Inf at
 * any position is reported at its flat index; a value past the declared max (min) at any position
 * is a MAX (MIN) mismatch of its component, plus one out-of-bound element. */
static void test_check_float_every_position_every_path(void** state) {
    (void)state;
    static const float bad[3] = {NAN, INFINITY, -INFINITY};
    static const char* const bad_names[3] = {"NaN", "Infinity", "-Infinity"};
    static const ga_accessor_type types[] = {GA_TYPE_SCALAR, GA_TYPE_VEC2, GA_TYPE_VEC3,
                                             GA_TYPE_VEC4,   GA_TYPE_MAT3, GA_TYPE_MAT4};
    static float data[SCAN_FLOATS];
    fixture* f = fixture_new();
    ts_diags* scalar = malloc(sizeof *scalar);
    assert_non_null(scalar);
    for (size_t ti = 0; ti < sizeof types / sizeof types[0]; ti++) {
        const uint32_t c = ga_accessor_components(types[ti]);
        for (uint32_t count = 1; count <= scan_count_for(c); count += (count < 12 ? 1 : 5)) {
            const uint32_t n = count * c;
            double min[16], max[16];
            char message[128];
            ga_ptr p;
            f->doc.buffer_view_count = 0;
            f->doc.accessor_count = 0;
            add_view(f, data, (uint64_t)n * 4u, 0);
            ga_accessor* a = add_accessor(f, 0, 0, count, GA_COMPONENT_FLOAT, types[ti]);
            for (uint32_t i = 0; i < n; i++) data[i] = scan_value(i);
            for (uint32_t j = 0; j < c; j++) {
                min[j] = max[j] = data[j];
                for (uint32_t e = 1; e < count; e++) {
                    if (data[e * c + j] < min[j]) min[j] = data[e * c + j];
                    if (data[e * c + j] > max[j]) max[j] = data[e * c + j];
                }
            }
            for (int bounded = 0; bounded <= 1; bounded++) {
                a->has_min = a->has_max = 0;
                if (bounded) set_bounds(a, min, max, c);
                assert_int_equal(check_every_path(f, scalar, "clean"), GA_SUCCESS);
                assert_int_equal(f->diags.count, 0);
                for (uint32_t i = 0; i < n; i++) {
                    const float saved = data[i];
                    for (int k = 0; k < 3; k++) {
                        data[i] = bad[k];
                        assert_int_equal(check_every_path(f, scalar, "non-finite"), GA_ERROR_INVALID_DATA);
                        assert_true(ts_has_at(&f->diags, "ACCESSOR_INVALID_FLOAT", "/accessors/0"));
                        snprintf(message, sizeof message, "index %u is %s.", i, bad_names[k]);
                        assert_non_null(strstr(f->diags.items[0].message, message));
                    }
                    data[i] = saved;
                }
            }
            /* bounds: one value past max (min) at every position */
            for (uint32_t i = 0; i < n; i++) {
                const float saved = data[i];
                data[i] = (float)max[i % c] + 1.0f;
                assert_int_equal(check_every_path(f, scalar, "above max"), GA_ERROR_INVALID_DATA);
                ga__ptr_set(&p, "/accessors/0/max/%u", i % c);
                expect_at(f, "ACCESSOR_MAX_MISMATCH", p.text);
                expect_at(f, "ACCESSOR_ELEMENT_OUT_OF_MAX_BOUND", p.text);
                assert_non_null(strstr(f->diags.items[f->diags.count - 1].message, "contains 1 element(s)"));
                data[i] = (float)min[i % c] - 1.0f;
                assert_int_equal(check_every_path(f, scalar, "below min"), GA_ERROR_INVALID_DATA);
                ga__ptr_set(&p, "/accessors/0/min/%u", i % c);
                expect_at(f, "ACCESSOR_MIN_MISMATCH", p.text);
                expect_at(f, "ACCESSOR_ELEMENT_OUT_OF_MIN_BOUND", p.text);
                data[i] = saved;
                if (i >= c) continue; /* the declared side: once per component */
                /* a declared bound that the data never reaches: a mismatch without out-of-bound */
                a->max[i] = max[i] + 0.5;
                assert_int_equal(check_every_path(f, scalar, "loose max"), GA_ERROR_INVALID_DATA);
                assert_int_equal(f->diags.count, 1);
                assert_string_equal(f->diags.items[0].code, "ACCESSOR_MAX_MISMATCH");
                a->max[i] = max[i];
            }
        }
    }
    free(scalar);
    free(f);
}

/* The validator's float32 rounding of a declared bound: a double that rounds to the data's float
 * matches; the next float up does not. On every path. */
static void test_check_float_bounds_rounding_every_path(void** state) {
    (void)state;
    fixture* f = fixture_new();
    ts_diags* scalar = malloc(sizeof *scalar);
    float data[40];
    assert_non_null(scalar);
    for (uint32_t i = 0; i < 40; i++) data[i] = (float)(i % 7) / 10.0f; /* correctly rounded: 0.6f == (float)0.6 */
    add_view(f, data, sizeof data, 0);
    ga_accessor* a = add_accessor(f, 0, 0, 40, GA_COMPONENT_FLOAT, GA_TYPE_SCALAR);
    a->has_min = a->has_max = 1;
    a->min[0] = 0.0;
    a->max[0] = 0.6; /* not a float: matches once rounded to float32 */
    assert_int_equal(check_every_path(f, scalar, "rounded max"), GA_SUCCESS);
    a->max[0] = (double)nextafterf(0.6f, 1.0f);
    assert_int_equal(check_every_path(f, scalar, "next float"), GA_ERROR_INVALID_DATA);
    expect_at(f, "ACCESSOR_MAX_MISMATCH", "/accessors/0/max/0");
    assert_int_equal(f->diags.count, 1);
    free(scalar);
    free(f);
}

/* A big tightly packed float accessor unpacks fast (memcpy path) and checks in linear time. */
static void test_large_unpack(void** state) {
    (void)state;
    fixture* f = fixture_new();
    uint32_t count = 1u << 20;
    float* data = malloc((size_t)count * 4 * sizeof(float));
    float* out = malloc((size_t)count * 4 * sizeof(float));
    assert_non_null(data);
    assert_non_null(out);
    for (size_t i = 0; i < (size_t)count * 4; i++) data[i] = (float)i;
    add_view(f, data, (uint64_t)count * 16, 0);
    add_accessor(f, 0, 0, count, GA_COMPONENT_FLOAT, GA_TYPE_VEC4);
    size_t n = (size_t)count * 4;
    assert_int_equal(ga_accessor_unpack_floats(&f->doc, 0, out, &n), GA_SUCCESS);
    assert_memory_equal(out, data, n * sizeof(float));
    assert_int_equal(check(f), GA_SUCCESS);
    free(data);
    free(out);
    free(f);
}

/* The validator's input pre-check on every path: true exactly when a naive loop finds the times
 * non-negative and strictly increasing, for every length and with a flaw (equal, decreasing,
 * negative, NaN) at every position. */
static void test_increasing_precheck_every_position_every_path(void** state) {
    (void)state;
    const int best = ga__float_scan_best();
    enum { N = 40 };
    float times[N];
    static const float flaws[4] = {0.0f, -1.0f, NAN, -0.0f}; /* replaced value (0: equal to previous) */
    for (uint32_t count = 0; count <= N; count++) {
        for (uint32_t i = 0; i < count; i++) times[i] = 0.25f * (float)i;
        for (int simd = GA__SCAN_SCALAR_PATH; simd <= best; simd++)
            assert_true(ga__floats_increasing_using((const uint8_t*)times, count, simd));
        for (uint32_t at = 0; at < count; at++) {
            const float saved = times[at];
            for (int f = 0; f < 4; f++) {
                times[at] = f == 0 ? (at ? times[at - 1] : 0.0f) : flaws[f];
                bool expected = times[0] >= 0.0f;
                for (uint32_t i = 1; i < count; i++) expected = expected && times[i] > times[i - 1];
                for (int simd = GA__SCAN_SCALAR_PATH; simd <= best; simd++)
                    if (ga__floats_increasing_using((const uint8_t*)times, count, simd) != expected)
                        fail_msg("path %d, count %u, flaw %d at %u: expected %d", simd, count, f, at, expected);
            }
            times[at] = saved;
        }
    }
}

/* The validator's exact rule for a rotation key (double sum of squares, tolerance 0.00769). */
static bool exactly_unit(const float q[4]) {
    double sum = 0.0;
    for (int k = 0; k < 4; k++) sum += (double)q[k] * (double)q[k];
    return fabs(sqrt(sum) - 1.0) <= 0.00769;
}

/* The quaternion pre-check on every path: it stops at the first key that is not surely of unit
 * length, it never skips a key the exact rule rejects (keys scaled right around both edges of the
 * tolerance), and it stops at NaN and infinities; packed (16 bytes) and strided (48, CUBICSPLINE). */
static void test_quat_precheck_every_position_every_path(void** state) {
    (void)state;
    const int best = ga__float_scan_best();
    enum { N = 23 };
    float data[N * 12];
    const float unit[4] = {0.5f, -0.5f, 0.5f, 0.5f};
    unsigned skipped_near_edge = 0;
    for (uint32_t floats_per = 4; floats_per <= 12; floats_per += 8) {
        const uint64_t stride = floats_per * 4u;
        for (uint32_t count = 0; count <= N; count++) {
            for (uint32_t i = 0; i < count; i++) memcpy(&data[i * floats_per], unit, sizeof unit);
            for (int simd = GA__SCAN_SCALAR_PATH; simd <= best; simd++)
                assert_int_equal(ga__quat_unit_skip_using((const uint8_t*)data, 0, count, stride, simd), count);
            for (uint32_t at = 0; at < count; at++) {
                float* q = &data[at * floats_per];
                /* the fine sweep at the last position only (every lane of a vector is reached over the counts) */
                for (int s = -400; s <= 400 && at == count - 1; s++) {
                    /* lengths from 0.99 to 1.01 in steps of 2.5e-5, straddling 1 -+ 0.00769 */
                    const float scale = 1.0f + (float)s * 2.5e-5f;
                    for (int k = 0; k < 4; k++) q[k] = unit[k] * scale;
                    for (int simd = GA__SCAN_SCALAR_PATH; simd <= best; simd++) {
                        uint32_t first = simd == GA__SCAN_SCALAR_PATH ? 0 : at - at % 2; /* any start */
                        uint32_t stop = ga__quat_unit_skip_using((const uint8_t*)data, first, count, stride, simd);
                        if (stop != at && stop != count) fail_msg("path %d stopped at %u, flaw at %u", simd, stop, at);
                        if (stop == count) {
                            if (!exactly_unit(q)) fail_msg("path %d skipped a non-unit key (scale %.7g)", simd, scale);
                            if (s <= -300 || s >= 300) skipped_near_edge++;
                        }
                    }
                }
                const float bad[3] = {NAN, INFINITY, 2.0f};
                for (int b = 0; b < 3; b++) {
                    memcpy(q, unit, sizeof unit);
                    q[b + 1] = bad[b];
                    for (int simd = GA__SCAN_SCALAR_PATH; simd <= best; simd++)
                        assert_int_equal(ga__quat_unit_skip_using((const uint8_t*)data, 0, count, stride, simd), at);
                }
                memcpy(q, unit, sizeof unit);
            }
        }
    }
    assert_true(skipped_near_edge > 0); /* the band reaches close to the tolerance */
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_names_and_sizes),
        cmocka_unit_test(test_element_size_with_matrix_padding),
        cmocka_unit_test(test_decode_normalized_table),
        cmocka_unit_test(test_decode_numeric),
        cmocka_unit_test(test_unpack_float_vec3_tight),
        cmocka_unit_test(test_unpack_strided_and_offset),
        cmocka_unit_test(test_unpack_every_component_type),
        cmocka_unit_test(test_unpack_matrix_padding),
        cmocka_unit_test(test_unpack_size_query_and_too_small),
        cmocka_unit_test(test_read_float_arguments_and_unloaded),
        cmocka_unit_test(test_no_buffer_view_is_zeros),
        cmocka_unit_test(test_sparse_substitution),
        cmocka_unit_test(test_sparse_index_oob_never_written),
        cmocka_unit_test(test_sparse_matrix_values_tightly_packed),
        cmocka_unit_test(test_check_alignment_like_validator),
        cmocka_unit_test(test_check_matrix_alignment_like_validator),
        cmocka_unit_test(test_check_small_stride_and_normalized),
        cmocka_unit_test(test_check_sparse_count_and_stride_like_validator),
        cmocka_unit_test(test_check_sparse_regions_too_long),
        cmocka_unit_test(test_check_overflow),
        cmocka_unit_test(test_check_sparse_indices_order),
        cmocka_unit_test(test_check_invalid_float),
        cmocka_unit_test(test_check_min_max_mismatch),
        cmocka_unit_test(test_check_min_max_exact),
        cmocka_unit_test(test_check_min_max_with_sparse),
        cmocka_unit_test(test_float_scan_every_position_every_path),
        cmocka_unit_test(test_increasing_precheck_every_position_every_path),
        cmocka_unit_test(test_quat_precheck_every_position_every_path),
        cmocka_unit_test(test_check_float_every_position_every_path),
        cmocka_unit_test(test_check_float_bounds_rounding_every_path),
        cmocka_unit_test(test_large_unpack),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
