/* The operating-system calls of the library, behind one small interface: platform_posix.c (Linux,
 * macOS, the BSDs) or platform_stdio.c (everything else, e.g. emscripten: plain C stdio, no atomic
 * writes). Apart from a Linux-only madvise hint (core/alloc.c), no other file of src/ calls the OS. */
#ifndef GA_PLATFORM_H
#define GA_PLATFORM_H

#include "core/internal.h"

#include <stdio.h>

/* POSIX files (open/fstat/realpath/mkstemp/fsync/rename) unless the target lacks them. emscripten
 * defines __unix__ but its file system is virtual: it takes the stdio path. GA_NO_POSIX forces it. */
#if (defined(__unix__) || defined(__APPLE__)) && !defined(__EMSCRIPTEN__) && !defined(GA_NO_POSIX)
#    define GA__PLATFORM_POSIX 1
#else
#    define GA__PLATFORM_POSIX 0
#endif

/* Opens `path` for binary reading; *size is its size in bytes. Only regular files: directories, FIFOs
 * and devices give GA_ERROR_IO, and opening never blocks (POSIX). */
ga_result ga__platform_open_regular(const char* path, FILE** out_file, uint64_t* size);

/* Opens `path` (base_dir joined with a relative path that has no ".." segment) only when it is a
 * regular file inside base_dir ("" = the current folder): GA_ERROR_PATH_POLICY when a symlink leads
 * out of it, GA_ERROR_IO when missing. Without POSIX (no symlink resolution) the textual checks of
 * the caller are the confinement, and this is ga__platform_open_regular. */
ga_result ga__platform_open_confined(const char* path, const char* base_dir, FILE** out_file, uint64_t* size);

/* Produces a file's bytes through `write` (a ga_write_fn). */
typedef ga_result (*ga__produce_fn)(const void* source, ga_write_fn write, void* user);

/* Writes what `produce` makes to `path` atomically: a temporary file "path.tmp.XXXXXX" in the same
 * folder, flushed and fsync'ed, renamed over `path` (the folder fsync'ed too, best effort); on failure
 * the temporary file is removed and an existing `path` is untouched. A new file gets mode 0644, a
 * replaced one keeps its mode. GA_ERROR_UNSUPPORTED without POSIX. */
ga_result ga__platform_write_atomic(const ga_allocator* alloc, const char* path, ga__produce_fn produce,
                                    const void* source);

#endif /* GA_PLATFORM_H */
