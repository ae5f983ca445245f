# Tests of the native engine: both engines on the same batches (bit for bit),
# and where native code is trusted from.
include(GoogleTest)

add_executable(native_test differential_test.cpp trust_test.cpp)
target_link_libraries(native_test PRIVATE smash formats GTest::gtest_main)
# The engine interface and the emitter are internal to libsmash.
target_include_directories(native_test PRIVATE ${PROJECT_SOURCE_DIR}/libsmash/src ${CMAKE_BINARY_DIR}/libsmash/generated)
target_compile_definitions(native_test PRIVATE SH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
sh_warnings(native_test)
# The differential tests compile hundreds of programs with the pinned flags
# (minutes of compiler time); the objects they load are never sanitized, so
# the sanitizer build runs only the tests of the loader and the runtime's
# side (trust, the budget).
if(SH_SANITIZE)
  gtest_discover_tests(native_test DISCOVERY_TIMEOUT 60 TEST_FILTER "NativeTrust.*:NativeDifferential.ALoop*")
else()
  gtest_discover_tests(native_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endif()
