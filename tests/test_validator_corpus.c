/* Agreement with the Khronos glTF-Validator on its own test files (../shared/corpus/validator, recursively).
 * For every .gltf/.glb that has a .report.json: our error/no-error verdict must equal
 * numErrors > 0, and our diagnostic codes must include every code the report lists at severity 0.
 * Deliberate deviations are listed in `allowlist` below and in docs/VALIDATION.md. */
#include "test_support.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* ---- allowlist: file (relative to validator/), what is allowed to differ, and why ------------ */

typedef struct allowed_deviation {
    const char* file;
    const char* missing_code; /* an expected error code we may lack (NULL = any) */
    int verdict_may_differ;   /* 1: our verdict may differ as well */
    const char* reason;
} allowed_deviation;

static const allowed_deviation allowlist[] = {
    /* No deliberate deviations yet: add entries here with a reason (and in docs/VALIDATION.md). */
    {NULL, NULL, 0, NULL},
};

static const allowed_deviation* find_allowed(const char* file, const char* code) {
    for (size_t i = 0; allowlist[i].file; i++) {
        if (strcmp(allowlist[i].file, file) != 0) continue;
        if (!code || !allowlist[i].missing_code || strcmp(allowlist[i].missing_code, code) == 0) return &allowlist[i];
    }
    return NULL;
}

/* ---- a growable list of strings ---------------------------------------------------------------- */

typedef struct str_list {
    char** items;
    size_t count, capacity;
} str_list;

static void list_add(str_list* l, const char* s) {
    if (l->count == l->capacity) {
        l->capacity = l->capacity ? l->capacity * 2 : 16;
        l->items = realloc(l->items, l->capacity * sizeof *l->items);
        assert_non_null(l->items);
    }
    l->items[l->count] = strdup(s);
    assert_non_null(l->items[l->count]);
    l->count++;
}

static int list_has(const str_list* l, const char* s) {
    for (size_t i = 0; i < l->count; i++)
        if (strcmp(l->items[i], s) == 0) return 1;
    return 0;
}

static void list_free(str_list* l) {
    for (size_t i = 0; i < l->count; i++) free(l->items[i]);
    free(l->items);
    memset(l, 0, sizeof *l);
}

static int compare_strings(const void* a, const void* b) { return strcmp(*(char* const*)a, *(char* const*)b); }

/* ---- finding the inputs ------------------------------------------------------------------------ */

static int has_suffix(const char* s, const char* suffix) {
    size_t n = strlen(s), m = strlen(suffix);
    return n >= m && strcmp(s + n - m, suffix) == 0;
}

static void collect_inputs(const char* dir, str_list* out) {
    DIR* d = opendir(dir);
    if (!d) return;
    struct dirent* e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.') continue;
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        struct stat st;
        if (stat(path, &st) != 0) continue;
        if (S_ISDIR(st.st_mode)) collect_inputs(path, out);
        else if (has_suffix(path, ".gltf") || has_suffix(path, ".glb")) list_add(out, path);
    }
    closedir(d);
}

/* ---- reading a report: numErrors and the codes of severity-0 messages ------------------------- */

static const char* skip_space(const char* p) {
    while (*p == ' ' || *p == '\n' || *p == '\r' || *p == '\t') p++;
    return p;
}

/* Value start after "key": in [p, end), or NULL. */
static const char* find_key(const char* p, const char* end, const char* key) {
    char quoted[64];
    snprintf(quoted, sizeof quoted, "\"%s\"", key);
    const char* k = strstr(p, quoted);
    if (!k || k >= end) return NULL;
    k = skip_space(k + strlen(quoted));
    if (*k != ':') return NULL;
    return skip_space(k + 1);
}

typedef struct report {
    long num_errors;
    str_list error_codes; /* distinct codes */
    str_list errors;      /* "CODE@pointer" of each error message */
} report;

/* Copies the JSON string or number at `v` (without quotes) into out. */
static void copy_value(const char* v, char* out, size_t size) {
    size_t n = 0;
    if (v && *v == '"') {
        for (const char* c = v + 1; *c && *c != '"' && n + 1 < size; c++) out[n++] = *c;
    } else if (v) {
        for (const char* c = v; *c && *c != ',' && *c != '}' && *c != '\n' && n + 1 < size; c++) out[n++] = *c;
    }
    out[n] = 0;
}

static int parse_report(const char* text, report* r) {
    memset(r, 0, sizeof *r);
    const char* end = text + strlen(text);
    const char* v = find_key(text, end, "numErrors");
    if (!v) return 0;
    r->num_errors = strtol(v, NULL, 10);
    const char* messages = find_key(text, end, "messages");
    if (!messages) return 1;
    for (const char* p = strchr(messages, '{'); p; p = strchr(p, '{')) {
        const char* close = strchr(p, '}');
        if (!close) break;
        const char* code = find_key(p, close, "code");
        const char* severity = find_key(p, close, "severity");
        if (code && *code == '"' && severity && strtol(severity, NULL, 10) == 0) {
            char name[96], where[256], entry[400];
            copy_value(code, name, sizeof name);
            const char* pointer = find_key(p, close, "pointer");
            const char* offset = find_key(p, close, "offset");
            copy_value(pointer ? pointer : offset, where, sizeof where);
            snprintf(entry, sizeof entry, "%s@%s%s", name, offset && !pointer ? "offset " : "", where);
            if (!list_has(&r->error_codes, name)) list_add(&r->error_codes, name);
            list_add(&r->errors, entry);
        }
        p = close + 1;
    }
    return 1;
}

/* ---- loading with every diagnostic collected --------------------------------------------------- */

typedef struct collected {
    str_list codes;  /* distinct codes of any severity */
    str_list errors; /* "CODE@pointer" of each error */
    size_t errors_count;
} collected;

static void collect(void* user, const ga_diagnostic* d) {
    collected* c = (collected*)user;
    if (!list_has(&c->codes, d->code)) list_add(&c->codes, d->code);
    if (d->severity == GA_SEVERITY_ERROR) {
        char entry[400];
        if (d->pointer) snprintf(entry, sizeof entry, "%s@%s", d->code, d->pointer);
        else snprintf(entry, sizeof entry, "%s@offset %lld", d->code, (long long)d->offset);
        c->errors_count++;
        if (c->errors.count < 50 && !list_has(&c->errors, entry)) list_add(&c->errors, entry);
    }
}

static ga_result load_collecting(const char* path, collected* c) {
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.diagnostic = collect;
    options.diagnostic_user = c;
    options.limits.max_diagnostics = 100000;
    ga_document* doc = NULL;
    ga_result r = ga_load_file(&options, path, &doc);
    ga_document_free(doc);
    return r;
}

static void print_list(const char* label, const str_list* l) {
    printf("      %s:", label);
    if (l->count == 0) printf(" (none)");
    for (size_t i = 0; i < l->count; i++) printf(" %s", l->items[i]);
    printf("\n");
}

/* ---- one file ---------------------------------------------------------------------------------- */

typedef struct tally {
    size_t files, verdicts_agree, codes_complete, unexpected, allowed;
} tally;

static void check_file(const char* root, const char* path, tally* t) {
    char report_path[4200];
    snprintf(report_path, sizeof report_path, "%s.report.json", path);
    size_t size = 0;
    char* text = ts_read_file(report_path, &size);
    if (!text) return;
    report expected;
    int parsed = parse_report(text, &expected);
    free(text);
    if (!parsed) {
        printf("  cannot parse %s\n", report_path);
        t->unexpected++;
        return;
    }
    const char* rel = path + strlen(root) + 1;

    collected got;
    memset(&got, 0, sizeof got);
    ga_result result = load_collecting(path, &got);
    int we_fail = result != GA_SUCCESS || got.errors_count > 0;
    int they_fail = expected.num_errors > 0;
    t->files++;

    int verdict_ok = we_fail == they_fail;
    str_list missing = {0};
    for (size_t i = 0; i < expected.error_codes.count; i++)
        if (!list_has(&got.codes, expected.error_codes.items[i])) list_add(&missing, expected.error_codes.items[i]);
    if (verdict_ok) t->verdicts_agree++;
    if (missing.count == 0) t->codes_complete++;

    int allowed = 1;
    if (!verdict_ok) {
        const allowed_deviation* a = find_allowed(rel, NULL);
        if (!a || !a->verdict_may_differ) allowed = 0;
    }
    for (size_t i = 0; i < missing.count; i++)
        if (!find_allowed(rel, missing.items[i])) allowed = 0;

    if (!verdict_ok || missing.count) {
        if (allowed) t->allowed++;
        else t->unexpected++;
        printf("  %s %s: expected %s (numErrors=%ld), got %s (%s, %zu errors)\n", allowed ? "ALLOWED " : "MISMATCH",
               rel, they_fail ? "errors" : "no errors", expected.num_errors, we_fail ? "errors" : "no errors",
               ga_result_string(result), got.errors_count);
        print_list("expected errors", &expected.errors);
        print_list("missing codes", &missing);
        print_list("our errors", &got.errors);
    }
    list_free(&missing);
    list_free(&expected.error_codes);
    list_free(&expected.errors);
    list_free(&got.codes);
    list_free(&got.errors);
}

static void test_validator_corpus(void** state) {
    (void)state;
    if (!ts_corpus_available()) {
        printf("SKIP: corpus not found at %s (set GA_CORPUS_DIR)\n", ts_corpus_dir());
        skip();
    }
    char root[4096];
    snprintf(root, sizeof root, "%s/validator", ts_corpus_dir());
    str_list inputs = {0};
    collect_inputs(root, &inputs);
    qsort(inputs.items, inputs.count, sizeof *inputs.items, compare_strings);
    tally t = {0};
    for (size_t i = 0; i < inputs.count; i++) check_file(root, inputs.items[i], &t);
    printf("validator agreement: %zu/%zu verdicts, %zu/%zu with every expected error code; "
           "%zu allowlisted, %zu unexpected mismatches\n",
           t.verdicts_agree, t.files, t.codes_complete, t.files, t.allowed, t.unexpected);
    list_free(&inputs);
    assert_true(t.files > 0);
    assert_int_equal(t.unexpected, 0);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_validator_corpus),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
