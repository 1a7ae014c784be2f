#!/usr/bin/env bash
# Builds the web viewer with emscripten into OUT_DIR (default build/web):
#   web/build.sh [OUT_DIR]
# OUT_DIR gets index.html, viewer.js, gltfanim_viewer.js (the emscripten glue) and
# gltfanim_viewer.wasm: the library sources as they are (src/**/*.c: scalar kernels under
# emscripten, meshopt decoding left out: Debian ships no wasm libmeshoptimizer) plus web/viewer_api.c.
# Objects are kept in OUT_DIR/obj and rebuilt only when a source or header changed. Exits 77 when
# emcc is missing (the tests' skip code). Environment: EMCC (default emcc), WEB_OPT (default -O2),
# WEB_SIMD (default 1, see below), JOBS (default nproc).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/build/web}
emcc=${EMCC:-emcc}
opt=${WEB_OPT:--O2}
jobs=${JOBS:-$(nproc 2>/dev/null || echo 2)}
if ! command -v "$emcc" >/dev/null 2>&1; then
    echo "web/build.sh: $emcc not found (Debian: apt-get install emscripten)" >&2
    exit 77
fi
# Debian's emscripten runs its JS optimizer with node and Debian's node-acorn (in /usr/share/nodejs,
# which only Debian's own nodejs searches by default).
export NODE_PATH=${NODE_PATH:+$NODE_PATH:}/usr/share/nodejs
mkdir -p "$out/obj"
out=$(cd "$out" && pwd)

# Same warnings as the native build, fatal (-Werror); -ffp-contract=off keeps the kernels' bits (docs/ARCHITECTURE.md).
cflags=(-std=c11 "$opt" -ffp-contract=off -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror
    -I"$root/include" -I"$root/src" -DGA_BUILDING_LIBRARY -DGA_WITH_MESHOPT=0)
# WEB_SIMD=1 (the default) compiles the SSE2 kernels through emscripten's SSE2-on-SIMD128 headers
# (-msse2 -msimd128): kernels_dispatch.c then picks them as on x86-64. They use only exact IEEE
# operations (add, mul, div, sqrt, compares, bit masks), so they give the scalar kernels' bits.
# WEB_SIMD=0: the scalar kernels only (for browsers without WebAssembly SIMD).
if [ "${WEB_SIMD:-1}" = 1 ]; then cflags+=(-msimd128 -msse2); fi
# Every header may be included by any source: an object is stale when it is older than its source,
# any header, or this script, or was compiled with other flags.
newest_header=$(find "$root/include" "$root/src" -name '*.h' -newer "$out/obj/.stamp" 2>/dev/null | head -n 1 || true)
[ -f "$out/obj/.stamp" ] || newest_header=all
[ "$root/web/build.sh" -nt "$out/obj/.stamp" ] && newest_header=all
[ "$(cat "$out/obj/.flags" 2>/dev/null)" = "${cflags[*]}" ] || newest_header=all
echo "${cflags[*]}" >"$out/obj/.flags"

mapfile -t sources < <(cd "$root" && find src -name '*.c' | sort; echo web/viewer_api.c)
stale=()
objects=()
for src in "${sources[@]}"; do
    obj="$out/obj/$(echo "$src" | tr '/' '_' | sed 's/\.c$/.o/')"
    objects+=("$obj")
    if [ -n "$newest_header" ] || [ ! -f "$obj" ] || [ "$root/$src" -nt "$obj" ]; then
        stale+=("$src")
    fi
done
touch "$out/obj/.stamp.new"
if [ "${#stale[@]}" -gt 0 ]; then
    echo "web: compiling ${#stale[@]} sources with $("$emcc" --version 2>/dev/null | sed -n 1p)"
    export root out emcc
    printf '%s\n' "${stale[@]}" | xargs -P "$jobs" -I{} bash -c \
        'src={}; obj="$out/obj/$(echo "$src" | tr "/" "_" | sed "s/\.c$/.o/")"; '"$emcc"' '"${cflags[*]}"' -c "$root/$src" -o "$obj"'
fi
mv "$out/obj/.stamp.new" "$out/obj/.stamp"

wasm="$out/gltfanim_viewer.wasm"
relink=0
[ -f "$wasm" ] || relink=1
for obj in "${objects[@]}"; do [ "$obj" -nt "$wasm" ] && relink=1; done
if [ "$relink" = 1 ]; then
    echo "web: linking $out/gltfanim_viewer.js"
    "$emcc" "$opt" "${objects[@]}" -o "$out/gltfanim_viewer.js" \
        -sMODULARIZE=1 -sEXPORT_NAME=createGltfanimViewer -sENVIRONMENT=web -sFILESYSTEM=0 \
        -sALLOW_MEMORY_GROWTH=1 -sINITIAL_MEMORY=33554432 -sTOTAL_STACK=1048576 \
        -sEXPORTED_FUNCTIONS=_malloc,_free -sEXPORTED_RUNTIME_METHODS=ccall,cwrap,UTF8ToString
fi
cp "$root/web/index.html" "$root/web/viewer.js" "$out/"
js_gz=$(cat "$out/gltfanim_viewer.js" "$out/viewer.js" | gzip -9 | wc -c)
wasm_gz=$(gzip -9 <"$wasm" | wc -c)
echo "web: $out (wasm $(wc -c <"$wasm") B, $wasm_gz B gzipped; JS glue + viewer.js $js_gz B gzipped)"
