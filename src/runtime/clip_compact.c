/* Compact clips (GA_CLIP_KEYS_COMPACT): the float clip of clip.c re-laid out with its LINEAR and STEP
 * translations, rotations and scales quantized, 6 bytes per key, and sampled from the quantized form
 * by sample_compact.c. Times, groups, cursors, rest spans and targets are the float clip's; the
 * tracks that stay float (weights, cubic, properties) keep their key-major floats in a TRACKS batch.
 *
 * Translations and scales: per float component of a batch, over all its keys, mid = the middle of
 * [min, max] and step = half the extent / 32767 (rounded up), lane q in [-32767, 32767]: value
 * mid + q * step, with q the lane whose decoded float is nearest to the key (so the error is at most
 * half a step plus the rounding of the decode). Rotations: smallest three (runtime.h). */
#include "runtime/anim_math.h"
#include "runtime/runtime.h"

#include <float.h>

/* Floats per key of a float track (cubic keys hold in-tangent, value, out-tangent). */
static uint32_t ga__track_key_floats(const ga__track* track) {
    return track->value_offset ? 3 * track->components : track->components;
}

/* STEP tracks of node translations, rotations and scales are compact; their keys are the values. */
static bool ga__compact_step(const ga__track* track) {
    return track->kind == GA__KIND_STEP &&
           (track->bank == GA_BANK_TRANSLATION || track->bank == GA_BANK_ROTATION || track->bank == GA_BANK_SCALE);
}

/* What one group of the compact clip holds per key. */
typedef struct ga__group_shape {
    uint32_t lanes;          /* int16 lanes per key */
    uint32_t floats;         /* floats per key of the float tracks */
    uint32_t float_tracks;   /* tracks that stay float */
    uint32_t step_rotations; /* STEP rotations (one COMPACT_STEP_ROTATION batch) */
    uint32_t ranges;         /* range floats (2 per translation or scale float) */
    uint32_t batches;        /* upper bound */
} ga__group_shape;

static ga__group_shape ga__shape_group(const ga_clip* source, const ga__time_group* group) {
    ga__group_shape shape;
    memset(&shape, 0, sizeof shape);
    const ga__batch* batch = source->batches + group->first_batch;
    for (uint32_t i = 0; i < group->batch_count; i++, batch++) {
        if (batch->type == GA__BATCH_LERP3) {
            shape.lanes += batch->count;
            shape.ranges += 2 * batch->count;
            shape.batches++;
        } else if (batch->type == GA__BATCH_SLERP) {
            shape.lanes += 3 * batch->count;
            shape.batches++;
        } else {
            for (uint32_t t = 0; t < batch->count; t++) {
                const ga__track* track = &source->tracks[batch->offset + t];
                if (!ga__compact_step(track)) {
                    shape.float_tracks++;
                    shape.floats += ga__track_key_floats(track);
                } else if (track->bank == GA_BANK_ROTATION) {
                    shape.step_rotations++;
                    shape.lanes += 3;
                } else {
                    shape.lanes += 3;
                    shape.ranges += 6;
                    shape.batches++;
                }
            }
            shape.batches += 2; /* the TRACKS batch and the STEP rotations */
        }
    }
    return shape;
}

/* State of one ga__clip_compact call. */
typedef struct ga__compactor {
    const ga_clip* source;
    ga_diag_sink sink;
    ga_clip* clip;
    ga__track* tracks;
    ga__batch* batches;
    uint32_t* slerp_targets;
    float* ranges;
    uint32_t batch_count, slerp_count;
    uint64_t range_count;
} ga__compactor;

static ga_result ga__not_finite(ga__compactor* c, uint32_t channel) {
    ga__report(&c->sink, GA_SEVERITY_ERROR, "COMPACT_KEY_NOT_FINITE", "",
               "channel %u has a NaN or infinite key value: compact keys need finite values "
               "(GA_CLIP_KEYS_FLOAT keeps them)",
               channel);
    return GA_ERROR_INVALID_DATA;
}

/* The lane of value v in [mid - 32767 step, mid + 32767 step] whose decode (the sampler's
 * mid + (float)q * step) is nearest to v. */
static int16_t ga__quantize(float v, float mid, float step) {
    if (!(step > 0.0f)) return 0;
    double guess = floor(((double)v - (double)mid) / (double)step + 0.5);
    if (guess > GA__COMPACT_VECTOR_MAX) guess = GA__COMPACT_VECTOR_MAX;
    if (guess < -GA__COMPACT_VECTOR_MAX) guess = -GA__COMPACT_VECTOR_MAX;
    int32_t best = (int32_t)guess;
    double best_error = fabs((double)(mid + (float)best * step) - (double)v);
    for (int32_t q = best - 1; q <= best + 1; q += 2) {
        if (q < -GA__COMPACT_VECTOR_MAX || q > GA__COMPACT_VECTOR_MAX) continue;
        const double error = fabs((double)(mid + (float)q * step) - (double)v);
        if (error < best_error) best = q, best_error = error;
    }
    return (int16_t)best;
}

/* `count` floats per key at values + k * stride (k < key_count) as lanes at lanes + k * lane_stride,
 * their mid[count] and step[count] at ranges. False, with the float's index in *bad, when one is not
 * finite. */
static bool ga__compact_vectors(const float* values, uint32_t stride, uint32_t key_count, uint32_t count,
                                int16_t* lanes, uint32_t lane_stride, float* ranges, uint32_t* bad) {
    for (uint32_t i = 0; i < count; i++) {
        float low = values[i], high = values[i];
        for (uint32_t k = 0; k < key_count; k++) {
            const float v = values[(size_t)k * stride + i];
            if (!isfinite(v)) {
                *bad = i;
                return false;
            }
            low = v < low ? v : low;
            high = v > high ? v : high;
        }
        const float mid = (float)(((double)low + (double)high) / 2.0);
        const double half = fmax((double)high - (double)mid, (double)mid - (double)low);
        float step = (float)(half / GA__COMPACT_VECTOR_MAX);
        if ((double)step * GA__COMPACT_VECTOR_MAX < half) step = nextafterf(step, FLT_MAX);    /* reach both ends */
        while (!isfinite((float)GA__COMPACT_VECTOR_MAX * step)) step = nextafterf(step, 0.0f); /* ranges near FLT_MAX */
        ranges[i] = mid;
        ranges[count + i] = step;
        for (uint32_t k = 0; k < key_count; k++)
            lanes[(size_t)k * lane_stride + i] = ga__quantize(values[(size_t)k * stride + i], mid, step);
    }
    return true;
}

/* One rotation key in smallest-three form (runtime.h); false when not finite. A zero quaternion is
 * stored as the identity (what the float clip's normalization makes of it). */
static bool ga__compact_rotation(float x, float y, float z, float w, int16_t* a, int16_t* b, int16_t* c) {
    double q[4] = {x, y, z, w};
    const double length = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!isfinite(x) || !isfinite(y) || !isfinite(z) || !isfinite(w) || !isfinite(length)) return false;
    if (length == 0.0) q[0] = q[1] = q[2] = 0.0, q[3] = 1.0;
    else
        for (int i = 0; i < 4; i++) q[i] /= length;
    int largest = 0;
    for (int i = 1; i < 4; i++)
        if (fabs(q[i]) > fabs(q[largest])) largest = i;
    int16_t lane[3];
    for (int i = 0, j = 0; i < 4; i++) {
        if (i == largest) continue;
        double s = floor(q[i] * (GA__COMPACT_ROTATION_MAX * 1.41421356237309504880) + 0.5);
        if (s > GA__COMPACT_ROTATION_MAX) s = GA__COMPACT_ROTATION_MAX;
        if (s < -GA__COMPACT_ROTATION_MAX) s = -GA__COMPACT_ROTATION_MAX;
        lane[j++] = (int16_t)(2 * (int32_t)s);
    }
    *a = (int16_t)(lane[0] | (largest & 1));
    *b = (int16_t)(lane[1] | ((largest >> 1) & 1));
    *c = (int16_t)(lane[2] | (q[largest] < 0.0 ? 1 : 0));
    return true;
}

static ga__batch* ga__new_batch(ga__compactor* c, uint32_t type, uint32_t count, uint32_t offset) {
    ga__batch* batch = &c->batches[c->batch_count++];
    memset(batch, 0, sizeof *batch);
    batch->type = type;
    batch->count = count;
    batch->offset = offset;
    return batch;
}

/* The channel of the slerp batch's rotation i (for messages). */
static uint32_t ga__slerp_channel(const ga_clip* source, const ga__time_group* group, uint32_t target) {
    for (uint32_t t = 0; t < group->track_count; t++) {
        const ga__track* track = &source->tracks[group->first_track + t];
        if (track->kind == GA__KIND_SLERP && track->target == target) return track->channel;
    }
    return 0;
}

/* Group g of the compact clip: its batches, tracks (float ones first), float keys and lanes. */
static ga_result ga__compact_group(ga__compactor* c, uint32_t g, const ga__group_shape* shape, float* values,
                                   int16_t* lanes) {
    const ga_clip* source = c->source;
    const ga__time_group* from = &source->groups[g];
    ga__time_group* group = (ga__time_group*)&c->clip->groups[g];
    group->values = values;
    group->key_floats = shape->floats;
    group->compact_keys = lanes;
    group->compact_lanes = shape->lanes;
    group->first_batch = c->batch_count;
    const uint32_t key_count = from->key_count, lane_stride = shape->lanes;
    uint32_t lane = 0, float_offset = 0, float_track = 0, compact_track = shape->float_tracks;
    ga__track* tracks = c->tracks + from->first_track;
    if (shape->float_tracks) ga__new_batch(c, GA__BATCH_TRACKS, shape->float_tracks, from->first_track);
    ga__batch* step_rotations = NULL;
    uint32_t step_rotation = 0, step_rotation_lane = 0;
    ga_result result = GA_SUCCESS;
    const ga__batch* batch = source->batches + from->first_batch;
    for (uint32_t i = 0; i < from->batch_count && result == GA_SUCCESS; i++, batch++) {
        const float* key0 = from->values + batch->offset;
        if (batch->type == GA__BATCH_LERP3) {
            ga__batch* out = ga__new_batch(c, GA__BATCH_COMPACT_LERP3, batch->count, lane);
            out->target = batch->target;
            out->bank = batch->bank;
            out->range = (uint32_t)c->range_count;
            uint32_t bad = 0;
            if (!ga__compact_vectors(key0, from->key_floats, key_count, batch->count, lanes + lane, lane_stride,
                                     c->ranges + c->range_count, &bad)) {
                uint32_t channel = 0; /* the track of the run writing float `bad` */
                for (uint32_t t = 0; t < from->track_count; t++) {
                    const ga__track* track = &source->tracks[from->first_track + t];
                    if (track->kind == GA__KIND_LERP3 && track->bank == batch->bank &&
                        track->target <= batch->target + bad && batch->target + bad < track->target + 3)
                        channel = track->channel;
                }
                result = ga__not_finite(c, channel);
            }
            c->range_count += 2 * (uint64_t)batch->count;
            lane += batch->count;
        } else if (batch->type == GA__BATCH_SLERP) {
            ga__batch* out = ga__new_batch(c, GA__BATCH_COMPACT_SLERP, batch->count, lane);
            out->target = c->slerp_count;
            out->bank = GA_BANK_ROTATION;
            const uint32_t n = batch->count;
            for (uint32_t j = 0; j < n && result == GA_SUCCESS; j++) {
                const uint32_t target = source->slerp_targets[batch->target + j];
                c->slerp_targets[c->slerp_count++] = target;
                for (uint32_t k = 0; k < key_count; k++) {
                    const float* q = key0 + (size_t)k * from->key_floats + j; /* component-major */
                    int16_t* key = lanes + (size_t)k * lane_stride + lane;
                    if (!ga__compact_rotation(q[0], q[n], q[2 * n], q[3 * n], &key[j], &key[n + j], &key[2 * n + j])) {
                        result = ga__not_finite(c, ga__slerp_channel(source, from, target));
                        break;
                    }
                }
            }
            lane += 3 * batch->count;
        } else {
            for (uint32_t t = 0; t < batch->count && result == GA_SUCCESS; t++) {
                const ga__track* track = &source->tracks[batch->offset + t];
                if (!ga__compact_step(track)) { /* stays float: key-major copy */
                    ga__track* copy = &tracks[float_track++];
                    *copy = *track;
                    const uint32_t floats = ga__track_key_floats(track);
                    for (uint32_t k = 0; k < key_count; k++)
                        memcpy(values + (size_t)k * shape->floats + float_offset,
                               track->values + (size_t)k * track->stride, floats * sizeof(float));
                    copy->values = values + float_offset;
                    copy->stride = shape->floats;
                    float_offset += floats;
                    continue;
                }
                ga__track* copy = &tracks[compact_track++];
                *copy = *track;
                copy->values = NULL;
                copy->stride = 0;
                copy->compact = 1;
                if (track->bank == GA_BANK_ROTATION) {
                    if (!step_rotations) {
                        step_rotation_lane = lane;
                        lane += 3 * shape->step_rotations;
                        step_rotations = ga__new_batch(c, GA__BATCH_COMPACT_STEP_ROTATION, shape->step_rotations,
                                                       step_rotation_lane);
                        step_rotations->target = c->slerp_count;
                        step_rotations->bank = GA_BANK_ROTATION;
                        c->slerp_count += shape->step_rotations;
                    }
                    c->slerp_targets[step_rotations->target + step_rotation] = track->target;
                    const uint32_t n = shape->step_rotations;
                    for (uint32_t k = 0; k < key_count && result == GA_SUCCESS; k++) {
                        const float* q = track->values + (size_t)k * track->stride;
                        int16_t* key = lanes + (size_t)k * lane_stride + step_rotation_lane;
                        if (!ga__compact_rotation(q[0], q[1], q[2], q[3], &key[step_rotation], &key[n + step_rotation],
                                                  &key[2 * n + step_rotation]))
                            result = ga__not_finite(c, track->channel);
                    }
                    step_rotation++;
                    continue;
                }
                ga__batch* out = ga__new_batch(c, GA__BATCH_COMPACT_STEP3, 3, lane);
                out->target = track->target;
                out->bank = track->bank;
                out->range = (uint32_t)c->range_count;
                uint32_t bad = 0;
                if (!ga__compact_vectors(track->values, track->stride, key_count, 3, lanes + lane, lane_stride,
                                         c->ranges + c->range_count, &bad))
                    result = ga__not_finite(c, track->channel);
                c->range_count += 6;
                lane += 3;
            }
        }
    }
    /* the compact tracks of the LERP3 and SLERP batches */
    for (uint32_t t = 0; t < from->track_count; t++) {
        const ga__track* track = &source->tracks[from->first_track + t];
        if (track->kind != GA__KIND_LERP3 && track->kind != GA__KIND_SLERP) continue;
        ga__track* copy = &tracks[compact_track++];
        *copy = *track;
        copy->values = NULL;
        copy->stride = 0;
        copy->compact = 1;
    }
    group->batch_count = c->batch_count - group->first_batch;
    return result;
}

ga_result ga__clip_compact(const ga_clip* source, const ga_runtime_options* options, ga_clip** out_clip) {
    *out_clip = NULL;
    ga__compactor c;
    memset(&c, 0, sizeof c);
    c.source = source;
    ga__runtime_sink(&c.sink, options);
    uint64_t time_floats = 0, value_floats = 0, lane_count = 0, range_floats = 0, batch_count = 0;
    for (uint32_t g = 0; g < source->group_count; g++) {
        const ga__time_group* group = &source->groups[g];
        const ga__group_shape shape = ga__shape_group(source, group);
        time_floats += group->key_count;
        value_floats += (uint64_t)shape.floats * group->key_count;
        lane_count += (uint64_t)shape.lanes * group->key_count;
        range_floats += shape.ranges;
        batch_count += shape.batches;
    }
    if (range_floats > UINT32_MAX) return GA_ERROR_LIMIT_EXCEEDED; /* batch offsets are 32-bit */
    ga__layout layout = {sizeof(ga_clip), false};
    const uint64_t tracks_at = ga__layout_add(&layout, source->track_count, sizeof(ga__track));
    const uint64_t groups_at = ga__layout_add(&layout, source->group_count, sizeof(ga__time_group));
    const uint64_t batches_at = ga__layout_add(&layout, batch_count, sizeof(ga__batch));
    const uint64_t slerp_targets_at = ga__layout_add(&layout, source->track_count, sizeof(uint32_t));
    const uint64_t rest_spans_at = ga__layout_add(&layout, source->rest_span_count, sizeof(ga__rest_span));
    const uint64_t targets_at = ga__layout_add(&layout, source->track_count, sizeof(ga_clip_target));
    const uint64_t times_at = ga__layout_add(&layout, time_floats, sizeof(float));
    const uint64_t values_at = ga__layout_add(&layout, value_floats, sizeof(float));
    const uint64_t ranges_at = ga__layout_add(&layout, range_floats, sizeof(float));
    /* 4 spare lanes: the kernels' 3-float runs read 4 lanes (and 4 range floats: the lanes follow) */
    const uint64_t lanes_at = ga__layout_add(&layout, lane_count + 4, sizeof(int16_t));
    if (layout.overflow) return GA_ERROR_OUT_OF_MEMORY;
    const uint64_t max_bytes = options ? options->max_bytes : 0;
    if (max_bytes && layout.size > max_bytes) {
        ga__report(&c.sink, GA_SEVERITY_ERROR, "LIMIT_MEMORY", "",
                   "the compact clip needs %llu bytes, more than %llu (ga_runtime_options.max_bytes)",
                   (unsigned long long)layout.size, (unsigned long long)max_bytes);
        return GA_ERROR_LIMIT_EXCEEDED;
    }
    ga_allocator allocator = source->allocator;
    uint8_t* block = (uint8_t*)ga__alloc(&allocator, (size_t)layout.size);
    if (!block) return GA_ERROR_OUT_OF_MEMORY;
    ga_clip* clip = (ga_clip*)block;
    *clip = *source;
    clip->bytes = layout.size;
    clip->clip_keys = GA_CLIP_KEYS_COMPACT;
    c.clip = clip;
    c.tracks = (ga__track*)(block + tracks_at);
    c.batches = (ga__batch*)(block + batches_at);
    c.slerp_targets = (uint32_t*)(block + slerp_targets_at);
    c.ranges = (float*)(block + ranges_at);
    ga__time_group* groups = (ga__time_group*)(block + groups_at);
    float* times = (float*)(block + times_at);
    float* values = (float*)(block + values_at);
    int16_t* lanes = (int16_t*)(block + lanes_at);
    memset(lanes + lane_count, 0, 4 * sizeof(int16_t)); /* the spare lanes */
    if (source->track_count) {
        memcpy(c.tracks, source->tracks, source->track_count * sizeof(ga__track));
        memcpy(block + targets_at, source->targets, source->track_count * sizeof(ga_clip_target));
    }
    if (source->rest_span_count)
        memcpy(block + rest_spans_at, source->rest_spans, source->rest_span_count * sizeof(ga__rest_span));
    clip->tracks = c.tracks;
    clip->groups = groups;
    clip->batches = c.batches;
    clip->slerp_targets = c.slerp_targets;
    clip->rest_spans = (const ga__rest_span*)(block + rest_spans_at);
    clip->targets = source->track_count ? (const ga_clip_target*)(block + targets_at) : NULL;
    clip->compact_ranges = c.ranges;
    ga_result result = GA_SUCCESS;
    for (uint32_t g = 0; g < source->group_count && result == GA_SUCCESS; g++) {
        groups[g] = source->groups[g];
        memcpy(times, source->groups[g].times, (size_t)groups[g].key_count * sizeof(float));
        groups[g].times = times;
        times += groups[g].key_count;
        const ga__group_shape shape = ga__shape_group(source, &source->groups[g]);
        result = ga__compact_group(&c, g, &shape, values, lanes);
        values += (size_t)shape.floats * groups[g].key_count;
        lanes += (size_t)shape.lanes * groups[g].key_count;
    }
    clip->batch_count = c.batch_count;
    clip->range_floats = c.range_count;
    if (result != GA_SUCCESS) {
        ga__free(&allocator, block);
        return result;
    }
    *out_clip = clip;
    return GA_SUCCESS;
}

ga_result ga_clip_memory_get(const ga_clip* clip, ga_clip_memory* out) {
    if (!clip || !out) return GA_ERROR_INVALID_ARGUMENT;
    memset(out, 0, sizeof *out);
    out->clip_keys = clip->clip_keys;
    out->total_bytes = clip->bytes;
    out->range_bytes = clip->range_floats * sizeof(float);
    for (uint32_t g = 0; g < clip->group_count; g++) {
        const ga__time_group* group = &clip->groups[g];
        out->time_bytes += (uint64_t)group->key_count * sizeof(float);
        for (uint32_t t = 0; t < group->track_count; t++) {
            const ga__track* track = &clip->tracks[group->first_track + t];
            const uint32_t bank = track->bank < GA_BANK_COUNT ? track->bank : GA_BANK_PROPERTY;
            out->keys[bank] += group->key_count;
            if (track->compact) {
                out->compact_keys[bank] += group->key_count;
                out->value_bytes[bank] += 6u * (uint64_t)group->key_count; /* three int16 lanes */
            } else {
                out->value_bytes[bank] += (uint64_t)ga__track_key_floats(track) * sizeof(float) * group->key_count;
            }
        }
    }
    return GA_SUCCESS;
}
