# Tests of `gltfanim optimize` (tests/cli_optimize.sh); included from tests/CMakeLists.txt. Runs a shell
# script on the built executable and the shared corpus; exit 77 = skipped.
if(TARGET gltfanim_cli)
  add_test(NAME cli_optimize
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_optimize.sh $<TARGET_FILE:gltfanim_cli> ${GA_CORPUS_DIR})
  set_tests_properties(cli_optimize PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600
    ENVIRONMENT "GA_WITH_MESHOPT=$<BOOL:${GA_WITH_MESHOPT}>")
endif()
