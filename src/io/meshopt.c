/* EXT_meshopt_compression / KHR_meshopt_compression buffer view decoding through libmeshoptimizer.
 *
 * Every mode/filter/stride rule of the extension is checked before the library is called: the library
 * only assert()s its preconditions, so an invalid combination must never reach it. Built without the
 * library (CMake GA_WITH_MESHOPT=OFF), nothing decodes and the loader reports MESHOPT_UNSUPPORTED. */
#include "core/internal.h"

bool ga__meshopt_supported(void) { return GA_WITH_MESHOPT != 0; }

#if GA_WITH_MESHOPT
#    include <meshoptimizer.h>

typedef enum ga_meshopt_mode {
    GA_MESHOPT_ATTRIBUTES,
    GA_MESHOPT_TRIANGLES,
    GA_MESHOPT_INDICES,
    GA_MESHOPT_BAD_MODE
} ga_meshopt_mode;
typedef enum ga_meshopt_filter {
    GA_MESHOPT_NONE,
    GA_MESHOPT_OCTAHEDRAL,
    GA_MESHOPT_QUATERNION,
    GA_MESHOPT_EXPONENTIAL,
    GA_MESHOPT_BAD_FILTER
} ga_meshopt_filter;

static ga_meshopt_mode ga__meshopt_mode(const char* mode) {
    if (!mode) return GA_MESHOPT_BAD_MODE;
    if (strcmp(mode, "ATTRIBUTES") == 0) return GA_MESHOPT_ATTRIBUTES;
    if (strcmp(mode, "TRIANGLES") == 0) return GA_MESHOPT_TRIANGLES;
    if (strcmp(mode, "INDICES") == 0) return GA_MESHOPT_INDICES;
    return GA_MESHOPT_BAD_MODE;
}

/* NULL means the default "NONE". "COLOR" (KHR only) is not in meshoptimizer 0.18: rejected. */
static ga_meshopt_filter ga__meshopt_filter(const char* filter) {
    if (!filter || strcmp(filter, "NONE") == 0) return GA_MESHOPT_NONE;
    if (strcmp(filter, "OCTAHEDRAL") == 0) return GA_MESHOPT_OCTAHEDRAL;
    if (strcmp(filter, "QUATERNION") == 0) return GA_MESHOPT_QUATERNION;
    if (strcmp(filter, "EXPONENTIAL") == 0) return GA_MESHOPT_EXPONENTIAL;
    return GA_MESHOPT_BAD_FILTER;
}

/* The "for the extension object to be valid" list of the spec. */
static bool ga__meshopt_layout_valid(ga_meshopt_mode mode, ga_meshopt_filter filter, uint32_t count, uint32_t stride) {
    bool index_mode = mode == GA_MESHOPT_TRIANGLES || mode == GA_MESHOPT_INDICES;
    if (mode == GA_MESHOPT_ATTRIBUTES && (stride == 0 || stride % 4 != 0 || stride > 256)) return false;
    if (mode == GA_MESHOPT_TRIANGLES && count % 3 != 0) return false;
    if (index_mode && ((stride != 2 && stride != 4) || filter != GA_MESHOPT_NONE)) return false;
    if (mode == GA_MESHOPT_BAD_MODE) return false;
    switch (filter) {
    case GA_MESHOPT_NONE: return true;
    case GA_MESHOPT_OCTAHEDRAL: return stride == 4 || stride == 8;
    case GA_MESHOPT_QUATERNION: return stride == 8;
    case GA_MESHOPT_EXPONENTIAL: return stride % 4 == 0;
    default: return false;
    }
}

static void ga__meshopt_apply_filter(ga_meshopt_filter filter, uint8_t* data, size_t count, size_t stride) {
    switch (filter) {
    case GA_MESHOPT_OCTAHEDRAL: meshopt_decodeFilterOct(data, count, stride); break;
    case GA_MESHOPT_QUATERNION: meshopt_decodeFilterQuat(data, count, stride); break;
    case GA_MESHOPT_EXPONENTIAL: meshopt_decodeFilterExp(data, count, stride); break;
    default: break;
    }
}

bool ga__meshopt_decode(const char* mode, const char* filter, uint32_t count, uint32_t stride, const uint8_t* source,
                        size_t source_size, uint8_t* out) {
    ga_meshopt_mode decode_mode = ga__meshopt_mode(mode);
    ga_meshopt_filter decode_filter = ga__meshopt_filter(filter);
    if (!ga__meshopt_layout_valid(decode_mode, decode_filter, count, stride)) return false;
    if (!source || (!out && count != 0)) return false;
    uint64_t out_bytes;
    if (!ga__mul_u64(count, stride, &out_bytes) || out_bytes > SIZE_MAX) return false;
    int status;
    switch (decode_mode) {
    case GA_MESHOPT_ATTRIBUTES: status = meshopt_decodeVertexBuffer(out, count, stride, source, source_size); break;
    case GA_MESHOPT_TRIANGLES: status = meshopt_decodeIndexBuffer(out, count, stride, source, source_size); break;
    default: status = meshopt_decodeIndexSequence(out, count, stride, source, source_size); break;
    }
    if (status != 0) return false;
    ga__meshopt_apply_filter(decode_filter, out, count, stride);
    return true;
}

#else

bool ga__meshopt_decode(const char* mode, const char* filter, uint32_t count, uint32_t stride, const uint8_t* source,
                        size_t source_size, uint8_t* out) {
    (void)mode;
    (void)filter;
    (void)count;
    (void)stride;
    (void)source;
    (void)source_size;
    (void)out;
    return false;
}

#endif /* GA_WITH_MESHOPT */
