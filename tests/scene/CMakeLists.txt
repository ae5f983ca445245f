# Tests of scenes (smash/scene.h) and of shc render.
include(GoogleTest)

add_executable(scene_test scene_test.cpp)
target_link_libraries(scene_test PRIVATE smash formats glm::glm GTest::gtest_main)
target_include_directories(scene_test PRIVATE ${PROJECT_SOURCE_DIR}/examples/render)
target_compile_definitions(scene_test PRIVATE SH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
sh_warnings(scene_test)
gtest_discover_tests(scene_test DISCOVERY_TIMEOUT 60)

add_test(NAME shc_render_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/shc_render_test.sh $<TARGET_FILE:shc> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/work)
