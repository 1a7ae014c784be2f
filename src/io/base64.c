/* Strict RFC 4648 base64 (section 4 alphabet): the length is a multiple of 4, '=' appears only as one
 * or two final padding characters, and nothing else (whitespace, line breaks, URL-safe '-' '_') is
 * accepted. This matches what the Khronos validator accepts in data: URIs. Non-zero pad bits are
 * accepted, as RFC 4648 section 3.5 allows decoders to. */
#include "core/internal.h"

#define GA__B64_INVALID 0xFF
#define XX GA__B64_INVALID /* short name so the table stays readable */

/* Sextet value of every byte; GA__B64_INVALID (high bit set) for bytes outside the alphabet. */
static const uint8_t ga__base64_values[256] = {
    XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX,
    XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, 62, XX, XX, XX, 63, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61,
    XX, XX, XX, XX, XX, XX, XX, 0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21,
    22, 23, 24, 25, XX, XX, XX, XX, XX, XX, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43, 44,
    45, 46, 47, 48, 49, 50, 51, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX,
    XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX,
    XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX,
    XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX,
    XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX, XX,
};

#undef XX

/* Number of '=' at the end (0, 1 or 2), or 3 for an impossible padding such as "A===". */
static size_t ga__base64_padding(const char* text, size_t length) {
    if (length == 0 || text[length - 1] != '=') return 0;
    if (text[length - 2] != '=') return 1;
    return text[length - 3] == '=' ? 3 : 2;
}

bool ga__base64_decoded_size(const char* text, size_t length, size_t* out_size) {
    if (!out_size || (!text && length != 0) || length % 4 != 0) return false;
    size_t padding = ga__base64_padding(text, length);
    if (padding > 2) return false;
    *out_size = length / 4 * 3 - padding;
    return true;
}

static inline uint8_t ga__b64(const char* text, size_t i) { return ga__base64_values[(unsigned char)text[i]]; }

/* Decodes the unpadded quads; `quads` groups of 4 characters into 3 bytes each. */
static bool ga__base64_decode_quads(const char* text, size_t quads, uint8_t* out) {
    for (size_t q = 0; q < quads; q++, text += 4, out += 3) {
        uint32_t a = ga__b64(text, 0), b = ga__b64(text, 1), c = ga__b64(text, 2), d = ga__b64(text, 3);
        if ((a | b | c | d) & 0x80u) return false;
        uint32_t bits = a << 18 | b << 12 | c << 6 | d;
        out[0] = (uint8_t)(bits >> 16);
        out[1] = (uint8_t)(bits >> 8);
        out[2] = (uint8_t)bits;
    }
    return true;
}

/* Decodes a final quad with 1 ("xyz=") or 2 ("xy==") padding characters. */
static bool ga__base64_decode_tail(const char* text, size_t padding, uint8_t* out) {
    uint32_t a = ga__b64(text, 0), b = ga__b64(text, 1);
    uint32_t c = padding == 1 ? ga__b64(text, 2) : 0;
    if ((a | b | c) & 0x80u) return false;
    uint32_t bits = a << 18 | b << 12 | c << 6;
    out[0] = (uint8_t)(bits >> 16);
    if (padding == 1) out[1] = (uint8_t)(bits >> 8);
    return true;
}

bool ga__base64_decode(const char* text, size_t length, uint8_t* out, size_t capacity, size_t* out_size) {
    size_t decoded;
    if (!ga__base64_decoded_size(text, length, &decoded)) return false;
    if (decoded > capacity || (!out && decoded != 0)) return false; /* never write a partial result */
    size_t padding = ga__base64_padding(text, length);
    size_t full_quads = length / 4 - (padding ? 1 : 0);
    if (!ga__base64_decode_quads(text, full_quads, out)) return false;
    if (padding && !ga__base64_decode_tail(text + full_quads * 4, padding, out + full_quads * 3)) return false;
    if (out_size) *out_size = decoded;
    return true;
}
