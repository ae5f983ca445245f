# Tests: tests/<layer>/ unit tests (GoogleTest), tests/golden/ golden files,
# tests/error/ inputs that must fail with a given rule, tests/regression/
# minimized cases kept forever, tests/fuzz/ fuzz targets.
include(GoogleTest)

# Every test's caches are under the build folder, not the user's (shc's and
# the native code's default caches are under ~/.cache, and never pruned):
# ctest reads this file before it runs a test and sets these variables in
# its own environment, which each test inherits (also those gtest_discover_tests
# finds). Set, not defaulted: a cache named in the caller's environment is
# the user's too.
set(SH_TEST_CACHE ${CMAKE_BINARY_DIR}/test-cache)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/test_environment.cmake
     "set(ENV{XDG_CACHE_HOME} \"${SH_TEST_CACHE}/xdg\")\n"
     "set(ENV{SMASH_NATIVE_CACHE} \"${SH_TEST_CACHE}/native\")\n"
     "set(ENV{SHC_CACHE_DIR} \"${SH_TEST_CACHE}/shc\")\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/test_environment.cmake)
add_test(NAME test_caches_in_build_folder
  COMMAND bash -c "for v in \"$XDG_CACHE_HOME\" \"$SMASH_NATIVE_CACHE\" \"$SHC_CACHE_DIR\"; do case $v in ${SH_TEST_CACHE}/*) ;; *) echo \"a test cache is outside ${SH_TEST_CACHE}: '$v'\"; exit 1 ;; esac; done")

function(sh_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE formats GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  sh_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

sh_test(isa_test formats/isa_test.cpp)
sh_test(packet_test formats/packet_test.cpp)
sh_test(smb_test formats/smb_test.cpp)
sh_test(validate_test formats/validate_test.cpp)
sh_test(corruption_test formats/corruption_test.cpp)
sh_test(text_test formats/text_test.cpp)
sh_test(manifest_test formats/manifest_test.cpp)
sh_test(regression_test formats/regression_test.cpp)

# Two images, pixel value for pixel value, bit for bit (the optimizer's
# end-to-end checks in tests/cli and tests/figure1).
add_executable(image_bits_equal lib/image_bits_equal.cpp)
target_link_libraries(image_bits_equal PRIVATE OpenImageIO::OpenImageIO)
sh_warnings(image_bits_equal)

add_subdirectory(cli)

add_subdirectory(smash)
add_subdirectory(native)
add_subdirectory(smash_math)
add_subdirectory(smash_texture)
add_subdirectory(smash_raster)
add_subdirectory(capi)
add_subdirectory(scene)
add_subdirectory(sh)
add_subdirectory(tools)
add_subdirectory(figure1)
