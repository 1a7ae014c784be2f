# The web viewer in headless Chromium (tests/web.sh): builds GA_WEB_DIR with emscripten when emcc is
# installed, compares its dumps with the native CLI and checks two screenshots. Skipped (exit 77)
# without emcc (and no viewer built), chromium or the corpus. Every build folder (build, build-asan,
# build-shared) shares the one viewer build: the wasm does not depend on the native build's flags.
set(GA_WEB_DIR "${PROJECT_SOURCE_DIR}/build/web" CACHE PATH "The web viewer build (make web) the web test uses")
if(TARGET gltfanim_cli)
  add_test(NAME web
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/web.sh $<TARGET_FILE:gltfanim_cli> ${GA_CORPUS_DIR} ${GA_WEB_DIR})
  set_tests_properties(web PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
endif()
