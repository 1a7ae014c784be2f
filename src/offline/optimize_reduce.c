/* The optimizer's reduction: per-track key removal and quantization under tolerances derived from the
 * world-space bound, then a check of the whole hierarchy in world space (node origins and shell
 * points, sampled with the runtime as ga_diff samples) that tightens the chains that exceed it. */
#include "offline/optimize.h"

#include <math.h>
#include <stdlib.h>

#if GA_WITH_MESHOPT
#    include <meshoptimizer.h>
#endif

enum { GA__OPT_TRIES = 8, GA__OPT_MAX_SPAN = 4096, GA__OPT_SQUEEZE_CHECKS = 96 };
#define GA__OPT_OPTIMISM 8.0
#define GA__OPT_QUANT_SHARE 0.3 /* share of a track's tolerance its quantization may take */

/* Working state of one animation. */
typedef struct ga__opt_ctx {
    const ga_document* document;
    const ga_rig* rig;
    const ga__opt_params* params;
    ga_allocator allocator;
    ga_raw_clip* raw;
    ga_clip* ref_clip;
    uint32_t slots;
    float* eval; /* eval_count sorted sample times */
    uint32_t eval_count;
    float** ref;               /* per raw track: eval_count * components reference values */
    double* lever;             /* per slot: farthest point of the subtree (and own shell) from the origin */
    double* parent_scale;      /* per slot: largest world column length of the parent (1 for roots) */
    double* value_scale;       /* per raw track: largest |component| (scale tracks) */
    double* budget;            /* per slot: share of the bound */
    double* factor;            /* per slot: tightening factor */
    uint8_t* original;         /* per raw track: 1 = keep the input keys exactly */
    uint8_t* keep_times;       /* per raw track: 1 = keep every input key time (quantized values), to share times */
    uint32_t* time_group;      /* per raw track: how many tracks have exactly its key times */
    uint8_t* keep_track;       /* per raw track: 1 = never drop it (the clip needs it for its duration) */
    double* quant_boost;       /* per raw track: multiplier of the quantization share (the squeeze raises it) */
    double* track_scale;       /* per raw track: multiplier of the tolerance (the squeeze raises it) */
    uint8_t* raw_norm;         /* per raw track: 1 = rotation keys keep the input's length (near 1), not renormalized */
    struct ga__opt_memo* memo; /* per raw track: the last reduction and the settings it was made under */
    uint8_t* no_quat_filter;   /* per raw track: 1 = the QUATERNION filter broke sign continuity: plain snorm */
    uint32_t grid;             /* resampling: times on the uniform grid (0: not resampled) */
    uint8_t* on_grid;          /* per eval time: 1 = a grid time */
    double* step;              /* per raw track and squeeze move: the factor the move applies (shrinks when it fails) */
    float* rest;               /* rest pose of the rig, per raw track: components floats */
    uint32_t* rest_offset;
} ga__opt_ctx;

static int ga__opt_cmp_float(const void* a, const void* b) {
    float x = *(const float*)a, y = *(const float*)b;
    return (x > y) - (x < y);
}

/* Sorted, duplicates removed; returns the new count. */
static uint32_t ga__opt_unique(float* v, uint32_t n) {
    if (n == 0) return 0;
    qsort(v, n, sizeof *v, ga__opt_cmp_float);
    uint32_t m = 1;
    for (uint32_t i = 1; i < n; i++)
        if (v[i] != v[m - 1]) v[m++] = v[i];
    return m;
}

/* Time k of a uniform grid of `hz`. */
static float ga__opt_grid_time(uint32_t k, double hz) { return (float)((double)k / hz); }

/* key times (+ cubic quarter points) of `raw` and `extra`, `grid` times of a uniform grid of `hz`, 0
 * and the duration, then the midpoints of that union. */
static float* ga__opt_times(const ga_allocator* a, const ga_raw_clip* raw, const ga_raw_clip* extra, uint32_t grid,
                            double hz, uint32_t* out_count) {
    uint64_t n = 2 + (uint64_t)grid;
    const ga_raw_clip* clips[2] = {raw, extra};
    for (int c = 0; c < 2; c++)
        for (uint32_t i = 0; clips[c] && i < clips[c]->track_count; i++) n += 4ull * clips[c]->tracks[i].key_count;
    if (n > UINT32_MAX / 2) return NULL;
    float* t = (float*)ga__alloc_array(a, (size_t)n * 2, sizeof(float));
    if (!t) return NULL;
    uint32_t m = 0;
    t[m++] = 0.0f;
    for (uint32_t k = 0; k < grid; k++) t[m++] = ga__opt_grid_time(k, hz);
    for (int c = 0; c < 2; c++) {
        if (!clips[c]) continue;
        t[m++] = clips[c]->duration;
        for (uint32_t i = 0; i < clips[c]->track_count; i++) {
            const ga_raw_track* tr = &clips[c]->tracks[i];
            for (uint32_t k = 0; k < tr->key_count; k++) {
                t[m++] = tr->times[k];
                if (tr->interpolation == GA_INTERPOLATION_CUBICSPLINE && k + 1 < tr->key_count) {
                    float d = tr->times[k + 1] - tr->times[k];
                    t[m++] = tr->times[k] + 0.25f * d;
                    t[m++] = tr->times[k] + 0.75f * d;
                }
            }
        }
    }
    m = ga__opt_unique(t, m);
    uint32_t keys = m;
    for (uint32_t i = 0; i + 1 < keys; i++) {
        float mid = 0.5f * (t[i] + t[i + 1]);
        if (mid > t[i] && mid < t[i + 1]) t[m++] = mid;
    }
    *out_count = ga__opt_unique(t, m);
    return t;
}

static uint32_t ga__opt_find(const float* v, uint32_t n, float x) {
    uint32_t lo = 0, hi = n;
    while (lo < hi) {
        uint32_t mid = lo + (hi - lo) / 2;
        if (v[mid] < x) lo = mid + 1;
        else hi = mid;
    }
    return lo;
}

static void ga__opt_quat_normalize(double* q) {
    double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (n > 0)
        for (int i = 0; i < 4; i++) q[i] /= n;
}

/* Distance of two values of a track: radians for rotations, else the largest component difference
 * (translations: Euclidean length). */
static double ga__opt_distance(ga_path path, uint32_t components, const double* a, const float* b) {
    if (path == GA_PATH_ROTATION) {
        double qa[4] = {a[0], a[1], a[2], a[3]}, qb[4] = {b[0], b[1], b[2], b[3]};
        ga__opt_quat_normalize(qa);
        ga__opt_quat_normalize(qb);
        double d = fabs(qa[0] * qb[0] + qa[1] * qb[1] + qa[2] * qb[2] + qa[3] * qb[3]);
        return d >= 1.0 ? 0.0 : 2.0 * acos(d);
    }
    if (path == GA_PATH_TRANSLATION) {
        double s = 0;
        for (uint32_t i = 0; i < 3; i++) s += (a[i] - b[i]) * (a[i] - b[i]);
        return sqrt(s);
    }
    double m = 0;
    for (uint32_t i = 0; i < components; i++) m = fmax(m, fabs(a[i] - b[i]));
    return m;
}

/* LINEAR interpolation of two stored keys at u (slerp, short path, for rotations). */
static void ga__opt_interpolate(ga_path path, uint32_t components, const float* a, const float* b, double u,
                                double* out) {
    if (path != GA_PATH_ROTATION) {
        for (uint32_t i = 0; i < components; i++) out[i] = (double)a[i] + ((double)b[i] - (double)a[i]) * u;
        return;
    }
    double qa[4] = {a[0], a[1], a[2], a[3]}, qb[4] = {b[0], b[1], b[2], b[3]};
    double d = qa[0] * qb[0] + qa[1] * qb[1] + qa[2] * qb[2] + qa[3] * qb[3];
    if (d < 0) {
        d = -d;
        for (int i = 0; i < 4; i++) qb[i] = -qb[i];
    }
    double w0 = 1 - u, w1 = u;
    if (d < 0.9995) {
        double th = acos(d), s = sin(th);
        w0 = sin((1 - u) * th) / s;
        w1 = sin(u * th) / s;
    }
    for (int i = 0; i < 4; i++) out[i] = w0 * qa[i] + w1 * qb[i];
    ga__opt_quat_normalize(out);
}

/* ---- quantization: value -> stored -> decoded, exactly as a loader decodes it ---------------------- */

/* Stored integer -> float exactly as a loader decodes it (a stored 0 decodes as +0, never -0: that
 * matters for keys exactly 180 degrees apart, where the stored sign chooses the way). */
static float ga__opt_decode_int(double stored, int bits, int is_signed) {
    if (is_signed && bits == 8) {
        int8_t q = (int8_t)stored;
        return ga_decode_component(&q, GA_COMPONENT_BYTE, 1);
    }
    if (is_signed) {
        int16_t q = (int16_t)stored;
        return ga_decode_component(&q, GA_COMPONENT_SHORT, 1);
    }
    if (bits == 8) {
        uint8_t q = (uint8_t)stored;
        return ga_decode_component(&q, GA_COMPONENT_UNSIGNED_BYTE, 1);
    }
    uint16_t q = (uint16_t)stored;
    return ga_decode_component(&q, GA_COMPONENT_UNSIGNED_SHORT, 1);
}
static float ga__opt_snorm(float x, int bits) {
    double m = (double)((1 << (bits - 1)) - 1);
    return ga__opt_decode_int(nearbyint(fmax(-1.0, fmin(1.0, (double)x)) * m), bits, 1);
}
static float ga__opt_unorm(float x, int bits) {
    double m = (double)((1 << bits) - 1);
    return ga__opt_decode_int(nearbyint(fmax(0.0, fmin(1.0, (double)x)) * m), bits, 0);
}

/* Rotation to snorm: of the 16 lattice points around the value (each component rounded down or up),
 * the one whose direction is closest to the value's; loaders and the runtime normalize, so the
 * direction is what is seen, and it is often much closer than the nearest point's. */
static void ga__opt_snorm_rotation(float* v, int bits) {
    double m = (double)((1 << (bits - 1)) - 1);
    double x[4], lo[4], len = 0;
    for (int i = 0; i < 4; i++) {
        x[i] = fmax(-1.0, fmin(1.0, (double)v[i])) * m;
        lo[i] = floor(x[i]);
        len += x[i] * x[i];
    }
    if (!(len > 0)) return;
    /* the nearest point, unless another one is closer in direction and as near to unit length as
     * validators require (0.00769 in length) */
    double best = -INFINITY, pick[4];
    for (int i = 0; i < 4; i++) pick[i] = nearbyint(x[i]);
    for (int mask = 0; mask < 16; mask++) {
        double c[4], dot = 0, n2 = 0;
        for (int i = 0; i < 4; i++) {
            c[i] = fmax(-m, fmin(m, lo[i] + ((mask >> i) & 1)));
            dot += c[i] * x[i];
            n2 += c[i] * c[i];
        }
        if (!(n2 > 0) || fabs(sqrt(n2) / m - 1) > 0.005) continue;
        double cosine = dot / sqrt(n2);
        if (cosine > best) {
            best = cosine;
            memcpy(pick, c, sizeof pick);
        }
    }
    for (int i = 0; i < 4; i++) v[i] = ga__opt_decode_int(pick[i], bits, 1);
}

#if GA_WITH_MESHOPT
/* One encode + decode of a meshopt filter. */
static void ga__opt_filter_round(const ga__opt_track* t, float* v, uint32_t components) {
    if (t->filter == GA__OPT_FILTER_QUATERNION) {
        int16_t q[4];
        meshopt_encodeFilterQuat(q, 1, sizeof q, t->bits, v);
        meshopt_decodeFilterQuat(q, 1, sizeof q);
        for (int i = 0; i < 4; i++) v[i] = ga_decode_component(&q[i], GA_COMPONENT_SHORT, 1);
        return;
    }
    uint32_t e[64];
    for (uint32_t i = 0; i < components; i += 64) {
        uint32_t n = components - i < 64 ? components - i : 64;
        /* Weights: one shared exponent per scalar (stride 4), vectors per element (stride 12). */
        size_t stride = t->path == GA_PATH_WEIGHTS ? 4 : (size_t)n * 4;
        size_t count = t->path == GA_PATH_WEIGHTS ? n : 1;
        meshopt_encodeFilterExp(e, count, stride, t->bits, v + i);
        meshopt_decodeFilterExp(e, count, stride);
        memcpy(v + i, e, (size_t)n * 4);
    }
}
#endif

/* Quantizes one value (components floats) in place for the encoding of `t`. */
static void ga__opt_quantize(const ga__opt_track* t, float* v, uint32_t components) {
#if GA_WITH_MESHOPT
    if (t->filter != GA__OPT_FILTER_NONE) {
        /* The writer encodes the decoded values again: round until that gives them back (a decoded
         * value can fall into another exponent or largest component, and the filters are not
         * idempotent at few bits). */
        float before[64];
        for (int round = 0; round < 8 && components <= 64; round++) {
            memcpy(before, v, components * sizeof(float));
            ga__opt_filter_round(t, v, components);
            if (round > 0 && memcmp(before, v, components * sizeof(float)) == 0) break;
        }
        if (components > 64) ga__opt_filter_round(t, v, components);
        return;
    }
#endif
    if (!t->normalized) return;
    if (t->path == GA_PATH_ROTATION && t->interpolation != GA_INTERPOLATION_CUBICSPLINE && components == 4 &&
        (t->component_type == GA_COMPONENT_BYTE || t->component_type == GA_COMPONENT_SHORT)) {
        ga__opt_snorm_rotation(v, t->component_type == GA_COMPONENT_BYTE ? 8 : 16);
        return;
    }
    for (uint32_t i = 0; i < components; i++) {
        switch (t->component_type) {
        case GA_COMPONENT_BYTE: v[i] = ga__opt_snorm(v[i], 8); break;
        case GA_COMPONENT_SHORT: v[i] = ga__opt_snorm(v[i], 16); break;
        case GA_COMPONENT_UNSIGNED_BYTE: v[i] = ga__opt_unorm(v[i], 8); break;
        case GA_COMPONENT_UNSIGNED_SHORT: v[i] = ga__opt_unorm(v[i], 16); break;
        default: break;
        }
    }
}

/* Largest quantization error of the encoding over the reference values of track `r`. */
static double ga__opt_quant_error(const ga__opt_ctx* c, uint32_t r, const ga__opt_track* t) {
    const ga_raw_track* rt = &c->raw->tracks[r];
    uint32_t comp = rt->components;
    float buf[256];
    double ref[256];
    double worst = 0;
    if (comp > 256) return INFINITY;
    /* at the values that become keys: the input's keys (every sample time of a CUBICSPLINE range) */
    bool cubic = rt->interpolation == GA_INTERPOLATION_CUBICSPLINE;
    uint32_t first = ga__opt_find(c->eval, c->eval_count, rt->times[0]);
    uint32_t last = ga__opt_find(c->eval, c->eval_count, rt->times[rt->key_count - 1]);
    uint32_t n = cubic ? last - first + 1 : rt->key_count;
    for (uint32_t k = 0; k < n; k++) {
        uint32_t e = cubic ? first + k : ga__opt_find(c->eval, c->eval_count, rt->times[k]);
        const float* v = c->ref[r] + (size_t)e * comp;
        memcpy(buf, v, comp * sizeof(float));
        for (uint32_t i = 0; i < comp; i++) ref[i] = v[i];
        ga__opt_quantize(t, buf, comp);
        worst = fmax(worst, ga__opt_distance(rt->path, comp, ref, buf));
        if (rt->path == GA_PATH_ROTATION && t->filter == GA__OPT_FILTER_EXPONENTIAL) {
            /* fixed point without renormalization: stay as near to unit length as validators require */
            double length = sqrt((double)buf[0] * buf[0] + (double)buf[1] * buf[1] + (double)buf[2] * buf[2] +
                                 (double)buf[3] * buf[3]);
            if (!(fabs(length - 1) <= 0.005)) return INFINITY;
        }
    }
    return worst;
}

/* Quantization error of the stored CUBICSPLINE keys (values and tangents) of `rt`: the largest
 * component change, doubled for rotations (about the angle it turns a unit quaternion by). */
static double ga__opt_cubic_quant_error(const ga_raw_track* rt, const ga__opt_track* t) {
    size_t n = (size_t)rt->key_count * 3 * rt->components;
    double worst = 0;
    for (size_t i = 0; i < n; i++) {
        float v = rt->values[i];
        ga__opt_quantize(t, &v, 1);
        worst = fmax(worst, fabs((double)v - (double)rt->values[i]));
    }
    return rt->path == GA_PATH_ROTATION ? 2 * worst : worst;
}

/* Picks the smallest encoding whose error is within `limit`. */
static void ga__opt_choose_encoding(const ga__opt_ctx* c, uint32_t r, double limit, ga__opt_track* t) {
    const ga_raw_track* rt = &c->raw->tracks[r];
    t->component_type = GA_COMPONENT_FLOAT;
    t->normalized = 0;
    t->filter = GA__OPT_FILTER_NONE;
    t->bits = 0;
    bool cubic = t->interpolation == GA_INTERPOLATION_CUBICSPLINE;
    if (c->original[r] && !(limit > 0)) return;
    /* CUBICSPLINE keys are quantized only as the input's keys (values and tangents), without filters */
    if (cubic && (!c->original[r] || c->params->meshopt)) return;
#if GA_WITH_MESHOPT
    /* meshopt rotations whose QUATERNION-filtered keys would flip sign between neighbours take the
     * EXPONENTIAL filter, which keeps the sign */
    if (c->params->meshopt) {
        ga__opt_track trial = *t;
        if (rt->path == GA_PATH_ROTATION && !c->no_quat_filter[r]) {
            trial.filter = GA__OPT_FILTER_QUATERNION;
            trial.component_type = GA_COMPONENT_SHORT;
            trial.normalized = 1;
            for (int bits = 4; bits <= 16; bits++) {
                trial.bits = bits;
                if (ga__opt_quant_error(c, r, &trial) <= limit) {
                    *t = trial;
                    return;
                }
            }
            return;
        }
        trial.filter = GA__OPT_FILTER_EXPONENTIAL;
        for (int bits = 6; bits <= 24; bits += 2) {
            trial.bits = bits;
            if (ga__opt_quant_error(c, r, &trial) <= limit) {
                *t = trial;
                return;
            }
        }
        return;
    }
#endif
    double lo = INFINITY, hi = -INFINITY;
    size_t range_count = cubic ? (size_t)rt->key_count * 3 * rt->components : (size_t)c->eval_count * rt->components;
    const float* range = cubic ? rt->values : c->ref[r];
    for (size_t i = 0; i < range_count; i++) {
        lo = fmin(lo, range[i]);
        hi = fmax(hi, range[i]);
    }
    if (cubic && (lo < -1 || hi > 1)) return;
    uint32_t types[2];
    if (rt->path == GA_PATH_ROTATION || (rt->path == GA_PATH_WEIGHTS && lo < 0 && lo >= -1 && hi <= 1)) {
        types[0] = GA_COMPONENT_BYTE;
        types[1] = GA_COMPONENT_SHORT;
    } else if (rt->path == GA_PATH_WEIGHTS && lo >= 0 && hi <= 1) {
        types[0] = GA_COMPONENT_UNSIGNED_BYTE;
        types[1] = GA_COMPONENT_UNSIGNED_SHORT;
    } else {
        return;
    }
    for (int i = 0; i < 2; i++) {
        ga__opt_track trial = *t;
        trial.component_type = types[i];
        trial.normalized = 1;
        if ((cubic ? ga__opt_cubic_quant_error(rt, &trial) : ga__opt_quant_error(c, r, &trial)) <= limit) {
            *t = trial;
            return;
        }
    }
}

/* ---- one track ---------------------------------------------------------------------------------- */

static double ga__opt_track_tolerance(const ga__opt_ctx* c, uint32_t r, uint32_t tracks_at_slot) {
    const ga_raw_track* rt = &c->raw->tracks[r];
    int32_t slot = ga_rig_node_slot(c->rig, (uint32_t)rt->node);
    if (slot < 0) return 0;
    double f = c->factor[slot] * c->params->tighten * c->track_scale[r];
    if (rt->path == GA_PATH_WEIGHTS) return f * c->params->max_error;
    double b = c->budget[slot] * f / (double)(tracks_at_slot ? tracks_at_slot : 1);
    switch (rt->path) {
    case GA_PATH_TRANSLATION: return b / c->parent_scale[slot];
    case GA_PATH_ROTATION: return b / c->lever[slot];
    default: return b / c->lever[slot] * fmax(c->value_scale[r], 1e-6);
    }
}

/* The QUATERNION filter stores each key with its largest component positive, which picks the sign:
 * false when that puts two neighbouring keys in opposite hemispheres (an engine with a naive slerp
 * or nlerp would take the long way between them). */
static bool ga__opt_signs_continuous(const ga__opt_track* t) {
    if (t->filter != GA__OPT_FILTER_QUATERNION || t->interpolation == GA_INTERPOLATION_CUBICSPLINE) return true;
    for (uint32_t k = 1; k < t->key_count; k++) {
        const float *p = t->values + 4 * (size_t)(k - 1), *q = p + 4;
        if ((double)p[0] * q[0] + (double)p[1] * q[1] + (double)p[2] * q[2] + (double)p[3] * q[3] < 0) return false;
    }
    return true;
}

/* Builds output track `t` of raw track `r` under tolerance `tol`. Returns false on out of memory;
 * sets *dropped when the track equals the rest value. */
static bool ga__opt_reduce_track(ga__opt_ctx* c, uint32_t r, double tol, ga__opt_track* t, bool* dropped) {
    const ga_raw_track* rt = &c->raw->tracks[r];
    uint32_t comp = rt->components;
    *dropped = false;
    memset(t, 0, sizeof *t);
    t->channel = rt->channel;
    t->node = rt->node;
    t->path = rt->path;
    t->components = comp;
    t->interpolation = rt->interpolation;
    size_t value_floats = (size_t)rt->key_count * comp * (rt->interpolation == GA_INTERPOLATION_CUBICSPLINE ? 3u : 1u);
    if (c->original[r]) {
        t->key_count = rt->key_count;
        t->times = (float*)ga__alloc_array(&c->allocator, rt->key_count, sizeof(float));
        t->values = (float*)ga__alloc_array(&c->allocator, value_floats, sizeof(float));
        if (!t->times || !t->values) return false;
        memcpy(t->times, rt->times, rt->key_count * sizeof(float));
        memcpy(t->values, rt->values, value_floats * sizeof(float));
        /* exact keys stay float unless the squeeze found that quantizing them holds the bound */
        ga__opt_choose_encoding(c, r, c->quant_boost[r] > 1 ? GA__OPT_QUANT_SHARE * tol * c->quant_boost[r] : 0, t);
        if (rt->interpolation == GA_INTERPOLATION_CUBICSPLINE) ga__opt_quantize(t, t->values, (uint32_t)value_floats);
        else if (t->normalized || t->filter != GA__OPT_FILTER_NONE)
            for (uint32_t k = 0; k < rt->key_count; k++) {
                float* v = t->values + (size_t)k * comp;
                if (rt->path == GA_PATH_ROTATION && !c->raw_norm[r]) {
                    double n =
                        sqrt((double)v[0] * v[0] + (double)v[1] * v[1] + (double)v[2] * v[2] + (double)v[3] * v[3]);
                    if (n > 0)
                        for (int i = 0; i < 4; i++) v[i] = (float)(v[i] / n);
                }
                ga__opt_quantize(t, v, comp);
            }
        if (!ga__opt_signs_continuous(t)) {
            c->no_quat_filter[r] = 1;
            ga__free(&c->allocator, t->times);
            ga__free(&c->allocator, t->values);
            return ga__opt_reduce_track(c, r, tol, t, dropped);
        }
        /* exact keys too: each in the hemisphere of the previous one (the same rotation, and the
         * path a spec slerp takes) */
        if (rt->path == GA_PATH_ROTATION && rt->interpolation != GA_INTERPOLATION_CUBICSPLINE &&
            t->filter != GA__OPT_FILTER_QUATERNION)
            for (uint32_t k = 1; k < rt->key_count; k++) {
                float* q = t->values + 4 * (size_t)k;
                const float* p = q - 4;
                if ((double)p[0] * q[0] + (double)p[1] * q[1] + (double)p[2] * q[2] + (double)p[3] * q[3] < 0)
                    for (int i = 0; i < 4; i++) q[i] = -q[i] + 0.0f;
            }
        return true;
    }
    /* Candidate keys: indices into eval. LINEAR / STEP: the key times; CUBICSPLINE: every eval time
     * of its range (it may become LINEAR); resampled (LINEAR, CUBICSPLINE): the grid times of its
     * range and its ends. */
    uint32_t first = ga__opt_find(c->eval, c->eval_count, rt->times[0]);
    uint32_t last = ga__opt_find(c->eval, c->eval_count, rt->times[rt->key_count - 1]);
    bool cubic = rt->interpolation == GA_INTERPOLATION_CUBICSPLINE;
    bool resampled = c->grid > 0 && rt->interpolation != GA_INTERPOLATION_STEP;
    uint32_t cand_count = cubic || resampled ? last - first + 1 : rt->key_count;
    uint32_t* cand = (uint32_t*)ga__alloc_array(&c->allocator, cand_count, sizeof(uint32_t));
    uint32_t* kept = (uint32_t*)ga__alloc_array(&c->allocator, cand_count + 1, sizeof(uint32_t));
    float* qv = (float*)ga__alloc_array(&c->allocator, (size_t)c->eval_count * comp, sizeof(float));
    double* tmp = (double*)ga__alloc_array(&c->allocator, comp, sizeof(double));
    bool ok = cand && kept && qv && tmp;
    if (!ok) goto done;
    if (resampled) {
        uint32_t n = 0;
        for (uint32_t e = first; e <= last; e++)
            if (e == first || e == last || c->on_grid[e]) cand[n++] = e;
        cand_count = n;
    } else {
        for (uint32_t k = 0; k < cand_count; k++)
            cand[k] = cubic ? first + k : ga__opt_find(c->eval, c->eval_count, rt->times[k]);
    }

    t->interpolation = cubic ? GA_INTERPOLATION_LINEAR : rt->interpolation;
    ga__opt_choose_encoding(c, r, GA__OPT_QUANT_SHARE * tol * c->quant_boost[r], t);
    /* quantized reference values at every eval time (flipped to the hemisphere of the previous one) */
    memcpy(qv, c->ref[r], (size_t)c->eval_count * comp * sizeof(float));
    for (uint32_t e = 0; e < c->eval_count; e++) {
        float* v = qv + (size_t)e * comp;
        if (rt->path == GA_PATH_ROTATION) {
            double n = sqrt((double)v[0] * v[0] + (double)v[1] * v[1] + (double)v[2] * v[2] + (double)v[3] * v[3]);
            for (int i = 0; i < 4; i++) v[i] = (float)(v[i] / n);
        }
        ga__opt_quantize(t, v, comp);
    }
    if (c->raw_norm[r] && !cubic &&
        !resampled) /* the input's keys as they are (near unit length): the runtime interpolates those */
        for (uint32_t k = 0; k < cand_count; k++) {
            float* v = qv + (size_t)cand[k] * comp;
            memcpy(v, rt->values + (size_t)k * comp, comp * sizeof(float));
            ga__opt_quantize(t, v, comp);
        }
    const float* ref = c->ref[r];

    /* constant track: one key; dropped when the rest value matches */
    double worst_const = 0, worst_rest = 0;
    const float* rest = c->rest + c->rest_offset[r];
    for (uint32_t e = first; e <= last; e++) {
        for (uint32_t i = 0; i < comp; i++) tmp[i] = ref[(size_t)e * comp + i];
        worst_const = fmax(worst_const, ga__opt_distance(rt->path, comp, tmp, qv + (size_t)first * comp));
        worst_rest = fmax(worst_rest, ga__opt_distance(rt->path, comp, tmp, rest));
    }
    uint32_t kept_count = 0;
    if (worst_rest <= tol && !c->keep_track[r]) {
        *dropped = true;
        goto done;
    }
    if (worst_const <= tol) {
        kept[kept_count++] = cand[0];
    } else if (c->keep_times[r] && (!cubic || resampled)) {
        for (uint32_t k = 0; k < cand_count; k++) kept[kept_count++] = cand[k];
    } else if (t->interpolation == GA_INTERPOLATION_STEP) {
        kept[kept_count++] = cand[0];
        for (uint32_t k = 1; k < cand_count; k++) {
            for (uint32_t i = 0; i < comp; i++) tmp[i] = ref[(size_t)cand[k] * comp + i];
            if (ga__opt_distance(rt->path, comp, tmp, qv + (size_t)kept[kept_count - 1] * comp) > tol)
                kept[kept_count++] = cand[k];
        }
    } else {
        uint32_t i = 0;
        kept[kept_count++] = cand[0];
        while (i + 1 < cand_count) {
            uint32_t best = i + 1;
            for (uint32_t j = i + 2; j < cand_count && j - i <= GA__OPT_MAX_SPAN; j++) {
                uint32_t a = cand[i], b = cand[j];
                double span = (double)c->eval[b] - (double)c->eval[a];
                bool fits = true;
                for (uint32_t e = a + 1; e < b && fits; e++) {
                    ga__opt_interpolate(rt->path, comp, qv + (size_t)a * comp, qv + (size_t)b * comp,
                                        ((double)c->eval[e] - (double)c->eval[a]) / span, tmp);
                    fits = ga__opt_distance(rt->path, comp, tmp, ref + (size_t)e * comp) <= tol;
                }
                if (!fits) break;
                best = j;
            }
            kept[kept_count++] = cand[best];
            i = best;
        }
    }
    /* CUBICSPLINE stays cubic when that is smaller */
    if (cubic) {
        uint64_t linear_bytes = (uint64_t)kept_count * (4 + comp * 4);
        uint64_t cubic_bytes = (uint64_t)rt->key_count * (4 + 3 * comp * 4);
        if (cubic_bytes <= linear_bytes) {
            c->original[r] = 1;
            ok = ga__opt_reduce_track(c, r, tol, t, dropped);
            goto done;
        }
    }
    t->key_count = kept_count;
    t->times = (float*)ga__alloc_array(&c->allocator, kept_count, sizeof(float));
    t->values = (float*)ga__alloc_array(&c->allocator, (size_t)kept_count * comp, sizeof(float));
    if (!t->times || !t->values) {
        ok = false;
        goto done;
    }
    for (uint32_t k = 0; k < kept_count; k++) {
        t->times[k] = c->eval[kept[k]];
        memcpy(t->values + (size_t)k * comp, qv + (size_t)kept[k] * comp, comp * sizeof(float));
        if (rt->path == GA_PATH_ROTATION && k > 0 && t->filter != GA__OPT_FILTER_QUATERNION) {
            float* q = t->values + (size_t)k * comp;
            const float* p = q - comp;
            double dot = (double)p[0] * q[0] + (double)p[1] * q[1] + (double)p[2] * q[2] + (double)p[3] * q[3];
            bool flip = dot < 0;
            if (dot == 0) {
                /* keys exactly 180 degrees apart: no shortest path, the stored signs pick the way;
                 * take the one the input takes at the middle of the segment */
                uint32_t mid = (kept[k - 1] + kept[k]) / 2;
                double u = ((double)c->eval[mid] - (double)c->eval[kept[k - 1]]) /
                           ((double)c->eval[kept[k]] - (double)c->eval[kept[k - 1]]);
                float neg[4] = {-q[0], -q[1], -q[2], -q[3]};
                double as_is[4], negated[4];
                ga__opt_interpolate(rt->path, 4, p, q, u, as_is);
                ga__opt_interpolate(rt->path, 4, p, neg, u, negated);
                const float* want = ref + (size_t)mid * comp;
                flip = ga__opt_distance(rt->path, 4, negated, want) < ga__opt_distance(rt->path, 4, as_is, want);
            }
            if (flip)
                for (int i = 0; i < 4; i++) q[i] = -q[i] + 0.0f;
        }
    }
    if (!ga__opt_signs_continuous(t)) {
        c->no_quat_filter[r] = 1;
        ga__free(&c->allocator, t->times);
        ga__free(&c->allocator, t->values);
        ok = ga__opt_reduce_track(c, r, tol, t, dropped);
    }
done:
    ga__free(&c->allocator, cand);
    ga__free(&c->allocator, kept);
    ga__free(&c->allocator, qv);
    ga__free(&c->allocator, tmp);
    return ok;
}

/* ---- memo: the squeeze rebuilds the clip for every move, most tracks under unchanged settings ---- */

typedef struct ga__opt_memo {
    bool valid, dropped;
    double tol, quant_boost;
    uint8_t original, keep_times, keep_track, raw_norm, no_quat_filter;
    ga__opt_track track;
} ga__opt_memo;

static bool ga__opt_copy_track(const ga_allocator* al, const ga__opt_track* from, ga__opt_track* to) {
    size_t floats =
        (size_t)from->key_count * from->components * (from->interpolation == GA_INTERPOLATION_CUBICSPLINE ? 3u : 1u);
    *to = *from;
    to->times = (float*)ga__alloc_array(al, (size_t)from->key_count + 1, sizeof(float));
    to->values = (float*)ga__alloc_array(al, floats + 1, sizeof(float));
    if (!to->times || !to->values) {
        ga__free(al, to->times);
        ga__free(al, to->values);
        to->times = to->values = NULL;
        return false;
    }
    if (from->key_count) memcpy(to->times, from->times, from->key_count * sizeof(float));
    if (floats) memcpy(to->values, from->values, floats * sizeof(float));
    return true;
}

static void ga__opt_memo_key(const ga__opt_ctx* c, uint32_t r, double tol, ga__opt_memo* key) {
    key->tol = tol;
    key->quant_boost = c->quant_boost[r];
    key->original = c->original[r];
    key->keep_times = c->keep_times[r];
    key->keep_track = c->keep_track[r];
    key->raw_norm = c->raw_norm[r];
    key->no_quat_filter = c->no_quat_filter[r];
}

static bool ga__opt_memo_hit(const ga__opt_memo* m, const ga__opt_memo* key) {
    return m->valid && m->tol == key->tol && m->quant_boost == key->quant_boost && m->original == key->original &&
           m->keep_times == key->keep_times && m->keep_track == key->keep_track && m->raw_norm == key->raw_norm &&
           m->no_quat_filter == key->no_quat_filter;
}

/* ga__opt_reduce_track through the memo. The key is taken after the reduction too: the flags a
 * reduction sets (CUBICSPLINE kept, the QUATERNION filter refused) lead to the same result again. */
static bool ga__opt_reduce_cached(ga__opt_ctx* c, uint32_t r, double tol, ga__opt_track* t, bool* dropped) {
    ga__opt_memo* m = &c->memo[r];
    ga__opt_memo key;
    ga__opt_memo_key(c, r, tol, &key);
    if (ga__opt_memo_hit(m, &key)) {
        *dropped = m->dropped;
        if (m->dropped) {
            memset(t, 0, sizeof *t);
            return true;
        }
        return ga__opt_copy_track(&c->allocator, &m->track, t);
    }
    if (!ga__opt_reduce_track(c, r, tol, t, dropped)) return false;
    ga__free(&c->allocator, m->track.times);
    ga__free(&c->allocator, m->track.values);
    memset(m, 0, sizeof *m);
    ga__opt_memo_key(c, r, tol, m);
    m->dropped = *dropped;
    m->valid = *dropped || ga__opt_copy_track(&c->allocator, t, &m->track);
    return true;
}

/* ---- world-space error ------------------------------------------------------------------------- */

static double ga__opt_point_error(const double* wa, const double* wb, double shell) {
    double worst = 0;
    for (int k = -1; k < 3; k++) {
        double d2 = 0;
        for (int i = 0; i < 3; i++) {
            double pa = wa[12 + i] + (k >= 0 ? shell * wa[4 * k + i] : 0);
            double pb = wb[12 + i] + (k >= 0 ? shell * wb[4 * k + i] : 0);
            d2 += (pa - pb) * (pa - pb);
        }
        worst = fmax(worst, sqrt(d2));
    }
    return worst;
}

/* Per slot (node_error, may be NULL) and overall errors of clip b against clip a (same rig layout). */
static ga_result ga__opt_compare(const ga_allocator* al, const ga_rig* rig_a, const ga_clip* a, const ga_rig* rig_b,
                                 const ga_clip* b, const float* times, uint32_t time_count, double shell,
                                 double* node_error, double* out_position, double* out_weights) {
    uint32_t n = ga_rig_node_count(rig_a);
    ga_pose pa, pb;
    ga_result r = ga_pose_create(rig_a, al, &pa);
    if (r != GA_SUCCESS) return r;
    r = ga_pose_create(rig_b, al, &pb);
    double* wa = (double*)ga__alloc_array(al, (size_t)n * 16 + 1, sizeof(double));
    double* wb = (double*)ga__alloc_array(al, (size_t)n * 16 + 1, sizeof(double));
    if (r == GA_SUCCESS && (!wa || !wb)) r = GA_ERROR_OUT_OF_MEMORY;
    double position = 0, weights = 0;
    uint32_t weight_floats = ga_rig_total_weights(rig_a);
    if (weight_floats != ga_rig_total_weights(rig_b)) weight_floats = 0;
    for (uint32_t k = 0; r == GA_SUCCESS && k < time_count; k++) {
        ga_sample(a, times[k], NULL, &pa);
        ga_sample(b, times[k], NULL, &pb);
        ga_pose_world_f64(rig_a, &pa, wa);
        ga_pose_world_f64(rig_b, &pb, wb);
        for (uint32_t s = 0; s < n; s++) {
            double e = ga__opt_point_error(wa + 16 * (size_t)s, wb + 16 * (size_t)s, shell);
            if (node_error && e > node_error[s]) node_error[s] = e;
            position = fmax(position, e);
        }
        for (uint32_t w = 0; w < weight_floats; w++)
            weights = fmax(weights, fabs((double)pa.weights[w] - pb.weights[w]));
    }
    ga__free(al, wa);
    ga__free(al, wb);
    ga_pose_destroy(al, &pa);
    ga_pose_destroy(al, &pb);
    *out_position = position;
    *out_weights = weights;
    return r;
}

ga_result ga__optimize_measure(const ga_document* a, uint32_t animation_a, const ga_document* b, uint32_t animation_b,
                               double shell, const ga_allocator* allocator, double* out_position, double* out_weights) {
    ga_runtime_options ro;
    memset(&ro, 0, sizeof ro);
    ro.allocator = *allocator;
    ga_rig *rig_a = NULL, *rig_b = NULL;
    ga_raw_clip *raw_a = NULL, *raw_b = NULL;
    ga_clip *clip_a = NULL, *clip_b = NULL;
    float* times = NULL;
    uint32_t count = 0;
    ga_result r = ga_rig_create(a, &ro, &rig_a);
    if (r == GA_SUCCESS) r = ga_rig_create(b, &ro, &rig_b);
    if (r == GA_SUCCESS) r = ga_raw_clip_create(a, animation_a, &ro, &raw_a);
    if (r == GA_SUCCESS) r = ga_raw_clip_create(b, animation_b, &ro, &raw_b);
    if (r == GA_SUCCESS) r = ga_clip_create_from_raw(rig_a, raw_a, &ro, &clip_a);
    if (r == GA_SUCCESS) r = ga_clip_create_from_raw(rig_b, raw_b, &ro, &clip_b);
    if (r == GA_SUCCESS && ga_rig_node_count(rig_a) != ga_rig_node_count(rig_b)) r = GA_ERROR_INVALID_ARGUMENT;
    if (r == GA_SUCCESS) {
        times = ga__opt_times(allocator, raw_a, raw_b, 0, 0, &count);
        if (!times) r = GA_ERROR_OUT_OF_MEMORY;
    }
    if (r == GA_SUCCESS)
        r = ga__opt_compare(allocator, rig_a, clip_a, rig_b, clip_b, times, count, shell, NULL, out_position,
                            out_weights);
    ga__free(allocator, times);
    ga_clip_free(clip_a);
    ga_clip_free(clip_b);
    ga_raw_clip_free(raw_a);
    ga_raw_clip_free(raw_b);
    ga_rig_free(rig_a);
    ga_rig_free(rig_b);
    return r;
}

/* ---- the animation ----------------------------------------------------------------------------- */

uint8_t* ga__opt_meshopt_stream(const ga_allocator* al, const ga__opt_track* t, size_t* count, size_t* stride,
                                const char** filter) {
#if GA_WITH_MESHOPT
    size_t floats = (size_t)t->key_count * t->components * (t->interpolation == GA_INTERPOLATION_CUBICSPLINE ? 3u : 1u);
    size_t comp = t->path == GA_PATH_WEIGHTS ? 1 : t->components;
    *count = floats / comp;
    *filter = NULL;
    *stride = t->filter == GA__OPT_FILTER_QUATERNION ? 8 : comp * 4;
    if (t->filter == GA__OPT_FILTER_NONE && t->normalized) return NULL;
    uint8_t* data = (uint8_t*)ga__alloc_array(al, *count + 1, *stride);
    if (!data) return NULL;
    if (t->filter == GA__OPT_FILTER_QUATERNION) {
        *filter = "QUATERNION";
        meshopt_encodeFilterQuat(data, *count, 8, t->bits, t->values);
    } else if (t->filter == GA__OPT_FILTER_EXPONENTIAL) {
        *filter = "EXPONENTIAL";
        /* one exponent per element (vectors) or per scalar (weights) */
        meshopt_encodeFilterExp(data, *count, *stride, t->bits, t->values);
    } else {
        memcpy(data, t->values, floats * 4);
    }
    return data;
#else
    (void)al, (void)t, (void)count, (void)stride, (void)filter;
    return NULL;
#endif
}

#if GA_WITH_MESHOPT
/* Bytes the writer stores for one meshopt stream: the codec's output, or the plain bytes when that is
 * not smaller; 4-byte aligned. */
static double ga__opt_codec_bytes(const ga_allocator* al, const uint8_t* raw, size_t count, size_t stride) {
    size_t plain = count * stride;
    size_t bound = meshopt_encodeVertexBufferBound(count, stride);
    uint8_t* enc = (uint8_t*)ga__alloc(al, bound);
    if (!enc) return (double)plain;
    size_t n = meshopt_encodeVertexBuffer(enc, bound, raw, count, stride);
    ga__free(al, enc);
    if (n == 0 || n > plain) n = plain;
    return (double)((n + 3) / 4 * 4);
}
#endif

#if GA_WITH_MESHOPT
/* The meshopt bytes of a clip as the writer stores them: the streams of one layout (stride, filter)
 * concatenated into one view, times (each distinct array once) first. */
static double ga__opt_meshopt_cost(const ga__opt_clip* clip, const ga_allocator* al) {
    enum { GROUPS = 16 };
    size_t strides[GROUPS], sizes[GROUPS], capacity[GROUPS];
    const char* filters[GROUPS];
    uint8_t* data[GROUPS];
    uint32_t groups = 0;
    double bytes = 0;
    bool ok = true;
    for (uint32_t i = 0; ok && i < clip->track_count; i++) {
        const ga__opt_track* t = &clip->tracks[i];
        bool shared = false;
        for (uint32_t p = 0; p < i && !shared; p++)
            shared = clip->tracks[p].key_count == t->key_count &&
                     memcmp(clip->tracks[p].times, t->times, t->key_count * sizeof(float)) == 0;
        for (int pass = shared ? 1 : 0; ok && pass < 2; pass++) {
            size_t count = t->key_count, stride = 4;
            const char* filter = NULL;
            uint8_t* stream = pass ? ga__opt_meshopt_stream(al, t, &count, &stride, &filter) : (uint8_t*)t->times;
            uint32_t g = 0;
            while (g < groups && !(strides[g] == stride && filters[g] == filter)) g++;
            if (g == groups && groups < GROUPS) {
                strides[g] = stride, filters[g] = filter, sizes[g] = capacity[g] = 0, data[g] = NULL;
                groups++;
            }
            size_t more = count * stride;
            ok = stream && g < groups;
            if (ok && sizes[g] + more > capacity[g]) {
                size_t cap = (sizes[g] + more) * 2;
                uint8_t* next = (uint8_t*)ga__alloc(al, cap);
                ok = next != NULL;
                if (ok && sizes[g]) memcpy(next, data[g], sizes[g]);
                if (ok) ga__free(al, data[g]), data[g] = next, capacity[g] = cap;
            }
            if (ok) memcpy(data[g] + sizes[g], stream, more), sizes[g] += more;
            if (pass) ga__free(al, stream);
        }
    }
    for (uint32_t g = 0; g < groups; g++) {
        if (ok) bytes += ga__opt_codec_bytes(al, data[g], sizes[g] / strides[g], strides[g]);
        ga__free(al, data[g]);
    }
    return ok ? bytes : INFINITY;
}
#endif

double ga__opt_clip_cost(const ga__opt_clip* clip, int meshopt, const ga_allocator* allocator) {
#if GA_WITH_MESHOPT
    if (meshopt) return ga__opt_meshopt_cost(clip, allocator);
#else
    (void)meshopt, (void)allocator;
#endif
    double bytes = 0;
    for (uint32_t i = 0; i < clip->track_count; i++) {
        const ga__opt_track* t = &clip->tracks[i];
        /* times shared with an earlier track are stored once */
        bool shared = false;
        for (uint32_t p = 0; p < i && !shared; p++)
            shared = clip->tracks[p].key_count == t->key_count &&
                     memcmp(clip->tracks[p].times, t->times, t->key_count * sizeof(float)) == 0;
        double values =
            (double)t->key_count * t->components * (t->interpolation == GA_INTERPOLATION_CUBICSPLINE ? 3 : 1);
        bytes += values * ga_component_size((ga_component_type)t->component_type) + (shared ? 0.0 : 4.0 * t->key_count);
    }
    return bytes;
}

void ga__opt_clip_free(const ga_allocator* allocator, ga__opt_clip* clip) {
    if (!clip) return;
    for (uint32_t i = 0; clip->tracks && i < clip->track_count; i++) {
        ga__free(allocator, clip->tracks[i].times);
        ga__free(allocator, clip->tracks[i].values);
    }
    ga__free(allocator, clip->tracks);
    memset(clip, 0, sizeof *clip);
}

/* Reference values and world-space facts of the input clip. */
static ga_result ga__opt_prepare(ga__opt_ctx* c) {
    const ga_allocator* al = &c->allocator;
    uint32_t n = c->slots, tracks = c->raw->track_count;
    /* resampling: the grid's times become sample times (and candidate keys); a grid far denser
     * than any clip needs is not tried */
    double hz = c->params->resample;
    double grid = hz > 0 ? floor((double)c->raw->duration * hz) + 1 : 0;
    if (grid > (double)(1u << 20)) grid = 0;
    c->grid = (uint32_t)grid;
    c->eval = ga__opt_times(al, c->raw, NULL, c->grid, hz, &c->eval_count);
    c->on_grid = (uint8_t*)ga__calloc_array(al, (size_t)c->eval_count + 1, 1);
    if (!c->eval || !c->on_grid) return GA_ERROR_OUT_OF_MEMORY;
    for (uint32_t k = 0; k < c->grid; k++)
        c->on_grid[ga__opt_find(c->eval, c->eval_count, ga__opt_grid_time(k, hz))] = 1;
    c->ref = (float**)ga__calloc_array(al, tracks + 1, sizeof(float*));
    c->lever = (double*)ga__calloc_array(al, n + 1, sizeof(double));
    c->parent_scale = (double*)ga__calloc_array(al, n + 1, sizeof(double));
    c->value_scale = (double*)ga__calloc_array(al, tracks + 1, sizeof(double));
    c->budget = (double*)ga__calloc_array(al, n + 1, sizeof(double));
    c->factor = (double*)ga__calloc_array(al, n + 1, sizeof(double));
    c->original = (uint8_t*)ga__calloc_array(al, tracks + 1, 1);
    c->keep_times = (uint8_t*)ga__calloc_array(al, tracks + 1, 1);
    c->keep_track = (uint8_t*)ga__calloc_array(al, tracks + 1, 1);
    c->time_group = (uint32_t*)ga__calloc_array(al, tracks + 1, sizeof(uint32_t));
    c->rest_offset = (uint32_t*)ga__calloc_array(al, tracks + 1, sizeof(uint32_t));
    c->quant_boost = (double*)ga__calloc_array(al, tracks + 1, sizeof(double));
    c->track_scale = (double*)ga__calloc_array(al, tracks + 1, sizeof(double));
    c->raw_norm = (uint8_t*)ga__calloc_array(al, tracks + 1, 1);
    c->no_quat_filter = (uint8_t*)ga__calloc_array(al, tracks + 1, 1);
    c->memo = (ga__opt_memo*)ga__calloc_array(al, tracks + 1, sizeof(ga__opt_memo));
    if (!c->no_quat_filter || !c->memo) return GA_ERROR_OUT_OF_MEMORY;
    c->step = (double*)ga__calloc_array(al, 2 * (size_t)tracks + 1, sizeof(double));
    if (!c->quant_boost || !c->track_scale || !c->raw_norm || !c->step) return GA_ERROR_OUT_OF_MEMORY;
    for (uint32_t r = 0; r < tracks; r++) c->step[2 * r] = 4.0, c->step[2 * r + 1] = 2.0;
    for (uint32_t r = 0; r < tracks; r++) c->quant_boost[r] = c->track_scale[r] = 1.0;
    if (!c->eval || !c->ref || !c->lever || !c->parent_scale || !c->value_scale || !c->budget || !c->factor ||
        !c->original || !c->rest_offset || !c->keep_times || !c->time_group || !c->keep_track)
        return GA_ERROR_OUT_OF_MEMORY;
    uint64_t samples;
    if (!ga__mul_u64(c->eval_count, (uint64_t)n * 16 + 1, &samples) || samples > ((uint64_t)1 << 27))
        return GA_ERROR_LIMIT_EXCEEDED;
    uint32_t rest_floats = 0;
    for (uint32_t r = 0; r < tracks; r++) {
        c->rest_offset[r] = rest_floats;
        rest_floats += c->raw->tracks[r].components;
        c->ref[r] = (float*)ga__alloc_array(al, (size_t)c->eval_count * c->raw->tracks[r].components, sizeof(float));
        if (!c->ref[r]) return GA_ERROR_OUT_OF_MEMORY;
    }
    for (uint32_t r = 0; r < tracks; r++)
        for (uint32_t q = 0; q < tracks; q++) {
            const ga_raw_track *a = &c->raw->tracks[r], *b = &c->raw->tracks[q];
            if (a->key_count == b->key_count && memcmp(a->times, b->times, a->key_count * sizeof(float)) == 0)
                c->time_group[r]++;
        }
    c->rest = (float*)ga__alloc_array(al, rest_floats + 1, sizeof(float));
    double* world = (double*)ga__alloc_array(al, (size_t)samples, sizeof(double));
    ga_pose pose;
    ga_result res = ga_pose_create(c->rig, al, &pose);
    if (res == GA_SUCCESS && (!world || !c->rest)) res = GA_ERROR_OUT_OF_MEMORY;
    if (res != GA_SUCCESS) {
        ga__free(al, world);
        if (res != GA_ERROR_OUT_OF_MEMORY || pose.translations) ga_pose_destroy(al, &pose);
        return res;
    }
    /* where each track reads and writes the pose */
    uint32_t* offset = (uint32_t*)ga__alloc_array(al, tracks + 1, sizeof(uint32_t));
    float** bank = (float**)ga__alloc_array(al, tracks + 1, sizeof(float*));
    if (!offset || !bank) res = GA_ERROR_OUT_OF_MEMORY;
    for (uint32_t r = 0; res == GA_SUCCESS && r < tracks; r++) {
        const ga_raw_track* t = &c->raw->tracks[r];
        uint32_t slot = (uint32_t)ga_rig_node_slot(c->rig, (uint32_t)t->node);
        switch (t->path) {
        case GA_PATH_TRANSLATION: bank[r] = pose.translations, offset[r] = 3 * slot; break;
        case GA_PATH_ROTATION: bank[r] = pose.rotations, offset[r] = 4 * slot; break;
        case GA_PATH_SCALE: bank[r] = pose.scales, offset[r] = 3 * slot; break;
        default: bank[r] = pose.weights, offset[r] = ga_rig_weights_offset(c->rig, slot); break;
        }
        memcpy(c->rest + c->rest_offset[r], bank[r] + offset[r], t->components * sizeof(float));
    }
    for (uint32_t e = 0; res == GA_SUCCESS && e < c->eval_count; e++) {
        ga_sample(c->ref_clip, c->eval[e], NULL, &pose);
        ga_pose_world_f64(c->rig, &pose, world + (size_t)e * n * 16);
        for (uint32_t r = 0; r < tracks; r++) {
            uint32_t comp = c->raw->tracks[r].components;
            memcpy(c->ref[r] + (size_t)e * comp, bank[r] + offset[r], comp * sizeof(float));
            for (uint32_t i = 0; i < comp; i++)
                c->value_scale[r] = fmax(c->value_scale[r], fabs((double)bank[r][offset[r] + i]));
        }
    }
    ga__free(al, offset);
    ga__free(al, bank);
    ga_pose_destroy(al, &pose);
    if (res != GA_SUCCESS) {
        ga__free(al, world);
        return res;
    }
    /* lever arms: the farthest origin or shell point of a subtree from the subtree root's origin */
    const int32_t* parents = ga_rig_parents(c->rig);
    double shell = c->params->shell;
    for (uint32_t e = 0; e < c->eval_count; e++) {
        const double* w = world + (size_t)e * n * 16;
        for (uint32_t s = 0; s < n; s++) {
            const double* m = w + 16 * (size_t)s;
            for (int k = -1; k < 3; k++) {
                double p[3];
                for (int i = 0; i < 3; i++) p[i] = m[12 + i] + (k >= 0 ? shell * m[4 * k + i] : 0);
                for (int32_t a = (int32_t)s; a >= 0; a = parents[a]) {
                    const double* o = w + 16 * (size_t)a + 12;
                    double d = sqrt((p[0] - o[0]) * (p[0] - o[0]) + (p[1] - o[1]) * (p[1] - o[1]) +
                                    (p[2] - o[2]) * (p[2] - o[2]));
                    if (d > c->lever[a]) c->lever[a] = d;
                }
            }
            double col = 0;
            for (int k = 0; k < 3; k++)
                col = fmax(col, sqrt(m[4 * k] * m[4 * k] + m[4 * k + 1] * m[4 * k + 1] + m[4 * k + 2] * m[4 * k + 2]));
            for (uint32_t ch = 0; ch < n; ch++)
                if (parents[ch] == (int32_t)s && col > c->parent_scale[ch]) c->parent_scale[ch] = col;
        }
    }
    ga__free(al, world);
    /* budget: the bound split evenly over the animated nodes of the longest chain through a node */
    uint32_t* chain = (uint32_t*)ga__calloc_array(al, n + 1, sizeof(uint32_t));
    uint32_t* through = (uint32_t*)ga__calloc_array(al, n + 1, sizeof(uint32_t));
    uint8_t* animated = (uint8_t*)ga__calloc_array(al, n + 1, 1);
    if (!chain || !through || !animated) {
        ga__free(al, chain);
        ga__free(al, through);
        ga__free(al, animated);
        return GA_ERROR_OUT_OF_MEMORY;
    }
    for (uint32_t r = 0; r < tracks; r++)
        if (c->raw->tracks[r].path != GA_PATH_WEIGHTS)
            animated[ga_rig_node_slot(c->rig, (uint32_t)c->raw->tracks[r].node)] = 1;
    for (uint32_t s = 0; s < n; s++) chain[s] = animated[s] + (parents[s] >= 0 ? chain[parents[s]] : 0);
    for (uint32_t s = 0; s < n; s++) through[s] = chain[s];
    for (uint32_t s = n; s-- > 0;)
        if (parents[s] >= 0 && through[s] > through[parents[s]]) through[parents[s]] = through[s];
    for (uint32_t s = 0; s < n; s++) {
        /* errors along a chain rarely add up in the same direction: start optimistic (up to 8x the
         * even split, never above the bound) and let the world-space check tighten failing chains */
        c->budget[s] = c->params->max_error / (double)(through[s] ? through[s] : 1);
        c->factor[s] = through[s] < GA__OPT_OPTIMISM ? (double)(through[s] ? through[s] : 1) : GA__OPT_OPTIMISM;
        if (c->parent_scale[s] <= 0) c->parent_scale[s] = 1.0;
        if (c->lever[s] <= 0) c->lever[s] = shell;
    }
    ga__free(al, chain);
    ga__free(al, through);
    ga__free(al, animated);
    return GA_SUCCESS;
}

static void ga__opt_ctx_free(ga__opt_ctx* c) {
    const ga_allocator* al = &c->allocator;
    for (uint32_t r = 0; c->ref && c->raw && r < c->raw->track_count; r++) ga__free(al, c->ref[r]);
    ga__free(al, c->ref);
    ga__free(al, c->eval);
    ga__free(al, c->lever);
    ga__free(al, c->parent_scale);
    ga__free(al, c->value_scale);
    ga__free(al, c->budget);
    ga__free(al, c->factor);
    ga__free(al, c->original);
    ga__free(al, c->keep_times);
    ga__free(al, c->keep_track);
    ga__free(al, c->time_group);
    ga__free(al, c->rest);
    ga__free(al, c->rest_offset);
    ga__free(al, c->quant_boost);
    ga__free(al, c->track_scale);
    ga__free(al, c->raw_norm);
    ga__free(al, c->step);
    ga__free(al, c->on_grid);
    ga__free(al, c->no_quat_filter);
    for (uint32_t r = 0; c->memo && c->raw && r < c->raw->track_count; r++) {
        ga__free(al, c->memo[r].track.times);
        ga__free(al, c->memo[r].track.values);
    }
    ga__free(al, c->memo);
    ga_clip_free(c->ref_clip);
    ga_raw_clip_free(c->raw);
}

/* Builds the output tracks under the current factors; keeps the clip's end time. */
static ga_result ga__opt_build(ga__opt_ctx* c, ga__opt_clip* out) {
    const ga_raw_clip* raw = c->raw;
    ga__opt_clip_free(&c->allocator, out);
    out->tracks = (ga__opt_track*)ga__calloc_array(&c->allocator, raw->track_count + 1, sizeof(ga__opt_track));
    if (!out->tracks) return GA_ERROR_OUT_OF_MEMORY;
    uint32_t* per_slot = (uint32_t*)ga__calloc_array(&c->allocator, c->slots + 1, sizeof(uint32_t));
    if (!per_slot) return GA_ERROR_OUT_OF_MEMORY;
    for (uint32_t r = 0; r < raw->track_count; r++)
        if (raw->tracks[r].path != GA_PATH_WEIGHTS) per_slot[ga_rig_node_slot(c->rig, (uint32_t)raw->tracks[r].node)]++;
    float end = 0;
    int32_t longest = -1;
    for (uint32_t r = 0; r < raw->track_count; r++) {
        const ga_raw_track* rt = &raw->tracks[r];
        if (longest < 0 ||
            rt->times[rt->key_count - 1] > raw->tracks[longest].times[raw->tracks[longest].key_count - 1])
            longest = (int32_t)r;
        uint32_t slot = (uint32_t)ga_rig_node_slot(c->rig, (uint32_t)rt->node);
        double tol = ga__opt_track_tolerance(c, r, per_slot[slot]);
        bool dropped;
        ga__opt_track* t = &out->tracks[out->track_count];
        if (!ga__opt_reduce_cached(c, r, tol, t, &dropped)) {
            ga__free(&c->allocator, per_slot);
            return GA_ERROR_OUT_OF_MEMORY;
        }
        if (dropped) continue;
        /* fewer keys with times of their own, or every key on times shared with other tracks */
        if (!c->keep_times[r] && !c->original[r] && t->key_count > 1 && c->time_group[r] > 1 &&
            t->interpolation == rt->interpolation) {
            uint32_t value_bytes = t->components * ga_component_size((ga_component_type)t->component_type);
            double reduced = (double)t->key_count * (value_bytes + 4);
            double shared = (double)rt->key_count * (value_bytes + 4.0 / c->time_group[r]);
            if (shared < reduced) {
                c->keep_times[r] = 1;
                ga__free(&c->allocator, t->times);
                ga__free(&c->allocator, t->values);
                if (!ga__opt_reduce_cached(c, r, tol, t, &dropped)) {
                    ga__free(&c->allocator, per_slot);
                    return GA_ERROR_OUT_OF_MEMORY;
                }
                if (dropped) continue;
            }
        }
        if (t->times[t->key_count - 1] > end) end = t->times[t->key_count - 1];
        out->track_count++;
    }
    ga__free(&c->allocator, per_slot);
    /* the clip must keep its duration (and at least one channel): extend the longest input track */
    if (longest >= 0) {
        const ga_raw_track* rt = &raw->tracks[longest];
        float want = rt->times[rt->key_count - 1];
        if (end < want) {
            ga__opt_track* t = NULL;
            for (uint32_t i = 0; i < out->track_count; i++)
                if (out->tracks[i].channel == rt->channel) t = &out->tracks[i];
            if (!t) { /* it was dropped: bring it back (reduced, not dropped) */
                c->keep_track[longest] = 1;
                ga__opt_track* slot_t = &out->tracks[out->track_count];
                bool dropped;
                double tol = ga__opt_track_tolerance(c, (uint32_t)longest, 1);
                if (!ga__opt_reduce_cached(c, (uint32_t)longest, tol, slot_t, &dropped)) return GA_ERROR_OUT_OF_MEMORY;
                /* keep channel order */
                ga__opt_track moved = *slot_t;
                uint32_t at = out->track_count;
                while (at > 0 && out->tracks[at - 1].channel > moved.channel) {
                    out->tracks[at] = out->tracks[at - 1];
                    at--;
                }
                out->tracks[at] = moved;
                out->track_count++;
                t = &out->tracks[at];
            }
            if (t->key_count == 1) {
                uint32_t comp = t->components;
                float* times = (float*)ga__alloc_array(&c->allocator, 2, sizeof(float));
                float* values = (float*)ga__alloc_array(&c->allocator, 2 * (size_t)comp, sizeof(float));
                if (!times || !values) {
                    ga__free(&c->allocator, times);
                    ga__free(&c->allocator, values);
                    return GA_ERROR_OUT_OF_MEMORY;
                }
                times[0] = t->times[0];
                times[1] = want;
                memcpy(values, t->values, comp * sizeof(float));
                memcpy(values + comp, t->values, comp * sizeof(float));
                ga__free(&c->allocator, t->times);
                ga__free(&c->allocator, t->values);
                t->times = times;
                t->values = values;
                t->key_count = 2;
            }
        }
    }
    return GA_SUCCESS;
}

/* A raw clip view of the output tracks (arrays borrowed). */
static ga_raw_track* ga__opt_view(const ga_allocator* al, const ga__opt_clip* out, ga_raw_clip* view, float duration) {
    ga_raw_track* tracks = (ga_raw_track*)ga__calloc_array(al, out->track_count + 1, sizeof(ga_raw_track));
    if (!tracks) return NULL;
    for (uint32_t i = 0; i < out->track_count; i++) {
        const ga__opt_track* t = &out->tracks[i];
        tracks[i].channel = t->channel;
        tracks[i].node = t->node;
        tracks[i].path = t->path;
        tracks[i].interpolation = t->interpolation;
        tracks[i].key_count = t->key_count;
        tracks[i].components = t->components;
        tracks[i].times = t->times;
        tracks[i].values = t->values;
    }
    memset(view, 0, sizeof *view);
    view->name.data = "";
    view->duration = duration;
    view->track_count = out->track_count;
    view->tracks = tracks;
    return tracks;
}

/* Builds the output under the current settings and measures it against the input in world space
 * (per slot into node_error, which may be NULL). */
static ga_result ga__opt_check(ga__opt_ctx* c, ga__opt_clip* out, double* node_error, double* position,
                               double* weights) {
    ga_runtime_options ro;
    memset(&ro, 0, sizeof ro);
    ro.allocator = c->allocator;
    ga_result r = ga__opt_build(c, out);
    if (r != GA_SUCCESS) return r;
    ga_raw_clip view;
    ga_raw_track* view_tracks = ga__opt_view(&c->allocator, out, &view, c->raw->duration);
    ga_clip* candidate = NULL;
    float* times = NULL;
    uint32_t time_count = 0;
    *position = *weights = 0;
    if (!view_tracks) r = GA_ERROR_OUT_OF_MEMORY;
    if (r == GA_SUCCESS) r = ga_clip_create_from_raw(c->rig, &view, &ro, &candidate);
    if (r == GA_SUCCESS) {
        times = ga__opt_times(&c->allocator, c->raw, &view, 0, 0, &time_count);
        if (!times) r = GA_ERROR_OUT_OF_MEMORY;
    }
    if (node_error) memset(node_error, 0, c->slots * sizeof(double));
    if (r == GA_SUCCESS)
        r = ga__opt_compare(&c->allocator, c->rig, c->ref_clip, c->rig, candidate, times, time_count, c->params->shell,
                            node_error, position, weights);
    ga__free(&c->allocator, times);
    ga__free(&c->allocator, view_tracks);
    ga_clip_free(candidate);
    return r;
}

/* ---- the squeeze: per-track moves past the budget split, kept when the whole clip still holds the
 * bound and gets smaller ------------------------------------------------------------------------ */

typedef enum ga__opt_move {
    GA__OPT_MOVE_QUANTIZE, /* coarser values: the quantization may take 4x its share */
    GA__OPT_MOVE_LOOSEN,   /* 2x the tolerance (exact keys: reduce them) */
    GA__OPT_MOVE_TIMES,    /* toggle "every key on the input's times" (meshopt: uniform keys compress well) */
    GA__OPT_MOVE_RAW_NORM, /* rotation keys keep the input's (near unit) length: renormalizing them moves
                              the runtime's interpolation between them */
    GA__OPT_MOVE_COUNT
} ga__opt_move;

typedef struct ga__opt_squeeze {
    ga__opt_clip* best;
    double best_cost, target;
    int checks_left;
    uint8_t *original, *keep_times, *keep_track, *raw_norm; /* snapshots of the flags */
    double *quant_boost, *track_scale;
} ga__opt_squeeze;

static bool ga__opt_move_applies(const ga__opt_ctx* c, uint32_t r, int move) {
    const ga_raw_track* rt = &c->raw->tracks[r];
    switch (move) {
    case GA__OPT_MOVE_QUANTIZE:
        if (rt->interpolation == GA_INTERPOLATION_CUBICSPLINE && c->original[r]) return false;
        if (!c->params->meshopt && rt->path != GA_PATH_ROTATION && rt->path != GA_PATH_WEIGHTS) return false;
        return c->quant_boost[r] < 1e4 && c->step[2 * r] > 1.05;
    case GA__OPT_MOVE_LOOSEN: return c->original[r] || (c->track_scale[r] < 64 && c->step[2 * r + 1] > 1.05);
    case GA__OPT_MOVE_RAW_NORM:
        if (c->grid > 0 && rt->interpolation != GA_INTERPOLATION_STEP) return false;
        if (rt->path != GA_PATH_ROTATION || c->raw_norm[r] || rt->interpolation == GA_INTERPOLATION_CUBICSPLINE)
            return false;
        for (uint32_t k = 0; k < rt->key_count; k++) {
            const float* v = rt->values + 4 * (size_t)k;
            double n = sqrt((double)v[0] * v[0] + (double)v[1] * v[1] + (double)v[2] * v[2] + (double)v[3] * v[3]);
            if (!(fabs(n - 1) <= 1e-3)) return false;
        }
        return true;
    default:
        return c->params->meshopt && !c->original[r] &&
               (rt->interpolation != GA_INTERPOLATION_CUBICSPLINE || c->grid > 0);
    }
}

static void ga__opt_move_apply(ga__opt_ctx* c, uint32_t r, int move) {
    switch (move) {
    case GA__OPT_MOVE_QUANTIZE: c->quant_boost[r] *= c->step[2 * r]; break;
    case GA__OPT_MOVE_LOOSEN:
        if (c->original[r]) c->original[r] = 0;
        else c->track_scale[r] *= c->step[2 * r + 1];
        break;
    case GA__OPT_MOVE_RAW_NORM: c->raw_norm[r] = 1; break;
    default: c->keep_times[r] = (uint8_t)!c->keep_times[r]; break;
    }
}

/* Tries `move` on every track of set[0..n); on failure on each half, down to single tracks. */
static ga_result ga__opt_bisect(ga__opt_ctx* c, ga__opt_squeeze* q, const uint32_t* set, uint32_t n, int move) {
    if (n == 0 || q->checks_left <= 0) return GA_SUCCESS;
    uint32_t tracks = c->raw->track_count;
    memcpy(q->original, c->original, tracks);
    memcpy(q->keep_times, c->keep_times, tracks);
    memcpy(q->keep_track, c->keep_track, tracks);
    memcpy(q->raw_norm, c->raw_norm, tracks);
    memcpy(q->quant_boost, c->quant_boost, tracks * sizeof(double));
    memcpy(q->track_scale, c->track_scale, tracks * sizeof(double));
    for (uint32_t i = 0; i < n; i++) ga__opt_move_apply(c, set[i], move);
    q->checks_left--;
    ga__opt_clip trial;
    memset(&trial, 0, sizeof trial);
    double position = 0, weights = 0;
    ga_result r = ga__opt_check(c, &trial, NULL, &position, &weights);
    if (r != GA_SUCCESS) {
        ga__opt_clip_free(&c->allocator, &trial);
        return r;
    }
    double cost = ga__opt_clip_cost(&trial, c->params->meshopt, &c->allocator);
    /* smaller, or as small and more accurate (a move that only makes room for the next one) */
    if (position <= q->target && weights <= q->target &&
        (cost < q->best_cost || (cost == q->best_cost && position <= q->best->position))) {
        trial.passed = 1;
        trial.position = position;
        trial.channels_before = q->best->channels_before;
        trial.keys_before = q->best->keys_before;
        ga__opt_clip_free(&c->allocator, q->best);
        *q->best = trial;
        q->best_cost = cost;
        return GA_SUCCESS;
    }
    ga__opt_clip_free(&c->allocator, &trial);
    memcpy(c->original, q->original, tracks);
    memcpy(c->keep_times, q->keep_times, tracks);
    memcpy(c->keep_track, q->keep_track, tracks);
    memcpy(c->raw_norm, q->raw_norm, tracks);
    memcpy(c->quant_boost, q->quant_boost, tracks * sizeof(double));
    memcpy(c->track_scale, q->track_scale, tracks * sizeof(double));
    if (n == 1) {
        /* a single track failed: a smaller step next time */
        if (move == GA__OPT_MOVE_QUANTIZE || move == GA__OPT_MOVE_LOOSEN) {
            double* step = &c->step[2 * set[0] + (move == GA__OPT_MOVE_LOOSEN)];
            *step = sqrt(*step);
        }
        return GA_SUCCESS;
    }
    r = ga__opt_bisect(c, q, set, n / 2, move);
    if (r == GA_SUCCESS) r = ga__opt_bisect(c, q, set + n / 2, n - n / 2, move);
    return r;
}

/* The per-node budgets are a conservative split of the bound: once the clip passes, push single
 * tracks (and groups of them) further while the whole clip holds the bound, measured as the check
 * measures it. Bounded: at most GA__OPT_SQUEEZE_CHECKS builds per animation. */
static ga_result ga__opt_squeeze_clip(ga__opt_ctx* c, ga__opt_clip* out) {
    uint32_t tracks = c->raw->track_count;
    ga__opt_squeeze q;
    memset(&q, 0, sizeof q);
    q.best = out;
    q.best_cost = ga__opt_clip_cost(out, c->params->meshopt, &c->allocator);
    /* the bound itself ("at most E"): what is checked is what is written, decoded as a loader
     * decodes it, and measured in double the same way as the final check */
    q.target = c->params->max_error;
    q.checks_left = GA__OPT_SQUEEZE_CHECKS;
    const ga_allocator* al = &c->allocator;
    uint32_t* set = (uint32_t*)ga__alloc_array(al, tracks + 1, sizeof(uint32_t));
    q.original = (uint8_t*)ga__alloc(al, tracks + 1);
    q.keep_times = (uint8_t*)ga__alloc(al, tracks + 1);
    q.keep_track = (uint8_t*)ga__alloc(al, tracks + 1);
    q.raw_norm = (uint8_t*)ga__alloc(al, tracks + 1);
    q.quant_boost = (double*)ga__alloc_array(al, tracks + 1, sizeof(double));
    q.track_scale = (double*)ga__alloc_array(al, tracks + 1, sizeof(double));
    ga_result r = set && q.original && q.keep_times && q.keep_track && q.raw_norm && q.quant_boost && q.track_scale
                      ? GA_SUCCESS
                      : GA_ERROR_OUT_OF_MEMORY;
    for (int round = 0; r == GA_SUCCESS && round < 4 && q.checks_left > 0; round++) {
        for (int move = 0; r == GA_SUCCESS && move < GA__OPT_MOVE_COUNT; move++) {
            uint32_t n = 0;
            for (uint32_t t = 0; t < tracks; t++)
                if (ga__opt_move_applies(c, t, move)) set[n++] = t;
            r = ga__opt_bisect(c, &q, set, n, move);
        }
    }
    ga__free(al, set);
    ga__free(al, q.original);
    ga__free(al, q.keep_times);
    ga__free(al, q.keep_track);
    ga__free(al, q.raw_norm);
    ga__free(al, q.quant_boost);
    ga__free(al, q.track_scale);
    return r;
}

ga_result ga__optimize_animation(const ga_document* document, const ga_rig* rig, uint32_t animation,
                                 const ga__opt_params* params, ga__opt_clip* out) {
    ga__opt_ctx c;
    memset(&c, 0, sizeof c);
    memset(out, 0, sizeof *out);
    c.document = document;
    c.rig = rig;
    c.params = params;
    c.allocator = params->allocator;
    c.slots = ga_rig_node_count(rig);
    ga_runtime_options ro;
    memset(&ro, 0, sizeof ro);
    ro.allocator = params->allocator;
    ga_result r = ga_raw_clip_create(document, animation, &ro, &c.raw);
    if (r != GA_SUCCESS) return r;
    const ga_animation* anim = &document->animations[animation];
    out->channels_before = anim->channel_count;
    for (uint32_t s = 0; s < anim->sampler_count; s++) {
        int32_t input = anim->samplers[s].input;
        if (input >= 0 && (uint32_t)input < document->accessor_count)
            out->keys_before += document->accessors[input].count;
    }
    if (c.raw->track_count != anim->channel_count || c.raw->track_count == 0) {
        ga_raw_clip_free(c.raw);
        return GA_ERROR_UNSUPPORTED;
    }
    r = ga_clip_create_from_raw(rig, c.raw, &ro, &c.ref_clip);
    if (r == GA_SUCCESS && ga_clip_track_count(c.ref_clip) != c.raw->track_count) r = GA_ERROR_UNSUPPORTED;
    if (r == GA_SUCCESS) r = ga__opt_prepare(&c);
    double* node_error = (double*)ga__calloc_array(&c.allocator, c.slots + 1, sizeof(double));
    if (r == GA_SUCCESS && !node_error) r = GA_ERROR_OUT_OF_MEMORY;
    const int32_t* parents = ga_rig_parents(rig);
    double target = params->max_error * 0.98;
    for (int attempt = 0; r == GA_SUCCESS; attempt++) {
        if (attempt == GA__OPT_TRIES) memset(c.original, 1, c.raw->track_count);
        double position = 0, weights = 0;
        r = ga__opt_check(&c, out, node_error, &position, &weights);
        if (r != GA_SUCCESS) break;
        out->passed = position <= target && weights <= target;
        out->position = position;
        if (out->passed || attempt == GA__OPT_TRIES) break;
        /* tighten every chain that exceeds the bound; past half the tries, keep its keys exactly */
        for (uint32_t s = 0; s < c.slots; s++) {
            if (node_error[s] <= target && !(weights > target)) continue;
            for (int32_t a = (int32_t)s; a >= 0; a = parents[a]) c.factor[a] *= 0.5;
        }
        if (weights > target)
            for (uint32_t i = 0; i < c.raw->track_count; i++)
                if (c.raw->tracks[i].path == GA_PATH_WEIGHTS && attempt >= GA__OPT_TRIES / 2) c.original[i] = 1;
        if (attempt >= GA__OPT_TRIES / 2) {
            /* node_error becomes "on a failing chain" */
            for (uint32_t s = c.slots; s-- > 0;)
                if (node_error[s] > target)
                    for (int32_t a = parents[s]; a >= 0; a = parents[a]) node_error[a] = INFINITY;
            for (uint32_t i = 0; i < c.raw->track_count; i++) {
                int32_t s = ga_rig_node_slot(rig, (uint32_t)c.raw->tracks[i].node);
                if (s >= 0 && node_error[s] > target) c.original[i] = 1;
            }
        }
    }
    if (r == GA_SUCCESS && out->passed) r = ga__opt_squeeze_clip(&c, out);
    ga__free(&c.allocator, node_error);
    ga__opt_ctx_free(&c);
    if (r != GA_SUCCESS) ga__opt_clip_free(&params->allocator, out);
    return r;
}
