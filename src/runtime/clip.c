/* Clip building from a raw clip (src/offline/raw_clip.c: key times and values decoded to float once)
 * so that sampling never looks at accessors. Tracks with equal key times form a time group that shares
 * one key search per sample (exporters usually key every channel at the same times). The clip is one
 * allocation. */
#include "runtime/anim_math.h"
#include "runtime/runtime.h"

#include <stdio.h>
#include <stdlib.h>

/* A raw track that passed the checks against the rig. */
typedef struct ga__track_plan {
    uint32_t channel, slot, components, key_count;
    uint64_t value_floats;
    ga_path path; /* a node path, or GA_PATH_POINTER: a rig property that is not a node's whole T/R/S/W */
    ga_interpolation interpolation;
    uint32_t bank, target; /* where the track writes: pose bank and float offset */
    int32_t node_slot;     /* the node's slot (ga_clip_target.slot), -1 for properties of other objects */
    int32_t property;      /* GA_PATH_POINTER: the rig property, else -1 */
    uint32_t value_kind;   /* ga_value_kind */
    uint8_t kind;          /* ga__track_kind */
    bool usable;           /* false: dropped (bad data, or a later track has the same target) */
    const float* times;    /* the raw track's key times */
    const float* values;   /* the raw track's values */
    uint32_t group;        /* time group index */
} ga__track_plan;

/* Where a track goes inside its group: per-track kinds first (by kind, then channel order), then
 * LINEAR translations and scales by (path, slot) so that consecutive slots form LERP3 runs, then
 * LINEAR rotations by slot. */
typedef struct ga__track_order {
    uint32_t group, order_class, kind, path, target, channel, plan;
} ga__track_order;

/* Temporary state of one ga_clip_create_from_raw call. */
typedef struct ga__clip_builder {
    const ga_rig* rig;
    const ga_raw_clip* raw;
    ga_diag_sink sink;
    ga_allocator allocator;
    ga__track_plan* plans;
    uint32_t* target_plan;    /* per (slot, path): 1 + the plan writing it, 0 = none */
    uint32_t* weights_owner;  /* per float of GA_BANK_WEIGHTS: 1 + the plan writing it, 0 = none */
    uint32_t* property_plan;  /* per rig property: 1 + the GA_PATH_POINTER plan writing it, 0 = none */
    uint32_t* group_table;    /* open addressing on key-time contents: 1 + group index, 0 = empty */
    ga__time_group* groups;   /* scratch groups (times point into the raw clip until copied) */
    uint32_t* placed_plan;    /* per placed track: its plan */
    ga__track_order* order;   /* per usable track: its place (sorted) */
    const float* valid_times; /* the last key times found valid, valid_count of them */
    uint32_t valid_count;
    uint32_t table_mask;
    uint32_t group_count;
    uint64_t time_floats, value_floats;
    uint32_t planned;
} ga__clip_builder;

static void ga__skip_track(ga__clip_builder* b, uint32_t track, const char* code, const char* why) {
    ga__report(&b->sink, GA_SEVERITY_WARNING, code, "", "raw track %u (channel %u) ignored: %s", track,
               b->raw->tracks[track].channel, why);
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

static bool ga__times_valid(const float* times, uint32_t count) {
    for (uint32_t i = 0; i < count; i++) {
        if (!isfinite(times[i])) return false;
        if (i > 0 && !(times[i] > times[i - 1])) return false;
    }
    return true;
}

/* ga__times_valid, skipped when the times equal the last valid ones (tracks usually share them). */
static bool ga__track_times_valid(ga__clip_builder* b, const float* times, uint32_t count) {
    if (b->valid_times && b->valid_count == count &&
        (b->valid_times == times || memcmp(b->valid_times, times, count * sizeof(float)) == 0))
        return true;
    if (!ga__times_valid(times, count)) return false;
    b->valid_times = times;
    b->valid_count = count;
    return true;
}

static uint8_t ga__kind_of(ga_path path, ga_interpolation interpolation);
static uint32_t ga__track_target(const ga_rig* rig, ga_path path, uint32_t slot);

/* ---- KHR_animation_pointer tracks (a GA_PATH_POINTER raw track: a rig property) ---------------- */

/* How a property track is evaluated: STEP copies, LINEAR lerps per component in contiguous runs (the
 * LERP3 batches, any width), CUBICSPLINE is the Hermite spline per component. Quaternion properties
 * (node rotations) never get here: they are classic tracks. */
static uint8_t ga__property_kind(ga_interpolation interpolation) {
    if (interpolation == GA_INTERPOLATION_STEP) return GA__KIND_STEP;
    return interpolation == GA_INTERPOLATION_CUBICSPLINE ? GA__KIND_CUBIC : GA__KIND_LERP3;
}

/* Resolves a pointer track against the rig's properties. A node's whole translation, rotation, scale
 * or weights becomes the classic track of that node (same slots, same kernels, same bits). False
 * (reported) when the pointer is not a rig property. */
static bool ga__plan_pointer_track(ga__clip_builder* b, uint32_t t, ga__track_plan* plan) {
    const ga_raw_track* track = &b->raw->tracks[t];
    const int32_t index =
        track->pointer.data ? ga__rig_find_property(b->rig, track->pointer.data, track->pointer.length) : -1;
    if (index < 0) {
        ga__skip_track(b, t, "RUNTIME_TRACK_INVALID",
                       "the pointer is not a property of the rig (ga_rig_find_property)");
        return false;
    }
    const ga__rig_property* property = &b->rig->properties[index];
    plan->node_slot = property->slot;
    if (property->bank != GA_BANK_PROPERTY && property->type != GA_PROPERTY_FLOAT) {
        plan->path = (ga_path)property->bank; /* node banks are numbered as the paths */
        plan->slot = (uint32_t)property->slot;
        return true;
    }
    plan->path = GA_PATH_POINTER;
    plan->property = index;
    plan->bank = property->bank;
    plan->target = property->offset;
    plan->components = property->width;
    const bool discrete = property->type == GA_PROPERTY_INT || property->type == GA_PROPERTY_BOOL;
    plan->value_kind = discrete ? GA_VALUE_DISCRETE : GA_VALUE_VECTOR;
    if (discrete && track->interpolation != GA_INTERPOLATION_STEP) {
        ga__skip_track(b, t, "RUNTIME_TRACK_INVALID", "an int or bool property needs STEP interpolation");
        return false;
    }
    return true;
}

/* Checks a raw track against the rig (callers may have built or edited it). */
static bool ga__plan_track(ga__clip_builder* b, uint32_t t, ga__track_plan* plan) {
    const ga_raw_track* track = &b->raw->tracks[t];
    plan->property = -1;
    plan->path = track->path;
    if (track->path == GA_PATH_POINTER) {
        if (!ga__plan_pointer_track(b, t, plan)) return false;
    } else if ((uint32_t)track->path > GA_PATH_WEIGHTS || track->node < 0 ||
               (uint32_t)track->node >= b->rig->node_count) {
        ga__skip_track(b, t, "RUNTIME_TRACK_INVALID",
                       "the target is not translation, rotation, scale or weights of a rig node");
        return false;
    } else {
        plan->slot = (uint32_t)b->rig->node_slot[track->node];
        plan->node_slot = (int32_t)plan->slot;
    }
    plan->channel = track->channel;
    plan->interpolation = track->interpolation;
    if (plan->path != GA_PATH_POINTER) {
        plan->components = ga__path_components(b->rig, plan->path, plan->slot);
        plan->bank = (uint32_t)plan->path; /* ga__path_bank */
        plan->target = ga__track_target(b->rig, plan->path, plan->slot);
        plan->value_kind = plan->path == GA_PATH_ROTATION ? GA_VALUE_QUATERNION : GA_VALUE_VECTOR;
        plan->kind = ga__kind_of(plan->path, plan->interpolation);
    } else {
        plan->kind = ga__property_kind(plan->interpolation);
    }
    plan->key_count = track->key_count;
    plan->times = track->times;
    plan->values = track->values;
    if (plan->components == 0 || track->components != plan->components ||
        (uint32_t)track->interpolation > GA_INTERPOLATION_CUBICSPLINE) {
        ga__skip_track(b, t, "RUNTIME_TRACK_INVALID", "the component count or interpolation does not fit the target");
        return false;
    }
    const uint64_t per_key =
        (uint64_t)plan->components * (plan->interpolation == GA_INTERPOLATION_CUBICSPLINE ? 3u : 1u);
    plan->value_floats = per_key * plan->key_count;
    if (track->key_count == 0 || !track->times || !track->values ||
        !ga__track_times_valid(b, track->times, track->key_count)) {
        ga__skip_track(b, t, "RUNTIME_TRACK_INVALID", "no keys, or key times not finite and strictly increasing");
        return false;
    }
    return true;
}

/* Drops an earlier plan whose target a later one overlaps. A dropped classic track no longer covers
 * its (slot, path), so the rest pose fills what the later track does not write. */
static void ga__drop_plan(ga__clip_builder* b, uint32_t plan_index) {
    ga__track_plan* plan = &b->plans[plan_index];
    if (!plan->usable) return;
    plan->usable = false;
    ga__report(&b->sink, GA_SEVERITY_WARNING, "RUNTIME_CHANNEL_DUPLICATE_TARGET", "",
               "raw track of channel %u ignored: a later track has the same target", plan->channel);
    if (plan->path != GA_PATH_POINTER) {
        uint32_t* entry = &b->target_plan[4 * (size_t)plan->slot + (uint32_t)plan->path];
        if (*entry == plan_index + 1) *entry = 0;
    }
}

/* Of two tracks with overlapping targets the later one wins, as if applied in order: per (slot, path)
 * for translations, rotations and scales, per float for morph weights (a pointer may write one
 * weight: /nodes/N/weights/K), per property for the other properties. */
static void ga__drop_overridden_target(ga__clip_builder* b, uint32_t plan_index) {
    const ga__track_plan* plan = &b->plans[plan_index];
    if (plan->bank == GA_BANK_WEIGHTS) {
        for (uint32_t f = plan->target; f < plan->target + plan->components; f++) {
            if (b->weights_owner[f]) ga__drop_plan(b, b->weights_owner[f] - 1);
            b->weights_owner[f] = plan_index + 1;
        }
    } else if (plan->path == GA_PATH_POINTER) {
        uint32_t* entry = &b->property_plan[plan->property];
        if (*entry) ga__drop_plan(b, *entry - 1);
        *entry = plan_index + 1;
    }
    if (plan->path == GA_PATH_POINTER) return;
    uint32_t* entry = &b->target_plan[4 * (size_t)plan->slot + (uint32_t)plan->path];
    if (*entry) ga__drop_plan(b, *entry - 1);
    *entry = plan_index + 1;
}

/* Pass 1: checks every raw track and drops overridden ones. */
static void ga__plan_tracks(ga__clip_builder* b) {
    for (uint32_t t = 0; t < b->raw->track_count; t++) {
        ga__track_plan* plan = &b->plans[b->planned];
        memset(plan, 0, sizeof *plan);
        if (!ga__plan_track(b, t, plan)) continue;
        plan->usable = true;
        ga__drop_overridden_target(b, b->planned);
        b->planned++;
    }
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

/* The pose bank of a node path: the same numbering for the four node paths. */
static ga_bank ga__path_bank(ga_path path) { return (ga_bank)path; }

/* Float offset of a node path's value in its bank. */
static uint32_t ga__track_target(const ga_rig* rig, ga_path path, uint32_t slot) {
    if (path == GA_PATH_ROTATION) return 4 * slot;
    return path == GA_PATH_WEIGHTS ? rig->weights_offset[slot] : 3 * slot;
}

/* Keys stay as stored: the spec's slerp and Hermite formulas apply to the stored values, and every
 * rotation result (exact keys included) is normalized by the sampler. */
static void ga__init_track(const ga__track_plan* plan, ga__track* track) {
    memset(track, 0, sizeof *track);
    track->components = plan->components;
    track->stride = (uint32_t)(plan->value_floats / plan->key_count); /* floats per key, until ga__interleave */
    track->value_offset = plan->interpolation == GA_INTERPOLATION_CUBICSPLINE ? plan->components : 0;
    track->target = plan->target;
    track->bank = (uint8_t)plan->bank;
    track->kind = plan->kind;
    track->normalize = plan->path == GA_PATH_ROTATION ? 1 : 0;
    track->channel = plan->channel;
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

/* Pass 2: the time group of every usable track by equal key-time contents, in first-use order (the
 * groups' times still point into the raw clip); sizes the clip's times and values. */
static void ga__group_tracks(ga__clip_builder* b) {
    uint32_t previous_group = 0;
    for (uint32_t i = 0; i < b->planned; i++) {
        ga__track_plan* plan = &b->plans[i];
        if (!plan->usable) continue;
        b->value_floats += plan->value_floats;
        if (b->group_count) { /* exporters key most tracks at the same times: try the last group first */
            const uint32_t last = previous_group;
            const ga__time_group* g = &b->groups[last];
            if (g->key_count == plan->key_count &&
                memcmp(g->times, plan->times, plan->key_count * sizeof(float)) == 0) {
                plan->group = last;
                b->groups[last].track_count++;
                continue;
            }
        }
        uint32_t slot = ga__hash_times(plan->times, plan->key_count) & b->table_mask;
        for (;; slot = (slot + 1) & b->table_mask) {
            const uint32_t entry = b->group_table[slot];
            if (entry == 0) break;
            const ga__time_group* g = &b->groups[entry - 1];
            if (g->key_count == plan->key_count && memcmp(g->times, plan->times, plan->key_count * sizeof(float)) == 0)
                break;
        }
        if (b->group_table[slot] == 0) {
            ga__time_group* g = &b->groups[b->group_count];
            memset(g, 0, sizeof *g);
            g->times = plan->times;
            g->key_count = plan->key_count;
            b->group_table[slot] = ++b->group_count;
            b->time_floats += plan->key_count;
        }
        plan->group = b->group_table[slot] - 1;
        b->groups[plan->group].track_count++;
        previous_group = plan->group;
    }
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
static void ga__interleave(const ga__clip_builder* b, ga_clip* clip, ga__track* tracks, ga__time_group* groups,
                           float* values, ga__batch* batches, uint32_t* slerp_targets) {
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
            batch->bank = GA_BANK_ROTATION;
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
                memcpy(values + (size_t)k * key_floats + offset, plan->values + (size_t)k * per_key,
                       per_key * sizeof(float));
            track->values = values + offset;
            if (track->kind == GA__KIND_LERP3) { /* extend the last run when the target follows it */
                ga__batch* last = batch_count > group->first_batch ? &batches[batch_count - 1] : NULL;
                if (last && last->type == GA__BATCH_LERP3 && last->bank == track->bank &&
                    last->target + last->count == track->target && last->offset + last->count == offset) {
                    last->count += track->components;
                } else {
                    ga__batch* batch = &batches[batch_count++];
                    batch->type = GA__BATCH_LERP3;
                    batch->count = track->components;
                    batch->offset = offset;
                    batch->target = track->target;
                    batch->bank = track->bank;
                }
            }
            offset += per_key;
        }
        group->batch_count = batch_count - group->first_batch;
        values += (size_t)group->key_count * key_floats;
    }
    clip->batch_count = batch_count;
}

/* Pass 3: copies the groups and their key times into the clip and orders the tracks inside each group
 * (ga__track_order). */
static void ga__place_tracks(ga__clip_builder* b, ga_clip* clip, ga__track* tracks, ga__time_group* groups,
                             float* times) {
    for (uint32_t g = 0; g < b->group_count; g++) {
        groups[g] = b->groups[g];
        memcpy(times, groups[g].times, (size_t)groups[g].key_count * sizeof(float));
        groups[g].times = times;
        groups[g].uniform = ga__detect_uniform(times, groups[g].key_count, &groups[g].inverse_spacing) ? 1 : 0;
        times += groups[g].key_count;
    }
    uint32_t track_count = 0;
    float duration = b->raw->duration > 0.0f ? b->raw->duration : 0.0f; /* NaN or negative: 0 */
    for (uint32_t i = 0; i < b->planned; i++) {
        const ga__track_plan* plan = &b->plans[i];
        if (!plan->usable) continue;
        const float end = plan->times[plan->key_count - 1];
        if (end > duration) duration = end;
        ga__track_order* o = &b->order[track_count++];
        o->group = plan->group;
        o->kind = plan->kind;
        o->order_class = ga__order_class((uint8_t)o->kind);
        o->path = (uint32_t)plan->path;
        o->target = plan->target;
        o->channel = plan->channel;
        o->plan = i;
    }
    qsort(b->order, track_count, sizeof *b->order, ga__compare_track_order);
    uint32_t next = 0;
    for (uint32_t g = 0; g < b->group_count; g++) {
        groups[g].first_track = next;
        next += groups[g].track_count;
    }
    for (uint32_t t = 0; t < track_count; t++) {
        ga__init_track(&b->plans[b->order[t].plan], &tracks[t]);
        b->placed_plan[t] = b->order[t].plan;
    }
    clip->track_count = track_count;
    clip->group_count = b->group_count;
    clip->duration = duration;
    clip->tracks = tracks;
    clip->groups = groups;
}

/* Pass 4: the public targets, one per usable track in raw track order. */
static void ga__clip_targets(const ga__clip_builder* b, ga_clip* clip, ga_clip_target* targets) {
    uint32_t count = 0;
    for (uint32_t i = 0; i < b->planned; i++) {
        const ga__track_plan* plan = &b->plans[i];
        if (!plan->usable) continue;
        ga_clip_target* target = &targets[count++];
        target->bank = plan->bank;
        target->offset = plan->target;
        target->width = plan->components;
        target->kind = plan->value_kind;
        target->slot = plan->node_slot;
        target->channel = plan->channel;
    }
    clip->targets = count ? targets : NULL;
}

/* Pass 5: the spans of the pose no track writes (per bank, consecutive uncovered slots merged): at
 * most one more per bank than there are tracks on that bank. */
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
                spans[count].bank = (uint32_t)ga__path_bank((ga_path)path);
                spans[count].offset = offset;
                spans[count].count = floats;
                count++;
            }
        }
    }
    for (uint32_t p = 0; p < rig->property_count; p++) { /* properties in GA_BANK_PROPERTY, by offset */
        const ga__rig_property* property = &rig->properties[p];
        if (property->bank != GA_BANK_PROPERTY || property->width == 0 || b->property_plan[p]) continue;
        ga__rest_span* last = count > 0 && spans[count - 1].bank == GA_BANK_PROPERTY ? &spans[count - 1] : NULL;
        if (last && last->offset + last->count == property->offset) {
            last->count += property->width;
        } else {
            spans[count].bank = GA_BANK_PROPERTY;
            spans[count].offset = property->offset;
            spans[count].count = property->width;
            count++;
        }
    }
    clip->rest_span_count = count;
    clip->rest_spans = spans;
}

static ga_result ga__clip_builder_init(ga__clip_builder* b, const ga_rig* rig, const ga_raw_clip* raw,
                                       const ga_runtime_options* options) {
    memset(b, 0, sizeof *b);
    b->rig = rig;
    b->raw = raw;
    ga__runtime_sink(&b->sink, options);
    b->allocator = ga__runtime_allocator(options);
    size_t tracks = raw->track_count ? raw->track_count : 1;
    b->plans = (ga__track_plan*)ga__alloc_array(&b->allocator, tracks, sizeof(ga__track_plan));
    b->target_plan = (uint32_t*)ga__calloc_array(&b->allocator, (size_t)rig->node_count * 4 + 1, sizeof(uint32_t));
    b->weights_owner = (uint32_t*)ga__calloc_array(&b->allocator, (size_t)rig->total_weights + 1, sizeof(uint32_t));
    b->property_plan = (uint32_t*)ga__calloc_array(&b->allocator, (size_t)rig->property_count + 1, sizeof(uint32_t));
    uint32_t table_size = 16;
    while (table_size < 2 * tracks && table_size < (1u << 31)) table_size *= 2;
    b->table_mask = table_size - 1;
    b->group_table = (uint32_t*)ga__calloc_array(&b->allocator, table_size, sizeof(uint32_t));
    b->groups = (ga__time_group*)ga__alloc_array(&b->allocator, tracks, sizeof(ga__time_group));
    b->placed_plan = (uint32_t*)ga__alloc_array(&b->allocator, tracks, sizeof(uint32_t));
    b->order = (ga__track_order*)ga__alloc_array(&b->allocator, tracks, sizeof(ga__track_order));
    if (!b->plans || !b->target_plan || !b->weights_owner || !b->property_plan || !b->group_table || !b->groups ||
        !b->placed_plan || !b->order)
        return GA_ERROR_OUT_OF_MEMORY;
    return GA_SUCCESS;
}

static void ga__clip_builder_free(ga__clip_builder* b) {
    ga__free(&b->allocator, b->plans);
    ga__free(&b->allocator, b->target_plan);
    ga__free(&b->allocator, b->weights_owner);
    ga__free(&b->allocator, b->property_plan);
    ga__free(&b->allocator, b->group_table);
    ga__free(&b->allocator, b->groups);
    ga__free(&b->allocator, b->placed_plan);
    ga__free(&b->allocator, b->order);
}

static ga_result ga__clip_build(ga__clip_builder* b, uint64_t max_bytes, ga_clip** out_clip) {
    ga__plan_tracks(b);
    ga__group_tracks(b);
    if (b->time_floats > UINT32_MAX) return GA_ERROR_LIMIT_EXCEEDED; /* offsets are 32-bit */
    ga__layout layout = {sizeof(ga_clip), false};
    uint64_t tracks_at = ga__layout_add(&layout, b->planned, sizeof(ga__track));
    uint64_t groups_at = ga__layout_add(&layout, b->group_count, sizeof(ga__time_group));
    /* At most one TRACKS and one SLERP batch per group plus one LERP3 run per track; at most one rest
     * span per bank more than tracks (five banks). */
    uint64_t batches_at = ga__layout_add(&layout, 2 * (uint64_t)b->planned + 1, sizeof(ga__batch));
    uint64_t slerp_targets_at = ga__layout_add(&layout, b->planned, sizeof(uint32_t));
    uint64_t rest_spans_at = ga__layout_add(&layout, (uint64_t)b->planned + GA_BANK_COUNT, sizeof(ga__rest_span));
    uint64_t targets_at = ga__layout_add(&layout, b->planned, sizeof(ga_clip_target));
    uint64_t times_at = ga__layout_add(&layout, b->time_floats, sizeof(float));
    uint64_t values_at = ga__layout_add(&layout, b->value_floats, sizeof(float));
    if (layout.overflow) return GA_ERROR_OUT_OF_MEMORY;
    if (max_bytes && layout.size > max_bytes) {
        ga__report(&b->sink, GA_SEVERITY_ERROR, "LIMIT_MEMORY", "",
                   "the clip needs %llu bytes, more than %llu "
                   "(ga_runtime_options.max_bytes)",
                   (unsigned long long)layout.size, (unsigned long long)max_bytes);
        return GA_ERROR_LIMIT_EXCEEDED;
    }
    uint8_t* block = (uint8_t*)ga__alloc(&b->allocator, (size_t)layout.size);
    if (!block) return GA_ERROR_OUT_OF_MEMORY;
    ga_clip* clip = (ga_clip*)block;
    memset(clip, 0, sizeof *clip);
    clip->allocator = b->allocator;
    clip->rig = b->rig;
    clip->bytes = layout.size;
    ga__place_tracks(b, clip, (ga__track*)(block + tracks_at), (ga__time_group*)(block + groups_at),
                     (float*)(block + times_at));
    ga__interleave(b, clip, (ga__track*)(block + tracks_at), (ga__time_group*)(block + groups_at),
                   (float*)(block + values_at), (ga__batch*)(block + batches_at),
                   (uint32_t*)(block + slerp_targets_at));
    clip->batches = (const ga__batch*)(block + batches_at);
    clip->slerp_targets = (const uint32_t*)(block + slerp_targets_at);
    ga__clip_targets(b, clip, (ga_clip_target*)(block + targets_at));
    ga__rest_spans(b, clip, (ga__rest_span*)(block + rest_spans_at));
    *out_clip = clip;
    return GA_SUCCESS;
}

ga_result ga_clip_create_from_raw(const ga_rig* rig, const ga_raw_clip* raw, const ga_runtime_options* options,
                                  ga_clip** out_clip) {
    if (!out_clip) return GA_ERROR_INVALID_ARGUMENT;
    *out_clip = NULL;
    if (!rig || !raw || (raw->track_count && !raw->tracks)) return GA_ERROR_INVALID_ARGUMENT;
    const uint32_t clip_keys = options ? options->clip_keys : GA_CLIP_KEYS_FLOAT;
    if (clip_keys > GA_CLIP_KEYS_COMPACT) return GA_ERROR_INVALID_ARGUMENT;
    ga__clip_builder builder;
    ga_result result = ga__clip_builder_init(&builder, rig, raw, options);
    if (result == GA_SUCCESS) result = ga__clip_build(&builder, options ? options->max_bytes : 0, out_clip);
    ga__clip_builder_free(&builder);
    if (result == GA_SUCCESS && clip_keys == GA_CLIP_KEYS_COMPACT) { /* quantized from the float clip's layout */
        ga_clip* compact = NULL;
        result = ga__clip_compact(*out_clip, options, &compact);
        ga_clip_free(*out_clip);
        *out_clip = compact;
    }
    return result;
}

ga_result ga_clip_create(const ga_document* document, const ga_rig* rig, uint32_t animation,
                         const ga_runtime_options* options, ga_clip** out_clip) {
    if (!out_clip) return GA_ERROR_INVALID_ARGUMENT;
    *out_clip = NULL;
    if (!document || !rig || animation >= document->animation_count || rig->node_count != document->node_count)
        return GA_ERROR_INVALID_ARGUMENT;
    ga_raw_clip* raw = NULL;
    ga_result result = ga_raw_clip_create(document, animation, options, &raw);
    if (result != GA_SUCCESS) return result;
    /* the raw clip was sized within the document's budget; the clip is about its size */
    ga_runtime_options from_raw;
    memset(&from_raw, 0, sizeof from_raw);
    if (options) from_raw = *options;
    from_raw.max_bytes = 0;
    result = ga_clip_create_from_raw(rig, raw, &from_raw, out_clip);
    ga_raw_clip_free(raw);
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
uint32_t ga_clip_target_count(const ga_clip* clip) { return clip ? clip->track_count : 0; }
const ga_clip_target* ga_clip_targets(const ga_clip* clip) { return clip ? clip->targets : NULL; }
