/* Raw clips: the decoded keys of one animation (per usable channel: target, interpolation, key times,
 * values with tangents), plain public data in one allocation. Offline data: the runtime clip is built
 * from it (ga_clip_create_from_raw), and tools read or edit it. Keys are decoded through the public
 * accessor reader (normalized integers per the spec, sparse applied). */
#include "model/target.h"
#include "runtime/runtime.h"

#include <math.h>
#include <stdio.h>

/* The allocation behind a ga_raw_clip: the public part first, so a ga_raw_clip* is its address. */
typedef struct ga__raw_owner {
    ga_raw_clip raw;
    ga_allocator allocator;
} ga__raw_owner;

/* One channel that passed the structural checks, before its data is decoded. */
typedef struct ga__raw_plan {
    uint32_t channel, components, key_count, input, output;
    int32_t node;
    uint64_t value_floats;
    ga_path path;
    ga_interpolation interpolation;
    ga_accessor_type value_type; /* the output accessor type the target needs */
    bool usable;                 /* false: dropped (bad data, or a later channel has the same target) */
    bool step_only;              /* int and bool properties */
    bool boolean;                /* bool property: values become 0 or 1 */
    const char* pointer;         /* KHR_animation_pointer text (in the document), NULL for classic channels */
    uint32_t pointer_length;
} ga__raw_plan;

/* Temporary state of one ga_raw_clip_create call. */
typedef struct ga__raw_builder {
    const ga_document* document;
    const ga_animation* animation;
    uint32_t animation_index;
    ga_diag_sink sink;
    ga_allocator allocator;
    ga__raw_plan* plans;
    const float** input_times; /* per accessor: its decoded times (in the first track using it), or NULL */
    uint8_t* input_state;      /* per accessor: 0 = not decoded yet, 1 = valid times, 2 = unusable */
    uint32_t* target_plan;     /* per (node, path): 1 + the plan writing it, 0 = none */
    uint32_t* pointer_plan;    /* open addressing on pointer texts: 1 + the plan writing it, 0 = empty */
    uint32_t pointer_mask;
    uint32_t planned;
    uint64_t floats;        /* times + values of every planned channel */
    uint64_t pointer_bytes; /* pointer texts of the planned channels with their NULs */
} ga__raw_builder;

enum { GA__INPUT_PENDING = 0, GA__INPUT_VALID = 1, GA__INPUT_INVALID = 2 };

static void ga__raw_skip(ga__raw_builder* b, uint32_t channel, ga_severity severity, const char* code,
                         const char* why) {
    char pointer[96];
    snprintf(pointer, sizeof pointer, "/animations/%u/channels/%u", b->animation_index, channel);
    ga__report(&b->sink, severity, code, pointer, "channel ignored: %s", why);
}

/* A KHR_animation_pointer channel: the pointer must resolve to an animatable property (the rig's
 * rule, rig.c). A node's whole translation, rotation, scale or weights becomes a classic track (the
 * same slots and kernels as a classic channel); every other property a GA_PATH_POINTER track. */
static bool ga__raw_plan_pointer(ga__raw_builder* b, uint32_t c, ga__raw_plan* plan) {
    const ga_animation_channel* channel = &b->animation->channels[c];
    ga_resolved_target target;
    ga__target_resolve_pointer(b->document, channel->pointer.data, channel->pointer.length, &target);
    if (target.status != GA_TARGET_RESOLVED || target.value_type < GA_VALUE_TYPE_FLOAT ||
        target.value_type > GA_VALUE_TYPE_FLOAT_ARRAY || target.components == 0 ||
        channel->pointer.length > UINT32_MAX - 1) {
        ga__raw_skip(b, c, GA_SEVERITY_WARNING, "RUNTIME_CHANNEL_INVALID",
                     "the pointer is not an animatable property of the document");
        return false;
    }
    plan->pointer = channel->pointer.data;
    plan->pointer_length = (uint32_t)channel->pointer.length;
    plan->components = target.components;
    plan->value_type = ga__target_accessor_type(&target);
    plan->step_only = !ga__target_allows(&target, GA_INTERPOLATION_LINEAR);
    plan->boolean = target.value_type == GA_VALUE_TYPE_BOOL;
    const bool node = target.object == GA_TARGET_OBJECT_NODE;
    plan->node = node ? (int32_t)target.index : -1;
    plan->path = node && target.path <= GA_PATH_WEIGHTS && target.element < 0 ? target.path : GA_PATH_POINTER;
    return true;
}

/* Target checks through the shared resolver (model/target.c): a node, a core path, a morph target
 * count for weights; or a pointer (ga__raw_plan_pointer). */
static bool ga__raw_plan_target(ga__raw_builder* b, uint32_t c, ga__raw_plan* plan) {
    const ga_animation_channel* channel = &b->animation->channels[c];
    if (channel->path == GA_PATH_POINTER) return ga__raw_plan_pointer(b, c, plan);
    if (channel->path == GA_PATH_UNKNOWN) {
        ga__raw_skip(b, c, GA_SEVERITY_INFO, "RUNTIME_CHANNEL_UNSUPPORTED_PATH",
                     "the target path is not translation, rotation, scale or weights");
        return false;
    }
    if (channel->node < 0) {
        ga__raw_skip(b, c, GA_SEVERITY_INFO, "RUNTIME_CHANNEL_NO_NODE", "the channel has no target node");
        return false;
    }
    ga_resolved_target target;
    ga__target_resolve_channel(b->document, channel, &target);
    if (target.status != GA_TARGET_RESOLVED || target.object != GA_TARGET_OBJECT_NODE) {
        ga__raw_skip(b, c, GA_SEVERITY_WARNING, "RUNTIME_CHANNEL_INVALID", "the target node does not exist");
        return false;
    }
    plan->node = channel->node;
    plan->path = target.path;
    plan->components = target.components;
    plan->value_type = ga__target_accessor_type(&target);
    if (plan->components == 0) {
        ga__raw_skip(b, c, GA_SEVERITY_WARNING, "RUNTIME_CHANNEL_INVALID",
                     "weights target a node without a mesh with morph targets");
        return false;
    }
    return true;
}

/* Sampler checks: accessor indices, SCALAR input, output type and count matching the keys. */
static bool ga__raw_plan_sampler(ga__raw_builder* b, uint32_t c, ga__raw_plan* plan) {
    const ga_animation_channel* channel = &b->animation->channels[c];
    const ga_document* d = b->document;
    if (channel->sampler < 0 || (uint32_t)channel->sampler >= b->animation->sampler_count) {
        ga__raw_skip(b, c, GA_SEVERITY_WARNING, "RUNTIME_CHANNEL_INVALID", "the sampler does not exist");
        return false;
    }
    const ga_animation_sampler* sampler = &b->animation->samplers[channel->sampler];
    if (sampler->input < 0 || (uint32_t)sampler->input >= d->accessor_count || sampler->output < 0 ||
        (uint32_t)sampler->output >= d->accessor_count ||
        (uint32_t)sampler->interpolation > GA_INTERPOLATION_CUBICSPLINE) {
        ga__raw_skip(b, c, GA_SEVERITY_WARNING, "RUNTIME_CHANNEL_INVALID", "the sampler is incomplete");
        return false;
    }
    const ga_accessor* input = &d->accessors[sampler->input];
    const ga_accessor* output = &d->accessors[sampler->output];
    plan->interpolation = sampler->interpolation;
    if (plan->step_only && plan->interpolation != GA_INTERPOLATION_STEP) {
        ga__raw_skip(b, c, GA_SEVERITY_WARNING, "RUNTIME_CHANNEL_INVALID",
                     "an int or bool property needs STEP interpolation");
        return false;
    }
    plan->input = (uint32_t)sampler->input;
    plan->output = (uint32_t)sampler->output;
    plan->key_count = input->count;
    uint64_t per_key = (uint64_t)plan->components * (plan->interpolation == GA_INTERPOLATION_CUBICSPLINE ? 3u : 1u);
    uint64_t output_floats = (uint64_t)output->count * ga_accessor_components(output->type);
    plan->value_floats = per_key * plan->key_count;
    if (input->type != GA_TYPE_SCALAR || input->count == 0) {
        ga__raw_skip(b, c, GA_SEVERITY_WARNING, "RUNTIME_CHANNEL_INVALID", "the input is not SCALAR key times");
        return false;
    }
    if (output->type != plan->value_type || output_floats != plan->value_floats) {
        ga__raw_skip(b, c, GA_SEVERITY_WARNING, "RUNTIME_CHANNEL_INVALID",
                     "the output type or count does not match the path and the key count");
        return false;
    }
    return true;
}

/* Adds `floats` decoded from accessor `accessor` to the total; false (reported) past the budget. */
static bool ga__raw_reserve(ga__raw_builder* b, uint64_t floats, uint32_t accessor, uint64_t budget) {
    uint64_t total = 0, bytes = 0;
    if (ga__add_u64(b->floats, floats, &total) && ga__mul_u64(total, sizeof(float), &bytes) && bytes <= budget) {
        b->floats = total;
        return true;
    }
    char pointer[48];
    snprintf(pointer, sizeof pointer, "/accessors/%u", accessor);
    ga__report(&b->sink, GA_SEVERITY_ERROR, "LIMIT_MEMORY", pointer,
               "decoding the keys of animation %u needs more than %llu bytes (ga_runtime_options.max_bytes, "
               "default max_memory_ratio x the document's %llu bytes + 1 MiB)",
               b->animation_index, (unsigned long long)budget,
               (unsigned long long)(b->document->json_bytes + b->document->binary_bytes));
    return false;
}

/* Pass 1: checks every channel and sizes the decoded data before anything is allocated for it. */
static ga_result ga__raw_plan_channels(ga__raw_builder* b, uint64_t budget) {
    for (uint32_t c = 0; c < b->animation->channel_count; c++) {
        ga__raw_plan* plan = &b->plans[b->planned];
        memset(plan, 0, sizeof *plan);
        plan->channel = c;
        if (!ga__raw_plan_target(b, c, plan) || !ga__raw_plan_sampler(b, c, plan)) continue;
        if (!ga__raw_reserve(b, plan->key_count, plan->input, budget) ||
            !ga__raw_reserve(b, plan->value_floats, plan->output, budget))
            return GA_ERROR_LIMIT_EXCEEDED;
        plan->usable = true;
        if (plan->pointer) b->pointer_bytes += (uint64_t)plan->pointer_length + 1;
        b->planned++;
    }
    return GA_SUCCESS;
}

static bool ga__raw_times_valid(const float* times, uint32_t count) {
    for (uint32_t i = 0; i < count; i++) {
        if (!isfinite(times[i])) return false;
        if (i > 0 && !(times[i] > times[i - 1])) return false;
    }
    return true;
}

/* Decodes the key times (an input accessor once, copied for the next tracks sharing it). */
static bool ga__raw_decode_times(ga__raw_builder* b, const ga__raw_plan* plan, float* times) {
    uint8_t* state = &b->input_state[plan->input];
    if (*state == GA__INPUT_PENDING) {
        size_t capacity = plan->key_count;
        bool ok = ga_accessor_unpack_floats(b->document, plan->input, times, &capacity) == GA_SUCCESS &&
                  capacity == plan->key_count && ga__raw_times_valid(times, plan->key_count);
        *state = ok ? GA__INPUT_VALID : GA__INPUT_INVALID;
        if (ok) b->input_times[plan->input] = times;
    } else if (*state == GA__INPUT_VALID) {
        memcpy(times, b->input_times[plan->input], (size_t)plan->key_count * sizeof(float));
    }
    if (*state == GA__INPUT_VALID) return true;
    ga__raw_skip(b, plan->channel, GA_SEVERITY_WARNING, "RUNTIME_CHANNEL_INVALID",
                 "the key times are unreadable, not finite or not strictly increasing");
    return false;
}

static bool ga__raw_decode_values(ga__raw_builder* b, const ga__raw_plan* plan, float* values) {
    size_t capacity = (size_t)plan->value_floats;
    if (ga_accessor_unpack_floats(b->document, plan->output, values, &capacity) == GA_SUCCESS &&
        capacity == plan->value_floats) {
        if (plan->boolean) /* KHR_node_visibility: 0 is false, any other value (NaN too) true */
            for (size_t i = 0; i < capacity; i++) values[i] = values[i] == 0.0f ? 0.0f : 1.0f;
        return true;
    }
    ga__raw_skip(b, plan->channel, GA_SEVERITY_WARNING, "RUNTIME_CHANNEL_INVALID", "the output values are unreadable");
    return false;
}

/* Of two channels with the same target (invalid, possible without validation) the later one wins,
 * as if applied in document order. */
static void ga__raw_drop_overridden(ga__raw_builder* b, uint32_t plan_index) {
    const ga__raw_plan* plan = &b->plans[plan_index];
    uint32_t* entry = NULL;
    if (plan->path == GA_PATH_POINTER) { /* the same pointer text: the same property */
        uint32_t slot = ga__hash_text(plan->pointer, plan->pointer_length) & b->pointer_mask;
        for (; b->pointer_plan[slot]; slot = (slot + 1) & b->pointer_mask) {
            const ga__raw_plan* other = &b->plans[b->pointer_plan[slot] - 1];
            if (other->pointer_length == plan->pointer_length &&
                memcmp(other->pointer, plan->pointer, plan->pointer_length) == 0)
                break;
        }
        entry = &b->pointer_plan[slot];
    } else {
        entry = &b->target_plan[4 * (size_t)plan->node + (uint32_t)plan->path];
    }
    if (*entry) {
        b->plans[*entry - 1].usable = false;
        ga__raw_skip(b, b->plans[*entry - 1].channel, GA_SEVERITY_WARNING, "RUNTIME_CHANNEL_DUPLICATE_TARGET",
                     "a later channel of the animation has the same target");
    }
    *entry = plan_index + 1;
}

/* Largest key time of a track: the input accessor's max when given and larger (the spec's duration). */
static float ga__raw_track_end(const ga_document* document, const ga__raw_plan* plan, const float* times) {
    float end = times[plan->key_count - 1];
    const ga_accessor* input = &document->accessors[plan->input];
    if (input->has_max && isfinite(input->max[0]) && (float)input->max[0] > end) end = (float)input->max[0];
    return end;
}

static void ga__raw_builder_free(ga__raw_builder* b) {
    ga__free(&b->allocator, b->plans);
    ga__free(&b->allocator, b->input_times);
    ga__free(&b->allocator, b->input_state);
    ga__free(&b->allocator, b->target_plan);
    ga__free(&b->allocator, b->pointer_plan);
}

static ga_result ga__raw_builder_init(ga__raw_builder* b, const ga_document* document, uint32_t animation,
                                      const ga_runtime_options* options) {
    memset(b, 0, sizeof *b);
    b->document = document;
    b->animation = &document->animations[animation];
    b->animation_index = animation;
    ga__runtime_sink(&b->sink, options);
    b->allocator = ga__runtime_allocator(options);
    size_t channels = b->animation->channel_count ? b->animation->channel_count : 1;
    size_t accessors = document->accessor_count ? document->accessor_count : 1;
    b->plans = (ga__raw_plan*)ga__alloc_array(&b->allocator, channels, sizeof(ga__raw_plan));
    b->input_times = (const float**)ga__calloc_array(&b->allocator, accessors, sizeof(const float*));
    b->input_state = (uint8_t*)ga__calloc_array(&b->allocator, accessors, 1);
    b->target_plan = (uint32_t*)ga__calloc_array(&b->allocator, (size_t)document->node_count * 4 + 1, sizeof(uint32_t));
    size_t pointer_table = 16;
    while (pointer_table < 2 * channels) pointer_table *= 2;
    b->pointer_mask = (uint32_t)(pointer_table - 1);
    b->pointer_plan = (uint32_t*)ga__calloc_array(&b->allocator, pointer_table, sizeof(uint32_t));
    if (!b->plans || !b->input_times || !b->input_state || !b->target_plan || !b->pointer_plan)
        return GA_ERROR_OUT_OF_MEMORY;
    return GA_SUCCESS;
}

/* One block: owner, tracks, name, pointer texts (each NUL-terminated, at name_at + name_length + 1),
 * then the floats. */
static ga__raw_owner* ga__raw_allocate(const ga_allocator* allocator, uint32_t track_count, size_t name_length,
                                       uint64_t pointer_bytes, uint64_t floats, uint64_t* floats_at,
                                       uint64_t* name_at) {
    ga__layout layout = {sizeof(ga__raw_owner), false};
    uint64_t tracks_at = ga__layout_add(&layout, track_count, sizeof(ga_raw_track));
    *name_at = ga__layout_add(&layout, (uint64_t)name_length + 1 + pointer_bytes, 1);
    *floats_at = ga__layout_add(&layout, floats, sizeof(float));
    if (layout.overflow) return NULL;
    uint8_t* block = (uint8_t*)ga__alloc(allocator, (size_t)layout.size);
    if (!block) return NULL;
    ga__raw_owner* owner = (ga__raw_owner*)block;
    memset(owner, 0, sizeof *owner);
    owner->allocator = *allocator;
    owner->raw.tracks = track_count ? (ga_raw_track*)(block + tracks_at) : NULL;
    return owner;
}

static void ga__raw_set_name(ga__raw_owner* owner, uint64_t name_at, const char* data, size_t length) {
    char* name = (char*)owner + name_at;
    if (length) memcpy(name, data, length);
    name[length] = '\0';
    owner->raw.name.data = name;
    owner->raw.name.length = length;
}

/* Copies a pointer text to *texts (NUL-terminated) and advances it. */
static ga_string ga__raw_copy_text(char** texts, const char* data, size_t length) {
    ga_string copy = {*texts, length};
    if (length) memcpy(*texts, data, length);
    (*texts)[length] = '\0';
    *texts += length + 1;
    return copy;
}

/* Pass 2: decodes the planned channels into the block, keeps the usable ones in channel order. */
static void ga__raw_fill(ga__raw_builder* b, ga__raw_owner* owner, float* floats) {
    char* texts = (char*)owner->raw.name.data + owner->raw.name.length + 1;
    ga_raw_clip* raw = &owner->raw;
    for (uint32_t i = 0; i < b->planned; i++) { /* decode: times then values of each planned channel */
        ga__raw_plan* plan = &b->plans[i];
        ga_raw_track* track = &raw->tracks[i];
        memset(track, 0, sizeof *track);
        track->times = floats;
        track->values = floats + plan->key_count;
        floats += plan->key_count + plan->value_floats;
        plan->usable = ga__raw_decode_times(b, plan, track->times) && ga__raw_decode_values(b, plan, track->values);
        if (plan->usable) ga__raw_drop_overridden(b, i);
    }
    uint32_t count = 0;
    float duration = 0.0f;
    for (uint32_t i = 0; i < b->planned; i++) {
        const ga__raw_plan* plan = &b->plans[i];
        if (!plan->usable) continue;
        ga_raw_track* track = &raw->tracks[count++];
        float* times = raw->tracks[i].times;
        float* values = raw->tracks[i].values;
        track->channel = plan->channel;
        track->node = plan->node;
        track->path = plan->path;
        track->interpolation = plan->interpolation;
        track->key_count = plan->key_count;
        track->components = plan->components;
        track->times = times;
        track->values = values;
        track->pointer.data = "";
        track->pointer.length = 0;
        if (plan->pointer) track->pointer = ga__raw_copy_text(&texts, plan->pointer, plan->pointer_length);
        const float end = ga__raw_track_end(b->document, plan, times);
        if (end > duration) duration = end;
    }
    raw->track_count = count;
    if (count == 0) raw->tracks = NULL;
    raw->duration = duration;
}

ga_result ga_raw_clip_create(const ga_document* document, uint32_t animation, const ga_runtime_options* options,
                             ga_raw_clip** out_raw) {
    if (!out_raw) return GA_ERROR_INVALID_ARGUMENT;
    *out_raw = NULL;
    if (!document || animation >= document->animation_count) return GA_ERROR_INVALID_ARGUMENT;
    ga__raw_builder builder;
    ga_result result = ga__raw_builder_init(&builder, document, animation, options);
    if (result == GA_SUCCESS) result = ga__raw_plan_channels(&builder, ga__runtime_budget(options, document));
    if (result == GA_SUCCESS) {
        const ga_string* name = &builder.animation->name;
        const size_t name_length = name->data ? name->length : 0;
        uint64_t floats_at = 0, name_at = 0;
        ga__raw_owner* owner = ga__raw_allocate(&builder.allocator, builder.planned, name_length, builder.pointer_bytes,
                                                builder.floats, &floats_at, &name_at);
        if (!owner) {
            result = GA_ERROR_OUT_OF_MEMORY;
        } else {
            ga__raw_set_name(owner, name_at, name->data, name_length);
            ga__raw_fill(&builder, owner, (float*)((uint8_t*)owner + floats_at));
            *out_raw = &owner->raw;
        }
    }
    ga__raw_builder_free(&builder);
    return result;
}

/* Floats of one track's values: key_count * components, three times that for CUBICSPLINE. */
static bool ga__raw_value_floats(const ga_raw_track* track, uint64_t* out) {
    const uint64_t per_key =
        (uint64_t)track->components * (track->interpolation == GA_INTERPOLATION_CUBICSPLINE ? 3u : 1u);
    return ga__mul_u64(per_key, track->key_count, out);
}

ga_result ga_raw_clip_copy(const ga_raw_clip* raw, const ga_runtime_options* options, ga_raw_clip** out_raw) {
    if (!out_raw) return GA_ERROR_INVALID_ARGUMENT;
    *out_raw = NULL;
    if (!raw || (raw->track_count && !raw->tracks)) return GA_ERROR_INVALID_ARGUMENT;
    uint64_t floats = 0, pointer_bytes = 0;
    for (uint32_t t = 0; t < raw->track_count; t++) {
        const ga_raw_track* track = &raw->tracks[t];
        uint64_t values = 0;
        const size_t pointer_length = track->pointer.data ? track->pointer.length : 0;
        if ((track->key_count && !track->times) || !ga__raw_value_floats(track, &values) ||
            (values && !track->values) || !ga__add_u64(floats, track->key_count, &floats) ||
            !ga__add_u64(floats, values, &floats) || !ga__add_u64(pointer_bytes, pointer_length + 1, &pointer_bytes))
            return GA_ERROR_INVALID_ARGUMENT;
    }
    if (options && options->max_bytes && floats > options->max_bytes / sizeof(float)) return GA_ERROR_LIMIT_EXCEEDED;
    const ga_allocator allocator = ga__runtime_allocator(options);
    const size_t name_length = raw->name.data ? raw->name.length : 0;
    uint64_t floats_at = 0, name_at = 0;
    ga__raw_owner* owner =
        ga__raw_allocate(&allocator, raw->track_count, name_length, pointer_bytes, floats, &floats_at, &name_at);
    if (!owner) return GA_ERROR_OUT_OF_MEMORY;
    ga__raw_set_name(owner, name_at, raw->name.data, name_length);
    float* next = (float*)((uint8_t*)owner + floats_at);
    char* texts = (char*)owner + name_at + name_length + 1;
    for (uint32_t t = 0; t < raw->track_count; t++) {
        const ga_raw_track* from = &raw->tracks[t];
        ga_raw_track* to = &owner->raw.tracks[t];
        uint64_t values = 0;
        ga__raw_value_floats(from, &values);
        *to = *from;
        to->pointer = ga__raw_copy_text(&texts, from->pointer.data, from->pointer.data ? from->pointer.length : 0);
        to->times = next;
        if (from->key_count) memcpy(next, from->times, (size_t)from->key_count * sizeof(float));
        next += from->key_count;
        to->values = next;
        if (values) memcpy(next, from->values, (size_t)values * sizeof(float));
        next += values;
    }
    owner->raw.track_count = raw->track_count;
    owner->raw.duration = raw->duration;
    *out_raw = &owner->raw;
    return GA_SUCCESS;
}

void ga_raw_clip_free(ga_raw_clip* raw) {
    if (!raw) return;
    ga__raw_owner* owner = (ga__raw_owner*)raw;
    const ga_allocator allocator = owner->allocator;
    ga__free(&allocator, owner);
}
