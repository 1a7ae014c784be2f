/* URIs and external files: ga__uri_classify, ga__data_uri_split, ga__uri_to_relative_path, and the file
 * readers that enforce the same policy on disk (ga__default_read_file, ga__read_whole_file). */
#include "test_support.h"
#include "core/internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- classification ------------------------------------------------------------------------- */

static ga_uri_kind classify(const char* uri) { return ga__uri_classify(uri, strlen(uri)); }

static void test_classify(void** state) {
    (void)state;
    assert_int_equal(classify("a.bin"), GA_URI_RELATIVE);
    assert_int_equal(classify("sub/a.bin"), GA_URI_RELATIVE);
    assert_int_equal(classify(""), GA_URI_RELATIVE);
    assert_int_equal(classify("./a:b"), GA_URI_RELATIVE);
    assert_int_equal(classify("a/b:c"), GA_URI_RELATIVE);
    assert_int_equal(classify("1a:b"), GA_URI_RELATIVE); /* a scheme starts with a letter */
    assert_int_equal(classify("-x:y"), GA_URI_RELATIVE);
    assert_int_equal(classify("%2Fetc"), GA_URI_RELATIVE); /* only absolute after decoding */
    assert_int_equal(classify("data:,x"), GA_URI_DATA);
    assert_int_equal(classify("DATA:application/octet-stream;base64,AA=="), GA_URI_DATA);
    assert_int_equal(classify("http://example.com/a.bin"), GA_URI_OTHER_SCHEME);
    assert_int_equal(classify("file:///etc/passwd"), GA_URI_OTHER_SCHEME);
    assert_int_equal(classify("a+b.c-d:x"), GA_URI_OTHER_SCHEME);
    assert_int_equal(classify("datax:y"), GA_URI_OTHER_SCHEME);
    assert_int_equal(classify("/etc/passwd"), GA_URI_ABSOLUTE_PATH);
    assert_int_equal(classify("\\\\server\\share\\x"), GA_URI_ABSOLUTE_PATH);
    assert_int_equal(classify("\\x"), GA_URI_ABSOLUTE_PATH);
    assert_int_equal(classify("C:\\x.bin"), GA_URI_ABSOLUTE_PATH);
    assert_int_equal(classify("c:/x.bin"), GA_URI_ABSOLUTE_PATH);
    assert_int_equal(classify("C:x.bin"), GA_URI_ABSOLUTE_PATH);     /* drive-relative is not in the folder either */
    assert_int_equal(ga__uri_classify("http:", 4), GA_URI_RELATIVE); /* length-delimited: "http" */
}

/* ---- data: URIs ----------------------------------------------------------------------------- */

typedef struct data_parts {
    char media[64];
    bool base64;
    char payload[64];
} data_parts;

static bool split(const char* uri, data_parts* parts) {
    const char *media = NULL, *payload = NULL;
    size_t media_length = 0, payload_length = 0;
    bool base64 = false;
    if (!ga__data_uri_split(uri, strlen(uri), &media, &media_length, &base64, &payload, &payload_length)) return false;
    snprintf(parts->media, sizeof parts->media, "%.*s", (int)media_length, media);
    snprintf(parts->payload, sizeof parts->payload, "%.*s", (int)payload_length, payload);
    parts->base64 = base64;
    return true;
}

static void test_data_uri_split(void** state) {
    (void)state;
    data_parts p;
    assert_true(split("data:application/octet-stream;base64,AAAA", &p));
    assert_string_equal(p.media, "application/octet-stream");
    assert_true(p.base64);
    assert_string_equal(p.payload, "AAAA");
    assert_true(split("data:application/gltf-buffer;base64,", &p));
    assert_string_equal(p.media, "application/gltf-buffer");
    assert_string_equal(p.payload, "");
    assert_true(split("data:,hello%20world", &p));
    assert_string_equal(p.media, "text/plain"); /* RFC 2397 default */
    assert_false(p.base64);
    assert_string_equal(p.payload, "hello%20world");
    assert_true(split("data:;base64,AA==", &p));
    assert_string_equal(p.media, "text/plain");
    assert_true(p.base64);
    assert_true(split("data:text/plain;charset=US-ASCII,hi", &p));
    assert_string_equal(p.media, "text/plain"); /* parameters are not part of the media type */
    assert_false(p.base64);
    assert_true(split("DATA:Application/Octet-Stream;BASE64,AA==", &p));
    assert_string_equal(p.media, "Application/Octet-Stream");
    assert_true(p.base64);
    assert_true(split("data:a/b,x,y", &p));
    assert_string_equal(p.payload, "x,y"); /* the first comma ends the header */
}

static void test_data_uri_rejects(void** state) {
    (void)state;
    data_parts p;
    assert_false(split("data:", &p));
    assert_false(split("data:application/octet-stream;base64", &p)); /* no comma */
    assert_false(split("data:;;base64,AA==", &p));
    assert_false(split("data:application/octet-stream;;base64,AA==", &p));
    assert_false(split("data:application;base64,AA==", &p));
    assert_false(split("data:/x;base64,AA==", &p));
    assert_false(split("data:a/;base64,AA==", &p));
    assert_false(split("data:a b/c,x", &p));
    assert_false(split("data:a/b;charset,x", &p));
    assert_false(split("data:a/b;=x,y", &p));
    assert_false(split("http:,x", &p));
    assert_false(split("dat", &p));
    const char *media, *payload;
    size_t media_length, payload_length;
    bool base64;
    assert_false(ga__data_uri_split("data:,x", 7, NULL, &media_length, &base64, &payload, &payload_length));
    assert_false(ga__data_uri_split("data:,x", 4, &media, &media_length, &base64, &payload, &payload_length));
}

/* ---- relative paths ------------------------------------------------------------------------- */

static ga_result to_path(const char* uri, char* out, size_t capacity) {
    return ga__uri_to_relative_path(uri, strlen(uri), out, capacity);
}

static void assert_path(const char* uri, const char* expected) {
    char out[256];
    ga_result result = to_path(uri, out, sizeof out);
    if (result != GA_SUCCESS || strcmp(out, expected) != 0)
        fail_msg("\"%s\": result %d, \"%s\" (expected \"%s\")", uri, (int)result, result ? "" : out, expected);
}

static void assert_refused(const char* uri, ga_result expected) {
    char out[256];
    ga_result result = to_path(uri, out, sizeof out);
    if (result != expected) fail_msg("\"%s\": result %d, expected %d", uri, (int)result, (int)expected);
}

static void test_relative_path_normalization(void** state) {
    (void)state;
    assert_path("a.bin", "a.bin");
    assert_path("./a.bin", "a.bin");
    assert_path("sub/./a.bin", "sub/a.bin");
    assert_path("sub//a.bin", "sub/a.bin");
    assert_path("sub/x/../a.bin", "sub/a.bin");
    assert_path("sub/x/y/../../a.bin", "sub/a.bin");
    assert_path("sub\\a.bin", "sub/a.bin");
    assert_path("sub%5Ca.bin", "sub/a.bin"); /* a decoded backslash is a separator too */
    assert_path("a/", "a");
    assert_path("my%20file.bin", "my file.bin");
    assert_path("%41%62.bin", "Ab.bin");
    assert_path("%e2%82%ac.bin", "\xe2\x82\xac.bin");
    assert_path("a.bin?x=1#frag", "a.bin?x=1#frag"); /* query/fragment are kept literally */
    assert_path("...", "...");
    assert_path("..a/b..", "..a/b..");
    assert_path("~/x.bin", "~/x.bin"); /* never shell-expanded */
    assert_path("$HOME/x.bin", "$HOME/x.bin");
    assert_path("a`touch x`.bin", "a`touch x`.bin");
}

static void test_relative_path_policy(void** state) {
    (void)state;
    static const char* const escaping[] = {
        "../x.bin",
        "a/../../x.bin",
        "..",
        "../",
        "..\\x.bin",
        "..\\..\\x.bin",
        "a\\..\\..\\x.bin",
        "..%2Fx.bin",
        "..%2fx.bin",
        "%2e%2e/x.bin",
        "%2E%2E%5Cx.bin",
        ".%2E/x.bin",
        "sub/%2e%2e/%2e%2e/x",
        "/etc/passwd",
        "%2Fetc/passwd",
        "%5C%5Cserver/x",
        "\\\\server\\share\\x",
        "C:\\x.bin",
        "c:/x.bin",
        "C%3A/x.bin",
        "C%3a%5Cx.bin",
        "a/../C:/x.bin",
        "http://example.com/x",
        "http%3A//example.com/x",
        "file:///etc/passwd",
        "data:,x",
        "a.bin%00.png",
        "%00",
        "",
        ".",
        "./",
        "a/..",
        "a/./..",
    };
    for (size_t i = 0; i < sizeof escaping / sizeof escaping[0]; i++) assert_refused(escaping[i], GA_ERROR_PATH_POLICY);
    char out[16];
    assert_int_equal(ga__uri_to_relative_path("a\0b", 3, out, sizeof out), GA_ERROR_PATH_POLICY); /* raw NUL */
}

static void test_relative_path_malformed_escape(void** state) {
    (void)state;
    static const char* const malformed[] = {"%", "%4", "a%2", "%zz", "%g0", "%0g", "a%%20", "%-1"};
    for (size_t i = 0; i < sizeof malformed / sizeof malformed[0]; i++)
        assert_refused(malformed[i], GA_ERROR_INVALID_GLTF);
}

static void test_relative_path_capacity(void** state) {
    (void)state;
    char out[6];
    assert_int_equal(to_path("a.bin", out, 6), GA_SUCCESS); /* length + 1 is always enough */
    assert_string_equal(out, "a.bin");
    assert_int_equal(to_path("a.bin", out, 5), GA_ERROR_BUFFER_TOO_SMALL);
    assert_int_equal(ga__uri_to_relative_path("a", 1, NULL, 4), GA_ERROR_INVALID_ARGUMENT);
}

/* ---- files on disk -------------------------------------------------------------------------- */

typedef struct file_fixture {
    char root[256]; /* mkdtemp folder */
    char base[300]; /* root/base: the asset folder */
    int allocs, frees;
    ga_allocator allocator;
} file_fixture;

static void* counting_alloc(void* user, size_t size) {
    ((file_fixture*)user)->allocs++;
    return malloc(size);
}

static void counting_free(void* user, void* ptr) {
    ((file_fixture*)user)->frees++;
    free(ptr);
}

static void write_file(const char* root, const char* name, const char* content) {
    char* path = ts_format("%s/%s", root, name);
    FILE* f = fopen(path, "wb");
    assert_non_null(f);
    fputs(content, f);
    fclose(f);
    free(path);
}

static void make_dir(const char* root, const char* name) {
    char* path = ts_format("%s/%s", root, name);
    assert_int_equal(mkdir(path, 0700), 0);
    free(path);
}

static void make_link(const char* root, const char* name, const char* target) {
    char* path = ts_format("%s/%s", root, name);
    assert_int_equal(symlink(target, path), 0);
    free(path);
}

/* root/{outside/secret.bin, base/{a.bin, empty.bin, sub/b.bin, fifo, link, dirlink, sublink}, baselink} */
static int setup_files(void** state) {
    file_fixture* f = calloc(1, sizeof *f);
    if (!f) return -1;
    snprintf(f->root, sizeof f->root, "/tmp/ga_test_uri_XXXXXX");
    if (!mkdtemp(f->root)) return -1;
    snprintf(f->base, sizeof f->base, "%s/base", f->root);
    make_dir(f->root, "outside");
    make_dir(f->root, "base");
    make_dir(f->root, "base/sub");
    write_file(f->root, "outside/secret.bin", "secret");
    write_file(f->root, "base/a.bin", "0123456789");
    write_file(f->root, "base/empty.bin", "");
    write_file(f->root, "base/sub/b.bin", "bee");
    char* fifo = ts_format("%s/base/fifo", f->root);
    if (mkfifo(fifo, 0600) != 0) return -1;
    free(fifo);
    make_link(f->root, "base/link", "../outside/secret.bin");
    make_link(f->root, "base/dirlink", "../outside");
    make_link(f->root, "base/sublink", "sub/b.bin"); /* a symlink that stays inside is fine */
    make_link(f->root, "baselink", "base");
    f->allocator.alloc = counting_alloc;
    f->allocator.free = counting_free;
    f->allocator.user = f;
    *state = f;
    return 0;
}

static void remove_path(const char* root, const char* name, int is_dir) {
    char* path = ts_format("%s/%s", root, name);
    if (is_dir) rmdir(path);
    else unlink(path);
    free(path);
}

static int teardown_files(void** state) {
    file_fixture* f = *state;
    static const char* const files[] = {"base/a.bin",   "base/empty.bin", "base/sub/b.bin",
                                        "base/fifo",    "base/link",      "base/dirlink",
                                        "base/sublink", "baselink",       "outside/secret.bin"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) remove_path(f->root, files[i], 0);
    remove_path(f->root, "base/sub", 1);
    remove_path(f->root, "base", 1);
    remove_path(f->root, "outside", 1);
    rmdir(f->root);
    free(f);
    return 0;
}

static ga_result read_in(file_fixture* f, const char* base, const char* uri, uint64_t max, char* content, size_t cap) {
    void* data = NULL;
    size_t size = 0;
    ga_result result = ga__default_read_file(NULL, &f->allocator, base, uri, max, &data, &size);
    if (result == GA_SUCCESS) {
        assert_non_null(data);
        snprintf(content, cap, "%.*s", (int)size, (const char*)data);
        ga__free(&f->allocator, data);
    } else {
        assert_null(data);
    }
    assert_int_equal(f->allocs, f->frees); /* nothing leaks, on success or failure */
    return result;
}

static void test_default_reader_reads_inside(void** state) {
    file_fixture* f = *state;
    char content[64];
    assert_int_equal(read_in(f, f->base, "a.bin", 100, content, sizeof content), GA_SUCCESS);
    assert_string_equal(content, "0123456789");
    assert_int_equal(read_in(f, f->base, "sub/b.bin", 100, content, sizeof content), GA_SUCCESS);
    assert_string_equal(content, "bee");
    assert_int_equal(read_in(f, f->base, "sublink", 100, content, sizeof content), GA_SUCCESS);
    assert_string_equal(content, "bee");
    assert_int_equal(read_in(f, f->base, "empty.bin", 100, content, sizeof content), GA_SUCCESS);
    assert_string_equal(content, "");
    char* via_link = ts_format("%s/baselink", f->root); /* the base folder itself may be a symlink */
    assert_int_equal(read_in(f, via_link, "a.bin", 100, content, sizeof content), GA_SUCCESS);
    free(via_link);
    char* trailing = ts_format("%s/", f->base);
    assert_int_equal(read_in(f, trailing, "a.bin", 100, content, sizeof content), GA_SUCCESS);
    free(trailing);
}

static void test_default_reader_policy(void** state) {
    file_fixture* f = *state;
    char content[64];
    assert_int_equal(read_in(f, f->base, "../outside/secret.bin", 100, content, 64), GA_ERROR_PATH_POLICY);
    assert_int_equal(read_in(f, f->base, "sub/../../outside/secret.bin", 100, content, 64), GA_ERROR_PATH_POLICY);
    char* absolute = ts_format("%s/outside/secret.bin", f->root);
    assert_int_equal(read_in(f, f->base, absolute, 100, content, 64), GA_ERROR_PATH_POLICY);
    free(absolute);
    assert_int_equal(read_in(f, f->base, "C:/x.bin", 100, content, 64), GA_ERROR_PATH_POLICY);
    assert_int_equal(read_in(f, f->base, "\\x.bin", 100, content, 64), GA_ERROR_PATH_POLICY);
    assert_int_equal(read_in(f, f->base, "", 100, content, 64), GA_ERROR_PATH_POLICY);
    assert_int_equal(read_in(f, f->base, "link", 100, content, 64), GA_ERROR_PATH_POLICY); /* symlink escape */
    assert_int_equal(read_in(f, f->base, "dirlink/secret.bin", 100, content, 64), GA_ERROR_PATH_POLICY);
}

static void test_default_reader_errors(void** state) {
    file_fixture* f = *state;
    char content[64];
    assert_int_equal(read_in(f, f->base, "missing.bin", 100, content, 64), GA_ERROR_IO);
    assert_int_equal(read_in(f, f->base, "sub", 100, content, 64), GA_ERROR_IO);  /* a directory */
    assert_int_equal(read_in(f, f->base, "fifo", 100, content, 64), GA_ERROR_IO); /* must not block */
    /* The reader returns at most max_size bytes: the loader needs no more than byteLength. */
    char whole[64];
    assert_int_equal(read_in(f, f->base, "a.bin", 10, whole, 64), GA_SUCCESS);
    assert_int_equal(read_in(f, f->base, "a.bin", 9, content, 64), GA_SUCCESS);
    assert_int_equal(strlen(content), 9);
    assert_memory_equal(content, whole, 9);
    char* missing_base = ts_format("%s/nope", f->root);
    assert_int_equal(read_in(f, missing_base, "a.bin", 100, content, 64), GA_ERROR_IO);
    free(missing_base);
    void* data = NULL;
    size_t size = 0;
    assert_int_equal(ga__default_read_file(NULL, NULL, f->base, "a.bin", 100, &data, &size), GA_ERROR_INVALID_ARGUMENT);
    assert_int_equal(ga__default_read_file(NULL, &f->allocator, NULL, "a.bin", 100, &data, &size),
                     GA_ERROR_INVALID_ARGUMENT);
}

static void test_read_whole_file(void** state) {
    file_fixture* f = *state;
    char* path = ts_format("%s/a.bin", f->base);
    void* data = NULL;
    size_t size = 0;
    assert_int_equal(ga__read_whole_file(&f->allocator, path, 100, &data, &size), GA_SUCCESS);
    assert_int_equal(size, 10);
    assert_memory_equal(data, "0123456789", 10);
    ga__free(&f->allocator, data);
    assert_int_equal(ga__read_whole_file(&f->allocator, path, 5, &data, &size), GA_ERROR_LIMIT_EXCEEDED);
    assert_null(data);
    free(path);
    /* no policy here: the caller named this file, even outside any folder or through a symlink */
    path = ts_format("%s/link", f->base);
    assert_int_equal(ga__read_whole_file(&f->allocator, path, 100, &data, &size), GA_SUCCESS);
    assert_memory_equal(data, "secret", 6);
    ga__free(&f->allocator, data);
    free(path);
    assert_int_equal(ga__read_whole_file(&f->allocator, f->base, 100, &data, &size), GA_ERROR_IO);
    path = ts_format("%s/fifo", f->base);
    assert_int_equal(ga__read_whole_file(&f->allocator, path, 100, &data, &size), GA_ERROR_IO);
    free(path);
    assert_int_equal(ga__read_whole_file(&f->allocator, "/nonexistent/ga/x.gltf", 100, &data, &size), GA_ERROR_IO);
    assert_int_equal(f->allocs, f->frees);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_classify),
        cmocka_unit_test(test_data_uri_split),
        cmocka_unit_test(test_data_uri_rejects),
        cmocka_unit_test(test_relative_path_normalization),
        cmocka_unit_test(test_relative_path_policy),
        cmocka_unit_test(test_relative_path_malformed_escape),
        cmocka_unit_test(test_relative_path_capacity),
        cmocka_unit_test_setup_teardown(test_default_reader_reads_inside, setup_files, teardown_files),
        cmocka_unit_test_setup_teardown(test_default_reader_policy, setup_files, teardown_files),
        cmocka_unit_test_setup_teardown(test_default_reader_errors, setup_files, teardown_files),
        cmocka_unit_test_setup_teardown(test_read_whole_file, setup_files, teardown_files),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
