/* gltfanim validate FILE [--format table|json] [--ignore CODE,...]: loads with every check enabled,
 * collects every issue (errors, warnings, infos, hints; load failures too) and prints a report. */
#include "cli.h"

#include <getopt.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef struct issue {
    char* code;
    char* message;
    char* pointer; /* NULL when the issue has a byte offset */
    int64_t offset;
    ga_severity severity;
} issue;

typedef struct issue_list {
    issue* items;
    size_t count, capacity;
    int out_of_memory;
    char** ignored; /* --ignore codes */
    size_t ignored_count;
    size_t counts[4];  /* per severity, after --ignore */
    size_t raw_errors; /* errors reported, including ignored ones */
} issue_list;

static char* copy_text(const char* s) {
    size_t n = strlen(s ? s : "");
    char* out = malloc(n + 1);
    if (out) memcpy(out, s ? s : "", n + 1);
    return out;
}

static int is_ignored(const issue_list* list, const char* code) {
    for (size_t i = 0; i < list->ignored_count; i++)
        if (strcmp(list->ignored[i], code) == 0) return 1;
    return 0;
}

static void add_issue(issue_list* list, const char* code, ga_severity severity, const char* pointer, int64_t offset,
                      const char* message) {
    if (is_ignored(list, code) || list->out_of_memory) return;
    if (list->count == list->capacity) {
        size_t capacity = list->capacity ? list->capacity * 2 : 64;
        issue* items = realloc(list->items, capacity * sizeof *items);
        if (!items) {
            list->out_of_memory = 1;
            return;
        }
        list->items = items;
        list->capacity = capacity;
    }
    issue* it = &list->items[list->count];
    it->code = copy_text(code);
    it->message = copy_text(message);
    it->pointer = pointer ? copy_text(pointer) : NULL;
    it->offset = offset;
    it->severity = severity;
    if (!it->code || !it->message || (pointer && !it->pointer)) {
        free(it->code);
        free(it->message);
        free(it->pointer);
        list->out_of_memory = 1;
        return;
    }
    list->count++;
    if ((unsigned)severity < 4) list->counts[severity]++;
}

static void collect_issue(void* user, const ga_diagnostic* d) {
    if (d->severity == GA_SEVERITY_ERROR) ((issue_list*)user)->raw_errors++;
    add_issue((issue_list*)user, d->code ? d->code : "UNKNOWN", d->severity, d->pointer, d->offset,
              d->message ? d->message : "");
}

static void free_issues(issue_list* list) {
    for (size_t i = 0; i < list->count; i++) {
        free(list->items[i].code);
        free(list->items[i].message);
        free(list->items[i].pointer);
    }
    free(list->items);
    for (size_t i = 0; i < list->ignored_count; i++) free(list->ignored[i]);
    free(list->ignored);
}

/* ---- options ---------------------------------------------------------------------------------- */

static const char verb[] = "validate";

typedef struct validate_args {
    const char* path;
    int json;
    int help;
    int quiet;
    const char* output; /* -o FILE */
} validate_args;

static void print_help(FILE* out) {
    fputs("Usage: gltfanim validate FILE [-f table|json] [--ignore CODE,...] [-o OUT] [-q]\n"
          "\n"
          "Loads FILE (.gltf or .glb) with every check enabled and reports every issue found:\n"
          "errors, warnings, infos and hints, with the Khronos glTF-Validator codes where one exists.\n"
          "\n"
          "Options:\n"
          "  -f, --format table|json  table (default) or a JSON report shaped like the validator's\n"
          "                           (uri, mimeType, validatorVersion, issues, info)\n"
          "  --ignore CODE,...        drop these codes from the report and the exit status (repeatable)\n"
          "  -o, --output OUT         write the report to OUT (replaced atomically)\n"
          "  -q, --quiet              no notes on stderr (errors of the tool itself are still printed)\n"
          "  -h, --help               show this help and exit\n"
          "\n"
          "Exit status: 0 no errors (warnings allowed), 1 errors, 2 usage error.\n",
          out);
}

/* Splits "A,B,C" into the ignore list. Returns 0 on allocation failure. */
static int add_ignored(issue_list* list, const char* text) {
    const char* p = text;
    while (*p) {
        const char* comma = strchr(p, ',');
        size_t n = comma ? (size_t)(comma - p) : strlen(p);
        if (n > 0) {
            char** grown = realloc(list->ignored, (list->ignored_count + 1) * sizeof *grown);
            if (!grown) return 0;
            list->ignored = grown;
            char* code = malloc(n + 1);
            if (!code) return 0;
            memcpy(code, p, n);
            code[n] = 0;
            list->ignored[list->ignored_count++] = code;
        }
        p += n + (comma ? 1 : 0);
    }
    return 1;
}

enum { OPT_IGNORE = 256 };

static int parse_args(int argc, char** argv, validate_args* args, issue_list* list) {
    static const struct option long_options[] = {
        {"format", required_argument, NULL, 'f'}, {"ignore", required_argument, NULL, OPT_IGNORE},
        {"output", required_argument, NULL, 'o'}, {"quiet", no_argument, NULL, 'q'},
        {"help", no_argument, NULL, 'h'},         {NULL, 0, NULL, 0}};
    int first = 1, c;
    while ((c = cli_getopt(argc, argv, ":f:o:qh", long_options, &first)) != -1) {
        const char* value = cli_optarg();
        switch (c) {
        case 'h': args->help = 1; return CLI_OK;
        case 'f':
            if (strcmp(value, "json") == 0) args->json = 1;
            else if (strcmp(value, "table") == 0) args->json = 0;
            else return cli_usage(verb, "unknown format '%s' (expected table or json)", value);
            break;
        case OPT_IGNORE:
            if (!value[0] || strspn(value, ",") == strlen(value))
                return cli_usage(verb, "--ignore needs one or more codes, got '%s'", value);
            if (!add_ignored(list, value)) {
                fprintf(stderr, "gltfanim %s: out of memory\n", verb);
                return CLI_INVALID_INPUT;
            }
            break;
        case 'o': args->output = value; break;
        case 'q': args->quiet = 1; break;
        default: return cli_getopt_error(verb, c, argv);
        }
    }
    return cli_one_operand(verb, argc, argv, &args->path);
}

/* ---- output ----------------------------------------------------------------------------------- */

static const char* const severity_names[4] = {"ERROR", "WARNING", "INFO", "HINT"};

static void print_location(FILE* out, const issue* it) {
    if (it->pointer) fputs(it->pointer[0] ? it->pointer : "(root)", out);
    else fprintf(out, "offset %lld", (long long)it->offset);
}

static void print_table(FILE* out, const char* path, const issue_list* list) {
    int color = cli_use_color(out);
    static const char* const colors[4] = {"\x1b[1;31m", "\x1b[1;33m", "\x1b[1;36m", "\x1b[1;37m"};
    fprintf(out, "%s: %zu errors, %zu warnings, %zu infos, %zu hints\n", path, list->counts[0], list->counts[1],
            list->counts[2], list->counts[3]);
    if (list->count == 0) fputs("No issues found.\n", out);
    for (int s = 0; s < 4; s++) {
        if (list->counts[s] == 0) continue;
        if (color) fprintf(out, "\n%s%s\x1b[0m\n", colors[s], severity_names[s]);
        else fprintf(out, "\n%s\n", severity_names[s]);
        fputs("code | message | pointer\n", out);
        for (size_t i = 0; i < list->count; i++) {
            const issue* it = &list->items[i];
            if ((int)it->severity != s) continue;
            fprintf(out, "%s | %s | ", it->code, it->message);
            print_location(out, it);
            fputc('\n', out);
        }
    }
}

static void print_json_string(FILE* out, const char* s) { cli_json_string(out, s, strlen(s)); }

static void print_json_issue(FILE* out, const issue* it) {
    fputs("{\"code\":", out);
    print_json_string(out, it->code);
    fputs(",\"message\":", out);
    print_json_string(out, it->message);
    fprintf(out, ",\"severity\":%d,", (int)it->severity);
    if (it->pointer) {
        fputs("\"pointer\":", out);
        print_json_string(out, it->pointer);
    } else {
        fprintf(out, "\"offset\":%lld", (long long)it->offset);
    }
    fputc('}', out);
}

static void print_json_gstring(FILE* out, ga_string s) { cli_json_string(out, s.length ? s.data : "", s.length); }

static void print_json_strings(FILE* out, const ga_string* strings, uint32_t count) {
    fputc('[', out);
    for (uint32_t i = 0; i < count; i++) {
        if (i) fputc(',', out);
        print_json_gstring(out, strings[i]);
    }
    fputc(']', out);
}

/* The buffers as the validator's info.resources (images are not read by gltfanim). */
static void print_json_resources(FILE* out, const ga_document* doc) {
    fputs(",\"resources\":[", out);
    for (uint32_t b = 0; b < doc->buffer_count; b++) {
        const ga_buffer* buffer = &doc->buffers[b];
        const int data_uri = buffer->uri.length >= 5 && memcmp(buffer->uri.data, "data:", 5) == 0;
        const char* storage = buffer->uri.length == 0 ? (doc->is_glb && b == 0 ? "glb" : NULL)
                              : data_uri              ? "data-uri"
                                                      : "external";
        fprintf(out, "%s{\"pointer\":\"/buffers/%u\",\"mimeType\":\"application/gltf-buffer\"", b ? "," : "", b);
        if (storage) fprintf(out, ",\"storage\":\"%s\"", storage);
        if (storage && strcmp(storage, "external") == 0) {
            fputs(",\"uri\":", out);
            print_json_gstring(out, buffer->uri);
        }
        if (buffer->data) fprintf(out, ",\"byteLength\":%llu", (unsigned long long)buffer->byte_length);
        fputc('}', out);
    }
    fputc(']', out);
}

/* The validator's "info" object, with the fields gltfanim's document model has: version, minVersion
 * and generator when present, extensionsUsed / extensionsRequired when not empty, resources (buffers),
 * animationCount, hasMorphTargets, hasSkins, hasDefaultScene. Material, texture and draw-call
 * statistics are not computed (gltfanim does not model materials or images). */
static void print_json_info(FILE* out, const ga_document* doc) {
    fputs(",\"info\":{\"version\":", out);
    print_json_gstring(out, doc->asset.version);
    if (doc->asset.min_version.length) {
        fputs(",\"minVersion\":", out);
        print_json_gstring(out, doc->asset.min_version);
    }
    if (doc->asset.generator.length) {
        fputs(",\"generator\":", out);
        print_json_gstring(out, doc->asset.generator);
    }
    if (doc->extensions_used_count) {
        fputs(",\"extensionsUsed\":", out);
        print_json_strings(out, doc->extensions_used, doc->extensions_used_count);
    }
    if (doc->extensions_required_count) {
        fputs(",\"extensionsRequired\":", out);
        print_json_strings(out, doc->extensions_required, doc->extensions_required_count);
    }
    if (doc->buffer_count) print_json_resources(out, doc);
    int morph = 0;
    for (uint32_t m = 0; m < doc->mesh_count && !morph; m++) morph = doc->meshes[m].target_count > 0;
    fprintf(out, ",\"animationCount\":%u,\"hasMorphTargets\":%s,\"hasSkins\":%s,\"hasDefaultScene\":%s}",
            doc->animation_count, morph ? "true" : "false", doc->skin_count ? "true" : "false",
            doc->scene >= 0 ? "true" : "false");
}

/* model/gltf-binary for a .glb name or the GLB magic (as the validator decides), else model/gltf+json. */
static const char* mime_type(const char* path) {
    unsigned char magic[4] = {0, 0, 0, 0};
    FILE* f = fopen(path, "rb");
    size_t n = f ? fread(magic, 1, sizeof magic, f) : 0;
    if (f) fclose(f);
    size_t length = strlen(path);
    int glb_name = length >= 4 && (strcmp(path + length - 4, ".glb") == 0 || strcmp(path + length - 4, ".GLB") == 0);
    return glb_name || (n == 4 && memcmp(magic, "glTF", 4) == 0) ? "model/gltf-binary" : "model/gltf+json";
}

static void print_json(FILE* out, const char* path, const issue_list* list, const ga_document* doc) {
    fputs("{\"uri\":", out);
    print_json_string(out, path);
    fprintf(out, ",\"mimeType\":\"%s\",\"validatorVersion\":\"gltfanim %s\",\"generator\":\"gltfanim %s\"",
            doc ? (doc->is_glb ? "model/gltf-binary" : "model/gltf+json") : mime_type(path), ga_version(),
            ga_version());
    fprintf(out, ",\"issues\":{\"numErrors\":%zu,\"numWarnings\":%zu,\"numInfos\":%zu,\"numHints\":%zu,\"messages\":[",
            list->counts[0], list->counts[1], list->counts[2], list->counts[3]);
    for (size_t i = 0; i < list->count; i++) {
        if (i) fputc(',', out);
        print_json_issue(out, &list->items[i]);
    }
    fputs("],\"truncated\":false}", out);
    if (doc) print_json_info(out, doc);
    fputs("}\n", out);
}

/* The code of a failed load that produced no error of its own (e.g. an unreadable file). */
static const char* result_code(ga_result r) {
    switch (r) {
    case GA_ERROR_IO: return "IO_ERROR";
    case GA_ERROR_OUT_OF_MEMORY: return "OUT_OF_MEMORY";
    case GA_ERROR_INVALID_JSON: return "INVALID_JSON";
    case GA_ERROR_LIMIT_EXCEEDED: return "LIMIT_EXCEEDED";
    default: return "LOAD_FAILED";
    }
}

/* Collects the issues; returns the document for the report's info (NULL when it cannot be read). When
 * only the semantic checks made the load fail, the document is read again without them, for the info
 * (the validator reports info for such files too). */
static ga_document* run_validation(const char* path, issue_list* list) {
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.diagnostic = collect_issue;
    options.diagnostic_user = list;
    options.limits.max_diagnostics = UINT64_MAX;
    options.check_images = 1; /* the validator reports a missing image file as IO_ERROR */
    ga_document* doc = NULL;
    ga_result r = ga_load_file(&options, path, &doc);
    if (r != GA_SUCCESS && list->raw_errors == 0)
        add_issue(list, result_code(r), GA_SEVERITY_ERROR, "", -1, ga_result_string(r));
    if (r != GA_SUCCESS) {
        memset(&options, 0, sizeof options);
        options.skip_validation = 1;
        if (ga_load_file(&options, path, &doc) != GA_SUCCESS) doc = NULL;
    }
    return doc;
}

int cli_validate(int argc, char** argv) {
    validate_args args;
    memset(&args, 0, sizeof args);
    issue_list list;
    memset(&list, 0, sizeof list);
    int r = parse_args(argc, argv, &args, &list);
    if (r == CLI_OK && args.help) print_help(stdout);
    if (r != CLI_OK || args.help) {
        free_issues(&list);
        return r;
    }
    ga_document* doc = run_validation(args.path, &list);
    if (list.out_of_memory) fprintf(stderr, "gltfanim %s: out of memory while collecting issues\n", verb);
    cli_output output;
    int status = cli_output_begin(verb, args.output, &output);
    if (status == CLI_OK) {
        if (args.json) print_json(stdout, args.path, &list, doc);
        else print_table(stdout, args.path, &list);
        int failed = fflush(stdout) != 0 || ferror(stdout);
        /* The report is written even when it lists errors: exit 1 then, but OUT is kept. */
        status = cli_output_end(verb, &output, failed ? CLI_INVALID_INPUT : CLI_OK);
        if (status == CLI_OK && (list.counts[0] > 0 || list.out_of_memory)) status = CLI_INVALID_INPUT;
    }
    ga_document_free(doc);
    free_issues(&list);
    return status;
}
