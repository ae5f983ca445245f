# sh_add_shaders: builds SMASH artifacts from C++ shader sources as part of a
# CMake build (docs/shc-build.md).
#
#   sh_add_shaders(TARGET name
#                  SOURCES a.cpp ...            # files with SH_MODULE definitions
#                  OUTPUT_DIR dir               # where NAME.smb and NAME.json go
#                  [PARAMS exp=32 ...]          # -p values for the generator
#                  [MODULES phong ...]          # the modules to build (--only), and the
#                                               # outputs others may depend on
#                  [TARGET_DESCRIPTION file])   # --target file
#
# makes an executable `name_generator` from SOURCES linked with Sh::sh_stub,
# and a target `name` (built by default) that runs it. With MODULES, the
# outputs are OUTPUT_DIR/M.smb and OUTPUT_DIR/M.json for each module M;
# without, a stamp file stands for "every module the sources define".
function(sh_add_shaders)
  cmake_parse_arguments(PARSE_ARGV 0 SH "" "TARGET;OUTPUT_DIR;TARGET_DESCRIPTION" "SOURCES;PARAMS;MODULES")
  if(SH_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "sh_add_shaders: unknown arguments: ${SH_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT SH_TARGET OR NOT SH_SOURCES OR NOT SH_OUTPUT_DIR)
    message(FATAL_ERROR "sh_add_shaders: TARGET, SOURCES and OUTPUT_DIR are required")
  endif()
  set(gen ${SH_TARGET}_generator)
  add_executable(${gen} ${SH_SOURCES})
  target_link_libraries(${gen} PRIVATE Sh::sh_stub)
  target_compile_features(${gen} PRIVATE cxx_std_20)

  set(args -o ${SH_OUTPUT_DIR})
  foreach(p IN LISTS SH_PARAMS)
    list(APPEND args -p ${p})
  endforeach()
  set(deps ${gen})
  if(SH_TARGET_DESCRIPTION)
    get_filename_component(td ${SH_TARGET_DESCRIPTION} ABSOLUTE)
    list(APPEND args --target ${td})
    list(APPEND deps ${td})
  endif()
  set(outputs)
  foreach(m IN LISTS SH_MODULES)
    list(APPEND args --only ${m})
    list(APPEND outputs ${SH_OUTPUT_DIR}/${m}.smb ${SH_OUTPUT_DIR}/${m}.json)
  endforeach()
  set(stamp ${CMAKE_CURRENT_BINARY_DIR}/${SH_TARGET}.shaders.stamp)
  add_custom_command(OUTPUT ${stamp} ${outputs}
    COMMAND $<TARGET_FILE:${gen}> ${args}
    COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
    DEPENDS ${deps}
    COMMENT "Generating SMASH artifacts of ${SH_TARGET} in ${SH_OUTPUT_DIR}"
    VERBATIM)
  add_custom_target(${SH_TARGET} ALL DEPENDS ${stamp} ${outputs})
endfunction()
