#!/bin/sh
# Interleaved side-by-side runs of ozz-animation (bench/peers/ozz_bench.cc) and bench_sample on the
# issue-12 cells: ROUNDS rounds of (each ozz binary, then each gltfanim kernel path), every run a
# median of REPS, JSON per run in OUT. Not run in CI.
#   OZZ_BENCHES="/tmp/ozz_bench_sse2 /tmp/ozz_bench_avx2" OZZ_DATA=/tmp/ozz-data \
#   BENCH_SAMPLE=build-perf/bench/bench_sample CORPUS=../shared/corpus KERNELS="auto avx2" \
#   ROUNDS=3 REPS=7 OUT=/tmp/compare bench/peers/compare.sh
# OZZ_DATA holds gltf2ozz's output: pab_run/{skeleton,run}.ozz, pab_character/{skeleton,atlas}.ozz,
# cesium/{skeleton,animation_0}.ozz. bench/peers/summary.py prints the table from OUT.
# BENCH_SAMPLES="before=/old/bench_sample after=/new/bench_sample" measures several gltfanim builds in
# the same rounds (default: gltfanim=$BENCH_SAMPLE).
set -eu
: "${OZZ_BENCHES:?}" "${OZZ_DATA:?}" "${CORPUS:?}"
BENCH_SAMPLES=${BENCH_SAMPLES:-gltfanim=${BENCH_SAMPLE:?}}
KERNELS=${KERNELS:-auto avx2}
ROUNDS=${ROUNDS:-3}
REPS=${REPS:-7}
OUT=${OUT:-/tmp/ga-compare}
mkdir -p "$OUT"
for round in $(seq 1 "$ROUNDS"); do
    for ozz in $OZZ_BENCHES; do
        name=$(basename "$ozz")
        "$ozz" --reps "$REPS" --json \
            pab_run "$OZZ_DATA/pab_run/skeleton.ozz" "$OZZ_DATA/pab_run/run.ozz" \
            atlas "$OZZ_DATA/pab_character/skeleton.ozz" "$OZZ_DATA/pab_character/atlas.ozz" \
            cesium "$OZZ_DATA/cesium/skeleton.ozz" "$OZZ_DATA/cesium/animation_0.ozz" > "$OUT/$name.$round.json"
    done
    for build in $BENCH_SAMPLES; do
        name=${build%%=*}
        bench=${build#*=}
        for kernel in $KERNELS; do
            for only in "(corpus)" atlas; do
                tag=$(echo "$only" | tr -dc 'a-z')
                "$bench" --reps "$REPS" --kernel "$kernel" --only "$only" --json "$CORPUS" \
                    > "$OUT/${name}_$kernel.$tag.$round.json"
            done
        done
    done
done
echo "results in $OUT"
