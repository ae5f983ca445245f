# libsmash: the SMASH simulator. Depends on formats only, never on libsh.

# The machine (shader units, pipeline, rasterizer, textures, sm* API).
add_library(smash STATIC
  src/precision.cpp
  src/unit/engine.cpp
  src/unit/decode.cpp
  src/unit/program_analysis.cpp
  src/unit/interpreter.cpp
  src/unit/shader_unit.cpp
  src/unit/host_program.cpp
  src/texture/texture.cpp
  src/texture/sample.cpp
  src/texture/image_io.cpp
  src/raster/rasterizer.cpp
  src/raster/clip.cpp
  src/raster/assembly.cpp
  src/pipeline/stream.cpp
  src/pipeline/thread_pool.cpp
  src/pipeline/framebuffer.cpp
  src/pipeline/program_download.cpp
  src/pipeline/vertex_stage.cpp
  src/pipeline/primitive_assembly.cpp
  src/pipeline/binning.cpp
  src/pipeline/fragment_stage.cpp
  src/pipeline/compositor.cpp
  src/pipeline/context.cpp
  src/pipeline/sm_api.cpp
  src/pipeline/geometry.cpp
  src/scene/scene.cpp
)
target_include_directories(smash PUBLIC include PRIVATE src)
target_link_libraries(smash PUBLIC formats Threads::Threads PRIVATE OpenImageIO::OpenImageIO glm::glm
                                                                 tinyobjloader::tinyobjloader)
# No FMA contraction (results must not depend on the compiler); nothing reads
# errno, so sqrt can vectorize.
target_compile_options(smash PRIVATE -ffp-contract=off -fno-math-errno)
set_target_properties(smash PROPERTIES POSITION_INDEPENDENT_CODE ON)
sh_warnings(smash)

# The C ABI (smash.h): a shared library any FFI host can load. No C++
# exception crosses it; every call returns a status code.
add_library(smash_c SHARED src/capi/smash_c.cpp)
target_include_directories(smash_c PUBLIC include)
target_link_libraries(smash_c PRIVATE smash formats)
set_target_properties(smash_c PROPERTIES OUTPUT_NAME smash C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden
                                         VISIBILITY_INLINES_HIDDEN ON)
# Export the smash_* functions only, not the C++ of the static libraries
# linked in (hosts must not come to depend on those).
target_link_options(smash_c PRIVATE "LINKER:--exclude-libs,ALL")
sh_warnings(smash_c)
install(TARGETS smash_c)
install(FILES include/smash/smash.h DESTINATION include/smash)
