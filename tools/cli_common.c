/* Shared pieces of the gltfanim command-line tool: loading with diagnostics, colour, JSON output. */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* ---- colour --------------------------------------------------------------------------------- */

int cli_use_color(FILE* stream) {
    const char* no_color = getenv("NO_COLOR");
    if (no_color && no_color[0] != '\0') return 0;   /* https://no-color.org: any non-empty value */
    int fd = fileno(stream);
    return fd >= 0 && isatty(fd);
}

/* ---- loading -------------------------------------------------------------------------------- */

typedef struct diagnostic_printer {
    int warnings;                 /* print warnings too */
    int color;                    /* colour the "error:" / "warning:" prefix */
    unsigned errors_printed;
    ga_diagnostic_fn chained;     /* the caller's own callback, if any */
    void* chained_user;
} diagnostic_printer;

static void print_prefix(const diagnostic_printer* printer, ga_severity severity) {
    const char* label = severity == GA_SEVERITY_ERROR ? "error" : "warning";
    const char* start = severity == GA_SEVERITY_ERROR ? "\x1b[1;31m" : "\x1b[1;33m";
    if (printer->color)
        fprintf(stderr, "%s%s:\x1b[0m ", start, label);
    else
        fprintf(stderr, "%s: ", label);
}

static void print_location(const ga_diagnostic* diagnostic) {
    if (diagnostic->pointer)
        fprintf(stderr, " at %s", diagnostic->pointer[0] ? diagnostic->pointer : "(root)");
    else if (diagnostic->offset >= 0)
        fprintf(stderr, " at offset %lld", (long long)diagnostic->offset);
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
    if (options)
        load_options = *options;
    else
        memset(&load_options, 0, sizeof load_options);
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

static int needs_escape(unsigned char c) {
    return c < 0x20 || c == '"' || c == '\\' || c == 0x7f;
}

void cli_json_string(FILE* out, const char* s, size_t length) {
    fputc('"', out);
    if (!s) length = 0;   /* an empty ga_string may carry a NULL pointer */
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
    if (isfinite(value))
        fprintf(out, "%.9g", value);
    else
        fputs("null", out);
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
    if (!isfinite(value) || (errno == ERANGE && fabs(value) > 1.0)) return 0;   /* overflow */
    *out = value;
    return 1;
}
