#!/bin/sh
# Tests of `gltfanim diff` on the built executable: identical files give 0, a known perturbation (a
# static node moved by 0.5 m, written by python into a copy of a corpus file) gives its error, the
# --max-error exit status, two animations of one file, matching by name across gltfpack's extra node,
# JSON fields and --samples, -o, and one-line usage errors.
# Usage: cli_diff.sh GLTFANIM CORPUS_DIR
# Prints one line per check and a final "N passed, N failed" line; exits 1 on any failure and 77
# (ctest SKIP_RETURN_CODE) when the corpus is missing (with the corpus, a missing python3 fails).

. "$(dirname "$0")/support/cli_checks.sh"
cli_begin "$@"
cli_need_python
cli_workdir cli_diff
cli_verb=diff

box=$corpus/real/ozz_box_animated/box_animated.gltf
pab=$corpus/real/pab/pab_character.glb
rigged=$corpus/real/ozz_rigged_simple/rigged_simple.gltf
rigged_gp=$corpus/variants/RiggedSimple/rigged_simple.gp.glb
for f in "$box" "$pab" "$rigged" "$rigged_gp"; do
    if [ ! -f "$f" ]; then
        echo "FAILED: corpus file $f is missing"
        exit 1
    fi
done

# The box with its static node 1 (child of the animated root, parent of the spinning box) moved by
# (0.3, 0, 0.4): nodes 1 and 2 are 0.5 m off at every time, nodes 0 and 3 not at all.
moved=$work/box_moved.gltf
python3 -c 'import json, sys
d = json.load(open(sys.argv[1]))
d["nodes"][1]["translation"] = [0.3, 0, 0.4]
json.dump(d, open(sys.argv[2], "w"))' "$box" "$moved" || fail "python writes the moved box"

# ---- identical ----------------------------------------------------------------------------------------
expect_rc "a file against itself" 0 diff "$box" "$box" --max-error 0
expect_grep "the table has the position measure" "$out" '^  position \(m\) +0 +0 +0 '
expect_grep "the table lists every node" "$out" '^ +3 \(unnamed\) '
expect_rc "json of a file against itself" 0 diff "$box" "$box" --format json
expect_py "all zero, every sample within the threshold" '
d[0]["worstPosition"] == 0 and d[0]["exceeded"] is False and len(d[0]["animations"]) == 1 and
all(d[0]["animations"][0][m]["max"] == 0 for m in ("position", "origin", "rotation", "scale", "weights")) and
d[0]["animations"][0]["underThreshold"] == 1 and d[0]["animations"][0]["nodes"] == 4 and
d[0]["shell"] == 0.03 and d[0]["threshold"] == 0.0001 and d[0]["match"] == "index"' "$out"

# ---- a known perturbation -----------------------------------------------------------------------------
expect_rc "the moved box" 0 diff "$box" "$moved" --format json
expect_py "0.5 m at nodes 1 and 2, 0 at nodes 0 and 3, no rotation error" '
abs(d[0]["worstPosition"] - 0.5) < 1e-6 and
[round(n["origin"]["max"], 6) for n in d[0]["animations"][0]["perNode"]] == [0, 0.5, 0.5, 0] and
[round(n["position"]["mean"], 6) for n in d[0]["animations"][0]["perNode"]] == [0, 0.5, 0.5, 0] and
d[0]["animations"][0]["rotation"]["max"] < 1e-4 and d[0]["animations"][0]["underThreshold"] == 0.5 and
d[0]["animations"][0]["position"]["maxNode"] in (1, 2)' "$out"
expect_rc "--max-error below the error" 1 diff "$box" "$moved" --max-error 0.4
expect_grep "says which error exceeded" "$err" '^gltfanim diff: position error 0\.5[0-9]* m exceeds --max-error 0\.4 \(animation 0, node [12] '
expect_grep "the report is still printed" "$out" '^  position \(m\) +0\.5 '
expect_rc "--max-error above the error" 0 diff "$box" "$moved" --max-error 0.6
expect_rc "a larger --threshold" 0 diff "$box" "$moved" --threshold 0.6 --format json
expect_py "every sample within 0.6 m" 'd[0]["animations"][0]["underThreshold"] == 1 and d[0]["threshold"] == 0.6' "$out"

# ---- two animations of one file, --fps, --samples -----------------------------------------------------
expect_rc "two animations of one file" 0 diff "$pab" "$pab" --animation 0 --animation-b crackhead --format json
expect_py "atlas against crackhead" '
len(d[0]["animations"]) == 1 and d[0]["animations"][0]["animationAName"] == "atlas" and
d[0]["animations"][0]["animationB"] == 1 and d[0]["animations"][0]["animationBName"] == "crackhead" and
d[0]["worstPosition"] > 0.1 and abs(d[0]["animations"][0]["durationA"] - 15) < 1e-6' "$out"
expect_rc "every animation of a file against itself" 0 diff "$pab" "$pab" --format json
expect_py "nine pairs, all zero" 'len(d[0]["animations"]) == 9 and d[0]["worstPosition"] == 0' "$out"
expect_rc "--samples" 0 diff "$box" "$moved" --format json --samples --fps 10
cp "$out" "$work/samples.json"
expect_py "--samples: one error per time, per measure, per node" '
all(len(n["errors"][m]) == d[0]["animations"][0]["times"] == len(d[0]["animations"][0]["sampleTimes"])
    for n in d[0]["animations"][0]["perNode"] for m in n["errors"]) and
abs(max(d[0]["animations"][0]["perNode"][1]["errors"]["origin"]) - d[0]["animations"][0]["perNode"][1]["origin"]["max"]) < 1e-7' \
    "$work/samples.json"
expect_rc "without --fps" 0 diff "$box" "$moved" --format json
expect_py "--fps 10 adds times" 'd[0]["animations"][0]["times"] > d[1]["animations"][0]["times"]' "$work/samples.json" "$out"

# ---- matching by name ---------------------------------------------------------------------------------
expect_rc "gltfpack's extra node: by index" 1 diff "$rigged" "$rigged_gp"
expect_grep "says to match by name" "$err" 'DIFF_NODE_COUNT_MISMATCH: A has 5 nodes and B 6.*by name'
expect_rc "gltfpack's extra node: by name" 0 diff "$rigged" "$rigged_gp" --match name --format json
expect_py "five pairs, one node of B unmatched, within gltfpack's quantization" '
d[0]["animations"][0]["nodes"] == 5 and d[0]["animations"][0]["unmatchedB"] == 1 and
d[0]["animations"][0]["unmatchedA"] == 0 and d[0]["match"] == "name" and 0 < d[0]["worstPosition"] < 0.01' "$out"

# ---- -o ---------------------------------------------------------------------------------------------
expect_rc "-o" 0 diff "$box" "$moved" -o "$work/report.txt"
expect_empty "-o: nothing on stdout" "$out"
expect_grep "-o: the report is in the file" "$work/report.txt" '^B: .*box_moved\.gltf$'
expect_rc "-o with --max-error exceeded" 1 diff "$box" "$moved" --max-error 0.1 --format json -o "$work/report.json"
expect_py "-o: the report of an exceeded --max-error is written" 'd[0]["exceeded"] is True and d[0]["maxError"] == 0.1' \
    "$work/report.json"
echo "keep" >"$work/keep.txt"
expect_rc "a file that does not load" 1 diff "$box" "$work/missing.gltf" -o "$work/keep.txt"
expect_grep "the error names the file" "$err" "cannot load .*missing\.gltf"
expect_grep "-o: a failed run leaves OUT as it was" "$work/keep.txt" '^keep$'

# ---- usage errors -----------------------------------------------------------------------------------
usage_error "missing B" "$box"
usage_error "missing A and B"
usage_error "a third file" "$box" "$box" "$box"
usage_error "negative --shell" "$box" "$box" --shell -1
usage_error "--shell nan" "$box" "$box" --shell nan
usage_error "--shell 0" "$box" "$box" --shell 0
usage_error "--threshold text" "$box" "$box" --threshold abc
usage_error "--fps 0" "$box" "$box" --fps 0
usage_error "--max-error inf" "$box" "$box" --max-error inf
usage_error "unknown --match" "$box" "$box" --match order
usage_error "unknown format" "$box" "$box" --format csv
usage_error "--animation-b alone" "$box" "$box" --animation-b 0
usage_error "--samples without json" "$box" "$box" --samples
usage_error "an unknown animation" "$box" "$box" --animation walk
usage_error "an unknown option" "$box" "$box" --bogus
expect_rc "--help" 0 diff --help
expect_grep "--help names the measures" "$out" '^  position  metres'

cli_end
