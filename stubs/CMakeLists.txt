# stubs: the stub mainline (docs/shc-build.md). sh_stub is the generator's
# main() and the registries of SH_MODULE and sh::param; linked with a
# user's sources (by `shc build` or sh_add_shaders) it makes the generator.
add_library(sh_stub STATIC src/stub.cpp src/stub_main.cpp)
target_include_directories(sh_stub PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:include>)
target_link_libraries(sh_stub PUBLIC sh)
set_target_properties(sh_stub PROPERTIES POSITION_INDEPENDENT_CODE ON)
sh_warnings(sh_stub)
target_compile_features(sh_stub PUBLIC cxx_std_20)
# The names a user's project sees (find_package(Sh)), also in this tree.
add_library(Sh::sh_stub ALIAS sh_stub)
add_library(Sh::sh ALIAS sh)
add_library(Sh::formats ALIAS formats)

# The CMake package (find_package(Sh)): headers, libraries, ShConfig.cmake.
include(${PROJECT_SOURCE_DIR}/cmake/ShInstall.cmake)
# The libsh version a manifest's provenance records (the VERSION file).
set_property(SOURCE src/stub_main.cpp APPEND PROPERTY COMPILE_DEFINITIONS SH_SMASH_VERSION="${PROJECT_VERSION}")
