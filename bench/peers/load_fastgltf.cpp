// fastgltf side of the loading comparison: GltfDataBuffer::FromPath + Parser::loadGltf with
// LoadExternalBuffers (GLB buffers are loaded by default) (+ fastgltf::validate). Built by
// load_peers.sh against a fastgltf checkout and its simdjson (never vendored).
#include <fastgltf/core.hpp>

#include "load_common.h"

static fastgltf::Parser* parser;

extern "C" __attribute__((noinline)) int peer_load_once(const char* path, int validate) {
    std::filesystem::path file = path;
    auto data = fastgltf::GltfDataBuffer::FromPath(file);
    if (data.error() != fastgltf::Error::None) return 1;
    auto asset = parser->loadGltf(data.get(), file.parent_path(), fastgltf::Options::LoadExternalBuffers);
    if (asset.error() != fastgltf::Error::None) return 1;
    if (validate && fastgltf::validate(asset.get()) != fastgltf::Error::None) return 1;
    return 0;
}

int main(int argc, char** argv) {
    fastgltf::Parser p; // created once, as an application would (it holds the simdjson parser)
    parser = &p;
    return peer_main("fastgltf", argc, argv, peer_load_once);
}
