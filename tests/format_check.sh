#!/usr/bin/env bash
# The C sources follow .clang-format (clang-format 14, Debian 12's): prints the first offending
# lines and exits 1 otherwise. Run from anywhere: tests/format_check.sh
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format-14 >/dev/null || { echo "error: clang-format-14 not found (apt-get install clang-format-14)" >&2; exit 1; }
mapfile -t files < <(git ls-files 'src/*.c' 'src/*.h' 'tools/*.c' 'tools/*.h' 'tests/*.c' 'tests/*.h' \
    'bench/*.c' 'bench/*.h' 'examples/*.c' 'fuzz/*.c')
if clang-format-14 --dry-run --Werror "${files[@]}" 2>/tmp/ga-format.log; then
    echo "format: ${#files[@]} files follow .clang-format"
else
    head -n 20 /tmp/ga-format.log
    echo "format: files differ from .clang-format (run clang-format-14 -i on them)"
    exit 1
fi
