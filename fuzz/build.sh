#!/usr/bin/env bash
# Builds every fuzz/fuzz_*.c (each defines LLVMFuzzerTestOneInput) as a libFuzzer binary with ASan and
# UBSan, linked with every .c under src/, and writes the generated seed corpus.
#   fuzz/build.sh [OUT_DIR]          (default: build-fuzz; FUZZ_CC overrides clang-14)
# Produces OUT_DIR/fuzz_<name> and OUT_DIR/seeds/.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-build-fuzz}
mkdir -p "$out/obj"
out=$(cd "$out" && pwd)
cc=${FUZZ_CC:-clang-14}
command -v "$cc" >/dev/null || { echo "error: $cc not found (apt-get install clang-14 libclang-rt-14-dev)" >&2; exit 1; }

sanitize=(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
# -ffp-contract=off: the kernel paths are compared bit for bit (as in CMakeLists.txt).
cflags=(-g -O1 -std=c11 -Wall -Wextra -D_POSIX_C_SOURCE=200809L -DGA_BUILDING_LIBRARY -DGA_FUZZING -DGA_WITH_MESHOPT=1
        -ffp-contract=off -I"$repo/include" -I"$repo/src" "${sanitize[@]}")

# The library once, with coverage instrumentation but without libFuzzer's main.
rm -f "$out"/obj/*.o
pids=()
while IFS= read -r source; do
    "$cc" "${cflags[@]}" -fsanitize=fuzzer-no-link -c "$source" -o "$out/obj/$(basename "$source" .c).o" &
    pids+=($!)
done < <(find "$repo/src" -name '*.c' | LC_ALL=C sort)
for pid in "${pids[@]}"; do wait "$pid"; done
count=0
for source in "$repo"/fuzz/fuzz_*.c; do
    [ -e "$source" ] || continue
    name=$(basename "$source" .c)
    "$cc" "${cflags[@]}" -fsanitize=fuzzer "$source" "$out"/obj/*.o -lmeshoptimizer -lm -o "$out/$name"
    echo "built $out/$name"
    count=$((count + 1))
done
[ "$count" -gt 0 ] || echo "warning: no fuzz/fuzz_*.c targets found"
rm -rf "$out/seeds"
python3 "$repo/fuzz/make_seeds.py" "$out/seeds"
