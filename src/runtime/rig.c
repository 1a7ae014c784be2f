/* The rig: every document node as a slot in parent-first order, its rest pose, morph weight layout
 * and skins. Built once, immutable afterwards; one allocation. */
#include "runtime/anim_math.h"
#include "runtime/kernels/kernels.h"
#include "runtime/runtime.h"

#include <stdio.h>

/* Byte offsets of the rig's arrays inside its block. */
typedef struct ga__rig_layout {
    ga__layout layout;
    uint64_t parents, slot_node, node_slot, weights_offset, weights_count;
    uint64_t rest_t, rest_r, rest_s, rest_w, skins, joint_slots, inverse_binds;
} ga__rig_layout;

static uint32_t ga__node_weights_count(const ga_document* document, const ga_node* node) {
    if (node->mesh < 0 || (uint32_t)node->mesh >= document->mesh_count) return 0;
    return document->meshes[node->mesh].target_count;
}

/* An IBM accessor usable for `skin`: MAT4 with at least joint_count elements. */
static bool ga__skin_has_usable_ibm(const ga_document* document, const ga_skin* skin) {
    if (skin->inverse_bind_matrices < 0 || (uint32_t)skin->inverse_bind_matrices >= document->accessor_count)
        return false;
    const ga_accessor* accessor = &document->accessors[skin->inverse_bind_matrices];
    return accessor->type == GA_TYPE_MAT4 && accessor->count >= skin->joint_count;
}

/* Floats reserved for a skin's IBMs: the whole accessor (unpack writes all of it), at least the joints. */
static uint64_t ga__skin_ibm_floats(const ga_document* document, const ga_skin* skin) {
    uint64_t count = skin->joint_count;
    if (ga__skin_has_usable_ibm(document, skin)) count = document->accessors[skin->inverse_bind_matrices].count;
    return 16u * count;
}

/* The rig's data that grows with accessor counts rather than with the document's arrays (inverse bind
 * matrices, rest weights) must fit the runtime budget; checked before anything is allocated. */
static ga_result ga__rig_check_budget(const ga_document* document, uint64_t weights, uint64_t budget,
                                      ga_diag_sink* sink) {
    uint64_t bytes = weights * sizeof(float);
    if (bytes > budget) {
        ga__report(sink, GA_SEVERITY_ERROR, "LIMIT_MEMORY", "/meshes",
                   "%llu morph weights exceed the runtime memory budget of %llu bytes (ga_runtime_options.max_bytes)",
                   (unsigned long long)weights, (unsigned long long)budget);
        return GA_ERROR_LIMIT_EXCEEDED;
    }
    for (uint32_t s = 0; s < document->skin_count; s++) {
        bytes += ga__skin_ibm_floats(document, &document->skins[s]) * sizeof(float); /* < 2^32 * 64: no overflow */
        if (bytes <= budget) continue;
        char pointer[48];
        if (ga__skin_has_usable_ibm(document, &document->skins[s]))
            snprintf(pointer, sizeof pointer, "/accessors/%d", document->skins[s].inverse_bind_matrices);
        else snprintf(pointer, sizeof pointer, "/skins/%u/joints", s);
        ga__report(sink, GA_SEVERITY_ERROR, "LIMIT_MEMORY", pointer,
                   "the inverse bind matrices of skin %u exceed the runtime memory budget of %llu bytes "
                   "(ga_runtime_options.max_bytes, default max_memory_ratio x the document's bytes + 1 MiB)",
                   s, (unsigned long long)budget);
        return GA_ERROR_LIMIT_EXCEEDED;
    }
    return GA_SUCCESS;
}

static ga_result ga__rig_plan(const ga_document* document, uint64_t budget, ga_diag_sink* sink, ga__rig_layout* plan,
                              uint32_t* total_weights) {
    uint64_t n = document->node_count, weights = 0, joints = 0, ibm_floats = 0;
    for (uint32_t i = 0; i < document->node_count; i++)
        weights += ga__node_weights_count(document, &document->nodes[i]);
    ga_result result = ga__rig_check_budget(document, weights, budget, sink);
    if (result != GA_SUCCESS) return result;
    for (uint32_t s = 0; s < document->skin_count; s++) {
        joints += document->skins[s].joint_count;
        ibm_floats += ga__skin_ibm_floats(document, &document->skins[s]);
    }
    if (weights > UINT32_MAX) return GA_ERROR_LIMIT_EXCEEDED;
    *total_weights = (uint32_t)weights;
    ga__layout* l = &plan->layout;
    l->size = sizeof(ga_rig);
    l->overflow = false;
    plan->parents = ga__layout_add(l, n, sizeof(int32_t));
    plan->slot_node = ga__layout_add(l, n, sizeof(uint32_t));
    plan->node_slot = ga__layout_add(l, n, sizeof(int32_t));
    plan->weights_offset = ga__layout_add(l, n, sizeof(uint32_t));
    plan->weights_count = ga__layout_add(l, n, sizeof(uint32_t));
    plan->rest_t = ga__layout_add(l, n, 3 * sizeof(float));
    plan->rest_r = ga__layout_add(l, n, 4 * sizeof(float));
    plan->rest_s = ga__layout_add(l, n, 3 * sizeof(float));
    plan->rest_w = ga__layout_add(l, weights, sizeof(float));
    plan->skins = ga__layout_add(l, document->skin_count, sizeof(ga__rig_skin));
    plan->joint_slots = ga__layout_add(l, joints, sizeof(uint32_t));
    plan->inverse_binds = ga__layout_add(l, ibm_floats, sizeof(float));
    return l->overflow ? GA_ERROR_OUT_OF_MEMORY : GA_SUCCESS;
}

/* Slot order and the node <-> slot maps; fails when node_order is missing or not parent-first.
 * Slots are in level order: all roots, then all their children, and so on, each level in the
 * document's depth-first order (siblings stay together). Consecutive slots are then rarely parent and
 * child, so the world pass is not one long chain of dependent products. `depth` and `level_start`
 * are n-entry scratch arrays. */
static ga_result ga__rig_fill_hierarchy(ga_rig* rig, const ga_document* document, int32_t* parents, uint32_t* slot_node,
                                        int32_t* node_slot, uint32_t* depth, uint32_t* level_start) {
    const uint32_t n = document->node_count;
    if (n > 0 && !document->node_order) return GA_ERROR_INVALID_GLTF;
    for (uint32_t i = 0; i < n; i++) {
        node_slot[i] = -1;
        level_start[i] = 0;
    }
    for (uint32_t position = 0; position < n; position++) { /* depths along the depth-first order */
        const uint32_t node = document->node_order[position];
        if (node >= n || node_slot[node] >= 0) return GA_ERROR_INVALID_GLTF;
        const int32_t parent = document->nodes[node].parent;
        if (parent >= (int32_t)n || (parent >= 0 && node_slot[parent] < 0))
            return GA_ERROR_INVALID_GLTF;    /* not parent-first */
        node_slot[node] = (int32_t)position; /* marks the node as seen */
        depth[node] = parent < 0 ? 0 : depth[parent] + 1;
        level_start[depth[node]]++; /* a depth is below n */
    }
    uint32_t next = 0;
    for (uint32_t level = 0; level < n; level++) { /* counts -> first slot of each level */
        const uint32_t count = level_start[level];
        level_start[level] = next;
        next += count;
    }
    for (uint32_t position = 0; position < n; position++) {
        const uint32_t node = document->node_order[position];
        const uint32_t slot = level_start[depth[node]]++;
        slot_node[slot] = node;
        node_slot[node] = (int32_t)slot;
    }
    for (uint32_t slot = 0; slot < n; slot++) {
        const int32_t parent = document->nodes[slot_node[slot]].parent;
        parents[slot] = parent < 0 ? -1 : node_slot[parent];
        if (parents[slot] >= (int32_t)slot) return GA_ERROR_INVALID_GLTF;
    }
    rig->node_count = n;
    return GA_SUCCESS;
}

/* Rest weights: node.weights, else mesh.weights, else 0; a shorter array is padded with zeros. */
static void ga__rest_weights(const ga_document* document, const ga_node* node, uint32_t count, float* out) {
    const float* source = node->weights;
    uint32_t available = node->weights_count;
    if (!source || available == 0) {
        const ga_mesh* mesh = &document->meshes[node->mesh];
        source = mesh->weights;
        available = source ? mesh->weights_count : 0;
    }
    for (uint32_t i = 0; i < count; i++) out[i] = i < available ? source[i] : 0.0f;
}

static void ga__rig_fill_rest(const ga_document* document, const uint32_t* slot_node, float* t, float* r, float* s,
                              uint32_t* weights_offset, uint32_t* weights_count, float* w) {
    uint32_t offset = 0;
    for (uint32_t slot = 0; slot < document->node_count; slot++) {
        const ga_node* node = &document->nodes[slot_node[slot]];
        memcpy(t + 3 * slot, node->translation, 3 * sizeof(float));
        memcpy(r + 4 * slot, node->rotation, 4 * sizeof(float));
        ga__quat_normalize(r + 4 * slot); /* stored rotations need not be unit; a zero one is the identity */
        memcpy(s + 3 * slot, node->scale, 3 * sizeof(float));
        uint32_t count = ga__node_weights_count(document, node);
        weights_offset[slot] = offset;
        weights_count[slot] = count;
        if (count) ga__rest_weights(document, node, count, w + offset);
        offset += count;
    }
}

static void ga__identity_matrices(float* out, uint32_t count) {
    static const float identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    for (uint32_t i = 0; i < count; i++) memcpy(out + 16 * (size_t)i, identity, sizeof identity);
}

/* Decodes a skin's IBMs into `out` (room for ga__skin_ibm_floats); identities when absent or unusable. */
static void ga__decode_ibms(const ga_document* document, uint32_t skin_index, float* out, ga_diag_sink* sink) {
    const ga_skin* skin = &document->skins[skin_index];
    if (skin->inverse_bind_matrices < 0) {
        ga__identity_matrices(out, skin->joint_count);
        return;
    }
    size_t capacity = (size_t)ga__skin_ibm_floats(document, skin);
    if (ga__skin_has_usable_ibm(document, skin) &&
        ga_accessor_unpack_floats(document, (uint32_t)skin->inverse_bind_matrices, out, &capacity) == GA_SUCCESS)
        return;
    char pointer[64];
    snprintf(pointer, sizeof pointer, "/skins/%u/inverseBindMatrices", skin_index);
    ga__report(sink, GA_SEVERITY_WARNING, "RUNTIME_SKIN_IBM_IGNORED", pointer,
               "inverse bind matrices are not a readable MAT4 accessor with one matrix per joint; using identities");
    ga__identity_matrices(out, skin->joint_count);
}

static ga_result ga__rig_fill_skins(ga_rig* rig, const ga_document* document, uint8_t* block,
                                    const ga__rig_layout* plan, ga_diag_sink* sink) {
    ga__rig_skin* skins = (ga__rig_skin*)(block + plan->skins);
    uint32_t* joint_slots = (uint32_t*)(block + plan->joint_slots);
    float* inverse_binds = (float*)(block + plan->inverse_binds);
    for (uint32_t s = 0; s < document->skin_count; s++) {
        const ga_skin* skin = &document->skins[s];
        for (uint32_t j = 0; j < skin->joint_count; j++) {
            if (skin->joints[j] >= document->node_count) return GA_ERROR_INVALID_GLTF;
            joint_slots[j] = (uint32_t)rig->node_slot[skin->joints[j]];
        }
        skins[s].joint_count = skin->joint_count;
        skins[s].joint_slots = joint_slots;
        skins[s].inverse_binds = inverse_binds;
        ga__decode_ibms(document, s, inverse_binds, sink);
        joint_slots += skin->joint_count;
        inverse_binds += ga__skin_ibm_floats(document, skin);
    }
    rig->skins = skins;
    rig->skin_count = document->skin_count;
    return GA_SUCCESS;
}

static ga_result ga__rig_fill(ga_rig* rig, const ga_document* document, const ga__rig_layout* plan,
                              ga_diag_sink* sink) {
    uint8_t* block = (uint8_t*)rig;
    int32_t* parents = (int32_t*)(block + plan->parents);
    uint32_t* slot_node = (uint32_t*)(block + plan->slot_node);
    int32_t* node_slot = (int32_t*)(block + plan->node_slot);
    uint32_t* weights_offset = (uint32_t*)(block + plan->weights_offset);
    uint32_t* weights_count = (uint32_t*)(block + plan->weights_count);
    float* rest_t = (float*)(block + plan->rest_t);
    float* rest_r = (float*)(block + plan->rest_r);
    float* rest_s = (float*)(block + plan->rest_s);
    float* rest_w = (float*)(block + plan->rest_w);
    /* weights_offset and weights_count serve as scratch until the rest pose fills them */
    ga_result result =
        ga__rig_fill_hierarchy(rig, document, parents, slot_node, node_slot, weights_offset, weights_count);
    if (result != GA_SUCCESS) return result;
    rig->parents = parents;
    rig->slot_node = slot_node;
    rig->node_slot = node_slot;
    ga__rig_fill_rest(document, slot_node, rest_t, rest_r, rest_s, weights_offset, weights_count, rest_w);
    rig->weights_offset = weights_offset;
    rig->weights_count = weights_count;
    rig->rest_translations = rest_t;
    rig->rest_rotations = rest_r;
    rig->rest_scales = rest_s;
    rig->rest_weights = rest_w;
    rig->bank_floats[GA_BANK_TRANSLATION] = 3 * rig->node_count;
    rig->bank_floats[GA_BANK_ROTATION] = 4 * rig->node_count;
    rig->bank_floats[GA_BANK_SCALE] = 3 * rig->node_count;
    rig->bank_floats[GA_BANK_WEIGHTS] = rig->total_weights;
    rig->bank_floats[GA_BANK_PROPERTY] = 0; /* KHR_animation_pointer values, later */
    rig->rest_banks[GA_BANK_TRANSLATION] = rest_t;
    rig->rest_banks[GA_BANK_ROTATION] = rest_r;
    rig->rest_banks[GA_BANK_SCALE] = rest_s;
    rig->rest_banks[GA_BANK_WEIGHTS] = rig->total_weights ? rest_w : NULL;
    rig->rest_banks[GA_BANK_PROPERTY] = NULL;
    return ga__rig_fill_skins(rig, document, block, plan, sink);
}

ga_result ga_rig_create(const ga_document* document, const ga_runtime_options* options, ga_rig** out_rig) {
    if (!out_rig) return GA_ERROR_INVALID_ARGUMENT;
    *out_rig = NULL;
    if (!document) return GA_ERROR_INVALID_ARGUMENT;
    ga_diag_sink sink;
    ga__runtime_sink(&sink, options);
    const uint32_t kernel_path = options ? options->kernel_path : GA_KERNEL_PATH_AUTO;
    const ga__kernels* kernels = kernel_path == GA_KERNEL_PATH_AUTO ? ga__kernels_best()
                                 : kernel_path <= GA__SIMD_COUNT    ? ga__kernels_get((int)kernel_path - 1)
                                                                    : NULL;
    if (!kernels) {
        ga__report(&sink, GA_SEVERITY_ERROR, "RUNTIME_KERNEL_PATH_UNSUPPORTED", "",
                   "kernel path %u is not compiled into this build or not supported by this CPU", kernel_path);
        return GA_ERROR_UNSUPPORTED;
    }
    ga_allocator allocator = ga__runtime_allocator(options);
    ga__rig_layout plan;
    uint32_t total_weights = 0;
    ga_result result = ga__rig_plan(document, ga__runtime_budget(options, document), &sink, &plan, &total_weights);
    if (result != GA_SUCCESS) return result;
    ga_rig* rig = (ga_rig*)ga__alloc(&allocator, (size_t)plan.layout.size);
    if (!rig) return GA_ERROR_OUT_OF_MEMORY;
    memset(rig, 0, (size_t)plan.layout.size);
    rig->allocator = allocator;
    rig->total_weights = total_weights;
    rig->kernels = kernels;
    result = ga__rig_fill(rig, document, &plan, &sink);
    if (result != GA_SUCCESS) {
        ga__free(&allocator, rig);
        return result;
    }
    *out_rig = rig;
    return GA_SUCCESS;
}

void ga_rig_free(ga_rig* rig) {
    if (!rig) return;
    ga_allocator allocator = rig->allocator;
    ga__free(&allocator, rig);
}

uint32_t ga_rig_node_count(const ga_rig* rig) { return rig ? rig->node_count : 0; }
const int32_t* ga_rig_parents(const ga_rig* rig) { return rig ? rig->parents : NULL; }

int32_t ga_rig_slot_node(const ga_rig* rig, uint32_t slot) {
    return rig && slot < rig->node_count ? (int32_t)rig->slot_node[slot] : -1;
}

int32_t ga_rig_node_slot(const ga_rig* rig, uint32_t node) {
    return rig && node < rig->node_count ? rig->node_slot[node] : -1;
}

uint32_t ga_rig_weights_offset(const ga_rig* rig, uint32_t slot) {
    return rig && slot < rig->node_count ? rig->weights_offset[slot] : 0;
}

uint32_t ga_rig_weights_count(const ga_rig* rig, uint32_t slot) {
    return rig && slot < rig->node_count ? rig->weights_count[slot] : 0;
}

uint32_t ga_rig_total_weights(const ga_rig* rig) { return rig ? rig->total_weights : 0; }
const char* ga_rig_kernel_path(const ga_rig* rig) { return rig ? rig->kernels->name : ""; }
uint32_t ga_rig_skin_count(const ga_rig* rig) { return rig ? rig->skin_count : 0; }

uint32_t ga_rig_skin_joint_count(const ga_rig* rig, uint32_t skin) {
    return rig && skin < rig->skin_count ? rig->skins[skin].joint_count : 0;
}
