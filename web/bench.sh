#!/usr/bin/env bash
# Sample + world speed of the viewer in headless Chromium next to the native bench_sample, on the
# same machine and asset (the corpus' pab_run.glb, 68 nodes, sequential 1/60 s playback):
#   web/bench.sh [WEB_DIR] [BUILD_DIR] [CORPUS_DIR]
# Prints one JSON line per measurement. The page is index.html?asset=...&bench=1&ms=MS (docs/WEB.md).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
web_dir=$(cd "${1:-$root/build/web}" && pwd)
build_dir=${2:-$root/build}
corpus=$(cd "${3:-$root/../shared/corpus}" && pwd)
ms=${BENCH_MS:-2000}
chromium=$(command -v chromium || command -v chromium-browser) || { echo "chromium not found" >&2; exit 1; }
tmp=$(mktemp -d)
server_pid=
cleanup() { [ -n "$server_pid" ] && kill "$server_pid" 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
for f in index.html viewer.js gltfanim_viewer.js gltfanim_viewer.wasm; do ln -s "$web_dir/$f" "$tmp/$f"; done
ln -s "$corpus/real" "$tmp/real"
python3 -u -m http.server 0 --bind 127.0.0.1 --directory "$tmp" >"$tmp/server.log" 2>&1 &
server_pid=$!
for _ in $(seq 1 120); do grep -q 'port [0-9]' "$tmp/server.log" && break; sleep 0.5; done
port=$(grep -o 'port [0-9]*' "$tmp/server.log" | head -n 1 | grep -o '[0-9]*')
echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
"$chromium" --headless --no-sandbox --dump-dom \
    "http://127.0.0.1:$port/index.html?asset=real/pab/pab_run.glb&bench=1&ms=$ms" 2>/dev/null |
    sed -n 's/.*<pre id="dump"[^>]*>\(.*\)<\/pre>.*/browser: \1/p' | sed 's/&quot;/"/g'
for kernel in scalar auto; do
    echo "native ($kernel): $("$build_dir/bench/bench_sample" --only pab_run --kernel "$kernel" --json "$corpus")"
done
