#!/bin/sh
# Builds bench/peers/ozz_bench.cc against an ozz-animation build (never vendored, never run in CI).
#   OZZ_DIR=/path/to/ozz-animation OZZ_BUILD=/path/to/its/cmake/build [CXXFLAGS=...] bench/peers/build_ozz_bench.sh OUT
# OZZ_BUILD must hold libozz_animation.a and libozz_base.a (cmake targets ozz_animation ozz_base;
# -Dozz_build_postfix=OFF). CXXFLAGS must match the ozz build's (e.g. "-O3" for its SSE2 path,
# "-O3 -mavx2 -mfma" for its AVX2 path). Convert the clips with ozz's gltf2ozz first, e.g.
#   gltf2ozz --file=pab_run.glb --config_file=cfg.json   # cfg.json: see docs/BENCHMARKS.md
set -eu
: "${OZZ_DIR:?set OZZ_DIR to the ozz-animation source tree}"
: "${OZZ_BUILD:?set OZZ_BUILD to its cmake build directory}"
out=${1:-ozz_bench}
here=$(dirname "$0")
anim=$(find "$OZZ_BUILD" -name 'libozz_animation.a' | head -n 1)
base=$(find "$OZZ_BUILD" -name 'libozz_base.a' | head -n 1)
[ -n "$anim" ] && [ -n "$base" ] || { echo "libozz_animation.a / libozz_base.a not found under $OZZ_BUILD" >&2; exit 1; }
${CXX:-c++} -std=c++17 ${CXXFLAGS:--O3} -I"$OZZ_DIR/include" "$here/ozz_bench.cc" "$anim" "$base" -o "$out"
echo "built $out"
