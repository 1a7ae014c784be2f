/* Builds small glTF documents for the runtime tests: accessors appended to one binary buffer (a
 * data: URI), the rest of the JSON given by the test. Header-only, used by test_sample.c and
 * test_runtime.c. */
#ifndef GA_RT_FIXTURE_H
#define GA_RT_FIXTURE_H

#include "test_support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct rt_builder {
    unsigned char bin[1 << 16];
    size_t size;
    char views[1 << 14];
    char accessors[1 << 14];
    int view_count, accessor_count;
} rt_builder;

static inline void rt_append(char* list, size_t capacity, const char* item) {
    size_t used = strlen(list);
    snprintf(list + used, capacity - used, "%s%s", used ? "," : "", item);
}

/* Appends raw bytes as a buffer view (4-byte aligned). Returns the view index. */
static inline int rt_view(rt_builder* b, const void* data, size_t bytes) {
    b->size = (b->size + 3u) & ~(size_t)3u;
    memcpy(b->bin + b->size, data, bytes);
    char item[256];
    snprintf(item, sizeof item, "{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":%zu}", b->size, bytes);
    rt_append(b->views, sizeof b->views, item);
    b->size += bytes;
    return b->view_count++;
}

/* Appends an accessor given as JSON text. Returns its index. */
static inline int rt_raw_accessor(rt_builder* b, const char* json) {
    rt_append(b->accessors, sizeof b->accessors, json);
    return b->accessor_count++;
}

/* Appends bytes as a buffer view and an accessor over it. `extra` is more accessor JSON (e.g.
 * "\"normalized\":true") or "". Returns the accessor index. */
static inline int rt_accessor(rt_builder* b, const void* data, size_t bytes, int component_type, unsigned count,
                              const char* type, const char* extra) {
    int view = rt_view(b, data, bytes);
    char item[2048];
    snprintf(item, sizeof item, "{\"bufferView\":%d,\"componentType\":%d,\"count\":%u,\"type\":\"%s\"%s%s}", view,
             component_type, count, type, extra[0] ? "," : "", extra);
    return rt_raw_accessor(b, item);
}

static inline unsigned rt_type_components(const char* type) {
    if (strcmp(type, "SCALAR") == 0) return 1;
    if (strcmp(type, "VEC2") == 0) return 2;
    if (strcmp(type, "VEC3") == 0) return 3;
    if (strcmp(type, "MAT4") == 0) return 16;
    return 4;
}

/* Float accessor with min/max (required for animation inputs and POSITION). */
static inline int rt_floats(rt_builder* b, const float* values, unsigned count, const char* type) {
    unsigned n = rt_type_components(type);
    char extra[1024] = "\"min\":[", maxs[512] = "\"max\":[";
    for (unsigned c = 0; c < n; c++) {
        float lo = values[c], hi = values[c];
        for (unsigned i = 1; i < count; i++) {
            float v = values[i * n + c];
            if (v < lo) lo = v;
            if (v > hi) hi = v;
        }
        size_t l1 = strlen(extra), l2 = strlen(maxs);
        snprintf(extra + l1, sizeof extra - l1, "%s%.9g", c ? "," : "", (double)lo);
        snprintf(maxs + l2, sizeof maxs - l2, "%s%.9g", c ? "," : "", (double)hi);
    }
    strcat(extra, "],");
    strcat(maxs, "]");
    strcat(extra, maxs);
    return rt_accessor(b, values, (size_t)count * n * sizeof(float), 5126, count, type, n == 16 ? "" : extra);
}

/* Loads the document: the accessors of `b` plus `rest` (nodes, scenes, meshes, animations, ...). */
static inline ga_document* rt_load(const rt_builder* b, const char* rest) {
    char* uri = ts_data_uri(b->bin, b->size ? b->size : 1);
    char* json = b->accessor_count == 0
                     ? ts_format("{\"asset\":{\"version\":\"2.0\"},%s}", rest)
                     : ts_format("{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":%zu,\"uri\":\"%s\"}],"
                                 "\"bufferViews\":[%s],\"accessors\":[%s],%s}",
                                 b->size, uri, b->views, b->accessors, rest);
    ts_diags* diags = calloc(1, sizeof *diags);
    ga_document* doc = NULL;
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.diagnostic = ts_collect;
    options.diagnostic_user = diags;
    options.skip_validation = 1; /* runtime tests build minimal documents (no mesh attributes, ...) */
    ga_result result = ga_load_memory(&options, json, strlen(json), NULL, &doc);
    if (result != GA_SUCCESS) {
        printf("load failed: %s\n%s\n", ga_result_string(result), rest);
        ts_print(diags);
    }
    free(diags);
    free(json);
    free(uri);
    assert_int_equal(result, GA_SUCCESS);
    return doc;
}

/* A rig, the clip of animation 0 (when there is one) and a pose. */
typedef struct rt_runtime {
    ga_document* doc;
    ga_rig* rig;
    ga_clip* clip;
    void* memory;
    ga_pose pose;
} rt_runtime;

static inline void rt_start(rt_runtime* r, ga_document* doc) {
    memset(r, 0, sizeof *r);
    r->doc = doc;
    assert_int_equal(ga_rig_create(doc, NULL, &r->rig), GA_SUCCESS);
    if (doc->animation_count) assert_int_equal(ga_clip_create(doc, r->rig, 0, NULL, &r->clip), GA_SUCCESS);
    size_t bytes = ga_pose_bytes(r->rig);
    r->memory = aligned_alloc(16, bytes ? (bytes + 15u) & ~(size_t)15u : 16);
    assert_non_null(r->memory);
    assert_int_equal(ga_pose_init(r->rig, r->memory, bytes, &r->pose), GA_SUCCESS);
}

static inline void rt_stop(rt_runtime* r) {
    free(r->memory);
    ga_clip_free(r->clip);
    ga_rig_free(r->rig);
    ga_document_free(r->doc);
}

/* Node `node`'s pose arrays. */
static inline const float* rt_translation(const rt_runtime* r, unsigned node) {
    return r->pose.translations + 3 * ga_rig_node_slot(r->rig, node);
}
static inline const float* rt_rotation(const rt_runtime* r, unsigned node) {
    return r->pose.rotations + 4 * ga_rig_node_slot(r->rig, node);
}
static inline const float* rt_scale(const rt_runtime* r, unsigned node) {
    return r->pose.scales + 3 * ga_rig_node_slot(r->rig, node);
}
static inline const float* rt_weights(const rt_runtime* r, unsigned node) {
    return r->pose.weights + ga_rig_weights_offset(r->rig, (uint32_t)ga_rig_node_slot(r->rig, node));
}

#define RT_ASSERT_NEAR(actual, expected, tolerance)                                                                    \
    do {                                                                                                               \
        double rt_a = (double)(actual), rt_e = (double)(expected);                                                     \
        if (!(fabs(rt_a - rt_e) <= (tolerance))) fail_msg("%s = %.9g, expected %.9g", #actual, rt_a, rt_e);            \
    } while (0)

#endif
