#!/usr/bin/env bash
# Conformance: `gltfanim sample` against the three.js r187 reference sampling in CORPUS/expected.
#   conformance.sh GLTFANIM CORPUS_DIR [FILTER]
# Every asset under CORPUS/real and CORPUS/variants with an expected file (asset path with '/' -> '_'
# + .json.gz) is sampled at the expected times and compared by ../shared/tools/compare_ga.py
# (tolerance 1e-5, rotations up to sign). Prints PASS/FAIL per file and "N passed, N failed".
# FILTER (optional) is a substring an asset path must contain.
#
# Deliberate deviations from three.js, and how they are handled here:
# - Signed normalized decode: gltfanim clamps max(c/127, -1) / max(c/32767, -1) as the spec requires,
#   three does not. No corpus asset stores -128 or -32768 in an animation output, so no expected file
#   differs; the clamp is covered by tests/test_sample.c (decode of -128 / -32768).
# - Nodes outside the evaluated scene: gltfanim animates every node (the rig holds all nodes), three
#   binds tracks only to nodes in the scene. An expected file with such nodes marks them
#   "inScene": false; none of the corpus has one. If one appears, this script reports it per file
#   (NOTE line) so a failure there is recognised as this deviation instead of a sampling bug.
# - Rotations: the expected files were made with --normalize-rotations; gltfanim always normalizes.
set -u
cli=${1:?usage: conformance.sh GLTFANIM CORPUS_DIR [FILTER]}
corpus=${2:?usage: conformance.sh GLTFANIM CORPUS_DIR [FILTER]}
filter=${3:-}
compare="$corpus/../tools/compare_ga.py"

if [ ! -d "$corpus" ]; then
    echo "SKIP: corpus absent ($corpus not found)"
    exit 77   # ctest SKIP_RETURN_CODE
fi
if [ ! -d "$corpus/expected" ]; then
    echo "FAIL: the corpus is present but $corpus/expected is missing"
    exit 1
fi
if [ ! -f "$compare" ]; then
    echo "FAIL: $compare not found"
    exit 1
fi

# The real interpreter, resolved once: version-manager shims cost ~0.5 s per call.
py=$(python3 -c 'import sys; print(sys.executable)' 2>/dev/null) || py=python3
passed=0
failed=0
out=$(mktemp)
trap 'rm -f "$out"' EXIT

out_of_scene_nodes() { # prints the node indices marked inScene:false in an expected file
    "$py" -c 'import gzip,json,sys
d=json.load(gzip.open(sys.argv[1]))
print(",".join(sorted({str(n["node"]) for r in d["runs"] for s in r["samples"] for n in s["nodes"] if n.get("inScene") is False})))' "$1"
}

# GA_WITH_MESHOPT=0 (a build without libmeshoptimizer): the EXT_meshopt_compression assets (gltfpack
# -c, gltf-transform meshopt) must be refused with MESHOPT_UNSUPPORTED instead of sampled.
uses_meshopt() { case "$1" in *meshopt*|*.gp_c.*) return 0 ;; esac; return 1; }

check_refused() { # asset path relative to the corpus
    local asset=$1
    if "$cli" sample "$corpus/$asset" --animation all --times 0 --format json >/dev/null 2>"$out.err"; then
        failed=$((failed + 1))
        echo "FAIL $asset: sampled without a meshopt decoder"
    elif grep -q MESHOPT_UNSUPPORTED "$out.err"; then
        passed=$((passed + 1))
        echo "PASS $asset: refused (MESHOPT_UNSUPPORTED)"
    else
        failed=$((failed + 1))
        echo "FAIL $asset: failed without MESHOPT_UNSUPPORTED"
        sed 's/^/    stderr: /' "$out.err" | head -n 5
    fi
    rm -f "$out.err"
}

check_asset() { # asset path relative to the corpus
    local asset=$1
    local expected="$corpus/expected/${asset//\//_}.json.gz"
    [ -f "$expected" ] || return 0
    if [ "${GA_WITH_MESHOPT:-1}" = 0 ] && uses_meshopt "$asset"; then
        check_refused "$asset"
        return 0
    fi
    local outside
    outside=$(out_of_scene_nodes "$expected")
    [ -n "$outside" ] && echo "NOTE $asset: nodes outside the scene ($outside) are animated by gltfanim, not by three"
    local selection=all
    if zcat "$expected" | "$py" -c 'import json,sys; sys.exit(0 if all(r["anim"] == -1 for r in json.load(sys.stdin)["runs"]) else 1)'; then
        selection=none # an asset without animations: one rest-pose run
    fi
    local times
    times=$("$py" "$compare" --times "$expected" all)
    if "$cli" sample "$corpus/$asset" --animation "$selection" --times "$times" --format json 2>"$out.err" |
        "$py" "$compare" "$expected" - >"$out"; then
        passed=$((passed + 1))
        echo "PASS $asset: $(tail -n 1 "$out")"
    else
        failed=$((failed + 1))
        echo "FAIL $asset: $(tail -n 1 "$out")"
        sed 's/^/    /' "$out" | head -n 20
        [ -s "$out.err" ] && sed 's/^/    stderr: /' "$out.err" | head -n 5
    fi
    rm -f "$out.err"
}

while IFS= read -r asset; do
    case "$asset" in *"$filter"*) check_asset "$asset" ;; esac
done < <(cd "$corpus" && find real variants -type f \( -name '*.gltf' -o -name '*.glb' \) | LC_ALL=C sort)

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ] && [ "$passed" -gt 0 ]
