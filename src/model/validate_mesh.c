/* Mesh checks of the Khronos glTF-Validator that need the mesh model: morph target attributes,
 * POSITION bounds, bufferView usage (vertex vs index) and the skinning influences (JOINTS_n /
 * WEIGHTS_n data, per vertex across all sets, against the smallest skin that uses the mesh).
 * Called by ga_validate. Run time is linear in attributes + influence elements; scratch memory is
 * proportional to buffer views, meshes, attributes and skin joints that exist. */
#include "core/internal.h"
#include "model/accessor_reader.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* Tolerance of a weight sum per weight added to it (glTF-Validator 2.0.0-dev.3.10). */
#define GA_WEIGHT_SUM_TOLERANCE_STEP 2e-7

enum { GA_USAGE_NONE = 0, GA_USAGE_VERTEX = 1, GA_USAGE_INDEX = 2 };

/* A VEC4 influence accessor read in increasing vertex order with the one reader. */
typedef struct ga_mreader {
    ga_accessor_reader reader;
    ga_reader_cursor cursor;
    uint32_t flags;                 /* GA_READ_RAW for joints; weights follow accessor.normalized */
} ga_mreader;

/* Scratch of the influence pass, sized for the largest primitive and skin. */
typedef struct ga_influences {
    uint32_t sets;                  /* JOINTS_n / WEIGHTS_n pairs of the current primitive */
    int32_t* joints_accessor;       /* per set */
    int32_t* weights_accessor;
    ga_mreader* joints;
    ga_mreader* weights;
    double* joint_values;           /* 4 per set: the current vertex */
    double* weight_values;
    uint8_t* used;                  /* per joint index: used by the current vertex */
    uint32_t* used_list;            /* joints marked in `used` */
    uint32_t used_count;
    uint32_t max_joint;             /* largest valid joint index */
    uint32_t skin;                  /* skin that sets max_joint */
    double sum;                     /* float32 sum of the vertex's counted weights */
    double tolerance;               /* GA_WEIGHT_SUM_TOLERANCE_STEP per counted weight */
    ga_ptr prefix;                  /* /meshes/m/primitives/p/attributes */
    ga_ptr report_ptr;              /* scratch for ga__m_set_ptr */
} ga_influences;

typedef struct ga_mctx {
    ga_document doc;                /* shallow copy, missing arrays count as empty */
    ga_diag_sink* sink;
    ga_allocator alloc;
    uint8_t* view_usage;            /* GA_USAGE_* per buffer view */
    uint32_t* names;                /* hash table: base attribute index + 1, 0 = empty */
    uint32_t names_capacity;
    int32_t* mesh_joints;           /* smallest skin joint count per mesh, -1 = no skinned node */
    int32_t* mesh_skin;
    uint32_t max_sets, max_skin_joints, max_attributes;
    ga_influences inf;
} ga_mctx;

/* ------------------------------------------------------------------------------------------------
 * Small helpers
 * ---------------------------------------------------------------------------------------------- */

static const ga_accessor* ga__m_accessor(const ga_mctx* m, int32_t index) {
    if (index < 0 || (uint32_t)index >= m->doc.accessor_count) return NULL;
    return &m->doc.accessors[index];
}

static uint32_t ga__m_attribute_count(const ga_primitive* p) { return p->attributes ? p->attribute_count : 0; }
static uint32_t ga__m_target_count(const ga_primitive* p) { return p->targets ? p->target_count : 0; }
static uint32_t ga__m_primitive_count(const ga_mesh* mesh) { return mesh->primitives ? mesh->primitive_count : 0; }

static bool ga__m_name_is(const ga_string* name, const char* text) {
    size_t n = strlen(text);
    return name->data && name->length == n && memcmp(name->data, text, n) == 0;
}

static bool ga__m_same_name(const ga_string* a, const ga_string* b) {
    return a->length == b->length && (a->length == 0 || memcmp(a->data, b->data, a->length) == 0);
}

/* n of "PREFIXn" where n is "0" or digits without a leading zero (saturated), else -1. */
static int64_t ga__m_semantic_index(const ga_string* name, const char* prefix) {
    size_t n = strlen(prefix);
    if (!name->data || name->length <= n || memcmp(name->data, prefix, n) != 0) return -1;
    const char* digits = name->data + n;
    size_t count = name->length - n;
    if (count > 1 && digits[0] == '0') return -1;
    int64_t value = 0;
    for (size_t i = 0; i < count; i++) {
        if (digits[i] < '0' || digits[i] > '9') return -1;
        if (value < ((int64_t)1 << 40)) value = value * 10 + (digits[i] - '0');
    }
    return value;
}

/* A double as Dart prints it: "1.0", "-0.5", "0.6854066252708435" (shortest round trip). */
static void ga__m_format_number(char* out, size_t size, double value) {
    if (isfinite(value) && value == floor(value) && fabs(value) < 1e15) {
        snprintf(out, size, "%.1f", value);
        return;
    }
    for (int digits = 15; digits <= 17; digits++) {
        snprintf(out, size, "%.*g", digits, value);
        if (strtod(out, NULL) == value) return;
    }
}

/* ------------------------------------------------------------------------------------------------
 * Morph targets, POSITION bounds, bufferView usage
 * ---------------------------------------------------------------------------------------------- */

static const char* ga__m_usage_name(uint8_t usage) {
    return usage == GA_USAGE_INDEX ? "IndexBuffer" : "VertexBuffer";
}

static void ga__m_init_usage(ga_mctx* m) {
    for (uint32_t i = 0; i < m->doc.buffer_view_count; i++) {
        uint32_t target = m->doc.buffer_views[i].target;
        m->view_usage[i] = target == 34962 ? GA_USAGE_VERTEX : target == 34963 ? GA_USAGE_INDEX : GA_USAGE_NONE;
    }
}

/* BufferView.setUsage: the first usage (or the declared target) sticks; a different one is reported. */
static void ga__m_use_view(ga_mctx* m, const ga_accessor* a, uint8_t usage, const char* ptr) {
    if (a->buffer_view < 0 || (uint32_t)a->buffer_view >= m->doc.buffer_view_count) return;
    uint8_t* current = &m->view_usage[a->buffer_view];
    if (*current == GA_USAGE_NONE) { *current = usage; return; }
    if (*current == usage) return;
    ga__report(m->sink, GA_SEVERITY_ERROR, "BUFFER_VIEW_TARGET_OVERRIDE", ptr,
               "Override of previously set bufferView target or usage. Initial: '%s', new: '%s'.",
               ga__m_usage_name(*current), ga__m_usage_name(usage));
}

static void ga__m_check_position_bounds(ga_mctx* m, const ga_attribute* attr, const ga_accessor* a,
                                        const char* ptr) {
    if (!ga__m_name_is(&attr->name, "POSITION") || (a->has_min && a->has_max)) return;
    ga__report(m->sink, GA_SEVERITY_ERROR, "MESH_PRIMITIVE_POSITION_ACCESSOR_WITHOUT_BOUNDS", ptr,
               "accessor.min and accessor.max must be defined for POSITION attribute accessor.");
}

static uint32_t ga__m_hash(const ga_string* name) {
    uint32_t h = 2166136261u;
    for (size_t i = 0; i < name->length; i++) h = (h ^ (uint8_t)name->data[i]) * 16777619u;
    return h;
}

/* Fills the name table with the primitive's resolved attributes (later duplicates win). The table
 * uses the first power of two >= 2 * attributes slots, so clearing it is linear in the primitive. */
static uint32_t ga__m_index_names(ga_mctx* m, const ga_primitive* p) {
    uint32_t n = ga__m_attribute_count(p), size = 2;
    while (size < 2 * n) size *= 2;
    memset(m->names, 0, (size_t)size * sizeof(uint32_t));
    for (uint32_t i = 0; i < n; i++) {
        const ga_attribute* attr = &p->attributes[i];
        if (!attr->name.data || !ga__m_accessor(m, attr->accessor)) continue;
        uint32_t slot = ga__m_hash(&attr->name) & (size - 1);
        while (m->names[slot] && !ga__m_same_name(&attr->name, &p->attributes[m->names[slot] - 1].name))
            slot = (slot + 1) & (size - 1);
        m->names[slot] = i + 1;
    }
    return size;
}

/* The base accessor of a semantic, or NULL. */
static const ga_accessor* ga__m_base_accessor(const ga_mctx* m, const ga_primitive* p, uint32_t size,
                                              const ga_string* name) {
    if (!name->data) return NULL;
    uint32_t slot = ga__m_hash(name) & (size - 1);
    for (; m->names[slot]; slot = (slot + 1) & (size - 1)) {
        const ga_attribute* attr = &p->attributes[m->names[slot] - 1];
        if (ga__m_same_name(&attr->name, name)) return ga__m_accessor(m, attr->accessor);
    }
    return NULL;
}

static void ga__m_check_target_attribute(ga_mctx* m, const ga_primitive* p, uint32_t names_size,
                                         const ga_attribute* attr, const char* ptr) {
    const ga_accessor* a = ga__m_accessor(m, attr->accessor);
    if (!a) return;   /* UNRESOLVED_REFERENCE comes from the parser */
    ga__m_use_view(m, a, GA_USAGE_VERTEX, ptr);
    const ga_accessor* base = ga__m_base_accessor(m, p, names_size, &attr->name);
    if (!base)
        ga__report(m->sink, GA_SEVERITY_ERROR, "MESH_PRIMITIVE_MORPH_TARGET_NO_BASE_ACCESSOR", ptr,
                   "The mesh primitive does not define this attribute semantic.");
    else if (base->count != a->count)
        ga__report(m->sink, GA_SEVERITY_ERROR, "MESH_PRIMITIVE_MORPH_TARGET_INVALID_ATTRIBUTE_COUNT", ptr,
                   "Base accessor has different count.");
    ga__m_check_position_bounds(m, attr, a, ptr);
}

static void ga__m_check_targets(ga_mctx* m, uint32_t mi, uint32_t pi, const ga_primitive* p) {
    if (ga__m_target_count(p) == 0) return;
    uint32_t names_size = ga__m_index_names(m, p);
    for (uint32_t t = 0; t < p->target_count; t++) {
        const ga_morph_target* target = &p->targets[t];
        uint32_t n = target->attributes ? target->attribute_count : 0;
        for (uint32_t k = 0; k < n; k++) {
            ga_ptr ptr;
            ga__ptr_set(&ptr, "/meshes/%u/primitives/%u/targets/%u/%s", mi, pi, t,
                        target->attributes[k].name.data ? target->attributes[k].name.data : "");
            ga__m_check_target_attribute(m, p, names_size, &target->attributes[k], ptr.text);
        }
    }
}

static void ga__m_check_attributes(ga_mctx* m, uint32_t mi, uint32_t pi, const ga_primitive* p) {
    for (uint32_t k = 0; k < ga__m_attribute_count(p); k++) {
        const ga_attribute* attr = &p->attributes[k];
        const ga_accessor* a = ga__m_accessor(m, attr->accessor);
        if (!a) continue;
        ga_ptr ptr;
        ga__ptr_set(&ptr, "/meshes/%u/primitives/%u/attributes/%s", mi, pi, attr->name.data ? attr->name.data : "");
        ga__m_use_view(m, a, GA_USAGE_VERTEX, ptr.text);
        ga__m_check_position_bounds(m, attr, a, ptr.text);
    }
    const ga_accessor* indices = ga__m_accessor(m, p->indices);
    if (!indices) return;
    ga_ptr ptr;
    ga__ptr_set(&ptr, "/meshes/%u/primitives/%u/indices", mi, pi);
    ga__m_use_view(m, indices, GA_USAGE_INDEX, ptr.text);
}

static void ga__m_check_structure(ga_mctx* m) {
    ga__m_init_usage(m);
    for (uint32_t mi = 0; mi < m->doc.mesh_count; mi++) {
        const ga_mesh* mesh = &m->doc.meshes[mi];
        for (uint32_t pi = 0; pi < ga__m_primitive_count(mesh); pi++) {
            ga__m_check_attributes(m, mi, pi, &mesh->primitives[pi]);
            ga__m_check_targets(m, mi, pi, &mesh->primitives[pi]);
        }
    }
}

/* ------------------------------------------------------------------------------------------------
 * Influence reader: VEC4 elements in increasing order, base data plus sparse substitution
 * ---------------------------------------------------------------------------------------------- */

/* Like the validator's guard: a VEC4 accessor with data (a bufferView or sparse). */
static bool ga__m_reader_init(const ga_mctx* m, ga_mreader* r, const ga_accessor* a, int normalize) {
    memset(r, 0, sizeof *r);
    r->flags = normalize ? 0u : (uint32_t)GA_READ_RAW;
    if (a->type != GA_TYPE_VEC4 || a->count == 0) return false;
    if (a->buffer_view < 0 && a->sparse.count == 0) return false;
    return ga__reader_init(&r->reader, &m->doc, a) == GA_SUCCESS;
}

/* The next vertex's element (called for vertices 0, 1, 2, ...) into out[0..3]. */
static void ga__m_reader_next(ga_mreader* r, double* out) {
    ga__reader_next_double(&r->reader, &r->cursor, r->flags, out);
}

/* ------------------------------------------------------------------------------------------------
 * Influences: JOINTS_n / WEIGHTS_n per vertex
 * ---------------------------------------------------------------------------------------------- */

/* Number of JOINTS_n/WEIGHTS_n pairs as the validator counts them: sets must run 0..n-1 without
 * gaps and the two counts must agree, else the primitive has none. */
static uint32_t ga__m_set_count(const ga_primitive* p) {
    int64_t joints = 0, weights = 0, max_joints = -1, max_weights = -1;
    for (uint32_t k = 0; k < ga__m_attribute_count(p); k++) {
        int64_t j = ga__m_semantic_index(&p->attributes[k].name, "JOINTS_");
        int64_t w = ga__m_semantic_index(&p->attributes[k].name, "WEIGHTS_");
        if (j >= 0) { joints++; if (j > max_joints) max_joints = j; }
        if (w >= 0) { weights++; if (w > max_weights) max_weights = w; }
    }
    if (max_joints + 1 != joints) joints = 0;
    if (max_weights + 1 != weights) weights = 0;
    return joints == weights ? (uint32_t)joints : 0;
}

/* Smallest joint count of the skins used with each mesh (the validator's limiting skin). */
static void ga__m_mesh_skins(ga_mctx* m) {
    for (uint32_t i = 0; i < m->doc.mesh_count; i++) m->mesh_joints[i] = m->mesh_skin[i] = -1;
    for (uint32_t n = 0; n < m->doc.node_count; n++) {
        const ga_node* node = &m->doc.nodes[n];
        if (node->mesh < 0 || (uint32_t)node->mesh >= m->doc.mesh_count) continue;
        if (node->skin < 0 || (uint32_t)node->skin >= m->doc.skin_count) continue;
        const ga_skin* skin = &m->doc.skins[node->skin];
        if (!skin->joints) continue;
        int32_t* best = &m->mesh_joints[node->mesh];
        if (*best == -1 || skin->joint_count < (uint32_t)*best) {
            *best = (int32_t)(skin->joint_count > INT32_MAX ? INT32_MAX : skin->joint_count);
            m->mesh_skin[node->mesh] = node->skin;
        }
    }
}

/* Vertex count of a primitive: the count of its first resolved attribute, 0 without one. */
static uint32_t ga__m_vertex_count(const ga_mctx* m, const ga_primitive* p) {
    for (uint32_t k = 0; k < ga__m_attribute_count(p); k++) {
        const ga_accessor* a = ga__m_accessor(m, p->attributes[k].accessor);
        if (a) return a->count;
    }
    return 0;
}

static bool ga__m_is_joint_type(ga_component_type type) {
    return type == GA_COMPONENT_UNSIGNED_BYTE || type == GA_COMPONENT_UNSIGNED_SHORT ||
           type == GA_COMPONENT_UNSIGNED_INT;
}

/* Opens a reader per set; false (skip the primitive, like the validator) when a set is missing,
 * has no data, or its count differs from the vertex count. */
static bool ga__m_open_sets(ga_mctx* m, const ga_primitive* p, uint32_t vertices) {
    ga_influences* inf = &m->inf;
    for (uint32_t s = 0; s < inf->sets; s++) inf->joints_accessor[s] = inf->weights_accessor[s] = -1;
    for (uint32_t k = 0; k < ga__m_attribute_count(p); k++) {
        int64_t j = ga__m_semantic_index(&p->attributes[k].name, "JOINTS_");
        int64_t w = ga__m_semantic_index(&p->attributes[k].name, "WEIGHTS_");
        if (j >= 0 && j < inf->sets) inf->joints_accessor[j] = p->attributes[k].accessor;
        if (w >= 0 && w < inf->sets) inf->weights_accessor[w] = p->attributes[k].accessor;
    }
    for (uint32_t s = 0; s < inf->sets; s++) {
        const ga_accessor* joints = ga__m_accessor(m, inf->joints_accessor[s]);
        const ga_accessor* weights = ga__m_accessor(m, inf->weights_accessor[s]);
        if (!joints || !weights || joints->count != vertices || weights->count != vertices) return false;
        if (!ga__m_is_joint_type(joints->component_type)) return false;
        if (!ga__m_reader_init(m, &inf->joints[s], joints, 0)) return false;
        if (!ga__m_reader_init(m, &inf->weights[s], weights, 1)) return false;
    }
    return true;
}

/* The pointer of set `set` of a semantic: /meshes/m/primitives/p/attributes/JOINTS_1. */
static const char* ga__m_set_ptr(ga_influences* inf, const char* semantic, uint32_t set) {
    ga__ptr_set(&inf->report_ptr, "%s/%s_%u", inf->prefix.text, semantic, set);
    return inf->report_ptr.text;
}

/* Marks a joint as used by the current vertex; false when it already was. */
static bool ga__m_mark_joint(ga_influences* inf, uint32_t joint) {
    if (inf->used[joint]) return false;
    inf->used[joint] = 1;
    inf->used_list[inf->used_count++] = joint;
    return true;
}

/* One (set, component) influence: the validator's InfluencesChecker step. */
static void ga__m_check_influence(ga_mctx* m, uint32_t s, uint32_t c, uint64_t flat) {
    ga_influences* inf = &m->inf;
    double joint = inf->joint_values[4 * s + c], weight = inf->weight_values[4 * s + c];
    unsigned long long index = (unsigned long long)flat;
    if (joint > (double)inf->max_joint) {
        ga__report(m->sink, GA_SEVERITY_ERROR, "ACCESSOR_JOINTS_INDEX_OOB", ga__m_set_ptr(inf, "JOINTS", s),
                   "Joints accessor element at index %llu (component index %u) has value %.0f that is greater than "
                   "the maximum joint index (%u) set by skin %u.", index, c, joint, inf->max_joint, inf->skin);
        return;
    }
    if (weight == 0.0) {
        if (joint != 0.0)
            ga__report(m->sink, GA_SEVERITY_WARNING, "ACCESSOR_JOINTS_USED_ZERO_WEIGHT", ga__m_set_ptr(inf, "JOINTS", s),
                       "Joints accessor element at index %llu (component index %u) is used with zero weight but has "
                       "non-zero value (%.0f).", index, c, joint);
        return;
    }
    bool unique = ga__m_mark_joint(inf, (uint32_t)joint);
    if (!unique)
        ga__report(m->sink, GA_SEVERITY_ERROR, "ACCESSOR_JOINTS_INDEX_DUPLICATE", ga__m_set_ptr(inf, "JOINTS", s),
                   "Joints accessor element at index %llu (component index %u) has value %.0f that is already in use "
                   "for the vertex.", index, c, joint);
    if (weight < 0.0) {
        char text[32];
        ga__m_format_number(text, sizeof text, weight);
        ga__report(m->sink, GA_SEVERITY_ERROR, "ACCESSOR_WEIGHTS_NEGATIVE", ga__m_set_ptr(inf, "WEIGHTS", s),
                   "Weights accessor element at index %llu (component index %u) has negative value %s.", index, c, text);
    } else if (unique) {
        inf->sum = (double)(float)(inf->sum + weight);   /* float32 accumulation, as the validator */
        inf->tolerance += GA_WEIGHT_SUM_TOLERANCE_STEP;
    }
}

/* The weight sum of a vertex must be 1 within 2e-7 per counted weight (float32 rounding); every
 * WEIGHTS_n set gets the report. NaN sums pass, as in the validator. */
static void ga__m_check_sum(ga_mctx* m, uint64_t first) {
    ga_influences* inf = &m->inf;
    if (!(fabs(inf->sum - 1.0) > inf->tolerance)) return;
    char text[32];
    ga__m_format_number(text, sizeof text, inf->sum);
    for (uint32_t s = 0; s < inf->sets; s++)
        ga__report(m->sink, GA_SEVERITY_ERROR, "ACCESSOR_WEIGHTS_NON_NORMALIZED", ga__m_set_ptr(inf, "WEIGHTS", s),
                   "Weights accessor elements (at indices %llu..%llu) have non-normalized sum: %s.",
                   (unsigned long long)first, (unsigned long long)first + 3u, text);
}

static void ga__m_check_vertex(ga_mctx* m, uint32_t vertex) {
    ga_influences* inf = &m->inf;
    for (uint32_t s = 0; s < inf->sets; s++) {
        ga__m_reader_next(&inf->joints[s], &inf->joint_values[4 * s]);
        ga__m_reader_next(&inf->weights[s], &inf->weight_values[4 * s]);
    }
    inf->sum = inf->tolerance = 0.0;
    uint64_t first = (uint64_t)vertex * 4u;
    for (uint32_t c = 0; c < 4; c++)
        for (uint32_t s = 0; s < inf->sets; s++) ga__m_check_influence(m, s, c, first + c);
    ga__m_check_sum(m, first);
    for (uint32_t i = 0; i < inf->used_count; i++) inf->used[inf->used_list[i]] = 0;
    inf->used_count = 0;
}

static void ga__m_check_primitive_influences(ga_mctx* m, uint32_t mi, uint32_t pi, const ga_primitive* p) {
    ga_influences* inf = &m->inf;
    inf->sets = ga__m_set_count(p);
    if (inf->sets == 0) return;
    uint32_t vertices = ga__m_vertex_count(m, p);
    if (!ga__m_open_sets(m, p, vertices)) return;
    inf->max_joint = (uint32_t)m->mesh_joints[mi] - 1u;
    inf->skin = (uint32_t)m->mesh_skin[mi];
    ga__ptr_set(&inf->prefix, "/meshes/%u/primitives/%u/attributes", mi, pi);
    for (uint32_t v = 0; v < vertices; v++) ga__m_check_vertex(m, v);
}

static void ga__m_check_influences(ga_mctx* m) {
    ga__m_mesh_skins(m);
    for (uint32_t mi = 0; mi < m->doc.mesh_count; mi++) {
        const ga_mesh* mesh = &m->doc.meshes[mi];
        if (m->mesh_joints[mi] < 1) continue;   /* no skinned node, or only empty skins */
        for (uint32_t pi = 0; pi < ga__m_primitive_count(mesh); pi++)
            ga__m_check_primitive_influences(m, mi, pi, &mesh->primitives[pi]);
    }
}

/* ------------------------------------------------------------------------------------------------
 * Entry points
 * ---------------------------------------------------------------------------------------------- */

static ga_document ga__m_sanitized(const ga_document* d) {
    ga_document safe = *d;
    if (!safe.nodes) safe.node_count = 0;
    if (!safe.meshes) safe.mesh_count = 0;
    if (!safe.skins) safe.skin_count = 0;
    if (!safe.accessors) safe.accessor_count = 0;
    if (!safe.buffer_views) safe.buffer_view_count = 0;
    return safe;
}

/* Largest attribute count and set count of any primitive, largest skin. */
static void ga__m_measure(ga_mctx* m) {
    for (uint32_t mi = 0; mi < m->doc.mesh_count; mi++) {
        const ga_mesh* mesh = &m->doc.meshes[mi];
        for (uint32_t pi = 0; pi < ga__m_primitive_count(mesh); pi++) {
            const ga_primitive* p = &mesh->primitives[pi];
            uint32_t sets = ga__m_set_count(p);
            if (ga__m_attribute_count(p) > m->max_attributes) m->max_attributes = ga__m_attribute_count(p);
            if (sets > m->max_sets) m->max_sets = sets;
        }
    }
    for (uint32_t s = 0; s < m->doc.skin_count; s++)
        if (m->doc.skins[s].joints && m->doc.skins[s].joint_count > m->max_skin_joints)
            m->max_skin_joints = m->doc.skins[s].joint_count;
}

static void ga__m_free(ga_mctx* m) {
    ga__free(&m->alloc, m->view_usage);
    ga__free(&m->alloc, m->names);
    ga__free(&m->alloc, m->mesh_joints);
    ga__free(&m->alloc, m->mesh_skin);
    ga__free(&m->alloc, m->inf.joints_accessor);
    ga__free(&m->alloc, m->inf.weights_accessor);
    ga__free(&m->alloc, m->inf.joints);
    ga__free(&m->alloc, m->inf.weights);
    ga__free(&m->alloc, m->inf.joint_values);
    ga__free(&m->alloc, m->inf.weight_values);
    ga__free(&m->alloc, m->inf.used);
    ga__free(&m->alloc, m->inf.used_list);
}

static bool ga__m_alloc_influences(ga_mctx* m) {
    ga_influences* inf = &m->inf;
    size_t sets = m->max_sets ? m->max_sets : 1;
    inf->joints_accessor = ga__alloc_array(&m->alloc, sets, sizeof(int32_t));
    inf->weights_accessor = ga__alloc_array(&m->alloc, sets, sizeof(int32_t));
    inf->joints = ga__alloc_array(&m->alloc, sets, sizeof(ga_mreader));
    inf->weights = ga__alloc_array(&m->alloc, sets, sizeof(ga_mreader));
    inf->joint_values = ga__alloc_array(&m->alloc, sets * 4, sizeof(double));
    inf->weight_values = ga__alloc_array(&m->alloc, sets * 4, sizeof(double));
    inf->used = ga__calloc_array(&m->alloc, m->max_skin_joints ? m->max_skin_joints : 1, 1);
    inf->used_list = ga__alloc_array(&m->alloc, sets * 4, sizeof(uint32_t));
    return inf->joints_accessor && inf->weights_accessor && inf->joints && inf->weights && inf->joint_values &&
           inf->weight_values && inf->used && inf->used_list;
}

/* Scratch sized by what exists: buffer views, meshes, the largest primitive and skin. */
static bool ga__m_alloc(ga_mctx* m) {
    ga__m_measure(m);
    m->names_capacity = 2;
    while (m->names_capacity < 2 * m->max_attributes) m->names_capacity *= 2;
    size_t views = m->doc.buffer_view_count ? m->doc.buffer_view_count : 1;
    size_t meshes = m->doc.mesh_count ? m->doc.mesh_count : 1;
    m->view_usage = ga__calloc_array(&m->alloc, views, 1);
    m->names = ga__alloc_array(&m->alloc, m->names_capacity, sizeof(uint32_t));
    m->mesh_joints = ga__alloc_array(&m->alloc, meshes, sizeof(int32_t));
    m->mesh_skin = ga__alloc_array(&m->alloc, meshes, sizeof(int32_t));
    return m->view_usage && m->names && m->mesh_joints && m->mesh_skin && ga__m_alloc_influences(m);
}

static ga_allocator ga__m_document_allocator(const ga_document* document) {
    /* Documents come from ga_load_*: the impl carries the caller's allocator. */
    const ga_document_impl* impl = (const ga_document_impl*)(const void*)document;
    return ga__allocator_or_default(&impl->allocator);
}

ga_result ga__validate_mesh_data(const ga_document* document, ga_diag_sink* sink) {
    if (!document || !sink) return GA_ERROR_INVALID_ARGUMENT;
    ga_mctx m;
    memset(&m, 0, sizeof m);
    m.doc = ga__m_sanitized(document);
    m.sink = sink;
    m.alloc = ga__m_document_allocator(document);
    if (m.doc.mesh_count == 0) return GA_SUCCESS;
    if (!ga__m_alloc(&m)) {
        ga__m_free(&m);
        return GA_ERROR_OUT_OF_MEMORY;
    }
    ga__m_check_structure(&m);
    ga__m_check_influences(&m);
    ga__m_free(&m);
    return GA_SUCCESS;
}
