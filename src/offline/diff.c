/* gltfanim diff: the world-space distance between two animations, measured as ACL measures compression
 * error. Each side is sampled by its own rig and clip and composed in double (ga_pose_world_f64), so
 * the comparison sees what a viewer of each file sees, whatever the hierarchies, storage types or
 * key layouts are. Per matched node and time: the distance of the origins and of three virtual
 * points `shell` metres along the node's world axes (ACL's shell), the angle between the world
 * rotations, the relative error of the world axis lengths and the absolute morph weight error.
 * Every sample is kept (for plots and optimizers); statistics are max, p99 (nearest rank), mean and
 * the share of samples within the threshold. Offline code: plain scalar double arithmetic. */
#include "runtime/runtime.h"

#include <math.h>
#include <stdlib.h>

#define GA__DIFF_DEFAULT_SHELL 0.03
#define GA__DIFF_DEFAULT_THRESHOLD 0.0001
#define GA__DIFF_MAX_FPS 1e6
#define GA__DIFF_DEFAULT_MAX_SAMPLES 10000000u

enum { GA__M = GA_DIFF_MEASURE_COUNT };

typedef struct ga__diff_settings {
    ga_allocator allocator;
    double shell, threshold, fps;
    uint32_t match;
    uint64_t max_samples;
} ga__diff_settings;

/* One side of the comparison: its rig, runtime clip (NULL: rest pose), pose, cursors and world. */
typedef struct ga__diff_side {
    const ga_document* doc;
    const ga_raw_clip* raw;
    ga_rig* rig;
    ga_clip* clip;
    ga_pose pose;
    uint32_t* cursor;
    double* world;
    float duration;
} ga__diff_side;

/* A node name with its index, for sorting and searching by name. */
typedef struct ga__diff_name {
    const char* data;
    size_t length;
    uint32_t index;
} ga__diff_name;

const char* ga_diff_measure_name(ga_diff_measure measure) {
    switch (measure) {
    case GA_DIFF_POSITION: return "position";
    case GA_DIFF_ORIGIN: return "origin";
    case GA_DIFF_ROTATION: return "rotation";
    case GA_DIFF_SCALE: return "scale";
    case GA_DIFF_WEIGHTS: return "weights";
    default: return "";
    }
}

/* ---- options ----------------------------------------------------------------------------------- */

/* A length or rate option: finite and in [0, max] (0 = default), else a diagnostic. */
static bool ga__diff_check_number(ga_diag_sink* sink, const char* name, double value, double max, const char* rule) {
    if (isfinite(value) && value >= 0.0 && value <= max) return true;
    ga__report(sink, GA_SEVERITY_ERROR, "DIFF_INVALID_OPTION", "", "%s must be %s, got %g", name, rule, value);
    return false;
}

static bool ga__diff_settings_from(ga_diag_sink* sink, const ga_diff_options* options, ga__diff_settings* out) {
    ga_diff_options defaults;
    memset(&defaults, 0, sizeof defaults);
    if (!options) options = &defaults;
    if (!ga__diff_check_number(sink, "shell", options->shell, HUGE_VAL, "a finite distance > 0 (0: 0.03 m)") ||
        !ga__diff_check_number(sink, "threshold", options->threshold, HUGE_VAL,
                               "a finite distance > 0 (0: 0.0001 m)") ||
        !ga__diff_check_number(sink, "fps", options->fps, GA__DIFF_MAX_FPS, "a finite rate in [0, 1e6] (0: none)"))
        return false;
    if (options->match > GA_DIFF_MATCH_NAME) {
        ga__report(sink, GA_SEVERITY_ERROR, "DIFF_INVALID_OPTION", "",
                   "match must be GA_DIFF_MATCH_INDEX or NAME, got %u", options->match);
        return false;
    }
    if ((options->allocator.alloc == NULL) != (options->allocator.free == NULL)) {
        ga__report(sink, GA_SEVERITY_ERROR, "DIFF_INVALID_OPTION", "",
                   "allocator: set both alloc and free, or neither");
        return false;
    }
    out->allocator = ga__allocator_or_default(&options->allocator);
    out->shell = options->shell > 0.0 ? options->shell : GA__DIFF_DEFAULT_SHELL;
    out->threshold = options->threshold > 0.0 ? options->threshold : GA__DIFF_DEFAULT_THRESHOLD;
    out->fps = options->fps;
    out->match = options->match;
    out->max_samples = options->max_samples ? options->max_samples : GA__DIFF_DEFAULT_MAX_SAMPLES;
    return true;
}

/* ---- node matching ----------------------------------------------------------------------------- */

static int ga__diff_name_compare(const void* left, const void* right) {
    const ga__diff_name* a = (const ga__diff_name*)left;
    const ga__diff_name* b = (const ga__diff_name*)right;
    const size_t n = a->length < b->length ? a->length : b->length;
    const int c = n ? memcmp(a->data, b->data, n) : 0;
    if (c) return c;
    if (a->length != b->length) return a->length < b->length ? -1 : 1;
    return a->index < b->index ? -1 : (a->index > b->index ? 1 : 0);
}

static bool ga__diff_same_name(const ga__diff_name* a, const ga__diff_name* b) {
    return a->length == b->length && (a->length == 0 || memcmp(a->data, b->data, a->length) == 0);
}

/* The document's node names sorted by name (then index); NULL on allocation failure. */
static ga__diff_name* ga__diff_sorted_names(const ga_allocator* allocator, const ga_document* doc) {
    ga__diff_name* names = (ga__diff_name*)ga__alloc_array(allocator, doc->node_count, sizeof *names);
    if (!names) return NULL;
    for (uint32_t i = 0; i < doc->node_count; i++) {
        names[i].data = doc->nodes[i].name.data;
        names[i].length = doc->nodes[i].name.length;
        names[i].index = i;
    }
    if (doc->node_count > 1) qsort(names, doc->node_count, sizeof *names, ga__diff_name_compare);
    return names;
}

/* unique[node] = 1 when the node's name is non-empty and no other node has it. */
static void ga__diff_mark_unique(const ga__diff_name* names, uint32_t count, uint8_t* unique) {
    for (uint32_t i = 0; i < count; i++) {
        const bool same_before = i > 0 && ga__diff_same_name(&names[i - 1], &names[i]);
        const bool same_after = i + 1 < count && ga__diff_same_name(&names[i + 1], &names[i]);
        unique[names[i].index] = names[i].length > 0 && !same_before && !same_after;
    }
}

/* partner[i] = B's node for A's node i, or -1. Returns the result; *out_pairs counts the pairs. */
static ga_result ga__diff_match(ga_diag_sink* sink, const ga__diff_settings* s, const ga_document* a,
                                const ga_document* b, int32_t* partner, uint32_t* out_pairs) {
    *out_pairs = 0;
    if (s->match == GA_DIFF_MATCH_INDEX) {
        if (a->node_count != b->node_count) {
            ga__report(sink, GA_SEVERITY_ERROR, "DIFF_NODE_COUNT_MISMATCH", "",
                       "A has %u nodes and B %u: nodes cannot be matched by index (match them by name)", a->node_count,
                       b->node_count);
            return GA_ERROR_INVALID_ARGUMENT;
        }
        for (uint32_t i = 0; i < a->node_count; i++) partner[i] = (int32_t)i;
        *out_pairs = a->node_count;
        return GA_SUCCESS;
    }
    ga_result result = GA_ERROR_OUT_OF_MEMORY;
    ga__diff_name* names_a = ga__diff_sorted_names(&s->allocator, a);
    ga__diff_name* names_b = ga__diff_sorted_names(&s->allocator, b);
    uint8_t* unique_a = (uint8_t*)ga__calloc_array(&s->allocator, a->node_count, 1);
    uint8_t* unique_b = (uint8_t*)ga__calloc_array(&s->allocator, b->node_count, 1);
    if (names_a && names_b && unique_a && unique_b) {
        ga__diff_mark_unique(names_a, a->node_count, unique_a);
        ga__diff_mark_unique(names_b, b->node_count, unique_b);
        for (uint32_t i = 0; i < a->node_count; i++) {
            partner[i] = -1;
            if (!unique_a[i]) continue;
            /* the smallest entry of B with this name: bsearch on (name, index 0) */
            ga__diff_name key = {a->nodes[i].name.data, a->nodes[i].name.length, 0};
            uint32_t lo = 0, hi = b->node_count;
            while (lo < hi) {
                const uint32_t mid = lo + (hi - lo) / 2;
                if (ga__diff_name_compare(&names_b[mid], &key) < 0) lo = mid + 1;
                else hi = mid;
            }
            if (lo < b->node_count && ga__diff_same_name(&names_b[lo], &key) && unique_b[names_b[lo].index]) {
                partner[i] = (int32_t)names_b[lo].index;
                (*out_pairs)++;
            }
        }
        result = GA_SUCCESS;
    }
    ga__free(&s->allocator, names_a);
    ga__free(&s->allocator, names_b);
    ga__free(&s->allocator, unique_a);
    ga__free(&s->allocator, unique_b);
    return result;
}

/* ---- sides ------------------------------------------------------------------------------------- */

static void ga__diff_side_free(const ga_allocator* allocator, ga__diff_side* side) {
    ga__free(allocator, side->world);
    ga__free(allocator, side->cursor);
    ga_pose_destroy(allocator, &side->pose);
    ga_clip_free(side->clip);
    ga_rig_free(side->rig);
}

static ga_result ga__diff_side_create(const ga__diff_settings* s, const ga_runtime_options* runtime,
                                      ga__diff_side* side) {
    ga_result result = ga_rig_create(side->doc, runtime, &side->rig);
    if (result != GA_SUCCESS) return result;
    if (side->raw) {
        result = ga_clip_create_from_raw(side->rig, side->raw, runtime, &side->clip);
        if (result != GA_SUCCESS) return result;
        side->duration = ga_clip_duration(side->clip);
        const uint32_t tracks = ga_clip_track_count(side->clip);
        side->cursor = (uint32_t*)ga__calloc_array(&s->allocator, tracks ? tracks : 1, sizeof(uint32_t));
        if (!side->cursor) return GA_ERROR_OUT_OF_MEMORY;
    }
    result = ga_pose_create(side->rig, &s->allocator, &side->pose);
    if (result != GA_SUCCESS) return result;
    const uint32_t slots = ga_rig_node_count(side->rig);
    side->world = (double*)ga__alloc_array(&s->allocator, slots ? 16u * (size_t)slots : 1, sizeof(double));
    return side->world ? GA_SUCCESS : GA_ERROR_OUT_OF_MEMORY;
}

static void ga__diff_side_evaluate(ga__diff_side* side, float time) {
    if (side->clip) ga_sample(side->clip, time, side->cursor, &side->pose);
    else ga_pose_reset(side->rig, &side->pose);
    ga_pose_world_f64(side->rig, &side->pose, side->world);
}

/* ---- times ------------------------------------------------------------------------------------- */

static int ga__diff_float_compare(const void* left, const void* right) {
    const float a = *(const float*)left, b = *(const float*)right;
    return a < b ? -1 : (a > b ? 1 : 0);
}

static uint64_t ga__diff_key_count(const ga_raw_clip* raw) {
    uint64_t count = 0;
    for (uint32_t i = 0; raw && i < raw->track_count; i++) count += raw->tracks[i].key_count;
    return count;
}

/* The sorted distinct times: both clips' key times, 0, both durations, the fps grid, and then the
 * midpoint between each two successive ones. Times outside [0, the longer duration] are dropped (the
 * runtime clamps them to the ends, which are sampled anyway). Returns the result; *out_times is from
 * the allocator. */
static ga_result ga__diff_times(ga_diag_sink* sink, const ga__diff_settings* s, const ga__diff_side* a,
                                const ga__diff_side* b, float** out_times, uint32_t* out_count) {
    *out_times = NULL;
    *out_count = 0;
    const double end = a->duration > b->duration ? a->duration : b->duration;
    uint64_t grid = 0;
    if (s->fps > 0.0) {
        const double steps = floor(end * s->fps);
        if (steps >= (double)s->max_samples) {
            ga__report(sink, GA_SEVERITY_ERROR, "DIFF_TOO_MANY_SAMPLES", "",
                       "fps %g over %g s gives more than max_samples (%llu) times", s->fps, end,
                       (unsigned long long)s->max_samples);
            return GA_ERROR_LIMIT_EXCEEDED;
        }
        grid = (uint64_t)steps + 1u;
    }
    const uint64_t candidates = ga__diff_key_count(a->raw) + ga__diff_key_count(b->raw) + 3u + grid;
    /* room for the midpoints too: at most 2 * distinct - 1 */
    if (candidates > (uint64_t)UINT32_MAX / 2u) {
        ga__report(sink, GA_SEVERITY_ERROR, "DIFF_TOO_MANY_SAMPLES", "", "%llu key times are too many to compare",
                   (unsigned long long)candidates);
        return GA_ERROR_LIMIT_EXCEEDED;
    }
    float* times = (float*)ga__alloc_array(&s->allocator, 2u * (size_t)candidates, sizeof(float));
    if (!times) return GA_ERROR_OUT_OF_MEMORY;
    size_t count = 0;
    const ga__diff_side* sides[2] = {a, b};
    const float last = (float)end;
    for (int k = 0; k < 2; k++) {
        const ga_raw_clip* raw = sides[k]->raw;
        const ga_raw_track* previous = NULL;
        for (uint32_t i = 0; raw && i < raw->track_count; i++) {
            const ga_raw_track* track = &raw->tracks[i];
            /* tracks often share their key times (one input accessor): add them once */
            if (previous && previous->key_count == track->key_count &&
                memcmp(previous->times, track->times, track->key_count * sizeof(float)) == 0)
                continue;
            previous = track;
            for (uint32_t j = 0; j < track->key_count; j++) {
                const float t = track->times[j];
                if (t >= 0.0f && t <= last) times[count++] = t;
            }
        }
        times[count++] = sides[k]->duration;
    }
    times[count++] = 0.0f;
    for (uint64_t i = 0; i < grid; i++) {
        const float t = (float)((double)i / s->fps);
        if (t <= last) times[count++] = t;
    }
    qsort(times, count, sizeof(float), ga__diff_float_compare);
    size_t distinct = 0;
    for (size_t i = 0; i < count; i++)
        if (distinct == 0 || times[i] != times[distinct - 1]) times[distinct++] = times[i];
    /* spread the distinct times to the even positions from the top, then fill the midpoints */
    float* spread = times;
    for (size_t i = distinct; i-- > 0;) spread[2 * i] = times[i];
    size_t out = 0;
    for (size_t i = 0; i < distinct; i++) {
        const float t = spread[2 * i];
        if (i > 0) {
            const float previous = spread[out - 1];
            const float mid = (float)(0.5 * ((double)previous + (double)t));
            if (mid > previous && mid < t) spread[out++] = mid;
        }
        spread[out++] = t;
    }
    *out_times = times;
    *out_count = (uint32_t)out;
    return GA_SUCCESS;
}

/* ---- the measures ------------------------------------------------------------------------------ */

/* The larger of two non-NaN values (fmax is a libm call here, and NaN cannot occur: finite poses). */
static inline double ga__diff_larger(double a, double b) { return a > b ? a : b; }

static double ga__diff_dot3(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void ga__diff_cross3(const double* a, const double* b, double* out) {
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

/* The rotation of the polar decomposition of a world matrix's 3x3 (columns r[0..2], r[3..5], r[6..8]):
 * the nearest rotation, also under shear and non-uniform scale; a reflection (negative determinant) is
 * taken as -1 times a rotation. Scaled Newton iteration X <- (g X + (g X)^-T) / 2, g = |det X|^(-1/3),
 * which converges quadratically (at once for rotation x uniform scale). False when singular. */
static bool ga__diff_rotation(const double* m, double* r) {
    for (int c = 0; c < 3; c++)
        for (int k = 0; k < 3; k++) r[3 * c + k] = m[4 * c + k];
    /* the common case, rotation x (non-uniform) scale: orthogonal columns, whose normalization is the
     * polar rotation itself */
    const double l0 = ga__diff_dot3(r, r), l1 = ga__diff_dot3(r + 3, r + 3), l2 = ga__diff_dot3(r + 6, r + 6);
    const double d01 = ga__diff_dot3(r, r + 3), d02 = ga__diff_dot3(r, r + 6), d12 = ga__diff_dot3(r + 3, r + 6);
    const double tolerance = 1e-24; /* squared cosines: columns within 1e-12 rad of orthogonal */
    if (l0 > 0.0 && l1 > 0.0 && l2 > 0.0 && d01 * d01 <= tolerance * l0 * l1 && d02 * d02 <= tolerance * l0 * l2 &&
        d12 * d12 <= tolerance * l1 * l2) {
        double cross[3];
        ga__diff_cross3(r, r + 3, cross);
        const double sign = ga__diff_dot3(cross, r + 6) < 0.0 ? -1.0 : 1.0; /* a reflection: -1 x rotation */
        const double k0 = sign / sqrt(l0), k1 = sign / sqrt(l1), k2 = sign / sqrt(l2);
        for (int i = 0; i < 3; i++) {
            r[i] *= k0;
            r[3 + i] *= k1;
            r[6 + i] *= k2;
        }
        return true;
    }
    double norm = 0.0;
    for (int i = 0; i < 9; i++) norm = ga__diff_larger(norm, fabs(r[i]));
    if (!(norm > 0.0) || !isfinite(norm)) return false;
    for (int i = 0; i < 9; i++) r[i] /= norm;
    for (int iteration = 0; iteration < 64; iteration++) {
        double cof[9];
        ga__diff_cross3(r + 3, r + 6, cof);
        ga__diff_cross3(r + 6, r, cof + 3);
        ga__diff_cross3(r, r + 3, cof + 6);
        const double det = ga__diff_dot3(r, cof);
        if (!(fabs(det) > 1e-24)) return false;
        const double g = 1.0 / cbrt(fabs(det)), sign = det < 0.0 ? -1.0 : 1.0;
        double change = 0.0;
        for (int i = 0; i < 9; i++) {
            /* (gX)^-T = cof / (g det); the sign turns a reflection into a rotation */
            const double next = 0.5 * sign * (g * r[i] + cof[i] / (g * det));
            change = ga__diff_larger(change, fabs(next - r[i]));
            r[i] = next;
        }
        if (change < 1e-15) break;
    }
    return true;
}

/* Angle in degrees between two rotations (column-major 3x3): atan2(sin, cos) of Ra^T Rb, accurate for
 * small and large angles alike. */
static double ga__diff_angle(const double* ra, const double* rb) {
    double d[3][3]; /* d[i][j] = (Ra^T Rb)_ij = column i of Ra . column j of Rb */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) d[i][j] = ga__diff_dot3(ra + 3 * i, rb + 3 * j);
    const double x = d[2][1] - d[1][2], y = d[0][2] - d[2][0], z = d[1][0] - d[0][1];
    const double sine = 0.5 * sqrt(x * x + y * y + z * z), cosine = 0.5 * (d[0][0] + d[1][1] + d[2][2] - 1.0);
    return atan2(sine, cosine) * (180.0 / 3.14159265358979323846);
}

static double ga__diff_distance(const double* a, const double* b) {
    const double x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
    return sqrt(x * x + y * y + z * z);
}

/* The GA_DIFF_MEASURE_COUNT errors of one node at one time. */
static void ga__diff_measure(const ga__diff_settings* s, const ga__diff_side* a, uint32_t slot_a,
                             const ga__diff_side* b, uint32_t slot_b, double* e) {
    const double* ma = a->world + 16 * (size_t)slot_a;
    const double* mb = b->world + 16 * (size_t)slot_b;
    const double origin = ga__diff_distance(ma + 12, mb + 12);
    double position = origin, scale = 0.0;
    for (int k = 0; k < 3; k++) {
        double pa[3], pb[3];
        for (int c = 0; c < 3; c++) {
            pa[c] = ma[12 + c] + s->shell * ma[4 * k + c];
            pb[c] = mb[12 + c] + s->shell * mb[4 * k + c];
        }
        position = ga__diff_larger(position, ga__diff_distance(pa, pb));
        const double la = sqrt(ga__diff_dot3(ma + 4 * k, ma + 4 * k)), lb = sqrt(ga__diff_dot3(mb + 4 * k, mb + 4 * k));
        const double larger = ga__diff_larger(la, lb);
        if (larger > 0.0) scale = ga__diff_larger(scale, fabs(la - lb) / larger);
    }
    double ra[9], rb[9], rotation = 0.0;
    if (ga__diff_rotation(ma, ra) && ga__diff_rotation(mb, rb)) rotation = ga__diff_angle(ra, rb);
    const uint32_t na = ga_rig_weights_count(a->rig, slot_a), nb = ga_rig_weights_count(b->rig, slot_b);
    const float* wa = na ? a->pose.weights + ga_rig_weights_offset(a->rig, slot_a) : NULL;
    const float* wb = nb ? b->pose.weights + ga_rig_weights_offset(b->rig, slot_b) : NULL;
    double weights = 0.0;
    for (uint32_t i = 0; i < na || i < nb; i++) {
        const double va = i < na ? (double)wa[i] : 0.0, vb = i < nb ? (double)wb[i] : 0.0;
        weights = ga__diff_larger(weights, fabs(va - vb));
    }
    e[GA_DIFF_POSITION] = position;
    e[GA_DIFF_ORIGIN] = origin;
    e[GA_DIFF_ROTATION] = rotation;
    e[GA_DIFF_SCALE] = scale;
    e[GA_DIFF_WEIGHTS] = weights;
}

/* ---- statistics -------------------------------------------------------------------------------- */

/* The k-th smallest (0-based) of values[0..n), reordered in place: quickselect (median of three,
 * Hoare partition), which is O(n) here; after 2 log2(n) + 8 rounds without converging (adversarial
 * data) the rest is sorted instead, so the worst case stays O(n log n). */
static float ga__diff_select(float* values, size_t n, size_t k) {
    size_t lo = 0, hi = n - 1;
    int budget = 8;
    for (size_t m = n; m > 1; m >>= 1) budget += 2;
    while (lo < hi) {
        if (budget-- == 0) {
            qsort(values + lo, hi - lo + 1, sizeof(float), ga__diff_float_compare);
            return values[k];
        }
        const size_t mid = lo + (hi - lo) / 2;
        float a = values[lo], b = values[mid], c = values[hi];
        const float pivot = a < b ? (b < c ? b : (a < c ? c : a)) : (a < c ? a : (b < c ? c : b));
        size_t i = lo, j = hi;
        for (;;) {
            while (values[i] < pivot) i++;
            while (values[j] > pivot) j--;
            if (i >= j) break;
            const float swap = values[i];
            values[i] = values[j];
            values[j] = swap;
            i++;
            j--;
        }
        /* values[lo..j] <= pivot <= values[j+1..hi] */
        if (k <= j) hi = j;
        else lo = j + 1;
    }
    return values[k];
}

/* Nearest-rank 99th percentile of values[0..n) (reordered in place). */
static double ga__diff_p99(float* values, size_t n) {
    if (n == 0) return 0.0;
    const size_t rank = (99u * (uint64_t)n + 99u) / 100u; /* ceil(0.99 n), >= 1 */
    return ga__diff_select(values, n, rank - 1);
}

/* ---- the diff ---------------------------------------------------------------------------------- */

static ga_result ga__diff_run(ga_diag_sink* sink, const ga__diff_settings* s, ga__diff_side* a, ga__diff_side* b,
                              const int32_t* partner, uint32_t pairs, ga_diff_report** out_report) {
    float* times = NULL;
    uint32_t time_count = 0;
    ga_result result = ga__diff_times(sink, s, a, b, &times, &time_count);
    if (result != GA_SUCCESS) return result;
    const uint64_t samples = (uint64_t)time_count * pairs;
    if (samples > s->max_samples) {
        ga__report(sink, GA_SEVERITY_ERROR, "DIFF_TOO_MANY_SAMPLES", "",
                   "%u times x %u nodes = %llu samples exceed max_samples (%llu)", time_count, pairs,
                   (unsigned long long)samples, (unsigned long long)s->max_samples);
        ga__free(&s->allocator, times);
        return GA_ERROR_LIMIT_EXCEEDED;
    }
    ga__layout layout = {0, false};
    const uint64_t at_report = ga__layout_add(&layout, 1, sizeof(ga_diff_report));
    const uint64_t at_nodes = ga__layout_add(&layout, pairs, sizeof(ga_diff_node));
    const uint64_t at_errors = ga__layout_add(&layout, samples, GA__M * sizeof(float));
    const uint64_t at_times = ga__layout_add(&layout, time_count, sizeof(float));
    double* sums = (double*)ga__calloc_array(&s->allocator, pairs ? (size_t)pairs * GA__M : 1, sizeof(double));
    float* scratch = (float*)ga__alloc_array(&s->allocator, samples ? (size_t)samples : 1, sizeof(float));
    uint8_t* block = layout.overflow ? NULL : (uint8_t*)ga__alloc(&s->allocator, (size_t)layout.size);
    if (!sums || !scratch || !block) {
        ga__free(&s->allocator, sums);
        ga__free(&s->allocator, scratch);
        ga__free(&s->allocator, block);
        ga__free(&s->allocator, times);
        return layout.overflow ? GA_ERROR_LIMIT_EXCEEDED : GA_ERROR_OUT_OF_MEMORY;
    }
    memset(block, 0, (size_t)layout.size);
    ga_diff_report* report = (ga_diff_report*)(void*)(block + at_report);
    ga_diff_node* nodes = (ga_diff_node*)(void*)(block + at_nodes);
    float* errors = (float*)(void*)(block + at_errors);
    float* report_times = (float*)(void*)(block + at_times);
    memcpy(report_times, times, (size_t)time_count * sizeof(float));
    ga__free(&s->allocator, times);

    uint32_t pair = 0;
    for (uint32_t i = 0; i < a->doc->node_count; i++) {
        if (partner[i] < 0) continue;
        nodes[pair].node_a = (int32_t)i;
        nodes[pair].node_b = partner[i];
        for (int m = 0; m < GA__M; m++) nodes[pair].stats[m].max_node = (int32_t)i;
        pair++;
    }
    /* sample both sides once per time; every pair's errors at that time */
    for (uint32_t t = 0; t < time_count; t++) {
        ga__diff_side_evaluate(a, report_times[t]);
        ga__diff_side_evaluate(b, report_times[t]);
        for (uint32_t p = 0; p < pairs; p++) {
            const uint32_t slot_a = (uint32_t)ga_rig_node_slot(a->rig, (uint32_t)nodes[p].node_a);
            const uint32_t slot_b = (uint32_t)ga_rig_node_slot(b->rig, (uint32_t)nodes[p].node_b);
            double e[GA__M];
            ga__diff_measure(s, a, slot_a, b, slot_b, e);
            float* stored = errors + ((size_t)p * time_count + t) * GA__M;
            for (int m = 0; m < GA__M; m++) {
                stored[m] = (float)e[m];
                sums[(size_t)p * GA__M + (size_t)m] += e[m];
                ga_diff_stats* st = &nodes[p].stats[m];
                if (t == 0 || e[m] > st->max) {
                    st->max = e[m];
                    st->max_time = report_times[t];
                }
            }
            if (e[GA_DIFF_POSITION] <= s->threshold) nodes[p].under_threshold += 1.0;
        }
    }
    /* per node: mean and p99; then over everything */
    double within_all = 0.0;
    for (int m = 0; m < GA__M; m++) {
        ga_diff_stats* all = &report->stats[m];
        all->max_node = -1;
        double sum = 0.0;
        for (uint32_t p = 0; p < pairs; p++) {
            ga_diff_stats* st = &nodes[p].stats[m];
            for (uint32_t t = 0; t < time_count; t++)
                scratch[t] = errors[((size_t)p * time_count + t) * GA__M + (size_t)m];
            st->p99 = ga__diff_p99(scratch, time_count);
            st->mean = sums[(size_t)p * GA__M + (size_t)m] / (double)time_count;
            sum += sums[(size_t)p * GA__M + (size_t)m];
            if (all->max_node < 0 || st->max > all->max || (st->max == all->max && st->max_time < all->max_time)) {
                all->max = st->max;
                all->max_time = st->max_time;
                all->max_node = st->max_node;
            }
        }
        for (size_t i = 0; i < (size_t)samples; i++) scratch[i] = errors[i * GA__M + (size_t)m];
        all->p99 = ga__diff_p99(scratch, (size_t)samples);
        all->mean = samples ? sum / (double)samples : 0.0;
        if (!pairs) all->max_time = 0.0f;
    }
    for (uint32_t p = 0; p < pairs; p++) {
        within_all += nodes[p].under_threshold;
        nodes[p].under_threshold /= (double)time_count;
    }
    report->shell = s->shell;
    report->threshold = s->threshold;
    report->fps = s->fps;
    report->match = s->match;
    report->duration_a = a->duration;
    report->duration_b = b->duration;
    report->time_count = time_count;
    report->times = report_times;
    report->node_count = pairs;
    report->nodes = nodes;
    report->errors = errors;
    report->under_threshold = samples ? within_all / (double)samples : 1.0;
    report->unmatched_a = a->doc->node_count - pairs;
    report->unmatched_b = b->doc->node_count - pairs;
    report->allocator = s->allocator;
    ga__free(&s->allocator, sums);
    ga__free(&s->allocator, scratch);
    *out_report = report;
    return GA_SUCCESS;
}

ga_result ga_diff_raw_clips(const ga_document* a, const ga_raw_clip* clip_a, const ga_document* b,
                            const ga_raw_clip* clip_b, const ga_diff_options* options, ga_diff_report** out_report) {
    if (out_report) *out_report = NULL;
    ga_diag_sink sink;
    ga__sink_init(&sink, options ? options->diagnostic : NULL, options ? options->diagnostic_user : NULL, 0);
    if (!a || !b || !out_report) {
        ga__report(&sink, GA_SEVERITY_ERROR, "DIFF_INVALID_ARGUMENT", "", "a, b and out_report must not be NULL");
        return GA_ERROR_INVALID_ARGUMENT;
    }
    ga__diff_settings s;
    if (!ga__diff_settings_from(&sink, options, &s)) return GA_ERROR_INVALID_ARGUMENT;
    int32_t* partner = (int32_t*)ga__alloc_array(&s.allocator, a->node_count ? a->node_count : 1, sizeof(int32_t));
    if (!partner) return GA_ERROR_OUT_OF_MEMORY;
    uint32_t pairs = 0;
    ga_result result = ga__diff_match(&sink, &s, a, b, partner, &pairs);
    ga_runtime_options runtime;
    memset(&runtime, 0, sizeof runtime);
    runtime.allocator = s.allocator;
    runtime.diagnostic = options ? options->diagnostic : NULL;
    runtime.diagnostic_user = options ? options->diagnostic_user : NULL;
    ga__diff_side side_a, side_b;
    memset(&side_a, 0, sizeof side_a);
    memset(&side_b, 0, sizeof side_b);
    side_a.doc = a;
    side_a.raw = clip_a;
    side_b.doc = b;
    side_b.raw = clip_b;
    if (result == GA_SUCCESS) result = ga__diff_side_create(&s, &runtime, &side_a);
    if (result == GA_SUCCESS) result = ga__diff_side_create(&s, &runtime, &side_b);
    if (result == GA_SUCCESS) result = ga__diff_run(&sink, &s, &side_a, &side_b, partner, pairs, out_report);
    ga__diff_side_free(&s.allocator, &side_a);
    ga__diff_side_free(&s.allocator, &side_b);
    ga__free(&s.allocator, partner);
    return result;
}

/* Animation `index` of `doc` as a raw clip (-1: none, the rest pose). */
static ga_result ga__diff_raw_clip(ga_diag_sink* sink, const char* side, const ga_document* doc, int32_t index,
                                   const ga_diff_options* options, ga_raw_clip** out) {
    *out = NULL;
    if (index == -1) return GA_SUCCESS;
    if (index < -1 || (uint32_t)index >= doc->animation_count) {
        ga__report(sink, GA_SEVERITY_ERROR, "DIFF_INVALID_ANIMATION", "",
                   "animation %d of %s does not exist (it has %u animations; -1 is the rest pose)", index, side,
                   doc->animation_count);
        return GA_ERROR_INVALID_ARGUMENT;
    }
    ga_runtime_options runtime;
    memset(&runtime, 0, sizeof runtime);
    if (options) {
        runtime.allocator = options->allocator;
        runtime.diagnostic = options->diagnostic;
        runtime.diagnostic_user = options->diagnostic_user;
    }
    return ga_raw_clip_create(doc, (uint32_t)index, &runtime, out);
}

ga_result ga_diff(const ga_document* a, int32_t animation_a, const ga_document* b, int32_t animation_b,
                  const ga_diff_options* options, ga_diff_report** out_report) {
    if (out_report) *out_report = NULL;
    ga_diag_sink sink;
    ga__sink_init(&sink, options ? options->diagnostic : NULL, options ? options->diagnostic_user : NULL, 0);
    if (!a || !b || !out_report) {
        ga__report(&sink, GA_SEVERITY_ERROR, "DIFF_INVALID_ARGUMENT", "", "a, b and out_report must not be NULL");
        return GA_ERROR_INVALID_ARGUMENT;
    }
    ga__diff_settings s;
    if (!ga__diff_settings_from(&sink, options, &s)) return GA_ERROR_INVALID_ARGUMENT;
    ga_raw_clip *raw_a = NULL, *raw_b = NULL;
    ga_result result = ga__diff_raw_clip(&sink, "A", a, animation_a, options, &raw_a);
    if (result == GA_SUCCESS) result = ga__diff_raw_clip(&sink, "B", b, animation_b, options, &raw_b);
    if (result == GA_SUCCESS) result = ga_diff_raw_clips(a, raw_a, b, raw_b, options, out_report);
    ga_raw_clip_free(raw_a);
    ga_raw_clip_free(raw_b);
    return result;
}

float ga_diff_error(const ga_diff_report* report, uint32_t pair, uint32_t time, ga_diff_measure measure) {
    if (!report || pair >= report->node_count || time >= report->time_count || (unsigned)measure >= GA__M) return NAN;
    return report->errors[((size_t)pair * report->time_count + time) * GA__M + (size_t)measure];
}

void ga_diff_report_free(ga_diff_report* report) {
    if (!report) return;
    const ga_allocator allocator = report->allocator;
    ga__free(&allocator, report);
}
