# The installed CMake package of Sh (find_package(Sh) in a user's project):
# the headers of libsh, formats and the stub mainline, the static libraries
# sh, sh_stub and formats as the imported targets Sh::sh, Sh::sh_stub and
# Sh::formats, and the function sh_add_shaders (cmake/ShShaders.cmake).
# The runtime (Sh::smash, Sh::smash_cxx, smash.pc) joins the same export
# set in libsmash/CMakeLists.txt.
# Included from stubs/CMakeLists.txt, once sh, formats and sh_stub exist.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# sh and formats name their include directories relative to their sources;
# an exported target needs the install location instead.
set_property(TARGET sh PROPERTY INTERFACE_INCLUDE_DIRECTORIES
             $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/libsh/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_property(TARGET formats PROPERTY INTERFACE_INCLUDE_DIRECTORIES
             $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/formats/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_property(TARGET sh APPEND PROPERTY INTERFACE_COMPILE_FEATURES cxx_std_20)
# Libraries built with sanitizers need them when a user's program links them.
set(_sh_link_flags)
if(SH_SANITIZE)
  list(APPEND _sh_link_flags -fsanitize=address,undefined)
endif()
if(SH_TSAN)
  list(APPEND _sh_link_flags -fsanitize=thread)
endif()
if(_sh_link_flags)
  set_property(TARGET formats smash_c APPEND PROPERTY INTERFACE_LINK_OPTIONS $<INSTALL_INTERFACE:${_sh_link_flags}>)
endif()

install(TARGETS sh sh_stub formats EXPORT ShTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/libsh/include/sh DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/stubs/include/sh DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/formats/include/formats DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT ShTargets NAMESPACE Sh:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Sh)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ShConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/ShConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Sh
                              PATH_VARS CMAKE_INSTALL_BINDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ShConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ShConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/ShConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/ShShaders.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Sh)
