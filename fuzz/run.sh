#!/usr/bin/env bash
# Builds the fuzz targets (fuzz/build.sh), replays the seed corpus (and fuzz/corpus/<target>/ when
# present) through every target, then runs each one for FUZZ_SECONDS (default 30) on the generated
# seeds plus its own growing corpus, with the gltf dictionary and tight resource limits.
# FUZZ_SECONDS_<target> overrides the time of one target (e.g. FUZZ_SECONDS_fuzz_load=60).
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
    override="FUZZ_SECONDS_$name"
    target_seconds=${!override:-$seconds}
    replay=("$out/seeds")
    [ -d "$repo/fuzz/corpus/$name" ] && replay+=("$repo/fuzz/corpus/$name")
    if ! "$binary" -runs=0 -rss_limit_mb=1024 -malloc_limit_mb=256 -timeout=5 "${replay[@]}" >"$out/$name.replay.log" 2>&1; then
        failed=$((failed + 1))
        echo "FAIL  $name: replaying ${replay[*]} (log: $out/$name.replay.log)"
        grep -m 1 -A 40 -E 'ERROR: |runtime error|SUMMARY' "$out/$name.replay.log" | head -n 60 | sed 's/^/      /' || true
        continue
    fi
    echo "replayed $(grep -o 'files: [0-9]*' "$out/$name.replay.log" | head -n 1 | sed 's/files: //') inputs through $name; fuzzing for ${target_seconds}s"
    if "$binary" -max_total_time="$target_seconds" -rss_limit_mb=1024 -malloc_limit_mb=256 -timeout=5 \
        -dict="$repo/fuzz/gltf.dict" -artifact_prefix="$out/artifacts/$name-" -print_final_stats=1 \
        "$out/corpus/$name" "${replay[@]}" >"$log" 2>&1; then
        passed=$((passed + 1))
        runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
        cov=$(grep -o 'cov: [0-9]*' "$log" | tail -n 1)
        speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
        echo "ok    $name: ${runs:-?} runs (${speed:-?} exec/s), ${cov:-cov: ?}, corpus $(ls "$out/corpus/$name" | wc -l) files"
    else
        failed=$((failed + 1))
        echo "FAIL  $name (log: $log)"
        grep -m 1 -A 40 -E 'ERROR: |runtime error|SUMMARY' "$log" | head -n 60 | sed 's/^/      /' || tail -n 40 "$log"
        ls "$out/artifacts/$name-"* 2>/dev/null | sed 's/^/      reproducer: /' || true
    fi
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
