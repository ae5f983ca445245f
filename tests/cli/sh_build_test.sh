#!/usr/bin/env bash
# sh_build_test.sh SOURCE_DIR WORK_DIR
# scripts/common.sh's sh_build builds what it is asked for: a folder
# configured with other options is configured again, afresh (an option
# given before and not now is forgotten); one configured with the same
# options is only built, not configured again (builds stay incremental).
# On a tiny CMake project that counts its configurations.
set -u
src=$(realpath "$1") work=$2
rm -rf "$work" && mkdir -p "$work/project" && work=$(realpath "$work")
source "$src/tests/lib/cli_checks.sh"
cat >"$work/project/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.25)
project(sh_build_check NONE)
option(CHECK_OPTION "an option of the check" OFF)
file(WRITE ${CMAKE_BINARY_DIR}/option.txt "${CHECK_OPTION}\n")
file(APPEND ${CMAKE_BINARY_DIR}/configurations.txt "configured\n")
add_custom_target(built ALL COMMAND ${CMAKE_COMMAND} -E touch built.txt)
CMAKE
cd "$work/project"
source "$src/scripts/common.sh"
configurations() { wc -l <"$work/b/configurations.txt"; }

check "a new folder with -DCHECK_OPTION=ON" sh_build "$work/b" -DCHECK_OPTION=ON
check "it has the option" grep -qx ON "$work/b/option.txt"
check "it is built" test -f "$work/b/built.txt"
check "the same options again" sh_build "$work/b" -DCHECK_OPTION=ON
check "not configured again" test "$(configurations)" -eq 1
check "without the option" sh_build "$work/b"
check "configured again" test "$(configurations)" -eq 2
check "the option is forgotten, not kept in the cache" grep -qx OFF "$work/b/option.txt"
check "other options: -DCHECK_OPTION=ON again" sh_build "$work/b" -DCHECK_OPTION=ON
check "configured a third time, with the option" bash -c "test $(configurations) -eq 3 && grep -qx ON '$work/b/option.txt'"
summary "sh_build"
