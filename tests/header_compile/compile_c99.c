/* The public header must compile as strict C99 (and C11/C17) with every warning on, and link.
 * Built by tests/header_compile/check.sh; exits 0 when the linked library matches the header. */
#include "gltfanim.h"

#include <stdio.h>
#include <string.h>

static void on_diagnostic(void* user, const ga_diagnostic* diagnostic) {
    (void)user;
    (void)diagnostic;
}

int main(void) {
    ga_load_options options;
    ga_runtime_options runtime;
    ga_pose pose;
    ga_diagnostic_fn fn = on_diagnostic;
    memset(&options, 0, sizeof options);
    memset(&runtime, 0, sizeof runtime);
    memset(&pose, 0, sizeof pose);
    options.diagnostic = fn;
    runtime.diagnostic = fn;
    if (strcmp(ga_version(), GA_VERSION_STRING) != 0) {
        fprintf(stderr, "header %s, library %s\n", GA_VERSION_STRING, ga_version());
        return 1;
    }
    if (options.skip_validation != 0 || runtime.diagnostic_user != NULL || pose.weights != NULL) return 1;
    if (ga_result_string(GA_ERROR_INVALID_JSON) == NULL) return 1;
    if (ga_accessor_components(GA_TYPE_MAT4) != 16u) return 1;
    printf("C: gltfanim %s\n", ga_version());
    return 0;
}
