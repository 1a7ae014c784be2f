/* Semantic (validator-level) checks on a loaded document: animation samplers and channels,
 * KHR_animation_pointer targets, node transforms and morph weights, skins and skinned-mesh nodes.
 * Codes, pointers and conditions follow the Khronos glTF-Validator (see docs/VALIDATION.md).
 * Everything is linear in the document size; scratch memory is proportional to the number of
 * nodes, meshes and channels that exist, never to an untrusted count. */
#include "core/internal.h"
#include "model/accessor_reader.h"
#include "model/target.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

enum { GA_SLOT_T, GA_SLOT_R, GA_SLOT_S, GA_SLOT_W, GA_SLOT_WELEM, GA_NODE_SLOTS };
enum { GA_MESH_W, GA_MESH_WELEM, GA_MESH_SLOTS };

#define GA_UNIT_THRESHOLD_VEC4 0.00769
#define GA_MATRIX_TOLERANCE 0.00005

/* One element target of a pointer channel (/nodes/n/weights/k or /meshes/m/weights/k). */
typedef struct ga_elem_target {
    uint32_t object;  /* node or mesh index */
    uint32_t element; /* k */
    uint32_t channel;
    uint8_t is_mesh;
} ga_elem_target;

typedef struct ga_vctx {
    const ga_document* doc;
    ga_diag_sink* sink;
    ga_allocator alloc;
    int32_t* node_slots;   /* GA_NODE_SLOTS per node: first channel of the animation, or -1 */
    int32_t* mesh_slots;   /* GA_MESH_SLOTS per mesh */
    ga_elem_target* elems; /* element targets of the current animation */
    uint32_t elem_count;
    int32_t* roots;              /* root node of every node's tree (-1 on a broken hierarchy) */
    uint8_t* ancestor_transform; /* 1 when some ancestor has a non-default transform */
    uint32_t* depth;             /* distance to the root */
    int32_t* skin_roots;         /* root of each skin's joint tree, -1 without a common root */
    uint32_t* stamp;             /* per-node scratch marks */
    uint32_t stamp_value;
} ga_vctx;

/* ------------------------------------------------------------------------------------------------
 * Small helpers
 * ---------------------------------------------------------------------------------------------- */

static const ga_accessor* ga__v_accessor(const ga_vctx* v, int32_t index) {
    if (index < 0 || (uint32_t)index >= v->doc->accessor_count) return NULL;
    return &v->doc->accessors[index];
}

static const ga_mesh* ga__v_mesh(const ga_vctx* v, int32_t index) {
    if (index < 0 || (uint32_t)index >= v->doc->mesh_count) return NULL;
    return &v->doc->meshes[index];
}

static uint32_t ga__v_node_targets(const ga_vctx* v, const ga_node* node) {
    const ga_mesh* mesh = node ? ga__v_mesh(v, node->mesh) : NULL;
    return mesh ? mesh->target_count : 0;
}

static const ga_buffer_view* ga__v_view(const ga_vctx* v, int32_t index) {
    if (index < 0 || (uint32_t)index >= v->doc->buffer_view_count) return NULL;
    return &v->doc->buffer_views[index];
}

/* Writes "{VEC4, BYTE normalized}" as the validator prints accessor formats. */
static void ga__v_format_name(char* out, size_t size, ga_accessor_type type, ga_component_type component,
                              int normalized) {
    snprintf(out, size, "{%s, %s%s}", ga_accessor_type_name(type), ga_component_type_name(component),
             normalized ? " normalized" : "");
}

static void ga__v_accessor_format(char* out, size_t size, const ga_accessor* a) {
    ga__v_format_name(out, size, a->type, a->component_type, a->normalized);
}

static int ga__v_has_stride(const ga_vctx* v, const ga_accessor* a) {
    const ga_buffer_view* view = ga__v_view(v, a->buffer_view);
    return view && view->byte_stride != 0;
}

static int ga__v_is_normalized_int(const ga_accessor* a) {
    if (!a->normalized) return 0;
    return a->component_type == GA_COMPONENT_BYTE || a->component_type == GA_COMPONENT_UNSIGNED_BYTE ||
           a->component_type == GA_COMPONENT_SHORT || a->component_type == GA_COMPONENT_UNSIGNED_SHORT;
}

static int ga__v_is_float(const ga_accessor* a) { return a->component_type == GA_COMPONENT_FLOAT && !a->normalized; }

/* Prepares reading an accessor with the one reader (model/accessor_reader.h). Returns false when
 * the accessor has no data at all (no bufferView and no sparse: the validator skips it, like
 * zeros) or its data cannot be read safely. */
static bool ga__v_reader_init(const ga_vctx* v, ga_accessor_reader* r, const ga_accessor* a) {
    if (a->count == 0 || (a->buffer_view < 0 && a->sparse.count == 0)) return false;
    return ga__reader_init(r, v->doc, a) == GA_SUCCESS;
}

/* ------------------------------------------------------------------------------------------------
 * Animation samplers
 * ---------------------------------------------------------------------------------------------- */

static void ga__v_check_input_data(ga_vctx* v, const ga_accessor* input, const ga_ptr* ptr) {
    ga_accessor_reader r;
    ga_reader_cursor cursor = {0, 0};
    if (!ga__v_reader_init(v, &r, input)) return;
    double last = 0.0;
    const uint8_t* floats = ga__reader_float_base(&r);
    /* The common clean case in a few vector instructions per key; otherwise the loop finds and
     * reports every issue. */
    if (floats && r.stride == 4 && ga__floats_increasing_using(floats, input->count, ga__float_scan_best())) return;
    for (uint32_t i = 0; i < input->count; i++) {
        float value = 0.0f;
        if (floats) memcpy(&value, floats + (uint64_t)i * r.stride, sizeof value);
        else ga__reader_next_float(&r, &cursor, 0, &value);
        if (value < 0.0f) {
            ga__report(v->sink, GA_SEVERITY_ERROR, "ACCESSOR_ANIMATION_INPUT_NEGATIVE", ga__ptr_text(ptr),
                       "Animation input accessor element at index %u is negative: %.9g.", i, (double)value);
            continue;
        }
        if (i != 0 && (double)value <= last)
            ga__report(v->sink, GA_SEVERITY_ERROR, "ACCESSOR_ANIMATION_INPUT_NON_INCREASING", ga__ptr_text(ptr),
                       "Animation input accessor element at index %u is less than or equal to previous: "
                       "%.9g <= %.9g.",
                       i, (double)value, last);
        last = (double)value;
    }
}

static void ga__v_check_input(ga_vctx* v, const ga_animation_sampler* s, const ga_accessor* input, const ga_ptr* ptr) {
    if (ga__v_has_stride(v, input))
        ga__report(v->sink, GA_SEVERITY_ERROR, "ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE", ga__ptr_text(ptr),
                   "bufferView.byteStride must not be defined for buffer views used by animation sampler "
                   "accessors.");
    if (input->type != GA_TYPE_SCALAR || !ga__v_is_float(input)) {
        char format[64];
        ga__v_accessor_format(format, sizeof format, input);
        ga__report(v->sink, GA_SEVERITY_ERROR, "ANIMATION_SAMPLER_INPUT_ACCESSOR_INVALID_FORMAT", ga__ptr_text(ptr),
                   "Invalid Animation sampler input accessor format '%s'. Must be one of ('{SCALAR, FLOAT}').", format);
    } else {
        ga__v_check_input_data(v, input, ptr);
    }
    if (!input->has_min || !input->has_max)
        ga__report(v->sink, GA_SEVERITY_ERROR, "ANIMATION_SAMPLER_INPUT_ACCESSOR_WITHOUT_BOUNDS", ga__ptr_text(ptr),
                   "accessor.min and accessor.max must be defined for animation input accessor.");
    if (s->interpolation == GA_INTERPOLATION_CUBICSPLINE && input->count < 2)
        ga__report(v->sink, GA_SEVERITY_ERROR, "ANIMATION_SAMPLER_INPUT_ACCESSOR_TOO_FEW_ELEMENTS", ga__ptr_text(ptr),
                   "Animation sampler output accessor with 'CUBICSPLINE' interpolation must have at least 2 "
                   "elements. Got %u.",
                   input->count);
}

static void ga__v_check_sampler(ga_vctx* v, uint32_t a, uint32_t s) {
    const ga_animation_sampler* sampler = &v->doc->animations[a].samplers[s];
    ga_ptr ptr;
    const ga_accessor* input = ga__v_accessor(v, sampler->input);
    if (input) {
        ga__ptr_defer(&ptr, "/animations/%u/samplers/%u/input", a, s);
        ga__v_check_input(v, sampler, input, &ptr);
    }
    const ga_accessor* output = ga__v_accessor(v, sampler->output);
    if (output && ga__v_has_stride(v, output)) {
        ga__ptr_defer(&ptr, "/animations/%u/samplers/%u/output", a, s);
        ga__report(v->sink, GA_SEVERITY_ERROR, "ANIMATION_SAMPLER_ACCESSOR_WITH_BYTESTRIDE", ga__ptr_text(&ptr),
                   "bufferView.byteStride must not be defined for buffer views used by animation sampler "
                   "accessors.");
    }
}

/* ------------------------------------------------------------------------------------------------
 * Channel targets: what a channel animates, for core paths and KHR_animation_pointer alike.
 * ---------------------------------------------------------------------------------------------- */

typedef enum ga_target_kind {
    GA_TARGET_NONE = 0,     /* nothing we check (unknown path, unmodelled pointer) */
    GA_TARGET_NODE_TRS,     /* node translation / rotation / scale */
    GA_TARGET_NODE_WEIGHTS, /* node weights, the whole array */
    GA_TARGET_NODE_WEIGHT,  /* one node weight */
    GA_TARGET_MESH_WEIGHTS,
    GA_TARGET_MESH_WEIGHT
} ga_target_kind;

typedef struct ga_target {
    ga_target_kind kind;
    ga_path property;               /* translation/rotation/scale/weights */
    uint32_t object;                /* node or mesh */
    uint32_t element;               /* weight index for the *_WEIGHT kinds */
    ga_accessor_type accessor_type; /* of a key value: VEC3, VEC4 (rotation), SCALAR (weights) */
    int resolved;                   /* 0: a pointer that must resolve but does not (already reported) */
} ga_target;

typedef struct ga_chan_ctx {
    uint32_t animation, channel;
    const ga_animation_channel* ch;
    const ga_animation_sampler* sampler; /* NULL when unresolved */
    ga_ptr target_ptr;                   /* /animations/a/channels/c/target */
    ga_ptr pointer_ptr;                  /* .../target/extensions/KHR_animation_pointer/pointer */
} ga_chan_ctx;

/* The validator's view of a resolved target (model/target.c), reporting why a pointer does not
 * resolve at the pointer's JSON pointer (R26-R30). Pointers into objects that are not modelled
 * (materials, cameras, extensions) are left alone. */
static void ga__v_resolve(ga_vctx* v, const ga_chan_ctx* c, ga_target* out) {
    ga_resolved_target r;
    ga__target_resolve_channel(v->doc, c->ch, &r);
    switch (r.status) {
    case GA_TARGET_INVALID_SYNTAX:
        ga__report(v->sink, GA_SEVERITY_ERROR, "PATTERN_MISMATCH", ga__ptr_text(&c->pointer_ptr),
                   "Value '%s' does not match regexp pattern '^(?:\\/(?:[^/~]|~0|~1)*)*$'.", c->ch->pointer.data);
        out->resolved = 0;
        return;
    case GA_TARGET_UNRESOLVED:
        ga__report(v->sink, GA_SEVERITY_ERROR, "KHR_ANIMATION_POINTER_UNRESOLVED_TARGET", ga__ptr_text(&c->pointer_ptr),
                   "Animation pointer '%s' does not resolve to an animatable property: %s.", c->ch->pointer.data,
                   r.reason);
        out->resolved = 0;
        return;
    case GA_TARGET_NO_MORPHS:
        ga__report(v->sink, GA_SEVERITY_ERROR, "ANIMATION_CHANNEL_TARGET_NODE_WEIGHTS_NO_MORPHS",
                   ga__ptr_text(&c->pointer_ptr),
                   "Animation channel cannot target WEIGHTS when mesh does not have morph targets.");
        out->resolved = 0;
        return;
    case GA_TARGET_RESOLVED: break;
    default: return; /* absent or unmodelled: nothing to check */
    }
    out->object = r.index;
    out->accessor_type = ga__target_accessor_type(&r);
    bool mesh = r.object == GA_TARGET_OBJECT_MESH;
    if (r.path == GA_PATH_WEIGHTS && (mesh || r.object == GA_TARGET_OBJECT_NODE)) {
        out->property = GA_PATH_WEIGHTS;
        out->element = r.element >= 0 ? (uint32_t)r.element : 0;
        if (r.element >= 0) out->kind = mesh ? GA_TARGET_MESH_WEIGHT : GA_TARGET_NODE_WEIGHT;
        else out->kind = mesh ? GA_TARGET_MESH_WEIGHTS : GA_TARGET_NODE_WEIGHTS;
    } else if (r.object == GA_TARGET_OBJECT_NODE && r.path <= GA_PATH_SCALE) {
        out->property = r.path;
        out->kind = GA_TARGET_NODE_TRS;
    }
}

/* ------------------------------------------------------------------------------------------------
 * Channel checks
 * ---------------------------------------------------------------------------------------------- */

static void ga__v_check_pointer_channel_shape(ga_vctx* v, const ga_chan_ctx* c) {
    if (c->ch->pointer.length == 0) return;
    ga_ptr ext;
    ga__ptr_set(&ext, "%s/extensions/KHR_animation_pointer", ga__ptr_text(&c->target_ptr));
    if (c->ch->node >= 0)
        ga__report(v->sink, GA_SEVERITY_ERROR, "KHR_ANIMATION_POINTER_ANIMATION_CHANNEL_TARGET_NODE", ext.text,
                   "This extension requires the animation channel target node to be undefined.");
    if (c->ch->path != GA_PATH_POINTER)
        ga__report(v->sink, GA_SEVERITY_ERROR, "KHR_ANIMATION_POINTER_ANIMATION_CHANNEL_TARGET_PATH", ext.text,
                   "This extension requires the animation channel target path to be 'pointer'. Found '%s' instead.",
                   ga_path_name(c->ch->path));
}

/* Node-level rules of a TRS / weights target: matrix nodes, skinned nodes, morph targets. */
static void ga__v_check_target_node(ga_vctx* v, const ga_chan_ctx* c, const ga_target* t) {
    bool pointer = c->ch->path == GA_PATH_POINTER;
    if (t->kind == GA_TARGET_NODE_TRS) {
        const ga_node* node = &v->doc->nodes[t->object];
        /* KHR_animation_pointer keeps translation defined on a matrix node (R30). */
        if (node->has_matrix && !(pointer && t->property == GA_PATH_TRANSLATION))
            ga__report(v->sink, GA_SEVERITY_ERROR, "ANIMATION_CHANNEL_TARGET_NODE_MATRIX",
                       pointer ? ga__ptr_text(&c->pointer_ptr) : ga__ptr_text(&c->target_ptr),
                       "Animation channel cannot target TRS properties of a node with defined matrix.");
        if (node->skin >= 0) {
            ga_ptr path;
            ga__ptr_set(&path, "%s/path", ga__ptr_text(&c->target_ptr));
            ga__report(v->sink, GA_SEVERITY_WARNING, "ANIMATION_CHANNEL_TARGET_NODE_SKIN",
                       pointer ? ga__ptr_text(&c->pointer_ptr) : path.text,
                       "Animated TRS properties will not affect a skinned mesh.");
        }
    } else if (t->kind == GA_TARGET_NODE_WEIGHTS && !pointer) {
        if (ga__v_node_targets(v, &v->doc->nodes[t->object]) == 0)
            ga__report(v->sink, GA_SEVERITY_ERROR, "ANIMATION_CHANNEL_TARGET_NODE_WEIGHTS_NO_MORPHS",
                       ga__ptr_text(&c->target_ptr),
                       "Animation channel cannot target WEIGHTS when mesh does not have morph targets.");
    }
}

static const char* const GA_ROTATION_FORMATS =
    "'{VEC4, FLOAT}', '{VEC4, BYTE normalized}', '{VEC4, UNSIGNED_BYTE normalized}', "
    "'{VEC4, SHORT normalized}', '{VEC4, UNSIGNED_SHORT normalized}'";
static const char* const GA_WEIGHTS_FORMATS =
    "'{SCALAR, FLOAT}', '{SCALAR, BYTE normalized}', '{SCALAR, UNSIGNED_BYTE normalized}', "
    "'{SCALAR, SHORT normalized}', '{SCALAR, UNSIGNED_SHORT normalized}'";

/* Accepted output formats per core path (R11/R12). Sets *list to the validator's list text. */
static bool ga__v_core_output_ok(ga_path path, const ga_accessor* out, const char** list) {
    switch (path) {
    case GA_PATH_TRANSLATION:
    case GA_PATH_SCALE: *list = "'{VEC3, FLOAT}'"; return out->type == GA_TYPE_VEC3 && ga__v_is_float(out);
    case GA_PATH_ROTATION:
        *list = GA_ROTATION_FORMATS;
        return out->type == GA_TYPE_VEC4 && (ga__v_is_float(out) || ga__v_is_normalized_int(out));
    case GA_PATH_WEIGHTS:
        *list = GA_WEIGHTS_FORMATS;
        return out->type == GA_TYPE_SCALAR && (ga__v_is_float(out) || ga__v_is_normalized_int(out));
    default: return true;
    }
}

/* Pointer outputs: any component type converts to float (R29); only the element type matters. */
static bool ga__v_pointer_output_ok(const ga_target* t, const ga_accessor* out, char* list, size_t size) {
    if (t->kind == GA_TARGET_NONE) return true;
    snprintf(list, size, "'{%s, *}'", ga_accessor_type_name(t->accessor_type));
    return out->type == t->accessor_type;
}

static void ga__v_check_output_format(ga_vctx* v, const ga_chan_ctx* c, const ga_target* t, const ga_accessor* out,
                                      const ga_ptr* sampler_ptr) {
    const char* list = "";
    char pointer_list[32];
    bool pointer = c->ch->path == GA_PATH_POINTER;
    bool ok = pointer ? ga__v_pointer_output_ok(t, out, pointer_list, sizeof pointer_list)
                      : ga__v_core_output_ok(c->ch->path, out, &list);
    if (pointer) list = pointer_list;
    if (ok) return;
    char format[64];
    ga__v_accessor_format(format, sizeof format, out);
    ga__report(v->sink, GA_SEVERITY_ERROR, "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_FORMAT",
               ga__ptr_text(sampler_ptr),
               "Invalid animation sampler output accessor format '%s' for path '%s'. Must be one of (%s).", format,
               ga_path_name(c->ch->path), list);
}

/* Values per key of the target: 1 for vectors and single weights, the target count for arrays;
 * 0 = unknown (no check), like the validator for weights channels without morph targets. */
static uint64_t ga__v_values_per_key(const ga_vctx* v, const ga_chan_ctx* c, const ga_target* t) {
    switch (t->kind) {
    case GA_TARGET_NODE_WEIGHTS: return ga__v_node_targets(v, &v->doc->nodes[t->object]);
    case GA_TARGET_MESH_WEIGHTS: return v->doc->meshes[t->object].target_count;
    case GA_TARGET_NONE:
        if (c->ch->path == GA_PATH_WEIGHTS) return 0; /* no node: the validator skips it */
        return t->resolved ? 1 : 0;
    default: return 1;
    }
}

static void ga__v_check_output_count(ga_vctx* v, const ga_chan_ctx* c, const ga_target* t, const ga_accessor* in,
                                     const ga_accessor* out, const ga_ptr* sampler_ptr) {
    uint64_t expected = in->count;
    if (c->sampler->interpolation == GA_INTERPOLATION_CUBICSPLINE) expected *= 3u;
    expected *= ga__v_values_per_key(v, c, t);
    if (expected == 0 || expected == out->count) return;
    ga__report(v->sink, GA_SEVERITY_ERROR, "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT", ga__ptr_text(sampler_ptr),
               "Animation sampler output accessor of count %llu expected. Found %u.", (unsigned long long)expected,
               out->count);
}

/* Reports rotation key `i` (element index) unless its length is within the validator's tolerance. */
static void ga__v_check_quaternion(ga_vctx* v, const float q[4], uint64_t i, const ga_ptr* sampler_ptr) {
    double sum = 0.0;
    for (int k = 0; k < 4; k++) sum += (double)q[k] * (double)q[k];
    double length = sqrt(sum);
    if (fabs(length - 1.0) <= GA_UNIT_THRESHOLD_VEC4) return;
    uint64_t first = i * 4u;
    ga__report(v->sink, GA_SEVERITY_ERROR, "ACCESSOR_ANIMATION_SAMPLER_OUTPUT_NON_NORMALIZED_QUATERNION",
               ga__ptr_text(sampler_ptr),
               "Animation sampler output accessor element at indices %llu..%llu is not of unit length: %.9g.",
               (unsigned long long)first, (unsigned long long)(first + 3u), length);
}

/* Unit length of rotation keys (values only for CUBICSPLINE). Indices are flat component indices. */
static void ga__v_check_quaternions(ga_vctx* v, const ga_accessor* out, int cubic, const ga_ptr* sampler_ptr) {
    ga_accessor_reader r;
    ga_reader_cursor cursor = {0, 0};
    if (out->type != GA_TYPE_VEC4 || !ga__v_reader_init(v, &r, out)) return;
    int normalize = out->component_type != GA_COMPONENT_FLOAT;
    const uint8_t* floats = normalize ? NULL : ga__reader_float_base(&r);
    if (floats) {
        /* Float keys: a vector pre-check skips those surely of unit length; the rest are checked
         * exactly, in order. For CUBICSPLINE the values are elements 1, 4, 7, ... */
        const uint8_t* values = cubic ? floats + r.stride : floats;
        uint64_t step = cubic ? 3u * (uint64_t)r.stride : r.stride;
        uint32_t n = cubic ? (uint32_t)(((uint64_t)out->count + 1u) / 3u) : out->count;
        int simd = ga__float_scan_best();
        for (uint32_t k = ga__quat_unit_skip_using(values, 0, n, step, simd); k < n;
             k = ga__quat_unit_skip_using(values, k + 1, n, step, simd)) {
            float q[4];
            memcpy(q, values + (uint64_t)k * step, sizeof q);
            ga__v_check_quaternion(v, q, cubic ? 3u * (uint64_t)k + 1u : k, sampler_ptr);
        }
        return;
    }
    for (uint32_t i = 0; i < out->count; i++) {
        float q[4];
        ga__reader_next_float(&r, &cursor, normalize ? GA_READ_NORMALIZE : 0, q);
        if (cubic && i % 3u != 1u) continue; /* tangents: no unit-length rule */
        ga__v_check_quaternion(v, q, i, sampler_ptr);
    }
}

static void ga__v_check_channel_sampler(ga_vctx* v, const ga_chan_ctx* c, const ga_target* t) {
    const ga_accessor* out = ga__v_accessor(v, c->sampler->output);
    if (!out) return;
    ga_ptr sampler_ptr;
    ga__ptr_defer(&sampler_ptr, "/animations/%u/channels/%u/sampler", c->animation, c->channel);
    bool rotation =
        c->ch->path == GA_PATH_ROTATION || (t->kind == GA_TARGET_NODE_TRS && t->property == GA_PATH_ROTATION);
    if (rotation)
        ga__v_check_quaternions(v, out, c->sampler->interpolation == GA_INTERPOLATION_CUBICSPLINE, &sampler_ptr);
    ga__v_check_output_format(v, c, t, out, &sampler_ptr);
    const ga_accessor* in = ga__v_accessor(v, c->sampler->input);
    if (in) ga__v_check_output_count(v, c, t, in, out, &sampler_ptr);
}

/* ------------------------------------------------------------------------------------------------
 * Duplicate targets: one slot per (node, property) and (mesh, weights), holding the first channel
 * of the current animation; cleared per animation by revisiting the animation's channels.
 * ---------------------------------------------------------------------------------------------- */

static void ga__v_report_duplicate(ga_vctx* v, uint32_t animation, int32_t earlier, uint32_t later) {
    ga_ptr ptr;
    ga__ptr_set(&ptr, "/animations/%u/channels/%d/target", animation, earlier);
    ga__report(v->sink, GA_SEVERITY_ERROR, "ANIMATION_DUPLICATE_TARGETS", ptr.text,
               "Animation channel has the same target as channel %u.", later);
}

/* Claims `slot` for `channel`: reports a duplicate when it was taken. */
static void ga__v_claim(ga_vctx* v, int32_t* slot, uint32_t animation, uint32_t channel) {
    if (*slot >= 0) ga__v_report_duplicate(v, animation, *slot, channel);
    *slot = (int32_t)channel;
}

static int32_t* ga__v_slots_of(ga_vctx* v, const ga_target* t) {
    bool mesh = t->kind == GA_TARGET_MESH_WEIGHTS || t->kind == GA_TARGET_MESH_WEIGHT;
    return mesh ? &v->mesh_slots[(size_t)t->object * GA_MESH_SLOTS] : &v->node_slots[(size_t)t->object * GA_NODE_SLOTS];
}

static void ga__v_track_target(ga_vctx* v, const ga_chan_ctx* c, const ga_target* t) {
    if (t->kind == GA_TARGET_NONE) return;
    int32_t* slots = ga__v_slots_of(v, t);
    bool mesh = t->kind == GA_TARGET_MESH_WEIGHTS || t->kind == GA_TARGET_MESH_WEIGHT;
    int whole = mesh ? GA_MESH_W : GA_SLOT_W;
    int element = mesh ? GA_MESH_WELEM : GA_SLOT_WELEM;
    if (t->kind == GA_TARGET_NODE_TRS) {
        ga__v_claim(v, &slots[t->property], c->animation, c->channel);
    } else if (t->kind == GA_TARGET_NODE_WEIGHTS || t->kind == GA_TARGET_MESH_WEIGHTS) {
        if (slots[element] >= 0) ga__v_report_duplicate(v, c->animation, slots[element], c->channel);
        ga__v_claim(v, &slots[whole], c->animation, c->channel);
    } else {
        if (slots[whole] >= 0) ga__v_report_duplicate(v, c->animation, slots[whole], c->channel);
        if (slots[element] < 0) slots[element] = (int32_t)c->channel;
        ga_elem_target* e = &v->elems[v->elem_count++];
        e->object = t->object;
        e->element = t->element;
        e->channel = c->channel;
        e->is_mesh = (uint8_t)mesh;
    }
}

static int ga__v_elem_compare(const void* pa, const void* pb) {
    const ga_elem_target* a = (const ga_elem_target*)pa;
    const ga_elem_target* b = (const ga_elem_target*)pb;
    if (a->is_mesh != b->is_mesh) return a->is_mesh < b->is_mesh ? -1 : 1;
    if (a->object != b->object) return a->object < b->object ? -1 : 1;
    if (a->element != b->element) return a->element < b->element ? -1 : 1;
    return a->channel < b->channel ? -1 : (a->channel > b->channel ? 1 : 0);
}

/* Same single weight targeted twice in the animation (sorted, so O(E log E)). */
static void ga__v_check_element_duplicates(ga_vctx* v, uint32_t animation) {
    if (v->elem_count < 2) return;
    qsort(v->elems, v->elem_count, sizeof *v->elems, ga__v_elem_compare);
    for (uint32_t i = 1; i < v->elem_count; i++) {
        const ga_elem_target* a = &v->elems[i - 1];
        const ga_elem_target* b = &v->elems[i];
        if (a->is_mesh == b->is_mesh && a->object == b->object && a->element == b->element)
            ga__v_report_duplicate(v, animation, (int32_t)a->channel, b->channel);
    }
}

static void ga__v_clear_slots(ga_vctx* v, const ga_target* t) {
    if (t->kind == GA_TARGET_NONE) return;
    int32_t* slots = ga__v_slots_of(v, t);
    bool mesh = t->kind == GA_TARGET_MESH_WEIGHTS || t->kind == GA_TARGET_MESH_WEIGHT;
    int n = mesh ? GA_MESH_SLOTS : GA_NODE_SLOTS;
    for (int i = 0; i < n; i++) slots[i] = -1;
}

/* ------------------------------------------------------------------------------------------------
 * Animations
 * ---------------------------------------------------------------------------------------------- */

static void ga__v_channel_init(const ga_vctx* v, ga_chan_ctx* c, uint32_t a, uint32_t i) {
    const ga_animation* anim = &v->doc->animations[a];
    c->animation = a;
    c->channel = i;
    c->ch = &anim->channels[i];
    c->sampler = (c->ch->sampler >= 0 && (uint32_t)c->ch->sampler < anim->sampler_count)
                     ? &anim->samplers[c->ch->sampler]
                     : NULL;
    ga__ptr_defer(&c->target_ptr, "/animations/%u/channels/%u/target", a, i);
    ga__ptr_defer(&c->pointer_ptr, "/animations/%u/channels/%u/target/extensions/KHR_animation_pointer/pointer", a, i);
}

/* The target of a channel, reporting unresolvable pointers only when `report` is set. */
static void ga__v_channel_target(ga_vctx* v, const ga_chan_ctx* c, ga_target* t, int report) {
    memset(t, 0, sizeof *t);
    t->resolved = 1;
    ga_diag_sink* saved = v->sink;
    ga_diag_sink quiet;
    if (!report) {
        ga__sink_init(&quiet, NULL, NULL, 0);
        v->sink = &quiet;
    }
    ga__v_resolve(v, c, t);
    v->sink = saved;
}

static void ga__v_check_channel(ga_vctx* v, uint32_t a, uint32_t i) {
    ga_chan_ctx c;
    ga__v_channel_init(v, &c, a, i);
    ga__v_check_pointer_channel_shape(v, &c);
    ga_target t;
    ga__v_channel_target(v, &c, &t, 1);
    ga__v_check_target_node(v, &c, &t);
    if (c.sampler) ga__v_check_channel_sampler(v, &c, &t);
    ga__v_track_target(v, &c, &t);
}

static void ga__v_check_animation(ga_vctx* v, uint32_t a) {
    const ga_animation* anim = &v->doc->animations[a];
    if (!anim->samplers && anim->sampler_count) return;
    if (!anim->channels && anim->channel_count) return;
    for (uint32_t s = 0; s < anim->sampler_count; s++) ga__v_check_sampler(v, a, s);
    v->elem_count = 0;
    for (uint32_t i = 0; i < anim->channel_count; i++) ga__v_check_channel(v, a, i);
    ga__v_check_element_duplicates(v, a);
    for (uint32_t i = 0; i < anim->channel_count; i++) {
        ga_chan_ctx c;
        ga_target t;
        ga__v_channel_init(v, &c, a, i);
        ga__v_channel_target(v, &c, &t, 0);
        ga__v_clear_slots(v, &t);
    }
}

/* ------------------------------------------------------------------------------------------------
 * Nodes and meshes
 * ---------------------------------------------------------------------------------------------- */

static bool ga__v_is_identity(const float m[16]) {
    for (int i = 0; i < 16; i++)
        if (m[i] != ((i % 5 == 0) ? 1.0f : 0.0f)) return false;
    return true;
}

/* Column-major T * R * S. */
static void ga__v_compose(const float t[3], const float q[4], const float s[3], double out[16]) {
    double x = q[0], y = q[1], z = q[2], w = q[3];
    double r[9] = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),
                   2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
                   2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y)};
    for (int col = 0; col < 3; col++) {
        for (int row = 0; row < 3; row++) out[col * 4 + row] = r[col * 3 + row] * (double)s[col];
        out[col * 4 + 3] = 0.0;
    }
    for (int row = 0; row < 3; row++) out[12 + row] = t[row];
    out[15] = 1.0;
}

static double ga__v_det3(const float m[16]) {
    double a = m[0], b = m[4], c = m[8], d = m[1], e = m[5], f = m[9], g = m[2], h = m[6], i = m[10];
    return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
}

/* Like the validator: exact affine last row, non-zero determinant, and decompose + recompose gives
 * the matrix back (max element error 5e-5, relative to the matrix magnitude when that exceeds 1). */
static bool ga__v_matrix_is_trs(const float m[16]) {
    if (m[3] != 0.0f || m[7] != 0.0f || m[11] != 0.0f || m[15] != 1.0f) return false;
    if (ga__v_det3(m) == 0.0) return false;
    float t[3], r[4], s[3];
    if (!ga__matrix_decompose(m, t, r, s)) return false;
    double back[16], scale = 1.0, error = 0.0;
    ga__v_compose(t, r, s, back);
    for (int i = 0; i < 16; i++) {
        scale = fmax(scale, fabs((double)m[i]));
        error = fmax(error, fabs(back[i] - (double)m[i]));
    }
    return error < GA_MATRIX_TOLERANCE * scale;
}

static void ga__v_check_node_matrix(ga_vctx* v, uint32_t i, const ga_node* node) {
    if (!node->has_matrix) return;
    ga_ptr ptr;
    ga__ptr_set(&ptr, "/nodes/%u/matrix", i);
    if (ga__v_is_identity(node->matrix))
        ga__report(v->sink, GA_SEVERITY_INFO, "NODE_MATRIX_DEFAULT", ptr.text,
                   "Do not specify default transform matrix.");
    else if (!ga__v_matrix_is_trs(node->matrix))
        ga__report(v->sink, GA_SEVERITY_ERROR, "NODE_MATRIX_NON_TRS", ptr.text, "Matrix must be decomposable to TRS.");
}

static void ga__v_check_node_rotation(ga_vctx* v, uint32_t i, const ga_node* node) {
    if (!node->has_rotation || node->has_matrix) return;
    double sum = 0.0;
    for (int k = 0; k < 4; k++) sum += (double)node->rotation[k] * (double)node->rotation[k];
    if (fabs(1.0 - sqrt(sum)) <= GA_UNIT_THRESHOLD_VEC4) return;
    ga_ptr ptr;
    ga__ptr_set(&ptr, "/nodes/%u/rotation", i);
    ga__report(v->sink, GA_SEVERITY_ERROR, "ROTATION_NON_UNIT", ptr.text, "Rotation quaternion must be normalized.");
}

static void ga__v_check_node_mesh(ga_vctx* v, uint32_t i, const ga_node* node) {
    const ga_mesh* mesh = ga__v_mesh(v, node->mesh);
    if (!mesh) return;
    ga_ptr ptr;
    if (node->weights && node->weights_count != mesh->target_count) {
        ga__ptr_set(&ptr, "/nodes/%u/weights", i);
        ga__report(v->sink, GA_SEVERITY_ERROR, "NODE_WEIGHTS_INVALID", ptr.text,
                   "The length of weights array (%u) does not match the number of morph targets (%u).",
                   node->weights_count, mesh->target_count);
    }
    ga__ptr_set(&ptr, "/nodes/%u", i);
    bool has_skin = node->skin >= 0 && (uint32_t)node->skin < v->doc->skin_count;
    if (has_skin && !mesh->has_joints)
        ga__report(v->sink, GA_SEVERITY_ERROR, "NODE_SKIN_WITH_NON_SKINNED_MESH", ptr.text,
                   "Node has skin defined, but mesh has no joints data.");
    if (node->skin < 0 && mesh->has_joints)
        ga__report(v->sink, GA_SEVERITY_WARNING, "NODE_SKINNED_MESH_WITHOUT_SKIN", ptr.text,
                   "Node uses skinned mesh, but has no skin defined.");
}

static void ga__v_check_meshes(ga_vctx* v) {
    for (uint32_t m = 0; m < v->doc->mesh_count; m++) {
        const ga_mesh* mesh = &v->doc->meshes[m];
        if (!mesh->weights || mesh->weights_count == mesh->target_count) continue;
        ga_ptr ptr;
        ga__ptr_set(&ptr, "/meshes/%u/weights", m);
        ga__report(v->sink, GA_SEVERITY_ERROR, "MESH_INVALID_WEIGHTS_COUNT", ptr.text,
                   "The length of weights array (%u) does not match the number of morph targets (%u).",
                   mesh->weights_count, mesh->target_count);
    }
}

/* UNUSED_MESH_WEIGHTS: every node that instantiates a mesh with weights overrides them. Uses
 * mesh_slots as two counters per mesh (users, users with weights). */
static void ga__v_check_unused_mesh_weights(ga_vctx* v) {
    int32_t* counts = v->mesh_slots; /* free after the animations */
    memset(counts, 0, (size_t)v->doc->mesh_count * GA_MESH_SLOTS * sizeof(int32_t));
    for (uint32_t i = 0; i < v->doc->node_count; i++) {
        const ga_node* node = &v->doc->nodes[i];
        if (!ga__v_mesh(v, node->mesh)) continue;
        counts[(size_t)node->mesh * 2]++;
        if (node->weights) counts[(size_t)node->mesh * 2 + 1]++;
    }
    for (uint32_t m = 0; m < v->doc->mesh_count; m++) {
        int32_t users = counts[(size_t)m * 2], overriding = counts[(size_t)m * 2 + 1];
        if (!v->doc->meshes[m].weights || users == 0 || users != overriding) continue;
        ga_ptr ptr;
        ga__ptr_set(&ptr, "/meshes/%u/weights", m);
        ga__report(v->sink, GA_SEVERITY_INFO, "UNUSED_MESH_WEIGHTS", ptr.text,
                   "The static morph target weights are always overridden.");
    }
}

/* A non-default local transform, as the validator's Node.hasTransform. */
static bool ga__v_has_transform(const ga_node* n) {
    if (n->has_matrix) return !ga__v_is_identity(n->matrix);
    return n->translation[0] != 0.0f || n->translation[1] != 0.0f || n->translation[2] != 0.0f ||
           n->rotation[0] != 0.0f || n->rotation[1] != 0.0f || n->rotation[2] != 0.0f || n->rotation[3] != 1.0f ||
           n->scale[0] != 1.0f || n->scale[1] != 1.0f || n->scale[2] != 1.0f;
}

static int32_t ga__v_parent(const ga_vctx* v, uint32_t node) {
    int32_t p = v->doc->nodes[node].parent;
    return (p >= 0 && (uint32_t)p < v->doc->node_count) ? p : -1;
}

/* roots[] and ancestor_transform[] in one parents-first pass over node_order. Without a usable
 * order (broken hierarchy) every node walks its parent chain with a step bound. */
static void ga__v_compute_tree(ga_vctx* v) {
    const ga_document* d = v->doc;
    for (uint32_t i = 0; i < d->node_count; i++) v->roots[i] = -1;
    if (d->node_order) {
        for (uint32_t k = 0; k < d->node_count; k++) {
            uint32_t n = d->node_order[k];
            if (n >= d->node_count) continue;
            int32_t p = ga__v_parent(v, n);
            v->roots[n] = p < 0 ? (int32_t)n : v->roots[p];
            if (v->depth) v->depth[n] = p < 0 ? 0 : v->depth[p] + 1;
            v->ancestor_transform[n] =
                (uint8_t)(p >= 0 && (v->ancestor_transform[p] || ga__v_has_transform(&d->nodes[p])));
        }
        return;
    }
    for (uint32_t n = 0; n < d->node_count; n++) {
        int32_t cur = (int32_t)n;
        for (uint32_t steps = 0; steps <= d->node_count; steps++) {
            int32_t p = ga__v_parent(v, (uint32_t)cur);
            if (p < 0) {
                v->roots[n] = cur;
                if (v->depth) v->depth[n] = steps;
                break;
            }
            if (ga__v_has_transform(&d->nodes[p])) v->ancestor_transform[n] = 1;
            cur = p;
        }
    }
}

static void ga__v_check_nodes(ga_vctx* v) {
    for (uint32_t i = 0; i < v->doc->node_count; i++) {
        const ga_node* node = &v->doc->nodes[i];
        ga__v_check_node_matrix(v, i, node);
        ga__v_check_node_rotation(v, i, node);
        ga__v_check_node_mesh(v, i, node);
    }
}

/* ------------------------------------------------------------------------------------------------
 * Skins
 * ---------------------------------------------------------------------------------------------- */

static void ga__v_check_ibm_data(ga_vctx* v, const ga_accessor* ibm, const char* ptr) {
    ga_accessor_reader r;
    ga_reader_cursor cursor = {0, 0};
    if (!ga__v_reader_init(v, &r, ibm)) return;
    static const int rows[4] = {3, 7, 11, 15};
    for (uint32_t i = 0; i < ibm->count; i++) {
        float m[16];
        ga__reader_next_float(&r, &cursor, 0, m);
        for (int k = 0; k < 4; k++) {
            float want = k == 3 ? 1.0f : 0.0f;
            if (m[rows[k]] == want) continue;
            ga__report(v->sink, GA_SEVERITY_ERROR, "ACCESSOR_INVALID_IBM", ptr,
                       "Matrix element at index %llu (component index %d) contains invalid value: %.9g.",
                       (unsigned long long)i * 16u + (unsigned long long)rows[k], rows[k], (double)m[rows[k]]);
        }
    }
}

static void ga__v_check_ibm(ga_vctx* v, uint32_t s, const ga_skin* skin) {
    const ga_accessor* ibm = ga__v_accessor(v, skin->inverse_bind_matrices);
    if (!ibm) return;
    ga_ptr ptr;
    ga__ptr_set(&ptr, "/skins/%u/inverseBindMatrices", s);
    if (ga__v_has_stride(v, ibm))
        ga__report(v->sink, GA_SEVERITY_ERROR, "SKIN_IBM_ACCESSOR_WITH_BYTESTRIDE", ptr.text,
                   "bufferView.byteStride must not be defined for buffer views used by inverse bind matrices "
                   "accessors.");
    if (ibm->type != GA_TYPE_MAT4 || !ga__v_is_float(ibm)) {
        char format[64];
        ga__v_accessor_format(format, sizeof format, ibm);
        ga__report(v->sink, GA_SEVERITY_ERROR, "SKIN_IBM_INVALID_FORMAT", ptr.text,
                   "Invalid IBM accessor format '%s'. Must be one of ('{MAT4, FLOAT}').", format);
    } else {
        ga__v_check_ibm_data(v, ibm, ptr.text);
    }
    if (ibm->count != skin->joint_count)
        ga__report(v->sink, GA_SEVERITY_ERROR, "INVALID_IBM_ACCESSOR_COUNT", ptr.text,
                   "IBM accessor must have at least %u elements. Found %u.", skin->joint_count, ibm->count);
}

/* Deepest common root of the skin's joints (an ancestor-or-self of every joint), or -1. Each joint
 * walks up until it meets a node stamped by an earlier joint of this skin, so every node is walked
 * at most once per skin. The met node and the current root both lie on one earlier joint's chain:
 * the new common root is the shallower of the two. */
static int32_t ga__v_common_root(ga_vctx* v, const ga_skin* skin) {
    const ga_document* d = v->doc;
    uint32_t mark = ++v->stamp_value;
    int32_t deepest = -1;
    bool first = true;
    for (uint32_t j = 0; j < skin->joint_count; j++) {
        uint32_t joint = skin->joints[j];
        if (joint >= d->node_count) continue;
        int32_t cur = (int32_t)joint, hit = -1;
        for (uint32_t steps = 0; cur >= 0 && steps <= d->node_count; steps++) {
            if (v->stamp[cur] == mark) {
                hit = cur;
                break;
            }
            v->stamp[cur] = mark;
            cur = ga__v_parent(v, (uint32_t)cur);
        }
        if (first) {
            first = false;
            deepest = (int32_t)joint;
            continue;
        }
        if (hit < 0) return -1; /* a separate tree */
        if (v->depth[hit] < v->depth[deepest]) deepest = hit;
    }
    return deepest;
}

static bool ga__v_is_ancestor_or_self(const ga_vctx* v, int32_t ancestor, int32_t node) {
    for (uint32_t steps = 0; node >= 0 && steps <= v->doc->node_count; steps++) {
        if (node == ancestor) return true;
        node = ga__v_parent(v, (uint32_t)node);
    }
    return false;
}

static void ga__v_check_skin_roots(ga_vctx* v, uint32_t s, const ga_skin* skin) {
    if (skin->joint_count == 0) return;
    int32_t root = ga__v_common_root(v, skin);
    v->skin_roots[s] = root >= 0 ? v->roots[root] : -1;
    ga_ptr ptr;
    if (root < 0) {
        ga__ptr_set(&ptr, "/skins/%u/joints", s);
        ga__report(v->sink, GA_SEVERITY_ERROR, "SKIN_NO_COMMON_ROOT", ptr.text, "Joints do not have a common root.");
    }
    if (skin->skeleton < 0 || (uint32_t)skin->skeleton >= v->doc->node_count) return;
    if (root >= 0 && ga__v_is_ancestor_or_self(v, skin->skeleton, root)) return;
    ga__ptr_set(&ptr, "/skins/%u/skeleton", s);
    ga__report(v->sink, GA_SEVERITY_ERROR, "SKIN_SKELETON_INVALID", ptr.text, "Skeleton node is not a common root.");
}

static void ga__v_check_skins(ga_vctx* v) {
    for (uint32_t s = 0; s < v->doc->skin_count; s++) {
        const ga_skin* skin = &v->doc->skins[s];
        ga__v_check_ibm(v, s, skin);
        v->skin_roots[s] = -1;
        if (skin->joints) ga__v_check_skin_roots(v, s, skin);
    }
}

/* NODE_SKIN_NO_SCENE: a scene holding the skinned node's tree must also hold the joints' tree. */
static bool ga__v_scene_misses_joints(const ga_vctx* v, int32_t mesh_root, int32_t joint_root) {
    for (uint32_t s = 0; s < v->doc->scene_count; s++) {
        const ga_scene* scene = &v->doc->scenes[s];
        if (!scene->nodes) continue;
        bool has_mesh = false, has_joints = false;
        for (uint32_t k = 0; k < scene->node_count; k++) {
            has_mesh |= (int32_t)scene->nodes[k] == mesh_root;
            has_joints |= (int32_t)scene->nodes[k] == joint_root;
        }
        if (has_mesh && !has_joints) return true;
    }
    return false;
}

static void ga__v_check_skinned_node(ga_vctx* v, uint32_t i, const ga_node* node) {
    ga_ptr ptr;
    ga__ptr_set(&ptr, "/nodes/%u", i);
    if (ga__v_has_transform(node))
        ga__report(v->sink, GA_SEVERITY_WARNING, "NODE_SKINNED_MESH_LOCAL_TRANSFORMS", ptr.text,
                   "Local transforms will not affect a skinned mesh.");
    if (ga__v_parent(v, i) >= 0) {
        if (v->ancestor_transform[i])
            ga__report(v->sink, GA_SEVERITY_WARNING, "NODE_SKINNED_MESH_PARENT_TRANSFORMS", ptr.text,
                       "Node with a skinned mesh has parent nodes with transforms. Parent transforms will not "
                       "affect a skinned mesh.");
        ga__report(v->sink, GA_SEVERITY_INFO, "NODE_SKINNED_MESH_NON_ROOT", ptr.text,
                   "Node with a skinned mesh is not root. Parent transforms will not affect a skinned mesh.");
    }
    int32_t joint_root = v->skin_roots[node->skin];
    int32_t mesh_root = v->roots[i];
    if (joint_root < 0 || mesh_root < 0 || joint_root == mesh_root) return;
    if (ga__v_scene_misses_joints(v, mesh_root, joint_root))
        ga__report(v->sink, GA_SEVERITY_ERROR, "NODE_SKIN_NO_SCENE", ptr.text,
                   "A node with a skinned mesh is used in a scene that does not contain joint nodes.");
}

static void ga__v_check_skinned_nodes(ga_vctx* v) {
    for (uint32_t i = 0; i < v->doc->node_count; i++) {
        const ga_node* node = &v->doc->nodes[i];
        if (node->skin < 0 || (uint32_t)node->skin >= v->doc->skin_count) continue;
        if (!v->doc->skins[node->skin].joints && v->doc->skins[node->skin].joint_count) continue;
        ga__v_check_skinned_node(v, i, node);
    }
}

/* ------------------------------------------------------------------------------------------------
 * Entry point
 * ---------------------------------------------------------------------------------------------- */

static uint32_t ga__v_max_channels(const ga_document* d) {
    uint32_t most = 0;
    for (uint32_t a = 0; a < d->animation_count; a++)
        if (d->animations[a].channel_count > most) most = d->animations[a].channel_count;
    return most;
}

static void ga__v_free(ga_vctx* v) {
    ga__free(&v->alloc, v->node_slots);
    ga__free(&v->alloc, v->mesh_slots);
    ga__free(&v->alloc, v->elems);
    ga__free(&v->alloc, v->roots);
    ga__free(&v->alloc, v->ancestor_transform);
    ga__free(&v->alloc, v->stamp);
    ga__free(&v->alloc, v->depth);
    ga__free(&v->alloc, v->skin_roots);
}

/* Scratch arrays sized by what exists: nodes, meshes, channels. The per-(node, path) channel slots
 * exist only when some animation has channels, and the skin walk's stamps and depths only when there
 * are skins, so a flood of plain nodes costs 5 bytes of scratch per node. mesh_slots is also reused
 * as per-mesh counters after the animations. */
static bool ga__v_alloc(ga_vctx* v) {
    const ga_document* d = v->doc;
    size_t nodes = d->node_count ? d->node_count : 1, meshes = d->mesh_count ? d->mesh_count : 1;
    size_t channels = ga__v_max_channels(d);
    const bool skins = d->skin_count > 0;
    v->mesh_slots = ga__alloc_array(&v->alloc, meshes * GA_MESH_SLOTS, sizeof(int32_t)); /* also per-mesh counters */
    if (!v->mesh_slots) return false;
    memset(v->mesh_slots, 0xff, meshes * GA_MESH_SLOTS * sizeof(int32_t));
    if (channels) {
        v->node_slots = ga__alloc_array(&v->alloc, nodes * GA_NODE_SLOTS, sizeof(int32_t));
        v->elems = ga__alloc_array(&v->alloc, channels, sizeof(ga_elem_target));
        if (!v->node_slots || !v->elems) return false;
        memset(v->node_slots, 0xff, nodes * GA_NODE_SLOTS * sizeof(int32_t));
    }
    v->roots = ga__alloc_array(&v->alloc, nodes, sizeof(int32_t));
    v->ancestor_transform = ga__calloc_array(&v->alloc, nodes, 1);
    if (skins) {
        v->stamp = ga__calloc_array(&v->alloc, nodes, sizeof(uint32_t));
        v->depth = ga__calloc_array(&v->alloc, nodes, sizeof(uint32_t));
        v->skin_roots = ga__alloc_array(&v->alloc, d->skin_count, sizeof(int32_t));
        if (!v->stamp || !v->depth || !v->skin_roots) return false;
    }
    return v->roots && v->ancestor_transform;
}

static ga_allocator ga__v_document_allocator(const ga_document* document) {
    /* Documents come from ga_load_*: the impl carries the caller's allocator. */
    const ga_document_impl* impl = (const ga_document_impl*)(const void*)document;
    return ga__allocator_or_default(&impl->allocator);
}

/* A shallow copy in which every collection whose array is missing counts as empty, so the checks
 * also run safely on a document that the parser could only partly build. */
static ga_document ga__v_sanitized(const ga_document* d) {
    ga_document safe = *d;
    if (!safe.scenes) safe.scene_count = 0;
    if (!safe.nodes) safe.node_count = 0;
    if (!safe.meshes) safe.mesh_count = 0;
    if (!safe.skins) safe.skin_count = 0;
    if (!safe.accessors) safe.accessor_count = 0;
    if (!safe.buffer_views) safe.buffer_view_count = 0;
    if (!safe.animations) safe.animation_count = 0;
    return safe;
}

GA_API ga_result ga_validate(const ga_document* document, const ga_limits* limits, ga_diagnostic_fn diagnostic,
                             void* diagnostic_user) {
    if (!document) return GA_ERROR_INVALID_ARGUMENT;
    ga_diag_sink sink;
    ga__sink_init(&sink, diagnostic, diagnostic_user, limits ? limits->max_diagnostics : 0);
    ga_document safe = ga__v_sanitized(document);
    ga_vctx v;
    memset(&v, 0, sizeof v);
    v.doc = &safe;
    v.sink = &sink;
    v.alloc = ga__v_document_allocator(document);
    if (!ga__v_alloc(&v)) {
        ga__v_free(&v);
        return GA_ERROR_OUT_OF_MEMORY;
    }
    ga__v_compute_tree(&v);
    for (uint32_t a = 0; a < safe.animation_count; a++) ga__v_check_animation(&v, a);
    ga__v_check_nodes(&v);
    ga__v_check_meshes(&v);
    ga__v_check_unused_mesh_weights(&v);
    ga__v_check_skins(&v);
    ga__v_check_skinned_nodes(&v);
    ga_result mesh_result = ga__validate_mesh_data(document, &sink);
    ga__v_free(&v);
    if (mesh_result != GA_SUCCESS) return mesh_result;
    return sink.errors ? GA_ERROR_INVALID_GLTF : GA_SUCCESS;
}
