/* The one accessor element reader (see accessor_reader.h): shapes, the view range check, the
 * component decoder and the element reads, random, bulk and sequential. */
#include "model/accessor_reader.h"

#include <math.h>

/* ---- element shape -------------------------------------------------------------------------- */

static uint32_t ga__r_align4(uint32_t value) { return (value + 3u) & ~3u; }

uint32_t ga__matrix_dimension(ga_accessor_type type) {
    switch (type) {
    case GA_TYPE_MAT2: return 2;
    case GA_TYPE_MAT3: return 3;
    case GA_TYPE_MAT4: return 4;
    default: return 0;
    }
}

bool ga__accessor_shape(ga_accessor_type type, ga_component_type component_type, ga_accessor_shape* shape) {
    uint32_t size = ga_component_size(component_type);
    uint32_t components = ga_accessor_components(type);
    uint32_t dimension = ga__matrix_dimension(type);
    if (size == 0 || components == 0) return false;
    shape->component_size = size;
    if (dimension != 0) {
        shape->columns = dimension;
        shape->rows = dimension;
        shape->column_stride = ga__r_align4(dimension * size);
    } else {
        shape->columns = 1;
        shape->rows = components;
        shape->column_stride = components * size;
    }
    return true;
}

bool ga__strided_length(uint64_t stride, uint32_t count, uint32_t last_length, uint64_t* out) {
    uint64_t body;
    if (count == 0) {
        *out = 0;
        return true;
    }
    return ga__mul_u64(stride, (uint64_t)count - 1u, &body) && ga__add_u64(body, last_length, out);
}

const uint8_t* ga__view_range(const ga_document* document, int32_t view, uint64_t offset, uint64_t length) {
    if (view < 0 || (uint32_t)view >= document->buffer_view_count || !document->buffer_views) return NULL;
    const ga_buffer_view* v = &document->buffer_views[view];
    if (!v->data || !ga__range_fits(offset, length, v->byte_length)) return NULL;
    return v->data + offset;
}

/* ---- the component decoder ------------------------------------------------------------------ */

static inline uint16_t ga__r_u16(const uint8_t* p) { return (uint16_t)(p[0] | (p[1] << 8)); }

static inline uint32_t ga__r_u32(const uint8_t* p) {
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

static inline float ga__r_f32(const uint8_t* p) {
    uint32_t bits = ga__r_u32(p);
    float value;
    memcpy(&value, &bits, sizeof value);
    return value;
}

/* The component decoder, one definition instantiated for float (the runtime's arithmetic) and
 * double (the validator's: normalized values divided in double, raw values exact). Per type, so
 * the type switch of a bulk read sits outside its loops. Signed normalized values clamp at -1;
 * UNSIGNED_INT cannot be normalized (ACCESSOR_NORMALIZED_INVALID): always numeric. */
#define GA_R_DECODERS(T, NAME, MAX)                                                                                    \
    static inline T ga__r_##NAME##_i8(const uint8_t* p, bool n) {                                                      \
        T value = (T)(int8_t)p[0];                                                                                     \
        return n ? MAX(value / (T)127, (T)-1) : value;                                                                 \
    }                                                                                                                  \
    static inline T ga__r_##NAME##_u8(const uint8_t* p, bool n) {                                                      \
        T value = (T)p[0];                                                                                             \
        return n ? value / (T)255 : value;                                                                             \
    }                                                                                                                  \
    static inline T ga__r_##NAME##_i16(const uint8_t* p, bool n) {                                                     \
        T value = (T)(int16_t)ga__r_u16(p);                                                                            \
        return n ? MAX(value / (T)32767, (T)-1) : value;                                                               \
    }                                                                                                                  \
    static inline T ga__r_##NAME##_u16(const uint8_t* p, bool n) {                                                     \
        T value = (T)ga__r_u16(p);                                                                                     \
        return n ? value / (T)65535 : value;                                                                           \
    }                                                                                                                  \
    static inline T ga__r_##NAME##_u32(const uint8_t* p, bool n) {                                                     \
        (void)n;                                                                                                       \
        return (T)ga__r_u32(p);                                                                                        \
    }                                                                                                                  \
    static inline T ga__r_##NAME##_f32(const uint8_t* p, bool n) {                                                     \
        (void)n;                                                                                                       \
        return (T)ga__r_f32(p);                                                                                        \
    }                                                                                                                  \
    T ga__component_##NAME(const uint8_t* p, ga_component_type type, bool normalized) {                                \
        switch (type) {                                                                                                \
        case GA_COMPONENT_BYTE: return ga__r_##NAME##_i8(p, normalized);                                               \
        case GA_COMPONENT_UNSIGNED_BYTE: return ga__r_##NAME##_u8(p, normalized);                                      \
        case GA_COMPONENT_SHORT: return ga__r_##NAME##_i16(p, normalized);                                             \
        case GA_COMPONENT_UNSIGNED_SHORT: return ga__r_##NAME##_u16(p, normalized);                                    \
        case GA_COMPONENT_UNSIGNED_INT: return ga__r_##NAME##_u32(p, normalized);                                      \
        case GA_COMPONENT_FLOAT: return ga__r_##NAME##_f32(p, normalized);                                             \
        default: return (T)0;                                                                                          \
        }                                                                                                              \
    }

GA_R_DECODERS(float, float, fmaxf)
GA_R_DECODERS(double, double, fmax)

double ga__component_raw(const uint8_t* p, ga_component_type type) { return ga__component_double(p, type, false); }

/* ---- resolving an accessor ------------------------------------------------------------------ */

static bool ga__r_resolve_base(const ga_document* d, const ga_accessor* a, const ga_accessor_shape* shape,
                               const uint8_t** base, uint64_t* stride) {
    uint64_t length;
    *base = NULL;
    *stride = ga__shape_size(shape);
    if (a->buffer_view < 0) return true;
    if ((uint32_t)a->buffer_view >= d->buffer_view_count || !d->buffer_views) return false;
    const ga_buffer_view* view = &d->buffer_views[a->buffer_view];
    if (view->byte_stride != 0) {
        if (view->byte_stride < ga__shape_length(shape)) return false;
        *stride = view->byte_stride;
    }
    if (!ga__strided_length(*stride, a->count, ga__shape_length(shape), &length)) return false;
    *base = ga__view_range(d, a->buffer_view, a->byte_offset, length);
    return *base != NULL;
}

static bool ga__r_resolve_sparse(const ga_document* d, const ga_accessor* a, ga_accessor_reader* r) {
    const ga_accessor_sparse* sparse = &a->sparse;
    uint64_t value_size = (uint64_t)r->components * r->shape.component_size;
    r->sparse_count = sparse->count;
    if (sparse->count == 0) return true;
    if (sparse->count > a->count) return false;
    switch (sparse->indices_component_type) {
    case GA_COMPONENT_UNSIGNED_BYTE: r->index_size = 1; break;
    case GA_COMPONENT_UNSIGNED_SHORT: r->index_size = 2; break;
    case GA_COMPONENT_UNSIGNED_INT: r->index_size = 4; break;
    default: return false;
    }
    /* counts are 32-bit and sizes <= 64: these products cannot overflow 64 bits */
    r->sparse_indices = ga__view_range(d, sparse->indices_buffer_view, sparse->indices_byte_offset,
                                       (uint64_t)r->index_size * sparse->count);
    r->sparse_values =
        ga__view_range(d, sparse->values_buffer_view, sparse->values_byte_offset, value_size * sparse->count);
    return r->sparse_indices && r->sparse_values;
}

ga_result ga__reader_init(ga_accessor_reader* r, const ga_document* d, const ga_accessor* a) {
    memset(r, 0, sizeof *r);
    r->accessor = a;
    if (!ga__accessor_shape(a->type, a->component_type, &r->shape)) return GA_ERROR_INVALID_DATA;
    r->component_type = a->component_type;
    r->normalized = a->normalized != 0;
    r->count = a->count;
    r->components = r->shape.columns * r->shape.rows;
    if (!ga__r_resolve_base(d, a, &r->shape, &r->base, &r->stride)) return GA_ERROR_INVALID_DATA;
    if (!ga__r_resolve_sparse(d, a, r)) return GA_ERROR_INVALID_DATA;
    return GA_SUCCESS;
}

const uint8_t* ga__reader_base(const ga_document* d, const ga_accessor* a, uint64_t* stride) {
    ga_accessor_shape shape;
    const uint8_t* base;
    uint64_t element_stride;
    if (!d || !a || !ga__accessor_shape(a->type, a->component_type, &shape)) return NULL;
    if (!ga__r_resolve_base(d, a, &shape, &base, &element_stride) || !base) return NULL;
    if (stride) *stride = element_stride;
    return base;
}

/* ---- decoding loops: the component-type switch sits outside the per-element loops ----------- */

typedef float (*ga_float_decoder)(const uint8_t* p, bool normalized);

static inline void ga__r_decode_shaped(const uint8_t* base, uint64_t stride, uint32_t count,
                                       const ga_accessor_shape* shape, ga_float_decoder decode, bool normalized,
                                       float* out) {
    for (uint32_t e = 0; e < count; e++) {
        const uint8_t* element = base + (size_t)e * stride;
        for (uint32_t c = 0; c < shape->columns; c++) {
            const uint8_t* p = element + (size_t)c * shape->column_stride;
            for (uint32_t k = 0; k < shape->rows; k++) *out++ = decode(p + k * shape->component_size, normalized);
        }
    }
}

static bool ga__r_little_endian(void) {
    const uint16_t probe = 1;
    uint8_t first;
    memcpy(&first, &probe, 1);
    return first == 1;
}

static void ga__r_decode_elements(const uint8_t* base, uint64_t stride, uint32_t count, const ga_accessor_shape* shape,
                                  ga_component_type type, bool normalized, float* out) {
    /* tightly packed floats are already the output format */
    if (type == GA_COMPONENT_FLOAT && stride == ga__shape_size(shape) && ga__r_little_endian()) {
        memcpy(out, base, (size_t)count * (size_t)stride); /* fits: the view range check bounds it */
        return;
    }
    switch (type) {
    case GA_COMPONENT_BYTE: ga__r_decode_shaped(base, stride, count, shape, ga__r_float_i8, normalized, out); break;
    case GA_COMPONENT_UNSIGNED_BYTE:
        ga__r_decode_shaped(base, stride, count, shape, ga__r_float_u8, normalized, out);
        break;
    case GA_COMPONENT_SHORT: ga__r_decode_shaped(base, stride, count, shape, ga__r_float_i16, normalized, out); break;
    case GA_COMPONENT_UNSIGNED_SHORT:
        ga__r_decode_shaped(base, stride, count, shape, ga__r_float_u16, normalized, out);
        break;
    case GA_COMPONENT_UNSIGNED_INT:
        ga__r_decode_shaped(base, stride, count, shape, ga__r_float_u32, normalized, out);
        break;
    case GA_COMPONENT_FLOAT: ga__r_decode_shaped(base, stride, count, shape, ga__r_float_f32, normalized, out); break;
    default: break;
    }
}

/* Sparse values are tightly packed: one column of components * component_size bytes. */
static const uint8_t* ga__r_sparse_value(const ga_accessor_reader* r, uint32_t position) {
    return r->sparse_values + (size_t)position * r->components * r->shape.component_size;
}

static void ga__r_decode_sparse_value(const ga_accessor_reader* r, uint32_t position, float* out) {
    ga_accessor_shape flat = r->shape;
    flat.rows = r->components;
    flat.columns = 1;
    flat.column_stride = flat.rows * flat.component_size;
    ga__r_decode_elements(ga__r_sparse_value(r, position), flat.column_stride, 1, &flat, r->component_type,
                          r->normalized, out);
}

/* Position of `index` in the (strictly increasing) sparse indices, or -1. Memory-safe even if the
 * indices are not sorted. */
static int64_t ga__r_sparse_find(const ga_accessor_reader* r, uint32_t index) {
    uint32_t low = 0, high = r->sparse_count;
    while (low < high) {
        uint32_t middle = low + (high - low) / 2u;
        uint32_t value = ga__read_index(r->sparse_indices, r->index_size, middle);
        if (value == index) return middle;
        if (value < index) low = middle + 1u;
        else high = middle;
    }
    return -1;
}

void ga__reader_read(const ga_accessor_reader* r, uint32_t index, float* out) {
    int64_t position = r->sparse_count ? ga__r_sparse_find(r, index) : -1;
    if (position >= 0) {
        ga__r_decode_sparse_value(r, (uint32_t)position, out);
    } else if (r->base) {
        ga__r_decode_elements(r->base + (size_t)index * r->stride, r->stride, 1, &r->shape, r->component_type,
                              r->normalized, out);
    } else {
        memset(out, 0, r->components * sizeof(float));
    }
}

ga_result ga__reader_unpack(const ga_accessor_reader* r, float* out) {
    if (r->base) ga__r_decode_elements(r->base, r->stride, r->count, &r->shape, r->component_type, r->normalized, out);
    else memset(out, 0, (size_t)r->count * r->components * sizeof(float));
    /* overwrite the sparse elements; an index >= count is refused here even if load checked it */
    for (uint32_t k = 0; k < r->sparse_count; k++) {
        uint32_t index = ga__read_index(r->sparse_indices, r->index_size, k);
        if (index >= r->count) return GA_ERROR_INVALID_DATA;
        ga__r_decode_sparse_value(r, k, out + (size_t)index * r->components);
    }
    return GA_SUCCESS;
}

/* ---- sequential reads ----------------------------------------------------------------------- */

/* The sparse value replacing element cursor->next, or NULL; consumes the entries up to it. */
static inline const uint8_t* ga__r_next_sparse(const ga_accessor_reader* r, ga_reader_cursor* cursor) {
    while (cursor->sparse_next < r->sparse_count) {
        uint32_t at = ga__read_index(r->sparse_indices, r->index_size, cursor->sparse_next);
        if (at > cursor->next) break;
        cursor->sparse_next++;
        if (at == cursor->next) return ga__r_sparse_value(r, cursor->sparse_next - 1u);
    }
    return NULL;
}

static inline bool ga__r_normalize(const ga_accessor_reader* r, uint32_t flags) {
    if (flags & GA_READ_RAW) return false;
    return (flags & GA_READ_NORMALIZE) || r->normalized;
}

/* The element bytes the cursor reads next, NULL for zeros; *packed when they are a sparse value
 * (one packed column). Advances the cursor. */
static inline const uint8_t* ga__r_next_element(const ga_accessor_reader* r, ga_reader_cursor* cursor, bool* packed) {
    const uint8_t* sparse = r->sparse_count ? ga__r_next_sparse(r, cursor) : NULL;
    uint32_t index = cursor->next++;
    *packed = sparse != NULL;
    if (sparse) return sparse;
    return r->base ? r->base + (size_t)index * r->stride : NULL;
}

/* One element's components, decoded by `decode(p, normalized)`; the caller switches on the type
 * outside these loops. */
#define GA_DECODE_ELEMENT(element, packed, shape, components, decode, normalized, out)                                 \
    do {                                                                                                               \
        uint32_t size_ = (shape).component_size;                                                                       \
        if (packed) {                                                                                                  \
            for (uint32_t j_ = 0; j_ < (components); j_++) (out)[j_] = decode((element) + j_ * size_, normalized);     \
            break;                                                                                                     \
        }                                                                                                              \
        for (uint32_t c_ = 0; c_ < (shape).columns; c_++) {                                                            \
            const uint8_t* column_ = (element) + (size_t)c_ * (shape).column_stride;                                   \
            for (uint32_t k_ = 0; k_ < (shape).rows; k_++)                                                             \
                (out)[c_ * (shape).rows + k_] = decode(column_ + k_ * size_, normalized);                              \
        }                                                                                                              \
    } while (0)

/* The sequential reads, for both decoder families. */
#define GA_R_NEXT(T, NAME)                                                                                             \
    void ga__reader_next_##NAME(const ga_accessor_reader* r, ga_reader_cursor* cursor, uint32_t flags, T* out) {       \
        bool packed;                                                                                                   \
        const uint8_t* element = ga__r_next_element(r, cursor, &packed);                                               \
        bool n = ga__r_normalize(r, flags);                                                                            \
        const ga_accessor_shape* shape = &r->shape;                                                                    \
        uint32_t components = r->components;                                                                           \
        if (!element) {                                                                                                \
            for (uint32_t j = 0; j < components; j++) out[j] = (T)0;                                                   \
            return;                                                                                                    \
        }                                                                                                              \
        switch (r->component_type) {                                                                                   \
        case GA_COMPONENT_BYTE:                                                                                        \
            GA_DECODE_ELEMENT(element, packed, *shape, components, ga__r_##NAME##_i8, n, out);                         \
            break;                                                                                                     \
        case GA_COMPONENT_UNSIGNED_BYTE:                                                                               \
            GA_DECODE_ELEMENT(element, packed, *shape, components, ga__r_##NAME##_u8, n, out);                         \
            break;                                                                                                     \
        case GA_COMPONENT_SHORT:                                                                                       \
            GA_DECODE_ELEMENT(element, packed, *shape, components, ga__r_##NAME##_i16, n, out);                        \
            break;                                                                                                     \
        case GA_COMPONENT_UNSIGNED_SHORT:                                                                              \
            GA_DECODE_ELEMENT(element, packed, *shape, components, ga__r_##NAME##_u16, n, out);                        \
            break;                                                                                                     \
        case GA_COMPONENT_UNSIGNED_INT:                                                                                \
            GA_DECODE_ELEMENT(element, packed, *shape, components, ga__r_##NAME##_u32, n, out);                        \
            break;                                                                                                     \
        default: GA_DECODE_ELEMENT(element, packed, *shape, components, ga__r_##NAME##_f32, n, out); break;            \
        }                                                                                                              \
    }

GA_R_NEXT(float, float)
GA_R_NEXT(double, double)
