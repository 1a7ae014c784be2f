/* The mixer: actions (a clip plus playback state) blended into one pose with the semantics of three.js
 * r187 (AnimationMixer, AnimationAction, PropertyMixer). A "binding" is one animated property of the
 * rig, the three.js PropertyMixer of a track name; here it is a float range of a pose bank (from
 * ga_clip_targets: bank, offset, width, kind), so node properties and KHR_animation_pointer properties
 * blend alike. The mixer's own pose is the accumulator three calls accu; `original` holds the values
 * saved when a property's first user was activated; `additive` the additive accumulator.
 *
 * Each action keeps its targets as runs: consecutive floats (or quaternions) of one bank and kind that
 * it drives with one mask weight. At play and stop ga__plan cuts the node banks into segments that the
 * active layers drive alike, so that a segment's weight sum is one scalar per update and the rig's
 * kernels blend it with one t (kernels.h: ga__mix_blend_fn, 8 or 16 quaternions per step). A layer
 * samples its clip into one scratch pose (targets only) and is blended segment by segment; normal
 * layers first, then rest fill, then the additive layers (the only additive layer of a segment is
 * applied at once). KHR_animation_pointer properties keep per-float weight sums in two pose-shaped
 * blocks (`cumulative`, `cumulative_additive`). Everything is sized at setup; ga_mixer_update and
 * play / stop allocate nothing. */
#include <math.h>
#include <stdlib.h>

#include "runtime/anim_math.h"
#include "runtime/kernels/kernels.h"
#include "runtime/runtime.h"

enum { GA__DEFAULT_MAX_ACTIONS = 16, GA__DEFAULT_MAX_EVENTS = 64 };

/* three's control interpolant: a LinearInterpolant over two float32 positions and values whose result
 * is stored in a Float32Array. */
typedef struct ga__ramp {
    int active;
    float t0, t1, v0, v1;
} ga__ramp;

/* Items an action drives with one weight: `count` floats (VECTOR, DISCRETE) or quaternions
 * (QUATERNION) of bank `bank` from float `offset` on. */
typedef struct ga__mix_run {
    uint32_t bank;   /* ga_bank */
    uint32_t offset; /* first float in the bank */
    uint32_t count;  /* items */
    uint32_t kind;   /* ga_value_kind */
    float mask;      /* per-slot mask weight, > 0 */
    uint32_t legacy; /* blended per float with weight-sum arrays (the property bank, DISCRETE), not by segments */
} ga__mix_run;

/* A segment: items of one bank (floats, or quaternions in the rotation bank) that the same layers
 * drive with the same mask weights while the set of active actions stays the same, so that one weight
 * sum serves them all and the kernels blend them with one t. Rebuilt by ga__plan at play and stop.
 * Vector segments are contiguous; a quaternion segment gathers every rotation driven alike, wherever
 * it is (the kernels load quaternions one by one), so that a mask that interleaves with the slot order
 * still gives one kernel call per layer.
 * Normal and additive layers have their own segments: their sums meet only in apply. */
typedef struct ga__segment {
    uint32_t bank, offset, count; /* offset: first float; count: items */
    uint32_t quaternion;          /* items are x y z w quaternions, at the floats ats[first_at ..] (any order) */
    uint32_t first_at;
    uint32_t drivers; /* additive segments: the active additive actions driving it */
    float sum;        /* this update: the weight sum (reset by apply) */
} ga__segment;

/* One action's part of one segment. */
typedef struct ga__piece {
    uint32_t segment;
    float mask;
} ga__piece;

/* Where the weight sums of a run's items start in `weights` (cumulative or cumulative_additive): at the
 * item's float for vectors and property quaternions (one per run), at slot = float / 4 for the
 * rotation bank, so that its quaternions' weights are contiguous. */
static float* ga__run_weights(float* const* weights, const ga__mix_run* run) {
    return weights[run->bank] + (run->bank == GA_BANK_ROTATION ? run->offset / 4 : run->offset);
}

/* Floats of a run. */
static uint32_t ga__run_floats(const ga__mix_run* run) {
    return run->kind == GA_VALUE_QUATERNION ? 4 * run->count : run->count;
}

typedef struct ga__action {
    const ga_clip* clip;
    double duration;
    uint32_t blend;
    void* reference_memory;
    ga_pose reference;
    uint32_t* cursor;
    uint32_t run_count;
    ga__mix_run* runs;                 /* by bank, then offset */
    uint32_t segment_runs;             /* runs that are not legacy */
    uint32_t piece_first, piece_count; /* its pieces in the mixer's plan (0 while inactive) */
    int unmasked;                      /* every track bound with mask 1: may sample straight into the mixer pose */
    /* playback state, named as in three.js */
    uint32_t loop;
    double repetitions; /* INFINITY = forever */
    int clamp_when_finished;
    int64_t loop_count; /* -1: not started */
    int has_start_time;
    double start_time;
    double time, time_scale, effective_time_scale, weight, effective_weight;
    int paused, enabled;
    ga__ramp weight_ramp, time_scale_ramp;
    int has_restore_time_scale;
    double restore_time_scale;
    int32_t active_index; /* position in the mixer's active list, -1 when inactive */
    double clip_time;     /* this update: the clip time to show */
    double update_weight; /* this update: the effective weight */
    uint32_t sync_group;  /* 0: none */
    int32_t sync_leader;  /* this update: the action whose phase it follows, -1: none (or leads) */
    /* root motion (ga_mixer_set_root_motion) */
    int root_bound; /* the clip drives the root's translation or rotation (mask > 0) */
    float root_mask;
    double root_loops; /* whole loops this update adds: end - start each (signed) */
    int root_previous_valid;
    float root_previous[4]; /* translation x y z, yaw of the last evaluated time */
    float root_start[4], root_end[4];
} ga__action;

/* A bank's floats that some active action drives: [first, end). */
typedef struct ga__span {
    uint32_t first, end;
} ga__span;

struct ga_mixer {
    void* memory; /* the allocation holding the mixer and all its arrays (64-byte aligned from `memory`) */
    ga_allocator allocator;
    const ga_rig* rig;
    const ga__kernels* kernels;
    double time, time_scale;
    size_t pose_bytes; /* pose, original, additive, scratch, cumulative, cumulative_additive: six poses */
    ga_pose pose, original, additive, scratch;
    float* banks[GA_BANK_COUNT];               /* pose */
    float* originals[GA_BANK_COUNT];           /* original */
    float* additives[GA_BANK_COUNT];           /* additive */
    float* scratches[GA_BANK_COUNT];           /* scratch: where a layer samples its clip */
    float* cumulative[GA_BANK_COUNT];          /* normal weight sums of this update (DISCRETE: the largest weight) */
    float* cumulative_additive[GA_BANK_COUNT]; /* additive weight sums (DISCRETE: the normal weight sum) */
    uint32_t* use_counts;                      /* per float of every bank: active actions driving it */
    uint32_t* use_count_of[GA_BANK_COUNT];
    uint8_t* property_kinds; /* per float of the property bank: ga_value_kind + 1, 0: not bound */
    ga__span used[GA_BANK_COUNT];
    uint32_t max_actions, action_count;
    ga__action* actions;
    uint32_t active_count;
    uint32_t* active;       /* action indices in activation order */
    int normal_accumulated; /* some normal action accumulated in this update */
    int apply_needed;       /* this update: apply has work (0: one full-weight direct layer) */
    uint32_t sync_groups;   /* actions with a sync group */
    int32_t root_slot;      /* -1: no root motion */
    uint32_t root_axes;     /* GA_AXIS_* bits */
    int root_yaw;
    double root_weight; /* per update: sum of weights, sum of weighted deltas */
    double root_sum[4];
    ga_root_motion root_motion;
    uint32_t max_events, event_count, events_dropped;
    ga_mixer_event* events;
    /* the plan (ga__plan): segments [0, normal_segments) for normal layers, then the additive ones */
    void* plan_memory;
    uint32_t segment_count, normal_segments, piece_count;
    uint32_t segment_capacity, piece_capacity, boundary_capacity;
    ga__segment* segments;
    ga__piece* pieces;
    uint32_t* ats; /* quaternion segments' float offsets */
    uint32_t at_count, at_capacity;
    uint32_t* boundaries; /* ga__plan's scratch */
    float* signatures;    /* ga__plan's scratch: a row of max_actions per segment of one bank */
};

/* out = a * b (Hamilton product); out may alias neither. */
static void ga__quat_multiply(const float* a, const float* b, float* out) {
    out[0] = a[0] * b[3] + a[3] * b[0] + a[1] * b[2] - a[2] * b[1];
    out[1] = a[1] * b[3] + a[3] * b[1] + a[2] * b[0] - a[0] * b[2];
    out[2] = a[2] * b[3] + a[3] * b[2] + a[0] * b[1] - a[1] * b[0];
    out[3] = a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2];
}

/* ---- ramps (fades and warps) ---- */

static void ga__ramp_set(ga__ramp* ramp, double now, double duration, double from, double to) {
    ramp->active = 1;
    ramp->t0 = (float)now;
    ramp->t1 = (float)(now + duration);
    ramp->v0 = (float)from;
    ramp->v1 = (float)to;
}

/* Interpolant.evaluate on two keys: before the first the first value, from the last on the last. */
static float ga__ramp_eval(const ga__ramp* ramp, double t) {
    const double t0 = ramp->t0, t1 = ramp->t1;
    if (t < t0) return ramp->v0;
    if (!(t < t1)) return ramp->v1;
    const double w1 = (t - t0) / (t1 - t0), w0 = 1 - w1;
    return (float)((double)ramp->v0 * w0 + (double)ramp->v1 * w1);
}

/* ---- lookup ---- */

static ga__action* ga__get(const ga_mixer* mixer, uint32_t action) {
    return mixer && action < mixer->action_count ? &mixer->actions[action] : NULL;
}

static void ga__push_event(ga_mixer* mixer, uint32_t type, uint32_t action, int32_t loop_delta, int32_t direction) {
    if (mixer->event_count >= mixer->max_events) {
        mixer->events_dropped++;
        return;
    }
    ga_mixer_event* e = &mixer->events[mixer->event_count++];
    e->type = type;
    e->action = action;
    e->loop_delta = loop_delta;
    e->direction = direction;
}

static int32_t ga__clamp_i32(double value) {
    if (!(value > -2147483648.0)) return INT32_MIN;
    if (!(value < 2147483647.0)) return INT32_MAX;
    return (int32_t)value;
}

/* ---- creation ---- */

enum { GA__MIXER_POSES = 6 };

ga_result ga_mixer_create(const ga_rig* rig, const ga_mixer_options* options, ga_mixer** out_mixer) {
    if (!out_mixer) return GA_ERROR_INVALID_ARGUMENT;
    *out_mixer = NULL;
    if (!rig) return GA_ERROR_INVALID_ARGUMENT;
    ga_allocator none;
    memset(&none, 0, sizeof none);
    ga_allocator allocator = ga__allocator_or_default(options ? &options->allocator : &none);
    uint32_t max_actions = options && options->max_actions ? options->max_actions : GA__DEFAULT_MAX_ACTIONS;
    uint32_t max_events = options && options->max_events ? options->max_events : GA__DEFAULT_MAX_EVENTS;
    /* One block, the data every update touches first (the mixer, the active list, its pose, the actions)
     * together: with thousands of mixers each update then touches few pages. */
    const size_t pose_bytes = (ga_pose_bytes(rig) + 15u) & ~(size_t)15u;
    uint64_t total_floats = 0;
    for (uint32_t bank = 0; bank < GA_BANK_COUNT; bank++) total_floats += rig->bank_floats[bank];
    const uint32_t property_floats = rig->bank_floats[GA_BANK_PROPERTY];
    ga__layout layout = {0, false};
    ga__layout_add(&layout, 1, sizeof(ga_mixer));
    const uint64_t at_active = ga__layout_add(&layout, max_actions, sizeof(uint32_t));
    layout.size = (layout.size + 63u) & ~(uint64_t)63u; /* the pose on cache lines, as a caller's aligned pose */
    const uint64_t at_pose = ga__layout_add(&layout, 1, pose_bytes);
    const uint64_t at_actions = ga__layout_add(&layout, max_actions, sizeof(ga__action));
    const uint64_t at_events = ga__layout_add(&layout, max_events, sizeof(ga_mixer_event));
    const uint64_t at_poses = ga__layout_add(&layout, GA__MIXER_POSES - 1, pose_bytes);
    const uint64_t at_uses = ga__layout_add(&layout, total_floats, sizeof(uint32_t));
    const uint64_t at_kinds = ga__layout_add(&layout, property_floats, 1);
    if (layout.overflow) return GA_ERROR_OUT_OF_MEMORY;
    uint8_t* memory = (uint8_t*)ga__alloc(&allocator, (size_t)layout.size + 64u);
    if (!memory) return GA_ERROR_OUT_OF_MEMORY;
    uint8_t* block = memory + (64u - ((uintptr_t)memory & 63u)) % 64u;
    memset(block, 0, (size_t)layout.size); /* also the weight sums and use counts: 0 */
    ga_mixer* m = (ga_mixer*)block;
    m->memory = memory;
    m->allocator = allocator;
    m->rig = rig;
    m->kernels = rig->kernels ? rig->kernels : &ga__kernels_scalar;
    m->time_scale = 1;
    m->root_slot = -1;
    m->max_actions = max_actions;
    m->max_events = max_events;
    m->pose_bytes = pose_bytes;
    m->active = (uint32_t*)(block + at_active);
    m->actions = (ga__action*)(block + at_actions);
    m->events = (ga_mixer_event*)(block + at_events);
    m->use_counts = total_floats ? (uint32_t*)(block + at_uses) : NULL;
    m->property_kinds = property_floats ? block + at_kinds : NULL;
    ga_pose weights, weights_additive;
    ga_pose* poses[GA__MIXER_POSES] = {&m->pose, &m->original, &m->additive, &m->scratch, &weights, &weights_additive};
    for (uint32_t i = 0; i < GA__MIXER_POSES; i++) {
        uint8_t* at = i == 0 ? block + at_pose : block + at_poses + (i - 1) * pose_bytes;
        if (ga_pose_init(rig, pose_bytes ? at : NULL, pose_bytes, poses[i]) != GA_SUCCESS) {
            ga__free(&allocator, memory);
            return GA_ERROR_INVALID_ARGUMENT;
        }
    }
    if (pose_bytes) memset(block + at_poses + 3 * pose_bytes, 0, 2 * pose_bytes); /* the weight sums start at 0 */
    ga__pose_banks(&m->pose, m->banks);
    ga__pose_banks(&m->original, m->originals);
    ga__pose_banks(&m->additive, m->additives);
    ga__pose_banks(&m->scratch, m->scratches);
    ga__pose_banks(&weights, m->cumulative);
    ga__pose_banks(&weights_additive, m->cumulative_additive);
    uint64_t first = 0;
    for (uint32_t bank = 0; bank < GA_BANK_COUNT; bank++) {
        m->use_count_of[bank] = rig->bank_floats[bank] ? m->use_counts + first : NULL;
        first += rig->bank_floats[bank];
    }
    *out_mixer = m;
    return GA_SUCCESS;
}

static void ga__action_release(const ga_allocator* allocator, ga__action* a) {
    ga__free(allocator, a->reference_memory);
    ga__free(allocator, a->cursor);
    ga__free(allocator, a->runs);
}

void ga_mixer_free(ga_mixer* mixer) {
    if (!mixer) return;
    ga_allocator allocator = mixer->allocator;
    if (mixer->actions)
        for (uint32_t i = 0; i < mixer->action_count; i++) ga__action_release(&allocator, &mixer->actions[i]);
    ga__free(&allocator, mixer->plan_memory);
    ga__free(&allocator, mixer->memory); /* one block (ga_mixer_create) */
}

/* Whether a clip target is a property of this rig's pose the mixer can bind. */
static int ga__target_bindable(const ga_rig* rig, const ga_clip_target* target) {
    if (target->bank >= GA_BANK_COUNT || target->kind > GA_VALUE_DISCRETE || target->width == 0) return 0;
    if (target->kind == GA_VALUE_QUATERNION && target->width != 4) return 0;
    if (target->slot >= 0 && (uint32_t)target->slot >= rig->node_count) return 0;
    return (uint64_t)target->offset + target->width <= rig->bank_floats[target->bank];
}

static int ga__run_compare(const void* x, const void* y) {
    const ga__mix_run *a = (const ga__mix_run*)x, *b = (const ga__mix_run*)y;
    if (a->bank != b->bank) return a->bank < b->bank ? -1 : 1;
    return a->offset < b->offset ? -1 : a->offset > b->offset;
}

static void ga__action_defaults(ga__action* a) {
    a->loop = GA_LOOP_REPEAT;
    a->repetitions = INFINITY;
    a->loop_count = -1;
    a->time_scale = a->effective_time_scale = 1;
    a->weight = a->effective_weight = 1;
    a->enabled = 1;
    a->active_index = -1;
    a->sync_leader = -1;
}

static void ga__root_prepare(ga_mixer* m, ga__action* a);
static void ga__plan(ga_mixer* m);

/* Sizes the plan for every action added so far plus `added` (setup time: play and stop, which
 * rebuild the plan, allocate nothing). With R runs in all, a bank's run ends cut it into at most 2R
 * intervals; each of the normal and the additive segments covers whole intervals, and an action has
 * at most one piece per interval its runs cover (plus one per run). */
static ga_result ga__plan_reserve(ga_mixer* m, const ga__action* added) {
    uint64_t runs = added->segment_runs;
    for (uint32_t i = 0; i < m->action_count; i++) runs += m->actions[i].segment_runs;
    const uint64_t actions = (uint64_t)m->action_count + 1;
    const uint64_t boundaries = 2 * runs + 1, segments = 3 * boundaries, pieces = runs + actions * boundaries;
    const uint64_t ats = 2 * (uint64_t)m->rig->node_count;
    if (pieces > UINT32_MAX / 2) return GA_ERROR_LIMIT_EXCEEDED;
    ga__layout layout = {0, false};
    const uint64_t at_segments = ga__layout_add(&layout, segments, sizeof(ga__segment));
    const uint64_t at_pieces = ga__layout_add(&layout, pieces, sizeof(ga__piece));
    const uint64_t at_boundaries = ga__layout_add(&layout, boundaries, sizeof(uint32_t));
    const uint64_t at_ats = ga__layout_add(&layout, ats, sizeof(uint32_t));
    const uint64_t at_signatures = ga__layout_add(&layout, boundaries * m->max_actions, sizeof(float));
    if (layout.overflow) return GA_ERROR_OUT_OF_MEMORY;
    uint8_t* memory = (uint8_t*)ga__alloc(&m->allocator, (size_t)layout.size);
    if (!memory) return GA_ERROR_OUT_OF_MEMORY;
    ga__free(&m->allocator, m->plan_memory);
    m->plan_memory = memory;
    m->segments = (ga__segment*)(memory + at_segments);
    m->pieces = (ga__piece*)(memory + at_pieces);
    m->boundaries = (uint32_t*)(memory + at_boundaries);
    m->signatures = (float*)(memory + at_signatures);
    m->ats = (uint32_t*)(memory + at_ats);
    m->at_capacity = (uint32_t)ats;
    m->segment_capacity = (uint32_t)segments;
    m->piece_capacity = (uint32_t)pieces;
    m->boundary_capacity = (uint32_t)boundaries;
    m->segment_count = m->normal_segments = m->piece_count = 0;
    for (uint32_t i = 0; i < m->action_count; i++) m->actions[i].piece_count = 0;
    return GA_SUCCESS;
}

ga_result ga_mixer_add_action(ga_mixer* mixer, const ga_action_desc* desc, uint32_t* out_action) {
    if (!mixer || !desc || !desc->clip || desc->clip->rig != mixer->rig) return GA_ERROR_INVALID_ARGUMENT;
    if (desc->blend != GA_BLEND_NORMAL && desc->blend != GA_BLEND_ADDITIVE && desc->blend != GA_BLEND_ADDITIVE_CLIP)
        return GA_ERROR_INVALID_ARGUMENT;
    const ga_rig* rig = mixer->rig;
    if (desc->mask)
        for (uint32_t slot = 0; slot < rig->node_count; slot++)
            if (!(desc->mask[slot] >= 0.0f && desc->mask[slot] <= 1.0f)) return GA_ERROR_INVALID_ARGUMENT;
    if (mixer->action_count >= mixer->max_actions) return GA_ERROR_LIMIT_EXCEEDED;
    const ga_clip* clip = desc->clip;
    const ga_allocator* allocator = &mixer->allocator;
    ga__action a;
    memset(&a, 0, sizeof a);
    ga__action_defaults(&a);
    a.clip = clip;
    a.duration = clip->duration;
    /* both additive kinds blend as additive; a prepared clip is compared with the identity */
    a.blend = desc->blend == GA_BLEND_NORMAL ? GA_BLEND_NORMAL : GA_BLEND_ADDITIVE;
    ga_result result = GA_ERROR_OUT_OF_MEMORY;
    const int additive = desc->blend != GA_BLEND_NORMAL;
    if (mixer->pose_bytes && additive) {
        a.reference_memory = ga__alloc(allocator, mixer->pose_bytes);
        if (!a.reference_memory) goto fail;
        ga_pose_init(rig, a.reference_memory, mixer->pose_bytes, &a.reference);
    }
    if (clip->track_count) {
        a.cursor = (uint32_t*)ga__alloc_array(allocator, clip->track_count, sizeof(uint32_t));
        a.runs = (ga__mix_run*)ga__alloc_array(allocator, clip->track_count, sizeof(ga__mix_run));
        if (!a.cursor || !a.runs) goto fail;
        memset(a.cursor, 0, clip->track_count * sizeof(uint32_t));
    }
    /* one run per bound target, sorted by (bank, offset), then merged where they continue each other */
    const ga_clip_target* clip_targets = ga_clip_targets(clip);
    for (uint32_t i = 0; i < clip->track_count; i++) {
        const ga_clip_target* t = &clip_targets[i];
        if (!ga__target_bindable(rig, t)) continue;
        const float mask = desc->mask && t->slot >= 0 ? desc->mask[t->slot] : 1.0f;
        if (mask <= 0.0f) continue; /* masked out: as a clip without the track */
        ga__mix_run* run = &a.runs[a.run_count++];
        run->bank = t->bank;
        run->offset = t->offset;
        run->kind = t->kind;
        run->count = t->kind == GA_VALUE_QUATERNION ? 1 : t->width;
        run->mask = mask;
        run->legacy = t->bank == GA_BANK_PROPERTY || t->kind == GA_VALUE_DISCRETE ||
                      (t->bank == GA_BANK_ROTATION) != (t->kind == GA_VALUE_QUATERNION);
    }
    if (a.run_count) qsort(a.runs, a.run_count, sizeof(ga__mix_run), ga__run_compare);
    a.unmasked = !additive && a.run_count == clip->track_count;
    uint32_t merged = 0;
    for (uint32_t i = 0; i < a.run_count; i++) {
        const ga__mix_run* run = &a.runs[i];
        if (run->mask != 1.0f) a.unmasked = 0;
        if (run->bank == GA_BANK_PROPERTY)
            for (uint32_t f = 0; f < ga__run_floats(run); f++)
                mixer->property_kinds[run->offset + f] = (uint8_t)(run->kind + 1);
        ga__mix_run* last = merged ? &a.runs[merged - 1] : NULL;
        const int single = run->kind == GA_VALUE_QUATERNION && run->bank == GA_BANK_PROPERTY; /* see ga__run_weights */
        if (last && !single && last->bank == run->bank && last->kind == run->kind && last->mask == run->mask &&
            last->legacy == run->legacy && last->offset + ga__run_floats(last) == run->offset)
            last->count += run->count;
        else a.runs[merged++] = *run;
    }
    a.run_count = merged;
    for (uint32_t i = 0; i < a.run_count; i++) a.segment_runs += !a.runs[i].legacy;
    if (additive) {
        if (desc->blend == GA_BLEND_ADDITIVE) {
            ga_sample(clip, desc->reference_time, NULL, &a.reference);
        } else { /* differences already in the clip: the reference is the identity */
            float* banks[GA_BANK_COUNT];
            ga__pose_banks(&a.reference, banks);
            for (uint32_t bank = 0; bank < GA_BANK_COUNT; bank++)
                if (banks[bank]) memset(banks[bank], 0, rig->bank_floats[bank] * sizeof(float));
            for (uint32_t i = 0; i < a.run_count; i++)
                if (a.runs[i].kind == GA_VALUE_QUATERNION)
                    for (uint32_t k = 0; k < a.runs[i].count; k++)
                        banks[a.runs[i].bank][a.runs[i].offset + 4 * k + 3] = 1;
        }
        /* makeClipAdditive subtracts conj(normalize(reference)) * q: keep the conjugate ready */
        float* banks[GA_BANK_COUNT];
        ga__pose_banks(&a.reference, banks);
        for (uint32_t i = 0; i < a.run_count; i++) {
            if (a.runs[i].kind != GA_VALUE_QUATERNION) continue;
            for (uint32_t k = 0; k < a.runs[i].count; k++) {
                float* r = banks[a.runs[i].bank] + a.runs[i].offset + 4 * k;
                double q[4] = {r[0], r[1], r[2], r[3]};
                double length = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
                if (length == 0) q[0] = q[1] = q[2] = 0, q[3] = 1, length = 1;
                r[0] = (float)(-q[0] / length), r[1] = (float)(-q[1] / length), r[2] = (float)(-q[2] / length);
                r[3] = (float)(q[3] / length);
            }
        }
    }
    result = ga__plan_reserve(mixer, &a);
    if (result != GA_SUCCESS) goto fail;
    uint32_t index = mixer->action_count++;
    mixer->actions[index] = a;
    ga__root_prepare(mixer, &mixer->actions[index]);
    ga__plan(mixer);
    if (out_action) *out_action = index;
    return GA_SUCCESS;
fail:
    ga__action_release(allocator, &a);
    return result;
}

uint32_t ga_mixer_action_count(const ga_mixer* mixer) { return mixer ? mixer->action_count : 0; }

/* ---- root motion ---- */

/* Rotation about +Y of q (the twist of a swing-twist split), radians in (-pi, pi]. */
static float ga__yaw_of(const float* q) { return 2.0f * atan2f(q[1], q[3]); }

static float ga__wrap_angle(float a) {
    const float pi = 3.14159265f;
    while (a > pi) a -= 2.0f * pi;
    while (a <= -pi) a += 2.0f * pi;
    return a;
}

/* Root translation and yaw in a pose sampled from the action's clip. */
static void ga__root_read(const ga_mixer* m, const ga_pose* pose, float* out) {
    const uint32_t slot = (uint32_t)m->root_slot;
    memcpy(out, pose->translations + 3 * (size_t)slot, 3 * sizeof(float));
    out[3] = ga__yaw_of(pose->rotations + 4 * (size_t)slot);
}

/* Clip time an action shows for its current state (what _updateTime returns for a zero delta). */
static double ga__shown_time(const ga__action* a) {
    if (a->loop_count == -1) return a->time;
    return a->loop == GA_LOOP_PINGPONG && (a->loop_count & 1) == 1 ? a->duration - a->time : a->time;
}

/* Start and end values of the root in the action's clip (setup time). */
static void ga__root_prepare(ga_mixer* m, ga__action* a) {
    a->root_bound = 0;
    a->root_previous_valid = 0;
    if (m->root_slot < 0 || a->blend != GA_BLEND_NORMAL) return;
    const uint32_t root = (uint32_t)m->root_slot;
    for (uint32_t i = 0; i < a->run_count; i++) {
        const ga__mix_run* run = &a->runs[i];
        const uint32_t first = run->offset, end = run->offset + ga__run_floats(run);
        if ((run->bank == GA_BANK_TRANSLATION && first <= 3 * root && 3 * root < end) ||
            (run->bank == GA_BANK_ROTATION && first <= 4 * root && 4 * root < end)) {
            a->root_bound = 1;
            a->root_mask = run->mask;
        }
    }
    if (!a->root_bound) return;
    ga_sample(a->clip, 0.0f, NULL, &m->scratch);
    ga__root_read(m, &m->scratch, a->root_start);
    ga_sample(a->clip, (float)a->duration, NULL, &m->scratch);
    ga__root_read(m, &m->scratch, a->root_end);
}

/* After the action sampled `pose` at its new time with `weight`: its weighted root delta. */
static void ga__root_accumulate(ga_mixer* m, ga__action* a, const ga_pose* pose, double weight) {
    float current[4];
    ga__root_read(m, pose, current);
    if (a->root_previous_valid) {
        const double w = weight * (double)a->root_mask;
        for (int c = 0; c < 3; c++) {
            const double d =
                (double)current[c] - a->root_previous[c] + a->root_loops * (a->root_end[c] - a->root_start[c]);
            m->root_sum[c] += w * d;
        }
        const double yaw = ga__wrap_angle(current[3] - a->root_previous[3]) +
                           a->root_loops * ga__wrap_angle(a->root_end[3] - a->root_start[3]);
        m->root_sum[3] += w * yaw;
        m->root_weight += w;
    }
    memcpy(a->root_previous, current, sizeof current);
    a->root_previous_valid = 1;
}

/* The update's delta, and the root kept in place on the extracted components. */
static void ga__root_finish(ga_mixer* m) {
    memset(&m->root_motion, 0, sizeof m->root_motion);
    if (m->root_slot < 0) return;
    const double scale = m->root_weight >= 1 ? 1 / m->root_weight : 1; /* below 1 the rest adds no motion */
    for (int c = 0; c < 3; c++)
        if (m->root_axes & (1u << c)) m->root_motion.translation[c] = (float)(m->root_sum[c] * scale);
    if (m->root_yaw) m->root_motion.yaw = (float)(m->root_sum[3] * scale);
    const uint32_t slot = (uint32_t)m->root_slot;
    float* t = m->pose.translations + 3 * (size_t)slot;
    for (int c = 0; c < 3; c++)
        if (m->root_axes & (1u << c)) t[c] = m->rig->rest_translations[3 * (size_t)slot + (size_t)c];
    if (m->root_yaw) {
        /* q' = twist(rest) * conj(twist(q)) * q: the rest yaw instead of the animated one */
        float* q = m->pose.rotations + 4 * (size_t)slot;
        const float yaw = ga__yaw_of(q) - ga__yaw_of(m->rig->rest_rotations + 4 * (size_t)slot);
        const float turn[4] = {0.0f, -sinf(0.5f * yaw), 0.0f, cosf(0.5f * yaw)};
        float out[4];
        ga__quat_multiply(turn, q, out);
        memcpy(q, out, sizeof out);
    }
    m->root_weight = 0;
    memset(m->root_sum, 0, sizeof m->root_sum);
}

ga_result ga_mixer_set_root_motion(ga_mixer* mixer, int32_t slot, uint32_t axes, int yaw) {
    if (!mixer || slot >= (int32_t)mixer->rig->node_count || (axes & ~7u)) return GA_ERROR_INVALID_ARGUMENT;
    mixer->root_slot = slot < 0 ? -1 : slot;
    mixer->root_axes = axes;
    mixer->root_yaw = yaw != 0;
    for (uint32_t i = 0; i < mixer->action_count; i++) ga__root_prepare(mixer, &mixer->actions[i]);
    return GA_SUCCESS;
}

void ga_mixer_root_motion(const ga_mixer* mixer, ga_root_motion* out) {
    if (!out) return;
    if (mixer) *out = mixer->root_motion;
    else memset(out, 0, sizeof *out);
}

/* ---- the action state machine (AnimationAction) ---- */

static void ga__stop_fading(ga__action* a) { a->weight_ramp.active = 0; }
static void ga__stop_warping(ga__action* a) {
    a->time_scale_ramp.active = 0;
    a->has_restore_time_scale = 0;
}

static double ga__update_weight(ga__action* a, double time) {
    double weight = 0;
    if (a->enabled) {
        weight = a->weight;
        if (a->weight_ramp.active) {
            const float value = ga__ramp_eval(&a->weight_ramp, time);
            weight *= value;
            if (time > (double)a->weight_ramp.t1) {
                ga__stop_fading(a);
                if (value == 0.0f) a->enabled = 0; /* faded out: disable */
            }
        }
    }
    a->effective_weight = weight;
    return weight;
}

static double ga__update_time_scale(ga__action* a, double time) {
    double time_scale = 0;
    if (!a->paused) {
        time_scale = a->time_scale;
        if (a->time_scale_ramp.active) {
            time_scale *= ga__ramp_eval(&a->time_scale_ramp, time);
            if (time > (double)a->time_scale_ramp.t1) {
                if (time_scale == 0) {
                    a->paused = 1; /* halted */
                } else {
                    if (a->has_restore_time_scale) time_scale = a->restore_time_scale;
                    a->time_scale = time_scale;
                }
                ga__stop_warping(a);
            }
        }
    }
    a->effective_time_scale = time_scale;
    return time_scale;
}

/* The end of the last round: paused with clamp, else disabled; a "finished" event. */
static void ga__finish(ga_mixer* m, uint32_t index, ga__action* a, double time, int32_t direction) {
    if (a->clamp_when_finished) a->paused = 1;
    else a->enabled = 0;
    a->time = time;
    ga__push_event(m, GA_MIXER_EVENT_FINISHED, index, 0, direction);
}

/* AnimationAction._updateTime: advances the action's time, handles loops; returns the clip time to
 * evaluate (mirrored in the odd rounds of a ping-pong). */
static double ga__update_time(ga_mixer* m, uint32_t index, ga__action* a, double delta) {
    const double duration = a->duration;
    double time = a->time + delta;
    int64_t loop_count = a->loop_count;
    const int ping_pong = a->loop == GA_LOOP_PINGPONG;
    a->root_loops = 0;
    if (delta == 0) {
        if (loop_count == -1) return time;
        return ping_pong && (loop_count & 1) == 1 ? duration - time : time;
    }
    if (a->loop == GA_LOOP_ONCE) {
        if (loop_count == -1) a->loop_count = 0;
        if (time >= duration) time = duration;
        else if (time < 0) time = 0;
        else {
            a->time = time;
            return time;
        }
        ga__finish(m, index, a, time, delta < 0 ? -1 : 1);
        return time;
    }
    if (loop_count == -1 && delta >= 0) loop_count = 0; /* backwards, the first pass through 0 is no round */
    if (!(duration > 0)) {
        /* a clip without duration has no rounds: hold time 0 */
        a->loop_count = loop_count;
        a->time = 0;
        return 0;
    }
    if (time >= duration || time < 0) {
        const double loop_delta = floor(time / duration);
        time -= duration * loop_delta;
        loop_count += (int64_t)fabs(loop_delta);
        const double pending = a->repetitions - (double)loop_count;
        if (pending <= 0) {
            /* whole loops played before the finishing boundary (ping-pong motion follows the shown time) */
            const double before = a->repetitions - (double)a->loop_count - 1;
            if (!ping_pong) a->root_loops = (delta > 0 ? 1 : -1) * (before > 0 ? before : 0);
            time = delta > 0 ? duration : 0;
            ga__finish(m, index, a, time, delta > 0 ? 1 : -1);
        } else {
            a->loop_count = loop_count;
            a->time = time;
            if (!ping_pong) a->root_loops = loop_delta;
            ga__push_event(m, GA_MIXER_EVENT_LOOP, index, ga__clamp_i32(loop_delta), 0);
        }
    } else {
        a->loop_count = loop_count;
        a->time = time;
    }
    if (ping_pong && (loop_count & 1) == 1) return duration - time; /* the "pong" round */
    return time;
}

/* DISCRETE floats (int / bool): the heaviest layer's value (the earlier activated on ties).
 * cumulative holds the largest weight so far, cumulative_additive the weight sum (for apply). */
static void ga__mix_discrete(float* value, const float* incoming, float weight, float* largest, float* sum,
                             uint32_t count) {
    for (uint32_t i = 0; i < count; i++) {
        if (weight > largest[i]) {
            value[i] = incoming[i];
            largest[i] = weight;
        }
        sum[i] += weight;
    }
}

/* The original comes back when the layers' weights leave more than the heaviest layer's weight. */
static void ga__apply_discrete(float* value, const float* original, float* largest, float* sum, uint32_t count) {
    for (uint32_t i = 0; i < count; i++) {
        if (sum[i] < GA__MIX_FULL && 1.0f - sum[i] > largest[i]) value[i] = original[i];
        largest[i] = 0.0f;
        sum[i] = 0.0f;
    }
}

/* PropertyMixer.accumulate / accumulateAdditive of the action's legacy runs (property bank, DISCRETE),
 * sampled into the scratch, with per-float weight sums. */
static void ga__accumulate(ga_mixer* m, const ga__action* a, double weight) {
    const ga__kernels* k = m->kernels;
    if (a->blend == GA_BLEND_ADDITIVE) {
        float* references[GA_BANK_COUNT];
        ga__pose_banks(&a->reference, references);
        for (uint32_t i = 0; i < a->run_count; i++) {
            const ga__mix_run* run = &a->runs[i];
            if (!run->legacy) continue;
            const uint32_t b = run->bank, o = run->offset;
            const float w = (float)(weight * (double)run->mask);
            if (run->kind == GA_VALUE_VECTOR)
                k->mix_additive_lerp(m->additives[b] + o, m->scratches[b] + o, references[b] + o, w,
                                     m->cumulative_additive[b] + o, run->count);
            else if (run->kind == GA_VALUE_QUATERNION)
                k->mix_additive_slerp(m->additives[b] + o, m->scratches[b] + o, references[b] + o, w,
                                      ga__run_weights(m->cumulative_additive, run), run->count);
            /* DISCRETE values have no difference to add */
        }
        return;
    }
    for (uint32_t i = 0; i < a->run_count; i++) {
        const ga__mix_run* run = &a->runs[i];
        if (!run->legacy) continue;
        const uint32_t b = run->bank, o = run->offset;
        const float w = (float)(weight * (double)run->mask);
        if (run->kind == GA_VALUE_VECTOR)
            k->mix_lerp(m->banks[b] + o, m->scratches[b] + o, w, m->cumulative[b] + o, run->count);
        else if (run->kind == GA_VALUE_QUATERNION)
            k->mix_slerp(m->banks[b] + o, m->scratches[b] + o, w, ga__run_weights(m->cumulative, run), run->count);
        else
            ga__mix_discrete(m->banks[b] + o, m->scratches[b] + o, w, m->cumulative[b] + o,
                             m->cumulative_additive[b] + o, run->count);
    }
}

/* The first normal layer sampled straight into the mixer pose: only its weights are recorded. */
static void ga__accumulate_direct(ga_mixer* m, const ga__action* a, double weight) {
    for (uint32_t i = 0; i < a->run_count; i++) {
        const ga__mix_run* run = &a->runs[i];
        if (!run->legacy) continue;
        float* c = ga__run_weights(m->cumulative, run);
        const float w = (float)weight; /* direct layers are unmasked */
        for (uint32_t item = 0; item < run->count; item++) c[item] = w;
        if (run->kind == GA_VALUE_DISCRETE)
            for (uint32_t f = 0; f < run->count; f++) m->cumulative_additive[run->bank][run->offset + f] = w;
    }
}

/* First half of AnimationAction._update: start time, time scale, time (loops, events), weight.
 * Followers of a sync group do not advance here (their time comes from the leader). */
static void ga__action_advance(ga_mixer* m, uint32_t index, double time, double delta, double direction) {
    ga__action* a = &m->actions[index];
    a->update_weight = 0;
    if (!a->enabled) {
        ga__update_weight(a, time);
        return;
    }
    if (a->has_start_time) {
        const double running = (time - a->start_time) * direction;
        if (running < 0 || direction == 0) {
            delta = 0;
        } else {
            a->has_start_time = 0;
            delta = direction * running;
        }
    }
    delta *= ga__update_time_scale(a, time);
    if (a->sync_leader >= 0) delta = 0;
    if (a->root_bound && !a->root_previous_valid) { /* the root where this update starts */
        ga_sample_ex(a->clip, (float)ga__shown_time(a), NULL, GA_SAMPLE_TARGETS_ONLY, &m->scratch);
        ga__root_read(m, &m->scratch, a->root_previous);
        a->root_previous_valid = 1;
    }
    a->clip_time = ga__update_time(m, index, a, delta);
    a->update_weight = ga__update_weight(a, time);
    if (!(a->update_weight > 0)) a->root_previous_valid = 0;
}

/* value := slerpFlat(value, incoming, t) over a quaternion segment (t == 1: a copy). */
static void ga__segment_blend_quats(ga_mixer* m, const ga__segment* segment, const float* incoming, float t) {
    float* value = m->banks[GA_BANK_ROTATION];
    const uint32_t* at = m->ats + segment->first_at;
    if (t == 1.0f)
        for (uint32_t j = 0; j < segment->count; j++) memcpy(value + at[j], incoming + at[j], 4 * sizeof(float));
    else m->kernels->mix_blend_slerp(value, incoming, at, t, segment->count);
}

/* PropertyMixer.accumulate over the action's normal segments: sum += w, t = w / sum; the first layer
 * of a segment copies (or, `direct`, has already sampled into the pose). */
static void ga__blend_normal(ga_mixer* m, const ga__action* a, double weight, int direct) {
    const ga__kernels* k = m->kernels;
    const ga__piece* pieces = m->pieces + a->piece_first;
    for (uint32_t i = 0; i < a->piece_count; i++) {
        ga__segment* segment = &m->segments[pieces[i].segment];
        const float w = (float)(weight * (double)pieces[i].mask);
        if (!(w > 0.0f)) continue; /* a weight below float's range adds nothing (and no 0 / 0) */
        const float sum = segment->sum + w, t = w / sum;
        segment->sum = sum;
        if (direct) continue;
        const uint32_t b = segment->bank, o = segment->offset;
        if (segment->quaternion) ga__segment_blend_quats(m, segment, m->scratches[b], t);
        else if (t == 1.0f) memcpy(m->banks[b] + o, m->scratches[b] + o, (size_t)segment->count * sizeof(float));
        else k->mix_blend_lerp(m->banks[b] + o, m->scratches[b] + o, t, segment->count);
    }
}

/* accumulateAdditive over the action's additive segments (after rest fill): the only additive layer
 * of a segment applies at once, several go through the additive accumulator. */
static void ga__blend_additive(ga_mixer* m, const ga__action* a, double weight) {
    const ga__kernels* k = m->kernels;
    const ga__piece* pieces = m->pieces + a->piece_first;
    float* references[GA_BANK_COUNT];
    ga__pose_banks(&a->reference, references);
    for (uint32_t i = 0; i < a->piece_count; i++) {
        ga__segment* segment = &m->segments[pieces[i].segment];
        const float w = (float)(weight * (double)pieces[i].mask);
        if (!(w > 0.0f)) continue;
        const uint32_t b = segment->bank, o = segment->offset, n = segment->count;
        const int first = segment->sum == 0.0f;
        if (segment->quaternion) {
            const uint32_t* at = m->ats + segment->first_at;
            if (segment->drivers == 1) k->mix_add_slerp(m->banks[b], m->scratches[b], references[b], at, w, n);
            else k->mix_accumulate_additive_slerp(m->additives[b], m->scratches[b], references[b], at, w, first, n);
        } else if (segment->drivers == 1) {
            k->mix_add_lerp(m->banks[b] + o, m->scratches[b] + o, references[b] + o, w, n);
        } else {
            k->mix_accumulate_additive_lerp(m->additives[b] + o, m->scratches[b] + o, references[b] + o, w, first, n);
        }
        if (segment->drivers != 1) segment->sum += w;
    }
}

/* Second half: sample at the clip time and accumulate; normal layers (pass GA_BLEND_NORMAL) all come
 * before the additive ones (their sums are independent until apply), each pass in activation order. */
static void ga__action_blend(ga_mixer* m, uint32_t index, uint32_t pass) {
    ga__action* a = &m->actions[index];
    const double weight = a->update_weight, clip_time = a->clip_time;
    if (a->blend != pass || !(weight > 0) || !a->run_count) return;
    const int direct = a->unmasked && !m->normal_accumulated;
    /* The only active action, at full weight: apply would neither fill nor add, so neither it nor
     * the weight sums are needed (and the update touches no more of the mixer than ga_sample would). */
    const int alone = direct && m->active_count == 1 && weight >= (double)GA__MIX_FULL;
    if (direct) {
        /* The first normal layer of the update copies its values (accumulate with a zero cumulative
         * weight): sample its targets straight into the mixer pose. */
        ga_sample_ex(a->clip, (float)clip_time, a->cursor, GA_SAMPLE_TARGETS_ONLY, &m->pose);
        if (!alone && a->run_count > a->segment_runs) ga__accumulate_direct(m, a, weight);
    } else {
        ga_sample_ex(a->clip, (float)clip_time, a->cursor, GA_SAMPLE_TARGETS_ONLY, &m->scratch);
    }
    if (a->root_bound) ga__root_accumulate(m, a, direct ? &m->pose : &m->scratch, weight);
    if (alone) {
        m->apply_needed = 0;
        m->normal_accumulated = 1;
    } else if (a->blend == GA_BLEND_NORMAL) {
        ga__blend_normal(m, a, weight, direct);
        m->normal_accumulated = 1;
    } else {
        ga__blend_additive(m, a, weight);
    }
    if (!direct && a->run_count > a->segment_runs) ga__accumulate(m, a, weight);
}

/* Sync groups (beyond three.js): per group the enabled active member with the largest effective
 * weight leads (the first in activation order on ties); the others follow its phase. */
static void ga__choose_leaders(ga_mixer* m) {
    for (uint32_t i = 0; i < m->active_count; i++) {
        ga__action* a = &m->actions[m->active[i]];
        a->sync_leader = -1;
        if (!a->sync_group || !a->enabled) continue;
        uint32_t best = i;
        for (uint32_t k = 0; k < m->active_count; k++) {
            const ga__action* b = &m->actions[m->active[k]];
            if (b->sync_group != a->sync_group || !b->enabled || !(b->duration > 0)) continue;
            const ga__action* current = &m->actions[m->active[best]];
            if (b->effective_weight > current->effective_weight ||
                (b->effective_weight == current->effective_weight && k < best))
                best = k;
        }
        if (best != i) a->sync_leader = (int32_t)m->active[best];
    }
}

/* Followers take the leader's shown phase (and its loop boundaries, for root motion). */
static void ga__follow_leaders(ga_mixer* m) {
    for (uint32_t i = 0; i < m->active_count; i++) {
        ga__action* a = &m->actions[m->active[i]];
        if (a->sync_leader < 0) continue;
        const ga__action* leader = &m->actions[a->sync_leader];
        const double phase = leader->clip_time / leader->duration;
        a->time = a->clip_time = phase * a->duration;
        a->root_loops = leader->root_loops;
    }
}

/* Apply over the property bank's used span, by the kind of each bound float. */
static void ga__apply_properties(ga_mixer* m, ga__span span) {
    const ga__kernels* k = m->kernels;
    const uint32_t b = GA_BANK_PROPERTY;
    const uint8_t* kinds = m->property_kinds;
    uint32_t f = span.first;
    while (f < span.end) {
        const uint32_t kind = kinds[f];
        if (kind == GA_VALUE_VECTOR + 1) {
            uint32_t end = f + 1;
            while (end < span.end && kinds[end] == kind) end++;
            k->mix_apply_lerp(m->banks[b] + f, m->originals[b] + f, m->additives[b] + f, m->cumulative[b] + f,
                              m->cumulative_additive[b] + f, end - f);
            f = end;
        } else if (kind == GA_VALUE_QUATERNION + 1 && f + 4 <= span.end) {
            k->mix_apply_slerp(m->banks[b] + f, m->originals[b] + f, m->additives[b] + f, m->cumulative[b] + f,
                               m->cumulative_additive[b] + f, 1);
            f += 4;
        } else {
            if (kind == GA_VALUE_DISCRETE + 1)
                ga__apply_discrete(m->banks[b] + f, m->originals[b] + f, m->cumulative[b] + f,
                                   m->cumulative_additive[b] + f, 1);
            f++;
        }
    }
}

/* PropertyMixer.apply, rest fill: every normal segment whose weights sum below 1 mixes the original
 * in by 1 - sum (a copy at 0). */
static void ga__apply_fill(ga_mixer* m) {
    const ga__kernels* k = m->kernels;
    for (uint32_t i = 0; i < m->normal_segments; i++) {
        ga__segment* segment = &m->segments[i];
        const float sum = segment->sum;
        segment->sum = 0.0f;
        if (!(sum < GA__MIX_FULL)) continue;
        const uint32_t b = segment->bank, o = segment->offset;
        const float t = 1.0f - sum;
        if (segment->quaternion) ga__segment_blend_quats(m, segment, m->originals[b], t);
        else if (t == 1.0f) memcpy(m->banks[b] + o, m->originals[b] + o, (size_t)segment->count * sizeof(float));
        else k->mix_blend_lerp(m->banks[b] + o, m->originals[b] + o, t, segment->count);
    }
}

/* PropertyMixer.apply, additive part of the segments with several additive layers. */
static void ga__apply_additive(ga_mixer* m) {
    const ga__kernels* k = m->kernels;
    for (uint32_t i = m->normal_segments; i < m->segment_count; i++) {
        ga__segment* segment = &m->segments[i];
        if (segment->drivers < 2) continue;
        const float sum = segment->sum;
        segment->sum = 0.0f;
        if (!(sum > 0.0f)) continue;
        const uint32_t b = segment->bank, o = segment->offset;
        if (segment->quaternion)
            k->mix_combine_slerp(m->banks[b], m->additives[b], m->ats + segment->first_at, segment->count);
        else k->mix_combine_lerp(m->banks[b] + o, m->additives[b] + o, segment->count);
    }
}

void ga_mixer_update(ga_mixer* mixer, double delta) {
    if (!mixer) return;
    if (!isfinite(delta)) delta = 0;
    delta *= mixer->time_scale;
    const double time = mixer->time += delta;
    const double direction = delta > 0 ? 1 : delta < 0 ? -1 : 0;
    mixer->event_count = 0;
    mixer->events_dropped = 0;
    mixer->normal_accumulated = 0;
    mixer->apply_needed = 1;
    if (mixer->sync_groups) ga__choose_leaders(mixer);
    for (uint32_t i = 0; i < mixer->active_count; i++)
        ga__action_advance(mixer, mixer->active[i], time, delta, direction);
    if (mixer->sync_groups) ga__follow_leaders(mixer);
    for (uint32_t i = 0; i < mixer->active_count; i++) ga__action_blend(mixer, mixer->active[i], GA_BLEND_NORMAL);
    if (mixer->apply_needed) {
        ga__apply_fill(mixer);
        for (uint32_t i = 0; i < mixer->active_count; i++) ga__action_blend(mixer, mixer->active[i], GA_BLEND_ADDITIVE);
        ga__apply_additive(mixer);
        const ga__span properties = mixer->used[GA_BANK_PROPERTY];
        if (properties.first < properties.end) ga__apply_properties(mixer, properties);
    }
    ga__root_finish(mixer);
}

const ga_pose* ga_mixer_pose(const ga_mixer* mixer) { return mixer ? &mixer->pose : NULL; }

const ga_mixer_event* ga_mixer_events(const ga_mixer* mixer, uint32_t* out_count, uint32_t* out_dropped) {
    if (out_count) *out_count = mixer ? mixer->event_count : 0;
    if (out_dropped) *out_dropped = mixer ? mixer->events_dropped : 0;
    return mixer ? mixer->events : NULL;
}

double ga_mixer_time(const ga_mixer* mixer) { return mixer ? mixer->time : 0; }
double ga_mixer_time_scale(const ga_mixer* mixer) { return mixer ? mixer->time_scale : 0; }
void ga_mixer_set_time_scale(ga_mixer* mixer, double time_scale) {
    if (mixer) mixer->time_scale = time_scale;
}

/* ---- activation (AnimationMixer._activateAction / _deactivateAction) ---- */

/* The used span of `bank`: the floats with a use count. */
static void ga__update_span(ga_mixer* m, uint32_t bank) {
    const uint32_t* uses = m->use_count_of[bank];
    uint32_t first = 0, end = m->rig->bank_floats[bank];
    while (first < end && !uses[first]) first++;
    while (end > first && !uses[end - 1]) end--;
    m->used[bank].first = first;
    m->used[bank].end = end;
    if (bank == GA_BANK_ROTATION) { /* whole quaternions */
        m->used[bank].first = first & ~3u;
        m->used[bank].end = (end + 3u) & ~3u;
    }
}

/* The mask with which `a` drives float `f` of `bank` through a segment run, or -1. */
static float ga__covering_mask(const ga__action* a, uint32_t bank, uint32_t f) {
    for (uint32_t i = 0; i < a->run_count; i++) {
        const ga__mix_run* run = &a->runs[i];
        if (run->bank > bank || (run->bank == bank && run->offset > f)) break;
        if (run->bank == bank && !run->legacy && f < run->offset + ga__run_floats(run)) return run->mask;
    }
    return -1.0f;
}

static int ga__u32_compare(const void* x, const void* y) {
    const uint32_t a = *(const uint32_t*)x, b = *(const uint32_t*)y;
    return a < b ? -1 : a > b;
}

/* The segments of `pass` (normal or additive) in `bank`: the bank is cut at every run end of the
 * active actions; neighbouring pieces that the pass's layers drive alike (the same masks, or, for the
 * normal pass, none but additive layers, which rest fill needs) join into one segment. In the rotation
 * bank all pieces driven alike join, contiguous or not (their quaternions listed in ats). */
static void ga__plan_bank(ga_mixer* m, uint32_t bank, uint32_t pass) {
    uint32_t n = 0;
    for (uint32_t i = 0; i < m->active_count; i++) {
        const ga__action* a = &m->actions[m->active[i]];
        for (uint32_t r = 0; r < a->run_count; r++) {
            const ga__mix_run* run = &a->runs[r];
            if (run->bank != bank || run->legacy) continue;
            m->boundaries[n++] = run->offset;
            m->boundaries[n++] = run->offset + ga__run_floats(run);
        }
    }
    if (n == 0) return;
    qsort(m->boundaries, n, sizeof(uint32_t), ga__u32_compare);
    const uint32_t first = m->segment_count, width = m->active_count;
    const size_t row_bytes = width * sizeof(float);
    ga__segment* open = NULL;
    for (uint32_t k = 0; k + 1 < n; k++) {
        const uint32_t lo = m->boundaries[k], hi = m->boundaries[k + 1];
        if (lo == hi) continue;
        float* current = m->signatures + (size_t)(m->segment_count - first) * width;
        int covered = 0, driven = 0;
        for (uint32_t i = 0; i < width; i++) {
            const ga__action* a = &m->actions[m->active[i]];
            const float mask = ga__covering_mask(a, bank, lo);
            covered |= mask > 0.0f;
            current[i] = a->blend == pass ? mask : -1.0f;
            driven |= current[i] > 0.0f;
        }
        if (!covered || (pass == GA_BLEND_ADDITIVE && !driven)) {
            open = NULL;
            continue;
        }
        if (open && open->offset + open->count == lo && memcmp(current - width, current, row_bytes) == 0) {
            open->count += hi - lo; /* floats until the rotation bank's grouping below */
            continue;
        }
        open = &m->segments[m->segment_count++];
        memset(open, 0, sizeof *open);
        open->bank = bank;
        open->offset = lo;
        open->count = hi - lo;
    }
    if (bank != GA_BANK_ROTATION) return;
    /* group the rotation pieces by signature (built behind the pieces, then moved to `first`) */
    const uint32_t end = m->segment_count;
    uint32_t groups = end;
    for (uint32_t i = first; i < end; i++) {
        if (m->segments[i].drivers) continue; /* taken by an earlier group */
        ga__segment* group = &m->segments[groups++];
        *group = m->segments[i];
        group->quaternion = 1;
        group->first_at = m->at_count;
        group->count = 0;
        const float* signature = m->signatures + (size_t)(i - first) * width;
        for (uint32_t j = i; j < end; j++) {
            ga__segment* piece = &m->segments[j];
            if (piece->drivers || memcmp(signature, m->signatures + (size_t)(j - first) * width, row_bytes) != 0)
                continue;
            piece->drivers = 1;
            for (uint32_t f = piece->offset; f < piece->offset + piece->count; f += 4) m->ats[m->at_count++] = f;
            group->count += piece->count / 4;
        }
    }
    memmove(m->segments + first, m->segments + end, (groups - end) * sizeof(ga__segment));
    m->segment_count = first + (groups - end);
}

/* Rebuilds the segments and every active action's pieces (play and stop; allocates nothing). */
static void ga__plan(ga_mixer* m) {
    m->segment_count = m->piece_count = m->at_count = 0;
    for (uint32_t bank = 0; bank < GA_BANK_PROPERTY; bank++) ga__plan_bank(m, bank, GA_BLEND_NORMAL);
    m->normal_segments = m->segment_count;
    for (uint32_t bank = 0; bank < GA_BANK_PROPERTY; bank++) ga__plan_bank(m, bank, GA_BLEND_ADDITIVE);
    for (uint32_t i = 0; i < m->action_count; i++) m->actions[i].piece_count = 0;
    for (uint32_t i = 0; i < m->active_count; i++) {
        ga__action* a = &m->actions[m->active[i]];
        a->piece_first = m->piece_count;
        const uint32_t first = a->blend == GA_BLEND_NORMAL ? 0 : m->normal_segments;
        const uint32_t end = a->blend == GA_BLEND_NORMAL ? m->normal_segments : m->segment_count;
        for (uint32_t s = first; s < end; s++) {
            const float mask = ga__covering_mask(a, m->segments[s].bank, m->segments[s].offset);
            if (!(mask > 0.0f)) continue;
            ga__piece* piece = &m->pieces[m->piece_count++];
            piece->segment = s;
            piece->mask = mask;
            m->segments[s].drivers += a->blend != GA_BLEND_NORMAL;
        }
        a->piece_count = m->piece_count - a->piece_first;
    }
}

void ga_action_play(ga_mixer* mixer, uint32_t action) {
    ga__action* a = ga__get(mixer, action);
    if (!a || a->active_index >= 0) return;
    for (uint32_t i = 0; i < a->run_count; i++) {
        const ga__mix_run* run = &a->runs[i];
        uint32_t* uses = mixer->use_count_of[run->bank];
        const uint32_t end = run->offset + ga__run_floats(run);
        for (uint32_t f = run->offset; f < end; f++)
            if (uses[f]++ == 0) mixer->originals[run->bank][f] = mixer->banks[run->bank][f]; /* saveOriginalState */
        ga__span* span = &mixer->used[run->bank];
        if (span->first >= span->end) span->first = run->offset, span->end = end;
        if (run->offset < span->first) span->first = run->offset;
        if (end > span->end) span->end = end;
    }
    a->active_index = (int32_t)mixer->active_count;
    mixer->active[mixer->active_count++] = action;
    a->root_previous_valid = 0;
    ga__plan(mixer);
}

void ga_action_reset(ga_mixer* mixer, uint32_t action) {
    ga__action* a = ga__get(mixer, action);
    if (!a) return;
    a->paused = 0;
    a->enabled = 1;
    a->time = 0;
    a->root_previous_valid = 0;
    a->loop_count = -1;
    a->has_start_time = 0;
    ga__stop_fading(a);
    ga__stop_warping(a);
}

void ga_action_stop(ga_mixer* mixer, uint32_t action) {
    ga__action* a = ga__get(mixer, action);
    if (!a) return;
    if (a->active_index >= 0) {
        uint32_t banks = 0;
        for (uint32_t i = 0; i < a->run_count; i++) {
            const ga__mix_run* run = &a->runs[i];
            uint32_t* uses = mixer->use_count_of[run->bank];
            const uint32_t end = run->offset + ga__run_floats(run);
            for (uint32_t f = run->offset; f < end; f++)
                if (--uses[f] == 0) mixer->banks[run->bank][f] = mixer->originals[run->bank][f]; /* restore */
            banks |= 1u << run->bank;
        }
        for (uint32_t bank = 0; bank < GA_BANK_COUNT; bank++)
            if (banks & (1u << bank)) ga__update_span(mixer, bank);
        /* the last active action takes the stopped one's place */
        uint32_t hole = (uint32_t)a->active_index, last = mixer->active[--mixer->active_count];
        mixer->active[hole] = last;
        mixer->actions[last].active_index = (int32_t)hole;
        a->active_index = -1;
        ga__plan(mixer);
    }
    ga_action_reset(mixer, action);
}

/* ---- setters and getters ---- */

void ga_action_set_paused(ga_mixer* mixer, uint32_t action, int paused) {
    ga__action* a = ga__get(mixer, action);
    if (a) a->paused = paused != 0;
}

void ga_action_set_enabled(ga_mixer* mixer, uint32_t action, int enabled) {
    ga__action* a = ga__get(mixer, action);
    if (a) a->enabled = enabled != 0;
}

void ga_action_set_time(ga_mixer* mixer, uint32_t action, double time) {
    ga__action* a = ga__get(mixer, action);
    if (!a) return;
    a->time = time;
    a->root_previous_valid = 0;
}

void ga_action_set_weight(ga_mixer* mixer, uint32_t action, double weight) {
    ga__action* a = ga__get(mixer, action);
    if (!a) return;
    a->weight = weight;
    a->effective_weight = a->enabled ? weight : 0;
    ga__stop_fading(a);
}

void ga_action_set_time_scale(ga_mixer* mixer, uint32_t action, double time_scale) {
    ga__action* a = ga__get(mixer, action);
    if (!a) return;
    a->time_scale = time_scale;
    a->effective_time_scale = a->paused ? 0 : time_scale;
    ga__stop_warping(a);
}

void ga_action_set_loop(ga_mixer* mixer, uint32_t action, ga_loop_mode mode, uint32_t repetitions) {
    ga__action* a = ga__get(mixer, action);
    if (!a || (mode != GA_LOOP_REPEAT && mode != GA_LOOP_ONCE && mode != GA_LOOP_PINGPONG)) return;
    a->loop = (uint32_t)mode;
    a->repetitions = repetitions == GA_REPEAT_FOREVER ? INFINITY : (double)repetitions;
}

void ga_action_set_clamp_when_finished(ga_mixer* mixer, uint32_t action, int clamp) {
    ga__action* a = ga__get(mixer, action);
    if (a) a->clamp_when_finished = clamp != 0;
}

void ga_action_start_at(ga_mixer* mixer, uint32_t action, double mixer_time) {
    ga__action* a = ga__get(mixer, action);
    if (!a) return;
    a->has_start_time = 1;
    a->start_time = mixer_time;
}

void ga_action_fade_in(ga_mixer* mixer, uint32_t action, double duration) {
    ga__action* a = ga__get(mixer, action);
    if (a) ga__ramp_set(&a->weight_ramp, mixer->time, duration, 0, 1);
}

void ga_action_fade_out(ga_mixer* mixer, uint32_t action, double duration) {
    ga__action* a = ga__get(mixer, action);
    if (a) ga__ramp_set(&a->weight_ramp, mixer->time, duration, 1, 0);
}

void ga_action_warp(ga_mixer* mixer, uint32_t action, double start_time_scale, double end_time_scale, double duration) {
    ga__action* a = ga__get(mixer, action);
    if (!a) return;
    ga__ramp_set(&a->time_scale_ramp, mixer->time, duration, start_time_scale / a->time_scale,
                 end_time_scale / a->time_scale);
}

void ga_action_halt(ga_mixer* mixer, uint32_t action, double duration) {
    ga__action* a = ga__get(mixer, action);
    if (a) ga_action_warp(mixer, action, a->effective_time_scale, 0, duration);
}

void ga_action_cross_fade(ga_mixer* mixer, uint32_t from, uint32_t to, double duration, int warp) {
    ga__action* out = ga__get(mixer, from);
    ga__action* in = ga__get(mixer, to);
    if (!out || !in) return;
    ga_action_fade_out(mixer, from, duration);
    ga_action_fade_in(mixer, to, duration);
    if (warp) {
        const double in_duration = in->duration, out_duration = out->duration;
        out->restore_time_scale = out->time_scale;
        out->has_restore_time_scale = 1;
        in->restore_time_scale = in->time_scale;
        in->has_restore_time_scale = 1;
        ga_action_warp(mixer, from, 1.0, out_duration / in_duration, duration);
        ga_action_warp(mixer, to, in_duration / out_duration, 1.0, duration);
    }
}

void ga_action_sync_with(ga_mixer* mixer, uint32_t action, uint32_t other) {
    ga__action* a = ga__get(mixer, action);
    ga__action* b = ga__get(mixer, other);
    if (!a || !b) return;
    a->time = b->time;
    a->time_scale = b->time_scale;
    a->root_previous_valid = 0;
    ga__stop_warping(a);
}

void ga_action_set_sync_group(ga_mixer* mixer, uint32_t action, uint32_t group) {
    ga__action* a = ga__get(mixer, action);
    if (!a) return;
    mixer->sync_groups -= a->sync_group != 0;
    a->sync_group = group;
    mixer->sync_groups += group != 0;
    a->sync_leader = -1;
}

double ga_action_time(const ga_mixer* mixer, uint32_t action) {
    const ga__action* a = ga__get(mixer, action);
    return a ? a->time : 0;
}

double ga_action_effective_weight(const ga_mixer* mixer, uint32_t action) {
    const ga__action* a = ga__get(mixer, action);
    return a ? a->effective_weight : 0;
}

double ga_action_effective_time_scale(const ga_mixer* mixer, uint32_t action) {
    const ga__action* a = ga__get(mixer, action);
    return a ? a->effective_time_scale : 0;
}

int ga_action_is_running(const ga_mixer* mixer, uint32_t action) {
    const ga__action* a = ga__get(mixer, action);
    return a && a->enabled && !a->paused && a->time_scale != 0 && !a->has_start_time && a->active_index >= 0;
}

int ga_action_is_active(const ga_mixer* mixer, uint32_t action) {
    const ga__action* a = ga__get(mixer, action);
    return a && a->active_index >= 0;
}

int ga_action_is_enabled(const ga_mixer* mixer, uint32_t action) {
    const ga__action* a = ga__get(mixer, action);
    return a && a->enabled;
}

int ga_action_is_paused(const ga_mixer* mixer, uint32_t action) {
    const ga__action* a = ga__get(mixer, action);
    return a && a->paused;
}

/* ---- masks ---- */

ga_result ga_mask_subtrees(const ga_rig* rig, const uint32_t* nodes, uint32_t node_count, const uint32_t* exclude,
                           uint32_t exclude_count, float* out_weights) {
    if (!rig || !out_weights || (node_count && !nodes) || (exclude_count && !exclude)) return GA_ERROR_INVALID_ARGUMENT;
    const uint32_t n = rig->node_count;
    for (uint32_t i = 0; i < node_count; i++)
        if (nodes[i] >= n) return GA_ERROR_INVALID_ARGUMENT;
    for (uint32_t i = 0; i < exclude_count; i++)
        if (exclude[i] >= n) return GA_ERROR_INVALID_ARGUMENT;
    /* 1 = included, 2 = excluded (wins), 0 = neither; then inherited parent-first */
    for (uint32_t slot = 0; slot < n; slot++) out_weights[slot] = node_count ? 0.0f : 1.0f;
    for (uint32_t i = 0; i < node_count; i++) out_weights[rig->node_slot[nodes[i]]] = 1.0f;
    for (uint32_t i = 0; i < exclude_count; i++) out_weights[rig->node_slot[exclude[i]]] = 2.0f;
    for (uint32_t slot = 0; slot < n; slot++) {
        const int32_t parent = rig->parents[slot];
        if (parent < 0) continue;
        const float inherited = out_weights[parent];
        if (inherited == 2.0f || (inherited == 1.0f && out_weights[slot] == 0.0f)) out_weights[slot] = inherited;
    }
    for (uint32_t slot = 0; slot < n; slot++)
        if (out_weights[slot] == 2.0f) out_weights[slot] = 0.0f;
    return GA_SUCCESS;
}
