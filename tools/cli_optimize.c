/* gltfanim optimize IN OUT --error E [--shell D] [--meshopt] [--format table|json]: rewrites the
 * animation data of IN under a world-space error bound (ga_optimize) and writes OUT atomically, only
 * after the library has loaded the result back, found no new validation errors and measured its
 * error within E. A .gltf output's external buffers are written next to it first (OUT's name with
 * .bin); data: URI buffers stay embedded. On any failure nothing is left behind. */
#include "cli.h"

#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

static const char verb[] = "optimize";

typedef struct optimize_options {
    const char* input;
    const char* output;
    double error;
    int error_given;
    double shell;
    double resample;
    int meshopt;
    int json;
} optimize_options;

static void print_help(void) {
    fputs("Usage: gltfanim optimize IN OUT --error E [OPTIONS]\n"
          "\n"
          "Rewrites only the animation data of IN (.gltf or .glb) into OUT (same container), under a\n"
          "world-space error bound: every node origin and the shell points D away along its axes stay\n"
          "within E metres of the input at every key time and midpoint (as 'gltfanim diff' measures),\n"
          "and morph weights within E. Meshes, materials, images, unknown extensions and extras are\n"
          "kept byte for byte. The output is loaded back, validated and measured before it is written.\n"
          "\n"
          "Options:\n"
          "  -e, --error E        Bound in metres (required; 1e-9 .. 1000)\n"
          "      --shell D        Shell distance in metres (default: 0.03)\n"
          "      --meshopt        Compress every animation stream with EXT_meshopt_compression\n"
          "                       (quaternion / exponential filters; adds it to extensionsRequired)\n"
          "      --resample HZ    Also try LINEAR and CUBICSPLINE tracks on a uniform grid of HZ\n"
          "                       (1 .. 10000; default 0 = off), reduced under the same bound; the\n"
          "                       smaller clip is kept, so resampling is never forced\n"
          "  -f, --format F       Report as 'table' (default) or 'json' on stdout\n"
          "  -h, --help           Show this help and exit\n"
          "\n"
          "A .gltf output writes its external buffers next to it as OUT's name with '.bin' (then\n"
          "'_1.bin', ...); buffers embedded as data: URIs stay embedded.\n"
          "\n"
          "Exit status: 0 written; 1 input error or the check failed (nothing written); 2 usage error.\n",
          stdout);
}

enum { OPT_SHELL = 256, OPT_MESHOPT, OPT_RESAMPLE };

static int parse_arguments(int argc, char** argv, optimize_options* o) {
    static const struct option options[] = {{"error", required_argument, NULL, 'e'},
                                            {"shell", required_argument, NULL, OPT_SHELL},
                                            {"meshopt", no_argument, NULL, OPT_MESHOPT},
                                            {"resample", required_argument, NULL, OPT_RESAMPLE},
                                            {"format", required_argument, NULL, 'f'},
                                            {"help", no_argument, NULL, 'h'},
                                            {NULL, 0, NULL, 0}};
    int first = 1, c;
    while ((c = cli_getopt(argc, argv, ":e:f:h", options, &first)) != -1) {
        const char* value = cli_optarg();
        int code = CLI_OK;
        switch (c) {
        case 'h': print_help(); return CLI_OK;
        case 'e':
            code = cli_number_option(verb, "--error", value, 1e-9, 1e3, &o->error);
            o->error_given = 1;
            break;
        case OPT_SHELL:
            code = cli_number_option(verb, "--shell", value, 0, 1e3, &o->shell);
            if (code == CLI_OK && o->shell <= 0) code = cli_usage(verb, "--shell needs a number > 0, got '%s'", value);
            break;
        case OPT_MESHOPT: o->meshopt = 1; break;
        case OPT_RESAMPLE:
            code = cli_number_option(verb, "--resample", value, 0, 1e4, &o->resample);
            if (code == CLI_OK && o->resample != 0 && o->resample < 1)
                code = cli_usage(verb, "--resample needs 0 (off) or a rate in Hz in [1, 10000], got '%s'", value);
            break;
        case 'f':
            if (strcmp(value, "table") == 0) o->json = 0;
            else if (strcmp(value, "json") == 0) o->json = 1;
            else code = cli_usage(verb, "--format must be 'table' or 'json', got '%s'", value);
            break;
        default: return cli_getopt_error(verb, c, argv);
        }
        if (code != CLI_OK) return code;
    }
    int rest = argc - cli_optind();
    if (rest != 2) return cli_usage(verb, rest < 2 ? "needs IN and OUT" : "takes exactly two operands, IN and OUT");
    o->input = argv[cli_optind()];
    o->output = argv[cli_optind() + 1];
    if (!o->error_given) return cli_usage(verb, "--error E is required");
    return -1;
}

static void print_diagnostic(void* user, const ga_diagnostic* d) {
    (void)user;
    if (d->severity != GA_SEVERITY_ERROR) return;
    if (d->pointer && *d->pointer) fprintf(stderr, "error: %s at %s: %s\n", d->code, d->pointer, d->message);
    else if (d->offset >= 0)
        fprintf(stderr, "error: %s at offset %lld: %s\n", d->code, (long long)d->offset, d->message);
    else fprintf(stderr, "error: %s: %s\n", d->code, d->message);
}

static int read_whole(const char* path, unsigned char** out, size_t* size) {
    FILE* f = fopen(path, "rb");
    if (!f) {
        fprintf(stderr, "error: cannot open '%s': %s\n", path, strerror(errno));
        return CLI_INVALID_INPUT;
    }
    size_t capacity = 1 << 16, n = 0;
    unsigned char* data = malloc(capacity);
    while (data) {
        if (n == capacity) {
            unsigned char* next = capacity < ((size_t)1 << 40) ? realloc(data, capacity * 2) : NULL;
            if (!next) {
                free(data);
                data = NULL;
                break;
            }
            data = next;
            capacity *= 2;
        }
        size_t got = fread(data + n, 1, capacity - n, f);
        n += got;
        if (got == 0) break;
    }
    int failed = ferror(f);
    fclose(f);
    if (!data || failed) {
        free(data);
        fprintf(stderr, "error: cannot read '%s'\n", path);
        return CLI_INVALID_INPUT;
    }
    *out = data;
    *size = n;
    return CLI_OK;
}

static int ends_with(const char* s, const char* suffix) {
    size_t n = strlen(s), m = strlen(suffix);
    return n >= m && strcasecmp(s + n - m, suffix) == 0;
}

/* "dir/" part of a path (malloc'ed, "" for none). */
static char* folder_of(const char* path) {
    const char* slash = strrchr(path, '/');
    size_t n = slash ? (size_t)(slash - path + 1) : 0;
    char* s = malloc(n + 1);
    if (s) {
        memcpy(s, path, n);
        s[n] = 0;
    }
    return s;
}

static void print_report(const ga_optimize_output* r, const optimize_options* o, int json, const double* diff_max,
                         const double* diff_p99) {
    double all_max = 0, all_p99 = 0;
    for (uint32_t i = 0; i < r->clip_count; i++) {
        if (diff_max[i] > all_max) all_max = diff_max[i];
        if (diff_p99[i] > all_p99) all_p99 = diff_p99[i];
    }
    if (json) {
        printf("{\"input\":");
        cli_json_string(stdout, o->input, strlen(o->input));
        printf(",\"output\":");
        cli_json_string(stdout, o->output, strlen(o->output));
        printf(",\"max_error_bound\":");
        cli_json_float(stdout, o->error);
        printf(",\"shell\":");
        cli_json_float(stdout, o->shell > 0 ? o->shell : 0.03);
        printf(",\"meshopt\":%s,\"file_bytes\":%zu,\"animation_bytes_before\":%llu,\"animation_bytes_after\":%llu,"
               "\"max_error\":",
               o->meshopt ? "true" : "false", r->size, (unsigned long long)r->bytes_before,
               (unsigned long long)r->bytes_after);
        cli_json_float(stdout, r->max_error);
        printf(",\"max_weight_error\":");
        cli_json_float(stdout, r->max_weight_error);
        printf(",\"diff_max_error\":");
        cli_json_float(stdout, all_max);
        printf(",\"diff_p99_error\":");
        cli_json_float(stdout, all_p99);
        printf(",\"external_files\":[");
        for (uint32_t i = 0; i < r->file_count; i++) {
            if (i) putchar(',');
            cli_json_string(stdout, r->files[i].uri, strlen(r->files[i].uri));
        }
        printf("],\"clips\":[");
        for (uint32_t i = 0; i < r->clip_count; i++) {
            const ga_optimize_clip* c = &r->clips[i];
            if (i) putchar(',');
            printf("{\"index\":%u,\"name\":", i);
            cli_json_string(stdout, c->name.data, c->name.length);
            printf(",\"optimized\":%s,\"channels_before\":%u,\"channels_after\":%u,\"keys_before\":%llu,"
                   "\"keys_after\":%llu,\"bytes_before\":%llu,\"bytes_after\":%llu,\"max_error\":",
                   c->optimized ? "true" : "false", c->channels_before, c->channels_after,
                   (unsigned long long)c->keys_before, (unsigned long long)c->keys_after,
                   (unsigned long long)c->bytes_before, (unsigned long long)c->bytes_after);
            cli_json_float(stdout, c->max_error);
            printf(",\"max_weight_error\":");
            cli_json_float(stdout, c->max_weight_error);
            printf(",\"diff_max_error\":");
            cli_json_float(stdout, diff_max[i]);
            printf(",\"diff_p99_error\":");
            cli_json_float(stdout, diff_p99[i]);
            putchar('}');
        }
        printf("]}\n");
        return;
    }
    printf("%-4s %-24s %9s %9s %9s %11s %11s %12s\n", "clip", "name", "channels", "keys", "keys'", "bytes", "bytes'",
           "max error m");
    for (uint32_t i = 0; i < r->clip_count; i++) {
        const ga_optimize_clip* c = &r->clips[i];
        char channels[32];
        snprintf(channels, sizeof channels, "%u>%u", c->channels_before, c->channels_after);
        printf("%-4u %-24.24s %9s %9llu %9llu %11llu %11llu %12.6g%s\n", i, c->name.length ? c->name.data : "(unnamed)",
               channels, (unsigned long long)c->keys_before, (unsigned long long)c->keys_after,
               (unsigned long long)c->bytes_before, (unsigned long long)c->bytes_after, c->max_error,
               c->optimized ? "" : "  (copied)");
    }
    printf("animation bytes %llu -> %llu", (unsigned long long)r->bytes_before, (unsigned long long)r->bytes_after);
    if (r->bytes_after) printf(" (%.2f:1)", (double)r->bytes_before / (double)r->bytes_after);
    printf(", max error %.6g m (diff: max %.6g m, p99 %.6g m; bound %.6g m, shell %.6g m), file %zu bytes\n",
           r->max_error, all_max, all_p99, o->error, o->shell > 0 ? o->shell : 0.03, r->size);
}

/* The external files of a .gltf output, served from memory to the loader of the check. */
typedef struct memory_files {
    const ga_optimize_output* result;
} memory_files;

static ga_result read_memory_file(void* user, const ga_allocator* alloc, const char* base_dir, const char* uri_path,
                                  uint64_t max_size, void** data, size_t* size) {
    (void)base_dir;
    const ga_optimize_output* r = ((const memory_files*)user)->result;
    for (uint32_t i = 0; i < r->file_count; i++) {
        if (strcmp(r->files[i].uri, uri_path) != 0) continue;
        size_t n = r->files[i].size < max_size ? r->files[i].size : (size_t)max_size;
        void* copy = alloc && alloc->alloc ? alloc->alloc(alloc->user, n ? n : 1) : malloc(n ? n : 1);
        if (!copy) return GA_ERROR_OUT_OF_MEMORY;
        if (n) memcpy(copy, r->files[i].data, n);
        *data = copy;
        *size = n;
        return GA_SUCCESS;
    }
    return GA_ERROR_IO;
}

/* The independent check: ga_diff of every animation of IN against OUT (world space, double).
 * Fills max / p99 per clip; returns CLI_OK when every clip is within the bound. */
static int diff_check(const unsigned char* data, size_t size, const char* in_dir, const ga_optimize_output* result,
                      const optimize_options* o, double* max, double* p99, double* weights) {
    ga_load_options lo;
    memset(&lo, 0, sizeof lo);
    lo.skip_validation = 1;
    ga_document *a = NULL, *b = NULL;
    memory_files files = {result};
    ga_result r = ga_load_memory(&lo, data, size, in_dir, &a);
    if (r == GA_SUCCESS) {
        lo.read_file = read_memory_file;
        lo.read_file_user = &files;
        r = ga_load_memory(&lo, result->data, result->size, "", &b);
    }
    int code = r == GA_SUCCESS ? CLI_OK : CLI_INVALID_INPUT;
    if (r != GA_SUCCESS) fprintf(stderr, "error: the check could not load the files: %s\n", ga_result_string(r));
    for (uint32_t i = 0; code == CLI_OK && i < a->animation_count; i++) {
        ga_diff_options d;
        memset(&d, 0, sizeof d);
        d.shell = o->shell;
        d.diagnostic = print_diagnostic;
        ga_diff_report* report = NULL;
        r = ga_diff(a, (int32_t)i, b, (int32_t)i, &d, &report);
        if (r != GA_SUCCESS) {
            fprintf(stderr, "error: diff of animation %u failed: %s\n", i, ga_result_string(r));
            code = CLI_INVALID_INPUT;
            break;
        }
        max[i] = report->stats[GA_DIFF_POSITION].max;
        p99[i] = report->stats[GA_DIFF_POSITION].p99;
        weights[i] = report->stats[GA_DIFF_WEIGHTS].max;
        if (max[i] > o->error || weights[i] > o->error) {
            fprintf(stderr, "error: animation %u: the diff gives %.9g m (weights %.9g) over the bound %.9g m\n", i,
                    max[i], weights[i], o->error);
            code = CLI_INVALID_INPUT;
        }
        ga_diff_report_free(report);
    }
    ga_document_free(a);
    ga_document_free(b);
    return code;
}

int cli_optimize(int argc, char** argv) {
    optimize_options o;
    memset(&o, 0, sizeof o);
    int code = parse_arguments(argc, argv, &o);
    if (code >= 0) return code;
    int in_glb = ends_with(o.input, ".glb"), out_glb = ends_with(o.output, ".glb");
    unsigned char* data = NULL;
    size_t size = 0;
    code = read_whole(o.input, &data, &size);
    if (code != CLI_OK) return code;
    int is_glb = size >= 4 && memcmp(data, "glTF", 4) == 0;
    (void)in_glb;
    if (is_glb != out_glb) {
        free(data);
        return cli_usage(verb, "OUT must be a %s like IN, got '%s'", is_glb ? ".glb" : ".gltf", o.output);
    }
    char* in_dir = folder_of(o.input);
    char* out_dir = folder_of(o.output);
    /* OUT's file name with .bin */
    const char* base = o.output + strlen(out_dir);
    size_t stem = strlen(base);
    if (ends_with(base, ".gltf")) stem -= 5;
    char* bin_name = malloc(stem + 5);
    if (!in_dir || !out_dir || !bin_name) {
        free(data), free(in_dir), free(out_dir), free(bin_name);
        fputs("error: out of memory\n", stderr);
        return CLI_INVALID_INPUT;
    }
    memcpy(bin_name, base, stem);
    memcpy(bin_name + stem, ".bin", 5);

    ga_optimize_options options;
    memset(&options, 0, sizeof options);
    options.max_error = o.error;
    options.shell = o.shell;
    options.meshopt = o.meshopt;
    options.resample = o.resample;
    options.bin_name = bin_name;
    options.diagnostic = print_diagnostic;
    ga_optimize_output* result = NULL;
    ga_result r = ga_optimize(&options, data, size, in_dir, &result);
    if (r != GA_SUCCESS) {
        fprintf(stderr, "error: %s: %s; nothing written\n", o.input, ga_result_string(r));
        code = CLI_INVALID_INPUT;
        goto done;
    }
    uint32_t clips = result->clip_count;
    double* diff_max = calloc(clips + 1, sizeof(double));
    double* diff_p99 = calloc(clips + 1, sizeof(double));
    double* diff_weights = calloc(clips + 1, sizeof(double));
    code = diff_max && diff_p99 && diff_weights
               ? diff_check(data, size, in_dir, result, &o, diff_max, diff_p99, diff_weights)
               : CLI_INVALID_INPUT;
    if (code != CLI_OK) {
        free(diff_max), free(diff_p99), free(diff_weights);
        fprintf(stderr, "error: %s: the output fails the check; nothing written\n", o.input);
        goto done;
    }
    /* external buffers first, then the file; remove what was written if a later write fails */
    uint32_t written = 0;
    for (; written < result->file_count; written++) {
        size_t n = strlen(out_dir) + strlen(result->files[written].uri) + 1;
        char* path = malloc(n);
        if (!path) break;
        snprintf(path, n, "%s%s", out_dir, result->files[written].uri);
        ga_result w = ga_write_file_atomic(path, result->files[written].data, result->files[written].size);
        if (w != GA_SUCCESS) fprintf(stderr, "error: cannot write '%s': %s\n", path, ga_result_string(w));
        free(path);
        if (w != GA_SUCCESS) break;
    }
    ga_result w = GA_ERROR_IO;
    if (written == result->file_count) {
        w = ga_write_file_atomic(o.output, result->data, result->size);
        if (w != GA_SUCCESS) fprintf(stderr, "error: cannot write '%s': %s\n", o.output, ga_result_string(w));
    }
    if (w != GA_SUCCESS) {
        for (uint32_t i = 0; i < written; i++) {
            size_t n = strlen(out_dir) + strlen(result->files[i].uri) + 1;
            char* path = malloc(n);
            if (path) {
                snprintf(path, n, "%s%s", out_dir, result->files[i].uri);
                unlink(path);
                free(path);
            }
        }
        fprintf(stderr, "error: nothing written\n");
        free(diff_max), free(diff_p99), free(diff_weights);
        code = CLI_INVALID_INPUT;
        goto done;
    }
    print_report(result, &o, o.json, diff_max, diff_p99);
    free(diff_max), free(diff_p99), free(diff_weights);
    code = CLI_OK;
done:
    ga_optimize_output_free(result);
    free(data);
    free(in_dir);
    free(out_dir);
    free(bin_name);
    return code;
}
