cmake_minimum_required(VERSION 3.21)
project(gltfanim VERSION 0.1.0 LANGUAGES C)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# PROJECT_IS_TOP_LEVEL (CMake >= 3.21): OFF under add_subdirectory / FetchContent.
set(GA_TOP_LEVEL ${PROJECT_IS_TOP_LEVEL})

option(GA_BUILD_TESTS "Build the gltfanim tests" ${GA_TOP_LEVEL})
option(GA_BUILD_TOOLS "Build the gltfanim command-line tool" ${GA_TOP_LEVEL})
option(GA_BUILD_EXAMPLES "Build the gltfanim examples" ${GA_TOP_LEVEL})
option(GA_BUILD_BENCH "Build the gltfanim benchmarks" ${GA_TOP_LEVEL})
option(GA_INSTALL "Generate the install rules" ${GA_TOP_LEVEL})
option(GA_WERROR "Treat warnings as errors" OFF)
option(GA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES AND GA_TOP_LEVEL)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_package(meshoptimizer CONFIG REQUIRED)
find_path(GA_JSMN_INCLUDE_DIR jsmn.h REQUIRED)

set(GA_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
if(GA_WERROR)
  list(APPEND GA_WARNINGS -Werror)
endif()

function(ga_target_defaults target)
  target_compile_options(${target} PRIVATE ${GA_WARNINGS})
  set_target_properties(${target} PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  if(GA_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

file(GLOB GA_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.c)
add_library(gltfanim ${GA_SOURCES})
add_library(gltfanim::gltfanim ALIAS gltfanim)
ga_target_defaults(gltfanim)
target_include_directories(gltfanim
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src ${GA_JSMN_INCLUDE_DIR})
target_compile_definitions(gltfanim PRIVATE GA_BUILDING_LIBRARY _POSIX_C_SOURCE=200809L)
if(BUILD_SHARED_LIBS)
  target_compile_definitions(gltfanim PUBLIC GA_SHARED_LIBRARY)
  set_target_properties(gltfanim PROPERTIES C_VISIBILITY_PRESET hidden)
endif()
target_link_libraries(gltfanim PRIVATE meshoptimizer::meshoptimizer)
# libm by name (not by absolute path) so the exported targets stay relocatable.
find_library(GA_LIBM m)
if(GA_LIBM)
  target_link_libraries(gltfanim PRIVATE m)
endif()
set_target_properties(gltfanim PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME gltfanim)

if(GA_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(GA_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(GA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(GA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# ---- install: headers, library, CMake package, pkg-config ----
if(NOT GA_INSTALL)
  return()
endif()
install(TARGETS gltfanim EXPORT gltfanimTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES include/gltfanim.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT gltfanimTargets NAMESPACE gltfanim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gltfanim)
# A static libgltfanim.a carries its private dependencies: consumers need meshoptimizer and libm.
get_target_property(GA_LIBRARY_TYPE gltfanim TYPE)
if(GA_LIBRARY_TYPE STREQUAL "STATIC_LIBRARY")
  set(GA_CONFIG_DEPENDENCIES "find_dependency(meshoptimizer CONFIG)")
  set(GA_PC_LIBS "-lgltfanim -lmeshoptimizer -lm")
  set(GA_PC_LIBS_PRIVATE "")
else()
  set(GA_CONFIG_DEPENDENCIES "")
  set(GA_PC_LIBS "-lgltfanim")
  set(GA_PC_LIBS_PRIVATE "-lmeshoptimizer -lm")
endif()
configure_package_config_file(cmake/gltfanimConfig.cmake.in ${PROJECT_BINARY_DIR}/gltfanimConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gltfanim)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gltfanimConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gltfanimConfig.cmake ${PROJECT_BINARY_DIR}/gltfanimConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gltfanim)
# gltfanim.pc: everything is substituted now except the prefix, which is substituted at install time
# so that `cmake --install build --prefix P` is honoured (DESTDIR is added by the install itself).
foreach(dir LIBDIR INCLUDEDIR)
  if(IS_ABSOLUTE "${CMAKE_INSTALL_${dir}}")
    set(GA_PC_${dir} "${CMAKE_INSTALL_${dir}}")
  else()
    set(GA_PC_${dir} "\${prefix}/${CMAKE_INSTALL_${dir}}")
  endif()
endforeach()
set(GA_PC_PREFIX "@GA_PC_PREFIX@")
configure_file(cmake/gltfanim.pc.in ${PROJECT_BINARY_DIR}/gltfanim.pc.in @ONLY)
install(CODE "
  set(GA_PC_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")
  configure_file(\"${PROJECT_BINARY_DIR}/gltfanim.pc.in\" \"${PROJECT_BINARY_DIR}/gltfanim.pc\" @ONLY)
")
install(FILES ${PROJECT_BINARY_DIR}/gltfanim.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
