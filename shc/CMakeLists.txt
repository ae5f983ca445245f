# shc: the command-line toolchain (asm, dis, validate, info, render, build; later bench).
add_executable(shc src/main.cpp src/commands_formats.cpp src/commands_render.cpp src/commands_build.cpp src/commands_bench.cpp
            src/commands_native.cpp src/variant.cpp
            src/commands_trace.cpp)
target_include_directories(shc PRIVATE src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(shc PRIVATE formats smash CLI11::CLI11 OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)
target_compile_definitions(shc PRIVATE SH_SMASH_VERSION="${PROJECT_VERSION}")
sh_warnings(shc)
install(TARGETS shc)

# shc build compiles a generator from the user's sources with the compiler
# and flags this project was configured with, against libsh in the build
# tree (when shc runs from it) or in the install prefix (found relative to
# the shc executable, so `cmake --install --prefix` anywhere works).
include(GNUInstallDirs)
function(shc_cxx_list out)  # a C++ initializer list of string literals
  set(s "")
  foreach(item IN LISTS ARGN)
    string(REPLACE "\\" "\\\\" item "${item}")
    string(REPLACE "\"" "\\\"" item "${item}")
    string(APPEND s "\"${item}\", ")
  endforeach()
  set(${out} "{${s}}" PARENT_SCOPE)
endfunction()

separate_arguments(_shc_flags UNIX_COMMAND "${CMAKE_CXX_FLAGS}")
set(_shc_flags ${CMAKE_CXX20_STANDARD_COMPILE_OPTION} ${_shc_flags})
if(SH_SANITIZE)
  list(APPEND _shc_flags -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
endif()
if(SH_TSAN)
  list(APPEND _shc_flags -fsanitize=thread -fno-omit-frame-pointer)
endif()
# Include directories of the dependencies that are not system directories.
set(_shc_dep_includes)
foreach(_t nlohmann_json::nlohmann_json)
  get_target_property(_inc ${_t} INTERFACE_INCLUDE_DIRECTORIES)
  foreach(_d IN LISTS _inc)
    if(_d AND NOT _d STREQUAL "/usr/include" AND NOT _d STREQUAL "/usr/local/include")
      list(APPEND _shc_dep_includes ${_d})
    endif()
  endforeach()
endforeach()
set(_shc_system_libs ${OPENSSL_CRYPTO_LIBRARY} ${ZLIB_LIBRARIES} -pthread)

shc_cxx_list(SHC_CXX_FLAGS ${_shc_flags})
shc_cxx_list(SHC_DEP_INCLUDES ${_shc_dep_includes})
shc_cxx_list(SHC_SYSTEM_LIBS ${_shc_system_libs})
shc_cxx_list(SHC_BUILD_INCLUDES ${PROJECT_SOURCE_DIR}/stubs/include ${PROJECT_SOURCE_DIR}/libsh/include
             ${PROJECT_SOURCE_DIR}/formats/include)
shc_cxx_list(SHC_BUILD_LIBS "$<TARGET_FILE:sh_stub>" "$<TARGET_FILE:sh>" "$<TARGET_FILE:formats>")
shc_cxx_list(SHC_INSTALL_LIBS "$<TARGET_FILE_NAME:sh_stub>" "$<TARGET_FILE_NAME:sh>" "$<TARGET_FILE_NAME:formats>")
configure_file(src/build_config.h.in ${CMAKE_CURRENT_BINARY_DIR}/build_config.h.in @ONLY)
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/shc_build_config.h
     INPUT ${CMAKE_CURRENT_BINARY_DIR}/build_config.h.in)
# `shc build` in the build tree needs the libraries it links generators with.
add_dependencies(shc sh_stub sh formats)
