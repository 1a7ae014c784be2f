/* File reading: the default ga_read_file_fn (confined to the asset folder) and the whole-file reader
 * used by ga_load_file. Paths are passed to the C library literally: no shell, no wordexp, no "~". */
#ifndef _XOPEN_SOURCE
#define _XOPEN_SOURCE 700  /* realpath (XSI) and POSIX 2008 open/fstat/fdopen, also outside CMake */
#endif

#include "core/internal.h"

#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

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
    if (got != length) {  /* truncated while reading, or an I/O error */
        ga__free(alloc, buffer);
        return GA_ERROR_IO;
    }
    buffer[length] = 0;
    *data = buffer;
    *size = length;
    return GA_SUCCESS;
}

/* Opens a regular file for reading. O_NONBLOCK keeps a FIFO target from blocking the open (fopen
 * would wait for a writer); it has no effect on reads of regular files. Directories, FIFOs and
 * devices give GA_ERROR_IO. */
static ga_result ga__open_regular(const char* path, FILE** out_file, struct stat* info) {
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) return GA_ERROR_IO;
    if (fstat(fd, info) != 0 || !S_ISREG(info->st_mode) || info->st_size < 0) {
        close(fd);
        return GA_ERROR_IO;
    }
    FILE* file = fdopen(fd, "rb");
    if (!file) {
        close(fd);
        return GA_ERROR_IO;
    }
    *out_file = file;
    return GA_SUCCESS;
}

ga_result ga__read_whole_file(const ga_allocator* alloc, const char* path, uint64_t max_size,
                              void** data, size_t* size) {
    if (!alloc || !path || !data || !size) return GA_ERROR_INVALID_ARGUMENT;
    *data = NULL;
    *size = 0;
    ga_allocator allocator = ga__allocator_or_default(alloc);  /* tolerate a zeroed allocator */
    FILE* file = NULL;
    struct stat info;
    ga_result result = ga__open_regular(path, &file, &info);
    if (result != GA_SUCCESS) return result;
    result = ga__read_open_file(file, &allocator, (uint64_t)info.st_size, max_size, false, data, size);
    fclose(file);
    return result;
}

/* True for "/x", "\x" and drive letters: the default reader never follows them. */
static bool ga__path_is_absolute(const char* path) {
    return path[0] == '/' || path[0] == '\\' || (path[0] != '\0' && path[1] == ':');
}

/* True when a '/'-separated path has a ".." segment. */
static bool ga__path_has_dotdot(const char* path) {
    for (const char* p = path; *p; ) {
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

/* True when `resolved` is `root` itself or lies below it (component boundary respected). */
static bool ga__path_is_under(const char* resolved, const char* root) {
    size_t root_length = strlen(root);
    if (strncmp(resolved, root, root_length) != 0) return false;
    if (root_length > 0 && root[root_length - 1] == '/') return true;  /* root is "/" */
    return resolved[root_length] == '/' || resolved[root_length] == '\0';
}

/* Resolves symlinks before anything is opened: the real path must lie under the real base folder and
 * be a regular file, so no device or FIFO outside the folder is ever opened. */
static ga_result ga__resolve_confined(const char* joined, const char* base_dir, struct stat* resolved) {
    char* real_base = realpath(base_dir[0] ? base_dir : ".", NULL);
    char* real_file = realpath(joined, NULL);
    ga_result result = GA_SUCCESS;
    if (!real_base || !real_file) {
        result = GA_ERROR_IO;  /* missing file or folder */
    } else if (!ga__path_is_under(real_file, real_base)) {
        result = GA_ERROR_PATH_POLICY;
    } else if (stat(real_file, resolved) != 0 || !S_ISREG(resolved->st_mode)) {
        result = GA_ERROR_IO;
    }
    free(real_base);  /* realpath(..., NULL) memory comes from malloc */
    free(real_file);
    return result;
}

/* Opens the checked path and makes sure it is still the same file: comparing inodes closes the window
 * in which a component could be swapped for a symlink between the check and the open. */
static ga_result ga__open_confined(const char* joined, const char* base_dir, FILE** file, struct stat* info) {
    struct stat resolved;
    ga_result result = ga__resolve_confined(joined, base_dir, &resolved);
    if (result != GA_SUCCESS) return result;
    result = ga__open_regular(joined, file, info);
    if (result != GA_SUCCESS) return result;
    if (info->st_dev != resolved.st_dev || info->st_ino != resolved.st_ino) {
        fclose(*file);
        *file = NULL;
        return GA_ERROR_PATH_POLICY;
    }
    return GA_SUCCESS;
}

ga_result ga__default_read_file(void* user, const ga_allocator* alloc, const char* base_dir,
                                const char* uri_path, uint64_t max_size, void** data, size_t* size) {
    (void)user;
    if (!alloc || !base_dir || !uri_path || !data || !size) return GA_ERROR_INVALID_ARGUMENT;
    *data = NULL;
    *size = 0;
    ga_allocator allocator = ga__allocator_or_default(alloc);  /* tolerate a zeroed allocator */
    /* The loader already normalized uri_path; these checks also hold when allow_any_uri is set. */
    if (uri_path[0] == '\0' || ga__path_is_absolute(uri_path) || ga__path_has_dotdot(uri_path))
        return GA_ERROR_PATH_POLICY;
    char* joined = ga__join_path(&allocator, base_dir, uri_path);
    if (!joined) return GA_ERROR_OUT_OF_MEMORY;
    FILE* file = NULL;
    struct stat info;
    ga_result result = ga__open_confined(joined, base_dir, &file, &info);
    if (result == GA_SUCCESS) {
        result = ga__read_open_file(file, &allocator, (uint64_t)info.st_size, max_size, true, data, size);
        fclose(file);
    }
    ga__free(&allocator, joined);
    return result;
}
