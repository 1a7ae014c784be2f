/* The rig: every document node as a slot in parent-first order, its rest pose, morph weight layout
 * and skins. Built once, immutable afterwards; one allocation. */
#include "model/property.h"
#include "runtime/anim_math.h"
#include "runtime/kernels/kernels.h"
#include "runtime/runtime.h"

#include <stdio.h>

/* One distinct pointer text of the animations' channels, found while planning (rig properties). */
typedef struct ga__rig_pointer {
    const char* text;
    uint32_t length;
    bool usable; /* resolves to an animatable property: becomes a rig property */
    ga_resolved_target target;
} ga__rig_pointer;

/* The distinct pointers of every animation, in order of first appearance (scratch of ga_rig_create). */
typedef struct ga__rig_pointers {
    ga__rig_pointer* items;
    uint32_t* table; /* open addressing on the text: 1 + item, 0 = empty */
    uint32_t count, usable, table_mask;
    uint64_t property_floats; /* floats of GA_BANK_PROPERTY */
    uint64_t text_bytes;      /* the usable texts with their NULs */
} ga__rig_pointers;

/* Byte offsets of the rig's arrays inside its block. */
typedef struct ga__rig_layout {
    ga__layout layout;
    uint64_t parents, slot_node, node_slot, weights_offset, weights_count;
    uint64_t rest_t, rest_r, rest_s, rest_w, skins, joint_slots, inverse_binds;
    uint64_t properties, property_table, property_texts, rest_properties;
    uint32_t property_table_size;
} ga__rig_layout;

/* ---- KHR_animation_pointer properties ------------------------------------------------------- */

/* ga_property_type mirrors the resolver's value types, so a type converts by value. */
_Static_assert(GA_PROPERTY_FLOAT == (int)GA_VALUE_TYPE_FLOAT && GA_PROPERTY_FLOAT2 == (int)GA_VALUE_TYPE_FLOAT2 &&
                   GA_PROPERTY_FLOAT3 == (int)GA_VALUE_TYPE_FLOAT3 && GA_PROPERTY_FLOAT4 == (int)GA_VALUE_TYPE_FLOAT4 &&
                   GA_PROPERTY_QUATERNION == (int)GA_VALUE_TYPE_QUATERNION &&
                   GA_PROPERTY_INT == (int)GA_VALUE_TYPE_INT && GA_PROPERTY_BOOL == (int)GA_VALUE_TYPE_BOOL &&
                   GA_PROPERTY_FLOAT_ARRAY == (int)GA_VALUE_TYPE_FLOAT_ARRAY,
               "ga_property_type and ga_value_type differ");

/* A pointer the runtime can play: a resolved (modelled, animatable) property with at least one float. */
static bool ga__rig_pointer_usable(const ga_resolved_target* target) {
    return target->status == GA_TARGET_RESOLVED && target->value_type >= GA_VALUE_TYPE_FLOAT &&
           target->value_type <= GA_VALUE_TYPE_FLOAT_ARRAY && target->components > 0;
}

/* A node's translation, rotation, scale or weights (whole or one element): the node banks. */
static bool ga__rig_pointer_in_node_banks(const ga_resolved_target* target) {
    return target->object == GA_TARGET_OBJECT_NODE && target->path <= GA_PATH_WEIGHTS;
}

static void ga__rig_pointers_free(const ga_allocator* allocator, ga__rig_pointers* p) {
    ga__free(allocator, p->items);
    ga__free(allocator, p->table);
    memset(p, 0, sizeof *p);
}

/* Finds the distinct pointer texts of every channel (hash table on the text) and resolves each once. */
static ga_result ga__rig_collect_pointers(const ga_document* document, const ga_allocator* allocator,
                                          ga__rig_pointers* p) {
    memset(p, 0, sizeof *p);
    uint64_t channels = 0;
    for (uint32_t a = 0; a < document->animation_count; a++)
        for (uint32_t c = 0; c < document->animations[a].channel_count; c++)
            channels += document->animations[a].channels[c].path == GA_PATH_POINTER;
    if (channels == 0) return GA_SUCCESS;
    if (channels > UINT32_MAX / 4) return GA_ERROR_LIMIT_EXCEEDED;
    uint32_t size = 16;
    while (size < 2 * channels) size *= 2;
    p->table_mask = size - 1;
    p->items = (ga__rig_pointer*)ga__alloc_array(allocator, (size_t)channels, sizeof(ga__rig_pointer));
    p->table = (uint32_t*)ga__calloc_array(allocator, size, sizeof(uint32_t));
    if (!p->items || !p->table) return GA_ERROR_OUT_OF_MEMORY;
    for (uint32_t a = 0; a < document->animation_count; a++) {
        const ga_animation* animation = &document->animations[a];
        for (uint32_t c = 0; c < animation->channel_count; c++) {
            const ga_animation_channel* channel = &animation->channels[c];
            if (channel->path != GA_PATH_POINTER || !channel->pointer.data || channel->pointer.length == 0 ||
                channel->pointer.length > UINT32_MAX - 1)
                continue;
            const char* text = channel->pointer.data;
            const uint32_t length = (uint32_t)channel->pointer.length;
            uint32_t slot = ga__hash_text(text, length) & p->table_mask;
            for (; p->table[slot]; slot = (slot + 1) & p->table_mask) {
                const ga__rig_pointer* seen = &p->items[p->table[slot] - 1];
                if (seen->length == length && memcmp(seen->text, text, length) == 0) break;
            }
            if (p->table[slot]) continue;
            ga__rig_pointer* item = &p->items[p->count];
            p->table[slot] = ++p->count;
            item->text = text;
            item->length = length;
            ga__target_resolve_pointer(document, text, length, &item->target);
            item->usable = ga__rig_pointer_usable(&item->target);
            if (!item->usable) continue;
            p->usable++;
            p->text_bytes += (uint64_t)length + 1;
            if (!ga__rig_pointer_in_node_banks(&item->target)) p->property_floats += item->target.components;
        }
    }
    return GA_SUCCESS;
}

/* The value of a property when no animation drives it: the document's, else the default (zeros when
 * neither exists: such a pointer is invalid, the validator reports it). */
static void ga__rig_property_rest(const ga_document* document, const ga_resolved_target* target, float* out) {
    if (ga__target_rest_value(document, target, out)) return;
    for (uint32_t i = 0; i < target->components; i++) out[i] = 0.0f;
}

/* The rig's properties, their lookup table, texts and rest values; after the hierarchy and the rest
 * pose (node slots and weight offsets). */
static void ga__rig_fill_properties(ga_rig* rig, const ga_document* document, uint8_t* block,
                                    const ga__rig_layout* plan, const ga__rig_pointers* pointers) {
    ga__rig_property* properties = (ga__rig_property*)(block + plan->properties);
    uint32_t* table = (uint32_t*)(block + plan->property_table);
    char* texts = (char*)(block + plan->property_texts);
    float* rest = (float*)(block + plan->rest_properties);
    const uint32_t mask = plan->property_table_size - 1;
    uint32_t count = 0, floats = 0;
    for (uint32_t i = 0; i < pointers->count; i++) {
        const ga__rig_pointer* item = &pointers->items[i];
        if (!item->usable) continue;
        const ga_resolved_target* target = &item->target;
        ga__rig_property* property = &properties[count];
        memcpy(texts, item->text, item->length);
        texts[item->length] = '\0';
        property->pointer = texts;
        property->pointer_length = item->length;
        texts += item->length + 1;
        property->type = (uint32_t)target->value_type;
        property->slot = target->object == GA_TARGET_OBJECT_NODE ? rig->node_slot[target->index] : -1;
        if (ga__rig_pointer_in_node_banks(target)) {
            const uint32_t slot = (uint32_t)property->slot;
            property->bank = (uint32_t)target->path; /* the node banks are numbered as the paths */
            switch (target->path) {
            case GA_PATH_ROTATION:
                property->offset = 4 * slot;
                property->width = 4;
                break;
            case GA_PATH_WEIGHTS:
                property->offset = rig->weights_offset[slot] + (target->element >= 0 ? (uint32_t)target->element : 0);
                property->width = target->element >= 0 ? 1 : rig->weights_count[slot];
                break;
            default:
                property->offset = 3 * slot;
                property->width = 3;
                break;
            }
        } else {
            property->bank = GA_BANK_PROPERTY;
            property->offset = floats;
            property->width = target->components;
            ga__rig_property_rest(document, target, rest + floats);
            floats += target->components;
        }
        uint32_t entry = ga__hash_text(item->text, item->length) & mask;
        while (table[entry]) entry = (entry + 1) & mask;
        table[entry] = ++count;
    }
    rig->property_count = count;
    rig->property_table_mask = mask;
    rig->properties = properties;
    rig->property_table = table;
    rig->bank_floats[GA_BANK_PROPERTY] = floats;
    rig->rest_banks[GA_BANK_PROPERTY] = floats ? rest : NULL;
}

int32_t ga__rig_find_property(const ga_rig* rig, const char* pointer, size_t length) {
    if (!rig || !pointer || rig->property_count == 0) return -1;
    const uint32_t mask = rig->property_table_mask;
    for (uint32_t entry = ga__hash_text(pointer, length) & mask; rig->property_table[entry];
         entry = (entry + 1) & mask) {
        const uint32_t index = rig->property_table[entry] - 1;
        const ga__rig_property* property = &rig->properties[index];
        if (property->pointer_length == length && memcmp(property->pointer, pointer, length) == 0)
            return (int32_t)index;
    }
    return -1;
}

uint32_t ga_rig_property_count(const ga_rig* rig) { return rig ? rig->property_count : 0; }

int32_t ga_rig_find_property(const ga_rig* rig, const char* pointer) {
    return pointer ? ga__rig_find_property(rig, pointer, strlen(pointer)) : -1;
}

ga_result ga_rig_property(const ga_rig* rig, uint32_t property, ga_property_info* out) {
    if (!out) return GA_ERROR_INVALID_ARGUMENT;
    memset(out, 0, sizeof *out);
    if (!rig || property >= rig->property_count) return GA_ERROR_INVALID_ARGUMENT;
    const ga__rig_property* p = &rig->properties[property];
    out->pointer = p->pointer;
    out->pointer_length = p->pointer_length;
    out->type = p->type;
    out->kind = p->type == GA_VALUE_TYPE_QUATERNION                             ? GA_VALUE_QUATERNION
                : p->type == GA_VALUE_TYPE_INT || p->type == GA_VALUE_TYPE_BOOL ? GA_VALUE_DISCRETE
                                                                                : GA_VALUE_VECTOR;
    out->bank = p->bank;
    out->offset = p->offset;
    out->width = p->width;
    out->slot = p->slot;
    return GA_SUCCESS;
}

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
                   "%llu morph weights and property values exceed the runtime memory budget of %llu bytes "
                   "(ga_runtime_options.max_bytes)",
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
                              uint32_t* total_weights, const ga__rig_pointers* pointers) {
    uint64_t n = document->node_count, weights = 0, joints = 0, ibm_floats = 0;
    for (uint32_t i = 0; i < document->node_count; i++)
        weights += ga__node_weights_count(document, &document->nodes[i]);
    ga_result result = ga__rig_check_budget(document, weights + pointers->property_floats, budget, sink);
    if (result != GA_SUCCESS) return result;
    if (pointers->property_floats > UINT32_MAX) return GA_ERROR_LIMIT_EXCEEDED;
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
    uint32_t table_size = 16;
    while (table_size < 2 * (uint64_t)pointers->usable) table_size *= 2; /* usable <= UINT32_MAX / 4 */
    plan->property_table_size = table_size;
    plan->properties = ga__layout_add(l, pointers->usable, sizeof(ga__rig_property));
    plan->property_table = ga__layout_add(l, table_size, sizeof(uint32_t));
    plan->property_texts = ga__layout_add(l, pointers->text_bytes, 1);
    plan->rest_properties = ga__layout_add(l, pointers->property_floats, sizeof(float));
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

static ga_result ga__rig_fill(ga_rig* rig, const ga_document* document, const ga__rig_layout* plan, ga_diag_sink* sink,
                              const ga__rig_pointers* pointers) {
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
    rig->rest_banks[GA_BANK_TRANSLATION] = rest_t;
    rig->rest_banks[GA_BANK_ROTATION] = rest_r;
    rig->rest_banks[GA_BANK_SCALE] = rest_s;
    rig->rest_banks[GA_BANK_WEIGHTS] = rig->total_weights ? rest_w : NULL;
    ga__rig_fill_properties(rig, document, block, plan, pointers);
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
    ga__rig_pointers pointers;
    ga_result result = ga__rig_collect_pointers(document, &allocator, &pointers);
    if (result == GA_SUCCESS)
        result = ga__rig_plan(document, ga__runtime_budget(options, document), &sink, &plan, &total_weights, &pointers);
    ga_rig* rig = result == GA_SUCCESS ? (ga_rig*)ga__alloc(&allocator, (size_t)plan.layout.size) : NULL;
    if (result == GA_SUCCESS && !rig) result = GA_ERROR_OUT_OF_MEMORY;
    if (result != GA_SUCCESS) {
        ga__rig_pointers_free(&allocator, &pointers);
        return result;
    }
    memset(rig, 0, (size_t)plan.layout.size);
    rig->allocator = allocator;
    rig->total_weights = total_weights;
    rig->kernels = kernels;
    result = ga__rig_fill(rig, document, &plan, &sink, &pointers);
    ga__rig_pointers_free(&allocator, &pointers);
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
