# Tests of `gltfanim diff` (tests/cli_diff.sh) and `gltfanim plot` (tests/cli_plot.sh); included from
# tests/CMakeLists.txt. Each runs a shell script on the built executable and the shared corpus; exit 77 =
# skipped.
if(TARGET gltfanim_cli)
  add_test(NAME cli_diff
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_diff.sh $<TARGET_FILE:gltfanim_cli> ${GA_CORPUS_DIR})
  set_tests_properties(cli_diff PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
if(TARGET gltfanim_cli)
  add_test(NAME cli_plot
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_plot.sh $<TARGET_FILE:gltfanim_cli> ${GA_CORPUS_DIR})
  set_tests_properties(cli_plot PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
