/* bench_load: load throughput and peak memory of ga_load_file.
 *
 *   bench_load [--runs N] [--generate DIR] [--no-linearity] [--json] [FILE...]
 *
 * For every FILE (and, with --generate, for the generated assets) it prints the median (and min) of
 * N timed loads after one warm-up, in ms and MB/s, for three configurations:
 *   default   ga_load_file with default options (parse + buffers + validation)
 *   no-valid  the same with skip_validation = 1
 *   json-only skip_validation = 1 and skip_external_buffers = 1 (JSON + document build; .gltf only)
 * MB/s counts the file bytes: the .gltf/.glb plus every external buffer file it references.
 * Peak memory is measured with a counting allocator handed in ga_load_options.allocator: the largest
 * number of bytes live at once during one default load, and that peak divided by the input bytes.
 *
 * --generate DIR writes a deterministic asset of the shape cgltf and fastgltf were measured on
 * (docs/BENCHMARKS.md): 10,000 TRS nodes in a 4-ary tree, a 1,000-joint skin with inverse bind
 * matrices, one animation of 100 channels x 10,000 keys with one input accessor each, as
 * DIR/big.gltf + DIR/big.bin and DIR/big.glb. Unless --no-linearity is given it also writes the same
 * structure at 1/4 and 1/2 size (nodes, joints and channels scaled; and, separately, keys scaled)
 * and prints CPU ms and MB/s per size: a linear loader keeps MB/s flat in the first series and the
 * cost per extra binary byte constant in the second. It also writes DIR/json_heavy.gltf (10 keys
 * per channel: almost all JSON), for the peak-memory ratio when tokens dominate.
 *
 * --json prints one JSON object on stdout instead (CPU model, kernel path, per file the timings in
 * ms and MB/s of thread CPU time, peak memory; the linearity series); the text goes to stderr. */
#include "gltfanim.h"
#include "bench_common.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

/* Human-readable output: stdout, or stderr with --json (stdout then carries only the JSON). */
static FILE* text_out;
static FILE* json_out; /* the JSON records of the files, or NULL without --json */
static int json_records = 0;
#define say(...) fprintf(text_out, __VA_ARGS__)

/* ---- timing ---------------------------------------------------------------------------------- */

static double clock_ms(clockid_t id) {
    struct timespec ts;
    clock_gettime(id, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

/* Wall time, and this thread's CPU time (user + kernel: page faults and read() copies count, time
 * spent descheduled on a busy machine does not). */
static double now_ms(void) { return clock_ms(CLOCK_MONOTONIC); }
static double cpu_ms(void) { return clock_ms(CLOCK_THREAD_CPUTIME_ID); }

static int compare_double(const void* a, const void* b) {
    double x = *(const double*)a, y = *(const double*)b;
    return (x > y) - (x < y);
}

/* ---- counting allocator ---------------------------------------------------------------------- */

typedef struct counter {
    size_t live, peak, calls;
} counter;

enum { HEADER = 16 }; /* keeps the 16-byte alignment the library requires */

static void* counting_alloc(void* user, size_t size) {
    counter* c = (counter*)user;
    if (size > SIZE_MAX - HEADER) return NULL;
    unsigned char* block = (unsigned char*)malloc(size + HEADER);
    if (!block) return NULL;
    memcpy(block, &size, sizeof size);
    c->live += size;
    c->calls++;
    if (c->live > c->peak) c->peak = c->live;
    return block + HEADER;
}

static void counting_free(void* user, void* ptr) {
    counter* c = (counter*)user;
    if (!ptr) return;
    unsigned char* block = (unsigned char*)ptr - HEADER;
    size_t size;
    memcpy(&size, block, sizeof size);
    c->live -= size;
    free(block);
}

/* ---- diagnostics ----------------------------------------------------------------------------- */

typedef struct diag_state {
    unsigned printed, errors, warnings;
} diag_state;

static void on_diagnostic(void* user, const ga_diagnostic* d) {
    diag_state* s = (diag_state*)user;
    if (d->severity == GA_SEVERITY_ERROR) s->errors++;
    else if (d->severity == GA_SEVERITY_WARNING) s->warnings++;
    if (d->severity <= GA_SEVERITY_WARNING && s->printed < 8) {
        s->printed++;
        fprintf(stderr, "  %s %s %s: %s\n", d->severity == GA_SEVERITY_ERROR ? "error" : "warning", d->code,
                d->pointer ? d->pointer : "", d->message);
    }
}

/* ---- input size ------------------------------------------------------------------------------ */

static uint64_t file_size(const char* path) {
    struct stat st;
    if (stat(path, &st) != 0 || st.st_size < 0) return 0;
    return (uint64_t)st.st_size;
}

/* File bytes of the asset: the file plus the external buffer files it references (plain relative
 * URIs; percent-escapes are not decoded here, so such a buffer falls back to its byteLength). */
static uint64_t input_bytes(const char* path, const ga_document* doc) {
    uint64_t total = file_size(path);
    const char* slash = strrchr(path, '/');
    size_t folder = slash ? (size_t)(slash - path) + 1 : 0;
    for (uint32_t i = 0; i < doc->buffer_count; i++) {
        const ga_buffer* b = &doc->buffers[i];
        if (!b->uri.length || strncmp(b->uri.data, "data:", 5) == 0) continue;
        size_t n = folder + b->uri.length + 1;
        char* joined = (char*)malloc(n);
        if (!joined) continue;
        memcpy(joined, path, folder);
        memcpy(joined + folder, b->uri.data, b->uri.length + 1);
        uint64_t size = file_size(joined);
        free(joined);
        total += size ? size : b->byte_length;
    }
    return total;
}

/* ---- one benchmark --------------------------------------------------------------------------- */

typedef struct timing {
    double median, min; /* wall ms */
    double cpu;         /* median thread CPU ms */
    int ok;
} timing;

static double median_of(double* values, int n) {
    qsort(values, (size_t)n, sizeof *values, compare_double);
    return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

static timing time_loads(const char* path, const ga_load_options* options, int runs) {
    timing t = {0, 0, 0, 0};
    double* ms = (double*)malloc(sizeof(double) * 2 * (size_t)runs);
    if (!ms) return t;
    double* cpu = ms + runs;
    for (int i = -1; i < runs; i++) { /* i = -1: warm-up */
        ga_document* doc = NULL;
        double start = now_ms(), start_cpu = cpu_ms();
        ga_result r = ga_load_file(options, path, &doc);
        double elapsed = now_ms() - start, elapsed_cpu = cpu_ms() - start_cpu;
        ga_document_free(doc);
        if (r != GA_SUCCESS) {
            free(ms);
            return t;
        }
        if (i >= 0) {
            ms[i] = elapsed;
            cpu[i] = elapsed_cpu;
        }
    }
    t.median = median_of(ms, runs);
    t.min = ms[0];
    t.cpu = median_of(cpu, runs);
    t.ok = 1;
    free(ms);
    return t;
}

static double mbps(uint64_t bytes, double ms) { return ms > 0 ? (double)bytes / 1e6 / (ms / 1e3) : 0.0; }

static void print_timing(const char* label, timing t, uint64_t bytes) {
    if (!t.ok) {
        say("  %-10s failed\n", label);
        return;
    }
    say("  %-10s %8.2f ms (min %7.2f, cpu %7.2f)  %6.0f MB/s (min %6.0f, cpu %6.0f)\n", label, t.median, t.min, t.cpu,
        mbps(bytes, t.median), mbps(bytes, t.min), mbps(bytes, t.cpu));
}

/* Returns 0 on success. Sets *out_cpu (median default-load CPU ms) and *out_bytes when not NULL. */
static int bench_file(const char* path, int runs, double* out_cpu, uint64_t* out_bytes) {
    diag_state diag = {0, 0, 0};
    counter count = {0, 0, 0};
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.allocator.alloc = counting_alloc;
    options.allocator.free = counting_free;
    options.allocator.user = &count;
    options.diagnostic = on_diagnostic;
    options.diagnostic_user = &diag;
    ga_document* doc = NULL;
    ga_result r = ga_load_file(&options, path, &doc);
    if (r != GA_SUCCESS) {
        say("%s: load failed: %s\n", path, ga_result_string(r));
        return 1;
    }
    uint64_t bytes = input_bytes(path, doc);
    size_t document_bytes = count.live;
    int is_glb = doc->is_glb;
    say("%s: %llu bytes (JSON %llu, binary %llu), %u nodes, %u accessors, %u animations, %u warnings\n", path,
        (unsigned long long)bytes, (unsigned long long)doc->json_bytes, (unsigned long long)doc->binary_bytes,
        doc->node_count, doc->accessor_count, doc->animation_count, diag.warnings);
    ga_document_free(doc);
    if (count.live != 0) say("  LEAK: %zu bytes still live after ga_document_free\n", count.live);
    say("  peak     %9.2f MB live (%.2fx input; document after load %.2f MB; %zu allocator calls)\n",
        (double)count.peak / 1e6, bytes ? (double)count.peak / (double)bytes : 0.0, (double)document_bytes / 1e6,
        count.calls);

    ga_load_options plain;
    memset(&plain, 0, sizeof plain);
    timing full = time_loads(path, &plain, runs);
    plain.skip_validation = 1;
    timing novalid = time_loads(path, &plain, runs);
    print_timing("default", full, bytes);
    print_timing("no-valid", novalid, bytes);
    if (!is_glb) {
        plain.skip_external_buffers = 1;
        timing json = time_loads(path, &plain, runs);
        uint64_t text = file_size(path);
        if (!json.ok) say("  %-10s failed\n", "json-only");
        else
            say("  %-10s %8.2f ms (min %7.2f, cpu %7.2f)  %6.0f MB/s (min %6.0f, cpu %6.0f) of JSON\n", "json-only",
                json.median, json.min, json.cpu, mbps(text, json.median), mbps(text, json.min), mbps(text, json.cpu));
    }
    if (json_out) {
        fprintf(json_out, "%s\n    {\"file\":", json_records++ ? "," : "");
        bench_json_string(json_out, path);
        fprintf(json_out, ",\"bytes\":%llu,\"peak_bytes\":%zu,\"allocator_calls\":%zu", (unsigned long long)bytes,
                count.peak, count.calls);
        const struct {
            const char* name;
            timing t;
        } configs[2] = {{"default", full}, {"no_validation", novalid}};
        for (int i = 0; i < 2; i++) {
            fprintf(json_out, ",\"%s\":", configs[i].name);
            if (!configs[i].t.ok) fprintf(json_out, "null");
            else
                fprintf(json_out, "{\"median_ms\":%.4f,\"min_ms\":%.4f,\"cpu_ms\":%.4f,\"mb_per_s_cpu\":%.1f}",
                        configs[i].t.median, configs[i].t.min, configs[i].t.cpu, mbps(bytes, configs[i].t.cpu));
        }
        fprintf(json_out, "}");
    }
    /* Linearity uses CPU time: wall time on a shared machine mostly measures the neighbours. */
    if (out_cpu) *out_cpu = full.ok ? full.cpu : 0.0;
    if (out_bytes) *out_bytes = bytes;
    return full.ok && novalid.ok ? 0 : 1;
}

/* ---- the generator --------------------------------------------------------------------------- */

typedef struct rng {
    uint64_t state;
} rng;

/* splitmix64: deterministic on every platform. */
static uint64_t rng_next(rng* r) {
    uint64_t z = (r->state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* Uniform in [lo, hi), exactly representable (24 random bits). */
static float rng_float(rng* r, float lo, float hi) {
    float u = (float)(rng_next(r) >> 40) * (1.0f / 16777216.0f);
    return lo + (hi - lo) * u;
}

static void random_quaternion(rng* r, float q[4]) {
    double x, y, z, w, n;
    do {
        x = rng_float(r, -1, 1);
        y = rng_float(r, -1, 1);
        z = rng_float(r, -1, 1);
        w = rng_float(r, -1, 1);
        n = sqrt(x * x + y * y + z * z + w * w);
    } while (n < 0.1 || n > 1.0);
    q[0] = (float)(x / n);
    q[1] = (float)(y / n);
    q[2] = (float)(z / n);
    q[3] = (float)(w / n);
}

typedef struct bytes_out {
    unsigned char* data;
    size_t size, capacity;
} bytes_out;

static int put(bytes_out* b, const void* data, size_t n) {
    if (b->size + n > b->capacity) {
        size_t capacity = b->capacity ? b->capacity : 1 << 16;
        while (capacity < b->size + n) capacity *= 2;
        unsigned char* grown = (unsigned char*)realloc(b->data, capacity);
        if (!grown) return 0;
        b->data = grown;
        b->capacity = capacity;
    }
    memcpy(b->data + b->size, data, n);
    b->size += n;
    return 1;
}

static int put_floats(bytes_out* b, const float* f, size_t n) { return put(b, f, n * sizeof(float)); }

typedef struct shape {
    uint32_t nodes, joints, channels, keys;
} shape;

/* One accessor in its own bufferView (same index for both). */
typedef struct view_rec {
    size_t offset, length;
    uint32_t count;
    const char* type;
    int has_minmax;
    float min, max;
} view_rec;

/* Channel kinds in blocks of channels / 5: rotation LINEAR, translation LINEAR, scale STEP,
 * rotation CUBICSPLINE, translation CUBICSPLINE. */
static void channel_kind(uint32_t c, uint32_t channels, const char** path, const char** interpolation,
                         uint32_t* components, int* cubic) {
    uint32_t block = c / (channels / 5);
    static const char* const paths[5] = {"rotation", "translation", "scale", "rotation", "translation"};
    static const char* const interp[5] = {"LINEAR", "LINEAR", "STEP", "CUBICSPLINE", "CUBICSPLINE"};
    if (block > 4) block = 4;
    *path = paths[block];
    *interpolation = interp[block];
    *components = block == 0 || block == 3 ? 4u : 3u;
    *cubic = block >= 3;
}

/* Writes the JSON (with or without a buffer uri) to `f`. */
static void write_json(FILE* f, const shape* s, const view_rec* views, uint32_t view_count, size_t bin_size,
                       const char* bin_uri, const float* node_trs) {
    fprintf(f, "{\"asset\":{\"version\":\"2.0\",\"generator\":\"gltfanim bench_load\"},\"scene\":0,");
    fprintf(f, "\"scenes\":[{\"nodes\":[0]}],\n\"nodes\":[\n");
    for (uint32_t i = 0; i < s->nodes; i++) {
        const float* t = node_trs + (size_t)i * 10;
        fprintf(f,
                "{\"name\":\"node_%u\",\"translation\":[%.9g,%.9g,%.9g],\"rotation\":[%.9g,%.9g,%.9g,%.9g],"
                "\"scale\":[%.9g,%.9g,%.9g]",
                i, (double)t[0], (double)t[1], (double)t[2], (double)t[3], (double)t[4], (double)t[5], (double)t[6],
                (double)t[7], (double)t[8], (double)t[9]);
        uint32_t first = 4 * i + 1;
        if (first < s->nodes) {
            fprintf(f, ",\"children\":[");
            for (uint32_t k = first; k < first + 4 && k < s->nodes; k++) fprintf(f, "%s%u", k == first ? "" : ",", k);
            fprintf(f, "]");
        }
        fprintf(f, "}%s\n", i + 1 < s->nodes ? "," : "");
    }
    fprintf(f, "],\n\"skins\":[{\"name\":\"skin\",\"inverseBindMatrices\":0,\"skeleton\":0,\"joints\":[");
    for (uint32_t j = 0; j < s->joints; j++) fprintf(f, "%s%u", j ? "," : "", j);
    fprintf(f, "]}],\n\"animations\":[{\"name\":\"anim\",\"channels\":[\n");
    for (uint32_t c = 0; c < s->channels; c++) {
        const char *path, *interpolation;
        uint32_t components;
        int cubic;
        channel_kind(c, s->channels, &path, &interpolation, &components, &cubic);
        /* Distinct targets spread over the tree. */
        uint32_t node = (uint32_t)(((uint64_t)c * s->nodes) / s->channels);
        fprintf(f, "{\"sampler\":%u,\"target\":{\"node\":%u,\"path\":\"%s\"}}%s\n", c, node, path,
                c + 1 < s->channels ? "," : "");
    }
    fprintf(f, "],\"samplers\":[\n");
    for (uint32_t c = 0; c < s->channels; c++) {
        const char *path, *interpolation;
        uint32_t components;
        int cubic;
        channel_kind(c, s->channels, &path, &interpolation, &components, &cubic);
        fprintf(f, "{\"input\":%u,\"output\":%u,\"interpolation\":\"%s\"}%s\n", 1 + 2 * c, 2 + 2 * c, interpolation,
                c + 1 < s->channels ? "," : "");
    }
    fprintf(f, "]}],\n\"accessors\":[\n");
    for (uint32_t v = 0; v < view_count; v++) {
        const view_rec* r = &views[v];
        fprintf(f, "{\"bufferView\":%u,\"componentType\":5126,\"count\":%u,\"type\":\"%s\"", v, r->count, r->type);
        if (r->has_minmax) fprintf(f, ",\"min\":[%.9g],\"max\":[%.9g]", (double)r->min, (double)r->max);
        fprintf(f, "}%s\n", v + 1 < view_count ? "," : "");
    }
    fprintf(f, "],\n\"bufferViews\":[\n");
    for (uint32_t v = 0; v < view_count; v++)
        fprintf(f, "{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":%zu}%s\n", views[v].offset, views[v].length,
                v + 1 < view_count ? "," : "");
    fprintf(f, "],\n\"buffers\":[{");
    if (bin_uri) fprintf(f, "\"uri\":\"%s\",", bin_uri);
    fprintf(f, "\"byteLength\":%zu}]\n}\n", bin_size);
}

static int write_file(const char* path, const void* a, size_t an, const void* b, size_t bn) {
    FILE* f = fopen(path, "wb");
    if (!f) {
        fprintf(stderr, "cannot write %s: %s\n", path, strerror(errno));
        return 0;
    }
    int ok = fwrite(a, 1, an, f) == an && (bn == 0 || fwrite(b, 1, bn, f) == bn);
    ok = fclose(f) == 0 && ok;
    if (!ok) fprintf(stderr, "cannot write %s\n", path);
    return ok;
}

static void put_u32le(unsigned char* out, uint32_t v) {
    out[0] = (unsigned char)v;
    out[1] = (unsigned char)(v >> 8);
    out[2] = (unsigned char)(v >> 16);
    out[3] = (unsigned char)(v >> 24);
}

/* Writes DIR/<stem>.gltf + DIR/<stem>.bin and, when with_glb, DIR/<stem>.glb. Returns 1 on success. */
static int generate(const char* dir, const char* stem, const shape* s, int with_glb) {
    rng r = {42};
    bytes_out bin = {NULL, 0, 0};
    uint32_t view_count = 1 + 2 * s->channels;
    view_rec* views = (view_rec*)calloc(view_count, sizeof *views);
    float* node_trs = (float*)malloc(sizeof(float) * 10 * (size_t)s->nodes);
    size_t max_values = (size_t)s->keys * 3 * 4;
    float* values =
        (float*)malloc(sizeof(float) * (max_values > 16 * (size_t)s->joints ? max_values : 16 * (size_t)s->joints));
    int ok = views && node_trs && values;

    for (uint32_t i = 0; ok && i < s->nodes; i++) {
        float* t = node_trs + (size_t)i * 10;
        for (int k = 0; k < 3; k++) t[k] = rng_float(&r, -1, 1);
        random_quaternion(&r, t + 3);
        for (int k = 0; k < 3; k++) t[7 + k] = rng_float(&r, 0.5f, 1.5f);
    }
    /* Inverse bind matrices: pure translations (affine, bottom row 0 0 0 1). */
    for (uint32_t j = 0; ok && j < s->joints; j++) {
        float* m = values + (size_t)j * 16;
        memset(m, 0, 16 * sizeof(float));
        m[0] = m[5] = m[10] = m[15] = 1;
        m[12] = -node_trs[(size_t)j * 10 + 0];
        m[13] = -node_trs[(size_t)j * 10 + 1];
        m[14] = -node_trs[(size_t)j * 10 + 2];
    }
    if (ok) {
        views[0] = (view_rec){0, (size_t)s->joints * 64, s->joints, "MAT4", 0, 0, 0};
        ok = put_floats(&bin, values, (size_t)s->joints * 16);
    }
    for (uint32_t c = 0; ok && c < s->channels; c++) {
        const char *path, *interpolation;
        uint32_t components;
        int cubic;
        channel_kind(c, s->channels, &path, &interpolation, &components, &cubic);
        /* Input: strictly increasing times at 30 fps, shifted per channel. */
        float* times = values;
        for (uint32_t k = 0; k < s->keys; k++) times[k] = (float)((double)(k + c) / 30.0);
        view_rec* in = &views[1 + 2 * c];
        *in = (view_rec){bin.size, (size_t)s->keys * 4, s->keys, "SCALAR", 1, times[0], times[s->keys - 1]};
        ok = put_floats(&bin, times, s->keys);
        /* Output: per key one element, or in-tangent, value, out-tangent for CUBICSPLINE. */
        uint32_t per_key = cubic ? 3u : 1u;
        size_t n = 0;
        for (uint32_t k = 0; k < s->keys; k++) {
            for (uint32_t e = 0; e < per_key; e++) {
                float* o = values + n;
                int is_value = !cubic || e == 1;
                if (components == 4 && is_value) random_quaternion(&r, o);
                else if (components == 4)
                    for (int q = 0; q < 4; q++) o[q] = rng_float(&r, -0.1f, 0.1f);
                else if (!is_value)
                    for (int q = 0; q < 3; q++) o[q] = rng_float(&r, -0.1f, 0.1f);
                else if (strcmp(path, "scale") == 0)
                    for (int q = 0; q < 3; q++) o[q] = rng_float(&r, 0.5f, 1.5f);
                else
                    for (int q = 0; q < 3; q++) o[q] = rng_float(&r, -2, 2);
                n += components;
            }
        }
        view_rec* out = &views[2 + 2 * c];
        *out = (view_rec){bin.size, n * 4, s->keys * per_key, components == 4 ? "VEC4" : "VEC3", 0, 0, 0};
        ok = ok && put_floats(&bin, values, n);
    }

    size_t path_size = strlen(dir) + strlen(stem) + 8;
    char* path = (char*)malloc(path_size);
    char* bin_name = (char*)malloc(strlen(stem) + 5);
    char* json = NULL;
    size_t json_size = 0;
    ok = ok && path && bin_name;
    if (ok) {
        snprintf(bin_name, strlen(stem) + 5, "%s.bin", stem);
        /* .gltf + .bin */
        FILE* f = open_memstream(&json, &json_size);
        ok = f != NULL;
        if (ok) {
            write_json(f, s, views, view_count, bin.size, bin_name, node_trs);
            ok = fclose(f) == 0;
        }
        snprintf(path, path_size, "%s/%s.gltf", dir, stem);
        ok = ok && write_file(path, json, json_size, NULL, 0);
        snprintf(path, path_size, "%s/%s.bin", dir, stem);
        ok = ok && write_file(path, bin.data, bin.size, NULL, 0);
        free(json);
        json = NULL;
    }
    if (ok && with_glb) {
        FILE* f = open_memstream(&json, &json_size);
        ok = f != NULL;
        if (ok) {
            write_json(f, s, views, view_count, bin.size, NULL, node_trs);
            while (ok && json_size % 4) ok = fputc(' ', f) != EOF && fflush(f) == 0;
            ok = fclose(f) == 0 && ok;
        }
        /* The BIN payload is float data: its size is already a multiple of 4. */
        size_t total = 12 + 8 + json_size + 8 + bin.size;
        unsigned char header[20];
        put_u32le(header, 0x46546C67u); /* "glTF" */
        put_u32le(header + 4, 2);
        put_u32le(header + 8, (uint32_t)total);
        put_u32le(header + 12, (uint32_t)json_size);
        put_u32le(header + 16, 0x4E4F534Au); /* "JSON" */
        unsigned char bin_header[8];
        put_u32le(bin_header, (uint32_t)bin.size);
        put_u32le(bin_header + 4, 0x004E4942u); /* "BIN\0" */
        snprintf(path, path_size, "%s/%s.glb", dir, stem);
        FILE* g = ok ? fopen(path, "wb") : NULL;
        ok = g != NULL;
        if (ok) {
            ok = fwrite(header, 1, 20, g) == 20 && fwrite(json, 1, json_size, g) == json_size &&
                 fwrite(bin_header, 1, 8, g) == 8 && fwrite(bin.data, 1, bin.size, g) == bin.size;
            ok = fclose(g) == 0 && ok;
        }
        free(json);
    }
    free(path);
    free(bin_name);
    free(values);
    free(node_trs);
    free(views);
    free(bin.data);
    if (!ok) fprintf(stderr, "generating %s/%s failed\n", dir, stem);
    return ok;
}

/* ---- main ------------------------------------------------------------------------------------ */

static char* join(const char* dir, const char* name) {
    size_t n = strlen(dir) + strlen(name) + 2;
    char* p = (char*)malloc(n);
    if (p) snprintf(p, n, "%s/%s", dir, name);
    return p;
}

/* The linearity series. big_cpu / big_bytes: the default load of DIR/big.gltf, already measured
 * (the x1 point of both series). Also a JSON-dominated asset (10 keys per channel) for the peak
 * memory ratio when the token array, not the binary data, dominates. */
static int run_linearity(const char* dir, int runs, double big_cpu, uint64_t big_bytes) {
    static const struct {
        const char* stem;
        shape s;
    } series[] = {
        {"lin_s25", {2500, 250, 25, 10000}},   {"lin_s50", {5000, 500, 50, 10000}},
        {"big", {10000, 1000, 100, 10000}},    {"lin_k25", {10000, 1000, 100, 2500}},
        {"lin_k50", {10000, 1000, 100, 5000}}, {"json_heavy", {10000, 1000, 100, 10}},
    };
    int failed = 0;
    double cpu[6] = {0};
    uint64_t bytes[6] = {0};
    cpu[2] = big_cpu;
    bytes[2] = big_bytes;
    for (size_t i = 0; i < 6; i++) {
        if (i == 2) continue;
        if (!generate(dir, series[i].stem, &series[i].s, 0)) return 1;
        char name[32];
        snprintf(name, sizeof name, "%s.gltf", series[i].stem);
        char* path = join(dir, name);
        if (!path) return 1;
        failed |= bench_file(path, runs, &cpu[i], &bytes[i]);
        free(path);
    }
    say("\nlinearity (default load, median thread CPU time):\n");
    say("  structure (nodes, joints, channels) x1/4 x1/2 x1: %7.2f %7.2f %7.2f ms = %6.0f %6.0f %6.0f MB/s"
        " (flat = linear)\n",
        cpu[0], cpu[1], cpu[2], mbps(bytes[0], cpu[0]), mbps(bytes[1], cpu[1]), mbps(bytes[2], cpu[2]));
    /* The JSON stays the same size here: the cost of the extra binary bytes is the slope. */
    say("  keys per channel                    x1/4 x1/2 x1: %7.2f %7.2f %7.2f ms; extra bytes cost"
        " %6.0f and %6.0f MB/s (equal = linear)\n",
        cpu[3], cpu[4], cpu[2], mbps(bytes[4] - bytes[3], cpu[4] - cpu[3]), mbps(bytes[2] - bytes[4], cpu[2] - cpu[4]));
    if (json_out) {
        fprintf(json_out,
                "%s\n    {\"linearity_cpu_ms\":{\"structure_quarter\":%.4f,\"structure_half\":%.4f,"
                "\"full\":%.4f,\"keys_quarter\":%.4f,\"keys_half\":%.4f}}",
                json_records++ ? "," : "", cpu[0], cpu[1], cpu[2], cpu[3], cpu[4]);
    }
    return failed;
}

int main(int argc, char** argv) {
    int runs = 9, linearity = 1, failed = 0, json = 0;
    text_out = stdout;
    const char* generate_dir = NULL;
    int first_file = argc;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--runs") == 0 && i + 1 < argc) {
            runs = atoi(argv[++i]);
            if (runs < 1) runs = 1;
        } else if (strcmp(argv[i], "--generate") == 0 && i + 1 < argc) {
            generate_dir = argv[++i];
        } else if (strcmp(argv[i], "--no-linearity") == 0) {
            linearity = 0;
        } else if (strcmp(argv[i], "--json") == 0) {
            json = 1;
        } else if (argv[i][0] == '-' && argv[i][1] != 0) {
            fprintf(stderr, "usage: %s [--runs N] [--generate DIR] [--no-linearity] [--json] [FILE...]\n", argv[0]);
            return 2;
        } else {
            first_file = i;
            break;
        }
    }
    if (!generate_dir && first_file == argc) {
        fprintf(stderr, "usage: %s [--runs N] [--generate DIR] [--no-linearity] [--json] [FILE...]\n", argv[0]);
        return 2;
    }
    char cpu[256];
    bench_cpu_model(cpu, sizeof cpu);
    const char* kernel_path = bench_kernel_path_name(GA_KERNEL_PATH_AUTO);
    char* records = NULL;
    size_t records_size = 0;
    if (json) {
        text_out = stderr;
        json_out = open_memstream(&records, &records_size);
        if (!json_out) return 1;
    }
    say("gltfanim %s, %d timed runs after 1 warm-up: median wall ms (min wall, median thread CPU); %s, kernel path "
        "%s\n\n",
        ga_version(), runs, cpu, kernel_path);
    if (generate_dir) {
        const shape big = {10000, 1000, 100, 10000};
        if (!generate(generate_dir, "big", &big, 1)) return 1;
        static const char* const names[2] = {"big.gltf", "big.glb"};
        double big_cpu = 0;
        uint64_t big_bytes = 0;
        for (int i = 0; i < 2; i++) {
            char* path = join(generate_dir, names[i]);
            if (!path) return 1;
            failed |= bench_file(path, runs, i == 0 ? &big_cpu : NULL, i == 0 ? &big_bytes : NULL);
            free(path);
        }
        if (linearity) failed |= run_linearity(generate_dir, runs, big_cpu, big_bytes);
    }
    for (int i = first_file; i < argc; i++) failed |= bench_file(argv[i], runs, NULL, NULL);
    if (json) {
        fclose(json_out);
        printf("{");
        bench_json_header(stdout, "load", kernel_path);
        printf(",\"runs\":%d,\"clock\":\"thread_cpu for mb_per_s_cpu, wall for median_ms/min_ms\",\"files\":[%s\n]}\n",
               runs, records ? records : "");
        free(records);
    }
    return failed;
}
