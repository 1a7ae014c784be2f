#!/bin/sh
# Tests of the gltfanim CLI entry point and `gltfanim inspect`, run on the built executable.
# Usage: cli_inspect.sh GLTFANIM CORPUS_DIR
# Prints one line per check and a final "N passed, N failed" line; exits 1 on any failure and
# 77 (ctest SKIP_RETURN_CODE) when the corpus is missing (with the corpus, a missing python3 fails).

. "$(dirname "$0")/support/cli_checks.sh"
cli_begin "$@"
cli_need_python
cli_workdir cli_inspect
cli_timeout= # no time limit on these runs
cli_stderr_lines=5

# Python is slow to start, so each call checks many things and prints "PASS name" / "FAIL name".
count_python() {
    while IFS= read -r line; do
        case $line in
            "PASS "*) pass "${line#PASS }" ;;
            *) failed=$((failed + 1)); echo "FAILED: ${line#FAIL }" ;;
        esac
    done <"$work/python"
}

# expect_json NAME CONDITION [NAME CONDITION ...]: `d` is the parsed stdout of the last run.
expect_json() {
    cp "$out" "$work/json"
    python3 -c 'import json, sys
try:
    d = json.load(open(sys.argv[1]))
except Exception as e:
    d, error = None, e
pairs = sys.argv[2:]
for name, condition in zip(pairs[0::2], pairs[1::2]):
    try:
        ok = d is not None and eval(condition)
    except Exception as e:
        ok = False
    print("PASS " + name if ok else "FAIL %s: %s" % (name, condition))' "$work/json" "$@" >"$work/python" 2>&1
    count_python
}

# expect_json_files FILE...: each parses as JSON and has the generator field.
expect_json_files() {
    python3 -c 'import json, sys
for path in sys.argv[1:]:
    name = path.rsplit("/", 1)[-1]
    try:
        ok = json.load(open(path))["generator"].startswith("gltfanim ")
    except Exception:
        ok = False
    print(("PASS json %s parses, generator field" if ok else "FAIL json %s does not parse or has no generator") % name)' "$@" \
        >"$work/python" 2>&1
    count_python
}

# ---- the entry point -------------------------------------------------------------------------
expect_rc "--help" 0 --help
expect_grep "--help lists inspect" "$out" '^ +inspect '
expect_grep "--help lists exit codes" "$out" '^ +2 +usage error'
expect_empty "--help writes nothing to stderr" "$err"
expect_rc "-h" 0 -h
expect_rc "--version" 0 --version
expect_grep "--version format" "$out" '^gltfanim [0-9]+\.[0-9]+\.[0-9]+$'
expect_rc "-V" 0 -V
expect_rc "no arguments" 2
expect_rc "unknown command" 2 frobnicate
expect_empty "unknown command writes nothing to stdout" "$out"
expect_grep "unknown command: one line naming it" "$err" "^gltfanim: unknown command 'frobnicate'; try 'gltfanim --help'\$"
expect_lines "unknown command: exactly one line on stderr" "$err" 1
expect_rc "unknown global option" 2 --frobnicate
expect_rc "help inspect" 0 help inspect
expect_grep "help inspect is the inspect help" "$out" '^Usage: gltfanim inspect'

# ---- inspect: usage ----------------------------------------------------------------------------
cesium=$corpus/real/ozz_cesium_man/cesium_man.gltf
expect_rc "inspect --help" 0 inspect --help
expect_grep "inspect --help usage line" "$out" '^Usage: gltfanim inspect FILE'
expect_empty "inspect --help writes nothing to stderr" "$err"
expect_rc "inspect without FILE" 2 inspect
expect_rc "inspect with an unknown option" 2 inspect "$cesium" --bogus
expect_rc "inspect with an unknown format" 2 inspect "$cesium" --format xml
expect_rc "inspect with --format missing its value" 2 inspect "$cesium" --format
expect_rc "inspect with two files" 2 inspect "$cesium" "$cesium"
expect_empty "usage error writes nothing to stdout" "$out"
expect_grep "usage error: one line 'gltfanim inspect: ...; try ...'" "$err" "^gltfanim inspect: .*; try 'gltfanim inspect --help'\$"
expect_lines "usage error: exactly one line on stderr" "$err" 1

# ---- inspect: invalid input ----------------------------------------------------------------------
expect_rc "inspect of a missing file" 1 inspect "$work/missing.gltf"
expect_grep "missing file error on stderr" "$err" '^error: '
expect_rc "inspect of a node cycle" 1 inspect "$corpus/negative/assimp/RecursiveNodes/RecursiveNodes.gltf"
expect_grep "node cycle reported" "$err" '^error: [A-Z_]+( at [^:]*)?: '
expect_empty "node cycle writes nothing to stdout" "$out"
printf '{"asset":{"version":"2.0"},' >"$work/truncated.gltf"
expect_rc "inspect of truncated JSON" 1 inspect "$work/truncated.gltf"

# ---- inspect: every real asset, both formats ---------------------------------------------------
json_index=0
for file in "$corpus"/real/*/*.gltf "$corpus"/real/*/*.glb "$corpus"/variants/*/*.glb; do
    [ -f "$file" ] || continue
    short=${file#"$corpus"/}
    case "$short" in *meshopt*|*.gp_c.*)
        if [ "${GA_WITH_MESHOPT:-1}" = 0 ]; then # a build without libmeshoptimizer refuses them, clearly
            expect_rc "meshopt refused: $short" 1 inspect "$file"
            expect_grep "meshopt refusal names the code: $short" "$err" '^error: MESHOPT_UNSUPPORTED at /bufferViews/'
            continue
        fi ;;
    esac
    expect_rc "table $short" 0 inspect "$file"
    for section in OVERVIEW SCENES MESHES SKINS ANIMATIONS; do
        grep -q "^$section\$" "$out" || fail "table $short: no $section section"
    done
    expect_rc "json $short" 0 inspect "$file" --format json
    json_index=$((json_index + 1))
    cp "$out" "$work/$json_index.$(basename "$file").json"
done
expect_json_files "$work"/*.json

# ---- inspect: counts from the corpus manifest ----------------------------------------------------
expect_rc "cesium_man json" 0 inspect "$cesium" --format json
expect_json "cesium_man overview counts" \
    'd["overview"]["nodeCount"] == 22 and d["overview"]["animationCount"] == 1 and d["overview"]["skinCount"] == 1' \
    "cesium_man kind and version" 'd["overview"]["kind"] == "gltf" and d["overview"]["version"] == "2.0"' \
    "cesium_man nodes array" 'len(d["nodes"]) == 22 and sum(n["hasMatrix"] for n in d["nodes"]) == 1' \
    "cesium_man skin joints" 'd["skins"][0]["jointCount"] == 19 and len(d["skins"][0]["joints"]) == 19' \
    "cesium_man channels" 'd["animations"][0]["channels"] == 57' \
    "cesium_man paths" 'sorted(d["animations"][0]["paths"]) == ["rotation", "scale", "translation"]' \
    "cesium_man interpolations and outputs" \
    'd["animations"][0]["interpolations"] == ["LINEAR"] and d["animations"][0]["outputTypes"] == ["f32"]' \
    "cesium_man duration and bytes" 'd["animations"][0]["duration"] > 0 and d["animations"][0]["bytes"] > 0' \
    "cesium_man parents agree with children" \
    'all(d["nodes"][c]["parent"] == n["index"] for n in d["nodes"] for c in n["children"])'

expect_rc "cesium_man table" 0 inspect "$cesium"
expect_grep "cesium_man skin row" "$out" '^0 .* 19 '
expect_grep "cesium_man animation row" "$out" '^0 .* 57 .*LINEAR'
expect_grep "cesium_man tree shows the matrix node" "$out" '^ +#[0-9]+.*matrix'

box=$corpus/real/ozz_box_animated/box_animated.gltf
expect_rc "box_animated json" 0 inspect "$box" --format json
expect_json "box_animated counts" 'd["overview"]["nodeCount"] == 4 and d["animations"][0]["channels"] == 2' \
    "box_animated duration is the later channel end (3.708)" 'abs(d["animations"][0]["duration"] - 3.708) < 1e-3'

triangle=$corpus/real/ozz_triangle/triangle.gltf
expect_rc "triangle table" 0 inspect "$triangle"
expect_grep "triangle has no animations" "$out" '^No animations found\.$'
expect_grep "triangle has no skins" "$out" '^No skins found\.$'
expect_rc "triangle json" 0 inspect "$triangle" --format json
expect_json "triangle json has empty arrays" 'd["animations"] == [] and d["skins"] == []'

interp=$corpus/real/ozz_interpolation_test/interpolation_test.gltf
expect_rc "interpolation_test json" 0 inspect "$interp" --format=json
expect_json "interpolation_test has 9 animations" 'len(d["animations"]) == 9 and d["overview"]["nodeCount"] == 12' \
    "interpolation_test uses all interpolations" \
    'sorted({i for a in d["animations"] for i in a["interpolations"]}) == ["CUBICSPLINE", "LINEAR", "STEP"]'

morph=$corpus/real/assimp_AnimatedMorphCube/AnimatedMorphCube.gltf
expect_rc "AnimatedMorphCube json" 0 inspect "$morph" --format json
expect_json "AnimatedMorphCube morph targets and weights path" \
    'd["meshes"][0]["morphTargets"] > 0 and d["animations"][0]["paths"] == ["weights"]'

quantized=$corpus/variants/AnimatedTriangle/AnimatedTriangle.gp.glb
expect_rc "AnimatedTriangle.gp.glb json" 0 inspect "$quantized" --format json
expect_json "AnimatedTriangle.gp.glb is glb with i16n rotations" \
    'd["overview"]["kind"] == "glb" and d["animations"][0]["outputTypes"] == ["i16n"]' \
    "AnimatedTriangle.gp.glb requires KHR_mesh_quantization" \
    '"KHR_mesh_quantization" in d["overview"]["extensionsRequired"] and d["overview"]["binaryBytes"] > 0'

pab=$corpus/real/pab/pab_character.glb
if [ -f "$pab" ]; then
    expect_rc "pab_character json" 0 inspect "$pab" --format json
    expect_json "pab_character counts" 'd["overview"]["nodeCount"] == 68 and len(d["animations"]) == 9' \
        "pab_character atlas clip" \
        'd["animations"][0]["channels"] == 201 and abs(d["animations"][0]["duration"] - 15.0) < 1e-4' \
        "pab_character atlas keys (201 samplers x 451 keys)" \
        'd["animations"][0]["samplers"] == 201 and d["animations"][0]["keys"] == 201 * 451'
fi

# ---- inspect: generated edge cases ---------------------------------------------------------------
# A 20000-node chain: the tree walk must not recurse, and JSON stays flat.
python3 - "$work/chain.gltf" <<'EOF'
import json, sys
n = 20000
nodes = [{"name": "n%d" % i, "children": [i + 1]} for i in range(n - 1)] + [{"name": "leaf"}]
json.dump({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": nodes}, open(sys.argv[1], "w"))
EOF
expect_rc "deep chain table" 0 inspect "$work/chain.gltf"
expect_grep "deep chain shows its depth past the indent cap" "$out" '\[depth 19999\] #19999 leaf$'
expect_rc "deep chain json" 0 inspect "$work/chain.gltf" --format json
expect_json "deep chain json counts" 'd["scenes"][0]["nodeCount"] == 20000 and d["nodes"][19999]["parent"] == 19998'

# Names with quotes, backslashes, control characters and non-ASCII text.
printf '%s' '{"asset":{"version":"2.0","generator":"q\"b\\s\u0001\ttab"},"scenes":[{"name":"caf\u00e9","nodes":[0]}],"nodes":[{"name":"line\nbreak"}]}' >"$work/names.gltf"
expect_rc "names json" 0 inspect "$work/names.gltf" --format json
expect_json "names round-trip through JSON" \
    'd["overview"]["generator"] == "q\"b\\s\x01\ttab" and d["nodes"][0]["name"] == "line\nbreak" and d["scenes"][0]["name"] == "caf\u00e9"'
expect_rc "names table" 0 inspect "$work/names.gltf"
expect_grep "control characters are not written to the table" "$out" '#0 line\?break$'
if LC_ALL=C grep -q "$(printf '\033')" "$out"; then fail "no colour when piped"; else pass "no colour when piped"; fi

cli_end
