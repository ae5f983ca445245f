# libsh tests: the language (frontend/), the optimizer passes (passes/),
# the backend (backend/), and the paper's listings.
function(sh_lang_test name)
  sh_test(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE sh)
  # The paper's listings, shared with the examples.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/examples/shaders)
endfunction()
# Tests that run compiled programs on the machine.
function(sh_lang_machine_test name)
  sh_lang_test(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE smash)
endfunction()

add_subdirectory(passes)
add_subdirectory(backend)
add_subdirectory(frontend)
add_subdirectory(listings)

# Mistakes that must not compile, and the message the compiler shows first
# (docs/language.md, "Compile-time errors").
file(GLOB SH_COMPILE_FAIL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/*.cpp)
foreach(src IN LISTS SH_COMPILE_FAIL_SOURCES)
  get_filename_component(case ${src} NAME_WE)
  add_test(NAME sh_compile_error_${case}
           COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} -DSRC=${src}
                   "-DINCLUDES=${PROJECT_SOURCE_DIR}/libsh/include|${PROJECT_SOURCE_DIR}/formats/include"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/first_error.cmake)
endforeach()
