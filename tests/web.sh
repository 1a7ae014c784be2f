#!/usr/bin/env bash
# The web viewer (web/, docs/WEB.md) in headless Chromium against the native CLI:
#   web.sh GLTFANIM CORPUS_DIR WEB_DIR
# Builds WEB_DIR with web/build.sh when emscripten is installed (incremental: a no-op when it is up to
# date, as after `make web`), then runs tests/web_check.py: the page's world / joint matrix dumps
# (index.html?asset=...&dump=...) against `gltfanim sample --format json` within 1e-6, and two
# screenshots (not blank, different). Exit 77 (ctest SKIP) with a message when emcc, chromium or the
# corpus is missing; CI installs both (make deps-ci), so there it runs.
set -u
cli=${1:?usage: web.sh GLTFANIM CORPUS_DIR WEB_DIR}
corpus=${2:?usage: web.sh GLTFANIM CORPUS_DIR WEB_DIR}
web_dir=${3:?usage: web.sh GLTFANIM CORPUS_DIR WEB_DIR}
here=$(cd "$(dirname "$0")" && pwd)

if [ ! -d "$corpus/real" ]; then
    echo "corpus absent: $corpus/real not found; skipping"
    exit 77
fi
chromium=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$chromium" ]; then
    echo "chromium not found (Debian: apt-get install chromium, or make deps-web as root); skipping"
    exit 77
fi
if command -v "${EMCC:-emcc}" >/dev/null 2>&1; then
    "$here/../web/build.sh" "$web_dir" || { echo "FAIL: web/build.sh $web_dir"; exit 1; }
elif [ ! -f "$web_dir/gltfanim_viewer.wasm" ]; then
    echo "emcc not found and no viewer in $web_dir (Debian: apt-get install emscripten; then make web); skipping"
    exit 77
fi
py=$(python3 -c 'import sys; print(sys.executable)' 2>/dev/null) || py=python3
exec "$py" "$here/web_check.py" "$cli" "$corpus" "$web_dir" "$chromium"
