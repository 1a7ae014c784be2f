#!/bin/sh
# bench/compress_validate.sh: runs `gltfanim optimize` (core and --meshopt) on the shared corpus's real/
# and variants/ assets and hands every output to the Khronos glTF-Validator (../shared/tools/validate.mjs
# installed in a scratch folder, see ../shared/tools/README.md). Not a ctest test: it needs Node and npm.
# Usage: bench/compress_validate.sh GLTFANIM CORPUS_DIR VALIDATE_MJS [ERROR]
# Prints one line per output (validator error / warning counts, and inputs whose validator errors are
# the input's own); exits 1 when an output has more validator errors than its input.
cli=$1 corpus=$2 validate=$3 error=${4:-0.0001}
if [ ! -x "$cli" ] || [ ! -d "$corpus/real" ] || [ ! -f "$validate" ]; then
    echo "usage: $0 GLTFANIM CORPUS_DIR VALIDATE_MJS [ERROR]" >&2
    exit 2
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/compress_validate.XXXXXX") || exit 1
trap 'rm -rf "$work"' EXIT
count() { node "$validate" "$1" 2>/dev/null | head -n 1 | sed -n 's/.*errors=\([0-9]*\).*/\1/p'; }
worse=0 total=0
for f in $(find "$corpus/real" "$corpus/variants" -name '*.gltf' -o -name '*.glb' | sort); do
    base=$(basename "$f")
    before=$(count "$f")
    for mode in core meshopt; do
        flag=""
        [ $mode = meshopt ] && flag=--meshopt
        out="$work/$mode.$base"
        if ! "$cli" optimize "$f" "$out" --error "$error" $flag >/dev/null 2>"$work/err"; then
            echo "FAILED optimize $mode $base: $(head -n 1 "$work/err")"
            worse=$((worse + 1))
            continue
        fi
        after=$(count "$out")
        total=$((total + 1))
        echo "$mode $base: validator errors $before -> $after"
        [ "${after:-999}" -gt "${before:-0}" ] && worse=$((worse + 1))
    done
    rm -f "$work"/*
done
echo "$total outputs, $worse with more validator errors than their input (or failed)"
[ "$worse" -eq 0 ]
