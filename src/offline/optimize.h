/* Internal interface between the optimizer's reduction (optimize_reduce.c) and its writer (optimize.c). */
#ifndef GA_OPTIMIZE_H
#define GA_OPTIMIZE_H

#include "core/internal.h"

/* Meshopt filter of one stream (EXT_meshopt_compression). */
typedef enum ga__opt_filter {
    GA__OPT_FILTER_NONE = 0,
    GA__OPT_FILTER_QUATERNION = 1,
    GA__OPT_FILTER_EXPONENTIAL = 2
} ga__opt_filter;

/* One output track: the keys as they will be stored (values already quantized and decoded again, so
 * what is checked is what is written) and how they are stored. */
typedef struct ga__opt_track {
    uint32_t channel; /* channel of the input animation */
    int32_t node;
    ga_path path;
    ga_interpolation interpolation;
    uint32_t key_count, components;
    float* times;            /* key_count */
    float* values;           /* key_count * components (x 3 for CUBICSPLINE) */
    uint32_t component_type; /* ga_component_type of the output accessor */
    int normalized;
    int filter; /* ga__opt_filter (meshopt only) */
    int bits;   /* filter bits */
} ga__opt_track;

typedef struct ga__opt_clip {
    uint32_t track_count;
    ga__opt_track* tracks; /* in channel order; dropped tracks are not here */
    uint32_t channels_before;
    uint64_t keys_before;
    int passed;      /* the world-space check passed before falling back to the input's keys */
    double position; /* its position error (m) */
} ga__opt_clip;

/* Stored bytes of the tracks: values and times (shared times once); with meshopt, the codec's output
 * of every stream as the writer stores it. */
double ga__opt_clip_cost(const ga__opt_clip* clip, int meshopt, const ga_allocator* allocator);

/* The values of track t as one meshopt stream before the codec: *count elements of *stride bytes,
 * *filter the filter name (NULL: none). NULL on out of memory or when the values have no meshopt
 * stream (normalized integers without a filter); free it with ga__free. */
uint8_t* ga__opt_meshopt_stream(const ga_allocator* al, const ga__opt_track* t, size_t* count, size_t* stride,
                                const char** filter);

typedef struct ga__opt_params {
    double max_error, shell;
    int meshopt;
    double tighten;  /* 1 on the first try; smaller to retry with tighter tolerances */
    double resample; /* Hz; > 0: candidate keys of LINEAR and CUBICSPLINE tracks on a uniform grid */
    ga_allocator allocator;
    ga_diag_sink* sink;
} ga__opt_params;

/* Reduces and quantizes animation `animation` of `document` on `rig`. GA_ERROR_UNSUPPORTED when the
 * animation has channels the raw clip does not decode (it must then be copied as it is). */
ga_result ga__optimize_animation(const ga_document* document, const ga_rig* rig, uint32_t animation,
                                 const ga__opt_params* params, ga__opt_clip* out);
void ga__opt_clip_free(const ga_allocator* allocator, ga__opt_clip* clip);

/* World-space error of animation `animation_b` of `b` against `animation_a` of `a` (same node
 * structure): max position error (origin + shell points) and max morph weight error, sampled at
 * both clips' key times, their midpoints, 0 and both durations. */
ga_result ga__optimize_measure(const ga_document* a, uint32_t animation_a, const ga_document* b, uint32_t animation_b,
                               double shell, const ga_allocator* allocator, double* out_position, double* out_weights);

#endif
