/* gltfanim validate FILE [--format table|json] [--ignore CODE,...]: loads with every check enabled,
 * collects every issue (errors, warnings, infos, hints; load failures too) and prints a report. */
#include "cli.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef struct issue {
    char* code;
    char* message;
    char* pointer;       /* NULL when the issue has a byte offset */
    int64_t offset;
    ga_severity severity;
} issue;

typedef struct issue_list {
    issue* items;
    size_t count, capacity;
    int out_of_memory;
    char** ignored;      /* --ignore codes */
    size_t ignored_count;
    size_t counts[4];    /* per severity, after --ignore */
    size_t raw_errors;   /* errors reported, including ignored ones */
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
        if (!items) { list->out_of_memory = 1; return; }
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
        free(it->code); free(it->message); free(it->pointer);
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

typedef struct validate_args {
    const char* path;
    int json;
    int help;
} validate_args;

static void print_help(FILE* out) {
    fputs("Usage: gltfanim validate FILE [--format table|json] [--ignore CODE,...]\n"
          "\n"
          "Loads FILE (.gltf or .glb) with every check enabled and reports every issue found:\n"
          "errors, warnings, infos and hints, with the Khronos glTF-Validator codes where one exists.\n"
          "\n"
          "Options:\n"
          "  --format table|json  table (default) or a JSON report shaped like the validator's\n"
          "  --ignore CODE,...    drop these codes from the report and the exit status (repeatable)\n"
          "  -h, --help           show this help and exit\n"
          "\n"
          "Exit status: 0 no errors (warnings allowed), 1 errors, 2 usage error.\n", out);
}

static int usage(const char* message, const char* argument) {
    fprintf(stderr, "error: %s", message);
    if (argument) fprintf(stderr, " '%s'", argument);
    fputs("\n\n", stderr);
    print_help(stderr);
    return CLI_USAGE;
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

/* Value of "--name VALUE" or "--name=VALUE" at argv[*i]; NULL when argv[*i] is not that option. */
static const char* option_value(int argc, char** argv, int* i, const char* name, int* missing) {
    size_t n = strlen(name);
    const char* arg = argv[*i];
    if (strncmp(arg, name, n) != 0) return NULL;
    if (arg[n] == '=') return arg + n + 1;
    if (arg[n] != 0) return NULL;
    if (*i + 1 >= argc) { *missing = 1; return NULL; }
    return argv[++*i];
}

static int parse_option(int argc, char** argv, int* i, validate_args* args, issue_list* list) {
    int missing = 0;
    const char* value = option_value(argc, argv, i, "--format", &missing);
    if (value) {
        if (strcmp(value, "json") == 0) args->json = 1;
        else if (strcmp(value, "table") == 0) args->json = 0;
        else return usage("unknown format", value);
        return CLI_OK;
    }
    if (missing) return usage("missing value for", argv[*i]);
    value = option_value(argc, argv, i, "--ignore", &missing);
    if (value) {
        if (!add_ignored(list, value)) { fputs("error: out of memory\n", stderr); return CLI_INVALID_INPUT; }
        return CLI_OK;
    }
    if (missing) return usage("missing value for", argv[*i]);
    return usage("unknown option", argv[*i]);
}

static int parse_args(int argc, char** argv, validate_args* args, issue_list* list) {
    int options_done = 0;
    for (int i = 1; i < argc; i++) {
        const char* arg = argv[i];
        if (!options_done && (strcmp(arg, "-h") == 0 || strcmp(arg, "--help") == 0)) { args->help = 1; return CLI_OK; }
        if (!options_done && strcmp(arg, "--") == 0) { options_done = 1; continue; }
        if (!options_done && arg[0] == '-' && arg[1] != 0) {
            int r = parse_option(argc, argv, &i, args, list);
            if (r != CLI_OK) return r;
            continue;
        }
        if (args->path) return usage("unexpected argument", arg);
        args->path = arg;
    }
    if (!args->path) return usage("missing FILE", NULL);
    return CLI_OK;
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

static void print_json_string(FILE* out, const char* s) {
    cli_json_string(out, s, strlen(s));
}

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

static void print_json(FILE* out, const char* path, const issue_list* list) {
    fputs("{\"uri\":", out);
    print_json_string(out, path);
    fputs(",\"generator\":", out);
    fprintf(out, "\"gltfanim %s\"", ga_version());
    fprintf(out, ",\"issues\":{\"numErrors\":%zu,\"numWarnings\":%zu,\"numInfos\":%zu,\"numHints\":%zu,\"messages\":[",
            list->counts[0], list->counts[1], list->counts[2], list->counts[3]);
    for (size_t i = 0; i < list->count; i++) {
        if (i) fputc(',', out);
        print_json_issue(out, &list->items[i]);
    }
    fputs("],\"truncated\":false}}\n", out);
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

static void run_validation(const char* path, issue_list* list) {
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.diagnostic = collect_issue;
    options.diagnostic_user = list;
    options.limits.max_diagnostics = UINT64_MAX;
    ga_document* doc = NULL;
    ga_result r = ga_load_file(&options, path, &doc);
    ga_document_free(doc);
    if (r != GA_SUCCESS && list->raw_errors == 0)
        add_issue(list, result_code(r), GA_SEVERITY_ERROR, "", -1, ga_result_string(r));
}

int cli_validate(int argc, char** argv) {
    validate_args args;
    memset(&args, 0, sizeof args);
    issue_list list;
    memset(&list, 0, sizeof list);
    int r = parse_args(argc, argv, &args, &list);
    if (r == CLI_OK && args.help) print_help(stdout);
    if (r != CLI_OK || args.help) { free_issues(&list); return r; }
    run_validation(args.path, &list);
    if (list.out_of_memory) fputs("error: out of memory while collecting issues\n", stderr);
    if (args.json) print_json(stdout, args.path, &list);
    else print_table(stdout, args.path, &list);
    int failed = fflush(stdout) != 0 || ferror(stdout);
    int status = (list.counts[0] > 0 || failed || list.out_of_memory) ? CLI_INVALID_INPUT : CLI_OK;
    free_issues(&list);
    return status;
}
