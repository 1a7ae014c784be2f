// The public header must compile as C++ (C++98 to C++20) with every warning on, and link from C++:
// this proves the extern "C" block. Built by tests/header_compile/check.sh.
#include "gltfanim.h"

#include <cstdio>
#include <cstring>

extern "C" {
static void on_diagnostic(void* user, const ga_diagnostic* diagnostic) {
    (void)user;
    (void)diagnostic;
}
}

int main() {
    ga_load_options options = ga_load_options();  // value-initialised: all defaults
    ga_runtime_options runtime = ga_runtime_options();
    ga_pose pose = ga_pose();
    options.diagnostic = on_diagnostic;
    runtime.diagnostic = on_diagnostic;
    (void)pose;
    if (options.skip_validation != 0 || runtime.diagnostic_user != NULL) return 1;
    ga_result result = GA_SUCCESS;
    ga_path path = GA_PATH_ROTATION;
    if (std::strcmp(ga_version(), GA_VERSION_STRING) != 0) {
        std::fprintf(stderr, "header %s, library %s\n", GA_VERSION_STRING, ga_version());
        return 1;
    }
    if (ga_result_string(result) == NULL || ga_path_name(path) == NULL) return 1;
    std::printf("C++: gltfanim %s\n", ga_version());
    return 0;
}
