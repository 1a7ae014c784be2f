#!/usr/bin/env bash
# Playback scenarios: `gltfanim play` against the three.js r187 AnimationMixer output in
# CORPUS/play/expected (made by ../shared/tools/play_oracle.mjs).
#   play.sh GLTFANIM CORPUS_DIR [FILTER]
# Every CORPUS/play/scenarios/NAME.json is played on its asset (the scenario's "asset" field, relative
# to the corpus root, passed as FILE: the CLI itself ignores the field) and compared with
# ../shared/tools/compare_play.py at 1e-5. Exit 77 (ctest SKIP) when the corpus is absent; once it is
# present every scenario must pass. Also checks that a bad scenario exits 2 with its JSON pointer.
set -u
cli=${1:?usage: play.sh GLTFANIM CORPUS_DIR [FILTER]}
corpus=${2:?usage: play.sh GLTFANIM CORPUS_DIR [FILTER]}
filter=${3:-}
compare="$corpus/../tools/compare_play.py"

if [ ! -d "$corpus/play/scenarios" ] || [ ! -d "$corpus/play/expected" ]; then
    echo "corpus absent: $corpus/play not found; skipping"
    exit 77
fi
if [ ! -f "$compare" ]; then
    echo "FAIL: $compare not found"
    exit 1
fi
py=$(python3 -c 'import sys; print(sys.executable)' 2>/dev/null) || py=python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0
for scenario in "$corpus"/play/scenarios/*.json; do
    name=$(basename "$scenario" .json)
    case "$name" in *"$filter"*) ;; *) continue ;; esac
    expected="$corpus/play/expected/$name.json.gz"
    if [ ! -f "$expected" ]; then
        echo "FAIL $name: no expected file"
        failed=$((failed + 1))
        continue
    fi
    asset=$("$py" -c 'import json,sys; print(json.load(open(sys.argv[1]))["asset"])' "$scenario")
    if "$cli" play "$corpus/$asset" --script "$scenario" --format json >"$tmp/out.json" 2>"$tmp/err" &&
        "$py" "$compare" "$expected" "$tmp/out.json" >"$tmp/cmp" 2>&1; then
        passed=$((passed + 1))
        echo "PASS $name: $(tail -n 1 "$tmp/cmp")"
    else
        failed=$((failed + 1))
        echo "FAIL $name: $(tail -n 1 "$tmp/cmp" 2>/dev/null)"
        sed 's/^/    /' "$tmp/cmp" 2>/dev/null | head -n 20
        sed 's/^/    stderr: /' "$tmp/err" | head -n 5
    fi
done

# A bad field: exit 2 and the JSON pointer on stderr.
asset="$corpus/real/pab/pab_character.glb"
if [ -z "$filter" ] && [ -f "$asset" ]; then
    printf '%s' '{"format":"gltfanim-play/1","actions":[{"name":"a","animation":"walk"},{"name":"b","animation":0,"weight":"heavy"}],"updates":{"dt":0.1,"count":2}}' >"$tmp/bad.json"
    "$cli" play "$asset" --script "$tmp/bad.json" >/dev/null 2>"$tmp/err"
    rc=$?
    if [ "$rc" -eq 2 ] && grep -q '/actions/1/weight' "$tmp/err"; then
        passed=$((passed + 1))
        echo "PASS bad scenario: exit 2, $(head -n 1 "$tmp/err")"
    else
        failed=$((failed + 1))
        echo "FAIL bad scenario: exit $rc, stderr: $(head -n 1 "$tmp/err")"
    fi
fi
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ] && [ "$passed" -gt 0 ]
