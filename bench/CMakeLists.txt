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

# The peer benchmark (issue 8): our pipeline against Mesa's softpipe and
# llvmpipe (EGL surfaceless, GL 3.3 core) and a plain C++ loop. Without
# EGL/OpenGL development files it builds without the Mesa rows.
add_executable(bench_peers bench_peers.cpp)
target_link_libraries(bench_peers PRIVATE smash formats glm::glm Threads::Threads)
target_compile_definitions(bench_peers PRIVATE SH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL COMPONENTS OpenGL EGL)
if(OpenGL_OpenGL_FOUND AND OpenGL_EGL_FOUND)
  target_link_libraries(bench_peers PRIVATE OpenGL::OpenGL OpenGL::EGL)
  target_compile_definitions(bench_peers PRIVATE SH_HAVE_MESA=1)
else()
  target_compile_definitions(bench_peers PRIVATE SH_HAVE_MESA=0)
  message(STATUS "bench_peers: EGL/OpenGL (libegl-dev, libgl-dev) not found: building it without the Mesa peers")
endif()
sh_warnings(bench_peers)

# How the frame time grows with pixels, triangles, shader length and loop
# trip count (docs/bench/scaling.md); the plot is drawn with OpenImageIO.
add_executable(bench_scaling bench_scaling.cpp)
target_link_libraries(bench_scaling PRIVATE smash formats OpenImageIO::OpenImageIO)
sh_warnings(bench_scaling)

# Texture lookups per second: the specialized sampler against the reference
# one in the same run (through the private texture/texture_data.h).
add_executable(bench_sampler bench_sampler.cpp)
target_include_directories(bench_sampler PRIVATE ${PROJECT_SOURCE_DIR}/libsmash/src)
target_link_libraries(bench_sampler PRIVATE smash formats)
sh_warnings(bench_sampler)

# The half mode's rounding (round_to_half) in a gang's loop, against the
# CPU's F16C conversion per lane; `bench_half check` compares all 2^32
# floats with F16C.
add_executable(bench_half bench_half.cpp)
target_link_libraries(bench_half PRIVATE formats)
sh_warnings(bench_half)
