# libsh language tests: types, operators, attributes, control constructs.
sh_lang_test(sh_language_test language_test.cpp)
sh_lang_test(sh_control_test control_test.cpp)

# The triggers of docs/errors.md's shader-definition sections (run by the
# errors_doc test through scripts/gen-errors-doc.py --sh-errors).
add_executable(sh_error_catalogue error_catalogue.cpp)
target_link_libraries(sh_error_catalogue PRIVATE sh)
sh_warnings(sh_error_catalogue)

# The shading functions (sh/shading.h) on the machine against numpy.
add_executable(sh_shading_eval shading_eval.cpp)
target_link_libraries(sh_shading_eval PRIVATE sh smash)
sh_warnings(sh_shading_eval)
add_test(NAME sh_shading_numpy
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/shading_numpy_test.py $<TARGET_FILE:sh_shading_eval>)
