/* Poses: one 16-byte aligned float array per bank (ga_bank) in one caller-owned block; reset to the
 * rig's rest pose, copy, allocate in one call. The targets a clip writes are ga_clip_targets (clip.c). */
#include "runtime/runtime.h"

/* Byte offset of every bank inside the block, then the total. */
typedef struct ga__pose_layout {
    size_t offset[GA_BANK_COUNT];
    size_t total;
} ga__pose_layout;

static size_t ga__align16(size_t bytes) { return (bytes + 15u) & ~(size_t)15u; }

/* Banks are 32-bit float counts, so 5 of them fit size_t on 64-bit targets; on 32-bit targets a rig
 * of that size could not have been allocated. */
static ga__pose_layout ga__pose_layout_of(const ga_rig* rig) {
    ga__pose_layout layout;
    size_t total = 0;
    for (uint32_t bank = 0; bank < GA_BANK_COUNT; bank++) {
        layout.offset[bank] = total;
        total += ga__align16((size_t)rig->bank_floats[bank] * sizeof(float));
    }
    layout.total = total;
    return layout;
}

uint32_t ga_rig_bank_floats(const ga_rig* rig, ga_bank bank) {
    return rig && (uint32_t)bank < GA_BANK_COUNT ? rig->bank_floats[bank] : 0;
}

float* ga_pose_bank(const ga_pose* pose, ga_bank bank) {
    if (!pose || (uint32_t)bank >= GA_BANK_COUNT) return NULL;
    float* banks[GA_BANK_COUNT];
    ga__pose_banks(pose, banks);
    return banks[bank];
}

size_t ga_pose_bytes(const ga_rig* rig) { return rig ? ga__pose_layout_of(rig).total : 0; }

ga_result ga_pose_init(const ga_rig* rig, void* memory, size_t bytes, ga_pose* out_pose) {
    if (!rig || !out_pose || (!memory && bytes)) return GA_ERROR_INVALID_ARGUMENT;
    ga__pose_layout layout = ga__pose_layout_of(rig);
    if (bytes < layout.total) return GA_ERROR_BUFFER_TOO_SMALL;
    if (((uintptr_t)memory & 15u) != 0) return GA_ERROR_INVALID_ARGUMENT;
    memset(out_pose, 0, sizeof *out_pose);
    if (!memory) return GA_SUCCESS; /* an empty rig: nothing to lay out */
    uint8_t* base = (uint8_t*)memory;
    /* the node banks always point into the block (translations at its start, for ga_pose_destroy) */
    out_pose->translations = (float*)(base + layout.offset[GA_BANK_TRANSLATION]);
    out_pose->rotations = (float*)(base + layout.offset[GA_BANK_ROTATION]);
    out_pose->scales = (float*)(base + layout.offset[GA_BANK_SCALE]);
    out_pose->weights = rig->bank_floats[GA_BANK_WEIGHTS] ? (float*)(base + layout.offset[GA_BANK_WEIGHTS]) : NULL;
    out_pose->properties = rig->bank_floats[GA_BANK_PROPERTY] ? (float*)(base + layout.offset[GA_BANK_PROPERTY]) : NULL;
    ga_pose_reset(rig, out_pose);
    return GA_SUCCESS;
}

void ga_pose_reset(const ga_rig* rig, ga_pose* pose) {
    if (!rig || !pose) return;
    float* banks[GA_BANK_COUNT];
    ga__pose_banks(pose, banks);
    for (uint32_t bank = 0; bank < GA_BANK_COUNT; bank++)
        if (banks[bank] && rig->bank_floats[bank])
            memcpy(banks[bank], rig->rest_banks[bank], (size_t)rig->bank_floats[bank] * sizeof(float));
}

void ga_pose_copy(const ga_rig* rig, const ga_pose* from, ga_pose* to) {
    if (!rig || !from || !to) return;
    float* source[GA_BANK_COUNT];
    float* destination[GA_BANK_COUNT];
    ga__pose_banks(from, source);
    ga__pose_banks(to, destination);
    for (uint32_t bank = 0; bank < GA_BANK_COUNT; bank++)
        if (source[bank] && destination[bank] && source[bank] != destination[bank] && rig->bank_floats[bank])
            memcpy(destination[bank], source[bank], (size_t)rig->bank_floats[bank] * sizeof(float));
}

ga_result ga_pose_create(const ga_rig* rig, const ga_allocator* allocator, ga_pose* out_pose) {
    if (!out_pose) return GA_ERROR_INVALID_ARGUMENT;
    memset(out_pose, 0, sizeof *out_pose);
    if (!rig) return GA_ERROR_INVALID_ARGUMENT;
    const ga_allocator a = ga__allocator_or_default(allocator); /* NULL: malloc/free */
    const size_t bytes = ga_pose_bytes(rig);
    void* memory = NULL;
    if (bytes) {
        memory = ga__alloc(&a, bytes);
        if (!memory) return GA_ERROR_OUT_OF_MEMORY;
    }
    ga_result result = ga_pose_init(rig, memory, bytes, out_pose);
    if (result != GA_SUCCESS) {
        ga__free(&a, memory);
        memset(out_pose, 0, sizeof *out_pose);
    }
    return result;
}

void ga_pose_destroy(const ga_allocator* allocator, ga_pose* pose) {
    if (!pose) return;
    const ga_allocator a = ga__allocator_or_default(allocator); /* NULL: malloc/free */
    ga__free(&a, pose->translations);                           /* the start of the block */
    memset(pose, 0, sizeof *pose);
}

ga_result ga_pose_property(const ga_rig* rig, const ga_pose* pose, uint32_t property, float* out, uint32_t capacity) {
    if (!rig || !pose || property >= rig->property_count) return GA_ERROR_INVALID_ARGUMENT;
    const ga__rig_property* p = &rig->properties[property];
    if (capacity < p->width) return GA_ERROR_BUFFER_TOO_SMALL;
    if (!out) return GA_ERROR_INVALID_ARGUMENT;
    float* banks[GA_BANK_COUNT];
    ga__pose_banks(pose, banks);
    const float* values = banks[p->bank];
    if (!values) return GA_ERROR_INVALID_ARGUMENT; /* a pose of another rig, or not laid out */
    memcpy(out, values + p->offset, (size_t)p->width * sizeof(float));
    return GA_SUCCESS;
}
