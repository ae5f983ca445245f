# Tests of libsmash's textures: lookups against hand-computed values for every
# target, wrap mode, filter and texel format; special coordinates; cube face
# selection; MIP chains and LOD; load/save round trips; and a comparison with
# OpenImageIO's TextureSystem; the staged lookup path against the per-lane one
# (through the private texture/texture_data.h); the specialized sampler
# against the reference one, in every mode; the binary32 level of detail
# against the exact rule, and the binary32 cube rule (face coordinates,
# their derivatives, lambda) against the exact one.
include(GoogleTest)

add_executable(smash_texture_test texture_test.cpp image_io_test.cpp oiio_compare_test.cpp staged_sample_test.cpp
               planned_sample_test.cpp integer_taps_test.cpp lod_binary32_test.cpp cube_binary32_test.cpp)
target_link_libraries(smash_texture_test PRIVATE smash formats OpenImageIO::OpenImageIO GTest::gtest_main)
target_include_directories(smash_texture_test PRIVATE ${PROJECT_SOURCE_DIR}/libsmash/src)
target_compile_definitions(smash_texture_test PRIVATE SH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
sh_warnings(smash_texture_test)
gtest_discover_tests(smash_texture_test DISCOVERY_TIMEOUT 60)
