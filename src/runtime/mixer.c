/* The mixer: actions (a clip plus playback state) blended into one pose with the semantics of three.js
 * r187 (AnimationMixer, AnimationAction, PropertyMixer). A "binding" is one animated property of the
 * rig: (slot, path), the three.js PropertyMixer of a track name. The mixer's own pose is the
 * accumulator three calls accu; `original` holds the values saved when a binding's first user was
 * activated; `additive` the additive accumulator. Sampling reuses ga_sample into a per-action pose.
 * Everything is sized at setup; ga_mixer_update allocates nothing. */
#include <math.h>

#include "runtime/anim_math.h"
#include "runtime/runtime.h"

enum { GA__DEFAULT_MAX_ACTIONS = 16, GA__DEFAULT_MAX_EVENTS = 64 };

/* three's control interpolant: a LinearInterpolant over two float32 positions and values whose result
 * is stored in a Float32Array. */
typedef struct ga__ramp {
    int active;
    float t0, t1, v0, v1;
} ga__ramp;

/* One property an action drives, kept compact (an update streams through them; with many mixers they
 * miss the cache). Every pose of a mixer and of its actions has the same layout, so one float offset
 * from the start of a pose block locates the property in each of them. */
typedef struct ga__action_target {
    uint32_t binding;
    uint32_t offset; /* floats from the start of a pose block */
    float mask;      /* per-slot mask weight, > 0 */
    uint16_t width;  /* copies of the binding's fields: the update touches only targets */
    uint16_t quaternion;
} ga__action_target;

typedef struct ga__action {
    const ga_clip* clip;
    double duration;
    uint32_t blend;
    void* sample_memory;
    ga_pose sample;
    void* reference_memory;
    ga_pose reference;
    uint32_t* cursor;
    uint32_t target_count;
    ga__action_target* targets;
    uint32_t* target_bindings; /* targets[i].binding, dense: what the direct first layer touches */
    int unmasked;              /* every track bound with mask 1: may sample straight into the mixer pose */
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

typedef struct ga__binding {
    uint32_t use_count;
    uint32_t width;      /* floats: 3, 4 or the slot's morph target count */
    uint32_t quaternion; /* 1: slerp */
    uint32_t path;       /* ga_path: the pose array */
    uint32_t offset;     /* first float in that array */
    uint32_t used_index; /* position in the mixer's used list while use_count > 0 */
    float* value;        /* in the mixer's pose */
    float* original;
    float* additive;
} ga__binding;

/* The per-update accumulation state of a binding, kept dense (the hot data of an update). */
typedef struct ga__cumulative {
    double weight;   /* normal layers so far */
    double additive; /* additive layers so far */
} ga__cumulative;

struct ga_mixer {
    ga_allocator allocator;
    const ga_rig* rig;
    double time, time_scale;
    void* pose_memory; /* pose, original, additive: three poses in one block */
    size_t pose_bytes;
    ga_pose pose, original, additive;
    uint32_t binding_count; /* 4 per slot: translation, rotation, scale, weights */
    ga__binding* bindings;
    ga__cumulative* cumulative; /* per binding */
    uint32_t used_count;
    uint32_t* used; /* bindings with use_count > 0 */
    uint32_t max_actions, action_count;
    ga__action* actions;
    uint32_t active_count;
    uint32_t* active;       /* action indices in activation order */
    int normal_accumulated; /* some normal action accumulated in this update */
    int apply_needed;       /* this update: the apply pass has work (0: one full-weight direct layer) */
    uint32_t sync_groups;   /* actions with a sync group */
    int32_t root_slot;      /* -1: no root motion */
    uint32_t root_axes;     /* GA_AXIS_* bits */
    int root_yaw;
    double root_weight; /* per update: sum of weights, sum of weighted deltas */
    double root_sum[4];
    ga_root_motion root_motion;
    uint32_t max_events, event_count, events_dropped;
    ga_mixer_event* events;
};

/* ---- mixing kernels (float, the pose's precision; weights stay double) ---- */

/* out = a * b (Hamilton product); out may alias neither. */
static void ga__quat_multiply(const float* a, const float* b, float* out) {
    out[0] = a[0] * b[3] + a[3] * b[0] + a[1] * b[2] - a[2] * b[1];
    out[1] = a[1] * b[3] + a[3] * b[1] + a[2] * b[0] - a[0] * b[2];
    out[2] = a[2] * b[3] + a[3] * b[2] + a[0] * b[1] - a[1] * b[0];
    out[3] = a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2];
}

/* three's slerpFlat in float: shortest path; lerp + normalize at dot >= 0.9995 as three does, else the
 * runtime's slerp (within 3e-7 of sin-based slerp). Writes into q0. */
/* Slerp coefficients of the last mix factor: the layers of one action mostly mix every property with the
 * same factor, so they are computed once per factor, not per property. Lives on the update's stack. */
typedef struct ga__slerp_cache {
    float t;
    ga__slerp_coefficients coefficients;
} ga__slerp_cache;

static void ga__slerp_flat(float* q0, const float* q1, float t, ga__slerp_cache* cache) {
    if (q0[0] == q1[0] && q0[1] == q1[1] && q0[2] == q1[2] && q0[3] == q1[3]) return;
    const float dot = q0[0] * q1[0] + q0[1] * q1[1] + q0[2] * q1[2] + q0[3] * q1[3];
    if (fabsf(dot) < 0.9995f) {
        if (cache->t != t) {
            cache->t = t;
            ga__slerp_coefficients_init(t, &cache->coefficients);
        }
        ga__quat_slerp_lane(q0[0], q0[1], q0[2], q0[3], q1[0], q1[1], q1[2], q1[3], &cache->coefficients, q0);
        return;
    }
    const float s = 1.0f - t, u = dot < 0 ? -t : t;
    ga__quat_normalize4(q0[0] * s + q1[0] * u, q0[1] * s + q1[1] * u, q0[2] * s + q1[2] * u, q0[3] * s + q1[3] * u, q0);
}

/* PropertyMixer._slerp / _lerp: value := mix(value, source, t); t = 1 gives the source exactly, as
 * slerpFlat does up to rounding. */
static void ga__mix(uint32_t width, uint32_t quaternion, float* value, const float* source, double t,
                    ga__slerp_cache* cache) {
    if (quaternion) {
        if (t == 1.0) memcpy(value, source, 4 * sizeof(float));
        else ga__slerp_flat(value, source, (float)t, cache);
        return;
    }
    const float u = (float)t, s = (float)(1 - t);
    for (uint32_t i = 0; i < width; i++) value[i] = value[i] * s + source[i] * u;
}

/* PropertyMixer._slerpAdditive / _lerpAdditive: value := value (+) source * t. */
static void ga__mix_additive(uint32_t width, uint32_t quaternion, float* value, const float* source, double t,
                             ga__slerp_cache* cache) {
    if (quaternion) {
        float work[4];
        ga__quat_multiply(value, source, work);
        if (t == 1.0) memcpy(value, work, sizeof work);
        else ga__slerp_flat(value, work, (float)t, cache);
        return;
    }
    const float u = (float)t;
    for (uint32_t i = 0; i < width; i++) value[i] += source[i] * u;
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

/* The binding's value in another pose of the same rig. */
static float* ga__pose_value(const ga_pose* pose, const ga__binding* b) {
    switch ((ga_path)b->path) {
    case GA_PATH_TRANSLATION: return pose->translations + b->offset;
    case GA_PATH_ROTATION: return pose->rotations + b->offset;
    case GA_PATH_SCALE: return pose->scales + b->offset;
    default: return pose->weights + b->offset;
    }
}

/* ---- creation ---- */

ga_result ga_mixer_create(const ga_rig* rig, const ga_mixer_options* options, ga_mixer** out_mixer) {
    if (!out_mixer) return GA_ERROR_INVALID_ARGUMENT;
    *out_mixer = NULL;
    if (!rig) return GA_ERROR_INVALID_ARGUMENT;
    ga_allocator none;
    memset(&none, 0, sizeof none);
    ga_allocator allocator = ga__allocator_or_default(options ? &options->allocator : &none);
    uint32_t max_actions = options && options->max_actions ? options->max_actions : GA__DEFAULT_MAX_ACTIONS;
    uint32_t max_events = options && options->max_events ? options->max_events : GA__DEFAULT_MAX_EVENTS;
    ga_mixer* m = (ga_mixer*)ga__alloc(&allocator, sizeof *m);
    if (!m) return GA_ERROR_OUT_OF_MEMORY;
    memset(m, 0, sizeof *m);
    m->allocator = allocator;
    m->rig = rig;
    m->time_scale = 1;
    m->root_slot = -1;
    m->max_actions = max_actions;
    m->max_events = max_events;
    m->pose_bytes = (ga_pose_bytes(rig) + 15u) & ~(size_t)15u;
    m->binding_count = 4u * rig->node_count;
    m->pose_memory = m->pose_bytes ? ga__alloc_array(&allocator, 3, m->pose_bytes) : NULL;
    m->bindings =
        m->binding_count ? (ga__binding*)ga__alloc_array(&allocator, m->binding_count, sizeof(ga__binding)) : NULL;
    m->cumulative = m->binding_count
                        ? (ga__cumulative*)ga__alloc_array(&allocator, m->binding_count, sizeof(ga__cumulative))
                        : NULL;
    m->used = m->binding_count ? (uint32_t*)ga__alloc_array(&allocator, m->binding_count, sizeof(uint32_t)) : NULL;
    m->actions = (ga__action*)ga__alloc_array(&allocator, max_actions, sizeof(ga__action));
    m->active = (uint32_t*)ga__alloc_array(&allocator, max_actions, sizeof(uint32_t));
    m->events = (ga_mixer_event*)ga__alloc_array(&allocator, max_events, sizeof(ga_mixer_event));
    if ((m->pose_bytes && !m->pose_memory) || (m->binding_count && (!m->bindings || !m->cumulative || !m->used)) ||
        !m->actions || !m->active || !m->events) {
        ga_mixer_free(m);
        return GA_ERROR_OUT_OF_MEMORY;
    }
    if (m->binding_count) memset(m->cumulative, 0, m->binding_count * sizeof(ga__cumulative));
    uint8_t* block = (uint8_t*)m->pose_memory;
    if (ga_pose_init(rig, block, m->pose_bytes, &m->pose) != GA_SUCCESS ||
        ga_pose_init(rig, block ? block + m->pose_bytes : NULL, m->pose_bytes, &m->original) != GA_SUCCESS ||
        ga_pose_init(rig, block ? block + 2 * m->pose_bytes : NULL, m->pose_bytes, &m->additive) != GA_SUCCESS) {
        ga_mixer_free(m);
        return GA_ERROR_INVALID_ARGUMENT;
    }
    for (uint32_t slot = 0; slot < rig->node_count; slot++) {
        for (uint32_t path = 0; path < 4; path++) {
            ga__binding* b = &m->bindings[4 * slot + path];
            memset(b, 0, sizeof *b);
            b->path = path;
            switch (path) {
            case GA_PATH_TRANSLATION:
            case GA_PATH_SCALE: b->width = 3, b->offset = 3 * slot; break;
            case GA_PATH_ROTATION: b->width = 4, b->quaternion = 1, b->offset = 4 * slot; break;
            default: b->width = rig->weights_count[slot], b->offset = rig->weights_offset[slot]; break;
            }
            if (!b->width) continue;
            b->value = ga__pose_value(&m->pose, b);
            b->original = ga__pose_value(&m->original, b);
            b->additive = ga__pose_value(&m->additive, b);
        }
    }
    *out_mixer = m;
    return GA_SUCCESS;
}

static void ga__action_release(const ga_allocator* allocator, ga__action* a) {
    ga__free(allocator, a->sample_memory);
    ga__free(allocator, a->reference_memory);
    ga__free(allocator, a->cursor);
    ga__free(allocator, a->targets);
    ga__free(allocator, a->target_bindings);
}

void ga_mixer_free(ga_mixer* mixer) {
    if (!mixer) return;
    ga_allocator allocator = mixer->allocator;
    if (mixer->actions)
        for (uint32_t i = 0; i < mixer->action_count; i++) ga__action_release(&allocator, &mixer->actions[i]);
    ga__free(&allocator, mixer->pose_memory);
    ga__free(&allocator, mixer->bindings);
    ga__free(&allocator, mixer->cumulative);
    ga__free(&allocator, mixer->used);
    ga__free(&allocator, mixer->actions);
    ga__free(&allocator, mixer->active);
    ga__free(&allocator, mixer->events);
    ga__free(&allocator, mixer);
}

/* Binding of a clip target; -1 when it targets no node property of this rig. */
static int64_t ga__target_binding(const ga_rig* rig, const ga_clip_target* target) {
    if (target->slot < 0 || (uint32_t)target->slot >= rig->node_count || target->bank > GA_BANK_WEIGHTS) return -1;
    return (int64_t)4 * target->slot + target->bank;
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
    if (mixer->pose_bytes) {
        a.sample_memory = ga__alloc(allocator, mixer->pose_bytes);
        if (!a.sample_memory) goto fail;
        ga_pose_init(rig, a.sample_memory, mixer->pose_bytes, &a.sample);
        if (additive) {
            a.reference_memory = ga__alloc(allocator, mixer->pose_bytes);
            if (!a.reference_memory) goto fail;
            ga_pose_init(rig, a.reference_memory, mixer->pose_bytes, &a.reference);
        }
    }
    if (clip->track_count) {
        a.cursor = (uint32_t*)ga__alloc_array(allocator, clip->track_count, sizeof(uint32_t));
        a.targets = (ga__action_target*)ga__alloc_array(allocator, clip->track_count, sizeof(ga__action_target));
        a.target_bindings = (uint32_t*)ga__alloc_array(allocator, clip->track_count, sizeof(uint32_t));
        if (!a.cursor || !a.targets || !a.target_bindings) goto fail;
        memset(a.cursor, 0, clip->track_count * sizeof(uint32_t));
    }
    if (desc->blend == GA_BLEND_ADDITIVE) {
        ga_sample(clip, desc->reference_time, NULL, &a.reference);
    } else if (additive) { /* differences already in the clip: reference = identity */
        const uint32_t n = rig->node_count;
        memset(a.reference.translations, 0, 3 * (size_t)n * sizeof(float));
        memset(a.reference.scales, 0, 3 * (size_t)n * sizeof(float));
        for (uint32_t slot = 0; slot < n; slot++) {
            float* q = a.reference.rotations + 4 * (size_t)slot;
            q[0] = q[1] = q[2] = 0.0f;
            q[3] = 1.0f;
        }
        if (rig->total_weights) memset(a.reference.weights, 0, rig->total_weights * sizeof(float));
    }
    const ga_clip_target* clip_targets = ga_clip_targets(clip);
    for (uint32_t i = 0; i < clip->track_count; i++) {
        int64_t binding = ga__target_binding(rig, &clip_targets[i]);
        if (binding < 0) continue;
        const uint32_t slot = (uint32_t)binding / 4;
        const float mask = desc->mask ? desc->mask[slot] : 1.0f;
        if (mask <= 0.0f) continue; /* masked out: as a clip without the track */
        a.target_bindings[a.target_count] = (uint32_t)binding;
        ga__action_target* t = &a.targets[a.target_count++];
        t->binding = (uint32_t)binding;
        t->mask = mask;
        t->width = (uint16_t)mixer->bindings[binding].width;
        t->quaternion = (uint16_t)mixer->bindings[binding].quaternion;
        t->offset = (uint32_t)(mixer->bindings[binding].value - (float*)mixer->pose_memory);
    }
    a.unmasked = !additive && a.target_count == clip->track_count;
    for (uint32_t i = 0; i < a.target_count; i++)
        if (a.targets[i].mask != 1.0f) a.unmasked = 0;
    if (additive) {
        /* makeClipAdditive subtracts conj(normalize(reference)) * q: keep the conjugate ready */
        for (uint32_t i = 0; i < a.target_count; i++) {
            if (!mixer->bindings[a.targets[i].binding].quaternion) continue;
            float* r = ga__pose_value(&a.reference, &mixer->bindings[a.targets[i].binding]);
            double q[4] = {r[0], r[1], r[2], r[3]};
            double length = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
            if (length == 0) q[0] = q[1] = q[2] = 0, q[3] = 1, length = 1;
            r[0] = (float)(-q[0] / length), r[1] = (float)(-q[1] / length), r[2] = (float)(-q[2] / length);
            r[3] = (float)(q[3] / length);
        }
    }
    uint32_t index = mixer->action_count++;
    mixer->actions[index] = a;
    ga__root_prepare(mixer, &mixer->actions[index]);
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
    for (uint32_t i = 0; i < a->target_count; i++) {
        const uint32_t binding = a->targets[i].binding;
        if (binding / 4 != (uint32_t)m->root_slot) continue;
        if (binding % 4 == GA_PATH_TRANSLATION || binding % 4 == GA_PATH_ROTATION) {
            a->root_bound = 1;
            a->root_mask = a->targets[i].mask;
        }
    }
    if (!a->root_bound) return;
    ga_sample(a->clip, 0.0f, NULL, &a->sample);
    ga__root_read(m, &a->sample, a->root_start);
    ga_sample(a->clip, (float)a->duration, NULL, &a->sample);
    ga__root_read(m, &a->sample, a->root_end);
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

/* PropertyMixer.accumulate / accumulateAdditive of every target of the action. */
static void ga__accumulate(ga_mixer* m, const ga__action* a, double weight) {
    ga__slerp_cache cache;
    cache.t = -1.0f;
    float* const values = (float*)m->pose_memory;
    float* const additives = values + m->pose_bytes / sizeof(float) * 2;
    const float* const incomings = (const float*)a->sample_memory;
    if (a->blend == GA_BLEND_ADDITIVE) {
        const float* const references = (const float*)a->reference_memory;
        for (uint32_t i = 0; i < a->target_count; i++) {
            const ga__action_target* t = &a->targets[i];
            ga__cumulative* c = &m->cumulative[t->binding];
            const double w = weight * (double)t->mask;
            float* additive = additives + t->offset;
            const float* incoming = incomings + t->offset;
            const float* reference = references + t->offset;
            if (c->additive == 0) { /* add := identity */
                for (uint32_t k = 0; k < t->width; k++) additive[k] = 0.0f;
                if (t->quaternion) additive[3] = 1.0f;
            }
            if (t->quaternion) {
                float delta[4];
                ga__quat_multiply(reference, incoming, delta);
                ga__mix_additive(4, 1, additive, delta, w, &cache);
            } else {
                const float u = (float)w;
                for (uint32_t k = 0; k < t->width; k++) additive[k] += (incoming[k] - reference[k]) * u;
            }
            c->additive += w;
        }
        return;
    }
    for (uint32_t i = 0; i < a->target_count; i++) {
        const ga__action_target* t = &a->targets[i];
        ga__cumulative* c = &m->cumulative[t->binding];
        const double w = weight * (double)t->mask;
        float* value = values + t->offset;
        const float* incoming = incomings + t->offset;
        if (c->weight == 0) {
            memcpy(value, incoming, t->width * sizeof(float));
            c->weight = w;
        } else {
            c->weight += w;
            ga__mix(t->width, t->quaternion, value, incoming, w / c->weight, &cache);
        }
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
        ga_sample_ex(a->clip, (float)ga__shown_time(a), NULL, GA_SAMPLE_TARGETS_ONLY, &a->sample);
        ga__root_read(m, &a->sample, a->root_previous);
        a->root_previous_valid = 1;
    }
    a->clip_time = ga__update_time(m, index, a, delta);
    a->update_weight = ga__update_weight(a, time);
    if (!(a->update_weight > 0)) a->root_previous_valid = 0;
}

/* Below this, 1 - weight changes no float of the result: the rest fill of a cross-fade whose float32
 * weights sum to 1 within rounding is skipped. */
#define GA__REST_FILL_EPSILON 6e-8

/* Second half: sample at the clip time and accumulate (in activation order). */
static void ga__action_blend(ga_mixer* m, uint32_t index) {
    ga__action* a = &m->actions[index];
    const double weight = a->update_weight, clip_time = a->clip_time;
    if (weight > 0 && a->target_count) {
        const int direct = a->unmasked && !m->normal_accumulated;
        if (direct) {
            /* The first normal layer of the update copies its values (accumulate with a zero cumulative
             * weight): sample its targets straight into the mixer pose. */
            ga_sample_ex(a->clip, (float)clip_time, a->cursor, GA_SAMPLE_TARGETS_ONLY, &m->pose);
            /* The only active action, at full weight, driving every used binding (once each): apply
             * would neither rest-fill nor add, so neither it nor the cumulative weights are needed. */
            if (m->active_count == 1 && weight >= 1 - GA__REST_FILL_EPSILON && m->used_count == a->target_count)
                m->apply_needed = 0;
            else
                for (uint32_t i = 0; i < a->target_count; i++) m->cumulative[a->target_bindings[i]].weight = weight;
        } else {
            ga_sample_ex(a->clip, (float)clip_time, a->cursor, GA_SAMPLE_TARGETS_ONLY, &a->sample);
        }
        if (a->root_bound) ga__root_accumulate(m, a, direct ? &m->pose : &a->sample, weight);
        if (!direct) ga__accumulate(m, a, weight);
        if (a->blend == GA_BLEND_NORMAL) m->normal_accumulated = 1;
    }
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

/* PropertyMixer.apply over the used bindings: rest fill below weight 1, then the additive layers. */
static void ga__apply(ga_mixer* m) {
    if (!m->apply_needed) return;
    ga__slerp_cache cache;
    cache.t = -1.0f;
    for (uint32_t i = 0; i < m->used_count; i++) {
        const uint32_t id = m->used[i];
        ga__cumulative* c = &m->cumulative[id];
        const double weight = c->weight, additive = c->additive;
        c->weight = 0;
        c->additive = 0;
        if (weight >= 1 - GA__REST_FILL_EPSILON && !(additive > 0)) continue;
        const ga__binding* b = &m->bindings[id];
        if (weight < 1 - GA__REST_FILL_EPSILON)
            ga__mix(b->width, b->quaternion, b->value, b->original, 1 - weight, &cache);
        if (additive > 0) ga__mix_additive(b->width, b->quaternion, b->value, b->additive, 1, &cache);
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
    for (uint32_t i = 0; i < mixer->active_count; i++) ga__action_blend(mixer, mixer->active[i]);
    ga__apply(mixer);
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

void ga_action_play(ga_mixer* mixer, uint32_t action) {
    ga__action* a = ga__get(mixer, action);
    if (!a || a->active_index >= 0) return;
    for (uint32_t i = 0; i < a->target_count; i++) {
        ga__binding* b = &mixer->bindings[a->targets[i].binding];
        if (b->use_count++ == 0) { /* saveOriginalState */
            memcpy(b->original, b->value, b->width * sizeof(float));
            mixer->cumulative[a->targets[i].binding].weight = 0;
            mixer->cumulative[a->targets[i].binding].additive = 0;
            b->used_index = mixer->used_count;
            mixer->used[mixer->used_count++] = a->targets[i].binding;
        }
    }
    a->active_index = (int32_t)mixer->active_count;
    mixer->active[mixer->active_count++] = action;
    a->root_previous_valid = 0;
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
        for (uint32_t i = 0; i < a->target_count; i++) {
            ga__binding* b = &mixer->bindings[a->targets[i].binding];
            if (--b->use_count == 0) { /* restoreOriginalState */
                memcpy(b->value, b->original, b->width * sizeof(float));
                const uint32_t moved = mixer->used[--mixer->used_count];
                mixer->used[b->used_index] = moved;
                mixer->bindings[moved].used_index = b->used_index;
            }
        }
        /* the last active action takes the stopped one's place */
        uint32_t hole = (uint32_t)a->active_index, last = mixer->active[--mixer->active_count];
        mixer->active[hole] = last;
        mixer->actions[last].active_index = (int32_t)hole;
        a->active_index = -1;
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
