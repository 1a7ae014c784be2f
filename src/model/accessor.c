/* Accessor metadata, the public reads (on the one reader of accessor_reader.c) and the loader's
 * accessor validation pass. */
#include "core/internal.h"
#include "model/accessor_reader.h"

#if defined(__SSE2__) && !defined(GA_NO_SIMD)
#    include <emmintrin.h>
#endif

#include <inttypes.h>
#include <math.h>

/* ---- names and sizes ------------------------------------------------------------------------ */

uint32_t ga_accessor_components(ga_accessor_type type) {
    switch (type) {
    case GA_TYPE_SCALAR: return 1;
    case GA_TYPE_VEC2: return 2;
    case GA_TYPE_VEC3: return 3;
    case GA_TYPE_VEC4: return 4;
    case GA_TYPE_MAT2: return 4;
    case GA_TYPE_MAT3: return 9;
    case GA_TYPE_MAT4: return 16;
    default: return 0;
    }
}

uint32_t ga_component_size(ga_component_type type) {
    switch (type) {
    case GA_COMPONENT_BYTE:
    case GA_COMPONENT_UNSIGNED_BYTE: return 1;
    case GA_COMPONENT_SHORT:
    case GA_COMPONENT_UNSIGNED_SHORT: return 2;
    case GA_COMPONENT_UNSIGNED_INT:
    case GA_COMPONENT_FLOAT: return 4;
    default: return 0;
    }
}

const char* ga_accessor_type_name(ga_accessor_type type) {
    switch (type) {
    case GA_TYPE_SCALAR: return "SCALAR";
    case GA_TYPE_VEC2: return "VEC2";
    case GA_TYPE_VEC3: return "VEC3";
    case GA_TYPE_VEC4: return "VEC4";
    case GA_TYPE_MAT2: return "MAT2";
    case GA_TYPE_MAT3: return "MAT3";
    case GA_TYPE_MAT4: return "MAT4";
    default: return "NONE";
    }
}

const char* ga_component_type_name(ga_component_type type) {
    switch (type) {
    case GA_COMPONENT_BYTE: return "BYTE";
    case GA_COMPONENT_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
    case GA_COMPONENT_SHORT: return "SHORT";
    case GA_COMPONENT_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
    case GA_COMPONENT_UNSIGNED_INT: return "UNSIGNED_INT";
    case GA_COMPONENT_FLOAT: return "FLOAT";
    default: return "NONE";
    }
}

const char* ga_path_name(ga_path path) {
    switch (path) {
    case GA_PATH_TRANSLATION: return "translation";
    case GA_PATH_ROTATION: return "rotation";
    case GA_PATH_SCALE: return "scale";
    case GA_PATH_WEIGHTS: return "weights";
    case GA_PATH_POINTER: return "pointer";
    default: return "unknown";
    }
}

const char* ga_interpolation_name(ga_interpolation interpolation) {
    switch (interpolation) {
    case GA_INTERPOLATION_LINEAR: return "LINEAR";
    case GA_INTERPOLATION_STEP: return "STEP";
    case GA_INTERPOLATION_CUBICSPLINE: return "CUBICSPLINE";
    default: return "UNKNOWN";
    }
}

uint32_t ga_accessor_element_size(const ga_accessor* accessor) {
    ga_accessor_shape shape;
    if (!accessor || !ga__accessor_shape(accessor->type, accessor->component_type, &shape)) return 0;
    return ga__shape_size(&shape);
}

float ga_decode_component(const void* component, ga_component_type type, int normalized) {
    if (!component) return 0.0f;
    return ga__component_float((const uint8_t*)component, type, normalized != 0);
}

const uint8_t* ga__accessor_base(const ga_document* document, const ga_accessor* accessor, uint32_t* stride) {
    uint64_t element_stride = 0;
    const uint8_t* base = ga__reader_base(document, accessor, &element_stride);
    if (base && stride) *stride = (uint32_t)element_stride; /* a view stride or an element size: fits */
    return base;
}

/* ---- public reads: through the one reader (model/accessor_reader.c) ------------------------- */

ga_result ga_accessor_read_float(const ga_document* document, uint32_t accessor, uint32_t index, float* out,
                                 size_t out_count) {
    const ga_accessor* a;
    ga_accessor_reader reader;
    ga_result result;
    if (!document || !out || accessor >= document->accessor_count) return GA_ERROR_INVALID_ARGUMENT;
    a = &document->accessors[accessor];
    if (index >= a->count || out_count < ga_accessor_components(a->type)) return GA_ERROR_INVALID_ARGUMENT;
    result = ga__reader_init(&reader, document, a);
    if (result != GA_SUCCESS) return result;
    ga__reader_read(&reader, index, out);
    return GA_SUCCESS;
}

ga_result ga_accessor_unpack_floats(const ga_document* document, uint32_t accessor, float* out, size_t* out_count) {
    const ga_accessor* a;
    ga_accessor_reader reader;
    ga_result result;
    uint32_t components;
    size_t needed;
    if (!document || !out_count || accessor >= document->accessor_count) return GA_ERROR_INVALID_ARGUMENT;
    a = &document->accessors[accessor];
    components = ga_accessor_components(a->type);
    if ((uint64_t)a->count * components > SIZE_MAX / sizeof(float)) return GA_ERROR_LIMIT_EXCEEDED;
    needed = (size_t)a->count * components;
    if (!out) {
        *out_count = needed;
        return GA_SUCCESS;
    }
    if (*out_count < needed) {
        *out_count = needed; /* tell the caller what it takes */
        return GA_ERROR_BUFFER_TOO_SMALL;
    }
    result = ga__reader_init(&reader, document, a);
    if (result != GA_SUCCESS) return result;
    result = ga__reader_unpack(&reader, out);
    *out_count = result == GA_SUCCESS ? needed : 0;
    return result;
}

static const ga_buffer_view* ga__view_at(const ga_document* document, int32_t index) {
    if (index < 0 || (uint32_t)index >= document->buffer_view_count) return NULL;
    return &document->buffer_views[index];
}

/* ---- validation: structure (link errors) ---------------------------------------------------- */

typedef struct ga_check {
    const ga_document* document;
    ga_diag_sink* sink;
    uint32_t link_errors; /* structure: GA_ERROR_INVALID_GLTF */
    uint32_t data_errors; /* binary content: GA_ERROR_INVALID_DATA */
    int simd;             /* GA__SCAN_*_PATH of the float scan */
} ga_check;

/* A region of `byte_length` bytes at `byte_offset` of a view, of accessor `accessor`: its base data
 * (`sparse_member` NULL) or its sparse "indices" / "values". The JSON pointer of the object holding
 * byteOffset ("/accessors/3" or "/accessors/3/sparse/indices") is formatted only for a report. */
typedef struct ga_region {
    uint32_t accessor;
    const char* sparse_member;
    uint64_t byte_offset;
    uint32_t component_size;
    bool length_overflow;
    uint64_t byte_length;
    int32_t view_index;
} ga_region;

/* The region's object pointer followed by `suffix` ("" or "/byteOffset", "/bufferView"). */
static const char* ga__region_pointer(ga_ptr* p, const ga_region* region, const char* suffix) {
    if (region->sparse_member)
        ga__ptr_set(p, "/accessors/%u/sparse/%s%s", region->accessor, region->sparse_member, suffix);
    else ga__ptr_set(p, "/accessors/%u%s", region->accessor, suffix);
    return p->text;
}

static bool ga__check_region(ga_check* check, const ga_region* region) {
    const ga_buffer_view* view = &check->document->buffer_views[region->view_index];
    uint64_t size = region->component_size;
    uint64_t total_remainder = (view->byte_offset % size + region->byte_offset % size) % size;
    uint32_t before = check->link_errors;
    ga_ptr p;
    if (region->byte_offset % size != 0) {
        ga__report(
            check->sink, GA_SEVERITY_ERROR, "ACCESSOR_OFFSET_ALIGNMENT", ga__region_pointer(&p, region, "/byteOffset"),
            "Offset %" PRIu64 " is not a multiple of componentType length %" PRIu64 ".", region->byte_offset, size);
        check->link_errors++;
    }
    if (total_remainder != 0) {
        ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_TOTAL_OFFSET_ALIGNMENT",
                   ga__region_pointer(&p, region, ""),
                   "Accessor's total byteOffset (bufferView %" PRIu64 " + %" PRIu64
                   ") isn't a multiple of componentType length %" PRIu64 ".",
                   view->byte_offset, region->byte_offset, size);
        check->link_errors++;
    }
    if (region->byte_offset > view->byte_length) {
        ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_TOO_LONG", ga__region_pointer(&p, region, "/byteOffset"),
                   "Accessor (offset: %" PRIu64 ") does not fit referenced bufferView [%d] length %" PRIu64 ".",
                   region->byte_offset, region->view_index, view->byte_length);
        check->link_errors++;
    } else if (region->length_overflow ||
               !ga__range_fits(region->byte_offset, region->byte_length, view->byte_length)) {
        ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_TOO_LONG", ga__region_pointer(&p, region, ""),
                   "Accessor (offset: %" PRIu64 ", length: %s%" PRIu64
                   ") does not fit referenced bufferView [%d] length %" PRIu64 ".",
                   region->byte_offset, region->length_overflow ? "overflowing " : "", region->byte_length,
                   region->view_index, view->byte_length);
        check->link_errors++;
    }
    return check->link_errors == before;
}

static bool ga__check_base_structure(ga_check* check, uint32_t index, const ga_accessor* accessor,
                                     const ga_accessor_shape* shape) {
    const ga_buffer_view* view = ga__view_at(check->document, accessor->buffer_view);
    uint32_t element_length = ga__shape_length(shape);
    bool ok = true;
    ga_ptr prefix;
    ga_region region;
    if (!view) return false; /* unresolved reference: the parser reports it */
    if (view->byte_stride != 0 && view->byte_stride < element_length) {
        ga__ptr_set(&prefix, "/accessors/%u", index);
        ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_SMALL_BYTESTRIDE", prefix.text,
                   "Referenced bufferView's byteStride value %u is less than accessor element's length %u.",
                   view->byte_stride, element_length);
        check->link_errors++;
        ok = false;
    }
    region.accessor = index;
    region.sparse_member = NULL;
    region.byte_offset = accessor->byte_offset;
    region.component_size = shape->component_size;
    region.length_overflow = !ga__strided_length(view->byte_stride ? view->byte_stride : ga__shape_size(shape),
                                                 accessor->count, element_length, &region.byte_length);
    region.view_index = accessor->buffer_view;
    return ga__check_region(check, &region) && ok;
}

/* Sparse indices/values views: no byteStride, and the region must fit. */
static bool ga__check_sparse_view(ga_check* check, uint32_t index, const char* member, int32_t view_index,
                                  uint64_t byte_offset, uint32_t component_size, uint64_t byte_length) {
    const ga_buffer_view* view = ga__view_at(check->document, view_index);
    bool ok = true;
    ga_ptr p;
    ga_region region;
    if (!view || component_size == 0) return false; /* reported by the parser */
    region.accessor = index;
    region.sparse_member = member;
    if (view->byte_stride != 0) {
        ga__report(check->sink, GA_SEVERITY_ERROR, "BUFFER_VIEW_INVALID_BYTE_STRIDE",
                   ga__region_pointer(&p, &region, "/bufferView"),
                   "Only buffer views with raw vertex data can have byteStride.");
        check->link_errors++;
        ok = false;
    }
    region.byte_offset = byte_offset;
    region.component_size = component_size;
    region.length_overflow = false;
    region.byte_length = byte_length;
    region.view_index = view_index;
    return ga__check_region(check, &region) && ok;
}

static bool ga__check_sparse_structure(ga_check* check, uint32_t index, const ga_accessor* accessor,
                                       const ga_accessor_shape* shape) {
    const ga_accessor_sparse* sparse = &accessor->sparse;
    uint32_t index_size = ga_component_size(sparse->indices_component_type);
    uint64_t value_size = (uint64_t)shape->columns * shape->rows * shape->component_size;
    bool ok = true;
    ga_ptr p;
    if (sparse->count > accessor->count) {
        ga__ptr_set(&p, "/accessors/%u/sparse/count", index);
        ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_SPARSE_COUNT_OUT_OF_RANGE", p.text,
                   "Sparse accessor overrides more elements (%u) than the base accessor contains (%u).", sparse->count,
                   accessor->count);
        check->link_errors++;
        ok = false;
    }
    if (sparse->indices_component_type == GA_COMPONENT_BYTE || sparse->indices_component_type == GA_COMPONENT_SHORT ||
        sparse->indices_component_type == GA_COMPONENT_FLOAT)
        index_size = 0; /* not an index type: the parser reports it */
    ok = ga__check_sparse_view(check, index, "indices", sparse->indices_buffer_view, sparse->indices_byte_offset,
                               index_size, (uint64_t)index_size * sparse->count) &&
         ok;
    ok = ga__check_sparse_view(check, index, "values", sparse->values_buffer_view, sparse->values_byte_offset,
                               shape->component_size, value_size * sparse->count) &&
         ok;
    return ok;
}

static void ga__check_structure_flags(ga_check* check, uint32_t index, const ga_accessor* accessor) {
    ga_ptr p;
    if (accessor->normalized &&
        (accessor->component_type == GA_COMPONENT_FLOAT || accessor->component_type == GA_COMPONENT_UNSIGNED_INT)) {
        ga__ptr_set(&p, "/accessors/%u/normalized", index);
        ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_NORMALIZED_INVALID", p.text,
                   "Only (u)byte and (u)short accessors can be normalized.");
        check->link_errors++;
    }
    if (ga__matrix_dimension(accessor->type) != 0 && (accessor->byte_offset & 3u) != 0) {
        ga__ptr_set(&p, "/accessors/%u/byteOffset", index);
        ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_MATRIX_ALIGNMENT", p.text,
                   "Matrix accessors must be aligned to 4-byte boundaries.");
        check->link_errors++;
    }
}

/* ---- validation: data ----------------------------------------------------------------------- */

/* Sparse indices strictly increasing and < count. Returns true when they are usable. */
static bool ga__check_sparse_indices(ga_check* check, uint32_t index, const ga_accessor* accessor,
                                     const ga_accessor_reader* layout) {
    uint32_t before = check->data_errors;
    ga_ptr p;
    p.length = 0;
    for (uint32_t k = 0; k < layout->sparse_count; k++) {
        uint32_t value = ga__read_index(layout->sparse_indices, layout->index_size, k);
        uint32_t previous = k ? ga__read_index(layout->sparse_indices, layout->index_size, k - 1u) : 0;
        if ((k > 0 && value <= previous) || value >= accessor->count) {
            if (p.length == 0) ga__ptr_set(&p, "/accessors/%u/sparse", index); /* only once something is reported */
        }
        if (k > 0 && value <= previous) {
            ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_SPARSE_INDICES_NON_INCREASING", p.text,
                       "Accessor sparse indices element at index %u is less than or equal to previous: %u <= %u.", k,
                       value, previous);
            check->data_errors++;
        }
        if (value >= accessor->count) {
            ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_SPARSE_INDEX_OOB", p.text,
                       "Accessor sparse indices element at index %u is greater than or equal to the number of "
                       "accessor elements: %u >= %u.",
                       k, value, accessor->count);
            check->data_errors++;
        }
    }
    return check->data_errors == before;
}

typedef struct ga_bounds {
    uint32_t components;
    double declared_min[16], declared_max[16];
    double actual_min[16], actual_max[16];
    bool seen[16];
    uint64_t below[16], above[16];
} ga_bounds;

/* Float min/max SHOULD be float32-rounded: compare against the rounded declaration. */
static double ga__declared_bound(double value, ga_component_type type) {
    return type == GA_COMPONENT_FLOAT ? (double)(float)value : value;
}

static void ga__bounds_init(ga_bounds* bounds, const ga_accessor* accessor, uint32_t components) {
    memset(bounds, 0, sizeof *bounds);
    bounds->components = components;
    for (uint32_t c = 0; c < components; c++) {
        bounds->declared_min[c] = ga__declared_bound(accessor->min[c], accessor->component_type);
        bounds->declared_max[c] = ga__declared_bound(accessor->max[c], accessor->component_type);
    }
}

static void ga__bounds_add(ga_bounds* bounds, uint32_t c, double value) {
    if (!bounds->seen[c] || value < bounds->actual_min[c]) bounds->actual_min[c] = value;
    if (!bounds->seen[c] || value > bounds->actual_max[c]) bounds->actual_max[c] = value;
    bounds->seen[c] = true;
    if (value < bounds->declared_min[c]) bounds->below[c]++;
    if (value > bounds->declared_max[c]) bounds->above[c]++;
}

static void ga__report_invalid_float(ga_check* check, uint32_t index, uint64_t flat_index, double value) {
    ga_ptr p;
    ga__ptr_set(&p, "/accessors/%u", index);
    ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_INVALID_FLOAT", p.text,
               "Accessor element at index %" PRIu64 " is %s.", flat_index,
               isnan(value) ? "NaN" : (value > 0 ? "Infinity" : "-Infinity"));
    check->data_errors++;
}

static void ga__report_bounds(ga_check* check, uint32_t index, const ga_accessor* accessor, const ga_bounds* bounds) {
    ga_ptr p;
    for (uint32_t c = 0; accessor->has_min && c < bounds->components; c++) {
        if (!bounds->seen[c] || bounds->actual_min[c] == bounds->declared_min[c]) continue;
        ga__ptr_set(&p, "/accessors/%u/min/%u", index, c);
        ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_MIN_MISMATCH", p.text,
                   "Declared minimum value for this component (%.9g) does not match actual minimum (%.9g).",
                   bounds->declared_min[c], bounds->actual_min[c]);
        check->data_errors++;
        if (bounds->below[c] == 0) continue;
        ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_ELEMENT_OUT_OF_MIN_BOUND", p.text,
                   "Accessor contains %" PRIu64 " element(s) less than declared minimum value %.9g.", bounds->below[c],
                   bounds->declared_min[c]);
        check->data_errors++;
    }
    for (uint32_t c = 0; accessor->has_max && c < bounds->components; c++) {
        if (!bounds->seen[c] || bounds->actual_max[c] == bounds->declared_max[c]) continue;
        ga__ptr_set(&p, "/accessors/%u/max/%u", index, c);
        ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_MAX_MISMATCH", p.text,
                   "Declared maximum value for this component (%.9g) does not match actual maximum (%.9g).",
                   bounds->declared_max[c], bounds->actual_max[c]);
        check->data_errors++;
        if (bounds->above[c] == 0) continue;
        ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_ELEMENT_OUT_OF_MAX_BOUND", p.text,
                   "Accessor contains %" PRIu64 " element(s) greater than declared maximum value %.9g.",
                   bounds->above[c], bounds->declared_max[c]);
        check->data_errors++;
    }
}

/* ---- validation: the float scan ------------------------------------------------------------ */

/* One pass over float data that finds whether every value is finite and, when asked, each
 * component's min and max. The SIMD paths keep B vectors of running min/max per block (B = 3 for
 * VEC3, else 4), so every lane always holds the same component (a block is a multiple of the
 * element size for 1, 2, 3, 4 and 16 components) and the lanes are folded per component at the
 * end. NaN is tracked with an unordered compare; an infinity ends up in a min or a max. Without
 * bounds, a value is non-finite exactly when its exponent byte (bits << 1, top byte) is 0xFF, so a
 * bytewise max of bits + bits over the data answers for all of it. Every path returns the same
 * verdict and the same min/max values (only the sign of a zero min/max may differ, which compares
 * equal). */

#if defined(__SSE2__) && !defined(GA_NO_SIMD)
#    define GA__SCAN_SSE2 1
#endif
#if defined(GA__SCAN_SSE2) && defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) &&                      \
    !defined(GA_NO_AVX2) && (defined(__clang__) ? __clang_major__ >= 8 : __GNUC__ >= 8)
#    define GA__SCAN_AVX2 1
#    include <immintrin.h>
#endif

int ga__float_scan_best(void) {
#ifdef GA__SCAN_AVX2
    if (__builtin_cpu_supports("avx2")) return GA__SCAN_AVX2_PATH;
#endif
#ifdef GA__SCAN_SSE2
    return GA__SCAN_SSE2_PATH;
#else
    return GA__SCAN_SCALAR_PATH;
#endif
}

static inline bool ga__float_bits_finite(const uint8_t* p) {
    uint32_t bits;
    memcpy(&bits, p, 4);
    return (bits & 0x7F800000u) != 0x7F800000u;
}

/* Elements [first, count) of `components` floats each, `stride` bytes apart; inlined with a
 * constant component count for the common shapes. */
static inline bool ga__scan_elements(const uint8_t* base, uint32_t first, uint32_t count, uint64_t stride,
                                     uint32_t components, bool bounds, float* lo, float* hi) {
    /* Local copies: lo/hi may alias the byte data as far as the compiler knows, which would keep
     * them in memory. */
    float min[16], max[16];
    uint32_t finite = 1;
    memcpy(min, lo, components * sizeof(float));
    memcpy(max, hi, components * sizeof(float));
    for (uint32_t e = first; e < count; e++) {
        const uint8_t* p = base + (size_t)e * stride;
        for (uint32_t j = 0; j < components; j++) {
            float v;
            memcpy(&v, p + 4u * j, 4);
            finite &= (uint32_t)ga__float_bits_finite(p + 4u * j);
            if (bounds) {
                min[j] = v < min[j] ? v : min[j];
                max[j] = v > max[j] ? v : max[j];
            }
        }
    }
    memcpy(lo, min, components * sizeof(float));
    memcpy(hi, max, components * sizeof(float));
    return finite != 0;
}

static bool ga__scan_elements_scalar(const uint8_t* base, uint32_t first, uint32_t count, uint64_t stride,
                                     uint32_t components, bool bounds, float* lo, float* hi) {
    switch (components) {
    case 1: return ga__scan_elements(base, first, count, stride, 1, bounds, lo, hi);
    case 3: return ga__scan_elements(base, first, count, stride, 3, bounds, lo, hi);
    case 4: return ga__scan_elements(base, first, count, stride, 4, bounds, lo, hi);
    case 16: return ga__scan_elements(base, first, count, stride, 16, bounds, lo, hi);
    default: return ga__scan_elements(base, first, count, stride, components, bounds, lo, hi);
    }
}

/* Vectors per block for a component count (its lanes repeat the components), 0: no SIMD path. */
static uint32_t ga__scan_block_vectors(uint32_t components) {
    switch (components) {
    case 1:
    case 2:
    case 4:
    case 16: return 4;
    case 3: return 3;
    default: return 0;
    }
}

/* Folds a block of lane minima/maxima (`floats` of them) into lo/hi per component. */
static void ga__scan_fold(const float* block_lo, const float* block_hi, uint32_t floats, uint32_t components, float* lo,
                          float* hi) {
    for (uint32_t f = 0; f < floats; f++) {
        uint32_t j = f % components;
        lo[j] = block_lo[f] < lo[j] ? block_lo[f] : lo[j];
        hi[j] = block_hi[f] > hi[j] ? block_hi[f] : hi[j];
    }
}

/* The kernels for one vector width. FINITE(p, n): true when the n floats at p are finite.
 * BOUNDS(p, blocks, B, lo, hi): min/max lanes of `blocks` blocks of B vectors into lo/hi (B * width
 * floats each, seeded from block 0); true when no value is NaN. */
#define GA__SCAN_KERNELS(NAME, ATTR, WIDTH, VF, VI, LOADF, LOADI, MINF, MAXF, UNORD, ORF, ADDI, MAXU8, ALLONES,        \
                         CMPEQ8, MOVEMASK8, TOPBYTES, STOREF, ZEROF, MOVEMASKF, ZEROI)                                 \
    ATTR static bool ga__scan_finite_##NAME(const uint8_t* p, size_t n) {                                              \
        VI acc0 = ZEROI, acc1 = ZEROI;                                                                                 \
        size_t i = 0;                                                                                                  \
        for (; i + 4 * (WIDTH) <= n; i += 4 * (WIDTH)) {                                                               \
            VI a = LOADI(p + 4u * i), b = LOADI(p + 4u * (i + (WIDTH)));                                               \
            VI c = LOADI(p + 4u * (i + 2 * (WIDTH))), d = LOADI(p + 4u * (i + 3 * (WIDTH)));                           \
            acc0 = MAXU8(acc0, MAXU8(ADDI(a, a), ADDI(b, b)));                                                         \
            acc1 = MAXU8(acc1, MAXU8(ADDI(c, c), ADDI(d, d)));                                                         \
        }                                                                                                              \
        for (; i + (WIDTH) <= n; i += (WIDTH)) {                                                                       \
            VI a = LOADI(p + 4u * i);                                                                                  \
            acc0 = MAXU8(acc0, ADDI(a, a));                                                                            \
        }                                                                                                              \
        if (((uint32_t)MOVEMASK8(CMPEQ8(MAXU8(acc0, acc1), ALLONES)) & (TOPBYTES)) != 0) return false;                 \
        for (; i < n; i++)                                                                                             \
            if (!ga__float_bits_finite(p + 4u * i)) return false;                                                      \
        return true;                                                                                                   \
    }                                                                                                                  \
    ATTR static bool ga__scan_bounds_##NAME(const uint8_t* p, size_t blocks, uint32_t vectors, float* out_lo,          \
                                            float* out_hi) {                                                           \
        VF lo0 = LOADF(p), lo1 = LOADF(p + 4u * (WIDTH)), lo2 = LOADF(p + 8u * (WIDTH));                               \
        VF hi0 = lo0, hi1 = lo1, hi2 = lo2, nan = ZEROF;                                                               \
        const size_t block_bytes = 4u * (WIDTH) * (size_t)vectors;                                                     \
        if (vectors == 3) {                                                                                            \
            for (size_t b = 0; b < blocks; b++, p += block_bytes) {                                                    \
                VF x = LOADF(p), y = LOADF(p + 4u * (WIDTH)), z = LOADF(p + 8u * (WIDTH));                             \
                lo0 = MINF(lo0, x), hi0 = MAXF(hi0, x);                                                                \
                lo1 = MINF(lo1, y), hi1 = MAXF(hi1, y);                                                                \
                lo2 = MINF(lo2, z), hi2 = MAXF(hi2, z);                                                                \
                nan = ORF(nan, ORF(UNORD(x, y), UNORD(z, z)));                                                         \
            }                                                                                                          \
            STOREF(out_lo, lo0), STOREF(out_lo + (WIDTH), lo1), STOREF(out_lo + 2 * (WIDTH), lo2);                     \
            STOREF(out_hi, hi0), STOREF(out_hi + (WIDTH), hi1), STOREF(out_hi + 2 * (WIDTH), hi2);                     \
        } else {                                                                                                       \
            VF lo3 = LOADF(p + 12u * (WIDTH)), hi3 = lo3;                                                              \
            for (size_t b = 0; b < blocks; b++, p += block_bytes) {                                                    \
                VF x = LOADF(p), y = LOADF(p + 4u * (WIDTH));                                                          \
                VF z = LOADF(p + 8u * (WIDTH)), w = LOADF(p + 12u * (WIDTH));                                          \
                lo0 = MINF(lo0, x), hi0 = MAXF(hi0, x);                                                                \
                lo1 = MINF(lo1, y), hi1 = MAXF(hi1, y);                                                                \
                lo2 = MINF(lo2, z), hi2 = MAXF(hi2, z);                                                                \
                lo3 = MINF(lo3, w), hi3 = MAXF(hi3, w);                                                                \
                nan = ORF(nan, ORF(UNORD(x, y), UNORD(z, w)));                                                         \
            }                                                                                                          \
            STOREF(out_lo, lo0), STOREF(out_lo + (WIDTH), lo1), STOREF(out_lo + 2 * (WIDTH), lo2);                     \
            STOREF(out_lo + 3 * (WIDTH), lo3);                                                                         \
            STOREF(out_hi, hi0), STOREF(out_hi + (WIDTH), hi1), STOREF(out_hi + 2 * (WIDTH), hi2);                     \
            STOREF(out_hi + 3 * (WIDTH), hi3);                                                                         \
        }                                                                                                              \
        return MOVEMASKF(nan) == 0;                                                                                    \
    }

#ifdef GA__SCAN_SSE2
#    define GA__SSE2_LOADF(p) _mm_loadu_ps((const float*)(const void*)(p))
#    define GA__SSE2_LOADI(p) _mm_loadu_si128((const __m128i*)(const void*)(p))
GA__SCAN_KERNELS(sse2, , 4, __m128, __m128i, GA__SSE2_LOADF, GA__SSE2_LOADI, _mm_min_ps, _mm_max_ps, _mm_cmpunord_ps,
                 _mm_or_ps, _mm_add_epi32, _mm_max_epu8, _mm_set1_epi32(-1), _mm_cmpeq_epi8, _mm_movemask_epi8, 0x8888u,
                 _mm_storeu_ps, _mm_setzero_ps(), _mm_movemask_ps, _mm_setzero_si128())
#endif
#ifdef GA__SCAN_AVX2
#    define GA__AVX2_LOADF(p) _mm256_loadu_ps((const float*)(const void*)(p))
#    define GA__AVX2_LOADI(p) _mm256_loadu_si256((const __m256i*)(const void*)(p))
#    define GA__AVX2_UNORD(a, b) _mm256_cmp_ps(a, b, _CMP_UNORD_Q)
GA__SCAN_KERNELS(avx2, __attribute__((target("avx2"))), 8, __m256, __m256i, GA__AVX2_LOADF, GA__AVX2_LOADI,
                 _mm256_min_ps, _mm256_max_ps, GA__AVX2_UNORD, _mm256_or_ps, _mm256_add_epi32, _mm256_max_epu8,
                 _mm256_set1_epi32(-1), _mm256_cmpeq_epi8, _mm256_movemask_epi8, 0x88888888u, _mm256_storeu_ps,
                 _mm256_setzero_ps(), _mm256_movemask_ps, _mm256_setzero_si256())
#endif

bool ga__float_scan_using(const uint8_t* base, uint32_t count, uint64_t stride, uint32_t components, bool bounds,
                          float* lo, float* hi, int simd) {
    uint32_t done = 0;
    bool finite = true;
#ifndef GA__SCAN_AVX2
    if (simd == GA__SCAN_AVX2_PATH) simd = GA__SCAN_SSE2_PATH; /* not in this build */
#endif
#ifndef GA__SCAN_SSE2
    simd = GA__SCAN_SCALAR_PATH;
#endif
    if (count == 0 || components == 0 || components > 16) return true;
    for (uint32_t j = 0; j < components; j++) {
        memcpy(&lo[j], base + 4u * j, 4);
        hi[j] = lo[j];
    }
    if (stride == (uint64_t)components * 4u && simd != GA__SCAN_SCALAR_PATH) {
        size_t n = (size_t)count * components;
        uint32_t vectors = ga__scan_block_vectors(components);
        uint32_t width = simd == GA__SCAN_AVX2_PATH ? 8u : 4u;
        size_t blocks = vectors ? n / ((size_t)vectors * width) : 0;
        float block_lo[32], block_hi[32];
        if (!bounds) {
#ifdef GA__SCAN_AVX2
            if (simd == GA__SCAN_AVX2_PATH) return ga__scan_finite_avx2(base, n);
#endif
#ifdef GA__SCAN_SSE2
            return ga__scan_finite_sse2(base, n);
#endif
        } else if (blocks > 0) {
#ifdef GA__SCAN_AVX2
            if (simd == GA__SCAN_AVX2_PATH) finite = ga__scan_bounds_avx2(base, blocks, vectors, block_lo, block_hi);
            else
#endif
            {
#ifdef GA__SCAN_SSE2
                finite = ga__scan_bounds_sse2(base, blocks, vectors, block_lo, block_hi);
#else
                blocks = 0;
#endif
            }
            ga__scan_fold(block_lo, block_hi, (uint32_t)(blocks ? vectors * width : 0), components, lo, hi);
            done = (uint32_t)(blocks * vectors * width / components);
        }
    }
    finite = ga__scan_elements_scalar(base, done, count, stride, components, bounds, lo, hi) && finite;
    for (uint32_t j = 0; bounds && j < components; j++)
        finite = finite && isfinite(lo[j]) && isfinite(hi[j]); /* an infinity in the SIMD part */
    return finite;
}

/* ---- validator pre-checks (model/validate.c) --------------------------------------------------
 * Both answer "nothing to report" for the common clean case with a few vector instructions per
 * value; anything they cannot vouch for goes to the validator's exact scalar code, so the
 * diagnostics never depend on the path. */

#ifdef GA__SCAN_SSE2
static bool ga__increasing_sse2(const uint8_t* p, size_t n) {
    __m128 ok = _mm_castsi128_ps(_mm_set1_epi32(-1));
    size_t i = 1;
    for (; i + 4 <= n; i += 4) {
        __m128 previous = _mm_loadu_ps((const float*)(const void*)(p + 4u * (i - 1)));
        __m128 current = _mm_loadu_ps((const float*)(const void*)(p + 4u * i));
        ok = _mm_and_ps(ok, _mm_cmpgt_ps(current, previous)); /* NaN compares false */
    }
    if (_mm_movemask_ps(ok) != 0xF) return false;
    for (; i < n; i++) {
        float previous, current;
        memcpy(&previous, p + 4u * (i - 1), 4);
        memcpy(&current, p + 4u * i, 4);
        if (!(current > previous)) return false;
    }
    return true;
}
#endif
#ifdef GA__SCAN_AVX2
__attribute__((target("avx2"))) static bool ga__increasing_avx2(const uint8_t* p, size_t n) {
    __m256 ok = _mm256_castsi256_ps(_mm256_set1_epi32(-1));
    size_t i = 1;
    for (; i + 8 <= n; i += 8) {
        __m256 previous = _mm256_loadu_ps((const float*)(const void*)(p + 4u * (i - 1)));
        __m256 current = _mm256_loadu_ps((const float*)(const void*)(p + 4u * i));
        ok = _mm256_and_ps(ok, _mm256_cmp_ps(current, previous, _CMP_GT_OQ));
    }
    if (_mm256_movemask_ps(ok) != 0xFF) return false;
    return ga__increasing_sse2(p + 4u * (i - 1), n - (i - 1));
}
#endif

bool ga__floats_increasing_using(const uint8_t* p, uint32_t count, int simd) {
    if (count == 0) return true;
    float first;
    memcpy(&first, p, 4);
    if (!(first >= 0.0f)) return false; /* then all are: each is above the one before */
#ifdef GA__SCAN_AVX2
    if (simd == GA__SCAN_AVX2_PATH) return ga__increasing_avx2(p, count);
#endif
#ifdef GA__SCAN_SSE2
    if (simd != GA__SCAN_SCALAR_PATH) return ga__increasing_sse2(p, count);
#endif
    (void)simd;
    for (uint32_t i = 1; i < count; i++) {
        float previous, current;
        memcpy(&previous, p + 4u * (i - 1), 4);
        memcpy(&current, p + 4u * i, 4);
        if (!(current > previous)) return false;
    }
    return true;
}

/* The float sum of squares is within 4 ulp of the exact one, so inside this band the exact length
 * is certainly within 1 +- GA__UNIT_LENGTH_TOLERANCE ((1 -+ 0.00769)^2 = 0.98468, 1.01544). */
#define GA__QUAT_SQUARED_LO 0.98470f
#define GA__QUAT_SQUARED_HI 1.01543f

static bool ga__quat_surely_unit(const uint8_t* p) {
    float q[4];
    memcpy(q, p, sizeof q);
    float s = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    return s >= GA__QUAT_SQUARED_LO && s <= GA__QUAT_SQUARED_HI; /* NaN: false */
}

uint32_t ga__quat_unit_skip_using(const uint8_t* p, uint32_t first, uint32_t count, uint64_t stride, int simd) {
    uint32_t i = first;
#ifdef GA__SCAN_SSE2
    if (simd != GA__SCAN_SCALAR_PATH) {
        const __m128 lo = _mm_set1_ps(GA__QUAT_SQUARED_LO), hi = _mm_set1_ps(GA__QUAT_SQUARED_HI);
        for (; i + 4 <= count; i += 4) {
            const uint8_t* q = p + (uint64_t)i * stride;
            __m128 a = _mm_loadu_ps((const float*)(const void*)q);
            __m128 b = _mm_loadu_ps((const float*)(const void*)(q + stride));
            __m128 c = _mm_loadu_ps((const float*)(const void*)(q + 2 * stride));
            __m128 d = _mm_loadu_ps((const float*)(const void*)(q + 3 * stride));
            a = _mm_mul_ps(a, a), b = _mm_mul_ps(b, b), c = _mm_mul_ps(c, c), d = _mm_mul_ps(d, d);
            _MM_TRANSPOSE4_PS(a, b, c, d); /* a: x^2 of the four quaternions, b: y^2, ... */
            __m128 s = _mm_add_ps(_mm_add_ps(a, b), _mm_add_ps(c, d));
            int mask = _mm_movemask_ps(_mm_and_ps(_mm_cmpge_ps(s, lo), _mm_cmple_ps(s, hi)));
            if (mask != 0xF) return i + (uint32_t)__builtin_ctz((unsigned)~mask);
        }
    }
#endif
    (void)simd;
    for (; i < count; i++)
        if (!ga__quat_surely_unit(p + (uint64_t)i * stride)) return i;
    return count;
}

/* Fast path for the common case: float data without sparse substitution. Returns true when every
 * value is finite and matches the declared min/max exactly, i.e. when check_elements would report
 * nothing; on any anomaly it returns false and the exact (slow) path below reports it. */
static bool ga__float_elements_clean(const ga_accessor* accessor, const ga_accessor_reader* layout, uint32_t components,
                                     int simd) {
    const ga_accessor_shape* shape = &layout->shape;
    float lo[16], hi[16];
    bool bounds = accessor->has_min || accessor->has_max;
    /* Float columns are never padded (4-byte components), so an element is `components` floats. */
    if (layout->sparse_count || !layout->base || layout->count == 0 || shape->columns * shape->rows != components ||
        shape->column_stride != shape->rows * 4u)
        return false;
    if (!ga__float_scan_using(layout->base, layout->count, layout->stride, components, bounds, lo, hi, simd))
        return false;
    for (uint32_t j = 0; j < components; j++) {
        if (accessor->has_min && (double)lo[j] != ga__declared_bound(accessor->min[j], GA_COMPONENT_FLOAT))
            return false;
        if (accessor->has_max && (double)hi[j] != ga__declared_bound(accessor->max[j], GA_COMPONENT_FLOAT))
            return false;
    }
    return true;
}

static void ga__check_elements(ga_check* check, uint32_t index, const ga_accessor* accessor,
                               const ga_accessor_reader* layout) {
    bool is_float = accessor->component_type == GA_COMPONENT_FLOAT;
    uint32_t components = ga_accessor_components(accessor->type);
    ga_reader_cursor cursor = {0, 0};
    double values[16];
    ga_bounds bounds;
    if (!is_float && !accessor->has_min && !accessor->has_max) return;
    if (is_float && ga__float_elements_clean(accessor, layout, components, check->simd)) return;
    ga__bounds_init(&bounds, accessor, components);
    for (uint32_t e = 0; e < layout->count; e++) {
        ga__reader_next_double(layout, &cursor, GA_READ_RAW, values);
        for (uint32_t j = 0; j < components; j++) {
            if (!isfinite(values[j])) {
                ga__report_invalid_float(check, index, (uint64_t)e * components + j, values[j]);
                continue;
            }
            ga__bounds_add(&bounds, j, values[j]);
        }
    }
    ga__report_bounds(check, index, accessor, &bounds);
}

static void ga__check_accessor_data(ga_check* check, uint32_t index, const ga_accessor* accessor) {
    ga_accessor_reader layout;
    /* the validator skips accessors without any data (no view and no sparse): all zeros */
    if (accessor->buffer_view < 0 && accessor->sparse.count == 0) return;
    /* unloaded buffers make the layout unresolvable: nothing to read, nothing to check */
    if (ga__reader_init(&layout, check->document, accessor) != GA_SUCCESS) return;
    if (layout.sparse_count && !ga__check_sparse_indices(check, index, accessor, &layout)) return;
    ga__check_elements(check, index, accessor, &layout);
}

static void ga__check_accessor(ga_check* check, uint32_t index) {
    const ga_accessor* accessor = &check->document->accessors[index];
    uint32_t before = check->link_errors;
    ga_accessor_shape shape;
    if (accessor->count == 0 || !ga__accessor_shape(accessor->type, accessor->component_type, &shape))
        return; /* schema errors, reported by the parser */
    ga__check_structure_flags(check, index, accessor);
    bool ok = check->link_errors == before;
    if (accessor->buffer_view >= 0) ok = ga__check_base_structure(check, index, accessor, &shape) && ok;
    if (accessor->sparse.count > 0) ok = ga__check_sparse_structure(check, index, accessor, &shape) && ok;
    if (ok) ga__check_accessor_data(check, index, accessor);
}

ga_result ga__check_accessors_using(const ga_document* document, ga_diag_sink* sink, int simd) {
    ga_check check;
    check.simd = simd;
    check.document = document;
    check.sink = sink;
    check.link_errors = 0;
    check.data_errors = 0;
    for (uint32_t i = 0; i < document->accessor_count; i++) ga__check_accessor(&check, i);
    if (check.link_errors) return GA_ERROR_INVALID_GLTF;
    return check.data_errors ? GA_ERROR_INVALID_DATA : GA_SUCCESS;
}

ga_result ga__check_accessors(const ga_document* document, ga_diag_sink* sink) {
    return ga__check_accessors_using(document, sink, ga__float_scan_best());
}
