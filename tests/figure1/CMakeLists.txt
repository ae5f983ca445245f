# Figure 1 end to end (docs/figure1-tests.md): the five panels built and
# rendered at 128x128 by the shc and factor_brdf under test, compared with
# tests/golden/figure1/ (idiff), the Phong and Julia panels checked against a
# plain GLM evaluation of the paper's formulas (independent_check), and the
# scenes rendered from -O0 and -O1 builds compared bit for bit.
#
# Not registered under SH_SANITIZE: the whole pipeline at once would be slow
# there, and its parts are covered under the sanitizers by their own tests
# (shc build: tests/cli and tests/sh; factor_brdf: tests/tools; shc render and
# scenes: tests/scene; the rasterizer and texturing: tests/smash_*).
if(NOT SH_SANITIZE)
  # The check links nothing of ours: only GLM, OpenImageIO and nlohmann-json.
  add_executable(figure1_independent_check ${CMAKE_CURRENT_LIST_DIR}/independent_check.cpp)
  target_link_libraries(figure1_independent_check PRIVATE glm::glm OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)
  sh_warnings(figure1_independent_check)

  set(_work ${CMAKE_CURRENT_BINARY_DIR}/work)
  # 1. Build the artifacts and factors, render the five panels (the setup).
  add_test(NAME figure1_render
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/figure1_test.sh render $<TARGET_FILE:shc> $<TARGET_FILE:factor_brdf>
            ${PROJECT_SOURCE_DIR} ${_work})
  set_tests_properties(figure1_render PROPERTIES TIMEOUT 900 FIXTURES_SETUP figure1_panels)
  # 2. The panels against the golden images.
  add_test(NAME figure1_golden
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/figure1_test.sh golden ${PROJECT_SOURCE_DIR} ${_work})
  set_tests_properties(figure1_golden PROPERTIES TIMEOUT 120 FIXTURES_REQUIRED figure1_panels)
  # 3. Phong and Julia against the paper's equations, evaluated per pixel.
  add_test(NAME figure1_independent
    COMMAND figure1_independent_check ${PROJECT_SOURCE_DIR} ${_work})
  set_tests_properties(figure1_independent PROPERTIES TIMEOUT 120 FIXTURES_REQUIRED figure1_panels)
  # 3b. Shader traces of the panels (shc trace, smash/shader_trace.h) against
  #     what the shaders are known to do, and machine errors at the C++ line.
  add_executable(figure1_trace_test ${CMAKE_CURRENT_LIST_DIR}/trace_test.cpp)
  target_link_libraries(figure1_trace_test PRIVATE smash formats nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(figure1_trace_test PRIVATE SH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FIGURE1_WORK_DIR="${_work}")
  sh_warnings(figure1_trace_test)
  gtest_discover_tests(figure1_trace_test DISCOVERY_TIMEOUT 60 PROPERTIES FIXTURES_REQUIRED figure1_panels)
  # 3c. shc bench --pick and shc render --precision auto on the panels'
  #     scenes with their declared tolerances (issue 21).
  add_test(NAME figure1_pick
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/pick_test.sh $<TARGET_FILE:shc> ${PROJECT_SOURCE_DIR} ${_work}
            ${CMAKE_CURRENT_BINARY_DIR}/pick_work ${Python3_EXECUTABLE})
  set_tests_properties(figure1_pick PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED figure1_panels)
  # 4. The optimizer changes no image: every scene of the figure (and marble
  #    without a NOISE opcode, the modular Phong) rendered in all four
  #    precision modes from `shc build -O0` and from -O1 artifacts, compared
  #    bit for bit. Its own work folder: it needs none of the panels above.
  add_test(NAME figure1_optimizer
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/figure1_test.sh optimizer $<TARGET_FILE:shc> $<TARGET_FILE:factor_brdf>
            $<TARGET_FILE:image_bits_equal> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/optimizer_work)
  set_tests_properties(figure1_optimizer PROPERTIES TIMEOUT 600)
endif()
