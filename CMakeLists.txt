cmake_minimum_required(VERSION 3.25)
# The one version number of the project (VERSION): the library's
# smash_version(), its SONAME's file name, the producer of artifacts, shc
# --version, the CMake package and the Python package all read it.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/VERSION" SH_VERSION LIMIT_COUNT 1)
project(sh_smash VERSION ${SH_VERSION} LANGUAGES C CXX)

# Sh + SMASH: the embedded shading language of "Shader Metaprogramming",
# its compiler, the SMASH machine, and the tools around them.
# Layers depend downward only: shc -> stubs -> libsh -> formats <- libsmash.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SH_WERROR "Treat warnings as errors (CI builds)" OFF)
option(SH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SH_BUILD_TESTS "Build the tests" ON)
option(SH_BUILD_BENCH "Build the benchmarks (bench/); the sanitizer builds leave them out" ON)
option(SH_FUZZ "Build only the libFuzzer targets (needs clang)" OFF)
option(SH_TSAN "Build with ThreadSanitizer" OFF)
# The shc that assembles and builds artifacts during the build. Empty: this
# tree's own shc target. ./test.sh's ThreadSanitizer build names build/'s,
# so that it compiles only the libraries and tests it runs, not shc, libsh
# and the stubs a second time under TSan.
set(SH_BUILD_SHC "" CACHE FILEPATH "An existing shc to run at build time (empty: build this tree's)")

include(cmake/Warnings.cmake)

find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(glm REQUIRED)
find_package(OpenImageIO REQUIRED)
# Debian 12's OpenImageIO config names /usr/include/opencv4 without
# depending on OpenCV's headers; drop include directories that do not exist.
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
set(_oiio_existing)
foreach(_dir IN LISTS _oiio_inc)
  if(EXISTS "${_dir}")
    list(APPEND _oiio_existing "${_dir}")
  endif()
endforeach()
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_existing}")
find_package(OpenSSL REQUIRED)   # SHA-256 of artifacts in manifests
find_package(ZLIB REQUIRED)      # CRC-32 of .smb sections
find_package(Threads REQUIRED)
find_package(tinyobjloader REQUIRED)  # OBJ meshes in scenes
# Debian's interpreter, where the python3-* packages that tests use are installed.
if(EXISTS /usr/bin/python3 AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)

if(SH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(SH_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

if(SH_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(formats)
  add_subdirectory(libsmash)
  add_subdirectory(tests/fuzz)
  return()
endif()

if(SH_BUILD_SHC)
  if(NOT EXISTS "${SH_BUILD_SHC}")
    message(FATAL_ERROR "SH_BUILD_SHC=${SH_BUILD_SHC}: no such file; build shc first, or leave SH_BUILD_SHC empty")
  endif()
  set(SH_SHC_TOOL ${SH_BUILD_SHC})
  set(SH_SHC_TOOL_DEPENDS ${SH_BUILD_SHC})
else()
  set(SH_SHC_TOOL $<TARGET_FILE:shc>)
  set(SH_SHC_TOOL_DEPENDS shc)
endif()

add_subdirectory(formats)
add_subdirectory(libsmash)
add_subdirectory(libsh)
add_subdirectory(stubs)
add_subdirectory(shc)
add_subdirectory(examples)
if(SH_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(SH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
