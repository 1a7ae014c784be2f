/* URI classification, data: URI splitting and the relative-path policy for external files.
 *
 * Policy (reliability catalog H1-H5): a relative URI is percent-decoded FIRST, then '\' is treated as
 * a separator, then "." / ".." segments are collapsed; the result must stay inside the asset folder,
 * must not be absolute and must not contain NUL. "?query" and "#fragment" are not special: glTF URIs
 * name files, so they are kept literally (percent-decoded like the rest). */
#include "core/internal.h"

static bool ga__is_alpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
static bool ga__is_digit(char c) { return c >= '0' && c <= '9'; }
static char ga__lower(char c) { return (c >= 'A' && c <= 'Z') ? (char)(c - 'A' + 'a') : c; }

static bool ga__starts_with_nocase(const char* s, size_t length, const char* prefix) {
    size_t n = strlen(prefix);
    if (length < n) return false;
    for (size_t i = 0; i < n; i++)
        if (ga__lower(s[i]) != prefix[i]) return false;
    return true;
}

/* Length of an RFC 3986 scheme followed by ':' at the start, or 0 when there is none. */
static size_t ga__scheme_length(const char* uri, size_t length) {
    if (length == 0 || !ga__is_alpha(uri[0])) return 0;
    for (size_t i = 1; i < length; i++) {
        char c = uri[i];
        if (c == ':') return i;
        if (!ga__is_alpha(c) && !ga__is_digit(c) && c != '+' && c != '-' && c != '.') return 0;
    }
    return 0;
}

ga_uri_kind ga__uri_classify(const char* uri, size_t length) {
    if (!uri || length == 0) return GA_URI_RELATIVE;
    if (uri[0] == '/' || uri[0] == '\\') return GA_URI_ABSOLUTE_PATH; /* "/x", "\\server\x" */
    size_t scheme = ga__scheme_length(uri, length);
    if (scheme == 0) return GA_URI_RELATIVE;
    /* A one-letter "scheme" is a Windows drive ("C:\x", "C:/x", also drive-relative "C:x"). */
    if (scheme == 1) return GA_URI_ABSOLUTE_PATH;
    if (ga__starts_with_nocase(uri, length, "data:")) return GA_URI_DATA;
    return GA_URI_OTHER_SCHEME;
}

/* ---- data: URIs (RFC 2397) ---------------------------------------------------------------------- */

/* An RFC 2045 token character: printable ASCII except space and tspecials. */
static bool ga__is_token_char(char c) {
    if (c <= ' ' || c >= 127) return false;
    return strchr("()<>@,;:\\\"/[]?=", c) == NULL;
}

static bool ga__is_token(const char* s, size_t length) {
    if (length == 0) return false;
    for (size_t i = 0; i < length; i++)
        if (!ga__is_token_char(s[i])) return false;
    return true;
}

static bool ga__is_mime_type(const char* s, size_t length) {
    const char* slash = memchr(s, '/', length);
    if (!slash) return false;
    size_t type_length = (size_t)(slash - s);
    return ga__is_token(s, type_length) && ga__is_token(slash + 1, length - type_length - 1);
}

/* "attribute=value" with a non-empty token value ('=' allowed in it, as in base64 parameters). */
static bool ga__is_parameter(const char* s, size_t length) {
    const char* equals = memchr(s, '=', length);
    if (!equals) return false;
    size_t name_length = (size_t)(equals - s);
    size_t value_length = length - name_length - 1;
    if (!ga__is_token(s, name_length) || value_length == 0) return false;
    for (size_t i = 0; i < value_length; i++)
        if (!ga__is_token_char(equals[1 + i]) && equals[1 + i] != '=') return false;
    return true;
}

/* Checks "[type/subtype](;attribute=value)*" and returns the type/subtype range (may be empty). */
static bool ga__parse_media_header(const char* header, size_t length, size_t* mime_length) {
    const char* semicolon = memchr(header, ';', length);
    size_t first = semicolon ? (size_t)(semicolon - header) : length;
    if (first != 0 && !ga__is_mime_type(header, first)) return false;
    *mime_length = first;
    size_t i = first;
    while (i < length) { /* header[i] == ';' */
        const char* next = memchr(header + i + 1, ';', length - i - 1);
        size_t end = next ? (size_t)(next - header) : length;
        if (!ga__is_parameter(header + i + 1, end - i - 1)) return false; /* also rejects ";;" */
        i = end;
    }
    return true;
}

bool ga__data_uri_split(const char* uri, size_t length, const char** media, size_t* media_length, bool* is_base64,
                        const char** payload, size_t* payload_length) {
    if (!uri || !media || !media_length || !is_base64 || !payload || !payload_length) return false;
    if (!ga__starts_with_nocase(uri, length, "data:")) return false;
    const char* header = uri + 5;
    const char* comma = memchr(header, ',', length - 5);
    if (!comma) return false;
    size_t header_length = (size_t)(comma - header);
    static const char base64_marker[] = ";base64";
    size_t marker_length = sizeof base64_marker - 1;
    bool base64 = header_length >= marker_length &&
                  ga__starts_with_nocase(header + header_length - marker_length, marker_length, base64_marker);
    if (base64) header_length -= marker_length;
    size_t mime_length;
    if (!ga__parse_media_header(header, header_length, &mime_length)) return false;
    if (mime_length == 0) {
        /* RFC 2397: an omitted media type means text/plain (as the validator's Dart UriData reports). */
        *media = "text/plain";
        *media_length = 10;
    } else {
        *media = header;
        *media_length = mime_length;
    }
    *is_base64 = base64;
    *payload = comma + 1;
    *payload_length = length - (size_t)(*payload - uri);
    return true;
}

/* ---- relative paths ----------------------------------------------------------------------------- */

/* Percent-decodes into out (NUL-terminated) with '\' -> '/'. Decoded text is never longer than uri. */
static ga_result ga__percent_decode_path(const char* uri, size_t length, char* out, size_t* out_length) {
    size_t n = 0;
    for (size_t i = 0; i < length; i++) {
        char c = uri[i];
        if (c == '%') {
            int high = i + 2 < length ? ga__hex_value(uri[i + 1]) : -1;
            int low = i + 2 < length ? ga__hex_value(uri[i + 2]) : -1;
            if (high < 0 || low < 0) return GA_ERROR_INVALID_GLTF;
            c = (char)(high * 16 + low);
            i += 2;
        }
        if (c == '\0') return GA_ERROR_PATH_POLICY; /* would truncate the path: "a.bin%00.png" */
        out[n++] = c == '\\' ? '/' : c;
    }
    out[n] = '\0';
    *out_length = n;
    return GA_SUCCESS;
}

/* Collapses "", "." and ".." segments of a decoded '/'-separated path in place. */
static ga_result ga__normalize_segments(char* path, size_t length, size_t* out_length) {
    size_t write = 0;
    size_t read = 0;
    while (read < length) {
        size_t end = read;
        while (end < length && path[end] != '/') end++;
        size_t segment = end - read;
        if (segment == 2 && path[read] == '.' && path[read + 1] == '.') {
            if (write == 0) return GA_ERROR_PATH_POLICY; /* escapes the asset folder */
            while (write > 0 && path[write - 1] != '/') write--;
            if (write > 0) write--; /* drop the separator too */
        } else if (segment != 0 && !(segment == 1 && path[read] == '.')) {
            if (write > 0) path[write++] = '/';
            memmove(path + write, path + read, segment);
            write += segment;
        }
        read = end + 1;
    }
    path[write] = '\0';
    *out_length = write;
    return GA_SUCCESS;
}

ga_result ga__uri_to_relative_path(const char* uri, size_t length, char* out, size_t capacity) {
    if (!out || (!uri && length != 0)) return GA_ERROR_INVALID_ARGUMENT;
    if (capacity <= length) return GA_ERROR_BUFFER_TOO_SMALL; /* decoding never grows the text */
    if (ga__uri_classify(uri, length) != GA_URI_RELATIVE) return GA_ERROR_PATH_POLICY;
    size_t decoded_length;
    ga_result result = ga__percent_decode_path(uri, length, out, &decoded_length);
    if (result != GA_SUCCESS) return result;
    /* "%2Fetc", "C%3A/x", "http%3A//x" are only absolute or schemes once decoded. */
    if (ga__uri_classify(out, decoded_length) != GA_URI_RELATIVE) return GA_ERROR_PATH_POLICY;
    size_t normalized_length;
    result = ga__normalize_segments(out, decoded_length, &normalized_length);
    if (result != GA_SUCCESS) return result;
    /* Collapsing can expose a drive or scheme: "a/../C:/x" becomes "C:/x". */
    if (ga__uri_classify(out, normalized_length) != GA_URI_RELATIVE) return GA_ERROR_PATH_POLICY;
    /* "", "." or "a/.." name the asset folder itself (or the document), never a buffer file. */
    return normalized_length == 0 ? GA_ERROR_PATH_POLICY : GA_SUCCESS;
}
