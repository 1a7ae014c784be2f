# Honest skips (tests/skips.sh): without the corpus, the corpus tests exit 77 (reported as skipped).
# Included from tests/CMakeLists.txt after tools/ and the cmocka tests were added.
if(TARGET gltfanim_cli AND TARGET test_world_f64 AND TARGET test_base64)
  add_test(NAME honest_skips
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/skips.sh ${CMAKE_CURRENT_SOURCE_DIR} $<TARGET_FILE:gltfanim_cli>
            $<TARGET_FILE:test_world_f64> $<TARGET_FILE:test_base64>)
  set_tests_properties(honest_skips PROPERTIES TIMEOUT 120)
endif()
