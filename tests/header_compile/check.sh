#!/usr/bin/env bash
# Compiles include/gltfanim.h as C99/C11/C17 and C++98..C++20 with gcc and clang (whichever are
# installed), every warning on and -Werror. With a library argument (libgltfanim.a or .so), also links
# one C and one C++ program against it per compiler and runs them (this proves extern "C").
#   tests/header_compile/check.sh [path/to/libgltfanim.{a,so}]
# The last line is "N passed, N failed"; the exit status is 1 when something failed.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
include="$here/../../include"
library=${1:-}
out=$(mktemp -d "${TMPDIR:-/tmp}/ga-header.XXXXXX")
trap 'rm -rf "$out"' EXIT

common=(-I"$include" -Wall -Wextra -Wpedantic -Werror -Wshadow -Wconversion -Wsign-conversion -Wundef)
cflags=(-Wstrict-prototypes -Wmissing-prototypes -Wcast-qual)
cxxflags=(-Wold-style-cast -Wcast-qual)
passed=0 failed=0

run() {  # run LABEL COMMAND...
    local label=$1; shift
    if "$@" >"$out/log" 2>&1; then
        passed=$((passed + 1)); echo "ok    $label"
    else
        failed=$((failed + 1)); echo "FAIL  $label"; sed 's/^/      /' "$out/log"
    fi
}

link=()
if [ -n "$library" ]; then
    link=("$library" -lmeshoptimizer -lm -Wl,-rpath,"$(dirname "$library")")
fi

for cc in gcc clang-14 clang; do
    command -v "$cc" >/dev/null 2>&1 || continue
    [ "$cc" = clang ] && command -v clang-14 >/dev/null 2>&1 && continue
    for std in c99 c11 c17; do
        run "$cc -std=$std" "$cc" -std=$std "${common[@]}" "${cflags[@]}" -c "$here/compile_c99.c" -o "$out/c.o"
    done
    if [ ${#link[@]} -gt 0 ]; then
        run "$cc -std=c99 link+run" sh -c '"$@" && "$0"' "$out/c_$cc" \
            "$cc" -std=c99 "${common[@]}" "${cflags[@]}" "$here/compile_c99.c" -o "$out/c_$cc" "${link[@]}"
    fi
done

for cxx in g++ clang++-14 clang++; do
    command -v "$cxx" >/dev/null 2>&1 || continue
    [ "$cxx" = clang++ ] && command -v clang++-14 >/dev/null 2>&1 && continue
    for std in c++98 c++11 c++17 c++20; do
        run "$cxx -std=$std" "$cxx" -std=$std "${common[@]}" "${cxxflags[@]}" -c "$here/compile_cxx.cpp" -o "$out/cxx.o"
    done
    if [ ${#link[@]} -gt 0 ]; then
        run "$cxx -std=c++11 link+run" sh -c '"$@" && "$0"' "$out/cxx_$cxx" \
            "$cxx" -std=c++11 "${common[@]}" "${cxxflags[@]}" "$here/compile_cxx.cpp" -o "$out/cxx_$cxx" "${link[@]}"
    fi
done

if [ $((passed + failed)) -eq 0 ]; then
    echo "no C or C++ compiler found"; failed=1
fi
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
