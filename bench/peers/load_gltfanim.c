/* gltfanim side of the loading comparison: ga_load_file with default options, which is what
 * `gltfanim validate` runs (JSON, document, buffers, accessor checks and ga_validate); VALIDATE=0
 * sets skip_validation. Built by load_peers.sh against a gltfanim build folder. */
#include "gltfanim.h"
#include "load_common.h"

#include <string.h>

__attribute__((noinline)) int peer_load_once(const char* path, int validate) {
    ga_load_options options;
    memset(&options, 0, sizeof options);
    options.skip_validation = !validate;
    ga_document* doc = NULL;
    ga_result r = ga_load_file(&options, path, &doc);
    ga_document_free(doc);
    return r != GA_SUCCESS;
}

int main(int argc, char** argv) { return peer_main("gltfanim", argc, argv, peer_load_once); }
