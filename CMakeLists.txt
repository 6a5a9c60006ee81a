cmake_minimum_required(VERSION 3.25)
project(shadelab VERSION 0.1 LANGUAGES CXX)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(SHADELAB_VIEWER "Build the Dear ImGui viewer into the shadelab command" ON)
option(SHADELAB_TESTS "Build the GoogleTest suite" ON)
option(SHADELAB_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
option(SHADELAB_FUZZ "Build libFuzzer targets (needs clang++)" OFF)
set(SHADELAB_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined or thread")

if(SHADELAB_SANITIZE)
  add_compile_options(-fsanitize=${SHADELAB_SANITIZE} -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${SHADELAB_SANITIZE})
endif()

find_package(glm CONFIG REQUIRED)
find_package(OpenMesh CONFIG REQUIRED)   # no version: Debian's package has no version file
find_package(nlohmann_json 3.2 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)   # libstb.so holds the implementations

# Warnings for our own targets only (OpenMesh's headers warn under GCC 12 -O2).
add_library(shadelab_warnings INTERFACE)
# -Wno-restrict: GCC 12's known false positive inside libstdc++'s std::string concatenation at
# -O2 (GCC bug 105329, "accessing 9223372036854775810 or more bytes"); our code has no memcpy.
# -Wno-psabi: GCC notes that passing 32-byte vectors changed ABI in GCC 4.6; the eight-lane code
# (raster/lanes.h) is only ever inlined into AVX2 functions and never crosses a library boundary.
target_compile_options(shadelab_warnings INTERFACE -Wall -Wextra -Wpedantic
                       -Wno-psabi $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

add_subdirectory(lib)
add_subdirectory(lessons)
add_subdirectory(viewer)

if(SHADELAB_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
