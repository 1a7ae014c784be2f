/* cgltf side of the loading comparison: cgltf_parse_file + cgltf_load_buffers (+ cgltf_validate).
 * Built by load_peers.sh against a cgltf checkout given on its command line (never vendored). */
#define CGLTF_IMPLEMENTATION
#include "cgltf.h"
#include "load_common.h"

__attribute__((noinline)) int peer_load_once(const char* path, int validate) {
    cgltf_options options = {0};
    cgltf_data* data = NULL;
    if (cgltf_parse_file(&options, path, &data) != cgltf_result_success) return 1;
    int failed = cgltf_load_buffers(&options, data, path) != cgltf_result_success;
    if (!failed && validate) failed = cgltf_validate(data) != cgltf_result_success;
    cgltf_free(data);
    return failed;
}

int main(int argc, char** argv) { return peer_main("cgltf", argc, argv, peer_load_once); }
