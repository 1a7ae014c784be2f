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

# Release (-O3 -DNDEBUG with GCC and Clang) unless a build type is given: -O3 is 10-20 % faster than
# RelWithDebInfo's -O2 in the sampler and world pass. RelWithDebInfo stays available for profiling.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES AND GA_TOP_LEVEL)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GA_WITH_MESHOPT "Decode EXT/KHR_meshopt_compression buffer views with libmeshoptimizer" ON)
if(GA_WITH_MESHOPT)
  find_package(meshoptimizer CONFIG REQUIRED)
endif()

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

# libm by name (not by absolute path) so the exported targets stay relocatable.
find_library(GA_LIBM m)
set(GA_PRIVATE_LIBS)
if(GA_WITH_MESHOPT)
  list(APPEND GA_PRIVATE_LIBS meshoptimizer::meshoptimizer)
endif()
if(GA_LIBM)
  list(APPEND GA_PRIVATE_LIBS m)
endif()

# The sources, one folder per stage (see docs/ARCHITECTURE.md), compiled once into an object library.
# `gltfanim` (static or shared, per BUILD_SHARED_LIBS) is the public library; `gltfanim_internal` is a
# static archive of the same objects for the unit tests that call the library's hidden ga__ functions,
# so those tests link in the shared build too.
file(GLOB_RECURSE GA_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.c)
add_library(gltfanim_objects OBJECT ${GA_SOURCES})
# Every kernel path must give the scalar reference's bits: no fused multiply-adds (AVX-512 implies FMA).
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  file(GLOB GA_KERNEL_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/runtime/kernels/*.c)
  set_source_files_properties(${GA_KERNEL_SOURCES} ${PROJECT_SOURCE_DIR}/src/runtime/sample.c
    ${PROJECT_SOURCE_DIR}/src/runtime/world.c PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
endif()
ga_target_defaults(gltfanim_objects)
target_include_directories(gltfanim_objects
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(gltfanim_objects PRIVATE GA_BUILDING_LIBRARY _POSIX_C_SOURCE=200809L)
if(GA_WITH_MESHOPT)
  target_compile_definitions(gltfanim_objects PRIVATE GA_WITH_MESHOPT=1)
  target_include_directories(gltfanim_objects PRIVATE
    $<TARGET_PROPERTY:meshoptimizer::meshoptimizer,INTERFACE_INCLUDE_DIRECTORIES>)
endif()
if(BUILD_SHARED_LIBS)
  set_target_properties(gltfanim_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_definitions(gltfanim_objects PUBLIC GA_SHARED_LIBRARY)
  set_target_properties(gltfanim_objects PROPERTIES C_VISIBILITY_PRESET hidden)
endif()

add_library(gltfanim $<TARGET_OBJECTS:gltfanim_objects>)
add_library(gltfanim::gltfanim ALIAS gltfanim)
target_include_directories(gltfanim
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
if(BUILD_SHARED_LIBS)
  target_compile_definitions(gltfanim PUBLIC GA_SHARED_LIBRARY)
endif()
target_link_libraries(gltfanim PRIVATE ${GA_PRIVATE_LIBS})
set_target_properties(gltfanim PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME gltfanim)

add_library(gltfanim_internal STATIC EXCLUDE_FROM_ALL $<TARGET_OBJECTS:gltfanim_objects>)
target_include_directories(gltfanim_internal PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(gltfanim_internal PUBLIC ${GA_PRIVATE_LIBS})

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
  if(GA_WITH_MESHOPT)
    set(GA_CONFIG_DEPENDENCIES "find_dependency(meshoptimizer CONFIG)")
    set(GA_PC_LIBS "-lgltfanim -lmeshoptimizer -lm")
  else()
    set(GA_CONFIG_DEPENDENCIES "")
    set(GA_PC_LIBS "-lgltfanim -lm")
  endif()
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
