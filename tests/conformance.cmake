# Conformance of `gltfanim sample` with the three.js reference sampling of the shared corpus.
# Included from tests/CMakeLists.txt (after tools/ was added). Exits 77 (reported as skipped) when
# GA_CORPUS_DIR does not exist; with the corpus present every check must pass.
if(TARGET gltfanim_cli)
  add_test(NAME conformance
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/conformance.sh $<TARGET_FILE:gltfanim_cli> ${GA_CORPUS_DIR})
  # Without the meshopt decoder, meshopt assets must be refused with MESHOPT_UNSUPPORTED.
  set_tests_properties(conformance PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900
    ENVIRONMENT "GA_WITH_MESHOPT=$<BOOL:${GA_WITH_MESHOPT}>")
endif()
