# Tests of libsmash's shader units and host program.
include(GoogleTest)

add_executable(smash_unit_test
  shader_unit_test.cpp
  control_flow_test.cpp
  host_program_test.cpp
  extremes_test.cpp
  loop_mask_test.cpp
  engine_test.cpp
)
target_link_libraries(smash_unit_test PRIVATE smash formats GTest::gtest_main)
# The loop-mask analysis and the engine interface are internal to libsmash.
target_include_directories(smash_unit_test PRIVATE ${PROJECT_SOURCE_DIR}/libsmash/src)

target_compile_definitions(smash_unit_test PRIVATE SH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
sh_warnings(smash_unit_test)
gtest_discover_tests(smash_unit_test DISCOVERY_TIMEOUT 60)

add_executable(smash_render_test render_test.cpp)
target_link_libraries(smash_render_test PRIVATE smash formats glm::glm OpenImageIO::OpenImageIO GTest::gtest_main)
target_include_directories(smash_render_test PRIVATE ${PROJECT_SOURCE_DIR}/examples/render)
target_compile_definitions(smash_render_test PRIVATE SH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
sh_warnings(smash_render_test)
gtest_discover_tests(smash_render_test DISCOVERY_TIMEOUT 60)
