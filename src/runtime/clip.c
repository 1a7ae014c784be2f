/* Clip building: one track per usable animation channel, key times and values decoded to float once
 * (normalized integers per the spec, sparse applied) so that sampling never looks at accessors.
 * Tracks with equal key times form a time group that shares one key search per sample (exporters
 * usually key every channel at the same times). The clip is one allocation. */
#include "runtime/anim_math.h"
#include "runtime/runtime.h"

#include <stdio.h>
#include <stdlib.h>

/* A channel that passed the structural checks, before its data is decoded. */
typedef struct ga__track_plan {
    uint32_t channel, slot, components, key_count, input, output;
    uint64_t value_floats;
    ga_path path;
    ga_interpolation interpolation;
    bool usable;              /* false: dropped (bad data, or a later channel has the same target) */
    const float* times;       /* decoded key times */
    float* values;            /* decoded values */
    uint32_t group;           /* time group index */
} ga__track_plan;

/* Where a track goes inside its group: per-track kinds first (by kind, then channel order), then
 * LINEAR translations and scales by (path, slot) so that consecutive slots form LERP3 runs, then
 * LINEAR rotations by slot. */
typedef struct ga__track_order {
    uint32_t group, order_class, kind, path, target, channel, plan;
} ga__track_order;

/* Temporary state of one ga_clip_create call. */
typedef struct ga__clip_builder {
    const ga_document* document;
    const ga_rig* rig;
    const ga_animation* animation;
    uint32_t animation_index;
    ga_diag_sink sink;
    ga_allocator allocator;
    ga__track_plan* plans;
    uint32_t* input_offset;   /* per accessor: float offset of its decoded times, UINT32_MAX = unused */
    uint8_t* input_state;     /* per accessor: 0 = not decoded yet, 1 = valid times, 2 = unusable */
    uint32_t* input_group;    /* per accessor: time group of its times, UINT32_MAX = none yet */
    uint32_t* target_plan;    /* per (slot, path): 1 + the plan writing it, 0 = none */
    uint32_t* group_table;    /* open addressing on key-time contents: 1 + group index, 0 = empty */
    uint32_t* placed_plan;    /* per placed track: its plan */
    ga__track_order* order;   /* per usable track: its place (sorted) */
    uint32_t table_mask;
    uint64_t time_floats, value_floats;
    uint32_t planned;
} ga__clip_builder;

enum { GA__INPUT_PENDING = 0, GA__INPUT_VALID = 1, GA__INPUT_INVALID = 2 };

static void ga__skip_channel(ga__clip_builder* b, uint32_t channel, ga_severity severity, const char* code,
                             const char* why) {
    char pointer[96];
    snprintf(pointer, sizeof pointer, "/animations/%u/channels/%u", b->animation_index, channel);
    ga__report(&b->sink, severity, code, pointer, "channel ignored: %s", why);
}

static uint32_t ga__path_components(const ga_rig* rig, ga_path path, uint32_t slot) {
    switch (path) {
    case GA_PATH_TRANSLATION:
    case GA_PATH_SCALE: return 3;
    case GA_PATH_ROTATION: return 4;
    case GA_PATH_WEIGHTS: return rig->weights_count[slot];
    default: return 0;
    }
}

static ga_accessor_type ga__path_accessor_type(ga_path path) {
    if (path == GA_PATH_ROTATION) return GA_TYPE_VEC4;
    return path == GA_PATH_WEIGHTS ? GA_TYPE_SCALAR : GA_TYPE_VEC3;
}

/* Target checks: a node, a core path, a morph target count for weights. */
static bool ga__plan_target(ga__clip_builder* b, uint32_t c, ga__track_plan* plan) {
    const ga_animation_channel* channel = &b->animation->channels[c];
    if (channel->path == GA_PATH_POINTER || channel->path == GA_PATH_UNKNOWN) {
        ga__skip_channel(b, c, GA_SEVERITY_INFO, "RUNTIME_CHANNEL_UNSUPPORTED_PATH",
                         "the target path is not translation, rotation, scale or weights");
        return false;
    }
    if (channel->node < 0) {
        ga__skip_channel(b, c, GA_SEVERITY_INFO, "RUNTIME_CHANNEL_NO_NODE", "the channel has no target node");
        return false;
    }
    if ((uint32_t)channel->node >= b->rig->node_count) {
        ga__skip_channel(b, c, GA_SEVERITY_WARNING, "RUNTIME_CHANNEL_INVALID", "the target node does not exist");
        return false;
    }
    plan->slot = (uint32_t)b->rig->node_slot[channel->node];
    plan->path = channel->path;
    plan->components = ga__path_components(b->rig, channel->path, plan->slot);
    if (plan->components == 0) {
        ga__skip_channel(b, c, GA_SEVERITY_WARNING, "RUNTIME_CHANNEL_INVALID",
                         "weights target a node without a mesh with morph targets");
        return false;
    }
    return true;
}

/* Sampler checks: accessor indices, SCALAR input, output type and count matching the keys. */
static bool ga__plan_sampler(ga__clip_builder* b, uint32_t c, ga__track_plan* plan) {
    const ga_animation_channel* channel = &b->animation->channels[c];
    const ga_document* d = b->document;
    if (channel->sampler < 0 || (uint32_t)channel->sampler >= b->animation->sampler_count) {
        ga__skip_channel(b, c, GA_SEVERITY_WARNING, "RUNTIME_CHANNEL_INVALID", "the sampler does not exist");
        return false;
    }
    const ga_animation_sampler* sampler = &b->animation->samplers[channel->sampler];
    if (sampler->input < 0 || (uint32_t)sampler->input >= d->accessor_count || sampler->output < 0 ||
        (uint32_t)sampler->output >= d->accessor_count || (uint32_t)sampler->interpolation > GA_INTERPOLATION_CUBICSPLINE) {
        ga__skip_channel(b, c, GA_SEVERITY_WARNING, "RUNTIME_CHANNEL_INVALID", "the sampler is incomplete");
        return false;
    }
    const ga_accessor* input = &d->accessors[sampler->input];
    const ga_accessor* output = &d->accessors[sampler->output];
    plan->interpolation = sampler->interpolation;
    plan->input = (uint32_t)sampler->input;
    plan->output = (uint32_t)sampler->output;
    plan->key_count = input->count;
    uint64_t per_key = (uint64_t)plan->components * (plan->interpolation == GA_INTERPOLATION_CUBICSPLINE ? 3u : 1u);
    uint64_t output_floats = (uint64_t)output->count * ga_accessor_components(output->type);
    plan->value_floats = per_key * plan->key_count;
    if (input->type != GA_TYPE_SCALAR || input->count == 0) {
        ga__skip_channel(b, c, GA_SEVERITY_WARNING, "RUNTIME_CHANNEL_INVALID", "the input is not SCALAR key times");
        return false;
    }
    if (output->type != ga__path_accessor_type(plan->path) || output_floats != plan->value_floats) {
        ga__skip_channel(b, c, GA_SEVERITY_WARNING, "RUNTIME_CHANNEL_INVALID",
                         "the output type or count does not match the path and the key count");
        return false;
    }
    return true;
}

/* Pass 1: checks every channel and sizes the decoded data (shared inputs are decoded once). */
static void ga__plan_channels(ga__clip_builder* b) {
    for (uint32_t c = 0; c < b->animation->channel_count; c++) {
        ga__track_plan* plan = &b->plans[b->planned];
        memset(plan, 0, sizeof *plan);
        plan->channel = c;
        if (!ga__plan_target(b, c, plan) || !ga__plan_sampler(b, c, plan)) continue;
        if (b->input_offset[plan->input] == UINT32_MAX) {
            b->input_offset[plan->input] = (uint32_t)b->time_floats;
            b->time_floats += plan->key_count;
        }
        b->value_floats += plan->value_floats;
        plan->usable = true;
        b->planned++;
    }
}

static bool ga__times_valid(const float* times, uint32_t count) {
    for (uint32_t i = 0; i < count; i++) {
        if (!isfinite(times[i])) return false;
        if (i > 0 && !(times[i] > times[i - 1])) return false;
    }
    return true;
}

/* Decodes an input accessor once into the clip's time array; false when it is unusable. */
static bool ga__decode_times(ga__clip_builder* b, const ga__track_plan* plan, float* times) {
    uint8_t* state = &b->input_state[plan->input];
    if (*state == GA__INPUT_PENDING) {
        size_t capacity = plan->key_count;
        bool ok = ga_accessor_unpack_floats(b->document, plan->input, times, &capacity) == GA_SUCCESS &&
                  capacity == plan->key_count && ga__times_valid(times, plan->key_count);
        *state = ok ? GA__INPUT_VALID : GA__INPUT_INVALID;
    }
    if (*state == GA__INPUT_VALID) return true;
    ga__skip_channel(b, plan->channel, GA_SEVERITY_WARNING, "RUNTIME_CHANNEL_INVALID",
                     "the key times are unreadable, not finite or not strictly increasing");
    return false;
}

static bool ga__decode_values(ga__clip_builder* b, const ga__track_plan* plan, float* values) {
    size_t capacity = (size_t)plan->value_floats;
    if (ga_accessor_unpack_floats(b->document, plan->output, values, &capacity) == GA_SUCCESS &&
        capacity == plan->value_floats)
        return true;
    ga__skip_channel(b, plan->channel, GA_SEVERITY_WARNING, "RUNTIME_CHANNEL_INVALID", "the output values are unreadable");
    return false;
}

/* Uniform spacing is accepted only when the O(1) guess of every key's interval is that interval or the
 * one before, which bounds the sampler's correction to one step for every time (the guess is monotone). */
static bool ga__detect_uniform(const float* times, uint32_t count, float* inverse_spacing) {
    if (count < 2) return false;
    const double span = (double)times[count - 1] - (double)times[0];
    const float inverse = (float)((double)(count - 1) / span);
    if (!(span > 0.0) || !isfinite(inverse)) return false;
    for (uint32_t j = 0; j < count; j++) {
        uint32_t guess = ga__uniform_guess(times[j], times[0], inverse, count - 2);
        uint32_t expected = j < count - 1 ? j : count - 2;
        if (guess != expected && guess + 1 != expected) return false;
    }
    *inverse_spacing = inverse;
    return true;
}

static uint8_t ga__kind_of(ga_path path, ga_interpolation interpolation) {
    if (interpolation == GA_INTERPOLATION_STEP) return GA__KIND_STEP;
    if (interpolation == GA_INTERPOLATION_CUBICSPLINE)
        return path == GA_PATH_ROTATION ? GA__KIND_CUBIC_ROTATION : GA__KIND_CUBIC;
    if (path == GA_PATH_ROTATION) return GA__KIND_SLERP;
    return path == GA_PATH_WEIGHTS ? GA__KIND_LERP : GA__KIND_LERP3;
}

static uint32_t ga__track_target(const ga_rig* rig, ga_path path, uint32_t slot) {
    if (path == GA_PATH_ROTATION) return 4 * slot;
    return path == GA_PATH_WEIGHTS ? rig->weights_offset[slot] : 3 * slot;
}

/* Keys stay as stored: the spec's slerp and Hermite formulas apply to the stored values, and every
 * rotation result (exact keys included) is normalized by the sampler. */
static void ga__init_track(const ga__clip_builder* b, const ga__track_plan* plan, ga__track* track) {
    memset(track, 0, sizeof *track);
    track->components = plan->components;
    track->stride = (uint32_t)(plan->value_floats / plan->key_count); /* floats per key, until ga__interleave */
    track->value_offset = plan->interpolation == GA_INTERPOLATION_CUBICSPLINE ? plan->components : 0;
    track->target = ga__track_target(b->rig, plan->path, plan->slot);
    track->path = (uint8_t)plan->path;
    track->kind = ga__kind_of(plan->path, plan->interpolation);
    track->normalize = plan->path == GA_PATH_ROTATION ? 1 : 0;
    track->channel = plan->channel;
}

/* Largest key time of a track: the input accessor's max when given (the spec's duration), else its last key. */
static float ga__track_end(const ga_document* document, const ga__track_plan* plan) {
    float end = plan->times[plan->key_count - 1];
    const ga_accessor* input = &document->accessors[plan->input];
    if (input->has_max && isfinite(input->max[0]) && (float)input->max[0] > end) end = (float)input->max[0];
    return end;
}

/* Of two channels with the same target (invalid, possible without validation) the later one wins,
 * as if applied in document order. */
static void ga__drop_overridden_target(ga__clip_builder* b, uint32_t plan_index) {
    const ga__track_plan* plan = &b->plans[plan_index];
    uint32_t* entry = &b->target_plan[4 * (size_t)plan->slot + (uint32_t)plan->path];
    if (*entry) {
        b->plans[*entry - 1].usable = false;
        ga__skip_channel(b, b->plans[*entry - 1].channel, GA_SEVERITY_WARNING, "RUNTIME_CHANNEL_DUPLICATE_TARGET",
                         "a later channel of the animation has the same target");
    }
    *entry = plan_index + 1;
}

/* Pass 2a: decodes times and values of every planned channel. */
static void ga__decode_plans(ga__clip_builder* b, float* times, float* values) {
    for (uint32_t i = 0; i < b->planned; i++) {
        ga__track_plan* plan = &b->plans[i];
        float* track_times = times + b->input_offset[plan->input];
        plan->usable = ga__decode_times(b, plan, track_times) && ga__decode_values(b, plan, values);
        plan->times = track_times;
        plan->values = values;
        values += plan->value_floats;
        if (plan->usable) ga__drop_overridden_target(b, i);
    }
}

static uint32_t ga__hash_times(const float* times, uint32_t count) {
    uint32_t hash = 2166136261u ^ count; /* FNV-1a over the float bits */
    for (uint32_t i = 0; i < count; i++) {
        uint32_t bits;
        memcpy(&bits, &times[i], sizeof bits);
        hash = (hash ^ bits) * 16777619u;
    }
    return hash;
}

/* The group of a track's key times: by input accessor first, else by equal contents; new groups are
 * appended to `groups`. */
static uint32_t ga__find_group(ga__clip_builder* b, const ga__track_plan* plan, ga__time_group* groups,
                               uint32_t* group_count) {
    if (b->input_group[plan->input] != UINT32_MAX) return b->input_group[plan->input];
    uint32_t slot = ga__hash_times(plan->times, plan->key_count) & b->table_mask;
    for (;; slot = (slot + 1) & b->table_mask) {
        uint32_t entry = b->group_table[slot];
        if (entry == 0) break;
        const ga__time_group* g = &groups[entry - 1];
        if (g->key_count == plan->key_count && memcmp(g->times, plan->times, plan->key_count * sizeof(float)) == 0)
            return b->input_group[plan->input] = entry - 1;
    }
    ga__time_group* g = &groups[*group_count];
    memset(g, 0, sizeof *g);
    g->times = plan->times;
    g->key_count = plan->key_count;
    g->uniform = ga__detect_uniform(plan->times, plan->key_count, &g->inverse_spacing) ? 1 : 0;
    b->group_table[slot] = ++*group_count;
    return b->input_group[plan->input] = *group_count - 1;
}

enum { GA__CLASS_TRACKS = 0, GA__CLASS_LERP3 = 1, GA__CLASS_SLERP = 2 };

static uint32_t ga__order_class(uint8_t kind) {
    if (kind == GA__KIND_LERP3) return GA__CLASS_LERP3;
    return kind == GA__KIND_SLERP ? GA__CLASS_SLERP : GA__CLASS_TRACKS;
}

static int ga__compare_u32(uint32_t a, uint32_t b) { return a < b ? -1 : a > b; }

static int ga__compare_track_order(const void* left, const void* right) {
    const ga__track_order* a = (const ga__track_order*)left;
    const ga__track_order* b = (const ga__track_order*)right;
    int c = ga__compare_u32(a->group, b->group);
    if (!c) c = ga__compare_u32(a->order_class, b->order_class);
    if (!c && a->order_class == GA__CLASS_TRACKS) c = ga__compare_u32(a->kind, b->kind);
    if (!c) c = ga__compare_u32(a->path, b->path);
    if (!c) c = ga__compare_u32(a->target, b->target);
    if (!c) c = ga__compare_u32(a->channel, b->channel);
    return c;
}

/* Pass 2c: stores the values of a group key by key (key k of every track of the group, then key k+1,
 * ...), so one sample reads two short contiguous runs per group instead of two places per track.
 * LINEAR rotations are stored component-major inside a key (x of every rotation, then y, z, w) for
 * 4-wide evaluation. A track's stride becomes the group's floats per key. Also makes the batches. */
static void ga__interleave(ga__clip_builder* b, ga_clip* clip, ga__track* tracks, ga__time_group* groups, float* values,
                           ga__batch* batches, uint32_t* slerp_targets) {
    uint32_t batch_count = 0, slerp_count = 0;
    for (uint32_t g = 0; g < clip->group_count; g++) {
        ga__time_group* group = &groups[g];
        ga__track* first = tracks + group->first_track;
        uint32_t key_floats = 0, slerps = 0, generic = 0;
        for (uint32_t t = 0; t < group->track_count; t++) {
            key_floats += first[t].stride;
            if (first[t].kind == GA__KIND_SLERP) slerps++;
            else if (first[t].kind != GA__KIND_LERP3) generic++;
        }
        group->values = values;
        group->key_floats = key_floats;
        group->first_batch = batch_count;
        const uint32_t slerp_base = key_floats - 4 * slerps, slerp_first = slerp_count;
        if (generic) {
            ga__batch* batch = &batches[batch_count++];
            memset(batch, 0, sizeof *batch);
            batch->type = GA__BATCH_TRACKS;
            batch->count = generic;
            batch->offset = group->first_track;
        }
        if (slerps) {
            ga__batch* batch = &batches[batch_count++];
            memset(batch, 0, sizeof *batch);
            batch->type = GA__BATCH_SLERP;
            batch->count = slerps;
            batch->offset = slerp_base;
            batch->target = slerp_first;
            batch->path = GA_PATH_ROTATION;
        }
        uint32_t offset = 0;
        for (uint32_t t = 0; t < group->track_count; t++) {
            ga__track* track = &first[t];
            const ga__track_plan* plan = &b->plans[b->placed_plan[group->first_track + t]];
            const uint32_t per_key = track->stride;
            track->stride = key_floats;
            if (track->kind == GA__KIND_SLERP) { /* component c of rotation j at slerp_base + c * slerps + j */
                const uint32_t j = slerp_count - slerp_first;
                for (uint32_t k = 0; k < group->key_count; k++)
                    for (uint32_t c = 0; c < 4; c++)
                        values[(size_t)k * key_floats + slerp_base + c * slerps + j] = plan->values[(size_t)k * 4 + c];
                track->values = values + slerp_base + j; /* not contiguous per key: only the batch reads it */
                slerp_targets[slerp_count++] = track->target;
                continue;
            }
            for (uint32_t k = 0; k < group->key_count; k++)
                memcpy(values + (size_t)k * key_floats + offset, plan->values + (size_t)k * per_key, per_key * sizeof(float));
            track->values = values + offset;
            if (track->kind == GA__KIND_LERP3) { /* extend the last run when the target follows it */
                ga__batch* last = batch_count > group->first_batch ? &batches[batch_count - 1] : NULL;
                if (last && last->type == GA__BATCH_LERP3 && last->path == track->path &&
                    last->target + last->count == track->target && last->offset + last->count == offset) {
                    last->count += 3;
                } else {
                    ga__batch* batch = &batches[batch_count++];
                    batch->type = GA__BATCH_LERP3;
                    batch->count = 3;
                    batch->offset = offset;
                    batch->target = track->target;
                    batch->path = track->path;
                }
            }
            offset += per_key;
        }
        group->batch_count = batch_count - group->first_batch;
        values += (size_t)group->key_count * key_floats;
    }
    clip->batch_count = batch_count;
}

/* Pass 2b: groups the usable tracks by key times and orders them inside each group (ga__track_order). */
static void ga__place_tracks(ga__clip_builder* b, ga_clip* clip, ga__track* tracks, ga__time_group* groups) {
    uint32_t group_count = 0, track_count = 0;
    float duration = 0.0f;
    for (uint32_t i = 0; i < b->planned; i++) {
        ga__track_plan* plan = &b->plans[i];
        if (!plan->usable) continue;
        plan->group = ga__find_group(b, plan, groups, &group_count);
        groups[plan->group].track_count++;
        float end = ga__track_end(b->document, plan);
        if (end > duration) duration = end;
        ga__track_order* o = &b->order[track_count++];
        o->group = plan->group;
        o->kind = ga__kind_of(plan->path, plan->interpolation);
        o->order_class = ga__order_class((uint8_t)o->kind);
        o->path = (uint32_t)plan->path;
        o->target = ga__track_target(b->rig, plan->path, plan->slot);
        o->channel = plan->channel;
        o->plan = i;
    }
    qsort(b->order, track_count, sizeof *b->order, ga__compare_track_order);
    uint32_t next = 0;
    for (uint32_t g = 0; g < group_count; g++) {
        groups[g].first_track = next;
        next += groups[g].track_count;
    }
    for (uint32_t t = 0; t < track_count; t++) {
        ga__init_track(b, &b->plans[b->order[t].plan], &tracks[t]);
        b->placed_plan[t] = b->order[t].plan;
    }
    clip->track_count = track_count;
    clip->group_count = group_count;
    clip->duration = duration;
    clip->tracks = tracks;
    clip->groups = groups;
}

/* Pass 3: the spans of the pose no track writes (per path, consecutive uncovered slots merged): at
 * most one more per path than there are tracks on that path. */
static void ga__rest_spans(const ga__clip_builder* b, ga_clip* clip, ga__rest_span* spans) {
    const ga_rig* rig = b->rig;
    uint32_t count = 0;
    for (uint32_t path = GA_PATH_TRANSLATION; path <= GA_PATH_WEIGHTS; path++) {
        const uint32_t first_span = count;
        for (uint32_t slot = 0; slot < rig->node_count; slot++) {
            uint32_t offset = path == GA_PATH_ROTATION ? 4 * slot : 3 * slot;
            uint32_t floats = path == GA_PATH_ROTATION ? 4 : 3;
            if (path == GA_PATH_WEIGHTS) {
                offset = rig->weights_offset[slot];
                floats = rig->weights_count[slot];
            }
            if (floats == 0 || b->target_plan[4 * (size_t)slot + path]) continue;
            ga__rest_span* last = count > first_span ? &spans[count - 1] : NULL;
            if (last && last->offset + last->count == offset) {
                last->count += floats;
            } else {
                spans[count].path = path;
                spans[count].offset = offset;
                spans[count].count = floats;
                count++;
            }
        }
    }
    clip->rest_span_count = count;
    clip->rest_spans = spans;
}

static ga_result ga__clip_builder_init(ga__clip_builder* b, const ga_document* document, const ga_rig* rig,
                                       uint32_t animation, const ga_runtime_options* options) {
    memset(b, 0, sizeof *b);
    b->document = document;
    b->rig = rig;
    b->animation = &document->animations[animation];
    b->animation_index = animation;
    ga__runtime_sink(&b->sink, options);
    b->allocator = ga__runtime_allocator(options);
    size_t channels = b->animation->channel_count ? b->animation->channel_count : 1;
    size_t accessors = document->accessor_count ? document->accessor_count : 1;
    b->plans = (ga__track_plan*)ga__alloc_array(&b->allocator, channels, sizeof(ga__track_plan));
    b->input_offset = (uint32_t*)ga__alloc_array(&b->allocator, accessors, sizeof(uint32_t));
    b->input_state = (uint8_t*)ga__calloc_array(&b->allocator, accessors, 1);
    b->input_group = (uint32_t*)ga__alloc_array(&b->allocator, accessors, sizeof(uint32_t));
    b->target_plan = (uint32_t*)ga__calloc_array(&b->allocator, (size_t)rig->node_count * 4 + 1, sizeof(uint32_t));
    uint32_t table_size = 16;
    while (table_size < 2 * channels && table_size < (1u << 31)) table_size *= 2;
    b->table_mask = table_size - 1;
    b->group_table = (uint32_t*)ga__calloc_array(&b->allocator, table_size, sizeof(uint32_t));
    b->placed_plan = (uint32_t*)ga__alloc_array(&b->allocator, channels, sizeof(uint32_t));
    b->order = (ga__track_order*)ga__alloc_array(&b->allocator, channels, sizeof(ga__track_order));
    if (!b->plans || !b->input_offset || !b->input_state || !b->input_group || !b->target_plan || !b->group_table ||
        !b->placed_plan || !b->order)
        return GA_ERROR_OUT_OF_MEMORY;
    for (size_t i = 0; i < accessors; i++) b->input_offset[i] = b->input_group[i] = UINT32_MAX;
    return GA_SUCCESS;
}

static void ga__clip_builder_free(ga__clip_builder* b) {
    ga__free(&b->allocator, b->plans);
    ga__free(&b->allocator, b->input_offset);
    ga__free(&b->allocator, b->input_state);
    ga__free(&b->allocator, b->input_group);
    ga__free(&b->allocator, b->target_plan);
    ga__free(&b->allocator, b->group_table);
    ga__free(&b->allocator, b->placed_plan);
    ga__free(&b->allocator, b->order);
}

static ga_result ga__clip_build(ga__clip_builder* b, ga_clip** out_clip) {
    ga__plan_channels(b);
    if (b->time_floats > UINT32_MAX) return GA_ERROR_LIMIT_EXCEEDED; /* offsets are 32-bit */
    ga__layout layout = {sizeof(ga_clip), false};
    uint64_t tracks_at = ga__layout_add(&layout, b->planned, sizeof(ga__track));
    uint64_t groups_at = ga__layout_add(&layout, b->planned, sizeof(ga__time_group));
    /* At most one TRACKS and one SLERP batch per group plus one LERP3 run per track; at most one rest
     * span per path more than tracks. */
    uint64_t batches_at = ga__layout_add(&layout, 2 * (uint64_t)b->planned + 1, sizeof(ga__batch));
    uint64_t slerp_targets_at = ga__layout_add(&layout, b->planned, sizeof(uint32_t));
    uint64_t rest_spans_at = ga__layout_add(&layout, (uint64_t)b->planned + 4, sizeof(ga__rest_span));
    uint64_t times_at = ga__layout_add(&layout, b->time_floats, sizeof(float));
    uint64_t values_at = ga__layout_add(&layout, b->value_floats, sizeof(float));
    if (layout.overflow) return GA_ERROR_OUT_OF_MEMORY;
    uint8_t* block = (uint8_t*)ga__alloc(&b->allocator, (size_t)layout.size);
    if (!block) return GA_ERROR_OUT_OF_MEMORY;
    ga_clip* clip = (ga_clip*)block;
    memset(clip, 0, sizeof *clip);
    clip->allocator = b->allocator;
    clip->rig = b->rig;
    /* Values are decoded in channel order into scratch memory, then interleaved per group into the clip. */
    float* scratch = (float*)ga__alloc_array(&b->allocator, b->value_floats ? (size_t)b->value_floats : 1, sizeof(float));
    if (!scratch) {
        ga__free(&b->allocator, block);
        return GA_ERROR_OUT_OF_MEMORY;
    }
    ga__decode_plans(b, (float*)(block + times_at), scratch);
    ga__place_tracks(b, clip, (ga__track*)(block + tracks_at), (ga__time_group*)(block + groups_at));
    ga__interleave(b, clip, (ga__track*)(block + tracks_at), (ga__time_group*)(block + groups_at),
                   (float*)(block + values_at), (ga__batch*)(block + batches_at), (uint32_t*)(block + slerp_targets_at));
    clip->batches = (const ga__batch*)(block + batches_at);
    clip->slerp_targets = (const uint32_t*)(block + slerp_targets_at);
    ga__rest_spans(b, clip, (ga__rest_span*)(block + rest_spans_at));
    ga__free(&b->allocator, scratch);
    *out_clip = clip;
    return GA_SUCCESS;
}

ga_result ga_clip_create(const ga_document* document, const ga_rig* rig, uint32_t animation,
                         const ga_runtime_options* options, ga_clip** out_clip) {
    if (!out_clip) return GA_ERROR_INVALID_ARGUMENT;
    *out_clip = NULL;
    if (!document || !rig || animation >= document->animation_count || rig->node_count != document->node_count)
        return GA_ERROR_INVALID_ARGUMENT;
    ga__clip_builder builder;
    ga_result result = ga__clip_builder_init(&builder, document, rig, animation, options);
    if (result == GA_SUCCESS) result = ga__clip_build(&builder, out_clip);
    ga__clip_builder_free(&builder);
    return result;
}

void ga_clip_free(ga_clip* clip) {
    if (!clip) return;
    ga_allocator allocator = clip->allocator;
    ga__free(&allocator, clip);
}

float ga_clip_duration(const ga_clip* clip) { return clip ? clip->duration : 0.0f; }
uint32_t ga_clip_track_count(const ga_clip* clip) { return clip ? clip->track_count : 0; }
const ga_rig* ga_clip_rig(const ga_clip* clip) { return clip ? clip->rig : NULL; }
