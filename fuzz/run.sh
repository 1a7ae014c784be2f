#!/usr/bin/env bash
# Builds the fuzz targets (fuzz/build.sh) and runs each one for FUZZ_SECONDS (default 30) on the
# generated seeds plus its own growing corpus, with the gltf dictionary and tight resource limits.
# Crashes are written to OUT_DIR/artifacts/.
#   FUZZ_SECONDS=30 fuzz/run.sh [OUT_DIR]    (default: build-fuzz)
# The last line is "N passed, N failed"; the exit status is 1 when a target crashed.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-build-fuzz}
seconds=${FUZZ_SECONDS:-30}
"$repo/fuzz/build.sh" "$out"
out=$(cd "$out" && pwd)
mkdir -p "$out/artifacts" "$out/corpus"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
passed=0 failed=0
for binary in "$out"/fuzz_*; do
    [ -x "$binary" ] || continue
    name=$(basename "$binary")
    mkdir -p "$out/corpus/$name"
    log="$out/$name.log"
    echo "fuzzing $name for ${seconds}s"
    if "$binary" -max_total_time="$seconds" -rss_limit_mb=1024 -malloc_limit_mb=256 -timeout=5 \
        -dict="$repo/fuzz/gltf.dict" -artifact_prefix="$out/artifacts/$name-" -print_final_stats=1 \
        "$out/corpus/$name" "$out/seeds" >"$log" 2>&1; then
        passed=$((passed + 1))
        runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
        cov=$(grep -o 'cov: [0-9]*' "$log" | tail -n 1)
        echo "ok    $name: ${runs:-?} runs, ${cov:-cov: ?}, corpus $(ls "$out/corpus/$name" | wc -l) files"
    else
        failed=$((failed + 1))
        echo "FAIL  $name (log: $log)"
        grep -m 1 -A 40 -E 'ERROR: |runtime error|SUMMARY' "$log" | head -n 60 | sed 's/^/      /' || tail -n 40 "$log"
        ls "$out/artifacts/$name-"* 2>/dev/null | sed 's/^/      reproducer: /' || true
    fi
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
