# Tests of libsmash's shader units and host program.
include(GoogleTest)

add_executable(smash_unit_test
  shader_unit_test.cpp
  control_flow_test.cpp
  host_program_test.cpp
  extremes_test.cpp
  loop_mask_test.cpp
  engine_test.cpp
  lane_trace_test.cpp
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

# The pipeline's stages, each alone (libsmash/src/pipeline/: program
# download, vertex stage, primitive assembly, binning, fragment stage,
# compositor).
add_executable(smash_pipeline_test
  pipeline/program_download_test.cpp
  pipeline/vertex_stage_test.cpp
  pipeline/primitive_assembly_test.cpp
  pipeline/binning_test.cpp
  pipeline/fragment_stage_test.cpp
  pipeline/compositor_test.cpp
  pipeline/framebuffer_test.cpp
)
target_link_libraries(smash_pipeline_test PRIVATE smash formats GTest::gtest_main)
# The stages are internal to libsmash.
target_include_directories(smash_pipeline_test PRIVATE ${PROJECT_SOURCE_DIR}/libsmash/src ${CMAKE_CURRENT_SOURCE_DIR})
sh_warnings(smash_pipeline_test)
gtest_discover_tests(smash_pipeline_test DISCOVERY_TIMEOUT 60)
