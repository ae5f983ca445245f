# sh_add_shaders: builds SMASH artifacts from C++ shader sources as part of a
# CMake build (docs/shc-build.md).
#
#   sh_add_shaders(TARGET name
#                  SOURCES a.cpp ...            # files with SH_MODULE definitions
#                  OUTPUT_DIR dir               # where NAME.smb and NAME.json go
#                  [PARAMS exp=32 ...]          # -p values for the generator
#                  [MODULES phong ...]          # the modules to build (--only), and the
#                                               # outputs others may depend on
#                  [TARGET_DESCRIPTION file]    # --target file
#                  [OPTIMIZE ON|OFF]            # OFF: -O0, without the optimizer
#                  [NATIVE ON|OFF])             # ON (the default where shc is found): also
#                                               # compile each artifact to native code
#                                               # (shc native, into the per-user cache)
#
# makes an executable `name_generator` from SOURCES linked with Sh::sh_stub,
# and a target `name` (built by default) that runs it. With MODULES, the
# outputs are OUTPUT_DIR/M.smb and OUTPUT_DIR/M.json for each module M;
# without, a stamp file stands for "every module the sources define".
# OPTIMIZE (default ON) is the optimizer of `shc build -O1`; OFF compiles
# without it, to check on the user's shaders that it changes no image.
# NATIVE (default ON where shc is found: the target `shc` in Sh's own tree,
# else the shc installed beside this package) runs `shc native` on
# OUTPUT_DIR after the generator, as `shc build` does (docs/native.md); the
# runtime loads native code only from the per-user cache it fills.
function(sh_add_shaders)
  cmake_parse_arguments(PARSE_ARGV 0 SH "" "TARGET;OUTPUT_DIR;TARGET_DESCRIPTION;OPTIMIZE;NATIVE" "SOURCES;PARAMS;MODULES")
  if(SH_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "sh_add_shaders: unknown arguments: ${SH_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT SH_TARGET OR NOT SH_SOURCES OR NOT SH_OUTPUT_DIR)
    message(FATAL_ERROR "sh_add_shaders: TARGET, SOURCES and OUTPUT_DIR are required")
  endif()
  if("OPTIMIZE" IN_LIST SH_KEYWORDS_MISSING_VALUES)
    message(FATAL_ERROR "sh_add_shaders(TARGET ${SH_TARGET}): OPTIMIZE needs a value: "
                        "OPTIMIZE ON (the default, the optimizer runs) or OPTIMIZE OFF (-O0)")
  endif()
  set(opt_level 1)
  if(DEFINED SH_OPTIMIZE)
    string(TOUPPER "${SH_OPTIMIZE}" opt_value)
    if(opt_value MATCHES "^(ON|YES|TRUE|Y|1)$")
      set(opt_level 1)
    elseif(opt_value MATCHES "^(OFF|NO|FALSE|N|0)$")
      set(opt_level 0)
    else()
      message(FATAL_ERROR "sh_add_shaders(TARGET ${SH_TARGET}): OPTIMIZE '${SH_OPTIMIZE}' is not a boolean; "
                          "give OPTIMIZE ON (the default, the optimizer runs) or OPTIMIZE OFF (-O0)")
    endif()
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
  list(APPEND args -O${opt_level})
  # Native code: the shc of Sh's own tree, or the one installed with it.
  set(native_command)
  if(NOT DEFINED SH_NATIVE OR SH_NATIVE)
    if(SH_SHC_TOOL)  # Sh's own tree
      set(shc_exe ${SH_SHC_TOOL})
    elseif(TARGET shc)
      set(shc_exe $<TARGET_FILE:shc>)
    elseif(DEFINED Sh_SHC_EXECUTABLE AND EXISTS "${Sh_SHC_EXECUTABLE}")
      set(shc_exe ${Sh_SHC_EXECUTABLE})
    elseif(DEFINED SH_NATIVE)
      message(FATAL_ERROR "sh_add_shaders(TARGET ${SH_TARGET}): NATIVE ${SH_NATIVE} needs shc, which is not "
                          "installed with this Sh package; install shc, or give NATIVE OFF")
    endif()
    if(shc_exe)
      set(native_command COMMAND ${shc_exe} native ${SH_OUTPUT_DIR} --isa all)
    endif()
  endif()
  set(stamp ${CMAKE_CURRENT_BINARY_DIR}/${SH_TARGET}.shaders.stamp)
  add_custom_command(OUTPUT ${stamp} ${outputs}
    COMMAND $<TARGET_FILE:${gen}> ${args}
    ${native_command}
    COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
    DEPENDS ${deps}
    COMMENT "Generating SMASH artifacts of ${SH_TARGET} in ${SH_OUTPUT_DIR}"
    VERBATIM)
  add_custom_target(${SH_TARGET} ALL DEPENDS ${stamp} ${outputs})
endfunction()
