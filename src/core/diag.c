/* Diagnostics: formats issues and hands them to the caller's callback, with a cap. */
#include "core/internal.h"

#include <stdarg.h>
#include <stdio.h>

enum { GA_DEFAULT_MAX_DIAGNOSTICS = 1000 };

void ga__sink_init(ga_diag_sink* sink, ga_diagnostic_fn fn, void* user, uint64_t max) {
    memset(sink, 0, sizeof *sink);
    sink->fn = fn;
    sink->user = user;
    sink->max = max ? max : GA_DEFAULT_MAX_DIAGNOSTICS;
}

static void count_severity(ga_diag_sink* sink, ga_severity severity) {
    if (severity == GA_SEVERITY_ERROR) sink->errors++;
    else if (severity == GA_SEVERITY_WARNING) sink->warnings++;
    else sink->infos++;
}

static void deliver(ga_diag_sink* sink, ga_severity severity, const char* code, const char* pointer,
                    int64_t offset, const char* format, va_list args) {
    if (!sink) return;
    count_severity(sink, severity);
    if (!sink->fn || sink->delivered >= sink->max) return;
    sink->delivered++;
    char message[512];
    vsnprintf(message, sizeof message, format, args);
    ga_diagnostic d;
    d.code = code;
    d.severity = severity;
    d.pointer = pointer;
    d.offset = offset;
    d.message = message;
    sink->fn(sink->user, &d);
}

void ga__report(ga_diag_sink* sink, ga_severity severity, const char* code, const char* pointer,
                const char* message_format, ...) {
    va_list args;
    va_start(args, message_format);
    deliver(sink, severity, code, pointer ? pointer : "", -1, message_format, args);
    va_end(args);
}

void ga__report_offset(ga_diag_sink* sink, ga_severity severity, const char* code, int64_t offset,
                       const char* message_format, ...) {
    va_list args;
    va_start(args, message_format);
    deliver(sink, severity, code, NULL, offset, message_format, args);
    va_end(args);
}

void ga__report_pointer_offset(ga_diag_sink* sink, ga_severity severity, const char* code, const char* pointer,
                               int64_t offset, const char* message_format, ...) {
    va_list args;
    va_start(args, message_format);
    deliver(sink, severity, code, pointer ? pointer : "", offset, message_format, args);
    va_end(args);
}

void ga__ptr_set(ga_ptr* p, const char* format, ...) {
    va_list args;
    va_start(args, format);
    int n = vsnprintf(p->text, sizeof p->text, format, args);
    va_end(args);
    p->length = n < 0 ? 0 : ((size_t)n < sizeof p->text ? (size_t)n : sizeof p->text - 1);
}
