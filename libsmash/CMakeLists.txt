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
  src/native/emit.cpp
  src/native/native_engine.cpp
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
  src/pipeline/budget.cpp
  src/pipeline/context.cpp
  src/pipeline/shader_trace.cpp
  src/pipeline/sm_api.cpp
  src/pipeline/geometry.cpp
  src/scene/scene.cpp
)
# include/: the headers; the build's include/: smash/version.h (below).
target_include_directories(smash PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                        $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include> $<INSTALL_INTERFACE:include>
                                 PRIVATE src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(smash PUBLIC formats Threads::Threads ${CMAKE_DL_LIBS} PRIVATE OpenImageIO::OpenImageIO glm::glm
                                                                 tinyobjloader::tinyobjloader)
# The native engine's key names the compiler objects are built with and the
# semantics they compute (smash/native.h): a change to any header the
# generated code includes changes the key, so no stale object is loaded.
file(GLOB _smash_semantics_headers CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/formats/include/formats/semantics/*.h
     ${PROJECT_SOURCE_DIR}/formats/include/formats/native/*.h
     ${PROJECT_SOURCE_DIR}/formats/include/formats/isa.h
     ${PROJECT_SOURCE_DIR}/formats/include/formats/isa.def)
list(SORT _smash_semantics_headers)
set(_smash_semantics_text "")
foreach(_h IN LISTS _smash_semantics_headers)
  file(SHA256 ${_h} _h_sha)
  get_filename_component(_h_name ${_h} NAME)
  string(APPEND _smash_semantics_text "${_h_name} ${_h_sha}\n")
endforeach()
string(SHA256 SMASH_NATIVE_SEMANTICS_SHA256 "${_smash_semantics_text}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_smash_semantics_headers})
configure_file(src/native/native_config.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/smash_native_config.h @ONLY)

# No FMA contraction (results must not depend on the compiler); nothing reads
# errno, so sqrt can vectorize.
target_compile_options(smash PRIVATE -ffp-contract=off -fno-math-errno)
set_target_properties(smash PROPERTIES POSITION_INDEPENDENT_CODE ON)
sh_warnings(smash)

# The C ABI (smash.h): a shared library any FFI host can load. No C++
# exception crosses it; every call returns a status code.
add_library(smash_c SHARED src/capi/smash_c.cpp)
target_include_directories(smash_c PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(smash_c PRIVATE smash formats)
set_target_properties(smash_c PROPERTIES OUTPUT_NAME smash C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden
                                         VISIBILITY_INLINES_HIDDEN ON)
# Export the smash_* functions only, not the C++ of the static libraries
# linked in (hosts must not come to depend on those).
target_link_options(smash_c PRIVATE "LINKER:--exclude-libs,ALL")
sh_warnings(smash_c)

# ---- versions, installation, pkg-config ---------------------------------------
# One version number (the VERSION file, project(VERSION)): smash/version.h
# gives smash_version() and the SMASH_VERSION_* macros; the library file is
# libsmash.so.MAJOR.MINOR.PATCH and its SONAME libsmash.so.ABI, where ABI is
# smash.h's SMASH_ABI_VERSION (it changes with every incompatible change of
# the header, so a host links the ABI it was compiled against).
configure_file(src/capi/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/smash/version.h @ONLY)
file(STRINGS include/smash/smash.h _smash_abi_line REGEX "^#define SMASH_ABI_VERSION [0-9]+$")
string(REGEX REPLACE "^#define SMASH_ABI_VERSION ([0-9]+)$" "\\1" SMASH_ABI_VERSION "${_smash_abi_line}")
if(NOT SMASH_ABI_VERSION MATCHES "^[0-9]+$")
  message(FATAL_ERROR "cannot read SMASH_ABI_VERSION from libsmash/include/smash/smash.h")
endif()
set_target_properties(smash_c PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${SMASH_ABI_VERSION} EXPORT_NAME smash)
# The C++ library behind it (smash/context.h, smash/scene.h), for C++ hosts.
set_target_properties(smash PROPERTIES EXPORT_NAME smash_cxx)
# The names find_package(Sh) gives (cmake/ShInstall.cmake), also in this tree.
add_library(Sh::smash ALIAS smash_c)
add_library(Sh::smash_cxx ALIAS smash)

include(GNUInstallDirs)
install(TARGETS smash_c smash EXPORT ShTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/smash DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/smash/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/smash)
# smash.pc: `pkg-config --cflags --libs smash` for C hosts (docs/c-host.md),
# written at install time: its prefix is the one installed into (`cmake
# --install BUILD --prefix P` gives P), so the paths pkg-config prints are
# the install's own.
set(SMASH_PC_LINK_FLAGS "")  # a library built with sanitizers needs them in its hosts
if(SH_SANITIZE)
  set(SMASH_PC_LINK_FLAGS " -fsanitize=address,undefined")
elseif(SH_TSAN)
  set(SMASH_PC_LINK_FLAGS " -fsanitize=thread")
endif()
install(CODE "
  set(SMASH_PC_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")
  set(CMAKE_INSTALL_LIBDIR \"${CMAKE_INSTALL_LIBDIR}\")
  set(CMAKE_INSTALL_INCLUDEDIR \"${CMAKE_INSTALL_INCLUDEDIR}\")
  set(PROJECT_VERSION \"${PROJECT_VERSION}\")
  set(SMASH_PC_LINK_FLAGS \"${SMASH_PC_LINK_FLAGS}\")
  set(_pc \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig/smash.pc\")
  message(STATUS \"Installing: \${_pc}\")
  configure_file(\"${PROJECT_SOURCE_DIR}/cmake/smash.pc.in\" \"\${_pc}\" @ONLY)
  list(APPEND CMAKE_INSTALL_MANIFEST_FILES \"\${_pc}\")")
