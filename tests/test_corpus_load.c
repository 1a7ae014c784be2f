/* Every asset of the shared corpus written by others (real/, variants/) loads with validation on; the
 * invalid hierarchies of negative/ are rejected with the right code, without recursion. */
#include "test_support.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int has_suffix(const char* s, const char* suffix) {
    size_t n = strlen(s), m = strlen(suffix);
    return n >= m && strcmp(s + n - m, suffix) == 0;
}

static ga_result load_path(const char* path, ts_diags* d) {
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.diagnostic = ts_collect;
    options.diagnostic_user = d;
    memset(d, 0, sizeof *d);
    ga_document* doc = NULL;
    ga_result r = ga_load_file(&options, path, &doc);
    if (r == GA_SUCCESS) {
        assert_non_null(doc);
        assert_true(doc->node_count > 0);
    }
    ga_document_free(doc);
    return r;
}

/* Loads every .gltf/.glb one or two folder levels below `root`; returns the number of files. */
static int load_all_under(const char* root) {
    int files = 0;
    DIR* top = opendir(root);
    if (!top) return 0;
    struct dirent* entry;
    while ((entry = readdir(top)) != NULL) {
        if (entry->d_name[0] == '.') continue;
        char folder[4096];
        snprintf(folder, sizeof folder, "%s/%s", root, entry->d_name);
        DIR* sub = opendir(folder);
        if (!sub) continue;
        struct dirent* file;
        while ((file = readdir(sub)) != NULL) {
            if (!has_suffix(file->d_name, ".gltf") && !has_suffix(file->d_name, ".glb")) continue;
            char path[8192];
            snprintf(path, sizeof path, "%s/%s", folder, file->d_name);
            ts_diags d;
            ga_result r = load_path(path, &d);
#if !GA_TEST_WITH_MESHOPT
            /* a build without libmeshoptimizer refuses the meshopt assets (gltfpack -c, gltf-transform
             * meshopt), with the code; everything else still loads */
            if (strstr(file->d_name, "meshopt") || strstr(file->d_name, ".gp_c.")) {
                if (r != GA_ERROR_UNSUPPORTED || !ts_has(&d, "MESHOPT_UNSUPPORTED")) {
                    printf("FAIL %s: %s, expected GA_ERROR_UNSUPPORTED with MESHOPT_UNSUPPORTED\n", path,
                           ga_result_string(r));
                    ts_print(&d);
                    fail();
                }
                files++;
                continue;
            }
#endif
            if (r != GA_SUCCESS) {
                printf("FAIL %s: %s\n", path, ga_result_string(r));
                ts_print(&d);
            }
            assert_int_equal(r, GA_SUCCESS);
            files++;
        }
        closedir(sub);
    }
    closedir(top);
    return files;
}

static void test_real_and_variants_load(void** state) {
    (void)state;
    if (!ts_corpus_available()) {
        printf("corpus absent: %s (skipped)\n", ts_corpus_dir());
        skip();
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/real", ts_corpus_dir());
    int real = load_all_under(path);
    snprintf(path, sizeof path, "%s/variants", ts_corpus_dir());
    int variants = load_all_under(path);
    printf("loaded %d real and %d variant assets\n", real, variants);
    assert_true(real >= 11);
    assert_true(variants >= 70);
}

static void expect_rejected(const char* relative, const char* code) {
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", ts_corpus_dir(), relative);
    ts_diags d;
    ga_result r = load_path(path, &d);
    if (r == GA_SUCCESS || !ts_has(&d, code)) {
        printf("%s: %s, wanted %s\n", relative, ga_result_string(r), code);
        ts_print(&d);
    }
    assert_int_equal(r, GA_ERROR_INVALID_GLTF);
    assert_true(ts_has(&d, code));
}

static void test_negative_hierarchies(void** state) {
    (void)state;
    if (!ts_corpus_available()) {
        printf("corpus absent (skipped)\n");
        skip();
    }
    expect_rejected("negative/assimp/RecursiveNodes/RecursiveNodes.gltf", "NODE_LOOP");
    expect_rejected("negative/assimp/TestNoRootNode/NoScene.gltf", "UNRESOLVED_REFERENCE");
    /* A scene without nodes is valid glTF (scene.nodes is optional): it loads, empty. */
    char path[4096];
    snprintf(path, sizeof path, "%s/negative/assimp/TestNoRootNode/SceneWithoutNodes.gltf", ts_corpus_dir());
    ga_document* doc = NULL;
    assert_int_equal(ga_load_file(NULL, path, &doc), GA_SUCCESS);
    assert_int_equal(doc->scene_count, 1);
    assert_int_equal(doc->scenes[0].node_count, 0);
    ga_document_free(doc);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_real_and_variants_load),
        cmocka_unit_test(test_negative_hierarchies),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
