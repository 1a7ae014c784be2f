find_package(cmocka CONFIG REQUIRED)
if(NOT CMOCKA_LIBRARIES)
  message(FATAL_ERROR "cmocka not found: apt-get install libcmocka-dev")
endif()
set(GA_CORPUS_DIR "${PROJECT_SOURCE_DIR}/../shared/corpus" CACHE PATH "Shared test corpus (read at run time)")

# Every tests/test_*.c is one cmocka executable and one ctest test.
file(GLOB GA_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(source ${GA_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.c)
  ga_target_defaults(${name})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L
    GA_CORPUS_DIR="${GA_CORPUS_DIR}" GA_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    GA_BUILD_DIR="${PROJECT_BINARY_DIR}" GA_TEST_WITH_MESHOPT=$<BOOL:${GA_WITH_MESHOPT}>)
  target_include_directories(${name} PRIVATE ${CMOCKA_INCLUDE_DIR})
  # Tests that call hidden ga__ internals link the static archive of the library's objects; the others
  # link the public library itself (static or shared).
  file(READ ${source} test_text)
  if(test_text MATCHES "ga__")
    target_link_libraries(${name} PRIVATE gltfanim_internal ${CMOCKA_LIBRARIES})
  else()
    target_link_libraries(${name} PRIVATE gltfanim ${CMOCKA_LIBRARIES})
  endif()
  if(GA_LIBM)
    target_link_libraries(${name} PRIVATE m)
  endif()
  add_test(NAME ${name} COMMAND ${name})
  # Exit 77 = skipped (tests/support/test_support.h: the corpus is absent).
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=STDOUT" TIMEOUT 600
    SKIP_RETURN_CODE 77)
endforeach()

# ---- Added by the build/CI helper: checks that are not cmocka executables ----
# The public header compiles as C99/C11/C17 and C++98..C++20 (gcc, g++, clang-14 when installed) with
# -Werror, and links from C and C++ against the built library. Not in the sanitizer build (the
# instrumented library needs the sanitizer runtime to link).
if(NOT GA_SANITIZE)
  add_test(NAME header_compile COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/header_compile/check.sh $<TARGET_FILE:gltfanim>)
endif()

# Tests that drive the built CLI (shell scripts ending with an "N passed, N failed" line).
include(${CMAKE_CURRENT_SOURCE_DIR}/cli.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/conformance.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/play.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/limits.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/skips.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/diff.cmake)
