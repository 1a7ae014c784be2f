# Shared preamble and checks of the shell tests that run the built CLI (tests/cli_*.sh, limits.sh).
# Sourced, not run:  . "$(dirname "$0")/support/cli_checks.sh"
# Settings a script may change after sourcing (defaults here):
#   cli_timeout=20       seconds per `run` (a hidden unbounded loop fails instead of hanging); empty = none
#   cli_stderr_lines=3   lines of the last run's stderr that `fail` quotes
#   cli_verb=            the verb `usage_error` runs
# Every check prints "ok: NAME" or "FAILED: ..."; `cli_end` prints "N passed, N failed" and, as the
# script's last command, gives its exit status (1 on any failure).

cli_timeout=20
cli_stderr_lines=3
cli_verb=

# cli_begin GLTFANIM CORPUS_DIR: sets $cli and $corpus; exit 2 on bad arguments, 77 (ctest
# SKIP_RETURN_CODE) when the corpus is missing.
cli_begin() {
    cli=$1
    corpus=$2
    if [ ! -x "$cli" ] || [ -z "$corpus" ]; then
        echo "usage: $0 GLTFANIM CORPUS_DIR" >&2
        exit 2
    fi
    if [ ! -d "$corpus/real" ]; then
        echo "SKIP: corpus not found at $corpus"
        exit 77
    fi
}

# cli_need_python: with the corpus present, a missing python3 is a failure, not a skip.
cli_need_python() {
    if ! command -v python3 >/dev/null 2>&1; then
        echo "FAILED: the corpus is present but python3, needed to parse the JSON output, is not"
        exit 1
    fi
}

# cli_workdir PREFIX: a temp folder $work removed on exit (made writable first, as tests may chmod
# parts of it), $out and $err for the runs, zeroed counters, no colour in the output.
cli_workdir() {
    work=$(mktemp -d "${TMPDIR:-/tmp}/$1.XXXXXX") || exit 1
    trap 'chmod -R u+w "$work"; rm -rf "$work"' EXIT
    out=$work/stdout
    err=$work/stderr
    passed=0
    failed=0
    NO_COLOR=1
    export NO_COLOR
}

pass() { passed=$((passed + 1)); echo "ok: $1"; }
fail() {
    failed=$((failed + 1))
    echo "FAILED: $1"
    [ -s "$err" ] && sed 's/^/    stderr: /' "$err" | head -n "$cli_stderr_lines"
}

# run ARGS...: runs the CLI with stdout in $out and stderr in $err; sets $rc.
run() {
    if [ -n "$cli_timeout" ]; then
        timeout "$cli_timeout" "$cli" "$@" >"$out" 2>"$err"
    else
        "$cli" "$@" >"$out" 2>"$err"
    fi
    rc=$?
}

# expect_rc NAME CODE ARGS...: `run ARGS` exits with CODE.
expect_rc() {
    name=$1 code=$2
    shift 2
    run "$@"
    if [ "$rc" -eq "$code" ]; then pass "$name (exit $code)"; else fail "$name: exit $rc, expected $code"; fi
}

# expect_grep NAME FILE PATTERN: an extended regex matches a line of FILE (expect_no_grep: none does).
expect_grep() { if grep -E -q -- "$3" "$2"; then pass "$1"; else fail "$1: no line matches '$3'"; fi; }
expect_no_grep() { if grep -E -q -- "$3" "$2"; then fail "$1: a line matches '$3'"; else pass "$1"; fi; }
expect_empty() { if [ ! -s "$2" ]; then pass "$1"; else fail "$1: not empty"; fi; }
absent() { if [ ! -e "$2" ]; then pass "$1"; else fail "$1: $2 exists"; fi; }

# expect_lines NAME FILE N: FILE has exactly N lines.
expect_lines() {
    n=$(wc -l <"$2")
    if [ "$n" -eq "$3" ]; then pass "$1"; else fail "$1: $n lines, expected $3"; fi
}

# expect_py NAME EXPRESSION FILE...: a Python expression over the JSON documents d[0], d[1], ...
expect_py() {
    name=$1 expression=$2
    shift 2
    if python3 -c 'import json, sys
d = [json.load(open(p)) for p in sys.argv[2:]]
sys.exit(0 if eval("(" + sys.argv[1] + ")") else 1)' "$expression" "$@" 2>"$work/python"; then pass "$name"
    else fail "$name: $(tail -n 1 "$work/python")"; fi
}

# usage_error NAME ARGS...: `run $cli_verb ARGS` exits 2, writes nothing on stdout and one line
# "gltfanim VERB: ...; try 'gltfanim VERB --help'" on stderr.
usage_error() {
    name=$1
    shift
    run "$cli_verb" "$@"
    if [ "$rc" -eq 2 ] && [ ! -s "$out" ] && [ "$(wc -l <"$err")" -eq 1 ] &&
        grep -q "^gltfanim $cli_verb: .*; try 'gltfanim $cli_verb --help'$" "$err"; then pass "usage error: $name"
    else fail "usage error: $name: exit $rc, stderr: $(head -c 200 "$err")"; fi
}

# cli_end: the summary line; exit status 0 when nothing failed.
cli_end() {
    echo "$passed passed, $failed failed"
    [ "$failed" -eq 0 ]
}
