#!/bin/sh
# Tests of `gltfanim sample` and of what every verb shares (one argument parser, one-line usage
# errors, -o and -q, bounded work), plus `validate --format json`, on the built executable.
# Usage: cli_sample.sh GLTFANIM CORPUS_DIR
# Prints one line per check and a final "N passed, N failed" line; exits 1 on any failure and 77
# (ctest SKIP_RETURN_CODE) when the corpus is missing (with the corpus, a missing python3 fails).

. "$(dirname "$0")/support/cli_checks.sh"
cli_begin "$@"
cli_need_python
cli_workdir cli_sample

# usage_error NAME VERB ARGS... (replaces the shared one, which runs $cli_verb): exit 2, nothing on
# stdout, ONE line "gltfanim VERB: ...; try ...".
usage_error() {
    name=$1 verb=$2
    shift 2
    run "$verb" "$@"
    if [ "$rc" -ne 2 ]; then fail "$name: exit $rc, expected 2"; return; fi
    if [ -s "$out" ]; then fail "$name: wrote to stdout"; return; fi
    if [ "$(wc -l <"$err")" -ne 1 ]; then fail "$name: $(wc -l <"$err") lines on stderr, expected 1"; return; fi
    if grep -q "^gltfanim $verb: .*; try 'gltfanim $verb --help'\$" "$err"; then pass "$name: one-line usage error"
    else fail "$name: stderr is '$(cat "$err")'"; fi
}

# limit_error NAME OPTION ARGS...: exit 1, nothing on stdout, ONE line
# "gltfanim sample: LIMIT_EXCEEDED: ... OPTION ...".
limit_error() {
    name=$1 option=$2
    shift 2
    run sample "$@"
    if [ "$rc" -ne 1 ]; then fail "$name: exit $rc, expected 1"; return; fi
    if [ -s "$out" ]; then fail "$name: wrote to stdout"; return; fi
    if [ "$(wc -l <"$err")" -ne 1 ]; then fail "$name: $(wc -l <"$err") lines on stderr, expected 1"; return; fi
    if grep -q "^gltfanim sample: LIMIT_EXCEEDED: .*more than $option" "$err"; then pass "$name: one-line limit error naming $option"
    else fail "$name: stderr is '$(cat "$err")'"; fi
}

box=$corpus/real/ozz_box_animated/box_animated.gltf
cesium=$corpus/real/ozz_cesium_man/cesium_man.gltf
interp=$corpus/real/ozz_interpolation_test/interpolation_test.gltf
rigged=$corpus/real/ozz_rigged_simple/rigged_simple.gltf
morph=$corpus/real/khr_SimpleMorph/SimpleMorph.gltf
glb=$corpus/variants/BoxAnimated/box_animated.gt_copy.glb

# ---- one parser, one error format, for every verb ------------------------------------------------
for verb in inspect sample validate; do
    usage_error "$verb unknown long option" "$verb" "$box" --bogus
    usage_error "$verb unknown short option" "$verb" "$box" -Z
    usage_error "$verb without FILE" "$verb"
    usage_error "$verb with two files" "$verb" "$box" "$box"
    usage_error "$verb bad format" "$verb" "$box" --format xml
    usage_error "$verb --format missing its value" "$verb" "$box" --format
    usage_error "$verb -o missing its value" "$verb" "$box" -o
done
usage_error "validate --ignore missing its value" validate "$box" --ignore
usage_error "validate --ignore with no code" validate "$box" --ignore ,
usage_error "demo unknown option" demo --bogus
usage_error "demo --out missing its value" demo --out
usage_error "demo unexpected argument" demo extra
usage_error "sample --fps missing its value" sample "$box" --fps
run frobnicate
if [ "$rc" -eq 2 ] && [ "$(wc -l <"$err")" -eq 1 ]; then pass "unknown command: one line, exit 2"; else fail "unknown command: exit $rc"; fi

# ---- numbers are checked before any work --------------------------------------------------------
for value in 0 -1 nan inf 1e400 abc 0x10 "" 2e9; do
    usage_error "sample --fps '$value'" sample "$box" --fps "$value"
done
for value in "1,x" "1e39" "1,,2" "," "nan" "-inf"; do
    usage_error "sample --times '$value'" sample "$box" --times "$value"
done
usage_error "sample --time with a list" sample "$box" --time 1,2
usage_error "sample --time keys" sample "$box" --time keys
usage_error "sample two time options" sample "$box" --time 1 --fps 30
usage_error "sample --scene -1" sample "$box" --scene -1
usage_error "sample --max-samples -5" sample "$box" --max-samples -5
usage_error "sample --max-keys 1.5" sample "$box" --max-keys 1.5

# ---- names that are not there: the error lists what is -------------------------------------------
usage_error "sample unknown animation" sample "$interp" --animation nosuch
expect_grep "unknown animation lists the names with indices" "$err" "0 'Step Scale', 1 'Linear Scale'.* 8 'Linear Translation'"
usage_error "sample animation index out of range" sample "$box" -a 5
expect_grep "unnamed animations are listed as (unnamed)" "$err" "has 1: 0 \\(unnamed\\)"
usage_error "sample unknown scene" sample "$interp" --scene 3
expect_grep "unknown scene lists the scenes" "$err" "no scene 3; the file has 1: 0 'Scene'"
expect_rc "sample animation by name" 0 sample "$interp" -a "Linear Translation" -t 0.5 --format json
expect_py "the named animation is the one sampled" 'd[0]["runs"][0]["animation"] == 8' "$out"

# ---- bounded work: explicit limits, checked before the work, never a silent cut -------------------
limit_error "sample --fps 1e9 is refused up front" --max-samples "$box" --fps 1e9
expect_grep "--fps 1e9 names --max-samples" "$err" "max-samples"
expect_rc "sample --fps 1000 within the default limit" 0 sample "$box" --fps 1000 --format csv
expect_lines "sample --fps 1000: every frame of 3.708 s (3709 times x 4 nodes + header)" "$out" $((3709 * 4 + 1))
limit_error "sample --max-samples below the need" "--max-samples 20" "$box" --max-samples 20
expect_grep "--max-samples error names the option" "$err" "more than --max-samples 20"
limit_error "sample --fps 1e4 over --max-samples 100000" "--max-samples 100000" "$box" --fps 1e4 --max-samples 100000 --format csv
expect_rc "sample --max-samples raised" 0 sample "$box" --fps 1e4 --max-samples 200000 --format csv
expect_lines "sample --fps 1e4: 37084 times x 4 nodes + header" "$out" $((37084 * 4 + 1))

# 200 animations of 2^20 zero-filled keys (accessors without bufferView are valid): 10 s before.
python3 - "$work/many_keys.gltf" <<'EOF'
import json, sys
n = 1 << 20
accessors, animations = [], []
for a in range(200):
    accessors.append({"componentType": 5126, "count": n, "type": "SCALAR", "min": [0], "max": [0]})
    accessors.append({"componentType": 5126, "count": n, "type": "VEC3"})
    animations.append({"channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}],
                       "samplers": [{"input": 2 * a, "output": 2 * a + 1}]})
json.dump({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{}],
           "accessors": accessors, "animations": animations}, open(sys.argv[1], "w"), separators=(",", ":"))
EOF
limit_error "sample of 200 x 2^20 keys is refused up front" "--max-keys 10000000" "$work/many_keys.gltf"
expect_grep "the keys error names --max-keys and the count" "$err" "209715200 keys .*--max-keys 10000000"
# The same shape, small: 4 animations of 2^14 keys. All of them exceed --max-keys 30000, one does not.
python3 - "$work/few_keys.gltf" <<'EOF'
import json, sys
n = 1 << 14
accessors, animations = [], []
for a in range(4):
    accessors.append({"componentType": 5126, "count": n, "type": "SCALAR", "min": [0], "max": [0]})
    accessors.append({"componentType": 5126, "count": n, "type": "VEC3"})
    animations.append({"channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}],
                       "samplers": [{"input": 2 * a, "output": 2 * a + 1}]})
json.dump({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{}],
           "accessors": accessors, "animations": animations}, open(sys.argv[1], "w"), separators=(",", ":"))
EOF
limit_error "4 animations of 2^14 keys over --max-keys 30000" "--max-keys 30000" "$work/few_keys.gltf" --max-keys 30000
expect_grep "the keys error counts 65536 keys" "$err" "4 selected animations have 65536 keys .*--max-keys 30000"
expect_rc "one of them is within the limit" 0 sample "$work/few_keys.gltf" -a 2 --max-keys 30000 --format json
# Zero-filled key times (all 0) give the times 0 and 0.25, or just 0 when the runtime drops the
# channel for its non-increasing keys.
expect_py "it is sampled (zero-filled keys: time 0, maybe 0.25)" '[s["time"] for s in d[0]["runs"][0]["samples"]] in ([0, 0.25], [0])' "$out"

# ---- -o FILE (atomic) and -q ---------------------------------------------------------------------
expect_rc "sample -o" 0 sample "$box" -t 1 --format json -o "$work/box.json"
expect_empty "sample -o writes nothing to stdout" "$out"
expect_py "sample -o output parses" 'd[0]["runs"][0]["samples"][0]["time"] == 1' "$work/box.json"
echo keep >"$work/kept.txt"
expect_rc "a failing sample with -o" 2 sample "$box" -a nosuch -o "$work/kept.txt"
if [ "$(cat "$work/kept.txt")" = keep ]; then pass "a failed run leaves the -o file as it was"; else fail "a failed run replaced the -o file"; fi
if ls "$work"/kept.txt.tmp.* >/dev/null 2>&1; then fail "a temporary file was left behind"; else pass "no temporary file left behind"; fi
expect_rc "inspect -o" 0 inspect "$box" --format json -o "$work/inspect.json"
expect_py "inspect -o output parses" 'd[0]["overview"]["nodeCount"] == 4' "$work/inspect.json"
expect_rc "validate -o" 0 validate "$box" -f json -o "$work/validate.json"
expect_py "validate -o output parses" 'd[0]["issues"]["numErrors"] == 0' "$work/validate.json"
expect_rc "-o into a missing folder" 1 sample "$box" -o "$work/no/such/dir/x.json"
cp "$glb" "$work/extra.glb" && printf '\0\0\0\0' >>"$work/extra.glb"
expect_rc "inspect with a loader warning" 0 inspect "$work/extra.glb"
expect_grep "the warning is printed" "$err" "GLB_EXTRA_DATA"
expect_rc "inspect -q" 0 inspect -q "$work/extra.glb"
expect_empty "inspect -q prints no warning" "$err"
expect_rc "sample -q" 0 sample -q "$box" -t 0

# ---- the table: aligned columns, no -0, world and joint matrices -----------------------------------
expect_rc "sample table of rigged_simple" 0 sample "$rigged" --times 0,0.5,1
expect_no_grep "no -0 in the table" "$out" '(^| )-0( |$)'
expect_grep "the table has world matrices" "$out" '^  world$'
expect_grep "the table has joint matrices" "$out" '^  joint matrices$'
expect_grep "the world table has the translation columns" "$out" '^ +node +name +m0 .* m12 +m13 +m14$'
if python3 - "$out" <<'EOF'; then pass "right-aligned numeric columns line up (rows as wide as the header)"; else fail "table columns are not aligned"; fi
import sys
block = []
def check(block):
    # the world and joint tables end with a right-aligned number column: every row as long as the header
    return all(len(line) == len(block[0]) for line in block)
ok = True
lines = open(sys.argv[1]).read().split("\n")
i = 0
while i < len(lines):
    if lines[i] in ("  world", "  joint matrices"):
        j = i + 1
        while j < len(lines) and lines[j].startswith("    "):
            j += 1
        ok = ok and j > i + 2 and check(lines[i + 1:j])
        i = j
    else:
        i += 1
sys.exit(0 if ok else 1)
EOF
expect_rc "sample table of SimpleMorph (weights column)" 0 sample "$morph" -t 1.25
expect_grep "weights are in the table" "$out" ' weights$'
expect_grep "the morph weights of the node" "$out" '  0\.25 1$'
expect_rc "sample csv of box at a time where a component is -0" 0 sample "$box" --time 0 --format csv
expect_no_grep "no -0 in CSV" "$out" '(^|,)-0(,|$)'

# ---- inspect and sample agree on absent names and parents ------------------------------------------
for file in "$box" "$cesium" "$rigged" "$morph"; do
    short=${file#"$corpus"/}
    run inspect "$file" --format json && cp "$out" "$work/i.json"
    run sample "$file" -a none --format json && cp "$out" "$work/s.json"
    expect_py "$short: inspect and sample print the same names and parents (\"\" and -1 when absent)" \
        '[(n["name"], n["parent"]) for n in d[0]["nodes"]] == [(n["name"], n["parent"]) for n in d[1]["runs"][0]["samples"][0]["nodes"]] and all(isinstance(n["name"], str) and isinstance(n["parent"], int) for n in d[0]["nodes"])' \
        "$work/i.json" "$work/s.json"
done
expect_rc "box: sample run name of an unnamed animation" 0 sample "$box" -t 0 --format json
expect_py "an unnamed animation's name is \"\"" 'd[0]["runs"][0]["name"] == ""' "$out"
expect_rc "box: inspect table" 0 inspect "$box"
expect_grep "inspect tables print an absent name as -" "$out" '^0  -  '

# ---- double-precision world and joint matrices; --float32 ------------------------------------------
expect_rc "cesium default (double pass)" 0 sample "$cesium" --times 0.5,1 --format json
cp "$out" "$work/f64.json"
expect_rc "cesium --float32" 0 sample "$cesium" --times 0.5,1 --format json --float32
cp "$out" "$work/f32.json"
expect_py "--float32 and the double pass agree within 1e-4 and differ somewhere" '
(lambda a, b: max(abs(x - y) for x, y in zip(a, b)) < 1e-4 and a != b)(
 [v for r in d[0]["runs"] for s in r["samples"] for k in s["skins"] for m in k["joint_matrices"] for v in m],
 [v for r in d[1]["runs"] for s in r["samples"] for k in s["skins"] for m in k["joint_matrices"] for v in m])' \
    "$work/f64.json" "$work/f32.json"
expect_py "local values are the same in both" '
[n["translation"] + n["rotation"] for s in d[0]["runs"][0]["samples"] for n in s["nodes"]] ==
[n["translation"] + n["rotation"] for s in d[1]["runs"][0]["samples"] for n in s["nodes"]]' "$work/f64.json" "$work/f32.json"

# ---- --compact: quantized keys, within the compact bound of the float clip ------------------------
expect_rc "cesium --compact" 0 sample "$cesium" --times 0.5,1 --format json --compact
cp "$out" "$work/compact.json"
expect_py "--compact rotations within 1.5e-4 rad of the float clip's, some differ" '
(lambda m, pairs: all(4 * m.atan2(m.dist(p, [c * m.copysign(1, sum(x * y for x, y in zip(p, q))) for c in q]),
                                  m.dist([-c for c in p], [c * m.copysign(1, sum(x * y for x, y in zip(p, q))) for c in q]))
                      <= 1.5e-4 + 2e-6 for p, q in pairs) and any(p != q for p, q in pairs))(__import__("math"),
 [(a["rotation"], b["rotation"]) for r, t in zip(d[0]["runs"], d[1]["runs"]) for s, u in zip(r["samples"], t["samples"])
  for a, b in zip(s["nodes"], u["nodes"])])' "$work/f64.json" "$work/compact.json"

# ---- validate --format json: the Khronos report's fields ---------------------------------------------
expect_rc "validate json of a .gltf" 0 validate "$box" --format json
expect_py "uri, mimeType, validatorVersion, info" '
d[0]["mimeType"] == "model/gltf+json" and d[0]["validatorVersion"].startswith("gltfanim ") and
d[0]["info"]["version"] == "2.0" and d[0]["info"]["animationCount"] == 1 and d[0]["info"]["generator"] == "COLLADA2GLTF" and
d[0]["info"]["hasSkins"] is False and d[0]["info"]["hasDefaultScene"] is True and
d[0]["info"]["resources"][0]["pointer"] == "/buffers/0"' "$out"
expect_rc "validate json of a .glb" 0 validate "$glb" --format json
expect_py "a .glb is model/gltf-binary with a glb resource" '
d[0]["mimeType"] == "model/gltf-binary" and d[0]["info"]["resources"][0]["storage"] == "glb"' "$out"
expect_rc "validate json of a skinned file" 1 validate "$cesium" --format json
expect_py "info is written for a file with validation errors too" 'd[0]["info"]["hasSkins"] is True and d[0]["issues"]["numErrors"] > 0' "$out"

cli_end
