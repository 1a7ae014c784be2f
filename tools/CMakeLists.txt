# The gltfanim command-line tool: one executable, one file per subcommand.
file(GLOB GA_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_executable(gltfanim_cli ${GA_TOOL_SOURCES})
ga_target_defaults(gltfanim_cli)
# `play` reads its scenario files with jsmn (header-only, Debian's libjsmn-dev); the library does not.
find_path(GA_JSMN_INCLUDE_DIR jsmn.h REQUIRED)
target_include_directories(gltfanim_cli PRIVATE ${GA_JSMN_INCLUDE_DIR})
target_compile_definitions(gltfanim_cli PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(gltfanim_cli PRIVATE gltfanim)
if(GA_LIBM)
  target_link_libraries(gltfanim_cli PRIVATE m)
endif()
set_target_properties(gltfanim_cli PROPERTIES OUTPUT_NAME gltfanim RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS gltfanim_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
