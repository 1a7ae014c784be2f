#!/bin/sh
# Tests of `gltfanim optimize` on the built executable: GLB and .gltf round trips (the output
# validates, `gltfanim diff --max-error E` accepts it, the .gltf's external buffer is written beside
# it, data: URIs stay embedded), --meshopt, the JSON report, a second run, and failures that must
# leave nothing behind: bad --error / --shell / --resample values, an unwritable folder, a container mismatch.
# Usage: cli_optimize.sh GLTFANIM CORPUS_DIR
# Prints one line per check and a final "N passed, N failed" line; exits 1 on any failure and 77
# (ctest SKIP_RETURN_CODE) when the corpus is missing (with the corpus, a missing python3 fails).

. "$(dirname "$0")/support/cli_checks.sh"
cli_begin "$@"
cli_need_python
cli_workdir cli_optimize
cli_timeout=60
cli_verb=optimize

box=$corpus/real/assimp_AnimatedMorphCube/AnimatedMorphCube.gltf
pab=$corpus/real/pab/pab_run.glb
morph=$corpus/real/khr_SimpleMorph/SimpleMorph.gltf
cesium_c=$corpus/variants/CesiumMan/cesium_man.gp_c.glb
E=0.0001

# GLB in, GLB out
expect_rc "pab_run GLB" 0 optimize "$pab" "$work/run.glb" --error $E --format json
cp "$out" "$work/run.json"
expect_py "report: bytes shrink, error within the bound" \
    'd[0]["animation_bytes_after"] < d[0]["animation_bytes_before"] and d[0]["diff_max_error"] <= 0.0001 and d[0]["clips"][0]["keys_after"] < d[0]["clips"][0]["keys_before"]' \
    "$work/run.json"
expect_rc "output validates" 0 validate "$work/run.glb"
expect_rc "diff within the bound" 0 diff "$pab" "$work/run.glb" --max-error $E
expect_rc "second run" 0 optimize "$work/run.glb" "$work/run2.glb" --error $E
expect_rc "second run within the bound of the first" 0 diff "$work/run.glb" "$work/run2.glb" --max-error $E

# .gltf with an external .bin: OUT.bin beside OUT
mkdir "$work/gltf"
expect_rc ".gltf + .bin" 0 optimize "$box" "$work/gltf/box.gltf" --error $E --format json
cp "$out" "$work/box.json"
if [ -s "$work/gltf/box.bin" ]; then pass ".bin written beside the .gltf"; else fail "no box.bin"; fi
expect_py "report names the .bin" 'd[0]["external_files"] == ["box.bin"]' "$work/box.json"
expect_py "the .gltf points at it" 'd[0]["buffers"][0]["uri"] == "box.bin"' "$work/gltf/box.gltf"
expect_rc ".gltf validates" 0 validate "$work/gltf/box.gltf"
expect_rc ".gltf diff" 0 diff "$box" "$work/gltf/box.gltf" --max-error $E

# data: URI buffers stay embedded
expect_rc "embedded .gltf" 0 optimize "$morph" "$work/morph.gltf" --error $E --format json
cp "$out" "$work/morph.json"
expect_py "no external file" 'd[0]["external_files"] == [] and d[1]["buffers"][0]["uri"].startswith("data:")' \
    "$work/morph.json" "$work/morph.gltf"
absent "no morph.bin" "$work/morph.bin"
expect_py "meshes unchanged" 'd[0]["meshes"] == d[1]["meshes"] and d[0]["nodes"] == d[1]["nodes"]' "$morph" \
    "$work/morph.gltf"

# meshopt
if [ "$GA_WITH_MESHOPT" != 0 ]; then
    expect_rc "meshopt output" 0 optimize "$cesium_c" "$work/c.glb" --error $E --meshopt
    expect_rc "meshopt output validates" 0 validate "$work/c.glb"
    expect_rc "meshopt diff" 0 diff "$cesium_c" "$work/c.glb" --max-error $E
fi

# --resample: a uniform-grid candidate, kept only when smaller; the bound holds either way
expect_rc "resample 30 Hz" 0 optimize "$pab" "$work/rs.glb" --error $E --resample 30 --format json
cp "$out" "$work/rs.json"
expect_py "resample: no larger than without, within the bound" \
    'd[0]["animation_bytes_after"] <= d[1]["animation_bytes_after"] and d[0]["diff_max_error"] <= 0.0001' \
    "$work/rs.json" "$work/run.json"
expect_rc "resample output validates" 0 validate "$work/rs.glb"
expect_rc "resample diff within the bound" 0 diff "$pab" "$work/rs.glb" --max-error $E
expect_rc "resample 0 = off" 0 optimize "$pab" "$work/rs0.glb" --error $E --resample 0
if cmp -s "$work/rs0.glb" "$work/run.glb"; then pass "resample 0: the same file as without"; else fail "resample 0 differs"; fi

# The bound is "at most E": at E just above what a looser run reached, that run's (smaller) output
# is within the bound and must be found again, not a larger one kept 0.1 % under E
skin=$corpus/real/assimp_simple_skin/simple_skin.gltf
expect_rc "SimpleSkin at 1e-6" 0 optimize "$skin" "$work/skin1.gltf" --error 1e-6 --format json
cp "$out" "$work/skin1.json"
skin_e=$(python3 -c 'import json,sys; print(repr(json.load(open(sys.argv[1]))["max_error"] * (1 + 1e-7)))' "$work/skin1.json")
expect_rc "SimpleSkin at the error of that run" 0 optimize "$skin" "$work/skin2.gltf" --error "$skin_e" --format json
cp "$out" "$work/skin2.json"
skin_b=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["animation_bytes_after"])' "$work/skin1.json")
expect_py "as small as the looser run, within the bound" \
    "d[0][\"animation_bytes_after\"] <= $skin_b < d[0][\"animation_bytes_before\"] and d[0][\"diff_max_error\"] <= $skin_e" \
    "$work/skin2.json"

# failures leave nothing behind
usage_error "missing --error" "$pab" "$work/x.glb"
usage_error "--error 0" "$pab" "$work/x.glb" --error 0
usage_error "--error -1" "$pab" "$work/x.glb" --error -1
usage_error "--error nan" "$pab" "$work/x.glb" --error nan
usage_error "--error text" "$pab" "$work/x.glb" --error abc
usage_error "--shell 0" "$pab" "$work/x.glb" --error $E --shell 0
usage_error "--shell -1" "$pab" "$work/x.glb" --error $E --shell -1
usage_error "--resample -1" "$pab" "$work/x.glb" --error $E --resample -1
usage_error "--resample 0.5" "$pab" "$work/x.glb" --error $E --resample 0.5
usage_error "--resample 1e5" "$pab" "$work/x.glb" --error $E --resample 1e5
usage_error "--resample nan" "$pab" "$work/x.glb" --error $E --resample nan
usage_error "--resample text" "$pab" "$work/x.glb" --error $E --resample abc
usage_error "--format xml" "$pab" "$work/x.glb" --error $E --format xml
usage_error "one operand" "$pab" --error $E
usage_error "GLB into .gltf" "$pab" "$work/x.gltf" --error $E
absent "nothing written by usage errors" "$work/x.glb"
absent "nothing written by usage errors (.gltf)" "$work/x.gltf"
mkdir "$work/ro"
chmod a-w "$work/ro"
if [ -w "$work/ro" ]; then
    pass "unwritable folder (skipped: running as a user who can write anywhere)"
else
    expect_rc "unwritable folder" 1 optimize "$box" "$work/ro/box.gltf" --error $E
    if [ -z "$(ls -A "$work/ro")" ]; then pass "unwritable folder: nothing written"; else fail "files left in ro/"; fi
fi
expect_rc "missing input" 1 optimize "$work/none.glb" "$work/y.glb" --error $E
absent "missing input: nothing written" "$work/y.glb"
# an existing OUT is untouched when the run fails
printf '{"asset":' >"$work/bad.gltf"
printf 'keep' >"$work/keep.gltf"
expect_rc "input that is not glTF" 1 optimize "$work/bad.gltf" "$work/keep.gltf" --error $E
if [ "$(cat "$work/keep.gltf")" = keep ]; then pass "bad input: the existing OUT is untouched"; else fail "OUT changed"; fi

cli_end
