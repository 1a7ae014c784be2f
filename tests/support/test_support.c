#include "test_support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

void ts_collect(void* user, const ga_diagnostic* d) {
    ts_diags* diags = (ts_diags*)user;
    if (!diags) return;
    if (d->severity == GA_SEVERITY_ERROR) diags->errors++;
    if (diags->count >= sizeof diags->items / sizeof diags->items[0]) return;
    size_t i = diags->count++;
    snprintf(diags->items[i].code, sizeof diags->items[i].code, "%s", d->code);
    snprintf(diags->items[i].pointer, sizeof diags->items[i].pointer, "%s", d->pointer ? d->pointer : "");
    snprintf(diags->items[i].message, sizeof diags->items[i].message, "%s", d->message);
    diags->items[i].offset = d->offset;
    diags->items[i].severity = (int)d->severity;
}

int ts_has(const ts_diags* d, const char* code) {
    for (size_t i = 0; i < d->count; i++)
        if (strcmp(d->items[i].code, code) == 0) return 1;
    return 0;
}

int ts_has_at(const ts_diags* d, const char* code, const char* pointer) {
    for (size_t i = 0; i < d->count; i++)
        if (strcmp(d->items[i].code, code) == 0 && strcmp(d->items[i].pointer, pointer) == 0) return 1;
    return 0;
}

int ts_has_offset(const ts_diags* d, const char* code, int64_t offset) {
    for (size_t i = 0; i < d->count; i++)
        if (strcmp(d->items[i].code, code) == 0 && d->items[i].offset == offset) return 1;
    return 0;
}

void ts_print(const ts_diags* d) {
    for (size_t i = 0; i < d->count; i++)
        printf("  [%d] %s at %s (offset %lld): %s\n", d->items[i].severity, d->items[i].code, d->items[i].pointer,
               (long long)d->items[i].offset, d->items[i].message);
}

ga_result ts_load_bytes(const void* data, size_t size, ts_diags* diags, ga_document** out) {
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.diagnostic = ts_collect;
    options.diagnostic_user = diags;
    if (diags) memset(diags, 0, sizeof *diags);
    return ga_load_memory(&options, data, size, NULL, out);
}

ga_result ts_load_json(const char* json, ts_diags* diags, ga_document** out) {
    return ts_load_bytes(json, strlen(json), diags, out);
}

char* ts_data_uri(const void* data, size_t size) {
    static const char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const char* prefix = "data:application/octet-stream;base64,";
    size_t prefix_length = strlen(prefix);
    char* out = malloc(prefix_length + (size + 2) / 3 * 4 + 1);
    if (!out) return NULL;
    memcpy(out, prefix, prefix_length);
    char* p = out + prefix_length;
    const unsigned char* s = (const unsigned char*)data;
    for (size_t i = 0; i < size; i += 3) {
        unsigned v = (unsigned)s[i] << 16;
        if (i + 1 < size) v |= (unsigned)s[i + 1] << 8;
        if (i + 2 < size) v |= s[i + 2];
        *p++ = alphabet[(v >> 18) & 63];
        *p++ = alphabet[(v >> 12) & 63];
        *p++ = i + 1 < size ? alphabet[(v >> 6) & 63] : '=';
        *p++ = i + 2 < size ? alphabet[v & 63] : '=';
    }
    *p = 0;
    return out;
}

char* ts_format(const char* format, ...) {
    va_list args;
    va_start(args, format);
    int n = vsnprintf(NULL, 0, format, args);
    va_end(args);
    if (n < 0) return NULL;
    char* out = malloc((size_t)n + 1);
    if (!out) return NULL;
    va_start(args, format);
    vsnprintf(out, (size_t)n + 1, format, args);
    va_end(args);
    return out;
}

const char* ts_corpus_dir(void) {
    const char* env = getenv("GA_CORPUS_DIR");
    return env && *env ? env : GA_CORPUS_DIR;
}

int ts_corpus_available(void) {
    struct stat st;
    char path[4096];
    snprintf(path, sizeof path, "%s/README.md", ts_corpus_dir());
    return stat(path, &st) == 0;
}

static int ts_skipped; /* some test was skipped (only without the corpus) */

void ts_skip(const char* file, int line) {
    if (ts_corpus_available()) {
        print_error("a test skipped although the corpus is present at %s: counted as a failure\n", ts_corpus_dir());
        _fail(file, line);
        return;
    }
    ts_skipped = 1;
    _skip(file, line);
}

int ts_exit_code(int failures) {
    if (failures > 0) return failures < TS_EXIT_SKIPPED ? failures : TS_EXIT_SKIPPED - 1;
    if (failures < 0) return 1;
    return ts_skipped ? TS_EXIT_SKIPPED : 0;
}

void* ts_read_file(const char* path, size_t* size) {
    FILE* f = fopen(path, "rb");
    if (!f) return NULL;
    if (fseek(f, 0, SEEK_END) != 0) {
        fclose(f);
        return NULL;
    }
    long length = ftell(f);
    if (length < 0) {
        fclose(f);
        return NULL;
    }
    rewind(f);
    void* data = malloc((size_t)length + 1);
    if (data && fread(data, 1, (size_t)length, f) != (size_t)length) {
        free(data);
        data = NULL;
    }
    fclose(f);
    if (data) {
        ((char*)data)[length] = 0;
        *size = (size_t)length;
    }
    return data;
}
