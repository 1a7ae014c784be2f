# Bounded-stack checks (tests/limits.sh): the CLI and test_limits on 10^6-deep inputs under
# `ulimit -s 256`. Include from tests/CMakeLists.txt after tools/ was added; exit 77 = skipped.
if(TARGET gltfanim_cli AND TARGET test_limits)
  add_test(NAME limits_stack
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/limits.sh $<TARGET_FILE:gltfanim_cli> $<TARGET_FILE:test_limits>)
  set_tests_properties(limits_stack PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()
