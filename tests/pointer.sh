#!/usr/bin/env bash
# KHR_animation_pointer conformance: `gltfanim sample` against the spec reference sampling of
# CORPUS/pointer/expected (node TRS, weights, world and joint matrices, and the "properties" of every
# sample), compared by ../shared/tools/compare_ga.py at 1e-5 as CORPUS/pointer/README.md shows.
#   pointer.sh GLTFANIM CORPUS_DIR
# Also samples the pointer assets without an expected file (the invalid UnityGLTF original) and the
# Khronos validator's KHR_animation_pointer test assets: each must be sampled (exit 0) or refused with
# a diagnostic code (exit 1); a crash or any other exit fails.
# Exits 77 (ctest skip) only when the corpus is absent; with the corpus present every check must pass.
#
# Every file, the real UnityGLTF asset (AnimateAllTheThings_ratified, an 8-bone chain under a 100x
# scale) included, is checked at 1e-5 on every field: `sample` composes world and joint matrices from
# local values interpolated in double (ga_sample_raw_f64), as the reference does. (From float32 locals,
# even correctly rounded ones, that asset's world matrices are off by up to 1.75e-5.)
set -u
cli=${1:?usage: pointer.sh GLTFANIM CORPUS_DIR}
corpus=${2:?usage: pointer.sh GLTFANIM CORPUS_DIR}
dir="$corpus/pointer"
compare="$corpus/../tools/compare_ga.py"

if [ ! -d "$corpus" ]; then
    echo "SKIP: corpus absent ($corpus not found)"
    exit 77
fi
for need in "$dir/expected" "$compare"; do
    if [ ! -e "$need" ]; then
        echo "FAIL: the corpus is present but $need is missing"
        exit 1
    fi
done

py=$(python3 -c 'import sys; print(sys.executable)' 2>/dev/null) || py=python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0

pass() { passed=$((passed + 1)); echo "PASS $*"; }
fail() { failed=$((failed + 1)); echo "FAIL $*"; }

# compare ASSET_PATH EXPECTED TOLERANCE
compare_one() {
    local asset=$1 expected=$2 tol=$3
    local label="$asset (tol $tol)"
    local times
    times=$("$py" "$compare" --times "$expected" all) || { fail "$label: cannot read $expected"; return; }
    if ! "$cli" sample "$dir/$asset" --animation all --times "$times" --format json -q >"$tmp/actual.json" \
        2>"$tmp/err.txt"; then
        fail "$label: gltfanim sample failed: $(head -c 300 "$tmp/err.txt")"
        return
    fi
    "$py" "$compare" "$expected" "$tmp/actual.json" --tol "$tol" >"$tmp/report.txt" 2>&1
    local verdict
    verdict=$(tail -n 1 "$tmp/report.txt")
    case "$verdict" in
    "conformance: PASS"*) pass "$label: ${verdict#conformance: }" ;;
    *) fail "$label: $verdict"; sed 's/^/    /' "$tmp/report.txt" | head -n 20 ;;
    esac
}

# sample_only ASSET: exit 0, or exit 1 with at least one diagnostic code on stderr; never a crash.
sample_only() {
    local asset=$1 code
    "$cli" sample "$asset" --animation all --times 0,0.5,1 --format json >"$tmp/actual.json" 2>"$tmp/err.txt"
    code=$?
    local name=${asset#"$corpus/"}
    if [ "$code" -eq 0 ]; then
        if "$py" -c 'import json,sys; d=json.load(open(sys.argv[1])); assert all("properties" in s for r in d["runs"] for s in r["samples"])' \
            "$tmp/actual.json" 2>/dev/null; then
            pass "$name: sampled"
        else
            fail "$name: exit 0 but the output is not JSON samples with \"properties\""
        fi
    elif [ "$code" -eq 1 ] && grep -Eq '[A-Z][A-Z0-9_]{3,} at ' "$tmp/err.txt"; then
        pass "$name: refused ($(grep -Eo '[A-Z][A-Z0-9_]{3,} at [^:]*' "$tmp/err.txt" | head -n 1))"
    else
        fail "$name: exit $code: $(head -c 300 "$tmp/err.txt")"
    fi
}

# Every expected file names its asset: the path under pointer/ with '/' -> '_' + .json.gz.
checked=0
declare -A asset_of
while IFS= read -r path; do
    rel=${path#"$dir/"}
    asset_of["${rel//\//_}.json.gz"]=$rel
done < <(find "$dir" -path "$dir/expected" -prune -o -type f \( -name '*.gltf' -o -name '*.glb' \) -print | sort)
declare -A has_expected
for expected in "$dir"/expected/*.json.gz; do
    [ -e "$expected" ] || continue
    base=$(basename "$expected")
    asset=${asset_of[$base]:-}
    if [ -z "$asset" ]; then
        fail "$base: no asset under $dir for this expected file"
        continue
    fi
    has_expected[$asset]=1
    checked=$((checked + 1))
    compare_one "$asset" "$expected" 1e-5
done
if [ "$checked" -eq 0 ]; then
    fail "no expected files in $dir/expected"
fi

# --times keys (the default) gives the reference's sample times: every key of every channel, pointer
# channels included, midpoints, last + 0.25 and 0; durations include pointer channels too.
for asset in ptr_s201.gltf ptr_s205.glb; do
    expected="$dir/expected/${asset}.json.gz"
    [ -e "$expected" ] || { fail "$asset: $expected missing"; continue; }
    if "$cli" sample "$dir/$asset" --animation all --format json -q >"$tmp/keys.json" 2>"$tmp/err.txt" &&
        "$py" - "$expected" "$tmp/keys.json" >"$tmp/keys_report.txt" 2>&1 <<'EOF'
import gzip, json, struct, sys
f32 = lambda x: struct.unpack('<f', struct.pack('<f', float(x)))[0]
e = json.load(gzip.open(sys.argv[1])); a = json.load(open(sys.argv[2]))
runs = {r['animation']: r for r in a['runs']}
for r in e['runs']:
    got = runs[r['anim']]
    want = [f32(s['t']) for s in r['samples']]
    have = [f32(s['time']) for s in got['samples']]
    assert want == have, ('times of animation %d differ' % r['anim'], want[:8], have[:8])
    assert abs(got['duration'] - r['duration']) <= 1e-6, ('duration', r['anim'], got['duration'], r['duration'])
EOF
    then
        pass "$asset: --times keys and durations match the reference"
    else
        fail "$asset: --times keys or durations differ: $(tail -c 300 "$tmp/keys_report.txt") $(head -c 300 "$tmp/err.txt")"
    fi
done

# The table format lists the properties of each sample.
if "$cli" sample "$dir/ptr_s201.gltf" --animation 0 --time 0.5 -q >"$tmp/table.txt" 2>&1 &&
    grep -q '^  properties$' "$tmp/table.txt" &&
    grep -Eq '^    /materials/[0-9]+/[^ ]+  +-?[0-9]' "$tmp/table.txt"; then
    pass "ptr_s201.gltf: the table lists the properties"
else
    fail "ptr_s201.gltf: no properties in the table: $(head -c 300 "$tmp/table.txt")"
fi

# The assets without an expected file (the invalid real-world original) and the validator's tests.
for asset in "${asset_of[@]}"; do
    [ -n "${has_expected[$asset]:-}" ] || sample_only "$dir/$asset"
done
validator="$corpus/validator/ext/KHR_animation_pointer"
if [ -d "$validator" ]; then
    while IFS= read -r path; do sample_only "$path"; done < <(find "$validator" -name '*.gltf' -o -name '*.glb' | sort)
else
    fail "$validator missing"
fi

echo "pointer: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
