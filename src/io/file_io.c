/* File reading: the default ga_read_file_fn (confined to the asset folder) and the whole-file reader
 * used by ga_load_file. Paths are passed to the C library literally: no shell, no wordexp, no "~".
 * The system calls are in the platform files (io/platform.h). */
#include "core/internal.h"
#include "io/platform.h"

#include <stdio.h>

/* Reads `file_size` bytes of an open regular file into memory from `alloc`; a file larger than
 * max_size is an error, or, with `prefix`, only its first max_size bytes are read. */
static ga_result ga__read_open_file(FILE* file, const ga_allocator* alloc, uint64_t file_size, uint64_t max_size,
                                    bool prefix, void** data, size_t* size) {
    if (prefix && file_size > max_size) file_size = max_size;
    if (file_size > max_size || file_size > (uint64_t)SIZE_MAX - 1) return GA_ERROR_LIMIT_EXCEEDED;
    size_t length = (size_t)file_size;
    /* One spare byte: ga__alloc refuses size 0, and an empty file is still a successful read. */
    uint8_t* buffer = (uint8_t*)ga__alloc(alloc, length + 1);
    if (!buffer) return GA_ERROR_OUT_OF_MEMORY;
    size_t got = length ? fread(buffer, 1, length, file) : 0;
    if (got != length) { /* truncated while reading, or an I/O error */
        ga__free(alloc, buffer);
        return GA_ERROR_IO;
    }
    buffer[length] = 0;
    *data = buffer;
    *size = length;
    return GA_SUCCESS;
}

ga_result ga__read_whole_file(const ga_allocator* alloc, const char* path, uint64_t max_size, void** data,
                              size_t* size) {
    if (!alloc || !path || !data || !size) return GA_ERROR_INVALID_ARGUMENT;
    *data = NULL;
    *size = 0;
    ga_allocator allocator = ga__allocator_or_default(alloc); /* tolerate a zeroed allocator */
    FILE* file = NULL;
    uint64_t file_size = 0;
    ga_result result = ga__platform_open_regular(path, &file, &file_size);
    if (result != GA_SUCCESS) return result;
    result = ga__read_open_file(file, &allocator, file_size, max_size, false, data, size);
    fclose(file);
    return result;
}

/* True for "/x", "\x" and drive letters: the default reader never follows them. */
static bool ga__path_is_absolute(const char* path) {
    return path[0] == '/' || path[0] == '\\' || (path[0] != '\0' && path[1] == ':');
}

/* True when a '/'-separated path has a ".." segment. */
static bool ga__path_has_dotdot(const char* path) {
    for (const char* p = path; *p;) {
        const char* end = p;
        while (*end && *end != '/' && *end != '\\') end++;
        if (end - p == 2 && p[0] == '.' && p[1] == '.') return true;
        p = *end ? end + 1 : end;
    }
    return false;
}

/* base_dir + "/" + uri_path in memory from `alloc`; "" as base means the current folder. */
static char* ga__join_path(const ga_allocator* alloc, const char* base_dir, const char* uri_path) {
    if (base_dir[0] == '\0') base_dir = ".";
    size_t base_length = strlen(base_dir), uri_length = strlen(uri_path);
    if (base_length > SIZE_MAX - uri_length - 2) return NULL;
    char* joined = (char*)ga__alloc(alloc, base_length + uri_length + 2);
    if (!joined) return NULL;
    memcpy(joined, base_dir, base_length);
    joined[base_length] = '/';
    memcpy(joined + base_length + 1, uri_path, uri_length + 1);
    return joined;
}

ga_result ga__default_read_file(void* user, const ga_allocator* alloc, const char* base_dir, const char* uri_path,
                                uint64_t max_size, void** data, size_t* size) {
    (void)user;
    if (!alloc || !base_dir || !uri_path || !data || !size) return GA_ERROR_INVALID_ARGUMENT;
    *data = NULL;
    *size = 0;
    ga_allocator allocator = ga__allocator_or_default(alloc); /* tolerate a zeroed allocator */
    /* The loader already normalized uri_path; these checks also hold when allow_any_uri is set. */
    if (uri_path[0] == '\0' || ga__path_is_absolute(uri_path) || ga__path_has_dotdot(uri_path))
        return GA_ERROR_PATH_POLICY;
    char* joined = ga__join_path(&allocator, base_dir, uri_path);
    if (!joined) return GA_ERROR_OUT_OF_MEMORY;
    FILE* file = NULL;
    uint64_t file_size = 0;
    ga_result result = ga__platform_open_confined(joined, base_dir, &file, &file_size);
    if (result == GA_SUCCESS) {
        result = ga__read_open_file(file, &allocator, file_size, max_size, true, data, size);
        fclose(file);
    }
    ga__free(&allocator, joined);
    return result;
}
