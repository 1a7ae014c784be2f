/* The one accessor element reader. ga__reader_init resolves an accessor once (element shape, base
 * pointer and stride, sparse indices and values) and checks every byte range it will touch, so
 * reads afterwards need no checks and stay safe even on a document that failed validation. Used by
 * the public readers (ga_accessor_read_float / ga_accessor_unpack_floats, hence clips and rigs),
 * the loader's accessor checks and the validator's animation, skin and mesh checks. */
#ifndef GA_MODEL_ACCESSOR_READER_H
#define GA_MODEL_ACCESSOR_READER_H

#include "core/internal.h"

/* Element layout: matrices have every column padded to a multiple of 4 bytes. */
typedef struct ga_accessor_shape {
    uint32_t columns;       /* 1 for scalars and vectors */
    uint32_t rows;          /* components per column */
    uint32_t column_stride; /* bytes between columns */
    uint32_t component_size;
} ga_accessor_shape;

/* False for an unknown type or component type. */
bool ga__accessor_shape(ga_accessor_type type, ga_component_type component_type, ga_accessor_shape* shape);
/* Padded size: the default stride between elements. */
static inline uint32_t ga__shape_size(const ga_accessor_shape* s) { return s->columns * s->column_stride; }
/* Unpadded size: the bytes the last element really needs (the last column has no padding). */
static inline uint32_t ga__shape_length(const ga_accessor_shape* s) {
    return (s->columns - 1) * s->column_stride + s->rows * s->component_size;
}
/* 2, 3, 4 for MAT2..MAT4, else 0. */
uint32_t ga__matrix_dimension(ga_accessor_type type);

/* offset + length <= limit, overflow-safe. */
static inline bool ga__range_fits(uint64_t offset, uint64_t length, uint64_t limit) {
    uint64_t end;
    return ga__add_u64(offset, length, &end) && end <= limit;
}
/* stride * (count - 1) + last element length (0 for count 0); false on overflow. */
bool ga__strided_length(uint64_t stride, uint32_t count, uint32_t last_length, uint64_t* out);

/* The view range check: `length` readable bytes at `offset` of buffer view `view`, or NULL (no such
 * view, data not loaded, or out of range). */
const uint8_t* ga__view_range(const ga_document* document, int32_t view, uint64_t offset, uint64_t length);

/* The index reader: little-endian unsigned index `position` of an array of `size`-byte (1, 2, 4)
 * indices (sparse indices; mesh indices). */
static inline uint32_t ga__read_index(const uint8_t* indices, uint32_t size, uint32_t position) {
    const uint8_t* p = indices + (size_t)position * size;
    switch (size) {
    case 1: return p[0];
    case 2: return (uint32_t)p[0] | ((uint32_t)p[1] << 8);
    default: return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
    }
}

/* The component decoder (little endian, no alignment needed). Raw: the stored value, exact in a
 * double. Float: the spec's normalization in float (signed values clamp at -1), as the runtime
 * uses it. Double: the same normalization computed in double, as the glTF-Validator does. */
double ga__component_raw(const uint8_t* p, ga_component_type type);
float ga__component_float(const uint8_t* p, ga_component_type type, bool normalized);
double ga__component_double(const uint8_t* p, ga_component_type type, bool normalized);

typedef struct ga_accessor_reader {
    const ga_accessor* accessor;
    ga_component_type component_type;
    bool normalized;
    ga_accessor_shape shape;
    uint32_t count;        /* elements */
    uint32_t components;   /* per element (columns * rows) */
    const uint8_t* base;   /* element 0; NULL: no buffer view, every element is zero */
    uint64_t stride;       /* bytes between elements (>= the unpadded element length) */
    uint32_t sparse_count; /* 0: not sparse */
    const uint8_t* sparse_indices;
    uint32_t index_size;          /* 1, 2 or 4 */
    const uint8_t* sparse_values; /* tightly packed: components * component_size bytes per value */
} ga_accessor_reader;

/* Resolves `accessor` of `document`. GA_ERROR_INVALID_DATA when its type is unknown, a stride is
 * smaller than an element, a range does not fit its view (or the data is not loaded), the sparse
 * count exceeds count, or the sparse index type is not unsigned. O(1). */
ga_result ga__reader_init(ga_accessor_reader* reader, const ga_document* document, const ga_accessor* accessor);

/* Only the base data (no sparse): element 0 and the stride, or NULL (no view, unloaded, broken). */
const uint8_t* ga__reader_base(const ga_document* document, const ga_accessor* accessor, uint64_t* stride);

/* Base data that is already packed little-endian floats without sparse substitution: element i,
 * component c is the float at base + i * stride + 4 * c. NULL when it must be decoded. */
static inline const uint8_t* ga__reader_float_base(const ga_accessor_reader* r) {
    return r->component_type == GA_COMPONENT_FLOAT && !r->sparse_count ? r->base : NULL;
}

/* Element `index` (< count) as floats, sparse applied (binary search): components floats. */
void ga__reader_read(const ga_accessor_reader* reader, uint32_t index, float* out);

/* Every element as floats, sparse applied: count * components floats. GA_ERROR_INVALID_DATA when
 * a sparse index is >= count (out is then partly written). */
ga_result ga__reader_unpack(const ga_accessor_reader* reader, float* out);

/* Sequential reads in increasing element order; the cursor walks the sparse indices alongside.
 * Zero-initialise it. Sparse indices that are not strictly increasing are read safely (elements
 * they would replace out of order keep their base values). */
typedef struct ga_reader_cursor {
    uint32_t next;        /* the element the next call reads */
    uint32_t sparse_next; /* first sparse entry not consumed */
} ga_reader_cursor;

enum {
    GA_READ_NORMALIZE = 1, /* normalize integers even when the accessor does not say so */
    GA_READ_RAW = 2        /* never normalize: stored values */
};

/* The next element as floats (ga__component_float) / doubles (ga__component_double). `flags`
 * GA_READ_*; 0 follows accessor.normalized. */
void ga__reader_next_float(const ga_accessor_reader* reader, ga_reader_cursor* cursor, uint32_t flags, float* out);
void ga__reader_next_double(const ga_accessor_reader* reader, ga_reader_cursor* cursor, uint32_t flags, double* out);

/* The loader's float scan (model/accessor.c), exposed for the tests. Paths: */
enum { GA__SCAN_SCALAR_PATH = 0, GA__SCAN_SSE2_PATH = 1, GA__SCAN_AVX2_PATH = 2 };
/* The best path this build and CPU have (a flag test). */
int ga__float_scan_best(void);
/* One pass over `count` elements of `components` (1..16) floats, `stride` bytes apart: true when
 * every value is finite; when `bounds`, lo/hi (components floats each) get each component's
 * min/max (meaningful only when it returns true). Every path (<= ga__float_scan_best()) gives the
 * same verdict and the same values. */
bool ga__float_scan_using(const uint8_t* base, uint32_t count, uint64_t stride, uint32_t components, bool bounds,
                          float* lo, float* hi, int simd);
/* Validator pre-checks on packed float data, on path `simd` (same answers on every path):
 * true when the `count` floats at p are >= 0 and strictly increasing (NaN: false). */
bool ga__floats_increasing_using(const uint8_t* p, uint32_t count, int simd);
/* The first index i in [first, count) whose quaternion (4 floats at p + i * stride) is not surely
 * of unit length within the validator's tolerance (float sum of squares outside a safe band, or
 * NaN), else count. The caller checks that quaternion exactly and continues after it. */
uint32_t ga__quat_unit_skip_using(const uint8_t* p, uint32_t first, uint32_t count, uint64_t stride, int simd);
/* ga__check_accessors with the float scan on path `simd`. */
ga_result ga__check_accessors_using(const ga_document* document, ga_diag_sink* sink, int simd);

#endif
