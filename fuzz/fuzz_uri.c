/* Fuzz target: URI classification and the relative-path policy. Property: any accepted path is
 * relative, NUL-free, has no "." / ".." / empty segment, and is no longer than the input. */
#include "core/internal.h"

#include <stdlib.h>

static void ga__fuzz_require(bool condition) {
    if (!condition) abort();
}

static void ga__fuzz_check_segments(const char* path, size_t length) {
    ga__fuzz_require(length > 0 && path[0] != '/' && path[length - 1] != '/');
    bool drive = length >= 2 && path[1] == ':' && ((path[0] | 0x20) >= 'a' && (path[0] | 0x20) <= 'z');
    ga__fuzz_require(!drive);
    ga__fuzz_require(ga__uri_classify(path, length) == GA_URI_RELATIVE);
    size_t start = 0;
    for (size_t i = 0; i <= length; i++) {
        if (i < length && path[i] != '/') {
            ga__fuzz_require(path[i] != '\0' && path[i] != '\\');
            continue;
        }
        size_t segment = i - start;
        ga__fuzz_require(segment > 0);
        ga__fuzz_require(!(segment == 1 && path[start] == '.'));
        ga__fuzz_require(!(segment == 2 && path[start] == '.' && path[start + 1] == '.'));
        start = i + 1;
    }
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const char* uri = (const char*)data;
    ga_uri_kind kind = ga__uri_classify(uri, size);
    ga__fuzz_require(kind >= GA_URI_RELATIVE && kind <= GA_URI_OTHER_SCHEME);
    char* out = malloc(size + 1);
    if (!out) return 0;
    ga_result result = ga__uri_to_relative_path(uri, size, out, size + 1);
    ga__fuzz_require(result == GA_SUCCESS || result == GA_ERROR_PATH_POLICY || result == GA_ERROR_INVALID_GLTF);
    if (result == GA_SUCCESS) {
        ga__fuzz_require(kind == GA_URI_RELATIVE);
        size_t length = strlen(out);
        ga__fuzz_require(length <= size);
        ga__fuzz_check_segments(out, length);
        /* Without '%' left to decode, normalizing an accepted path again is the identity. */
        char* again = malloc(length + 1);
        if (again && memchr(out, '%', length) == NULL) {
            ga__fuzz_require(ga__uri_to_relative_path(out, length, again, length + 1) == GA_SUCCESS);
            ga__fuzz_require(strcmp(again, out) == 0);
        }
        free(again);
    }
    free(out);
    return 0;
}
