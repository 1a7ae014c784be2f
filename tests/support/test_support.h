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
    struct { char code[96]; char pointer[256]; int64_t offset; int severity; char message[256]; } items[256];
    size_t errors;
} ts_diags;

void ts_collect(void* user, const ga_diagnostic* d);             /* a ga_diagnostic_fn into ts_diags */
int ts_has(const ts_diags* d, const char* code);                  /* 1 if some diagnostic has code */
int ts_has_at(const ts_diags* d, const char* code, const char* pointer); /* code at exactly pointer */
int ts_has_offset(const ts_diags* d, const char* code, int64_t offset);
void ts_print(const ts_diags* d);                                 /* for debugging failing tests */

/* Loads JSON text (NUL-terminated) from memory, collecting diagnostics into *diags (may be NULL). */
ga_result ts_load_json(const char* json, ts_diags* diags, ga_document** out);
/* Same for arbitrary bytes. */
ga_result ts_load_bytes(const void* data, size_t size, ts_diags* diags, ga_document** out);

/* Base64 of `size` bytes as a malloc'ed "data:application/octet-stream;base64,..." string. */
char* ts_data_uri(const void* data, size_t size);

/* malloc'ed printf. */
char* ts_format(const char* format, ...);

/* Path under ../shared/corpus (static buffer per call site is not used: returns malloc'ed). NULL and
 * a skip message when the corpus is absent is handled by ts_corpus_available. */
const char* ts_corpus_dir(void);
int ts_corpus_available(void);

/* Reads a whole file (malloc'ed); NULL on failure. */
void* ts_read_file(const char* path, size_t* size);

#endif
