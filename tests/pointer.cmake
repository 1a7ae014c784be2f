# KHR_animation_pointer conformance: `gltfanim sample` against the spec reference sampling of the
# shared corpus' pointer/ folder, properties included (tests/pointer.sh). Included from
# tests/CMakeLists.txt. Exits 77 (reported as skipped) when GA_CORPUS_DIR does not exist.
if(TARGET gltfanim_cli)
  add_test(NAME pointer
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pointer.sh $<TARGET_FILE:gltfanim_cli> ${GA_CORPUS_DIR})
  set_tests_properties(pointer PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
