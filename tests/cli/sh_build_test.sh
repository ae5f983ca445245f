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

# A source changed while the build reads it (a merge during a build): the
# command below copies input.txt, then changes it, then writes its output,
# as a compiler whose input is edited mid-compile does (once: a marker
# remembers). Ninja then takes the old copy, newer than the edited input,
# as up to date; sh_build must build it again. In a git checkout (the
# files git lists) and in a plain folder.
race_project() {  # FOLDER
  mkdir -p "$1" && cd "$1" || return 1
  cat >CMakeLists.txt <<'CMAKE'
cmake_minimum_required(VERSION 3.25)
project(sh_build_race NONE)
add_custom_command(OUTPUT copy.txt
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_SOURCE_DIR}/input.txt -DOUT=copy.txt -P ${CMAKE_SOURCE_DIR}/copy.cmake
  DEPENDS ${CMAKE_SOURCE_DIR}/input.txt)
add_custom_target(copied ALL DEPENDS copy.txt)
CMAKE
  cat >copy.cmake <<'CMAKE'
file(READ ${IN} text)
if(NOT EXISTS ${IN}.edited)
  file(WRITE ${IN}.edited "")
  file(WRITE ${IN} "edited during the build\n")
endif()
file(WRITE ${OUT} "${text}")
CMAKE
  echo "before the build" >input.txt
}
race_project "$work/race-git" && git init -q . && git add -A
check "git checkout: an input edited while it is built" sh_build "$work/race-git-b"
check "git checkout: its output is built again from the edit" grep -qx "edited during the build" "$work/race-git-b/copy.txt"
race_project "$work/race-plain"
check "plain folder: an input edited while it is built" sh_build "$work/race-plain-b"
check "plain folder: its output is built again from the edit" grep -qx "edited during the build" "$work/race-plain-b/copy.txt"
summary "sh_build"
