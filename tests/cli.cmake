# Tests of the gltfanim command-line tool; included from tests/CMakeLists.txt (after tools/ was added).
# Each runs a shell script on the built executable and the shared corpus; exit 77 = skipped.
if(TARGET gltfanim_cli)
  add_test(NAME cli_inspect
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_inspect.sh $<TARGET_FILE:gltfanim_cli> ${GA_CORPUS_DIR})
  set_tests_properties(cli_inspect PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600
    ENVIRONMENT "GA_WITH_MESHOPT=$<BOOL:${GA_WITH_MESHOPT}>")
endif()
if(TARGET gltfanim_cli)
  add_test(NAME cli_sample
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_sample.sh $<TARGET_FILE:gltfanim_cli> ${GA_CORPUS_DIR})
  set_tests_properties(cli_sample PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
