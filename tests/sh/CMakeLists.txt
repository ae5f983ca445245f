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
