/* Version and result strings. */
#include "core/internal.h"

const char* ga_version(void) { return GA_VERSION_STRING; }

const char* ga_result_string(ga_result result) {
    switch (result) {
    case GA_SUCCESS: return "GA_SUCCESS: success";
    case GA_ERROR_INVALID_ARGUMENT: return "GA_ERROR_INVALID_ARGUMENT: invalid argument";
    case GA_ERROR_OUT_OF_MEMORY: return "GA_ERROR_OUT_OF_MEMORY: out of memory";
    case GA_ERROR_IO: return "GA_ERROR_IO: a file could not be read or written";
    case GA_ERROR_INVALID_JSON: return "GA_ERROR_INVALID_JSON: invalid JSON";
    case GA_ERROR_INVALID_GLB: return "GA_ERROR_INVALID_GLB: invalid GLB container";
    case GA_ERROR_INVALID_GLTF: return "GA_ERROR_INVALID_GLTF: invalid glTF";
    case GA_ERROR_INVALID_DATA: return "GA_ERROR_INVALID_DATA: invalid binary data";
    case GA_ERROR_UNSUPPORTED: return "GA_ERROR_UNSUPPORTED: unsupported feature or required extension";
    case GA_ERROR_LIMIT_EXCEEDED: return "GA_ERROR_LIMIT_EXCEEDED: a configured limit was exceeded";
    case GA_ERROR_PATH_POLICY: return "GA_ERROR_PATH_POLICY: URI rejected by the path policy";
    case GA_ERROR_BUFFER_TOO_SMALL: return "GA_ERROR_BUFFER_TOO_SMALL: output buffer too small";
    case GA_RESULT_COUNT: break;
    }
    return "GA_ERROR_UNKNOWN: unknown result";
}
