#!/bin/sh
# Bounded stack (reliability goal R7): deep inputs under `ulimit -s 256` (KiB).
#   limits.sh GLTFANIM TEST_LIMITS
# Generates a 10^6-node parent chain and a 10^6-deep JSON nesting in a temp folder, then runs the CLI
# (`inspect`, `sample`, `validate`) and the chain/depth cases of the test_limits executable with a
# 256 KiB stack. Expects success on the chain (and the exact world translation of the deepest node)
# and exit 1 (not a crash) on the deep JSON; `sample` refuses 2^28 zero-filled keys with a limit error
# (within 1 GB of address space). Ends with "N passed, N failed"; exit 77 = skipped.

cli=$1
tests=$2
if [ ! -x "$cli" ] || [ ! -x "$tests" ]; then
    echo "usage: $0 GLTFANIM TEST_LIMITS" >&2
    exit 2
fi
if ! command -v python3 >/dev/null 2>&1; then
    echo "SKIP: python3 is needed to generate the inputs"
    exit 77
fi
. "$(dirname "$0")/support/cli_checks.sh"
cli_workdir ga_limits
err=$work/err # what `fail` quotes: the stderr of the last `small` run
cli_stderr_lines=5

# small ARGS...: runs ARGS with a 256 KiB stack; leaves $rc.
small() { (ulimit -s 256 && exec "$@") >"$work/out" 2>"$work/err"; rc=$?; }

python3 - "$work" <<'PY' || { echo "FAILED: generating the inputs"; echo "0 passed, 1 failed"; exit 1; }
import base64, struct, sys
out = sys.argv[1]
n = 1000000
blob = struct.pack("<2f", 0, 1) + struct.pack("<6f", 0, 0, 0, 4, 2, 0)
uri = "data:application/octet-stream;base64," + base64.b64encode(blob).decode()
with open(out + "/chain.gltf", "w") as f:
    f.write('{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],')
    f.write('"buffers":[{"byteLength":32,"uri":"%s"}],' % uri)
    f.write('"bufferViews":[{"buffer":0,"byteLength":8},{"buffer":0,"byteOffset":8,"byteLength":24}],')
    f.write('"accessors":[{"bufferView":0,"componentType":5126,"count":2,"type":"SCALAR","min":[0],"max":[1]},'
            '{"bufferView":1,"componentType":5126,"count":2,"type":"VEC3"}],')
    f.write('"animations":[{"name":"deep","channels":[{"sampler":0,"target":{"node":%d,"path":"translation"}}],'
            '"samplers":[{"input":0,"output":1}]}],"nodes":[' % (n - 1))
    f.write(",".join('{"translation":[1,0,0],"children":[%d]}' % (i + 1) for i in range(n - 1)))
    f.write(',{"translation":[1,0,0]}]}')
with open(out + "/deep.gltf", "w") as f:
    f.write('{"asset":{"version":"2.0"},"extras":' + "[" * n + "]" * n + "}")
PY

small "$cli" inspect "$work/chain.gltf"
if [ "$rc" -eq 0 ] && grep -q . "$work/out"; then pass "inspect on a 10^6-node chain (256 KiB stack)"; else fail "inspect on the chain: exit $rc"; fi

small "$cli" validate "$work/chain.gltf"
if [ "$rc" -eq 0 ]; then pass "validate on a 10^6-node chain (256 KiB stack)"; else fail "validate on the chain: exit $rc"; fi

# CSV columns: animation,time,node,name,parent,tx,ty,tz,rx,ry,rz,rw,sx,sy,sz,m0..m15 (m12 = column 28).
small "$cli" sample "$work/chain.gltf" --animation 0 --time 1 --format csv
if [ "$rc" -eq 0 ]; then
    last=$(tail -n 1 "$work/out" | cut -d, -f3,6,28,29)
    if [ "$last" = "999999,4,1000003,2" ]; then pass "sample on the chain: deepest node world translation (1000003, 2)"
    else fail "sample on the chain: last row node,tx,m12,m13 = '$last', expected 999999,4,1000003,2"; fi
else
    fail "sample on the chain: exit $rc"
fi

for cmd in inspect validate sample; do
    small "$cli" "$cmd" "$work/deep.gltf"
    if [ "$rc" -eq 1 ]; then pass "$cmd on 10^6-deep JSON exits 1 (256 KiB stack)"
    else fail "$cmd on 10^6-deep JSON: exit $rc, expected 1"; fi
done
if grep -q "LIMIT_JSON_DEPTH\|nesting" "$work/out" "$work/err"; then pass "deep JSON reports the depth limit"
else fail "deep JSON: no LIMIT_JSON_DEPTH / nesting message"; fi

# 333 bytes: accessors without a bufferView (zero-filled, valid) and a count of 2^28. Decoding the keys
# would take 1 GiB (the clip reserved 7.5 GiB before the runtime limits): refused before allocating.
printf '%s' '{"asset":{"version":"2.0"},"nodes":[{}],"scenes":[{"nodes":[0]}],"accessors":[{"componentType":5126,"count":268435456,"type":"SCALAR","min":[0],"max":[0]},{"componentType":5126,"count":268435456,"type":"VEC3"}],"animations":[{"samplers":[{"input":0,"output":1}],"channels":[{"sampler":0,"target":{"node":0,"path":"translation"}}]}]}' >"$work/huge_keys.gltf"
# 1 GB of address space proves nothing large is reserved; an ASan build needs terabytes of shadow
# address space, so there the refusal itself is checked without the cap.
if grep -qa __asan_init "$cli"; then vm_limit=unlimited; else vm_limit=1000000; fi
(ulimit -v "$vm_limit" && exec "$cli" sample "$work/huge_keys.gltf") >"$work/out" 2>"$work/err"
rc=$?
if [ "$rc" -eq 1 ] && grep -q "LIMIT" "$work/err"; then pass "sample on 2^28 zero-filled keys exits 1 with a limit error"
else fail "sample on 2^28 zero-filled keys: exit $rc, expected 1 and a LIMIT error"; fi

for case in chain_million_nodes deep_json_depth_limit; do
    small env CMOCKA_MESSAGE_OUTPUT=STDOUT "$tests" "$case"
    if [ "$rc" -eq 0 ]; then pass "test_limits $case (256 KiB stack)"; else fail "test_limits $case: exit $rc"; tail -n 5 "$work/out"; fi
done

cli_end
