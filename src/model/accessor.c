/* Accessor metadata, component decoding, reads/unpacking and the accessor validation pass. */
#include "core/internal.h"

#if defined(__SSE2__) && !defined(GA_NO_SIMD)
#include <emmintrin.h>
#endif

#include <inttypes.h>
#include <math.h>

/* ---- names and sizes ------------------------------------------------------------------------ */

uint32_t ga_accessor_components(ga_accessor_type type)
{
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

uint32_t ga_component_size(ga_component_type type)
{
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

const char* ga_accessor_type_name(ga_accessor_type type)
{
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

const char* ga_component_type_name(ga_component_type type)
{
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

const char* ga_path_name(ga_path path)
{
    switch (path) {
    case GA_PATH_TRANSLATION: return "translation";
    case GA_PATH_ROTATION: return "rotation";
    case GA_PATH_SCALE: return "scale";
    case GA_PATH_WEIGHTS: return "weights";
    case GA_PATH_POINTER: return "pointer";
    default: return "unknown";
    }
}

const char* ga_interpolation_name(ga_interpolation interpolation)
{
    switch (interpolation) {
    case GA_INTERPOLATION_LINEAR: return "LINEAR";
    case GA_INTERPOLATION_STEP: return "STEP";
    case GA_INTERPOLATION_CUBICSPLINE: return "CUBICSPLINE";
    default: return "UNKNOWN";
    }
}

/* ---- element shape: matrices have every column padded to a multiple of 4 bytes ------------- */

typedef struct ga_shape {
    uint32_t columns;        /* 1 for scalars and vectors */
    uint32_t rows;           /* components per column */
    uint32_t column_stride;  /* bytes between columns */
    uint32_t component_size;
} ga_shape;

static uint32_t align4(uint32_t value) { return (value + 3u) & ~3u; }

static uint32_t matrix_dimension(ga_accessor_type type)
{
    switch (type) {
    case GA_TYPE_MAT2: return 2;
    case GA_TYPE_MAT3: return 3;
    case GA_TYPE_MAT4: return 4;
    default: return 0;
    }
}

/* false for an unknown type or component type */
static bool accessor_shape(ga_accessor_type type, ga_component_type component_type, ga_shape* shape)
{
    uint32_t size = ga_component_size(component_type);
    uint32_t components = ga_accessor_components(type);
    uint32_t dimension = matrix_dimension(type);
    if (size == 0 || components == 0) return false;
    shape->component_size = size;
    if (dimension != 0) {
        shape->columns = dimension;
        shape->rows = dimension;
        shape->column_stride = align4(dimension * size);
    } else {
        shape->columns = 1;
        shape->rows = components;
        shape->column_stride = components * size;
    }
    return true;
}

/* Padded size: the default stride between elements. */
static uint32_t shape_size(const ga_shape* shape) { return shape->columns * shape->column_stride; }

/* Unpadded size: the bytes the last element really needs (the last column has no padding). */
static uint32_t shape_length(const ga_shape* shape)
{
    return (shape->columns - 1) * shape->column_stride + shape->rows * shape->component_size;
}

uint32_t ga_accessor_element_size(const ga_accessor* accessor)
{
    ga_shape shape;
    if (!accessor || !accessor_shape(accessor->type, accessor->component_type, &shape)) return 0;
    return shape_size(&shape);
}

/* ---- component decoding (little endian, byte-wise loads: no alignment requirement) --------- */

static inline uint16_t load_u16(const uint8_t* p) { return (uint16_t)(p[0] | (p[1] << 8)); }

static inline uint32_t load_u32(const uint8_t* p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

static inline float load_f32(const uint8_t* p)
{
    uint32_t bits = load_u32(p);
    float value;
    memcpy(&value, &bits, sizeof value);
    return value;
}

/* The spec's normalization table: signed values clamp at -1 so that -128 and -127 both give -1. */
static inline float decode_i8(const uint8_t* p, bool normalized)
{
    float value = (float)(int8_t)p[0];
    return normalized ? fmaxf(value / 127.0f, -1.0f) : value;
}

static inline float decode_u8(const uint8_t* p, bool normalized)
{
    float value = (float)p[0];
    return normalized ? value / 255.0f : value;
}

static inline float decode_i16(const uint8_t* p, bool normalized)
{
    float value = (float)(int16_t)load_u16(p);
    return normalized ? fmaxf(value / 32767.0f, -1.0f) : value;
}

static inline float decode_u16(const uint8_t* p, bool normalized)
{
    float value = (float)load_u16(p);
    return normalized ? value / 65535.0f : value;
}

/* UNSIGNED_INT cannot be normalized (ACCESSOR_NORMALIZED_INVALID): always numeric. */
static inline float decode_u32(const uint8_t* p, bool normalized)
{
    (void)normalized;
    return (float)load_u32(p);
}

static inline float decode_f32(const uint8_t* p, bool normalized)
{
    (void)normalized;
    return load_f32(p);
}

typedef float (*ga_decode_fn)(const uint8_t* p, bool normalized);

static ga_decode_fn decoder_for(ga_component_type type)
{
    switch (type) {
    case GA_COMPONENT_BYTE: return decode_i8;
    case GA_COMPONENT_UNSIGNED_BYTE: return decode_u8;
    case GA_COMPONENT_SHORT: return decode_i16;
    case GA_COMPONENT_UNSIGNED_SHORT: return decode_u16;
    case GA_COMPONENT_UNSIGNED_INT: return decode_u32;
    case GA_COMPONENT_FLOAT: return decode_f32;
    default: return NULL;
    }
}

float ga_decode_component(const void* component, ga_component_type type, int normalized)
{
    ga_decode_fn decode = decoder_for(type);
    if (!component || !decode) return 0.0f;
    return decode((const uint8_t*)component, normalized != 0);
}

/* ---- resolved layout of an accessor's bytes ------------------------------------------------- */

typedef struct ga_layout {
    ga_shape shape;
    uint32_t count;
    const uint8_t* base;            /* element 0; NULL: zeros (no buffer view) */
    uint64_t stride;
    uint32_t sparse_count;          /* 0: not sparse */
    const uint8_t* sparse_indices;
    uint32_t index_size;            /* 1, 2 or 4 */
    const uint8_t* sparse_values;   /* tightly packed: components * component_size per value */
} ga_layout;

/* offset + length <= limit, overflow-safe */
static bool range_fits(uint64_t offset, uint64_t length, uint64_t limit)
{
    uint64_t end;
    return ga__add_u64(offset, length, &end) && end <= limit;
}

/* stride * (count - 1) + last element length; false on overflow */
static bool strided_length(uint64_t stride, uint32_t count, uint32_t last_length, uint64_t* out)
{
    uint64_t body;
    if (count == 0) {
        *out = 0;
        return true;
    }
    return ga__mul_u64(stride, (uint64_t)count - 1u, &body) && ga__add_u64(body, last_length, out);
}

static const ga_buffer_view* view_at(const ga_document* document, int32_t index)
{
    if (index < 0 || (uint32_t)index >= document->buffer_view_count) return NULL;
    return &document->buffer_views[index];
}

/* Points at `length` readable bytes at `offset` of view `index`, or NULL. */
static const uint8_t* view_range(const ga_document* document, int32_t index, uint64_t offset, uint64_t length)
{
    const ga_buffer_view* view = view_at(document, index);
    if (!view || !view->data || !range_fits(offset, length, view->byte_length)) return NULL;
    return view->data + offset;
}

static bool resolve_base(const ga_document* document, const ga_accessor* accessor, ga_layout* layout)
{
    const ga_buffer_view* view = view_at(document, accessor->buffer_view);
    uint64_t length;
    layout->base = NULL;
    layout->stride = shape_size(&layout->shape);
    if (accessor->buffer_view < 0) return true;
    if (!view) return false;
    if (view->byte_stride != 0) {
        if (view->byte_stride < shape_length(&layout->shape)) return false;
        layout->stride = view->byte_stride;
    }
    if (!strided_length(layout->stride, accessor->count, shape_length(&layout->shape), &length)) return false;
    layout->base = view_range(document, accessor->buffer_view, accessor->byte_offset, length);
    return layout->base != NULL;
}

static bool resolve_sparse(const ga_document* document, const ga_accessor* accessor, ga_layout* layout)
{
    const ga_accessor_sparse* sparse = &accessor->sparse;
    uint64_t value_size = (uint64_t)ga_accessor_components(accessor->type) * layout->shape.component_size;
    layout->sparse_count = sparse->count;
    if (sparse->count == 0) return true;
    if (sparse->count > accessor->count) return false;
    switch (sparse->indices_component_type) {
    case GA_COMPONENT_UNSIGNED_BYTE: layout->index_size = 1; break;
    case GA_COMPONENT_UNSIGNED_SHORT: layout->index_size = 2; break;
    case GA_COMPONENT_UNSIGNED_INT: layout->index_size = 4; break;
    default: return false;
    }
    /* counts are 32-bit and sizes <= 64: these products cannot overflow 64 bits */
    layout->sparse_indices = view_range(document, sparse->indices_buffer_view, sparse->indices_byte_offset,
                                        (uint64_t)layout->index_size * sparse->count);
    layout->sparse_values = view_range(document, sparse->values_buffer_view, sparse->values_byte_offset,
                                       value_size * sparse->count);
    return layout->sparse_indices && layout->sparse_values;
}

/* Everything a read needs, re-checked in O(1) so reads stay safe even without load validation. */
static ga_result resolve_layout(const ga_document* document, const ga_accessor* accessor, ga_layout* layout)
{
    memset(layout, 0, sizeof *layout);
    if (!accessor_shape(accessor->type, accessor->component_type, &layout->shape)) return GA_ERROR_INVALID_DATA;
    layout->count = accessor->count;
    if (!resolve_base(document, accessor, layout)) return GA_ERROR_INVALID_DATA;
    if (!resolve_sparse(document, accessor, layout)) return GA_ERROR_INVALID_DATA;
    return GA_SUCCESS;
}

static uint32_t load_index(const uint8_t* indices, uint32_t index_size, uint32_t position)
{
    const uint8_t* p = indices + (size_t)position * index_size;
    switch (index_size) {
    case 1: return p[0];
    case 2: return load_u16(p);
    default: return load_u32(p);
    }
}

const uint8_t* ga__accessor_base(const ga_document* document, const ga_accessor* accessor, uint32_t* stride)
{
    ga_layout layout;
    memset(&layout, 0, sizeof layout);
    if (!document || !accessor || !accessor_shape(accessor->type, accessor->component_type, &layout.shape))
        return NULL;
    if (!resolve_base(document, accessor, &layout) || !layout.base) return NULL;
    if (stride) *stride = (uint32_t)layout.stride;  /* a view stride or an element size: fits */
    return layout.base;
}

/* ---- decoding loops: the component-type switch sits outside the per-element loops ----------- */

static inline void decode_shaped(const uint8_t* base, uint64_t stride, uint32_t count, const ga_shape* shape,
                                 ga_decode_fn decode, bool normalized, float* out)
{
    for (uint32_t e = 0; e < count; e++) {
        const uint8_t* element = base + (size_t)e * stride;
        for (uint32_t c = 0; c < shape->columns; c++) {
            const uint8_t* p = element + (size_t)c * shape->column_stride;
            for (uint32_t r = 0; r < shape->rows; r++) *out++ = decode(p + r * shape->component_size, normalized);
        }
    }
}

static bool host_is_little_endian(void)
{
    const uint16_t probe = 1;
    uint8_t first;
    memcpy(&first, &probe, 1);
    return first == 1;
}

static void decode_elements(const uint8_t* base, uint64_t stride, uint32_t count, const ga_shape* shape,
                            ga_component_type type, bool normalized, float* out)
{
    /* tightly packed floats are already the output format */
    if (type == GA_COMPONENT_FLOAT && stride == shape_size(shape) && host_is_little_endian()) {
        memcpy(out, base, (size_t)count * stride);
        return;
    }
    switch (type) {
    case GA_COMPONENT_BYTE: decode_shaped(base, stride, count, shape, decode_i8, normalized, out); break;
    case GA_COMPONENT_UNSIGNED_BYTE: decode_shaped(base, stride, count, shape, decode_u8, normalized, out); break;
    case GA_COMPONENT_SHORT: decode_shaped(base, stride, count, shape, decode_i16, normalized, out); break;
    case GA_COMPONENT_UNSIGNED_SHORT: decode_shaped(base, stride, count, shape, decode_u16, normalized, out); break;
    case GA_COMPONENT_UNSIGNED_INT: decode_shaped(base, stride, count, shape, decode_u32, normalized, out); break;
    case GA_COMPONENT_FLOAT: decode_shaped(base, stride, count, shape, decode_f32, normalized, out); break;
    default: break;
    }
}

/* Sparse values are tightly packed: no matrix column padding. */
static void decode_sparse_value(const ga_layout* layout, ga_component_type type, bool normalized, uint32_t position,
                                float* out)
{
    ga_shape flat = layout->shape;
    flat.rows = flat.columns * flat.rows;
    flat.columns = 1;
    flat.column_stride = flat.rows * flat.component_size;
    decode_elements(layout->sparse_values + (size_t)position * flat.column_stride, flat.column_stride, 1, &flat, type,
                    normalized, out);
}

/* Position of `index` in the (strictly increasing) sparse indices, or -1. Memory-safe even if the
 * indices are not sorted. */
static int64_t sparse_find(const ga_layout* layout, uint32_t index)
{
    uint32_t low = 0, high = layout->sparse_count;
    while (low < high) {
        uint32_t middle = low + (high - low) / 2u;
        uint32_t value = load_index(layout->sparse_indices, layout->index_size, middle);
        if (value == index) return middle;
        if (value < index) low = middle + 1u;
        else high = middle;
    }
    return -1;
}

ga_result ga_accessor_read_float(const ga_document* document, uint32_t accessor, uint32_t index, float* out,
                                 size_t out_count)
{
    const ga_accessor* a;
    ga_layout layout;
    ga_result result;
    uint32_t components;
    int64_t position;
    if (!document || !out || accessor >= document->accessor_count) return GA_ERROR_INVALID_ARGUMENT;
    a = &document->accessors[accessor];
    components = ga_accessor_components(a->type);
    if (index >= a->count || out_count < components) return GA_ERROR_INVALID_ARGUMENT;
    result = resolve_layout(document, a, &layout);
    if (result != GA_SUCCESS) return result;
    position = layout.sparse_count ? sparse_find(&layout, index) : -1;
    if (position >= 0) {
        decode_sparse_value(&layout, a->component_type, a->normalized != 0, (uint32_t)position, out);
    } else if (layout.base) {
        decode_elements(layout.base + (size_t)index * layout.stride, layout.stride, 1, &layout.shape,
                        a->component_type, a->normalized != 0, out);
    } else {
        memset(out, 0, components * sizeof(float));
    }
    return GA_SUCCESS;
}

/* Overwrites the sparse elements; an index >= count is refused here even if load checked it. */
static ga_result apply_sparse(const ga_layout* layout, const ga_accessor* accessor, uint32_t components, float* out)
{
    for (uint32_t k = 0; k < layout->sparse_count; k++) {
        uint32_t index = load_index(layout->sparse_indices, layout->index_size, k);
        if (index >= layout->count) return GA_ERROR_INVALID_DATA;
        decode_sparse_value(layout, accessor->component_type, accessor->normalized != 0, k,
                            out + (size_t)index * components);
    }
    return GA_SUCCESS;
}

ga_result ga_accessor_unpack_floats(const ga_document* document, uint32_t accessor, float* out, size_t* out_count)
{
    const ga_accessor* a;
    ga_layout layout;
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
        *out_count = needed;  /* tell the caller what it takes */
        return GA_ERROR_BUFFER_TOO_SMALL;
    }
    result = resolve_layout(document, a, &layout);
    if (result != GA_SUCCESS) return result;
    if (layout.base) {
        decode_elements(layout.base, layout.stride, layout.count, &layout.shape, a->component_type,
                        a->normalized != 0, out);
    } else {
        memset(out, 0, needed * sizeof(float));
    }
    result = apply_sparse(&layout, a, components, out);
    *out_count = result == GA_SUCCESS ? needed : 0;
    return result;
}

/* ---- validation: structure (link errors) ---------------------------------------------------- */

typedef struct ga_check {
    const ga_document* document;
    ga_diag_sink* sink;
    uint32_t link_errors;    /* structure: GA_ERROR_INVALID_GLTF */
    uint32_t data_errors;    /* binary content: GA_ERROR_INVALID_DATA */
} ga_check;

/* A region of `byte_length` bytes at `byte_offset` of a view; `prefix` is the JSON pointer of the
 * object holding byteOffset ("/accessors/3" or "/accessors/3/sparse/indices"). */
typedef struct ga_region {
    const char* prefix;
    uint64_t byte_offset;
    uint32_t component_size;
    bool length_overflow;
    uint64_t byte_length;
    int32_t view_index;
} ga_region;

static bool check_region(ga_check* check, const ga_region* region)
{
    const ga_buffer_view* view = &check->document->buffer_views[region->view_index];
    uint64_t size = region->component_size;
    uint64_t total_remainder = (view->byte_offset % size + region->byte_offset % size) % size;
    uint32_t before = check->link_errors;
    ga_ptr p;
    if (region->byte_offset % size != 0) {
        ga__ptr_set(&p, "%s/byteOffset", region->prefix);
        ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_OFFSET_ALIGNMENT", p.text,
                   "Offset %" PRIu64 " is not a multiple of componentType length %" PRIu64 ".", region->byte_offset,
                   size);
        check->link_errors++;
    }
    if (total_remainder != 0) {
        ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_TOTAL_OFFSET_ALIGNMENT", region->prefix,
                   "Accessor's total byteOffset (bufferView %" PRIu64 " + %" PRIu64
                   ") isn't a multiple of componentType length %" PRIu64 ".",
                   view->byte_offset, region->byte_offset, size);
        check->link_errors++;
    }
    if (region->byte_offset > view->byte_length) {
        ga__ptr_set(&p, "%s/byteOffset", region->prefix);
        ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_TOO_LONG", p.text,
                   "Accessor (offset: %" PRIu64 ") does not fit referenced bufferView [%d] length %" PRIu64 ".",
                   region->byte_offset, region->view_index, view->byte_length);
        check->link_errors++;
    } else if (region->length_overflow ||
               !range_fits(region->byte_offset, region->byte_length, view->byte_length)) {
        ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_TOO_LONG", region->prefix,
                   "Accessor (offset: %" PRIu64 ", length: %s%" PRIu64
                   ") does not fit referenced bufferView [%d] length %" PRIu64 ".",
                   region->byte_offset, region->length_overflow ? "overflowing " : "", region->byte_length,
                   region->view_index, view->byte_length);
        check->link_errors++;
    }
    return check->link_errors == before;
}

static bool check_base_structure(ga_check* check, uint32_t index, const ga_accessor* accessor, const ga_shape* shape)
{
    const ga_buffer_view* view = view_at(check->document, accessor->buffer_view);
    uint32_t element_length = shape_length(shape);
    bool ok = true;
    ga_ptr prefix;
    ga_region region;
    if (!view) return false;  /* unresolved reference: the parser reports it */
    ga__ptr_set(&prefix, "/accessors/%u", index);
    if (view->byte_stride != 0 && view->byte_stride < element_length) {
        ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_SMALL_BYTESTRIDE", prefix.text,
                   "Referenced bufferView's byteStride value %u is less than accessor element's length %u.",
                   view->byte_stride, element_length);
        check->link_errors++;
        ok = false;
    }
    region.prefix = prefix.text;
    region.byte_offset = accessor->byte_offset;
    region.component_size = shape->component_size;
    region.length_overflow = !strided_length(view->byte_stride ? view->byte_stride : shape_size(shape),
                                             accessor->count, element_length, &region.byte_length);
    region.view_index = accessor->buffer_view;
    return check_region(check, &region) && ok;
}

/* Sparse indices/values views: no byteStride, and the region must fit. */
static bool check_sparse_view(ga_check* check, uint32_t index, const char* member, int32_t view_index,
                              uint64_t byte_offset, uint32_t component_size, uint64_t byte_length)
{
    const ga_buffer_view* view = view_at(check->document, view_index);
    bool ok = true;
    ga_ptr prefix, p;
    ga_region region;
    if (!view || component_size == 0) return false;  /* reported by the parser */
    ga__ptr_set(&prefix, "/accessors/%u/sparse/%s", index, member);
    if (view->byte_stride != 0) {
        ga__ptr_set(&p, "%s/bufferView", prefix.text);
        ga__report(check->sink, GA_SEVERITY_ERROR, "BUFFER_VIEW_INVALID_BYTE_STRIDE", p.text,
                   "Only buffer views with raw vertex data can have byteStride.");
        check->link_errors++;
        ok = false;
    }
    region.prefix = prefix.text;
    region.byte_offset = byte_offset;
    region.component_size = component_size;
    region.length_overflow = false;
    region.byte_length = byte_length;
    region.view_index = view_index;
    return check_region(check, &region) && ok;
}

static bool check_sparse_structure(ga_check* check, uint32_t index, const ga_accessor* accessor, const ga_shape* shape)
{
    const ga_accessor_sparse* sparse = &accessor->sparse;
    uint32_t index_size = ga_component_size(sparse->indices_component_type);
    uint64_t value_size = (uint64_t)shape->columns * shape->rows * shape->component_size;
    bool ok = true;
    ga_ptr p;
    if (sparse->count > accessor->count) {
        ga__ptr_set(&p, "/accessors/%u/sparse/count", index);
        ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_SPARSE_COUNT_OUT_OF_RANGE", p.text,
                   "Sparse accessor overrides more elements (%u) than the base accessor contains (%u).",
                   sparse->count, accessor->count);
        check->link_errors++;
        ok = false;
    }
    if (sparse->indices_component_type == GA_COMPONENT_BYTE || sparse->indices_component_type == GA_COMPONENT_SHORT ||
        sparse->indices_component_type == GA_COMPONENT_FLOAT)
        index_size = 0;  /* not an index type: the parser reports it */
    ok = check_sparse_view(check, index, "indices", sparse->indices_buffer_view, sparse->indices_byte_offset,
                           index_size, (uint64_t)index_size * sparse->count) && ok;
    ok = check_sparse_view(check, index, "values", sparse->values_buffer_view, sparse->values_byte_offset,
                           shape->component_size, value_size * sparse->count) && ok;
    return ok;
}

static void check_structure_flags(ga_check* check, uint32_t index, const ga_accessor* accessor)
{
    ga_ptr p;
    if (accessor->normalized &&
        (accessor->component_type == GA_COMPONENT_FLOAT || accessor->component_type == GA_COMPONENT_UNSIGNED_INT)) {
        ga__ptr_set(&p, "/accessors/%u/normalized", index);
        ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_NORMALIZED_INVALID", p.text,
                   "Only (u)byte and (u)short accessors can be normalized.");
        check->link_errors++;
    }
    if (matrix_dimension(accessor->type) != 0 && (accessor->byte_offset & 3u) != 0) {
        ga__ptr_set(&p, "/accessors/%u/byteOffset", index);
        ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_MATRIX_ALIGNMENT", p.text,
                   "Matrix accessors must be aligned to 4-byte boundaries.");
        check->link_errors++;
    }
}

/* ---- validation: data ----------------------------------------------------------------------- */

/* Sparse indices strictly increasing and < count. Returns true when they are usable. */
static bool check_sparse_indices(ga_check* check, uint32_t index, const ga_accessor* accessor, const ga_layout* layout)
{
    uint32_t before = check->data_errors;
    ga_ptr p;
    ga__ptr_set(&p, "/accessors/%u/sparse", index);
    for (uint32_t k = 0; k < layout->sparse_count; k++) {
        uint32_t value = load_index(layout->sparse_indices, layout->index_size, k);
        uint32_t previous = k ? load_index(layout->sparse_indices, layout->index_size, k - 1u) : 0;
        if (k > 0 && value <= previous) {
            ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_SPARSE_INDICES_NON_INCREASING", p.text,
                       "Accessor sparse indices element at index %u is less than or equal to previous: %u <= %u.",
                       k, value, previous);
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

/* Raw component value in the accessor's own domain (integers unnormalized). */
static double raw_component(const uint8_t* p, ga_component_type type)
{
    switch (type) {
    case GA_COMPONENT_BYTE: return (double)(int8_t)p[0];
    case GA_COMPONENT_UNSIGNED_BYTE: return (double)p[0];
    case GA_COMPONENT_SHORT: return (double)(int16_t)load_u16(p);
    case GA_COMPONENT_UNSIGNED_SHORT: return (double)load_u16(p);
    case GA_COMPONENT_UNSIGNED_INT: return (double)load_u32(p);
    default: return (double)load_f32(p);
    }
}

typedef struct ga_bounds {
    uint32_t components;
    double declared_min[16], declared_max[16];
    double actual_min[16], actual_max[16];
    bool seen[16];
    uint64_t below[16], above[16];
} ga_bounds;

/* Float min/max SHOULD be float32-rounded: compare against the rounded declaration. */
static double declared_bound(double value, ga_component_type type)
{
    return type == GA_COMPONENT_FLOAT ? (double)(float)value : value;
}

static void bounds_init(ga_bounds* bounds, const ga_accessor* accessor, uint32_t components)
{
    memset(bounds, 0, sizeof *bounds);
    bounds->components = components;
    for (uint32_t c = 0; c < components; c++) {
        bounds->declared_min[c] = declared_bound(accessor->min[c], accessor->component_type);
        bounds->declared_max[c] = declared_bound(accessor->max[c], accessor->component_type);
    }
}

static void bounds_add(ga_bounds* bounds, uint32_t c, double value)
{
    if (!bounds->seen[c] || value < bounds->actual_min[c]) bounds->actual_min[c] = value;
    if (!bounds->seen[c] || value > bounds->actual_max[c]) bounds->actual_max[c] = value;
    bounds->seen[c] = true;
    if (value < bounds->declared_min[c]) bounds->below[c]++;
    if (value > bounds->declared_max[c]) bounds->above[c]++;
}

static void report_invalid_float(ga_check* check, uint32_t index, uint64_t flat_index, double value)
{
    ga_ptr p;
    ga__ptr_set(&p, "/accessors/%u", index);
    ga__report(check->sink, GA_SEVERITY_ERROR, "ACCESSOR_INVALID_FLOAT", p.text,
               "Accessor element at index %" PRIu64 " is %s.", flat_index,
               isnan(value) ? "NaN" : (value > 0 ? "Infinity" : "-Infinity"));
    check->data_errors++;
}

static void report_bounds(ga_check* check, uint32_t index, const ga_accessor* accessor, const ga_bounds* bounds)
{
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
                   "Accessor contains %" PRIu64 " element(s) less than declared minimum value %.9g.",
                   bounds->below[c], bounds->declared_min[c]);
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

/* Reads element `e` (sparse applied, raw domain) into values[components]. `cursor` walks the
 * strictly increasing sparse indices alongside e. */
static void read_raw_element(const ga_layout* layout, ga_component_type type, uint32_t e, uint32_t* cursor,
                             double* values)
{
    const ga_shape* shape = &layout->shape;
    uint32_t components = shape->columns * shape->rows;
    if (*cursor < layout->sparse_count && load_index(layout->sparse_indices, layout->index_size, *cursor) == e) {
        const uint8_t* p = layout->sparse_values + (size_t)*cursor * components * shape->component_size;
        for (uint32_t j = 0; j < components; j++) values[j] = raw_component(p + j * shape->component_size, type);
        (*cursor)++;
        return;
    }
    if (!layout->base) {
        memset(values, 0, components * sizeof(double));
        return;
    }
    for (uint32_t c = 0; c < shape->columns; c++) {
        const uint8_t* column = layout->base + (size_t)e * layout->stride + (size_t)c * shape->column_stride;
        for (uint32_t r = 0; r < shape->rows; r++)
            values[c * shape->rows + r] = raw_component(column + r * shape->component_size, type);
    }
}

/* Fast path for the common case: float data without sparse substitution. Returns true when every
 * value is finite and matches the declared min/max exactly, i.e. when check_elements would report
 * nothing; on any anomaly it returns false and the exact (slow) path below reports it. */
/* True when some of the n packed floats at p is NaN or infinite (exponent bits all ones). Adding
 * 1 << 23 to the masked exponent carries into bit 31 exactly for those, so one OR accumulates the
 * answer: four floats per step with SSE2, with a scalar tail. */
static bool any_non_finite(const uint8_t* p, size_t n) {
    uint32_t carry = 0;
    size_t i = 0;
#if defined(__SSE2__) && !defined(GA_NO_SIMD)
    const __m128i exponent = _mm_set1_epi32(0x7F800000);
    const __m128i one = _mm_set1_epi32(0x00800000);
    __m128i acc = _mm_setzero_si128();
    for (; i + 4 <= n; i += 4) {
        __m128i bits = _mm_loadu_si128((const __m128i*)(const void*)(p + 4u * i));
        acc = _mm_or_si128(acc, _mm_add_epi32(_mm_and_si128(bits, exponent), one));
    }
    carry = (uint32_t)_mm_movemask_ps(_mm_castsi128_ps(acc));
#endif
    for (; i < n; i++) {
        uint32_t bits;
        memcpy(&bits, p + 4u * i, 4);
        carry |= ((bits & 0x7F800000u) + 0x00800000u) >> 31;
    }
    return carry != 0;
}

static bool float_elements_clean(const ga_accessor* accessor, const ga_layout* layout, uint32_t components)
{
    const ga_shape* shape = &layout->shape;
    float lo[16], hi[16];
    uint32_t non_finite = 0;
    /* Float columns are never padded (4-byte components), so an element is `components` floats. */
    if (layout->sparse_count || !layout->base || layout->count == 0 || shape->columns * shape->rows != components ||
        shape->column_stride != shape->rows * 4u)
        return false;
    for (uint32_t j = 0; j < components; j++) {
        memcpy(&lo[j], layout->base + 4u * j, 4);
        hi[j] = lo[j];
    }
    bool bounds = accessor->has_min || accessor->has_max;
    if (layout->stride == (uint64_t)components * 4u) {
        /* Tightly packed: one flat pass, branch-free so the compiler can vectorize it. */
        size_t n = (size_t)layout->count * components;
        const uint8_t* p = layout->base;
        if (any_non_finite(p, n)) return false;
        for (size_t i = 0; bounds && i < n; i += components) {
            for (uint32_t j = 0; j < components; j++) {
                float v;
                memcpy(&v, p + 4u * (i + j), 4);
                lo[j] = v < lo[j] ? v : lo[j];
                hi[j] = v > hi[j] ? v : hi[j];
            }
        }
    } else {
        for (uint32_t e = 0; e < layout->count; e++) {
            const uint8_t* p = layout->base + (size_t)e * layout->stride;
            for (uint32_t j = 0; j < components; j++) {
                uint32_t bits;
                float v;
                memcpy(&bits, p + 4u * j, 4);
                memcpy(&v, p + 4u * j, 4);
                non_finite |= (bits & 0x7F800000u) == 0x7F800000u;
                lo[j] = v < lo[j] ? v : lo[j];
                hi[j] = v > hi[j] ? v : hi[j];
            }
        }
        if (non_finite) return false;
    }
    for (uint32_t j = 0; j < components; j++) {
        if (accessor->has_min && (double)lo[j] != declared_bound(accessor->min[j], GA_COMPONENT_FLOAT)) return false;
        if (accessor->has_max && (double)hi[j] != declared_bound(accessor->max[j], GA_COMPONENT_FLOAT)) return false;
    }
    return true;
}

static void check_elements(ga_check* check, uint32_t index, const ga_accessor* accessor, const ga_layout* layout)
{
    bool is_float = accessor->component_type == GA_COMPONENT_FLOAT;
    uint32_t components = ga_accessor_components(accessor->type);
    uint32_t cursor = 0;
    double values[16];
    ga_bounds bounds;
    if (!is_float && !accessor->has_min && !accessor->has_max) return;
    if (is_float && float_elements_clean(accessor, layout, components)) return;
    bounds_init(&bounds, accessor, components);
    for (uint32_t e = 0; e < layout->count; e++) {
        read_raw_element(layout, accessor->component_type, e, &cursor, values);
        for (uint32_t j = 0; j < components; j++) {
            if (!isfinite(values[j])) {
                report_invalid_float(check, index, (uint64_t)e * components + j, values[j]);
                continue;
            }
            bounds_add(&bounds, j, values[j]);
        }
    }
    report_bounds(check, index, accessor, &bounds);
}

static void check_accessor_data(ga_check* check, uint32_t index, const ga_accessor* accessor)
{
    ga_layout layout;
    /* the validator skips accessors without any data (no view and no sparse): all zeros */
    if (accessor->buffer_view < 0 && accessor->sparse.count == 0) return;
    /* unloaded buffers make the layout unresolvable: nothing to read, nothing to check */
    if (resolve_layout(check->document, accessor, &layout) != GA_SUCCESS) return;
    if (layout.sparse_count && !check_sparse_indices(check, index, accessor, &layout)) return;
    check_elements(check, index, accessor, &layout);
}

static void check_accessor(ga_check* check, uint32_t index)
{
    const ga_accessor* accessor = &check->document->accessors[index];
    uint32_t before = check->link_errors;
    ga_shape shape;
    if (accessor->count == 0 || !accessor_shape(accessor->type, accessor->component_type, &shape))
        return;  /* schema errors, reported by the parser */
    check_structure_flags(check, index, accessor);
    bool ok = check->link_errors == before;
    if (accessor->buffer_view >= 0) ok = check_base_structure(check, index, accessor, &shape) && ok;
    if (accessor->sparse.count > 0) ok = check_sparse_structure(check, index, accessor, &shape) && ok;
    if (ok) check_accessor_data(check, index, accessor);
}

ga_result ga__check_accessors(const ga_document* document, ga_diag_sink* sink)
{
    ga_check check;
    check.document = document;
    check.sink = sink;
    check.link_errors = 0;
    check.data_errors = 0;
    for (uint32_t i = 0; i < document->accessor_count; i++) check_accessor(&check, i);
    if (check.link_errors) return GA_ERROR_INVALID_GLTF;
    return check.data_errors ? GA_ERROR_INVALID_DATA : GA_SUCCESS;
}
