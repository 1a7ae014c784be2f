/* Shared pieces of the gltfanim command-line tool: loading with diagnostics, colour, JSON output. */
#include "cli.h"

#include <errno.h>
#include <getopt.h>
#include <stdarg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* ---- colour --------------------------------------------------------------------------------- */

int cli_use_color(FILE* stream) {
    const char* no_color = getenv("NO_COLOR");
    if (no_color && no_color[0] != '\0') return 0; /* https://no-color.org: any non-empty value */
    int fd = fileno(stream);
    return fd >= 0 && isatty(fd);
}

/* ---- loading -------------------------------------------------------------------------------- */

typedef struct diagnostic_printer {
    int warnings; /* print warnings too */
    int color;    /* colour the "error:" / "warning:" prefix */
    unsigned errors_printed;
    ga_diagnostic_fn chained; /* the caller's own callback, if any */
    void* chained_user;
} diagnostic_printer;

static void print_prefix(const diagnostic_printer* printer, ga_severity severity) {
    const char* label = severity == GA_SEVERITY_ERROR ? "error" : "warning";
    const char* start = severity == GA_SEVERITY_ERROR ? "\x1b[1;31m" : "\x1b[1;33m";
    if (printer->color) fprintf(stderr, "%s%s:\x1b[0m ", start, label);
    else fprintf(stderr, "%s: ", label);
}

static void print_location(const ga_diagnostic* diagnostic) {
    if (diagnostic->pointer) fprintf(stderr, " at %s", diagnostic->pointer[0] ? diagnostic->pointer : "(root)");
    else if (diagnostic->offset >= 0) fprintf(stderr, " at offset %lld", (long long)diagnostic->offset);
}

static void print_diagnostic(void* user, const ga_diagnostic* diagnostic) {
    diagnostic_printer* printer = (diagnostic_printer*)user;
    if (printer->chained) printer->chained(printer->chained_user, diagnostic);
    int is_error = diagnostic->severity == GA_SEVERITY_ERROR;
    if (!is_error && !(printer->warnings && diagnostic->severity == GA_SEVERITY_WARNING)) return;
    if (is_error) printer->errors_printed++;
    print_prefix(printer, diagnostic->severity);
    fputs(diagnostic->code ? diagnostic->code : "UNKNOWN", stderr);
    print_location(diagnostic);
    fprintf(stderr, ": %s\n", diagnostic->message ? diagnostic->message : "");
}

int cli_load(const char* path, const ga_load_options* options, int warnings, ga_document** out) {
    ga_load_options load_options;
    if (options) load_options = *options;
    else memset(&load_options, 0, sizeof load_options);
    diagnostic_printer printer = {warnings, cli_use_color(stderr), 0, load_options.diagnostic,
                                  load_options.diagnostic_user};
    load_options.diagnostic = print_diagnostic;
    load_options.diagnostic_user = &printer;

    *out = NULL;
    ga_result result = ga_load_file(&load_options, path, out);
    if (result == GA_SUCCESS) return CLI_OK;
    print_prefix(&printer, GA_SEVERITY_ERROR);
    fprintf(stderr, "cannot load %s: %s\n", path, ga_result_string(result));
    return CLI_INVALID_INPUT;
}

/* ---- JSON output ---------------------------------------------------------------------------- */

static void write_escape(FILE* out, unsigned char c) {
    switch (c) {
    case '"': fputs("\\\"", out); break;
    case '\\': fputs("\\\\", out); break;
    case '\b': fputs("\\b", out); break;
    case '\f': fputs("\\f", out); break;
    case '\n': fputs("\\n", out); break;
    case '\r': fputs("\\r", out); break;
    case '\t': fputs("\\t", out); break;
    default: fprintf(out, "\\u%04x", (unsigned)c); break;
    }
}

static int needs_escape(unsigned char c) { return c < 0x20 || c == '"' || c == '\\' || c == 0x7f; }

void cli_json_string(FILE* out, const char* s, size_t length) {
    fputc('"', out);
    if (!s) length = 0; /* an empty ga_string may carry a NULL pointer */
    size_t run_start = 0;
    for (size_t i = 0; i < length; i++) {
        unsigned char c = (unsigned char)s[i];
        if (!needs_escape(c)) continue;
        if (i > run_start) fwrite(s + run_start, 1, i - run_start, out);
        write_escape(out, c);
        run_start = i + 1;
    }
    if (length > run_start) fwrite(s + run_start, 1, length - run_start, out);
    fputc('"', out);
}

void cli_json_float(FILE* out, double value) {
    if (isfinite(value)) fprintf(out, "%.9g", value);
    else fputs("null", out);
}

void cli_json_floats(FILE* out, const float* values, size_t count) {
    fputc('[', out);
    for (size_t i = 0; i < count; i++) {
        if (i) fputc(',', out);
        cli_json_float(out, values[i]);
    }
    fputc(']', out);
}

void cli_json_doubles(FILE* out, const double* values, size_t count) {
    fputc('[', out);
    for (size_t i = 0; i < count; i++) {
        if (i) fputc(',', out);
        cli_json_float(out, values[i]);
    }
    fputc(']', out);
}

void cli_json_name(FILE* out, ga_string name) { cli_json_string(out, name.length ? name.data : "", name.length); }

void cli_json_nodes(FILE* out, const ga_document* doc, const ga_rig* rig, const ga_pose* pose, const double* world) {
    fputc('[', out);
    for (uint32_t node = 0; node < doc->node_count; node++) {
        const ga_node* n = &doc->nodes[node];
        const size_t slot = (size_t)ga_rig_node_slot(rig, node);
        fprintf(out, "%s{\"node\":%u,\"name\":", node ? "," : "", node);
        cli_json_name(out, n->name);
        fprintf(out, ",\"parent\":%d,\"translation\":", n->parent >= 0 ? (int)n->parent : -1);
        cli_json_floats(out, pose->translations + 3 * slot, 3);
        fputs(",\"rotation\":", out);
        cli_json_floats(out, pose->rotations + 4 * slot, 4);
        fputs(",\"scale\":", out);
        cli_json_floats(out, pose->scales + 3 * slot, 3);
        fputs(",\"world\":", out);
        cli_json_doubles(out, world + 16 * slot, 16);
        const uint32_t weights = ga_rig_weights_count(rig, (uint32_t)slot);
        if (weights) {
            fputs(",\"weights\":", out);
            cli_json_floats(out, pose->weights + ga_rig_weights_offset(rig, (uint32_t)slot), weights);
        }
        fputc('}', out);
    }
    fputc(']', out);
}

void cli_json_skin(FILE* out, const ga_document* doc, uint32_t skin, const double* joints) {
    const ga_skin* k = &doc->skins[skin];
    fprintf(out, "{\"skin\":%u,\"joints\":[", skin);
    for (uint32_t j = 0; j < k->joint_count; j++) fprintf(out, j ? ",%u" : "%u", k->joints[j]);
    fputs("],\"joint_matrices\":[", out);
    for (uint32_t j = 0; j < k->joint_count; j++) {
        if (j) fputc(',', out);
        cli_json_doubles(out, joints + 16 * (size_t)j, 16);
    }
    fputs("]}", out);
}

/* ---- number parsing ------------------------------------------------------------------------- */

/* Only decimal notation: no whitespace, hex, "inf" or "nan" (all of which strtod would accept). */
static int is_decimal_text(const char* text) {
    if (text[0] == '\0') return 0;
    for (const char* p = text; *p; p++)
        if (!strchr("0123456789+-.eE", *p)) return 0;
    return 1;
}

int cli_parse_double(const char* text, double* out) {
    if (!text || !is_decimal_text(text)) return 0;
    char* end = NULL;
    errno = 0;
    double value = strtod(text, &end);
    if (end == text || *end != '\0') return 0;
    if (!isfinite(value) || (errno == ERANGE && fabs(value) > 1.0)) return 0; /* overflow */
    *out = value;
    return 1;
}

/* ---- argument parsing ------------------------------------------------------------------------ */

int cli_getopt(int argc, char** argv, const char* short_options, const struct option* long_options, int* first_call) {
    if (*first_call) {
        optind = 0; /* glibc: 0 re-initialises the scanner (each verb parses its own argv) */
        opterr = 0;
        *first_call = 0;
    }
    return getopt_long(argc, argv, short_options, long_options, NULL);
}

int cli_optind(void) { return optind; }

const char* cli_optarg(void) { return optarg; }

int cli_usage(const char* verb, const char* format, ...) {
    fprintf(stderr, "gltfanim %s: ", verb);
    va_list args;
    va_start(args, format);
    vfprintf(stderr, format, args);
    va_end(args);
    fprintf(stderr, "; try 'gltfanim %s --help'\n", verb);
    return CLI_USAGE;
}

int cli_getopt_error(const char* verb, int result, char** argv) {
    /* getopt leaves the offending argument just before optind (also for "--name=value"). */
    const char* argument = optind > 0 ? argv[optind - 1] : "";
    if (result == ':') {
        if (optopt && !(argument[0] == '-' && argument[1] == '-'))
            return cli_usage(verb, "option '-%c' needs a value", optopt);
        return cli_usage(verb, "option '%s' needs a value", argument);
    }
    if (optopt && !(argument[0] == '-' && argument[1] == '-')) return cli_usage(verb, "unknown option '-%c'", optopt);
    return cli_usage(verb, "unknown option '%s'", argument);
}

int cli_one_operand(const char* verb, int argc, char** argv, const char** out) {
    if (optind >= argc) return cli_usage(verb, "missing FILE");
    if (optind + 1 < argc) return cli_usage(verb, "unexpected argument '%s'", argv[optind + 1]);
    *out = argv[optind];
    return CLI_OK;
}

int cli_number_option(const char* verb, const char* option, const char* text, double min, double max, double* out) {
    double value = 0.0;
    if (!cli_parse_double(text, &value) || !(value >= min && value <= max))
        return cli_usage(verb, "%s needs a number in [%g, %g], got '%s'", option, min, max, text);
    *out = value;
    return CLI_OK;
}

int cli_count_option(const char* verb, const char* option, const char* text, unsigned long long max,
                     unsigned long long* out) {
    size_t length = strlen(text);
    if (length == 0 || length > 19 || strspn(text, "0123456789") != length)
        return cli_usage(verb, "%s needs a whole number, got '%s'", option, text);
    unsigned long long value = strtoull(text, NULL, 10);
    if (value > max) return cli_usage(verb, "%s must be at most %llu, got '%s'", option, max, text);
    *out = value;
    return CLI_OK;
}

/* ---- -o FILE ---------------------------------------------------------------------------------- */

int cli_output_begin(const char* verb, const char* path, cli_output* output) {
    output->path = path;
    output->temporary = NULL;
    output->saved_stdout = -1;
    if (!path) return CLI_OK;
    if (!path[0]) return cli_usage(verb, "-o needs a file name");
    size_t length = strlen(path);
    output->temporary = malloc(length + sizeof ".tmp.XXXXXX");
    if (!output->temporary) {
        fprintf(stderr, "gltfanim %s: out of memory\n", verb);
        return CLI_INVALID_INPUT;
    }
    memcpy(output->temporary, path, length);
    memcpy(output->temporary + length, ".tmp.XXXXXX", sizeof ".tmp.XXXXXX");
    int fd = mkstemp(output->temporary); /* beside the target: the rename stays on one file system */
    if (fd < 0) {
        fprintf(stderr, "gltfanim %s: cannot create %s: %s\n", verb, output->temporary, strerror(errno));
        free(output->temporary);
        output->temporary = NULL;
        return CLI_INVALID_INPUT;
    }
    fflush(stdout);
    output->saved_stdout = dup(STDOUT_FILENO);
    if (output->saved_stdout < 0 || dup2(fd, STDOUT_FILENO) < 0) {
        fprintf(stderr, "gltfanim %s: cannot redirect the output: %s\n", verb, strerror(errno));
        close(fd);
        unlink(output->temporary);
        free(output->temporary);
        output->temporary = NULL;
        return CLI_INVALID_INPUT;
    }
    close(fd);
    return CLI_OK;
}

int cli_output_end(const char* verb, cli_output* output, int code) {
    if (!output->temporary) return code;
    int written = fflush(stdout) == 0 && !ferror(stdout) && fsync(STDOUT_FILENO) == 0;
    dup2(output->saved_stdout, STDOUT_FILENO); /* back to the original stdout */
    close(output->saved_stdout);
    clearerr(stdout);
    if (code == CLI_OK && !written) {
        fprintf(stderr, "gltfanim %s: cannot write %s: %s\n", verb, output->path, strerror(errno));
        code = CLI_INVALID_INPUT;
    }
    if (code == CLI_OK && rename(output->temporary, output->path) != 0) {
        fprintf(stderr, "gltfanim %s: cannot write %s: %s\n", verb, output->path, strerror(errno));
        code = CLI_INVALID_INPUT;
    }
    if (code != CLI_OK) unlink(output->temporary);
    free(output->temporary);
    output->temporary = NULL;
    return code;
}

/* ---- names ------------------------------------------------------------------------------------ */

void cli_print_names(FILE* out, uint32_t count, ga_string (*name)(const ga_document*, uint32_t),
                     const ga_document* doc) {
    enum { MAX_LISTED = 20 };
    if (count == 0) {
        fputs("none", out);
        return;
    }
    for (uint32_t i = 0; i < count && i < MAX_LISTED; i++) {
        ga_string s = name(doc, i);
        fprintf(out, "%s%u ", i ? ", " : "", i);
        if (s.length == 0) {
            fputs("(unnamed)", out);
            continue;
        }
        fputc('\'', out);
        for (size_t c = 0; c < s.length; c++) {
            unsigned char ch = (unsigned char)s.data[c];
            fputc(ch < 0x20 || ch == 0x7f ? '?' : (int)ch, out);
        }
        fputc('\'', out);
    }
    if (count > MAX_LISTED) fprintf(out, " ... and %u more", count - MAX_LISTED);
}

static ga_string cli_animation_name(const ga_document* doc, uint32_t index) { return doc->animations[index].name; }

int cli_find_animation(const char* verb, const ga_document* doc, const char* where, const char* text, int32_t* out) {
    const size_t length = strlen(text);
    for (uint32_t a = 0; a < doc->animation_count; a++) {
        ga_string name = doc->animations[a].name;
        if (length && name.length == length && memcmp(name.data, text, length) == 0) {
            *out = (int32_t)a;
            return CLI_OK;
        }
    }
    if (length && length <= 9 && strspn(text, "0123456789") == length) {
        const unsigned long long index = strtoull(text, NULL, 10);
        if (index < doc->animation_count) {
            *out = (int32_t)index;
            return CLI_OK;
        }
    }
    if (where)
        fprintf(stderr, "gltfanim %s: no animation '%s' in %s (by index or name); it has %u: ", verb, text, where,
                doc->animation_count);
    else
        fprintf(stderr, "gltfanim %s: no animation '%s' (by index or name); the file has %u: ", verb, text,
                doc->animation_count);
    cli_print_names(stderr, doc->animation_count, cli_animation_name, doc);
    fprintf(stderr, "; try 'gltfanim %s --help'\n", verb);
    return CLI_USAGE;
}
