/* Fuzz target: the GLB container parser. Properties: no crash or out-of-bounds read, and every view it
 * hands out lies inside the input. */
#include "core/internal.h"

#include <stdlib.h>

static void ga__fuzz_require(bool condition) {
    if (!condition) abort();
}

/* True when [p, p + n) lies inside [data, data + size). */
static bool ga__fuzz_inside(const uint8_t* p, size_t n, const uint8_t* data, size_t size) {
    return p >= data && n <= size && (size_t)(p - data) <= size - n;
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    ga_diag_sink sink;
    ga__sink_init(&sink, NULL, NULL, 0);
    ga_glb_view view;
    ga_result result = ga__glb_parse(data, size, &sink, &view);
    ga__fuzz_require(result == GA_SUCCESS || result == GA_ERROR_INVALID_GLB);
    ga__fuzz_require((result == GA_ERROR_INVALID_GLB) == (sink.errors > 0 || view.json == NULL));
    if (view.json) ga__fuzz_require(ga__fuzz_inside(view.json, view.json_size, data, size));
    if (view.bin) {
        ga__fuzz_require(ga__fuzz_inside(view.bin, view.bin_size, data, size));
        ga__fuzz_require(view.bin == data + view.bin_offset);
    }
    if (result == GA_SUCCESS) ga__fuzz_require(ga__is_glb(data, size));
    return 0;
}
