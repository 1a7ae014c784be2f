/* Catalog rows F-K of the reliability research (GLB container, data URIs, external files, node graph,
 * animation semantics, resource exhaustion): one test per row, inputs generated in code.
 * Rows where the library deviates from the catalog's "Runtime must" are listed in known_gaps[]: they
 * assert a clean result (no crash, no leak) and FAIL once the library starts behaving as the catalog
 * says, so the list is kept honest. */
#include "test_support.h"

#include <math.h>
#include <time.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define ASSET "\"asset\":{\"version\":\"2.0\"}"

/* ---- known gaps --------------------------------------------------------------------------------- */

typedef struct known_gap { const char* id; const char* reason; } known_gap;

/* id is "ROW:case"; the row counts as a known gap when any of its cases is listed. */
static const known_gap known_gaps[] = {
    /* Deliberate: agreement with the Khronos validator, which makes this an error; the runtime still
     * normalises such keys when the caller loads with skip_validation. */
    {"J11:warns", "rotation output keys (0,0,0,2), (0,0,0,0), (3,0,0,0): catalog wants W + normalise; the library fails "
                  "GA_ERROR_INVALID_GLTF with ACCESSOR_ANIMATION_SAMPLER_OUTPUT_NON_NORMALIZED_QUATERNION (severity ERROR, "
                  "as the Khronos validator) at /animations/0/channels/0/sampler. The runtime (loaded with skip_validation) "
                  "does normalise and maps the zero key to identity"},
};
#define GAP_COUNT (sizeof known_gaps / sizeof known_gaps[0])

static const known_gap* find_gap(const char* id) {
    for (size_t i = 0; i < GAP_COUNT; i++)
        if (strcmp(known_gaps[i].id, id) == 0) return &known_gaps[i];
    return NULL;
}

/* `conforms`: the library did what the catalog says for this case. A listed gap must not conform
 * (else it was fixed: remove it from the list); an unlisted case must conform. */
static void conform(const char* id, int conforms) {
    const known_gap* gap = find_gap(id);
    if (gap && conforms) printf("known gap %s now behaves as the catalog says: remove it from known_gaps[]\n", id);
    if (!gap && !conforms) printf("case %s does not behave as the catalog says\n", id);
    assert_true(gap ? !conforms : conforms);
}

static int rows_passed;
static void row_passed(void) { rows_passed++; }

/* ---- helpers ------------------------------------------------------------------------------------ */

/* Loads bytes, prints the diagnostics when `code` is missing or the result differs, returns 1 on match. */
static int check_bytes(const void* data, size_t size, ga_result expected, const char* code, const char* pointer,
                       int64_t offset, ts_diags* d) {
    ga_document* doc = NULL;
    ga_result r = ts_load_bytes(data, size, d, &doc);
    int found = 1;
    if (code) found = pointer ? ts_has_at(d, code, pointer) : offset >= 0 ? ts_has_offset(d, code, offset) : ts_has(d, code);
    if (r != GA_SUCCESS && doc != NULL) { printf("document set on failure\n"); found = 0; }
    if (r != expected || !found) {
        printf("result %s, wanted %s with %s at %s / offset %lld\n", ga_result_string(r), ga_result_string(expected),
               code ? code : "-", pointer ? pointer : "-", (long long)offset);
        ts_print(d);
    }
    ga_document_free(doc);
    return r == expected && found;
}

static int glb_case(const void* data, size_t size, ga_result expected, const char* code, int64_t offset) {
    ts_diags d;
    return check_bytes(data, size, expected, code, NULL, offset, &d);
}

static int json_case(const char* json, ga_result expected, const char* code, const char* pointer) {
    ts_diags d;
    return check_bytes(json, strlen(json), expected, code, pointer, -1, &d);
}


/* ---- counting allocator ------------------------------------------------------------------------- */

typedef struct counting { size_t live, peak, allocations; } counting;

static void* counting_alloc(void* user, size_t size) {
    counting* c = (counting*)user;
    if (size > SIZE_MAX - 16) return NULL;
    unsigned char* p = malloc(size + 16);   /* 16-byte header keeps the 16-byte alignment of malloc */
    if (!p) return NULL;
    memcpy(p, &size, sizeof size);
    c->live += size;
    c->allocations++;
    if (c->live > c->peak) c->peak = c->live;
    return p + 16;
}

static void counting_free(void* user, void* ptr) {
    counting* c = (counting*)user;
    if (!ptr) return;
    unsigned char* p = (unsigned char*)ptr - 16;
    size_t size;
    memcpy(&size, p, sizeof size);
    c->live -= size;
    free(p);
}

/* Loads with the counting allocator; returns the result, fills *c; the document is freed and the
 * live count must return to 0. */
static ga_result counted_load(const void* data, size_t size, const ga_limits* limits, counting* c, ts_diags* d) {
    memset(c, 0, sizeof *c);
    if (d) memset(d, 0, sizeof *d);
    ga_load_options o;
    memset(&o, 0, sizeof o);
    o.allocator.alloc = counting_alloc;
    o.allocator.free = counting_free;
    o.allocator.user = c;
    if (limits) o.limits = *limits;
    o.diagnostic = ts_collect;
    o.diagnostic_user = d;
    ga_document* doc = NULL;
    ga_result r = ga_load_memory(&o, data, size, NULL, &doc);
    if (r != GA_SUCCESS) assert_null(doc);
    ga_document_free(doc);
    assert_int_equal(c->live, 0);
    return r;
}

#define MIB ((size_t)1 << 20)

/* ---- GLB builder -------------------------------------------------------------------------------- */

typedef struct glb_chunk {
    uint32_t length;         /* the chunk header's length field */
    uint32_t type;
    const void* data;        /* data_size bytes written after the header (may differ from length) */
    size_t data_size;
} glb_chunk;

#define CHUNK_JSON 0x4E4F534Au
#define CHUNK_BIN 0x004E4942u

typedef struct glb_bytes { unsigned char* data; size_t size; } glb_bytes;

static void put_u32(unsigned char* p, uint32_t v) {
    p[0] = (unsigned char)(v & 0xFF); p[1] = (unsigned char)((v >> 8) & 0xFF);
    p[2] = (unsigned char)((v >> 16) & 0xFF); p[3] = (unsigned char)((v >> 24) & 0xFF);
}

/* header: magic, version, declared length (UINT64_MAX = the real size); then the chunks; then `tail`
 * extra zero bytes not counted in the real-size declared length. */
static glb_bytes glb_build(uint32_t magic, uint32_t version, uint64_t declared, const glb_chunk* chunks, size_t count,
                           size_t tail) {
    size_t size = 12;
    for (size_t i = 0; i < count; i++) size += 8 + chunks[i].data_size;
    glb_bytes out;
    out.size = size + tail;
    out.data = calloc(1, out.size);
    assert_non_null(out.data);
    put_u32(out.data, magic);
    put_u32(out.data + 4, version);
    put_u32(out.data + 8, declared == UINT64_MAX ? (uint32_t)size : (uint32_t)declared);
    size_t p = 12;
    for (size_t i = 0; i < count; i++) {
        put_u32(out.data + p, chunks[i].length);
        put_u32(out.data + p + 4, chunks[i].type);
        if (chunks[i].data_size) memcpy(out.data + p + 8, chunks[i].data, chunks[i].data_size);
        p += 8 + chunks[i].data_size;
    }
    return out;
}

#define GLB_MAGIC 0x46546C67u

/* A JSON chunk (padded with `pad` to a multiple of 4) in static storage per call. */
typedef struct json_chunk { char text[1024]; size_t size; } json_chunk;
static void make_json_chunk(json_chunk* c, const char* json, char pad) {
    size_t n = strlen(json);
    assert_true(n + 4 < sizeof c->text);
    memcpy(c->text, json, n);
    while (n % 4) c->text[n++] = pad;
    c->size = n;
}

static glb_chunk as_chunk(const json_chunk* c) {
    glb_chunk k = {(uint32_t)c->size, CHUNK_JSON, c->text, c->size};
    return k;
}

static glb_chunk bin_chunk(const void* data, size_t size) {
    glb_chunk k = {(uint32_t)size, CHUNK_BIN, data, size};
    return k;
}

#define MINIMAL "{" ASSET "}"
#define WITH_BIN4 "{" ASSET ",\"buffers\":[{\"byteLength\":4}]}"

/* ---- F. GLB container --------------------------------------------------------------------------- */

static void test_F1(void** state) {
    (void)state;
    /* Magic present but header cut: validator code at the end of input. */
    const unsigned char cut[11] = {'g', 'l', 'T', 'F', 2, 0, 0, 0, 20, 0, 0};
    conform("F1:11", glb_case(cut, sizeof cut, GA_ERROR_INVALID_GLB, "GLB_UNEXPECTED_END_OF_HEADER", 11));
    conform("F1:4", glb_case(cut, 4, GA_ERROR_INVALID_GLB, "GLB_UNEXPECTED_END_OF_HEADER", 4));
    /* 1 byte / 0 bytes from memory are not GLB-sniffable: any clean error. */
    ts_diags d;
    ga_document* doc = NULL;
    ga_result r = ts_load_bytes("g", 1, &d, &doc);
    conform("F1:1", r != GA_SUCCESS && doc == NULL);
    r = ts_load_bytes("", 0, &d, &doc);
    conform("F1:0", r != GA_SUCCESS && doc == NULL);
    row_passed();
}

static void test_F2(void** state) {
    (void)state;
    json_chunk j;
    make_json_chunk(&j, MINIMAL, ' ');
    glb_chunk c = as_chunk(&j);
    /* A wrong magic only reaches the GLB reader when the caller says it is GLB (.glb file name); from
     * memory it is sniffed as JSON: checked through a file below. */
    glb_bytes g = glb_build(GLB_MAGIC, 1, UINT64_MAX, &c, 1, 0);
    conform("F2:v1", glb_case(g.data, g.size, GA_ERROR_INVALID_GLB, "GLB_INVALID_VERSION", 4));
    free(g.data);
    g = glb_build(GLB_MAGIC, 3, UINT64_MAX, &c, 1, 0);
    conform("F2:v3", glb_case(g.data, g.size, GA_ERROR_INVALID_GLB, "GLB_INVALID_VERSION", 4));
    free(g.data);

    g = glb_build(0x46546C66u, 2, UINT64_MAX, &c, 1, 0);
    char dir[] = "/tmp/ga_catF2_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char* path = ts_format("%s/bad.glb", dir);
    FILE* f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(g.data, 1, g.size, f), g.size);
    fclose(f);
    ts_diags d;
    memset(&d, 0, sizeof d);
    ga_load_options o;
    memset(&o, 0, sizeof o);
    o.diagnostic = ts_collect;
    o.diagnostic_user = &d;
    ga_document* doc = NULL;
    ga_result r = ga_load_file(&o, path, &doc);
    if (r != GA_ERROR_INVALID_GLB || !ts_has_offset(&d, "GLB_INVALID_MAGIC", 0)) ts_print(&d);
    conform("F2:magic", r == GA_ERROR_INVALID_GLB && ts_has_offset(&d, "GLB_INVALID_MAGIC", 0) && doc == NULL);
    ga_document_free(doc);
    remove(path);
    rmdir(dir);
    free(path);
    free(g.data);
    row_passed();
}

static void test_F3(void** state) {
    (void)state;
    json_chunk j;
    make_json_chunk(&j, MINIMAL, ' ');
    glb_chunk c = as_chunk(&j);
    size_t real = 12 + 8 + j.size;
    /* Declared longer than the file: the chunk walk ends at the real end. */
    glb_bytes g = glb_build(GLB_MAGIC, 2, real + 8, &c, 1, 0);
    conform("F3:longer", glb_case(g.data, g.size, GA_ERROR_INVALID_GLB, "GLB_LENGTH_MISMATCH", (int64_t)real));
    free(g.data);
    /* Declared < 20: 12 and 0 get GLB_LENGTH_TOO_SMALL (validator: length <= header); 16 is still an
     * error through the chunk/length checks. */
    g = glb_build(GLB_MAGIC, 2, 12, &c, 1, 0);
    conform("F3:12", glb_case(g.data, g.size, GA_ERROR_INVALID_GLB, "GLB_LENGTH_TOO_SMALL", 8));
    free(g.data);
    g = glb_build(GLB_MAGIC, 2, 0, &c, 1, 0);
    conform("F3:0", glb_case(g.data, g.size, GA_ERROR_INVALID_GLB, "GLB_LENGTH_TOO_SMALL", 8));
    free(g.data);
    g = glb_build(GLB_MAGIC, 2, 16, &c, 1, 0);
    conform("F3:16", glb_case(g.data, g.size, GA_ERROR_INVALID_GLB, "GLB_CHUNK_TOO_BIG", 12));
    free(g.data);
    /* 0xFFFFFFF0 on a ~48-byte file: must not allocate from it (K1 measures the heap). */
    g = glb_build(GLB_MAGIC, 2, 0xFFFFFFF0u, &c, 1, 0);
    conform("F3:huge", glb_case(g.data, g.size, GA_ERROR_INVALID_GLB, "GLB_LENGTH_MISMATCH", (int64_t)real));
    free(g.data);
    row_passed();
}

static void test_F4(void** state) {
    (void)state;
    json_chunk j;
    make_json_chunk(&j, MINIMAL, ' ');
    glb_chunk c = as_chunk(&j);
    c.length = 0xFFFFFFFFu;
    glb_bytes g = glb_build(GLB_MAGIC, 2, UINT64_MAX, &c, 1, 0);
    ts_diags d;
    int ok = check_bytes(g.data, g.size, GA_ERROR_INVALID_GLB, "GLB_CHUNK_TOO_BIG", NULL, 12, &d) &&
             ts_has_offset(&d, "GLB_UNEXPECTED_END_OF_CHUNK_DATA", (int64_t)g.size);
    conform("F4:ffffffff", ok);
    free(g.data);
    /* Longer than the remaining bytes by 8. */
    c.length = (uint32_t)j.size + 8;
    g = glb_build(GLB_MAGIC, 2, UINT64_MAX, &c, 1, 0);
    ok = check_bytes(g.data, g.size, GA_ERROR_INVALID_GLB, "GLB_CHUNK_TOO_BIG", NULL, 12, &d) &&
         ts_has_offset(&d, "GLB_UNEXPECTED_END_OF_CHUNK_DATA", (int64_t)g.size);
    conform("F4:remaining", ok);
    free(g.data);
    /* A second chunk whose length would wrap a 32-bit position + length sum. */
    glb_chunk two[2] = {as_chunk(&j), {0xFFFFFFF8u, CHUNK_BIN, "\0\0\0\0", 4}};
    g = glb_build(GLB_MAGIC, 2, UINT64_MAX, two, 2, 0);
    ok = check_bytes(g.data, g.size, GA_ERROR_INVALID_GLB, "GLB_CHUNK_TOO_BIG", NULL, (int64_t)(20 + j.size), &d);
    conform("F4:wrap", ok);
    free(g.data);
    row_passed();
}

static void test_F5(void** state) {
    (void)state;
    json_chunk j;
    make_json_chunk(&j, MINIMAL, ' ');
    glb_chunk two[2] = {as_chunk(&j), {4, CHUNK_BIN, NULL, 0}};
    glb_bytes g = glb_build(GLB_MAGIC, 2, UINT64_MAX, two, 1, 4);   /* 4 stray bytes = half a chunk header */
    put_u32(g.data + 8, (uint32_t)g.size);
    put_u32(g.data + g.size - 4, 4);
    conform("F5:half", glb_case(g.data, g.size, GA_ERROR_INVALID_GLB, "GLB_UNEXPECTED_END_OF_CHUNK_HEADER", (int64_t)g.size));
    free(g.data);
    row_passed();
}

static void test_F6(void** state) {
    (void)state;
    const char* json = MINIMAL "  ";   /* 29 bytes */
    glb_chunk c = {(uint32_t)strlen(json), CHUNK_JSON, json, strlen(json)};
    glb_bytes g = glb_build(GLB_MAGIC, 2, UINT64_MAX, &c, 1, 0);
    conform("F6:json", glb_case(g.data, g.size, GA_ERROR_INVALID_GLB, "GLB_CHUNK_LENGTH_UNALIGNED", 12));
    free(g.data);
    row_passed();
}

static void test_F7(void** state) {
    (void)state;
    glb_chunk c = {0, CHUNK_JSON, NULL, 0};
    glb_bytes g = glb_build(GLB_MAGIC, 2, UINT64_MAX, &c, 1, 0);
    conform("F7:empty", glb_case(g.data, g.size, GA_ERROR_INVALID_GLB, "GLB_EMPTY_CHUNK", 12));
    free(g.data);
    row_passed();
}

static void test_F8(void** state) {
    (void)state;
    json_chunk j;
    make_json_chunk(&j, WITH_BIN4, ' ');
    const unsigned char four[4] = {1, 2, 3, 4};
    glb_chunk json = as_chunk(&j), bin = bin_chunk(four, 4), unknown = {4, 0x4B4E5558u, four, 4};
    int64_t second = (int64_t)(20 + j.size), third = second + 12;

    glb_chunk bin_first[2] = {bin, json};
    glb_bytes g = glb_build(GLB_MAGIC, 2, UINT64_MAX, bin_first, 2, 0);
    conform("F8:bin_first", glb_case(g.data, g.size, GA_ERROR_INVALID_GLB, "GLB_UNEXPECTED_FIRST_CHUNK", 12));
    free(g.data);
    glb_chunk unknown_first[2] = {unknown, json};
    g = glb_build(GLB_MAGIC, 2, UINT64_MAX, unknown_first, 2, 0);
    conform("F8:unknown_first", glb_case(g.data, g.size, GA_ERROR_INVALID_GLB, "GLB_UNEXPECTED_FIRST_CHUNK", 12));
    free(g.data);
    glb_chunk two_json[2] = {json, json};
    g = glb_build(GLB_MAGIC, 2, UINT64_MAX, two_json, 2, 0);
    conform("F8:two_json", glb_case(g.data, g.size, GA_ERROR_INVALID_GLB, "GLB_DUPLICATE_CHUNK", second));
    free(g.data);
    glb_chunk two_bin[3] = {json, bin, bin};
    g = glb_build(GLB_MAGIC, 2, UINT64_MAX, two_bin, 3, 0);
    conform("F8:two_bin", glb_case(g.data, g.size, GA_ERROR_INVALID_GLB, "GLB_DUPLICATE_CHUNK", third));
    free(g.data);
    glb_chunk misplaced[3] = {json, unknown, bin};
    g = glb_build(GLB_MAGIC, 2, UINT64_MAX, misplaced, 3, 0);
    conform("F8:bin_after_unknown", glb_case(g.data, g.size, GA_ERROR_INVALID_GLB, "GLB_UNEXPECTED_BIN_CHUNK", third));
    free(g.data);
    /* Unknown chunk after JSON + BIN: the spec says ignore it (warning only). */
    glb_chunk trailing[3] = {json, bin, unknown};
    g = glb_build(GLB_MAGIC, 2, UINT64_MAX, trailing, 3, 0);
    conform("F8:unknown_last", glb_case(g.data, g.size, GA_SUCCESS, "GLB_UNKNOWN_CHUNK_TYPE", third));
    free(g.data);
    row_passed();
}

static int glb_pointer_case(const char* json_text, const void* bin, size_t bin_size, ga_result expected, const char* code,
                            const char* pointer, int severity) {
    json_chunk j;
    make_json_chunk(&j, json_text, ' ');
    glb_chunk chunks[2] = {as_chunk(&j), bin_chunk(bin, bin_size)};
    glb_bytes g = glb_build(GLB_MAGIC, 2, UINT64_MAX, chunks, bin ? 2 : 1, 0);
    ts_diags d;
    int ok = check_bytes(g.data, g.size, expected, code, pointer, -1, &d);
    if (ok && severity >= 0) {
        int seen = 0;
        for (size_t i = 0; i < d.count; i++)
            if (strcmp(d.items[i].code, code) == 0 && d.items[i].severity == severity) seen = 1;
        if (!seen) { printf("%s has the wrong severity\n", code); ts_print(&d); }
        ok = seen;
    }
    free(g.data);
    return ok;
}

static void test_F9(void** state) {
    (void)state;
    const unsigned char bytes[8] = {0};
    conform("F9:missing_bin", glb_pointer_case(WITH_BIN4, NULL, 0, GA_ERROR_INVALID_GLB, "BUFFER_MISSING_GLB_DATA", "/buffers/0", 0));
    conform("F9:short_bin", glb_pointer_case("{" ASSET ",\"buffers\":[{\"byteLength\":8}]}", bytes, 4, GA_ERROR_INVALID_DATA,
                                             "BUFFER_BYTE_LENGTH_MISMATCH", "/buffers/0", 0));
    conform("F9:long_bin", glb_pointer_case(WITH_BIN4, bytes, 8, GA_SUCCESS, "BUFFER_GLB_CHUNK_TOO_BIG", "/buffers/0", 1));
    row_passed();
}

static void test_F10(void** state) {
    (void)state;
    json_chunk j;
    make_json_chunk(&j, MINIMAL "  ", '\0');   /* 29 bytes + 3 NULs */
    glb_chunk c = as_chunk(&j);
    glb_bytes g = glb_build(GLB_MAGIC, 2, UINT64_MAX, &c, 1, 0);
    conform("F10:nul_padding", glb_case(g.data, g.size, GA_ERROR_INVALID_JSON, "INVALID_JSON", -1));
    free(g.data);
    row_passed();
}

static void test_F11(void** state) {
    (void)state;
    json_chunk j;
    make_json_chunk(&j, MINIMAL, ' ');
    glb_chunk c = as_chunk(&j);
    glb_bytes g = glb_build(GLB_MAGIC, 2, UINT64_MAX, &c, 1, 8);
    conform("F11:extra", glb_case(g.data, g.size, GA_SUCCESS, "GLB_EXTRA_DATA", (int64_t)(g.size - 8)));
    free(g.data);
    row_passed();
}

static void test_F12(void** state) {
    (void)state;
    const unsigned char bytes[4] = {9, 8, 7, 6};
    char* uri = ts_data_uri(bytes, 4);
    char* json = ts_format("{" ASSET ",\"buffers\":[{\"uri\":\"%s\",\"byteLength\":4}]}", uri);
    conform("F12:data_uri", glb_pointer_case(json, NULL, 0, GA_SUCCESS, "DATA_URI_GLB", "/buffers/0/uri", 1));
    free(json);
    free(uri);
    /* External file next to the (memory) GLB. */
    char dir[] = "/tmp/ga_catF12_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char* bin_path = ts_format("%s/x.bin", dir);
    FILE* f = fopen(bin_path, "wb");
    assert_non_null(f);
    fwrite(bytes, 1, 4, f);
    fclose(f);
    json_chunk j;
    make_json_chunk(&j, "{" ASSET ",\"buffers\":[{\"uri\":\"x.bin\",\"byteLength\":4}]}", ' ');
    glb_chunk c = as_chunk(&j);
    glb_bytes g = glb_build(GLB_MAGIC, 2, UINT64_MAX, &c, 1, 0);
    ts_diags d;
    memset(&d, 0, sizeof d);
    ga_load_options o;
    memset(&o, 0, sizeof o);
    o.diagnostic = ts_collect;
    o.diagnostic_user = &d;
    ga_document* doc = NULL;
    ga_result r = ga_load_memory(&o, g.data, g.size, dir, &doc);
    int ok = r == GA_SUCCESS && ts_has_at(&d, "URI_GLB", "/buffers/0/uri") && doc->buffers[0].data &&
             doc->buffers[0].data[3] == 6;
    if (!ok) ts_print(&d);
    conform("F12:external", ok);
    ga_document_free(doc);
    free(g.data);
    remove(bin_path);
    rmdir(dir);
    free(bin_path);
    row_passed();
}

/* ---- G. Data URIs ------------------------------------------------------------------------------- */

static char* buffer_json(const char* uri, const char* byte_length, const char* rest) {
    return ts_format("{" ASSET ",\"buffers\":[{\"uri\":\"%s\",\"byteLength\":%s}]%s}", uri, byte_length, rest);
}

static int uri_case(const char* uri, const char* byte_length, ga_result expected, const char* code, const char* pointer) {
    char* json = buffer_json(uri, byte_length, "");
    int ok = json_case(json, expected, code, pointer);
    free(json);
    return ok;
}

static void test_G1(void** state) {
    (void)state;
    conform("G1:png", uri_case("data:image/png;base64,AAAA", "3", GA_ERROR_INVALID_GLTF, "BUFFER_DATA_URI_MIME_TYPE_INVALID",
                               "/buffers/0/uri"));
    row_passed();
}

static void test_G2(void** state) {
    (void)state;
    conform("G2:AA=A", uri_case("data:application/octet-stream;base64,AA=A", "1", GA_ERROR_INVALID_GLTF, "INVALID_URI", "/buffers/0/uri"));
    conform("G2:A===", uri_case("data:application/octet-stream;base64,A===", "1", GA_ERROR_INVALID_GLTF, "INVALID_URI", "/buffers/0/uri"));
    conform("G2:mod1", uri_case("data:application/octet-stream;base64,AAAAA", "3", GA_ERROR_INVALID_GLTF, "INVALID_URI", "/buffers/0/uri"));
    conform("G2:;;base64", uri_case("data:application/octet-stream;;base64,AAAA", "3", GA_ERROR_INVALID_GLTF, "INVALID_URI",
                                    "/buffers/0/uri"));
    row_passed();
}

static void test_G3(void** state) {
    (void)state;
    conform("G3:space", uri_case("data:application/octet-stream;base64,AAAA AAAA", "6", GA_ERROR_INVALID_GLTF, "INVALID_URI",
                                 "/buffers/0/uri"));
    conform("G3:newline", uri_case("data:application/octet-stream;base64,AAAA\\nAAAA", "6", GA_ERROR_INVALID_GLTF, "INVALID_URI",
                                   "/buffers/0/uri"));
    row_passed();
}

static void test_G4(void** state) {
    (void)state;
    const unsigned char bytes[4] = {1, 2, 3, 4};
    char* uri = ts_data_uri(bytes, 4);
    char* json = buffer_json(uri, "18446744073709551615", "");
    counting c;
    ts_diags d;
    ga_result r = counted_load(json, strlen(json), NULL, &c, &d);
    int ok = r == GA_ERROR_INVALID_DATA && ts_has_at(&d, "BUFFER_BYTE_LENGTH_MISMATCH", "/buffers/0") && c.peak < MIB;
    if (!ok) { printf("G4: %s, peak %zu bytes\n", ga_result_string(r), c.peak); ts_print(&d); }
    conform("G4:huge_length", ok);
    free(json);
    free(uri);
    row_passed();
}

static void test_G5(void** state) {
    (void)state;
    const unsigned char bytes[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    char* uri = ts_data_uri(bytes, 8);
    char* json = buffer_json(uri, "6", ",\"bufferViews\":[{\"buffer\":0,\"byteLength\":6}]");
    ga_document* doc = NULL;
    ts_diags d;
    ga_result r = ts_load_json(json, &d, &doc);
    int ok = r == GA_SUCCESS && doc->buffers[0].byte_length == 6 && doc->buffer_views[0].data[5] == 6;
    if (!ok) ts_print(&d);
    conform("G5:accept", ok);
    ga_document_free(doc);
    free(json);
    /* A view past byteLength (but inside the decoded bytes) is refused. */
    json = buffer_json(uri, "6", ",\"bufferViews\":[{\"buffer\":0,\"byteLength\":8}]");
    conform("G5:view_limited", json_case(json, GA_ERROR_INVALID_GLTF, "BUFFER_VIEW_TOO_LONG", "/bufferViews/0/byteLength"));
    free(json);
    free(uri);
    row_passed();
}

static void test_G6(void** state) {
    (void)state;
    char* json = buffer_json("data:application/octet-stream,%00%FF", "2", "");
    ga_document* doc = NULL;
    ts_diags d;
    ga_result r = ts_load_json(json, &d, &doc);
    int decoded = r == GA_SUCCESS && doc->buffers[0].data && doc->buffers[0].data[0] == 0 && doc->buffers[0].data[1] == 0xFF;
    int refused = r != GA_SUCCESS && doc == NULL && d.errors > 0;
    if (!decoded && !refused) ts_print(&d);
    printf("G6: %s\n", decoded ? "percent-decoded" : ga_result_string(r));
    conform("G6:percent", decoded || refused);
    ga_document_free(doc);
    free(json);
    row_passed();
}

static void test_G7(void** state) {
    (void)state;
    /* 6 MiB payload: loads, and peak heap stays below payload + decoded (no second copy of the JSON). */
    size_t payload = 6 * MIB;
    unsigned char* bytes = calloc(1, payload);
    assert_non_null(bytes);
    for (size_t i = 0; i < payload; i++) bytes[i] = (unsigned char)(i * 7u);
    char* uri = ts_data_uri(bytes, payload);
    char* length = ts_format("%zu", payload);
    char* json = buffer_json(uri, length, "");
    size_t json_size = strlen(json);
    counting c;
    ts_diags d;
    ga_result r = counted_load(json, json_size, NULL, &c, &d);
    int ok = r == GA_SUCCESS && c.peak < json_size;
    printf("G7: %s, JSON %zu bytes, peak heap %zu bytes\n", ga_result_string(r), json_size, c.peak);
    conform("G7:no_copy", ok);
    /* The input-size limit refuses it up front. */
    ga_limits limits;
    memset(&limits, 0, sizeof limits);
    limits.max_json_bytes = MIB;
    r = counted_load(json, json_size, &limits, &c, &d);
    ok = r == GA_ERROR_LIMIT_EXCEEDED && c.peak < MIB;
    if (!ok) { printf("G7 limit: %s peak %zu\n", ga_result_string(r), c.peak); ts_print(&d); }
    conform("G7:limit", ok);
    free(json);
    free(length);
    free(uri);
    free(bytes);
    row_passed();
}

/* ---- H. External file URIs ---------------------------------------------------------------------- */

/* base/            secret.bin (outside the asset folder)
 * base/asset/      model.gltf, ok.bin (4 bytes), short.bin (2 bytes), sub/x.bin */
typedef struct h_env { char base[64]; char* asset; } h_env;

static void write_file(const char* path, const void* data, size_t size) {
    FILE* f = fopen(path, "wb");
    assert_non_null(f);
    if (size) assert_int_equal(fwrite(data, 1, size, f), size);
    assert_int_equal(fclose(f), 0);
}

static const unsigned char h_bytes[4] = {0x11, 0x22, 0x33, 0x44};

static void h_setup(h_env* e) {
    snprintf(e->base, sizeof e->base, "/tmp/ga_catH_XXXXXX");
    assert_non_null(mkdtemp(e->base));
    e->asset = ts_format("%s/asset", e->base);
    assert_int_equal(mkdir(e->asset, 0700), 0);
    char* p = ts_format("%s/secret.bin", e->base); write_file(p, h_bytes, 4); free(p);
    p = ts_format("%s/ok.bin", e->asset); write_file(p, h_bytes, 4); free(p);
    p = ts_format("%s/short.bin", e->asset); write_file(p, h_bytes, 2); free(p);
    p = ts_format("%s/sub", e->asset); assert_int_equal(mkdir(p, 0700), 0); free(p);
    p = ts_format("%s/sub/x.bin", e->asset); write_file(p, h_bytes, 4); free(p);
}

static void h_teardown(h_env* e) {
    char* cmd = ts_format("rm -rf '%s'", e->base);   /* our own mkdtemp folder */
    assert_int_equal(system(cmd), 0);
    free(cmd);
    free(e->asset);
}

/* Writes asset/model.gltf with one buffer (uri already JSON-escaped) and loads it with ga_load_file. */
static ga_result h_load(const h_env* e, const char* uri, const char* byte_length, const ga_load_options* options,
                        ts_diags* d, ga_document** doc) {
    char* json = buffer_json(uri, byte_length, "");
    char* path = ts_format("%s/model.gltf", e->asset);
    write_file(path, json, strlen(json));
    ga_load_options o;
    if (options) o = *options; else memset(&o, 0, sizeof o);
    memset(d, 0, sizeof *d);
    o.diagnostic = ts_collect;
    o.diagnostic_user = d;
    *doc = NULL;
    ga_result r = ga_load_file(&o, path, doc);
    free(path);
    free(json);
    return r;
}

static int h_case(const h_env* e, const char* uri, const char* byte_length, ga_result expected, const char* code,
                  const char* pointer) {
    ts_diags d;
    ga_document* doc = NULL;
    ga_result r = h_load(e, uri, byte_length, NULL, &d, &doc);
    int ok = r == expected && (!code || ts_has_at(&d, code, pointer)) && (r == GA_SUCCESS) == (doc != NULL);
    if (ok && r == GA_SUCCESS) ok = doc->buffers[0].data && doc->buffers[0].data[0] == 0x11;
    if (!ok) {
        printf("uri %s: %s, wanted %s with %s at %s\n", uri, ga_result_string(r), ga_result_string(expected),
               code ? code : "-", pointer ? pointer : "-");
        ts_print(&d);
    }
    ga_document_free(doc);
    return ok;
}

#define OUTSIDE(e, uri) h_case(e, uri, "4", GA_ERROR_PATH_POLICY, "URI_OUTSIDE_BASE_DIR", "/buffers/0/uri")
#define ABSOLUTE(e, uri) h_case(e, uri, "4", GA_ERROR_PATH_POLICY, "URI_ABSOLUTE_OR_SCHEME", "/buffers/0/uri")

typedef struct h_reader_log { char uri[256]; int calls; } h_reader_log;

static ga_result h_reader(void* user, const ga_allocator* alloc, const char* base_dir, const char* uri_path,
                          uint64_t max_size, void** data, size_t* size) {
    (void)base_dir; (void)max_size;
    h_reader_log* log = (h_reader_log*)user;
    log->calls++;
    snprintf(log->uri, sizeof log->uri, "%s", uri_path);
    *data = alloc->alloc ? alloc->alloc(alloc->user, 4) : malloc(4);
    if (!*data) return GA_ERROR_OUT_OF_MEMORY;
    memcpy(*data, h_bytes, 4);
    *size = 4;
    return GA_SUCCESS;
}

static void test_H1(void** state) {
    (void)state;
    h_env e;
    h_setup(&e);
    conform("H1:ok", h_case(&e, "ok.bin", "4", GA_SUCCESS, NULL, NULL));
    conform("H1:passwd", OUTSIDE(&e, "../../../../../../etc/passwd"));
    conform("H1:sibling", OUTSIDE(&e, "../secret.bin"));
    conform("H1:inner", OUTSIDE(&e, "sub/../../secret.bin"));
    conform("H1:back_in", h_case(&e, "sub/../ok.bin", "4", GA_SUCCESS, NULL, NULL));
    /* Opt-in: allow_any_uri hands the escaping URI to a custom reader. */
    h_reader_log log;
    memset(&log, 0, sizeof log);
    ga_load_options o;
    memset(&o, 0, sizeof o);
    o.allow_any_uri = 1;
    o.read_file = h_reader;
    o.read_file_user = &log;
    ts_diags d;
    ga_document* doc = NULL;
    ga_result r = h_load(&e, "../secret.bin", "4", &o, &d, &doc);
    if (r != GA_SUCCESS) ts_print(&d);
    conform("H1:opt_in", r == GA_SUCCESS && log.calls == 1 && strstr(log.uri, "secret.bin") != NULL);
    ga_document_free(doc);
    h_teardown(&e);
    row_passed();
}

static void test_H2(void** state) {
    (void)state;
    h_env e;
    h_setup(&e);
    conform("H2:%2F", OUTSIDE(&e, "..%2F..%2Fetc%2Fpasswd"));
    conform("H2:%2e%2e", OUTSIDE(&e, "%2e%2e/secret.bin"));
    conform("H2:%2E%2E%5C", OUTSIDE(&e, "%2E%2E%5Csecret.bin"));
    conform("H2:encoded_ok", h_case(&e, "%6Fk.bin", "4", GA_SUCCESS, NULL, NULL));
    h_teardown(&e);
    row_passed();
}

static void test_H3(void** state) {
    (void)state;
    h_env e;
    h_setup(&e);
    conform("H3:/etc", ABSOLUTE(&e, "/etc/passwd"));
    conform("H3:drive", ABSOLUTE(&e, "C:\\\\x.bin"));
    conform("H3:unc", ABSOLUTE(&e, "\\\\\\\\server\\\\share\\\\x"));
    conform("H3:file", ABSOLUTE(&e, "file:///etc/passwd"));
    conform("H3:http", ABSOLUTE(&e, "http://example.com/x.bin"));
    char* abs_ok = ts_format("%s/ok.bin", e.asset);   /* absolute even when it points inside */
    conform("H3:abs_inside", ABSOLUTE(&e, abs_ok));
    free(abs_ok);
    h_teardown(&e);
    row_passed();
}

static void test_H4(void** state) {
    (void)state;
    h_env e;
    h_setup(&e);
    char* p = ts_format("%s/a.bin", e.asset);
    write_file(p, h_bytes, 4);
    free(p);
    ts_diags d;
    ga_document* doc = NULL;
    ga_result r = h_load(&e, "a.bin%00.png", "4", NULL, &d, &doc);
    if (r == GA_SUCCESS) ts_print(&d);
    conform("H4:nul", r != GA_SUCCESS && doc == NULL && d.errors > 0);
    printf("H4: %s (%s)\n", ga_result_string(r), d.count ? d.items[0].code : "-");
    ga_document_free(doc);
    h_teardown(&e);
    row_passed();
}

static void test_H5(void** state) {
    (void)state;
    h_env e;
    h_setup(&e);
    conform("H5:dotdot", OUTSIDE(&e, "..\\\\..\\\\x.bin"));
    conform("H5:sibling", OUTSIDE(&e, "..\\\\secret.bin"));
    conform("H5:separator", h_case(&e, "sub\\\\x.bin", "4", GA_SUCCESS, NULL, NULL));
    h_teardown(&e);
    row_passed();
}

static void test_H6(void** state) {
    (void)state;
    h_env e;
    h_setup(&e);
    ts_diags d;
    ga_document* doc = NULL;
    ga_result r = h_load(&e, "", "4", NULL, &d, &doc);
    conform("H6:empty", r != GA_SUCCESS && doc == NULL && d.errors > 0);
    printf("H6 empty uri: %s (%s)\n", ga_result_string(r), d.count ? d.items[0].code : "-");
    ga_document_free(doc);
    conform("H6:dir", h_case(&e, "sub", "4", GA_ERROR_IO, "IO_ERROR", "/buffers/0/uri"));
    conform("H6:dir_slash", h_case(&e, "sub/", "4", GA_ERROR_IO, "IO_ERROR", "/buffers/0/uri"));
    char* fifo = ts_format("%s/pipe.bin", e.asset);
    if (mkfifo(fifo, 0600) == 0) conform("H6:fifo", h_case(&e, "pipe.bin", "4", GA_ERROR_IO, "IO_ERROR", "/buffers/0/uri"));
    free(fifo);
    conform("H6:dev_zero", ABSOLUTE(&e, "/dev/zero"));
    char* link = ts_format("%s/zero.bin", e.asset);
    if (symlink("/dev/zero", link) == 0) conform("H6:link_dev_zero", OUTSIDE(&e, "zero.bin"));
    free(link);
    h_teardown(&e);
    row_passed();
}

static void test_H7(void** state) {
    (void)state;
    h_env e;
    h_setup(&e);
    char* target = ts_format("%s/secret.bin", e.base);
    char* link = ts_format("%s/link.bin", e.asset);
    assert_int_equal(symlink(target, link), 0);
    conform("H7:file_link", OUTSIDE(&e, "link.bin"));
    char* dir_link = ts_format("%s/up", e.asset);
    assert_int_equal(symlink(e.base, dir_link), 0);
    conform("H7:dir_link", OUTSIDE(&e, "up/secret.bin"));
    /* A link that stays inside is fine. */
    char* inner = ts_format("%s/inner.bin", e.asset);
    assert_int_equal(symlink("ok.bin", inner), 0);
    conform("H7:inner_link", h_case(&e, "inner.bin", "4", GA_SUCCESS, NULL, NULL));
    free(inner);
    free(dir_link);
    free(link);
    free(target);
    h_teardown(&e);
    row_passed();
}

static void test_H8(void** state) {
    (void)state;
    h_env e;
    h_setup(&e);
    char* p = ts_format("%s/a`touch x`.bin", e.asset); write_file(p, h_bytes, 4); free(p);
    p = ts_format("%s/$HOME", e.asset); assert_int_equal(mkdir(p, 0700), 0); free(p);
    p = ts_format("%s/$HOME/x", e.asset); write_file(p, h_bytes, 4); free(p);
    p = ts_format("%s/~", e.asset); assert_int_equal(mkdir(p, 0700), 0); free(p);
    p = ts_format("%s/~/x", e.asset); write_file(p, h_bytes, 4); free(p);
    conform("H8:backtick", h_case(&e, "a`touch x`.bin", "4", GA_SUCCESS, NULL, NULL));
    conform("H8:$HOME", h_case(&e, "$HOME/x", "4", GA_SUCCESS, NULL, NULL));
    conform("H8:tilde", h_case(&e, "~/x", "4", GA_SUCCESS, NULL, NULL));
    struct stat st;
    p = ts_format("%s/x", e.asset);
    conform("H8:no_exec", stat(p, &st) != 0 && stat("x", &st) != 0);
    free(p);
    h_teardown(&e);
    row_passed();
}

static void test_H9(void** state) {
    (void)state;
    h_env e;
    h_setup(&e);
    conform("H9:missing", h_case(&e, "missing.bin", "4", GA_ERROR_IO, "IO_ERROR", "/buffers/0/uri"));
    conform("H9:short", h_case(&e, "short.bin", "4", GA_ERROR_INVALID_DATA, "BUFFER_BYTE_LENGTH_MISMATCH", "/buffers/0"));
    /* A sparse 64 MiB file for byteLength 16: load it, reading (about) byteLength bytes only. */
    char* big = ts_format("%s/big.bin", e.asset);
    write_file(big, h_bytes, 4);
    assert_int_equal(truncate(big, (off_t)(64 * MIB)), 0);
    counting c;
    memset(&c, 0, sizeof c);
    ga_load_options o;
    memset(&o, 0, sizeof o);
    o.allocator.alloc = counting_alloc;
    o.allocator.free = counting_free;
    o.allocator.user = &c;
    ts_diags d;
    ga_document* doc = NULL;
    ga_result r = h_load(&e, "big.bin", "16", &o, &d, &doc);
    printf("H9 64 MiB file, byteLength 16: %s, peak heap %zu bytes\n", ga_result_string(r), c.peak);
    conform("H9:big_read_bytelength", r == GA_SUCCESS && c.peak < MIB);
    ga_document_free(doc);
    /* 10 GB (sparse) for byteLength 16. */
    if (truncate(big, (off_t)10000000000LL) == 0) {
        memset(&c, 0, sizeof c);
        r = h_load(&e, "big.bin", "16", &o, &d, &doc);
        printf("H9 10 GB file, byteLength 16: %s, peak heap %zu bytes\n", ga_result_string(r), c.peak);
        if (r != GA_SUCCESS) assert_null(doc);
        conform("H9:10GB", r == GA_SUCCESS && c.peak < MIB);
        ga_document_free(doc);
    }
    free(big);
    h_teardown(&e);
    row_passed();
}

/* ---- I. Node graph ------------------------------------------------------------------------------ */

#include <pthread.h>

static void test_I1(void** state) {
    (void)state;
    conform("I1:self", json_case("{" ASSET ",\"nodes\":[{\"children\":[0]}]}", GA_ERROR_INVALID_GLTF, "NODE_LOOP", "/nodes/0"));
    conform("I1:two", json_case("{" ASSET ",\"nodes\":[{\"children\":[1]},{\"children\":[0]}]}", GA_ERROR_INVALID_GLTF, "NODE_LOOP",
                                "/nodes/0"));
    /* 1000-node ring. */
    size_t n = 1000;
    size_t cap = n * 24 + 64, len = 0;
    char* json = malloc(cap);
    assert_non_null(json);
    len += (size_t)snprintf(json + len, cap - len, "{" ASSET ",\"nodes\":[");
    for (size_t i = 0; i < n; i++)
        len += (size_t)snprintf(json + len, cap - len, "%s{\"children\":[%zu]}", i ? "," : "", (i + 1) % n);
    snprintf(json + len, cap - len, "]}");
    conform("I1:ring", json_case(json, GA_ERROR_INVALID_GLTF, "NODE_LOOP", "/nodes/0"));
    free(json);
    row_passed();
}

static void test_I2(void** state) {
    (void)state;
    conform("I2:two_parents", json_case("{" ASSET ",\"nodes\":[{\"children\":[2]},{\"children\":[2]},{}]}", GA_ERROR_INVALID_GLTF,
                                        "NODE_PARENT_OVERRIDE", "/nodes/1/children/0"));
    row_passed();
}

static void test_I3(void** state) {
    (void)state;
    ts_diags d;
    const char* json = "{" ASSET ",\"nodes\":[{\"children\":[1,1]},{}]}";
    int ok = check_bytes(json, strlen(json), GA_ERROR_INVALID_GLTF, "DUPLICATE_ELEMENTS", "/nodes/0/children/1", -1, &d);
    conform("I3:duplicate_child", ok);
    row_passed();
}

static void test_I4(void** state) {
    (void)state;
    conform("I4:non_root", json_case("{" ASSET ",\"nodes\":[{\"children\":[1]},{}],\"scenes\":[{\"nodes\":[1]}]}", GA_ERROR_INVALID_GLTF,
                                     "SCENE_NON_ROOT_NODE", "/scenes/0/nodes/0"));
    conform("I4:dup_root", json_case("{" ASSET ",\"nodes\":[{}],\"scenes\":[{\"nodes\":[0,0]}]}", GA_ERROR_INVALID_GLTF,
                                     "DUPLICATE_ELEMENTS", "/scenes/0/nodes/1"));
    row_passed();
}

typedef struct chain_job { size_t n; int ok; size_t peak; size_t json_size; } chain_job;

/* Loads, builds and poses an n-node chain (each node translated by x+1). Runs on a 256 KiB stack. */
static void* chain_run(void* arg) {
    chain_job* job = (chain_job*)arg;
    size_t cap = job->n * 64 + 128, len = 0;
    char* json = malloc(cap);
    if (!json) return NULL;
    len += (size_t)snprintf(json + len, cap - len, "{" ASSET ",\"scenes\":[{\"nodes\":[0]}],\"nodes\":[");
    for (size_t i = 0; i < job->n; i++) {
        if (i + 1 < job->n) len += (size_t)snprintf(json + len, cap - len, "%s{\"children\":[%zu],\"translation\":[1,0,0]}", i ? "," : "", i + 1);
        else len += (size_t)snprintf(json + len, cap - len, ",{\"translation\":[1,0,0]}");
    }
    snprintf(json + len, cap - len, "]}");
    job->json_size = strlen(json);
    counting c;
    memset(&c, 0, sizeof c);
    ga_load_options o;
    memset(&o, 0, sizeof o);
    o.allocator.alloc = counting_alloc;
    o.allocator.free = counting_free;
    o.allocator.user = &c;
    ga_document* doc = NULL;
    ga_rig* rig = NULL;
    if (ga_load_memory(&o, json, job->json_size, NULL, &doc) == GA_SUCCESS && ga_rig_create(doc, NULL, &rig) == GA_SUCCESS) {
        size_t bytes = ga_pose_bytes(rig);
        void* memory = aligned_alloc(16, (bytes + 15) & ~(size_t)15);
        float* world = malloc(16 * sizeof(float) * job->n);
        ga_pose pose;
        if (memory && world && ga_pose_init(rig, memory, bytes, &pose) == GA_SUCCESS) {
            ga_pose_world(rig, &pose, world);
            int32_t last = ga_rig_node_slot(rig, (uint32_t)(job->n - 1));
            job->ok = last >= 0 && world[16 * (size_t)last + 12] == (float)job->n;
        }
        free(world);
        free(memory);
    }
    job->peak = c.peak;
    ga_rig_free(rig);
    ga_document_free(doc);
    free(json);
    return NULL;
}

static void test_I5(void** state) {
    (void)state;
    size_t sizes[2] = {100000, 1000000};
    for (int i = 0; i < 2; i++) {
        chain_job job = {sizes[i], 0, 0, 0};
        pthread_attr_t attr;
        pthread_t thread;
        assert_int_equal(pthread_attr_init(&attr), 0);
        assert_int_equal(pthread_attr_setstacksize(&attr, 256 * 1024), 0);
        assert_int_equal(pthread_create(&thread, &attr, chain_run, &job), 0);
        assert_int_equal(pthread_join(thread, NULL), 0);
        pthread_attr_destroy(&attr);
        printf("I5: %zu-node chain on a 256 KiB stack: %s, JSON %zu bytes, load peak %zu bytes\n", job.n, job.ok ? "ok" : "FAILED",
               job.json_size, job.peak);
        conform(i == 0 ? "I5:1e5" : "I5:1e6", job.ok);
    }
    row_passed();
}

/* ---- document builder: accessors over one data: URI buffer ------------------------------------- */

typedef struct acc_spec {
    const void* data; size_t bytes;   /* element data */
    int component; const char* type; uint32_t count;
    const char* extra;                /* e.g. ",\"min\":[0],\"max\":[1]" or "" */
} acc_spec;

/* {"asset", buffers, bufferViews, accessors <rest>} */
static char* build_doc(const acc_spec* accs, size_t n, const char* rest) {
    size_t total = 0;
    for (size_t i = 0; i < n; i++) total += (accs[i].bytes + 3) & ~(size_t)3;
    unsigned char* bin = calloc(1, total ? total : 4);
    assert_non_null(bin);
    char* views = ts_format("");
    char* list = ts_format("");
    size_t at = 0;
    for (size_t i = 0; i < n; i++) {
        memcpy(bin + at, accs[i].data, accs[i].bytes);
        char* v = ts_format("%s%s{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":%zu}", views, i ? "," : "", at, accs[i].bytes);
        char* a = ts_format("%s%s{\"bufferView\":%zu,\"componentType\":%d,\"type\":\"%s\",\"count\":%u%s}", list, i ? "," : "", i,
                            accs[i].component, accs[i].type, accs[i].count, accs[i].extra ? accs[i].extra : "");
        free(views); free(list);
        views = v; list = a;
        at += (accs[i].bytes + 3) & ~(size_t)3;
    }
    char* uri = ts_data_uri(bin, total ? total : 4);
    char* json = ts_format("{" ASSET ",\"buffers\":[{\"uri\":\"%s\",\"byteLength\":%zu}],\"bufferViews\":[%s],\"accessors\":[%s]%s}",
                           uri, total ? total : 4, views, list, rest);
    free(uri); free(views); free(list); free(bin);
    return json;
}

static int doc_case(const acc_spec* accs, size_t n, const char* rest, ga_result expected, const char* code, const char* pointer) {
    char* json = build_doc(accs, n, rest);
    int ok = json_case(json, expected, code, pointer);
    free(json);
    return ok;
}

#define F32 5126
static const float identity16[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

static void test_I6(void** state) {
    (void)state;
    float ibm2[32];
    memcpy(ibm2, identity16, sizeof identity16);
    memcpy(ibm2 + 16, identity16, sizeof identity16);
    acc_spec one = {identity16, 64, F32, "MAT4", 1, ""};
    conform("I6:no_common_root", doc_case(&one, 0, ",\"nodes\":[{},{}],\"skins\":[{\"joints\":[0,1]}]", GA_ERROR_INVALID_GLTF,
                                          "SKIN_NO_COMMON_ROOT", "/skins/0/joints"));
    /* Reported, not blocking: the runtime never uses skin.skeleton (load policy). */
    conform("I6:skeleton", doc_case(&one, 0, ",\"nodes\":[{\"children\":[1]},{},{}],\"skins\":[{\"joints\":[1],\"skeleton\":2}]",
                                    GA_SUCCESS, "SKIN_SKELETON_INVALID", "/skins/0/skeleton"));
    conform("I6:ibm_count", doc_case(&one, 1, ",\"nodes\":[{\"children\":[1]},{}],\"skins\":[{\"joints\":[0,1],\"inverseBindMatrices\":0}]",
                                     GA_ERROR_INVALID_GLTF, "INVALID_IBM_ACCESSOR_COUNT", "/skins/0/inverseBindMatrices"));
    acc_spec mat3 = {identity16, 36, F32, "MAT3", 1, ""};
    conform("I6:ibm_format", doc_case(&mat3, 1, ",\"nodes\":[{}],\"skins\":[{\"joints\":[0],\"inverseBindMatrices\":0}]",
                                      GA_ERROR_INVALID_GLTF, "SKIN_IBM_INVALID_FORMAT", "/skins/0/inverseBindMatrices"));
    float nan_ibm[16];
    memcpy(nan_ibm, identity16, sizeof nan_ibm);
    nan_ibm[5] = NAN;
    acc_spec bad = {nan_ibm, 64, F32, "MAT4", 1, ""};
    char* json = build_doc(&bad, 1, ",\"nodes\":[{}],\"skins\":[{\"joints\":[0],\"inverseBindMatrices\":0}]");
    ts_diags d;
    ga_document* doc = NULL;
    ga_result r = ts_load_json(json, &d, &doc);
    int ok = r != GA_SUCCESS && doc == NULL && (ts_has(&d, "ACCESSOR_INVALID_IBM") || ts_has(&d, "ACCESSOR_INVALID_FLOAT"));
    if (!ok) ts_print(&d);
    conform("I6:nan_ibm", ok);
    ga_document_free(doc);
    free(json);
    row_passed();
}

static const float zero3[3] = {0, 0, 0};
#define MESH_1T ",\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"targets\":[{\"POSITION\":0}]}]}]"
#define POS_ACC {zero3, 12, F32, "VEC3", 1, ",\"min\":[0,0,0],\"max\":[0,0,0]"}

static void test_I7(void** state) {
    (void)state;
    acc_spec pos = POS_ACC;
    conform("I7:longer", doc_case(&pos, 1, MESH_1T ",\"nodes\":[{\"mesh\":0,\"weights\":[0.5,0.5]}]", GA_ERROR_INVALID_GLTF,
                                  "NODE_WEIGHTS_INVALID", "/nodes/0/weights"));
    row_passed();
}

/* ---- J. Animation semantics --------------------------------------------------------------------- */

#define TIMES(n) ",\"min\":[0],\"max\":[" #n "]"
#define ANIM(path, interp) ",\"animations\":[{\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"" path "\"}}]," \
    "\"samplers\":[{\"input\":0,\"output\":1,\"interpolation\":\"" interp "\"}]}]"
#define SAMPLER_OUT "/animations/0/channels/0/sampler"   /* validator reports output issues at the channel */
#define SAMPLER_IN "/animations/0/samplers/0/input"

/* Runtime of a loaded document: rig, clip 0, pose. */
typedef struct rt { ga_document* doc; ga_rig* rig; ga_clip* clip; void* memory; ga_pose pose; float* world; } rt;

static int rt_open_with(rt* r, const char* json, int skip_validation) {
    memset(r, 0, sizeof *r);
    ts_diags d;
    memset(&d, 0, sizeof d);
    ga_load_options o;
    memset(&o, 0, sizeof o);
    o.diagnostic = ts_collect;
    o.diagnostic_user = &d;
    o.skip_validation = skip_validation;
    if (ga_load_memory(&o, json, strlen(json), NULL, &r->doc) != GA_SUCCESS) { ts_print(&d); return 0; }
    if (ga_rig_create(r->doc, NULL, &r->rig) != GA_SUCCESS) return 0;
    if (ga_clip_create(r->doc, r->rig, 0, NULL, &r->clip) != GA_SUCCESS) return 0;
    size_t bytes = ga_pose_bytes(r->rig);
    r->memory = malloc(bytes + 16);
    r->world = malloc(16 * sizeof(float) * ga_rig_node_count(r->rig));
    if (!r->memory || !r->world) return 0;
    return ga_pose_init(r->rig, r->memory, bytes, &r->pose) == GA_SUCCESS;
}

static void rt_close(rt* r) {
    free(r->world); free(r->memory);
    ga_clip_free(r->clip); ga_rig_free(r->rig); ga_document_free(r->doc);
}

static int rt_open(rt* r, const char* json) { return rt_open_with(r, json, 0); }

/* Samples at t; returns 1 when the pose and world matrices are all finite. */
static int rt_sample(rt* r, float t) {
    ga_sample(r->clip, t, NULL, &r->pose);
    ga_pose_world(r->rig, &r->pose, r->world);
    uint32_t n = ga_rig_node_count(r->rig);
    for (uint32_t i = 0; i < 16 * n; i++) if (!isfinite(r->world[i])) return 0;
    for (uint32_t i = 0; i < 4 * n; i++) if (!isfinite(r->pose.rotations[i])) return 0;
    for (uint32_t i = 0; i < ga_rig_total_weights(r->rig); i++) if (!isfinite(r->pose.weights[i])) return 0;
    return 1;
}

static const float *slot_t(rt* r, uint32_t node) { return r->pose.translations + 3 * (size_t)ga_rig_node_slot(r->rig, node); }
static const float *slot_r(rt* r, uint32_t node) { return r->pose.rotations + 4 * (size_t)ga_rig_node_slot(r->rig, node); }

static int near(float a, float b) { return fabsf(a - b) <= 1e-4f; }

static void test_J1(void** state) {
    (void)state;
    const float t[2] = {1, 0.5f}, v[6] = {0};
    acc_spec a[2] = {{t, 8, F32, "SCALAR", 2, ",\"min\":[0.5],\"max\":[1]"}, {v, 24, F32, "VEC3", 2, ""}};
    conform("J1:decreasing", doc_case(a, 2, ",\"nodes\":[{}]" ANIM("translation", "LINEAR"), GA_ERROR_INVALID_GLTF,
                                      "ACCESSOR_ANIMATION_INPUT_NON_INCREASING", SAMPLER_IN));
    const float eq[2] = {1, 1};
    acc_spec b[2] = {{eq, 8, F32, "SCALAR", 2, ",\"min\":[1],\"max\":[1]"}, {v, 24, F32, "VEC3", 2, ""}};
    conform("J1:equal", doc_case(b, 2, ",\"nodes\":[{}]" ANIM("translation", "LINEAR"), GA_ERROR_INVALID_GLTF,
                                 "ACCESSOR_ANIMATION_INPUT_NON_INCREASING", SAMPLER_IN));
    row_passed();
}

static void test_J2(void** state) {
    (void)state;
    const float t[2] = {-1, 0}, v[6] = {0};
    acc_spec a[2] = {{t, 8, F32, "SCALAR", 2, ",\"min\":[-1],\"max\":[0]"}, {v, 24, F32, "VEC3", 2, ""}};
    conform("J2:negative", doc_case(a, 2, ",\"nodes\":[{}]" ANIM("translation", "LINEAR"), GA_ERROR_INVALID_GLTF,
                                    "ACCESSOR_ANIMATION_INPUT_NEGATIVE", SAMPLER_IN));
    row_passed();
}

static void test_J3(void** state) {
    (void)state;
    const float bad[3] = {NAN, INFINITY, -INFINITY};
    const char* ids[3] = {"J3:nan", "J3:inf", "J3:-inf"};
    for (int i = 0; i < 3; i++) {
        const float t[3] = {0, bad[i], 2}, v[9] = {0};
        acc_spec a[2] = {{t, 12, F32, "SCALAR", 3, TIMES(2)}, {v, 36, F32, "VEC3", 3, ""}};
        conform(ids[i], doc_case(a, 2, ",\"nodes\":[{}]" ANIM("translation", "LINEAR"), GA_ERROR_INVALID_DATA,
                                 "ACCESSOR_INVALID_FLOAT", "/accessors/0"));
    }
    row_passed();
}

static void test_J4(void** state) {
    (void)state;
    const float t[2] = {0, 1}, v[6] = {1, 0, 0, 3, 0, 0};
    acc_spec a[2] = {{t, 8, F32, "SCALAR", 2, TIMES(1)}, {v, 24, F32, "VEC3", 2, ""}};
    char* json = build_doc(a, 2, ",\"nodes\":[{}]" ANIM("translation", "LINEAR"));
    rt r;
    assert_true(rt_open(&r, json));
    const float times[6] = {NAN, INFINITY, -INFINITY, 1e30f, -1.0f, 0.5f};
    const float want[6] = {1, 3, 1, 3, 1, 2};
    const char* ids[6] = {"J4:nan", "J4:inf", "J4:-inf", "J4:1e30", "J4:-1", "J4:mid"};
    for (int i = 0; i < 6; i++) {
        int ok = rt_sample(&r, times[i]) && near(slot_t(&r, 0)[0], want[i]);
        if (!ok) printf("%s: x = %g, wanted %g\n", ids[i], (double)slot_t(&r, 0)[0], (double)want[i]);
        conform(ids[i], ok);
    }
    rt_close(&r);
    free(json);
    row_passed();
}

static void test_J5(void** state) {
    (void)state;
    const float t[2] = {0, 1}, v[27] = {0};
    acc_spec a[2] = {{t, 8, F32, "SCALAR", 2, TIMES(1)}, {v, 36, F32, "VEC3", 3, ""}};
    conform("J5:linear", doc_case(a, 2, ",\"nodes\":[{}]" ANIM("translation", "LINEAR"), GA_ERROR_INVALID_GLTF,
                                  "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT", SAMPLER_OUT));
    conform("J5:step", doc_case(a, 2, ",\"nodes\":[{}]" ANIM("translation", "STEP"), GA_ERROR_INVALID_GLTF,
                                "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT", SAMPLER_OUT));
    a[1].count = 2; a[1].bytes = 24;
    conform("J5:cubic", doc_case(a, 2, ",\"nodes\":[{}]" ANIM("translation", "CUBICSPLINE"), GA_ERROR_INVALID_GLTF,
                                 "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT", SAMPLER_OUT));
    /* Weights: 2 keys x 2 targets = 4 scalars needed; give 2. */
    acc_spec w[3] = {POS_ACC, {t, 8, F32, "SCALAR", 2, TIMES(1)}, {v, 8, F32, "SCALAR", 2, ""}};
    conform("J5:weights", doc_case(w, 3, ",\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},"
                                   "\"targets\":[{\"POSITION\":0},{\"POSITION\":0}]}]}],\"nodes\":[{\"mesh\":0}],"
                                   "\"animations\":[{\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"weights\"}}],"
                                   "\"samplers\":[{\"input\":1,\"output\":2}]}]",
                                   GA_ERROR_INVALID_GLTF, "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT", SAMPLER_OUT));
    row_passed();
}

static void test_J6(void** state) {
    (void)state;
    const float t[1] = {0}, v[9] = {0};
    acc_spec a[2] = {{t, 4, F32, "SCALAR", 1, TIMES(0)}, {v, 36, F32, "VEC3", 3, ""}};
    conform("J6:cubic_one", doc_case(a, 2, ",\"nodes\":[{}]" ANIM("translation", "CUBICSPLINE"), GA_ERROR_INVALID_GLTF,
                                     "ANIMATION_SAMPLER_INPUT_ACCESSOR_TOO_FEW_ELEMENTS", SAMPLER_IN));
    row_passed();
}

static void test_J7(void** state) {
    (void)state;
    const float t[1] = {0.5f}, v[3] = {4, 5, 6};
    acc_spec a[2] = {{t, 4, F32, "SCALAR", 1, ",\"min\":[0.5],\"max\":[0.5]"}, {v, 12, F32, "VEC3", 1, ""}};
    char* json = build_doc(a, 2, ",\"nodes\":[{}]" ANIM("translation", "LINEAR"));
    rt r;
    assert_true(rt_open(&r, json));
    const float times[8] = {0, 0.5f, 0.25f, 7, -1, NAN, INFINITY, -INFINITY};
    int ok = 1;
    for (int i = 0; i < 8; i++) {
        int good = rt_sample(&r, times[i]) && slot_t(&r, 0)[0] == 4 && slot_t(&r, 0)[1] == 5 && slot_t(&r, 0)[2] == 6;
        if (!good) printf("J7 t=%g: %g %g %g\n", (double)times[i], (double)slot_t(&r, 0)[0], (double)slot_t(&r, 0)[1], (double)slot_t(&r, 0)[2]);
        ok = ok && good;
    }
    conform("J7:constant", ok);
    rt_close(&r);
    free(json);
    row_passed();
}

static void test_J8(void** state) {
    (void)state;
    const float t2[4] = {0, 0, 1, 1}, v[6] = {0};
    acc_spec a[2] = {{t2, 16, F32, "VEC2", 2, ",\"min\":[0,0],\"max\":[1,1]"}, {v, 24, F32, "VEC3", 2, ""}};
    conform("J8:vec2", doc_case(a, 2, ",\"nodes\":[{}]" ANIM("translation", "LINEAR"), GA_ERROR_INVALID_GLTF,
                                "ANIMATION_SAMPLER_INPUT_ACCESSOR_INVALID_FORMAT", SAMPLER_IN));
    const unsigned char ub[4] = {0, 1, 0, 0};
    acc_spec b[2] = {{ub, 2, 5121, "SCALAR", 2, TIMES(1)}, {v, 24, F32, "VEC3", 2, ""}};
    conform("J8:ubyte", doc_case(b, 2, ",\"nodes\":[{}]" ANIM("translation", "LINEAR"), GA_ERROR_INVALID_GLTF,
                                 "ANIMATION_SAMPLER_INPUT_ACCESSOR_INVALID_FORMAT", SAMPLER_IN));
    const float t[2] = {0, 1};
    acc_spec c[2] = {{t, 8, F32, "SCALAR", 2, ""}, {v, 24, F32, "VEC3", 2, ""}};
    conform("J8:no_bounds", doc_case(c, 2, ",\"nodes\":[{}]" ANIM("translation", "LINEAR"), GA_ERROR_INVALID_GLTF,
                                     "ANIMATION_SAMPLER_INPUT_ACCESSOR_WITHOUT_BOUNDS", SAMPLER_IN));
    row_passed();
}

static void test_J9(void** state) {
    (void)state;
    const float t[2] = {0, 1}, v[8] = {0, 0, 0, 1, 0, 0, 0, 1};
    acc_spec a[2] = {{t, 8, F32, "SCALAR", 2, TIMES(1)}, {v, 32, F32, "VEC4", 2, ""}};
    conform("J9:t_vec4", doc_case(a, 2, ",\"nodes\":[{}]" ANIM("translation", "LINEAR"), GA_ERROR_INVALID_GLTF,
                                  "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_FORMAT", SAMPLER_OUT));
    acc_spec b[2] = {{t, 8, F32, "SCALAR", 2, TIMES(1)}, {v, 24, F32, "VEC3", 2, ""}};
    conform("J9:r_vec3", doc_case(b, 2, ",\"nodes\":[{}]" ANIM("rotation", "LINEAR"), GA_ERROR_INVALID_GLTF,
                                  "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_FORMAT", SAMPLER_OUT));
    const unsigned char ub[8] = {0, 0, 0, 255, 0, 0, 0, 255};
    acc_spec c[2] = {{t, 8, F32, "SCALAR", 2, TIMES(1)}, {ub, 8, 5121, "VEC4", 2, ""}};
    conform("J9:r_ubyte", doc_case(c, 2, ",\"nodes\":[{}]" ANIM("rotation", "LINEAR"), GA_ERROR_INVALID_GLTF,
                                   "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_FORMAT", SAMPLER_OUT));
    acc_spec w[3] = {POS_ACC, {t, 8, F32, "SCALAR", 2, TIMES(1)}, {v, 24, F32, "VEC3", 2, ""}};
    conform("J9:w_vec3", doc_case(w, 3, MESH_1T ",\"nodes\":[{\"mesh\":0}],\"animations\":[{\"channels\":[{\"sampler\":0,"
                                  "\"target\":{\"node\":0,\"path\":\"weights\"}}],\"samplers\":[{\"input\":1,\"output\":2}]}]",
                                  GA_ERROR_INVALID_GLTF, "ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_FORMAT", SAMPLER_OUT));
    row_passed();
}

static void test_J10(void** state) {
    (void)state;
    const float t[2] = {0, 1};
    const signed char b[8] = {0, 0, 0, 127, 0, 127, 0, 0};
    const short sh[8] = {0, 0, 0, -32768, 0, 32767, 0, 0};
    for (int k = 0; k < 2; k++) {
        acc_spec a[2] = {{t, 8, F32, "SCALAR", 2, TIMES(1)},
                         {k ? (const void*)sh : (const void*)b, k ? 16u : 8u, k ? 5122 : 5120, "VEC4", 2, ",\"normalized\":true"}};
        char* json = build_doc(a, 2, ",\"nodes\":[{}]" ANIM("rotation", "LINEAR"));
        rt r;
        assert_true(rt_open(&r, json));
        int ok = rt_sample(&r, 0) && near(fabsf(slot_r(&r, 0)[3]), 1);
        ok = ok && rt_sample(&r, 1) && near(slot_r(&r, 0)[1], 1) && near(slot_r(&r, 0)[3], 0);
        ok = ok && rt_sample(&r, 0.5f);
        const float* q = slot_r(&r, 0);
        float len = sqrtf(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
        ok = ok && near(len, 1) && near(fabsf(q[1]), 0.70710678f) && near(fabsf(q[3]), 0.70710678f);
        if (!ok) printf("J10 %s: %g %g %g %g\n", k ? "short" : "byte", (double)q[0], (double)q[1], (double)q[2], (double)q[3]);
        conform(k ? "J10:short" : "J10:byte", ok);
        rt_close(&r);
        free(json);
    }
    row_passed();
}

static void test_J11(void** state) {
    (void)state;
    const float t[3] = {0, 1, 2}, v[12] = {0, 0, 0, 2, 0, 0, 0, 0, 0, 3, 0, 0};
    acc_spec a[2] = {{t, 12, F32, "SCALAR", 3, TIMES(2)}, {v, 48, F32, "VEC4", 3, ""}};
    char* json = build_doc(a, 2, ",\"nodes\":[{}]" ANIM("rotation", "LINEAR"));
    ts_diags d;
    int warned = check_bytes(json, strlen(json), GA_SUCCESS, "ACCESSOR_ANIMATION_SAMPLER_OUTPUT_NON_NORMALIZED_QUATERNION", SAMPLER_OUT, -1, &d);
    if (!warned) /* the clean error the library gives instead */
        assert_true(check_bytes(json, strlen(json), GA_ERROR_INVALID_GLTF, "ACCESSOR_ANIMATION_SAMPLER_OUTPUT_NON_NORMALIZED_QUATERNION",
                                SAMPLER_OUT, -1, &d));
    conform("J11:warns", warned);
    rt r;
    assert_true(rt_open_with(&r, json, !warned));   /* the runtime still has to cope: load unvalidated */
    const float times[5] = {0, 0.5f, 1, 1.5f, 2};
    int ok = 1;
    for (int i = 0; i < 5; i++) {
        ok = ok && rt_sample(&r, times[i]);
        const float* q = slot_r(&r, 0);
        float len = sqrtf(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
        if (!near(len, 1)) { printf("J11 t=%g: |q| = %g\n", (double)times[i], (double)len); ok = 0; }
        if (i == 2 && !near(fabsf(q[3]), 1)) { printf("J11 zero quaternion not identity\n"); ok = 0; }
    }
    conform("J11:normalized", ok);
    rt_close(&r);
    free(json);
    row_passed();
}

#define TV_ACC {t, 8, F32, "SCALAR", 2, TIMES(1)}, {v, 24, F32, "VEC3", 2, ""}
#define CH(node, path) "{\"sampler\":0,\"target\":{\"node\":" #node ",\"path\":\"" path "\"}}"
#define SAMPLERS "\"samplers\":[{\"input\":0,\"output\":1}]"

static void test_J12(void** state) {
    (void)state;
    const float t[2] = {0, 1}, v[6] = {0};
    acc_spec a[2] = {TV_ACC};
    conform("J12:duplicate", doc_case(a, 2, ",\"nodes\":[{}],\"animations\":[{\"channels\":[" CH(0, "translation") "," CH(0, "translation")
                                      "]," SAMPLERS "}]", GA_ERROR_INVALID_GLTF, "ANIMATION_DUPLICATE_TARGETS", "/animations/0/channels/0/target"));
    row_passed();
}

static void test_J13(void** state) {
    (void)state;
    const float t[2] = {0, 1}, v[6] = {0};
    acc_spec a[2] = {TV_ACC};
    conform("J13:matrix", doc_case(a, 2, ",\"nodes\":[{\"matrix\":[1,0,0,0,0,1,0,0,0,0,1,0,1,2,3,1]}]" ANIM("translation", "LINEAR"),
                                   GA_ERROR_INVALID_GLTF, "ANIMATION_CHANNEL_TARGET_NODE_MATRIX", "/animations/0/channels/0/target"));
    row_passed();
}

static void test_J14(void** state) {
    (void)state;
    const float t[2] = {0, 1}, v[2] = {0, 1};
    acc_spec a[3] = {POS_ACC, {t, 8, F32, "SCALAR", 2, TIMES(1)}, {v, 8, F32, "SCALAR", 2, ""}};
    const char* anim = ",\"animations\":[{\"channels\":[" CH(0, "weights") "],\"samplers\":[{\"input\":1,\"output\":2}]}]";
    char* rest = ts_format(",\"nodes\":[{}]%s", anim);
    conform("J14:no_mesh", doc_case(a, 3, rest, GA_ERROR_INVALID_GLTF, "ANIMATION_CHANNEL_TARGET_NODE_WEIGHTS_NO_MORPHS",
                                    "/animations/0/channels/0/target"));
    free(rest);
    rest = ts_format(",\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}],\"nodes\":[{\"mesh\":0}]%s", anim);
    conform("J14:no_targets", doc_case(a, 3, rest, GA_ERROR_INVALID_GLTF, "ANIMATION_CHANNEL_TARGET_NODE_WEIGHTS_NO_MORPHS",
                                       "/animations/0/channels/0/target"));
    /* The runtime, unvalidated, must not divide by the zero target count. */
    char* json = build_doc(a, 3, rest);
    rt r;
    int ok = rt_open_with(&r, json, 1) && rt_sample(&r, 0.5f);
    conform("J14:runtime", ok);
    rt_close(&r);
    free(json);
    free(rest);
    row_passed();
}

static void test_J15(void** state) {
    (void)state;
    const float t[2] = {0, 1}, v[6] = {1, 1, 1, 2, 2, 2};
    acc_spec a[2] = {TV_ACC};
    /* No target.node: the channel is skipped; the clip builds and samples the rest pose. */
    char* json = build_doc(a, 2, ",\"nodes\":[{}],\"animations\":[{\"channels\":[{\"sampler\":0,\"target\":{\"path\":\"translation\"}}],"
                           SAMPLERS "}]");
    rt r;
    int ok = rt_open(&r, json) && ga_clip_track_count(r.clip) == 0 && rt_sample(&r, 0.5f) && slot_t(&r, 0)[0] == 0;
    conform("J15:no_node", ok);
    rt_close(&r);
    free(json);
    json = build_doc(a, 2, ",\"nodes\":[{}],\"animations\":[{\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"pointer\"}}],"
                     SAMPLERS "}]");
    ts_diags d;
    ga_document* doc = NULL;
    ga_result res = ts_load_json(json, &d, &doc);
    printf("J15 path pointer without the extension: %s\n", ga_result_string(res));
    if (res == GA_SUCCESS) {
        ga_rig* rig = NULL;
        ga_clip* clip = NULL;
        ok = ga_rig_create(doc, NULL, &rig) == GA_SUCCESS && ga_clip_create(doc, rig, 0, NULL, &clip) == GA_SUCCESS &&
             ga_clip_track_count(clip) == 0;
        ga_clip_free(clip);
        ga_rig_free(rig);
    } else {
        ts_print(&d);
        ok = doc == NULL && d.errors > 0;
    }
    conform("J15:pointer_path", ok);
    ga_document_free(doc);
    free(json);
    row_passed();
}

static void test_J16(void** state) {
    (void)state;
    const float t[2] = {0, 1}, v[6] = {0};
    const unsigned char joints[4] = {0, 0, 0, 0};
    const float weights[4] = {1, 0, 0, 0};
    acc_spec a[5] = {TV_ACC, POS_ACC, {joints, 4, 5121, "VEC4", 1, ""}, {weights, 16, F32, "VEC4", 1, ""}};
    char* json = build_doc(a, 5, ",\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":2,\"JOINTS_0\":3,\"WEIGHTS_0\":4}}]}],"
                           "\"nodes\":[{\"mesh\":0,\"skin\":0},{}],\"skins\":[{\"joints\":[1]}],\"scenes\":[{\"nodes\":[0,1]}]"
                           ANIM("translation", "LINEAR"));
    ts_diags d;
    int ok = check_bytes(json, strlen(json), GA_SUCCESS, "ANIMATION_CHANNEL_TARGET_NODE_SKIN", "/animations/0/channels/0/target/path",
                         -1, &d);
    conform("J16:skinned", ok);
    free(json);
    row_passed();
}

static void test_J17(void** state) {
    (void)state;
    enum { TARGETS = 300 };
    static float w[2 * TARGETS];
    for (int i = 0; i < TARGETS; i++) { w[i] = 0; w[TARGETS + i] = 1; }
    const float t[2] = {0, 1};
    acc_spec a[3] = {POS_ACC, {t, 8, F32, "SCALAR", 2, TIMES(1)}, {w, sizeof w, F32, "SCALAR", 2 * TARGETS, ""}};
    size_t cap = TARGETS * 16 + 512;
    char* targets = calloc(1, cap);
    assert_non_null(targets);
    for (int i = 0; i < TARGETS; i++) strcat(targets, i ? ",{\"POSITION\":0}" : "{\"POSITION\":0}");
    char* rest = ts_format(",\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"targets\":[%s]}]}],\"nodes\":[{\"mesh\":0}],"
                           "\"animations\":[{\"channels\":[" CH(0, "weights") "],\"samplers\":[{\"input\":1,\"output\":2}]}]", targets);
    char* json = build_doc(a, 3, rest);
    rt r;
    int ok = rt_open(&r, json) && rt_sample(&r, 0.5f);
    uint32_t slot = ok ? (uint32_t)ga_rig_node_slot(r.rig, 0) : 0;
    uint32_t count = ok ? ga_rig_weights_count(r.rig, slot) : 0;
    /* No fixed limit: all 300 weights are laid out and sampled consistently. */
    ok = ok && count == TARGETS;
    for (uint32_t i = 0; ok && i < count; i++) ok = near(r.pose.weights[ga_rig_weights_offset(r.rig, slot) + i], 0.5f);
    printf("J17: %u of %d morph weights sampled\n", count, TARGETS);
    conform("J17:300_targets", ok);
    rt_close(&r);
    free(json);
    free(rest);
    free(targets);
    row_passed();
}

/* ---- K. Resource exhaustion --------------------------------------------------------------------- */

static int small_heap(const void* data, size_t size, const char* what) {
    counting c;
    ts_diags d;
    ga_result r = counted_load(data, size, NULL, &c, &d);
    printf("K1 %s (%zu bytes): %s, peak heap %zu bytes\n", what, size, ga_result_string(r), c.peak);
    return r != GA_SUCCESS && d.errors > 0 && c.peak < MIB;
}

static void test_K1(void** state) {
    (void)state;
    const float four[1] = {0};
    char* uri = ts_data_uri(four, 4);
    char* json = ts_format("{" ASSET ",\"buffers\":[{\"uri\":\"%s\",\"byteLength\":4}],\"bufferViews\":[{\"buffer\":0,\"byteLength\":4}],"
                           "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"type\":\"SCALAR\",\"count\":1000000000}]}", uri);
    conform("K1:count", small_heap(json, strlen(json), "accessor count 1e9"));
    free(json);
    json = ts_format("{" ASSET ",\"buffers\":[{\"uri\":\"%s\",\"byteLength\":1099511627776}]}", uri);
    conform("K1:byteLength", small_heap(json, strlen(json), "byteLength 2^40"));
    free(json);
    json = ts_format("{" ASSET ",\"buffers\":[{\"byteLength\":4}],\"bufferViews\":[{\"buffer\":0,\"byteLength\":4}],"
                     "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"type\":\"SCALAR\",\"count\":1000000000,\"min\":[0],\"max\":[1]},"
                     "{\"componentType\":5126,\"type\":\"VEC3\",\"count\":1000000000}],\"nodes\":[{}]" ANIM("translation", "LINEAR") "}");
    json_chunk j;
    make_json_chunk(&j, json, ' ');
    glb_chunk c[2] = {as_chunk(&j), bin_chunk(four, 4)};
    glb_bytes g = glb_build(GLB_MAGIC, 2, 0xFFFFFFFFu, c, 2, 0);
    conform("K1:glb_4GB", small_heap(g.data, g.size, "GLB length 4 GB + 1e9-key sampler"));
    free(g.data);
    g = glb_build(GLB_MAGIC, 2, UINT64_MAX, c, 2, 0);
    conform("K1:sampler_1e9", small_heap(g.data, g.size, "1e9-key sampler"));
    free(g.data);
    free(json);
    free(uri);
    row_passed();
}

static void test_K2(void** state) {
    (void)state;
    size_t n = 1000000;
    size_t cap = n * 3 + 64, len = 0;
    char* json = malloc(cap);
    assert_non_null(json);
    len += (size_t)snprintf(json + len, cap - len, "{" ASSET ",\"nodes\":[");
    for (size_t i = 0; i < n; i++) { memcpy(json + len, i ? ",{}" : "{}", i ? 3 : 2); len += i ? 3 : 2; }
    snprintf(json + len, cap - len, "]}");
    len = strlen(json);
    counting c;
    ts_diags d;
    ga_result r = counted_load(json, len, NULL, &c, &d);
    printf("K2: 1e6 empty nodes, JSON %zu bytes: %s, peak %zu bytes (%.1f x JSON)\n", len, ga_result_string(r), c.peak,
           (double)c.peak / (double)len);
    /* "accept or E": refused up front by the memory budget (8x the JSON, ga_limits.max_memory_ratio),
     * before anything proportional to the node count is allocated. */
    conform("K2:accept", (r == GA_SUCCESS && c.peak < 256 * len) ||
                             (r == GA_ERROR_LIMIT_EXCEEDED && ts_has(&d, "LIMIT_MEMORY") && c.peak < 8 * len + (1u << 20)));
    ga_limits limits;
    memset(&limits, 0, sizeof limits);
    limits.max_nodes = 1000;
    r = counted_load(json, len, &limits, &c, &d);
    conform("K2:limit", r == GA_ERROR_LIMIT_EXCEEDED && (ts_has(&d, "LIMIT_NODES") || ts_has(&d, "LIMIT_MEMORY")));
    free(json);
    row_passed();
}

static void test_K3(void** state) {
    (void)state;
    enum { N = 1000000 };
    float* t = malloc(sizeof(float) * N);
    float* v = malloc(sizeof(float) * 3 * N);
    assert_non_null(t); assert_non_null(v);
    for (uint32_t i = 0; i < N; i++) { t[i] = (float)i * 0.001f; v[3 * i] = (float)i; v[3 * i + 1] = 0; v[3 * i + 2] = 0; }
    char* ex = ts_format(",\"min\":[0],\"max\":[%.9g]", (double)t[N - 1]);
    acc_spec a[2] = {{t, sizeof(float) * N, F32, "SCALAR", N, ex}, {v, sizeof(float) * 3 * N, F32, "VEC3", N, ""}};
    char* json = build_doc(a, 2, ",\"nodes\":[{}]" ANIM("translation", "LINEAR"));
    rt r;
    int ok = rt_open(&r, json);
    /* 2e5 random-access samples with binary search. The time is printed, not asserted (speed is
     * measured by bench/sample): a linear scan per sample would run into the ctest timeout. */
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    uint32_t seed = 1;
    for (int i = 0; ok && i < 200000; i++) {
        seed = seed * 1664525u + 1013904223u;
        float time = (float)(seed % N) * 0.001f;
        ga_sample(r.clip, time, NULL, &r.pose);
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double seconds = (double)(t1.tv_sec - t0.tv_sec) + (double)(t1.tv_nsec - t0.tv_nsec) * 1e-9;
    ok = ok && rt_sample(&r, 500.0f) && fabsf(slot_t(&r, 0)[0] - 500000.0f) < 2.0f;
    printf("K3: 2e5 samples of a 1e6-key track in %.3f s\n", seconds);
    conform("K3:log_n", ok);
    rt_close(&r);
    free(json); free(ex); free(v); free(t);
    row_passed();
}

static void test_K4(void** state) {
    (void)state;
    /* Scaled down: 1000 buffers x a 1 MiB file against a cumulative cap of 8 MiB. */
    h_env e;
    h_setup(&e);
    char* big = ts_format("%s/big.bin", e.asset);
    write_file(big, h_bytes, 4);
    assert_int_equal(truncate(big, (off_t)MIB), 0);
    size_t cap = 1000 * 48 + 64, len = 0;
    char* list = malloc(cap);
    assert_non_null(list);
    list[0] = 0;
    for (int i = 0; i < 1000; i++) len += (size_t)snprintf(list + len, cap - len, "%s{\"uri\":\"big.bin\",\"byteLength\":1048576}", i ? "," : "");
    char* json = ts_format("{" ASSET ",\"buffers\":[%s]}", list);
    char* path = ts_format("%s/many.gltf", e.asset);
    write_file(path, json, strlen(json));
    counting c;
    memset(&c, 0, sizeof c);
    ts_diags d;
    memset(&d, 0, sizeof d);
    ga_load_options o;
    memset(&o, 0, sizeof o);
    o.allocator.alloc = counting_alloc; o.allocator.free = counting_free; o.allocator.user = &c;
    o.limits.max_buffer_bytes = 8 * MIB;
    o.diagnostic = ts_collect; o.diagnostic_user = &d;
    ga_document* doc = NULL;
    ga_result r = ga_load_file(&o, path, &doc);
    printf("K4: %s, peak %zu bytes\n", ga_result_string(r), c.peak);
    conform("K4:cumulative", r == GA_ERROR_LIMIT_EXCEEDED && ts_has(&d, "LIMIT_BUFFER_BYTES") && doc == NULL && c.peak < 10 * MIB);
    ga_document_free(doc);
    free(path); free(json); free(list); free(big);
    h_teardown(&e);
    row_passed();
}

static void test_K5(void** state) {
    (void)state;
    size_t n = 20000;   /* 2e4 invalid translations: > 1e4 errors */
    size_t cap = n * 32 + 64, len = 0;
    char* json = malloc(cap);
    assert_non_null(json);
    len += (size_t)snprintf(json + len, cap - len, "{" ASSET ",\"nodes\":[");
    for (size_t i = 0; i < n; i++) len += (size_t)snprintf(json + len, cap - len, "%s{\"translation\":[1,2]}", i ? "," : "");
    snprintf(json + len, cap - len, "]}");
    uint64_t caps[2] = {0, 50};
    for (int k = 0; k < 2; k++) {
        counting c;
        ts_diags d;
        ga_limits limits;
        memset(&limits, 0, sizeof limits);
        limits.max_diagnostics = caps[k];
        /* 22-byte nodes cost ~10x their JSON (tokens + ga_node): over the default memory budget
         * (LIMIT_MEMORY), so this row, which is about the diagnostics cap, raises it */
        limits.max_memory_ratio = 16;
        ga_result r = counted_load(json, strlen(json), &limits, &c, &d);
        size_t want = k ? 50 : 1000;
        printf("K5: max_diagnostics %llu: %s, %zu errors delivered\n", (unsigned long long)caps[k], ga_result_string(r), d.errors);
        conform(k ? "K5:cap50" : "K5:default", r == GA_ERROR_INVALID_GLTF && d.errors == want);
    }
    free(json);
    row_passed();
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_F1), cmocka_unit_test(test_F2), cmocka_unit_test(test_F3),
        cmocka_unit_test(test_F4), cmocka_unit_test(test_F5), cmocka_unit_test(test_F6), cmocka_unit_test(test_F7),
        cmocka_unit_test(test_F8), cmocka_unit_test(test_F9), cmocka_unit_test(test_F10), cmocka_unit_test(test_F11),
        cmocka_unit_test(test_F12),
        cmocka_unit_test(test_G1), cmocka_unit_test(test_G2), cmocka_unit_test(test_G3), cmocka_unit_test(test_G4),
        cmocka_unit_test(test_G5), cmocka_unit_test(test_G6), cmocka_unit_test(test_G7),
        cmocka_unit_test(test_H1), cmocka_unit_test(test_H2), cmocka_unit_test(test_H3), cmocka_unit_test(test_H4),
        cmocka_unit_test(test_H5), cmocka_unit_test(test_H6), cmocka_unit_test(test_H7), cmocka_unit_test(test_H8),
        cmocka_unit_test(test_H9),
        cmocka_unit_test(test_I1), cmocka_unit_test(test_I2), cmocka_unit_test(test_I3), cmocka_unit_test(test_I4),
        cmocka_unit_test(test_I5), cmocka_unit_test(test_I6), cmocka_unit_test(test_I7),
        cmocka_unit_test(test_J1), cmocka_unit_test(test_J2), cmocka_unit_test(test_J3), cmocka_unit_test(test_J4),
        cmocka_unit_test(test_J5), cmocka_unit_test(test_J6), cmocka_unit_test(test_J7),
        cmocka_unit_test(test_J8), cmocka_unit_test(test_J9), cmocka_unit_test(test_J10), cmocka_unit_test(test_J11),
        cmocka_unit_test(test_J12), cmocka_unit_test(test_J13), cmocka_unit_test(test_J14), cmocka_unit_test(test_J15),
        cmocka_unit_test(test_J16), cmocka_unit_test(test_J17),
        cmocka_unit_test(test_K1), cmocka_unit_test(test_K2), cmocka_unit_test(test_K3), cmocka_unit_test(test_K4),
        cmocka_unit_test(test_K5),
    };
    size_t rows = sizeof tests / sizeof tests[0];
    int failed = cmocka_run_group_tests(tests, NULL, NULL);
    size_t gap_rows = 0;
    printf("known gaps:\n");
    for (size_t i = 0; i < GAP_COUNT; i++) {
        printf("  %s: %s\n", known_gaps[i].id, known_gaps[i].reason);
        int first = 1;
        for (size_t k = 0; k < i; k++)
            if (strncmp(known_gaps[k].id, known_gaps[i].id, strcspn(known_gaps[i].id, ":") + 1) == 0) first = 0;
        if (first) gap_rows++;
    }
    printf("catalog F-K: %zu rows, %d passed, %zu known gaps\n", rows, rows_passed, gap_rows);
    return failed;
}
