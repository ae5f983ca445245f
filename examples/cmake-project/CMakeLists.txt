# A user's project building SMASH artifacts with an installed Sh:
#
#   cmake --install build --prefix /opt/sh
#   cmake -S examples/cmake-project -B example-build -DCMAKE_PREFIX_PATH=/opt/sh
#   cmake --build example-build      # example-build/artifacts/phong.{smb,json}
#
# tests/cli/cmake_project_test.sh does exactly this (docs/shc-build.md).
cmake_minimum_required(VERSION 3.25)
project(sh_cmake_example LANGUAGES CXX)

find_package(Sh 0.1 REQUIRED)

# Compiles shaders.cpp with the stub mainline into shaders_generator and
# runs it: artifacts/phong.smb and artifacts/phong.json, with exp=64.
sh_add_shaders(TARGET shaders
               SOURCES shaders.cpp
               OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/artifacts
               PARAMS exp=64
               MODULES phong)
