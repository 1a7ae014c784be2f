/* Fuzz target: the whole pipeline on one input, through the public API only.
 *   ga_load_memory (JSON or GLB; data URIs, GLB BIN, external URIs served from memory by a custom
 *   read_file callback, so nothing touches the disk) -> validation -> every accessor unpacked ->
 *   ga_rig_create -> ga_clip_create for every animation -> ga_sample at hostile times with and without
 *   a cursor -> ga_pose_world -> ga_skin_joint_matrices for every skin -> free. Every pose and
 *   world matrix is also computed by each instruction-set path (scalar, SSE2, AVX-512) and must
 *   match bit for bit; sampling with a cursor must match sampling without.
 * The pipeline runs twice: validated (the default) and with skip_validation = 1, because the runtime
 * has to stay memory-safe on documents that were never validated.
 * Properties checked (abort on violation): failure leaves *out NULL; the size query of
 * ga_accessor_unpack_floats agrees with count * components and with what is written; every
 * diagnostic has a non-NULL code and message; pose buffers are written inside their bounds (ASan). */
#include "gltfanim.h"
#include "runtime/kernels/kernels.h" /* ga__simd: the instruction-set paths, compared against each other */
#include "runtime/runtime.h"

#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define FUZZ_MAX_FLOATS ((size_t)1 << 20) /* cap on one accessor's unpacked floats (4 MiB) */
#define FUZZ_MAX_POSE_BYTES ((size_t)64 << 20)
#define FUZZ_EXTERNAL_BYTES 1024u

static volatile float fuzz_sink;

static void fuzz_require(bool condition) {
    if (!condition) abort();
}

static void fuzz_fold(const float* values, size_t count) {
    float acc = 0.0f;
    for (size_t i = 0; i < count; i++) acc += values[i];
    fuzz_sink = fuzz_sink + acc;
}

/* Every diagnostic's strings must be readable NUL-terminated text. */
static void fuzz_diagnostic(void* user, const ga_diagnostic* d) {
    size_t* count = (size_t*)user;
    fuzz_require(d != NULL && d->code != NULL && d->message != NULL);
    size_t n = strlen(d->code) + strlen(d->message) + (d->pointer ? strlen(d->pointer) : 0);
    fuzz_require(d->severity >= GA_SEVERITY_ERROR && d->severity <= GA_SEVERITY_HINT);
    *count += n;
}

/* The "external file" behind any URI: 256 little-endian floats 0, 1, 2, ... (valid key times). */
static ga_result fuzz_read_file(void* user, const ga_allocator* alloc, const char* base_dir, const char* uri_path,
                                uint64_t max_size, void** data, size_t* size) {
    (void)user;
    fuzz_require(alloc != NULL && base_dir != NULL && uri_path != NULL && data != NULL && size != NULL);
    *data = NULL;
    *size = 0;
    if (max_size < FUZZ_EXTERNAL_BYTES) return GA_ERROR_LIMIT_EXCEEDED;
    uint8_t* bytes =
        alloc->alloc ? (uint8_t*)alloc->alloc(alloc->user, FUZZ_EXTERNAL_BYTES) : (uint8_t*)malloc(FUZZ_EXTERNAL_BYTES);
    if (!bytes) return GA_ERROR_OUT_OF_MEMORY;
    for (uint32_t i = 0; i < FUZZ_EXTERNAL_BYTES / 4; i++) {
        float f = (float)i;
        memcpy(bytes + 4 * i, &f, 4);
    }
    *data = bytes;
    *size = FUZZ_EXTERNAL_BYTES;
    return GA_SUCCESS;
}

static void fuzz_accessors(const ga_document* doc) {
    for (uint32_t a = 0; a < doc->accessor_count; a++) {
        size_t needed = 0;
        ga_result r = ga_accessor_unpack_floats(doc, a, NULL, &needed);
        if (r != GA_SUCCESS) continue;
        const ga_accessor* acc = &doc->accessors[a];
        fuzz_require(needed == (size_t)acc->count * ga_accessor_components(acc->type));
        if (needed == 0 || needed > FUZZ_MAX_FLOATS) continue;
        float* values = (float*)malloc(needed * sizeof(float));
        if (!values) continue;
        size_t written = needed;
        if (ga_accessor_unpack_floats(doc, a, values, &written) == GA_SUCCESS) {
            fuzz_require(written == needed);
            fuzz_fold(values, written);
        }
        /* One element through the per-element reader, and a too-small buffer. */
        float one[16];
        if (ga_accessor_read_float(doc, a, acc->count - 1, one, 16) == GA_SUCCESS)
            fuzz_fold(one, ga_accessor_components(acc->type));
        fuzz_require(ga_accessor_read_float(doc, a, acc->count, one, 16) != GA_SUCCESS);
        if (needed > 1) {
            written = needed - 1;
            fuzz_require(ga_accessor_unpack_floats(doc, a, values, &written) == GA_ERROR_BUFFER_TOO_SMALL);
        }
        free(values);
    }
}

/* Equal bits, or NaN on both sides (a NaN's payload may depend on operand order). */
static bool fuzz_same_floats(const float* a, const float* b, size_t count) {
    for (size_t i = 0; i < count; i++)
        if (memcmp(&a[i], &b[i], sizeof(float)) != 0 && !(isnan(a[i]) && isnan(b[i]))) return false;
    return true;
}

/* The written arrays of two poses (not the padding between them). */
static bool fuzz_same_pose(const ga_rig* rig, const ga_pose* a, const ga_pose* b) {
    const size_t n = ga_rig_node_count(rig), weights = ga_rig_total_weights(rig);
    return fuzz_same_floats(a->translations, b->translations, 3 * n) &&
           fuzz_same_floats(a->rotations, b->rotations, 4 * n) && fuzz_same_floats(a->scales, b->scales, 3 * n) &&
           (!weights || fuzz_same_floats(a->weights, b->weights, weights));
}

static void fuzz_pose(const ga_rig* rig, const ga_document* doc, const ga_pose* pose, float* world) {
    uint32_t nodes = ga_rig_node_count(rig);
    ga_pose_world(rig, pose, world);
    fuzz_fold(world, 16 * (size_t)nodes);
    /* every instruction-set path gives the bits of the one ga_pose_world picked */
    float* other = (float*)malloc(16 * sizeof(float) * (nodes ? nodes : 1));
    if (other) {
        for (int simd = GA__SIMD_SCALAR; simd <= (int)ga__simd_best(); simd++) {
            ga__pose_world_using(rig, pose, other, simd);
            fuzz_require(fuzz_same_floats(world, other, 16 * (size_t)nodes));
        }
        free(other);
    }
    for (uint32_t s = 0; s < ga_rig_skin_count(rig); s++) {
        uint32_t joints = ga_rig_skin_joint_count(rig, s);
        float* out = (float*)malloc(16 * sizeof(float) * (joints ? joints : 1));
        if (!out) continue;
        int32_t mesh_node = -1;
        for (uint32_t n = 0; n < doc->node_count; n++)
            if (doc->nodes[n].skin == (int32_t)s) {
                mesh_node = (int32_t)n;
                break;
            }
        if (ga_skin_joint_matrices(rig, s, world, -1, out) == GA_SUCCESS) fuzz_fold(out, 16 * (size_t)joints);
        if (mesh_node >= 0 && ga_skin_joint_matrices(rig, s, world, mesh_node, out) == GA_SUCCESS)
            fuzz_fold(out, 16 * (size_t)joints);
        fuzz_require(ga_skin_joint_matrices(rig, s, world, (int32_t)nodes, out) != GA_SUCCESS);
        free(out);
    }
    if (nodes) {
        float local[16];
        ga_pose_local_matrix(pose, nodes - 1, local);
        fuzz_fold(local, 16);
    }
}

static void fuzz_runtime(const ga_document* doc) {
    size_t notes = 0;
    ga_runtime_options options;
    memset(&options, 0, sizeof options);
    options.diagnostic = fuzz_diagnostic;
    options.diagnostic_user = &notes;
    ga_rig* rig = NULL;
    ga_result r = ga_rig_create(doc, &options, &rig);
    if (r != GA_SUCCESS) {
        fuzz_require(rig == NULL);
        return;
    }
    uint32_t nodes = ga_rig_node_count(rig);
    const int32_t* parents = ga_rig_parents(rig);
    for (uint32_t slot = 0; slot < nodes; slot++) {
        fuzz_require(parents[slot] < (int32_t)slot);
        uint32_t node = ga_rig_slot_node(rig, slot);
        fuzz_require(node < doc->node_count && ga_rig_node_slot(rig, node) == (int32_t)slot);
    }
    size_t bytes = ga_pose_bytes(rig);
    void* memory = NULL;
    float* world = NULL;
    if (bytes > FUZZ_MAX_POSE_BYTES) goto done;
    memory = bytes ? aligned_alloc(16, (bytes + 15) & ~(size_t)15) : NULL;
    world = (float*)malloc(16 * sizeof(float) * (nodes ? nodes : 1));
    if ((bytes && !memory) || !world) goto done;
    ga_pose pose;
    fuzz_require(ga_pose_init(rig, memory, bytes, &pose) == GA_SUCCESS);
    fuzz_pose(rig, doc, &pose, world);

    for (uint32_t a = 0; a < doc->animation_count; a++) {
        ga_clip* clip = NULL;
        r = ga_clip_create(doc, rig, a, &options, &clip);
        if (r != GA_SUCCESS) {
            fuzz_require(clip == NULL);
            continue;
        }
        fuzz_require(ga_clip_rig(clip) == rig);
        float duration = ga_clip_duration(clip);
        uint32_t tracks = ga_clip_track_count(clip);
        uint32_t* cursor = (uint32_t*)calloc(tracks ? tracks : 1, sizeof(uint32_t));
        const float times[] = {-1.0f,
                               0.0f,
                               duration * 0.5f,
                               duration,
                               NAN,
                               INFINITY,
                               -INFINITY,
                               duration * 0.25f,
                               nextafterf(duration, 0.0f),
                               duration * 2.0f};
        void* other_memory = bytes ? aligned_alloc(16, (bytes + 15) & ~(size_t)15) : NULL;
        ga_pose other;
        const bool compare = other_memory && ga_pose_init(rig, other_memory, bytes, &other) == GA_SUCCESS;
        for (size_t t = 0; t < sizeof times / sizeof times[0]; t++) {
            ga_sample(clip, times[t], NULL, &pose);
            fuzz_pose(rig, doc, &pose, world);
            /* every instruction-set path samples the same bits */
            for (int simd = GA__SIMD_SCALAR; compare && simd <= (int)ga__simd_best(); simd++) {
                memset(other_memory, 0xA5, bytes);
                ga__sample_using(clip, times[t], NULL, &other, simd);
                fuzz_require(fuzz_same_pose(rig, &pose, &other));
            }
            if (cursor) {
                ga_sample(clip, times[t], cursor, &pose);
                fuzz_fold(pose.translations, 3 * (size_t)nodes);
                fuzz_fold(pose.rotations, 4 * (size_t)nodes);
                fuzz_fold(pose.scales, 3 * (size_t)nodes);
                if (pose.weights) fuzz_fold(pose.weights, ga_rig_total_weights(rig));
                /* a cursor only caches the key search: same result as without */
                if (compare) {
                    ga__sample_using(clip, times[t], NULL, &other, (int)ga__simd_best());
                    fuzz_require(fuzz_same_pose(rig, &pose, &other));
                }
            }
        }
        free(other_memory);
        /* Garbage cursor contents must be tolerated too (out-of-range key hints). */
        if (cursor) {
            for (uint32_t k = 0; k < tracks; k++) cursor[k] = 0xFFFFFFF0u + k;
            ga_sample(clip, duration * 0.5f, cursor, &pose);
            fuzz_fold(pose.translations, 3 * (size_t)nodes);
        }
        free(cursor);
        ga_clip_free(clip);
    }
done:
    free(world);
    free(memory);
    ga_rig_free(rig);
    fuzz_sink = fuzz_sink + (float)notes;
}

static void fuzz_one(const uint8_t* data, size_t size, int skip_validation) {
    size_t diagnostics = 0;
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.read_file = fuzz_read_file;
    options.limits.max_buffer_bytes = (uint64_t)64 << 20;
    options.limits.max_json_bytes = (uint64_t)8 << 20;
    options.limits.max_json_depth = 64;
    options.limits.max_nodes = (uint64_t)1 << 16;
    options.limits.max_elements = (uint64_t)1 << 20;
    options.limits.max_diagnostics = 64;
    options.diagnostic = fuzz_diagnostic;
    options.diagnostic_user = &diagnostics;
    options.skip_validation = skip_validation;
    ga_document* doc = (ga_document*)(uintptr_t)1;
    ga_result r = ga_load_memory(&options, data, size, "", &doc);
    if (r != GA_SUCCESS) {
        fuzz_require(doc == NULL);
        fuzz_require(r > GA_SUCCESS && r < GA_RESULT_COUNT);
        return;
    }
    fuzz_require(doc != NULL);
    fuzz_accessors(doc);
    fuzz_runtime(doc);
    if (skip_validation) {
        /* Validating afterwards must be as safe as validating during the load. */
        size_t later = 0;
        (void)ga_validate(doc, &options.limits, fuzz_diagnostic, &later);
    }
    ga_document_free(doc);
    fuzz_sink = fuzz_sink + (float)diagnostics;
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    fuzz_one(data, size, 0);
    fuzz_one(data, size, 1);
    return 0;
}
