/* Internal layout of the runtime objects (ga_rig, ga_clip), shared by rig.c, pose.c, clip.c, sample.c
 * and world.c. */
#ifndef GA_RUNTIME_H
#define GA_RUNTIME_H

#include "core/internal.h"

/* One skin: joint slots and inverse bind matrices, decoded once at rig creation. */
typedef struct ga__rig_skin {
    uint32_t joint_count;
    const uint32_t* joint_slots; /* joint_count slots */
    const float* inverse_binds;  /* 16 * joint_count, column-major; identities when the skin has none */
} ga__rig_skin;

/* One KHR_animation_pointer property the rig's animations target (rig.c): where its value lives in
 * the pose. Node translation/rotation/scale/weights pointers point into the node banks (the same
 * floats classic channels write); every other property has its own floats in GA_BANK_PROPERTY. */
typedef struct ga__rig_property {
    const char* pointer;     /* NUL-terminated copy of the pointer text */
    uint32_t pointer_length; /* bytes, without the NUL */
    uint32_t type;           /* ga_property_type (numbered as target.h's ga_value_type) */
    uint32_t bank;           /* ga_bank */
    uint32_t offset;         /* first float in the bank */
    uint32_t width;          /* floats */
    int32_t slot;            /* slot of the node for node properties, else -1 */
} ga__rig_property;

struct ga_rig {
    ga_allocator allocator;
    uint32_t node_count;
    uint32_t total_weights;
    uint32_t skin_count;
    const int32_t* parents;         /* per slot: parent slot or -1 (always < slot) */
    const uint32_t* slot_node;      /* per slot: glTF node index */
    const int32_t* node_slot;       /* per glTF node: slot */
    const uint32_t* weights_offset; /* per slot */
    const uint32_t* weights_count;  /* per slot: morph target count of the node's mesh */
    const float* rest_translations; /* 3 per slot */
    const float* rest_rotations;    /* 4 per slot, unit length */
    const float* rest_scales;       /* 3 per slot */
    const float* rest_weights;      /* total_weights */
    const ga__rig_skin* skins;
    uint32_t bank_floats[GA_BANK_COUNT];    /* floats per pose bank */
    const float* rest_banks[GA_BANK_COUNT]; /* the rest pose per bank (NULL when empty) */
    const struct ga__kernels* kernels;      /* the instruction set's inner loops, chosen at creation */
    uint32_t property_count;
    uint32_t property_table_mask;       /* property_table has mask + 1 entries */
    const ga__rig_property* properties; /* in order of first appearance over the animations' channels */
    const uint32_t* property_table;     /* open addressing on the pointer text: 1 + property, 0 = empty */
};

/* The property of pointer text [pointer, pointer + length) (need not be NUL-terminated), or -1. */
int32_t ga__rig_find_property(const ga_rig* rig, const char* pointer, size_t length);

/* FNV-1a of a pointer text (the rig's property table and the raw clip builder). */
static inline uint32_t ga__hash_text(const char* text, size_t length) {
    uint32_t hash = 2166136261u;
    for (size_t i = 0; i < length; i++) hash = (hash ^ (uint8_t)text[i]) * 16777619u;
    return hash;
}

/* How a track is evaluated between two keys; fixed at clip build so the sampler never looks at
 * component types or paths. */
typedef enum ga__track_kind {
    GA__KIND_STEP = 0,      /* copy key k (any component count) */
    GA__KIND_LERP3,         /* translation, scale */
    GA__KIND_LERP,          /* weights (any count) */
    GA__KIND_SLERP,         /* rotation LINEAR: spec slerp of the stored keys, then normalized */
    GA__KIND_CUBIC,         /* Hermite (translation, scale, weights) */
    GA__KIND_CUBIC_ROTATION /* Hermite, then normalized */
} ga__track_kind;

/* Key values of one channel. Its key times live in its ga__time_group. */
typedef struct ga__track {
    const float* values;   /* key k at values + k * stride; cubic keys hold [in-tangent, value, out-tangent] */
    uint32_t components;   /* floats per value: 3, 4 or the morph target count */
    uint32_t stride;       /* floats from one key to the next: the keys of a time group are interleaved */
    uint32_t value_offset; /* components for cubic (the value follows the in-tangent), else 0 */
    uint32_t target;       /* float offset of the target in its pose bank */
    uint8_t bank;          /* ga_bank: selects the pose array */
    uint8_t kind;          /* ga__track_kind */
    uint8_t normalize;     /* 1 for rotations: results are renormalized */
    uint8_t compact;       /* 1: quantized keys in a compact batch of a GA_CLIP_KEYS_COMPACT clip (values NULL) */
    uint32_t channel;      /* channel index in the document animation */
} ga__track;

/* How a batch of tracks of one time group is evaluated: one loop per batch, no per-track dispatch
 * for the common kinds. */
typedef enum ga__batch_type {
    GA__BATCH_TRACKS = 0, /* tracks[first .. first + count): per-track evaluation (STEP, weights, cubic) */
    GA__BATCH_LERP3,      /* LINEAR translations or scales of consecutive slots: `count` floats, contiguous
                              * both in each key and in the pose bank (from `target`) */
    GA__BATCH_SLERP,      /* LINEAR rotations: `count` quaternions stored per key as x[count] y[count]
                              * z[count] w[count]; quaternion i goes to pose.rotations + targets[i] */
    /* GA_CLIP_KEYS_COMPACT (clip_compact.c, sample_compact.c): `offset` counts int16 lanes inside the
     * group's compact key. */
    GA__BATCH_COMPACT_LERP3,        /* LINEAR translations or scales as LERP3: `count` lanes, value i = mid[i] +
                              * lane[i] * step[i] with mid, step at the clip's compact_ranges + range */
    GA__BATCH_COMPACT_STEP3,        /* STEP translations or scales: as COMPACT_LERP3, key k held */
    GA__BATCH_COMPACT_SLERP,        /* LINEAR rotations as SLERP: `count` smallest-three rotations as lanes
                              * a[count] b[count] c[count] (ga__compact_rotation) */
    GA__BATCH_COMPACT_STEP_ROTATION /* STEP rotations: as COMPACT_SLERP, key k held (normalized) */
} ga__batch_type;

typedef struct ga__batch {
    uint32_t type;   /* ga__batch_type */
    uint32_t count;  /* TRACKS: tracks; LERP3: floats; SLERP: quaternions */
    uint32_t offset; /* TRACKS: first track; else float offset of the values inside a key */
    uint32_t target; /* LERP3: float offset in pose bank `bank`; SLERP: first entry of the
                              * clip's slerp_targets */
    uint32_t bank;   /* LERP3: ga_bank (translation or scale) */
    uint32_t range;  /* COMPACT_LERP3 / STEP3: first float of mid[count], step[count] in compact_ranges */
} ga__batch;

/* Tracks with identical key times (the same input accessor, or equal contents) share one key search
 * per sample; they are stored consecutively. The values of all tracks of a group are stored key by
 * key: key k of the group is key_floats floats at values + k * key_floats. */
typedef struct ga__time_group {
    const float* times;  /* key_count strictly increasing key times */
    const float* values; /* key_count * key_floats */
    uint32_t key_count;
    uint32_t key_floats;
    uint32_t first_track;
    uint32_t track_count;
    uint32_t first_batch;
    uint32_t batch_count;
    uint32_t uniform;            /* 1: key k is found in O(1) from (time - first) * inverse_spacing */
    float inverse_spacing;       /* (key_count - 1) / (last - first), when uniform */
    const int16_t* compact_keys; /* GA_CLIP_KEYS_COMPACT: key k at compact_keys + k * compact_lanes */
    uint32_t compact_lanes;      /* int16 lanes per key of the compact batches (0: none) */
} ga__time_group;

/* Floats of the pose that no track writes: copied from the rest pose by ga_sample. */
typedef struct ga__rest_span {
    uint32_t bank;   /* ga_bank: selects the pose and rest arrays */
    uint32_t offset; /* first float */
    uint32_t count;  /* floats */
} ga__rest_span;

struct ga_clip {
    ga_allocator allocator;
    const ga_rig* rig;
    float duration;
    uint32_t track_count;
    uint32_t group_count; /* <= track_count: the cursor needs one entry per group */
    uint32_t batch_count;
    uint32_t rest_span_count;
    const ga__track* tracks; /* ordered by group; in a group: per-track kinds (by kind, channel order),
                              * LINEAR translations and scales (by path, slot), LINEAR rotations (by slot) */
    const ga__time_group* groups;
    const ga__batch* batches;      /* ordered by group */
    const uint32_t* slerp_targets; /* per LINEAR rotation track: float offset in pose.rotations */
    const ga__rest_span* rest_spans;
    const ga_clip_target* targets; /* track_count, the public list (ga_clip_targets) */
    uint32_t clip_keys;            /* ga_clip_keys */
    uint64_t bytes;                /* the one allocation */
    uint64_t range_floats;         /* compact_ranges floats */
    const float* compact_ranges;   /* compact translations and scales: per batch mid[count], step[count] */
};

/* ---- compact clips (GA_CLIP_KEYS_COMPACT) ---- */

/* A rotation key in smallest-three form, three int16 lanes: the top 15 bits of lane j are the
 * component s_j (|s_j| <= 16383) of the j-th of the three components other than the largest, in
 * x y z w order, worth s_j / (16383 sqrt 2); lane a's low bit is bit 0 of the largest's index, lane
 * b's bit 1, lane c's the largest's sign (1: negative). The largest is sqrt(1 - a^2 - b^2 - c^2). */
#define GA__COMPACT_ROTATION_MAX 16383
#define GA__COMPACT_VECTOR_MAX 32767 /* translation and scale lanes are in [-32767, 32767] */

/* The compact clip of a float clip built by clip.c (the float clip is left as it is). */
ga_result ga__clip_compact(const ga_clip* source, const ga_runtime_options* options, ga_clip** out_clip);
/* ga__sample_compact_batch: runtime/sample_compact.h */

/* The arrays of a pose by bank. */
static inline void ga__pose_banks(const ga_pose* pose, float* banks[GA_BANK_COUNT]) {
    banks[GA_BANK_TRANSLATION] = pose->translations;
    banks[GA_BANK_ROTATION] = pose->rotations;
    banks[GA_BANK_SCALE] = pose->scales;
    banks[GA_BANK_WEIGHTS] = pose->weights;
    banks[GA_BANK_PROPERTY] = pose->properties;
}

/* Working memory a rig or raw clip made from `document` may allocate (ga_runtime_options.max_bytes). */
static inline uint64_t ga__runtime_budget(const ga_runtime_options* options, const ga_document* document) {
    if (options && options->max_bytes) return options->max_bytes;
    ga_limits limits;
    memset(&limits, 0, sizeof limits);
    limits.max_memory_ratio = options ? options->max_memory_ratio : 0;
    uint64_t input = 0;
    if (!ga__add_u64(document->json_bytes, document->binary_bytes, &input)) input = UINT64_MAX;
    return ga__memory_budget(&limits, input);
}

/* First guess of the interval of `time` (first <= time) in a uniformly spaced track, clamped to the last
 * interval. Shared by the clip builder, which verifies that the guess is off by at most one interval
 * for every key, and the sampler, which corrects it by one step. */
static inline uint32_t ga__uniform_guess(float time, float first, float inverse_spacing, uint32_t last_interval) {
    float position = (time - first) * inverse_spacing;
    return position < (float)last_interval ? (uint32_t)position : last_interval;
}

/* Sizes one allocation holding several 16-byte aligned arrays: each ga__layout_add returns the byte
 * offset of its array. `overflow` is set when the total does not fit in size_t. */
typedef struct ga__layout {
    uint64_t size;
    bool overflow;
} ga__layout;

static inline uint64_t ga__layout_add(ga__layout* layout, uint64_t count, uint64_t element_size) {
    uint64_t bytes = 0, offset = (layout->size + 15u) & ~(uint64_t)15u;
    if (offset < layout->size || !ga__mul_u64(count, element_size, &bytes) ||
        !ga__add_u64(offset, bytes, &layout->size) || layout->size > (uint64_t)SIZE_MAX - 16u)
        layout->overflow = true;
    return offset;
}

/* The diagnostic sink of runtime options (NULL options: no callback). */
static inline void ga__runtime_sink(ga_diag_sink* sink, const ga_runtime_options* options) {
    ga__sink_init(sink, options ? options->diagnostic : NULL, options ? options->diagnostic_user : NULL, 0);
}

/* The allocator of runtime options with defaults filled in. */
static inline ga_allocator ga__runtime_allocator(const ga_runtime_options* options) {
    ga_allocator none;
    memset(&none, 0, sizeof none);
    return ga__allocator_or_default(options ? &options->allocator : &none);
}

/* ga_pose_world with a given instruction set (a ga__simd from kernels/kernels.h; tests compare them;
 * one this build or CPU lacks runs the scalar kernels). */
void ga__pose_world_using(const ga_rig* rig, const ga_pose* pose, float* out, int simd);
/* ga_sample_ex / ga_sample with a given instruction set; clip and pose must not be NULL. */
void ga__sample_ex_using(const ga_clip* clip, float time, uint32_t* cursor, uint32_t flags, ga_pose* pose, int simd);
void ga__sample_using(const ga_clip* clip, float time, uint32_t* cursor, ga_pose* pose, int simd);

#endif /* GA_RUNTIME_H */
