# Benchmarks: they print ratios against a baseline measured in the same run
# and assert nothing (timed assertions do not belong in tests).
add_executable(bench_render bench_render.cpp)
target_include_directories(bench_render PRIVATE ${PROJECT_SOURCE_DIR}/examples/render)
target_link_libraries(bench_render PRIVATE smash formats glm::glm)
target_compile_definitions(bench_render PRIVATE SH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
sh_warnings(bench_render)

# The paper's claim that on-the-fly compilation is fast, as a number: the
# time from the end of a definition to finished .smb bytes.
add_executable(bench_compile bench_compile.cpp)
target_include_directories(bench_compile PRIVATE ${PROJECT_SOURCE_DIR}/examples/shaders)
target_link_libraries(bench_compile PRIVATE sh formats)
sh_warnings(bench_compile)
