/* The POSIX platform (see platform.h): non-blocking regular-file opens, symlink-resolving confinement
 * (realpath + inode check) and atomic writes (mkstemp, fsync, rename). */
#ifndef _XOPEN_SOURCE
#    define _XOPEN_SOURCE 700 /* realpath (XSI) and POSIX 2008 open/fstat/fdopen/fchmod, also outside CMake */
#endif

#include "io/platform.h"

#if GA__PLATFORM_POSIX
#    include <fcntl.h>
#    include <stdlib.h>
#    include <sys/stat.h>
#    include <unistd.h>

/* ---- reading --------------------------------------------------------------------------------- */

/* Opens a regular file for reading. O_NONBLOCK keeps a FIFO target from blocking the open (fopen
 * would wait for a writer); it has no effect on reads of regular files. */
static ga_result ga__open_regular_stat(const char* path, FILE** out_file, struct stat* info) {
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

ga_result ga__platform_open_regular(const char* path, FILE** out_file, uint64_t* size) {
    struct stat info;
    ga_result result = ga__open_regular_stat(path, out_file, &info);
    if (result == GA_SUCCESS) *size = (uint64_t)info.st_size;
    return result;
}

/* True when `resolved` is `root` itself or lies below it (component boundary respected). */
static bool ga__path_is_under(const char* resolved, const char* root) {
    size_t root_length = strlen(root);
    if (strncmp(resolved, root, root_length) != 0) return false;
    if (root_length > 0 && root[root_length - 1] == '/') return true; /* root is "/" */
    return resolved[root_length] == '/' || resolved[root_length] == '\0';
}

/* Resolves symlinks before anything is opened: the real path must lie under the real base folder and
 * be a regular file, so no device or FIFO outside the folder is ever opened. */
static ga_result ga__resolve_confined(const char* joined, const char* base_dir, struct stat* resolved) {
    char* real_base = realpath(base_dir[0] ? base_dir : ".", NULL);
    char* real_file = realpath(joined, NULL);
    ga_result result = GA_SUCCESS;
    if (!real_base || !real_file) {
        result = GA_ERROR_IO; /* missing file or folder */
    } else if (!ga__path_is_under(real_file, real_base)) {
        result = GA_ERROR_PATH_POLICY;
    } else if (stat(real_file, resolved) != 0 || !S_ISREG(resolved->st_mode)) {
        result = GA_ERROR_IO;
    }
    free(real_base); /* realpath(..., NULL) memory comes from malloc */
    free(real_file);
    return result;
}

/* Opens the checked path and makes sure it is still the same file: comparing inodes closes the window
 * in which a component could be swapped for a symlink between the check and the open. */
ga_result ga__platform_open_confined(const char* path, const char* base_dir, FILE** out_file, uint64_t* size) {
    struct stat resolved, info;
    ga_result result = ga__resolve_confined(path, base_dir, &resolved);
    if (result != GA_SUCCESS) return result;
    result = ga__open_regular_stat(path, out_file, &info);
    if (result != GA_SUCCESS) return result;
    if (info.st_dev != resolved.st_dev || info.st_ino != resolved.st_ino) {
        fclose(*out_file);
        *out_file = NULL;
        return GA_ERROR_PATH_POLICY;
    }
    *size = (uint64_t)info.st_size;
    return GA_SUCCESS;
}

/* ---- atomic writes --------------------------------------------------------------------------- */

static ga_result ga__file_write(void* user, const void* data, size_t size) {
    return fwrite(data, 1, size, (FILE*)user) == size ? GA_SUCCESS : GA_ERROR_IO;
}

/* Mode of an existing target (kept when it is replaced), else 0644. */
static mode_t ga__target_mode(const char* path) {
    struct stat st;
    if (stat(path, &st) == 0 && S_ISREG(st.st_mode)) return st.st_mode & 07777;
    return 0644;
}

/* Writes the produced bytes into the open temporary file and closes it (always). */
static ga_result ga__write_temp(int fd, mode_t mode, ga__produce_fn produce, const void* source) {
    FILE* file = fdopen(fd, "wb");
    if (!file) {
        close(fd);
        return GA_ERROR_IO;
    }
    ga_result result = produce(source, ga__file_write, file);
    if (result == GA_SUCCESS && (fflush(file) != 0 || fchmod(fd, mode) != 0 || fsync(fd) != 0)) result = GA_ERROR_IO;
    if (fclose(file) != 0 && result == GA_SUCCESS) result = GA_ERROR_IO;
    return result;
}

/* fsync of the folder holding `path`, so the rename itself is durable. Best effort. */
static void ga__sync_folder(const ga_allocator* alloc, const char* path) {
    const char* slash = strrchr(path, '/');
    size_t length = slash ? (size_t)(slash - path) : 0;
    char* folder = (char*)ga__alloc(alloc, length + 2);
    if (!folder) return;
    if (slash && length == 0) length = 1; /* "/file" */
    if (slash) memcpy(folder, path, length);
    else folder[length++] = '.';
    folder[length] = 0;
    int fd = open(folder, O_RDONLY);
    if (fd >= 0) {
        (void)fsync(fd);
        close(fd);
    }
    ga__free(alloc, folder);
}

ga_result ga__platform_write_atomic(const ga_allocator* alloc, const char* path, ga__produce_fn produce,
                                    const void* source) {
    static const char suffix[] = ".tmp.XXXXXX";
    size_t length = strlen(path);
    if (length > SIZE_MAX - sizeof suffix) return GA_ERROR_INVALID_ARGUMENT;
    char* temp = (char*)ga__alloc(alloc, length + sizeof suffix);
    if (!temp) return GA_ERROR_OUT_OF_MEMORY;
    memcpy(temp, path, length);
    memcpy(temp + length, suffix, sizeof suffix);
    mode_t mode = ga__target_mode(path);
    int fd = mkstemp(temp);
    ga_result result = fd >= 0 ? ga__write_temp(fd, mode, produce, source) : GA_ERROR_IO;
    if (fd >= 0 && result == GA_SUCCESS && rename(temp, path) != 0) result = GA_ERROR_IO;
    if (fd >= 0 && result != GA_SUCCESS) remove(temp);
    if (result == GA_SUCCESS) ga__sync_folder(alloc, path);
    ga__free(alloc, temp);
    return result;
}

#else
typedef int ga__platform_posix_unused; /* ISO C forbids an empty translation unit */
#endif /* GA__PLATFORM_POSIX */
