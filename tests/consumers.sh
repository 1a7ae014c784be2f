#!/usr/bin/env bash
# Builds tests/consumer against gltfanim in the three ways applications consume it, for a static and a
# shared library:
#   1. add_subdirectory(<repo>)                      (no tests/tools/examples/install rules leak in)
#   2. find_package(gltfanim CONFIG) after `cmake --install --prefix P`, and after a DESTDIR install
#   3. pkg-config gltfanim (CMake's pkg_check_modules and a plain `cc $(pkg-config --cflags --libs)`)
# and runs each consumer. Usage: tests/consumers.sh [WORK_DIR]   (default: a fresh temporary folder)
# The last line is "N passed, N failed"; the exit status is 1 when something failed.
set -uo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
consumer="$repo/tests/consumer"
if [ $# -gt 0 ]; then
    work=$1; rm -rf "$work"; mkdir -p "$work"; keep=1
else
    work=$(mktemp -d "${TMPDIR:-/tmp}/ga-consumers.XXXXXX"); keep=0   # removed when everything passed
fi
work=$(cd "$work" && pwd)
jobs=$(nproc 2>/dev/null || echo 2)
cc=${CC:-cc}
passed=0 failed=0

run() {  # run LABEL FUNCTION ARGS...: the function runs with `set -e` in a subshell, output to a log
    local label=$1; shift
    local log="$work/$(echo "$label" | tr -c 'A-Za-z0-9\n' '_').log"
    ( set -e; "$@" ) >"$log" 2>&1
    if [ $? -eq 0 ]; then
        passed=$((passed + 1)); echo "ok    $label"
    else
        failed=$((failed + 1)); echo "FAIL  $label (log: $log)"; tail -n 30 "$log" | sed 's/^/      /'
    fi
}

build_library() {  # KIND SHARED
    cmake -S "$repo" -B "$work/$1/build" -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS="$2" \
        -DGA_BUILD_TESTS=OFF -DGA_BUILD_TOOLS=OFF -DGA_BUILD_EXAMPLES=OFF -DGA_BUILD_BENCH=OFF \
        -DCMAKE_INSTALL_PREFIX=/opt/gltfanim-consumer-test
    cmake --build "$work/$1/build" -j "$jobs"
}

check_tree() {  # ROOT PREFIX_IN_PC LIBRARY_FILE: the installed layout and the .pc prefix
    test -f "$1/include/gltfanim.h"
    test -f "$1/lib/$3"
    test -f "$1/lib/cmake/gltfanim/gltfanimConfig.cmake"
    test -f "$1/lib/cmake/gltfanim/gltfanimConfigVersion.cmake"
    test -f "$1/lib/cmake/gltfanim/gltfanimTargets.cmake"
    grep -qxF "prefix=$2" "$1/lib/pkgconfig/gltfanim.pc"
}

install_prefix() {  # KIND LIBFILE: cmake --install --prefix overrides the configured prefix
    cmake --install "$work/$1/build" --prefix "$work/$1/prefix"
    check_tree "$work/$1/prefix" "$work/$1/prefix" "$2"
}

install_destdir() {  # KIND LIBFILE: DESTDIR staging of the configured prefix
    DESTDIR="$work/$1/stage" cmake --install "$work/$1/build"
    check_tree "$work/$1/stage/opt/gltfanim-consumer-test" "/opt/gltfanim-consumer-test" "$2"
}

consume_cmake() {  # NAME SHARED MODE CMAKE_ARGS...
    local dir="$work/consumer-$1"; shift
    local shared=$1 mode=$2; shift 2
    cmake -S "$consumer" -B "$dir" -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS="$shared" \
        -DGA_CONSUMER_MODE="$mode" "$@"
    cmake --build "$dir" -j "$jobs"
    "$dir/consumer"
}

consume_pkgconfig_raw() {  # KIND
    local prefix="$work/$1/prefix"
    export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
    echo "pkg-config --cflags --libs gltfanim: $(pkg-config --cflags --libs gltfanim)"
    # shellcheck disable=SC2046
    "$cc" -std=c11 -Wall -Wextra -Wpedantic -Werror "$consumer/consumer.c" -o "$work/$1/consumer-raw" \
        $(pkg-config --cflags --libs gltfanim) -lm
    LD_LIBRARY_PATH="$prefix/lib" "$work/$1/consumer-raw"
}

echo "consumers: work folder $work"
for kind in static shared; do
    if [ "$kind" = static ]; then shared=OFF; libfile=libgltfanim.a; else shared=ON; libfile=libgltfanim.so; fi
    run "$kind: build the library" build_library "$kind" "$shared"
    run "$kind: cmake --install --prefix" install_prefix "$kind" "$libfile"
    run "$kind: DESTDIR=... cmake --install" install_destdir "$kind" "$libfile"
    run "$kind: add_subdirectory" consume_cmake "$kind-subdirectory" "$shared" subdirectory \
        -DGLTFANIM_SOURCE_DIR="$repo"
    run "$kind: find_package(gltfanim CONFIG), --prefix install" consume_cmake "$kind-package" "$shared" package \
        -DCMAKE_PREFIX_PATH="$work/$kind/prefix"
    run "$kind: find_package(gltfanim CONFIG), DESTDIR install" consume_cmake "$kind-package-destdir" "$shared" \
        package -DCMAKE_PREFIX_PATH="$work/$kind/stage/opt/gltfanim-consumer-test"
    PKG_CONFIG_PATH="$work/$kind/prefix/lib/pkgconfig" \
        run "$kind: pkg_check_modules(gltfanim)" consume_cmake "$kind-pkgconfig" "$shared" pkgconfig
    run "$kind: cc \$(pkg-config --cflags --libs gltfanim)" consume_pkgconfig_raw "$kind"
done

[ "$failed" -eq 0 ] && [ "$keep" -eq 0 ] && rm -rf "$work"
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
