/* The glTF writer: nodes, scenes and node animations into a GLB (memory, callback or atomic file). */
#include "core/internal.h"
#include "io/platform.h"

#include <math.h>
#include <stdio.h>

/* ---- the writer's model --------------------------------------------------------------------- */

typedef struct ga_w_node {
    const char* name;                        /* NULL: no name */
    float translation[3], rotation[4], scale[3];
    bool has_translation, has_rotation, has_scale;
    bool is_scene_root;
    int32_t parent, first_child, last_child, next_sibling;
    uint32_t mark;                           /* scratch for ga_writer_add_scene: last check's epoch */
} ga_w_node;

typedef struct ga_w_scene {
    const char* name;
    const uint32_t* roots;
    uint32_t root_count;
} ga_w_scene;

typedef struct ga_w_animation {
    const char* name;
    uint32_t channel_count;
    int32_t first_channel, last_channel;
} ga_w_animation;

typedef struct ga_w_channel {
    uint32_t node;
    ga_path path;
    ga_interpolation interpolation;
    uint32_t input, output;                  /* accessors */
    int32_t next;                            /* next channel of the same animation, -1 = last */
} ga_w_channel;

/* One accessor with its own bufferView (accessor i uses bufferView i). */
typedef struct ga_w_accessor {
    size_t byte_offset, byte_length;
    uint32_t count;
    ga_component_type component_type;
    ga_accessor_type type;
    bool normalized, has_bounds;
    float min, max;                          /* SCALAR bounds (input accessors) */
} ga_w_accessor;

typedef struct ga_w_bytes {
    uint8_t* data;
    size_t length, capacity;
} ga_w_bytes;

struct ga_writer {
    ga_allocator allocator;
    ga_arena arena;                          /* names and scene root lists */
    ga_w_node* nodes;           uint32_t node_count, node_capacity;
    ga_w_scene* scenes;         uint32_t scene_count, scene_capacity;
    ga_w_animation* animations; uint32_t animation_count, animation_capacity;
    ga_w_channel* channels;     uint32_t channel_count, channel_capacity;
    ga_w_accessor* accessors;   uint32_t accessor_count, accessor_capacity;
    ga_w_bytes bin;                          /* the BIN chunk */
    uint32_t default_scene;
    uint32_t mark_epoch;                     /* incremented by every root check */
};

enum { GA_W_MAX_ITEMS = 1u << 30 };
static const uint64_t GA_W_MAX_GLB = 0xFFFFFFFCu;

/* ---- small helpers -------------------------------------------------------------------------- */

/* Returns `items` with room for one more than `count`, reallocated when full; NULL on failure. */
static void* ga__w_grow(const ga_allocator* a, void* items, uint32_t count, uint32_t* capacity, size_t item_size) {
    if (count < *capacity) return items;
    if (count >= GA_W_MAX_ITEMS) return NULL;
    uint32_t new_capacity = *capacity ? *capacity * 2 : 8;
    void* grown = ga__alloc_array(a, new_capacity, item_size);
    if (!grown) return NULL;
    if (items) {
        memcpy(grown, items, (size_t)count * item_size);
        ga__free(a, items);
    }
    *capacity = new_capacity;
    return grown;
}

static bool ga__w_bytes_reserve(const ga_allocator* a, ga_w_bytes* bytes, size_t extra) {
    size_t needed;
    if (__builtin_add_overflow(bytes->length, extra, &needed)) return false;
    if (needed <= bytes->capacity) return true;
    size_t capacity = bytes->capacity ? bytes->capacity : 1024;
    while (capacity < needed) {
        if (capacity > SIZE_MAX / 2) return false;
        capacity *= 2;
    }
    uint8_t* grown = (uint8_t*)ga__alloc(a, capacity);
    if (!grown) return false;
    if (bytes->data) {
        memcpy(grown, bytes->data, bytes->length);
        ga__free(a, bytes->data);
    }
    bytes->data = grown;
    bytes->capacity = capacity;
    return true;
}

static bool ga__w_bytes_append(const ga_allocator* a, ga_w_bytes* bytes, const void* data, size_t size) {
    if (!ga__w_bytes_reserve(a, bytes, size)) return false;
    if (size) memcpy(bytes->data + bytes->length, data, size);
    bytes->length += size;
    return true;
}

static void ga__w_put_u32_le(uint8_t* out, uint32_t value) {
    out[0] = (uint8_t)value;
    out[1] = (uint8_t)(value >> 8);
    out[2] = (uint8_t)(value >> 16);
    out[3] = (uint8_t)(value >> 24);
}

static bool ga__w_all_finite(const float* values, size_t count) {
    for (size_t i = 0; i < count; ++i) {
        if (!isfinite(values[i])) return false;
    }
    return true;
}

static bool ga__w_is_unit_quaternion(const float q[4]) {
    double length = sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2] + (double)q[3] * q[3]);
    return fabs(length - 1.0) <= 1e-3;
}

/* Length of the UTF-8 sequence starting at s (valid, shortest form, no surrogates), 0 if invalid. */
static size_t ga__w_utf8_sequence(const unsigned char* s) {
    if (s[0] < 0x80) return 1;
    size_t length = s[0] >= 0xF0 ? 4 : s[0] >= 0xE0 ? 3 : s[0] >= 0xC2 ? 2 : 0;
    if (length == 0 || s[0] > 0xF4) return 0;
    uint32_t code = s[0] & (0x7Fu >> length);
    for (size_t i = 1; i < length; ++i) {
        if ((s[i] & 0xC0) != 0x80) return 0;
        code = (code << 6) | (s[i] & 0x3Fu);
    }
    if ((length == 3 && code < 0x800) || (length == 4 && (code < 0x10000 || code > 0x10FFFF))) return 0;
    if (code >= 0xD800 && code <= 0xDFFF) return 0;
    return length;
}

static bool ga__w_is_utf8(const char* text) {
    const unsigned char* s = (const unsigned char*)text;
    while (*s) {
        size_t length = ga__w_utf8_sequence(s);
        if (length == 0) return false;
        s += length;
    }
    return true;
}

/* Copies an optional name into the arena; *out stays NULL for a NULL name. */
static ga_result ga__w_copy_name(ga_writer* w, const char* name, const char** out) {
    *out = NULL;
    if (!name) return GA_SUCCESS;
    if (!ga__w_is_utf8(name)) return GA_ERROR_INVALID_ARGUMENT;
    *out = ga__arena_strndup(&w->arena, name, strlen(name));
    return *out ? GA_SUCCESS : GA_ERROR_OUT_OF_MEMORY;
}

/* ---- create / free -------------------------------------------------------------------------- */

ga_result ga_writer_create(const ga_allocator* allocator, ga_writer** out_writer) {
    if (!out_writer) return GA_ERROR_INVALID_ARGUMENT;
    *out_writer = NULL;
    ga_allocator a = ga__allocator_or_default(allocator);
    ga_writer* w = (ga_writer*)ga__alloc(&a, sizeof *w);
    if (!w) return GA_ERROR_OUT_OF_MEMORY;
    memset(w, 0, sizeof *w);
    w->allocator = a;
    ga__arena_init(&w->arena, &a);
    *out_writer = w;
    return GA_SUCCESS;
}

void ga_writer_free(ga_writer* writer) {
    if (!writer) return;
    ga_allocator a = writer->allocator;
    ga__arena_free(&writer->arena);
    ga__free(&a, writer->nodes);
    ga__free(&a, writer->scenes);
    ga__free(&a, writer->animations);
    ga__free(&a, writer->channels);
    ga__free(&a, writer->accessors);
    ga__free(&a, writer->bin.data);
    ga__free(&a, writer);
}

void ga_writer_free_memory(const ga_allocator* allocator, void* data) {
    ga_allocator a = ga__allocator_or_default(allocator);
    ga__free(&a, data);
}

/* ---- nodes and scenes ----------------------------------------------------------------------- */

static bool ga__w_node_values_ok(const float* t, const float* r, const float* s) {
    if (t && !ga__w_all_finite(t, 3)) return false;
    if (s && !ga__w_all_finite(s, 3)) return false;
    return !r || (ga__w_all_finite(r, 4) && ga__w_is_unit_quaternion(r));
}

ga_result ga_writer_add_node(ga_writer* writer, const char* name, const float translation[3],
                             const float rotation[4], const float scale[3], uint32_t* out_node) {
    if (!writer || !ga__w_node_values_ok(translation, rotation, scale)) return GA_ERROR_INVALID_ARGUMENT;
    ga_w_node node = {NULL, {0, 0, 0}, {0, 0, 0, 1}, {1, 1, 1}, false, false, false, false, -1, -1, -1, -1, 0};
    ga_result result = ga__w_copy_name(writer, name, &node.name);
    if (result != GA_SUCCESS) return result;
    if (translation) memcpy(node.translation, translation, sizeof node.translation);
    if (rotation) memcpy(node.rotation, rotation, sizeof node.rotation);
    if (scale) memcpy(node.scale, scale, sizeof node.scale);
    node.has_translation = translation != NULL;
    node.has_rotation = rotation != NULL;
    node.has_scale = scale != NULL;
    void* grown = ga__w_grow(&writer->allocator, writer->nodes, writer->node_count, &writer->node_capacity, sizeof node);
    if (!grown) return GA_ERROR_OUT_OF_MEMORY;
    writer->nodes = (ga_w_node*)grown;
    if (out_node) *out_node = writer->node_count;
    writer->nodes[writer->node_count++] = node;
    return GA_SUCCESS;
}

/* 1 when `ancestor` is `node` or one of its ancestors. */
static bool ga__w_is_ancestor(const ga_writer* w, uint32_t ancestor, uint32_t node) {
    int32_t current = (int32_t)node;
    while (current >= 0) {
        if ((uint32_t)current == ancestor) return true;
        current = w->nodes[current].parent;
    }
    return false;
}

ga_result ga_writer_add_child(ga_writer* writer, uint32_t parent, uint32_t child) {
    if (!writer || parent >= writer->node_count || child >= writer->node_count) return GA_ERROR_INVALID_ARGUMENT;
    ga_w_node* c = &writer->nodes[child];
    if (c->parent >= 0 || c->is_scene_root || ga__w_is_ancestor(writer, child, parent)) return GA_ERROR_INVALID_ARGUMENT;
    ga_w_node* p = &writer->nodes[parent];
    c->parent = (int32_t)parent;
    if (p->last_child >= 0) writer->nodes[p->last_child].next_sibling = (int32_t)child;
    else p->first_child = (int32_t)child;
    p->last_child = (int32_t)child;
    return GA_SUCCESS;
}

/* Roots must be in range, parentless and distinct (checked with node marks of a new epoch). */
static bool ga__w_roots_ok(ga_writer* w, const uint32_t* roots, uint32_t count) {
    if (++w->mark_epoch == 0) {   /* wrapped: clear the old marks */
        for (uint32_t i = 0; i < w->node_count; ++i) w->nodes[i].mark = 0;
        w->mark_epoch = 1;
    }
    uint32_t mark = w->mark_epoch;
    for (uint32_t i = 0; i < count; ++i) {
        if (roots[i] >= w->node_count) return false;
        ga_w_node* node = &w->nodes[roots[i]];
        if (node->parent >= 0 || node->mark == mark) return false;
        node->mark = mark;
    }
    return true;
}

ga_result ga_writer_add_scene(ga_writer* writer, const char* name, const uint32_t* roots,
                              uint32_t root_count, uint32_t* out_scene) {
    if (!writer || (root_count && !roots)) return GA_ERROR_INVALID_ARGUMENT;
    if (!ga__w_roots_ok(writer, roots, root_count)) return GA_ERROR_INVALID_ARGUMENT;
    ga_w_scene scene = {NULL, NULL, root_count};
    ga_result result = ga__w_copy_name(writer, name, &scene.name);
    if (result != GA_SUCCESS) return result;
    uint32_t* copy = (uint32_t*)ga__arena_array(&writer->arena, root_count, sizeof *copy);
    void* grown = ga__w_grow(&writer->allocator, writer->scenes, writer->scene_count, &writer->scene_capacity,
                         sizeof scene);
    if (!copy || !grown) return GA_ERROR_OUT_OF_MEMORY;
    writer->scenes = (ga_w_scene*)grown;
    for (uint32_t i = 0; i < root_count; ++i) {
        copy[i] = roots[i];
        writer->nodes[roots[i]].is_scene_root = true;
    }
    scene.roots = copy;
    if (out_scene) *out_scene = writer->scene_count;
    writer->scenes[writer->scene_count++] = scene;
    return GA_SUCCESS;
}

ga_result ga_writer_set_default_scene(ga_writer* writer, uint32_t scene) {
    if (!writer || scene >= writer->scene_count) return GA_ERROR_INVALID_ARGUMENT;
    writer->default_scene = scene;
    return GA_SUCCESS;
}

/* ---- animations ----------------------------------------------------------------------------- */

ga_result ga_writer_add_animation(ga_writer* writer, const char* name, uint32_t* out_animation) {
    if (!writer) return GA_ERROR_INVALID_ARGUMENT;
    ga_w_animation animation = {NULL, 0, -1, -1};
    ga_result result = ga__w_copy_name(writer, name, &animation.name);
    if (result != GA_SUCCESS) return result;
    void* grown = ga__w_grow(&writer->allocator, writer->animations, writer->animation_count,
                         &writer->animation_capacity, sizeof animation);
    if (!grown) return GA_ERROR_OUT_OF_MEMORY;
    writer->animations = (ga_w_animation*)grown;
    if (out_animation) *out_animation = writer->animation_count;
    writer->animations[writer->animation_count++] = animation;
    return GA_SUCCESS;
}

static uint32_t ga__w_path_components(ga_path path) {
    return path == GA_PATH_ROTATION ? 4u : 3u;
}

static uint32_t ga__w_element_count(const ga_writer_channel* c) {
    return c->interpolation == GA_INTERPOLATION_CUBICSPLINE ? 3u * c->key_count : c->key_count;
}

static ga_component_type ga__w_storage(const ga_writer_channel* c) {
    return c->component_type == GA_COMPONENT_NONE ? GA_COMPONENT_FLOAT : c->component_type;
}

/* The value range a storage type can hold: false when it is not allowed for the path. */
static bool ga__w_storage_range(ga_path path, ga_component_type type, float* lo, float* hi) {
    *lo = -1.0f;
    *hi = 1.0f;
    if (type == GA_COMPONENT_FLOAT) {
        *lo = -INFINITY;
        *hi = INFINITY;
        return true;
    }
    if (path != GA_PATH_ROTATION) return false;
    if (type == GA_COMPONENT_UNSIGNED_BYTE || type == GA_COMPONENT_UNSIGNED_SHORT) *lo = 0.0f;
    return type == GA_COMPONENT_BYTE || type == GA_COMPONENT_SHORT || type == GA_COMPONENT_UNSIGNED_BYTE ||
           type == GA_COMPONENT_UNSIGNED_SHORT;
}

static bool ga__w_times_ok(const float* times, uint32_t count) {
    if (!ga__w_all_finite(times, count) || times[0] < 0.0f) return false;
    for (uint32_t i = 1; i < count; ++i) {
        if (!(times[i] > times[i - 1])) return false;
    }
    return true;
}

/* Every value finite and in the storage range; rotation values (not tangents) of unit length. */
static bool ga__w_values_ok(const ga_writer_channel* c) {
    float lo, hi;
    if (!ga__w_storage_range(c->path, ga__w_storage(c), &lo, &hi)) return false;
    uint32_t components = ga__w_path_components(c->path);
    uint32_t elements = ga__w_element_count(c);
    bool cubic = c->interpolation == GA_INTERPOLATION_CUBICSPLINE;
    for (uint32_t e = 0; e < elements; ++e) {
        const float* v = c->values + (size_t)e * components;
        if (!ga__w_all_finite(v, components)) return false;
        for (uint32_t i = 0; i < components; ++i) {
            if (v[i] < lo || v[i] > hi) return false;
        }
        bool is_value = !cubic || e % 3 == 1;
        if (c->path == GA_PATH_ROTATION && is_value && !ga__w_is_unit_quaternion(v)) return false;
    }
    return true;
}

/* Checks a channel description; GA_ERROR_UNSUPPORTED for paths the writer cannot target. */
static ga_result ga__w_check_channel(const ga_writer* w, uint32_t animation, const ga_writer_channel* c) {
    if (animation >= w->animation_count || c->node >= w->node_count) return GA_ERROR_INVALID_ARGUMENT;
    if (c->path == GA_PATH_WEIGHTS || c->path == GA_PATH_POINTER) return GA_ERROR_UNSUPPORTED;
    if (c->path != GA_PATH_TRANSLATION && c->path != GA_PATH_ROTATION && c->path != GA_PATH_SCALE) {
        return GA_ERROR_INVALID_ARGUMENT;
    }
    if (c->interpolation != GA_INTERPOLATION_LINEAR && c->interpolation != GA_INTERPOLATION_STEP &&
        c->interpolation != GA_INTERPOLATION_CUBICSPLINE) {
        return GA_ERROR_INVALID_ARGUMENT;
    }
    uint32_t min_keys = c->interpolation == GA_INTERPOLATION_CUBICSPLINE ? 2u : 1u;
    if (!c->times || !c->values || c->key_count < min_keys || c->key_count > GA_W_MAX_ITEMS / 3) {
        return GA_ERROR_INVALID_ARGUMENT;
    }
    if (!ga__w_times_ok(c->times, c->key_count) || !ga__w_values_ok(c)) return GA_ERROR_INVALID_ARGUMENT;
    for (int32_t i = w->animations[animation].first_channel; i >= 0; i = w->channels[i].next) {
        if (w->channels[i].node == c->node && w->channels[i].path == c->path) return GA_ERROR_INVALID_ARGUMENT;
    }
    return GA_SUCCESS;
}

/* Appends a new accessor (and its bufferView) over `byte_length` bytes at the end of the BIN data,
 * after zero padding to 4 bytes. The caller then appends the bytes. */
static ga_result ga__w_begin_accessor(ga_writer* w, ga_w_accessor accessor, uint32_t* out_index) {
    static const uint8_t zeros[4] = {0, 0, 0, 0};
    size_t pad = (4 - w->bin.length % 4) % 4;
    if ((uint64_t)w->bin.length + pad + accessor.byte_length > GA_W_MAX_GLB) return GA_ERROR_LIMIT_EXCEEDED;
    void* grown = ga__w_grow(&w->allocator, w->accessors, w->accessor_count, &w->accessor_capacity, sizeof accessor);
    if (!grown) return GA_ERROR_OUT_OF_MEMORY;
    w->accessors = (ga_w_accessor*)grown;
    if (!ga__w_bytes_reserve(&w->allocator, &w->bin, pad + accessor.byte_length)) return GA_ERROR_OUT_OF_MEMORY;
    ga__w_bytes_append(&w->allocator, &w->bin, zeros, pad);
    accessor.byte_offset = w->bin.length;
    *out_index = w->accessor_count;
    w->accessors[w->accessor_count++] = accessor;
    return GA_SUCCESS;
}

static void ga__w_append_float_le(ga_w_bytes* bin, float value) {
    uint32_t bits;
    memcpy(&bits, &value, sizeof bits);
    ga__w_put_u32_le(bin->data + bin->length, bits);
    bin->length += 4;
}

/* An existing input accessor holding exactly these times, or -1. */
static int32_t ga__w_find_times(const ga_writer* w, const float* times, uint32_t count) {
    for (uint32_t i = 0; i < w->accessor_count; ++i) {
        const ga_w_accessor* a = &w->accessors[i];
        if (!a->has_bounds || a->count != count) continue;
        bool same = true;
        for (uint32_t k = 0; k < count && same; ++k) {
            uint32_t bits, stored;
            memcpy(&bits, &times[k], sizeof bits);
            const uint8_t* p = w->bin.data + a->byte_offset + 4 * (size_t)k;
            stored = (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
            same = bits == stored;
        }
        if (same) return (int32_t)i;
    }
    return -1;
}

static ga_result ga__w_add_times(ga_writer* w, const float* times, uint32_t count, uint32_t* out_index) {
    int32_t existing = ga__w_find_times(w, times, count);
    if (existing >= 0) {
        *out_index = (uint32_t)existing;
        return GA_SUCCESS;
    }
    ga_w_accessor a = {0, (size_t)count * 4, count, GA_COMPONENT_FLOAT, GA_TYPE_SCALAR, false, true,
                       times[0], times[count - 1]};
    ga_result result = ga__w_begin_accessor(w, a, out_index);
    if (result != GA_SUCCESS) return result;
    for (uint32_t k = 0; k < count; ++k) ga__w_append_float_le(&w->bin, times[k]);
    return GA_SUCCESS;
}

/* ---- quantization --------------------------------------------------------------------------- */

static double ga__w_quantize_scale(ga_component_type type) {
    switch (type) {
    case GA_COMPONENT_BYTE: return 127.0;
    case GA_COMPONENT_UNSIGNED_BYTE: return 255.0;
    case GA_COMPONENT_SHORT: return 32767.0;
    default: return 65535.0;
    }
}

static size_t ga__w_component_bytes(ga_component_type type) {
    if (type == GA_COMPONENT_BYTE || type == GA_COMPONENT_UNSIGNED_BYTE) return 1;
    return type == GA_COMPONENT_FLOAT ? 4 : 2;
}

static void ga__w_append_integer(ga_w_bytes* bin, ga_component_type type, long value) {
    uint8_t* out = bin->data + bin->length;
    uint16_t bits16 = (uint16_t)(value & 0xFFFF);
    if (ga__w_component_bytes(type) == 1) {
        out[0] = (uint8_t)(value & 0xFF);
        bin->length += 1;
        return;
    }
    out[0] = (uint8_t)(bits16 & 0xFF);
    out[1] = (uint8_t)(bits16 >> 8);
    bin->length += 2;
}

/* Rounds a unit quaternion to integers: of the floor/ceil choices per component, the one whose
 * decoded length is closest to 1 (so quantized rotations stay valid unit quaternions). */
static void ga__w_quantize_quaternion(const float q[4], double scale, long lo, long out[4]) {
    double best_error = INFINITY;
    for (unsigned choice = 0; choice < 16; ++choice) {
        long candidate[4];
        double length2 = 0.0;
        for (unsigned i = 0; i < 4; ++i) {
            double x = floor((double)q[i] * scale) + (double)((choice >> i) & 1u);
            candidate[i] = (long)fmin(fmax(x, (double)lo), scale);
            double decoded = fmax((double)candidate[i] / scale, -1.0);
            length2 += decoded * decoded;
        }
        double error = fabs(sqrt(length2) - 1.0);
        double distance = 0.0;
        for (unsigned i = 0; i < 4; ++i) distance += fabs((double)candidate[i] - (double)q[i] * scale);
        error += distance * 1e-9;  /* among equal lengths prefer the nearest rounding */
        if (error < best_error) {
            best_error = error;
            memcpy(out, candidate, sizeof candidate);
        }
    }
}

static void ga__w_append_normalized(ga_w_bytes* bin, ga_component_type type, const float* v, uint32_t components,
                                bool is_rotation_value) {
    double scale = ga__w_quantize_scale(type);
    long lo = (type == GA_COMPONENT_BYTE || type == GA_COMPONENT_SHORT) ? -(long)scale : 0;
    long q[4];
    if (is_rotation_value) {
        ga__w_quantize_quaternion(v, scale, lo, q);
    } else {
        for (uint32_t i = 0; i < components; ++i) {
            q[i] = (long)fmin(fmax(round((double)v[i] * scale), (double)lo), scale);
        }
    }
    for (uint32_t i = 0; i < components; ++i) ga__w_append_integer(bin, type, q[i]);
}

static ga_result ga__w_add_values(ga_writer* w, const ga_writer_channel* c, uint32_t* out_index) {
    ga_component_type type = ga__w_storage(c);
    uint32_t components = ga__w_path_components(c->path);
    uint32_t elements = ga__w_element_count(c);
    uint64_t bytes = (uint64_t)components * ga__w_component_bytes(type) * elements;
    if (bytes > GA_W_MAX_GLB) return GA_ERROR_LIMIT_EXCEEDED;
    ga_w_accessor a = {0, (size_t)bytes, elements, type, components == 4 ? GA_TYPE_VEC4 : GA_TYPE_VEC3,
                       type != GA_COMPONENT_FLOAT, false, 0.0f, 0.0f};
    ga_result result = ga__w_begin_accessor(w, a, out_index);
    if (result != GA_SUCCESS) return result;
    bool cubic = c->interpolation == GA_INTERPOLATION_CUBICSPLINE;
    for (uint32_t e = 0; e < elements; ++e) {
        const float* v = c->values + (size_t)e * components;
        if (type == GA_COMPONENT_FLOAT) {
            for (uint32_t i = 0; i < components; ++i) ga__w_append_float_le(&w->bin, v[i]);
        } else {
            bool is_value = !cubic || e % 3 == 1;
            ga__w_append_normalized(&w->bin, type, v, components, c->path == GA_PATH_ROTATION && is_value);
        }
    }
    return GA_SUCCESS;
}

static void ga__w_link_channel(ga_writer* w, uint32_t animation, ga_w_channel channel) {
    ga_w_animation* anim = &w->animations[animation];
    int32_t index = (int32_t)w->channel_count;
    w->channels[w->channel_count++] = channel;
    if (anim->last_channel >= 0) w->channels[anim->last_channel].next = index;
    else anim->first_channel = index;
    anim->last_channel = index;
    anim->channel_count++;
}

ga_result ga_writer_add_channel(ga_writer* writer, uint32_t animation, const ga_writer_channel* channel,
                                uint32_t* out_channel) {
    if (!writer || !channel) return GA_ERROR_INVALID_ARGUMENT;
    ga_result result = ga__w_check_channel(writer, animation, channel);
    if (result != GA_SUCCESS) return result;
    void* grown = ga__w_grow(&writer->allocator, writer->channels, writer->channel_count, &writer->channel_capacity,
                         sizeof(ga_w_channel));
    if (!grown) return GA_ERROR_OUT_OF_MEMORY;
    writer->channels = (ga_w_channel*)grown;
    uint32_t saved_accessors = writer->accessor_count;
    size_t saved_bin = writer->bin.length;
    ga_w_channel c = {channel->node, channel->path, channel->interpolation, 0, 0, -1};
    result = ga__w_add_times(writer, channel->times, channel->key_count, &c.input);
    if (result == GA_SUCCESS) result = ga__w_add_values(writer, channel, &c.output);
    if (result != GA_SUCCESS) {
        writer->accessor_count = saved_accessors;
        writer->bin.length = saved_bin;
        return result;
    }
    if (out_channel) *out_channel = writer->animations[animation].channel_count;
    ga__w_link_channel(writer, animation, c);
    return GA_SUCCESS;
}

/* ---- JSON text ------------------------------------------------------------------------------ */

typedef struct ga_w_json {
    const ga_allocator* allocator;
    ga_w_bytes text;
    bool failed;                             /* out of memory: later appends are skipped */
} ga_w_json;

static void ga__j_put(ga_w_json* j, const char* s, size_t n) {
    if (!j->failed && !ga__w_bytes_append(j->allocator, &j->text, s, n)) j->failed = true;
}

static void ga__j_puts(ga_w_json* j, const char* s) {
    ga__j_put(j, s, strlen(s));
}

static void ga__j_uint(ga_w_json* j, uint64_t value) {
    char buffer[32];
    int n = snprintf(buffer, sizeof buffer, "%llu", (unsigned long long)value);
    ga__j_put(j, buffer, (size_t)n);
}

/* %.9g (exact for float32), made locale independent: any decimal separator becomes '.'. */
static void ga__j_float(ga_w_json* j, float value) {
    char buffer[64], clean[64];
    int n = snprintf(buffer, sizeof buffer, "%.9g", (double)value);
    size_t length = 0;
    bool in_separator = false;
    for (int i = 0; i < n && length < sizeof clean; ++i) {
        char ch = buffer[i];
        bool plain = (ch >= '0' && ch <= '9') || ch == '-' || ch == '+' || ch == 'e';
        if (plain) clean[length++] = ch;
        else if (!in_separator) clean[length++] = '.';
        in_separator = !plain;
    }
    ga__j_put(j, clean, length);
}

static void ga__j_floats(ga_w_json* j, const float* values, uint32_t count) {
    ga__j_puts(j, "[");
    for (uint32_t i = 0; i < count; ++i) {
        if (i) ga__j_puts(j, ",");
        ga__j_float(j, values[i]);
    }
    ga__j_puts(j, "]");
}

static void ga__j_string(ga_w_json* j, const char* s) {
    static const char hex[] = "0123456789abcdef";
    ga__j_puts(j, "\"");
    for (const unsigned char* p = (const unsigned char*)s; *p; ++p) {
        char escape[7] = {'\\', 'u', '0', '0', hex[*p >> 4], hex[*p & 15], 0};
        if (*p == '"') ga__j_puts(j, "\\\"");
        else if (*p == '\\') ga__j_puts(j, "\\\\");
        else if (*p == '\n') ga__j_puts(j, "\\n");
        else if (*p == '\t') ga__j_puts(j, "\\t");
        else if (*p == '\r') ga__j_puts(j, "\\r");
        else if (*p < 0x20) ga__j_puts(j, escape);
        else ga__j_put(j, (const char*)p, 1);
    }
    ga__j_puts(j, "\"");
}

/* `"key":` preceded by a comma unless it is the first member. */
static void ga__j_key(ga_w_json* j, const char* key, bool* first) {
    if (!*first) ga__j_puts(j, ",");
    *first = false;
    ga__j_string(j, key);
    ga__j_puts(j, ":");
}

static void ga__j_name(ga_w_json* j, const char* name, bool* first) {
    if (!name) return;
    ga__j_key(j, "name", first);
    ga__j_string(j, name);
}

static void ga__j_asset(ga_w_json* j) {
    ga__j_puts(j, "\"asset\":{\"version\":\"2.0\",\"generator\":\"gltfanim " GA_VERSION_STRING "\"}");
}

static void ga__j_scenes(ga_w_json* j, const ga_writer* w) {
    if (w->scene_count == 0) return;
    ga__j_puts(j, ",\"scene\":");
    ga__j_uint(j, w->default_scene);
    ga__j_puts(j, ",\"scenes\":[");
    for (uint32_t s = 0; s < w->scene_count; ++s) {
        const ga_w_scene* scene = &w->scenes[s];
        bool first = true;
        ga__j_puts(j, s ? ",{" : "{");
        ga__j_name(j, scene->name, &first);
        if (scene->root_count) {
            ga__j_key(j, "nodes", &first);
            for (uint32_t i = 0; i < scene->root_count; ++i) {
                ga__j_puts(j, i ? "," : "[");
                ga__j_uint(j, scene->roots[i]);
            }
            ga__j_puts(j, "]");
        }
        ga__j_puts(j, "}");
    }
    ga__j_puts(j, "]");
}

static void ga__j_node(ga_w_json* j, const ga_writer* w, const ga_w_node* node) {
    bool first = true;
    ga__j_puts(j, "{");
    ga__j_name(j, node->name, &first);
    if (node->first_child >= 0) {
        ga__j_key(j, "children", &first);
        for (int32_t c = node->first_child; c >= 0; c = w->nodes[c].next_sibling) {
            ga__j_puts(j, c == node->first_child ? "[" : ",");
            ga__j_uint(j, (uint64_t)c);
        }
        ga__j_puts(j, "]");
    }
    if (node->has_translation) {
        ga__j_key(j, "translation", &first);
        ga__j_floats(j, node->translation, 3);
    }
    if (node->has_rotation) {
        ga__j_key(j, "rotation", &first);
        ga__j_floats(j, node->rotation, 4);
    }
    if (node->has_scale) {
        ga__j_key(j, "scale", &first);
        ga__j_floats(j, node->scale, 3);
    }
    ga__j_puts(j, "}");
}

static void ga__j_nodes(ga_w_json* j, const ga_writer* w) {
    if (w->node_count == 0) return;
    ga__j_puts(j, ",\"nodes\":[");
    for (uint32_t i = 0; i < w->node_count; ++i) {
        if (i) ga__j_puts(j, ",");
        ga__j_node(j, w, &w->nodes[i]);
    }
    ga__j_puts(j, "]");
}

static const char* ga__w_path_json(ga_path path) {
    return path == GA_PATH_ROTATION ? "rotation" : path == GA_PATH_SCALE ? "scale" : "translation";
}

static const char* ga__w_interpolation_json(ga_interpolation interpolation) {
    return interpolation == GA_INTERPOLATION_STEP ? "STEP"
           : interpolation == GA_INTERPOLATION_CUBICSPLINE ? "CUBICSPLINE" : "LINEAR";
}

static void ga__j_animation(ga_w_json* j, const ga_writer* w, const ga_w_animation* anim) {
    bool first = true;
    uint32_t sampler = 0;
    ga__j_puts(j, "{");
    ga__j_name(j, anim->name, &first);
    ga__j_key(j, "channels", &first);
    for (int32_t c = anim->first_channel; c >= 0; c = w->channels[c].next, ++sampler) {
        ga__j_puts(j, sampler ? ",{\"sampler\":" : "[{\"sampler\":");
        ga__j_uint(j, sampler);
        ga__j_puts(j, ",\"target\":{\"node\":");
        ga__j_uint(j, w->channels[c].node);
        ga__j_puts(j, ",\"path\":\"");
        ga__j_puts(j, ga__w_path_json(w->channels[c].path));
        ga__j_puts(j, "\"}}");
    }
    ga__j_puts(j, "],\"samplers\":");
    for (int32_t c = anim->first_channel; c >= 0; c = w->channels[c].next) {
        ga__j_puts(j, c == anim->first_channel ? "[{\"input\":" : ",{\"input\":");
        ga__j_uint(j, w->channels[c].input);
        ga__j_puts(j, ",\"interpolation\":\"");
        ga__j_puts(j, ga__w_interpolation_json(w->channels[c].interpolation));
        ga__j_puts(j, "\",\"output\":");
        ga__j_uint(j, w->channels[c].output);
        ga__j_puts(j, "}");
    }
    ga__j_puts(j, "]}");
}

static void ga__j_animations(ga_w_json* j, const ga_writer* w) {
    if (w->animation_count == 0) return;
    ga__j_puts(j, ",\"animations\":[");
    for (uint32_t i = 0; i < w->animation_count; ++i) {
        if (i) ga__j_puts(j, ",");
        ga__j_animation(j, w, &w->animations[i]);
    }
    ga__j_puts(j, "]");
}

static void ga__j_accessor(ga_w_json* j, uint32_t index, const ga_w_accessor* a) {
    ga__j_puts(j, "{\"bufferView\":");
    ga__j_uint(j, index);
    ga__j_puts(j, ",\"componentType\":");
    ga__j_uint(j, (uint64_t)a->component_type);
    if (a->normalized) ga__j_puts(j, ",\"normalized\":true");
    ga__j_puts(j, ",\"count\":");
    ga__j_uint(j, a->count);
    ga__j_puts(j, ",\"type\":\"");
    ga__j_puts(j, a->type == GA_TYPE_SCALAR ? "SCALAR" : a->type == GA_TYPE_VEC4 ? "VEC4" : "VEC3");
    ga__j_puts(j, "\"");
    if (a->has_bounds) {
        ga__j_puts(j, ",\"min\":");
        ga__j_floats(j, &a->min, 1);
        ga__j_puts(j, ",\"max\":");
        ga__j_floats(j, &a->max, 1);
    }
    ga__j_puts(j, "}");
}

static void ga__j_buffers(ga_w_json* j, const ga_writer* w) {
    if (w->accessor_count == 0) return;
    ga__j_puts(j, ",\"accessors\":[");
    for (uint32_t i = 0; i < w->accessor_count; ++i) {
        if (i) ga__j_puts(j, ",");
        ga__j_accessor(j, i, &w->accessors[i]);
    }
    ga__j_puts(j, "],\"bufferViews\":[");
    for (uint32_t i = 0; i < w->accessor_count; ++i) {
        ga__j_puts(j, i ? ",{\"buffer\":0,\"byteOffset\":" : "{\"buffer\":0,\"byteOffset\":");
        ga__j_uint(j, w->accessors[i].byte_offset);
        ga__j_puts(j, ",\"byteLength\":");
        ga__j_uint(j, w->accessors[i].byte_length);
        ga__j_puts(j, "}");
    }
    ga__j_puts(j, "],\"buffers\":[{\"byteLength\":");
    ga__j_uint(j, w->bin.length);
    ga__j_puts(j, "}]");
}

static ga_result ga__w_build_json(const ga_writer* w, ga_w_json* j) {
    for (uint32_t i = 0; i < w->animation_count; ++i) {
        if (w->animations[i].channel_count == 0) return GA_ERROR_INVALID_GLTF;
    }
    ga__j_puts(j, "{");
    ga__j_asset(j);
    ga__j_scenes(j, w);
    ga__j_nodes(j, w);
    ga__j_animations(j, w);
    ga__j_buffers(j, w);
    ga__j_puts(j, "}");
    return j->failed ? GA_ERROR_OUT_OF_MEMORY : GA_SUCCESS;
}

/* ---- GLB output ----------------------------------------------------------------------------- */

static size_t ga__w_pad4(size_t n) {
    return (n + 3) & ~(size_t)3;
}

static ga_result ga__w_emit_chunk(ga_write_fn write, void* user, uint32_t type, const uint8_t* data, size_t size,
                              uint8_t pad_byte) {
    static const uint8_t spaces[3] = {' ', ' ', ' '}, zeros[3] = {0, 0, 0};
    uint8_t header[8];
    size_t padded = ga__w_pad4(size);
    ga__w_put_u32_le(header, (uint32_t)padded);
    ga__w_put_u32_le(header + 4, type);
    ga_result result = write(user, header, sizeof header);
    if (result == GA_SUCCESS && size) result = write(user, data, size);
    if (result == GA_SUCCESS && padded > size) result = write(user, pad_byte == ' ' ? spaces : zeros, padded - size);
    return result;
}

static ga_result ga__w_emit_glb(const ga_writer* w, const ga_w_bytes* json, ga_write_fn write, void* user) {
    uint64_t total = 12 + 8 + (uint64_t)ga__w_pad4(json->length);
    if (w->bin.length) total += 8 + (uint64_t)ga__w_pad4(w->bin.length);
    if (total > GA_W_MAX_GLB) return GA_ERROR_LIMIT_EXCEEDED;
    uint8_t header[12];
    ga__w_put_u32_le(header, 0x46546C67u);   /* "glTF" */
    ga__w_put_u32_le(header + 4, 2);
    ga__w_put_u32_le(header + 8, (uint32_t)total);
    ga_result result = write(user, header, sizeof header);
    if (result == GA_SUCCESS) result = ga__w_emit_chunk(write, user, 0x4E4F534Au, json->data, json->length, ' ');
    if (result == GA_SUCCESS && w->bin.length) {
        result = ga__w_emit_chunk(write, user, 0x004E4942u, w->bin.data, w->bin.length, 0);
    }
    return result;
}

ga_result ga_writer_write_glb_to(const ga_writer* writer, ga_write_fn write, void* user) {
    if (!writer || !write) return GA_ERROR_INVALID_ARGUMENT;
    ga_w_json json = {&writer->allocator, {NULL, 0, 0}, false};
    ga_result result = ga__w_build_json(writer, &json);
    if (result == GA_SUCCESS) result = ga__w_emit_glb(writer, &json.text, write, user);
    ga__free(&writer->allocator, json.text.data);
    return result;
}

typedef struct ga_w_memory_sink {
    const ga_allocator* allocator;
    ga_w_bytes bytes;
} ga_w_memory_sink;

static ga_result ga__w_memory_write(void* user, const void* data, size_t size) {
    ga_w_memory_sink* sink = (ga_w_memory_sink*)user;
    return ga__w_bytes_append(sink->allocator, &sink->bytes, data, size) ? GA_SUCCESS : GA_ERROR_OUT_OF_MEMORY;
}

ga_result ga_writer_write_glb_memory(const ga_writer* writer, void** out_data, size_t* out_size) {
    if (out_data) *out_data = NULL;
    if (out_size) *out_size = 0;
    if (!writer || !out_data || !out_size) return GA_ERROR_INVALID_ARGUMENT;
    ga_w_memory_sink sink = {&writer->allocator, {NULL, 0, 0}};
    ga_result result = ga_writer_write_glb_to(writer, ga__w_memory_write, &sink);
    if (result != GA_SUCCESS) {
        ga__free(&writer->allocator, sink.bytes.data);
        return result;
    }
    *out_data = sink.bytes.data;
    *out_size = sink.bytes.length;
    return GA_SUCCESS;
}

/* ---- atomic file output --------------------------------------------------------------------- */

/* The procedure itself (temporary file, fsync, rename) is the platform's: io/platform_posix.c. */
static ga_result ga__w_produce_glb(const void* source, ga_write_fn write, void* user) {
    return ga_writer_write_glb_to((const ga_writer*)source, write, user);
}

typedef struct ga_w_block {
    const void* data;
    size_t size;
} ga_w_block;

static ga_result ga__w_produce_block(const void* source, ga_write_fn write, void* user) {
    const ga_w_block* block = (const ga_w_block*)source;
    return block->size ? write(user, block->data, block->size) : GA_SUCCESS;
}

ga_result ga_writer_write_glb(const ga_writer* writer, const char* path) {
    if (!writer || !path || !*path) return GA_ERROR_INVALID_ARGUMENT;
    return ga__platform_write_atomic(&writer->allocator, path, ga__w_produce_glb, writer);
}

ga_result ga_write_file_atomic(const char* path, const void* data, size_t size) {
    if (!path || !*path || (size && !data)) return GA_ERROR_INVALID_ARGUMENT;
    ga_allocator a = ga__allocator_or_default(NULL);
    ga_w_block block = {data, size};
    return ga__platform_write_atomic(&a, path, ga__w_produce_block, &block);
}

