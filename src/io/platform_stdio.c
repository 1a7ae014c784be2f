/* The portable platform (see platform.h) for targets without POSIX files, e.g. emscripten: plain C
 * stdio reads, no symlink resolution, and no atomic writes (GA_ERROR_UNSUPPORTED; write through
 * ga_writer_write_glb_to or ga_writer_write_glb_memory instead). */
#include "io/platform.h"

#if !GA__PLATFORM_POSIX

ga_result ga__platform_open_regular(const char* path, FILE** out_file, uint64_t* size) {
    FILE* file = fopen(path, "rb");
    if (!file) return GA_ERROR_IO;
    /* The size by seeking to the end: a directory or a stream that cannot seek is not a regular file. */
    long end = fseek(file, 0, SEEK_END) == 0 ? ftell(file) : -1L;
    if (end < 0 || fseek(file, 0, SEEK_SET) != 0) {
        fclose(file);
        return GA_ERROR_IO;
    }
    *out_file = file;
    *size = (uint64_t)end;
    return GA_SUCCESS;
}

ga_result ga__platform_open_confined(const char* path, const char* base_dir, FILE** out_file, uint64_t* size) {
    (void)base_dir;
    return ga__platform_open_regular(path, out_file, size);
}

ga_result ga__platform_write_atomic(const ga_allocator* alloc, const char* path, ga__produce_fn produce,
                                    const void* source) {
    (void)alloc;
    (void)path;
    (void)produce;
    (void)source;
    return GA_ERROR_UNSUPPORTED;
}

#else
typedef int ga__platform_stdio_unused; /* ISO C forbids an empty translation unit */
#endif /* !GA__PLATFORM_POSIX */
