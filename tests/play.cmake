# Playback scenarios: `gltfanim play` against three.js's AnimationMixer output in the shared corpus
# (tests/play.sh). Skipped (exit 77) when GA_CORPUS_DIR has no play/ folder.
if(TARGET gltfanim_cli)
  add_test(NAME play
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/play.sh $<TARGET_FILE:gltfanim_cli> ${GA_CORPUS_DIR})
  set_tests_properties(play PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()
