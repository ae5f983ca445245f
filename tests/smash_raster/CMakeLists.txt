# Tests of libsmash's rasterizer: clipping, setup, coverage (top-left rule,
# watertightness), culling, interpolation, helper lanes, batching, assembly.
include(GoogleTest)

add_executable(smash_raster_test
  raster_test.cpp
  coverage_test.cpp
  interpolation_test.cpp
  clip_test.cpp
  assembly_test.cpp
)
target_link_libraries(smash_raster_test PRIVATE smash formats GTest::gtest_main)
sh_warnings(smash_raster_test)
gtest_discover_tests(smash_raster_test DISCOVERY_TIMEOUT 60)
