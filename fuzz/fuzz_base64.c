/* Fuzz target: strict base64 decoding (and data: URI splitting, which feeds it). Properties: the size
 * computed before decoding is exactly what is written, and accepted input re-encodes to itself except
 * for the ignored pad bits. */
#include "core/internal.h"

#include <stdlib.h>

static void ga__fuzz_require(bool condition) {
    if (!condition) abort();
}

static const char ga__fuzz_alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/* Standard padded encoding of bytes into text (capacity >= (size + 2) / 3 * 4). */
static void ga__fuzz_encode(const uint8_t* bytes, size_t size, char* text) {
    for (size_t i = 0; i < size; i += 3, text += 4) {
        uint32_t v = (uint32_t)bytes[i] << 16;
        if (i + 1 < size) v |= (uint32_t)bytes[i + 1] << 8;
        if (i + 2 < size) v |= bytes[i + 2];
        text[0] = ga__fuzz_alphabet[(v >> 18) & 63];
        text[1] = ga__fuzz_alphabet[(v >> 12) & 63];
        text[2] = i + 1 < size ? ga__fuzz_alphabet[(v >> 6) & 63] : '=';
        text[3] = i + 2 < size ? ga__fuzz_alphabet[v & 63] : '=';
    }
}

/* Index of the last character that carries payload bits (its low bits may be non-zero pad bits). */
static size_t ga__fuzz_last_data_char(const char* text, size_t length) {
    size_t i = length - 1;
    while (text[i] == '=') i--;
    return i;
}

static void ga__fuzz_check_decode(const char* text, size_t length) {
    size_t expected = 0;
    bool sized = ga__base64_decoded_size(text, length, &expected);
    uint8_t* out = malloc(expected ? expected : 1);
    if (!out) return;
    size_t written = 0;
    bool decoded = ga__base64_decode(text, length, out, expected, &written);
    ga__fuzz_require(!decoded || sized);
    if (decoded) {
        ga__fuzz_require(written == expected);
        ga__fuzz_require(!(expected > 0 && ga__base64_decode(text, length, out, expected - 1, &written)));
        char* again = malloc(length ? length : 1);
        if (again) {
            ga__fuzz_encode(out, expected, again);
            size_t skip = length ? ga__fuzz_last_data_char(text, length) : 0;
            for (size_t i = 0; i < length; i++) ga__fuzz_require(i == skip || again[i] == text[i]);
            free(again);
        }
    }
    free(out);
}

static void ga__fuzz_check_data_uri(const char* text, size_t length) {
    const char *media, *payload;
    size_t media_length, payload_length;
    bool is_base64;
    if (!ga__data_uri_split(text, length, &media, &media_length, &is_base64, &payload, &payload_length)) return;
    ga__fuzz_require(payload >= text && payload_length <= length &&
                     (size_t)(payload - text) == length - payload_length);
    ga__fuzz_require(media_length > 0);
    if (is_base64) ga__fuzz_check_decode(payload, payload_length);
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const char* text = (const char*)data;
    ga__fuzz_check_decode(text, size);
    ga__fuzz_check_data_uri(text, size);
    return 0;
}
