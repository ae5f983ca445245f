# Tests of libsmash's math: transcendental sweeps against MPFR, special
# values, fp16 rounding, Perlin noise.
find_library(MPFR_LIB mpfr REQUIRED)
find_library(GMP_LIB gmp REQUIRED)
find_path(MPFR_INCLUDE_DIR mpfr.h REQUIRED)

file(GLOB SMASH_MATH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(smash_math_test ${SMASH_MATH_TEST_SOURCES})
target_include_directories(smash_math_test PRIVATE ${MPFR_INCLUDE_DIR})
target_link_libraries(smash_math_test PRIVATE smash formats GTest::gtest_main ${MPFR_LIB} ${GMP_LIB})
sh_warnings(smash_math_test)

include(GoogleTest)
gtest_discover_tests(smash_math_test DISCOVERY_TIMEOUT 60)
