# Tests: tests/<layer>/ unit tests (GoogleTest), tests/golden/ golden files,
# tests/error/ inputs that must fail with a given rule, tests/regression/
# minimized cases kept forever, tests/fuzz/ fuzz targets.
include(GoogleTest)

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
