/* Strict RFC 4648 base64: ga__base64_decoded_size and ga__base64_decode. */
#include "test_support.h"
#include "core/internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Standard encoder for round trips (the data: prefix of ts_data_uri is skipped). */
static char* encode(const uint8_t* bytes, size_t size) {
    char* uri = ts_data_uri(bytes, size);
    const char* comma = strchr(uri, ',');
    char* text = ts_format("%s", comma + 1);
    free(uri);
    return text;
}

static int decodes_to(const char* text, const char* expected) {
    uint8_t out[64];
    size_t size = 12345;
    if (!ga__base64_decode(text, strlen(text), out, sizeof out, &size)) return 0;
    return size == strlen(expected) && memcmp(out, expected, size) == 0;
}

static int rejected(const char* text, size_t length) {
    uint8_t out[64];
    size_t size = 0;
    return !ga__base64_decode(text, length, out, sizeof out, &size);
}

static void test_decoded_size(void** state) {
    (void)state;
    size_t size = 99;
    assert_true(ga__base64_decoded_size("", 0, &size));
    assert_int_equal(size, 0);
    assert_true(ga__base64_decoded_size(NULL, 0, &size));
    assert_int_equal(size, 0);
    assert_true(ga__base64_decoded_size("AAAA", 4, &size));
    assert_int_equal(size, 3);
    assert_true(ga__base64_decoded_size("AAA=", 4, &size));
    assert_int_equal(size, 2);
    assert_true(ga__base64_decoded_size("AA==", 4, &size));
    assert_int_equal(size, 1);
    assert_true(ga__base64_decoded_size("AAAAAAAAAA==", 12, &size));
    assert_int_equal(size, 7);
    assert_false(ga__base64_decoded_size("A===", 4, &size));
    assert_false(ga__base64_decoded_size("====", 4, &size));
    assert_false(ga__base64_decoded_size("AAA", 3, &size)); /* unpadded input is not accepted */
    assert_false(ga__base64_decoded_size("AAAAA", 5, &size));
    assert_false(ga__base64_decoded_size("AAAA", 4, NULL));
}

static void test_rfc4648_vectors(void** state) {
    (void)state;
    assert_true(decodes_to("", ""));
    assert_true(decodes_to("Zg==", "f"));
    assert_true(decodes_to("Zm8=", "fo"));
    assert_true(decodes_to("Zm9v", "foo"));
    assert_true(decodes_to("Zm9vYg==", "foob"));
    assert_true(decodes_to("Zm9vYmE=", "fooba"));
    assert_true(decodes_to("Zm9vYmFy", "foobar"));
    assert_true(decodes_to("+/+/", "\xfb\xff\xbf"));
    assert_true(decodes_to("Zh==", "f")); /* non-zero pad bits: accepted (RFC 4648 3.5 allows it) */
}

static void test_rejects_malformed(void** state) {
    (void)state;
    assert_true(rejected("AA=A", 4));
    assert_true(rejected("A===", 4));
    assert_true(rejected("====", 4));
    assert_true(rejected("=AAA", 4));
    assert_true(rejected("A=AA", 4));
    assert_true(rejected("A=A=", 4));
    assert_true(rejected("Zg==Zg==", 8)); /* padding in the middle */
    assert_true(rejected("Zm9vY", 5));
    assert_true(rejected("Zm9", 3));
    assert_true(rejected("Zm9v\n", 5));
    assert_true(rejected("Zm9v\nZm9v", 9));
    assert_true(rejected(" Zm9", 4));
    assert_true(rejected("Zm 9", 4));
    assert_true(rejected("Zm9-", 4)); /* URL-safe alphabet is not base64 */
    assert_true(rejected("Zm9_", 4));
    assert_true(rejected("Zm\0v", 4));
    assert_true(rejected("Zm9\xc3", 4));
    assert_true(rejected("Zg=\0", 4));
    const char* late_error = "Zm9vZm9vZm9vZm9vZm9vZm9vZm9vZm9vZm9vZm9vZm9vZm9vZm9vZm9vZm9vZm9vZm9vZm9!";
    assert_true(rejected(late_error, strlen(late_error)));
}

static void test_all_byte_values_round_trip(void** state) {
    (void)state;
    uint8_t bytes[256];
    for (int i = 0; i < 256; i++) bytes[i] = (uint8_t)i;
    for (size_t length = 0; length <= 256; length++) {
        char* text = encode(bytes, length);
        size_t size = 0;
        assert_true(ga__base64_decoded_size(text, strlen(text), &size));
        assert_int_equal(size, length);
        uint8_t out[256];
        size_t written = 0;
        assert_true(ga__base64_decode(text, strlen(text), out, length, &written)); /* exact capacity */
        assert_int_equal(written, length);
        assert_memory_equal(out, bytes, length);
        free(text);
    }
}

static void test_every_invalid_character(void** state) {
    (void)state;
    char text[5] = "AAAA";
    for (int c = 1; c < 256; c++) {
        int valid = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '+' || c == '/';
        for (int position = 0; position < 4; position++) {
            memcpy(text, "AAAA", 4);
            text[position] = (char)c;
            int accepted = !rejected(text, 4);
            /* '=' is only valid as the final padding: "AAA=" */
            int expect = valid || (c == '=' && position == 3);
            if (accepted != expect) fail_msg("character %d at %d: accepted %d", c, position, accepted);
        }
    }
}

static void test_capacity(void** state) {
    (void)state;
    uint8_t out[8];
    memset(out, 0xEE, sizeof out);
    size_t size = 77;
    assert_false(ga__base64_decode("Zm9vYmFy", 8, out, 5, &size)); /* 6 bytes needed */
    assert_int_equal(out[0], 0xEE);                                /* nothing written */
    assert_int_equal(size, 77);
    assert_false(ga__base64_decode("Zm9v", 4, NULL, 3, &size));
    assert_true(ga__base64_decode("", 0, NULL, 0, &size));
    assert_int_equal(size, 0);
    assert_true(ga__base64_decode("Zm9vYmFy", 8, out, 6, NULL)); /* out_size may be NULL */
    assert_memory_equal(out, "foobar", 6);
}

static void test_large_payload(void** state) {
    (void)state;
    size_t length = (size_t)1 << 20;
    uint8_t* bytes = malloc(length);
    uint8_t* out = malloc(length);
    assert_non_null(bytes);
    assert_non_null(out);
    uint32_t x = 12345;
    for (size_t i = 0; i < length; i++) {
        x = x * 1103515245u + 12345u;
        bytes[i] = (uint8_t)(x >> 24);
    }
    char* text = encode(bytes, length);
    size_t size = 0;
    assert_true(ga__base64_decode(text, strlen(text), out, length, &size));
    assert_int_equal(size, length);
    assert_memory_equal(out, bytes, length);
    free(text);
    free(out);
    free(bytes);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_decoded_size),
        cmocka_unit_test(test_rfc4648_vectors),
        cmocka_unit_test(test_rejects_malformed),
        cmocka_unit_test(test_all_byte_values_round_trip),
        cmocka_unit_test(test_every_invalid_character),
        cmocka_unit_test(test_capacity),
        cmocka_unit_test(test_large_payload),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
