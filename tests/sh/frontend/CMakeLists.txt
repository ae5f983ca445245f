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
# The forms users write: errors at their own line, numbers as operands,
# inputs and outputs named after their variables (issue 20 items 3 and 4,
# issue 22 item 4).
sh_lang_machine_test(sh_forms_test forms_test.cpp)
target_link_libraries(sh_forms_test PRIVATE formats)
