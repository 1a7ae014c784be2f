#!/bin/sh
# Honest skips: without the corpus, corpus-reading tests exit 77 (ctest SKIP_RETURN_CODE) instead of
# passing. Runs a cmocka corpus test and the corpus scripts with GA_CORPUS_DIR pointing at a missing
# folder and checks each exit code; a test executable without corpus tests must still exit 0.
#   skips.sh SOURCE_TESTS_DIR GLTFANIM TEST_WORLD_F64 TEST_BASE64
# Ends with "N passed, N failed".
tests=$1 cli=$2 corpus_test=$3 plain_test=$4
missing=/nonexistent/gltfanim-corpus
passed=0
failed=0
check() { # NAME EXPECTED ACTUAL
    if [ "$3" -eq "$2" ]; then passed=$((passed + 1)); echo "ok: $1 (exit $3)"
    else failed=$((failed + 1)); echo "FAILED: $1: exit $3, expected $2"; fi
}
GA_CORPUS_DIR=$missing CMOCKA_MESSAGE_OUTPUT=STDOUT "$corpus_test" >/dev/null 2>&1
check "cmocka corpus test without the corpus is skipped" 77 $?
GA_CORPUS_DIR=$missing CMOCKA_MESSAGE_OUTPUT=STDOUT "$plain_test" >/dev/null 2>&1
check "cmocka test without corpus tests still passes" 0 $?
bash "$tests/conformance.sh" "$cli" "$missing" >/dev/null 2>&1
check "conformance.sh without the corpus is skipped" 77 $?
sh "$tests/cli_inspect.sh" "$cli" "$missing" >/dev/null 2>&1
check "cli_inspect.sh without the corpus is skipped" 77 $?
sh "$tests/cli_sample.sh" "$cli" "$missing" >/dev/null 2>&1
check "cli_sample.sh without the corpus is skipped" 77 $?
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
