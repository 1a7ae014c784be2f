/* Helpers shared by the cmocka tests. */
#ifndef GA_TEST_SUPPORT_H
#define GA_TEST_SUPPORT_H

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include "gltfanim.h"

/* Collected diagnostics of one load/validate call. */
typedef struct ts_diags {
    size_t count;
    struct {
        char code[96];
        char pointer[256];
        int64_t offset;
        int severity;
        char message[256];
    } items[256];
    size_t errors;
} ts_diags;

void ts_collect(void* user, const ga_diagnostic* d);                     /* a ga_diagnostic_fn into ts_diags */
int ts_has(const ts_diags* d, const char* code);                         /* 1 if some diagnostic has code */
int ts_has_at(const ts_diags* d, const char* code, const char* pointer); /* code at exactly pointer */
int ts_has_offset(const ts_diags* d, const char* code, int64_t offset);
void ts_print(const ts_diags* d); /* for debugging failing tests */

/* Loads JSON text (NUL-terminated) from memory, collecting diagnostics into *diags (may be NULL). */
ga_result ts_load_json(const char* json, ts_diags* diags, ga_document** out);
/* Same for arbitrary bytes. */
ga_result ts_load_bytes(const void* data, size_t size, ts_diags* diags, ga_document** out);

/* Base64 of `size` bytes as a malloc'ed "data:application/octet-stream;base64,..." string. */
char* ts_data_uri(const void* data, size_t size);

/* malloc'ed printf. */
char* ts_format(const char* format, ...);

/* The corpus folder (GA_CORPUS_DIR from the environment, else the one CMake was given). */
const char* ts_corpus_dir(void);
/* 1 when the corpus is there. When it is not, the test executable ends with TS_EXIT_SKIPPED (ctest
 * SKIP_RETURN_CODE) unless a test failed. */
int ts_corpus_available(void);

/* Honest skips. ctest reports an executable as skipped only through its exit code, and cmocka's
 * skip() is per test and counts as passed, so:
 * - skip() is replaced by ts_skip: without the corpus it skips the test and marks the executable
 *   skipped; with the corpus present a skip is a failure (nothing the tests need may be missing);
 * - cmocka_run_group_tests(_name) return ts_exit_code(failures): the failure count (1..76), else
 *   TS_EXIT_SKIPPED when some test was skipped, else 0. */
enum { TS_EXIT_SKIPPED = 77 };
void ts_skip(const char* file, int line);
int ts_exit_code(int failures);

#undef skip
#define skip() ts_skip(__FILE__, __LINE__)
#undef cmocka_run_group_tests
#define cmocka_run_group_tests(group_tests, group_setup, group_teardown)                                               \
    ts_exit_code(_cmocka_run_group_tests(#group_tests, group_tests, sizeof(group_tests) / sizeof((group_tests)[0]),    \
                                         group_setup, group_teardown))
#undef cmocka_run_group_tests_name
#define cmocka_run_group_tests_name(group_name, group_tests, group_setup, group_teardown)                              \
    ts_exit_code(_cmocka_run_group_tests(group_name, group_tests, sizeof(group_tests) / sizeof((group_tests)[0]),      \
                                         group_setup, group_teardown))

/* Reads a whole file (malloc'ed); NULL on failure. */
void* ts_read_file(const char* path, size_t* size);

#endif
